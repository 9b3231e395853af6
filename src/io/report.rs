//! The outputs of `flightlin linearize`: the full 9-state linearization of a
//! stability-derivative aircraft by dual numbers, its decoupled
//! longitudinal and lateral-directional forms (exact, projected (2.101),
//! (2.108)), the chapter's printed forms (2.104), (2.111), where the two
//! differ (with the erratum of [`chapter::ERRATA`] that explains each
//! difference), and the eigenvalues of every state matrix; as JSON (for
//! other programs) or as labelled text (for people).
//!
//! JSON schema (issue item 12), keys exactly:
//!
//! ```text
//! {"aircraft": NAME, "full": SYS, "longitudinal": SYS, "lateral": SYS,
//!  "chapter": {"longitudinal": SYS, "lateral": SYS}}
//! SYS = {"states": [...], "inputs": [...], "M": ROWS, "K": ROWS, "U": ROWS,
//!        "A": ROWS, "B": ROWS, "eigenvalues": [[re, im], ...]}
//! ```
//!
//! `longitudinal`, `lateral` and `chapter` are present exactly when the
//! reference decouples ([`chapter::decouples`]: every longitudinal-lateral
//! coupling entry of the full `M`, `K`, `U` in the chapter's scaling below
//! [`chapter::DECOUPLING_TOLERANCE`]). `full` is dimensional (SI: m/s,
//! rad/s, rad; rows N, N m, rad/s); the decoupled forms are in the chapter's
//! variables and scaling (see [`chapter`]).

use crate::aero::stability_derivatives::{DerivativeAircraft, Reference};
use crate::analysis::chapter::{self, ChapterScaling, CouplingEntry, Form, LAT_ROWS, LON_ROWS};
use crate::analysis::eigen::eigenvalues;
use crate::analysis::linearize::{linearize_aircraft, Linearization};
use crate::error::Result;
use crate::model::equations::{row, N_STATES};
use nalgebra::{DMatrix, SMatrix, SVector};
use serde_json::{json, Value};
use std::fmt::Write as _;

/// Relative size below which `printed - exact` counts as rounding, not a
/// difference: `|printed - exact| <= 1e-10 max(1, |printed|, |exact|)`.
pub const DIFFERENCE_TOLERANCE: f64 = 1e-10;

/// Number of coupling entries listed when a reference does not decouple.
pub const LARGEST_COUPLINGS: usize = 8;

/// A linear model `M x' + K x = U u`, `x' = A x + B u` with the names of its
/// equations (rows of `M`, `K`, `U`), states and inputs, and the eigenvalues
/// of `A`. Sizes are dynamic so that one type serves the full and the
/// decoupled models in outputs.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedSystem {
    /// Equation names, the rows of `M`, `K`, `U` (from [`row::NAMES`]).
    pub rows: Vec<&'static str>,
    /// State names, the columns of `M`, `K`, `A` and the rows of `A`, `B`.
    pub states: Vec<&'static str>,
    /// Input names, the columns of `U` and `B`.
    pub inputs: Vec<&'static str>,
    /// `M = dF/dx'`.
    pub m: DMatrix<f64>,
    /// `K = dF/dx`.
    pub k: DMatrix<f64>,
    /// `U = -dF/du`.
    pub u: DMatrix<f64>,
    /// `A = -M^-1 K`.
    pub a: DMatrix<f64>,
    /// `B = M^-1 U`.
    pub b: DMatrix<f64>,
    /// Eigenvalues of `A` as `(re, im)` (1/s), complex pairs as exact
    /// conjugates ([`eigenvalues`]).
    pub eigenvalues: Vec<(f64, f64)>,
}

fn dyn_of<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> DMatrix<f64> {
    DMatrix::from_fn(R, C, |i, j| m[(i, j)])
}

