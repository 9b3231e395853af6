//! Air data with altitude and speed of sound, and trims in an atmosphere of
//! one's own or at a fixed density (`trim_in`, `Atmosphere`,
//! `FixedDensity`): the ISA default is the old `trim` bit for bit; a user
//! atmosphere trims at its own density (the same trim as at that density
//! fixed); the air data a model sees carry the altitude and speed of sound
//! of the atmosphere, and none at a fixed density.

use flightlin::aero::buildup::{BuildUp, ControlLimits, ModelChecks, NonlinearAircraft};
use flightlin::analysis::trim::{
    tangent, tangent_in, trim, trim_general, trim_general_in, trim_in, FlightCondition,
    GeneralTrim, Parameter, TrimOptions, TrimResult, TrimVariable,
};
use flightlin::io::aircraft_file::buildup::load;
use flightlin::model::aerodynamics::{Actions, AeroModel, AirData, Ambient};
use flightlin::model::atmosphere::{self, Atmosphere, FixedDensity, Isa, R_AIR};
use flightlin::model::scalar::{lift, Scalar};
use flightlin::Error;
use nalgebra::Vector3;

fn trainer() -> NonlinearAircraft<BuildUp> {
    load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/aircraft/trainer.toml"
    ))
    .unwrap()
}

/// An exponential atmosphere: `rho = 1.2 exp(-h / 9000)`, 260 K throughout.
struct Exponential;

impl Atmosphere for Exponential {
    fn ambient<D: Scalar>(&self, h: D) -> Ambient<D> {
        let rho = (h * (-1.0 / 9000.0)).exp() * 1.2;
        Ambient::at(h, rho, lift::<D>((1.4 * R_AIR * 260.0f64).sqrt()))
    }
}

fn conditions() -> [FlightCondition; 5] {
    [
        FlightCondition::level(60.0, 1000.0),
        FlightCondition::turn_rate(60.0, 1000.0, 0.1),
        FlightCondition::climb(70.0, 11_000.0, -0.05),
        FlightCondition::pull_up(60.0, 1000.0, 1.5),
        FlightCondition::sideslip(50.0, 3000.0, 0.05),
    ]
}

fn assert_same_bits(a: &TrimResult, b: &TrimResult) {
    assert_eq!(a, b);
    for (x, y) in a.state.iter().zip(b.state.iter()) {
        assert_eq!(x.to_bits(), y.to_bits());
    }
}

#[test]
fn isa_default_is_trim_in_the_isa_bit_for_bit() {
    let ac = trainer();
    let o = TrimOptions::default();
    for c in conditions() {
        let a = trim(&ac, &c, &o).unwrap();
        let b = trim_in(&ac, &c, &o, &Isa).unwrap();
        assert_same_bits(&a, &b);
        assert_eq!(a.rho.to_bits(), atmosphere::density(c.altitude).to_bits());
        assert_eq!(a.air.altitude, Some(c.altitude));
        assert_eq!(
            a.air.speed_of_sound,
            Some(atmosphere::speed_of_sound(c.altitude))
        );
        let ta = tangent(&ac, &a, Parameter::Altitude).unwrap();
        let tb = tangent_in(&ac, &b, Parameter::Altitude, &Isa).unwrap();
        assert_eq!(ta, tb);
    }
    // the tropopause note stays
    let r = trim(&ac, &conditions()[2], &o).unwrap();
    assert_eq!(r.altitude, 11_000.0);
    assert!(
        r.one_sided.iter().any(|s| s.contains("tropopause")),
        "{:?}",
        r.one_sided
    );
}

