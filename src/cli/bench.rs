//! `miga bench`: GPU time per pass and error against the reference for a scene; with
//! `--compare`, naive against precomputed shadows on the same scene and settings, in one run,
//! with the shadowless frame, so that each method's shadow work (its frame less that one) is
//! compared too; on a scene with multiple scattering, also its other scattering method and
//! single scattering, so the scattering and occlusion passes' cost and error are compared.
//! `--golden` measures the error against a golden image (e.g. a Mitsuba 3 golden) instead of
//! the CPU reference: mean bias and RMSE over the golden's noise. `--paper` reruns the paper's Tables 1 and 2 instead (see `paper.rs`).

use super::common::{load_volume, open_context, SceneArgs};
use super::golden::{GoldenArgs, GoldenError};
use super::measure::{measure_with_frame, method_label, MeasureArgs, Measured, Reference};
use super::trace::{volume_phase, TraceArgs};
use miga::gpu::renderer::Renderer;
use miga::io::trace::Trace;
use miga::model::scene::{
    LightMethod, OcclusionMethod, ScatterMethod, ScatterPhase, Scattering, Scene, ShadowMode,
};
use serde_json::json;

/// Arguments of `miga bench`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub scene: SceneArgs,
    #[command(flatten)]
    pub measure: MeasureArgs,
    /// Run naive and precomputed shadows side by side.
    #[arg(long)]
    pub compare: bool,
    /// Primary steps (overrides [render] steps).
    #[arg(long)]
    pub steps: Option<u32>,
    /// How the precomputed light volume is filled (overrides [render] light_method).
    #[arg(long, value_parser = crate::cli::common::named::<LightMethod>())]
    pub light_method: Option<LightMethod>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Rerun the paper's Table 1 (the six presets, fps) and Table 2 (primary against shadow
    /// time at 128 and 256 steps) on this device, beside its GTX 480 figures; 1440x990 unless
    /// --width/--height say otherwise.
    #[arg(long, conflicts_with_all = ["compare", "trace", "steps"])]
    pub paper: bool,
    /// Compare the density formats (f32, r16f, r16, r8): time, error against the reference
    /// and against the f32 frame, with and without shadows (see docs/real-scale.md).
    #[arg(long, conflicts_with_all = ["compare", "paper", "trace"])]
    pub formats: bool,
    /// With --formats: also measure these light-volume resolutions (comma-separated).
    #[arg(long, value_delimiter = ',', requires = "formats")]
    pub light_res_list: Vec<u32>,
    /// With --formats: also measure these primary step counts (comma-separated).
    #[arg(long, value_delimiter = ',', requires = "formats")]
    pub steps_list: Vec<u32>,
    #[command(flatten)]
    pub trace: TraceArgs,
    #[command(flatten)]
    pub golden: GoldenArgs,
}

/// The frames `bench` measures, each with its label: the scene's shadow mode, or with
/// `--compare` naive, precomputed and no shadows, and on a multiple-scattering scene the
/// other scattering methods and single scattering (with the scene's shadows), and with a sky
/// the other occlusion method.
fn runs(scene: &Scene, compare: bool) -> Vec<(String, Scene)> {
    let with = |f: &dyn Fn(&mut Scene)| {
        let mut s = scene.clone();
        f(&mut s);
        s
    };
    if !compare {
        return vec![(scene.render.shadows.name().to_string(), scene.clone())];
    }
    // The shadowless frame too: what each shadow method adds to it is its shadow work.
    let mut runs: Vec<(String, Scene)> =
        [ShadowMode::Naive, ShadowMode::Precomputed, ShadowMode::None]
            .into_iter()
            .map(|mode| (mode.name().to_string(), with(&|s| s.render.shadows = mode)))
            .collect();
    if scene.render.scattering == Scattering::Multiple {
        let others = [
            ScatterMethod::Transfer,
            ScatterMethod::Ordinates,
            ScatterMethod::Octaves,
        ]
        .into_iter()
        .filter(|&m| m != scene.render.scatter_method);
        for other in others {
            runs.push((
                format!("multiple_{}", other.name()),
                with(&|s| s.render.scatter_method = other),
            ));
        }
        // With g ≠ 0, the scene's method with its other phase treatments (the last event's
        // quadrupole, P1 throughout, isotropic orders).
        let method = scene.render.scatter_method;
        if scene.material.phase_g != 0.0 && method != ScatterMethod::Octaves {
            let phases = [ScatterPhase::P2, ScatterPhase::P1, ScatterPhase::Isotropic]
                .into_iter()
                .filter(|&p| p != scene.render.scatter_phase);
            for phase in phases {
                runs.push((
                    format!("multiple_{}_{}", method.name(), phase.name()),
                    with(&|s| s.render.scatter_phase = phase),
                ));
            }
        }
        runs.push((
            "single".to_string(),
            with(&|s| s.render.scattering = Scattering::Single),
        ));
    }
    // With a sky, the occlusion volume by the other method on the same grid.
    if scene.sky.active() {
        let other = match scene.render.occlusion_method {
            OcclusionMethod::March => OcclusionMethod::Sweep,
            OcclusionMethod::Sweep => OcclusionMethod::March,
        };
        runs.push((
            format!("occlusion_{}", other.name()),
            with(&|s| s.render.occlusion_method = other),
        ));
    }
    runs
}

