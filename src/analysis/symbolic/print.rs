//! The formulas of a [`super::Derivation`] for people: in the normal form
//! ([`super::normal`]), rewritten into the chapter's groups (for the
//! decoupled forms), and printed as plain infix text or LaTeX.
//!
//! **The groups.** (2.105), (2.112) with `Vref`: `m1 = m / (1/2 rho Vref
//! S)`, `c1 = c / (2 Vref)`, `b1 = b / (2 Vref)`, `Jx1 = Jx / (1/2 rho Vref^2
//! S b)`, `Jy1 = Jy / (1/2 rho Vref^2 S c)`, `Jz1`, `Jxz1` as `Jx1`. The
//! rewriting substitutes `m = m1 rho Vref S / 2`, `c = 2 Vref c1`, `b = 2
//! Vref b1`, `Jx = Jx1 rho Vref^3 S b1`, `Jy = Jy1 rho Vref^3 S c1`, ... and
//! simplifies: the chapter's entries lose `rho` and `S`, and a `Jy` in a
//! lateral row, divided by `1/2 rho Vref^2 S b`, comes out as
//! `Jy1*c1/b1`, never as a wrong group.

use super::normal::{Atom, AtomKind, Atoms, Monomial, Poly, RatFn, Relations};
use super::state_space::{state_space, Quotient, StateSpace};
use super::{Derivation, Form};
use crate::model::symbolic::{Graph, Node, NodeId};
use num_rational::BigRational;
use num_traits::{One, Signed};
use std::collections::BTreeMap;

/// The names of the chapter's groups (2.105), (2.112).
pub const GROUP_NAMES: [&str; 7] = ["m1", "c1", "b1", "Jx1", "Jy1", "Jz1", "Jxz1"];

/// Output syntax.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// Plain infix: numbers, names, `+ - * / ^`, parentheses, `sin cos tan
    /// sqrt`.
    Plain,
    /// LaTeX with the chapter's symbols (`C_{Z_q}`, `\dot\alpha`, `m_1`).
    Latex,
}

/// The entries of a derivation in the normal form (groups substituted for
/// the decoupled forms), with the atoms they are written in.
#[derive(Debug, Clone)]
pub struct Formulas {
    /// The form.
    pub form: Form,
    /// The graph of the derivation (for the function atoms).
    pub graph: Graph,
    /// The atoms of the formulas.
    pub atoms: Atoms,
    /// Row names.
    pub rows: Vec<&'static str>,
    /// State names.
    pub states: Vec<&'static str>,
    /// Input names.
    pub inputs: Vec<&'static str>,
    /// `M`, `K`, `U` in the normal form.
    pub mats: [Vec<Vec<RatFn>>; 3],
}

/// One substitution of a group: `(base, [(factor, power)], rational
/// coefficient)`.
type GroupRule = (&'static str, Vec<(&'static str, u32)>, BigRational);

/// The substitutions of the groups.
fn group_rules() -> Vec<GroupRule> {
    let half = BigRational::new(1.into(), 2.into());
    let one = BigRational::one();
    let two = BigRational::from_integer(2.into());
    vec![
        (
            "m",
            vec![("m1", 1), ("rho", 1), ("Vref", 1), ("S", 1)],
            half,
        ),
        ("c", vec![("Vref", 1), ("c1", 1)], two.clone()),
        ("b", vec![("Vref", 1), ("b1", 1)], two),
        (
            "Jx",
            vec![("Jx1", 1), ("rho", 1), ("Vref", 3), ("S", 1), ("b1", 1)],
            one.clone(),
        ),
        (
            "Jy",
            vec![("Jy1", 1), ("rho", 1), ("Vref", 3), ("S", 1), ("c1", 1)],
            one.clone(),
        ),
        (
            "Jz",
            vec![("Jz1", 1), ("rho", 1), ("Vref", 3), ("S", 1), ("b1", 1)],
            one.clone(),
        ),
        (
            "Jxz",
            vec![("Jxz1", 1), ("rho", 1), ("Vref", 3), ("S", 1), ("b1", 1)],
            one,
        ),
    ]
}

