//! Plots: every kind writes a well-formed SVG (the default) or an 800x600
//! PNG, returns the path it wrote, and leaves no file behind when it fails.

use flightlin::aero::stability_derivatives::DerivativeAircraft;
use flightlin::analysis::chapter::{project_lateral, project_longitudinal, ChapterScaling};
use flightlin::analysis::linearize::linearize_aircraft;
use flightlin::analysis::modes::{lateral_modes, longitudinal_modes, Mode};
use flightlin::analysis::response::{
    compare_derivative_aircraft, Comparison, Control, InputSignal, Integrator, SimulationOptions,
};
use flightlin::io::plot::*;
use flightlin::model::equations::state;
use flightlin::Error;
use nalgebra::SVector;
use std::path::{Path, PathBuf};

/// The built-in default aircraft: the Navion of Nelson (1998), Appendix B
/// (`aircraft/navion.toml`).
fn navion() -> DerivativeAircraft {
    flightlin::io::aircraft_file::default_aircraft().expect("the built-in aircraft loads")
}

fn modes() -> (Vec<Mode>, Vec<Mode>) {
    let ac = navion();
    let lin =
        linearize_aircraft(&ac.rigid_aircraft(), &ac.reference.x0(), &SVector::zeros()).unwrap();
    let s = ChapterScaling::of(&ac);
    (
        longitudinal_modes(&project_longitudinal(&lin, &s).unwrap()),
        lateral_modes(&project_lateral(&lin, &s).unwrap()),
    )
}

fn comparison() -> Comparison {
    let opts = SimulationOptions {
        duration: 6.0,
        output_interval: 0.05,
        integrator: Integrator::Rk4 { step: 0.01 },
        ..Default::default()
    };
    compare_derivative_aircraft(
        &navion(),
        &InputSignal::doublet(Control::Elevator, 0.03, 0.5, 0.5),
        &opts,
    )
    .unwrap()
}

