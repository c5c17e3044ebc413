//! A general Mamdani (and Sugeno) fuzzy inference engine, numerically following MATLAB's
//! Fuzzy Logic Toolbox (`evalfis`), with `.fis` and fuzzylite `.fll` input/output.
//!
//! - [`Fis`] is the editable description (serde: a file or inline in a scenario, see
//!   `scenario::FuzzyConfig` and `sim::load_fis`).
//! - [`Fis::compile`] builds an [`Evaluator`]: output-MF tables sampled on the output grid,
//!   rules flattened and grouped; [`Evaluator::eval`] then allocates nothing.
//!
//! Conventions (all MATLAB's):
//! - inputs outside an input's range are clamped to the range before evaluation;
//! - rule indices are 1-based MF numbers, negative for NOT (`1 - mu`), 0 for don't care
//!   (a don't-care term is left out of the AND/OR);
//! - a rule's firing strength is its AND/OR of the antecedent terms times its weight;
//! - a Mamdani output is sampled on `resolution` evenly spaced points including both ends
//!   of its range (MATLAB's default 101);
//! - when no rule fires for an output (its aggregated set is zero everywhere, or the Sugeno
//!   weights sum to zero), the crisp output is the midpoint of the output range.

pub mod fll;
pub mod matlab;
pub mod mf;

pub use mf::{Mf, MfKind};

use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Mamdani (fuzzy output sets, defuzzified) or Sugeno (constant/linear outputs, weighted).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum FisType {
    /// Output sets clipped/scaled by the rule strengths, aggregated and defuzzified.
    #[default]
    Mamdani,
    /// Outputs are the weighted average (or sum) of the rules' constant/linear values.
    Sugeno,
}

/// AND method (t-norm). MATLAB `AndMethod`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum AndMethod {
    /// `min(a, b)`.
    #[default]
    Min,
    /// `a * b`.
    Prod,
}

/// OR method (s-norm). MATLAB `OrMethod`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum OrMethod {
    /// `max(a, b)`.
    #[default]
    Max,
    /// Probabilistic OR `a + b - a b`.
    Probor,
}

/// Implication method: how a rule's strength `w` shapes its output set. MATLAB `ImpMethod`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum ImpMethod {
    /// Clip: `min(w, mu(x))`.
    #[default]
    Min,
    /// Scale: `w * mu(x)`.
    Prod,
}

/// Aggregation of the rules' output sets. MATLAB `AggMethod`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum AggMethod {
    /// Pointwise maximum.
    #[default]
    Max,
    /// Pointwise sum (may exceed 1).
    Sum,
    /// Pointwise probabilistic OR.
    Probor,
}

/// Defuzzification. MATLAB `DefuzzMethod` (as `defuzz.m`, on the sampled output grid).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Defuzz {
    /// `sum(x mu) / sum(mu)`.
    #[default]
    Centroid,
    /// First grid point where the running sum of `mu` reaches half the total.
    Bisector,
    /// Mean of the grid points where `mu` is maximal.
    Mom,
    /// Of the grid points where `mu` is maximal, the one smallest in absolute value
    /// (MATLAB's definition; fuzzylite's SmallestOfMaximum takes the smallest `x`).
    Som,
    /// Of the grid points where `mu` is maximal, the one largest in absolute value (MATLAB).
    Lom,
    /// Sugeno: `sum(w z) / sum(w)`.
    Wtaver,
    /// Sugeno: `sum(w z)`.
    Wtsum,
}

impl Defuzz {
    /// True for the Sugeno methods.
    pub fn is_sugeno(self) -> bool {
        matches!(self, Defuzz::Wtaver | Defuzz::Wtsum)
    }
}

/// How a rule combines its antecedent terms. MATLAB rule connective 1 (AND) / 2 (OR).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Connective {
    /// Combine with the system's [`AndMethod`].
    #[default]
    And,
    /// Combine with the system's [`OrMethod`].
    Or,
}

/// An input or output variable: a name, a range `[lo, hi]` (lo < hi) and its sets.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Variable {
    /// Variable name (e.g. `"error"`).
    pub name: String,
    /// `[lo, hi]`, in the variable's units; inputs are clamped to it, outputs sampled on it.
    pub range: [f64; 2],
    /// Membership functions; rules refer to them by 1-based position.
    pub mfs: Vec<Mf>,
}

impl Variable {
    /// A variable from its parts.
    pub fn new(name: impl Into<String>, range: [f64; 2], mfs: Vec<Mf>) -> Self {
        Variable {
            name: name.into(),
            range,
            mfs,
        }
    }
}

fn one() -> f64 {
    1.0
}
fn is_one(w: &f64) -> bool {
    *w == 1.0
}
fn is_and(c: &Connective) -> bool {
    *c == Connective::And
}

