//! `miga ode-bench`: the solvers' work–precision table.

use anyhow::Context;
use miga::crumb::ode::bench::{self, BenchRow};
use std::path::PathBuf;

/// Arguments of `miga ode-bench`.
#[derive(clap::Args)]
pub struct Args {
    /// Print the table as one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Also write the table as CSV.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// A short ladder of settings (seconds instead of tens of seconds).
    #[arg(long)]
    pub quick: bool,
}

/// Runs `miga ode-bench`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let rows = bench::run(args.quick);
    eprintln!(
        "{:<22} {:<9} {:<11} {:>10} {:>11} {:>9}  status",
        "problem", "solver", "setting", "error", "seconds", "steps"
    );
    for r in &rows {
        let err = r.error.map_or("-".into(), |e| format!("{e:.2e}"));
        eprintln!(
            "{:<22} {:<9} {:<11} {:>10} {:>11.3e} {:>9}  {}",
            r.problem, r.solver, r.setting, err, r.seconds, r.steps, r.status
        );
    }
    if let Some(path) = &args.csv {
        miga::vol::write_atomic(path, csv(&rows).as_bytes())?;
    }
    if args.json {
        let out = serde_json::json!({ "rows": rows });
        println!(
            "{}",
            serde_json::to_string(&out).context("encoding the table")?
        );
    }
    Ok(())
}

fn csv(rows: &[BenchRow]) -> String {
    let mut s = String::from("problem,solver,setting,error,seconds,steps,evals,status\n");
    for r in rows {
        let err = r.error.map_or(String::new(), |e| format!("{e:e}"));
        let status = r.status.replace('"', "'");
        s += &format!(
            "{},{},{},{err},{:e},{},{},\"{status}\"\n",
            r.problem, r.solver, r.setting, r.seconds, r.steps, r.evals
        );
    }
    s
}
