//! `halfstep sweep`'s speed (issue 15: "two threads give ≥ 1.7× one thread on this 2-core
//! machine, and a 1,000-run gain sweep finishes in under 15 s"): a 25 × 40 grid over Table 2's
//! k_p Max and Table 1's trunk k_p Max with the PID, on the paper scenario, run on one thread
//! and then on two, back to back (a fresh reference cache each time: the one reference solve is
//! inside the timing). Plain timing, not criterion: one 1,000-run sweep takes seconds.
//!
//! `cargo bench --bench sweep` (with `-- --test`, as CI runs it: a 25 × 2 grid, once);
//! `HALFSTEP_SWEEP_REPS` (default 1) repeats the pair,
//! `HALFSTEP_SWEEP_RUNS_PER_GAIN` (default 40: 25 × 40 = 1,000 runs) shrinks it.

use halfstep::scenario::Scenario;
use halfstep::sim::Controller;
use halfstep::sweep::{Param, Plan, ReferenceCache, Sampling, run_parallel};
use std::time::Instant;

fn env(name: &str, default: usize) -> usize {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// CPU time of this process so far (user + system), s, from /proc (None elsewhere): on a
/// machine shared with other work it shows whether two threads do more work than one, which
/// the wall time alone cannot tell.
fn cpu_s() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = stat.rsplit_once(')')?.1;
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

fn main() {
    // `cargo bench` passes `--bench`; `cargo test --benches` passes nothing and `cargo bench --
    // --test` (criterion's "run each benchmark once", what CI runs) adds `--test`: a tiny sweep.
    let args: Vec<String> = std::env::args().collect();
    let quick = !args.iter().any(|a| a == "--bench") || args.iter().any(|a| a == "--test");
    let n = if quick {
        2
    } else {
        env("HALFSTEP_SWEEP_RUNS_PER_GAIN", 40)
    };
    let reps = if quick {
        1
    } else {
        env("HALFSTEP_SWEEP_REPS", 1)
    };
    let sc = Scenario::paper();
    let params = vec![
        Param::parse("control.local_pid.kp.0.max=50:250:25").unwrap(),
        Param::parse(&format!("control.zmp_pid.kp.2.max=0.5:2:{n}")).unwrap(),
    ];
    let plan = Plan::new(&sc, params, Sampling::Grid, vec![Controller::Pid]).unwrap();
    let points: Vec<_> = plan.points.iter().collect();
    let time = |threads: usize| {
        let cache = ReferenceCache::new();
        let c0 = cpu_s();
        let t0 = Instant::now();
        let mut lines = 0usize;
        run_parallel(&sc, &plan, &points, threads, &cache, |_, l| {
            assert_eq!(l["status"], "ok", "{l}");
            lines += 1;
            Ok(())
        })
        .unwrap();
        assert_eq!(lines, points.len());
        let cpu = c0.zip(cpu_s()).map_or(f64::NAN, |(a, b)| b - a);
        (t0.elapsed().as_secs_f64(), cpu)
    };
    for rep in 0..reps {
        let (one, cpu1) = time(1);
        let (two, cpu2) = time(2);
        println!(
            "sweep/{} runs (rep {rep}): 1 thread {one:.2} s ({:.1} runs/s, CPU {cpu1:.2} s), 2 threads {two:.2} s ({:.1} runs/s, CPU {cpu2:.2} s), speed-up {:.2}x",
            points.len(),
            points.len() as f64 / one,
            points.len() as f64 / two,
            one / two
        );
    }
}
