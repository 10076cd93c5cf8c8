//! The interactive viewer: a winit window presenting the renderer's frames through a
//! swapchain. `controls` and `pixels` are plain Rust; `present` talks to the device; `app`
//! runs the window's event loop.

pub mod app;
pub mod blit;
pub mod controls;
pub mod pixels;
pub mod present;

pub use app::{run, ViewOptions, ViewReport};
