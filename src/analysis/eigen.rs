//! Eigenvalues of the state matrices `A` (2.102), (2.109).

use nalgebra::{DMatrix, SMatrix};

/// Largest number of QR iterations of the Schur form before the eigenvalue
/// solve gives up (nalgebra's own default is unbounded).
pub const MAX_QR_ITERATIONS: usize = 10_000;

/// Eigenvalues of a real square matrix as `(re, im)` pairs (1/s for a state
/// matrix), each complex pair as exact conjugates, sorted by real part then
/// imaginary part. Computed from nalgebra's real Schur form.
///
/// A state whose column (or row) of `A` is exactly zero (a heading or a
/// position that nothing depends on) is an exact zero eigenvalue: it is
/// deflated first, so that repeated structural zeros (which form Jordan
/// blocks and would be computed as `+-1e-7` noise) are reported as exact
/// zeros.
///
/// A matrix with a non-finite entry, or one on which the QR iteration does
/// not converge within [`MAX_QR_ITERATIONS`], gives `N` NaN pairs instead of
/// looping: the callers' checks then name the non-finite result.
pub fn eigenvalues<const N: usize>(a: &SMatrix<f64, N, N>) -> Vec<(f64, f64)> {
    if a.iter().any(|x| !x.is_finite()) {
        return vec![(f64::NAN, f64::NAN); N];
    }
    let mut keep: Vec<usize> = (0..N).collect();
    let mut zeros = 0;
    loop {
        let pos = keep.iter().position(|&j| {
            keep.iter().all(|&i| a[(i, j)] == 0.0) || keep.iter().all(|&i| a[(j, i)] == 0.0)
        });
        match pos {
            Some(p) => {
                keep.remove(p);
                zeros += 1;
            }
            None => break,
        }
    }
    let n = keep.len();
    let mut v: Vec<(f64, f64)> = vec![(0.0, 0.0); zeros];
    if n > 0 {
        let d = DMatrix::from_fn(n, n, |i, j| a[(keep[i], keep[j])]);
        match d.try_schur(f64::EPSILON, MAX_QR_ITERATIONS) {
            Some(schur) => {
                let ev = schur.complex_eigenvalues();
                v.extend(ev.iter().map(|c| (c.re, c.im)));
            }
            None => return vec![(f64::NAN, f64::NAN); N],
        }
    }
    conjugate_pairs(v)
}

/// Make complex pairs exact conjugates (real parts and `|im|` averaged over
/// the pair), set imaginary parts below `1e-13` of the spectral radius to 0
/// and eigenvalues of modulus below `1e-14` of it to exactly 0 (a structural
/// zero such as the heading mode is computed as a few ulps), and sort by real
/// part, then by imaginary part.
pub fn conjugate_pairs(mut v: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    let scale = v
        .iter()
        .map(|(r, i)| r.hypot(*i))
        .fold(0.0, f64::max)
        .max(1e-300);
    for x in v.iter_mut() {
        if x.0.hypot(x.1) <= 1e-14 * scale {
            *x = (0.0, 0.0);
        }
    }
    let mut out = Vec::with_capacity(v.len());
    let mut used = vec![false; v.len()];
    for a in 0..v.len() {
        if used[a] {
            continue;
        }
        used[a] = true;
        if v[a].1.abs() <= 1e-13 * scale {
            v[a].1 = 0.0;
            out.push(v[a]);
            continue;
        }
        let mut best = None;
        let mut bd = f64::INFINITY;
        for (b, w) in v.iter().enumerate() {
            if !used[b] {
                let d = (v[a].0 - w.0).hypot(v[a].1 + w.1);
                if d < bd {
                    bd = d;
                    best = Some(b);
                }
            }
        }
        match best {
            Some(b) => {
                used[b] = true;
                let re = 0.5 * (v[a].0 + v[b].0);
                let im = 0.5 * (v[a].1.abs() + v[b].1.abs());
                out.push((re, -im));
                out.push((re, im));
            }
            None => out.push(v[a]),
        }
    }
    out.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.total_cmp(&y.1)));
    out
}
