//! The integration tests of flightlin, one test crate with a module per
//! subject (one binary to build and link instead of one per file). Run one
//! subject with `cargo test --release --test all SUBJECT::`, e.g.
//! `cargo test --release --test all trim::`.

mod common;

mod air_data;
mod aircraft_file;
mod atmosphere;
mod bad_inputs;
mod buildup;
mod casadi_reference;
mod cg_sensitivity;
mod chapter_forms;
mod cli;
mod cli_flight;
mod cli_modes;
mod cli_tools;
mod codegen;
mod decoupling;
mod edge_cases;
mod examples_run;
mod export;
mod extract;
mod fast_linearize;
mod handling;
mod interrupt;
mod jacobians;
mod jet;
mod jet_constants;
mod jsbsim;
mod kinematics;
mod layers;
mod loader_bytes;
mod modes;
mod outputs;
mod plot;
mod position;
mod response;
mod rigid_body;
mod sensitivity;
mod state_forms;
mod symbolic;
mod table_trace;
mod text_views;
mod transfer;
mod trim;
mod trim_kernels;
mod verify;
mod verify_exact;
