//! Progress bars for the binary's long commands (indicatif): drawn on stderr only when both
//! stdout and stderr are terminals, so a pipe or a log file gets no progress output.

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;

/// Whether progress may be drawn: stdout and stderr are both terminals.
pub fn enabled() -> bool {
    std::io::stdout().is_terminal() && std::io::stderr().is_terminal()
}

/// A bar over `len` steps labelled `what`, with the rate and the time left; hidden when
/// [`enabled`] is false (every method is then a no-op).
pub fn bar(len: u64, what: &str) -> ProgressBar {
    if !enabled() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len);
    let style =
        ProgressStyle::with_template("{msg:>10} [{bar:30}] {pos}/{len} ({per_sec}, {eta} left)")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> ");
    bar.set_style(style);
    bar.set_message(what.to_string());
    bar
}
