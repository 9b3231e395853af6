//! State forms: every form has the eigenvalues of the body-axis model, the
//! transformations round-trip, the chapter form is the chapter's scaling,
//! the stability axes zero `W_s0`, and the `(Va, alpha, beta)` Jacobian is
//! the analytic one and inverts the outputs `Va`, `alpha`, `beta`.

use crate::common;

use common::{aircraft_with, derivative_table, general_reference, symmetric_reference, CASES};
use flightlin::aero::stability_derivatives::DerivativeAircraft;
use flightlin::analysis::chapter::{project_longitudinal, ChapterScaling, LON_COLS, LON_ROWS};
use flightlin::analysis::eigen::eigenvalues;
use flightlin::analysis::linearize::{linearize_aircraft, Linearization};
use flightlin::analysis::outputs::{derivative_aircraft_model, Output};
use flightlin::analysis::state_forms::*;
use flightlin::analysis::transfer::{transfer_function, Reduction};
use flightlin::io::aircraft_file::default_aircraft;
use flightlin::model::equations::state;
use nalgebra::{SMatrix, SVector, Vector3};
use proptest::prelude::*;

fn lin_of(dac: &DerivativeAircraft) -> Linearization<9, 4> {
    linearize_aircraft(
        &dac.rigid_aircraft(),
        &dac.reference.x0(),
        &SVector::zeros(),
    )
    .unwrap()
}

fn forms(dac: &DerivativeAircraft) -> [StateForm; 4] {
    [
        StateForm::Body,
        StateForm::Chapter(ChapterScaling::of(dac)),
        StateForm::Stability,
        StateForm::AirData,
    ]
}

/// Largest distance from each eigenvalue of `a` to its nearest unused one
/// of `b`, relative to the spectral radius.
fn eig_distance(a: &[(f64, f64)], b: &[(f64, f64)]) -> f64 {
    assert_eq!(a.len(), b.len());
    let rho = a
        .iter()
        .chain(b)
        .fold(1e-300f64, |m, z| m.max(z.0.hypot(z.1)));
    let mut used = vec![false; b.len()];
    let mut worst = 0.0f64;
    for x in a {
        let (k, d) = b
            .iter()
            .enumerate()
            .filter(|(k, _)| !used[*k])
            .map(|(k, y)| (k, (x.0 - y.0).hypot(x.1 - y.1)))
            .min_by(|p, q| p.1.total_cmp(&q.1))
            .unwrap();
        used[k] = true;
        worst = worst.max(d / rho);
    }
    worst
}

