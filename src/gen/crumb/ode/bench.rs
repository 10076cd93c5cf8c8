//! Work–precision measurements: for each solver and test problem, the error against a tight
//! reference versus wall time, over a ladder of steps or tolerances.

use super::problems::{bench_problems, Problem};
use super::{integrate, Method, V3};
use serde::Serialize;
use std::time::Instant;

/// One solver run on one problem.
#[derive(Clone, Debug, Serialize)]
pub struct BenchRow {
    pub problem: String,
    pub solver: String,
    /// "dt=…" or "rtol=…".
    pub setting: String,
    /// Max over components of |y − y_ref| / max(|y_ref|, 1e-8 · ‖y_ref‖∞); None if failed.
    pub error: Option<f64>,
    /// Mean wall time of one integration.
    pub seconds: f64,
    pub steps: u64,
    pub evals: u64,
    /// "ok", or why the run failed (instability, step limit).
    pub status: String,
}

const MAX_STEPS: u64 = 5_000_000;

/// The reference end value: exact where known, else Dormand–Prince at rtol 1e-12.
fn reference(p: &Problem) -> Option<V3> {
    p.exact.or_else(|| {
        let m = Method::Adaptive {
            rtol: 1e-12,
            atol: 1e-14,
        };
        integrate(p.system.as_ref(), m, p.y0, p.t_end, None, 50_000_000)
            .ok()
            .map(|r| r.0)
    })
}

fn rel_error(y: &V3, r: &V3) -> f64 {
    let scale = r.iter().fold(0.0f64, |m, x| m.max(x.abs())) * 1e-8 + 1e-300;
    (0..3)
        .map(|i| (y[i] - r[i]).abs() / r[i].abs().max(scale))
        .fold(0.0, f64::max)
}

/// The step and tolerance ladders, scaled by `quick` (fewer, cheaper settings for tests).
fn methods(t_end: f64, quick: bool) -> Vec<(Method, String)> {
    let mut out = Vec::new();
    let (dts, tols): (&[f64], &[f64]) = if quick {
        (&[0.5, 1e-3], &[1e-3, 1e-6])
    } else {
        (
            &[1e-2, 1e-3, 1e-4, 1e-5],
            &[1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8],
        )
    };
    for &f in dts {
        let dt = t_end * f;
        out.push((Method::Rk4 { dt }, format!("dt={dt:.1e}")));
    }
    for &rtol in tols {
        out.push((
            Method::Adaptive {
                rtol,
                atol: rtol * 1e-3,
            },
            format!("rtol={rtol:.0e}"),
        ));
    }
    for &rtol in tols {
        out.push((
            Method::Implicit {
                rtol,
                atol: rtol * 1e-3,
            },
            format!("rtol={rtol:.0e}"),
        ));
    }
    out
}

/// Runs the work–precision table. `quick` uses a short ladder. `progress` receives the
/// fraction of the problems' runs done so far.
pub fn run(quick: bool, progress: &mut dyn FnMut(f32)) -> Vec<BenchRow> {
    let mut rows = Vec::new();
    let problems = bench_problems();
    let total = problems.len().max(1) as f32;
    for (i, p) in problems.iter().enumerate() {
        progress(i as f32 / total);
        let Some(r) = reference(p) else { continue };
        let ladder = methods(p.t_end, quick);
        let n = ladder.len() as f32;
        for (j, (m, setting)) in ladder.into_iter().enumerate() {
            rows.push(measure(p, m, setting, &r));
            progress((i as f32 + (j + 1) as f32 / n) / total);
        }
    }
    progress(1.0);
    rows
}

fn measure(p: &Problem, m: Method, setting: String, r: &V3) -> BenchRow {
    let start = Instant::now();
    let mut runs = 0u32;
    let mut last = integrate(p.system.as_ref(), m, p.y0, p.t_end, None, MAX_STEPS);
    runs += 1;
    while last.is_ok() && start.elapsed().as_secs_f64() < 0.02 && runs < 1000 {
        last = integrate(p.system.as_ref(), m, p.y0, p.t_end, None, MAX_STEPS);
        runs += 1;
    }
    let seconds = start.elapsed().as_secs_f64() / f64::from(runs);
    let (error, steps, evals, status) = match last {
        Ok((y, s)) => (Some(rel_error(&y, r)), s.steps, s.evals, "ok".to_string()),
        Err(f) => (None, 0, 0, f.to_string()),
    };
    BenchRow {
        problem: p.name.into(),
        solver: m.name().into(),
        setting,
        error,
        seconds,
        steps,
        evals,
        status,
    }
}

#[cfg(test)]
mod tests;
