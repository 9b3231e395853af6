//! The exact decision of `verify`, and its cross-check with the random
//! points.
//!
//! **Deciding.** Each hand entry is built into the graph of the symbolic
//! derivation of its form ([`crate::analysis::symbolic::derive`]), so that
//! `sin(theta0)` or `Vref` is the same node as in the derived formulas;
//! derivatives off the chessboard (2.88) are set to zero (they are zero in
//! the chapter's model); the entry is converted into the normal form
//! ([`crate::analysis::symbolic::normal`]: rational functions with exact
//! rational coefficients in the atoms) and rewritten into the chapter's
//! groups ([`Formulas::in_groups`]), and compared with the derived entry
//! (`M`, `K`, `U`), or with the symbolic `A = -M^-1 K`, `B = M^-1 U`
//! ([`Formulas::state_space`]), by cross-multiplying and reducing modulo
//! the side relations (`sin^2 + cos^2 = 1`, `Vref^2 = U0^2 + W0^2`,
//! `sqrt(p)^2 = p`). Before comparing, `tan(x)` is written `sin(x)/cos(x)`
//! and a square root is taken where it is known: `sqrt(p) = r` when `r^2 =
//! p` modulo the relations and `r` is a monomial in quantities that are
//! positive by definition (`Vref`, `m`, `rho`, `S`, `b`, `c`, `g`, the
//! inertias and the groups other than `Jxz1`), so `sqrt(U0^2 + W0^2)` is
//! `Vref` (the relations alone only give `(sqrt(U0^2 + W0^2) - Vref)
//! (sqrt(U0^2 + W0^2) + Vref) = 0`; the sign is what decides it).
//!
//! * A zero difference proves the entry **equal** (the relations hold
//!   everywhere).
//! * A non-zero difference proves it **not equal** when every atom is a
//!   symbol or the sine or cosine of a symbol: those atoms are
//!   algebraically independent apart from the relations used, so a
//!   difference that does not reduce to zero is not zero as a function.
//! * Otherwise (a square root that is not known, `sin(2*theta0)`, ...) the
//!   normal form cannot decide: the entry is **undecided** exactly and the
//!   random points decide.
//! * An entry outside the normal form (a function such as `exp`, `ln`,
//!   `abs`, a power with a non-integer exponent) is checked at the random
//!   points only, with a note.
//!
//! **Cross-check.** The random-point check ([`super::verify`]) runs on
//! every entry as well, independently (the dual-number linearization, the
//! expression evaluated by `exmex`). At every random point the difference
//! of the exact decision is evaluated too. An entry decided equal that
//! differs at a random point, or one decided not equal whose difference is
//! clearly non-zero at a point where the random-point check finds no
//! difference (or the other way round), is an error of flightlin
//! ([`Error::InvalidParameter`] naming the entry, with both results), never
//! resolved silently. An entry decided not equal whose difference vanishes
//! at every random point (`W0*q0`: the points switch on one departure from
//! (2.92) at a time) is reported as not equal, with a note.

use super::expr::decimal;
use super::{verify_with, HandEntry, HandForm, HandModel, Mismatch, Point, Sample};
use crate::aero::stability_derivatives::{DerivativeTable, N_ARGUMENTS, N_COEFFICIENTS};
use crate::analysis::symbolic::errata::printed_formulas;
use crate::analysis::symbolic::normal::{Atom, AtomKind, Poly, RatFn, Relations};
use crate::analysis::symbolic::print::{Formulas, Style};
use crate::analysis::symbolic::state_space::{divide_exact, StateSpace};
use crate::analysis::symbolic::{derive, Form};
use crate::error::{Error, Result};
use crate::model::symbolic::{Func, Node, NodeId};
use num_rational::BigRational;
use num_traits::{Signed, ToPrimitive};
use std::collections::{BTreeSet, HashMap};
use std::fmt::Write as _;

/// Quantities positive by definition: a square root of the square of a
/// monomial in them is that monomial.
const POSITIVE: [&str; 16] = [
    "Vref", "m", "S", "b", "c", "rho", "g", "Jx", "Jy", "Jz", "m1", "c1", "b1", "Jx1", "Jy1", "Jz1",
];

