//! The application layer: the interactive viewer and a scene's volume made in one call. The command line (`src/cli/`, in the
//! binary) sits on top of it.

pub mod viewer;
pub mod volume;
