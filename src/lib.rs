//! halfstep: a workbench for humanoid balance control.
//!
//! The core (`model`, `dynamics`, `gait`, `control`, `fuzzy`, `sim`, `scenario`) knows nothing of
//! the screen; the `gui` feature adds the renderer and the workbench on top of it.
//! See ARCHITECTURE.md for the map.

pub mod control;
pub mod dynamics;
pub mod error;
pub mod fuzzy;
pub mod gait;
pub mod metrics;
pub mod model;
pub mod pose;
#[cfg(feature = "gui")]
pub mod render;
pub mod scenario;
pub mod scene;
pub mod sim;
pub mod spatial;
pub mod urdf;
#[cfg(feature = "gui")]
pub mod workbench;

pub use error::{Error, Result};