impl Formulas {
    /// The formulas of `d`: every entry in the normal form; for the
    /// decoupled forms rewritten into the groups.
    pub fn of(d: &Derivation) -> Formulas {
        let mut atoms = Atoms::new();
        let g = &d.graph;
        let conv = |atoms: &mut Atoms, m: &Vec<Vec<NodeId>>| -> Vec<Vec<RatFn>> {
            m.iter()
                .map(|r| {
                    r.iter()
                        .map(|e| atoms.of(g, *e).unwrap_or_else(RatFn::zero))
                        .collect()
                })
                .collect()
        };
        let mats = [
            conv(&mut atoms, &d.m),
            conv(&mut atoms, &d.k),
            conv(&mut atoms, &d.u),
        ];
        let mut f = Formulas {
            form: d.form,
            graph: d.graph.clone(),
            atoms,
            rows: d.rows.clone(),
            states: d.states.clone(),
            inputs: d.inputs.clone(),
            mats,
        };
        if d.form != Form::Full {
            let mut mats = std::mem::take(&mut f.mats);
            for mat in mats.iter_mut() {
                for row in mat.iter_mut() {
                    for e in row.iter_mut() {
                        *e = f.in_groups(e);
                    }
                }
            }
            f.mats = mats;
        }
        f
    }

    /// `r` with the base symbols `m, c, b, Jx, Jy, Jz, Jxz` replaced by the
    /// chapter's groups (module docs); a formula without them is returned
    /// as it is.
    pub fn in_groups(&mut self, r: &RatFn) -> RatFn {
        let mut out = r.clone();
        for (base, factors, coef) in group_rules() {
            let Some(a) = self.atoms.find(base) else {
                continue;
            };
            let mut mono: Monomial = factors
                .iter()
                .map(|(n, e)| (self.atoms.symbol(n), *e))
                .collect();
            mono.sort_unstable();
            let g = RatFn::poly(Poly::term(mono, coef));
            if let Some(s) = out.substitute(a, &g) {
                out = s;
            }
        }
        out
    }

    /// The side relations of these formulas' atoms (`sin^2 + cos^2 = 1`,
    /// `Vref^2 = U0^2 + V0^2 + W0^2`, with `V0 = 0` in the decoupled
    /// forms).
    pub fn relations(&mut self) -> Relations {
        let mut vsq = Poly::zero();
        for n in ["U0", "V0", "W0"] {
            if self.form != Form::Full && n == "V0" {
                continue;
            }
            let a = self.atoms.symbol(n);
            vsq = vsq.add(&Poly::atom(a).pow(2));
        }
        self.atoms.symbol("Vref");
        Relations::of(&self.graph, &mut self.atoms, &[("Vref".to_string(), vsq)])
    }

    /// The value of an atom with the symbols' values from `value`
    /// (groups computed from the base symbols).
    pub fn atom_value(&self, a: Atom, value: &dyn Fn(&str) -> Option<f64>) -> f64 {
        match &self.atoms.list[a as usize] {
            AtomKind::Symbol(n) => match value(n) {
                Some(v) => v,
                None => group_value(n, value).unwrap_or(f64::NAN),
            },
            AtomKind::Node(id) => {
                let names = self.graph.names();
                self.graph
                    .eval(*id, &|k| value(&names[k as usize]).unwrap_or(f64::NAN))
            }
        }
    }

    /// The value of a formula ([`Formulas::atom_value`] for its atoms).
    pub fn eval(&self, r: &RatFn, value: &dyn Fn(&str) -> Option<f64>) -> f64 {
        let vals: Vec<f64> = (0..self.atoms.list.len() as Atom)
            .map(|a| self.atom_value(a, value))
            .collect();
        poly_value(&r.num, &vals) / poly_value(&r.den, &vals)
    }

