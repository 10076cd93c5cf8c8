//! `miga profile`: the paper's Table 2 for miga (time of the primary rays and of the shadow
//! work per method at 128 and 256 steps) and a least-squares cost model
//! time ≈ a + b · primary + c · secondary + d · light-volume samples, with its R².
//! Sample counts come from the GPU counters of an extra, untimed frame (the sweep's light-volume
//! samples from the CPU replay in `miga::reference::SampleCounts`, which its shader does not count).

use super::common::{load_volume, open_context, SceneArgs};
use super::measure::{measure, method_label, MeasureArgs, Measured, Reference};
use miga::reference::{Model, SampleCounts};
use miga::renderer::Renderer;
use miga::scene::{LightMethod, Scene, ShadowMode};
use serde::Serialize;
use serde_json::json;

/// Arguments of `miga profile`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub scene: SceneArgs,
    #[command(flatten)]
    pub measure: MeasureArgs,
    /// For the sweep's CPU-replayed light-volume samples: every n-th voxel row (scaled up).
    #[arg(long, default_value_t = 4)]
    pub count_stride: u32,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct Run {
    method: &'static str,
    steps: u32,
    #[serde(flatten)]
    measured: Measured,
    samples: SampleCounts,
}

/// Least squares of y on the columns of x (with an intercept first); coefficients and R².
fn fit(x: &[[f64; 3]], y: &[f64]) -> Option<([f64; 4], f64)> {
    let rows: Vec<[f64; 4]> = x.iter().map(|r| [1.0, r[0], r[1], r[2]]).collect();
    // Columns are scaled to unit maximum so the normal equations stay well conditioned.
    let scale: [f64; 4] = std::array::from_fn(|j| {
        rows.iter()
            .map(|r| r[j].abs())
            .fold(0.0, f64::max)
            .max(1e-30)
    });
    let mut a = [[0.0f64; 5]; 4];
    for (r, &yi) in rows.iter().zip(y) {
        for i in 0..4 {
            for j in 0..4 {
                a[i][j] += r[i] / scale[i] * r[j] / scale[j];
            }
            a[i][4] += r[i] / scale[i] * yi;
        }
    }
    for (i, row) in a.iter_mut().enumerate() {
        row[i] += 1e-12; // a column of zeros (no such samples) gets coefficient 0
    }
    for col in 0..4 {
        let pivot = (col..4).max_by(|&p, &q| a[p][col].abs().total_cmp(&a[q][col].abs()))?;
        a.swap(col, pivot);
        if a[col][col].abs() < 1e-300 {
            return None;
        }
        for row in 0..4 {
            if row != col {
                let f = a[row][col] / a[col][col];
                let pivot_row = a[col];
                for (x, p) in a[row].iter_mut().zip(pivot_row).skip(col) {
                    *x -= f * p;
                }
            }
        }
    }
    let coef: [f64; 4] = std::array::from_fn(|i| a[i][4] / a[i][i] / scale[i]);
    let mean = y.iter().sum::<f64>() / y.len() as f64;
    let (mut ss_res, mut ss_tot) = (0.0, 0.0);
    for (r, &yi) in rows.iter().zip(y) {
        let pred: f64 = (0..4).map(|j| coef[j] * r[j]).sum();
        ss_res += (yi - pred).powi(2);
        ss_tot += (yi - mean).powi(2);
    }
    Some((coef, 1.0 - ss_res / ss_tot.max(1e-30)))
}

/// Samples of one frame of `s`: counted exactly on the GPU in an extra, untimed frame (the
/// counters' atomics stay out of the timed ones), except the sweep's light-volume samples,
/// which its shader does not count: those come from the CPU replay of its loops.
fn count_samples(
    renderer: &mut Renderer,
    s: &Scene,
    volume: &miga::vol::Volume,
    stride: u32,
) -> miga::Result<SampleCounts> {
    renderer.set_count_samples(true);
    renderer.invalidate_light();
    let frame = renderer.render(s);
    renderer.set_count_samples(false);
    let gpu = frame?.samples.unwrap_or_default();
    let light_volume = if s.render.light_method == LightMethod::Sweep
        && s.render.shadows == ShadowMode::Precomputed
    {
        Model::new(s, volume).sample_counts(s, stride).light_volume
    } else {
        gpu.light_volume as f64
    };
    Ok(SampleCounts {
        primary: gpu.primary as f64,
        secondary: gpu.shadow as f64,
        light_volume,
    })
}

