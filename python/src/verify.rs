//! `flightlin.verify`: a hand linearization checked against the exact one
//! (`flightlin verify --hand HAND.toml`).

use crate::errors::{input_error, to_py, OrRaise};
use flightlin::cli::modes::verify_text;
use flightlin::io::report::errata_for;
use flightlin::io::verify::{parse_hand, verify as verify_hand, HandForm, HandModel};
use flightlin::Error;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use std::path::PathBuf;

/// The seed of `flightlin verify` (the same random aircraft).
const SEED: u64 = 0x5eed;

/// The name a hand given as a dict has in messages.
const DICT_LABEL: &str = "<hand dict>";

/// A Python value of a hand dict as TOML.
fn toml_value(py: Python<'_>, key: &str, v: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        if let Ok(i) = v.extract::<i64>() {
            return Ok(toml::Value::Integer(i));
        }
    }
    if v.is_instance_of::<PyFloat>() || v.is_instance_of::<PyInt>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let items: Vec<Bound<'_, PyAny>> = v.extract()?;
        return items
            .iter()
            .map(|x| toml_value(py, key, x))
            .collect::<PyResult<Vec<_>>>()
            .map(toml::Value::Array);
    }
    if let Ok(d) = v.cast::<PyDict>() {
        return toml_table(py, d).map(toml::Value::Table);
    }
    // numpy scalars and arrays: through float() and tolist()
    if let Ok(x) = v.call_method0("tolist") {
        if !x.is(v) {
            return toml_value(py, key, &x);
        }
    }
    if let Ok(x) = v.extract::<f64>() {
        return Ok(toml::Value::Float(x));
    }
    Err(input_error(
        py,
        "hand",
        format!(
            "`{key}`: expected a number, an expression string or a list of rows, got {}",
            v.get_type()
                .name()
                .map(|n| n.to_string())
                .unwrap_or_else(|_| "?".into())
        ),
    ))
}

fn toml_table(py: Python<'_>, d: &Bound<'_, PyDict>) -> PyResult<toml::Table> {
    let mut t = toml::Table::new();
    for (k, v) in d.iter() {
        let key: String = k
            .extract()
            .map_err(|_| input_error(py, "hand", "the keys of a hand dict must be strings"))?;
        let value = toml_value(py, &key, &v)?;
        t.insert(key, value);
    }
    Ok(t)
}

/// The hand file's label (its path, or the dict's name) and text.
fn hand_source(py: Python<'_>, hand: &Bound<'_, PyAny>) -> PyResult<(String, String)> {
    if let Ok(d) = hand.cast::<PyDict>() {
        let text = toml::to_string(&toml_table(py, d)?).map_err(|e| {
            input_error(py, "hand", format!("cannot be written as a hand file: {e}"))
        })?;
        return Ok((DICT_LABEL.into(), text));
    }
    let path: PathBuf = hand.extract().map_err(|_| {
        input_error(
            py,
            "hand",
            "expected the path of a hand file (str or os.PathLike) or a dict in the hand-file form",
        )
    })?;
    let label = path.display().to_string();
    let text = std::fs::read_to_string(&path)
        .map_err(|e| Error::File {
            path: label.clone(),
            reason: format!("cannot read the file: {e}"),
        })
        .or_raise(py)?;
    Ok((label, text))
}

/// One entry of a hand linearization that differs from the exact one.
#[pyclass(frozen, module = "flightlin")]
pub struct Mismatch {
    #[pyo3(get)]
    /// "M", "K", "U", "A" or "B".
    matrix: String,
    #[pyo3(get)]
    /// Row index (from 0).
    row: usize,
    #[pyo3(get)]
    /// Column index (from 0).
    col: usize,
    #[pyo3(get)]
    /// Row name (an equation, or a state's rate for A and B).
    row_name: &'static str,
    #[pyo3(get)]
    /// Column name (a state or an input).
    col_name: &'static str,
    #[pyo3(get)]
    /// The hand entry as written.
    text: String,
    #[pyo3(get)]
    /// The hand entry's value at the first random aircraft where it differs.
    hand: f64,
    #[pyo3(get)]
    /// The exact value there.
    exact: f64,
    #[pyo3(get)]
    /// The conditions under which they differ (e.g. "when q0 != 0").
    conditions: Vec<String>,
    #[pyo3(get)]
    /// The ids of the chapter's errata (docs/errata.md) naming this entry.
    errata: Vec<&'static str>,
}

#[pymethods]
impl Mismatch {
    fn __repr__(&self) -> String {
        format!(
            "<flightlin.Mismatch {}[{}][{}] ({} row, {} column) = {:?}: {}; hand {:e}, exact {:e}>",
            self.matrix,
            self.row,
            self.col,
            self.row_name,
            self.col_name,
            self.text,
            self.conditions.join("; "),
            self.hand,
            self.exact
        )
    }
}

fn mismatches(h: &HandModel, samples: usize) -> flightlin::Result<Vec<Mismatch>> {
    let form = match h.form {
        HandForm::Longitudinal => "LON",
        HandForm::Lateral => "LAT",
    };
    Ok(verify_hand(h, samples, SEED)?
        .into_iter()
        .map(|m| Mismatch {
            errata: errata_for(&m.matrix, form, m.row_name, m.col_name),
            matrix: m.matrix,
            row: m.row,
            col: m.col,
            row_name: m.row_name,
            col_name: m.col_name,
            text: m.text,
            hand: m.user_value,
            exact: m.exact_value,
            conditions: m.conditions,
        })
        .collect())
}

/// Check a hand linearization (M, K, U or A, B of the chapter's
/// longitudinal or lateral form, each entry a number or an expression in
/// the named parameters) against the exact one at random aircraft and
/// references, as `flightlin verify --hand HAND.toml` does.
///
/// `hand` is the path of a hand file (TOML) or a dict in the same form,
/// e.g. {"form": "longitudinal", "K[1][2]": "-c1*CZ_q - m1*U0/Vref"}.
/// `samples` random aircraft per condition (20, as the command line).
/// Returns the entries that differ (an empty list: the hand model is exact
/// wherever tested). With `raise_on_mismatch`, a difference raises
/// MismatchError instead, whose message is the command line's report.
#[pyfunction]
#[pyo3(signature = (hand, *, samples = 20, raise_on_mismatch = false))]
pub fn verify(
    py: Python<'_>,
    hand: &Bound<'_, PyAny>,
    samples: usize,
    raise_on_mismatch: bool,
) -> PyResult<Vec<Mismatch>> {
    if samples == 0 {
        return Err(input_error(
            py,
            "samples",
            "at least one random aircraft per condition",
        ));
    }
    let (label, text) = hand_source(py, hand)?;
    let h = parse_hand(&label, &text).or_raise(py)?;
    let found = py.detach(|| mismatches(&h, samples)).or_raise(py)?;
    if raise_on_mismatch && !found.is_empty() {
        let (report, _) = py
            .detach(|| verify_text(&[(label, Some(text))], samples))
            .or_raise(py)?;
        return Err(to_py(py, Error::Mismatch { report }));
    }
    Ok(found)
}
