//! `miga render`.

/// Arguments of `miga render`.
#[derive(clap::Args)]
pub struct Args {}

/// Runs `miga render`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("not yet")
}
