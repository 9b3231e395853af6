//! The chapter's decoupled forms as formulas, derived by the crate from the
//! generic residual (2.36) run on the tracing scalar: every entry of the
//! longitudinal (2.101) and lateral-directional (2.108) `M`, `K`, `U` at
//! the reference (2.92), in the groups (2.105), (2.112).
//!
//! Run with `cargo run --release --example symbolic_chapter`.

use flightlin::analysis::symbolic::print::{Formulas, Style};
use flightlin::analysis::symbolic::{derive, Form};

fn main() {
    for form in [Form::Longitudinal, Form::Lateral] {
        let d = derive(form);
        let f = Formulas::of(&d);
        println!("== {} ==", form.name());
        for (name, mat, cols) in [
            ("M", &f.mats[0], &f.states),
            ("K", &f.mats[1], &f.states),
            ("U", &f.mats[2], &f.inputs),
        ] {
            for (i, row) in mat.iter().enumerate() {
                for (j, e) in row.iter().enumerate() {
                    let s = f.text(e, Style::Plain);
                    if s != "0" {
                        println!("{name}[{}][{}] = {s}", f.rows[i], cols[j]);
                    }
                }
            }
        }
    }
}