/// Runs `miga bench`.
pub fn run(args: Args) -> anyhow::Result<()> {
    if args.paper {
        return super::paper::run(&args);
    }
    if args.formats {
        return super::formats::run(&args);
    }
    args.trace.check()?;
    let mut trace = Trace::new();
    let mut scene = args.scene.load()?;
    args.measure.apply(&mut scene)?;
    scene.render.steps = args.steps.unwrap_or(scene.render.steps);
    let r = &mut scene.render;
    r.light_method = args.light_method.unwrap_or(r.light_method);
    scene.validate()?;
    let volume = trace.time(volume_phase(&scene), || {
        load_volume(&mut scene, &args.scene)
    })?;
    let ctx = trace.time("open device", || open_context(&args.scene))?;
    let debug = ctx.debug_state();
    let golden = args.golden.load(scene.image.width, scene.image.height)?;
    // Against a golden the CPU reference is not needed (and on a physically lit scene slow).
    let reference = match &golden {
        Some(_) => Reference::empty(),
        None => trace.time("reference", || {
            Reference::new(&scene, &volume, args.measure.pixels)
        }),
    };
    let runs = runs(&scene, args.compare);
    let mut results: Vec<(String, Measured)> = Vec::new();
    let mut errors: Vec<(String, GoldenError)> = Vec::new();
    {
        let mut renderer = trace.time("create renderer", || Renderer::new(&ctx, &volume))?;
        renderer.set_trace(trace);
        let bar = super::progress::Bar::counting("bench", runs.len());
        for (label, s) in runs {
            let s = match &golden {
                Some(g) => g.supersampled(&s),
                None => s,
            };
            let (mut m, frame) =
                measure_traced(&mut renderer, &s, args.measure.frames, &reference)?;
            bar.inc();
            let error = match (&golden, &frame) {
                (Some(g), Some(f)) => {
                    let e = g.judge(&mut m, &f.rgba);
                    errors.push((label.clone(), e));
                    e.line()
                }
                _ => format!("RMSE {:.5}  max {:.4}", m.rmse, m.max_err),
            };
            bar.note(&format!(
                "miga: {label:<27} ({:<5}) {:>10.2} ms  {error}",
                method_label(&s),
                m.total_gpu_ms,
            ));
            for p in &m.passes {
                bar.note(&format!("    {:<14} {:>10.2} ms", p.name, p.gpu_ms));
            }
            if m.scatter_ms > 0.0 {
                bar.note(&format!(
                    "    occlusion + scatter: {:.1}% of the frame",
                    100.0 * m.scatter_ms / m.total_gpu_ms.max(1e-9)
                ));
            }
            results.push((label, m));
        }
        trace = renderer.take_trace().unwrap_or_default();
    }
    let device = ctx.device_name.clone();
    drop(ctx);
    if debug.errors() > 0 {
        return Err(miga::Error::Validation(debug.errors()).into());
    }
    args.trace.write(&trace, "miga bench")?;
    let r = &scene.render;
    let mut value = json!({
        "device": device,
        "width": scene.image.width,
        "height": scene.image.height,
        "steps": r.steps,
        "shadow_steps": r.shadow_steps,
        "light_res": r.light_res,
        "light_format": r.light_format,
        "light_method": scene.light_method().name(),
        "frames": args.measure.frames,
        "reference_pixels": reference.pixels.len(),
        "reference_seconds": reference.seconds,
    });
    for (name, m) in &results {
        value[name] = serde_json::to_value(m)?;
        value[name]["scatter_fraction"] = json!(m.scatter_ms / m.total_gpu_ms.max(1e-9));
    }
    if let Some(g) = &golden {
        value["golden"] = json!({
            "path": g.path,
            "supersample": g.supersample,
        });
        for (name, e) in &errors {
            value[name]["golden"] = serde_json::to_value(e)?;
        }
    }
    if let [(_, naive), (_, pre), (_, none), ..] = &results[..] {
        let speedup = naive.total_gpu_ms / pre.total_gpu_ms.max(1e-9);
        let fraction = pre.light_ms / pre.total_gpu_ms.max(1e-9);
        value["speedup"] = json!(speedup);
        value["light_pass_fraction"] = json!(fraction);
        // Shadow work: each shadowed frame less the shadowless one (the march's own cost).
        let shadow = |m: &Measured| (m.total_gpu_ms - none.total_gpu_ms).max(0.0);
        let (naive_shadow, pre_shadow) = (shadow(naive), shadow(pre));
        value["naive"]["shadow_ms"] = json!(naive_shadow);
        value["precomputed"]["shadow_ms"] = json!(pre_shadow);
        let shadow_speedup = naive_shadow / pre_shadow.max(1e-9);
        value["shadow_speedup"] = json!(shadow_speedup);
        eprintln!(
            "miga: shadow work (frame − shadowless frame): naive {naive_shadow:.1} ms, \
             precomputed {pre_shadow:.1} ms, {shadow_speedup:.2}x"
        );
        let verdict = if speedup >= 1.0 {
            format!("precomputed is {speedup:.2}x faster than naive")
        } else {
            format!("precomputed is {:.2}x slower than naive", 1.0 / speedup)
        };
        eprintln!(
            "miga: {verdict}; light pass {:.1}% of its frame",
            100.0 * fraction
        );
    }
    if args.json {
        println!("{value}");
    }
    Ok(())
}

