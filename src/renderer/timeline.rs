//! The settings a frame's span carries in a trace (see [`crate::trace`]).

use crate::scene::Scene;
use serde_json::{json, Value};

/// The settings that decide a frame's cost, and the device it ran on.
pub(super) fn settings(scene: &Scene, device: &str) -> Value {
    let r = &scene.render;
    json!({
        "width": scene.image.width,
        "height": scene.image.height,
        "steps": r.steps,
        "shadows": r.shadows.name(),
        "shadow_steps": r.shadow_steps,
        "light_method": scene.light_method().name(),
        "light_res": r.light_res,
        "light_format": r.light_format,
        "device": device,
    })
}
