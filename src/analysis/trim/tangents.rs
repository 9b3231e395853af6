//! Tangents of a trim with respect to a parameter of its condition, by the
//! implicit-function theorem ([`tangent`], [`tangent_general`]), and the
//! Jacobian of a trim's equations in its unknowns ([`trim_jacobian`],
//! [`free_variables`], [`unknowns`]).

use super::equations::{build, equations, point_of, Built, Params, RowScale, Rule, Setup};
use super::general::{check_general, general_setup};
use super::linear_solve::solve_linear;
use super::{
    Constraint, FlightCondition, GeneralTrim, TrimOptions, TrimPoint, TrimResult, TrimVariable,
};
use crate::aero::buildup::NonlinearAircraft;
use crate::analysis::linearize::{jacobian_of, seed, values};
use crate::error::{Error, Result};
use crate::model::aerodynamics::AeroModel;
use crate::model::atmosphere::{Atmosphere, Isa};
use crate::model::equations::{InputVector, StateVector};
use nalgebra::{SMatrix, SVector};
use num_dual::{Dual64, DualSVec64};

/// A parameter of the condition for [`tangent`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Parameter {
    /// Airspeed (m/s).
    Speed,
    /// Altitude (m), through the density and the speed of sound of the
    /// atmosphere.
    Altitude,
    /// Flight-path angle (rad).
    Gamma,
    /// Turn rate `psi'` (rad/s), when given.
    TurnRate,
    /// Bank angle (rad), when given.
    Bank,
    /// Load factor of a turn or pull-up, when given.
    LoadFactor,
    /// Sideslip (rad), when given.
    Sideslip,
}

/// The derivative of a trim with respect to one [`Parameter`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimTangent {
    /// The parameter.
    pub parameter: Parameter,
    /// Derivative of every trim quantity (units of the quantity per unit of
    /// the parameter).
    pub point: TrimPoint,
    /// Derivative of the state `x`.
    pub state: StateVector<f64>,
    /// Derivative of the controls.
    pub controls: InputVector<f64>,
}

/// The tangent of a trim with respect to a parameter of its condition, by
/// the implicit-function theorem: `dz/dp = -(dG/dz)^-1 dG/dp` with `G` the
/// scaled equations of the trim, `dG/dz` from `DualSVec64<N>` and `dG/dp`
/// from `Dual64` (for the altitude, through `drho/dh` and `da/dh` of the
/// ISA, one-sided at 11000 m). A parameter that is not given by the
/// condition (the turn rate of a bank-given turn, say) is
/// [`Error::InvalidParameter`]. For a trim made in another atmosphere use
/// [`tangent_in`] with it.
pub fn tangent<A: AeroModel>(
    ac: &NonlinearAircraft<A>,
    result: &TrimResult,
    parameter: Parameter,
) -> Result<TrimTangent> {
    tangent_in(ac, result, parameter, &Isa)
}

/// [`tangent`] of a trim made in the atmosphere `atm` (`trim_in` with the
/// same `atm`): the altitude tangent goes through `atm`'s density and speed
/// of sound. At a fixed density (the result has no altitude in its air) the
/// altitude is [`Error::InvalidParameter`]: the trim does not depend on it.
pub fn tangent_in<A: AeroModel, M: Atmosphere>(
    ac: &NonlinearAircraft<A>,
    result: &TrimResult,
    parameter: Parameter,
    atm: &M,
) -> Result<TrimTangent> {
    let cond = result.condition.ok_or_else(|| Error::InvalidParameter {
        field: "condition".into(),
        reason: "a general-form trim: use tangent_general with its spec".into(),
    })?;
    let (built, mut par) = build(&cond, result.air, ac.g, &result.point, false);
    match built {
        Built::S3(s) => {
            fix_base(&mut par, &s, &result.point);
            tangent_of(ac, result, &s, &par, parameter, atm)
        }
        Built::S7(s) => {
            fix_base(&mut par, &s, &result.point);
            tangent_of(ac, result, &s, &par, parameter, atm)
        }
        Built::S8(s) => {
            fix_base(&mut par, &s, &result.point);
            tangent_of(ac, result, &s, &par, parameter, atm)
        }
    }
}

