//! Core errors become `rotalign._core.InputError` (a `ValueError`), message unchanged.

use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rotalign_core::CoreError;

create_exception!(_core, InputError, PyValueError, "Invalid input: the message names the field and what was expected.");

/// Convert a core error into the Python exception.
pub fn to_py(e: CoreError) -> PyErr {
    InputError::new_err(e.to_string())
}

/// A binding-side input error (bad argument shape, unknown key ...), same exception type.
pub fn input_error(message: impl Into<String>) -> PyErr {
    InputError::new_err(message.into())
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("InputError", m.py().get_type::<InputError>())?;
    Ok(())
}
