//! `Aircraft`, `load` and `default_aircraft`: every kind of aircraft file
//! (derivative, build-up, JSBSim) and what the command line does with
//! them.

use crate::errors::{input_error, labelled, OrRaise};
use crate::modes::Mode;
use crate::system::{parse_outputs, LinParts, Linearization, SysData};
use crate::transfer::TransferFunction;
use crate::trim::{linearize12_parts, linearize9, trim_at, Trim};
use flightlin::aero::buildup::NonlinearAircraft;
use flightlin::aero::flight_model::FlightModel;
use flightlin::aero::stability_derivatives::DerivativeAircraft;
use flightlin::analysis::extract::derivative_aircraft;
use flightlin::analysis::handling::{AircraftClass, Category};
use flightlin::analysis::outputs::derivative_aircraft_model;
use flightlin::analysis::trim::{trim, FlightCondition, TrimOptions};
use flightlin::cli::flight::{is_nonlinear_file, load_nonlinear, FlightArgs};
use flightlin::cli::modes::{modes_report, twelve_state_report};
use flightlin::io::aircraft_file::{self, DEFAULT_AIRCRAFT_SOURCE};
use flightlin::io::jsbsim::{is_jsbsim_file, load_with, Options};
use flightlin::io::report::linearize_report;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::sync::Arc;

/// The two kinds of aircraft.
pub enum Kind {
    /// The chapter's model: derivatives at the reference of the file.
    Derivative(Arc<DerivativeAircraft>),
    /// A coefficient build-up or a JSBSim aircraft, trimmed at a flight
    /// condition first.
    Nonlinear(Arc<NonlinearAircraft<FlightModel>>),
}

/// The flight-condition arguments of a call, as the command line's options.
#[derive(Default)]
pub struct Condition {
    pub speed: Option<f64>,
    pub altitude: Option<f64>,
    pub gamma: Option<f64>,
    pub turn_rate: Option<f64>,
    pub bank: Option<f64>,
    pub load_factor: Option<f64>,
    pub pull_up: Option<f64>,
    pub sideslip: Option<f64>,
    pub zero_sideslip: bool,
    pub twelve_state: bool,
}

impl Condition {
    /// The command line's options of the same values (`--altitude`
    /// defaulting to 0 as there).
    fn args(&self) -> FlightArgs {
        FlightArgs {
            speed: self.speed,
            altitude: self.altitude.unwrap_or(0.0),
            gamma: self.gamma,
            turn_rate: self.turn_rate,
            bank: self.bank,
            load_factor: self.load_factor,
            pull_up: self.pull_up,
            sideslip: self.sideslip,
            zero_sideslip: self.zero_sideslip,
            twelve_state: self.twelve_state,
            density: None,
        }
    }

    /// The flight condition, checked as the command line checks its
    /// options (two manoeuvres at once, a missing speed: InputError; a
    /// value out of range: OutOfRangeError).
    fn flight(&self, py: Python<'_>) -> PyResult<FlightCondition> {
        self.args().condition().or_input(py)
    }

    /// Refuse a flight condition for a derivative aircraft, as `flightlin
    /// linearize` does.
    fn refuse(&self, py: Python<'_>) -> PyResult<()> {
        if self.args().any() {
            return Err(input_error(
                py,
                "--speed",
                "a derivative aircraft is linearized at the reference of its file; flight-condition options are for nonlinear aircraft",
            ));
        }
        Ok(())
    }

    /// Refuse a flight condition for a derivative aircraft, as `flightlin
    /// modes` does (its message).
    fn refuse_modes(&self, py: Python<'_>) -> PyResult<()> {
        if self.args().any() {
            return Err(input_error(
                py,
                "--speed",
                "flight-condition options are for nonlinear aircraft; a derivative aircraft has its reference in the file",
            ));
        }
        Ok(())
    }
}

/// An aircraft: a derivative aircraft (the chapter's model, linearized at
/// the reference of its file, e.g. aircraft/navion.toml) or a nonlinear
/// aircraft (a coefficient build-up such as aircraft/trainer.toml, or a
/// JSBSim aircraft .xml, trimmed at a flight condition first). Made by
/// flightlin.load() or flightlin.default_aircraft().
///
/// Flight conditions are in SI units and radians, named as the command
/// line's options (speed= is --speed, turn_rate= is --turn-rate, ...); at
/// most one manoeuvre (turn_rate, bank, load_factor, pull_up, sideslip) at
/// a time, gamma only with straight flight. Error messages are the command
/// line's and so name its options.
#[pyclass(frozen, module = "flightlin")]
pub struct Aircraft {
    kind: Kind,
    source: String,
}

