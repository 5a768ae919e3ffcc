//! Trustworthy fine alignment: honest σ from the considered specification terms, no aliasing
//! of the optional states on tilted carriers, the two-sample path's pairing, the turntable
//! attitude algorithm at low IMU rates, and the innovation monitors.

mod common;
use common::*;
use nalgebra::Vector3;
use rotalign_core::align::{AlignConfig, AlignResult, EncoderAid, SpecPriors};
use rotalign_core::attitude::{dcm_from_heading_pitch_roll, phi_from_dcms};
use rotalign_core::kalman::{Block, Kalman, StateLayout};
use rotalign_core::pipeline::align;
use rotalign_core::scheme::SchemeKind;
use rotalign_core::sensor::{apply, Misalignment, SensorModel};
use rotalign_core::strapdown::{Compensation, Strapdown};
use rotalign_core::truth::{generate, true_attitude_pn, Carrier, ImuLog, TruthConfig};
use rotalign_core::units::*;

/// The paper's gyro set in the code's axes (scale [20, 10, 15] ppm, asymmetry [10, 5, 7] ppm,
/// all six misalignments 10"), biases 0.02 °/h and 50 µg, ARW 0.001 °/√h, VRW 10 µg/√Hz.
fn paper_sensor() -> SensorModel {
    let mut m = SensorModel::ideal();
    m.gyro.bias = [0.02 * DEG_PER_HOUR; 3];
    m.gyro.white = [0.001 * DEG_PER_SQRT_HOUR; 3];
    m.gyro.scale_factor = [20e-6, 10e-6, 15e-6];
    m.gyro.asymmetry = [10e-6, 5e-6, 7e-6];
    let a = 10.0 * ARCSEC;
    m.gyro.misalignment = Misalignment { xy: a, xz: a, yx: a, yz: a, zx: a, zy: a };
    m.accel.bias = [50.0 * MICRO_G; 3];
    m.accel.white = [10.0 * MICRO_G_PER_SQRT_HZ; 3];
    m
}

fn tilted(lat_deg: f64, heading: f64, pitch: f64, roll: f64) -> Carrier {
    let mut c = carrier(lat_deg, 0.0);
    c.c_bn = dcm_from_heading_pitch_roll(heading * DEG, pitch * DEG, roll * DEG);
    c
}

/// Heading, pitch, roll errors of the carrier (encoder) or the IMU, in units of the filter's σ.
fn z_scores(res: &AlignResult, s: &rotalign_core::scheme::Scheme, car: &Carrier, t: f64) -> [f64; 3] {
    let (est, truth) = match &res.carrier {
        Some(c) => (c, car.c_bn),
        None => (&res.imu, true_attitude_pn(s, car, t)),
    };
    let (h, p, r) = rotalign_core::attitude::heading_pitch_roll_from_dcm(&truth);
    let dh = rotalign_core::attitude::wrap_pi(est.heading - h);
    [dh / est.sigma[0], (est.pitch - p) / est.sigma[1], (est.roll - r) / est.sigma[2]]
}

fn paper_config(sensor: &SensorModel) -> AlignConfig {
    let mut cfg = theory_align(39.9);
    cfg.fine.spec = SpecPriors::from_sensor(&sensor.gyro, &sensor.accel);
    cfg
}

#[test]
fn consider_covariance_matches_the_closed_form() {
    // a estimated (prior pa), c considered (prior pc), z = a + c + v (noise r). The gain is the
    // one of the filter that ignores c, k = pa/(pa + r); the true error after the update is
    // (1 − k)ã − k c − k v, so var = (1 − k)² pa + k² (pc + r), cov with c = −k pc, var(c) = pc.
    let layout = StateLayout::with_considered(&[Block::GyroScaleZ], &[Block::GyroAsymmetryZ]).unwrap();
    let (pa, pc, r): (f64, f64, f64) = (4.0, 9.0, 1.0);
    let mut kf = Kalman::new(layout, &[pa.sqrt(), pc.sqrt()]).unwrap();
    let inn = kf.update_scalar(&[(0, 1.0), (1, 1.0)], 2.0, r).unwrap();
    let k = pa / (pa + r);
    assert!((kf.x[0] - k * 2.0).abs() < 1e-14 && kf.x[1] == 0.0);
    assert!((kf.p.get(0, 0) - ((1.0 - k).powi(2) * pa + k * k * (pc + r))).abs() < 1e-12);
    assert!((kf.p.get(0, 1) + k * pc).abs() < 1e-12);
    assert!((kf.p.get(1, 1) - pc).abs() < 1e-12);
    // The innovation variance reported is the true one (c included): pa + pc + r.
    assert!((inn.variance - (pa + pc + r)).abs() < 1e-12);
}

