//! The text views for people and the error messages
//! that say what is wrong: numbers by `flightlin::text::human`
//! (6 significant digits, fixed-point from 1e-4 to below 1e6), angles in
//! degrees beside radians, a unit on every value; error messages with
//! compact numbers naming the bound violated; the JSON unchanged and
//! lossless.

use flightlin::text::{compact, human, human_angle, human_digits};
use std::process::Command;

fn run(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_flightlin"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// Values rounded by hand to 6 significant digits.
#[test]
fn human_numbers_by_hand() {
    // significant digits 1 5 3 2 8 2 | 7 5 5 ...: the seventh, 7, rounds
    // the sixth up: 0.0153283
    assert_eq!(human(0.015328275558), "0.0153283");
    // 59.9929|5145706223 -> 59.9930, trailing zero removed
    assert_eq!(human(59.99295145706223), "59.993");
    assert_eq!(human(60.0), "60");
    assert_eq!(human(0.0), "0");
    assert_eq!(human(-0.0), "0");
    assert_eq!(human(1e-4), "0.0001");
    // below 1e-4: compact scientific, no '+', no leading zero in the exponent
    assert_eq!(human(-1.234567e-7), "-1.23457e-7");
    assert_eq!(human(3.643e-15), "3.643e-15");
    // 123456.7 -> 123457 (fixed below 1e6); 999999.7 rounds to 1.00000e6
    assert_eq!(human(123456.7), "123457");
    assert_eq!(human(999999.7), "1e6");
    assert_eq!(human(2.5e6), "2.5e6");
    assert_eq!(human(f64::INFINITY), "inf");
    assert_eq!(human(f64::NAN), "NaN");
    assert_eq!(human_digits(2.22063, 4), "2.221");
    assert_eq!(human_digits(-0.00012345, 3), "-0.000123");
    // 0.015328275558 rad * 57.29577951 deg/rad = 0.8782454975 deg
    assert_eq!(human_angle(0.015328275558), "0.878245 deg (0.0153283 rad)");
    assert_eq!(
        human_angle(std::f64::consts::FRAC_PI_6),
        "30 deg (0.523599 rad)"
    );
}

#[test]
fn compact_numbers_of_error_messages() {
    assert_eq!(compact(1e308), "1e308");
    assert_eq!(compact(-1e9), "-1e9");
    assert_eq!(compact(60.0), "60");
    assert_eq!(compact(0.001), "0.001");
    assert_eq!(compact(1.5e-7), "1.5e-7");
    assert_eq!(compact(f64::NEG_INFINITY), "-inf");
    // lossless: the shortest decimal that reads back to the same bits
    for x in [
        0.1 + 0.2,
        1.0 / 3.0,
        6.02214076e23,
        -2.2250738585072014e-308,
    ] {
        assert_eq!(compact(x).parse::<f64>().unwrap().to_bits(), x.to_bits());
    }
}

/// The trim view of the trainer at 60 m/s, 1000 m: the state, controls and
/// reference in fixed point, angles in degrees beside radians, a unit on
/// every value. The lossless values (from the JSON, also the README's
/// bench W2 values) are U = 59.99295145706223 m/s, W = 0.9196605192000893
/// m/s, theta = alpha = 0.01532827555808266 rad, dT = 0.4710302326921392,
/// de = 0.02736584991925855 rad; rounded by hand: 59.993, 0.919661,
/// 0.0153283 rad = 0.878245 deg (0.0153282755 * 57.2957795 = 0.8782455),
/// 0.47103, 0.0273658 rad = 1.56795 deg (0.0273658499 * 57.2957795 =
/// 1.5679477).
#[test]
fn trim_text_view_of_the_trainer() {
    let (code, out, err) = run(&[
        "trim",
        "aircraft/trainer.toml",
        "--speed",
        "60",
        "--altitude",
        "1000",
    ]);
    assert_eq!(code, 0, "{err}");
    for line in [
        "Condition: straight and level, V = 60 m/s, h = 1000 m",
        "Altitude 1000 m, rho = 1.11164 kg/m^3",
        "  U      = 59.993 m/s",
        "  V      = 0 m/s",
        "  W      = 0.919661 m/s",
        "  q      = 0 rad/s",
        "  phi    = 0 deg (0 rad)",
        "  theta  = 0.878245 deg (0.0153283 rad)",
        "  alpha  = 0.878245 deg (0.0153283 rad)",
        "  Va     = 60 m/s (airspeed)",
        "  dT     = 0.47103 1 (throttle fraction)",
        "  de     = 1.56795 deg (0.0273658 rad)",
    ] {
        assert!(out.lines().any(|l| l == line), "no line {line:?} in\n{out}");
    }
    assert!(
        out.contains("theta0 = 0.878245 deg (0.0153283 rad)"),
        "{out}"
    );
    // no lossless 16-digit mantissas left in the view
    assert!(!out.contains("5.999295145706223e1"), "{out}");
    assert!(!out.contains("1.532827555808266e-2"), "{out}");
    // every value of the state, controls and residuals carries a unit
    let mut section = "";
    for l in out.lines() {
        if l.ends_with(':') && !l.starts_with(' ') {
            section = l;
            continue;
        }
        if l.starts_with("  ") && ["State:", "Controls:", "Residuals (scaled):"].contains(&section)
        {
            let last = l.split_whitespace().last().unwrap_or("");
            let has_unit = last.contains("m/s")
                || last.contains("rad")
                || last.contains("fraction)")
                || last == "(airspeed)";
            assert!(has_unit, "no unit on {l:?}");
        }
    }
}

/// The known bug: 1e308 m/s overflowed to inf inside the check, which then
/// said the model "needs an airspeed of at least 0.001 m/s".
#[test]
fn speed_1e308_is_named_too_large() {
    let (code, out, err) = run(&[
        "trim",
        "aircraft/trainer.toml",
        "--speed",
        "1e308",
        "--altitude",
        "0",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty(), "{out}");
    assert!(err.contains("`--speed (airspeed)` = 1e308"), "{err}");
    assert!(err.contains("too large"), "{err}");
    assert!(err.contains("at most 1e150 m/s"), "{err}");
    assert!(!err.contains("at least"), "{err}");
    // compact: no run of 20 digits (1e308 in full has 309)
    assert!(
        !err.as_bytes()
            .windows(20)
            .any(|w| w.iter().all(u8::is_ascii_digit)),
        "{err}"
    );
    // the library check says the same
    use flightlin::aero::buildup::{check_air_data, MAX_AIRSPEED};
    match check_air_data(&nalgebra::Vector3::new(1e308, 0.0, 1e308)) {
        Err(flightlin::Error::OutOfRange { field, reason, .. }) => {
            assert_eq!(field, "airspeed");
            assert!(reason.contains("at most"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    assert!(check_air_data(&nalgebra::Vector3::new(MAX_AIRSPEED / 2.0, 0.0, 0.0)).is_ok());
    match check_air_data(&nalgebra::Vector3::new(f64::INFINITY, 0.0, 0.0)) {
        Err(flightlin::Error::OutOfRange { reason, .. }) => {
            assert!(reason.contains("not finite"), "{reason}")
        }
        other => panic!("{other:?}"),
    }
}

/// Range messages say which bound the value violates.
#[test]
fn range_messages_name_their_bound() {
    for (args, words) in [
        (
            vec!["--speed", "60", "--gamma", "2"],
            vec!["`--gamma (gamma)` = 2", "too large", "less than pi/2"],
        ),
        (
            vec!["--speed", "60", "--bank", "-1.6"],
            vec!["`--bank (bank)` = -1.6", "too small", "greater than -pi/2"],
        ),
        (
            vec!["--speed", "60", "--altitude", "25000"],
            vec!["25000", "too high", "at most 20000 m"],
        ),
        (
            vec!["--speed", "60", "--altitude", "-1e9"],
            vec!["-1e9", "too low", "at least 0 m"],
        ),
        (
            vec!["--speed", "-10"],
            vec!["= -10", "too small", "greater than 0 m/s"],
        ),
        (
            vec!["--speed", "60", "--load-factor", "0.5"],
            vec!["= 0.5", "too small", "at least 1"],
        ),
        (vec!["--speed", "inf"], vec!["= inf", "not finite"]),
    ] {
        let mut a = vec!["trim", "aircraft/trainer.toml"];
        a.extend(args.iter());
        let (code, out, err) = run(&a);
        assert_eq!(code, 2, "{a:?}: {err}");
        assert!(out.is_empty(), "{out}");
        for w in words {
            assert!(err.contains(w), "{a:?}: no {w:?} in {err}");
        }
    }
    // a sweep range ending above the largest airspeed names the end
    let (code, _, err) = run(&[
        "sweep",
        "aircraft/trainer.toml",
        "--speed",
        "40:1e300:2",
        "--altitude",
        "0",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("ends at 1e300 m/s"), "{err}");
    assert!(err.contains("at most"), "{err}");
}

/// The JSON of each kind of command is the library's own serialization of
/// its f64 values (lossless: serde_json writes the shortest round-trip
/// decimal), and a value read back from the text has the library's bits.
#[test]
fn json_stays_lossless() {
    use flightlin::analysis::trim::{trim, FlightCondition, TrimOptions};
    let ac = flightlin::io::aircraft_file::buildup::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/aircraft/trainer.toml"
    )))
    .unwrap();
    let t = trim(
        &ac,
        &FlightCondition::level(60.0, 1000.0),
        &TrimOptions::default(),
    )
    .unwrap();
    let (code, out, err) = run(&[
        "trim",
        "aircraft/trainer.toml",
        "--speed",
        "60",
        "--altitude",
        "1000",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        out,
        format!(
            "{}\n",
            flightlin::cli::flight::trim_json(
                &flightlin::aero::buildup::NonlinearAircraft::<
                    flightlin::aero::flight_model::FlightModel,
                >::from(ac.clone()),
                &t
            )
        )
    );
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let theta = v["state"]["theta"].to_string();
    assert_eq!(
        theta.parse::<f64>().unwrap().to_bits(),
        t.state[flightlin::model::equations::state::THETA].to_bits(),
        "{theta}"
    );
    // linearize, modes and tf of the Navion
    let nav = flightlin::io::aircraft_file::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/aircraft/navion.toml"
    )))
    .unwrap();
    let (_, out, _) = run(&["linearize", "aircraft/navion.toml", "--format", "json"]);
    assert_eq!(
        out,
        flightlin::io::report::linearize_report(&nav)
            .unwrap()
            .to_json_string()
    );
    let (_, out, _) = run(&["modes", "aircraft/navion.toml", "--format", "json"]);
    use flightlin::analysis::handling::{AircraftClass, Category};
    assert_eq!(
        out,
        flightlin::cli::modes::modes_report(&nav, AircraftClass::I, Category::B)
            .unwrap()
            .to_json_string()
    );
    let (_, out, _) = run(&[
        "tf",
        "aircraft/navion.toml",
        "--output",
        "q",
        "--input",
        "de",
        "--format",
        "json",
    ]);
    let tf = flightlin::analysis::transfer::aircraft_transfer_function(
        &nav,
        "q",
        "de",
        flightlin::analysis::transfer::Reduction::Structural,
    )
    .unwrap();
    assert_eq!(out, format!("{}\n", tf.to_json()));
    // --digits keeps its meaning: 17 digits read back to the same bits
    let (_, out, _) = run(&[
        "tf",
        "aircraft/navion.toml",
        "--output",
        "q",
        "--input",
        "de",
        "--digits",
        "17",
    ]);
    let g = out
        .lines()
        .find_map(|l| l.strip_prefix("  gain (leading numerator coefficient): "))
        .and_then(|l| l.split_whitespace().next())
        .unwrap();
    assert_eq!(g.parse::<f64>().unwrap().to_bits(), tf.siso.gain.to_bits());
}
