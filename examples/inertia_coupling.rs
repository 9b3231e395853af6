//! # `inertia_coupling`: pitching and yawing due to inertia coupling
//!
//! What this example teaches:
//!
//! 1. The moment equations about G (2.30d-f), with `J` of (2.24),
//!
//!    ```text
//!    L: Jx p' - Jxz r' - Jxz p q + (Jz - Jy) q r  = mx
//!    M: Jy q' + (Jx - Jz) p r + Jxz (p^2 - r^2)   = my   (2.30e)
//!    N: Jz r' - Jxz p' + Jxz q r + (Jy - Jx) p q  = mz   (2.30f)
//!    ```
//!
//!    have terms in which two angular velocities multiply. The chapter calls
//!    `(Jx - Jz) p r` the pitching moment due to inertia coupling and
//!    `(Jy - Jx) p q` the yawing moment due to inertia coupling ((2.30e)
//!    prints `Ix, Iz` for `Jx, Jz`).
//! 2. In a rolling pull-up (`p0`, `q0` and a little `r0` non-zero) these
//!    terms are non-zero at the reference: the example evaluates them with
//!    `rigid_body::rotational_inertia` (the left sides of (2.30d-f)) and by
//!    the formulas above.
//! 3. Their derivatives are entries of the linearization `K = dF/dx` that tie
//!    the pitch equation to `p` and `r`, and the roll and yaw equations to
//!    `q`: coupling entries, zero about the chapter's symmetric reference
//!    (2.92). By hand, differentiating the rows above:
//!
//!    ```text
//!    K[M][p] = (Jx - Jz) r0 + 2 Jxz p0      K[M][r] = (Jx - Jz) p0 - 2 Jxz r0
//!    K[N][q] = (Jy - Jx) p0 + Jxz r0        K[L][q] = (Jz - Jy) r0 - Jxz p0
//!    ```
//!
//!    and, inside the lateral block, the aerodynamic damping plus an inertia
//!    term: `K[N][p] = (Jy - Jx) q0 - qbar S b Cn_p b/(2V)`,
//!    `K[L][r] = (Jz - Jy) q0 - qbar S b Cl_r b/(2V)`.
//!    The dual-number `K` matches every one to rounding.
//!
//! The Navion's body axes are principal (`Jxz = 0`), which hides the `Jxz`
//! terms, so the example repeats with `Jxz = 200 kg m^2`.
//!
//! What to look at: the columns "linearization" and "hand formula", equal;
//! the largest of them, `K[M][r]` and `K[M][p]`: a roll rate makes the pitch
//! equation feel yaw rate, because `Jz` is much larger than `Jx`.
//!
//! Run with `cargo run --release --example inertia_coupling`.

use flightlin::aero::stability_derivatives::{arg, coef, DerivativeAircraft};
use flightlin::analysis::linearize::linearize_aircraft;
use flightlin::io::aircraft_file;
use flightlin::model::equations::{row, state};
use flightlin::model::rigid_body::rotational_inertia;
use nalgebra::{SVector, Vector3};
use std::error::Error;

