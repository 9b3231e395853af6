//! The trim in general form ([`GeneralTrim`], [`trim_general`]): the user
//! names the free [`TrimVariable`]s and as many [`Constraint`]s; every other
//! quantity is held fixed.

use super::equations::{Params, Rule, Setup};
use super::{below, solve, Constraint, TrimOptions, TrimPoint, TrimResult, TrimVariable};
use crate::aero::buildup::{ModelChecks, NonlinearAircraft};
use crate::error::{Error, Result};
use crate::model::aerodynamics::AeroModel;
use crate::model::atmosphere::{Atmosphere, Isa};
use crate::model::equations::row;

/// A trim in general form: the user names the free variables and as many
/// constraints; every other quantity of `point` is held fixed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneralTrim<const N: usize> {
    /// Altitude (m).
    pub altitude: f64,
    /// Flight-path angle `gamma` (rad) of [`Constraint::ClimbRate`].
    pub gamma: f64,
    /// Fixed values, and the starting values of the free variables.
    pub point: TrimPoint,
    /// The unknowns.
    pub free: [TrimVariable; N],
    /// The equations, as many as unknowns.
    pub constraints: [Constraint; N],
}

pub(super) fn check_general<M: Atmosphere, const N: usize>(
    spec: &GeneralTrim<N>,
    atm: &M,
) -> Result<()> {
    for i in 0..N {
        for k in 0..i {
            if spec.free[i] == spec.free[k] {
                return Err(Error::InvalidParameter {
                    field: spec.free[i].name().into(),
                    reason: "named twice as a free variable".into(),
                });
            }
            if spec.constraints[i] == spec.constraints[k] {
                return Err(Error::InvalidParameter {
                    field: spec.constraints[i].name().into(),
                    reason: "named twice as a constraint".into(),
                });
            }
        }
        if let Constraint::Dynamics(r) = spec.constraints[i] {
            if r > row::N {
                return Err(Error::InvalidParameter {
                    field: "constraints".into(),
                    reason: format!("Dynamics({r}): dynamic rows are 0 (X) to 5 (N)"),
                });
            }
        }
    }
    let p = &spec.point;
    for v in TrimVariable::ALL {
        if !p.get(v).is_finite() {
            return Err(Error::InvalidParameter {
                field: v.name().into(),
                reason: format!("must be finite, got {}", p.get(v)),
            });
        }
    }
    if !p.psi.is_finite() || !spec.gamma.is_finite() {
        return Err(Error::InvalidParameter {
            field: "psi/gamma".into(),
            reason: "must be finite".into(),
        });
    }
    if !spec.free.contains(&TrimVariable::Airspeed) && !below(0.0, p.airspeed) {
        return Err(Error::OutOfRange {
            field: "airspeed".into(),
            value: p.airspeed,
            reason: "must be positive (m/s)".into(),
        });
    }
    atm.check_altitude(spec.altitude)
}

/// Trim in general form: the free variables of `spec` are found so that its
/// constraints hold; every other quantity of `spec.point` stays fixed.
/// Residuals of the equations not among the constraints are reported, and
/// must vanish too (otherwise [`Error::TrimNotConverged`] names the one
/// that does not).
/// In the ISA: [`trim_general_in`] with [`Isa`].
pub fn trim_general<A: AeroModel + ModelChecks, const N: usize>(
    ac: &NonlinearAircraft<A>,
    spec: &GeneralTrim<N>,
    opts: &TrimOptions,
) -> Result<TrimResult> {
    trim_general_in(ac, spec, opts, &Isa)
}

/// [`trim_general`] in the atmosphere `atm` (or a
/// [`crate::model::atmosphere::FixedDensity`]): density, altitude and speed
/// of sound at `spec.altitude` from it.
pub fn trim_general_in<A: AeroModel + ModelChecks, M: Atmosphere, const N: usize>(
    ac: &NonlinearAircraft<A>,
    spec: &GeneralTrim<N>,
    opts: &TrimOptions,
    atm: &M,
) -> Result<TrimResult> {
    check_general(spec, atm)?;
    if !spec.free.contains(&TrimVariable::Airspeed) {
        ac.aero.check_airspeed(spec.point.airspeed)?;
    }
    let (setup, par) = general_setup(spec, opts, atm);
    solve(ac, atm, spec.altitude, &setup, &par, opts, None)
}

pub(super) fn general_setup<M: Atmosphere, const N: usize>(
    spec: &GeneralTrim<N>,
    opts: &TrimOptions,
    atm: &M,
) -> (Setup<N>, Params<f64>) {
    let mut base = spec.point;
    if let Some(s) = &opts.start {
        for v in spec.free {
            base.set(v, s.get(v));
        }
    }
    (
        Setup {
            free: spec.free,
            eqs: spec.constraints,
            theta_from_gamma: false,
            turn_attitude: false,
            rule: Rule::None,
        },
        Params {
            base,
            speed: base.airspeed,
            gamma: spec.gamma,
            load_factor: 1.0,
            air: atm.ambient(spec.altitude),
        },
    )
}
