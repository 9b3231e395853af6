//! # `verify_hand`: checking a hand linearization against the exact one
//!
//! What this example teaches:
//!
//! 1. A hand derivation of the longitudinal matrices (2.101) can be written
//!    as a small TOML file of expressions in the chapter's symbols (`m1`,
//!    `c1`, `Jy1`, `U0`, `Vref`, `q0`, `theta0`, `CX_u`, `Cm_alpha`, ...),
//!    the format of `hand/chapter_longitudinal.toml` and of `flightlin
//!    verify --hand FILE`.
//! 2. `verify::verify` evaluates every entry at many random aircraft and
//!    references and compares it with the dual-number linearization. The
//!    references come in classes that switch on one departure from the
//!    chapter's assumptions at a time (`W0 != 0`, `q0 != 0`, `udot`
//!    derivatives, `b != c`), so each mismatch comes with the condition
//!    under which it appears.
//! 3. A plain algebra slip, here the sign of `Cm_alpha` in `K[M][alpha]`, is
//!    found "even under the chapter's assumptions": it is wrong everywhere,
//!    unlike the chapter's own errata (docs/errata.md), which each need a
//!    departure from (2.92). With the sign put back the derivation verifies
//!    clean.
//!
//! The hand file below is the chapter's (2.104a-c) with its errata E1
//! (`U0/Vref` in `K[Z][q]`) and E6 (the `udot` column of `M`) corrected, so
//! the only mismatch is the deliberate one.
//!
//! What to look at: the one line `K[2][1] (M, alpha)` with the user's and the
//! exact values (equal and opposite) and its condition; then "no mismatch".
//!
//! Run with `cargo run --release --example verify_hand`.

use flightlin::io::verify::{parse_hand, verify};
use std::error::Error;

/// An exact hand derivation of the longitudinal form (2.101).
const HAND: &str = r#"
form = "longitudinal"
M = [
  ["m1 - c1*CX_udot", "-c1*CX_alphadot", "0", "0"],
  ["-c1*CZ_udot", "m1 - c1*CZ_alphadot", "0", "0"],
  ["-c1*Cm_udot", "-c1*Cm_alphadot", "Jy1", "0"],
  ["0", "0", "0", "1"],
]
K = [
  ["-CX_u", "-CX_alpha + m1*q0", "-c1*CX_q + m1*W0/Vref", "m1*g/Vref*cos(theta0)"],
  ["-CZ_u - m1*q0", "-CZ_alpha", "-c1*CZ_q - m1*U0/Vref", "m1*g/Vref*sin(theta0)"],
  ["-Cm_u", "-Cm_alpha", "-c1*Cm_q", "0"],
  ["0", "0", "-1", "0"],
]
U = [
  ["CX_dT", "CX_de"],
  ["CZ_dT", "CZ_de"],
  ["Cm_dT", "Cm_de"],
  ["0", "0"],
]
"#;

/// Random aircraft per condition class, and the seed (reproducible).
const SAMPLES: usize = 20;
const SEED: u64 = 4;

/// Parse and verify one hand text; print and return the number of
/// mismatches.
fn check(title: &str, name: &str, text: &str) -> Result<usize, Box<dyn Error>> {
    println!("\n== {title} ==");
    let hand = parse_hand(name, text)?;
    let found = verify(&hand, SAMPLES, SEED)?;
    if found.is_empty() {
        println!("{name}: no mismatch: exact wherever tested ({SAMPLES} aircraft per condition)");
    }
    for m in &found {
        println!(
            "{name}: mismatch at {}[{}][{}] ({}, {}): you wrote \"{}\"",
            m.matrix, m.row, m.col, m.row_name, m.col_name, m.text
        );
        println!(
            "    your value {:+.6e}, exact {:+.6e}, differs {}",
            m.user_value,
            m.exact_value,
            m.conditions.join("; ")
        );
    }
    Ok(found.len())
}

fn main() -> Result<(), Box<dyn Error>> {
    // the deliberate error: the pitching-moment row, alpha column, should be
    // -Cm_alpha (K = dF/dx, and F has -M_a); write +Cm_alpha instead
    let wrong = HAND.replace("\"-Cm_alpha\"", "\"Cm_alpha\"");
    if wrong == HAND {
        return Err("the hand text has no \"-Cm_alpha\" entry to break".into());
    }
    check(
        "a hand derivation with one sign error",
        "wrong.toml",
        &wrong,
    )?;
    check("the same derivation, sign corrected", "right.toml", HAND)?;
    println!(
        "\nThe chapter's own printed matrices (hand/chapter_longitudinal.toml) instead show \
         errata E1 and E6,\neach only under its condition: `flightlin verify --chapter`."
    );
    Ok(())
}
