//! Teaches: implementing the aerodynamic trait for your own type, then
//! trimming and linearizing it.
//!
//! `AeroModel` has one method, generic over the scalar, so the same code
//! gives the forces and (with dual numbers) their exact derivatives. The
//! model below is a small airplane written from scratch: a linear lift
//! curve, a parabolic polar, linear moments, thrust along body x.
//!
//! Run with `cargo run --example custom_aero`.

use flightlin::aero::buildup::{ControlLimits, ModelChecks, NonlinearAircraft};
use flightlin::aero::stability_derivatives::Geometry;
use flightlin::analysis::trim::{trim, FlightCondition, TrimOptions};
use flightlin::model::aerodynamics::{Actions, AeroModel, AirData};
use flightlin::model::rigid_body::MassProperties;
use flightlin::model::scalar::Scalar;
use nalgebra::Vector3;

/// Wing area S (m^2), span b and chord c (m), maximum thrust (N).
struct Small {
    s: f64,
    b: f64,
    c: f64,
    tmax: f64,
}

impl AeroModel for Small {
    fn actions<D: Scalar>(&self, air: &AirData<D>) -> Actions<D> {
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
        let qs = air.rho * va * va * (0.5 * self.s);
        let (ph, qh, rh) = (
            p * self.b / (va * 2.0),
            q * self.c / (va * 2.0),
            r * self.b / (va * 2.0),
        );
        let cl = alpha * 5.0 + de * 0.4 + 0.2;
        let cd = cl * cl * 0.05 + 0.03;
        let cy = beta * -0.3 + dr * 0.15;
        let c_roll = beta * -0.08 + ph * -0.45 + rh * 0.1 + da * -0.15;
        let cm = alpha * -0.7 + qh * -12.0 + de * -1.1 + 0.03;
        let cn = beta * 0.07 + rh * -0.1 + da * -0.01 + dr * -0.06;
        let (sa, ca) = alpha.sin_cos();
        Actions {
            force: Vector3::new(
                qs * (cl * sa - cd * ca) + dt * self.tmax,
                qs * cy,
                qs * (-cd * sa - cl * ca),
            ),
            moment: Vector3::new(qs * c_roll * self.b, qs * cm * self.c, qs * cn * self.b),
        }
    }
}

/// No tables, no kinks: the default domain checks are enough.
impl ModelChecks for Small {}

fn main() -> flightlin::Result<()> {
    let ac = NonlinearAircraft {
        name: "small".into(),
        mass: MassProperties::new(900.0, 1100.0, 1500.0, 2300.0, 0.0)?,
        geometry: Geometry {
            s: 15.0,
            b: 10.5,
            c: 1.45,
        },
        aero: Small {
            s: 15.0,
            b: 10.5,
            c: 1.45,
            tmax: 2200.0,
        },
        limits: ControlLimits::new([0.0, -0.35, -0.35, -0.35], [1.0, 0.35, 0.35, 0.35])?,
        g: 9.80665,
    };
    let r = trim(
        &ac,
        &FlightCondition::level(50.0, 500.0),
        &TrimOptions::default(),
    )?;
    println!(
        "level trim at 50 m/s, 500 m: alpha = {:.6} rad, de = {:.6} rad, dT = {:.6} ({} iterations, largest residual {:.1e})",
        r.alpha, r.controls[1], r.controls[0], r.iterations, r.max_residual
    );
    let lin = r.linearize(&ac)?;
    println!("states {:?}", lin.states);
    println!("A ={:.4}", lin.a);
    Ok(())
}
