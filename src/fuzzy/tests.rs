//! Hand-computed cases for the operators and defuzzifiers.

use super::*;

fn close(a: f64, b: f64) {
    assert!((a - b).abs() < 1e-12, "{a} != {b}");
}

fn tri(name: &str, a: f64, b: f64, c: f64) -> Mf {
    Mf::new(name, MfKind::Trimf, vec![a, b, c])
}

/// One input x in [0, 1] with lo = 1 - x and hi = x; output on [0, 4] sampled at 0..4
/// (resolution 5) with a = [1, .5, 0, 0, 0] and b = [0, 0, 0, .5, 1].
fn one_in(rules: Vec<Rule>) -> Fis {
    Fis {
        name: "t".into(),
        kind: FisType::Mamdani,
        and_method: AndMethod::Min,
        or_method: OrMethod::Max,
        imp_method: ImpMethod::Min,
        agg_method: AggMethod::Max,
        defuzz_method: Defuzz::Centroid,
        resolution: 5,
        inputs: vec![Variable::new(
            "x",
            [0.0, 1.0],
            vec![tri("lo", 0.0, 0.0, 1.0), tri("hi", 0.0, 1.0, 1.0)],
        )],
        outputs: vec![Variable::new(
            "y",
            [0.0, 4.0],
            vec![tri("a", 0.0, 0.0, 2.0), tri("b", 2.0, 4.0, 4.0)],
        )],
        rules,
        dialect: Dialect::Matlab,
        activation: Activation::General,
        blocks: Vec::new(),
    }
}

fn ab() -> Fis {
    one_in(vec![
        Rule::new(vec![1], vec![1]),
        Rule::new(vec![2], vec![2]),
    ])
}

#[test]
fn min_implication_max_aggregation_centroid() {
    // x = .25: w = (.75, .25); agg = [.75, .5, 0, .25, .25]
    let mut ev = ab().compile().unwrap();
    close(ev.eval1(&[0.25]).unwrap(), 2.25 / 1.75);
    assert_eq!(ev.aggregated(0), &[0.75, 0.5, 0.0, 0.25, 0.25]);
    assert_eq!(ev.grid(0), &[0.0, 1.0, 2.0, 3.0, 4.0]);
    assert_eq!(ev.rule_strengths(), &[0.75, 0.25]);
}

#[test]
fn prod_implication() {
    // agg = [.75, .375, 0, .125, .25] -> (.375 + .375 + 1) / 1.5
    let mut f = ab();
    f.imp_method = ImpMethod::Prod;
    let mut ev = f.compile().unwrap();
    close(ev.eval1(&[0.25]).unwrap(), 1.75 / 1.5);
    let mut set = [0.0; 5];
    assert!(ev.implied_set(0, 0, &mut set));
    assert_eq!(set, [0.75, 0.375, 0.0, 0.0, 0.0]);
}

#[test]
fn bisector() {
    // agg = [.75, .5, 0, .25, .25], half area .875 first reached at x = 1
    let mut f = ab();
    f.defuzz_method = Defuzz::Bisector;
    close(f.compile().unwrap().eval1(&[0.25]).unwrap(), 1.0);
}

#[test]
fn aggregation_methods_on_one_set() {
    // Both rules feed `a`: w = (.75, .25), a = [1, .5, 0, 0, 0].
    let mut f = one_in(vec![
        Rule::new(vec![1], vec![1]),
        Rule::new(vec![2], vec![1]),
    ]);
    // max: [.75, .5] -> .5 / 1.25
    close(f.compile().unwrap().eval1(&[0.25]).unwrap(), 0.4);
    // sum: [1, .75] -> .75 / 1.75
    f.agg_method = AggMethod::Sum;
    close(f.compile().unwrap().eval1(&[0.25]).unwrap(), 0.75 / 1.75);
    // probor: [.8125, .625] -> .625 / 1.4375
    f.agg_method = AggMethod::Probor;
    let mut ev = f.compile().unwrap();
    close(ev.eval1(&[0.25]).unwrap(), 0.625 / 1.4375);
    close(ev.aggregated(0)[0], 0.8125);
}

/// Output [-2, 2] at -2..2; one rule clips trapmf [-3 -2 1 3] = [1, 1, 1, 1, .5] at .8.
fn plateau(d: Defuzz) -> f64 {
    let mut f = one_in(vec![Rule::new(vec![2], vec![1])]);
    f.outputs[0] = Variable::new(
        "y",
        [-2.0, 2.0],
        vec![Mf::new("p", MfKind::Trapmf, vec![-3.0, -2.0, 1.0, 3.0])],
    );
    f.defuzz_method = d;
    f.compile().unwrap().eval1(&[0.8]).unwrap()
}