/// Where the random-point check and the exact difference must agree: a
/// point where the random-point check finds a difference and the exact
/// difference evaluates below this (relative to the row's scale), or where
/// it finds none and the exact difference evaluates above
/// [`SEPARATES`], is a disagreement.
const VANISHES: f64 = 1e-12;

/// See [`VANISHES`].
const SEPARATES: f64 = 1e-6;

/// The exact decision on one entry.
#[derive(Debug, Clone, PartialEq)]
pub enum Decision {
    /// Equal to the exact formula in the normal form.
    Equal,
    /// Not equal, decided in the normal form.
    NotEqual,
    /// The difference is not zero in the normal form, but it holds atoms
    /// the normal form does not relate (the reason says which): not
    /// decided exactly; the random points decide.
    Undecided(String),
    /// Outside the normal form (the reason says why): checked at the random
    /// points only.
    RandomOnly(String),
}

/// One entry of a hand model, decided exactly and checked at the random
/// points.
#[derive(Debug, Clone)]
pub struct EntryCheck {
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
    /// The entry as written.
    pub text: String,
    /// The exact decision.
    pub decision: Decision,
    /// The entry in the normal form, printed in the chapter's groups
    /// (`None` outside the normal form).
    pub yours: Option<String>,
    /// The exact formula, printed.
    pub exact: String,
    /// `yours - exact`, simplified, common factors taken out (for
    /// [`Decision::NotEqual`] and [`Decision::Undecided`]).
    pub difference: Option<String>,
    /// The random-point result: `Some` when some random point differs.
    pub random: Option<Mismatch>,
    /// True when the entry is, exactly, the chapter's printed formula of
    /// (2.104), (2.111) (its errata are then named in the report).
    pub chapter_printed: bool,
    /// A note on the outcome (an undecided entry, one outside the normal
    /// form, a difference no random point sees, a formula not finite at
    /// some random points).
    pub note: Option<String>,
}

impl EntryCheck {
    /// The entry's name as the symbolic output writes it: `K_LON[Z][q]`.
    pub fn name(&self, form: HandForm) -> String {
        let f = match form {
            HandForm::Longitudinal => "LON",
            HandForm::Lateral => "LAT",
        };
        format!("{}_{f}[{}][{}]", self.matrix, self.row_name, self.col_name)
    }

    /// True when the entry differs from the exact one: decided not equal,
    /// or (not decided exactly) found different at a random point, or
    /// equal as a formula but not finite at some random point.
    pub fn differs(&self) -> bool {
        self.decision == Decision::NotEqual || self.random.is_some()
    }

    /// True when decided exactly (equal or not equal).
    pub fn decided(&self) -> bool {
        matches!(self.decision, Decision::Equal | Decision::NotEqual)
    }
}

/// Both checks of a hand model, entry by entry.
#[derive(Debug, Clone)]
pub struct ExactReport {
    /// Where the hand model came from.
    pub source: String,
    /// Its form.
    pub form: HandForm,
    /// Every entry, matrix by matrix, row by row.
    pub entries: Vec<EntryCheck>,
    /// The random points per entry.
    pub points: usize,
}

impl ExactReport {
    /// The entries that differ ([`EntryCheck::differs`]).
    pub fn differing(&self) -> Vec<&EntryCheck> {
        self.entries.iter().filter(|e| e.differs()).collect()
    }

