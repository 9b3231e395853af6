//! Generated code: the generic model traced for one aircraft and printed as
//! straight-line C99 or Rust.
//!
//! The residual `F(x', x, u; rho)` of (2.36a-i) is run once on the symbolic
//! scalar ([`crate::model::symbolic::Sym`]) with the aircraft's numbers as
//! exact constants ([`trace::trace_aircraft`]). The graph is simplified as
//! it is built (constants folded exactly, zero terms dropped, equal
//! subexpressions shared); its Jacobians `M = dF/dx'`, `K = dF/dx`, `U =
//! -dF/du` (2.42) come from the chain rule on the graph, and `A = -M^-1 K`,
//! `B = M^-1 U` (2.103) from block elimination on the graph
//! ([`blocks`]). Table segments, out-of-range policies and the layers of an
//! atmosphere are selections in the graph, so the generated functions are
//! right over the model's whole domain, not only at the trace's sample.
//! [`emit`] prints the topologically sorted instruction list
//! ([`program::Printer`]) as one self-contained file. Nothing of the
//! physics is written a second time: the generated source is the generic
//! residual, evaluated for this aircraft.
//!
//! The functions of a generated file (`NAME` from `--name`):
//!
//! ```c
//! int NAME_residual(const double xdot[9], const double x[9], const double u[4], double rho, double F[9]);
//! int NAME_jacobians(const double xdot[9], const double x[9], const double u[4], double rho,
//!                    double M[81], double K[81], double U[36]);
//! int NAME_state_space(const double xdot[9], const double x[9], const double u[4], double rho,
//!                      double M[81], double K[81], double U[36], double A[81], double B[36]);
//! int NAME_actions(const double xdot[9], const double x[9], const double u[4], double rho,
//!                  double FM[6]);
//! int NAME_actions_jacobian(const double xdot[9], const double x[9], const double u[4], double rho,
//!                           double FM[6], double J[84]);
//! int NAME_domain(const double x[9], const double u[4], double rho);
//! int NAME_trim_level(const double z[3], const double p[3], double r[3]);
//! int NAME_trim_level_jacobian(const double z[3], const double p[3], double r[3], double J[9]);
//! int NAME_trim_turn(const double z[6], const double p[4], double r[6]);
//! int NAME_trim_turn_jacobian(const double z[6], const double p[4], double r[6], double J[36]);
//! ```
//!
//! (in Rust `NAME::residual(&xdot, &x, &u, rho, &mut f)` and so on, over
//! `[f64; N]`). States `x = (U, V, W, p, q, r, phi, theta, psi)` in m/s,
//! rad/s, rad (body axes at G), inputs `u = (dT, de, da, dr)`, `rho` in
//! kg/m^3, matrices row-major. The first three return 0, or 1 when an
//! output is not finite; `NAME_domain` returns 0 inside the model's domain
//! or the code of the first bound violated, listed at the top of the file.
//! The trim functions are the trim's scaled equations in its unknowns
//! ([`crate::analysis::trim::kernels`], traced by [`trace::trace_trim`]):
//! level `z = (alpha, de, dT)`, `p = (V, gamma, rho)`; coordinated turn `z
//! = (alpha, beta, dT, de, da, dr)`, `p = (V, gamma, rho, psi')`; with
//! their Jacobians `dr/dz`.

pub mod blocks;
pub mod generated;
pub mod program;
pub mod trace;

pub use program::Lang;
pub use trace::{trace_aircraft, Argument, TracedModel};

use crate::error::{Error, Result};
use crate::model::equations::{input, row, state};
use crate::model::symbolic::{Node, NodeId};
use program::{literal, Printer};
use std::fmt::Write;

/// Where a generated file came from, for its header comment.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Provenance {
    /// The aircraft's name.
    pub aircraft: String,
    /// The aircraft file as the user named it (or a description).
    pub file: String,
    /// The SHA-256 of the file's bytes, in hex.
    pub sha256: String,
    /// The command that produced the file.
    pub command: String,
}

/// The SHA-256 of `bytes` in lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest;
    let d = sha2::Sha256::digest(bytes);
    d.iter().fold(String::with_capacity(64), |mut s, b| {
        let _ = write!(s, "{b:02x}");
        s
    })
}

