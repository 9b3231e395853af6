//! Transfer functions: a 2x2 system done by hand, random systems against
//! a second method (`c (sI - A)^-1 b + d` by a complex solve, and the
//! determinant identity), and the structure of the aircraft's `q/de`,
//! `theta/de`, `phi/da`, `psi/dr`.

use crate::common;

use common::{aircraft_with, derivative_table, symmetric_reference, CASES};
use flightlin::aero::stability_derivatives::DerivativeAircraft;
use flightlin::analysis::chapter::{project_lateral, project_longitudinal, ChapterScaling};
use flightlin::analysis::eigen::eigenvalues;
use flightlin::analysis::linearize::linearize_aircraft;
use flightlin::analysis::outputs::{derivative_aircraft_model, Output, StateSpace};
use flightlin::analysis::transfer::*;
use flightlin::io::aircraft_file::default_aircraft;
use nalgebra::{Complex, DMatrix, DVector, SVector};
use proptest::prelude::*;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs()).max(1e-300)
}

fn assert_poly(got: &[f64], want: &[f64], tol: f64) {
    assert_eq!(got.len(), want.len(), "{got:?} vs {want:?}");
    let scale = want.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for (g, w) in got.iter().zip(want) {
        assert!((g - w).abs() <= tol * scale, "{got:?} vs {want:?}");
    }
}

fn sys2(c: [f64; 2], b: [f64; 2]) -> (DMatrix<f64>, DVector<f64>, DVector<f64>) {
    (
        DMatrix::from_row_slice(2, 2, &[-1.0, 2.0, -3.0, -4.0]),
        DVector::from_row_slice(&b),
        DVector::from_row_slice(&c),
    )
}

/// `A = [[-1, 2], [-3, -4]]`, `b = (1, 0.5)`, `c = (2, -1)`. By hand,
/// `adj(sI - A) = [[s + 4, 2], [-3, s + 1]]`, so
/// `c adj b = (c1 b1 + c2 b2) s + c1 (a12 b2 - a22 b1) + c2 (a21 b1 - a11 b2)
/// = 1.5 s + 12.5`, `det(sI - A) = s^2 + 5 s + 10`: one zero at `-25/3`,
/// poles `-2.5 +- j sqrt(15)/2`, `G(0) = 12.5/10 = 1.25 = -c A^-1 b`.
#[test]
fn hand_derived_2x2() {
    let (a, b, c) = sys2([2.0, -1.0], [1.0, 0.5]);
    let g = siso(&a, &b, &c, 0.0).unwrap();
    assert_poly(&g.den, &[1.0, 5.0, 10.0], 1e-15);
    assert_poly(&g.num, &[1.5, 12.5], 1e-14);
    assert_eq!(g.relative_degree, Some(1));
    assert!(close(g.gain, 1.5, 1e-15));
    assert_eq!(g.zeros.len(), 1);
    assert!(close(g.zeros[0].0, -25.0 / 3.0, 1e-14) && g.zeros[0].1 == 0.0);
    let w = 15f64.sqrt() / 2.0;
    assert!(close(g.poles[0].0, -2.5, 1e-14) && close(g.poles[0].1, -w, 1e-14));
    assert!(close(g.poles[1].0, -2.5, 1e-14) && close(g.poles[1].1, w, 1e-14));
    assert!(close(g.static_gain.value().unwrap(), 1.25, 1e-14));

    // with d = 2: num = 2 (s^2 + 5 s + 10) + 1.5 s + 12.5
    let g = siso(&a, &b, &c, 2.0).unwrap();
    assert_poly(&g.num, &[2.0, 11.5, 32.5], 1e-14);
    assert_eq!(g.relative_degree, Some(0));
    assert!(close(g.static_gain.value().unwrap(), 3.25, 1e-14));

    // relative degree 2: c = (0, 1), b = (1, 0): c b = 0, c A b = a21 = -3,
    // G = -3 / (s^2 + 5 s + 10), G(0) = -0.3
    let (a, b, c) = sys2([0.0, 1.0], [1.0, 0.0]);
    let g = siso(&a, &b, &c, 0.0).unwrap();
    assert_poly(&g.num, &[-3.0], 1e-15);
    assert_eq!(g.relative_degree, Some(2));
    assert!(g.zeros.is_empty());
    assert!(close(g.static_gain.value().unwrap(), -0.3, 1e-14));

    // no path: G = 0
    let (a, b, c) = sys2([0.0, 0.0], [1.0, 0.0]);
    let g = siso(&a, &b, &c, 0.0).unwrap();
    assert_eq!(g.num, vec![0.0]);
    assert_eq!(g.relative_degree, None);
    assert_eq!(g.static_gain, StaticGain::Finite(0.0));
}

