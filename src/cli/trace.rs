//! `--trace FILE.json` of `render`, `bench` and `view`: where the timeline goes, refused
//! before any long work when it cannot be written (see `miga::io::trace` for the format).

use miga::io::trace::Trace;
use miga::model::scene::{Scene, VolumeSource};
use std::path::PathBuf;

/// Frames a viewer session keeps in its trace: the last ones, written when it exits.
pub const VIEW_FRAMES_KEPT: usize = 1000;

/// The `--trace` option.
#[derive(clap::Args, Clone, Default)]
pub struct TraceArgs {
    /// Write a timeline here: GPU passes and copies by their timestamps on one track, CPU
    /// phases on another, per frame with its settings (Chrome trace event format JSON: open it
    /// in https://ui.perfetto.dev or chrome://tracing). `view` keeps the last 1000 frames.
    #[arg(long, value_name = "FILE.json")]
    pub trace: Option<PathBuf>,
}

impl TraceArgs {
    /// Refuses an unwritable path; call before the long work starts.
    pub fn check(&self) -> miga::Result<()> {
        match &self.trace {
            Some(path) => miga::io::vol::check_writable(&[("--trace", path)]),
            None => Ok(()),
        }
    }

    /// Writes `trace` (its process named `process`) if a path was given.
    pub fn write(&self, trace: &Trace, process: &str) -> miga::Result<()> {
        if let Some(path) = &self.trace {
            trace.write(path, process)?;
            eprintln!("miga: wrote trace {}", path.display());
        }
        Ok(())
    }
}

/// The CPU phase that makes the scene's density: reading a file, noise, or growing crumb.
pub fn volume_phase(scene: &Scene) -> &'static str {
    match scene.volume.source {
        VolumeSource::Crumb => "grow crumb",
        VolumeSource::Noise => "noise density",
        _ => "read volume",
    }
}