#[test]
fn a_user_atmosphere_trims_at_its_own_density() {
    let ac = trainer();
    let o = TrimOptions::default();
    for c in conditions() {
        let own = trim_in(&ac, &c, &o, &Exponential).unwrap();
        let rho = 1.2 * (-c.altitude / 9000.0).exp();
        assert!((own.rho - rho).abs() <= 1e-15 * rho, "{} {rho}", own.rho);
        let fixed = trim_in(&ac, &c, &o, &FixedDensity::new(rho).unwrap()).unwrap();
        assert_eq!(fixed.rho, own.rho);
        assert_eq!(fixed.air.altitude, None);
        assert_eq!(fixed.air.speed_of_sound, None);
        assert_eq!(own.air.altitude, Some(c.altitude));
        // the trainer's build-up reads only the density: the same trim to
        // rounding
        for (a, b) in own.state.iter().zip(fixed.state.iter()) {
            assert!((a - b).abs() <= 1e-12 * (1.0 + b.abs()), "{a} {b}");
        }
        for (a, b) in own.controls.iter().zip(fixed.controls.iter()) {
            assert!((a - b).abs() <= 1e-12, "{a} {b}");
        }
        // and not the ISA trim (a different density)
        let isa = trim(&ac, &c, &o).unwrap();
        assert!((isa.controls[0] - own.controls[0]).abs() > 1e-6);
        // the exponential atmosphere has no tropopause note
        assert!(!own.one_sided.iter().any(|s| s.contains("tropopause")));
    }
}

/// A sweep in a user atmosphere: each point is the trim in that atmosphere
/// (the trainer's trims at the exponential atmosphere's densities), the
/// ISA sweep is `sweep_in` with `Isa` bit for bit, and the two differ.
#[test]
fn a_sweep_runs_in_a_user_atmosphere() {
    use flightlin::analysis::sweep::{sweep, sweep_in, Range, SweepPoint};
    let ac = trainer();
    let speeds = Range {
        start: 50.0,
        stop: 80.0,
        count: 3,
    };
    let alts = Range {
        start: 0.0,
        stop: 6000.0,
        count: 4,
    };
    let collect = |atm: Option<&Exponential>, warm: bool| {
        let mut all: Vec<SweepPoint> = Vec::new();
        let sink = |part: &[SweepPoint]| {
            all.extend_from_slice(part);
            Ok(())
        };
        let n = match atm {
            Some(a) => sweep_in(&ac, &speeds, &alts, warm, 2, a, sink),
            None => sweep_in(&ac, &speeds, &alts, warm, 2, &Isa, sink),
        }
        .unwrap();
        assert_eq!(n, 12);
        all
    };
    let mut isa = Vec::new();
    sweep(&ac, &speeds, &alts, true, 2, |part: &[SweepPoint]| {
        isa.extend_from_slice(part);
        Ok(())
    })
    .unwrap();
    assert_eq!(format!("{isa:?}"), format!("{:?}", collect(None, true)));
    for warm in [true, false] {
        let own = collect(Some(&Exponential), warm);
        for (p, q) in own.iter().zip(isa.iter()) {
            let r = p.result.as_ref().unwrap();
            let c = FlightCondition::level(p.speed, p.altitude);
            let t = trim_in(&ac, &c, &TrimOptions::default(), &Exponential).unwrap();
            assert!(
                (r.alpha - t.alpha).abs() <= 1e-10,
                "{} {}",
                r.alpha,
                t.alpha
            );
            assert!((r.dt - t.controls[0]).abs() <= 1e-10);
            // the ISA and the exponential densities differ (1.225 and 1.2
            // kg/m^3 at sea level)
            let s = q.result.as_ref().unwrap();
            assert!((r.dt - s.dt).abs() > 1e-6, "{} {}", r.dt, s.dt);
        }
    }
}

