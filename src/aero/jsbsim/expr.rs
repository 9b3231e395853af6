//! The expressions of a JSBSim model: every `<function>` of the
//! aerodynamics, every flight-control component read as a static map and
//! every engine's thrust are compiled into an [`Expr`] over the model's
//! properties, evaluated generically over the scalar.
//!
//! Comparisons, clips, switches and table segments go through
//! [`Scalar::select`] and [`Scalar::piecewise`], never a branch on the value
//! in code, so that the tracing scalar ([`crate::model::symbolic::Sym`])
//! records both sides and generated code is right on every branch. A
//! boolean is a scalar equal to 0 or 1, as in JSBSim.

use super::table::Table;
use crate::model::scalar::{atan2, lift, sin_cos, Scalar};
use crate::model::symbolic::Cmp;

/// The index of a property in [`super::PropertyTable`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PropId(pub u32);

impl PropId {
    /// The index as a `usize`.
    #[inline(always)]
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A function of one argument (FGFunction's unary elements).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unary {
    /// `abs`.
    Abs,
    /// `sin` (argument in rad).
    Sin,
    /// `cos` (argument in rad).
    Cos,
    /// `tan` (argument in rad).
    Tan,
    /// `asin` (rad).
    Asin,
    /// `acos` (rad).
    Acos,
    /// `atan` (rad).
    Atan,
    /// `exp`.
    Exp,
    /// `ln`, natural logarithm.
    Ln,
    /// `log2`.
    Log2,
    /// `log10`.
    Log10,
    /// `sqrt`.
    Sqrt,
    /// `toradians`: times pi/180.
    ToRadians,
    /// `todegrees`: times 180/pi.
    ToDegrees,
    /// `not`: 1 where the argument is 0, else 0.
    Not,
    /// `sign`: -1 below zero, else 1 (JSBSim's `sign`).
    Sign,
    /// `floor` (derivative zero).
    Floor,
    /// `ceil` (derivative zero).
    Ceil,
    /// `integer`: the integer part, towards zero (derivative zero).
    Integer,
}

/// An expression over the properties of a JSBSim model (JSBSim's units:
/// ft, lbf, slug, s, rad unless a property's name says otherwise).
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    /// A number (`<value>`, `<v>`, a number in place of a property).
    Const(f64),
    /// The value of a property (`<property>`, `<p>`).
    Prop(PropId),
    /// Minus the argument (a property written `-name`).
    Neg(Box<Expr>),
    /// `sum`: the sum of the arguments.
    Sum(Vec<Expr>),
    /// `product`: the product of the arguments.
    Product(Vec<Expr>),
    /// `difference`: the first argument less all the others.
    Difference(Vec<Expr>),
    /// `quotient`: the first argument over the second.
    Quotient(Box<Expr>, Box<Expr>),
    /// `pow`: the first argument to the power of the second.
    Pow(Box<Expr>, Box<Expr>),
    /// `atan2(y, x)` (rad), arguments in that order.
    Atan2(Box<Expr>, Box<Expr>),
    /// `mod`: `a - b trunc(a / b)` (C's `fmod`).
    Mod(Box<Expr>, Box<Expr>),
    /// A function of one argument.
    Unary(Unary, Box<Expr>),
    /// `min` of the arguments.
    Min(Vec<Expr>),
    /// `max` of the arguments.
    Max(Vec<Expr>),
    /// `avg`: the mean of the arguments.
    Avg(Vec<Expr>),
    /// A comparison `a op b`, 1 or 0 (`lt`, `le`, `gt`, `ge`, `eq`,
    /// `nq`).
    Compare(Cmp, Box<Expr>, Box<Expr>),
    /// `and`: 1 when every argument is nonzero.
    And(Vec<Expr>),
    /// `or`: 1 when any argument is nonzero.
    Or(Vec<Expr>),
    /// `ifthen(c, a, b)`: `a` where `c` is nonzero, else `b`.
    IfThen(Box<Expr>, Box<Expr>, Box<Expr>),
    /// `switch(i, a0, a1, ...)`: `a_k` for `k` the integer part of `i`
    /// (rounded to nearest, as JSBSim's `switch`), the last one beyond.
    Switch(Box<Expr>, Vec<Expr>),
    /// `clip(x, lo, hi)`: `x` clipped to `[lo, hi]` (a component's
    /// `<clipto>`).
    Clip(Box<Expr>, Box<Expr>, Box<Expr>),
    /// An interpolation table of one dimension or more.
    Table(Box<Table>),
}

/// `1` where `a op b`, else `0`.
#[inline]
fn test<D: Scalar>(a: D, b: D, op: Cmp) -> D {
    D::select(a - b, op, 0.0, || lift(1.0), || lift(0.0))
}

/// `|x|`, a select the tracer sees.
#[inline]
pub fn abs<D: Scalar>(x: D) -> D {
    D::select(x, Cmp::Lt, 0.0, || -x, || x)
}

