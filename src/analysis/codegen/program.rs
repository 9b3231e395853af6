//! The straight-line program of a set of outputs: the nodes they need, in
//! topological order (a node's id is larger than its operands'), one
//! temporary per shared subexpression (the graph is hash-consed, so common
//! subexpressions are one node already), constants and arguments inlined,
//! and the patterns `a + (-1) b`, `a b^-1`, `b^2` printed as `a - b`, `a /
//! b`, `b * b`. Printed as C99 or Rust statements.

use super::trace::Argument;
use crate::model::symbolic::{Cmp, Func, Graph, Node, NodeId};
use num_traits::{Signed, ToPrimitive};

/// The language of the generated source.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Lang {
    /// C99 with `<math.h>` only.
    C,
    /// Rust with `core`/`std` only.
    Rust,
}

/// The statements computing some roots, and how to name each root after
/// them.
pub struct Program {
    /// One statement per line (no indentation).
    pub lines: Vec<String>,
    /// Number of temporaries.
    pub temporaries: usize,
}

/// A printer of nodes as operands of one language.
pub struct Printer<'a> {
    g: &'a Graph,
    args: &'a [Argument],
    lang: Lang,
}

/// A finite `f64` as a literal both languages read back exactly (shortest
/// round-trip form; `1e-5`, `2.0`).
pub fn literal(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

impl<'a> Printer<'a> {
    /// A printer over `g`, whose symbol `k` is the argument `args[k]`.
    pub fn new(g: &'a Graph, args: &'a [Argument], lang: Lang) -> Self {
        Self { g, args, lang }
    }

    fn constant(&self, id: NodeId) -> Option<f64> {
        self.g.as_const(id).map(|r| r.to_f64().unwrap_or(f64::NAN))
    }

    /// `Some((k, c))` when `id` is `k * c` with a negative constant `k`.
    fn negated_product(&self, id: NodeId) -> Option<(f64, NodeId)> {
        if let Node::Mul(a, b) = self.g.node(id) {
            if let Some(r) = self.g.as_const(*a) {
                if r.is_negative() {
                    return Some((-r.to_f64().unwrap_or(f64::NAN), *b));
                }
            }
        }
        None
    }

    /// `Some(c)` when `id` is `c^-1`.
    fn reciprocal(&self, id: NodeId) -> Option<NodeId> {
        match self.g.node(id) {
            Node::Pow(c, -1) => Some(*c),
            _ => None,
        }
    }

    /// The nodes the printed form of `id` refers to.
    fn refs(&self, id: NodeId) -> Vec<NodeId> {
        match self.g.node(id) {
            Node::Add(a, b) => {
                if let Some((_, c)) = self.negated_product(*b) {
                    vec![*a, c]
                } else if let Some((_, c)) = self.negated_product(*a) {
                    vec![*b, c]
                } else {
                    vec![*a, *b]
                }
            }
            Node::Mul(a, b) => {
                if self.constant(*a) == Some(-1.0) {
                    vec![*b]
                } else if let Some(c) = self.reciprocal(*b) {
                    vec![*a, c]
                } else if let Some(c) = self.reciprocal(*a) {
                    vec![*b, c]
                } else {
                    vec![*a, *b]
                }
            }
            _ => self.g.children(id).iter().flatten().copied().collect(),
        }
    }

    /// Whether `id` is printed inline (a constant or an argument).
    fn is_leaf(&self, id: NodeId) -> bool {
        matches!(
            self.g.node(id),
            Node::Const(_) | Node::NonFinite(_) | Node::Symbol(_)
        )
    }

    /// The operand naming `id`: a literal, an argument, or its temporary.
    pub fn operand(&self, id: NodeId) -> String {
        match self.g.node(id) {
            Node::Const(_) => {
                let x = self.constant(id).unwrap_or(f64::NAN);
                let s = literal(x);
                if x < 0.0 {
                    format!("({s})")
                } else {
                    s
                }
            }
            Node::NonFinite(bits) => {
                let x = f64::from_bits(*bits);
                match (self.lang, x.is_nan(), x > 0.0) {
                    (Lang::C, true, _) => "NAN".into(),
                    (Lang::C, false, true) => "INFINITY".into(),
                    (Lang::C, false, false) => "(-INFINITY)".into(),
                    (Lang::Rust, true, _) => "f64::NAN".into(),
                    (Lang::Rust, false, true) => "f64::INFINITY".into(),
                    (Lang::Rust, false, false) => "f64::NEG_INFINITY".into(),
                }
            }
            Node::Symbol(k) => match self.args[*k as usize] {
                Argument::Xdot(i) => format!("xdot[{i}]"),
                Argument::X(i) => format!("x[{i}]"),
                Argument::U(i) => format!("u[{i}]"),
                Argument::Rho => "rho".into(),
                Argument::Z(i) => format!("z[{i}]"),
                Argument::P(i) => format!("p[{i}]"),
            },
            _ => format!("t{}", id.0),
        }
    }

    /// [`Printer::operand`] without the parentheses of a negative literal
    /// (for a whole right-hand side or a branch).
    pub fn bare(&self, id: NodeId) -> String {
        let s = self.operand(id);
        match self.g.node(id) {
            Node::Const(_) if s.starts_with('(') => s[1..s.len() - 1].to_string(),
            _ => s,
        }
    }

    fn call(&self, c: &str, rust: &str, a: NodeId) -> String {
        match self.lang {
            Lang::C => format!("{c}({})", self.operand(a)),
            Lang::Rust => format!("f64::{rust}({})", self.operand(a)),
        }
    }

    fn cmp(op: Cmp) -> &'static str {
        match op {
            Cmp::Lt => "<",
            Cmp::Le => "<=",
            Cmp::Gt => ">",
            Cmp::Ge => ">=",
            Cmp::Eq => "==",
            Cmp::Ne => "!=",
        }
    }

    /// The expression computing the non-leaf node `id` from its operands.
    fn expression(&self, id: NodeId) -> String {
        let o = |n: NodeId| self.operand(n);
        let scaled = |k: f64, c: NodeId| {
            if k == 1.0 {
                o(c)
            } else {
                format!("{} * {}", literal(k), o(c))
            }
        };
        match self.g.node(id) {
            Node::Add(a, b) => {
                if let Some((k, c)) = self.negated_product(*b) {
                    format!("{} - {}", o(*a), scaled(k, c))
                } else if let Some((k, c)) = self.negated_product(*a) {
                    format!("{} - {}", o(*b), scaled(k, c))
                } else {
                    format!("{} + {}", o(*a), o(*b))
                }
            }
            Node::Mul(a, b) => {
                if self.constant(*a) == Some(-1.0) {
                    format!("-{}", o(*b))
                } else if let Some(c) = self.reciprocal(*b) {
                    format!("{} / {}", o(*a), o(c))
                } else if let Some(c) = self.reciprocal(*a) {
                    format!("{} / {}", o(*b), o(c))
                } else {
                    format!("{} * {}", o(*a), o(*b))
                }
            }
            Node::Pow(a, n) => {
                let x = o(*a);
                match (*n, self.lang) {
                    (2, _) => format!("{x} * {x}"),
                    (3, _) => format!("{x} * {x} * {x}"),
                    (-1, _) => format!("1.0 / {x}"),
                    (-2, _) => format!("1.0 / ({x} * {x})"),
                    (n, Lang::C) => format!("pow({x}, {n}.0)"),
                    (n, Lang::Rust) => format!("f64::powi({x}, {n})"),
                }
            }
            Node::Sqrt(a) => self.call("sqrt", "sqrt", *a),
            Node::Sin(a) => self.call("sin", "sin", *a),
            Node::Cos(a) => self.call("cos", "cos", *a),
            Node::Asin(a) => self.call("asin", "asin", *a),
            Node::Atan2(y, x) => match self.lang {
                Lang::C => format!("atan2({}, {})", o(*y), o(*x)),
                Lang::Rust => format!("f64::atan2({}, {})", o(*y), o(*x)),
            },
            Node::Func(f, a) => {
                let (c, r) = match f {
                    Func::Exp => ("exp", "exp"),
                    Func::Ln => ("log", "ln"),
                    Func::Tan => ("tan", "tan"),
                    Func::Acos => ("acos", "acos"),
                    Func::Atan => ("atan", "atan"),
                    Func::Sinh => ("sinh", "sinh"),
                    Func::Cosh => ("cosh", "cosh"),
                    Func::Tanh => ("tanh", "tanh"),
                    Func::Asinh => ("asinh", "asinh"),
                    Func::Acosh => ("acosh", "acosh"),
                    Func::Atanh => ("atanh", "atanh"),
                    Func::Cbrt => ("cbrt", "cbrt"),
                };
                self.call(c, r, *a)
            }
            Node::Powf(a, b) => match self.lang {
                Lang::C => format!("pow({}, {})", o(*a), o(*b)),
                Lang::Rust => format!("f64::powf({}, {})", o(*a), o(*b)),
            },
            Node::Select(op, a, b, c, d) => {
                let s = Self::cmp(*op);
                match self.lang {
                    Lang::C => format!("({} {s} {}) ? {} : {}", o(*a), o(*b), o(*c), o(*d)),
                    Lang::Rust => format!(
                        "if {} {s} {} {{ {} }} else {{ {} }}",
                        o(*a),
                        o(*b),
                        self.bare(*c),
                        self.bare(*d)
                    ),
                }
            }
            Node::Const(_) | Node::NonFinite(_) | Node::Symbol(_) => o(id),
        }
    }

    /// The statements that compute every node the `roots` need, in
    /// topological order, each once.
    pub fn program(&self, roots: &[NodeId]) -> Program {
        let n = self.g.len();
        let mut needed = vec![false; n];
        for r in roots {
            needed[r.0 as usize] = true;
        }
        for i in (0..n).rev() {
            if needed[i] && !self.is_leaf(NodeId(i as u32)) {
                for k in self.refs(NodeId(i as u32)) {
                    needed[k.0 as usize] = true;
                }
            }
        }
        let mut lines = Vec::new();
        for (i, _) in needed.iter().enumerate().filter(|(_, x)| **x) {
            let id = NodeId(i as u32);
            if self.is_leaf(id) {
                continue;
            }
            let e = self.expression(id);
            lines.push(match self.lang {
                Lang::C => format!("const double t{i} = {e};"),
                Lang::Rust => format!("let t{i} = {e};"),
            });
        }
        let temporaries = lines.len();
        Program { lines, temporaries }
    }
}
