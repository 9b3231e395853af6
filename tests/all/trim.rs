//! Trim: the bench workloads W2 and W3, closed forms, kinematic identities
//! of turns and pull-ups, failures as typed errors, the trim Jacobian and
//! the trim tangent against finite differences.
//!
//! Run with `cargo test --release --test all trim::`.

use flightlin::aero::buildup::{BuildUp, ControlLimits, ModelChecks, NonlinearAircraft};
use flightlin::aero::stability_derivatives::Geometry;
use flightlin::analysis::linearize::reference_xdot;
use flightlin::analysis::trim::*;
use flightlin::io::aircraft_file::buildup::load;
use flightlin::model::aerodynamics::{Actions, AeroModel, AirData};
use flightlin::model::equations::StateVector;
use flightlin::model::rigid_body::MassProperties;
use flightlin::model::scalar::{lift, Scalar};
use flightlin::Error;
use nalgebra::{SVector, Vector3};
use proptest::prelude::*;

fn trainer() -> NonlinearAircraft<BuildUp> {
    load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/aircraft/trainer.toml"
    ))
    .expect("trainer.toml")
}

fn opts() -> TrimOptions {
    TrimOptions::default()
}

/// Every reported residual (scaled rows and constraints) below 1e-12.
fn assert_converged(r: &TrimResult) {
    for (name, unit, v) in r.residual.iter() {
        assert!(v.is_finite() && v.abs() < 1e-12, "{name} = {v:e} {unit}");
    }
    assert!(r.max_residual < 1e-12);
    assert!(r.state.iter().all(|x| x.is_finite()));
    assert!(r.controls.iter().all(|x| x.is_finite()));
}

// Expected values of the bench README ("Expected values (agreeing between
// three independent tools to 1e-13)", benches/README.md).
const W2_ALPHA: f64 = 1.532827555808268e-02;
const W2_DE: f64 = 2.736584991925854e-02;
const W2_DT: f64 = 4.710302326921375e-01;
#[allow(clippy::excessive_precision)] // the digits as printed in the README
const W3: [f64; 8] = [
    2.847769262239486e-02,  // alpha
    -1.593151248323710e-02, // beta
    5.490729089727449e-01,  // phi
    1.597825023620218e-02,  // theta
    5.028215924832752e-01,  // dT
    1.302702272742631e-02,  // de
    9.601454007558637e-03,  // da
    -3.521935901965053e-02, // dr
];

#[test]
fn w2_level_trim_matches_the_bench() {
    let ac = trainer();
    let r = trim(&ac, &FlightCondition::level(60.0, 1000.0), &opts()).unwrap();
    assert_converged(&r);
    let got = [r.alpha, r.point.theta, r.controls[1], r.controls[0]];
    let want = [W2_ALPHA, W2_ALPHA, W2_DE, W2_DT];
    for (g, w) in got.iter().zip(want) {
        assert!(
            (g - w).abs() < 1e-12,
            "got {g:e}, want {w:e}, diff {:e}",
            g - w
        );
    }
    assert_eq!(r.beta, 0.0);
    assert_eq!(r.point.phi, 0.0);
    assert_eq!(r.controls[2], 0.0);
    assert_eq!(r.controls[3], 0.0);
    assert!(r.steady);
    assert!(r.iterations <= 6, "{} iterations", r.iterations);
    assert_eq!(r.controls_at_limit(), Vec::<&str>::new());
    // reference quantities
    let q = r.reference;
    assert!((q.speed - 60.0).abs() < 1e-14);
    assert!((q.u0 - 60.0 * W2_ALPHA.cos()).abs() < 1e-11);
    assert!((q.w0 - 60.0 * W2_ALPHA.sin()).abs() < 1e-11);
    assert_eq!(q.q0, 0.0);
    assert!((q.theta0 - W2_ALPHA).abs() < 1e-12);
    assert!(r.one_sided.is_empty());
}

#[test]
fn w3_coordinated_turn_matches_the_bench() {
    // from the library's start (the coordinated-turn bank) and from the
    // bench start exactly (phi = 0)
    let bench_start = TrimOptions {
        start: Some(TrimPoint::default()),
        ..opts()
    };
    for o in [opts(), bench_start] {
        w3_from(&o);
    }
}

