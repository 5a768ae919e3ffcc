//! `align` and `montecarlo`: the alignment configuration dict (SI, keys exactly the core's
//! field names) in, results as dicts of numpy arrays out.

use crate::dictargs::{
    check_keys, invalid, non_negative, optional_scalar, positive, scalar, sub_dict, triple, NON_NEG, POS,
};
use crate::errors::{input_error, to_py};
use crate::io::log_from_arrays;
use crate::schemes::PyScheme;
use crate::sim::{carrier_from_args, sea_from_dict, sensor_model_from_dict};
use nalgebra::{Matrix3, Vector3};
use numpy::ndarray::{Array2, Array3};
use numpy::{IntoPyArray, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rotalign_core::align::coarse::{CoarseConfig, CoarseMethod};
use rotalign_core::align::sway::{Line, SwayModel};
use rotalign_core::align::{
    AlignConfig, AlignResult, AttitudeEstimate, EncoderAid, FineConfig, HeadingPrior, MonitorConfig, ProcessNoise,
    SpecPriors,
};
use rotalign_core::earth::Site;
use rotalign_core::kalman::Block;
use rotalign_core::montecarlo::{run_on_sea, Scenario, TurnOnSpread};
use rotalign_core::pipeline::align;
use rotalign_core::strapdown::Compensation;
use rotalign_core::truth::TruthConfig;
use std::sync::atomic::AtomicUsize;

const TOP_KEYS: [&str; 5] = ["lat", "height", "coarse", "fine", "initial_c_pn"];
const COARSE_KEYS: [&str; 7] =
    ["method", "duration", "gyro_white", "accel_white", "gyro_bias", "accel_bias", "gyro_misalignment"];
const FINE_KEYS: [&str; 22] = [
    "kf_dt",
    "compensation",
    "coriolis",
    "sigma_level",
    "sigma_heading",
    "sigma_velocity",
    "sigma_gyro_bias",
    "sigma_accel_bias",
    "sigma_gyro_scale_z",
    "sigma_gyro_asymmetry_z",
    "sigma_axis_misalignment",
    "sigma_lever_arm",
    "gyro_white",
    "accel_white",
    "gyro_bias_walk",
    "accel_bias_walk",
    "gyro_markov",
    "velocity_noise",
    "optional",
    "lever_arm",
    "encoder",
    "passes",
];
const FINE_EXTRA: [&str; 4] = ["history_every", "spec", "monitor", "sway"];

fn string(d: &Bound<'_, PyDict>, key: &str, path: &str, default: &str) -> PyResult<String> {
    match d.get_item(key)? {
        None => Ok(default.to_string()),
        Some(v) => v.extract().map_err(|_| invalid(&format!("{path}.{key}"), "a string")),
    }
}

fn required<'py>(d: &Bound<'py, PyDict>, key: &str, path: &str) -> PyResult<Bound<'py, PyDict>> {
    sub_dict(d, key, path)?.ok_or_else(|| invalid(&format!("{path}.{key}"), "a dict"))
}

fn coarse_from_dict(d: &Bound<'_, PyDict>) -> PyResult<CoarseConfig> {
    let p = "align.coarse";
    check_keys(d, p, &COARSE_KEYS)?;
    let method = CoarseMethod::parse(&string(d, "method", p, "inertial")?).map_err(to_py)?;
    let nn = |k: &str| scalar(d, k, p, non_negative, NON_NEG, 0.0);
    Ok(CoarseConfig {
        method,
        duration: scalar(d, "duration", p, positive, POS, 60.0)?,
        gyro_white: nn("gyro_white")?,
        accel_white: nn("accel_white")?,
        gyro_bias: nn("gyro_bias")?,
        accel_bias: nn("accel_bias")?,
        gyro_misalignment: nn("gyro_misalignment")?,
    })
}

