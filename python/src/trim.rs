//! `Trim` and the linearizations of a nonlinear aircraft at a trim, by the
//! library functions `flightlin linearize NONLINEAR.toml` calls.

use crate::errors::{input_error, OrRaise};
use crate::system::{parse_outputs, LinParts, Linearization, SysData};
use flightlin::aero::buildup::NonlinearAircraft;
use flightlin::aero::flight_model::FlightModel;
use flightlin::analysis::chapter::{
    decouples, max_coupling, project_lateral, project_longitudinal, ChapterScaling, LAT_ROWS,
    LON_ROWS,
};
use flightlin::analysis::extract::derivative_aircraft;
use flightlin::analysis::outputs::{aircraft_model, Output, StateSpace};
use flightlin::analysis::position::{linearize12, state12};
use flightlin::analysis::trim::{trim, FlightCondition, TrimOptions, TrimResult};
use flightlin::cli::flight::{check_speed, describe, trim_text, NAV_ROWS};
use flightlin::io::report::{linearize_report, NamedSystem};
use flightlin::model::equations::{row, state};
use flightlin::Result;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Arc;

/// Trim at `cond` as `flightlin trim` does (the airspeed checked first).
pub fn trim_at(ac: &NonlinearAircraft<FlightModel>, cond: &FlightCondition) -> Result<TrimResult> {
    check_speed(ac, cond)?;
    trim(ac, cond, &TrimOptions::default())
}

/// The 9-state linearization at a trim, as `flightlin linearize
/// NONLINEAR.toml --format json` computes it (full M, K, U, A, B; the
/// projected forms when the trim decouples), with the outputs' C and D of
/// the nonlinear model there and the chapter's printed forms of its
/// derivative aircraft (which the text view prints).
pub fn linearize9(
    ac: &NonlinearAircraft<FlightModel>,
    t: &TrimResult,
    which: &[Output],
) -> Result<LinParts> {
    let mut lin = t.linearize(ac)?;
    // the model's own input names, as the CLI's JSON gives them
    lin.inputs = ac.aero.input_names();
    let da = derivative_aircraft(ac, t)?;
    let sc = ChapterScaling::of(&da);
    let dec = decouples(&lin, &sc);
    let mut ss = aircraft_model(&ac.in_air(t.air), &t.state, &t.controls, which)?;
    ss.inputs = lin.inputs.iter().map(|s| s.to_string()).collect();
    let full = SysData {
        name: "full".into(),
        ns: NamedSystem::new(&lin, row::NAMES),
        ss,
    };
    let (longitudinal, lateral, chapter) = if dec {
        let lon = project_longitudinal(&lin, &sc)?;
        let lat = project_lateral(&lin, &sc)?;
        let lon = NamedSystem::new(&lon, LON_ROWS.map(|i| row::NAMES[i]));
        let lat = NamedSystem::new(&lat, LAT_ROWS.map(|i| row::NAMES[i]));
        let chapter = linearize_report(&da)?.decoupled.map(|d| {
            (
                SysData::states_as_outputs("chapter longitudinal", d.chapter_longitudinal),
                SysData::states_as_outputs("chapter lateral", d.chapter_lateral),
            )
        });
        (
            Some(SysData::states_as_outputs("longitudinal", lon)),
            Some(SysData::states_as_outputs("lateral", lat)),
            chapter,
        )
    } else {
        (None, None, None)
    };
    Ok(LinParts {
        full,
        longitudinal,
        lateral,
        chapter,
        aircraft: ac.name.clone(),
        model: "9-state",
        max_coupling: Some(max_coupling(&lin, &sc)),
        text: None,
    })
}

/// The 12-state linearization at a trim, as `flightlin linearize
/// NONLINEAR.toml --twelve-state` computes it (position north 0, east 0,
/// down minus the altitude); its outputs are its twelve states.
pub fn linearize12_parts(ac: &NonlinearAircraft<FlightModel>, t: &TrimResult) -> Result<LinParts> {
    let mut l = linearize12(ac, &state12(&t.state, 0.0, 0.0, t.altitude), &t.controls)?;
    l.inputs = ac.aero.input_names();
    let full = SysData {
        name: "full".into(),
        ns: NamedSystem::new(&l, NAV_ROWS),
        ss: StateSpace::from_linearization(&l),
    };
    Ok(LinParts {
        full,
        longitudinal: None,
        lateral: None,
        chapter: None,
        aircraft: ac.name.clone(),
        model: "12-state",
        max_coupling: None,
        text: None,
    })
}

/// The linearization at a trim held by `trim` (a `Trim` object).
pub fn linearize_trim(
    py: Python<'_>,
    trim: Py<Trim>,
    twelve_state: bool,
    outputs: Option<Vec<String>>,
) -> PyResult<Linearization> {
    let t = trim.get();
    let parts = if twelve_state {
        if outputs.is_some() {
            return Err(input_error(
                py,
                "outputs",
                "the 12-state model's outputs are its twelve states; outputs= applies to the 9-state model",
            ));
        }
        linearize12_parts(&t.ac, &t.t)
    } else {
        let which = parse_outputs(py, outputs)?;
        linearize9(&t.ac, &t.t, &which)
    }
    .or_raise(py)?;
    parts.into_py(py, Some(trim))
}

