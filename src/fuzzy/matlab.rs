//! MATLAB Fuzzy Logic Toolbox `.fis` text files (`readfis`/`writefis` format):
//! `[System]`, `[InputN]`, `[OutputN]`, `[Rules]`.
//!
//! Numbers are written in Rust's shortest round-trip form, so write-then-read is exact.
//! MATLAB keeps the output resolution outside the file (an `evalfis` option); a
//! resolution other than 101 is written as an extra `NumSamplePoints=` line in `[System]`,
//! which this reader understands.

use super::{
    AggMethod, AndMethod, Connective, DEFAULT_RESOLUTION, Defuzz, Fis, FisType, Hedge, ImpMethod,
    Mf, MfKind, OrMethod, Rule, SNorm, TNorm, Variable,
};
use crate::{Error, Result};
use std::fmt::Write;

fn fmt_nums(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The system as MATLAB's `.fis` format can hold it (MATLAB dialect), or an error naming
/// what it cannot hold: fuzzylite-only terms, heights, hedges, rule blocks, activation methods,
/// per-output aggregations or defuzzifiers that differ, hybrid or Tsukamoto outputs, the
/// nilpotent and normalised norms. A fuzzylite system gets MATLAB's 101 sample points.
pub fn matlab_form(fis: &Fis) -> Result<Fis> {
    let no = |m: String| Err(Error::input(format!("{} (.fis)", fis.name), m));
    if fis.dialect.is_matlab() {
        return Ok(fis.clone());
    }
    for v in fis.inputs.iter().chain(&fis.outputs) {
        for m in &v.mfs {
            if !m.kind.is_matlab() {
                return no(format!(
                    "term '{}' of '{}': {} is not supported by .fis",
                    m.name,
                    v.name,
                    m.kind.name()
                ));
            }
            if m.height != 1.0 {
                return no(format!(
                    "term '{}': a height is not supported by .fis",
                    m.name
                ));
            }
        }
    }
    if !fis.blocks.is_empty() || !fis.activation.is_general() {
        return no("several rule blocks or an activation method are not supported by .fis".into());
    }
    if fis.rules.iter().any(|r| !r.extra.is_empty()) {
        return no(
            "rules on output variables or naming an input twice are not supported by .fis".into(),
        );
    }
    let word_hedge = |h: &Vec<Vec<Hedge>>| h.iter().flatten().any(|h| h.octave_tenths().is_none());
    if fis
        .rules
        .iter()
        .any(|r| word_hedge(&r.hedges) || word_hedge(&r.consequent_hedges))
    {
        return no("hedges other than a lone 'not' are not supported by .fis".into());
    }
    let n = fis.outputs.len();
    let d0 = fis.output_defuzz(0);
    let a0 = fis.output_agg(0);
    let weighted = fis.output_is_weighted(0);
    for o in 0..n {
        if fis.output_defuzz(o) != d0 || (!weighted && fis.output_agg(o) != a0) {
            return no(
                "outputs with different defuzzifiers or aggregations are not supported by .fis"
                    .into(),
            );
        }
        let v = &fis.outputs[o];
        if weighted
            && (v.opts.tsukamoto == Some(true) || !v.mfs.iter().all(|m| m.kind.is_sugeno_output()))
        {
            return no(format!(
                "output '{}': Tsukamoto outputs are not supported by .fis",
                v.name
            ));
        }
        if !weighted && v.mfs.iter().any(|m| m.kind.is_sugeno_output()) {
            return no(format!(
                "output '{}': constant or linear terms of a Mamdani output are not supported by .fis",
                v.name
            ));
        }
        if weighted
            && fis
                .rules
                .iter()
                .any(|r| r.consequent.get(o).is_some_and(|&c| c < 0))
        {
            return no("a complemented Sugeno consequent is not supported by .fis".into());
        }
    }
    let norms_ok = fis.and_method != TNorm::NilpotentMinimum
        && fis.imp_method != TNorm::NilpotentMinimum
        && !matches!(
            fis.or_method,
            SNorm::NilpotentMaximum | SNorm::NormalizedSum
        )
        && (weighted || !matches!(a0, SNorm::NilpotentMaximum | SNorm::NormalizedSum));
    if !norms_ok {
        return no("the nilpotent and normalised norms are not supported by .fis".into());
    }
    let mut f = fis.clone();
    f.dialect = super::Dialect::Matlab;
    f.kind = if weighted {
        FisType::Sugeno
    } else {
        FisType::Mamdani
    };
    f.defuzz_method = d0;
    f.agg_method = if weighted { SNorm::Sum } else { a0 };
    if weighted {
        f.imp_method = TNorm::Prod;
    }
    f.resolution = DEFAULT_RESOLUTION;
    for v in f.inputs.iter_mut().chain(f.outputs.iter_mut()) {
        v.opts = Default::default();
    }
    Ok(f)
}

/// The system as `.fis` text.
pub fn to_fis_string(fis: &Fis) -> String {
    let mut s = String::new();
    let kind = match fis.kind {
        FisType::Mamdani => "mamdani",
        FisType::Sugeno => "sugeno",
    };
    let _ = writeln!(s, "[System]");
    let _ = writeln!(s, "Name='{}'", fis.name);
    let _ = writeln!(s, "Type='{kind}'");
    let _ = writeln!(s, "Version=2.0");
    let _ = writeln!(s, "NumInputs={}", fis.inputs.len());
    let _ = writeln!(s, "NumOutputs={}", fis.outputs.len());
    let _ = writeln!(s, "NumRules={}", fis.rules.len());
    let _ = writeln!(s, "AndMethod='{}'", and_name(fis.and_method));
    let _ = writeln!(s, "OrMethod='{}'", or_name(fis.or_method));
    let _ = writeln!(s, "ImpMethod='{}'", imp_name(fis.imp_method));
    let _ = writeln!(s, "AggMethod='{}'", agg_name(fis.agg_method));
    let _ = writeln!(s, "DefuzzMethod='{}'", defuzz_name(fis.defuzz_method));
    if fis.resolution != DEFAULT_RESOLUTION {
        let _ = writeln!(s, "NumSamplePoints={}", fis.resolution);
    }
    for (sect, vars) in [("Input", &fis.inputs), ("Output", &fis.outputs)] {
        for (i, v) in vars.iter().enumerate() {
            let _ = writeln!(s, "\n[{sect}{}]", i + 1);
            let _ = writeln!(s, "Name='{}'", v.name);
            let _ = writeln!(s, "Range=[{}]", fmt_nums(&v.range));
            let _ = writeln!(s, "NumMFs={}", v.mfs.len());
            for (k, mf) in v.mfs.iter().enumerate() {
                let _ = writeln!(
                    s,
                    "MF{}='{}':'{}',[{}]",
                    k + 1,
                    mf.name,
                    mf.kind.name(),
                    fmt_nums(&mf.params)
                );
            }
        }
    }
    let _ = writeln!(s, "\n[Rules]");
    // Octave's numeric hedges are written as its toolkit writes them (`2.30`).
    let index = |i: i32, h: Option<&Vec<Hedge>>| match h.and_then(|h| h.first()?.octave_tenths()) {
        Some(t) if i != 0 => format!("{}{}.{t:02}", if i < 0 { "-" } else { "" }, i.abs()),
        _ => i.to_string(),
    };
    for r in &fis.rules {
        let ante: Vec<String> = (r.antecedent.iter().enumerate())
            .map(|(k, &i)| index(i, r.hedges.get(k)))
            .collect();
        let cons: Vec<String> = (r.consequent.iter().enumerate())
            .map(|(k, &i)| index(i, r.consequent_hedges.get(k)))
            .collect();
        let c = match r.connective {
            Connective::And => 1,
            Connective::Or => 2,
        };
        let _ = writeln!(
            s,
            "{}, {} ({}) : {c}",
            ante.join(" "),
            cons.join(" "),
            r.weight
        );
    }
    s
}

pub(crate) fn and_name(m: AndMethod) -> &'static str {
    m.fis_name()
}
pub(crate) fn or_name(m: OrMethod) -> &'static str {
    m.fis_name()
}
pub(crate) fn imp_name(m: ImpMethod) -> &'static str {
    m.fis_name()
}
pub(crate) fn agg_name(m: AggMethod) -> &'static str {
    m.fis_name()
}
pub(crate) fn defuzz_name(m: Defuzz) -> &'static str {
    match m {
        Defuzz::Centroid => "centroid",
        Defuzz::Bisector => "bisector",
        Defuzz::Mom => "mom",
        Defuzz::Som => "som",
        Defuzz::Lom => "lom",
        Defuzz::Wtaver => "wtaver",
        Defuzz::Wtsum => "wtsum",
    }
}

