//! `detect_base`: is the base still or swaying (the core's `base::detect`), as a dict (SI).

use crate::errors::to_py;
use crate::io::log_from_arrays;
use numpy::{PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rotalign_core::base::{detect, Channel};

fn channel_dict<'py>(py: Python<'py>, c: &Channel) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("rms", c.rms)?;
    d.set_item("noise", c.noise)?;
    d.set_item("swaying", c.swaying)?;
    d.set_item("period", c.period)?;
    d.set_item("amplitude", c.amplitude)?;
    Ok(d)
}

/// Classify the base of a log: `{"model": "still"|"swaying", "pitch", "roll", "yaw" (None
/// without theta), "heave": {rms, noise, swaying, period, amplitude}, "yaw_wander" and
/// "yaw_wander_noise" (detrended yaw angle RMS and its still prediction, rad; None without
/// theta), "blocks", "block_s"}`.
/// Rates in rad/s, specific force in m/s², amplitudes in rad (angles) or m (heave), periods s.
#[pyfunction]
#[pyo3(signature = (t, dtheta, dv, theta, t_start))]
fn detect_base<'py>(
    py: Python<'py>,
    t: PyReadonlyArray1<'py, f64>,
    dtheta: PyReadonlyArray2<'py, f64>,
    dv: PyReadonlyArray2<'py, f64>,
    theta: Option<PyReadonlyArray1<'py, f64>>,
    t_start: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let log = log_from_arrays(&t, &dtheta, &dv, theta.as_ref(), t_start)?;
    let m = py.detach(|| detect(&log)).map_err(to_py)?;
    let out = PyDict::new(py);
    out.set_item("model", m.model.name())?;
    out.set_item("pitch", channel_dict(py, &m.pitch)?)?;
    out.set_item("roll", channel_dict(py, &m.roll)?)?;
    match &m.yaw {
        Some(y) => out.set_item("yaw", channel_dict(py, y)?)?,
        None => out.set_item("yaw", py.None())?,
    }
    out.set_item("heave", channel_dict(py, &m.heave)?)?;
    out.set_item("yaw_wander", m.yaw_wander)?;
    out.set_item("yaw_wander_noise", m.yaw_wander_noise)?;
    out.set_item("blocks", m.blocks)?;
    out.set_item("block_s", m.block_s)?;
    Ok(out)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(detect_base, m)?)?;
    Ok(())
}
