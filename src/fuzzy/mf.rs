//! Membership functions, with MATLAB Fuzzy Logic Toolbox names and parameter order.

use serde::{Deserialize, Serialize};

/// The shape of a membership function. Serde names are MATLAB's (`gaussmf`, `trimf`, ...).
///
/// Parameter order (the `params` of [`Mf`]) is MATLAB's:
/// - `gaussmf` `[sigma c]`: `exp(-(x-c)^2 / (2 sigma^2))`
/// - `gauss2mf` `[sig1 c1 sig2 c2]`: left Gaussian below `c1`, 1 between, right Gaussian above `c2`
/// - `trimf` `[a b c]`: triangle with feet `a`, `c` and peak `b`
/// - `trapmf` `[a b c d]`: trapezoid with feet `a`, `d` and shoulders `b`, `c`
/// - `gbellmf` `[a b c]`: `1 / (1 + |(x-c)/a|^(2b))`
/// - `sigmf` `[a c]`: `1 / (1 + exp(-a (x-c)))`
/// - `dsigmf` `[a1 c1 a2 c2]`: `|sigmf(a1,c1) - sigmf(a2,c2)|`
/// - `psigmf` `[a1 c1 a2 c2]`: `sigmf(a1,c1) * sigmf(a2,c2)`
/// - `constant` `[k]` and `linear` `[a1 .. an k]`: Sugeno outputs only (`k`, `a·inputs + k`)
/// - `smf`/`zmf` `[a b]`, `pimf` `[a b c d]`, `linsmf`/`linzmf` `[a b]`: MATLAB's S, Z, Pi and
///   linear S/Z shapes (fuzzylite's SShape, ZShape, PiShape)
/// - fuzzylite's own terms in its parameter order (see `terms.rs`): `ramp` `[start end]`,
///   `concave` `[inflection end]`, `cosine` `[centre width]`, `spike` `[centre width]`,
///   `rectangle`/`arc`/`semiellipse` `[start end]`, `binary` `[start direction]`, `discrete`
///   `[x1 y1 x2 y2 ...]`, `function` (no parameters; [`Mf::formula`])
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MfKind {
    /// MATLAB `gaussmf`, params `[sigma c]`.
    Gaussmf,
    /// MATLAB `gauss2mf`, params `[sig1 c1 sig2 c2]`.
    Gauss2mf,
    /// MATLAB `trimf`, params `[a b c]`.
    Trimf,
    /// MATLAB `trapmf`, params `[a b c d]`.
    Trapmf,
    /// MATLAB `gbellmf`, params `[a b c]` (width, slope, centre).
    Gbellmf,
    /// MATLAB `sigmf`, params `[a c]` (slope, inflection).
    Sigmf,
    /// MATLAB `dsigmf`, params `[a1 c1 a2 c2]`.
    Dsigmf,
    /// MATLAB `psigmf`, params `[a1 c1 a2 c2]`.
    Psigmf,
    /// Sugeno constant output, params `[k]`.
    Constant,
    /// Sugeno linear output, params `[a1 .. an k]` (one coefficient per input, then the constant).
    Linear,
    /// MATLAB `smf` (fuzzylite `SShape`), params `[a b]`.
    Smf,
    /// MATLAB `zmf` (fuzzylite `ZShape`), params `[a b]`.
    Zmf,
    /// MATLAB `pimf` (fuzzylite `PiShape`), params `[a b c d]`.
    Pimf,
    /// MATLAB `linsmf`, params `[a b]`: 0 up to `a`, linear to 1 at `b`.
    Linsmf,
    /// MATLAB `linzmf`, params `[a b]`: 1 up to `a`, linear to 0 at `b`.
    Linzmf,
    /// fuzzylite `Ramp`, params `[start end]`.
    Ramp,
    /// fuzzylite `Concave`, params `[inflection end]`.
    Concave,
    /// fuzzylite `Cosine`, params `[centre width]`.
    Cosine,
    /// fuzzylite `Spike`, params `[centre width]`.
    Spike,
    /// fuzzylite `Rectangle`, params `[start end]`.
    Rectangle,
    /// fuzzylite `Binary`, params `[start direction]`.
    Binary,
    /// fuzzylite `Arc`, params `[start end]`.
    Arc,
    /// fuzzylite `SemiEllipse`, params `[start end]`.
    Semiellipse,
    /// fuzzylite `Discrete`, params `[x1 y1 x2 y2 ...]` (x ascending; linear in between).
    Discrete,
    /// fuzzylite `Function`: the expression in [`Mf::formula`] of `x` and the variables.
    Function,
}

