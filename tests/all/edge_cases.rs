//! Numerical edge cases of the linearization (issue 'Hardening', item 2):
//! a nearly singular `M`, pitch attitudes at and near 90 degrees. Each is
//! either reported with the number that shows it or computed finite, never
//! passed on as NaN in a matrix.
//!
//! Expected values come from hand derivations stated at each test, not from
//! the code under test.

use flightlin::aero::stability_derivatives::DerivativeAircraft;
use flightlin::analysis::linearize::{linearize_aircraft, mass_condition, ILL_CONDITIONED};
use flightlin::io::aircraft_file::default_aircraft;
use flightlin::io::report::linearize_report;
use flightlin::Error;
use nalgebra::SVector;

/// The value of `CZ_alphadot` that makes `M` singular, by hand: with
/// `alphadot = W' c / (2 Vref^2)` (2.82) the Z row of `M` along `W'` is
/// `m - qbar S c CZ_alphadot / (2 Vref^2)` (the chapter's `m1 - c1
/// CZ_alphadot`, (2.104a), times `qbar S`), and with the Navion's zero
/// `udot` derivatives it is the only entry of the `W'` pivot.
fn singular_cz_alphadot(ac: &DerivativeAircraft) -> f64 {
    let r = &ac.reference;
    let qbar_s = 0.5 * r.rho * r.speed * r.speed * ac.geometry.s;
    2.0 * ac.mass.m * r.speed * r.speed / (qbar_s * ac.geometry.c)
}

fn with_pivot(eps: f64) -> DerivativeAircraft {
    let mut ac = default_aircraft().unwrap();
    let cz = singular_cz_alphadot(&ac) * (1.0 - eps);
    ac.derivatives.set("CZ_alphadot", cz).unwrap();
    ac
}

#[test]
fn ordinary_aircraft_has_a_mass_condition_near_one() {
    let ac = default_aircraft().unwrap();
    let lin = linearize_aircraft(
        &ac.rigid_aircraft(),
        &ac.reference.x0(),
        &SVector::<f64, 4>::zeros(),
    )
    .unwrap();
    let c = mass_condition(&lin.m, ac.mass.m);
    // M = diag(m I, J, S) + small alpha-dot terms: R^-1 M is I plus a few
    // percent, so its condition number is between 1 and 2.
    assert!((1.0..2.0).contains(&c), "{c}");
    let text = linearize_report(&ac).unwrap().to_text();
    assert!(!text.contains("nearly singular"));
}

#[test]
fn a_nearly_cancelled_alpha_dot_pivot_is_measured_and_warned_about() {
    for eps in [1e-3, 1e-6, 1e-9, 1e-11] {
        let ac = with_pivot(eps);
        let lin = linearize_aircraft(
            &ac.rigid_aircraft(),
            &ac.reference.x0(),
            &SVector::<f64, 4>::zeros(),
        )
        .unwrap();
        // the W' pivot of R^-1 M is eps (hand value above), so the 1-norm
        // condition number is of order 1/eps
        let c = mass_condition(&lin.m, ac.mass.m);
        assert!(c > 0.3 / eps && c < 30.0 / eps, "eps {eps}: {c}");
        assert!(lin.a.iter().all(|x| x.is_finite()), "eps {eps}");
        // the W' equation is eps times its usual size: the A row of W grows
        // like 1/eps (a fast, stiff mode), finite
        let text = linearize_report(&ac).unwrap().to_text();
        assert_eq!(
            text.contains("nearly singular"),
            c > ILL_CONDITIONED,
            "eps {eps}: {text}"
        );
        if c > ILL_CONDITIONED {
            assert!(text.contains(&flightlin::text::human(c)), "{text}");
        }
    }
}