fn fine_from_dict(d: &Bound<'_, PyDict>) -> PyResult<FineConfig> {
    let p = "align.fine";
    let allowed: Vec<&str> = FINE_KEYS.iter().chain(FINE_EXTRA.iter()).copied().collect();
    check_keys(d, p, &allowed)?;
    let nn = |k: &str| scalar(d, k, p, non_negative, NON_NEG, 0.0);
    let nn3 = |k: &str| triple(d, k, p, non_negative, NON_NEG);
    let compensation = {
        let name = string(d, "compensation", p, "auto")?;
        Compensation::parse(&name).ok_or_else(|| {
            invalid(&format!("{p}.compensation"), "auto, none, one-plus-previous, two-sample or turntable")
        })?
    };
    let coriolis = match d.get_item("coriolis")? {
        None => true,
        Some(v) => v.extract().map_err(|_| invalid(&format!("{p}.coriolis"), "true or false"))?,
    };
    let gyro_markov = match sub_dict(d, "gyro_markov", p)? {
        None => None,
        Some(m) => {
            let mp = format!("{p}.gyro_markov");
            check_keys(&m, &mp, &["sigma", "tau"])?;
            Some((triple(&m, "sigma", &mp, non_negative, NON_NEG)?, scalar(&m, "tau", &mp, positive, POS, f64::NAN)?))
        }
    };
    let optional = match d.get_item("optional")? {
        None => vec![],
        Some(v) => {
            let names: Vec<String> = v.extract().map_err(|_| invalid(&format!("{p}.optional"), "a list of names"))?;
            names.iter().map(|n| Block::parse_optional(n).map_err(to_py)).collect::<PyResult<Vec<_>>>()?
        }
    };
    let encoder = match sub_dict(d, "encoder", p)? {
        None => EncoderAid::Off,
        Some(e) => {
            let ep = format!("{p}.encoder");
            check_keys(&e, &ep, &["mode", "sigma"])?;
            let sigma = scalar(&e, "sigma", &ep, positive, POS, 2.0 * rotalign_core::units::ARCSEC)?;
            match string(&e, "mode", &ep, "off")?.as_str() {
                "off" => EncoderAid::Off,
                "heading" => EncoderAid::Heading { sigma },
                "attitude" => EncoderAid::Attitude { sigma },
                _ => return Err(invalid(&format!("{ep}.mode"), "off, heading or attitude")),
            }
        }
    };
    let passes = match d.get_item("passes")? {
        None => 1,
        Some(v) => v.extract::<usize>().map_err(|_| invalid(&format!("{p}.passes"), "an odd integer >= 1"))?,
    };
    // The sensor specification's further terms, in the simulator's own layout (SI).
    let spec = match sub_dict(d, "spec", p)? {
        None => SpecPriors::default(),
        Some(s) => {
            let model = sensor_model_from_dict(&s)?;
            SpecPriors::from_sensor(&model.gyro, &model.accel)
        }
    };
    let monitor = match sub_dict(d, "monitor", p)? {
        None => MonitorConfig::default(),
        Some(m) => {
            let mp = format!("{p}.monitor");
            check_keys(&m, &mp, &["window_s", "gate"])?;
            let def = MonitorConfig::default();
            MonitorConfig {
                window_s: scalar(&m, "window_s", &mp, positive, POS, def.window_s)?,
                gate: scalar(&m, "gate", &mp, positive, POS, def.gate)?,
            }
        }
    };
    let sway = sway_from_dict(d, p)?;
    Ok(FineConfig {
        kf_dt: scalar(d, "kf_dt", p, positive, POS, 0.1)?,
        compensation,
        coriolis,
        sigma_level: nn("sigma_level")?,
        // None (or absent) = from the coarse stage (`heading_prior`); the value is then unused.
        sigma_heading: if heading_from_coarse(d)? { 0.0 } else { nn("sigma_heading")? },
        sigma_velocity: nn("sigma_velocity")?,
        sigma_gyro_bias: nn3("sigma_gyro_bias")?,
        sigma_accel_bias: nn3("sigma_accel_bias")?,
        sigma_gyro_scale_z: nn("sigma_gyro_scale_z")?,
        sigma_gyro_asymmetry_z: nn("sigma_gyro_asymmetry_z")?,
        sigma_axis_misalignment: nn("sigma_axis_misalignment")?,
        sigma_lever_arm: nn("sigma_lever_arm")?,
        noise: ProcessNoise {
            gyro_white: nn3("gyro_white")?,
            accel_white: nn3("accel_white")?,
            gyro_bias_walk: nn3("gyro_bias_walk")?,
            accel_bias_walk: nn3("accel_bias_walk")?,
            gyro_markov,
        },
        // Absent or None: from the log (the core resolves it).
        velocity_noise: optional_scalar(d, "velocity_noise", p, positive, POS)?,
        optional,
        lever_arm: triple(d, "lever_arm", p, crate::dictargs::finite, crate::dictargs::FINITE)?.into(),
        encoder,
        passes,
        history_every: nn("history_every")?,
        spec,
        monitor,
        attitude_prior: None,
        log_angle_noise: 0.0,
        sway,
    })
}

