//! Property tests of the residual `F(x', x, u)` (2.36) and of its
//! dual-number linearization: every reference is an equilibrium, the exact
//! Jacobians `M = dF/dx'`, `K = dF/dx`, `U = -dF/du` equal central finite
//! differences of the `f64` residual (an independent check of the
//! plumbing), `A = -M^-1 K` and `B = M^-1 U` solve `M A + K = 0`,
//! `M B - U = 0`, and a singular `M` or an Euler singularity is a typed
//! error.

use crate::common;

use common::{aircraft_with, derivative_table, general_reference, symmetric_reference, CASES};
use flightlin::aero::stability_derivatives::{
    arg, coef, DerivativeAircraft, LinearAero, Reference,
};
use flightlin::analysis::linearize::{jacobians, linearize_aircraft, reference_xdot};
use flightlin::model::equations::{residual, state, RigidAircraft, StateVector, N_STATES};
use flightlin::Error;
use nalgebra::{SMatrix, SVector};
use proptest::prelude::*;
use std::f64::consts::FRAC_PI_2;

type Mat9 = SMatrix<f64, N_STATES, N_STATES>;
type Mat94 = SMatrix<f64, N_STATES, 4>;

/// Relative step of the central differences in `x` and `u`.
const H: f64 = 1e-6;
/// Relative step in `x'` and `u`. Larger, because the `M` and `U` entries
/// can be small beside the terms of their rows (`qbar S c CZ_alphadot / (2
/// V^2)` or `qbar S CZ_dr` against the weight `m g`), so that rounding
/// (`eps |F| / h`) dominates at `1e-6`. The residual is affine in `x'` and in
/// `u` for the chapter's model, so the larger step costs no truncation
/// error, and any curvature a bug introduced would show as an
/// `O(H_AFFINE^2)` disagreement.
const H_AFFINE: f64 = 1e-4;
/// Tolerance of the finite-difference comparison, relative to each row's
/// scale.
const FD_TOL: f64 = 1e-6;

/// The Euler-angle rates from the body rates written out by hand, (2.2)-(2.3):
/// `phi' = p + tan(theta) (sin(phi) q + cos(phi) r)`, `theta' = cos(phi) q -
/// sin(phi) r`, `psi' = (sin(phi) q + cos(phi) r) / cos(theta)`.
fn euler_rates_by_hand(r: &Reference) -> [f64; 3] {
    let (sf, cf) = r.phi.sin_cos();
    let (st, ct) = r.theta.sin_cos();
    let a = sf * r.q + cf * r.r;
    [r.p + st / ct * a, cf * r.q - sf * r.r, a / ct]
}

/// Central finite differences of the `f64` residual: `(M, K, U)` with
/// `U = -dF/du`, step `H max(1, |x_j|)` in each state, `H_AFFINE max(1,
/// |z_j|)` in each `x'_j` and `u_j`.
fn finite_difference_jacobians(
    sys: &RigidAircraft<LinearAero>,
    xd: &StateVector<f64>,
    x: &StateVector<f64>,
    u: &SVector<f64, 4>,
) -> (Mat9, Mat9, Mat94) {
    let f =
        |xd: &StateVector<f64>, x: &StateVector<f64>, u: &SVector<f64, 4>| residual(sys, xd, x, u);
    let mut m = Mat9::zeros();
    let mut k = Mat9::zeros();
    let mut uu = Mat94::zeros();
    for j in 0..N_STATES {
        let h = H_AFFINE * xd[j].abs().max(1.0);
        let (mut p, mut q) = (*xd, *xd);
        p[j] += h;
        q[j] -= h;
        m.set_column(j, &((f(&p, x, u) - f(&q, x, u)) / (2.0 * h)));
        let h = H * x[j].abs().max(1.0);
        let (mut p, mut q) = (*x, *x);
        p[j] += h;
        q[j] -= h;
        k.set_column(j, &((f(xd, &p, u) - f(xd, &q, u)) / (2.0 * h)));
    }
    for j in 0..4 {
        let h = H_AFFINE * u[j].abs().max(1.0);
        let (mut p, mut q) = (*u, *u);
        p[j] += h;
        q[j] -= h;
        uu.set_column(j, &(-(f(xd, x, &p) - f(xd, x, &q)) / (2.0 * h)));
    }
    (m, k, uu)
}

