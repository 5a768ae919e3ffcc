//! Innovation monitoring of one measurement stream: per-update down-weighting of outliers and a
//! windowed normalised-innovation-squared (NIS) test against the χ² bound.
//!
//! For a filter whose model is right, the scalar innovations ν_k of sequential updates are
//! independent with variance s_k, so over a window the NIS Σν²/s is χ² with as many degrees of
//! freedom as updates. A window above the upper χ² quantile (family-wise false-alarm
//! probability [`FAMILY_ALPHA`] over the log, Bonferroni over the windows) means the model is
//! wrong there: the base moved, the encoder misbehaves, the tuning is too optimistic. Only the
//! upper side is tested: a too-small NIS means a conservative R, which is honest.
//!
//! A single update with ν²/s above [`Monitor::gate`] is down-weighted (Huber: its noise inflated
//! so that ν²/s equals the gate) and recorded; down-weighted updates closer than
//! [`BURST_JOIN_S`] form a burst interval. Down-weighted updates are left out of the window
//! NIS (they are reported as bursts instead), unless they cover so much of the log that the
//! stream as a whole is suspect ([`SUSPECT_FRACTION`]).
//!
//! A burst is itself a finding, so the per-update gate is also a test: on a consistent stream
//! the chance that any of its n updates exceeds the gate must stay within [`FAMILY_ALPHA`]
//! ([`family_gate`]), or a long clean log raises `disturbance` by chance alone.

use crate::findings::{chi2_upper, normal_quantile, Finding};

/// Family-wise probability that a clean log raises a window finding.
pub const FAMILY_ALPHA: f64 = 1e-3;
/// Down-weighted updates closer than this (s) belong to one burst.
pub const BURST_JOIN_S: f64 = 1.0;
/// Share of down-weighted updates above which the whole stream is reported as inconsistent.
pub const SUSPECT_FRACTION: f64 = 0.05;

/// The per-update NIS gate of a stream of `updates` scalar updates: the configured gate, raised
/// to the χ²₁ quantile at [`FAMILY_ALPHA`]/n (Bonferroni: ν/√s is a standard normal on a
/// consistent stream, so P(ν²/s > z²) = 2(1 − Φ(z)) per update). With a consistent
/// zero-velocity model (NIS about 1) and the fixed 25 a 1,800 s log of 54,000 updates would
/// show one update beyond it with a chance of 3 %.
pub fn family_gate(configured: f64, updates: f64) -> f64 {
    if updates.is_nan() || updates < 1.0 {
        return configured;
    }
    let z = normal_quantile(1.0 - 0.5 * FAMILY_ALPHA / updates);
    configured.max(z * z)
}

/// One closed window: start and end time (s), NIS sum and degrees of freedom.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Window {
    t0: f64,
    t1: f64,
    nis: f64,
    dof: usize,
}

/// Monitor of one measurement stream.
#[derive(Clone, Debug)]
pub struct Monitor {
    /// Finding code of the window test (`innovation_velocity`, `innovation_encoder`).
    pub code: &'static str,
    /// Finding code of the bursts, if this stream reports them separately (`disturbance`).
    pub burst_code: Option<&'static str>,
    /// Per-update NIS above which an update is down-weighted.
    pub gate: f64,
    window_s: f64,
    current: Option<Window>,
    windows: Vec<Window>,
    down_weighted: Vec<f64>,
    updates: usize,
    nis_total: f64,
}

impl Monitor {
    /// A monitor with windows of `window_s` seconds and the per-update gate.
    pub fn new(code: &'static str, burst_code: Option<&'static str>, window_s: f64, gate: f64) -> Self {
        Self {
            code,
            burst_code,
            gate,
            window_s,
            current: None,
            windows: Vec::new(),
            down_weighted: Vec::new(),
            updates: 0,
            nis_total: 0.0,
        }
    }

    /// Record one update at time t (s): its NIS ν²/s and whether it was down-weighted.
    pub fn record(&mut self, t: f64, nis: f64, down_weighted: bool) {
        self.updates += 1;
        self.nis_total += nis.min(self.gate);
        if down_weighted {
            self.down_weighted.push(t);
        }
        let w = self.current.get_or_insert(Window { t0: t, t1: t, nis: 0.0, dof: 0 });
        if !down_weighted {
            w.nis += nis;
            w.dof += 1;
        }
        w.t1 = t;
        if (w.t1 - w.t0).abs() >= self.window_s {
            self.windows.push(*w);
            self.current = None;
        }
    }

    /// Mark a disturbance at time t found by another test (no update): it joins the bursts.
    pub fn mark(&mut self, t: f64) {
        self.down_weighted.push(t);
    }

    /// Number of updates recorded.
    pub fn updates(&self) -> usize {
        self.updates
    }

    /// Mean NIS per update (each capped at the gate), the statistic behind the findings.
    pub fn mean_nis(&self) -> f64 {
        if self.updates == 0 {
            0.0
        } else {
            self.nis_total / self.updates as f64
        }
    }

