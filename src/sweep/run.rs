//! Running a sweep's points: one JSON line per point, on a pool of threads, and resuming a
//! sweep from its output file.

use super::cache::ReferenceCache;
use super::path::ParamValue;
use super::plan::{Plan, Point};
use crate::error::{Error, Result};
use crate::scenario::Scenario;
use serde_json::{Map, Value, json};
use std::collections::{BTreeMap, HashSet};

/// The version written into every line (`halfstep_version`): the one of `run --json`.
pub use crate::experiment::VERSION;

/// What became of a point (the line's `status`).
fn status_line(status: &str, outcome: String) -> BTreeMap<String, Value> {
    let mut m = BTreeMap::new();
    m.insert("status".into(), json!(status));
    m.insert("outcome".into(), json!(outcome));
    m.insert("balance_kept".into(), json!(false));
    m
}

/// Runs one point and returns its line, an object with sorted keys: `index`, `params` (path →
/// value), `controller`, `status` (`ok`; `invalid`: the point's scenario fails validation;
/// `failed`: the model, the reference or the run refused it), `outcome`, every `run --json`
/// metric key (on `ok` only; a diverged run is `ok` with its outcome), `scenario`,
/// `scenario_hash` (the point's scenario; the base's when invalid), `halfstep_version`.
/// Never fails: a point that cannot run is a line saying why.
pub fn run_point(base: &Scenario, plan: &Plan, point: &Point, cache: &ReferenceCache) -> Value {
    let mut m = match base.with_values(&plan.assignments(point)) {
        Err(e) => {
            let mut m = status_line("invalid", e.to_string());
            m.insert("scenario_hash".into(), json!(base.hash()));
            m
        }
        Ok(sc) => {
            let mut m = match simulate(&sc, point, cache) {
                Ok(v) => v,
                Err(e) => status_line("failed", e.to_string()),
            };
            m.insert("scenario_hash".into(), json!(sc.hash()));
            m
        }
    };
    let params: Map<String, Value> = plan
        .params
        .iter()
        .zip(&point.values)
        .map(|(p, v)| {
            (
                p.path.clone(),
                serde_json::to_value(v).unwrap_or(Value::Null),
            )
        })
        .collect::<BTreeMap<_, _>>()
        .into_iter()
        .collect();
    m.insert("index".into(), json!(point.index));
    m.insert("params".into(), Value::Object(params));
    m.insert("controller".into(), json!(point.controller.name()));
    m.insert("scenario".into(), json!(base.name));
    m.insert("halfstep_version".into(), json!(VERSION));
    // Inserted in sorted order: the same text whether or not serde_json keeps insertion order.
    Value::Object(m.into_iter().collect())
}

fn simulate(
    sc: &Scenario,
    point: &Point,
    cache: &ReferenceCache,
) -> Result<BTreeMap<String, Value>> {
    let (model, reference) = cache.get(sc)?;
    let (_, met) = crate::experiment::run_one(sc, &model, reference, point.controller)?;
    let Value::Object(obj) =
        serde_json::to_value(&met).map_err(|e| Error::input("metrics", e.to_string()))?
    else {
        return Err(Error::input("metrics", "not an object"));
    };
    let mut m: BTreeMap<String, Value> = obj.into_iter().collect();
    m.insert("status".into(), json!("ok"));
    Ok(m)
}

/// A line as the file holds it: compact JSON and one `\n`.
pub fn line_text(line: &Value) -> String {
    let mut s = line.to_string();
    s.push('\n');
    s
}

