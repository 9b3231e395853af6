//! The exact normal form: an expression of the graph as a quotient of two
//! polynomials with exact rational coefficients ([`RatFn`]) in *atoms*
//! (the symbols, and the function nodes `sin(..)`, `cos(..)`, `sqrt(..)`,
//! ... taken as unknowns), and equality decided on it.
//!
//! **Equality.** Two expressions are equal when the numerator of their
//! difference over a common denominator reduces to zero modulo the side
//! relations ([`Relations`]):
//!
//! * `cos(x)^2 = 1 - sin(x)^2` for every angle `x` whose cosine appears;
//! * `sqrt(p)^2 = p` for every square root;
//! * `Vref^2 = U0^2 + V0^2 + W0^2` (or any rule `a^2 = p` given).
//!
//! Each relation is a rule `a^2 -> p` whose left side is a power of its own
//! atom and whose right side holds only atoms made before it, so the rules'
//! leading terms are pairwise coprime and the set is a Groebner basis
//! (Buchberger's first criterion): reducing every power `a^k`, `k >= 2`,
//! gives a unique remainder, zero exactly for the members of the ideal.
//! This is the reduction chosen over substituting `U0 = Vref cos(alpha0)`,
//! which would bring in an angle the chapter does not use.

use crate::model::symbolic::{Graph, Node, NodeId};
use num_rational::BigRational;
use num_traits::{One, Zero};
use std::collections::{BTreeMap, HashMap};

/// An atom of the normal form: an index into [`Atoms`].
pub type Atom = u32;

/// A monomial: atoms with positive exponents, sorted by atom.
pub type Monomial = Vec<(Atom, u32)>;

/// A polynomial in the atoms with exact rational coefficients (no zero
/// coefficients stored).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Poly {
    /// The terms, by monomial.
    pub terms: BTreeMap<Monomial, BigRational>,
}

fn mono_mul(a: &Monomial, b: &Monomial) -> Monomial {
    let mut out = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() || j < b.len() {
        if j == b.len() || (i < a.len() && a[i].0 < b[j].0) {
            out.push(a[i]);
            i += 1;
        } else if i == a.len() || b[j].0 < a[i].0 {
            out.push(b[j]);
            j += 1;
        } else {
            out.push((a[i].0, a[i].1 + b[j].1));
            i += 1;
            j += 1;
        }
    }
    out
}

/// `a / b` when `b` divides `a`.
fn mono_div(a: &Monomial, b: &Monomial) -> Option<Monomial> {
    let mut out = Vec::new();
    let mut j = 0;
    for &(x, e) in a {
        if j < b.len() && b[j].0 < x {
            return None;
        }
        if j < b.len() && b[j].0 == x {
            if b[j].1 > e {
                return None;
            }
            if e > b[j].1 {
                out.push((x, e - b[j].1));
            }
            j += 1;
        } else {
            out.push((x, e));
        }
    }
    if j < b.len() {
        return None;
    }
    Some(out)
}

fn mono_gcd(a: &Monomial, b: &Monomial) -> Monomial {
    let mut out = Vec::new();
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        if a[i].0 < b[j].0 {
            i += 1;
        } else if b[j].0 < a[i].0 {
            j += 1;
        } else {
            out.push((a[i].0, a[i].1.min(b[j].1)));
            i += 1;
            j += 1;
        }
    }
    out
}

fn mono_lcm(a: &Monomial, b: &Monomial) -> Monomial {
    let g = mono_gcd(a, b);
    let ab = mono_mul(a, b);
    mono_div(&ab, &g).unwrap_or(ab)
}

impl Poly {
    /// The zero polynomial.
    pub fn zero() -> Self {
        Self::default()
    }

    /// A constant.
    pub fn constant(c: BigRational) -> Self {
        let mut p = Self::zero();
        if !c.is_zero() {
            p.terms.insert(Vec::new(), c);
        }
        p
    }

    /// The constant 1.
    pub fn one() -> Self {
        Self::constant(BigRational::one())
    }

    /// The atom `a` to the first power.
    pub fn atom(a: Atom) -> Self {
        let mut p = Self::zero();
        p.terms.insert(vec![(a, 1)], BigRational::one());
        p
    }

