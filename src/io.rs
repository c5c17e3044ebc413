//! File helpers of the core (no GUI dependency): the atomic write that every save goes through,
//! and the interruption flag that long loops check between units of work.

use std::path::Path;
use std::sync::atomic::{AtomicI32, Ordering};

/// The signal that asked to stop (0: none). Set by [`request_interrupt`] from a signal handler.
static INTERRUPT: AtomicI32 = AtomicI32::new(0);

/// Asks every long loop that checks [`interrupted`] to stop at its next unit of work.
/// `signal` is the signal's number (SIGINT 2, SIGTERM 15; a value ≤ 0 counts as 2): the
/// binary exits with 128 + it. Async-signal-safe (one atomic store): the binary's SIGINT and
/// SIGTERM handlers call it. The library itself installs no handler.
pub fn request_interrupt(signal: i32) {
    INTERRUPT.store(if signal > 0 { signal } else { 2 }, Ordering::SeqCst);
}

/// The signal of a pending interruption request ([`request_interrupt`]), if any.
pub fn interrupted() -> Option<i32> {
    match INTERRUPT.load(Ordering::SeqCst) {
        0 => None,
        s => Some(s),
    }
}

/// Forgets a pending interruption request (tests; a caller that handled it).
pub fn clear_interrupt() {
    INTERRUPT.store(0, Ordering::SeqCst);
}

/// The name of a signal number as the messages write it: `SIGINT`, `SIGTERM`, else `signal N`.
pub fn signal_name(signal: i32) -> String {
    match signal {
        2 => "SIGINT".into(),
        15 => "SIGTERM".into(),
        s => format!("signal {s}"),
    }
}

/// `Err` naming the signal when an interruption was requested ([`request_interrupt`]): the
/// check that long loops make between units of work (`?` on it stops them).
pub fn check_interrupt() -> crate::Result<()> {
    match interrupted() {
        None => Ok(()),
        Some(s) => Err(crate::Error::input(
            "interrupted",
            format!("by {}", signal_name(s)),
        )),
    }
}

/// Writes `bytes` to `path` through a temporary file in the same directory and a rename, so a
/// crash never leaves a half-written file; on failure the temporary file is removed. The
/// directory must exist (callers that keep their own directory create it first).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let Some(name) = path.file_name() else {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!("{}: not a file path", path.display()),
        ));
    };
    let tmp = dir.join(format!(
        ".{}.tmp{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    std::fs::write(&tmp, bytes)
        .and_then(|()| std::fs::rename(&tmp, path))
        .inspect_err(|_| {
            let _ = std::fs::remove_file(&tmp);
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(tag: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("halfstep-io-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn writes_and_replaces_without_a_temporary_left() {
        let d = scratch("ok");
        let p = d.join("a.txt");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        let names: Vec<_> = std::fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("a.txt")]);
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn a_failed_write_leaves_no_temporary_file() {
        let d = scratch("fail");
        // The target is a non-empty directory: the temporary file is written, the rename fails.
        let p = d.join("target");
        std::fs::create_dir_all(p.join("inside")).unwrap();
        assert!(write_atomic(&p, b"data").is_err());
        let mut names: Vec<_> = std::fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, vec!["target".to_string()], "no .target.tmp* left");
        assert!(p.join("inside").is_dir(), "the directory is untouched");
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn a_path_without_a_file_name_is_refused() {
        assert!(write_atomic(Path::new("/"), b"x").is_err());
    }
}
