//! The chapter's decoupled forms as formulas, derived by the crate from the
//! generic residual (2.36) run on the tracing scalar: every non-zero entry
//! of the longitudinal (2.101) and lateral-directional (2.108) `M`, `K`,
//! `U` at the reference (2.92), in the groups (2.105), (2.112); then the
//! chapter's errata as formula differences (printed minus exact), each with
//! the assumption under which it vanishes.
//!
//! Run with `cargo run --release --example symbolic_chapter`.

use flightlin::analysis::symbolic::errata::errata;
use flightlin::analysis::symbolic::print::{Formulas, Style};
use flightlin::analysis::symbolic::{derive, Form};

fn main() {
    for form in [Form::Longitudinal, Form::Lateral] {
        let f = Formulas::of(&derive(form));
        println!("== {} form, exact ==", form.name());
        for (name, mat, cols) in [
            ("M", &f.mats[0], &f.states),
            ("K", &f.mats[1], &f.states),
            ("U", &f.mats[2], &f.inputs),
        ] {
            for (i, row) in mat.iter().enumerate() {
                for (j, e) in row.iter().enumerate() {
                    let s = f.text(e, Style::Plain);
                    if s != "0" {
                        println!("  {name}[{}][{}] = {s}", f.rows[i], cols[j]);
                    }
                }
            }
        }
        println!();
    }
    println!("== errata: printed - exact ==");
    for e in errata(Style::Plain) {
        let form = if e.form == Form::Longitudinal {
            "LON"
        } else {
            "LAT"
        };
        println!(
            "  {}_{form}[{}][{}]: {}   (vanishes when {})",
            e.matrix,
            e.row,
            e.col,
            e.difference,
            e.vanishes_when.join(" or ")
        );
    }
}
