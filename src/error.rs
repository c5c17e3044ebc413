//! The library's typed error.

use thiserror::Error;

/// Everything the core can refuse or fail at, as a value.
#[derive(Debug, Error)]
pub enum Error {
    /// Input that does not parse or is out of range: `what` names the file/field, `msg` says what was expected.
    #[error("{what}: {msg}")]
    Input { what: String, msg: String },
    /// An I/O failure on a named path.
    #[error("{path}: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
    /// No graphics adapter (GPU or software) could be found: rendering is impossible here.
    #[error("no graphics adapter: {0}")]
    NoAdapter(String),
    /// The graphics device refused or failed an operation (out of memory, lost device, …).
    #[error("graphics device: {0}")]
    Gpu(String),
}

impl Error {
    /// Shorthand for [`Error::Input`].
    pub fn input(what: impl Into<String>, msg: impl Into<String>) -> Self {
        Error::Input {
            what: what.into(),
            msg: msg.into(),
        }
    }
}

/// The library's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
