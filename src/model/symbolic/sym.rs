//! [`Sym`], the tracing scalar, and [`Trace`], the context that owns its
//! graph.
//!
//! A `Sym` is a handle: the id of a node of the current thread's trace
//! graph and the node's value at the sample point (the numbers the
//! symbols were given). Arithmetic on handles adds nodes to that graph and
//! computes the sample value beside them, so the generic code runs as it
//! does on numbers, and where it branches (on `.re()`, a comparison) it
//! takes the branch of the sample; [`crate::model::scalar::Scalar::assume`]
//! records such a branch as a condition of the trace.

use super::graph::{Cmp, Func, Graph, NodeId, ONE, ZERO};
use num_dual::{DualNum, DualStruct, Mappable};
use num_traits::{FromPrimitive, Inv, Num, One, Signed, Zero};
use std::cell::RefCell;
use std::fmt;
use std::iter::{Product, Sum};
use std::marker::PhantomData;
use std::ops::{
    Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, RemAssign, Sub, SubAssign,
};

thread_local! {
    static CURRENT: RefCell<Option<(u32, Graph)>> = const { RefCell::new(None) };
    static GENERATION: RefCell<u32> = const { RefCell::new(0) };
}

/// A trace: owns the expression graph that [`Sym`] values of this thread
/// add to, from [`Trace::new`] until it is dropped or turned into its graph
/// ([`Trace::finish`]). One trace at a time per thread; it is not `Send`.
#[derive(Debug)]
pub struct Trace {
    generation: u32,
    _not_send: PhantomData<*const ()>,
}

/// A value of the tracing scalar: a node of the current [`Trace`] and its
/// value at the sample point.
///
/// # Panics
///
/// Arithmetic on a `Sym` panics when its trace has ended (the handle
/// outlived the [`Trace`] that made it), or on `%`, which is not defined
/// for the crate's scalars.
#[derive(Clone, Copy)]
pub struct Sym {
    id: NodeId,
    val: f64,
    generation: u32,
}

fn with_graph<R>(generation: u32, f: impl FnOnce(&mut Graph) -> R) -> R {
    CURRENT.with(|c| {
        let mut c = c.borrow_mut();
        match c.as_mut() {
            Some((g, graph)) if *g == generation => f(graph),
            _ => panic!(
                "flightlin::model::symbolic: a Sym was used after its Trace ended (or on another thread)"
            ),
        }
    })
}

fn current_generation() -> u32 {
    CURRENT.with(|c| match c.borrow().as_ref() {
        Some((g, _)) => *g,
        None => panic!("flightlin::model::symbolic: a Sym constant was made with no Trace active"),
    })
}

impl Trace {
    /// Start a trace on this thread. `None` when one is already active here
    /// (end it first).
    pub fn new() -> Option<Trace> {
        CURRENT.with(|c| {
            let mut c = c.borrow_mut();
            if c.is_some() {
                return None;
            }
            let generation = GENERATION.with(|g| {
                let mut g = g.borrow_mut();
                *g = g.wrapping_add(1);
                *g
            });
            *c = Some((generation, Graph::new()));
            Some(Trace {
                generation,
                _not_send: PhantomData,
            })
        })
    }

    /// Start a trace on this thread that adds to an existing graph (the
    /// same symbols and subexpressions are the same nodes). `None` when a
    /// trace is already active here.
    pub fn resume(graph: Graph) -> Option<Trace> {
        let t = Trace::new()?;
        CURRENT.with(|c| {
            if let Some((_, g)) = c.borrow_mut().as_mut() {
                *g = graph;
            }
        });
        Some(t)
    }

    /// A symbol named `name` with the sample value `sample`.
    pub fn symbol(&self, name: &str, sample: f64) -> Sym {
        let id = with_graph(self.generation, |g| g.symbol(name));
        Sym {
            id,
            val: sample,
            generation: self.generation,
        }
    }

    /// The exact constant `x`.
    pub fn constant(&self, x: f64) -> Sym {
        let id = with_graph(self.generation, |g| g.float(x));
        Sym {
            id,
            val: x,
            generation: self.generation,
        }
    }

    /// Work on the graph directly (build, differentiate, substitute).
    pub fn with_graph<R>(&self, f: impl FnOnce(&mut Graph) -> R) -> R {
        with_graph(self.generation, f)
    }

    /// End the trace and keep its graph.
    pub fn finish(self) -> Graph {
        let g = CURRENT.with(|c| c.borrow_mut().take());
        std::mem::forget(self);
        g.map(|(_, g)| g).unwrap_or_default()
    }
}