/// One IF-THEN rule in MATLAB's numeric form.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rule {
    /// One entry per input: 1-based MF index, negative for NOT, 0 for don't care.
    pub antecedent: Vec<i32>,
    /// One entry per output: 1-based MF index, negative for NOT (Mamdani), 0 for no effect.
    pub consequent: Vec<i32>,
    /// Weight in [0, 1] multiplying the firing strength (default 1).
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub weight: f64,
    /// AND or OR of the antecedent terms (default AND).
    #[serde(default, skip_serializing_if = "is_and")]
    pub connective: Connective,
}

impl Rule {
    /// An AND rule of weight 1.
    pub fn new(antecedent: Vec<i32>, consequent: Vec<i32>) -> Self {
        Rule {
            antecedent,
            consequent,
            weight: 1.0,
            connective: Connective::And,
        }
    }
}

/// MATLAB's default number of output sample points.
pub const DEFAULT_RESOLUTION: usize = 101;

fn default_resolution() -> usize {
    DEFAULT_RESOLUTION
}

/// A fuzzy inference system: the editable description. Compile it to evaluate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fis {
    /// System name.
    pub name: String,
    /// Mamdani or Sugeno.
    #[serde(rename = "type", default)]
    pub kind: FisType,
    /// AND method.
    #[serde(default)]
    pub and_method: AndMethod,
    /// OR method.
    #[serde(default)]
    pub or_method: OrMethod,
    /// Implication (Mamdani).
    #[serde(default)]
    pub imp_method: ImpMethod,
    /// Aggregation (Mamdani).
    #[serde(default)]
    pub agg_method: AggMethod,
    /// Defuzzification: centroid/bisector/mom/som/lom (Mamdani) or wtaver/wtsum (Sugeno).
    #[serde(default)]
    pub defuzz_method: Defuzz,
    /// Number of output sample points, both range ends included (Mamdani; >= 2; default 101).
    #[serde(default = "default_resolution")]
    pub resolution: usize,
    /// Inputs, in the order [`Evaluator::eval`] takes them.
    pub inputs: Vec<Variable>,
    /// Outputs, in the order [`Evaluator::eval`] fills them.
    pub outputs: Vec<Variable>,
    /// The rule base.
    pub rules: Vec<Rule>,
}

impl Fis {
    /// Variable `k` counting the inputs first, then the outputs.
    pub fn variable(&self, k: usize) -> Option<&Variable> {
        let n = self.inputs.len();
        if k < n {
            self.inputs.get(k)
        } else {
            self.outputs.get(k - n)
        }
    }

    /// Variable `k` (inputs first, then outputs), mutable.
    pub fn variable_mut(&mut self, k: usize) -> Option<&mut Variable> {
        let n = self.inputs.len();
        if k < n {
            self.inputs.get_mut(k)
        } else {
            self.outputs.get_mut(k - n)
        }
    }

    /// Adds a set to variable `k` (inputs first, then outputs): a `trimf` centred on the
    /// universe, a quarter of it wide at the feet, named `S1`, `S2`, ... (the first free name).
    /// Rules are unchanged. Returns the new set's 1-based index.
    pub fn add_mf(&mut self, k: usize) -> Option<usize> {
        let v = self.variable_mut(k)?;
        let [lo, hi] = v.range;
        let (c, h) = (0.5 * (lo + hi), 0.125 * (hi - lo));
        let name = (1..)
            .map(|i| format!("S{i}"))
            .find(|n| v.mfs.iter().all(|m| &m.name != n))?;
        v.mfs
            .push(Mf::new(name, MfKind::Trimf, vec![c - h, c, c + h]));
        Some(v.mfs.len())
    }

    /// Removes set `m` (0-based) of variable `k` (inputs first, then outputs). The rules that
    /// use it (also as NOT) are removed and the later sets' indices in the others renumbered,
    /// so the rule base stays valid. Returns how many rules were removed, or None when there
    /// is no such set.
    pub fn remove_mf(&mut self, k: usize, m: usize) -> Option<usize> {
        let n_in = self.inputs.len();
        let v = self.variable_mut(k)?;
        if m >= v.mfs.len() {
            return None;
        }
        v.mfs.remove(m);
        let idx = m as i32 + 1;
        let before = self.rules.len();
        fn slot(r: &mut Rule, k: usize, n_in: usize) -> Option<&mut i32> {
            if k < n_in {
                r.antecedent.get_mut(k)
            } else {
                r.consequent.get_mut(k - n_in)
            }
        }
        self.rules
            .retain_mut(|r| slot(r, k, n_in).is_none_or(|v| v.abs() != idx));
        for r in &mut self.rules {
            if let Some(v) = slot(r, k, n_in)
                && v.abs() > idx
            {
                *v -= v.signum();
            }
        }
        Some(before - self.rules.len())
    }

    /// The paper's default regulator with the placeholder ranges of PAPER-NOTES:
    /// `error` in [-0.1, 0.1] rad, `error_change` in [-0.005, 0.005] rad per sample,
    /// output `du` in [-1, 1]. See [`Fis::pd_like`].
    pub fn paper_default() -> Fis {
        Fis::pd_like("paper-regulator", [-0.1, 0.1], [-0.005, 0.005], [-1.0, 1.0])
    }

