use super::*;

fn close(a: [f64; 3], b: [f64; 3], tol: f64) -> bool {
    (0..3).all(|i| (a[i] - b[i]).abs() <= tol)
}

fn srgb(c: [f64; 3]) -> [f64; 3] {
    c.map(srgb_to_linear)
}

#[test]
fn lab_matches_published_values() {
    // Reference values from Bruce Lindbloom's calculator (sRGB, D65).
    let cases = [
        ([1.0, 1.0, 1.0], [100.0, 0.0, 0.0]),
        ([1.0, 0.0, 0.0], [53.2408, 80.0925, 67.2032]),
        ([0.0, 1.0, 0.0], [87.7347, -86.1827, 83.1793]),
        ([0.0, 0.0, 1.0], [32.2970, 79.1875, -107.8602]),
        ([0.5, 0.5, 0.5], [53.3889, 0.0, 0.0]),
    ];
    for (rgb, lab) in cases {
        let got = linear_to_lab(srgb(rgb));
        assert!(close(got, lab, 0.02), "{rgb:?}: {got:?} vs {lab:?}");
    }
}

#[test]
fn oklab_matches_published_values() {
    // Ottosson's table: sRGB primaries in OKLab.
    let cases = [
        ([1.0, 1.0, 1.0], [1.0, 0.0, 0.0]),
        ([1.0, 0.0, 0.0], [0.627955, 0.224863, 0.125846]),
        ([0.0, 1.0, 0.0], [0.866440, -0.233888, 0.179498]),
        ([0.0, 0.0, 1.0], [0.452014, -0.032457, -0.311528]),
    ];
    for (rgb, lab) in cases {
        let got = linear_to_oklab(srgb(rgb));
        assert!(close(got, lab, 2e-4), "{rgb:?}: {got:?} vs {lab:?}");
    }
}

#[test]
fn conversions_round_trip() {
    for i in 0..125 {
        let c = [i % 5, (i / 5) % 5, i / 25].map(|v| f64::from(v) / 4.0);
        assert!(close(lab_to_linear(linear_to_lab(c)), c, 1e-6), "{c:?}");
        assert!(close(oklab_to_linear(linear_to_oklab(c)), c, 1e-6), "{c:?}");
        assert!(close(xyz_to_linear(linear_to_xyz(c)), c, 1e-6), "{c:?}");
        let e = c.map(linear_to_srgb).map(srgb_to_linear);
        assert!(close(e, c, 1e-12), "{c:?}");
    }
}

#[test]
fn gradient_ends_are_exact_and_lightness_is_monotone() {
    let crumb = [0.85, 0.7, 0.42];
    let crust = [0.3, 0.12, 0.03];
    for space in [GradientSpace::Lab, GradientSpace::Oklab, GradientSpace::Rgb] {
        let g = gradient(crumb, crust, space);
        assert_eq!(g[0], crumb);
        assert_eq!(g[GRADIENT_LEN - 1], crust);
        let l: Vec<f64> = g
            .iter()
            .map(|c| linear_to_lab(c.map(f64::from))[0])
            .collect();
        assert!(l.windows(2).all(|w| w[1] < w[0]), "{space:?}: {l:?}");
    }
    // In Lab the midpoint's lightness is halfway; a linear-RGB mix is lighter (in L*).
    let mid = |s| linear_to_lab(mix(crumb, crust, 0.5, s).map(f64::from))[0];
    let (l0, l1) = (
        linear_to_lab(crumb.map(f64::from))[0],
        linear_to_lab(crust.map(f64::from))[0],
    );
    assert!((mid(GradientSpace::Lab) - 0.5 * (l0 + l1)).abs() < 0.5);
    assert!(mid(GradientSpace::Rgb) > mid(GradientSpace::Lab) + 3.0);
}
