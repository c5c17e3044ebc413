//! `halfstep sweep`: many runs of one scenario over a grid or a Latin hypercube of parameter
//! values, one JSON line per run appended to a file (the pure parts: [`halfstep::sweep`]).

use super::CliResult;
use super::experiment::load_scenario;
use super::progress;
use anyhow::{Context, bail};
use halfstep::sweep::{self, Param, Plan, ReferenceCache, Sampling, Shard};
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

/// The arguments of `halfstep sweep`.
#[derive(clap::Args)]
pub struct SweepArgs {
    /// Scenario file (default: the built-in paper scenario).
    scenario: Option<PathBuf>,
    /// PATH=START:STOP:N (N values, both ends included) or PATH=a,b,c; PATH as the TOML spells
    /// it (control.zmp_pid.kp.2.max, perturbation.offsets_deg.9). Repeat for a product.
    #[arg(long = "param", value_name = "PATH=VALUES")]
    params: Vec<String>,
    /// Draw N points of a Latin hypercube over the ranges instead of the grid.
    #[arg(long, value_name = "N")]
    random: Option<usize>,
    /// Seed of --random.
    #[arg(long, value_name = "S")]
    seed: Option<u64>,
    /// Controllers, comma-separated: baseline, zmp_only, pid, fuzzy, capture_step (default: the scenario's
    /// local regulator).
    #[arg(long)]
    controllers: Option<String>,
    /// Threads (default: all cores).
    #[arg(short = 'j', long = "threads", default_value_t = 0)]
    threads: usize,
    /// I/N: run every N-th point starting at I (0-based).
    #[arg(long, value_name = "I/N")]
    shard: Option<String>,
    /// Output file, JSON lines; it must not exist unless --resume (then it is appended to).
    #[arg(short = 'o', long = "output", value_name = "FILE.jsonl")]
    o: PathBuf,
    /// Skip the points whose lines are already in the output file.
    #[arg(long)]
    resume: bool,
}

/// `halfstep sweep [SCENARIO] --param … [--random N --seed S] [--controllers …] [-j T]
/// [--shard I/N] -o FILE.jsonl [--resume]`.
pub fn sweep_cmd(a: &SweepArgs) -> CliResult {
    let params = a
        .params
        .iter()
        .map(|s| Param::parse(s))
        .collect::<halfstep::Result<Vec<_>>>()?;
    let shard = a
        .shard
        .as_deref()
        .map(Shard::parse)
        .transpose()?
        .unwrap_or(Shard::ALL);
    let sampling = Sampling::from_flags(a.random, a.seed)?;
    let sc = load_scenario(a.scenario.as_deref())?;
    let ctl = match &a.controllers {
        None => vec![sc.control.local.into()],
        Some(list) => sweep::parse_controllers(list)?,
    };
    let plan = Plan::new(&sc, params, sampling, ctl)?;
    let name = a.o.display().to_string();
    let done = match std::fs::read(&a.o) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Default::default(),
        Err(e) => bail!("-o: cannot read {name}: {e}"),
        Ok(_) if !a.resume => bail!("-o: {name} exists (--resume completes it; or remove it)"),
        Ok(bytes) => {
            let text = String::from_utf8(bytes).map_err(|_| {
                anyhow::anyhow!("--resume: {name} is not text: not a sweep's output")
            })?;
            let r = sweep::resume(&text, &name, &plan)?;
            if r.keep_bytes < text.len() {
                // A last line cut off by a kill: dropped before appending.
                let f = std::fs::OpenOptions::new().write(true).open(&a.o);
                f.and_then(|f| f.set_len(r.keep_bytes as u64))
                    .with_context(|| format!("-o: cannot truncate {name}"))?;
            }
            r.done
        }
    };
    let todo: Vec<_> = plan
        .shard(shard)
        .filter(|p| !done.contains(&p.index))
        .collect();
    let skipped = plan.shard(shard).count() - todo.len();
    let mut file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&a.o)
        .with_context(|| format!("-o: cannot open {name}"))?;
    // The file's whole lines, bytes: a line that cannot be written whole is cut back to it.
    let mut whole = file
        .metadata()
        .with_context(|| format!("-o: cannot read {name}"))?
        .len();
    let bar = progress::bar(todo.len() as u64, "sweep");
    let cache = ReferenceCache::new();
    let t0 = Instant::now();
    let mut appended = 0usize;
    let ran = sweep::run_parallel(&sc, &plan, &todo, a.threads, &cache, |_, line| {
        // One write of the whole line, then flush: a kill loses at most the runs in flight;
        // a signal (SIGINT, SIGTERM) only stops new runs, the lines of those in flight are
        // written; a failed write (a full disk) leaves the file at its last whole line.
        let text = sweep::line_text(&line);
        if let Err(e) = file.write_all(text.as_bytes()).and_then(|()| file.flush()) {
            let cut = file.set_len(whole).map_or_else(
                |c| format!("cutting it back to its last whole line failed too: {c}"),
                |()| "the file ends at its last whole line".to_string(),
            );
            return Err(halfstep::Error::input(
                name.clone(),
                format!("cannot append a line: {e}; {cut}"),
            ));
        }
        whole += text.len() as u64;
        appended += 1;
        bar.inc(1);
        Ok(())
    });
    if let Err(e) = ran {
        bar.finish_and_clear();
        if halfstep::io::interrupted().is_some() {
            return Err(super::interrupt::error(&format!(
                "{appended} lines appended to {name}, every line whole; `--resume` runs the {} points left",
                todo.len() - appended
            )));
        }
        return Err(e.into());
    }
    bar.finish_and_clear();
    let s = t0.elapsed().as_secs_f64();
    println!(
        "sweep: {} runs appended to {name} in {s:.1} s ({:.1} runs/s); {skipped} already there; {} of {} points in shard {}/{}; {} distinct bodies/gaits",
        todo.len(),
        todo.len() as f64 / s.max(1e-9),
        plan.shard(shard).count(),
        plan.points.len(),
        shard.index,
        shard.count,
        cache.len()
    );
    Ok(())
}
