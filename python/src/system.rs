//! `System` (one linear model with its names) and `Linearization` (the
//! full model, the chapter's forms and the trim it was taken at).

use crate::convert::{complex_array, matrix};
use crate::errors::{input_error, OrRaise};
use crate::transfer::TransferFunction;
use crate::trim::Trim;
use flightlin::analysis::outputs::{default_unit, Output, StateSpace};
use flightlin::analysis::response::Control;
use flightlin::analysis::transfer::{transfer_function, Reduction};
use flightlin::io::report::NamedSystem;
use nalgebra::DMatrix;
use numpy::{Complex64, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::sync::Arc;

/// One model: the `M, K, U, A, B` (and eigenvalues) of the report and the
/// state-space model `A, B, C, D` with units of the exports.
#[derive(Debug, Clone)]
pub struct SysData {
    /// `"full"`, `"longitudinal"`, `"lateral"`, `"chapter longitudinal"`,
    /// `"chapter lateral"`.
    pub name: String,
    /// The report's system (rows, states, inputs, `M, K, U, A, B`,
    /// eigenvalues), as `--format json` writes it.
    pub ns: NamedSystem,
    /// The state-space model with outputs (`C`, `D`), as the exports write it.
    pub ss: StateSpace,
}

impl SysData {
    /// A model whose outputs are its states (`C = I`, `D = 0`): the
    /// decoupled forms, as the exports write `lon` and `lat`.
    pub fn states_as_outputs(name: &str, ns: NamedSystem) -> Self {
        let strings = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let units = |v: &[&str]| {
            v.iter()
                .map(|s| default_unit(s).to_string())
                .collect::<Vec<_>>()
        };
        let n = ns.states.len();
        let m = ns.inputs.len();
        let ss = StateSpace {
            states: strings(&ns.states),
            state_units: units(&ns.states),
            inputs: strings(&ns.inputs),
            input_units: units(&ns.inputs),
            outputs: strings(&ns.states),
            output_units: units(&ns.states),
            a: ns.a.clone(),
            b: ns.b.clone(),
            c: DMatrix::identity(n, n),
            d: DMatrix::zeros(n, m),
        };
        Self {
            name: name.into(),
            ns,
            ss,
        }
    }
}

/// The input and output names of `tf`: the command line's names and
/// aliases (`Va` or `airspeed`, `de` or `elevator`), or, for a model with
/// other signals (the 12-state model's `north`), the name as given.
fn signal_names(output: &str, input: &str) -> (String, String) {
    let o = Output::from_name(output.trim())
        .map(|o| o.name().to_string())
        .unwrap_or_else(|_| output.to_string());
    let i = Control::from_name(input)
        .map(|c| c.name().to_string())
        .unwrap_or_else(|_| input.to_string());
    (o, i)
}

/// `output(s)/input(s)` of a model.
pub fn tf_of(
    py: Python<'_>,
    ss: &StateSpace,
    output: &str,
    input: &str,
    full: bool,
) -> PyResult<TransferFunction> {
    let (o, i) = signal_names(output, input);
    let reduction = if full {
        Reduction::Full
    } else {
        Reduction::Structural
    };
    transfer_function(ss, &o, &i, reduction)
        .or_input(py)
        .map(TransferFunction::new)
}

/// A python-control `StateSpace` of a model (python-control imported here,
/// only when asked for).
fn control_ss<'py>(py: Python<'py>, d: &SysData) -> PyResult<Bound<'py, PyAny>> {
    let control = py.import("control").map_err(|e| {
        let msg = format!(
            "to_control() needs python-control, which could not be imported ({e}); install it with `pip install control`"
        );
        pyo3::exceptions::PyImportError::new_err(msg)
    })?;
    let kw = PyDict::new(py);
    kw.set_item("states", PyList::new(py, &d.ss.states)?)?;
    kw.set_item("inputs", PyList::new(py, &d.ss.inputs)?)?;
    kw.set_item("outputs", PyList::new(py, &d.ss.outputs)?)?;
    kw.set_item("name", d.name.replace(' ', "_"))?;
    control.getattr("ss")?.call(
        (
            matrix(py, &d.ns.a),
            matrix(py, &d.ns.b),
            matrix(py, &d.ss.c),
            matrix(py, &d.ss.d),
        ),
        Some(&kw),
    )
}

