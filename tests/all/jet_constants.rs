//! A model with a term that is not differentiable at a constant argument
//! (the square root of `p^2 + r^2` at zero rates, say) trims level: a
//! constant of the level trim's Newton scalar (`Jet64`) has no derivative
//! to multiply by the infinite slope, so its Jacobian stays finite, as
//! with `num-dual`'s own types, whose constants have no derivative part.

use flightlin::aero::buildup::{ControlLimits, ModelChecks, NonlinearAircraft};
use flightlin::aero::stability_derivatives::Geometry;
use flightlin::analysis::trim::{trim, FlightCondition, TrimOptions};
use flightlin::model::aerodynamics::{Actions, AeroModel, AirData};
use flightlin::model::jet::Jet64;
use flightlin::model::rigid_body::MassProperties;
use flightlin::model::scalar::Scalar;
use nalgebra::Vector3;
use num_dual::{DualNum, DualSVec64};

/// The small airplane of `examples/custom_aero.rs` with a drag term in
/// `scale sqrt(ph^2 + rh^2)` (not differentiable at zero roll and yaw
/// rates; left out at `scale = 0`).
struct Rotary {
    scale: f64,
}

impl AeroModel for Rotary {
    fn actions<D: Scalar>(&self, air: &AirData<D>) -> Actions<D> {
        let (s, b, c, tmax) = (15.0, 10.5, 1.45, 2200.0);
        let [u, v, w] = [air.v[0], air.v[1], air.v[2]];
        let va = air.v.dot(&air.v).sqrt();
        let (alpha, beta) = (w.atan2(u), (v / va).asin());
        let (p, q, r) = (air.omega[0], air.omega[1], air.omega[2]);
        let [dt, de, da, dr] = [
            air.controls[0],
            air.controls[1],
            air.controls[2],
            air.controls[3],
        ];
        let qs = air.rho * va * va * (0.5 * s);
        let (ph, qh, rh) = (p * b / (va * 2.0), q * c / (va * 2.0), r * b / (va * 2.0));
        let cl = alpha * 5.0 + de * 0.4 + 0.2;
        let mut cd = cl * cl * 0.05 + 0.03;
        if self.scale != 0.0 {
            cd += (ph * ph + rh * rh).sqrt() * self.scale;
        }
        let cy = beta * -0.3 + dr * 0.15;
        let c_roll = beta * -0.08 + ph * -0.45 + rh * 0.1 + da * -0.15;
        let cm = alpha * -0.7 + qh * -12.0 + de * -1.1 + 0.03;
        let cn = beta * 0.07 + rh * -0.1 + da * -0.01 + dr * -0.06;
        let (sa, ca) = alpha.sin_cos();
        Actions {
            force: Vector3::new(
                qs * (cl * sa - cd * ca) + dt * tmax,
                qs * cy,
                qs * (-cd * sa - cl * ca),
            ),
            moment: Vector3::new(qs * c_roll * b, qs * cm * c, qs * cn * b),
        }
    }
}

impl ModelChecks for Rotary {}

fn aircraft(scale: f64) -> NonlinearAircraft<Rotary> {
    NonlinearAircraft {
        name: "rotary".into(),
        mass: MassProperties::new(900.0, 1100.0, 1500.0, 2300.0, 0.0).unwrap(),
        geometry: Geometry {
            s: 15.0,
            b: 10.5,
            c: 1.45,
        },
        aero: Rotary { scale },
        limits: ControlLimits::new([0.0, -0.35, -0.35, -0.35], [1.0, 0.35, 0.35, 0.35]).unwrap(),
        g: 9.80665,
    }
}

#[test]
fn level_trim_with_a_square_root_of_zero_rates() {
    // the square-root term is zero at zero rates: the same trim as without
    // it (scale 0)
    let cond = FlightCondition::level(50.0, 500.0);
    let with = trim(&aircraft(0.02), &cond, &TrimOptions::default()).unwrap();
    let without = trim(&aircraft(0.0), &cond, &TrimOptions::default()).unwrap();
    assert!(with.max_residual < 1e-12);
    assert_eq!(with.state, without.state);
    assert_eq!(with.controls, without.controls);
    // the linearization (num-dual's types, rates seeded) refuses the point:
    // sqrt(ph^2 + rh^2) has a kink at zero rates, so A has no value there
    let ac = aircraft(0.02);
    match with.linearize(&ac) {
        Err(e) => assert!(e.to_string().contains("non-finite"), "{e}"),
        Ok(l) => panic!("linearized at the kink: {}", l.a),
    }
    assert!(without.linearize(&aircraft(0.0)).is_ok());
}

#[test]
fn jet_constant_through_an_infinite_slope_keeps_no_derivative() {
    // sqrt, powf and cbrt at a constant 0, asin at a constant 1: zero
    // partials (num-dual's DualSVec64 keeps a constant's derivative absent)
    let z = Jet64::<4>::from_re(0.0);
    for y in [
        z.sqrt(),
        z.powf(0.5),
        z.cbrt(),
        Jet64::<4>::from_re(1.0).asin(),
    ] {
        assert_eq!(y.partials(), [0.0; 4], "{y:?}");
    }
    // a variable's partials along the other directions stay zero too, and
    // its own is what num-dual gives (no derivative there: not finite)
    let x = Jet64::<4>::variable(0.0, 1);
    let y = x.sqrt();
    let dual = DualSVec64::<4>::from_re(0.0).derivative(1).sqrt();
    let dual_eps: [f64; 4] = dual
        .eps
        .unwrap_generic(nalgebra::Const::<4>, nalgebra::Const::<1>)
        .into();
    assert_eq!(y.re.to_bits(), dual.re.to_bits());
    assert_eq!(
        [y.partials()[0], y.partials()[2], y.partials()[3]],
        [0.0; 3]
    );
    assert!(!y.partials()[1].is_finite());
    assert_eq!(y.partials()[1].is_nan(), dual_eps[1].is_nan());
    assert_eq!(y.partials()[1].is_infinite(), dual_eps[1].is_infinite());
}