#[derive(PartialEq, Clone, Copy)]
enum Section {
    None,
    System,
    Input(usize),
    Output(usize),
    Rules,
}

#[derive(Default)]
struct VarDraft {
    name: Option<String>,
    range: Option<[f64; 2]>,
    num_mfs: Option<(usize, usize)>,
    mfs: Vec<(usize, Mf, usize)>,
    line: usize,
}

/// Parses `.fis` text; `file` names the source in errors (`file:line: what was wrong`).
/// The result is not yet [`Fis::validate`]d beyond what the format itself implies
/// (counts, MF indices in rules).
///
/// Long on purpose (~300 lines): one pass over the lines of the three section kinds
/// (`[System]`, `[Input*]`/`[Output*]`, `[Rules]`), with MATLAB's keys and the line number for
/// every error in one place; split up, the format would be scattered.
pub fn from_fis_str(text: &str, file: &str) -> Result<Fis> {
    let perr = |line: usize, msg: String| Error::parse(file, line, msg);
    let mut sect = Section::None;
    let mut name = None;
    let mut kind = None;
    let (mut n_in, mut n_out, mut n_rules) = (None, None, None);
    let mut and_m = None;
    let mut or_m = None;
    let mut imp_m = None;
    let mut agg_m = None;
    let mut def_m = None;
    let mut resolution = DEFAULT_RESOLUTION;
    let mut inputs: Vec<VarDraft> = Vec::new();
    let mut outputs: Vec<VarDraft> = Vec::new();
    let mut rule_lines: Vec<(usize, &str)> = Vec::new();
    let mut seen_system = false;

    for (li, raw) in text.lines().enumerate() {
        let ln = li + 1;
        let line = raw.trim();
        if line.is_empty() || line.starts_with('%') || line.starts_with('#') {
            continue;
        }
        if line.starts_with('[') {
            let Some(h) = line.strip_prefix('[').and_then(|l| l.strip_suffix(']')) else {
                return Err(perr(ln, format!("bad section header '{line}'")));
            };
            sect = match h {
                "System" => {
                    seen_system = true;
                    Section::System
                }
                "Rules" => Section::Rules,
                _ => {
                    let (list, num) = if let Some(n) = h.strip_prefix("Input") {
                        (&mut inputs, n)
                    } else if let Some(n) = h.strip_prefix("Output") {
                        (&mut outputs, n)
                    } else {
                        return Err(perr(ln, format!("unknown section [{h}]")));
                    };
                    let k: usize = num
                        .parse()
                        .ok()
                        .filter(|&k| k >= 1)
                        .ok_or_else(|| perr(ln, format!("bad section number in [{h}]")))?;
                    if k != list.len() + 1 {
                        return Err(perr(
                            ln,
                            format!(
                                "section [{h}] out of order (expected number {})",
                                list.len() + 1
                            ),
                        ));
                    }
                    list.push(VarDraft {
                        line: ln,
                        ..Default::default()
                    });
                    if h.starts_with("Input") {
                        Section::Input(k - 1)
                    } else {
                        Section::Output(k - 1)
                    }
                }
            };
            continue;
        }
        if sect == Section::Rules {
            rule_lines.push((ln, line));
            continue;
        }
        let Some((key, val)) = line.split_once('=') else {
            return Err(perr(ln, format!("expected Key=Value, got '{line}'")));
        };
        let (key, val) = (key.trim(), val.trim());
        match sect {
            Section::None => {
                return Err(perr(ln, "content before the [System] section".into()));
            }
            Section::System => {
                let q = || {
                    unquote(val).ok_or_else(|| {
                        perr(ln, format!("{key}: expected a quoted string, got {val}"))
                    })
                };
                let count = || {
                    val.parse::<usize>()
                        .map_err(|_| perr(ln, format!("{key}: expected a count, got '{val}'")))
                };
                let unsupported = |v: &str| perr(ln, format!("unsupported {key} '{v}'"));
                match key {
                    "Name" => name = Some(q()?.to_string()),
                    "Type" => {
                        kind = Some(match q()? {
                            "mamdani" => FisType::Mamdani,
                            "sugeno" => FisType::Sugeno,
                            v => return Err(unsupported(v)),
                        })
                    }
                    "Version" => {}
                    "NumInputs" => n_in = Some(count()?),
                    "NumOutputs" => n_out = Some(count()?),
                    "NumRules" => n_rules = Some(count()?),
                    "NumSamplePoints" => resolution = count()?,
                    "AndMethod" => {
                        let v = q()?;
                        and_m = Some(TNorm::from_fis_name(v).ok_or_else(|| unsupported(v))?)
                    }
                    "OrMethod" => {
                        let v = q()?;
                        or_m = Some(SNorm::from_fis_name(v).ok_or_else(|| unsupported(v))?)
                    }
                    "ImpMethod" => {
                        let v = q()?;
                        imp_m = Some(TNorm::from_fis_name(v).ok_or_else(|| unsupported(v))?)
                    }
                    "AggMethod" => {
                        let v = q()?;
                        agg_m = Some(SNorm::from_fis_name(v).ok_or_else(|| unsupported(v))?)
                    }
                    "DefuzzMethod" => {
                        def_m = Some(match q()? {
                            "centroid" => Defuzz::Centroid,
                            "bisector" => Defuzz::Bisector,
                            "mom" => Defuzz::Mom,
                            "som" => Defuzz::Som,
                            "lom" => Defuzz::Lom,
                            "wtaver" => Defuzz::Wtaver,
                            "wtsum" => Defuzz::Wtsum,
                            v => return Err(unsupported(v)),
                        })
                    }
                    _ => return Err(perr(ln, format!("unknown [System] key '{key}'"))),
                }
            }
            Section::Input(k) | Section::Output(k) => {
                let v = if let Section::Input(_) = sect {
                    &mut inputs[k]
                } else {
                    &mut outputs[k]
                };
                match key {
                    "Name" => {
                        v.name = Some(
                            unquote(val)
                                .ok_or_else(|| {
                                    perr(ln, format!("Name: expected a quoted string, got {val}"))
                                })?
                                .to_string(),
                        )
                    }
                    "Range" => {
                        let r = bracket_nums(val).map_err(|m| perr(ln, format!("Range: {m}")))?;
                        if r.len() != 2 {
                            return Err(perr(
                                ln,
                                format!("Range needs 2 numbers, got {}", r.len()),
                            ));
                        }
                        if r[0] > r[1] {
                            return Err(perr(ln, format!("empty range [{} {}]", r[0], r[1])));
                        }
                        v.range = Some([r[0], r[1]]);
                    }
                    "NumMFs" => {
                        v.num_mfs = Some((
                            val.parse().map_err(|_| {
                                perr(ln, format!("NumMFs: expected a count, got '{val}'"))
                            })?,
                            ln,
                        ))
                    }
                    _ if key.starts_with("MF") => {
                        let idx: usize = key[2..]
                            .parse()
                            .map_err(|_| perr(ln, format!("bad MF key '{key}'")))?;
                        let mf = parse_mf(val).map_err(|m| perr(ln, m))?;
                        v.mfs.push((idx, mf, ln));
                    }
                    _ => return Err(perr(ln, format!("unknown key '{key}'"))),
                }
            }
            Section::Rules => unreachable!("handled above"),
        }
    }
    if !seen_system {
        return Err(perr(0, "no [System] section".into()));
    }
    let n_in = n_in.ok_or_else(|| perr(0, "[System] lacks NumInputs".into()))?;
    let n_out = n_out.ok_or_else(|| perr(0, "[System] lacks NumOutputs".into()))?;
    if inputs.len() != n_in {
        return Err(perr(
            0,
            format!("NumInputs={n_in} but {} [Input] sections", inputs.len()),
        ));
    }
    if outputs.len() != n_out {
        return Err(perr(
            0,
            format!("NumOutputs={n_out} but {} [Output] sections", outputs.len()),
        ));
    }
    let finish = |drafts: Vec<VarDraft>, what: &str| -> Result<Vec<Variable>> {
        let mut vars = Vec::new();
        for (i, d) in drafts.into_iter().enumerate() {
            let sect = format!("[{what}{}]", i + 1);
            let name = d
                .name
                .ok_or_else(|| perr(d.line, format!("{sect} lacks Name")))?;
            let range = d
                .range
                .ok_or_else(|| perr(d.line, format!("{sect} lacks Range")))?;
            let mut mfs = Vec::new();
            for (k, (idx, mf, ln)) in d.mfs.into_iter().enumerate() {
                if idx != k + 1 {
                    return Err(perr(
                        ln,
                        format!("MF{idx} out of order (expected MF{})", k + 1),
                    ));
                }
                mfs.push(mf);
            }
            if let Some((n, ln)) = d.num_mfs
                && n != mfs.len()
            {
                return Err(perr(ln, format!("NumMFs={n} but {} MF lines", mfs.len())));
            }
            vars.push(Variable::new(name, range, mfs));
        }
        Ok(vars)
    };
    let inputs = finish(inputs, "Input")?;
    let outputs = finish(outputs, "Output")?;
    let mut rules = Vec::new();
    for (ln, line) in rule_lines {
        let r = parse_rule(line, n_in, n_out, kind == Some(FisType::Sugeno))
            .map_err(|m| perr(ln, m))?;
        for (idx, vars, side) in [
            (&r.antecedent, &inputs, "input"),
            (&r.consequent, &outputs, "output"),
        ] {
            for (k, (&i, v)) in idx.iter().zip(vars).enumerate() {
                if i.unsigned_abs() as usize > v.mfs.len() {
                    return Err(perr(
                        ln,
                        format!(
                            "rule refers to MF {} of {side} {} '{}', which has only {}",
                            i.unsigned_abs(),
                            k + 1,
                            v.name,
                            v.mfs.len()
                        ),
                    ));
                }
            }
        }
        rules.push(r);
    }
    if let Some(n) = n_rules
        && n != rules.len()
    {
        return Err(perr(
            0,
            format!("NumRules={n} but {} rule lines", rules.len()),
        ));
    }
    let kind = kind.unwrap_or_default();
    let sugeno = kind == FisType::Sugeno;
    Ok(Fis {
        name: name.unwrap_or_default(),
        kind,
        and_method: and_m.unwrap_or_default(),
        or_method: or_m.unwrap_or_default(),
        imp_method: imp_m.unwrap_or(if sugeno {
            ImpMethod::Prod
        } else {
            ImpMethod::Min
        }),
        agg_method: agg_m.unwrap_or(if sugeno {
            AggMethod::Sum
        } else {
            AggMethod::Max
        }),
        defuzz_method: def_m.unwrap_or(if sugeno {
            Defuzz::Wtaver
        } else {
            Defuzz::Centroid
        }),
        resolution,
        inputs,
        outputs,
        rules,
        dialect: super::Dialect::Matlab,
        activation: super::Activation::General,
        blocks: Vec::new(),
    })
}