fn w3_from(o: &TrimOptions) {
    let ac = trainer();
    let r = trim(&ac, &FlightCondition::turn_rate(60.0, 1000.0, 0.1), o).unwrap();
    assert_converged(&r);
    let p = &r.point;
    let got = [
        p.alpha,
        p.beta,
        p.phi,
        p.theta,
        p.controls[0],
        p.controls[1],
        p.controls[2],
        p.controls[3],
    ];
    for (i, (g, w)) in got.iter().zip(W3).enumerate() {
        assert!(
            (g - w).abs() < 1e-12,
            "{i}: got {g:e}, want {w:e}, diff {:e}",
            g - w
        );
    }
    // the body rates of a steady turn (bench W3)
    let (st, ct) = p.theta.sin_cos();
    let (sf, cf) = p.phi.sin_cos();
    assert!((r.state[3] + 0.1 * st).abs() < 1e-16);
    assert!((r.state[4] - 0.1 * ct * sf).abs() < 1e-16);
    assert!((r.state[5] - 0.1 * ct * cf).abs() < 1e-16);
    // coordinated: Y / (m g) = 0 from the model itself, and level
    assert!(r.residual.get("lateral_load_factor").unwrap().abs() < 1e-12);
    assert!(r.residual.get("climb_rate").unwrap().abs() < 1e-12);
    assert!(r.steady);
    assert!(r.iterations <= 8, "{} iterations", r.iterations);
    // x0' as the trim builds it, (0, 0, psi') in e', against the same
    // derivative recomputed from the body rates, S321^-1 omega: equal to
    // rounding (theta' = q cos(phi) - r sin(phi) cancels two products)
    let xd = reference_xdot(&r.state).unwrap();
    for i in 0..9 {
        assert!(
            (r.xdot[i] - xd[i]).abs() <= 1e-16,
            "{i}: {:e} vs {:e}",
            r.xdot[i],
            xd[i]
        );
    }
    assert_eq!(r.xdot[8], 0.1);
}

/// A model with a linear lift curve, a parabolic polar, a linear pitching
/// moment and the thrust along the velocity: written by a user in a few
/// lines.
#[derive(Debug, Clone)]
struct LinearLift {
    s: f64,
    c: f64,
    cl0: f64,
    cla: f64,
    clde: f64,
    cd0: f64,
    k: f64,
    cm0: f64,
    cma: f64,
    cmde: f64,
    tmax: f64,
}

impl AeroModel for LinearLift {
    fn actions<D: Scalar>(&self, air: &AirData<D>) -> Actions<D> {
        let (u, w) = (air.v[0], air.v[2]);
        let va2 = air.v.dot(&air.v);
        let alpha = w.atan2(u);
        let (sa, ca) = alpha.sin_cos();
        let de = air.controls[1];
        let qs = air.rho * va2 * (0.5 * self.s);
        let cl = alpha * self.cla + de * self.clde + self.cl0;
        let cd = cl * cl * self.k + self.cd0;
        let cm = alpha * self.cma + de * self.cmde + self.cm0;
        let t = air.controls[0] * self.tmax;
        Actions {
            force: Vector3::new(
                qs * (cl * sa - cd * ca) + t * ca,
                D::zero(),
                qs * (-cd * sa - cl * ca) + t * sa,
            ),
            moment: Vector3::new(D::zero(), qs * cm * self.c, D::zero()),
        }
    }
}

impl ModelChecks for LinearLift {}

fn linear_aircraft() -> NonlinearAircraft<LinearLift> {
    NonlinearAircraft {
        name: "linear".into(),
        mass: MassProperties::new(1100.0, 1285.0, 1825.0, 2667.0, 0.0).unwrap(),
        geometry: Geometry {
            s: 16.2,
            b: 11.0,
            c: 1.49,
        },
        aero: LinearLift {
            s: 16.2,
            c: 1.49,
            cl0: 0.25,
            cla: 4.6,
            clde: 0.43,
            cd0: 0.027,
            k: 0.054,
            cm0: 0.04,
            cma: -0.61,
            cmde: -1.12,
            tmax: 2500.0,
        },
        limits: ControlLimits::new([0.0, -0.35, -0.35, -0.35], [1.0, 0.35, 0.35, 0.35]).unwrap(),
        g: 9.80665,
    }
}

