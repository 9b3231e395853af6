//! Lossless exports of named state-space models `x' = A x + B u`, `y = C x
//! + D u` (issue item 10): CSV, Markdown, LaTeX, a MATLAB/Octave script, a
//! Python (`numpy` + `python-control`) script and JSON.
//!
//! Every exporter takes a list of `(variable name, model)` pairs, so one
//! output holds the full model and, where they exist, the longitudinal and
//! lateral ones (e.g. `[("full", &full), ("lon", &lon), ("lat", &lat)]`).
//! Variable names must be identifiers (`[A-Za-z][A-Za-z0-9_]*`, not a
//! Python keyword), since the scripts use them as variable names.
//!
//! **Numbers.** By default every number is printed as the shortest decimal
//! that parses back to the same `f64` bits ([`format_number`] with `None`):
//! at most 17 significant digits, always with a `.` or an exponent so that
//! every reader takes it as floating point (`1.0`, `-0.0`, `0.1`,
//! `1e-300`). Non-finite numbers are written as each target spells them
//! (`NaN`/`inf` in CSV and Markdown, `np.nan`/`np.inf`, `NaN`/`Inf`,
//! `null` in JSON). The text views (Markdown, LaTeX) take `digits: Some(n)`
//! for `n` significant digits instead.

use crate::aero::stability_derivatives::DerivativeAircraft;
use crate::analysis::chapter::{self, ChapterScaling};
use crate::analysis::linearize::linearize_aircraft;
use crate::analysis::outputs::{derivative_aircraft_model, Output, StateSpace};
use crate::error::{Error, Result};
pub use crate::text::format_number;
use nalgebra::{DMatrix, SVector};
use serde_json::{json, Value};
use std::fmt::Write as _;

/// The export formats of `flightlin linearize --format ...`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExportFormat {
    /// One CSV block per matrix ([`to_csv`]).
    Csv,
    /// Markdown tables ([`to_markdown`]).
    Markdown,
    /// LaTeX equations with `bmatrix` ([`to_latex`]).
    Latex,
    /// A MATLAB/Octave script building `ss` objects ([`to_matlab`]).
    Matlab,
    /// A Python script building `control.ss` objects ([`to_python`]).
    Python,
    /// JSON ([`to_json`]).
    Json,
}

