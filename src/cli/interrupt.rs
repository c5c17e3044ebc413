//! Ctrl-C (SIGINT) and SIGTERM for the long commands (`sweep`, `figures`, `animate`): the
//! handler only records the signal ([`halfstep::io::request_interrupt`]); the commands check it
//! between units of work (a sweep's run, a figure, an animation frame) and stop with only whole
//! lines and whole files written, and the binary exits with 128 + the signal's number (130 for
//! SIGINT, 143 for SIGTERM). The handler is installed once (`SA_RESETHAND`): a second signal
//! of the same kind ends the process at once, as without a handler.

use super::CliResult;

/// The exit codes, for `--help`.
pub const HELP: &str = "Exit status: 0 done; 2 an error (one line `halfstep: …` on stderr); 130 \
(SIGINT, Ctrl-C) or 143 (SIGTERM) when `sweep`, `figures` or `animate` was interrupted: they \
stop between units of work and leave only whole files and whole lines (`sweep --resume` \
completes an interrupted sweep); a second Ctrl-C ends the process at once.";

/// Restores SIGPIPE's default action (Unix; elsewhere nothing), which the Rust runtime sets to
/// ignore: a write to a closed pipe (`halfstep run | head -1`) then ends the process quietly, as
/// it does any Unix filter, instead of a panic in `println!` with "failed printing to stdout".
pub fn default_sigpipe() {
    #[cfg(unix)]
    // SAFETY: signal(2) with the default disposition; no handler runs.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

/// Installs the SIGINT and SIGTERM handlers (Unix; elsewhere nothing: the default handling),
/// and a panic hook that keeps [`unwind_if_interrupted`]'s unwinding silent.
pub fn install() {
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if !info.payload().is::<Unwind>() {
            previous(info)
        }
    }));
    #[cfg(unix)]
    // SAFETY: `on_signal` is async-signal-safe (one atomic store); the `sigaction` struct is
    // zeroed then filled as sigaction(2) describes.
    unsafe {
        for sig in [libc::SIGINT, libc::SIGTERM] {
            let mut sa: libc::sigaction = std::mem::zeroed();
            sa.sa_sigaction = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
            sa.sa_flags = libc::SA_RESTART | libc::SA_RESETHAND;
            libc::sigemptyset(&mut sa.sa_mask);
            libc::sigaction(sig, &sa, std::ptr::null_mut());
        }
    }
}

#[cfg(unix)]
extern "C" fn on_signal(sig: libc::c_int) {
    halfstep::io::request_interrupt(sig);
}

/// The exit code of an interrupted command: 128 + the signal (None: not interrupted).
pub fn exit_code() -> Option<u8> {
    halfstep::io::interrupted().map(|s| u8::try_from(128 + s.clamp(1, 127)).unwrap_or(130))
}

/// The error of an interrupted command, `interrupted by SIGINT: {what}`.
pub fn error(what: &str) -> anyhow::Error {
    let sig = halfstep::io::interrupted().unwrap_or(2);
    anyhow::anyhow!("interrupted by {}: {what}", halfstep::io::signal_name(sig))
}

/// Err([`error`]) when a signal came: the check between units of work. `what` says what is
/// left on disk (called only then).
#[cfg_attr(not(feature = "gui"), allow(dead_code))] // figures, animate
pub fn check(what: impl FnOnce() -> String) -> CliResult {
    match halfstep::io::interrupted() {
        None => Ok(()),
        Some(_) => Err(error(&what())),
    }
}

/// The payload of [`unwind_if_interrupted`]'s panic (not a failure: the panic hook that
/// [`install`] sets prints nothing for it).
pub struct Unwind;

/// Unwinds the current thread when a signal came: the way out of a library loop whose
/// progress callback cannot return an error (`render::animation::export`, whose encoder
/// thread then drops its output, removing the temporary file, and whose render loop stops at
/// its next frame). The caller turns the resulting error into [`check`]'s.
#[cfg_attr(not(feature = "gui"), allow(dead_code))] // figures, animate
pub fn unwind_if_interrupted() {
    if halfstep::io::interrupted().is_some() {
        std::panic::panic_any(Unwind);
    }
}