/// A fresh empty directory for one test.
fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("plot-{name}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn entries(d: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn check_svg(p: &Path, title: &str) {
    let s = std::fs::read_to_string(p).unwrap();
    assert!(s.starts_with("<svg"), "{}", &s[..s.len().min(80)]);
    assert!(s.contains(r#"width="800" height="600""#));
    assert!(s.trim_end().ends_with("</svg>"));
    assert!(s.contains(title), "title `{title}` missing");
    // balanced text elements and no raw markup characters inside them
    assert_eq!(s.matches("<text").count(), s.matches("</text>").count());
    assert!(s.matches("<text").count() > 10);
}

fn check_png(p: &Path) {
    let b = std::fs::read(p).unwrap();
    assert!(b.len() > 1000);
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n");
    assert_eq!(&b[12..16], b"IHDR");
    let w = u32::from_be_bytes([b[16], b[17], b[18], b[19]]);
    let h = u32::from_be_bytes([b[20], b[21], b[22], b[23]]);
    assert_eq!((w, h), (WIDTH, HEIGHT));
    assert_eq!((w, h), (800, 600));
}

/// Each kind of plot, drawn to `path`.
fn each_kind(d: &Path, ext: &str) -> Vec<(PathBuf, String)> {
    let (lon, lat) = modes();
    let cmp = comparison();
    let sp = lon.iter().find(|m| m.name == "short period").unwrap();
    let pts: Vec<(f64, f64, f64)> = (0..8)
        .map(|k| {
            (
                40.0 + 5.0 * k as f64,
                2.0 + 0.3 * k as f64,
                0.7 - 0.01 * k as f64,
            )
        })
        .collect();
    let mut out = Vec::new();
    let t = "Navion poles & <modes>".to_string();
    let p = plot_pole_map(
        d.join(format!("poles.{ext}")),
        &t,
        &[("longitudinal", &lon), ("lateral", &lat)],
    )
    .unwrap();
    out.push((p, "Navion poles &amp; &lt;modes&gt;".to_string()));
    let t = "Navion response".to_string();
    let p = plot_response(
        d.join(format!("response.{ext}")),
        &t,
        &cmp,
        &LONGITUDINAL_STATES,
    )
    .unwrap();
    out.push((p, t));
    let t = "Navion short period shape".to_string();
    let p = plot_mode_shape(d.join(format!("shape.{ext}")), &t, sp).unwrap();
    out.push((p, t));
    let t = "Navion sweep".to_string();
    let p = plot_sweep(
        d.join(format!("sweep.{ext}")),
        &t,
        "speed",
        "m/s",
        &[("short period", &pts)],
    )
    .unwrap();
    out.push((p, t));
    out
}

#[test]
fn every_kind_writes_a_well_formed_svg() {
    let d = dir("svg");
    let written = each_kind(&d, "svg");
    for (p, title) in &written {
        assert!(p.starts_with(&d));
        check_svg(p, title);
    }
    // the axis labels carry units, and the legends name the series
    let s = std::fs::read_to_string(d.join("poles.svg")).unwrap();
    for t in [
        "real part σ (1/s)",
        "imaginary part ω (rad/s)",
        "longitudinal",
        "lateral",
    ] {
        assert!(s.contains(t), "{t}");
    }
    for name in [
        "short period",
        "phugoid",
        "dutch roll",
        "roll",
        "spiral",
        "heading",
    ] {
        assert!(s.contains(name), "pole label {name}");
    }
    let s = std::fs::read_to_string(d.join("response.svg")).unwrap();
    for t in [
        "time t (s)",
        "ΔU (m/s)",
        "Δq (deg/s)",
        "Δθ (deg)",
        "nonlinear",
        "linear",
    ] {
        assert!(s.contains(t), "{t}");
    }
    let s = std::fs::read_to_string(d.join("shape.svg")).unwrap();
    for t in ["per unit θ", "α (rad)", "q (rad/s)", "legend"] {
        assert!(s.contains(t), "{t}");
    }
    let s = std::fs::read_to_string(d.join("sweep.svg")).unwrap();
    for t in [
        "speed (m/s)",
        "natural frequency ωn (rad/s)",
        "damping ratio ζ (-)",
    ] {
        assert!(s.contains(t), "{t}");
    }
    // nothing but the plots in the directory
    assert_eq!(
        entries(&d),
        ["poles.svg", "response.svg", "shape.svg", "sweep.svg"]
    );
}

#[test]
fn every_kind_writes_an_800x600_png() {
    let d = dir("png");
    for (p, _) in each_kind(&d, "png") {
        check_png(&p);
    }
    assert_eq!(
        entries(&d),
        ["poles.png", "response.png", "shape.png", "sweep.png"]
    );
}

#[test]
fn the_format_follows_the_extension() {
    let d = dir("format");
    let (lon, _) = modes();
    // no extension: SVG, with .svg appended, and that path returned
    let p = plot_pole_map(d.join("poles"), "poles", &[("longitudinal", &lon)]).unwrap();
    assert_eq!(p, d.join("poles.svg"));
    check_svg(&p, "poles");
    // upper-case PNG
    let p = plot_pole_map(d.join("poles.PNG"), "poles", &[("longitudinal", &lon)]).unwrap();
    check_png(&p);
    // anything else is refused, and nothing is written
    let e = plot_pole_map(d.join("poles.pdf"), "poles", &[("longitudinal", &lon)]).unwrap_err();
    assert!(matches!(e, Error::InvalidParameter { .. }), "{e:?}");
    assert_eq!(
        PlotFormat::resolve(Path::new("a/b.svg")).unwrap().0,
        PlotFormat::Svg
    );
    assert_eq!(entries(&d), ["poles.PNG", "poles.svg"]);
}

#[test]
fn a_failed_write_leaves_no_file() {
    let d = dir("fail");
    let (lon, lat) = modes();
    let groups: [(&str, &[Mode]); 2] = [("longitudinal", &lon), ("lateral", &lat)];
    // a missing directory
    let missing = d.join("no/such/dir/poles.svg");
    match plot_pole_map(&missing, "poles", &groups) {
        Err(Error::File { path, .. }) => assert!(path.contains("poles.svg")),
        other => panic!("expected a file error, got {other:?}"),
    }
    assert!(!d.join("no").exists());
    // a parent that is a regular file
    std::fs::write(d.join("file"), b"x").unwrap();
    assert!(matches!(
        plot_pole_map(d.join("file/poles.png"), "poles", &groups),
        Err(Error::File { .. })
    ));
    // a target that is a directory: the temporary file is written, the
    // rename fails, and the temporary file is removed
    std::fs::create_dir(d.join("taken.svg")).unwrap();
    std::fs::create_dir(d.join("taken.png")).unwrap();
    for p in ["taken.svg", "taken.png"] {
        assert!(matches!(
            plot_pole_map(d.join(p), "poles", &groups),
            Err(Error::File { .. })
        ));
    }
    assert_eq!(entries(&d), ["file", "taken.png", "taken.svg"]);
    assert!(entries(&d.join("taken.svg")).is_empty());
}

#[test]
fn an_existing_plot_is_replaced_whole() {
    let d = dir("replace");
    let (lon, _) = modes();
    let p = d.join("poles.svg");
    std::fs::write(&p, "old").unwrap();
    plot_pole_map(&p, "new poles", &[("longitudinal", &lon)]).unwrap();
    check_svg(&p, "new poles");
    // a failure on the same path keeps the plot that was there
    assert!(plot_pole_map(&p, "x", &[("longitudinal", &[])]).is_err());
    check_svg(&p, "new poles");
    assert_eq!(entries(&d), ["poles.svg"]);
}

#[test]
fn bad_data_is_refused_before_anything_is_written() {
    let d = dir("bad");
    let cmp = comparison();
    let (lon, _) = modes();
    let field = |r: flightlin::Result<PathBuf>| match r {
        Err(Error::InvalidParameter { field, .. }) => field,
        other => panic!("expected InvalidParameter, got {other:?}"),
    };
    assert_eq!(
        field(plot_pole_map(d.join("a.svg"), "t", &[("none", &[])])),
        "modes"
    );
    assert_eq!(
        field(plot_response(d.join("b.svg"), "t", &cmp, &[])),
        "states"
    );
    assert_eq!(
        field(plot_response(d.join("c.svg"), "t", &cmp, &[state::U, 9])),
        "states"
    );
    assert_eq!(
        field(plot_response(
            d.join("c.svg"),
            "t",
            &cmp,
            &[0, 1, 2, 3, 4, 5, 6]
        )),
        "states"
    );
    let mut nan = lon[0].clone();
    nan.shape = vec![("u", f64::NAN, 0.0)];
    assert_eq!(
        field(plot_mode_shape(d.join("d.svg"), "t", &nan)),
        "mode.shape"
    );
    let pts = [(f64::NAN, 1.0, 0.5)];
    assert_eq!(
        field(plot_sweep(d.join("e.svg"), "t", "x", "-", &[("m", &pts)])),
        "sweep"
    );
    assert!(entries(&d).is_empty());
}

#[test]
fn sweep_points_are_sorted_and_non_finite_ones_skipped() {
    let d = dir("sweep");
    let pts = [
        (3.0, 1.0, 0.2),
        (1.0, 1.5, 0.1),
        (2.0, f64::INFINITY, 0.3),
        (0.0, 2.0, -0.1),
    ];
    let p = plot_sweep(
        d.join("s.svg"),
        "sweep",
        "CG",
        "% MAC",
        &[("a", &pts), ("b", &pts[..2])],
    )
    .unwrap();
    check_svg(&p, "sweep");
    assert!(std::fs::read_to_string(&p).unwrap().contains("CG (% MAC)"));
}

/// The 12-state model of the trainer at W2 (60 m/s, 1000 m): its modes in
/// three groups, with the height mode and the three neutral roots at the
/// origin.
fn twelve_state_modes_w2() -> flightlin::analysis::modes::TwelveStateModes {
    let ac = flightlin::io::aircraft_file::buildup::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/aircraft/trainer.toml"
    ))
    .unwrap();
    let r =
        flightlin::cli::modes::twelve_state_report(
            &flightlin::aero::buildup::NonlinearAircraft::<
                flightlin::aero::flight_model::FlightModel,
            >::from(ac.clone()),
            &flightlin::analysis::trim::FlightCondition::level(60.0, 1000.0),
        )
        .unwrap();
    r.modes
}

