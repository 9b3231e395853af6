//! The 12-state model (position states, density following altitude).

use flightlin::analysis::chapter::{project_lateral, project_longitudinal, ChapterScaling};
use flightlin::analysis::eigen::eigenvalues;
use flightlin::analysis::linearize::linearize_aircraft;
use flightlin::analysis::modes::{
    eigen_residual, lateral_modes, longitudinal_modes, twelve_state_modes, TwelveStateModes,
};
use flightlin::analysis::position::{linearize12, state12, DOWN};
use flightlin::analysis::trim::{trim, FlightCondition, TrimOptions};
use flightlin::io::aircraft_file::buildup::load;
use flightlin::model::equations::residual;
use nalgebra::{Complex, SVector};

fn trainer() -> flightlin::aero::buildup::NonlinearAircraft<flightlin::aero::buildup::BuildUp> {
    load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/aircraft/trainer.toml"
    ))
    .unwrap()
}

#[test]
fn nine_state_blocks_are_unchanged_and_down_column_is_the_density_gradient() {
    let ac = trainer();
    let h = 1000.0;
    let t = trim(
        &ac,
        &FlightCondition::level(60.0, h),
        &TrimOptions::default(),
    )
    .unwrap();
    let l9 = t.linearize(&ac).unwrap();
    let l12 = linearize12(&ac, &state12(&t.state, 0.0, 0.0, h), &t.controls).unwrap();
    let m9 = l12.m.fixed_view::<9, 9>(0, 0).into_owned();
    let k9 = l12.k.fixed_view::<9, 9>(0, 0).into_owned();
    let u9 = l12.u.fixed_view::<9, 4>(0, 0).into_owned();
    assert!((m9 - l9.m).abs().max() <= 1e-14 * l9.m.abs().max());
    assert!((k9 - l9.k).abs().max() <= 1e-14 * l9.k.abs().max());
    assert!((u9 - l9.u).abs().max() <= 1e-14 * l9.u.abs().max());
    // d F / d down = -dF/dh through the density: central differences of the
    // 9-state residual at the ISA densities of h +- 1 m
    let rho = |h: f64| flightlin::model::atmosphere::density_checked(h).unwrap();
    let f = |hh: f64| residual(&ac.at_density(rho(hh)), &t.xdot, &t.state, &t.controls);
    let fd = -(f(h + 1.0) - f(h - 1.0)) / 2.0;
    for i in 0..9 {
        let got = l12.k[(i, DOWN)];
        assert!(
            (got - fd[i]).abs() <= 1e-6 * fd.abs().max(),
            "row {i}: {got} vs {}",
            fd[i]
        );
    }
    // navigation rows: d(down')/dW = -cos(theta) cos(phi) ... (R^T v)_down =
    // -sin(theta) U + cos(theta) sin(phi) V + cos(theta) cos(phi) W
    let th = t.state[7];
    assert!((l12.k[(DOWN, 2)] + th.cos()).abs() < 1e-14);
    assert!((l12.k[(DOWN, 0)] - th.sin()).abs() < 1e-14);
}

#[test]
fn height_mode_appears_in_the_twelve_state_model() {
    let ac = trainer();
    let t = trim(
        &ac,
        &FlightCondition::level(60.0, 1000.0),
        &TrimOptions::default(),
    )
    .unwrap();
    let e9 = eigenvalues(&t.linearize(&ac).unwrap().a);
    let e12 = eigenvalues(
        &linearize12(&ac, &state12(&t.state, 0.0, 0.0, 1000.0), &t.controls)
            .unwrap()
            .a,
    );
    let zeros = |e: &[(f64, f64)]| e.iter().filter(|x| x.0.hypot(x.1) < 1e-12).count();
    // heading; + north and east in the 12-state model
    assert_eq!(zeros(&e9), 1);
    assert_eq!(zeros(&e12), 3);
    // one more non-zero real root: the height mode (slow, from the density
    // gradient acting on lift and thrust)
    let reals = |e: &[(f64, f64)]| {
        e.iter()
            .filter(|x| x.1 == 0.0 && x.0.abs() >= 1e-12)
            .count()
    };
    assert_eq!(reals(&e12), reals(&e9) + 1, "{e9:?}\n{e12:?}");
    let _ = SVector::<f64, 1>::zeros();
}

/// The trainer's W2 trim (60 m/s, 1000 m, level) and its 12-state model.
fn w2() -> (
    flightlin::aero::buildup::NonlinearAircraft<flightlin::aero::buildup::BuildUp>,
    flightlin::analysis::trim::TrimResult,
    SVector<f64, 12>,
    flightlin::analysis::linearize::Linearization<12, 4>,
) {
    let ac = trainer();
    let t = trim(
        &ac,
        &FlightCondition::level(60.0, 1000.0),
        &TrimOptions::default(),
    )
    .unwrap();
    let x0 = state12(&t.state, 0.0, 0.0, 1000.0);
    let l = linearize12(&ac, &x0, &t.controls).unwrap();
    (ac, t, x0, l)
}

