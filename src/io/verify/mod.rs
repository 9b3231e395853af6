//! Verifying a hand linearization against the exact one.
//!
//! A hand file (TOML) holds a user's `M`, `K`, `U` (or `A`, `B`) of the
//! chapter's longitudinal form (2.101) or lateral form (2.108), each entry a
//! number or an expression ([`expr`]: numbers, names, `+ - * / ^`,
//! parentheses, `sin cos tan sqrt` and a few other functions) in the named
//! parameters ([`symbols`]): the chapter's groups `m1, c1, b1, Jx1, Jy1,
//! Jz1, Jxz1` (2.105), (2.112), the reference `Vref, U0, W0, q0, theta0, g`,
//! the raw `m, rho, S, b, c, Jx, Jy, Jz, Jxz`, and every derivative name
//! (`CX_u`, `Cm_alphadot`, ...):
//!
//! ```toml
//! form = "longitudinal"          # or "lateral"
//! K = [["-CX_u", "-CX_alpha + m1*q0", "-c1*CX_q + m1*W0/Vref", "m1*g/Vref*cos(theta0)"],
//!      ...]
//! "K[1][2]" = "-c1*CZ_q - m1*U0/Vref"   # single entries override the arrays
//! ```
//!
//! Two independent checks:
//!
//! * [`exact::verify_exact`] decides each entry exactly: the expression is
//!   built into the graph of the symbolic derivation
//!   ([`crate::analysis::symbolic`]), brought into its normal form and
//!   compared there with the derived formula (`A`, `B` with the symbolic
//!   `A = -M^-1 K`, `B = M^-1 U`): equal, or not equal with the exact
//!   formula and the difference.
//! * [`verify`] evaluates the entries at random aircraft and references of
//!   the form (2.92), in classes that switch on one departure from the
//!   chapter's assumptions at a time (`W0 != 0`, `q0 != 0`, `udot`
//!   derivatives, `b != c`), and reports each entry that differs from the
//!   dual-number result with the user's value, the exact value and the
//!   conditions under which they differ. Expressions are evaluated there by
//!   `exmex`, from the same parsed tree.
//!
//! [`exact::verify_exact`] runs both and reports a disagreement between
//! them as an error of flightlin.

pub mod exact;
pub mod expr;

use crate::aero::stability_derivatives::{
    arg, DerivativeAircraft, DerivativeTable, Geometry, Reference, N_ARGUMENTS, N_COEFFICIENTS,
};
use crate::analysis::chapter::{
    project_lateral, project_longitudinal, ChapterScaling, Groups, LAT_INPUTS, LAT_STATES,
    LON_INPUTS, LON_STATES,
};
use crate::analysis::linearize::{linearize_aircraft, Linearization};
use crate::error::{Error, Result};
use crate::model::rigid_body::MassProperties;
use exmex::prelude::*;
use nalgebra::{DMatrix, SVector};

/// Which decoupled form a hand file describes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HandForm {
    /// `(u, alpha, q, theta)`, `(dT, de)`, rows X, Z, M, kin_q (2.101).
    Longitudinal,
    /// `(beta, p, r, phi, psi)`, `(da, dr)`, rows Y, L, N, kin_p, kin_r (2.108).
    Lateral,
}

impl HandForm {
    /// Number of states.
    pub fn n(&self) -> usize {
        match self {
            HandForm::Longitudinal => 4,
            HandForm::Lateral => 5,
        }
    }
    /// State names.
    pub fn states(&self) -> &'static [&'static str] {
        match self {
            HandForm::Longitudinal => &LON_STATES,
            HandForm::Lateral => &LAT_STATES,
        }
    }
    /// Input names.
    pub fn inputs(&self) -> &'static [&'static str] {
        match self {
            HandForm::Longitudinal => &LON_INPUTS,
            HandForm::Lateral => &LAT_INPUTS,
        }
    }
    /// Row (equation) names.
    pub fn rows(&self) -> &'static [&'static str] {
        match self {
            HandForm::Longitudinal => &["X", "Z", "M", "kin_q"],
            HandForm::Lateral => &["Y", "L", "N", "kin_p", "kin_r"],
        }
    }
}

