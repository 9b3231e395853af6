//! # flightlin
//!
//! Flight dynamics of a rigid aircraft: the nonlinear equations of motion,
//! written once and generic over the scalar, and their exact linearization
//! by dual numbers into state-space models `M x' + K x = U u`,
//! `A = -M^-1 K`, `B = M^-1 U`, following the chapter "Dynamics of rigid
//! aircraft" (equation numbers `(2.x)` in the docs refer to it).
//!
//! # Layers
//!
//! The modules are grouped in folders by layer, bottom up; a layer uses only
//! the layers below it (and the shared [`error`] and [`text`] modules), a
//! rule checked by the test `tests/all/layers.rs`:
//!
//! | layer | what lives there | may use |
//! |---|---|---|
//! | [`model`] | the scalar (numbers, dual numbers, the tracing scalar of [`model::symbolic`]), kinematics, rigid body, gravity, atmosphere, the aerodynamics interface, the residual `F(x', x, u)` | nothing above |
//! | [`aero`] | aerodynamic models: the chapter's derivative model, the coefficient build-up | `model` |
//! | [`analysis`] | linearization, the chapter's forms, symbolic linearization, trim, sweeps, modes, responses, sensitivities, derivative extraction | `model`, `aero` |
//! | [`io`] | aircraft files, exports, reports, plots, hand-linearization checks | `model`, `aero`, `analysis` |
//! | [`cli`] | the command line | every layer |
//!
//! # From the chapter's equations to the modules
//!
//! | chapter | module |
//! |---|---|
//! | (2.1)-(2.5) 3-2-1 Euler kinematics | [`model::kinematics`] |
//! | (2.6)-(2.23) rigid body about a pole P, static moment, generalized mass matrix | [`model::rigid_body`] |
//! | (2.24)-(2.30) centre-of-gravity form | [`model::rigid_body`] |
//! | (2.31)-(2.35) gravity and the aerodynamic actions | [`model::gravity`], [`model::aerodynamics`] |
//! | (2.36a-i) the body-axis equations as a residual | [`model::equations`] |
//! | (2.37)-(2.64) linearization about a reference with a steady pitch rate | [`analysis::linearize`], [`model::gravity`] (2.60)-(2.63) |
//! | (2.37) reference conditions of a nonlinear aircraft | [`analysis::trim`] |
//! | (2.65)-(2.89) nondimensional form, stability and control derivatives, chessboard | [`aero::stability_derivatives`], [`analysis::extract`] |
//! | (2.90)-(2.112) decoupled longitudinal and lateral-directional models | [`analysis::chapter`], [`analysis::modes`] |
//! | (2.38)-(2.112) the same matrices as formulas, derived from the residual | [`analysis::symbolic`] |
//!
//! Flat aliases (`flightlin::trim`, `flightlin::scalar`, ...) are
//! re-exported at the crate root, hidden from the documentation; new code
//! uses the layered paths.
#![deny(missing_docs)]
#![forbid(unsafe_code)]

pub mod aero;
pub mod analysis;
pub mod cli;
pub mod error;
pub mod io;
pub mod model;
pub mod text;

pub use error::{Error, Result};

// Flat aliases of the layered paths (hidden).
#[doc(hidden)]
pub use aero::stability_derivatives;
/// The build-up model and its file reader under a flat alias
/// ([`aero::buildup`] and [`io::aircraft_file::buildup`]).
#[doc(hidden)]
pub mod buildup {
    pub use crate::aero::buildup::*;
    pub use crate::io::aircraft_file::buildup::{load, parse, parse_monomial};
}
#[doc(hidden)]
pub use analysis::{
    chapter, eigen, extract, handling, linearize, modes, outputs, position, response, sensitivity,
    state_forms, sweep, transfer, trim,
};
#[doc(hidden)]
pub use io::{aircraft_file, export, plot, report, verify};
#[doc(hidden)]
pub use model::{
    aerodynamics, atmosphere, equations, gravity, jet, kinematics, rigid_body, scalar,
};
