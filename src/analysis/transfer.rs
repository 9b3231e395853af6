//! Single-input single-output transfer functions
//! `G(s) = y(s)/u(s) = c (sI - A)^-1 b + d` of a state-space model (issue
//! item 7): numerator and denominator polynomials in `s`, zeros, poles,
//! high-frequency and static gains.
//!
//! **Method.** The poles are the eigenvalues of `A` (real Schur form,
//! complex pairs as exact conjugates, [`crate::analysis::eigen::conjugate_pairs`]) and the
//! denominator is `prod (s - p)`, monic, with real coefficients. The zeros
//! are the eigenvalues of the zero dynamics (orthogonal transformations
//! only, no difference of two polynomials):
//!
//! * `d != 0`: `eig(A - b c / d)`, `n` zeros, numerator `d prod (s - z)`;
//! * `d = 0`, relative degree `r` (the first Markov parameter `c A^(r-1) b`
//!   that is not zero relative to `|c| |A^(r-1) b|`, tolerance
//!   [`ZERO_TOLERANCE`]): the `n - r` eigenvalues of `A` restricted to the
//!   kernel of `(c; c A; ...; c A^(r-1))` with the input `u = -c A^r x /
//!   (c A^(r-1) b)` that holds `y = 0`; numerator `c A^(r-1) b prod (s -
//!   z)`. This is what trims the leading (zero) coefficients of
//!   `det(sI - A + b c) - det(sI - A)`.
//!
//! **Structural cancellation** ([`Reduction::Structural`], the default of
//! the command line): states that the input cannot reach through the
//! non-zero entries of `A` and `b`, or that cannot reach the output through
//! `A` and `c`, are removed before the transfer function is computed. This
//! is exact (those modes cancel identically between numerator and
//! denominator): the heading `psi` for every output but `psi`, and, at a
//! reference where the model decouples, the lateral states for `q/de` (the
//! 9-state model then gives the longitudinal fourth-order `q/de`). It keys
//! on exact zeros of `A`, `b`, `c`; entries that are rounding-small but not
//! zero are kept (the pole-zero pair then nearly cancels instead).
//! [`Reduction::Full`] keeps every state: the denominator is then the
//! characteristic polynomial `det(sI - A)`.
//!
//! **Static gain** `G(0) = d - c A^-1 b` of the structurally reduced model
//! (whatever the [`Reduction`]: the cancellation is exact, so `G(0)` is the
//! same); it is [`StaticGain::Unbounded`] when that `A` is singular (1-norm condition
//! number above `1e14`): a pole at `s = 0` remains in the path from input to
//! output, an integrator such as `psi/dr` (the heading integrates the yaw
//! rate) or the height in a 12-state model; the step response then grows
//! without bound.
//!
//! Polynomials are `Vec<f64>` of coefficients, highest power first.

use crate::aero::stability_derivatives::DerivativeAircraft;
use crate::analysis::eigen::conjugate_pairs;
use crate::analysis::outputs::{derivative_aircraft_model, Output, StateSpace};
use crate::error::{Error, Result};
use crate::text::format_number;
use nalgebra::{Complex, DMatrix, DVector};
use serde_json::{json, Value};
use std::fmt::Write as _;

/// Relative tolerance below which a Markov parameter `c A^k b` counts as
/// zero: `|c A^k b| <= 1e-10 |c| |A^k b|` (2-norms).
pub const ZERO_TOLERANCE: f64 = 1e-10;

/// Largest 1-norm condition number of `A` for which the static gain is
/// computed (as [`crate::analysis::linearize::invert_checked`]).
pub const MAX_CONDITION: f64 = 1e14;

/// Which states take part in the transfer function.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reduction {
    /// Every state: the denominator is `det(sI - A)`.
    Full,
    /// Remove the states that are structurally unreachable from the input or
    /// unobservable at the output (exact cancellation; see the module docs).
    Structural,
}

/// The static (zero-frequency) gain of a transfer function.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StaticGain {
    /// `G(0) = d - c A^-1 b`, in output units per input unit.
    Finite(f64),
    /// `A` (after the reduction) is singular: a pole at `s = 0` (an
    /// integrator) remains between the input and the output.
    Unbounded,
}

