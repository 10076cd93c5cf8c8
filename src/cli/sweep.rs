//! `miga sweep`: every shadow method (none, naive, per-voxel march, sweep) over primary steps,
//! shadow steps, light-volume resolution and format; GPU time per pass and error against the
//! reference, in a table sorted by time with the Pareto frontier marked.

use super::common::{load_volume, open_context, SceneArgs};
use super::measure::{measure, method_label, MeasureArgs, Measured, Reference};
use super::plot;
use miga::gpu::renderer::Renderer;
use miga::model::scene::{LightFormat, LightMethod, ScatterMethod, Scene, ShadowMode};
use serde::Serialize;
use serde_json::json;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Arguments of `miga sweep`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub scene: SceneArgs,
    #[command(flatten)]
    pub measure: MeasureArgs,
    /// A small grid of configurations at a quarter of the image size (under two minutes on
    /// lavapipe).
    #[arg(long)]
    pub quick: bool,
    /// Write the table as CSV here.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Draw error against time (one series per method, the frontier ringed) into this file:
    /// SVG or PNG by its extension; log axes where the data spans a decade.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Measure nothing: redraw `--plot` from a table an earlier run wrote with `--csv`.
    #[arg(long, requires = "plot", value_name = "CSV")]
    pub replot: Option<PathBuf>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Sweep the multiple-scattering pass instead of the shadow methods: the transfer over
    /// scatter_res, scatter_dirs and scatter_orders, the discrete ordinates over
    /// scatter_res, scatter_dirs and scatter_hop, and the octaves (the scene's light
    /// method; `scattering = "multiple"` is set); with a sky, the occlusion volume's grid
    /// and method too.
    #[arg(long)]
    pub scattering: bool,
    /// Measure the error against this golden EXR (linear RGB at the scene's image size, e.g.
    /// a Mitsuba golden of tests/fixtures/mitsuba) on every pixel, instead of the CPU
    /// reference. miga renders pixel centres: a box-filtered golden adds its aliasing.
    #[arg(long, value_name = "EXR")]
    pub golden: Option<PathBuf>,
}

/// The multiple-scattering configurations of `--scattering`: the transfer around the
/// defaults (grid, directions, orders), the discrete ordinates (with the grids and orders
/// that meet issue #15's bound), and the octaves.
fn scatter_configurations(base: &Scene) -> Vec<Scene> {
    let mut out = Vec::new();
    let mut s = base.clone();
    s.render.scattering = miga::model::scene::Scattering::Multiple;
    // The transfer around its old defaults (16³ / 16 / 10 orders; it reads no hop), the
    // orders past the geometric tail's reach included; then the discrete ordinates (the
    // same orders, each direction swept through the grid) around their defaults (20³ / 24 /
    // 8 orders, 2-slice characteristics) and at both ends of their hop.
    use ScatterMethod::{Ordinates, Transfer};
    for (method, res, dirs, orders, hop) in [
        (Transfer, 16, 16, 2, 4),
        (Transfer, 16, 16, 6, 4),
        (Transfer, 16, 16, 10, 4),
        (Transfer, 16, 16, 16, 4),
        (Transfer, 16, 8, 10, 4),
        (Transfer, 16, 20, 10, 4),
        (Transfer, 16, 32, 6, 4),
        (Transfer, 24, 16, 6, 4),
        (Ordinates, 16, 16, 6, 1),
        (Ordinates, 16, 16, 6, 4),
        (Ordinates, 16, 24, 8, 4),
        (Ordinates, 20, 24, 8, 1),
        (Ordinates, 20, 24, 8, 2),
        (Ordinates, 20, 24, 8, 4),
        (Ordinates, 32, 24, 8, 2),
        (Ordinates, 24, 24, 10, 4),
        (Ordinates, 32, 32, 6, 4),
        (Ordinates, 32, 32, 12, 4),
    ] {
        let mut c = s.clone();
        c.render.scatter_method = method;
        (c.render.scatter_res, c.render.scatter_dirs) = (res, dirs);
        c.render.scatter_orders = orders;
        c.render.scatter_hop = hop;
        out.push(c);
    }
    let mut c = s.clone();
    c.render.scatter_method = ScatterMethod::Octaves;
    c.render.scatter_res = 64;
    out.push(c);
    // With a sky, the scene's scattering beside finer occlusion volumes, marched and swept.
    if s.sky.active() {
        use miga::model::scene::OcclusionMethod::{March, Sweep};
        for (method, res, dirs) in [
            (Sweep, 32, 16),
            (March, 64, 32),
            (Sweep, 64, 32),
            (Sweep, 96, 32),
        ] {
            let mut c = s.clone();
            c.render.occlusion_method = method;
            (c.render.occlusion_res, c.render.occlusion_dirs) = (res, dirs);
            out.push(c);
        }
    }
    out.into_iter().filter(|c| c.validate().is_ok()).collect()
}

