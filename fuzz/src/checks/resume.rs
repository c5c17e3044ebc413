//! A sweep's JSONL output given to `halfstep sweep --resume` (`sweep::resume`), for a fixed plan:
//! two parameters of the paper scenario (an integer/float list and a text list) times two
//! controllers, 8 points.

use super::{one_line, text};
use halfstep::scenario::Scenario;
use halfstep::sim::Controller;
use halfstep::sweep::{Param, Plan, Sampling, line_text, resume};
use serde_json::{Map, Value, json};
use std::sync::OnceLock;

/// The file name errors must name.
pub const FILE: &str = "sweep.jsonl";

/// The plan every input is resumed against.
pub fn plan() -> &'static Plan {
    static P: OnceLock<Plan> = OnceLock::new();
    P.get_or_init(|| {
        let sc = Scenario::paper();
        let params = vec![
            Param::parse("control.zmp_pid.kp.2.initial=0,0.25").expect("param"),
            Param::parse("control.local=pid,fuzzy").expect("param"),
        ];
        Plan::new(
            &sc,
            params,
            Sampling::Grid,
            vec![Controller::Baseline, Controller::Pid],
        )
        .expect("plan")
    })
}

/// The line a sweep writes for point `k` (its identifying keys; the metrics do not matter to
/// `resume`).
pub fn line_of_point(k: usize) -> String {
    let p = &plan().points[k];
    let mut params = Map::new();
    for (q, v) in plan().params.iter().zip(&p.values) {
        params.insert(q.path.clone(), serde_json::to_value(v).expect("value"));
    }
    line_text(&json!({
        "index": p.index,
        "params": Value::Object(params),
        "controller": p.controller.name(),
        "status": "ok",
    }))
}

/// `resume` on `data`: an error is one line `--resume: sweep.jsonl:LINE: …` with LINE in the
/// file; a success keeps only whole lines (`keep_bytes` at a line end), names only points of
/// the plan, gives the same answer on the kept bytes, and after appending the line of a point
/// not yet done (as the sweep appends it), that point is done too.
pub fn check(data: &[u8]) {
    let text = text(data);
    let plan = plan();
    let r = match resume(&text, FILE, plan) {
        Err(e) => {
            let m = e.to_string();
            one_line(&m);
            let rest = m
                .strip_prefix("--resume: ")
                .unwrap_or_else(|| panic!("error does not name --resume: {m}"));
            super::names_file(rest, FILE, &text, true);
            return;
        }
        Ok(r) => r,
    };
    assert!(r.keep_bytes <= text.len(), "keep_bytes past the end");
    let kept = &text[..r.keep_bytes];
    assert!(
        kept.is_empty() || kept.ends_with('\n'),
        "keep_bytes {} is not at a line end",
        r.keep_bytes
    );
    assert!(r.done.iter().all(|&k| k < plan.points.len()));
    let again = resume(kept, FILE, plan).expect("the kept lines resume");
    assert_eq!(again, r, "resume of the kept bytes differs");
    if let Some(k) = (0..plan.points.len()).find(|k| !r.done.contains(k)) {
        let appended = format!("{kept}{}", line_of_point(k));
        let more = resume(&appended, FILE, plan)
            .unwrap_or_else(|e| panic!("appending point {k}'s line breaks the file: {e}"));
        assert!(more.done.contains(&k), "point {k} appended but not done");
        assert_eq!(more.done.len(), r.done.len() + 1);
        assert_eq!(more.keep_bytes, appended.len());
    }
}
