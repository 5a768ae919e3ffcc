//! `analyze`: the core's modulation analysis, returned as plain nested dicts (SI, arcsec).

use crate::errors::to_py;
use crate::schemes::PyScheme;
use crate::sim::sensor_model_from_dict;
use nalgebra::{Matrix3, Vector3};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rotalign_core::modulation::{self, Analysis, TermRow, WindowStats};

fn v3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

fn m3(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    [[m[(0, 0)], m[(0, 1)], m[(0, 2)]], [m[(1, 0)], m[(1, 1)], m[(1, 2)]], [m[(2, 0)], m[(2, 1)], m[(2, 2)]]]
}

fn stats_dict<'py>(py: Python<'py>, s: &WindowStats) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("t0", s.t0)?;
    d.set_item("t1", s.t1)?;
    d.set_item("duration", s.duration)?;
    d.set_item("mean_cos", s.mean_cos)?;
    d.set_item("mean_sin", s.mean_sin)?;
    d.set_item("first_moment", s.first_moment)?;
    d.set_item("second_moment", s.second_moment)?;
    d.set_item("mean_cos2", s.mean_cos2)?;
    d.set_item("mean_sin2", s.mean_sin2)?;
    d.set_item("mean_rate", s.mean_rate)?;
    d.set_item("mean_abs_rate", s.mean_abs_rate)?;
    d.set_item("theta_start", s.theta_start)?;
    d.set_item("theta_end", s.theta_end)?;
    d.set_item("net_angle", s.net_angle)?;
    d.set_item("travel", s.travel)?;
    d.set_item("moves", s.moves)?;
    d.set_item("mean_rate_trig", s.mean_rate_trig)?;
    Ok(d)
}

fn row_dict<'py>(py: Python<'py>, r: &TermRow) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("term", r.term)?;
    d.set_item("triad", r.triad.name())?;
    d.set_item("label", r.label)?;
    d.set_item("unit", r.unit)?;
    d.set_item("period_mean_b", r.period_mean_b.as_ref().map(v3))?;
    d.set_item("window_mean_b", v3(&r.window_mean_b))?;
    d.set_item("window_mean_n", v3(&r.window_mean_n))?;
    d.set_item("window_first_moment_n", v3(&r.window_first_moment_n))?;
    d.set_item("heading_arcsec", r.heading_arcsec)?;
    d.set_item("heading_open_loop_arcsec", r.heading_open_loop_arcsec)?;
    d.set_item("level_arcsec", r.level_arcsec)?;
    d.set_item("why", r.why)?;
    Ok(d)
}

fn analysis_dict<'py>(py: Python<'py>, a: &Analysis) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("scheme", &a.scheme)?;
    d.set_item("window", [a.window.0, a.window.1])?;
    d.set_item("period", a.period.map(|(p, q)| [p, q]))?;
    d.set_item("window_stats", stats_dict(py, &a.window_stats)?)?;
    d.set_item("period_stats", a.period_stats.as_ref().map(|s| stats_dict(py, s)).transpose()?)?;
    let rows = a.rows.iter().map(|r| row_dict(py, r)).collect::<PyResult<Vec<_>>>()?;
    d.set_item("rows", rows)?;
    let n = PyDict::new(py);
    n.set_item("gyro_psd_window_b", m3(&a.noise.gyro_psd_window_b))?;
    n.set_item("gyro_psd_period_b", a.noise.gyro_psd_period_b.as_ref().map(m3))?;
    n.set_item("accel_psd_window_b", m3(&a.noise.accel_psd_window_b))?;
    n.set_item("accel_psd_period_b", a.noise.accel_psd_period_b.as_ref().map(m3))?;
    let b = PyDict::new(py);
    b.set_item("arw_eff", a.noise.bound.arw_eff)?;
    b.set_item("heading_arcsec", a.noise.bound.heading_arcsec)?;
    b.set_item("heading_end_point_arcsec", a.noise.bound.heading_end_point_arcsec)?;
    n.set_item("bound", b)?;
    d.set_item("noise", n)?;
    d.set_item("heading_arcsec", a.heading_arcsec)?;
    d.set_item("level_arcsec", a.level_arcsec)?;
    d.set_item("not_covered", a.not_covered.clone())?;
    Ok(d)
}

/// Modulation analysis of a sensor model under a scheme over the window [t0, t1] s.
///
/// SI in: lat, heading (clockwise from north), pitch, roll in rad; height m; `sensor` the
/// sensor dict of `simulate`. Out: nested dicts — `rows` (one per active error term: window
/// and period means in b and n, SI; predicted heading and level, arcsec, heading + =
/// clockwise = +φ_U), `window_stats`/`period_stats` (schedule statistics, rad, s), `noise`
/// (averaged PSDs and the white-noise heading bound, arcsec), totals and `not_covered`.
#[pyfunction]
#[pyo3(signature = (scheme, lat, height, heading, pitch, roll, sensor, t0, t1))]
#[allow(clippy::too_many_arguments)]
fn analyze<'py>(
    py: Python<'py>,
    scheme: &Bound<'py, PyScheme>,
    lat: f64,
    height: f64,
    heading: f64,
    pitch: f64,
    roll: f64,
    sensor: &Bound<'py, PyDict>,
    t0: f64,
    t1: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let carrier = crate::sim::carrier_from_args(lat, height, heading, pitch, roll)?;
    let model = sensor_model_from_dict(sensor)?;
    let scheme = &scheme.get().inner;
    let a = py.detach(|| modulation::analyze(scheme, &carrier.site, &carrier.c_bn, &model, (t0, t1))).map_err(to_py)?;
    analysis_dict(py, &a)
}

/// Schedule statistics over [t0, t1] s (rad, rad/s, s): means of cos/sin θ and their moments,
/// ⟨θ̇⟩, ⟨|θ̇|⟩, net angle, travel ∫|θ̇| dt, number of moves overlapping the window.
#[pyfunction]
fn window_stats<'py>(py: Python<'py>, scheme: &Bound<'py, PyScheme>, t0: f64, t1: f64) -> PyResult<Bound<'py, PyDict>> {
    let scheme = &scheme.get().inner;
    let s = py.detach(|| modulation::window_stats(scheme, t0, t1)).map_err(to_py)?;
    stats_dict(py, &s)
}

/// The white-noise heading bound N_eff/(Ω cos L √T), arcsec, for horizontal ARWs (rad/√s) at
/// latitude `lat` (rad) over `duration` s: the one place it is computed.
#[pyfunction]
fn noise_bound_arcsec(arw_x: f64, arw_y: f64, lat: f64, duration: f64) -> PyResult<f64> {
    let site = rotalign_core::earth::Site::new(lat, 0.0).map_err(to_py)?;
    Ok(modulation::noise_bound(arw_x, arw_y, &site, duration).map_err(to_py)?.heading_arcsec)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(noise_bound_arcsec, m)?)?;
    m.add_function(wrap_pyfunction!(analyze, m)?)?;
    m.add_function(wrap_pyfunction!(window_stats, m)?)?;
    Ok(())
}