/// Every kind, in menu order.
pub const ALL_KINDS: [MfKind; 25] = [
    MfKind::Trimf,
    MfKind::Trapmf,
    MfKind::Gaussmf,
    MfKind::Gauss2mf,
    MfKind::Gbellmf,
    MfKind::Sigmf,
    MfKind::Dsigmf,
    MfKind::Psigmf,
    MfKind::Smf,
    MfKind::Zmf,
    MfKind::Pimf,
    MfKind::Linsmf,
    MfKind::Linzmf,
    MfKind::Ramp,
    MfKind::Concave,
    MfKind::Cosine,
    MfKind::Spike,
    MfKind::Rectangle,
    MfKind::Binary,
    MfKind::Arc,
    MfKind::Semiellipse,
    MfKind::Discrete,
    MfKind::Function,
    MfKind::Constant,
    MfKind::Linear,
];

impl MfKind {
    /// MATLAB's name of the kind (`"gaussmf"`, ...).
    pub fn name(self) -> &'static str {
        match self {
            MfKind::Gaussmf => "gaussmf",
            MfKind::Gauss2mf => "gauss2mf",
            MfKind::Trimf => "trimf",
            MfKind::Trapmf => "trapmf",
            MfKind::Gbellmf => "gbellmf",
            MfKind::Sigmf => "sigmf",
            MfKind::Dsigmf => "dsigmf",
            MfKind::Psigmf => "psigmf",
            MfKind::Constant => "constant",
            MfKind::Linear => "linear",
            MfKind::Smf => "smf",
            MfKind::Zmf => "zmf",
            MfKind::Pimf => "pimf",
            MfKind::Linsmf => "linsmf",
            MfKind::Linzmf => "linzmf",
            MfKind::Ramp => "ramp",
            MfKind::Concave => "concave",
            MfKind::Cosine => "cosine",
            MfKind::Spike => "spike",
            MfKind::Rectangle => "rectangle",
            MfKind::Binary => "binary",
            MfKind::Arc => "arc",
            MfKind::Semiellipse => "semiellipse",
            MfKind::Discrete => "discrete",
            MfKind::Function => "function",
        }
    }

    /// The name of parameter `i` of a set of this kind that has `n` parameters, as the kind's
    /// own documentation names them (σ and c for `gaussmf`, a b c d for `trapmf`; `linear`: a1 …
    /// an then k; `discrete`: x1 y1 x2 y2 …). Every parameter is in the variable's units but the
    /// slopes (`gbellmf`'s b, the sigmoids' a: 1 / unit) and the exponents.
    pub fn param_name(self, i: usize, n: usize) -> String {
        let fixed: &[&str] = match self {
            MfKind::Gaussmf => &["σ", "c"],
            MfKind::Gauss2mf => &["σ1", "c1", "σ2", "c2"],
            MfKind::Trimf => &["a", "b", "c"],
            MfKind::Trapmf | MfKind::Pimf => &["a", "b", "c", "d"],
            MfKind::Gbellmf => &["a (width)", "b (slope)", "c (centre)"],
            MfKind::Sigmf => &["a (slope)", "c (inflection)"],
            MfKind::Dsigmf | MfKind::Psigmf => &["a1", "c1", "a2", "c2"],
            MfKind::Constant => &["k"],
            MfKind::Smf | MfKind::Zmf | MfKind::Linsmf | MfKind::Linzmf => &["a", "b"],
            MfKind::Ramp | MfKind::Rectangle | MfKind::Arc | MfKind::Semiellipse => {
                &["start", "end"]
            }
            MfKind::Concave => &["inflection", "end"],
            MfKind::Cosine | MfKind::Spike => &["centre", "width"],
            MfKind::Binary => &["start", "direction"],
            MfKind::Linear => {
                return if i + 1 == n {
                    "k".into()
                } else {
                    format!("a{}", i + 1)
                };
            }
            MfKind::Discrete => {
                return format!(
                    "{}{}",
                    if i.is_multiple_of(2) { "x" } else { "y" },
                    i / 2 + 1
                );
            }
            MfKind::Function => &[],
        };
        fixed
            .get(i)
            .map_or_else(|| format!("p{}", i + 1), |s| (*s).to_string())
    }

    /// The kind with MATLAB name `s`, if any.
    pub fn from_name(s: &str) -> Option<Self> {
        ALL_KINDS.into_iter().find(|k| k.name() == s)
    }

    /// True for MATLAB's own kinds (those a `.fis` file can hold).
    pub fn is_matlab(self) -> bool {
        matches!(
            self,
            MfKind::Trimf
                | MfKind::Trapmf
                | MfKind::Gaussmf
                | MfKind::Gauss2mf
                | MfKind::Gbellmf
                | MfKind::Sigmf
                | MfKind::Dsigmf
                | MfKind::Psigmf
                | MfKind::Smf
                | MfKind::Zmf
                | MfKind::Pimf
                | MfKind::Linsmf
                | MfKind::Linzmf
                | MfKind::Constant
                | MfKind::Linear
        )
    }

    /// True for the monotonic kinds fuzzylite's Tsukamoto inference inverts.
    pub fn is_monotonic(self) -> bool {
        matches!(
            self,
            MfKind::Ramp
                | MfKind::Sigmf
                | MfKind::Smf
                | MfKind::Zmf
                | MfKind::Concave
                | MfKind::Arc
        )
    }

    /// Number of parameters the kind takes; `None` for `linear` (one per input plus one).
    pub fn n_params(self) -> Option<usize> {
        Some(match self {
            MfKind::Gaussmf | MfKind::Sigmf => 2,
            MfKind::Trimf | MfKind::Gbellmf => 3,
            MfKind::Gauss2mf | MfKind::Trapmf | MfKind::Dsigmf | MfKind::Psigmf => 4,
            MfKind::Pimf => 4,
            MfKind::Smf
            | MfKind::Zmf
            | MfKind::Linsmf
            | MfKind::Linzmf
            | MfKind::Ramp
            | MfKind::Concave
            | MfKind::Cosine
            | MfKind::Spike
            | MfKind::Rectangle
            | MfKind::Binary
            | MfKind::Arc
            | MfKind::Semiellipse => 2,
            MfKind::Constant => 1,
            MfKind::Function => 0,
            MfKind::Linear | MfKind::Discrete => return None,
        })
    }

    /// True for the Sugeno-only output kinds (`constant`, `linear`, and fuzzylite's
    /// `function`): values, not curves on the universe.
    pub fn is_sugeno_output(self) -> bool {
        matches!(self, MfKind::Constant | MfKind::Linear | MfKind::Function)
    }
}