/// Runs `points` on `threads` threads (0: all cores) and hands each line to `on_line` on the
/// calling thread, as each run finishes (so one writer appends whole lines). `on_line`
/// returning an error stops the sweep (runs in flight finish, no new one starts) and is
/// returned. An interruption request ([`crate::io::request_interrupt`]: the binary's SIGINT
/// and SIGTERM handlers) stops it too, within 0.1 s plus the runs in flight, whose lines are
/// still handed to `on_line`; the interruption's error is then returned.
pub fn run_parallel(
    base: &Scenario,
    plan: &Plan,
    points: &[&Point],
    threads: usize,
    cache: &ReferenceCache,
    mut on_line: impl FnMut(&Point, Value) -> Result<()>,
) -> Result<()> {
    use rayon::prelude::*;
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::mpsc::RecvTimeoutError;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| Error::input("-j", e.to_string()))?;
    let stop = AtomicBool::new(false);
    let (tx, rx) = std::sync::mpsc::channel::<(usize, Value)>();
    std::thread::scope(|s| {
        let stop = &stop;
        s.spawn(move || {
            pool.install(|| {
                points
                    .par_iter()
                    .enumerate()
                    .for_each_with(tx, |tx, (k, p)| {
                        let go =
                            !stop.load(Ordering::Relaxed) && crate::io::interrupted().is_none();
                        if go {
                            let _ = tx.send((k, run_point(base, plan, p, cache)));
                        }
                    })
            })
        });
        let (mut result, mut handed) = (Ok(()), 0);
        loop {
            // Woken at least every 0.1 s to see an interruption request while runs go on.
            match rx.recv_timeout(std::time::Duration::from_millis(100)) {
                Ok((k, line)) if result.is_ok() => {
                    handed += 1;
                    result = on_line(points[k], line);
                    if result.is_err() {
                        stop.store(true, Ordering::Relaxed);
                    }
                }
                Ok(_) | Err(RecvTimeoutError::Timeout) => {}
                Err(RecvTimeoutError::Disconnected) => break,
            }
            if crate::io::interrupted().is_some() {
                stop.store(true, Ordering::Relaxed);
            }
        }
        // Points skipped because of an interruption: its error (not when every line came).
        result.and_then(|()| match handed < points.len() {
            true => crate::io::check_interrupt(),
            false => Ok(()),
        })
    })
}

/// What an existing output file holds for `plan`: the indices already done, and how many
/// bytes of the file are whole lines (a last line cut off by a kill, with no `\n`, is not
/// counted: the caller truncates the file there before appending).
#[derive(Clone, Debug, PartialEq)]
pub struct Resume {
    /// Indices of the points whose lines are in the file.
    pub done: HashSet<usize>,
    /// Length of the file's whole lines, bytes.
    pub keep_bytes: usize,
}

