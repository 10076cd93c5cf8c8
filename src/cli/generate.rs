//! `miga generate`: grows a crumb from a scene's `[crumb]` table and writes a `.vol` file.

use anyhow::Context;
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
    /// Print one JSON object describing the run on stdout (with `peak_rss_bytes`).
    #[arg(long)]
    pub json: bool,
    /// Worker threads (default: every available core); the volume is the same for any count.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub threads: Option<u32>,
    /// Grow in the paper's strictly sequential order of turns on one thread, instead of in
    /// parallel rounds (for comparing the two; a different volume from the same seed).
    #[arg(long)]
    pub sequential: bool,
}

/// Runs `miga generate`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let mut scene = super::common::load_scene(args.scene.as_deref(), args.preset.as_deref())?;
    let size = args.size.unwrap_or(scene.volume.size) as usize;
    let seed = args.seed.unwrap_or(scene.volume.seed);
    miga::gen::crumb::check_size(size)?;
    miga::io::vol::check_writable(&[("-o", &args.output)])?;
    if scene.volume.source == miga::model::scene::VolumeSource::Noise {
        scene.volume.size = size as u32;
        scene.volume.seed = seed;
        return write_noise(&scene, &args);
    }
    let start = Instant::now();
    let bar = super::progress::Bar::new("growing");
    let outline = miga::gen::crumb::Outline::of(&scene.crust);
    let opts = miga::gen::crumb::GenerateOptions {
        threads: args.threads.unwrap_or(0) as usize,
        sequential: args.sequential,
    };
    let threads = if opts.sequential {
        1
    } else {
        opts.thread_count()
    };
    let crumb = &scene.crumb;
    let result =
        miga::gen::crumb::generate_with(crumb, outline, size, seed, opts, &mut |f| bar.set(f));
    bar.finish();
    let (volume, report) = result?;
    let grow_s = start.elapsed().as_secs_f64();
    write_streamed(&volume, &args.output)?;
    let total_s = start.elapsed().as_secs_f64();
    if !report.solver_note.is_empty() {
        eprintln!("{}", report.solver_note);
    }
    eprintln!(
        "grew {size}³ crumb (flow {}, solver {}): {} particles, {} iterations, porosity {:.3} \
         ({:.3} after crust compression {} against the {} crust), {grow_s:.2} s on {threads} \
         thread(s); wrote {}",
        report.flow,
        report.solver,
        report.growth.particles_placed,
        report.growth.iterations,
        report.growth.porosity,
        report.porosity,
        report.crust_compression,
        report.crust_outline,
        args.output.display()
    );
    if args.json {
        let out = serde_json::json!({
            "output": args.output,
            "report": report,
            "grow_seconds": grow_s,
            "write_seconds": total_s - grow_s,
            "total_seconds": total_s,
            "threads": threads,
            "order": if args.sequential { "sequential" } else { "rounds" },
            "peak_rss_bytes": peak_rss_bytes(),
        });
        println!(
            "{}",
            serde_json::to_string(&out).context("encoding the JSON report")?
        );
    }
    Ok(())
}

/// `generate` for a scene whose density is `[noise]` rather than a grown crumb.
fn write_noise(scene: &miga::model::scene::Scene, args: &Args) -> anyhow::Result<()> {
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

/// The process's peak resident set (VmHWM in /proc/self/status), where the system reports it.
fn peak_rss_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = text.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// Writes `volume` as a `.vol` file through a temporary sibling and a rename, straight from
/// its floats (converted a megabyte at a time on a big-endian machine): a 1024³ volume's
/// 4 GiB are not copied into a second buffer first.
fn write_streamed(
    volume: &miga::model::volume::Volume,
    path: &std::path::Path,
) -> miga::Result<()> {
    use std::io::Write;
    let io = |source| miga::Error::Io {
        path: path.to_path_buf(),
        source,
    };
    // The header is what `to_bytes` writes before the data.
    let header = miga::model::volume::Volume {
        dims: volume.dims,
        data: Vec::new(),
        bbox: volume.bbox,
    }
    .to_bytes();
    let name = path
        .file_name()
        .map_or("volume".into(), |n| n.to_string_lossy());
    let tmp = path.with_file_name(format!(".{name}.tmp{}", std::process::id()));
    let write = || -> std::io::Result<()> {
        let mut w = std::io::BufWriter::new(std::fs::File::create(&tmp)?);
        w.write_all(&header)?;
        if cfg!(target_endian = "little") {
            // The floats in memory are already the file's little-endian bytes.
            w.write_all(bytemuck::cast_slice(&volume.data))?;
        } else {
            let mut buf = Vec::with_capacity(1 << 20);
            for chunk in volume.data.chunks(1 << 18) {
                buf.clear();
                buf.extend(chunk.iter().flat_map(|v| v.to_le_bytes()));
                w.write_all(&buf)?;
            }
        }
        // Flushed to the file, not forced to the disk: like every other file miga writes
        // (`io::vol::write_all_atomic`), the rename makes it atomic against this process
        // failing, and the kernel writes it back (forcing 512³'s 512 MiB to the disk took
        // 1.5 s more here).
        w.into_inner().map_err(|e| e.into_error())?;
        std::fs::rename(&tmp, path)
    };
    write().map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io(e)
    })
}
