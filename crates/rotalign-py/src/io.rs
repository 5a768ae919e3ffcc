//! The IMU log CSV format: `parse_csv(bytes, source)` and `write_csv(...)` over the core's
//! `logfmt` (the file itself is read and written by Python).

use crate::errors::{input_error, to_py};
use crate::sim::log_to_dict;
use numpy::{PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use rotalign_core::logfmt;
use rotalign_core::truth::ImuLog;

/// Parse CSV bytes; `source` names the input in errors. Returns a dict with the arrays t,
/// dtheta (n, 3), dv (n, 3), theta (or None), the float t_start, and comments (list of str),
/// columns (header names as written), header_line (1-based line of the header row).
#[pyfunction]
fn parse_csv<'py>(py: Python<'py>, data: &Bound<'py, PyBytes>, source: &str) -> PyResult<Bound<'py, PyDict>> {
    let bytes = data.as_bytes();
    let parsed = py.detach(|| logfmt::parse_csv(bytes, source)).map_err(to_py)?;
    let out = log_to_dict(py, parsed.log)?;
    out.set_item("comments", parsed.comments)?;
    out.set_item("columns", parsed.columns)?;
    out.set_item("header_line", parsed.header_line)?;
    Ok(out)
}

fn rows3(name: &str, a: &PyReadonlyArray2<'_, f64>, n: usize) -> PyResult<Vec<[f64; 3]>> {
    let v = a.as_array();
    if v.dim() != (n, 3) {
        return Err(input_error(format!("{name}: expected shape ({n}, 3), got {:?}", v.shape())));
    }
    Ok(v.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect())
}

/// CSV bytes of a log (SI arrays as in `parse_csv`) with `comments` as leading `# ` lines.
#[pyfunction]
#[pyo3(signature = (t, dtheta, dv, theta, comments))]
fn write_csv<'py>(
    py: Python<'py>,
    t: PyReadonlyArray1<'py, f64>,
    dtheta: PyReadonlyArray2<'py, f64>,
    dv: PyReadonlyArray2<'py, f64>,
    theta: Option<PyReadonlyArray1<'py, f64>>,
    comments: Vec<String>,
) -> PyResult<Bound<'py, PyBytes>> {
    let t = t.as_array().to_vec();
    let n = t.len();
    let theta = match theta {
        Some(th) if th.as_array().len() != n => {
            return Err(input_error(format!("theta: expected shape ({n},), got ({},)", th.as_array().len())))
        }
        Some(th) => Some(th.as_array().to_vec()),
        None => None,
    };
    let log = ImuLog { t, dtheta: rows3("dtheta", &dtheta, n)?, dv: rows3("dv", &dv, n)?, theta, t_start: 0.0 };
    let bytes = py.detach(|| logfmt::write_csv(&log, &comments)).map_err(to_py)?;
    Ok(PyBytes::new(py, &bytes))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(parse_csv, m)?)?;
    m.add_function(wrap_pyfunction!(write_csv, m)?)?;
    Ok(())
}