    /// One term `c m`.
    pub fn term(m: Monomial, c: BigRational) -> Self {
        let mut p = Self::zero();
        if !c.is_zero() {
            p.terms.insert(m, c);
        }
        p
    }

    /// True for the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// The constant value, if the polynomial is a constant.
    pub fn as_constant(&self) -> Option<BigRational> {
        match self.terms.len() {
            0 => Some(BigRational::zero()),
            1 => self.terms.get(&Vec::new()).cloned(),
            _ => None,
        }
    }

    /// The single term, if there is one.
    pub fn as_term(&self) -> Option<(&Monomial, &BigRational)> {
        if self.terms.len() == 1 {
            self.terms.iter().next()
        } else {
            None
        }
    }

    fn add_term(&mut self, m: Monomial, c: BigRational) {
        if c.is_zero() {
            return;
        }
        match self.terms.get_mut(&m) {
            Some(x) => {
                *x += c;
                if x.is_zero() {
                    self.terms.remove(&m);
                }
            }
            None => {
                self.terms.insert(m, c);
            }
        }
    }

    /// `self + o`.
    pub fn add(&self, o: &Poly) -> Poly {
        let mut p = self.clone();
        for (m, c) in &o.terms {
            p.add_term(m.clone(), c.clone());
        }
        p
    }

    /// `self - o`.
    pub fn sub(&self, o: &Poly) -> Poly {
        let mut p = self.clone();
        for (m, c) in &o.terms {
            p.add_term(m.clone(), -c.clone());
        }
        p
    }

    /// `self * o`.
    pub fn mul(&self, o: &Poly) -> Poly {
        let mut p = Poly::zero();
        for (m1, c1) in &self.terms {
            for (m2, c2) in &o.terms {
                p.add_term(mono_mul(m1, m2), c1 * c2);
            }
        }
        p
    }

    /// `self * c m`.
    pub fn mul_term(&self, m: &Monomial, c: &BigRational) -> Poly {
        let mut p = Poly::zero();
        for (m1, c1) in &self.terms {
            p.add_term(mono_mul(m1, m), c1 * c);
        }
        p
    }

    /// `self^n`.
    pub fn pow(&self, n: u32) -> Poly {
        let mut r = Poly::one();
        for _ in 0..n {
            r = r.mul(self);
        }
        r
    }

    /// `self / m`, when the monomial `m` divides every term.
    pub fn div_monomial(&self, m: &Monomial) -> Option<Poly> {
        let mut p = Poly::zero();
        for (m1, c1) in &self.terms {
            p.add_term(mono_div(m1, m)?, c1.clone());
        }
        Some(p)
    }

    /// The greatest monomial dividing every term (1 for zero).
    pub fn monomial_content(&self) -> Monomial {
        let mut it = self.terms.keys();
        let Some(first) = it.next() else {
            return Vec::new();
        };
        it.fold(first.clone(), |g, m| mono_gcd(&g, m))
    }

    /// The atoms that appear.
    pub fn atoms(&self) -> Vec<Atom> {
        let mut out: Vec<Atom> = self
            .terms
            .keys()
            .flat_map(|m| m.iter().map(|(a, _)| *a))
            .collect();
        out.sort_unstable();
        out.dedup();
        out
    }

    /// Substitute atom `a` by the polynomial `p` (every power of it).
    pub fn substitute(&self, a: Atom, p: &Poly) -> Poly {
        let mut out = Poly::zero();
        let mut powers: Vec<Poly> = vec![Poly::one()];
        for (m, c) in &self.terms {
            let mut rest = Vec::new();
            let mut e = 0;
            for &(x, k) in m {
                if x == a {
                    e = k;
                } else {
                    rest.push((x, k));
                }
            }
            while powers.len() <= e as usize {
                let next = powers[powers.len() - 1].mul(p);
                powers.push(next);
            }
            out = out.add(&powers[e as usize].mul_term(&rest, c));
        }
        out
    }
}