/// The closed form of a straight trim of [`LinearLift`] at flight-path
/// angle gamma, derived by hand: resolve the body-axis force equations
/// along and across the velocity (theta = alpha + gamma, wings level, so the
/// velocity is at gamma to the horizon and the thrust along it):
///
/// * across: `qbar S CL = m g cos(gamma)`, so `CL* = m g cos(gamma) /
///   (qbar S)`;
/// * along: `T = qbar S CD + m g sin(gamma)`, `CD = CD0 + k CL*^2`;
/// * moment: `Cm = Cm0 + Cma alpha + Cmde de = 0`.
///
/// The lift and moment equations are linear in `(alpha, de)`:
/// `Delta = CLa Cmde - CLde Cma`, `alpha = ((CL* - CL0) Cmde + CLde Cm0) /
/// Delta`, `de = -(CLa Cm0 + Cma (CL* - CL0)) / Delta`, `dT = T / Tmax`.
fn closed_form(ac: &NonlinearAircraft<LinearLift>, v: f64, rho: f64, gamma: f64) -> [f64; 3] {
    let a = &ac.aero;
    let qs = 0.5 * rho * v * v * a.s;
    let w = ac.mass.m * ac.g;
    let cl = w * gamma.cos() / qs;
    let delta = a.cla * a.cmde - a.clde * a.cma;
    let alpha = ((cl - a.cl0) * a.cmde + a.clde * a.cm0) / delta;
    let de = -(a.cla * a.cm0 + a.cma * (cl - a.cl0)) / delta;
    let dt = (qs * (a.cd0 + a.k * cl * cl) + w * gamma.sin()) / a.tmax;
    [alpha, de, dt]
}

#[test]
fn linear_lift_level_trim_matches_its_closed_form() {
    let ac = linear_aircraft();
    for (v, h, gamma) in [
        (60.0, 1000.0, 0.0),
        (40.0, 0.0, 0.0),
        (85.0, 3500.0, 0.0),
        (55.0, 2000.0, 0.04),
        (70.0, 500.0, -0.05),
    ] {
        let r = trim(&ac, &FlightCondition::climb(v, h, gamma), &opts()).unwrap();
        assert_converged(&r);
        let [alpha, de, dt] = closed_form(&ac, v, r.rho, gamma);
        assert!(
            (r.alpha - alpha).abs() < 1e-12,
            "alpha {} vs {alpha}",
            r.alpha
        );
        assert!(
            (r.controls[1] - de).abs() < 1e-12,
            "de {} vs {de}",
            r.controls[1]
        );
        assert!(
            (r.controls[0] - dt).abs() < 1e-12,
            "dT {} vs {dt}",
            r.controls[0]
        );
        assert!((r.point.theta - alpha - gamma).abs() < 1e-15);
    }
}

#[test]
fn zero_sideslip_turn_satisfies_the_bank_formula() {
    // At zero sideslip in a level turn the wind axes have bank angle mu with
    // sin(mu) = sin(phi) cos(theta) (beta = gamma = 0), and resolving the
    // specific force f = a - g (a = V psi' horizontal, towards the centre)
    // along body y gives, exactly,
    //     Y / (m g) = (V psi' / g) cos(mu) - sin(mu),
    // i.e. tan(mu) = V psi' / g - Y / (m g cos(mu)).
    // The textbook tan(phi) = V psi' / g neglects two things: phi != mu
    // (sin(mu) = sin(phi) cos(theta)), and the side force Y that the rudder
    // and the yaw-rate derivatives (CYr rh + CYdr dr) leave at zero
    // sideslip. Both are measured below, and their sum bounds the error of
    // the approximate formula: that is "the model's accuracy". For the
    // trainer |Y| is 0.2 to 0.4 % of the weight and |theta| up to 0.085 rad
    // at 45 m/s, so the formula holds to 1.5 % of tan(phi) here (0.66 % at
    // the W3 speed and rate).
    let ac = trainer();
    let g = ac.g;
    for (v, rate) in [(60.0, 0.1), (45.0, 0.15), (80.0, -0.08), (70.0, 0.05)] {
        let c = FlightCondition::turn_rate(v, 1000.0, rate).with_zero_sideslip();
        let r = trim(&ac, &c, &opts()).unwrap();
        assert_converged(&r);
        assert_eq!(r.beta, 0.0);
        let p = r.point;
        let mu = (p.phi.sin() * p.theta.cos()).asin();
        let air = AirData::new(
            Vector3::new(r.state[0], r.state[1], r.state[2]),
            Vector3::new(r.state[3], r.state[4], r.state[5]),
            Vector3::zeros(),
            r.controls,
            r.air,
        );
        let ny = ac.aero.actions(&air).force[1] / (ac.mass.m * g);
        let exact = v * rate / g - ny / mu.cos();
        assert!((mu.tan() - exact).abs() < 1e-11, "{} vs {exact}", mu.tan());
        // the approximate formula, within the two neglected effects
        let approx = v * rate / g;
        let neglected = (p.phi.tan() - mu.tan()).abs() + (ny / mu.cos()).abs();
        let err = (p.phi.tan() - approx).abs();
        assert!(
            err <= neglected * (1.0 + 1e-9) + 1e-14,
            "err {err:e} neglected {neglected:e}"
        );
        // and those effects are small for this aircraft
        assert!(
            err < 1.5e-2 * approx.abs(),
            "relative error {:e}",
            err / approx.abs()
        );
    }
}

