//! Eigenvalues of the 4x4 longitudinal and lateral blocks of `A` without
//! heap allocation (EISPACK `balanc`, `elmhes`, `hqr` on the stack), cold
//! ([`eigenvalues4`]) or steered by approximate eigenvalues
//! ([`eigenvalues4_near`]), and the blocks themselves ([`blocks`]).

use crate::model::equations::state;
use nalgebra::{Complex, Matrix4, SMatrix};

/// Eigenvalues of a 4x4 block, sorted, pairs exact conjugates, without heap
/// allocation: balancing by powers of two, reduction to Hessenberg form by
/// stabilized elimination and the Francis double-shift QR iteration, all on
/// a 4x4 array on the stack (EISPACK `balanc`, `elmhes`, `hqr`). A matrix
/// on which the iteration does not converge falls back to nalgebra's Schur
/// form (at most [`crate::analysis::eigen::MAX_QR_ITERATIONS`] iterations); a matrix
/// with a non-finite entry, or one on which neither converges, gives NaN
/// pairs (the sweep then records the point as failed).
pub fn eigenvalues4(a: &Matrix4<f64>) -> [(f64, f64); 4] {
    eigenvalues_with(a, None)
}

/// [`eigenvalues4`] steered by approximate eigenvalues `guess` (`(re, im)`,
/// 1/s, any order; a neighbouring point's, or a prediction from two): the
/// first QR iteration of each deflation stage takes its double shift from
/// the guesses nearest the standard shifts instead of the trailing 2x2
/// block. The iteration then runs to the same convergence test, so the
/// eigenvalues are those of [`eigenvalues4`] to rounding, or for nearly
/// multiple or defective eigenvalues to their conditioning (about
/// `sqrt(eps) |A|` for a double one), not bit for bit; only the number of
/// iterations changes (measured on the bench sweep W4:
/// 5.1 double-shift iterations per block cold, 1.9 from the exact
/// eigenvalues, about 4 from a neighbour's 0.1 % away). A poor or
/// non-finite guess costs iterations, never the result (non-finite guesses
/// are skipped, and the fallback of [`eigenvalues4`] still holds).
pub fn eigenvalues4_near(a: &Matrix4<f64>, guess: &[(f64, f64); 4]) -> [(f64, f64); 4] {
    eigenvalues_with(a, Some(guess))
}

pub(super) fn eigenvalues_with(
    a: &Matrix4<f64>,
    guess: Option<&[(f64, f64); 4]>,
) -> [(f64, f64); 4] {
    if a.iter().any(|x| !x.is_finite()) {
        return [(f64::NAN, f64::NAN); 4];
    }
    if let Some(v) = hqr4(a, guess) {
        return conjugate4(v);
    }
    match a.try_schur(f64::EPSILON, crate::analysis::eigen::MAX_QR_ITERATIONS) {
        Some(schur) => {
            let ev = schur.complex_eigenvalues();
            let mut v = [(0.0, 0.0); 4];
            for (k, c) in ev.iter().enumerate() {
                v[k] = (c.re, c.im);
            }
            conjugate4(v)
        }
        None => [(f64::NAN, f64::NAN); 4],
    }
}