/// A quotient of polynomials `num / den` (den not zero).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RatFn {
    /// Numerator.
    pub num: Poly,
    /// Denominator.
    pub den: Poly,
}

impl RatFn {
    /// A polynomial.
    pub fn poly(p: Poly) -> Self {
        RatFn {
            num: p,
            den: Poly::one(),
        }
    }

    /// Zero.
    pub fn zero() -> Self {
        Self::poly(Poly::zero())
    }

    /// True when the numerator is the zero polynomial (before any side
    /// relation; see [`Relations::is_zero`]).
    pub fn is_zero(&self) -> bool {
        self.num.is_zero()
    }

    /// Cancel the common monomial factor and make the denominator's
    /// leading coefficient 1 (or divide through when it is a constant).
    pub fn tidy(mut self) -> Self {
        if self.num.is_zero() {
            return Self::zero();
        }
        let g = mono_gcd(&self.num.monomial_content(), &self.den.monomial_content());
        if !g.is_empty() {
            if let (Some(n), Some(d)) = (self.num.div_monomial(&g), self.den.div_monomial(&g)) {
                self.num = n;
                self.den = d;
            }
        }
        if let Some(c) = self.den.terms.values().next_back().cloned() {
            if !c.is_one() {
                let inv = BigRational::one() / c;
                self.num = self.num.mul_term(&Vec::new(), &inv);
                self.den = self.den.mul_term(&Vec::new(), &inv);
            }
        }
        self
    }

    /// `self + o` (over the lcm when both denominators are monomials).
    pub fn add(&self, o: &RatFn) -> RatFn {
        if self.num.is_zero() {
            return o.clone();
        }
        if o.num.is_zero() {
            return self.clone();
        }
        if self.den == o.den {
            return RatFn {
                num: self.num.add(&o.num),
                den: self.den.clone(),
            }
            .tidy();
        }
        if let (Some((m1, c1)), Some((m2, c2))) = (self.den.as_term(), o.den.as_term()) {
            let l = mono_lcm(m1, m2);
            let f1 = mono_div(&l, m1).unwrap_or_default();
            let f2 = mono_div(&l, m2).unwrap_or_default();
            let one = BigRational::one();
            let n = self
                .num
                .mul_term(&f1, &(&one / c1))
                .add(&o.num.mul_term(&f2, &(&one / c2)));
            return RatFn {
                num: n,
                den: Poly::term(l, one),
            }
            .tidy();
        }
        RatFn {
            num: self.num.mul(&o.den).add(&o.num.mul(&self.den)),
            den: self.den.mul(&o.den),
        }
        .tidy()
    }

    /// `-self`.
    pub fn neg(&self) -> RatFn {
        RatFn {
            num: Poly::zero().sub(&self.num),
            den: self.den.clone(),
        }
    }

    /// `self - o`.
    pub fn sub(&self, o: &RatFn) -> RatFn {
        self.add(&o.neg())
    }

    /// `self * o`.
    pub fn mul(&self, o: &RatFn) -> RatFn {
        if self.num.is_zero() || o.num.is_zero() {
            return Self::zero();
        }
        RatFn {
            num: self.num.mul(&o.num),
            den: self.den.mul(&o.den),
        }
        .tidy()
    }

    /// `1 / self` (`None` for zero).
    pub fn recip(&self) -> Option<RatFn> {
        if self.num.is_zero() {
            return None;
        }
        Some(
            RatFn {
                num: self.den.clone(),
                den: self.num.clone(),
            }
            .tidy(),
        )
    }

    /// `self / o` (`None` when `o` is zero).
    pub fn div(&self, o: &RatFn) -> Option<RatFn> {
        Some(self.mul(&o.recip()?))
    }

    /// `self^n` for an integer `n` (`None` for a negative power of zero).
    pub fn powi(&self, n: i32) -> Option<RatFn> {
        let p = RatFn {
            num: self.num.pow(n.unsigned_abs()),
            den: self.den.pow(n.unsigned_abs()),
        };
        if n < 0 {
            p.recip()
        } else {
            Some(p.tidy())
        }
    }