/// The scattering pass's grid of `s`: res/dirs/orders, with the ordinates' hop; with a sky,
/// the occlusion volume's grid and method after it.
fn scatter_grid(s: &Scene) -> String {
    let r = &s.render;
    let grid = scatter_grid_alone(s);
    if s.sky.active() {
        format!(
            "{grid}, occlusion {}³ / {} {}",
            r.occlusion_res,
            r.occlusion_dirs,
            r.occlusion_method.name()
        )
    } else {
        grid
    }
}

/// The scattering pass's own grid of `s`.
fn scatter_grid_alone(s: &Scene) -> String {
    let r = &s.render;
    match r.scatter_method {
        ScatterMethod::Octaves => format!("{}", r.scatter_res),
        ScatterMethod::Transfer => {
            format!("{}/{}/{}", r.scatter_res, r.scatter_dirs, r.scatter_orders)
        }
        ScatterMethod::Ordinates => format!(
            "{}/{}/{} hop {}",
            r.scatter_res, r.scatter_dirs, r.scatter_orders, r.scatter_hop
        ),
    }
}

/// A row's series: the shadow method, or the scattering method under `--scattering` (and
/// the occlusion's, when not the default march).
fn label(s: &Scene, scattering: bool) -> &'static str {
    if scattering {
        let swept = s.sky.active()
            && s.render.occlusion_method == miga::model::scene::OcclusionMethod::Sweep;
        if swept {
            return match s.render.scatter_method {
                ScatterMethod::Transfer => "transfer, occlusion swept",
                ScatterMethod::Ordinates => "ordinates, occlusion swept",
                ScatterMethod::Octaves => "octaves, occlusion swept",
            };
        }
        s.render.scatter_method.name()
    } else {
        method_label(s)
    }
}

/// The golden EXR as a reference on every pixel; refused unless it has the scene's size.
fn golden_reference(path: &Path, scene: &Scene) -> anyhow::Result<Reference> {
    let img = image::open(path)
        .map_err(|e| anyhow::anyhow!("--golden {}: {e}", path.display()))?
        .into_rgb32f();
    let (w, h) = (scene.image.width, scene.image.height);
    if (img.width(), img.height()) != (w, h) {
        return Err(miga::Error::invalid(
            "--golden",
            format!("{} ({}x{})", path.display(), img.width(), img.height()),
            &format!("an EXR of the scene's image size {w}x{h}"),
        )
        .into());
    }
    let pixels: Vec<(u32, u32)> = (0..h).flat_map(|y| (0..w).map(move |x| (x, y))).collect();
    let values = pixels
        .iter()
        .map(|&(x, y)| img.get_pixel(x, y).0.map(f64::from))
        .collect();
    Ok(Reference {
        pixels,
        values,
        seconds: 0.0,
    })
}

/// One row of the table.
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    pub method: &'static str,
    pub steps: u32,
    pub shadow_steps: u32,
    pub light_res: u32,
    pub light_format: LightFormat,
    #[serde(flatten)]
    pub measured: Measured,
    pub frontier: bool,
    /// Under `--scattering`: the pass's grid, `res/dirs/orders` (and `hop` for the
    /// ordinates).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scatter: Option<String>,
}

