//! `miga render`: one frame of a scene to PNG (and EXR), with per-pass GPU timings.

use super::common::{load_volume, open_context, RenderFlags, SceneArgs};
use miga::output;
use miga::renderer::Renderer;
use serde_json::json;
use std::path::PathBuf;

/// Arguments of `miga render`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// PNG output (8-bit sRGB).
    #[arg(short, long, default_value = "bread.png")]
    pub output: PathBuf,
    /// Also write linear float RGBA OpenEXR here (alpha = 1 − camera transmittance).
    #[arg(long)]
    pub exr: Option<PathBuf>,
    #[command(flatten)]
    pub flags: RenderFlags,
    /// Print GPU time per pass on stderr.
    #[arg(long)]
    pub timings: bool,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Print the plan derived from the scene (passes, features, resources, what was left out).
    #[arg(long)]
    pub explain: bool,
}

/// Runs `miga render`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let mut scene = args.scene.load()?;
    args.flags.apply(&mut scene)?;
    // A bad output path fails now, not after the crumb has grown and the frame rendered.
    let mut outputs = vec![args.output.as_path()];
    outputs.extend(args.exr.as_deref());
    miga::vol::check_writable(&outputs)?;
    let ctx = open_context(&args.scene)?;
    let volume = load_volume(&scene, &args.scene)?;
    let plan = miga::plan::Plan::of(&scene, volume.dims);
    if args.explain {
        eprint!("{}", plan.to_text());
    }
    let debug = ctx.debug_state();
    let mut renderer = Renderer::new(&ctx, &volume)?;
    eprintln!(
        "miga: rendering {}x{} on {} ({} steps, shadows {})",
        scene.image.width,
        scene.image.height,
        ctx.device_name,
        scene.render.steps,
        scene.render.shadows.name()
    );
    let frame = renderer.render(&scene)?;
    let device = ctx.device_name.clone();
    drop(renderer);
    drop(ctx);
    if debug.errors() > 0 {
        return Err(miga::Error::Validation(debug.errors()).into());
    }
    output::write_outputs(&frame, &args.output, args.exr.as_deref())?;
    if args.timings || !args.json {
        for t in &frame.timings {
            eprintln!("  {:<14} {:>10.3} ms", t.name, t.gpu_ms);
        }
        eprintln!("  {:<14} {:>10.3} ms", "total", frame.total_gpu_ms());
    }
    eprintln!("miga: wrote {}", args.output.display());
    if args.json {
        let r = &scene.render;
        let value = json!({
            "device": device,
            "width": frame.width,
            "height": frame.height,
            "shadows": r.shadows.name(),
            "steps": r.steps,
            "shadow_steps": r.shadow_steps,
            "light_res": r.light_res,
            "passes": frame.timings,
            "total_gpu_ms": frame.total_gpu_ms(),
            "output": args.output,
            "exr": args.exr,
            "plan": plan,
        });
        println!("{value}");
    }
    Ok(())
}
