//! Property tests of the 3-2-1 Euler kinematics (2.1)-(2.5) and of gravity
//! in body axes (2.33)-(2.34), (2.63).
//!
//! Every expected value is independent of the code under test: elementary
//! rotations written here, the angular velocity recovered from the rotation
//! by central finite differences (`[omega]x = -(dR/dt) R^T` for `x_B = R
//! x_N`), and the gravity Jacobian by central differences of the gravity
//! force.

use crate::common;

use common::CASES;
use flightlin::model::gravity::{gravity_body, gravity_jacobian};
use flightlin::model::kinematics::{
    body_to_ned, euler_rates, ned_to_body, s321, s321_inv, SINGULAR_COS_THETA,
};
use flightlin::Error;
use nalgebra::{Matrix3, Vector3};
use num_dual::{Dual64, DualNum};
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};

/// Frame rotation about axis 1 by `a` (components in the rotated frame).
fn r1(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, s, 0.0, -s, c)
}

/// Frame rotation about axis 2 by `a`.
fn r2(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, 0.0, -s, 0.0, 1.0, 0.0, s, 0.0, c)
}

/// Frame rotation about axis 3 by `a`.
fn r3(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)
}

/// NED to body by the 3-2-1 sequence: yaw psi, then pitch theta, then roll phi.
fn rotation_by_elementary(e: &Vector3<f64>) -> Matrix3<f64> {
    r1(e[0]) * r2(e[1]) * r3(e[2])
}

/// The vector of a skew matrix `[w]x` (antisymmetric part, averaged).
fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    0.5 * Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    )
}

/// Euler angles with `theta` within +-1.5 rad.
fn euler() -> impl Strategy<Value = Vector3<f64>> {
    (-PI..PI, -1.5f64..1.5, -PI..PI).prop_map(|(f, t, p)| Vector3::new(f, t, p))
}

/// Euler angles with `theta` anywhere, including the neighbourhood of +-90
/// deg down to 1e-14 rad from it (both sides), to exercise the singularity.
fn euler_anywhere() -> impl Strategy<Value = Vector3<f64>> {
    let near = (prop::bool::ANY, prop::bool::ANY, -14.0f64..-1.0).prop_map(|(north, above, lg)| {
        let base = if north { FRAC_PI_2 } else { -FRAC_PI_2 };
        let d = 10f64.powf(lg);
        if above {
            base + d
        } else {
            base - d
        }
    });
    let theta = prop_oneof![-PI..PI, near, Just(FRAC_PI_2), Just(-FRAC_PI_2)];
    (-PI..PI, theta, -PI..PI).prop_map(|(f, t, p)| Vector3::new(f, t, p))
}

