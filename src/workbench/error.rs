//! Why the workbench window could not open or run: one line for the user, never a panic.

/// What stops the workbench window; each says what is missing in words.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// No windowing system to open a window on.
    #[error("no display ({0})")]
    NoDisplay(String),
    /// The window could not be created.
    #[error("no window ({0})")]
    NoWindow(String),
    /// A graphics part (`what`: surface, adapter, device) could not be had.
    #[error("no graphics {what} ({msg})")]
    NoGraphics {
        /// The part: "surface", "adapter" or "device".
        what: &'static str,
        /// What the graphics layer said.
        msg: String,
    },
    /// The graphics surface is unusable (no format, not supported by the adapter).
    #[error("{0}")]
    Surface(&'static str),
    /// The event loop failed.
    #[error("window system error ({0})")]
    EventLoop(String),
}