/// One entry of a hand matrix.
#[derive(Debug, Clone)]
pub enum HandEntry {
    /// A number.
    Number(f64),
    /// An expression.
    Expr(Box<HandExpr>),
}

/// An expression entry: its text, its parsed tree ([`expr::Expr`]) and
/// that tree compiled by `exmex` for the random-point check.
#[derive(Debug, Clone)]
pub struct HandExpr {
    /// The text as written.
    pub text: String,
    /// The parsed tree.
    pub tree: expr::Expr,
    flat: FlatEx<f64>,
}

impl HandEntry {
    /// The entry as written (a number in Rust's shortest form).
    pub fn text(&self) -> String {
        match self {
            HandEntry::Number(x) => format!("{x}"),
            HandEntry::Expr(e) => e.text.clone(),
        }
    }
}

/// A hand-derived model read from a file.
#[derive(Debug, Clone)]
pub struct HandModel {
    /// Where it came from (for messages).
    pub source: String,
    /// The form.
    pub form: HandForm,
    /// The matrices given, by name (`M`, `K`, `U`, or `A`, `B`), row-major.
    pub matrices: Vec<(String, Vec<Vec<HandEntry>>)>,
}

/// The names an expression may use.
pub fn symbols() -> Vec<String> {
    let mut v: Vec<String> = [
        "m1", "c1", "b1", "Jx1", "Jy1", "Jz1", "Jxz1", "Vref", "U0", "W0", "q0", "theta0", "g",
        "m", "rho", "S", "b", "c", "Jx", "Jy", "Jz", "Jxz",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    v.extend(DerivativeTable::all_names());
    v
}

/// The valid names, described in groups, for an error message.
pub fn valid_names_text() -> String {
    use crate::aero::stability_derivatives::{ARGUMENT_NAMES, COEFFICIENT_NAMES};
    format!(
        "the groups m1, c1, b1, Jx1, Jy1, Jz1, Jxz1; the reference Vref, U0, W0, q0, theta0, g; \
         the parameters m, rho, S, b, c, Jx, Jy, Jz, Jxz; and the derivatives COEF_ARG with COEF \
         one of {} and ARG one of {} (CX_u, Cm_alphadot, ...)",
        COEFFICIENT_NAMES.join(", "),
        ARGUMENT_NAMES.join(", ")
    )
}

fn symbol_values(ac: &DerivativeAircraft) -> std::collections::HashMap<String, f64> {
    let g = Groups::of(ac);
    let mut h = std::collections::HashMap::new();
    for (k, v) in [
        ("m1", g.m1),
        ("c1", g.c1),
        ("b1", g.b1),
        ("Jx1", g.jx1),
        ("Jy1", g.jy1),
        ("Jz1", g.jz1),
        ("Jxz1", g.jxz1),
        ("Vref", g.vref),
        ("U0", g.u0),
        ("W0", g.w0),
        ("q0", g.q0),
        ("theta0", g.theta0),
        ("g", g.g),
        ("m", ac.mass.m),
        ("rho", ac.reference.rho),
        ("S", ac.geometry.s),
        ("b", ac.geometry.b),
        ("c", ac.geometry.c),
        ("Jx", ac.mass.jx),
        ("Jy", ac.mass.jy),
        ("Jz", ac.mass.jz),
        ("Jxz", ac.mass.jxz),
    ] {
        h.insert(k.to_string(), v);
    }
    for i in 0..N_COEFFICIENTS {
        for j in 0..N_ARGUMENTS {
            h.insert(
                DerivativeTable::name_of(i, j),
                ac.derivatives.values[(i, j)],
            );
        }
    }
    h
}

fn file_err(path: &str, reason: String) -> Error {
    Error::File {
        path: path.to_string(),
        reason,
    }
}

/// `line N: ` for a 1-based line, empty for none.
fn at_line(line: Option<usize>) -> String {
    line.map(|l| format!("line {l}: ")).unwrap_or_default()
}

fn parse_entry(
    path: &str,
    key: &str,
    line: Option<usize>,
    v: &toml::Value,
    known: &[String],
) -> Result<HandEntry> {
    let at = at_line(line);
    match v {
        toml::Value::Float(x) => finite_number(path, &format!("{at}`{key}`"), *x),
        toml::Value::Integer(i) => finite_number(path, &format!("{at}`{key}`"), *i as f64),
        toml::Value::String(s) => {
            let bad = |what: String| file_err(path, format!("{at}`{key}` = \"{s}\": {what}"));
            let tree =
                expr::parse(s).map_err(|e| bad(format!("cannot parse the expression: {e}")))?;
            for name in tree.names() {
                if !known.iter().any(|k| k == name) {
                    let near = crate::text::suggest(name, known.iter().map(String::as_str))
                        .map(|k| format!(" (did you mean `{k}`?)"))
                        .unwrap_or_default();
                    return Err(bad(format!(
                        "unknown symbol `{name}`{near}; valid names: {}",
                        valid_names_text()
                    )));
                }
            }
            let flat = exmex::parse::<f64>(&tree.exmex_text()).map_err(|e| {
                bad(format!(
                    "cannot evaluate the expression (exmex, an error of flightlin): {e}"
                ))
            })?;
            Ok(HandEntry::Expr(Box::new(HandExpr {
                text: s.clone(),
                tree,
                flat,
            })))
        }
        other => Err(file_err(
            path,
            format!(
                "{at}`{key}`: expected a number or an expression string, got {}",
                other.type_str()
            ),
        )),
    }
}

fn finite_number(path: &str, key: &str, x: f64) -> Result<HandEntry> {
    if x.is_finite() {
        Ok(HandEntry::Number(x))
    } else {
        Err(file_err(path, format!("{key}: must be finite, got {x}")))
    }
}

/// Parse a hand file's text (`path` only names it in messages). Every error
/// is an [`Error::File`] naming the key (`K`, `K[1][2]`, `form`) and, where
/// it is written in the file, its line (`line 7: ...`).
pub fn parse_hand(path: &str, text: &str) -> Result<HandModel> {
    let doc: toml::Table = text.parse().map_err(|e: toml::de::Error| {
        let at = e
            .span()
            .map(|s| {
                let before = text.get(..s.start.min(text.len())).unwrap_or(text);
                let line = before.matches('\n').count() + 1;
                let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
                format!(" at line {line}, column {col}")
            })
            .unwrap_or_default();
        file_err(path, format!("malformed TOML{at}: {}", e.message().trim()))
    })?;
    let line_of = |segments: &[&str]| crate::io::aircraft_file::toml_key_line(text, segments);
    let at = |segments: &[&str]| at_line(line_of(segments));
    let form = match doc.get("form") {
        Some(toml::Value::String(f)) if f == "longitudinal" => HandForm::Longitudinal,
        Some(toml::Value::String(f)) if f == "lateral" => HandForm::Lateral,
        Some(toml::Value::String(other)) => {
            return Err(file_err(
                path,
                format!(
                    "{}`form` = \"{other}\": expected \"longitudinal\" or \"lateral\"",
                    at(&["form"])
                ),
            ))
        }
        Some(other) => {
            return Err(file_err(
                path,
                format!(
                    "{}`form`: expected the string \"longitudinal\" or \"lateral\", got {}",
                    at(&["form"]),
                    other.type_str()
                ),
            ))
        }
        None => {
            return Err(file_err(
                path,
                "missing key `form` (\"longitudinal\" or \"lateral\")".into(),
            ))
        }
    };
    let n = form.n();
    let known = symbols();
    let dims = |name: &str| -> Option<(usize, usize)> {
        match name {
            "M" | "K" | "A" => Some((n, n)),
            "U" | "B" => Some((n, 2)),
            _ => None,
        }
    };
    let mut mats: Vec<(String, Vec<Vec<Option<HandEntry>>>)> = Vec::new();
    let slot = |mats: &mut Vec<(String, Vec<Vec<Option<HandEntry>>>)>, name: &str| -> usize {
        if let Some(i) = mats.iter().position(|m| m.0 == name) {
            return i;
        }
        let (r, c) = dims(name).unwrap_or((0, 0));
        mats.push((name.to_string(), vec![vec![None; c]; r]));
        mats.len() - 1
    };
    // arrays first, then single entries override
    for (key, v) in doc.iter() {
        if key == "form" {
            continue;
        }
        if let Some((r, c)) = dims(key) {
            let rows = v.as_array().ok_or_else(|| {
                file_err(
                    path,
                    format!(
                        "{}`{key}`: expected an array of {r} rows of {c} entries, got {}",
                        at(&[key]),
                        v.type_str()
                    ),
                )
            })?;
            if rows.len() != r {
                return Err(file_err(
                    path,
                    format!(
                        "{}`{key}`: wrong size: expected {r} rows for the {form:?} form ({r}x{c}), got {}",
                        at(&[key]),
                        rows.len()
                    ),
                ));
            }
            let s = slot(&mut mats, key);
            for (i, row) in rows.iter().enumerate() {
                let si = i.to_string();
                let row = row.as_array().ok_or_else(|| {
                    file_err(
                        path,
                        format!(
                            "{}`{key}` row {i}: expected an array of {c} entries, got {}",
                            at(&[key, &si]),
                            row.type_str()
                        ),
                    )
                })?;
                if row.len() != c {
                    return Err(file_err(
                        path,
                        format!(
                            "{}`{key}` row {i}: wrong size: expected {c} entries for the {form:?} form ({r}x{c}), got {}",
                            at(&[key, &si]),
                            row.len()
                        ),
                    ));
                }
                for (j, e) in row.iter().enumerate() {
                    let sj = j.to_string();
                    mats[s].1[i][j] = Some(parse_entry(
                        path,
                        &format!("{key}[{i}][{j}]"),
                        line_of(&[key, &si, &sj]),
                        e,
                        &known,
                    )?);
                }
            }
        }
    }
    for (key, v) in doc.iter() {
        if key == "form" || dims(key).is_some() {
            continue;
        }
        // NAME[i][j]
        let parsed = key.split_once('[').and_then(|(name, rest)| {
            let rest = rest.strip_suffix(']')?;
            let (i, j) = rest.split_once("][")?;
            Some((
                name.to_string(),
                i.trim().parse::<usize>().ok()?,
                j.trim().parse::<usize>().ok()?,
            ))
        });
        match parsed {
            Some((name, i, j)) if dims(&name).is_some() => {
                let (r, c) = dims(&name).unwrap_or((0, 0));
                if i >= r || j >= c {
                    return Err(file_err(
                        path,
                        format!(
                            "{}`{key}`: index out of range for a {r}x{c} matrix of the {form:?} form",
                            at(&[key])
                        ),
                    ));
                }
                let s = slot(&mut mats, &name);
                mats[s].1[i][j] = Some(parse_entry(path, key, line_of(&[key]), v, &known)?);
            }
            _ => {
                let near = crate::text::suggest(key, ["form", "M", "K", "U", "A", "B"])
                    .map(|s| format!("; did you mean `{s}`?"))
                    .unwrap_or_default();
                return Err(file_err(
                    path,
                    format!(
                        "{}unknown key `{key}` (expected form, M, K, U, A, B or an entry such as \"K[0][2]\"){near}",
                        at(&[key])
                    ),
                ));
            }
        }
    }
    if mats.is_empty() {
        return Err(file_err(path, "no matrices: give M, K, U or A, B".into()));
    }
    let mut out = Vec::new();
    for (name, rows) in mats {
        let mut full = Vec::new();
        for (i, row) in rows.into_iter().enumerate() {
            let mut r = Vec::new();
            for (j, e) in row.into_iter().enumerate() {
                r.push(e.ok_or_else(|| {
                    file_err(
                        path,
                        format!("missing entry `{name}[{i}][{j}]` (give the whole matrix `{name}` or every entry)"),
                    )
                })?);
            }
            full.push(r);
        }
        out.push((name, full));
    }
    Ok(HandModel {
        source: path.to_string(),
        form,
        matrices: out,
    })
}

/// Read and parse a hand file.
pub fn load_hand(path: &str) -> Result<HandModel> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| file_err(path, format!("cannot read the file: {e}")))?;
    parse_hand(path, &text)
}