impl StaticGain {
    /// The finite value, `None` when unbounded.
    pub fn value(self) -> Option<f64> {
        match self {
            StaticGain::Finite(g) => Some(g),
            StaticGain::Unbounded => None,
        }
    }
}

/// The numerator, denominator, zeros, poles and gains of one SISO transfer
/// function, without names (see [`siso`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Siso {
    /// Numerator coefficients, highest power first (`[0]` when `G = 0`).
    pub num: Vec<f64>,
    /// Denominator coefficients, highest power first, monic.
    pub den: Vec<f64>,
    /// Zeros `(re, im)` (1/s), complex pairs as exact conjugates.
    pub zeros: Vec<(f64, f64)>,
    /// Poles `(re, im)` (1/s): the eigenvalues of `A`.
    pub poles: Vec<(f64, f64)>,
    /// The leading numerator coefficient: `d` when `d != 0`, else the first
    /// non-zero Markov parameter `c A^(r-1) b` (0 when `G = 0`).
    pub gain: f64,
    /// Relative degree `deg den - deg num` (0 when `d != 0`; `None` when
    /// `G = 0`).
    pub relative_degree: Option<usize>,
    /// `G(0)`.
    pub static_gain: StaticGain,
}

/// A named SISO transfer function `output(s)/input(s)` of a model.
#[derive(Debug, Clone, PartialEq)]
pub struct TransferFunction {
    /// Output name (row of `C`).
    pub output: String,
    /// Output unit.
    pub output_unit: String,
    /// Input name (column of `B`).
    pub input: String,
    /// Input unit.
    pub input_unit: String,
    /// The polynomials, roots and gains.
    pub siso: Siso,
    /// The states that took part (all of them for [`Reduction::Full`]).
    pub states: Vec<String>,
    /// The states removed by [`Reduction::Structural`] (their modes cancel).
    pub cancelled: Vec<String>,
}

impl TransferFunction {
    /// `G(s)` from the polynomials, `num(s) / den(s)`.
    pub fn eval(&self, s: Complex<f64>) -> Complex<f64> {
        polyval(&self.siso.num, s) / polyval(&self.siso.den, s)
    }

    /// The JSON form: `{"output", "input", "output_unit", "input_unit",
    /// "num", "den", "zeros": [[re, im]...], "poles": [[re, im]...], "gain",
    /// "relative_degree", "static_gain" (null when unbounded), "states",
    /// "cancelled"}`; numbers round-trip exactly.
    pub fn to_json(&self) -> Value {
        let pairs = |v: &[(f64, f64)]| v.iter().map(|(r, i)| json!([r, i])).collect::<Vec<_>>();
        json!({
            "output": self.output,
            "input": self.input,
            "output_unit": self.output_unit,
            "input_unit": self.input_unit,
            "num": self.siso.num,
            "den": self.siso.den,
            "zeros": pairs(&self.siso.zeros),
            "poles": pairs(&self.siso.poles),
            "gain": self.siso.gain,
            "relative_degree": self.siso.relative_degree,
            "static_gain": self.siso.static_gain.value(),
            "states": self.states,
            "cancelled": self.cancelled,
        })
    }
}

/// The transfer function `output/input` of a model, by names (e.g. `"q"`,
/// `"de"`), with the chosen [`Reduction`]. Errors: an unknown name
/// ([`Error::InvalidParameter`] listing the names), an invalid model, or a
/// non-finite matrix entry.
pub fn transfer_function(
    ss: &StateSpace,
    output: &str,
    input: &str,
    reduction: Reduction,
) -> Result<TransferFunction> {
    ss.validate()?;
    let i = ss.output_index(output)?;
    let j = ss.input_index(input)?;
    let (n, _, _) = ss.dims();
    let b = DVector::from_fn(n, |k, _| ss.b[(k, j)]);
    let c = DVector::from_fn(n, |k, _| ss.c[(i, k)]);
    let d = ss.d[(i, j)];
    let keep: Vec<usize> = match reduction {
        Reduction::Full => (0..n).collect(),
        Reduction::Structural => structural_reduction(&ss.a, &b, &c),
    };
    let ar = ss.a.select_rows(&keep).select_columns(&keep);
    let br = b.select_rows(&keep);
    let cr = c.select_rows(&keep);
    let res = siso(&ar, &br, &cr, d)?;
    Ok(TransferFunction {
        output: ss.outputs[i].clone(),
        output_unit: ss.output_units[i].clone(),
        input: ss.inputs[j].clone(),
        input_unit: ss.input_units[j].clone(),
        siso: res,
        states: keep.iter().map(|&k| ss.states[k].clone()).collect(),
        cancelled: (0..n)
            .filter(|k| !keep.contains(k))
            .map(|k| ss.states[k].clone())
            .collect(),
    })
}