impl NamedSystem {
    /// From a linearization and the names of its equations.
    pub fn new<const NX: usize, const NU: usize>(
        lin: &Linearization<NX, NU>,
        rows: [&'static str; NX],
    ) -> Self {
        Self {
            rows: rows.to_vec(),
            states: lin.states.to_vec(),
            inputs: lin.inputs.to_vec(),
            m: dyn_of(&lin.m),
            k: dyn_of(&lin.k),
            u: dyn_of(&lin.u),
            a: dyn_of(&lin.a),
            b: dyn_of(&lin.b),
            eigenvalues: eigenvalues(&lin.a),
        }
    }

    /// The `SYS` object of the JSON schema.
    pub fn to_json(&self) -> Value {
        json!({
            "states": self.states,
            "inputs": self.inputs,
            "M": rows_json(&self.m),
            "K": rows_json(&self.k),
            "U": rows_json(&self.u),
            "A": rows_json(&self.a),
            "B": rows_json(&self.b),
            "eigenvalues": self.eigenvalues.iter().map(|(r, i)| json!([r, i])).collect::<Vec<_>>(),
        })
    }
}

/// A matrix as an array of rows (serde_json writes each `f64` in its
/// shortest round-trip form).
fn rows_json(m: &DMatrix<f64>) -> Value {
    Value::Array(
        (0..m.nrows())
            .map(|i| json!((0..m.ncols()).map(|j| m[(i, j)]).collect::<Vec<f64>>()))
            .collect(),
    )
}

/// One entry where the chapter's printed form differs from the exact one.
#[derive(Debug, Clone, PartialEq)]
pub struct Difference {
    /// `"M"`, `"K"` or `"U"`.
    pub matrix: &'static str,
    /// Equation (row) name.
    pub row: &'static str,
    /// State or input (column) name.
    pub col: &'static str,
    /// The printed entry (2.104)/(2.111).
    pub printed: f64,
    /// The exact entry (dual numbers, projected).
    pub exact: f64,
    /// `printed - exact` as [`chapter::longitudinal_errata_difference`] /
    /// [`chapter::lateral_errata_difference`] predict it.
    pub predicted: f64,
    /// Ids of the errata of [`chapter::ERRATA`] whose entry is this one.
    pub errata: Vec<&'static str>,
}

impl Difference {
    /// `printed - exact`.
    pub fn value(&self) -> f64 {
        self.printed - self.exact
    }

    /// True when the observed difference is the one the errata table
    /// predicts (to [`DIFFERENCE_TOLERANCE`]).
    pub fn as_predicted(&self) -> bool {
        close(
            self.value(),
            self.predicted,
            self.printed.abs().max(self.exact.abs()),
        )
    }
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= DIFFERENCE_TOLERANCE * scale.max(a.abs()).max(b.abs()).max(1.0)
}

/// Does the erratum entry text (e.g. `"(2.104b) K_LON[Z][q]"`,
/// `"(2.104a) M_LON column u"`) name entry `(row, col)` of `matrix` in the
/// `form` (`"LON"` or `"LAT"`)?
pub fn erratum_names_entry(entry: &str, matrix: &str, form: &str, row: &str, col: &str) -> bool {
    let spec = entry
        .split_once(") ")
        .map(|(_, s)| s)
        .unwrap_or(entry)
        .trim();
    let cut = spec.find(['[', ' ']).unwrap_or(spec.len());
    let (head, rest) = spec.split_at(cut);
    if head != format!("{matrix}_{form}") {
        return false;
    }
    let rest = rest.trim();
    if let Some(c) = rest.strip_prefix("column ") {
        return c.trim() == col;
    }
    if let Some(r) = rest.strip_prefix("row ") {
        return r.trim() == row;
    }
    let parts: Vec<&str> = rest
        .split(['[', ']'])
        .filter(|s| !s.trim().is_empty())
        .collect();
    matches!(parts.as_slice(), [r, c] if *r == row && *c == col)
}

/// The ids of the errata naming an entry.
pub fn errata_for(matrix: &str, form: &str, row: &str, col: &str) -> Vec<&'static str> {
    chapter::ERRATA
        .iter()
        .filter(|e| erratum_names_entry(e.entry, matrix, form, row, col))
        .map(|e| e.id)
        .collect()
}

