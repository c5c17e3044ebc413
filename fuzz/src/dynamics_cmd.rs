//! `halfstep dynamics` in-process: the binary's own `src/cli/core.rs` compiled into this crate
//! (`#[path]`), its stdin and stdout pointed at temporary files for each input. Only the fuzz
//! targets use this (libtest captures `println!`, so the stable test runs the binary instead).

use std::io::{Read, Seek, SeekFrom, Write};
use std::os::fd::AsRawFd;
use std::sync::Mutex;

struct Files {
    stdin: std::fs::File,
    stdout: std::fs::File,
}

static FILES: Mutex<Option<Files>> = Mutex::new(None);

fn tmpfile(tag: &str) -> std::fs::File {
    let p = std::env::temp_dir().join(format!("halfstep-fuzz-{tag}-{}", std::process::id()));
    let f = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(true)
        .open(&p)
        .expect("temporary file");
    let _ = std::fs::remove_file(&p);
    f
}

/// Runs `halfstep dynamics` with `input` on stdin: `Ok(stdout)` or `Err` the message the binary
/// would print after `halfstep: ` (`{e:#}`, as `src/main.rs` prints it).
pub fn run(input: &[u8]) -> Result<String, String> {
    let mut g = FILES.lock().unwrap_or_else(|e| e.into_inner());
    let f = g.get_or_insert_with(|| {
        let f = Files {
            stdin: tmpfile("stdin"),
            stdout: tmpfile("stdout"),
        };
        // SAFETY: dup2 on descriptors this process owns; fds 0 and 1 stay valid.
        unsafe {
            libc::dup2(f.stdin.as_raw_fd(), 0);
            libc::dup2(f.stdout.as_raw_fd(), 1);
        }
        f
    });
    f.stdin.set_len(0).expect("truncate stdin");
    f.stdin.seek(SeekFrom::Start(0)).expect("seek");
    f.stdin.write_all(input).expect("write stdin");
    f.stdin.seek(SeekFrom::Start(0)).expect("seek");
    f.stdout.set_len(0).expect("truncate stdout");
    f.stdout.seek(SeekFrom::Start(0)).expect("seek");
    let r = crate::cli_core::dynamics_cmd();
    std::io::stdout().flush().expect("flush");
    match r {
        Err(e) => Err(format!("{e:#}")),
        Ok(()) => {
            let mut out = String::new();
            f.stdout.seek(SeekFrom::Start(0)).expect("seek");
            f.stdout.read_to_string(&mut out).expect("read stdout");
            Ok(out)
        }
    }
}
