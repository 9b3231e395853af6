//! The output of `flightlin symbolic`: the formulas of
//! [`crate::analysis::symbolic`] as aligned text, LaTeX `bmatrix`
//! equations or one JSON object, and the errata as formulas.
//!
//! JSON: `{"form", "reference", "states", "inputs", "rows", "conditions":
//! [TEXT], "symbols": {NAME: MEANING}, "M": [[EXPR]], "K": [[EXPR]], "U":
//! [[EXPR]]}` (plus `"A"`, `"B"` with `--ab`); `EXPR` in plain infix
//! syntax (numbers, names, `+ - * / ^`, parentheses, `sin cos tan sqrt`),
//! `"0"` for zero.

use crate::analysis::symbolic::errata::{errata, FormulaErratum};
use crate::analysis::symbolic::print::{meaning, name_text, Formulas, Style};
use crate::analysis::symbolic::state_space::{Quotient, StateSpace};
use crate::analysis::symbolic::{derive, Form};
use crate::error::{Error, Result};
use serde_json::{json, Map, Value};

/// Output syntax of `flightlin symbolic`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SymbolicFormat {
    /// Aligned matrices with a legend.
    Text,
    /// LaTeX `bmatrix` equations with the chapter's symbols.
    Latex,
    /// One JSON object.
    Json,
}

/// What to print.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SymbolicRequest {
    /// The form.
    pub form: Form,
    /// The syntax.
    pub format: SymbolicFormat,
    /// Add `A = -M^-1 K`, `B = M^-1 U` (decoupled forms only).
    pub ab: bool,
    /// Print the errata of (2.104), (2.111) as formulas instead.
    pub errata: bool,
}

/// The description of the reference of a form.
pub fn reference_text(form: Form) -> &'static str {
    match form {
        Form::Full => {
            "general: U0, V0, W0, p0, q0, r0, phi0, theta0, psi0 free, Vref^2 = U0^2 + V0^2 + W0^2, \
             x0' = (0, 0, 0, 0, 0, 0, S321(e0)^-1 omega0)"
        }
        _ => {
            "(2.92): V0 = p0 = r0 = phi0 = 0; U0, W0, q0, theta0 free, Vref^2 = U0^2 + W0^2, \
             theta0' = q0"
        }
    }
}

fn matrix_name(form: Form, m: &str) -> String {
    match form {
        Form::Longitudinal => format!("{m}_LON"),
        Form::Lateral => format!("{m}_LAT"),
        Form::Full => m.to_string(),
    }
}

/// The output of a request.
pub fn symbolic_output(req: &SymbolicRequest) -> Result<String> {
    if req.errata {
        return Ok(errata_output(req.format));
    }
    if req.ab && req.form == Form::Full {
        return Err(Error::InvalidParameter {
            field: "--ab".into(),
            reason: "A and B are given for the decoupled forms only (--form longitudinal or lateral); the full form's M is a 9x9 of formulas".into(),
        });
    }
    let d = derive(req.form);
    let mut f = Formulas::of(&d);
    let ss = if req.ab { f.state_space() } else { None };
    if req.ab && ss.is_none() {
        return Err(Error::SingularMass {
            condition: "M of this form is singular identically".into(),
            cond: f64::INFINITY,
        });
    }
    let mut conditions = vec![
        format!("reference {}", reference_text(req.form)),
        "derivatives off the chessboard of (2.88) are zero".to_string(),
    ];
    conditions.extend(d.recorded_conditions());
    for c in f.nonzero_conditions(Style::Plain) {
        if !conditions.contains(&c) {
            conditions.push(c);
        }
    }
    if let Some(ss) = &ss {
        for p in &ss.det_factors {
            conditions.push(format!(
                "M invertible: {} != 0",
                f.poly_text(p, Style::Plain)
            ));
        }
    }
    Ok(match req.format {
        SymbolicFormat::Json => json_output(&f, ss.as_ref(), &conditions),
        SymbolicFormat::Text => text_output(&f, ss.as_ref(), &conditions),
        SymbolicFormat::Latex => latex_output(&f, ss.as_ref(), &conditions),
    })
}

