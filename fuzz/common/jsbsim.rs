//! The JSBSim loader's contract on one file, shared by the fuzz target
//! `jsbsim_aircraft` and by `tests/all/loader_bytes.rs` (both include this
//! file with `#[path]`):
//!
//! * `flightlin::io::jsbsim::load` never panics; what it refuses is an
//!   `Error::File` with a path and a reason;
//! * what it accepts has a finite, positive mass, a positive definite
//!   inertia (JSBSim's inertias that no mass distribution has are kept, so
//!   `MassProperties::validate` is not asked), finite positive geometry,
//!   ordered control limits and a finite `g`, and every value of its model
//!   (held properties, constants, table breakpoints and data, metrics, the
//!   reference point, the thrusters) is finite;
//! * its actions at one plain state (50 m/s, alpha 0.05 rad, beta 0.02 rad,
//!   small rates, mid controls, ISA 1000 m) evaluate without a panic, and
//!   are finite whenever the model is *tame*: every number in it at most
//!   1e15 in magnitude, the metrics and the weight at least 1e-15 (the
//!   breakpoints of a table may be as close as they like: JSBSim's
//!   interpolation factor is at most 1 however close), and none of the
//!   operations that are partial or overflow on tame arguments (`pow`,
//!   `mod`, `tan`, `asin`, `acos`, `exp`, `ln`, `log2`, `log10`, `sqrt`,
//!   and `quotient` but by a constant of at least 1e-15 or by the weight or
//!   `qbar S`, as the import's own quotients). A non-finite action of a
//!   tame model is a bug of the import, not of the file;
//! * the exact linearization there (dual numbers) returns without a panic.
//!
//! The engine and thruster files of the seeds (`jet`, `direct`: those of
//! `tests/data/jsbsim/aircraft/mini/Engines/`) are written beside the file
//! by [`prepare_dir`], so that `<engine file="jet">` resolves; every other
//! include of a fuzzed file is looked for in that private folder only.

use flightlin::aero::buildup::NonlinearAircraft;
use flightlin::aero::jsbsim::expr::{Expr, PropId, Unary};
use flightlin::aero::jsbsim::table::Grid;
use flightlin::aero::jsbsim::{JsbsimModel, Source};
use flightlin::analysis::linearize::linearize_aircraft;
use flightlin::model::aerodynamics::{AeroModel, AirData};
use flightlin::model::atmosphere::{Atmosphere, Isa};
use nalgebra::{SVector, Vector3};
use std::path::Path;

/// The engine and thruster files a seed's `<engine file="jet">` and
/// `<thruster file="direct">` include, by their path in the folder.
pub const ENGINE_FILES: [(&str, &str); 2] = [
    (
        "Engines/jet.xml",
        include_str!("../../tests/data/jsbsim/aircraft/mini/Engines/jet.xml"),
    ),
    (
        "Engines/direct.xml",
        include_str!("../../tests/data/jsbsim/aircraft/mini/Engines/direct.xml"),
    ),
];

/// The largest magnitude of a number of a tame model.
pub const TAME_MAX: f64 = 1e15;

/// What the loader did with a file.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Refused: the `Error::File`'s path and reason.
    Refused { path: String, reason: String },
    /// Loaded; `tame` as in the module's doc, `finite` whether the actions
    /// at the plain state are finite (always true when `tame`).
    Loaded { tame: bool, finite: bool },
}

/// Write the engine and thruster files of the seeds into `dir`.
pub fn prepare_dir(dir: &Path) {
    for (rel, text) in ENGINE_FILES {
        let p = dir.join(rel);
        std::fs::create_dir_all(p.parent().expect("a folder")).expect("mkdir");
        std::fs::write(p, text).expect("write an engine file");
    }
}

/// `f(breakpoints, values)` holds for every axis of a table's grid (the
/// values given with the rows of a leaf), and each leaf's values fill its
/// rows and columns.
fn grid_all(g: &Grid, f: &mut impl FnMut(&[f64], &[f64]) -> bool) -> bool {
    match g {
        Grid::Leaf { rows, cols, data } => {
            data.len() == rows.len() * cols.len().max(1)
                && f(rows, data)
                && (cols.is_empty() || f(cols, &[]))
        }
        Grid::Nested { breakpoints, subs } => {
            breakpoints.len() == subs.len()
                && !subs.is_empty()
                && f(breakpoints, &[])
                && subs.iter().all(|s| grid_all(s, f))
        }
    }
}

