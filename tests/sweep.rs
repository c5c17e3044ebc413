//! `halfstep sweep` end to end: the lines, shards, resume, a diverging point, bad input.

use serde_json::Value;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn halfstep(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_halfstep"))
        .args(args)
        .output()
        .unwrap()
}

fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

fn dir(name: &str) -> PathBuf {
    let d = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("halfstep-sweep-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn lines(p: &Path) -> Vec<String> {
    std::fs::read_to_string(p)
        .unwrap()
        .lines()
        .map(str::to_string)
        .collect()
}

fn parse(l: &str) -> Value {
    serde_json::from_str(l).unwrap()
}

/// A fast sweep: a 4 ms sample (a quarter of the paper's samples), 3 × 2 points, two controllers.
const FAST: [&str; 8] = [
    "sweep",
    "--param",
    "timing.sample_s=0.004",
    "--param",
    "control.zmp_pid.kp.2.max=0.5:1.5:3",
    "--param",
    "perturbation.offsets_deg.9=2,5",
    "--controllers=pid,baseline",
];

fn fast(out: &Path, extra: &[&str]) -> Output {
    let mut a: Vec<&str> = FAST.to_vec();
    let o = out.to_str().unwrap();
    a.extend(["-o", o]);
    a.extend(extra);
    halfstep(&a)
}

#[test]
fn a_grid_gives_one_line_per_run_with_the_run_json_keys() {
    let d = dir("grid");
    let out = d.join("g.jsonl");
    let o = halfstep(&[
        "sweep",
        "--param",
        "control.zone_mm=5,4",
        "--controllers",
        "pid,fuzzy",
        "-o",
        out.to_str().unwrap(),
    ]);
    ok(&o);
    let l: Vec<Value> = lines(&out).iter().map(|l| parse(l)).collect();
    assert_eq!(l.len(), 4);
    let idx: BTreeSet<u64> = l.iter().map(|v| v["index"].as_u64().unwrap()).collect();
    assert_eq!(idx, BTreeSet::from([0, 1, 2, 3]));
    // Point 0 is the base scenario with the PID: its line holds `run --json`'s every key and value.
    let run = halfstep(&["run", "--controller", "pid", "--json"]);
    ok(&run);
    let run: Value = serde_json::from_slice(&run.stdout).unwrap();
    let p0 = l.iter().find(|v| v["index"] == 0).unwrap();
    for (k, v) in run.as_object().unwrap() {
        assert_eq!(&p0[k], v, "key {k}");
    }
    assert_eq!(p0["status"], "ok");
    assert_eq!(p0["params"]["control.zone_mm"], 5);
    let p3 = l.iter().find(|v| v["index"] == 3).unwrap();
    assert_eq!(
        (
            p3["controller"].as_str(),
            p3["params"]["control.zone_mm"].as_i64()
        ),
        (Some("fuzzy"), Some(4))
    );
    assert_ne!(p3["scenario_hash"], p0["scenario_hash"]);
}

#[test]
fn shards_together_are_the_whole_sweep_and_resume_completes_a_cut_file() {
    let d = dir("shards");
    let (all, s0, s1) = (d.join("all.jsonl"), d.join("s0.jsonl"), d.join("s1.jsonl"));
    ok(&fast(&all, &["-j", "2"]));
    ok(&fast(&s0, &["--shard", "0/2", "-j", "1"]));
    ok(&fast(&s1, &["--shard", "1/2"]));
    let whole: BTreeSet<String> = lines(&all).into_iter().collect();
    assert_eq!(whole.len(), 12);
    let (a, b) = (lines(&s0), lines(&s1));
    assert_eq!(a.len() + b.len(), 12);
    assert!(
        a.iter()
            .all(|l| parse(l)["index"].as_u64().unwrap().is_multiple_of(2))
    );
    let parts: BTreeSet<String> = a.into_iter().chain(b).collect();
    assert_eq!(parts, whole, "the shards' lines are the unsharded run's");
    // Cut the file after 5 whole lines and half of the 6th, as a kill would.
    let text = std::fs::read_to_string(&all).unwrap();
    let cut: usize = text
        .split_inclusive('\n')
        .take(5)
        .map(str::len)
        .sum::<usize>()
        + 40;
    std::fs::write(&all, &text[..cut]).unwrap();
    let o = fast(&all, &["--resume"]);
    ok(&o);
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("7 runs appended"),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    let again = lines(&all);
    assert_eq!(again.len(), 12, "no duplicates");
    assert_eq!(again.iter().cloned().collect::<BTreeSet<_>>(), whole);
    // Resuming a complete file runs nothing.
    let o = fast(&all, &["--resume"]);
    ok(&o);
    assert!(String::from_utf8_lossy(&o.stdout).contains("0 runs appended"));
    assert_eq!(lines(&all).len(), 12);
}

#[test]
fn a_diverging_or_refused_point_is_a_line() {
    let d = dir("diverge");
    let out = d.join("d.jsonl");
    let o = halfstep(&[
        "sweep",
        "--param",
        "timing.sample_s=0.004",
        "--param",
        "control.zmp_pid.kp.2.max=1,1000",
        "--param",
        "control.zmp_pid.kp.2.inc=1000",
        "--param",
        "perturbation.offsets_deg.9=5,40",
        "--controllers",
        "zmp_only",
        "-o",
        out.to_str().unwrap(),
    ]);
    ok(&o);
    let l: Vec<Value> = lines(&out).iter().map(|l| parse(l)).collect();
    assert_eq!(l.len(), 4);
    let by = |i: u64| l.iter().find(|v| v["index"] == i).unwrap();
    assert_eq!(by(0)["status"], "ok");
    assert!(
        by(2)["outcome"].as_str().unwrap().starts_with("diverged"),
        "{}",
        by(2)
    );
    assert_eq!(by(2)["balance_kept"], false);
    // 40 deg at the ankle roll: past the joint's limits, the run is refused, still a line.
    assert_eq!(by(1)["status"], "failed");
    assert!(
        by(1)["outcome"]
            .as_str()
            .unwrap()
            .contains("beyond its limits")
    );
}

#[test]
fn random_draws_are_a_reproducible_latin_hypercube() {
    let d = dir("random");
    let (a, b) = (d.join("a.jsonl"), d.join("b.jsonl"));
    let args = |o: &Path| {
        vec![
            "sweep".to_string(),
            "--param".into(),
            "timing.sample_s=0.004".into(),
            "--param".into(),
            "control.zmp_pid.kp.2.max=0.5:1.5:2".into(),
            "--random".into(),
            "6".into(),
            "--seed".into(),
            "9".into(),
            "--controllers".into(),
            "baseline".into(),
            "-o".into(),
            o.display().to_string(),
        ]
    };
    let run = |o: &Path| halfstep(&args(o).iter().map(String::as_str).collect::<Vec<_>>());
    ok(&run(&a));
    ok(&run(&b));
    let (la, lb) = (lines(&a), lines(&b));
    assert_eq!(
        la.iter().collect::<BTreeSet<_>>(),
        lb.iter().collect::<BTreeSet<_>>()
    );
    let mut strata: Vec<usize> = la
        .iter()
        .map(|l| {
            ((parse(l)["params"]["control.zmp_pid.kp.2.max"]
                .as_f64()
                .unwrap()
                - 0.5)
                * 6.0) as usize
        })
        .collect();
    strata.sort();
    assert_eq!(strata, [0, 1, 2, 3, 4, 5]);
}

#[test]
fn bad_input_exits_2_with_one_line_naming_the_flag() {
    let d = dir("bad");
    let out = d.join("o.jsonl");
    let o = out.to_str().unwrap();
    let not_sweep = d.join("x.jsonl");
    std::fs::write(&not_sweep, "{\"a\": 1}\n").unwrap();
    let ns = not_sweep.to_str().unwrap();
    for (args, needle) in [
        (vec!["--param", "control.zone_mm"], "--param"),
        (vec!["--param", "control.zone_mm=1:2:0"], "--param"),
        (vec!["--param", "control.zone_mm=6:4:3"], "START"),
        (vec!["--param", "control.zone_mm=-1"], "control.zone_mm"),
        (
            vec!["--param", "control.zmp_pid.kp.2.mx=1"],
            "control.zmp_pid.kp.2.max",
        ),
        (vec!["--shard", "2/2"], "--shard"),
        (vec!["--shard", "0/0"], "--shard"),
        (vec!["--random", "0"], "--random"),
        (vec!["--controllers", "pd"], "--controllers"),
    ] {
        let mut a = vec!["sweep", "-o", o];
        a.extend(args.iter());
        let r = halfstep(&a);
        assert_eq!(r.status.code(), Some(2), "{args:?}");
        let e = String::from_utf8_lossy(&r.stderr);
        assert_eq!(e.trim().lines().count(), 1, "{args:?}: {e}");
        assert!(
            e.starts_with("halfstep: ") && e.contains(needle),
            "{args:?}: {e}"
        );
        assert!(!out.exists(), "{args:?} wrote a file");
    }
    let r = halfstep(&["sweep", "--resume", "-o", ns]);
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("--resume"));
    let r = halfstep(&["sweep", "-o", ns]);
    assert_eq!(
        r.status.code(),
        Some(2),
        "an existing file without --resume"
    );
    assert_eq!(std::fs::read_to_string(&not_sweep).unwrap(), "{\"a\": 1}\n");
}
