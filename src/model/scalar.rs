//! The one scalar bound of the crate.
//!
//! Every function of the equations of motion is generic over a type `D:
//! Scalar`. `f64` is a `Scalar`, and so are the dual numbers of `num-dual`
//! (`Dual64`, `DualSVec64<N>`, `HyperDualVec64<M, N>`, `Dual2Vec64<N>`) and the
//! crate's own [`crate::model::jet::Jet64`] (built with `num-dual`'s macros), so the
//! same code gives values, exact first derivatives and exact second
//! derivatives. This is the only file that names `num-dual`'s bounds (and
//! `jet` the only one that implements them): when `num-dual` changes its
//! trait (as 0.15 did, to `DualNum<Primitive = f64>`), only these two files
//! have to follow.
//!
//! Comparisons between dual numbers look only at the real part, so a branch
//! (a table segment, a `max`, an `abs` at zero) yields a one-sided derivative.

use crate::model::symbolic::{Cmp, Sym};
use nalgebra::{Const, SMatrix, SVector};
use num_dual::{Derivative, DualNum, DualSVec64};

/// A real number, a dual number over `f64`, or the tracing scalar
/// [`crate::model::symbolic::Sym`]: the scalar of every model function.
///
/// Implemented once per scalar type (`f64`, `num-dual`'s `Dual`,
/// `DualVec`, `Dual2`, `Dual2Vec`, `Dual3`, `HyperDual`, `HyperDualVec`,
/// `HyperHyperDual`, the crate's [`crate::model::jet::Jet`], and `Sym`); a
/// new scalar type adds its own `impl Scalar for T {}` (the defaults are
/// those of a number).
pub trait Scalar: DualNum<Primitive = f64> + Copy + nalgebra::Scalar {
    /// True for a tracing scalar: the functions of this module ([`sin_cos`],
    /// [`atan2`], [`asin`]) then call the scalar's own function, so that
    /// the function is recorded, instead of taking the value from `libm`
    /// or a shortcut at zero. A constant: the numeric paths compile as if
    /// the check were not there.
    const TRACED: bool = false;

    /// Note that the generic code relied on `self op rhs` for the value at
    /// hand (a branch on `.re()`): nothing for a number; a tracing scalar
    /// records it as a condition of its formulas (e.g. `cos(theta0) != 0`).
    #[inline(always)]
    fn assume(&self, op: Cmp, rhs: f64) {
        let _ = (op, rhs);
    }

    /// A piecewise choice, `if lhs op rhs { then() } else { other() }`: a
    /// number takes the branch of its value (one closure runs, so this is
    /// the plain `if` on `.re()`); a tracing scalar runs both and records a
    /// selection ([`crate::model::symbolic::Node::Select`]), so that its
    /// formula is right on both sides of the switch, not only on the side
    /// of the sample. For table segments and out-of-range policies, the
    /// layers of an atmosphere.
    #[inline(always)]
    fn select(
        lhs: Self,
        op: Cmp,
        rhs: f64,
        then: impl FnOnce() -> Self,
        other: impl FnOnce() -> Self,
    ) -> Self {
        if op.holds(lhs.re(), rhs) {
            then()
        } else {
            other()
        }
    }

    /// A function defined piece by piece over the segments `[x_i, x_{i+1}]`
    /// of the breakpoints `x` (`breakpoints`: at least two, strictly
    /// increasing, neither checked here, in the unit of `arg`, rad for an
    /// angle): `piece(i)` on segment `i`, `0 <= i <= x.len() - 2`, chosen by
    /// `arg`. Segment `i` is the largest `i` with `arg >= x_i`, or 0 when
    /// there is none: the segment above at an interior breakpoint, the last
    /// segment at and beyond the upper end, segment 0 below the lower end
    /// and for a NaN `arg`. For the interpolation tables of the build-up
    /// (linear and bilinear pieces, extrapolated outside by the end
    /// segments); the tables check their breakpoints when built.
    ///
    /// A number finds its segment by a binary search on its value and runs
    /// `piece` once (so a derivative at a breakpoint is one-sided: from the
    /// segment above, at the upper end from below); a tracing scalar runs
    /// `piece` for every segment and records the chain of selections
    /// `select(arg >= x_{n-2}, piece(n-2), select(arg >= x_{n-3}, ...,
    /// select(arg >= x_1, piece(1), piece(0))))` (`n = x.len()`), so that its
    /// formula is right on every segment, not only on the sample's.
    #[inline(always)]
    fn piecewise(arg: Self, breakpoints: &[f64], mut piece: impl FnMut(usize) -> Self) -> Self {
        piece(segment(breakpoints, arg.re()))
    }
}