    /// The report as text: a header line, each differing entry with the
    /// exact formula, the difference and the random-point result, then
    /// notes on the entries that agree but were not decided exactly.
    pub fn text(&self) -> String {
        let mut s = String::new();
        let bad = self.differing();
        let decided = self.entries.iter().filter(|e| e.decided()).count();
        let _ = writeln!(
            s,
            "{} ({:?} form): {} {} from the exact linearization ({decided} of {} entries decided exactly; every entry also checked at {} random points)",
            self.source,
            self.form,
            bad.len(),
            if bad.len() == 1 {
                "entry differs"
            } else {
                "entries differ"
            },
            self.entries.len(),
            self.points
        );
        for e in &bad {
            // the errata of the entry, where the user wrote the printed formula
            let erratum = if !e.chapter_printed {
                Vec::new()
            } else {
                crate::io::report::errata_for(
                    &e.matrix,
                    match self.form {
                        HandForm::Longitudinal => "LON",
                        HandForm::Lateral => "LAT",
                    },
                    e.row_name,
                    e.col_name,
                )
            };
            let how = match &e.decision {
                Decision::NotEqual => "not equal, decided exactly".to_string(),
                Decision::Equal => "equal as formulas, but not finite at some random points".into(),
                Decision::Undecided(_) => "differs at random points (not decided exactly)".into(),
                Decision::RandomOnly(_) => {
                    "differs at random points (outside the exact normal form)".into()
                }
            };
            let _ = writeln!(
                s,
                "  {} = {}[{}][{}] ({} row, {} column) = \"{}\": {how}{}",
                e.name(self.form),
                e.matrix,
                e.row,
                e.col,
                e.row_name,
                e.col_name,
                e.text,
                if erratum.is_empty() {
                    String::new()
                } else {
                    format!("  [{}]", erratum.join(", "))
                }
            );
            // the entry in the normal form, where it reads differently
            if let Some(y) = e.yours.as_ref().filter(|y| !same_text(y, &e.text)) {
                let _ = writeln!(s, "    yours:         {y}");
            }
            let _ = writeln!(s, "    exact:         {}", e.exact);
            if let Some(d) = &e.difference {
                let _ = writeln!(s, "    yours - exact: {d}");
            }
            match &e.random {
                Some(m) => {
                    let _ = writeln!(
                        s,
                        "    random points: differ {} ; e.g. yours {:.10e}, exact {:.10e}",
                        m.conditions.join("; "),
                        m.user_value,
                        m.exact_value
                    );
                }
                None => {
                    let _ = writeln!(s, "    random points: no difference found");
                }
            }
            if let Some(n) = &e.note {
                let _ = writeln!(s, "    note: {n}");
            }
        }
        for e in self.entries.iter().filter(|e| !e.differs()) {
            if let Some(n) = &e.note {
                let _ = writeln!(
                    s,
                    "  note: {} = {}[{}][{}] = \"{}\": equal at every random point; {n}",
                    e.name(self.form),
                    e.matrix,
                    e.row,
                    e.col,
                    e.text
                );
            }
        }
        s
    }
}

/// True when `a` and `b` are the same text up to white space.
fn same_text(a: &str, b: &str) -> bool {
    a.split_whitespace().eq(b.split_whitespace()) || a.replace(' ', "") == b.replace(' ', "")
}

/// A hand entry converted: its normal form, or why it has none.
enum Converted {
    Formula(RatFn),
    Outside(String),
}