impl ExportFormat {
    /// Every format, as named on the command line.
    pub const ALL: [(&'static str, ExportFormat); 6] = [
        ("csv", ExportFormat::Csv),
        ("markdown", ExportFormat::Markdown),
        ("latex", ExportFormat::Latex),
        ("matlab", ExportFormat::Matlab),
        ("python", ExportFormat::Python),
        ("json", ExportFormat::Json),
    ];

    /// The format named `name` (`csv`, `markdown`|`md`, `latex`|`tex`,
    /// `matlab`|`octave`, `python`|`py`, `json`).
    pub fn from_name(name: &str) -> Result<Self> {
        let n = name.to_ascii_lowercase();
        let alias = match n.as_str() {
            "md" => "markdown",
            "tex" => "latex",
            "octave" | "m" => "matlab",
            "py" => "python",
            other => other,
        };
        Self::ALL
            .iter()
            .find(|(k, _)| *k == alias)
            .map(|(_, f)| *f)
            .ok_or_else(|| Error::InvalidParameter {
                field: "format".into(),
                reason: format!(
                    "unknown export format `{name}`; formats are {}",
                    Self::ALL.map(|(k, _)| k).join(", ")
                ),
            })
    }
}

/// The models a command line exports for a stability-derivative aircraft
/// at its reference: `full`, the 9-state body-axis model with the outputs
/// `outputs` (all of [`Output::ALL`] when empty), and, when the reference
/// decouples ([`chapter::decouples`]), `lon` and `lat`, the chapter's
/// exact longitudinal (2.101) and lateral (2.108) forms with their states
/// as outputs. Pass the result to an exporter as
/// `models.iter().map(|(n, m)| (n.as_str(), m)).collect::<Vec<_>>()`.
pub fn aircraft_models(
    ac: &DerivativeAircraft,
    outputs: &[Output],
) -> Result<Vec<(String, StateSpace)>> {
    let which: &[Output] = if outputs.is_empty() {
        &Output::ALL
    } else {
        outputs
    };
    let full = derivative_aircraft_model(ac, which)?;
    let mut out = vec![("full".to_string(), full)];
    let lin = linearize_aircraft(&ac.rigid_aircraft(), &ac.reference.x0(), &SVector::zeros())?;
    let s = ChapterScaling::of(ac);
    if chapter::decouples(&lin, &s) {
        let lon = chapter::project_longitudinal(&lin, &s)?;
        let lat = chapter::project_lateral(&lin, &s)?;
        out.push(("lon".into(), StateSpace::from_linearization(&lon)));
        out.push(("lat".into(), StateSpace::from_linearization(&lat)));
    }
    Ok(out)
}

/// Export `models` in `format`; `digits` applies to the text views
/// (Markdown, LaTeX) and is ignored by the lossless machine formats.
pub fn export(
    models: &[(&str, &StateSpace)],
    format: ExportFormat,
    digits: Option<usize>,
) -> Result<String> {
    match format {
        ExportFormat::Csv => to_csv(models),
        ExportFormat::Markdown => to_markdown(models, digits),
        ExportFormat::Latex => to_latex(models, digits),
        ExportFormat::Matlab => to_matlab(models),
        ExportFormat::Python => to_python(models),
        ExportFormat::Json => to_json(models),
    }
}

const PY_KEYWORDS: [&str; 35] = [
    "False", "None", "True", "and", "as", "assert", "async", "await", "break", "class", "continue",
    "def", "del", "elif", "else", "except", "finally", "for", "from", "global", "if", "import",
    "in", "is", "lambda", "nonlocal", "not", "or", "pass", "raise", "return", "try", "while",
    "with", "yield",
];

const MATLAB_KEYWORDS: [&str; 20] = [
    "break",
    "case",
    "catch",
    "classdef",
    "continue",
    "else",
    "elseif",
    "end",
    "for",
    "function",
    "global",
    "if",
    "otherwise",
    "parfor",
    "persistent",
    "return",
    "spmd",
    "switch",
    "try",
    "while",
];

fn check_models(models: &[(&str, &StateSpace)]) -> Result<()> {
    for (i, (name, ss)) in models.iter().enumerate() {
        let ok = name.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
            && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
            && name.len() <= 60
            && !PY_KEYWORDS.contains(name)
            && !MATLAB_KEYWORDS.contains(name)
            && !["np", "control", "ss", "pkg", "zeros"].contains(name);
        if !ok {
            return Err(Error::InvalidParameter {
                field: "model name".into(),
                reason: format!(
                    "`{name}` is not usable as a variable name: an identifier [A-Za-z][A-Za-z0-9_]* of at most 60 characters, not a Python or MATLAB keyword nor np, control, ss, pkg, zeros"
                ),
            });
        }
        let mut all = ss.states.iter().chain(&ss.inputs).chain(&ss.outputs);
        if let Some(bad) = all.find(|n| n.chars().any(char::is_control)) {
            return Err(Error::InvalidParameter {
                field: "signal name".into(),
                reason: format!("{bad:?} contains a control character"),
            });
        }
        if models[..i].iter().any(|(n, _)| n == name) {
            return Err(Error::InvalidParameter {
                field: "model name".into(),
                reason: format!("`{name}` is used twice"),
            });
        }
        ss.validate()?;
    }
    Ok(())
}

/// One matrix of a model with its labels: `(symbol, matrix, row names,
/// column names)`.
pub type Labelled<'a> = (&'static str, &'a DMatrix<f64>, &'a [String], &'a [String]);

/// The four matrices of a model with their row and column names; the rows
/// of `A` and `B` are the state names (the rows of `x'`), those of `C` and
/// `D` the outputs.
pub fn labelled_matrices(ss: &StateSpace) -> [Labelled<'_>; 4] {
    [
        ("A", &ss.a, &ss.states, &ss.states),
        ("B", &ss.b, &ss.states, &ss.inputs),
        ("C", &ss.c, &ss.outputs, &ss.states),
        ("D", &ss.d, &ss.outputs, &ss.inputs),
    ]
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) || s.trim() != s {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// CSV, one block per matrix and model, blocks separated by an empty line.
/// A block's header row is `MODEL:MATRIX` followed by the column names; each
/// further row is a row name followed by the numbers (lossless). Fields
/// with a comma, quote or surrounding space are quoted (RFC 4180).
///
/// ```text
/// full:A,U,V,W,p,q,r,phi,theta,psi
/// U,-0.0453,0.0,...
/// ```
/// [`parse_csv`] reads it back.
pub fn to_csv(models: &[(&str, &StateSpace)]) -> Result<String> {
    check_models(models)?;
    let mut out = String::new();
    for (name, ss) in models {
        for (sym, m, rows, cols) in labelled_matrices(ss) {
            if !out.is_empty() {
                out.push('\n');
            }
            out.push_str(&csv_field(&format!("{name}:{sym}")));
            for c in cols {
                out.push(',');
                out.push_str(&csv_field(c));
            }
            out.push('\n');
            for (i, r) in rows.iter().enumerate() {
                out.push_str(&csv_field(r));
                for j in 0..m.ncols() {
                    out.push(',');
                    out.push_str(&format_number(m[(i, j)], None));
                }
                out.push('\n');
            }
        }
    }
    Ok(out)
}

/// One matrix read back from an export: model name, matrix symbol, row and
/// column names and the values.
#[derive(Debug, Clone, PartialEq)]
pub struct ParsedMatrix {
    /// The model's variable name.
    pub model: String,
    /// `A`, `B`, `C` or `D`.
    pub matrix: String,
    /// Row names.
    pub rows: Vec<String>,
    /// Column names.
    pub cols: Vec<String>,
    /// The values.
    pub values: DMatrix<f64>,
}

fn split_csv_line(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => out.push(std::mem::take(&mut cur)),
            (c, _) => cur.push(c),
        }
    }
    out.push(cur);
    out
}

