//! fuzzylite `.fll` text files (the FuzzyLite Language), for the subset MATLAB can express.
//! (One file for the format, writer, parser and their tests, ~750 lines: the two directions are
//! read against each other.)
//!
//! Mapping to MATLAB terms:
//! - `Gaussian mean sd` is `gaussmf [sd mean]` (fuzzylite writes centre first, the reverse of
//!   `gaussmf`); `GaussianProduct meanA sdA meanB sdB` is `gauss2mf [sdA meanA sdB meanB]`;
//!   `Triangle`/`Trapezoid` keep their order; `Bell centre width slope` is
//!   `gbellmf [width slope centre]`; `Sigmoid inflection slope` is `sigmf [slope inflection]`;
//!   `SigmoidDifference left rising falling right` is `dsigmf [rising left falling right]`
//!   and `SigmoidProduct` likewise `psigmf`; `Constant`/`Linear` are Sugeno outputs.
//! - `Minimum`/`AlgebraicProduct` are min/prod, `Maximum`/`AlgebraicSum`/`UnboundedSum`
//!   are max/probor/sum; `Centroid`, `Bisector`, `MeanOfMaximum`, `SmallestOfMaximum`,
//!   `LargestOfMaximum`, `WeightedAverage`, `WeightedSum` are the defuzzifiers; the number
//!   after an integral defuzzifier is read as [`Fis::resolution`] and written from it.
//! - A system is Sugeno when its defuzzifier is `WeightedAverage`/`WeightedSum`.
//! - `X is any` (or leaving `X` out) is don't care; `X is not T` is NOT.
//!
//! Not represented, so ignored on reading: `description`, `lock-range`, `default`,
//! `lock-previous` (this engine always clamps inputs and answers the range midpoint when no
//! rule fires; the writer sets `lock-range: true` on inputs and `default:` to the output
//! midpoint so fuzzylite behaves the same). Rejected with the line named: hedges other than
//! `not`/`any`, parentheses, mixed `and`/`or` in one rule, several rule blocks, outputs
//! with different aggregation or defuzzifier, disabled blocks or variables.
//!
//! fuzzylite's `MeanOfMaximum` is the midpoint of the extreme maximising points and its
//! Smallest/LargestOfMaximum use `x`, not `|x|`; this engine keeps MATLAB's definitions,
//! so a converted system can defuzzify differently in fuzzylite.
//!
//! Discretisation differs: this engine samples `resolution` points including both ends
//! (MATLAB); fuzzylite integrates with the midpoint rule on `resolution` intervals.

use super::{
    AggMethod, AndMethod, Connective, DEFAULT_RESOLUTION, Defuzz, Fis, FisType, ImpMethod, Mf,
    MfKind, OrMethod, Rule, Variable,
};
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
    };
    let nums: Vec<String> = v.iter().map(|x| format!("{x}")).collect();
    format!("{} {ty} {}", mf.name, nums.join(" "))
}

fn ident_ok(s: &str) -> bool {
    !s.is_empty()
        && s.chars()
            .all(|c| c.is_alphanumeric() || c == '_' || c == '.')
        && !matches!(
            s,
            "if" | "is" | "and" | "or" | "then" | "with" | "not" | "any"
        )
}