/// Decide every entry of `hand` exactly, and check every entry at
/// `samples` random aircraft per condition class as [`super::verify`] does
/// (the same points for the same `seed`). An error of flightlin where the
/// two checks disagree (module docs).
pub fn verify_exact(hand: &HandModel, samples: usize, seed: u64) -> Result<ExactReport> {
    let form = match hand.form {
        HandForm::Longitudinal => Form::Longitudinal,
        HandForm::Lateral => Form::Lateral,
    };
    let mut f = Formulas::of(&derive(form));
    let (nodes, outside) = build_nodes(&mut f, hand);
    let zero = off_chessboard_zero(&f);
    let mut memo = HashMap::new();
    let mut users: Vec<Converted> = Vec::new();
    for (node, why) in nodes.into_iter().zip(outside) {
        users.push(match (node, why) {
            (Some(n), _) => {
                let n = f.graph.substitute(n, &zero, &mut memo);
                match f.atoms.of(&f.graph, n) {
                    Some(r) => Converted::Formula(f.in_groups(&r)),
                    None => Converted::Outside(
                        "it divides by an expression that is zero identically".into(),
                    ),
                }
            }
            (None, why) => Converted::Outside(why.unwrap_or_default()),
        });
    }
    // the exact entries, and their printed text
    let needs_ab = hand.matrices.iter().any(|(n, _)| n == "A" || n == "B");
    let ss: Option<StateSpace> = if needs_ab { f.state_space() } else { None };
    if needs_ab && ss.is_none() {
        return Err(internal(
            &hand.source,
            "A, B",
            "the symbolic A, B do not exist (M singular identically)".into(),
        ));
    }
    let mut exacts: Vec<(RatFn, String)> = Vec::new();
    for (name, rows) in &hand.matrices {
        for (i, row) in rows.iter().enumerate() {
            for j in 0..row.len() {
                exacts.push(match (name.as_str(), &ss) {
                    ("A", Some(s)) => (
                        s.a[i][j].to_ratfn(),
                        f.quotient_text(&s.a[i][j], Style::Plain),
                    ),
                    ("B", Some(s)) => (
                        s.b[i][j].to_ratfn(),
                        f.quotient_text(&s.b[i][j], Style::Plain),
                    ),
                    (m, _) => {
                        let w = ["M", "K", "U"].iter().position(|x| *x == m).unwrap_or(0);
                        let r = f.mats[w][i][j].clone();
                        let t = f.text(&r, Style::Plain);
                        (r, t)
                    }
                });
            }
        }
    }
    // the chapter's printed formulas, to name the errata a user reproduces
    let printed = printed_formulas(&mut f);
    // canonical forms (tan, known square roots), then the relations of
    // every atom met
    let rel0 = f.relations();
    let users: Vec<Converted> = users
        .into_iter()
        .map(|c| match c {
            Converted::Formula(r) => Converted::Formula(canonical(&mut f, &r, &rel0)),
            o => o,
        })
        .collect();
    let exact_nf: Vec<RatFn> = exacts
        .iter()
        .map(|(r, _)| canonical(&mut f, r, &rel0))
        .collect();
    let rel = f.relations();
    // decide
    let mut entries = Vec::new();
    let mut diffs: Vec<Option<RatFn>> = Vec::new();
    let mut k = 0;
    for (name, rows) in &hand.matrices {
        for (i, row) in rows.iter().enumerate() {
            for (j, e) in row.iter().enumerate() {
                let ex = &exact_nf[k];
                let (decision, yours, difference, diff) = match &users[k] {
                    Converted::Outside(why) => {
                        (Decision::RandomOnly(why.clone()), None, None, None)
                    }
                    Converted::Formula(u) => {
                        let yours = Some(f.text(u, Style::Plain));
                        if rel.equal(u, ex) {
                            (Decision::Equal, yours, None, None)
                        } else {
                            let d = u.sub(ex);
                            let shown = RatFn {
                                num: rel.reduce(&d.num),
                                den: d.den.clone(),
                            }
                            .tidy();
                            let text = Some(f.factored_text(&shown, Style::Plain));
                            let odd = unrelated_atoms(&f, u, ex);
                            if odd.is_empty() {
                                (Decision::NotEqual, yours, text, Some(d))
                            } else {
                                (
                                    Decision::Undecided(undecided_reason(&odd)),
                                    yours,
                                    text,
                                    None,
                                )
                            }
                        }
                    }
                };
                let col_name = if name == "U" || name == "B" {
                    hand.form.inputs()[j]
                } else {
                    hand.form.states()[j]
                };
                let w = ["M", "K", "U"].iter().position(|x| x == name);
                let chapter_printed = match (&users[k], w) {
                    (Converted::Formula(u), Some(w)) => rel.equal(u, &printed[w][i][j]),
                    _ => false,
                };
                let note = match &decision {
                    Decision::Undecided(r) => Some(format!("not decided exactly: {r}")),
                    Decision::RandomOnly(r) => Some(format!(
                        "outside the exact normal form ({r}): checked at random points only"
                    )),
                    _ => None,
                };
                entries.push(EntryCheck {
                    matrix: name.clone(),
                    row: i,
                    col: j,
                    row_name: hand.form.rows()[i],
                    col_name,
                    text: e.text(),
                    decision,
                    yours,
                    exact: exacts[k].1.clone(),
                    difference,
                    random: None,
                    chapter_printed,
                    note,
                });
                diffs.push(diff);
                k += 1;
            }
        }
    }
    // the random points, with the exact difference evaluated at each
    let needed: BTreeSet<Atom> = diffs
        .iter()
        .flatten()
        .flat_map(|d| d.num.atoms().into_iter().chain(d.den.atoms()))
        .collect();
    let n_atoms = f.atoms.list.len();
    let mut undefined = vec![false; entries.len()];
    let mut points = 0;
    let mismatches = {
        let f = &f;
        let entries = &entries;
        let mut check = |sample: &Sample| -> Result<()> {
            points += 1;
            let value = |n: &str| sample.values.get(n).copied();
            let mut vals = vec![f64::NAN; n_atoms];
            for a in &needed {
                vals[*a as usize] = f.atom_value(*a, &value);
            }
            for (k, p) in sample.points.iter().enumerate() {
                let e = &entries[k];
                if !p.user.is_finite() {
                    undefined[k] = true;
                    continue;
                }
                let ev = match (&e.decision, &diffs[k]) {
                    (Decision::NotEqual, Some(d)) => Some(value_of(d, &vals)),
                    _ => None,
                };
                if disagrees(&e.decision, p, ev) {
                    return Err(disagreement(&hand.source, e, hand.form, p, ev));
                }
            }
            Ok(())
        };
        verify_with(hand, samples, seed, &mut check)?
    };
    for m in mismatches {
        if let Some(e) = entries
            .iter_mut()
            .find(|e| e.matrix == m.matrix && e.row == m.row && e.col == m.col)
        {
            e.random = Some(m);
        }
    }
    for (e, undef) in entries.iter_mut().zip(undefined) {
        match e.decision {
            Decision::NotEqual if e.random.is_none() => {
                e.note = Some(
                    "the random points do not separate them: the difference vanishes at every one (they switch on one departure from (2.92) at a time)"
                        .into(),
                );
            }
            Decision::Equal if undef => {
                e.note = Some(
                    "its written form is not finite at some random points (a division by zero there), where the exact formula is"
                        .into(),
                );
            }
            _ => {}
        }
    }
    Ok(ExactReport {
        source: hand.source.clone(),
        form: hand.form,
        entries,
        points,
    })
}