/// The transfer function `output/input` of a stability-derivative aircraft
/// at its reference: the full 9-state body-axis model with every output of
/// [`Output::ALL`] ([`derivative_aircraft_model`]), then
/// [`transfer_function`]. Output names `Va, alpha, beta, gamma, hdot, nz,
/// ny, U, V, W, p, q, r, phi, theta, psi`; inputs `dT, de, da, dr`. With
/// [`Reduction::Structural`] a decoupled reference gives the longitudinal
/// or lateral order.
pub fn aircraft_transfer_function(
    ac: &DerivativeAircraft,
    output: &str,
    input: &str,
    reduction: Reduction,
) -> Result<TransferFunction> {
    let ss = derivative_aircraft_model(ac, &Output::ALL)?;
    transfer_function(&ss, output, input, reduction)
}

/// The states (indices, ascending) of `(A, b, c)` that are structurally
/// reachable from the input and structurally observable at the output:
/// reachable states are those with `b_i != 0` and, repeatedly, every `i`
/// with `A[i][j] != 0` for a reachable `j`; observable states, within those,
/// are those with `c_j != 0` and every `j` with `A[i][j] != 0` for an
/// observable `i`. Removing the others leaves `c (sI - A)^-1 b` unchanged
/// exactly.
pub fn structural_reduction(a: &DMatrix<f64>, b: &DVector<f64>, c: &DVector<f64>) -> Vec<usize> {
    let n = a.nrows();
    let mut reach: Vec<bool> = (0..n).map(|i| b[i] != 0.0).collect();
    let mut changed = true;
    while changed {
        changed = false;
        for i in 0..n {
            if !reach[i] && (0..n).any(|j| reach[j] && a[(i, j)] != 0.0) {
                reach[i] = true;
                changed = true;
            }
        }
    }
    let mut obs: Vec<bool> = (0..n).map(|j| reach[j] && c[j] != 0.0).collect();
    changed = true;
    while changed {
        changed = false;
        for j in 0..n {
            if reach[j] && !obs[j] && (0..n).any(|i| obs[i] && a[(i, j)] != 0.0) {
                obs[j] = true;
                changed = true;
            }
        }
    }
    (0..n).filter(|&k| obs[k]).collect()
}

/// Eigenvalues of a dynamic-size real matrix as `(re, im)`, conjugate pairs
/// exact ([`conjugate_pairs`]); empty for a `0 x 0` matrix. A row or column
/// of exact zeros (the heading `psi`, which nothing depends on) is deflated
/// first: it gives an eigenvalue exactly 0 (`det(sI - A) = s det(sI - A')`
/// with that row and column removed), not a rounding-size one.
pub fn eigenvalues_dyn(a: &DMatrix<f64>) -> Vec<(f64, f64)> {
    let mut keep: Vec<usize> = (0..a.nrows()).collect();
    let mut zeros = 0;
    while let Some(k) = keep.iter().position(|&j| {
        keep.iter().all(|&i| a[(i, j)] == 0.0) || keep.iter().all(|&i| a[(j, i)] == 0.0)
    }) {
        keep.remove(k);
        zeros += 1;
    }
    let mut ev: Vec<(f64, f64)> = vec![(0.0, 0.0); zeros];
    if !keep.is_empty() {
        let r = a.select_rows(&keep).select_columns(&keep);
        ev.extend(r.complex_eigenvalues().iter().map(|z| (z.re, z.im)));
    }
    conjugate_pairs(ev)
}