    /// A formula printed in `style`.
    pub fn text(&self, r: &RatFn, style: Style) -> String {
        write_ratfn(self, r, style)
    }

    /// The symbol names the formulas use, in the order of [`meaning`].
    pub fn names_used(&self) -> Vec<String> {
        let mut used = std::collections::BTreeSet::new();
        for mat in &self.mats {
            for row in mat {
                for e in row {
                    for a in e.num.atoms().into_iter().chain(e.den.atoms()) {
                        self.collect_names(a, &mut used);
                    }
                }
            }
        }
        let mut out: Vec<String> = used.into_iter().collect();
        out.sort_by_key(|n| (rank(n), order(n), n.clone()));
        out
    }

    fn collect_names(&self, a: Atom, used: &mut std::collections::BTreeSet<String>) {
        match &self.atoms.list[a as usize] {
            AtomKind::Symbol(n) => {
                used.insert(n.clone());
            }
            AtomKind::Node(id) => {
                let mut stack = vec![*id];
                while let Some(n) = stack.pop() {
                    if let Some(s) = self.graph.symbol_name(n) {
                        used.insert(s.to_string());
                    }
                    stack.extend(self.graph.children(n).iter().flatten());
                }
            }
        }
    }

    /// The atoms that divide in some entry (the formulas hold where they
    /// are not zero), and the non-monomial denominators, printed.
    pub fn nonzero_conditions(&self, style: Style) -> Vec<String> {
        let mut out = Vec::new();
        for mat in &self.mats {
            for row in mat {
                for e in row {
                    if let Some((m, _)) = e.den.as_term() {
                        for (a, _) in m {
                            let s = format!("{} != 0", self.atom_text(*a, style));
                            if !out.contains(&s) {
                                out.push(s);
                            }
                        }
                    } else {
                        let s = format!("{} != 0", write_poly(self, &e.den, style));
                        if !out.contains(&s) {
                            out.push(s);
                        }
                    }
                }
            }
        }
        out
    }

    /// `A = -M^-1 K`, `B = M^-1 U` of a decoupled form (`None` for the
    /// full form, or where `M` is singular identically).
    pub fn state_space(&mut self) -> Option<StateSpace> {
        if self.form == Form::Full {
            return None;
        }
        let rel = self.relations();
        state_space(&self.mats[0], &self.mats[1], &self.mats[2], &rel)
    }

    /// A quotient printed: its numerator, over its factors when it has
    /// any.
    pub fn quotient_text(&self, q: &Quotient, style: Style) -> String {
        let n = write_ratfn(self, &q.num, style);
        if q.factors.is_empty() || n == "0" {
            return n;
        }
        let fs: Vec<String> = q
            .factors
            .iter()
            .map(|f| {
                let s = write_poly(self, f, style);
                if f.terms.len() > 1 {
                    format!("({s})")
                } else {
                    s
                }
            })
            .collect();
        let multi_num = q.num.num.terms.len() > 1 || n.contains('/');
        match style {
            Style::Plain => {
                let n = if multi_num { format!("({n})") } else { n };
                let d = fs.join("*");
                if fs.len() > 1 || !d.starts_with('(') {
                    format!("{n}/({d})")
                } else {
                    format!("{n}/{d}")
                }
            }
            Style::Latex => format!("\\frac{{{n}}}{{{}}}", fs.join(" ")),
        }
    }

    /// The value of a quotient.
    pub fn quotient_value(&self, q: &Quotient, value: &dyn Fn(&str) -> Option<f64>) -> f64 {
        self.eval(&q.to_ratfn(), value)
    }