#[test]
fn thirty_degree_bank_turn_trims() {
    let ac = trainer();
    let phi = 30f64.to_radians();
    let r = trim(&ac, &FlightCondition::bank(60.0, 1000.0, phi), &opts()).unwrap();
    assert_converged(&r);
    assert_eq!(r.point.phi, phi);
    let rate = r.point.turn_rate;
    assert!((rate - ac.g * phi.tan() / 60.0).abs() < 2e-3 * rate);
    // the same turn given its turn rate gives back the bank angle
    let r2 = trim(
        &ac,
        &FlightCondition::turn_rate(60.0, 1000.0, rate),
        &opts(),
    )
    .unwrap();
    assert_converged(&r2);
    assert!((r2.point.phi - phi).abs() < 1e-11);
    for i in 0..4 {
        assert!((r2.controls[i] - r.controls[i]).abs() < 1e-11);
    }
    // a left turn is the mirror image
    let rl = trim(&ac, &FlightCondition::bank(60.0, 1000.0, -phi), &opts()).unwrap();
    assert_converged(&rl);
    assert!((rl.point.turn_rate + rate).abs() < 1e-12);
    assert!((rl.beta + r.beta).abs() < 1e-12);
    assert!((rl.alpha - r.alpha).abs() < 1e-12);
    // and it linearizes
    let lin = r.linearize(&ac).unwrap();
    assert!(lin.a.iter().all(|x| x.is_finite()));
}

#[test]
fn load_factor_turn_has_that_specific_force() {
    let ac = trainer();
    for n in [1.2, 1.5, 2.0] {
        let r = trim(&ac, &FlightCondition::load_factor(60.0, 1000.0, n), &opts()).unwrap();
        assert_converged(&r);
        let air = AirData::new(
            Vector3::new(r.state[0], r.state[1], r.state[2]),
            Vector3::new(r.state[3], r.state[4], r.state[5]),
            Vector3::zeros(),
            r.controls,
            r.air,
        );
        let f = ac.aero.actions(&air).force;
        let got = f.norm() / (ac.mass.m * ac.g);
        assert!((got - n).abs() < 1e-11, "n = {got} vs {n}");
    }
}

#[test]
fn pull_up_is_a_frozen_time_reference_at_its_load_factor() {
    let ac = trainer();
    for n in [2.0, 0.5] {
        let r = trim(&ac, &FlightCondition::pull_up(60.0, 1000.0, n), &opts()).unwrap();
        assert_converged(&r);
        assert!(!r.steady);
        assert!((r.reference.q0 - (n - 1.0) * ac.g / 60.0).abs() < 1e-14);
        assert_eq!(r.xdot, reference_xdot(&r.state).unwrap());
        assert_eq!(r.xdot[7], r.reference.q0);
        // the normal load factor from the model's own force: -f . z_w / g
        let air = AirData::new(
            Vector3::new(r.state[0], r.state[1], r.state[2]),
            Vector3::new(r.state[3], r.state[4], r.state[5]),
            Vector3::zeros(),
            r.controls,
            r.air,
        );
        let f = ac.aero.actions(&air).force;
        let (sa, ca) = r.alpha.sin_cos();
        let got = (f[0] * sa - f[2] * ca) / (ac.mass.m * ac.g);
        assert!((got - n).abs() < 1e-11, "{got} vs {n}");
        assert!(r.linearize(&ac).is_ok());
    }
}