/// A named membership function: `kind` and its `params` in MATLAB order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mf {
    /// The set's name (e.g. `"NB"`).
    pub name: String,
    /// The shape.
    pub kind: MfKind,
    /// Parameters in MATLAB order (see [`MfKind`]).
    pub params: Vec<f64>,
    /// fuzzylite's height: the membership is scaled by it (default 1).
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub height: f64,
    /// The expression of a `function` term (fuzzylite syntax), else `None`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub formula: Option<String>,
}

fn one() -> f64 {
    1.0
}
fn is_one(h: &f64) -> bool {
    *h == 1.0
}

impl Mf {
    /// A membership function from its parts.
    pub fn new(name: impl Into<String>, kind: MfKind, params: Vec<f64>) -> Self {
        Mf {
            name: name.into(),
            kind,
            params,
            height: 1.0,
            formula: None,
        }
    }

    /// MATLAB `gaussmf(x, [sigma c])`.
    pub fn gauss(name: impl Into<String>, sigma: f64, c: f64) -> Self {
        Mf::new(name, MfKind::Gaussmf, vec![sigma, c])
    }

    /// Indices of the parameters that are positions on the universe (the rest are widths or
    /// slopes); none for the Sugeno output kinds.
    pub fn position_params(&self) -> &'static [usize] {
        match self.kind {
            MfKind::Gaussmf | MfKind::Sigmf => &[1],
            MfKind::Gbellmf => &[2],
            MfKind::Trimf => &[0, 1, 2],
            MfKind::Trapmf => &[0, 1, 2, 3],
            MfKind::Gauss2mf | MfKind::Dsigmf | MfKind::Psigmf => &[1, 3],
            MfKind::Pimf => &[0, 1, 2, 3],
            MfKind::Smf
            | MfKind::Zmf
            | MfKind::Linsmf
            | MfKind::Linzmf
            | MfKind::Ramp
            | MfKind::Concave
            | MfKind::Rectangle
            | MfKind::Arc
            | MfKind::Semiellipse
            | MfKind::Binary => &[0, 1],
            MfKind::Cosine | MfKind::Spike => &[0],
            MfKind::Constant | MfKind::Linear | MfKind::Discrete | MfKind::Function => &[],
        }
    }

    /// The set's centre on its universe (the peak, the plateau's middle, the inflection), or
    /// None for the Sugeno output kinds.
    pub fn centre(&self) -> Option<f64> {
        let p = &self.params;
        let at = |i: usize| p.get(i).copied();
        match self.kind {
            MfKind::Trimf | MfKind::Gaussmf | MfKind::Sigmf => at(1),
            MfKind::Gbellmf => at(2),
            MfKind::Trapmf => Some(0.5 * (at(1)? + at(2)?)),
            MfKind::Gauss2mf | MfKind::Dsigmf | MfKind::Psigmf => Some(0.5 * (at(1)? + at(3)?)),
            MfKind::Pimf => Some(0.5 * (at(1)? + at(2)?)),
            MfKind::Smf
            | MfKind::Zmf
            | MfKind::Linsmf
            | MfKind::Linzmf
            | MfKind::Ramp
            | MfKind::Concave
            | MfKind::Rectangle
            | MfKind::Arc
            | MfKind::Semiellipse
            | MfKind::Binary => Some(0.5 * (at(0)? + at(1)?)),
            MfKind::Cosine | MfKind::Spike => at(0),
            MfKind::Constant | MfKind::Linear | MfKind::Discrete | MfKind::Function => None,
        }
    }

    /// Moves the set by `dx` along its universe: positions shift, widths and slopes stay (the
    /// workbench's drag of a curve).
    pub fn shift(&mut self, dx: f64) {
        for &i in self.position_params() {
            if let Some(v) = self.params.get_mut(i) {
                *v += dx;
            }
        }
    }

    /// Widens (`factor` > 1) or narrows the set about its [`Mf::centre`]: feet and shoulders
    /// move away from the centre by `factor`, Gaussian and bell widths scale by it, sigmoid
    /// slopes divide by it. `factor` must be positive and finite; others are ignored.
    pub fn scale_width(&mut self, factor: f64) {
        let Some(c) = self.centre() else { return };
        if !(factor.is_finite() && factor > 0.0) {
            return;
        }
        let pos = self.position_params();
        let n = self.params.len();
        for i in 0..n {
            let v = &mut self.params[i];
            if pos.contains(&i) {
                *v = c + (*v - c) * factor;
            } else {
                match self.kind {
                    MfKind::Gaussmf | MfKind::Gauss2mf | MfKind::Cosine | MfKind::Spike => {
                        *v *= factor
                    }
                    MfKind::Gbellmf if i == 0 => *v *= factor,
                    MfKind::Sigmf | MfKind::Dsigmf | MfKind::Psigmf => *v /= factor,
                    _ => {}
                }
            }
        }
    }

    /// Why the parameters are unusable, if they are (wrong count, non-finite, zero width,
    /// unordered feet). `n_inputs` sizes `linear`.
    pub fn check(&self, n_inputs: usize) -> Option<String> {
        let p = &self.params;
        if self.kind == MfKind::Discrete {
            let ok = p.len() >= 2 && p.len().is_multiple_of(2);
            let sorted = p
                .chunks(2)
                .zip(p.chunks(2).skip(1))
                .all(|(a, b)| a[0] <= b[0]);
            if !(ok && sorted) {
                return Some(format!(
                    "discrete '{}' takes pairs x y with x ascending, got {} numbers",
                    self.name,
                    p.len()
                ));
            }
        }
        if self.kind == MfKind::Function && self.formula.is_none() {
            return Some(format!("function '{}' has no formula", self.name));
        }
        if !self.height.is_finite() {
            return Some(format!("'{}' has a non-finite height", self.name));
        }
        let want = self
            .kind
            .n_params()
            .unwrap_or(if self.kind == MfKind::Discrete {
                p.len()
            } else {
                n_inputs + 1
            });
        if p.len() != want {
            return Some(format!(
                "{} '{}' takes {} parameters, got {}",
                self.kind.name(),
                self.name,
                want,
                p.len()
            ));
        }
        let binary_dir =
            |i: usize, v: &f64| self.kind == MfKind::Binary && i == 1 && v.is_infinite();
        if p.iter()
            .enumerate()
            .any(|(i, v)| !v.is_finite() && !binary_dir(i, v))
        {
            return Some(format!(
                "{} '{}' has a non-finite parameter",
                self.kind.name(),
                self.name
            ));
        }
        let bad = match self.kind {
            MfKind::Gaussmf => (p[0] == 0.0).then_some("sigma must not be 0"),
            MfKind::Gauss2mf => (p[0] == 0.0 || p[2] == 0.0).then_some("sigmas must not be 0"),
            MfKind::Gbellmf => (p[0] == 0.0).then_some("width a must not be 0"),
            MfKind::Trimf => (!(p[0] <= p[1] && p[1] <= p[2])).then_some("needs a <= b <= c"),
            MfKind::Trapmf => (!(p[0] <= p[1] && p[1] <= p[2] && p[2] <= p[3]))
                .then_some("needs a <= b <= c <= d"),
            _ => None,
        };
        bad.map(|m| format!("{} '{}': {m}", self.kind.name(), self.name))
    }

    /// Degree of membership of `x`, in [0, 1], as MATLAB's function of the same name computes
    /// it. For `constant`/`linear` use [`Mf::sugeno_value`]; here they return 0.
    /// Assumes [`Mf::check`] passed (it never panics, but may return NaN otherwise).
    /// A `function` term evaluates to NaN here: the [`super::Evaluator`] evaluates it.
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        let y = eval_kind(self.kind, &self.params, x);
        if self.height == 1.0 {
            y
        } else {
            self.height * y
        }
    }

    /// fuzzylite's Tsukamoto inverse: the `x` where this monotonic set reaches degree `y`
    /// (NaN for the other kinds).
    pub fn tsukamoto(&self, y: f64) -> f64 {
        super::terms::tsukamoto(self.kind, &self.params, self.height, y)
    }

    /// The crisp value of a Sugeno output term for the given (clamped) inputs.
    pub fn sugeno_value(&self, inputs: &[f64]) -> f64 {
        match self.kind {
            MfKind::Constant => self.params.first().copied().unwrap_or(0.0),
            MfKind::Linear => {
                let n = self.params.len().saturating_sub(1);
                let lin: f64 = self.params[..n]
                    .iter()
                    .zip(inputs)
                    .map(|(a, x)| a * x)
                    .sum();
                lin + self.params.get(n).copied().unwrap_or(0.0)
            }
            _ => 0.0,
        }
    }
}

