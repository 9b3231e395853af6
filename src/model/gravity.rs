//! Gravity in body axes, (2.33)-(2.34), and its exact variation, (2.60)-(2.63).
//!
//! Flat, non-rotating Earth with constant gravitational acceleration `g`
//! (m/s^2) along the NED down axis: `f_g^N = (0, 0, m g)` (2.33).

use crate::model::kinematics::EulerTrig;
use crate::model::scalar::{lift, Scalar};
use nalgebra::{Matrix3, Vector3};

/// Standard gravitational acceleration (m/s^2), the default `g`.
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// The gravitational force in body axes (N), (2.34):
/// `f_g^B = m g (-sin(theta), cos(theta) sin(phi), cos(theta) cos(phi))`.
/// `mass` in kg, `g` in m/s^2, `e = (phi, theta, psi)` in rad.
pub fn gravity_body<D: Scalar>(mass: f64, g: f64, e: &Vector3<D>) -> Vector3<D> {
    gravity_body_p(lift::<D>(mass * g), e)
}

/// (2.34) with the weight `m g` (N) itself a scalar, for derivatives with
/// respect to the mass.
pub fn gravity_body_p<D: Scalar>(weight: D, e: &Vector3<D>) -> Vector3<D> {
    gravity_body_trig(weight, &EulerTrig::of(e))
}

/// (2.34) from the weight `m g` (N) and the precomputed sines and cosines
/// of the attitude (see [`EulerTrig`]).
#[inline]
pub fn gravity_body_trig<D: Scalar>(weight: D, t: &EulerTrig<D>) -> Vector3<D> {
    Vector3::new(-t.st * weight, t.ct * t.sf * weight, t.ct * t.cf * weight)
}

/// The chapter's gravity-variation matrix of (2.63), `d f_g^B / d e` (N/rad):
///
/// ```text
/// m g |  0                     -cos(theta)            0 |
///     |  cos(theta) cos(phi)   -sin(theta) sin(phi)   0 |
///     | -cos(theta) sin(phi)   -sin(theta) cos(phi)   0 |
/// ```
/// (signs lost by the extraction restored by differentiating (2.34)). The
/// heading column is zero: gravity does not depend on `psi`. At `phi = 0` it
/// reduces to (2.64).
pub fn gravity_jacobian(mass: f64, g: f64, phi: f64, theta: f64) -> Matrix3<f64> {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    mass * g
        * Matrix3::new(
            0.0,
            -ct,
            0.0,
            ct * cf,
            -st * sf,
            0.0,
            -ct * sf,
            -st * cf,
            0.0,
        )
}