impl Drop for Trace {
    fn drop(&mut self) {
        CURRENT.with(|c| {
            let mut c = c.borrow_mut();
            if matches!(c.as_ref(), Some((g, _)) if *g == self.generation) {
                *c = None;
            }
        });
    }
}

impl Sym {
    /// The node of this value.
    pub fn id(&self) -> NodeId {
        self.id
    }

    /// The value at the sample point.
    pub fn sample(&self) -> f64 {
        self.val
    }

    fn unary(self, val: f64, f: impl FnOnce(&mut Graph, NodeId) -> NodeId) -> Sym {
        let id = with_graph(self.generation, |g| f(g, self.id));
        Sym {
            id,
            val,
            generation: self.generation,
        }
    }

    fn binary(self, o: Sym, val: f64, f: impl FnOnce(&mut Graph, NodeId, NodeId) -> NodeId) -> Sym {
        let id = with_graph(self.generation, |g| f(g, self.id, o.id));
        Sym {
            id,
            val,
            generation: self.generation,
        }
    }

    fn lift(&self, x: f64) -> Sym {
        let id = with_graph(self.generation, |g| g.float(x));
        Sym {
            id,
            val: x,
            generation: self.generation,
        }
    }

    fn konst(x: f64) -> Sym {
        let generation = current_generation();
        let id = if x == 0.0 {
            ZERO
        } else if x == 1.0 {
            ONE
        } else {
            with_graph(generation, |g| g.float(x))
        };
        Sym {
            id,
            val: x,
            generation,
        }
    }

    /// Record that `self op rhs` held at the sample (a branch of the generic
    /// code); the trace lists it among its conditions.
    pub fn record(&self, op: Cmp, rhs: f64) {
        let holds = op.holds(self.val, rhs);
        let op = if holds { op } else { op.negated() };
        with_graph(self.generation, |g| {
            let r = g.float(rhs);
            g.record(self.id, op, r);
        });
    }

    fn record_cmp(&self, o: &Sym, ord: Option<std::cmp::Ordering>) {
        use std::cmp::Ordering::*;
        let op = match ord {
            Some(Less) => Cmp::Lt,
            Some(Greater) => Cmp::Gt,
            Some(Equal) => Cmp::Eq,
            None => return,
        };
        with_graph(self.generation, |g| g.record(self.id, op, o.id));
    }

    /// `if lhs op rhs { a } else { b }` as a [`super::Node::Select`] (the
    /// sample value that of the branch the sample takes).
    pub fn select(lhs: Sym, op: Cmp, rhs: f64, a: Sym, b: Sym) -> Sym {
        let val = if op.holds(lhs.val, rhs) { a.val } else { b.val };
        let id = with_graph(lhs.generation, |g| {
            let r = g.float(rhs);
            g.select(op, lhs.id, r, a.id, b.id)
        });
        Sym {
            id,
            val,
            generation: lhs.generation,
        }
    }

    fn func(self, f: Func) -> Sym {
        self.unary(f.eval(self.val), |g, a| g.func(f, a))
    }
}

impl fmt::Debug for Sym {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Sym(#{} = {:e})", self.id.0, self.val)
    }
}

impl fmt::Display for Sym {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = CURRENT.with(|c| match c.borrow().as_ref() {
            Some((g, graph)) if *g == self.generation => graph.infix(self.id),
            _ => format!("#{}", self.id.0),
        });
        f.write_str(&s)
    }
}

/// Equal when the two are the same node of the same trace (structural
/// equality: the graph stores equal subexpressions once).
impl PartialEq for Sym {
    fn eq(&self, other: &Self) -> bool {
        self.generation == other.generation && self.id == other.id
    }
}

/// Ordered by the sample values; the comparison is recorded as a condition.
impl PartialOrd for Sym {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        let ord = self.val.partial_cmp(&other.val);
        self.record_cmp(other, ord);
        ord
    }
}

impl PartialEq<f64> for Sym {
    fn eq(&self, other: &f64) -> bool {
        with_graph(self.generation, |g| {
            g.as_const(self.id)
                .is_some_and(|c| Some(c) == super::graph::rational(*other).as_ref())
        })
    }
}

impl PartialOrd<f64> for Sym {
    fn partial_cmp(&self, other: &f64) -> Option<std::cmp::Ordering> {
        let ord = self.val.partial_cmp(other);
        let o = self.lift(*other);
        self.record_cmp(&o, ord);
        ord
    }
}

