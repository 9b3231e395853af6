//! The `modes`, `sensitivities` and `verify` subcommands, run as a user
//! would run them.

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

#[test]
fn modes_json_follows_the_schema() {
    let (code, out, err) = run(&["modes", "aircraft/navion.toml", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let obj = v.as_object().unwrap();
    assert_eq!(obj.len(), 2);
    let names = |k: &str| -> Vec<String> {
        v[k].as_array()
            .unwrap()
            .iter()
            .map(|m| m["name"].as_str().unwrap().to_string())
            .collect()
    };
    let mut lon = names("longitudinal");
    lon.sort();
    assert_eq!(lon, ["phugoid", "short period"]);
    let mut lat = names("lateral");
    lat.sort();
    assert_eq!(lat, ["dutch roll", "heading", "roll", "spiral"]);
    for m in v["longitudinal"]
        .as_array()
        .unwrap()
        .iter()
        .chain(v["lateral"].as_array().unwrap())
    {
        for k in [
            "name",
            "eigenvalue",
            "wn",
            "zeta",
            "period",
            "t_half",
            "shape",
        ] {
            assert!(m.get(k).is_some(), "{k} missing in {m}");
        }
        let ev = m["eigenvalue"].as_array().unwrap();
        assert_eq!(ev.len(), 2);
        // period is null exactly for real roots
        assert_eq!(m["period"].is_null(), ev[1].as_f64().unwrap() == 0.0);
        for (_, pair) in m["shape"].as_object().unwrap() {
            assert_eq!(pair.as_array().unwrap().len(), 2);
        }
    }
    // the heading mode is exactly neutral: no period, no t_half
    let h = v["lateral"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["name"] == "heading")
        .unwrap();
    assert!(h["t_half"].is_null() && h["period"].is_null());
}

#[test]
fn modes_text_has_approximations_and_levels() {
    let (code, out, _) = run(&["modes"]);
    assert_eq!(code, 0);
    for s in [
        "short period",
        "Lanchester",
        "dutch roll",
        "MIL-F-8785C",
        "Level",
    ] {
        assert!(out.contains(s), "{s} missing");
    }
    let (code, _, err) = run(&["modes", "--class", "V"]);
    assert_eq!(code, 2);
    assert!(err.contains("--class"), "{err}");
}

#[test]
fn verify_chapter_reproduces_the_errata_and_exits_1() {
    let (code, out, _) = run(&["verify", "--chapter"]);
    assert_eq!(code, 1);
    for id in ["E1", "E2", "E3", "E4", "E5", "E6"] {
        assert!(out.contains(&format!("[{id}]")), "{id} missing:\n{out}");
    }
}

#[test]
fn verify_a_correct_hand_file_exits_0_and_a_bad_one_2() {
    let dir = std::env::temp_dir().join(format!("flightlin-verify-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // the exact longitudinal model at W0 = 0, q0 = 0 with zero udot column
    // is the printed one; corrected with E1 and E6 it is exact everywhere
    let good = dir.join("good.toml");
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/hand/chapter_longitudinal.toml"))
        .unwrap()
        .replace("\"-c1*CZ_q - m1\"", "\"-c1*CZ_q - m1*U0/Vref\"")
        + "\"M[0][0]\" = \"m1 - c1*CX_udot\"\n\"M[1][0]\" = \"-c1*CZ_udot\"\n\"M[2][0]\" = \"-c1*Cm_udot\"\n";
    std::fs::write(&good, text).unwrap();
    let (code, out, err) = run(&["verify", "--hand", good.to_str().unwrap()]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("0 entries differ"));
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "form = \"longitudinal\"\n\"K[0][0]\" = \"-CX_uu\"\n").unwrap();
    let (code, out, err) = run(&["verify", "--hand", bad.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(out.is_empty());
    assert!(err.contains("bad.toml") && err.contains("CX_uu"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn sensitivities_list_the_largest_per_mode() {
    let (code, out, _) = run(&["sensitivities", "--top", "3"]);
    assert_eq!(code, 0);
    assert!(
        out.contains("short period") && out.contains("Cm_alpha"),
        "{out}"
    );
}

#[test]
fn sensitivities_list_cg_shifts_per_metre() {
    let (code, out, _) = run(&["sensitivities", "--top", "86"]);
    assert_eq!(code, 0);
    assert!(out.contains("per metre for the CG shifts"), "{out}");
    for name in ["dx_cg", "dy_cg", "dz_cg"] {
        let line = out
            .lines()
            .find(|l| l.trim_start().starts_with(name))
            .unwrap_or_else(|| panic!("{name} missing:\n{out}"));
        let unit = line.split_whitespace().nth(1).unwrap();
        assert_eq!(unit, "m", "{line}");
    }
    // the CG shift is the short period's strongest lever per chord of shift
    let sp = out.split("\nshort period").nth(1).unwrap();
    let first = sp.lines().nth(2).unwrap();
    assert!(first.trim_start().starts_with("dx_cg"), "{first}");
}

#[test]
fn modes_of_the_twelve_state_model() {
    let (code, out, err) = run(&[
        "modes",
        "aircraft/trainer.toml",
        "--speed",
        "60",
        "--altitude",
        "1000",
        "--twelve-state",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["model"], "12-state");
    assert_eq!(v["states"].as_array().unwrap().len(), 12);
    let names = |k: &str| -> Vec<String> {
        v[k].as_array()
            .unwrap()
            .iter()
            .map(|m| m["name"].as_str().unwrap().to_string())
            .collect()
    };
    assert_eq!(names("longitudinal"), ["short period", "phugoid", "height"]);
    assert_eq!(
        names("lateral"),
        ["heading", "dutch roll", "roll", "spiral"]
    );
    assert_eq!(names("position"), ["north position", "east position"]);
    // the library's modes of the same trim, through the JSON
    let ac = flightlin::io::aircraft_file::buildup::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/aircraft/trainer.toml"
    ))
    .unwrap()
    .into();
    let ac: flightlin::aero::buildup::NonlinearAircraft<
        flightlin::aero::flight_model::FlightModel,
    > = ac;
    let lib = flightlin::cli::modes::twelve_state_report(
        &ac,
        &flightlin::analysis::trim::FlightCondition::level(60.0, 1000.0),
    )
    .unwrap();
    let h = &v["longitudinal"][2];
    let want = lib.modes.longitudinal[2].eigenvalue.0;
    assert_eq!(h["eigenvalue"][0].as_f64().unwrap(), want);
    assert!(want < -5.7e-4 && want > -5.8e-4, "{want}");
    assert_eq!(h["normalized_on"], "down");
    assert_eq!(h["shape"].as_object().unwrap().len(), 12);
    assert!(h["period"].is_null());
    // text
    let (code, text, err) = run(&[
        "modes",
        "aircraft/trainer.toml",
        "--speed",
        "60",
        "--altitude",
        "1000",
        "--twelve-state",
    ]);
    assert_eq!(code, 0, "{err}");
    for want in [
        "height",
        "north position",
        "east position",
        "heading",
        "12-state model",
    ] {
        assert!(text.contains(want), "{want}: {text}");
    }
}

/// `--twelve-state` where it does not apply is a usage error naming it
/// (`trim` and `derivatives` ignored it silently before).
#[test]
fn twelve_state_is_refused_where_it_does_not_apply() {
    for cmd in ["trim", "derivatives", "sensitivities"] {
        let args = [
            cmd,
            "aircraft/trainer.toml",
            "--speed",
            "60",
            "--twelve-state",
        ];
        let (code, out, err) = run(&args);
        assert_eq!(code, 2, "{args:?}: {out}{err}");
        assert!(out.is_empty(), "{out}");
        assert!(err.contains("--twelve-state"), "{err}");
        assert!(err.contains("`linearize` and `modes`"), "{err}");
        // without the flag the same command runs
        let (code, out, err) = run(&args[..4]);
        assert_eq!(code, 0, "{cmd}: {err}");
        assert!(!out.is_empty());
    }
}

#[test]
fn twelve_state_needs_a_nonlinear_aircraft() {
    for args in [
        &["modes", "--twelve-state"][..],
        &["modes", "aircraft/navion.toml", "--twelve-state"][..],
        &[
            "sensitivities",
            "aircraft/trainer.toml",
            "--speed",
            "60",
            "--twelve-state",
        ][..],
    ] {
        let (code, out, err) = run(args);
        assert_eq!(code, 2, "{args:?}: {out}{err}");
        assert!(out.is_empty());
        assert!(err.contains("--twelve-state"), "{err}");
    }
}
