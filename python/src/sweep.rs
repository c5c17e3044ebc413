//! The sweep's parts for Python: dotted paths (`Scenario.set/get/paths`), the reference cache,
//! and `Sweep`, a plan of points run through `halfstep::sweep::run_point`: the very lines of
//! `halfstep sweep`.

use crate::{PyScenario, verr, vmsg};
use halfstep::sim::Controller;
use halfstep::sweep::{self, Param, ParamValue, Plan, ReferenceCache, Sampling, Shard};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyFloat, PyInt, PyString};
use std::sync::Arc;

/// A Python value (bool, int, float or str) as a sweep value.
pub(crate) fn param_value(v: &Bound<'_, PyAny>) -> PyResult<ParamValue> {
    if v.is_instance_of::<PyBool>() {
        Ok(ParamValue::Bool(v.extract()?))
    } else if v.is_instance_of::<PyInt>() {
        Ok(ParamValue::Int(v.extract()?))
    } else if v.is_instance_of::<PyFloat>() {
        Ok(ParamValue::Float(v.extract()?))
    } else if v.is_instance_of::<PyString>() {
        Ok(ParamValue::Text(v.extract()?))
    } else if let Ok(x) = v.extract::<f64>() {
        // NumPy scalars and other numbers.
        Ok(ParamValue::Float(x))
    } else {
        Err(PyTypeError::new_err(format!(
            "a scenario value is a bool, int, float or str, not {}",
            v.get_type().name()?
        )))
    }
}

