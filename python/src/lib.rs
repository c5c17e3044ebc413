//! `halfstep._halfstep`: the Python bindings of the halfstep core (PyO3, abi3).
//!
//! Every entry point goes through the same library function as the CLI (`halfstep::experiment`
//! for `run`/`compare`, `Scenario::load`/`from_toml`, the fuzzy engine, the dynamics
//! algorithms), releases the GIL while the core computes, and turns every `halfstep::Error`
//! into a `ValueError` carrying the message the CLI prints after `halfstep: `.

use halfstep::dynamics::{self, Data, JointSet};
use halfstep::experiment;
use halfstep::model::{self, Actuator, Model, NJ};
use halfstep::sim::{Controller, Recording as CoreRecording};
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::sync::OnceLock;
use std::time::Instant;

mod sweep;

/// The core's error as a `ValueError` with the CLI's message: the error and its sources joined
/// by ": ", as the binary prints it (anyhow's `{:#}`).
pub(crate) fn verr(e: impl std::error::Error) -> PyErr {
    let mut s = e.to_string();
    let mut src = e.source();
    while let Some(x) = src {
        s.push_str(": ");
        s.push_str(&x.to_string());
        src = x.source();
    }
    PyValueError::new_err(s)
}

/// A message of these bindings' own as a `ValueError`.
pub(crate) fn vmsg(m: impl Into<String>) -> PyErr {
    PyValueError::new_err(m.into())
}

/// A JSON value (as the CLI prints it) as Python objects, through the standard `json` module,
/// so that numbers and nulls read exactly as `json.loads` of the CLI's output.
pub(crate) fn json_to_py(py: Python<'_>, v: &serde_json::Value) -> PyResult<Py<PyAny>> {
    let text = v.to_string();
    Ok(py.import("json")?.call_method1("loads", (text,))?.unbind())
}

/// Parses a controller name as the CLI's `--controller` does (case-insensitive).
pub(crate) fn parse_controller(name: &str) -> PyResult<Controller> {
    Controller::ALL
        .into_iter()
        .find(|c| c.name().eq_ignore_ascii_case(name))
        .ok_or_else(|| {
            vmsg(format!(
                "invalid value '{name}' for '--controller <CONTROLLER>' [possible values: baseline, zmp_only, pid, fuzzy]"
            ))
        })
}

/// A scenario: body, timing, gait, perturbation, sensing and control (Tables 1–2, fuzzy), as
/// the TOML file spells it. Validated on every load and every `set`.
#[pyclass(name = "Scenario", module = "halfstep")]
#[derive(Clone)]
pub struct PyScenario {
    pub(crate) inner: halfstep::scenario::Scenario,
}

#[pymethods]
impl PyScenario {
    /// Reads and validates a scenario file (TOML). Raises ValueError with the CLI's message.
    #[staticmethod]
    fn load(path: std::path::PathBuf) -> PyResult<Self> {
        halfstep::scenario::Scenario::load(&path)
            .map(|inner| PyScenario { inner })
            .map_err(verr)
    }

    /// A built-in scenario: "paper-pid" (what the CLI runs without a file) or "paper-fuzzy".
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Self> {
        let inner = match name {
            "paper-pid" | "paper" => halfstep::scenario::Scenario::paper(),
            "paper-fuzzy" => halfstep::scenario::Scenario::paper_fuzzy(),
            _ => {
                return Err(vmsg(format!(
                    "unknown built-in scenario `{name}` (expected paper-pid or paper-fuzzy)"
                )));
            }
        };
        Ok(PyScenario { inner })
    }

    /// Parses and validates scenario TOML text; `name` stands for the file in error messages.
    #[staticmethod]
    #[pyo3(signature = (text, name = "<string>"))]
    fn from_toml(text: &str, name: &str) -> PyResult<Self> {
        halfstep::scenario::Scenario::from_toml(text, name)
            .map(|inner| PyScenario { inner })
            .map_err(verr)
    }

    /// The scenario as TOML text (what `halfstep run FILE` and the workbench read).
    fn to_toml(&self) -> String {
        self.inner.to_toml()
    }