#[test]
fn climb_and_sideslip_trims() {
    let ac = trainer();
    let r = trim(&ac, &FlightCondition::climb(50.0, 500.0, 0.05), &opts()).unwrap();
    assert_converged(&r);
    let x: &StateVector<f64> = &r.state;
    assert!((climb_rate(x) - 50.0 * 0.05f64.sin()).abs() < 1e-12);
    assert!((r.point.theta - r.alpha - 0.05).abs() < 1e-15);

    let r = trim(&ac, &FlightCondition::sideslip(60.0, 1000.0, 0.05), &opts()).unwrap();
    assert_converged(&r);
    assert_eq!(r.beta, 0.05);
    assert_eq!(r.point.turn_rate, 0.0);
    assert!(r.point.phi.abs() > 1e-4, "a steady sideslip needs bank");
    assert!(r.controls[3].abs() > 1e-3, "and rudder");
    assert!(climb_rate(&r.state).abs() < 1e-12);
}

#[test]
fn zero_sideslip_option_and_general_form_reproduce_the_bench() {
    let ac = trainer();
    // W3 in general form
    let spec = GeneralTrim {
        altitude: 1000.0,
        gamma: 0.0,
        point: TrimPoint {
            airspeed: 60.0,
            turn_rate: 0.1,
            ..TrimPoint::default()
        },
        free: [
            TrimVariable::Alpha,
            TrimVariable::Beta,
            TrimVariable::Phi,
            TrimVariable::Theta,
            TrimVariable::DT,
            TrimVariable::De,
            TrimVariable::Da,
            TrimVariable::Dr,
        ],
        constraints: [
            Constraint::Dynamics(0),
            Constraint::Dynamics(1),
            Constraint::Dynamics(2),
            Constraint::Dynamics(3),
            Constraint::Dynamics(4),
            Constraint::Dynamics(5),
            Constraint::ClimbRate,
            Constraint::LateralLoadFactor,
        ],
    };
    let r = trim_general(&ac, &spec, &opts()).unwrap();
    assert_converged(&r);
    assert!(r.condition.is_none());
    for (i, v) in spec.free.iter().enumerate() {
        assert!((r.point.get(*v) - W3[i]).abs() < 1e-12, "{}", v.name());
    }
    // W2 in general form, theta free with the climb-rate constraint
    let spec = GeneralTrim {
        altitude: 1000.0,
        gamma: 0.0,
        point: TrimPoint {
            airspeed: 60.0,
            ..TrimPoint::default()
        },
        free: [
            TrimVariable::Alpha,
            TrimVariable::Theta,
            TrimVariable::De,
            TrimVariable::DT,
        ],
        constraints: [
            Constraint::Dynamics(0),
            Constraint::Dynamics(2),
            Constraint::Dynamics(4),
            Constraint::ClimbRate,
        ],
    };
    let r = trim_general(&ac, &spec, &opts()).unwrap();
    assert_converged(&r);
    assert!((r.alpha - W2_ALPHA).abs() < 1e-12);
    assert!((r.controls[0] - W2_DT).abs() < 1e-12);
    // the speed for a given throttle: airspeed free, dT fixed
    let spec = GeneralTrim {
        altitude: 1000.0,
        gamma: 0.0,
        point: TrimPoint {
            airspeed: 55.0,
            alpha: 0.02,
            theta: 0.02,
            controls: [W2_DT, 0.0, 0.0, 0.0],
            ..TrimPoint::default()
        },
        free: [
            TrimVariable::Airspeed,
            TrimVariable::Alpha,
            TrimVariable::Theta,
            TrimVariable::De,
        ],
        constraints: [
            Constraint::Dynamics(0),
            Constraint::Dynamics(2),
            Constraint::Dynamics(4),
            Constraint::ClimbRate,
        ],
    };
    let r = trim_general(&ac, &spec, &opts()).unwrap();
    assert_converged(&r);
    assert!((r.airspeed - 60.0).abs() < 1e-9, "{}", r.airspeed);
    // a badly posed general form is refused
    let mut bad = spec;
    bad.free[1] = TrimVariable::Airspeed;
    assert!(matches!(
        trim_general(&ac, &bad, &opts()),
        Err(Error::InvalidParameter { .. })
    ));
}