    /// A formula with the common monomial factor of its numerator's terms
    /// taken out: `m1*(U0 - Vref)/Vref` rather than `m1*U0/Vref - m1`.
    pub fn factored_text(&self, r: &RatFn, style: Style) -> String {
        let content = r.num.monomial_content();
        if r.num.terms.len() < 2 || content.is_empty() {
            return write_ratfn(self, r, style);
        }
        let Some(rest) = r.num.div_monomial(&content) else {
            return write_ratfn(self, r, style);
        };
        let up: Vec<(Atom, i64)> = content.iter().map(|(a, e)| (*a, *e as i64)).collect();
        let outer = write_term(self, &BigRational::one(), &up, style);
        let inner = write_poly_positive_first(self, &rest, style);
        let (open, close, mul) = match style {
            Style::Plain => ("(", ")", "*"),
            Style::Latex => ("\\left(", "\\right)", " "),
        };
        let body = format!("{outer}{mul}{open}{inner}{close}");
        if r.den == Poly::one() {
            return body;
        }
        let den = match r.den.as_term() {
            Some((m, c)) if c.is_one() && m.len() == 1 && m[0].1 == 1 => {
                self.atom_text(m[0].0, style)
            }
            _ => format!("{open}{}{close}", write_poly(self, &r.den, style)),
        };
        match style {
            Style::Plain => format!("{body}/{den}"),
            Style::Latex => format!("\\frac{{{body}}}{{{den}}}"),
        }
    }

    /// A polynomial printed.
    pub fn poly_text(&self, p: &Poly, style: Style) -> String {
        write_poly(self, p, style)
    }

    fn atom_text(&self, a: Atom, style: Style) -> String {
        match &self.atoms.list[a as usize] {
            AtomKind::Symbol(n) => name_text(n, style),
            AtomKind::Node(id) => node_text(&self.graph, *id, style),
        }
    }
}

fn poly_value(p: &Poly, vals: &[f64]) -> f64 {
    p.terms
        .iter()
        .map(|(m, c)| {
            m.iter().fold(
                num_traits::ToPrimitive::to_f64(c).unwrap_or(f64::NAN),
                |acc, (a, e)| acc * vals[*a as usize].powi(*e as i32),
            )
        })
        .sum()
}

/// A group's value from the base symbols' values (`None` when not a
/// group, or a base symbol is missing).
pub fn group_value(name: &str, value: &dyn Fn(&str) -> Option<f64>) -> Option<f64> {
    use crate::aero::stability_derivatives::Geometry;
    use crate::analysis::chapter::Groups;
    use crate::model::rigid_body::MassProperties;
    if !GROUP_NAMES.contains(&name) {
        return None;
    }
    let v = |n: &str| value(n);
    // a struct literal: the groups are defined for any values, checked or not
    let mass = MassProperties {
        m: v("m")?,
        jx: v("Jx")?,
        jy: v("Jy")?,
        jz: v("Jz")?,
        jxz: v("Jxz")?,
    };
    let geometry = Geometry {
        s: v("S")?,
        b: v("b")?,
        c: v("c")?,
    };
    let g = Groups::from_parameters(&mass, &geometry, v("rho")?, v("Vref")?, [0.0; 5]);
    Some(match name {
        "m1" => g.m1,
        "c1" => g.c1,
        "b1" => g.b1,
        "Jx1" => g.jx1,
        "Jy1" => g.jy1,
        "Jz1" => g.jz1,
        _ => g.jxz1,
    })
}

/// The printing order of names: groups, gravity, the reference, the
/// derivatives, the other parameters.
fn rank(name: &str) -> u8 {
    if GROUP_NAMES.contains(&name) {
        0
    } else if name == "Vref" || super::REFERENCE_NAMES.contains(&name) {
        2
    } else if name.starts_with('C') && name.contains('_') {
        4
    } else {
        // g and the other parameters
        1
    }
}

/// The position of a name in the chapter's order (groups as in
/// [`GROUP_NAMES`], the reference as in the state vector); others last.
fn order(name: &str) -> usize {
    let fixed = [
        "m1", "Jx1", "Jy1", "Jz1", "Jxz1", "c1", "b1", "m", "rho", "S", "b", "c", "Jx", "Jy", "Jz",
        "Jxz", "g", "Vref", "U0", "V0", "W0", "p0", "q0", "r0", "phi0", "theta0", "psi0",
    ];
    fixed.iter().position(|n| *n == name).unwrap_or(fixed.len())
}

