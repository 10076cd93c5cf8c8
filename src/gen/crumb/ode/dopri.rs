//! Dormand–Prince 5(4): the explicit embedded pair behind MATLAB's ode45 and SciPy's RK45,
//! with local extrapolation (the fifth-order result is kept) and the first-same-as-last trick.

use super::{axpy, finite, initial_step, Failure, SolveStats, System, Tol, V3};

const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// Fifth-order weights minus fourth-order weights.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// One trial step: the new state, its error estimate, and f at the new state.
fn trial(sys: &dyn System, y: &V3, f0: &V3, h: f64) -> (V3, V3, V3) {
    let mut k = [[0.0; 3]; 7];
    k[0] = *f0;
    for s in 1..7 {
        let mut ys = *y;
        for (j, kj) in k.iter().enumerate().take(s) {
            ys = axpy(&ys, h * A[s][j], kj);
        }
        if s == 6 {
            // Row 7 of A is the fifth-order solution (FSAL).
            let f = sys.eval(&ys);
            k[6] = f;
            let mut err = [0.0; 3];
            for (e, kj) in E.iter().zip(k.iter()) {
                err = axpy(&err, h * e, kj);
            }
            return (ys, err, f);
        }
        k[s] = sys.eval(&ys);
    }
    unreachable!("the loop returns at stage 7")
}

/// Integrates over [0, t_end] with step control on the max-norm of the scaled error.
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
        let (y_new, e, f_new) = trial(sys, &y, &f, h_try);
        stats.evals += 6;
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
            0.9 * err.max(1e-10).powf(-0.2)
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