#[test]
fn polynomial_utilities() {
    // (s - 1)(s + 2)(s^2 + 2 s + 5) = s^4 + 3 s^3 + 5 s^2 + s - 10
    let p = [1.0, 3.0, 5.0, 1.0, -10.0];
    let r = polynomial_roots(&p).unwrap();
    let want = [(-2.0, 0.0), (-1.0, -2.0), (-1.0, 2.0), (1.0, 0.0)];
    for (g, w) in r.iter().zip(want) {
        assert!(
            (g.0 - w.0).abs() < 1e-12 && (g.1 - w.1).abs() < 1e-12,
            "{r:?}"
        );
    }
    assert_poly(&poly_from_roots(1.0, &r), &p, 1e-13);
    assert_eq!(polynomial_roots(&[0.0, 0.0, 2.0]).unwrap(), vec![]);
    assert_eq!(trim_leading(&[1e-20, 0.0, 1.0, 2.0], 1e-14), vec![1.0, 2.0]);
    assert_eq!(trim_leading(&[0.0, 0.0], 1e-14), vec![0.0]);
    let v = polyval(&p, Complex::new(1.0, 0.0));
    assert_eq!(v, Complex::new(0.0, 0.0));
    assert_eq!(
        format_poly(&[1.0, -2.5, 0.0, 3.0], None),
        "s^3 - 2.5 s^2 + 3.0"
    );
    assert_eq!(format_poly(&[-1.0, 0.126], Some(2)), "-s + 0.13");
    assert!(polynomial_roots(&[1.0, f64::NAN]).is_err());
}

fn det(m: DMatrix<Complex<f64>>) -> Complex<f64> {
    m.determinant()
}

fn si_minus(a: &DMatrix<f64>, s: Complex<f64>) -> DMatrix<Complex<f64>> {
    let n = a.nrows();
    DMatrix::from_fn(n, n, |i, j| {
        (if i == j { s } else { Complex::new(0.0, 0.0) }) - Complex::new(a[(i, j)], 0.0)
    })
}

fn random_system() -> impl Strategy<Value = (DMatrix<f64>, DVector<f64>, DVector<f64>, f64)> {
    (1usize..=8).prop_flat_map(|n| {
        (
            proptest::collection::vec(-2.0f64..2.0, n * n),
            proptest::collection::vec(-1.0f64..1.0, n),
            proptest::collection::vec(-1.0f64..1.0, n),
            prop_oneof![Just(0.0), -1.0f64..1.0],
        )
            .prop_map(move |(a, b, c, d)| {
                (
                    DMatrix::from_row_slice(n, n, &a),
                    DVector::from_vec(b),
                    DVector::from_vec(c),
                    d,
                )
            })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(CASES))]

    /// `num(s)/den(s)` equals `c (sI - A)^-1 b + d` by a complex LU solve,
    /// `den(s) = det(sI - A)` and `num(s) = det(sI - A + b c) - det(sI - A)
    /// + d det(sI - A)`, at random complex frequencies; `G(0)` equals
    /// `num(0)/den(0)`.
    #[test]
    fn polynomials_match_a_second_method(
        (a, b, c, d) in random_system(),
        ws in proptest::collection::vec((0.05f64..20.0, -1.0f64..1.0), 4)
    ) {
        let g = siso(&a, &b, &c, d).unwrap();
        prop_assert_eq!(g.den.len(), a.nrows() + 1);
        for (w, sigma) in ws {
            let s = Complex::new(sigma, w);
            let direct = match frequency_response(&a, &b, &c, d, s) {
                Some(v) => v,
                None => continue,
            };
            let dsa = det(si_minus(&a, s));
            let dbc = det(si_minus(&(&a - &b * c.transpose()), s));
            let num_det = dbc - dsa + dsa * d;
            let (np, dp) = (polyval(&g.num, s), polyval(&g.den, s));
            let scale = dsa.norm() + dbc.norm();
            prop_assert!((dp - dsa).norm() <= 1e-10 * scale, "den {} vs {}", dp, dsa);
            prop_assert!((np - num_det).norm() <= 1e-9 * scale * (1.0 + d.abs()), "num {} vs {}", np, num_det);
            let gp = np / dp;
            // where |G| is not the small difference of large terms
            let cond = (scale * (1.0 + d.abs()) / dp.norm()).max(1.0);
            prop_assert!((gp - direct).norm() <= 1e-11 * cond * (1.0 + direct.norm()), "G {} vs {}", gp, direct);
        }
        if let StaticGain::Finite(k) = g.static_gain {
            let d0 = g.den[g.den.len() - 1];
            let n0 = g.num[g.num.len() - 1];
            if d0.abs() > 1e-6 {
                prop_assert!((k - n0 / d0).abs() <= 1e-8 * (1.0 + k.abs()), "{} vs {}", k, n0 / d0);
            }
        }
    }

    /// At symmetric references with chessboard derivatives the full 9-state
    /// `q/de` reduces structurally to the longitudinal one: the lateral
    /// states and the heading are cancelled, and numerator and denominator
    /// equal those of the chapter's longitudinal form (a transfer function
    /// does not depend on the scaling of the states).
    #[test]
    fn full_q_de_reduces_to_the_longitudinal_one(
        dac in aircraft_with(symmetric_reference(), derivative_table(true, true))
    ) {
        let full = derivative_aircraft_model(&dac, &Output::ALL).unwrap();
        let g = transfer_function(&full, "q", "de", Reduction::Structural).unwrap();
        prop_assert_eq!(&g.cancelled, &["V", "p", "r", "phi", "psi"]);
        let lon = lon_model(&dac);
        let gl = transfer_function(&lon, "q", "de", Reduction::Full).unwrap();
        prop_assert_eq!(g.siso.den.len(), 5);
        for (x, y) in [(&g.siso.den, &gl.siso.den), (&g.siso.num, &gl.siso.num)] {
            prop_assert_eq!(x.len(), y.len());
            let scale = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for (p, q) in x.iter().zip(y.iter()) {
                prop_assert!((p - q).abs() <= 1e-8 * scale, "{:?} vs {:?}", x, y);
            }
        }
        check_q_theta_structure(&lon);
    }
}

