//! The ISA model of `flightlin::model::atmosphere` against published values, its
//! continuity at the tropopause, and its dual-number derivative against
//! finite differences (one-sided at 11 km).

use flightlin::model::atmosphere::*;
use flightlin::Error;
use num_dual::Dual64;
use proptest::prelude::*;

fn d_density(h: f64) -> f64 {
    density(Dual64::from_re(h).derivative()).eps
}

/// U.S. Standard Atmosphere, 1976 (NOAA-S/T 76-1562), Table I: density
/// (kg/m^3) at geometric altitude z (m). The model's altitude is
/// geopotential (as the ISA and the bench formulas), so each table altitude
/// is converted with H = r0 z / (r0 + z), r0 = 6356766 m (USSA 1976 eq. 18).
/// (Without the conversion the 15 km value is 0.56 % off: the geometric and
/// geopotential altitudes differ by 35 m there.)
///
/// Tolerance 5e-5 relative: the tables give 5 significant digits (half a
/// unit of the last digit is 4.5e-5 of 1.1117), and the exponent 4.25588 of
/// the bench formula rounds USSA's g0 M0 / (R* L) - 1 = 4.255876 (a
/// relative effect below 1e-6 up to 11 km).
const USSA_GEOMETRIC: [(f64, f64); 4] = [
    (1000.0, 1.1117),
    (5000.0, 0.73643),
    (15000.0, 0.19476),
    (20000.0, 0.088910),
];

#[test]
fn density_matches_the_us_standard_atmosphere_1976() {
    for (z, rho) in USSA_GEOMETRIC {
        let h = geopotential_altitude(z);
        let got: f64 = density(h);
        assert!(
            ((got - rho) / rho).abs() < 5e-5,
            "z = {z} m (H = {h:.1} m): {got} vs {rho}"
        );
    }
    // The tropopause, geopotential 11000 m (Table I lists it at
    // H = 11.000 km): 0.36392 kg/m^3, 216.65 K.
    let got: f64 = density(11_000.0);
    assert!(((got - 0.36392) / 0.36392).abs() < 5e-5, "{got}");
    let t: f64 = temperature(11_000.0);
    assert!((t - 216.65).abs() < 1e-9);
    // Sea level: 1.225 kg/m^3, 288.15 K, 101325 Pa, 340.29 m/s.
    assert_eq!(density::<f64>(0.0), 1.225);
    assert_eq!(temperature::<f64>(0.0), 288.15);
    assert!((pressure::<f64>(0.0) - 101_325.0).abs() < 0.5);
    assert!((speed_of_sound::<f64>(0.0) - 340.29).abs() < 0.01);
}

#[test]
fn troposphere_is_exactly_the_bench_formula() {
    for h in [0.0, 500.0, 1000.0, 2345.6, 4000.0, 8000.0, 11_000.0] {
        let t = 288.15 - 0.0065 * h;
        let rho = 1.225 * (t / 288.15f64).powf(4.25588);
        let got: f64 = density(h);
        assert!(((got - rho) / rho).abs() < 4e-16, "{h}: {got} vs {rho}");
        assert_eq!(temperature::<f64>(h), t);
    }
}

#[test]
fn continuous_at_the_tropopause_with_a_one_sided_derivative() {
    let below: f64 = density(11_000.0);
    let above: f64 = density(11_000.0 + 1e-9);
    assert!(((above - below) / below).abs() < 1e-12);
    assert_eq!(rho11(), below);
    // At exactly 11000 m the derivative is the tropospheric one (from below):
    // d rho / dh = -4.25588 * 0.0065 / T * rho.
    let tropo = -DENSITY_EXPONENT * LAPSE_RATE / T11 * below;
    let iso = -G0 / (R_AIR * T11) * below;
    assert!(((d_density(11_000.0) - tropo) / tropo).abs() < 1e-13);
    assert!(((d_density(11_000.0 + 1e-9) - iso) / iso).abs() < 1e-9);
    // and the two sides differ (the kink is real): about 23 %
    assert!(((iso - tropo) / tropo).abs() > 0.2);
    // a backward difference at 11 km agrees with the dual number, a forward
    // one does not
    let h = 1e-3;
    let back = (density(11_000.0) - density(11_000.0 - h)) / h;
    let fwd = (density(11_000.0 + h) - density(11_000.0)) / h;
    assert!(((back - tropo) / tropo).abs() < 1e-5);
    assert!(((fwd - tropo) / tropo).abs() > 0.2);
    assert!(on_kink(11_000.0) && !on_kink(10_999.0));
}

#[test]
fn altitude_outside_the_table_is_a_typed_error() {
    for h in [
        -0.1,
        20_000.1,
        1e6,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ] {
        match check_altitude(h) {
            Err(Error::OutOfRange { field, .. }) => assert_eq!(field, "altitude"),
            other => panic!("{h}: {other:?}"),
        }
        assert!(density_checked(h).is_err());
    }
    for h in [0.0, 11_000.0, 20_000.0] {
        assert!(check_altitude(h).is_ok());
        assert_eq!(density_checked(h).unwrap(), density::<f64>(h));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Dual-number derivative against central differences (step 1 cm:
    /// truncation ~ (1e-2)^2 / (6 H^2) ~ 1e-13 with scale height H ~ 8 km,
    /// rounding ~ 1e-16 / 1e-2), away from the kink.
    #[test]
    fn derivative_matches_finite_differences(h in 0.01f64..19_999.99) {
        prop_assume!((h - TROPOPAUSE).abs() > 0.1);
        let step = 1e-2;
        let fd = (density(h + step) - density(h - step)) / (2.0 * step);
        let ex = d_density(h);
        prop_assert!(((fd - ex) / ex).abs() < 1e-9, "{h}: {ex:e} vs {fd:e}");
        let tf = (temperature(h + step) - temperature(h - step)) / (2.0 * step);
        let te = temperature(Dual64::from_re(h).derivative()).eps;
        prop_assert!((tf - te).abs() < 1e-9);
        prop_assert!(ex < 0.0);
        // the value part of the dual evaluation is the f64 evaluation (to an
        // ulp or two: num-dual forms x^n as x^(n-3) x x x)
        let re = density(Dual64::from_re(h).derivative()).re;
        prop_assert!(((re - density::<f64>(h)) / re).abs() < 1e-15);
    }
}