fn check_finite(what: &str, m: &[f64]) -> Result<()> {
    if let Some(v) = m.iter().find(|v| !v.is_finite()) {
        return Err(Error::InvalidParameter {
            field: what.into(),
            reason: format!("has a non-finite entry {v}"),
        });
    }
    Ok(())
}

/// The transfer function `c (sI - A)^-1 b + d` of a SISO system (`b` the
/// input column, `c` the output row, both as vectors of length `n`), by the
/// method of the module docs. Errors on non-square or mismatched sizes and
/// non-finite entries ([`Error::InvalidParameter`]).
pub fn siso(a: &DMatrix<f64>, b: &DVector<f64>, c: &DVector<f64>, d: f64) -> Result<Siso> {
    let n = a.nrows();
    if a.ncols() != n || b.len() != n || c.len() != n {
        return Err(Error::InvalidParameter {
            field: "A, b, c".into(),
            reason: format!(
                "sizes {}x{}, {}, {} do not form a system",
                a.nrows(),
                a.ncols(),
                b.len(),
                c.len()
            ),
        });
    }
    check_finite("A", a.as_slice())?;
    check_finite("b", b.as_slice())?;
    check_finite("c", c.as_slice())?;
    check_finite("d", &[d])?;
    let poles = eigenvalues_dyn(a);
    let den = poly_from_roots(1.0, &poles);
    let (gain, zeros, relative_degree) = if d != 0.0 {
        let az = a - b * c.transpose() / d;
        (d, eigenvalues_dyn(&az), Some(0))
    } else {
        match zero_dynamics(a, b, c) {
            Some((k, z, r)) => (k, z, Some(r)),
            None => (0.0, Vec::new(), None),
        }
    };
    let num = if gain == 0.0 {
        vec![0.0]
    } else {
        poly_from_roots(gain, &zeros)
    };
    // exact cancellation leaves G(0) unchanged and removes e.g. the heading
    // integrator from paths that do not see it
    let keep = structural_reduction(a, b, c);
    let static_gain = static_gain(
        &a.select_rows(&keep).select_columns(&keep),
        &b.select_rows(&keep),
        &c.select_rows(&keep),
        d,
    );
    Ok(Siso {
        num,
        den,
        zeros,
        poles,
        gain,
        relative_degree,
        static_gain,
    })
}

/// `(leading coefficient c A^(r-1) b, zeros, relative degree r)`.
type ZeroDynamics = (f64, Vec<(f64, f64)>, usize);

/// The [`ZeroDynamics`] of a strictly proper system, `None` when every
/// Markov parameter is zero (then `G = 0`).
fn zero_dynamics(a: &DMatrix<f64>, b: &DVector<f64>, c: &DVector<f64>) -> Option<ZeroDynamics> {
    let n = a.nrows();
    let nc = c.norm();
    let mut v = b.clone();
    let mut rows: Vec<DVector<f64>> = Vec::new(); // c A^k as columns
    let mut w = c.clone();
    for k in 0..n {
        let h = c.dot(&v);
        rows.push(w.clone());
        if h != 0.0 && h.abs() > ZERO_TOLERANCE * nc * v.norm() {
            let r = k + 1;
            if r == n {
                return Some((h, Vec::new(), r));
            }
            // orthonormal basis of the kernel of (c; cA; ...; cA^(r-1))
            let mut wide = DMatrix::<f64>::zeros(n, r + n);
            for (col, row) in rows.iter().enumerate() {
                wide.set_column(col, row);
            }
            for i in 0..n {
                wide[(i, r + i)] = 1.0;
            }
            let q = wide.qr().q();
            let q2 = q.columns(r, n - r).into_owned();
            // u = -cA^r x / h holds y = 0: x' = (I - b w^T / h) A x, w = cA^(r-1)
            let p = DMatrix::<f64>::identity(n, n) - b * w.transpose() / h;
            let z = q2.transpose() * p * a * &q2;
            return Some((h, eigenvalues_dyn(&z), r));
        }
        v = a * v;
        w = a.transpose() * w;
    }
    None
}