fn eval_entry(e: &HandEntry, vals: &std::collections::HashMap<String, f64>) -> Result<f64> {
    match e {
        HandEntry::Number(x) => Ok(*x),
        HandEntry::Expr(e) => {
            let args: Vec<f64> = e
                .flat
                .var_names()
                .iter()
                .map(|n| vals.get(n).copied().unwrap_or(f64::NAN))
                .collect();
            e.flat.eval(&args).map_err(|err| Error::InvalidParameter {
                field: e.text.clone(),
                reason: format!("cannot evaluate: {err}"),
            })
        }
    }
}

fn exact_matrices(form: HandForm, ac: &DerivativeAircraft) -> Result<Vec<(String, DMatrix<f64>)>> {
    let sys = ac.rigid_aircraft();
    let lin = linearize_aircraft(&sys, &ac.reference.x0(), &SVector::zeros())?;
    let s = ChapterScaling::of(ac);
    fn mats<const N: usize>(l: &Linearization<N, 2>) -> Vec<(String, DMatrix<f64>)> {
        let d = |m: &dyn Fn(usize, usize) -> f64, r: usize, c: usize| DMatrix::from_fn(r, c, m);
        vec![
            ("M".into(), d(&|i, j| l.m[(i, j)], N, N)),
            ("K".into(), d(&|i, j| l.k[(i, j)], N, N)),
            ("U".into(), d(&|i, j| l.u[(i, j)], N, 2)),
            ("A".into(), d(&|i, j| l.a[(i, j)], N, N)),
            ("B".into(), d(&|i, j| l.b[(i, j)], N, 2)),
        ]
    }
    Ok(match form {
        HandForm::Longitudinal => mats(&project_longitudinal(&lin, &s)?),
        HandForm::Lateral => mats(&project_lateral(&lin, &s)?),
    })
}