/// Every entry built into the graph of `f`: the node, or why it is
/// outside the normal form.
fn build_nodes(f: &mut Formulas, hand: &HandModel) -> (Vec<Option<NodeId>>, Vec<Option<String>>) {
    let mut nodes = Vec::new();
    let mut why = Vec::new();
    for (_, rows) in &hand.matrices {
        for row in rows {
            for e in row {
                let r = match e {
                    HandEntry::Number(x) => match decimal(*x) {
                        Some(q) => Ok(f.graph.constant(q)),
                        None => Err("a number that is not finite".to_string()),
                    },
                    HandEntry::Expr(h) => h.tree.to_graph(&mut f.graph).map_err(|o| o.0),
                };
                match r {
                    Ok(n) => {
                        nodes.push(Some(n));
                        why.push(None);
                    }
                    Err(w) => {
                        nodes.push(None);
                        why.push(Some(w));
                    }
                }
            }
        }
    }
    (nodes, why)
}

/// The symbols of the derivatives off the chessboard (2.88) met in `f`'s
/// graph, each mapped to zero.
fn off_chessboard_zero(f: &Formulas) -> HashMap<u32, NodeId> {
    let mut map = HashMap::new();
    for i in 0..N_COEFFICIENTS {
        for j in 0..N_ARGUMENTS {
            if DerivativeTable::chessboard_allows(i, j) {
                continue;
            }
            if let Some(id) = f.graph.find_symbol(&DerivativeTable::name_of(i, j)) {
                if let Node::Symbol(k) = f.graph.node(id) {
                    map.insert(*k, crate::model::symbolic::graph::ZERO);
                }
            }
        }
    }
    map
}

/// `r` with `tan(x)` written `sin(x)/cos(x)` and the square roots that are
/// known (module docs) taken.
fn canonical(f: &mut Formulas, r: &RatFn, rel: &Relations) -> RatFn {
    let mut out = r.clone();
    for _ in 0..8 {
        let mut changed = false;
        let atoms: BTreeSet<Atom> = out.num.atoms().into_iter().chain(out.den.atoms()).collect();
        for a in atoms {
            let AtomKind::Node(id) = f.atoms.list[a as usize].clone() else {
                continue;
            };
            let replacement = match f.graph.node(id).clone() {
                Node::Func(Func::Tan, x) => {
                    let (s, c) = (f.graph.sin(x), f.graph.cos(x));
                    match (f.atoms.of(&f.graph, s), f.atoms.of(&f.graph, c)) {
                        (Some(s), Some(c)) => s.div(&c),
                        _ => None,
                    }
                }
                Node::Sqrt(x) => known_root(f, x, rel),
                _ => None,
            };
            if let Some(v) = replacement {
                if let Some(n) = out.substitute(a, &v) {
                    out = n;
                    changed = true;
                }
            }
        }
        if !changed {
            break;
        }
    }
    out
}

