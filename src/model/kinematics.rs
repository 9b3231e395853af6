//! 3-2-1 Euler-angle kinematics, chapter sections 2.1 (2.1)-(2.5).
//!
//! The Euler angles `e = (phi, theta, psi)` (bank, pitch, heading; rad) give
//! the attitude of the body triad B with respect to the local NED triad N by
//! the sequence yaw `psi` about 3, pitch `theta` about 2, roll `phi` about 1.
//! The body angular velocity `omega = (p, q, r)` (rad/s, body axes) and the
//! Euler-angle rates are related by `omega = S321(e) e'` (2.4)-(2.5) and
//! `e' = S321(e)^-1 omega` (2.2)-(2.3). The extraction of the chapter lost the
//! minus signs of (2.5); they are restored here from the definition of the
//! sequence (and checked by the identity `S S^-1 = I` in the tests).

use crate::error::{Error, Result};
use crate::model::scalar::{sin_cos, Scalar};
use crate::model::symbolic::Cmp;
use nalgebra::{Matrix3, Vector3};

/// Index of the bank angle `phi` in an Euler-angle vector.
pub const PHI: usize = 0;
/// Index of the pitch angle `theta` in an Euler-angle vector.
pub const THETA: usize = 1;
/// Index of the heading angle `psi` in an Euler-angle vector.
pub const PSI: usize = 2;

/// The threshold on `|cos theta|` below which the Euler kinematics are
/// treated as singular (`cos(pi/2)` is `6e-17` in floating point, not 0).
pub const SINGULAR_COS_THETA: f64 = 1e-8;

/// Sines and cosines of the bank and pitch angles, `(sin phi, cos phi,
/// sin theta, cos theta)`: computed once per residual and shared by the
/// kinematic rows (2.5) and gravity (2.34).
#[derive(Debug, Clone, Copy)]
pub struct EulerTrig<D> {
    /// `sin(phi)`.
    pub sf: D,
    /// `cos(phi)`.
    pub cf: D,
    /// `sin(theta)`.
    pub st: D,
    /// `cos(theta)`.
    pub ct: D,
}

impl<D: Scalar> EulerTrig<D> {
    /// The trigonometric functions of `e = (phi, theta, psi)` (rad).
    #[inline]
    pub fn of(e: &Vector3<D>) -> Self {
        let (sf, cf) = sin_cos(e[PHI]);
        let (st, ct) = sin_cos(e[THETA]);
        Self { sf, cf, st, ct }
    }
}

/// `omega = S321(e) e'` (2.4) (rad/s, body axes) written out without the
/// structural zeros and ones of (2.5): `p = phi' - sin(theta) psi'`,
/// `q = cos(phi) theta' + cos(theta) sin(phi) psi'`, `r = -sin(phi) theta'
/// + cos(theta) cos(phi) psi'`. The same operations, in the same order, as
/// `S321(e) * e'` with the matrix of [`s321`].
#[inline]
pub fn s321_times<D: Scalar>(t: &EulerTrig<D>, ed: &Vector3<D>) -> Vector3<D> {
    Vector3::new(
        ed[PHI] + -t.st * ed[PSI],
        t.cf * ed[THETA] + t.ct * t.sf * ed[PSI],
        -t.sf * ed[THETA] + t.ct * t.cf * ed[PSI],
    )
}

/// `S321(e)` of (2.5): the matrix that maps Euler-angle rates (rad/s) to the
/// body angular velocity, `omega = S321(e) e'` (2.4):
///
/// ```text
/// | 1      0            -sin(theta)          |
/// | 0   cos(phi)   cos(theta) sin(phi)  |
/// | 0  -sin(phi)   cos(theta) cos(phi)  |
/// ```
/// Defined for every attitude (no singularity).
pub fn s321<D: Scalar>(e: &Vector3<D>) -> Matrix3<D> {
    s321_of(&EulerTrig::of(e))
}

/// [`s321`] (2.5) from the sines and cosines of `phi` and `theta` (for a
/// caller that has them already).
pub fn s321_of<D: Scalar>(t: &EulerTrig<D>) -> Matrix3<D> {
    let EulerTrig { sf, cf, st, ct } = *t;
    let z = D::zero();
    let o = D::one();
    Matrix3::new(o, z, -st, z, cf, ct * sf, z, -sf, ct * cf)
}

