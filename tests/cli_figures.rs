//! End-to-end tests of `halfstep screenshot` and `halfstep figures` on whatever adapter exists
//! (lavapipe in CI). With no adapter the rendering tests print "skipped: no graphics adapter"
//! and pass, unless `HALFSTEP_REQUIRE_ADAPTER=1`, when they fail. Bad-input tests need none.
#![cfg(feature = "gui")]

use halfstep::Error;
use halfstep::render::offscreen::probe_adapter;
use std::path::PathBuf;
use std::process::{Command, Output};
use std::sync::OnceLock;

/// A fresh 0700 runtime directory for lavapipe (and this process's own probe).
fn xdg_dir() -> &'static PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("halfstep-cli-xdg-{}", std::process::id()));
        let _ = std::fs::create_dir_all(&dir);
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let _ = std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700));
        }
        dir
    })
}

fn halfstep(args: &[&str]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_halfstep"));
    c.args(args);
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        c.env("XDG_RUNTIME_DIR", xdg_dir());
    }
    c.output().expect("run halfstep")
}

/// Whether rendering can be tested here; prints the skip line when not.
fn have_adapter() -> bool {
    static HAVE: OnceLock<bool> = OnceLock::new();
    let have = *HAVE.get_or_init(|| {
        if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
            // SAFETY: runs once inside OnceLock initialisation before any adapter exists;
            // other test threads wait on this cell.
            unsafe { std::env::set_var("XDG_RUNTIME_DIR", xdg_dir()) };
        }
        match probe_adapter() {
            Ok(a) => {
                eprintln!("adapter: {a:?}");
                true
            }
            Err(Error::NoAdapter(msg)) => {
                if std::env::var("HALFSTEP_REQUIRE_ADAPTER").as_deref() == Ok("1") {
                    panic!("HALFSTEP_REQUIRE_ADAPTER=1 but no graphics adapter: {msg}");
                }
                false
            }
            Err(e) => panic!("adapter probe failed: {e}"),
        }
    });
    if !have {
        println!("skipped: no graphics adapter");
    }
    have
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("halfstep-cli-figures-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exit code 2 and exactly one line on stderr that starts with `halfstep:`.
fn assert_bad(o: &Output, what: &str, expect: &str) -> String {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{what}: stderr {e}");
    let lines: Vec<&str> = e
        .lines()
        .filter(|l| !l.contains("XDG_RUNTIME_DIR"))
        .collect();
    assert_eq!(lines.len(), 1, "{what}: not one line: {e:?}");
    assert!(lines[0].starts_with("halfstep: "), "{what}: {e}");
    assert!(
        lines[0].to_lowercase().contains(expect),
        "{what}: expected '{expect}' in {e}"
    );
    lines[0].to_string()
}

/// Decoded PNG, checked for size and for not being one flat colour.
fn check_png(path: &std::path::Path, w: u32, h: u32) -> image::RgbaImage {
    let img = image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgba8();
    assert_eq!(img.dimensions(), (w, h), "{}", path.display());
    let first = img.get_pixel(0, 0);
    let differing = img.pixels().filter(|p| *p != first).count();
    assert!(
        differing > (w * h / 100) as usize,
        "{}: nearly a single colour ({differing} pixels differ)",
        path.display()
    );
    img
}

#[test]
fn screenshot_writes_a_png_of_the_requested_size() {
    if !have_adapter() {
        return;
    }
    let out = tmp("shot.png");
    let o = halfstep(&[
        "screenshot",
        "--controller",
        "fuzzy",
        "--time",
        "end",
        "--view",
        "sagittal",
        "--size",
        "320x200",
        "--reference",
        "stick",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    check_png(&out, 320, 200);
    let out2 = tmp("shot-0.1.png");
    let o = halfstep(&[
        "screenshot",
        "--time",
        "0.1",
        "--size",
        "257x131",
        "-o",
        out2.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    check_png(&out2, 257, 131);
}

#[test]
fn figures_writes_every_figure_and_the_metrics() {
    if !have_adapter() {
        return;
    }
    let dir = tmp("figs");
    let o = halfstep(&["figures", "-o", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let expected = [
        ("fig8a_pid_perspective.png", 1280, 800),
        ("fig8b_pid_sagittal.png", 1280, 800),
        ("fig9a_fuzzy_perspective.png", 1280, 800),
        ("fig9b_fuzzy_sagittal.png", 1280, 800),
        ("fig10_pid_zmp_top.png", 1280, 950),
        ("fig11_fuzzy_zmp_top.png", 1280, 950),
        ("boundary.png", 1440, 1140),
        ("fig5a_mf_input1.png", 800, 500),
        ("fig5b_mf_input2.png", 800, 500),
        ("fig6_mf_output.png", 800, 500),
        ("fig7_surface.png", 800, 640),
    ];
    for (f, w, h) in expected {
        check_png(&dir.join(f), w, h);
    }
    // The top views draw the capture point (actual: purple, reference: light purple) in the
    // rendered panels (above the legend strip, which has them too); the boundary figure has
    // one line colour per controller.
    let has = |img: &image::RgbaImage, rows: u32, c: [u8; 3], tol: i32, at_least: usize| {
        let n = img
            .enumerate_pixels()
            .filter(|(_, y, p)| {
                *y < rows && (0..3).all(|k| (i32::from(p.0[k]) - i32::from(c[k])).abs() <= tol)
            })
            .count();
        assert!(n >= at_least, "{c:?}: {n} pixels");
    };
    for f in ["fig10_pid_zmp_top.png", "fig11_fuzzy_zmp_top.png"] {
        let img = check_png(&dir.join(f), 1280, 950);
        has(&img, 800, [128, 0, 158], 6, 50);
        has(&img, 800, [189, 153, 235], 6, 50);
    }
    let b = check_png(&dir.join("boundary.png"), 1440, 1140);
    for c in [[31, 119, 180], [255, 127, 14], [44, 160, 44], [214, 39, 40]] {
        has(&b, 1140, c, 2, 200);
    }
    let md = std::fs::read_to_string(dir.join("metrics.md")).expect("metrics.md");
    assert!(
        md.contains("| metric | baseline | zmp_only | pid | fuzzy |"),
        "{md}"
    );
    assert!(md.contains(env!("CARGO_PKG_VERSION")), "{md}");
    assert!(md.contains("hash `"), "{md}");
    assert_eq!(md.matches(": **").count(), 4, "four claims: {md}");
    for (f, ..) in expected {
        assert!(md.contains(f), "metrics.md lists {f}");
    }
}

#[test]
fn bad_screenshot_inputs_exit_2_with_one_line() {
    let out = tmp("bad.png");
    let o = out.to_str().unwrap();
    let base = |extra: &[&'static str]| {
        let mut v: Vec<String> = ["screenshot", "--time", "end", "-o", o]
            .iter()
            .map(|s| s.to_string())
            .collect();
        v.extend(extra.iter().map(|s| s.to_string()));
        v
    };
    let run = |v: Vec<String>| halfstep(&v.iter().map(String::as_str).collect::<Vec<_>>());
    assert_bad(
        &run(base(&["--size", "64x48", "--view", "diagonal"])),
        "view",
        "invalid value 'diagonal' for '--view",
    );
    assert_bad(
        &run(base(&["--size", "64x48", "--controller", "lqr"])),
        "controller",
        "[possible values: baseline, zmp_only, pid, fuzzy]",
    );
    assert_bad(&run(base(&["--size", "0x0"])), "size 0", "size");
    assert_bad(&run(base(&["--size", "wide"])), "size malformed", "size");
    assert_bad(
        &run(base(&["--size", "64x48", "--actual", "wire"])),
        "style",
        "possible values: solid, ghost, stick, hidden",
    );
    let shot = |args: &[&str]| {
        let mut v = vec!["screenshot"];
        v.extend_from_slice(args);
        halfstep(&v)
    };
    assert_bad(
        &shot(&[
            "--size",
            "64x48",
            "--time",
            "end",
            "-o",
            "/nonexistent/x.png",
        ]),
        "unwritable",
        "/nonexistent",
    );
    assert_bad(
        &shot(&["--size", "64x48", "--time", "soon", "-o", o]),
        "time text",
        "--time",
    );
    assert!(!out.exists(), "nothing written for bad input");
    if have_adapter() {
        let l = assert_bad(
            &shot(&["--size", "64x48", "--time", "99", "-o", o]),
            "time 99",
            "outside",
        );
        assert!(l.contains("[0, "), "says the range: {l}");
        assert_bad(
            &shot(&["--size", "100000x10", "--time", "end", "-o", o]),
            "size over",
            "limit",
        );
        assert!(!out.exists(), "nothing written for bad input");
    }
}

#[test]
fn figures_into_an_unwritable_place_exits_2() {
    assert_bad(
        &halfstep(&["figures", "-o", "/proc/halfstep-no/figs"]),
        "figures dir",
        "cannot create",
    );
}