fn unquote(v: &str) -> Option<&str> {
    v.strip_prefix('\'')?.strip_suffix('\'')
}

fn bracket_nums(v: &str) -> std::result::Result<Vec<f64>, String> {
    let inner = v
        .trim()
        .strip_prefix('[')
        .and_then(|v| v.strip_suffix(']'))
        .ok_or_else(|| format!("expected [numbers], got '{v}'"))?;
    inner
        .split(|c: char| c.is_whitespace() || c == ',')
        .filter(|t| !t.is_empty())
        .map(|t| {
            t.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("'{t}' is not a finite number"))
        })
        .collect()
}

/// `'name':'kind',[p1 p2 ...]`, whitespace allowed around `:` and `,`.
fn parse_mf(v: &str) -> std::result::Result<Mf, String> {
    let bad = || format!("expected 'name':'type',[params], got '{v}'");
    let quoted = |s: &str| -> Option<(String, String)> {
        let s = s.trim_start().strip_prefix('\'')?;
        let (q, rest) = s.split_once('\'')?;
        Some((q.to_string(), rest.to_string()))
    };
    let (name, rest) = quoted(v).ok_or_else(bad)?;
    let rest = rest.trim_start().strip_prefix(':').ok_or_else(bad)?;
    let (kind, rest) = quoted(rest).ok_or_else(bad)?;
    let rest = rest.trim_start().strip_prefix(',').ok_or_else(bad)?;
    let kind = MfKind::from_name(kind.trim())
        .filter(|k| k.is_matlab())
        .ok_or_else(|| format!("unknown membership function type '{kind}'"))?;
    let params = bracket_nums(rest)?;
    let mf = Mf::new(name, kind, params);
    if let Some(n) = kind.n_params()
        && mf.params.len() != n
    {
        return Err(format!(
            "{} '{}' takes {n} parameters, got {}",
            kind.name(),
            mf.name,
            mf.params.len()
        ));
    }
    Ok(mf)
}

