//! The documentation's examples run (issue 22): every ```` ```console ```` block of README.md and
//! docs/guide/**.md is extracted, each `$ ` line is run by `sh` in a fresh temporary directory
//! (copies of `scenarios/` and `assets/`, an empty `docs/figures/`) with the built `halfstep`
//! first on the `PATH`; it must exit 0 and print every `# expect: TEXT` that follows it.
//! ```` ```console,no-run ```` blocks (windows, long runs) are only checked to parse: each
//! `halfstep` line is run with `--help` appended. The conventions are in
//! docs/guide/introduction.md ("Conventions of this guide").
//!
//! The ```` ```sh ```` blocks and the backticked commands of the prose (cargo, scripts, fuzz
//! targets) are checked without being run: tests/doc_examples/sh.rs.
//!
//! And every documented command runs in CI (tests/doc_examples/ci_run.rs): the fast test
//! `every_documented_command_runs_in_ci` gives each one its place (this test, CI's doc-run
//! step, another CI step, a synopsis, or "not run in CI" with the reason); the ignored test
//! `documented_commands_run_in_their_ci_form` is CI's doc-run step (`.ci/run`: `cargo test
//! --release --test doc_examples -- --ignored`), which runs the long ones (the benchmarks, the
//! scripts, the Ray sweep, the fuzz lines, the workbench) in their CI form and checks what they
//! print. `HALFSTEP_DOC_RUN_ONLY=A|B` runs only the commands containing A or B.
//!
//! Also here: the scenario reference of docs/guide/formats.md against the scenario's own types
//! (`Scenario::leaf_paths`), both ways.
//!
//! Only with the `gui` feature: the examples include `screenshot`, `figures` and `animate`.
#![cfg(feature = "gui")]

#[path = "doc_examples/ci_run.rs"]
mod ci_run;
#[path = "doc_examples/sh.rs"]
mod sh;
#[path = "doc_examples/sh_words.rs"]
mod sh_words;

use halfstep::scenario::Scenario;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Longest one documented command may take before it counts as failed.
const COMMAND_TIMEOUT: Duration = Duration::from_secs(90);

/// One shell command of a block and the fragments its output must contain.
#[derive(Debug, PartialEq)]
struct Example {
    command: String,
    expect: Vec<String>,
}

/// A ```` ```console ```` block: where it is, whether it runs, its commands.
#[derive(Debug)]
struct Block {
    file: String,
    line: usize,
    run: bool,
    examples: Vec<Example>,
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The console blocks of one Markdown text. A `$ ` line ending in `\` continues on the next
/// line; `# expect: TEXT` attaches TEXT to the command before it; other lines are output.
fn blocks_of(text: &str, file: &str) -> Vec<Block> {
    let mut out = Vec::new();
    let mut cur: Option<Block> = None;
    let mut continuing = false;
    for (i, line) in text.lines().enumerate() {
        let t = line.trim_start();
        if let Some(info) = t.strip_prefix("```") {
            if let Some(b) = cur.take() {
                out.push(b);
                continue;
            }
            let info = info.trim();
            if info == "console" || info == "console,no-run" {
                cur = Some(Block {
                    file: file.to_string(),
                    line: i + 1,
                    run: info == "console",
                    examples: Vec::new(),
                });
            } else {
                // Another fence: skip to its end by a block that is not kept.
                cur = Some(Block {
                    file: String::new(),
                    line: 0,
                    run: false,
                    examples: Vec::new(),
                });
            }
            continue;
        }
        let Some(b) = cur.as_mut() else { continue };
        if b.file.is_empty() {
            continue;
        }
        if continuing {
            let last = b.examples.last_mut().expect("a command to continue");
            last.command.push('\n');
            last.command.push_str(line);
            continuing = line.ends_with('\\');
        } else if let Some(cmd) = t.strip_prefix("$ ") {
            b.examples.push(Example {
                command: cmd.to_string(),
                expect: Vec::new(),
            });
            continuing = cmd.ends_with('\\');
        } else if let Some(e) = t.strip_prefix("# expect: ") {
            let last = b
                .examples
                .last_mut()
                .unwrap_or_else(|| panic!("{file}:{}: `# expect:` before any command", i + 1));
            last.expect.push(e.to_string());
        }
    }
    out.retain(|b| !b.file.is_empty());
    out
}

/// README.md and every page of docs/guide (the `figures` link to docs/figures left out).
fn doc_files() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let mut entries: Vec<_> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        entries.sort();
        for p in entries {
            let meta = std::fs::symlink_metadata(&p).unwrap();
            if meta.file_type().is_symlink() {
                continue;
            }
            if meta.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|e| e == "md") {
                out.push(p);
            }
        }
    }
    let mut files = vec![root().join("README.md")];
    walk(&root().join("docs/guide"), &mut files);
    files
}

