//! The export formats of `linearize`, `tf` and `plot`, run as a user would
//! run them on `aircraft/navion.toml`: every export parses back to the bits
//! of the JSON report, the transfer functions have the structure physics
//! demands, each plot kind writes its file and prints its path, bad option
//! values are exit status 2 naming the option, and a plot that cannot be
//! written is exit status 1 and leaves no file.

use crate::common;
use flightlin::io::export::{parse_csv, parse_markdown, parse_matlab, parse_python, ParsedMatrix};
use nalgebra::DMatrix;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

const NAVION: &str = "aircraft/navion.toml";

fn run(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_flightlin"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the binary runs");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// Run, expect success, return stdout.
fn ok(args: &[&str]) -> String {
    let (code, out, err) = run(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    assert!(!out.trim().is_empty(), "{args:?}: empty output");
    out
}

/// Run, expect an input error (exit 2, nothing on stdout) whose message
/// contains every string of `must`.
fn input_error(args: &[&str], must: &[&str]) {
    let (code, out, err) = run(args);
    assert_eq!(code, 2, "{args:?}: stdout {out} stderr {err}");
    assert!(out.is_empty(), "{args:?}: stdout not empty: {out}");
    for m in must {
        assert!(err.contains(m), "{args:?}: stderr lacks {m:?}: {err}");
    }
}

/// A unique temporary directory, removed with its contents on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> Self {
        use std::sync::atomic::{AtomicUsize, Ordering};
        static N: AtomicUsize = AtomicUsize::new(0);
        let p = std::env::temp_dir().join(format!(
            "flightlin-cli-tools-{}-{}-{tag}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).expect("temp dir created");
        Self(p)
    }
    fn join(&self, name: &str) -> String {
        self.0.join(name).display().to_string()
    }
    /// The names of the entries of the directory, sorted.
    fn entries(&self) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(&self.0)
            .expect("temp dir readable")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

// ---------------------------------------------------------------------------
// an exact JSON reader: numbers kept as text and parsed by `str::parse`
// (correctly rounded), since serde_json's default float parsing may be one
// bit off

#[derive(Debug, Clone)]
enum Json {
    Num(f64),
    Str(String),
    Arr(Vec<Json>),
    Obj(BTreeMap<String, Json>),
    Other,
}

struct Reader<'a> {
    s: &'a [u8],
    i: usize,
}

impl Reader<'_> {
    fn ws(&mut self) {
        while self.i < self.s.len() && self.s[self.i].is_ascii_whitespace() {
            self.i += 1;
        }
    }
    fn value(&mut self) -> Json {
        self.ws();
        match self.s[self.i] {
            b'{' => {
                self.i += 1;
                let mut m = BTreeMap::new();
                loop {
                    self.ws();
                    if self.s[self.i] == b'}' {
                        self.i += 1;
                        break;
                    }
                    let Json::Str(k) = self.value() else {
                        panic!("object key at {}", self.i)
                    };
                    self.ws();
                    assert_eq!(self.s[self.i], b':');
                    self.i += 1;
                    let v = self.value();
                    m.insert(k, v);
                    self.ws();
                    if self.s[self.i] == b',' {
                        self.i += 1;
                    }
                }
                Json::Obj(m)
            }
            b'[' => {
                self.i += 1;
                let mut v = Vec::new();
                loop {
                    self.ws();
                    if self.s[self.i] == b']' {
                        self.i += 1;
                        break;
                    }
                    v.push(self.value());
                    self.ws();
                    if self.s[self.i] == b',' {
                        self.i += 1;
                    }
                }
                Json::Arr(v)
            }
            b'"' => {
                self.i += 1;
                let mut out = String::new();
                while self.s[self.i] != b'"' {
                    if self.s[self.i] == b'\\' {
                        self.i += 1;
                    }
                    out.push(self.s[self.i] as char);
                    self.i += 1;
                }
                self.i += 1;
                Json::Str(out)
            }
            b't' | b'f' | b'n' => {
                while self.i < self.s.len() && self.s[self.i].is_ascii_alphabetic() {
                    self.i += 1;
                }
                Json::Other
            }
            _ => {
                let start = self.i;
                while self.i < self.s.len()
                    && matches!(
                        self.s[self.i],
                        b'-' | b'+' | b'.' | b'e' | b'E' | b'0'..=b'9'
                    )
                {
                    self.i += 1;
                }
                let t = std::str::from_utf8(&self.s[start..self.i]).expect("ascii");
                Json::Num(t.parse().unwrap_or_else(|_| panic!("number {t}")))
            }
        }
    }
}

