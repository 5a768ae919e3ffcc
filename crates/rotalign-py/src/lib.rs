//! PyO3 bindings of rotalign-core: thin — convert arrays and errors, nothing else.
//!
//! One file per area, each with a `register` function:
//! `errors` (CoreError → `rotalign._core.InputError`), `schemes` (`Scheme`, `list_schemes`),
//! `sim` (`simulate`, the sensor-model dict), `io` (`parse_csv`, `write_csv`), `units` (the
//! core's unit constants), `modulation`, `align`, `allan` (overlapping Allan deviation),
//! `checks` (`encoder_fit`), `base` (`detect_base`: still or swaying).

use pyo3::prelude::*;

mod align;
mod allan;
mod base;
mod checks;
mod dictargs;
mod errors;
mod io;
mod modulation;
mod schemes;
mod sim;

/// The core's datasheet-unit constants (SI value of one unit), one definition for both sides.
fn register_units(m: &Bound<'_, PyModule>) -> PyResult<()> {
    use rotalign_core::units as u;
    let consts = [
        ("DEG", u::DEG),
        ("ARCMIN", u::ARCMIN),
        ("ARCSEC", u::ARCSEC),
        ("SECONDS_PER_HOUR", u::SECONDS_PER_HOUR),
        ("DEG_PER_S", u::DEG_PER_S),
        ("DEG_PER_S2", u::DEG_PER_S2),
        ("DEG_PER_HOUR", u::DEG_PER_HOUR),
        ("DEG_PER_SQRT_HOUR", u::DEG_PER_SQRT_HOUR),
        ("DEG_PER_HOUR_PER_SQRT_HOUR", u::DEG_PER_HOUR_PER_SQRT_HOUR),
        ("STANDARD_GRAVITY", u::STANDARD_GRAVITY),
        ("MICRO_G", u::MICRO_G),
        ("MICRO_G_PER_SQRT_HZ", u::MICRO_G_PER_SQRT_HZ),
        ("MICRO_G_PER_SQRT_HOUR", u::MICRO_G_PER_SQRT_HOUR),
        ("PPM", u::PPM),
        ("PAPER_INERTIA_KGM2", rotalign_core::scheme::PAPER_INERTIA_KGM2),
        ("PAPER_TORQUE_NM", rotalign_core::scheme::PAPER_TORQUE_NM),
        ("OMEGA_IE", rotalign_core::earth::OMEGA_IE),
    ];
    for (name, value) in consts {
        m.add(name, value)?;
    }
    Ok(())
}

/// Normal gravity γ(lat, height) in m/s² (WGS-84 Somigliana), lat in rad, height in m.
#[pyfunction]
fn normal_gravity(lat: f64, height: f64) -> PyResult<f64> {
    Ok(rotalign_core::earth::Site::new(lat, height).map_err(errors::to_py)?.gravity())
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    register_units(m)?;
    m.add_function(wrap_pyfunction!(normal_gravity, m)?)?;
    schemes::register(m)?;
    sim::register(m)?;
    io::register(m)?;
    modulation::register(m)?;
    align::register(m)?;
    allan::register(m)?;
    base::register(m)?;
    checks::register(m)?;
    Ok(())
}
