//! Stability derivatives extracted from the nonlinear trainer at a trim:
//! known entries against the model's own coefficients (bench README
//! formulas), and the round trip: the derivative aircraft built from the
//! table has the nonlinear model's A and B.

use flightlin::analysis::chapter::{
    decouples, project_lateral, project_longitudinal, ChapterScaling,
};
use flightlin::analysis::extract::{derivative_aircraft, derivative_table};
use flightlin::analysis::linearize::linearize_aircraft;
use flightlin::analysis::trim::{trim, FlightCondition, TrimOptions};
use flightlin::io::aircraft_file::buildup::load;
use nalgebra::SVector;

fn trainer() -> flightlin::aero::buildup::NonlinearAircraft<flightlin::aero::buildup::BuildUp> {
    load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/aircraft/trainer.toml"
    ))
    .unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn known_derivatives_of_the_trainer() {
    let ac = trainer();
    let t = trim(
        &ac,
        &FlightCondition::level(60.0, 1000.0),
        &TrimOptions::default(),
    )
    .unwrap();
    let d = derivative_table(&ac, &t);
    let a0 = t.alpha;
    // linear terms of trainer.json enter the coefficients directly (the
    // dynamic pressure is frozen at the trim): Cm = ... + Cmq qh + Cmde de
    for (name, want) in [
        ("Cm_de", -1.12),
        ("Cm_q", -12.4),
        ("Cl_p", -0.47),
        ("Cl_r", 0.096),
        ("Cl_da", -0.178),
        ("Cn_r", -0.099),
        ("Cn_dr", -0.0657),
        ("CY_dr", 0.187),
        ("CY_p", -0.037),
        // alpha-dot = (U W' - W U') / (U^2 + W^2): the alphadot argument
        // c W'/(2 V^2) gives adh = cos(alpha0) x argument, and U' gives
        // adh = -sin(alpha0) x (c U'/(2 V^2)) at zero sideslip
        ("Cm_alphadot", -7.27 * a0.cos()),
        ("Cm_udot", 7.27 * a0.sin()),
    ] {
        let got = d.get(name).unwrap();
        assert!(rel(got, want) < 1e-12, "{name}: {got} vs {want}");
    }
    // thrust dT Tmax rho/1.225 along x: CX_dT = Tmax (rho/1.225) / (qbar S)
    let qs = 0.5 * t.rho * 60.0f64.powi(2) * 16.2;
    assert!(rel(d.get("CX_dT").unwrap(), 2500.0 * t.rho / 1.225 / qs) < 1e-12);
    // level flight is symmetric: no lateral derivative of a longitudinal
    // coefficient
    assert!(d.off_chessboard().is_empty(), "{:?}", d.off_chessboard());
}

#[test]
fn derivative_aircraft_round_trip_reproduces_a_and_b() {
    let ac = trainer();
    for cond in [
        FlightCondition::level(60.0, 1000.0),
        FlightCondition::level(35.0, 0.0),
        FlightCondition::climb(50.0, 2000.0, 0.08),
        FlightCondition::turn_rate(60.0, 1000.0, 0.1),
        FlightCondition::pull_up(60.0, 1000.0, 2.0),
        FlightCondition::sideslip(60.0, 500.0, 0.05),
    ] {
        let t = trim(&ac, &cond, &TrimOptions::default()).unwrap();
        let nl = t.linearize(&ac).unwrap();
        let da = derivative_aircraft(&ac, &t).unwrap();
        let lin = linearize_aircraft(&da.rigid_aircraft(), &da.reference.x0(), &SVector::zeros())
            .unwrap();
        let scale_a = nl.a.abs().max();
        let scale_b = nl.b.abs().max();
        assert!(
            (nl.a - lin.a).abs().max() < 1e-11 * scale_a,
            "{cond:?}: A\n{}\n{}",
            nl.a,
            lin.a
        );
        assert!((nl.b - lin.b).abs().max() < 1e-11 * scale_b, "{cond:?}: B");
        // and the chapter forms where the trim decouples
        let sc = ChapterScaling::of(&da);
        if decouples(&lin, &sc) {
            let lon = project_longitudinal(&lin, &sc).unwrap();
            let lat = project_lateral(&lin, &sc).unwrap();
            assert!(lon.a.iter().all(|x| x.is_finite()) && lat.a.iter().all(|x| x.is_finite()));
        }
    }
}
