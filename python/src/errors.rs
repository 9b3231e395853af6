//! The crate's [`flightlin::Error`] as the Python exceptions of
//! `flightlin/_errors.py`: one class per variant, and `InputError` for the
//! arguments of a call. Every exception carries the command line's message
//! (`str(e)` is what `flightlin` prints after `flightlin: error: `) and the
//! variant's fields as attributes.

use flightlin::Error;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The Python class of a variant (in `flightlin._errors`).
fn class_name(e: &Error) -> &'static str {
    match e {
        Error::EulerSingularity { .. } => "EulerSingularityError",
        Error::SingularMass { .. } => "SingularMassError",
        Error::InvalidParameter { .. } => "InvalidParameterError",
        Error::File { .. } => "FileError",
        Error::TrimNotConverged { .. } => "TrimNotConvergedError",
        Error::Mismatch { .. } => "MismatchError",
        Error::Interrupted { .. } => "Interrupted",
        Error::OutOfRange { .. } => "OutOfRangeError",
        // the enum is non-exhaustive: a new variant is at least an Error
        _ => "Error",
    }
}

/// The fields of a variant, by attribute name.
fn fields<'py>(py: Python<'py>, e: &Error) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    match e {
        Error::EulerSingularity { theta, cos_theta } => {
            d.set_item("theta", theta)?;
            d.set_item("cos_theta", cos_theta)?;
        }
        Error::SingularMass { condition, cond } => {
            d.set_item("condition", condition)?;
            d.set_item("cond", cond)?;
        }
        Error::InvalidParameter { field, reason } => {
            d.set_item("field", field)?;
            d.set_item("reason", reason)?;
        }
        Error::File { path, reason } => {
            d.set_item("path", path)?;
            d.set_item("reason", reason)?;
        }
        Error::TrimNotConverged {
            reason,
            iterations,
            residual,
            worst_equation,
        } => {
            d.set_item("reason", reason)?;
            d.set_item("iterations", iterations)?;
            d.set_item("residual", residual)?;
            d.set_item("worst_equation", worst_equation)?;
        }
        Error::Mismatch { report } => {
            d.set_item("report", report)?;
        }
        Error::Interrupted { what } => {
            d.set_item("what", what)?;
        }
        Error::OutOfRange {
            field,
            value,
            reason,
        } => {
            d.set_item("field", field)?;
            d.set_item("value", value)?;
            d.set_item("reason", reason)?;
        }
        _ => {}
    }
    Ok(d)
}

/// Build the exception `class` (a name in `flightlin._errors`) with
/// `message` and the fields of `e`.
fn build(py: Python<'_>, class: &str, message: &str, e: &Error) -> PyErr {
    let made = (|| -> PyResult<PyErr> {
        let module = py.import("flightlin._errors")?;
        let cls = module.getattr(class)?;
        let exc = cls.call1((message,))?;
        for (k, v) in fields(py, e)?.iter() {
            let k: String = k.extract()?;
            exc.setattr(k.as_str(), v)?;
        }
        Ok(PyErr::from_value(exc))
    })();
    // (an exception raised while building it, e.g. a broken install, is
    // raised instead: it says more than a generic one would)
    made.unwrap_or_else(|err| err)
}

/// The exception of a library error, its message the command line's.
pub fn to_py(py: Python<'_>, e: Error) -> PyErr {
    build(py, class_name(&e), &e.to_string(), &e)
}

/// The exception of an error in checking a call's arguments: an
/// [`Error::InvalidParameter`] becomes `InputError` (a subclass of
/// `InvalidParameterError`), anything else as [`to_py`].
pub fn input(py: Python<'_>, e: Error) -> PyErr {
    match e {
        e @ Error::InvalidParameter { .. } => build(py, "InputError", &e.to_string(), &e),
        e => to_py(py, e),
    }
}

/// The exception of an error of a derivative aircraft's linearization, its
/// message prefixed by the aircraft's file as the command line prints it
/// (`PATH: REASON`); the class stays that of the variant.
pub fn labelled(py: Python<'_>, e: Error, label: &str) -> PyErr {
    match e {
        e @ Error::File { .. } => to_py(py, e),
        e => build(py, class_name(&e), &format!("{label}: {e}"), &e),
    }
}

/// `InputError` with a message of the command line's form, `invalid
/// parameter `FIELD`: REASON`.
pub fn input_error(py: Python<'_>, field: &str, reason: impl Into<String>) -> PyErr {
    input(
        py,
        Error::InvalidParameter {
            field: field.into(),
            reason: reason.into(),
        },
    )
}

/// Map a library result's error with [`to_py`].
pub trait OrRaise<T> {
    /// The value, or the Python exception of the error.
    fn or_raise(self, py: Python<'_>) -> PyResult<T>;
    /// The value, or the Python exception of an argument error ([`input`]).
    fn or_input(self, py: Python<'_>) -> PyResult<T>;
}

impl<T> OrRaise<T> for flightlin::Result<T> {
    fn or_raise(self, py: Python<'_>) -> PyResult<T> {
        self.map_err(|e| to_py(py, e))
    }
    fn or_input(self, py: Python<'_>) -> PyResult<T> {
        self.map_err(|e| input(py, e))
    }
}