    /// A Mamdani PD-like regulator: inputs `error` (range `e`) and `error_change` (range `de`),
    /// output `du` (range `u`); five evenly spaced `gaussmf` sets NB NS ZE PS PB on each
    /// (centres at the ends, quarter points and middle; sigma such that neighbours cross at
    /// 0.5); 25 rules `error is i and error_change is j then du is clamp(i + j - 2)`
    /// (0 = NB .. 4 = PB), so positive error and error change give positive output;
    /// min AND, min implication, max aggregation, centroid, 101 points.
    pub fn pd_like(name: &str, e: [f64; 2], de: [f64; 2], u: [f64; 2]) -> Fis {
        const NAMES: [&str; 5] = ["NB", "NS", "ZE", "PS", "PB"];
        let var = |vname: &str, r: [f64; 2]| {
            let d = (r[1] - r[0]) / 4.0;
            // exp(-(d/2)^2 / (2 s^2)) = 0.5  =>  s = d / (2 sqrt(2 ln 2))
            let sigma = d / (2.0 * (2.0 * std::f64::consts::LN_2).sqrt());
            let (mid, half) = (0.5 * (r[0] + r[1]), 0.5 * (r[1] - r[0]));
            let mfs = (0..5)
                .map(|i| Mf::gauss(NAMES[i], sigma, mid + half * (i as f64 - 2.0) / 2.0))
                .collect();
            Variable::new(vname, r, mfs)
        };
        let mut rules = Vec::with_capacity(25);
        for i in 0..5i32 {
            for j in 0..5i32 {
                let o = (i + j - 2).clamp(0, 4);
                rules.push(Rule::new(vec![i + 1, j + 1], vec![o + 1]));
            }
        }
        Fis {
            name: name.to_string(),
            kind: FisType::Mamdani,
            and_method: AndMethod::Min,
            or_method: OrMethod::Max,
            imp_method: ImpMethod::Min,
            agg_method: AggMethod::Max,
            defuzz_method: Defuzz::Centroid,
            resolution: DEFAULT_RESOLUTION,
            inputs: vec![var("error", e), var("error_change", de)],
            outputs: vec![var("du", u)],
            rules,
        }
    }

