//! fuzzylite `.fll` text files (the FuzzyLite Language, as fuzzylite 6–8 writes them): the
//! reader here, the writer in `fll_write.rs`.
//!
//! A system read from `.fll` has [`Dialect::Fuzzylite`]: it evaluates as fuzzylite does
//! (see [`Dialect`]). Read: every term of fuzzylite's library (`Triangle`, `Trapezoid`,
//! `Rectangle`, `Discrete`, `Gaussian`, `GaussianProduct`, `Bell`, `Cosine`, `Spike`,
//! `Sigmoid`, `SigmoidDifference`, `SigmoidProduct`, `Ramp`, `SShape`, `ZShape`, `PiShape`,
//! `Concave`, `Binary`, `Arc`, `SemiEllipse`, `Constant`, `Linear`, `Function`) with an
//! optional trailing height; every t-norm and s-norm (`none` too); the activation methods
//! (General, First, Last, Highest, Lowest, Proportional, Threshold); several rule blocks;
//! per-output aggregation and defuzzifier (integral with its resolution, weighted with
//! `TakagiSugeno`/`Tsukamoto`/`Automatic`); `default` (NaN included), `lock-previous`,
//! `lock-range`; the hedges `not`, `very`, `somewhat`, `extremely`, `seldom`, `any`; rules on
//! output variables (chained systems) and naming an input twice ([`super::Rule::extra`]).
//!
//! Mapping to the MATLAB-ordered parameters of [`MfKind`]: `Gaussian mean sd` is
//! `gaussmf [sd mean]`; `GaussianProduct meanA sdA meanB sdB` is `gauss2mf [sdA meanA sdB
//! meanB]`; `Bell centre width slope` is `gbellmf [width slope centre]`; `Sigmoid inflection
//! slope` is `sigmf [slope inflection]`; `SigmoidDifference left rising falling right` is
//! `dsigmf [rising left falling right]` (`SigmoidProduct` likewise `psigmf`); `SShape`,
//! `ZShape`, `PiShape` are `smf`, `zmf`, `pimf`; the others keep fuzzylite's order.
//!
//! Left out, each with a one-line error naming the feature and the line: parentheses and
//! mixed `and`/`or` in one rule, disabled variables or blocks, infinite ranges, hedges
//! defined by functions, `NormFunction` norms.

use super::{
    Activation, Block, Comparator, Connective, Defuzz, Dialect, Fis, FisType, Hedge, Mf, MfKind,
    Rule, SNorm, TNorm, Variable,
};
use crate::{Error, Result};

pub use super::fll_write::to_fll_string;

/// fuzzylite's default resolution of the integral defuzzifiers (pyfuzzylite 8).
pub const FL_RESOLUTION: usize = 1000;

#[derive(Clone, Copy, PartialEq)]
enum Sect {
    None,
    Engine,
    Input,
    Output,
    Block,
}

fn nums(s: &str) -> std::result::Result<Vec<f64>, String> {
    s.split_whitespace()
        .map(|t| {
            t.parse::<f64>()
                .map_err(|_| format!("'{t}' is not a number"))
        })
        .collect()
}

fn flag(key: &str, val: &str) -> std::result::Result<bool, String> {
    match val {
        "true" => Ok(true),
        "false" => Ok(false),
        v => Err(format!("{key}: expected true or false, got '{v}'")),
    }
}

fn tnorm(key: &str, val: &str) -> std::result::Result<Option<TNorm>, String> {
    match val {
        "none" | "" => Ok(None),
        v => TNorm::from_fll_name(v)
            .map(Some)
            .ok_or_else(|| format!("unsupported {key} '{v}'")),
    }
}

fn snorm(key: &str, val: &str) -> std::result::Result<Option<SNorm>, String> {
    match val {
        "none" | "" => Ok(None),
        v => SNorm::from_fll_name(v)
            .map(Some)
            .ok_or_else(|| format!("unsupported {key} '{v}'")),
    }
}

