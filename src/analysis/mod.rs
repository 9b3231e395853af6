//! The analysis layer: what is computed from a model.
//!
//! What lives here: exact linearization ([`linearize`], (2.37)-(2.64)), the
//! chapter's decoupled forms as printed and exact ([`chapter`],
//! (2.90)-(2.112)), the model in other state variables ([`state_forms`]),
//! outputs and their `C`, `D` ([`outputs`]), the 12-state model with
//! position ([`position`]), trim ([`trim`], the reference conditions of
//! (2.37)), envelope sweeps ([`sweep`]), eigenvalues and modes ([`eigen`],
//! [`modes`]), handling qualities ([`handling`]), eigenvalue sensitivities
//! ([`sensitivity`]), transfer functions ([`transfer`]), time responses
//! ([`response`]) and the extraction of stability derivatives from a
//! nonlinear model at a trim ([`extract`], (2.87)-(2.89)), and the model
//! traced for one aircraft and printed as C or Rust ([`codegen`]).
//!
//! May use: [`crate::model`] and [`crate::aero`] (and [`crate::error`],
//! [`crate::text`]); never [`crate::io`] or [`crate::cli`].

pub mod chapter;
pub mod codegen;
pub mod eigen;
pub mod extract;
pub mod handling;
pub mod linearize;
pub mod modes;
pub mod outputs;
pub mod position;
pub mod response;
pub mod sensitivity;
pub mod state_forms;
pub mod sweep;
pub mod symbolic;
pub mod transfer;
pub mod trim;