/// The configurations to run: for every method the primary steps, and for the light-volume
/// methods also resolution, format and shadow steps varied one at a time around the scene's.
fn configurations(base: &Scene, quick: bool, n: u32) -> Vec<Scene> {
    let r = &base.render;
    let steps: Vec<u32> = if quick {
        vec![r.steps / 4, r.steps / 2, r.steps]
    } else {
        vec![r.steps / 4, r.steps / 2, r.steps, 2 * r.steps]
    };
    let res: Vec<u32> = if quick {
        vec![n / 2, n]
    } else {
        vec![n / 4, n / 2, n, 2 * n]
    };
    let shadow_steps = [r.shadow_steps / 2, r.shadow_steps];
    let methods = [
        (ShadowMode::None, LightMethod::March),
        (ShadowMode::Naive, LightMethod::March),
        (ShadowMode::Precomputed, LightMethod::March),
        (ShadowMode::Precomputed, LightMethod::Sweep),
        (ShadowMode::Precomputed, LightMethod::Shear),
    ];
    let mut out: Vec<Scene> = Vec::new();
    let mut push = |s: Scene| {
        let dup = out.iter().any(|o| o.render == s.render);
        if !dup && s.validate().is_ok() {
            out.push(s);
        }
    };
    for (mode, method) in methods {
        let mut s = base.clone();
        s.render.shadows = mode;
        s.render.light_method = method;
        for &k in &steps {
            let mut c = s.clone();
            c.render.steps = k.max(1);
            push(c);
        }
        if mode == ShadowMode::None {
            continue;
        }
        for &ss in &shadow_steps {
            let mut c = s.clone();
            c.render.shadow_steps = ss.max(1);
            push(c);
        }
        if mode != ShadowMode::Precomputed {
            continue;
        }
        for &m in &res {
            let mut c = s.clone();
            c.render.light_res = m.max(2);
            push(c);
        }
        for f in [LightFormat::R16f, LightFormat::R32f] {
            let mut c = s.clone();
            c.render.light_format = f;
            push(c);
        }
    }
    // Configurations that differ only in settings their method ignores are the same.
    out.iter_mut().for_each(normalize);
    let mut unique: Vec<Scene> = Vec::new();
    for s in out {
        if !unique.iter().any(|u| u.render == s.render) {
            unique.push(s);
        }
    }
    unique
}

/// Resets the settings a method does not read to the base's, so duplicates compare equal.
fn normalize(s: &mut Scene) {
    let d = miga::model::scene::RenderCfg::default();
    let r = &mut s.render;
    if r.shadows != ShadowMode::Precomputed {
        r.light_res = d.light_res;
        r.light_format = d.light_format;
        r.light_method = d.light_method;
    }
    if r.shadows == ShadowMode::None {
        r.shadow_steps = d.shadow_steps;
    }
}

/// Rows sorted by time are on the frontier when they beat every faster row's error by more
/// than [`FRONTIER_TIE`] (relative): a difference in the sixth digit is a tie, not a gain.
fn mark_frontier(rows: &mut [Row]) {
    let mut best = f64::INFINITY;
    for row in rows.iter_mut() {
        row.frontier = row.measured.rmse < best * (1.0 - FRONTIER_TIE);
        best = best.min(row.measured.rmse);
    }
}

/// Relative error difference below which two configurations tie on the frontier.
pub const FRONTIER_TIE: f64 = 1e-3;

fn table(rows: &[Row]) -> String {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "  {:<9} {:>5} {:>6} {:>5} {:>5} {:>10} {:>10} {:>10} {:>9} {:>8}  frontier{}",
        "method",
        "steps",
        "shadow",
        "res",
        "fmt",
        "light ms",
        "march ms",
        "total ms",
        "RMSE",
        "max",
        if rows.iter().any(|r| r.scatter.is_some()) {
            "  grid"
        } else {
            ""
        }
    );
    for r in rows {
        let m = &r.measured;
        let line = format!(
            "  {:<9} {:>5} {:>6} {:>5} {:>5} {:>10.2} {:>10.2} {:>10.2} {:>9.5} {:>8.4}  {:<8}  {}",
            r.method,
            r.steps,
            r.shadow_steps,
            r.light_res,
            r.light_format.name(),
            m.light_ms,
            m.march_ms,
            m.total_gpu_ms,
            m.rmse,
            m.max_err,
            if r.frontier { "*" } else { "" },
            r.scatter.as_deref().unwrap_or("")
        );
        let _ = writeln!(t, "{}", line.trim_end());
    }
    t
}

fn csv(rows: &[Row]) -> String {
    let mut t = String::from(
        "method,steps,shadow_steps,light_res,light_format,light_ms,march_ms,total_gpu_ms,rmse,max_err,frontier\n",
    );
    for r in rows {
        let m = &r.measured;
        let _ = writeln!(
            t,
            "{},{},{},{},{},{:.4},{:.4},{:.4},{:.7},{:.7},{}",
            r.method,
            r.steps,
            r.shadow_steps,
            r.light_res,
            r.light_format.name(),
            m.light_ms,
            m.march_ms,
            m.total_gpu_ms,
            m.rmse,
            m.max_err,
            r.frontier
        );
    }
    t
}