/// The swaying-base model, `{"lever_sigma": m, "lines": [[sigma_v m/s, period s] x 3] or None}`
/// (absent or None: a still base).
fn sway_from_dict(d: &Bound<'_, PyDict>, p: &str) -> PyResult<Option<SwayModel>> {
    let Some(s) = sub_dict(d, "sway", p)? else { return Ok(None) };
    let sp = format!("{p}.sway");
    check_keys(&s, &sp, &["lever_sigma", "lines", "yaw"])?;
    let def = SwayModel::default();
    let lever_sigma = scalar(&s, "lever_sigma", &sp, positive, POS, def.lever_sigma)?;
    let lines = match s.get_item("lines")? {
        None => None,
        Some(v) if v.is_none() => None,
        Some(v) => {
            let rows: [[f64; 2]; 3] =
                v.extract().map_err(|_| invalid(&format!("{sp}.lines"), "three [sigma_v, period] pairs"))?;
            if !rows.iter().flatten().all(|x| x.is_finite() && *x > 0.0) {
                return Err(invalid(&format!("{sp}.lines"), "positive sigma_v (m/s) and period (s)"));
            }
            Some(rows.map(|[sigma_v, period]| Line { sigma_v, period, damping: rotalign_core::align::sway::DAMPING }))
        }
    };
    // The carrier's yaw line [sigma of the yaw angle (rad), period (s)], e.g. the detector's.
    let yaw = match s.get_item("yaw")? {
        None => None,
        Some(v) if v.is_none() => None,
        Some(v) => {
            let v: Vec<f64> =
                v.extract().map_err(|_| invalid(&format!("{sp}.yaw"), "[sigma rad, period s(, damping)]"))?;
            let (sigma, period) = (v.first().copied().unwrap_or(f64::NAN), v.get(1).copied().unwrap_or(f64::NAN));
            let damping = v.get(2).copied().unwrap_or(rotalign_core::align::sway::YAW_DAMPING);
            let ok = |x: f64| x.is_finite() && x > 0.0;
            if !(v.len() <= 3 && ok(sigma) && ok(period) && ok(damping) && damping < 1.0) {
                return Err(invalid(&format!("{sp}.yaw"), "a positive sigma (rad), period (s) and damping below 1"));
            }
            Some(Line { sigma_v: sigma * std::f64::consts::TAU / period, period, damping })
        }
    };
    Ok(Some(SwayModel { lever_sigma, lines, yaw }))
}

/// True when the fine dict leaves the heading prior to the coarse stage (`sigma_heading`
/// absent or None).
fn heading_from_coarse(d: &Bound<'_, PyDict>) -> PyResult<bool> {
    Ok(d.get_item("sigma_heading")?.is_none_or(|v| v.is_none()))
}

/// The whole alignment configuration from `{"lat", "height", "coarse": {...}, "fine": {...},
/// "initial_c_pn": 3×3 or None}` (SI).
pub(crate) fn align_config_from_dict(d: &Bound<'_, PyDict>) -> PyResult<AlignConfig> {
    check_keys(d, "align", &TOP_KEYS)?;
    let lat = scalar(d, "lat", "align", crate::dictargs::finite, "a finite latitude in rad", f64::NAN)?;
    let height = scalar(d, "height", "align", crate::dictargs::finite, "a finite height in m", 0.0)?;
    let site = Site::new(lat, height).map_err(to_py)?;
    let initial_c_pn = match d.get_item("initial_c_pn")? {
        None => None,
        Some(v) if v.is_none() => None,
        Some(v) => {
            let rows: [[f64; 3]; 3] = v.extract().map_err(|_| invalid("align.initial_c_pn", "a 3x3 matrix"))?;
            Some(Matrix3::from_fn(|i, j| rows[i][j]))
        }
    };
    let fine = required(d, "fine", "align")?;
    let heading_prior = if heading_from_coarse(&fine)? { HeadingPrior::FromCoarse } else { HeadingPrior::Given };
    Ok(AlignConfig {
        site,
        coarse: coarse_from_dict(&required(d, "coarse", "align")?)?,
        fine: fine_from_dict(&fine)?,
        initial_c_pn,
        heading_prior,
    })
}

