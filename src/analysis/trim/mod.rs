//! Trim: the reference conditions of the chapter (2.37) for a nonlinear
//! aircraft, found by Newton's method (with backtracking, and a
//! Levenberg-Marquardt step as fallback) on the residual `F(x', x, u)` of
//! (2.36), with the exact Jacobian of the residual with respect to the
//! unknowns from static vector dual numbers (`DualSVec64<N>`, or
//! [`crate::model::jet::Jet64`] for 3 and 6 unknowns, seeded by hand; nothing is
//! allocated in the loop). Near the solution a full step that contracts the
//! residual 100-fold is followed by up to two chord steps, which reuse the
//! last Jacobian and its factors with one real evaluation each (each must
//! contract the residual 10-fold, else Newton resumes with a new Jacobian).
//!
//! # The trim variables and the state they give
//!
//! A trim is a [`TrimPoint`]: airspeed `V` (m/s), angle of attack `alpha`
//! and sideslip `beta` (rad), Euler angles `phi, theta, psi` (rad), the
//! Euler-angle rates `theta' ` and `psi'` (rad/s; `phi' = 0`), and the
//! controls `(dT, de, da, dr)`. The state follows from them:
//!
//! * `U = V cos(alpha) cos(beta)`, `V = V sin(beta)`, `W = V sin(alpha)
//!   cos(beta)` (body axes, m/s);
//! * `omega = S321(e) (0, theta', psi')` (2.4): for a steady turn `p =
//!   -psi' sin(theta)`, `q = psi' cos(theta) sin(phi)`, `r = psi' cos(theta)
//!   cos(phi)` (bench W3); for a pull-up at `phi = 0`, `q = theta'`;
//! * `x' = (v' = 0, omega' = 0, e' = (0, theta', psi'))`, the reference
//!   derivative of [`crate::analysis::linearize::reference_xdot`], so the kinematic
//!   rows vanish by construction.
//!
//! # Equations and scaling
//!
//! The dynamic rows of (2.36a-f) are scaled to accelerations: the force rows
//! divided by the mass (m/s^2), the moment rows multiplied by `J^-1`
//! (rad/s^2). Constraints: the climb rate `h' = U sin(theta) - V sin(phi)
//! cos(theta) - W cos(phi) cos(theta)` (m/s) equal to `V sin(gamma)`
//! ([`Constraint::ClimbRate`]), and the lateral load factor (the ball
//! centred, [`Constraint::LateralLoadFactor`]) `n_y = (V' + r U - p W) / g -
//! cos(theta) sin(phi)`, which equals `Y / (m g)` (aerodynamic and
//! propulsive side force) wherever the `Y` row holds; the result reports
//! `Y / (m g)` itself. Newton stops when the largest scaled residual is
//! below `1e-12` or the step below `1e-14` (bench README); every residual
//! is reported by name.
//!
//! # Flight conditions ([`Maneuver`])
//!
//! * [`Maneuver::Straight`]: straight flight at flight-path angle `gamma`
//!   (level at 0): unknowns `alpha, de, dT`, `theta = alpha + gamma`, wings
//!   level, no sideslip; equations `U' = W' = q' = 0` (bench W2).
//! * [`Maneuver::Turn`]: a steady coordinated turn at `gamma` given the turn
//!   rate `psi'`, the bank angle or the load factor: unknowns `alpha, beta,
//!   phi (or psi'), theta, dT, de, da, dr`; equations: the six accelerations,
//!   the climb rate, and zero lateral load factor (bench W3) or, with
//!   [`Coordination::ZeroSideslip`], `beta = 0` (then `beta` is not an
//!   unknown). A zero-lateral-load turn whose rate is given (by itself or by
//!   the load factor) is solved first in reduced form: the two kinematic
//!   constraints give `phi` and `theta` in closed form from `alpha` and
//!   `beta` ([`coordinated_turn_attitude`]), which leaves six unknowns
//!   `alpha, beta, dT, de, da, dr` for the six accelerations (the start's
//!   `phi` and `theta` are then not used). If that form fails, the turn is
//!   solved in the full form above from the start as given (so a turn that
//!   cannot be trimmed runs up to twice `max_iterations`, and its error is
//!   the full form's). Every solution of the reduced form is one of the
//!   full form (its residuals, both constraints among them, are checked the
//!   same way); [`trim_jacobian`], [`free_variables`] and [`tangent`] use
//!   the full form.
//! * [`Maneuver::PullUp`]: a pull-up or push-over at normal load factor `n`,
//!   wings level: `q0 = theta' = (n - cos(gamma)) g / V`; a frozen-time
//!   reference (`theta' = q0 != 0`), flagged `steady = false`.
//! * [`Maneuver::Sideslip`]: steady-heading sideslip at a given `beta`:
//!   unknowns `alpha, phi, theta, dT, de, da, dr`, the six accelerations and
//!   the climb rate.
//! * [`GeneralTrim`]: the user names the free [`TrimVariable`]s and as many
//!   [`Constraint`]s.
//!
//! Failures are typed: [`Error::TrimNotConverged`] (with how close it got
//! and the worst equation), [`Error::OutOfRange`] (a control beyond its
//! limit, naming it and the value it would need; an altitude or model
//! argument outside its range; a solution with an angle beyond 90 deg).
//! A result is never NaN.
//!
//! The tangent `d(trim)/d(speed, altitude, gamma, turn rate, ...)` comes
//! from the implicit-function theorem with the same Jacobians
//! ([`tangent`]).
//!
//! ```
//! use flightlin::io::aircraft_file::buildup::load;
//! use flightlin::analysis::trim::{trim, FlightCondition, TrimOptions};
//! let ac = load(concat!(env!("CARGO_MANIFEST_DIR"), "/aircraft/trainer.toml")).unwrap();
//! let r = trim(&ac, &FlightCondition::level(60.0, 1000.0), &TrimOptions::default()).unwrap();
//! assert!((r.alpha - 1.532827555808268e-2).abs() < 1e-12);
//! assert!(r.max_residual < 1e-12);
//! ```