/// One point of the plot: method, GPU ms per frame, RMSE, whether on the frontier.
type PlotPoint<'a> = (&'a str, f64, f64, bool);

/// Error against GPU time, one series per method (in a fixed order, so each keeps its
/// colour), with the frontier ringed and joined; `size` is the image's, when known.
fn figure(points: &[PlotPoint], size: Option<(u32, u32)>) -> plot::Figure {
    let names = [
        "none",
        "naive",
        "march",
        "sweep",
        "shear",
        "transfer",
        "ordinates",
        "octaves",
    ];
    let mut series: Vec<plot::Series> = names
        .iter()
        .map(|&method| plot::Series {
            name: method.to_string(),
            mark: plot::Mark::Points,
            points: points
                .iter()
                .filter(|p| p.0 == method)
                .map(|p| (p.1, p.2))
                .collect(),
        })
        .filter(|s| !s.points.is_empty())
        .collect();
    series.push(plot::Series {
        name: "frontier".to_string(),
        mark: plot::Mark::Frontier,
        points: points.iter().filter(|p| p.3).map(|p| (p.1, p.2)).collect(),
    });
    plot::Figure {
        title: match size {
            Some((w, h)) => format!("miga sweep: error against time ({w}×{h})"),
            None => "miga sweep: error against time".to_string(),
        },
        panels: vec![plot::Panel {
            title: "each shadow method over steps, light-volume resolution and format".into(),
            x_label: "GPU time per frame (ms)".into(),
            y_label: "RMSE against the CPU reference".into(),
            legend: plot::Corner::LowerLeft,
            series,
        }],
    }
}

/// The plot's points from a table written by `--csv`: method, total_gpu_ms, rmse, frontier.
fn read_csv(path: &Path) -> miga::Result<Vec<(String, f64, f64, bool)>> {
    let text = std::fs::read_to_string(path).map_err(|source| miga::Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let bad = |line: usize, what: String| {
        let allowed = format!("a table written by `miga sweep --csv` ({what})");
        miga::Error::invalid("--replot", format!("{}:{line}", path.display()), &allowed)
    };
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| bad(1, format!("no `{name}` column")))
    };
    let cols = [
        col("method")?,
        col("total_gpu_ms")?,
        col("rmse")?,
        col("frontier")?,
    ];
    let mut out = Vec::new();
    for (i, line) in lines.enumerate().filter(|(_, l)| !l.trim().is_empty()) {
        let cells: Vec<&str> = line.split(',').collect();
        let cell = |c: usize| cells.get(c).copied().unwrap_or("");
        let number = |c: usize| {
            cell(c)
                .parse::<f64>()
                .map_err(|_| bad(i + 2, format!("`{}` is not a number", cell(c))))
        };
        let frontier = match cell(cols[3]) {
            "true" => true,
            "false" => false,
            other => {
                return Err(bad(
                    i + 2,
                    format!("frontier `{other}` is not true or false"),
                ))
            }
        };
        out.push((
            cell(cols[0]).to_string(),
            number(cols[1])?,
            number(cols[2])?,
            frontier,
        ));
    }
    Ok(out)
}

/// `--replot`: draws the plot of an earlier run from its table, measuring nothing.
fn replot(csv: &Path, path: &Path) -> anyhow::Result<()> {
    plot::target(path)?;
    let rows = read_csv(csv)?;
    let points: Vec<PlotPoint> = rows.iter().map(|r| (r.0.as_str(), r.1, r.2, r.3)).collect();
    plot::write(&figure(&points, None), path)?;
    eprintln!("miga: wrote {}", path.display());
    Ok(())
}

