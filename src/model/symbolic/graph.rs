//! The expression graph behind [`super::Sym`]: hash-consed nodes in an
//! arena, built through simplifying constructors, with evaluation,
//! differentiation and substitution.
//!
//! Every node is stored once ([`Graph::intern`]): building `a + b` twice
//! gives the same [`NodeId`], so shared subexpressions are shared. The
//! constructors fold exact constants (rationals, [`Node::Const`]) and drop
//! the neutral elements (`x + 0`, `x * 1`, `x * 0 = 0`, `x^1`), so the
//! derivative of a residual at a reference does not fill the graph with
//! zero terms; everything else is left to the exact normal form of
//! `analysis::symbolic`.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::collections::HashMap;
use std::fmt::Write;

/// The index of a node in its [`Graph`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId(pub u32);

/// A comparison of two values, for the recorded conditions of a trace and
/// for [`Node::Select`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Cmp {
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// `==`
    Eq,
    /// `!=`
    Ne,
}

impl Cmp {
    /// The comparison's symbol (`"<="`, ...).
    pub fn symbol(self) -> &'static str {
        match self {
            Cmp::Lt => "<",
            Cmp::Le => "<=",
            Cmp::Gt => ">",
            Cmp::Ge => ">=",
            Cmp::Eq => "==",
            Cmp::Ne => "!=",
        }
    }

    /// The comparison that holds exactly when this one does not.
    pub fn negated(self) -> Cmp {
        match self {
            Cmp::Lt => Cmp::Ge,
            Cmp::Le => Cmp::Gt,
            Cmp::Gt => Cmp::Le,
            Cmp::Ge => Cmp::Lt,
            Cmp::Eq => Cmp::Ne,
            Cmp::Ne => Cmp::Eq,
        }
    }

    /// `a CMP b` for two numbers (false when either is NaN, except `!=`).
    pub fn holds(self, a: f64, b: f64) -> bool {
        match self {
            Cmp::Lt => a < b,
            Cmp::Le => a <= b,
            Cmp::Gt => a > b,
            Cmp::Ge => a >= b,
            Cmp::Eq => a == b,
            Cmp::Ne => a != b,
        }
    }
}

/// Elementary functions beyond the ones the chapter's model uses, kept as
/// opaque function nodes (differentiated, evaluated, printed; atoms of the
/// normal form).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Func {
    /// `exp(x)`
    Exp,
    /// `ln(x)` (natural logarithm)
    Ln,
    /// `tan(x)`
    Tan,
    /// `acos(x)`
    Acos,
    /// `atan(x)`
    Atan,
    /// `sinh(x)`
    Sinh,
    /// `cosh(x)`
    Cosh,
    /// `tanh(x)`
    Tanh,
    /// `asinh(x)`
    Asinh,
    /// `acosh(x)`
    Acosh,
    /// `atanh(x)`
    Atanh,
    /// `cbrt(x)` (real cube root)
    Cbrt,
}

impl Func {
    /// The function's name as printed.
    pub fn name(self) -> &'static str {
        match self {
            Func::Exp => "exp",
            Func::Ln => "ln",
            Func::Tan => "tan",
            Func::Acos => "acos",
            Func::Atan => "atan",
            Func::Sinh => "sinh",
            Func::Cosh => "cosh",
            Func::Tanh => "tanh",
            Func::Asinh => "asinh",
            Func::Acosh => "acosh",
            Func::Atanh => "atanh",
            Func::Cbrt => "cbrt",
        }
    }

    /// The function's value at `x`.
    pub fn eval(self, x: f64) -> f64 {
        match self {
            Func::Exp => x.exp(),
            Func::Ln => x.ln(),
            Func::Tan => x.tan(),
            Func::Acos => x.acos(),
            Func::Atan => x.atan(),
            Func::Sinh => x.sinh(),
            Func::Cosh => x.cosh(),
            Func::Tanh => x.tanh(),
            Func::Asinh => x.asinh(),
            Func::Acosh => x.acosh(),
            Func::Atanh => x.atanh(),
            Func::Cbrt => x.cbrt(),
        }
    }
}

