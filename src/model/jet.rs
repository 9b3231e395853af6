//! A forward-mode vector dual number whose derivative part is always
//! present: [`Jet<T, D>`] (`Jet64<N>` for `f64` and `N` static directions),
//! the scalar of the hot paths (linearization, trim Newton steps, sweeps).
//!
//! `num-dual`'s `DualVec` stores its derivative as an `Option` (so that a
//! constant costs nothing), and every arithmetic operation matches on it:
//! a branch and a copy of the whole `Option`-wrapped vector per operation,
//! which keeps the compiler from holding the derivative in vector
//! registers. A `Jet` is the same number without the `Option`: a constant
//! carries an explicit zero vector.
//! Where an elementary function's slope is not finite (`sqrt` at 0, say),
//! the chain rule keeps a zero partial zero (not `0 * inf = NaN`), so a
//! constant has zero derivatives there as a `num-dual` constant has none
//! (`tests/all/jet_constants.rs`; see `Jet::chain_rule` for the one case where
//! this differs from `DualSVec64`).
//!
//! The type is built with `num-dual`'s own exported macros
//! (`impl_first_derivatives!`, `impl_dual!`), so every elementary function
//! (`sin_cos`, `atan2`, `asin`, `sqrt`, `powf`, ...) uses exactly
//! `num-dual`'s first-derivative formulas, and `Jet` is a
//! [`crate::model::scalar::Scalar`] like any `num-dual` type: the physics stays
//! written once. (The hot paths take `sin_cos`, `atan2` and `asin` through
//! [`crate::model::scalar`], which computes the values with the `libm` crate and
//! the same derivatives for every first-order scalar, jets included.) Tested equal to `DualSVec64` operation by operation and on
//! whole linearizations (`tests/all/jet.rs`).
//!
//! As with every `num-dual` type, `%` (`Rem`) is not defined for dual
//! numbers (the macro panics); no model function uses it.

use nalgebra::allocator::Allocator;
use nalgebra::{Const, DefaultAllocator, Dim, OVector, SVector, U1};
use num_dual::{
    chain_rule, first, forward_binop, impl_add_sub_rem, impl_assign_ops, impl_comparisons,
    impl_derivatives, impl_dual_struct, impl_float_const, impl_from_f, impl_from_primitive,
    impl_inv, impl_iterator, impl_neg, impl_num, impl_scalar_op, impl_signed, impl_zero_one,
    second, third, zeroth,
};
use num_dual::{DualNum, DualNumFloat, DualStruct};
use num_traits::{FloatConst, FromPrimitive, Inv, Num, One, Signed, Zero};
use std::fmt;
use std::iter::{Product, Sum};
use std::ops::{
    Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, RemAssign, Sub, SubAssign,
};

/// The derivative part of a [`Jet`]: a column vector of partial
/// derivatives, one per seeded direction, always present (zero for a
/// constant).
#[derive(Clone, Debug, PartialEq)]
pub struct Partials<T: nalgebra::Scalar, D: Dim>(pub OVector<T, D>)
where
    DefaultAllocator: Allocator<D>;

impl<T: nalgebra::Scalar + Copy, const N: usize> Copy for Partials<T, Const<N>> {}

impl<T: DualNum, D: Dim> Partials<T, D>
where
    DefaultAllocator: Allocator<D>,
{
    /// The zero vector of the dimension `D` (empty for a dynamic `D`, which
    /// this type is not meant for).
    #[inline]
    fn zeros() -> Self {
        let n = D::try_to_usize().unwrap_or(0);
        Self(OVector::<T, D>::from_element_generic(
            D::from_usize(n),
            U1,
            T::zero(),
        ))
    }
}

macro_rules! partials_binop {
    ($trt:ident, $mth:ident, $op:tt) => {
        impl<T: DualNum, D: Dim> $trt<&Partials<T, D>> for Partials<T, D>
        where
            DefaultAllocator: Allocator<D>,
        {
            type Output = Self;
            #[inline]
            fn $mth(self, rhs: &Partials<T, D>) -> Self {
                Partials(self.0 $op &rhs.0)
            }
        }
        impl<T: DualNum, D: Dim> $trt for Partials<T, D>
        where
            DefaultAllocator: Allocator<D>,
        {
            type Output = Self;
            #[inline]
            fn $mth(self, rhs: Partials<T, D>) -> Self {
                Partials(self.0 $op rhs.0)
            }
        }
    };
}
partials_binop!(Add, add, +);
partials_binop!(Sub, sub, -);

impl<T: DualNum, D: Dim> Neg for Partials<T, D>
where
    DefaultAllocator: Allocator<D>,
{
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Partials(-self.0)
    }
}

impl<T: DualNum, D: Dim> AddAssign for Partials<T, D>
where
    DefaultAllocator: Allocator<D>,
{
    #[inline]
    fn add_assign(&mut self, rhs: Self) {
        self.0 += rhs.0;
    }
}