fn activation(val: &str) -> std::result::Result<Activation, String> {
    let mut t = val.split_whitespace();
    let ty = t.next().unwrap_or("General");
    let args: Vec<&str> = t.collect();
    let num = |i: usize, d: f64| -> std::result::Result<f64, String> {
        args.get(i).map_or(Ok(d), |a| {
            a.parse::<f64>()
                .map_err(|_| format!("activation {ty}: '{a}' is not a number"))
        })
    };
    let count = |i: usize| -> std::result::Result<usize, String> {
        let v = num(i, 1.0)?;
        if v >= 0.0 && v.fract() == 0.0 {
            Ok(v as usize)
        } else {
            Err(format!("activation {ty}: bad rule count {v}"))
        }
    };
    Ok(match ty {
        "General" | "none" => Activation::General,
        "First" => Activation::First {
            rules: count(0)?,
            threshold: num(1, 0.0)?,
        },
        "Last" => Activation::Last {
            rules: count(0)?,
            threshold: num(1, 0.0)?,
        },
        "Highest" => Activation::Highest(count(0)?),
        "Lowest" => Activation::Lowest(count(0)?),
        "Proportional" => Activation::Proportional,
        "Threshold" => {
            let (cmp, value) = match args.as_slice() {
                [] => (Comparator::Gt, 0.0),
                [v] => (
                    Comparator::Gt,
                    num(0, 0.0).map_err(|_| format!("bad '{v}'"))?,
                ),
                [c, _] => (
                    Comparator::SYMBOLS
                        .iter()
                        .find(|(_, s)| s == c)
                        .map(|(k, _)| *k)
                        .ok_or_else(|| format!("activation Threshold: unknown comparison '{c}'"))?,
                    num(1, 0.0)?,
                ),
                _ => return Err(format!("activation '{val}': too many arguments")),
            };
            Activation::Threshold { cmp, value }
        }
        v => return Err(format!("unsupported activation '{v}'")),
    })
}

/// An output's parsed `defuzzifier:` line.
struct Defuzzifier {
    method: Defuzz,
    resolution: Option<usize>,
    tsukamoto: Option<bool>,
}

fn defuzzifier(val: &str) -> std::result::Result<Option<Defuzzifier>, String> {
    let mut t = val.split_whitespace();
    let ty = t.next().unwrap_or("none");
    let arg = t.next();
    let method = match ty {
        "none" => return Ok(None),
        "Centroid" => Defuzz::Centroid,
        "Bisector" => Defuzz::Bisector,
        "MeanOfMaximum" => Defuzz::Mom,
        "SmallestOfMaximum" => Defuzz::Som,
        "LargestOfMaximum" => Defuzz::Lom,
        "WeightedAverage" => Defuzz::Wtaver,
        "WeightedSum" => Defuzz::Wtsum,
        v => return Err(format!("unsupported defuzzifier '{v}'")),
    };
    let (mut resolution, mut tsukamoto) = (None, None);
    if method.is_sugeno() {
        tsukamoto = match arg {
            None | Some("Automatic") => None,
            Some("TakagiSugeno") => Some(false),
            Some("Tsukamoto") => Some(true),
            Some(a) => return Err(format!("unsupported {ty} type '{a}'")),
        };
    } else if let Some(a) = arg {
        resolution = Some(
            a.parse::<f64>()
                .ok()
                .filter(|&n| n >= 2.0 && n.fract() == 0.0 && n < 1e8)
                .ok_or_else(|| format!("bad resolution '{a}'"))? as usize,
        );
    }
    Ok(Some(Defuzzifier {
        method,
        resolution,
        tsukamoto,
    }))
}