#[test]
fn a_trim_at_15_m_s_is_a_typed_error() {
    let ac = trainer();
    let e = trim(&ac, &FlightCondition::level(15.0, 1000.0), &opts()).unwrap_err();
    match &e {
        Error::OutOfRange { field, value, .. } => {
            assert_eq!(field, "dT");
            assert!(value.is_finite() && *value > 1.0);
        }
        Error::TrimNotConverged { residual, .. } => assert!(residual.is_finite()),
        other => panic!("unexpected error {other:?}"),
    }
    let msg = e.to_string();
    assert!(!msg.contains("NaN"), "{msg}");
    assert!(msg.contains("thrust"), "{msg}");
}

#[test]
fn failures_are_typed() {
    let ac = trainer();
    // beyond the maximum thrust
    let e = trim(&ac, &FlightCondition::climb(40.0, 0.0, 0.4), &opts()).unwrap_err();
    assert!(
        matches!(&e, Error::OutOfRange { field, .. } if field == "dT"),
        "{e:?}"
    );
    // outside the atmosphere table
    let e = trim(&ac, &FlightCondition::level(60.0, 25_000.0), &opts()).unwrap_err();
    assert!(
        matches!(&e, Error::OutOfRange { field, .. } if field == "altitude"),
        "{e:?}"
    );
    // a nonsense condition
    let e = trim(&ac, &FlightCondition::level(f64::NAN, 0.0), &opts()).unwrap_err();
    assert!(
        matches!(&e, Error::OutOfRange { field, .. } if field == "airspeed"),
        "{e:?}"
    );
    let e = trim(&ac, &FlightCondition::load_factor(60.0, 0.0, 0.5), &opts()).unwrap_err();
    assert!(matches!(&e, Error::OutOfRange { .. }), "{e:?}");
    // too few iterations: not converged, with how close it got
    let o = TrimOptions {
        max_iterations: 1,
        ..opts()
    };
    let e = trim(&ac, &FlightCondition::turn_rate(60.0, 1000.0, 0.1), &o).unwrap_err();
    match e {
        Error::TrimNotConverged {
            iterations,
            residual,
            worst_equation,
            ..
        } => {
            assert_eq!(iterations, 1);
            assert!(residual.is_finite() && residual > 1e-12);
            assert!(!worst_equation.is_empty());
        }
        other => panic!("unexpected {other:?}"),
    }
    // a turn too tight for the engine
    let e = trim(&ac, &FlightCondition::bank(40.0, 3000.0, 1.3), &opts()).unwrap_err();
    assert!(
        matches!(
            &e,
            Error::OutOfRange { .. } | Error::TrimNotConverged { .. }
        ),
        "{e:?}"
    );
    assert!(!e.to_string().contains("NaN"));
}

#[test]
fn tropopause_trim_reports_its_one_sided_derivative() {
    let ac = trainer();
    let r = trim(&ac, &FlightCondition::climb(70.0, 11_000.0, -0.05), &opts()).unwrap();
    assert_converged(&r);
    assert!(
        r.one_sided.iter().any(|s| s.contains("tropopause")),
        "{:?}",
        r.one_sided
    );
}

#[test]
fn warm_start_and_prediction_from_the_tangent() {
    let ac = trainer();
    let c = FlightCondition::level(60.0, 1000.0);
    let r = trim(&ac, &c, &opts()).unwrap();
    let t = tangent(&ac, &r, Parameter::Speed).unwrap();
    let guess = r.point.predicted(&t, 1.0);
    let o = TrimOptions {
        start: Some(guess),
        ..opts()
    };
    let r2 = trim(&ac, &FlightCondition::level(61.0, 1000.0), &o).unwrap();
    let cold = trim(&ac, &FlightCondition::level(61.0, 1000.0), &opts()).unwrap();
    assert_converged(&r2);
    assert!(r2.iterations <= cold.iterations);
    assert!((r2.alpha - cold.alpha).abs() < 1e-13);
}