/// Compare an exact Jacobian with finite differences row by row: entry
/// `(i, j)` times the column's step scale `s_j = max(1, |z_j|)` must agree
/// to `FD_TOL` times the row's largest such product.
fn fd_agrees<const C: usize>(
    what: &str,
    ad: &SMatrix<f64, N_STATES, C>,
    fd: &SMatrix<f64, N_STATES, C>,
    z: &SVector<f64, C>,
) -> Result<(), TestCaseError> {
    let s = z.map(|v| v.abs().max(1.0));
    for i in 0..N_STATES {
        let row_scale = (0..C).map(|j| ad[(i, j)].abs() * s[j]).fold(0.0, f64::max);
        for j in 0..C {
            let err = (ad[(i, j)] - fd[(i, j)]).abs() * s[j];
            prop_assert!(
                err <= FD_TOL * row_scale,
                "{what}[{i}][{j}]: dual {} vs finite differences {} (row scale {row_scale})",
                ad[(i, j)],
                fd[(i, j)]
            );
        }
    }
    Ok(())
}

/// `|R|` entrywise below `tol` times the entrywise scale `|P| |Q| + |S|`.
fn backward_ok<const C: usize>(
    what: &str,
    resid: &SMatrix<f64, N_STATES, C>,
    m: &Mat9,
    x: &SMatrix<f64, N_STATES, C>,
    rhs: &SMatrix<f64, N_STATES, C>,
) -> Result<(), TestCaseError> {
    let scale = m.abs() * x.abs() + rhs.abs();
    for i in 0..N_STATES {
        // row scale: an entry is judged against the largest term of its row
        let rs = (0..C).map(|j| scale[(i, j)]).fold(0.0, f64::max);
        for j in 0..C {
            prop_assert!(
                resid[(i, j)].abs() <= 1e-10 * rs,
                "{what}[{i}][{j}] = {} (row scale {rs})",
                resid[(i, j)]
            );
        }
    }
    Ok(())
}

/// `F(x0', x0, 0) = 0` with `x0' = reference_xdot(x0)`, relative to the
/// scale of the terms of each row, and `x0'` has zero accelerations and the
/// Euler rates of (2.2) written out by hand.
fn check_equilibrium(ac: &DerivativeAircraft) -> Result<(), TestCaseError> {
    let sys = ac.rigid_aircraft();
    let r = &ac.reference;
    let x0 = r.x0();
    let xd0 = reference_xdot(&x0).unwrap();
    let ed = euler_rates_by_hand(r);
    for j in 0..6 {
        prop_assert_eq!(xd0[j], 0.0);
    }
    for (k, e) in ed.iter().enumerate() {
        let got = xd0[state::PHI + k];
        prop_assert!(
            (got - e).abs() <= 1e-13 * (1.0 + e.abs()),
            "e0'[{k}] {got} vs {e}"
        );
    }
    let f = residual(&sys, &xd0, &x0, &SVector::zeros());
    let (m, g) = (ac.mass.m, r.g);
    let w = r.omega0().norm();
    let jsum = ac.mass.jx + ac.mass.jy + ac.mass.jz + ac.mass.jxz.abs();
    let edn = ed.iter().map(|x| x.abs()).sum::<f64>();
    let scale = [
        m * (w * r.speed + g),
        m * (w * r.speed + g),
        m * (w * r.speed + g),
        jsum * w * w,
        jsum * w * w,
        jsum * w * w,
        w + 2.0 * edn,
        w + 2.0 * edn,
        w + 2.0 * edn,
    ];
    for i in 0..N_STATES {
        prop_assert!(
            f[i].abs() <= 1e-10 * scale[i],
            "F[{i}] = {} at the reference (scale {})",
            f[i],
            scale[i]
        );
    }
    Ok(())
}

/// Dual-number `M, K, U` equal central differences of the `f64` residual at
/// `(xd, x, u)`.
fn check_fd_at(
    sys: &RigidAircraft<LinearAero>,
    xd: &StateVector<f64>,
    x: &StateVector<f64>,
    u: &SVector<f64, 4>,
) -> Result<(), TestCaseError> {
    let (m, k, uu) = jacobians(sys, xd, x, u);
    let (mf, kf, uf) = finite_difference_jacobians(sys, xd, x, u);
    fd_agrees("M", &m, &mf, xd)?;
    fd_agrees("K", &k, &kf, x)?;
    fd_agrees("U", &uu, &uf, u)?;
    Ok(())
}