    /// Substitute atom `a` by `r` in numerator and denominator.
    pub fn substitute(&self, a: Atom, r: &RatFn) -> Option<RatFn> {
        // p(a = n/d) = P(n, d) / d^deg: homogenize by the degree in a
        let deg = |p: &Poly| {
            p.terms
                .keys()
                .map(|m| m.iter().find(|(x, _)| *x == a).map_or(0, |(_, e)| *e))
                .max()
                .unwrap_or(0)
        };
        let (dn, dd) = (deg(&self.num), deg(&self.den));
        let sub = |p: &Poly, k: u32| -> Poly {
            let mut out = Poly::zero();
            for (m, c) in &p.terms {
                let e = m.iter().find(|(x, _)| *x == a).map_or(0, |(_, e)| *e);
                let rest: Monomial = m.iter().copied().filter(|(x, _)| *x != a).collect();
                let t = r.num.pow(e).mul(&r.den.pow(k - e)).mul_term(&rest, c);
                out = out.add(&t);
            }
            out
        };
        let num = sub(&self.num, dn);
        let den = sub(&self.den, dd);
        // num / d^dn over den / d^dd
        let (num, den) = if dn >= dd {
            (num, den.mul(&r.den.pow(dn - dd)))
        } else {
            (num.mul(&r.den.pow(dd - dn)), den)
        };
        if den.is_zero() {
            return None;
        }
        Some(RatFn { num, den }.tidy())
    }
}

/// What an atom stands for.
#[derive(Debug, Clone, PartialEq)]
pub enum AtomKind {
    /// A symbol, by name.
    Symbol(String),
    /// A function node of the graph (`sin(theta0)`, `sqrt(..)`, ...): its
    /// arguments are themselves in normal form elsewhere.
    Node(NodeId),
}

/// The atoms met so far, and the conversion of graph nodes to [`RatFn`].
#[derive(Debug, Clone, Default)]
pub struct Atoms {
    /// The atoms, by index.
    pub list: Vec<AtomKind>,
    by_name: HashMap<String, Atom>,
    by_node: HashMap<NodeId, Atom>,
    memo: HashMap<NodeId, Option<RatFn>>,
}

impl Atoms {
    /// An empty table.
    pub fn new() -> Self {
        Self::default()
    }

    /// The atom of the symbol `name`.
    pub fn symbol(&mut self, name: &str) -> Atom {
        if let Some(a) = self.by_name.get(name) {
            return *a;
        }
        let a = self.list.len() as Atom;
        self.list.push(AtomKind::Symbol(name.to_string()));
        self.by_name.insert(name.to_string(), a);
        a
    }

    /// The atom of a symbol name, if it was met.
    pub fn find(&self, name: &str) -> Option<Atom> {
        self.by_name.get(name).copied()
    }

    /// The atom of a function node.
    pub fn node(&mut self, id: NodeId) -> Atom {
        if let Some(a) = self.by_node.get(&id) {
            return *a;
        }
        let a = self.list.len() as Atom;
        self.list.push(AtomKind::Node(id));
        self.by_node.insert(id, a);
        a
    }

    /// The atom's symbol name, if it is a symbol.
    pub fn name(&self, a: Atom) -> Option<&str> {
        match &self.list[a as usize] {
            AtomKind::Symbol(s) => Some(s),
            AtomKind::Node(_) => None,
        }
    }

    /// The normal form of node `id` of `g` (`None` where a division by an
    /// expression that is zero identically occurs, or a non-finite
    /// constant).
    pub fn of(&mut self, g: &Graph, id: NodeId) -> Option<RatFn> {
        if let Some(r) = self.memo.get(&id) {
            return r.clone();
        }
        // children first (iteratively)
        let mut stack = vec![(id, false)];
        while let Some((n, ready)) = stack.pop() {
            if self.memo.contains_key(&n) {
                continue;
            }
            if !ready {
                stack.push((n, true));
                if Self::is_arith(g.node(n)) {
                    for k in g.children(n).iter().flatten() {
                        if !self.memo.contains_key(k) {
                            stack.push((*k, false));
                        }
                    }
                }
                continue;
            }
            let r = self.convert(g, n);
            self.memo.insert(n, r);
        }
        self.memo[&id].clone()
    }

