//! `miga ode-bench`.

/// Arguments of `miga ode-bench`.
#[derive(clap::Args)]
pub struct Args {}

/// Runs `miga ode-bench`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("not yet")
}