/// The system as `.fll` text. Fails when a name is not a fuzzylite identifier (letters,
/// digits, `_`, `.`) or a rule cannot be expressed (no consequent; OR of don't-cares only).
///
/// Long on purpose (~130 lines): it writes the format's sections in the order fuzzylite reads
/// them, one after the other; split up, the format would be scattered over several functions.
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
    let mut s = String::new();
    let engine = if fis.name.is_empty() || fis.name.contains(char::is_whitespace) {
        return Err(Error::input(
            &what,
            format!("engine name '{}' must be one word", fis.name),
        ));
    } else {
        &fis.name
    };
    let _ = writeln!(s, "Engine: {engine}");
    for v in &fis.inputs {
        let _ = writeln!(s, "InputVariable: {}", v.name);
        let _ = writeln!(s, "  enabled: true");
        let _ = writeln!(s, "  range: {} {}", v.range[0], v.range[1]);
        let _ = writeln!(s, "  lock-range: true");
        for mf in &v.mfs {
            let _ = writeln!(s, "  term: {}", term_text(mf));
        }
    }
    let agg = match fis.agg_method {
        AggMethod::Max => "Maximum",
        AggMethod::Sum => "UnboundedSum",
        AggMethod::Probor => "AlgebraicSum",
    };
    let defuzz = match fis.defuzz_method {
        Defuzz::Centroid => format!("Centroid {}", fis.resolution),
        Defuzz::Bisector => format!("Bisector {}", fis.resolution),
        Defuzz::Mom => format!("MeanOfMaximum {}", fis.resolution),
        Defuzz::Som => format!("SmallestOfMaximum {}", fis.resolution),
        Defuzz::Lom => format!("LargestOfMaximum {}", fis.resolution),
        Defuzz::Wtaver => "WeightedAverage TakagiSugeno".into(),
        Defuzz::Wtsum => "WeightedSum TakagiSugeno".into(),
    };
    for v in &fis.outputs {
        let _ = writeln!(s, "OutputVariable: {}", v.name);
        let _ = writeln!(s, "  enabled: true");
        let _ = writeln!(s, "  range: {} {}", v.range[0], v.range[1]);
        let _ = writeln!(s, "  lock-range: false");
        let _ = writeln!(s, "  aggregation: {agg}");
        let _ = writeln!(s, "  defuzzifier: {defuzz}");
        let _ = writeln!(s, "  default: {}", 0.5 * (v.range[0] + v.range[1]));
        let _ = writeln!(s, "  lock-previous: false");
        for mf in &v.mfs {
            let _ = writeln!(s, "  term: {}", term_text(mf));
        }
    }
    let _ = writeln!(s, "RuleBlock: rules");
    let _ = writeln!(s, "  enabled: true");
    let _ = writeln!(
        s,
        "  conjunction: {}",
        match fis.and_method {
            AndMethod::Min => "Minimum",
            AndMethod::Prod => "AlgebraicProduct",
        }
    );
    let _ = writeln!(
        s,
        "  disjunction: {}",
        match fis.or_method {
            OrMethod::Max => "Maximum",
            OrMethod::Probor => "AlgebraicSum",
        }
    );
    let _ = writeln!(
        s,
        "  implication: {}",
        match fis.imp_method {
            ImpMethod::Min => "Minimum",
            ImpMethod::Prod => "AlgebraicProduct",
        }
    );
    let _ = writeln!(s, "  activation: General");
    for (ri, r) in fis.rules.iter().enumerate() {
        let rerr = |m: &str| Error::input(&what, format!("rule {}: {m}", ri + 1));
        let join = match r.connective {
            Connective::And => " and ",
            Connective::Or => " or ",
        };
        let term = |vars: &[Variable], k: usize, i: i32| {
            let v = &vars[k];
            let not = if i < 0 { "not " } else { "" };
            v.mfs
                .get(i.unsigned_abs() as usize - 1)
                .map(|m| format!("{} is {not}{}", v.name, m.name))
        };
        let mut ante = Vec::new();
        for (k, &i) in r.antecedent.iter().enumerate() {
            if i != 0 {
                ante.push(term(&fis.inputs, k, i).ok_or_else(|| rerr("MF index out of range"))?);
            }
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
                cons.push(term(&fis.outputs, k, i).ok_or_else(|| rerr("MF index out of range"))?);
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
        let _ = writeln!(
            s,
            "  rule: if {} then {}{w}",
            ante.join(join),
            cons.join(" and ")
        );
    }
    Ok(s)
}

#[derive(Clone, Copy, PartialEq)]
enum Sect {
    None,
    Engine,
    Input,
    Output,
    Block,
}