/// A TOML leaf as a Python value.
pub(crate) fn toml_to_py(py: Python<'_>, v: &toml::Value) -> PyResult<Py<PyAny>> {
    Ok(match v {
        toml::Value::Boolean(b) => PyBool::new(py, *b).to_owned().into_any().unbind(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any().unbind(),
        toml::Value::Float(x) => x.into_pyobject(py)?.into_any().unbind(),
        toml::Value::String(s) => s.into_pyobject(py)?.into_any().unbind(),
        other => other.to_string().into_pyobject(py)?.into_any().unbind(),
    })
}

/// Controller names as `halfstep sweep --controllers` takes them (the core's
/// `sweep::parse_controllers` of the names joined by commas); none: the scenario's local
/// regulator, as the CLI's default.
pub(crate) fn controllers(
    names: &[String],
    sc: &halfstep::scenario::Scenario,
) -> PyResult<Vec<Controller>> {
    if names.is_empty() {
        return Ok(vec![sc.control.local.into()]);
    }
    sweep::parse_controllers(&names.join(",")).map_err(verr)
}

/// The model and reference solved once per distinct body and gait, shared by every thread
/// that passes it (`run(..., cache=c)` from many Python threads, a `Sweep`'s runs).
#[pyclass(name = "ReferenceCache", module = "halfstep", frozen)]
#[derive(Clone, Default)]
pub struct PyReferenceCache {
    pub(crate) inner: Arc<ReferenceCache>,
}

#[pymethods]
impl PyReferenceCache {
    /// An empty cache.
    #[new]
    fn new() -> Self {
        PyReferenceCache::default()
    }
    /// How many distinct bodies and gaits it holds.
    fn __len__(&self) -> usize {
        self.inner.len()
    }
}

/// Sweep(scenario, params, controllers=None, random=None, seed=None, cache=None)
///
/// The points of a sweep, as `halfstep sweep` lays them out: a grid (cartesian product, first
/// parameter slowest, controllers fastest) or a Latin hypercube (`random=N`, `seed=S`).
/// `params`: specs as `--param` takes them, `PATH=START:STOP:N` or `PATH=a,b,c`; `controllers`:
/// names as `--controllers` takes them (None: the scenario's regulator); `cache`: a
/// ReferenceCache to share (None: a new one). Raises ValueError with the CLI's message.
/// `run(indices)` gives each point's JSON line, the same text `halfstep sweep` writes.
#[pyclass(name = "Sweep", module = "halfstep", frozen)]
pub struct PySweep {
    base: halfstep::scenario::Scenario,
    plan: Plan,
    cache: PyReferenceCache,
    specs: Vec<String>,
    random: Option<usize>,
    seed: Option<u64>,
    controller_names: Vec<String>,
}

#[pymethods]
impl PySweep {
    /// Sweep(scenario, params, controllers=None, random=None, seed=None, cache=None)
    ///
    /// `params`: specs as `--param` takes them, `PATH=START:STOP:N` or `PATH=a,b,c`;
    /// `controllers`: names as `--controllers` takes them (None: the scenario's regulator);
    /// `random=N, seed=S`: as `--random N --seed S`. Raises ValueError with the CLI's message.
    #[new]
    #[pyo3(signature = (scenario, params, controllers = None, random = None, seed = None, cache = None))]
    fn new(
        scenario: &PyScenario,
        params: Vec<String>,
        controllers: Option<Vec<String>>,
        random: Option<usize>,
        seed: Option<u64>,
        cache: Option<PyReferenceCache>,
    ) -> PyResult<Self> {
        let parsed = params
            .iter()
            .map(|s| Param::parse(s))
            .collect::<halfstep::Result<Vec<_>>>()
            .map_err(verr)?;
        let sampling = Sampling::from_flags(random, seed).map_err(verr)?;
        let names = controllers.unwrap_or_default();
        let base = scenario.inner.clone();
        let ctl = self::controllers(&names, &base)?;
        let plan = Plan::new(&base, parsed, sampling, ctl).map_err(verr)?;
        Ok(PySweep {
            base,
            plan,
            cache: cache.unwrap_or_default(),
            specs: params,
            random,
            seed,
            controller_names: names,
        })
    }

    /// Number of points (runs) of the whole sweep.
    fn __len__(&self) -> usize {
        self.plan.points.len()
    }

    /// The indices of one shard, `"I/N"` as `--shard` takes it (None: every point), in order.
    #[pyo3(signature = (shard = None))]
    fn indices(&self, shard: Option<&str>) -> PyResult<Vec<usize>> {
        let s = match shard {
            Some(s) => Shard::parse(s).map_err(verr)?,
            None => Shard::ALL,
        };
        Ok(self.plan.shard(s).map(|p| p.index).collect())
    }

    /// Point `index`: {"index", "params": {path: value}, "controller"}.
    fn point(&self, py: Python<'_>, index: usize) -> PyResult<Py<PyAny>> {
        let p = self.get(index)?;
        let params: serde_json::Map<String, serde_json::Value> = self
            .plan
            .params
            .iter()
            .zip(&p.values)
            .map(|(q, v)| (q.path.clone(), serde_json::to_value(v).unwrap_or_default()))
            .collect();
        let v = serde_json::json!({"index": p.index, "params": params, "controller": p.controller.name()});
        crate::json_to_py(py, &v)
    }

    /// run(indices=None, threads=1) -> list[str]
    ///
    /// Runs the points `indices` (None: all) and returns their lines in the order given, each
    /// exactly as `halfstep sweep` writes it (compact JSON and "\n"). `threads`: the core's
    /// threads for this call (0: all cores; 1: on the calling thread). The GIL is released.
    /// A point that cannot run is a line with its status, never an exception. Ctrl-C stops
    /// it after the runs in flight (KeyboardInterrupt; their lines are dropped).
    #[pyo3(signature = (indices = None, threads = 1))]
    fn run(
        &self,
        py: Python<'_>,
        indices: Option<Vec<usize>>,
        threads: usize,
    ) -> PyResult<Vec<String>> {
        let idx = indices.unwrap_or_else(|| (0..self.plan.points.len()).collect());
        let points = idx
            .iter()
            .map(|&i| self.get(i))
            .collect::<PyResult<Vec<_>>>()?;
        let (base, plan, cache) = (&self.base, &self.plan, &*self.cache.inner);
        py.detach(|| -> PyResult<Vec<String>> {
            if threads == 1 {
                let mut out = Vec::with_capacity(points.len());
                let mut checked = std::time::Instant::now();
                for p in &points {
                    out.push(sweep::line_text(&sweep::run_point(base, plan, p, cache)));
                    if checked.elapsed() >= crate::SIGNAL_CHECK {
                        crate::check_signals()?;
                        checked = std::time::Instant::now();
                    }
                }
                return Ok(out);
            }
            let mut out = vec![String::new(); points.len()];
            // run_parallel hands lines back as they finish; each goes to its point's place.
            let pos: std::collections::HashMap<usize, Vec<usize>> =
                points
                    .iter()
                    .enumerate()
                    .fold(Default::default(), |mut m, (k, p)| {
                        m.entry(p.index).or_insert_with(Vec::new).push(k);
                        m
                    });
            let mut used: std::collections::HashMap<usize, usize> = Default::default();
            // The sweep on a thread of its own; this one (Python's main thread, for Ctrl-C)
            // looks for signals meanwhile and, on one, asks the core to stop.
            let done = std::sync::atomic::AtomicBool::new(false);
            let (ran, interrupted) = std::thread::scope(|s| {
                let worker = s.spawn(|| {
                    let r = sweep::run_parallel(base, plan, &points, threads, cache, |p, line| {
                        let u = used.entry(p.index).or_insert(0);
                        let k = pos[&p.index][*u];
                        *u += 1;
                        out[k] = sweep::line_text(&line);
                        Ok(())
                    });
                    done.store(true, std::sync::atomic::Ordering::SeqCst);
                    r
                });
                let mut interrupted = None;
                while !done.load(std::sync::atomic::Ordering::SeqCst) {
                    std::thread::sleep(std::time::Duration::from_millis(10));
                    if interrupted.is_none()
                        && let Err(e) = crate::check_signals()
                    {
                        halfstep::io::request_interrupt(2);
                        interrupted = Some(e);
                    }
                }
                let ran = worker
                    .join()
                    .unwrap_or_else(|_| Err(halfstep::Error::input("sweep", "a thread panicked")));
                (ran, interrupted)
            });
            if let Some(e) = interrupted {
                halfstep::io::clear_interrupt();
                return Err(e);
            }
            ran.map_err(verr)?;
            Ok(out)
        })
    }

    /// resume(text, name) -> (done, keep_bytes)
    ///
    /// What an existing output file's `text` holds for this sweep (as `--resume` reads it,
    /// `name` for messages): the sorted indices already done, and how many bytes are whole
    /// lines (truncate the file there before appending). Raises ValueError naming `--resume`
    /// when the text is not this sweep's output.
    fn resume(&self, text: &str, name: &str) -> PyResult<(Vec<usize>, usize)> {
        let r = sweep::resume(text, name, &self.plan).map_err(verr)?;
        let mut done: Vec<usize> = r.done.into_iter().collect();
        done.sort_unstable();
        Ok((done, r.keep_bytes))
    }

    /// The reference cache the runs share.
    #[getter]
    fn cache(&self) -> PyReferenceCache {
        self.cache.clone()
    }

    /// The parameter paths, in the order given.
    #[getter]
    fn paths(&self) -> Vec<String> {
        self.plan.params.iter().map(|p| p.path.clone()).collect()
    }

    /// The arguments this sweep was made from (for pickling; the cache is not carried).
    fn __reduce__(slf: &Bound<'_, Self>) -> PyResult<(Py<PyAny>, Py<PyAny>)> {
        let py = slf.py();
        let me = slf.get();
        let cls = py.get_type::<PySweep>().into_any().unbind();
        let sc = Py::new(
            py,
            PyScenario {
                inner: me.base.clone(),
            },
        )?;
        let ctl = if me.controller_names.is_empty() {
            None
        } else {
            Some(me.controller_names.clone())
        };
        let args = (sc, me.specs.clone(), ctl, me.random, me.seed)
            .into_pyobject(py)?
            .into_any()
            .unbind();
        Ok((cls, args))
    }
}

impl PySweep {
    fn get(&self, index: usize) -> PyResult<&sweep::Point> {
        self.plan.points.get(index).ok_or_else(|| {
            vmsg(format!(
                "point {index}: the sweep has {} points (0..{})",
                self.plan.points.len(),
                self.plan.points.len().saturating_sub(1)
            ))
        })
    }
}