    /// Writes `to_toml()` to `path` atomically (temporary file + rename).
    fn save(&self, path: std::path::PathBuf) -> PyResult<()> {
        halfstep::io::write_atomic(&path, self.inner.to_toml().as_bytes())
            .map_err(|e| vmsg(format!("cannot write {}: {e}", path.display())))
    }

    /// Sets one value by its dotted TOML path (`control.zmp_pid.kp.2.max`, `body.mass_kg`,
    /// `perturbation.offsets_deg.9`, …; value: float, int, bool or str) with the same
    /// validation as a scenario file and as `halfstep sweep --param` (the core's
    /// `Scenario::set_path`). An unknown path raises ValueError naming the nearest valid ones;
    /// on any error the scenario is unchanged.
    fn set(&mut self, path: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let v = sweep::param_value(value)?;
        self.inner.set_path(path, &v).map_err(verr)
    }

    /// The value at a dotted TOML path (float, int, bool or str).
    fn get(&self, py: Python<'_>, path: &str) -> PyResult<Py<PyAny>> {
        let v = self.inner.get_path(path).map_err(verr)?;
        sweep::toml_to_py(py, &v)
    }

    /// Every path `set` accepts, in the file's order.
    fn paths(&self) -> Vec<String> {
        self.inner.leaf_paths()
    }

    /// A copy with every `{path: value}` set at once (validated together).
    fn with_values(&self, values: &Bound<'_, pyo3::types::PyDict>) -> PyResult<Self> {
        let mut kv = Vec::new();
        for (k, v) in values.iter() {
            kv.push((k.extract::<String>()?, sweep::param_value(&v)?));
        }
        let refs: Vec<(&str, &halfstep::sweep::ParamValue)> =
            kv.iter().map(|(k, v)| (k.as_str(), v)).collect();
        self.inner
            .with_values(&refs)
            .map(|inner| PyScenario { inner })
            .map_err(verr)
    }

    /// Copies the fuzzy system the scenario uses (its file, or the built-in paper regulator)
    /// into `control.fuzzy.inline`, so that its membership functions become paths that `set`
    /// reaches (`control.fuzzy.inline.inputs.0.mfs.2.params.0`: the width σ of input 1's third
    /// set, a `gaussmf` [σ, c]). Nothing changes in the runs.
    fn inline_fuzzy(&mut self) -> PyResult<()> {
        let fis = halfstep::sim::load_fis(&self.inner).map_err(verr)?;
        let v = toml::Value::try_from(&fis).map_err(verr)?;
        let mut sc = self.inner.clone();
        sc.control.fuzzy.inline = Some(v);
        sc.validate().map_err(verr)?;
        self.inner = sc;
        Ok(())
    }

    /// The fuzzy system the scenario's fuzzy regulator uses.
    fn fuzzy_system(&self) -> PyResult<PyFis> {
        let fis = halfstep::sim::load_fis(&self.inner).map_err(verr)?;
        fis.compile().map_err(verr)?;
        Ok(PyFis {
            fis,
            path: "control.fuzzy".into(),
        })
    }

    /// Pickling (Ray, multiprocessing): the TOML text and the directory relative paths resolve
    /// against.
    fn __reduce__(slf: &Bound<'_, Self>) -> PyResult<(Py<PyAny>, Py<PyAny>)> {
        let py = slf.py();
        let me = slf.borrow();
        let f = py.get_type::<PyScenario>().getattr("_restore")?.unbind();
        let dir = me.inner.base_dir.as_ref().map(|d| d.display().to_string());
        let args = (me.inner.to_toml(), dir)
            .into_pyobject(py)?
            .into_any()
            .unbind();
        Ok((f, args))
    }

    /// The inverse of `__reduce__`.
    #[staticmethod]
    #[pyo3(signature = (text, base_dir = None))]
    fn _restore(text: &str, base_dir: Option<std::path::PathBuf>) -> PyResult<Self> {
        let mut inner = halfstep::scenario::Scenario::from_toml(text, "<pickle>").map_err(verr)?;
        inner.base_dir = base_dir;
        Ok(PyScenario { inner })
    }