impl Aircraft {
    fn nonlinear(
        &self,
        py: Python<'_>,
        what: &str,
    ) -> PyResult<&Arc<NonlinearAircraft<FlightModel>>> {
        match &self.kind {
            Kind::Nonlinear(ac) => Ok(ac),
            Kind::Derivative(_) => Err(input_error(
                py,
                "aircraft",
                format!(
                    "`{what}` is for a nonlinear aircraft (a coefficient build-up such as aircraft/trainer.toml); {} is a derivative aircraft, whose reference is in its file",
                    self.source
                ),
            )),
        }
    }

    /// The linearization of a derivative aircraft at its reference, as
    /// `flightlin linearize FILE --format json` (M, K, U, A, B, the
    /// decoupled and printed forms) and the exports (C, D of the outputs).
    fn linearize_derivative(
        &self,
        py: Python<'_>,
        ac: &DerivativeAircraft,
        outputs: Option<Vec<String>>,
    ) -> PyResult<LinParts> {
        let which = parse_outputs(py, outputs)?;
        let label = |e| labelled(py, e, &self.source);
        let rep = linearize_report(ac).map_err(label)?;
        let ss = derivative_aircraft_model(ac, &which).map_err(label)?;
        let text = rep.to_text();
        let (longitudinal, lateral, chapter) = match rep.decoupled {
            Some(d) => (
                Some(SysData::states_as_outputs("longitudinal", d.longitudinal)),
                Some(SysData::states_as_outputs("lateral", d.lateral)),
                Some((
                    SysData::states_as_outputs("chapter longitudinal", d.chapter_longitudinal),
                    SysData::states_as_outputs("chapter lateral", d.chapter_lateral),
                )),
            ),
            None => (None, None, None),
        };
        Ok(LinParts {
            full: SysData {
                name: "full".into(),
                ns: rep.full,
                ss,
            },
            longitudinal,
            lateral,
            chapter,
            aircraft: rep.aircraft,
            model: "9-state",
            max_coupling: Some(rep.max_coupling),
            text: Some(text),
        })
    }

    fn linearize_impl(
        &self,
        py: Python<'_>,
        c: Condition,
        outputs: Option<Vec<String>>,
    ) -> PyResult<Linearization> {
        match &self.kind {
            Kind::Derivative(ac) => {
                c.refuse(py)?;
                self.linearize_derivative(py, ac, outputs)?
                    .into_py(py, None)
            }
            Kind::Nonlinear(ac) => {
                let cond = c.flight(py)?;
                let which = if c.twelve_state {
                    if outputs.is_some() {
                        return Err(input_error(
                            py,
                            "outputs",
                            "the 12-state model's outputs are its twelve states; outputs= applies to the 9-state model",
                        ));
                    }
                    None
                } else {
                    Some(parse_outputs(py, outputs)?)
                };
                let t = py.detach(|| trim_at(ac, &cond)).or_raise(py)?;
                let parts = match &which {
                    None => linearize12_parts(ac, &t),
                    Some(w) => linearize9(ac, &t, w),
                }
                .or_raise(py)?;
                let trim = Py::new(py, Trim { ac: ac.clone(), t })?;
                parts.into_py(py, Some(trim))
            }
        }
    }
}

/// Read a condition's keyword arguments into a [`Condition`].
macro_rules! condition {
    ($speed:expr, $altitude:expr, $gamma:expr, $turn_rate:expr, $bank:expr, $load_factor:expr,
     $pull_up:expr, $sideslip:expr, $zero_sideslip:expr, $twelve_state:expr) => {
        Condition {
            speed: $speed,
            altitude: $altitude,
            gamma: $gamma,
            turn_rate: $turn_rate,
            bank: $bank,
            load_factor: $load_factor,
            pull_up: $pull_up,
            sideslip: $sideslip,
            zero_sideslip: $zero_sideslip,
            twelve_state: $twelve_state,
        }
    };
}