/// The double shift `(sum, product)` for the first QR iteration of a
/// deflation stage from approximate eigenvalues `g` of the matrix (a
/// neighbouring point's): the guess nearest the standard shifts (the
/// eigenvalues of the trailing 2x2, `x`, `y`, `w` as in `hqr`), paired
/// with its conjugate when complex, else with the real guess nearest the
/// other standard shift. In the coordinates of the iteration (minus the
/// accumulated exceptional shift `t`). `None` when no guess is finite.
fn warm_shifts(g: &[(f64, f64); 4], x: f64, y: f64, w: f64, t: f64) -> Option<(f64, f64)> {
    // standard shifts e1, e2: roots of l^2 - (x + y) l + (x y - w)
    let (pm, d) = (0.5 * (x + y), 0.25 * (x - y) * (x - y) + w);
    let e = if d >= 0.0 {
        [(pm + d.sqrt(), 0.0), (pm - d.sqrt(), 0.0)]
    } else {
        [(pm, (-d).sqrt()), (pm, -(-d).sqrt())]
    };
    // squared distances (only compared; `hypot` was a tenth of the sweep):
    // equal in order to the distances wherever the squares are finite,
    // which a finite guess and shift give below about 1e154
    let dist = |a: (f64, f64), b: (f64, f64)| {
        let (x, y) = (a.0 - b.0, a.1 - b.1);
        x * x + y * y
    };
    let shifted = g.map(|(re, im)| (re - t, im));
    let mut best: Option<(usize, usize, f64)> = None;
    for (k, &gk) in shifted.iter().enumerate() {
        if !(gk.0.is_finite() && gk.1.is_finite()) {
            continue;
        }
        for (j, &ej) in e.iter().enumerate() {
            let dd = dist(gk, ej);
            if best.is_none_or(|b| dd < b.2) {
                best = Some((k, j, dd));
            }
        }
    }
    let (k, j, _) = best?;
    let gk = shifted[k];
    if gk.1 != 0.0 {
        return Some((2.0 * gk.0, gk.0 * gk.0 + gk.1 * gk.1));
    }
    let other = e[1 - j];
    let partner = shifted
        .iter()
        .enumerate()
        .filter(|&(i, gi)| i != k && gi.1 == 0.0 && gi.0.is_finite())
        .min_by(|a, b| dist(*a.1, other).total_cmp(&dist(*b.1, other)))
        .map(|(_, gi)| gi.0)
        .unwrap_or(gk.0);
    Some((gk.0 + partner, gk.0 * partner))
}

