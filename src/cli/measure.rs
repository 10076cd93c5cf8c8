//! Shared by `bench`, `sweep` and `profile`: GPU time per pass as the median of several frames
//! after a warm-up (the light volume recomputed every frame, so its pass is timed too), and
//! error against the CPU reference on a stratified set of pixels.

use miga::gpu::renderer::{Frame, Renderer};
use miga::gpu::vk::profiler::PassTiming;
use miga::model::scene::{Scene, ShadowMode};
use miga::model::volume::Volume;
use miga::verify::measure::{error_stats, stratified_pixels, ErrorStats};
use miga::verify::reference::Model;
use serde::Serialize;
use std::time::Instant;

/// Options every measuring subcommand takes.
#[derive(clap::Args, Clone)]
pub struct MeasureArgs {
    /// Image width (overrides [image] width).
    #[arg(long)]
    pub width: Option<u32>,
    /// Image height (overrides [image] height).
    #[arg(long)]
    pub height: Option<u32>,
    /// Frames timed per configuration after one warm-up frame (the median is reported).
    #[arg(long, default_value_t = 3)]
    pub frames: u32,
    /// Pixels on which the reference is evaluated (one per stratum of a grid).
    #[arg(long, default_value_t = 1024)]
    pub pixels: u32,
}

impl MeasureArgs {
    /// Applies the image-size overrides to `scene` and validates it.
    pub fn apply(&self, scene: &mut Scene) -> miga::Result<()> {
        scene.image.width = self.width.unwrap_or(scene.image.width);
        scene.image.height = self.height.unwrap_or(scene.image.height);
        scene.validate()
    }
}

/// The reference radiance of a scene at a stratified set of its pixels.
pub struct Reference {
    pub pixels: Vec<(u32, u32)>,
    pub values: Vec<[f64; 3]>,
    pub seconds: f64,
}

impl Reference {
    /// Evaluates the reference of `scene` on `count` stratified pixels, on all cores.
    pub fn new(scene: &Scene, volume: &Volume, count: u32) -> Self {
        let started = Instant::now();
        let pixels = stratified_pixels(scene.image.width, scene.image.height, count, 7);
        let bar = super::progress::Bar::new("reference");
        let values = Model::new(scene, volume).evaluate_with_progress(&pixels, &mut |f| bar.set(f));
        bar.finish();
        let seconds = started.elapsed().as_secs_f64();
        eprintln!(
            "miga: reference on {} pixels in {seconds:.1} s",
            pixels.len()
        );
        Reference {
            pixels,
            values,
            seconds,
        }
    }

    /// Error of `frame` against this reference.
    pub fn error(&self, frame: &Frame) -> ErrorStats {
        error_stats(frame, &self.pixels, &self.values)
    }
}

/// One configuration, measured.
#[derive(Clone, Debug, Serialize)]
pub struct Measured {
    /// Median GPU time of each pass.
    pub passes: Vec<PassTiming>,
    pub total_gpu_ms: f64,
    pub light_ms: f64,
    pub march_ms: f64,
    pub rmse: f64,
    pub max_err: f64,
}

/// Renders `scene` once to warm up and `frames` times more, recomputing the light volume each
/// time, and reports the median of each pass and the last frame's error.
pub fn measure(
    renderer: &mut Renderer,
    scene: &Scene,
    frames: u32,
    reference: &Reference,
) -> miga::Result<Measured> {
    let mut samples: Vec<Vec<PassTiming>> = Vec::new();
    let mut last = None;
    for i in 0..=frames.max(1) {
        renderer.invalidate_light();
        let frame = renderer.render(scene)?;
        if i > 0 {
            samples.push(frame.timings.clone());
        }
        last = Some(frame);
    }
    let err = last
        .as_ref()
        .map(|f| reference.error(f))
        .unwrap_or_default();
    let names: Vec<String> = samples
        .first()
        .map(|t| t.iter().map(|p| p.name.clone()).collect())
        .unwrap_or_default();
    let passes: Vec<PassTiming> = names
        .iter()
        .map(|name| {
            let mut v: Vec<f64> = samples
                .iter()
                .filter_map(|t| t.iter().find(|p| &p.name == name).map(|p| p.gpu_ms))
                .collect();
            PassTiming {
                name: name.clone(),
                gpu_ms: median(&mut v),
            }
        })
        .collect();
    let sum = |light: bool| -> f64 {
        passes
            .iter()
            .filter(|p| p.name.starts_with("light") == light)
            .map(|p| p.gpu_ms)
            .sum::<f64>()
            + 0.0 // an empty sum is -0.0
    };
    Ok(Measured {
        total_gpu_ms: sum(true) + sum(false),
        light_ms: sum(true),
        march_ms: sum(false),
        passes,
        rmse: err.rmse,
        max_err: err.max_err,
    })
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    if v.len() % 2 == 1 {
        v[m]
    } else {
        0.5 * (v[m - 1] + v[m])
    }
}

/// A short label of the shadow method a scene uses: none, naive, or its light method (march,
/// sweep or shear).
pub fn method_label(scene: &Scene) -> &'static str {
    match scene.render.shadows {
        ShadowMode::None => "none",
        ShadowMode::Naive => "naive",
        ShadowMode::Precomputed => scene.light_method().name(),
    }
}