/// The segment `i` of [`Scalar::piecewise`] for the value `xr`: the number
/// of breakpoints at or below `xr`, less one, within `0..=x.len() - 2`.
#[inline(always)]
fn segment(x: &[f64], xr: f64) -> usize {
    let k = x.partition_point(|&b| b <= xr);
    k.saturating_sub(1).min(x.len() - 2)
}

impl Scalar for f64 {}
impl Scalar for num_dual::Dual<f64> {}
impl Scalar for num_dual::Dual2<f64> {}
impl Scalar for num_dual::Dual3<f64> {}
impl Scalar for num_dual::HyperDual<f64> {}
impl Scalar for num_dual::HyperHyperDual<f64> {}
impl<const N: usize> Scalar for num_dual::DualVec<f64, Const<N>> {}
impl<const N: usize> Scalar for num_dual::Dual2Vec<f64, Const<N>> {}
impl<const M: usize, const N: usize> Scalar for num_dual::HyperDualVec<f64, Const<M>, Const<N>> {}
impl<const N: usize> Scalar for crate::model::jet::Jet<f64, Const<N>> {}

impl Scalar for Sym {
    const TRACED: bool = true;

    fn assume(&self, op: Cmp, rhs: f64) {
        self.record(op, rhs);
    }

    fn select(
        lhs: Self,
        op: Cmp,
        rhs: f64,
        then: impl FnOnce() -> Self,
        other: impl FnOnce() -> Self,
    ) -> Self {
        Sym::select(lhs, op, rhs, then(), other())
    }

    fn piecewise(arg: Self, breakpoints: &[f64], mut piece: impl FnMut(usize) -> Self) -> Self {
        let last = breakpoints.len().saturating_sub(2);
        let mut f = piece(0);
        for (i, &x) in breakpoints.iter().enumerate().take(last + 1).skip(1) {
            f = Sym::select(arg, Cmp::Ge, x, piece(i), f);
        }
        f
    }
}

/// Lift an `f64` constant into the scalar `D` (derivative part zero).
#[inline(always)]
pub fn lift<D: Scalar>(x: f64) -> D {
    D::from(x)
}

/// The real (value) part of a scalar, dropping any derivative part.
#[inline(always)]
pub fn re<D: Scalar>(x: D) -> f64 {
    x.re()
}

/// `(sin x, cos x)`. For scalars with at most first derivatives (`f64`,
/// `num-dual`'s `Dual64`/`DualVec`, [`crate::model::jet::Jet`]) the values come
/// from the pure-Rust `libm` crate (musl's kernels, error below 1 ulp), and
/// the derivative part is the exact chain rule, `d sin = cos dx`, `d cos =
/// -sin dx`; scalars with second derivatives take `x.sin_cos()`. The
/// reason is speed: glibc's `sincos` saves and restores the rounding mode
/// around every call (`stmxcsr`/`ldmxcsr`), which made it 12 ns against
/// libm's 5.4 ns on an AMD EPYC (Zen 3).
///
/// At `x` exactly zero (a wings-level bank angle, a zero sideslip) there
/// is no call at all: `sin 0 = 0` with derivative `cos 0 = 1` times that of
/// `x`, which is `x` itself, and `cos 0 = 1` with derivative `-sin 0` times
/// that of `x`, which is `x * (-x_re) + 1` (`-sin(+-0)` is `-+0`: the signs
/// of the zeros match too).
#[inline(always)]
pub fn sin_cos<D: Scalar>(x: D) -> (D, D) {
    if D::NDERIV <= 1 && !D::TRACED {
        let r = x.re();
        if r == 0.0 {
            return (x, x * (-r) + 1.0);
        }
        let (s, c) = libm::sincos(r);
        first_order2(x, r, (s, c), c, -s)
    } else {
        x.sin_cos()
    }
}

