//! Tests of the `.fis` reader and writer.

use super::*;

#[test]
fn paper_default_round_trips_exactly() {
    let f = Fis::paper_default();
    let back = from_fis_str(&to_fis_string(&f), "t.fis").unwrap();
    assert_eq!(back, f);
}

#[test]
fn shipped_asset_is_paper_default() {
    let text = include_str!("../../assets/paper-regulator.fis");
    let f = from_fis_str(text, "assets/paper-regulator.fis").unwrap();
    assert_eq!(f, Fis::paper_default());
}

/// Regenerates `assets/paper-regulator.fis` from [`Fis::paper_default`]:
/// `cargo test --no-default-features --lib write_paper_asset -- --ignored`.
#[test]
#[ignore]
fn write_paper_asset() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/paper-regulator.fis");
    std::fs::write(path, to_fis_string(&Fis::paper_default())).unwrap();
}

#[test]
fn every_option_round_trips() {
    let mut f = Fis::paper_default();
    f.and_method = AndMethod::Prod;
    f.or_method = OrMethod::Probor;
    f.imp_method = ImpMethod::Prod;
    f.agg_method = AggMethod::Probor;
    f.defuzz_method = Defuzz::Som;
    f.resolution = 257;
    f.rules[3].weight = 0.25;
    f.rules[4].connective = Connective::Or;
    f.rules[5].antecedent = vec![-2, 0];
    f.rules[6].consequent = vec![-3];
    f.inputs[0].mfs[0] = Mf::new("L", MfKind::Trapmf, vec![-0.2, -0.1, -0.05, 0.0]);
    f.inputs[0].mfs[1] = Mf::new("b", MfKind::Gbellmf, vec![0.02, 2.0, -0.05]);
    f.inputs[1].mfs[0] = Mf::new("s", MfKind::Sigmf, vec![-3000.0, -0.003]);
    f.inputs[1].mfs[1] = Mf::new("g2", MfKind::Gauss2mf, vec![0.001, -0.003, 0.001, -0.002]);
    f.outputs[0].mfs[0] = Mf::new("t", MfKind::Trimf, vec![-1.0, -1.0, -0.5]);
    f.validate().unwrap();
    let text = to_fis_string(&f);
    assert!(text.contains("NumSamplePoints=257"));
    assert_eq!(from_fis_str(&text, "t.fis").unwrap(), f);
}

#[test]
fn reads_a_hand_written_matlab_file() {
    let text = "[System]\nName='tipper'\nType='mamdani'\nVersion=2.0\nNumInputs=1\n\
        NumOutputs=1\nNumRules=2\nAndMethod='min'\nOrMethod='max'\nImpMethod='min'\n\
        AggMethod='max'\nDefuzzMethod='centroid'\n\n[Input1]\nName='service'\n\
        Range=[0 10]\nNumMFs=2\nMF1='poor':'gaussmf',[1.5 0]\nMF2='good':'gaussmf',[1.5 10]\n\n\
        [Output1]\nName='tip'\nRange=[0 30]\nNumMFs=2\nMF1='cheap':'trimf',[0 5 10]\n\
        MF2='generous':'trimf',[20 25 30]\n\n[Rules]\n1, 1 (1) : 1\n2, 2 (0.5) : 2\n";
    let f = from_fis_str(text, "tipper.fis").unwrap();
    assert_eq!(f.inputs[0].mfs[1], Mf::gauss("good", 1.5, 10.0));
    assert_eq!(f.rules[1].weight, 0.5);
    assert_eq!(f.rules[1].connective, Connective::Or);
    assert_eq!(f.resolution, 101);
}

fn err_of(text: &str) -> String {
    from_fis_str(text, "x.fis").unwrap_err().to_string()
}

#[test]
fn malformed_files_name_the_line() {
    let good = to_fis_string(&Fis::paper_default());
    // A rule pointing at MF 7 of a 5-MF input: the rule's line is named.
    let bad = good.replacen("1 1, 1 (1) : 1", "7 1, 1 (1) : 1", 1);
    let line = good.lines().position(|l| l == "1 1, 1 (1) : 1").unwrap() + 1;
    let e = err_of(&bad);
    assert!(e.starts_with(&format!("x.fis:{line}:")), "{e}");
    assert!(e.contains("MF 7"), "{e}");
    // Empty range.
    let e = err_of(&good.replacen("Range=[-0.1 0.1]", "Range=[0.1 -0.1]", 1));
    assert!(
        e.starts_with("x.fis:16:") && e.contains("empty range"),
        "{e}"
    );
    // Unknown MF type.
    let e = err_of(&good.replacen("'gaussmf'", "'blobmf'", 1));
    assert!(e.contains("x.fis:18:") && e.contains("blobmf"), "{e}");
    // Wrong parameter count.
    let e = err_of(&good.replacen("MF1='NB':'gaussmf',[", "MF1='NB':'gaussmf',[1 ", 1));
    assert!(e.contains("x.fis:18:") && e.contains("parameters"), "{e}");
    // Garbage line.
    let e = err_of(&good.replacen("NumRules=25", "NumRules 25", 1));
    assert!(e.starts_with("x.fis:7:"), "{e}");
    // Count mismatch.
    let e = err_of(&good.replacen("NumRules=25", "NumRules=24", 1));
    assert!(e.contains("NumRules=24"), "{e}");
    assert!(err_of("").contains("no [System]"));
}

#[test]
fn matlab_form_names_what_fis_cannot_hold() {
    let mut f = Fis::paper_default();
    f.dialect = crate::fuzzy::Dialect::Fuzzylite;
    f.resolution = 1000;
    let m = matlab_form(&f).unwrap();
    assert_eq!(
        (m.dialect, m.resolution),
        (crate::fuzzy::Dialect::Matlab, 101)
    );
    f.inputs[0].mfs[0] = Mf::new("r", MfKind::Ramp, vec![0.0, 1.0]);
    let e = matlab_form(&f).unwrap_err().to_string();
    assert!(e.contains("ramp") && e.contains("not supported"), "{e}");
    let mut g = Fis::paper_default();
    g.dialect = crate::fuzzy::Dialect::Fuzzylite;
    g.rules[0].hedges = vec![vec![crate::fuzzy::Hedge::Very], vec![]];
    assert!(matlab_form(&g).unwrap_err().to_string().contains("hedges"));
}