fn parse_json(text: &str) -> Json {
    Reader {
        s: text.as_bytes(),
        i: 0,
    }
    .value()
}

impl Json {
    fn get(&self, k: &str) -> &Json {
        match self {
            Json::Obj(m) => m.get(k).unwrap_or_else(|| panic!("no key {k}")),
            _ => panic!("not an object looking for {k}"),
        }
    }
    fn matrix(&self) -> DMatrix<f64> {
        let Json::Arr(rows) = self else {
            panic!("not an array")
        };
        let rows: Vec<Vec<f64>> = rows
            .iter()
            .map(|r| match r {
                Json::Arr(v) => v
                    .iter()
                    .map(|x| match x {
                        Json::Num(n) => *n,
                        _ => panic!("not a number"),
                    })
                    .collect(),
                _ => panic!("not a row"),
            })
            .collect();
        DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
    }
    fn num(&self) -> Option<f64> {
        match self {
            Json::Num(n) => Some(*n),
            _ => None,
        }
    }
    fn pairs(&self) -> Vec<(f64, f64)> {
        let Json::Arr(v) = self else {
            panic!("not an array")
        };
        v.iter()
            .map(|p| match p {
                Json::Arr(x) => (x[0].num().unwrap(), x[1].num().unwrap()),
                _ => panic!("not a pair"),
            })
            .collect()
    }
}

/// Bit-for-bit equality (so `-0.0` and `0.0` differ, as they would in a
/// round trip).
fn assert_bits(got: &DMatrix<f64>, want: &DMatrix<f64>, what: &str) {
    assert_eq!(got.shape(), want.shape(), "{what}: shape");
    for (k, (g, w)) in got.iter().zip(want.iter()).enumerate() {
        assert_eq!(g.to_bits(), w.to_bits(), "{what}[{k}]: {g:e} vs {w:e}");
    }
}

fn find<'a>(parsed: &'a [ParsedMatrix], model: &str, matrix: &str) -> &'a ParsedMatrix {
    parsed
        .iter()
        .find(|p| p.model == model && p.matrix == matrix)
        .unwrap_or_else(|| panic!("no {model}:{matrix}"))
}

/// The A and B of the JSON report for the export's model names.
fn report_matrices() -> Vec<(&'static str, &'static str, DMatrix<f64>)> {
    let json = parse_json(&ok(&["linearize", NAVION, "--format", "json"]));
    let mut out = Vec::new();
    for (model, key) in [
        ("full", "full"),
        ("lon", "longitudinal"),
        ("lat", "lateral"),
    ] {
        for m in ["A", "B"] {
            out.push((model, m, json.get(key).get(m).matrix()));
        }
    }
    out
}

// ---------------------------------------------------------------------------
// linearize --format ...