impl<T: DualNum, D: Dim> SubAssign for Partials<T, D>
where
    DefaultAllocator: Allocator<D>,
{
    #[inline]
    fn sub_assign(&mut self, rhs: Self) {
        self.0 -= rhs.0;
    }
}

impl<T: DualNum, D: Dim> MulAssign<T> for Partials<T, D>
where
    DefaultAllocator: Allocator<D>,
{
    #[inline]
    fn mul_assign(&mut self, rhs: T) {
        for x in self.0.iter_mut() {
            *x *= rhs.clone();
        }
    }
}

impl<T: DualNum, D: Dim> DivAssign<T> for Partials<T, D>
where
    DefaultAllocator: Allocator<D>,
{
    #[inline]
    fn div_assign(&mut self, rhs: T) {
        for x in self.0.iter_mut() {
            *x /= rhs.clone();
        }
    }
}

impl<T: DualNum, D: Dim> Mul<T> for Partials<T, D>
where
    DefaultAllocator: Allocator<D>,
{
    type Output = Self;
    #[inline]
    fn mul(mut self, rhs: T) -> Self {
        self *= rhs;
        self
    }
}

impl<T: DualNum, D: Dim> Mul<&T> for Partials<T, D>
where
    DefaultAllocator: Allocator<D>,
{
    type Output = Self;
    #[inline]
    fn mul(mut self, rhs: &T) -> Self {
        self *= rhs.clone();
        self
    }
}

impl<T: DualNum, D: Dim> Mul<T> for &Partials<T, D>
where
    DefaultAllocator: Allocator<D>,
{
    type Output = Partials<T, D>;
    #[inline]
    fn mul(self, rhs: T) -> Partials<T, D> {
        self.clone() * rhs
    }
}

/// A forward-mode dual number `re + eps . e` with `D` derivative
/// directions, the derivative part always present (see the module docs).
/// Comparisons look at the real part only, as for `num-dual`'s types.
#[derive(Clone, Debug)]
pub struct Jet<T: DualNum, D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    /// The value.
    pub re: T,
    /// The partial derivatives with respect to the seeded directions.
    pub eps: Partials<T, D>,
}

impl<T: DualNum + Copy, const N: usize> Copy for Jet<T, Const<N>> {}

/// A [`Jet`] over `f64` with `N` static derivative directions.
pub type Jet64<const N: usize> = Jet<f64, Const<N>>;

impl<T: DualNum, D: Dim> Jet<T, D>
where
    DefaultAllocator: Allocator<D>,
{
    /// A jet from its value and derivative part.
    #[inline]
    pub fn new(re: T, eps: Partials<T, D>) -> Self {
        Self { re, eps }
    }

    /// A constant: value `re`, zero derivatives.
    #[inline]
    pub fn from_re(re: T) -> Self {
        Self::new(re, Partials::zeros())
    }

    /// First-order chain rule `f(x)`: value `f0`, derivative `f1 eps`.
    /// Where the slope `f1` is not finite (`sqrt`, `cbrt`, `powf` at 0,
    /// `asin` at 1, ...), a zero partial stays zero instead of becoming
    /// `0 * inf = NaN` or `0 * NaN`: a zero partial is taken as no
    /// dependence on that direction. That is exact for a constant, which
    /// so keeps zero derivatives as `num-dual`'s types keep a constant's
    /// derivative absent (a level trim of a model with `sqrt(p^2 + r^2)` at
    /// zero rates has a finite Jacobian); the partials that are not zero
    /// get the non-finite slope. At a stationary point of an argument that
    /// does depend on the direction (`cbrt(x^3)` at `x = 0`, whose
    /// derivative is 1) it gives 0 where `DualSVec64` gives NaN. Jets are
    /// only the scalar of the trims' Newton iterations (3 and 6 unknowns),
    /// where the Jacobian steers the steps and a solution is accepted on
    /// its residual alone; every reported derivative (linearizations, trim
    /// Jacobians, tangents) comes from `num-dual`'s types.
    #[inline]
    fn chain_rule(&self, f0: T, f1: T) -> Self {
        if num_traits::Float::is_finite(f1.re()) {
            Self::new(f0, &self.eps * f1)
        } else {
            let mut eps = self.eps.clone();
            for e in eps.0.iter_mut() {
                if !e.is_zero() {
                    *e = e.clone() * f1.clone();
                }
            }
            Self::new(f0, eps)
        }
    }
}

impl<const N: usize> Jet64<N> {
    /// The independent variable number `index`: value `re`, derivative the
    /// unit vector `e_index` (out-of-range indices seed nothing).
    #[inline]
    pub fn variable(re: f64, index: usize) -> Self {
        let mut eps = SVector::<f64, N>::zeros();
        if index < N {
            eps[index] = 1.0;
        }
        Self::new(re, Partials(eps))
    }

