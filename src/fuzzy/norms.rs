//! Fuzzy operators: t-norms (AND, implication), s-norms (OR, aggregation), hedges, rule
//! activation methods, and the per-dialect options (rule blocks, output options) that
//! fuzzylite's `.fll` files carry beyond MATLAB's model.

use serde::{Deserialize, Serialize};

/// A t-norm: AND of a rule's terms, or implication. Serde names are MATLAB's / Octave's.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum TNorm {
    /// `min(a, b)`.
    #[default]
    Min,
    /// `a * b` (algebraic product).
    Prod,
    /// Bounded difference `max(0, a + b - 1)` (Łukasiewicz).
    BoundedDifference,
    /// Drastic product: `min(a, b)` if `max(a, b) == 1`, else 0.
    DrasticProduct,
    /// Einstein product `a b / (2 - (a + b - a b))`.
    EinsteinProduct,
    /// Hamacher product `a b / (a + b - a b)` (0 when `a + b == 0`).
    HamacherProduct,
    /// Nilpotent minimum: `min(a, b)` if `a + b > 1`, else 0 (fuzzylite).
    NilpotentMinimum,
}

impl TNorm {
    /// Every t-norm, in menu order.
    pub const ALL: [TNorm; 7] = [
        TNorm::Min,
        TNorm::Prod,
        TNorm::BoundedDifference,
        TNorm::DrasticProduct,
        TNorm::EinsteinProduct,
        TNorm::HamacherProduct,
        TNorm::NilpotentMinimum,
    ];

    /// `T(a, b)`, as fuzzylite and Octave's toolkit define it.
    #[inline]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            TNorm::Min => a.min(b),
            TNorm::Prod => a * b,
            TNorm::BoundedDifference => (a + b - 1.0).max(0.0),
            TNorm::DrasticProduct => {
                if a.max(b) == 1.0 {
                    a.min(b)
                } else {
                    0.0
                }
            }
            TNorm::EinsteinProduct => (a * b) / (2.0 - (a + b - a * b)),
            TNorm::HamacherProduct => {
                if a + b != 0.0 {
                    (a * b) / (a + b - a * b)
                } else {
                    0.0
                }
            }
            TNorm::NilpotentMinimum => {
                if a + b > 1.0 {
                    a.min(b)
                } else {
                    0.0
                }
            }
        }
    }

    /// The `.fis` name (MATLAB's `min`/`prod`, Octave's `*_product` for the others).
    pub fn fis_name(self) -> &'static str {
        match self {
            TNorm::Min => "min",
            TNorm::Prod => "prod",
            TNorm::BoundedDifference => "bounded_difference",
            TNorm::DrasticProduct => "drastic_product",
            TNorm::EinsteinProduct => "einstein_product",
            TNorm::HamacherProduct => "hamacher_product",
            TNorm::NilpotentMinimum => "nilpotent_minimum",
        }
    }

    /// The t-norm with `.fis` name `s` (`algebraic_product` is `prod`).
    pub fn from_fis_name(s: &str) -> Option<TNorm> {
        match s {
            "algebraic_product" => Some(TNorm::Prod),
            _ => TNorm::ALL.into_iter().find(|t| t.fis_name() == s),
        }
    }

    /// fuzzylite's class name.
    pub fn fll_name(self) -> &'static str {
        match self {
            TNorm::Min => "Minimum",
            TNorm::Prod => "AlgebraicProduct",
            TNorm::BoundedDifference => "BoundedDifference",
            TNorm::DrasticProduct => "DrasticProduct",
            TNorm::EinsteinProduct => "EinsteinProduct",
            TNorm::HamacherProduct => "HamacherProduct",
            TNorm::NilpotentMinimum => "NilpotentMinimum",
        }
    }

    /// The t-norm with fuzzylite class name `s`.
    pub fn from_fll_name(s: &str) -> Option<TNorm> {
        TNorm::ALL.into_iter().find(|t| t.fll_name() == s)
    }
}

/// An s-norm: OR of a rule's terms, or aggregation of the rules' output sets.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum SNorm {
    /// `max(a, b)`.
    #[default]
    Max,
    /// Probabilistic (algebraic) sum `a + b - a b`.
    Probor,
    /// Unbounded sum `a + b` (MATLAB's `sum` aggregation).
    Sum,
    /// Bounded sum `min(1, a + b)`.
    BoundedSum,
    /// Drastic sum: `max(a, b)` if `min(a, b) == 0`, else 1.
    DrasticSum,
    /// Einstein sum `(a + b) / (1 + a b)`.
    EinsteinSum,
    /// Hamacher sum `(a + b - 2 a b) / (1 - a b)` (1 when `a b == 1`).
    HamacherSum,
    /// Nilpotent maximum: `max(a, b)` if `a + b < 1`, else 1 (fuzzylite).
    NilpotentMaximum,
    /// Normalised sum `(a + b) / max(1, a + b)` (fuzzylite).
    NormalizedSum,
}