    /// A copy (scenarios are values: `set` on the copy leaves this one alone).
    fn copy(&self) -> Self {
        self.clone()
    }

    fn __copy__(&self) -> Self {
        self.clone()
    }

    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Self {
        self.clone()
    }

    /// The scenario's short name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// The stable hash of the canonical TOML (16 hex digits), as in every output.
    #[getter]
    fn hash(&self) -> String {
        self.inner.hash()
    }

    /// The default controller: the scenario's local regulator ("pid" or "fuzzy").
    #[getter]
    fn controller(&self) -> &'static str {
        Controller::from(self.inner.control.local).name()
    }

    /// Control sample time, s.
    #[getter]
    fn sample_s(&self) -> f64 {
        self.inner.timing.sample_s
    }

    /// Planned half-step duration, s.
    #[getter]
    fn duration_s(&self) -> f64 {
        self.inner.timing.duration_s
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner.to_toml() == other.inner.to_toml()
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario(name={:?}, hash={})",
            self.inner.name,
            self.inner.hash()
        )
    }
}

/// Every sample of one perturbed run. Arrays are NumPy float64, SI units, one row per recorded
/// sample (`samples` rows; the run ends at the swing foot's touch-down, so fewer than the
/// planned half-step's). Each attribute access returns a new array.
#[pyclass(name = "Recording", module = "halfstep", frozen)]
pub struct PyRecording {
    rec: CoreRecording,
    controller: Controller,
    outcome: String,
    metrics: Py<PyAny>,
    core_s: f64,
}

fn arr1<'py>(py: Python<'py>, x: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, x)
}

fn arr2<'py>(py: Python<'py>, x: &[f64], cols: usize) -> PyResult<Bound<'py, PyAny>> {
    let rows = x.len().checked_div(cols).unwrap_or(0);
    Ok(PyArray1::from_slice(py, x)
        .reshape([rows, cols])?
        .into_any())
}

fn v3_flat(x: &[halfstep::spatial::V3]) -> Vec<f64> {
    x.iter().flat_map(|v| v.to_array()).collect()
}