fn attitude_dict<'py>(py: Python<'py>, a: &AttitudeEstimate) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("heading", a.heading)?;
    d.set_item("pitch", a.pitch)?;
    d.set_item("roll", a.roll)?;
    d.set_item("sigma", a.sigma.to_vec())?;
    let rows: Vec<Vec<f64>> = (0..3).map(|i| (0..3).map(|j| a.c_n[(i, j)]).collect()).collect();
    d.set_item("c_n", rows)?;
    Ok(d)
}

fn rows3(v: Vec<[f64; 3]>) -> PyResult<Array2<f64>> {
    let n = v.len();
    Array2::from_shape_vec((n, 3), v.into_flattened()).map_err(|e| input_error(e.to_string()))
}

fn result_dict<'py>(py: Python<'py>, r: AlignResult) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("imu", attitude_dict(py, &r.imu)?)?;
    match &r.carrier {
        Some(c) => d.set_item("carrier", attitude_dict(py, c)?)?,
        None => d.set_item("carrier", py.None())?,
    }
    let cov: Vec<Vec<f64>> = (0..3).map(|i| (0..3).map(|j| r.phi_covariance[(i, j)]).collect()).collect();
    d.set_item("phi_covariance", cov)?;
    let est = PyList::empty(py);
    for e in &r.estimates {
        let ed = PyDict::new(py);
        ed.set_item("name", e.name)?;
        ed.set_item("value", e.value.clone())?;
        ed.set_item("sigma", e.sigma.clone())?;
        est.append(ed)?;
    }
    d.set_item("estimates", est)?;
    let c = PyDict::new(py);
    c.set_item("method", format!("{:?}", r.coarse.method).to_lowercase())?;
    c.set_item("duration", r.coarse.duration)?;
    c.set_item("sigma_level", r.coarse.sigma_level)?;
    c.set_item("sigma_heading", r.coarse.sigma_heading)?;
    c.set_item("modulation_residual", r.coarse.modulation_residual)?;
    let rows: Vec<Vec<f64>> = (0..3).map(|i| (0..3).map(|j| r.coarse.c_pn_start[(i, j)]).collect()).collect();
    c.set_item("c_pn_start", rows)?;
    d.set_item("coarse", c)?;
    let h = PyDict::new(py);
    h.set_item("t", r.history.t.into_pyarray(py))?;
    h.set_item("attitude", rows3(r.history.attitude)?.into_pyarray(py))?;
    h.set_item("sigma", rows3(r.history.sigma)?.into_pyarray(py))?;
    h.set_item("phi_sigma", rows3(r.history.phi_sigma)?.into_pyarray(py))?;
    h.set_item("innovation_velocity", rows3(r.history.innovation_velocity)?.into_pyarray(py))?;
    h.set_item("innovation_encoder", r.history.innovation_encoder.into_pyarray(py))?;
    h.set_item("innovation_velocity_sigma", rows3(r.history.innovation_velocity_sigma)?.into_pyarray(py))?;
    h.set_item("innovation_encoder_sigma", r.history.innovation_encoder_sigma.into_pyarray(py))?;
    d.set_item("history", h)?;
    d.set_item("t_end", r.t_end)?;
    d.set_item("theta_end", r.theta_end)?;
    d.set_item("steps", r.steps)?;
    let findings = PyList::empty(py);
    for f in &r.findings {
        let fd = PyDict::new(py);
        fd.set_item("code", f.code)?;
        let values = PyDict::new(py);
        for (name, v) in &f.values {
            values.set_item(*name, *v)?;
        }
        fd.set_item("values", values)?;
        fd.set_item("intervals", f.intervals.iter().map(|&(a, b)| vec![a, b]).collect::<Vec<_>>())?;
        findings.append(fd)?;
    }
    d.set_item("findings", findings)?;
    let diag = PyDict::new(py);
    for (name, v) in &r.diagnostics {
        diag.set_item(*name, *v)?;
    }
    d.set_item("diagnostics", diag)?;
    d.set_item("considered", r.considered.clone())?;
    Ok(d)
}

