//! The linear solves of the Newton steps, on the stack: Gaussian elimination
//! with partial pivoting whose factors are kept for the chord steps
//! ([`Factors`], [`solve_keeping`]), and the closed-form inverse of a 3x3
//! ([`Inverse3`]) for the level trims.

use super::below;
use crate::analysis::linearize::all_finite;
use nalgebra::{Matrix3, SMatrix, SVector};

/// Solve `a x = b` by Gaussian elimination with partial pivoting, on the
/// stack; `None` when a pivot is below `1e-14` of the largest entry (or not
/// finite).
pub(super) fn solve_linear<const N: usize>(
    a: SMatrix<f64, N, N>,
    b: SVector<f64, N>,
) -> Option<SVector<f64, N>> {
    if N <= ROW_WIDTH {
        solve_keeping(&a, &b, &mut Factors::<N, ROW_WIDTH>::new())
    } else {
        solve_keeping(&a, &b, &mut Factors::<N, N>::new())
    }
}

/// The row length of the eliminations of up to this many unknowns (rows
/// padded with zeros): rows of 8 `f64` are two whole 256-bit vectors. With
/// rows of 6 (the reduced turn) every row exchange was copied through
/// overlapping 32- and 16-byte moves whose reloads could not be forwarded
/// from the store buffer: a quarter of the elimination's time.
pub(super) const ROW_WIDTH: usize = 8;

/// The factors of a Newton matrix kept for more right-hand sides (the
/// chord steps): for 3 unknowns its closed-form inverse ([`Inverse3`]),
/// otherwise the factors of [`solve_keeping`]'s elimination.
///
/// `W` is the length of the stored rows, `W >= N` (the columns from `N` on
/// are zero padding, see [`ROW_WIDTH`]).
pub(super) struct Factors<const N: usize, const W: usize> {
    /// `N == 3`: the closed-form inverse, when `closed3` (else the 3x3
    /// was eliminated like the others: see [`solve_keeping`]).
    a3: Inverse3,
    closed3: bool,
    /// The eliminated rows in pivot order: row `k` holds the (scaled) upper
    /// factor from column `k` on; the entries left of it are dead.
    m: [[f64; W]; N],
    /// `l[i][k]`: the multiplier of row `k` that pivot `k` subtracted from
    /// row `i` (pivot order; `w_k m_ik`, see [`eliminate`]); swapped with
    /// its row.
    l: [[f64; W]; N],
    /// The factor each row below pivot `k` was multiplied by (`w_k p_k`,
    /// or 1 in the dividing form).
    piv: [f64; N],
    /// `1 / m[k][k]`.
    inv: [f64; N],
    /// `perm[k]`: the original row of pivot row `k`.
    perm: [usize; N],
}

impl<const N: usize, const W: usize> Factors<N, W> {
    pub(super) fn new() -> Self {
        Self {
            a3: Inverse3 {
                adj: [[0.0; 3]; 3],
                inv_det: 0.0,
            },
            closed3: false,
            m: [[0.0; W]; N],
            l: [[0.0; W]; N],
            piv: [0.0; N],
            inv: [0.0; N],
            perm: [0; N],
        }
    }

    /// Solve `a x = b` with the factors of the last [`solve_keeping`],
    /// which must have succeeded (a failed one leaves them partly
    /// overwritten).
    pub(super) fn solve(&self, b: &SVector<f64, N>) -> Option<SVector<f64, N>> {
        if N == 3 && self.closed3 {
            let x = self.a3.apply(&[b[0], b[1], b[2]]);
            return Some(SVector::from_fn(|i, _| x[i]));
        }
        // the row operations of the elimination on b
        let mut y = [0.0f64; N];
        for (yk, &r) in y.iter_mut().zip(self.perm.iter()) {
            *yk = b[r];
        }
        for k in 0..N {
            let (yk, p) = (y[k], self.piv[k]);
            for (yi, li) in y[k + 1..].iter_mut().zip(self.l[k + 1..].iter()) {
                *yi = p * *yi - li[k] * yk;
            }
        }
        Some(SVector::from_column_slice(&back_substitute(
            &self.m, &self.inv, &y,
        )))
    }
}