fn identity_error(m: &SMatrix<f64, 9, 9>) -> f64 {
    (m - SMatrix::<f64, 9, 9>::identity()).abs().max()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(CASES))]

    /// At random references that need not be of the form (2.92) (sideslip,
    /// bank, roll and yaw rates, pitch rate, W0 of either sign), every form's
    /// `A_z = T^-1 A T` and `-M_z^-1 K_z` have the body model's eigenvalues
    /// to 1e-10 of the spectral radius; `T^-1 T = I`, and going from one
    /// form to another and back is the identity.
    #[test]
    fn every_form_has_the_same_eigenvalues(
        dac in aircraft_with(general_reference(), derivative_table(false, true))
    ) {
        let lin = lin_of(&dac);
        let x0 = dac.reference.x0();
        let ev = eigenvalues(&lin.a);
        let changes: Vec<FormChange> = forms(&dac)
            .iter()
            .map(|f| FormChange::new(*f, &x0).unwrap())
            .collect();
        for fc in &changes {
            prop_assert!(identity_error(&(fc.t_inv * fc.t)) < 1e-13, "{}: T^-1 T", fc.form.name());
            prop_assert!(identity_error(&(fc.t * fc.t_inv)) < 1e-13, "{}: T T^-1", fc.form.name());
            let z = fc.apply(&lin);
            let d = eig_distance(&ev, &eigenvalues(&z.a));
            prop_assert!(d < 1e-10, "{}: eigenvalues of T^-1 A T off by {:e}", fc.form.name(), d);
            let a_mku = -(z.m.try_inverse().unwrap() * z.k);
            let b_mku = z.m.try_inverse().unwrap() * z.u;
            let d = eig_distance(&ev, &eigenvalues(&a_mku));
            prop_assert!(d < 1e-10, "{}: eigenvalues of -M^-1 K off by {:e}", fc.form.name(), d);
            let scale = z.a.abs().max().max(1e-300);
            prop_assert!((a_mku - z.a).abs().max() < 1e-9 * scale, "{}: A from M, K", fc.form.name());
            let scale = z.b.abs().max().max(1e-300);
            prop_assert!((b_mku - z.b).abs().max() < 1e-9 * scale, "{}: B from M, U", fc.form.name());
        }
        for f in &changes {
            for g in &changes {
                let there_and_back = FormChange::between(g, f) * FormChange::between(f, g);
                prop_assert!(identity_error(&there_and_back) < 1e-12, "{} -> {} -> back", f.form.name(), g.form.name());
            }
        }
    }

    /// The chapter form is exactly the chapter's scaling of the full model,
    /// and at (2.92) references its longitudinal block is the projection
    /// (2.101).
    #[test]
    fn chapter_form_is_the_chapter_scaling(
        dac in aircraft_with(symmetric_reference(), derivative_table(true, true))
    ) {
        let lin = lin_of(&dac);
        let s = ChapterScaling::of(&dac);
        let z = transform(&lin, &dac.reference.x0(), StateForm::Chapter(s)).unwrap();
        let (m, k, u) = s.scale_full(&lin);
        let rel = |a: &SMatrix<f64, 9, 9>, b: &SMatrix<f64, 9, 9>| {
            (a - b).abs().max() / b.abs().max().max(1e-300)
        };
        prop_assert!(rel(&z.m, &m) < 1e-15 && rel(&z.k, &k) < 1e-15);
        prop_assert!((z.u - u).abs().max() <= 1e-15 * u.abs().max());
        let lon = project_longitudinal(&lin, &s).unwrap();
        for (i, ri) in LON_ROWS.iter().enumerate() {
            for (j, cj) in LON_COLS.iter().enumerate() {
                prop_assert_eq!(lon.m[(i, j)], z.m[(*ri, *cj)]);
                prop_assert_eq!(lon.k[(i, j)], z.k[(*ri, *cj)]);
            }
        }
        prop_assert_eq!(z.states[0], "u");
    }

    /// Stability axes: the reference velocity has no `W_s`; the rotation is
    /// orthonormal.
    #[test]
    fn stability_axes_zero_w0(dac in aircraft_with(general_reference(), derivative_table(false, false))) {
        let x0 = dac.reference.x0();
        let fc = FormChange::new(StateForm::Stability, &x0).unwrap();
        let zs = fc.t_inv * x0;
        let va = dac.reference.speed;
        let (sb, cb) = dac.reference.beta.sin_cos();
        prop_assert!(zs[state::W].abs() < 1e-13 * va);
        prop_assert!((zs[state::U] - va * cb).abs() < 1e-12 * va);
        prop_assert!((zs[state::V] - va * sb).abs() < 1e-12 * va);
        prop_assert!(identity_error(&(fc.t.transpose() * fc.t)) < 1e-15);
    }

    /// `(Va, alpha, beta)`: the dual-number Jacobian is the analytic one,
    /// and the outputs `Va, alpha, beta` (rows of `C` by outputs.rs) read
    /// the new states exactly: `C_(Va,alpha,beta) T = [I 0]`.
    #[test]
    fn air_data_jacobian_is_analytic(dac in aircraft_with(general_reference(), derivative_table(false, true))) {
        let r = &dac.reference;
        let (j, h) = air_data_jacobians(&r.v0()).unwrap();
        let (va, (sa, ca), (sb, cb)) = (r.speed, r.alpha.sin_cos(), r.beta.sin_cos());
        #[rustfmt::skip]
        let want = nalgebra::Matrix3::new(
            ca * cb, -va * sa * cb, -va * ca * sb,
            sb,      0.0,           va * cb,
            sa * cb, va * ca * cb,  -va * sa * sb,
        );
        prop_assert!((j - want).abs().max() < 1e-13 * va);
        prop_assert!((h * j - nalgebra::Matrix3::identity()).abs().max() < 1e-13);
        let ss = derivative_aircraft_model(&dac, &[Output::Airspeed, Output::Alpha, Output::Beta]).unwrap();
        let fc = FormChange::new(StateForm::AirData, &r.x0()).unwrap();
        let z = fc.state_space(&ss).unwrap();
        for i in 0..3 {
            for k in 0..9 {
                let want = if i == k { 1.0 } else { 0.0 };
                prop_assert!((z.c[(i, k)] - want).abs() < 1e-13, "C T [{}][{}] = {}", i, k, z.c[(i, k)]);
            }
        }
        prop_assert_eq!(&z.states[..3], &["Va", "alpha", "beta"]);
        prop_assert_eq!(&z.state_units[..3], &["m/s", "rad", "rad"]);
    }
}

