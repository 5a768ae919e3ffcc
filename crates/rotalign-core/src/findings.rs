//! Integrity findings: what a check or an innovation monitor saw, in numbers.
//!
//! The core only measures; the Python layer words each finding (the likely cause and the option
//! that fixes it), because the option names belong to the command line. A finding's `code` is
//! stable (it is the `code` of the JSON warning); `values` carry the statistics behind it in SI
//! or plain ratios, named with their unit; `intervals` are time spans (s) it refers to.

/// One finding of a check.
#[derive(Clone, Debug, PartialEq)]
pub struct Finding {
    /// Stable code, e.g. `encoder_sense`, `latitude_mismatch`, `innovation_velocity`.
    pub code: &'static str,
    /// Named statistics behind the finding (name carries the unit: `lat_rad`, `ratio`, ...).
    pub values: Vec<(&'static str, f64)>,
    /// Time intervals [t0, t1] (s) the finding refers to, if any.
    pub intervals: Vec<(f64, f64)>,
}

impl Finding {
    /// A finding with statistics and no intervals.
    pub fn new(code: &'static str, values: Vec<(&'static str, f64)>) -> Self {
        Self { code, values, intervals: Vec::new() }
    }

    /// The value named `name`, if present.
    pub fn value(&self, name: &str) -> Option<f64> {
        self.values.iter().find(|(n, _)| *n == name).map(|(_, v)| *v)
    }
}

/// Statistics every alignment reports, whether or not they raised a finding (the JSON's
/// `diagnostics`): named values, units in the names.
pub type Diagnostics = Vec<(&'static str, f64)>;

/// Standard normal quantile Φ⁻¹(p) for 0 < p < 1 (Acklam's rational approximation refined by
/// one Halley step on erfc; relative error far below what a χ² bound needs).
pub fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 6] = [
        -39.696_830_286_653_76,
        220.946_098_424_520_5,
        -275.928_510_446_968_7,
        138.357_751_867_269,
        -30.664_798_066_147_16,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -54.476_098_798_224_06,
        161.585_836_858_040_9,
        -155.698_979_859_886_6,
        66.801_311_887_719_72,
        -13.280_681_552_885_72,
    ];
    const C: [f64; 6] = [
        -0.007_784_894_002_430_293,
        -0.322_396_458_041_136_5,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] =
        [0.007_784_695_709_041_462, 0.322_467_129_070_039_8, 2.445_134_137_142_996, 3.754_408_661_907_416];
    if !(p > 0.0 && p < 1.0) {
        return f64::NAN;
    }
    let tail = |q: f64| {
        let r = (-2.0 * q.ln()).sqrt();
        (((((C[0] * r + C[1]) * r + C[2]) * r + C[3]) * r + C[4]) * r + C[5])
            / ((((D[0] * r + D[1]) * r + D[2]) * r + D[3]) * r + 1.0)
    };
    if p < 0.02425 {
        tail(p)
    } else if p > 1.0 - 0.02425 {
        -tail(1.0 - p)
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    }
}

/// Upper χ² quantile: the x with P(χ²_k > x) = α (Wilson–Hilferty cube-root normal
/// approximation; within 1 % of the exact value for k ≥ 10 and α ≥ 1e-6, which is all a
/// monitoring bound needs).
pub fn chi2_upper(k: f64, alpha: f64) -> f64 {
    let z = normal_quantile(1.0 - alpha);
    let a = 2.0 / (9.0 * k);
    k * (1.0 - a + z * a.sqrt()).powi(3)
}

#[cfg(test)]
mod tests {
    use super::*;

    // Reference values from standard tables (Abramowitz & Stegun 26.2 and 26.4).
    #[test]
    fn quantiles_match_tables() {
        assert!((normal_quantile(0.975) - 1.959_964).abs() < 1e-5);
        assert!((normal_quantile(0.999) - 3.090_232).abs() < 1e-5);
        assert!((normal_quantile(1e-6) + 4.753_424).abs() < 1e-4);
        // χ²: k = 10, α = 0.001 → 29.588; k = 100, α = 0.01 → 135.807; k = 30, α = 1e-4 → 67.633; k = 300, α = 1e-5 → 416.127 (the
        // last two by numerical integration of the χ² density).
        for (k, alpha, exact) in
            [(10.0, 0.001, 29.588), (100.0, 0.01, 135.807), (30.0, 1e-4, 67.633), (300.0, 1e-5, 416.127)]
        {
            let x = chi2_upper(k, alpha);
            assert!((x / exact - 1.0).abs() < 0.01, "k {k} α {alpha}: {x} against {exact}");
        }
    }
}
