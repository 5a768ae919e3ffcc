//! `Scheme` and `list_schemes`: the core's rotation schedules, SI in and out.

use crate::errors::{input_error, to_py};
use numpy::ndarray::{Array2, ArrayD};
use numpy::{AllowTypeChange, IntoPyArray, PyArray2, PyArrayDyn, PyArrayLikeDyn};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use rotalign_core::scheme::{MoveLimits, Scheme, SchemeKind, SchemeParams, Step};

/// A rotation scheme: encoder angle θ(t), rate and acceleration (rad, rad/s, rad/s²).
#[pyclass(name = "Scheme", frozen, module = "rotalign._core")]
pub struct PyScheme {
    /// The core scheme (public so other binding files can take `PyRef<PyScheme>`).
    pub inner: Scheme,
}

/// Map f over an array of times without the GIL.
fn map_times<'py>(
    py: Python<'py>,
    t: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
    f: impl Fn(f64) -> f64 + Send + Sync,
) -> Bound<'py, PyArrayDyn<f64>> {
    let view = t.as_array();
    let out: ArrayD<f64> = py.detach(|| view.mapv(&f));
    out.into_pyarray(py)
}

/// One step of a custom schedule from ("move", angle_rad, rate_rad_s | None) or ("dwell", s).
fn step_from_tuple(i: usize, item: &Bound<'_, PyAny>) -> PyResult<Step> {
    let bad = || {
        input_error(format!("steps[{i}]: expected (\"move\", angle_rad, rate_rad_s or None) or (\"dwell\", seconds)"))
    };
    let tuple = item.cast::<PyTuple>().map_err(|_| bad())?;
    let kind: String = tuple.get_item(0).and_then(|k| k.extract()).map_err(|_| bad())?;
    match (kind.as_str(), tuple.len()) {
        ("move", 2 | 3) => {
            let angle: f64 = tuple.get_item(1)?.extract().map_err(|_| bad())?;
            let rate: Option<f64> =
                if tuple.len() == 3 { tuple.get_item(2)?.extract().map_err(|_| bad())? } else { None };
            Ok(Step::Move { angle, rate })
        }
        ("dwell", 2) => Ok(Step::Dwell { duration: tuple.get_item(1)?.extract().map_err(|_| bad())? }),
        _ => Err(bad()),
    }
}

