//! Aircraft files: the built-in Navion against published data, the
//! TOML/JSON structure, round trips, and every kind of bad input.
//!
//! Expected values are published numbers (with the source cited), exact
//! unit conversions computed here by hand, or the file format itself; none
//! is printed by the code under test.

use flightlin::aero::stability_derivatives::{DerivativeAircraft, DerivativeTable};
use flightlin::analysis::linearize::linearize_aircraft;
use flightlin::io::aircraft_file::{self, FileFormat};
use flightlin::model::equations::{row, state};
use flightlin::Error;
use nalgebra::SVector;

const NAVION_TOML: &str = include_str!("../../aircraft/navion.toml");
const NAVION_JSON: &str = include_str!("../../aircraft/navion.json");
const LABEL: &str = "test/navion.toml";

fn manifest_path(rel: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn parse_toml(text: &str) -> flightlin::Result<DerivativeAircraft> {
    aircraft_file::parse(text, FileFormat::Toml, LABEL)
}

/// The message of a file error, checked to carry the path.
fn file_error(r: flightlin::Result<DerivativeAircraft>) -> String {
    match r {
        Err(Error::File { path, reason }) => {
            assert_eq!(path, LABEL);
            let msg = Error::File {
                path: path.clone(),
                reason,
            }
            .to_string();
            assert!(msg.contains(LABEL), "{msg}");
            msg
        }
        Err(other) => panic!("expected Error::File, got {other:?}"),
        Ok(_) => panic!("expected an error"),
    }
}

/// The Navion file with one line replaced (the line starting with `key =`).
fn with_line(key: &str, new: &str) -> String {
    let mut found = false;
    let out: Vec<String> = NAVION_TOML
        .lines()
        .map(|l| {
            if l.starts_with(&format!("{key} ")) || l.starts_with(&format!("{key}=")) {
                found = true;
                new.to_string()
            } else {
                l.to_string()
            }
        })
        .collect();
    assert!(found, "no line `{key} =` in navion.toml");
    out.join("\n")
}

/// The Navion file with a line added after the `[table]` header.
fn with_added(table: &str, line: &str) -> String {
    let header = format!("[{table}]");
    let mut out = String::new();
    for l in NAVION_TOML.lines() {
        out.push_str(l);
        out.push('\n');
        if l.trim() == header {
            out.push_str(line);
            out.push('\n');
        }
    }
    assert!(out.contains(line), "no [{table}] in navion.toml");
    out
}

// ---------------------------------------------------------------------------
// The built-in Navion.

#[test]
fn navion_toml_json_and_builtin_are_the_same_aircraft() {
    let t = aircraft_file::load(manifest_path("aircraft/navion.toml")).expect("toml loads");
    let j = aircraft_file::load(manifest_path("aircraft/navion.json")).expect("json loads");
    let d = aircraft_file::default_aircraft().expect("built-in loads");
    assert_eq!(t, j);
    assert_eq!(t, d);
    assert_eq!(t.name, "Ryan Navion");
    let j2 = aircraft_file::parse(NAVION_JSON, FileFormat::Json, "x.json").expect("json");
    assert_eq!(j2, t);
}

/// Nelson's Navion (Appendix B) in English units, converted by hand with the
/// exact definitions 1 ft = 0.3048 m, 1 lb (mass) = 0.45359237 kg,
/// 1 slug = 1 lbf s^2 / ft = 0.45359237 * 9.80665 / 0.3048 kg.
#[test]
fn navion_is_nelsons_data_in_si() {
    let ac = aircraft_file::default_aircraft().expect("loads");
    let ft = 0.3048;
    let slug = 0.453_592_37 * 9.806_65 / ft;
    let rel = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1e-300);
    assert!(rel(ac.mass.m, 2750.0 * 0.453_592_37), "m = {}", ac.mass.m);
    assert!(rel(ac.mass.jx, 1048.0 * slug * ft * ft));
    assert!(rel(ac.mass.jy, 3000.0 * slug * ft * ft));
    assert!(rel(ac.mass.jz, 3530.0 * slug * ft * ft));
    assert_eq!(ac.mass.jxz, 0.0);
    assert!(rel(ac.geometry.s, 184.0 * ft * ft));
    assert!(rel(ac.geometry.b, 33.4 * ft));
    assert!(rel(ac.geometry.c, 5.7 * ft));
    assert!(rel(ac.reference.speed, 176.0 * ft));
    assert!(rel(ac.reference.rho, 0.002377 * slug / (ft * ft * ft)));
    let r = &ac.reference;
    assert_eq!(
        (r.alpha, r.theta, r.q, r.beta, r.phi, r.p, r.r),
        (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    );
    // Nelson's CL/CD data converted to body-axis coefficients in stability
    // axes: CX_u = -2 CD0, CZ_u = -2 CL0, CX_alpha = CL0 - CD_alpha,
    // CZ_alpha = -(CL_alpha + CD0), CZ_q = -CL_q, CZ_de = -CL_de.
    let (cl0, cd0, cla, cda, clq, clde) = (0.41, 0.05, 4.44, 0.33, 3.8, 0.355);
    let d = |n: &str| ac.derivatives.get(n).expect("a derivative name");
    for (n, v) in [
        ("CX_u", -2.0 * cd0),
        ("CZ_u", -2.0 * cl0),
        ("CX_alpha", cl0 - cda),
        ("CZ_alpha", -(cla + cd0)),
        ("CZ_q", -clq),
        ("CZ_de", -clde),
        ("CZ_alphadot", 0.0),
        ("Cm_alpha", -0.683),
        ("Cm_alphadot", -4.36),
        ("Cm_q", -9.96),
        ("Cm_de", -0.923),
        ("CY_beta", -0.564),
        ("Cl_beta", -0.074),
        ("Cn_beta", 0.071),
        ("Cl_p", -0.410),
        ("Cn_p", -0.0575),
        ("Cl_r", 0.107),
        ("Cn_r", -0.125),
        ("Cl_da", -0.134),
        ("Cn_da", -0.0035),
        ("CY_dr", 0.157),
        ("Cl_dr", 0.107),
        ("Cn_dr", -0.072),
    ] {
        assert!((d(n) - v).abs() < 1e-15, "{n} = {} != {v}", d(n));
    }
    // chessboard (2.88): the Navion reference decouples
    assert!(ac.derivatives.off_chessboard().is_empty());
}

/// The dimensional stability derivatives that the Navion file gives through
/// the whole chain (file -> aircraft -> dual-number linearization), against
/// two published tables:
///
/// * G. L. Teper, "Aircraft Stability and Control Data", NASA CR-96008,
///   1969, Section X (Navion, sea level, 176 ft/s), as transcribed in
///   LaRCsim's `navion_aero.c` (FlightGear): X_u -0.0451, X_w 0.03607,
///   Z_u -0.3697, Z_w -2.0244, M_w -0.05, M_q -2.0767, Y_v -0.2543,
///   L_beta -15.982, L_p -8.402, L_r 2.193, N_beta 4.495, N_p -0.3498,
///   N_r -0.7605 (1/s, 1/(ft s), 1/s^2);
/// * R. C. Nelson, "Flight Stability and Automatic Control", 2nd ed., 1998,
///   Navion examples of chapters 4 and 5: Xu -0.045, Zu -0.369, Zw -2.02,
///   Mw -0.05, Mq -2.05, Lbeta -15.98, Lp -8.4.
///
/// The derivatives are read off the full dimensional `K` (`K = dF/dx`, the
/// force rows `m(v' + omega x v) - f_a - f_g`), e.g. `Xu = -K[X][U] / m`,
/// `Lbeta = -Vref K[L][V] / Jx`. Tolerance 1.5%: the sources use
/// m = W/32.2 = 85.4 slug (0.08% less than W/g0), rho = 0.002378, and
/// round the coefficients (Cn_beta = 0.071 has two digits; with it N_beta
/// is 1.25% above Teper's 4.495).
#[test]
fn navion_dimensional_derivatives_match_nelson_and_teper() {
    let ac = aircraft_file::default_aircraft().expect("loads");
    let sys = ac.rigid_aircraft();
    let lin = linearize_aircraft(&sys, &ac.reference.x0(), &SVector::zeros()).expect("linearizes");
    let k = |r: usize, c: usize| lin.k[(r, c)];
    let (m, jx, jy, jz) = (ac.mass.m, ac.mass.jx, ac.mass.jy, ac.mass.jz);
    let v = ac.reference.speed;
    let ft = 0.3048;
    let computed = [
        ("Xu", -k(row::X, state::U) / m),
        ("Xw", -k(row::X, state::W) / m),
        ("Zu", -k(row::Z, state::U) / m),
        ("Zw", -k(row::Z, state::W) / m),
        // 1/(m s) -> 1/(ft s)
        ("Mw", -k(row::M, state::W) / jy * ft),
        ("Mq", -k(row::M, state::Q) / jy),
        ("Yv", -k(row::Y, state::V) / m),
        ("Lbeta", -k(row::L, state::V) * v / jx),
        ("Lp", -k(row::L, state::P) / jx),
        ("Lr", -k(row::L, state::R) / jx),
        ("Nbeta", -k(row::N, state::V) * v / jz),
        ("Np", -k(row::N, state::P) / jz),
        ("Nr", -k(row::N, state::R) / jz),
    ];
    let teper = [
        ("Xu", -0.0451),
        ("Xw", 0.03607),
        ("Zu", -0.3697),
        ("Zw", -2.0244),
        ("Mw", -0.05),
        ("Mq", -2.0767),
        ("Yv", -0.2543),
        ("Lbeta", -15.982),
        ("Lp", -8.402),
        ("Lr", 2.193),
        ("Nbeta", 4.495),
        ("Np", -0.3498),
        ("Nr", -0.7605),
    ];
    let nelson = [
        ("Xu", -0.045),
        ("Zu", -0.369),
        ("Zw", -2.02),
        ("Mw", -0.05),
        ("Mq", -2.05),
        ("Lbeta", -15.98),
        ("Lp", -8.4),
    ];
    let get = |n: &str| {
        computed
            .iter()
            .find(|(c, _)| *c == n)
            .map(|(_, x)| *x)
            .expect("computed")
    };
    for (source, table) in [("Teper", &teper[..]), ("Nelson", &nelson[..])] {
        for (n, published) in table {
            let x = get(n);
            let rel = (x - published).abs() / published.abs();
            assert!(
                rel < 0.015,
                "{source}: {n} = {x} from the file, published {published} ({:.2}% off)",
                100.0 * rel
            );
        }
    }
}

// ---------------------------------------------------------------------------
// Structure, defaults, degrees.

const MINIMAL: &str = r#"
name = "minimal"
[mass]
m = 1000
Jx = 1000.0
Jy = 2000.0
Jz = 2500.0
Jxz = 100.0
[geometry]
S = 16.0
b = 10.0
c = 1.6
[reference]
speed = 50.0
alpha = 0.05
theta = 0.05
rho = 1.2
"#;

#[test]
fn defaults_and_integers() {
    let ac = parse_toml(MINIMAL).expect("loads");
    assert_eq!(ac.mass.m, 1000.0, "integer accepted as a number");
    let r = &ac.reference;
    assert_eq!(r.g, 9.80665);
    assert_eq!(
        (r.q, r.p, r.r, r.beta, r.phi, r.psi),
        (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    );
    assert_eq!(
        ac.derivatives,
        DerivativeTable::default(),
        "missing derivatives are 0"
    );
}

#[test]
fn degree_variants_are_converted() {
    let text = MINIMAL.replace("alpha = 0.05", "alpha_deg = 5").replace(
        "theta = 0.05",
        "theta_deg = -10.0\nphi_deg = 30\nbeta_deg = 2\npsi_deg = 90",
    );
    let ac = parse_toml(&text).expect("loads");
    let pi = std::f64::consts::PI;
    let close = |a: f64, b: f64| (a - b).abs() <= 4.0 * f64::EPSILON * b.abs();
    let r = &ac.reference;
    assert!(close(r.alpha, 5.0 * pi / 180.0), "{}", r.alpha);
    assert!(close(r.theta, -10.0 * pi / 180.0));
    assert!(close(r.phi, pi / 6.0));
    assert!(close(r.beta, 2.0 * pi / 180.0));
    assert!(close(r.psi, pi / 2.0));
}

#[test]
fn json_has_the_same_structure() {
    let text = r#"{"name": "j", "mass": {"m": 1000, "Jx": 1000, "Jy": 2000, "Jz": 2500, "Jxz": 0},
      "geometry": {"S": 16, "b": 10, "c": 1.6},
      "reference": {"speed": 50, "alpha_deg": 2, "theta": 0.0, "q": 0.1, "rho": 1.2, "g": 9.8},
      "derivatives": {"CZ_alpha": -5.0, "Cn_dr": -0.07}}"#;
    let ac = aircraft_file::parse(text, FileFormat::Json, "j.json").expect("loads");
    assert_eq!(ac.reference.q, 0.1);
    assert_eq!(ac.reference.g, 9.8);
    assert_eq!(ac.derivatives.get("CZ_alpha"), Some(-5.0));
    assert_eq!(ac.derivatives.get("Cn_dr"), Some(-0.07));
}

// ---------------------------------------------------------------------------
// Round trips.

fn unusual_aircraft() -> DerivativeAircraft {
    let mut ac = parse_toml(MINIMAL).expect("loads");
    ac.name = "odd \"name\" with \\ and unicode \u{3b1}".into();
    ac.reference.beta = 0.01;
    ac.reference.phi = -0.2;
    ac.reference.psi = 3.0;
    ac.reference.p = 0.01;
    ac.reference.q = 0.1 + 0.2;
    ac.reference.r = -1e-7;
    let names = DerivativeTable::all_names();
    for (k, n) in names.iter().enumerate() {
        let v = match k % 5 {
            0 => 0.0,
            1 => 1e-20 * (k as f64),
            2 => -1e20 / (k as f64),
            3 => 1.0 / 3.0 + k as f64,
            _ => -(k as f64) * 0.1,
        };
        ac.derivatives.set(n, v).expect("valid name");
    }
    ac
}

#[test]
fn toml_and_json_round_trip_exactly() {
    for ac in [
        aircraft_file::default_aircraft().expect("loads"),
        unusual_aircraft(),
    ] {
        let t = aircraft_file::to_toml_string(&ac);
        assert_eq!(parse_toml(&t).expect("toml reads back"), ac, "{t}");
        let j = aircraft_file::to_json_string(&ac);
        let back = aircraft_file::parse(&j, FileFormat::Json, "x.json").expect("json reads back");
        assert_eq!(back, ac, "{j}");
    }
}

#[test]
fn save_and_load_through_files() {
    let dir = std::env::temp_dir();
    let ac = unusual_aircraft();
    for ext in ["toml", "json"] {
        let p = dir.join(format!(
            "flightlin-roundtrip-{}-{ext}.{ext}",
            std::process::id()
        ));
        aircraft_file::save(&ac, &p).expect("saves");
        let back = aircraft_file::load(&p).expect("loads");
        let _ = std::fs::remove_file(&p);
        assert_eq!(back, ac);
    }
}

// ---------------------------------------------------------------------------
// Bad inputs: the message names the path and the key.

#[test]
fn malformed_toml_gives_line_and_column() {
    let text = NAVION_TOML.replacen("[geometry]", "[geometry\n", 1);
    let msg = file_error(parse_toml(&text));
    assert!(msg.contains("malformed TOML"), "{msg}");
    assert!(msg.contains("line ") && msg.contains("column "), "{msg}");
}

#[test]
fn malformed_json_gives_line_and_column() {
    let text = NAVION_JSON.replacen("\"m\":", "\"m\"", 1);
    let msg = file_error(aircraft_file::parse(&text, FileFormat::Json, LABEL));
    assert!(msg.contains("malformed JSON at line 4"), "{msg}");
}

#[test]
fn unknown_key_with_did_you_mean() {
    let msg = file_error(parse_toml(&with_line("CX_alpha", "CX_alpa = 0.08")));
    assert!(msg.contains("`CX_alpa`"), "{msg}");
    assert!(msg.contains("[derivatives]"), "{msg}");
    assert!(msg.contains("did you mean `CX_alpha`?"), "{msg}");

    let msg = file_error(parse_toml(&with_line("speed", "sped = 53.6448")));
    assert!(
        msg.contains("did you mean `speed`?") && msg.contains("[reference]"),
        "{msg}"
    );

    let msg = file_error(parse_toml(&with_added("mass", "jx = 1.0")));
    assert!(msg.contains("did you mean `Jx`?"), "{msg}");
}

#[test]
fn unknown_key_without_near_miss_lists_the_keys() {
    let msg = file_error(parse_toml(&with_added("geometry", "wingspan_feet = 33.4")));
    assert!(
        msg.contains("`wingspan_feet`") && msg.contains("[geometry]"),
        "{msg}"
    );
    assert!(msg.contains("S, b, c"), "{msg}");
}

#[test]
fn key_in_the_wrong_table_is_pointed_home() {
    let msg = file_error(parse_toml(&with_added("geometry", "rho = 1.2")));
    assert!(msg.contains("`rho` belongs in [reference]"), "{msg}");
}

#[test]
fn lift_and_drag_derivatives_get_a_hint() {
    let msg = file_error(parse_toml(&with_added("derivatives", "CD_alpha = 0.33")));
    assert!(
        msg.contains("`CD_alpha`") && msg.contains("body-axis"),
        "{msg}"
    );
}

#[test]
fn unknown_top_level_key() {
    let text = format!("mach = 0.158\n{NAVION_TOML}");
    let msg = file_error(parse_toml(&text));
    assert!(msg.contains("`mach`") && msg.contains("top level"), "{msg}");
}

#[test]
fn missing_keys_and_tables() {
    let msg = file_error(parse_toml(&with_line("speed", "")));
    assert!(
        msg.contains("missing required key `speed` in [reference]"),
        "{msg}"
    );
    let msg = file_error(parse_toml(&with_line("Jxz", "")));
    assert!(msg.contains("`Jxz`") && msg.contains("[mass]"), "{msg}");
    let msg = file_error(parse_toml(&with_line("alpha", "")));
    assert!(
        msg.contains("`alpha`") && msg.contains("alpha_deg"),
        "{msg}"
    );
    let msg = file_error(parse_toml(&with_line("name", "")));
    assert!(msg.contains("`name`"), "{msg}");
    let text = MINIMAL.replace("[geometry]\nS = 16.0\nb = 10.0\nc = 1.6\n", "");
    let msg = file_error(parse_toml(&text));
    assert!(msg.contains("[geometry]"), "{msg}");
}

#[test]
fn wrong_types() {
    let msg = file_error(parse_toml(&with_line("m", "m = \"heavy\"")));
    assert!(
        msg.contains("`m` in [mass] must be a number") && msg.contains("string"),
        "{msg}"
    );
    let msg = file_error(parse_toml(&with_line("Cm_q", "Cm_q = [1.0]")));
    assert!(msg.contains("`Cm_q`") && msg.contains("array"), "{msg}");
    let msg = file_error(parse_toml(&with_line("name", "name = 3")));
    assert!(msg.contains("`name`") && msg.contains("string"), "{msg}");
}

#[test]
fn non_finite_values() {
    for (key, line) in [
        ("m", "m = nan"),
        ("S", "S = inf"),
        ("Cl_p", "Cl_p = -inf"),
        ("rho", "rho = nan"),
    ] {
        let msg = file_error(parse_toml(&with_line(key, line)));
        assert!(
            msg.contains(&format!("`{key}`")) && msg.contains("finite"),
            "{msg}"
        );
    }
}

#[test]
fn both_radian_and_degree_forms() {
    let msg = file_error(parse_toml(&with_added("reference", "alpha_deg = 0.0")));
    assert!(msg.contains("both `alpha` and `alpha_deg`"), "{msg}");
    let msg = file_error(parse_toml(&with_added("reference", "theta_deg = 0.0")));
    assert!(msg.contains("both `theta` and `theta_deg`"), "{msg}");
}

#[test]
fn validation_errors_name_the_key() {
    for (key, line, table, expect) in [
        ("m", "m = -1247.0", "[mass]", "positive"),
        // Jxz^2 >= Jx Jz: sqrt(1420.9 * 4786.0) = 2607.8 kg m^2
        ("Jxz", "Jxz = 2700.0", "[mass]", "positive definite"),
        ("Jx", "Jx = 0.0", "[mass]", "positive"),
        ("S", "S = 0.0", "[geometry]", "positive"),
        ("b", "b = -10.0", "[geometry]", "positive"),
        ("c", "c = 0", "[geometry]", "positive"),
        ("rho", "rho = 0.0", "[reference]", "positive"),
        ("speed", "speed = -53.0", "[reference]", "positive"),
    ] {
        let msg = file_error(parse_toml(&with_line(key, line)));
        assert!(
            msg.contains(&format!("`{key}`")) && msg.contains(table) && msg.contains(expect),
            "{msg}"
        );
    }
}

#[test]
fn euler_singularity_names_theta() {
    let msg = file_error(parse_toml(&with_line(
        "theta",
        "theta = 1.5707963267948966",
    )));
    assert!(
        msg.contains("`theta`") && msg.contains("singularity"),
        "{msg}"
    );
    let msg = file_error(parse_toml(&with_line("theta", "theta_deg = -90")));
    assert!(
        msg.contains("`theta_deg`") && msg.contains("singularity"),
        "{msg}"
    );
}

#[test]
fn file_errors_name_the_path() {
    let missing =
        std::env::temp_dir().join(format!("flightlin-missing-{}.toml", std::process::id()));
    match aircraft_file::load(&missing) {
        Err(Error::File { path, reason }) => {
            assert_eq!(path, missing.display().to_string());
            assert!(reason.contains("cannot read"), "{reason}");
        }
        other => panic!("expected a file error, got {other:?}"),
    }
    match aircraft_file::load("aircraft.yaml") {
        Err(Error::File { path, reason }) => {
            assert_eq!(path, "aircraft.yaml");
            assert!(reason.contains(".toml or .json"), "{reason}");
        }
        other => panic!("expected a file error, got {other:?}"),
    }
}

/// The guide's example aircraft file loads (the README example as a test:
/// the minimal file of `docs/aircraft-files.md`, linked from the README).
#[test]
fn readme_example_file_loads() {
    let guide = include_str!("../../docs/aircraft-files.md");
    let start = guide
        .find("```toml\n")
        .expect("a toml block in docs/aircraft-files.md")
        + 8;
    let len = guide[start..].find("```").expect("closed block");
    let ac = aircraft_file::parse(
        &guide[start..start + len],
        FileFormat::Toml,
        "docs/aircraft-files.md",
    )
    .expect("the guide's example loads");
    assert_eq!(ac.name, "example");
    assert!((ac.reference.theta - 2.0 * std::f64::consts::PI / 180.0).abs() < 1e-15);
    assert_eq!(ac.derivatives.get("Cm_q"), Some(-12.0));
}

/// The command examples of the README and the guide run as printed: every
/// `flightlin ...` line of a ```sh block exits with status 0 and prints
/// something (an output path `-o PATH`, `--out PATH` or `> PATH` goes to a
/// temporary directory), and every `$ flightlin ...` example of a ```text block, and
/// each excerpt of `cargo run --release` (the command `flightlin` with no
/// arguments), prints each line shown (those other than `...`).
#[test]
fn guide_command_examples_run() {
    let pages = [
        ("README.md", include_str!("../../README.md")),
        ("docs/commands.md", include_str!("../../docs/commands.md")),
        ("docs/exports.md", include_str!("../../docs/exports.md")),
        (
            "docs/aircraft-files.md",
            include_str!("../../docs/aircraft-files.md"),
        ),
        ("docs/library.md", include_str!("../../docs/library.md")),
        ("docs/symbolic.md", include_str!("../../docs/symbolic.md")),
    ];
    // Shell words, with double quotes grouping ("dutch roll").
    fn words(line: &str) -> Vec<String> {
        let (mut out, mut cur, mut quoted, mut any) = (Vec::new(), String::new(), false, false);
        for ch in line.chars() {
            match ch {
                '"' => {
                    quoted = !quoted;
                    any = true;
                }
                c if c.is_whitespace() && !quoted => {
                    if any {
                        out.push(std::mem::take(&mut cur));
                        any = false;
                    }
                }
                c => {
                    cur.push(c);
                    any = true;
                }
            }
        }
        if any {
            out.push(cur);
        }
        out
    }
    let dir = std::env::temp_dir().join(format!("flightlin-guide-examples-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let run = |page: &str, line: &str| -> String {
        let mut args = words(line);
        assert_eq!(args.remove(0), "flightlin", "{page}: {line}");
        if let Some(i) = args.iter().position(|a| a == ">") {
            args.truncate(i);
        }
        if let Some(i) = args.iter().position(|a| a == "-o" || a == "--out") {
            let name = std::path::Path::new(&args[i + 1])
                .file_name()
                .unwrap()
                .to_owned();
            args[i + 1] = dir.join(name).to_string_lossy().into_owned();
        }
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_flightlin"))
            .args(&args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .expect("the binary runs");
        let out = String::from_utf8_lossy(&o.stdout).into_owned();
        assert_eq!(
            o.status.code(),
            Some(0),
            "{page}: `{line}` failed: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(!out.trim().is_empty(), "{page}: `{line}` printed nothing");
        out
    };
    let mut checked = 0;
    for (page, text) in pages {
        let mut lines = text.lines();
        while let Some(line) = lines.next() {
            let kind = match line {
                "```sh" => "sh",
                "```text" => "text",
                _ => continue,
            };
            let block: Vec<&str> = lines.by_ref().take_while(|l| *l != "```").collect();
            if kind == "sh" {
                for cmd in block.iter().filter(|l| l.starts_with("flightlin ")) {
                    run(page, cmd);
                    checked += 1;
                }
                continue;
            }
            // A text block: `$ flightlin ...` followed by its output, or an
            // excerpt of the default report (README, docs/commands.md).
            let (cmd, shown) = match block.first() {
                Some(first) if first.starts_with("$ flightlin") => {
                    (first[2..].to_string(), &block[1..])
                }
                Some(first) if first.starts_with("Default aircraft") => {
                    ("flightlin".to_string(), &block[..])
                }
                _ => continue,
            };
            let out = run(page, &cmd);
            let printed: Vec<&str> = out.lines().map(str::trim_end).collect();
            for want in shown.iter().map(|l| l.trim_end()) {
                if want.trim() == "..." || want.is_empty() {
                    continue;
                }
                assert!(
                    printed.contains(&want),
                    "{page}: `{cmd}` does not print the line {want:?}; it prints:\n{out}"
                );
            }
            checked += 1;
        }
    }
    std::fs::remove_dir_all(&dir).ok();
    assert!(checked >= 8, "only {checked} examples found");
}

#[test]
fn json_duplicate_keys_and_types() {
    let msg = file_error(aircraft_file::parse(
        r#"{"name": "x", "name": "y"}"#,
        FileFormat::Json,
        LABEL,
    ));
    assert!(msg.contains("duplicate key `name`"), "{msg}");
    let text = NAVION_JSON.replacen("\"m\": 1247.3790175", "\"m\": null", 1);
    let msg = file_error(aircraft_file::parse(&text, FileFormat::Json, LABEL));
    assert!(
        msg.contains("`m` in [mass] must be a number") && msg.contains("null"),
        "{msg}"
    );
    let text = NAVION_JSON.replacen("\"Cm_q\": -9.96", "\"Cm_q\": [\"a]\", {\"b\": 1}]", 1);
    let msg = file_error(aircraft_file::parse(&text, FileFormat::Json, LABEL));
    assert!(msg.contains("`Cm_q`") && msg.contains("array"), "{msg}");
}
