//! The table formats: CSV, Markdown and LaTeX, with the readers of the
//! CSV and Markdown tables.

use super::{
    check_models, format_number, labelled_matrices, name_list, parse_err, parse_value, ParsedMatrix,
};
use crate::analysis::outputs::StateSpace;
use crate::error::Result;
use nalgebra::DMatrix;
use std::fmt::Write as _;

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