#[test]
fn the_altitude_tangent_follows_the_atmosphere() {
    let ac = trainer();
    let o = TrimOptions::default();
    let c = FlightCondition::level(60.0, 2000.0);
    let r = trim_in(&ac, &c, &o, &Exponential).unwrap();
    let t = tangent_in(&ac, &r, Parameter::Altitude, &Exponential).unwrap();
    // against central differences of the trims in the same atmosphere
    let h = 1.0;
    let up = trim_in(
        &ac,
        &FlightCondition::level(60.0, 2000.0 + h),
        &o,
        &Exponential,
    )
    .unwrap();
    let dn = trim_in(
        &ac,
        &FlightCondition::level(60.0, 2000.0 - h),
        &o,
        &Exponential,
    )
    .unwrap();
    for i in 0..4 {
        let fd = (up.controls[i] - dn.controls[i]) / (2.0 * h);
        assert!(
            (t.controls[i] - fd).abs() <= 1e-7 * (1.0 + fd.abs()),
            "{i}: {} {fd}",
            t.controls[i]
        );
    }
    // at a fixed density the altitude is no parameter
    let f = trim_in(&ac, &c, &o, &FixedDensity::new(1.0).unwrap()).unwrap();
    assert!(matches!(
        tangent_in(&ac, &f, Parameter::Altitude, &Isa),
        Err(Error::InvalidParameter { .. })
    ));
}

#[test]
fn general_trim_in_an_atmosphere() {
    let ac = trainer();
    let o = TrimOptions::default();
    let w2 = trim(&ac, &FlightCondition::level(60.0, 1000.0), &o).unwrap();
    let spec = GeneralTrim {
        altitude: 1000.0,
        gamma: 0.0,
        point: w2.point,
        free: [TrimVariable::Alpha, TrimVariable::De, TrimVariable::DT],
        constraints: [
            flightlin::analysis::trim::Constraint::Dynamics(0),
            flightlin::analysis::trim::Constraint::Dynamics(2),
            flightlin::analysis::trim::Constraint::Dynamics(4),
        ],
    };
    let a = trim_general(&ac, &spec, &o).unwrap();
    let b = trim_general_in(&ac, &spec, &o, &Isa).unwrap();
    assert_eq!(a, b);
    let rho = 1.2 * (-1000.0f64 / 9000.0).exp();
    let e = trim_general_in(&ac, &spec, &o, &Exponential).unwrap();
    let f = trim_general_in(&ac, &spec, &o, &FixedDensity::new(rho).unwrap()).unwrap();
    assert!((e.controls[0] - f.controls[0]).abs() < 1e-12);
}

#[test]
fn fixed_density_is_validated_with_a_typed_error() {
    for bad in [f64::NAN, f64::INFINITY, -1.0, 0.0, 1e-6, 2.5] {
        match FixedDensity::new(bad) {
            Err(Error::OutOfRange { field, .. }) => assert_eq!(field, "density"),
            other => panic!("{bad}: {other:?}"),
        }
    }
    assert_eq!(FixedDensity::new(0.5).unwrap().rho(), 0.5);
    // a fixed density accepts any finite altitude, the ISA only 0..20 km
    let ac = trainer();
    let c = FlightCondition::level(60.0, 25_000.0);
    assert!(trim(&ac, &c, &TrimOptions::default()).is_err());
    let r = trim_in(
        &ac,
        &c,
        &TrimOptions::default(),
        &FixedDensity::new(1.0).unwrap(),
    )
    .unwrap();
    assert_eq!(r.altitude, 25_000.0);
    assert_eq!(r.rho, 1.0);
}

/// A model that returns a force equal to the altitude and the Mach number it
/// is given (and zero when it has none), for checking the air data.
struct Probe;

impl AeroModel for Probe {
    fn actions<D: Scalar>(&self, air: &AirData<D>) -> Actions<D> {
        let mut a = Actions::zero();
        a.force[0] = air.altitude.unwrap_or(D::zero());
        a.force[1] = air.mach().unwrap_or(D::zero());
        a.force[2] = air.rho;
        a
    }
}

impl ModelChecks for Probe {}