    /// Checks everything evaluation relies on: at least one input and output, non-empty
    /// finite ranges, MF parameters, rule sizes and MF indices, weights in [0, 1],
    /// resolution >= 2, and that the MF kinds and defuzzifier fit the system type.
    pub fn validate(&self) -> Result<()> {
        let bad = |what: String, msg: String| Err(Error::input(what, msg));
        if self.inputs.is_empty() {
            return bad(
                self.name.clone(),
                "a system needs at least one input".into(),
            );
        }
        if self.outputs.is_empty() {
            return bad(
                self.name.clone(),
                "a system needs at least one output".into(),
            );
        }
        if self.kind == FisType::Mamdani && self.resolution < 2 {
            return bad(
                self.name.clone(),
                format!("resolution must be at least 2, got {}", self.resolution),
            );
        }
        let sugeno = self.kind == FisType::Sugeno;
        if sugeno != self.defuzz_method.is_sugeno() {
            return bad(
                self.name.clone(),
                format!(
                    "defuzzification {:?} does not fit a {:?} system",
                    self.defuzz_method, self.kind
                )
                .to_lowercase(),
            );
        }
        for (is_out, vars) in [(false, &self.inputs), (true, &self.outputs)] {
            for (vi, v) in vars.iter().enumerate() {
                let what = format!(
                    "{} {} '{}'",
                    if is_out { "output" } else { "input" },
                    vi + 1,
                    v.name
                );
                let [lo, hi] = v.range;
                if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                    return bad(what, format!("empty or invalid range [{lo}, {hi}]"));
                }
                if v.mfs.is_empty() {
                    return bad(what, "has no membership functions".into());
                }
                for mf in &v.mfs {
                    if let Some(msg) = mf.check(self.inputs.len()) {
                        return bad(what, msg);
                    }
                    let so = mf.kind.is_sugeno_output();
                    if so && !(is_out && sugeno) {
                        return bad(
                            what,
                            format!("'{}' is {}: Sugeno outputs only", mf.name, mf.kind.name()),
                        );
                    }
                    if is_out && sugeno && !so {
                        return bad(
                            what,
                            format!(
                                "'{}': a Sugeno output needs constant or linear terms",
                                mf.name
                            ),
                        );
                    }
                }
            }
        }
        for (ri, r) in self.rules.iter().enumerate() {
            let what = format!("rule {}", ri + 1);
            if r.antecedent.len() != self.inputs.len() {
                return bad(
                    what,
                    format!(
                        "has {} antecedent entries for {} inputs",
                        r.antecedent.len(),
                        self.inputs.len()
                    ),
                );
            }
            if r.consequent.len() != self.outputs.len() {
                return bad(
                    what,
                    format!(
                        "has {} consequent entries for {} outputs",
                        r.consequent.len(),
                        self.outputs.len()
                    ),
                );
            }
            if !(0.0..=1.0).contains(&r.weight) {
                return bad(what, format!("weight {} is not in [0, 1]", r.weight));
            }
            for (idx, vars, side) in [
                (&r.antecedent, &self.inputs, "input"),
                (&r.consequent, &self.outputs, "output"),
            ] {
                for (k, (&i, v)) in idx.iter().zip(vars.iter()).enumerate() {
                    if i.unsigned_abs() as usize > v.mfs.len() {
                        return bad(
                            what,
                            format!(
                                "refers to MF {} of {side} {} '{}', which has {}",
                                i.unsigned_abs(),
                                k + 1,
                                v.name,
                                v.mfs.len()
                            ),
                        );
                    }
                    if side == "output" && sugeno && i < 0 {
                        return bad(what, "NOT in a Sugeno consequent is not supported".into());
                    }
                }
            }
        }
        Ok(())
    }

    /// Validates and builds the evaluator (tables on the output grid, flattened rules).
    pub fn compile(&self) -> Result<Evaluator> {
        self.validate()?;
        Ok(Evaluator::build(self))
    }

    /// Reads a system by extension: `.fis` (MATLAB), `.fll` (fuzzylite), `.toml`, `.json`
    /// (this type's serde form). The result is validated.
    pub fn load(path: impl AsRef<Path>) -> Result<Fis> {
        let path = path.as_ref();
        let p = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: p.clone(),
            source,
        })?;
        let fis = match ext(path).as_str() {
            "fis" => matlab::from_fis_str(&text, &p)?,
            "fll" => fll::from_fll_str(&text, &p)?,
            "toml" => toml::from_str(&text).map_err(|e| Error::input(&p, e.to_string()))?,
            "json" => serde_json::from_str(&text).map_err(|e| Error::input(&p, e.to_string()))?,
            other => return Err(unknown_ext(&p, other)),
        };
        fis.validate().map_err(|e| match e {
            Error::Input { what, msg } => Error::input(format!("{p}: {what}"), msg),
            e => e,
        })?;
        Ok(fis)
    }

    /// Writes the system in the format its extension names (see [`Fis::load`]).
    pub fn save(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        let p = path.display().to_string();
        self.validate()?;
        let text = match ext(path).as_str() {
            "fis" => matlab::to_fis_string(self),
            "fll" => fll::to_fll_string(self)?,
            "toml" => toml::to_string(self).map_err(|e| Error::input(&p, e.to_string()))?,
            "json" => {
                serde_json::to_string_pretty(self).map_err(|e| Error::input(&p, e.to_string()))?
            }
            other => return Err(unknown_ext(&p, other)),
        };
        std::fs::write(path, text).map_err(|source| Error::Io { path: p, source })
    }
}

fn ext(path: &Path) -> String {
    path.extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase()
}

fn unknown_ext(p: &str, e: &str) -> Error {
    Error::input(
        p,
        format!("unknown extension '{e}' (expected .fis, .fll, .toml or .json)"),
    )
}

/// A rule flattened for evaluation.
#[derive(Clone, Debug)]
struct CRule {
    /// Range into `Evaluator::terms`.
    start: u32,
    end: u32,
    or: bool,
    weight: f64,
}

/// One output set a rule (or a group of rules) feeds.
#[derive(Clone, Debug)]
struct Target {
    /// Output index.
    out: u32,
    /// Offset of the sampled (possibly complemented) MF table in `Evaluator::tables`.
    table: u32,
    /// Sugeno: the output term.
    term: u32,
}

/// The compiled system plus its scratch space: build with [`Fis::compile`], then call
/// [`Evaluator::eval`] as often as needed; nothing is allocated per call.
///
/// After each `eval` the inspection accessors ([`Evaluator::rule_strengths`],
/// [`Evaluator::aggregated`], [`Evaluator::implied_set`]) describe that evaluation.
#[derive(Clone, Debug)]
pub struct Evaluator {
    fis: Fis,
    n: usize,
    /// Output grids, `n` points each, output-major.
    grids: Vec<f64>,
    /// Sampled output MF tables (`n` points each); plain tables first, then complements.
    tables: Vec<f64>,
    /// Offset of each input's first MF in `mu`.
    mu_off: Vec<u32>,
    /// Antecedent terms: (index into `mu`, negated).
    terms: Vec<(u32, bool)>,
    rules: Vec<CRule>,
    /// Per rule, its targets (range into `targets`).
    rule_targets: Vec<(u32, u32)>,
    targets: Vec<Target>,
    /// Max aggregation: distinct targets and, per rule target, which group it maps to.
    groups: Vec<Target>,
    target_group: Vec<u32>,
    // scratch
    x: Vec<f64>,
    mu: Vec<f64>,
    strength: Vec<f64>,
    group_strength: Vec<f64>,
    agg: Vec<f64>,
}