#[test]
fn an_exactly_cancelled_alpha_dot_pivot_is_a_typed_error() {
    let ac = with_pivot(0.0);
    match linearize_report(&ac) {
        Err(Error::SingularMass { condition, cond }) => {
            assert!(condition.contains("alpha-dot"), "{condition}");
            assert!(cond.is_nan() || cond > 1e14, "{cond}");
        }
        other => panic!("expected SingularMass, got {other:?}"),
    }
}

#[test]
fn pitch_at_ninety_degrees_is_the_euler_singularity_and_near_it_is_finite() {
    for (theta, singular) in [
        (std::f64::consts::FRAC_PI_2, true),
        (std::f64::consts::FRAC_PI_2 - 1e-10, true),
        (-std::f64::consts::FRAC_PI_2, true),
        (89.9f64.to_radians(), false),
        (-89.0f64.to_radians(), false),
    ] {
        let mut ac = default_aircraft().unwrap();
        ac.reference.theta = theta;
        ac.reference.alpha = 0.0;
        let r = linearize_report(&ac);
        if singular {
            match r {
                Err(Error::EulerSingularity { cos_theta, .. }) => {
                    assert!(cos_theta < 1e-8, "{cos_theta}")
                }
                other => panic!("theta {theta}: expected EulerSingularity, got {other:?}"),
            }
        } else {
            let rep = r.unwrap_or_else(|e| panic!("theta {theta}: {e}"));
            let text = rep.to_text();
            assert!(!text.contains("NaN") && !text.contains("inf"), "{text}");
        }
    }
}

#[test]
fn a_non_finite_state_matrix_gives_nan_eigenvalues_without_looping() {
    use flightlin::analysis::eigen::eigenvalues;
    use flightlin::analysis::sweep::eigenvalues4;
    let mut a = nalgebra::SMatrix::<f64, 5, 5>::identity();
    a[(1, 2)] = f64::NAN;
    let ev = eigenvalues(&a);
    assert_eq!(ev.len(), 5);
    assert!(ev.iter().all(|(re, im)| re.is_nan() && im.is_nan()));
    let mut b = nalgebra::Matrix4::<f64>::identity();
    b[(0, 3)] = f64::INFINITY;
    assert!(eigenvalues4(&b).iter().all(|(re, _)| re.is_nan()));
}

#[test]
fn enormous_derivatives_are_refused_by_name_not_looped_on() {
    // a library caller can bypass the file loader's plausibility limits;
    // the arithmetic then overflows, and the linearization must say so
    for (name, value) in [("Cm_q", -1e308), ("CX_u", 1e308), ("Cn_r", -1e300)] {
        let mut ac = default_aircraft().unwrap();
        ac.derivatives.set(name, value).unwrap();
        match linearize_report(&ac) {
            Err(Error::OutOfRange { field, .. }) => {
                assert!(
                    field.starts_with('A') || field.starts_with('B') || field.starts_with('K'),
                    "{name}: {field}"
                )
            }
            Err(Error::SingularMass { .. } | Error::InvalidParameter { .. }) => {}
            Ok(r) => {
                // if it is computed at all, nothing in it may be NaN
                let t = r.to_text();
                assert!(!t.contains("NaN"), "{name}: {t}");
            }
            Err(e) => panic!("{name}: unexpected error {e}"),
        }
    }
}

#[test]
fn a_trim_at_or_near_zero_airspeed_names_the_airspeed() {
    use flightlin::analysis::trim::{trim, FlightCondition, TrimOptions};
    let ac = flightlin::io::aircraft_file::buildup::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/aircraft/trainer.toml"
    ))
    .unwrap();
    for v in [1e-300, 1e-6, 5e-4] {
        match trim(
            &ac,
            &FlightCondition::level(v, 1000.0),
            &TrimOptions::default(),
        ) {
            Err(Error::OutOfRange { field, value, .. }) => {
                assert!(field.contains("airspeed"), "{v}: {field}");
                assert_eq!(value, v);
            }
            other => panic!("{v}: expected OutOfRange naming the airspeed, got {other:?}"),
        }
    }
}