#[test]
fn air_data_carry_the_altitude_and_mach_of_the_aircraft() {
    let ac = trainer();
    let probe = NonlinearAircraft {
        name: "probe".into(),
        mass: ac.mass,
        geometry: ac.geometry,
        aero: Probe,
        limits: ControlLimits::new([0.0; 4], [1.0; 4]).unwrap(),
        g: 9.80665,
    };
    let x = flightlin::model::equations::StateVector::from_column_slice(&[
        60.0, 0.0, 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ]);
    let xd = flightlin::model::equations::StateVector::zeros();
    let u = nalgebra::SVector::<f64, 4>::zeros();
    let speed = (60.0f64 * 60.0 + 25.0).sqrt();
    let rigid = probe.at_altitude(5000.0).unwrap();
    let f = flightlin::model::equations::residual(&rigid, &xd, &x, &u);
    assert_eq!(-f[0], 5000.0);
    let mach = speed / (1.4 * R_AIR * (288.15 - 0.0065 * 5000.0)).sqrt();
    assert!((-f[1] - mach).abs() < 1e-15, "{} {mach}", -f[1]);
    let rigid = probe.at_density(1.0);
    let f = flightlin::model::equations::residual(&rigid, &xd, &x, &u);
    // row Z = -Z_a - m g at zero attitude
    assert_eq!((f[0], f[1]), (0.0, 0.0));
    assert!((-f[2] - ac.mass.m * 9.80665 - 1.0).abs() < 1e-9, "{}", f[2]);
    // the constructor and the accessors
    let air = AirData::new(
        Vector3::new(3.0, 0.0, 4.0),
        Vector3::zeros(),
        Vector3::zeros(),
        u,
        Ambient::at(100.0, 1.2, 340.0),
    );
    assert_eq!(air.airspeed(), 5.0);
    assert_eq!(air.mach(), Some(5.0 / 340.0));
    assert_eq!(air.ambient(), Ambient::at(100.0, 1.2, 340.0));
    let air = AirData::new(
        Vector3::new(3.0, 0.0, 4.0),
        Vector3::zeros(),
        Vector3::zeros(),
        u,
        Ambient::density(1.2),
    );
    assert_eq!(air.mach(), None);
}

/// In the 12-state model the altitude is a state: the air data's altitude
/// carries its derivative (the probe's X force is the altitude, so
/// `dX/d(down) = -1`, and the residual row `X` = `-X_a` gives `+1`).
#[test]
fn the_twelve_state_model_differentiates_the_altitude() {
    use flightlin::analysis::linearize::jacobians;
    use flightlin::analysis::position::{state12, Positioned, DOWN};
    let ac = trainer();
    let probe = NonlinearAircraft {
        name: "probe".into(),
        mass: ac.mass,
        geometry: ac.geometry,
        aero: Probe,
        limits: ControlLimits::new([0.0; 4], [1.0; 4]).unwrap(),
        g: 9.80665,
    };
    let x9 = flightlin::model::equations::StateVector::from_column_slice(&[
        60.0, 0.0, 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ]);
    let x = state12(&x9, 0.0, 0.0, 2000.0);
    let xd = nalgebra::SVector::<f64, 12>::zeros();
    let u = nalgebra::SVector::<f64, 4>::zeros();
    let (_, k, _) = jacobians(&Positioned { aircraft: &probe }, &xd, &x, &u);
    assert_eq!(k[(0, DOWN)], 1.0);
    // Mach = V / a(h): d(-row Y)/dh = -V a'(h) / a^2, by hand in the troposphere
    let speed = (60.0f64 * 60.0 + 25.0).sqrt();
    let t = 288.15 - 0.0065 * 2000.0;
    let a = (1.4 * R_AIR * t).sqrt();
    let da_dh = -0.0065 * 1.4 * R_AIR / (2.0 * a);
    let dmach_dh = -speed * da_dh / (a * a);
    // row Y = ... - Y_a, d/d(down) = -d/dh, so K[Y][down] = dmach/dh
    assert!(
        (k[(1, DOWN)] - dmach_dh).abs() < 1e-15,
        "{} {dmach_dh}",
        k[(1, DOWN)]
    );
}
