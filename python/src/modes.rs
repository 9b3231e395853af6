//! `Mode`: a named mode of motion (`flightlin modes`).

use crate::convert::complex;
use flightlin::analysis::modes;
use pyo3::prelude::*;
use pyo3::types::{PyComplex, PyDict};

/// A mode of motion, named by its physics (short period, phugoid, roll,
/// spiral, dutch roll, heading; height and position for the 12-state
/// model), as `flightlin modes --format json` gives it.
#[pyclass(frozen, module = "flightlin")]
pub struct Mode {
    m: modes::Mode,
    group: &'static str,
}

impl Mode {
    pub fn new(m: modes::Mode, group: &'static str) -> Self {
        Self { m, group }
    }
}

#[pymethods]
impl Mode {
    /// The mode's name (e.g. "short period", "dutch roll").
    #[getter]
    fn name(&self) -> String {
        self.m.name.clone()
    }

    /// "longitudinal", "lateral" or (12-state model) "position".
    #[getter]
    fn group(&self) -> &'static str {
        self.group
    }

    /// The eigenvalue (1/s), imaginary part >= 0 for a pair.
    #[getter]
    fn eigenvalue<'py>(&self, py: Python<'py>) -> Bound<'py, PyComplex> {
        complex(py, self.m.eigenvalue)
    }

    /// Natural frequency |lambda| (rad/s).
    #[getter]
    fn wn(&self) -> f64 {
        self.m.wn
    }

    /// Damping ratio -re/|lambda| (1 for a stable real root, -1 for an
    /// unstable one, 0 for a zero root).
    #[getter]
    fn zeta(&self) -> f64 {
        self.m.zeta
    }

    /// Period 2 pi / im (s), None for a real root.
    #[getter]
    fn period(&self) -> Option<f64> {
        self.m.period
    }

    /// Time to half amplitude ln 2 / (-re) (s; negative: time to double),
    /// None for re = 0.
    #[getter]
    fn t_half(&self) -> Option<f64> {
        self.m.t_half
    }

    /// The state the shape is normalized on (its component is 1, phase 0).
    #[getter]
    fn normalized_on(&self) -> &'static str {
        self.m.normalized_on
    }

    /// The mode shape: for each state, (magnitude, phase in degrees), the
    /// magnitude in the state's units per unit of `normalized_on`.
    #[getter]
    fn shape<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (n, mag, ph) in &self.m.shape {
            d.set_item(*n, (*mag, *ph))?;
        }
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "<flightlin.Mode {:?} ({}): lambda = {}{:+}j 1/s, wn = {} rad/s, zeta = {}>",
            self.m.name,
            self.group,
            self.m.eigenvalue.0,
            self.m.eigenvalue.1,
            self.m.wn,
            self.m.zeta
        )
    }
}
