//! `miga generate`: grows a crumb from a scene's `[crumb]` table and writes a `.vol` file.

use anyhow::Context;
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `miga generate`.
#[derive(clap::Args)]
pub struct Args {
    /// Scene file (TOML); the built-in default scene when omitted.
    pub scene: Option<PathBuf>,
    /// Grid edge N (N×N×N); default: the scene's `volume.size`.
    #[arg(long)]
    pub size: Option<u32>,
    /// Random seed; default: the scene's `volume.seed`.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Output Mitsuba .vol file.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Print one JSON object describing the run on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Runs `miga generate`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let scene = miga::scene::Scene::load(args.scene.as_deref())?;
    let size = args.size.unwrap_or(scene.volume.size) as usize;
    let seed = args.seed.unwrap_or(scene.volume.seed);
    miga::crumb::check_size(size)?;
    let start = Instant::now();
    let mut bar = super::progress::Bar::new("growing");
    let result = miga::crumb::generate_with_report(&scene.crumb, size, seed, &mut |f| bar.set(f));
    bar.finish();
    let (volume, report) = result?;
    let grow_s = start.elapsed().as_secs_f64();
    volume.write(&args.output)?;
    let total_s = start.elapsed().as_secs_f64();
    if !report.solver_note.is_empty() {
        eprintln!("{}", report.solver_note);
    }
    eprintln!(
        "grew {size}³ crumb (flow {}, solver {}): {} particles, {} iterations, porosity {:.3}, \
         {grow_s:.2} s; wrote {}",
        report.flow,
        report.solver,
        report.growth.particles_placed,
        report.growth.iterations,
        report.growth.porosity,
        args.output.display()
    );
    if args.json {
        let out = serde_json::json!({
            "output": args.output,
            "report": report,
            "grow_seconds": grow_s,
            "total_seconds": total_s,
        });
        println!(
            "{}",
            serde_json::to_string(&out).context("encoding the JSON report")?
        );
    }
    Ok(())
}