#[pymethods]
impl Aircraft {
    /// The aircraft's name.
    #[getter]
    fn name(&self) -> String {
        match &self.kind {
            Kind::Derivative(ac) => ac.name.clone(),
            Kind::Nonlinear(ac) => ac.name.clone(),
        }
    }

    /// "derivative" or "nonlinear".
    #[getter]
    fn kind(&self) -> &'static str {
        match &self.kind {
            Kind::Derivative(_) => "derivative",
            Kind::Nonlinear(_) => "nonlinear",
        }
    }

    /// The file it was read from ("aircraft/navion.toml" for the built-in
    /// default aircraft).
    #[getter]
    fn source(&self) -> String {
        self.source.clone()
    }

    /// Linearize: a derivative aircraft at its file's reference (no flight
    /// condition may be given), a nonlinear aircraft at the trim of the
    /// condition (speed required; straight and level unless one manoeuvre
    /// is given). Returns the full 9-state model (or with `twelve_state`
    /// the 12-state model, position added) with the outputs `outputs` (as
    /// --outputs: Va, alpha, beta, gamma, hdot, nz, ny or a state; all
    /// sixteen when None), and the chapter's forms when the reference
    /// decouples. Every matrix equals `flightlin linearize --format json`
    /// (C, D: `--format csv`) bit for bit.
    #[pyo3(signature = (speed = None, altitude = None, *, gamma = None, turn_rate = None,
        bank = None, load_factor = None, pull_up = None, sideslip = None,
        zero_sideslip = false, twelve_state = false, outputs = None))]
    fn linearize(
        &self,
        py: Python<'_>,
        speed: Option<f64>,
        altitude: Option<f64>,
        gamma: Option<f64>,
        turn_rate: Option<f64>,
        bank: Option<f64>,
        load_factor: Option<f64>,
        pull_up: Option<f64>,
        sideslip: Option<f64>,
        zero_sideslip: bool,
        twelve_state: bool,
        outputs: Option<Vec<String>>,
    ) -> PyResult<Linearization> {
        let c = condition!(
            speed,
            altitude,
            gamma,
            turn_rate,
            bank,
            load_factor,
            pull_up,
            sideslip,
            zero_sideslip,
            twelve_state
        );
        self.linearize_impl(py, c, outputs)
    }

    /// Trim a nonlinear aircraft at airspeed `speed` (m/s) and altitude
    /// `altitude` (m, ISA), straight and level unless a climb (gamma, rad)
    /// or one manoeuvre is given: a coordinated level turn by turn_rate
    /// (rad/s), bank (rad) or load_factor (zero lateral force, or
    /// zero_sideslip), a pull-up or push-over at load factor pull_up (a
    /// frozen-time reference), a steady-heading sideslip (rad). As
    /// `flightlin trim`.
    #[pyo3(signature = (speed, altitude, *, gamma = None, turn_rate = None, bank = None,
        load_factor = None, pull_up = None, sideslip = None, zero_sideslip = false))]
    fn trim(
        &self,
        py: Python<'_>,
        speed: f64,
        altitude: f64,
        gamma: Option<f64>,
        turn_rate: Option<f64>,
        bank: Option<f64>,
        load_factor: Option<f64>,
        pull_up: Option<f64>,
        sideslip: Option<f64>,
        zero_sideslip: bool,
    ) -> PyResult<Trim> {
        let ac = self.nonlinear(py, "trim")?;
        let c = condition!(
            Some(speed),
            Some(altitude),
            gamma,
            turn_rate,
            bank,
            load_factor,
            pull_up,
            sideslip,
            zero_sideslip,
            false
        );
        let cond = c.flight(py)?;
        let t = py.detach(|| trim_at(ac, &cond)).or_raise(py)?;
        Ok(Trim { ac: ac.clone(), t })
    }

    /// The modes of motion, named by their physics, as `flightlin modes
    /// --format json`: those of the chapter's decoupled forms, longitudinal
    /// then lateral (a nonlinear aircraft: of its derivative aircraft at the
    /// trim of the condition, which has the same A and B), or with
    /// `twelve_state` those of the 12-state model at the trim (with the
    /// height and position modes).
    #[pyo3(signature = (speed = None, altitude = None, *, gamma = None, turn_rate = None,
        bank = None, load_factor = None, pull_up = None, sideslip = None,
        zero_sideslip = false, twelve_state = false))]
    fn modes(
        &self,
        py: Python<'_>,
        speed: Option<f64>,
        altitude: Option<f64>,
        gamma: Option<f64>,
        turn_rate: Option<f64>,
        bank: Option<f64>,
        load_factor: Option<f64>,
        pull_up: Option<f64>,
        sideslip: Option<f64>,
        zero_sideslip: bool,
        twelve_state: bool,
    ) -> PyResult<Vec<Mode>> {
        let c = condition!(
            speed,
            altitude,
            gamma,
            turn_rate,
            bank,
            load_factor,
            pull_up,
            sideslip,
            zero_sideslip,
            twelve_state
        );
        let groups = match &self.kind {
            Kind::Derivative(ac) => {
                c.refuse_modes(py)?;
                let r = modes_report(ac, AircraftClass::I, Category::B).or_raise(py)?;
                vec![("longitudinal", r.longitudinal), ("lateral", r.lateral)]
            }
            Kind::Nonlinear(ac) => {
                let cond = c.flight(py)?;
                if twelve_state {
                    let r = py.detach(|| twelve_state_report(ac, &cond)).or_raise(py)?;
                    vec![
                        ("longitudinal", r.modes.longitudinal),
                        ("lateral", r.modes.lateral),
                        ("position", r.modes.position),
                    ]
                } else {
                    // as `flightlin modes NONLINEAR.toml --speed V ...`
                    let r = py
                        .detach(|| {
                            let t = trim(ac, &cond, &TrimOptions::default())?;
                            let da = derivative_aircraft(ac, &t)?;
                            modes_report(&da, AircraftClass::I, Category::B)
                        })
                        .or_raise(py)?;
                    vec![("longitudinal", r.longitudinal), ("lateral", r.lateral)]
                }
            }
        };
        Ok(groups
            .into_iter()
            .flat_map(|(g, ms)| ms.into_iter().map(move |m| Mode::new(m, g)))
            .collect())
    }

    /// The transfer function output(s)/input(s) of the full model, as
    /// `flightlin tf FILE --output OUTPUT --input INPUT [--full]`: outputs
    /// Va, alpha, beta, gamma, hdot, nz, ny or a state, inputs dT, de, da,
    /// dr (or throttle, elevator, aileron, rudder). A nonlinear aircraft is
    /// trimmed first at the condition (the command line's `tf` takes
    /// derivative aircraft only).
    #[pyo3(signature = (output, input, *, full = false, speed = None, altitude = None,
        gamma = None, turn_rate = None, bank = None, load_factor = None, pull_up = None,
        sideslip = None, zero_sideslip = false))]
    fn tf(
        &self,
        py: Python<'_>,
        output: &str,
        input: &str,
        full: bool,
        speed: Option<f64>,
        altitude: Option<f64>,
        gamma: Option<f64>,
        turn_rate: Option<f64>,
        bank: Option<f64>,
        load_factor: Option<f64>,
        pull_up: Option<f64>,
        sideslip: Option<f64>,
        zero_sideslip: bool,
    ) -> PyResult<TransferFunction> {
        let c = condition!(
            speed,
            altitude,
            gamma,
            turn_rate,
            bank,
            load_factor,
            pull_up,
            sideslip,
            zero_sideslip,
            false
        );
        let lin = self.linearize_impl(py, c, None)?;
        crate::system::tf_of(py, &lin.full.get().data.ss, output, input, full)
    }

    /// Trim and linearize every point of the grid speed x altitude in
    /// parallel (the GIL released), as `flightlin sweep FILE --speed
    /// START:STOP:COUNT --altitude START:STOP:COUNT [--cold]`: each range is
    /// (start, stop, count), both ends included, or a single number.
    /// Returns a dict of numpy columns, the CSV's columns in its order:
    /// speed, altitude, status ("ok" or "failed"), alpha, theta, dT, de,
    /// iterations, max_residual, lon1_re, lon1_im, ..., lat4_im (the
    /// eigenvalues of the (U, W, q, theta) and (V, p, r, phi) blocks of A)
    /// and reason; a failed point has NaN, iterations -1 and its reason.
    /// Warm-start chains along each speed unless `cold`. Ctrl-C stops it
    /// within a few milliseconds with KeyboardInterrupt (when called from
    /// the main thread).
    #[pyo3(signature = (speed, altitude, *, cold = false))]
    fn sweep(
        &self,
        py: Python<'_>,
        speed: &Bound<'_, PyAny>,
        altitude: &Bound<'_, PyAny>,
        cold: bool,
    ) -> PyResult<Py<PyDict>> {
        let ac = self.nonlinear(py, "sweep")?;
        crate::sweep::run(py, ac, speed, altitude, cold)
    }

    fn __repr__(&self) -> String {
        format!(
            "<flightlin.Aircraft {:?} ({}, {})>",
            self.name(),
            self.kind(),
            self.source
        )
    }
}

