//! `miga check`: runs the renderer's invariants on a user's scene and reports each one.

use super::common::{load_volume, open_context, SceneArgs};
use miga::gpu::renderer::Renderer;
use miga::verify::check::run_all;
use serde_json::json;

/// Arguments of `miga check`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Width the checks render at (the scene's aspect is kept).
    #[arg(long, default_value_t = 96)]
    pub width: u32,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Runs `miga check`; fails (exit code 1) when an invariant does not hold.
pub fn run(args: Args) -> anyhow::Result<()> {
    let mut scene = args.scene.load()?;
    let ctx = open_context(&args.scene)?;
    let volume = load_volume(&mut scene, &args.scene)?;
    let debug = ctx.debug_state();
    let checks = {
        let mut renderer = Renderer::new(&ctx, &volume)?;
        run_all(&mut renderer, &scene, args.width.max(1))?
    };
    drop(ctx);
    for c in &checks {
        let mark = if c.passed { "ok  " } else { "FAIL" };
        eprintln!("  {mark} {:<24} {}", c.name, c.detail);
    }
    let passed = checks.iter().all(|c| c.passed) && debug.errors() == 0;
    if args.json {
        println!(
            "{}",
            json!({ "passed": passed, "checks": checks, "validation_errors": debug.errors() })
        );
    }
    if !passed {
        anyhow::bail!(
            "{} of {} invariants failed",
            checks.iter().filter(|c| !c.passed).count(),
            checks.len()
        );
    }
    eprintln!("miga: all {} invariants hold", checks.len());
    Ok(())
}