/// Whether `name` is a C identifier (and not a C99 keyword) that also
/// serves as a Rust module name: ASCII letters, digits and `_`, not
/// starting with a digit.
pub fn check_name(name: &str) -> Result<()> {
    const KEYWORDS: [&str; 37] = [
        "auto",
        "break",
        "case",
        "char",
        "const",
        "continue",
        "default",
        "do",
        "double",
        "else",
        "enum",
        "extern",
        "float",
        "for",
        "goto",
        "if",
        "inline",
        "int",
        "long",
        "register",
        "restrict",
        "return",
        "short",
        "signed",
        "sizeof",
        "static",
        "struct",
        "switch",
        "typedef",
        "union",
        "unsigned",
        "void",
        "volatile",
        "while",
        "_Bool",
        "_Complex",
        "_Imaginary",
    ];
    const RUST_KEYWORDS: [&str; 14] = [
        "as", "fn", "impl", "let", "loop", "match", "mod", "move", "mut", "pub", "ref", "self",
        "crate", "super",
    ];
    let ok_chars = name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    let first_ok = name
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_');
    let reason = if name.is_empty() {
        Some("must not be empty".to_string())
    } else if !ok_chars || !first_ok {
        Some(format!(
            "`{name}` is not a C identifier: use ASCII letters, digits and `_`, not starting with a digit"
        ))
    } else if KEYWORDS.contains(&name) || RUST_KEYWORDS.contains(&name) {
        Some(format!("`{name}` is a C or Rust keyword"))
    } else {
        None
    };
    match reason {
        Some(reason) => Err(Error::InvalidParameter {
            field: "--name".into(),
            reason,
        }),
        None => Ok(()),
    }
}

/// Symbols (as argument kinds) a node depends on.
fn depends_on_xdot(m: &TracedModel, root: NodeId) -> bool {
    let mut stack = vec![root];
    let mut seen = std::collections::HashSet::new();
    while let Some(n) = stack.pop() {
        if !seen.insert(n) {
            continue;
        }
        if let Node::Symbol(k) = m.graph.node(n) {
            if matches!(m.arguments[*k as usize], Argument::Xdot(_)) {
                return true;
            }
        }
        stack.extend(m.graph.children(n).iter().flatten().copied());
    }
    false
}

/// The domain codes of a traced model: `(code, description)`.
pub fn domain_codes(m: &TracedModel) -> Vec<(i32, String)> {
    let mut v = vec![
        (1, "an argument (x, u or rho) is not finite".to_string()),
        (2, "rho is not positive".to_string()),
    ];
    let mut code = 3;
    for b in &m.domain {
        v.push((code, b.description.clone()));
        code += 1;
    }
    for a in &m.assumptions {
        v.push((
            code,
            format!("the generic code assumed {} (it branched on it)", a.text),
        ));
        code += 1;
    }
    v
}

fn header(
    out: &mut String,
    lang: Lang,
    layout: Layout,
    name: &str,
    m: &TracedModel,
    p: &Provenance,
    temps: usize,
) {
    let mut lines = header_lines(lang, name, m, p, temps);
    if layout == Layout::ColumnMajor {
        for l in &mut lines {
            *l = l
                .replace("Matrices row-major:", "Matrices column-major:")
                .replace("M[9*i + j] = dF_i/dxdot_j.", "M[i + 9*j] = dF_i/dxdot_j.");
        }
    }
    match lang {
        Lang::C => {
            out.push_str("/*\n");
            for l in lines {
                if l.is_empty() {
                    out.push_str(" *\n");
                } else {
                    let _ = writeln!(out, " * {l}");
                }
            }
            out.push_str(" */\n");
        }
        Lang::Rust => {
            for l in lines {
                if l.is_empty() {
                    out.push_str("//!\n");
                } else {
                    let _ = writeln!(out, "//! {l}");
                }
            }
        }
    }
}

