//! Where every command the docs show runs in CI (issue 22 item 3: "every command shown in the
//! README and the guide runs in CI and its output is checked where the text claims something").
//!
//! [`plan`] gives each documented command (a `console` or `console,no-run` line, an `sh`-block
//! line, a backticked command of the prose) one [`Plan`]: run by the doc test itself (`console`),
//! run in its CI form by the ignored test `documented_commands_run_in_their_ci_form` (which
//! `.ci/run` runs as a step of its own, after the Python and fuzzing set-ups it needs), a step of
//! CI itself (the command occurs in `.ci/run` or `fuzz/ci.sh`), a synopsis (prose with
//! placeholders, or a prose `halfstep` span: checked against `--help` by `sh.rs`), or not run in
//! CI ([`NOT_RUN`], each with its reason, and the docs must say "not run in CI" beside it).
//! A command no rule knows is a failure: a new kind of command gets its CI form here, on purpose.
//!
//! The CI form of each kind (docs/guide/introduction.md, "Conventions of this guide", says the
//! same): `cargo bench …` gets `-- --test` (criterion runs each benchmark once); the workbench
//! (`cargo run --release`, `halfstep` alone) runs under `xvfb-run` with `HALFSTEP_SMOKE_FRAMES=40`
//! (it paints 40 frames, prints their statistics and quits); a libFuzzer run gets
//! `-max_total_time=10` (in place of its own, or added); `cargo fuzz tmin` minimises a planted
//! crash (`fuzz/src/lib.rs`'s canary, `HALFSTEP_FUZZ_CANARY=1`); a line with `--address auto`
//! runs against a local Ray head started on loopback for it; a script with a CI switch of its
//! own ([`CI_ENV`]) gets it. Everything else runs as written.
//! What is checked: the exit status, each `# expect:`, every file a `-o FILE` names is written,
//! the benchmarks a `cargo bench` line selects all run, the workbench prints its frame
//! statistics, the Ray sweep's lines are those of `halfstep sweep` with the same arguments (what
//! docs/guide/python.md claims), tmin's input is smaller and still crashes, and no run changes
//! the repository's files (the fuzz corpus, which a run grows, is put back).

use crate::sh::{Checker, is_name, placeholder};
use crate::sh_words::commands_of;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Seconds of a documented libFuzzer run in its CI form.
pub const FUZZ_SECONDS: u32 = 10;
/// Frames the workbench paints in its CI form.
pub const SMOKE_FRAMES: u32 = 40;
/// The X server the workbench's CI form runs under.
pub const XVFB: &str = "xvfb-run -a -s \"-screen 0 1280x800x24\"";
/// The file `cargo fuzz tmin`'s CI form minimises (in `fuzz/artifacts/TARGET/`).
pub const PLANTED: &str = "crash-planted-by-the-doc-test";
/// The word of the planted crash (as `fuzz/src/lib.rs`'s `CANARY`).
pub const CANARY: &str = "HALFSTEP_FUZZ_CANARY";

/// The documented commands CI does not run: (a word of the command, the reason). The docs must
/// say "not run in CI" on the command's line (a block) or in its paragraph (prose).
pub const NOT_RUN: &[(&str, &str)] = &[
    (
        "scripts/bench_vs_pinocchio.sh",
        "it compiles and times Pinocchio's C++ benchmark from the project's shared anchors \
         (bench.cpp and build.sh in shared/anchors/pinocchio_cpp, not part of this repository: \
         CI has no copy) against the pin wheel's headers, about 3.5 min of C++ build on 2 cores; \
         the correctness side of that comparison, scripts/check_pinocchio.py, runs in CI",
    ),
    (
        "sbatch",
        "it needs a Slurm cluster; the array job's commands (halfstep sweep --shard) run in CI",
    ),
];

/// Scripts run with a switch of their own in CI: (script, variable, value, what it changes).
pub const CI_ENV: &[(&str, &str, &str, &str)] = &[(
    "scripts/check_fuzzy_reference.py",
    "FAST",
    "1",
    "its own switch: the 4000-point fuzzylite column (pure Python, 3 of its 4 minutes) is \
     skipped; the agreement with scikit-fuzzy + MATLAB's defuzzification it exits 1 on is still \
     computed on every system",
)];

/// How a command is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Console,
    ConsoleNoRun,
    Sh,
    Prose,
}

/// One documented command.
#[derive(Debug, Clone)]
pub struct Shown {
    pub file: String,
    pub line: usize,
    pub kind: Kind,
    pub text: String,
    /// The folder its block `cd`-ed to, relative to the repository ("" for the root).
    pub cwd: String,
    pub expect: Vec<String>,
    /// Its line (blocks) or its paragraph (prose): where "not run in CI" must be said.
    pub context: String,
}

impl Shown {
    pub fn here(&self) -> String {
        format!("{}:{}", self.file, self.line)
    }
}

/// Where a run's command runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Dir {
    /// A fresh folder with links to the repository's entries (`scripts/`, `scenarios/`, …), its
    /// own `docs/figures/` (copies of the committed data files) and `target/release/halfstep`
    /// (the built binary).
    Scratch,
    /// The repository's root: `cargo` and the scripts that run `cargo build` (a copy would
    /// rebuild everything).
    Root,
    /// The repository's `fuzz/` (the reliability page's block starts with `cd fuzz`).
    Fuzz,
}

