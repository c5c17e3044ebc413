//! The interactive workbench: an [`App`] model (scenario, undo/redo, recordings, cursor; no
//! egui type, in [`app`]) kept apart from its egui drawing ([`ui`] and one file per panel in
//! [`panels`]) and from the window ([`window`]), so tests can drive the same panels headless.

pub mod animate;
pub mod app;
pub mod engine;
pub mod error;
pub mod files;
pub mod framing;
pub mod options;
pub mod panels;
pub mod plot_data;
pub mod smoke;
pub mod state;
pub mod ui;
pub mod window;

pub use app::{App, Layout, Playback, RunResult, SPEEDS, Status, Tab};
pub use error::Error;
pub use options::Options;
