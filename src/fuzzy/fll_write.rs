//! The `.fll` writer (the reader is `fll.rs`). A MATLAB-dialect system is written so that
//! fuzzylite evaluates it as closely as it can (inputs `lock-range: true`, `default:` the
//! output midpoint, the resolution after the defuzzifier); a fuzzylite-dialect one is written
//! with its own options.

use super::{Activation, Connective, Defuzz, Fis, Hedge, Mf, MfKind, Rule, SNorm, Variable};
use crate::{Error, Result};
use std::fmt::Write;

fn term_text(mf: &Mf) -> String {
    let p = &mf.params;
    let (ty, v): (&str, Vec<f64>) = match mf.kind {
        MfKind::Gaussmf => ("Gaussian", vec![p[1], p[0]]),
        MfKind::Gauss2mf => ("GaussianProduct", vec![p[1], p[0], p[3], p[2]]),
        MfKind::Trimf => ("Triangle", p.clone()),
        MfKind::Trapmf => ("Trapezoid", p.clone()),
        MfKind::Gbellmf => ("Bell", vec![p[2], p[0], p[1]]),
        MfKind::Sigmf => ("Sigmoid", vec![p[1], p[0]]),
        MfKind::Dsigmf => ("SigmoidDifference", vec![p[1], p[0], p[2], p[3]]),
        MfKind::Psigmf => ("SigmoidProduct", vec![p[1], p[0], p[2], p[3]]),
        MfKind::Constant => ("Constant", p.clone()),
        MfKind::Linear => ("Linear", p.clone()),
        MfKind::Smf => ("SShape", p.clone()),
        MfKind::Zmf => ("ZShape", p.clone()),
        MfKind::Pimf => ("PiShape", p.clone()),
        MfKind::Linsmf => ("Ramp", p.clone()),
        MfKind::Linzmf => ("Ramp", vec![p[1], p[0]]),
        MfKind::Ramp => ("Ramp", p.clone()),
        MfKind::Concave => ("Concave", p.clone()),
        MfKind::Cosine => ("Cosine", p.clone()),
        MfKind::Spike => ("Spike", p.clone()),
        MfKind::Rectangle => ("Rectangle", p.clone()),
        MfKind::Binary => ("Binary", p.clone()),
        MfKind::Arc => ("Arc", p.clone()),
        MfKind::Semiellipse => ("SemiEllipse", p.clone()),
        MfKind::Discrete => ("Discrete", p.clone()),
        MfKind::Function => {
            return format!(
                "{} Function {}",
                mf.name,
                mf.formula.as_deref().unwrap_or("")
            );
        }
    };
    let mut nums: Vec<String> = v.iter().map(|x| format!("{x}")).collect();
    if mf.height != 1.0 {
        nums.push(format!("{}", mf.height));
    }
    format!("{} {ty} {}", mf.name, nums.join(" "))
}

/// A fuzzylite identifier (what the writer can write and the reader takes as a name).
pub(super) fn ident_ok(s: &str) -> bool {
    !s.is_empty()
        && s.chars()
            .all(|c| c.is_alphanumeric() || c == '_' || c == '.')
        && !matches!(
            s,
            "if" | "is" | "and" | "or" | "then" | "with" | "not" | "any"
        )
}

fn defuzz_text(fis: &Fis, o: usize) -> String {
    let res = fis.output_resolution(o);
    let ty = match fis.outputs[o].opts.tsukamoto {
        Some(true) => "Tsukamoto",
        None if !fis.dialect.is_matlab() => "Automatic",
        _ => "TakagiSugeno",
    };
    match fis.output_defuzz(o) {
        Defuzz::Centroid => format!("Centroid {res}"),
        Defuzz::Bisector => format!("Bisector {res}"),
        Defuzz::Mom => format!("MeanOfMaximum {res}"),
        Defuzz::Som => format!("SmallestOfMaximum {res}"),
        Defuzz::Lom => format!("LargestOfMaximum {res}"),
        Defuzz::Wtaver => format!("WeightedAverage {ty}"),
        Defuzz::Wtsum => format!("WeightedSum {ty}"),
    }
}

fn rule_text(fis: &Fis, ri: usize, r: &Rule) -> Result<String> {
    let what = format!("{} (.fll)", fis.name);
    let rerr = |m: &str| Error::input(&what, format!("rule {}: {m}", ri + 1));
    let join = match r.connective {
        Connective::And => " and ",
        Connective::Or => " or ",
    };
    let term = |vars: &[Variable], hs: &[Vec<Hedge>], k: usize, i: i32| {
        let v = &vars[k];
        let mut words: Vec<&str> = hs.get(k).into_iter().flatten().map(|h| h.word()).collect();
        if i < 0 {
            words.insert(0, "not");
        }
        let pre: String = words.iter().map(|w| format!("{w} ")).collect();
        v.mfs
            .get(i.unsigned_abs() as usize - 1)
            .map(|m| format!("{} is {pre}{}", v.name, m.name))
    };
    let octave = |h: &Vec<Vec<Hedge>>| h.iter().flatten().any(|h| h.octave_tenths().is_some());
    if octave(&r.hedges) || octave(&r.consequent_hedges) {
        return Err(rerr("Octave's numeric hedges cannot be written to .fll"));
    }
    let mut ante = Vec::new();
    for (k, &i) in r.antecedent.iter().enumerate() {
        if i != 0 {
            ante.push(
                term(&fis.inputs, &r.hedges, k, i).ok_or_else(|| rerr("MF index out of range"))?,
            );
        }
    }
    for e in &r.extra {
        let Some(v) = fis.variable(e.var) else {
            return Err(rerr("extra term of a variable that does not exist"));
        };
        let mut words: Vec<&str> = e.hedges.iter().map(|h| h.word()).collect();
        if e.mf < 0 {
            words.insert(0, "not");
        }
        let pre: String = words.iter().map(|w| format!("{w} ")).collect();
        let m = v
            .mfs
            .get(e.mf.unsigned_abs() as usize - 1)
            .ok_or_else(|| rerr("MF index out of range"))?;
        ante.push(format!("{} is {pre}{}", v.name, m.name));
    }
    if ante.is_empty() {
        if r.connective == Connective::Or {
            return Err(rerr("an OR of don't-cares only cannot be written to .fll"));
        }
        ante.push(format!("{} is any", fis.inputs[0].name));
    }
    let mut cons = Vec::new();
    for (k, &i) in r.consequent.iter().enumerate() {
        if i != 0 {
            if i < 0 {
                // fuzzylite's `not` in a conclusion hedges the degree, not the set.
                return Err(rerr("a complemented consequent cannot be written to .fll"));
            }
            cons.push(
                term(&fis.outputs, &r.consequent_hedges, k, i)
                    .ok_or_else(|| rerr("MF index out of range"))?,
            );
        }
    }
    if cons.is_empty() {
        return Err(rerr("a rule with no consequent cannot be written to .fll"));
    }
    let w = if r.weight != 1.0 {
        format!(" with {}", r.weight)
    } else {
        String::new()
    };
    Ok(format!(
        "if {} then {}{w}",
        ante.join(join),
        cons.join(" and ")
    ))
}

