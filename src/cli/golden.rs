//! A golden image as the error reference of `bench --golden` and `profile --golden`: a linear
//! RGB EXR of the scene's image size (e.g. a Mitsuba 3 golden of tests/fixtures/mitsuba) and
//! the per-pixel standard error of its Monte Carlo mean beside it (`NAME.stderr.exr`). miga's
//! frame is rendered `supersample` times larger per axis and box-filtered to the golden's
//! pixels (Mitsuba integrates each pixel's area), then compared with the figures of
//! docs/mitsuba.md: relative mean bias and its noise, RMSE, the noise RMSE and their ratio
//! (1 when the difference is the golden's own noise).

use super::measure::{measure_with_frame, Measured, Reference};
use miga::gpu::renderer::Renderer;
use miga::model::scene::Scene;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Options of the subcommands that measure against a golden.
#[derive(clap::Args, Clone, Default)]
pub struct GoldenArgs {
    /// Measure the image's error against this golden EXR (linear RGB at the scene's image
    /// size): mean bias and RMSE over the golden's noise, on every pixel.
    #[arg(long)]
    pub golden: Option<PathBuf>,
    /// The golden's per-pixel standard error (default: NAME.stderr.exr beside the golden).
    #[arg(long, requires = "golden")]
    pub golden_stderr: Option<PathBuf>,
    /// Pixel centres per golden pixel and axis, box-filtered (the tests of the Mitsuba
    /// goldens use 4 and 6); 1 renders pixel centres, which adds their aliasing to the RMSE.
    #[arg(long, default_value_t = 4, requires = "golden", value_parser = clap::value_parser!(u32).range(1..=16))]
    pub supersample: u32,
}

/// A golden image and its noise.
pub struct Golden {
    pub path: PathBuf,
    pub width: u32,
    pub height: u32,
    /// Linear RGB, row 0 at the top.
    pub mean: Vec<f32>,
    /// The standard error of `mean`, the same layout.
    pub stderr: Vec<f32>,
    pub supersample: u32,
}

/// How an image compares with a golden.
#[derive(Clone, Copy, Debug, Default, Serialize, PartialEq)]
pub struct GoldenError {
    /// (Σ miga − Σ golden) / Σ golden over every pixel and channel.
    pub bias: f64,
    /// The noise of `bias`: √(Σ σᵢ²) / Σ golden.
    pub bias_sigma: f64,
    pub rmse: f64,
    /// √(mean σᵢ²): the RMSE an exact image would have.
    pub noise_rmse: f64,
    /// rmse / noise_rmse.
    pub rmse_over_noise: f64,
    /// The largest absolute difference of one pixel's channel.
    pub max_err: f64,
}

fn read_rgb(flag: &str, path: &Path) -> miga::Result<(u32, u32, Vec<f32>)> {
    let img = image::open(path)
        .map_err(|e| {
            miga::Error::invalid(
                flag,
                format!("{} ({e})", path.display()),
                "a readable linear RGB EXR",
            )
        })?
        .into_rgb32f();
    let (w, h) = (img.width(), img.height());
    let data = img.into_raw();
    if data.iter().any(|v| !v.is_finite()) {
        return Err(miga::Error::invalid(
            flag,
            path.display(),
            "an image of finite values",
        ));
    }
    Ok((w, h, data))
}

/// `NAME.stderr.exr` beside `NAME.exr`.
fn stderr_beside(golden: &Path) -> PathBuf {
    let stem = golden
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    golden.with_file_name(format!("{stem}.stderr.exr"))
}

impl GoldenArgs {
    /// Loads the golden and its standard error, refused unless both are `width`×`height`.
    pub fn load(&self, width: u32, height: u32) -> miga::Result<Option<Golden>> {
        let Some(path) = &self.golden else {
            return Ok(None);
        };
        let (w, h, mean) = read_rgb("--golden", path)?;
        if (w, h) != (width, height) {
            return Err(miga::Error::invalid(
                "--golden",
                format!("{} ({w}x{h})", path.display()),
                &format!("an EXR of the scene's image size {width}x{height}"),
            ));
        }
        let stderr_path = self
            .golden_stderr
            .clone()
            .unwrap_or_else(|| stderr_beside(path));
        if !stderr_path.exists() {
            return Err(miga::Error::invalid(
                "--golden-stderr",
                stderr_path.display(),
                "the golden's per-pixel standard error: an EXR beside the golden named \
                 NAME.stderr.exr, or give its path with --golden-stderr",
            ));
        }
        let (sw, sh, stderr) = read_rgb("--golden-stderr", &stderr_path)?;
        if (sw, sh) != (w, h) || stderr.iter().any(|v| *v < 0.0) {
            return Err(miga::Error::invalid(
                "--golden-stderr",
                format!("{} ({sw}x{sh})", stderr_path.display()),
                &format!("non-negative standard errors of the golden's size {w}x{h}"),
            ));
        }
        Ok(Some(Golden {
            path: path.clone(),
            width,
            height,
            mean,
            stderr,
            supersample: self.supersample,
        }))
    }
}

