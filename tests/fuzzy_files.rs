//! End-to-end tests of reading fuzzy files as other tools write them (issue 14): MATLAB's
//! `.fis` with decimal indices and Octave's extensions, fuzzylite's `.fll` with its terms,
//! activation methods, rule blocks, defaults and Tsukamoto outputs, and the one-line errors
//! for bad files. The systems are written here (no file of another collection is copied);
//! the peer suite against fuzzylite's and Octave's own files is `scripts/peer_fuzzy.py`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn tmp(name: &str, text: &str) -> PathBuf {
    let d = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("halfstep-fuzzy-files-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let p = d.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn run(args: &[&str], stdin: &str) -> Output {
    use std::io::Write;
    let mut c = Command::new(env!("CARGO_BIN_EXE_halfstep"))
        .args(args)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("run halfstep");
    c.stdin.take().unwrap().write_all(stdin.as_bytes()).unwrap();
    c.wait_with_output().unwrap()
}

/// `fis batch` rows for `stdin`.
fn batch(file: &Path, extra: &[&str], stdin: &str) -> Vec<Vec<f64>> {
    let f = file.to_str().unwrap();
    let mut args = vec!["fis", "batch", f];
    args.extend_from_slice(extra);
    let o = run(&args, stdin);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout)
        .lines()
        .map(|l| l.split_whitespace().map(|t| t.parse().unwrap()).collect())
        .collect()
}

/// The one line a failing command prints, after checking exit status 2.
fn error_line(file: &Path) -> String {
    let o = run(&["fis", "eval", file.to_str().unwrap(), "0.5"], "");
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(e.trim().lines().count(), 1, "{e}");
    assert!(e.starts_with("halfstep: "), "{e}");
    e
}

fn einstein(a: f64, b: f64) -> f64 {
    a * b / (2.0 - (a + b - a * b))
}

const SUGENO_FIS: &str = "% written by hand, as MATLAB's old writefis and Octave's toolkit space it
[System]
Name='t'
Type='sugeno'
Version=2.0
NumInputs=2
NumOutputs=1
NumRules=2
AndMethod='einstein_product'
OrMethod='max'
ImpMethod='prod'
AggMethod='sum'
DefuzzMethod='wtaver'

[Input1]
Name='x'
Range=[0 1]
NumMFs=2
MF1 = 'lo' : 'trimf' , [0 0 1]
MF2='hi':'trimf',[0 1 1]

[Input2]
Name='y'
Range=[0 1]
NumMFs=2
MF1='lo':'zmf',[0 1]
MF2='hi':'smf',[0 1]

[Output1]
Name='z'
Range=[0 10]
NumMFs=2
MF1='zero':'constant',[0]
MF2='ten':'constant',[10]

[Rules]
1.000 1.000 , 1.000 (1.000) : 1
2.000 2.20, 2.000 (0.500) : 1
";

#[test]
fn fis_with_decimal_indices_spacing_octave_norms_and_hedges() {
    let f = tmp("sugeno.fis", SUGENO_FIS);
    let (x, y) = (0.3, 0.4);
    // smf/zmf [0 1] at 0.4: 2 * 0.4^2 and 1 - 2 * 0.4^2; `2.20` is hi with Octave's hedge 2.
    let s = 2.0 * y * y;
    let w1 = einstein(1.0 - x, 1.0 - s);
    let w2 = 0.5 * einstein(x, s * s);
    let want = 10.0 * w2 / (w1 + w2);
    let got = batch(&f, &[], &format!("{x} {y}\n"));
    assert!((got[0][0] - want).abs() < 1e-12, "{got:?} vs {want}");
    // Written back as MATLAB writes it, with Octave's hedge kept as `2.20`.
    let out = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("halfstep-ff-{}.fis", std::process::id()));
    let o = run(
        &["fis", "convert", f.to_str().unwrap(), out.to_str().unwrap()],
        "",
    );
    assert!(o.status.success());
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("2 2.20, 2 (0.5) : 1"), "{text}");
    assert!(text.contains("AndMethod='einstein_product'"), "{text}");
    assert_eq!(batch(&out, &[], &format!("{x} {y}\n")), got);
}