#[pymethods]
impl PyRecording {
    /// Sample times, s: shape (samples,).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr1(py, &self.rec.t)
    }
    /// Joint angles, rad: (samples, 54), paper joint order 1..54.
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        arr2(py, &self.rec.q, NJ)
    }
    /// Joint velocities, rad/s: (samples, 54).
    #[getter]
    fn v<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        arr2(py, &self.rec.v, NJ)
    }
    /// Reference joint angles, rad: (samples, 54).
    #[getter]
    fn q_ref<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        arr2(py, &self.rec.q_ref, NJ)
    }
    /// Total actuator input u = u_ref + Δu_ZMP + Δu_local: (samples, 54), V for DC motors
    /// (N·m for ideal actuators).
    #[getter]
    fn u<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let r = &self.rec;
        let u: Vec<f64> = (0..r.u_ref.len())
            .map(|i| r.u_ref[i] + r.du_zmp[i] + r.du_local[i])
            .collect();
        arr2(py, &u, NJ)
    }
    /// Reference actuator input u_ref: (samples, 54), V (N·m for ideal actuators).
    #[getter]
    fn u_ref<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        arr2(py, &self.rec.u_ref, NJ)
    }
    /// ZMP correction Δu_ZMP: (samples, 54), V (twins included).
    #[getter]
    fn du_zmp<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        arr2(py, &self.rec.du_zmp, NJ)
    }
    /// Local correction Δu_local: (samples, 54), V (twins included).
    #[getter]
    fn du_local<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        arr2(py, &self.rec.du_local, NJ)
    }
    /// The scheduled gains and k_fuzzy: (samples, len(gain_names)); NaN where a gain is not
    /// defined (k_fuzzy in a PID run).
    #[getter]
    fn gains<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        arr2(py, &self.rec.gains, self.rec.gain_names.len())
    }
    /// Names of the columns of `gains`.
    #[getter]
    fn gain_names(&self) -> Vec<String> {
        self.rec.gain_names.clone()
    }
    /// True ZMP (the ground reaction's) on the ground, m: (samples, 2), (x, y).
    #[getter]
    fn zmp<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        arr2(py, self.rec.zmp.as_flattened(), 2)
    }
    /// The ZMP the regulators read (the sensor model's output), m: (samples, 2).
    #[getter]
    fn zmp_sensed<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        arr2(py, self.rec.zmp_sensed.as_flattened(), 2)
    }
    /// ZMP reference, m: (samples, 2).
    #[getter]
    fn zmp_ref<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        arr2(py, self.rec.zmp_ref.as_flattened(), 2)
    }
    /// Centre of mass, m: (samples, 3), (x, y, z) in the world frame.
    #[getter]
    fn com<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        arr2(py, &v3_flat(&self.rec.com), 3)
    }
    /// Velocity of the centre of mass, m/s: (samples, 3).
    #[getter]
    fn com_vel<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        arr2(py, &v3_flat(&self.rec.com_vel), 3)
    }
    /// Capture point ξ = c + ċ/ω on the ground, m: (samples, 2).
    #[getter]
    fn capture_point<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        arr2(py, self.rec.capture_point.as_flattened(), 2)
    }
    /// The reference's capture point ξ_ref, m: (samples, 2).
    #[getter]
    fn capture_point_ref<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        arr2(py, self.rec.capture_point_ref.as_flattened(), 2)
    }
    /// The region the step reaches (convex polygon on the ground), m: (vertices, 2).
    #[getter]
    fn reach_region<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        arr2(py, self.rec.reach_region.points().as_flattened(), 2)
    }
    /// ω of the capture point, 1/s.
    #[getter]
    fn omega(&self) -> f64 {
        self.rec.omega
    }
    /// Control sample time, s.
    #[getter]
    fn sample_s(&self) -> f64 {
        self.rec.dt
    }
    /// Number of recorded samples (rows of every array).
    #[getter]
    fn samples(&self) -> usize {
        self.rec.len()
    }
    /// The controller that ran: "baseline", "zmp_only", "pid" or "fuzzy".
    #[getter]
    fn controller(&self) -> &'static str {
        self.controller.name()
    }
    /// The run's outcome in words (as `halfstep run` prints it).
    #[getter]
    fn outcome(&self) -> String {
        self.outcome.clone()
    }
    /// The metrics: a dict with exactly the keys and values of `halfstep run --json`.
    #[getter]
    fn metrics(&self, py: Python<'_>) -> Py<PyAny> {
        self.metrics.clone_ref(py)
    }
    /// Wall time the core spent on this run (model, reference, simulation, metrics), s —
    /// measured inside the core call, without the Python side (for the overhead benchmark).
    #[getter]
    fn core_s(&self) -> f64 {
        self.core_s
    }
    fn __len__(&self) -> usize {
        self.rec.len()
    }
    fn __repr__(&self) -> String {
        format!(
            "Recording(controller={}, samples={}, outcome={:?})",
            self.controller.name(),
            self.rec.len(),
            self.outcome
        )
    }
}