fn all_blocks() -> Vec<Block> {
    let mut blocks = Vec::new();
    for f in doc_files() {
        let text = std::fs::read_to_string(&f).unwrap();
        let name = f.strip_prefix(root()).unwrap().display().to_string();
        blocks.extend(blocks_of(&text, &name));
    }
    blocks
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let p = e.path();
        if e.file_type().unwrap().is_dir() {
            copy_dir(&p, &to.join(e.file_name()));
        } else {
            std::fs::copy(&p, to.join(e.file_name())).unwrap();
        }
    }
}

/// A fresh directory for one block, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new(tag: usize) -> Scratch {
        let d = std::env::temp_dir().join(format!("halfstep-doc-{}-{tag}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        copy_dir(&root().join("scenarios"), &d.join("scenarios"));
        copy_dir(&root().join("assets"), &d.join("assets"));
        std::fs::create_dir_all(d.join("docs/figures")).unwrap();
        Scratch(d)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Runs `command` with `sh -c` in `dir`, the built binary first on the PATH; (exit ok,
/// stdout + stderr). The runner is CI's doc-run step's ([`ci_run::sh`]).
fn shell(command: &str, dir: &Path) -> (bool, String) {
    let bin = Path::new(env!("CARGO_BIN_EXE_halfstep"));
    let path = format!(
        "{}:{}",
        bin.parent().unwrap().display(),
        std::env::var("PATH").unwrap_or_default()
    );
    ci_run::sh(command, dir, &[("PATH".into(), path)], COMMAND_TIMEOUT)
}

/// What is wrong with one example's result, if anything.
fn check(ex: &Example, ok: bool, output: &str) -> Option<String> {
    if !ok {
        return Some(format!("exit status not 0; output:\n{output}"));
    }
    for e in &ex.expect {
        if !output.contains(e.as_str()) {
            return Some(format!("output lacks {e:?}; output:\n{output}"));
        }
    }
    None
}

/// Without `HALFSTEP_REQUIRE_ADAPTER` a machine with no graphics adapter skips the rendering
/// examples (as the rendering tests do); CI sets it, so there it fails.
fn no_adapter(output: &str) -> bool {
    std::env::var_os("HALFSTEP_REQUIRE_ADAPTER").is_none()
        && output.to_lowercase().contains("adapter")
}

#[test]
fn extraction_follows_the_documented_conventions() {
    let md = "text\n```console\n$ halfstep model\n# expect: total mass\nsome output\n$ halfstep sweep \\\n    --param a=1 -o x.jsonl\n# expect: one\n# expect: two\n```\n```sh\n$ cargo run\n```\n```console,no-run\n$ halfstep\n```\n";
    let b = blocks_of(md, "x.md");
    assert_eq!(b.len(), 2, "{b:?}");
    assert!(b[0].run && !b[1].run);
    assert_eq!(b[0].line, 2);
    assert_eq!(
        b[0].examples,
        vec![
            Example {
                command: "halfstep model".into(),
                expect: vec!["total mass".into()]
            },
            Example {
                command: "halfstep sweep \\\n    --param a=1 -o x.jsonl".into(),
                expect: vec!["one".into(), "two".into()]
            },
        ]
    );
    // A check can fail: a missing fragment, a bad exit.
    let ex = &b[0].examples[0];
    assert!(check(ex, true, "total mass 75 kg").is_none());
    assert!(check(ex, true, "nothing").is_some());
    assert!(check(ex, false, "total mass").is_some());
}

#[test]
fn readme_and_guide_examples_run() {
    let start = Instant::now();
    let blocks = all_blocks();
    let n_run: usize = blocks
        .iter()
        .filter(|b| b.run)
        .map(|b| b.examples.len())
        .sum();
    let n_parse: usize = blocks
        .iter()
        .filter(|b| !b.run)
        .map(|b| b.examples.len())
        .sum();
    // The README and the guide have examples; an extraction that finds none is a failure.
    assert!(
        blocks.iter().any(|b| b.file == "README.md"),
        "no console block in README.md"
    );
    assert!(n_run >= 30, "only {n_run} runnable examples found");
    let mut failures = Vec::new();
    let mut skipped = 0;
    for (k, b) in blocks.iter().enumerate() {
        let dir = Scratch::new(k);
        for ex in &b.examples {
            let command = if b.run {
                ex.command.clone()
            } else if ex.command.starts_with("halfstep") {
                format!("{} --help", ex.command)
            } else {
                failures.push(format!(
                    "{}:{}: a no-run block's command must start with `halfstep`: {}",
                    b.file, b.line, ex.command
                ));
                continue;
            };
            let t0 = Instant::now();
            let (ok, output) = shell(&command, &dir.0);
            let secs = t0.elapsed().as_secs_f64();
            if secs > 20.0 {
                eprintln!(
                    "{}:{}: `{}` took {secs:.1} s (over ~20 s: mark it no-run?)",
                    b.file, b.line, ex.command
                );
            }
            if !ok && no_adapter(&output) {
                skipped += 1;
                eprintln!(
                    "{}:{}: skipped (no graphics adapter): {}",
                    b.file, b.line, ex.command
                );
                continue;
            }
            let expect_none = Example {
                command: String::new(),
                expect: Vec::new(),
            };
            let what = if b.run { ex } else { &expect_none };
            if let Some(why) = check(what, ok, &output) {
                failures.push(format!("{}:{}: `{}`: {why}", b.file, b.line, ex.command));
            }
        }
    }
    eprintln!(
        "doc examples: {n_run} run, {n_parse} parse-checked, {skipped} skipped, in {:.1} s",
        start.elapsed().as_secs_f64()
    );
    assert!(
        failures.is_empty(),
        "{} documented command(s) failed:\n\n{}",
        failures.len(),
        failures.join("\n\n")
    );
}

/// Every sh-block line and prose command of README.md and the guide (tests/doc_examples/sh.rs):
/// `halfstep` lines parse-checked in a scratch folder, the rest checked without running.
#[test]
fn sh_blocks_and_prose_commands_check() {
    let start = Instant::now();
    let checker = sh::Checker::new(&root(), Path::new(env!("CARGO_BIN_EXE_halfstep")));
    let mut lines = Vec::new();
    let mut failures = Vec::new();
    for f in doc_files() {
        let text = std::fs::read_to_string(&f).unwrap();
        let name = f.strip_prefix(root()).unwrap().display().to_string();
        let (block_lines, fence_errors) = sh::sh_lines_of(&text, &name);
        lines.extend(block_lines);
        failures.extend(fence_errors);
        lines.extend(sh::prose_spans(&text, &name));
    }
    let n_sh = lines.iter().filter(|l| !l.prose).count();
    let n_prose = lines.len() - n_sh;
    // The quick start, the benchmarks, the fuzz runs: an extraction that finds few is broken.
    assert!(n_sh >= 15, "only {n_sh} sh-block lines found");
    assert!(n_prose >= 50, "only {n_prose} prose commands found");
    let report = checker.check_all(&lines);
    for n in &report.notes {
        eprintln!("doc sh commands: {n}");
    }
    failures.extend(report.failures);
    let dir = Scratch::new(usize::MAX);
    for (here, command) in &report.parse_checks {
        let (ok, output) = shell(command, &dir.0);
        if !ok {
            failures.push(format!("{here}: `{command}` does not parse:\n{output}"));
        }
    }
    eprintln!(
        "doc sh commands: {n_sh} sh-block lines, {n_prose} prose commands checked \
         ({} halfstep lines parse-checked), in {:.1} s",
        report.parse_checks.len(),
        start.elapsed().as_secs_f64()
    );
    assert!(
        failures.is_empty(),
        "{} documented command(s) failed the check:\n\n{}",
        failures.len(),
        failures.join("\n\n")
    );
}

/// The sh checker accepts what the conventions allow and refuses the rest (a wrong target, a
/// missing script, an unknown command), with the file and line.
#[test]
fn sh_checker_refuses_what_it_should() {
    let checker = sh::Checker::new(&root(), Path::new(env!("CARGO_BIN_EXE_halfstep")));
    let md = "```sh\ncargo bench --no-default-features --bench walk -- filter  # a comment\n\
              KXI=0 scripts/walk_findings.sh target/release/halfstep\nexport A=1\n\
              cd fuzz\ncargo +nightly fuzz run fis corpus/fis -- -dict=dict/fis.dict\n\
              halfstep sweep --param a=1 \\\n  -o x.jsonl && halfstep run 2>&1 > log\n```\n\
              ```\nuntyped\n```\nSee `cargo test --release --test doc_examples` and \
              `halfstep fis\neval`, not `halfstep:`.\n";
    let (lines, errors) = sh::sh_lines_of(md, "x.md");
    assert_eq!(
        errors,
        vec!["x.md:10: a fence without a language (mark it sh, console, text, …)"]
    );
    assert_eq!(lines.len(), 6, "{lines:?}");
    assert_eq!(
        (lines[5].line, lines[5].text.as_str()),
        (
            7,
            "halfstep sweep --param a=1    -o x.jsonl && halfstep run 2>&1 > log"
        )
    );
    let spans = sh::prose_spans(md, "x.md");
    let texts: Vec<_> = spans.iter().map(|s| (s.line, s.text.as_str())).collect();
    assert_eq!(
        texts,
        vec![
            (13, "cargo test --release --test doc_examples"),
            (13, "halfstep fis eval")
        ]
    );
    assert_eq!(
        sh::commands_of("A=\"x y\" b 'c d' e\\ f # g; h").unwrap(),
        vec![vec!["A=x y", "b", "c d", "e f"]]
    );
    let mut all = lines.clone();
    all.extend(spans);
    let report = checker.check_all(&all);
    assert!(report.failures.is_empty(), "{:?}", report.failures);
    assert_eq!(
        report
            .parse_checks
            .iter()
            .map(|c| c.1.as_str())
            .collect::<Vec<_>>(),
        vec![
            "halfstep 'sweep' '--param' 'a=1' '-o' 'x.jsonl' --help",
            "halfstep 'run' --help"
        ]
    );
    for bad in [
        "cargo bench --bench nope",
        "cargo bench --no-default-features --bench render",
        "cargo test --test nope",
        "cargo run --example nope",
        "cargo test --relase",
        "cargo +nightly fuzz run nope",
        "cargo fuzz run",
        "scripts/nope.sh",
        "python3 examples/ray_sweep.py --no-such-flag",
        "python3 scripts/design_gait.py scenarios/nope.toml",
        "examples/heatmap.py",
        "make all",
        "cd nowhere",
        "halfstep $(echo run)",
    ] {
        let l = sh::ShLine {
            file: "y.md".into(),
            line: 3,
            block: 1,
            text: bad.into(),
            prose: false,
        };
        let r = checker.check_all(&[l]);
        assert!(
            r.failures.len() == 1 && r.failures[0].starts_with("y.md:3: "),
            "{bad}: {:?}",
            r.failures
        );
    }
    for (bad, prose) in [("halfstep nope", true), ("halfstep run --nope", true)] {
        let l = sh::ShLine {
            file: "y.md".into(),
            line: 3,
            block: 0,
            text: bad.into(),
            prose,
        };
        assert_eq!(checker.check_all(&[l]).failures.len(), 1, "{bad}");
    }
}

/// A path with its numeric segments (array indices, joint numbers) written `N`.
fn pattern(path: &str) -> String {
    path.split('.')
        .map(|s| {
            if s.chars().all(|c| c.is_ascii_digit()) {
                "N"
            } else {
                s
            }
        })
        .collect::<Vec<_>>()
        .join(".")
}

/// The paths of the scenario reference table on docs/guide/formats.md (its first column).
fn reference_paths() -> BTreeSet<String> {
    let page = std::fs::read_to_string(root().join("docs/guide/formats.md")).unwrap();
    let section = page
        .split("\n## ")
        .find(|s| s.starts_with("Scenario files"))
        .expect("a \"Scenario files\" section");
    section
        .lines()
        .filter_map(|l| l.strip_prefix("| `"))
        .filter_map(|l| l.split('`').next())
        .map(str::to_string)
        .collect()
}

#[test]
fn scenario_reference_matches_the_scenario_types() {
    let mut scenarios = vec![
        Scenario::paper(),
        Scenario::paper_fuzzy(),
        Scenario::load(&root().join("scenarios/walk-pid.toml")).unwrap(),
    ];
    // The optional parts the shipped files leave out: a body file, sensor noise, the walk table.
    let mut full = Scenario::paper();
    full.body.file = Some("body.toml".into());
    full.sensing.zmp_noise_mm = 1.0;
    full.sensing.noise_seed = 7;
    full.walk.friction = 0.7;
    full.control.fuzzy.k_fuzzy.joints = vec![7];
    full.model = Some(halfstep::scenario::ModelSource {
        urdf: "package://talos_data/robots/talos_reduced_box.urdf".into(),
        map: "talos.toml".into(),
        support: halfstep::scenario::Side::Left,
        package_path: vec!["robots".into()],
        srdf: Some("package://talos_data/srdf/talos.srdf".into()),
        posture: Some("half_sitting".into()),
        lock: vec!["head_1_joint".into()],
    });
    scenarios.push(full);
    let mut leaves = BTreeSet::new();
    for s in &scenarios {
        for p in s.leaf_paths() {
            leaves.insert(pattern(&p));
        }
    }
    assert!(leaves.len() > 50, "too few leaves: {leaves:?}");
    // An array of numbers may be one leaf or one per element: `gait.times_s` covers both.
    let strip = |p: &str| p.strip_suffix(".N").unwrap_or(p).to_string();
    let page = reference_paths();
    let missing: Vec<_> = leaves
        .iter()
        .filter(|p| !page.contains(*p) && !page.contains(&strip(p)))
        .collect();
    assert!(
        missing.is_empty(),
        "scenario paths missing from docs/guide/formats.md: {missing:?}"
    );
    // And the other way: every path on the page exists (`inline` is a whole fuzzy system).
    let known: BTreeSet<String> = leaves.iter().flat_map(|p| [p.clone(), strip(p)]).collect();
    let stale: Vec<_> = page
        .iter()
        .filter(|p| !known.contains(*p) && p.as_str() != "control.fuzzy.inline")
        .collect();
    assert!(
        stale.is_empty(),
        "docs/guide/formats.md lists paths the scenario does not have: {stale:?}"
    );
}

/// Every documented command: the console lines, the sh-block lines (with the folder their
/// block `cd`-ed to) and the prose spans, each with its context (its line, or its paragraph).
fn documented_commands() -> Vec<ci_run::Shown> {
    let mut out = Vec::new();
    for f in doc_files() {
        let text = std::fs::read_to_string(&f).unwrap();
        let name = f.strip_prefix(root()).unwrap().display().to_string();
        out.extend(commands_of_page(&text, &name));
    }
    out
}

fn commands_of_page(text: &str, name: &str) -> Vec<ci_run::Shown> {
    use ci_run::{Kind, Shown};
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    for b in blocks_of(text, name) {
        for ex in b.examples {
            out.push(Shown {
                file: name.to_string(),
                line: b.line,
                kind: if b.run {
                    Kind::Console
                } else {
                    Kind::ConsoleNoRun
                },
                context: ex.command.clone(),
                text: ex.command,
                cwd: String::new(),
                expect: ex.expect,
            });
        }
    }
    let (sh_lines, _) = sh::sh_lines_of(text, name);
    let mut cwd = (0, String::new());
    for l in sh_lines {
        if cwd.0 != l.block {
            cwd = (l.block, String::new());
        }
        let here = cwd.1.clone();
        if let Ok(cmds) = sh::commands_of(&l.text)
            && let [c] = cmds.as_slice()
            && let [cd, dir] = c.as_slice()
            && cd == "cd"
        {
            cwd.1 = Path::new(&cwd.1).join(dir).display().to_string();
        }
        out.push(Shown {
            file: name.to_string(),
            line: l.line,
            kind: Kind::Sh,
            context: l.text.clone(),
            text: l.text,
            cwd: here,
            expect: Vec::new(),
        });
    }
    for l in sh::prose_spans(text, name) {
        // Its paragraph: the lines around it up to a blank line.
        let i = l.line - 1;
        let start = (0..=i)
            .rev()
            .find(|&k| lines[k].trim().is_empty())
            .map_or(0, |k| k + 1);
        let end = (i..lines.len())
            .find(|&k| lines[k].trim().is_empty())
            .unwrap_or(lines.len());
        out.push(Shown {
            file: name.to_string(),
            line: l.line,
            kind: Kind::Prose,
            context: lines[start..end].join("\n"),
            text: l.text,
            cwd: String::new(),
            expect: Vec::new(),
        });
    }
    out
}

/// Every command the README and the guide show has its place in CI, and `.ci/run` runs the
/// doc-run step: nothing shown is left out silently.
#[test]
fn every_documented_command_runs_in_ci() {
    let checker = sh::Checker::new(&root(), Path::new(env!("CARGO_BIN_EXE_halfstep")));
    let ctx = ci_run::Ctx::new(&root(), &checker);
    let shown = documented_commands();
    let plans = ci_run::plan_all(&shown, &ctx);
    let mut failures = ci_run::plan_failures(&shown, &plans);
    let ci = std::fs::read_to_string(root().join(".ci/run")).unwrap();
    if !ci.lines().any(|l| {
        !l.trim_start().starts_with('#')
            && l.contains("cargo test --release --test doc_examples")
            && l.contains("--ignored")
    }) {
        failures.push(
            ".ci/run does not run the doc-run step (`cargo test --release --test doc_examples \
             -- --ignored`)"
                .into(),
        );
    }
    let runs = ci_run::distinct_runs(&shown, &plans);
    let mut count = std::collections::BTreeMap::new();
    for p in plans.iter().flatten() {
        let k = match p {
            ci_run::Plan::DocTest => "run by this test (console)",
            ci_run::Plan::Run(_) => "run by CI's doc-run step",
            ci_run::Plan::CiStep(_) => "a step of CI",
            ci_run::Plan::Named(_) => "a script's name (its lines run)",
            ci_run::Plan::Synopsis(_) => "a synopsis",
            ci_run::Plan::NotRun(_) => "not run in CI",
            ci_run::Plan::Setup => "cd / export",
        };
        *count.entry(k).or_insert(0) += 1;
    }
    eprintln!(
        "doc commands: {} shown: {count:?}; {} distinct runs in CI's doc-run step:",
        shown.len(),
        runs.len()
    );
    for (r, at) in &runs {
        let form = if r.form.is_empty() {
            "as written".to_string()
        } else {
            r.form.join("; ")
        };
        eprintln!("  {}  [{form}]  ({})", r.command, at.join(", "));
    }
    for (s, p) in shown.iter().zip(&plans) {
        if let Ok(ci_run::Plan::NotRun(why)) = p {
            eprintln!("  not run in CI: {}: `{}`: {why}", s.here(), s.text.trim());
        }
    }
    // The issue's long commands are all among the runs (an extraction that loses them fails).
    for kind in [
        "cargo bench -- --test",
        "cargo bench --no-default-features --bench walk -- --test",
        "scripts/bench_workbench_frames.sh",
        "--address auto",
        "fuzz run",
        "fuzz cmin",
        "fuzz tmin",
        "cargo run --release",
        "scripts/walk_findings.sh",
    ] {
        if !runs.iter().any(|(r, _)| r.command.contains(kind)) {
            failures.push(format!("no documented command with `{kind}` runs in CI"));
        }
    }
    assert!(runs.len() >= 25, "only {} distinct runs", runs.len());
    assert!(
        failures.is_empty(),
        "{} documented command(s) without their place in CI:\n\n{}",
        failures.len(),
        failures.join("\n\n")
    );
}

/// CI's doc-run step (`.ci/run`): every documented command that is not a `console` example
/// runs here in its CI form (tests/doc_examples/ci_run.rs), and what it prints is checked.
#[test]
#[ignore = "CI's doc-run step (.ci/run): runs the long documented commands in their CI form \
            (minutes; needs Xvfb, lavapipe, Python with halfstep, Ray, Optuna, Pinocchio, \
            matplotlib, and for the fuzz lines nightly + cargo-fuzz)"]
fn documented_commands_run_in_their_ci_form() {
    let start = Instant::now();
    let bin = Path::new(env!("CARGO_BIN_EXE_halfstep"));
    let checker = sh::Checker::new(&root(), bin);
    let ctx = ci_run::Ctx::new(&root(), &checker);
    let shown = documented_commands();
    let plans = ci_run::plan_all(&shown, &ctx);
    let mut failures = ci_run::plan_failures(&shown, &plans);
    let runs = ci_run::distinct_runs(&shown, &plans);
    let only = std::env::var("HALFSTEP_DOC_RUN_ONLY").ok();
    let fuzz_ok = ci_run::fuzz_toolchain();
    let (mut ran, mut skipped) = (0, Vec::new());
    for (k, (r, at)) in runs.iter().enumerate() {
        if only
            .as_ref()
            .is_some_and(|o| !o.split('|').any(|o| r.command.contains(o)))
        {
            continue;
        }
        if r.fuzz && !fuzz_ok {
            // As fuzz/ci.sh: without nightly Rust the libFuzzer targets cannot build.
            eprintln!(
                "doc run: SKIPPED (no nightly toolchain or cargo-fuzz, as fuzz/ci.sh): `{}` ({})",
                r.command,
                at.join(", ")
            );
            skipped.push(r.command.clone());
            continue;
        }
        let t0 = Instant::now();
        let result = ci_run::run_one(r, &root(), bin, k);
        let secs = t0.elapsed().as_secs_f64();
        ran += 1;
        match result {
            Ok(_) => eprintln!(
                "doc run: ok in {secs:.1} s: `{}` ({})",
                r.command,
                at.join(", ")
            ),
            Err(why) => {
                eprintln!(
                    "doc run: FAILED in {secs:.1} s: `{}` ({})",
                    r.command,
                    at.join(", ")
                );
                failures.push(format!("{}: `{}`: {why}", at.join(", "), r.command));
            }
        }
    }
    eprintln!(
        "doc run: {ran} of {} distinct runs in {:.0} s ({} skipped{})",
        runs.len(),
        start.elapsed().as_secs_f64(),
        skipped.len(),
        only.map_or(String::new(), |o| format!(", only those with {o:?}"))
    );
    assert!(
        failures.is_empty(),
        "{} documented command(s) failed in their CI form:\n\n{}",
        failures.len(),
        failures.join("\n\n")
    );
}

/// The CI forms are those the conventions describe, and a command no rule knows, a changed
/// target or a "not run" without its word in the docs fails.
#[test]
fn ci_forms_follow_the_conventions() {
    let checker = sh::Checker::new(&root(), Path::new(env!("CARGO_BIN_EXE_halfstep")));
    let ctx = ci_run::Ctx::new(&root(), &checker);
    let md = "```sh\ncargo bench                # all\ncargo bench --bench walk -- walk\n\
              cargo run --release\nscripts/bench_workbench_frames.sh 200 drag\n\
              python examples/ray_sweep.py --param a=1:2:2 -o f.jsonl --address auto\n\
              cd fuzz\ncargo +nightly fuzz run fis -- -dict=dict/fis.dict -max_total_time=600\n\
              cargo +nightly fuzz run fis corpus/fis\ncargo +nightly fuzz cmin fis\n\
              cargo +nightly fuzz tmin fis artifacts/fis/crash-…\n```\n\n\
              ```console,no-run\n$ halfstep\n$ halfstep sweep --param a=1 -o g.jsonl\n```\n\n\
              Run `cargo test --release --test walk`, `cargo bench --bench NAME`,\n\
              `halfstep run --csv` and `scripts/check_pinocchio.py`, not\n\
              `scripts/bench_vs_pinocchio.sh` (not run in CI).\n\n\
              `scripts/bench_vs_pinocchio.sh` is fast.\n";
    let shown = commands_of_page(md, "x.md");
    let plans = ci_run::plan_all(&shown, &ctx);
    let got: Vec<(usize, String)> = shown
        .iter()
        .zip(&plans)
        .map(|(s, p)| {
            let p = match p {
                Ok(ci_run::Plan::Run(r)) => format!("run {:?}: {}", r.dir, r.command),
                Ok(ci_run::Plan::CiStep(l)) => format!("ci {}", l.split(": ").next().unwrap()),
                Ok(other) => format!("{other:?}"),
                Err(e) => format!("Err {e}"),
            };
            (s.line, p)
        })
        .collect();
    let xvfb = ci_run::XVFB;
    let canary = format!("artifacts/fis/{}", ci_run::PLANTED);
    let want = [
        (14, format!("run Scratch: {xvfb} halfstep")),
        (
            14,
            "run Scratch: halfstep sweep --param a=1 -o g.jsonl".into(),
        ),
        (2, "run Root: cargo bench -- --test".into()),
        (
            3,
            "run Root: cargo bench --bench walk -- walk --test".into(),
        ),
        (4, format!("run Root: {xvfb} cargo run --release")),
        (
            5,
            "run Root: scripts/bench_workbench_frames.sh 200 drag".into(),
        ),
        (
            6,
            "run Scratch: python examples/ray_sweep.py --param a=1:2:2 -o f.jsonl --address auto"
                .into(),
        ),
        (7, "Setup".into()),
        (
            8,
            "run Fuzz: cargo +nightly fuzz run fis -- -dict=dict/fis.dict -max_total_time=10"
                .into(),
        ),
        (
            9,
            "run Fuzz: cargo +nightly fuzz run fis corpus/fis -- -max_total_time=10".into(),
        ),
        (10, "run Fuzz: cargo +nightly fuzz cmin fis".into()),
        (
            11,
            format!("run Fuzz: cargo +nightly fuzz tmin fis {canary}"),
        ),
        (19, "ci .ci/run:".into()),
        (19, "Synopsis(\"a synopsis: it has placeholders\")".into()),
        (
            20,
            "Synopsis(\"a prose `halfstep` span is a synopsis, checked against `--help`\")".into(),
        ),
        (20, "run Scratch: scripts/check_pinocchio.py".into()),
        (21, format!("NotRun({:?})", ci_run::NOT_RUN[0].1)),
        (23, format!("NotRun({:?})", ci_run::NOT_RUN[0].1)),
    ];
    let got_ci: Vec<(usize, String)> = got
        .iter()
        .map(|(l, p)| {
            (
                *l,
                if p.starts_with("ci ") {
                    "ci .ci/run:".into()
                } else {
                    p.clone()
                },
            )
        })
        .collect();
    assert_eq!(got_ci, want.to_vec());
    let fails = ci_run::plan_failures(&shown, &plans);
    // The second mention of bench_vs_pinocchio.sh does not say "not run in CI".
    assert_eq!(fails.len(), 1, "{fails:?}");
    assert!(fails[0].starts_with("x.md:23: "), "{fails:?}");
    // The checks: every bench of `cargo bench`, the Ray sweep's lines, the planted crash.
    let Ok(ci_run::Plan::Run(all)) = &plans[2] else {
        panic!("{:?}", plans[2])
    };
    for b in ["walk", "dynamics", "render", "workbench", "sweep"] {
        assert!(
            all.checks
                .contains(&ci_run::Check::Prints(format!("Running benches/{b}.rs"))),
            "{:?}",
            all.checks
        );
    }
    let Ok(ci_run::Plan::Run(ray)) = &plans[6] else {
        panic!()
    };
    assert!(ray.ray);
    assert!(ray.checks.contains(&ci_run::Check::SameLines {
        cli: "halfstep sweep '--param' 'a=1:2:2' -o f.jsonl.halfstep-sweep.jsonl".into(),
        ours: "f.jsonl".into(),
        theirs: "f.jsonl.halfstep-sweep.jsonl".into(),
    }));
    let tmp = std::env::temp_dir().join(format!("halfstep-ci-forms-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    std::fs::write(tmp.join("f.jsonl"), "{\"index\":1}\n{\"index\":0}\n").unwrap();
    std::fs::write(
        tmp.join("f.jsonl.halfstep-sweep.jsonl"),
        "{\"index\":0}\n{\"index\":1}\n",
    )
    .unwrap();
    assert_eq!(ci_run::verdict(ray, true, "", &tmp), None);
    std::fs::write(
        tmp.join("f.jsonl.halfstep-sweep.jsonl"),
        "{\"index\":0}\n{\"index\":2}\n",
    )
    .unwrap();
    assert!(ci_run::verdict(ray, true, "", &tmp).is_some());
    std::fs::remove_dir_all(&tmp).unwrap();
    let Ok(ci_run::Plan::Run(tmin)) = &plans[11] else {
        panic!()
    };
    // A cargo line with feature flags builds beside the GUI build, not over it.
    let core = plans_run(
        "```sh\ncargo test --release --no-default-features\n```\n",
        &ctx,
    );
    assert!(core.keep_bin && core.dir == ci_run::Dir::Root, "{core:?}");
    assert!(!all.keep_bin);
    assert!(
        tmin.plant.is_some()
            && tmin
                .env
                .contains(&("HALFSTEP_FUZZ_CANARY".into(), "1".into()))
    );
    // A command no rule knows, a placeholder in a block, fuzz outside fuzz/: failures.
    for bad in [
        "make all",
        "cargo bench --bench NAME",
        "cargo +nightly fuzz run fis",
        "cargo doc",
        "cargo install nothing-ci-installs",
    ] {
        let md = format!("```sh\n{bad}\n```\n");
        let shown = commands_of_page(&md, "y.md");
        let plans = ci_run::plan_all(&shown, &ctx);
        assert_eq!(
            ci_run::plan_failures(&shown, &plans).len(),
            1,
            "{bad}: {plans:?}"
        );
    }
    // The checks fail on output that does not show what they ask.
    let dir = std::env::temp_dir();
    assert!(ci_run::verdict(all, true, "Running benches/walk.rs", &dir).is_some());
    assert!(ci_run::verdict(all, false, "", &dir).is_some());
    let Ok(ci_run::Plan::Run(wb)) = &plans_of("```sh\ncargo run --release\n```\n", &ctx)[0] else {
        panic!()
    };
    assert!(ci_run::verdict(wb, true, "halfstep: 40 frames, median 9 ms", &dir).is_none());
    assert!(ci_run::verdict(wb, true, "no display", &dir).is_some());
    assert!(ci_run::verdict(tmin, true, "", &dir).is_some());
    assert!(
        ci_run::verdict(
            &plans_run(
                "```console,no-run\n$ halfstep sweep -o nowhere-written.jsonl\n```\n",
                &ctx
            ),
            true,
            "",
            &dir
        )
        .is_some()
    );
}

fn plans_of(md: &str, ctx: &ci_run::Ctx) -> Vec<Result<ci_run::Plan, String>> {
    ci_run::plan_all(&commands_of_page(md, "z.md"), ctx)
}

fn plans_run(md: &str, ctx: &ci_run::Ctx) -> ci_run::Run {
    match plans_of(md, ctx).remove(0) {
        Ok(ci_run::Plan::Run(r)) => r,
        other => panic!("{other:?}"),
    }
}
