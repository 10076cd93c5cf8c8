//! Measures `miga generate` (release): wall time and peak resident memory per grid size and
//! thread count, each run in a process of its own so its peak is its own.
//!
//! `cargo bench --bench generate` runs pan1 at 256³ and 512³ on 1 and 2 threads;
//! `MIGA_BENCH_SIZES=512,1024 MIGA_BENCH_THREADS=1,2 MIGA_BENCH_PRESET=pan1` choose others,
//! and `MIGA_BENCH_SEQUENTIAL=1` adds the sequential (paper-order) run at each size.

use std::process::Command;

fn list(var: &str, default: &str) -> Vec<String> {
    std::env::var(var)
        .unwrap_or_else(|_| default.into())
        .split(',')
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .collect()
}

fn run(preset: &str, size: &str, extra: &[&str]) -> Option<serde_json::Value> {
    let out = std::env::temp_dir().join(format!("miga-bench-generate-{size}.vol"));
    let r = Command::new(env!("CARGO_BIN_EXE_miga"))
        .args([
            "generate", "--preset", preset, "--size", size, "--json", "-o",
        ])
        .arg(&out)
        .args(extra)
        .output()
        .ok()?;
    let _ = std::fs::remove_file(&out);
    if !r.status.success() {
        eprintln!("{}", String::from_utf8_lossy(&r.stderr));
        return None;
    }
    serde_json::from_slice(&r.stdout).ok()
}

fn main() {
    // `cargo bench` passes --bench; `cargo test --benches` passes nothing we need.
    if std::env::args().any(|a| a == "--list") {
        return;
    }
    let preset = std::env::var("MIGA_BENCH_PRESET").unwrap_or_else(|_| "pan1".into());
    let sequential = std::env::var("MIGA_BENCH_SEQUENTIAL").is_ok_and(|v| v == "1");
    println!("preset size order threads grow_s total_s peak_rss_MiB");
    for size in list("MIGA_BENCH_SIZES", "256,512") {
        let mut runs: Vec<(String, Vec<String>)> = list("MIGA_BENCH_THREADS", "1,2")
            .into_iter()
            .map(|t| (t.clone(), vec!["--threads".to_string(), t]))
            .collect();
        if sequential {
            runs.push(("1".into(), vec!["--sequential".into()]));
        }
        for (threads, args) in runs {
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let Some(v) = run(&preset, &size, &args) else {
                println!("{preset} {size} failed");
                continue;
            };
            let mib = v["peak_rss_bytes"].as_f64().unwrap_or(f64::NAN) / f64::from(1 << 20);
            println!(
                "{preset} {size} {} {threads} {:.2} {:.2} {mib:.0}",
                v["order"].as_str().unwrap_or("?"),
                v["grow_seconds"].as_f64().unwrap_or(f64::NAN),
                v["total_seconds"].as_f64().unwrap_or(f64::NAN),
            );
        }
    }
}
