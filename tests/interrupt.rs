//! Interruption loses nothing (issue 21, item 4): SIGINT and SIGTERM sent to `halfstep sweep`,
//! `figures` and `animate` once their first output appears leave only whole lines and whole
//! files (no temporary file) and exit with 130 / 143; an interrupted sweep completed with
//! `--resume` has the lines of an uninterrupted one; a full disk (a 64 KiB tmpfs) and a
//! read-only folder (a read-only tmpfs) give a one-line error naming the path and leave nothing
//! partial. The mount tests need root (mount(2)); elsewhere they print why they are skipped.
//! The rendering tests skip without a graphics adapter unless `HALFSTEP_REQUIRE_ADAPTER=1`.
#![cfg(unix)]

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

fn scratch(tag: &str) -> PathBuf {
    let d = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("halfstep-int-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn cmd(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_halfstep"));
    c.args(args).stdout(Stdio::piped()).stderr(Stdio::piped());
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        let dir = scratch("xdg");
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let _ = std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700));
        }
        c.env("XDG_RUNTIME_DIR", dir);
    }
    c
}

fn run(args: &[&str]) -> Output {
    cmd(args).output().expect("run halfstep")
}

/// Waits until `ready` holds (polling every 10 ms), at most `limit`; false when it never did or
/// the child ended first.
fn wait_for(child: &mut Child, limit: Duration, ready: impl Fn() -> bool) -> bool {
    let t0 = Instant::now();
    while t0.elapsed() < limit {
        if ready() {
            return true;
        }
        if child.try_wait().unwrap().is_some() {
            return ready();
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    false
}

/// Sends `sig` to the child, waits for it; (exit code, stderr, seconds from signal to exit).
fn signal_and_wait(child: Child, sig: i32) -> (Option<i32>, String, f64) {
    // SAFETY: kill(2) on our own child's pid.
    let rc = unsafe { libc::kill(child.id() as libc::pid_t, sig) };
    assert_eq!(rc, 0, "kill");
    let t0 = Instant::now();
    let out = child.wait_with_output().unwrap();
    let s = t0.elapsed().as_secs_f64();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
        s,
    )
}

/// The one line `halfstep: …` of stderr.
fn one_line(stderr: &str) -> &str {
    let l = stderr.trim();
    assert!(!l.contains('\n'), "one line: {l:?}");
    assert!(l.starts_with("halfstep: "), "{l:?}");
    l
}

/// The names in `dir`, sorted (temporary files start with a dot).
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Every line of a sweep's file is whole (ends in `\n`, parses as JSON); the lines.
fn whole_lines(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(text.is_empty() || text.ends_with('\n'), "a torn last line");
    for l in text.lines() {
        let v: serde_json::Value = serde_json::from_str(l).expect("a whole JSON line");
        assert!(v["index"].is_u64(), "{l}");
    }
    text.lines().map(String::from).collect()
}

const SWEEP: [&str; 5] = ["sweep", "--param", "control.zone_mm=10:60:120", "-j", "2"];

fn sweep_args<'a>(out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut a = SWEEP.to_vec();
    a.extend(["-o", out]);
    a.extend(extra);
    a
}