fn check_state_space(ac: &DerivativeAircraft) -> Result<(), TestCaseError> {
    let sys = ac.rigid_aircraft();
    let lin = linearize_aircraft(&sys, &ac.reference.x0(), &SVector::zeros()).unwrap();
    // the same M, K, U as the Jacobians at the computed reference derivative
    let x0 = ac.reference.x0();
    let (m, k, u) = jacobians(&sys, &reference_xdot(&x0).unwrap(), &x0, &SVector::zeros());
    prop_assert_eq!(lin.m, m);
    prop_assert_eq!(lin.k, k);
    prop_assert_eq!(lin.u, u);
    backward_ok("M A + K", &(lin.m * lin.a + lin.k), &lin.m, &lin.a, &lin.k)?;
    backward_ok("M B - U", &(lin.m * lin.b - lin.u), &lin.m, &lin.b, &lin.u)?;
    Ok(())
}

/// A perturbation of the reference, to check the Jacobians away from it.
fn perturbation() -> impl Strategy<Value = (StateVector<f64>, StateVector<f64>, SVector<f64, 4>)> {
    (
        proptest::collection::vec(-1.0f64..1.0, 9),
        proptest::collection::vec(-1.0f64..1.0, 9),
        proptest::collection::vec(-0.2f64..0.2, 4),
    )
        .prop_map(|(dx, dxd, du)| {
            // m/s, rad/s, rad for x; m/s^2, rad/s^2, rad/s for x'
            let sx = [10.0, 10.0, 10.0, 0.3, 0.3, 0.3, 0.3, 0.25, 0.3];
            let sxd = [10.0, 10.0, 10.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0];
            (
                StateVector::from_fn(|i, _| dx[i] * sx[i]),
                StateVector::from_fn(|i, _| dxd[i] * sxd[i]),
                SVector::<f64, 4>::from_fn(|i, _| du[i]),
            )
        })
}

