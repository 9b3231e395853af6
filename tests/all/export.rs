//! Exports: every number of every matrix parses back to identical bits
//! from CSV, Markdown, LaTeX, the MATLAB script and the Python script; the
//! Python script is run with numpy and python-control, and the MATLAB
//! script with GNU Octave and its `control` package, when they are
//! installed (checked at run time; skipped with a note otherwise), and the
//! matrices and names the `ss` objects hold are compared bit for bit.

use crate::common;
use flightlin::analysis::chapter::{project_lateral, project_longitudinal, ChapterScaling};
use flightlin::analysis::linearize::linearize_aircraft;
use flightlin::analysis::outputs::{derivative_aircraft_model, Output, StateSpace};
use flightlin::io::aircraft_file::default_aircraft;
use flightlin::io::export::*;
use nalgebra::{DMatrix, SVector};
use std::process::Command;

fn models() -> Vec<(String, StateSpace)> {
    let dac = default_aircraft().unwrap();
    let full = derivative_aircraft_model(&dac, &Output::ALL).unwrap();
    let lin = linearize_aircraft(
        &dac.rigid_aircraft(),
        &dac.reference.x0(),
        &SVector::zeros(),
    )
    .unwrap();
    let s = ChapterScaling::of(&dac);
    let lon = StateSpace::from_linearization(&project_longitudinal(&lin, &s).unwrap());
    let lat = StateSpace::from_linearization(&project_lateral(&lin, &s).unwrap());
    // numbers that are hard to print: negative zero, the smallest
    // subnormal, the largest finite, thirds, 0.1 + 0.2, big integers
    let hard = [
        -0.0,
        5e-324,
        f64::MIN_POSITIVE,
        f64::MAX,
        1.0 / 3.0,
        -2.0 / 3.0,
        0.1 + 0.2,
        1e-5,
        -123456789012345680.0,
        9007199254740993.0,
        1.0,
        -1e300,
        std::f64::consts::PI,
        1e16,
        0.0001,
    ];
    let names = |p: &str, n: usize| (0..n).map(|i| format!("{p}{i}")).collect::<Vec<_>>();
    let units = |n: usize| vec![String::new(); n];
    let take = |r: usize, c: usize, off: usize| {
        DMatrix::from_fn(r, c, |i, j| hard[(off + i * c + j) % hard.len()])
    };
    let special = StateSpace {
        states: names("x", 3),
        state_units: units(3),
        inputs: vec!["u,1".into(), "u \"2\"".into()],
        input_units: units(2),
        outputs: Vec::new(),
        output_units: Vec::new(),
        a: take(3, 3, 0),
        b: take(3, 2, 9),
        c: DMatrix::zeros(0, 3),
        d: DMatrix::zeros(0, 2),
    };
    vec![
        ("full".into(), full),
        ("lon".into(), lon),
        ("lat".into(), lat),
        ("special".into(), special),
    ]
}

fn refs(m: &[(String, StateSpace)]) -> Vec<(&str, &StateSpace)> {
    m.iter().map(|(n, s)| (n.as_str(), s)).collect()
}

fn original<'a>(m: &'a [(String, StateSpace)], model: &str, sym: &str) -> &'a DMatrix<f64> {
    let ss = &m.iter().find(|(n, _)| n == model).unwrap().1;
    match sym {
        "A" => &ss.a,
        "B" => &ss.b,
        "C" => &ss.c,
        _ => &ss.d,
    }
}

fn assert_bits(got: &DMatrix<f64>, want: &DMatrix<f64>, what: &str) {
    assert_eq!(got.shape(), want.shape(), "{what}");
    for (g, w) in got.iter().zip(want.iter()) {
        assert_eq!(g.to_bits(), w.to_bits(), "{what}: {g:e} vs {w:e}");
    }
}

/// Every matrix of every model, once and bit-identical.
fn check_all(m: &[(String, StateSpace)], parsed: &[ParsedMatrix], names: bool, what: &str) {
    assert_eq!(parsed.len(), 4 * m.len(), "{what}: number of matrices");
    for p in parsed {
        assert_bits(
            &p.values,
            original(m, &p.model, &p.matrix),
            &format!("{what} {}:{}", p.model, p.matrix),
        );
        if names {
            let ss = &m.iter().find(|(n, _)| *n == p.model).unwrap().1;
            let (rows, cols) = match p.matrix.as_str() {
                "A" => (&ss.states, &ss.states),
                "B" => (&ss.states, &ss.inputs),
                "C" => (&ss.outputs, &ss.states),
                _ => (&ss.outputs, &ss.inputs),
            };
            assert_eq!(&p.rows, rows, "{what}");
            assert_eq!(&p.cols, cols, "{what}");
        }
    }
}

