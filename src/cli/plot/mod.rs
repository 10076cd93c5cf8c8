//! Plots for `sweep`, `profile` and `ode-bench`, drawn with `plotters` from plain data (a
//! figure of panels, each a list of named series of points), written as SVG or PNG by the
//! file's extension. An axis is logarithmic, with a tick at every decade, when its data is
//! positive and spans at least a decade ([`Scale::of`]); otherwise linear.
//!
//! Text needs a TrueType font, read at run time (plotters' `ab_glyph` backend): `MIGA_FONT`
//! if set, else DejaVu Sans or Liberation Sans from the usual system folders (Debian:
//! `apt-get install fonts-dejavu-core`). [`target`] checks the extension and the font before
//! any long work runs.

mod draw;
#[cfg(test)]
mod tests;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mark {
    /// Filled dots in the series' colour.
    Points,
    /// Dots joined by a line in the series' colour, in the order given.
    Joined,
    /// Black rings joined by a black line, in order of x: a Pareto frontier.
    Frontier,
    /// A thin grey line only (a reference such as y = x).
    Line,
}

/// One named series of (x, y) points.
#[derive(Clone, Debug)]
pub struct Series {
    pub name: String,
    pub mark: Mark,
    pub points: Vec<(f64, f64)>,
}

/// Where a panel's legend sits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Corner {
    UpperLeft,
    LowerLeft,
    UpperRight,
}

/// One chart: its axes (labels with units) and series.
#[derive(Clone, Debug)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub legend: Corner,
    pub series: Vec<Series>,
}

/// A title over one or more panels, laid out in a grid of up to three columns.
#[derive(Clone, Debug)]
pub struct Figure {
    pub title: String,
    pub panels: Vec<Panel>,
}

/// The file format a plot is written in, chosen by the path's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Svg,
    Png,
}

impl Format {
    /// `.svg` or `.png` (any case); anything else is an error naming the allowed ones.
    pub fn of(path: &Path) -> miga::Result<Format> {
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        match ext.to_ascii_lowercase().as_str() {
            "svg" => Ok(Format::Svg),
            "png" => Ok(Format::Png),
            _ => Err(miga::Error::invalid(
                "--plot",
                path.display(),
                "a file name ending in .svg or .png (the format follows the extension)",
            )),
        }
    }
}

/// An axis range: linear, or logarithmic over whole decades.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Scale {
    Linear { lo: f64, hi: f64 },
    Log { lo: f64, hi: f64 },
}

impl Scale {
    /// The scale for `values` (non-finite ones ignored): logarithmic from the decade below
    /// the smallest to the decade above the largest when all are positive and the largest
    /// is at least ten times the smallest; otherwise linear with 5% margins.
    pub fn of(values: impl IntoIterator<Item = f64>) -> Scale {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in values.into_iter().filter(|v| v.is_finite()) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
        if !lo.is_finite() {
            return Scale::Linear { lo: 0.0, hi: 1.0 };
        }
        if lo > 0.0 && hi >= 10.0 * lo {
            let (a, b) = (lo.log10().floor(), hi.log10().ceil());
            return Scale::Log {
                lo: 10f64.powf(a),
                hi: 10f64.powf(b.max(a + 1.0)),
            };
        }
        let pad = if hi > lo {
            0.05 * (hi - lo)
        } else {
            0.1 * lo.abs().max(1.0)
        };
        Scale::Linear {
            lo: lo - pad,
            hi: hi + pad,
        }
    }

    /// Whole decades the axis spans (0 for a linear axis).
    pub fn decades(&self) -> u32 {
        match *self {
            Scale::Log { lo, hi } => (hi / lo).log10().round().max(1.0) as u32,
            Scale::Linear { .. } => 0,
        }
    }
}

/// Checks, before any long work, that `path` names a format this module writes, that it can
/// be written, and that a font for the plot's text can be loaded.
pub fn target(path: &Path) -> miga::Result<Format> {
    let format = Format::of(path)?;
    miga::io::vol::check_writable(&[("--plot", path)])?;
    font(path)?;
    Ok(format)
}

/// Draws `figure` into `path` (SVG or PNG by extension), all or nothing.
pub fn write(figure: &Figure, path: &Path) -> miga::Result<()> {
    let format = target(path)?;
    let bytes = draw::encode(figure, format).map_err(|message| miga::Error::Image {
        path: path.to_path_buf(),
        message,
    })?;
    miga::io::vol::write_atomic(path, &bytes)
}

/// Where a sans-serif TrueType font is looked for when `MIGA_FONT` is not set: Debian and
/// Ubuntu, Arch, Fedora (DejaVu, then Liberation).
const FONT_PATHS: [&str; 5] = [
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
    "/usr/share/fonts/liberation-sans/LiberationSans-Regular.ttf",
];

/// Registers the font as plotters' "sans-serif" once per process; later calls return the
/// first call's outcome.
fn font(plot: &Path) -> miga::Result<()> {
    static LOADED: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    let outcome = LOADED.get_or_init(|| {
        let chosen: Option<PathBuf> = match std::env::var_os("MIGA_FONT") {
            Some(p) => Some(PathBuf::from(p)),
            None => FONT_PATHS.iter().map(PathBuf::from).find(|p| p.is_file()),
        };
        let Some(file) = chosen else {
            return Err("no font for the plot's text: install one (Debian/Ubuntu: \
                        `apt-get install fonts-dejavu-core`) or set MIGA_FONT to a .ttf file"
                .to_string());
        };
        let bytes = std::fs::read(&file).map_err(|e| {
            format!(
                "cannot read the font {} ({e}); set MIGA_FONT to a readable .ttf file",
                file.display()
            )
        })?;
        // plotters keeps fonts for the whole process (it wants `'static` bytes): one font,
        // leaked once.
        let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
        plotters::style::register_font("sans-serif", plotters::style::FontStyle::Normal, bytes)
            .map_err(|_| {
                format!(
                    "{} is not a TrueType/OpenType font; set MIGA_FONT to a .ttf file",
                    file.display()
                )
            })?;
        Ok(file)
    });
    match outcome {
        Ok(_) => Ok(()),
        Err(message) => Err(miga::Error::Image {
            path: plot.to_path_buf(),
            message: message.clone(),
        }),
    }
}
