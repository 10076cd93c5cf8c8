//! The foundation's performance target, in one run: the default bread slice at full size
//! (1440×990, 140 steps), GPU ms per pass with precomputed shadows (median of 5 frames after
//! a warm-up) and with naive shadow rays (median of 2), and their ratio.
//! Run: `cargo bench --bench full_frame` (set MIGA_BENCH_NAIVE_FRAMES=1 to save time).

use miga::renderer::Renderer;
use miga::scene::{Scene, ShadowMode};
use miga::vk::{Context, ContextOptions, Validation};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    if std::env::args().any(|a| a == "--list") {
        return; // `cargo bench -- --list` asks every bench for its names
    }
    let ctx = Context::new(&ContextOptions {
        device: None,
        validation: Validation::Off,
    })
    .expect("Vulkan device");
    let base = Scene::builtin_default();
    let volume = miga::crumb::generate(
        &base.crumb,
        base.volume.size as usize,
        base.volume.seed,
        &mut |_| {},
    )
    .expect("crumb");
    let mut renderer = Renderer::new(&ctx, &volume).expect("renderer");
    let naive_frames: usize = std::env::var("MIGA_BENCH_NAIVE_FRAMES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(2);
    let mut results = Vec::new();
    for (mode, frames) in [
        (ShadowMode::Precomputed, 5),
        (ShadowMode::Naive, naive_frames),
        (ShadowMode::None, 3),
    ] {
        let mut scene = base.clone();
        scene.render.shadows = mode;
        let mut small = scene.clone();
        small.image.width = 64;
        small.image.height = 44;
        renderer.render(&small).expect("warm-up"); // pipelines compile lazily on first dispatch
        let mut totals = Vec::new();
        let mut light = Vec::new();
        for i in 0..frames {
            scene.light.direction[0] = base.light.direction[0] + 1e-6 * (i as f32 + 1.0); // force the light pass
            let f = renderer.render(&scene).expect("frame");
            light.push(
                f.timings
                    .iter()
                    .filter(|t| t.name == "light_volume")
                    .map(|t| t.gpu_ms)
                    .sum(),
            );
            totals.push(f.total_gpu_ms());
            eprintln!("{:<12} frame {i}: {:.1} ms", mode.name(), f.total_gpu_ms());
        }
        results.push((mode, median(totals), median(light)));
    }
    println!("device: {}", ctx.device_name);
    println!(
        "{:<12} {:>12} {:>14}",
        "shadows", "total ms", "light pass ms"
    );
    for (mode, total, light) in &results {
        println!("{:<12} {:>12.1} {:>14.1}", mode.name(), total, light);
    }
    println!("naive / precomputed: {:.1}x", results[1].1 / results[0].1);
}