/// Reads a sweep's output file (`name` for messages) for `--resume`: every line must be a
/// sweep line of this plan (an object with `index`, `params` and `controller` equal to that
/// point's), else an error naming `--resume`, the file and the line.
pub fn resume(text: &str, name: &str, plan: &Plan) -> Result<Resume> {
    let err = |line: usize, m: String| Error::input("--resume", format!("{name}:{line}: {m}"));
    let mut done = HashSet::new();
    let mut keep_bytes = 0;
    let mut offset = 0;
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    for (i, raw) in lines.iter().enumerate() {
        offset += raw.len();
        let whole = raw.ends_with('\n');
        let l = raw.trim();
        if l.is_empty() {
            // A blank last line without its `\n` is not a whole line (found by the fuzz
            // target `resume`): not kept, like any other cut-off last line.
            if whole {
                keep_bytes = offset;
            }
            continue;
        }
        let v: Value = match serde_json::from_str(l) {
            Ok(v) => v,
            // A torn last line (killed mid-write) after at least one good line: dropped.
            Err(_) if !whole && !done.is_empty() => break,
            Err(_) => return Err(err(i + 1, "not a JSON line: not a sweep's output".into())),
        };
        let index = v.get("index").and_then(Value::as_u64).map(|i| i as usize);
        let Some(p) = index.and_then(|k| plan.points.get(k)) else {
            return Err(err(
                i + 1,
                "no `index` of this sweep's points: not this sweep's output".into(),
            ));
        };
        let params: Option<Vec<ParamValue>> = plan
            .params
            .iter()
            .map(|q| {
                v.get("params")
                    .and_then(|o| o.get(&q.path))
                    .and_then(|x| serde_json::from_value(x.clone()).ok())
            })
            .collect();
        let same_count =
            v.get("params").and_then(Value::as_object).map(|o| o.len()) == Some(plan.params.len());
        let ctl = v.get("controller").and_then(Value::as_str);
        if params.as_ref() != Some(&p.values) || !same_count || ctl != Some(p.controller.name()) {
            return Err(err(
                i + 1,
                format!(
                    "point {} has other parameters or controller: not this sweep's output",
                    p.index
                ),
            ));
        }
        if whole {
            done.insert(p.index);
            keep_bytes = offset;
        }
        // A last line without its `\n` (cut just before it) is dropped too and run again:
        // appending after it would join two lines.
    }
    Ok(Resume { done, keep_bytes })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::Controller;
    use crate::sweep::{Param, Sampling};

    fn plan() -> (Scenario, Plan) {
        let sc = Scenario::paper();
        let params = vec![
            // Each value alone is valid; initial 0.8 above max 0.5 (point 3) is not.
            Param::parse("control.zmp_pid.kp.2.initial=0,0.8").unwrap(),
            Param::parse("control.zmp_pid.kp.2.max=1,0.5").unwrap(),
        ];
        let p = Plan::new(&sc, params, Sampling::Grid, vec![Controller::Baseline]).unwrap();
        (sc, p)
    }

    #[test]
    fn lines_carry_the_point_and_an_invalid_point_is_a_line() {
        let (sc, p) = plan();
        let cache = ReferenceCache::new();
        let ok = run_point(&sc, &p, &p.points[0], &cache);
        assert_eq!(ok["status"], "ok");
        assert_eq!(ok["index"], 0);
        assert_eq!(ok["controller"], "baseline");
        assert_eq!(ok["params"]["control.zmp_pid.kp.2.initial"], 0);
        assert_eq!(ok["params"]["control.zmp_pid.kp.2.max"], 1);
        assert!(ok["zmp_dev_max_mm"].is_number());
        let two = run_point(&sc, &p, &p.points[1], &cache);
        let mut by_hand = sc.clone();
        by_hand.control.zmp_pid.kp[2].max = 0.5;
        assert_eq!(two["scenario_hash"], by_hand.hash());
        assert_eq!(two["status"], "ok");
        let bad = run_point(&sc, &p, &p.points[3], &cache);
        assert_eq!(bad["status"], "invalid");
        assert!(
            bad["outcome"].as_str().unwrap().contains("initial"),
            "{bad}"
        );
        assert_eq!(bad["balance_kept"], false);
        // Same point, same line (a fresh cache changes nothing).
        assert_eq!(run_point(&sc, &p, &p.points[0], &ReferenceCache::new()), ok);
        assert_eq!(cache.len(), 1);
    }

    #[test]
    fn resume_finds_the_done_points_and_refuses_other_files() {
        let (sc, p) = plan();
        let cache = ReferenceCache::new();
        let l1 = line_text(&run_point(&sc, &p, &p.points[1], &cache));
        let l3 = line_text(&run_point(&sc, &p, &p.points[3], &cache));
        let text = format!("{l3}{l1}");
        let r = resume(&text, "f", &p).unwrap();
        assert_eq!(r.done, HashSet::from([1, 3]));
        assert_eq!(r.keep_bytes, text.len());
        let torn = format!("{l3}{}", &l1[..l1.len() / 2]);
        let r = resume(&torn, "f", &p).unwrap();
        assert_eq!((r.done.len(), r.keep_bytes), (1, l3.len()));
        let no_newline = format!("{l3}{}", l1.trim_end());
        let r = resume(&no_newline, "f", &p).unwrap();
        assert_eq!((r.done.len(), r.keep_bytes), (1, l3.len()));
        assert!(resume("", "f", &p).unwrap().done.is_empty());
        for bad in [
            "hello\n".to_string(),
            "{\"index\": 9}\n".to_string(),
            l1.replace("\"index\":1", "\"index\":0"),
            l1.replace("\"baseline\"", "\"pid\""),
            format!("{l3}not json\n"),
        ] {
            let e = resume(&bad, "f", &p).unwrap_err().to_string();
            assert!(e.starts_with("--resume: f:"), "{bad}: {e}");
        }
    }
}