#[inline]
fn gauss(x: f64, sigma: f64, c: f64) -> f64 {
    let d = x - c;
    (-(d * d) / (2.0 * sigma * sigma)).exp()
}

#[inline]
fn sig(x: f64, a: f64, c: f64) -> f64 {
    1.0 / (1.0 + (-a * (x - c)).exp())
}

/// Membership of `x` for `kind` with MATLAB-order `p` (length already checked).
#[inline]
pub(crate) fn eval_kind(kind: MfKind, p: &[f64], x: f64) -> f64 {
    match kind {
        MfKind::Gaussmf => gauss(x, p[0], p[1]),
        MfKind::Gauss2mf => {
            let l = if x <= p[1] { gauss(x, p[0], p[1]) } else { 1.0 };
            let r = if x <= p[3] { 1.0 } else { gauss(x, p[2], p[3]) };
            l * r
        }
        MfKind::Trimf => {
            let (a, b, c) = (p[0], p[1], p[2]);
            // MATLAB trimf: shoulders 0, slopes only where the feet differ, 1 exactly at b.
            if x == b {
                1.0
            } else if x <= a || x >= c {
                0.0
            } else if x < b {
                if a != b { (x - a) / (b - a) } else { 0.0 }
            } else if b != c {
                (c - x) / (c - b)
            } else {
                0.0
            }
        }
        MfKind::Trapmf => {
            let (a, b, c, d) = (p[0], p[1], p[2], p[3]);
            let y1 = if x >= b {
                1.0
            } else if x < a {
                0.0
            } else if a != b {
                (x - a) / (b - a)
            } else {
                0.0
            };
            let y2 = if x <= c {
                1.0
            } else if x > d {
                0.0
            } else if c != d {
                (d - x) / (d - c)
            } else {
                0.0
            };
            y1.min(y2)
        }
        MfKind::Gbellmf => {
            let t = ((x - p[2]) / p[0]).abs();
            1.0 / (1.0 + t.powf(2.0 * p[1]))
        }
        MfKind::Sigmf => sig(x, p[0], p[1]),
        MfKind::Dsigmf => (sig(x, p[0], p[1]) - sig(x, p[2], p[3])).abs(),
        MfKind::Psigmf => sig(x, p[0], p[1]) * sig(x, p[2], p[3]),
        MfKind::Constant | MfKind::Linear => 0.0,
        _ => super::terms::eval_more(kind, p, x),
    }
}

