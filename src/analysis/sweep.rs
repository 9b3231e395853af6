//! Envelope sweeps: trim and linearize a grid of flight conditions, with the
//! eigenvalues of the longitudinal `(U, W, q, theta)` and lateral `(V, p, r,
//! phi)` blocks of the 9-state `A` (bench workload W4).
//!
//! The grid is a product of a speed range and an altitude range. Along each
//! speed the trims form warm-start chains over the altitudes (each trim
//! starts from the previous altitude's trim), restarted cold every
//! [`CHAIN_LENGTH`] altitudes. The chains are fixed by the grid, not by the
//! threads, so the output is identical on 1 or 2 threads. Chains are computed
//! in parallel (rayon) a chunk at a time and written in order, so memory
//! stays bounded whatever the grid size. A point that does not trim is
//! recorded with its reason and the sweep goes on; the next point of its
//! chain starts cold.

use crate::aero::buildup::{ModelChecks, NonlinearAircraft};
use crate::analysis::linearize::linearize_rigid_fast;
use crate::analysis::trim::{trim, FlightCondition, TrimOptions, TrimPoint, TrimResult};
use crate::error::{Error, Result};
use crate::model::aerodynamics::AeroModel;
use crate::model::equations::state;
use nalgebra::{Complex, Matrix4, SMatrix};
use rayon::prelude::*;

/// A closed range `start:stop:count` (both ends included).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// First value.
    pub start: f64,
    /// Last value.
    pub stop: f64,
    /// Number of values (>= 1; 1 means just `start`, which must equal `stop`).
    pub count: usize,
}

impl Range {
    /// Parse `start:stop:count` (or a single value); `name` names the option
    /// in errors. The range must be finite, not inverted (`start <= stop`) and
    /// not empty (`count >= 1`).
    pub fn parse(name: &str, s: &str) -> Result<Range> {
        let bad = |reason: String| Error::InvalidParameter {
            field: name.to_string(),
            reason,
        };
        let parts: Vec<&str> = s.split(':').collect();
        let num = |t: &str| -> Result<f64> {
            let v: f64 = t
                .trim()
                .parse()
                .map_err(|_| bad(format!("`{t}` is not a number (expected start:stop:count)")))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(bad(format!("`{t}` is not finite")))
            }
        };
        let r = match parts.as_slice() {
            [one] => {
                let v = num(one)?;
                Range {
                    start: v,
                    stop: v,
                    count: 1,
                }
            }
            [a, b, c] => {
                let count: usize = c.trim().parse().map_err(|_| {
                    bad(format!(
                        "count `{c}` is not a whole number (expected start:stop:count)"
                    ))
                })?;
                Range {
                    start: num(a)?,
                    stop: num(b)?,
                    count,
                }
            }
            _ => {
                return Err(bad(format!(
                    "`{s}`: expected start:stop:count or a single value"
                )))
            }
        };
        r.validate(name)?;
        Ok(r)
    }

    /// Check the range; `name` names it in errors.
    pub fn validate(&self, name: &str) -> Result<()> {
        let bad = |reason: String| Error::InvalidParameter {
            field: name.to_string(),
            reason,
        };
        if self.count == 0 {
            return Err(bad("empty range: count must be at least 1".into()));
        }
        if self.start > self.stop {
            return Err(bad(format!(
                "inverted range: start {} > stop {}",
                self.start, self.stop
            )));
        }
        if self.count == 1 && self.start != self.stop {
            return Err(bad("a count of 1 needs start = stop".into()));
        }
        Ok(())
    }

    /// The `i`-th value (`start + i (stop - start) / (count - 1)`).
    pub fn value(&self, i: usize) -> f64 {
        if self.count <= 1 {
            self.start
        } else if i + 1 == self.count {
            self.stop
        } else {
            self.start + (self.stop - self.start) * i as f64 / (self.count - 1) as f64
        }
    }
}

/// What a grid point gives: the trim, and the eigenvalues of the two 4x4
/// blocks of `A`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointResult {
    /// Angle of attack (rad).
    pub alpha: f64,
    /// Pitch angle (rad).
    pub theta: f64,
    /// Throttle (0..1).
    pub dt: f64,
    /// Elevator (rad).
    pub de: f64,
    /// Newton iterations.
    pub iterations: usize,
    /// Largest scaled residual.
    pub max_residual: f64,
    /// Eigenvalues `(re, im)` (1/s) of the `(U, W, q, theta)` block, sorted
    /// by real part then imaginary part, pairs exact conjugates.
    pub longitudinal: [(f64, f64); 4],
    /// Eigenvalues of the `(V, p, r, phi)` block.
    pub lateral: [(f64, f64); 4],
    /// The trimmed point (the next start of the chain).
    pub point: TrimPoint,
}