    /// The partial derivatives as a plain array.
    #[inline]
    pub fn partials(&self) -> [f64; N] {
        self.eps.0.into()
    }
}

/* product rule */
impl<T: DualNum, D: Dim> Mul<&Jet<T, D>> for &Jet<T, D>
where
    DefaultAllocator: Allocator<D>,
{
    type Output = Jet<T, D>;
    #[inline]
    fn mul(self, other: &Jet<T, D>) -> Jet<T, D> {
        Jet::new(
            self.re.clone() * other.re.clone(),
            &self.eps * other.re.clone() + &(&other.eps * self.re.clone()),
        )
    }
}

/* quotient rule */
impl<T: DualNum, D: Dim> Div<&Jet<T, D>> for &Jet<T, D>
where
    DefaultAllocator: Allocator<D>,
{
    type Output = Jet<T, D>;
    #[inline]
    fn div(self, other: &Jet<T, D>) -> Jet<T, D> {
        let inv = other.re.recip();
        Jet::new(
            self.re.clone() * inv.clone(),
            (&self.eps * other.re.clone() - &(&other.eps * self.re.clone())) * inv.clone() * inv,
        )
    }
}

impl<T: DualNum, D: Dim> fmt::Display for Jet<T, D>
where
    DefaultAllocator: Allocator<D>,
{
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        let x: Vec<_> = self.eps.0.iter().map(T::to_string).collect();
        write!(f, "{} + [{}]ε", self.re, x.join(", "))
    }
}

num_dual::impl_first_derivatives!(Jet, [eps], [D], [D]);
num_dual::impl_dual!(Jet, [eps], [D], [D]);

/// Lift a real vector into jets with each component its own derivative
/// direction (the identity seed).
#[inline]
pub fn seed<const N: usize>(v: &SVector<f64, N>) -> SVector<Jet64<N>, N> {
    SVector::from_fn(|i, _| Jet64::variable(v[i], i))
}

/// The derivative parts of a vector of jets as a Jacobian matrix (row `i`,
/// column `j` = d f_i / d seed_j).
#[inline]
pub fn jacobian_of<const R: usize, const N: usize>(
    f: &SVector<Jet64<N>, R>,
) -> nalgebra::SMatrix<f64, R, N> {
    nalgebra::SMatrix::from_fn(|i, k| f[i].eps.0[k])
}

/// A vector dual number type with `N` derivative directions that can seed
/// a real vector and read back a Jacobian: implemented by `num-dual`'s
/// `DualSVec64<N>` and by [`Jet64<W>`] for any `W >= N` (the first `N`
/// directions seeded, the others left zero: a jet padded to a whole SIMD
/// vector of partials), so that a solver can pick the fastest for its size
/// (measured on the trainer's trims: a `Jet64<4>` for 3 unknowns without
/// AVX-512VL, a `Jet64<6>` for the 6 of the reduced turn, `DualSVec64`,
/// which skips the derivative work of constants, for the others).
///
/// # Panics
///
/// `seed_vector` of a `Jet64<W>` with fewer directions than unknowns (`W <
/// N`) panics: it could not seed them all.
pub trait ForwardDual<const N: usize>: crate::model::scalar::Scalar {
    /// Lift a real vector with the identity seed.
    fn seed_vector(v: &SVector<f64, N>) -> SVector<Self, N>;
    /// The Jacobian of a vector of these numbers (row `i`, column `j` =
    /// d f_i / d seed_j).
    fn jacobian<const R: usize>(f: &SVector<Self, R>) -> nalgebra::SMatrix<f64, R, N>;
}

impl<const N: usize, const W: usize> ForwardDual<N> for Jet64<W> {
    #[inline]
    fn seed_vector(v: &SVector<f64, N>) -> SVector<Self, N> {
        // (a run-time check, folded away: a solver's dispatch on `N`
        // instantiates the padded jet in branches it never takes)
        assert!(N <= W, "a Jet64<{W}> cannot seed {N} unknowns");
        SVector::from_fn(|i, _| Jet64::variable(v[i], i))
    }
    #[inline]
    fn jacobian<const R: usize>(f: &SVector<Self, R>) -> nalgebra::SMatrix<f64, R, N> {
        nalgebra::SMatrix::from_fn(|i, k| f[i].eps.0[k])
    }
}

impl<const N: usize> ForwardDual<N> for num_dual::DualSVec64<N> {
    #[inline]
    fn seed_vector(v: &SVector<f64, N>) -> SVector<Self, N> {
        crate::model::scalar::seed(v)
    }
    #[inline]
    fn jacobian<const R: usize>(f: &SVector<Self, R>) -> nalgebra::SMatrix<f64, R, N> {
        crate::model::scalar::jacobian_of(f)
    }
}
