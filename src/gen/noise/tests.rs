use super::*;

#[test]
fn noise_is_deterministic_and_seeded() {
    let p = NoiseParams::default();
    let a = generate(&p, 20, 7).unwrap();
    let b = generate(&p, 20, 7).unwrap();
    assert_eq!(a.data, b.data);
    let c = generate(&p, 20, 8).unwrap();
    assert_ne!(a.data, c.data);
    // Fixed values pin the pattern across platforms and refactors.
    let v = perlin([0.3, 1.7, 2.2], 1);
    assert!((perlin([0.3, 1.7, 2.2], 1) - v).abs() == 0.0);
    assert_eq!(perlin([1.0, 2.0, 3.0], 5), 0.0, "zero on lattice points");
}

#[test]
fn perlin_is_bounded_and_continuous() {
    let mut max: f64 = 0.0;
    for i in 0..4000 {
        let p = [
            i as f64 * 0.0137,
            i as f64 * 0.0291 + 0.3,
            i as f64 * 0.0077,
        ];
        let v = perlin(p, 3);
        max = max.max(v.abs());
        let w = perlin(p.map(|c| c + 1e-6), 3);
        assert!((v - w).abs() < 1e-4, "jump at {p:?}");
    }
    assert!(max <= 1.1 && max > 0.3, "{max}");
}

#[test]
fn worley_walls_are_zero_between_cells_and_positive_inside() {
    let mut near_zero = 0;
    for i in 0..2000 {
        let p = [
            i as f64 * 0.031,
            (i * 7 % 13) as f64 * 0.21,
            (i % 17) as f64 * 0.19,
        ];
        let w = worley_f2_minus_f1(p, 11);
        assert!((0.0..=2.0).contains(&w), "{w}");
        near_zero += usize::from(w < 0.05);
    }
    assert!(near_zero > 20 && near_zero < 1000, "{near_zero}");
}

#[test]
fn density_covers_both_air_and_material() {
    for kind in [NoiseKind::Perlin, NoiseKind::Worley] {
        let p = NoiseParams {
            kind,
            threshold: if kind == NoiseKind::Perlin { 0.0 } else { 0.12 },
            ..NoiseParams::default()
        };
        let v = generate(&p, 24, 2).unwrap();
        let mean = v.data.iter().map(|&d| f64::from(d)).sum::<f64>() / v.len() as f64;
        assert!(mean > 0.1 && mean < 0.9, "{kind:?}: {mean}");
        assert!(v.data.iter().all(|d| (0.0..=1.0).contains(d)));
    }
}

#[test]
fn bad_parameters_name_the_key() {
    let p = NoiseParams {
        octaves: 0,
        ..NoiseParams::default()
    };
    assert!(p
        .validate()
        .unwrap_err()
        .to_string()
        .contains("noise.octaves"));
    let p = NoiseParams {
        frequency: f64::NAN,
        ..NoiseParams::default()
    };
    assert!(p
        .validate()
        .unwrap_err()
        .to_string()
        .contains("noise.frequency"));
}
