//! `allan_deviation`, `log_spaced_clusters`: the core's overlapping Allan deviation (hours of
//! 100 Hz data, so it runs in Rust without the GIL); the noise fit is done in Python.

use crate::errors::input_error;
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use rotalign_core::allan;

type Curve<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<u64>>);

/// Overlapping Allan deviation of the rate whose increments over `dt` s are `increments`, at
/// the cluster sizes `m_list`. Returns numpy arrays (tau s, sigma in increment units per s,
/// number of second differences averaged); cluster sizes with no second difference
/// (m = 0 or 2m > n) are left out.
#[pyfunction]
fn allan_deviation<'py>(
    py: Python<'py>,
    increments: PyReadonlyArray1<'py, f64>,
    dt: f64,
    m_list: Vec<usize>,
) -> PyResult<Curve<'py>> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(input_error(format!("dt: expected a finite number > 0, got {dt}")));
    }
    let x = increments.as_array().to_vec();
    if let Some(k) = x.iter().position(|v| !v.is_finite()) {
        return Err(input_error(format!("increments[{k}]: expected a finite number")));
    }
    let out = py.detach(|| allan::allan_deviation(&x, dt, &m_list));
    let tau: Vec<f64> = out.iter().map(|r| r.0).collect();
    let sigma: Vec<f64> = out.iter().map(|r| r.1).collect();
    let count: Vec<u64> = out.iter().map(|r| r.2 as u64).collect();
    Ok((tau.into_pyarray(py), sigma.into_pyarray(py), count.into_pyarray(py)))
}

/// Cluster sizes 1 … (n − 1)/2, about `per_decade` per decade, without repeats.
#[pyfunction]
fn log_spaced_clusters(n: usize, per_decade: usize) -> Vec<usize> {
    allan::log_spaced_clusters(n, per_decade)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(allan_deviation, m)?)?;
    m.add_function(wrap_pyfunction!(log_spaced_clusters, m)?)?;
    Ok(())
}
