//! `miga bench --formats`: the density formats side by side on one scene, in one session:
//! GPU time per pass, error against the CPU reference on stratified pixels, the whole image's
//! error against the f32 frame, and the shadowless frame of each as the floor. This is the
//! measurement behind `density_format = "auto"` (docs/real-scale.md).

use super::bench::Args;
use super::common::{load_volume, open_context};
use super::measure::{measure, Measured, Reference};
use miga::plan::scale::{self, Given};
use miga::renderer::{density, Frame, Renderer};
use miga::scene::{DensityFormat, ShadowMode};
use serde_json::json;

/// The formats compared, f32 (the baseline) first.
const FORMATS: [DensityFormat; 4] = [
    DensityFormat::F32,
    DensityFormat::R16f,
    DensityFormat::R16,
    DensityFormat::R8,
];

/// RMSE and largest error of `a` against `b` over every pixel's linear RGB.
fn image_error(a: &Frame, b: &Frame) -> (f64, f64) {
    let (mut sum, mut max, mut n) = (0.0f64, 0.0f64, 0usize);
    for (pa, pb) in a.rgba.chunks_exact(4).zip(b.rgba.chunks_exact(4)) {
        for c in 0..3 {
            let e = f64::from(pa[c] - pb[c]).abs();
            sum += e * e;
            max = max.max(e);
            n += 1;
        }
    }
    ((sum / n.max(1) as f64).sqrt(), max)
}

/// Runs `miga bench --formats`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let mut scene = args.scene.load()?;
    args.measure.apply(&mut scene)?;
    scene.render.steps = args.steps.unwrap_or(scene.render.steps);
    scene.render.light_method = args.light_method.unwrap_or(scene.render.light_method);
    scene.validate()?;
    let mut volume_scene = scene.clone();
    let volume = load_volume(&mut volume_scene, &args.scene)?;
    scene = volume_scene;
    let given = Given {
        steps: args.steps.is_some(),
        light_res: false,
    };
    let fitted = scale::fit(&mut scene, volume.dims, given);
    for note in &fitted {
        eprintln!("miga: {note}");
    }
    let ctx = open_context(&args.scene)?;
    let debug = ctx.debug_state();
    let auto = density::resolve(&ctx, volume.dims, DensityFormat::Auto)?;
    eprintln!("miga: {}", auto.notes.join("; "));
    let reference = Reference::new(&scene, &volume, args.measure.pixels);
    let mut shadowless = scene.clone();
    shadowless.render.shadows = ShadowMode::None;
    let mut rows = Vec::new();
    let mut baseline: Option<(Frame, Frame)> = None;
    for format in FORMATS {
        if !density::supported(&ctx, format) {
            eprintln!(
                "miga: {} is not supported on {}",
                format.name(),
                ctx.device_name
            );
            continue;
        }
        let mut renderer = Renderer::with_density(&ctx, &volume, format)?;
        let lit: Measured = measure(&mut renderer, &scene, args.measure.frames, &reference)?;
        let lit_frame = renderer.render(&scene)?;
        let dark: Measured = measure(&mut renderer, &shadowless, args.measure.frames, &reference)?;
        let dark_frame = renderer.render(&shadowless)?;
        drop(renderer);
        let (base_lit, base_dark) = baseline.get_or_insert((lit_frame.clone(), dark_frame.clone()));
        let (vs_f32, max_vs_f32) = image_error(&lit_frame, base_lit);
        let (dark_vs_f32, _) = image_error(&dark_frame, base_dark);
        eprintln!(
            "miga: {:<5} {:>10.1} ms (light {:>8.1}, march {:>8.1})  RMSE vs reference {:.3e}  \
             vs f32 {:.3e} (max {:.3e})  shadowless {:>8.1} ms, vs f32 {:.3e}",
            format.name(),
            lit.total_gpu_ms,
            lit.light_ms,
            lit.march_ms,
            lit.rmse,
            vs_f32,
            max_vs_f32,
            dark.total_gpu_ms,
            dark_vs_f32
        );
        rows.push(json!({
            "format": format.name(),
            "shadows": lit,
            "rmse_vs_f32": vs_f32,
            "max_vs_f32": max_vs_f32,
            "shadowless": dark,
            "shadowless_rmse_vs_f32": dark_vs_f32,
        }));
    }
    let device = ctx.device_name.clone();
    drop(ctx);
    if debug.errors() > 0 {
        return Err(miga::Error::Validation(debug.errors()).into());
    }
    let r = &scene.render;
    let value = json!({
        "device": device,
        "dims": volume.dims,
        "width": scene.image.width,
        "height": scene.image.height,
        "steps": r.steps,
        "light_res": r.light_res,
        "light_method": scene.light_method().name(),
        "frames": args.measure.frames,
        "reference_pixels": reference.pixels.len(),
        "reference_seconds": reference.seconds,
        "fitted": fitted,
        "auto": auto.format.name(),
        "auto_notes": auto.notes,
        "formats": rows,
    });
    if args.json {
        println!("{value}");
    }
    Ok(())
}