/// What a run's output must show.
#[derive(Debug, Clone, PartialEq)]
pub enum Check {
    /// The output (stdout and stderr) contains it.
    Prints(String),
    /// The output does not contain it.
    Lacks(String),
    /// The run wrote this file or a non-empty folder (relative to its folder).
    Writes(String),
    /// The file `ours` holds the lines of `theirs`, which `cli` writes (both in the run's folder).
    SameLines {
        cli: String,
        ours: String,
        theirs: String,
    },
    /// `cargo fuzz tmin` left a minimised input in `dir`, smaller than the planted one and still
    /// holding the canary word.
    Minimised { dir: String, planted_len: usize },
}

/// A documented command in its CI form.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    pub command: String,
    pub dir: Dir,
    pub env: Vec<(String, String)>,
    /// How the command differs from the docs' (empty: as written).
    pub form: Vec<String>,
    pub checks: Vec<Check>,
    /// Start a local Ray head on loopback first (a line with `--address auto`).
    pub ray: bool,
    /// Needs the nightly toolchain and cargo-fuzz (as `fuzz/ci.sh`).
    pub fuzz: bool,
    /// A file written before the run (relative to its folder) and its contents.
    pub plant: Option<(String, Vec<u8>)>,
    /// Repository folders put back as they were after the run.
    pub restore: Vec<String>,
    /// Put the built binary back afterwards (a cargo line with feature flags replaces it).
    pub keep_bin: bool,
    pub timeout_s: u64,
}

impl Run {
    fn new(command: String, dir: Dir) -> Run {
        Run {
            command,
            dir,
            env: Vec::new(),
            form: Vec::new(),
            checks: Vec::new(),
            ray: false,
            fuzz: false,
            plant: None,
            restore: Vec::new(),
            keep_bin: false,
            timeout_s: 900,
        }
    }
}

