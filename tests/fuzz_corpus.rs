//! The fuzz targets' corpora and regression inputs replayed on stable Rust (issue 21): every file
//! under `fuzz/corpus/<target>/` and `tests/fuzz_regressions/<target>/` goes through the same
//! checks as the libFuzzer target (`fuzz/src/checks/`, included here). The dynamics state is
//! read by the binary, so its inputs run `halfstep dynamics`.

#[path = "../fuzz/src/checks/mod.rs"]
mod checks;

use std::io::Write;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Every corpus and regression file of `target` (the corpus must not be empty).
fn inputs(target: &str) -> Vec<PathBuf> {
    let corpus = checks::files_in(&root().join("fuzz/corpus").join(target));
    assert!(!corpus.is_empty(), "fuzz/corpus/{target} is empty");
    let mut all = corpus;
    all.extend(checks::files_in(
        &root().join("tests/fuzz_regressions").join(target),
    ));
    all
}

/// Runs `check` on every input of `target`; fails naming each input whose check panicked.
fn replay(target: &str, check: impl Fn(&[u8])) {
    let mut failed = Vec::new();
    let files = inputs(target);
    for f in &files {
        let data = std::fs::read(f).unwrap();
        if let Err(e) = catch_unwind(AssertUnwindSafe(|| check(&data))) {
            let msg = e
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            failed.push(format!("{}: {msg}", f.display()));
        }
    }
    assert!(
        failed.is_empty(),
        "{} of {} inputs failed:\n{}",
        failed.len(),
        files.len(),
        failed.join("\n")
    );
}

#[test]
fn scenario_corpus() {
    replay("scenario", checks::scenario::check);
}

#[test]
fn param_corpus() {
    replay("param", checks::param::check);
}

#[test]
fn fis_corpus() {
    replay("fis", checks::fis::check);
}

#[test]
fn fll_corpus() {
    replay("fll", checks::fll::check);
}

#[test]
fn body_corpus() {
    replay("body", checks::body::check);
}

#[test]
fn urdf_corpus() {
    replay("urdf", checks::urdf::check);
}

#[test]
fn resume_corpus() {
    replay("resume", checks::resume::check);
}

#[test]
fn settings_corpus() {
    replay("settings", checks::settings::check);
}

#[test]
fn recovery_corpus() {
    replay("recovery", checks::recovery::check);
}

/// `halfstep dynamics` with `input` on stdin, as [`checks::dynamics::judge`] takes it.
fn dynamics_binary(input: &[u8]) -> Result<String, String> {
    let mut child = Command::new(env!("CARGO_BIN_EXE_halfstep"))
        .arg("dynamics")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(input).unwrap();
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    match out.status.code() {
        Some(0) => Ok(String::from_utf8_lossy(&out.stdout).into_owned()),
        Some(2) => {
            let line = stderr.strip_suffix('\n').unwrap_or(&stderr);
            let msg = line
                .strip_prefix("halfstep: ")
                .unwrap_or_else(|| panic!("error not printed as `halfstep: …`: {stderr:?}"));
            Err(msg.to_string())
        }
        other => panic!("exit {other:?}: {stderr}"),
    }
}

#[test]
fn dynamics_corpus() {
    replay("dynamics", |d| {
        checks::dynamics::judge(d, dynamics_binary(d))
    });
}

/// The settings parse compiled into the fuzz target (against its copy of `Tab`) answers as the
/// workbench's own does, on every settings input and on every tab.
#[cfg(feature = "gui")]
#[test]
fn settings_copy_agrees_with_the_workbench() {
    use halfstep::workbench::{Tab, files};
    let real: Vec<String> = Tab::ALL
        .iter()
        .map(|t| serde_json::to_string(t).unwrap())
        .collect();
    let copy: Vec<String> = checks::settings::ALL
        .iter()
        .map(|t| serde_json::to_string(t).unwrap())
        .collect();
    assert_eq!(
        real, copy,
        "fuzz/src/checks/settings.rs's Tab differs from the workbench's"
    );
    for f in inputs("settings") {
        let text = std::fs::read_to_string(&f).unwrap_or_default();
        let (a, wa) = files::parse_settings(&text);
        let (b, wb) = checks::settings::parse::parse_settings(&text);
        assert_eq!(
            serde_json::to_string(&a).unwrap(),
            serde_json::to_string(&b).unwrap(),
            "{}",
            f.display()
        );
        assert_eq!(wa, wb, "{}", f.display());
    }
}

/// The checks can fail: each catches what it is there to catch.
#[test]
fn checks_catch_what_they_promise() {
    let fails = |f: &dyn Fn()| catch_unwind(AssertUnwindSafe(f)).is_err();
    // An error on two lines, one that does not name the file, a line past the end.
    assert!(fails(&|| checks::names_file(
        "x.toml:1: a\nb",
        "x.toml",
        "a",
        false
    )));
    assert!(fails(&|| checks::names_file(
        "y.toml:1: a",
        "x.toml",
        "a",
        false
    )));
    assert!(fails(&|| checks::names_file(
        "x.toml:3: a",
        "x.toml",
        "a\nb",
        false
    )));
    assert!(fails(&|| checks::names_file(
        "x.toml: a",
        "x.toml",
        "a",
        true
    )));
    checks::names_file("x.toml:2: a", "x.toml", "a\nb", true);
    // A scenario with a NaN that validation would have let through is refused by the check.
    let mut sc = halfstep::scenario::Scenario::paper();
    checks::scenario::valid(&sc);
    sc.zmp_reference.x_m[0] = f64::NAN;
    assert!(fails(&|| checks::scenario::valid(&sc)));
    // A dynamics output with a non-finite torque (serde_json writes null), or a two-line error.
    let state = br#"{"q": [0], "v": [0], "a": [0]}"#;
    let out = format!(
        "{{\"tau\": [null{}], \"a\": [{}], \"com\": [0,0,0]}}",
        ",0".repeat(53),
        vec!["0"; 54].join(",")
    );
    assert!(fails(&|| checks::dynamics::judge(state, Ok(out.clone()))));
    assert!(fails(&|| checks::dynamics::judge(
        state,
        Err("field `q`:\nx".into())
    )));
    // A resume error that names a line the file does not have.
    assert!(fails(&|| checks::one_line("")));
    let _ = Path::new(".");
}
