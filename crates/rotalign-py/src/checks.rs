//! `encoder_fit`: the encoder-against-gyro fit of the integrity checks (ratio, latency with 1σ),
//! for the Python edge that compensates an encoder latency before aligning; `integrity_checks`:
//! the checks before alignment alone (findings and diagnostics, no filter), for the clean-log
//! grid and the reader.

use crate::align::align_config_from_dict;
use crate::dictargs::invalid;
use crate::io::log_from_arrays;
use numpy::{PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rotalign_core::checks::{before_alignment, encoder_fit as fit};
use rotalign_core::truth::ImuLog;

/// Fit the encoder θ (n,) against the z gyro of dtheta (n, 3) (SI; t (n,), t_start as for
/// `align_arrays`, the alignment configuration for the priors). Returns a dict of `ratio`,
/// `ratio_sigma`, `latency`, `latency_sigma` (s), `earth_z`, `earth_z_sigma` (rad/s),
/// `gyro_range`, `encoder_range` (rad), or None when the log is too short to fit.
#[pyfunction]
#[pyo3(signature = (t, dtheta, theta, t_start, config))]
fn encoder_fit<'py>(
    py: Python<'py>,
    t: PyReadonlyArray1<'py, f64>,
    dtheta: PyReadonlyArray2<'py, f64>,
    theta: PyReadonlyArray1<'py, f64>,
    t_start: f64,
    config: &Bound<'py, PyDict>,
) -> PyResult<Option<Bound<'py, PyDict>>> {
    let cfg = align_config_from_dict(config)?;
    let n = t.len()?;
    let d = dtheta.as_array();
    if d.shape() != [n, 3] {
        return Err(invalid("dtheta", &format!("an array of shape ({n}, 3)")));
    }
    if theta.len()? != n {
        return Err(invalid("theta", &format!("an array of length {n}")));
    }
    let log = ImuLog {
        t: t.as_array().to_vec(),
        dtheta: d.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect(),
        dv: vec![[0.0; 3]; n],
        theta: Some(theta.as_array().to_vec()),
        t_start,
    };
    let Some(f) = py.detach(|| fit(&log, &cfg)) else { return Ok(None) };
    let out = PyDict::new(py);
    for (k, v) in [
        ("ratio", f.ratio),
        ("ratio_sigma", f.ratio_sigma),
        ("latency", f.latency),
        ("latency_sigma", f.latency_sigma),
        ("earth_z", f.earth_z),
        ("earth_z_sigma", f.earth_z_sigma),
        ("gyro_range", f.gyro_range),
        ("encoder_range", f.encoder_range),
    ] {
        out.set_item(k, v)?;
    }
    Ok(Some(out))
}

/// The checks before alignment on arrays (SI, as `align_arrays`): a dict of `findings` (a list
/// of `{"code", "values", "intervals"}`) and `diagnostics` (name -> value).
#[pyfunction]
#[pyo3(signature = (t, dtheta, dv, theta, t_start, config))]
fn integrity_checks<'py>(
    py: Python<'py>,
    t: PyReadonlyArray1<'py, f64>,
    dtheta: PyReadonlyArray2<'py, f64>,
    dv: PyReadonlyArray2<'py, f64>,
    theta: Option<PyReadonlyArray1<'py, f64>>,
    t_start: f64,
    config: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    let cfg = align_config_from_dict(config)?;
    let log = log_from_arrays(&t, &dtheta, &dv, theta.as_ref(), t_start)?;
    let (findings, diagnostics) = py.detach(|| before_alignment(&log, &cfg));
    let out = PyDict::new(py);
    let list = PyList::empty(py);
    for f in &findings {
        let fd = PyDict::new(py);
        fd.set_item("code", f.code)?;
        let values = PyDict::new(py);
        for (name, v) in &f.values {
            values.set_item(*name, *v)?;
        }
        fd.set_item("values", values)?;
        fd.set_item("intervals", f.intervals.iter().map(|&(a, b)| vec![a, b]).collect::<Vec<_>>())?;
        list.append(fd)?;
    }
    out.set_item("findings", list)?;
    let diag = PyDict::new(py);
    for (name, v) in &diagnostics {
        diag.set_item(*name, *v)?;
    }
    out.set_item("diagnostics", diag)?;
    Ok(out)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(encoder_fit, m)?)?;
    m.add_function(wrap_pyfunction!(integrity_checks, m)?)?;
    Ok(())
}
