//! A progress bar on stderr, shown only once work has taken longer than a second.

use std::io::Write;
use std::time::{Duration, Instant};

/// Prints `label [#####.....] 42%` on stderr, redrawn at most ten times a second.
pub struct Bar {
    label: String,
    started: Instant,
    last_draw: Option<Instant>,
    shown: bool,
}

impl Bar {
    /// Starts timing; nothing is drawn during the first second.
    pub fn new(label: &str) -> Self {
        Bar {
            label: label.to_string(),
            started: Instant::now(),
            last_draw: None,
            shown: false,
        }
    }

    /// Updates the fraction done (0..=1).
    pub fn set(&mut self, fraction: f32) {
        let now = Instant::now();
        if now.duration_since(self.started) < Duration::from_secs(1) {
            return;
        }
        if self
            .last_draw
            .is_some_and(|t| now.duration_since(t) < Duration::from_millis(100))
        {
            return;
        }
        self.last_draw = Some(now);
        self.shown = true;
        let f = fraction.clamp(0.0, 1.0);
        let filled = (f * 30.0).round() as usize;
        eprint!(
            "\r{} [{}{}] {:3.0}%",
            self.label,
            "#".repeat(filled),
            ".".repeat(30 - filled),
            f * 100.0
        );
        let _ = std::io::stderr().flush();
    }

    /// Ends the bar's line if it was drawn.
    pub fn finish(&mut self) {
        if self.shown {
            self.shown = false;
            self.last_draw = None;
            self.set_done();
        }
    }

    fn set_done(&self) {
        eprintln!("\r{} [{}] 100%", self.label, "#".repeat(30));
    }
}
