//! Rust values as numpy arrays and Python objects.

use nalgebra::DMatrix;
use numpy::ndarray::Array2;
use numpy::{Complex64, PyArray1, PyArray2};
use pyo3::prelude::*;

/// A matrix as a new `float64` array of its shape (a copy: the caller may
/// change it).
pub fn matrix<'py>(py: Python<'py>, m: &DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    PyArray2::from_owned_array(
        py,
        Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)]),
    )
}

/// `(re, im)` pairs as a `complex128` array.
pub fn complex_array<'py>(py: Python<'py>, v: &[(f64, f64)]) -> Bound<'py, PyArray1<Complex64>> {
    PyArray1::from_vec(
        py,
        v.iter().map(|&(re, im)| Complex64::new(re, im)).collect(),
    )
}

/// A vector as a `float64` array.
pub fn vector<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

/// A Python `complex`.
pub fn complex(py: Python<'_>, (re, im): (f64, f64)) -> Bound<'_, pyo3::types::PyComplex> {
    pyo3::types::PyComplex::from_doubles(py, re, im)
}