/// One node of the graph. The node set serves both the formulas of the
/// chapter's model and generated code: besides arithmetic and the
/// elementary functions it has a piecewise selection ([`Node::Select`]), by
/// which a branch of the model (a table segment, an out-of-range policy)
/// stays a branch instead of the side the sample took.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Node {
    /// An exact rational constant (every finite `f64` is one).
    Const(BigRational),
    /// A non-finite constant (NaN or an infinity), by its bits.
    NonFinite(u64),
    /// A named symbol, by its index in [`Graph::names`].
    Symbol(u32),
    /// `a + b` (operands ordered by id).
    Add(NodeId, NodeId),
    /// `a * b` (operands ordered by id).
    Mul(NodeId, NodeId),
    /// `a^n`, integer `n` other than 0 and 1.
    Pow(NodeId, i32),
    /// `sqrt(a)`.
    Sqrt(NodeId),
    /// `sin(a)`.
    Sin(NodeId),
    /// `cos(a)`.
    Cos(NodeId),
    /// `asin(a)`.
    Asin(NodeId),
    /// `atan2(y, x)` (rad, in `[-pi, pi]`).
    Atan2(NodeId, NodeId),
    /// Another elementary function.
    Func(Func, NodeId),
    /// `a^b` for a real exponent.
    Powf(NodeId, NodeId),
    /// `if a CMP b { c } else { d }`.
    Select(Cmp, NodeId, NodeId, NodeId, NodeId),
}

/// A comparison the generic code relied on, decided at the sample values:
/// the formulas of the trace hold where `lhs op rhs` holds.
#[derive(Debug, Clone, PartialEq)]
pub struct Condition {
    /// Left side.
    pub lhs: NodeId,
    /// The comparison that held at the sample.
    pub op: Cmp,
    /// Right side.
    pub rhs: NodeId,
}

/// The arena: nodes, the index that shares them, the symbols' names and
/// the recorded conditions.
#[derive(Debug, Clone)]
pub struct Graph {
    nodes: Vec<Node>,
    index: HashMap<Node, NodeId>,
    names: Vec<String>,
    name_index: HashMap<String, u32>,
    conditions: Vec<Condition>,
}

impl Default for Graph {
    fn default() -> Self {
        Self::new()
    }
}

/// The id of the constant 0 in every graph.
pub const ZERO: NodeId = NodeId(0);
/// The id of the constant 1 in every graph.
pub const ONE: NodeId = NodeId(1);

/// `x` as an exact rational (`None` when not finite).
pub fn rational(x: f64) -> Option<BigRational> {
    BigRational::from_float(x)
}

fn small(n: i64) -> BigRational {
    BigRational::from_integer(BigInt::from(n))
}

