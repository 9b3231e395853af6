//! Handling-quality levels against the MIL-F-8785C limits, with modes built
//! from chosen eigenvalues (the limits are the independent expected values).

use flightlin::analysis::handling::*;
use flightlin::analysis::modes::{characteristics, Mode};

fn mode(name: &str, re: f64, im: f64) -> Mode {
    let (wn, zeta, period, t_half) = characteristics(re, im);
    Mode {
        name: name.into(),
        eigenvalue: (re, im),
        wn,
        zeta,
        period,
        t_half,
        normalized_on: "theta",
        shape: vec![],
    }
}

fn zeta_mode(name: &str, zeta: f64, wn: f64) -> Mode {
    mode(name, -zeta * wn, wn * (1.0 - zeta * zeta).max(0.0).sqrt())
}

#[test]
fn short_period_damping_levels_category_a() {
    for (z, lvl) in [(0.5, 1), (0.99, 1), (0.3, 2), (0.2, 3), (0.1, 4)] {
        let c = longitudinal(&[zeta_mode("short period", z, 3.0)], None, Category::A);
        assert_eq!(c[0].level, lvl, "zeta {z}");
    }
    // overdamped: two real roots -1 and -9, wn = 3, zeta = 10/6 = 1.67 ->
    // above the Level 1 band (1.30), inside Level 2 (2.00)
    let c = longitudinal(
        &[
            mode("short period (aperiodic)", -1.0, 0.0),
            mode("short period (aperiodic)", -9.0, 0.0),
        ],
        None,
        Category::A,
    );
    assert!((c[0].value - 10.0 / 6.0).abs() < 1e-12);
    assert_eq!(c[0].level, 2);
    // Category B is wider at the top
    let c = longitudinal(&[zeta_mode("short period", 0.32, 3.0)], None, Category::B);
    assert_eq!(c[0].level, 1);
}

#[test]
fn phugoid_levels() {
    assert_eq!(
        longitudinal(&[zeta_mode("phugoid", 0.08, 0.2)], None, Category::B)[0].level,
        1
    );
    assert_eq!(
        longitudinal(&[zeta_mode("phugoid", 0.01, 0.2)], None, Category::B)[0].level,
        2
    );
    // unstable with time to double ln2/0.01 = 69 s >= 55 s: Level 3
    assert_eq!(
        longitudinal(&[mode("phugoid", 0.01, 0.2)], None, Category::B)[0].level,
        3
    );
    assert_eq!(
        longitudinal(&[mode("phugoid", 0.05, 0.2)], None, Category::B)[0].level,
        4
    );
}

#[test]
fn cap_levels() {
    // wn = 3 rad/s, n/alpha = 5 g/rad: CAP = 1.8, Level 1 in every category
    let c = longitudinal(
        &[zeta_mode("short period", 0.5, 3.0)],
        Some(5.0),
        Category::A,
    );
    let cap = c
        .iter()
        .find(|c| c.name == "control anticipation parameter")
        .unwrap();
    assert!((cap.value - 1.8).abs() < 1e-12);
    assert_eq!(cap.level, 1);
    // CAP = 0.2: Level 2 in A (0.16..0.28), Level 1 in B (>= 0.085)
    let m = [zeta_mode("short period", 0.5, 1.0)];
    let a = longitudinal(&m, Some(5.0), Category::A);
    let b = longitudinal(&m, Some(5.0), Category::B);
    assert_eq!(a[1].level, 2);
    assert_eq!(b[1].level, 1);
}

#[test]
fn lateral_levels_class_i() {
    let modes = [
        zeta_mode("dutch roll", 0.2, 2.4),
        mode("roll", -8.4, 0.0),
        mode("spiral", -0.008, 0.0),
    ];
    let c = lateral(&modes, AircraftClass::I, Category::A);
    for x in &c {
        assert_eq!(x.level, 1, "{x:?}");
    }
    // slow roll: tau = 2 s -> Level 3 for Class I, Category A (L2 <= 1.4)
    let c = lateral(&[mode("roll", -0.5, 0.0)], AircraftClass::I, Category::A);
    assert_eq!(c[0].level, 3);
    // ... and Level 2 for Class III (L2 <= 3.0)
    let c = lateral(&[mode("roll", -0.5, 0.0)], AircraftClass::III, Category::A);
    assert_eq!(c[0].level, 2);
    // unstable spiral doubling in 10 s: Level 2 (>= 8, < 12)
    let c = lateral(
        &[mode("spiral", std::f64::consts::LN_2 / 10.0, 0.0)],
        AircraftClass::I,
        Category::A,
    );
    assert_eq!(c[0].level, 2);
    // weakly damped Dutch roll zeta 0.05 at 1 rad/s: zeta*wn = 0.05 -> Level 2
    let c = lateral(
        &[zeta_mode("dutch roll", 0.05, 1.0)],
        AircraftClass::I,
        Category::B,
    );
    assert_eq!(c[0].level, 2);
}
