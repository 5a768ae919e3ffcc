//! PyO3 bindings of rotalign-core: thin — convert arrays and errors, nothing else.
//!
//! One file per area, each with a `register` function:
//! `errors` (CoreError → `rotalign._core.InputError`), `schemes`, `sim`, `modulation`, `align`.

use pyo3::prelude::*;

mod align;
mod errors;
mod modulation;
mod schemes;
mod sim;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    schemes::register(m)?;
    sim::register(m)?;
    modulation::register(m)?;
    align::register(m)?;
    Ok(())
}