// The trim quantities and the built-in flight conditions.
mod condition;
// The setup of a trim's unknowns and equations, and the scaled equations.
mod equations;
// The trim in general form.
mod general;
// Generated trim equations: their setups, tracing entries and evaluators.
pub mod kernels;
// The linear solves of the Newton steps (elimination, 3x3 closed form).
mod linear_solve;
// Newton's method with chord steps and the Levenberg-Marquardt fallback.
mod newton;
// The options, the result and the report of a converged trim.
mod result;
// Tangents by the implicit-function theorem, and the trim Jacobian.
mod tangents;
// The reduced form of a coordinated turn (attitude in closed form).
mod turn;

pub use condition::{
    Constraint, Coordination, FlightCondition, Maneuver, TrimPoint, TrimVariable, TurnSpec,
};
pub use equations::climb_rate;
pub use general::{trim_general, trim_general_in, GeneralTrim};
pub use result::{
    Convergence, ReferenceQuantities, Residuals, TrimOptions, TrimResult, MAX_RESIDUALS,
};
pub use tangents::{
    free_variables, tangent, tangent_general, tangent_in, trim_jacobian, unknowns, Parameter,
    TrimTangent,
};
pub use turn::coordinated_turn_attitude;

use crate::aero::buildup::{ModelChecks, NonlinearAircraft};
#[cfg(doc)]
use crate::error::Error;
use crate::error::Result;
use crate::model::aerodynamics::AeroModel;
use crate::model::atmosphere::{Atmosphere, Isa};
use equations::{build, Built, Params, RowScale, Setup};
use nalgebra::SVector;
use newton::newton;
use result::finish;
use turn::reduced_turn;

/// `a < b`, false when either is NaN.
#[inline(always)]
fn below(a: f64, b: f64) -> bool {
    a < b
}

/// `a <= b`, false when either is NaN.
#[inline(always)]
fn at_most(a: f64, b: f64) -> bool {
    a <= b
}

/// Trim a nonlinear aircraft at a flight condition in the ISA (see the
/// module docs for the unknowns and equations of each [`Maneuver`]):
/// [`trim_in`] with [`Isa`].
pub fn trim<A: AeroModel + ModelChecks>(
    ac: &NonlinearAircraft<A>,
    cond: &FlightCondition,
    opts: &TrimOptions,
) -> Result<TrimResult> {
    trim_in(ac, cond, opts, &Isa)
}