/// One grid point: its condition and its result or the reason it failed.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    /// Airspeed (m/s).
    pub speed: f64,
    /// Altitude (m).
    pub altitude: f64,
    /// The result, or the error message.
    pub result: std::result::Result<PointResult, String>,
}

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

fn eigenvalues_with(a: &Matrix4<f64>, guess: Option<&[(f64, f64); 4]>) -> [(f64, f64); 4] {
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
    let dist = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).hypot(a.1 - b.1);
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
                        let s = p.abs() + q.abs() + r.abs();
                        p /= s;
                        q /= s;
                        r /= s;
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
                                p /= x;
                                q /= x;
                                r /= x;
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
                            x = p / s;
                            y = q / s;
                            z = r / s;
                            q /= p;
                            r /= p;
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
    let scale = v.iter().map(|(r, i)| r.hypot(*i)).fold(1e-300, f64::max);
    for x in v.iter_mut() {
        if x.1.abs() <= 1e-13 * scale {
            x.1 = 0.0;
        }
        if x.0.hypot(x.1) <= 1e-14 * scale {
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
                    let d = (v[a].0 - w.0).hypot(v[a].1 + w.1);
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

/// Approximate eigenvalues `(longitudinal, lateral)` of the two 4x4
/// blocks, `(re, im)` in 1/s, for [`sweep_point_near`].
pub type Guess = ([(f64, f64); 4], [(f64, f64); 4]);

/// The start and the eigenvalues of the next point of a warm chain: the
/// last point's trim, and its eigenvalues predicted from the last two
/// (`2 e1 - e0`, entry by entry in their sorted order; the altitudes of a
/// chain are equally spaced, so this is the linear extrapolation), or the
/// last alone, or none (a cold start). The eigenvalues only steer the QR
/// shifts.
fn predict(prev: &[(TrimPoint, Guess)]) -> (Option<TrimPoint>, Option<Guess>) {
    let lin = |a: f64, b: f64| 2.0 * b - a;
    let eig = |a: &[(f64, f64); 4], b: &[(f64, f64); 4]| {
        std::array::from_fn(|k| (lin(a[k].0, b[k].0), lin(a[k].1, b[k].1)))
    };
    match prev {
        // (the trim starts from the last point: a start extrapolated like
        // the eigenvalues measured no faster)
        [.., (_, e0), (p1, e1)] => (Some(*p1), Some((eig(&e0.0, &e1.0), eig(&e0.1, &e1.1)))),
        [(p1, e1)] => (Some(*p1), Some(*e1)),
        [] => (None, None),
    }
}

/// Trim straight and level flight at `(v, h)` from `start` (the cold W2
/// start when `None`), linearize (one-pass dual numbers) and take the block
/// eigenvalues.
pub fn sweep_point<A: AeroModel + ModelChecks>(
    ac: &NonlinearAircraft<A>,
    v: f64,
    h: f64,
    start: Option<TrimPoint>,
) -> Result<(TrimResult, PointResult)> {
    sweep_point_near(ac, v, h, start, None)
}

/// [`sweep_point`] with approximate eigenvalues of the two blocks,
/// `(longitudinal, lateral)`, to steer their QR iterations
/// ([`eigenvalues4_near`]; the same eigenvalues to rounding, in fewer
/// iterations when the guesses are close). The warm chains of a sweep pass
/// a linear prediction from the two previous points.
pub fn sweep_point_near<A: AeroModel + ModelChecks>(
    ac: &NonlinearAircraft<A>,
    v: f64,
    h: f64,
    start: Option<TrimPoint>,
    guess: Option<&Guess>,
) -> Result<(TrimResult, PointResult)> {
    let opts = TrimOptions {
        start,
        ..TrimOptions::default()
    };
    let t = trim(ac, &FlightCondition::level(v, h), &opts)?;
    let lin = linearize_rigid_fast(&ac.at_density(t.rho), &t.state, &t.controls)?;
    let (lon, lat) = blocks(&lin.a);
    let p = PointResult {
        alpha: t.alpha,
        theta: t.state[state::THETA],
        dt: t.controls[0],
        de: t.controls[1],
        iterations: t.iterations,
        max_residual: t.max_residual,
        longitudinal: eigenvalues_with(&lon, guess.map(|g| &g.0)),
        lateral: eigenvalues_with(&lat, guess.map(|g| &g.1)),
        point: t.point,
    };
    let finite = |v: &[(f64, f64); 4]| v.iter().all(|(re, im)| re.is_finite() && im.is_finite());
    if !finite(&p.longitudinal) || !finite(&p.lateral) {
        return Err(Error::OutOfRange {
            field: "eigenvalues".into(),
            value: f64::NAN,
            reason: "the eigenvalues of A could not be computed (a non-finite or enormous entry, or no convergence of the QR iteration)".into(),
        });
    }
    Ok((t, p))
}

/// Longest warm-start chain of a sweep: along each speed row the trims
/// chain over at most this many consecutive altitudes, then the next
/// altitude starts cold. The chains are fixed by the grid alone, so the
/// results do not depend on the number of threads, and the sweep holds at
/// most `chunk * CHAIN_LENGTH` points in memory whatever the grid's size.
pub const CHAIN_LENGTH: usize = 256;

/// Altitudes `k0..k1` of one speed row: a warm-start chain (each trim
/// starts from the previous one; a failed point restarts the chain cold),
/// or every point cold when `warm` is false.
pub fn sweep_segment<A: AeroModel + ModelChecks>(
    ac: &NonlinearAircraft<A>,
    v: f64,
    altitudes: &Range,
    k0: usize,
    k1: usize,
    warm: bool,
) -> Vec<SweepPoint> {
    let mut out = Vec::with_capacity(k1.saturating_sub(k0));
    // the trim points and eigenvalues of the last two points of the chain
    // (warm only), oldest first
    let mut last: Vec<(TrimPoint, Guess)> = Vec::with_capacity(2);
    for k in k0..k1 {
        let h = altitudes.value(k);
        let r = if warm {
            let (start, guess) = predict(&last);
            sweep_point_near(ac, v, h, start, guess.as_ref())
        } else {
            sweep_point(ac, v, h, None)
        };
        let result = match r {
            Ok((_, p)) => {
                if last.len() == 2 {
                    last.remove(0);
                }
                last.push((p.point, (p.longitudinal, p.lateral)));
                Ok(p)
            }
            Err(e) => {
                last.clear();
                Err(e.to_string())
            }
        };
        out.push(SweepPoint {
            speed: v,
            altitude: h,
            result,
        });
    }
    out
}

/// One whole speed row, as [`sweep`] computes it: warm-start chains of at
/// most [`CHAIN_LENGTH`] altitudes (or every point cold when `warm` is
/// false).
pub fn sweep_row<A: AeroModel + ModelChecks>(
    ac: &NonlinearAircraft<A>,
    v: f64,
    altitudes: &Range,
    warm: bool,
) -> Vec<SweepPoint> {
    let mut out = Vec::with_capacity(altitudes.count);
    for (k0, k1) in segments(altitudes.count) {
        out.extend(sweep_segment(ac, v, altitudes, k0, k1, warm));
    }
    out
}

/// The chains `[k0, k1)` of a row of `n` altitudes.
fn segments(n: usize) -> impl Iterator<Item = (usize, usize)> {
    (0..n.div_ceil(CHAIN_LENGTH)).map(move |s| segment(s, n))
}

/// Chain `s` of a row of `n` altitudes: `[k0, k1)`.
fn segment(s: usize, n: usize) -> (usize, usize) {
    let k0 = s * CHAIN_LENGTH;
    (k0, (k0 + CHAIN_LENGTH).min(n))
}

/// Sweep the grid `speeds x altitudes` in row-major order (speed outer,
/// altitude inner). The work is cut into chains (a speed and at most
/// [`CHAIN_LENGTH`] consecutive altitudes, see [`sweep_segment`]), computed
/// in parallel `chunk` chains at a time and handed to `sink` in grid order,
/// so memory stays bounded (streaming) and the output does not depend on the
/// number of threads. Returns the number of points that trimmed. `sink` may
/// stop the sweep by returning an error (e.g. a write failure), which is
/// passed on.
pub fn sweep<A, F>(
    ac: &NonlinearAircraft<A>,
    speeds: &Range,
    altitudes: &Range,
    warm: bool,
    chunk: usize,
    mut sink: F,
) -> Result<usize>
where
    A: AeroModel + ModelChecks + Sync,
    F: FnMut(&[SweepPoint]) -> Result<()>,
{
    speeds.validate("speed")?;
    altitudes.validate("altitude")?;
    let chunk = chunk.max(1);
    let per_row = altitudes.count.div_ceil(CHAIN_LENGTH);
    let units = speeds.count * per_row;
    let mut trimmed = 0;
    let mut i0 = 0;
    while i0 < units {
        let i1 = (i0 + chunk).min(units);
        let parts: Vec<Vec<SweepPoint>> = (i0..i1)
            .into_par_iter()
            .map(|i| {
                let (row, s) = (i / per_row, i % per_row);
                let (k0, k1) = segment(s, altitudes.count);
                sweep_segment(ac, speeds.value(row), altitudes, k0, k1, warm)
            })
            .collect();
        for part in &parts {
            trimmed += part.iter().filter(|p| p.result.is_ok()).count();
            sink(part)?;
        }
        i0 = i1;
    }
    Ok(trimmed)
}

/// The CSV header of [`csv_row`].
pub fn csv_header() -> String {
    let mut h = String::from("speed,altitude,status,alpha,theta,dT,de,iterations,max_residual");
    for b in ["lon", "lat"] {
        for k in 1..=4 {
            h.push_str(&format!(",{b}{k}_re,{b}{k}_im"));
        }
    }
    h.push_str(",reason");
    h
}

fn num(x: f64) -> String {
    // shortest round-trip representation
    format!("{x:?}")
}

/// One CSV line for a point (17-significant-digit round-trip numbers; empty
/// fields and the reason, quoted, for a failed point).
pub fn csv_row(p: &SweepPoint) -> String {
    let mut s = format!("{},{}", num(p.speed), num(p.altitude));
    match &p.result {
        Ok(r) => {
            s.push_str(&format!(
                ",ok,{},{},{},{},{},{}",
                num(r.alpha),
                num(r.theta),
                num(r.dt),
                num(r.de),
                r.iterations,
                num(r.max_residual)
            ));
            for e in r.longitudinal.iter().chain(r.lateral.iter()) {
                s.push_str(&format!(",{},{}", num(e.0), num(e.1)));
            }
            s.push(',');
        }
        Err(reason) => {
            s.push_str(",failed,,,,,,");
            for _ in 0..16 {
                s.push(',');
            }
            s.push_str(&format!(",\"{}\"", reason.replace('"', "'")));
        }
    }
    s
}

/// One JSON object (a line of JSON Lines) for a point.
pub fn json_row(p: &SweepPoint) -> serde_json::Value {
    let pairs = |v: &[(f64, f64); 4]| v.iter().map(|e| [e.0, e.1]).collect::<Vec<_>>();
    match &p.result {
        Ok(r) => serde_json::json!({
            "speed": p.speed, "altitude": p.altitude, "status": "ok",
            "alpha": r.alpha, "theta": r.theta, "dT": r.dt, "de": r.de,
            "iterations": r.iterations, "max_residual": r.max_residual,
            "longitudinal": pairs(&r.longitudinal), "lateral": pairs(&r.lateral),
        }),
        Err(reason) => serde_json::json!({
            "speed": p.speed, "altitude": p.altitude, "status": "failed", "reason": reason,
        }),
    }
}

/// Complex eigenvalue helper for callers that want `Complex` values.
pub fn to_complex(v: &[(f64, f64); 4]) -> [Complex<f64>; 4] {
    v.map(|(r, i)| Complex::new(r, i))
}

#[cfg(test)]
mod tests {
    use super::*;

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

#[cfg(test)]
mod chain_tests {
    use super::*;

    fn trainer() -> NonlinearAircraft<crate::aero::buildup::BuildUp> {
        crate::io::aircraft_file::buildup::load(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/aircraft/trainer.toml"
        ))
        .expect("trainer loads")
    }

    fn collect(
        ac: &NonlinearAircraft<crate::aero::buildup::BuildUp>,
        chunk: usize,
    ) -> Vec<SweepPoint> {
        let speeds = Range::parse("speed", "50:60:2").unwrap();
        let alts = Range::parse("altitude", "0:3000:300").unwrap();
        let mut all = Vec::new();
        sweep(ac, &speeds, &alts, true, chunk, |part| {
            all.extend_from_slice(part);
            Ok(())
        })
        .unwrap();
        all
    }

    #[test]
    fn long_rows_are_cut_into_fixed_chains_independent_of_the_chunk() {
        let ac = trainer();
        let a = collect(&ac, 1);
        let b = collect(&ac, 7);
        assert_eq!(a.len(), 600);
        assert_eq!(a, b);
        // grid order: speed outer, altitude inner
        assert_eq!(a[299].speed, 50.0);
        assert_eq!(a[300].speed, 60.0);
        assert_eq!(a[300].altitude, 0.0);
        // the chain restarts cold at altitude index CHAIN_LENGTH: that point
        // equals a cold trim, its neighbour a warm one
        let alts = Range::parse("altitude", "0:3000:300").unwrap();
        let h = alts.value(CHAIN_LENGTH);
        let (_, cold) = sweep_point(&ac, 50.0, h, None).unwrap();
        assert_eq!(a[CHAIN_LENGTH].result.as_ref().unwrap(), &cold);
        let (_, cold_prev) = sweep_point(&ac, 50.0, alts.value(CHAIN_LENGTH - 1), None).unwrap();
        let warm_prev = a[CHAIN_LENGTH - 1].result.as_ref().unwrap();
        assert!(warm_prev.iterations < cold_prev.iterations);
        // and sweep_row gives the same row
        assert_eq!(sweep_row(&ac, 50.0, &alts, true), a[..300].to_vec());
    }
}
