//! The nonlinear equations of motion of the rigid aircraft in body axes at
//! the centre of gravity, (2.36a-i), written as the implicit residual
//! `F(x', x, u) = 0`.
//!
//! State `x = (U, V, W, p, q, r, phi, theta, psi)` (m/s, rad/s, rad), input
//! `u = (dT, de, da, dr)` (throttle 0..1, rad). Rows of `F`:
//!
//! * `X, Y, Z` (N): `m (v' + omega x v) - f_a - f_g` (2.36a-c);
//! * `L, M, N` (N m): `J omega' + omega x (J omega) - m_a` (2.36d-f);
//! * kinematic `p, q, r` rows (rad/s): `S321(e) e' - omega` (2.4)/(2.45),
//!   the inverse form of (2.36g-i), which has no singularity.
//!
//! The model is implicit because the aerodynamic actions may depend on `v'`
//! (the alpha-dot and beta-dot derivatives).

use crate::model::aerodynamics::{Actions, AeroModel, AirData, Ambient, N_CONTROLS};
use crate::model::gravity::gravity_body_trig;
use crate::model::kinematics::{s321_times, EulerTrig};
use crate::model::rigid_body::{rotational_inertia_p, translational_inertia_p, MassProperties};
use crate::model::scalar::{lift, Scalar};
use nalgebra::Matrix3;
use nalgebra::{SVector, Vector3};

/// Number of states of the chapter's model.
pub const N_STATES: usize = 9;

/// Named indices of the state vector `x` and of `x'`.
pub mod state {
    /// Body x velocity `U` (m/s).
    pub const U: usize = 0;
    /// Body y velocity `V` (m/s).
    pub const V: usize = 1;
    /// Body z velocity `W` (m/s).
    pub const W: usize = 2;
    /// Roll rate `p` (rad/s).
    pub const P: usize = 3;
    /// Pitch rate `q` (rad/s).
    pub const Q: usize = 4;
    /// Yaw rate `r` (rad/s).
    pub const R: usize = 5;
    /// Bank angle `phi` (rad).
    pub const PHI: usize = 6;
    /// Pitch angle `theta` (rad).
    pub const THETA: usize = 7;
    /// Heading angle `psi` (rad).
    pub const PSI: usize = 8;
    /// State names in order, as in files and outputs.
    pub const NAMES: [&str; 9] = ["U", "V", "W", "p", "q", "r", "phi", "theta", "psi"];
    /// Units of the states, in order.
    pub const UNITS: [&str; 9] = [
        "m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s", "rad", "rad", "rad",
    ];
}

/// Named indices of the input vector `u`.
pub mod input {
    /// Throttle `dT` (0..1).
    pub const DT: usize = 0;
    /// Elevator `de` (rad).
    pub const DE: usize = 1;
    /// Aileron `da` (rad).
    pub const DA: usize = 2;
    /// Rudder `dr` (rad).
    pub const DR: usize = 3;
    /// Input names in order.
    pub const NAMES: [&str; 4] = ["dT", "de", "da", "dr"];
}

/// Named indices of the rows (equations) of `F`, (2.98).
pub mod row {
    /// Force along body x (2.36a).
    pub const X: usize = 0;
    /// Force along body y (2.36b).
    pub const Y: usize = 1;
    /// Force along body z (2.36c).
    pub const Z: usize = 2;
    /// Moment about body x (2.36d).
    pub const L: usize = 3;
    /// Moment about body y (2.36e).
    pub const M: usize = 4;
    /// Moment about body z (2.36f).
    pub const N: usize = 5;
    /// First kinematic row, the `p` row of `S321(e) e' - omega` (2.45).
    pub const KIN_P: usize = 6;
    /// Second kinematic row, the `q` row.
    pub const KIN_Q: usize = 7;
    /// Third kinematic row, the `r` row.
    pub const KIN_R: usize = 8;
    /// Equation names in order.
    pub const NAMES: [&str; 9] = ["X", "Y", "Z", "L", "M", "N", "kin_p", "kin_q", "kin_r"];
}

/// A state vector `x` (see [`state`]).
pub type StateVector<D> = SVector<D, N_STATES>;
/// An input vector `u` (see [`input`]).
pub type InputVector<D> = SVector<D, N_CONTROLS>;

/// The state of the chapter's model with named fields; converts to and from
/// [`StateVector`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State<D: Scalar> {
    /// Body-axis velocity of G relative to the air `v = (U, V, W)` (m/s).
    pub v: Vector3<D>,
    /// Body angular velocity `omega = (p, q, r)` (rad/s).
    pub omega: Vector3<D>,
    /// Euler angles `e = (phi, theta, psi)` (rad), 3-2-1 sequence from NED.
    pub euler: Vector3<D>,
}

impl<D: Scalar> State<D> {
    /// Unpack a state vector.
    pub fn from_vector(x: &StateVector<D>) -> Self {
        Self {
            v: Vector3::new(x[state::U], x[state::V], x[state::W]),
            omega: Vector3::new(x[state::P], x[state::Q], x[state::R]),
            euler: Vector3::new(x[state::PHI], x[state::THETA], x[state::PSI]),
        }
    }

