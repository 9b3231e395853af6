//! Time responses: the linear integrators against the exact matrix
//! exponential, the nonlinear model against the linear one to second order
//! in the amplitude, the convergence order of RK4, the adaptive pair against
//! its tolerance, the reference staying put, and the typed errors.

use flightlin::aero::stability_derivatives::DerivativeAircraft;
use flightlin::analysis::linearize::linearize_aircraft;
use flightlin::analysis::response::*;
use flightlin::model::equations::{input, state, InputVector, StateVector, N_STATES};
use flightlin::Error;
use nalgebra::{SMatrix, SVector};

/// The built-in default aircraft: the Navion of Nelson (1998), Appendix B
/// (`aircraft/navion.toml`).
fn navion() -> DerivativeAircraft {
    flightlin::io::aircraft_file::default_aircraft().expect("the built-in aircraft loads")
}

fn rk4(step: f64, duration: f64, output_interval: f64) -> SimulationOptions {
    SimulationOptions {
        duration,
        output_interval,
        integrator: Integrator::Rk4 { step },
        ..Default::default()
    }
}

fn dopri(rtol: f64, atol: f64, duration: f64, output_interval: f64) -> SimulationOptions {
    SimulationOptions {
        duration,
        output_interval,
        integrator: Integrator::DormandPrince { rtol, atol },
        ..Default::default()
    }
}

/// `exp([[A, B du], [0, 0]] t)`: its last column holds the step response
/// `int_0^t e^{A s} ds B du` (valid for a singular `A`).
fn exact_step(
    a: &SMatrix<f64, N_STATES, N_STATES>,
    b: &SMatrix<f64, N_STATES, 4>,
    du: &InputVector<f64>,
    t: f64,
) -> StateVector<f64> {
    let mut m = SMatrix::<f64, 10, 10>::zeros();
    m.fixed_view_mut::<9, 9>(0, 0).copy_from(a);
    m.fixed_view_mut::<9, 1>(0, 9).copy_from(&(b * du));
    let e = (m * t).exp();
    e.fixed_view::<9, 1>(0, 9).into_owned()
}

fn max_rel_error(h: &TimeHistory, exact: impl Fn(f64) -> StateVector<f64>) -> f64 {
    let peak = h
        .states
        .iter()
        .map(|x| x.amax())
        .fold(0.0, f64::max)
        .max(1e-300);
    h.times
        .iter()
        .zip(&h.states)
        .map(|(t, x)| (x - exact(*t)).amax())
        .fold(0.0, f64::max)
        / peak
}

#[test]
fn linear_step_matches_the_matrix_exponential() {
    let ac = navion();
    let lin =
        linearize_aircraft(&ac.rigid_aircraft(), &ac.reference.x0(), &SVector::zeros()).unwrap();
    for control in [Control::Elevator, Control::Aileron, Control::Rudder] {
        let sig = InputSignal::step(control, 0.01, 0.0);
        let du = sig.perturbation(0.0);
        let exact = |t: f64| exact_step(&lin.a, &lin.b, &du, t);
        let h = simulate_linear(&lin, &sig, &rk4(1e-3, 10.0, 0.25)).unwrap();
        let e_rk4 = max_rel_error(&h, exact);
        let h = simulate_linear(&lin, &sig, &dopri(1e-11, 1e-13, 10.0, 0.25)).unwrap();
        let e_dp = max_rel_error(&h, exact);
        println!("{control:?}: RK4 {e_rk4:.2e}, DP45 {e_dp:.2e}");
        assert!(e_rk4 < 1e-9, "{control:?}: RK4 error {e_rk4:e}");
        assert!(e_dp < 1e-8, "{control:?}: DP45 error {e_dp:e}");
    }
}

#[test]
fn linear_step_matches_the_closed_form_when_a_is_invertible() {
    // x(t) = A^-1 (e^{At} - I) B du, on the Navion's A shifted to make it
    // invertible (the 9-state A has the zero heading root)
    let ac = navion();
    let lin =
        linearize_aircraft(&ac.rigid_aircraft(), &ac.reference.x0(), &SVector::zeros()).unwrap();
    let a = lin.a - SMatrix::<f64, 9, 9>::identity() * 0.2;
    let ainv = a.try_inverse().unwrap();
    let sig = InputSignal::step(Control::Elevator, -0.02, 0.0);
    let du = sig.perturbation(0.0);
    let exact = |t: f64| ainv * ((a * t).exp() - SMatrix::<f64, 9, 9>::identity()) * lin.b * du;
    let h = simulate_state_space(&a, &lin.b, &sig, &rk4(1e-3, 8.0, 0.5)).unwrap();
    let e = max_rel_error(&h, exact);
    assert!(e < 1e-9, "error {e:e}");
}

