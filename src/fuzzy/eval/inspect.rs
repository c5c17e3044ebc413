//! What an evaluation did (rule strengths, aggregated and implied sets, the output grids) and
//! transfer surfaces.

use super::*;

impl Evaluator {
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
