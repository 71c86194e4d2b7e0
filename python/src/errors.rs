//! The one exception of the package: `SordalenError`, a `ValueError`, whose message is the
//! library's error as it displays (it names the field, the waypoint or the route pose).

use core::fmt::Display;

use pyo3::PyErr;
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;

create_exception!(
    sordalen,
    SordalenError,
    PyValueError,
    "Invalid input to sordalen: the message names the field, waypoint or route pose at fault, \
     as the command line's errors do."
);

/// The library error `e` as a `SordalenError` with its `Display` text.
pub fn error(e: impl Display) -> PyErr {
    SordalenError::new_err(e.to_string())
}

/// A `SordalenError` whose message starts with `field`.
pub fn field_error(field: &str, message: impl Display) -> PyErr {
    SordalenError::new_err(format!("{field}: {message}"))
}