fn shape(m: &DMatrix<f64>) -> String {
    format!("{}x{}", m.nrows(), m.ncols())
}

/// A linear model `M x' + K x = U u`, `x' = A x + B u`, `y = C x + D u`
/// with the names of its equations (rows of M, K, U), states, inputs and
/// outputs. Every matrix is a new float64 numpy array on each access (a
/// copy: changing it changes nothing here). The full model is dimensional
/// (SI: m/s, rad/s, rad); the chapter's forms are in the chapter's
/// variables and scaling (docs/commands.md).
#[pyclass(frozen, module = "flightlin")]
pub struct System {
    pub(crate) data: Arc<SysData>,
}

impl System {
    pub fn new(data: SysData) -> Self {
        Self {
            data: Arc::new(data),
        }
    }
}

#[pymethods]
impl System {
    /// The model's name: "full", "longitudinal", "lateral", "chapter
    /// longitudinal" or "chapter lateral".
    #[getter]
    fn name(&self) -> String {
        self.data.name.clone()
    }

    /// Equation names, the rows of M, K and U (e.g. X, Z, M, kin_q).
    #[getter]
    fn rows(&self) -> Vec<String> {
        self.data.ns.rows.iter().map(|s| s.to_string()).collect()
    }

    /// State names, the columns of M, K, A, C and the rows of A, B.
    #[getter]
    fn states(&self) -> Vec<String> {
        self.data.ss.states.clone()
    }

    /// Input names, the columns of U, B and D.
    #[getter]
    fn inputs(&self) -> Vec<String> {
        self.data.ss.inputs.clone()
    }

    /// Output names, the rows of C and D.
    #[getter]
    fn outputs(&self) -> Vec<String> {
        self.data.ss.outputs.clone()
    }

    /// The unit of each state (m/s, rad/s, rad, m; 1 for the chapter's u).
    #[getter]
    fn state_units(&self) -> Vec<String> {
        self.data.ss.state_units.clone()
    }

    /// The unit of each input (1 for the throttle fraction dT, rad).
    #[getter]
    fn input_units(&self) -> Vec<String> {
        self.data.ss.input_units.clone()
    }

    /// The unit of each output.
    #[getter]
    fn output_units(&self) -> Vec<String> {
        self.data.ss.output_units.clone()
    }

    /// M = dF/dx' (rows x states), float64.
    #[getter(M)]
    fn m<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.data.ns.m)
    }

    /// K = dF/dx (rows x states), float64.
    #[getter(K)]
    fn k<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.data.ns.k)
    }

    /// U = -dF/du (rows x inputs), float64.
    #[getter(U)]
    fn u<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.data.ns.u)
    }

    /// A = -M^-1 K (states x states), float64.
    #[getter(A)]
    fn a<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.data.ns.a)
    }

    /// B = M^-1 U (states x inputs), float64.
    #[getter(B)]
    fn b<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.data.ns.b)
    }

    /// C (outputs x states), float64: the exact linearization of the
    /// outputs (the identity for a model whose outputs are its states).
    #[getter(C)]
    fn c<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.data.ss.c)
    }

    /// D (outputs x inputs), float64.
    #[getter(D)]
    fn d<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.data.ss.d)
    }

    /// The eigenvalues of A (1/s), complex128, complex pairs as exact
    /// conjugates, in the order of `--format json`.
    #[getter]
    fn eigenvalues<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<Complex64>> {
        complex_array(py, &self.data.ns.eigenvalues)
    }

    /// The model as a python-control StateSpace (A, B, C, D with the state,
    /// input and output names); python-control is imported only here.
    fn to_control<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        control_ss(py, &self.data)
    }

    /// The transfer function output(s)/input(s) of this model. Names as on
    /// the command line (`q`, `de`; aliases such as `airspeed`, `elevator`
    /// too). States the input cannot reach or the output cannot see are
    /// removed unless `full` (their modes cancel exactly).
    #[pyo3(signature = (output, input, *, full = false))]
    fn tf(
        &self,
        py: Python<'_>,
        output: &str,
        input: &str,
        full: bool,
    ) -> PyResult<TransferFunction> {
        tf_of(py, &self.data.ss, output, input, full)
    }

    fn __repr__(&self) -> String {
        let d = &self.data;
        format!(
            "<flightlin.System {:?}: states {}, inputs {}, outputs {} (A {})>",
            d.name,
            d.ss.states.join(" "),
            d.ss.inputs.join(" "),
            d.ss.outputs.len(),
            shape(&d.ns.a)
        )
    }
}

