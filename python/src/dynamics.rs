//! `halfstep.dynamics`: RNEA, ABA, CRBA, CoM and ZMP of the 54-joint model on NumPy arrays.

use crate::fis::{float_array, shaped};
use crate::{PyScenario, verr, vmsg};
use halfstep::dynamics::{self, Data, JointSet};
use halfstep::model::{self, Actuator, Model, PAPER_NJ};
use pyo3::prelude::*;
use std::sync::OnceLock;

/// The plain rigid-body tree (no actuators, armature or damping): the model of `halfstep
/// dynamics` and of the URDF export.
fn plain_model() -> &'static Model {
    static M: OnceLock<Model> = OnceLock::new();
    M.get_or_init(|| {
        model::paper_humanoid()
            .with_actuators(|_| Actuator::None)
            .expect("plain model")
    })
}

/// The model a dynamics call runs on: the scenario's (actuators included) or the plain tree.
fn dyn_model(
    scenario: Option<&Bound<'_, PyScenario>>,
) -> PyResult<std::borrow::Cow<'static, Model>> {
    match scenario {
        Some(s) => Ok(std::borrow::Cow::Owned(
            s.borrow().inner.build_model().map_err(verr)?,
        )),
        None => Ok(std::borrow::Cow::Borrowed(plain_model())),
    }
}

/// Per-joint arrays: each (54,) or (n, 54) of the same shape; returns (rows, shape, values).
fn joint_arrays(
    args: &[(&str, &Bound<'_, PyAny>)],
) -> PyResult<(usize, Vec<usize>, Vec<Vec<f64>>)> {
    let mut shape0: Option<Vec<usize>> = None;
    let mut out = Vec::new();
    for (name, a) in args {
        let (shape, x) = float_array(a)?;
        let ok = matches!(shape.as_slice(), [k] if *k == PAPER_NJ)
            || matches!(shape.as_slice(), [_, k] if *k == PAPER_NJ);
        if !ok {
            return Err(vmsg(format!(
                "field `{name}`: expected {PAPER_NJ} numbers (paper joint order 1..{PAPER_NJ}) or an (n, {PAPER_NJ}) array, got shape {shape:?}"
            )));
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(vmsg(format!(
                "field `{name}`[{}] (joint {}): expected a finite number, got {}",
                i,
                i % PAPER_NJ + 1,
                x[i]
            )));
        }
        match &shape0 {
            Some(s) if *s != shape => {
                return Err(vmsg(format!(
                    "field `{name}`: shape {shape:?} differs from the first argument's {s:?}"
                )));
            }
            _ => shape0 = Some(shape),
        }
        out.push(x);
    }
    let shape = shape0.unwrap_or_default();
    let rows = if shape.len() == 2 { shape[0] } else { 1 };
    Ok((rows, shape, out))
}

/// An output of `cols` per row, shaped like the input's rows: (cols,) or (n, cols).
fn rows_out<'py>(
    py: Python<'py>,
    y: Vec<f64>,
    in_shape: &[usize],
    cols: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    let mut shape = if in_shape.len() == 2 {
        vec![in_shape[0]]
    } else {
        vec![]
    };
    shape.extend_from_slice(cols);
    shaped(py, y, &shape)
}

/// Runs `f` on every row of the joint arrays `args` (each (54,) or (n, 54), checked) with the
/// model of `scenario` (or the plain tree) and one `Data`, the GIL released; `f` appends the
/// row's result (`cols` numbers per row) to the output, shaped (cols…) or (n, cols…).
fn per_row<'py>(
    py: Python<'py>,
    args: &[(&str, &Bound<'py, PyAny>)],
    scenario: Option<&Bound<'py, PyScenario>>,
    cols: &[usize],
    f: impl Fn(&Model, &mut Data, &[&[f64]], &mut Vec<f64>) + Send + Sync,
) -> PyResult<Bound<'py, PyAny>> {
    let (n, shape, x) = joint_arrays(args)?;
    let m = dyn_model(scenario)?;
    let y = py.detach(|| {
        let mut d = Data::new(&m);
        let mut y = Vec::with_capacity(n * cols.iter().product::<usize>());
        for i in 0..n {
            let rows: Vec<&[f64]> = x
                .iter()
                .map(|a| &a[i * PAPER_NJ..(i + 1) * PAPER_NJ])
                .collect();
            f(&m, &mut d, &rows, &mut y);
        }
        y
    });
    rows_out(py, y, &shape, cols)
}

/// rnea(q, v, a, scenario=None) -> tau
///
/// Inverse dynamics (recursive Newton–Euler): joint torques τ = M(q)a + h(q, v), N·m, for joint
/// angles q (rad), velocities v (rad/s), accelerations a (rad/s²); each (54,) or (n, 54). The
/// model is the plain tree (`halfstep dynamics`'s), or the scenario's (armature included).
#[pyfunction]
#[pyo3(signature = (q, v, a, scenario = None))]
pub(crate) fn rnea<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    a: &Bound<'py, PyAny>,
    scenario: Option<&Bound<'py, PyScenario>>,
) -> PyResult<Bound<'py, PyAny>> {
    per_row(
        py,
        &[("q", q), ("v", v), ("a", a)],
        scenario,
        &[PAPER_NJ],
        |m, d, x, y| y.extend_from_slice(dynamics::rnea(m, d, x[0], x[1], x[2])),
    )
}

