//! `miga generate`: grows a crumb from a scene's `[crumb]` table and writes a `.vol` file.

use anyhow::Context;
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `miga generate`.
#[derive(clap::Args)]
pub struct Args {
    /// Scene file (TOML); the built-in default scene when omitted.
    pub scene: Option<PathBuf>,
    /// Start from a preset scene (`miga presets` lists them) instead of a scene file.
    #[arg(long, conflicts_with = "scene")]
    pub preset: Option<String>,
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

/// A progress bar on stderr that appears once a run has taken more than a second.
pub struct Progress {
    start: Instant,
    shown: bool,
    last: i32,
    label: &'static str,
}

impl Progress {
    /// A bar labelled `label`, not shown yet.
    pub fn new(label: &'static str) -> Self {
        Progress {
            start: Instant::now(),
            shown: false,
            last: -1,
            label,
        }
    }

    /// Reports `fraction` done.
    pub fn update(&mut self, fraction: f32) {
        if self.start.elapsed().as_secs_f32() < 1.0 {
            return;
        }
        let pct = (fraction.clamp(0.0, 1.0) * 100.0) as i32;
        if pct == self.last {
            return;
        }
        self.last = pct;
        self.shown = true;
        let filled = (pct / 4) as usize;
        let bar = format!("{}{}", "#".repeat(filled), " ".repeat(25 - filled));
        let mut err = std::io::stderr();
        let _ = write!(err, "\r{} [{bar}] {pct:3}%", self.label);
        let _ = err.flush();
    }

    /// Ends the bar's line if it was shown.
    pub fn finish(&mut self) {
        if self.shown {
            eprintln!();
        }
    }
}

/// Runs `miga generate`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let mut scene = super::common::load_scene(args.scene.as_deref(), args.preset.as_deref())?;
    let size = args.size.unwrap_or(scene.volume.size) as usize;
    let seed = args.seed.unwrap_or(scene.volume.seed);
    miga::crumb::check_size(size)?;
    if scene.volume.source == miga::scene::VolumeSource::Noise {
        scene.volume.size = size as u32;
        scene.volume.seed = seed;
        return write_noise(&scene, &args);
    }
    let start = Instant::now();
    let mut bar = Progress::new("growing");
    let result =
        miga::crumb::generate_with_report(&scene.crumb, size, seed, &mut |f| bar.update(f));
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

/// `generate` for a scene whose density is `[noise]` rather than a grown crumb.
fn write_noise(scene: &miga::scene::Scene, args: &Args) -> anyhow::Result<()> {
    let start = Instant::now();
    let volume = super::common::noise_volume(scene)?;
    volume.write(&args.output)?;
    eprintln!("wrote {}", args.output.display());
    if args.json {
        let out = serde_json::json!({
            "output": args.output,
            "size": scene.volume.size,
            "seed": scene.volume.seed,
            "noise": scene.noise,
            "total_seconds": start.elapsed().as_secs_f64(),
        });
        println!(
            "{}",
            serde_json::to_string(&out).context("encoding the JSON report")?
        );
    }
    Ok(())
}