/// Every entry where a printed form differs from the exact one by more than
/// rounding ([`DIFFERENCE_TOLERANCE`]), with the predicted difference and the
/// errata that name the entry. `form` is `"LON"` or `"LAT"`.
pub fn differences<const N: usize>(
    printed: &Form<N>,
    exact: &Linearization<N, 2>,
    predicted: &Form<N>,
    rows: [&'static str; N],
    form: &str,
) -> Vec<Difference> {
    let mut out = Vec::new();
    let mut scan = |name: &'static str,
                    p: &dyn Fn(usize, usize) -> f64,
                    e: &dyn Fn(usize, usize) -> f64,
                    d: &dyn Fn(usize, usize) -> f64,
                    cols: &[&'static str]| {
        for (i, r) in rows.iter().enumerate() {
            for (j, c) in cols.iter().enumerate() {
                let (pv, ev) = (p(i, j), e(i, j));
                if !close(pv, ev, 0.0) {
                    out.push(Difference {
                        matrix: name,
                        row: r,
                        col: c,
                        printed: pv,
                        exact: ev,
                        predicted: d(i, j),
                        errata: errata_for(name, form, r, c),
                    });
                }
            }
        }
    };
    scan(
        "M",
        &|i, j| printed.0[(i, j)],
        &|i, j| exact.m[(i, j)],
        &|i, j| predicted.0[(i, j)],
        &exact.states,
    );
    scan(
        "K",
        &|i, j| printed.1[(i, j)],
        &|i, j| exact.k[(i, j)],
        &|i, j| predicted.1[(i, j)],
        &exact.states,
    );
    scan(
        "U",
        &|i, j| printed.2[(i, j)],
        &|i, j| exact.u[(i, j)],
        &|i, j| predicted.2[(i, j)],
        &exact.inputs,
    );
    out
}

/// The decoupled forms of a reference that decouples.
#[derive(Debug, Clone, PartialEq)]
pub struct Decoupled {
    /// Exact longitudinal form (2.101): rows `X Z M kin_q`, states `u alpha
    /// q theta`, inputs `dT de`.
    pub longitudinal: NamedSystem,
    /// Exact lateral-directional form (2.108): rows `Y L N kin_p kin_r`,
    /// states `beta p r phi psi`, inputs `da dr`.
    pub lateral: NamedSystem,
    /// The chapter's printed (2.104a-c).
    pub chapter_longitudinal: NamedSystem,
    /// The chapter's printed (2.111a-c).
    pub chapter_lateral: NamedSystem,
    /// Longitudinal entries where printed and exact differ.
    pub longitudinal_differences: Vec<Difference>,
    /// Lateral entries where printed and exact differ.
    pub lateral_differences: Vec<Difference>,
}

/// Everything `flightlin linearize` prints for one aircraft.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearizeReport {
    /// The aircraft's name.
    pub aircraft: String,
    /// Its reference condition.
    pub reference: Reference,
    /// The full dimensional 9-state model (rows `X Y Z L M N kin_p kin_q
    /// kin_r`, states `U V W p q r phi theta psi`, inputs `dT de da dr`).
    pub full: NamedSystem,
    /// The largest coupling entry in the chapter's scaling
    /// ([`chapter::max_coupling`]).
    pub max_coupling: f64,
    /// The decoupled forms, present exactly when the reference decouples.
    pub decoupled: Option<Decoupled>,
    /// When it does not, the largest coupling entries (at most
    /// [`LARGEST_COUPLINGS`]), largest first; empty otherwise.
    pub largest_couplings: Vec<CouplingEntry>,
    /// How close `M` is to singular
    /// ([`crate::analysis::linearize::mass_condition`]); the text
    /// report warns above [`crate::analysis::linearize::ILL_CONDITIONED`] (the JSON
    /// schema is fixed and does not carry it).
    pub mass_condition: f64,
}

