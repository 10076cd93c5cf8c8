//! The load layer: scene files (TOML) and the preset scenes they may start from.

pub mod presets;
mod scene;

#[cfg(test)]
mod tests;
