//! The expression syntax of hand files, parsed by a small recursive-descent
//! parser into an [`Expr`] tree, which is then
//!
//! * built into nodes of the symbolic derivation's graph
//!   ([`Expr::to_graph`]), for the exact decision in the normal form, and
//! * printed fully parenthesized for `exmex` ([`Expr::exmex_text`]), which
//!   evaluates it in `f64` for the random-point check (so exmex's own
//!   precedence, which applies a unary minus before `^`, never matters: both
//!   checks read the same tree).
//!
//! Syntax: decimal numbers (`2`, `0.5`, `.5`, `1e-3`, read as exact
//! rationals: `0.1` is `1/10`), names, `+ - * / ^`, parentheses and
//! function calls `f(x)`. The usual precedence: `^` binds tightest and to
//! the right (`-x^2 = -(x^2)`, `2^3^2 = 2^9`, `x^-1 = 1/x`), then `* /`,
//! then `+ -`, all left to right. The functions [`EXACT_FUNCTIONS`] (`sin
//! cos tan sqrt`) are in the normal form; the others of
//! [`OTHER_FUNCTIONS`] (`exp`, `ln`, `abs`, ...) are evaluated at the
//! random points only. Powers with an integer exponent (or a half-integer
//! one, through `sqrt`) are in the normal form; other exponents are
//! evaluated at the random points only.

use crate::model::symbolic::{Func, Graph, Node, NodeId};
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{Signed, ToPrimitive, Zero};

/// The functions of the exact normal form.
pub const EXACT_FUNCTIONS: [&str; 4] = ["sin", "cos", "tan", "sqrt"];

/// The other functions a hand expression may call: evaluated (by `exmex`)
/// at the random points only.
pub const OTHER_FUNCTIONS: [&str; 22] = [
    "abs", "signum", "asin", "acos", "atan", "sinh", "cosh", "tanh", "asinh", "acosh", "atanh",
    "floor", "round", "ceil", "trunc", "fract", "exp", "cbrt", "ln", "log", "log2", "log10",
];

/// A binary operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `^`
    Pow,
}

impl BinOp {
    fn symbol(self) -> char {
        match self {
            BinOp::Add => '+',
            BinOp::Sub => '-',
            BinOp::Mul => '*',
            BinOp::Div => '/',
            BinOp::Pow => '^',
        }
    }
}

/// A parsed hand expression.
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    /// A number, with its exact value.
    Number(BigRational),
    /// A name (a parameter, group, reference value or derivative).
    Name(String),
    /// `-a`.
    Neg(Box<Expr>),
    /// `a OP b`.
    Binary(BinOp, Box<Expr>, Box<Expr>),
    /// `f(a)`, `f` one of [`EXACT_FUNCTIONS`] or [`OTHER_FUNCTIONS`].
    Call(String, Box<Expr>),
}

/// Why an expression is outside the normal form (it is then checked at the
/// random points only).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutsideNormalForm(pub String);

/// The deepest nesting the parser accepts (parentheses, unary signs,
/// powers), so that a pathological input cannot exhaust the stack.
const MAX_DEPTH: usize = 200;

struct Parser<'a> {
    s: &'a [u8],
    pos: usize,
    depth: usize,
}

/// Parse `text`. The error says what is wrong and where (1-based column).
pub fn parse(text: &str) -> Result<Expr, String> {
    let mut p = Parser {
        s: text.as_bytes(),
        pos: 0,
        depth: 0,
    };
    p.skip_ws();
    if p.pos == p.s.len() {
        return Err("empty expression".into());
    }
    let e = p.sum()?;
    p.skip_ws();
    if p.pos < p.s.len() {
        return Err(p.unexpected("an operator (+ - * / ^) or the end"));
    }
    Ok(e)
}