impl Graph {
    /// An empty graph (holding the constants 0 and 1 as [`ZERO`], [`ONE`]).
    pub fn new() -> Self {
        let mut g = Graph {
            nodes: Vec::new(),
            index: HashMap::new(),
            names: Vec::new(),
            name_index: HashMap::new(),
            conditions: Vec::new(),
        };
        g.intern(Node::Const(BigRational::zero()));
        g.intern(Node::Const(BigRational::one()));
        g
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True when the graph holds only the constants 0 and 1.
    pub fn is_empty(&self) -> bool {
        self.nodes.len() <= 2
    }

    /// The node `id`.
    pub fn node(&self, id: NodeId) -> &Node {
        &self.nodes[id.0 as usize]
    }

    /// The symbols' names, by index.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The conditions recorded while tracing, in order, without repeats.
    pub fn conditions(&self) -> &[Condition] {
        &self.conditions
    }

    /// Record that `lhs op rhs` held where the generic code branched on it.
    pub fn record(&mut self, lhs: NodeId, op: Cmp, rhs: NodeId) {
        let c = Condition { lhs, op, rhs };
        if !self.conditions.contains(&c) {
            self.conditions.push(c);
        }
    }

    /// The node `n`, stored once.
    pub fn intern(&mut self, n: Node) -> NodeId {
        if let Some(id) = self.index.get(&n) {
            return *id;
        }
        let id = NodeId(self.nodes.len() as u32);
        self.nodes.push(n.clone());
        self.index.insert(n, id);
        id
    }

    /// The node `n` if the graph has it (without adding it).
    pub fn lookup(&self, n: &Node) -> Option<NodeId> {
        self.index.get(n).copied()
    }

    /// The symbol named `name` (the same node for the same name).
    pub fn symbol(&mut self, name: &str) -> NodeId {
        let k = match self.name_index.get(name) {
            Some(k) => *k,
            None => {
                let k = self.names.len() as u32;
                self.names.push(name.to_string());
                self.name_index.insert(name.to_string(), k);
                k
            }
        };
        self.intern(Node::Symbol(k))
    }

    /// The symbol's node if `name` is a symbol of the graph.
    pub fn find_symbol(&self, name: &str) -> Option<NodeId> {
        let k = self.name_index.get(name)?;
        self.index.get(&Node::Symbol(*k)).copied()
    }

    /// The name of a symbol node (`None` for other nodes).
    pub fn symbol_name(&self, id: NodeId) -> Option<&str> {
        match self.node(id) {
            Node::Symbol(k) => Some(&self.names[*k as usize]),
            _ => None,
        }
    }

    /// An exact rational constant.
    pub fn constant(&mut self, r: BigRational) -> NodeId {
        self.intern(Node::Const(r))
    }

    /// The constant `x`, exact (a non-finite `x` is a [`Node::NonFinite`]).
    pub fn float(&mut self, x: f64) -> NodeId {
        match rational(x) {
            Some(r) => self.constant(r),
            None => self.intern(Node::NonFinite(x.to_bits())),
        }
    }

    /// The constant integer `n`.
    pub fn integer(&mut self, n: i64) -> NodeId {
        self.constant(small(n))
    }

    /// The rational value of a constant node.
    pub fn as_const(&self, id: NodeId) -> Option<&BigRational> {
        match self.node(id) {
            Node::Const(r) => Some(r),
            _ => None,
        }
    }

    /// `a + b`.
    pub fn add(&mut self, a: NodeId, b: NodeId) -> NodeId {
        if a == ZERO {
            return b;
        }
        if b == ZERO {
            return a;
        }
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            let s = x + y;
            return self.constant(s);
        }
        // a constant goes first, and two constants of a sum are combined
        let (a, b) = if self.as_const(b).is_some() {
            (b, a)
        } else {
            (a, b)
        };
        if let Some(ca) = self.as_const(a).cloned() {
            if let Node::Add(p, q) = self.node(b).clone() {
                if let Some(cp) = self.as_const(p) {
                    let s = &ca + cp;
                    let c = self.constant(s);
                    return self.add(c, q);
                }
            }
            return self.intern(Node::Add(a, b));
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        if a == b {
            let two = self.integer(2);
            return self.mul(two, a);
        }
        self.intern(Node::Add(a, b))
    }

    /// `a * b`.
    pub fn mul(&mut self, a: NodeId, b: NodeId) -> NodeId {
        if a == ZERO || b == ZERO {
            return ZERO;
        }
        if a == ONE {
            return b;
        }
        if b == ONE {
            return a;
        }
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            let p = x * y;
            return self.constant(p);
        }
        let (a, b) = if self.as_const(b).is_some() {
            (b, a)
        } else {
            (a, b)
        };
        if let Some(ca) = self.as_const(a).cloned() {
            if let Node::Mul(p, q) = self.node(b).clone() {
                if let Some(cp) = self.as_const(p) {
                    let s = &ca * cp;
                    let c = self.constant(s);
                    return self.mul(c, q);
                }
            }
            return self.intern(Node::Mul(a, b));
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        if a == b {
            return self.pow(a, 2);
        }
        self.intern(Node::Mul(a, b))
    }

    /// `-a`.
    pub fn neg(&mut self, a: NodeId) -> NodeId {
        let m1 = self.integer(-1);
        self.mul(m1, a)
    }

    /// `a - b`.
    pub fn sub(&mut self, a: NodeId, b: NodeId) -> NodeId {
        let nb = self.neg(b);
        self.add(a, nb)
    }

    /// `a / b`.
    pub fn div(&mut self, a: NodeId, b: NodeId) -> NodeId {
        let rb = self.pow(b, -1);
        self.mul(a, rb)
    }

    /// `a^n` for an integer `n`.
    pub fn pow(&mut self, a: NodeId, n: i32) -> NodeId {
        if n == 0 {
            return ONE;
        }
        if n == 1 {
            return a;
        }
        if let Some(x) = self.as_const(a) {
            if !(x.is_zero() && n < 0) {
                let p = num_traits::pow::Pow::pow(x, n);
                return self.constant(p);
            }
        }
        if let Node::Pow(b, m) = *self.node(a) {
            if let Some(k) = m.checked_mul(n) {
                return self.pow(b, k);
            }
        }
        self.intern(Node::Pow(a, n))
    }

    /// `sqrt(a)` (exact for the square of a rational constant).
    pub fn sqrt(&mut self, a: NodeId) -> NodeId {
        if let Some(x) = self.as_const(a) {
            if !x.is_negative() {
                let (n, d) = (x.numer().sqrt(), x.denom().sqrt());
                if &(&n * &n) == x.numer() && &(&d * &d) == x.denom() {
                    return self.constant(BigRational::new(n, d));
                }
            }
        }
        if let Node::Pow(b, 2) = *self.node(a) {
            // sqrt(b^2) = |b|: kept as a node unless b is a positive constant
            if self.as_const(b).is_some_and(|x| x.is_positive()) {
                return b;
            }
        }
        self.intern(Node::Sqrt(a))
    }

    /// `sin(a)` (`sin 0 = 0`).
    pub fn sin(&mut self, a: NodeId) -> NodeId {
        if a == ZERO {
            return ZERO;
        }
        self.intern(Node::Sin(a))
    }

    /// `cos(a)` (`cos 0 = 1`).
    pub fn cos(&mut self, a: NodeId) -> NodeId {
        if a == ZERO {
            return ONE;
        }
        self.intern(Node::Cos(a))
    }

    /// `asin(a)` (`asin 0 = 0`).
    pub fn asin(&mut self, a: NodeId) -> NodeId {
        if a == ZERO {
            return ZERO;
        }
        self.intern(Node::Asin(a))
    }

    /// `atan2(y, x)` (`atan2(0, x) = 0` for a positive constant `x`).
    pub fn atan2(&mut self, y: NodeId, x: NodeId) -> NodeId {
        if y == ZERO && self.as_const(x).is_some_and(|c| c.is_positive()) {
            return ZERO;
        }
        self.intern(Node::Atan2(y, x))
    }

    /// Another elementary function of `a`.
    pub fn func(&mut self, f: Func, a: NodeId) -> NodeId {
        match (f, a) {
            (Func::Exp | Func::Cosh, ZERO) => ONE,
            (Func::Ln, ONE) => ZERO,
            (
                Func::Tan
                | Func::Atan
                | Func::Sinh
                | Func::Tanh
                | Func::Asinh
                | Func::Atanh
                | Func::Cbrt,
                ZERO,
            ) => ZERO,
            _ => self.intern(Node::Func(f, a)),
        }
    }

    /// `a^b` for a real exponent (an integer constant `b` gives [`Graph::pow`],
    /// `1/2` gives [`Graph::sqrt`]).
    pub fn powf(&mut self, a: NodeId, b: NodeId) -> NodeId {
        if let Some(r) = self.as_const(b) {
            if r.is_integer() {
                if let Some(n) = r.to_integer().to_i32() {
                    return self.pow(a, n);
                }
            }
            if *r == BigRational::new(BigInt::from(1), BigInt::from(2)) {
                return self.sqrt(a);
            }
        }
        self.intern(Node::Powf(a, b))
    }

    /// `if a CMP b { c } else { d }` (decided when `a`, `b` are constants,
    /// or when both branches are the same node).
    pub fn select(&mut self, op: Cmp, a: NodeId, b: NodeId, c: NodeId, d: NodeId) -> NodeId {
        if c == d {
            return c;
        }
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            let holds = match op {
                Cmp::Lt => x < y,
                Cmp::Le => x <= y,
                Cmp::Gt => x > y,
                Cmp::Ge => x >= y,
                Cmp::Eq => x == y,
                Cmp::Ne => x != y,
            };
            return if holds { c } else { d };
        }
        self.intern(Node::Select(op, a, b, c, d))
    }