fn norm1(m: &DMatrix<f64>) -> f64 {
    m.column_iter()
        .map(|c| c.iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

fn static_gain(a: &DMatrix<f64>, b: &DVector<f64>, c: &DVector<f64>, d: f64) -> StaticGain {
    if a.nrows() == 0 {
        return StaticGain::Finite(d);
    }
    match a.clone().try_inverse() {
        Some(inv) => {
            let cond = norm1(a) * norm1(&inv);
            if !cond.is_finite() || cond > MAX_CONDITION {
                return StaticGain::Unbounded;
            }
            StaticGain::Finite(d - c.dot(&(inv * b)))
        }
        None => StaticGain::Unbounded,
    }
}

/// The real polynomial `k prod (s - r_i)` (highest power first) of roots
/// that come in exact conjugate pairs (as [`conjugate_pairs`] gives them):
/// each pair with `im > 0` contributes `s^2 - 2 re s + re^2 + im^2`, its
/// partner (`im < 0`) is skipped, real roots give `s - re`.
pub fn poly_from_roots(k: f64, roots: &[(f64, f64)]) -> Vec<f64> {
    let mut p = vec![k];
    let mul = |p: &Vec<f64>, f: &[f64]| {
        let mut out = vec![0.0; p.len() + f.len() - 1];
        for (i, a) in p.iter().enumerate() {
            for (j, b) in f.iter().enumerate() {
                out[i + j] += a * b;
            }
        }
        out
    };
    for &(re, im) in roots {
        if im > 0.0 {
            p = mul(&p, &[1.0, -2.0 * re, re * re + im * im]);
        } else if im == 0.0 {
            p = mul(&p, &[1.0, -re]);
        }
    }
    p
}

/// `p(s)` by Horner's rule (coefficients highest power first; 0 for an
/// empty polynomial).
pub fn polyval(p: &[f64], s: Complex<f64>) -> Complex<f64> {
    p.iter().fold(Complex::new(0.0, 0.0), |acc, &c| {
        acc * s + Complex::new(c, 0.0)
    })
}

/// `p` without its leading coefficients that are zero relative to the
/// largest one: `|p_i| <= rel_tol max |p|`. An all-zero polynomial gives
/// `[0]`.
pub fn trim_leading(p: &[f64], rel_tol: f64) -> Vec<f64> {
    let scale = p.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    match p.iter().position(|x| x.abs() > rel_tol * scale) {
        Some(i) if scale > 0.0 => p[i..].to_vec(),
        _ => vec![0.0],
    }
}

/// The roots `(re, im)` of a real polynomial (highest power first), as the
/// eigenvalues of its companion matrix, conjugate pairs exact. Leading
/// coefficients zero relative to the largest (`1e-14`) are trimmed first;
/// a constant polynomial has no roots. Errors on a non-finite coefficient.
pub fn polynomial_roots(p: &[f64]) -> Result<Vec<(f64, f64)>> {
    check_finite("polynomial", p)?;
    let q = trim_leading(p, 1e-14);
    let n = q.len() - 1;
    if n == 0 {
        return Ok(Vec::new());
    }
    let mut comp = DMatrix::<f64>::zeros(n, n);
    for j in 0..n {
        comp[(0, j)] = -q[j + 1] / q[0];
    }
    for i in 1..n {
        comp[(i, i - 1)] = 1.0;
    }
    Ok(eigenvalues_dyn(&comp))
}

/// `c (sI - A)^-1 b + d` at a complex `s` by a complex LU solve (a second
/// method beside the polynomials); `None` when `sI - A` is singular or the
/// sizes do not match.
pub fn frequency_response(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    c: &DVector<f64>,
    d: f64,
    s: Complex<f64>,
) -> Option<Complex<f64>> {
    let n = a.nrows();
    if a.ncols() != n || b.len() != n || c.len() != n {
        return None;
    }
    let m = DMatrix::from_fn(n, n, |i, j| {
        let diag = if i == j { s } else { Complex::new(0.0, 0.0) };
        diag - Complex::new(a[(i, j)], 0.0)
    });
    let bc = b.map(|x| Complex::new(x, 0.0));
    let x = m.lu().solve(&bc)?;
    let y = (0..n).fold(Complex::new(d, 0.0), |acc, k| acc + x[k] * c[k]);
    y.is_finite().then_some(y)
}

/// A polynomial in `s` as text, `-1.5 s^2 + 3 s - 2`, numbers by
/// [`format_number`] (`digits` significant, or lossless when `None`).
pub fn format_poly(p: &[f64], digits: Option<usize>) -> String {
    let n = p.len();
    let mut out = String::new();
    for (i, &c) in p.iter().enumerate() {
        let pow = n - 1 - i;
        if c == 0.0 && n > 1 {
            continue;
        }
        let mag = format_number(c.abs(), digits);
        let sign_neg = c.is_sign_negative() && c != 0.0;
        if out.is_empty() {
            if sign_neg {
                out.push('-');
            }
        } else {
            out.push_str(if sign_neg { " - " } else { " + " });
        }
        let var = match pow {
            0 => String::new(),
            1 => "s".into(),
            k => format!("s^{k}"),
        };
        if var.is_empty() {
            out.push_str(&mag);
        } else if c.abs() == 1.0 {
            out.push_str(&var);
        } else {
            let _ = write!(out, "{mag} {var}");
        }
    }
    if out.is_empty() {
        out.push('0');
    }
    out
}

fn format_roots(r: &[(f64, f64)], digits: Option<usize>) -> String {
    if r.is_empty() {
        return "none".into();
    }
    r.iter()
        .filter(|(_, im)| *im >= 0.0)
        .map(|&(re, im)| {
            if im == 0.0 {
                format_number(re, digits)
            } else {
                format!(
                    "{} +- {}j",
                    format_number(re, digits),
                    format_number(im, digits)
                )
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The transfer function as text, for people:
///
/// ```text
/// q/de = (-11.5 s^3 - 5.25 s^2 - 0.03 s) / (s^4 + 5.01 s^3 + ...)   [rad/s per rad]
///   zeros (1/s): ...
///   poles (1/s): ...
///   gain (leading numerator coefficient): ...
///   static gain: ... rad/s per rad (or: unbounded, a pole at s = 0 ...)
///   states: U, W, q, theta; cancelled (structural): V, p, r, phi, psi
/// ```
/// Numbers with `digits` significant digits, or lossless (shortest
/// round-trip) when `None`.
pub fn format_tf(tf: &TransferFunction, digits: Option<usize>) -> String {
    let s = &tf.siso;
    let units = format!(
        "{} per {}",
        unit_or_1(&tf.output_unit),
        unit_or_1(&tf.input_unit)
    );
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{}/{} = ({}) / ({})   [{units}]",
        tf.output,
        tf.input,
        format_poly(&s.num, digits),
        format_poly(&s.den, digits)
    );
    let _ = writeln!(out, "  zeros (1/s): {}", format_roots(&s.zeros, digits));
    let _ = writeln!(out, "  poles (1/s): {}", format_roots(&s.poles, digits));
    let rd = match s.relative_degree {
        Some(r) => format!("relative degree {r}"),
        None => "the transfer function is identically zero".into(),
    };
    let _ = writeln!(
        out,
        "  gain (leading numerator coefficient): {} ({rd})",
        format_number(s.gain, digits)
    );
    match s.static_gain {
        StaticGain::Finite(g) => {
            let _ = writeln!(
                out,
                "  static gain G(0): {} {units}",
                format_number(g, digits)
            );
        }
        StaticGain::Unbounded => {
            let _ = writeln!(
                out,
                "  static gain G(0): unbounded (A singular: a pole at s = 0, an integrator, remains between {} and {})",
                tf.input, tf.output
            );
        }
    }
    let cancelled = if tf.cancelled.is_empty() {
        String::new()
    } else {
        format!(
            "; cancelled (structurally unreachable or unobservable): {}",
            tf.cancelled.join(", ")
        )
    };
    let states = if tf.states.is_empty() {
        "none".to_string()
    } else {
        tf.states.join(", ")
    };
    let _ = writeln!(out, "  states: {states}{cancelled}");
    out
}

fn unit_or_1(u: &str) -> &str {
    if u.is_empty() {
        "1"
    } else {
        u
    }
}
