//! Property tests of the rigid body about a generic pole (2.6)-(2.23) and of
//! its centre-of-gravity form (2.24)-(2.30) (issue item 3).
//!
//! The expected values come from the physics, not from the code: the same
//! motion written about G with the CG equations (2.25) and moved to a pole
//! P by hand (velocities `v_P = v_G - omega x r_PG`, force unchanged, moment
//! `m_P = m_G + r_PG x f`), the scalar equations (2.30a-f), the kinetic
//! energy `2T = m |v_P + omega x r_PG|^2 + omega . J_G omega` for the mass
//! matrix, and nalgebra's cross product for the south-west operator.

use crate::common;

use common::{mass_properties, CASES};
use flightlin::model::rigid_body::{
    cross, cross_matrix, rotational_inertia, south_west_cross, translational_inertia,
    MassProperties, PoleMass,
};
use flightlin::Error;
use nalgebra::{Matrix3, Vector3, Vector6};
use proptest::prelude::*;

fn vec3(r: f64) -> impl Strategy<Value = Vector3<f64>> {
    (-r..r, -r..r, -r..r).prop_map(|(a, b, c)| Vector3::new(a, b, c))
}

/// A pole offset `r_PG` with `|r| <= 5 m`.
fn offset() -> impl Strategy<Value = Vector3<f64>> {
    vec3(5.0).prop_map(|r| {
        if r.norm() > 5.0 {
            r * (5.0 / r.norm())
        } else {
            r
        }
    })
}