    /// The value of every node in `roots` with the symbols' values from
    /// `value` (by symbol index). Nodes are evaluated once each.
    pub fn eval_many(&self, roots: &[NodeId], value: &dyn Fn(u32) -> f64) -> Vec<f64> {
        let mut memo: Vec<Option<f64>> = vec![None; self.nodes.len()];
        roots
            .iter()
            .map(|r| self.eval_memo(*r, value, &mut memo))
            .collect()
    }

    /// The value of `root` ([`Graph::eval_many`]).
    pub fn eval(&self, root: NodeId, value: &dyn Fn(u32) -> f64) -> f64 {
        self.eval_many(&[root], value)[0]
    }

    fn eval_memo(&self, id: NodeId, value: &dyn Fn(u32) -> f64, memo: &mut [Option<f64>]) -> f64 {
        // iterative post-order, so deep graphs do not exhaust the stack
        let mut stack = vec![(id, false)];
        while let Some((n, ready)) = stack.pop() {
            if memo[n.0 as usize].is_some() {
                continue;
            }
            let kids = self.children(n);
            if !ready {
                stack.push((n, true));
                for k in kids.iter().flatten() {
                    if memo[k.0 as usize].is_none() {
                        stack.push((*k, false));
                    }
                }
                continue;
            }
            let v = |k: NodeId| memo[k.0 as usize].unwrap_or(f64::NAN);
            let x = match self.node(n) {
                Node::Const(r) => r.to_f64().unwrap_or(f64::NAN),
                Node::NonFinite(bits) => f64::from_bits(*bits),
                Node::Symbol(k) => value(*k),
                Node::Add(a, b) => v(*a) + v(*b),
                Node::Mul(a, b) => v(*a) * v(*b),
                Node::Pow(a, k) => v(*a).powi(*k),
                Node::Sqrt(a) => v(*a).sqrt(),
                Node::Sin(a) => v(*a).sin(),
                Node::Cos(a) => v(*a).cos(),
                Node::Asin(a) => v(*a).asin(),
                Node::Atan2(y, x) => v(*y).atan2(v(*x)),
                Node::Func(f, a) => f.eval(v(*a)),
                Node::Powf(a, b) => v(*a).powf(v(*b)),
                Node::Select(op, a, b, c, d) => {
                    if op.holds(v(*a), v(*b)) {
                        v(*c)
                    } else {
                        v(*d)
                    }
                }
            };
            memo[n.0 as usize] = Some(x);
        }
        memo[id.0 as usize].unwrap_or(f64::NAN)
    }