#[test]
fn optional_states_alone_and_together_stay_honest_on_tilted_carriers() {
    // The paper's sensor on tilted carriers, encoder heading and attitude modes, each optional
    // state alone and all together. Before the fix the axis-misalignment states absorbed the
    // rotation-axis scale factor through the tilt (a 15 ppm δK_z looks like a misalignment of
    // δK_z/sin β ≈ 350" at β = 0.5°): pitch +132" with σ 3.6". Every attitude error must now
    // be inside 4σ (|z| > 4 has probability 6e-5 per component for an honest σ: 3 components ×
    // 2 carriers × 2 modes × 6 state sets = 72 checks, a family-wise false-fail chance < 0.5 %).
    let sensor = paper_sensor();
    let s = scheme(SchemeKind::Improved);
    let sets: Vec<Vec<Block>> = vec![
        vec![],
        vec![Block::GyroScaleZ],
        vec![Block::GyroAsymmetryZ],
        vec![Block::GyroAxisMisalignment],
        vec![Block::LeverArm],
        vec![Block::GyroScaleZ, Block::GyroAsymmetryZ, Block::GyroAxisMisalignment, Block::LeverArm],
    ];
    for (i, car) in [tilted(39.9, 30.0, 0.5, -0.3), tilted(-35.0, 200.0, -1.0, 0.7)].iter().enumerate() {
        let mut log = generate(&s, car, &TruthConfig::new(100.0, 480.0, Vector3::zeros()).unwrap());
        apply(&sensor, 11 + i as u64, &mut log).unwrap();
        for encoder in [EncoderAid::Heading { sigma: 2.0 * ARCSEC }, EncoderAid::Attitude { sigma: 2.0 * ARCSEC }] {
            for set in &sets {
                let mut cfg = paper_config(&sensor);
                cfg.site = car.site;
                cfg.coarse.duration = 60.0;
                cfg.fine.encoder = encoder;
                cfg.fine.optional = set.clone();
                let res = align(&log, &cfg).unwrap();
                let z = z_scores(&res, &s, car, 480.0);
                assert!(z.iter().all(|x| x.abs() < 4.0), "carrier {i} {encoder:?} {set:?}: z = {z:.2?}");
                if set.contains(&Block::GyroAxisMisalignment) {
                    let m = res.estimates.iter().find(|e| e.name == "gyro_axis_misalignment").unwrap();
                    for j in 0..2 {
                        let zm = (m.value[j] - 10.0 * ARCSEC) / m.sigma[j];
                        assert!(zm.abs() < 4.0, "carrier {i} {encoder:?} {set:?}: M[{j}] z = {zm:.2}");
                    }
                }
            }
        }
    }
}

#[test]
fn level_sigma_covers_the_misalignment() {
    // theory: an unestimated M_xz = M_yz = 10" leaves a level error ≈ 10" that the plain
    // filter reports with σ 0.38". Considered, it enters σ: the level σ must be ≥ 8" and the
    // error within 3σ.
    let sensor = paper_sensor();
    let s = scheme(SchemeKind::Improved);
    let car = carrier(39.9, 0.0);
    let mut log = truth(&s, &car, 480.0, 100.0);
    apply(&sensor, 5, &mut log).unwrap();
    let mut cfg = paper_config(&sensor);
    cfg.fine.encoder = EncoderAid::Off;
    let res = align(&log, &cfg).unwrap();
    let z = z_scores(&res, &s, &car, 480.0);
    assert!(res.imu.sigma[1] > 8.0 * ARCSEC && res.imu.sigma[2] > 8.0 * ARCSEC, "{:?}", res.imu.sigma);
    assert!(z.iter().all(|x| x.abs() < 3.0), "z = {z:.2?}");
}

fn heading_error_arcsec(res: &AlignResult, car: &Carrier) -> f64 {
    let c = res.carrier.as_ref().unwrap();
    let (h, _, _) = rotalign_core::attitude::heading_pitch_roll_from_dcm(&car.c_bn);
    rotalign_core::attitude::wrap_pi(c.heading - h) / ARCSEC
}