fn stack(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector6<f64> {
    Vector6::new(a[0], a[1], a[2], b[0], b[1], b[2])
}

/// Largest moment of inertia entry, for scales.
fn jmax(mp: &MassProperties) -> f64 {
    mp.jx.max(mp.jy).max(mp.jz).max(mp.jxz.abs())
}

/// The field named by an `InvalidParameter` error.
fn field_of(r: flightlin::Result<MassProperties>) -> String {
    match r {
        Err(Error::InvalidParameter { field, .. }) => field,
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(CASES))]

    /// The same motion about G and about a pole P at `r_PG` from G gives the
    /// same generalized force: with `(f, m_G)` from (2.25) at G, the pole
    /// residual (2.23) with `v_P = v_G - omega x r`, `v_P' = v_G' - omega' x r`
    /// (body derivatives; `r` is constant in body axes), `f` unchanged and
    /// `m_P = m_G + r x f` vanishes. Negative control: forgetting the moment
    /// transfer leaves exactly `r x f` in the moment rows.
    #[test]
    fn pole_transfer_preserves_the_generalized_force(
        mp in mass_properties(),
        r in offset(),
        v_g in vec3(300.0),
        omega in vec3(2.0),
        v_g_dot in vec3(50.0),
        omega_dot in vec3(5.0),
    ) {
        let m = mp.m;
        let j = mp.inertia();
        // (2.25) at G, written with nalgebra's cross product
        let f = m * (v_g_dot + omega.cross(&v_g));
        let m_g = j * omega_dot + omega.cross(&(j * omega));
        // the same motion about P
        let v_p = v_g - omega.cross(&r);
        let v_p_dot = v_g_dot - omega_dot.cross(&r);
        let m_p = m_g + r.cross(&f);
        let pole = PoleMass::about_pole(&mp, &r);
        let w = stack(&v_p, &omega);
        let w_dot = stack(&v_p_dot, &omega_dot);
        let res = pole.residual(&w_dot, &w, &stack(&f, &m_p));
        // scale of the terms that cancel
        let on = omega.norm();
        let lin = m * (v_g_dot.norm() + on * v_g.norm() + r.norm() * (omega_dot.norm() + on * on));
        let scale = lin * (1.0 + r.norm())
            + (jmax(&mp) + m * r.norm_squared()) * (omega_dot.norm() + on * on)
            + m * on * v_p.norm() * (1.0 + r.norm());
        prop_assert!(res.abs().max() <= 1e-10 * scale, "residual {res} (scale {scale})");
        // negative control: the test would see a missing transfer
        let wrong = pole.residual(&w_dot, &w, &stack(&f, &m_g));
        let leftover = Vector3::new(wrong[3], wrong[4], wrong[5]);
        prop_assert!((leftover - r.cross(&f)).norm() <= 1e-10 * scale);
    }

    /// The CG form (2.25) is the pole form with `S_G = 0`: `PoleMass::at_cg`
    /// has a zero static moment and its residual equals the CG inertial
    /// terms minus the forces, which equal the scalar equations (2.30a-f)
    /// written out here.
    #[test]
    fn cg_form_is_the_pole_form_with_zero_static_moment(
        mp in mass_properties(),
        v in vec3(300.0),
        omega in vec3(2.0),
        v_dot in vec3(50.0),
        omega_dot in vec3(5.0),
        f in vec3(1e6),
        mom in vec3(1e6),
    ) {
        let cg = PoleMass::at_cg(&mp);
        prop_assert_eq!(cg.s_p, Matrix3::zeros());
        prop_assert_eq!(cg.j_p, mp.inertia());
        prop_assert_eq!(PoleMass::about_pole(&mp, &Vector3::zeros()), cg);
        let res = cg.residual(&stack(&v_dot, &omega_dot), &stack(&v, &omega), &stack(&f, &mom));
        let ti = translational_inertia(mp.m, &v, &omega, &v_dot);
        let ri = rotational_inertia(&mp, &omega, &omega_dot);
        let scale = mp.m * (v_dot.norm() + omega.norm() * v.norm())
            + jmax(&mp) * (omega_dot.norm() + omega.norm_squared())
            + f.norm()
            + mom.norm();
        let via_cg = stack(&(ti - f), &(ri - mom));
        prop_assert!((res - via_cg).abs().max() <= 1e-12 * scale);
        // (2.30a-f), J of (2.24) with Jxz entering with a minus sign
        let (uu, vv, ww) = (v[0], v[1], v[2]);
        let (p, q, r) = (omega[0], omega[1], omega[2]);
        let (ud, vd, wd) = (v_dot[0], v_dot[1], v_dot[2]);
        let (pd, qd, rd) = (omega_dot[0], omega_dot[1], omega_dot[2]);
        let (m, jx, jy, jz, jxz) = (mp.m, mp.jx, mp.jy, mp.jz, mp.jxz);
        let scalar = Vector6::new(
            m * (ud + q * ww - r * vv),
            m * (vd + r * uu - p * ww),
            m * (wd + p * vv - q * uu),
            jx * pd - jxz * rd - jxz * p * q + (jz - jy) * q * r,
            jy * qd + (jx - jz) * p * r + jxz * (p * p - r * r),
            jz * rd - jxz * pd + (jy - jx) * p * q + jxz * q * r,
        );
        let expected = scalar - stack(&f, &mom);
        prop_assert!((res - expected).abs().max() <= 1e-12 * scale, "{res} vs {expected}");
    }

    /// The generalized mass matrix (2.21) is symmetric and positive
    /// definite, and its quadratic form is twice the kinetic energy:
    /// `w^T M_P w = m |v_P + omega x r_PG|^2 + omega . J_G omega`.
    #[test]
    fn mass_matrix_is_symmetric_positive_definite_kinetic_energy(
        mp in mass_properties(),
        r in offset(),
        v in vec3(100.0),
        omega in vec3(2.0),
    ) {
        let pole = PoleMass::about_pole(&mp, &r);
        let mm = pole.mass_matrix();
        prop_assert_eq!(mm, mm.transpose());
        prop_assert!(mm.cholesky().is_some(), "not positive definite: {mm}");
        // S_P = m [r]x is skew
        prop_assert_eq!(pole.s_p, -pole.s_p.transpose());
        let w = stack(&v, &omega);
        let quad = (w.transpose() * mm * w)[0];
        let vg = v + omega.cross(&r);
        let two_t = mp.m * vg.norm_squared() + (omega.transpose() * mp.inertia() * omega)[0];
        let scale = mp.m * (v.norm() + omega.norm() * r.norm()).powi(2)
            + jmax(&mp) * omega.norm_squared();
        prop_assert!((quad - two_t).abs() <= 1e-12 * scale, "w^T M w = {quad}, 2T = {two_t}");
        prop_assert!(quad > 0.0);
    }

    /// The south-west operator (2.22) applied to `x = (a, b)` is
    /// `(omega x a, v x a + omega x b)` for `w = (v, omega)`; the crate's
    /// `cross` and `cross_matrix` agree with nalgebra's cross product.
    #[test]
    fn south_west_cross_matches_its_definition(
        v in vec3(100.0), omega in vec3(3.0), a in vec3(100.0), b in vec3(100.0)
    ) {
        let w = stack(&v, &omega);
        let x = stack(&a, &b);
        let got = south_west_cross(&w) * x;
        let expected = stack(&omega.cross(&a), &(v.cross(&a) + omega.cross(&b)));
        prop_assert!((got - expected).abs().max() <= 1e-12 * (1.0 + expected.abs().max()));
        prop_assert_eq!(cross(&omega, &a), omega.cross(&a));
        prop_assert!((cross_matrix(&v) * b - v.cross(&b)).abs().max() <= 1e-12 * (v.norm() * b.norm()));
    }

    /// `MassProperties::new` names the offending field: non-positive mass
    /// (`m`), non-positive moment (`Jx`, `Jy`, `Jz`), `Jx Jz <= Jxz^2`
    /// (`Jxz`), a non-finite value (its own field).
    #[test]
    fn invalid_mass_properties_name_the_field(
        mp in mass_properties(), neg in 0.0f64..1e6, which in 0usize..5, bad in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)]
    ) {
        let (m, jx, jy, jz, jxz) = (mp.m, mp.jx, mp.jy, mp.jz, mp.jxz);
        prop_assert!(MassProperties::new(m, jx, jy, jz, jxz).is_ok());
        prop_assert_eq!(field_of(MassProperties::new(-neg, jx, jy, jz, jxz)), "m");
        prop_assert_eq!(field_of(MassProperties::new(m, -neg, jy, jz, jxz)), "Jx");
        prop_assert_eq!(field_of(MassProperties::new(m, jx, -neg, jz, jxz)), "Jy");
        prop_assert_eq!(field_of(MassProperties::new(m, jx, jy, -neg, jxz)), "Jz");
        // |Jxz| >= sqrt(Jx Jz): not positive definite
        let lim = (jx * jz).sqrt() * (1.0 + 1e-9);
        let sign = if jxz < 0.0 { -1.0 } else { 1.0 };
        prop_assert_eq!(field_of(MassProperties::new(m, jx, jy, jz, sign * (lim + neg))), "Jxz");
        let mut vals = [m, jx, jy, jz, jxz];
        vals[which] = bad;
        let names = ["m", "Jx", "Jy", "Jz", "Jxz"];
        prop_assert_eq!(
            field_of(MassProperties::new(vals[0], vals[1], vals[2], vals[3], vals[4])),
            names[which]
        );
    }

    /// A principal moment larger than the sum of the other two is not a
    /// realizable mass distribution; with `Jxz = 0` the body axes are
    /// principal and the error names the moment that is too large.
    #[test]
    fn triangle_inequality_violation_names_the_moment(
        a in 1.0f64..1e6, b in 1.0f64..1e6, extra in 1e-3f64..2.0, m in 1.0f64..1e5
    ) {
        let big = (a + b) * (1.0 + extra);
        prop_assert_eq!(field_of(MassProperties::new(m, big, a, b, 0.0)), "Jx");
        prop_assert_eq!(field_of(MassProperties::new(m, a, big, b, 0.0)), "Jy");
        prop_assert_eq!(field_of(MassProperties::new(m, a, b, big, 0.0)), "Jz");
        // the limit itself (a flat body) is accepted
        prop_assert!(MassProperties::new(m, a, b, a + b, 0.0).is_ok());
    }
}

#[test]
fn invalid_mass_properties_examples() {
    assert_eq!(field_of(MassProperties::new(0.0, 1.0, 1.0, 1.0, 0.0)), "m");
    assert_eq!(
        field_of(MassProperties::new(f64::NAN, 1.0, 1.0, 1.0, 0.0)),
        "m"
    );
    assert_eq!(field_of(MassProperties::new(1.0, 0.0, 1.0, 1.0, 0.0)), "Jx");
    // Jx Jz = Jxz^2 exactly: positive semi-definite only
    assert_eq!(
        field_of(MassProperties::new(1.0, 2.0, 3.0, 2.0, 2.0)),
        "Jxz"
    );
    assert_eq!(
        field_of(MassProperties::new(1.0, 1.0, 1.0, 1.0, f64::NAN)),
        "Jxz"
    );
    // Jz > Jx + Jy
    assert_eq!(field_of(MassProperties::new(1.0, 1.0, 1.0, 3.0, 0.0)), "Jz");
}
