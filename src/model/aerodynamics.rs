//! The interface between the equations of motion and the models of
//! aerodynamic and propulsive actions, (2.31)-(2.35) and (2.74)-(2.78).
//!
//! The equations of motion know nothing about aerodynamics: an
//! [`AeroModel`] receives the [`AirData`] it may need and returns the body-axis
//! force `(X, Y, Z)` (2.35a) and moment `(L, M, N)` about G (2.35b). The model
//! is generic over the scalar so that the same code gives values and exact
//! derivatives.
//!
//! Implementing a model of your own takes a few lines:
//!
//! ```
//! use flightlin::model::aerodynamics::{Actions, AeroModel, AirData};
//! use flightlin::model::scalar::{lift, Scalar};
//!
//! /// Drag only, `D = 1/2 rho V^2 S CD` along -x.
//! struct FlatPlate { s: f64, cd: f64 }
//!
//! impl AeroModel for FlatPlate {
//!     fn actions<D: Scalar>(&self, air: &AirData<D>) -> Actions<D> {
//!         let v2 = air.v.dot(&air.v);
//!         let mut a = Actions::zero();
//!         a.force[0] = -air.rho * v2 * lift::<D>(0.5 * self.s * self.cd);
//!         a
//!     }
//! }
//! ```
//!
//! # Altitude and Mach
//!
//! Besides the density, [`AirData`] carries the altitude and the speed of
//! sound where the flight condition has them: a trim, linearization or
//! sweep of a nonlinear aircraft in an atmosphere (the ISA by default, see
//! [`crate::model::atmosphere::Atmosphere`]) fills both; an aircraft at a
//! fixed density (a derivative aircraft linearized at its file's density, a
//! nonlinear one trimmed with [`crate::model::atmosphere::FixedDensity`])
//! has neither, and they are `None` (never a made-up number).
//! [`AirData::mach`] gives the Mach number when the speed of sound is known.
//! A model that only reads `AirData` needs no change for these fields. Code
//! that builds an `AirData` itself uses [`AirData::new`] (the struct is
//! `#[non_exhaustive]`, so that fields added later do not break such
//! code; outside the crate it cannot be built with a struct literal).
//!
//! The altitude and the speed of sound are scalars `D` like the density:
//! in the 12-state model (`analysis::position`) the altitude is a
//! state, and the density and speed of sound follow it inside the
//! Jacobian; in the altitude tangent of a trim they carry `d/dh`.

use crate::model::scalar::Scalar;
use nalgebra::{SVector, Vector3};

/// Number of controls in `u = (dT, de, da, dr)` (2.75).
pub const N_CONTROLS: usize = 4;

/// The ambient air at the aircraft: density, and the altitude and speed of
/// sound where they are known (see the module docs). What an
/// [`crate::model::atmosphere::Atmosphere`] gives at an altitude, and what
/// [`AirData`] copies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ambient<D> {
    /// Air density `rho` (kg/m^3).
    pub rho: D,
    /// Geopotential altitude `h` (m) above mean sea level; `None` at a
    /// fixed density.
    pub altitude: Option<D>,
    /// Speed of sound `a` (m/s); `None` at a fixed density.
    pub speed_of_sound: Option<D>,
}

impl<D: Scalar> Ambient<D> {
    /// A fixed density `rho` (kg/m^3) with no altitude and no speed of
    /// sound.
    pub fn density(rho: D) -> Self {
        Self {
            rho,
            altitude: None,
            speed_of_sound: None,
        }
    }

    /// The air at altitude `h` (m): density `rho` (kg/m^3) and speed of
    /// sound `a` (m/s).
    pub fn at(h: D, rho: D, a: D) -> Self {
        Self {
            rho,
            altitude: Some(h),
            speed_of_sound: Some(a),
        }
    }
}

