//! The parts of the evaluation where fuzzylite and Octave differ from MATLAB: fuzzylite's
//! activation methods, weighted outputs and output rules, Octave's Sugeno aggregation.

use super::*;

impl Evaluator {
    /// fuzzylite's non-General activation of block `b`: unfired rules get strength 0.
    pub(super) fn activate(&mut self, b: usize) {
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

    /// Octave's Sugeno output `oi`: the fired rules' singletons (hedged, complemented
    /// heights), those at one location combined by the aggregation, then wtaver / wtsum.
    pub(super) fn sugeno_octave(&mut self, oi: usize) -> f64 {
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
    pub(super) fn weighted_fl(&mut self, oi: usize) -> f64 {
        let c = self.outs[oi];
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
    pub(super) fn finish_fl(&mut self, oi: usize, y: f64) -> f64 {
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
}