fn lon_row_names() -> [&'static str; 4] {
    LON_ROWS.map(|i| row::NAMES[i])
}

fn lat_row_names() -> [&'static str; 5] {
    LAT_ROWS.map(|i| row::NAMES[i])
}

/// Linearize a stability-derivative aircraft at its reference and build
/// every output: the full model by dual numbers
/// ([`linearize_aircraft`] at `x0` = the reference state, `u0 = 0`), and, if
/// the reference decouples, the projected and the printed forms.
pub fn linearize_report(ac: &DerivativeAircraft) -> Result<LinearizeReport> {
    ac.validate()?;
    let sys = ac.rigid_aircraft();
    let x0: SVector<f64, N_STATES> = ac.reference.x0();
    let lin = linearize_aircraft(&sys, &x0, &SVector::<f64, 4>::zeros())?;
    let sc = ChapterScaling::of(ac);
    let full = NamedSystem::new(&lin, row::NAMES);
    let max_coupling = chapter::max_coupling(&lin, &sc);
    let mass_condition = crate::analysis::linearize::mass_condition(&lin.m, ac.mass.m);
    if chapter::decouples(&lin, &sc) {
        let lon = chapter::project_longitudinal(&lin, &sc)?;
        let lat = chapter::project_lateral(&lin, &sc)?;
        let plon = chapter::printed_longitudinal(ac);
        let plat = chapter::printed_lateral(ac);
        let longitudinal_differences = differences(
            &plon,
            &lon,
            &chapter::longitudinal_errata_difference(ac),
            lon_row_names(),
            "LON",
        );
        let lateral_differences = differences(
            &plat,
            &lat,
            &chapter::lateral_errata_difference(ac),
            lat_row_names(),
            "LAT",
        );
        let clon = chapter::longitudinal_system(plon)?;
        let clat = chapter::lateral_system(plat)?;
        Ok(LinearizeReport {
            aircraft: ac.name.clone(),
            reference: ac.reference,
            full,
            max_coupling,
            decoupled: Some(Decoupled {
                longitudinal: NamedSystem::new(&lon, lon_row_names()),
                lateral: NamedSystem::new(&lat, lat_row_names()),
                chapter_longitudinal: NamedSystem::new(&clon, lon_row_names()),
                chapter_lateral: NamedSystem::new(&clat, lat_row_names()),
                longitudinal_differences,
                lateral_differences,
            }),
            largest_couplings: Vec::new(),
            mass_condition,
        })
    } else {
        let mut entries = chapter::coupling_entries(&lin, &sc);
        entries.retain(|e| e.value.abs() >= chapter::DECOUPLING_TOLERANCE);
        entries.sort_by(|a, b| b.value.abs().total_cmp(&a.value.abs()));
        entries.truncate(LARGEST_COUPLINGS);
        Ok(LinearizeReport {
            aircraft: ac.name.clone(),
            reference: ac.reference,
            full,
            max_coupling,
            decoupled: None,
            largest_couplings: entries,
            mass_condition,
        })
    }
}

impl LinearizeReport {
    /// The JSON document of the schema in the module docs.
    pub fn to_json(&self) -> Value {
        let mut o = serde_json::Map::new();
        o.insert("aircraft".into(), json!(self.aircraft));
        o.insert("full".into(), self.full.to_json());
        if let Some(d) = &self.decoupled {
            o.insert("longitudinal".into(), d.longitudinal.to_json());
            o.insert("lateral".into(), d.lateral.to_json());
            o.insert(
                "chapter".into(),
                json!({
                    "longitudinal": d.chapter_longitudinal.to_json(),
                    "lateral": d.chapter_lateral.to_json(),
                }),
            );
        }
        Value::Object(o)
    }

    /// The JSON document as one line of text (ends with a newline).
    pub fn to_json_string(&self) -> String {
        let mut s = self.to_json().to_string();
        s.push('\n');
        s
    }

