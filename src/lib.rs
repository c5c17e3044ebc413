//! halfstep: a workbench for humanoid balance control.
//!
//! The core (`model`, `dynamics`, `gait`, `control`, `fuzzy`, `sim`, `scenario`) knows nothing of
//! the screen; the `gui` feature adds the renderer and the workbench on top of it.
//! See ARCHITECTURE.md for the map.

pub mod error;
#[cfg(feature = "gui")]
pub mod render;
pub mod scene;

pub use error::{Error, Result};
