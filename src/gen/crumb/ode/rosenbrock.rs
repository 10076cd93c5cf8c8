//! The L-stable Rosenbrock 2(3) method of Shampine & Reichelt (MATLAB's ode23s) for stiff
//! flows. A Rosenbrock step is a Newton iteration on an implicit Runge–Kutta stage equation,
//! linearised once with the exact Jacobian J: every stage solves (I − h·d·J) k = r, so it
//! cannot fail to converge the way a fixed-point iteration can. The second-order result is
//! L-stable; the error estimate uses a third-order companion.

use super::linalg::Lu;
use super::{axpy, finite, initial_step, Failure, SolveStats, System, Tol, V3};

/// d = 1 / (2 + √2).
const D: f64 = 0.292_893_218_813_452_5;
/// e32 = 6 + √2.
const E32: f64 = 7.414_213_562_373_095;

/// One trial step: the new state, its error estimate, f at the new state; None if singular.
fn trial(sys: &dyn System, y: &V3, f0: &V3, h: f64) -> Option<(V3, V3, V3)> {
    let j = sys.jacobian(y);
    let mut w = [[0.0; 3]; 3];
    for r in 0..3 {
        for c in 0..3 {
            w[r][c] = f64::from(u8::from(r == c)) - h * D * j[r][c];
        }
    }
    let lu = Lu::new(&w)?;
    let k1 = lu.solve(f0);
    let f1 = sys.eval(&axpy(y, 0.5 * h, &k1));
    let mut r2 = f1;
    for i in 0..3 {
        r2[i] -= k1[i];
    }
    let mut k2 = lu.solve(&r2);
    for i in 0..3 {
        k2[i] += k1[i];
    }
    let y_new = axpy(y, h, &k2);
    let f2 = sys.eval(&y_new);
    let mut r3 = [0.0; 3];
    for i in 0..3 {
        r3[i] = f2[i] - E32 * (k2[i] - f1[i]) - 2.0 * (k1[i] - f0[i]);
    }
    let k3 = lu.solve(&r3);
    let mut err = [0.0; 3];
    for i in 0..3 {
        err[i] = h / 6.0 * (k1[i] - 2.0 * k2[i] + k3[i]);
    }
    Some((y_new, err, f2))
}

/// Integrates over [0, t_end] with step control (exponent 1/3) on the scaled error.
pub fn integrate(
    sys: &dyn System,
    y0: V3,
    t_end: f64,
    tol: Tol,
    h0: Option<f64>,
    max_steps: u64,
) -> Result<(V3, SolveStats), Failure> {
    let mut stats = SolveStats {
        evals: 1,
        ..SolveStats::default()
    };
    let mut y = y0;
    let mut f = sys.eval(&y);
    let mut h = h0
        .unwrap_or_else(|| initial_step(&f, &y, tol, t_end))
        .min(t_end);
    let mut t = 0.0;
    while t < t_end {
        if stats.steps + stats.rejected >= max_steps {
            return Err(Failure::TooManySteps {
                t,
                steps: max_steps,
            });
        }
        let last = t + h >= t_end * (1.0 - 1e-12);
        let h_try = if last { t_end - t } else { h };
        if h_try <= t.abs().max(1.0) * 1e-14 {
            return Err(Failure::StepUnderflow { t, h: h_try });
        }
        stats.jacobians += 1;
        stats.evals += 2;
        let Some((y_new, e, f_new)) = trial(sys, &y, &f, h_try) else {
            h = h_try * 0.25;
            stats.rejected += 1;
            continue;
        };
        let err = if finite(&y_new) {
            tol.norm(&e, &y, &y_new)
        } else {
            f64::INFINITY
        };
        if err <= 1.0 {
            t = if last { t_end } else { t + h_try };
            y = y_new;
            f = f_new;
            stats.steps += 1;
        } else {
            stats.rejected += 1;
        }
        let factor = if err.is_finite() {
            0.8 * err.max(1e-10).powf(-1.0 / 3.0)
        } else {
            0.1
        };
        h = h_try * factor.clamp(0.1, 5.0);
    }
    if !finite(&y) {
        return Err(Failure::NonFinite { t, h });
    }
    Ok((y, stats))
}