#[test]
fn two_sample_path_pairs_the_encoder_reference_and_handles_odd_counts() {
    // Exact increments (no sensor error): the carrier heading must come out within 5" (the
    // filter starts from the coarse answer and ends within a few arcsec on ideal data; the
    // bugs were one sample's rotation, 18 °/s × 10 ms = 648", from pairing θ(t_1) with the
    // attitude at t_start, and from stopping one sample short on an odd count).
    let s = scheme(SchemeKind::Improved);
    let car = carrier(39.9, 30.0);
    for duration in [480.0, 480.01] {
        let log = truth(&s, &car, duration, 100.0);
        for comp in [Compensation::TwoSample, Compensation::OnePlusPrevious] {
            let mut cfg = theory_align(39.9);
            cfg.fine.compensation = comp;
            cfg.fine.encoder = EncoderAid::Heading { sigma: 2.0 * ARCSEC };
            let res = align(&log, &cfg).unwrap();
            let err = heading_error_arcsec(&res, &car);
            assert!(err.abs() < 5.0, "{duration} s {comp:?}: carrier heading error {err:.1}\"");
        }
    }
}

/// Attitude drift (arcsec, rotation-vector norm) of a strapdown run over exact increments.
fn strapdown_drift(log: &ImuLog, s: &rotalign_core::scheme::Scheme, car: &Carrier, comp: Compensation) -> f64 {
    let c0 = true_attitude_pn(s, car, log.t_start);
    let mut sd = Strapdown::new(&c0, Vector3::zeros(), &car.site, comp, 1.0);
    for k in 0..log.len() {
        sd.update(&Vector3::from(log.dtheta[k]), &Vector3::from(log.dv[k]), log.dt(k));
    }
    let t_end = *log.t.last().unwrap();
    phi_from_dcms(&sd.c_pn(), &true_attitude_pn(s, car, t_end)).norm() / ARCSEC
}

#[test]
fn turntable_algorithm_is_exact_for_fast_rotation_at_low_rates() {
    // 10 Hz, continuous 100 °/s (0.175 rad per sample), tilted carrier, 480 s of exact
    // increments. The polynomial coning/sculling corrections leave a residual of the Earth
    // rate and gravity seen by the turning x/y sensors that the filter turns into a heading
    // error of ≈ 45" (0.85σ), far above the 0.1σ ≈ 5" allowed; the turntable algorithm is exact
    // for this motion up to the linear-θ assumption inside a sample (exactly linear here), so
    // its attitude drift must stay below 0.1" and the heading within 0.1σ.
    let mut p = rotalign_core::scheme::SchemeParams::paper();
    p.rate = 100.0 * DEG;
    let s = rotalign_core::scheme::Scheme::builtin(SchemeKind::Continuous, &p).unwrap();
    let car = tilted(39.9, 30.0, 0.5, -0.3);
    let log = truth(&s, &car, 480.0, 10.0);
    let exact = strapdown_drift(&log, &s, &car, Compensation::Turntable);
    assert!(exact < 0.1, "turntable algorithm drift {exact:.4}\"");
    let heading_z = |comp: Compensation| {
        let mut cfg = AlignConfig { site: car.site, ..theory_align(39.9) };
        cfg.fine.compensation = comp;
        cfg.fine.encoder = EncoderAid::Heading { sigma: 2.0 * ARCSEC };
        let res = align(&log, &cfg).unwrap();
        heading_error_arcsec(&res, &car) / (res.carrier.as_ref().unwrap().sigma[0] / ARCSEC)
    };
    let poly = heading_z(Compensation::OnePlusPrevious);
    assert!(poly.abs() > 0.3, "the polynomial algorithm should show the residual: z = {poly:.3}");
    // Auto picks the turntable algorithm (0.175 rad per sample > 0.02).
    let auto = heading_z(Compensation::Auto);
    assert!(auto.abs() < 0.1, "heading error {auto:.3} σ");
    // At 100 Hz the same rotation keeps the classic algorithm (0.0175 rad per sample < 0.02).
    assert_eq!(Compensation::Auto.for_log(0.0175), Compensation::OnePlusPrevious);
}

fn codes(res: &AlignResult) -> Vec<&'static str> {
    res.findings.iter().map(|f| f.code).collect()
}