/// Check that the Euler kinematics can be inverted at pitch angle `theta`
/// (rad): `|cos theta| >= 1e-8`, else [`Error::EulerSingularity`].
pub fn check_theta(theta: f64) -> Result<()> {
    // the cosine of the residual's `EulerTrig` (libm; glibc's `cos`, which
    // saves and restores the rounding mode, was 2 % of a level trim)
    check_theta_cos(theta, sin_cos(theta).1)
}

/// [`check_theta`] with `cos(theta)` supplied.
fn check_theta_cos(theta: f64, cos_theta: f64) -> Result<()> {
    let c = cos_theta.abs();
    if !theta.is_finite() {
        return Err(Error::InvalidParameter {
            field: "theta".into(),
            reason: format!("must be finite, got {theta}"),
        });
    }
    if c < SINGULAR_COS_THETA {
        return Err(Error::EulerSingularity {
            theta,
            cos_theta: c,
        });
    }
    Ok(())
}

/// `S321(e)^-1` of (2.3): maps the body angular velocity to Euler-angle rates,
/// `e' = S321^-1 omega` (2.2):
///
/// ```text
/// | 1  sin(phi) tan(theta)  cos(phi) tan(theta) |
/// | 0  cos(phi)             -sin(phi)            |
/// | 0  sin(phi)/cos(theta)  cos(phi)/cos(theta)  |
/// ```
/// Singular at `theta = +-90 deg`: returns [`Error::EulerSingularity`] when
/// `|cos theta| < 1e-8`, never an infinite or huge finite matrix.
pub fn s321_inv<D: Scalar>(e: &Vector3<D>) -> Result<Matrix3<D>> {
    s321_inv_of(e[THETA], &EulerTrig::of(e))
}

/// [`s321_inv`] (2.3) from `theta` (rad) and the sines and cosines of `phi`
/// and `theta`, which must be those of the same attitude; the singularity
/// test uses their `cos(theta)`.
pub fn s321_inv_of<D: Scalar>(theta: D, t: &EulerTrig<D>) -> Result<Matrix3<D>> {
    check_theta_cos(theta.re(), t.ct.re())?;
    if D::TRACED {
        t.ct.assume(Cmp::Ne, 0.0);
    }
    let EulerTrig { sf, cf, st, ct } = *t;
    let tt = st / ct;
    let z = D::zero();
    let o = D::one();
    Ok(Matrix3::new(
        o,
        sf * tt,
        cf * tt,
        z,
        cf,
        -sf,
        z,
        sf / ct,
        cf / ct,
    ))
}

/// Euler-angle rates `e' = S321(e)^-1 omega` (2.2) (rad/s) from the body
/// angular velocity `omega` (rad/s, body axes). Singular as [`s321_inv`].
pub fn euler_rates<D: Scalar>(e: &Vector3<D>, omega: &Vector3<D>) -> Result<Vector3<D>> {
    Ok(s321_inv(e)? * omega)
}

/// The rotation tensor `R321` from NED to body components: `x_B = R x_N`
/// (the transpose of the `R^N_321` of (2.34), which maps body to NED).
/// `R = R1(phi) R2(theta) R3(psi)`; orthonormal with determinant 1.
pub fn ned_to_body<D: Scalar>(e: &Vector3<D>) -> Matrix3<D> {
    let EulerTrig { sf, cf, st, ct } = EulerTrig::of(e);
    let (sp, cp) = sin_cos(e[PSI]);
    Matrix3::new(
        ct * cp,
        ct * sp,
        -st,
        sf * st * cp - cf * sp,
        sf * st * sp + cf * cp,
        sf * ct,
        cf * st * cp + sf * sp,
        cf * st * sp - sf * cp,
        cf * ct,
    )
}

/// The rotation from body to NED components, `x_N = R^T x_B` ((2.34)'s
/// `R^N_321`).
pub fn body_to_ned<D: Scalar>(e: &Vector3<D>) -> Matrix3<D> {
    ned_to_body(e).transpose()
}