/// `name Type p1 p2 ... [height]` (a `Function` takes the rest of the line as its formula).
pub(crate) fn parse_term(val: &str) -> std::result::Result<Mf, String> {
    let mut t = val.split_whitespace();
    let (Some(name), Some(ty)) = (t.next(), t.next()) else {
        return Err(format!("expected 'term: name Type params...', got '{val}'"));
    };
    if !super::fll_write::ident_ok(name) {
        return Err(format!("'{name}' is not a valid fuzzylite name"));
    }
    let rest: Vec<&str> = t.collect();
    if ty == "Function" {
        let mut mf = Mf::new(name, MfKind::Function, vec![]);
        mf.formula = Some(rest.join(" "));
        return Ok(mf);
    }
    let mut p = nums(&rest.join(" "))?;
    // Binary's direction is often +-inf.
    let binary_dir = |i: usize, x: &f64| ty == "Binary" && i == 1 && x.is_infinite();
    if p.iter()
        .enumerate()
        .any(|(i, x)| !x.is_finite() && !binary_dir(i, x))
    {
        return Err(format!(
            "term '{name}': infinite or NaN parameters are not supported"
        ));
    }
    let (kind, n) = match ty {
        "Gaussian" => (MfKind::Gaussmf, 2),
        "GaussianProduct" => (MfKind::Gauss2mf, 4),
        "Triangle" => (MfKind::Trimf, 3),
        "Trapezoid" => (MfKind::Trapmf, 4),
        "Bell" => (MfKind::Gbellmf, 3),
        "Sigmoid" => (MfKind::Sigmf, 2),
        "SigmoidDifference" => (MfKind::Dsigmf, 4),
        "SigmoidProduct" => (MfKind::Psigmf, 4),
        "SShape" => (MfKind::Smf, 2),
        "ZShape" => (MfKind::Zmf, 2),
        "PiShape" => (MfKind::Pimf, 4),
        "Ramp" => (MfKind::Ramp, 2),
        "Concave" => (MfKind::Concave, 2),
        "Cosine" => (MfKind::Cosine, 2),
        "Spike" => (MfKind::Spike, 2),
        "Rectangle" => (MfKind::Rectangle, 2),
        "Binary" => (MfKind::Binary, 2),
        "Arc" => (MfKind::Arc, 2),
        "SemiEllipse" => (MfKind::Semiellipse, 2),
        "Discrete" => (MfKind::Discrete, p.len() & !1),
        "Constant" => (MfKind::Constant, 1),
        "Linear" => (MfKind::Linear, p.len()),
        _ => return Err(format!("unsupported term type '{ty}'")),
    };
    let mut height = 1.0;
    if p.len() == n + 1 && !matches!(kind, MfKind::Linear | MfKind::Constant) {
        height = p.pop().unwrap_or(1.0);
    }
    if p.len() != n || (kind == MfKind::Discrete && n == 0) {
        return Err(format!(
            "{ty} '{name}' takes {} parameters, got {}",
            if kind == MfKind::Discrete {
                "pairs of".to_string()
            } else {
                n.to_string()
            },
            p.len()
        ));
    }
    let params = match kind {
        MfKind::Gaussmf | MfKind::Sigmf => vec![p[1], p[0]],
        MfKind::Gauss2mf => vec![p[1], p[0], p[3], p[2]],
        MfKind::Gbellmf => vec![p[1], p[2], p[0]],
        MfKind::Dsigmf | MfKind::Psigmf => vec![p[1], p[0], p[2], p[3]],
        _ => p,
    };
    let mut mf = Mf::new(name, kind, params);
    mf.height = height;
    Ok(mf)
}

