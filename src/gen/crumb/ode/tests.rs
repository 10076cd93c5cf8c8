//! Solver tests against known behaviour: exact solutions, reference values, invariants.

use super::problems::*;
use super::*;

const MAX: u64 = 2_000_000;

fn solve(sys: &dyn System, m: Method, y0: V3, t: f64) -> V3 {
    match integrate(sys, m, y0, t, None, MAX) {
        Ok((y, _)) => y,
        Err(e) => panic!("{} failed: {e}", m.name()),
    }
}

#[test]
fn crumb_ode_stiff_linear_implicit_is_accurate_and_rk4_blowup_is_reported() {
    let sys = Linear { lambda: -1e4 };
    let exact = (-10.0f64).exp();
    // An order-2 method under per-step control: the global relative error is about
    // (steps × rtol) on a decaying solution.
    let y = solve(
        &sys,
        Method::Implicit {
            rtol: 1e-8,
            atol: 1e-14,
        },
        [1.0, 0.0, 0.0],
        1e-3,
    );
    assert!((y[0] - exact).abs() < 1e-4 * exact, "{} vs {exact}", y[0]);
    // Far past the transient an L-stable method damps to ~0 with large steps.
    let (y, st) = integrate(
        &sys,
        Method::Implicit {
            rtol: 1e-4,
            atol: 1e-8,
        },
        [1.0; 3],
        10.0,
        None,
        MAX,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert!(y[0].abs() < 1e-7 && st.steps < 2000, "{y:?} {st:?}");
    // dt·|λ| = 10 is outside RK4's stability interval: reported, not returned.
    let r = integrate(
        &sys,
        Method::Rk4 { dt: 1e-3 },
        [1.0, 0.0, 0.0],
        1e-2,
        None,
        MAX,
    );
    assert!(matches!(r, Err(Failure::Unstable { .. })), "{r:?}");
    // A small enough step is stable and fourth-order accurate.
    let y = solve(&sys, Method::Rk4 { dt: 5e-6 }, [1.0, 0.0, 0.0], 1e-3);
    assert!((y[0] - exact).abs() < 1e-6 * exact, "{} vs {exact}", y[0]);
    let y = solve(
        &sys,
        Method::Adaptive {
            rtol: 1e-8,
            atol: 1e-12,
        },
        [1.0, 0.0, 0.0],
        1e-3,
    );
    assert!((y[0] - exact).abs() < 1e-6 * exact, "{} vs {exact}", y[0]);
}

#[test]
fn crumb_ode_van_der_pol_stiff_implicit_matches_tight_reference() {
    let sys = VanDerPol { mu: 1000.0 };
    let y0 = [2.0, 0.0, 0.0];
    // The reference: Dormand–Prince at a tight tolerance, whose steps stiffness keeps tiny.
    let reference = solve(
        &sys,
        Method::Adaptive {
            rtol: 1e-10,
            atol: 1e-12,
        },
        y0,
        100.0,
    );
    // On the slow branch y1 follows ln|y1| − y1²/2 = t/μ + ln 2 − 2 (leading order in 1/μ).
    let g = |x: f64| x.abs().ln() - x * x / 2.0;
    assert!(
        (g(reference[0]) - (0.1 + 2f64.ln() - 2.0)).abs() < 0.01,
        "{reference:?}"
    );
    let (y, st) = integrate(
        &sys,
        Method::Implicit {
            rtol: 1e-6,
            atol: 1e-9,
        },
        y0,
        100.0,
        None,
        MAX,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert!((y[0] - reference[0]).abs() < 1e-4, "{y:?} vs {reference:?}");
    assert!(st.steps < 5000, "{st:?}");
    let r = integrate(&sys, Method::Rk4 { dt: 0.01 }, y0, 100.0, None, MAX);
    assert!(matches!(r, Err(Failure::Unstable { .. })), "{r:?}");
}

#[test]
fn crumb_ode_robertson_implicit_matches_reference_and_conserves_mass() {
    let y = solve(
        &Robertson,
        Method::Implicit {
            rtol: 1e-7,
            atol: 1e-12,
        },
        [1.0, 0.0, 0.0],
        40.0,
    );
    let r = ROBERTSON_T40;
    assert!((y[0] - r[0]).abs() < 1e-5, "{y:?}");
    assert!((y[1] - r[1]).abs() < 1e-3 * r[1], "{y:?}");
    assert!((y[2] - r[2]).abs() < 1e-5, "{y:?}");
    assert!((y.iter().sum::<f64>() - 1.0).abs() < 1e-9);
    let bad = integrate(
        &Robertson,
        Method::Rk4 { dt: 0.1 },
        [1.0, 0.0, 0.0],
        40.0,
        None,
        MAX,
    );
    assert!(matches!(bad, Err(Failure::Unstable { .. })), "{bad:?}");
}

#[test]
fn crumb_ode_pendulum_energy_is_conserved() {
    let y0 = [1.0, 0.0, 0.0];
    let e0 = pendulum_energy(&y0);
    for m in [
        Method::Rk4 { dt: 0.01 },
        Method::Adaptive {
            rtol: 1e-9,
            atol: 1e-12,
        },
    ] {
        let y = solve(&Pendulum, m, y0, 50.0);
        assert!(
            (pendulum_energy(&y) - e0).abs() < 1e-7,
            "{}: {y:?}",
            m.name()
        );
    }
    let y = solve(
        &Pendulum,
        Method::Implicit {
            rtol: 1e-8,
            atol: 1e-10,
        },
        y0,
        50.0,
    );
    assert!((pendulum_energy(&y) - e0).abs() < 1e-4, "{y:?}");
}

#[test]
fn crumb_ode_lorenz_stays_bounded_and_solvers_agree_short_term() {
    for m in [
        Method::Rk4 { dt: 0.005 },
        Method::Adaptive {
            rtol: 1e-6,
            atol: 1e-9,
        },
        Method::Implicit {
            rtol: 1e-5,
            atol: 1e-8,
        },
    ] {
        let mut y = [1.0, 1.0, 1.0];
        for _ in 0..200 {
            y = solve(&Lorenz, m, y, 0.1);
            assert!(
                y[0].abs() < 30.0 && y[1].abs() < 40.0 && (0.0..60.0).contains(&y[2]),
                "{y:?}"
            );
        }
    }
    let a = solve(
        &Lorenz,
        Method::Adaptive {
            rtol: 1e-11,
            atol: 1e-12,
        },
        [1.0; 3],
        2.0,
    );
    let b = solve(&Lorenz, Method::Rk4 { dt: 1e-3 }, [1.0; 3], 2.0);
    let c = solve(
        &Lorenz,
        Method::Adaptive {
            rtol: 1e-6,
            atol: 1e-9,
        },
        [1.0; 3],
        2.0,
    );
    for i in 0..3 {
        assert!((a[i] - b[i]).abs() < 1e-5, "{a:?} {b:?}");
        assert!((a[i] - c[i]).abs() < 1e-3, "{a:?} {c:?}");
    }
}

#[test]
fn crumb_ode_global_error_shrinks_with_tolerance() {
    let exact = (-1.0f64).exp();
    let sys = Linear { lambda: -1.0 };
    for (m_loose, m_tight) in [
        (
            Method::Adaptive {
                rtol: 1e-4,
                atol: 1e-8,
            },
            Method::Adaptive {
                rtol: 1e-8,
                atol: 1e-12,
            },
        ),
        (
            Method::Implicit {
                rtol: 1e-3,
                atol: 1e-8,
            },
            Method::Implicit {
                rtol: 1e-7,
                atol: 1e-12,
            },
        ),
    ] {
        let e1 = (solve(&sys, m_loose, [1.0, 0.0, 0.0], 1.0)[0] - exact).abs();
        let e2 = (solve(&sys, m_tight, [1.0, 0.0, 0.0], 1.0)[0] - exact).abs();
        // Fifth order with local extrapolation: error ≈ tol; second order: ≈ 20 × tol.
        let k = if m_loose.name() == "adaptive" {
            1.0
        } else {
            20.0
        };
        assert!(
            e1 < k * 1e-4 * 10.0 && e2 < k * 1e-7 && e2 < e1 / 100.0,
            "{e1} {e2}"
        );
    }
}
