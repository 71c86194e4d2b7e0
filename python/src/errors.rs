//! The one exception of the package: `SordalenError`, a `ValueError`, whose message is the
//! library's error as it displays (it names the field, the waypoint or the route pose).

use core::fmt::Display;

use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::{PyErr, PyResult};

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

/// Runs `f`, turning a panic of the library into a `RuntimeError` naming `what` ("internal
/// error", a bug to report) instead of PyO3's `PanicException`, which derives from
/// `BaseException` and so escapes a caller's `except Exception`.
pub fn guard<T>(what: &str, f: impl FnOnce() -> T) -> PyResult<T> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).map_err(|payload| {
        let message = payload
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic".to_owned());
        pyo3::exceptions::PyRuntimeError::new_err(format!(
            "{what}: internal error (a bug of sordalen): {message}"
        ))
    })
}