/// Parses `.fll` text; `file` names the source in errors (`file:line: what was wrong`).
///
/// Long on purpose (~250 lines): one pass over the lines, one `match` arm per keyword of the
/// grammar, with the line number for every error; the grammar reads top to bottom here.
pub fn from_fll_str(text: &str, file: &str) -> Result<Fis> {
    let perr = |line: usize, msg: String| Error::parse(file, line, msg);
    let mut name = String::new();
    let mut sect = Sect::None;
    let mut inputs: Vec<Variable> = Vec::new();
    let mut outputs: Vec<Variable> = Vec::new();
    // per output: (aggregation given?, its line)
    let mut out_agg: Vec<Option<SNorm>> = Vec::new();
    let mut out_def: Vec<Option<(Defuzzifier, usize)>> = Vec::new();
    let mut blocks: Vec<(Block, usize)> = Vec::new();
    let mut rule_lines: Vec<(usize, usize, &str)> = Vec::new();
    let mut last_line = 0;
    for (li, raw) in text.lines().enumerate() {
        let ln = li + 1;
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        last_line = ln;
        let Some((key, val)) = line.split_once(':') else {
            return Err(perr(ln, format!("expected 'key: value', got '{line}'")));
        };
        let (key, val) = (key.trim(), val.trim());
        let one_word = || -> Result<String> {
            if val.is_empty() || val.contains(char::is_whitespace) {
                Err(perr(ln, format!("a name must be one word, got '{val}'")))
            } else if !super::fll_write::ident_ok(val) {
                // What the writer could not write back (found by the fuzz target `fll`).
                Err(perr(ln, format!("'{val}' is not a valid fuzzylite name")))
            } else {
                Ok(val.to_string())
            }
        };
        let e = |m: String| perr(ln, m);
        match key {
            "Engine" => {
                name = val.to_string();
                sect = Sect::Engine;
                continue;
            }
            "InputVariable" => {
                inputs.push(Variable::new(one_word()?, [0.0, 1.0], vec![]));
                sect = Sect::Input;
                continue;
            }
            "OutputVariable" => {
                outputs.push(Variable::new(one_word()?, [0.0, 1.0], vec![]));
                out_agg.push(None);
                out_def.push(None);
                sect = Sect::Output;
                continue;
            }
            "RuleBlock" => {
                let b = Block {
                    name: val.to_string(),
                    and_method: TNorm::Min,
                    or_method: SNorm::Max,
                    imp_method: TNorm::Min,
                    activation: Activation::General,
                };
                blocks.push((b, ln));
                sect = Sect::Block;
                continue;
            }
            "description" => continue,
            "enabled" => {
                if !flag(key, val).map_err(e)? {
                    return Err(perr(
                        ln,
                        "disabled variables or rule blocks are not supported".into(),
                    ));
                }
                continue;
            }
            _ => {}
        }
        let oi = outputs.len().wrapping_sub(1);
        let var = match sect {
            Sect::Input => inputs.last_mut(),
            Sect::Output => outputs.last_mut(),
            _ => None,
        };
        match (sect, key, var) {
            (Sect::Input | Sect::Output, "range", Some(v)) => {
                let r = nums(val).map_err(e)?;
                if r.len() != 2 {
                    return Err(perr(ln, format!("range needs two numbers, got '{val}'")));
                }
                if !r.iter().all(|x| x.is_finite()) {
                    return Err(perr(
                        ln,
                        format!("infinite ranges are not supported ('{val}')"),
                    ));
                }
                if r[0] > r[1] {
                    return Err(perr(ln, format!("empty range {} {}", r[0], r[1])));
                }
                v.range = [r[0], r[1]];
            }
            (Sect::Input | Sect::Output, "lock-range", Some(v)) => {
                v.opts.lock_range = flag(key, val).map_err(e)?
            }
            (Sect::Output, "lock-previous", Some(v)) => {
                v.opts.lock_previous = flag(key, val).map_err(e)?
            }
            (Sect::Output, "lock-valid", _) => {}
            (Sect::Output, "default", Some(v)) => {
                let d = val
                    .parse::<f64>()
                    .map_err(|_| perr(ln, format!("default: '{val}' is not a number")))?;
                v.opts.default = (!d.is_nan()).then_some(d);
            }
            (Sect::Input | Sect::Output, "term", Some(v)) => {
                v.mfs.push(parse_term(val).map_err(e)?);
            }
            (Sect::Output, "aggregation", _) => out_agg[oi] = snorm(key, val).map_err(e)?,
            (Sect::Output, "defuzzifier", _) => {
                out_def[oi] = defuzzifier(val).map_err(e)?.map(|d| (d, ln))
            }
            (Sect::Block, "conjunction", _) => {
                if let (Some(b), Some(t)) = (blocks.last_mut(), tnorm(key, val).map_err(e)?) {
                    b.0.and_method = t;
                }
            }
            (Sect::Block, "disjunction", _) => {
                if let (Some(b), Some(s)) = (blocks.last_mut(), snorm(key, val).map_err(e)?) {
                    b.0.or_method = s;
                }
            }
            (Sect::Block, "implication", _) => {
                if let (Some(b), Some(t)) = (blocks.last_mut(), tnorm(key, val).map_err(e)?) {
                    b.0.imp_method = t;
                }
            }
            (Sect::Block, "activation", _) => {
                if let Some(b) = blocks.last_mut() {
                    b.0.activation = activation(val).map_err(e)?;
                }
            }
            (Sect::Block, "rule", _) => rule_lines.push((ln, blocks.len() - 1, val)),
            _ => return Err(perr(ln, format!("unexpected '{key}' here"))),
        }
    }
    if inputs.is_empty() || outputs.is_empty() {
        return Err(perr(
            last_line,
            "needs at least one InputVariable and one OutputVariable (truncated file?)".into(),
        ));
    }
    let n_in = inputs.len();
    let mut any_integral = None;
    for (oi, v) in outputs.iter_mut().enumerate() {
        let Some((d, ln)) = out_def[oi].take() else {
            return Err(perr(
                last_line,
                format!("output '{}' has no defuzzifier", v.name),
            ));
        };
        if !d.method.is_sugeno() {
            any_integral.get_or_insert((d.method, ln));
            if out_agg[oi].is_none() {
                return Err(perr(
                    ln,
                    format!(
                        "output '{}': an integral defuzzifier needs an aggregation",
                        v.name
                    ),
                ));
            }
        }
        v.opts.aggregation = Some(out_agg[oi].unwrap_or(SNorm::Sum));
        v.opts.resolution = (!d.method.is_sugeno()).then(|| d.resolution.unwrap_or(FL_RESOLUTION));
        v.opts.defuzz = Some(d.method);
        v.opts.tsukamoto = d.tsukamoto;
    }
    // fuzzylite's Linear takes n coefficients and an optional constant.
    for v in &mut outputs {
        for m in &mut v.mfs {
            if m.kind == MfKind::Linear && m.params.len() == n_in {
                m.params.push(0.0);
            }
        }
    }
    let mut rules = Vec::new();
    for &(ln, b, text) in &rule_lines {
        let mut r = parse_rule(text, &inputs, &outputs).map_err(|m| perr(ln, m))?;
        r.block = b;
        rules.push(r);
    }
    let all_weighted = outputs
        .iter()
        .all(|v| v.opts.defuzz.is_some_and(|d| d.is_sugeno()));
    let (b0, _) = blocks.first().cloned().unwrap_or((
        Block {
            name: String::new(),
            and_method: TNorm::Min,
            or_method: SNorm::Max,
            imp_method: TNorm::Min,
            activation: Activation::General,
        },
        0,
    ));
    let first = &outputs[0].opts;
    Ok(Fis {
        name,
        kind: if all_weighted {
            FisType::Sugeno
        } else {
            FisType::Mamdani
        },
        and_method: b0.and_method,
        or_method: b0.or_method,
        imp_method: b0.imp_method,
        agg_method: first.aggregation.unwrap_or_default(),
        defuzz_method: first.defuzz.unwrap_or_default(),
        resolution: first.resolution.unwrap_or(FL_RESOLUTION),
        inputs,
        outputs,
        rules,
        dialect: Dialect::Fuzzylite,
        activation: b0.activation,
        blocks: blocks.into_iter().skip(1).map(|(b, _)| b).collect(),
    })
}