    /// The operands of a node (at most four).
    pub fn children(&self, id: NodeId) -> [Option<NodeId>; 4] {
        match self.node(id) {
            Node::Const(_) | Node::NonFinite(_) | Node::Symbol(_) => [None; 4],
            Node::Add(a, b) | Node::Mul(a, b) | Node::Atan2(a, b) | Node::Powf(a, b) => {
                [Some(*a), Some(*b), None, None]
            }
            Node::Pow(a, _)
            | Node::Sqrt(a)
            | Node::Sin(a)
            | Node::Cos(a)
            | Node::Asin(a)
            | Node::Func(_, a) => [Some(*a), None, None, None],
            Node::Select(_, a, b, c, d) => [Some(*a), Some(*b), Some(*c), Some(*d)],
        }
    }

    /// The derivative of `root` with respect to the symbol node `var`, by
    /// the chain rule on the graph (each node differentiated once, the
    /// results shared through `memo`; pass the same map for several roots
    /// and one variable). The derivative of a [`Node::Select`] is the
    /// selection of the derivatives (one-sided at the switch, as the numeric
    /// scalars' branches are).
    pub fn diff(
        &mut self,
        root: NodeId,
        var: NodeId,
        memo: &mut HashMap<NodeId, NodeId>,
    ) -> NodeId {
        // post-order over the nodes below root that are not yet known
        let mut order = Vec::new();
        let mut stack = vec![(root, false)];
        while let Some((n, ready)) = stack.pop() {
            if memo.contains_key(&n) {
                continue;
            }
            if ready {
                order.push(n);
                memo.insert(n, ZERO); // placeholder, replaced below in order
                continue;
            }
            stack.push((n, true));
            for k in self.children(n).iter().flatten() {
                if !memo.contains_key(k) {
                    stack.push((*k, false));
                }
            }
        }
        for n in order {
            let d = self.diff_node(n, var, memo);
            memo.insert(n, d);
        }
        memo[&root]
    }

