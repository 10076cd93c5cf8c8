use super::*;

#[test]
fn loaf_has_a_flat_bottom_straight_sides_and_a_domed_top() {
    let d = |p| crust_depth(CrustShape::Loaf, 0.4, p);
    // Bottom: depth is the height above y = 0 wherever the side is farther.
    assert!((d([0.5, 0.1, 0.5]) - 0.1).abs() < 1e-12);
    assert!((d([0.4, 0.2, 0.5]) - 0.2).abs() < 1e-12);
    // Sides: distance to x = 0 below the dome.
    assert!((d([0.05, 0.3, 0.5]) - 0.05).abs() < 1e-12);
    // Dome: its apex is at y = 1 above the centre, its rim at y = 0.6 on the sides.
    assert!(d([0.5, 0.999, 0.5]).abs() < 0.002);
    assert!(d([0.5, 1.01, 0.5]) < 0.0);
    assert!(d([0.02, 0.95, 0.5]) < 0.0, "the dome's shoulders are air");
    assert!(d([0.5, 0.8, 0.5]) > 0.15);
    // Ends along z carry crust as well.
    assert!((d([0.5, 0.5, 0.02]) - 0.02).abs() < 1e-12);
    // Outside the sides or under the bottom is air.
    assert!(d([-0.01, 0.3, 0.5]) < 0.0 && d([0.5, -0.01, 0.5]) < 0.0);
}

/// The offset-ellipse depth by bisection on (x / (a − d))² + (y / (b − d))² = 1, rising
/// in d below min(a, b).
fn dome_by_bisection([a, b]: [f64; 2], [x, y]: [f64; 2]) -> f64 {
    let (mut lo, mut hi) = (-2.0, a.min(b));
    for _ in 0..200 {
        let d = 0.5 * (lo + hi);
        if (x / (a - d)).powi(2) + (y / (b - d)).powi(2) > 1.0 {
            hi = d;
        } else {
            lo = d;
        }
    }
    0.5 * (lo + hi)
}

/// Points (x', y') with y' > 0 over the dome's box, and a little above it.
fn dome_points(dome: f64) -> impl Iterator<Item = [f64; 2]> {
    (0..=80).flat_map(move |i| {
        (1..=80).map(move |j| [-0.5 + i as f64 / 80.0, j as f64 / 80.0 * dome * 1.05])
    })
}

#[test]
fn loaf_depth_has_no_step_at_the_dome_base() {
    for dome in [0.05, 0.22, 0.42, 0.5, 0.8] {
        let yc = 1.0 - dome;
        for i in 0..=100 {
            let x = i as f64 / 100.0;
            let d = |y| crust_depth(CrustShape::Loaf, dome, [x, y, 0.5]);
            let (below, above) = (d(yc - 1e-12), d(yc + 1e-12));
            // Where the side is as deep as the dome is high the inner ellipse has shrunk
            // to a segment whose end is a square-root point of the depth: continuous,
            // but only to ~√1e-12 there (and deeper than any crust).
            let s = x.min(1.0 - x);
            if s > 0.9 * dome.min(0.5) {
                assert!((below - above).abs() < 1e-5, "{dome} {x}: {below} {above}");
                continue;
            }
            assert!((below - above).abs() < 1e-9, "{dome} {x}: {below} {above}");
            if s > yc - 0.01 {
                continue; // the bottom's corner, not the dome's base
            }
            // The slope in y is continuous too (the dome is tangent to the sides).
            let h = 1e-8;
            let slope = |y0: f64, y1: f64| (d(y1) - d(y0)) / (y1 - y0);
            let (s0, s1) = (slope(yc - 2.0 * h, yc - h), slope(yc + h, yc + 2.0 * h));
            assert!((s0 - s1).abs() < 1e-3, "{dome} {x}: slopes {s0} {s1}");
        }
    }
}

#[test]
fn loaf_depth_is_the_distance_on_top_and_on_the_sides() {
    for dome in [0.05, 0.22, 0.42, 0.5] {
        let d = |p| crust_depth(CrustShape::Loaf, dome, p);
        for j in 0..=20 {
            // Over the centre, up the dome: the distance to the apex at y = 1.
            let y = 1.0 - dome * j.min(19) as f64 / 20.0;
            assert!((d([0.5, y, 0.5]) - (1.0 - y)).abs() < 1e-12, "{dome} {y}");
            // Beside the base of the dome, on either side: the distance to the side.
            let s = 0.5 * j as f64 / 20.0;
            for x in [s, 1.0 - s] {
                let want = s.min(1.0 - dome).min(dome);
                assert!((d([x, 1.0 - dome, 0.5]) - want).abs() < 1e-12, "{dome} {x}");
            }
        }
    }
}

#[test]
fn dome_depth_solves_the_offset_ellipse_equation() {
    for dome in [0.05, 0.1, 0.22, 0.42, 0.5, 0.7, 1.0] {
        for q in dome_points(dome) {
            let (got, want) = (
                dome_depth([0.5, dome], q),
                dome_by_bisection([0.5, dome], q),
            );
            assert!((got - want).abs() < 1e-12, "{dome} {q:?}: {got} vs {want}");
        }
    }
}