#[test]
fn clean_logs_raise_no_finding_and_faults_do() {
    // A clean log of the paper's sensor tuned by its own specification: the innovation
    // monitors' family-wise false-alarm probability is 1e-3, so no finding.
    let sensor = paper_sensor();
    let s = scheme(SchemeKind::Improved);
    let car = carrier(39.9, 30.0);
    let base = {
        let mut log = truth(&s, &car, 480.0, 100.0);
        apply(&sensor, 21, &mut log).unwrap();
        log
    };
    let mut cfg = paper_config(&sensor);
    cfg.fine.encoder = EncoderAid::Heading { sigma: 2.0 * ARCSEC };
    let clean = align(&base, &cfg).unwrap();
    assert!(clean.findings.is_empty(), "{:?}", clean.findings);

    // A 2 s translational shake of the base at 2 Hz from t = 200 s: specific force
    // A sin(2π·2t), velocity amplitude A/(4π) = 10 mm/s (ten times σ_v), zero at both ends.
    // The zero-velocity updates there are down-weighted and reported as one burst; the
    // heading stays within 4σ.
    let mut shaken = base.clone();
    let amp = 0.010 * 4.0 * std::f64::consts::PI;
    for k in 0..shaken.len() {
        let (t1, h) = (shaken.t[k], shaken.dt(k));
        let t0 = t1 - h;
        if t0 >= 200.0 && t1 <= 202.0 {
            let w = 4.0 * std::f64::consts::PI;
            let dvx = amp * ((w * (t0 - 200.0)).cos() - (w * (t1 - 200.0)).cos()) / w;
            shaken.dv[k][0] += dvx;
        }
    }
    let res = align(&shaken, &cfg).unwrap();
    let burst = res.findings.iter().find(|f| f.code == "disturbance");
    let burst = burst.unwrap_or_else(|| panic!("no disturbance finding: {:?}", res.findings));
    assert_eq!(burst.intervals.len(), 1, "{:?}", burst.intervals);
    let (a, b) = burst.intervals[0];
    assert!(a >= 199.0 && b <= 204.0, "burst at [{a}, {b}]");
    let z = heading_error_arcsec(&res, &car) / (res.carrier.as_ref().unwrap().sigma[0] / ARCSEC);
    assert!(z.abs() < 4.0, "heading z {z:.2}");

    // An encoder whose scale is 1.001: θ grows 0.1 % too fast, 648" per 180° move, far beyond
    // the 2" encoder σ: it must be flagged, by the encoder monitor or, first, by the data
    // check that names the cause (`checks.rs`; the monitor's finding is then left out, so the
    // user gets one cause).
    let mut scaled = base.clone();
    if let Some(th) = scaled.theta.as_mut() {
        th.iter_mut().for_each(|x| *x *= 1.001);
    }
    let res = align(&scaled, &cfg).unwrap();
    assert!(codes(&res).iter().any(|c| ["innovation_encoder", "encoder_scale"].contains(c)), "{:?}", res.findings);
    // The same for an encoder one sample late (θ(t − 10 ms): 648" while turning).
    let mut late = base.clone();
    if let Some(th) = late.theta.as_mut() {
        let first = th[0];
        th.rotate_right(1);
        th[0] = first;
    }
    let res = align(&late, &cfg).unwrap();
    assert!(codes(&res).iter().any(|c| ["innovation_encoder", "encoder_latency"].contains(c)), "{:?}", res.findings);
}

#[test]
fn quantisation_enters_the_heading_sigma() {
    // docs/theory.md §6: an angle LSB Q gives a heading error (Q/√6)/(Ω cos L·T), 7.6" for
    // Q = 0.5" at 39.9° over 480 s. Specified in the tuning, it must add exactly that variance.
    let s = scheme(SchemeKind::Improved);
    let car = carrier(39.9, 0.0);
    let log = truth(&s, &car, 480.0, 100.0);
    let cfg = theory_align(39.9);
    let mut quant = cfg.clone();
    quant.fine.spec.gyro_quantization = 0.5 * ARCSEC;
    let plain = align(&log, &cfg).unwrap().imu.sigma[0] / ARCSEC;
    let with_q = align(&log, &quant).unwrap().imu.sigma[0] / ARCSEC;
    let expected = 0.5 / 6f64.sqrt() / (rotalign_core::earth::OMEGA_IE * (39.9 * DEG).cos() * 480.0);
    assert!((expected - 7.6).abs() < 0.05, "closed form {expected:.3}\"");
    let added = (with_q * with_q - plain * plain).sqrt();
    assert!((added / expected - 1.0).abs() < 1e-6, "added {added:.4}\" against {expected:.4}\"");
}