/// What each name means, for the JSON `symbols` and the text legend.
pub fn meaning(name: &str) -> String {
    let fixed = match name {
        "m" => "mass (kg)",
        "S" => "wing area (m^2)",
        "b" => "wing span (m)",
        "c" => "mean aerodynamic chord (m)",
        "rho" => "air density (kg/m^3)",
        "g" => "gravitational acceleration (m/s^2)",
        "Jx" => "moment of inertia about body x (kg m^2)",
        "Jy" => "moment of inertia about body y (kg m^2)",
        "Jz" => "moment of inertia about body z (kg m^2)",
        "Jxz" => "product of inertia (kg m^2), (2.24)",
        "Vref" => "reference speed |v0| (m/s)",
        "U0" => "reference body x velocity (m/s)",
        "V0" => "reference body y velocity (m/s)",
        "W0" => "reference body z velocity (m/s)",
        "p0" => "reference roll rate (rad/s)",
        "q0" => "reference pitch rate (rad/s)",
        "r0" => "reference yaw rate (rad/s)",
        "phi0" => "reference bank angle (rad)",
        "theta0" => "reference pitch angle (rad)",
        "psi0" => "reference heading (rad)",
        "m1" => "m / (1/2 rho Vref S) (s), (2.105)",
        "c1" => "c / (2 Vref) (s), (2.105)",
        "b1" => "b / (2 Vref) (s), (2.112)",
        "Jx1" => "Jx / (1/2 rho Vref^2 S b) (s^2), (2.112)",
        "Jy1" => "Jy / (1/2 rho Vref^2 S c) (s^2), (2.105)",
        "Jz1" => "Jz / (1/2 rho Vref^2 S b) (s^2), (2.112)",
        "Jxz1" => "Jxz / (1/2 rho Vref^2 S b) (s^2), (2.112)",
        _ => "",
    };
    if !fixed.is_empty() {
        return fixed.to_string();
    }
    match name.split_once('_') {
        Some((c, a)) => format!("stability or control derivative d {c} / d {a} (2.87)"),
        None => String::new(),
    }
}

/// A name in the output syntax.
pub fn name_text(n: &str, style: Style) -> String {
    if style == Style::Plain {
        return n.to_string();
    }
    let greek = |s: &str| -> String {
        match s {
            "alpha" | "beta" | "phi" | "theta" | "psi" | "rho" => format!("\\{s}"),
            "alphadot" => "\\dot\\alpha".into(),
            "betadot" => "\\dot\\beta".into(),
            "udot" => "\\dot u".into(),
            "dT" => "\\delta_T".into(),
            "de" => "\\delta_e".into(),
            "da" => "\\delta_a".into(),
            "dr" => "\\delta_r".into(),
            other => other.to_string(),
        }
    };
    if let Some((c, a)) = n.split_once('_') {
        return format!("C_{{{}_{{{}}}}}", &c[1..], greek(a));
    }
    match n {
        "Vref" => "V_{\\mathrm{ref}}".into(),
        "m1" | "c1" | "b1" => format!("{}_1", &n[..1]),
        "Jx1" | "Jy1" | "Jz1" | "Jxz1" => format!("J_{{{}_1}}", &n[1..n.len() - 1]),
        "Jx" | "Jy" | "Jz" | "Jxz" => format!("J_{{{}}}", &n[1..]),
        _ => {
            if let Some(base) = n.strip_suffix('0') {
                format!("{}_0", greek(base))
            } else {
                greek(n)
            }
        }
    }
}