/// aba(q, v, tau, scenario=None) -> a
///
/// Forward dynamics (articulated-body algorithm, no joint held): accelerations a, rad/s², for
/// q (rad), v (rad/s), torques τ (N·m); each (54,) or (n, 54).
#[pyfunction]
#[pyo3(signature = (q, v, tau, scenario = None))]
pub(crate) fn aba<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
    scenario: Option<&Bound<'py, PyScenario>>,
) -> PyResult<Bound<'py, PyAny>> {
    per_row(
        py,
        &[("q", q), ("v", v), ("tau", tau)],
        scenario,
        &[PAPER_NJ],
        |m, d, x, y| y.extend_from_slice(dynamics::aba(m, d, x[0], x[1], x[2], JointSet::EMPTY)),
    )
}

/// crba(q, scenario=None) -> M
///
/// The joint-space inertia matrix M(q) (+ armature), kg·m²: (54, 54) for q of shape (54,),
/// (n, 54, 54) for (n, 54); q in rad.
#[pyfunction]
#[pyo3(signature = (q, scenario = None))]
pub(crate) fn crba<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    scenario: Option<&Bound<'py, PyScenario>>,
) -> PyResult<Bound<'py, PyAny>> {
    per_row(
        py,
        &[("q", q)],
        scenario,
        &[PAPER_NJ, PAPER_NJ],
        |m, d, x, y| y.extend_from_slice(dynamics::crba(m, d, x[0])),
    )
}

/// com(q, scenario=None) -> c
///
/// The centre of mass in the world frame, m: (3,) for q of shape (54,), (n, 3) for (n, 54).
#[pyfunction]
#[pyo3(signature = (q, scenario = None))]
pub(crate) fn com<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    scenario: Option<&Bound<'py, PyScenario>>,
) -> PyResult<Bound<'py, PyAny>> {
    per_row(py, &[("q", q)], scenario, &[3], |m, d, x, y| {
        y.extend(dynamics::center_of_mass(m, d, x[0]).to_array())
    })
}

/// zmp(q, v, a, scenario=None) -> p
///
/// The zero-moment point of the ground reaction (all inertial terms), m: (2,) or (n, 2) as
/// (x, y) on the ground; NaN where the vertical reaction f_z ≤ 0.
#[pyfunction]
#[pyo3(signature = (q, v, a, scenario = None))]
pub(crate) fn zmp<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    a: &Bound<'py, PyAny>,
    scenario: Option<&Bound<'py, PyScenario>>,
) -> PyResult<Bound<'py, PyAny>> {
    per_row(
        py,
        &[("q", q), ("v", v), ("a", a)],
        scenario,
        &[2],
        |m, d, x, y| y.extend(dynamics::zmp(m, d, x[0], x[1], x[2]).unwrap_or([f64::NAN; 2])),
    )
}