/// Back substitution through the eliminated rows (pivot order), by
/// columns: `out[k] = r[k] / m[k][k]`, then column `k` leaves the rows
/// above (whole columns, a constant trip count).
#[inline(always)]
fn back_substitute<const N: usize, const W: usize>(
    m: &[[f64; W]; N],
    inv: &[f64; N],
    y: &[f64; N],
) -> [f64; N] {
    let mut out = [0.0f64; N];
    let mut r = *y;
    for k in (0..N).rev() {
        let o = r[k] * inv[k];
        out[k] = o;
        for (ri, mi) in r.iter_mut().zip(m.iter()) {
            *ri -= mi[k] * o;
        }
    }
    out
}

/// [`solve_linear`], with the factors in `keep` for [`Factors::solve`]
/// (the elimination works in `keep` itself: valid after a successful solve,
/// overwritten by every call).
pub(super) fn solve_keeping<const N: usize, const W: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SVector<f64, N>,
    keep: &mut Factors<N, W>,
) -> Option<SVector<f64, N>> {
    if N == 3 {
        // closed form; a nearly singular matrix is refused here, one whose
        // products leave the range goes to the elimination below (whose
        // pivot test is weaker than Hadamard's bound: it would accept
        // matrices the closed form refuses as singular)
        keep.closed3 = false;
        match Inverse3::of(&a.fixed_view::<3, 3>(0, 0).into_owned()) {
            Ok(inv) => {
                keep.a3 = inv;
                keep.closed3 = true;
                let x = inv.apply(&[b[0], b[1], b[2]]);
                return Some(SVector::from_fn(|i, _| x[i]));
            }
            Err(Refused3::Singular) => return None,
            Err(Refused3::OutOfRange) => {}
        }
    }
    // a NaN or an infinity refuses the system outright
    if !all_finite(a.as_slice()) {
        return None;
    }
    let amax = load_rows(a, &mut keep.m);
    if amax == 0.0 {
        return None;
    }
    // the fast form first; the dividing one when the common factor of the
    // rows leaves the normal range (matrices with entries or pivot
    // products beyond about 1e+-300: never a trim's Jacobian)
    match eliminate::<N, W, false>(b, amax, keep) {
        Eliminated::Solved(x) => Some(x),
        Eliminated::Singular => None,
        Eliminated::OutOfRange => {
            load_rows(a, &mut keep.m);
            eliminate_dividing(b, amax, keep)
        }
    }
}

/// `a` into the rows `m` (row-major: plain arrays index without nalgebra's
/// (row, column) overhead; the columns from `N` on zero), and its largest
/// `|a_ij|`, as `N` independent row maxima (one serial chain of `N^2`
/// `max` was a fifth of the solve).
#[inline(always)]
fn load_rows<const N: usize, const W: usize>(a: &SMatrix<f64, N, N>, m: &mut [[f64; W]; N]) -> f64 {
    debug_assert!(W >= N, "rows of {W} for {N} unknowns");
    let s = a.as_slice();
    let mut rowmax = [0.0f64; N];
    for (i, row) in m.iter_mut().enumerate() {
        row[N..].fill(0.0);
        for j in 0..N {
            let v = s[j * N + i];
            row[j] = v;
            let av = v.abs();
            rowmax[i] = if av > rowmax[i] { av } else { rowmax[i] };
        }
    }
    rowmax
        .iter()
        .fold(0.0f64, |acc, &v| if v > acc { v } else { acc })
}

/// [`eliminate`] in the dividing form, out of line (it is the rare path).
#[cold]
#[inline(never)]
fn eliminate_dividing<const N: usize, const W: usize>(
    b: &SVector<f64, N>,
    amax: f64,
    keep: &mut Factors<N, W>,
) -> Option<SVector<f64, N>> {
    match eliminate::<N, W, true>(b, amax, keep) {
        Eliminated::Solved(x) => Some(x),
        _ => None,
    }
}