fn node_text(g: &Graph, id: NodeId, style: Style) -> String {
    let arg = |a: NodeId| -> String {
        match g.symbol_name(a) {
            Some(s) => name_text(s, style),
            None => g.infix(a),
        }
    };
    let f = |name: &str, a: NodeId| match style {
        Style::Plain => format!("{name}({})", arg(a)),
        Style::Latex => format!("\\{name}{{{}}}", arg(a)),
    };
    match g.node(id) {
        Node::Sin(a) => f("sin", *a),
        Node::Cos(a) => f("cos", *a),
        Node::Sqrt(a) => match style {
            Style::Plain => format!("sqrt({})", arg(*a)),
            Style::Latex => format!("\\sqrt{{{}}}", arg(*a)),
        },
        _ => g.infix(id),
    }
}

fn coef_text(c: &BigRational) -> (String, String) {
    let a = c.abs();
    (a.numer().to_string(), a.denom().to_string())
}

/// One term `c * m` (with `m` possibly over `den`) as factors above and
/// below the fraction line.
fn write_term(f: &Formulas, c: &BigRational, up: &[(Atom, i64)], style: Style) -> String {
    let (cn, cd) = coef_text(c);
    let mut num: Vec<String> = Vec::new();
    let mut den: Vec<String> = Vec::new();
    if cn != "1" {
        num.push(cn);
    }
    if cd != "1" {
        den.push(cd);
    }
    let mut factors: Vec<(Atom, i64)> = up.to_vec();
    factors.sort_by_key(|(a, _)| f.atom_key(*a));
    for (a, e) in factors {
        let t = f.atom_text(a, style);
        let p = e.unsigned_abs();
        let s = if p == 1 {
            t
        } else {
            match style {
                Style::Plain => format!("{t}^{p}"),
                Style::Latex => format!("{{{t}}}^{{{p}}}"),
            }
        };
        if e > 0 {
            num.push(s);
        } else {
            den.push(s);
        }
    }
    let sep = match style {
        Style::Plain => "*",
        Style::Latex => " ",
    };
    let n = if num.is_empty() {
        "1".to_string()
    } else {
        num.join(sep)
    };
    if den.is_empty() {
        return n;
    }
    match style {
        Style::Plain => {
            let d = den.join("*");
            if den.len() > 1 {
                format!("{n}/({d})")
            } else {
                format!("{n}/{d}")
            }
        }
        Style::Latex => format!("\\frac{{{n}}}{{{}}}", den.join(" ")),
    }
}

impl Formulas {
    /// The printing order of an atom's factors: rank, the chapter's order,
    /// the text.
    fn atom_key(&self, a: Atom) -> (u8, usize, String) {
        let text = self.atom_text(a, Style::Plain);
        let o = match &self.atoms.list[a as usize] {
            AtomKind::Symbol(n) => order(n),
            AtomKind::Node(_) => usize::MAX,
        };
        (self.atom_rank(a), o, text)
    }

    fn atom_rank(&self, a: Atom) -> u8 {
        match &self.atoms.list[a as usize] {
            AtomKind::Symbol(n) => rank(n),
            AtomKind::Node(_) => 3,
        }
    }
}

/// The terms of `num / den` with `den` one term: `(coefficient, net
/// exponents)`, ordered for reading (terms with a derivative first).
fn terms_over_monomial(
    f: &Formulas,
    num: &Poly,
    den: (&Monomial, &BigRational),
) -> Vec<(BigRational, Vec<(Atom, i64)>)> {
    let mut out = Vec::new();
    for (m, c) in &num.terms {
        let mut e: BTreeMap<Atom, i64> = m.iter().map(|(a, k)| (*a, *k as i64)).collect();
        for (a, k) in den.0 {
            *e.entry(*a).or_insert(0) -= *k as i64;
        }
        let e: Vec<(Atom, i64)> = e.into_iter().filter(|(_, k)| *k != 0).collect();
        out.push((c / den.1, e));
    }
    out.sort_by_key(|(_, e)| {
        let has_derivative = e.iter().any(|(a, _)| f.atom_rank(*a) == 4);
        let key: Vec<(u8, usize, String)> = e.iter().map(|(a, _)| f.atom_key(*a)).collect();
        (!has_derivative, key)
    });
    // as the chapter writes `m1 - c1 CZ_alphadot`: a positive term of
    // groups alone goes before a leading negative one
    if out.first().is_some_and(|(c, _)| c.is_negative()) {
        if let Some(k) = out.iter().position(|(c, e)| {
            !c.is_negative()
                && !e.is_empty()
                && e.iter().all(|(a, x)| *x > 0 && f.atom_rank(*a) == 0)
        }) {
            let t = out.remove(k);
            out.insert(0, t);
        }
    }
    out
}

