//! The JSBSim import (`io::jsbsim`) on a small hand-written aircraft
//! (tests/data/jsbsim/aircraft/mini): its actions against the formulas
//! worked by hand from the file (FGAerodynamics' wind-to-body rotation,
//! the moment transfer from the AERORP to the CG, the zero-centered
//! aerosurface_scale, the steady cl-squared), the commands downstream, and
//! every kind of bad input as a typed error naming file and line, exit
//! status 2. The comparison with JSBSim itself at random states of the
//! fleet is `tests/jsbsim/compare.py` (run by `.ci/run`).

use flightlin::model::aerodynamics::{AirData, Ambient};
use nalgebra::{SVector, Vector3};
use std::process::Command;

const MINI: &str = "tests/data/jsbsim/aircraft/mini/mini.xml";

fn flightlin(args: &[&str], stdin: &str) -> std::process::Output {
    use std::io::Write;
    let mut c = Command::new(env!("CARGO_BIN_EXE_flightlin"))
        .args(args)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("run flightlin");
    // a run that fails early stops reading: a broken pipe is no error here
    let _ = c.stdin.take().expect("stdin").write_all(stdin.as_bytes());
    c.wait_with_output().expect("wait")
}

#[test]
fn mini_actions_equal_the_hand_formulas() {
    let ac = flightlin::io::jsbsim::load(MINI).expect("load");
    let (v, alpha, q, rho, de_cmd) = (50.0_f64, 0.1_f64, 0.2_f64, 1.2_f64, 0.5_f64);
    let air = AirData::new(
        Vector3::new(v * alpha.cos(), 0.0, v * alpha.sin()),
        Vector3::new(0.0, q, 0.0),
        Vector3::zeros(),
        SVector::from([1000.0, de_cmd, 0.0, 0.0]),
        Ambient::at(0.0, rho, 340.0),
    );
    let vals = ac.aero.properties(&air);
    let [aero, thrust] = ac.aero.split_actions(&air, &vals);
    // by hand, in JSBSim's units
    let ft: f64 = 0.3048;
    let lbf = 4.4482216152605;
    let rho_sl = rho / (14.593902937206364 / ft.powi(3));
    let vf = v / ft;
    let qbar = 0.5 * rho_sl * vf * vf;
    let (s, c) = (200.0, 5.0);
    let cl = 0.2 + (1.5 - 0.2) * (alpha - 0.0) / 0.3;
    let cd = 0.03 + 0.05 * cl * cl;
    let de = de_cmd * 0.2; // zero-centered: the positive half maps to max
    let cm = -0.5 * alpha - 1.2 * de - 8.0 * (c / (2.0 * vf)) * q;
    let (lift, drag, m_arp) = (qbar * s * cl, qbar * s * cd, qbar * s * c * cm);
    let fx = -drag * alpha.cos() + lift * alpha.sin();
    let fz = -drag * alpha.sin() - lift * alpha.cos();
    // the CG of the empty aircraft (96, 0, -2) in and the tank's 300 lbs
    // at (108, 0, 0) in; AERORP - CG in body axes (ft): x and z negated
    let cg_x = (96.0 * 3000.0 + 108.0 * 300.0) / 3300.0;
    let cg_z = (-2.0 * 3000.0) / 3300.0;
    let (rx, rz) = (-(100.0 - cg_x) / 12.0, -(0.0 - cg_z) / 12.0);
    let m_cg = m_arp + rz * fx - rx * fz;
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
    assert!(
        close(aero.force.x, fx * lbf),
        "{} vs {}",
        aero.force.x,
        fx * lbf
    );
    assert!(
        close(aero.force.z, fz * lbf),
        "{} vs {}",
        aero.force.z,
        fz * lbf
    );
    assert!(aero.force.y.abs() < 1e-12);
    assert!(
        close(aero.moment.y, m_cg * lbf * ft),
        "{} vs {}",
        aero.moment.y,
        m_cg * lbf * ft
    );
    // the engine: 1000 N along (cos 2deg, 0, -sin 2deg), 12 in below the CG
    // of the empty aircraft plus the tank (CG x = (96*3000 + 108*300)/3300)
    let d = 2.0_f64.to_radians();
    assert!(close(thrust.force.x, 1000.0 * d.cos()));
    assert!(close(thrust.force.z, -1000.0 * d.sin()));
    let (px, pz) = (-(96.0 - cg_x) / 12.0 * ft, -(-14.0 - cg_z) / 12.0 * ft);
    let my = pz * thrust.force.x - px * thrust.force.z;
    assert!(close(thrust.moment.y, my), "{} vs {my}", thrust.moment.y);
    // mass: 3300 lbm
    assert!(close(ac.mass.m, 3300.0 / 32.174049 * 14.593902937206364));
}