fn header_lines(
    lang: Lang,
    name: &str,
    m: &TracedModel,
    p: &Provenance,
    temps: usize,
) -> Vec<String> {
    let fname = |f: &str| match lang {
        Lang::C => format!("{name}_{f}"),
        Lang::Rust => format!("{name}::{f}"),
    };
    let mut l = vec![
        format!(
            "Generated by flightlin {} with `{}`. Do not edit: regenerate.",
            env!("CARGO_PKG_VERSION"),
            p.command
        ),
        format!(
            "Aircraft `{}` from {} (SHA-256 {}).",
            p.aircraft, p.file, p.sha256
        ),
        String::new(),
        "The rigid-aircraft residual F(x', x, u; rho) of (2.36a-i), traced from flightlin's".into(),
        "generic model with this aircraft's numbers as constants, and its exact derivatives:"
            .into(),
        format!(
            "  {}: F (9 rows: {})",
            fname("residual"),
            row::NAMES.join(", ")
        ),
        format!(
            "  {}: M = dF/dx' (9x9), K = dF/dx (9x9), U = -dF/du (9x4), so M dx' + K dx = U du",
            fname("jacobians")
        ),
        format!(
            "  {}: M, K, U and A = -M^-1 K (9x9), B = M^-1 U (9x4)",
            fname("state_space")
        ),
        format!(
            "  {}, {}: the aerodynamic and propulsive actions (X, Y, Z, L, M, N) alone, and",
            fname("actions"),
            fname("actions_jacobian")
        ),
        "    their Jacobian (6x14, columns U, V, W, p, q, r, U', V', W', dT, de, da, dr, rho)"
            .into(),
        format!(
            "  {}: 0 inside the model's domain, else a code below",
            fname("domain")
        ),
    ];
    match &m.trim {
        Ok(_) => {
            l.push(format!(
                "  {}, {}: the level-trim equations (U', W', q') at",
                fname("trim_level"),
                fname("trim_level_jacobian")
            ));
            l.push(
                "    z = (alpha, de, dT), p = (V, gamma, rho), and their Jacobian dr/dz (3x3)"
                    .into(),
            );
            l.push(format!(
                "  {}, {}: the coordinated-turn equations (U', V', W', p', q', r')",
                fname("trim_turn"),
                fname("trim_turn_jacobian")
            ));
            l.push("    at z = (alpha, beta, dT, de, da, dr), p = (V, gamma, rho, psi'), and dr/dz (6x6);".into());
            l.push(
                "    rows scaled to accelerations (forces / m, J^-1 moments), as flightlin's trim"
                    .into(),
            );
        }
        Err(why) => l.push(format!("  (no trim functions: {why})")),
    }
    l.extend([
        format!(
            "x = ({}) in m/s, rad/s, rad (body axes at the centre of gravity), xdot its derivative,",
            state::NAMES.join(", ")
        ),
        format!(
            "u = ({}) (throttle 0..1, deflections in rad), rho the air density (kg/m^3).",
            input::NAMES.join(", ")
        ),
        "Force rows in N, moment rows in N m, kinematic rows in rad/s. Matrices row-major:".into(),
        "M[9*i + j] = dF_i/dxdot_j. The first three return 0, or 1 if an output is not finite".into(),
        "(M singular makes A, B non-finite). Tables extrapolate or clamp per their policy.".into(),
        format!(
            "M is solved by blocks of states {} ({} temporaries in {}).",
            m.blocks
                .iter()
                .map(|b| format!(
                    "({})",
                    b.iter().map(|i| state::NAMES[*i]).collect::<Vec<_>>().join(", ")
                ))
                .collect::<Vec<_>>()
                .join(", "),
            temps,
            fname("state_space")
        ),
        String::new(),
        format!("{} codes:", fname("domain")),
        "  0  inside".into(),
    ]);
    for (c, d) in domain_codes(m) {
        l.push(format!("  {c}  {d}"));
    }
    l
}

fn c_array(name: &str, n: usize) -> String {
    format!("double {name}[{n}]")
}

/// One function: its name, its outputs `(C name, Rust name, roots, rows)`
/// (an output of `rows` rows and `roots.len() / rows` columns, printed in
/// the layout's order), as source.
struct Func<'a> {
    name: &'static str,
    doc: &'static str,
    outputs: Vec<(&'static str, &'static str, &'a [NodeId], usize)>,
}

/// The order of a generated matrix's entries in its array.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Layout {
    /// `M[n*i + j]` is row `i`, column `j` (C's and the command's default).
    #[default]
    RowMajor,
    /// `M[i + r*j]` (`r` rows): nalgebra's storage, so that a Rust caller
    /// builds its matrices by a plain copy (`SMatrix::from_column_slice`).
    ColumnMajor,
}

