#[test]
fn crumb_ode_bench_rows_are_honest() {
    let mut reported = Vec::new();
    let rows = super::run(true, &mut |f| reported.push(f));
    // Progress rises from 0 to 1 and never goes back.
    assert_eq!(
        (reported.first(), reported.last()),
        (Some(&0.0), Some(&1.0))
    );
    assert!(reported.windows(2).all(|w| w[0] <= w[1]), "{reported:?}");
    assert_eq!(rows.len(), 5 * 6);
    for r in &rows {
        assert_eq!(r.error.is_some(), r.status == "ok", "{r:?}");
        assert!(r.error.is_none_or(|e| e.is_finite()), "{r:?}");
    }
    // Implicit at rtol 1e-6 is accurate on every problem, stiff or not.
    for r in rows
        .iter()
        .filter(|r| r.solver == "implicit" && r.setting == "rtol=1e-6")
    {
        assert!(r.error.is_some_and(|e| e < 1e-2), "{r:?}");
    }
    // RK4 at dt = T/2 is reported unstable on the stiff linear problem.
    let lin = rows
        .iter()
        .find(|r| r.problem.starts_with("linear") && r.solver == "rk4");
    assert!(
        lin.is_some_and(|r| r.status.contains("unstable")),
        "{lin:?}"
    );
}