/// Align a log given as arrays (SI): t (n,), dtheta (n, 3), dv (n, 3), theta (n,) or None,
/// t_start (start of the first interval, s), and the configuration dict.
#[pyfunction]
#[pyo3(signature = (t, dtheta, dv, theta, t_start, config))]
fn align_arrays<'py>(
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
    let r = py.detach(|| align(&log, &cfg)).map_err(to_py)?;
    result_dict(py, r)
}

/// The log's own noise terms (SI, `rotalign_core::noise`): {"gyro_white", "gyro_angle",
/// "accel_white", "accel_velocity", "gyro_scatter", "accel_scatter", "gyro_misfit", "accel_misfit"} each
/// [value, 1σ], and "gyro_white_fits" [1 or 0, 0] ([`rotalign_core::noise::MISFIT_GATE`]); None
/// for a log too short to tell.
#[pyfunction]
#[pyo3(signature = (t, dtheta, dv, t_start))]
fn estimate_noise<'py>(
    py: Python<'py>,
    t: PyReadonlyArray1<'py, f64>,
    dtheta: PyReadonlyArray2<'py, f64>,
    dv: PyReadonlyArray2<'py, f64>,
    t_start: f64,
) -> PyResult<Option<Bound<'py, PyDict>>> {
    let log = log_from_arrays(&t, &dtheta, &dv, None, t_start)?;
    let Some(e) = py.detach(|| rotalign_core::noise::estimate(&log)) else { return Ok(None) };
    let d = PyDict::new(py);
    for (name, term) in [
        ("gyro_white", e.gyro_white),
        ("gyro_angle", e.gyro_angle),
        ("accel_white", e.accel_white),
        ("accel_velocity", e.accel_velocity),
        ("gyro_scatter", e.gyro_scatter),
        ("accel_scatter", e.accel_scatter),
        ("gyro_misfit", e.gyro_misfit),
        ("accel_misfit", e.accel_misfit),
    ] {
        d.set_item(name, vec![term.value, term.sigma])?;
    }
    // Whether the gyro misfit is within the core's gate (white plus round-off: the slope is an
    // ARW), as [1 or 0, 0] like the terms, so that the gate has one definition.
    d.set_item("gyro_white_fits", vec![f64::from(u8::from(e.gyro_white_fits())), 0.0])?;
    Ok(Some(d))
}