#[cfg(test)]
mod drag_tests {
    use super::*;

    fn grid(r: [f64; 2]) -> Vec<f64> {
        (0..=400)
            .map(|k| r[0] + (r[1] - r[0]) * k as f64 / 400.0)
            .collect()
    }

    /// One set of every kind that is a curve on its universe (not the Sugeno outputs).
    fn every_curve_kind() -> [Mf; 8] {
        [
            Mf::new("tri", MfKind::Trimf, vec![-1.0, 0.0, 2.0]),
            Mf::new("trap", MfKind::Trapmf, vec![-2.0, -1.0, 1.0, 3.0]),
            Mf::gauss("g", 0.7, 0.3),
            Mf::new("g2", MfKind::Gauss2mf, vec![0.5, -0.5, 0.9, 0.5]),
            Mf::new("bell", MfKind::Gbellmf, vec![1.0, 2.5, 0.2]),
            Mf::new("sig", MfKind::Sigmf, vec![4.0, 0.5]),
            Mf::new("dsig", MfKind::Dsigmf, vec![5.0, -1.0, 5.0, 1.0]),
            Mf::new("psig", MfKind::Psigmf, vec![5.0, -1.0, -5.0, 1.0]),
        ]
    }

    /// Shifting by dx moves the whole curve: mu'(x) = mu(x - dx) for every kind.
    #[test]
    fn shift_moves_the_curve_without_changing_its_shape() {
        let sets = every_curve_kind();
        for m in sets {
            let mut s = m.clone();
            s.shift(0.37);
            for x in grid([-4.0, 4.0]) {
                let d = (s.eval(x) - m.eval(x - 0.37)).abs();
                assert!(d < 1e-12, "{}: {d} at {x}", m.name);
            }
            assert!((s.centre().unwrap() - m.centre().unwrap() - 0.37).abs() < 1e-12);
        }
    }

