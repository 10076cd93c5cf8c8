//! ODE solvers for the flows that guide crumb growth: the paper's fixed-step RK4, an adaptive
//! Dormand–Prince 5(4) pair, and an L-stable Rosenbrock method for stiff flows. Every system
//! here has three components (lower-dimensional problems leave the rest at zero), so states are
//! plain arrays and a step allocates nothing.

pub mod bench;
mod dopri;
pub mod linalg;
pub mod problems;
mod rk4;
mod rosenbrock;
#[cfg(test)]
mod tests;

use serde::Serialize;
use std::fmt;

/// A state vector.
pub type V3 = [f64; 3];
/// A 3×3 matrix, row major.
pub type M3 = [[f64; 3]; 3];

/// An autonomous system y' = f(y).
pub trait System {
    /// f(y).
    fn eval(&self, y: &V3) -> V3;

    /// ∂f/∂y at y; central differences unless the system knows its Jacobian.
    fn jacobian(&self, y: &V3) -> M3 {
        numeric_jacobian(self, y)
    }
}

/// Central-difference Jacobian of `sys` at `y`.
pub fn numeric_jacobian<S: System + ?Sized>(sys: &S, y: &V3) -> M3 {
    let mut j = [[0.0; 3]; 3];
    for c in 0..3 {
        let h = 1e-6 * (1.0 + y[c].abs());
        let (mut yp, mut ym) = (*y, *y);
        yp[c] += h;
        ym[c] -= h;
        let (fp, fm) = (sys.eval(&yp), sys.eval(&ym));
        for r in 0..3 {
            j[r][c] = (fp[r] - fm[r]) / (2.0 * h);
        }
    }
    j
}

/// Which integrator, with its step or tolerances.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// Classic fixed-step RK4 (the paper's), step `dt`.
    Rk4 { dt: f64 },
    /// Dormand–Prince 5(4) with error control.
    Adaptive { rtol: f64, atol: f64 },
    /// Rosenbrock 2(3) (Shampine–Reichelt, L-stable) with error control.
    Implicit { rtol: f64, atol: f64 },
}

impl Method {
    /// The name used in scene files and reports.
    pub fn name(&self) -> &'static str {
        match self {
            Method::Rk4 { .. } => "rk4",
            Method::Adaptive { .. } => "adaptive",
            Method::Implicit { .. } => "implicit",
        }
    }
}

/// Work counters of one integration.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct SolveStats {
    pub steps: u64,
    pub rejected: u64,
    pub evals: u64,
    pub jacobians: u64,
}

/// Why an integration could not be completed honestly.
#[derive(Clone, Debug, PartialEq)]
pub enum Failure {
    /// A fixed step beyond the method's stability limit: h · ρ(J) > limit.
    Unstable {
        t: f64,
        h: f64,
        rho: f64,
        limit: f64,
    },
    /// The state became NaN or infinite.
    NonFinite { t: f64, h: f64 },
    /// The adaptive step fell below what floating point resolves.
    StepUnderflow { t: f64, h: f64 },
    /// More steps than allowed (for an explicit method: the problem is probably stiff).
    TooManySteps { t: f64, steps: u64 },
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Failure::Unstable { t, h, rho, limit } => write!(
                f,
                "step {h:e} is unstable at t = {t:e}: h·ρ(J) = {:.3e} exceeds the stability \
                 limit {limit}",
                h * rho
            ),
            Failure::NonFinite { t, h } => {
                write!(
                    f,
                    "the solution became NaN/infinite at t = {t:e} (step {h:e})"
                )
            }
            Failure::StepUnderflow { t, h } => {
                write!(f, "the step size underflowed to {h:e} at t = {t:e}")
            }
            Failure::TooManySteps { t, steps } => {
                write!(
                    f,
                    "gave up after {steps} steps at t = {t:e} (is the problem stiff?)"
                )
            }
        }
    }
}

/// Integrates y' = f(y) from `y0` over [0, `t_end`]. `h0` is the first trial step of the
/// adaptive methods (None: chosen from the problem). Fails rather than return NaN, infinity
/// or an unstable fixed-step result.
pub fn integrate(
    sys: &dyn System,
    method: Method,
    y0: V3,
    t_end: f64,
    h0: Option<f64>,
    max_steps: u64,
) -> Result<(V3, SolveStats), Failure> {
    match method {
        Method::Rk4 { dt } => rk4::integrate(sys, y0, t_end, dt, max_steps),
        Method::Adaptive { rtol, atol } => {
            dopri::integrate(sys, y0, t_end, Tol { rtol, atol }, h0, max_steps)
        }
        Method::Implicit { rtol, atol } => {
            rosenbrock::integrate(sys, y0, t_end, Tol { rtol, atol }, h0, max_steps)
        }
    }
}

/// Error tolerances of the adaptive methods.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Tol {
    pub rtol: f64,
    pub atol: f64,
}

impl Tol {
    /// Max-norm of the error `e` scaled by atol + rtol · max(|y|, |y_new|).
    pub fn norm(&self, e: &V3, y: &V3, y_new: &V3) -> f64 {
        (0..3)
            .map(|i| e[i].abs() / (self.atol + self.rtol * y[i].abs().max(y_new[i].abs())))
            .fold(0.0, f64::max)
    }
}

/// A first trial step (Hairer, Nørsett & Wanner's heuristic, simplified).
pub(crate) fn initial_step(f0: &V3, y0: &V3, tol: Tol, t_end: f64) -> f64 {
    let zero = [0.0; 3];
    let d0 = tol.norm(y0, y0, &zero).max(1e-5);
    let d1 = tol.norm(f0, y0, &zero).max(1e-5);
    let h = 0.01 * d0 / d1;
    h.min(t_end).max(t_end * 1e-12)
}

/// Bound on the spectral radius of `j`: the least of the 1-, ∞- and Frobenius norms.
pub fn spectral_bound(j: &M3) -> f64 {
    let inf = j
        .iter()
        .map(|r| r.iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let one = (0..3)
        .map(|c| (0..3).map(|r| j[r][c].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let fro = j.iter().flatten().map(|x| x * x).sum::<f64>().sqrt();
    inf.min(one).min(fro)
}

/// y + s · k.
#[inline]
pub(crate) fn axpy(y: &V3, s: f64, k: &V3) -> V3 {
    [y[0] + s * k[0], y[1] + s * k[1], y[2] + s * k[2]]
}

/// True when every component is finite.
#[inline]
pub(crate) fn finite(y: &V3) -> bool {
    y.iter().all(|x| x.is_finite())
}