/// The inputs of a generated function: C parameter list, Rust parameter
/// list, and the statement that marks them used.
struct Inputs {
    c: &'static str,
    rust: &'static str,
    c_used: &'static str,
    rust_used: &'static str,
}

/// The inputs of the model's functions: `(xdot, x, u, rho)`.
const MODEL_INPUTS: Inputs = Inputs {
    c: "const double xdot[9], const double x[9], const double u[4], double rho",
    rust: "xdot: &[f64; 9], x: &[f64; 9], u: &[f64; 4], rho: f64",
    c_used: "(void)xdot; (void)x; (void)u; (void)rho;",
    rust_used: "let _ = (xdot, x, u, rho);",
};

/// The inputs of the level trim kernel: `(z, p)`.
const LEVEL_INPUTS: Inputs = Inputs {
    c: "const double z[3], const double p[3]",
    rust: "z: &[f64; 3], p: &[f64; 3]",
    c_used: "(void)z; (void)p;",
    rust_used: "let _ = (z, p);",
};

/// The inputs of the turn trim kernel: `(z, p)`.
const TURN_INPUTS: Inputs = Inputs {
    c: "const double z[6], const double p[4]",
    rust: "z: &[f64; 6], p: &[f64; 4]",
    c_used: "(void)z; (void)p;",
    rust_used: "let _ = (z, p);",
};

#[allow(clippy::too_many_arguments)]
fn function(
    out: &mut String,
    lang: Lang,
    layout: Layout,
    name: &str,
    graph: &crate::model::symbolic::Graph,
    args: &[Argument],
    inputs: &Inputs,
    f: &Func,
) -> usize {
    let pr = Printer::new(graph, args, lang);
    let doc = match layout {
        Layout::RowMajor => f.doc.to_string(),
        Layout::ColumnMajor => f.doc.replace("row-major", "column-major"),
    };
    let roots: Vec<NodeId> = f.outputs.iter().flat_map(|o| o.2.iter().copied()).collect();
    let prog = pr.program(&roots);
    match lang {
        Lang::C => {
            let outs: Vec<String> = f.outputs.iter().map(|o| c_array(o.0, o.2.len())).collect();
            let _ = writeln!(out, "\n/* {doc} */");
            let _ = writeln!(
                out,
                "int {name}_{}({},\n    {})\n{{",
                f.name,
                inputs.c,
                outs.join(", ")
            );
            let _ = writeln!(out, "    {}", inputs.c_used);
        }
        Lang::Rust => {
            let outs: Vec<String> = f
                .outputs
                .iter()
                .map(|o| format!("{}: &mut [f64; {}]", o.1, o.2.len()))
                .collect();
            let _ = writeln!(out, "\n/// {doc}");
            out.push_str("#[rustfmt::skip]\n#[allow(clippy::too_many_arguments)]\n");
            let _ = writeln!(
                out,
                "pub fn {}({}, {}) -> i32 {{",
                f.name,
                inputs.rust,
                outs.join(", ")
            );
            let _ = writeln!(out, "    {}", inputs.rust_used);
        }
    }
    for l in &prog.lines {
        let _ = writeln!(out, "    {l}");
    }
    for (cn, rn, r, rows) in &f.outputs {
        let arr = match lang {
            Lang::C => cn,
            Lang::Rust => rn,
        };
        let cols = r.len() / rows;
        for (i, id) in r.iter().enumerate() {
            let k = match layout {
                Layout::RowMajor => i,
                Layout::ColumnMajor => (i % cols) * rows + i / cols,
            };
            let _ = writeln!(out, "    {arr}[{k}] = {};", pr.bare(*id));
        }
    }
    match lang {
        Lang::C => {
            out.push_str("    int bad = 0;\n");
            for (cn, _, r, _) in &f.outputs {
                let _ = writeln!(
                    out,
                    "    for (int i = 0; i < {}; ++i) bad |= !isfinite({cn}[i]);",
                    r.len()
                );
            }
            out.push_str("    return bad;\n}\n");
        }
        Lang::Rust => {
            // one loop per array (a reduction the compiler vectorizes; over
            // a chain of iterators it did not)
            out.push_str("    let mut bad = false;\n");
            for o in &f.outputs {
                let _ = writeln!(
                    out,
                    "    for v in {}.iter() {{ bad |= !v.is_finite(); }}",
                    o.1
                );
            }
            out.push_str("    i32::from(bad)\n}\n");
        }
    }
    prog.temporaries
}

