//! Test problems with known behaviour, shared by the unit tests and `miga ode-bench`.

use super::{System, M3, V3};

/// y' = λ y (first component only); exact solution y0 · e^{λt}.
pub struct Linear {
    pub lambda: f64,
}

impl System for Linear {
    fn eval(&self, y: &V3) -> V3 {
        [self.lambda * y[0], 0.0, 0.0]
    }
    fn jacobian(&self, _y: &V3) -> M3 {
        [[self.lambda, 0.0, 0.0], [0.0; 3], [0.0; 3]]
    }
}

/// Van der Pol as in MATLAB's vdp1000: y1' = y2, y2' = μ(1 − y1²) y2 − y1. Stiff for large
/// μ; the relaxation oscillation has period ≈ (3 − 2 ln 2) μ.
pub struct VanDerPol {
    pub mu: f64,
}

impl System for VanDerPol {
    fn eval(&self, y: &V3) -> V3 {
        [y[1], self.mu * (1.0 - y[0] * y[0]) * y[1] - y[0], 0.0]
    }
    fn jacobian(&self, y: &V3) -> M3 {
        let m = self.mu;
        [
            [0.0, 1.0, 0.0],
            [-2.0 * m * y[0] * y[1] - 1.0, m * (1.0 - y[0] * y[0]), 0.0],
            [0.0; 3],
        ]
    }
}

/// Robertson's chemical kinetics (Hairer & Wanner's stiff test problem).
pub struct Robertson;

impl System for Robertson {
    fn eval(&self, y: &V3) -> V3 {
        let a = 0.04 * y[0];
        let b = 1e4 * y[1] * y[2];
        let c = 3e7 * y[1] * y[1];
        [-a + b, a - b - c, c]
    }
    fn jacobian(&self, y: &V3) -> M3 {
        [
            [-0.04, 1e4 * y[2], 1e4 * y[1]],
            [0.04, -1e4 * y[2] - 6e7 * y[1], -1e4 * y[1]],
            [0.0, 6e7 * y[1], 0.0],
        ]
    }
}

/// Robertson's solution at t = 40 (Hairer & Wanner, Solving ODEs II, reference values).
pub const ROBERTSON_T40: V3 = [0.715_827_068_7, 9.185_534_764e-6, 0.284_163_745_7];

/// The pendulum x' = y, y' = −sin x (z' = 0); energy y²/2 − cos x is conserved.
pub struct Pendulum;

impl System for Pendulum {
    fn eval(&self, y: &V3) -> V3 {
        [y[1], -y[0].sin(), 0.0]
    }
    fn jacobian(&self, y: &V3) -> M3 {
        [[0.0, 1.0, 0.0], [-y[0].cos(), 0.0, 0.0], [0.0; 3]]
    }
}

/// The pendulum's energy.
pub fn pendulum_energy(y: &V3) -> f64 {
    0.5 * y[1] * y[1] - y[0].cos()
}

/// Lorenz (σ = 10, ρ = 28, β = 8/3).
pub struct Lorenz;

impl System for Lorenz {
    fn eval(&self, y: &V3) -> V3 {
        [
            10.0 * (y[1] - y[0]),
            y[0] * (28.0 - y[2]) - y[1],
            y[0] * y[1] - 8.0 / 3.0 * y[2],
        ]
    }
    fn jacobian(&self, y: &V3) -> M3 {
        [
            [-10.0, 10.0, 0.0],
            [28.0 - y[2], -1.0, -y[0]],
            [y[1], y[0], -8.0 / 3.0],
        ]
    }
}

/// A named problem with its initial value, horizon and (when known) exact end value.
pub struct Problem {
    pub name: &'static str,
    pub system: Box<dyn System>,
    pub y0: V3,
    pub t_end: f64,
    pub exact: Option<V3>,
    /// Whether explicit methods are expected to be unstable or hopelessly slow on it.
    pub stiff: bool,
}

/// The problems of `miga ode-bench`.
pub fn bench_problems() -> Vec<Problem> {
    vec![
        Problem {
            name: "linear(lambda=-1e4)",
            system: Box::new(Linear { lambda: -1e4 }),
            y0: [1.0, 0.0, 0.0],
            t_end: 1e-3,
            exact: Some([(-10.0f64).exp(), 0.0, 0.0]),
            stiff: true,
        },
        Problem {
            name: "vanderpol(mu=1000)",
            system: Box::new(VanDerPol { mu: 1000.0 }),
            y0: [2.0, 0.0, 0.0],
            t_end: 300.0,
            exact: None,
            stiff: true,
        },
        Problem {
            name: "robertson",
            system: Box::new(Robertson),
            y0: [1.0, 0.0, 0.0],
            t_end: 40.0,
            exact: Some(ROBERTSON_T40),
            stiff: true,
        },
        Problem {
            name: "pendulum",
            system: Box::new(Pendulum),
            y0: [1.0, 0.0, 0.0],
            t_end: 20.0,
            exact: None,
            stiff: false,
        },
        Problem {
            name: "lorenz",
            system: Box::new(Lorenz),
            y0: [1.0, 1.0, 1.0],
            t_end: 2.0,
            exact: None,
            stiff: false,
        },
    ]
}