type Cells = Vec<Vec<String>>;

fn cells(f: &Formulas, style: Style) -> [Cells; 3] {
    let m = |w: usize| {
        f.mats[w]
            .iter()
            .map(|r| r.iter().map(|e| f.text(e, style)).collect())
            .collect()
    };
    [m(0), m(1), m(2)]
}

fn quotient_cells(f: &Formulas, q: &[Vec<Quotient>], style: Style) -> Cells {
    q.iter()
        .map(|r| r.iter().map(|e| f.quotient_text(e, style)).collect())
        .collect()
}

fn json_output(f: &Formulas, ss: Option<&StateSpace>, conditions: &[String]) -> String {
    let [m, k, u] = cells(f, Style::Plain);
    let mut o = Map::new();
    o.insert("form".into(), json!(f.form.name()));
    o.insert("reference".into(), json!(reference_text(f.form)));
    o.insert("states".into(), json!(f.states));
    o.insert("inputs".into(), json!(f.inputs));
    o.insert("rows".into(), json!(f.rows));
    o.insert("conditions".into(), json!(conditions));
    let mut symbols = Map::new();
    for n in f.names_used() {
        symbols.insert(n.clone(), Value::String(meaning(&n)));
    }
    o.insert("symbols".into(), Value::Object(symbols));
    o.insert("M".into(), json!(m));
    o.insert("K".into(), json!(k));
    o.insert("U".into(), json!(u));
    if let Some(ss) = ss {
        o.insert("A".into(), json!(quotient_cells(f, &ss.a, Style::Plain)));
        o.insert("B".into(), json!(quotient_cells(f, &ss.b, Style::Plain)));
    }
    let mut s = serde_json::to_string_pretty(&Value::Object(o)).unwrap_or_default();
    s.push('\n');
    s
}

/// A matrix of formulas aligned under its row and column names.
fn aligned(name: &str, rows: &[&str], cols: &[&str], c: &Cells) -> String {
    let w0 = rows.iter().map(|r| r.len()).max().unwrap_or(0);
    let widths: Vec<usize> = (0..cols.len())
        .map(|j| {
            c.iter()
                .map(|r| r[j].len())
                .chain(std::iter::once(cols[j].len()))
                .max()
                .unwrap_or(1)
        })
        .collect();
    let mut s = format!("{name}:\n{:w0$}", "");
    for (j, col) in cols.iter().enumerate() {
        s.push_str(&format!("  {col:<w$}", w = widths[j]));
    }
    let trimmed = s.trim_end().len();
    s.truncate(trimmed);
    s.push('\n');
    for (i, r) in rows.iter().enumerate() {
        s.push_str(&format!("{r:<w0$}"));
        for (j, cell) in c[i].iter().enumerate() {
            s.push_str(&format!("  {cell:<w$}", w = widths[j]));
        }
        let trimmed = s.trim_end().len();
        s.truncate(trimmed);
        s.push('\n');
    }
    s.push('\n');
    s
}

fn text_output(f: &Formulas, ss: Option<&StateSpace>, conditions: &[String]) -> String {
    let [m, k, u] = cells(f, Style::Plain);
    let title = match f.form {
        Form::Longitudinal => "Longitudinal form (2.101), M x' + K x = U u, exact, formulas",
        Form::Lateral => "Lateral-directional form (2.108), M x' + K x = U u, exact, formulas",
        Form::Full => "Full 9-state model (2.38)-(2.64), M dx' + K dx = U du, exact, formulas",
    };
    let mut s = format!(
        "== {title} ==\nreference: {}\nstates: {}; inputs: {}\n\n",
        reference_text(f.form),
        f.states.join(", "),
        f.inputs.join(", ")
    );
    s += &aligned(&matrix_name(f.form, "M"), &f.rows, &f.states, &m);
    s += &aligned(&matrix_name(f.form, "K"), &f.rows, &f.states, &k);
    s += &aligned(&matrix_name(f.form, "U"), &f.rows, &f.inputs, &u);
    if let Some(ss) = ss {
        let a = quotient_cells(f, &ss.a, Style::Plain);
        let b = quotient_cells(f, &ss.b, Style::Plain);
        s += &aligned(&matrix_name(f.form, "A"), &f.states, &f.states, &a);
        s += &aligned(&matrix_name(f.form, "B"), &f.states, &f.inputs, &b);
    }
    s += "conditions:\n";
    for c in conditions {
        s += &format!("  {c}\n");
    }
    s += "\nsymbols:\n";
    for n in f.names_used() {
        s += &format!("  {n:<12} {}\n", meaning(&n));
    }
    s
}

