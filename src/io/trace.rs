//! Timelines in the Chrome trace event format (opens in Perfetto and chrome://tracing): one
//! track for GPU work placed by its timestamp queries, one for CPU phases, grouped per frame
//! with the frame's settings as arguments.
//!
//! Clocks: CPU spans are `Instant`s counted from the trace's origin. A submission's GPU spans
//! are in device nanoseconds; they are placed on the host clock by aligning the end of the last
//! span with the host instant taken right after the submission's fence wait returned (the
//! device may not offer VK_EXT_calibrated_timestamps; lavapipe does not). The true offset lies
//! between that and the one that puts the first span's start at the submission's start, so
//! each submission records the width of that interval as `gpu_clock_error_us`: the GPU spans
//! may sit up to that much later than they ran, never earlier, and always inside their
//! submission's CPU span.

use crate::error::Result;
use serde::Serialize;
use serde_json::{json, Value};
use std::collections::VecDeque;
use std::path::Path;
use std::time::Instant;

/// Start and end of one timed span of GPU work, in device nanoseconds (timestamp ticks times
/// the device's timestampPeriod) counted from the first timestamp of its command buffer.
#[derive(Clone, Debug, PartialEq)]
pub struct GpuSpan {
    pub name: String,
    /// A copy (upload, readback) rather than a pass: not part of `Profiler::results` (src/gpu/vk/profiler.rs).
    pub copy: bool,
    pub start_ns: f64,
    pub end_ns: f64,
}

/// Thread id of the GPU track.
pub const GPU_TRACK: u32 = 1;
/// Thread id of the CPU track.
pub const CPU_TRACK: u32 = 2;

/// One event of the Chrome trace event format: a complete span ("X") or metadata ("M").
#[derive(Clone, Debug, Serialize)]
pub struct Event {
    pub name: String,
    pub cat: &'static str,
    pub ph: &'static str,
    /// Start in microseconds from the trace's origin.
    pub ts: f64,
    /// Duration in microseconds.
    pub dur: f64,
    pub pid: u32,
    pub tid: u32,
    #[serde(skip_serializing_if = "Value::is_null")]
    pub args: Value,
}

/// One submission's host instants and its GPU spans (in device nanoseconds).
#[derive(Clone, Debug)]
pub struct Submission {
    /// Just before the commands were recorded and submitted.
    pub started: Instant,
    /// Right after the fence wait returned.
    pub signalled: Instant,
    pub spans: Vec<GpuSpan>,
}

/// A timeline being recorded: events outside frames, and the frames, of which only the last
/// `keep` are kept (a viewer session records frames until it exits).
#[derive(Clone, Debug)]
pub struct Trace {
    origin: Instant,
    events: Vec<Event>,
    frames: VecDeque<Vec<Event>>,
    keep: usize,
    recorded: u64,
}

impl Default for Trace {
    fn default() -> Self {
        Trace::keeping_last(usize::MAX)
    }
}

impl Trace {
    /// A trace that keeps every frame.
    pub fn new() -> Self {
        Trace::default()
    }

    /// A trace that keeps only the last `frames` frames (at least one).
    pub fn keeping_last(frames: usize) -> Self {
        Trace {
            origin: Instant::now(),
            events: Vec::new(),
            frames: VecDeque::new(),
            keep: frames.max(1),
            recorded: 0,
        }
    }

    fn us(&self, t: Instant) -> f64 {
        t.saturating_duration_since(self.origin).as_secs_f64() * 1e6
    }

    fn span(&self, name: &str, cat: &'static str, start: Instant, end: Instant) -> Event {
        let ts = self.us(start);
        Event {
            name: name.to_string(),
            cat,
            ph: "X",
            ts,
            dur: (self.us(end) - ts).max(0.0),
            pid: 1,
            tid: CPU_TRACK,
            args: Value::Null,
        }
    }

    /// A CPU phase outside frames (generation, upload, encode, write).
    pub fn cpu(&mut self, name: &str, start: Instant, end: Instant) {
        let event = self.span(name, "cpu", start, end);
        self.events.push(event);
    }

    /// Runs `f` as a CPU phase named `name`.
    pub fn time<T>(&mut self, name: &str, f: impl FnOnce() -> T) -> T {
        let start = Instant::now();
        let value = f();
        self.cpu(name, start, Instant::now());
        value
    }

