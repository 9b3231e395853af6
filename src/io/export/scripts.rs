//! The script formats: a MATLAB/Octave script and a Python script, with
//! the keywords a model name may not be, the quoting of names, and the
//! readers of both scripts' matrices.

use super::{
    check_models, format_number, labelled_matrices, name_list, parse_err, parse_value, ParsedMatrix,
};
use crate::analysis::outputs::StateSpace;
use crate::error::Result;
use nalgebra::DMatrix;
use std::fmt::Write as _;

pub(super) const PY_KEYWORDS: [&str; 35] = [
    "False", "None", "True", "and", "as", "assert", "async", "await", "break", "class", "continue",
    "def", "del", "elif", "else", "except", "finally", "for", "from", "global", "if", "import",
    "in", "is", "lambda", "nonlocal", "not", "or", "pass", "raise", "return", "try", "while",
    "with", "yield",
];

pub(super) const MATLAB_KEYWORDS: [&str; 20] = [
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
/// running it in GNU Octave 7.3 with `control` 3.4.0 (`tests/all/export.rs`:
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