/// A trimmed flight condition of a nonlinear aircraft (Aircraft.trim()):
/// the state and controls by name, alpha, beta, the residual of every
/// equation, the iterations. `str()` of it is the command line's text view
/// of `flightlin trim`.
#[pyclass(frozen, module = "flightlin")]
pub struct Trim {
    pub(crate) ac: Arc<NonlinearAircraft<FlightModel>>,
    pub(crate) t: TrimResult,
}

#[pymethods]
impl Trim {
    /// The trimmed state by name: U, V, W (m/s), p, q, r (rad/s), phi,
    /// theta, psi (rad), body axes.
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (i, n) in state::NAMES.iter().enumerate() {
            d.set_item(*n, self.t.state[i])?;
        }
        Ok(d)
    }

    /// The trimmed controls by name, as `flightlin trim --format json`
    /// names them: dT (throttle fraction, 0 to 1), de, da, dr (rad) of a
    /// build-up; thrust-input-N (N per engine), fcs/elevator-cmd-norm,
    /// fcs/aileron-cmd-norm, fcs/rudder-cmd-norm (JSBSim's commands, -1 to
    /// 1) of a JSBSim aircraft.
    #[getter]
    fn controls<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (i, n) in self.ac.aero.input_names().iter().enumerate() {
            d.set_item(*n, self.t.controls[i])?;
        }
        Ok(d)
    }

    /// Angle of attack (rad).
    #[getter]
    fn alpha(&self) -> f64 {
        self.t.alpha
    }

    /// Sideslip angle (rad).
    #[getter]
    fn beta(&self) -> f64 {
        self.t.beta
    }

    /// Airspeed (m/s).
    #[getter]
    fn airspeed(&self) -> f64 {
        self.t.airspeed
    }

    /// Altitude (m).
    #[getter]
    fn altitude(&self) -> f64 {
        self.t.altitude
    }

    /// Air density there (kg/m^3, ISA).
    #[getter]
    fn rho(&self) -> f64 {
        self.t.rho
    }

    /// The residual of every equation by name, scaled to accelerations
    /// (m/s^2, rad/s^2) and rates (rad/s, m/s) as the command line prints
    /// them; converged when the largest is below 1e-12.
    #[getter]
    fn residuals<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (n, _, v) in self.t.residual.iter() {
            d.set_item(n, v)?;
        }
        Ok(d)
    }

    /// The largest absolute scaled residual.
    #[getter]
    fn max_residual(&self) -> f64 {
        self.t.max_residual
    }

    /// Newton iterations made.
    #[getter]
    fn iterations(&self) -> usize {
        self.t.iterations
    }

    /// The names of the controls at a limit.
    #[getter]
    fn controls_at_limit(&self) -> Vec<&'static str> {
        let names = self.ac.aero.input_names();
        (0..names.len())
            .filter(|&i| self.t.at_limit[i])
            .map(|i| names[i])
            .collect()
    }

    /// False for a frozen-time reference (a pull-up or push-over, theta' !=
    /// 0), which is not an equilibrium.
    #[getter]
    fn steady(&self) -> bool {
        self.t.steady
    }

    /// The flight condition in words, numbers lossless (the JSON's
    /// "condition").
    #[getter]
    fn condition(&self) -> String {
        describe(&self.t.condition)
    }

    /// The chapter's reference quantities: V0, U0, V0_side, W0 (m/s), q0
    /// (rad/s), theta0 (rad).
    #[getter]
    fn reference<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let r = &self.t.reference;
        let d = PyDict::new(py);
        for (k, v) in [
            ("V0", r.speed),
            ("U0", r.u0),
            ("V0_side", r.v0),
            ("W0", r.w0),
            ("q0", r.q0),
            ("theta0", r.theta0),
        ] {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    /// Notes on one-sided derivatives at this point (table breakpoints,
    /// the tropopause); empty when all are two-sided.
    #[getter]
    fn one_sided(&self) -> Vec<String> {
        self.t.one_sided.clone()
    }

    /// Linearize at this trim (as `flightlin linearize NONLINEAR.toml` with
    /// the same condition): the 9-state model with the outputs `outputs`
    /// (all sixteen when None), or with `twelve_state` the 12-state model.
    #[pyo3(signature = (*, twelve_state = false, outputs = None))]
    fn linearize(
        slf: Bound<'_, Self>,
        twelve_state: bool,
        outputs: Option<Vec<String>>,
    ) -> PyResult<Linearization> {
        linearize_trim(slf.py(), slf.unbind(), twelve_state, outputs)
    }

    /// The command line's text view of the trim.
    fn __str__(&self) -> String {
        trim_text(&self.ac, &self.t)
    }

    fn __repr__(&self) -> String {
        format!(
            "<flightlin.Trim of {:?}: {}, alpha = {} rad, {} iterations>",
            self.ac.name,
            describe(&self.t.condition),
            self.t.alpha,
            self.t.iterations
        )
    }
}