/// The tangent of a general-form trim (as [`tangent`]); the parameters are
/// the speed, altitude, gamma, and the fixed turn rate, bank or sideslip.
pub fn tangent_general<A: AeroModel, const N: usize>(
    ac: &NonlinearAircraft<A>,
    spec: &GeneralTrim<N>,
    result: &TrimResult,
    parameter: Parameter,
) -> Result<TrimTangent> {
    check_general(spec, &Isa)?;
    let opts = TrimOptions {
        start: Some(result.point),
        ..TrimOptions::default()
    };
    let (setup, par) = general_setup(spec, &opts, &Isa);
    if parameter == Parameter::LoadFactor {
        return Err(Error::InvalidParameter {
            field: "load_factor".into(),
            reason: "a general-form trim has no load-factor parameter".into(),
        });
    }
    tangent_of(ac, result, &setup, &par, parameter, &Isa)
}

fn fix_base<const N: usize>(par: &mut Params<f64>, s: &Setup<N>, p: &TrimPoint) {
    for v in s.free {
        par.base.set(v, p.get(v));
    }
}

fn tangent_of<A: AeroModel, M: Atmosphere, const N: usize>(
    ac: &NonlinearAircraft<A>,
    result: &TrimResult,
    setup: &Setup<N>,
    par: &Params<f64>,
    parameter: Parameter,
    atm: &M,
) -> Result<TrimTangent> {
    let invalid = |why: &str| Error::InvalidParameter {
        field: format!("{parameter:?}"),
        reason: why.into(),
    };
    let free = |v: TrimVariable| setup.free.contains(&v);
    let uses_gamma = setup.theta_from_gamma
        || setup.eqs.contains(&Constraint::ClimbRate)
        || setup.rule != Rule::None;
    match parameter {
        Parameter::Speed if free(TrimVariable::Airspeed) => {
            return Err(invalid("the airspeed is an unknown of this trim"))
        }
        Parameter::Gamma if !uses_gamma => {
            return Err(invalid("this trim does not depend on gamma"))
        }
        Parameter::TurnRate
            if free(TrimVariable::TurnRate) || setup.rule == Rule::TurnFromLoadFactor =>
        {
            return Err(invalid("the turn rate is not given in this condition"))
        }
        Parameter::Bank if free(TrimVariable::Phi) => {
            return Err(invalid("the bank angle is not given in this condition"))
        }
        Parameter::Sideslip if free(TrimVariable::Beta) => {
            return Err(invalid("the sideslip is not given in this condition"))
        }
        Parameter::LoadFactor if setup.rule == Rule::None => {
            return Err(invalid("the load factor is not given in this condition"))
        }
        Parameter::Altitude if result.air.altitude.is_none() => {
            return Err(invalid(
                "a trim at a fixed density does not depend on the altitude",
            ))
        }
        _ => {}
    }
    let rigid = ac.in_air(result.air);
    let sc = RowScale::of(&ac.mass)?;
    let mut z = SVector::<f64, N>::zeros();
    for i in 0..N {
        z[i] = result.point.get(setup.free[i]);
    }
    let pd = par.lifted::<DualSVec64<N>>();
    let jz = jacobian_of(&equations(&rigid, &sc, setup, &pd, &seed(&z)));
    // dG/dp
    let one = Dual64::from_re(0.0).derivative();
    let mut p1 = par.lifted::<Dual64>();
    let zc = z.map(Dual64::from_re);
    match parameter {
        Parameter::Speed => p1.speed += one,
        Parameter::Gamma => p1.gamma += one,
        Parameter::TurnRate => p1.base.turn_rate += one,
        Parameter::Bank => p1.base.phi += one,
        Parameter::Sideslip => p1.base.beta += one,
        Parameter::LoadFactor => p1.load_factor += one,
        Parameter::Altitude => p1.air = atm.ambient(Dual64::from_re(result.altitude) + one),
    }
    let gp = equations(&rigid, &sc, setup, &p1, &zc).map(|g| g.eps);
    let dz = solve_linear(jz, -gp).ok_or_else(|| Error::TrimNotConverged {
        reason:
            "the trim Jacobian dG/dz is singular: no tangent (a turning point of the trim curve)"
                .into(),
        iterations: result.iterations,
        residual: result.max_residual,
        worst_equation: String::new(),
    })?;
    // Derivatives of the point and the state along (dz, dp).
    let zt = SVector::<Dual64, N>::from_fn(|i, _| Dual64::new(z[i], dz[i]));
    let pdual = point_of(setup, &p1, ac.g, &zt);
    let (x, _, u) = pdual.state();
    let dpoint = TrimPoint {
        airspeed: pdual.airspeed.eps,
        alpha: pdual.alpha.eps,
        beta: pdual.beta.eps,
        phi: pdual.phi.eps,
        theta: pdual.theta.eps,
        psi: pdual.psi.eps,
        theta_rate: pdual.theta_rate.eps,
        turn_rate: pdual.turn_rate.eps,
        controls: pdual.controls.map(|c| c.eps),
    };
    Ok(TrimTangent {
        parameter,
        point: dpoint,
        state: x.map(|v| v.eps),
        controls: u.map(|v| v.eps),
    })
}