fn rates() -> impl Strategy<Value = Vector3<f64>> {
    (-2.0f64..2.0, -2.0f64..2.0, -2.0f64..2.0).prop_map(|(a, b, c)| Vector3::new(a, b, c))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(CASES))]

    /// `S321(e) S321(e)^-1 = I` and `S321(e)^-1 S321(e) = I` (2.3), (2.5).
    #[test]
    fn s321_times_its_inverse_is_identity(e in euler()) {
        let s = s321(&e);
        let si = s321_inv(&e).unwrap();
        let i = Matrix3::identity();
        // |S^-1| grows like 1/cos(theta) (at most ~14 here)
        let tol = 1e-12 * (1.0 + 1.0 / e[1].cos().abs());
        prop_assert!((s * si - i).abs().max() <= tol, "S S^-1 - I = {}", s * si - i);
        prop_assert!((si * s - i).abs().max() <= tol, "S^-1 S - I = {}", si * s - i);
    }

    /// The NED-to-body rotation is orthonormal with determinant +1, and
    /// `body_to_ned` is its transpose.
    #[test]
    fn ned_to_body_is_a_proper_rotation(e in euler()) {
        let r = ned_to_body(&e);
        prop_assert!((r * r.transpose() - Matrix3::identity()).abs().max() <= 1e-14);
        prop_assert!((r.transpose() * r - Matrix3::identity()).abs().max() <= 1e-14);
        prop_assert!((r.determinant() - 1.0).abs() <= 1e-14);
        prop_assert_eq!(body_to_ned(&e), r.transpose());
    }

    /// `ned_to_body(e) = R1(phi) R2(theta) R3(psi)`, elementary rotations
    /// written in the test.
    #[test]
    fn ned_to_body_is_the_321_product_of_elementary_rotations(e in euler()) {
        let r = ned_to_body(&e);
        let expected = rotation_by_elementary(&e);
        prop_assert!((r - expected).abs().max() <= 1e-15, "R = {r}, R1 R2 R3 = {expected}");
    }

    /// `omega = S321(e) e'` (2.4) is the angular velocity of the rotation:
    /// differentiate `R(t) = ned_to_body(e + t e')` at `t = 0` by central
    /// differences, and `[omega]x = -(dR/dt) R^T` (since `dR/dt = -[omega]x R`
    /// for `x_B = R x_N`). Also with the exact derivative of the
    /// elementary-rotation product by a dual number.
    #[test]
    fn s321_gives_the_angular_velocity_of_the_rotation(e in euler(), ed in rates()) {
        let omega = s321(&e) * ed;
        // finite differences of the crate's rotation
        let h = 1e-5;
        let dr = (ned_to_body(&(e + ed * h)) - ned_to_body(&(e - ed * h))) / (2.0 * h);
        let wx = -dr * ned_to_body(&e).transpose();
        // the matrix must be skew (a check of the sign convention too)
        prop_assert!((wx + wx.transpose()).abs().max() <= 1e-6 * (1.0 + ed.norm()));
        let omega_fd = vee(&wx);
        prop_assert!(
            (omega - omega_fd).norm() <= 1e-6 * (1.0 + ed.norm()),
            "S e' = {omega}, from dR/dt: {omega_fd}"
        );
        // exact: dual-number derivative of the test's own R1 R2 R3
        let ed_t = |k: usize| Dual64::new(e[k], ed[k]);
        let (sf, cf) = ed_t(0).sin_cos();
        let (st, ct) = ed_t(1).sin_cos();
        let (sp, cp) = ed_t(2).sin_cos();
        let z = Dual64::from(0.0);
        let o = Dual64::from(1.0);
        let m1 = Matrix3::new(o, z, z, z, cf, sf, z, -sf, cf);
        let m2 = Matrix3::new(ct, z, -st, z, o, z, st, z, ct);
        let m3 = Matrix3::new(cp, sp, z, -sp, cp, z, z, z, o);
        let rd = m1 * m2 * m3;
        let r = rd.map(|x| x.re);
        let drdt = rd.map(|x| x.eps);
        let omega_exact = vee(&(-drdt * r.transpose()));
        prop_assert!(
            (omega - omega_exact).norm() <= 1e-12 * (1.0 + ed.norm()),
            "S e' = {omega}, exact: {omega_exact}"
        );
    }

    /// Whenever `s321_inv` / `euler_rates` succeed, every entry is finite and
    /// `S321 e' = omega` holds (a round trip); they fail exactly when
    /// `|cos theta| < 1e-8`, and then with `Error::EulerSingularity`
    /// carrying theta and |cos theta|.
    #[test]
    fn euler_rates_are_finite_or_a_typed_singularity(e in euler_anywhere(), om in rates()) {
        let c = e[1].cos().abs();
        match euler_rates(&e, &om) {
            Ok(ed) => {
                prop_assert!(c >= SINGULAR_COS_THETA);
                prop_assert!(ed.iter().all(|x| x.is_finite()), "e' = {ed}");
                let si = s321_inv(&e).unwrap();
                prop_assert!(si.iter().all(|x| x.is_finite()));
                let back = s321(&e) * ed;
                // backward error: the terms of S^-1 omega are of size
                // |omega| / |cos theta| and may cancel in e' (e.g. the
                // tan(theta) terms near the singularity), so the rounding
                // of S (S^-1 omega) scales with |S^-1| |omega|, not |e'|
                let tol = 1e-14 * (1.0 + 1.0 / c) * om.norm() + 1e-13 * ed.norm();
                prop_assert!(
                    (back - om).norm() <= tol,
                    "S S^-1 omega = {back}, omega = {om}"
                );
            }
            Err(Error::EulerSingularity { theta, cos_theta }) => {
                prop_assert!(c < SINGULAR_COS_THETA, "refused at |cos theta| = {c}");
                prop_assert_eq!(theta, e[1]);
                prop_assert_eq!(cos_theta, c);
                prop_assert!(s321_inv(&e).is_err());
            }
            Err(other) => prop_assert!(false, "unexpected error {other:?}"),
        }
    }

    /// Gravity in body axes is the rotation of the NED weight `(0, 0, m g)`
    /// (2.33)-(2.34): `f_g^B = R1 R2 R3 (0, 0, m g)`.
    #[test]
    fn gravity_body_is_the_rotated_ned_weight(
        e in euler(), m in 500.0f64..400_000.0, g in 9.0f64..10.0
    ) {
        let fg = gravity_body(m, g, &e);
        let expected = rotation_by_elementary(&e) * Vector3::new(0.0, 0.0, m * g);
        prop_assert!((fg - expected).norm() <= 1e-14 * m * g, "{fg} vs {expected}");
        // and its magnitude is the weight, in every attitude
        prop_assert!((fg.norm() - m * g).abs() <= 1e-14 * m * g);
    }

    /// The gravity-variation matrix (2.63) equals central finite differences
    /// of `gravity_body` with respect to `(phi, theta, psi)`, and the exact
    /// dual-number derivative of `gravity_body`.
    #[test]
    fn gravity_jacobian_equals_finite_differences(
        e in euler(), m in 500.0f64..400_000.0, g in 9.0f64..10.0
    ) {
        let jac = gravity_jacobian(m, g, e[0], e[1]);
        let h = 1e-6;
        let mut fd = Matrix3::zeros();
        for k in 0..3 {
            let mut ep = e;
            let mut em = e;
            ep[k] += h;
            em[k] -= h;
            let col = (gravity_body(m, g, &ep) - gravity_body(m, g, &em)) / (2.0 * h);
            fd.set_column(k, &col);
        }
        prop_assert!((jac - fd).abs().max() <= 1e-6 * m * g, "(2.63) = {jac}, FD = {fd}");
        let mut ad = Matrix3::zeros();
        for k in 0..3 {
            let ed = Vector3::from_fn(|i, _| {
                Dual64::new(e[i], if i == k { 1.0 } else { 0.0 })
            });
            let col = gravity_body(m, g, &ed).map(|x| x.eps);
            ad.set_column(k, &col);
        }
        prop_assert!((jac - ad).abs().max() <= 1e-13 * m * g, "(2.63) = {jac}, AD = {ad}");
    }
}