/// `a1 .. an, c1 .. cm (w) : k` with k = 1 (AND) or 2 (OR).
fn parse_rule(
    line: &str,
    n_in: usize,
    n_out: usize,
    sugeno: bool,
) -> std::result::Result<Rule, String> {
    // MATLAB's readfis reads the indices as numbers: `1.000` is 1. Octave's toolkit reads the
    // fraction as a hedge: `2.30` is MF 2 with hedge 3 (hundredths, as it rounds them).
    let ints = |s: &str| -> std::result::Result<Vec<(i32, u8)>, String> {
        s.split(|c: char| c.is_whitespace() || c == ',')
            .filter(|t| !t.is_empty())
            .map(|t| {
                let v = t
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite() && v.abs() < 1e6)
                    .ok_or_else(|| format!("rule: '{t}' is not an MF index"))?;
                let i = v.trunc();
                let tenths = (100.0 * (v.abs() - i.abs())).round();
                if tenths >= 100.0 {
                    return Err(format!("rule: '{t}' is not an MF index"));
                }
                Ok((i as i32, tenths as u8))
            })
            .collect()
    };
    let (left, conn) = line
        .rsplit_once(':')
        .ok_or_else(|| format!("rule '{line}': expected 'inputs, outputs (weight) : 1|2'"))?;
    let connective = match conn.trim().parse::<f64>() {
        Ok(1.0) => Connective::And,
        Ok(2.0) => Connective::Or,
        _ => {
            return Err(format!(
                "rule connective must be 1 (AND) or 2 (OR), got '{}'",
                conn.trim()
            ));
        }
    };
    let (left, w) = left.split_once('(').unwrap_or((left, "1)"));
    let w = w
        .trim()
        .strip_suffix(')')
        .ok_or_else(|| format!("rule '{line}': missing ')' after the weight"))?;
    let weight: f64 = w
        .trim()
        .parse()
        .map_err(|_| format!("rule weight '{w}' is not a number"))?;
    if !(0.0..=1.0).contains(&weight) {
        return Err(format!("rule weight {weight} is not in [0, 1]"));
    }
    let (antecedent, consequent) = match left.split_once(',') {
        Some((a, c)) => (ints(a)?, ints(c)?),
        None => {
            let all = ints(left)?;
            if all.len() != n_in + n_out {
                return Err(format!(
                    "rule has {} indices, expected {n_in} inputs + {n_out} outputs",
                    all.len()
                ));
            }
            (all[..n_in].to_vec(), all[n_in..].to_vec())
        }
    };
    let hedges = |v: &[(i32, u8)], root: bool| -> Vec<Vec<Hedge>> {
        if v.iter().all(|&(i, t)| t == 0 || i == 0) {
            return Vec::new();
        }
        v.iter()
            .map(|&(i, t)| match (i, t) {
                (0, _) | (_, 0) => vec![],
                _ if root => vec![Hedge::Root(t)],
                _ => vec![Hedge::Power(t)],
            })
            .collect()
    };
    let (a_hedges, c_hedges) = (hedges(&antecedent, false), hedges(&consequent, sugeno));
    let antecedent: Vec<i32> = antecedent.iter().map(|p| p.0).collect();
    let consequent: Vec<i32> = consequent.iter().map(|p| p.0).collect();
    if antecedent.len() != n_in {
        return Err(format!(
            "rule has {} input indices, expected {n_in}",
            antecedent.len()
        ));
    }
    if consequent.len() != n_out {
        return Err(format!(
            "rule has {} output indices, expected {n_out}",
            consequent.len()
        ));
    }
    Ok(Rule {
        antecedent,
        consequent,
        weight,
        connective,
        hedges: a_hedges,
        consequent_hedges: c_hedges,
        block: 0,
        extra: Vec::new(),
    })
}

#[cfg(test)]
#[path = "matlab_tests.rs"]
mod tests;
