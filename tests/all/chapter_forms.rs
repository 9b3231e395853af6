//! The chapter's decoupled forms (2.104), (2.111): the dual-number
//! projection (exact) against the hand formulas as printed, and each
//! erratum of `docs/errata.md` as an executable fact.
//!
//! Expected values are computed here from the raw aircraft parameters (m,
//! rho, S, b, c, Vref, alpha, q0, Jy), independently of the crate's
//! `chapter::Groups`.

use crate::common;

use common::{
    aircraft_with, derivative_table, max_rel_diff, stability_axes_reference, symmetric_reference,
    CASES,
};
use flightlin::aero::stability_derivatives::{arg, coef, DerivativeAircraft};
use flightlin::analysis::chapter::*;
use flightlin::analysis::eigen::eigenvalues;
use flightlin::analysis::linearize::{
    jacobians, linearize_aircraft, reference_xdot, Linearization,
};
use flightlin::model::equations::{residual, row, state};
use nalgebra::{SMatrix, SVector};
use proptest::prelude::*;

fn exact(ac: &DerivativeAircraft) -> (Linearization<4, 2>, Linearization<5, 2>) {
    let sys = ac.rigid_aircraft();
    let lin = linearize_aircraft(&sys, &ac.reference.x0(), &SVector::zeros()).unwrap();
    let s = ChapterScaling::of(ac);
    (
        project_longitudinal(&lin, &s).unwrap(),
        project_lateral(&lin, &s).unwrap(),
    )
}

/// `m1 = m / (1/2 rho Vref S)` from the raw parameters.
fn m1(ac: &DerivativeAircraft) -> f64 {
    2.0 * ac.mass.m / (ac.reference.rho * ac.reference.speed * ac.geometry.s)
}