#[pymethods]
impl PyScheme {
    /// A built-in scheme by name or alias; unset parameters take the paper's values
    /// (18 deg/s, 1 s dwell, 1.4 N·m / 1.4043 kg·m², start 0, first move counter-clockwise,
    /// second azimuth π, 4 positions). SI: rad, s, rad/s, rad/s².
    #[staticmethod]
    #[pyo3(signature = (name, rate=None, dwell=None, accel=None, theta_start=None, sense=None,
                        second_azimuth=None, positions=None))]
    #[allow(clippy::too_many_arguments)]
    fn builtin(
        name: &str,
        rate: Option<f64>,
        dwell: Option<f64>,
        accel: Option<f64>,
        theta_start: Option<f64>,
        sense: Option<f64>,
        second_azimuth: Option<f64>,
        positions: Option<u32>,
    ) -> PyResult<Self> {
        let kind = SchemeKind::parse(name).map_err(to_py)?;
        let d = SchemeParams::paper();
        let p = SchemeParams {
            rate: rate.unwrap_or(d.rate),
            dwell: dwell.unwrap_or(d.dwell),
            accel: accel.unwrap_or(d.accel),
            theta_start: theta_start.unwrap_or(d.theta_start),
            sense: sense.unwrap_or(d.sense),
            second_azimuth: second_azimuth.unwrap_or(d.second_azimuth),
            positions: positions.unwrap_or(d.positions),
        };
        Ok(Self { inner: Scheme::builtin(kind, &p).map_err(to_py)? })
    }

    /// A custom schedule: `steps` is a list of ("move", angle_rad, rate_rad_s | None) and
    /// ("dwell", seconds); with `repeat` the steps repeat for ever and must close (net angle a
    /// multiple of 2π).
    #[staticmethod]
    fn custom(
        name: &str,
        theta_start: f64,
        steps: Vec<Bound<'_, PyAny>>,
        repeat: bool,
        rate: f64,
        accel: f64,
    ) -> PyResult<Self> {
        let steps = steps.iter().enumerate().map(|(i, s)| step_from_tuple(i, s)).collect::<PyResult<Vec<_>>>()?;
        let limits = MoveLimits::new(rate, accel).map_err(to_py)?;
        Ok(Self { inner: Scheme::custom(name, theta_start, &steps, repeat, limits).map_err(to_py)? })
    }

    /// Display name.
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// Built-in kind name ("improved", ...; "custom" for schedules).
    #[getter]
    fn kind(&self) -> &'static str {
        self.inner.kind.name()
    }

    /// Repetition period, s (None for static and two-position).
    #[getter]
    fn period(&self) -> Option<f64> {
        self.inner.period()
    }

    /// Duration of the one-off lead before the repeated cycle, s.
    #[getter]
    fn lead_duration(&self) -> f64 {
        self.inner.azimuth.lead_duration()
    }

    /// θ gained per period, rad (0 for reciprocating schemes).
    #[getter]
    fn advance_per_period(&self) -> f64 {
        self.inner.azimuth.advance_per_period()
    }

    /// Cruise rate, rad/s (None for static).
    #[getter]
    fn rate_limit(&self) -> Option<f64> {
        self.inner.limits.map(|l| l.rate)
    }

    /// Acceleration limit, rad/s² (None for static).
    #[getter]
    fn accel_limit(&self) -> Option<f64> {
        self.inner.limits.map(|l| l.accel)
    }

    /// Encoder angle θ(t), rad, for times t (s): a number or any array shape.
    fn theta<'py>(&self, py: Python<'py>, t: PyArrayLikeDyn<'py, f64, AllowTypeChange>) -> Bound<'py, PyArrayDyn<f64>> {
        map_times(py, t, |x| self.inner.theta(x))
    }

    /// θ̇(t), rad/s.
    fn rate<'py>(&self, py: Python<'py>, t: PyArrayLikeDyn<'py, f64, AllowTypeChange>) -> Bound<'py, PyArrayDyn<f64>> {
        map_times(py, t, |x| self.inner.rate(x))
    }

    /// θ̈(t), rad/s² (at a boundary, the earlier piece's value).
    fn accel<'py>(&self, py: Python<'py>, t: PyArrayLikeDyn<'py, f64, AllowTypeChange>) -> Bound<'py, PyArrayDyn<f64>> {
        map_times(py, t, |x| self.inner.accel(x))
    }

    /// Duration of one rest-to-rest move through `angle` rad, s (None for static).
    fn move_duration(&self, angle: f64) -> Option<f64> {
        self.inner.move_duration(angle)
    }

    /// The polynomial pieces overlapping [ta, tb] as rows [a, b, θ(a), θ̇(a), θ̈] (s, s, rad,
    /// rad/s, rad/s²): on each row θ is exactly quadratic in t.
    fn pieces<'py>(&self, py: Python<'py>, ta: f64, tb: f64) -> PyResult<Bound<'py, PyArray2<f64>>> {
        if !(ta.is_finite() && tb.is_finite() && tb >= ta && ta >= 0.0) {
            return Err(input_error("pieces: expected finite times 0 <= ta <= tb"));
        }
        let mut flat = Vec::new();
        self.inner.pieces_in(ta, tb, |p, a, b| flat.extend_from_slice(&[a, b, p.theta(a), p.rate(a), p.accel]));
        let n = flat.len() / 5;
        let arr = Array2::from_shape_vec((n, 5), flat).map_err(|e| input_error(e.to_string()))?;
        Ok(arr.into_pyarray(py))
    }

    fn __repr__(&self) -> String {
        match self.inner.period() {
            Some(p) => format!("Scheme({:?}, kind={:?}, period={p} s)", self.inner.name, self.inner.kind.name()),
            None => format!("Scheme({:?}, kind={:?}, aperiodic)", self.inner.name, self.inner.kind.name()),
        }
    }
}

/// The built-in schemes: (name, aliases, one-line description).
#[pyfunction]
fn list_schemes() -> Vec<(&'static str, Vec<&'static str>, &'static str)> {
    SchemeKind::BUILTIN.iter().map(|k| (k.name(), k.aliases().to_vec(), k.description())).collect()
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyScheme>()?;
    m.add_function(wrap_pyfunction!(list_schemes, m)?)?;
    Ok(())
}