    /// The labelled text report, at most 100 columns wide.
    pub fn to_text(&self) -> String {
        let mut o = String::new();
        let _ = writeln!(o, "Aircraft: {}", self.aircraft);
        let _ = writeln!(o, "{}", reference_line(&self.reference));
        if self.mass_condition > crate::analysis::linearize::ILL_CONDITIONED {
            let _ = writeln!(
                o,
                "WARNING: M = dF/dx' is nearly singular: condition number of M relative to its \
                 rigid-body part\ndiag(m I, J, S321) is {} (an aerodynamic v'-derivative, \
                 such as c1 CZ_alphadot against m1,\nall but cancels the mass); A and B have a \
                 correspondingly fast, stiff mode.",
                crate::text::human(self.mass_condition)
            );
        }
        match &self.decoupled {
            Some(d) => {
                let _ = writeln!(
                    o,
                    "The reference decouples: every longitudinal-lateral coupling entry of M, K, U \
                     is\nbelow {} in the chapter's scaling (largest {}).",
                    crate::text::human(chapter::DECOUPLING_TOLERANCE),
                    crate::text::human(self.max_coupling)
                );
                o.push_str(SCALING_NOTE);
                section(
                    &mut o,
                    "Longitudinal, exact (dual numbers, projected, (2.101))",
                );
                system_text(&mut o, &d.longitudinal, true);
                section(&mut o, "Longitudinal, as printed in (2.104a-c)");
                system_text(&mut o, &d.chapter_longitudinal, false);
                differences_text(&mut o, "longitudinal", &d.longitudinal_differences);
                section(
                    &mut o,
                    "Lateral-directional, exact (dual numbers, projected, (2.108))",
                );
                system_text(&mut o, &d.lateral, true);
                section(&mut o, "Lateral-directional, as printed in (2.111a-c)");
                system_text(&mut o, &d.chapter_lateral, false);
                differences_text(&mut o, "lateral-directional", &d.lateral_differences);
            }
            None => {
                let _ = writeln!(
                    o,
                    "The reference does NOT decouple: the largest longitudinal-lateral coupling \
                     entry of\nM, K, U in the chapter's scaling is {} (>= {}), so the \
                     chapter's decoupled\nforms (2.100)-(2.112) do not describe this model; \
                     only the full model is given.",
                    crate::text::human(self.max_coupling),
                    crate::text::human(chapter::DECOUPLING_TOLERANCE)
                );
                let _ = writeln!(o, "Largest coupling entries (scaled):");
                for e in &self.largest_couplings {
                    let _ = writeln!(
                        o,
                        "  {}[{}][{}] = {} (1, scaled)",
                        e.matrix,
                        e.row,
                        e.col,
                        crate::text::human(e.value)
                    );
                }
            }
        }
        section(
            &mut o,
            "Full 9-state model (dimensional: m/s, rad/s, rad; x' = A x + B u)",
        );
        let full = &self.full;
        let rows: Vec<String> = full.states.iter().map(|s| format!("{s}'")).collect();
        let rows: Vec<&str> = rows.iter().map(|s| s.as_str()).collect();
        matrix_text(&mut o, "A", &rows, &full.states, &full.a);
        matrix_text(&mut o, "B", &rows, &full.inputs, &full.b);
        eigen_text(&mut o, &full.eigenvalues);
        o
    }
}

const SCALING_NOTE: &str = "Chapter scaling: u = dU/Vref, alpha = dW/Vref, beta = dV/Vref; \
p, q, r in rad/s; force rows\ndivided by qbar S, pitching row by qbar S c, rolling and yawing rows \
by qbar S b, kinematic\nrows unscaled (qbar = rho Vref^2 / 2). Entries below 1e-13 of a matrix's \
largest are shown as 0.\n";