/// `a` where `c` is nonzero, else `b`.
#[inline]
fn choose<D: Scalar>(c: D, a: impl FnOnce() -> D, b: impl FnOnce() -> D) -> D {
    D::select(c, Cmp::Ne, 0.0, a, b)
}

/// The smaller of `a`, `b` (`a` on a tie).
#[inline]
pub fn min2<D: Scalar>(a: D, b: D) -> D {
    D::select(a - b, Cmp::Le, 0.0, || a, || b)
}

/// The larger of `a`, `b` (`a` on a tie).
#[inline]
pub fn max2<D: Scalar>(a: D, b: D) -> D {
    D::select(a - b, Cmp::Ge, 0.0, || a, || b)
}

/// `x` clipped to `[lo, hi]` (JSBSim's order: first against the upper
/// bound, then the lower).
#[inline]
pub fn clip<D: Scalar>(x: D, lo: D, hi: D) -> D {
    let y = D::select(x - hi, Cmp::Gt, 0.0, || hi, || x);
    D::select(y - lo, Cmp::Lt, 0.0, || lo, || y)
}

impl Expr {
    /// Whether the expression rounds a value (`floor`, `ceil`, `integer`,
    /// `mod`): evaluated on its value, a constant to the symbolic tracer.
    pub fn rounds(&self) -> bool {
        let mut found = false;
        self.visit(&mut |e| {
            found |= matches!(
                e,
                Expr::Mod(..) | Expr::Unary(Unary::Floor | Unary::Ceil | Unary::Integer, _)
            )
        });
        found
    }

    /// Call `f` on this expression and every one inside it (a table's
    /// arguments too), parents before children.
    pub fn visit(&self, f: &mut impl FnMut(&Expr)) {
        f(self);
        self.for_each_child(&mut |c| c.visit(f));
    }

    /// Call `f` on each direct sub-expression (a table's arguments).
    fn for_each_child(&self, f: &mut impl FnMut(&Expr)) {
        match self {
            Expr::Const(_) | Expr::Prop(_) => {}
            Expr::Neg(a) | Expr::Unary(_, a) => f(a),
            Expr::Quotient(a, b)
            | Expr::Pow(a, b)
            | Expr::Atan2(a, b)
            | Expr::Mod(a, b)
            | Expr::Compare(_, a, b) => {
                f(a);
                f(b);
            }
            Expr::IfThen(a, b, c) | Expr::Clip(a, b, c) => {
                f(a);
                f(b);
                f(c);
            }
            Expr::Sum(v)
            | Expr::Product(v)
            | Expr::Difference(v)
            | Expr::Min(v)
            | Expr::Max(v)
            | Expr::Avg(v)
            | Expr::And(v)
            | Expr::Or(v) => v.iter().for_each(f),
            Expr::Switch(i, v) => {
                f(i);
                v.iter().for_each(f);
            }
            Expr::Table(t) => t.args.iter().for_each(f),
        }
    }

    /// Call `f` on each direct sub-expression (a table's arguments),
    /// mutable.
    pub fn for_each_child_mut(&mut self, f: &mut impl FnMut(&mut Expr)) {
        match self {
            Expr::Const(_) | Expr::Prop(_) => {}
            Expr::Neg(a) | Expr::Unary(_, a) => f(a),
            Expr::Quotient(a, b)
            | Expr::Pow(a, b)
            | Expr::Atan2(a, b)
            | Expr::Mod(a, b)
            | Expr::Compare(_, a, b) => {
                f(a);
                f(b);
            }
            Expr::IfThen(a, b, c) | Expr::Clip(a, b, c) => {
                f(a);
                f(b);
                f(c);
            }
            Expr::Sum(v)
            | Expr::Product(v)
            | Expr::Difference(v)
            | Expr::Min(v)
            | Expr::Max(v)
            | Expr::Avg(v)
            | Expr::And(v)
            | Expr::Or(v) => v.iter_mut().for_each(f),
            Expr::Switch(i, v) => {
                f(i);
                v.iter_mut().for_each(f);
            }
            Expr::Table(t) => t.args.iter_mut().for_each(f),
        }
    }