fn lon_model(dac: &DerivativeAircraft) -> StateSpace {
    let lin = linearize_aircraft(
        &dac.rigid_aircraft(),
        &dac.reference.x0(),
        &SVector::zeros(),
    )
    .unwrap();
    StateSpace::from_linearization(&project_longitudinal(&lin, &ChapterScaling::of(dac)).unwrap())
}

fn lat_model(dac: &DerivativeAircraft) -> StateSpace {
    let lin = linearize_aircraft(
        &dac.rigid_aircraft(),
        &dac.reference.x0(),
        &SVector::zeros(),
    )
    .unwrap();
    StateSpace::from_linearization(&project_lateral(&lin, &ChapterScaling::of(dac)).unwrap())
}

/// In the longitudinal form the kinematic row is `theta' = q` (at `phi0 =
/// 0`), and `B` has no `theta` row, so `q(s) = s theta(s)`:
/// `num_q(s) = s num_theta(s)` over the same denominator. Hence `q/de` has
/// a zero at `s = 0`, relative degree 1 with leading coefficient `b_q`, and
/// a zero static gain; `theta/de` has relative degree 2 with the same
/// leading coefficient (`c A b = b_q`).
fn check_q_theta_structure(lon: &StateSpace) {
    let q = transfer_function(lon, "q", "de", Reduction::Full)
        .unwrap()
        .siso;
    let th = transfer_function(lon, "theta", "de", Reduction::Full)
        .unwrap()
        .siso;
    let bq = lon.b[(2, 1)];
    assert_eq!(q.relative_degree, Some(1));
    assert_eq!(th.relative_degree, Some(2));
    assert!(
        close(q.gain, bq, 1e-14) && close(th.gain, bq, 1e-12),
        "{} {} {}",
        q.gain,
        th.gain,
        bq
    );
    assert_eq!(q.den, th.den);
    assert_eq!(q.num.len(), th.num.len() + 1);
    let scale = q.num.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (k, t) in th.num.iter().enumerate() {
        assert!(
            (q.num[k] - t).abs() <= 1e-9 * scale,
            "{:?} vs s {:?}",
            q.num,
            th.num
        );
    }
    assert!(
        q.num[q.num.len() - 1].abs() <= 1e-9 * scale,
        "constant term {:?}",
        q.num
    );
    let rho = q.poles.iter().fold(0.0f64, |m, p| m.max(p.0.hypot(p.1)));
    let z0 = q
        .zeros
        .iter()
        .fold(f64::INFINITY, |m, z| m.min(z.0.hypot(z.1)));
    assert!(z0 <= 1e-9 * rho.max(1.0), "a zero at s = 0: {:?}", q.zeros);
    let gq = q.static_gain.value().unwrap();
    let gt = th.static_gain.value().unwrap();
    assert!(
        gq.abs() <= 1e-12 * (1.0 + gt.abs()),
        "q/de static gain {gq}"
    );
}