#[test]
fn s321_inv_is_singular_at_plus_minus_90_degrees() {
    for theta in [
        FRAC_PI_2,
        -FRAC_PI_2,
        FRAC_PI_2 + 1e-9,
        FRAC_PI_2 - 1e-9,
        -FRAC_PI_2 + 1e-9,
        -FRAC_PI_2 - 1e-9,
    ] {
        let e = Vector3::new(0.3, theta, -1.0);
        match s321_inv(&e) {
            Err(Error::EulerSingularity {
                theta: t,
                cos_theta,
            }) => {
                assert_eq!(t, theta);
                assert!(cos_theta < 1e-8, "cos_theta = {cos_theta}");
            }
            other => panic!("theta = {theta}: expected EulerSingularity, got {other:?}"),
        }
        assert!(matches!(
            euler_rates(&e, &Vector3::new(0.1, 0.2, 0.3)),
            Err(Error::EulerSingularity { .. })
        ));
    }
}

#[test]
fn s321_inv_is_regular_just_inside_the_threshold() {
    for theta in [FRAC_PI_2 - 1e-6, -FRAC_PI_2 + 1e-6] {
        let e = Vector3::new(0.3, theta, -1.0);
        let si = s321_inv(&e).expect("cos(theta) = 1e-6 is above the 1e-8 threshold");
        assert!(si.iter().all(|x| x.is_finite()));
        // the 1/cos entries are about 1e6, not inf
        assert!(si.abs().max() < 2e6 && si.abs().max() > 5e5, "{si}");
        let err = (s321(&e) * si - Matrix3::identity()).abs().max();
        assert!(err < 1e-9, "S S^-1 - I = {err}");
    }
}

/// A dual-number derivative through `s321_inv` is the derivative of its
/// closed form: `d/dtheta tan(theta) = 1/cos^2(theta)` in entry (0, 2) at
/// `phi = 0`.
#[test]
fn s321_inv_is_differentiable_by_dual_numbers() {
    let theta = 0.7;
    let e = Vector3::new(
        Dual64::from(0.0),
        Dual64::new(theta, 1.0),
        Dual64::from(0.2),
    );
    let si = s321_inv(&e).unwrap();
    let d02 = si[(0, 2)].eps;
    assert!((d02 - 1.0 / (theta.cos() * theta.cos())).abs() < 1e-14);
}
