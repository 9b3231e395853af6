//! Teaches: a model that reads the altitude and the Mach number from its
//! air data, trimmed at two altitudes of the ISA and in an atmosphere of
//! your own.
//!
//! [`AirData`] carries the density and, where the condition has them, the
//! altitude and the speed of sound ([`AirData::mach`]). The model below is
//! the small airplane of `custom_aero` with a thrust that falls off with
//! Mach and density, `T = dT T0 (rho / 1.225) (1 - k M)`. Without a speed
//! of sound (a trim at a fixed density) it has no Mach number, and says so
//! by refusing the point ([`ModelChecks::check_domain`]) rather than
//! guessing one. The hot-day atmosphere (the ISA temperature plus 20 K at
//! the ISA pressure) shows [`Atmosphere`] and `trim_in`.
//!
//! Run with `cargo run --example mach_thrust`.

use flightlin::aero::buildup::{ControlLimits, ModelChecks, NonlinearAircraft};
use flightlin::aero::stability_derivatives::Geometry;
use flightlin::analysis::trim::{trim, trim_in, FlightCondition, TrimOptions, TrimResult};
use flightlin::model::aerodynamics::{Actions, AeroModel, AirData, Ambient};
use flightlin::model::atmosphere::{self, Atmosphere, R_AIR};
use flightlin::model::rigid_body::MassProperties;
use flightlin::model::scalar::Scalar;
use flightlin::{Error, Result};
use nalgebra::Vector3;

/// Static thrust at sea-level density and zero Mach `T0` (N).
const T0: f64 = 8000.0;
/// Thrust lapse with Mach `k`: `T = dT T0 (rho / 1.225) (1 - k M)`.
const K_MACH: f64 = 0.5;

/// Wing area S (m^2), span b and chord c (m).
struct MachProp {
    s: f64,
    b: f64,
    c: f64,
}

impl MachProp {
    /// The thrust (N) along body x: `dT T0 (rho / 1.225) (1 - k M)`, with
    /// `M = 0` when the air data have no speed of sound (such a point is
    /// refused by `check_domain`, so a trim never reports it).
    fn thrust<D: Scalar>(air: &AirData<D>) -> D {
        let mach = air.mach().unwrap_or(D::zero());
        air.controls[0] * (air.rho * (T0 / atmosphere::RHO0)) * (-mach * K_MACH + 1.0)
    }
}

impl AeroModel for MachProp {
    fn actions<D: Scalar>(&self, air: &AirData<D>) -> Actions<D> {
        let [u, v, w] = [air.v[0], air.v[1], air.v[2]];
        let va = air.airspeed();
        let (alpha, beta) = (w.atan2(u), (v / va).asin());
        let (p, q, r) = (air.omega[0], air.omega[1], air.omega[2]);
        let [de, da, dr] = [air.controls[1], air.controls[2], air.controls[3]];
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
                qs * (cl * sa - cd * ca) + Self::thrust(air),
                qs * cy,
                qs * (-cd * sa - cl * ca),
            ),
            moment: Vector3::new(qs * c_roll * self.b, qs * cm * self.c, qs * cn * self.b),
        }
    }
}

impl ModelChecks for MachProp {
    /// The thrust needs the Mach number: a point without a speed of sound
    /// is outside the model.
    fn check_domain(&self, air: &AirData<f64>) -> Result<()> {
        match air.speed_of_sound {
            Some(_) => Ok(()),
            None => Err(Error::InvalidParameter {
                field: "speed_of_sound".into(),
                reason: "the Mach-dependent thrust needs an atmosphere, not a fixed density".into(),
            }),
        }
    }
}

/// The ISA temperature plus 20 K at the ISA pressure: `T = T_ISA(h) + 20`,
/// `rho = p_ISA(h) / (R T)`, `a = sqrt(1.4 R T)`.
struct HotDay;

impl Atmosphere for HotDay {
    fn ambient<D: Scalar>(&self, h: D) -> Ambient<D> {
        let t = atmosphere::temperature(h) + 20.0;
        let rho = atmosphere::pressure(h) / (t * R_AIR);
        Ambient::at(h, rho, (t * (1.4 * R_AIR)).sqrt())
    }

    fn check_altitude(&self, h: f64) -> Result<()> {
        atmosphere::check_altitude(h)
    }
}

fn report(label: &str, r: &TrimResult) {
    let a = r.air.speed_of_sound.unwrap_or(f64::NAN);
    let mach = r.airspeed / a;
    let air = AirData::new(
        Vector3::new(r.state[0], r.state[1], r.state[2]),
        Vector3::zeros(),
        Vector3::zeros(),
        r.controls,
        r.air,
    );
    println!(
        "{label}: h = {} m, rho = {:.12} kg/m^3, a = {:.12} m/s, mach = {:.12}, alpha = {:.9} rad, dT = {:.12}, thrust = {:.9} N",
        r.altitude,
        r.rho,
        a,
        mach,
        r.alpha,
        r.controls[0],
        MachProp::thrust(&air)
    );
}

fn main() -> Result<()> {
    let ac = NonlinearAircraft {
        name: "mach_prop".into(),
        mass: MassProperties::new(900.0, 1100.0, 1500.0, 2300.0, 0.0)?,
        geometry: Geometry {
            s: 15.0,
            b: 10.5,
            c: 1.45,
        },
        aero: MachProp {
            s: 15.0,
            b: 10.5,
            c: 1.45,
        },
        limits: ControlLimits::new([0.0, -0.35, -0.35, -0.35], [1.0, 0.35, 0.35, 0.35])?,
        g: 9.80665,
    };
    let opts = TrimOptions::default();
    let v = 100.0;
    for h in [0.0, 6000.0] {
        let r = trim(&ac, &FlightCondition::level(v, h), &opts)?;
        report("ISA", &r);
    }
    let r = trim_in(&ac, &FlightCondition::level(v, 3000.0), &opts, &HotDay)?;
    report("hot day", &r);
    // at a fixed density there is no Mach number: the model refuses
    let fixed = atmosphere::FixedDensity::new(1.0)?;
    match trim_in(&ac, &FlightCondition::level(v, 0.0), &opts, &fixed) {
        Ok(_) => println!("fixed density: trimmed (unexpected)"),
        Err(e) => println!("fixed density: no trim, {e}"),
    }
    Ok(())
}