    fn is_arith(n: &Node) -> bool {
        matches!(n, Node::Add(..) | Node::Mul(..) | Node::Pow(..))
    }

    fn convert(&mut self, g: &Graph, n: NodeId) -> Option<RatFn> {
        let get = |s: &Self, k: NodeId| s.memo.get(&k).cloned().flatten();
        Some(match g.node(n) {
            Node::Const(r) => RatFn::poly(Poly::constant(r.clone())),
            Node::NonFinite(_) => return None,
            Node::Symbol(k) => {
                let name = g.names()[*k as usize].clone();
                RatFn::poly(Poly::atom(self.symbol(&name)))
            }
            Node::Add(a, b) => get(self, *a)?.add(&get(self, *b)?),
            Node::Mul(a, b) => get(self, *a)?.mul(&get(self, *b)?),
            Node::Pow(a, k) => get(self, *a)?.powi(*k)?,
            _ => RatFn::poly(Poly::atom(self.node(n))),
        })
    }
}

/// The side relations `a^2 = p` of the normal form ([module docs](self)).
#[derive(Debug, Clone, Default)]
pub struct Relations {
    /// `atom^2 -> polynomial`.
    pub squares: Vec<(Atom, Poly)>,
}

impl Relations {
    /// The relations of the atoms met so far in `atoms`: `cos(x)^2 = 1 -
    /// sin(x)^2` for every cosine atom, `sqrt(p)^2 = p` for every square
    /// root atom (whose argument converts), and the rules of `extra`
    /// (`(name, p)`: `name^2 = p`).
    pub fn of(g: &Graph, atoms: &mut Atoms, extra: &[(String, Poly)]) -> Relations {
        let mut squares = Vec::new();
        let n = atoms.list.len();
        for a in 0..n {
            if let AtomKind::Node(id) = atoms.list[a].clone() {
                match g.node(id) {
                    Node::Cos(x) => {
                        if let Some(s) = g.lookup(&Node::Sin(*x)) {
                            let sa = atoms.node(s);
                            squares.push((a as Atom, Poly::one().sub(&Poly::atom(sa).pow(2))));
                        }
                    }
                    Node::Sqrt(x) => {
                        if let Some(p) = atoms.of(g, *x) {
                            if p.den == Poly::one() {
                                squares.push((a as Atom, p.num));
                            }
                        }
                    }
                    _ => {}
                }
            }
        }
        for (name, p) in extra {
            if let Some(a) = atoms.find(name) {
                squares.push((a, p.clone()));
            }
        }
        Relations { squares }
    }

    /// Reduce `p` modulo the relations: every power `a^k` (`k >= 2`) of a
    /// rule's atom becomes `a^(k mod 2) p^(k div 2)`, until none is left.
    pub fn reduce(&self, p: &Poly) -> Poly {
        let mut cur = p.clone();
        for _ in 0..64 {
            let mut changed = false;
            let mut next = Poly::zero();
            for (m, c) in &cur.terms {
                let mut term = Poly::term(Vec::new(), c.clone());
                let mut rest = Vec::new();
                for &(x, e) in m {
                    match self.squares.iter().find(|(a, _)| *a == x) {
                        Some((_, rhs)) if e >= 2 => {
                            changed = true;
                            term = term.mul(&rhs.pow(e / 2));
                            if e % 2 == 1 {
                                rest.push((x, 1));
                            }
                        }
                        _ => rest.push((x, e)),
                    }
                }
                next = next.add(&term.mul_term(&rest, &BigRational::one()));
            }
            cur = next;
            if !changed {
                break;
            }
        }
        cur
    }

    /// True when `r` is zero modulo the relations.
    pub fn is_zero(&self, r: &RatFn) -> bool {
        self.reduce(&r.num).is_zero()
    }

    /// True when `a = b` modulo the relations.
    pub fn equal(&self, a: &RatFn, b: &RatFn) -> bool {
        // a.num b.den - b.num a.den
        let d = a.num.mul(&b.den).sub(&b.num.mul(&a.den));
        self.reduce(&d).is_zero()
    }
}
