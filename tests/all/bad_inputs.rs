//! The catalogue of bad inputs: for every bad input, the
//! `flightlin` binary (run in a fresh temporary directory) and the library
//! function behind it must both refuse it.
//!
//! * the binary: exit status 2, nothing on standard output, standard error
//!   naming the file (or the option), the key, the line where the parser
//!   knows it, and the reason; no output file written (the directory holds
//!   the input files only afterwards, no leftover temporary file);
//! * the library: the typed `flightlin::Error` variant expected, whose
//!   message carries the same words.
//!
//! Three kinds of file: derivative aircraft (`aircraft/navion.toml`,
//! `.json`, `flightlin::io::aircraft_file`), nonlinear build-up aircraft
//! (`aircraft/trainer.toml`, `flightlin::aero::buildup`) and hand-matrix files
//! (`hand/*.toml`, `flightlin::io::verify`); then bad command-line values.
//! The expected line of a key is found in the test's own text (the line
//! of the text the case wrote), not by the code under test.

use flightlin::io::aircraft_file::buildup;
use flightlin::io::aircraft_file::{self, FileFormat};
use flightlin::io::verify;
use flightlin::Error;
use std::path::{Path, PathBuf};
use std::process::Command;

const NAVION_TOML: &str = include_str!("../../aircraft/navion.toml");
const NAVION_JSON: &str = include_str!("../../aircraft/navion.json");
const TRAINER: &str = include_str!("../../aircraft/trainer.toml");
const HAND_LON: &str = include_str!("../../hand/chapter_longitudinal.toml");

// ---------------------------------------------------------------------------
// Building the bad files.

/// `text` with the first line `key = ...` of `[section]` (`""`: the top
/// level) replaced by `new` (empty: the line removed). Panics when there is
/// no such line, so a case cannot silently test the unchanged file.
fn with_line(text: &str, section: &str, key: &str, new: &str) -> String {
    let mut current = String::new();
    let mut done = false;
    let mut out = Vec::new();
    for l in text.lines() {
        let t = l.trim_start();
        if t.starts_with('[') {
            current = t
                .trim_start_matches('[')
                .split(']')
                .next()
                .unwrap_or("")
                .trim()
                .to_string();
        }
        let is_key = t.starts_with(&format!("{key} ")) || t.starts_with(&format!("{key}="));
        if !done && current == section && is_key {
            done = true;
            if !new.is_empty() {
                out.push(new.to_string());
            }
            continue;
        }
        out.push(l.to_string());
    }
    assert!(done, "no `{key}` in [{section}]");
    out.join("\n") + "\n"
}

/// `text` with `line` added right after the header `[section]`.
fn plus_line(text: &str, section: &str, line: &str) -> String {
    let header = format!("[{section}]");
    let mut out = Vec::new();
    let mut done = false;
    for l in text.lines() {
        out.push(l.to_string());
        if !done && l.trim_start().starts_with(&header) {
            out.push(line.to_string());
            done = true;
        }
    }
    assert!(done, "no [{section}]");
    out.join("\n") + "\n"
}

/// The 1-based line of `needle` in `text`: the first line that begins
/// with it (after indentation), else the first that contains it.
fn line_of(text: &str, needle: &str) -> usize {
    let lines: Vec<&str> = text.lines().collect();
    lines
        .iter()
        .position(|l| l.trim_start().starts_with(needle))
        .or_else(|| lines.iter().position(|l| l.contains(needle)))
        .map(|i| i + 1)
        .unwrap_or_else(|| panic!("`{needle}` not in the text"))
}

/// A JSON text with `from` replaced by `to` (which must occur).
fn json_with(from: &str, to: &str) -> String {
    assert!(NAVION_JSON.contains(from), "{from}");
    NAVION_JSON.replacen(from, to, 1)
}

// ---------------------------------------------------------------------------
// Running a case.

/// The loader a file case goes through, and the commands that read it.
#[derive(Clone, Copy, Debug)]
enum Kind {
    /// A derivative aircraft, TOML or JSON.
    Derivative(FileFormat),
    /// A nonlinear build-up aircraft.
    Nonlinear,
    /// A hand-matrix file.
    Hand,
}

/// The variant of an error, by name.
fn variant(e: &Error) -> &'static str {
    match e {
        Error::File { .. } => "File",
        Error::InvalidParameter { .. } => "InvalidParameter",
        Error::OutOfRange { .. } => "OutOfRange",
        Error::EulerSingularity { .. } => "EulerSingularity",
        Error::SingularMass { .. } => "SingularMass",
        Error::TrimNotConverged { .. } => "TrimNotConverged",
        Error::Mismatch { .. } => "Mismatch",
        _ => "other",
    }
}

