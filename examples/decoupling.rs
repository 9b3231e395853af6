//! # `decoupling`: when do the longitudinal and lateral motions separate?
//!
//! What this example teaches:
//!
//! 1. The chapter splits the nine equations (2.36) into a longitudinal set
//!    (rows X, Z, M, kin_q; states U, W, q, theta) and a lateral-directional
//!    set (rows Y, L, N, kin_p, kin_r; states V, p, r, phi, psi) only about a
//!    symmetric reference (2.92): wings level, no sideslip, no roll or yaw
//!    rate. There every "coupling entry" of the full `M`, `K`, `U` (a row of
//!    one set, a column of the other) is exactly zero.
//! 2. In a steady banked turn (`phi0 != 0`, `r0 != 0`, and with them `q0`
//!    and the heading rate `psi0'`) the same aircraft, with the same
//!    chessboard of derivatives (2.88), couples: the entries that appear come
//!    from the rigid-body terms, not the aerodynamics, and each one is named
//!    here with the term of the equations that makes it:
//!    * gravity: `m g cos(theta) sin(phi)` and friends in the force rows;
//!    * `omega x v`: the `m (qW - rV)`, `m (rU - pW)`, `m (pV - qU)` of
//!      (2.30a-c);
//!    * gyroscopic: `omega x (J omega)`, the inertia coupling of (2.30d-f);
//!    * kinematics: the Euler-angle rows `S321(e) e' - omega` (2.45).
//!
//! What to look at: "decouples: yes" with no entry listed in level flight;
//! in the turn, the list of entries with their causes and the largest one.
//! Values are in the chapter's scaling (`chapter::ChapterScaling`), so they
//! compare with the entries of (2.104) and (2.111).
//!
//! Run with `cargo run --release --example decoupling`.

use flightlin::aero::stability_derivatives::DerivativeAircraft;
use flightlin::analysis::chapter::{coupling_entries, decouples, max_coupling, ChapterScaling};
use flightlin::analysis::linearize::linearize_aircraft;
use flightlin::io::aircraft_file;
use nalgebra::SVector;
use std::error::Error;

/// The term of the equations of motion that puts a coupling entry in row
/// `row`, column `col`.
fn cause(row: &str, col: &str) -> &'static str {
    let angle = matches!(col, "phi" | "theta" | "psi");
    match row {
        "X" | "Y" | "Z" if angle => "gravity, m g (-sin th, cos th sin phi, cos th cos phi)",
        "X" | "Y" | "Z" => "omega x v, in m (v' + omega x v) (2.30a-c)",
        "L" | "M" | "N" if matches!(col, "p" | "q" | "r") => {
            "gyroscopic, omega x (J omega) (2.30d-f)"
        }
        "kin_p" | "kin_q" | "kin_r" => "kinematics, S321(e) e' - omega (2.45)",
        _ => "aerodynamics (off the chessboard of (2.88))",
    }
}

/// Linearize at the aircraft's reference and print its coupling entries.
fn show(title: &str, ac: &DerivativeAircraft) -> Result<(), Box<dyn Error>> {
    let r = &ac.reference;
    println!("\n== {title} ==");
    println!(
        "phi0 = {:.1} deg, theta0 = {:.2} deg, (p0, q0, r0) = ({:.4}, {:.4}, {:.4}) rad/s",
        r.phi.to_degrees(),
        r.theta.to_degrees(),
        r.p,
        r.q,
        r.r
    );
    let lin = linearize_aircraft(&ac.rigid_aircraft(), &r.x0(), &SVector::zeros())?;
    let s = ChapterScaling::of(ac);
    let yes = decouples(&lin, &s);
    println!("decouples: {}", if yes { "yes" } else { "no" });
    let mut nonzero: Vec<_> = coupling_entries(&lin, &s)
        .into_iter()
        .filter(|e| e.value.abs() >= flightlin::analysis::chapter::DECOUPLING_TOLERANCE)
        .collect();
    nonzero.sort_by(|a, b| b.value.abs().total_cmp(&a.value.abs()));
    if nonzero.is_empty() {
        println!(
            "  no coupling entry (all below {:e})",
            flightlin::analysis::chapter::DECOUPLING_TOLERANCE
        );
    }
    for e in &nonzero {
        println!(
            "  {:<16} = {:+.4e}   {}",
            format!("{}[{}][{}]", e.matrix, e.row, e.col),
            e.value,
            cause(e.row, e.col)
        );
    }
    println!("largest coupling entry: {:.4e}", max_coupling(&lin, &s));
    Ok(())
}

fn main() -> Result<(), Box<dyn Error>> {
    let ac = aircraft_file::default_aircraft()?;
    println!(
        "{}: the chapter's reference (2.92) and a steady turn",
        ac.name
    );
    show("level flight (the Navion's reference)", &ac)?;

    // A coordinated level turn at 30 deg of bank: heading rate
    // psi' = g tan(phi) / V, and omega = S321(e) e' with e' = (0, 0, psi')
    // gives p = -psi' sin(theta), q = psi' sin(phi) cos(theta),
    // r = psi' cos(phi) cos(theta).
    let mut turn = ac.clone();
    let t = &mut turn.reference;
    t.phi = 30f64.to_radians();
    let psi_dot = t.g * t.phi.tan() / t.speed;
    t.p = -psi_dot * t.theta.sin() + 0.0; // + 0.0: no "-0" in level flight
    t.q = psi_dot * t.phi.sin() * t.theta.cos();
    t.r = psi_dot * t.phi.cos() * t.theta.cos();
    turn.validate()?;
    println!("\nturn: heading rate psi0' = g tan(phi0) / V = {psi_dot:.4} rad/s");
    show("banked turn, phi0 = 30 deg", &turn)?;
    println!(
        "\nIn the turn the longitudinal and lateral forms (2.101), (2.108) are no \
         longer the whole model:\nthe entries above tie them together, and none of \
         them comes from the aerodynamic derivatives."
    );
    Ok(())
}
