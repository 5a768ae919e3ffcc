//! `simulate`: exact truth plus the sensor model and the encoder's errors, and the
//! sensor-model dict the Python config produces (SI; keys exactly the core's `TriadErrors`
//! field names; the encoder dict's keys are the core's `EncoderErrors` field names).

use crate::dictargs::{
    check_keys, finite, invalid, non_negative, positive, scalar, sub_dict, triple, FINITE, NON_NEG, POS,
};
use crate::errors::{input_error, to_py};
use crate::schemes::PyScheme;
use numpy::ndarray::Array2;
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rotalign_core::attitude::{dcm_from_heading_pitch_roll, heading_pitch_roll_from_dcm};
use rotalign_core::earth::Site;
use rotalign_core::encoder::{apply_encoder, EncoderErrors};
use rotalign_core::sea::{generate_at_sea, kinematics, Harmonic, SeaState};
use rotalign_core::sensor::{apply, GaussMarkov, Misalignment, Ramp, SensorModel, TriadErrors, Warmup};
use rotalign_core::truth::{generate, imu_attitude_pn, Carrier, ImuLog, TruthConfig};

/// Largest log `simulate` builds in memory (10⁸ samples × 8 doubles ≈ 6.4 GB).
const MAX_SAMPLES: usize = 100_000_000;

const TRIAD_KEYS: [&str; 12] = [
    "bias",
    "drift_linear",
    "drift_quadratic",
    "ramp",
    "warmup",
    "markov",
    "random_walk",
    "white",
    "scale_factor",
    "asymmetry",
    "misalignment",
    "quantization",
];

fn triad_from_dict(d: &Bound<'_, PyDict>, path: &str) -> PyResult<TriadErrors> {
    check_keys(d, path, &TRIAD_KEYS)?;
    let ramp = match sub_dict(d, "ramp", path)? {
        None => None,
        Some(r) => {
            let p = format!("{path}.ramp");
            check_keys(&r, &p, &["delta", "duration"])?;
            Some(Ramp {
                delta: triple(&r, "delta", &p, finite, FINITE)?,
                duration: scalar(&r, "duration", &p, positive, POS, f64::NAN)?,
            })
        }
    };
    let warmup = match sub_dict(d, "warmup", path)? {
        None => None,
        Some(w) => {
            let p = format!("{path}.warmup");
            check_keys(&w, &p, &["delta", "tau"])?;
            Some(Warmup {
                delta: triple(&w, "delta", &p, finite, FINITE)?,
                tau: scalar(&w, "tau", &p, positive, POS, f64::NAN)?,
            })
        }
    };
    let markov = match sub_dict(d, "markov", path)? {
        None => None,
        Some(m) => {
            let p = format!("{path}.markov");
            check_keys(&m, &p, &["sigma", "tau"])?;
            Some(GaussMarkov {
                sigma: triple(&m, "sigma", &p, non_negative, NON_NEG)?,
                tau: scalar(&m, "tau", &p, positive, POS, f64::NAN)?,
            })
        }
    };
    let misalignment = match sub_dict(d, "misalignment", path)? {
        None => Misalignment::default(),
        Some(m) => {
            let p = format!("{path}.misalignment");
            let keys = ["xy", "xz", "yx", "yz", "zx", "zy"];
            check_keys(&m, &p, &keys)?;
            let g = |k: &str| scalar(&m, k, &p, finite, "a finite number", 0.0);
            Misalignment { xy: g("xy")?, xz: g("xz")?, yx: g("yx")?, yz: g("yz")?, zx: g("zx")?, zy: g("zy")? }
        }
    };
    Ok(TriadErrors {
        bias: triple(d, "bias", path, finite, FINITE)?,
        drift_linear: triple(d, "drift_linear", path, finite, FINITE)?,
        drift_quadratic: triple(d, "drift_quadratic", path, finite, FINITE)?,
        ramp,
        warmup,
        markov,
        random_walk: triple(d, "random_walk", path, non_negative, NON_NEG)?,
        white: triple(d, "white", path, non_negative, NON_NEG)?,
        scale_factor: triple(d, "scale_factor", path, finite, FINITE)?,
        asymmetry: triple(d, "asymmetry", path, finite, FINITE)?,
        misalignment,
        quantization: scalar(d, "quantization", path, non_negative, "a finite number >= 0", 0.0)?,
    })
}