/// A divisor of a tame quotient: a constant of magnitude in `[1 /
/// TAME_MAX, TAME_MAX]`, or one of the properties `positive` (the weight,
/// `qbar S`: positive at the plain state of a tame aircraft).
fn tame_divisor(e: &Expr, positive: &[PropId]) -> bool {
    match e {
        Expr::Const(c) => (1.0 / TAME_MAX..=TAME_MAX).contains(&c.abs()),
        Expr::Prop(p) => positive.contains(p),
        _ => false,
    }
}

/// Every number of an expression within [`TAME_MAX`], and none of the
/// partial operations (a quotient only by a [`tame_divisor`]).
fn tame_expr(e: &Expr, positive: &[PropId]) -> bool {
    every_node(e, |n| match n {
        Expr::Const(c) => c.abs() <= TAME_MAX,
        // the import's own quotients (aerosurface_scale's by its domain,
        // the load factor by the weight, the lift coefficient by qbar S)
        // divide by a constant or by a property positive at the state
        Expr::Quotient(_, b) => tame_divisor(b, positive),
        Expr::Pow(..) | Expr::Mod(..) => false,
        Expr::Unary(op, _) => !matches!(
            op,
            Unary::Tan
                | Unary::Asin
                | Unary::Acos
                | Unary::Exp
                | Unary::Ln
                | Unary::Log2
                | Unary::Log10
                | Unary::Sqrt
        ),
        Expr::Table(t) => grid_all(&t.grid, &mut |bp, data| {
            bp.iter().chain(data).all(|x| x.abs() <= TAME_MAX)
        }),
        _ => true,
    })
}

/// Every number of an expression finite, its tables' breakpoints strictly
/// increasing.
fn finite_expr(e: &Expr) -> bool {
    every_node(e, |n| match n {
        Expr::Const(c) => c.is_finite(),
        Expr::Table(t) => {
            t.args.len() == t.grid.dims()
                && grid_all(&t.grid, &mut |bp, data| {
                    !bp.is_empty()
                        && bp.iter().chain(data).all(|x| x.is_finite())
                        && bp.windows(2).all(|w| w[1] > w[0])
                })
        }
        _ => true,
    })
}

/// Whether `ok` holds at every node of `e` (its tables' arguments too).
fn every_node(e: &Expr, mut ok: impl FnMut(&Expr) -> bool) -> bool {
    let mut all = true;
    e.visit(&mut |n| all &= ok(n));
    all
}

/// Every expression of the model (the program, the axes, the reference
/// point's shift, the thrusters).
fn expressions(m: &JsbsimModel) -> Vec<&Expr> {
    let mut out: Vec<&Expr> = m.program.iter().map(|(_, e)| e).collect();
    out.extend(m.force.iter().chain(&m.force_at_cg).chain(&m.moment));
    out.extend(m.arp_shift.iter());
    out.extend(m.thrusters.iter().map(|t| &t.thrust));
    out
}