impl Parser<'_> {
    fn skip_ws(&mut self) {
        while self.pos < self.s.len() && self.s[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
    }

    fn peek(&mut self) -> Option<u8> {
        self.skip_ws();
        self.s.get(self.pos).copied()
    }

    fn column(&self) -> usize {
        // the input is ASCII up to an unexpected byte; count characters
        String::from_utf8_lossy(&self.s[..self.pos.min(self.s.len())])
            .chars()
            .count()
            + 1
    }

    fn unexpected(&self, wanted: &str) -> String {
        match self.s.get(self.pos) {
            None => format!("expected {wanted} at the end (column {})", self.column()),
            Some(_) => {
                let rest = String::from_utf8_lossy(&self.s[self.pos..]);
                let c = rest.chars().next().unwrap_or('?');
                format!("expected {wanted} at column {}, found `{c}`", self.column())
            }
        }
    }

    fn enter(&mut self) -> Result<(), String> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(format!(
                "nested more than {MAX_DEPTH} deep at column {}",
                self.column()
            ));
        }
        Ok(())
    }

    // sum := product (('+' | '-') product)*
    fn sum(&mut self) -> Result<Expr, String> {
        let mut e = self.product()?;
        while let Some(c @ (b'+' | b'-')) = self.peek() {
            self.pos += 1;
            let r = self.product()?;
            let op = if c == b'+' { BinOp::Add } else { BinOp::Sub };
            e = Expr::Binary(op, Box::new(e), Box::new(r));
        }
        Ok(e)
    }

    // product := unary (('*' | '/') unary)*
    fn product(&mut self) -> Result<Expr, String> {
        let mut e = self.unary()?;
        while let Some(c @ (b'*' | b'/')) = self.peek() {
            self.pos += 1;
            let r = self.unary()?;
            let op = if c == b'*' { BinOp::Mul } else { BinOp::Div };
            e = Expr::Binary(op, Box::new(e), Box::new(r));
        }
        Ok(e)
    }

    // unary := ('-' | '+') unary | power
    fn unary(&mut self) -> Result<Expr, String> {
        self.enter()?;
        let e = match self.peek() {
            Some(b'-') => {
                self.pos += 1;
                Expr::Neg(Box::new(self.unary()?))
            }
            Some(b'+') => {
                self.pos += 1;
                self.unary()?
            }
            _ => self.power()?,
        };
        self.depth -= 1;
        Ok(e)
    }

    // power := primary ('^' unary)?   (right-associative, the exponent may
    // carry a sign: x^-1)
    fn power(&mut self) -> Result<Expr, String> {
        let base = self.primary()?;
        if self.peek() == Some(b'^') {
            self.pos += 1;
            let exp = self.unary()?;
            return Ok(Expr::Binary(BinOp::Pow, Box::new(base), Box::new(exp)));
        }
        Ok(base)
    }

    // primary := number | name | name '(' sum ')' | '(' sum ')'
    fn primary(&mut self) -> Result<Expr, String> {
        match self.peek() {
            Some(b'(') => {
                self.pos += 1;
                self.enter()?;
                let e = self.sum()?;
                self.depth -= 1;
                if self.peek() != Some(b')') {
                    return Err(self.unexpected("`)`"));
                }
                self.pos += 1;
                Ok(e)
            }
            Some(c) if c.is_ascii_digit() || c == b'.' => self.number(),
            Some(c) if c.is_ascii_alphabetic() || c == b'_' => {
                let start = self.pos;
                while self.pos < self.s.len()
                    && (self.s[self.pos].is_ascii_alphanumeric() || self.s[self.pos] == b'_')
                {
                    self.pos += 1;
                }
                let name = String::from_utf8_lossy(&self.s[start..self.pos]).into_owned();
                let is_function = EXACT_FUNCTIONS.contains(&name.as_str())
                    || OTHER_FUNCTIONS.contains(&name.as_str());
                if self.peek() == Some(b'(') {
                    if !is_function {
                        let near = crate::text::suggest(
                            &name,
                            EXACT_FUNCTIONS
                                .iter()
                                .chain(OTHER_FUNCTIONS.iter())
                                .copied(),
                        )
                        .map(|s| format!(" (did you mean `{s}`?)"))
                        .unwrap_or_default();
                        return Err(format!(
                            "unknown function `{name}`{near}; the functions are {} (decided exactly) and {} (checked at random points only)",
                            EXACT_FUNCTIONS.join(", "),
                            OTHER_FUNCTIONS.join(", ")
                        ));
                    }
                    self.pos += 1;
                    self.enter()?;
                    let arg = self.sum()?;
                    self.depth -= 1;
                    if self.peek() != Some(b')') {
                        return Err(self.unexpected(&format!("`)` closing `{name}(`")));
                    }
                    self.pos += 1;
                    return Ok(Expr::Call(name, Box::new(arg)));
                }
                if is_function {
                    return Err(format!(
                        "`{name}` is a function: write {name}(...) (column {})",
                        self.column()
                    ));
                }
                Ok(Expr::Name(name))
            }
            _ => Err(self.unexpected("a number, a name or `(`")),
        }
    }

    // number := digits ['.' digits] [('e' | 'E') ['+' | '-'] digits], or
    // '.' digits ...
    fn number(&mut self) -> Result<Expr, String> {
        let digits = |p: &mut Self| -> String {
            let start = p.pos;
            while p.pos < p.s.len() && p.s[p.pos].is_ascii_digit() {
                p.pos += 1;
            }
            String::from_utf8_lossy(&p.s[start..p.pos]).into_owned()
        };
        let int = digits(self);
        let mut frac = String::new();
        if self.s.get(self.pos) == Some(&b'.') {
            self.pos += 1;
            frac = digits(self);
        }
        if int.is_empty() && frac.is_empty() {
            return Err(self.unexpected("a digit"));
        }
        let mut exp: i64 = 0;
        if matches!(self.s.get(self.pos), Some(b'e' | b'E')) {
            // an exponent only when digits follow (else `2e` is `2` then a name)
            let save = self.pos;
            self.pos += 1;
            let neg = match self.s.get(self.pos) {
                Some(b'-') => {
                    self.pos += 1;
                    true
                }
                Some(b'+') => {
                    self.pos += 1;
                    false
                }
                _ => false,
            };
            let e = digits(self);
            if e.is_empty() {
                self.pos = save;
            } else {
                let e: i64 =
                    e.parse().ok().filter(|e: &i64| *e <= 400).ok_or_else(|| {
                        format!("exponent out of range at column {}", self.column())
                    })?;
                exp = if neg { -e } else { e };
            }
        }
        let mantissa: BigInt = format!("{int}{frac}")
            .parse()
            .unwrap_or_else(|_| BigInt::zero());
        let ten = BigInt::from(10);
        let shift = exp - frac.len() as i64;
        let r = if shift >= 0 {
            BigRational::from_integer(mantissa * num_traits::pow(ten, shift as usize))
        } else {
            BigRational::new(mantissa, num_traits::pow(ten, (-shift) as usize))
        };
        Ok(Expr::Number(r))
    }
}