/// The sensor model from `{"gyro": {...}, "accel": {...}}` (SI; either section may be absent,
/// meaning a perfect triad). Unknown keys are errors naming the key path.
pub(crate) fn sensor_model_from_dict(d: &Bound<'_, PyDict>) -> PyResult<SensorModel> {
    check_keys(d, "sensor", &["gyro", "accel"])?;
    let gyro = sub_dict(d, "gyro", "sensor")?.map(|g| triad_from_dict(&g, "sensor.gyro")).transpose()?;
    let accel = sub_dict(d, "accel", "sensor")?.map(|a| triad_from_dict(&a, "sensor.accel")).transpose()?;
    let model =
        SensorModel { gyro: gyro.unwrap_or_else(TriadErrors::ideal), accel: accel.unwrap_or_else(TriadErrors::ideal) };
    // The core's own limits (|scale factor| < 0.1 ...), named as `sensor.gyro.white[1]`.
    model.validate().map_err(|e| input_error(format!("sensor.{e}")))?;
    Ok(model)
}

/// The encoder's errors from `{"sign", "scale", "latency", "lsb", "offset"}` (SI: s, rad; any
/// key may be absent, meaning exact). Unknown keys are errors naming the key.
fn encoder_from_dict(d: &Bound<'_, PyDict>) -> PyResult<EncoderErrors> {
    let path = "encoder";
    check_keys(d, path, &["sign", "scale", "latency", "lsb", "offset"])?;
    let e = EncoderErrors::ideal();
    let enc = EncoderErrors {
        sign: scalar(d, "sign", path, |x| x == 1.0 || x == -1.0, "+1 or -1", e.sign)?,
        scale: scalar(d, "scale", path, positive, POS, e.scale)?,
        latency: scalar(d, "latency", path, finite, "a finite number", e.latency)?,
        lsb: scalar(d, "lsb", path, non_negative, "a finite number >= 0", e.lsb)?,
        offset: scalar(d, "offset", path, finite, "a finite number", e.offset)?,
    };
    enc.validate().map_err(to_py)?;
    Ok(enc)
}

/// The sea state from `{"pitch": [[a, T, φ], ...], ..., "heave": [...], "lever_arm": [x, y, z]}`
/// (SI: rad or m, s, rad; any key may be absent, meaning no motion). Unknown keys are errors.
pub(crate) fn sea_from_dict(d: &Bound<'_, PyDict>) -> PyResult<SeaState> {
    const KEYS: [&str; 7] = ["pitch", "roll", "yaw", "surge", "sway", "heave", "lever_arm"];
    check_keys(d, "sea", &KEYS)?;
    let waves = |key: &str| -> PyResult<Vec<Harmonic>> {
        match d.get_item(key)? {
            None => Ok(Vec::new()),
            Some(v) => {
                let rows: Vec<[f64; 3]> =
                    v.extract().map_err(|_| invalid(&format!("sea.{key}"), "a list of [amplitude, period, phase]"))?;
                Ok(rows.into_iter().map(|[a, t, p]| Harmonic { amplitude: a, period: t, phase: p }).collect())
            }
        }
    };
    let lever_arm = match d.get_item("lever_arm")? {
        None => [0.0; 3],
        Some(v) => v.extract().map_err(|_| invalid("sea.lever_arm", "three numbers, m"))?,
    };
    let sea = SeaState {
        pitch: waves("pitch")?,
        roll: waves("roll")?,
        yaw: waves("yaw")?,
        surge: waves("surge")?,
        sway: waves("sway")?,
        heave: waves("heave")?,
        lever_arm: lever_arm.into(),
    };
    sea.validate().map_err(to_py)?;
    Ok(sea)
}

/// Convert a core log into a dict of numpy arrays (t, dtheta, dv, theta); moves, no copy.
pub(crate) fn log_to_dict<'py>(py: Python<'py>, log: ImuLog) -> PyResult<Bound<'py, PyDict>> {
    let n = log.len();
    let out = PyDict::new(py);
    let to2 =
        |v: Vec<[f64; 3]>| Array2::from_shape_vec((n, 3), v.into_flattened()).map_err(|e| input_error(e.to_string()));
    out.set_item("t", log.t.into_pyarray(py))?;
    out.set_item("dtheta", to2(log.dtheta)?.into_pyarray(py))?;
    out.set_item("dv", to2(log.dv)?.into_pyarray(py))?;
    match log.theta {
        Some(th) => out.set_item("theta", th.into_pyarray(py))?,
        None => out.set_item("theta", py.None())?,
    }
    out.set_item("t_start", log.t_start)?;
    Ok(out)
}