/// Central differences of re-trims against the implicit-function tangent.
fn check_tangent(
    ac: &NonlinearAircraft<BuildUp>,
    cond: FlightCondition,
    p: Parameter,
    step: f64,
    tol: f64,
) {
    let r = trim(ac, &cond, &opts()).unwrap();
    let t = tangent(ac, &r, p).unwrap();
    let shifted = |d: f64| {
        let mut c = cond;
        match p {
            Parameter::Speed => c.airspeed += d,
            Parameter::Altitude => c.altitude += d,
            Parameter::Gamma => c.gamma += d,
            Parameter::TurnRate | Parameter::Bank | Parameter::LoadFactor | Parameter::Sideslip => {
                c.maneuver = match c.maneuver {
                    Maneuver::Turn { spec, coordination } => Maneuver::Turn {
                        spec: match spec {
                            TurnSpec::TurnRate(x) => TurnSpec::TurnRate(x + d),
                            TurnSpec::Bank(x) => TurnSpec::Bank(x + d),
                            TurnSpec::LoadFactor(x) => TurnSpec::LoadFactor(x + d),
                        },
                        coordination,
                    },
                    Maneuver::PullUp { load_factor } => Maneuver::PullUp {
                        load_factor: load_factor + d,
                    },
                    Maneuver::Sideslip { beta } => Maneuver::Sideslip { beta: beta + d },
                    m => m,
                }
            }
        }
        trim(ac, &c, &opts()).unwrap()
    };
    let (rp, rm) = (shifted(step), shifted(-step));
    for v in TrimVariable::ALL {
        let fd = (rp.point.get(v) - rm.point.get(v)) / (2.0 * step);
        let ex = t.point.get(v);
        assert!(
            (fd - ex).abs() <= tol * (1.0 + ex.abs()),
            "{cond:?} d{}/d{p:?}: exact {ex:e}, fd {fd:e}",
            v.name()
        );
    }
    for i in 0..9 {
        let fd = (rp.state[i] - rm.state[i]) / (2.0 * step);
        assert!(
            (fd - t.state[i]).abs() <= tol * (1.0 + t.state[i].abs()),
            "state {i}: {} vs {fd}",
            t.state[i]
        );
    }
}

#[test]
fn trim_tangent_matches_finite_differences() {
    let ac = trainer();
    let level = FlightCondition::level(60.0, 1000.0);
    check_tangent(&ac, level, Parameter::Speed, 1e-3, 1e-7);
    check_tangent(&ac, level, Parameter::Altitude, 1.0, 1e-7);
    check_tangent(&ac, level, Parameter::Gamma, 1e-4, 1e-7);
    let turn = FlightCondition::turn_rate(60.0, 1000.0, 0.1);
    check_tangent(&ac, turn, Parameter::Speed, 1e-3, 1e-7);
    check_tangent(&ac, turn, Parameter::Altitude, 1.0, 1e-7);
    check_tangent(&ac, turn, Parameter::TurnRate, 1e-5, 1e-6);
    check_tangent(&ac, turn, Parameter::Gamma, 1e-4, 1e-7);
    check_tangent(
        &ac,
        FlightCondition::bank(60.0, 1000.0, 0.5),
        Parameter::Bank,
        1e-5,
        1e-6,
    );
    check_tangent(
        &ac,
        FlightCondition::load_factor(60.0, 1000.0, 1.5),
        Parameter::LoadFactor,
        1e-5,
        1e-6,
    );
    check_tangent(
        &ac,
        FlightCondition::load_factor(60.0, 1000.0, 1.5),
        Parameter::Speed,
        1e-3,
        1e-7,
    );
    check_tangent(
        &ac,
        FlightCondition::pull_up(60.0, 1000.0, 2.0),
        Parameter::LoadFactor,
        1e-5,
        1e-7,
    );
    check_tangent(
        &ac,
        FlightCondition::sideslip(60.0, 1000.0, 0.05),
        Parameter::Sideslip,
        1e-5,
        1e-6,
    );
    // a parameter the condition does not give is refused
    let r = trim(&ac, &FlightCondition::bank(60.0, 1000.0, 0.5), &opts()).unwrap();
    assert!(matches!(
        tangent(&ac, &r, Parameter::TurnRate),
        Err(Error::InvalidParameter { .. })
    ));
}

