//! halfstep: a workbench for humanoid balance control.
//!
//! The core (`model`, `dynamics`, `gait`, `control`, `fuzzy`, `sim`, `scenario`) knows nothing of
//! the screen; the `gui` feature adds the renderer and the workbench on top of it.
//! See ARCHITECTURE.md for the map.

// Numeric kernels index several arrays in step, as the equations do; the sin/cos coefficients are
// FreeBSD's exact literals; `!(x > 0.0)` is used on purpose so that NaN is rejected too.
#![warn(missing_docs)]
#![allow(
    clippy::needless_range_loop,
    clippy::excessive_precision,
    clippy::neg_cmp_op_on_partial_ord
)]

pub mod boundary;
pub mod capture;
pub mod control;
pub mod design;
pub mod dynamics;
pub mod error;
pub mod experiment;
pub mod fuzzy;
pub mod gait;
pub mod io;
pub mod metrics;
pub mod model;
pub mod pose;
#[cfg(feature = "gui")]
pub mod render;
pub mod robot;
pub mod scenario;
pub mod scene;
pub mod sensing;
pub mod sim;
pub mod spatial;
pub mod sweep;
pub mod urdf;
pub mod walk;
#[cfg(feature = "gui")]
pub mod workbench;

pub use error::{Error, Result};