#[test]
fn a_delayed_step_is_the_step_shifted() {
    let ac = navion();
    let lin =
        linearize_aircraft(&ac.rigid_aircraft(), &ac.reference.x0(), &SVector::zeros()).unwrap();
    // start between output samples: the integrator stops at the switch
    let sig = InputSignal::step(Control::Elevator, 0.01, 1.13);
    let du = InputSignal::step(Control::Elevator, 0.01, 0.0).perturbation(0.0);
    let h = simulate_linear(&lin, &sig, &rk4(1e-3, 6.0, 0.25)).unwrap();
    assert!(h.times.iter().any(|t| (t - 1.13).abs() < 1e-12));
    let e = max_rel_error(&h, |t| {
        if t < 1.13 {
            StateVector::zeros()
        } else {
            exact_step(&lin.a, &lin.b, &du, t - 1.13)
        }
    });
    assert!(e < 1e-9, "error {e:e}");
}

#[test]
fn a_short_pulse_approximates_the_impulse_response() {
    // area `a`, width w: the response tends to a e^{At} B e_de as w -> 0, the
    // error being O(w)
    let ac = navion();
    let lin =
        linearize_aircraft(&ac.rigid_aircraft(), &ac.reference.x0(), &SVector::zeros()).unwrap();
    let area = 0.005;
    let col = lin.b.column(input::DE).into_owned();
    let err = |w: f64| {
        let sig = InputSignal::impulse(Control::Elevator, area, 0.0, w);
        assert!((sig.value(0.5 * w) - area / w).abs() < 1e-15);
        assert_eq!(sig.value(w), 0.0);
        let h = simulate_linear(&lin, &sig, &rk4(w / 10.0, 3.0, 0.5)).unwrap();
        max_rel_error(&h, |t| {
            if t < w {
                StateVector::zeros()
            } else {
                (lin.a * t).exp() * col * area
            }
        })
    };
    let (e1, e2) = (err(0.02), err(0.01));
    println!("impulse errors {e1:.3e} {e2:.3e}");
    assert!(e2 < 0.05, "pulse of 0.01 s: {e2:e}");
    assert!(e1 / e2 > 1.7 && e1 / e2 < 2.3, "O(width): {}", e1 / e2);
}

fn max_diff(c: &Comparison, states: &[usize]) -> Vec<f64> {
    states.iter().map(|&i| c.differences[i].max_abs).collect()
}

#[test]
fn nonlinear_minus_linear_is_second_order_in_the_amplitude() {
    let ac = navion();
    let opts = dopri(1e-11, 1e-14, 15.0, 0.05);
    let run = |a: f64| {
        compare_derivative_aircraft(
            &ac,
            &InputSignal::doublet(Control::Elevator, a, 1.0, 0.5),
            &opts,
        )
        .unwrap()
    };
    let big = run(2f64.to_radians());
    let small = run(1f64.to_radians());
    println!("{}", big.difference_table());
    let lon = [state::U, state::W, state::Q, state::THETA];
    // normalized by the large-amplitude linear response, state by state
    let norm = |c: &Comparison| -> Vec<f64> {
        lon.iter()
            .map(|&i| c.differences[i].max_abs / big.differences[i].linear_peak)
            .collect()
    };
    let (nb, ns) = (norm(&big), norm(&small));
    for (k, &i) in lon.iter().enumerate() {
        let ratio = nb[k] / ns[k];
        println!("{}: ratio {ratio:.3}", state::NAMES[i]);
        assert!(
            (3.0..=5.0).contains(&ratio),
            "{}: halving the amplitude divided the difference by {ratio}",
            state::NAMES[i]
        );
    }
    // the linear model holds for W, q, theta: a 1 degree doublet leaves a
    // few per cent; the speed response is small, so its second-order part
    // is relatively larger (about 10 %)
    for &i in &[state::W, state::Q, state::THETA] {
        let r = small.differences[i].relative.unwrap();
        assert!(r < 0.05, "{}: relative difference {r}", state::NAMES[i]);
    }
    assert!(small.differences[state::U].relative.unwrap() < 0.2);
    // a symmetric input moves no lateral state in either model
    for i in [state::V, state::P, state::R, state::PHI, state::PSI] {
        assert!(big.differences[i].nonlinear_peak < 1e-12);
        assert!(big.differences[i].linear_peak == 0.0);
    }
    // the difference series agree with the summary
    let d = big.difference(state::Q);
    let m = d.iter().map(|x| x.abs()).fold(0.0, f64::max);
    assert_eq!(m, big.differences[state::Q].max_abs);
}