fn reference_line(r: &Reference) -> String {
    use crate::text::{human, human_angle};
    let mut s = format!(
        "Reference: Vref = {} m/s, alpha = {}, theta = {}, q = {} rad/s, rho = {} kg/m^3, g = {} m/s^2",
        human(r.speed),
        human_angle(r.alpha),
        human_angle(r.theta),
        human(r.q),
        human(r.rho),
        human(r.g)
    );
    for (n, v, u) in [
        ("beta", r.beta, "rad"),
        ("phi", r.phi, "rad"),
        ("psi", r.psi, "rad"),
        ("p", r.p, "rad/s"),
        ("r", r.r, "rad/s"),
    ] {
        if v != 0.0 {
            if u == "rad" {
                let _ = write!(s, ", {n} = {}", human_angle(v));
            } else {
                let _ = write!(s, ", {n} = {} {u}", human(v));
            }
        }
    }
    wrap(&s, 100)
}

/// Break a line at commas so that no piece is longer than `width`.
fn wrap(s: &str, width: usize) -> String {
    let mut out = String::new();
    let mut line = String::new();
    for piece in s.split_inclusive(", ") {
        if !line.is_empty() && line.len() + piece.len() > width {
            out.push_str(line.trim_end());
            out.push_str("\n  ");
            line.clear();
        }
        line.push_str(piece);
    }
    out.push_str(&line);
    out
}

fn section(o: &mut String, title: &str) {
    let _ = writeln!(o, "\n== {title} ==");
}

fn system_text(o: &mut String, s: &NamedSystem, with_ab: bool) {
    let _ = writeln!(
        o,
        "rows (equations) {}; states {}; inputs {}",
        s.rows.join(" "),
        s.states.join(" "),
        s.inputs.join(" ")
    );
    matrix_text(o, "M", &s.rows, &s.states, &s.m);
    matrix_text(o, "K", &s.rows, &s.states, &s.k);
    matrix_text(o, "U", &s.rows, &s.inputs, &s.u);
    if with_ab {
        let rows: Vec<String> = s.states.iter().map(|x| format!("{x}'")).collect();
        let rows: Vec<&str> = rows.iter().map(|x| x.as_str()).collect();
        matrix_text(o, "A", &rows, &s.states, &s.a);
        matrix_text(o, "B", &rows, &s.inputs, &s.b);
    }
    eigen_text(o, &s.eigenvalues);
}

const LABEL: usize = 8;
const CELL: usize = 10;

/// A number of a matrix table, in at most 9 characters (its cell): the rule
/// of the text views ([`crate::text::human_digits`]: fixed-point for
/// magnitudes from 1e-4 to below 1e6, else compact scientific, trailing
/// zeros removed, zero as `0`) with 4 significant digits, or fewer where
/// 4 do not fit (`-0.000123`, `-1.23e-15`).
pub fn short_number(x: f64) -> String {
    let mut s = String::new();
    for d in (1..=4).rev() {
        s = crate::text::human_digits(x, d);
        if s.len() < CELL {
            break;
        }
    }
    s
}

fn matrix_text(o: &mut String, name: &str, rows: &[&str], cols: &[&str], m: &DMatrix<f64>) {
    let big = m.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let _ = write!(o, "{name:<LABEL$}");
    for c in cols {
        let _ = write!(o, "{c:>CELL$}");
    }
    o.push('\n');
    for (i, r) in rows.iter().enumerate() {
        let _ = write!(o, "  {r:<w$}", w = LABEL - 2);
        for j in 0..cols.len() {
            let x = m[(i, j)];
            let x = if x.abs() < 1e-13 * big { 0.0 } else { x };
            let _ = write!(o, "{:>CELL$}", short_number(x));
        }
        o.push('\n');
    }
}

