//! `halfstep._halfstep`: the Python bindings of the halfstep core (PyO3, abi3).
//!
//! Every entry point goes through the same library function as the CLI (`halfstep::experiment`
//! for `run`/`compare`, `Scenario::load`/`from_toml`, the fuzzy engine, the dynamics
//! algorithms), releases the GIL while the core computes, and turns every `halfstep::Error`
//! into a `ValueError` carrying the message the CLI prints after `halfstep: `.

use halfstep::experiment;
use halfstep::sim::{Controller, Recording as CoreRecording};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::time::Instant;

mod dynamics;
mod fis;
mod sweep;

use fis::PyFis;

/// The core's error as a `ValueError` with the CLI's message (`halfstep::error::chain_text`).
pub(crate) fn verr(e: impl std::error::Error + 'static) -> PyErr {
    PyValueError::new_err(halfstep::error::chain_text(&e))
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
    Controller::ALL5
        .into_iter()
        .find(|c| c.name().eq_ignore_ascii_case(name))
        .ok_or_else(|| {
            vmsg(format!(
                "invalid value '{name}' for '--controller <CONTROLLER>' [possible values: baseline, zmp_only, pid, fuzzy, capture_step]"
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

pub(crate) fn arr2<'py>(py: Python<'py>, x: &[f64], cols: usize) -> PyResult<Bound<'py, PyAny>> {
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
        arr2(py, &self.rec.q, self.rec.nv)
    }
    /// Joint velocities, rad/s: (samples, 54).
    #[getter]
    fn v<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        arr2(py, &self.rec.v, self.rec.nv)
    }
    /// Reference joint angles, rad: (samples, 54).
    #[getter]
    fn q_ref<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        arr2(py, &self.rec.q_ref, self.rec.nv)
    }
    /// Total actuator input u = u_ref + Δu_ZMP + Δu_local: (samples, 54), V for DC motors
    /// (N·m for ideal actuators).
    #[getter]
    fn u<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let r = &self.rec;
        let u: Vec<f64> = (0..r.u_ref.len())
            .map(|i| r.u_ref[i] + r.du_zmp[i] + r.du_local[i])
            .collect();
        arr2(py, &u, r.nv)
    }
    /// Reference actuator input u_ref: (samples, 54), V (N·m for ideal actuators).
    #[getter]
    fn u_ref<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        arr2(py, &self.rec.u_ref, self.rec.nv)
    }
    /// ZMP correction Δu_ZMP: (samples, 54), V (twins included).
    #[getter]
    fn du_zmp<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        arr2(py, &self.rec.du_zmp, self.rec.nv)
    }
    /// Local correction Δu_local: (samples, 54), V (twins included).
    #[getter]
    fn du_local<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        arr2(py, &self.rec.du_local, self.rec.nv)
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

/// How often a computation that released the GIL looks for a signal (Ctrl-C), at most.
pub(crate) const SIGNAL_CHECK: std::time::Duration = std::time::Duration::from_millis(50);

/// Runs Python's signal handlers (Ctrl-C's raises KeyboardInterrupt) from a thread that
/// released the GIL: takes it for the check. Their exception, if any.
pub(crate) fn check_signals() -> PyResult<()> {
    Python::attach(|py| py.check_signals())
}

/// `experiment::run_one` stepped here, so that Ctrl-C stops a long run within
/// [`SIGNAL_CHECK`] plus one sample: the same simulation, and the same metrics
/// (`experiment::run_metrics`).
fn run_one_interruptible(
    sc: &halfstep::scenario::Scenario,
    model: &halfstep::model::Model,
    reference: std::sync::Arc<halfstep::gait::Reference>,
    c: Controller,
) -> PyResult<(halfstep::sim::Simulation, halfstep::metrics::Metrics)> {
    let mut sim =
        halfstep::sim::Simulation::with_reference(sc, model.clone(), reference, c).map_err(verr)?;
    let mut checked = Instant::now();
    while !sim.done() {
        sim.step().map_err(verr)?;
        if checked.elapsed() >= SIGNAL_CHECK {
            check_signals()?;
            checked = Instant::now();
        }
    }
    let m = halfstep::experiment::run_metrics(sc, model, &sim);
    Ok((sim, m))
}

/// run(scenario, controller=None, cache=None) -> Recording
///
/// Simulates the perturbed half-step with one controller ("baseline", "zmp_only", "pid",
/// "fuzzy"; None: the scenario's local regulator), as `halfstep run --json` does: model,
/// reference, simulation, metrics. With `cache` (a ReferenceCache) the model and reference are
/// solved once per distinct body and gait and reused (the sweep's cache). The GIL is released
/// while the core runs; Ctrl-C interrupts the simulation within 0.1 s (KeyboardInterrupt).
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
    let out = py.detach(move || -> PyResult<_> {
        let t0 = Instant::now();
        let (sim, m) = match &cache {
            None => {
                let model = sc.build_model().map_err(verr)?;
                let reference = experiment::reference(&sc, &model).map_err(verr)?;
                run_one_interruptible(&sc, &model, reference, c)?
            }
            Some(cache) => {
                let (model, reference) = cache.inner.get(&sc).map_err(verr)?;
                run_one_interruptible(&sc, &model, reference, c)?
            }
        };
        let json = experiment::run_json(&sc, c, &m);
        let outcome = sim.outcome();
        let rec = sim.recording;
        Ok((rec, json, outcome, t0.elapsed().as_secs_f64()))
    });
    let (rec, json, outcome, core_s) = out?;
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
        wrap_pyfunction!(dynamics::rnea, m)?,
        wrap_pyfunction!(dynamics::aba, m)?,
        wrap_pyfunction!(dynamics::crba, m)?,
        wrap_pyfunction!(dynamics::com, m)?,
        wrap_pyfunction!(dynamics::zmp, m)?,
    ] {
        m.add_function(f)?;
    }
    Ok(())
}
