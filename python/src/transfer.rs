//! `TransferFunction`: a SISO transfer function of a model (`flightlin tf`).

use crate::convert::{complex_array, vector};
use flightlin::analysis::transfer::{self, format_tf};
use numpy::{Complex64, PyArray1};
use pyo3::prelude::*;

/// The transfer function output(s)/input(s) of a linear model at its
/// reference, as `flightlin tf` computes it: numerator and denominator
/// (highest power first, the denominator monic), zeros and poles, the
/// leading gain, the relative degree and the static gain G(0). `str()` of
/// it is the command line's text view.
#[pyclass(frozen, module = "flightlin")]
pub struct TransferFunction {
    tf: transfer::TransferFunction,
}

impl TransferFunction {
    pub fn new(tf: transfer::TransferFunction) -> Self {
        Self { tf }
    }
}

#[pymethods]
impl TransferFunction {
    /// The output's name (e.g. "q").
    #[getter]
    fn output(&self) -> String {
        self.tf.output.clone()
    }

    /// The input's name (e.g. "de").
    #[getter]
    fn input(&self) -> String {
        self.tf.input.clone()
    }

    /// The output's unit.
    #[getter]
    fn output_unit(&self) -> String {
        self.tf.output_unit.clone()
    }

    /// The input's unit.
    #[getter]
    fn input_unit(&self) -> String {
        self.tf.input_unit.clone()
    }

    /// Numerator coefficients, highest power first, float64.
    #[getter]
    fn num<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector(py, &self.tf.siso.num)
    }

    /// Denominator coefficients, highest power first (monic), float64.
    #[getter]
    fn den<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector(py, &self.tf.siso.den)
    }

    /// Zeros (1/s), complex128.
    #[getter]
    fn zeros<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<Complex64>> {
        complex_array(py, &self.tf.siso.zeros)
    }

    /// Poles (1/s), complex128: the eigenvalues of the (reduced) A.
    #[getter]
    fn poles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<Complex64>> {
        complex_array(py, &self.tf.siso.poles)
    }

    /// The leading numerator coefficient (D when it is not zero, else the
    /// first non-zero Markov parameter).
    #[getter]
    fn gain(&self) -> f64 {
        self.tf.siso.gain
    }

    /// deg(den) - deg(num), or None when the transfer function is zero.
    #[getter]
    fn relative_degree(&self) -> Option<usize> {
        self.tf.siso.relative_degree
    }

    /// G(0) in output units per input unit, or None when it is unbounded
    /// (a pole at s = 0 remains, e.g. psi/dr).
    #[getter]
    fn static_gain(&self) -> Option<f64> {
        self.tf.siso.static_gain.value()
    }

    /// The states that took part.
    #[getter]
    fn states(&self) -> Vec<String> {
        self.tf.states.clone()
    }

    /// The states removed because the input cannot reach them or the output
    /// cannot see them (their modes cancel exactly).
    #[getter]
    fn cancelled(&self) -> Vec<String> {
        self.tf.cancelled.clone()
    }

    /// The transfer function as a python-control TransferFunction (num,
    /// den), with its input and output names; python-control is imported
    /// only here.
    fn to_control<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let control = py.import("control").map_err(|e| {
            pyo3::exceptions::PyImportError::new_err(format!(
                "to_control() needs python-control, which could not be imported ({e}); install it with `pip install control`"
            ))
        })?;
        let kw = pyo3::types::PyDict::new(py);
        kw.set_item("inputs", vec![self.tf.input.clone()])?;
        kw.set_item("outputs", vec![self.tf.output.clone()])?;
        control.getattr("tf")?.call(
            (vector(py, &self.tf.siso.num), vector(py, &self.tf.siso.den)),
            Some(&kw),
        )
    }

    /// The command line's text view (6 significant digits).
    fn __str__(&self) -> String {
        format_tf(&self.tf, Some(flightlin::text::HUMAN_DIGITS))
    }

    fn __repr__(&self) -> String {
        format!(
            "<flightlin.TransferFunction {}/{}: {} poles, {} zeros>",
            self.tf.output,
            self.tf.input,
            self.tf.siso.poles.len(),
            self.tf.siso.zeros.len()
        )
    }
}