macro_rules! binop {
    ($tr:ident, $f:ident, $op:tt, $g:ident) => {
        impl $tr for Sym {
            type Output = Sym;
            fn $f(self, o: Sym) -> Sym {
                self.binary(o, self.val $op o.val, |g, a, b| g.$g(a, b))
            }
        }
        impl<'a> $tr<&'a Sym> for Sym {
            type Output = Sym;
            fn $f(self, o: &'a Sym) -> Sym {
                self $op *o
            }
        }
        impl $tr<f64> for Sym {
            type Output = Sym;
            fn $f(self, o: f64) -> Sym {
                let c = self.lift(o);
                self $op c
            }
        }
    };
}

binop!(Add, add, +, add);
binop!(Sub, sub, -, sub);
binop!(Mul, mul, *, mul);
binop!(Div, div, /, div);

macro_rules! assignop {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for Sym {
            fn $f(&mut self, o: Sym) {
                *self = *self $op o;
            }
        }
        impl $tr<f64> for Sym {
            fn $f(&mut self, o: f64) {
                *self = *self $op o;
            }
        }
    };
}

assignop!(AddAssign, add_assign, +);
assignop!(SubAssign, sub_assign, -);
assignop!(MulAssign, mul_assign, *);
assignop!(DivAssign, div_assign, /);

impl Rem for Sym {
    type Output = Sym;
    fn rem(self, _: Sym) -> Sym {
        panic!("flightlin::model::symbolic: % is not defined for the crate's scalars")
    }
}
impl<'a> Rem<&'a Sym> for Sym {
    type Output = Sym;
    fn rem(self, o: &'a Sym) -> Sym {
        self % *o
    }
}
impl Rem<f64> for Sym {
    type Output = Sym;
    fn rem(self, o: f64) -> Sym {
        let c = self.lift(o);
        self % c
    }
}
impl RemAssign for Sym {
    fn rem_assign(&mut self, o: Sym) {
        *self = *self % o;
    }
}
impl RemAssign<f64> for Sym {
    fn rem_assign(&mut self, o: f64) {
        *self = *self % o;
    }
}

impl Neg for Sym {
    type Output = Sym;
    fn neg(self) -> Sym {
        self.unary(-self.val, |g, a| g.neg(a))
    }
}

impl Zero for Sym {
    fn zero() -> Sym {
        Sym::konst(0.0)
    }
    fn is_zero(&self) -> bool {
        self.id == ZERO
    }
}

impl One for Sym {
    fn one() -> Sym {
        Sym::konst(1.0)
    }
}

impl Num for Sym {
    type FromStrRadixErr = num_traits::ParseFloatError;
    fn from_str_radix(s: &str, radix: u32) -> Result<Self, Self::FromStrRadixErr> {
        f64::from_str_radix(s, radix).map(Sym::konst)
    }
}

/// `abs` and `signum` are selections on the sign ([`Graph::select`]);
/// `abs_sub` is `max(a - b, 0)`.
impl Signed for Sym {
    fn abs(&self) -> Sym {
        let v = self.val.abs();
        self.unary(v, |g, a| {
            let na = g.neg(a);
            g.select(Cmp::Ge, a, ZERO, a, na)
        })
    }
    fn abs_sub(&self, other: &Sym) -> Sym {
        let d = *self - *other;
        let v = if d.val > 0.0 { d.val } else { 0.0 };
        d.unary(v, |g, a| g.select(Cmp::Gt, a, ZERO, a, ZERO))
    }
    fn signum(&self) -> Sym {
        let v = self.val.signum();
        self.unary(v, |g, a| {
            let m1 = g.integer(-1);
            g.select(Cmp::Ge, a, ZERO, ONE, m1)
        })
    }
    fn is_positive(&self) -> bool {
        self.record(Cmp::Gt, 0.0);
        self.val > 0.0
    }
    fn is_negative(&self) -> bool {
        self.record(Cmp::Lt, 0.0);
        self.val < 0.0
    }
}

impl Inv for Sym {
    type Output = Sym;
    fn inv(self) -> Sym {
        self.recip()
    }
}

impl Sum for Sym {
    fn sum<I: Iterator<Item = Sym>>(iter: I) -> Sym {
        iter.fold(Sym::zero(), |a, b| a + b)
    }
}

impl<'a> Sum<&'a Sym> for Sym {
    fn sum<I: Iterator<Item = &'a Sym>>(iter: I) -> Sym {
        iter.fold(Sym::zero(), |a, b| a + *b)
    }
}

impl Product for Sym {
    fn product<I: Iterator<Item = Sym>>(iter: I) -> Sym {
        iter.fold(Sym::one(), |a, b| a * b)
    }
}

impl<'a> Product<&'a Sym> for Sym {
    fn product<I: Iterator<Item = &'a Sym>>(iter: I) -> Sym {
        iter.fold(Sym::one(), |a, b| a * *b)
    }
}