/// The Jacobian `dG/dz` of a trim's scaled equations with respect to its
/// unknowns at a result, by `DualSVec64<N>` (for tests and diagnostics),
/// with the values `G`. The unknowns of a built-in condition are as in the
/// module docs, in the order `alpha, de, dT` (straight, pull-up) or
/// `alpha, beta, phi|psi', theta, dT, de, da, dr` (turn; without `beta` at
/// zero sideslip), `alpha, phi, theta, dT, de, da, dr` (sideslip).
pub fn trim_jacobian<A: AeroModel, const N: usize>(
    ac: &NonlinearAircraft<A>,
    cond: &FlightCondition,
    z: &SVector<f64, N>,
) -> Result<(SVector<f64, N>, SMatrix<f64, N, N>)> {
    cond.validate()?;
    let (built, par) = build(
        cond,
        Isa.ambient(cond.altitude),
        ac.g,
        &TrimPoint::default(),
        false,
    );
    let rigid = ac.at_altitude(cond.altitude)?;
    let sc = RowScale::of(&ac.mass)?;
    let pd = par.lifted::<DualSVec64<N>>();
    let go = |eqs: SVector<DualSVec64<N>, N>| (values(&eqs), jacobian_of(&eqs));
    let wrong = |n: usize| Error::InvalidParameter {
        field: "N".into(),
        reason: format!("this condition has {n} unknowns, not {N}"),
    };
    macro_rules! arm {
        ($s:expr, $n:expr) => {{
            if $n != N {
                return Err(wrong($n));
            }
            let s = Setup::<N> {
                free: std::array::from_fn(|i| $s.free[i]),
                eqs: std::array::from_fn(|i| $s.eqs[i]),
                theta_from_gamma: $s.theta_from_gamma,
                turn_attitude: $s.turn_attitude,
                rule: $s.rule,
            };
            Ok(go(equations(&rigid, &sc, &s, &pd, &seed(z))))
        }};
    }
    match built {
        Built::S3(s) => arm!(s, 3),
        Built::S7(s) => arm!(s, 7),
        Built::S8(s) => arm!(s, 8),
    }
}

/// The unknowns of a built-in condition, in the order of [`trim_jacobian`]
/// and [`unknowns`].
pub fn free_variables(cond: &FlightCondition) -> Vec<TrimVariable> {
    let (built, _) = build(
        cond,
        Isa.ambient(cond.altitude),
        crate::model::gravity::STANDARD_GRAVITY,
        &TrimPoint::default(),
        false,
    );
    match &built {
        Built::S3(s) => s.free.to_vec(),
        Built::S7(s) => s.free.to_vec(),
        Built::S8(s) => s.free.to_vec(),
    }
}

/// The unknowns `z` of a built-in condition at a trim result, in the order of
/// [`trim_jacobian`].
pub fn unknowns<const N: usize>(
    cond: &FlightCondition,
    result: &TrimResult,
) -> Result<SVector<f64, N>> {
    let free = free_variables(cond);
    if free.len() != N {
        return Err(Error::InvalidParameter {
            field: "N".into(),
            reason: format!("this condition has {} unknowns, not {N}", free.len()),
        });
    }
    Ok(SVector::from_fn(|i, _| result.point.get(free[i])))
}