/// `if A is [hedges] T (and|or) ... then C is [hedges] T (and ...)* [with w]`
fn parse_rule(
    text: &str,
    inputs: &[Variable],
    outputs: &[Variable],
) -> std::result::Result<Rule, String> {
    if text.contains('(') || text.contains(')') {
        return Err("parentheses in rules are not supported".into());
    }
    let tok: Vec<&str> = text.split_whitespace().collect();
    if tok.first() != Some(&"if") {
        return Err(format!("a rule starts with 'if': '{text}'"));
    }
    let then = tok
        .iter()
        .position(|t| *t == "then")
        .ok_or_else(|| format!("rule lacks 'then': '{text}'"))?;
    let with = tok.iter().position(|t| *t == "with");
    let weight = match with {
        Some(w) => {
            if w + 2 != tok.len() {
                return Err("'with' must be followed by one weight at the end".into());
            }
            let v: f64 = tok[w + 1]
                .parse()
                .map_err(|_| format!("weight '{}' is not a number", tok[w + 1]))?;
            if !(0.0..=1.0).contains(&v) {
                return Err(format!("weight {v} is not in [0, 1]"));
            }
            v
        }
        None => 1.0,
    };
    let mut connective = None;
    let mut extra = Vec::new();
    let (antecedent, hedges) = props(
        &tok[1..then],
        inputs,
        Some((outputs, &mut extra)),
        "input",
        &mut connective,
    )?;
    let mut cc = None;
    let (consequent, consequent_hedges) = props(
        &tok[then + 1..with.unwrap_or(tok.len())],
        outputs,
        None,
        "output",
        &mut cc,
    )?;
    if cc == Some(Connective::Or) {
        return Err("consequents are joined with 'and' only".into());
    }
    if consequent.iter().all(|&c| c == 0) {
        return Err("rule has no consequent".into());
    }
    let tidy = |h: Vec<Vec<Hedge>>| {
        if h.iter().all(|v| v.is_empty()) {
            Vec::new()
        } else {
            h
        }
    };
    Ok(Rule {
        antecedent,
        consequent,
        weight,
        connective: connective.unwrap_or_default(),
        hedges: tidy(hedges),
        consequent_hedges: tidy(consequent_hedges),
        block: 0,
        extra,
    })
}