/// True when a term's text starts with a power (`c1^2*...`): after a
/// leading unary minus, `-c1^2` reads as `-(c1^2)` in the usual
/// precedence but as `(-c1)^2` in some parsers (exmex's), so the output
/// avoids that form.
fn starts_with_power(t: &str) -> bool {
    let first = t.split(['*', '/', ' ']).next().unwrap_or("");
    first.contains('^')
}

fn join_terms(terms: &[(BigRational, String)], style: Style) -> String {
    let mut terms = terms.to_vec();
    if style == Style::Plain
        && terms
            .first()
            .is_some_and(|(c, t)| c.is_negative() && starts_with_power(t))
    {
        // a positive term first, or the power in parentheses
        if let Some(k) = terms.iter().position(|(c, _)| !c.is_negative()) {
            let t = terms.remove(k);
            terms.insert(0, t);
        } else if let Some((_, t)) = terms.first_mut() {
            let (head, tail) = t.split_at(t.find(['*', '/']).unwrap_or(t.len()));
            *t = format!("({head}){tail}");
        }
    }
    let terms = &terms[..];
    let mut s = String::new();
    for (k, (c, t)) in terms.iter().enumerate() {
        let neg = c.is_negative();
        if k == 0 {
            if neg {
                s.push('-');
            }
        } else {
            s.push_str(if neg { " - " } else { " + " });
        }
        let _ = style;
        s.push_str(t);
    }
    s
}

/// Terms `(coefficient, net exponents)` printed as a sum (`0` for none).
fn write_sum(f: &Formulas, terms: &[(BigRational, Vec<(Atom, i64)>)], style: Style) -> String {
    if terms.is_empty() {
        return "0".into();
    }
    let parts: Vec<(BigRational, String)> = terms
        .iter()
        .map(|(c, e)| (c.clone(), write_term(f, c, e, style)))
        .collect();
    join_terms(&parts, style)
}

fn write_poly(f: &Formulas, p: &Poly, style: Style) -> String {
    let one = (Vec::new(), BigRational::one());
    write_sum(f, &terms_over_monomial(f, p, (&one.0, &one.1)), style)
}

/// [`write_poly`] with a positive term first when there is one (`U0 -
/// Vref`, not `-Vref + U0`).
fn write_poly_positive_first(f: &Formulas, p: &Poly, style: Style) -> String {
    let one = (Vec::new(), BigRational::one());
    let mut terms = terms_over_monomial(f, p, (&one.0, &one.1));
    if let Some(k) = terms.iter().position(|(c, _)| !c.is_negative()) {
        let t = terms.remove(k);
        terms.insert(0, t);
    }
    write_sum(f, &terms, style)
}

/// A formula printed: `0`, a sum of terms over a monomial (each term's
/// factors above and below its own fraction line), or `(N)/(D)`.
fn write_ratfn(f: &Formulas, r: &RatFn, style: Style) -> String {
    if let Some((m, c)) = r.den.as_term() {
        return write_sum(f, &terms_over_monomial(f, &r.num, (m, c)), style);
    }
    let n = write_poly(f, &r.num, style);
    let d = write_poly(f, &r.den, style);
    match style {
        Style::Plain => format!("({n})/({d})"),
        Style::Latex => format!("\\frac{{{n}}}{{{d}}}"),
    }
}