/// A small deterministic random generator (SplitMix64), so that a
/// verification is reproducible.
#[derive(Debug, Clone)]
pub struct SplitMix(u64);

impl SplitMix {
    /// Seeded generator.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }
    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * ((z >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// A departure from the chapter's assumptions, switched on one at a time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Condition {
    /// `W0 = 0`, `q0 = 0`, chessboard derivatives with zero `udot` column.
    ChapterAssumptions,
    /// Body axes not stability axes: `W0 != 0`.
    W0NonZero,
    /// A pull-up or push-over: `q0 != 0`.
    Q0NonZero,
    /// Non-zero `CX_udot, CZ_udot, Cm_udot`.
    UdotDerivatives,
}

impl Condition {
    /// How the condition reads in a report.
    pub fn describe(&self) -> &'static str {
        match self {
            Condition::ChapterAssumptions => {
                "even under the chapter's assumptions (W0 = 0, q0 = 0, chessboard)"
            }
            Condition::W0NonZero => "when W0 != 0",
            Condition::Q0NonZero => "when q0 != 0",
            Condition::UdotDerivatives => "when the udot derivatives are non-zero",
        }
    }
}

/// A random aircraft and (2.92) reference for a condition; `b_equals_c`
/// forces the span equal to the chord (a check for normalization slips).
pub fn random_aircraft(
    rng: &mut SplitMix,
    cond: Condition,
    b_equals_c: bool,
) -> DerivativeAircraft {
    let m = rng.uniform(500.0, 100_000.0);
    let (jx, jy, jz) = (
        m * rng.uniform(0.5, 3.0),
        m * rng.uniform(1.5, 5.0),
        m * rng.uniform(3.5, 6.0),
    );
    let jxz = rng.uniform(-0.1, 0.1) * jx.min(jz);
    let mass = MassProperties::new(m, jx, jy, jz.max(jx + 1.0), jxz)
        .or_else(|_| MassProperties::new(m, jx, jy, jx + jy, 0.0))
        .unwrap_or(MassProperties {
            m,
            jx: 1.0,
            jy: 1.0,
            jz: 1.5,
            jxz: 0.0,
        });
    let b = rng.uniform(5.0, 40.0);
    let c = if b_equals_c { b } else { rng.uniform(0.5, 6.0) };
    let geometry = Geometry {
        s: rng.uniform(5.0, 300.0),
        b,
        c,
    };
    let alpha = if cond == Condition::W0NonZero {
        rng.uniform(0.05, 0.3)
            * if rng.uniform(0.0, 1.0) < 0.5 {
                -1.0
            } else {
                1.0
            }
    } else {
        0.0
    };
    let q = if cond == Condition::Q0NonZero {
        rng.uniform(0.05, 0.4)
            * if rng.uniform(0.0, 1.0) < 0.5 {
                -1.0
            } else {
                1.0
            }
    } else {
        0.0
    };
    let reference = Reference::symmetric(
        rng.uniform(30.0, 250.0),
        alpha,
        rng.uniform(-0.5, 0.5),
        q,
        rng.uniform(0.3, 1.25),
        9.80665,
    );
    let mut t = DerivativeTable::default();
    for i in 0..N_COEFFICIENTS {
        for j in 0..N_ARGUMENTS {
            let udot_ok = j != arg::UDOT || cond == Condition::UdotDerivatives;
            if DerivativeTable::chessboard_allows(i, j) && udot_ok {
                t.values[(i, j)] = rng.uniform(-3.0, 3.0);
            }
        }
    }
    DerivativeAircraft {
        name: "random".into(),
        mass,
        geometry,
        reference,
        derivatives: t,
    }
}

/// One entry of a hand model that differs from the exact result.
#[derive(Debug, Clone, PartialEq)]
pub struct Mismatch {
    /// `M`, `K`, `U`, `A` or `B`.
    pub matrix: String,
    /// Row index.
    pub row: usize,
    /// Column index.
    pub col: usize,
    /// Row (equation) name.
    pub row_name: &'static str,
    /// Column (state or input) name.
    pub col_name: &'static str,
    /// The user's entry as written.
    pub text: String,
    /// The user's value at the first failing sample.
    pub user_value: f64,
    /// The exact value there.
    pub exact_value: f64,
    /// The conditions under which the entry differs (e.g. "when q0 != 0"),
    /// with " and b != c" where setting `b = c` makes it agree.
    pub conditions: Vec<String>,
}

/// One entry of a hand model at one random point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Point {
    /// Index into [`HandModel::matrices`].
    pub matrix: usize,
    /// Row index.
    pub row: usize,
    /// Column index.
    pub col: usize,
    /// The user's value.
    pub user: f64,
    /// The dual-number value.
    pub exact: f64,
    /// The scale of the comparison (the row's largest exact value).
    pub scale: f64,
    /// True where the random-point check finds them different.
    pub differs: bool,
}