const FLL: &str = "Engine: handmade
InputVariable: xin
  enabled: true
  range: 0.000 1.000
  lock-range: true
  term: lo Ramp 1.000 0.000
  term: hi Ramp 0.000 1.000
OutputVariable: ts
  enabled: true
  range: 0.000 10.000
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: nan
  lock-previous: false
  term: a Constant 0.000
  term: b Function 10 * xin
OutputVariable: tsu
  enabled: true
  range: 0.000 1.000
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage Tsukamoto
  default: nan
  lock-previous: false
  term: up Ramp 0.000 1.000
  term: down Ramp 1.000 0.000
OutputVariable: m
  enabled: true
  range: 0.000 1.000
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 1000
  default: nan
  lock-previous: false
  term: L Rectangle 0.000 0.500
  term: R Rectangle 0.500 1.000
OutputVariable: d
  enabled: true
  range: 0.000 1.000
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid
  default: 0.125
  lock-previous: false
  term: R Rectangle 0.500 1.000
OutputVariable: p
  enabled: true
  range: 0.000 1.000
  lock-range: false
  aggregation: Maximum
  defuzzifier: MeanOfMaximum
  default: nan
  lock-previous: true
  term: R Rectangle 0.500 1.000 0.500
RuleBlock: general
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if xin is lo then ts is a and tsu is up
  rule: if xin is hi then ts is b and tsu is down
  rule: if xin is very hi then d is R and p is R
RuleBlock: highest
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: Highest 1
  rule: if xin is lo then m is L
  rule: if xin is hi then m is R
";

#[test]
fn fll_terms_functions_blocks_activation_defaults_and_tsukamoto() {
    let f = tmp("handmade.fll", FLL);
    let rows = batch(&f, &[], "0.3\n1.7\n0\n");
    let x = 0.3;
    // Takagi-Sugeno with a Function of the input: (0.7 * 0 + 0.3 * 10 x) / 1.
    assert!((rows[0][0] - 10.0 * x * x).abs() < 1e-12, "{rows:?}");
    // Tsukamoto: both rules give z = 1 - x.
    assert!((rows[0][1] - (1.0 - x)).abs() < 1e-12, "{rows:?}");
    // Highest 1: only `lo` (0.7) fires, the centroid of [0, 0.5] on the midpoints.
    assert!((rows[0][2] - 0.25).abs() < 1e-9, "{rows:?}");
    // `very hi` = 0.09: d is R clipped (centroid 0.75); p's MOM of a half-height set.
    assert!((rows[0][3] - 0.75).abs() < 1e-9, "{rows:?}");
    assert!((rows[0][4] - 0.75).abs() < 1e-3, "{rows:?}");
    // lock-range clamps 1.7 to 1.
    assert!((rows[1][0] - 10.0).abs() < 1e-12, "{rows:?}");
    // At 0, `hi` is 0: d falls back to its default, p keeps its previous value, and the
    // Takagi-Sugeno output is 0 (only `a` fires).
    assert_eq!(rows[2][0], 0.0);
    assert_eq!(rows[2][3], 0.125);
    assert_eq!(rows[2][4], rows[1][4]);
}

#[test]
fn no_rule_fired_follows_the_dialect() {
    let text = "Engine: one\nInputVariable: xin\n  range: 0 1\n  term: lo Ramp 1 0\n  \
        term: hi Ramp 0 1\nOutputVariable: d\n  range: 0 1\n  aggregation: Maximum\n  \
        defuzzifier: Centroid 100\n  default: nan\n  term: R Triangle 0.5 0.75 1\n\
        RuleBlock:\n  rule: if xin is hi then d is R\n";
    let f = tmp("nan.fll", text);
    // fuzzylite: `default: nan` is NaN; MATLAB's rule: the range midpoint.
    assert!(batch(&f, &[], "0\n")[0][0].is_nan());
    assert_eq!(batch(&f, &["--dialect", "matlab"], "0\n")[0][0], 0.5);
    // Where a rule fires the two agree to the grids' difference (MATLAB's 100 points from
    // `Centroid 100` include both ends, so they are not symmetric about 0.75).
    let (a, b) = (
        batch(&f, &[], "0.5\n")[0][0],
        batch(&f, &["--dialect", "matlab"], "0.5\n")[0][0],
    );
    assert!(
        (a - 0.75).abs() < 1e-9 && (b - 0.75).abs() < 1e-3,
        "{a} {b}"
    );
}

