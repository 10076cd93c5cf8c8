//! `miga stats`: measures a crumb volume.

use anyhow::Context;
use miga::vol::{DensityPolicy, Volume};
use std::path::PathBuf;

/// Arguments of `miga stats`.
#[derive(clap::Args)]
pub struct Args {
    /// Mitsuba .vol file to measure.
    pub volume: PathBuf,
    /// Print the statistics as one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Also write the slice z = N/2 as a greyscale PNG (white = dough).
    #[arg(long)]
    pub slice_png: Option<PathBuf>,
    /// Clamp densities into [0, 1] (NaN to 0) instead of rejecting the file, as `render` does.
    #[arg(long)]
    pub clamp_density: bool,
}

/// Runs `miga stats`.
pub fn run(args: Args) -> anyhow::Result<()> {
    // The same validation as `render`: a density outside [0, 1], NaN or Inf is an error that
    // names the voxel, unless the user asks for clamping.
    let policy = if args.clamp_density {
        DensityPolicy::Clamp
    } else {
        DensityPolicy::Reject
    };
    let volume = Volume::read(&args.volume, policy)?;
    let s = miga::crumb::stats::measure(&volume);
    if let Some(png) = &args.slice_png {
        write_slice(&volume, png)?;
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string(&s).context("encoding the statistics")?
        );
    } else {
        print_table(&s);
    }
    Ok(())
}

fn print_table(s: &miga::crumb::stats::CrumbStats) {
    let d = |d: &miga::crumb::stats::SizeDist| {
        format!(
            "{} cells, diameter mean {:.2} median {:.2} p10 {:.2} p90 {:.2} max {:.2}, skewness {:.2}",
            d.count, d.mean, d.median, d.p10, d.p90, d.max, d.skewness
        )
    };
    let [x, y, z] = s.dims;
    eprintln!("volume            {x}×{y}×{z} voxels (lengths in voxels)");
    eprintln!(
        "porosity          {:.3} (interior box {:.3}, slices {:.3})",
        s.porosity, s.porosity_interior, s.slice_porosity
    );
    eprintln!("cells 3D          {}", d(&s.cells_3d));
    eprintln!("cells 2D slices   {}", d(&s.cells_2d));
    let w = s.wall_thickness_axes;
    eprintln!(
        "wall thickness    {:.2} (x {:.2}, y {:.2}, z {:.2})",
        s.wall_thickness, w[0], w[1], w[2]
    );
    let c = s.void_chord_axes;
    eprintln!(
        "anisotropy        {:.2}: longest along {}, shortest along {} (void chords x {:.2}, y {:.2}, z {:.2})",
        s.anisotropy, s.elongated_axis, s.flattened_axis, c[0], c[1], c[2]
    );
    eprintln!(
        "crust flattening  {:.2} (tangential / radial, ring 0.3 ≤ r ≤ 0.48)",
        s.crust_flattening
    );
    eprintln!(
        "box dimension     {:.3} (cell boundaries on slices)",
        s.box_dimension
    );
}

fn write_slice(v: &Volume, path: &std::path::Path) -> anyhow::Result<()> {
    let [nx, ny, nz] = v.dims;
    let z = nz / 2;
    // Nearest-neighbour upscaling to at least 512 pixels, so small grids stay readable.
    let k = (512 / nx.max(ny).max(1)).max(1);
    let img = image::GrayImage::from_fn((nx * k) as u32, (ny * k) as u32, |x, y| {
        let (x, y) = (x as usize / k, y as usize / k);
        image::Luma([(v.data[x + nx * (y + ny * z)].clamp(0.0, 1.0) * 255.0) as u8])
    });
    let mut png = std::io::Cursor::new(Vec::new());
    img.write_to(&mut png, image::ImageFormat::Png)
        .map_err(|e| miga::Error::Image {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
    miga::vol::write_atomic(path, &png.into_inner())?;
    Ok(())
}