impl SNorm {
    /// Every s-norm, in menu order.
    pub const ALL: [SNorm; 9] = [
        SNorm::Max,
        SNorm::Probor,
        SNorm::Sum,
        SNorm::BoundedSum,
        SNorm::DrasticSum,
        SNorm::EinsteinSum,
        SNorm::HamacherSum,
        SNorm::NilpotentMaximum,
        SNorm::NormalizedSum,
    ];

    /// `S(a, b)`, as fuzzylite and Octave's toolkit define it.
    #[inline]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            SNorm::Max => a.max(b),
            SNorm::Probor => a + b - a * b,
            SNorm::Sum => a + b,
            SNorm::BoundedSum => (a + b).min(1.0),
            SNorm::DrasticSum => {
                if a.min(b) == 0.0 {
                    a.max(b)
                } else {
                    1.0
                }
            }
            SNorm::EinsteinSum => (a + b) / (1.0 + a * b),
            SNorm::HamacherSum => {
                if a * b != 1.0 {
                    (a + b - 2.0 * a * b) / (1.0 - a * b)
                } else {
                    1.0
                }
            }
            SNorm::NilpotentMaximum => {
                if a + b < 1.0 {
                    a.max(b)
                } else {
                    1.0
                }
            }
            SNorm::NormalizedSum => (a + b) / (a + b).max(1.0),
        }
    }

    /// The `.fis` name (MATLAB's `max`/`probor`/`sum`, Octave's `*_sum` for the others).
    pub fn fis_name(self) -> &'static str {
        match self {
            SNorm::Max => "max",
            SNorm::Probor => "probor",
            SNorm::Sum => "sum",
            SNorm::BoundedSum => "bounded_sum",
            SNorm::DrasticSum => "drastic_sum",
            SNorm::EinsteinSum => "einstein_sum",
            SNorm::HamacherSum => "hamacher_sum",
            SNorm::NilpotentMaximum => "nilpotent_maximum",
            SNorm::NormalizedSum => "normalized_sum",
        }
    }

    /// The s-norm with `.fis` name `s` (`algebraic_sum` is `probor`).
    pub fn from_fis_name(s: &str) -> Option<SNorm> {
        match s {
            "algebraic_sum" => Some(SNorm::Probor),
            _ => SNorm::ALL.into_iter().find(|t| t.fis_name() == s),
        }
    }

    /// fuzzylite's class name.
    pub fn fll_name(self) -> &'static str {
        match self {
            SNorm::Max => "Maximum",
            SNorm::Probor => "AlgebraicSum",
            SNorm::Sum => "UnboundedSum",
            SNorm::BoundedSum => "BoundedSum",
            SNorm::DrasticSum => "DrasticSum",
            SNorm::EinsteinSum => "EinsteinSum",
            SNorm::HamacherSum => "HamacherSum",
            SNorm::NilpotentMaximum => "NilpotentMaximum",
            SNorm::NormalizedSum => "NormalizedSum",
        }
    }

    /// The s-norm with fuzzylite class name `s`.
    pub fn from_fll_name(s: &str) -> Option<SNorm> {
        SNorm::ALL.into_iter().find(|t| t.fll_name() == s)
    }
}

/// A linguistic hedge of a rule proposition, applied to a membership degree (antecedent) or
/// to the rule's activation degree (consequent; Octave's Mamdani: to the output set), last
/// written first. `Power`/`Root` are Octave's toolkit's (a `.fis` index `2.30` is MF 2 with
/// hedge 3: `mu^3`, and `height^(1/3)` in a Sugeno consequent).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Hedge {
    /// `1 - x`.
    Not,
    /// `x^2`.
    Very,
    /// `sqrt(x)`.
    Somewhat,
    /// `2x^2` below 0.5, `1 - 2(1-x)^2` above.
    Extremely,
    /// `sqrt(x/2)` below 0.5, `1 - sqrt((1-x)/2)` above.
    Seldom,
    /// Octave: `x^(k/10)`.
    Power(u8),
    /// Octave: `x^(10/k)`.
    Root(u8),
}

