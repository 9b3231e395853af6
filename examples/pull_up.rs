//! # `pull_up`: what a reference pitch rate `q0 != 0` adds to the matrices
//!
//! What this example teaches:
//!
//! 1. The chapter's reference (2.92) allows a steady pitch rate `q0`: a
//!    pull-up (`q0 > 0`) or a push-over. Linearizing the Navion at `q0 = 0`
//!    and at `q0 = 0.15 rad/s`, everything else the same, and comparing the
//!    exact decoupled matrices (`chapter::project_longitudinal`,
//!    `project_lateral`) shows exactly which entries `q0` touches.
//! 2. In the longitudinal `K` they are the `omega x v` terms `m1 q0` of the
//!    X and Z rows, which (2.104b) prints correctly.
//! 3. In the lateral `K` they are the gyroscopic `q0 Jxz1`, `q0 (Jz - Jy)`,
//!    `q0 (Jy - Jx)` of the L and N rows (the first is zero for the Navion,
//!    `Jxz = 0`), and the kinematic `K[kin_r][phi] = -q0`. Here (2.111b)
//!    falls short: it normalizes `Jy` with the chord `c` although the L and
//!    N rows are divided by `qbar S b` (errata E3, E4), and it drops
//!    `K[kin_r][phi]` altogether (E5).
//! 4. E5 comes from the reference itself: with `q0 != 0` the pitch angle is
//!    not constant, `theta0' = q0 cos(phi0)` (`linearize::reference_xdot`),
//!    while (2.48) assumes `e0' = 0`. The linearization is about a
//!    frozen-time reference.
//!
//! What to look at: the table of changed entries, with the printed
//! (2.104)/(2.111) value beside the exact one and the erratum that accounts
//! for each difference; and `theta0' = q0`.
//!
//! Run with `cargo run --release --example pull_up`.

use flightlin::aero::stability_derivatives::DerivativeAircraft;
use flightlin::analysis::chapter::{
    printed_lateral, printed_longitudinal, project_lateral, project_longitudinal, ChapterScaling,
    Form, ERRATA, LAT_STATES, LON_STATES,
};
use flightlin::analysis::linearize::{linearize_aircraft, reference_xdot, Linearization};
use flightlin::io::aircraft_file;
use flightlin::io::report::errata_for;
use flightlin::model::equations::state;
use nalgebra::SVector;
use std::error::Error;

/// The exact longitudinal and lateral forms at the aircraft's reference.
fn forms(
    ac: &DerivativeAircraft,
) -> Result<(Linearization<4, 2>, Linearization<5, 2>), Box<dyn Error>> {
    let lin = linearize_aircraft(&ac.rigid_aircraft(), &ac.reference.x0(), &SVector::zeros())?;
    let s = ChapterScaling::of(ac);
    Ok((project_longitudinal(&lin, &s)?, project_lateral(&lin, &s)?))
}

/// Print the entries of `K` that differ between the two references, with the
/// chapter's printed value at `q0` and the errata that name the entry.
fn changed<const N: usize>(
    form: &str,
    rows: [&str; N],
    cols: [&str; N],
    level: &Linearization<N, 2>,
    pull: &Linearization<N, 2>,
    printed: &Form<N>,
) {
    println!(
        "\nK_{form}: entries changed by q0\n  {:<14} {:>12} {:>12} {:>12}  chapter",
        "entry", "q0 = 0", "exact at q0", "printed"
    );
    for (i, rn) in rows.iter().enumerate() {
        for (j, cn) in cols.iter().enumerate() {
            // + 0.0 turns a -0 into 0 for printing
            let (a, b, p) = (
                level.k[(i, j)] + 0.0,
                pull.k[(i, j)] + 0.0,
                printed.1[(i, j)] + 0.0,
            );
            let tol = 1e-12 * a.abs().max(b.abs()).max(1.0);
            if (a - b).abs() <= tol {
                continue;
            }
            let verdict = if (p - b).abs() <= tol {
                "prints it".to_string()
            } else {
                let ids = errata_for("K", form, rn, cn);
                if ids.is_empty() {
                    "misses it (no erratum listed!)".to_string()
                } else {
                    format!("misses it: {}", ids.join(", "))
                }
            };
            println!(
                "  {:<14} {a:>+12.5} {b:>+12.5} {p:>+12.5}  {verdict}",
                format!("K[{rn}][{cn}]")
            );
        }
    }
}

fn main() -> Result<(), Box<dyn Error>> {
    let level = aircraft_file::default_aircraft()?;
    let mut pull = level.clone();
    pull.reference.q = 0.15;
    pull.validate()?;
    println!(
        "{} at V = {:.2} m/s: q0 = {} rad/s against q0 = {} rad/s (load factor 1 + q0 V / g = {:.2})",
        level.name,
        level.reference.speed,
        level.reference.q,
        pull.reference.q,
        1.0 + pull.reference.q * pull.reference.speed / pull.reference.g
    );
    let (lon0, lat0) = forms(&level)?;
    let (lon1, lat1) = forms(&pull)?;
    let same_m = lon0.m == lon1.m && lat0.m == lat1.m && lon0.u == lon1.u && lat0.u == lat1.u;
    println!(
        "M and U: {}",
        if same_m { "unchanged by q0" } else { "CHANGED" }
    );
    let lon_rows = ["X", "Z", "M", "kin_q"];
    let lat_rows = ["Y", "L", "N", "kin_p", "kin_r"];
    changed(
        "LON",
        lon_rows,
        LON_STATES,
        &lon0,
        &lon1,
        &printed_longitudinal(&pull),
    );
    changed(
        "LAT",
        lat_rows,
        LAT_STATES,
        &lat0,
        &lat1,
        &printed_lateral(&pull),
    );

    println!("\nThe errata involved:");
    for e in ERRATA.iter().filter(|e| ["E3", "E4", "E5"].contains(&e.id)) {
        println!(
            "  {} {}: printed {}; exact {}.",
            e.id, e.entry, e.printed, e.exact
        );
    }

    let xd = reference_xdot(&pull.reference.x0())?;
    println!(
        "\nreference derivative (linearize::reference_xdot): theta0' = {} rad/s = q0 cos(phi0), \
         phi0' = {}, psi0' = {}",
        xd[state::THETA],
        xd[state::PHI],
        xd[state::PSI]
    );
    println!(
        "  the Euler angles are not constant on this reference, so the term dS321/de e0' \
         of (2.47),\n  dropped by (2.48), gives K[kin_r][phi] = -cos(phi0) theta0' = -q0 (E5)."
    );
    Ok(())
}