#[test]
fn a_lateral_input_moves_the_longitudinal_states_at_second_order_only() {
    // the linear model decouples: du_a gives no U, W; the nonlinear model
    // couples at O(a^2) (lateral states are odd in da, so their own
    // difference is O(a^3))
    let ac = navion();
    let opts = dopri(1e-11, 1e-14, 8.0, 0.05);
    let run = |a: f64| {
        compare_derivative_aircraft(
            &ac,
            &InputSignal::doublet(Control::Aileron, a, 0.5, 1.0),
            &opts,
        )
        .unwrap()
    };
    let big = run(4f64.to_radians());
    let small = run(2f64.to_radians());
    for i in [state::U, state::W, state::Q, state::THETA] {
        assert_eq!(big.differences[i].linear_peak, 0.0);
        let ratio = big.differences[i].max_abs / small.differences[i].max_abs;
        println!("{}: lon ratio {ratio:.3}", state::NAMES[i]);
        assert!((3.0..=5.0).contains(&ratio), "{}: {ratio}", state::NAMES[i]);
    }
    for i in [state::P, state::PHI] {
        let ratio = max_diff(&big, &[i])[0] / max_diff(&small, &[i])[0];
        println!("{}: lat ratio {ratio:.3}", state::NAMES[i]);
        assert!(
            (6.0..=10.0).contains(&ratio),
            "{}: {ratio}",
            state::NAMES[i]
        );
    }
}

#[test]
fn rk4_converges_at_fourth_order() {
    let ac = navion();
    let sys = ac.rigid_aircraft();
    let x0 = ac.reference.x0();
    let sig = InputSignal::doublet(Control::Elevator, 0.05, 0.5, 0.5);
    let run = |h: f64| simulate_nonlinear(&sys, &x0, &SVector::zeros(), &sig, &rk4(h, 4.0, 0.5));
    let reference = run(0.02 / 32.0).unwrap();
    let err = |h: f64| {
        let r = run(h).unwrap();
        r.states
            .iter()
            .zip(&reference.states)
            .map(|(a, b)| (a - b).amax())
            .fold(0.0, f64::max)
    };
    let (e1, e2) = (err(0.02), err(0.01));
    println!("RK4 errors {e1:.3e} {e2:.3e}, ratio {:.2}", e1 / e2);
    assert!(e1 / e2 > 14.0 && e1 / e2 < 18.0, "ratio {}", e1 / e2);
}

#[test]
fn the_adaptive_pair_meets_its_tolerance() {
    let ac = navion();
    let sys = ac.rigid_aircraft();
    let x0 = ac.reference.x0();
    let sig = InputSignal::doublet(Control::Rudder, 0.03, 0.5, 0.7);
    let reference =
        simulate_nonlinear(&sys, &x0, &SVector::zeros(), &sig, &rk4(5e-4, 10.0, 0.1)).unwrap();
    let peak: Vec<f64> = (0..N_STATES)
        .map(|i| {
            reference
                .state(i)
                .iter()
                .map(|x| x.abs())
                .fold(0.0, f64::max)
        })
        .collect();
    let mut last = f64::INFINITY;
    for (rtol, atol) in [(1e-5, 1e-8), (1e-7, 1e-10), (1e-9, 1e-12)] {
        let h = simulate_nonlinear(
            &sys,
            &x0,
            &SVector::zeros(),
            &sig,
            &dopri(rtol, atol, 10.0, 0.1),
        )
        .unwrap();
        assert_eq!(h.times, reference.times);
        // global error in units of the tolerance
        let mut worst = 0.0f64;
        for (a, b) in h.states.iter().zip(&reference.states) {
            for i in 0..N_STATES {
                worst = worst.max((a[i] - b[i]).abs() / (atol + rtol * peak[i]));
            }
        }
        println!(
            "rtol {rtol:e}: {} steps, {} rejected, error {worst:.3} tolerances",
            h.steps, h.rejected
        );
        assert!(worst < 2.0, "rtol {rtol}: error {worst} tolerances");
        assert!(h.rejected < h.steps);
        let abs_err = worst * (atol + rtol);
        assert!(abs_err < last);
        last = abs_err;
    }
}