impl Hedge {
    /// The hedged degree.
    #[inline]
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Hedge::Not => 1.0 - x,
            Hedge::Very => x * x,
            Hedge::Somewhat => x.sqrt(),
            Hedge::Extremely => {
                if x <= 0.5 {
                    2.0 * x * x
                } else {
                    1.0 - 2.0 * (1.0 - x) * (1.0 - x)
                }
            }
            Hedge::Seldom => {
                if x <= 0.5 {
                    (0.5 * x).sqrt()
                } else {
                    1.0 - (0.5 * (1.0 - x)).sqrt()
                }
            }
            Hedge::Power(k) => x.powf(f64::from(k) / 10.0),
            Hedge::Root(k) => x.powf(1.0 / (f64::from(k) / 10.0)),
        }
    }

    /// Octave's hedge number (`k / 10`) of a `Power`/`Root` hedge.
    pub fn octave_tenths(self) -> Option<u8> {
        match self {
            Hedge::Power(k) | Hedge::Root(k) => Some(k),
            _ => None,
        }
    }

    /// The hedge's word in a fuzzylite rule (empty for Octave's numeric hedges).
    pub fn word(self) -> &'static str {
        match self {
            Hedge::Not => "not",
            Hedge::Very => "very",
            Hedge::Somewhat => "somewhat",
            Hedge::Extremely => "extremely",
            Hedge::Seldom => "seldom",
            Hedge::Power(_) | Hedge::Root(_) => "",
        }
    }

    /// The hedge named by `w`, if any.
    pub fn from_word(w: &str) -> Option<Hedge> {
        Some(match w {
            "not" => Hedge::Not,
            "very" => Hedge::Very,
            "somewhat" => Hedge::Somewhat,
            "extremely" => Hedge::Extremely,
            "seldom" => Hedge::Seldom,
            _ => return None,
        })
    }

    /// Applies `hedges` (as written, left to right) to `x`: the last one first.
    #[inline]
    pub fn chain(hedges: &[Hedge], x: f64) -> f64 {
        hedges.iter().rev().fold(x, |y, h| h.apply(y))
    }
}

/// A comparison of fuzzylite's `Threshold` activation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Comparator {
    /// `<`.
    Lt,
    /// `<=`.
    Le,
    /// `==`.
    Eq,
    /// `!=`.
    Ne,
    /// `>=`.
    Ge,
    /// `>`.
    Gt,
}

impl Comparator {
    /// Every comparator with its symbol.
    pub const SYMBOLS: [(Comparator, &'static str); 6] = [
        (Comparator::Lt, "<"),
        (Comparator::Le, "<="),
        (Comparator::Eq, "=="),
        (Comparator::Ne, "!="),
        (Comparator::Ge, ">="),
        (Comparator::Gt, ">"),
    ];

    /// `a op b`.
    pub fn holds(self, a: f64, b: f64) -> bool {
        match self {
            Comparator::Lt => a < b,
            Comparator::Le => a <= b,
            Comparator::Eq => a == b,
            Comparator::Ne => a != b,
            Comparator::Ge => a >= b,
            Comparator::Gt => a > b,
        }
    }

    /// The symbol (`>=`, ...).
    pub fn symbol(self) -> &'static str {
        Comparator::SYMBOLS
            .iter()
            .find(|(c, _)| *c == self)
            .map_or("", |(_, s)| s)
    }
}

/// Which rules of a block fire (fuzzylite's activation methods; MATLAB: always `General`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Activation {
    /// Every rule.
    #[default]
    General,
    /// The first `rules` rules (in order) whose degree is > 0 and >= `threshold`.
    First {
        /// How many rules.
        rules: usize,
        /// Minimum degree.
        threshold: f64,
    },
    /// As `First`, counting from the last rule.
    Last {
        /// How many rules.
        rules: usize,
        /// Minimum degree.
        threshold: f64,
    },
    /// The `n` rules of highest degree (> 0; earlier rules first on ties).
    Highest(usize),
    /// The `n` rules of lowest degree (> 0; earlier rules first on ties).
    Lowest(usize),
    /// Every rule of degree > 0, degrees divided by their sum.
    Proportional,
    /// The rules whose degree satisfies `degree cmp value`.
    Threshold {
        /// The comparison.
        cmp: Comparator,
        /// The value compared with.
        value: f64,
    },
}

impl Activation {
    /// True for [`Activation::General`].
    pub fn is_general(&self) -> bool {
        *self == Activation::General
    }
}