/// A fresh, empty directory for one case.
fn fresh_dir(tag: &str) -> PathBuf {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static N: AtomicUsize = AtomicUsize::new(0);
    let d = std::env::temp_dir().join(format!(
        "flightlin-bad-{}-{}-{tag}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

/// The names in a directory, sorted.
fn listing(d: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(d)
        .expect("readable dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Run the binary with `args` in `dir`; returns (status, stdout, stderr).
fn run_in(dir: &Path, args: &[String]) -> (Option<i32>, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_flightlin"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs");
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// Check one run of the binary: status 2, empty stdout, every word on
/// stderr, the directory unchanged.
fn check_run(case: &str, dir: &Path, args: &[String], words: &[String]) {
    let before = listing(dir);
    let (code, out, err) = run_in(dir, args);
    assert_eq!(code, Some(2), "{case}: {args:?}: status; stderr: {err}");
    assert!(out.is_empty(), "{case}: {args:?}: stdout not empty: {out}");
    assert!(
        err.starts_with("flightlin: error: ") || err.starts_with("error: "),
        "{case}: stderr: {err}"
    );
    for w in words {
        assert!(
            err.contains(w.as_str()),
            "{case}: {args:?}: stderr lacks {w:?}: {err}"
        );
    }
    assert_eq!(
        listing(dir),
        before,
        "{case}: {args:?}: files written (or left behind)"
    );
}

/// The commands that read a file of each kind; the ones that write a file
/// write it into `dir`.
fn commands(kind: Kind, file: &str, dir: &Path) -> Vec<Vec<String>> {
    let out = |n: &str| dir.join(n).display().to_string();
    let v = |a: &[&str]| a.iter().map(|s| s.to_string()).collect::<Vec<String>>();
    match kind {
        Kind::Derivative(_) => vec![
            v(&["linearize", file]),
            v(&["linearize", file, "--format", "csv"]),
            v(&["plot", "poles", file, "-o", &out("poles.svg")]),
        ],
        Kind::Nonlinear => vec![
            v(&["trim", file, "--speed", "60", "--altitude", "1000"]),
            v(&["linearize", file, "--speed", "60", "--altitude", "1000"]),
            v(&[
                "sweep",
                file,
                "--speed",
                "50:60:3",
                "--altitude",
                "0:1000:2",
                "--out",
                &out("sweep.csv"),
            ]),
            v(&[
                "derivatives",
                file,
                "--speed",
                "60",
                "--altitude",
                "1000",
                "--out",
                &out("d.toml"),
            ]),
        ],
        Kind::Hand => vec![v(&["verify", "--hand", file])],
    }
}

/// One bad file: its kind, its text, the key and line the messages must
/// name, and the words of the reason.
struct FileCase {
    name: &'static str,
    kind: Kind,
    text: String,
    /// The key as the message names it (`CX_alpa`, `aero.CL.alpa`, ...).
    key: &'static str,
    /// The line the message must give (`line N`), where the parser knows it.
    line: Option<usize>,
    /// Words of the reason.
    reason: Vec<&'static str>,
}

fn file_case(
    name: &'static str,
    kind: Kind,
    text: String,
    key: &'static str,
    line: Option<usize>,
    reason: &[&'static str],
) -> FileCase {
    FileCase {
        name,
        kind,
        text,
        key,
        line,
        reason: reason.to_vec(),
    }
}

fn check_file_case(c: &FileCase) {
    let dir = fresh_dir(c.name);
    let ext = match c.kind {
        Kind::Derivative(FileFormat::Json) => "json",
        _ => "toml",
    };
    let file = dir.join(format!("bad_{}.{ext}", c.name));
    std::fs::write(&file, &c.text).expect("written");
    let shown = file.display().to_string();
    let mut words: Vec<String> = vec![shown.clone(), c.key.to_string()];
    if let Some(l) = c.line {
        words.push(format!("line {l}"));
    }
    words.extend(c.reason.iter().map(|s| s.to_string()));

    // the library: a typed Error::File naming the path, with the same words
    let r = match c.kind {
        Kind::Derivative(f) => aircraft_file::parse(&c.text, f, &shown).map(|_| ()),
        Kind::Nonlinear => buildup::parse(&c.text, &shown, "bad").map(|_| ()),
        Kind::Hand => verify::parse_hand(&shown, &c.text).map(|_| ()),
    };
    match r {
        Err(e @ Error::File { .. }) => {
            let msg = e.to_string();
            if let Error::File { path, .. } = &e {
                assert_eq!(path, &shown, "{}", c.name);
            }
            for w in &words {
                assert!(
                    msg.contains(w.as_str()),
                    "{}: library message lacks {w:?}: {msg}",
                    c.name
                );
            }
        }
        Err(e) => panic!(
            "{}: expected Error::File, got {} ({e})",
            c.name,
            variant(&e)
        ),
        Ok(()) => panic!("{}: the library accepted the bad file", c.name),
    }
    // the binary, every command that reads such a file
    for args in commands(c.kind, &shown, &dir) {
        check_run(c.name, &dir, &args, &words);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

// ---------------------------------------------------------------------------
// Derivative aircraft.

fn derivative_cases() -> Vec<FileCase> {
    let t = Kind::Derivative(FileFormat::Toml);
    let j = Kind::Derivative(FileFormat::Json);
    let mut v = Vec::new();
    let text = with_line(NAVION_TOML, "mass", "Jy", "Jy = = 3");
    v.push(file_case(
        "malformed_toml",
        t,
        text.clone(),
        "TOML",
        Some(line_of(&text, "Jy = = 3")),
        &["malformed"],
    ));
    let text = json_with("\"Jy\": 4067.453844994201,", "\"Jy\": 4067.45 4,");
    v.push(file_case(
        "malformed_json",
        j,
        text.clone(),
        "JSON",
        Some(line_of(&text, "\"Jy\"")),
        &["malformed"],
    ));
    let text = with_line(NAVION_TOML, "derivatives", "CX_alpha", "CX_alpa = 0.08");
    v.push(file_case(
        "unknown_key_near_miss",
        t,
        text.clone(),
        "CX_alpa",
        Some(line_of(&text, "CX_alpa")),
        &["unknown key", "did you mean `CX_alpha`?"],
    ));
    let text = json_with("\"CX_alpha\":", "\"CX_alpa\":");
    v.push(file_case(
        "unknown_key_near_miss_json",
        j,
        text.clone(),
        "CX_alpa",
        Some(line_of(&text, "CX_alpa")),
        &["unknown key", "did you mean `CX_alpha`?"],
    ));
    let text = plus_line(NAVION_TOML, "mass", "speed = 50.0");
    v.push(file_case(
        "misplaced_key",
        t,
        text.clone(),
        "speed",
        Some(line_of(&text, "speed = 50.0")),
        &["unknown key", "belongs in [reference]"],
    ));
    let text = with_line(NAVION_TOML, "mass", "Jy", "");
    v.push(file_case(
        "missing_key",
        t,
        text.clone(),
        "Jy",
        Some(line_of(&text, "[mass]")),
        &["missing required key", "[mass]"],
    ));
    let text = with_line(NAVION_TOML, "reference", "theta", "");
    v.push(file_case(
        "missing_angle",
        t,
        text.clone(),
        "theta",
        Some(line_of(&text, "[reference]")),
        &["missing required key", "theta_deg"],
    ));
    let text = NAVION_TOML.replacen("[geometry]", "[geometry_]", 1);
    v.push(file_case(
        "missing_table",
        t,
        text.clone(),
        "geometry_",
        Some(line_of(&text, "[geometry_]")),
        &["unknown key", "did you mean `geometry`?"],
    ));
    let text = with_line(NAVION_TOML, "mass", "m", "m = \"heavy\"");
    v.push(file_case(
        "wrong_type",
        t,
        text.clone(),
        "`m`",
        Some(line_of(&text, "m = \"heavy\"")),
        &["must be a number", "a string"],
    ));
    let text = json_with("\"m\": 1247.3790175", "\"m\": [1247.3790175]");
    v.push(file_case(
        "wrong_type_json",
        j,
        text.clone(),
        "`m`",
        Some(line_of(&text, "\"m\"")),
        &["must be a number", "an array"],
    ));
    let text = json_with("\"S\": 17.09415936", "\"S\": null");
    v.push(file_case(
        "null_json",
        j,
        text.clone(),
        "`S`",
        Some(line_of(&text, "\"S\"")),
        &["must be a number", "null"],
    ));
    let text = with_line(NAVION_TOML, "geometry", "S", "S = nan");
    v.push(file_case(
        "nan",
        t,
        text.clone(),
        "`S`",
        Some(line_of(&text, "S = nan")),
        &["finite", "NaN"],
    ));
    let text = with_line(NAVION_TOML, "reference", "rho", "rho = inf");
    v.push(file_case(
        "inf",
        t,
        text.clone(),
        "`rho`",
        Some(line_of(&text, "rho = inf")),
        &["finite", "inf"],
    ));
    let text = with_line(NAVION_TOML, "derivatives", "Cm_q", "Cm_q = -inf");
    v.push(file_case(
        "inf_derivative",
        t,
        text.clone(),
        "`Cm_q`",
        Some(line_of(&text, "Cm_q = -inf")),
        &["finite"],
    ));
    let text = json_with("\"speed\": 53.6448", "\"speed\": 1e400");
    v.push(file_case(
        "overflow_json",
        j,
        text.clone(),
        "`speed`",
        Some(line_of(&text, "\"speed\"")),
        &["finite"],
    ));
    for (name, section, key, new, words) in [
        ("zero_mass", "mass", "m", "m = 0.0", &["positive"][..]),
        (
            "negative_mass",
            "mass",
            "m",
            "m = -1247.4",
            &["positive"][..],
        ),
        ("zero_s", "geometry", "S", "S = 0", &["positive"][..]),
        (
            "negative_b",
            "geometry",
            "b",
            "b = -10.2",
            &["positive"][..],
        ),
        ("zero_c", "geometry", "c", "c = 0.0", &["positive"][..]),
        (
            "zero_rho",
            "reference",
            "rho",
            "rho = 0.0",
            &["positive"][..],
        ),
        (
            "negative_speed",
            "reference",
            "speed",
            "speed = -53.6",
            &["positive"][..],
        ),
        (
            "zero_jx",
            "mass",
            "Jx",
            "Jx = 0.0",
            &["moment of inertia must be positive"][..],
        ),
        (
            "negative_g",
            "reference",
            "g",
            "g = -9.81",
            &["must not be negative"][..],
        ),
        (
            "theta_at_singularity",
            "reference",
            "theta",
            "theta_deg = 90.0",
            &["Euler-angle singularity"][..],
        ),
    ] {
        let text = with_line(NAVION_TOML, section, key, new);
        let shown_key: &'static str = match name {
            "zero_s" => "`S`",
            "negative_b" => "`b`",
            "zero_c" => "`c`",
            "zero_rho" => "`rho`",
            "negative_speed" => "`speed`",
            "zero_jx" => "`Jx`",
            "negative_g" => "`g`",
            "theta_at_singularity" => "`theta_deg`",
            _ => "`m`",
        };
        v.push(file_case(
            name,
            t,
            text.clone(),
            shown_key,
            Some(line_of(&text, new)),
            words,
        ));
    }
    // finite but out of range: these made `linearize` loop for ever (a
    // non-finite matrix in the eigenvalue solver) before the loaders had
    // plausibility limits
    for (name, section, key, new, shown, limit) in [
        (
            "huge_derivative",
            "derivatives",
            "Cm_q",
            "Cm_q = -1e308",
            "`Cm_q`",
            "plausible limit 1e20",
        ),
        (
            "huge_span",
            "geometry",
            "b",
            "b = 1e300",
            "`b`",
            "plausible",
        ),
        (
            "huge_g",
            "reference",
            "g",
            "g = 1e300",
            "`g`",
            "plausible limit 1e12",
        ),
        (
            "tiny_chord",
            "geometry",
            "c",
            "c = 1e-300",
            "`c`",
            "plausible range",
        ),
    ] {
        let text = with_line(NAVION_TOML, section, key, new);
        v.push(file_case(
            name,
            t,
            text.clone(),
            shown,
            Some(line_of(&text, new)),
            &["out of range", limit],
        ));
    }
    // Jxz^2 >= Jx Jz: 1420.9 * 4786.0 = 6.8e6 < 2700^2
    let text = with_line(NAVION_TOML, "mass", "Jxz", "Jxz = 2700.0");
    v.push(file_case(
        "inertia_not_positive_definite",
        t,
        text.clone(),
        "`Jxz`",
        Some(line_of(&text, "Jxz = 2700.0")),
        &["positive definite"],
    ));
    // Jz > Jx + Jy: 9000 > 1420.9 + 4067.5
    let text = with_line(NAVION_TOML, "mass", "Jz", "Jz = 9000.0");
    v.push(file_case(
        "inertia_triangle",
        t,
        text.clone(),
        "`Jz`",
        Some(line_of(&text, "Jz = 9000.0")),
        &["triangle"],
    ));
    let text = plus_line(NAVION_TOML, "reference", "alpha_deg = 2.0");
    v.push(file_case(
        "alpha_and_alpha_deg",
        t,
        text.clone(),
        "alpha_deg",
        Some(line_of(&text, "alpha_deg = 2.0")),
        &["both `alpha` and `alpha_deg`"],
    ));
    let text = json_with("\"alpha\": 0.0,", "\"alpha\": 0.0, \"alpha_deg\": 1.0,");
    v.push(file_case(
        "alpha_and_alpha_deg_json",
        j,
        text.clone(),
        "alpha_deg",
        Some(line_of(&text, "\"alpha_deg\"")),
        &["both `alpha` and `alpha_deg`"],
    ));
    let text = json_with("\"name\": \"Ryan Navion\",", "\"name\": 1, \"name\": 2,");
    v.push(file_case(
        "duplicate_key_json",
        j,
        text.clone(),
        "`name`",
        Some(line_of(&text, "\"name\"")),
        &["duplicate key"],
    ));
    v.push(file_case(
        "not_a_table_json",
        j,
        "[1, 2, 3]".into(),
        "top level",
        None,
        &["must hold a table", "found an array"],
    ));
    v
}

#[test]
fn derivative_aircraft_files() {
    for c in derivative_cases() {
        check_file_case(&c);
    }
}

// ---------------------------------------------------------------------------
// Nonlinear build-up aircraft.

fn nonlinear_cases() -> Vec<FileCase> {
    let n = Kind::Nonlinear;
    let mut v = Vec::new();
    let text = with_line(TRAINER, "geometry", "S", "S = 16.2.1");
    v.push(file_case(
        "nl_malformed_toml",
        n,
        text.clone(),
        "TOML",
        Some(line_of(&text, "S = 16.2.1")),
        &["malformed"],
    ));
    let text = with_line(TRAINER, "aero.CL", "alpha", "alpa = 4.6");
    v.push(file_case(
        "nl_unknown_term_near_miss",
        n,
        text.clone(),
        "`aero.CL.alpa`",
        Some(line_of(&text, "alpa = 4.6")),
        &["not a variable", "did you mean `alpha`?"],
    ));
    let text = TRAINER.replacen("[thrust]", "[thrustt]", 1);
    v.push(file_case(
        "nl_unknown_section_near_miss",
        n,
        text.clone(),
        "`thrust`",
        Some(line_of(&text, "[thrustt]")),
        &[
            "missing section",
            "`thrustt` is given: did you mean `thrust`?",
        ],
    ));
    let text = plus_line(TRAINER, "mass", "Jyy = 1.0");
    v.push(file_case(
        "nl_unknown_key_near_miss",
        n,
        text.clone(),
        "`mass.Jyy`",
        Some(line_of(&text, "Jyy = 1.0")),
        &["unknown key", "did you mean `Jy`?"],
    ));
    let text = with_line(TRAINER, "thrust", "Tmax", "");
    v.push(file_case(
        "nl_missing_key",
        n,
        text.clone(),
        "`thrust.Tmax`",
        Some(line_of(&text, "[thrust]")),
        &["missing (required)"],
    ));
    let text = with_line(TRAINER, "geometry", "S", "S = \"big\"");
    v.push(file_case(
        "nl_wrong_type",
        n,
        text.clone(),
        "`geometry.S`",
        Some(line_of(&text, "S = \"big\"")),
        &["expected a number", "string"],
    ));
    let text = with_line(TRAINER, "geometry", "c", "c = nan");
    v.push(file_case(
        "nl_nan",
        n,
        text.clone(),
        "`geometry.c`",
        Some(line_of(&text, "c = nan")),
        &["finite", "NaN"],
    ));
    let text = with_line(TRAINER, "thrust", "Tmax", "Tmax = inf");
    v.push(file_case(
        "nl_inf",
        n,
        text.clone(),
        "`thrust.Tmax`",
        Some(line_of(&text, "Tmax = inf")),
        &["finite", "inf"],
    ));
    let text = with_line(TRAINER, "aero.Cm", "qh", "qh = -inf");
    v.push(file_case(
        "nl_inf_gain",
        n,
        text.clone(),
        "`aero.Cm.qh`",
        Some(line_of(&text, "qh = -inf")),
        &["finite"],
    ));
    let text = with_line(TRAINER, "thrust", "Tmax", "Tmax = -2500.0");
    v.push(file_case(
        "nl_negative_thrust",
        n,
        text.clone(),
        "`thrust.Tmax`",
        Some(line_of(&text, "Tmax = -2500.0")),
        &["non-negative"],
    ));
    for (name, section, key, new, shown) in [
        ("nl_zero_mass", "mass", "m", "m = 0.0", "`mass.m`"),
        ("nl_negative_mass", "mass", "m", "m = -1100.0", "`mass.m`"),
        ("nl_zero_s", "geometry", "S", "S = 0.0", "`geometry.S`"),
        (
            "nl_negative_b",
            "geometry",
            "b",
            "b = -11.0",
            "`geometry.b`",
        ),
        ("nl_zero_c", "geometry", "c", "c = 0", "`geometry.c`"),
        ("nl_zero_jy", "mass", "Jy", "Jy = 0.0", "`mass.Jy`"),
    ] {
        let text = with_line(TRAINER, section, key, new);
        v.push(file_case(
            name,
            n,
            text.clone(),
            shown,
            Some(line_of(&text, new)),
            &["positive"],
        ));
    }
    // finite but out of range (b = 1e300 made `sweep` loop for ever)
    for (name, section, key, new, shown) in [
        ("nl_huge_span", "geometry", "b", "b = 1e300", "`geometry.b`"),
        ("nl_tiny_mass", "mass", "m", "m = 1e-300", "`mass.m`"),
        (
            "nl_huge_gain",
            "aero.CL",
            "alpha",
            "alpha = 1e300",
            "`aero.CL.alpha`",
        ),
        (
            "nl_huge_cd0",
            "aero.CD",
            "CD0",
            "CD0 = 1e21",
            "`aero.CD.CD0`",
        ),
    ] {
        let text = with_line(TRAINER, section, key, new);
        v.push(file_case(
            name,
            n,
            text.clone(),
            shown,
            Some(line_of(&text, new)),
            &["out of range", "plausible"],
        ));
    }
    // Jx Jz = 1285 * 2667 = 3.43e6 < 2000^2
    let text = with_line(TRAINER, "mass", "Jxz", "Jxz = 2000.0");
    v.push(file_case(
        "nl_inertia_not_positive_definite",
        n,
        text.clone(),
        "`mass.Jxz`",
        Some(line_of(&text, "Jxz = 2000.0")),
        &["positive definite"],
    ));
    // Jz = 4000 > Jx + Jy = 3110
    let text = with_line(TRAINER, "mass", "Jz", "Jz = 4000.0");
    v.push(file_case(
        "nl_inertia_triangle",
        n,
        text.clone(),
        "`mass.Jz`",
        Some(line_of(&text, "Jz = 4000.0")),
        &["triangle"],
    ));
    let text = plus_line(TRAINER, "limits", "de_deg = [-20.0, 20.0]");
    v.push(file_case(
        "nl_de_and_de_deg",
        n,
        text.clone(),
        "`limits.de`",
        Some(line_of(&text, "de = [-0.35, 0.35]")),
        &["given twice", "de_deg"],
    ));
    let text = with_line(TRAINER, "limits", "de", "de = [0.35, -0.35]");
    v.push(file_case(
        "nl_limit_min_above_max",
        n,
        text.clone(),
        "`limits.de`",
        Some(line_of(&text, "de = [0.35, -0.35]")),
        &["lower <= upper", "min 0.35 > max -0.35"],
    ));
    let text = with_line(TRAINER, "limits", "dT", "dT = [0.0]");
    v.push(file_case(
        "nl_limit_one_number",
        n,
        text.clone(),
        "`limits.dT`",
        Some(line_of(&text, "dT = [0.0]")),
        &["expected [lower, upper]"],
    ));
    let text = with_line(TRAINER, "aero", "rotation", "rotation = \"beta\"");
    v.push(file_case(
        "nl_bad_rotation",
        n,
        text.clone(),
        "`aero.rotation`",
        Some(line_of(&text, "rotation = \"beta\"")),
        &["expected \"alpha\" or \"alpha-beta\""],
    ));
    let table = "\n[[aero.Cn.tables]]\nargs = [\"beta\"]\nbeta = [0.1, -0.1]\nvalues = [0.0, 0.0]\nout_of_range = \"clamp\"\n";
    let text = format!("{TRAINER}{table}");
    v.push(file_case(
        "nl_table_not_increasing",
        n,
        text.clone(),
        "`aero.Cn.tables[0].beta`",
        Some(line_of(&text, "beta = [0.1, -0.1]")),
        &["strictly increasing"],
    ));
    let table = "\n[[aero.Cn.tables]]\nargs = [\"beta\"]\nbeta = [-0.1, 0.1]\nvalues = [0.0, 0.0, 1.0]\nout_of_range = \"clamp\"\n";
    let text = format!("{TRAINER}{table}");
    v.push(file_case(
        "nl_table_wrong_size",
        n,
        text.clone(),
        "`aero.Cn.tables[0].values`",
        Some(line_of(&text, "values = [0.0, 0.0, 1.0]")),
        &["one per breakpoint", "got 3"],
    ));
    let table = "\n[[aero.Cn.tables]]\nargs = [\"beta\"]\nbeta = [-0.1, 0.1]\nvalues = [0.0, 0.0]\nout_of_range = \"wrap\"\n";
    let text = format!("{TRAINER}{table}");
    v.push(file_case(
        "nl_table_bad_policy",
        n,
        text.clone(),
        "`aero.Cn.tables[0].out_of_range`",
        Some(line_of(&text, "out_of_range = \"wrap\"")),
        &["\"clamp\" or \"error\""],
    ));
    let text = with_line(
        TRAINER,
        "thrust",
        "direction",
        "direction = [0.0, 0.0, 0.0]",
    );
    v.push(file_case(
        "nl_zero_thrust_direction",
        n,
        text.clone(),
        "`thrust.direction`",
        Some(line_of(&text, "direction = [0.0, 0.0, 0.0]")),
        &["zero vector"],
    ));
    let text = with_line(TRAINER, "", "g", "g = -9.8");
    v.push(file_case(
        "nl_negative_g",
        n,
        text.clone(),
        "`g`",
        Some(line_of(&text, "g = -9.8")),
        &["non-negative"],
    ));
    v
}

#[test]
fn nonlinear_aircraft_files() {
    for c in nonlinear_cases() {
        check_file_case(&c);
    }
}

// ---------------------------------------------------------------------------
// Hand-matrix files.

fn hand_cases() -> Vec<FileCase> {
    let h = Kind::Hand;
    let mut v = Vec::new();
    let text = HAND_LON.replacen("form = \"longitudinal\"", "form = longitudinal", 1);
    v.push(file_case(
        "hand_malformed_toml",
        h,
        text.clone(),
        "TOML",
        Some(line_of(&text, "form = longitudinal")),
        &["malformed"],
    ));
    let text = HAND_LON.replacen("  [\"0\", \"0\", \"0\", \"1\"],\n", "", 1);
    v.push(file_case(
        "hand_wrong_rows",
        h,
        text.clone(),
        "`M`",
        Some(line_of(&text, "M = [")),
        &["wrong size", "expected 4 rows", "got 3"],
    ));
    let text = HAND_LON.replacen("[\"0\", \"0\", \"-1\", \"0\"]", "[\"0\", \"0\", \"-1\"]", 1);
    v.push(file_case(
        "hand_wrong_columns",
        h,
        text.clone(),
        "`K` row 3",
        Some(line_of(&text, "[\"0\", \"0\", \"-1\"]")),
        &["wrong size", "expected 4 entries", "got 3"],
    ));
    let text = HAND_LON.replacen("\"-CX_u\"", "\"-CX_uu\"", 1);
    v.push(file_case(
        "hand_unknown_symbol",
        h,
        text.clone(),
        "`K[0][0]`",
        Some(line_of(&text, "-CX_uu")),
        &["unknown symbol `CX_uu`", "did you mean `CX_u`?"],
    ));
    let text = format!("{HAND_LON}\"K[0][1]\" = \"m1 * \"\n");
    v.push(file_case(
        "hand_bad_expression",
        h,
        text.clone(),
        "`K[0][1]`",
        Some(line_of(&text, "\"K[0][1]\"")),
        &["cannot parse the expression"],
    ));
    let text = format!("{HAND_LON}\"K[4][0]\" = 1.0\n");
    v.push(file_case(
        "hand_index_out_of_range",
        h,
        text.clone(),
        "`K[4][0]`",
        Some(line_of(&text, "\"K[4][0]\"")),
        &["index out of range", "4x4"],
    ));
    let text = format!("{HAND_LON}\"K[0][0]\" = nan\n");
    v.push(file_case(
        "hand_nan",
        h,
        text.clone(),
        "`K[0][0]`",
        Some(line_of(&text, "\"K[0][0]\" = nan")),
        &["finite"],
    ));
    let text = format!("{HAND_LON}Kk = 1.0\n");
    v.push(file_case(
        "hand_unknown_key",
        h,
        text.clone(),
        "`Kk`",
        Some(line_of(&text, "Kk = 1.0")),
        &["unknown key", "did you mean `K`?"],
    ));
    let text = HAND_LON.replacen("form = \"longitudinal\"", "form = \"longitudnal\"", 1);
    v.push(file_case(
        "hand_bad_form",
        h,
        text.clone(),
        "`form`",
        Some(line_of(&text, "form = \"longitudnal\"")),
        &["expected \"longitudinal\" or \"lateral\""],
    ));
    let text = HAND_LON.replacen("form = \"longitudinal\"", "", 1);
    v.push(file_case(
        "hand_missing_form",
        h,
        text,
        "`form`",
        None,
        &["missing key"],
    ));
    let text = HAND_LON.replacen("form = \"longitudinal\"", "form = 4", 1);
    v.push(file_case(
        "hand_form_wrong_type",
        h,
        text.clone(),
        "`form`",
        Some(line_of(&text, "form = 4")),
        &["expected the string", "integer"],
    ));
    let text = "form = \"lateral\"\n\"K[0][0]\" = 1.0\n".to_string();
    v.push(file_case(
        "hand_missing_entry",
        h,
        text,
        "`K[0][1]`",
        None,
        &["missing entry"],
    ));
    v
}

#[test]
fn hand_matrix_files() {
    for c in hand_cases() {
        check_file_case(&c);
    }
}

// ---------------------------------------------------------------------------
// Command-line values.

/// A library call that must fail.
type LibCheck = fn() -> flightlin::Result<()>;

/// A bad command line: the arguments (`{trainer}`, `{navion}` and `{dir}`
/// are replaced by the shipped files and the case's directory), the words
/// stderr must hold, and the library check (its typed error variant).
struct ArgCase {
    name: &'static str,
    args: &'static [&'static str],
    words: &'static [&'static str],
    /// The library call behind the option and the variant it must return;
    /// `None` for what only clap checks (then `flightlin::cli::run` must
    /// return status 2 in-process).
    lib: Option<(LibCheck, &'static str)>,
}

fn manifest(rel: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(rel)
        .display()
        .to_string()
}

fn level(v: f64, h: f64) -> flightlin::Result<()> {
    flightlin::analysis::trim::FlightCondition::level(v, h).validate()
}

fn arg_cases() -> Vec<ArgCase> {
    use flightlin::analysis::sweep::Range;
    vec![
        ArgCase {
            name: "negative_speed",
            args: &["trim", "{trainer}", "--speed", "-10", "--altitude", "1000"],
            words: &["--speed", "-10", "positive"],
            lib: Some((|| level(-10.0, 1000.0), "OutOfRange")),
        },
        ArgCase {
            name: "zero_speed",
            args: &["trim", "{trainer}", "--speed", "0", "--altitude", "1000"],
            words: &["--speed", "positive"],
            lib: Some((|| level(0.0, 1000.0), "OutOfRange")),
        },
        ArgCase {
            name: "nan_speed",
            args: &["trim", "{trainer}", "--speed", "NaN", "--altitude", "1000"],
            words: &["--speed", "NaN"],
            lib: Some((|| level(f64::NAN, 1000.0), "OutOfRange")),
        },
        ArgCase {
            name: "inf_speed",
            args: &[
                "derivatives",
                "{trainer}",
                "--speed",
                "inf",
                "--out",
                "{dir}/d.toml",
            ],
            words: &["--speed", "inf"],
            lib: Some((|| level(f64::INFINITY, 0.0), "OutOfRange")),
        },
        ArgCase {
            name: "speed_not_a_number",
            args: &["trim", "{trainer}", "--speed", "fast"],
            words: &["--speed", "fast"],
            lib: None,
        },
        ArgCase {
            name: "altitude_above_table",
            args: &["trim", "{trainer}", "--speed", "60", "--altitude", "25000"],
            words: &["--altitude", "25000", "ISA"],
            lib: Some((|| level(60.0, 25_000.0), "OutOfRange")),
        },
        ArgCase {
            name: "altitude_below_table",
            args: &[
                "linearize",
                "{trainer}",
                "--speed",
                "60",
                "--altitude",
                "-100",
            ],
            words: &["--altitude", "-100"],
            lib: Some((
                || flightlin::model::atmosphere::check_altitude(-100.0),
                "OutOfRange",
            )),
        },
        ArgCase {
            name: "sweep_altitude_above_table",
            args: &[
                "sweep",
                "{trainer}",
                "--speed",
                "50:60:2",
                "--altitude",
                "0:30000:3",
                "--out",
                "{dir}/s.csv",
            ],
            words: &["--altitude", "30000", "atmosphere table"],
            lib: Some((
                || flightlin::model::atmosphere::check_altitude(30_000.0),
                "OutOfRange",
            )),
        },
        ArgCase {
            name: "sweep_empty_range",
            args: &[
                "sweep",
                "{trainer}",
                "--speed",
                "50:60:0",
                "--altitude",
                "0:1000:2",
                "--out",
                "{dir}/s.csv",
            ],
            words: &["--speed", "empty range"],
            lib: Some((
                || Range::parse("--speed", "50:60:0").map(|_| ()),
                "InvalidParameter",
            )),
        },
        ArgCase {
            name: "sweep_inverted_range",
            args: &[
                "sweep",
                "{trainer}",
                "--speed",
                "90:35:10",
                "--altitude",
                "0:1000:2",
                "--out",
                "{dir}/s.csv",
            ],
            words: &["--speed", "inverted range"],
            lib: Some((
                || Range::parse("--speed", "90:35:10").map(|_| ()),
                "InvalidParameter",
            )),
        },
        ArgCase {
            name: "sweep_nan_range",
            args: &[
                "sweep",
                "{trainer}",
                "--speed",
                "50:60:2",
                "--altitude",
                "0:nan:2",
                "--out",
                "{dir}/s.json",
            ],
            words: &["--altitude", "not finite"],
            lib: Some((
                || Range::parse("--altitude", "0:nan:2").map(|_| ()),
                "InvalidParameter",
            )),
        },
        ArgCase {
            name: "sweep_negative_speed",
            args: &[
                "sweep",
                "{trainer}",
                "--speed",
                "-5:60:3",
                "--altitude",
                "0:1000:2",
                "--out",
                "{dir}/s.csv",
            ],
            words: &["--speed", "positive"],
            lib: Some((|| level(-5.0, 0.0), "OutOfRange")),
        },
        ArgCase {
            name: "sweep_too_many_points",
            args: &[
                "sweep",
                "{trainer}",
                "--speed",
                "50:60:18446744073709551615",
                "--altitude",
                "0:1000:3",
                "--out",
                "{dir}/s.csv",
            ],
            words: &["--speed, --altitude", "more than a sweep takes"],
            lib: None,
        },
        ArgCase {
            name: "sweep_unknown_output_format",
            args: &[
                "sweep",
                "{trainer}",
                "--speed",
                "50:60:2",
                "--altitude",
                "0:1000:2",
                "--out",
                "{dir}/s.xlsx",
            ],
            words: &["--out", "unknown output format", ".xlsx"],
            lib: None,
        },
        ArgCase {
            name: "unknown_format",
            args: &["linearize", "{navion}", "--format", "docx"],
            words: &["--format", "docx"],
            lib: None,
        },
        ArgCase {
            name: "unknown_trim_format",
            args: &["trim", "{trainer}", "--speed", "60", "--format", "yaml"],
            words: &["--format", "yaml"],
            lib: None,
        },
        ArgCase {
            name: "unknown_output_name",
            args: &[
                "linearize",
                "{navion}",
                "--format",
                "csv",
                "--outputs",
                "Va,speed",
            ],
            words: &["--outputs", "speed"],
            lib: None,
        },
        ArgCase {
            name: "unknown_tf_output",
            args: &["tf", "{navion}", "--output", "height", "--input", "de"],
            words: &["--output", "height"],
            lib: None,
        },
        ArgCase {
            name: "unknown_tf_input",
            args: &["tf", "{navion}", "--output", "q", "--input", "flaps"],
            words: &["--input", "flaps"],
            lib: None,
        },
        ArgCase {
            name: "unknown_plot_format",
            args: &["plot", "poles", "{navion}", "-o", "{dir}/poles.pdf"],
            words: &["poles.pdf", ".pdf"],
            lib: None,
        },
        ArgCase {
            name: "bad_digits",
            args: &[
                "linearize",
                "{navion}",
                "--format",
                "latex",
                "--digits",
                "0",
            ],
            words: &["--digits", "0"],
            lib: None,
        },
        ArgCase {
            name: "nan_amplitude",
            args: &[
                "plot",
                "response",
                "{navion}",
                "-o",
                "{dir}/r.svg",
                "--amplitude",
                "nan",
            ],
            words: &["--amplitude", "nan"],
            lib: None,
        },
        ArgCase {
            name: "two_manoeuvres",
            args: &[
                "trim",
                "{trainer}",
                "--speed",
                "60",
                "--bank",
                "0.3",
                "--pull-up",
                "2",
            ],
            words: &["--bank", "--pull-up", "at most one"],
            lib: None,
        },
        ArgCase {
            name: "bank_at_90_degrees",
            args: &[
                "trim",
                "{trainer}",
                "--speed",
                "60",
                "--bank",
                "1.5707963267948966",
            ],
            words: &["--bank", "pi/2"],
            lib: Some((
                || {
                    flightlin::analysis::trim::FlightCondition::bank(
                        60.0,
                        0.0,
                        std::f64::consts::FRAC_PI_2,
                    )
                    .validate()
                },
                "OutOfRange",
            )),
        },
        ArgCase {
            name: "missing_file",
            args: &["linearize", "{dir}/nonexistent.toml"],
            words: &["nonexistent.toml", "cannot read"],
            lib: Some((
                || aircraft_file::load("/nonexistent/x.toml").map(|_| ()),
                "File",
            )),
        },
        ArgCase {
            name: "unknown_file_type",
            args: &["linearize", "{dir}/aircraft.yaml"],
            words: &["aircraft.yaml", ".toml or .json"],
            lib: Some((|| aircraft_file::load("aircraft.yaml").map(|_| ()), "File")),
        },
        ArgCase {
            name: "unknown_subcommand",
            args: &["linearise", "{navion}"],
            words: &["linearise"],
            lib: None,
        },
    ]
}

#[test]
fn command_line_values() {
    for c in arg_cases() {
        let dir = fresh_dir(c.name);
        let d = dir.display().to_string();
        let args: Vec<String> = c
            .args
            .iter()
            .map(|a| {
                a.replace("{trainer}", &manifest("aircraft/trainer.toml"))
                    .replace("{navion}", &manifest("aircraft/navion.toml"))
                    .replace("{dir}", &d)
            })
            .collect();
        if c.name == "unknown_file_type" {
            std::fs::write(dir.join("aircraft.yaml"), NAVION_TOML).expect("written");
        }
        let words: Vec<String> = c.words.iter().map(|s| s.to_string()).collect();
        check_run(c.name, &dir, &args, &words);
        // in-process, the library's entry point of the binary
        let before = listing(&dir);
        let (mut out, mut err) = (Vec::new(), Vec::new());
        let status = flightlin::cli::run(
            std::iter::once("flightlin".to_string()).chain(args.iter().cloned()),
            &mut out,
            &mut err,
        );
        assert_eq!(status, 2, "{}: in-process status", c.name);
        assert!(out.is_empty(), "{}: in-process stdout", c.name);
        let err = String::from_utf8_lossy(&err);
        for w in &words {
            assert!(
                err.contains(w.as_str()),
                "{}: in-process stderr lacks {w:?}: {err}",
                c.name
            );
        }
        assert_eq!(listing(&dir), before, "{}: in-process files", c.name);
        if let Some((f, expected)) = c.lib {
            match f() {
                Err(e) => assert_eq!(variant(&e), expected, "{}: {e}", c.name),
                Ok(()) => panic!("{}: the library accepted it", c.name),
            }
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}

// ---------------------------------------------------------------------------
// Numerical edge cases of the nonlinear model that are input errors.

/// A trim that converges outside a table with the `error` policy is refused
/// with the table and the quantity named; one inside it is accepted.
#[test]
fn trim_outside_an_error_table_is_reported() {
    let table = "\n[[aero.CL.tables]]\nargs = [\"alpha\"]\nalpha = [-0.1, 0.1]\nvalues = [0.0, 0.0]\nout_of_range = \"error\"\n";
    let text = format!("{TRAINER}{table}");
    let ac = buildup::parse(&text, "t.toml", "t").expect("valid");
    let opts = flightlin::analysis::trim::TrimOptions::default();
    assert!(flightlin::analysis::trim::trim(
        &ac,
        &flightlin::analysis::trim::FlightCondition::level(60.0, 1000.0),
        &opts
    )
    .is_ok());
    match flightlin::analysis::trim::trim(
        &ac,
        &flightlin::analysis::trim::FlightCondition::level(30.0, 1000.0),
        &opts,
    ) {
        Err(Error::OutOfRange {
            field,
            value,
            reason,
        }) => {
            assert_eq!(field, "alpha");
            assert!(value > 0.1, "{value}");
            assert!(reason.contains("aero.CL.tables[0]"), "{reason}");
        }
        other => panic!("expected OutOfRange, got {other:?}"),
    }
    // and through the binary: exit 2, the table named
    let dir = fresh_dir("table_range");
    let f = dir.join("t.toml");
    std::fs::write(&f, &text).expect("written");
    let shown = f.display().to_string();
    let args: Vec<String> = ["trim", &shown, "--speed", "30", "--altitude", "1000"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    check_run(
        "table_range",
        &dir,
        &args,
        &[
            "alpha".into(),
            "aero.CL.tables[0]".into(),
            "out of range".into(),
        ],
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Zero and near-zero airspeed in the build-up model: `sqrt` and `atan2`
/// have no derivative at `V_a = 0`; the model's domain check names the
/// airspeed (or alpha at `U = W = 0`), a trim asked there is refused by
/// the condition's check or fails with a typed error, never a NaN trim.
#[test]
fn zero_airspeed_in_the_build_up_model() {
    use flightlin::aero::buildup::{check_air_data, ModelChecks, MIN_AIRSPEED};
    use flightlin::model::aerodynamics::{AirData, Ambient};
    use nalgebra::{SVector, Vector3};
    let ac = buildup::parse(TRAINER, "trainer.toml", "trainer").expect("valid");
    let air = |v: Vector3<f64>| {
        AirData::new(
            v,
            Vector3::zeros(),
            Vector3::zeros(),
            SVector::<f64, 4>::new(0.5, 0.0, 0.0, 0.0),
            Ambient::density(1.225),
        )
    };
    for (v, words) in [
        (Vector3::zeros(), "no derivative"),
        (Vector3::new(1e-9, 0.0, 1e-9), "no derivative"),
        // NaN is named as such, not as a too small airspeed
        (Vector3::new(f64::NAN, 0.0, 0.0), "not finite"),
    ] {
        match ac.aero.check_domain(&air(v)) {
            Err(Error::OutOfRange { field, reason, .. }) => {
                assert_eq!(field, "airspeed");
                assert!(reason.contains(words), "{reason}");
            }
            other => panic!("{v:?}: expected OutOfRange airspeed, got {other:?}"),
        }
    }
    // pure sideslip: U = W = 0, V = 30 m/s
    match check_air_data(&Vector3::new(0.0, 30.0, 0.0)) {
        Err(Error::OutOfRange { field, .. }) => assert!(field.contains("alpha"), "{field}"),
        other => panic!("expected OutOfRange alpha, got {other:?}"),
    }
    assert!(check_air_data(&Vector3::new(60.0, 0.0, 2.0)).is_ok());
    assert!(check_air_data(&Vector3::new(2.0 * MIN_AIRSPEED, 0.0, 0.0)).is_ok());
    // the check before a solve
    for v in [0.0, 1e-300, 1e-9, -1.0, f64::NAN] {
        match ac.aero.check_airspeed(v) {
            Err(Error::OutOfRange { field, .. }) => assert_eq!(field, "airspeed"),
            other => panic!("V = {v}: {other:?}"),
        }
    }
    assert!(ac.aero.check_airspeed(60.0).is_ok());
    // trims at and near zero airspeed in the library: a typed error, never
    // a trim (the solver itself does not call check_airspeed yet, so the
    // error may be the solver's)
    let opts = flightlin::analysis::trim::TrimOptions::default();
    for v in [0.0, 1e-300, 1e-9, 1e-3] {
        let c = flightlin::analysis::trim::FlightCondition::level(v, 1000.0);
        match flightlin::analysis::trim::trim(&ac, &c, &opts) {
            Ok(t) => panic!("V = {v}: trimmed at {:?}", t.state),
            Err(e) => assert!(
                matches!(
                    e,
                    Error::OutOfRange { .. }
                        | Error::TrimNotConverged { .. }
                        | Error::EulerSingularity { .. }
                ),
                "V = {v}: {e:?}"
            ),
        }
    }
    // through the binary: exit 2, the airspeed and the option named
    let dir = fresh_dir("zero_airspeed");
    for cmd in ["trim", "linearize", "derivatives"] {
        let args: Vec<String> = [cmd, &manifest("aircraft/trainer.toml"), "--speed", "1e-9"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        check_run(
            "zero_airspeed",
            &dir,
            &args,
            &["--speed".into(), "airspeed".into(), "no derivative".into()],
        );
    }
    let args: Vec<String> = [
        "sweep",
        &manifest("aircraft/trainer.toml"),
        "--speed",
        "1e-9:60:3",
        "--altitude",
        "0",
        "--out",
        &dir.join("s.csv").display().to_string(),
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    check_run(
        "zero_airspeed_sweep",
        &dir,
        &args,
        &["--speed".into(), "airspeed".into()],
    );
    let _ = std::fs::remove_dir_all(&dir);
}
