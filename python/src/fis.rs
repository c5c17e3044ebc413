//! `Fis`: the core's fuzzy engine, evaluated over NumPy arrays; the array helpers the other
//! modules share.

use crate::{arr2, verr, vmsg};
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;

/// A fuzzy inference system (Mamdani or Sugeno), compiled for evaluation.
#[pyclass(name = "Fis", module = "halfstep", frozen)]
pub struct PyFis {
    pub(crate) fis: halfstep::fuzzy::Fis,
    pub(crate) path: String,
}

/// An array-like as a C-contiguous float64 array: (shape, values).
pub(crate) fn float_array(x: &Bound<'_, PyAny>) -> PyResult<(Vec<usize>, Vec<f64>)> {
    let np = x.py().import("numpy")?;
    let a = np.call_method1("ascontiguousarray", (x, "float64"))?;
    let a = a.cast_into::<PyArrayDyn<f64>>()?;
    let ro = a.readonly();
    let shape = ro.shape().to_vec();
    let values = ro.as_slice()?.to_vec();
    Ok((shape, values))
}

/// A flat row-major buffer back as an array of `shape`.
pub(crate) fn shaped<'py>(
    py: Python<'py>,
    x: Vec<f64>,
    shape: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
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