/// Balance (powers of two, exact), reduce to Hessenberg form and run the
/// shifted QR iteration of a 4x4 matrix (the first iteration of each
/// deflation stage shifted by [`warm_shifts`] when `guess` is given);
/// `None` when it does not converge within 30 iterations per eigenvalue.
/// Indices are 1-based as in EISPACK.
#[allow(clippy::needless_range_loop)]
fn hqr4(m: &Matrix4<f64>, guess: Option<&[(f64, f64); 4]>) -> Option<[(f64, f64); 4]> {
    const N: usize = 4;
    let mut a = [[0.0f64; N + 1]; N + 1];
    for i in 1..=N {
        for j in 1..=N {
            a[i][j] = m[(i - 1, j - 1)];
        }
    }
    // balance
    let mut done = false;
    while !done {
        done = true;
        for i in 1..=N {
            let (mut c, mut r) = (0.0f64, 0.0f64);
            for j in 1..=N {
                if j != i {
                    c += a[j][i].abs();
                    r += a[i][j].abs();
                }
            }
            if c != 0.0 && r != 0.0 {
                let s = c + r;
                let mut f = 1.0;
                let g = r / 2.0;
                while c < g {
                    f *= 2.0;
                    c *= 4.0;
                }
                let g = r * 2.0;
                while c > g {
                    f /= 2.0;
                    c /= 4.0;
                }
                if (c + r) / f < 0.95 * s {
                    done = false;
                    let g = 1.0 / f;
                    for j in 1..=N {
                        a[i][j] *= g;
                    }
                    for j in 1..=N {
                        a[j][i] *= f;
                    }
                }
            }
        }
    }
    // Hessenberg form by elimination with pivoting
    for mm in 2..N {
        let mut x = 0.0f64;
        let mut i = mm;
        for j in mm..=N {
            if a[j][mm - 1].abs() > x.abs() {
                x = a[j][mm - 1];
                i = j;
            }
        }
        if i != mm {
            for j in mm - 1..=N {
                let t = a[i][j];
                a[i][j] = a[mm][j];
                a[mm][j] = t;
            }
            for row in a.iter_mut().skip(1) {
                row.swap(i, mm);
            }
        }
        if x != 0.0 {
            for i in mm + 1..=N {
                let mut y = a[i][mm - 1];
                if y != 0.0 {
                    y /= x;
                    a[i][mm - 1] = y;
                    for j in mm..=N {
                        a[i][j] -= y * a[mm][j];
                    }
                    for j in 1..=N {
                        a[j][mm] += y * a[j][i];
                    }
                }
            }
        }
    }
    for i in 3..=N {
        for j in 1..i - 1 {
            a[i][j] = 0.0;
        }
    }
    // shifted QR (hqr)
    let sign = |a: f64, b: f64| if b >= 0.0 { a.abs() } else { -a.abs() };
    let mut wr = [0.0f64; N + 1];
    let mut wi = [0.0f64; N + 1];
    let mut anorm = 0.0;
    for i in 1..=N {
        for j in (i.max(2) - 1)..=N {
            anorm += a[i][j].abs();
        }
    }
    let mut nn = N as isize;
    let mut t = 0.0;
    let (mut p, mut q, mut r): (f64, f64, f64);
    let (mut x, mut y, mut z, mut w);
    while nn >= 1 {
        let mut its = 0;
        loop {
            let n = nn as usize;
            let mut l = n;
            while l >= 2 {
                let mut s = a[l - 1][l - 1].abs() + a[l][l].abs();
                if s == 0.0 {
                    s = anorm;
                }
                if a[l][l - 1].abs() + s == s {
                    a[l][l - 1] = 0.0;
                    break;
                }
                l -= 1;
            }
            x = a[n][n];
            if l == n {
                wr[n] = x + t;
                wi[n] = 0.0;
                nn -= 1;
            } else {
                y = a[n - 1][n - 1];
                w = a[n][n - 1] * a[n - 1][n];
                if l == n - 1 {
                    p = 0.5 * (y - x);
                    q = p * p + w;
                    z = q.abs().sqrt();
                    x += t;
                    if q >= 0.0 {
                        z = p + sign(z, p);
                        wr[n - 1] = x + z;
                        wr[n] = x + z;
                        if z != 0.0 {
                            wr[n] = x - w / z;
                        }
                        wi[n - 1] = 0.0;
                        wi[n] = 0.0;
                    } else {
                        wr[n - 1] = x + p;
                        wr[n] = x + p;
                        wi[n - 1] = -z;
                        wi[n] = z;
                    }
                    nn -= 2;
                } else {
                    if its == 30 {
                        return None;
                    }
                    if its == 10 || its == 20 {
                        t += x;
                        for i in 1..=n {
                            a[i][i] -= x;
                        }
                        let s = a[n][n - 1].abs() + a[n - 1][n - 2].abs();
                        x = 0.75 * s;
                        y = x;
                        w = -0.4375 * s * s;
                    }
                    if its == 0 {
                        if let Some(g) = guess {
                            if let Some((sum, prod)) = warm_shifts(g, x, y, w, t) {
                                x = 0.5 * sum;
                                y = x;
                                w = x * x - prod;
                            }
                        }
                    }
                    its += 1;
                    let mut m = n - 2;
                    loop {
                        z = a[m][m];
                        r = x - z;
                        let s = y - z;
                        p = (r * s - w) / a[m + 1][m] + a[m][m + 1];
                        q = a[m + 1][m + 1] - z - r - s;
                        r = a[m + 2][m + 1];
                        // scaled by one reciprocal (three divisions were
                        // a fifth of the iteration's latency)
                        let s = 1.0 / (p.abs() + q.abs() + r.abs());
                        p *= s;
                        q *= s;
                        r *= s;
                        if m == l {
                            break;
                        }
                        let u = a[m][m - 1].abs() * (q.abs() + r.abs());
                        let v = p.abs() * (a[m - 1][m - 1].abs() + z.abs() + a[m + 1][m + 1].abs());
                        if u + v == v {
                            break;
                        }
                        m -= 1;
                    }
                    for i in m + 2..=n {
                        a[i][i - 2] = 0.0;
                        if i != m + 2 {
                            a[i][i - 3] = 0.0;
                        }
                    }
                    for k in m..n {
                        if k != m {
                            p = a[k][k - 1];
                            q = a[k + 1][k - 1];
                            r = 0.0;
                            if k != n - 1 {
                                r = a[k + 2][k - 1];
                            }
                            x = p.abs() + q.abs() + r.abs();
                            if x != 0.0 {
                                let ix = 1.0 / x;
                                p *= ix;
                                q *= ix;
                                r *= ix;
                            }
                        }
                        let s = sign((p * p + q * q + r * r).sqrt(), p);
                        if s != 0.0 {
                            if k == m {
                                if l != m {
                                    a[k][k - 1] = -a[k][k - 1];
                                }
                            } else {
                                a[k][k - 1] = -s * x;
                            }
                            p += s;
                            let (is, ip) = (1.0 / s, 1.0 / p);
                            x = p * is;
                            y = q * is;
                            z = r * is;
                            q *= ip;
                            r *= ip;
                            for j in k..=n {
                                p = a[k][j] + q * a[k + 1][j];
                                if k != n - 1 {
                                    p += r * a[k + 2][j];
                                    a[k + 2][j] -= p * z;
                                }
                                a[k + 1][j] -= p * y;
                                a[k][j] -= p * x;
                            }
                            let mmin = if n < k + 3 { n } else { k + 3 };
                            for i in l..=mmin {
                                p = x * a[i][k] + y * a[i][k + 1];
                                if k != n - 1 {
                                    p += z * a[i][k + 2];
                                    a[i][k + 2] -= p * r;
                                }
                                a[i][k + 1] -= p * q;
                                a[i][k] -= p;
                            }
                        }
                    }
                }
            }
            if nn < 1 || (l as isize) >= nn - 1 {
                break;
            }
        }
    }
    let mut v = [(0.0, 0.0); N];
    for k in 0..N {
        v[k] = (wr[k + 1], wi[k + 1]);
    }
    if v.iter().all(|(re, im)| re.is_finite() && im.is_finite()) {
        Some(v)
    } else {
        None
    }
}