/// The outcome of [`eliminate`].
enum Eliminated<const N: usize> {
    Solved(SVector<f64, N>),
    /// A pivot at or below `1e-14` of the largest entry (relative), or not
    /// finite in the dividing form.
    Singular,
    /// The scaled form's common factor, a pivot or the solution left the
    /// range of normal, finite numbers (the dividing form is then used).
    OutOfRange,
}

/// Gaussian elimination with partial pivoting of the row-major rows
/// `keep.m` (`amax` their largest `|m_ij|`), in place in `keep`, with `b`
/// as it goes, then back substitution; `keep` then holds the factors (when
/// the result is [`Eliminated::Solved`]). Rows are swapped in place and every
/// update runs over whole rows (a constant trip count: one vector
/// operation per row); the entries left of the pivot column are dead.
///
/// `DIVIDE = false`, the fast form, has no division on the chain from one
/// pivot to the next (a division was its longest latency). The remaining
/// rows carry a common factor `c` against the usual Schur complement (1 at
/// first). With `w_k` the power of two with `w_k |c|` in `[1, 2)` (exact to
/// apply, from the exponent bits, and known before the pivot is), pivot
/// `p_k` turns every row below into `(w_k p_k) row_i - (w_k m_ik) row_k`,
/// which is `w_k c p_k` times the usual update: the new factor, which so
/// grows like the product of the true pivots (a partial determinant) and
/// never squares from one pivot to the next. Being common to all remaining
/// rows, it changes neither the pivot choice nor the solution (a row's
/// scale does not matter), as long as it stays a normal number: otherwise
/// [`Eliminated::OutOfRange`]. `DIVIDE = true` is the usual form (`p_k`
/// divides, `c = 1`), scale-invariant. The pivot test is relative in both,
/// `|p_k| > 1e-14 max|a_ij| |c|`.
#[inline]
fn eliminate<const N: usize, const W: usize, const DIVIDE: bool>(
    b: &SVector<f64, N>,
    amax: f64,
    keep: &mut Factors<N, W>,
) -> Eliminated<N> {
    let Factors {
        m,
        l,
        piv,
        inv,
        perm,
        ..
    } = keep;
    let range = if DIVIDE {
        Eliminated::Singular
    } else {
        Eliminated::OutOfRange
    };
    let mut x = [0.0f64; N];
    x.copy_from_slice(b.as_slice());
    for (k, p) in perm.iter_mut().enumerate() {
        *p = k;
    }
    // the factor common to the remaining rows
    let mut c = 1.0f64;
    // the pivot tests, gathered without branching and read at the end (a
    // singular or out-of-range system runs on to the end, harmlessly)
    let (mut singular, mut in_range) = (false, true);
    for k in 0..N {
        let mut p = k;
        let mut pv = m[k][k].abs();
        for (i, row) in m.iter().enumerate().skip(k + 1) {
            let v = row[k].abs();
            if v > pv {
                p = i;
                pv = v;
            }
        }
        in_range &= pv.is_finite();
        singular |= !below(1e-14 * amax * c.abs(), pv);
        if p != k {
            m.swap(k, p);
            l.swap(k, p);
            x.swap(k, p);
            perm.swap(k, p);
        }
        let (ak, wk) = if DIVIDE {
            (1.0, 1.0 / m[k][k])
        } else {
            // `w_k`, from the factor before this pivot (known early, so
            // off the chain)
            let wk = pow2_recip(c);
            let ak = m[k][k] * wk;
            c = (wk * c) * m[k][k];
            in_range &= c.is_normal();
            (ak, wk)
        };
        piv[k] = ak;
        let (rk, xk) = (m[k], x[k]);
        for i in k + 1..N {
            let mik = m[i][k] * wk;
            l[i][k] = mik;
            for (mij, rkj) in m[i].iter_mut().zip(rk.iter()) {
                *mij = ak * *mij - mik * rkj;
            }
            x[i] = ak * x[i] - mik * xk;
        }
    }
    if !in_range {
        return range;
    }
    if singular {
        return Eliminated::Singular;
    }
    for (k, (v, row)) in inv.iter_mut().zip(m.iter()).enumerate() {
        *v = 1.0 / row[k];
    }
    let out = back_substitute(m, inv, &x);
    if !all_finite(&out) || !all_finite(inv) {
        return range;
    }
    Eliminated::Solved(SVector::from_column_slice(&out))
}