impl Evaluator {
    /// Compiles `fis` (~120 lines: sample every output MF on the grid, flatten and group the
    /// rules; one place so that the evaluation's layout is read in one go).
    fn build(fis: &Fis) -> Evaluator {
        let n = if fis.kind == FisType::Mamdani {
            fis.resolution
        } else {
            0
        };
        let mut grids = Vec::with_capacity(n * fis.outputs.len());
        for o in &fis.outputs {
            let [lo, hi] = o.range;
            for k in 0..n {
                // linspace(lo, hi, n), last point exactly hi
                let x = if k + 1 == n {
                    hi
                } else {
                    lo + (hi - lo) * k as f64 / (n - 1) as f64
                };
                grids.push(x);
            }
        }
        // table offsets: per output, per MF, plain; then complements
        let mut tables = Vec::new();
        let mut plain_off = Vec::new();
        for (oi, o) in fis.outputs.iter().enumerate() {
            let mut offs = Vec::new();
            for mf in &o.mfs {
                offs.push(tables.len() as u32);
                for k in 0..n {
                    tables.push(mf.eval(grids[oi * n + k]));
                }
            }
            plain_off.push(offs);
        }
        let mut comp_off = Vec::new();
        for offs in &plain_off {
            let mut c = Vec::new();
            for &off in offs {
                c.push(tables.len() as u32);
                for k in 0..n {
                    let v = 1.0 - tables[off as usize + k];
                    tables.push(v);
                }
            }
            comp_off.push(c);
        }
        let mut mu_off = Vec::new();
        let mut n_mu = 0u32;
        for i in &fis.inputs {
            mu_off.push(n_mu);
            n_mu += i.mfs.len() as u32;
        }
        let mut terms = Vec::new();
        let mut rules = Vec::new();
        let mut rule_targets = Vec::new();
        let mut targets: Vec<Target> = Vec::new();
        for r in &fis.rules {
            let start = terms.len() as u32;
            for (ii, &a) in r.antecedent.iter().enumerate() {
                if a != 0 {
                    terms.push((mu_off[ii] + a.unsigned_abs() - 1, a < 0));
                }
            }
            rules.push(CRule {
                start,
                end: terms.len() as u32,
                or: r.connective == Connective::Or,
                weight: r.weight,
            });
            let ts = targets.len() as u32;
            for (oi, &c) in r.consequent.iter().enumerate() {
                if c != 0 {
                    let m = c.unsigned_abs() as usize - 1;
                    let table = if n == 0 {
                        0
                    } else if c > 0 {
                        plain_off[oi][m]
                    } else {
                        comp_off[oi][m]
                    };
                    targets.push(Target {
                        out: oi as u32,
                        table,
                        term: m as u32,
                    });
                }
            }
            rule_targets.push((ts, targets.len() as u32));
        }
        let mut groups: Vec<Target> = Vec::new();
        let mut target_group = Vec::with_capacity(targets.len());
        for t in &targets {
            let g = match groups
                .iter()
                .position(|g| g.out == t.out && g.table == t.table)
            {
                Some(g) => g,
                None => {
                    groups.push(t.clone());
                    groups.len() - 1
                }
            };
            target_group.push(g as u32);
        }
        Evaluator {
            fis: fis.clone(),
            n,
            agg: vec![0.0; n * fis.outputs.len()],
            grids,
            tables,
            mu: vec![0.0; n_mu as usize],
            mu_off,
            terms,
            strength: vec![0.0; rules.len()],
            rules,
            rule_targets,
            group_strength: vec![0.0; groups.len()],
            groups,
            target_group,
            targets,
            x: vec![0.0; fis.inputs.len()],
        }
    }

    /// The system this evaluator was compiled from.
    pub fn fis(&self) -> &Fis {
        &self.fis
    }

