//! The extension module `flightlin._flightlin` of the Python package
//! `flightlin` (`pip install ./python`; the guide is docs/python.md).
//!
//! The bindings call the library functions the command line calls and
//! compute nothing of their own: every matrix is the one `flightlin ...
//! --format json` (or `--format csv`, for `C` and `D`) prints, and every
//! error carries the command line's message (`errors`).
// The methods take the command line's options as Python keyword arguments.
#![allow(clippy::too_many_arguments)]

mod aircraft;
mod convert;
mod errors;
mod modes;
mod sweep;
mod system;
mod transfer;
mod trim;
mod verify;

use pyo3::prelude::*;

/// Rigid-aircraft flight dynamics (the flightlin crate): trims, exact
/// dual-number linearization, modes, transfer functions and sweeps.
#[pymodule]
fn _flightlin(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(aircraft::load, m)?)?;
    m.add_function(wrap_pyfunction!(aircraft::default_aircraft, m)?)?;
    m.add_function(wrap_pyfunction!(verify::verify, m)?)?;
    m.add_class::<aircraft::Aircraft>()?;
    m.add_class::<system::Linearization>()?;
    m.add_class::<system::System>()?;
    m.add_class::<trim::Trim>()?;
    m.add_class::<modes::Mode>()?;
    m.add_class::<transfer::TransferFunction>()?;
    m.add_class::<verify::Mismatch>()?;
    Ok(())
}