fn names(m: &TwelveStateModes) -> Vec<String> {
    let mut v: Vec<String> = m.all().iter().map(|m| m.name.clone()).collect();
    v.sort();
    v
}

const ALL_NAMES: [&str; 9] = [
    "dutch roll",
    "east position",
    "heading",
    "height",
    "north position",
    "phugoid",
    "roll",
    "short period",
    "spiral",
];

/// The height mode by a second, quasi-static method: at the W2 controls
/// held fixed, the aircraft is in equilibrium at every altitude `h` with its
/// own speed and flight-path angle `gamma(h)` (a general trim: airspeed,
/// alpha and theta free, the X, Z, M rows zero); the altitude then follows
/// `h' = V sin(gamma(h))`, so `lambda_h ~ V cos(gamma0) dgamma/dh`: the
/// nonlinear trims, no linearization. It skips the phugoid's response to
/// the slow climb, an error of about 2 % here (measured: -5.846e-4 against
/// -5.745e-4 1/s).
fn quasi_static_height_root(
    ac: &flightlin::aero::buildup::NonlinearAircraft<flightlin::aero::buildup::BuildUp>,
    t: &flightlin::analysis::trim::TrimResult,
    h: f64,
) -> f64 {
    use flightlin::analysis::trim::{trim_general, Constraint, GeneralTrim, TrimVariable};
    let gamma_at = |hh: f64| {
        let spec = GeneralTrim {
            altitude: hh,
            gamma: 0.0,
            point: t.point,
            free: [
                TrimVariable::Airspeed,
                TrimVariable::Alpha,
                TrimVariable::Theta,
            ],
            constraints: [
                Constraint::Dynamics(0),
                Constraint::Dynamics(2),
                Constraint::Dynamics(4),
            ],
        };
        let r = trim_general(ac, &spec, &TrimOptions::default()).unwrap();
        (r.point.theta - r.point.alpha, r.point.airspeed)
    };
    let dh = 5.0;
    let (gp, _) = gamma_at(h + dh);
    let (gm, _) = gamma_at(h - dh);
    let (g0, v0) = gamma_at(h);
    v0 * g0.cos() * (gp - gm) / (2.0 * dh)
}

#[test]
fn twelve_state_modes_of_the_trainer_at_w2() {
    let (ac, t, x0, l) = w2();
    let m = twelve_state_modes(&l, &x0, ac.g);
    assert_eq!(names(&m), ALL_NAMES);
    let find = |n: &str| *m.all().iter().find(|x| x.name == n).unwrap();
    // height: the slow real root, against the quasi-static estimate
    let h = find("height");
    let qs = quasi_static_height_root(&ac, &t, 1000.0);
    assert_eq!(h.eigenvalue.1, 0.0);
    assert!(
        (h.eigenvalue.0 - qs).abs() <= 0.03 * qs.abs(),
        "height {:e} vs quasi-static {qs:e}",
        h.eigenvalue.0
    );
    // the linear model agrees with the trims exactly where they overlap: the
    // Schur complement of the fast (U, W, q, theta) block, the quasi-static
    // root of the linear model, is the quasi-static estimate
    let fast = [0usize, 2, 4, 7];
    let aff = nalgebra::Matrix4::from_fn(|i, j| l.a[(fast[i], fast[j])]);
    let afh = nalgebra::Vector4::from_fn(|i, _| l.a[(fast[i], DOWN)]);
    let ahf = nalgebra::RowVector4::from_fn(|_, j| l.a[(DOWN, fast[j])]);
    let schur = |lam: f64| {
        let shifted = aff - nalgebra::Matrix4::identity() * lam;
        l.a[(DOWN, DOWN)] - (ahf * shifted.try_inverse().unwrap() * afh)[0]
    };
    assert!(
        (schur(0.0) - qs).abs() <= 1e-6 * qs.abs(),
        "{} {qs}",
        schur(0.0)
    );
    // and the exact root solves lambda = a_hh - a_hf (A_ff - lambda)^-1 a_fh
    // (the down row and column are longitudinal at this level trim), found
    // by fixed-point iteration from the quasi-static value: a second method
    // for the eigenvalue, without the eigenvalue solver
    let mut lam = qs;
    for _ in 0..50 {
        lam = schur(lam);
    }
    assert!(
        (lam - h.eigenvalue.0).abs() <= 1e-9 * lam.abs(),
        "{lam:e} vs {:e}",
        h.eigenvalue.0
    );
    assert!(h.eigenvalue.0 < 0.0 && h.eigenvalue.0 > -1e-3);
    assert_eq!(h.normalized_on, "down");
    let shape = |md: &flightlin::analysis::modes::Mode, s: &str| {
        md.shape.iter().find(|x| x.0 == s).map(|x| x.1).unwrap()
    };
    // per metre of altitude: millimetres per second of speed, micro-radians
    // of pitch: the altitude carries the mode
    assert!(shape(h, "U") < 1e-2 && shape(h, "theta") < 1e-4);
    assert!(h.t_half.unwrap() > 1000.0);
    // the neutral modes: exact zeros, unit shapes on their state
    for (n, s) in [
        ("heading", "psi"),
        ("north position", "north"),
        ("east position", "east"),
    ] {
        let md = find(n);
        assert_eq!(md.eigenvalue, (0.0, 0.0));
        assert_eq!(md.normalized_on, s);
        for (state, mag, _) in &md.shape {
            assert_eq!(*mag, if *state == s { 1.0 } else { 0.0 }, "{n} {state}");
        }
    }
    // every other mode's 12-state shape is an eigenvector of A
    for md in m.all() {
        if md.wn == 0.0 {
            continue;
        }
        let v: Vec<Complex<f64>> = md
            .shape
            .iter()
            .map(|(_, a, p)| Complex::from_polar(*a, p.to_radians()))
            .collect();
        assert!(
            eigen_residual(&l.a, md.eigenvalue, &v) < 1e-9,
            "{}",
            md.name
        );
    }
    // the same modes as the 9-state chapter forms of the derivative aircraft
    // at the trim (lateral: the density gradient does not enter; longitudinal:
    // close, the gradient moves them a little)
    let dac = flightlin::analysis::extract::derivative_aircraft(&ac, &t).unwrap();
    let lin9 = linearize_aircraft(
        &dac.rigid_aircraft(),
        &dac.reference.x0(),
        &SVector::zeros(),
    )
    .unwrap();
    let sc = ChapterScaling::of(&dac);
    let lon9 = longitudinal_modes(&project_longitudinal(&lin9, &sc).unwrap());
    let lat9 = lateral_modes(&project_lateral(&lin9, &sc).unwrap());
    for (nine, tol) in [(&lat9, 1e-9), (&lon9, 2e-2)] {
        for a in nine.iter() {
            let b = find(&a.name);
            let d = (a.eigenvalue.0 - b.eigenvalue.0).hypot(a.eigenvalue.1 - b.eigenvalue.1);
            assert!(
                d <= tol * a.wn.max(1e-3),
                "{}: {:?} vs {:?}",
                a.name,
                a.eigenvalue,
                b.eigenvalue
            );
        }
    }
    // groups
    let group = |g: &[flightlin::analysis::modes::Mode]| {
        g.iter().map(|m| m.name.clone()).collect::<Vec<_>>()
    };
    assert_eq!(
        group(&m.longitudinal),
        ["short period", "phugoid", "height"]
    );
    assert_eq!(
        group(&m.lateral),
        ["heading", "dutch roll", "roll", "spiral"]
    );
    assert_eq!(group(&m.position), ["north position", "east position"]);
}