    /// Number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.fis.inputs.len()
    }

    /// Number of outputs.
    pub fn n_outputs(&self) -> usize {
        self.fis.outputs.len()
    }

    /// Evaluates the system: `inputs` (one per input, clamped to each range) to `outputs`
    /// (one per output). Errors on wrong lengths or non-finite inputs; never yields NaN.
    /// An output no rule fires for is the midpoint of its range.
    pub fn eval(&mut self, inputs: &[f64], outputs: &mut [f64]) -> Result<()> {
        if inputs.len() != self.fis.inputs.len() || outputs.len() != self.fis.outputs.len() {
            return Err(Error::input(
                "fuzzy eval",
                format!(
                    "system '{}' takes {} inputs and {} outputs, got {} and {}",
                    self.fis.name,
                    self.fis.inputs.len(),
                    self.fis.outputs.len(),
                    inputs.len(),
                    outputs.len()
                ),
            ));
        }
        if let Some(i) = inputs.iter().position(|x| !x.is_finite()) {
            return Err(Error::input(
                "fuzzy eval",
                format!("input {} is not finite", i + 1),
            ));
        }
        self.fire(inputs);
        match self.fis.kind {
            FisType::Mamdani => self.mamdani(outputs),
            FisType::Sugeno => self.sugeno(outputs),
        }
        Ok(())
    }

    /// Convenience for single-output systems: the crisp output for `inputs`.
    pub fn eval1(&mut self, inputs: &[f64]) -> Result<f64> {
        let mut o = [0.0];
        self.eval(inputs, &mut o)?;
        Ok(o[0])
    }

    /// Memberships of the clamped inputs and the rule strengths.
    fn fire(&mut self, inputs: &[f64]) {
        for (ii, (var, &x)) in self.fis.inputs.iter().zip(inputs).enumerate() {
            let x = x.clamp(var.range[0], var.range[1]);
            self.x[ii] = x;
            let off = self.mu_off[ii] as usize;
            for (k, mf) in var.mfs.iter().enumerate() {
                self.mu[off + k] = mf.eval(x);
            }
        }
        let and_prod = self.fis.and_method == AndMethod::Prod;
        let or_probor = self.fis.or_method == OrMethod::Probor;
        for (ri, r) in self.rules.iter().enumerate() {
            let ts = &self.terms[r.start as usize..r.end as usize];
            let mut w: f64 = if r.or { 0.0 } else { 1.0 };
            for &(m, neg) in ts {
                let v = self.mu[m as usize];
                let v = if neg { 1.0 - v } else { v };
                w = match (r.or, and_prod, or_probor) {
                    (false, false, _) => w.min(v),
                    (false, true, _) => w * v,
                    (true, _, false) => w.max(v),
                    (true, _, true) => w + v - w * v,
                };
            }
            // An OR rule with only don't-cares fires 0, an AND one fires 1 (MATLAB).
            self.strength[ri] = w * r.weight;
        }
    }

    fn mamdani(&mut self, outputs: &mut [f64]) {
        let n = self.n;
        self.agg.fill(0.0);
        let imp_prod = self.fis.imp_method == ImpMethod::Prod;
        match self.fis.agg_method {
            AggMethod::Max => {
                // imp is monotone in w, so max over rules of imp(w_r, mu) = imp(max w_r, mu):
                // one pass per distinct consequent set instead of one per rule.
                self.group_strength.fill(0.0);
                for (ri, &(a, b)) in self.rule_targets.iter().enumerate() {
                    let w = self.strength[ri];
                    for t in a..b {
                        let g = self.target_group[t as usize] as usize;
                        if w > self.group_strength[g] {
                            self.group_strength[g] = w;
                        }
                    }
                }
                for (g, t) in self.groups.iter().enumerate() {
                    let w = self.group_strength[g];
                    if w <= 0.0 {
                        continue;
                    }
                    let tab = &self.tables[t.table as usize..t.table as usize + n];
                    let agg = &mut self.agg[t.out as usize * n..(t.out as usize + 1) * n];
                    if imp_prod {
                        for (a, &m) in agg.iter_mut().zip(tab) {
                            let v = w * m;
                            *a = if v > *a { v } else { *a };
                        }
                    } else {
                        for (a, &m) in agg.iter_mut().zip(tab) {
                            let v = if m < w { m } else { w };
                            *a = if v > *a { v } else { *a };
                        }
                    }
                }
            }
            method => {
                let probor = method == AggMethod::Probor;
                for (ri, &(a, b)) in self.rule_targets.iter().enumerate() {
                    let w = self.strength[ri];
                    if w <= 0.0 {
                        continue;
                    }
                    for t in &self.targets[a as usize..b as usize] {
                        let tab = &self.tables[t.table as usize..t.table as usize + n];
                        let agg = &mut self.agg[t.out as usize * n..(t.out as usize + 1) * n];
                        for (a, &m) in agg.iter_mut().zip(tab) {
                            let v = if imp_prod { w * m } else { m.min(w) };
                            *a = if probor { *a + v - *a * v } else { *a + v };
                        }
                    }
                }
            }
        }
        for (oi, out) in outputs.iter_mut().enumerate() {
            let x = &self.grids[oi * n..(oi + 1) * n];
            let mu = &self.agg[oi * n..(oi + 1) * n];
            let [lo, hi] = self.fis.outputs[oi].range;
            *out = defuzz(self.fis.defuzz_method, x, mu).unwrap_or(0.5 * (lo + hi));
        }
    }

    fn sugeno(&mut self, outputs: &mut [f64]) {
        for (oi, out) in outputs.iter_mut().enumerate() {
            let var = &self.fis.outputs[oi];
            let (mut sw, mut swz) = (0.0, 0.0);
            for (ri, &(a, b)) in self.rule_targets.iter().enumerate() {
                let w = self.strength[ri];
                for t in &self.targets[a as usize..b as usize] {
                    if t.out as usize == oi {
                        let z = var.mfs[t.term as usize].sugeno_value(&self.x);
                        sw += w;
                        swz += w * z;
                    }
                }
            }
            let [lo, hi] = var.range;
            *out = match self.fis.defuzz_method {
                Defuzz::Wtsum => swz,
                _ if sw > 0.0 => swz / sw,
                _ => 0.5 * (lo + hi),
            };
        }
    }

    /// Firing strength of every rule (AND/OR of its terms times its weight), from the last
    /// [`Evaluator::eval`].
    pub fn rule_strengths(&self) -> &[f64] {
        &self.strength
    }

    /// The inputs of the last evaluation after clamping to their ranges.
    pub fn clamped_inputs(&self) -> &[f64] {
        &self.x
    }

    /// The sample points of output `o`'s range (Mamdani; empty for Sugeno or a bad index).
    pub fn grid(&self, o: usize) -> &[f64] {
        self.grids.get(o * self.n..(o + 1) * self.n).unwrap_or(&[])
    }

    /// The aggregated output set of output `o` on [`Evaluator::grid`], from the last eval
    /// (Mamdani; empty for Sugeno or a bad index).
    pub fn aggregated(&self, o: usize) -> &[f64] {
        self.agg.get(o * self.n..(o + 1) * self.n).unwrap_or(&[])
    }

    /// The sampled output set `m` (0-based) of output `o` on [`Evaluator::grid`]
    /// (Mamdani; empty for Sugeno or bad indices).
    pub fn output_mf(&self, o: usize, m: usize) -> &[f64] {
        let Some(var) = self.fis.outputs.get(o) else {
            return &[];
        };
        if m >= var.mfs.len() || self.n == 0 {
            return &[];
        }
        let before: usize = self.fis.outputs[..o].iter().map(|v| v.mfs.len()).sum();
        let off = (before + m) * self.n;
        &self.tables[off..off + self.n]
    }

    /// Rule `r`'s implied (clipped or scaled) set for output `o` from the last eval, written
    /// to `out` (length [`Evaluator::grid`]`(o).len()`); zeros if the rule does not touch `o`.
    /// Returns false (writing nothing) for bad indices, a wrong `out` length, or Sugeno.
    pub fn implied_set(&self, r: usize, o: usize, out: &mut [f64]) -> bool {
        if r >= self.rules.len() || o >= self.n_outputs() || self.n == 0 || out.len() != self.n {
            return false;
        }
        out.fill(0.0);
        let w = self.strength[r];
        let (a, b) = self.rule_targets[r];
        for t in &self.targets[a as usize..b as usize] {
            if t.out as usize == o {
                let tab = &self.tables[t.table as usize..t.table as usize + self.n];
                for (y, &m) in out.iter_mut().zip(tab) {
                    *y = match self.fis.imp_method {
                        ImpMethod::Min => m.min(w),
                        ImpMethod::Prod => w * m,
                    };
                }
            }
        }
        true
    }

    /// The transfer surface of output `o` over inputs `ix` (x axis) and `iy` (y axis),
    /// `n` points evenly spaced over each range (ends included); other inputs held at
    /// `base` (one value per input; `ix`/`iy` entries ignored). Allocates the result only.
    pub fn surface(
        &mut self,
        ix: usize,
        iy: usize,
        o: usize,
        n: usize,
        base: &[f64],
    ) -> Result<Surface> {
        let mut s = Surface {
            xs: Vec::new(),
            ys: Vec::new(),
            z: vec![0.0; n * n],
        };
        if ix >= self.n_inputs() || iy >= self.n_inputs() || ix == iy {
            return Err(Error::input(
                "fuzzy surface",
                format!(
                    "needs two different inputs among {}, got {} and {}",
                    self.n_inputs(),
                    ix + 1,
                    iy + 1
                ),
            ));
        }
        s.xs = linspace(self.fis.inputs[ix].range, n);
        s.ys = linspace(self.fis.inputs[iy].range, n);
        self.surface_into(ix, iy, o, &s.xs, &s.ys, base, &mut s.z)?;
        Ok(s)
    }

    /// As [`Evaluator::surface`] with caller-owned axes and output (`z[j * xs.len() + i]`
    /// for `xs[i]`, `ys[j]`): no allocation, for interactive redraws.
    #[allow(clippy::too_many_arguments)]
    pub fn surface_into(
        &mut self,
        ix: usize,
        iy: usize,
        o: usize,
        xs: &[f64],
        ys: &[f64],
        base: &[f64],
        z: &mut [f64],
    ) -> Result<()> {
        let (ni, no) = (self.n_inputs(), self.n_outputs());
        if ix >= ni || iy >= ni || ix == iy || o >= no {
            return Err(Error::input(
                "fuzzy surface",
                format!(
                    "inputs {} and {} / output {} out of {ni} inputs / {no} outputs",
                    ix + 1,
                    iy + 1,
                    o + 1
                ),
            ));
        }
        if base.len() != ni || z.len() != xs.len() * ys.len() {
            return Err(Error::input(
                "fuzzy surface",
                "base must have one value per input and z xs.len() * ys.len()",
            ));
        }
        // Fixed-size scratch for the common case; larger systems use the evaluator's own.
        const MAXV: usize = 16;
        if ni > MAXV || no > MAXV {
            return Err(Error::input(
                "fuzzy surface",
                format!("at most {MAXV} inputs/outputs"),
            ));
        }
        let mut inp = [0.0; MAXV];
        let mut out = [0.0; MAXV];
        inp[..ni].copy_from_slice(base);
        for (j, &y) in ys.iter().enumerate() {
            for (i, &x) in xs.iter().enumerate() {
                inp[ix] = x;
                inp[iy] = y;
                self.eval(&inp[..ni], &mut out[..no])?;
                z[j * xs.len() + i] = out[o];
            }
        }
        Ok(())
    }
}

