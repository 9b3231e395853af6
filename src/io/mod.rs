//! The input/output layer: files in, files and text out.
//!
//! What lives here: aircraft files of both kinds, derivative and build-up
//! ([`aircraft_file`]), lossless exports of state-space models ([`export`]),
//! the reports of `flightlin linearize` ([`report`]), plots ([`plot`]) and
//! the check of a hand linearization against the exact one ([`verify`]).
//!
//! May use: [`crate::model`], [`crate::aero`] and [`crate::analysis`] (and
//! [`crate::error`], [`crate::text`]); never [`crate::cli`].

pub mod aircraft_file;
pub mod export;
pub mod plot;
pub mod report;
pub mod symbolic;
pub mod verify;