/// Read an aircraft file: a derivative aircraft (.toml or .json with a
/// `[derivatives]` table, e.g. aircraft/navion.toml), a nonlinear aircraft
/// (a coefficient build-up, .toml with an `[aero]` table, e.g.
/// aircraft/trainer.toml) or a JSBSim aircraft (.xml,
/// ROOT/aircraft/NAME/NAME.xml), told apart as the command line tells them.
///
/// For a JSBSim aircraft only: `set` is a dict {property name: value in
/// JSBSim's units} of properties held at a value, cutting out what writes
/// them, as the command line's `--set NAME=VALUE` (e.g.
/// {"fcs/flap-cmd-norm": 0.5}); `jsbsim_root` is the JSBSim root (the
/// folder holding aircraft/, engine/ and systems/), as `--jsbsim-root`
/// (default: found from the file's place). Either given for another kind
/// of file is an InputError naming it. Errors: FileError naming the file,
/// the key or element and the line; a property of `set` that no part of the
/// aircraft reads or writes is an InvalidParameterError naming it.
#[pyfunction]
#[pyo3(signature = (path, set = None, jsbsim_root = None))]
pub fn load(
    py: Python<'_>,
    path: PathBuf,
    set: Option<Bound<'_, PyDict>>,
    jsbsim_root: Option<PathBuf>,
) -> PyResult<Aircraft> {
    let source = path.display().to_string();
    let kind = if is_jsbsim_file(&path) {
        let opts = Options {
            root: jsbsim_root,
            set: held_properties(py, set)?,
        };
        let ac = py.detach(|| load_with(&path, &opts)).or_raise(py)?;
        Kind::Nonlinear(Arc::new(ac.into()))
    } else if let Some(arg) = [
        ("set", set.is_some()),
        ("jsbsim_root", jsbsim_root.is_some()),
    ]
    .into_iter()
    .find_map(|(arg, given)| given.then_some(arg))
    {
        return Err(input_error(
            py,
            arg,
            format!(
                "`{arg}` is for a JSBSim aircraft (a .xml file, as --{}); {source} is not one",
                arg.replace('_', "-")
            ),
        ));
    } else if is_nonlinear_file(&path) {
        Kind::Nonlinear(Arc::new(load_nonlinear(&path).or_raise(py)?))
    } else {
        Kind::Derivative(Arc::new(aircraft_file::load(&path).or_raise(py)?))
    };
    Ok(Aircraft { kind, source })
}

