//! Stability and control derivatives of a nonlinear model at a trim, in the
//! chapter's convention (2.87)-(2.89), extracted by dual numbers.
//!
//! With `qbar0 = 1/2 rho Vref^2` frozen at the trim, the derivative of a
//! force coefficient with respect to an argument is the derivative of the
//! total aerodynamic and propulsive force divided by `qbar0 S` and by the
//! argument's scale: `CX_u = (Vref / (qbar0 S)) dX/dU`, `CX_q = (2 Vref /
//! c) / (qbar0 S) dX/dq`, `CX_udot = (2 Vref^2 / c) / (qbar0 S) dX/dU'`,
//! `CX_de = dX/d(de) / (qbar0 S)`; moment coefficients are divided by
//! `qbar0 S b` (roll, yaw) or `qbar0 S c` (pitch). Because the dynamic
//! pressure is frozen, `CX_u` contains the `2 CX0`-type terms of the change
//! of dynamic pressure with speed, and because alpha-dot is `(U W' - W U') /
//! (U^2 + W^2)`, a model with alpha-dot terms has `udot` derivatives when
//! `W0 != 0`. The derivative aircraft built from the table
//! ([`derivative_aircraft`]) has exactly the nonlinear model's `M, K, U`
//! (so `A, B`) at the trim: its reference coefficients are computed to make
//! the trim an equilibrium, and its first derivatives are these.

use crate::aero::buildup::NonlinearAircraft;
use crate::aero::stability_derivatives::{
    arg, DerivativeAircraft, DerivativeTable, N_ARGUMENTS, N_COEFFICIENTS,
};
use crate::analysis::linearize::jacobian_of;
use crate::analysis::trim::TrimResult;
use crate::error::Result;
use crate::model::aerodynamics::{AeroModel, AirData};
use crate::model::equations::state;
use nalgebra::{SVector, Vector3};
use num_dual::DualSVec64;

/// The derivative table of the nonlinear model's aerodynamic and
/// propulsive actions at a trim (see the module docs for the scalings).
pub fn derivative_table<A: AeroModel>(
    ac: &NonlinearAircraft<A>,
    t: &TrimResult,
) -> DerivativeTable {
    type D = DualSVec64<N_ARGUMENTS>;
    let x = &t.state;
    let xd = &t.xdot;
    let seed = |v: f64, k: usize| D::from_re(v).derivative(k);
    let air = AirData {
        v: Vector3::new(
            seed(x[state::U], arg::U),
            seed(x[state::V], arg::BETA),
            seed(x[state::W], arg::ALPHA),
        ),
        omega: Vector3::new(
            seed(x[state::P], arg::P),
            seed(x[state::Q], arg::Q),
            seed(x[state::R], arg::R),
        ),
        v_dot: Vector3::new(
            seed(xd[state::U], arg::UDOT),
            seed(xd[state::V], arg::BETADOT),
            seed(xd[state::W], arg::ALPHADOT),
        ),
        controls: SVector::<D, 4>::from_fn(|i, _| seed(t.controls[i], arg::DT + i)),
        rho: D::from_re(t.rho),
        altitude: t.air.altitude.map(D::from_re),
        speed_of_sound: t.air.speed_of_sound.map(D::from_re),
    };
    let act = ac.aero.actions(&air);
    let mut f = SVector::<D, 6>::zeros();
    for i in 0..3 {
        f[i] = act.force[i];
        f[i + 3] = act.moment[i];
    }
    let j = jacobian_of(&f);
    let v = t.airspeed;
    let g = &ac.geometry;
    let qs = 0.5 * t.rho * v * v * g.s;
    let d = [g.b, g.c, g.b];
    let e = [g.c, g.b, g.c];
    let arg_scale = |k: usize| -> f64 {
        match k {
            arg::U | arg::BETA | arg::ALPHA => v,
            arg::P | arg::Q | arg::R => 2.0 * v / d[k - arg::P],
            arg::UDOT | arg::BETADOT | arg::ALPHADOT => 2.0 * v * v / e[k - arg::UDOT],
            _ => 1.0,
        }
    };
    let mut table = DerivativeTable::default();
    for i in 0..N_COEFFICIENTS {
        let row_scale = if i < 3 { qs } else { qs * d[i - 3] };
        for k in 0..N_ARGUMENTS {
            table.values[(i, k)] = j[(i, k)] * arg_scale(k) / row_scale;
        }
    }
    table
}

/// The derivative aircraft (the chapter's model) of a nonlinear aircraft at
/// a trim: same mass and geometry, the trim as its reference, and the
/// extracted derivatives.
pub fn derivative_aircraft<A: AeroModel>(
    ac: &NonlinearAircraft<A>,
    t: &TrimResult,
) -> Result<DerivativeAircraft> {
    let d = DerivativeAircraft {
        name: format!("{} (derivatives at the trim)", ac.name),
        mass: ac.mass,
        geometry: ac.geometry,
        reference: t.chapter_reference(ac.g),
        derivatives: derivative_table(ac, t),
    };
    d.validate()?;
    Ok(d)
}