/// A linearization: the full model (its matrices are this object's own
/// attributes: A, B, C, D, M, K, U, states, inputs, outputs, eigenvalues)
/// and, when the reference decouples, the chapter's exact longitudinal and
/// lateral forms and its printed ones. Made by Aircraft.linearize() or
/// Trim.linearize().
#[pyclass(frozen, module = "flightlin")]
pub struct Linearization {
    pub(crate) full: Py<System>,
    pub(crate) longitudinal: Option<Py<System>>,
    pub(crate) lateral: Option<Py<System>>,
    pub(crate) chapter: Option<(Py<System>, Py<System>)>,
    pub(crate) trim: Option<Py<Trim>>,
    pub(crate) aircraft: String,
    pub(crate) model: &'static str,
    pub(crate) max_coupling: Option<f64>,
    pub(crate) text: Option<String>,
}

/// What a linearization holds, before it becomes a Python object.
pub struct LinParts {
    pub full: SysData,
    pub longitudinal: Option<SysData>,
    pub lateral: Option<SysData>,
    pub chapter: Option<(SysData, SysData)>,
    pub aircraft: String,
    pub model: &'static str,
    pub max_coupling: Option<f64>,
    pub text: Option<String>,
}

impl LinParts {
    pub fn into_py(self, py: Python<'_>, trim: Option<Py<Trim>>) -> PyResult<Linearization> {
        let sys = |d: SysData| Py::new(py, System::new(d));
        Ok(Linearization {
            full: sys(self.full)?,
            longitudinal: self.longitudinal.map(sys).transpose()?,
            lateral: self.lateral.map(sys).transpose()?,
            chapter: match self.chapter {
                Some((a, b)) => Some((sys(a)?, sys(b)?)),
                None => None,
            },
            trim,
            aircraft: self.aircraft,
            model: self.model,
            max_coupling: self.max_coupling,
            text: self.text,
        })
    }
}

impl Linearization {
    fn d(&self) -> &SysData {
        &self.full.get().data
    }
}

#[pymethods]
impl Linearization {
    /// The full model as a System (its attributes are also this object's).
    #[getter]
    fn full(&self, py: Python<'_>) -> Py<System> {
        self.full.clone_ref(py)
    }

    /// The chapter's exact longitudinal form (2.101) (rows X Z M kin_q,
    /// states u alpha q theta, inputs dT de; chapter scaling), or None when
    /// the reference does not decouple (and for the 12-state model).
    #[getter]
    fn longitudinal(&self, py: Python<'_>) -> Option<Py<System>> {
        self.longitudinal.as_ref().map(|s| s.clone_ref(py))
    }

    /// The chapter's exact lateral-directional form (2.108) (rows Y L N
    /// kin_p kin_r, states beta p r phi psi, inputs da dr), or None when
    /// the reference does not decouple.
    #[getter]
    fn lateral(&self, py: Python<'_>) -> Option<Py<System>> {
        self.lateral.as_ref().map(|s| s.clone_ref(py))
    }