#[test]
fn mini_trims_linearizes_and_names_its_inputs() {
    let out = flightlin(
        &[
            "trim",
            MINI,
            "--speed",
            "60",
            "--altitude",
            "500",
            "--format",
            "json",
        ],
        "",
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    let c = &v["controls"];
    assert!(c["thrust-input-N"].as_f64().expect("thrust") > 0.0);
    assert!(c["fcs/elevator-cmd-norm"].as_f64().is_some());
    assert!(v["max_residual"].as_f64().expect("residual") < 1e-9);
    let out = flightlin(&["modes", MINI, "--speed", "60", "--altitude", "500"], "");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("short period"));
}

#[test]
fn set_holds_a_property_and_cuts_what_writes_it() {
    let pt = r#"{"altitude":0,"airspeed":50,"alpha":0.1,"beta":0,"controls":{"fcs/elevator-cmd-norm":0.5}}"#;
    let out = flightlin(
        &[
            "actions",
            MINI,
            "--points",
            "-",
            "--set",
            "fcs/elevator-pos-rad=-0.05",
        ],
        pt,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert_eq!(
        v["properties"]["fcs/elevator-pos-rad"].as_f64(),
        Some(-0.05)
    );
    let out = flightlin(
        &["actions", MINI, "--points", "-", "--set", "fcs/no-such=1"],
        pt,
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("fcs/no-such"));
}

/// A copy of the mini aircraft as `aircraft/NAME/NAME.xml` in a fresh
/// temporary JSBSim tree: its main file edited by `edit` if given (an edit
/// that changes nothing fails the test), its flight control replaced by
/// `fcs` if given. Returns the tree (to remove) and the main file.
fn mini_copy(
    name: &str,
    edit: Option<&dyn Fn(&str) -> String>,
    fcs: Option<&str>,
) -> (std::path::PathBuf, std::path::PathBuf) {
    let dir = tempdir();
    let d = dir.join("aircraft").join(name);
    std::fs::create_dir_all(d.join("Systems")).expect("mkdir");
    std::fs::create_dir_all(d.join("Engines")).expect("mkdir");
    let src = "tests/data/jsbsim/aircraft/mini";
    for f in ["Systems/fcs.xml", "Engines/jet.xml", "Engines/direct.xml"] {
        std::fs::copy(format!("{src}/{f}"), d.join(f)).expect("copy");
    }
    if let Some(text) = fcs {
        std::fs::write(d.join("Systems/fcs.xml"), text).expect("write");
    }
    let text = std::fs::read_to_string(MINI).expect("read");
    let main = match edit {
        Some(e) => {
            let edited = e(&text);
            assert_ne!(edited, text, "the edit of {name} changes nothing");
            edited
        }
        None => text,
    };
    let path = d.join(format!("{name}.xml"));
    std::fs::write(&path, main).expect("write");
    (dir, path)
}

/// Write a broken copy of the mini aircraft and check the error.
fn broken(edit: impl Fn(&str) -> String, expect: &[&str]) {
    let (dir, path) = mini_copy("bad", Some(&edit), None);
    let out = flightlin(&["trim", path.to_str().expect("utf8"), "--speed", "60"], "");
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stdout.is_empty());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.xml") || err.contains("fcs"), "{err}");
    for e in expect {
        assert!(err.contains(e), "`{e}` not in: {err}");
    }
    let _ = std::fs::remove_dir_all(dir);
}

fn tempdir() -> std::path::PathBuf {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static N: AtomicUsize = AtomicUsize::new(0);
    let d = std::env::temp_dir().join(format!(
        "flightlin-jsbsim-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::SeqCst)
    ));
    std::fs::create_dir_all(&d).expect("tempdir");
    d
}

#[test]
fn bad_files_are_typed_errors_naming_file_line_and_element() {
    broken(|t| t.replace("</metrics>", "<metrics>"), &["malformed XML"]);
    broken(
        |t| {
            t.replacen("<product>", "<frobnicate>", 1)
                .replacen("</product>", "</frobnicate>", 1)
        },
        &["line", "frobnicate"],
    );
    broken(
        |t| t.replace("file=\"fcs\"", "file=\"nofcs\""),
        &["nofcs", "not found"],
    );
    broken(
        |t| {
            t.replace(
                "<property>metrics/cbarw-ft</property>",
                "<property>aero/undefined-thing</property>",
            )
        },
        &["aero/undefined-thing", "line"],
    );
    broken(|t| t.replace("0.3   1.5", "-0.5   1.5"), &["line"]);
    broken(
        |t| t.replace("unit=\"FT2\"", "unit=\"FURLONG2\""),
        &["FURLONG2"],
    );
    broken(
        |t| {
            t.replace(
                "<emptywt unit=\"LBS\"> 3000 </emptywt>",
                "<emptywt unit=\"LBS\"> -3 </emptywt>",
            )
        },
        &["emptywt"],
    );
}