/// Runs `miga profile`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let mut scene = args.scene.load()?;
    args.measure.apply(&mut scene)?;
    let volume = load_volume(&scene, &args.scene)?;
    let ctx = open_context(&args.scene)?;
    let debug = ctx.debug_state();
    let reference = Reference::new(&scene, &volume, args.measure.pixels.min(256))?;
    let methods = [
        (ShadowMode::None, LightMethod::March),
        (ShadowMode::Naive, LightMethod::March),
        (ShadowMode::Precomputed, LightMethod::March),
        (ShadowMode::Precomputed, LightMethod::Sweep),
    ];
    let mut runs = Vec::new();
    {
        let mut renderer = Renderer::new(&ctx, &volume)?;
        for steps in [64u32, 128, 256] {
            for (mode, method) in methods {
                let mut s: Scene = scene.clone();
                s.render.steps = steps;
                s.render.shadows = mode;
                s.render.light_method = method;
                if s.validate().is_err() {
                    continue;
                }
                let measured = measure(&mut renderer, &s, args.measure.frames, &reference)?;
                let samples = count_samples(&mut renderer, &s, &volume, args.count_stride)?;
                eprintln!(
                    "miga: {:<6} {:>4} steps {:>10.2} ms  ({:.3e} primary, {:.3e} secondary, {:.3e} light-volume samples)",
                    method_label(&s), steps, measured.total_gpu_ms,
                    samples.primary, samples.secondary, samples.light_volume
                );
                runs.push(Run {
                    method: method_label(&s),
                    steps,
                    measured,
                    samples,
                });
            }
        }
    }
    drop(ctx);
    if debug.errors() > 0 {
        return Err(miga::Error::Validation(debug.errors()).into());
    }
    let table = table2(&runs);
    let x: Vec<[f64; 3]> = runs
        .iter()
        .map(|r| {
            [
                r.samples.primary,
                r.samples.secondary,
                r.samples.light_volume,
            ]
        })
        .collect();
    let y: Vec<f64> = runs.iter().map(|r| r.measured.total_gpu_ms).collect();
    let model = fit(&x, &y).map(|(c, r2)| {
        json!({
            "intercept_ms": c[0],
            "ns_per_primary_sample": c[1] * 1e6,
            "ns_per_secondary_sample": c[2] * 1e6,
            "ns_per_light_volume_sample": c[3] * 1e6,
            "r2": r2,
            "runs": runs.len(),
        })
    });
    if let Some(m) = &model {
        eprintln!("miga: cost model, time = a + b primary + c secondary + d light-volume samples:");
        eprintln!(
            "  a = {:.2} ms, b = {:.3} ns/primary, c = {:.3} ns/secondary, d = {:.3} ns/light-volume sample, R² = {:.4}",
            m["intercept_ms"].as_f64().unwrap_or(0.0),
            m["ns_per_primary_sample"].as_f64().unwrap_or(0.0),
            m["ns_per_secondary_sample"].as_f64().unwrap_or(0.0),
            m["ns_per_light_volume_sample"].as_f64().unwrap_or(0.0),
            m["r2"].as_f64().unwrap_or(0.0)
        );
    }
    if args.json {
        let value = json!({
            "width": scene.image.width,
            "height": scene.image.height,
            "frames": args.measure.frames,
            "table2": table,
            "cost_model": model,
            "runs": runs,
        });
        println!("{value}");
    }
    Ok(())
}

/// The paper's Table 2: per method and steps, the frame, the primary rays (the march without
/// shadows at the same steps) and the shadow work (the rest), on stderr and as JSON rows.
fn table2(runs: &[Run]) -> Vec<serde_json::Value> {
    eprintln!(
        "  {:<6} {:>5} {:>10} {:>12} {:>11} {:>8}",
        "method", "steps", "total ms", "primary ms", "shadow ms", "shadow%"
    );
    let mut rows = Vec::new();
    for r in runs.iter().filter(|r| r.steps == 128 || r.steps == 256) {
        let primary = runs
            .iter()
            .find(|p| p.method == "none" && p.steps == r.steps)
            .map_or(r.measured.march_ms, |p| p.measured.march_ms);
        let total = r.measured.total_gpu_ms;
        let shadow = (total - primary).max(0.0);
        let pct = 100.0 * shadow / total.max(1e-9);
        eprintln!(
            "  {:<6} {:>5} {:>10.2} {:>12.2} {:>11.2} {:>7.1}%",
            r.method, r.steps, total, primary, shadow, pct
        );
        rows.push(json!({
            "method": r.method, "steps": r.steps, "total_ms": total,
            "primary_ms": primary, "shadow_ms": shadow, "shadow_percent": pct,
        }));
    }
    rows
}
