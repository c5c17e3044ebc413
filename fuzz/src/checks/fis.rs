//! MATLAB `.fis` files (`fuzzy::matlab::from_fis_str`, then `Fis::validate` as `Fis::load`
//! runs it), and what every fuzzy system that validated promises ([`system_ok`]).

use super::{names_file, one_line, text};
use halfstep::fuzzy::{Fis, matlab};

/// The file name the target reads its input as.
pub const FILE: &str = "fuzz.fis";

/// Above this many output grid cells (resolution × (terms + 1), all outputs) a system is not
/// compiled and evaluated here: the evaluator's tables grow with the resolution, which the
/// file sets (see docs/guide/reliability.md).
pub const MAX_CELLS: usize = 200_000;

/// Parses `data` as `.fis`: an error is `fuzz.fis:LINE: …`; a system that validates is written
/// by `to_fis_string` and read again to the same system, and keeps [`system_ok`].
pub fn check(data: &[u8]) {
    let text = text(data);
    let fis = match matlab::from_fis_str(&text, FILE) {
        Err(e) => return names_file(&e.to_string(), FILE, &text, true),
        Ok(f) => f,
    };
    if let Err(e) = fis.validate() {
        return one_line(&format!("{FILE}: {e}"));
    }
    let m = matlab::matlab_form(&fis).expect("a system read from .fis has a .fis form");
    let written = matlab::to_fis_string(&m);
    let back = matlab::from_fis_str(&written, "round-trip.fis")
        .unwrap_or_else(|e| panic!("to_fis_string's text does not read back: {e}\n{written}"));
    same(&back, &m, &written);
    back.validate().expect("the round trip validates");
    system_ok(&fis);
}

/// Panics unless two systems are the same (compared by their `Debug` text, so that NaN equals
/// NaN: a fuzzylite `default` may be NaN).
pub fn same(a: &Fis, b: &Fis, written: &str) {
    let (da, db) = (format!("{a:?}"), format!("{b:?}"));
    assert!(
        da == db,
        "round trip changed the system:\n{da}\n!=\n{db}\nwritten:\n{written}"
    );
}

/// Output grid cells of a system (see [`MAX_CELLS`]).
pub fn cells(fis: &Fis) -> usize {
    (0..fis.outputs.len())
        .map(|o| {
            fis.output_resolution(o)
                .saturating_mul(fis.outputs[o].mfs.len() + 1)
        })
        .fold(0usize, usize::saturating_add)
}

/// What a validated system promises: its serde form (the scenario's `inline`) round-trips;
/// it compiles; at inputs across and beyond every range, MATLAB-dialect outputs are finite
/// ("never NaN", `Evaluator::eval`), fuzzylite-dialect outputs finite or the output's `default`
/// (NaN when none) when no rule fires.
pub fn system_ok(fis: &Fis) {
    fis.validate().expect("system_ok takes a validated system");
    let v = toml::Value::try_from(fis).expect("a validated system serialises");
    let back: Fis = v.clone().try_into().unwrap_or_else(|e: toml::de::Error| {
        panic!("serde form does not read back: {}\n{v}", e.message())
    });
    same(&back, fis, &v.to_string());
    if cells(fis) > MAX_CELLS || fis.inputs.len() > 64 {
        return;
    }
    let mut ev = match fis.compile() {
        Ok(ev) => ev,
        Err(e) => return one_line(&e.to_string()),
    };
    let mut out = vec![0.0; fis.outputs.len()];
    for frac in [0.0, 1.0, 0.5, 0.25, 0.8, -0.5, 1.5, 1.0 / 3.0] {
        let x: Vec<f64> = fis
            .inputs
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let f = if i % 2 == 1 { 1.0 - frac } else { frac };
                v.range[0] + f * (v.range[1] - v.range[0])
            })
            .collect();
        if !x.iter().all(|x| x.is_finite()) {
            continue;
        }
        ev.eval(&x, &mut out)
            .unwrap_or_else(|e| panic!("eval at finite inputs {x:?} fails: {e}"));
        for (o, y) in out.iter().enumerate() {
            if fis.dialect.is_matlab() {
                assert!(y.is_finite(), "output {o} is {y} at {x:?} (MATLAB dialect)");
            } else {
                let default = fis.outputs[o].opts.default.unwrap_or(f64::NAN);
                let ok = y.is_finite() || y.is_nan() || *y == default;
                assert!(ok, "output {o} is {y} at {x:?} (default {default})");
            }
        }
    }
}
