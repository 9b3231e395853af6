//! Eigenvalue sensitivities by hyper-dual numbers against central finite
//! differences of the eigenvalues (a second, independent method).

use crate::common;

use common::{aircraft_with, derivative_table, symmetric_reference};
use flightlin::aero::stability_derivatives::DerivativeAircraft;
use flightlin::analysis::chapter::{project_lateral, project_longitudinal, ChapterScaling};
use flightlin::analysis::linearize::Linearization;
use flightlin::analysis::linearize::{jacobians, linearize_aircraft, reference_xdot};
use flightlin::analysis::modes::{lateral_modes, longitudinal_modes, Mode};
use flightlin::analysis::sensitivity::*;
use flightlin::model::equations::residual;
use nalgebra::{SVector, Vector3};
use proptest::prelude::*;

/// The aircraft with the parameter `p` changed by `h`, and the CG shift (m)
/// at which it is to be linearized (a CG shift is not a field of the
/// aircraft).
fn perturbed(ac: &DerivativeAircraft, p: Parameter, h: f64) -> (DerivativeAircraft, Vector3<f64>) {
    let mut a = ac.clone();
    let mut shift = Vector3::zeros();
    match p {
        Parameter::Derivative(i, j) => a.derivatives.values[(i, j)] += h,
        Parameter::Mass => a.mass.m += h,
        Parameter::Jx => a.mass.jx += h,
        Parameter::Jy => a.mass.jy += h,
        Parameter::Jz => a.mass.jz += h,
        Parameter::Jxz => a.mass.jxz += h,
        Parameter::CgX => shift[0] = h,
        Parameter::CgY => shift[1] = h,
        Parameter::CgZ => shift[2] = h,
    }
    (a, shift)
}

fn modes_of(ac: &DerivativeAircraft, lin: &Linearization<9, 4>) -> (Vec<Mode>, Vec<Mode>) {
    let s = ChapterScaling::of(ac);
    (
        longitudinal_modes(&project_longitudinal(lin, &s).unwrap()),
        lateral_modes(&project_lateral(lin, &s).unwrap()),
    )
}

fn modes(ac: &DerivativeAircraft) -> (Vec<Mode>, Vec<Mode>) {
    let lin =
        linearize_aircraft(&ac.rigid_aircraft(), &ac.reference.x0(), &SVector::zeros()).unwrap();
    modes_of(ac, &lin)
}

/// The modes of the aircraft with `p` changed by `h` (for a CG shift, of
/// [`CgShifted`]).
fn modes_perturbed(ac: &DerivativeAircraft, p: Parameter, h: f64) -> (Vec<Mode>, Vec<Mode>) {
    let (a, shift) = perturbed(ac, p, h);
    if shift == Vector3::zeros() {
        modes(&a)
    } else {
        modes_of(&a, &linearize_cg_shifted(&a, &shift).unwrap())
    }
}

#[test]
fn parametric_residual_with_zero_seed_is_the_residual() {
    let ac = common::navion_like();
    let sys = ac.rigid_aircraft();
    let x0 = ac.reference.x0() + SVector::<f64, 9>::from_fn(|i, _| 0.01 * (i as f64 + 1.0));
    let xd = SVector::<f64, 9>::from_fn(|i, _| 0.02 * (i as f64 - 3.0));
    let u = SVector::<f64, 4>::new(0.1, -0.02, 0.03, 0.01);
    for p in Parameter::all() {
        let a = parametric_residual(&ac, p, 0.0, &xd, &x0, &u);
        let b = residual(&sys, &xd, &x0, &u);
        assert!((a - b).abs().max() <= 1e-9 * b.abs().max(), "{}", p.name());
    }
}

