//! The compiled evaluator of a fuzzy system ([`Evaluator`]): output MFs sampled on the output
//! grid, rules flattened and grouped; evaluation, firing strengths, transfer surfaces, and the
//! defuzzification methods.

use super::defuzz::{defuzz_fuzzylite, defuzz_octave};
use super::norms::{SNorm, TNorm};

mod dialects;
mod inspect;

use super::*;
pub use inspect::{Surface, linspace};

/// An antecedent term flattened for evaluation.
#[derive(Clone, Debug)]
struct CTerm {
    /// Index into `Evaluator::mu`.
    mu: u32,
    /// NOT (MATLAB's negative index).
    neg: bool,
    /// Range into `Evaluator::hedges` (fuzzylite).
    h: (u32, u32),
    /// A term on an output variable (fuzzylite's chained systems): its index in the per-term
    /// scratch, whose running aggregated degree it reads instead of `mu`.
    out_term: Option<u32>,
}

/// A rule flattened for evaluation.
#[derive(Clone, Debug)]
struct CRule {
    /// Range into `Evaluator::terms`.
    start: u32,
    end: u32,
    or: bool,
    weight: f64,
    block: u32,
}

/// One output set a rule (or a group of rules) feeds.
#[derive(Clone, Debug)]
struct Target {
    /// Output index.
    out: u32,
    /// Offset of the sampled (possibly complemented) MF table in `Evaluator::tables`.
    table: u32,
    /// The output term (0-based).
    term: u32,
    /// Range into `Evaluator::hedges`: hedges on the rule's degree (fuzzylite).
    h: (u32, u32),
    /// Implication of the rule's block.
    imp: TNorm,
    /// Complemented (MATLAB's negative consequent index).
    neg: bool,
}

/// How a weighted output turns a term and its degree `w` into a value (fuzzylite).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Weighted {
    /// The term's value (`constant`, `linear`, `function` of `w`; others: membership of `w`).
    Value,
    /// The Tsukamoto inverse of the monotonic term at `w`.
    Tsukamoto,
}

/// An output's compiled options.
#[derive(Clone, Copy, Debug)]
struct COut {
    /// Sample points (0 for weighted outputs) and their offset in `grids` / `agg`.
    n: usize,
    off: usize,
    weighted: bool,
    kind: Weighted,
    agg: SNorm,
    defuzz: Defuzz,
    /// Offset of the output's terms in the per-term scratch (`term_deg`, `out_funcs`).
    term_off: usize,
}

/// A rule block's compiled operators.
#[derive(Clone, Debug)]
struct CBlock {
    and: TNorm,
    or: SNorm,
    activation: Activation,
}

/// The compiled system plus its scratch space: build with [`Fis::compile`], then call
/// [`Evaluator::eval`] as often as needed; nothing is allocated per call (except by
/// fuzzylite `function` terms that read variables, which the expression crate evaluates).
///
/// After each `eval` the inspection accessors ([`Evaluator::rule_strengths`],
/// [`Evaluator::aggregated`], [`Evaluator::implied_set`]) describe that evaluation.
#[derive(Clone, Debug)]
pub struct Evaluator {
    fis: Fis,
    matlab: bool,
    octave: bool,
    outs: Vec<COut>,
    blocks: Vec<CBlock>,
    /// Output grids, output after output (`COut::off`, `COut::n`).
    grids: Vec<f64>,
    /// Sampled output MF tables; plain tables first, then complements.
    tables: Vec<f64>,
    /// Offset of each output MF's plain table (output-major), for `output_mf`.
    plain_off: Vec<Vec<u32>>,
    /// Offset of each input's first MF in `mu`.
    mu_off: Vec<u32>,
    terms: Vec<CTerm>,
    hedges: Vec<Hedge>,
    rules: Vec<CRule>,
    /// Per rule, its targets (range into `targets`).
    rule_targets: Vec<(u32, u32)>,
    targets: Vec<Target>,
    /// Max aggregation: distinct targets and, per rule target, which group it maps to.
    groups: Vec<Target>,
    target_group: Vec<u32>,
    /// Input MFs that are `function` terms: (index into `mu`, formula).
    in_funcs: Vec<(u32, super::function::Formula)>,
    /// Weighted outputs' `function` terms, per output term (`COut::term_off`).
    out_funcs: Vec<Option<super::function::Formula>>,
    // scratch
    x: Vec<f64>,
    mu: Vec<f64>,
    strength: Vec<f64>,
    fired: Vec<bool>,
    order: Vec<u32>,
    group_strength: Vec<f64>,
    agg: Vec<f64>,
    term_deg: Vec<f64>,
    /// Current values of the variables (inputs, then outputs) for `function` terms.
    values: Vec<f64>,
    fscratch: Vec<f64>,
    prev: Vec<f64>,
    /// Octave's Sugeno singletons (location, height).
    singles: Vec<(f64, f64)>,
    /// Chained systems: the running aggregated degree of every output term (NaN: none yet).
    chain_deg: Option<Vec<f64>>,
}