/// `atan2(y, x)` (rad, in `[-pi, pi]`), with the value from `libm` for
/// first-order scalars (see [`sin_cos`]) and the exact derivative `(x dy -
/// y dx) / (x^2 + y^2)`. At `y = +-0`, `x > 0` it is `y / x` (value `+-0`
/// with the sign of `y`, derivative `dy / x`). Where that derivative
/// factor is not finite (`(x, y)` at or within about 1e-154 of the origin,
/// or a non-finite argument), and for scalars with second derivatives, it
/// is `y.atan2(x)` itself (`num-dual`'s, whose value stays finite there).
#[inline(always)]
pub fn atan2<D: Scalar>(y: D, x: D) -> D {
    if D::NDERIV <= 1 && !D::TRACED {
        let (yr, xr) = (y.re(), x.re());
        if D::NDERIV == 0 {
            return D::from(libm::atan2(yr, xr));
        }
        if yr == 0.0 && xr > 0.0 && xr.is_finite() {
            return y * xr.recip();
        }
        let inv = (xr * xr + yr * yr).recip();
        if inv.is_finite() && xr.is_finite() && yr.is_finite() {
            let a = libm::atan2(yr, xr);
            // `y - yr`, `x - xr`: value exactly 0, derivative that of y, x
            return (y - yr) * (xr * inv) - (x - xr) * (yr * inv) + a;
        }
    }
    y.atan2(x)
}

/// `asin(x)` (rad), with the value from `libm` for first-order scalars (see
/// [`sin_cos`]) and the exact derivative `dx / sqrt(1 - x^2)`. At `x = +-0`
/// it is `x` itself (the sign of the zero kept, derivative `dx`). Where
/// the derivative is not finite (`|x| >= 1`, or not finite), and for
/// scalars with second derivatives, it is `x.asin()` itself.
#[inline(always)]
pub fn asin<D: Scalar>(x: D) -> D {
    if D::NDERIV <= 1 && !D::TRACED {
        let r = x.re();
        if D::NDERIV == 0 {
            return D::from(libm::asin(r));
        }
        if r == 0.0 {
            return x;
        }
        let d = 1.0 - r * r;
        if d > 0.0 {
            return (x - r) * d.sqrt().recip() + libm::asin(r);
        }
    }
    x.asin()
}

/// Two functions of `x` to first order from their values `f = (f0, g0)`
/// and derivatives `df`, `dg` at `r = re(x)`: `f0 + df (x - r)`, `g0 + dg
/// (x - r)` (`x - r` has the value 0 exactly and the derivative part of
/// `x`); for `f64` (no derivative part) just the values.
#[inline(always)]
fn first_order2<D: Scalar>(x: D, r: f64, f: (f64, f64), df: f64, dg: f64) -> (D, D) {
    if D::NDERIV == 0 {
        return (D::from(f.0), D::from(f.1));
    }
    let dx = x - r;
    (dx * df + f.0, dx * dg + f.1)
}

/// Lift a real vector into vector duals with each component its own
/// derivative direction (the identity seed).
pub fn seed<const N: usize>(v: &SVector<f64, N>) -> SVector<DualSVec64<N>, N> {
    SVector::from_fn(|i, _| DualSVec64::from_re(v[i]).derivative(i))
}

/// Lift a real vector into any scalar with zero derivative part.
pub fn constant<D: Scalar, const N: usize>(v: &SVector<f64, N>) -> SVector<D, N> {
    v.map(D::from)
}

/// The derivative parts of a vector of vector duals as a Jacobian matrix
/// (row `i`, column `j` = d f_i / d seed_j).
pub fn jacobian_of<const R: usize, const N: usize>(
    f: &SVector<DualSVec64<N>, R>,
) -> SMatrix<f64, R, N> {
    let mut j = SMatrix::<f64, R, N>::zeros();
    for i in 0..R {
        if let Derivative(Some(d)) = &f[i].eps {
            for k in 0..N {
                j[(i, k)] = d[k];
            }
        }
    }
    j
}

/// The value parts of a vector of scalars.
pub fn values<D: Scalar, const R: usize>(f: &SVector<D, R>) -> SVector<f64, R> {
    f.map(|x| x.re())
}