/// The mini aircraft with an algebraic loop in its flight controls: the
/// elevator's gain scheduled on the elevator's own position, `x = 0.4 c
/// (0.3 + 0.2 x)` (the table is linear on [-1, 1]), whose steady state is
/// `x = 0.12 c / (1 - 0.08 c)` by hand.
const LOOP_FCS: &str = r#"<?xml version="1.0"?>
<flight_control name="FCS">
  <channel name="Pitch">
    <scheduled_gain name="Loop Gain">
      <input>fcs/elevator-cmd-norm</input>
      <table>
        <independentVar>fcs/elevator-pos-rad</independentVar>
        <tableData>
          -1.0  0.1
           1.0  0.5
        </tableData>
      </table>
      <gain>0.4</gain>
    </scheduled_gain>
    <lag_filter name="Elevator Filter">
      <input>fcs/loop-gain</input>
      <c1>20</c1>
      <output>fcs/elevator-pos-rad</output>
    </lag_filter>
  </channel>
</flight_control>
"#;

#[test]
fn an_algebraic_loop_is_solved_with_exact_derivatives() {
    use num_dual::{Dual2_64, Dual64};
    let (dir, path) = mini_copy("looped", None, Some(LOOP_FCS));
    let ac = flightlin::io::jsbsim::load(&path).expect("load");
    let x_id = ac
        .aero
        .table
        .find("fcs/elevator-pos-rad")
        .expect("the elevator is read");
    let c = 0.5_f64;
    // the value, and its first and second derivatives in the command
    let hand = |c: f64| 0.12 * c / (1.0 - 0.08 * c);
    let d1 = 0.12 / (1.0 - 0.08 * c).powi(2);
    let d2 = 2.0 * 0.12 * 0.08 / (1.0 - 0.08 * c).powi(3);
    let air = |cmd| {
        AirData::new(
            Vector3::new(Dual2_64::from(50.0), 0.0.into(), 5.0.into()),
            Vector3::zeros(),
            Vector3::zeros(),
            SVector::from([1000.0.into(), cmd, 0.0.into(), 0.0.into()]),
            Ambient::at(0.0.into(), 1.2.into(), 340.0.into()),
        )
    };
    let v2 = ac.aero.properties(&air(Dual2_64::from(c).derivative()))[x_id.index()];
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-13 * b.abs().max(1.0);
    assert!(close(v2.re, hand(c)), "{} vs {}", v2.re, hand(c));
    assert!(close(v2.v1, d1), "{} vs {d1}", v2.v1);
    assert!(close(v2.v2, d2), "{} vs {d2}", v2.v2);
    // first derivatives of the whole model against central differences
    let air1 = |cmd: Dual64| {
        AirData::new(
            Vector3::new(Dual64::from(50.0), 0.0.into(), 5.0.into()),
            Vector3::zeros(),
            Vector3::zeros(),
            SVector::from([1000.0.into(), cmd, 0.0.into(), 0.0.into()]),
            Ambient::at(0.0.into(), 1.2.into(), 340.0.into()),
        )
    };
    let m = |cmd: Dual64| {
        let a = air1(cmd);
        let vals = ac.aero.properties(&a);
        ac.aero.split_actions(&a, &vals)[0].moment.y
    };
    let exact = m(Dual64::from(c).derivative()).eps;
    let h = 1e-5;
    let fd = (m(Dual64::from(c + h)).re - m(Dual64::from(c - h)).re) / (2.0 * h);
    assert!((exact - fd).abs() <= 1e-6 * exact.abs(), "{exact} vs {fd}");
    // the model trims; generated code refuses it, naming the loop
    let p = path.to_str().expect("utf8");
    let out = flightlin(&["trim", p, "--speed", "60"], "");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = flightlin(&["codegen", p, "--lang", "c"], "");
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("algebraic loop") && err.contains("fcs/elevator-pos-rad"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn jsbsim_options_for_other_files_are_refused() {
    for (args, field) in [
        (
            vec![
                "trim",
                "aircraft/trainer.toml",
                "--speed",
                "60",
                "--set",
                "fcs/flap-cmd-norm=1",
            ],
            "--set",
        ),
        (
            vec![
                "--jsbsim-root",
                "tests",
                "linearize",
                "aircraft/navion.toml",
            ],
            "--jsbsim-root",
        ),
    ] {
        let out = flightlin(&args, "");
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(out.stdout.is_empty());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(field) && err.contains("JSBSim"), "{err}");
    }
}

/// The `<property>` elements of an `<output>` section name what JSBSim
/// logs: they declare nothing (the gear stays down, JSBSim's default).
#[test]
fn output_sections_declare_no_properties() {
    // the drag's constant times the gear position, and an output section
    // that lists the gear position
    let edit = |text: &str| {
        text
        .replace(
            "<value> 0.03 </value>",
            "<product> <value> 0.03 </value> <property>gear/gear-pos-norm</property> </product>",
        )
        .replace(
            "</fdm_config>",
            "<output name=\"log.csv\" type=\"CSV\" rate=\"10\"><property>gear/gear-pos-norm</property></output>\n</fdm_config>",
        )
    };
    let (dir, path) = mini_copy("logged", Some(&edit), None);
    let pt = r#"{"altitude":1000,"airspeed":50,"alpha":0.05,"beta":0}"#;
    let a = flightlin(&["actions", MINI, "--points", "-"], pt);
    let b = flightlin(
        &["actions", path.to_str().expect("utf8"), "--points", "-"],
        pt,
    );
    assert!(a.status.success() && b.status.success());
    let va: serde_json::Value = serde_json::from_slice(&a.stdout).expect("json");
    let vb: serde_json::Value = serde_json::from_slice(&b.stdout).expect("json");
    assert_eq!(va["aero_force"], vb["aero_force"]);
    assert_eq!(vb["properties"]["gear/gear-pos-norm"], 1.0);
    let _ = std::fs::remove_dir_all(dir);
}

/// Straight and level flight of an aircraft whose CG is off the centreline
/// (as the c172p's): the symmetric unknowns leave a rolling moment, so the
/// trim solves the lateral unknowns too (the turn at rate 0), with bank 0
/// and every residual below the trim's tolerance.
#[test]
fn an_asymmetric_aircraft_trims_straight_with_the_lateral_unknowns() {
    // the empty CG 3 in right of the centreline, and a rolling moment from
    // the aileron and sideslip to balance it
    let edit = |text: &str| {
        text.replace(
            "<x> 96 </x> <y> 0 </y> <z> -2 </z>",
            "<x> 96 </x> <y> 3 </y> <z> -2 </z>",
        )
        .replace(
            "</aerodynamics>",
            r#"<axis name="ROLL">
      <function name="aero/moment/l">
        <product>
          <property>aero/qbar-area</property>
          <property>metrics/bw-ft</property>
          <sum>
            <product> <value> -0.1 </value> <property>aero/beta-rad</property> </product>
            <product> <value> 0.2 </value> <property>fcs/aileron-cmd-norm</property> </product>
          </sum>
        </product>
      </function>
    </axis>
    <axis name="YAW">
      <function name="aero/moment/n">
        <product>
          <property>aero/qbar-area</property>
          <property>metrics/bw-ft</property>
          <sum>
            <product> <value> 0.1 </value> <property>aero/beta-rad</property> </product>
            <product> <value> -0.1 </value> <property>fcs/rudder-cmd-norm</property> </product>
          </sum>
        </product>
      </function>
    </axis>
    <axis name="SIDE">
      <function name="aero/force/y">
        <product>
          <property>aero/qbar-area</property>
          <product> <value> -0.5 </value> <property>aero/beta-rad</property> </product>
        </product>
      </function>
    </axis>
  </aerodynamics>"#,
        )
    };
    let (dir, path) = mini_copy("lopsided", Some(&edit), None);
    let p = path.to_str().expect("utf8");
    let out = flightlin(&["trim", p, "--speed", "60", "--format", "json"], "");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    let cond = v["condition"].as_str().expect("condition");
    assert!(cond.contains("turn rate 0"), "{cond}");
    assert!(v["max_residual"].as_f64().expect("residual") < 1e-9, "{v}");
    assert!(v["state"]["phi"].as_f64().expect("phi").abs() < 1e-12);
    // the aileron balances the CG's rolling moment: not zero
    let da = v["controls"]["fcs/aileron-cmd-norm"].as_f64().expect("da");
    assert!(da.abs() > 1e-6, "{v}");
    // the symmetric aircraft trims with the symmetric unknowns
    let out = flightlin(&["trim", MINI, "--speed", "60", "--format", "json"], "");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert!(
        v["condition"].as_str().expect("c").starts_with("straight"),
        "{v}"
    );
    let _ = std::fs::remove_dir_all(dir);
}
