//! Subcommands of the `miga` binary.

pub mod generate;
pub mod ode_bench;
pub mod render;
pub mod stats;
