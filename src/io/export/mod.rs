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

mod json;
mod scripts;
mod tables;

pub use json::to_json;
pub use scripts::{parse_matlab, parse_python, to_matlab, to_python};
use scripts::{MATLAB_KEYWORDS, PY_KEYWORDS};
pub use tables::{latex_symbol, parse_csv, parse_markdown, to_csv, to_latex, to_markdown};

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
