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
