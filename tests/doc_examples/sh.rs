//! The shell commands of the docs outside `console` blocks (issue 22 item 3): every line of a
//! ```` ```sh ```` block and the backticked commands of the prose are checked without running
//! anything long. A `halfstep` line is parse-checked (run with `--help` appended, as a
//! `console,no-run` line); a `cargo` line names real targets (benches, tests, examples, fuzz
//! targets) with flags of a small allow-list; a script exists and passes `bash -n` or
//! `py_compile`, and the flags it is given occur in its source. A line the checker does not
//! recognise fails: a new kind of command is added here deliberately. The extraction and the
//! shell-word splitting are in `sh_words.rs`.

use std::cell::RefCell;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

pub use crate::sh_words::{ShLine, commands_of, prose_spans, sh_lines_of};

/// What checking the lines found: failures (`file:line: why`), `halfstep` lines to parse-check
/// (`(where, sh command)`, run by the caller in a scratch folder) and notes to print.
#[derive(Debug, Default)]
pub struct Report {
    pub failures: Vec<String>,
    pub parse_checks: Vec<(String, String)>,
    pub notes: Vec<String>,
    pub checked: usize,
}

/// The repository's targets and the binary's commands, read once.
pub struct Checker {
    root: PathBuf,
    bin: PathBuf,
    /// `[[bench]]` names (and benches/*.rs) with their required features.
    pub benches: BTreeMap<String, Vec<String>>,
    tests: BTreeSet<String>,
    examples: BTreeSet<String>,
    bins: BTreeSet<String>,
    /// Feature name -> the features it enables (`dep:` entries left out).
    features: BTreeMap<String, Vec<String>>,
    fuzz_targets: BTreeSet<String>,
    python3: bool,
    help: RefCell<BTreeMap<Vec<String>, String>>,
}

/// `T`, `ARGS`, `WORK/T`, `dict/T.dict`, `…`: a word with a part in capitals (or an ellipsis)
/// stands for a value in prose.
pub fn placeholder(w: &str) -> bool {
    w.contains('…')
        || w.split(['/', '.', '=', ',']).any(|p| {
            p.chars().any(|c| c.is_ascii_uppercase()) && !p.chars().any(|c| c.is_ascii_lowercase())
        })
}