#[test]
fn csv_export_matches_the_json_report_bit_for_bit() {
    let text = ok(&["linearize", NAVION, "--format", "csv"]);
    let parsed = parse_csv(&text).expect("the CSV parses");
    // full, lon, lat: A, B, C, D each
    assert_eq!(parsed.len(), 12, "{text}");
    for (model, m, want) in report_matrices() {
        assert_bits(
            &find(&parsed, model, m).values,
            &want,
            &format!("csv {model}:{m}"),
        );
    }
    // the full model has every output by default; lon and lat their states
    let c = find(&parsed, "full", "C");
    assert_eq!(c.values.shape(), (16, 9));
    assert_eq!(
        &c.rows[..7],
        ["Va", "alpha", "beta", "gamma", "hdot", "nz", "ny"]
    );
    assert_eq!(find(&parsed, "full", "D").values.shape(), (16, 4));
    assert_eq!(
        find(&parsed, "lat", "C").rows,
        ["beta", "p", "r", "phi", "psi"]
    );
    // level flight at the reference: the airspeed row of C is (1, 0, ..., 0)
    let va: Vec<f64> = c.values.row(0).iter().copied().collect();
    assert_eq!(va[0], 1.0);
    assert!(va[1..].iter().all(|x| *x == 0.0), "{va:?}");

    // --outputs chooses the rows of the full model's C and D
    let text = ok(&[
        "linearize",
        NAVION,
        "--format",
        "csv",
        "--outputs",
        "Va,alpha,nz",
    ]);
    let parsed = parse_csv(&text).unwrap();
    let c = find(&parsed, "full", "C");
    assert_eq!(c.rows, ["Va", "alpha", "nz"]);
    assert_eq!(c.values.shape(), (3, 9));
    assert_eq!(find(&parsed, "full", "D").values.shape(), (3, 4));
}

#[test]
fn markdown_and_latex_exports_parse_and_take_digits() {
    let want = report_matrices();
    let text = ok(&["linearize", NAVION, "--format", "markdown"]);
    assert!(text.contains("## full") && text.contains("## lon") && text.contains("## lat"));
    let parsed = parse_markdown(&text).expect("the Markdown parses");
    for (model, m, w) in &want {
        assert_bits(
            &find(&parsed, model, m).values,
            w,
            &format!("markdown {model}:{m}"),
        );
    }
    // four significant digits: within 5e-4 relative, and shorter
    let short = ok(&["linearize", NAVION, "--format", "md", "--digits", "4"]);
    assert!(short.len() < text.len());
    for p in parse_markdown(&short).unwrap() {
        if p.matrix != "A" && p.matrix != "B" {
            continue;
        }
        let w = &want
            .iter()
            .find(|(mo, ma, _)| *mo == p.model && *ma == p.matrix)
            .unwrap()
            .2;
        for (g, w) in p.values.iter().zip(w.iter()) {
            assert!((g - w).abs() <= 5e-4 * w.abs(), "{g} vs {w}");
        }
    }

    let tex = ok(&["linearize", NAVION, "--format", "latex"]);
    assert!(tex.contains("\\begin{bmatrix}"));
    assert_eq!(
        tex.matches("\\begin{bmatrix}").count(),
        tex.matches("\\end{bmatrix}").count()
    );
    // the chapter's symbols label the rows of the decoupled forms
    for sym in [
        "\\dot{u} \\\\ \\dot{\\alpha} \\\\ \\dot{q} \\\\ \\dot{\\theta}",
        "\\delta_e",
        "\\dot{\\beta}",
        "% model `lon`",
        "% model `lat`",
    ] {
        assert!(tex.contains(sym), "missing {sym}");
    }
    // the numbers of the longitudinal A, in order, are the report's
    let lon_a = &want.iter().find(|w| w.0 == "lon" && w.1 == "A").unwrap().2;
    let lon = &tex[tex.find("% model `lon`").unwrap()..];
    let block = latex_matrices(lon);
    assert_bits(&block[0], lon_a, "latex lon:A");
    let short = ok(&["linearize", NAVION, "--format", "tex", "--digits", "3"]);
    assert!(short.len() < tex.len());
}

