//! fuzzylite `Function` terms: the expression compiled by the `exmex` crate (f64 arithmetic,
//! `^`, the usual functions), with fuzzylite's extra names (`fabs`, `pow`, `fmod`, `lt`,
//! `le`, `gt`, `ge`, `eq`, `neq`, `log1p`, `expm1`, `pi`).

use exmex::prelude::*;
use exmex::{BinOp, FloatOpsFactory, MakeOperators, Operator};

/// exmex's float operators plus fuzzylite's.
#[derive(Clone, Debug)]
pub(crate) struct FlOps;

fn bin<'a>(name: &'a str, apply: fn(f64, f64) -> f64) -> Operator<'a, f64> {
    Operator::make_bin(
        name,
        BinOp {
            apply,
            prio: 0,
            is_commutative: false,
        },
    )
}

impl MakeOperators<f64> for FlOps {
    fn make<'a>() -> Vec<Operator<'a, f64>> {
        let mut ops = FloatOpsFactory::<f64>::make();
        ops.push(Operator::make_bin(
            "%",
            BinOp {
                apply: |a, b| a % b,
                prio: 1,
                is_commutative: false,
            },
        ));
        ops.push(Operator::make_unary("fabs", |a| a.abs()));
        ops.push(Operator::make_unary("log1p", |a| a.ln_1p()));
        ops.push(Operator::make_unary("expm1", |a| a.exp_m1()));
        ops.push(Operator::make_constant("pi", std::f64::consts::PI));
        ops.push(bin("pow", f64::powf));
        ops.push(bin("fmod", |a, b| a % b));
        ops.push(bin("lt", |a, b| f64::from(a < b)));
        ops.push(bin("le", |a, b| f64::from(a <= b)));
        ops.push(bin("gt", |a, b| f64::from(a > b)));
        ops.push(bin("ge", |a, b| f64::from(a >= b)));
        ops.push(bin("eq", |a, b| f64::from(a == b)));
        ops.push(bin("neq", |a, b| f64::from(a != b)));
        ops
    }
}

/// Where one variable of a compiled formula takes its value from.
#[derive(Clone, Copy, Debug)]
enum Slot {
    /// The term's argument.
    X,
    /// The current value of variable `k` (inputs first, then outputs).
    Var(usize),
}

/// A compiled `Function` formula.
#[derive(Clone, Debug)]
pub(crate) struct Formula {
    expr: FlatEx<f64, FlOps>,
    slots: Vec<Slot>,
}

impl Formula {
    /// Compiles `text`; `names` are the system's variables (inputs, then outputs).
    pub(crate) fn compile(text: &str, names: &[&str]) -> Result<Formula, String> {
        let expr = FlatEx::<f64, FlOps>::parse(text)
            .map_err(|e| format!("function '{text}': {}", e.msg()))?;
        let mut slots = Vec::new();
        for v in expr.var_names() {
            if v == "x" {
                slots.push(Slot::X);
            } else if let Some(k) = names.iter().position(|n| n == v) {
                slots.push(Slot::Var(k));
            } else {
                return Err(format!("function '{text}': unknown variable '{v}'"));
            }
        }
        Ok(Formula { expr, slots })
    }

    /// True when the formula uses only `x` (so it can be tabulated).
    pub(crate) fn only_x(&self) -> bool {
        self.slots.iter().all(|s| matches!(s, Slot::X))
    }

    /// Number of variables (the scratch length [`Formula::eval`] needs).
    pub(crate) fn n_vars(&self) -> usize {
        self.slots.len()
    }

    /// The value at `x` with the variables' current `values`; `scratch` has
    /// [`Formula::n_vars`] entries. NaN when the expression cannot be evaluated.
    pub(crate) fn eval(&self, x: f64, values: &[f64], scratch: &mut [f64]) -> f64 {
        for (s, slot) in scratch.iter_mut().zip(&self.slots) {
            *s = match *slot {
                Slot::X => x,
                Slot::Var(k) => values.get(k).copied().unwrap_or(f64::NAN),
            };
        }
        self.expr
            .eval(&scratch[..self.slots.len()])
            .unwrap_or(f64::NAN)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fuzzylite_syntax_evaluates() {
        let f = Formula::compile(
            "lt(x, 0.333) * (x - 0) / (0.333 - 0) + eq(x, 0.333)",
            &["obstacle"],
        )
        .unwrap();
        let mut s = vec![0.0; f.n_vars()];
        assert!((f.eval(0.1665, &[], &mut s) - 0.5).abs() < 1e-12);
        assert_eq!(f.eval(0.333, &[], &mut s), 1.0);
        let g = Formula::compile("sin(inputX)/inputX + 2^3 + fabs(-1) + 1/2", &["inputX"]).unwrap();
        let mut s = vec![0.0; g.n_vars()];
        let v = g.eval(0.0, &[1.0], &mut s);
        assert!((v - (1f64.sin() + 8.0 + 1.0 + 0.5)).abs() < 1e-12, "{v}");
        assert!(!g.only_x() && f.only_x());
        assert!(
            Formula::compile("y + 1", &["a"])
                .unwrap_err()
                .contains("'y'")
        );
        assert!(Formula::compile("(1 +", &["a"]).is_err());
    }
}