/// The exact value of a constant expression (numbers and arithmetic only;
/// `None` otherwise or on a division by zero).
fn constant_value(e: &Expr) -> Option<BigRational> {
    match e {
        Expr::Number(r) => Some(r.clone()),
        Expr::Name(_) | Expr::Call(..) => None,
        Expr::Neg(a) => Some(-constant_value(a)?),
        Expr::Binary(op, a, b) => {
            let (x, y) = (constant_value(a)?, constant_value(b)?);
            Some(match op {
                BinOp::Add => x + y,
                BinOp::Sub => x - y,
                BinOp::Mul => x * y,
                BinOp::Div => {
                    if y.is_zero() {
                        return None;
                    }
                    x / y
                }
                BinOp::Pow => {
                    if !y.is_integer() {
                        return None;
                    }
                    let n = y.to_integer().to_i32().filter(|n| n.abs() <= 64)?;
                    if x.is_zero() && n < 0 {
                        return None;
                    }
                    num_traits::pow::Pow::pow(&x, n)
                }
            })
        }
    }
}

impl Expr {
    /// The names the expression uses, in order of first appearance.
    pub fn names(&self) -> Vec<&str> {
        let mut out: Vec<&str> = Vec::new();
        let mut stack = vec![self];
        while let Some(e) = stack.pop() {
            match e {
                Expr::Number(_) => {}
                Expr::Name(n) => {
                    if !out.contains(&n.as_str()) {
                        out.push(n);
                    }
                }
                Expr::Neg(a) | Expr::Call(_, a) => stack.push(a),
                Expr::Binary(_, a, b) => {
                    stack.push(b);
                    stack.push(a);
                }
            }
        }
        out
    }

    /// The expression fully parenthesized in exmex's syntax (numbers as
    /// exact quotients of integers), so that exmex evaluates this tree.
    pub fn exmex_text(&self) -> String {
        match self {
            Expr::Number(r) => {
                if r.is_integer() {
                    format!("{}", r.numer())
                } else {
                    format!("({}/{})", r.numer(), r.denom())
                }
            }
            Expr::Name(n) => n.clone(),
            Expr::Neg(a) => format!("(-({}))", a.exmex_text()),
            Expr::Binary(op, a, b) => {
                format!("(({}){}({}))", a.exmex_text(), op.symbol(), b.exmex_text())
            }
            Expr::Call(f, a) => format!("{f}({})", a.exmex_text()),
        }
    }