#[test]
fn navion_longitudinal_and_lateral_structure() {
    let dac = default_aircraft().unwrap();
    let lon = lon_model(&dac);
    check_q_theta_structure(&lon);
    // poles of q/de are the longitudinal eigenvalues
    let lin = linearize_aircraft(
        &dac.rigid_aircraft(),
        &dac.reference.x0(),
        &SVector::zeros(),
    )
    .unwrap();
    let lonlin = project_longitudinal(&lin, &ChapterScaling::of(&dac)).unwrap();
    let ev = eigenvalues(&lonlin.a);
    let q = transfer_function(&lon, "q", "de", Reduction::Full).unwrap();
    for (p, e) in q.siso.poles.iter().zip(&ev) {
        assert!((p.0 - e.0).abs() < 1e-12 && (p.1 - e.1).abs() < 1e-12);
    }
    // lateral: psi integrates r, so psi/dr has no static gain; phi/da does
    // once the heading (unobservable in phi) is cancelled
    let lat = lat_model(&dac);
    let psi = transfer_function(&lat, "psi", "dr", Reduction::Structural).unwrap();
    assert_eq!(psi.siso.static_gain, StaticGain::Unbounded);
    assert!(psi.cancelled.is_empty());
    let phi = transfer_function(&lat, "phi", "da", Reduction::Structural).unwrap();
    assert_eq!(phi.cancelled, vec!["psi"]);
    assert_eq!(phi.siso.den.len(), 5, "roll, spiral, dutch roll");
    let phi_full = transfer_function(&lat, "phi", "da", Reduction::Full).unwrap();
    assert_eq!(phi_full.siso.den.len(), 6);
    let (g, gf) = (
        phi.siso.static_gain.value().unwrap(),
        phi_full.siso.static_gain.value().unwrap(),
    );
    assert!(close(g, gf, 1e-14));
    // the heading's pole at 0 cancels against a zero at 0 in the full one
    let s = Complex::new(0.3, 0.7);
    assert!((phi.eval(s) - phi_full.eval(s)).norm() < 1e-9 * phi.eval(s).norm());
    // text and JSON
    let text = format_tf(&q, None);
    assert!(text.starts_with("q/de = ("), "{text}");
    assert!(
        text.contains("[rad/s per rad]") && text.contains("static gain G(0)"),
        "{text}"
    );
    let short = format_tf(&q, Some(4));
    assert!(short.len() < text.len());
    let text = format_tf(&psi, Some(5));
    assert!(text.contains("unbounded"), "{text}");
    let text = format_tf(&phi, Some(5));
    assert!(text.contains("cancelled") && text.contains("psi"), "{text}");
    let j = psi.to_json();
    assert!(j["static_gain"].is_null());
    assert_eq!(j["den"].as_array().unwrap().len(), 6);
    assert_eq!(q.to_json()["output"], "q");
}

#[test]
fn nz_de_is_proper_and_names_are_checked() {
    let dac = default_aircraft().unwrap();
    let full = derivative_aircraft_model(&dac, &Output::ALL).unwrap();
    let nz = transfer_function(&full, "nz", "de", Reduction::Structural).unwrap();
    let i = full.output_index("nz").unwrap();
    let dnz = full.d[(i, 1)];
    assert!(dnz != 0.0, "the elevator moves nz directly through CZ_de");
    assert_eq!(nz.siso.relative_degree, Some(0));
    assert!(close(nz.siso.gain, dnz, 1e-15));
    // evaluation against the direct formula
    let b = DVector::from_fn(9, |k, _| full.b[(k, 1)]);
    let c = DVector::from_fn(9, |k, _| full.c[(i, k)]);
    let s = Complex::new(0.0, 1.3);
    let direct = frequency_response(&full.a, &b, &c, dnz, s).unwrap();
    assert!((nz.eval(s) - direct).norm() < 1e-9 * direct.norm());
    let same = aircraft_transfer_function(&dac, "nz", "de", Reduction::Structural).unwrap();
    assert_eq!(same, nz);
    assert!(aircraft_transfer_function(&dac, "nz", "rudder", Reduction::Full).is_err());
    assert!(transfer_function(&full, "qq", "de", Reduction::Full).is_err());
    assert!(transfer_function(&full, "q", "elevator", Reduction::Full).is_err());
}