fn rolling_pull_up(ac: &DerivativeAircraft) -> Result<(), Box<dyn Error>> {
    let r = &ac.reference;
    let j = &ac.mass;
    let (p0, q0, r0) = (r.p, r.q, r.r);
    println!(
        "\n== {}: Jx = {:.1}, Jy = {:.1}, Jz = {:.1}, Jxz = {:.1} kg m^2 ==",
        ac.name, j.jx, j.jy, j.jz, j.jxz
    );
    println!("rolling pull-up: p0 = {p0} rad/s, q0 = {q0} rad/s, r0 = {r0} rad/s");

    // 1. the inertia-coupling moments at the reference, N m
    let gyro = rotational_inertia(&ac.mass, &r.omega0(), &Vector3::zeros());
    let pitch_pr = (j.jx - j.jz) * p0 * r0;
    let pitch_jxz = j.jxz * (p0 * p0 - r0 * r0);
    let yaw_pq = (j.jy - j.jx) * p0 * q0;
    let yaw_jxz = j.jxz * q0 * r0;
    println!("moments that the rotation alone demands (omega x J omega), N m:");
    println!(
        "  pitch: (Jx - Jz) p r = {pitch_pr:+.3}, Jxz (p^2 - r^2) = {pitch_jxz:+.3}; \
         sum {:+.3}, rotational_inertia {:+.3}",
        pitch_pr + pitch_jxz,
        gyro[1]
    );
    println!(
        "  yaw:   (Jy - Jx) p q = {yaw_pq:+.3}, Jxz q r = {yaw_jxz:+.3}; \
         sum {:+.3}, rotational_inertia {:+.3}",
        yaw_pq + yaw_jxz,
        gyro[2]
    );

    // 2. the entries of K = dF/dx they produce, against the hand formulas
    let lin = linearize_aircraft(&ac.rigid_aircraft(), &r.x0(), &SVector::zeros())?;
    let qsb = r.qbar() * ac.geometry.s * ac.geometry.b;
    let damp = ac.geometry.b / (2.0 * r.speed);
    let d = |c: usize, a: usize| ac.derivatives.values[(c, a)];
    let rows = [
        (
            "M",
            row::M,
            "p",
            state::P,
            (j.jx - j.jz) * r0 + 2.0 * j.jxz * p0,
            "(Jx-Jz) r0 + 2 Jxz p0",
        ),
        (
            "M",
            row::M,
            "r",
            state::R,
            (j.jx - j.jz) * p0 - 2.0 * j.jxz * r0,
            "(Jx-Jz) p0 - 2 Jxz r0",
        ),
        (
            "N",
            row::N,
            "q",
            state::Q,
            (j.jy - j.jx) * p0 + j.jxz * r0,
            "(Jy-Jx) p0 + Jxz r0",
        ),
        (
            "L",
            row::L,
            "q",
            state::Q,
            (j.jz - j.jy) * r0 - j.jxz * p0,
            "(Jz-Jy) r0 - Jxz p0",
        ),
        (
            "N",
            row::N,
            "p",
            state::P,
            (j.jy - j.jx) * q0 - qsb * d(coef::CN, arg::P) * damp,
            "(Jy-Jx) q0 - qSb Cn_p b/2V",
        ),
        (
            "L",
            row::L,
            "r",
            state::R,
            (j.jz - j.jy) * q0 - qsb * d(coef::CL, arg::R) * damp,
            "(Jz-Jy) q0 - qSb Cl_r b/2V",
        ),
    ];
    println!(
        "entries of K (N m per rad/s):\n  {:<8} {:>14} {:>14} {:>10}  formula",
        "entry", "linearization", "hand formula", "rel. diff"
    );
    let mut worst = 0.0f64;
    for (rn, ri, cn, ci, hand, formula) in rows {
        let exact = lin.k[(ri, ci)];
        let rel = (exact - hand).abs() / exact.abs().max(hand.abs()).max(1.0);
        worst = worst.max(rel);
        println!(
            "  {:<8} {exact:>+14.4} {hand:>+14.4} {rel:>10.1e}  {formula}",
            format!("K[{rn}][{cn}]")
        );
    }
    println!("largest relative difference: {worst:.1e}");
    Ok(())
}

fn main() -> Result<(), Box<dyn Error>> {
    let mut ac = aircraft_file::default_aircraft()?;
    // a rolling pull-up: 30 deg/s of roll while pulling 0.2 rad/s, with a
    // little yaw rate so that every product term is non-zero
    ac.reference.p = 0.5;
    ac.reference.q = 0.2;
    ac.reference.r = 0.05;
    ac.validate()?;
    rolling_pull_up(&ac)?;

    let mut tilted = ac.clone();
    tilted.name = format!("{} with Jxz = 200", ac.name);
    tilted.mass.jxz = 200.0;
    tilted.validate()?;
    rolling_pull_up(&tilted)?;
    Ok(())
}