/// `2^-e` for `|p| = 1.f 2^e`: the power of two with `2^-e |p|` in `[1,
/// 2)`, from the exponent bits (exact, and no division). Meant for normal
/// `p` (the elimination checks that its factor is); 0 when `|p| >=
/// 2^1023` or `p` is not finite.
#[inline(always)]
fn pow2_recip(p: f64) -> f64 {
    let e = (p.to_bits() >> 52) & 0x7ff;
    f64::from_bits(2046u64.saturating_sub(e) << 52)
}

/// Why [`Inverse3::of`] refused a matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Refused3 {
    /// Nearly singular by Hadamard's bound: no solution is returned.
    Singular,
    /// The closed form's products leave the normal range (or an entry is
    /// not finite): the elimination decides.
    OutOfRange,
}

/// A 3x3 matrix inverted in closed form, `a^-1 = adj(a) / det(a)`: the
/// adjugate (row `i` gives `x_i`) and `1 / det(a)`.
#[derive(Clone, Copy)]
struct Inverse3 {
    adj: [[f64; 3]; 3],
    inv_det: f64,
}

impl Inverse3 {
    /// The closed-form inverse of `a` (the level trims have three unknowns:
    /// about a third of the time of the elimination, whose pivot searches
    /// are one long dependency chain). Refused as [`Refused3::Singular`]
    /// when `|det a|` is below `1e-14` of the product of the row norms
    /// (Hadamard's bound, so the test does not depend on the scaling of the
    /// rows), and as [`Refused3::OutOfRange`] when that bound or the
    /// determinant is not a normal number (entries so large or small that
    /// the products of three leave the range, a zero row, a non-finite
    /// entry). The bound is compared squared (`1e-28 prod |a_i|^2 <
    /// det^2`, no square roots) while that product is well inside the
    /// range, else with the norms themselves.
    #[inline]
    fn of(a: &Matrix3<f64>) -> std::result::Result<Self, Refused3> {
        let m = |i: usize, j: usize| a[(i, j)];
        // cofactors
        let c00 = m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1);
        let c01 = m(1, 2) * m(2, 0) - m(1, 0) * m(2, 2);
        let c02 = m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0);
        let c10 = m(0, 2) * m(2, 1) - m(0, 1) * m(2, 2);
        let c11 = m(0, 0) * m(2, 2) - m(0, 2) * m(2, 0);
        let c12 = m(0, 1) * m(2, 0) - m(0, 0) * m(2, 1);
        let c20 = m(0, 1) * m(1, 2) - m(0, 2) * m(1, 1);
        let c21 = m(0, 2) * m(1, 0) - m(0, 0) * m(1, 2);
        let c22 = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0);
        let det = m(0, 0) * c00 + m(0, 1) * c01 + m(0, 2) * c02;
        let row2 = |i: usize| m(i, 0) * m(i, 0) + m(i, 1) * m(i, 1) + m(i, 2) * m(i, 2);
        let bound2 = row2(0) * row2(1) * row2(2);
        let regular = if bound2.is_normal() && bound2 > 1e-250 && bound2 < 1e250 {
            // (then |det| <= sqrt(bound2): det^2 cannot overflow)
            below(1e-28 * bound2, det * det)
        } else {
            let bound = row2(0).sqrt() * row2(1).sqrt() * row2(2).sqrt();
            if !(bound.is_normal() && det.is_finite() && (det == 0.0 || det.is_normal())) {
                return Err(Refused3::OutOfRange);
            }
            below(1e-14 * bound, det.abs())
        };
        if !regular {
            return Err(Refused3::Singular);
        }
        Ok(Self {
            adj: [[c00, c10, c20], [c01, c11, c21], [c02, c12, c22]],
            inv_det: 1.0 / det,
        })
    }

    /// `a^-1 b`, as `adj(a) b` times `1 / det(a)`.
    #[inline]
    fn apply(&self, b: &[f64; 3]) -> [f64; 3] {
        let r = |i: usize| {
            let a = &self.adj[i];
            (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) * self.inv_det
        };
        [r(0), r(1), r(2)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::trim::random;

    /// [`elimination_matches_nalgebra_lu`] for one size.
    fn check_elimination<const N: usize, const W: usize>() {
        let mut rnd = random();
        for case in 0..200 {
            let mut a = SMatrix::<f64, N, N>::from_fn(|_, _| rnd());
            if case % 3 == 0 && N > 1 {
                a[(0, 0)] = 0.0;
                a[(1, 1)] = 1e-17;
            }
            if case % 5 == 0 && N > 2 {
                // rows of very different scale (a moment row against an
                // angle row)
                for j in 0..N {
                    a[(2, j)] *= 1e6;
                    a[(N - 1, j)] *= 1e-5;
                }
            }
            if case % 7 == 0 {
                // the whole system scaled far up or down: the fast form's
                // common factor leaves the normal range, and the dividing
                // form must give the same solution
                let f = [1e40, 1e-40, 1e150, 1e-150, 1e300, 1e-300][(case / 7) % 6];
                a *= f;
            }
            let b = SVector::<f64, N>::from_fn(|_, _| rnd());
            let b2 = SVector::<f64, N>::from_fn(|_, _| rnd());
            if case % 3 == 0 && N == 1 {
                // a 1x1 zero: singular
                a[(0, 0)] = 0.0;
                assert!(solve_keeping(&a, &b, &mut Factors::<N, W>::new()).is_none());
                continue;
            }
            // (nalgebra's LU over a dynamic copy: its static form needs
            // typenum sizes)
            let reference = nalgebra::DMatrix::from_column_slice(N, N, a.as_slice()).lu();
            let solve_ref = |b: &SVector<f64, N>| {
                let x = reference
                    .solve(&nalgebra::DVector::from_column_slice(b.as_slice()))
                    .unwrap();
                SVector::<f64, N>::from_column_slice(x.as_slice())
            };
            let (x_ref, x2_ref) = (solve_ref(&b), solve_ref(&b2));
            let mut keep = Factors::<N, W>::new();
            let x = solve_keeping(&a, &b, &mut keep)
                .unwrap_or_else(|| panic!("case {case}: refused {a}"));
            let x2 = keep.solve(&b2).unwrap();
            // relative to the solution (which scales as 1 / the matrix)
            let scale = x_ref.amax().max(x2_ref.amax());
            assert!(
                (x - x_ref).amax() < 1e-9 * scale,
                "case {case}: {x} against {x_ref}"
            );
            assert!(
                (x2 - x2_ref).amax() < 1e-9 * scale,
                "case {case}, second rhs"
            );
            // and the residual of the system itself
            assert!(
                (a * x - b).amax() < 1e-10 * a.amax() * x.amax().max(1e-300) + 1e-12 * b.amax(),
                "case {case}: residual"
            );
        }
    }

    /// The closed-form 3x3 inverse accepts and refuses as Hadamard's bound
    /// says (`|det| >= 1e-14 |a_1| |a_2| |a_3|`), in the squared form and,
    /// for entries whose products leave its range, with the norms; a
    /// system it refuses for range alone is eliminated instead, one it
    /// refuses as nearly singular is not (the elimination's pivot test would
    /// pass it).
    #[test]
    fn closed_form_3x3_follows_hadamards_bound() {
        // rows (1, 0, 0), (0, 1, 0), (1, 1, e): det = e, bound = sqrt(2 + e^2)
        let near =
            |e: f64, scale: f64| Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 1.0, e) * scale;
        for scale in [1.0, 1e-30, 1e30, 1e-90, 1e90] {
            assert!(
                Inverse3::of(&near(1e-13, scale)).is_ok(),
                "{scale}: 7e-14 of the bound"
            );
            assert_eq!(
                Inverse3::of(&near(1e-15, scale)).err(),
                Some(Refused3::Singular),
                "{scale}: 7e-16 of the bound"
            );
        }
        // nearly singular by the bound (det / bound = 1e-16) though every
        // pivot of the elimination (1, 1e-8, 1e-8) passes its test: refused
        let graded = Matrix3::new(1.0, 0.0, 0.0, 1.0, 1e-8, 0.0, 1.0, 1e-8, 1e-8);
        assert_eq!(Inverse3::of(&graded).err(), Some(Refused3::Singular));
        let mut keep = Factors::<3, ROW_WIDTH>::new();
        let rhs = SVector::<f64, 3>::new(1.0, 0.0, 1.0);
        assert!(solve_keeping(&graded, &rhs, &mut keep).is_none());
        // the two regimes
        let row2 = |s: f64| s * s * s * s * s * s * 2.0;
        assert!(row2(1e30).is_normal() && row2(1e30) < 1e250);
        assert!(row2(1e90) > 1e250);
        // singular, at any scale: refused by both paths
        let sing = Matrix3::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 5.0, 7.0, 9.0);
        let b = SVector::<f64, 3>::new(1.0, 2.0, 3.0);
        for scale in [1.0, 1e200, 1e-200] {
            assert!(
                solve_keeping(&(sing * scale), &b, &mut Factors::<3, ROW_WIDTH>::new()).is_none()
            );
        }
        // far out of range: the closed form refuses, the elimination solves
        let a = Matrix3::new(2.0, 1.0, 0.0, 1.0, 3.0, 1.0, 0.0, 1.0, 4.0) * 1e200;
        assert_eq!(Inverse3::of(&a).err(), Some(Refused3::OutOfRange));
        let mut keep = Factors::<3, ROW_WIDTH>::new();
        let x = solve_keeping(&a, &b, &mut keep).unwrap();
        assert!(!keep.closed3);
        assert!((a * x - b).amax() < 1e-14);
        let x2 = keep.solve(&(b * 2.0)).unwrap();
        assert!((x2 - x * 2.0).amax() < 1e-14 * x.amax());
    }

    /// The division-free elimination and its kept factors against
    /// nalgebra's LU, on matrices that need row exchanges (a zero or tiny
    /// leading diagonal), badly scaled rows, and a singular one.
    /// Sizes 1 to 8 in rows padded to [`ROW_WIDTH`] (3 in closed form,
    /// [`Inverse3`], or eliminated where the closed form's products leave
    /// the range), and 6 and 10 unpadded, as the general trims allow.
    #[test]
    fn elimination_matches_nalgebra_lu() {
        // in rows padded to ROW_WIDTH (the trims of up to 8 unknowns)
        check_elimination::<1, ROW_WIDTH>();
        check_elimination::<2, ROW_WIDTH>();
        check_elimination::<3, ROW_WIDTH>();
        check_elimination::<4, ROW_WIDTH>();
        check_elimination::<5, ROW_WIDTH>();
        check_elimination::<6, ROW_WIDTH>();
        check_elimination::<7, ROW_WIDTH>();
        check_elimination::<8, ROW_WIDTH>();
        // unpadded (general trims of more unknowns)
        check_elimination::<6, 6>();
        check_elimination::<10, 10>();
        let mut rnd = random();
        // rank 7: row 7 is the sum of rows 0 and 1
        let mut a = SMatrix::<f64, 8, 8>::from_fn(|_, _| rnd());
        for j in 0..8 {
            a[(7, j)] = a[(0, j)] + a[(1, j)];
        }
        let b = SVector::<f64, 8>::from_fn(|_, _| rnd());
        assert!(solve_keeping(&a, &b, &mut Factors::<8, 8>::new()).is_none());
        assert!(solve_keeping(
            &SMatrix::<f64, 8, 8>::zeros(),
            &b,
            &mut Factors::<8, 8>::new()
        )
        .is_none());
        let mut nan = SMatrix::<f64, 8, 8>::identity();
        nan[(3, 4)] = f64::NAN;
        assert!(solve_keeping(&nan, &b, &mut Factors::<8, 8>::new()).is_none());
    }
}
