//! The compiled evaluator of a fuzzy system ([`Evaluator`]): output MFs sampled on the output
//! grid, rules flattened and grouped; evaluation, firing strengths, transfer surfaces, and the
//! defuzzification methods.

use super::*;
use super::norms::{SNorm, TNorm};

/// An antecedent term flattened for evaluation.
#[derive(Clone, Debug)]
struct CTerm {
    /// Index into `Evaluator::mu`.
    mu: u32,
    /// NOT (MATLAB's negative index).
    neg: bool,
    /// Range into `Evaluator::hedges` (fuzzylite).
    h: (u32, u32),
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
#[derive(Clone, Debug)]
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
            let kind = match o.opts.tsukamoto {
                Some(true) => Weighted::Tsukamoto,
                Some(false) => Weighted::Value,
                None if !o.mfs.iter().all(|m| m.kind.is_sugeno_output())
                    && o.mfs.iter().all(|m| m.kind.is_monotonic()) =>
                {
                    Weighted::Tsukamoto
                }
                None => Weighted::Value,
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
                    });
                }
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
        let n_agg = outs.last().map_or(0, |c| c.off + c.n);
        let n_vals = fis.inputs.len() + fis.outputs.len();
        Ok(Evaluator {
            fis: fis.clone(),
            matlab,
            octave,
            singles: Vec::with_capacity(targets.len()),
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
            let y = if self.matlab { y } else { self.finish_fl(oi, y) };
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
        for (ri, r) in self.rules.iter().enumerate() {
            let b = &self.blocks[r.block as usize];
            let ts = &self.terms[r.start as usize..r.end as usize];
            let mut w: f64 = if r.or { 0.0 } else { 1.0 };
            for t in ts {
                let v = self.mu[t.mu as usize];
                let v = Hedge::chain(&self.hedges[t.h.0 as usize..t.h.1 as usize], v);
                let v = if t.neg { 1.0 - v } else { v };
                w = if r.or { b.or.apply(w, v) } else { b.and.apply(w, v) };
            }
            // An OR rule with only don't-cares fires 0, an AND one fires 1 (MATLAB).
            self.strength[ri] = w * r.weight;
            self.fired[ri] = true;
        }
        for b in 0..self.blocks.len() {
            if !self.blocks[b].activation.is_general() {
                self.activate(b);
            }
        }
    }

    /// fuzzylite's non-General activation of block `b`: unfired rules get strength 0.
    fn activate(&mut self, b: usize) {
        let act = self.blocks[b].activation;
        self.order.clear();
        self.order.extend(
            (0..self.rules.len() as u32).filter(|&r| self.rules[r as usize].block as usize == b),
        );
        let st = &mut self.strength;
        let fired = &mut self.fired;
        match act {
            Activation::General => {}
            Activation::First { rules, threshold } | Activation::Last { rules, threshold } => {
                if matches!(act, Activation::Last { .. }) {
                    self.order.reverse();
                }
                let mut n = 0;
                for &r in &self.order {
                    let w = st[r as usize];
                    let yes = n < rules && w > 0.0 && w >= threshold;
                    n += usize::from(yes);
                    fired[r as usize] = yes;
                }
            }
            Activation::Highest(n) | Activation::Lowest(n) => {
                let hi = matches!(act, Activation::Highest(_));
                self.order.sort_by(|&a, &c| {
                    let (wa, wc) = (st[a as usize], st[c as usize]);
                    let o = if hi {
                        wc.total_cmp(&wa)
                    } else {
                        wa.total_cmp(&wc)
                    };
                    o.then(a.cmp(&c))
                });
                let mut k = 0;
                for &r in &self.order {
                    let yes = st[r as usize] > 0.0 && k < n;
                    k += usize::from(yes);
                    fired[r as usize] = yes;
                }
            }
            Activation::Proportional => {
                let sum: f64 = self
                    .order
                    .iter()
                    .map(|&r| st[r as usize])
                    .filter(|&w| w > 0.0)
                    .sum();
                for &r in &self.order {
                    let w = st[r as usize];
                    fired[r as usize] = w > 0.0;
                    if w > 0.0 {
                        st[r as usize] = w / sum;
                    }
                }
            }
            Activation::Threshold { cmp, value } => {
                for &r in &self.order {
                    fired[r as usize] = cmp.holds(st[r as usize], value);
                }
            }
        }
        for &r in &self.order {
            if !fired[r as usize] {
                st[r as usize] = 0.0;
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

    /// Octave's Sugeno output `oi`: the fired rules' singletons (hedged, complemented
    /// heights), those at one location combined by the aggregation, then wtaver / wtsum.
    fn sugeno_octave(&mut self, oi: usize) -> f64 {
        self.singles.clear();
        for (ri, &(a, b)) in self.rule_targets.iter().enumerate() {
            if self.strength[ri] == 0.0 {
                continue;
            }
            for t in &self.targets[a as usize..b as usize] {
                if t.out as usize == oi {
                    let h = self.target_degree(ri, t).unwrap_or(0.0);
                    let h = if t.neg { 1.0 - h } else { h };
                    let z = self.fis.outputs[oi].mfs[t.term as usize].sugeno_value(&self.x);
                    self.singles.push((z, h));
                }
            }
        }
        self.singles.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        let agg = self.outs[oi].agg;
        let (mut sw, mut swz) = (0.0, 0.0);
        let mut k = 0;
        while k < self.singles.len() {
            let (z, mut w) = self.singles[k];
            k += 1;
            while k < self.singles.len() && self.singles[k].0 == z {
                w = agg.apply(w, self.singles[k].1);
                k += 1;
            }
            sw += w;
            swz += w * z;
        }
        match self.outs[oi].defuzz {
            Defuzz::Wtsum => swz,
            _ => swz / sw,
        }
    }

    /// fuzzylite's weighted output `oi`: the activated terms grouped by term (degrees
    /// aggregated), then `sum(w z) / sum(w)` (times `sum(w)` for WeightedSum); NaN when no
    /// rule fed the output.
    fn weighted_fl(&mut self, oi: usize) -> f64 {
        let c = self.outs[oi].clone();
        let nt = self.fis.outputs[oi].mfs.len();
        let deg = c.term_off..c.term_off + nt;
        self.term_deg[deg.clone()].fill(f64::NAN);
        for (ri, &(a, b)) in self.rule_targets.iter().enumerate() {
            for t in &self.targets[a as usize..b as usize] {
                if t.out as usize != oi {
                    continue;
                }
                let Some(w) = self.target_degree(ri, t) else {
                    continue;
                };
                let d = &mut self.term_deg[c.term_off + t.term as usize];
                *d = if d.is_nan() { w } else { c.agg.apply(*d, w) };
            }
        }
        let (mut sum, mut weights, mut any) = (0.0, 0.0, false);
        for k in 0..nt {
            let w = self.term_deg[c.term_off + k];
            if w.is_nan() {
                continue;
            }
            any = true;
            let mf = &self.fis.outputs[oi].mfs[k];
            let z = match (c.kind, mf.kind, &self.out_funcs[c.term_off + k]) {
                (Weighted::Tsukamoto, _, _) => mf.tsukamoto(w),
                (_, MfKind::Constant | MfKind::Linear, _) => mf.sugeno_value(&self.x),
                (_, _, Some(f)) => f.eval(w, &self.values, &mut self.fscratch),
                _ => mf.eval(w),
            };
            sum += w * z;
            weights += w;
        }
        if !any {
            return f64::NAN;
        }
        let y = sum / weights;
        if c.defuzz == Defuzz::Wtsum {
            y * weights
        } else {
            y
        }
    }

    /// fuzzylite's output rules: NaN becomes the previous value (`lock-previous`), then the
    /// default; `lock-range` clamps.
    fn finish_fl(&mut self, oi: usize, y: f64) -> f64 {
        let o = &self.fis.outputs[oi].opts;
        let mut y = y;
        if y.is_nan() && o.lock_previous {
            y = self.prev[oi];
        }
        if y.is_nan()
            && let Some(d) = o.default
        {
            y = d;
        }
        if o.lock_range {
            let [lo, hi] = self.fis.outputs[oi].range;
            y = y.clamp(lo, hi);
        }
        self.prev[oi] = y;
        y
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
        match self.outs.get(o) {
            Some(c) => &self.grids[c.off..c.off + c.n],
            None => &[],
        }
    }

    /// The aggregated output set of output `o` on [`Evaluator::grid`], from the last eval
    /// (Mamdani; empty for Sugeno or a bad index).
    pub fn aggregated(&self, o: usize) -> &[f64] {
        match self.outs.get(o) {
            Some(c) => &self.agg[c.off..c.off + c.n],
            None => &[],
        }
    }

    /// The sampled output set `m` (0-based) of output `o` on [`Evaluator::grid`]
    /// (Mamdani; empty for Sugeno or bad indices).
    pub fn output_mf(&self, o: usize, m: usize) -> &[f64] {
        let (Some(c), Some(offs)) = (self.outs.get(o), self.plain_off.get(o)) else {
            return &[];
        };
        match offs.get(m) {
            Some(&off) if c.n > 0 => &self.tables[off as usize..off as usize + c.n],
            _ => &[],
        }
    }

    /// Rule `r`'s implied (clipped or scaled) set for output `o` from the last eval, written
    /// to `out` (length [`Evaluator::grid`]`(o).len()`); zeros if the rule does not touch `o`.
    /// Returns false (writing nothing) for bad indices, a wrong `out` length, or Sugeno.
    pub fn implied_set(&self, r: usize, o: usize, out: &mut [f64]) -> bool {
        let Some(c) = self.outs.get(o) else {
            return false;
        };
        let n = c.n;
        if r >= self.rules.len() || n == 0 || out.len() != n {
            return false;
        }
        out.fill(0.0);
        let (a, b) = self.rule_targets[r];
        for t in &self.targets[a as usize..b as usize] {
            if t.out as usize == o {
                let w = self.target_degree(r, t).unwrap_or(0.0);
                let tab = &self.tables[t.table as usize..t.table as usize + n];
                for (y, &m) in out.iter_mut().zip(tab) {
                    *y = match t.imp {
                        TNorm::Min => m.min(w),
                        TNorm::Prod => w * m,
                        imp => imp.apply(w, m),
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

/// fuzzylite's integral defuzzifiers on the midpoint samples `x` with memberships `mu`;
/// NaN when the set is empty (pyfuzzylite 8's definitions: MOM/SOM/LOM over the points of
/// maximal, positive membership by `x`; the bisector where the running area is nearest half).
pub fn defuzz_fuzzylite(method: Defuzz, x: &[f64], mu: &[f64]) -> f64 {
    match method {
        Defuzz::Centroid => {
            let (total, m) = sum_and_moment(x, mu);
            m / total
        }
        Defuzz::Bisector => {
            let total: f64 = mu.iter().filter(|m| !m.is_nan()).sum();
            let mut acc = 0.0;
            let mut best = f64::INFINITY;
            for &m in mu {
                acc += if m.is_nan() { 0.0 } else { m };
                best = best.min((acc / total - 0.5).abs());
            }
            let (mut s, mut c, mut acc) = (0.0, 0usize, 0.0);
            for (&xi, &m) in x.iter().zip(mu) {
                acc += if m.is_nan() { 0.0 } else { m };
                if (acc / total - 0.5).abs() == best {
                    s += xi;
                    c += 1;
                }
            }
            if c == 0 { f64::NAN } else { s / c as f64 }
        }
        Defuzz::Mom | Defuzz::Som | Defuzz::Lom => {
            let max = mu.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            if !(max > 0.0) {
                return f64::NAN;
            }
            let at = x.iter().zip(mu).filter(|(_, m)| **m == max).map(|(x, _)| *x);
            match method {
                Defuzz::Mom => {
                    let (s, c) = at.fold((0.0, 0usize), |(s, c), x| (s + x, c + 1));
                    s / c as f64
                }
                Defuzz::Som => at.fold(f64::INFINITY, f64::min),
                _ => at.fold(f64::NEG_INFINITY, f64::max),
            }
        }
        Defuzz::Wtaver | Defuzz::Wtsum => f64::NAN,
    }
}

/// Octave's fuzzy-logic-toolkit `defuzz` on the samples `x` with memberships `mu`: centroid
/// by the trapezoidal rule, MOM the mean and SOM/LOM the smallest/largest `x` of the maximal
/// points; the bisector as MATLAB's. NaN when the set is empty.
pub fn defuzz_octave(method: Defuzz, x: &[f64], mu: &[f64]) -> f64 {
    match method {
        Defuzz::Centroid => {
            let (mut a, mut m) = (0.0, 0.0);
            for k in 1..x.len().min(mu.len()) {
                let dx = x[k] - x[k - 1];
                a += dx * (mu[k] + mu[k - 1]) / 2.0;
                m += dx * (x[k] * mu[k] + x[k - 1] * mu[k - 1]) / 2.0;
            }
            m / a
        }
        Defuzz::Som | Defuzz::Lom => {
            let max = mu.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let at = x.iter().zip(mu).filter(|(_, m)| **m == max).map(|(x, _)| *x);
            if method == Defuzz::Som {
                at.fold(f64::INFINITY, f64::min)
            } else {
                at.fold(f64::NEG_INFINITY, f64::max)
            }
        }
        _ => defuzz(method, x, mu).unwrap_or(f64::NAN),
    }
}
