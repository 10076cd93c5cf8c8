//! The renderer's timeline (see [`crate::io::trace`]): handing it a trace, and the settings each
//! frame's span carries.

use super::Renderer;
use crate::io::trace::Trace;
use crate::model::scene::Scene;
use serde_json::{json, Value};

impl Renderer {
    /// Records every later frame into `trace` (after the density upload, added now).
    pub fn set_trace(&mut self, mut trace: Trace) {
        for (staged, upload) in &self.upload {
            trace.cpu("stage density", *staged, upload.started);
            trace.submission("upload", upload);
        }
        self.trace = Some(trace);
    }

    /// The timeline being recorded, if any.
    pub fn trace_mut(&mut self) -> Option<&mut Trace> {
        self.trace.as_mut()
    }

    /// Stops recording and hands back the timeline.
    pub fn take_trace(&mut self) -> Option<Trace> {
        self.trace.take()
    }
}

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