    fn diff_node(&mut self, n: NodeId, var: NodeId, memo: &HashMap<NodeId, NodeId>) -> NodeId {
        let d = |k: NodeId| memo[&k];
        match self.node(n).clone() {
            Node::Const(_) | Node::NonFinite(_) => ZERO,
            Node::Symbol(_) => {
                if n == var {
                    ONE
                } else {
                    ZERO
                }
            }
            Node::Add(a, b) => self.add(d(a), d(b)),
            Node::Mul(a, b) => {
                let (da, db) = (d(a), d(b));
                let x = self.mul(da, b);
                let y = self.mul(a, db);
                self.add(x, y)
            }
            Node::Pow(a, k) => {
                let da = d(a);
                if da == ZERO {
                    return ZERO;
                }
                let c = self.integer(k as i64);
                let p = self.pow(a, k - 1);
                let cp = self.mul(c, p);
                self.mul(cp, da)
            }
            Node::Sqrt(a) => {
                let da = d(a);
                if da == ZERO {
                    return ZERO;
                }
                let half = self.constant(BigRational::new(1.into(), 2.into()));
                let r = self.pow(n, -1);
                let hr = self.mul(half, r);
                self.mul(hr, da)
            }
            Node::Sin(a) => {
                let da = d(a);
                if da == ZERO {
                    return ZERO;
                }
                let c = self.cos(a);
                self.mul(c, da)
            }
            Node::Cos(a) => {
                let da = d(a);
                if da == ZERO {
                    return ZERO;
                }
                let s = self.sin(a);
                let ns = self.neg(s);
                self.mul(ns, da)
            }
            Node::Asin(a) => {
                let da = d(a);
                if da == ZERO {
                    return ZERO;
                }
                let a2 = self.pow(a, 2);
                let one_minus = self.sub(ONE, a2);
                let s = self.sqrt(one_minus);
                self.div(da, s)
            }
            Node::Atan2(y, x) => {
                let (dy, dx) = (d(y), d(x));
                if dy == ZERO && dx == ZERO {
                    return ZERO;
                }
                let xdy = self.mul(x, dy);
                let ydx = self.mul(y, dx);
                let num = self.sub(xdy, ydx);
                let x2 = self.pow(x, 2);
                let y2 = self.pow(y, 2);
                let den = self.add(x2, y2);
                self.div(num, den)
            }
            Node::Func(f, a) => {
                let da = d(a);
                if da == ZERO {
                    return ZERO;
                }
                let slope = self.func_slope(f, a, n);
                self.mul(slope, da)
            }
            Node::Powf(a, b) => {
                let (da, db) = (d(a), d(b));
                if da == ZERO && db == ZERO {
                    return ZERO;
                }
                // a^b (b' ln a + b a' / a)
                let ln_a = self.func(Func::Ln, a);
                let t1 = self.mul(db, ln_a);
                let ba = self.div(b, a);
                let t2 = self.mul(ba, da);
                let s = self.add(t1, t2);
                self.mul(n, s)
            }
            Node::Select(op, a, b, c, e) => {
                let (dc, de) = (d(c), d(e));
                self.select(op, a, b, dc, de)
            }
        }
    }

