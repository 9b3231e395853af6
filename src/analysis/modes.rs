//! Modal analysis of the decoupled models (2.102), (2.109): eigenvalues,
//! eigenvectors, the modes named by their physics, and the classic
//! approximations beside them.
//!
//! Modes are named from their eigenvectors, not from their position in a
//! sorted list: in the longitudinal variables `(u, alpha, q, theta)` the
//! phugoid is the pair with the larger speed content `|u| / (|u| + |alpha|)`
//! and the short period the other; in the lateral variables `(beta, p, r,
//! phi, psi)` the heading mode is the zero root carried by `psi`, the Dutch
//! roll the oscillatory pair with the larger sideslip content, the roll
//! subsidence the faster of the two remaining real roots and the spiral the
//! slower. Cases outside that pattern are named as what they are:
//! `phugoid (aperiodic)`, `short period (aperiodic)`, `dutch roll
//! (aperiodic)`, and `roll-spiral oscillation` (the lateral phugoid, when roll
//! and spiral couple into a complex pair).
//!
//! The 12-state model with position ([`crate::analysis::position`]) has the same
//! modes and four more roots: `height` (the slow real root carried by the
//! altitude, from the density gradient), and the neutral `heading`, `north
//! position` and `east position` ([`twelve_state_modes`]).

use crate::analysis::eigen::eigenvalues;
use crate::analysis::linearize::Linearization;
use nalgebra::{Complex, DMatrix, DVector, SMatrix};

/// One mode: an eigenvalue (or a conjugate pair, listed once with `im >= 0`)
/// of a state matrix, its characteristics and its shape.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// The physical name (`short period`, `phugoid`, `roll`, `spiral`,
    /// `dutch roll`, `heading`, ...).
    pub name: String,
    /// Eigenvalue `(re, im)` (1/s), `im >= 0` for a pair.
    pub eigenvalue: (f64, f64),
    /// Natural frequency `wn = |lambda|` (rad/s).
    pub wn: f64,
    /// Damping ratio `zeta = -re / |lambda|` (1 for a stable real root, -1
    /// for an unstable one, 0 for a zero root).
    pub zeta: f64,
    /// Period `2 pi / im` (s); `None` for a real root.
    pub period: Option<f64>,
    /// Time to half amplitude `ln 2 / (-re)` (s); negative means time to
    /// double; `None` for `re = 0`.
    pub t_half: Option<f64>,
    /// The state on which the shape is normalized (its component is 1, phase 0).
    pub normalized_on: &'static str,
    /// Mode shape: for each state, magnitude (in the state's units per unit
    /// of `normalized_on`) and phase (deg).
    pub shape: Vec<(&'static str, f64, f64)>,
}

/// The characteristics of an eigenvalue: `(wn, zeta, period, t_half)`.
pub fn characteristics(re: f64, im: f64) -> (f64, f64, Option<f64>, Option<f64>) {
    let wn = re.hypot(im);
    let zeta = if wn > 0.0 { -re / wn } else { 0.0 };
    let period = if im.abs() > 0.0 {
        Some(2.0 * std::f64::consts::PI / im.abs())
    } else {
        None
    };
    let t_half = if re != 0.0 {
        Some(std::f64::consts::LN_2 / (-re))
    } else {
        None
    };
    (wn, zeta, period, t_half)
}

/// The right eigenvector of `a` for the eigenvalue `lambda`: the right
/// singular vector of `a - lambda I` for its smallest singular value
/// (satisfies `A v = lambda v` to rounding for a simple eigenvalue).
pub fn eigenvector<const N: usize>(
    a: &SMatrix<f64, N, N>,
    lambda: (f64, f64),
) -> Vec<Complex<f64>> {
    let l = Complex::new(lambda.0, lambda.1);
    let m = DMatrix::from_fn(N, N, |i, j| {
        Complex::new(a[(i, j)], 0.0) - if i == j { l } else { Complex::new(0.0, 0.0) }
    });
    let svd = m.svd(false, true);
    let vt = match svd.v_t {
        Some(v) => v,
        None => return vec![Complex::new(0.0, 0.0); N],
    };
    let k = svd
        .singular_values
        .iter()
        .enumerate()
        .min_by(|x, y| x.1.total_cmp(y.1))
        .map(|x| x.0)
        .unwrap_or(0);
    (0..N).map(|j| vt[(k, j)].conj()).collect()
}