/// One random point of [`verify`]: the symbols' values there and every
/// entry's values.
pub(crate) struct Sample<'a> {
    /// The symbols' values (base symbols and groups).
    pub values: &'a std::collections::HashMap<String, f64>,
    /// Every entry of the hand model there.
    pub points: &'a [Point],
}

/// The tolerance of the random-point check, relative to the row's scale.
const RANDOM_TOLERANCE: f64 = 1e-9;

/// Compare a hand model with the exact linearization over `samples` random
/// aircraft per condition (deterministic for a given `seed`). Returns every
/// mismatching entry with the conditions under which it differs; empty means
/// the hand model is exact wherever tested. This is the random-point check
/// alone; [`exact::verify_exact`] decides the entries exactly as well.
pub fn verify(hand: &HandModel, samples: usize, seed: u64) -> Result<Vec<Mismatch>> {
    verify_with(hand, samples, seed, &mut |_| Ok(()))
}

/// [`verify`], calling `on_sample` at every random point.
pub(crate) fn verify_with(
    hand: &HandModel,
    samples: usize,
    seed: u64,
    on_sample: &mut dyn FnMut(&Sample) -> Result<()>,
) -> Result<Vec<Mismatch>> {
    let conds = [
        Condition::ChapterAssumptions,
        Condition::W0NonZero,
        Condition::Q0NonZero,
        Condition::UdotDerivatives,
    ];
    let mut out: Vec<Mismatch> = Vec::new();
    let differs = |user: f64, exact: f64, scale: f64| {
        !user.is_finite()
            || (user - exact).abs() > RANDOM_TOLERANCE * scale.max(exact.abs()).max(1e-300)
    };
    for cond in conds {
        for b_eq_c in [false, true] {
            let mut rng = SplitMix::new(seed ^ ((cond as u64) << 8) ^ u64::from(b_eq_c));
            let mut seen: Vec<(String, usize, usize)> = Vec::new();
            for _ in 0..samples.max(1) {
                let ac = random_aircraft(&mut rng, cond, b_eq_c);
                let vals = symbol_values(&ac);
                let exact = exact_matrices(hand.form, &ac)?;
                let mut points = Vec::new();
                for (w, (name, rows)) in hand.matrices.iter().enumerate() {
                    let ex = &exact.iter().find(|e| &e.0 == name).expect("known matrix").1;
                    for (i, row) in rows.iter().enumerate() {
                        let scale = (0..ex.ncols())
                            .map(|j| ex[(i, j)].abs())
                            .fold(0.0, f64::max);
                        for (j, e) in row.iter().enumerate() {
                            let user = eval_entry(e, &vals)?;
                            let d = differs(user, ex[(i, j)], scale);
                            points.push(Point {
                                matrix: w,
                                row: i,
                                col: j,
                                user,
                                exact: ex[(i, j)],
                                scale,
                                differs: d,
                            });
                            if d && !seen.contains(&(name.clone(), i, j)) {
                                seen.push((name.clone(), i, j));
                                record(
                                    &mut out,
                                    hand.form,
                                    name,
                                    i,
                                    j,
                                    e.text(),
                                    user,
                                    ex[(i, j)],
                                    cond,
                                    b_eq_c,
                                );
                            }
                        }
                    }
                }
                on_sample(&Sample {
                    values: &vals,
                    points: &points,
                })?;
            }
        }
    }
    // entries that differ with b != c but agree with b = c
    for m in out.iter_mut() {
        m.conditions.sort();
        m.conditions.dedup();
    }
    Ok(out)
}

#[allow(clippy::too_many_arguments)]
fn record(
    out: &mut Vec<Mismatch>,
    form: HandForm,
    name: &str,
    i: usize,
    j: usize,
    text: String,
    user: f64,
    exact: f64,
    cond: Condition,
    b_eq_c: bool,
) {
    let col_name = if name == "U" || name == "B" {
        form.inputs()[j]
    } else {
        form.states()[j]
    };
    let idx = out
        .iter()
        .position(|m| m.matrix == name && m.row == i && m.col == j);
    let idx = match idx {
        Some(k) => k,
        None => {
            out.push(Mismatch {
                matrix: name.to_string(),
                row: i,
                col: j,
                row_name: form.rows()[i],
                col_name,
                text,
                user_value: user,
                exact_value: exact,
                conditions: Vec::new(),
            });
            out.len() - 1
        }
    };
    // a mismatch seen with b != c only is tagged; with b = c as well, plain
    let tag = cond.describe().to_string();
    let m = &mut out[idx];
    if b_eq_c {
        m.conditions.retain(|c| c != &format!("{tag} and b != c"));
        m.conditions.push(tag);
    } else if !m.conditions.contains(&tag) {
        m.conditions.push(format!("{tag} and b != c"));
    }
}