/// run(scenario, controller=None, cache=None) -> Recording
///
/// Simulates the perturbed half-step with one controller ("baseline", "zmp_only", "pid",
/// "fuzzy"; None: the scenario's local regulator), as `halfstep run --json` does: model,
/// reference, simulation, metrics. With `cache` (a ReferenceCache) the model and reference are
/// solved once per distinct body and gait and reused (the sweep's cache). The GIL is released
/// while the core runs.
#[pyfunction]
#[pyo3(signature = (scenario, controller = None, cache = None))]
fn run(
    py: Python<'_>,
    scenario: &Bound<'_, PyScenario>,
    controller: Option<&str>,
    cache: Option<sweep::PyReferenceCache>,
) -> PyResult<PyRecording> {
    // A copy, and the borrow released before the GIL: other threads may edit `scenario`.
    let sc = scenario.borrow().inner.clone();
    let c = match controller {
        Some(name) => parse_controller(name)?,
        None => Controller::from(sc.control.local),
    };
    let out = py.detach(move || -> halfstep::Result<_> {
        let t0 = Instant::now();
        let (sim, m) = match &cache {
            None => {
                let model = sc.build_model()?;
                let reference = experiment::reference(&sc, &model)?;
                experiment::run_one(&sc, &model, reference, c)?
            }
            Some(cache) => {
                let (model, reference) = cache.inner.get(&sc)?;
                experiment::run_one(&sc, &model, reference, c)?
            }
        };
        let json = experiment::run_json(&sc, c, &m);
        let outcome = sim.outcome();
        let rec = sim.recording;
        Ok((rec, json, outcome, t0.elapsed().as_secs_f64()))
    });
    let (rec, json, outcome, core_s) = out.map_err(verr)?;
    Ok(PyRecording {
        rec,
        controller: c,
        outcome,
        metrics: json_to_py(py, &json)?,
        core_s,
    })
}

/// compare(scenario) -> dict
///
/// The ablation (baseline, zmp_only, pid, fuzzy) and the paper's claims: the dict that
/// `halfstep compare --json` prints (the same core function). The GIL is released meanwhile.
#[pyfunction]
fn compare(py: Python<'_>, scenario: &Bound<'_, PyScenario>) -> PyResult<Py<PyAny>> {
    let sc = scenario.borrow().inner.clone();
    let v = py.detach(move || experiment::compare(&sc)).map_err(verr)?;
    json_to_py(py, &v)
}

/// A fuzzy inference system (Mamdani or Sugeno), compiled for evaluation.
#[pyclass(name = "Fis", module = "halfstep", frozen)]
pub struct PyFis {
    fis: halfstep::fuzzy::Fis,
    path: String,
}

/// An array-like as a C-contiguous float64 array: (shape, values).
fn float_array(x: &Bound<'_, PyAny>) -> PyResult<(Vec<usize>, Vec<f64>)> {
    let np = x.py().import("numpy")?;
    let a = np.call_method1("ascontiguousarray", (x, "float64"))?;
    let a = a.cast_into::<PyArrayDyn<f64>>()?;
    let ro = a.readonly();
    let shape = ro.shape().to_vec();
    let values = ro.as_slice()?.to_vec();
    Ok((shape, values))
}

/// A flat row-major buffer back as an array of `shape`.
fn shaped<'py>(py: Python<'py>, x: Vec<f64>, shape: &[usize]) -> PyResult<Bound<'py, PyAny>> {
    Ok(PyArray1::from_vec(py, x)
        .reshape(shape.to_vec())?
        .into_any())
}

#[pymethods]
impl PyFis {
    /// Reads a system by extension: .fis (MATLAB), .fll (fuzzylite), .toml, .json.
    #[staticmethod]
    fn load(path: std::path::PathBuf) -> PyResult<Self> {
        let fis = halfstep::fuzzy::Fis::load(&path).map_err(verr)?;
        fis.compile().map_err(verr)?;
        Ok(PyFis {
            fis,
            path: path.display().to_string(),
        })
    }

    /// The paper's fuzzy regulator (Figs. 5–7), as built in.
    #[staticmethod]
    fn paper() -> PyResult<Self> {
        Ok(PyFis {
            fis: halfstep::fuzzy::Fis::paper_default(),
            path: "<paper>".into(),
        })
    }