/// Parses `.fll` text; `file` names the source in errors (`file:line: what was wrong`).
///
/// Long on purpose (~240 lines): one pass over the lines, one `match` arm per keyword of the
/// grammar, with the line number for every error; the grammar reads top to bottom here.
pub fn from_fll_str(text: &str, file: &str) -> Result<Fis> {
    let perr = |line: usize, msg: String| Error::parse(file, line, msg);
    let mut name = String::new();
    let mut sect = Sect::None;
    let mut inputs: Vec<Variable> = Vec::new();
    let mut outputs: Vec<Variable> = Vec::new();
    let mut agg: Option<(Option<AggMethod>, usize)> = None;
    let mut defuzz: Option<(Defuzz, usize, usize)> = None;
    let mut and_m = None;
    let mut or_m = None;
    let mut imp_m: Option<Option<ImpMethod>> = None;
    let mut blocks = 0;
    let mut rule_lines: Vec<(usize, &str)> = Vec::new();
    for (li, raw) in text.lines().enumerate() {
        let ln = li + 1;
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let Some((key, val)) = line.split_once(':') else {
            return Err(perr(ln, format!("expected 'key: value', got '{line}'")));
        };
        let (key, val) = (key.trim(), val.trim());
        let one_word = |what: &str| -> Result<String> {
            if val.is_empty() || val.contains(char::is_whitespace) {
                Err(perr(ln, format!("{what} must be one word, got '{val}'")))
            } else {
                Ok(val.to_string())
            }
        };
        match key {
            "Engine" => {
                name = val.to_string();
                sect = Sect::Engine;
                continue;
            }
            "InputVariable" => {
                inputs.push(Variable::new(
                    one_word("a variable name")?,
                    [0.0, 1.0],
                    vec![],
                ));
                sect = Sect::Input;
                continue;
            }
            "OutputVariable" => {
                outputs.push(Variable::new(
                    one_word("a variable name")?,
                    [0.0, 1.0],
                    vec![],
                ));
                sect = Sect::Output;
                continue;
            }
            "RuleBlock" => {
                blocks += 1;
                if blocks > 1 {
                    return Err(perr(ln, "only one RuleBlock is supported".into()));
                }
                sect = Sect::Block;
                continue;
            }
            "description" => continue,
            "enabled" => {
                if val != "true" {
                    return Err(perr(
                        ln,
                        format!("disabled parts are not supported (enabled: {val})"),
                    ));
                }
                continue;
            }
            _ => {}
        }
        let var = match sect {
            Sect::Input => inputs.last_mut(),
            Sect::Output => outputs.last_mut(),
            _ => None,
        };
        match (sect, key, var) {
            (Sect::Input | Sect::Output, "range", Some(v)) => {
                let r = nums(val).map_err(|m| perr(ln, m))?;
                if r.len() != 2 || !r.iter().all(|x| x.is_finite()) {
                    return Err(perr(
                        ln,
                        format!("range needs two finite numbers, got '{val}'"),
                    ));
                }
                if r[0] >= r[1] {
                    return Err(perr(ln, format!("empty range {} {}", r[0], r[1])));
                }
                v.range = [r[0], r[1]];
            }
            (Sect::Input | Sect::Output, "lock-range" | "lock-previous" | "lock-valid", _) => {}
            (Sect::Output, "default", _) => {
                nums(val).map_err(|m| perr(ln, format!("default: {m}")))?;
            }
            (Sect::Input | Sect::Output, "term", Some(v)) => {
                let mf = parse_term(val).map_err(|m| perr(ln, m))?;
                if v.mfs.iter().any(|m| m.name == mf.name) {
                    return Err(perr(
                        ln,
                        format!("term '{}' defined twice in '{}'", mf.name, v.name),
                    ));
                }
                v.mfs.push(mf);
            }
            (Sect::Output, "aggregation", _) => {
                let a = match val {
                    "Maximum" => Some(AggMethod::Max),
                    "UnboundedSum" => Some(AggMethod::Sum),
                    "AlgebraicSum" => Some(AggMethod::Probor),
                    "none" | "" => None,
                    v => return Err(perr(ln, format!("unsupported aggregation '{v}'"))),
                };
                if let Some((prev, _)) = agg
                    && prev != a
                {
                    return Err(perr(ln, "all outputs must use the same aggregation".into()));
                }
                agg = Some((a, ln));
            }
            (Sect::Output, "defuzzifier", _) => {
                let mut t = val.split_whitespace();
                let ty = t.next().unwrap_or("");
                let arg = t.next();
                let d = match ty {
                    "Centroid" => Defuzz::Centroid,
                    "Bisector" => Defuzz::Bisector,
                    "MeanOfMaximum" => Defuzz::Mom,
                    "SmallestOfMaximum" => Defuzz::Som,
                    "LargestOfMaximum" => Defuzz::Lom,
                    "WeightedAverage" => Defuzz::Wtaver,
                    "WeightedSum" => Defuzz::Wtsum,
                    v => return Err(perr(ln, format!("unsupported defuzzifier '{v}'"))),
                };
                let res = if d.is_sugeno() {
                    if let Some(a) = arg
                        && !matches!(a, "TakagiSugeno" | "Automatic")
                    {
                        return Err(perr(ln, format!("unsupported {ty} type '{a}'")));
                    }
                    DEFAULT_RESOLUTION
                } else {
                    match arg {
                        None => DEFAULT_RESOLUTION,
                        Some(a) => a
                            .parse::<usize>()
                            .ok()
                            .filter(|&n| n >= 2)
                            .ok_or_else(|| perr(ln, format!("bad resolution '{a}'")))?,
                    }
                };
                if let Some((pd, pr, _)) = defuzz
                    && (pd, pr) != (d, res)
                {
                    return Err(perr(ln, "all outputs must use the same defuzzifier".into()));
                }
                defuzz = Some((d, res, ln));
            }
            (Sect::Block, "conjunction", _) => {
                and_m = match val {
                    "Minimum" => Some(AndMethod::Min),
                    "AlgebraicProduct" => Some(AndMethod::Prod),
                    "none" | "" => None,
                    v => return Err(perr(ln, format!("unsupported conjunction '{v}'"))),
                }
            }
            (Sect::Block, "disjunction", _) => {
                or_m = match val {
                    "Maximum" => Some(OrMethod::Max),
                    "AlgebraicSum" => Some(OrMethod::Probor),
                    "none" | "" => None,
                    v => return Err(perr(ln, format!("unsupported disjunction '{v}'"))),
                }
            }
            (Sect::Block, "implication", _) => {
                imp_m = Some(match val {
                    "Minimum" => Some(ImpMethod::Min),
                    "AlgebraicProduct" => Some(ImpMethod::Prod),
                    "none" | "" => None,
                    v => return Err(perr(ln, format!("unsupported implication '{v}'"))),
                })
            }
            (Sect::Block, "activation", _) => {
                if !matches!(val, "General" | "none" | "") {
                    return Err(perr(ln, format!("unsupported activation '{val}'")));
                }
            }
            (Sect::Block, "rule", _) => rule_lines.push((ln, val)),
            _ => return Err(perr(ln, format!("unexpected '{key}' here"))),
        }
    }
    if inputs.is_empty() || outputs.is_empty() {
        return Err(perr(
            0,
            "needs at least one InputVariable and one OutputVariable".into(),
        ));
    }
    let (defuzz_method, resolution) = defuzz
        .map(|(d, r, _)| (d, r))
        .unwrap_or((Defuzz::Centroid, DEFAULT_RESOLUTION));
    let sugeno = defuzz_method.is_sugeno();
    let agg_method = match agg {
        Some((Some(a), _)) => a,
        _ if sugeno => AggMethod::Sum,
        Some((None, l)) => return Err(perr(l, "a Mamdani output needs an aggregation".into())),
        None => AggMethod::Max,
    };
    let imp_method = match imp_m {
        Some(Some(i)) => i,
        _ if sugeno => ImpMethod::Prod,
        _ => ImpMethod::Min,
    };
    let mut rules = Vec::new();
    for (ln, text) in rule_lines {
        rules.push(parse_rule(text, &inputs, &outputs).map_err(|m| perr(ln, m))?);
    }
    Ok(Fis {
        name,
        kind: if sugeno {
            FisType::Sugeno
        } else {
            FisType::Mamdani
        },
        and_method: and_m.unwrap_or_default(),
        or_method: or_m.unwrap_or_default(),
        imp_method,
        agg_method,
        defuzz_method,
        resolution,
        inputs,
        outputs,
        rules,
    })
}

