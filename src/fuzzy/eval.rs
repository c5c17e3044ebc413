//! The compiled evaluator of a fuzzy system ([`Evaluator`]): output MFs sampled on the output
//! grid, rules flattened and grouped; evaluation, firing strengths, transfer surfaces, and the
//! defuzzification methods.

use super::*;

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
    pub(super) fn build(fis: &Fis) -> Evaluator {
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