#[test]
fn bad_files_name_the_file_line_and_problem() {
    // Truncated: the file ends inside the first output's definition.
    let cut = FLL
        .find("  defuzzifier: WeightedAverage TakagiSugeno")
        .unwrap();
    let f = tmp("truncated.fll", &FLL[..cut]);
    let e = error_line(&f);
    assert!(
        e.contains("truncated.fll:") && e.contains("defuzzifier"),
        "{e}"
    );
    // An MF with the wrong number of parameters.
    let f = tmp(
        "params.fll",
        &FLL.replace("lo Ramp 1.000 0.000", "lo Ramp 1.000"),
    );
    let e = error_line(&f);
    assert!(e.contains("params.fll:6:") && e.contains("takes 2"), "{e}");
    let f = tmp("params.fis", &SUGENO_FIS.replace("[0 0 1]", "[0 1]"));
    let e = error_line(&f);
    assert!(e.contains("params.fis:19:") && e.contains("takes 3"), "{e}");
    // A rule naming a set or a variable that does not exist.
    let f = tmp("set.fll", &FLL.replace("then m is R", "then m is Q"));
    let e = error_line(&f);
    assert!(e.contains("set.fll:72:") && e.contains("'Q'"), "{e}");
    let f = tmp(
        "var.fll",
        &FLL.replace("if xin is lo then m", "if yin is lo then m"),
    );
    let e = error_line(&f);
    assert!(e.contains("var.fll:71:") && e.contains("'yin'"), "{e}");
    let f = tmp(
        "set.fis",
        &SUGENO_FIS.replace("2.000 2.20, 2.000", "2 2, 3"),
    );
    let e = error_line(&f);
    assert!(e.contains("set.fis:38:") && e.contains("MF 3"), "{e}");
    // A feature left out is named with its line.
    let f = tmp(
        "paren.fll",
        &FLL.replace("if xin is lo then m", "if (xin is lo) then m"),
    );
    let e = error_line(&f);
    assert!(
        e.contains("paren.fll:71:") && e.contains("not supported"),
        "{e}"
    );
}

#[test]
fn chained_rules_read_the_degrees_of_earlier_conclusions() {
    let text = "Engine: chain\nInputVariable: x\n  range: 0 1\n  term: lo Ramp 1 0\n  \
        term: hi Ramp 0 1\nOutputVariable: p\n  range: 0 1\n  aggregation: Maximum\n  \
        defuzzifier: Centroid 100\n  default: nan\n  term: L Rectangle 0 0.5\n  \
        term: R Rectangle 0.5 1\nOutputVariable: q\n  range: 0 1\n  aggregation: Maximum\n  \
        defuzzifier: Centroid 100\n  default: nan\n  term: L Rectangle 0 0.5\n  \
        term: R Rectangle 0.5 1\nRuleBlock:\n  conjunction: Minimum\n  disjunction: Maximum\n  \
        implication: Minimum\n  rule: if x is lo then p is L\n  rule: if x is hi then p is R\n  \
        rule: if p is very R then q is R\n  rule: if x is lo or x is hi then q is L\n";
    let f = tmp("chain.fll", text);
    let x = 0.3;
    let rows = batch(&f, &[], &format!("{x}\n"));
    // Two half-universe rectangles clipped at a and b: centroid (a/4 + 3b/4) / (a + b).
    let c = |a: f64, b: f64| (0.25 * a + 0.75 * b) / (a + b);
    assert!((rows[0][0] - c(1.0 - x, x)).abs() < 1e-9, "{rows:?}");
    // q: R at `very` of p's R degree (x^2), L at max(lo, hi) (x named twice).
    let want = c((1.0 - x).max(x), x * x);
    assert!((rows[0][1] - want).abs() < 1e-9, "{rows:?} vs {want}");
    // .fis cannot hold it, and says so.
    let out = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("halfstep-chain-{}.fis", std::process::id()));
    let o = run(
        &["fis", "convert", f.to_str().unwrap(), out.to_str().unwrap()],
        "",
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("not supported by .fis"));
}