#[test]
fn maximum_defuzzifiers_follow_matlab() {
    // agg = [.8, .8, .8, .8, .5]: maxima at -2, -1, 0, 1
    close(plateau(Defuzz::Mom), -0.5);
    close(plateau(Defuzz::Som), 0.0); // smallest |x|
    close(plateau(Defuzz::Lom), -2.0); // largest |x|
    close(plateau(Defuzz::Centroid), -0.6 / 3.7);
    close(plateau(Defuzz::Bisector), 0.0); // half of 3.7 reached at the third point
}

#[test]
fn and_or_not_dont_care_weight() {
    let io = |n: &str| {
        Variable::new(
            n,
            [0.0, 1.0],
            vec![tri("lo", 0.0, 0.0, 1.0), tri("hi", 0.0, 1.0, 1.0)],
        )
    };
    let or = |a, c| Rule {
        connective: Connective::Or,
        ..Rule::new(a, vec![c])
    };
    let mut f = one_in(vec![]);
    f.inputs = vec![io("x1"), io("x2")];
    f.rules = vec![
        Rule::new(vec![2, 2], vec![1]),  // hi and hi
        or(vec![2, 2], 1),               // hi or hi
        Rule::new(vec![-2, 2], vec![1]), // not hi and hi
        Rule::new(vec![-2, 0], vec![1]), // not hi, x2 don't care
        or(vec![2, 0], 1),               // hi or (don't care)
        Rule {
            weight: 0.5,
            ..Rule::new(vec![2, 2], vec![1])
        },
    ];
    // x1 = .6, x2 = .3
    let mut ev = f.compile().unwrap();
    ev.eval(&[0.6, 0.3], &mut [0.0]).unwrap();
    let s = ev.rule_strengths().to_vec();
    for (got, want) in s.iter().zip([0.3, 0.6, 0.3, 0.4, 0.6, 0.15]) {
        close(*got, want);
    }
    f.and_method = AndMethod::Prod;
    f.or_method = OrMethod::Probor;
    let mut ev = f.compile().unwrap();
    ev.eval(&[0.6, 0.3], &mut [0.0]).unwrap();
    let s = ev.rule_strengths().to_vec();
    for (got, want) in s.iter().zip([0.18, 0.72, 0.12, 0.4, 0.6, 0.09]) {
        close(*got, want);
    }
}

#[test]
fn inputs_are_clamped_to_their_range() {
    let mut ev = ab().compile().unwrap();
    let at0 = ev.eval1(&[0.0]).unwrap();
    close(ev.eval1(&[-5.0]).unwrap(), at0);
    assert_eq!(ev.clamped_inputs(), &[0.0]);
    // x = 0: only `a` fires fully -> agg [1, .5, 0, 0, 0] -> .5 / 1.5
    close(at0, 1.0 / 3.0);
}

#[test]
fn no_rule_firing_gives_the_range_midpoint() {
    let mut f = one_in(vec![Rule::new(vec![1], vec![1])]);
    f.inputs[0].mfs[0] = tri("lo", 0.5, 1.0, 1.0);
    for d in [
        Defuzz::Centroid,
        Defuzz::Bisector,
        Defuzz::Mom,
        Defuzz::Som,
        Defuzz::Lom,
    ] {
        f.defuzz_method = d;
        let y = f.compile().unwrap().eval1(&[0.2]).unwrap();
        assert_eq!(y, 2.0, "{d:?}");
    }
    let mut empty = ab();
    empty.rules.clear();
    assert_eq!(empty.compile().unwrap().eval1(&[0.3]).unwrap(), 2.0);
}

#[test]
fn sugeno_weighted_average_and_sum() {
    let mut f = one_in(vec![
        Rule::new(vec![1], vec![1]),
        Rule {
            weight: 0.5,
            ..Rule::new(vec![2], vec![2])
        },
    ]);
    f.kind = FisType::Sugeno;
    f.defuzz_method = Defuzz::Wtaver;
    f.outputs[0].mfs = vec![
        Mf::new("zero", MfKind::Constant, vec![0.0]),
        Mf::new("line", MfKind::Linear, vec![2.0, 1.0]),
    ];
    // x = .25: w = (.75, .125), z = (0, 1.5)
    close(f.compile().unwrap().eval1(&[0.25]).unwrap(), 0.1875 / 0.875);
    f.defuzz_method = Defuzz::Wtsum;
    close(f.compile().unwrap().eval1(&[0.25]).unwrap(), 0.1875);
    f.defuzz_method = Defuzz::Centroid;
    assert!(f.compile().is_err());
}