/// `1/2 rho Vref^2 S`.
fn qs(ac: &DerivativeAircraft) -> f64 {
    0.5 * ac.reference.rho * ac.reference.speed.powi(2) * ac.geometry.s
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-10 * scale.max(a.abs()).max(b.abs()).max(1.0)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(CASES))]

    /// Where the chapter's assumptions hold exactly (W0 = 0, q0 = 0,
    /// chessboard derivatives with a zero udot column), (2.104) and (2.111)
    /// as printed equal the dual-number projection.
    #[test]
    fn printed_equals_exact_where_chapter_assumptions_hold(
        ac in aircraft_with(stability_axes_reference(), derivative_table(true, false))
    ) {
        let (lon, lat) = exact(&ac);
        let (m, k, u) = printed_longitudinal(&ac);
        prop_assert!(max_rel_diff(&m, &lon.m) < 1e-10);
        prop_assert!(max_rel_diff(&k, &lon.k) < 1e-10);
        prop_assert!(max_rel_diff(&u, &lon.u) < 1e-10);
        let (m, k, u) = printed_lateral(&ac);
        prop_assert!(max_rel_diff(&m, &lat.m) < 1e-10);
        prop_assert!(max_rel_diff(&k, &lat.k) < 1e-10);
        prop_assert!(max_rel_diff(&u, &lat.u) < 1e-10);
        // and so do A and B
        let plon = longitudinal_system(printed_longitudinal(&ac)).unwrap();
        prop_assert!(max_rel_diff(&plon.a, &lon.a) < 1e-9);
        prop_assert!(max_rel_diff(&plon.b, &lon.b) < 1e-9);
        let plat = lateral_system(printed_lateral(&ac)).unwrap();
        prop_assert!(max_rel_diff(&plat.a, &lat.a) < 1e-9);
        prop_assert!(max_rel_diff(&plat.b, &lat.b) < 1e-9);
    }

    /// With every erratum corrected, the hand formulas equal the exact
    /// projection at every (2.92) reference (any W0, q0, theta0) for any
    /// derivatives, the udot column included.
    #[test]
    fn corrected_equals_exact_at_every_symmetric_reference(
        ac in aircraft_with(symmetric_reference(), derivative_table(false, true))
    ) {
        let (lon, lat) = exact(&ac);
        let (m, k, u) = corrected_longitudinal(&ac);
        prop_assert!(max_rel_diff(&m, &lon.m) < 1e-10, "M_LON {} vs {}", m, lon.m);
        prop_assert!(max_rel_diff(&k, &lon.k) < 1e-10, "K_LON {} vs {}", k, lon.k);
        prop_assert!(max_rel_diff(&u, &lon.u) < 1e-10);
        let (m, k, u) = corrected_lateral(&ac);
        prop_assert!(max_rel_diff(&m, &lat.m) < 1e-10, "M_LAT {} vs {}", m, lat.m);
        prop_assert!(max_rel_diff(&k, &lat.k) < 1e-10, "K_LAT {} vs {}", k, lat.k);
        prop_assert!(max_rel_diff(&u, &lat.u) < 1e-10);
    }

    /// Printed minus exact is exactly the errata table: every other entry of
    /// every matrix agrees.
    #[test]
    fn printed_minus_exact_is_exactly_the_errata(
        ac in aircraft_with(symmetric_reference(), derivative_table(true, true))
    ) {
        let (lon, lat) = exact(&ac);
        let (pm, pk, pu) = printed_longitudinal(&ac);
        let (dm, dk, du) = longitudinal_errata_difference(&ac);
        prop_assert!(max_rel_diff(&(pm - dm), &lon.m) < 1e-10);
        prop_assert!(max_rel_diff(&(pk - dk), &lon.k) < 1e-10);
        prop_assert!(max_rel_diff(&(pu - du), &lon.u) < 1e-10);
        let (pm, pk, pu) = printed_lateral(&ac);
        let (dm, dk, du) = lateral_errata_difference(&ac);
        prop_assert!(max_rel_diff(&(pm - dm), &lat.m) < 1e-10);
        prop_assert!(max_rel_diff(&(pk - dk), &lat.k) < 1e-10);
        prop_assert!(max_rel_diff(&(pu - du), &lat.u) < 1e-10);
    }

    /// E1, (2.104b) K_LON[Z][q]: printed `-c1 CZ_q - m1`, exact `-c1 CZ_q -
    /// m1 U0/Vref`; they differ by `m1 (1 - cos alpha0)` and agree when W0 = 0.
    #[test]
    fn erratum_e1_k_lon_z_q(ac in aircraft_with(symmetric_reference(), derivative_table(true, false))) {
        let (lon, _) = exact(&ac);
        let c1 = ac.geometry.c / (2.0 * ac.reference.speed);
        let cz_q = ac.derivatives.values[(coef::CZ, arg::Q)];
        let want = -c1 * cz_q - m1(&ac) * ac.reference.alpha.cos();
        prop_assert!(close(lon.k[(1, 2)], want, m1(&ac)));
        let printed = printed_longitudinal(&ac).1[(1, 2)];
        prop_assert!(close(printed - lon.k[(1, 2)], -m1(&ac) * (1.0 - ac.reference.alpha.cos()), m1(&ac)));
    }

    /// E2, (2.111b) K_LAT[Y][r]: printed `-b1 CY_r + m1`, exact `-b1 CY_r +
    /// m1 U0/Vref`.
    #[test]
    fn erratum_e2_k_lat_y_r(ac in aircraft_with(symmetric_reference(), derivative_table(true, false))) {
        let (_, lat) = exact(&ac);
        let b1 = ac.geometry.b / (2.0 * ac.reference.speed);
        let cy_r = ac.derivatives.values[(coef::CY, arg::R)];
        let want = -b1 * cy_r + m1(&ac) * ac.reference.alpha.cos();
        prop_assert!(close(lat.k[(0, 2)], want, m1(&ac)));
        let printed = printed_lateral(&ac).1[(0, 2)];
        prop_assert!(close(printed - lat.k[(0, 2)], m1(&ac) * (1.0 - ac.reference.alpha.cos()), m1(&ac)));
    }

    /// E3 and E4, (2.111b) K_LAT[L][r] and K_LAT[N][p]: the exact entries
    /// have `q0 (Jz - Jy)/(qbar S b)` and `q0 (Jy - Jx)/(qbar S b)`; the
    /// printed `Jy1` of (2.105c) is normalized with c, so printed minus exact
    /// is `-+ q0 Jy (1/(qbar S c) - 1/(qbar S b))`.
    #[test]
    fn erratum_e3_e4_jy_normalization(ac in aircraft_with(symmetric_reference(), derivative_table(true, false))) {
        let (_, lat) = exact(&ac);
        let q = qs(&ac);
        let (b, c) = (ac.geometry.b, ac.geometry.c);
        let b1 = b / (2.0 * ac.reference.speed);
        let q0 = ac.reference.q;
        let t = &ac.derivatives.values;
        let want_lr = -b1 * t[(coef::CL, arg::R)] + q0 * (ac.mass.jz - ac.mass.jy) / (q * b);
        let want_np = -b1 * t[(coef::CN, arg::P)] + q0 * (ac.mass.jy - ac.mass.jx) / (q * b);
        let scale = (ac.mass.jx + ac.mass.jy + ac.mass.jz) / (q * b.min(c));
        prop_assert!(close(lat.k[(1, 2)], want_lr, scale));
        prop_assert!(close(lat.k[(2, 1)], want_np, scale));
        let (_, pk, _) = printed_lateral(&ac);
        let dj = q0 * ac.mass.jy * (1.0 / (q * c) - 1.0 / (q * b));
        prop_assert!(close(pk[(1, 2)] - lat.k[(1, 2)], -dj, scale));
        prop_assert!(close(pk[(2, 1)] - lat.k[(2, 1)], dj, scale));
    }

    /// E5, (2.111b) K_LAT[kin_r][phi]: exact `-q0`, printed 0, because
    /// (2.48) assumes e0' = 0 while q0 != 0 makes theta0' = q0.
    #[test]
    fn erratum_e5_kinematic_r_phi(ac in aircraft_with(symmetric_reference(), derivative_table(true, false))) {
        let (_, lat) = exact(&ac);
        prop_assert!(close(lat.k[(4, 3)], -ac.reference.q, 1.0));
        prop_assert_eq!(printed_lateral(&ac).1[(4, 3)], 0.0);
    }

    /// E6, (2.104a) the u column of M_LON: exact `(m1 - c1 CX_udot, -c1
    /// CZ_udot, -c1 Cm_udot, 0)`, printed `(m1, 0, 0, 0)`.
    #[test]
    fn erratum_e6_udot_column(ac in aircraft_with(symmetric_reference(), derivative_table(true, true))) {
        let (lon, _) = exact(&ac);
        let c1 = ac.geometry.c / (2.0 * ac.reference.speed);
        let t = &ac.derivatives.values;
        let m1v = m1(&ac);
        prop_assert!(close(lon.m[(0, 0)], m1v - c1 * t[(coef::CX, arg::UDOT)], m1v));
        prop_assert!(close(lon.m[(1, 0)], -c1 * t[(coef::CZ, arg::UDOT)], m1v));
        prop_assert!(close(lon.m[(2, 0)], -c1 * t[(coef::CM, arg::UDOT)], m1v));
        let (pm, _, _) = printed_longitudinal(&ac);
        prop_assert_eq!(pm[(1, 0)], 0.0);
        prop_assert_eq!(pm[(0, 0)], m1(&ac));
    }

    /// The chapter's scaling is a similarity transformation of each block,
    /// so at a decoupled reference the eigenvalues of the full 9-state A are
    /// those of A_LON together with those of A_LAT.
    #[test]
    fn full_eigenvalues_are_the_union_of_the_decoupled_ones(
        ac in aircraft_with(symmetric_reference(), derivative_table(true, true))
    ) {
        let sys = ac.rigid_aircraft();
        let lin = linearize_aircraft(&sys, &ac.reference.x0(), &SVector::zeros()).unwrap();
        let (lon, lat) = exact(&ac);
        let full = eigenvalues(&lin.a);
        let mut parts = eigenvalues(&lon.a);
        parts.extend(eigenvalues(&lat.a));
        let scale = full.iter().map(|(r, i)| r.hypot(*i)).fold(1.0, f64::max);
        // each eigenvalue of the parts is found in the full spectrum
        for (re, im) in parts {
            let d = full.iter().map(|(r, i)| (r - re).hypot(i - im)).fold(f64::INFINITY, f64::min);
            prop_assert!(d < 1e-7 * scale, "eigenvalue {re}+{im}i not in full spectrum {full:?}");
        }
    }
}

