//! The alignment as a user runs it: the data checks, the filter stage, and the checks on its
//! answer, in that order. The one module above both [`crate::align`] (the filter) and
//! [`crate::checks`] (the checks), which read their configuration from [`crate::config`] and
//! never call each other.
//!
//! 1. [`crate::checks::before_alignment`] on the log (time base, gravity, axes, encoder,
//!    latitude, records), with the encoder aid's floor of a quantised column applied;
//! 2. [`crate::align::run_filter`]: coarse and fine stages, the hand-over between them, the
//!    filter's own findings, and the innovation monitors' findings kept apart;
//! 3. when no data finding names a cause: the monitors' findings, the estimates checked against
//!    their priors ([`crate::checks::after_fine`]) and, on a still log with a tuning it does not
//!    contradict, bias stationarity: the filter run on each half
//!    ([`crate::checks::stationarity_halves`]) and the halves' headings compared
//!    ([`crate::checks::stationarity_verdict`]).

use crate::align::{run_filter, AlignResult, Search};
use crate::checks;
use crate::config::AlignConfig;
use crate::error::CoreResult;
use crate::findings::{Diagnostics, Finding};
use crate::truth::ImuLog;

/// Align a log: checks, coarse and fine stages, and the checks on the answer.
pub fn align(log: &ImuLog, cfg: &AlignConfig) -> CoreResult<AlignResult> {
    crate::align::check_inputs(log, cfg)?;
    let floored = crate::align::encoder_floor(log, cfg);
    let checked = floored.as_ref().map_or(cfg, |(_, c)| c);
    let (mut findings, mut diagnostics) = checks::before_alignment(log, checked);
    // A data finding already names the cause; the filter's monitors and odd biases would only be
    // its symptoms (and would name the wrong fix).
    let data_fault = !findings.is_empty();
    let gyro_units = findings.iter().any(|f| f.code == "gyro_units");
    let run = run_filter(log, cfg, Search::Circle)?;
    let mut result = run.result;
    if gyro_units {
        // Rates in the wrong unit scale the log's own gyro noise by the same factor (57.3 for
        // degrees read as radians): the tuning check would advise an ARW that many times the
        // sensor's, a second and wrong fix. Once the unit is right it speaks for itself.
        result.findings.retain(|f| f.code != "tuning_mismatch");
    }
    findings.append(&mut result.findings);
    diagnostics.append(&mut result.diagnostics);
    if !data_fault {
        let biases = checks::after_fine(log, &result.estimates, &run.config);
        // The zero-velocity stream's findings are another warning's symptoms, not a base that
        // moved, beside either of two causes. A tuning the log contradicts (`tuning_mismatch`):
        // the stream is judged by the tuning's noise (the accelerometers' VRW in its innovation
        // variance, the gyros' ARW in the excess test that marks its bursts), so the monitors
        // cry wolf. An accelerometer bias beyond its prior: the innovations carry it while the
        // filter learns it (an ideal sensor's 0.5 µg prior against a wrong height's 15 µg).
        let tuning = findings.iter().any(|f| f.code == "tuning_mismatch");
        let accel_bias = biases.iter().any(|f| f.values.iter().any(|(n, _)| *n == "accel_bias_mps2"));
        let symptom = |f: &Finding| (tuning || accel_bias) && matches!(f.code, "innovation_velocity" | "disturbance");
        findings.extend(run.monitor_findings.into_iter().filter(|f| !symptom(f)));
        findings.extend(biases);
        let still = diagnostics.iter().any(|&(n, v)| n == "turned_rad" && v < checks::MIN_TURN);
        // Its σ is the tuning's noise: under a tuning the log contradicts (`tuning_mismatch`,
        // which names the fix) the test would judge the tuning, not the bias.
        let tuned = !findings.iter().any(|f| f.code == "tuning_mismatch");
        if still && tuned {
            if let Some((finding, diag)) = bias_stationarity(log, checked) {
                if let Some(f) = finding {
                    // The warm-up is the cause; the odd biases the filter ends with its symptom.
                    findings.retain(|x| x.code != "bias_outside_prior");
                    findings.push(f);
                }
                diagnostics.extend(diag);
            }
        }
    }
    result.findings = findings;
    result.diagnostics = diagnostics;
    Ok(result)
}

/// The stationarity test: each half aligned by the filter stage alone, then judged by the
/// checks. None when the log is too short or a half does not align.
fn bias_stationarity(log: &ImuLog, cfg: &AlignConfig) -> Option<(Option<Finding>, Diagnostics)> {
    let halves = checks::stationarity_halves(log, cfg)?;
    let mut heads = [(0.0, 0.0); 2];
    let mut c_pn = None;
    for (head, half) in heads.iter_mut().zip(&halves) {
        // Each half's log lives only while it is aligned (memory: one half at a time).
        let part = half.log(log);
        let r = run_filter(&part, &half.config, Search::LinearOnly).ok()?.result;
        *head = (r.imu.heading, r.imu.sigma[0]);
        c_pn = c_pn.or(Some(r.imu.c_n));
    }
    Some(checks::stationarity_verdict(log, cfg, heads, &c_pn?))
}
