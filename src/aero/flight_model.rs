//! The model of any aircraft file flightlin reads: a coefficient build-up
//! (flightlin's own TOML, [`BuildUp`]) or a JSBSim aircraft
//! ([`JsbsimModel`]), as one [`AeroModel`] and [`ModelChecks`], so that
//! every command and the Python package take either through the same
//! generic code.

use crate::aero::buildup::{
    BuildUp, GeneratedKernels, ModelChecks, NonlinearAircraft, TracedBound,
};
use crate::aero::jsbsim::JsbsimModel;
use crate::error::Result;
use crate::model::aerodynamics::{Actions, AeroModel, AirData, N_CONTROLS};
use crate::model::scalar::Scalar;
use crate::model::symbolic::Sym;

/// The aerodynamic and propulsive model of an aircraft file (2.74).
#[derive(Debug, Clone, PartialEq)]
pub enum FlightModel {
    /// A coefficient build-up (flightlin's TOML).
    BuildUp(Box<BuildUp>),
    /// A JSBSim aircraft (`aircraft/NAME/NAME.xml`).
    Jsbsim(Box<JsbsimModel>),
}

impl FlightModel {
    /// The JSBSim model, if this is one.
    pub fn jsbsim(&self) -> Option<&JsbsimModel> {
        match self {
            FlightModel::Jsbsim(j) => Some(j),
            FlightModel::BuildUp(_) => None,
        }
    }

    /// What the import left out or replaced (empty for a build-up), one
    /// line each, for outputs.
    pub fn notes(&self) -> &[String] {
        match self {
            FlightModel::Jsbsim(j) => &j.notes,
            FlightModel::BuildUp(_) => &[],
        }
    }
}

/// The names of a JSBSim model's four inputs (the thrust input and
/// JSBSim's pilot commands), in the order `(dT, de, da, dr)`.
pub const JSBSIM_INPUTS: [&str; 4] = [
    "thrust-input-N",
    "fcs/elevator-cmd-norm",
    "fcs/aileron-cmd-norm",
    "fcs/rudder-cmd-norm",
];

/// The units of [`JSBSIM_INPUTS`].
pub const JSBSIM_INPUT_UNITS: [&str; 4] = [
    "N per engine",
    "1 (command, -1..1)",
    "1 (command, -1..1)",
    "1 (command, -1..1)",
];

impl FlightModel {
    /// The names of the model's inputs `(dT, de, da, dr)` for outputs: the
    /// chapter's for a build-up, [`JSBSIM_INPUTS`] for a JSBSim model.
    pub fn input_names(&self) -> [&'static str; 4] {
        match self {
            FlightModel::BuildUp(_) => crate::model::equations::input::NAMES,
            FlightModel::Jsbsim(_) => JSBSIM_INPUTS,
        }
    }

    /// The units of the inputs, for outputs.
    pub fn input_units(&self) -> [&'static str; 4] {
        match self {
            FlightModel::BuildUp(_) => ["1 (throttle fraction)", "rad", "rad", "rad"],
            FlightModel::Jsbsim(_) => JSBSIM_INPUT_UNITS,
        }
    }
}

impl AeroModel for FlightModel {
    #[inline]
    fn actions<D: Scalar>(&self, air: &AirData<D>) -> Actions<D> {
        match self {
            FlightModel::BuildUp(b) => b.actions(air),
            FlightModel::Jsbsim(j) => j.actions(air),
        }
    }
}

impl ModelChecks for FlightModel {
    fn check_domain(&self, air: &AirData<f64>) -> Result<()> {
        match self {
            FlightModel::BuildUp(b) => b.check_domain(air),
            FlightModel::Jsbsim(j) => j.check_domain(air),
        }
    }
    fn one_sided(&self, air: &AirData<f64>) -> Vec<String> {
        match self {
            FlightModel::BuildUp(b) => b.one_sided(air),
            FlightModel::Jsbsim(j) => j.one_sided(air),
        }
    }
    fn check_airspeed(&self, airspeed: f64) -> Result<()> {
        match self {
            FlightModel::BuildUp(b) => b.check_airspeed(airspeed),
            FlightModel::Jsbsim(j) => j.check_airspeed(airspeed),
        }
    }
    fn traced_domain(&self, air: &AirData<Sym>) -> Vec<TracedBound> {
        match self {
            FlightModel::BuildUp(b) => b.traced_domain(air),
            FlightModel::Jsbsim(j) => j.traced_domain(air),
        }
    }
    fn generated_kernels(&self) -> Option<&GeneratedKernels> {
        match self {
            FlightModel::BuildUp(b) => b.generated_kernels(),
            FlightModel::Jsbsim(j) => j.generated_kernels(),
        }
    }
    fn start_controls(&self) -> Option<[f64; N_CONTROLS]> {
        match self {
            FlightModel::BuildUp(b) => b.start_controls(),
            FlightModel::Jsbsim(j) => j.start_controls(),
        }
    }
    fn untraceable(&self) -> Option<String> {
        match self {
            FlightModel::BuildUp(b) => b.untraceable(),
            FlightModel::Jsbsim(j) => j.untraceable(),
        }
    }
}

impl From<NonlinearAircraft<BuildUp>> for NonlinearAircraft<FlightModel> {
    fn from(a: NonlinearAircraft<BuildUp>) -> Self {
        a.map_model(|b| FlightModel::BuildUp(Box::new(b)))
    }
}

impl From<NonlinearAircraft<JsbsimModel>> for NonlinearAircraft<FlightModel> {
    fn from(a: NonlinearAircraft<JsbsimModel>) -> Self {
        a.map_model(|j| FlightModel::Jsbsim(Box::new(j)))
    }
}