#[test]
fn paper_default_shape() {
    let f = Fis::paper_default();
    assert_eq!(f.rules.len(), 25);
    // neighbours cross at 0.5
    let e = &f.inputs[0];
    close(e.mfs[0].eval(-0.075), 0.5);
    close(e.mfs[2].eval(0.0), 1.0);
    close(f.inputs[1].mfs[3].eval(0.00125), 0.5);
    // rule (PB, ZE) -> PB; (NB, PS) -> NS; (PS, PB) -> PB (clamped)
    let cons = |i: i32, j: i32| {
        f.rules
            .iter()
            .find(|r| r.antecedent == vec![i, j])
            .unwrap()
            .consequent[0]
    };
    assert_eq!(
        (cons(5, 3), cons(1, 4), cons(4, 5), cons(3, 3)),
        (5, 2, 5, 3)
    );
    let mut ev = f.compile().unwrap();
    assert!(ev.eval1(&[0.0, 0.0]).unwrap().abs() < 1e-12);
    let y = ev.eval1(&[0.05, 0.0]).unwrap();
    assert!(y > 0.2, "positive error must give positive output, got {y}");
    close(ev.eval1(&[-0.05, 0.0]).unwrap(), -y);
    close(
        ev.eval1(&[0.03, -0.002]).unwrap(),
        -ev.eval1(&[-0.03, 0.002]).unwrap(),
    );
    let mut prev = -2.0;
    for k in 0..=20 {
        let y = ev.eval1(&[-0.1 + 0.01 * k as f64, 0.001]).unwrap();
        assert!(y > prev && y.abs() <= 1.0);
        prev = y;
    }
}

#[test]
fn grouped_max_aggregation_equals_rule_by_rule() {
    for imp in [ImpMethod::Min, ImpMethod::Prod] {
        let mut f = Fis::paper_default();
        f.imp_method = imp;
        let mut ev = f.compile().unwrap();
        ev.eval(&[0.037, -0.0013], &mut [0.0]).unwrap();
        let mut want = vec![0.0f64; 101];
        let mut set = vec![0.0; 101];
        for r in 0..25 {
            assert!(ev.implied_set(r, 0, &mut set));
            for (w, s) in want.iter_mut().zip(&set) {
                *w = w.max(*s);
            }
        }
        assert_eq!(ev.aggregated(0), &want[..]);
        let y = defuzz(Defuzz::Centroid, ev.grid(0), &want).unwrap();
        close(ev.eval1(&[0.037, -0.0013]).unwrap(), y);
    }
}

#[test]
fn surface_matches_pointwise_eval() {
    let mut ev = Fis::paper_default().compile().unwrap();
    let s = ev.surface(0, 1, 0, 11, &[0.0, 0.0]).unwrap();
    assert_eq!((s.xs.len(), s.ys.len(), s.z.len()), (11, 11, 121));
    assert_eq!((s.xs[0], s.xs[10], s.ys[10]), (-0.1, 0.1, 0.005));
    close(s.z[3 * 11 + 7], ev.eval1(&[s.xs[7], s.ys[3]]).unwrap());
    assert!(ev.surface(0, 0, 0, 11, &[0.0, 0.0]).is_err());
}

#[test]
fn bad_systems_and_inputs_are_errors() {
    let mut f = ab();
    f.rules[0].antecedent = vec![3];
    let e = f.compile().unwrap_err().to_string();
    assert!(e.contains("rule 1") && e.contains("MF 3"), "{e}");
    let mut f = ab();
    f.outputs[0].range = [1.0, 0.5];
    assert!(f.compile().unwrap_err().to_string().contains("range"));
    // Equal ends are a point (MATLAB reads them): the output is that point.
    let mut f = ab();
    f.outputs[0].range = [1.0, 1.0];
    assert_eq!(f.compile().unwrap().eval1(&[0.3]).unwrap(), 1.0);
    let mut f = ab();
    f.rules[0].consequent = vec![1, 1];
    assert!(f.compile().is_err());
    let mut f = ab();
    f.resolution = 1;
    assert!(f.compile().is_err());
    let mut ev = ab().compile().unwrap();
    assert!(ev.eval(&[f64::NAN], &mut [0.0]).is_err());
    assert!(ev.eval(&[0.1, 0.2], &mut [0.0]).is_err());
    assert!(ev.eval(&[0.1], &mut []).is_err());
}

