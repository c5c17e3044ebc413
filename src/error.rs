//! The library's typed error.

use thiserror::Error;

/// Everything the core can refuse or fail at, as a value.
#[derive(Debug, Error)]
pub enum Error {
    /// Input that does not parse or is out of range: `what` names the file/field, `msg` says what was expected.
    #[error("{what}: {msg}")]
    Input {
        /// What was wrong: file, line, field.
        what: String,
        /// What was expected.
        msg: String,
    },
    /// A text file that does not parse: `file`, 1-based `line` (0: the file as a whole), what was wrong.
    #[error("{file}:{line}: {msg}")]
    Parse {
        /// The file.
        file: String,
        /// 1-based line (0: the file as a whole).
        line: usize,
        /// What was wrong.
        msg: String,
    },
    /// An I/O failure on a named path.
    #[error("{path}: {source}")]
    Io {
        /// The file or directory.
        path: String,
        /// What the operating system said.
        #[source]
        source: std::io::Error,
    },
    /// The model does not fill a role ([`crate::model::Roles`]) that the code asked for needs: an
    /// imported robot without a joint-role map, or a role a map cannot give yet.
    #[error("the model has no {role}: {why}")]
    MissingRole {
        /// The role, in words (`swing leg chain`, …).
        role: &'static str,
        /// Why it is missing, and what would fill it.
        why: &'static str,
    },
    /// No graphics adapter (GPU or software) could be found: rendering is impossible here.
    #[error("no graphics adapter: {0}")]
    NoAdapter(String),
    /// The graphics device refused or failed an operation (out of memory, lost device, …).
    #[error("graphics device: {0}")]
    Gpu(String),
}

impl Error {
    /// Shorthand for [`Error::Input`] (control characters escaped, see [`printable`]).
    pub fn input(what: impl Into<String>, msg: impl Into<String>) -> Self {
        Error::Input {
            what: printable(what.into()),
            msg: printable(msg.into()),
        }
    }
}

impl Error {
    /// Shorthand for [`Error::Parse`] (control characters escaped, see [`printable`]).
    pub fn parse(file: impl Into<String>, line: usize, msg: impl Into<String>) -> Self {
        Error::Parse {
            file: printable(file.into()),
            line,
            msg: printable(msg.into()),
        }
    }
}

/// `s` with its control characters but tab escaped (`\r`, `\0`, `\u{1b}`): messages quote the
/// user's text, and an error must stay one printable line on a terminal (found by the fuzz
/// targets). Text without control characters is returned unchanged.
pub fn printable(s: String) -> String {
    if !s.chars().any(|c| c.is_control() && c != '\t') {
        return s;
    }
    s.chars()
        .map(|c| {
            if c.is_control() && c != '\t' {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

/// The library's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// An error and its sources joined by ": ", each once: a source whose text the message already
/// holds is left out (`Error::Io` displays its cause and returns it from `source()` too). What
/// the binary prints after `halfstep: ` and the Python package's `ValueError` text.
pub fn chain_text(e: &(dyn std::error::Error + 'static)) -> String {
    let mut msg = e.to_string();
    let mut src = e.source();
    while let Some(x) = src {
        let c = x.to_string();
        if !msg.contains(&c) {
            msg = format!("{msg}: {c}");
        }
        src = x.source();
    }
    msg
}

/// Turns a TOML error into an [`Error::Input`] naming the file, the line and the field.
pub fn toml_error(file: &str, text: &str, e: toml::de::Error) -> Error {
    let line = e
        .span()
        .map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1);
    let msg = e.message().trim().to_string();
    match line {
        Some(l) => {
            // Name the field too when the line is `key = value`.
            let key = text
                .lines()
                .nth(l - 1)
                .and_then(|t| t.split_once('='))
                .map(|(k, _)| k.trim().trim_matches('"'))
                // Not a key that holds control characters (`\r`, NUL): the message stays one
                // printable line (found by the fuzz target `body`).
                .filter(|k| {
                    !k.is_empty() && !k.starts_with('#') && !k.chars().any(char::is_control)
                });
            match key {
                Some(k) => Error::input(format!("{file}:{l}: {k}"), msg),
                None => Error::input(format!("{file}:{l}"), msg),
            }
        }
        None => Error::input(file.to_string(), msg),
    }
}