fn conjugate4(mut v: [(f64, f64); 4]) -> [(f64, f64); 4] {
    // moduli by their squares where those are finite and normal (no
    // `hypot` calls: they were a tenth of the sweep), else by `hypot`
    let abs2 = |(r, i): (f64, f64)| r * r + i * i;
    let big = v.iter().map(|x| abs2(*x)).fold(0.0, f64::max);
    let squares = big.is_finite() && big > 1e-290;
    let modulus = |x: (f64, f64)| {
        if squares {
            abs2(x).sqrt()
        } else {
            x.0.hypot(x.1)
        }
    };
    let scale = v.iter().map(|x| modulus(*x)).fold(1e-300, f64::max);
    for x in v.iter_mut() {
        if x.1.abs() <= 1e-13 * scale {
            x.1 = 0.0;
        }
        if modulus(*x) <= 1e-14 * scale {
            *x = (0.0, 0.0);
        }
    }
    // pair up complex roots
    for a in 0..4 {
        if v[a].1 > 0.0 {
            let mut best = None;
            let mut bd = f64::INFINITY;
            for (b, w) in v.iter().enumerate() {
                if b != a && w.1 < 0.0 {
                    let (dx, dy) = (v[a].0 - w.0, v[a].1 + w.1);
                    let d = if squares {
                        dx * dx + dy * dy
                    } else {
                        dx.hypot(dy)
                    };
                    if d < bd {
                        bd = d;
                        best = Some(b);
                    }
                }
            }
            if let Some(b) = best {
                let re = 0.5 * (v[a].0 + v[b].0);
                let im = 0.5 * (v[a].1 - v[b].1);
                v[a] = (re, im);
                v[b] = (re, -im);
            }
        }
    }
    v.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.total_cmp(&y.1)));
    v
}

/// The `(U, W, q, theta)` and `(V, p, r, phi)` blocks of a 9-state `A`.
pub fn blocks(a: &SMatrix<f64, 9, 9>) -> (Matrix4<f64>, Matrix4<f64>) {
    let lon = [state::U, state::W, state::Q, state::THETA];
    let lat = [state::V, state::P, state::R, state::PHI];
    (
        Matrix4::from_fn(|i, j| a[(lon[i], lon[j])]),
        Matrix4::from_fn(|i, j| a[(lat[i], lat[j])]),
    )
}