/// The flag a word is, if it is one (`--x=1` -> `--x`; `-1` is a number, not a flag).
fn flag_of(w: &str) -> Option<&str> {
    let f = w.split('=').next().unwrap_or(w);
    let body = f.strip_prefix("--").or_else(|| f.strip_prefix('-'))?;
    let mut cs = body.chars();
    (cs.next()?.is_ascii_alphabetic()
        && cs.all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_'))
    .then_some(f)
}

/// Whether `flag` occurs in `text` as a whole word (`-o` in `-o, --output`, not in `-oo`).
fn mentions(text: &str, flag: &str) -> bool {
    text.match_indices(flag).any(|(i, _)| {
        let after = text[i + flag.len()..].chars().next();
        let before = text[..i].chars().next_back();
        !after.is_some_and(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
            && !before.is_some_and(|c| c.is_ascii_alphanumeric() || c == '-')
    })
}

pub fn sh_quote(w: &str) -> String {
    format!("'{}'", w.replace('\'', r"'\''"))
}

impl Checker {
    pub fn new(root: &Path, bin: &Path) -> Checker {
        let table = |p: &str| -> toml::Table {
            let text = std::fs::read_to_string(root.join(p)).unwrap();
            toml::from_str(&text).unwrap_or_else(|e| panic!("{p}: {e}"))
        };
        let stems = |dir: &str, ext: &str| -> BTreeSet<String> {
            let Ok(rd) = std::fs::read_dir(root.join(dir)) else {
                return BTreeSet::new();
            };
            rd.filter_map(|e| {
                let p = e.unwrap().path();
                if p.extension().is_some_and(|x| x == ext) {
                    Some(p.file_stem()?.to_str()?.to_string())
                } else if p.join("main.rs").is_file() {
                    Some(p.file_name()?.to_str()?.to_string())
                } else {
                    None
                }
            })
            .collect()
        };
        let cargo = table("Cargo.toml");
        let names = |key: &str| -> Vec<(String, Vec<String>)> {
            let Some(arr) = cargo.get(key).and_then(|v| v.as_array()) else {
                return Vec::new();
            };
            arr.iter()
                .map(|t| {
                    let name = t["name"].as_str().unwrap().to_string();
                    let req = t
                        .get("required-features")
                        .and_then(|r| r.as_array())
                        .map(|r| r.iter().map(|f| f.as_str().unwrap().to_string()).collect())
                        .unwrap_or_default();
                    (name, req)
                })
                .collect()
        };
        let mut benches: BTreeMap<String, Vec<String>> = stems("benches", "rs")
            .into_iter()
            .map(|n| (n, Vec::new()))
            .collect();
        benches.extend(names("bench"));
        let mut tests = stems("tests", "rs");
        tests.extend(names("test").into_iter().map(|(n, _)| n));
        let mut examples = stems("examples", "rs");
        examples.extend(names("example").into_iter().map(|(n, _)| n));
        let mut bins = stems("src/bin", "rs");
        bins.insert(cargo["package"]["name"].as_str().unwrap().to_string());
        bins.extend(names("bin").into_iter().map(|(n, _)| n));
        let features = cargo
            .get("features")
            .and_then(|f| f.as_table())
            .map(|t| {
                t.iter()
                    .map(|(k, v)| {
                        let on = v.as_array().unwrap().iter().filter_map(|x| x.as_str());
                        let on = on.filter(|x| !x.starts_with("dep:")).map(String::from);
                        (k.clone(), on.collect())
                    })
                    .collect()
            })
            .unwrap_or_default();
        let fuzz = table("fuzz/Cargo.toml");
        let fuzz_targets = fuzz["bin"]
            .as_array()
            .unwrap()
            .iter()
            .map(|b| b["name"].as_str().unwrap().to_string())
            .collect();
        let python3 = Command::new("python3")
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success());
        Checker {
            root: root.to_path_buf(),
            bin: bin.to_path_buf(),
            benches,
            tests,
            examples,
            bins,
            features,
            fuzz_targets,
            python3,
            help: RefCell::new(BTreeMap::new()),
        }
    }

    /// `halfstep WORDS --help`, cached.
    fn help_of(&self, words: &[String]) -> String {
        if let Some(h) = self.help.borrow().get(words) {
            return h.clone();
        }
        let out = Command::new(&self.bin)
            .args(words)
            .arg("--help")
            .output()
            .expect("run halfstep --help");
        let text = String::from_utf8_lossy(&out.stdout).into_owned();
        self.help.borrow_mut().insert(words.to_vec(), text.clone());
        text
    }

    /// The subcommands a `--help` text lists under `Commands:`.
    fn subcommands(help: &str) -> BTreeSet<String> {
        help.split("Commands:")
            .nth(1)
            .map(|s| s.split("\n\n").next().unwrap_or(""))
            .unwrap_or("")
            .lines()
            .filter_map(|l| l.split_whitespace().next())
            .map(String::from)
            .collect()
    }

    /// Checks every line; the working folder (`cd`) is kept within one block.
    pub fn check_all(&self, lines: &[ShLine]) -> Report {
        let mut report = Report::default();
        if !self.python3 {
            report
                .notes
                .push("python3 missing: the documented Python scripts are not compiled".into());
        }
        let mut block = None;
        let mut cwd = self.root.clone();
        for l in lines {
            let key = (l.file.clone(), l.block, l.prose);
            if block.as_ref() != Some(&key) || l.prose {
                cwd = self.root.clone();
                block = Some(key);
            }
            report.checked += 1;
            if let Err(why) = self.check_line(l, &mut cwd, &mut report.parse_checks) {
                report
                    .failures
                    .push(format!("{}:{}: `{}`: {why}", l.file, l.line, l.text.trim()));
            }
        }
        report
    }

    pub fn check_line(
        &self,
        l: &ShLine,
        cwd: &mut PathBuf,
        checks: &mut Vec<(String, String)>,
    ) -> Result<(), String> {
        let here = format!("{}:{}", l.file, l.line);
        if l.prose
            && l.text
                .split_whitespace()
                .next()
                .is_some_and(|w| w.ends_with("halfstep"))
        {
            let words: Vec<String> = l.text.split_whitespace().map(String::from).collect();
            return self.prose_halfstep(&words[1..]);
        }
        for cmd in commands_of(&l.text)? {
            // `KXI=0 cmd`, `PARAMS="..." cmd`: assignments before the command.
            let n_env = cmd
                .iter()
                .take_while(|w| w.split_once('=').is_some_and(|(k, _)| is_name(k)))
                .count();
            let (env, words) = cmd.split_at(n_env);
            let Some(first) = words.first() else { continue };
            let args = &words[1..];
            match first.as_str() {
                "export" if args.iter().all(|a| is_name(a.split('=').next().unwrap())) => {}
                "cd" => *cwd = self.cd(cwd, args)?,
                "pip" | "pip3" if args.first().is_some_and(|a| a == "install") => {}
                "mdbook" if args.first().is_some_and(|a| a == "build") => {
                    let dir = args.get(1).map_or(".", String::as_str);
                    if !cwd.join(dir).join("book.toml").is_file() {
                        return Err(format!("`mdbook build {dir}`: no book.toml there"));
                    }
                }
                // `pytest PATH…`, `sbatch [FLAGS] SCRIPT`: the paths exist.
                "pytest" | "sbatch" => {
                    let paths: Vec<_> = args.iter().filter(|a| !a.starts_with('-')).collect();
                    if paths.is_empty() {
                        return Err(format!("`{first}` without a path is not checked"));
                    }
                    for p in paths
                        .iter()
                        .take(if first == "sbatch" { 1 } else { usize::MAX })
                    {
                        if !cwd.join(p).exists() {
                            return Err(format!("`{p}` does not exist"));
                        }
                    }
                }
                "cargo" => self.cargo(args, l.prose, cwd, env, &here, checks)?,
                "halfstep" | "target/release/halfstep" => {
                    self.repo_paths(args, l.prose)?;
                    checks.push((here.clone(), self.parse_check(env, args)));
                }
                "python" | "python3" => {
                    let Some(script) = args.first().filter(|a| !a.starts_with('-')) else {
                        return Err("python without a script is not known to the checker".into());
                    };
                    self.script(cwd, script, &args[1..], false, l.prose)?;
                }
                "bash" | "sh" if args.first().is_some_and(|a| a.ends_with(".sh")) => {
                    self.script(cwd, &args[0], &args[1..], false, l.prose)?;
                }
                s if s.contains('/') && (s.ends_with(".sh") || s.ends_with(".py")) => {
                    self.script(cwd, s, args, !l.prose, l.prose)?;
                }
                other => {
                    return Err(format!(
                        "`{other}`: a command the checker does not know \
                         (add it to tests/doc_examples/sh.rs, or mark the block `text`)"
                    ));
                }
            }
        }
        Ok(())
    }

    fn cd(&self, cwd: &Path, args: &[String]) -> Result<PathBuf, String> {
        let [dir] = args else {
            return Err("`cd` takes one folder here".into());
        };
        let to = cwd.join(dir);
        if dir.starts_with('/') || !to.is_dir() {
            return Err(format!("`cd {dir}`: no such folder in the repository"));
        }
        Ok(to)
    }

    /// `sh` text that parse-checks `halfstep ARGS` (the `console,no-run` way: `--help` appended).
    fn parse_check(&self, env: &[String], args: &[String]) -> String {
        let mut w: Vec<String> = env.to_vec();
        w.push("halfstep".into());
        w.extend(args.iter().map(|a| sh_quote(a)));
        w.push("--help".into());
        w.join(" ")
    }

    /// `scenarios/…` and `assets/…` arguments name files that exist.
    fn repo_paths(&self, args: &[String], prose: bool) -> Result<(), String> {
        for a in args {
            let p = a.split_once('=').map_or(a.as_str(), |(_, v)| v);
            if (p.starts_with("scenarios/") || p.starts_with("assets/"))
                && !(prose && placeholder(p))
                && !self.root.join(p).exists()
            {
                return Err(format!("`{p}` does not exist"));
            }
        }
        Ok(())
    }

    /// A `halfstep` span of the prose: a real subcommand (and sub-subcommand), and every flag
    /// in its `--help`. Not run: prose spans are synopses (`[--json]`, `A,B,…`, `FILE`).
    fn prose_halfstep(&self, words: &[String]) -> Result<(), String> {
        let mut path: Vec<String> = Vec::new();
        let mut help = self.help_of(&path);
        for w in words {
            let subs = Self::subcommands(&help);
            if subs.is_empty() || w.starts_with('-') || w.starts_with('[') || placeholder(w) {
                break;
            }
            if !subs.contains(w) {
                return Err(format!("`{w}` is not a subcommand of `{}`", spelled(&path)));
            }
            path.push(w.clone());
            help = self.help_of(&path);
        }
        for w in words {
            for piece in w.split(['|', '[', ']', '(', ')', '\\', '…', ',']) {
                if let Some(f) = flag_of(piece)
                    && !mentions(&help, f)
                {
                    return Err(format!("`{} --help` has no `{f}`", spelled(&path)));
                }
            }
        }
        Ok(())
    }

    pub fn enabled_features(&self, default: bool, all: bool, named: &[String]) -> BTreeSet<String> {
        let mut on = BTreeSet::new();
        let mut todo: Vec<String> = named.to_vec();
        if default {
            todo.push("default".into());
        }
        if all {
            todo.extend(self.features.keys().cloned());
        }
        while let Some(f) = todo.pop() {
            if on.insert(f.clone()) {
                todo.extend(self.features.get(&f).cloned().unwrap_or_default());
            }
        }
        on
    }

    /// `cargo [+TOOLCHAIN] SUBCOMMAND …`.
    fn cargo(
        &self,
        args: &[String],
        prose: bool,
        cwd: &Path,
        env: &[String],
        here: &str,
        checks: &mut Vec<(String, String)>,
    ) -> Result<(), String> {
        let args = match args.first() {
            Some(t) if t.starts_with('+') => &args[1..],
            _ => args,
        };
        let Some(sub) = args.first() else {
            return Err("`cargo` without a subcommand".into());
        };
        let rest = &args[1..];
        let (before, after) = match rest.iter().position(|a| a == "--") {
            Some(i) => (&rest[..i], &rest[i + 1..]),
            None => (rest, &[][..]),
        };
        let sub = sub.as_str();
        match sub {
            // Installs a tool: nothing of this repository to check.
            "install" => return Ok(()),
            "fuzz" => return self.fuzz(before, after, prose, cwd),
            "run" | "test" | "bench" | "build" => {}
            other => return Err(format!("`cargo {other}` is not known to the checker")),
        }
        let kinds: &[&str] = match sub {
            "run" => &["--bin", "--example"],
            "build" => &["--bin", "--example", "--test", "--bench"],
            _ => &["--bin", "--example", "--test", "--bench"],
        };
        let (mut default, mut all) = (true, false);
        let mut named = Vec::new();
        let mut targets = Vec::new();
        let mut positional = Vec::new();
        let mut i = 0;
        while i < before.len() {
            let a = &before[i];
            let (flag, inline) = match a.split_once('=') {
                Some((f, v)) if f.starts_with("--") => (f, Some(v.to_string())),
                _ => (a.as_str(), None),
            };
            let mut value = || -> Result<String, String> {
                if let Some(v) = &inline {
                    return Ok(v.clone());
                }
                i += 1;
                before
                    .get(i)
                    .cloned()
                    .ok_or(format!("`{flag}` without a value"))
            };
            match flag {
                "--release" | "-r" | "--locked" | "--frozen" | "--offline" | "-q" | "--quiet"
                | "-v" | "--verbose" | "--all-targets" | "--lib" | "--bins" | "--tests"
                | "--benches" | "--examples" => {}
                "--no-run" | "--no-fail-fast" | "--doc" if sub == "test" || sub == "bench" => {}
                "--no-default-features" => default = false,
                "--all-features" => all = true,
                "--features" | "-F" => {
                    for f in value()?.split([',', ' ']).filter(|f| !f.is_empty()) {
                        if !self.features.contains_key(f) {
                            return Err(format!("no feature `{f}` in Cargo.toml"));
                        }
                        named.push(f.to_string());
                    }
                }
                "-p" | "--package" => {
                    let p = value()?;
                    if !self.bins.contains(&p) {
                        return Err(format!("no package `{p}` here"));
                    }
                }
                "-j" | "--jobs" | "--target-dir" => {
                    value()?;
                }
                f if kinds.contains(&f) => targets.push((f.to_string(), value()?)),
                f if f.starts_with('-') => {
                    return Err(format!(
                        "`cargo {sub} {f}`: a flag not on the checker's list"
                    ));
                }
                _ => positional.push(a.clone()),
            }
            i += 1;
        }
        let on = self.enabled_features(default, all, &named);
        for (kind, name) in &targets {
            if prose && placeholder(name) {
                continue;
            }
            let (known, what) = match kind.as_str() {
                "--bench" => (self.benches.contains_key(name), "[[bench]]"),
                "--test" => (self.tests.contains(name), "test in tests/"),
                "--example" => (self.examples.contains(name), "example in examples/"),
                _ => (self.bins.contains(name), "binary"),
            };
            if !known {
                return Err(format!("`{kind} {name}`: no such {what}"));
            }
            let req = self.benches.get(name).filter(|_| kind == "--bench");
            if let Some(missing) = req.and_then(|r| r.iter().find(|f| !on.contains(*f))) {
                return Err(format!("`{kind} {name}` needs the feature `{missing}`"));
            }
        }
        match sub {
            "run" if targets.iter().all(|(k, _)| k == "--bin") => {
                let mut prog = positional;
                prog.extend(after.iter().cloned());
                if prose {
                    return self.prose_halfstep(&prog);
                }
                if !prog.is_empty() {
                    self.repo_paths(&prog, prose)?;
                    checks.push((here.to_string(), self.parse_check(env, &prog)));
                }
            }
            "test" | "bench" if positional.len() > 1 => {
                return Err(format!(
                    "`cargo {sub}` takes one filter, not {positional:?}"
                ));
            }
            "build" if !positional.is_empty() => {
                return Err(format!("`cargo build` takes no {positional:?}"));
            }
            _ => {}
        }
        Ok(())
    }

    /// `cargo fuzz SUBCOMMAND [FLAGS] TARGET [CORPUS…] [-- LIBFUZZER FLAGS]`.
    fn fuzz(
        &self,
        before: &[String],
        after: &[String],
        prose: bool,
        cwd: &Path,
    ) -> Result<(), String> {
        let Some(sub) = before.first() else {
            return Err("`cargo fuzz` without a subcommand".into());
        };
        let needs_target = match sub.as_str() {
            s if prose && placeholder(s) => return Ok(()),
            "run" | "cmin" | "tmin" | "coverage" => true,
            "build" | "check" | "list" => false,
            other => return Err(format!("`cargo fuzz {other}` is not known to the checker")),
        };
        let mut target = None;
        let mut i = 1;
        while i < before.len() {
            let a = before[i].as_str();
            match a.split('=').next().unwrap() {
                "-O"
                | "--release"
                | "-a"
                | "--debug-assertions"
                | "--dev"
                | "--no-default-features"
                | "--all-features" => {}
                "--features" | "-s" | "--sanitizer" | "-j" | "--jobs" | "--fuzz-dir"
                    if !a.contains('=') =>
                {
                    i += 1;
                }
                "--features" | "-s" | "--sanitizer" | "-j" | "--jobs" | "--fuzz-dir" => {}
                f if f.starts_with('-') => {
                    return Err(format!(
                        "`cargo fuzz {sub} {f}`: a flag not on the checker's list"
                    ));
                }
                // The first word is the target; then corpus folders or an input.
                _ if target.is_none() => target = Some(a),
                _ => {}
            }
            i += 1;
        }
        match target {
            None if needs_target => return Err(format!("`cargo fuzz {sub}` without a target")),
            Some(t) if !(self.fuzz_targets.contains(t) || prose && placeholder(t)) => {
                let known: Vec<_> = self.fuzz_targets.iter().collect();
                return Err(format!(
                    "`{t}` is not a [[bin]] of fuzz/Cargo.toml ({known:?})"
                ));
            }
            _ => {}
        }
        for a in after {
            if !a.starts_with('-') {
                return Err(format!("`{a}` after `--`: libFuzzer takes `-flag=value`"));
            }
            if let Some(d) = a.strip_prefix("-dict=") {
                // Prose means the folder the fuzz commands run from.
                let found =
                    cwd.join(d).is_file() || prose && self.root.join("fuzz").join(d).is_file();
                if !(found || prose && placeholder(d)) {
                    return Err(format!("`-dict={d}`: no such file from {}", cwd.display()));
                }
            }
        }
        Ok(())
    }

    /// A script: it exists (executable when run directly), its syntax is valid, and the flags
    /// given to it occur in its source (argparse's `"--x"`, a `case` pattern, `"--x" in argv`).
    fn script(
        &self,
        cwd: &Path,
        path: &str,
        args: &[String],
        direct: bool,
        prose: bool,
    ) -> Result<(), String> {
        if prose && placeholder(path) {
            return Ok(());
        }
        let p = cwd.join(path.strip_prefix("./").unwrap_or(path));
        let Ok(src) = std::fs::read_to_string(&p) else {
            return Err(format!("`{path}`: no such script"));
        };
        #[cfg(unix)]
        if direct {
            use std::os::unix::fs::PermissionsExt;
            if std::fs::metadata(&p).unwrap().permissions().mode() & 0o111 == 0 {
                return Err(format!("`{path}` is run directly but is not executable"));
            }
        }
        if path.ends_with(".sh") {
            let out = Command::new("bash")
                .arg("-n")
                .arg(&p)
                .output()
                .expect("run bash -n");
            if !out.status.success() {
                return Err(format!("bash -n: {}", String::from_utf8_lossy(&out.stderr)));
            }
        } else if self.python3 {
            self.py_compile(&p)?;
        }
        for a in args {
            if let Some(f) = flag_of(a)
                && !mentions(&src, f)
            {
                return Err(format!("`{f}` does not occur in {path}"));
            }
        }
        self.repo_paths(args, prose)
    }

    /// `python3 -m py_compile`, with the byte code written to a temporary file.
    fn py_compile(&self, p: &Path) -> Result<(), String> {
        static N: AtomicUsize = AtomicUsize::new(0);
        let n = N.fetch_add(1, Ordering::Relaxed);
        let cfile =
            std::env::temp_dir().join(format!("halfstep-doc-{}-{n}.pyc", std::process::id()));
        let out = Command::new("python3")
            .args(["-c", "import py_compile, sys; py_compile.compile(sys.argv[1], cfile=sys.argv[2], doraise=True)"])
            .arg(p)
            .arg(&cfile)
            .output()
            .expect("run python3");
        let _ = std::fs::remove_file(&cfile);
        if out.status.success() {
            Ok(())
        } else {
            Err(format!(
                "py_compile: {}",
                String::from_utf8_lossy(&out.stderr)
            ))
        }
    }
}

/// `halfstep fis eval` from `["fis", "eval"]`.
fn spelled(path: &[String]) -> String {
    std::iter::once("halfstep")
        .chain(path.iter().map(String::as_str))
        .collect::<Vec<_>>()
        .join(" ")
}

pub fn is_name(k: &str) -> bool {
    !k.is_empty()
        && !k.starts_with(|c: char| c.is_ascii_digit())
        && k.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}