/// dM/dp and dK/dp from hyper-duals against central differences of the
/// dual-number Jacobians.
#[test]
fn second_derivatives_match_finite_differences_of_the_jacobians() {
    let ac = common::navion_like();
    for p in [
        Parameter::Mass,
        Parameter::Jxz,
        Parameter::Derivative(2, 8),
        Parameter::Derivative(4, 4),
        Parameter::CgX,
        Parameter::CgY,
        Parameter::CgZ,
    ] {
        let (dm, dk) = mass_stiffness_derivatives(&ac, p).unwrap();
        let h = 1e-6 * p.value(&ac).abs().max(1.0);
        let jac = |(a, shift): (DerivativeAircraft, Vector3<f64>)| {
            let x0 = a.reference.x0();
            jacobians(
                &CgShifted {
                    aircraft: &a,
                    shift,
                },
                &reference_xdot(&x0).unwrap(),
                &x0,
                &SVector::zeros(),
            )
        };
        let (mp, kp, _) = jac(perturbed(&ac, p, h));
        let (mm, km, _) = jac(perturbed(&ac, p, -h));
        let fdm = (mp - mm) / (2.0 * h);
        let fdk = (kp - km) / (2.0 * h);
        assert!(
            (fdm - dm).abs().max() <= 1e-6 * dm.abs().max().max(1e-3),
            "{} M",
            p.name()
        );
        assert!(
            (fdk - dk).abs().max() <= 1e-6 * dk.abs().max().max(1e-3),
            "{} K {fdk} {dk}",
            p.name()
        );
    }
}

fn check_against_fd(ac: &DerivativeAircraft) -> Result<(), TestCaseError> {
    let (lon, lat) = mode_sensitivities(ac).unwrap();
    for (k, p) in Parameter::all().into_iter().enumerate() {
        let h = 1e-5 * p.value(ac).abs().max(1.0);
        let (lp, tp) = modes_perturbed(ac, p, h);
        let (lm, tm) = modes_perturbed(ac, p, -h);
        for (sens, plus, minus) in [(&lon, &lp, &lm), (&lat, &tp, &tm)] {
            for ms in sens.iter() {
                let name = &ms.mode.name;
                // the perturbed mode of the same name nearest the unperturbed
                // eigenvalue (two aperiodic roots share a name)
                let e0 = ms.mode.eigenvalue;
                let near = |v: &'_ [Mode]| -> Option<Mode> {
                    v.iter()
                        .filter(|m| &m.name == name)
                        .min_by(|x, y| {
                            let dx = (x.eigenvalue.0 - e0.0).hypot(x.eigenvalue.1 - e0.1);
                            let dy = (y.eigenvalue.0 - e0.0).hypot(y.eigenvalue.1 - e0.1);
                            dx.total_cmp(&dy)
                        })
                        .cloned()
                };
                let (Some(a), Some(b)) = (near(plus), near(minus)) else {
                    continue;
                };
                let fd = (
                    (a.eigenvalue.0 - b.eigenvalue.0) / (2.0 * h),
                    (a.eigenvalue.1 - b.eigenvalue.1) / (2.0 * h),
                );
                let s = &ms.sensitivities[k];
                let scale = ms.mode.eigenvalue.0.hypot(ms.mode.eigenvalue.1).max(1e-3)
                    / p.value(ac).abs().max(1.0);
                let err = (fd.0 - s.d_eigenvalue.0).hypot(fd.1 - s.d_eigenvalue.1);
                prop_assert!(
                    err <= 1e-4 * scale.max(fd.0.hypot(fd.1)),
                    "{name} / {}: dual {:?} fd {:?}",
                    p.name(),
                    s.d_eigenvalue,
                    fd
                );
                let fd_wn = (a.wn - b.wn) / (2.0 * h);
                prop_assert!(
                    (fd_wn - s.d_wn).abs() <= 1e-4 * scale.max(fd_wn.abs()),
                    "{name} / {} wn",
                    p.name()
                );
            }
        }
    }
    Ok(())
}

#[test]
fn navion_like_sensitivities_match_finite_differences() {
    check_against_fd(&common::navion_like()).unwrap();
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]
    /// Random aircraft: fewer cases, each checks 86 parameters x 9 modes by
    /// finite differences (about 1,500 re-linearizations).
    #[test]
    fn random_sensitivities_match_finite_differences(
        ac in aircraft_with(symmetric_reference(), derivative_table(true, true))
    ) {
        // only well-separated, simple eigenvalues have smooth sensitivities
        let (lon, lat) = modes(&ac);
        let all: Vec<(f64, f64)> = lon.iter().chain(lat.iter()).map(|m| m.eigenvalue).collect();
        let mut min_gap = f64::INFINITY;
        for i in 0..all.len() { for j in 0..i { min_gap = min_gap.min((all[i].0 - all[j].0).hypot(all[i].1 - all[j].1)); } }
        let scale = all.iter().map(|e| e.0.hypot(e.1)).fold(0.0, f64::max);
        prop_assume!(min_gap > 1e-2 * scale);
        check_against_fd(&ac)?;
    }
}