    /// Scaling the width by f about the centre c: mu'(x) = mu(c + (x - c) / f).
    #[test]
    fn scale_width_stretches_about_the_centre() {
        let sets = every_curve_kind();
        for f in [0.5, 1.8] {
            for m in &sets {
                let c = m.centre().unwrap();
                let mut s = m.clone();
                s.scale_width(f);
                assert!((s.centre().unwrap() - c).abs() < 1e-12, "{}", m.name);
                for x in grid([-4.0, 4.0]) {
                    let d = (s.eval(x) - m.eval(c + (x - c) / f)).abs();
                    assert!(d < 1e-12, "{} x{f}: {d} at {x}", m.name);
                }
            }
        }
        let mut k = Mf::new("k", MfKind::Constant, vec![2.0]);
        k.shift(1.0);
        k.scale_width(2.0);
        assert_eq!(k.params, vec![2.0], "Sugeno constants are not curves");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(kind: MfKind, p: &[f64]) -> Mf {
        Mf::new("t", kind, p.to_vec())
    }
    fn close(a: f64, b: f64) {
        assert!((a - b).abs() < 1e-12, "{a} != {b}");
    }

    /// Every parameter of every kind has a name, distinct within the set, and the named ones
    /// are the kinds' documented ones.
    #[test]
    fn every_parameter_has_a_distinct_name() {
        for kind in ALL_KINDS {
            let n = kind.n_params().unwrap_or(6);
            let names: Vec<String> = (0..n).map(|i| kind.param_name(i, n)).collect();
            for (i, a) in names.iter().enumerate() {
                assert!(!a.starts_with('p'), "{kind:?} {i}: {a}");
                assert!(!names[..i].contains(a), "{kind:?}: {a} twice");
            }
        }
        assert_eq!(MfKind::Gaussmf.param_name(0, 2), "σ");
        assert_eq!(MfKind::Linear.param_name(2, 3), "k");
        assert_eq!(MfKind::Discrete.param_name(3, 4), "y2");
    }

    #[test]
    fn gaussmf_sigma_then_centre() {
        let g = m(MfKind::Gaussmf, &[2.0, 1.0]);
        close(g.eval(1.0), 1.0);
        close(g.eval(3.0), (-0.5f64).exp()); // one sigma away
        close(g.eval(-3.0), (-2.0f64).exp()); // two sigmas away
    }

    #[test]
    fn gauss2mf_plateau_and_tails() {
        let g = m(MfKind::Gauss2mf, &[1.0, 0.0, 2.0, 3.0]);
        close(g.eval(1.5), 1.0);
        close(g.eval(-1.0), (-0.5f64).exp());
        close(g.eval(5.0), (-0.5f64).exp());
    }

    #[test]
    fn trimf_values_and_degenerate_feet() {
        let t = m(MfKind::Trimf, &[0.0, 1.0, 3.0]);
        close(t.eval(0.5), 0.5);
        close(t.eval(2.0), 0.5);
        close(t.eval(1.0), 1.0);
        close(t.eval(-1.0), 0.0);
        close(t.eval(3.0), 0.0);
        let left = m(MfKind::Trimf, &[0.0, 0.0, 2.0]);
        close(left.eval(0.0), 1.0);
        close(left.eval(1.0), 0.5);
        close(left.eval(-0.1), 0.0);
    }

    #[test]
    fn trapmf_values() {
        let t = m(MfKind::Trapmf, &[0.0, 1.0, 2.0, 4.0]);
        close(t.eval(0.25), 0.25);
        close(t.eval(1.5), 1.0);
        close(t.eval(3.0), 0.5);
        close(t.eval(4.0), 0.0);
        let sq = m(MfKind::Trapmf, &[1.0, 1.0, 2.0, 2.0]);
        close(sq.eval(1.0), 1.0);
        close(sq.eval(2.0), 1.0);
        close(sq.eval(2.5), 0.0);
    }

    #[test]
    fn gbellmf_sigmf_dsig_psig() {
        let b = m(MfKind::Gbellmf, &[2.0, 1.0, 0.0]);
        close(b.eval(2.0), 0.5);
        close(b.eval(4.0), 1.0 / 5.0);
        let s = m(MfKind::Sigmf, &[2.0, 1.0]);
        close(s.eval(1.0), 0.5);
        close(s.eval(2.0), 1.0 / (1.0 + (-2.0f64).exp()));
        let d = m(MfKind::Dsigmf, &[2.0, 1.0, 2.0, 1.0]);
        close(d.eval(0.3), 0.0);
        let p = m(MfKind::Psigmf, &[2.0, 1.0, -2.0, 1.0]);
        close(p.eval(1.0), 0.25);
    }

    #[test]
    fn check_rejects_bad_params() {
        assert!(m(MfKind::Gaussmf, &[0.0, 1.0]).check(2).is_some());
        assert!(m(MfKind::Trimf, &[1.0, 0.0, 2.0]).check(2).is_some());
        assert!(m(MfKind::Trimf, &[0.0, 1.0]).check(2).is_some());
        assert!(m(MfKind::Linear, &[1.0, 2.0]).check(2).is_some());
        assert!(m(MfKind::Linear, &[1.0, 2.0, 3.0]).check(2).is_none());
        assert!(m(MfKind::Sigmf, &[f64::NAN, 1.0]).check(1).is_some());
    }
}