    /// The chapter's printed forms (2.104), (2.111) as
    /// {"longitudinal": System, "lateral": System}, or None when the
    /// reference does not decouple.
    #[getter]
    fn chapter<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        match &self.chapter {
            None => Ok(None),
            Some((lon, lat)) => {
                let d = PyDict::new(py);
                d.set_item("longitudinal", lon.clone_ref(py))?;
                d.set_item("lateral", lat.clone_ref(py))?;
                Ok(Some(d))
            }
        }
    }

    /// True when the reference decouples (every longitudinal-lateral
    /// coupling entry of M, K, U in the chapter's scaling below 1e-12).
    #[getter]
    fn decouples(&self) -> bool {
        self.longitudinal.is_some()
    }

    /// The largest longitudinal-lateral coupling entry in the chapter's
    /// scaling (None for the 12-state model).
    #[getter]
    fn max_coupling(&self) -> Option<f64> {
        self.max_coupling
    }

    /// The trim this linearization was taken at (a nonlinear aircraft), or
    /// None (a derivative aircraft, linearized at its file's reference).
    #[getter]
    fn trim(&self, py: Python<'_>) -> Option<Py<Trim>> {
        self.trim.as_ref().map(|t| t.clone_ref(py))
    }

    /// The aircraft's name.
    #[getter]
    fn aircraft(&self) -> String {
        self.aircraft.clone()
    }

    /// "9-state" or "12-state" (north, east, down position added).
    #[getter]
    fn model(&self) -> &'static str {
        self.model
    }

    /// Equation names of the full model, the rows of M, K, U.
    #[getter]
    fn rows(&self) -> Vec<String> {
        self.d().ns.rows.iter().map(|s| s.to_string()).collect()
    }

    /// State names of the full model (U V W p q r phi theta psi, and north
    /// east down for the 12-state model).
    #[getter]
    fn states(&self) -> Vec<String> {
        self.d().ss.states.clone()
    }

    /// Input names (dT de da dr).
    #[getter]
    fn inputs(&self) -> Vec<String> {
        self.d().ss.inputs.clone()
    }

    /// Output names, the rows of C and D (all sixteen of --outputs unless
    /// chosen: Va alpha beta gamma hdot nz ny and the states; the states
    /// for the 12-state model).
    #[getter]
    fn outputs(&self) -> Vec<String> {
        self.d().ss.outputs.clone()
    }

    /// M = dF/dx' of the full model, float64.
    #[getter(M)]
    fn m<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.d().ns.m)
    }

    /// K = dF/dx of the full model, float64.
    #[getter(K)]
    fn k<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.d().ns.k)
    }

    /// U = -dF/du of the full model, float64.
    #[getter(U)]
    fn u<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.d().ns.u)
    }

    /// A = -M^-1 K of the full model (1/s), float64.
    #[getter(A)]
    fn a<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.d().ns.a)
    }

    /// B = M^-1 U of the full model, float64.
    #[getter(B)]
    fn b<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.d().ns.b)
    }

    /// C of the outputs, float64.
    #[getter(C)]
    fn c<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.d().ss.c)
    }

    /// D of the outputs, float64.
    #[getter(D)]
    fn d_<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.d().ss.d)
    }

    /// The eigenvalues of the full A (1/s), complex128.
    #[getter]
    fn eigenvalues<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<Complex64>> {
        complex_array(py, &self.d().ns.eigenvalues)
    }

    /// The full model as a python-control StateSpace with state, input and
    /// output names (python-control is imported only here).
    fn to_control<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        control_ss(py, self.d())
    }

    /// The transfer function output(s)/input(s) of the full model (as
    /// `flightlin tf`); see System.tf.
    #[pyo3(signature = (output, input, *, full = false))]
    fn tf(
        &self,
        py: Python<'_>,
        output: &str,
        input: &str,
        full: bool,
    ) -> PyResult<TransferFunction> {
        tf_of(py, &self.d().ss, output, input, full)
    }

    /// The text report of `flightlin linearize` for a derivative aircraft;
    /// a short description otherwise.
    fn __str__(&self) -> String {
        match &self.text {
            Some(t) => t.clone(),
            None => self.__repr__(),
        }
    }

    fn __repr__(&self) -> String {
        format!(
            "<flightlin.Linearization of {:?}: {} model, {} outputs, {}>",
            self.aircraft,
            self.model,
            self.d().ss.outputs.len(),
            if self.longitudinal.is_some() {
                "decouples"
            } else {
                "does not decouple"
            }
        )
    }
}

/// `outputs=` as the command line's `--outputs`: names (or aliases), or
/// None for all sixteen.
pub fn parse_outputs(py: Python<'_>, outputs: Option<Vec<String>>) -> PyResult<Vec<Output>> {
    match outputs {
        None => Ok(Output::ALL.to_vec()),
        Some(v) if v.is_empty() => Err(input_error(
            py,
            "outputs",
            "an empty list of outputs; give None for all sixteen",
        )),
        Some(v) => v
            .iter()
            .map(|s| Output::from_name(s.trim()).or_input(py))
            .collect(),
    }
}