impl FromPrimitive for Sym {
    fn from_i64(n: i64) -> Option<Sym> {
        Some(Sym::konst(n as f64))
    }
    fn from_u64(n: u64) -> Option<Sym> {
        Some(Sym::konst(n as f64))
    }
    fn from_f64(x: f64) -> Option<Sym> {
        Some(Sym::konst(x))
    }
}

impl From<f64> for Sym {
    fn from(x: f64) -> Sym {
        Sym::konst(x)
    }
}

impl DualStruct for Sym {
    type Real = f64;
    type Inner = f64;
    fn re(&self) -> f64 {
        self.val
    }
    fn from_inner(inner: &f64) -> Sym {
        Sym::konst(*inner)
    }
}

impl Mappable<Sym> for Sym {
    type Output<O> = O;
    fn map_dual<M: FnOnce(Sym) -> O, O>(self, f: M) -> O {
        f(self)
    }
}

impl DualNum for Sym {
    type Primitive = f64;
    /// Any order: the graph is differentiated symbolically.
    const NDERIV: usize = usize::MAX;
    type InnerDual = f64;

    fn from_re(re: f64) -> Sym {
        Sym::konst(re)
    }
    fn scale(self, factor: &f64) -> Sym {
        self * *factor
    }
    fn recip(&self) -> Sym {
        self.unary(self.val.recip(), |g, a| g.pow(a, -1))
    }
    fn powi(&self, n: i32) -> Sym {
        self.unary(self.val.powi(n), |g, a| g.pow(a, n))
    }
    fn powf(&self, n: f64) -> Sym {
        let v = self.val.powf(n);
        self.unary(v, |g, a| {
            let e = g.float(n);
            g.powf(a, e)
        })
    }
    fn sqrt(&self) -> Sym {
        self.unary(self.val.sqrt(), |g, a| g.sqrt(a))
    }
    fn cbrt(&self) -> Sym {
        self.func(Func::Cbrt)
    }
    fn exp(&self) -> Sym {
        self.func(Func::Exp)
    }
    fn exp2(&self) -> Sym {
        // 2^x = exp(x ln 2)
        let ln2 = self.lift(2.0).func(Func::Ln);
        (*self * ln2).func(Func::Exp)
    }
    fn exp_m1(&self) -> Sym {
        self.func(Func::Exp) - 1.0
    }
    fn ln(&self) -> Sym {
        self.func(Func::Ln)
    }
    fn log(&self, base: f64) -> Sym {
        self.func(Func::Ln) / self.lift(base).func(Func::Ln)
    }
    fn log2(&self) -> Sym {
        self.log(2.0)
    }
    fn log10(&self) -> Sym {
        self.log(10.0)
    }
    fn ln_1p(&self) -> Sym {
        (*self + 1.0).func(Func::Ln)
    }
    fn sin(&self) -> Sym {
        self.unary(self.val.sin(), |g, a| g.sin(a))
    }
    fn cos(&self) -> Sym {
        self.unary(self.val.cos(), |g, a| g.cos(a))
    }
    fn tan(&self) -> Sym {
        self.func(Func::Tan)
    }
    fn sin_cos(&self) -> (Sym, Sym) {
        (self.sin(), self.cos())
    }
    fn asin(&self) -> Sym {
        self.unary(self.val.asin(), |g, a| g.asin(a))
    }
    fn acos(&self) -> Sym {
        self.func(Func::Acos)
    }
    fn atan(&self) -> Sym {
        self.func(Func::Atan)
    }
    fn atan2(&self, other: Sym) -> Sym {
        self.binary(other, self.val.atan2(other.val), |g, y, x| g.atan2(y, x))
    }
    fn sinh(&self) -> Sym {
        self.func(Func::Sinh)
    }
    fn cosh(&self) -> Sym {
        self.func(Func::Cosh)
    }
    fn tanh(&self) -> Sym {
        self.func(Func::Tanh)
    }
    fn asinh(&self) -> Sym {
        self.func(Func::Asinh)
    }
    fn acosh(&self) -> Sym {
        self.func(Func::Acosh)
    }
    fn atanh(&self) -> Sym {
        self.func(Func::Atanh)
    }
    fn sph_j0(&self) -> Sym {
        // sin(x) / x
        self.sin() / *self
    }
    fn sph_j1(&self) -> Sym {
        // (sin x - x cos x) / x^2
        (self.sin() - *self * self.cos()) / self.powi(2)
    }
    fn sph_j2(&self) -> Sym {
        // ((3 - x^2) sin x - 3 x cos x) / x^3
        let x2 = self.powi(2);
        ((-x2 + 3.0) * self.sin() - *self * self.cos() * 3.0) / self.powi(3)
    }
}