    /// The value of the expression, given the values of every property
    /// (indexed by [`PropId`]).
    pub fn eval<D: Scalar>(&self, vals: &[D]) -> D {
        match self {
            Expr::Const(c) => lift(*c),
            Expr::Prop(p) => vals[p.index()],
            Expr::Neg(a) => -a.eval(vals),
            Expr::Sum(args) => {
                let mut s: D = lift(0.0);
                for a in args {
                    s += a.eval(vals);
                }
                s
            }
            Expr::Product(args) => {
                let mut s: D = lift(1.0);
                for a in args {
                    s *= a.eval(vals);
                }
                s
            }
            Expr::Difference(args) => {
                let mut it = args.iter();
                let mut s = it.next().map_or(lift(0.0), |a| a.eval(vals));
                for a in it {
                    s -= a.eval(vals);
                }
                s
            }
            Expr::Quotient(a, b) => a.eval(vals) / b.eval(vals),
            Expr::Pow(a, b) => {
                let base = a.eval(vals);
                match **b {
                    Expr::Const(e) if e == e.trunc() && e.abs() <= 16.0 => base.powi(e as i32),
                    Expr::Const(e) => base.powf(e),
                    _ => base.powd(b.eval(vals)),
                }
            }
            Expr::Atan2(y, x) => atan2(y.eval(vals), x.eval(vals)),
            Expr::Mod(a, b) => {
                let (a, b) = (a.eval::<D>(vals), b.eval::<D>(vals));
                // trunc(a / b) has derivative zero: a constant of the value
                let q = (a.re() / b.re()).trunc();
                a - b * q
            }
            Expr::Unary(op, a) => unary(*op, a.eval(vals)),
            Expr::Min(args) => fold(args, vals, min2),
            Expr::Max(args) => fold(args, vals, max2),
            Expr::Avg(args) => {
                let n = args.len().max(1) as f64;
                let mut s: D = lift(0.0);
                for a in args {
                    s += a.eval(vals);
                }
                s / n
            }
            Expr::Compare(op, a, b) => test(a.eval(vals), b.eval(vals), *op),
            Expr::And(args) => {
                let mut s: D = lift(1.0);
                for a in args {
                    let v = a.eval(vals);
                    s = choose(v, || s, || lift(0.0));
                }
                s
            }
            Expr::Or(args) => {
                let mut s: D = lift(0.0);
                for a in args {
                    let v = a.eval(vals);
                    s = choose(v, || lift(1.0), || s);
                }
                s
            }
            Expr::IfThen(c, a, b) => {
                let c = c.eval::<D>(vals);
                choose(c, || a.eval(vals), || b.eval(vals))
            }
            Expr::Switch(i, args) => {
                let i = i.eval::<D>(vals);
                // select the k-th argument: index i rounded to nearest
                let n = args.len();
                let mut out = args.last().map_or(lift(0.0), |a| a.eval(vals));
                for k in (0..n.saturating_sub(1)).rev() {
                    let v = args[k].eval(vals);
                    out = D::select(i, Cmp::Lt, k as f64 + 0.5, || v, || out);
                }
                out
            }
            Expr::Clip(x, lo, hi) => clip(x.eval(vals), lo.eval(vals), hi.eval(vals)),
            Expr::Table(t) => t.eval(vals),
        }
    }

    /// Every property the expression reads, appended to `out`.
    pub fn reads(&self, out: &mut Vec<PropId>) {
        self.visit(&mut |e| {
            if let Expr::Prop(p) = e {
                out.push(*p);
            }
        });
    }

    /// The expression with every property renamed by `f` (used when
    /// properties are renumbered).
    pub fn map_props(&mut self, f: &impl Fn(PropId) -> PropId) {
        match self {
            Expr::Prop(p) => *p = f(*p),
            e => e.for_each_child_mut(&mut |c| c.map_props(f)),
        }
    }
}

/// Fold `f` over the values of `args` (the first argument's value for
/// one, 0 for none).
fn fold<D: Scalar>(args: &[Expr], vals: &[D], f: fn(D, D) -> D) -> D {
    let mut it = args.iter();
    let Some(first) = it.next() else {
        return lift(0.0);
    };
    let mut s = first.eval(vals);
    for a in it {
        s = f(s, a.eval(vals));
    }
    s
}

/// A function of one argument.
fn unary<D: Scalar>(op: Unary, x: D) -> D {
    match op {
        Unary::Abs => abs(x),
        Unary::Sin => sin_cos(x).0,
        Unary::Cos => sin_cos(x).1,
        Unary::Tan => x.tan(),
        Unary::Asin => crate::model::scalar::asin(x),
        Unary::Acos => x.acos(),
        Unary::Atan => x.atan(),
        Unary::Exp => x.exp(),
        Unary::Ln => x.ln(),
        Unary::Log2 => x.log2(),
        Unary::Log10 => x.log10(),
        Unary::Sqrt => x.sqrt(),
        Unary::ToRadians => x * (std::f64::consts::PI / 180.0),
        Unary::ToDegrees => x * (180.0 / std::f64::consts::PI),
        Unary::Not => D::select(x, Cmp::Eq, 0.0, || lift(1.0), || lift(0.0)),
        Unary::Sign => D::select(x, Cmp::Lt, 0.0, || lift(-1.0), || lift(1.0)),
        Unary::Floor => lift(x.re().floor()),
        Unary::Ceil => lift(x.re().ceil()),
        Unary::Integer => lift(x.re().trunc()),
    }
}
