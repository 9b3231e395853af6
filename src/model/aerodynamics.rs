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

use crate::model::scalar::Scalar;
use nalgebra::{SVector, Vector3};

/// Number of controls in `u = (dT, de, da, dr)` (2.75).
pub const N_CONTROLS: usize = 4;

/// The air data and controls an aerodynamic model may use. All body axes at
/// the centre of gravity.
#[derive(Debug, Clone, Copy)]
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