/// A transfer surface: `z[j * xs.len() + i]` is the output at `(xs[i], ys[j])`.
#[derive(Clone, Debug, PartialEq)]
pub struct Surface {
    /// First input's sample points.
    pub xs: Vec<f64>,
    /// Second input's sample points.
    pub ys: Vec<f64>,
    /// Outputs, row-major in `ys`.
    pub z: Vec<f64>,
}

/// `n` evenly spaced points over `[lo, hi]`, both included (MATLAB `linspace`); one point
/// gives the midpoint.
pub fn linspace(r: [f64; 2], n: usize) -> Vec<f64> {
    match n {
        0 => vec![],
        1 => vec![0.5 * (r[0] + r[1])],
        _ => (0..n)
            .map(|k| {
                if k + 1 == n {
                    r[1]
                } else {
                    r[0] + (r[1] - r[0]) * k as f64 / (n - 1) as f64
                }
            })
            .collect(),
    }
}

/// `(sum(mu), sum(x mu))` in four interleaved partial sums (vectorises; the summation
/// order differs from a plain loop only in the last bits).
#[inline]
fn sum_and_moment(x: &[f64], mu: &[f64]) -> (f64, f64) {
    let n = x.len().min(mu.len());
    let (x, mu) = (&x[..n], &mu[..n]);
    let mut s = [0.0f64; 4];
    let mut m = [0.0f64; 4];
    let xc = x.chunks_exact(4);
    let mc = mu.chunks_exact(4);
    let (xr, mr) = (xc.remainder(), mc.remainder());
    for (xs, ms) in xc.zip(mc) {
        for k in 0..4 {
            s[k] += ms[k];
            m[k] += xs[k] * ms[k];
        }
    }
    let mut total = (s[0] + s[1]) + (s[2] + s[3]);
    let mut moment = (m[0] + m[1]) + (m[2] + m[3]);
    for (x, u) in xr.iter().zip(mr) {
        total += u;
        moment += x * u;
    }
    (total, moment)
}