    /// Crisp outputs for `inputs`: shape (k,) → (m,), or (n, k) → (n, m), with k inputs and m
    /// outputs in the file's order (each input clamped to its range), as `halfstep fis eval`
    /// computes them. The GIL is released over the batch.
    fn eval<'py>(
        &self,
        py: Python<'py>,
        inputs: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (shape, x) = float_array(inputs)?;
        let k = self.fis.inputs.len();
        let m = self.fis.outputs.len();
        let names = || {
            self.fis
                .inputs
                .iter()
                .map(|v| v.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        };
        let (n, out_shape) = match shape.as_slice() {
            [kk] if *kk == k => (1, vec![m]),
            [n, kk] if *kk == k => (*n, vec![*n, m]),
            _ => {
                return Err(vmsg(format!(
                    "{}: the system takes {k} inputs ({}), got an array of shape {shape:?} (expected ({k},) or (n, {k}))",
                    self.path,
                    names()
                )));
            }
        };
        let fis = &self.fis;
        let y = py.detach(|| -> halfstep::Result<Vec<f64>> {
            let mut ev = fis.compile()?;
            let mut y = vec![0.0; n * m];
            for i in 0..n {
                ev.eval(&x[i * k..(i + 1) * k], &mut y[i * m..(i + 1) * m])?;
            }
            Ok(y)
        });
        shaped(py, y.map_err(verr)?, &out_shape)
    }

    /// Input variable names, in `eval`'s column order.
    #[getter]
    fn inputs(&self) -> Vec<String> {
        self.fis.inputs.iter().map(|v| v.name.clone()).collect()
    }
    /// Output variable names, in `eval`'s column order.
    #[getter]
    fn outputs(&self) -> Vec<String> {
        self.fis.outputs.iter().map(|v| v.name.clone()).collect()
    }
    /// Input ranges: (k, 2), [min, max] per input.
    #[getter]
    fn input_ranges<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let r: Vec<f64> = self.fis.inputs.iter().flat_map(|v| v.range).collect();
        arr2(py, &r, 2)
    }
    /// The system's name.
    #[getter]
    fn name(&self) -> String {
        self.fis.name.clone()
    }
    fn __repr__(&self) -> String {
        format!(
            "Fis(name={:?}, inputs={:?}, outputs={:?})",
            self.fis.name,
            self.inputs(),
            self.outputs()
        )
    }
}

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
        let ok = matches!(shape.as_slice(), [k] if *k == NJ)
            || matches!(shape.as_slice(), [_, k] if *k == NJ);
        if !ok {
            return Err(vmsg(format!(
                "field `{name}`: expected {NJ} numbers (paper joint order 1..{NJ}) or an (n, {NJ}) array, got shape {shape:?}"
            )));
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(vmsg(format!(
                "field `{name}`[{}] (joint {}): expected a finite number, got {}",
                i,
                i % NJ + 1,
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

/// rnea(q, v, a, scenario=None) -> tau
///
/// Inverse dynamics (recursive Newton–Euler): joint torques τ = M(q)a + h(q, v), N·m, for joint
/// angles q (rad), velocities v (rad/s), accelerations a (rad/s²); each (54,) or (n, 54). The
/// model is the plain tree (`halfstep dynamics`'s), or the scenario's (armature included).
#[pyfunction]
#[pyo3(signature = (q, v, a, scenario = None))]
fn rnea<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    a: &Bound<'py, PyAny>,
    scenario: Option<&Bound<'py, PyScenario>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (n, shape, x) = joint_arrays(&[("q", q), ("v", v), ("a", a)])?;
    let m = dyn_model(scenario)?;
    let y = py.detach(|| {
        let mut d = Data::new(&m);
        let mut y = Vec::with_capacity(n * NJ);
        for i in 0..n {
            let r = i * NJ..(i + 1) * NJ;
            y.extend_from_slice(dynamics::rnea(
                &m,
                &mut d,
                &x[0][r.clone()],
                &x[1][r.clone()],
                &x[2][r],
            ));
        }
        y
    });
    rows_out(py, y, &shape, &[NJ])
}

/// aba(q, v, tau, scenario=None) -> a
///
/// Forward dynamics (articulated-body algorithm, no joint held): accelerations a, rad/s², for
/// q (rad), v (rad/s), torques τ (N·m); each (54,) or (n, 54).
#[pyfunction]
#[pyo3(signature = (q, v, tau, scenario = None))]
fn aba<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
    scenario: Option<&Bound<'py, PyScenario>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (n, shape, x) = joint_arrays(&[("q", q), ("v", v), ("tau", tau)])?;
    let m = dyn_model(scenario)?;
    let y = py.detach(|| {
        let mut d = Data::new(&m);
        let mut y = Vec::with_capacity(n * NJ);
        for i in 0..n {
            let r = i * NJ..(i + 1) * NJ;
            y.extend_from_slice(dynamics::aba(
                &m,
                &mut d,
                &x[0][r.clone()],
                &x[1][r.clone()],
                &x[2][r],
                JointSet::EMPTY,
            ));
        }
        y
    });
    rows_out(py, y, &shape, &[NJ])
}

/// crba(q, scenario=None) -> M
///
/// The joint-space inertia matrix M(q) (+ armature), kg·m²: (54, 54) for q of shape (54,),
/// (n, 54, 54) for (n, 54); q in rad.
#[pyfunction]
#[pyo3(signature = (q, scenario = None))]
fn crba<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    scenario: Option<&Bound<'py, PyScenario>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (n, shape, x) = joint_arrays(&[("q", q)])?;
    let m = dyn_model(scenario)?;
    let y = py.detach(|| {
        let mut d = Data::new(&m);
        let mut y = Vec::with_capacity(n * NJ * NJ);
        for i in 0..n {
            y.extend_from_slice(dynamics::crba(&m, &mut d, &x[0][i * NJ..(i + 1) * NJ]));
        }
        y
    });
    rows_out(py, y, &shape, &[NJ, NJ])
}

/// com(q, scenario=None) -> c
///
/// The centre of mass in the world frame, m: (3,) for q of shape (54,), (n, 3) for (n, 54).
#[pyfunction]
#[pyo3(signature = (q, scenario = None))]
fn com<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    scenario: Option<&Bound<'py, PyScenario>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (n, shape, x) = joint_arrays(&[("q", q)])?;
    let m = dyn_model(scenario)?;
    let y = py.detach(|| {
        let mut d = Data::new(&m);
        (0..n)
            .flat_map(|i| {
                dynamics::center_of_mass(&m, &mut d, &x[0][i * NJ..(i + 1) * NJ]).to_array()
            })
            .collect::<Vec<f64>>()
    });
    rows_out(py, y, &shape, &[3])
}