#[test]
fn serde_inline_shape() {
    let text = r#"
name = "tiny"
type = "mamdani"
defuzz_method = "mom"
[[inputs]]
name = "x"
range = [0.0, 1.0]
mfs = [ { name = "lo", kind = "trimf", params = [0.0, 0.0, 1.0] },
        { name = "hi", kind = "trimf", params = [0.0, 1.0, 1.0] } ]
[[outputs]]
name = "y"
range = [0.0, 4.0]
mfs = [ { name = "a", kind = "gaussmf", params = [1.0, 0.0] } ]
[[rules]]
antecedent = [1]
consequent = [1]
[[rules]]
antecedent = [-2]
consequent = [1]
weight = 0.5
connective = "or"
"#;
    let f: Fis = toml::from_str(text).unwrap();
    assert_eq!(f.resolution, 101);
    assert_eq!(f.and_method, AndMethod::Min);
    assert_eq!(f.rules[1].connective, Connective::Or);
    // x = .2: both rules fire .8 (.4 after weight), clipping the Gaussian to a plateau at .8
    // over x <= sqrt(-2 ln .8) = .668, i.e. grid points 0, .04, ..., .64: mean .32
    close(f.compile().unwrap().eval1(&[0.2]).unwrap(), 0.32);
    let p = Fis::paper_default();
    assert_eq!(
        toml::from_str::<Fis>(&toml::to_string(&p).unwrap()).unwrap(),
        p
    );
    assert!(toml::from_str::<Fis>(&format!("{text}\nbogus = 1")).is_err());
}

#[test]
fn removing_a_set_drops_its_rules_and_renumbers_the_rest() {
    let mut f = Fis::paper_default();
    assert_eq!(f.rules.len(), 25);
    // Input 0, set 2 (NS): five rules use it; NOT of a later set must be renumbered too.
    f.rules[0].antecedent[0] = -4; // NOT PS
    let removed = f.remove_mf(0, 1).unwrap();
    assert_eq!(removed, 5);
    assert_eq!(f.inputs[0].mfs.len(), 4);
    assert_eq!(f.rules.len(), 20);
    assert_eq!(f.rules[0].antecedent[0], -3, "NOT PS is still NOT PS");
    assert!(
        f.rules
            .iter()
            .all(|r| (1..=4).contains(&r.antecedent[0].abs()))
    );
    f.validate().unwrap();
    f.compile().unwrap().eval1(&[0.01, 0.0]).unwrap();
    // The output: rules concluding the removed set go, the rest stay valid.
    let n_out_rules = f.rules.iter().filter(|r| r.consequent[0] == 5).count();
    assert_eq!(f.remove_mf(2, 4), Some(n_out_rules));
    f.validate().unwrap();
    assert_eq!(f.remove_mf(2, 9), None);
    assert_eq!(f.remove_mf(7, 0), None);
}

#[test]
fn added_sets_get_free_names_and_a_valid_shape() {
    let mut f = Fis::paper_default();
    assert_eq!(f.add_mf(1), Some(6));
    assert_eq!(f.add_mf(1), Some(7));
    let names: Vec<&str> = f.inputs[1].mfs.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(&names[5..], ["S1", "S2"]);
    let s = &f.inputs[1].mfs[5];
    assert!((s.centre().unwrap() - 0.0).abs() < 1e-15);
    assert!((s.eval(0.0) - 1.0).abs() < 1e-15);
    f.validate().unwrap();
    assert_eq!(f.add_mf(3), None);
}

/// A Mamdani output asking for more sample points than the evaluator may allocate is refused
/// with one line (the fuzz targets found files asking for 10⁹), and the bound itself is allowed.
#[test]
fn an_output_resolution_beyond_the_bound_is_refused() {
    let mut f = Fis::paper_default();
    f.resolution = 1_000_000_000;
    let e = f.validate().unwrap_err().to_string();
    assert!(
        e.contains("resolution must be from 2 to 1000000") && !e.contains('\n'),
        "{e}"
    );
    f.resolution = super::MAX_RESOLUTION;
    f.validate().unwrap();
}