/// Assert the static part of the contract on an accepted aircraft; whether
/// its model is tame.
fn check_accepted(ac: &NonlinearAircraft<JsbsimModel>) -> bool {
    let m = &ac.mass;
    for v in [m.m, m.jx, m.jy, m.jz, m.jxz, ac.g] {
        assert!(
            v.is_finite(),
            "accepted a non-finite mass or g: {:?}",
            ac.mass
        );
    }
    assert!(m.m > 0.0 && m.jx > 0.0 && m.jy > 0.0 && m.jz > 0.0, "{m:?}");
    assert!(
        m.jx * m.jz > m.jxz * m.jxz,
        "inertia not positive definite: {m:?}"
    );
    let g = &ac.geometry;
    assert!(
        [g.s, g.b, g.c].iter().all(|x| x.is_finite() && *x > 0.0),
        "geometry {g:?}"
    );
    for i in 0..4 {
        let (lo, hi) = (ac.limits.lower[i], ac.limits.upper[i]);
        assert!(!lo.is_nan() && !hi.is_nan() && lo <= hi, "limits {lo} {hi}");
    }
    let model = &ac.aero;
    let held: Vec<f64> = model
        .table
        .props
        .iter()
        .filter_map(|p| match p.source {
            Source::Held(v) => Some(v),
            _ => None,
        })
        .collect();
    assert!(
        held.iter().all(|v| v.is_finite()),
        "a held property is not finite: {:?}",
        model
            .table
            .props
            .iter()
            .filter(|p| matches!(p.source, Source::Held(v) if !v.is_finite()))
            .collect::<Vec<_>>()
    );
    let mut numbers: Vec<f64> = model.metrics.to_vec();
    numbers.extend(model.arp_from_cg.iter());
    numbers.push(model.start_thrust);
    for t in &model.thrusters {
        numbers.extend(t.direction.iter().chain(t.position.iter()));
    }
    assert!(
        numbers.iter().all(|v| v.is_finite()),
        "a metric, the reference point, the start thrust or a thruster is not finite: {numbers:?}"
    );
    let exprs = expressions(model);
    assert!(
        exprs.iter().all(|e| finite_expr(e)),
        "a constant or table of the model is not finite, or a table is malformed"
    );
    let positive: Vec<PropId> = ["inertia/weight-lbs", "aero/qbar-area"]
        .iter()
        .filter_map(|n| model.table.find(n))
        .collect();
    let weight = m.m * ac.g;
    numbers.iter().chain(&held).all(|v| v.abs() <= TAME_MAX)
        && model.metrics.iter().all(|v| *v >= 1.0 / TAME_MAX)
        && weight >= 1.0 / TAME_MAX
        && exprs.iter().all(|e| tame_expr(e, &positive))
}

/// The plain state: body velocity (m/s), rates (rad/s), controls (thrust
/// N per engine, elevator, aileron and rudder commands).
pub fn plain_state() -> (Vector3<f64>, Vector3<f64>, SVector<f64, 4>) {
    let (v, alpha, beta) = (50.0_f64, 0.05_f64, 0.02_f64);
    let vel = Vector3::new(
        v * alpha.cos() * beta.cos(),
        v * beta.sin(),
        v * alpha.sin() * beta.cos(),
    );
    (
        vel,
        Vector3::new(0.1, -0.05, 0.02),
        SVector::from([1000.0, 0.1, -0.1, 0.05]),
    )
}

/// Load `path` and check the contract (module doc); panics on a breach.
pub fn check_file(path: &Path) -> Outcome {
    let ac = match flightlin::io::jsbsim::load(path) {
        Ok(ac) => ac,
        Err(flightlin::Error::File { path, reason }) => {
            assert!(!path.is_empty(), "an error without a path: {reason}");
            assert!(!reason.is_empty(), "an error without a reason: {path}");
            return Outcome::Refused { path, reason };
        }
        Err(e) => panic!("not an Error::File: {e:?}"),
    };
    let tame = check_accepted(&ac);
    let (vel, omega, u) = plain_state();
    let air = Isa.ambient(1000.0);
    let data = AirData::new(vel, omega, Vector3::new(0.1, 0.0, -0.2), u, air);
    let a = ac.aero.actions(&data);
    let finite = a.force.iter().chain(a.moment.iter()).all(|x| x.is_finite());
    assert!(
        finite || !tame,
        "the actions of a tame model are not finite at the plain state: {a:?}"
    );
    // the properties the CLI's `actions` prints, and the exact Jacobians
    let _ = ac.aero.properties(&data);
    let mut x0 = SVector::<f64, 9>::zeros();
    x0.fixed_rows_mut::<3>(0).copy_from(&vel);
    x0.fixed_rows_mut::<3>(3).copy_from(&omega);
    if let Ok(rigid) = ac.at_altitude(1000.0) {
        let _ = linearize_aircraft(&rigid, &x0, &u);
    }
    Outcome::Loaded { tame, finite }
}