/// Trim a nonlinear aircraft at a flight condition in the atmosphere `atm`:
/// the density, altitude and speed of sound of the air data are
/// `atm.ambient(cond.altitude)` ([`Atmosphere`]); the condition's altitude
/// is checked by `atm` ([`Atmosphere::check_altitude`]). With a
/// [`crate::model::atmosphere::FixedDensity`] the air data have that
/// density and no altitude or speed of sound (the result records the
/// condition's altitude). With [`Isa`] this is [`trim`], bit for bit.
pub fn trim_in<A: AeroModel + ModelChecks, M: Atmosphere>(
    ac: &NonlinearAircraft<A>,
    cond: &FlightCondition,
    opts: &TrimOptions,
    atm: &M,
) -> Result<TrimResult> {
    cond.validate_in(atm)?;
    // the air data have no derivative at (or near) zero airspeed
    ac.aero.check_airspeed(cond.airspeed)?;
    if opts.start.is_some() {
        return trim_from(ac, cond, opts, atm, false);
    }
    // the bench start, with the model's own start controls where it has
    // them; when Newton fails from there (a basin that leads into a clamped
    // table or a saturated surface), a few starts with the elevator
    // deflected either way before giving up with the first failure
    let hint = ac.aero.start_controls();
    let base = TrimPoint {
        controls: hint.unwrap_or(TrimPoint::default().controls),
        ..TrimPoint::default()
    };
    let first = if hint.is_none() {
        trim_from(ac, cond, opts, atm, true)
    } else {
        let o = TrimOptions {
            start: Some(base),
            ..*opts
        };
        trim_from(ac, cond, &o, atm, true)
    };
    let Err(first_err @ crate::error::Error::TrimNotConverged { .. }) = first else {
        return first;
    };
    for (alpha, de) in RETRY_STARTS {
        let mut start = base;
        start.alpha = alpha;
        start.controls[1] = de;
        let o = TrimOptions {
            start: Some(start),
            ..*opts
        };
        if let Ok(t) = trim_from(ac, cond, &o, atm, true) {
            return Ok(t);
        }
    }
    // straight flight of an aircraft that is not symmetric (a CG off the
    // centreline, an engine's torque): the symmetric unknowns leave a
    // lateral residual; the same flight with the lateral unknowns too is
    // the coordinated turn at turn rate 0 (bank 0, the sideslip, aileron
    // and rudder that cancel the side force, roll and yaw)
    let lateral = matches!(
        &first_err,
        crate::error::Error::TrimNotConverged { residual, worst_equation, .. }
            if residual.is_finite() && ["Y", "L", "N"].contains(&worst_equation.as_str())
    );
    if cond.maneuver == Maneuver::Straight && lateral {
        let straight = FlightCondition {
            maneuver: Maneuver::Turn {
                spec: TurnSpec::TurnRate(0.0),
                coordination: Coordination::ZeroLateralForce,
            },
            ..*cond
        };
        if let Ok(t) = trim_in(ac, &straight, opts, atm) {
            return Ok(t);
        }
    }
    Err(first_err)
}

/// The starts `(alpha, de)` (rad, or the model's own elevator input) tried
/// when the bench start fails: Newton's basin from a start with the
/// elevator at zero can lead past a surface's travel, where the pitching
/// moment no longer depends on it.
const RETRY_STARTS: [(f64, f64); 6] = [
    (0.05, -0.2),
    (0.05, 0.0),
    (0.1, -0.3),
    (0.05, 0.2),
    (0.0, -0.4),
    (0.15, -0.5),
];

/// [`trim_in`] from the start of `opts` (the bench start when none);
/// `bench` applies the bench start's coordinated-turn relations to it.
fn trim_from<A: AeroModel + ModelChecks, M: Atmosphere>(
    ac: &NonlinearAircraft<A>,
    cond: &FlightCondition,
    opts: &TrimOptions,
    atm: &M,
    bench: bool,
) -> Result<TrimResult> {
    let start = opts.start.unwrap_or_default();
    let air = atm.ambient(cond.altitude);
    let (built, par) = build(cond, air, ac.g, &start, bench);
    // the condition goes into the result where it is built (setting it
    // afterwards moved the whole result once more)
    let c = Some(*cond);
    match built {
        Built::S3(s) => solve(ac, atm, cond.altitude, &s, &par, opts, c),
        Built::S7(s) => solve(ac, atm, cond.altitude, &s, &par, opts, c),
        Built::S8(s) => {
            // a coordinated turn of given rate: first in reduced form, six
            // unknowns with `phi`, `theta` from the turn's kinematic
            // constraints in closed form; the full form of eight unknowns
            // (from the start as given) when that fails
            if let Some((r, par_r)) = reduced_turn(&s, &par, ac.g) {
                if let Ok(t) = solve(ac, atm, cond.altitude, &r, &par_r, opts, c) {
                    return Ok(t);
                }
            }
            solve(ac, atm, cond.altitude, &s, &par, opts, c)
        }
    }
}

fn solve<A: AeroModel + ModelChecks, M: Atmosphere, const N: usize>(
    ac: &NonlinearAircraft<A>,
    atm: &M,
    altitude: f64,
    setup: &Setup<N>,
    par: &Params<f64>,
    opts: &TrimOptions,
    condition: Option<FlightCondition>,
) -> Result<TrimResult> {
    // `par.air` is the air at `altitude` (set up with it), so only the
    // check remains
    atm.check_altitude(altitude)?;
    let rigid = ac.in_air(par.air);
    let sc = RowScale::of(&ac.mass)?;
    let mut z0 = SVector::<f64, N>::zeros();
    for i in 0..N {
        z0[i] = par.base.get(setup.free[i]);
    }
    let solved = newton(
        &rigid,
        &sc,
        setup,
        par,
        z0,
        opts,
        ac.aero.generated_kernels(),
    )?;
    finish(
        ac,
        &rigid,
        &sc,
        setup,
        par,
        altitude,
        atm.one_sided(altitude),
        solved,
        opts,
        condition,
    )
}

/// A fixed xorshift sequence in [-0.5, 0.5) (for the unit tests).
#[cfg(test)]
fn random() -> impl FnMut() -> f64 {
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}