    /// `f'(a)`, where `n` is the node `f(a)`.
    fn func_slope(&mut self, f: Func, a: NodeId, n: NodeId) -> NodeId {
        let a2 = self.pow(a, 2);
        match f {
            Func::Exp => n,
            Func::Ln => self.pow(a, -1),
            Func::Tan => {
                let n2 = self.pow(n, 2);
                self.add(ONE, n2)
            }
            Func::Acos => {
                let s = self.sub(ONE, a2);
                let r = self.sqrt(s);
                let inv = self.pow(r, -1);
                self.neg(inv)
            }
            Func::Atan => {
                let s = self.add(ONE, a2);
                self.pow(s, -1)
            }
            Func::Sinh => self.func(Func::Cosh, a),
            Func::Cosh => self.func(Func::Sinh, a),
            Func::Tanh => {
                let n2 = self.pow(n, 2);
                self.sub(ONE, n2)
            }
            Func::Asinh => {
                let s = self.add(a2, ONE);
                let r = self.sqrt(s);
                self.pow(r, -1)
            }
            Func::Acosh => {
                let s = self.sub(a2, ONE);
                let r = self.sqrt(s);
                self.pow(r, -1)
            }
            Func::Atanh => {
                let s = self.sub(ONE, a2);
                self.pow(s, -1)
            }
            Func::Cbrt => {
                let three = self.integer(3);
                let n2 = self.pow(n, 2);
                let t = self.mul(three, n2);
                self.pow(t, -1)
            }
        }
    }

    /// `root` with the symbols of `map` (by symbol index) replaced by the
    /// given nodes, rebuilt through the simplifying constructors; `memo`
    /// may be shared between roots for the same map.
    pub fn substitute(
        &mut self,
        root: NodeId,
        map: &HashMap<u32, NodeId>,
        memo: &mut HashMap<NodeId, NodeId>,
    ) -> NodeId {
        let mut order = Vec::new();
        let mut stack = vec![(root, false)];
        let mut seen = std::collections::HashSet::new();
        while let Some((n, ready)) = stack.pop() {
            if memo.contains_key(&n) {
                continue;
            }
            if ready {
                if seen.insert(n) {
                    order.push(n);
                }
                continue;
            }
            stack.push((n, true));
            for k in self.children(n).iter().flatten() {
                if !memo.contains_key(k) {
                    stack.push((*k, false));
                }
            }
        }
        for n in order {
            let s = |k: NodeId| memo[&k];
            let r = match self.node(n).clone() {
                Node::Const(_) | Node::NonFinite(_) => n,
                Node::Symbol(k) => map.get(&k).copied().unwrap_or(n),
                Node::Add(a, b) => self.add(s(a), s(b)),
                Node::Mul(a, b) => self.mul(s(a), s(b)),
                Node::Pow(a, k) => self.pow(s(a), k),
                Node::Sqrt(a) => self.sqrt(s(a)),
                Node::Sin(a) => self.sin(s(a)),
                Node::Cos(a) => self.cos(s(a)),
                Node::Asin(a) => self.asin(s(a)),
                Node::Atan2(y, x) => self.atan2(s(y), s(x)),
                Node::Func(f, a) => self.func(f, s(a)),
                Node::Powf(a, b) => self.powf(s(a), s(b)),
                Node::Select(op, a, b, c, d) => self.select(op, s(a), s(b), s(c), s(d)),
            };
            memo.insert(n, r);
        }
        memo[&root]
    }