    /// Burst intervals [t0, t1] of down-weighted updates (times in processing order).
    pub fn bursts(&self) -> Vec<(f64, f64)> {
        let mut times = self.down_weighted.clone();
        times.sort_by(f64::total_cmp);
        let mut out: Vec<(f64, f64)> = Vec::new();
        for t in times {
            match out.last_mut() {
                Some(last) if t - last.1 <= BURST_JOIN_S => last.1 = t,
                _ => out.push((t, t)),
            }
        }
        out
    }

    /// The findings of the stream; none for a consistent one.
    pub fn findings(&self) -> Vec<Finding> {
        let mut windows = self.windows.clone();
        if let Some(w) = self.current {
            if w.dof > 0 {
                windows.push(w);
            }
        }
        let n_windows = windows.len().max(1) as f64;
        let alpha = FAMILY_ALPHA / n_windows;
        let mut flagged: Vec<(f64, f64)> = Vec::new();
        let mut flagged_windows = 0usize;
        let mut worst_ratio: f64 = 0.0;
        for w in windows.iter().filter(|w| w.dof > 0) {
            let bound = chi2_upper(w.dof as f64, alpha);
            worst_ratio = worst_ratio.max(w.nis / bound);
            if w.nis > bound {
                flagged_windows += 1;
                let (a, b) = if w.t0 <= w.t1 { (w.t0, w.t1) } else { (w.t1, w.t0) };
                match flagged.last_mut() {
                    Some(last) if (a - last.1).abs() <= self.window_s => last.1 = b,
                    _ => flagged.push((a, b)),
                }
            }
        }
        let fraction = self.down_weighted.len() as f64 / self.updates.max(1) as f64;
        let bursts = self.bursts();
        let mut out = Vec::new();
        let suspect = fraction > SUSPECT_FRACTION || (self.burst_code.is_none() && !bursts.is_empty());
        if !flagged.is_empty() || suspect {
            let mut f = Finding::new(
                self.code,
                vec![
                    // Windows, not the intervals they join into.
                    ("windows_flagged", flagged_windows as f64),
                    ("windows", windows.len() as f64),
                    ("worst_nis_over_bound", worst_ratio),
                    ("mean_nis", self.mean_nis()),
                    ("down_weighted", self.down_weighted.len() as f64),
                    ("down_weighted_fraction", fraction),
                ],
            );
            f.intervals = if flagged.is_empty() { bursts.clone() } else { flagged };
            out.push(f);
        }
        if let (Some(code), false) = (self.burst_code, bursts.is_empty()) {
            let mut f = Finding::new(
                code,
                vec![("bursts", bursts.len() as f64), ("down_weighted", self.down_weighted.len() as f64)],
            );
            f.intervals = bursts;
            out.push(f);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // The gate is the χ²₁ quantile at α/n: z² with 2(1 − Φ(z)) = α/n. α/n = 1e-3/54,000
    // = 1.85e-8 gives z = 5.627 (normal table, A&S 26.2.23 inverted to 1e-4), 31.66; a short
    // stream keeps the configured gate (χ²₁ at 1e-3/100 is 15.1 < 25).
    #[test]
    fn the_gate_holds_the_family_alpha() {
        let g = family_gate(25.0, 54_000.0);
        assert!((g.sqrt() - 5.627).abs() < 0.005, "{g}");
        assert_eq!(family_gate(25.0, 100.0), 25.0);
        assert_eq!(family_gate(25.0, 0.0), 25.0);
    }

    // NIS values of a consistent stream (here exactly 1 per update, the expectation) raise
    // nothing; a window of NIS 4 per update over 100 updates is far above the χ²₁₀₀ bound
    // (≈ 160 at α = 1e-3/n) and is flagged; isolated large updates above the gate become
    // bursts joined within 1 s.
    #[test]
    fn flags_inconsistent_windows_and_bursts() {
        let mut m = Monitor::new("innovation_velocity", Some("disturbance"), 10.0, 25.0);
        for k in 0..1000 {
            m.record(k as f64 * 0.1, 1.0, false);
        }
        assert!(m.findings().is_empty());
        for k in 1000..1100 {
            m.record(k as f64 * 0.1, 4.0, false);
        }
        let f = m.findings();
        assert_eq!(f.len(), 1);
        assert_eq!(f[0].code, "innovation_velocity");
        // The flagged window is the one holding t = 100 s (windows are 10 s long).
        assert!((f[0].intervals[0].0 - 100.0).abs() <= 10.0);

        let mut b = Monitor::new("innovation_velocity", Some("disturbance"), 10.0, 25.0);
        for k in 0..1000 {
            let t = k as f64 * 0.1;
            let burst = (50.0..=51.0).contains(&t);
            b.record(t, if burst { 400.0 } else { 1.0 }, burst);
        }
        let f = b.findings();
        assert_eq!(f.len(), 1, "{f:?}");
        assert_eq!(f[0].code, "disturbance");
        assert_eq!(f[0].intervals.len(), 1);
        assert!((f[0].intervals[0].0 - 50.0).abs() < 0.11 && (f[0].intervals[0].1 - 51.0).abs() < 0.11);
    }
}