#[test]
fn pole_map_of_the_twelve_state_model() {
    let m = twelve_state_modes_w2();
    let d = dir("poles12");
    let groups: [(&str, &[Mode]); 3] = [
        ("longitudinal", &m.longitudinal),
        ("lateral", &m.lateral),
        ("position (neutral)", &m.position),
    ];
    for ext in ["svg", "png"] {
        let p = d.join(format!("poles12.{ext}"));
        let got = plot_pole_map(&p, "trainer W2: 12-state poles", &groups).unwrap();
        assert_eq!(got, p);
        if ext == "svg" {
            check_svg(&p, "trainer W2: 12-state poles");
            let s = std::fs::read_to_string(&p).unwrap();
            for label in ["heading", "north position", "east position", "spiral"] {
                assert!(s.contains(&format!("\n{label}\n")), "{label}");
            }
            // the height root is drawn on the neutral ones at this scale: its
            // label gives the value
            let h = m.longitudinal.iter().find(|x| x.name == "height").unwrap();
            assert!(
                s.contains(&format!("\nheight (λ = {:.2e})\n", h.eigenvalue.0)),
                "height label"
            );
        } else {
            check_png(&p);
        }
    }
    if let Ok(keep) = std::env::var("FLIGHTLIN_KEEP_PLOTS") {
        let _ = std::fs::copy(d.join("poles12.png"), Path::new(&keep).join("poles12.png"));
    }
}

#[test]
fn plot_poles_of_the_twelve_state_model_from_the_command_line() {
    let d = dir("cli-poles-twelve");
    let trainer = concat!(env!("CARGO_MANIFEST_DIR"), "/aircraft/trainer.toml");
    let navion = concat!(env!("CARGO_MANIFEST_DIR"), "/aircraft/navion.toml");
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_flightlin"))
            .args(args)
            .current_dir(&d)
            .output()
            .unwrap()
    };
    let o = run(&[
        "plot",
        "poles",
        trainer,
        "--speed",
        "60",
        "--altitude",
        "1000",
        "--twelve-state",
        "-o",
        "p12.svg",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    check_svg(&d.join("p12.svg"), "poles of the 12-state model");
    let s = std::fs::read_to_string(d.join("p12.svg")).unwrap();
    for label in [
        "height",
        "heading",
        "north position",
        "east position",
        "phugoid",
    ] {
        assert!(s.contains(label), "label {label} missing");
    }
    // a derivative aircraft has no 12-state model; condition options need it
    for args in [
        vec!["plot", "poles", navion, "--twelve-state", "-o", "bad1.svg"],
        vec!["plot", "poles", navion, "--speed", "50", "-o", "bad2.svg"],
    ] {
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains("--twelve-state") || err.contains("--speed"),
            "{err}"
        );
    }
    assert_eq!(entries(&d), ["p12.svg"]);
}