fn shape_of(
    names: &[&'static str],
    v: &[Complex<f64>],
    on: usize,
) -> Vec<(&'static str, f64, f64)> {
    let pivot = if v[on].norm() > 0.0 {
        v[on]
    } else {
        Complex::new(1.0, 0.0)
    };
    names
        .iter()
        .zip(v)
        .map(|(n, c)| {
            let z = c / pivot;
            (*n, z.norm(), z.arg().to_degrees())
        })
        .collect()
}

struct Root {
    re: f64,
    im: f64,
    v: Vec<Complex<f64>>,
}

fn roots<const N: usize>(a: &SMatrix<f64, N, N>) -> Vec<Root> {
    eigenvalues(a)
        .into_iter()
        .filter(|(_, im)| *im >= 0.0)
        .map(|(re, im)| Root {
            re,
            im,
            v: eigenvector(a, (re, im)),
        })
        .collect()
}

fn make_mode(name: &str, r: &Root, names: &[&'static str], on: usize) -> Mode {
    let (wn, zeta, period, t_half) = characteristics(r.re, r.im);
    Mode {
        name: name.to_string(),
        eigenvalue: (r.re, r.im),
        wn,
        zeta,
        period,
        t_half,
        normalized_on: names[on],
        shape: shape_of(names, &r.v, on),
    }
}

/// Names of the longitudinal roots (eigenvectors in the chapter's `(u,
/// alpha, q, theta)`, a pair once): the roots worth two eigenvalues with the
/// highest speed content `|u| / (|u| + |alpha|)` are the phugoid, the rest
/// the short period; `(aperiodic)` for real roots. Indices into `rs`.
fn longitudinal_names(rs: &[&Root]) -> Vec<(usize, String)> {
    let speed = |r: &Root| {
        let (u, a) = (r.v[0].norm(), r.v[1].norm());
        if u + a > 0.0 {
            u / (u + a)
        } else {
            0.0
        }
    };
    let mut ranked: Vec<usize> = (0..rs.len()).collect();
    ranked.sort_by(|&x, &y| speed(rs[y]).total_cmp(&speed(rs[x])));
    let mut out = Vec::new();
    // the phugoid takes the highest-speed-content roots worth two
    // eigenvalues; the rest is the short period
    let mut taken = 0;
    for i in ranked {
        let r = rs[i];
        let count = if r.im > 0.0 { 2 } else { 1 };
        let phugoid = if r.im > 0.0 { taken == 0 } else { taken < 2 };
        let base = if phugoid { "phugoid" } else { "short period" };
        let name = if r.im > 0.0 {
            base.to_string()
        } else {
            format!("{base} (aperiodic)")
        };
        out.push((i, name));
        taken += count;
    }
    out
}

/// The modes of the longitudinal model in the chapter's variables `(u,
/// alpha, q, theta)` (2.99a): phugoid and short period (or their aperiodic
/// forms). Shapes normalized on `theta`.
pub fn longitudinal_modes(lon: &Linearization<4, 2>) -> Vec<Mode> {
    let rs = roots(&lon.a);
    let refs: Vec<&Root> = rs.iter().collect();
    let mut out: Vec<Mode> = longitudinal_names(&refs)
        .into_iter()
        .map(|(i, name)| make_mode(&name, &rs[i], &LON_NAMES, 3))
        .collect();
    out.sort_by(|a, b| b.wn.total_cmp(&a.wn));
    out
}

const LON_NAMES: [&str; 4] = ["u", "alpha", "q", "theta"];
const LAT_NAMES: [&str; 5] = ["beta", "p", "r", "phi", "psi"];

/// Names of the lateral roots (eigenvectors in the chapter's `(beta, p, r,
/// phi, psi)`, a pair once), in output order: the heading is the real root
/// with the largest `psi` share, the Dutch roll the pair with the larger
/// sideslip share `|beta| / (|beta| + |phi|)`, roll the faster and spiral
/// the slower of two remaining real roots; otherwise `roll-spiral
/// oscillation`, `dutch roll (aperiodic)`, `lateral oscillation`, `lateral
/// (real)`. Indices into `rs`.
fn lateral_names(rs: &[&Root]) -> Vec<(usize, String)> {
    let psi_share = |r: &Root| {
        let tot: f64 = r.v.iter().map(|c| c.norm()).sum();
        if tot > 0.0 {
            r.v[4].norm() / tot
        } else {
            0.0
        }
    };
    let beta_share = |r: &Root| {
        let (b, ph) = (r.v[0].norm(), r.v[3].norm());
        if b + ph > 0.0 {
            b / (b + ph)
        } else {
            0.0
        }
    };
    // heading: the real root with the largest psi share
    let heading = (0..rs.len())
        .filter(|&i| rs[i].im == 0.0)
        .max_by(|&a, &b| psi_share(rs[a]).total_cmp(&psi_share(rs[b])));
    let mut out: Vec<(usize, String)> = Vec::new();
    if let Some(h) = heading {
        out.push((h, "heading".into()));
    }
    let rest: Vec<usize> = (0..rs.len()).filter(|&i| Some(i) != heading).collect();
    let pairs: Vec<usize> = rest.iter().copied().filter(|&i| rs[i].im > 0.0).collect();
    let reals: Vec<usize> = rest.iter().copied().filter(|&i| rs[i].im == 0.0).collect();
    match (pairs.len(), reals.len()) {
        (1, 2) => {
            out.push((pairs[0], "dutch roll".into()));
            let (fast, slow) = if rs[reals[0]].re.abs() >= rs[reals[1]].re.abs() {
                (reals[0], reals[1])
            } else {
                (reals[1], reals[0])
            };
            out.push((fast, "roll".into()));
            out.push((slow, "spiral".into()));
        }
        (2, 0) => {
            let (dr, rso) = if beta_share(rs[pairs[0]]) >= beta_share(rs[pairs[1]]) {
                (pairs[0], pairs[1])
            } else {
                (pairs[1], pairs[0])
            };
            out.push((dr, "dutch roll".into()));
            out.push((rso, "roll-spiral oscillation".into()));
        }
        _ => {
            // all real (or an odd pattern): the two roots with the largest
            // sideslip content are an aperiodic Dutch roll
            let mut rr = rest.clone();
            rr.sort_by(|&a, &b| beta_share(rs[b]).total_cmp(&beta_share(rs[a])));
            let start = out.len();
            for (k, &i) in rr.iter().enumerate() {
                let name = if rs[i].im > 0.0 {
                    "lateral oscillation".to_string()
                } else if k < 2 && rr.len() == 4 {
                    "dutch roll (aperiodic)".to_string()
                } else {
                    "lateral (real)".to_string()
                };
                out.push((i, name));
            }
            // the two non-Dutch-roll reals: roll is the faster
            let idx: Vec<usize> = (start..out.len())
                .filter(|&k| out[k].1 == "lateral (real)")
                .collect();
            if idx.len() == 2 {
                let (a, b) = (idx[0], idx[1]);
                let (fast, slow) = if rs[out[a].0].re.abs() >= rs[out[b].0].re.abs() {
                    (a, b)
                } else {
                    (b, a)
                };
                out[fast].1 = "roll".into();
                out[slow].1 = "spiral".into();
            }
        }
    }
    out
}

/// The modes of the lateral-directional model in the chapter's variables
/// `(beta, p, r, phi, psi)` (2.106a): heading, roll, spiral, Dutch roll (or
/// a roll-spiral oscillation, or an aperiodic Dutch roll). Shapes normalized
/// on `phi` (on `psi` for the heading mode).
pub fn lateral_modes(lat: &Linearization<5, 2>) -> Vec<Mode> {
    let rs = roots(&lat.a);
    let refs: Vec<&Root> = rs.iter().collect();
    lateral_names(&refs)
        .into_iter()
        .map(|(i, name)| {
            let on = if name == "heading" { 4 } else { 3 };
            make_mode(&name, &rs[i], &LAT_NAMES, on)
        })
        .collect()
}

/// The modes of the 12-state model ([`crate::analysis::position`]), in three groups.
#[derive(Debug, Clone, PartialEq)]
pub struct TwelveStateModes {
    /// Short period, phugoid (or their aperiodic forms), sorted by
    /// decreasing natural frequency, then `height`.
    pub longitudinal: Vec<Mode>,
    /// `heading`, then the Dutch roll, roll and spiral (or the other
    /// lateral patterns of [`lateral_modes`]).
    pub lateral: Vec<Mode>,
    /// The neutral position modes `north position` and `east position`, and
    /// any other exactly zero root (`neutral`).
    pub position: Vec<Mode>,
}

impl TwelveStateModes {
    /// Every mode: longitudinal, lateral, position.
    pub fn all(&self) -> Vec<&Mode> {
        self.longitudinal
            .iter()
            .chain(&self.lateral)
            .chain(&self.position)
            .collect()
    }
}

/// The potential-energy share of a longitudinal root of the 12-state model,
/// `g |dh| / (g |dh| + Vref |dv|)`: the first-order change of the specific
/// potential energy `g h` against that of the kinetic energy `|v|^2 / 2`
/// (J/kg, with `|dv|` the magnitude of the body-velocity perturbation).
/// Near 1 for the height mode (an altitude change at almost constant
/// speed), about 1/2 for the phugoid (the exchange of the two), small for
/// the short period.
pub fn potential_energy_share(v: &[Complex<f64>], vref: f64, g: f64) -> f64 {
    use crate::analysis::position::DOWN;
    use crate::model::equations::state;
    let ep = g * v[DOWN].norm();
    let dv = (v[state::U].norm_sqr() + v[state::V].norm_sqr() + v[state::W].norm_sqr()).sqrt();
    let ek = vref * dv;
    if ep + ek > 0.0 {
        ep / (ep + ek)
    } else {
        0.0
    }
}

/// The modes of the 12-state model (states
/// [`NAMES_12`](crate::analysis::position::NAMES_12): `U V W p q r phi theta psi north
/// east down`) linearized at the state `x0` (m/s, rad/s, rad, m), named from
/// their eigenvectors; `g` (m/s^2) for the energy share of the height mode.
///
/// * The exactly zero roots are named by the structure of `A`: a zero
///   column of `north` or `east` (nothing depends on the horizontal
///   position) is the `north position` or `east position` mode, eigenvector
///   the unit vector of that state; the `heading` is the zero root whose
///   column `psi` is zero outside the navigation rows: `A e_psi` is the
///   ground velocity turned by the heading change, a vector of the two
///   position modes, so `e_psi` is a generalized eigenvector (a Jordan chain
///   heading -> track) and is the shape given, normalized on `psi`.
/// * `height`: the real non-zero root with the largest
///   [`potential_energy_share`], when that share is above 1/2 (the
///   potential energy dominates): an eigenvector carried by the altitude
///   (for the trainer at W2, 60 m/s and 1000 m, `lambda = -5.74e-4 1/s`,
///   share 0.98; the phugoid's share is 1/2, the exchange of the two
///   energies).
/// * Every other root is longitudinal or lateral by the larger content of
///   its eigenvector in the air-velocity and attitude variables of the
///   chapter: `|u| + |alpha| + |theta|` against `|beta| + |phi|` (`u =
///   dU/Vref`, `alpha = dW/Vref`, `beta = dV/Vref`). Rates are left out
///   (in a banked turn a turn-rate change shows in `q` as much as in `r`),
///   and so are `psi`, north and east, which nothing depends on but the
///   position. At a decoupled reference the other content is zero to
///   rounding.
/// * The other longitudinal roots are named as in [`longitudinal_modes`]
///   and the lateral ones (with the heading) as in [`lateral_modes`], on
///   their components in the chapter's variables (`u = dU/Vref`, `alpha =
///   dW/Vref`, `beta = dV/Vref`).
///
/// Shapes have all twelve states (SI units per unit of the state they are
/// normalized on): `theta` for the longitudinal modes, `down` for the
/// height, `phi` for the lateral ones, `psi`, `north`, `east` for the
/// neutral ones.
pub fn twelve_state_modes(
    lin: &Linearization<12, 4>,
    x0: &nalgebra::SVector<f64, 12>,
    g: f64,
) -> TwelveStateModes {
    use crate::analysis::position::{DOWN, EAST, NAMES_12, NORTH};
    use crate::model::equations::state;
    let a = &lin.a;
    let vref = {
        let v = (x0[state::U].powi(2) + x0[state::V].powi(2) + x0[state::W].powi(2)).sqrt();
        if v > 0.0 {
            v
        } else {
            1.0
        }
    };
    let unit = |j: usize| -> Vec<Complex<f64>> {
        (0..12)
            .map(|i| Complex::new(if i == j { 1.0 } else { 0.0 }, 0.0))
            .collect()
    };
    let zero_column =
        |j: usize, except: &[usize]| (0..12).all(|i| except.contains(&i) || a[(i, j)] == 0.0);
    let mut rs = roots(a);
    // the structural neutral modes, in the order they take the zero roots
    let mut neutral: Vec<(&str, usize)> = Vec::new();
    if zero_column(NORTH, &[]) {
        neutral.push(("north position", NORTH));
    }
    if zero_column(EAST, &[]) {
        neutral.push(("east position", EAST));
    }
    if zero_column(state::PSI, &[NORTH, EAST]) {
        neutral.push(("heading", state::PSI));
    }
    let mut position = Vec::new();
    let mut heading: Option<Root> = None;
    let mut rest: Vec<Root> = Vec::new();
    let mut next = 0;
    for r in rs.drain(..) {
        if r.re == 0.0 && r.im == 0.0 {
            if let Some(&(name, j)) = neutral.get(next) {
                next += 1;
                let root = Root {
                    re: 0.0,
                    im: 0.0,
                    v: unit(j),
                };
                if name == "heading" {
                    heading = Some(root);
                } else {
                    position.push(make_mode(name, &root, &NAMES_12, j));
                }
            } else {
                position.push(make_mode("neutral", &r, &NAMES_12, DOWN));
            }
        } else {
            rest.push(r);
        }
    }
    // the height mode: the real root with the largest potential-energy
    // share, if the potential energy dominates
    let height = (0..rest.len())
        .filter(|&i| rest[i].im == 0.0)
        .map(|i| (i, potential_energy_share(&rest[i].v, vref, g)))
        .max_by(|x, y| x.1.total_cmp(&y.1))
        .filter(|x| x.1 > 0.5)
        .map(|x| x.0);
    let height_root = height.map(|h| rest.remove(h));
    // longitudinal or lateral by the larger content in the chapter's air
    // velocity and attitude variables
    let content = |r: &Root, idx: &[usize]| -> f64 {
        idx.iter()
            .map(|&i| match i {
                state::U | state::V | state::W => r.v[i].norm() / vref,
                _ => r.v[i].norm(),
            })
            .sum()
    };
    let (lon, lat): (Vec<Root>, Vec<Root>) = rest.into_iter().partition(|r| {
        content(r, &[state::U, state::W, state::THETA]) >= content(r, &[state::V, state::PHI])
    });
    // the chapter's variables of each root, for the naming rules
    let chapter = |r: &Root, idx: &[usize]| Root {
        re: r.re,
        im: r.im,
        v: idx
            .iter()
            .map(|&i| match i {
                state::U | state::V | state::W => r.v[i] / vref,
                _ => r.v[i],
            })
            .collect(),
    };
    let lon_ch: Vec<Root> = lon
        .iter()
        .map(|r| chapter(r, &[state::U, state::W, state::Q, state::THETA]))
        .collect();
    let lon_refs: Vec<&Root> = lon_ch.iter().collect();
    let mut longitudinal: Vec<Mode> = longitudinal_names(&lon_refs)
        .into_iter()
        .map(|(k, name)| make_mode(&name, &lon[k], &NAMES_12, state::THETA))
        .collect();
    longitudinal.sort_by(|a, b| b.wn.total_cmp(&a.wn));
    if let Some(h) = &height_root {
        longitudinal.push(make_mode("height", h, &NAMES_12, DOWN));
    }
    let mut lat_all: Vec<Root> = lat;
    if let Some(h) = heading {
        lat_all.push(h);
    }
    let lat_ch: Vec<Root> = lat_all
        .iter()
        .map(|r| chapter(r, &[state::V, state::P, state::R, state::PHI, state::PSI]))
        .collect();
    let lat_refs: Vec<&Root> = lat_ch.iter().collect();
    let lateral = lateral_names(&lat_refs)
        .into_iter()
        .map(|(k, name)| {
            let on = if name == "heading" {
                state::PSI
            } else {
                state::PHI
            };
            make_mode(&name, &lat_all[k], &NAMES_12, on)
        })
        .collect();
    TwelveStateModes {
        longitudinal,
        lateral,
        position,
    }
}

/// A classic approximation of one mode beside the exact eigenvalue.
#[derive(Debug, Clone, PartialEq)]
pub struct Approximation {
    /// The mode approximated.
    pub mode: &'static str,
    /// Which approximation, with its source.
    pub method: &'static str,
    /// The approximate eigenvalue `(re, im)` (1/s), `im >= 0`.
    pub eigenvalue: (f64, f64),
    /// The exact eigenvalue it approximates, if that mode was found.
    pub exact: Option<(f64, f64)>,
    /// `|lambda_approx - lambda_exact| / |lambda_exact|`.
    pub relative_error: Option<f64>,
}

fn sub_eig<const N: usize, const K: usize>(
    lin: &Linearization<N, 2>,
    idx: [usize; K],
) -> Vec<(f64, f64)> {
    let m = DMatrix::from_fn(K, K, |i, j| lin.m[(idx[i], idx[j])]);
    let k = DMatrix::from_fn(K, K, |i, j| lin.k[(idx[i], idx[j])]);
    match m.try_inverse() {
        Some(mi) => {
            let a = -(mi * k);
            let ev = a.complex_eigenvalues();
            let v: Vec<(f64, f64)> = ev.iter().map(|c| (c.re, c.im)).collect();
            crate::analysis::eigen::conjugate_pairs(v)
        }
        None => Vec::new(),
    }
}

fn pick(ev: &[(f64, f64)], oscillatory: bool, fastest: bool) -> Option<(f64, f64)> {
    let mut c: Vec<(f64, f64)> = ev
        .iter()
        .copied()
        .filter(|(_, im)| if oscillatory { *im > 0.0 } else { *im == 0.0 })
        .collect();
    c.sort_by(|a, b| a.0.hypot(a.1).total_cmp(&b.0.hypot(b.1)));
    if fastest {
        c.last().copied()
    } else {
        c.first().copied()
    }
}

fn compare(
    mode: &'static str,
    method: &'static str,
    approx: Option<(f64, f64)>,
    modes: &[Mode],
) -> Option<Approximation> {
    let eig = approx?;
    let exact = modes.iter().find(|m| m.name == mode).map(|m| m.eigenvalue);
    let relative_error = exact.map(|e| {
        let d = (eig.0 - e.0).hypot(eig.1 - e.1);
        d / e.0.hypot(e.1).max(1e-300)
    });
    Some(Approximation {
        mode,
        method,
        eigenvalue: eig,
        exact,
        relative_error,
    })
}

/// Classic approximations of the longitudinal modes, from the chapter-form
/// `M`, `K` (so they hold for any derivatives):
///
/// * short period: the 2x2 `(alpha, q)` block of the Z and M equations
///   (Nelson, *Flight Stability and Automatic Control*, 2nd ed., 1998,
///   ch. 4, short-period approximation);
/// * phugoid: Lanchester's 2x2 `(u, theta)` model with `alpha = 0` and `q =
///   theta'` (F. W. Lanchester, *Aerodonetics*, 1908; Nelson ch. 4): at
///   `theta0 = 0` the X and Z rows read `m1 u' = CX_u u - m1 (g/Vref)
///   theta` and `m1 theta' = -CZ_u u`, so `wn^2 = -g CZ_u / (m1 Vref)` and
///   `2 zeta wn = -CX_u / m1`; with `CZ_u = -2 CL0` this is Lanchester's
///   `wn = sqrt(2) g / Vref`.
pub fn longitudinal_approximations(
    lon: &Linearization<4, 2>,
    modes: &[Mode],
) -> Vec<Approximation> {
    let mut out = Vec::new();
    let sp = sub_eig(lon, [1, 2]);
    if let Some(a) = compare(
        "short period",
        "2x2 (alpha, q) block of Z and M [Nelson 1998, ch. 4]",
        pick(&sp, true, true).or_else(|| pick(&sp, false, true)),
        modes,
    ) {
        out.push(a);
    }
    // Lanchester: rows X and Z, u and theta, with alpha = 0, q = theta'
    // X:  M_Xu u' + K_Xu u + K_Xth theta = 0
    // Z:  K_Zu u + K_Zq theta' + K_Zth theta = 0
    let (mxu, kxu, kxth) = (lon.m[(0, 0)], lon.k[(0, 0)], lon.k[(0, 3)]);
    let (kzu, kzq, kzth) = (lon.k[(1, 0)], lon.k[(1, 2)], lon.k[(1, 3)]);
    if mxu != 0.0 && kzq != 0.0 {
        // states (u, theta): u' = -(kxu u + kxth th)/mxu ; th' = -(kzu u + kzth th)/kzq
        let a = nalgebra::Matrix2::new(-kxu / mxu, -kxth / mxu, -kzu / kzq, -kzth / kzq);
        let ev = eigenvalues(&a);
        if let Some(x) = compare(
            "phugoid",
            "Lanchester 2x2 (u, theta), alpha = 0 [Lanchester 1908; Nelson 1998, ch. 4]",
            pick(&ev, true, true).or_else(|| pick(&ev, false, false)),
            modes,
        ) {
            out.push(x);
        }
    }
    out
}

/// Classic approximations of the lateral modes, from the chapter-form `M`,
/// `K` (Nelson 1998, ch. 5; Etkin & Reid, *Dynamics of Flight*, 3rd ed.,
/// 1996, ch. 6):
///
/// * roll subsidence: the L equation alone in `p`, `lambda = -K_Lp / M_Lp`
///   (with `Jxz`, the 2x2 inertia of L, N in `p, r` with `r` frozen);
/// * spiral: `lambda = -(g/U0) (L_beta N_r - L_r N_beta) / (L_beta N_p -
///   L_p N_beta)`, from the moment equations with `beta' = p' = r' = 0` and
///   the side-force equation reduced to `U0 r = g cos(theta0) phi`;
/// * Dutch roll, 3 degrees of freedom: the 3x3 `(beta, p, r)` block of Y, L,
///   N (the roll mode drops out as its real root);
/// * Dutch roll, 2 degrees of freedom: the 2x2 `(beta, r)` block of Y, N.
pub fn lateral_approximations(lat: &Linearization<5, 2>, modes: &[Mode]) -> Vec<Approximation> {
    let mut out = Vec::new();
    let roll = if lat.m[(1, 1)] != 0.0 {
        Some((-lat.k[(1, 1)] / lat.m[(1, 1)], 0.0))
    } else {
        None
    };
    if let Some(a) = compare(
        "roll",
        "single degree of freedom in p [Nelson 1998, ch. 5]",
        roll,
        modes,
    ) {
        out.push(a);
    }
    // dimensional-like derivatives per unit inertia: L_x = -K_Lx / M_Lp,
    // N_x = -K_Nx / M_Nr; each term of the spiral ratio has one L and one
    // N, so the normalization cancels
    let (mlp, mnr) = (lat.m[(1, 1)], lat.m[(2, 2)]);
    if mlp != 0.0 && mnr != 0.0 && lat.k[(0, 2)] != 0.0 {
        let lb = -lat.k[(1, 0)] / mlp;
        let lp = -lat.k[(1, 1)] / mlp;
        let lr = -lat.k[(1, 2)] / mlp;
        let nb = -lat.k[(2, 0)] / mnr;
        let np = -lat.k[(2, 1)] / mnr;
        let nr = -lat.k[(2, 2)] / mnr;
        // quasi-static Y equation: r = (g cos(theta0) / U0) phi
        let r_per_phi = -lat.k[(0, 3)] / lat.k[(0, 2)];
        let den = lb * np - lp * nb;
        if den != 0.0 {
            let l = -r_per_phi * (lb * nr - lr * nb) / den;
            if let Some(a) = compare(
                "spiral",
                "-(g/U0) (L_beta N_r - L_r N_beta) / (L_beta N_p - L_p N_beta) [Etkin & Reid 1996, ch. 6]",
                Some((l, 0.0)),
                modes,
            ) {
                out.push(a);
            }
        }
    }
    let dr3 = sub_eig(lat, [0, 1, 2]);
    if let Some(a) = compare(
        "dutch roll",
        "3 degrees of freedom (beta, p, r) [Etkin & Reid 1996, ch. 6]",
        pick(&dr3, true, true),
        modes,
    ) {
        out.push(a);
    }
    let dr2 = sub_eig(lat, [0, 2]);
    if let Some(a) = compare(
        "dutch roll",
        "2 degrees of freedom (beta, r) [Nelson 1998, ch. 5]",
        pick(&dr2, true, true),
        modes,
    ) {
        out.push(a);
    }
    out
}

/// Check `A v = lambda v`: the relative residual `|A v - lambda v| / (|A|
/// |v|)` of a computed eigenpair.
pub fn eigen_residual<const N: usize>(
    a: &SMatrix<f64, N, N>,
    lambda: (f64, f64),
    v: &[Complex<f64>],
) -> f64 {
    let l = Complex::new(lambda.0, lambda.1);
    let vv = DVector::from_iterator(N, v.iter().copied());
    let ac = DMatrix::from_fn(N, N, |i, j| Complex::new(a[(i, j)], 0.0));
    let r = &ac * &vv - vv.map(|x| x * l);
    let an = a.abs().max().max(1e-300);
    r.norm() / (an * vv.norm().max(1e-300))
}

/// A mode as JSON: `{"name", "eigenvalue": [re, im], "wn", "zeta", "period",
/// "t_half", "normalized_on", "shape": {state: [magnitude, phase_deg]}}`
/// (`period`, `t_half` null where they do not apply).
pub fn mode_json(m: &Mode) -> serde_json::Value {
    let mut shape = serde_json::Map::new();
    for (n, mag, ph) in &m.shape {
        shape.insert((*n).to_string(), serde_json::json!([mag, ph]));
    }
    serde_json::json!({
        "name": m.name,
        "eigenvalue": [m.eigenvalue.0, m.eigenvalue.1],
        "wn": m.wn,
        "zeta": m.zeta,
        "period": m.period,
        "t_half": m.t_half,
        "normalized_on": m.normalized_on,
        "shape": shape,
    })
}

/// An approximation as JSON: `{"mode", "method", "eigenvalue", "exact",
/// "relative_error"}`.
pub fn approximation_json(a: &Approximation) -> serde_json::Value {
    serde_json::json!({
        "mode": a.mode,
        "method": a.method,
        "eigenvalue": [a.eigenvalue.0, a.eigenvalue.1],
        "exact": a.exact.map(|e| [e.0, e.1]),
        "relative_error": a.relative_error,
    })
}
