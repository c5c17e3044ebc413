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
//! Also here: the scenario reference of docs/guide/formats.md against the scenario's own types
//! (`Scenario::leaf_paths`), both ways.
//!
//! Only with the `gui` feature: the examples include `screenshot`, `figures` and `animate`.
#![cfg(feature = "gui")]

#[path = "doc_examples/sh.rs"]
mod sh;
#[path = "doc_examples/sh_words.rs"]
mod sh_words;

use halfstep::scenario::Scenario;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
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
/// stdout + stderr).
fn shell(command: &str, dir: &Path) -> (bool, String) {
    let bin = Path::new(env!("CARGO_BIN_EXE_halfstep"));
    let path = format!(
        "{}:{}",
        bin.parent().unwrap().display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let out_file = dir.join(".doc-example-output");
    let out = std::fs::File::create(&out_file).unwrap();
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(command)
        .current_dir(dir)
        .env("PATH", path)
        .stdin(Stdio::null())
        .stdout(out.try_clone().unwrap())
        .stderr(out)
        .spawn()
        .expect("run sh");
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break Some(s);
        }
        if start.elapsed() > COMMAND_TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let text = std::fs::read_to_string(&out_file).unwrap_or_default();
    let _ = std::fs::remove_file(&out_file);
    match status {
        Some(s) => (s.success(), text),
        None => (
            false,
            format!("{text}\n<timed out after {COMMAND_TIMEOUT:?}>"),
        ),
    }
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
        "scripts/design_gait.py",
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