/// `sqrt(x)` as a monomial `r` in positive quantities (times `Vref`) with
/// `r^2 = x` modulo the relations, where there is one.
fn known_root(f: &mut Formulas, x: NodeId, rel: &Relations) -> Option<RatFn> {
    let p = f.atoms.of(&f.graph, x)?;
    let p = f.in_groups(&p);
    let (num, den) = (rel.reduce(&p.num), rel.reduce(&p.den));
    let vref = f.atoms.find("Vref")?;
    let vsq = rel.reduce(&Poly::atom(vref).pow(2));
    let v = RatFn::poly(Poly::atom(vref));
    // p = Vref^(2 (kn - kd)) n / d with n, d squares of monomials
    for (kn, kd) in [(0, 0), (1, 0), (0, 1)] {
        let n = if kn == 1 {
            match divide_exact(&num, &vsq) {
                Some(n) => n,
                None => continue,
            }
        } else {
            num.clone()
        };
        let d = if kd == 1 {
            match divide_exact(&den, &vsq) {
                Some(d) => d,
                None => continue,
            }
        } else {
            den.clone()
        };
        let (Some(rn), Some(rd)) = (monomial_root(f, &n), monomial_root(f, &d)) else {
            continue;
        };
        let mut r = rn.div(&rd)?;
        if kn == 1 {
            r = r.mul(&v);
        }
        if kd == 1 {
            r = r.div(&v)?;
        }
        // the guard: r^2 = p modulo the relations
        if rel.equal(&r.powi(2)?, &p) {
            return Some(r);
        }
    }
    None
}

/// The square root of a one-term polynomial `c m` with `c` the square of a
/// positive rational and `m` the square of a monomial in [`POSITIVE`]
/// quantities.
fn monomial_root(f: &Formulas, p: &Poly) -> Option<RatFn> {
    let (m, c) = p.as_term()?;
    if !c.is_positive() {
        return None;
    }
    let (n, d) = (c.numer().sqrt(), c.denom().sqrt());
    if &(&n * &n) != c.numer() || &(&d * &d) != c.denom() {
        return None;
    }
    let mut half = Vec::new();
    for (a, e) in m {
        let positive = f.atoms.name(*a).is_some_and(|s| POSITIVE.contains(&s));
        if e % 2 != 0 || !positive {
            return None;
        }
        half.push((*a, e / 2));
    }
    Some(RatFn::poly(Poly::term(half, BigRational::new(n, d))))
}

/// The atoms of `a` and `b` that are neither a symbol nor the sine or
/// cosine of a symbol, each printed with what the normal form knows of it.
fn unrelated_atoms(f: &Formulas, a: &RatFn, b: &RatFn) -> Vec<String> {
    let atoms: BTreeSet<Atom> = [a, b]
        .iter()
        .flat_map(|r| r.num.atoms().into_iter().chain(r.den.atoms()))
        .collect();
    let mut out = Vec::new();
    for x in atoms {
        if let AtomKind::Node(id) = &f.atoms.list[x as usize] {
            let known = match f.graph.node(*id) {
                Node::Sin(y) | Node::Cos(y) if f.graph.symbol_name(*y).is_some() => continue,
                Node::Sqrt(_) => "only through its square",
                Node::Sin(_) | Node::Cos(_) => {
                    "only through sin^2 + cos^2 = 1, not through its argument"
                }
                _ => "only as an unknown of its own",
            };
            let t = format!(
                "`{}` {known}",
                f.text(&RatFn::poly(Poly::atom(x)), Style::Plain)
            );
            if !out.contains(&t) {
                out.push(t);
            }
        }
    }
    out
}

fn undecided_reason(atoms: &[String]) -> String {
    format!(
        "the difference does not reduce to zero, which does not prove it non-zero here: the normal form knows {}",
        atoms.join(", and ")
    )
}