/// [`measure_with_frame`], with the frames it rendered tagged in the renderer's trace: the shadow mode,
/// and `warm_up` true on the first (untimed) one.
fn measure_traced(
    renderer: &mut Renderer,
    scene: &Scene,
    frames: u32,
    reference: &Reference,
) -> miga::Result<(Measured, Option<miga::gpu::renderer::Frame>)> {
    let from = renderer.trace_mut().map_or(0, |t| t.frames_recorded());
    let measured = measure_with_frame(renderer, scene, frames, reference)?;
    if let Some(trace) = renderer.trace_mut() {
        let mode = scene.render.shadows.name();
        trace.tag_frames(from, |i| json!({ "mode": mode, "warm_up": i == 0 }));
    }
    Ok(measured)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `--compare`'s labels for `s` hold every one of `present` and none that `absent` picks.
    fn assert_rows(s: &Scene, present: &[&str], absent: impl Fn(&str) -> bool) {
        let labels: Vec<String> = runs(s, true).into_iter().map(|r| r.0).collect();
        for key in present {
            assert!(labels.iter().any(|l| l == key), "{key}: {labels:?}");
        }
        assert!(!labels.iter().any(|l| absent(l)), "{labels:?}");
    }

    /// With g ≠ 0, `--compare`'s phase rows are the scene's own method's (the transfer's or
    /// the ordinates'), each phase treatment but the scene's; the octaves have none.
    #[test]
    fn phase_rows_follow_the_scenes_method() {
        let mut s = Scene::builtin_default();
        s.material.diffuse = 1.0;
        s.material.phase_g = 0.5;
        s.render.scattering = Scattering::Multiple;
        s.render.scatter_method = ScatterMethod::Transfer;
        let transfer = [
            "multiple_transfer_p1",
            "multiple_transfer_isotropic",
            "multiple_ordinates",
        ];
        assert_rows(&s, &transfer, |l| l == "multiple_transfer_p2");
        s.render.scatter_method = ScatterMethod::Ordinates;
        let ordinates = [
            "multiple_ordinates_p1",
            "multiple_ordinates_isotropic",
            "multiple_transfer",
        ];
        assert_rows(&s, &ordinates, |l| l.starts_with("multiple_transfer_"));
        s.render.scatter_method = ScatterMethod::Octaves;
        assert_rows(&s, &[], |l| l.ends_with("_p1"));
        s.material.phase_g = 0.0;
        s.render.scatter_method = ScatterMethod::Transfer;
        assert_rows(&s, &[], |l| l.ends_with("_p1"));
    }
}
