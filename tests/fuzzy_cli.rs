//! End-to-end tests of `halfstep fis ...`.

use std::path::PathBuf;
use std::process::{Command, Output};

fn halfstep(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_halfstep"))
        .args(args)
        .output()
        .expect("run halfstep")
}

fn asset() -> String {
    concat!(env!("CARGO_MANIFEST_DIR"), "/assets/paper-regulator.fis").to_string()
}

fn tmp(name: &str) -> PathBuf {
    let d = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("halfstep-fuzzy-cli-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn one(o: &Output) -> f64 {
    assert!(o.status.success(), "{}", stderr(o));
    let s = stdout(o);
    assert_eq!(s.lines().count(), 1, "{s}");
    s.trim().parse().unwrap()
}

#[test]
fn eval_prints_one_output_per_line() {
    let a = asset();
    // Zero error and zero change: the symmetric system answers 0.
    assert!(one(&halfstep(&["fis", "eval", &a, "0", "0"])).abs() < 1e-12);
    let pos = one(&halfstep(&["fis", "eval", &a, "0.05", "0.001"]));
    let neg = one(&halfstep(&["fis", "eval", &a, "-0.05", "-0.001"]));
    assert!(pos > 0.0 && (pos + neg).abs() < 1e-12, "{pos} {neg}");
    // Out of range is clamped: far beyond equals the range end.
    let far = one(&halfstep(&["fis", "eval", &a, "5", "1"]));
    let end = one(&halfstep(&["fis", "eval", &a, "0.1", "0.005"]));
    assert_eq!(far, end);
}

#[test]
fn eval_two_outputs_from_a_hand_written_fis() {
    // x = .25 fires lo .75 and hi .25. Output grid 0..4 (5 points), a = [1, .5, 0, 0, 0],
    // b = [0, 0, 0, .5, 1].
    // y1: max(min(.75, a), min(.25, b)) = [.75, .5, 0, .25, .25] -> 2.25 / 1.75 = 9/7.
    // y2 (NOT consequents): not a = [0, .5, 1, 1, 1], not b = [1, 1, 1, .5, 0];
    //     max(min(.75, not a), min(.25, not b)) = [.25, .5, .75, .75, .75].
    let text = "[System]\nName='two'\nType='mamdani'\nNumInputs=1\nNumOutputs=2\nNumRules=2\n\
        AndMethod='min'\nOrMethod='max'\nImpMethod='min'\nAggMethod='max'\nDefuzzMethod='centroid'\n\
        NumSamplePoints=5\n\n[Input1]\nName='x'\nRange=[0 1]\nNumMFs=2\nMF1='lo':'trimf',[0 0 1]\n\
        MF2='hi':'trimf',[0 1 1]\n\n[Output1]\nName='y1'\nRange=[0 4]\nNumMFs=2\n\
        MF1='a':'trimf',[0 0 2]\nMF2='b':'trimf',[2 4 4]\n\n[Output2]\nName='y2'\nRange=[0 4]\n\
        NumMFs=2\nMF1='a':'trimf',[0 0 2]\nMF2='b':'trimf',[2 4 4]\n\n[Rules]\n1, 1 -1 (1) : 1\n2, 2 -2 (1) : 1\n";
    let p = tmp("two.fis");
    std::fs::write(&p, text).unwrap();
    let o = halfstep(&["fis", "eval", p.to_str().unwrap(), "0.25"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Vec<f64> = stdout(&o).lines().map(|l| l.parse().unwrap()).collect();
    assert_eq!(v.len(), 2);
    assert!((v[0] - 9.0 / 7.0).abs() < 1e-12, "{v:?}");
    let want = (0.5 + 1.5 + 2.25 + 3.0) / 3.0;
    assert!((v[1] - want).abs() < 1e-12, "{v:?}");
}

#[test]
fn surface_writes_csv() {
    let out = tmp("surface.csv");
    let o = halfstep(&[
        "fis",
        "surface",
        &asset(),
        "--n",
        "5",
        "--csv",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "error,error_change,du");
    assert_eq!(lines.len(), 1 + 25);
    let row: Vec<f64> = lines[1].split(',').map(|t| t.parse().unwrap()).collect();
    assert_eq!(&row[..2], &[-0.1, -0.005]);
    assert!(
        row[2] < -0.5,
        "both inputs most negative: strongly negative output"
    );
    // The centre point (third of five on each axis) is 0.
    let mid: Vec<f64> = lines[13].split(',').map(|t| t.parse().unwrap()).collect();
    assert_eq!(&mid[..2], &[0.0, 0.0]);
    assert!(mid[2].abs() < 1e-12);
}

#[test]
fn convert_round_trips_through_fll_and_toml() {
    let fll = tmp("p.fll");
    let fis = tmp("p.fis");
    let toml = tmp("p.toml");
    for (a, b) in [
        (asset(), fll.clone()),
        (fll.display().to_string(), toml.clone()),
        (toml.display().to_string(), fis.clone()),
    ] {
        let o = halfstep(&["fis", "convert", &a, b.to_str().unwrap()]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let fll_text = std::fs::read_to_string(&fll).unwrap();
    assert!(
        fll_text.contains("term: NB Gaussian -0.1 0.02123304500720048"),
        "{fll_text}"
    );
    assert_eq!(
        std::fs::read_to_string(&fis).unwrap(),
        std::fs::read_to_string(asset()).unwrap()
    );
}

#[test]
fn errors_are_one_line_and_exit_2() {
    let bad = tmp("bad.fis");
    let good = std::fs::read_to_string(asset()).unwrap();
    std::fs::write(
        &bad,
        good.replacen("MF3='ZE':'gaussmf'", "MF3='ZE':'nomf'", 1),
    )
    .unwrap();
    let a = asset();
    let b = bad.to_str().unwrap();
    for args in [
        vec!["fis", "eval", b, "0", "0"],
        vec!["fis", "eval", "/nonexistent/x.fis", "0", "0"],
        vec!["fis", "eval", &a, "0"],
        vec!["fis", "convert", &a, "out.xyz"],
    ] {
        let o = halfstep(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let e = stderr(&o);
        assert!(e.starts_with("halfstep: ") && e.lines().count() == 1, "{e}");
        assert!(!e.contains("panicked"));
    }
    let e = stderr(&halfstep(&["fis", "eval", b, "0", "0"]));
    assert!(e.contains("bad.fis:20:") && e.contains("nomf"), "{e}");
}
