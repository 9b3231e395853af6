//! The two models integrated: the nonlinear one, `x'` solved from
//! `F(x', x, u) = 0` (2.36) by Newton's method at every evaluation
//! ([`solve_xdot`]), and the linear one `dx' = A dx + B du` (2.103).

use super::input::InputSignal;
use super::integrate::{integrate, TimeHistory};
use super::options::SimulationOptions;
use crate::analysis::linearize::{
    constant, diagnose_mass_matrix, invert_checked, jacobian_of, reference_xdot, seed, values,
    ImplicitSystem, Linearization,
};
use crate::error::{Error, Result};
use crate::model::aerodynamics::{AeroModel, N_CONTROLS};
use crate::model::equations::{state, InputVector, RigidAircraft, StateVector, N_STATES};
use nalgebra::SMatrix;

// ---------------------------------------------------------------------------
// the implicit solve

/// Most Newton iterations for `x'` in one evaluation.
pub const MAX_NEWTON_ITERATIONS: usize = 20;

/// Solve the implicit equations `F(x', x, u) = 0` for `x'` by Newton's
/// method from the guess `xdot`, with `M = dF/dx'` from vector dual numbers
/// seeded on `x'` only (one residual evaluation gives `F` and `M`).
/// Converged when the last Newton correction is below `1e-12 (1 +
/// max|x'|)` in every component (one correction for a model affine in
/// `x'`, such as the chapter's).
///
/// Errors: [`Error::SingularMass`] when `M` is singular or has a condition
/// number above `1e14` (the message names the physical cause:
/// Euler singularity, or an alpha-dot/beta-dot force derivative cancelling
/// the mass); [`Error::OutOfRange`] when the iteration does not converge
/// or gives a non-finite `x'`.
pub fn solve_xdot<S: ImplicitSystem<N_STATES, N_CONTROLS>>(
    sys: &S,
    xdot: &StateVector<f64>,
    x: &StateVector<f64>,
    u: &InputVector<f64>,
) -> Result<StateVector<f64>> {
    let xc = constant(x);
    let uc = constant(u);
    let mut xd = *xdot;
    let mut last = f64::INFINITY;
    for _ in 0..MAX_NEWTON_ITERATIONS {
        let f = sys.residual(&seed(&xd), &xc, &uc);
        let m: SMatrix<f64, N_STATES, N_STATES> = jacobian_of(&f);
        let r = values(&f);
        let minv = invert_checked(&m, "M = dF/dx'").map_err(|e| match e {
            Error::SingularMass { condition, cond } => Error::SingularMass {
                condition: diagnose_mass_matrix(&m).unwrap_or(condition),
                cond,
            },
            e => e,
        })?;
        let dx = minv * r;
        xd -= dx;
        if let Some(i) = xd.iter().position(|v| !v.is_finite()) {
            return Err(Error::OutOfRange {
                field: format!("d{}/dt", state::NAMES[i]),
                value: xd[i],
                reason: "Newton on F(x', x, u) = 0 gave a non-finite state derivative".into(),
            });
        }
        last = dx.amax();
        if last <= 1e-12 * (1.0 + xd.amax()) {
            return Ok(xd);
        }
    }
    Err(Error::OutOfRange {
        field: "x' (Newton correction)".into(),
        value: last,
        reason: format!(
            "Newton on F(x', x, u) = 0 did not converge in {MAX_NEWTON_ITERATIONS} iterations"
        ),
    })
}

// ---------------------------------------------------------------------------
// the two models

/// The nonlinear response of a rigid aircraft to `input` about the reference
/// `(x0, u0)` (state and input vectors, SI, in the order of [`state`] and
/// [`input`](crate::model::equations::input)): the perturbation `dx(t) = x(t) -
/// x_ref(t)` with `x_ref(t) = x0 + x0' t` (see the module documentation),
/// `x(0) = x0 + opts.initial_perturbation`, `u(t) = u0 + du(t)`.
///
/// Every evaluation of the right-hand side solves `F(x', x, u) = 0` for
/// `x'` with [`solve_xdot`], warm-started from the previous solution.
pub fn simulate_nonlinear<A: AeroModel>(
    ac: &RigidAircraft<A>,
    x0: &StateVector<f64>,
    u0: &InputVector<f64>,
    input: &InputSignal,
    opts: &SimulationOptions,
) -> Result<TimeHistory> {
    check_reference(x0, u0)?;
    let xd0 = reference_xdot(x0)?;
    let mut guess = xd0;
    let mut f = |t: f64, dx: &StateVector<f64>, du: &InputVector<f64>| {
        let x = x0 + xd0 * t + dx;
        let u = u0 + du;
        let xd = solve_xdot(ac, &guess, &x, &u).map_err(|e| at_time(e, t))?;
        guess = xd;
        Ok(xd - xd0)
    };
    integrate("nonlinear", &mut f, input, opts)
}

/// Add the time and the model to an error of the implicit solve.
fn at_time(e: Error, t: f64) -> Error {
    match e {
        Error::OutOfRange {
            field,
            value,
            reason,
        } => Error::OutOfRange {
            field: format!("{field} at t = {t:.6} s (nonlinear model)"),
            value,
            reason,
        },
        Error::SingularMass { condition, cond } => Error::SingularMass {
            condition: format!("{condition}, at t = {t:.6} s of the nonlinear response"),
            cond,
        },
        e => e,
    }
}

/// The response of a linear model `dx' = A dx + B du` (state units per s)
/// to `input`, from `dx(0) = opts.initial_perturbation`.
pub fn simulate_state_space(
    a: &SMatrix<f64, N_STATES, N_STATES>,
    b: &SMatrix<f64, N_STATES, N_CONTROLS>,
    input: &InputSignal,
    opts: &SimulationOptions,
) -> Result<TimeHistory> {
    if a.iter().chain(b.iter()).any(|v| !v.is_finite()) {
        return Err(Error::InvalidParameter {
            field: "A, B".into(),
            reason: "the state-space matrices have a non-finite entry".into(),
        });
    }
    let mut f = |_t: f64, dx: &StateVector<f64>, du: &InputVector<f64>| Ok(a * dx + b * du);
    integrate("linear", &mut f, input, opts)
}

/// The response of a linearization (from [`linearize_aircraft`]) to
/// `input`; see [`simulate_state_space`].
///
/// [`linearize_aircraft`]: crate::analysis::linearize::linearize_aircraft
pub fn simulate_linear(
    lin: &Linearization<N_STATES, N_CONTROLS>,
    input: &InputSignal,
    opts: &SimulationOptions,
) -> Result<TimeHistory> {
    simulate_state_space(&lin.a, &lin.b, input, opts)
}

pub(super) fn check_reference(x0: &StateVector<f64>, u0: &InputVector<f64>) -> Result<()> {
    if let Some(i) = x0.iter().position(|v| !v.is_finite()) {
        return Err(Error::InvalidParameter {
            field: format!("x0.{}", state::NAMES[i]),
            reason: format!("the reference state must be finite, got {}", x0[i]),
        });
    }
    if let Some(i) = u0.iter().position(|v| !v.is_finite()) {
        return Err(Error::InvalidParameter {
            field: format!("u0.{}", crate::model::equations::input::NAMES[i]),
            reason: format!("the reference input must be finite, got {}", u0[i]),
        });
    }
    Ok(())
}