/// The aircraft of the singular-mass test: `CZ_alphadot = m1 / c1` with
/// `m1 = m / (1/2 rho Vref S)`, `c1 = c / (2 Vref)`, and no other `v'`
/// dependence of `CZ` (`CZ_udot = CZ_betadot = 0`), so the Z row of `M`,
/// `m - 1/2 rho Vref^2 S c/(2 Vref^2) CZ_alphadot` in the `W'` column and
/// zero elsewhere, vanishes.
fn alphadot_cancels_mass(mut ac: DerivativeAircraft) -> DerivativeAircraft {
    let r = &ac.reference;
    let m1 = ac.mass.m / (0.5 * r.rho * r.speed * ac.geometry.s);
    let c1 = ac.geometry.c / (2.0 * r.speed);
    let t = &mut ac.derivatives.values;
    t[(coef::CZ, arg::ALPHADOT)] = m1 / c1;
    t[(coef::CZ, arg::UDOT)] = 0.0;
    t[(coef::CZ, arg::BETADOT)] = 0.0;
    ac
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(CASES))]

    /// Every (2.92) reference is an equilibrium of the residual with the
    /// computed reference coefficients: `F(x0', x0, 0) = 0`.
    #[test]
    fn symmetric_reference_is_an_equilibrium(
        ac in aircraft_with(symmetric_reference(), derivative_table(false, true))
    ) {
        check_equilibrium(&ac)?;
    }

    /// Every reference, with sideslip, bank, roll and yaw rate too, is an
    /// equilibrium: `F(x0', x0, 0) = 0`.
    #[test]
    fn general_reference_is_an_equilibrium(
        ac in aircraft_with(general_reference(), derivative_table(false, true))
    ) {
        check_equilibrium(&ac)?;
    }

    /// Dual-number `M, K, U` equal central finite differences of the `f64`
    /// residual at a (2.92) reference, every derivative random.
    #[test]
    fn jacobians_equal_finite_differences_at_symmetric_reference(
        ac in aircraft_with(symmetric_reference(), derivative_table(false, true))
    ) {
        let x0 = ac.reference.x0();
        check_fd_at(&ac.rigid_aircraft(), &reference_xdot(&x0).unwrap(), &x0, &SVector::zeros())?;
    }

    /// Same at a general reference (sideslip, bank, roll and yaw rate).
    #[test]
    fn jacobians_equal_finite_differences_at_general_reference(
        ac in aircraft_with(general_reference(), derivative_table(false, true))
    ) {
        let x0 = ac.reference.x0();
        check_fd_at(&ac.rigid_aircraft(), &reference_xdot(&x0).unwrap(), &x0, &SVector::zeros())?;
    }

    /// Same away from any reference: at a random `(x', x, u)` near a general
    /// reference, where the products and trigonometric terms all have
    /// non-trivial derivatives.
    #[test]
    fn jacobians_equal_finite_differences_off_reference(
        ac in aircraft_with(general_reference(), derivative_table(false, true)),
        (dx, xd, u) in perturbation(),
    ) {
        let x = ac.reference.x0() + dx;
        check_fd_at(&ac.rigid_aircraft(), &xd, &x, &u)?;
    }

    /// `A = -M^-1 K`, `B = M^-1 U` solve `M A + K = 0` and `M B - U = 0`,
    /// and `linearize_aircraft` returns the Jacobians at the computed `x0'`.
    #[test]
    fn state_space_solves_the_implicit_form_symmetric(
        ac in aircraft_with(symmetric_reference(), derivative_table(false, true))
    ) {
        check_state_space(&ac)?;
    }

    /// Same at a general reference.
    #[test]
    fn state_space_solves_the_implicit_form_general(
        ac in aircraft_with(general_reference(), derivative_table(false, true))
    ) {
        check_state_space(&ac)?;
    }

    /// `CZ_alphadot = m1 / c1` makes the Z row of `M` vanish (`m1 - c1
    /// CZ_alphadot = 0`): `linearize_aircraft` refuses with
    /// `Error::SingularMass` naming alpha-dot.
    #[test]
    fn alphadot_cancelling_the_mass_is_a_singular_mass_error(
        ac in aircraft_with(general_reference(), derivative_table(false, true))
    ) {
        let ac = alphadot_cancels_mass(ac);
        let sys = ac.rigid_aircraft();
        let x0 = ac.reference.x0();
        // the premise: the Z row of M is zero to rounding
        let (m, _, _) = jacobians(&sys, &reference_xdot(&x0).unwrap(), &x0, &SVector::zeros());
        let zrow = m.row(2).abs().max();
        prop_assert!(zrow <= 1e-12 * ac.mass.m, "Z row of M: {}", m.row(2));
        match linearize_aircraft(&sys, &x0, &SVector::zeros()) {
            Err(Error::SingularMass { condition, cond }) => {
                prop_assert!(
                    condition.contains("alpha-dot"),
                    "condition does not name alpha-dot: {condition}"
                );
                prop_assert!(cond.is_nan() || cond > 1e14, "cond = {cond}");
            }
            other => prop_assert!(false, "expected SingularMass, got {other:?}"),
        }
    }
}

/// Pitch angle of +-90 deg: the reference derivative cannot be computed
/// (`S321^-1` does not exist) and the reference does not validate; both are
/// `Error::EulerSingularity`, never a huge finite number.
#[test]
fn vertical_attitude_is_an_euler_singularity() {
    for theta in [FRAC_PI_2, -FRAC_PI_2] {
        let r = Reference::symmetric(100.0, 0.05, theta, 0.1, 1.0, 9.81);
        assert!(matches!(r.validate(), Err(Error::EulerSingularity { .. })));
        assert!(matches!(
            reference_xdot(&r.x0()),
            Err(Error::EulerSingularity { .. })
        ));
        let ac = DerivativeAircraft {
            name: "vertical".into(),
            mass: flightlin::model::rigid_body::MassProperties::new(
                1000.0, 1000.0, 3000.0, 3500.0, 50.0,
            )
            .unwrap(),
            geometry: flightlin::aero::stability_derivatives::Geometry {
                s: 16.0,
                b: 10.0,
                c: 1.6,
            },
            reference: r,
            derivatives: Default::default(),
        };
        assert!(matches!(ac.validate(), Err(Error::EulerSingularity { .. })));
        assert!(matches!(
            linearize_aircraft(&ac.rigid_aircraft(), &r.x0(), &SVector::zeros()),
            Err(Error::EulerSingularity { .. })
        ));
    }
}
