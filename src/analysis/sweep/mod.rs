//! Envelope sweeps: trim and linearize a grid of flight conditions, with the
//! eigenvalues of the longitudinal `(U, W, q, theta)` and lateral `(V, p, r,
//! phi)` blocks of the 9-state `A` (bench workload W4).
//!
//! The grid is a product of a speed range and an altitude range. Along each
//! speed the trims form warm-start chains over the altitudes (each trim
//! starts from the previous altitude's trim), restarted cold every
//! [`CHAIN_LENGTH`] altitudes. The chains are fixed by the grid, not by the
//! threads, so the output is identical on 1 or 2 threads. Chains are computed
//! in parallel (rayon) a chunk at a time and written in order, so memory
//! stays bounded whatever the grid size. A point that does not trim is
//! recorded with its reason and the sweep goes on; the next point of its
//! chain starts cold.

mod chains;
mod eigenvalues;
mod grid;
mod rows;

pub use chains::{
    sweep, sweep_in, sweep_point, sweep_point_near, sweep_point_near_in, sweep_row, sweep_row_in,
    sweep_segment, sweep_segment_in, Guess, CHAIN_LENGTH,
};
pub use eigenvalues::{blocks, eigenvalues4, eigenvalues4_near, to_complex};
pub use grid::{PointResult, Range, SweepPoint};
pub use rows::{csv_header, csv_row, json_row};