    /// Pack into a state vector.
    pub fn to_vector(&self) -> StateVector<D> {
        let mut x = StateVector::zeros();
        x.fixed_rows_mut::<3>(state::U).copy_from(&self.v);
        x.fixed_rows_mut::<3>(state::P).copy_from(&self.omega);
        x.fixed_rows_mut::<3>(state::PHI).copy_from(&self.euler);
        x
    }
}

/// A rigid aircraft: mass properties, gravity, the ambient air (density,
/// and altitude and speed of sound where known) and a model of the
/// aerodynamic and propulsive actions. The equations (2.36) see only these.
#[derive(Debug, Clone)]
pub struct RigidAircraft<A> {
    /// Mass and inertia at G (2.24).
    pub mass: MassProperties,
    /// Gravitational acceleration `g` (m/s^2).
    pub g: f64,
    /// Air density `rho` (kg/m^3) passed to the aerodynamic model.
    pub rho: f64,
    /// Geopotential altitude (m) passed to the aerodynamic model
    /// ([`AirData::altitude`]); `None` at a fixed density (a derivative
    /// aircraft at its file's density).
    pub altitude: Option<f64>,
    /// Speed of sound (m/s) passed to the aerodynamic model
    /// ([`AirData::speed_of_sound`]); `None` at a fixed density.
    pub speed_of_sound: Option<f64>,
    /// The aerodynamic and propulsive model.
    pub aero: A,
}

impl<A> RigidAircraft<A> {
    /// The ambient air of this aircraft (density, altitude, speed of sound).
    #[inline(always)]
    pub fn ambient(&self) -> Ambient<f64> {
        Ambient {
            rho: self.rho,
            altitude: self.altitude,
            speed_of_sound: self.speed_of_sound,
        }
    }
}

/// The implicit residual `F(x', x, u)` of (2.36a-i) (rows as in [`row`]):
/// zero when `x'` is the state derivative of the motion at `(x, u)`.
pub fn residual<D: Scalar, A: AeroModel>(
    ac: &RigidAircraft<A>,
    xdot: &StateVector<D>,
    x: &StateVector<D>,
    u: &InputVector<D>,
) -> StateVector<D> {
    let j = ac.mass.inertia().map(lift::<D>);
    residual_with(
        lift(ac.mass.m),
        &j,
        lift(ac.mass.m * ac.g),
        ac.ambient().lifted(),
        |air| ac.aero.actions(air),
        xdot,
        x,
        u,
    )
}

/// The residual of (2.36a-i) with every parameter a scalar: mass `m` (kg),
/// inertia tensor `j` (kg m^2, (2.24)), weight `m g` (N), the ambient air
/// `air` (density `rho` in kg/m^3, altitude and speed of sound where
/// known), and the aerodynamic actions as a function of the air data.
/// [`residual`] is this function with the parameters lifted from `f64`;
/// derivatives with respect to parameters (eigenvalue sensitivities) call it
/// with dual-valued parameters.
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn residual_with<D: Scalar, F: FnOnce(&AirData<D>) -> Actions<D>>(
    m: D,
    j: &Matrix3<D>,
    weight: D,
    air: Ambient<D>,
    aero: F,
    xdot: &StateVector<D>,
    x: &StateVector<D>,
    u: &InputVector<D>,
) -> StateVector<D> {
    let trig = EulerTrig::of(&Vector3::new(x[state::PHI], x[state::THETA], x[state::PSI]));
    residual_with_trig(m, j, weight, air, aero, xdot, x, u, &trig)
}

/// [`residual_with`] with the sines and cosines of the state's bank and
/// pitch angles supplied by the caller (a trim that has computed them for
/// the state itself passes them on). `trig` must be
/// `EulerTrig::of(e)` of the state's `e`.
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn residual_with_trig<D: Scalar, F: FnOnce(&AirData<D>) -> Actions<D>>(
    m: D,
    j: &Matrix3<D>,
    weight: D,
    air: Ambient<D>,
    aero: F,
    xdot: &StateVector<D>,
    x: &StateVector<D>,
    u: &InputVector<D>,
    trig: &EulerTrig<D>,
) -> StateVector<D> {
    // the air data are built straight from the state (no intermediate
    // copies of the large dual scalars), and the rigid-body terms read
    // them back from there
    let air = AirData::new(
        Vector3::new(x[state::U], x[state::V], x[state::W]),
        Vector3::new(x[state::P], x[state::Q], x[state::R]),
        Vector3::new(xdot[state::U], xdot[state::V], xdot[state::W]),
        *u,
        air,
    );
    let act = aero(&air);
    let fg = gravity_body_trig(weight, trig);
    let omega_dot = Vector3::new(xdot[state::P], xdot[state::Q], xdot[state::R]);
    let ti = translational_inertia_p(m, &air.v, &air.omega, &air.v_dot);
    let ri = rotational_inertia_p(j, &air.omega, &omega_dot);
    let ed = Vector3::new(xdot[state::PHI], xdot[state::THETA], xdot[state::PSI]);
    let se = s321_times(trig, &ed);
    let om = &air.omega;
    StateVector::from_column_slice(&[
        ti[0] - act.force[0] - fg[0],
        ti[1] - act.force[1] - fg[1],
        ti[2] - act.force[2] - fg[2],
        ri[0] - act.moment[0],
        ri[1] - act.moment[1],
        ri[2] - act.moment[2],
        se[0] - om[0],
        se[1] - om[1],
        se[2] - om[2],
    ])
}