fn grid_point(lo: f64, hi: f64, k: usize, n: usize, matlab: bool) -> f64 {
    if matlab {
        // linspace(lo, hi, n), last point exactly hi
        if k + 1 == n {
            hi
        } else {
            lo + (hi - lo) * k as f64 / (n - 1) as f64
        }
    } else {
        // fuzzylite: midpoints of n intervals
        lo + (k as f64 + 0.5) * ((hi - lo) / n as f64)
    }
}

impl Evaluator {
    /// Compiles `fis` (~200 lines: sample every output MF on its grid, flatten and group the
    /// rules, compile the function terms; one place so that the layout is read in one go).
    pub(super) fn build(fis: &Fis) -> Result<Evaluator> {
        use super::function::Formula;
        let matlab = fis.dialect.is_matlab();
        let octave = fis.dialect == Dialect::Octave;
        let names: Vec<&str> = fis
            .inputs
            .iter()
            .chain(&fis.outputs)
            .map(|v| v.name.as_str())
            .collect();
        let ferr = |v: &Variable, m: &Mf, e: String| {
            Error::input(format!("{} '{}' term '{}'", fis.name, v.name, m.name), e)
        };
        let mut outs = Vec::new();
        let mut grids = Vec::new();
        let mut term_off = 0;
        for (oi, o) in fis.outputs.iter().enumerate() {
            let weighted = fis.output_is_weighted(oi);
            let n = if weighted {
                0
            } else {
                fis.output_resolution(oi)
            };
            let [lo, hi] = o.range;
            let off = grids.len();
            for k in 0..n {
                grids.push(grid_point(lo, hi, k, n, matlab));
            }
            let kind = if fis.output_is_tsukamoto(oi) {
                Weighted::Tsukamoto
            } else {
                Weighted::Value
            };
            let agg = match o.opts.aggregation {
                Some(a) => a,
                None if weighted && !matlab => SNorm::Sum,
                None => fis.agg_method,
            };
            outs.push(COut {
                n,
                off,
                weighted,
                kind,
                agg,
                defuzz: fis.output_defuzz(oi),
                term_off,
            });
            term_off += o.mfs.len();
        }
        // table offsets: per output, per MF, plain; then complements
        let mut tables = Vec::new();
        let mut plain_off = Vec::new();
        let mut out_funcs = Vec::new();
        for (oi, o) in fis.outputs.iter().enumerate() {
            let c = &outs[oi];
            let mut offs = Vec::new();
            for mf in &o.mfs {
                offs.push(tables.len() as u32);
                let f = match &mf.formula {
                    Some(t) if mf.kind == MfKind::Function => {
                        Some(Formula::compile(t, &names).map_err(|e| ferr(o, mf, e))?)
                    }
                    _ => None,
                };
                for k in 0..c.n {
                    let x = grids[c.off + k];
                    let y = match &f {
                        Some(f) if f.only_x() => {
                            let mut s = vec![0.0; f.n_vars()];
                            mf.height * f.eval(x, &[], &mut s)
                        }
                        Some(_) => {
                            return Err(ferr(
                                o,
                                mf,
                                "a function of other variables in a Mamdani output is not \
                                 supported"
                                    .into(),
                            ));
                        }
                        None => mf.eval(x),
                    };
                    tables.push(y);
                }
                out_funcs.push(if c.weighted { f } else { None });
            }
            plain_off.push(offs);
        }
        let mut comp_off = Vec::new();
        for (oi, offs) in plain_off.iter().enumerate() {
            let mut c = Vec::new();
            for &off in offs {
                c.push(tables.len() as u32);
                for k in 0..outs[oi].n {
                    let v = 1.0 - tables[off as usize + k];
                    tables.push(v);
                }
            }
            comp_off.push(c);
        }
        let mut mu_off = Vec::new();
        let mut in_funcs = Vec::new();
        let mut n_mu = 0u32;
        for i in &fis.inputs {
            mu_off.push(n_mu);
            for (k, mf) in i.mfs.iter().enumerate() {
                if let (MfKind::Function, Some(t)) = (mf.kind, &mf.formula) {
                    let f = Formula::compile(t, &names).map_err(|e| ferr(i, mf, e))?;
                    in_funcs.push((n_mu + k as u32, f));
                }
            }
            n_mu += i.mfs.len() as u32;
        }
        let fscratch = in_funcs
            .iter()
            .map(|(_, f)| f.n_vars())
            .chain(out_funcs.iter().flatten().map(|f| f.n_vars()))
            .max()
            .unwrap_or(0);
        let mut hedges = Vec::new();
        let mut push_hedges = |h: Option<&Vec<Hedge>>| {
            let a = hedges.len() as u32;
            hedges.extend(h.into_iter().flatten().copied());
            (a, hedges.len() as u32)
        };
        let mut terms = Vec::new();
        let mut chained = false;
        let mut rules = Vec::new();
        let mut rule_targets = Vec::new();
        let mut targets: Vec<Target> = Vec::new();
        for r in &fis.rules {
            let start = terms.len() as u32;
            let imp = fis.block_ops(r.block).2;
            for (ii, &a) in r.antecedent.iter().enumerate() {
                if a != 0 {
                    terms.push(CTerm {
                        mu: mu_off[ii] + a.unsigned_abs() - 1,
                        neg: a < 0,
                        h: push_hedges(r.hedges.get(ii)),
                        out_term: None,
                    });
                }
            }
            for e in &r.extra {
                let m = e.mf.unsigned_abs() - 1;
                let n_in = fis.inputs.len();
                let (mu, out_term) = match e.var.checked_sub(n_in) {
                    None => (mu_off[e.var] + m, None),
                    Some(o) => (0, Some((outs[o].term_off as u32) + m)),
                };
                chained |= out_term.is_some();
                terms.push(CTerm {
                    mu,
                    neg: e.mf < 0,
                    h: push_hedges(Some(&e.hedges)),
                    out_term,
                });
            }
            rules.push(CRule {
                start,
                end: terms.len() as u32,
                or: r.connective == Connective::Or,
                weight: r.weight,
                block: r.block as u32,
            });
            let ts = targets.len() as u32;
            // fuzzylite hedges the rule's degree in place, one conclusion after the other, so
            // a conclusion sees its own hedges and those of the conclusions before it.
            let mut acc: Vec<Hedge> = Vec::new();
            for (oi, &c) in r.consequent.iter().enumerate() {
                if c != 0 {
                    let mut h = r.consequent_hedges.get(oi).cloned().unwrap_or_default();
                    if !matlab {
                        h.extend(acc.iter().copied());
                    }
                    acc = h;
                    let m = c.unsigned_abs() as usize - 1;
                    let n = outs[oi].n;
                    let mut table = if n == 0 {
                        0
                    } else if c > 0 {
                        plain_off[oi][m]
                    } else {
                        comp_off[oi][m]
                    };
                    // Octave's hedges of a Mamdani consequent shape the output set.
                    let hedge_set = matlab && n > 0 && !acc.is_empty();
                    if hedge_set {
                        let p = plain_off[oi][m] as usize;
                        table = tables.len() as u32;
                        for k in 0..n {
                            let v = Hedge::chain(&acc, tables[p + k]);
                            tables.push(if c < 0 { 1.0 - v } else { v });
                        }
                    }
                    targets.push(Target {
                        out: oi as u32,
                        table,
                        term: m as u32,
                        h: push_hedges(if hedge_set { None } else { Some(&acc) }),
                        imp,
                        neg: c < 0,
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
                .position(|g| g.out == t.out && g.table == t.table && g.imp == t.imp)
            {
                Some(g) => g,
                None => {
                    groups.push(t.clone());
                    groups.len() - 1
                }
            };
            target_group.push(g as u32);
        }
        let blocks = (0..=fis.blocks.len())
            .map(|b| {
                let (and, or, _, activation) = fis.block_ops(b);
                CBlock {
                    and,
                    or,
                    activation,
                }
            })
            .collect();
        if chained && (0..=fis.blocks.len()).any(|b| !fis.block_ops(b).3.is_general()) {
            return Err(Error::input(
                &fis.name,
                "rules on output variables with an activation other than General are not \
                 supported",
            ));
        }
        let n_agg = outs.last().map_or(0, |c| c.off + c.n);
        let n_vals = fis.inputs.len() + fis.outputs.len();
        Ok(Evaluator {
            fis: fis.clone(),
            matlab,
            octave,
            singles: Vec::with_capacity(targets.len()),
            chain_deg: chained.then(|| vec![f64::NAN; term_off]),
            blocks,
            agg: vec![0.0; n_agg],
            grids,
            tables,
            plain_off,
            mu: vec![0.0; n_mu as usize],
            mu_off,
            terms,
            hedges,
            strength: vec![0.0; rules.len()],
            fired: vec![true; rules.len()],
            order: Vec::with_capacity(rules.len()),
            rules,
            rule_targets,
            group_strength: vec![0.0; groups.len()],
            groups,
            target_group,
            targets,
            in_funcs,
            out_funcs,
            term_deg: vec![0.0; term_off],
            values: vec![f64::NAN; n_vals],
            fscratch: vec![0.0; fscratch],
            prev: vec![f64::NAN; outs.len()],
            outs,
            x: vec![0.0; fis.inputs.len()],
        })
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

    /// Evaluates the system: `inputs` (one per input) to `outputs` (one per output). Errors
    /// on wrong lengths or non-finite inputs. MATLAB dialect: inputs clamped to their
    /// ranges, never NaN, an output no rule fires for is the midpoint of its range.
    /// fuzzylite dialect: inputs clamped with `lock-range` only; an output no rule fires for
    /// is its previous value (`lock-previous`), else its `default` (NaN when none).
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
        for oi in 0..outputs.len() {
            let y = if self.outs[oi].weighted {
                if self.matlab {
                    self.sugeno(oi)
                } else {
                    self.weighted_fl(oi)
                }
            } else {
                self.mamdani(oi)
            };
            let y = if self.matlab {
                y
            } else {
                self.finish_fl(oi, y)
            };
            outputs[oi] = y;
            self.values[self.x.len() + oi] = y;
        }
        Ok(())
    }

    /// Convenience for single-output systems: the crisp output for `inputs`.
    pub fn eval1(&mut self, inputs: &[f64]) -> Result<f64> {
        let mut o = [0.0];
        self.eval(inputs, &mut o)?;
        Ok(o[0])
    }

    /// Memberships of the (clamped) inputs, the rule strengths and the activation.
    fn fire(&mut self, inputs: &[f64]) {
        for (ii, (var, &x)) in self.fis.inputs.iter().zip(inputs).enumerate() {
            let x = if self.matlab || var.opts.lock_range {
                x.clamp(var.range[0], var.range[1])
            } else {
                x
            };
            self.x[ii] = x;
            self.values[ii] = x;
            let off = self.mu_off[ii] as usize;
            for (k, mf) in var.mfs.iter().enumerate() {
                self.mu[off + k] = mf.eval(x);
            }
        }
        for (m, f) in &self.in_funcs {
            let i = self.mu_off.iter().rposition(|&o| o <= *m).unwrap_or(0);
            let mf = &self.fis.inputs[i].mfs[(*m - self.mu_off[i]) as usize];
            self.mu[*m as usize] = mf.height * f.eval(self.x[i], &self.values, &mut self.fscratch);
        }
        if let Some(c) = self.chain_deg.as_mut() {
            c.fill(f64::NAN);
        }
        for ri in 0..self.rules.len() {
            let r = &self.rules[ri];
            let b = &self.blocks[r.block as usize];
            let ts = &self.terms[r.start as usize..r.end as usize];
            let mut w: f64 = if r.or { 0.0 } else { 1.0 };
            for t in ts {
                let v = match (t.out_term, &self.chain_deg) {
                    (Some(g), Some(c)) if !c[g as usize].is_nan() => c[g as usize],
                    (Some(_), _) => 0.0,
                    (None, _) => self.mu[t.mu as usize],
                };
                let v = Hedge::chain(&self.hedges[t.h.0 as usize..t.h.1 as usize], v);
                let v = if t.neg { 1.0 - v } else { v };
                w = if r.or {
                    b.or.apply(w, v)
                } else {
                    b.and.apply(w, v)
                };
            }
            // An OR rule with only don't-cares fires 0, an AND one fires 1 (MATLAB).
            self.strength[ri] = w * r.weight;
            self.fired[ri] = true;
            // Chained systems (General activation only): the rule's conclusions join their
            // terms' running degrees as fuzzylite's fuzzy outputs do, in rule order.
            if self.chain_deg.is_some() {
                let (a, b) = self.rule_targets[ri];
                for ti in a..b {
                    let t = &self.targets[ti as usize];
                    let d = self.target_degree(ri, t).unwrap_or(0.0);
                    let o = &self.outs[t.out as usize];
                    let (g, agg) = (o.term_off + t.term as usize, o.agg);
                    if let Some(c) = self.chain_deg.as_mut() {
                        c[g] = if c[g].is_nan() { d } else { agg.apply(c[g], d) };
                    }
                }
            }
        }
        for b in 0..self.blocks.len() {
            if !self.blocks[b].activation.is_general() {
                self.activate(b);
            }
        }
    }

    /// The degree target `t` of rule `ri` gets (its hedges applied), or None when unfired.
    #[inline]
    fn target_degree(&self, ri: usize, t: &Target) -> Option<f64> {
        if !self.fired[ri] {
            return None;
        }
        let w = self.strength[ri];
        Some(if t.h.0 == t.h.1 {
            w
        } else {
            Hedge::chain(&self.hedges[t.h.0 as usize..t.h.1 as usize], w)
        })
    }

    fn mamdani(&mut self, oi: usize) -> f64 {
        let (n, off) = (self.outs[oi].n, self.outs[oi].off);
        self.agg[off..off + n].fill(0.0);
        let agg_m = self.outs[oi].agg;
        if agg_m == SNorm::Max {
            // imp is monotone in w, so max over rules of imp(w_r, mu) = imp(max w_r, mu):
            // one pass per distinct consequent set instead of one per rule.
            self.group_strength.fill(0.0);
            for (ri, &(a, b)) in self.rule_targets.iter().enumerate() {
                for ti in a..b {
                    let t = &self.targets[ti as usize];
                    if t.out as usize != oi {
                        continue;
                    }
                    let Some(w) = self.target_degree(ri, t) else {
                        continue;
                    };
                    let g = self.target_group[ti as usize] as usize;
                    if w > self.group_strength[g] {
                        self.group_strength[g] = w;
                    }
                }
            }
            for (g, t) in self.groups.iter().enumerate() {
                let w = self.group_strength[g];
                if w <= 0.0 || t.out as usize != oi {
                    continue;
                }
                let tab = &self.tables[t.table as usize..t.table as usize + n];
                let agg = &mut self.agg[off..off + n];
                match t.imp {
                    TNorm::Prod => {
                        for (a, &m) in agg.iter_mut().zip(tab) {
                            let v = w * m;
                            *a = if v > *a { v } else { *a };
                        }
                    }
                    TNorm::Min => {
                        for (a, &m) in agg.iter_mut().zip(tab) {
                            let v = if m < w { m } else { w };
                            *a = if v > *a { v } else { *a };
                        }
                    }
                    imp => {
                        for (a, &m) in agg.iter_mut().zip(tab) {
                            let v = imp.apply(w, m);
                            *a = if v > *a { v } else { *a };
                        }
                    }
                }
            }
        } else {
            for (ri, &(a, b)) in self.rule_targets.iter().enumerate() {
                for t in &self.targets[a as usize..b as usize] {
                    if t.out as usize != oi {
                        continue;
                    }
                    let Some(w) = self.target_degree(ri, t) else {
                        continue;
                    };
                    if w <= 0.0 {
                        continue;
                    }
                    let tab = &self.tables[t.table as usize..t.table as usize + n];
                    let agg = &mut self.agg[off..off + n];
                    for (a, &m) in agg.iter_mut().zip(tab) {
                        let v = match t.imp {
                            TNorm::Prod => w * m,
                            TNorm::Min => m.min(w),
                            imp => imp.apply(w, m),
                        };
                        *a = agg_m.apply(*a, v);
                    }
                }
            }
        }
        let x = &self.grids[off..off + n];
        let mu = &self.agg[off..off + n];
        let [lo, hi] = self.fis.outputs[oi].range;
        if self.octave {
            defuzz_octave(self.outs[oi].defuzz, x, mu)
        } else if self.matlab {
            defuzz(self.outs[oi].defuzz, x, mu).unwrap_or(0.5 * (lo + hi))
        } else {
            defuzz_fuzzylite(self.outs[oi].defuzz, x, mu)
        }
    }

    /// MATLAB's Sugeno output `oi` (Octave's: [`Evaluator::sugeno_octave`]).
    fn sugeno(&mut self, oi: usize) -> f64 {
        if self.octave {
            return self.sugeno_octave(oi);
        }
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
        match self.outs[oi].defuzz {
            Defuzz::Wtsum => swz,
            _ if sw > 0.0 => swz / sw,
            _ => 0.5 * (lo + hi),
        }
    }
}