fn nums(s: &str) -> std::result::Result<Vec<f64>, String> {
    s.split_whitespace()
        .map(|t| {
            t.parse::<f64>()
                .map_err(|_| format!("'{t}' is not a number"))
        })
        .collect()
}

fn parse_term(val: &str) -> std::result::Result<Mf, String> {
    let mut t = val.split_whitespace();
    let (Some(name), Some(ty)) = (t.next(), t.next()) else {
        return Err(format!("expected 'term: name Type params...', got '{val}'"));
    };
    let mut p = nums(&t.collect::<Vec<_>>().join(" "))?;
    if p.iter().any(|x| !x.is_finite()) {
        return Err(format!("term '{name}' has a non-finite parameter"));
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
        "Constant" => (MfKind::Constant, 1),
        "Linear" => (MfKind::Linear, p.len()),
        _ => return Err(format!("unsupported term type '{ty}'")),
    };
    // fuzzylite allows a trailing height; only the default height 1 is representable.
    if p.len() == n + 1 && kind != MfKind::Linear {
        if p[n] != 1.0 {
            return Err(format!(
                "term '{name}': height {} is not supported (only 1)",
                p[n]
            ));
        }
        p.pop();
    }
    if p.len() != n {
        return Err(format!(
            "{ty} '{name}' takes {n} parameters, got {}",
            p.len()
        ));
    }
    let params = match kind {
        MfKind::Gaussmf => vec![p[1], p[0]],
        MfKind::Gauss2mf => vec![p[1], p[0], p[3], p[2]],
        MfKind::Gbellmf => vec![p[1], p[2], p[0]],
        MfKind::Sigmf => vec![p[1], p[0]],
        MfKind::Dsigmf | MfKind::Psigmf => vec![p[1], p[0], p[2], p[3]],
        _ => p,
    };
    Ok(Mf::new(name, kind, params))
}

