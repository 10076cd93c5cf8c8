use super::*;
use std::time::Duration;

fn near(v: &Value, want: f64) -> bool {
    v.as_f64().is_some_and(|x| (x - want).abs() < 1e-6)
}

fn gpu(name: &str, start_ns: f64, end_ns: f64) -> GpuSpan {
    GpuSpan {
        name: name.into(),
        copy: false,
        start_ns,
        end_ns,
    }
}

#[test]
fn gpu_spans_end_at_the_fence_and_keep_their_durations() {
    let mut trace = Trace::new();
    let t0 = trace.origin + Duration::from_micros(100);
    let sub = Submission {
        started: t0 + Duration::from_micros(10),
        signalled: t0 + Duration::from_micros(1010),
        spans: vec![gpu("a", 0.0, 300_000.0), gpu("b", 300_000.0, 800_000.0)],
    };
    trace.frame(
        t0,
        &sub,
        t0 + Duration::from_micros(1500),
        json!({"steps": 7}),
    );
    let v = trace.to_json("test");
    let events = v["traceEvents"].as_array().unwrap();
    let find = |n: &str| events.iter().find(|e| e["name"] == n).unwrap();
    // b ends at the fence (1110 µs); a starts 800 µs before that.
    assert!(near(&find("b")["ts"], 1110.0 - 500.0), "{v}");
    assert!(
        near(&find("a")["ts"], 310.0) && near(&find("a")["dur"], 300.0),
        "{v}"
    );
    let wait = find("submit+wait");
    assert!(near(&wait["args"]["gpu_clock_error_us"], 200.0), "{v}");
    let frame = find("frame 0");
    assert!(
        near(&frame["ts"], 100.0) && near(&frame["dur"], 1500.0),
        "{v}"
    );
    assert_eq!(frame["args"]["steps"], 7);
    assert!(near(&find("readback")["dur"], 490.0), "{v}");
    assert_eq!(events.iter().filter(|e| e["ph"] == "M").count(), 5);
}

#[test]
fn only_the_last_frames_are_kept_and_tags_reach_the_later_ones() {
    let mut trace = Trace::keeping_last(2);
    let t = trace.origin;
    let sub = Submission {
        started: t,
        signalled: t,
        spans: vec![],
    };
    for _ in 0..5 {
        trace.frame(t, &sub, t, json!({}));
    }
    trace.tag_frames(4, |i| json!({ "warm_up": i == 0 }));
    let v = trace.to_json("test");
    let frames: Vec<&Value> = v["traceEvents"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["cat"] == "frame")
        .collect();
    assert_eq!(trace.frames_recorded(), 5);
    assert_eq!(frames.len(), 2);
    assert_eq!(
        (
            frames[0]["args"]["frame"].as_u64(),
            frames[1]["args"]["frame"].as_u64()
        ),
        (Some(3), Some(4))
    );
    assert!(frames[0]["args"].get("warm_up").is_none());
    assert_eq!(frames[1]["args"]["warm_up"], true);
}