/// The `set=` dict as the command line's `--set` values: each name
/// trimmed and not empty, each value a finite number (a str key or a value
/// that is not a number is a TypeError), in the dict's order.
fn held_properties(py: Python<'_>, set: Option<Bound<'_, PyDict>>) -> PyResult<Vec<(String, f64)>> {
    let Some(set) = set else {
        return Ok(Vec::new());
    };
    let mut out = Vec::with_capacity(set.len());
    for (k, v) in set.iter() {
        let name: String = k.extract()?;
        let value: f64 = v.extract()?;
        let name = name.trim();
        if name.is_empty() {
            return Err(input_error(py, "set", "empty property name"));
        }
        if !value.is_finite() {
            return Err(input_error(
                py,
                "set",
                format!("`{name}`: the value must be finite, got {value}"),
            ));
        }
        out.push((name.to_string(), value));
    }
    Ok(out)
}

/// The built-in default aircraft: the Ryan Navion of aircraft/navion.toml
/// (R. C. Nelson, Flight Stability and Automatic Control, 2nd ed.,
/// Appendix B), as `flightlin` without arguments uses it.
#[pyfunction]
pub fn default_aircraft(py: Python<'_>) -> PyResult<Aircraft> {
    Ok(Aircraft {
        kind: Kind::Derivative(Arc::new(aircraft_file::default_aircraft().or_raise(py)?)),
        source: DEFAULT_AIRCRAFT_SOURCE.to_string(),
    })
}