    /// The CPU span of a submission (named `name`) and its GPU spans on the GPU track.
    fn submission_events(&self, name: &str, sub: &Submission) -> Vec<Event> {
        let mut cpu = self.span(name, "cpu", sub.started, sub.signalled);
        let first = sub
            .spans
            .iter()
            .map(|s| s.start_ns)
            .fold(f64::INFINITY, f64::min);
        let last = sub.spans.iter().map(|s| s.end_ns).fold(0.0, f64::max);
        let end_us = cpu.ts + cpu.dur;
        if first.is_finite() {
            cpu.args = json!({ "gpu_clock_error_us": (cpu.dur - (last - first) * 1e-3).max(0.0) });
        }
        let mut events = vec![cpu];
        events.extend(sub.spans.iter().map(|s| Event {
            name: s.name.clone(),
            cat: if s.copy { "copy" } else { "pass" },
            ph: "X",
            ts: end_us - (last - s.start_ns) * 1e-3,
            dur: (s.end_ns - s.start_ns) * 1e-3,
            pid: 1,
            tid: GPU_TRACK,
            args: Value::Null,
        }));
        events
    }

    /// A submission outside frames (an upload): its CPU span and its GPU spans.
    pub fn submission(&mut self, name: &str, sub: &Submission) {
        let events = self.submission_events(name, sub);
        self.events.extend(events);
    }

    /// Records one frame: its span (from `started` to the end of the readback) with `args`,
    /// the CPU phases "prepare", "submit+wait" and "readback", and the GPU spans.
    pub fn frame(&mut self, started: Instant, sub: &Submission, read_back: Instant, args: Value) {
        let index = self.recorded;
        let mut frame = self.span(&format!("frame {index}"), "frame", started, read_back);
        frame.args = args;
        frame.args["frame"] = json!(index);
        let mut events = vec![frame, self.span("prepare", "cpu", started, sub.started)];
        events.extend(self.submission_events("submit+wait", sub));
        events.push(self.span("readback", "cpu", sub.signalled, read_back));
        self.frames.push_back(events);
        self.recorded += 1;
        while self.frames.len() > self.keep {
            self.frames.pop_front();
        }
    }

    /// A CPU phase of the last frame that follows its readback (presenting it, say).
    pub fn in_frame(&mut self, name: &str, start: Instant, end: Instant) {
        let event = self.span(name, "cpu", start, end);
        match self.frames.back_mut() {
            Some(frame) => frame.push(event),
            None => self.events.push(event),
        }
    }

    /// Frames recorded so far, dropped ones included.
    pub fn frames_recorded(&self) -> u64 {
        self.recorded
    }

    /// Adds the arguments `tag(i)` to the span of each kept frame numbered `from` or later, `i`
    /// counting from `from` (a bench marks its warm-up frames and its configurations).
    pub fn tag_frames(&mut self, from: u64, tag: impl Fn(u64) -> Value) {
        let first_kept = self.recorded - self.frames.len() as u64;
        for (k, frame) in self.frames.iter_mut().enumerate() {
            let index = first_kept + k as u64;
            if index < from {
                continue;
            }
            if let (Some(span), Value::Object(extra)) = (frame.first_mut(), tag(index - from)) {
                for (key, value) in extra {
                    span.args[key] = value;
                }
            }
        }
    }

    /// The trace as a Chrome trace event format object, its process named `process`.
    pub fn to_json(&self, process: &str) -> Value {
        let meta = |name: &str, tid: u32, args: Value| json!({ "name": name, "ph": "M", "pid": 1, "tid": tid, "args": args });
        let mut events = vec![
            meta("process_name", 0, json!({ "name": process })),
            meta("thread_name", GPU_TRACK, json!({ "name": "GPU" })),
            meta("thread_name", CPU_TRACK, json!({ "name": "CPU" })),
            meta("thread_sort_index", GPU_TRACK, json!({ "sort_index": 0 })),
            meta("thread_sort_index", CPU_TRACK, json!({ "sort_index": 1 })),
        ];
        let spans = self.events.iter().chain(self.frames.iter().flatten());
        events.extend(spans.filter_map(|e| serde_json::to_value(e).ok()));
        json!({
            "traceEvents": events,
            "displayTimeUnit": "ms",
            "otherData": {
                "frames_recorded": self.recorded,
                "frames_kept": self.frames.len(),
            },
        })
    }

    /// Writes the trace to `path` atomically.
    pub fn write(&self, path: &Path, process: &str) -> Result<()> {
        let text = self.to_json(process).to_string();
        crate::io::vol::write_atomic(path, text.as_bytes())
    }
}

#[cfg(test)]
mod tests;