/// A transfer function does not depend on the state variables: `q/de` and
/// `nz/de` are the same in every form.
#[test]
fn transfer_functions_are_form_independent() {
    let mut dac = default_aircraft().unwrap();
    dac.reference.alpha = 0.1;
    dac.reference.theta = 0.15;
    dac.reference.q = 0.05;
    let ss = derivative_aircraft_model(&dac, &Output::ALL).unwrap();
    let g0 = transfer_function(&ss, "nz", "de", Reduction::Full).unwrap();
    let q0 = transfer_function(&ss, "q", "de", Reduction::Structural).unwrap();
    for f in forms(&dac) {
        let fc = FormChange::new(f, &dac.reference.x0()).unwrap();
        let z = fc.state_space(&ss).unwrap();
        let g = transfer_function(&z, "nz", "de", Reduction::Full).unwrap();
        let scale = g0.siso.num.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (a, b) in g.siso.num.iter().zip(&g0.siso.num) {
            assert!(
                (a - b).abs() < 1e-9 * scale,
                "{}: {:?} vs {:?}",
                f.name(),
                g.siso.num,
                g0.siso.num
            );
        }
        let q = transfer_function(&z, "q", "de", Reduction::Structural).unwrap();
        assert_eq!(q.siso.den.len(), q0.siso.den.len(), "{}", f.name());
    }
}

#[test]
fn names_and_errors() {
    let dac = default_aircraft().unwrap();
    let s = ChapterScaling::of(&dac);
    for f in forms(&dac) {
        assert_eq!(StateForm::from_name(f.name(), &s).unwrap(), f);
    }
    assert!(StateForm::from_name("wind-axes", &s).is_err());
    // (Va, alpha, beta) are no coordinates at zero airspeed
    assert!(FormChange::new(StateForm::AirData, &SVector::zeros()).is_err());
    assert!(air_data_jacobians(&Vector3::new(0.0, 10.0, 0.0)).is_err());
    // a form applies to the body model only
    let lin = lin_of(&dac);
    let lon = flightlin::analysis::outputs::StateSpace::from_linearization(
        &project_longitudinal(&lin, &s).unwrap(),
    );
    let fc = FormChange::new(StateForm::Stability, &dac.reference.x0()).unwrap();
    assert!(fc.state_space(&lon).is_err());
    let mut bad = s;
    bad.vref = 0.0;
    assert!(FormChange::new(StateForm::Chapter(bad), &dac.reference.x0()).is_err());
    assert_eq!(StateForm::Chapter(s).units()[0], "1");
    assert_eq!(StateForm::Stability.units()[3], "rad/s");
}
