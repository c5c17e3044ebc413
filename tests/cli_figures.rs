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
        let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
            .join(format!("halfstep-cli-xdg-{}", std::process::id()));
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
    let d = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("halfstep-cli-figures-{}", std::process::id()));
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

/// The plots drawn by plotters: file stem, PNG size, and texts the SVG must carry (title, axis
/// labels with units, legend entries).
const PLOTS: [(&str, (u32, u32), &[&str]); 9] = [
    (
        "fig5a_mf_input1",
        (900, 560),
        &[
            "Fig. 5a: membership functions of 'error' (paper-regulator)",
            "membership degree (1)",
            "error = 1 × joint error (rad)",
            "NB",
            "NS",
            "ZE",
            "PS",
            "PB",
        ],
    ),
    (
        "fig5b_mf_input2",
        (900, 560),
        &[
            "Fig. 5b: membership functions of 'error_change' (paper-regulator)",
            "membership degree (1)",
            "error_change = 10 × error change per sample (rad)",
            "NB",
            "PB",
        ],
    ),
    (
        "fig6_mf_output",
        (900, 560),
        &[
            "Fig. 6: membership functions of 'du' (paper-regulator)",
            "membership degree (1)",
            "du (1 = 0.5 V before k_fuzzy)",
            "NB",
            "PB",
        ],
    ),
    (
        "fig7_surface",
        (940, 760),
        &[
            "Fig. 7: transfer surface of the fuzzy regulator (paper-regulator)",
            "error = 1 × joint error (rad)",
            "error_change = 10 × error change per sample (rad)",
            "du (1 = 0.5 V before k_fuzzy)",
        ],
    ),
    (
        "boundary",
        (1440, 1140),
        &[
            "Small-disturbance boundary: final perturbed-joint error vs perturbation amplitude",
            "perturbation amplitude (deg)",
            "final perturbed-joint error (deg)",
            "baseline",
            "zmp_only",
            "PID",
            "fuzzy",
            "largest small amplitude",
        ],
    ),
    (
        "fig10t_pid_zmp_time",
        (1200, 860),
        &[
            "ZMP against time, PID regulator (the Fig. 10 top view as time series)",
            "time (ms)",
            "ZMP x (mm)",
            "ZMP y (mm)",
            "reference ZMP",
            "actual ZMP (ground reaction)",
            "zone: reference ± 5 mm",
        ],
    ),
    (
        "fig11t_fuzzy_zmp_time",
        (1200, 860),
        &[
            "ZMP against time, fuzzy regulator (the Fig. 11 top view as time series)",
            "time (ms)",
            "ZMP x (mm)",
            "ZMP y (mm)",
            "reference ZMP",
            "actual ZMP (ground reaction)",
        ],
    ),
    (
        "perturbed_errors_time",
        (1920, 910),
        &[
            "Perturbed joints' errors over the half-step, every controller of the ablation",
            "time (ms)",
            "joint 9 error q − q_ref (deg)",
            "joint 22 error q − q_ref (deg)",
            "error norm (deg)",
            "baseline",
            "zmp_only",
            "PID",
            "fuzzy",
        ],
    ),
    (
        "effort_time",
        (1100, 680),
        &[
            "^Corrective effort over the half-step: cumulative Σ (Δu_ZMP + Δu_local)²",
            "time (ms)",
            "cumulative effort (V²·s)",
            "baseline",
            "zmp_only",
            "PID",
            "fuzzy",
        ],
    ),
];

/// The rendered figures: stem, render size (the strips add to the height) and texts.
const RENDERS: [(&str, (u32, u32), &[&str]); 6] = [
    (
        "fig8a_pid_perspective",
        (1280, 800),
        &[
            "^Fig. 8a: PID regulator, reference and actual posture",
            "start, t = 0 ms",
            "reference body (sticks)",
        ],
    ),
    (
        "fig8b_pid_sagittal",
        (1280, 800),
        &[
            "^Fig. 8b: PID regulator, reference and actual posture",
            "start, t = 0 ms",
            "actual body (sticks)",
        ],
    ),
    (
        "fig9a_fuzzy_perspective",
        (1280, 800),
        &[
            "^Fig. 9a: fuzzy regulator, reference and actual posture",
            "start, t = 0 ms",
            "centre of mass",
        ],
    ),
    (
        "fig9b_fuzzy_sagittal",
        (1280, 800),
        &[
            "^Fig. 9b: fuzzy regulator, reference and actual posture",
            "start, t = 0 ms",
            "support polygon",
        ],
    ),
    (
        "fig10_pid_zmp_top",
        (1280, 800),
        &[
            "^Fig. 10: PID regulator, ZMP and capture point under the feet",
            "reference ZMP",
            "actual ZMP",
            "CoM (ground point, at the end)",
            "capture point ξ",
            "support polygon",
            "reachable region (step)",
        ],
    ),
    (
        "fig11_fuzzy_zmp_top",
        (1280, 800),
        &[
            "^Fig. 11: fuzzy regulator, ZMP and capture point under the feet",
            "reference ZMP",
            "actual ZMP",
            "CoM (ground point, at the end)",
            "capture point ξ",
            "support polygon",
        ],
    ),
];

