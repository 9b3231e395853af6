//! The `flightlin` binary, run as a process: the default run, the JSON
//! schema of `linearize` (issue item 12), a coupled reference, and bad
//! inputs (exit status 2, nothing on stdout, a message naming the path and
//! the key on stderr).

use serde_json::Value;
use std::path::PathBuf;
use std::process::{Command, Output};

const NAVION_TOML: &str = include_str!("../../aircraft/navion.toml");

fn flightlin(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_flightlin"))
        .args(args)
        // run from elsewhere: the default aircraft must be built in
        .current_dir(std::env::temp_dir())
        .output()
        .expect("the binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn navion_path() -> String {
    concat!(env!("CARGO_MANIFEST_DIR"), "/aircraft/navion.toml").to_string()
}

/// A temporary file with a unique name, removed on drop.
struct TempFile(PathBuf);

impl TempFile {
    fn new(tag: &str, ext: &str, text: &str) -> Self {
        use std::sync::atomic::{AtomicUsize, Ordering};
        static N: AtomicUsize = AtomicUsize::new(0);
        let p = std::env::temp_dir().join(format!(
            "flightlin-cli-{}-{}-{tag}.{ext}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::write(&p, text).expect("temp file written");
        Self(p)
    }
    fn path(&self) -> String {
        self.0.display().to_string()
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

/// The Navion file with the line `key = ...` replaced.
fn navion_with(key: &str, new: &str) -> String {
    let mut found = false;
    let s: Vec<String> = NAVION_TOML
        .lines()
        .map(|l| {
            if l.starts_with(&format!("{key} ")) {
                found = true;
                new.to_string()
            } else {
                l.to_string()
            }
        })
        .collect();
    assert!(found, "no `{key}` line");
    s.join("\n")
}

/// The Navion file with a line added after `[table]`.
fn navion_plus(table: &str, line: &str) -> String {
    NAVION_TOML.replacen(&format!("[{table}]\n"), &format!("[{table}]\n{line}\n"), 1)
}

fn assert_input_error(o: &Output, path: &str, must_contain: &[&str]) {
    assert_eq!(o.status.code(), Some(2), "stderr: {}", stderr(o));
    assert!(o.stdout.is_empty(), "stdout not empty: {}", stdout(o));
    let e = stderr(o);
    assert!(e.contains(path), "stderr does not name {path}: {e}");
    for s in must_contain {
        assert!(e.contains(s), "stderr does not contain {s:?}: {e}");
    }
}

// ---------------------------------------------------------------------------

#[test]
fn default_run_linearizes_the_navion() {
    let o = flightlin(&[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    let first = out.lines().next().unwrap_or("");
    assert!(first.contains("Navion"), "first line: {first}");
    assert!(
        first.contains("aircraft/navion.toml"),
        "first line: {first}"
    );
    assert!(out.contains("Nelson"), "the source is cited");
    for section in [
        "Longitudinal, exact",
        "Longitudinal, as printed",
        "Lateral-directional, exact",
        "Lateral-directional, as printed",
        "Full 9-state",
        "eigenvalues",
    ] {
        assert!(out.contains(section), "missing section {section}");
    }
    assert!(stderr(&o).is_empty());
}

#[test]
fn text_output_is_at_most_100_columns() {
    let o = flightlin(&["linearize", &navion_path()]);
    assert_eq!(o.status.code(), Some(0));
    for l in stdout(&o).lines() {
        assert!(l.chars().count() <= 100, "too long: {l}");
    }
}

fn matrix(v: &Value, rows: usize, cols: usize, what: &str) {
    let a = v
        .as_array()
        .unwrap_or_else(|| panic!("{what} is not an array"));
    assert_eq!(a.len(), rows, "{what} rows");
    for r in a {
        let r = r
            .as_array()
            .unwrap_or_else(|| panic!("{what} row not an array"));
        assert_eq!(r.len(), cols, "{what} cols");
        assert!(
            r.iter().all(|x| x.as_f64().is_some_and(f64::is_finite)),
            "{what}"
        );
    }
}

fn names(v: &Value) -> Vec<&str> {
    v.as_array()
        .expect("an array of names")
        .iter()
        .map(|x| x.as_str().expect("a name"))
        .collect()
}

fn check_sys(v: &Value, states: &[&str], inputs: &[&str], what: &str) {
    let o = v
        .as_object()
        .unwrap_or_else(|| panic!("{what} is not an object"));
    let mut keys: Vec<&str> = o.keys().map(|k| k.as_str()).collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        ["A", "B", "K", "M", "U", "eigenvalues", "inputs", "states"],
        "{what} keys"
    );
    assert_eq!(names(&v["states"]), states, "{what} states");
    assert_eq!(names(&v["inputs"]), inputs, "{what} inputs");
    let (n, m) = (states.len(), inputs.len());
    for k in ["M", "K", "A"] {
        matrix(&v[k], n, n, &format!("{what}.{k}"));
    }
    for k in ["U", "B"] {
        matrix(&v[k], n, m, &format!("{what}.{k}"));
    }
    let ev = v["eigenvalues"].as_array().expect("eigenvalues array");
    assert_eq!(ev.len(), n, "{what}: one eigenvalue per state");
    for e in ev {
        let p = e.as_array().expect("[re, im]");
        assert_eq!(p.len(), 2);
        let im = p[1].as_f64().expect("im");
        let re = p[0].as_f64().expect("re");
        if im != 0.0 {
            // the conjugate is listed exactly
            assert!(
                ev.iter()
                    .any(|f| f[0].as_f64() == Some(re) && f[1].as_f64() == Some(-im)),
                "{what}: no exact conjugate of ({re}, {im})"
            );
        }
    }
}

const FULL_STATES: [&str; 9] = ["U", "V", "W", "p", "q", "r", "phi", "theta", "psi"];
const FULL_INPUTS: [&str; 4] = ["dT", "de", "da", "dr"];
const LON_STATES: [&str; 4] = ["u", "alpha", "q", "theta"];
const LON_INPUTS: [&str; 2] = ["dT", "de"];
const LAT_STATES: [&str; 5] = ["beta", "p", "r", "phi", "psi"];
const LAT_INPUTS: [&str; 2] = ["da", "dr"];

#[test]
fn json_follows_the_schema() {
    let o = flightlin(&["linearize", &navion_path(), "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: Value = serde_json::from_slice(&o.stdout).expect("stdout is JSON");
    let top = v.as_object().expect("an object");
    let mut keys: Vec<&str> = top.keys().map(|k| k.as_str()).collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        ["aircraft", "chapter", "full", "lateral", "longitudinal"]
    );
    assert_eq!(v["aircraft"], "Ryan Navion");
    check_sys(&v["full"], &FULL_STATES, &FULL_INPUTS, "full");
    check_sys(&v["longitudinal"], &LON_STATES, &LON_INPUTS, "longitudinal");
    check_sys(&v["lateral"], &LAT_STATES, &LAT_INPUTS, "lateral");
    let ch = v["chapter"].as_object().expect("chapter object");
    let mut keys: Vec<&str> = ch.keys().map(|k| k.as_str()).collect();
    keys.sort_unstable();
    assert_eq!(keys, ["lateral", "longitudinal"]);
    check_sys(
        &v["chapter"]["longitudinal"],
        &LON_STATES,
        &LON_INPUTS,
        "chapter.longitudinal",
    );
    check_sys(
        &v["chapter"]["lateral"],
        &LAT_STATES,
        &LAT_INPUTS,
        "chapter.lateral",
    );

    // Hand-computed entries of the Navion's exact longitudinal form: the
    // M[X][u] entry is m1 = m / (rho Vref S / 2) (2.105a), and K[kin_q][q]
    // is -1 (the q row of S321(e) e' - omega).
    let (m, rho, v0, s) = (1247.3790175, 1.225055451320627, 53.6448, 17.09415936);
    let m1 = m / (0.5 * rho * v0 * s);
    let got = v["longitudinal"]["M"][0][0].as_f64().expect("number");
    assert!((got - m1).abs() < 1e-12 * m1, "{got} vs {m1}");
    assert_eq!(v["longitudinal"]["K"][3][2].as_f64(), Some(-1.0));
    // and the full model's U' row: Xu = CX_u qbar S / (m Vref), CX_u = -0.1
    let xu = -0.1 * 0.5 * rho * v0 * v0 * s / (m * v0);
    let a00 = v["full"]["A"][0][0].as_f64().expect("number");
    assert!((a00 - xu).abs() < 1e-12 * xu.abs(), "{a00} vs {xu}");
}

#[test]
fn json_from_the_json_file_and_the_default_agree() {
    let json_file = concat!(env!("CARGO_MANIFEST_DIR"), "/aircraft/navion.json");
    let a = flightlin(&["linearize", json_file, "--format", "json"]);
    let b = flightlin(&["linearize", &navion_path(), "--format", "json"]);
    let c = flightlin(&["linearize", "--format", "json"]);
    assert_eq!(a.status.code(), Some(0));
    assert_eq!(stdout(&a), stdout(&b));
    assert_eq!(stdout(&b), stdout(&c));
}

fn assert_coupled(text: &str) {
    let f = TempFile::new("coupled", "toml", text);
    let o = flightlin(&["linearize", &f.path(), "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: Value = serde_json::from_slice(&o.stdout).expect("JSON");
    let top = v.as_object().expect("object");
    let mut keys: Vec<&str> = top.keys().map(|k| k.as_str()).collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        ["aircraft", "full"],
        "no decoupled forms when coupled"
    );
    check_sys(&v["full"], &FULL_STATES, &FULL_INPUTS, "full");
    let t = flightlin(&["linearize", &f.path()]);
    assert_eq!(t.status.code(), Some(0));
    assert!(stdout(&t).contains("does NOT decouple"));
}

#[test]
fn banked_reference_is_coupled() {
    assert_coupled(&navion_plus("reference", "phi = 0.3"));
}

#[test]
fn off_chessboard_derivative_is_coupled() {
    assert_coupled(&navion_plus("derivatives", "CX_beta = 0.1"));
}

#[test]
fn help_and_version_exit_zero() {
    for a in [["--help"], ["--version"]] {
        let o = flightlin(&a);
        assert_eq!(o.status.code(), Some(0));
        assert!(!o.stdout.is_empty());
    }
}

// ---------------------------------------------------------------------------
// Bad inputs.

#[test]
fn usage_errors_exit_2() {
    for args in [
        &["linearize", "x.toml", "--format", "yaml"][..],
        &["frobnicate"][..],
        &["linearize", "a.toml", "b.toml"][..],
    ] {
        let o = flightlin(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(o.stdout.is_empty());
        assert!(!stderr(&o).is_empty());
    }
}

#[test]
fn bad_format_value_is_named() {
    let o = flightlin(&["linearize", &navion_path(), "--format", "yaml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(o.stdout.is_empty());
    assert!(stderr(&o).contains("yaml"), "{}", stderr(&o));
}

#[test]
fn missing_file() {
    let p = std::env::temp_dir().join(format!(
        "flightlin-cli-nonexistent-{}.toml",
        std::process::id()
    ));
    let p = p.display().to_string();
    let o = flightlin(&["linearize", &p]);
    assert_input_error(&o, &p, &["cannot read"]);
}

#[test]
fn malformed_toml() {
    let f = TempFile::new(
        "malformed",
        "toml",
        &NAVION_TOML.replacen("[mass]", "[mass", 1),
    );
    let o = flightlin(&["linearize", &f.path()]);
    assert_input_error(&o, &f.path(), &["malformed TOML", "line ", "column "]);
}

#[test]
fn unknown_key_did_you_mean() {
    let f = TempFile::new(
        "unknown",
        "toml",
        &navion_with("CX_alpha", "CX_alpa = 0.08"),
    );
    let o = flightlin(&["linearize", &f.path()]);
    assert_input_error(
        &o,
        &f.path(),
        &["`CX_alpa`", "[derivatives]", "did you mean `CX_alpha`?"],
    );
}

#[test]
fn missing_key() {
    let f = TempFile::new("missing", "toml", &navion_with("rho", ""));
    let o = flightlin(&["linearize", &f.path()]);
    assert_input_error(&o, &f.path(), &["missing", "`rho`", "[reference]"]);
}

#[test]
fn negative_mass() {
    let f = TempFile::new("mass", "toml", &navion_with("m", "m = -1247.0"));
    let o = flightlin(&["linearize", &f.path()]);
    assert_input_error(&o, &f.path(), &["`m`", "[mass]", "positive"]);
}

#[test]
fn inertia_not_positive_definite() {
    // Jxz^2 >= Jx Jz: sqrt(1420.897 * 4786.037) = 2607.8 kg m^2
    let f = TempFile::new("inertia", "toml", &navion_with("Jxz", "Jxz = 2607.9"));
    let o = flightlin(&["linearize", &f.path()]);
    assert_input_error(&o, &f.path(), &["`Jxz`", "[mass]", "positive definite"]);
}

#[test]
fn theta_at_the_euler_singularity() {
    let f = TempFile::new(
        "theta",
        "toml",
        &navion_with("theta", "theta = 1.5707963267948966"),
    );
    let o = flightlin(&["linearize", &f.path()]);
    assert_input_error(&o, &f.path(), &["theta", "singularity"]);
}

#[test]
fn alpha_and_alpha_deg() {
    let f = TempFile::new("both", "toml", &navion_plus("reference", "alpha_deg = 2.0"));
    let o = flightlin(&["linearize", &f.path()]);
    assert_input_error(&o, &f.path(), &["`alpha`", "`alpha_deg`"]);
}

#[test]
fn nan_value() {
    let f = TempFile::new("nan", "toml", &navion_with("Cm_q", "Cm_q = nan"));
    let o = flightlin(&["linearize", &f.path()]);
    assert_input_error(&o, &f.path(), &["`Cm_q`", "finite"]);
}

#[test]
fn malformed_json() {
    let f = TempFile::new("malformed", "json", "{\"name\": \"x\",\n \"mass\": {\n");
    let o = flightlin(&["linearize", &f.path(), "--format", "json"]);
    assert_input_error(&o, &f.path(), &["malformed JSON", "line "]);
}

#[test]
fn unknown_extension() {
    let f = TempFile::new("ext", "yaml", NAVION_TOML);
    let o = flightlin(&["linearize", &f.path()]);
    assert_input_error(&o, &f.path(), &[".toml or .json"]);
}