/// The four trim kernels of `t` (value and Jacobian of the level and the
/// turn equations), each `(name, source)`.
fn trim_functions(
    lang: Lang,
    layout: Layout,
    name: &str,
    t: &trace::TracedTrim,
) -> Vec<(&'static str, String)> {
    let funcs = [
        (
            &LEVEL_INPUTS,
            Func {
                name: "trim_level",
                doc: "The level-trim equations (U', W' in m/s^2, q' in rad/s^2: (2.36a-f) scaled to accelerations, theta = alpha + gamma, wings level, no sideslip) at z = (alpha, de, dT), p = (V, gamma, rho).",
                outputs: vec![("r", "r_out", &t.level[..], 3)],
            },
        ),
        (
            &LEVEL_INPUTS,
            Func {
                name: "trim_level_jacobian",
                doc: "The level-trim equations and their Jacobian dr/dz, row-major 3 x 3.",
                outputs: vec![
                    ("r", "r_out", &t.level[..], 3),
                    ("J", "j_out", &t.level_jacobian[..], 3),
                ],
            },
        ),
        (
            &TURN_INPUTS,
            Func {
                name: "trim_turn",
                doc: "The coordinated-turn equations (U', V', W' in m/s^2, p', q', r' in rad/s^2; phi, theta from zero lateral load and the climb rate in closed form) at z = (alpha, beta, dT, de, da, dr), p = (V, gamma, rho, psi').",
                outputs: vec![("r", "r_out", &t.turn[..], 6)],
            },
        ),
        (
            &TURN_INPUTS,
            Func {
                name: "trim_turn_jacobian",
                doc: "The coordinated-turn equations and their Jacobian dr/dz, row-major 6 x 6.",
                outputs: vec![
                    ("r", "r_out", &t.turn[..], 6),
                    ("J", "j_out", &t.turn_jacobian[..], 6),
                ],
            },
        ),
    ];
    funcs
        .iter()
        .map(|(inputs, f)| {
            let mut body = String::new();
            function(
                &mut body,
                lang,
                layout,
                name,
                &t.graph,
                &t.arguments,
                inputs,
                f,
            );
            (f.name, body)
        })
        .collect()
}

fn domain_function(out: &mut String, lang: Lang, name: &str, m: &TracedModel) {
    let pr = Printer::new(&m.graph, &m.arguments, lang);
    let mut roots: Vec<NodeId> = m.domain.iter().map(|b| b.quantity).collect();
    for a in &m.assumptions {
        roots.push(a.lhs);
        roots.push(a.rhs);
    }
    let prog = pr.program(&roots);
    let doc = "The domain of the model at (x, u, rho): 0 inside, else the code of the first bound violated (listed at the top).";
    match lang {
        Lang::C => {
            let _ = writeln!(out, "\n/* {doc} */");
            let _ = writeln!(
                out,
                "int {name}_domain(const double x[9], const double u[4], double rho)\n{{"
            );
            out.push_str("    for (int i = 0; i < 9; ++i) if (!isfinite(x[i])) return 1;\n");
            out.push_str("    for (int i = 0; i < 4; ++i) if (!isfinite(u[i])) return 1;\n");
            out.push_str("    if (!isfinite(rho)) return 1;\n");
            out.push_str("    if (!(rho > 0.0)) return 2;\n");
        }
        Lang::Rust => {
            let _ = writeln!(out, "\n/// {doc}");
            out.push_str("#[rustfmt::skip]\n");
            out.push_str("pub fn domain(x: &[f64; 9], u: &[f64; 4], rho: f64) -> i32 {\n");
            out.push_str("    if !x.iter().chain(u.iter()).all(|v| v.is_finite()) || !rho.is_finite() { return 1; }\n");
            out.push_str("    if !(rho > 0.0) { return 2; }\n");
        }
    }
    for l in &prog.lines {
        let _ = writeln!(out, "    {l}");
    }
    // the condition of each code from 3 on, in the order of `domain_codes`
    let bounds = m.domain.iter().map(|b| {
        let q = pr.operand(b.quantity);
        let (lo, hi) = (literal(b.lower), literal(b.upper));
        match (b.lower > f64::NEG_INFINITY, b.upper < f64::INFINITY, lang) {
            (true, true, Lang::Rust) => format!("({lo}..={hi}).contains(&{q})"),
            (true, true, Lang::C) => format!("{q} >= {lo} && {q} <= {hi}"),
            (true, false, _) => format!("{q} >= {lo}"),
            (false, true, _) => format!("{q} <= {hi}"),
            (false, false, Lang::C) => format!("!isnan({q})"),
            (false, false, Lang::Rust) => format!("!f64::is_nan({q})"),
        }
    });
    let assumed = m.assumptions.iter().map(|a| {
        format!(
            "{} {} {}",
            pr.operand(a.lhs),
            a.op.symbol(),
            pr.operand(a.rhs)
        )
    });
    for (k, c) in bounds.chain(assumed).enumerate() {
        let code = k + 3;
        let _ = match lang {
            Lang::C => writeln!(out, "    if (!({c})) return {code};"),
            Lang::Rust => writeln!(out, "    if !({c}) {{ return {code}; }}"),
        };
    }
    match lang {
        Lang::C => out.push_str("    return 0;\n}\n"),
        Lang::Rust => out.push_str("    0\n}\n"),
    }
}