/// The propositions `v is [hedges] term` joined by `and`/`or`: per variable its 1-based
/// term index (negative for a lone `not` in an antecedent, 0 when absent or `any`) and hedges.
/// In an antecedent, `extra` takes the terms on output variables (chained systems) and on an
/// input named a second time; elsewhere (None) those are errors.
fn props(
    tok: &[&str],
    vars: &[Variable],
    mut extra: Option<(&[Variable], &mut Vec<super::ExtraTerm>)>,
    side: &str,
    connective: &mut Option<Connective>,
) -> std::result::Result<(Vec<i32>, Vec<Vec<Hedge>>), String> {
    let mut idx = vec![0i32; vars.len()];
    let mut hedges = vec![Vec::new(); vars.len()];
    let mut seen = vec![false; vars.len()];
    let mut i = 0;
    loop {
        let (Some(v), Some(&"is")) = (tok.get(i), tok.get(i + 1)) else {
            return Err(format!(
                "expected '<{side}> is <term>' at '{}'",
                tok[i.min(tok.len())..].join(" ")
            ));
        };
        // (variable list, index in it, index counting inputs then outputs, extra?)
        let outs: Option<&[Variable]> = extra.as_ref().map(|e| e.0);
        let (list, vi, var_k, is_extra) = match vars.iter().position(|x| x.name == *v) {
            Some(vi) if !seen[vi] => (vars, vi, vi, false),
            Some(vi) if outs.is_some() => (vars, vi, vi, true),
            Some(_) => return Err(format!("{side} '{v}' appears twice in one rule")),
            None => match outs.and_then(|o| o.iter().position(|x| x.name == *v).map(|p| (o, p))) {
                Some((o, oi)) => (o, oi, vars.len() + oi, true),
                None => return Err(format!("unknown {side} variable '{v}'")),
            },
        };
        if !is_extra {
            seen[vi] = true;
        }
        i += 2;
        let mut hs = Vec::new();
        while let Some(h) = tok.get(i).and_then(|w| Hedge::from_word(w)) {
            hs.push(h);
            i += 1;
        }
        let t = *tok.get(i).ok_or_else(|| format!("'{v} is' lacks a term"))?;
        i += 1;
        if t == "any" {
            if !hs.is_empty() {
                return Err("hedges before 'any' are not supported".into());
            }
        } else {
            // fuzzylite allows a name twice; its rules name the last such term.
            let m = list[vi]
                .mfs
                .iter()
                .rposition(|m| m.name == t)
                .ok_or_else(|| format!("'{v}' has no term '{t}' (or '{t}' is an unknown hedge)"))?;
            let mut k = m as i32 + 1;
            // A lone `not` in an antecedent is MATLAB's NOT; in a consequent it is
            // fuzzylite's hedge on the degree.
            if side == "input" && hs == [Hedge::Not] {
                k = -k;
                hs.clear();
            }
            if is_extra {
                if let Some((_, e)) = extra.as_mut() {
                    e.push(super::ExtraTerm {
                        var: var_k,
                        mf: k,
                        hedges: hs,
                    });
                }
            } else {
                idx[vi] = k;
                hedges[vi] = hs;
            }
        }
        match tok.get(i) {
            None => return Ok((idx, hedges)),
            Some(&c @ ("and" | "or")) => {
                let c = if c == "and" {
                    Connective::And
                } else {
                    Connective::Or
                };
                if connective.is_some_and(|p| p != c) {
                    return Err("mixing 'and' and 'or' in one rule is not supported".into());
                }
                *connective = Some(c);
                i += 1;
            }
            Some(t) => return Err(format!("expected 'and', 'or' or 'then', got '{t}'")),
        }
    }
}

#[cfg(test)]
#[path = "fll_tests.rs"]
mod tests;