/// zmp(q, v, a, scenario=None) -> p
///
/// The zero-moment point of the ground reaction (all inertial terms), m: (2,) or (n, 2) as
/// (x, y) on the ground; NaN where the vertical reaction f_z ≤ 0.
#[pyfunction]
#[pyo3(signature = (q, v, a, scenario = None))]
fn zmp<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    a: &Bound<'py, PyAny>,
    scenario: Option<&Bound<'py, PyScenario>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (n, shape, x) = joint_arrays(&[("q", q), ("v", v), ("a", a)])?;
    let m = dyn_model(scenario)?;
    let y = py.detach(|| {
        let mut d = Data::new(&m);
        (0..n)
            .flat_map(|i| {
                let r = i * NJ..(i + 1) * NJ;
                dynamics::zmp(&m, &mut d, &x[0][r.clone()], &x[1][r.clone()], &x[2][r])
                    .unwrap_or([f64::NAN; 2])
            })
            .collect::<Vec<f64>>()
    });
    rows_out(py, y, &shape, &[2])
}

/// The halfstep version of the core these bindings were built with.
#[pyfunction]
fn version() -> &'static str {
    halfstep::experiment::VERSION
}

/// The native module; `halfstep/__init__.py` re-exports it.
#[pymodule]
fn _halfstep(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyScenario>()?;
    m.add_class::<PyRecording>()?;
    m.add_class::<PyFis>()?;
    m.add_class::<sweep::PyReferenceCache>()?;
    m.add_class::<sweep::PySweep>()?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(compare, m)?)?;
    m.add_function(wrap_pyfunction!(version, m)?)?;
    for f in [
        wrap_pyfunction!(rnea, m)?,
        wrap_pyfunction!(aba, m)?,
        wrap_pyfunction!(crba, m)?,
        wrap_pyfunction!(com, m)?,
        wrap_pyfunction!(zmp, m)?,
    ] {
        m.add_function(f)?;
    }
    Ok(())
}
