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
//!
//! A system read from `.fll` follows fuzzylite's conventions instead, and Octave's toolkit's
//! can be asked for: see [`Dialect`] (and the README's "Fuzzy files from other tools").

mod defuzz;
mod eval;
pub mod fll;
mod fll_write;
mod function;
pub mod matlab;
pub mod mf;
pub mod norms;
mod terms;

pub use defuzz::{defuzz, defuzz_fuzzylite, defuzz_octave};
pub use eval::{Evaluator, Surface, linspace};
pub use mf::{Mf, MfKind};
pub use norms::{Activation, Block, Comparator, Dialect, Hedge, SNorm, TNorm, VarOpts};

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

/// AND method (t-norm). MATLAB `AndMethod` (Octave's toolkit adds the other t-norms).
pub type AndMethod = TNorm;
/// OR method (s-norm). MATLAB `OrMethod`.
pub type OrMethod = SNorm;
/// Implication method (a t-norm of the rule strength `w` and the output set). MATLAB `ImpMethod`.
pub type ImpMethod = TNorm;
/// Aggregation of the rules' output sets (an s-norm). MATLAB `AggMethod`.
pub type AggMethod = SNorm;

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

/// An input or output variable: a name, a range `[lo, hi]` (lo <= hi) and its sets.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Variable {
    /// Variable name (e.g. `"error"`).
    pub name: String,
    /// `[lo, hi]`, in the variable's units; inputs are clamped to it, outputs sampled on it.
    pub range: [f64; 2],
    /// Membership functions; rules refer to them by 1-based position.
    pub mfs: Vec<Mf>,
    /// Options beyond MATLAB's model (fuzzylite: per-output aggregation, defuzzifier,
    /// default, lock-previous, lock-range).
    #[serde(default, skip_serializing_if = "VarOpts::is_default")]
    pub opts: VarOpts,
}