/// Runs `miga sweep`.
pub fn run(args: Args) -> anyhow::Result<()> {
    if let (Some(csv), Some(path)) = (&args.replot, &args.plot) {
        return replot(csv, path);
    }
    if let Some(path) = &args.plot {
        plot::target(path)?;
    }
    if let Some(path) = &args.csv {
        miga::io::vol::check_writable(&[("--csv", path)])?;
    }
    let mut scene = args.scene.load()?;
    if args.quick {
        scene.image.width = (scene.image.width / 4).max(8);
        scene.image.height = (scene.image.height / 4).max(8);
    }
    let mut measure_args = args.measure.clone();
    if args.quick && measure_args.frames == 3 {
        measure_args.frames = 1;
    }
    measure_args.apply(&mut scene)?;
    let volume = load_volume(&mut scene, &args.scene)?;
    let n = volume.dims.iter().copied().max().unwrap_or(2) as u32;
    let configs = if args.scattering {
        scatter_configurations(&scene)
    } else {
        configurations(&scene, args.quick, n)
    };
    let ctx = open_context(&args.scene)?;
    let debug = ctx.debug_state();
    let reference = match &args.golden {
        Some(path) => golden_reference(path, &scene)?,
        None => Reference::new(&scene, &volume, measure_args.pixels),
    };
    let mut rows = Vec::new();
    {
        let mut renderer = Renderer::new(&ctx, &volume)?;
        let bar = super::progress::Bar::counting("sweep", configs.len());
        for (i, s) in configs.iter().enumerate() {
            let m = measure(&mut renderer, s, measure_args.frames, &reference)?;
            bar.inc();
            let r = &s.render;
            bar.note(&format!(
                "miga: [{}/{}] {:<6} steps {:>4} shadow {:>3} res {:>4} {:>9.2} ms RMSE {:.5}",
                i + 1,
                configs.len(),
                label(s, args.scattering),
                r.steps,
                r.shadow_steps,
                r.light_res,
                m.total_gpu_ms,
                m.rmse
            ));
            if args.scattering {
                bar.note(&format!(
                    "miga:   scatter_res {} dirs {} orders {} hop {}",
                    r.scatter_res, r.scatter_dirs, r.scatter_orders, r.scatter_hop
                ));
            }
            rows.push(Row {
                method: label(s, args.scattering),
                steps: r.steps,
                shadow_steps: r.shadow_steps,
                light_res: r.light_res,
                light_format: r.light_format,
                measured: m,
                frontier: false,
                scatter: args.scattering.then(|| scatter_grid(s)),
            });
        }
        bar.finish();
    }
    let device = ctx.device_name.clone();
    drop(ctx);
    if debug.errors() > 0 {
        return Err(miga::Error::Validation(debug.errors()).into());
    }
    rows.sort_by(|a, b| a.measured.total_gpu_ms.total_cmp(&b.measured.total_gpu_ms));
    mark_frontier(&mut rows);
    eprint!("{}", table(&rows));
    if let Some(path) = &args.csv {
        miga::io::vol::write_atomic(path, csv(&rows).as_bytes())?;
        eprintln!("miga: wrote {}", path.display());
    }
    if let Some(path) = &args.plot {
        let points: Vec<PlotPoint> = rows
            .iter()
            .map(|r| {
                (
                    r.method,
                    r.measured.total_gpu_ms,
                    r.measured.rmse,
                    r.frontier,
                )
            })
            .collect();
        let size = (scene.image.width, scene.image.height);
        plot::write(&figure(&points, Some(size)), path)?;
        eprintln!("miga: wrote {}", path.display());
    }
    if args.json {
        let value = json!({
            "device": device,
            "width": scene.image.width,
            "height": scene.image.height,
            "volume_size": volume.dims,
            "frames": measure_args.frames,
            "reference_pixels": reference.pixels.len(),
            "reference_seconds": reference.seconds,
            "configs": rows,
        });
        println!("{value}");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `--scattering` tells every row apart by its series and grid, and with a sky adds
    /// the occlusion rows (marched and swept) beside the scattering ones.
    #[test]
    fn scattering_rows_are_distinct_and_cover_the_occlusion_with_a_sky() {
        let mut s = Scene::builtin_default();
        s.material.diffuse = 1.0;
        s.render.scatter_method = ScatterMethod::Transfer;
        let rows = |s: &Scene| -> Vec<(String, String)> {
            scatter_configurations(s)
                .iter()
                .map(|c| (label(c, true).to_string(), scatter_grid(c)))
                .collect()
        };
        let no_sky = rows(&s);
        assert!(no_sky.iter().all(|(l, _)| !l.contains("occlusion")));
        s.sky.radiance = [0.3; 3];
        let sky = rows(&s);
        assert_eq!(sky.len(), no_sky.len() + 4, "{sky:?}");
        let distinct: std::collections::BTreeSet<_> = sky.iter().collect();
        assert_eq!(distinct.len(), sky.len(), "{sky:?}");
        assert!(sky.iter().any(
            |(l, g)| l == "transfer, occlusion swept" && g.contains("occlusion 96³ / 32 sweep")
        ));
        assert!(sky
            .iter()
            .any(|(l, g)| l == "transfer" && g.contains("occlusion 64³ / 32 march")));
    }
}
