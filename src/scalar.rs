//! The one scalar bound of the crate.
//!
//! Every function of the equations of motion is generic over a type `D:
//! Scalar`. `f64` is a `Scalar`, and so are the dual numbers of `num-dual`
//! (`Dual64`, `DualSVec64<N>`, `HyperDualVec64<M, N>`, `Dual2Vec64<N>`) and the
//! crate's own [`crate::jet::Jet64`] (built with `num-dual`'s macros), so the
//! same code gives values, exact first derivatives and exact second
//! derivatives. This is the only file that names `num-dual`'s bounds (and
//! `jet` the only one that implements them): when `num-dual` changes its
//! trait (as 0.15 did, to `DualNum<Primitive = f64>`), only these two files
//! have to follow.
//!
//! Comparisons between dual numbers look only at the real part, so a branch
//! (a table segment, a `max`, an `abs` at zero) yields a one-sided derivative.

use num_dual::DualNum;

/// A real number or a dual number over `f64`: the scalar of every model
/// function. Blanket-implemented; nothing to implement by hand.
pub trait Scalar: DualNum<Primitive = f64> + Copy + nalgebra::Scalar {}

impl<T> Scalar for T where T: DualNum<Primitive = f64> + Copy + nalgebra::Scalar {}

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

/// `(sin x, cos x)`, equal bit for bit to `x.sin_cos()`, without the
/// library call when `x` is exactly zero (a wings-level bank angle, a zero
/// sideslip) and the scalar carries at most first derivatives: `sin 0 = 0`
/// with derivative `cos 0 = 1` times that of `x`, which is `x` itself, and
/// `cos 0 = 1` with derivative `-sin 0` times that of `x`, which is
/// `x * (-x_re) + 1` (`-sin(+-0)` is `-+0`: the signs of the zeros match
/// too). Scalars with second derivatives take the library path
/// (`cos'' 0 = -1`).
#[inline(always)]
pub fn sin_cos<D: Scalar>(x: D) -> (D, D) {
    if D::NDERIV <= 1 && x.re() == 0.0 {
        (x, x * (-x.re()) + 1.0)
    } else {
        x.sin_cos()
    }
}