impl Golden {
    /// `scene` at the golden's supersampling: `supersample` times its image size per axis,
    /// so that the golden's pixels box-filter the frame.
    pub fn supersampled(&self, scene: &Scene) -> Scene {
        let mut s = scene.clone();
        s.image.width *= self.supersample;
        s.image.height *= self.supersample;
        s
    }

    /// Compares the frame measurement `m` rendered (`rgba`, at [`Golden::supersampled`]'s
    /// size) with the golden, which is then the measurement's reference: its RMSE and
    /// maximum error replace `m`'s.
    pub fn judge(&self, m: &mut Measured, rgba: &[f32]) -> GoldenError {
        let e = self.compare(rgba);
        (m.rmse, m.max_err) = (e.rmse, e.max_err);
        e
    }

    /// Compares `rgba` (linear RGBA of `supersample` times the golden's size per axis)
    /// with the golden.
    pub fn compare(&self, rgba: &[f32]) -> GoldenError {
        let rgb = box_filter(rgba, self.width, self.height, self.supersample);
        compare(&rgb, &self.mean, &self.stderr)
    }
}

/// Measures `scene` as [`measure_with_frame`] does, against `golden` where given (rendered
/// at its supersampling and judged by it), else against the CPU `reference`.
pub fn measure(
    renderer: &mut Renderer,
    scene: &Scene,
    frames: u32,
    reference: &Reference,
    golden: Option<&Golden>,
) -> miga::Result<(Measured, Option<GoldenError>)> {
    let Some(g) = golden else {
        let (m, _) = measure_with_frame(renderer, scene, frames, reference)?;
        return Ok((m, None));
    };
    let (mut m, frame) = measure_with_frame(renderer, &g.supersampled(scene), frames, reference)?;
    let error = frame.map(|f| g.judge(&mut m, &f.rgba));
    Ok((m, error))
}

/// RGBA of a (width·ss)×(height·ss) image averaged over blocks of ss² pixels: RGB at
/// width×height.
pub fn box_filter(rgba: &[f32], width: u32, height: u32, ss: u32) -> Vec<f32> {
    let (w, h, ss) = (width as usize, height as usize, ss as usize);
    let big_w = w * ss;
    let mut out = vec![0f64; w * h * 3];
    for (i, px) in rgba.chunks_exact(4).enumerate().take(big_w * h * ss) {
        let (x, y) = (i % big_w, i / big_w);
        let dst = 3 * ((y / ss) * w + x / ss);
        for c in 0..3 {
            out[dst + c] += f64::from(px[c]);
        }
    }
    let norm = (ss * ss) as f64;
    out.iter().map(|v| (v / norm) as f32).collect()
}

/// The figures of `miga` against golden `mean` with standard error `stderr` (all RGB).
pub fn compare(miga: &[f32], mean: &[f32], stderr: &[f32]) -> GoldenError {
    let (mut m, mut g, mut d2, mut e2, mut max_err) = (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for ((a, b), e) in miga.iter().zip(mean).zip(stderr) {
        let (a, b, e) = (f64::from(*a), f64::from(*b), f64::from(*e));
        m += a;
        g += b;
        d2 += (a - b) * (a - b);
        max_err = max_err.max((a - b).abs());
        e2 += e * e;
    }
    let n = mean.len().max(1) as f64;
    let g = if g > 0.0 { g } else { f64::MIN_POSITIVE };
    let (rmse, noise_rmse) = ((d2 / n).sqrt(), (e2 / n).sqrt());
    GoldenError {
        bias: (m - g) / g,
        bias_sigma: e2.sqrt() / g,
        rmse,
        noise_rmse,
        rmse_over_noise: if noise_rmse > 0.0 {
            rmse / noise_rmse
        } else {
            f64::INFINITY
        },
        max_err,
    }
}

impl GoldenError {
    /// One line for the tables on stderr.
    pub fn line(&self) -> String {
        format!(
            "bias {:+.2}% (σ {:.3}%)  RMSE {:.5} = {:.2} × noise {:.5}",
            100.0 * self.bias,
            100.0 * self.bias_sigma,
            self.rmse,
            self.rmse_over_noise,
            self.noise_rmse
        )
    }
}

#[cfg(test)]
mod tests;
