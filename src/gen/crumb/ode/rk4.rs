//! Classic fixed-step fourth-order Runge–Kutta (the paper's solver), with a stability guard:
//! a step beyond RK4's stability interval for the local Jacobian is reported, not taken.

use super::{axpy, finite, spectral_bound, Failure, SolveStats, System, V3};

/// RK4's stability region reaches −2.78 on the negative real axis and ±2.83i on the
/// imaginary axis; h · ρ(J) above this bound is outside it in every direction.
pub const STABILITY_LIMIT: f64 = 2.78;

/// One RK4 step of size `h` from `y`.
pub fn step(sys: &dyn System, y: &V3, h: f64) -> V3 {
    let k1 = sys.eval(y);
    let k2 = sys.eval(&axpy(y, 0.5 * h, &k1));
    let k3 = sys.eval(&axpy(y, 0.5 * h, &k2));
    let k4 = sys.eval(&axpy(y, h, &k3));
    let mut out = *y;
    for i in 0..3 {
        out[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    out
}

/// Integrates over [0, t_end] in steps of at most `dt` (the last one shortened to land on
/// t_end), checking h · ρ(J) against [`STABILITY_LIMIT`] before every step.
pub fn integrate(
    sys: &dyn System,
    y0: V3,
    t_end: f64,
    dt: f64,
    max_steps: u64,
) -> Result<(V3, SolveStats), Failure> {
    let n = (t_end / dt).ceil().max(1.0);
    if n > max_steps as f64 {
        return Err(Failure::TooManySteps {
            t: 0.0,
            steps: max_steps,
        });
    }
    let n = n as u64;
    let h = t_end / n as f64;
    let mut y = y0;
    let mut stats = SolveStats::default();
    for s in 0..n {
        let t = s as f64 * h;
        let rho = spectral_bound(&sys.jacobian(&y));
        stats.jacobians += 1;
        if h * rho > STABILITY_LIMIT {
            return Err(Failure::Unstable {
                t,
                h,
                rho,
                limit: STABILITY_LIMIT,
            });
        }
        y = step(sys, &y, h);
        stats.steps += 1;
        stats.evals += 4;
        if !finite(&y) {
            return Err(Failure::NonFinite { t, h });
        }
    }
    Ok((y, stats))
}