/// Central differences of the scaled trim equations against their
/// dual-number Jacobian, at the trim and away from it.
fn check_trim_jacobian<const N: usize>(
    ac: &NonlinearAircraft<BuildUp>,
    cond: &FlightCondition,
    z: &SVector<f64, N>,
) -> std::result::Result<(), TestCaseError> {
    let (_, j) = trim_jacobian::<_, N>(ac, cond, z).unwrap();
    for k in 0..N {
        let h = 1e-6 * (1.0 + z[k].abs());
        let mut zp = *z;
        let mut zm = *z;
        zp[k] += h;
        zm[k] -= h;
        let fp = trim_jacobian::<_, N>(ac, cond, &zp).unwrap().0;
        let fm = trim_jacobian::<_, N>(ac, cond, &zm).unwrap().0;
        for i in 0..N {
            let fd = (fp[i] - fm[i]) / (2.0 * h);
            prop_assert!(
                (fd - j[(i, k)]).abs() <= 1e-6 * (1.0 + j[(i, k)].abs()),
                "dG{i}/dz{k}: exact {:e}, fd {fd:e}",
                j[(i, k)]
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn level_trims_across_the_w4_envelope(v in 35.0f64..90.0, h in 0.0f64..4000.0) {
        let ac = trainer();
        let r = trim(&ac, &FlightCondition::level(v, h), &opts()).unwrap();
        assert_converged(&r);
        prop_assert!(r.iterations <= 10, "{} iterations", r.iterations);
        // level flight: lift balances weight to first order
        prop_assert!(r.alpha.abs() < 0.5);
    }

    #[test]
    fn coordinated_turns_converge(v in 50.0f64..90.0, rate in -0.12f64..0.12, h in 0.0f64..3000.0) {
        let ac = trainer();
        let r = trim(&ac, &FlightCondition::turn_rate(v, h, rate), &opts()).unwrap();
        assert_converged(&r);
        prop_assert!(r.iterations <= 12, "{} iterations", r.iterations);
        prop_assert!(r.point.phi * rate >= 0.0);
    }

    #[test]
    fn trim_jacobian_matches_finite_differences(
        v in 40.0f64..90.0,
        h in 0.0f64..4000.0,
        dz in proptest::collection::vec(-0.05f64..0.05, 8),
    ) {
        let ac = trainer();
        let level = FlightCondition::level(v, h);
        let r = trim(&ac, &level, &opts()).unwrap();
        let z: SVector<f64, 3> = unknowns(&level, &r).unwrap();
        check_trim_jacobian(&ac, &level, &z)?;
        let zoff = z + SVector::<f64, 3>::from_fn(|i, _| dz[i]);
        check_trim_jacobian(&ac, &level, &zoff)?;
        let turn = FlightCondition::turn_rate(v, h, 0.08);
        let z8 = SVector::<f64, 8>::from_fn(|i, _| [0.03, -0.01, 0.5, 0.02, 0.5, 0.01, 0.01, -0.03][i] + dz[i]);
        check_trim_jacobian(&ac, &turn, &z8)?;
    }
}

#[test]
fn results_never_hold_nan() {
    // A sweep well outside the envelope: every point is a result with
    // finite numbers or a typed error.
    let ac = trainer();
    for v in [5.0, 10.0, 15.0, 20.0, 100.0, 150.0, 300.0] {
        for h in [0.0, 5000.0, 15_000.0] {
            for c in [
                FlightCondition::level(v, h),
                FlightCondition::turn_rate(v, h, 0.3),
                FlightCondition::pull_up(v, h, 4.0),
            ] {
                match trim(&ac, &c, &opts()) {
                    Ok(r) => assert_converged(&r),
                    Err(e) => {
                        let ok = matches!(
                            e,
                            Error::OutOfRange { .. }
                                | Error::TrimNotConverged { .. }
                                | Error::EulerSingularity { .. }
                        );
                        assert!(ok, "{e:?}");
                    }
                }
            }
        }
    }
    let _ = lift::<f64>(0.0);
}

#[test]
fn unknowns_are_named_in_order() {
    let names =
        |c: FlightCondition| -> Vec<&str> { free_variables(&c).iter().map(|v| v.name()).collect() };
    assert_eq!(
        names(FlightCondition::level(60.0, 0.0)),
        ["alpha", "de", "dT"]
    );
    assert_eq!(
        names(FlightCondition::turn_rate(60.0, 0.0, 0.1)),
        ["alpha", "beta", "phi", "theta", "dT", "de", "da", "dr"]
    );
    assert_eq!(
        names(FlightCondition::bank(60.0, 0.0, 0.5).with_zero_sideslip()),
        ["alpha", "turn_rate", "theta", "dT", "de", "da", "dr"]
    );
}