fn parse_err(what: &str, reason: String) -> Error {
    Error::File {
        path: what.into(),
        reason,
    }
}

fn parse_value(s: &str, what: &str) -> Result<f64> {
    s.trim()
        .parse::<f64>()
        .map_err(|_| parse_err(what, format!("`{s}` is not a number")))
}

/// Read back the output of [`to_csv`] (the inverse: identical bits).
pub fn parse_csv(text: &str) -> Result<Vec<ParsedMatrix>> {
    let mut out = Vec::new();
    for block in text.split("\n\n").filter(|b| !b.trim().is_empty()) {
        let mut lines = block.lines();
        let head = split_csv_line(lines.next().unwrap_or_default());
        let (model, matrix) = head[0].split_once(':').ok_or_else(|| {
            parse_err(
                "csv",
                format!("block header `{}` is not MODEL:MATRIX", head[0]),
            )
        })?;
        let cols: Vec<String> = head[1..].to_vec();
        let mut rows = Vec::new();
        let mut vals = Vec::new();
        for l in lines {
            let f = split_csv_line(l);
            if f.len() != cols.len() + 1 {
                return Err(parse_err(
                    "csv",
                    format!(
                        "row `{l}` has {} fields, expected {}",
                        f.len(),
                        cols.len() + 1
                    ),
                ));
            }
            rows.push(f[0].clone());
            for v in &f[1..] {
                vals.push(parse_value(v, "csv")?);
            }
        }
        out.push(ParsedMatrix {
            model: model.into(),
            matrix: matrix.into(),
            values: DMatrix::from_row_slice(rows.len(), cols.len(), &vals),
            rows,
            cols,
        });
    }
    Ok(out)
}

fn md_escape(s: &str) -> String {
    s.replace('|', "\\|")
}

