use super::*;

#[test]
fn crumb_flow_names_round_trip_and_jacobians_match_differences() {
    for name in FLOW_NAMES {
        let f = Flow::from_name(name).map(Flow::name);
        assert_eq!(f, Some(name));
    }
    assert_eq!(Flow::from_name("spiral"), None);
    for name in FLOW_NAMES {
        let Some(f) = Flow::from_name(name) else {
            continue;
        };
        let p = [0.3, -0.7, 1.1];
        let (a, b) = (f.jacobian(&p), super::super::ode::numeric_jacobian(&f, &p));
        for r in 0..3 {
            for c in 0..3 {
                assert!((a[r][c] - b[r][c]).abs() < 1e-5, "{name} {a:?} {b:?}");
            }
        }
    }
}

#[test]
fn crumb_flow_cycles_circulate_and_map_keeps_axes_apart() {
    // Tangential motion dominates everywhere; on r = 1 it is purely tangential.
    let v = Flow::Cycles.eval(&[1.0, 0.0, 0.0]);
    assert!(
        v[0].abs() < 1e-12 && (v[1] - 1.0).abs() < 1e-12 && v[2] == 0.0,
        "{v:?}"
    );
    let m = FlowMap {
        center: [0.0, 0.0, 5.0],
        scale: [2.0, 4.0, 8.0],
        n: 10,
    };
    let p = m.to_flow([9, 0, 5]);
    assert!((p[0] - 0.9).abs() < 1e-12 && (p[1] + 1.8).abs() < 1e-12 && (p[2] - 5.4).abs() < 1e-12);
    let d = m.to_voxels(&[0.2, 0.4, 0.8]);
    assert!(d.iter().all(|x| (x - 1.0).abs() < 1e-12), "{d:?}");
}
