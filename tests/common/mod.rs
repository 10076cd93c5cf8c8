//! Shared helpers for the GPU tests: a validated context and scene builders.
#![allow(dead_code)] // each test binary uses a different subset of these helpers

use miga::renderer::{Frame, Renderer};
use miga::scene::{CrustShape, LightKind, Scene};
use miga::vk::{Context, ContextOptions, Validation};
use miga::vol::Volume;

/// Renders `scene` with `volume` on a context with validation (synchronization included)
/// required, and asserts that validation reported nothing, leaks at shutdown included.
pub fn render_validated(volume: &Volume, scenes: &[Scene]) -> Vec<Frame> {
    let ctx = Context::new(&ContextOptions { device: None, validation: Validation::On })
        .expect("a Vulkan device with validation layers (apt-get install mesa-vulkan-drivers vulkan-validationlayers)");
    assert!(ctx.validation_enabled());
    let debug = ctx.debug_state();
    let frames = {
        let mut renderer = Renderer::new(&ctx, volume).expect("renderer");
        scenes
            .iter()
            .map(|s| renderer.render(s).expect("render"))
            .collect()
    };
    drop(ctx);
    assert_eq!(
        debug.errors(),
        0,
        "validation errors: {:#?}",
        debug.messages()
    );
    frames
}

/// A scene that sees only absorption: no light, no emission, white background.
pub fn absorption_scene(width: u32, height: u32, extinction: f32) -> Scene {
    let mut s = Scene::default();
    s.image.width = width;
    s.image.height = height;
    s.image.background = [1.0, 1.0, 1.0];
    s.light.kind = LightKind::None;
    s.crust.shape = CrustShape::None;
    s.cut.clear();
    s.material.extinction = extinction;
    s.material.ambient = 0.0;
    s.material.diffuse = 0.0;
    s.material.specular = 0.0;
    s.render.min_transmittance = 0.0;
    s
}

/// Root-mean-square difference of the RGB channels of two frames of one size.
pub fn rmse(a: &Frame, b: &Frame) -> f64 {
    assert_eq!((a.width, a.height), (b.width, b.height));
    miga::check::rms(a, b)
}

/// Runs `f` with a context that has validation required, then drops the context and asserts
/// that validation reported nothing, leaks at shutdown included.
pub fn with_validated_context<T>(f: impl FnOnce(&std::sync::Arc<Context>) -> T) -> T {
    let ctx = Context::new(&ContextOptions {
        device: None,
        validation: Validation::On,
    })
    .expect("a Vulkan device with validation layers");
    assert!(ctx.validation_enabled());
    let debug = ctx.debug_state();
    let value = f(&ctx);
    drop(ctx);
    assert_eq!(
        debug.errors(),
        0,
        "validation errors: {:#?}",
        debug.messages()
    );
    value
}

/// A smooth field (no jumps: the midpoint rule's order is 2 only without them).
pub fn smooth_volume(n: usize) -> Volume {
    let mut v = Volume::filled([n; 3], 0.0);
    for z in 0..n {
        for y in 0..n {
            for x in 0..n {
                let c = |i: usize| (i as f32 + 0.5) / n as f32 * std::f32::consts::TAU;
                let idx = v.index(x, y, z);
                v.data[idx] = 0.5 + 0.3 * (c(x)).sin() * (1.3 * c(y)).cos() + 0.15 * c(z).cos();
            }
        }
    }
    v
}

/// RMSE of the GPU against the reference for each primary step count (naive shadows with as
/// many steps, so the shadow error shrinks alike).
pub fn errors_by_steps(s: &Scene, v: &Volume, steps: &[u32]) -> Vec<f64> {
    let scenes: Vec<Scene> = steps
        .iter()
        .map(|&n| {
            let mut s = s.clone();
            s.render.steps = n;
            s.render.shadow_steps = n;
            s
        })
        .collect();
    let frames = render_validated(v, &scenes);
    let (w, h) = (s.image.width, s.image.height);
    let pixels = miga::reference::stratified_pixels(w, h, w * h, 5);
    let reference = miga::reference::Model::new(s, v).evaluate(&pixels);
    frames
        .iter()
        .map(|f| miga::reference::error_stats(f, &pixels, &reference).rmse)
        .collect()
}

/// A smooth field in an open box, no crust or cut, naive shadows, no early stop: the march
/// converges to the reference at second order here.
pub fn smooth_scene(width: u32, height: u32) -> Scene {
    let mut s = Scene::default();
    s.image.width = width;
    s.image.height = height;
    s.cut.clear();
    s.crust.shape = CrustShape::None;
    s.material.extinction = 4.0;
    s.material.specular = 0.0;
    s.render.min_transmittance = 0.0;
    s.render.shadows = miga::scene::ShadowMode::Naive;
    s
}

/// Runs the `miga` binary with `args`, validation layers on.
pub fn miga(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_miga"))
        .args(args)
        .env("MIGA_VALIDATION", "1")
        .output()
        .expect("the miga binary runs")
}

/// A fresh, empty folder for one test (named after it and this test process).
pub fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("miga-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// What a run of the binary wrote to stderr.
pub fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The events of a Chrome trace event format file written by `--trace`.
pub fn trace_events(path: &std::path::Path) -> Vec<serde_json::Value> {
    let text = std::fs::read_to_string(path).expect("the trace was written");
    let trace: serde_json::Value = serde_json::from_str(&text).expect("the trace is JSON");
    trace["traceEvents"]
        .as_array()
        .expect("a traceEvents array")
        .clone()
}

/// The complete ("X") events of `events` on the track `tid` with category `cat`.
pub fn trace_spans<'a>(
    events: &'a [serde_json::Value],
    tid: u32,
    cat: &str,
) -> Vec<&'a serde_json::Value> {
    events
        .iter()
        .filter(|e| e["ph"] == "X" && e["tid"] == tid && e["cat"] == cat)
        .collect()
}

/// Start and end (µs) of a trace span.
pub fn span_bounds(e: &serde_json::Value) -> (f64, f64) {
    let ts = e["ts"].as_f64().expect("ts");
    (ts, ts + e["dur"].as_f64().expect("dur"))
}

/// The tids of the tracks that thread-name metadata names "GPU" and "CPU".
pub fn trace_tracks(events: &[serde_json::Value]) -> (u32, u32) {
    let tid = |name: &str| {
        events
            .iter()
            .find(|e| e["ph"] == "M" && e["name"] == "thread_name" && e["args"]["name"] == name)
            .and_then(|e| e["tid"].as_u64())
            .unwrap_or_else(|| panic!("no thread_name metadata for {name}")) as u32
    };
    (tid("GPU"), tid("CPU"))
}