    /// The expression as a node of `g`: the same symbols and functions are
    /// the same nodes as in the derivation built in `g`. `sin(-x)` becomes
    /// `-sin(x)`, `cos(-x)` becomes `cos(x)`, `tan(-x)` becomes `-tan(x)`.
    /// An error names what is outside the normal form.
    pub fn to_graph(&self, g: &mut Graph) -> Result<NodeId, OutsideNormalForm> {
        Ok(match self {
            Expr::Number(r) => g.constant(r.clone()),
            Expr::Name(n) => g.symbol(n),
            Expr::Neg(a) => {
                let a = a.to_graph(g)?;
                g.neg(a)
            }
            Expr::Binary(BinOp::Pow, a, b) => {
                let base = a.to_graph(g)?;
                let Some(k) = constant_value(b) else {
                    return Err(OutsideNormalForm(
                        "a power whose exponent is not a number".into(),
                    ));
                };
                let two = BigInt::from(2);
                if k.is_integer() {
                    let n = k
                        .to_integer()
                        .to_i32()
                        .filter(|n| n.abs() <= 64)
                        .ok_or_else(|| {
                            OutsideNormalForm(format!("the power ^{k} (exponent too large)"))
                        })?;
                    g.pow(base, n)
                } else if k.denom() == &two {
                    let n = k
                        .numer()
                        .to_i32()
                        .filter(|n| n.abs() <= 129)
                        .ok_or_else(|| {
                            OutsideNormalForm(format!("the power ^({k}) (exponent too large)"))
                        })?;
                    let s = g.sqrt(base);
                    g.pow(s, n)
                } else {
                    return Err(OutsideNormalForm(format!(
                        "the power ^({k}) (neither an integer nor a half-integer exponent)"
                    )));
                }
            }
            Expr::Binary(op, a, b) => {
                let (x, y) = (a.to_graph(g)?, b.to_graph(g)?);
                match op {
                    BinOp::Add => g.add(x, y),
                    BinOp::Sub => g.sub(x, y),
                    BinOp::Mul => g.mul(x, y),
                    _ => g.div(x, y),
                }
            }
            Expr::Call(f, a) => {
                let x = a.to_graph(g)?;
                let (neg, x) = split_sign(g, x);
                match f.as_str() {
                    "sin" => {
                        let s = g.sin(x);
                        if neg {
                            g.neg(s)
                        } else {
                            s
                        }
                    }
                    "cos" => g.cos(x),
                    "tan" => {
                        let t = g.func(Func::Tan, x);
                        if neg {
                            g.neg(t)
                        } else {
                            t
                        }
                    }
                    "sqrt" => {
                        let x = if neg { g.neg(x) } else { x };
                        g.sqrt(x)
                    }
                    other => {
                        return Err(OutsideNormalForm(format!("the function `{other}`")));
                    }
                }
            }
        })
    }
}

/// `x` as `(negative, |x|)` when it is a negative constant or a negative
/// constant times a factor; `(false, x)` otherwise.
fn split_sign(g: &mut Graph, x: NodeId) -> (bool, NodeId) {
    match g.node(x).clone() {
        Node::Const(r) if r.is_negative() => (true, g.constant(-r)),
        Node::Mul(a, b) => match g.as_const(a).cloned() {
            Some(c) if c.is_negative() => {
                let c = g.constant(-c);
                (true, g.mul(c, b))
            }
            _ => (false, x),
        },
        _ => (false, x),
    }
}

/// The number `x` (from a TOML number) as the exact decimal it reads as:
/// the shortest decimal that gives back `x`, so `0.1` is `1/10`.
pub fn decimal(x: f64) -> Option<BigRational> {
    if !x.is_finite() {
        return None;
    }
    match parse(&format!("{:e}", x.abs())) {
        Ok(Expr::Number(r)) => Some(if x < 0.0 { -r } else { r }),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    #[test]
    fn precedence_and_numbers() {
        let e = parse("-x^2").unwrap();
        assert_eq!(e.exmex_text(), "(-(((x)^(2))))");
        let e = parse("2^3^2").unwrap();
        assert_eq!(e.exmex_text(), "((2)^(((3)^(2))))");
        let e = parse("a - b - c").unwrap();
        assert_eq!(e.exmex_text(), "((((a)-(b)))-(c))");
        let e = parse("a/b*c").unwrap();
        assert_eq!(e.exmex_text(), "((((a)/(b)))*(c))");
        assert_eq!(parse("0.1").unwrap(), Expr::Number(q(1, 10)));
        assert_eq!(parse(".5").unwrap(), Expr::Number(q(1, 2)));
        assert_eq!(parse("1.5e-3").unwrap(), Expr::Number(q(3, 2000)));
        assert_eq!(parse("2E2").unwrap(), Expr::Number(q(200, 1)));
        assert_eq!(decimal(0.1), Some(q(1, 10)));
        assert_eq!(decimal(-2.5e-7), Some(q(-1, 4_000_000)));
    }

    #[test]
    fn errors_say_where() {
        assert!(parse("m1 * ").unwrap_err().contains("at the end"));
        assert!(parse("(m1").unwrap_err().contains("`)`"));
        assert!(parse("m1 m1").unwrap_err().contains("column 4"));
        assert!(parse("sinn(x)").unwrap_err().contains("did you mean `sin`"));
        assert!(parse("sin + 1").unwrap_err().contains("is a function"));
        assert!(parse("").is_err());
        let deep = "(".repeat(300) + "1" + &")".repeat(300);
        assert!(parse(&deep).unwrap_err().contains("nested"));
    }

    #[test]
    fn names_in_order() {
        let e = parse("-c1*CZ_q - m1*U0/sqrt(U0^2 + W0^2)").unwrap();
        assert_eq!(e.names(), vec!["c1", "CZ_q", "m1", "U0", "W0"]);
    }
}