/// `if A is [not] T (and|or) ... then C is [not] T (and ...)* [with w]`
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
    let antecedent = props(&tok[1..then], inputs, "input", &mut connective)?;
    let mut cc = None;
    let consequent = props(
        &tok[then + 1..with.unwrap_or(tok.len())],
        outputs,
        "output",
        &mut cc,
    )?;
    if cc == Some(Connective::Or) {
        return Err("consequents are joined with 'and' only".into());
    }
    if consequent.iter().all(|&c| c == 0) {
        return Err("rule has no consequent".into());
    }
    Ok(Rule {
        antecedent,
        consequent,
        weight,
        connective: connective.unwrap_or_default(),
    })
}

fn props(
    tok: &[&str],
    vars: &[Variable],
    side: &str,
    connective: &mut Option<Connective>,
) -> std::result::Result<Vec<i32>, String> {
    let mut idx = vec![0i32; vars.len()];
    let mut seen = vec![false; vars.len()];
    let mut i = 0;
    loop {
        let (Some(v), Some(&"is")) = (tok.get(i), tok.get(i + 1)) else {
            return Err(format!(
                "expected '<{side}> is <term>' at '{}'",
                tok[i.min(tok.len())..].join(" ")
            ));
        };
        let vi = vars
            .iter()
            .position(|x| x.name == *v)
            .ok_or_else(|| format!("unknown {side} variable '{v}'"))?;
        if seen[vi] {
            return Err(format!("{side} '{v}' appears twice in one rule"));
        }
        seen[vi] = true;
        i += 2;
        let mut neg = false;
        if tok.get(i) == Some(&"not") {
            neg = true;
            i += 1;
        }
        let t = *tok.get(i).ok_or_else(|| format!("'{v} is' lacks a term"))?;
        i += 1;
        if t == "any" {
            if neg {
                return Err("'not any' is not supported".into());
            }
        } else {
            let m = vars[vi]
                .mfs
                .iter()
                .position(|m| m.name == t)
                .ok_or_else(|| {
                    format!("'{v}' has no term '{t}' (hedges other than not/any are not supported)")
                })?;
            let k = m as i32 + 1;
            idx[vi] = if neg { -k } else { k };
        }
        match tok.get(i) {
            None => return Ok(idx),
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
mod tests {
    use super::*;

    #[test]
    fn gaussian_is_centre_then_width() {
        let f = Fis::paper_default();
        let text = to_fll_string(&f).unwrap();
        let sigma = f.inputs[0].mfs[0].params[0];
        assert!(
            text.contains(&format!("term: NB Gaussian -0.1 {sigma}")),
            "{text}"
        );
        let t = parse_term("a Gaussian 2 0.5").unwrap();
        assert_eq!(t.params, vec![0.5, 2.0]);
        let b = parse_term("b Bell 1 2 3").unwrap();
        assert_eq!((b.kind, b.params), (MfKind::Gbellmf, vec![2.0, 3.0, 1.0]));
        let s = parse_term("s Sigmoid 0.5 10").unwrap();
        assert_eq!(s.params, vec![10.0, 0.5]);
        assert_eq!(
            parse_term("h Triangle 0 1 2 1").unwrap().params,
            vec![0.0, 1.0, 2.0]
        );
        assert!(
            parse_term("h Triangle 0 1 2 0.5")
                .unwrap_err()
                .contains("height")
        );
    }

    #[test]
    fn paper_default_round_trips_exactly() {
        let f = Fis::paper_default();
        let back = from_fll_str(&to_fll_string(&f).unwrap(), "t.fll").unwrap();
        assert_eq!(back, f);
    }

    #[test]
    fn options_and_sugeno_round_trip() {
        let mut f = Fis::paper_default();
        f.and_method = AndMethod::Prod;
        f.or_method = OrMethod::Probor;
        f.imp_method = ImpMethod::Prod;
        f.agg_method = AggMethod::Sum;
        f.defuzz_method = Defuzz::Lom;
        f.resolution = 333;
        f.rules[0].weight = 0.5;
        f.rules[1].connective = Connective::Or;
        f.rules[2].antecedent = vec![0, -4];
        f.rules[3].antecedent = vec![0, 0];
        f.rules[4].consequent = vec![-2];
        f.inputs[0].mfs[0] = Mf::new("L", MfKind::Gauss2mf, vec![0.01, -0.1, 0.02, -0.08]);
        f.inputs[0].mfs[1] = Mf::new("M", MfKind::Dsigmf, vec![100.0, -0.06, 100.0, -0.02]);
        f.inputs[1].mfs[0] = Mf::new("P", MfKind::Psigmf, vec![-2000.0, -0.003, 100.0, -0.01]);
        f.validate().unwrap();
        let back = from_fll_str(&to_fll_string(&f).unwrap(), "t.fll").unwrap();
        assert_eq!(back, f);

        let mut s = f.clone();
        s.kind = FisType::Sugeno;
        s.defuzz_method = Defuzz::Wtaver;
        s.resolution = DEFAULT_RESOLUTION;
        s.rules[4].consequent = vec![2];
        s.outputs[0].mfs = (0..5)
            .map(|i| {
                Mf::new(
                    format!("c{i}"),
                    MfKind::Constant,
                    vec![i as f64 * 0.5 - 1.0],
                )
            })
            .collect();
        s.outputs[0].mfs[4] = Mf::new("lin", MfKind::Linear, vec![2.0, 3.0, 0.5]);
        s.validate().unwrap();
        let back = from_fll_str(&to_fll_string(&s).unwrap(), "t.fll").unwrap();
        assert_eq!(back, s);
    }

    #[test]
    fn malformed_files_name_the_line() {
        let good = to_fll_string(&Fis::paper_default()).unwrap();
        let line_of = |pat: &str| good.lines().position(|l| l.contains(pat)).unwrap() + 1;
        let e = |t: String| from_fll_str(&t, "x.fll").unwrap_err().to_string();
        let l = line_of("rule: if error is NB and error_change is NB");
        let bad = good.replacen("error_change is NB then", "error_change is XX then", 1);
        let m = e(bad);
        assert!(
            m.starts_with(&format!("x.fll:{l}:")) && m.contains("XX"),
            "{m}"
        );
        let bad = good.replacen("error_change is NB then", "error_change is very NB then", 1);
        assert!(e(bad).starts_with(&format!("x.fll:{l}:")));
        let bad = good.replacen(
            "and error_change is NB then",
            "or error_change is NB and error is NS then",
            1,
        );
        assert!(e(bad).contains(&format!("x.fll:{l}:")));
        let l = line_of("range: -0.1 0.1");
        let m = e(good.replacen("range: -0.1 0.1", "range: 0.1 0.1", 1));
        assert!(
            m.starts_with(&format!("x.fll:{l}:")) && m.contains("empty range"),
            "{m}"
        );
        let l = line_of("term: NB Gaussian");
        let m = e(good.replacen("NB Gaussian", "NB Blob", 1));
        assert!(
            m.starts_with(&format!("x.fll:{l}:")) && m.contains("Blob"),
            "{m}"
        );
        let l = line_of("aggregation:");
        let m = e(good.replacen("aggregation: Maximum", "aggregation: EinsteinSum", 1));
        assert!(m.starts_with(&format!("x.fll:{l}:")), "{m}");
        assert!(e("Engine: x\n".into()).contains("InputVariable"));
    }
}