/// Runs `first .. first + count` of a Monte Carlo study (SI arguments as `simulate`; `turn_on`
/// = {"gyro_bias": [3], "accel_bias": [3]} run-to-run 1σ). Returns arrays over the runs.
/// `threads` runs the batch on its own pool of that many threads (a Dask worker's share of the
/// cores); None uses the global pool (all cores).
#[pyfunction]
#[pyo3(signature = (scheme, lat, height, heading, pitch, roll, rate_hz, duration, lever_arm, sensor, turn_on, config, seed, first, count, threads=None, sea=None, random_sea_phases=false))]
#[allow(clippy::too_many_arguments)]
fn montecarlo<'py>(
    py: Python<'py>,
    scheme: &Bound<'py, PyScheme>,
    lat: f64,
    height: f64,
    heading: f64,
    pitch: f64,
    roll: f64,
    rate_hz: f64,
    duration: f64,
    lever_arm: [f64; 3],
    sensor: &Bound<'py, PyDict>,
    turn_on: &Bound<'py, PyDict>,
    config: &Bound<'py, PyDict>,
    seed: u64,
    first: usize,
    count: usize,
    threads: Option<usize>,
    sea: Option<&Bound<'py, PyDict>>,
    random_sea_phases: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let model = sensor_model_from_dict(sensor)?;
    let sea = sea.map(sea_from_dict).transpose()?.unwrap_or_default();
    check_keys(turn_on, "turn_on", &["gyro_bias", "accel_bias"])?;
    let spread = TurnOnSpread {
        gyro_bias: triple(turn_on, "gyro_bias", "turn_on", non_negative, NON_NEG)?,
        accel_bias: triple(turn_on, "accel_bias", "turn_on", non_negative, NON_NEG)?,
    };
    let carrier = carrier_from_args(lat, height, heading, pitch, roll)?;
    let mut cfg = align_config_from_dict(config)?;
    cfg.site = carrier.site;
    let truth = TruthConfig::new(rate_hz, duration, Vector3::from(lever_arm)).map_err(to_py)?;
    let sc = Scenario {
        scheme: scheme.get().inner.clone(),
        carrier,
        sea,
        truth,
        sensor: model,
        turn_on: spread,
        align: cfg,
        seed,
    };
    let done = AtomicUsize::new(0);
    let r = match threads {
        None => py.detach(|| run_on_sea(&sc, first, count, &done, random_sea_phases)),
        Some(0) => return Err(invalid("threads", "an integer >= 1")),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| input_error(format!("threads: cannot start {n} threads: {e}")))?;
            py.detach(|| pool.install(|| run_on_sea(&sc, first, count, &done, random_sea_phases)))
        }
    }
    .map_err(to_py)?;
    let d = PyDict::new(py);
    let m = r.history_t.len();
    let per_run = |f: &dyn Fn(&rotalign_core::montecarlo::RunOutcome) -> [f64; 3]| -> PyResult<Array2<f64>> {
        rows3(r.runs.iter().map(f).collect())
    };
    d.set_item("history_t", r.history_t.clone().into_pyarray(py))?;
    d.set_item("index", r.runs.iter().map(|o| o.index as u64).collect::<Vec<_>>().into_pyarray(py))?;
    d.set_item("seed", r.runs.iter().map(|o| o.seed).collect::<Vec<_>>().into_pyarray(py))?;
    d.set_item("imu_error", per_run(&|o| o.imu_error)?.into_pyarray(py))?;
    d.set_item("imu_sigma", per_run(&|o| o.imu_sigma)?.into_pyarray(py))?;
    d.set_item("coarse_error", per_run(&|o| o.coarse_error)?.into_pyarray(py))?;
    d.set_item("coarse_sigma", per_run(&|o| [o.coarse_sigma[0], o.coarse_sigma[1], f64::NAN])?.into_pyarray(py))?;
    d.set_item("gyro_bias", per_run(&|o| o.gyro_bias)?.into_pyarray(py))?;
    d.set_item("accel_bias", per_run(&|o| o.accel_bias)?.into_pyarray(py))?;
    if r.runs.iter().all(|o| o.carrier_error.is_some()) {
        d.set_item("carrier_error", per_run(&|o| o.carrier_error.unwrap_or([f64::NAN; 3]))?.into_pyarray(py))?;
    } else {
        d.set_item("carrier_error", py.None())?;
    }
    let hist = |get: &dyn Fn(&rotalign_core::montecarlo::RunOutcome) -> &Vec<[f64; 3]>| -> PyResult<Array3<f64>> {
        let mut flat = Vec::with_capacity(r.runs.len() * m * 3);
        for o in &r.runs {
            let h = get(o);
            if h.len() != m {
                return Err(input_error("montecarlo: runs with different history lengths"));
            }
            flat.extend(h.iter().flatten());
        }
        Array3::from_shape_vec((r.runs.len(), m, 3), flat).map_err(|e| input_error(e.to_string()))
    };
    d.set_item("history_error", hist(&|o| &o.history_error)?.into_pyarray(py))?;
    d.set_item("history_sigma", hist(&|o| &o.history_sigma)?.into_pyarray(py))?;
    Ok(d)
}

/// The seed of Monte Carlo run `index` of a study with base seed `base` (what `montecarlo`
/// reports per run; a sweep records it for a run that failed before reporting).
#[pyfunction]
fn run_seed(base: u64, index: u64) -> u64 {
    rotalign_core::montecarlo::run_seed(base, index)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(align_arrays, m)?)?;
    m.add_function(wrap_pyfunction!(estimate_noise, m)?)?;
    m.add_function(wrap_pyfunction!(montecarlo, m)?)?;
    m.add_function(wrap_pyfunction!(run_seed, m)?)?;
    Ok(())
}