/// The generated source of the traced model `m` in `lang`, its functions
/// prefixed (C) or its module (Rust) named `name` (a C identifier,
/// [`check_name`]). Deterministic: the same model and provenance give the
/// same bytes.
///
/// [`Error::InvalidParameter`] for a bad `name`, or a domain bound of the
/// model that depends on `x'` (which `NAME_domain(x, u, rho)` cannot see).
pub fn emit(m: &TracedModel, lang: Lang, name: &str, p: &Provenance) -> Result<String> {
    emit_with(m, lang, Layout::RowMajor, name, p)
}

fn emit_parts<'a>(
    m: &TracedModel,
    lang: Lang,
    layout: Layout,
    name: &str,
    p: &Provenance,
) -> Result<Emitted<'a>> {
    check_name(name)?;
    if let Some(b) = m.domain.iter().find(|b| depends_on_xdot(m, b.quantity)) {
        return Err(Error::InvalidParameter {
            field: "codegen".into(),
            reason: format!(
                "the domain bound \"{}\" depends on the state derivative (alpha-dot), which \
                 {name}_domain(x, u, rho) does not take; give that table the `clamp` policy",
                b.description
            ),
        });
    }
    let funcs = [
        Func {
            name: "residual",
            doc: "The residual F(x', x, u; rho) of (2.36a-i), 9 rows.",
            outputs: vec![("F", "f_out", &m.residual[..], 9)],
        },
        Func {
            name: "jacobians",
            doc: "M = dF/dx', K = dF/dx, U = -dF/du (2.42), row-major.",
            outputs: vec![
                ("M", "m_out", &m.m[..], 9),
                ("K", "k_out", &m.k[..], 9),
                ("U", "u_out", &m.u[..], 9),
            ],
        },
        Func {
            name: "state_space",
            doc: "M, K, U and A = -M^-1 K, B = M^-1 U (2.103), row-major.",
            outputs: vec![
                ("M", "m_out", &m.m[..], 9),
                ("K", "k_out", &m.k[..], 9),
                ("U", "u_out", &m.u[..], 9),
                ("A", "a_out", &m.a[..], 9),
                ("B", "b_out", &m.b[..], 9),
            ],
        },
        Func {
            name: "actions",
            doc: "The aerodynamic and propulsive actions alone: force (X, Y, Z) in N and moment (L, M, N) in N m, body axes at G (2.35).",
            outputs: vec![("FM", "fm_out", &m.actions[..], 6)],
        },
        Func {
            name: "actions_jacobian",
            doc: "The actions and their Jacobian, row-major 6 x 14, columns (U, V, W, p, q, r, U', V', W', dT, de, da, dr, rho).",
            outputs: vec![
                ("FM", "fm_out", &m.actions[..], 6),
                ("J", "j_out", &m.actions_jacobian[..], 6),
            ],
        },
    ];
    let mut bodies: Vec<(&str, String)> = Vec::new();
    let mut temps = 0;
    for f in &funcs {
        let mut body = String::new();
        let t = function(
            &mut body,
            lang,
            layout,
            name,
            &m.graph,
            &m.arguments,
            &MODEL_INPUTS,
            f,
        );
        if f.name == "state_space" {
            temps = t;
        }
        bodies.push((f.name, body));
    }
    let mut body = String::new();
    domain_function(&mut body, lang, name, m);
    bodies.push(("domain", body));
    if let Ok(t) = &m.trim {
        bodies.extend(trim_functions(lang, layout, name, t));
    }
    let mut top = String::new();
    header(&mut top, lang, layout, name, m, p, temps);
    match lang {
        Lang::C => top.push_str("\n#include <math.h>\n"),
        Lang::Rust => {
            top.push_str(RUST_ATTRIBUTES);
            let ms = &m.mass;
            let _ = write!(
                top,
                "\n/// The mass properties traced: `(m, Jx, Jy, Jz, Jxz)` (kg, kg m^2).\n\
                 pub const MASS: [f64; 5] = [{}, {}, {}, {}, {}];\n\
                 /// The gravity traced (m/s^2).\n\
                 pub const G: f64 = {};\n",
                literal(ms.m),
                literal(ms.jx),
                literal(ms.jy),
                literal(ms.jz),
                literal(ms.jxz),
                literal(m.g)
            );
        }
    }
    Ok(Emitted { top, bodies })
}

