//! The exception classes, and the one place core and io errors become them.
//! Messages are the errors' own `Display`, the text the CLI prints after
//! `humos: <file>: `.

use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

create_exception!(
    humos,
    InputError,
    PyValueError,
    "Input humos cannot score: a wrong shape or dtype, an index out of range, NaN/inf, \
     fewer than 3 evaluated frames, an unknown protocol or override."
);
create_exception!(
    humos,
    ProtocolError,
    InputError,
    "An unknown protocol name, an unknown override or a parameter out of range."
);
create_exception!(
    humos,
    LoadError,
    InputError,
    "A file `humos.load` cannot read; the message starts with the file."
);

/// A core error (always about its input) as an exception.
pub fn core_error(e: humos_core::Error) -> PyErr {
    match e {
        humos_core::Error::Protocol(p) => ProtocolError::new_err(p.to_string()),
        other => InputError::new_err(other.to_string()),
    }
}

/// A load error as `LoadError("<file>: <what>")`.
pub fn load_error(e: humos_io::LoadError) -> PyErr {
    LoadError::new_err(e.to_string())
}

/// An input problem found by the binding itself (shapes, dtypes).
pub fn input_error(message: impl Into<String>) -> PyErr {
    InputError::new_err(message.into())
}
