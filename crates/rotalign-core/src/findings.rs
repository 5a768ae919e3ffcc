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