/// Every `<text>` of an SVG file, and its declared size.
fn svg_texts(path: &std::path::Path) -> (Vec<String>, (u32, u32)) {
    let s = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let doc = roxmltree::Document::parse(&s).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg", "{}", path.display());
    let dim = |a: &str| {
        root.attribute(a)
            .and_then(|v| v.parse::<u32>().ok())
            .unwrap_or(0)
    };
    let texts = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect();
    (texts, (dim("width"), dim("height")))
}

/// Each wanted text is one `<text>` element (`^…`: one that starts with it).
fn assert_texts(path: &std::path::Path, texts: &[String], want: &[&str]) {
    for w in want {
        let found = match w.strip_prefix('^') {
            Some(prefix) => texts.iter().any(|t| t.starts_with(prefix)),
            None => texts.iter().any(|t| t == w),
        };
        assert!(found, "{}: no text '{w}' in {texts:?}", path.display());
    }
}

/// The figures of one `figures` run in `dir`: every file of `format` ("png", "svg" or "both")
/// and none of the other; returns the names written.
fn check_figures(dir: &std::path::Path, format: &str) -> Vec<String> {
    let (png, svg) = (format != "svg", format != "png");
    let mut names = Vec::new();
    let stems = PLOTS
        .iter()
        .map(|p| (p.0, p.1, p.2, false))
        .chain(RENDERS.iter().map(|p| (p.0, p.1, p.2, true)));
    for (stem, (w, h), want, rendered) in stems {
        let (p, s) = (
            dir.join(format!("{stem}.png")),
            dir.join(format!("{stem}.svg")),
        );
        assert_eq!(p.exists(), png, "{}", p.display());
        assert_eq!(s.exists(), svg, "{}", s.display());
        let mut svg_size = None;
        if svg {
            let (texts, size) = svg_texts(&s);
            assert_texts(&s, &texts, want);
            if rendered {
                let n_img = std::fs::read_to_string(&s)
                    .unwrap()
                    .matches("<image ")
                    .count();
                assert_eq!(n_img, 1, "{}: the render embedded once", s.display());
                assert!(
                    texts.iter().any(|t| t.starts_with("scenario paper-")),
                    "{}: caption",
                    s.display()
                );
            } else {
                let ticks = texts.iter().filter(|t| t.parse::<f64>().is_ok()).count();
                assert!(ticks >= 8, "{}: only {ticks} tick labels", s.display());
            }
            if rendered {
                // A scale bar per panel of the orthographic views, none on a perspective one.
                let bars = texts
                    .iter()
                    .filter(|t| t.ends_with(" mm") && t[..t.len() - 3].parse::<f64>().is_ok())
                    .count();
                let want = if stem.contains("perspective") { 0 } else { 2 };
                assert_eq!(bars, want, "{}: scale bars in {texts:?}", s.display());
            }
            if stem.starts_with("fig8") || stem.starts_with("fig9") {
                assert!(
                    texts.iter().any(|t| t.contains("ground grid 100 mm")),
                    "{}: grid spacing",
                    s.display()
                );
            }
            svg_size = Some(size);
            names.push(format!("{stem}.svg"));
        }
        if png {
            let img = image::open(&p)
                .unwrap_or_else(|e| panic!("{}: {e}", p.display()))
                .to_rgba8();
            if rendered {
                // The render plus the caption strip above and the legend below.
                assert_eq!(img.width(), w, "{}", p.display());
                assert!(
                    img.height() > h + 60 && img.height() < h + 300,
                    "{}: {:?}",
                    p.display(),
                    img.dimensions()
                );
            } else {
                check_png(&p, w, h);
            }
            if let Some(size) = svg_size {
                assert_eq!(size, img.dimensions(), "{}: SVG and PNG sizes", s.display());
            }
            names.push(format!("{stem}.png"));
        }
    }
    names
}

