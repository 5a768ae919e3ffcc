//! Reading the binding's keyword dicts: exact keys, numbers checked, errors naming the key path
//! (`sensor.gyro.white: expected 3 numbers finite and >= 0`).

use crate::errors::input_error;
use pyo3::prelude::*;
use pyo3::types::PyDict;

pub(crate) fn invalid(path: &str, expected: &str) -> PyErr {
    input_error(format!("{path}: expected {expected}"))
}

/// Reject keys outside `allowed`, naming the key and the accepted ones.
pub(crate) fn check_keys(d: &Bound<'_, PyDict>, path: &str, allowed: &[&str]) -> PyResult<()> {
    for k in d.keys() {
        let key: String = k.extract().map_err(|_| invalid(path, "string keys"))?;
        if !allowed.contains(&key.as_str()) {
            return Err(input_error(format!("{path}.{key}: unknown key (expected one of {})", allowed.join(", "))));
        }
    }
    Ok(())
}

pub(crate) fn sub_dict<'py>(d: &Bound<'py, PyDict>, key: &str, path: &str) -> PyResult<Option<Bound<'py, PyDict>>> {
    match d.get_item(key)? {
        None => Ok(None),
        Some(v) if v.is_none() => Ok(None),
        Some(v) => Ok(Some(v.cast_into::<PyDict>().map_err(|_| invalid(&format!("{path}.{key}"), "a dict"))?)),
    }
}

/// A number that passes `ok`, or the default when absent.
pub(crate) fn scalar(
    d: &Bound<'_, PyDict>,
    key: &str,
    path: &str,
    ok: fn(f64) -> bool,
    what: &str,
    default: f64,
) -> PyResult<f64> {
    let p = format!("{path}.{key}");
    match d.get_item(key)? {
        None => Ok(default),
        Some(v) => {
            let x: f64 = v.extract().map_err(|_| invalid(&p, what))?;
            if ok(x) {
                Ok(x)
            } else {
                Err(invalid(&p, what))
            }
        }
    }
}

/// A number that passes `ok`, or None when absent or None (the core then chooses).
pub(crate) fn optional_scalar(
    d: &Bound<'_, PyDict>,
    key: &str,
    path: &str,
    ok: fn(f64) -> bool,
    what: &str,
) -> PyResult<Option<f64>> {
    match d.get_item(key)? {
        Some(v) if !v.is_none() => scalar(d, key, path, ok, what, f64::NAN).map(Some),
        _ => Ok(None),
    }
}

/// Three numbers (or one, broadcast) that pass `ok`.
pub(crate) fn triple(
    d: &Bound<'_, PyDict>,
    key: &str,
    path: &str,
    ok: fn(f64) -> bool,
    what: &str,
) -> PyResult<[f64; 3]> {
    let p = format!("{path}.{key}");
    let Some(v) = d.get_item(key)? else {
        return Ok([0.0; 3]);
    };
    let xs: [f64; 3] = match v.extract::<f64>() {
        Ok(x) => [x; 3],
        Err(_) => {
            let list: Vec<f64> = v.extract().map_err(|_| invalid(&p, &format!("3 numbers {what}")))?;
            list.try_into().map_err(|_| invalid(&p, &format!("3 numbers {what}")))?
        }
    };
    if xs.iter().all(|&x| ok(x)) {
        Ok(xs)
    } else {
        Err(invalid(&p, &format!("3 numbers {what}")))
    }
}

pub(crate) fn finite(x: f64) -> bool {
    x.is_finite()
}
pub(crate) fn non_negative(x: f64) -> bool {
    x.is_finite() && x >= 0.0
}
pub(crate) fn positive(x: f64) -> bool {
    x.is_finite() && x > 0.0
}
pub(crate) const FINITE: &str = "finite";
pub(crate) const NON_NEG: &str = "finite and >= 0";
pub(crate) const POS: &str = "a finite number > 0";
