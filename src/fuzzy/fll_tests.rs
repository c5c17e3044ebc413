//! Tests of the `.fll` reader and writer.

use super::*;
use crate::fuzzy::{AggMethod, AndMethod, DEFAULT_RESOLUTION, ImpMethod, OrMethod, VarOpts};

/// A system read back from `.fll` with its fuzzylite options dropped (MATLAB dialect).
fn strip(mut f: Fis) -> Fis {
    f.dialect = Dialect::Matlab;
    for v in f.inputs.iter_mut().chain(f.outputs.iter_mut()) {
        v.opts = VarOpts::default();
    }
    f.blocks.clear();
    f
}

#[test]
fn gaussian_is_centre_then_width() {
    let f = Fis::paper_default();
    let text = to_fll_string(&f).unwrap();
    let sigma = f.inputs[0].mfs[0].params[0];
    assert!(
        text.contains(&format!("term: NB Gaussian -0.1 {sigma}")),
        "{text}"
    );
    let t = parse_term("a Gaussian 2 0.5").unwrap();
    assert_eq!(t.params, vec![0.5, 2.0]);
    let b = parse_term("b Bell 1 2 3").unwrap();
    assert_eq!((b.kind, b.params), (MfKind::Gbellmf, vec![2.0, 3.0, 1.0]));
    let s = parse_term("s Sigmoid 0.5 10").unwrap();
    assert_eq!(s.params, vec![10.0, 0.5]);
    assert_eq!(
        parse_term("h Triangle 0 1 2 1").unwrap().params,
        vec![0.0, 1.0, 2.0]
    );
    assert_eq!(parse_term("h Triangle 0 1 2 0.5").unwrap().height, 0.5);
    assert!(
        parse_term("h Triangle 0 1")
            .unwrap_err()
            .contains("takes 3")
    );
}

#[test]
fn paper_default_round_trips_exactly() {
    let f = Fis::paper_default();
    let back = strip(from_fll_str(&to_fll_string(&f).unwrap(), "t.fll").unwrap());
    assert_eq!(back, f);
}

#[test]
fn options_and_sugeno_round_trip() {
    let mut f = Fis::paper_default();
    f.and_method = AndMethod::Prod;
    f.or_method = OrMethod::Probor;
    f.imp_method = ImpMethod::Prod;
    f.agg_method = AggMethod::Sum;
    f.defuzz_method = Defuzz::Lom;
    f.resolution = 333;
    f.rules[0].weight = 0.5;
    f.rules[1].connective = Connective::Or;
    f.rules[2].antecedent = vec![0, -4];
    f.rules[3].antecedent = vec![0, 0];
    f.rules[4].consequent_hedges = vec![vec![Hedge::Very]];
    f.inputs[0].mfs[0] = Mf::new("L", MfKind::Gauss2mf, vec![0.01, -0.1, 0.02, -0.08]);
    f.inputs[0].mfs[1] = Mf::new("M", MfKind::Dsigmf, vec![100.0, -0.06, 100.0, -0.02]);
    f.inputs[1].mfs[0] = Mf::new("P", MfKind::Psigmf, vec![-2000.0, -0.003, 100.0, -0.01]);
    f.validate().unwrap();
    let back = strip(from_fll_str(&to_fll_string(&f).unwrap(), "t.fll").unwrap());
    assert_eq!(back, f);
    let mut c = f.clone();
    c.rules[5].consequent = vec![-2];
    let e = to_fll_string(&c).unwrap_err().to_string();
    assert!(e.contains("rule 6") && e.contains("complemented"), "{e}");

    let mut s = f.clone();
    s.kind = FisType::Sugeno;
    s.defuzz_method = Defuzz::Wtaver;
    s.resolution = DEFAULT_RESOLUTION;
    s.rules[4].consequent = vec![2];
    s.outputs[0].mfs = (0..5)
        .map(|i| {
            Mf::new(
                format!("c{i}"),
                MfKind::Constant,
                vec![i as f64 * 0.5 - 1.0],
            )
        })
        .collect();
    s.outputs[0].mfs[4] = Mf::new("lin", MfKind::Linear, vec![2.0, 3.0, 0.5]);
    s.validate().unwrap();
    let mut back = strip(from_fll_str(&to_fll_string(&s).unwrap(), "t.fll").unwrap());
    back.resolution = s.resolution;
    assert_eq!(back, s);
}

#[test]
fn malformed_files_name_the_line() {
    let good = to_fll_string(&Fis::paper_default()).unwrap();
    let line_of = |pat: &str| good.lines().position(|l| l.contains(pat)).unwrap() + 1;
    let e = |t: String| from_fll_str(&t, "x.fll").unwrap_err().to_string();
    let l = line_of("rule: if error is NB and error_change is NB");
    let bad = good.replacen("error_change is NB then", "error_change is XX then", 1);
    let m = e(bad);
    assert!(
        m.starts_with(&format!("x.fll:{l}:")) && m.contains("XX"),
        "{m}"
    );
    let bad = good.replacen(
        "error_change is NB then",
        "error_change is bogus NB then",
        1,
    );
    assert!(e(bad).starts_with(&format!("x.fll:{l}:")));
    let bad = good.replacen(
        "and error_change is NB then",
        "or error_change is NB and error is NS then",
        1,
    );
    assert!(e(bad).contains(&format!("x.fll:{l}:")));
    let l = line_of("range: -0.1 0.1");
    let m = e(good.replacen("range: -0.1 0.1", "range: 0.1 -0.1", 1));
    assert!(
        m.starts_with(&format!("x.fll:{l}:")) && m.contains("empty range"),
        "{m}"
    );
    let l = line_of("term: NB Gaussian");
    let m = e(good.replacen("NB Gaussian", "NB Blob", 1));
    assert!(
        m.starts_with(&format!("x.fll:{l}:")) && m.contains("Blob"),
        "{m}"
    );
    let l = line_of("aggregation:");
    let m = e(good.replacen("aggregation: Maximum", "aggregation: FancySum", 1));
    assert!(m.starts_with(&format!("x.fll:{l}:")), "{m}");
    assert!(e("Engine: x\n".into()).contains("InputVariable"));
}

#[test]
fn a_tsukamoto_term_of_height_zero_is_refused() {
    // Found by the `fll` fuzz target (hour-long run, 2026-12-23): a Ramp of height 0 on a
    // Tsukamoto output has no inverse, and the evaluator returned -inf.
    let text = "Engine: t\nInputVariable: x\n  range: 0 1\n  term: hi Ramp 0 1\n\
OutputVariable: y\n  range: 0 1\n  defuzzifier: WeightedAverage Tsukamoto\n  default: nan\n\
  term: down Ramp 1 0 0\nRuleBlock: b\n  rule: if x is hi then y is down\n";
    let e = from_fll_str(text, "t.fll")
        .unwrap()
        .validate()
        .unwrap_err()
        .to_string();
    assert!(e.contains("'down' has height 0"), "{e}");
    // Height 1 is fine.
    let ok = text.replace("Ramp 1 0 0", "Ramp 1 0");
    from_fll_str(&ok, "t.fll").unwrap().validate().unwrap();
}