/// The multi-line `bmatrix` blocks of a LaTeX export, in order.
fn latex_matrices(text: &str) -> Vec<DMatrix<f64>> {
    let mut out = Vec::new();
    let mut lines = text.lines();
    while let Some(l) = lines.next() {
        if l != "\\begin{bmatrix}" {
            continue;
        }
        let mut rows: Vec<Vec<f64>> = Vec::new();
        for r in lines.by_ref() {
            if r == "\\end{bmatrix}" {
                break;
            }
            let r = r.trim().trim_end_matches("\\\\").trim();
            rows.push(
                r.split(" & ")
                    .map(|v| {
                        v.replace(" \\times 10^{", "e")
                            .replace('}', "")
                            .parse::<f64>()
                            .unwrap_or_else(|_| panic!("latex number {v}"))
                    })
                    .collect(),
            );
        }
        out.push(DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| {
            rows[i][j]
        }));
    }
    out
}

#[test]
fn matlab_and_python_scripts_parse_and_build_the_models() {
    let want = report_matrices();
    let m = ok(&["linearize", NAVION, "--format", "matlab"]);
    for name in ["full", "lon", "lat"] {
        assert!(
            m.contains(&format!(
                "\n{name} = ss({name}_A, {name}_B, {name}_C, {name}_D, 'StateName'"
            )),
            "ss for {name}"
        );
    }
    let parsed = parse_matlab(&m).expect("the MATLAB script parses");
    for (model, mat, w) in &want {
        assert_bits(
            &find(&parsed, model, mat).values,
            w,
            &format!("matlab {model}:{mat}"),
        );
    }

    let py = ok(&["linearize", NAVION, "--format", "python"]);
    assert!(py.contains("control.ss("));
    let imports: Vec<&str> = py
        .lines()
        .filter(|l| l.starts_with("import") || l.starts_with("from"))
        .collect();
    assert_eq!(imports, ["import numpy as np", "import control"]);
    let tops: Vec<&str> = py
        .lines()
        .filter_map(|l| l.strip_suffix(" = control.ss("))
        .collect();
    assert_eq!(tops, ["full", "lon", "lat"], "one top-level ss per model");
    let parsed = parse_python(&py).expect("the Python script parses");
    for (model, mat, w) in &want {
        assert_bits(
            &find(&parsed, model, mat).values,
            w,
            &format!("python {model}:{mat}"),
        );
    }

    if !common::python_with_control() {
        eprintln!("note: python3 with numpy and control not available; the script was checked by parsing only");
        return;
    }
    // python-control builds the models with these names and these numbers
    let dir = TempDir::new("python");
    let script = dir.join("models.py");
    let mut text = py.clone();
    text.push_str(
        "\nfor _n, _s in [('full', full), ('lon', lon), ('lat', lat)]:\n\
         \x20   print(_n, '|'.join(_s.state_labels), '|'.join(_s.input_labels), len(_s.output_labels), ' '.join(repr(float(v)) for v in np.asarray(_s.A, dtype=float).flatten()))\n",
    );
    std::fs::write(&script, text).unwrap();
    let out = Command::new("python3").arg(&script).output().unwrap();
    assert!(
        out.status.success(),
        "python failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), 3, "{stdout}");
    for l in lines {
        let f: Vec<&str> = l.split(' ').collect();
        let (states, inputs, n_out) = match f[0] {
            "full" => ("U|V|W|p|q|r|phi|theta|psi", "dT|de|da|dr", "16"),
            "lon" => ("u|alpha|q|theta", "dT|de", "4"),
            _ => ("beta|p|r|phi|psi", "da|dr", "5"),
        };
        assert_eq!((f[1], f[2], f[3]), (states, inputs, n_out), "{l}");
        let a = &want.iter().find(|w| w.0 == f[0] && w.1 == "A").unwrap().2;
        let vals: Vec<f64> = f[4..].iter().map(|v| v.parse().unwrap()).collect();
        let n = a.nrows();
        assert_bits(
            &DMatrix::from_row_slice(n, n, &vals),
            a,
            &format!("python-control {}", f[0]),
        );
    }
}

#[test]
fn bad_linearize_options_are_named() {
    input_error(
        &["linearize", NAVION, "--format", "yaml"],
        &[
            "--format", "yaml", "csv", "markdown", "latex", "matlab", "python",
        ],
    );
    input_error(
        &["linearize", NAVION, "--format", "csv", "--outputs", "Va,vv"],
        &["--outputs", "vv", "Va", "alpha", "nz"],
    );
    input_error(
        &["linearize", NAVION, "--format", "csv", "--digits", "4"],
        &["--digits"],
    );
    input_error(
        &["linearize", NAVION, "--format", "json", "--digits", "4"],
        &["--digits"],
    );
    input_error(
        &["linearize", NAVION, "--format", "latex", "--digits", "0"],
        &["--digits"],
    );
    input_error(&["linearize", NAVION, "--outputs", "Va"], &["--outputs"]);
}

// ---------------------------------------------------------------------------
// tf

fn tf_json(output: &str, input: &str) -> Json {
    parse_json(&ok(&[
        "tf", NAVION, "--output", output, "--input", input, "--format", "json",
    ]))
}

fn coefficients(v: &Json) -> Vec<f64> {
    let Json::Arr(a) = v else {
        panic!("not an array")
    };
    a.iter().map(|x| x.num().unwrap()).collect()
}

/// In level flight (phi0 = 0) the kinematics give theta' = q exactly, so
/// q(s) = s theta(s): q/de = s (theta/de). The numerator of q/de is that of
/// theta/de times s, so it has a zero at s = 0 and G(0) = 0 * (theta/de)(0)
/// = 0, a finite gain, because theta/de has a finite static gain (the
/// longitudinal A is not singular: no integrator between de and theta).
#[test]
fn q_over_de_has_a_zero_at_the_origin_and_zero_static_gain() {
    let text = ok(&["tf", NAVION, "--output", "q", "--input", "de"]);
    assert!(text.starts_with("q/de = ("), "{text}");
    assert!(text.contains("static gain G(0): 0 rad/s per rad"), "{text}");
    assert!(text.contains("[rad/s per rad]"));

    let q = tf_json("q", "de");
    let theta = tf_json("theta", "de");
    let g0 = q.get("static_gain").num().expect("finite static gain");
    let k = q.get("gain").num().unwrap();
    assert!(g0.abs() <= 1e-12 * k.abs(), "G(0) = {g0}");
    let zeros = q.get("zeros").pairs();
    assert!(
        zeros.iter().any(|(re, im)| re.hypot(*im) <= 1e-12),
        "no zero at 0: {zeros:?}"
    );
    // the fourth-order longitudinal path (the lateral states cancel)
    assert_eq!(coefficients(q.get("den")).len(), 5);
    // num(q/de) = s num(theta/de), den equal
    let (nq, nt) = (coefficients(q.get("num")), coefficients(theta.get("num")));
    assert_eq!(nq.len(), nt.len() + 1, "{nq:?} vs {nt:?}");
    assert!(nq.last().unwrap().abs() <= 1e-12 * nq[0].abs());
    for (a, b) in nq.iter().zip(&nt) {
        assert!((a - b).abs() <= 1e-9 * b.abs().max(1e-12), "{a} vs {b}");
    }
    assert_eq!(coefficients(q.get("den")), coefficients(theta.get("den")));
    let gt = theta.get("static_gain").num().expect("theta/de is finite");
    assert!(gt.is_finite() && gt != 0.0);

    // --full keeps all nine states; the static gain is the same
    let full = ok(&[
        "tf", NAVION, "--output", "q", "--input", "de", "--full", "--digits", "4",
    ]);
    assert!(full.contains("s^9"), "{full}");
    assert!(full.contains("static gain G(0): 0 rad/s per rad"), "{full}");
}

/// The heading integrates the yaw rate (psi' = r cos(phi)/cos(theta) = r in
/// level flight): psi/dr has a pole at s = 0 and no finite static gain.
#[test]
fn psi_over_dr_has_an_unbounded_static_gain() {
    let text = ok(&["tf", NAVION, "--output", "psi", "--input", "dr"]);
    assert!(text.contains("static gain G(0): unbounded"), "{text}");
    let j = tf_json("psi", "dr");
    assert!(matches!(j.get("static_gain"), Json::Other), "null expected");
    assert!(j.get("poles").pairs().contains(&(0.0, 0.0)));
}

#[test]
fn bad_tf_options_are_named() {
    input_error(
        &["tf", NAVION, "--output", "qq", "--input", "de"],
        &["--output", "qq", "Va", "theta"],
    );
    input_error(
        &["tf", NAVION, "--output", "q", "--input", "dx"],
        &["--input", "dx", "de", "dr"],
    );
    input_error(
        &[
            "tf", NAVION, "--output", "q", "--input", "de", "--format", "json", "--digits", "3",
        ],
        &["--digits"],
    );
    input_error(
        &[
            "tf", NAVION, "--output", "q", "--input", "de", "--digits", "30",
        ],
        &["--digits", "17"],
    );
    input_error(&["tf", NAVION, "--input", "de"], &["--output"]);
}

// ---------------------------------------------------------------------------
// plot

const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n'];

/// Run a plot, check that its first line is the path and the file is there
/// in the right format; return the whole output.
fn plot_ok(args: &[&str], path: &str) -> String {
    let out = ok(args);
    assert_eq!(out.lines().next(), Some(path), "{out}");
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    if path.ends_with(".png") {
        assert_eq!(bytes[..8], PNG_SIGNATURE, "{path}");
        assert!(bytes.len() > 10_000, "{path}: {} bytes", bytes.len());
    } else {
        let s = String::from_utf8(bytes).expect("SVG is text");
        assert!(s.starts_with("<svg"), "{path}: {}", &s[..s.len().min(60)]);
        assert!(s.contains("width=\"800\"") && s.contains("height=\"600\""));
    }
    out
}

#[test]
fn every_plot_kind_writes_its_file_and_prints_its_path() {
    let dir = TempDir::new("plots");
    let p = dir.join("poles.svg");
    plot_ok(&["plot", "poles", NAVION, "-o", &p], &p);
    assert!(std::fs::read_to_string(&p)
        .unwrap()
        .contains("short period"));
    let p = dir.join("poles.png");
    plot_ok(&["plot", "poles", NAVION, "-o", &p], &p);

    let p = dir.join("response.svg");
    let out = plot_ok(
        &[
            "plot",
            "response",
            NAVION,
            "-o",
            &p,
            "--input",
            "de",
            "--amplitude-deg",
            "2",
        ],
        &p,
    );
    assert!(
        out.contains("elevator doublet") && out.contains("max|nl-lin|"),
        "{out}"
    );
    for s in ["U ", "theta "] {
        assert!(out.lines().any(|l| l.starts_with(s)), "row {s}: {out}");
    }
    let p = dir.join("response_step.png");
    let out = plot_ok(
        &[
            "plot",
            "response",
            NAVION,
            "-o",
            &p,
            "--input",
            "dr",
            "--signal",
            "step",
            "--amplitude",
            "0.01",
            "--duration",
            "5",
            "--states",
            "V,r",
        ],
        &p,
    );
    assert!(out.contains("rudder step"), "{out}");
    let p = dir.join("response_impulse.svg");
    let out = plot_ok(
        &[
            "plot", "response", NAVION, "-o", &p, "--input", "da", "--signal", "impulse",
        ],
        &p,
    );
    assert!(out.contains("aileron impulse"), "{out}");

    let p = dir.join("shape.svg");
    plot_ok(
        &["plot", "shape", NAVION, "-o", &p, "--mode", "dutch roll"],
        &p,
    );
    let p = dir.join("shape.png");
    plot_ok(
        &["plot", "shape", NAVION, "-o", &p, "--mode", "Short_Period"],
        &p,
    );

    let p = dir.join("sweep.svg");
    let out = plot_ok(
        &[
            "plot",
            "sweep",
            NAVION,
            "-o",
            &p,
            "--mode",
            "short period",
            "--mode",
            "dutch roll",
            "--from",
            "35",
            "--to",
            "105",
            "--steps",
            "14",
        ],
        &p,
    );
    let rows = out
        .lines()
        .filter(|l| l.starts_with("short period "))
        .count();
    assert_eq!(rows, 15, "{out}");

    // no extension: .svg is appended
    let p = dir.join("bare");
    let out = ok(&["plot", "poles", NAVION, "-o", &p]);
    assert_eq!(out.trim_end(), format!("{p}.svg"));
    assert!(Path::new(&format!("{p}.svg")).exists());
    // nothing but the plots (no temporary files) is left in the directory
    assert_eq!(
        dir.entries(),
        [
            "bare.svg",
            "poles.png",
            "poles.svg",
            "response.svg",
            "response_impulse.svg",
            "response_step.png",
            "shape.png",
            "shape.svg",
            "sweep.svg"
        ]
    );
}

/// At the file's own speed the sweep is the file's aircraft: its first
/// point is what `flightlin modes` reports.
#[test]
fn sweep_passes_through_the_files_reference() {
    let dir = TempDir::new("sweep");
    let p = dir.join("s.svg");
    let out = plot_ok(
        &[
            "plot", "sweep", NAVION, "-o", &p, "--mode", "phugoid", "--from", "53.6448", "--to",
            "60", "--steps", "1",
        ],
        &p,
    );
    let row: Vec<f64> = out
        .lines()
        .find(|l| l.starts_with("phugoid "))
        .expect("a phugoid row")
        .split_whitespace()
        .skip(1)
        .map(|x| x.parse().unwrap())
        .collect();
    let modes: serde_json::Value =
        serde_json::from_str(&ok(&["modes", NAVION, "--format", "json"])).unwrap();
    let ph = modes["longitudinal"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["name"] == "phugoid")
        .unwrap();
    assert!((row[0] - 53.6448).abs() < 1e-9);
    assert!((row[1] - ph["wn"].as_f64().unwrap()).abs() < 1e-6, "{out}");
    assert!(
        (row[2] - ph["zeta"].as_f64().unwrap()).abs() < 1e-6,
        "{out}"
    );
}

#[test]
fn bad_plot_options_are_named_and_write_nothing() {
    let dir = TempDir::new("bad");
    let p = dir.join("x.svg");
    let cases: Vec<(Vec<&str>, Vec<&str>)> = vec![
        (
            vec!["plot", "poles", NAVION, "-o", "x.pdf"],
            vec!["--output", ".pdf", ".svg", ".png"],
        ),
        (
            vec!["plot", "shape", NAVION, "-o", &p, "--mode", "wobble"],
            vec!["--mode", "wobble", "dutch roll"],
        ),
        (vec!["plot", "shape", NAVION, "-o", &p], vec!["--mode"]),
        (
            vec!["plot", "response", NAVION, "-o", &p, "--duration", "-1"],
            vec!["--duration"],
        ),
        (
            vec!["plot", "response", NAVION, "-o", &p, "--duration", "1e6"],
            vec!["--duration"],
        ),
        (
            vec!["plot", "response", NAVION, "-o", &p, "--amplitude", "nan"],
            vec!["--amplitude"],
        ),
        (
            vec!["plot", "response", NAVION, "-o", &p, "--input", "flaps"],
            vec!["--input", "de"],
        ),
        (
            vec!["plot", "response", NAVION, "-o", &p, "--signal", "ramp"],
            vec!["--signal", "doublet"],
        ),
        (
            vec![
                "plot", "response", NAVION, "-o", &p, "--signal", "step", "--width", "1",
            ],
            vec!["--width"],
        ),
        (
            vec!["plot", "response", NAVION, "-o", &p, "--width", "0"],
            vec!["--width"],
        ),
        (
            vec!["plot", "response", NAVION, "-o", &p, "--start", "-2"],
            vec!["--start"],
        ),
        (
            vec!["plot", "response", NAVION, "-o", &p, "--states", "U,X"],
            vec!["--states", "theta"],
        ),
        (
            vec![
                "plot",
                "response",
                NAVION,
                "-o",
                &p,
                "--input",
                "dT",
                "--amplitude-deg",
                "1",
            ],
            vec!["--amplitude-deg"],
        ),
        (
            vec![
                "plot", "sweep", NAVION, "-o", &p, "--mode", "phugoid", "--from", "50", "--to",
                "40",
            ],
            vec!["--to", "--from"],
        ),
        (
            vec![
                "plot", "sweep", NAVION, "-o", &p, "--mode", "phugoid", "--from", "0", "--to", "40",
            ],
            vec!["--from"],
        ),
        (
            vec![
                "plot", "sweep", NAVION, "-o", &p, "--mode", "phugoid", "--from", "40", "--to",
                "50", "--steps", "0",
            ],
            vec!["--steps"],
        ),
        (
            vec![
                "plot", "sweep", NAVION, "-o", &p, "--mode", "wobble", "--from", "40", "--to", "50",
            ],
            vec!["--mode", "wobble"],
        ),
        (vec!["plot", "poles"], vec!["--output"]),
        (vec!["plot", "spectrum", NAVION, "-o", &p], vec!["spectrum"]),
    ];
    for (args, must) in &cases {
        input_error(args, must);
    }
    assert!(dir.entries().is_empty(), "{:?}", dir.entries());
}

#[test]
fn an_unwritable_plot_path_is_exit_1_and_leaves_no_file() {
    let dir = TempDir::new("unwritable");
    std::fs::write(dir.0.join("file.txt"), "not a directory").unwrap();
    std::fs::create_dir(dir.0.join("taken.svg")).unwrap();
    for target in [
        dir.join("file.txt/plot.svg"), // the "directory" is a file
        dir.join("missing/plot.png"),  // the directory does not exist
        dir.join("taken.svg"),         // the target is a directory
    ] {
        for kind in [
            vec!["plot", "poles", NAVION, "-o", &target],
            vec!["plot", "shape", NAVION, "-o", &target, "--mode", "roll"],
            vec!["plot", "response", NAVION, "-o", &target, "--duration", "2"],
            vec![
                "plot", "sweep", NAVION, "-o", &target, "--mode", "spiral", "--from", "40", "--to",
                "60", "--steps", "2",
            ],
        ] {
            let (code, out, err) = run(&kind);
            assert_eq!(code, 1, "{kind:?}: {err}");
            assert!(out.is_empty(), "{kind:?}: {out}");
            assert!(err.starts_with("flightlin: error: "), "{err}");
            assert!(
                err.contains(&target) && err.contains("cannot write the plot"),
                "{err}"
            );
        }
    }
    // only what the test made: no plot, no temporary file
    assert_eq!(dir.entries(), ["file.txt", "taken.svg"]);
    assert_eq!(
        std::fs::read_dir(dir.0.join("taken.svg")).unwrap().count(),
        0
    );
}

/// An aircraft-file error is still an input error (exit 2) for the plots.
#[test]
fn a_missing_aircraft_file_is_still_exit_2() {
    let dir = TempDir::new("missing-file");
    let p = dir.join("x.svg");
    let missing = dir.join("nope.toml");
    input_error(&["plot", "poles", &missing, "-o", &p], &[&missing]);
    input_error(
        &["tf", &missing, "--output", "q", "--input", "de"],
        &[&missing],
    );
    input_error(&["linearize", &missing, "--format", "csv"], &[&missing]);
    assert!(dir.entries().is_empty());
}