fn name_list(names: &[String], units: &[String]) -> String {
    if names.is_empty() {
        return "none".into();
    }
    names
        .iter()
        .zip(units)
        .map(|(n, u)| {
            if u.is_empty() {
                format!("`{n}`")
            } else {
                format!("`{n}` ({u})")
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Markdown: per model a `## name` heading, the state, input and output
/// names with units, and one table per matrix whose header row is the
/// matrix symbol and the column names and whose first column is the row
/// names. Numbers lossless, or `digits` significant. [`parse_markdown`]
/// reads it back.
pub fn to_markdown(models: &[(&str, &StateSpace)], digits: Option<usize>) -> Result<String> {
    check_models(models)?;
    let mut out = String::new();
    for (name, ss) in models {
        let _ = writeln!(out, "## {name}\n");
        let _ = writeln!(out, "`x' = A x + B u`, `y = C x + D u`.\n");
        let _ = writeln!(out, "- states: {}", name_list(&ss.states, &ss.state_units));
        let _ = writeln!(out, "- inputs: {}", name_list(&ss.inputs, &ss.input_units));
        let _ = writeln!(
            out,
            "- outputs: {}\n",
            name_list(&ss.outputs, &ss.output_units)
        );
        for (sym, m, rows, cols) in labelled_matrices(ss) {
            let _ = write!(out, "| {sym} |");
            for c in cols {
                let _ = write!(out, " {} |", md_escape(c));
            }
            out.push_str("\n|---|");
            for _ in cols {
                out.push_str("---:|");
            }
            out.push('\n');
            for (i, r) in rows.iter().enumerate() {
                let _ = write!(out, "| {} |", md_escape(r));
                for j in 0..m.ncols() {
                    let _ = write!(out, " {} |", format_number(m[(i, j)], digits));
                }
                out.push('\n');
            }
            out.push('\n');
        }
    }
    Ok(out)
}

fn split_md_row(line: &str) -> Vec<String> {
    let inner = line.trim().trim_start_matches('|');
    let inner = inner.strip_suffix('|').unwrap_or(inner);
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut chars = inner.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' if chars.peek() == Some(&'|') => {
                cur.push('|');
                chars.next();
            }
            '|' => out.push(std::mem::take(&mut cur).trim().to_string()),
            c => cur.push(c),
        }
    }
    out.push(cur.trim().to_string());
    out
}

/// Read back the tables of [`to_markdown`] (identical bits when written
/// lossless).
pub fn parse_markdown(text: &str) -> Result<Vec<ParsedMatrix>> {
    let mut out = Vec::new();
    let mut model = String::new();
    let mut lines = text.lines().peekable();
    while let Some(l) = lines.next() {
        if let Some(m) = l.strip_prefix("## ") {
            model = m.trim().to_string();
            continue;
        }
        if !l.starts_with('|') {
            continue;
        }
        let head = split_md_row(l);
        let _rule = lines.next();
        let cols = head[1..].to_vec();
        let mut rows = Vec::new();
        let mut vals = Vec::new();
        while let Some(r) = lines.peek() {
            if !r.starts_with('|') {
                break;
            }
            let f = split_md_row(r);
            if f.len() != cols.len() + 1 {
                return Err(parse_err(
                    "markdown",
                    format!(
                        "row `{r}` has {} cells, expected {}",
                        f.len(),
                        cols.len() + 1
                    ),
                ));
            }
            rows.push(f[0].clone());
            for v in &f[1..] {
                vals.push(parse_value(v, "markdown")?);
            }
            lines.next();
        }
        out.push(ParsedMatrix {
            model: model.clone(),
            matrix: head[0].clone(),
            values: DMatrix::from_row_slice(rows.len(), cols.len(), &vals),
            rows,
            cols,
        });
    }
    Ok(out)
}

/// The chapter's LaTeX symbol of a state, input or output name: `u`,
/// `\alpha`, `q`, `\theta`, `\beta`, `p`, `r`, `\phi`, `\psi`, `\delta_T`,
/// `\delta_e`, `\delta_a`, `\delta_r`; also `U, V, W`, `V_a`, `\gamma`,
/// `\dot{h}`, `n_z`, `n_y` and the stability-axis `U_s`, ...; any other
/// name as `\mathrm{...}` with TeX's special characters escaped.
pub fn latex_symbol(name: &str) -> String {
    let greek = ["alpha", "beta", "gamma", "phi", "theta", "psi"];
    if greek.contains(&name) {
        return format!("\\{name}");
    }
    match name {
        "dT" => return "\\delta_T".into(),
        "de" => return "\\delta_e".into(),
        "da" => return "\\delta_a".into(),
        "dr" => return "\\delta_r".into(),
        "Va" => return "V_a".into(),
        "hdot" => return "\\dot{h}".into(),
        "nz" => return "n_z".into(),
        "ny" => return "n_y".into(),
        _ => {}
    }
    if let Some(base) = name.strip_suffix("_s") {
        if base.len() == 1 && base.chars().all(|c| c.is_ascii_alphabetic()) {
            return format!("{base}_s");
        }
        if greek.contains(&base) {
            return format!("\\{base}_s");
        }
    }
    if name.len() == 1 && name.chars().all(|c| c.is_ascii_alphabetic()) {
        return name.into();
    }
    let mut esc = String::new();
    for c in name.chars() {
        match c {
            '_' | '%' | '$' | '&' | '#' | '{' | '}' => {
                esc.push('\\');
                esc.push(c);
            }
            '\\' => esc.push_str("\\textbackslash{}"),
            '^' => esc.push_str("\\hat{}"),
            '~' => esc.push_str("\\sim{}"),
            c => esc.push(c),
        }
    }
    format!("\\mathrm{{{esc}}}")
}

fn latex_number(x: f64, digits: Option<usize>) -> String {
    if x.is_nan() {
        return "\\mathrm{NaN}".into();
    }
    if x.is_infinite() {
        return if x > 0.0 {
            "\\infty".into()
        } else {
            "-\\infty".into()
        };
    }
    let s = format_number(x, digits);
    match s.split_once('e') {
        Some((m, e)) => format!("{m} \\times 10^{{{e}}}"),
        None => s,
    }
}

fn latex_vector(names: &[String], dot: bool) -> String {
    let items: Vec<String> = names
        .iter()
        .map(|n| {
            let s = latex_symbol(n);
            if dot {
                format!("\\dot{{{s}}}")
            } else {
                s
            }
        })
        .collect();
    format!(
        "\\begin{{bmatrix}} {} \\end{{bmatrix}}",
        items.join(" \\\\ ")
    )
}

fn latex_matrix(m: &DMatrix<f64>, digits: Option<usize>) -> String {
    let mut s = String::from("\\begin{bmatrix}\n");
    for i in 0..m.nrows() {
        let row: Vec<String> = (0..m.ncols())
            .map(|j| latex_number(m[(i, j)], digits))
            .collect();
        let _ = writeln!(s, "  {} \\\\", row.join(" & "));
    }
    s.push_str("\\end{bmatrix}");
    s
}

/// LaTeX (needs `amsmath`): per model the state and output equations
/// written out, `[x'] = [A] [x] + [B] [u]` and `[y] = [C] [x] + [D] [u]`,
/// each matrix a `bmatrix`, the state, input and output vectors in the
/// chapter's symbols ([`latex_symbol`]) labelling the rows and columns.
/// Lossless numbers (`m \times 10^{e}` for exponents), or `digits`
/// significant. Sets `MaxMatrixCols` when a matrix has more than 10
/// columns. A model without states or outputs omits that equation.
pub fn to_latex(models: &[(&str, &StateSpace)], digits: Option<usize>) -> Result<String> {
    check_models(models)?;
    let mut out = String::from("% flightlin state-space models; requires \\usepackage{amsmath}\n");
    let widest = models
        .iter()
        .map(|(_, s)| s.states.len().max(s.inputs.len()))
        .max()
        .unwrap_or(0);
    if widest > 10 {
        let _ = writeln!(out, "\\setcounter{{MaxMatrixCols}}{{{widest}}}");
    }
    for (name, ss) in models {
        let _ = writeln!(out, "% model `{name}`");
        let _ = writeln!(
            out,
            "% states: {}",
            name_list(&ss.states, &ss.state_units).replace('`', "")
        );
        let _ = writeln!(
            out,
            "% inputs: {}",
            name_list(&ss.inputs, &ss.input_units).replace('`', "")
        );
        let _ = writeln!(
            out,
            "% outputs: {}",
            name_list(&ss.outputs, &ss.output_units).replace('`', "")
        );
        let has_u = !ss.inputs.is_empty();
        if !ss.states.is_empty() {
            out.push_str("\\begin{equation*}\n");
            let _ = writeln!(out, "{}\n=", latex_vector(&ss.states, true));
            let _ = writeln!(
                out,
                "{}\n{}",
                latex_matrix(&ss.a, digits),
                latex_vector(&ss.states, false)
            );
            if has_u {
                let _ = writeln!(
                    out,
                    "+\n{}\n{}",
                    latex_matrix(&ss.b, digits),
                    latex_vector(&ss.inputs, false)
                );
            }
            out.push_str("\\end{equation*}\n");
        }
        if !ss.outputs.is_empty() {
            out.push_str("\\begin{equation*}\n");
            let _ = writeln!(out, "{}\n=", latex_vector(&ss.outputs, false));
            let mut terms = Vec::new();
            if !ss.states.is_empty() {
                terms.push(format!(
                    "{}\n{}",
                    latex_matrix(&ss.c, digits),
                    latex_vector(&ss.states, false)
                ));
            }
            if has_u {
                terms.push(format!(
                    "{}\n{}",
                    latex_matrix(&ss.d, digits),
                    latex_vector(&ss.inputs, false)
                ));
            }
            let _ = writeln!(out, "{}", terms.join("\n+\n"));
            out.push_str("\\end{equation*}\n");
        }
    }
    Ok(out)
}

fn quote_single(s: &str, double_quote_escape: bool) -> String {
    if double_quote_escape {
        format!("'{}'", s.replace('\'', "''"))
    } else {
        format!("'{}'", s.replace('\\', "\\\\").replace('\'', "\\'"))
    }
}

fn matlab_number(x: f64) -> String {
    if x.is_nan() {
        "NaN".into()
    } else if x.is_infinite() {
        if x > 0.0 {
            "Inf".into()
        } else {
            "-Inf".into()
        }
    } else {
        format_number(x, None)
    }
}

fn matlab_matrix(m: &DMatrix<f64>) -> String {
    if m.nrows() == 0 || m.ncols() == 0 {
        return format!("zeros({}, {})", m.nrows(), m.ncols());
    }
    let rows: Vec<String> = (0..m.nrows())
        .map(|i| {
            let r: Vec<String> = (0..m.ncols()).map(|j| matlab_number(m[(i, j)])).collect();
            format!("  {}", r.join(", "))
        })
        .collect();
    format!("[\n{}\n]", rows.join(";\n"))
}

/// The comment lines that open one model in a script: its name and its
/// states, inputs and outputs with units, behind the comment marker.
fn model_header(out: &mut String, comment: &str, name: &str, ss: &StateSpace) {
    let _ = writeln!(out, "\n{comment} model {name}");
    for (what, names, units) in [
        ("states", &ss.states, &ss.state_units),
        ("inputs", &ss.inputs, &ss.input_units),
        ("outputs", &ss.outputs, &ss.output_units),
    ] {
        let _ = writeln!(
            out,
            "{comment} {what}: {}",
            name_list(names, units).replace('`', "")
        );
    }
}

/// A MATLAB/Octave script: per model the variables `NAME_A`, `NAME_B`,
/// `NAME_C`, `NAME_D` (lossless literals) and `NAME = ss(NAME_A, NAME_B,
/// NAME_C, NAME_D, 'StateName', {...}, 'InputName', {...}, 'OutputName',
/// {...})`; under Octave it loads the `control` package first. Checked by
/// running it in GNU Octave 7.3 with `control` 3.4.0 (`tests/export.rs`:
/// names and every matrix of the `ss` objects round-trip bit for bit).
pub fn to_matlab(models: &[(&str, &StateSpace)]) -> Result<String> {
    check_models(models)?;
    let mut out = String::from(
        "% flightlin state-space models x' = A x + B u, y = C x + D u (SI units;\n\
         % every number printed to round-trip exactly).\n\
         if exist('OCTAVE_VERSION', 'builtin'), pkg load control; end\n",
    );
    let cell = |v: &[String]| {
        format!(
            "{{{}}}",
            v.iter()
                .map(|s| quote_single(s, true))
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    for (name, ss) in models {
        model_header(&mut out, "%", name, ss);
        for (sym, m, _, _) in labelled_matrices(ss) {
            let _ = writeln!(out, "{name}_{sym} = {};", matlab_matrix(m));
        }
        let _ = writeln!(
            out,
            "{name} = ss({name}_A, {name}_B, {name}_C, {name}_D, 'StateName', {}, 'InputName', {}, 'OutputName', {});",
            cell(&ss.states),
            cell(&ss.inputs),
            cell(&ss.outputs)
        );
    }
    Ok(out)
}

/// Read back the matrix literals `NAME_X = [...];` / `zeros(r, c)` of a
/// script written by [`to_matlab`] (row and column names are not read:
/// they are empty in the result).
pub fn parse_matlab(text: &str) -> Result<Vec<ParsedMatrix>> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(pos) = rest.find(" = ") {
        let line_start = rest[..pos].rfind('\n').map(|i| i + 1).unwrap_or(0);
        let lhs = rest[line_start..pos].trim();
        let after = &rest[pos + 3..];
        let parsed = lhs
            .rsplit_once('_')
            .filter(|(_, sym)| ["A", "B", "C", "D"].contains(sym));
        let Some((model, sym)) = parsed else {
            rest = after;
            continue;
        };
        let close = if after.starts_with('[') {
            after.find(']').unwrap_or(after.len())
        } else {
            0
        };
        let end = after[close..]
            .find(';')
            .map(|e| e + close)
            .ok_or_else(|| parse_err("matlab", format!("no `;` after {lhs}")))?;
        let body = after[..end].trim();
        let values = if let Some(z) = body.strip_prefix("zeros(") {
            let dims: Vec<usize> = z
                .trim_end_matches(')')
                .split(',')
                .map(|d| {
                    d.trim()
                        .parse()
                        .map_err(|_| parse_err("matlab", format!("bad zeros({z}")))
                })
                .collect::<Result<_>>()?;
            DMatrix::zeros(dims[0], *dims.get(1).unwrap_or(&0))
        } else {
            let inner = body.trim_start_matches('[').trim_end_matches(']');
            let rows: Vec<Vec<f64>> = inner
                .split(';')
                .map(|r| {
                    r.split(',')
                        .map(|v| match v.trim() {
                            "NaN" => Ok(f64::NAN),
                            "Inf" => Ok(f64::INFINITY),
                            "-Inf" => Ok(f64::NEG_INFINITY),
                            t => parse_value(t, "matlab"),
                        })
                        .collect::<Result<Vec<f64>>>()
                })
                .collect::<Result<_>>()?;
            let nc = rows.first().map(|r| r.len()).unwrap_or(0);
            if rows.iter().any(|r| r.len() != nc) {
                return Err(parse_err("matlab", format!("ragged matrix {lhs}")));
            }
            DMatrix::from_fn(rows.len(), nc, |i, j| rows[i][j])
        };
        out.push(ParsedMatrix {
            model: model.into(),
            matrix: sym.into(),
            rows: Vec::new(),
            cols: Vec::new(),
            values,
        });
        rest = &after[end..];
    }
    Ok(out)
}

fn python_number(x: f64) -> String {
    if x.is_nan() {
        "np.nan".into()
    } else if x.is_infinite() {
        if x > 0.0 {
            "np.inf".into()
        } else {
            "-np.inf".into()
        }
    } else {
        format_number(x, None)
    }
}

fn python_matrix(m: &DMatrix<f64>, indent: &str) -> String {
    if m.nrows() == 0 || m.ncols() == 0 {
        return format!("np.zeros(({}, {}))", m.nrows(), m.ncols());
    }
    let mut s = String::from("np.array([\n");
    for i in 0..m.nrows() {
        let r: Vec<String> = (0..m.ncols()).map(|j| python_number(m[(i, j)])).collect();
        let _ = writeln!(s, "{indent}    [{}],", r.join(", "));
    }
    let _ = write!(s, "{indent}], dtype=float)");
    s
}

/// A Python script that imports only `numpy` and `control` (python-control
/// 0.9 or later) and builds one top-level variable per model, `NAME =
/// control.ss(A, B, C, D, states=[...], inputs=[...], outputs=[...],
/// name='NAME')`, with lossless `np.array(..., dtype=float)` literals.
pub fn to_python(models: &[(&str, &StateSpace)]) -> Result<String> {
    check_models(models)?;
    let mut out = String::from(
        "\"\"\"flightlin state-space models x' = A x + B u, y = C x + D u (SI units;\n\
         every number printed to round-trip exactly).\"\"\"\n\
         import numpy as np\n\
         import control\n",
    );
    let list = |v: &[String]| {
        format!(
            "[{}]",
            v.iter()
                .map(|s| quote_single(s, false))
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    for (name, ss) in models {
        model_header(&mut out, "#", name, ss);
        let _ = writeln!(out, "{name} = control.ss(");
        for (_, m, _, _) in labelled_matrices(ss) {
            let _ = writeln!(out, "    {},", python_matrix(m, "    "));
        }
        let _ = writeln!(out, "    states={},", list(&ss.states));
        let _ = writeln!(out, "    inputs={},", list(&ss.inputs));
        let _ = writeln!(out, "    outputs={},", list(&ss.outputs));
        let _ = writeln!(out, "    name={},", quote_single(name, false));
        out.push_str(")\n");
    }
    Ok(out)
}

/// Read back the matrices of a script written by [`to_python`]: the four
/// `np.array([...])` / `np.zeros((r, c))` arguments of each `NAME =
/// control.ss(` (names are not read).
pub fn parse_python(text: &str) -> Result<Vec<ParsedMatrix>> {
    let mut out = Vec::new();
    let mut model = String::new();
    let mut k = 0usize;
    let mut lines = text.lines().peekable();
    while let Some(l) = lines.next() {
        if let Some(m) = l.strip_suffix(" = control.ss(") {
            model = m.trim().to_string();
            k = 0;
            continue;
        }
        let t = l.trim();
        let sym = ["A", "B", "C", "D"].get(k).copied().unwrap_or("?");
        if let Some(z) = t.strip_prefix("np.zeros((") {
            let dims: Vec<usize> = z
                .trim_end_matches(',')
                .trim_end_matches(')')
                .trim_end_matches(')')
                .split(',')
                .map(|d| {
                    d.trim()
                        .parse()
                        .map_err(|_| parse_err("python", format!("bad np.zeros(({z}")))
                })
                .collect::<Result<_>>()?;
            out.push(ParsedMatrix {
                model: model.clone(),
                matrix: sym.into(),
                rows: Vec::new(),
                cols: Vec::new(),
                values: DMatrix::zeros(dims[0], *dims.get(1).unwrap_or(&0)),
            });
            k += 1;
        } else if t == "np.array([" {
            let mut rows: Vec<Vec<f64>> = Vec::new();
            for r in lines.by_ref() {
                let r = r.trim();
                if r.starts_with("]") {
                    break;
                }
                let inner = r
                    .trim_end_matches(',')
                    .trim_start_matches('[')
                    .trim_end_matches(']');
                rows.push(
                    inner
                        .split(',')
                        .map(|v| match v.trim() {
                            "np.nan" => Ok(f64::NAN),
                            "np.inf" => Ok(f64::INFINITY),
                            "-np.inf" => Ok(f64::NEG_INFINITY),
                            x => parse_value(x, "python"),
                        })
                        .collect::<Result<_>>()?,
                );
            }
            let nc = rows.first().map(|r| r.len()).unwrap_or(0);
            out.push(ParsedMatrix {
                model: model.clone(),
                matrix: sym.into(),
                rows: Vec::new(),
                cols: Vec::new(),
                values: DMatrix::from_fn(rows.len(), nc, |i, j| {
                    rows[i].get(j).copied().unwrap_or(f64::NAN)
                }),
            });
            k += 1;
        }
    }
    Ok(out)
}

fn json_matrix(m: &DMatrix<f64>) -> Value {
    Value::Array(
        (0..m.nrows())
            .map(|i| {
                Value::Array(
                    (0..m.ncols())
                        .map(|j| {
                            serde_json::Number::from_f64(m[(i, j)])
                                .map(Value::Number)
                                .unwrap_or(Value::Null)
                        })
                        .collect(),
                )
            })
            .collect(),
    )
}

/// JSON: `{"NAME": {"states", "state_units", "inputs", "input_units",
/// "outputs", "output_units", "A", "B", "C", "D"}, ...}` (models keyed by
/// name, in serde_json's key order), matrices as arrays of rows; numbers
/// round-trip exactly (non-finite ones are `null`).
pub fn to_json(models: &[(&str, &StateSpace)]) -> Result<String> {
    check_models(models)?;
    let mut map = serde_json::Map::new();
    for (name, ss) in models {
        map.insert(
            name.to_string(),
            json!({
                "states": ss.states,
                "state_units": ss.state_units,
                "inputs": ss.inputs,
                "input_units": ss.input_units,
                "outputs": ss.outputs,
                "output_units": ss.output_units,
                "A": json_matrix(&ss.a),
                "B": json_matrix(&ss.b),
                "C": json_matrix(&ss.c),
                "D": json_matrix(&ss.d),
            }),
        );
    }
    serde_json::to_string_pretty(&Value::Object(map)).map_err(|e| Error::InvalidParameter {
        field: "json".into(),
        reason: e.to_string(),
    })
}