impl Ambient<f64> {
    /// The same air in the scalar `D` (derivatives zero).
    #[inline(always)]
    pub fn lifted<D: Scalar>(&self) -> Ambient<D> {
        Ambient {
            rho: crate::model::scalar::lift(self.rho),
            altitude: self.altitude.map(crate::model::scalar::lift),
            speed_of_sound: self.speed_of_sound.map(crate::model::scalar::lift),
        }
    }
}

/// The air data and controls an aerodynamic model may use. All body axes at
/// the centre of gravity. Built with [`AirData::new`] outside this crate.
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub struct AirData<D: Scalar> {
    /// Body velocity relative to the air `v = (U, V, W)` (m/s) (2.26).
    pub v: Vector3<D>,
    /// Body angular velocity `omega = (p, q, r)` (rad/s) (2.27).
    pub omega: Vector3<D>,
    /// Time derivative of the body velocity `v' = (U', V', W')` (m/s^2), for
    /// the alpha-dot and beta-dot terms (2.85)-(2.86).
    pub v_dot: Vector3<D>,
    /// Controls `(dT, de, da, dr)`: throttle (0..1) and elevator, aileron,
    /// rudder deflections (rad) (2.75).
    pub controls: SVector<D, N_CONTROLS>,
    /// Air density `rho` (kg/m^3).
    pub rho: D,
    /// Geopotential altitude `h` (m) above mean sea level, where the
    /// condition has one (an atmosphere); `None` at a fixed density.
    pub altitude: Option<D>,
    /// Speed of sound `a` (m/s), where the condition has one (an
    /// atmosphere); `None` at a fixed density.
    pub speed_of_sound: Option<D>,
}

impl<D: Scalar> AirData<D> {
    /// Air data from the body velocity `v` (m/s), angular velocity `omega`
    /// (rad/s), velocity derivative `v_dot` (m/s^2), controls and the
    /// ambient air (density, and altitude and speed of sound if known).
    #[inline(always)]
    pub fn new(
        v: Vector3<D>,
        omega: Vector3<D>,
        v_dot: Vector3<D>,
        controls: SVector<D, N_CONTROLS>,
        ambient: Ambient<D>,
    ) -> Self {
        Self {
            v,
            omega,
            v_dot,
            controls,
            rho: ambient.rho,
            altitude: ambient.altitude,
            speed_of_sound: ambient.speed_of_sound,
        }
    }

    /// The ambient air of these air data (density, altitude, speed of
    /// sound).
    pub fn ambient(&self) -> Ambient<D> {
        Ambient {
            rho: self.rho,
            altitude: self.altitude,
            speed_of_sound: self.speed_of_sound,
        }
    }

    /// Airspeed `V = |v|` (m/s). Its derivative is NaN at `V = 0`.
    pub fn airspeed(&self) -> D {
        self.v.dot(&self.v).sqrt()
    }

    /// Mach number `M = V / a`, or `None` when the speed of sound is not
    /// known (a fixed density).
    pub fn mach(&self) -> Option<D> {
        self.speed_of_sound.map(|a| self.airspeed() / a)
    }
}

/// Aerodynamic and propulsive actions in body axes at G.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actions<D: Scalar> {
    /// Force `f_a = (X, Y, Z)` (N), body axes (2.35a).
    pub force: Vector3<D>,
    /// Moment about G `m_a = (L, M, N)` (N m), body axes (2.35b).
    pub moment: Vector3<D>,
}

impl<D: Scalar> Actions<D> {
    /// No force, no moment.
    pub fn zero() -> Self {
        Self {
            force: Vector3::zeros(),
            moment: Vector3::zeros(),
        }
    }
}

/// A model of the aerodynamic and propulsive actions (2.74): one method,
/// pure and generic over the scalar.
pub trait AeroModel {
    /// The body-axis force (N) and moment about G (N m) for the given air
    /// data and controls.
    fn actions<D: Scalar>(&self, air: &AirData<D>) -> Actions<D>;
}

impl<T: AeroModel> AeroModel for &T {
    fn actions<D: Scalar>(&self, air: &AirData<D>) -> Actions<D> {
        (**self).actions(air)
    }
}
