//! # The chapter's printed matrices beside the exact ones
//!
//! What this example teaches:
//!
//! 1. The chapter's decoupled longitudinal (2.104a-c) and lateral-directional
//!    (2.111a-c) matrices `M`, `K`, `U` are formulas in the stability
//!    derivatives and a few nondimensional groups (`m1`, `c1`, `b1`, `Jx1`,
//!    ...). flightlin codes them as printed (`chapter::printed_*`) and also
//!    computes the same matrices exactly, by differentiating the full
//!    nonlinear residual `F(x', x, u)` with dual numbers and projecting the
//!    Jacobians on the chapter's variables (`chapter::project_*`).
//! 2. For the default aircraft (the Navion, level flight in stability axes,
//!    `W0 = 0`, `q0 = 0`) the two agree entry by entry.
//! 3. At a reference the chapter also allows but does not treat exactly, a
//!    steady pull-up (`q0 = 0.1 rad/s`) with body axes that are not stability
//!    axes (`alpha = 0.1 rad`, so `W0 != 0`), some printed entries are wrong;
//!    each difference is one row of the errata table `chapter::ERRATA`
//!    (`docs/errata.md`), and the difference the table predicts is the one
//!    observed.
//!
//! Run with `cargo run --example chapter_matrices`.

use flightlin::analysis::chapter::ERRATA;
use flightlin::io::aircraft_file;
use flightlin::io::report::{linearize_report, Difference, NamedSystem};

/// A number in at most 8 characters, 3 significant digits.
fn num(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let exp: i32 = format!("{x:.2e}")
        .split_once('e')
        .and_then(|(_, e)| e.parse().ok())
        .unwrap_or(0);
    if (-3..4).contains(&exp) {
        let d = (2 - exp).max(0) as usize;
        format!("{x:.d$}")
    } else {
        format!("{x:.1e}")
    }
}

/// One matrix of the printed form beside the same matrix of the exact form.
fn beside(
    name: &str,
    rows: &[&str],
    cols: &[&str],
    printed: &nalgebra::DMatrix<f64>,
    exact: &nalgebra::DMatrix<f64>,
) {
    let w = 9 * cols.len();
    println!("{name:<6}{:<w$} |    exact (dual numbers)", "   printed");
    let header: String = cols.iter().map(|c| format!("{c:>9}")).collect();
    println!("{:<6}{header} | {header}", "");
    for (i, r) in rows.iter().enumerate() {
        let p: String = (0..cols.len())
            .map(|j| format!("{:>9}", num(printed[(i, j)])))
            .collect();
        let e: String = (0..cols.len())
            .map(|j| format!("{:>9}", num(exact[(i, j)])))
            .collect();
        println!("{r:<6}{p} | {e}");
    }
}

fn side_by_side(title: &str, printed: &NamedSystem, exact: &NamedSystem) {
    println!("\n== {title} ==");
    beside("M", &exact.rows, &exact.states, &printed.m, &exact.m);
    beside("K", &exact.rows, &exact.states, &printed.k, &exact.k);
    beside("U", &exact.rows, &exact.inputs, &printed.u, &exact.u);
}

fn list_differences(what: &str, diffs: &[Difference]) {
    println!("\n{what}:");
    if diffs.is_empty() {
        println!("  none");
    }
    for d in diffs {
        println!(
            "  {}[{}][{}]: printed {:+.6e}, exact {:+.6e}, printed - exact = {:+.6e} ({}{})",
            d.matrix,
            d.row,
            d.col,
            d.printed,
            d.exact,
            d.value(),
            if d.errata.is_empty() {
                "no erratum".to_string()
            } else {
                d.errata.join(", ")
            },
            if d.as_predicted() {
                ", as the errata table predicts"
            } else {
                ", NOT as predicted"
            }
        );
    }
}

fn main() -> flightlin::Result<()> {
    let ac = aircraft_file::default_aircraft()?;
    println!(
        "Default aircraft: {} ({}), Vref = {} m/s, alpha = {} rad, q0 = {} rad/s",
        ac.name,
        aircraft_file::DEFAULT_AIRCRAFT_SOURCE,
        ac.reference.speed,
        ac.reference.alpha,
        ac.reference.q
    );
    let rep = linearize_report(&ac)?;
    let Some(d) = &rep.decoupled else {
        println!("the default reference does not decouple; nothing to compare");
        return Ok(());
    };
    side_by_side(
        "Longitudinal: (2.104a-c) as printed | projected Jacobians (2.101)",
        &d.chapter_longitudinal,
        &d.longitudinal,
    );
    side_by_side(
        "Lateral-directional: (2.111a-c) as printed | projected Jacobians (2.108)",
        &d.chapter_lateral,
        &d.lateral,
    );
    list_differences(
        "Printed minus exact at the default reference, longitudinal",
        &d.longitudinal_differences,
    );
    list_differences("... lateral-directional", &d.lateral_differences);

    // A steady pull-up in body axes that are not stability axes.
    let mut pull = ac.clone();
    pull.reference.q = 0.1;
    pull.reference.alpha = 0.1;
    let w0 = pull.reference.v0()[2];
    println!(
        "\n== The same aircraft at q0 = {} rad/s, alpha = {} rad (W0 = {:.4} m/s) ==",
        pull.reference.q, pull.reference.alpha, w0
    );
    let rep = linearize_report(&pull)?;
    let Some(d) = &rep.decoupled else {
        println!("this reference does not decouple");
        return Ok(());
    };
    list_differences(
        "Longitudinal, printed minus exact",
        &d.longitudinal_differences,
    );
    list_differences(
        "Lateral-directional, printed minus exact",
        &d.lateral_differences,
    );

    let mut ids: Vec<&str> = d
        .longitudinal_differences
        .iter()
        .chain(&d.lateral_differences)
        .flat_map(|x| x.errata.iter().copied())
        .collect();
    ids.sort_unstable();
    ids.dedup();
    println!("\nThe errata involved (docs/errata.md):");
    for e in ERRATA.iter().filter(|e| ids.contains(&e.id)) {
        println!(
            "  {} {}: printed {}; exact {}.",
            e.id, e.entry, e.printed, e.exact
        );
        println!("     Agree when {}. Why: {}.", e.holds_when, e.cause);
    }
    Ok(())
}