/// MATLAB `defuzz(x, mf, method)` on samples `x` (ascending) with memberships `mu`.
/// `None` when the set is empty (all `mu <= 0`), where MATLAB returns the range midpoint.
/// Sugeno methods return `None`.
pub fn defuzz(method: Defuzz, x: &[f64], mu: &[f64]) -> Option<f64> {
    if method == Defuzz::Centroid {
        let (total, m) = sum_and_moment(x, mu);
        return (total > 0.0).then(|| m / total);
    }
    let total: f64 = mu.iter().sum();
    if total.is_nan() || total <= 0.0 {
        return None;
    }
    match method {
        Defuzz::Centroid => None,
        Defuzz::Bisector => {
            let half = total / 2.0;
            let mut acc = 0.0;
            for (k, &m) in mu.iter().enumerate() {
                acc += m;
                if acc >= half {
                    return Some(x[k]);
                }
            }
            x.last().copied()
        }
        Defuzz::Mom | Defuzz::Som | Defuzz::Lom => {
            let max = mu.iter().copied().fold(0.0, f64::max);
            let at_max = x
                .iter()
                .zip(mu)
                .filter(|(_, m)| **m == max)
                .map(|(x, _)| *x);
            match method {
                Defuzz::Mom => {
                    let (s, c) = at_max.fold((0.0, 0usize), |(s, c), x| (s + x, c + 1));
                    Some(s / c as f64)
                }
                // MATLAB: min/max of |x|, first such point in x order on ties.
                Defuzz::Som => at_max.reduce(|a, b| if b.abs() < a.abs() { b } else { a }),
                _ => at_max.reduce(|a, b| if b.abs() > a.abs() { b } else { a }),
            }
        }
        Defuzz::Wtaver | Defuzz::Wtsum => None,
    }
}

#[cfg(test)]
mod tests;