/// The inner attributes of a generated Rust module (inherited by its
/// submodules when it is split).
const RUST_ATTRIBUTES: &str = "\n#![forbid(unsafe_code)]\n\
     // Generated straight-line code: long functions of temporaries, exact literals.\n\
     #![allow(clippy::approx_constant, clippy::excessive_precision, clippy::too_many_lines)]\n\
     #![allow(clippy::neg_multiply, clippy::nonminimal_bool, clippy::neg_cmp_op_on_partial_ord)]\n\
     #![allow(clippy::too_many_arguments, clippy::unreadable_literal, clippy::eq_op)]\n";

/// A generated file before it is put together: the header (and includes
/// or attributes), and each function's source by name.
struct Emitted<'a> {
    top: String,
    bodies: Vec<(&'a str, String)>,
}

/// The generated source of the traced model `m` in `lang`, its functions
/// prefixed (C) or its module (Rust) named `name` (a C identifier,
/// [`check_name`]), with the matrices in `layout` order. Deterministic: the
/// same model and provenance give the same bytes.
///
/// Errors as [`emit`].
pub fn emit_with(
    m: &TracedModel,
    lang: Lang,
    layout: Layout,
    name: &str,
    p: &Provenance,
) -> Result<String> {
    let e = emit_parts(m, lang, layout, name, p)?;
    let mut out = e.top;
    for (_, b) in &e.bodies {
        out.push_str(b);
    }
    Ok(out)
}

/// The Rust module of [`emit_with`] split into one file per function, for
/// a module directory: `("mod.rs", header and attributes, declaring the
/// submodules and re-exporting their functions)`, then `("residual.rs",
/// ...)` and so on, each file one function. The same functions at the same
/// paths (`NAME::residual`, ...) as the single file.
pub fn emit_rust_split(
    m: &TracedModel,
    layout: Layout,
    name: &str,
    p: &Provenance,
) -> Result<Vec<(String, String)>> {
    let e = emit_parts(m, Lang::Rust, layout, name, p)?;
    let mut top = e.top;
    top.push('\n');
    for (f, _) in &e.bodies {
        let _ = writeln!(top, "#[rustfmt::skip]\nmod {f};\npub use {f}::{f};");
    }
    let mut files = vec![("mod.rs".to_string(), top)];
    for (f, b) in e.bodies {
        let mut src = format!(
            "//! Generated by flightlin {} with `{}`: `{name}::{f}`, one function of the\n\
             //! module `{name}` (its header, in `mod.rs`, describes it). Do not edit: regenerate.\n",
            env!("CARGO_PKG_VERSION"),
            p.command
        );
        src.push_str(&b);
        files.push((format!("{f}.rs"), src));
    }
    Ok(files)
}