fn drift(ac: &DerivativeAircraft, opts: &SimulationOptions) -> f64 {
    let c = compare_derivative_aircraft(ac, &InputSignal::none(), opts).unwrap();
    assert!(c.reference_acceleration.amax() < 1e-10);
    c.nonlinear
        .states
        .iter()
        .chain(&c.linear.states)
        .map(|x| x.amax())
        .fold(0.0, f64::max)
}

#[test]
fn with_no_input_the_reference_stays_put() {
    let mut ac = navion();
    let opts = dopri(1e-9, 1e-12, 30.0, 0.5);
    // level flight in stability axes
    assert!(drift(&ac, &opts) < 1e-9);
    // a climb with body axes off the stability axes (W0 != 0)
    ac.reference.alpha = 0.06;
    ac.reference.theta = 0.15;
    assert!(drift(&ac, &opts) < 1e-9);
    // a steady turn: q0, r0 != 0, but only psi moves (x_ref = x0 + x0' t)
    let (phi, theta, psi_dot) = (0.4f64, 0.06f64, 0.08);
    ac.reference.phi = phi;
    ac.reference.theta = theta;
    ac.reference.p = -theta.sin() * psi_dot;
    ac.reference.q = phi.sin() * theta.cos() * psi_dot;
    ac.reference.r = phi.cos() * theta.cos() * psi_dot;
    let d = drift(&ac, &rk4(0.01, 30.0, 0.5));
    assert!(d < 1e-9, "steady turn drift {d:e}");
}

#[test]
fn a_pull_up_reference_is_not_steady() {
    // q0 != 0 with phi0 = 0: theta changes, the frozen-time reference
    // x0 + x0' t is only first order, and the perturbation drifts
    let mut ac = navion();
    ac.reference.q = 0.05;
    let c = compare_derivative_aircraft(&ac, &InputSignal::none(), &dopri(1e-9, 1e-12, 5.0, 0.5))
        .unwrap();
    assert!(c.reference_acceleration.amax() < 1e-10);
    assert!(c.linear.states.iter().all(|x| x.amax() == 0.0));
    assert!(c.differences[state::W].max_abs > 1e-3);
}

#[test]
fn histories_are_well_formed() {
    let ac = navion();
    let sig = InputSignal::impulse(Control::Throttle, 0.01, 0.3, 0.1);
    let opts = rk4(0.01, 2.0, 0.25);
    let c = compare_derivative_aircraft(&ac, &sig, &opts).unwrap();
    for h in [&c.nonlinear, &c.linear] {
        assert_eq!(h.times.len(), h.states.len());
        assert_eq!(h.times.len(), h.inputs.len());
        assert_eq!(h.times[0], 0.0);
        assert_eq!(*h.times.last().unwrap(), 2.0);
        assert!(h.times.windows(2).all(|w| w[1] > w[0]));
        // switching times are samples
        for b in [0.3, 0.4] {
            assert!(h.times.iter().any(|t| (t - b).abs() < 1e-12));
        }
        assert!(h.steps > 0 && h.evaluations >= 4 * h.steps);
    }
    assert_eq!(c.nonlinear.times, c.linear.times);
    let csv = c.csv();
    assert!(csv.starts_with("t,dT,U_nl,"));
    assert_eq!(csv.lines().count(), c.nonlinear.len() + 1);
    assert!(c.difference_table().contains("theta"));
    assert!(sig.describe().contains("throttle impulse"));
}

#[test]
fn controls_parse_by_short_and_long_name() {
    assert_eq!(Control::from_name("de").unwrap(), Control::Elevator);
    assert_eq!("DT".parse::<Control>().unwrap(), Control::Throttle);
    assert_eq!(Control::from_name(" rudder ").unwrap(), Control::Rudder);
    assert_eq!(Control::Aileron.index(), input::DA);
    assert!(matches!(
        Control::from_name("flap"),
        Err(Error::InvalidParameter { .. })
    ));
}