/// A still carrier from the binding arguments (rad, m): site and attitude, each checked.
pub(crate) fn carrier_from_args(lat: f64, height: f64, heading: f64, pitch: f64, roll: f64) -> PyResult<Carrier> {
    for (name, v) in [("heading", heading), ("pitch", pitch), ("roll", roll)] {
        if !v.is_finite() {
            return Err(invalid(name, "a finite angle"));
        }
    }
    if pitch.abs() >= std::f64::consts::FRAC_PI_2 {
        return Err(invalid("pitch", "an angle strictly between -90 and 90 deg"));
    }
    let site = Site::new(lat, height).map_err(to_py)?;
    Ok(Carrier { site, c_bn: dcm_from_heading_pitch_roll(heading, pitch, roll) })
}

/// Simulate a still carrier with a turning IMU: exact increments plus the sensor model.
///
/// SI: lat, heading (clockwise from north), pitch, roll in rad; height m; rate_hz Hz;
/// duration s; lever_arm m (accelerometer triad from the axis point, IMU frame); encoder: the
/// encoder's errors (None = exact); axis_tilt: (α_x, α_y) rad, C_p^b = Rz(θ)·Rx(α_x)·Ry(α_y).
/// Returns a dict of numpy arrays t (n,), dtheta (n, 3), dv (n, 3), theta (n,) (as logged), the
/// float t_start, and the truth at the last sample: `imu_end` = (heading, pitch, roll) of the
/// IMU, rad, and `theta_end` = the true table angle, rad. With `sea` (see `sea_from_dict`) the
/// carrier sways about the given attitude; the truth then adds `carrier_end` = (heading, pitch,
/// roll) of the carrier at the last sample, rad, and `velocity_end` = the triad's velocity in n,
/// m/s (without `sea` these are the still attitude and the triad's circling velocity).
#[pyfunction]
#[pyo3(signature = (scheme, lat, height, heading, pitch, roll, rate_hz, duration, lever_arm, sensor, seed, encoder=None, axis_tilt=[0.0, 0.0], sea=None))]
#[allow(clippy::too_many_arguments)]
fn simulate<'py>(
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
    seed: u64,
    encoder: Option<&Bound<'py, PyDict>>,
    axis_tilt: [f64; 2],
    sea: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let sea = sea.map(sea_from_dict).transpose()?.unwrap_or_default();
    let carrier = carrier_from_args(lat, height, heading, pitch, roll)?;
    let model = sensor_model_from_dict(sensor)?;
    let enc = encoder.map(encoder_from_dict).transpose()?.unwrap_or_else(EncoderErrors::ideal);
    let cfg = TruthConfig::new(rate_hz, duration, lever_arm.into())
        .and_then(|c| c.with_axis_tilt(axis_tilt[0], axis_tilt[1]))
        .map_err(to_py)?;
    if cfg.samples() > MAX_SAMPLES {
        return Err(input_error(format!(
            "duration x imu rate: expected at most {MAX_SAMPLES} samples (about 7 GB in memory), got {}",
            cfg.samples()
        )));
    }
    let scheme = &scheme.get().inner;
    let log = py
        .detach(|| {
            // The closed-form still generator stays bit for bit when nothing moves.
            let mut log = if sea.is_still() {
                generate(scheme, &carrier, &cfg)
            } else {
                generate_at_sea(scheme, &carrier, &cfg, &sea)?
            };
            apply(&model, seed, &mut log)?;
            apply_encoder(&enc, scheme, &mut log).map(|()| log)
        })
        .map_err(to_py)?;
    let t_end = log.t.last().copied().unwrap_or(log.t_start);
    let end = kinematics(scheme, &carrier, &cfg, &sea, t_end);
    // The still closed form's own attitude when nothing moves (identical to round-off).
    let c_pn = if sea.is_still() { imu_attitude_pn(scheme, &carrier, &cfg, t_end) } else { end.c_pn };
    let (h, p, r) = heading_pitch_roll_from_dcm(&c_pn);
    let out = log_to_dict(py, log)?;
    out.set_item("imu_end", (h, p, r))?;
    out.set_item("carrier_end", heading_pitch_roll_from_dcm(&end.c_bn))?;
    out.set_item("velocity_end", (end.v_n.x, end.v_n.y, end.v_n.z))?;
    out.set_item("theta_end", scheme.theta(t_end))?;
    Ok(out)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    Ok(())
}