/// One sweep interrupted by `sig` after its first line, then completed with `--resume`: the
/// interrupted file holds whole lines only, and the completed one the lines of `full`.
fn interrupted_sweep(sig: i32, code: i32, name: &str, full: &[String]) {
    let dir = scratch(&format!("sweep-{sig}"));
    let out = dir.join("a.jsonl");
    let o = out.to_str().unwrap();
    let mut child = cmd(&sweep_args(o, &[])).spawn().unwrap();
    let first = wait_for(&mut child, Duration::from_secs(60), || {
        std::fs::read(&out).is_ok_and(|b| b.contains(&b'\n'))
    });
    assert!(first, "the sweep wrote no line");
    let (rc, err, s) = signal_and_wait(child, sig);
    let lines = whole_lines(&out);
    assert!(
        lines.len() < full.len(),
        "the sweep finished before the signal ({} lines): nothing was tested",
        lines.len()
    );
    assert_eq!(rc, Some(code), "{err}");
    let l = one_line(&err);
    assert!(
        l.contains(&format!("interrupted by {name}")) && l.contains("--resume"),
        "{l}"
    );
    assert!(s < 5.0, "stopped {s:.2} s after the signal");
    assert_eq!(names(&dir), vec!["a.jsonl"], "no temporary file");
    let r = run(&sweep_args(o, &["--resume"]));
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let mut got = whole_lines(&out);
    got.sort();
    assert_eq!(got, full, "interrupted + --resume = uninterrupted");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_sweep_interrupted_by_sigint_or_sigterm_resumes_to_the_same_lines() {
    let dir = scratch("sweep-full");
    let out = dir.join("full.jsonl");
    let r = run(&sweep_args(out.to_str().unwrap(), &[]));
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let mut full = whole_lines(&out);
    full.sort();
    assert_eq!(full.len(), 120);
    interrupted_sweep(libc::SIGINT, 130, "SIGINT", &full);
    interrupted_sweep(libc::SIGTERM, 143, "SIGTERM", &full);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_help_states_the_exit_codes() {
    for args in [
        &["--help"][..],
        &["sweep", "--help"],
        &["animate", "--help"],
    ] {
        let r = run(args);
        let text = String::from_utf8_lossy(&r.stdout);
        assert!(
            text.contains("130 (SIGINT") && text.contains("143 (SIGTERM)"),
            "{args:?}: {text}"
        );
    }
}

/// The library's side: `run_parallel` stops on an interruption request, hands no line of a
/// point it did not run, and says so.
#[test]
fn run_parallel_stops_on_an_interruption_request() {
    use halfstep::sweep::{Param, Plan, ReferenceCache, Sampling, run_parallel};
    let sc = halfstep::scenario::Scenario::paper();
    let params = vec![Param::parse("control.zone_mm=10:60:50").unwrap()];
    let plan = Plan::new(&sc, params, Sampling::Grid, vec![sc.control.local.into()]).unwrap();
    let points: Vec<_> = plan.points.iter().collect();
    let cache = ReferenceCache::new();
    let mut n = 0;
    let r = run_parallel(&sc, &plan, &points, 2, &cache, |_, _| {
        n += 1;
        if n == 3 {
            halfstep::io::request_interrupt(libc::SIGINT);
        }
        Ok(())
    });
    let signal = halfstep::io::interrupted();
    halfstep::io::clear_interrupt();
    assert_eq!(signal, Some(libc::SIGINT));
    let e = r.expect_err("interrupted").to_string();
    assert_eq!(e, "interrupted: by SIGINT");
    // The lines of the runs in flight (at most one per thread) still came.
    assert!((3..=5).contains(&n), "{n} lines of 50");
    // Without a request, every line comes.
    let mut m = 0;
    run_parallel(&sc, &plan, &points[..4], 2, &cache, |_, _| {
        m += 1;
        Ok(())
    })
    .unwrap();
    assert_eq!(m, 4);
}

// --- rendering commands --------------------------------------------------------------------

/// Whether rendering can be tested here (the binary's probe: a tiny screenshot); prints the
/// skip line when not.
#[cfg(feature = "gui")]
fn have_adapter() -> bool {
    use std::sync::OnceLock;
    static HAVE: OnceLock<bool> = OnceLock::new();
    let have = *HAVE.get_or_init(|| {
        let dir = scratch("probe");
        let png = dir.join("p.png");
        let r = run(&[
            "screenshot",
            "--time",
            "start",
            "--size",
            "16x16",
            "-o",
            png.to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&r.stderr).into_owned();
        let _ = std::fs::remove_dir_all(&dir);
        if r.status.success() {
            return true;
        }
        assert!(
            err.contains("no graphics adapter"),
            "the probe failed: {err}"
        );
        if std::env::var("HALFSTEP_REQUIRE_ADAPTER").as_deref() == Ok("1") {
            panic!("HALFSTEP_REQUIRE_ADAPTER=1 but no graphics adapter: {err}");
        }
        false
    });
    if !have {
        println!("skipped: no graphics adapter");
    }
    have
}

/// Every PNG in `dir` decodes whole; their count.
#[cfg(feature = "gui")]
fn whole_pngs(dir: &Path) -> usize {
    let mut n = 0;
    for name in names(dir) {
        assert!(!name.starts_with('.'), "a temporary file left: {name}");
        if name.ends_with(".png") {
            image::open(dir.join(&name)).unwrap_or_else(|e| panic!("{name}: {e}"));
            n += 1;
        }
    }
    n
}

#[cfg(feature = "gui")]
#[test]
fn figures_interrupted_leave_whole_files_only() {
    if !have_adapter() {
        return;
    }
    let dir = scratch("figures");
    let figs = dir.join("figs");
    let f = figs.to_str().unwrap();
    let mut child = cmd(&["figures", "-o", f, "--format", "png", "--amplitudes", "1,2"])
        .spawn()
        .unwrap();
    let first = wait_for(&mut child, Duration::from_secs(120), || {
        std::fs::read_dir(&figs).is_ok_and(|d| {
            d.flatten()
                .any(|e| e.file_name().to_string_lossy().ends_with(".png"))
        })
    });
    assert!(first, "no figure written");
    let (rc, err, s) = signal_and_wait(child, libc::SIGINT);
    assert!(
        !figs.join("figures.md").exists(),
        "figures finished before the signal: nothing was tested"
    );
    assert_eq!(rc, Some(130), "{err}");
    let l = one_line(&err);
    assert!(
        l.contains("interrupted by SIGINT") && l.contains("written whole"),
        "{l}"
    );
    assert!(whole_pngs(&figs) >= 1);
    assert!(s < 10.0, "stopped {s:.2} s after the signal");
    let _ = std::fs::remove_dir_all(&dir);
}

#[cfg(feature = "gui")]
#[test]
fn animate_interrupted_leaves_no_partial_gif_or_png_sequence() {
    if !have_adapter() {
        return;
    }
    for (sig, code, out) in [(libc::SIGTERM, 143, "a.gif"), (libc::SIGINT, 130, "f.png")] {
        let dir = scratch(&format!("animate-{sig}"));
        let o = dir.join(out);
        // 0.4 s at a twentieth of real time, 50 fps: about 400 frames (5 s here).
        let args = [
            "animate",
            "--size",
            "96x72",
            "--fps",
            "50",
            "--speed",
            "0.05",
            "-o",
            o.to_str().unwrap(),
        ];
        let mut child = cmd(&args).spawn().unwrap();
        // The temporary file (GIF) or folder (PNG sequence) exists once rendering begins.
        let started = wait_for(&mut child, Duration::from_secs(120), || {
            names(&dir).iter().any(|n| n.starts_with('.'))
        });
        assert!(started, "{out}: no temporary output appeared");
        std::thread::sleep(Duration::from_millis(300));
        let (rc, err, s) = signal_and_wait(child, sig);
        assert_eq!(rc, Some(code), "{out}: {err}");
        let l = one_line(&err);
        assert!(l.contains("nothing written"), "{l}");
        assert_eq!(names(&dir), Vec::<String>::new(), "{out}: nothing left");
        assert!(s < 5.0, "stopped {s:.2} s after the signal");
        let _ = std::fs::remove_dir_all(&dir);
    }
}

// --- a full disk and a read-only folder ----------------------------------------------------

/// A tmpfs mounted on a fresh folder (`opts` as mount(8) takes them); unmounted on drop. None,
/// with the reason printed, where mounting is not permitted.
struct Mount(PathBuf);

impl Mount {
    fn new(tag: &str, opts: &str) -> Option<Mount> {
        let dir = scratch(tag);
        let r = Command::new("mount")
            .args([
                "-t",
                "tmpfs",
                "-o",
                opts,
                "halfstep-test",
                dir.to_str().unwrap(),
            ])
            .output();
        match r {
            Ok(o) if o.status.success() => Some(Mount(dir)),
            Ok(o) => {
                println!(
                    "skipped: cannot mount a tmpfs ({opts}) here: {}",
                    String::from_utf8_lossy(&o.stderr).trim()
                );
                None
            }
            Err(e) => {
                println!("skipped: no mount(8): {e}");
                None
            }
        }
    }
}

impl Drop for Mount {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).output();
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

#[test]
fn a_full_disk_is_one_line_naming_the_file_and_the_sweep_keeps_whole_lines() {
    let Some(m) = Mount::new("full", "size=64k") else {
        return;
    };
    let out = m.0.join("a.jsonl");
    let r = run(&sweep_args(out.to_str().unwrap(), &[]));
    assert_eq!(r.status.code(), Some(2));
    let err = String::from_utf8_lossy(&r.stderr);
    let l = one_line(&err);
    assert!(
        l.contains(out.to_str().unwrap()) && l.contains("No space left"),
        "{l}"
    );
    let lines = whole_lines(&out);
    assert!(
        !lines.is_empty() && lines.len() < 120,
        "{} lines",
        lines.len()
    );
    assert_eq!(names(&m.0), vec!["a.jsonl"]);
}

#[cfg(feature = "gui")]
#[test]
fn a_full_disk_stops_figures_with_one_line_and_no_partial_file() {
    if !have_adapter() {
        return;
    }
    let Some(m) = Mount::new("full-figs", "size=64k") else {
        return;
    };
    let r = run(&[
        "figures",
        "-o",
        m.0.to_str().unwrap(),
        "--format",
        "png",
        "--amplitudes",
        "1",
    ]);
    assert_eq!(r.status.code(), Some(2));
    let err = String::from_utf8_lossy(&r.stderr);
    let l = one_line(&err);
    assert!(
        l.contains(m.0.to_str().unwrap()) && l.contains("No space left"),
        "{l}"
    );
    whole_pngs(&m.0);
}

#[test]
fn a_read_only_folder_is_one_line_naming_the_path_and_nothing_is_written() {
    let Some(m) = Mount::new("ro", "ro,size=64k") else {
        return;
    };
    let d = m.0.to_str().unwrap();
    let sweep_out = format!("{d}/a.jsonl");
    // The rendering commands' cases are added with the `gui` feature only.
    #[cfg_attr(not(feature = "gui"), allow(unused_mut))]
    let mut cases: Vec<(Vec<String>, String)> = vec![(
        sweep_args(&sweep_out, &[])
            .iter()
            .map(|s| s.to_string())
            .collect(),
        sweep_out.clone(),
    )];
    #[cfg(feature = "gui")]
    {
        let figs = format!("{d}/figs");
        cases.push((
            ["figures", "-o", &figs, "--amplitudes", "1"]
                .map(String::from)
                .to_vec(),
            figs.clone(),
        ));
        if have_adapter() {
            let gif = format!("{d}/a.gif");
            cases.push((
                ["animate", "-o", &gif].map(String::from).to_vec(),
                d.to_string(),
            ));
        }
    }
    for (args, path) in cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let r = run(&args);
        assert_eq!(r.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&r.stderr);
        let l = one_line(&err);
        assert!(
            l.contains(&path) && l.contains("Read-only file system"),
            "{args:?}: {l}"
        );
        assert_eq!(names(&m.0), Vec::<String>::new(), "{args:?}");
    }
}

#[test]
fn a_closed_stdout_ends_the_process_quietly() {
    // `halfstep run | head -1`: the reader is gone before the metrics are printed (the run takes
    // ~0.1 s first). The process ends by SIGPIPE, as a Unix filter does, not by a panic.
    use std::os::unix::process::ExitStatusExt;
    let mut child = cmd(&["run"]).spawn().expect("spawn halfstep");
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("wait");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "stderr: {err}");
    assert_eq!(
        out.status.signal(),
        Some(libc_sigpipe()),
        "status {:?}, stderr: {err}",
        out.status
    );
}

/// SIGPIPE's number (13 on Linux and the BSDs).
fn libc_sigpipe() -> i32 {
    13
}
