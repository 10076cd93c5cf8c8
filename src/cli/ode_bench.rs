//! `miga ode-bench`: the solvers' work–precision table.

use super::plot;
use anyhow::Context;
use miga::gen::crumb::ode::bench::{self, BenchRow};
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
    /// Draw the work–precision diagram (time against error, one panel per problem, one line
    /// per solver) into this file: SVG or PNG by its extension.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// Runs `miga ode-bench`.
pub fn run(args: Args) -> anyhow::Result<()> {
    if let Some(path) = &args.plot {
        plot::target(path)?;
    }
    if let Some(path) = &args.csv {
        miga::io::vol::check_writable(&[("--csv", path)])?;
    }
    let bar = super::progress::Bar::new("ode-bench");
    let rows = bench::run(args.quick, &mut |f| bar.set(f));
    bar.finish();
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
        miga::io::vol::write_atomic(path, csv(&rows).as_bytes())?;
    }
    if let Some(path) = &args.plot {
        plot::write(&figure(&rows), path)?;
        eprintln!("miga: wrote {}", path.display());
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

/// Errors below this (double precision's round-off) are drawn at it, so that a log axis can
/// show an exact result.
const ERROR_FLOOR: f64 = 1e-16;

/// The work–precision diagram: per problem a panel of wall time against error, one line per
/// solver through its ladder of steps or tolerances; failed runs (no error) are left out.
pub fn figure(rows: &[BenchRow]) -> plot::Figure {
    let mut problems: Vec<&str> = Vec::new();
    let mut solvers: Vec<&str> = Vec::new();
    for r in rows {
        if !problems.contains(&r.problem.as_str()) {
            problems.push(&r.problem);
        }
        if !solvers.contains(&r.solver.as_str()) {
            solvers.push(&r.solver);
        }
    }
    let panels = problems
        .iter()
        .map(|&problem| plot::Panel {
            title: problem.to_string(),
            x_label: "error against the reference (relative, max over components)".into(),
            y_label: "wall time per integration (s)".into(),
            legend: plot::Corner::LowerLeft,
            series: solvers
                .iter()
                .map(|&solver| plot::Series {
                    name: solver.to_string(),
                    mark: plot::Mark::Joined,
                    points: rows
                        .iter()
                        .filter(|r| r.problem == problem && r.solver == solver)
                        .filter_map(|r| r.error.map(|e| (e.max(ERROR_FLOOR), r.seconds)))
                        .collect(),
                })
                .filter(|s| !s.points.is_empty())
                .collect(),
        })
        .collect();
    plot::Figure {
        title: "miga ode-bench: work–precision".into(),
        panels,
    }
}