/// Where a documented command runs in CI.
#[derive(Debug, Clone, PartialEq)]
pub enum Plan {
    /// A `console` block: `readme_and_guide_examples_run` runs it as written.
    DocTest,
    /// The doc-run step runs it in this form.
    Run(Run),
    /// A step of CI runs it: the file and line.
    CiStep(String),
    /// A prose span that only names a script; the lines that run it are elsewhere.
    Named(String),
    /// Not a command to run: a synopsis (why).
    Synopsis(&'static str),
    /// Not run in CI: the reason ([`NOT_RUN`]).
    NotRun(&'static str),
    /// `cd`, `export`: they set up the lines after them.
    Setup,
}

/// What [`plan`] reads besides the command: the repository's targets and CI's scripts.
pub struct Ctx<'a> {
    pub root: PathBuf,
    pub checker: &'a Checker,
    /// (name, text) of `.ci/run` and `fuzz/ci.sh`.
    pub ci_files: Vec<(String, String)>,
}

impl<'a> Ctx<'a> {
    pub fn new(root: &Path, checker: &'a Checker) -> Ctx<'a> {
        let ci_files = [".ci/run", "fuzz/ci.sh"]
            .iter()
            .map(|f| {
                let text = std::fs::read_to_string(root.join(f)).unwrap();
                (f.to_string(), text)
            })
            .collect();
        Ctx {
            root: root.to_path_buf(),
            checker,
            ci_files,
        }
    }

    /// The line of a CI script that runs `words` (every word, in order, on one line that is not
    /// a comment; `x` matches `…/x`), if any. The doc-run step's own line does not count.
    pub fn ci_step(&self, words: &[String]) -> Option<String> {
        let norm = |w: &str| w.trim_matches(|c| c == '"' || c == '\'').to_string();
        for (name, text) in &self.ci_files {
            for (i, line) in text.lines().enumerate() {
                let t = line.trim();
                if t.starts_with('#') || t.contains("--ignored") {
                    continue;
                }
                let ws: Vec<String> = t.split_whitespace().map(norm).collect();
                // `mdbook` is `"${CARGO_HOME:-$HOME/.cargo}/bin/mdbook"` there.
                let mut it = ws.iter();
                let all = words
                    .iter()
                    .all(|w| it.any(|c| c == w || c.ends_with(&format!("/{w}"))));
                if all {
                    return Some(format!("{name}:{}: {t}", i + 1));
                }
            }
        }
        None
    }
}

/// The text of a line without its `#` comment (a `#` outside quotes, after a blank or first).
pub fn strip_comment(text: &str) -> String {
    let mut quote = None;
    let mut prev = ' ';
    for (i, c) in text.char_indices() {
        match (quote, c) {
            (None, '\'' | '"') => quote = Some(c),
            (Some(q), _) if c == q => quote = None,
            (None, '#') if prev.is_whitespace() => return text[..i].trim_end().to_string(),
            _ => {}
        }
        prev = c;
    }
    text.trim_end().to_string()
}

/// The `VAR=value` words before a command, and the rest.
fn split_env(cmd: &[String]) -> (&[String], &[String]) {
    let n = cmd
        .iter()
        .take_while(|w| w.split_once('=').is_some_and(|(k, _)| is_name(k)))
        .count();
    cmd.split_at(n)
}

/// The value after `-o` / `--output` in each simple command.
fn outputs(cmds: &[Vec<String>]) -> Vec<String> {
    let mut out = Vec::new();
    for c in cmds {
        for (i, w) in c.iter().enumerate() {
            if (w == "-o" || w == "--output") && i + 1 < c.len() {
                out.push(c[i + 1].clone());
            } else if let Some(v) = w.strip_prefix("--output=") {
                out.push(v.to_string());
            }
        }
    }
    out
}

fn is_script(w: &str) -> bool {
    w.contains('/') && (w.ends_with(".sh") || w.ends_with(".py"))
}

/// The script a simple command runs (`scripts/x.sh …`, `python x.py …`, `bash x.sh`), with
/// the words after it.
fn script_of(words: &[String]) -> Option<(&str, &[String])> {
    match words.first().map(String::as_str) {
        Some("python" | "python3" | "bash" | "sh") if words.len() > 1 => {
            Some((words[1].as_str(), &words[2..]))
        }
        Some(w) if is_script(w) => Some((w, &words[1..])),
        _ => None,
    }
}

/// The plan of one documented command (`Err`: no rule knows it).
pub fn plan(s: &Shown, ctx: &Ctx) -> Result<Plan, String> {
    if s.kind == Kind::Console {
        return Ok(Plan::DocTest);
    }
    let cmds = commands_of(&s.text)?;
    let Some(first) = cmds.first() else {
        return Ok(Plan::Setup);
    };
    if let Some((_, why)) = NOT_RUN
        .iter()
        .find(|(w, _)| cmds.iter().flatten().any(|x| x == w))
    {
        return Ok(Plan::NotRun(why));
    }
    let (_, words) = split_env(first);
    let Some(head) = words.first().map(String::as_str) else {
        return Ok(Plan::Setup);
    };
    let prose = s.kind == Kind::Prose;
    if prose && matches!(head, "halfstep" | "target/release/halfstep") {
        return Ok(Plan::Synopsis(
            "a prose `halfstep` span is a synopsis, checked against `--help`",
        ));
    }
    // `crash-…` in a block's tmin line is the crash file's name: CI plants one (below).
    let fuzz_tmin = !prose && head == "cargo" && words.iter().any(|w| w == "tmin");
    // Placeholders (`NAME`, `T`, `…`) in the words, not in `VAR=value` assignments.
    let ph = cmds
        .iter()
        .flat_map(|c| split_env(c).1)
        .find(|w| placeholder(w));
    if !fuzz_tmin && let Some(p) = ph {
        if prose {
            return Ok(Plan::Synopsis("a synopsis: it has placeholders"));
        }
        return Err(format!(
            "`{p}` is a placeholder: a block's line must be runnable as shown"
        ));
    }
    if s.kind == Kind::ConsoleNoRun && head != "halfstep" {
        return Err("a `console,no-run` line must start with `halfstep`".into());
    }
    match head {
        "cd" | "export" if cmds.len() == 1 => Ok(Plan::Setup),
        "halfstep" | "target/release/halfstep" => Ok(Plan::Run(halfstep_run(s, &cmds, words))),
        "cargo" if cmds.len() > 1 => {
            Err("one cargo command per line (its CI form changes it)".into())
        }
        "cargo" => cargo_plan(s, ctx, words),
        "mdbook" | "pytest" => ctx
            .ci_step(words)
            .map(Plan::CiStep)
            .ok_or_else(|| format!("`{head}`: no line of .ci/run runs it")),
        _ => match script_of(words) {
            Some((path, args)) => script_plan(s, ctx, &cmds, words, path, args),
            None => Err(format!(
                "`{head}`: no rule gives it a CI form (tests/doc_examples/ci_run.rs)"
            )),
        },
    }
}

/// A `halfstep` line: as written in a scratch folder; alone, the workbench's CI form.
fn halfstep_run(s: &Shown, cmds: &[Vec<String>], words: &[String]) -> Run {
    let text = strip_comment(&s.text);
    if words.len() == 1 && cmds.len() == 1 {
        return workbench(&text, Dir::Scratch);
    }
    let mut r = Run::new(text, Dir::Scratch);
    r.checks.extend(s.expect.iter().cloned().map(Check::Prints));
    r.checks
        .extend(outputs(cmds).into_iter().map(Check::Writes));
    r
}

/// The workbench (a window) in its CI form.
fn workbench(text: &str, dir: Dir) -> Run {
    let mut r = Run::new(format!("{XVFB} {text}"), dir);
    r.env
        .push(("HALFSTEP_SMOKE_FRAMES".into(), SMOKE_FRAMES.to_string()));
    r.form.push(format!(
        "under `{XVFB}` with HALFSTEP_SMOKE_FRAMES={SMOKE_FRAMES}: the window paints \
         {SMOKE_FRAMES} frames, prints their statistics and quits"
    ));
    r.checks.push(Check::Prints("frames, median".into()));
    r.checks.push(Check::Lacks("panicked".into()));
    r
}

const FEATURE_FLAGS: [&str; 4] = [
    "--no-default-features",
    "--features",
    "--all-features",
    "-F",
];

fn cargo_plan(s: &Shown, ctx: &Ctx, words: &[String]) -> Result<Plan, String> {
    let mut i = 1;
    if words.get(1).is_some_and(|w| w.starts_with('+')) {
        i = 2;
    }
    let Some(sub) = words.get(i).map(String::as_str) else {
        return Err("`cargo` without a subcommand".into());
    };
    let rest = &words[i + 1..];
    let text = strip_comment(&s.text);
    let features = rest
        .iter()
        .any(|w| FEATURE_FLAGS.contains(&w.split('=').next().unwrap()));
    match sub {
        "install" => ctx
            .ci_step(words)
            .map(Plan::CiStep)
            .ok_or_else(|| "a `cargo install` that no CI script runs".into()),
        "test" if !features => {
            // `cargo test [--release] [--test NAME] [-- ARGS]`: part of CI's whole suite.
            let mut keep = vec!["cargo".to_string(), "test".to_string()];
            let mut skip = false;
            for w in rest {
                if w == "--" {
                    break;
                }
                if skip {
                    skip = false;
                } else if w == "--test" {
                    skip = true;
                } else {
                    keep.push(w.clone());
                }
            }
            ctx.ci_step(&keep)
                .map(|l| Plan::CiStep(format!("{l} (the whole suite)")))
                .ok_or_else(|| format!("no line of .ci/run runs `{}`", keep.join(" ")))
        }
        "test" | "build" => {
            let mut r = Run::new(text, Dir::Root);
            r.timeout_s = 3600;
            keep_bin(&mut r, features);
            Ok(Plan::Run(r))
        }
        "bench" => {
            let mut r = Run::new(
                format!(
                    "{text}{}",
                    if rest.iter().any(|w| w == "--") {
                        " --test"
                    } else {
                        " -- --test"
                    }
                ),
                Dir::Root,
            );
            r.form.push(
                "`-- --test` added: criterion runs each benchmark once (the sweep bench its \
                 25 × 2 grid)"
                    .into(),
            );
            let named: Vec<&String> = rest
                .iter()
                .zip(rest.iter().skip(1))
                .filter(|(f, _)| *f == "--bench")
                .map(|(_, n)| n)
                .collect();
            let benches: Vec<String> = if named.is_empty() {
                let default = !rest.iter().any(|w| w == "--no-default-features");
                let all = rest.iter().any(|w| w == "--all-features");
                let on_features: Vec<String> = rest
                    .iter()
                    .zip(rest.iter().skip(1))
                    .filter(|(f, _)| *f == "--features" || *f == "-F")
                    .flat_map(|(_, v)| v.split(',').map(String::from).collect::<Vec<_>>())
                    .collect();
                let on = ctx.checker.enabled_features(default, all, &on_features);
                ctx.checker
                    .benches
                    .iter()
                    .filter(|(_, req)| req.iter().all(|f| on.contains(f)))
                    .map(|(n, _)| n.clone())
                    .collect()
            } else {
                named.into_iter().cloned().collect()
            };
            for b in benches {
                r.checks
                    .push(Check::Prints(format!("Running benches/{b}.rs")));
            }
            r.timeout_s = 3600;
            keep_bin(&mut r, features);
            Ok(Plan::Run(r))
        }
        "run" => {
            let has_args = rest.iter().any(|w| w == "--" || !w.starts_with('-'));
            let mut r = if has_args {
                Run::new(text, Dir::Root)
            } else {
                workbench(&text, Dir::Root)
            };
            r.timeout_s = 3600;
            keep_bin(&mut r, features);
            Ok(Plan::Run(r))
        }
        "fuzz" => fuzz_plan(s, ctx, words, &words[i + 1..]),
        other => Err(format!("`cargo {other}`: no rule gives it a CI form")),
    }
}

/// A cargo line with feature flags (`--no-default-features`) rebuilds `target/release/halfstep`
/// with those features (the binary's path does not depend on them): the GUI build the other
/// commands run is put back after it.
fn keep_bin(r: &mut Run, features: bool) {
    if features {
        r.keep_bin = true;
        r.form.push(
            "the GUI build of target/release/halfstep, which it replaces, is put back after it"
                .into(),
        );
    }
}

/// `cargo [+nightly] fuzz SUB TARGET …`, from `fuzz/`.
fn fuzz_plan(s: &Shown, ctx: &Ctx, words: &[String], args: &[String]) -> Result<Plan, String> {
    let Some(sub) = args.first().map(String::as_str) else {
        return Err("`cargo fuzz` without a subcommand".into());
    };
    if matches!(sub, "build" | "list" | "check") {
        return ctx
            .ci_step(words)
            .map(Plan::CiStep)
            .ok_or_else(|| format!("no line of fuzz/ci.sh runs `cargo fuzz {sub}`"));
    }
    if s.kind == Kind::Sh && s.cwd != "fuzz" {
        return Err("`cargo fuzz` runs from fuzz/: `cd fuzz` first in the block".into());
    }
    let target = args[1..]
        .iter()
        .find(|w| !w.starts_with('-'))
        .ok_or("`cargo fuzz` without a target")?;
    let mut text = strip_comment(&s.text);
    let mut r = Run::new(String::new(), Dir::Fuzz);
    r.fuzz = true;
    r.timeout_s = 3600;
    r.restore = vec!["fuzz/corpus".into(), "fuzz/artifacts".into()];
    match sub {
        "run" => {
            let limit = format!("-max_total_time={FUZZ_SECONDS}");
            if let Some(w) = words.iter().find(|w| w.starts_with("-max_total_time=")) {
                r.form.push(format!("`{w}` → `{limit}`"));
                text = text.replace(w.as_str(), &limit);
            } else {
                r.form.push(format!("`{limit}` added"));
                let sep = if words.iter().any(|w| w == "--") {
                    ""
                } else {
                    " --"
                };
                text = format!("{text}{sep} {limit}");
            }
            r.checks.push(Check::Prints("Done ".into()));
        }
        "cmin" => r.checks.push(Check::Prints("MERGE-OUTER".into())),
        "tmin" => {
            let crash = words
                .iter()
                .find(|w| w.contains('…'))
                .ok_or("`cargo fuzz tmin` without a `crash-…` input")?;
            let planted = format!("artifacts/{target}/{PLANTED}");
            text = text.replace(crash.as_str(), &planted);
            let body = format!(
                "a crash planted by tests/doc_examples for the guide's tmin line: \
                 {CANARY} (it crashes only with HALFSTEP_FUZZ_CANARY set)\n"
            );
            r.checks.push(Check::Minimised {
                dir: format!("artifacts/{target}"),
                planted_len: body.len(),
            });
            r.plant = Some((planted, body.into_bytes()));
            r.env.push(("HALFSTEP_FUZZ_CANARY".into(), "1".into()));
            r.form.push(format!(
                "`{crash}` → a planted crash (fuzz/src/lib.rs's canary, \
                 HALFSTEP_FUZZ_CANARY=1)"
            ));
        }
        other => return Err(format!("`cargo fuzz {other}`: no rule gives it a CI form")),
    }
    if sub != "tmin" {
        // (tmin's output shows the planted crash: libFuzzer's "ERROR: … deadly signal")
        r.checks.push(Check::Lacks("ERROR: libFuzzer".into()));
    }
    r.command = text;
    Ok(Plan::Run(r))
}

fn script_plan(
    s: &Shown,
    ctx: &Ctx,
    cmds: &[Vec<String>],
    words: &[String],
    path: &str,
    args: &[String],
) -> Result<Plan, String> {
    if path.starts_with("python/tests/") {
        let pytest = ["pytest".to_string(), "python/tests".to_string()];
        return ctx
            .ci_step(&pytest)
            .map(Plan::CiStep)
            .ok_or_else(|| "no line of .ci/run runs `pytest python/tests`".into());
    }
    if let Some(l) = ctx.ci_step(words) {
        return Ok(Plan::CiStep(l));
    }
    if s.kind == Kind::Prose && args.is_empty() && words.len() == 1 {
        return Ok(Plan::Named(path.to_string()));
    }
    let src = std::fs::read_to_string(ctx.root.join(path))
        .map_err(|_| format!("`{path}`: no such script"))?;
    let mut r = Run::new(strip_comment(&s.text), dir_of_script(path, &src));
    ci_env(&mut r, path);
    let outs = outputs(cmds);
    if words
        .windows(2)
        .any(|w| w[0] == "--address" && w[1] == "auto")
    {
        r.ray = true;
        r.form.push(
            "a local Ray head is started on loopback for it (`ray start --head`), stopped after"
                .into(),
        );
        // docs/guide/python.md: "Its lines are exactly those of `halfstep sweep` with the same
        // arguments": the same words without Ray's own flags.
        let mut cli = vec!["halfstep".to_string(), "sweep".to_string()];
        let mut k = 0;
        while k < args.len() {
            match args[k].as_str() {
                "--address" | "--num-cpus" | "--chunk" => k += 1,
                "-o" | "--output" => {
                    k += 1;
                    cli.push("-o".into());
                    cli.push(format!("{}.halfstep-sweep.jsonl", args[k]));
                }
                w => cli.push(crate::sh::sh_quote(w)),
            }
            k += 1;
        }
        let ours = outs.first().ok_or("a Ray sweep without `-o`")?.to_string();
        r.checks.push(Check::SameLines {
            cli: cli.join(" "),
            theirs: format!("{ours}.halfstep-sweep.jsonl"),
            ours,
        });
    }
    r.checks.extend(outs.into_iter().map(Check::Writes));
    Ok(Plan::Run(r))
}

/// A script's CI switch ([`CI_ENV`]), if it has one.
fn ci_env(r: &mut Run, path: &str) {
    for (script, var, value, what) in CI_ENV {
        if *script == path {
            r.env.push((var.to_string(), value.to_string()));
            r.form.push(format!("{var}={value}: {what}"));
        }
    }
}

/// A shell script with a line that runs `cargo` runs from the repository's root (in a copy,
/// cargo would rebuild everything); any other script in a scratch folder.
fn dir_of_script(path: &str, src: &str) -> Dir {
    if path.ends_with(".sh") && src.lines().any(|l| l.trim_start().starts_with("cargo ")) {
        Dir::Root
    } else {
        Dir::Scratch
    }
}

/// Plans every command; a prose span that only names a script refers to the lines that run it
/// (or, where none does, runs as written: the script with no arguments).
pub fn plan_all(shown: &[Shown], ctx: &Ctx) -> Vec<Result<Plan, String>> {
    let mut plans: Vec<_> = shown.iter().map(|s| plan(s, ctx)).collect();
    let runs_script = |p: &Plan, s: &Shown, path: &str| -> bool {
        let mentions = || commands_of(&s.text).is_ok_and(|c| c.iter().flatten().any(|w| w == path));
        matches!(p, Plan::Run(_) | Plan::CiStep(_) | Plan::NotRun(_)) && mentions()
    };
    for i in 0..plans.len() {
        let Ok(Plan::Named(path)) = &plans[i] else {
            continue;
        };
        let path = path.clone();
        let other = shown
            .iter()
            .zip(&plans)
            .find(|(s, p)| p.as_ref().is_ok_and(|p| runs_script(p, s, &path)));
        plans[i] = Ok(match other {
            Some((_, Ok(Plan::NotRun(why)))) => Plan::NotRun(why),
            Some((s, _)) => Plan::Named(format!("{path}: run by {}", s.here())),
            None => {
                let s = &shown[i];
                let src = std::fs::read_to_string(ctx.root.join(&path)).unwrap_or_default();
                let mut r = Run::new(strip_comment(&s.text), dir_of_script(&path, &src));
                ci_env(&mut r, &path);
                Plan::Run(r)
            }
        });
    }
    plans
}

/// The failures of the plans: a command no rule knows, a CI step that does not exist, a
/// command not run in CI whose docs do not say so.
pub fn plan_failures(shown: &[Shown], plans: &[Result<Plan, String>]) -> Vec<String> {
    let mut out = Vec::new();
    for (s, p) in shown.iter().zip(plans) {
        match p {
            Err(why) => out.push(format!("{}: `{}`: {why}", s.here(), s.text.trim())),
            Ok(Plan::NotRun(_)) if !s.context.to_lowercase().contains("not run in ci") => {
                out.push(format!(
                    "{}: `{}` is not run in CI: the docs must say \"not run in CI\" beside it",
                    s.here(),
                    s.text.trim()
                ))
            }
            _ => {}
        }
    }
    out
}

/// The distinct runs and where the docs show each.
pub fn distinct_runs(shown: &[Shown], plans: &[Result<Plan, String>]) -> Vec<(Run, Vec<String>)> {
    let mut out: Vec<(Run, Vec<String>)> = Vec::new();
    for (s, p) in shown.iter().zip(plans) {
        if let Ok(Plan::Run(r)) = p {
            match out.iter_mut().find(|(o, _)| o == r) {
                Some((_, at)) => at.push(s.here()),
                None => out.push((r.clone(), vec![s.here()])),
            }
        }
    }
    out
}

// ------------------------------------------------------------------------------------------
// Running them

/// What is wrong with a finished run, if anything (`dir`: the folder it ran in).
pub fn verdict(r: &Run, ok: bool, output: &str, dir: &Path) -> Option<String> {
    if !ok {
        return Some("exit status not 0".into());
    }
    for c in &r.checks {
        match c {
            Check::Prints(t) if !output.contains(t.as_str()) => {
                return Some(format!("the output lacks {t:?}"));
            }
            Check::Lacks(t) if output.contains(t.as_str()) => {
                return Some(format!("the output has {t:?}"));
            }
            Check::Writes(f) => {
                let p = dir.join(f);
                let written = if p.is_dir() {
                    std::fs::read_dir(&p).is_ok_and(|mut d| d.next().is_some())
                } else {
                    std::fs::metadata(&p).is_ok_and(|m| m.len() > 0)
                };
                if !written {
                    return Some(format!("`{f}` was not written"));
                }
            }
            Check::SameLines { ours, theirs, cli } => {
                let read = |f: &str| -> Vec<String> {
                    let mut l: Vec<String> = std::fs::read_to_string(dir.join(f))
                        .unwrap_or_default()
                        .lines()
                        .map(String::from)
                        .collect();
                    l.sort();
                    l
                };
                let (a, b) = (read(ours), read(theirs));
                if a.is_empty() || a != b {
                    return Some(format!(
                        "`{ours}` ({} lines) does not hold the lines of `{cli}` ({} lines)",
                        a.len(),
                        b.len()
                    ));
                }
            }
            Check::Minimised {
                dir: d,
                planted_len,
            } => {
                let found = std::fs::read_dir(dir.join(d)).ok().and_then(|rd| {
                    rd.filter_map(|e| e.ok())
                        .filter(|e| {
                            e.file_name()
                                .to_string_lossy()
                                .starts_with("minimized-from-")
                        })
                        .filter_map(|e| std::fs::read(e.path()).ok())
                        .find(|b| b.len() < *planted_len && contains(b, CANARY.as_bytes()))
                });
                if found.is_none() {
                    return Some(format!(
                        "no minimised input in `{d}` smaller than the planted {planted_len} bytes \
                         and still holding the canary"
                    ));
                }
            }
            _ => {}
        }
    }
    None
}

fn contains(hay: &[u8], needle: &[u8]) -> bool {
    hay.windows(needle.len()).any(|w| w == needle)
}

/// The repository's files (path → length and hash), what git would see: the build folders,
/// caches and the fuzzers' scratch folders (all git-ignored) left out.
pub fn snapshot(root: &Path) -> BTreeMap<PathBuf, (u64, u64)> {
    use std::hash::{Hash, Hasher};
    fn skip(rel: &Path) -> bool {
        let s = rel.to_string_lossy();
        let name = rel
            .file_name()
            .map(|n| n.to_string_lossy())
            .unwrap_or_default();
        name == ".git"
            || name == "target"
            || name == "__pycache__"
            || name == ".pytest_cache"
            || name.ends_with(".new.png")
            || s.starts_with("target-")
            || [
                ".gl",
                "python/.venv",
                "fuzz/artifacts",
                "fuzz/coverage",
                "fuzz/corpus-work",
                "docs/book",
            ]
            .contains(&s.as_ref())
            || s.starts_with("python/halfstep/") && s.ends_with(".so")
    }
    fn walk(root: &Path, rel: &Path, out: &mut BTreeMap<PathBuf, (u64, u64)>) {
        let Ok(rd) = std::fs::read_dir(root.join(rel)) else {
            return;
        };
        for e in rd.flatten() {
            let r = rel.join(e.file_name());
            if skip(&r) {
                continue;
            }
            let Ok(ft) = e.file_type() else { continue };
            if ft.is_dir() {
                walk(root, &r, out);
            } else if let Ok(bytes) = std::fs::read(root.join(&r)) {
                let mut h = std::collections::hash_map::DefaultHasher::new();
                bytes.hash(&mut h);
                out.insert(r, (bytes.len() as u64, h.finish()));
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(root, Path::new(""), &mut out);
    out
}

/// What changed between two snapshots.
pub fn changes(
    a: &BTreeMap<PathBuf, (u64, u64)>,
    b: &BTreeMap<PathBuf, (u64, u64)>,
) -> Vec<String> {
    let keys: BTreeSet<_> = a.keys().chain(b.keys()).collect();
    keys.into_iter()
        .filter(|k| a.get(*k) != b.get(*k))
        .map(|k| {
            let what = match (a.contains_key(k), b.contains_key(k)) {
                (false, _) => "new",
                (_, false) => "removed",
                _ => "changed",
            };
            format!("{} ({what})", k.display())
        })
        .collect()
}

fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap().flatten() {
        let p = e.path();
        if e.file_type().unwrap().is_dir() {
            copy_tree(&p, &to.join(e.file_name()));
        } else {
            std::fs::copy(&p, to.join(e.file_name())).unwrap();
        }
    }
}

/// A fresh folder for one run, removed when dropped.
pub struct Scratch(pub PathBuf);

impl Scratch {
    /// Links to the repository's top-level entries except `docs/` (its own, with
    /// `docs/figures/` holding copies of the committed data files) and `target/` (its own, with
    /// `target/release/halfstep` the built binary).
    pub fn new(root: &Path, bin: &Path, tag: usize) -> Scratch {
        let d = std::env::temp_dir().join(format!("halfstep-ci-doc-{}-{tag}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(d.join("docs/figures")).unwrap();
        std::fs::create_dir_all(d.join("target/release")).unwrap();
        std::fs::create_dir_all(d.join("config")).unwrap();
        for e in std::fs::read_dir(root).unwrap().flatten() {
            let name = e.file_name();
            let n = name.to_string_lossy();
            if n == "docs" || n == "target" || n == ".git" || n.starts_with("target-") {
                continue;
            }
            std::os::unix::fs::symlink(e.path(), d.join(&name)).unwrap();
        }
        for e in std::fs::read_dir(root.join("docs/figures"))
            .unwrap()
            .flatten()
        {
            let p = e.path();
            if p.extension()
                .is_some_and(|x| x == "jsonl" || x == "json" || x == "csv" || x == "toml")
            {
                std::fs::copy(&p, d.join("docs/figures").join(e.file_name())).unwrap();
            }
        }
        std::os::unix::fs::symlink(bin, d.join("target/release/halfstep")).unwrap();
        Scratch(d)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Runs `sh -c command` in `dir` with `env`, in a process group of its own (killed whole at the
/// timeout); (exit ok, stdout + stderr).
pub fn sh(
    command: &str,
    dir: &Path,
    env: &[(String, String)],
    timeout: Duration,
) -> (bool, String) {
    use std::os::unix::process::CommandExt;
    static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = N.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let out_file = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("halfstep-ci-doc-{}-{n}.out", std::process::id()));
    let out = std::fs::File::create(&out_file).unwrap();
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(command)
        .current_dir(dir)
        .envs(env.iter().map(|(k, v)| (k, v)))
        .stdin(Stdio::null())
        .stdout(out.try_clone().unwrap())
        .stderr(out)
        .process_group(0)
        .spawn()
        .expect("run sh");
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break Some(s);
        }
        if start.elapsed() > timeout {
            let _ = Command::new("kill")
                .args(["-KILL", &format!("-{}", child.id())])
                .status();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let text = String::from_utf8_lossy(&std::fs::read(&out_file).unwrap_or_default()).into_owned();
    let _ = std::fs::remove_file(&out_file);
    match status {
        Some(s) => (s.success(), text),
        None => (false, format!("{text}\n<timed out after {timeout:?}>")),
    }
}

/// The last `n` lines of a text.
pub fn tail(text: &str, n: usize) -> String {
    let lines: Vec<&str> = text.lines().collect();
    lines[lines.len().saturating_sub(n)..].join("\n")
}

/// Runs one documented command in its CI form; `Err` says what went wrong.
pub fn run_one(r: &Run, root: &Path, bin: &Path, tag: usize) -> Result<String, String> {
    let scratch = Scratch::new(root, bin, tag);
    let dir = match r.dir {
        Dir::Scratch => scratch.0.clone(),
        Dir::Root => root.to_path_buf(),
        Dir::Fuzz => root.join("fuzz"),
    };
    let path = format!(
        "{}:{}",
        bin.parent().unwrap().display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let mut env: Vec<(String, String)> = vec![
        ("PATH".into(), path),
        (
            "HALFSTEP_CONFIG_DIR".into(),
            scratch.0.join("config").display().to_string(),
        ),
        ("RAY_USAGE_STATS_ENABLED".into(), "0".into()),
    ];
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        let x = scratch.0.join("xdg");
        std::fs::create_dir_all(&x).unwrap();
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&x, std::fs::Permissions::from_mode(0o700)).unwrap();
        env.push(("XDG_RUNTIME_DIR".into(), x.display().to_string()));
    }
    let saved_bin = r.keep_bin.then(|| {
        let keep = scratch.0.join("halfstep-gui-build");
        std::fs::copy(bin, &keep).unwrap();
        keep
    });
    // The fuzz lines use fuzz/ci.sh's build: its HALFSTEP_FUZZ_TARGET_DIR where set.
    if r.fuzz
        && let Ok(t) = std::env::var("HALFSTEP_FUZZ_TARGET_DIR")
    {
        env.push(("CARGO_TARGET_DIR".into(), t));
    }
    env.extend(r.env.iter().cloned());
    // The folders put back afterwards, saved first (None: it did not exist).
    let saved: Vec<(PathBuf, Option<PathBuf>)> = r
        .restore
        .iter()
        .enumerate()
        .map(|(k, rel)| {
            let p = root.join(rel);
            let keep = scratch.0.join(format!("saved-{k}"));
            if p.is_dir() {
                copy_tree(&p, &keep);
                (p, Some(keep))
            } else {
                (p, None)
            }
        })
        .collect();
    let before = snapshot(root);
    if let Some((f, body)) = &r.plant {
        let p = dir.join(f);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, body).unwrap();
    }
    if r.ray {
        let (ok, out) = sh(
            "ray start --head --node-ip-address=127.0.0.1 --num-cpus=2 \
             --include-dashboard=false --disable-usage-stats",
            &dir,
            &env,
            Duration::from_secs(180),
        );
        if !ok {
            return Err(format!("`ray start --head` failed:\n{}", tail(&out, 30)));
        }
    }
    let (mut ok, mut output) = sh(&r.command, &dir, &env, Duration::from_secs(r.timeout_s));
    if r.ray {
        let _ = sh("ray stop --force", &dir, &env, Duration::from_secs(120));
    }
    for c in &r.checks {
        if let Check::SameLines { cli, .. } = c
            && ok
        {
            let (cli_ok, cli_out) = sh(cli, &dir, &env, Duration::from_secs(600));
            output.push_str(&format!("\n$ {cli}\n{cli_out}"));
            ok &= cli_ok;
        }
    }
    let why = verdict(r, ok, &output, &dir);
    for (p, keep) in &saved {
        let _ = std::fs::remove_dir_all(p);
        if let Some(k) = keep {
            copy_tree(k, p);
        }
    }
    if let Some(keep) = &saved_bin {
        // A fresh file, not the hard link cargo may have left to its other build.
        let _ = std::fs::remove_file(bin);
        std::fs::copy(keep, bin).unwrap();
    }
    let changed = changes(&before, &snapshot(root));
    match why {
        Some(w) => Err(format!(
            "{w}; output (last 40 lines):\n{}",
            tail(&output, 40)
        )),
        None if !changed.is_empty() => Err(format!(
            "it changed the repository's files: {}",
            changed.join(", ")
        )),
        None => Ok(output),
    }
}

/// Whether the fuzzing toolchain `fuzz/ci.sh` uses is here (nightly cargo and cargo-fuzz).
pub fn fuzz_toolchain() -> bool {
    let ok = |args: &[&str]| {
        Command::new("cargo")
            .args(args)
            .output()
            .is_ok_and(|o| o.status.success())
    };
    ok(&["+nightly", "--version"]) && ok(&["fuzz", "--version"])
}
