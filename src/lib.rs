//! # flightlin
//!
//! Flight dynamics of a rigid aircraft: the nonlinear equations of motion,
//! written once and generic over the scalar, and their exact linearization
//! by dual numbers into state-space models `M x' + K x = U u`,
//! `A = -M^-1 K`, `B = M^-1 U`, following the chapter "Dynamics of rigid
//! aircraft" (equation numbers `(2.x)` in the docs refer to it).
//!
//! Layers, bottom up: [`scalar`] (and [`jet`]), [`kinematics`], [`gravity`],
//! [`rigid_body`]; [`aerodynamics`] (the model interface) and
//! [`stability_derivatives`] (the chapter's model); [`equations`] (the
//! residual `F(x', x, u)`); [`linearize`]; [`chapter`] (the decoupled forms,
//! as printed and exact).
#![deny(missing_docs)]
#![forbid(unsafe_code)]

pub mod aerodynamics;
pub mod aircraft_file;
pub mod atmosphere;
pub mod buildup;
pub mod chapter;
pub mod cli;
pub mod eigen;
pub mod equations;
pub mod error;
pub mod export;
pub mod extract;
pub mod gravity;
pub mod handling;
pub mod jet;
pub mod kinematics;
pub mod linearize;
pub mod modes;
pub mod outputs;
pub mod plot;
pub mod position;
pub mod report;
pub mod response;
pub mod rigid_body;
pub mod scalar;
pub mod sensitivity;
pub mod stability_derivatives;
pub mod state_forms;
pub mod sweep;
pub mod transfer;
pub mod trim;
pub mod verify;

pub use error::{Error, Result};
