//! `miga profile`'s part for light inside the crumb: on a scene with a sky or multiple
//! scattering, extra runs that vary the occlusion and scattering grids one at a time around
//! the scene's, each pass's cost model on the work its grid implies (nodes × directions,
//! times the propagated orders for the scatter pass), each run's share of its frame, and,
//! with `--golden`, each run's error against the golden.

use super::super::golden::{self, Golden, GoldenError};
use super::super::measure::{Measured, Reference};
use super::fit;
use miga::gpu::renderer::Renderer;
use miga::model::scene::{ScatterMethod, Scattering, Scene};
use serde::Serialize;
use serde_json::json;

/// One run of the scattering passes.
#[derive(Serialize)]
pub struct ScatterRun {
    pub scatter_method: &'static str,
    pub scatter_res: u32,
    pub scatter_dirs: u32,
    pub scatter_orders: u32,
    pub occlusion_res: u32,
    pub occlusion_dirs: u32,
    /// Occlusion work: occlusion nodes × directions (0 without a sky).
    pub occlusion_work: f64,
    /// Scatter work: nodes × directions × propagated orders (× scatter_hop for the
    /// ordinates; 0 without multiple scattering
    /// or for the octaves, which march no directions).
    pub scatter_work: f64,
    pub occlusion_ms: f64,
    pub scatter_ms: f64,
    /// (occlusion + scatter) / the frame.
    pub fraction: f64,
    #[serde(flatten)]
    pub measured: Measured,
    pub golden: Option<GoldenError>,
}

/// Whether `scene` runs either pass.
pub fn applies(scene: &Scene) -> bool {
    scene.sky.active() || scene.render.scattering == Scattering::Multiple
}

/// The scene's grids, then each of resolution, directions and occlusion resolution varied
/// alone (the work terms must vary apart for the fits).
fn configurations(scene: &Scene) -> Vec<Scene> {
    let r = &scene.render;
    let (res, dirs, occ, odirs) = (
        r.scatter_res,
        r.scatter_dirs,
        r.occlusion_res,
        r.occlusion_dirs,
    );
    let mut out = Vec::new();
    for (res, dirs, occ, odirs) in [
        (res, dirs, occ, odirs),
        (res * 3 / 2, dirs, occ, odirs),
        (res, dirs * 2, occ, odirs),
        (res, dirs / 2, occ / 2, odirs / 2),
    ] {
        let mut s = scene.clone();
        s.render.scatter_res = res.max(2);
        s.render.scatter_dirs = dirs.max(1);
        s.render.occlusion_res = occ.max(2);
        s.render.occlusion_dirs = odirs.max(1);
        if s.validate().is_ok() {
            out.push(s);
        }
    }
    out
}

fn work(s: &Scene) -> (f64, f64) {
    let r = &s.render;
    let cube = |n: u32| f64::from(n).powi(3);
    let occlusion = if s.sky.active() {
        cube(r.occlusion_res) * f64::from(r.occlusion_dirs)
    } else {
        0.0
    };
    let multiple =
        r.scattering == Scattering::Multiple && r.scatter_method != ScatterMethod::Octaves;
    // The ordinates integrate `scatter_hop` slices per voxel and direction; the transfer's
    // march length per voxel is the fit's slope.
    let hop = match r.scatter_method {
        ScatterMethod::Ordinates => f64::from(r.scatter_hop),
        _ => 1.0,
    };
    let scatter = if multiple {
        cube(r.scatter_res) * f64::from(r.scatter_dirs) * f64::from(r.scatter_orders - 1) * hop
    } else {
        0.0
    };
    (occlusion, scatter)
}

/// Runs the configurations, prints them and the passes' cost models; their JSON.
pub fn run(
    renderer: &mut Renderer,
    scene: &Scene,
    frames: u32,
    reference: &Reference,
    golden: Option<&Golden>,
) -> miga::Result<serde_json::Value> {
    let mut runs = Vec::new();
    for s in configurations(scene) {
        let (measured, golden) = golden::measure(renderer, &s, frames, reference, golden)?;
        let pass = |name: &str| {
            measured
                .passes
                .iter()
                .filter(|p| p.name == name)
                .map(|p| p.gpu_ms)
                .sum::<f64>()
        };
        let (occlusion_work, scatter_work) = work(&s);
        let r = &s.render;
        let run = ScatterRun {
            scatter_method: r.scatter_method.name(),
            scatter_res: r.scatter_res,
            scatter_dirs: r.scatter_dirs,
            scatter_orders: r.scatter_orders,
            occlusion_res: r.occlusion_res,
            occlusion_dirs: r.occlusion_dirs,
            occlusion_work,
            scatter_work,
            occlusion_ms: pass("occlusion"),
            scatter_ms: pass("scatter"),
            fraction: measured.scatter_ms / measured.total_gpu_ms.max(1e-9),
            measured,
            golden,
        };
        eprintln!(
            "miga: scattering {} res {:>3} dirs {:>3} orders {} occlusion {:>3} / {:>3}: occlusion \
             {:>9.2} ms, scatter {:>9.2} ms, {:.1}% of {:.2} ms{}",
            run.scatter_method,
            run.scatter_res,
            run.scatter_dirs,
            run.scatter_orders,
            run.occlusion_res,
            run.occlusion_dirs,
            run.occlusion_ms,
            run.scatter_ms,
            100.0 * run.fraction,
            run.measured.total_gpu_ms,
            run.golden
                .map_or(String::new(), |e| format!("; golden: {}", e.line()))
        );
        runs.push(run);
    }
    let model = |name: &str, x: &dyn Fn(&ScatterRun) -> f64, y: &dyn Fn(&ScatterRun) -> f64| {
        let xs: Vec<Vec<f64>> = runs.iter().map(|r| vec![x(r)]).collect();
        let ys: Vec<f64> = runs.iter().map(y).collect();
        let (c, r2) = fit(&xs, &ys).filter(|_| xs.iter().any(|r| r[0] > 0.0))?;
        eprintln!(
            "miga: {name} pass ≈ {:.2} ms + {:.3} ns per node·direction{} (R² {r2:.4}, {} runs)",
            c[0],
            c[1] * 1e6,
            if name == "scatter" { "·order" } else { "" },
            runs.len()
        );
        Some(json!({ "intercept_ms": c[0], "ns_per_unit": c[1] * 1e6, "r2": r2 }))
    };
    let occlusion = model("occlusion", &|r| r.occlusion_work, &|r| r.occlusion_ms);
    let scatter = model("scatter", &|r| r.scatter_work, &|r| r.scatter_ms);
    Ok(json!({
        "runs": runs,
        "cost_model": { "occlusion": occlusion, "scatter": scatter },
    }))
}