fn bmatrix(name: &str, c: &Cells) -> String {
    let rows: Vec<String> = c.iter().map(|r| r.join(" & ")).collect();
    format!(
        "\\begin{{equation}}\n{name} = \\begin{{bmatrix}}\n{}\n\\end{{bmatrix}}\n\\end{{equation}}\n",
        rows.join(" \\\\\n")
    )
}

fn latex_output(f: &Formulas, ss: Option<&StateSpace>, conditions: &[String]) -> String {
    let [m, k, u] = cells(f, Style::Latex);
    let sub = match f.form {
        Form::Longitudinal => "_{\\mathrm{LON}}",
        Form::Lateral => "_{\\mathrm{LAT}}",
        Form::Full => "",
    };
    let names: Vec<String> = f
        .states
        .iter()
        .map(|n| name_text(n, Style::Latex))
        .collect();
    let mut s = format!(
        "% flightlin symbolic --form {} --format latex\n% states ({}), inputs ({}); rows {}\n% reference {}\n",
        f.form.name(),
        names.join(", "),
        f.inputs.join(", "),
        f.rows.join(", "),
        reference_text(f.form)
    );
    s += &bmatrix(&format!("M{sub}"), &m);
    s += &bmatrix(&format!("K{sub}"), &k);
    s += &bmatrix(&format!("U{sub}"), &u);
    if let Some(ss) = ss {
        s += &bmatrix(&format!("A{sub}"), &quotient_cells(f, &ss.a, Style::Latex));
        s += &bmatrix(&format!("B{sub}"), &quotient_cells(f, &ss.b, Style::Latex));
    }
    for c in conditions {
        s += &format!("% valid where: {c}\n");
    }
    s
}

fn erratum_json(e: &FormulaErratum) -> Value {
    json!({
        "form": e.form.name(),
        "entry": format!("{}[{}][{}]", matrix_name(e.form, e.matrix), e.row, e.col),
        "printed": e.printed,
        "exact": e.exact,
        "difference": e.difference,
        "vanishes_when": e.vanishes_when,
    })
}

fn errata_output(format: SymbolicFormat) -> String {
    let style = if format == SymbolicFormat::Latex {
        Style::Latex
    } else {
        Style::Plain
    };
    let list = errata(style);
    match format {
        SymbolicFormat::Json => {
            let v: Vec<Value> = list.iter().map(erratum_json).collect();
            let mut s = serde_json::to_string_pretty(&Value::Array(v)).unwrap_or_default();
            s.push('\n');
            s
        }
        _ => {
            let mut s = String::from(
                "== Errata of (2.104), (2.111): printed against exact, derived ==\n\
                 (printed: the chapter's formula, signs restored, U0 read as Vref; exact: derived\n\
                 from the residual; difference = printed - exact; it vanishes under the listed\n\
                 assumptions, each substituted in turn)\n\n",
            );
            for e in &list {
                s += &format!(
                    "{}[{}][{}]\n  printed:    {}\n  exact:      {}\n  difference: {}\n  vanishes when: {}\n\n",
                    matrix_name(e.form, e.matrix),
                    e.row,
                    e.col,
                    e.printed,
                    e.exact,
                    e.difference,
                    if e.vanishes_when.is_empty() {
                        "none of the named assumptions".to_string()
                    } else {
                        e.vanishes_when.join(", or ")
                    }
                );
            }
            s
        }
    }
}