/// The value of `r` with the atoms' values `vals`.
fn value_of(r: &RatFn, vals: &[f64]) -> f64 {
    let poly = |p: &Poly| -> f64 {
        p.terms
            .iter()
            .map(|(m, c)| {
                m.iter()
                    .fold(c.to_f64().unwrap_or(f64::NAN), |acc, (a, e)| {
                        acc * vals[*a as usize].powi(*e as i32)
                    })
            })
            .sum()
    };
    poly(&r.num) / poly(&r.den)
}

fn internal(source: &str, entry: &str, what: String) -> Error {
    Error::InvalidParameter {
        field: format!("{entry} of {source}"),
        reason: format!("internal error of flightlin: {what}; please report it"),
    }
}

/// True when the exact decision and the random-point check contradict each
/// other at one point `p` (module docs): an entry decided equal that the
/// random-point check finds different there, or one decided not equal
/// whose exact difference evaluates (`difference`, relative to the row's
/// scale) clearly non-zero where the random-point check finds them equal,
/// or vanishing where it finds them different. Points where the user's
/// value or the difference is not finite say nothing.
pub(crate) fn disagrees(decision: &Decision, p: &Point, difference: Option<f64>) -> bool {
    if !p.user.is_finite() {
        return false;
    }
    match decision {
        Decision::Equal => p.differs,
        Decision::NotEqual => {
            let Some(d) = difference.filter(|d| d.is_finite()) else {
                return false;
            };
            let r = d.abs() / p.scale.max(p.exact.abs()).max(1e-300);
            (p.differs && r < VANISHES) || (!p.differs && r > SEPARATES)
        }
        _ => false,
    }
}

fn disagreement(
    source: &str,
    e: &EntryCheck,
    form: HandForm,
    p: &Point,
    difference: Option<f64>,
) -> Error {
    let decided = if e.decision == Decision::Equal {
        "equal"
    } else {
        "not equal"
    };
    internal(
        source,
        &format!("{} = {}[{}][{}] = \"{}\"", e.name(form), e.matrix, e.row, e.col, e.text),
        format!(
            "the exact decision and the random-point check disagree: decided {decided} exactly (exact formula {}{}), but at a random point the random-point check finds yours {:.10e} and the dual-number value {:.10e} {}{}",
            e.exact,
            e.difference
                .as_ref()
                .map(|d| format!(", yours - exact = {d}"))
                .unwrap_or_default(),
            p.user,
            p.exact,
            if p.differs { "different" } else { "equal" },
            difference
                .map(|d| format!(", where the exact difference evaluates to {d:.10e}"))
                .unwrap_or_default()
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(user: f64, exact: f64, differs: bool) -> Point {
        Point {
            matrix: 0,
            row: 0,
            col: 0,
            user,
            exact,
            scale: 1.0,
            differs,
        }
    }

    #[test]
    fn disagreements_are_recognized() {
        let eq = Decision::Equal;
        let ne = Decision::NotEqual;
        // decided equal, different at a point: a disagreement
        assert!(disagrees(&eq, &point(1.0, 2.0, true), None));
        assert!(!disagrees(&eq, &point(1.0, 1.0, false), None));
        // decided equal, not finite at a point: the written form's fault
        assert!(!disagrees(&eq, &point(f64::NAN, 1.0, true), None));
        // decided not equal: the difference must be seen where it is non-zero
        assert!(!disagrees(&ne, &point(1.0, 2.0, true), Some(-1.0)));
        assert!(!disagrees(&ne, &point(1.0, 1.0, false), Some(0.0)));
        assert!(disagrees(&ne, &point(1.0, 1.0, false), Some(0.5)));
        assert!(disagrees(&ne, &point(1.0, 2.0, true), Some(0.0)));
        // in the band between the tolerances, or undefined: no claim
        assert!(!disagrees(&ne, &point(1.0, 1.0, false), Some(1e-8)));
        assert!(!disagrees(&ne, &point(1.0, 2.0, true), Some(f64::NAN)));
        // undecided and outside the normal form: the random points decide
        let und = Decision::Undecided(String::new());
        assert!(!disagrees(&und, &point(1.0, 2.0, true), None));
        let out = Decision::RandomOnly(String::new());
        assert!(!disagrees(&out, &point(1.0, 2.0, true), None));
    }
}