fn eigen_text(o: &mut String, ev: &[(f64, f64)]) {
    use crate::text::human;
    let _ = writeln!(o, "eigenvalues of A (1/s):");
    let radius = ev.iter().map(|(r, i)| r.hypot(*i)).fold(0.0, f64::max);
    for &(re, im) in ev {
        if im < 0.0 {
            continue; // listed with its conjugate
        }
        let (value, note) = if im > 0.0 {
            let wn = re.hypot(im);
            (
                format!("{} +- {}i", human(re), human(im)),
                format!(
                    "omega_n = {} rad/s, zeta = {} (1), period = {} s",
                    human(wn),
                    human(-re / wn),
                    human(2.0 * std::f64::consts::PI / im)
                ),
            )
        } else if re.abs() <= 1e-12 * radius {
            (human(re), "zero to rounding: neutral".to_string())
        } else if re < 0.0 {
            (human(re), format!("time constant = {} s", human(-1.0 / re)))
        } else {
            (
                human(re),
                format!(
                    "unstable, time to double = {} s",
                    human(std::f64::consts::LN_2 / re)
                ),
            )
        };
        let _ = writeln!(o, "  {value:<28} {note}");
    }
}

fn differences_text(o: &mut String, what: &str, d: &[Difference]) {
    section(o, &format!("Printed minus exact, {what}"));
    if d.is_empty() {
        let _ = writeln!(
            o,
            "none: at this reference the printed forms equal the exact ones (to {DIFFERENCE_TOLERANCE:e} relative)."
        );
        return;
    }
    for x in d {
        let ids = if x.errata.is_empty() {
            "no erratum names this entry".to_string()
        } else {
            let mut s = x.errata.join(", ");
            if !x.as_predicted() {
                s.push_str(", differs from the predicted value");
            }
            s
        };
        let _ = writeln!(
            o,
            "  {}[{}][{}]: printed {}, exact {}, difference {} (scaled, 1)  ({ids})",
            x.matrix,
            x.row,
            x.col,
            crate::text::human(x.printed),
            crate::text::human(x.exact),
            crate::text::human(x.value())
        );
    }
    for id in d
        .iter()
        .flat_map(|x| x.errata.iter())
        .fold(Vec::<&str>::new(), |mut v, id| {
            if !v.contains(id) {
                v.push(id);
            }
            v
        })
    {
        if let Some(e) = chapter::ERRATA.iter().find(|e| e.id == id) {
            let _ = writeln!(
                o,
                "  {id} {}: printed {}, exact {}; agree when {}.",
                e.entry, e.printed, e.exact, e.holds_when
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn erratum_entry_parsing() {
        assert!(erratum_names_entry(
            "(2.104b) K_LON[Z][q]",
            "K",
            "LON",
            "Z",
            "q"
        ));
        assert!(!erratum_names_entry(
            "(2.104b) K_LON[Z][q]",
            "K",
            "LAT",
            "Z",
            "q"
        ));
        assert!(!erratum_names_entry(
            "(2.104b) K_LON[Z][q]",
            "M",
            "LON",
            "Z",
            "q"
        ));
        assert!(erratum_names_entry(
            "(2.111b) K_LAT[kin_r][phi]",
            "K",
            "LAT",
            "kin_r",
            "phi"
        ));
        assert!(erratum_names_entry(
            "(2.104a) M_LON column u",
            "M",
            "LON",
            "X",
            "u"
        ));
        assert!(!erratum_names_entry(
            "(2.104a) M_LON column u",
            "M",
            "LON",
            "X",
            "q"
        ));
    }

    #[test]
    fn short_numbers_fit() {
        for (x, s) in [
            (0.0, "0"),
            (-0.045031, "-0.04503"),
            (53.6448, "53.64"),
            (1247.379, "1247"),
            (1.0, "1"),
            (0.0706, "0.0706"),
            (-1.5e-5, "-1.5e-5"),
            (-0.00012345, "-0.000123"),
            (123456.0, "123456"),
        ] {
            assert_eq!(short_number(x), s);
        }
        for x in [-1.23456e-15, 9.9999e4, -123456.0, 1e300] {
            assert!(short_number(x).len() < CELL, "{x}");
        }
    }
}
