//! `halfstep boundary --steps N` (issue 19, item 4): beyond one half-step the five controllers
//! run and each gets `walk_deg`; the single half-step's output keeps its keys and values.

use serde_json::Value;
use std::collections::BTreeSet;
use std::process::{Command, Output};

fn halfstep(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_halfstep"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap()
}

fn stdout(o: &Output) -> String {
    assert!(
        o.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout.clone()).unwrap()
}

fn json(o: &Output) -> Value {
    serde_json::from_str(&stdout(o)).unwrap()
}

fn keys(v: &Value) -> BTreeSet<String> {
    v.as_object().unwrap().keys().cloned().collect()
}

fn set(k: &[&str]) -> BTreeSet<String> {
    k.iter().map(|s| s.to_string()).collect()
}

const FOUR: [&str; 4] = ["baseline", "zmp_only", "pid", "fuzzy"];
const FIVE: [&str; 5] = ["baseline", "zmp_only", "pid", "fuzzy", "capture_step"];
const CURVE_KEYS: [&str; 7] = [
    "balance_deg",
    "small_deg",
    "capture_deg",
    "final_error_deg",
    "balance_kept",
    "small",
    "capture_kept",
];

#[test]
fn walk_boundary_reports_walk_deg_for_five_controllers() {
    let amps = [0.5, 3.0];
    let b = json(&halfstep(&[
        "boundary",
        "scenarios/walk-pid.toml",
        "--steps",
        "2",
        "--amplitudes",
        "0.5,3",
        "--json",
    ]));
    assert_eq!(b["steps"], 2);
    assert_eq!(b["amplitudes_deg"], serde_json::json!(amps));
    assert_eq!(keys(&b["walk_deg"]), set(&FIVE));
    let pats = b["patterns"].as_array().unwrap();
    assert_eq!(pats.len(), 4);
    let mut walk_keys = set(&CURVE_KEYS);
    walk_keys.extend(set(&["walk_deg", "walked", "steps_completed"]));
    for c in FIVE {
        let mut overall: Option<f64> = None;
        let mut any_none = false;
        for p in pats {
            let mut want = set(&FIVE);
            want.insert("signs".into());
            assert_eq!(keys(p), want);
            let o = &p[c];
            assert_eq!(keys(o), walk_keys, "{c}");
            let walked: Vec<bool> = o["walked"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_bool().unwrap())
                .collect();
            let done: Vec<u64> = o["steps_completed"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_u64().unwrap())
                .collect();
            assert_eq!((walked.len(), done.len()), (2, 2), "{c}");
            for (w, d) in walked.iter().zip(&done) {
                // Walked: both half-steps completed (and no fall).
                assert!(!w || *d == 2, "{c}: walked with {d} steps");
                assert!(*d <= 2, "{c}");
            }
            // walk_deg: the last walked amplitude before the first that is not.
            let want = walked
                .iter()
                .zip(amps)
                .take_while(|(w, _)| **w)
                .last()
                .map(|(_, a)| a);
            assert_eq!(o["walk_deg"].as_f64(), want, "{c}");
            match want {
                Some(a) => overall = Some(overall.map_or(a, |o: f64| o.min(a))),
                None => any_none = true,
            }
        }
        let overall = if any_none { None } else { overall };
        assert_eq!(b["walk_deg"][c].as_f64(), overall, "{c}");
    }

    // The text names the five and the overall row.
    let t = stdout(&halfstep(&[
        "boundary",
        "scenarios/walk-pid.toml",
        "--steps",
        "2",
        "--amplitudes",
        "0.5,3",
    ]));
    assert!(t.contains("2 half-steps per run, 40 runs"), "{t}");
    assert!(
        t.contains("capture_step") && t.contains("walk_deg, all signs"),
        "{t}"
    );
}

#[test]
fn single_half_step_output_is_unchanged() {
    let args = ["boundary", "--amplitudes", "0.5,5", "--json"];
    let b = json(&halfstep(&args));
    assert_eq!(
        keys(&b),
        set(&[
            "halfstep_version",
            "scenario",
            "scenario_hash",
            "amplitudes_deg",
            "patterns"
        ])
    );
    let pats = b["patterns"].as_array().unwrap();
    assert_eq!(pats.len(), 4);
    for p in pats {
        let mut want = set(&FOUR);
        want.insert("signs".into());
        assert_eq!(keys(p), want);
        for c in FOUR {
            assert_eq!(keys(&p[c]), set(&CURVE_KEYS), "{c}");
        }
    }
    // The same values as the library's boundary (what the command printed before `--steps`).
    let sc = halfstep::scenario::Scenario::paper();
    let lib = halfstep::boundary::boundary(&sc, &[0.5, 5.0], 2).unwrap();
    assert_eq!(lib.steps, 1);
    for (p, lp) in pats.iter().zip(&lib.patterns) {
        assert_eq!(p["signs"], serde_json::json!(lp.signs));
        assert_eq!(lp.curves.len(), 4);
        for c in &lp.curves {
            let o = &p[c.controller];
            assert_eq!(o["balance_deg"].as_f64(), c.balance_deg, "{}", c.controller);
            assert_eq!(o["small_deg"].as_f64(), c.small_deg, "{}", c.controller);
            assert_eq!(o["capture_deg"].as_f64(), c.capture_deg, "{}", c.controller);
            assert_eq!(c.walk_deg, None);
            assert!(c.points.iter().all(|q| q.walked.is_none()));
        }
    }
    // `--steps 1` is the default: byte for byte the same output, text and JSON.
    let explicit = stdout(&halfstep(&[
        "boundary",
        "--amplitudes",
        "0.5,5",
        "--steps",
        "1",
        "--json",
    ]));
    assert_eq!(explicit, stdout(&halfstep(&args)));
    let text = |extra: &[&str]| {
        let mut a = vec!["boundary", "--amplitudes", "0.5,5"];
        a.extend(extra);
        // The text carries the wall time ("in 1.1 s"): compare without it.
        stdout(&halfstep(&a))
            .lines()
            .map(|l| l.split(" runs in ").next().unwrap().to_string())
            .collect::<Vec<_>>()
    };
    let t1 = text(&[]);
    assert_eq!(t1, text(&["--steps", "1"]));
    assert!(t1[0].ends_with("(0.50..5.00 deg), 32"), "{}", t1[0]);
    assert!(
        !t1.iter()
            .any(|l| l.contains("capture_step") || l.contains("walk"))
    );
    // A walk scenario cut to one half-step is the four-controller boundary too.
    let w = json(&halfstep(&[
        "boundary",
        "scenarios/walk-pid.toml",
        "--steps",
        "1",
        "--amplitudes",
        "0.5",
        "--json",
    ]));
    assert!(w.get("walk_deg").is_none() && w.get("steps").is_none());
    let mut want = set(&FOUR);
    want.insert("signs".into());
    assert_eq!(keys(&w["patterns"][0]), want);
}

#[test]
fn bad_steps_is_one_line() {
    let o = halfstep(&["boundary", "--steps", "0", "--amplitudes", "1"]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(e.trim().lines().count(), 1, "{e}");
    assert!(e.contains("--steps") || e.contains("timing.steps"), "{e}");
}