#[test]
fn bad_options_are_rejected_by_name() {
    let ac = navion();
    let sig = InputSignal::step(Control::Elevator, 0.01, 0.0);
    let field = |r: flightlin::Result<Comparison>| match r {
        Err(Error::InvalidParameter { field, .. }) => field,
        other => panic!("expected InvalidParameter, got {other:?}"),
    };
    let o = SimulationOptions {
        duration: -1.0,
        ..Default::default()
    };
    assert_eq!(
        field(compare_derivative_aircraft(&ac, &sig, &o)),
        "duration"
    );
    let o = rk4(0.0, 1.0, 0.1);
    assert_eq!(field(compare_derivative_aircraft(&ac, &sig, &o)), "step");
    let o = dopri(f64::NAN, 1e-9, 1.0, 0.1);
    assert_eq!(field(compare_derivative_aircraft(&ac, &sig, &o)), "rtol");
    let o = SimulationOptions {
        output_interval: 1e-9,
        ..Default::default()
    };
    assert_eq!(
        field(compare_derivative_aircraft(&ac, &sig, &o)),
        "output_interval"
    );
    let bad = InputSignal::doublet(Control::Elevator, 0.01, 0.0, 0.0);
    assert_eq!(
        field(compare_derivative_aircraft(
            &ac,
            &bad,
            &SimulationOptions::default()
        )),
        "width"
    );
    let bad = InputSignal::step(Control::Elevator, f64::INFINITY, 0.0);
    assert_eq!(
        field(compare_derivative_aircraft(
            &ac,
            &bad,
            &SimulationOptions::default()
        )),
        "amplitude"
    );
}

#[test]
fn a_singular_mass_matrix_is_a_typed_error() {
    // m - qbar S c CZ_alphadot / (2 Vref^2) = 0: the alpha-dot derivative
    // cancels the mass in the Z equation
    let mut ac = navion();
    let r = ac.reference;
    let czad = 4.0 * ac.mass.m / (r.rho * ac.geometry.s * ac.geometry.c);
    ac.derivatives.set("CZ_alphadot", czad).unwrap();
    let sys = ac.rigid_aircraft();
    let sig = InputSignal::step(Control::Elevator, 0.01, 0.0);
    let e = simulate_nonlinear(
        &sys,
        &r.x0(),
        &SVector::zeros(),
        &sig,
        &SimulationOptions::default(),
    )
    .unwrap_err();
    match &e {
        Error::SingularMass { condition, .. } => {
            println!("{condition}");
            assert!(condition.contains("at t = 0.000000 s"), "{condition}")
        }
        other => panic!("expected SingularMass, got {other:?}"),
    }
    assert!(matches!(
        compare_derivative_aircraft(&ac, &sig, &SimulationOptions::default()),
        Err(Error::SingularMass { .. })
    ));
}

#[test]
fn divergence_is_reported_with_the_state_and_the_time() {
    // a violently unstable linear model overflows: the error names the state
    // and time instead of passing NaN on
    let a = SMatrix::<f64, 9, 9>::identity() * 400.0;
    let b = SMatrix::<f64, 9, 4>::from_element(1.0);
    let sig = InputSignal::step(Control::Elevator, 1.0, 0.0);
    for opts in [rk4(0.01, 10.0, 0.1), dopri(1e-6, 1e-9, 10.0, 0.1)] {
        match simulate_state_space(&a, &b, &sig, &opts) {
            Err(Error::OutOfRange { field, .. }) => {
                println!("{field}");
                assert!(field.contains("at t = "), "{field}");
                assert!(field.contains("linear model"), "{field}");
                assert!(state::NAMES.iter().any(|n| field.contains(n)), "{field}");
            }
            other => panic!("expected divergence, got {other:?}"),
        }
    }
    // and the nonlinear aircraft, made violently unstable in pitch
    let mut ac = navion();
    ac.derivatives.set("Cm_alpha", 400.0).unwrap();
    ac.derivatives.set("Cm_q", 0.0).unwrap();
    ac.derivatives.set("Cm_alphadot", 0.0).unwrap();
    let sys = ac.rigid_aircraft();
    let r = simulate_nonlinear(
        &sys,
        &ac.reference.x0(),
        &SVector::zeros(),
        &InputSignal::step(Control::Elevator, 0.01, 0.0),
        &rk4(0.05, 60.0, 0.5),
    );
    match r {
        Err(Error::OutOfRange { field, value, .. }) => {
            println!("{field} = {value}");
            assert!(field.contains("nonlinear model"), "{field}");
        }
        other => panic!("expected divergence, got {:?}", other.map(|h| h.len())),
    }
}
