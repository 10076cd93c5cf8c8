//! `miga presets`: the preset scenes, one line each, or one preset as a scene file.

use anyhow::Context;

/// Arguments of `miga presets`.
#[derive(clap::Args)]
pub struct Args {
    /// Print this preset as a complete scene file (TOML) instead of the list.
    #[arg(long, value_name = "NAME")]
    pub toml: Option<String>,
}

/// Runs `miga presets`.
pub fn run(args: Args) -> anyhow::Result<()> {
    if let Some(name) = &args.toml {
        let scene = miga::load::presets::preset(name)?;
        let text = toml::to_string(&scene).context("encoding the preset as TOML")?;
        print!("{text}");
        return Ok(());
    }
    for p in &miga::load::presets::PRESETS {
        println!("{:<16} {}", p.name, p.summary);
    }
    Ok(())
}