/// How a file's dialect decides where MATLAB and fuzzylite differ by design.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Dialect {
    /// MATLAB's `evalfis` (`.fis`, and halfstep's own systems): inputs clamped; Mamdani
    /// outputs sampled on `resolution` points including both range ends; MOM/SOM/LOM on
    /// MATLAB's definitions; an output no rule fires for is the midpoint of its range.
    #[default]
    Matlab,
    /// fuzzylite (`.fll`): inputs clamped only with `lock-range`; integral defuzzifiers on
    /// the midpoints of `resolution` intervals (default 1000); fuzzylite's MOM/SOM/LOM and
    /// bisector; weighted defuzzifiers group the activated terms; an output no rule fires
    /// for is NaN, then the previous value (`lock-previous`), then `default`.
    Fuzzylite,
    /// Octave's fuzzy-logic-toolkit `evalfis`: as MATLAB, except centroid by `trapz`,
    /// SOM/LOM by `x`, Sugeno singletons at one location combined by `AggMethod`, and NaN
    /// (not the midpoint) when no rule fires. Chosen explicitly (`fis batch --dialect octave`).
    Octave,
}

impl Dialect {
    /// True for MATLAB's family ([`Dialect::Matlab`], [`Dialect::Octave`]).
    pub fn is_matlab(&self) -> bool {
        matches!(self, Dialect::Matlab | Dialect::Octave)
    }

    /// True for [`Dialect::Matlab`], the default.
    pub fn is_default(&self) -> bool {
        *self == Dialect::Matlab
    }
}

/// A further rule block (fuzzylite): its own operators and activation. Rules name their
/// block by [`super::Rule::block`]; block 0 is the system's own operators.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Block {
    /// The block's name.
    #[serde(default)]
    pub name: String,
    /// Conjunction.
    #[serde(default)]
    pub and_method: TNorm,
    /// Disjunction.
    #[serde(default)]
    pub or_method: SNorm,
    /// Implication.
    #[serde(default)]
    pub imp_method: TNorm,
    /// Activation.
    #[serde(default, skip_serializing_if = "Activation::is_general")]
    pub activation: Activation,
}

/// Per-variable options beyond MATLAB's model (fuzzylite); all `None`/false by default, which
/// is MATLAB's behaviour.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct VarOpts {
    /// Output: its own aggregation (else the system's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aggregation: Option<SNorm>,
    /// Output: its own defuzzifier (else the system's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub defuzz: Option<super::Defuzz>,
    /// Output: its own resolution (else the system's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub resolution: Option<usize>,
    /// Output (fuzzylite dialect): the value when no rule fires (`None` = NaN).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub default: Option<f64>,
    /// Output (fuzzylite dialect): keep the previous value when no rule fires.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub lock_previous: bool,
    /// fuzzylite dialect: clamp the variable's value to its range.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub lock_range: bool,
    /// Weighted output (fuzzylite): `Some(true)` Tsukamoto, `Some(false)` Takagi-Sugeno,
    /// `None` inferred from the terms (fuzzylite's `Automatic`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tsukamoto: Option<bool>,
}

impl VarOpts {
    /// True when every option is at its default.
    pub fn is_default(&self) -> bool {
        *self == VarOpts::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn norms_have_their_identities_and_names() {
        for t in TNorm::ALL {
            for a in [0.0, 0.3, 0.8, 1.0] {
                assert!((t.apply(a, 1.0) - a).abs() < 1e-12, "{t:?} {a}");
                assert_eq!(t.apply(a, 0.0), 0.0, "{t:?}");
            }
            assert_eq!(TNorm::from_fis_name(t.fis_name()), Some(t));
            assert_eq!(TNorm::from_fll_name(t.fll_name()), Some(t));
        }
        for s in SNorm::ALL {
            for a in [0.0, 0.3, 0.8, 1.0] {
                assert!((s.apply(a, 0.0) - a).abs() < 1e-12, "{s:?} {a}");
            }
            assert_eq!(SNorm::from_fis_name(s.fis_name()), Some(s));
            assert_eq!(SNorm::from_fll_name(s.fll_name()), Some(s));
        }
        assert!((TNorm::EinsteinProduct.apply(0.5, 0.5) - 0.2).abs() < 1e-12);
        assert!((SNorm::EinsteinSum.apply(0.5, 0.5) - 0.8).abs() < 1e-12);
        assert!((TNorm::HamacherProduct.apply(0.5, 0.5) - 1.0 / 3.0).abs() < 1e-12);
        assert_eq!(TNorm::from_fis_name("algebraic_product"), Some(TNorm::Prod));
    }

    #[test]
    fn hedges_apply_last_written_first() {
        assert!((Hedge::chain(&[Hedge::Not, Hedge::Very], 0.5) - 0.75).abs() < 1e-12);
        assert!((Hedge::Extremely.apply(0.25) - 0.125).abs() < 1e-12);
        assert!((Hedge::Seldom.apply(0.5) - 0.5).abs() < 1e-12);
    }
}
