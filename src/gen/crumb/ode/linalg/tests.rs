use super::*;

#[test]
fn crumb_lu_solves_a_permuted_system() {
    let a = [[0.0, 2.0, 1.0], [1.0, 1.0, 0.0], [3.0, 0.0, 1.0]];
    let x = [1.0, -2.0, 0.5];
    let b = [
        a[0][0] * x[0] + a[0][1] * x[1] + a[0][2] * x[2],
        a[1][0] * x[0] + a[1][1] * x[1] + a[1][2] * x[2],
        a[2][0] * x[0] + a[2][1] * x[1] + a[2][2] * x[2],
    ];
    let got = Lu::new(&a).map(|lu| lu.solve(&b));
    let got = got.unwrap_or([f64::NAN; 3]);
    for i in 0..3 {
        assert!((got[i] - x[i]).abs() < 1e-12, "{got:?}");
    }
    assert!(Lu::new(&[[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 0.0, 1.0]]).is_none());
}