#[test]
fn numbers_are_printed_to_round_trip() {
    for x in [
        0.1,
        -0.0,
        5e-324,
        1.0,
        1e16,
        9.999e15,
        1e-4,
        9.9e-5,
        f64::MAX,
        2.0f64.powi(60),
    ] {
        let s = format_number(x, None);
        assert!(s.contains(['.', 'e']), "{s} must read as floating point");
        assert_eq!(s.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{s}");
    }
    assert_eq!(format_number(1.0, None), "1.0");
    assert_eq!(format_number(-0.0, None), "-0.0");
    assert_eq!(format_number(1e-5, None), "1e-5");
    assert_eq!(format_number(1.0 / 3.0, None), "0.3333333333333333");
    assert_eq!(format_number(1.0 / 3.0, Some(3)), "0.333");
    assert_eq!(format_number(-12345.678, Some(3)), "-1.23e4");
    assert_eq!(format_number(0.000012345, Some(2)), "1.2e-5");
    assert_eq!(format_number(2.5, Some(6)), "2.5");
    assert_eq!(format_number(f64::NAN, None), "NaN");
}

#[test]
fn csv_round_trips_every_number() {
    let m = models();
    let text = to_csv(&refs(&m)).unwrap();
    assert!(
        text.starts_with("full:A,U,V,W,p,q,r,phi,theta,psi\n"),
        "{}",
        &text[..80]
    );
    assert!(
        text.contains("\"u,1\",\"u \"\"2\"\"\""),
        "quoted input names"
    );
    check_all(&m, &parse_csv(&text).unwrap(), true, "csv");
}

#[test]
fn markdown_round_trips_every_number() {
    let m = models();
    let text = to_markdown(&refs(&m), None).unwrap();
    assert!(text.contains("## lon") && text.contains("| A | u | alpha | q | theta |"));
    assert!(text.contains("`nz` (1)") && text.contains("`U` (m/s)"));
    check_all(&m, &parse_markdown(&text).unwrap(), true, "markdown");
    // a short view parses to within its digits
    let short = to_markdown(&refs(&m), Some(4)).unwrap();
    for p in parse_markdown(&short).unwrap() {
        let o = original(&m, &p.model, &p.matrix);
        for (g, w) in p.values.iter().zip(o.iter()) {
            // f64::MAX to 4 digits (1.798e308) overflows to inf
            let overflow = g.is_infinite() && w.abs() > 1.79e308;
            assert!(
                (g - w).abs() <= 1e-3 * w.abs() || g == w || overflow,
                "{g} vs {w}"
            );
        }
    }
}

fn parse_latex_matrices(text: &str) -> Vec<DMatrix<f64>> {
    let mut out = Vec::new();
    let mut lines = text.lines();
    while let Some(l) = lines.next() {
        if l != "\\begin{bmatrix}" {
            continue; // one-line bmatrix: a vector of symbols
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
                        let v = v.replace(" \\times 10^{", "e").replace('}', "");
                        v.parse::<f64>().unwrap()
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
fn latex_uses_the_chapters_symbols_and_round_trips() {
    let m = models();
    let text = to_latex(&refs(&m[..3]), None).unwrap();
    for sym in [
        "\\begin{bmatrix} \\dot{u} \\\\ \\dot{\\alpha} \\\\ \\dot{q} \\\\ \\dot{\\theta} \\end{bmatrix}",
        "\\begin{bmatrix} \\delta_T \\\\ \\delta_e \\end{bmatrix}",
        "\\begin{bmatrix} \\beta \\\\ p \\\\ r \\\\ \\phi \\\\ \\psi \\end{bmatrix}",
        "\\begin{bmatrix} \\delta_a \\\\ \\delta_r \\end{bmatrix}",
        "V_a \\\\ \\alpha \\\\ \\beta \\\\ \\gamma \\\\ \\dot{h} \\\\ n_z \\\\ n_y",
    ] {
        assert!(text.contains(sym), "missing {sym}");
    }
    assert!(
        !text.contains("MaxMatrixCols"),
        "9 columns fit amsmath's default 10"
    );
    // A, B, C, D of each model, in order, bit-identical
    let got = parse_latex_matrices(&text);
    let mut want = Vec::new();
    for (_, ss) in &m[..3] {
        want.extend([ss.a.clone(), ss.b.clone(), ss.c.clone(), ss.d.clone()]);
    }
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(&want) {
        assert_bits(g, w, "latex");
    }
    assert_eq!(latex_symbol("W_s"), "W_s");
    assert_eq!(latex_symbol("q_s"), "q_s");
    assert_eq!(latex_symbol("my_state"), "\\mathrm{my\\_state}");
    let short = to_latex(&refs(&m[..1]), Some(3)).unwrap();
    assert!(short.len() < text.len() / 2);
}

#[test]
fn matlab_script_round_trips() {
    let m = models();
    let text = to_matlab(&refs(&m)).unwrap();
    assert!(text.contains("full = ss(full_A, full_B, full_C, full_D, 'StateName', {'U', 'V', 'W', 'p', 'q', 'r', 'phi', 'theta', 'psi'}, 'InputName', {'dT', 'de', 'da', 'dr'}, 'OutputName', {'Va', 'alpha'"));
    assert!(text.contains("special_C = zeros(0, 3);"));
    assert!(text.contains("'u \"2\"'"));
    assert!(text.contains("pkg load control"));
    check_all(&m, &parse_matlab(&text).unwrap(), false, "matlab");
}

#[test]
fn bad_names_are_refused_and_formats_named() {
    let m = models();
    let ss = &m[0].1;
    for bad in ["2full", "full model", "class", "np", ""] {
        assert!(to_python(&[(bad, ss)]).is_err(), "{bad}");
    }
    assert!(to_matlab(&[("end", ss)]).is_err());
    assert!(to_csv(&[("a", ss), ("a", ss)]).is_err());
    let mut nl = ss.clone();
    nl.inputs[0] = "d\nT".into();
    assert!(to_python(&[("a", &nl)]).is_err());
    for (n, f) in ExportFormat::ALL {
        assert_eq!(ExportFormat::from_name(n).unwrap(), f);
        assert!(!export(&refs(&m), f, None).unwrap().is_empty());
    }
    assert_eq!(
        ExportFormat::from_name("md").unwrap(),
        ExportFormat::Markdown
    );
    assert!(ExportFormat::from_name("xlsx").is_err());
    // JSON: the values parse back (serde_json may round the last bit)
    let v: serde_json::Value = serde_json::from_str(&to_json(&refs(&m)).unwrap()).unwrap();
    let a = &v["lon"]["A"];
    let lon = &m[1].1;
    for i in 0..4 {
        for j in 0..4 {
            let x = a[i][j].as_f64().unwrap();
            assert!((x - lon.a[(i, j)]).abs() <= 2.0 * f64::EPSILON * x.abs());
        }
    }
}

#[test]
fn python_script_round_trips_and_runs() {
    let m = models();
    let text = to_python(&refs(&m)).unwrap();
    let imports: Vec<&str> = text
        .lines()
        .filter(|l| l.starts_with("import") || l.starts_with("from"))
        .collect();
    assert_eq!(imports, ["import numpy as np", "import control"]);
    for (name, _) in &m {
        assert!(
            text.contains(&format!("\n{name} = control.ss(\n")),
            "top-level variable {name}"
        );
    }
    assert!(text.contains("states=['U', 'V', 'W', 'p', 'q', 'r', 'phi', 'theta', 'psi'],"));
    assert!(text.contains("inputs=['u,1', 'u \"2\"'],"));
    check_all(&m, &parse_python(&text).unwrap(), false, "python (parsed)");

    if !common::python_with_control() {
        eprintln!("note: python3 with numpy and control not available; the Python export was checked by parsing only");
        return;
    }
    let mut script = text.clone();
    script.push_str(
        "\nfor _n, _s in [('full', full), ('lon', lon), ('lat', lat), ('special', special)]:\n\
         \x20   print('names', _n, '|'.join(_s.state_labels), '#', '|'.join(_s.input_labels), '#', '|'.join(_s.output_labels))\n\
         \x20   for _k, _m in (('A', _s.A), ('B', _s.B), ('C', _s.C), ('D', _s.D)):\n\
         \x20       _m = np.asarray(_m, dtype=float)\n\
         \x20       print('mat', _n, _k, _m.shape[0], _m.shape[1], ' '.join(repr(float(v)) for v in _m.flatten()))\n",
    );
    let path = std::env::temp_dir().join(format!("flightlin_export_{}.py", std::process::id()));
    std::fs::write(&path, &script).unwrap();
    let out = Command::new("python3").arg(&path).output().unwrap();
    let _ = std::fs::remove_file(&path);
    assert!(
        out.status.success(),
        "python failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    let seen = check_printed(&m, &stdout, "python-control");
    assert_eq!(seen, 4 * m.len(), "{stdout}");
}

/// The Octave binary with the `control` package, if there is one
/// (`octave-cli`, else `octave`).
fn octave_with_control() -> Option<&'static str> {
    ["octave-cli", "octave"].into_iter().find(|bin| {
        Command::new(bin)
            .args([
                "--no-gui",
                "--no-init-file",
                "--quiet",
                "--eval",
                "pkg load control",
            ])
            .output()
            .map(|o| o.status.success())
            .unwrap_or(false)
    })
}

/// Read the `names` and `mat` lines printed by the checking scripts: the
/// state, input and output names and every matrix, each number as printed
/// (17 significant digits round-trip a double); returns how many matrices
/// were compared.
fn check_printed(m: &[(String, StateSpace)], stdout: &str, tool: &str) -> usize {
    let mut seen = 0;
    for line in stdout.lines() {
        let f: Vec<&str> = line.split(' ').collect();
        match f[0] {
            "names" => {
                let ss = &m.iter().find(|(n, _)| n == f[1]).unwrap().1;
                let rest = line.splitn(3, ' ').nth(2).unwrap();
                let parts: Vec<&str> = rest.split(" # ").collect();
                let split = |s: &str| {
                    if s.is_empty() {
                        Vec::new()
                    } else {
                        s.split('|').map(String::from).collect::<Vec<_>>()
                    }
                };
                assert_eq!(split(parts[0]), ss.states, "{tool} {}", f[1]);
                assert_eq!(split(parts[1]), ss.inputs, "{tool} {}", f[1]);
                assert_eq!(split(parts[2].trim_end()), ss.outputs, "{tool} {}", f[1]);
            }
            "mat" => {
                let (r, c): (usize, usize) = (f[3].parse().unwrap(), f[4].parse().unwrap());
                let vals: Vec<f64> = f[5..]
                    .iter()
                    .filter(|s| !s.is_empty())
                    .map(|s| s.parse().unwrap())
                    .collect();
                let got = DMatrix::from_row_slice(r, c, &vals);
                assert_bits(
                    &got,
                    original(m, f[1], f[2]),
                    &format!("{tool} {}:{}", f[1], f[2]),
                );
                seen += 1;
            }
            _ => {}
        }
    }
    seen
}

#[test]
fn matlab_script_runs_in_octave() {
    let m = models();
    let text = to_matlab(&refs(&m)).unwrap();
    let Some(octave) = octave_with_control() else {
        eprintln!("note: GNU Octave with the control package not available; the MATLAB export was checked by parsing only");
        return;
    };
    // the script, then a checker printing what the ss objects hold
    let mut script = text.clone();
    script.push_str(
        "\nfor n_ = {'full', 'lon', 'lat', 'special'}\n\
         \x20 s_ = eval(n_{1});\n\
         \x20 if ~isa(s_, 'ss'), error('%s is not an ss object', n_{1}); end\n\
         \x20 printf('names %s %s # %s # %s\\n', n_{1}, strjoin(s_.stname(:)', '|'), strjoin(s_.inname(:)', '|'), strjoin(s_.outname(:)', '|'));\n\
         \x20 k_ = {'A', 'B', 'C', 'D'};\n\
         \x20 v_ = {s_.a, s_.b, s_.c, s_.d};\n\
         \x20 for j_ = 1:4\n\
         \x20   x_ = v_{j_};\n\
         \x20   printf('mat %s %s %d %d', n_{1}, k_{j_}, rows(x_), columns(x_)); printf(' %.17g', x_'); printf('\\n');\n\
         \x20 end\n\
         end\n",
    );
    let path = std::env::temp_dir().join(format!("flightlin_export_{}.m", std::process::id()));
    std::fs::write(&path, &script).unwrap();
    let out = Command::new(octave)
        .args(["--no-gui", "--no-init-file", "--quiet", "--eval"])
        .arg(format!("source('{}')", path.display()))
        .output()
        .unwrap();
    let _ = std::fs::remove_file(&path);
    assert!(
        out.status.success(),
        "octave failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    let seen = check_printed(&m, &stdout, "octave");
    assert_eq!(seen, 4 * m.len(), "{stdout}");
}

#[test]
fn aircraft_models_are_full_and_decoupled_forms_when_they_exist() {
    let mut dac = default_aircraft().unwrap();
    let m = aircraft_models(&dac, &[]).unwrap();
    let names: Vec<&str> = m.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["full", "lon", "lat"]);
    assert_eq!(m[0].1.dims(), (9, 4, 16));
    assert_eq!(m[1].1.states, ["u", "alpha", "q", "theta"]);
    assert_eq!(m[2].1.inputs, ["da", "dr"]);
    let m = aircraft_models(&dac, &[Output::Nz]).unwrap();
    assert_eq!(m[0].1.outputs, ["nz"]);
    // a banked reference couples the two: only the full model
    dac.reference.phi = 0.3;
    let m = aircraft_models(&dac, &[]).unwrap();
    assert_eq!(m.len(), 1);
    let py = to_python(&refs(&m)).unwrap();
    assert!(py.contains("\nfull = control.ss(\n") && !py.contains("\nlon = "));
}