#[test]
fn figures_writes_every_figure_in_both_formats() {
    if !have_adapter() {
        return;
    }
    let dir = tmp("figs");
    // Four amplitudes of the boundary: the figure is the point here, not the sweep.
    let o = halfstep(&[
        "figures",
        "--amplitudes",
        "1,3,5,7",
        "-o",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        o.stderr.iter().all(|&b| b != b'\r'),
        "no progress bar on a pipe"
    );
    let names = check_figures(&dir, "both");
    assert_eq!(names.len(), 30);
    // The top views draw the capture point (actual: purple, reference: light purple) inside
    // the render (rows well inside it: below the caption strip, above the legend); the
    // boundary figure has one line colour per controller.
    let has = |img: &image::RgbaImage,
               rows: std::ops::Range<u32>,
               c: [u8; 3],
               tol: i32,
               at_least: usize| {
        let n = img
            .enumerate_pixels()
            .filter(|(_, y, p)| {
                rows.contains(y)
                    && (0..3).all(|k| (i32::from(p.0[k]) - i32::from(c[k])).abs() <= tol)
            })
            .count();
        assert!(n >= at_least, "{c:?}: {n} pixels");
    };
    for f in ["fig10_pid_zmp_top.png", "fig11_fuzzy_zmp_top.png"] {
        let img = image::open(dir.join(f)).unwrap().to_rgba8();
        has(&img, 120..800, [128, 0, 158], 6, 50);
        has(&img, 120..800, [189, 153, 235], 6, 50);
    }
    let b = check_png(&dir.join("boundary.png"), 1440, 1140);
    for c in [[31, 119, 180], [255, 127, 14], [44, 160, 44], [214, 39, 40]] {
        has(&b, 200..1140, c, 2, 200);
    }
    let md = std::fs::read_to_string(dir.join("metrics.md")).expect("metrics.md");
    assert!(
        md.contains("| metric | baseline | zmp_only | pid | fuzzy |"),
        "{md}"
    );
    assert!(md.contains(env!("CARGO_PKG_VERSION")), "{md}");
    assert!(md.contains("hash `"), "{md}");
    assert_eq!(md.matches(": **").count(), 4, "four claims: {md}");
    let figs = std::fs::read_to_string(dir.join("figures.md")).expect("figures.md");
    for n in &names {
        assert!(figs.contains(&format!("({n})")), "figures.md links {n}");
    }
    for n in names.iter().filter(|n| n.ends_with(".png")) {
        assert!(figs.contains(&format!("]({n})")), "figures.md embeds {n}");
    }
    assert_eq!(
        figs.matches("![").count(),
        15,
        "one image per figure: {figs}"
    );
}

#[test]
fn figures_writes_only_the_asked_format() {
    if !have_adapter() {
        return;
    }
    for format in ["png", "svg"] {
        let dir = tmp(&format!("figs-{format}"));
        // A short boundary sweep: this test is about the files.
        let o = halfstep(&[
            "figures",
            "--format",
            format,
            "--amplitudes",
            "2,5",
            "-o",
            dir.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let names = check_figures(&dir, format);
        assert_eq!(names.len(), 15);
        let figs = std::fs::read_to_string(dir.join("figures.md")).expect("figures.md");
        for n in &names {
            assert!(figs.contains(&format!("]({n})")), "figures.md embeds {n}");
        }
        let other = if format == "png" { ".svg" } else { ".png" };
        assert!(
            !figs.contains(other),
            "{format}: figures.md names no {other}"
        );
    }
}

#[test]
fn figures_bad_format_exits_2_with_one_line() {
    let dir = tmp("figs-bad");
    let l = assert_bad(
        &halfstep(&["figures", "--format", "jpeg", "-o", dir.to_str().unwrap()]),
        "format",
        "invalid value 'jpeg' for '--format",
    );
    assert!(l.contains("png, svg, both"), "{l}");
    assert!(!dir.exists(), "nothing written for a bad format");
    assert_bad(
        &halfstep(&[
            "figures",
            "--amplitudes",
            "2,x",
            "-o",
            dir.to_str().unwrap(),
        ]),
        "amplitudes",
        "--amplitudes",
    );
    assert!(!dir.exists(), "nothing written for bad amplitudes");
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
        "[possible values: baseline, zmp_only, pid, fuzzy, capture_step]",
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

/// Walking on (issue 19): `figures --steps N` walks N half-steps (checked before anything is
/// written, one line, exit 2 when bad); the renders are of the walk, their legend names its
/// planned and actual footholds.
#[test]
fn figures_steps_draws_a_walk() {
    let walk = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/walk-pid.toml");
    let dir = tmp("figs-steps");
    let d = dir.to_str().unwrap();
    for (bad, expect) in [("0", "timing.steps"), ("x", "--steps")] {
        assert_bad(
            &halfstep(&["figures", walk, "--steps", bad, "-o", d]),
            "steps",
            expect,
        );
        assert!(!dir.exists(), "nothing written for --steps {bad}");
    }
    if !have_adapter() {
        return;
    }
    let o = halfstep(&[
        "figures",
        walk,
        "--steps",
        "2",
        "--format",
        "svg",
        "--amplitudes",
        "1",
        "-o",
        d,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for stem in ["fig8a_pid_perspective", "fig10_pid_zmp_top"] {
        let (texts, _) = svg_texts(&dir.join(format!("{stem}.svg")));
        for want in ["planned foothold", "actual foothold"] {
            assert!(
                texts.iter().any(|t| t == want),
                "{stem}: {want} in {texts:?}"
            );
        }
    }
    let (texts, _) = svg_texts(&dir.join("fig8a_pid_perspective.svg"));
    assert!(
        texts.iter().any(|t| t.contains("(end of the run)")),
        "{texts:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