impl Variable {
    /// A variable from its parts.
    pub fn new(name: impl Into<String>, range: [f64; 2], mfs: Vec<Mf>) -> Self {
        Variable {
            name: name.into(),
            range,
            mfs,
            opts: VarOpts::default(),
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
    /// fuzzylite hedges per antecedent entry, as written (`not` included when there are
    /// others); empty when none.
    #[serde(default, skip_serializing_if = "no_hedges")]
    pub hedges: Vec<Vec<Hedge>>,
    /// fuzzylite hedges per consequent entry, applied to the rule's degree; empty when none.
    #[serde(default, skip_serializing_if = "no_hedges")]
    pub consequent_hedges: Vec<Vec<Hedge>>,
    /// The rule block (0: the system's operators; k: `Fis::blocks[k - 1]`).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub block: usize,
    /// fuzzylite: further antecedent terms the one-per-input form cannot hold (an output
    /// variable, as chained systems test it, or an input named a second time), joined with
    /// the same connective.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub extra: Vec<ExtraTerm>,
}

/// An extra antecedent term of a fuzzylite rule ([`Rule::extra`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExtraTerm {
    /// The variable, counting the inputs first, then the outputs (as [`Fis::variable`]).
    pub var: usize,
    /// 1-based MF index, negative for NOT.
    pub mf: i32,
    /// Hedges as written.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub hedges: Vec<Hedge>,
}

fn no_hedges(h: &[Vec<Hedge>]) -> bool {
    h.iter().all(|v| v.is_empty())
}
fn is_zero(b: &usize) -> bool {
    *b == 0
}

impl Rule {
    /// An AND rule of weight 1.
    pub fn new(antecedent: Vec<i32>, consequent: Vec<i32>) -> Self {
        Rule {
            antecedent,
            consequent,
            weight: 1.0,
            connective: Connective::And,
            hedges: Vec::new(),
            consequent_hedges: Vec::new(),
            block: 0,
            extra: Vec::new(),
        }
    }
}

/// MATLAB's default number of output sample points.
pub const DEFAULT_RESOLUTION: usize = 101;

/// The most sample points a Mamdani output may ask for (the evaluator allocates them once:
/// 8 MB; a file asking for 10⁹ would run the machine out of memory).
pub const MAX_RESOLUTION: usize = 1_000_000;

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
    /// Which tool's semantics apply where MATLAB and fuzzylite differ (see [`Dialect`]).
    #[serde(default, skip_serializing_if = "Dialect::is_default")]
    pub dialect: Dialect,
    /// Activation of block 0's rules (fuzzylite; MATLAB: General).
    #[serde(default, skip_serializing_if = "Activation::is_general")]
    pub activation: Activation,
    /// Further rule blocks (fuzzylite); block `k` of a rule is `blocks[k - 1]`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub blocks: Vec<Block>,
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
            dialect: Dialect::Matlab,
            activation: Activation::General,
            blocks: Vec::new(),
        }
    }

    /// Checks everything evaluation relies on: at least one input and output, finite ranges
    /// with `lo <= hi` (equal ends: a point, as MATLAB reads them), MF parameters, rule sizes
    /// and MF indices, weights in [0, 1],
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
        let matlab = self.dialect.is_matlab();
        for o in 0..self.outputs.len() {
            let n = self.output_resolution(o);
            if !self.output_defuzz(o).is_sugeno() && !(2..=MAX_RESOLUTION).contains(&n) {
                return bad(
                    self.name.clone(),
                    format!("resolution must be from 2 to {MAX_RESOLUTION}, got {n}"),
                );
            }
        }
        let sugeno = self.kind == FisType::Sugeno;
        if matlab && sugeno != self.defuzz_method.is_sugeno() {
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
                if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                    return bad(what, format!("empty or invalid range [{lo}, {hi}]"));
                }
                let inverted =
                    is_out && self.output_is_weighted(vi) && self.output_is_tsukamoto(vi);
                for mf in &v.mfs {
                    if let Some(msg) = mf.check(self.inputs.len()) {
                        return bad(what, msg);
                    }
                    if inverted
                        && mf.kind.is_monotonic()
                        && !(mf.height.is_finite() && mf.height != 0.0)
                    {
                        return bad(
                            what,
                            format!(
                                "'{}' has height {}, which a Tsukamoto output cannot invert (it needs a finite height other than 0)",
                                mf.name, mf.height
                            ),
                        );
                    }
                    let so = mf.kind.is_sugeno_output();
                    if !matlab {
                        continue;
                    }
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
            for t in &r.extra {
                let n = self.variable(t.var).map(|v| v.mfs.len());
                if n.is_none_or(|n| t.mf == 0 || t.mf.unsigned_abs() as usize > n) {
                    return bad(
                        what,
                        format!("extra term {} of variable {} does not exist", t.mf, t.var),
                    );
                }
            }
            if r.block > self.blocks.len() {
                return bad(
                    what,
                    format!("names rule block {}, which does not exist", r.block),
                );
            }
            for (h, n, side) in [
                (&r.hedges, self.inputs.len(), "antecedent"),
                (&r.consequent_hedges, self.outputs.len(), "consequent"),
            ] {
                if !h.is_empty() && h.len() != n {
                    return bad(what, format!("has {} {side} hedge lists for {n}", h.len()));
                }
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
                    if matlab && side == "output" && sugeno && i < 0 {
                        return bad(what, "NOT in a Sugeno consequent is not supported".into());
                    }
                }
            }
        }
        Ok(())
    }

    /// Output `o`'s defuzzifier (its own, else the system's).
    pub fn output_defuzz(&self, o: usize) -> Defuzz {
        self.outputs
            .get(o)
            .and_then(|v| v.opts.defuzz)
            .unwrap_or(self.defuzz_method)
    }

    /// Output `o`'s aggregation (its own, else the system's).
    pub fn output_agg(&self, o: usize) -> AggMethod {
        self.outputs
            .get(o)
            .and_then(|v| v.opts.aggregation)
            .unwrap_or(self.agg_method)
    }

    /// Output `o`'s number of sample points (its own, else the system's).
    pub fn output_resolution(&self, o: usize) -> usize {
        self.outputs
            .get(o)
            .and_then(|v| v.opts.resolution)
            .unwrap_or(self.resolution)
    }

    /// True when output `o` is weighted (Sugeno / Tsukamoto), not defuzzified from a set.
    pub fn output_is_weighted(&self, o: usize) -> bool {
        self.output_defuzz(o).is_sugeno()
    }

    /// Whether output `o`'s terms, when it is weighted, are inverted (Tsukamoto: the `.fll`
    /// defuzzifier's `Tsukamoto` type, or, without a type, every term monotonic and none a
    /// Sugeno constant/linear) rather than taken as values.
    pub fn output_is_tsukamoto(&self, o: usize) -> bool {
        let v = &self.outputs[o];
        match v.opts.tsukamoto {
            Some(t) => t,
            None => {
                !v.mfs.iter().all(|m| m.kind.is_sugeno_output())
                    && v.mfs.iter().all(|m| m.kind.is_monotonic())
            }
        }
    }

    /// Rule block `b`'s AND, OR, implication and activation (0: the system's own).
    pub fn block_ops(&self, b: usize) -> (AndMethod, OrMethod, ImpMethod, Activation) {
        match b.checked_sub(1).and_then(|k| self.blocks.get(k)) {
            Some(k) => (k.and_method, k.or_method, k.imp_method, k.activation),
            None => (
                self.and_method,
                self.or_method,
                self.imp_method,
                self.activation,
            ),
        }
    }

    /// Validates and builds the evaluator (tables on the output grid, flattened rules).
    pub fn compile(&self) -> Result<Evaluator> {
        self.validate()?;
        Evaluator::build(self)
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

    /// Writes the system in the format its extension names (see [`Fis::load`]), atomically
    /// ([`crate::io::write_atomic`]).
    pub fn save(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        let p = path.display().to_string();
        self.validate()?;
        let text = match ext(path).as_str() {
            "fis" => matlab::to_fis_string(&matlab::matlab_form(self)?),
            "fll" => fll::to_fll_string(self)?,
            "toml" => toml::to_string(self).map_err(|e| Error::input(&p, e.to_string()))?,
            "json" => {
                serde_json::to_string_pretty(self).map_err(|e| Error::input(&p, e.to_string()))?
            }
            other => return Err(unknown_ext(&p, other)),
        };
        crate::io::write_atomic(path, text.as_bytes())
            .map_err(|source| Error::Io { path: p, source })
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

#[cfg(test)]
mod tests;