#[test]
fn the_shaders_few_newton_steps_are_close_enough() {
    // Worst error of the GPU's iteration (guess + DOME_NEWTON_STEPS steps) at depths up
    // to 0.15 (the crust and browning layers): tiny for the presets' domes, a few
    // thousandths for very low or very tall domes (where the layers reach the dome's
    // collapsed core anyway).
    for (dome, bound) in [
        (0.05, 3e-3),
        (0.1, 3e-3),
        (0.22, 1e-5),
        (0.42, 1e-9),
        (0.7, 1e-6),
        (1.0, 1e-6),
    ] {
        let worst = dome_points(dome)
            .filter_map(|q| {
                let want = dome_by_bisection([0.5, dome], q);
                (-0.02..0.15)
                    .contains(&want)
                    .then(|| (dome_depth_steps([0.5, dome], q, DOME_NEWTON_STEPS) - want).abs())
            })
            .fold(0.0, f64::max);
        assert!(worst < bound, "dome {dome}: {worst:e}");
    }
}

#[test]
fn loaf_browning_runs_smoothly_past_the_dome_base() {
    // Up a vertical line inside the side crust's browning layer, across y = 1 − dome: no
    // step in browning larger than the steps elsewhere on the line.
    let (thickness, brown, dome) = (0.02, 0.04, 0.42);
    for x in [0.03, 0.04, 0.05] {
        let b: Vec<f64> = (0..=400)
            .map(|k| 0.3 + 0.4 * k as f64 / 400.0)
            .map(|y| crust_depth(CrustShape::Loaf, dome, [x, y, 0.5]))
            .map(|d| browning(d, thickness, brown))
            .collect();
        let steps: Vec<f64> = b.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
        let base = ((1.0 - dome - 0.3) / 0.4 * 400.0) as usize;
        let at_base = steps[base - 2..base + 2]
            .iter()
            .fold(0.0, |a: f64, &s| a.max(s));
        let away = steps[base + 10..].iter().fold(0.0, |a: f64, &s| a.max(s));
        assert!(
            at_base <= away + 1e-9,
            "x = {x}: {at_base} at the base, {away} above"
        );
    }
}

#[test]
fn cylinder_and_box_depths_are_distances() {
    let c = |p| crust_depth(CrustShape::Cylinder, 0.0, p);
    assert!((c([0.5, 0.5, 0.3]) - 0.5).abs() < 1e-12);
    assert!((c([0.9, 0.5, 0.3]) - 0.1).abs() < 1e-12);
    assert!(c([0.95, 0.95, 0.5]) < 0.0);
    let b = |p| crust_depth(CrustShape::Box, 0.0, p);
    assert!((b([0.2, 0.5, 0.9]) - 0.1).abs() < 1e-12);
    assert_eq!(crust_depth(CrustShape::None, 0.0, [0.0; 3]), f64::INFINITY);
}

#[test]
fn bites_are_ellipsoids() {
    let b = Bite {
        center: [0.5, 0.5, 0.5],
        radii: [0.4, 0.1, 0.2],
    };
    assert!(b.contains([0.5, 0.5, 0.5]));
    assert!(b.contains([0.89, 0.5, 0.5]) && !b.contains([0.91, 0.5, 0.5]));
    assert!(b.contains([0.5, 0.59, 0.5]) && !b.contains([0.5, 0.61, 0.5]));
    assert!(b.contains([0.5, 0.5, 0.69]) && !b.contains([0.5, 0.5, 0.71]));
    assert!(
        !b.contains([0.8, 0.58, 0.5]),
        "outside the ellipsoid, inside its box"
    );
}

#[test]
fn slices_leave_gaps_between_them_but_not_at_the_ends() {
    let s = Slices {
        count: 4,
        normal: [0.0, 0.0, 2.0],
        gap: 0.04,
    };
    let z = |z| s.in_gap([0.5, 0.5, z]);
    for boundary in [0.25, 0.5, 0.75] {
        assert!(z(boundary) && z(boundary + 0.019) && z(boundary - 0.019));
        assert!(!z(boundary + 0.021) && !z(boundary - 0.021));
    }
    assert!(!z(0.005) && !z(0.995) && !z(0.125));
    let diagonal = Slices {
        count: 2,
        normal: [1.0, 1.0, 0.0],
        gap: 0.1,
    };
    assert!(diagonal.in_gap([0.5, 0.5, 0.1]) && !diagonal.in_gap([0.2, 0.2, 0.1]));
    assert!(!Slices::default().in_gap([0.5, 0.5, 0.5]));
}

#[test]
fn browning_falls_from_crust_to_crumb() {
    assert_eq!(browning(0.01, 0.05, 0.1), 1.0);
    assert_eq!(browning(0.2, 0.05, 0.1), 0.0);
    assert!((browning(0.1, 0.05, 0.1) - 0.5).abs() < 1e-12);
    assert_eq!(browning(0.051, 0.05, 0.0), 0.0);
}

#[test]
fn trilinear_matches_voxel_centres_and_clamps() {
    let mut v = Volume::filled([4, 4, 4], 0.0);
    let i = v.index(1, 2, 3);
    v.data[i] = 1.0;
    assert!((trilinear(&v, [0.375, 0.625, 0.875]) - 1.0).abs() < 1e-12);
    assert!((trilinear(&v, [0.375, 0.625, 1.0]) - 1.0).abs() < 1e-12);
    assert!((trilinear(&v, [0.5, 0.625, 0.875]) - 0.5).abs() < 1e-12);
}

#[test]
fn bad_bites_and_slices_name_the_key() {
    let bite = Bite {
        radii: [0.1, 0.0, 0.1],
        ..Bite::default()
    };
    let err = validate(&[bite], &Slices::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("bite[0].radii"), "{err}");
    let err = validate(&vec![Bite::default(); 5], &Slices::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("at most 4"), "{err}");
    let s = Slices {
        normal: [0.0; 3],
        ..Slices::default()
    };
    assert!(validate(&[], &s)
        .unwrap_err()
        .to_string()
        .contains("slices.normal"));
}