fn activation_text(a: &Activation) -> String {
    match *a {
        Activation::General => "General".into(),
        Activation::First { rules, threshold } => format!("First {rules} {threshold}"),
        Activation::Last { rules, threshold } => format!("Last {rules} {threshold}"),
        Activation::Highest(n) => format!("Highest {n}"),
        Activation::Lowest(n) => format!("Lowest {n}"),
        Activation::Proportional => "Proportional".into(),
        Activation::Threshold { cmp, value } => format!("Threshold {} {value}", cmp.symbol()),
    }
}

/// The system as `.fll` text. Fails when a name is not a fuzzylite identifier (letters,
/// digits, `_`, `.`) or a rule cannot be expressed (no consequent; OR of don't-cares only).
pub fn to_fll_string(fis: &Fis) -> Result<String> {
    let what = format!("{} (.fll)", fis.name);
    for v in fis.inputs.iter().chain(&fis.outputs) {
        for n in std::iter::once(&v.name).chain(v.mfs.iter().map(|m| &m.name)) {
            if !ident_ok(n) {
                return Err(Error::input(
                    &what,
                    format!("'{n}' is not a valid fuzzylite name"),
                ));
            }
        }
    }
    // The reader takes the rest of the `Engine:` line, trimmed, up to a `#` (fuzzylite's engine
    // names may hold spaces): refused only what would not read back (was: one word, which
    // refused to write systems the reader had read; found by the fuzz target `fll`).
    if fis.name.trim() != fis.name || fis.name.contains(['#', '\n']) {
        return Err(Error::input(
            &what,
            format!(
                "engine name '{}' would not read back (leading or trailing space, '#', or a newline)",
                fis.name
            ),
        ));
    }
    let matlab = fis.dialect.is_matlab();
    let mut s = String::new();
    let _ = writeln!(s, "Engine: {}", fis.name);
    for v in &fis.inputs {
        let _ = writeln!(s, "InputVariable: {}", v.name);
        let _ = writeln!(s, "  enabled: true");
        let _ = writeln!(s, "  range: {} {}", v.range[0], v.range[1]);
        let _ = writeln!(s, "  lock-range: {}", matlab || v.opts.lock_range);
        for mf in &v.mfs {
            let _ = writeln!(s, "  term: {}", term_text(mf));
        }
    }
    for (o, v) in fis.outputs.iter().enumerate() {
        let agg = fis.output_agg(o);
        let agg = if fis.output_is_weighted(o) && (agg == SNorm::Sum || matlab) {
            "none"
        } else {
            agg.fll_name()
        };
        let default = if matlab {
            format!("{}", 0.5 * (v.range[0] + v.range[1]))
        } else {
            v.opts.default.map_or("nan".into(), |d| format!("{d}"))
        };
        let _ = writeln!(s, "OutputVariable: {}", v.name);
        let _ = writeln!(s, "  enabled: true");
        let _ = writeln!(s, "  range: {} {}", v.range[0], v.range[1]);
        let _ = writeln!(s, "  lock-range: {}", v.opts.lock_range);
        let _ = writeln!(s, "  aggregation: {agg}");
        let _ = writeln!(s, "  defuzzifier: {}", defuzz_text(fis, o));
        let _ = writeln!(s, "  default: {default}");
        let _ = writeln!(s, "  lock-previous: {}", v.opts.lock_previous);
        for mf in &v.mfs {
            let _ = writeln!(s, "  term: {}", term_text(mf));
        }
    }
    for b in 0..=fis.blocks.len() {
        let (and, or, imp, act) = fis.block_ops(b);
        let name = match b {
            0 => "rules",
            _ => fis.blocks[b - 1].name.as_str(),
        };
        let _ = writeln!(s, "RuleBlock: {name}");
        let _ = writeln!(s, "  enabled: true");
        let _ = writeln!(s, "  conjunction: {}", and.fll_name());
        let _ = writeln!(s, "  disjunction: {}", or.fll_name());
        let _ = writeln!(s, "  implication: {}", imp.fll_name());
        let _ = writeln!(s, "  activation: {}", activation_text(&act));
        for (ri, r) in fis.rules.iter().enumerate() {
            if r.block == b {
                let _ = writeln!(s, "  rule: {}", rule_text(fis, ri, r)?);
            }
        }
    }
    Ok(s)
}