/// Complex eigenvalue helper for callers that want `Complex` values.
pub fn to_complex(v: &[(f64, f64); 4]) -> [Complex<f64>; 4] {
    v.map(|(r, i)| Complex::new(r, i))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::sweep::chains::predict;
    use crate::analysis::sweep::{sweep_point, sweep_point_near, Guess, Range};
    use crate::analysis::trim::TrimPoint;

    fn nalgebra4(a: &Matrix4<f64>) -> [(f64, f64); 4] {
        let ev = a.complex_eigenvalues();
        let mut v = [(0.0, 0.0); 4];
        for (k, c) in ev.iter().enumerate() {
            v[k] = (c.re, c.im);
        }
        conjugate4(v)
    }

    /// Reproducible numbers uniform in `[-1, 1)` (a 64-bit LCG from `seed`).
    fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        }
    }

    /// Guided shifts change the iteration count, not the eigenvalues:
    /// `eigenvalues4_near` against `eigenvalues4` on random matrices with
    /// exact, perturbed, far-off and non-finite guesses, and on the bench
    /// sweep's blocks with the prediction the sweep uses.
    #[test]
    fn guided_shifts_give_the_same_eigenvalues() {
        let mut rnd = uniform(987654321);
        let same = |a: &[(f64, f64); 4], b: &[(f64, f64); 4], scale: f64, what: &str| {
            for k in 0..4 {
                let d = (a[k].0 - b[k].0).hypot(a[k].1 - b[k].1);
                assert!(d <= 1e-12 * scale, "{what}: {a:?} against {b:?}");
            }
        };
        for case in 0..2000 {
            let a = Matrix4::from_fn(|_, _| rnd() * 10f64.powf(2.0 * rnd()));
            let cold = eigenvalues4(&a);
            let scale = a.abs().max();
            let guesses: [[(f64, f64); 4]; 5] = [
                cold,
                cold.map(|(re, im)| (re * (1.0 + 1e-3 * rnd()), im * (1.0 + 1e-3 * rnd()))),
                std::array::from_fn(|_| (1e3 * rnd() * scale, 1e3 * rnd() * scale)),
                [
                    (f64::NAN, 0.0),
                    (f64::INFINITY, 1.0),
                    (0.0, f64::NAN),
                    (0.0, 0.0),
                ],
                [(f64::NAN, f64::NAN); 4],
            ];
            for (g, guess) in guesses.iter().enumerate() {
                same(
                    &eigenvalues4_near(&a, guess),
                    &cold,
                    scale,
                    &format!("case {case}, guess {g}"),
                );
            }
        }
        // the bench sweep's blocks along a chain, with its prediction
        let ac = crate::io::aircraft_file::buildup::load(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/aircraft/trainer.toml"
        ))
        .unwrap();
        let alts = Range::parse("altitude", "0:4000:40").unwrap();
        let mut last: Vec<(TrimPoint, Guess)> = Vec::new();
        for k in 0..alts.count {
            let (_, cold) = sweep_point(&ac, 47.0, alts.value(k), None).unwrap();
            let (start, guess) = predict(&last);
            let (_, warm) =
                sweep_point_near(&ac, 47.0, alts.value(k), start, guess.as_ref()).unwrap();
            let scale = cold
                .longitudinal
                .iter()
                .chain(&cold.lateral)
                .map(|e| e.0.hypot(e.1))
                .fold(0.0, f64::max);
            same(
                &warm.longitudinal,
                &cold.longitudinal,
                10.0 * scale,
                "longitudinal",
            );
            same(&warm.lateral, &cold.lateral, 10.0 * scale, "lateral");
            if last.len() == 2 {
                last.remove(0);
            }
            last.push((warm.point, (warm.longitudinal, warm.lateral)));
        }
    }

    #[test]
    fn hqr4_matches_nalgebra() {
        let mut rnd = uniform(12345);
        let mut worst: f64 = 0.0;
        for _ in 0..2000 {
            let a = Matrix4::from_fn(|_, _| rnd() * 10f64.powf(2.0 * rnd()));
            let h = eigenvalues4(&a);
            let n = nalgebra4(&a);
            let scale = a.abs().max();
            for k in 0..4 {
                let d = (h[k].0 - n[k].0).hypot(h[k].1 - n[k].1);
                worst = worst.max(d / scale);
            }
        }
        assert!(worst < 1e-11, "worst {worst:e}");
        // structured: triangular, zero, repeated
        let tri = Matrix4::new(
            1.0, 2.0, 3.0, 4.0, 0.0, -1.0, 5.0, 6.0, 0.0, 0.0, 2.0, 7.0, 0.0, 0.0, 0.0, 2.0,
        );
        assert_eq!(
            eigenvalues4(&tri),
            [(-1.0, 0.0), (1.0, 0.0), (2.0, 0.0), (2.0, 0.0)]
        );
        assert_eq!(eigenvalues4(&Matrix4::zeros()), [(0.0, 0.0); 4]);
    }
}
