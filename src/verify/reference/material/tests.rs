use super::*;

#[test]
fn browning_kinks_hit_the_gradient_entries() {
    for (j, s) in browning_kinks().enumerate().take(GRADIENT_LEN - 2) {
        let b = 1.0 - s * s * (3.0 - 2.0 * s);
        let entry = (j + 1) as f64 / (GRADIENT_LEN - 1) as f64;
        assert!((b - entry).abs() < 1e-12, "{j}: {b} vs {entry}");
    }
}

#[test]
fn quadratic_roots_are_roots() {
    let mut r = Vec::new();
    quadratic_roots(2.0, -3.0, 1.0, &mut r);
    r.sort_by(f64::total_cmp);
    assert_eq!(r, vec![0.5, 1.0]);
    r.clear();
    quadratic_roots(1.0, 1e8, 1.0, &mut r);
    // The small root without cancellation: −1/1e8 to f64 precision.
    assert!(r.iter().any(|t| (t * 1e8 + 1.0).abs() < 1e-12), "{r:?}");
    r.clear();
    quadratic_roots(0.0, 2.0, -1.0, &mut r);
    assert_eq!(r, vec![0.5]);
}