/// Over the W4 envelope (35..90 m/s, 0..4000 m) every point that trims has
/// the nine modes, once each, and the height is the slowest non-zero root
/// of the longitudinal motion.
#[test]
fn twelve_state_modes_hold_over_the_envelope() {
    let ac = trainer();
    let mut points = 0;
    for v in [35.0, 45.0, 55.0, 65.0, 75.0, 90.0] {
        for h in [0.0, 2000.0, 4000.0] {
            let Ok(t) = trim(&ac, &FlightCondition::level(v, h), &TrimOptions::default()) else {
                continue;
            };
            let x0 = state12(&t.state, 0.0, 0.0, h);
            let l = linearize12(&ac, &x0, &t.controls).unwrap();
            let m = twelve_state_modes(&l, &x0, ac.g);
            let n = names(&m);
            assert_eq!(n.len(), 9, "{v} m/s {h} m: {n:?}");
            for want in [
                "height",
                "heading",
                "north position",
                "east position",
                "dutch roll",
            ] {
                assert!(n.iter().any(|x| x == want), "{v} m/s {h} m: {n:?}");
            }
            let height = m.longitudinal.iter().find(|x| x.name == "height").unwrap();
            for other in m.longitudinal.iter().filter(|x| x.name != "height") {
                assert!(other.wn > height.wn, "{v} {h}: {other:?}");
            }
            points += 1;
        }
    }
    assert!(points >= 12, "{points} points trimmed");
}

/// A coordinated turn (W3, 0.1 rad/s) couples the motions; the neutral and
/// height modes are still found and every eigenvalue is named once.
#[test]
fn twelve_state_modes_in_a_turn() {
    let ac = trainer();
    let t = trim(
        &ac,
        &FlightCondition::turn_rate(60.0, 1000.0, 0.1),
        &TrimOptions::default(),
    )
    .unwrap();
    let x0 = state12(&t.state, 0.0, 0.0, 1000.0);
    let l = linearize12(&ac, &x0, &t.controls).unwrap();
    let m = twelve_state_modes(&l, &x0, ac.g);
    let count: usize = m
        .all()
        .iter()
        .map(|x| if x.eigenvalue.1 > 0.0 { 2 } else { 1 })
        .sum();
    assert_eq!(count, 12);
    assert_eq!(names(&m), ALL_NAMES);
    // the turn couples: the height mode now carries speed, bank and heading
    // as well, yet it is still the altitude's (and slower than the spiral)
    let h = m.longitudinal.iter().find(|x| x.name == "height").unwrap();
    let s = m.lateral.iter().find(|x| x.name == "spiral").unwrap();
    assert!(h.wn < s.wn);
}
