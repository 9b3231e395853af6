//! The aerodynamics layer: models of the aerodynamic and propulsive actions
//! that plug into the equations of motion through
//! [`crate::model::aerodynamics::AeroModel`].
//!
//! What lives here: the chapter's stability- and control-derivative model
//! with its reference condition ([`stability_derivatives`], (2.65)-(2.89))
//! and the coefficient build-up of a nonlinear aircraft ([`buildup`]). The
//! files these models are read from are parsed in [`crate::io`]; deriving a
//! derivative model from a nonlinear one needs a trim and lives in
//! [`crate::analysis::extract`].
//!
//! May use: [`crate::model`] (and [`crate::error`], [`crate::text`]).

pub mod buildup;
pub mod flight_model;
pub mod jsbsim;
pub mod stability_derivatives;