/// The reference derivative is computed, not assumed zero: at q0 != 0,
/// `x0' = 0` (the chapter's e0' = 0 of (2.48)) does not satisfy the
/// kinematic row `S e' - omega = 0`, while `reference_xdot` does (theta0' =
/// q0), and only the assumed-zero x0' reproduces the printed 0 of E5.
#[test]
fn reference_rates_are_computed_not_assumed_zero() {
    let q0 = 0.2;
    let mut t = flightlin::aero::stability_derivatives::DerivativeTable::default();
    t.set("CZ_alpha", -5.0).unwrap();
    t.set("Cm_alpha", -1.0).unwrap();
    let ac = DerivativeAircraft {
        name: "pull-up".into(),
        mass: flightlin::model::rigid_body::MassProperties::new(
            1000.0, 1000.0, 2000.0, 2800.0, 50.0,
        )
        .unwrap(),
        geometry: flightlin::aero::stability_derivatives::Geometry {
            s: 16.0,
            b: 10.0,
            c: 1.5,
        },
        reference: flightlin::aero::stability_derivatives::Reference::symmetric(
            60.0, 0.05, 0.1, q0, 1.2, 9.80665,
        ),
        derivatives: t,
    };
    let sys = ac.rigid_aircraft();
    let x0 = ac.reference.x0();
    let u0 = SVector::<f64, 4>::zeros();
    let xd = reference_xdot(&x0).unwrap();
    assert_eq!(xd[state::THETA], q0); // theta' = q0 cos(phi0), phi0 = 0
    assert_eq!(xd[state::PHI], 0.0);
    assert_eq!(xd[state::PSI], 0.0);
    let f = residual(&sys, &xd, &x0, &u0);
    assert!(f.abs().max() < 1e-9 * ac.mass.m * 9.8);
    let f_zero = residual(&sys, &SVector::zeros(), &x0, &u0);
    assert_eq!(f_zero[row::KIN_Q], -q0);
    // linearizing at the assumed x0' = 0 loses the -q0 of E5
    let (_, k_assumed, _) = jacobians(&sys, &SVector::zeros(), &x0, &u0);
    assert_eq!(k_assumed[(row::KIN_R, state::PHI)], 0.0);
    let (_, k_exact, _) = jacobians(&sys, &xd, &x0, &u0);
    assert_eq!(k_exact[(row::KIN_R, state::PHI)], -q0);
}

/// The errata table in the docs and in the code agree, and name tests that
/// exist in this file.
#[test]
fn errata_table_rows_are_documented_and_backed_by_tests() {
    let doc =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/errata.md")).unwrap();
    let this = std::fs::read_to_string(file!()).unwrap();
    for e in ERRATA.iter() {
        assert!(
            doc.contains(e.id) && doc.contains(e.entry),
            "{} missing from docs/errata.md",
            e.id
        );
        let test_name = e.test.rsplit("::").next().unwrap();
        assert!(
            this.contains(&format!("fn {test_name}(")),
            "test {test_name} of {} missing",
            e.id
        );
    }
    let _ = SMatrix::<f64, 1, 1>::zeros();
}