    /// `root` in plain infix syntax (numbers, names, `+ - * / ^`,
    /// parentheses, function calls), as built (not simplified further).
    pub fn infix(&self, root: NodeId) -> String {
        let mut s = String::new();
        self.write_infix(root, 0, &mut s);
        s
    }

    // precedence: 0 sum, 1 product, 2 power operand
    fn write_infix(&self, id: NodeId, prec: u8, out: &mut String) {
        match self.node(id) {
            Node::Const(r) => {
                let neg = r.is_negative() || !r.is_integer();
                if neg && prec > 0 {
                    out.push('(');
                }
                if r.is_integer() {
                    let _ = write!(out, "{}", r.numer());
                } else {
                    let _ = write!(out, "{}/{}", r.numer(), r.denom());
                }
                if neg && prec > 0 {
                    out.push(')');
                }
            }
            Node::NonFinite(bits) => {
                let _ = write!(out, "{}", f64::from_bits(*bits));
            }
            Node::Symbol(k) => out.push_str(&self.names[*k as usize]),
            Node::Add(a, b) => {
                if prec > 0 {
                    out.push('(');
                }
                self.write_infix(*a, 0, out);
                out.push_str(" + ");
                self.write_infix(*b, 0, out);
                if prec > 0 {
                    out.push(')');
                }
            }
            Node::Mul(a, b) => {
                if prec > 1 {
                    out.push('(');
                }
                self.write_infix(*a, 1, out);
                out.push('*');
                self.write_infix(*b, 1, out);
                if prec > 1 {
                    out.push(')');
                }
            }
            Node::Pow(a, k) => {
                self.write_infix(*a, 2, out);
                if *k < 0 {
                    let _ = write!(out, "^({k})");
                } else {
                    let _ = write!(out, "^{k}");
                }
            }
            Node::Sqrt(a) => self.call("sqrt", &[*a], out),
            Node::Sin(a) => self.call("sin", &[*a], out),
            Node::Cos(a) => self.call("cos", &[*a], out),
            Node::Asin(a) => self.call("asin", &[*a], out),
            Node::Atan2(y, x) => self.call("atan2", &[*y, *x], out),
            Node::Func(f, a) => self.call(f.name(), &[*a], out),
            Node::Powf(a, b) => {
                self.write_infix(*a, 2, out);
                out.push('^');
                self.write_infix(*b, 2, out);
            }
            Node::Select(op, a, b, c, d) => {
                out.push_str("select(");
                self.write_infix(*a, 0, out);
                let _ = write!(out, " {} ", op.symbol());
                self.write_infix(*b, 0, out);
                out.push_str(", ");
                self.write_infix(*c, 0, out);
                out.push_str(", ");
                self.write_infix(*d, 0, out);
                out.push(')');
            }
        }
    }

    fn call(&self, name: &str, args: &[NodeId], out: &mut String) {
        out.push_str(name);
        out.push('(');
        for (k, a) in args.iter().enumerate() {
            if k > 0 {
                out.push_str(", ");
            }
            self.write_infix(*a, 0, out);
        }
        out.push(')');
    }
}
