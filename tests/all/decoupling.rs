//! Property tests of the longitudinal-lateral decoupling of the full
//! dual-number linearization (2.90)-(2.92).
//!
//! Coupling entries are the entries of the full `M`, `K`, `U` with a row of
//! one subsystem (longitudinal rows X, Z, M, kin_q; lateral rows Y, L, N,
//! kin_p, kin_r) and a column of the other (longitudinal states U, W, q,
//! theta and inputs dT, de; lateral states V, p, r, phi, psi and inputs da,
//! dr), in the chapter's scaling (`ChapterScaling`: force rows divided by
//! `qbar S`, the L and N rows by `qbar S b`, the M row by `qbar S c`, the U,
//! V, W columns multiplied by `Vref`).
//!
//! The expected coupling entries are derived by hand from the residual rows
//! (2.36), with `J` of (2.24) (`Jxz` entering with a minus sign):
//!
//! ```text
//! X: m(U' + qW - rV) - X_a + m g sin(th)
//! Y: m(V' + rU - pW) - Y_a - m g cos(th) sin(phi)
//! Z: m(W' + pV - qU) - Z_a - m g cos(th) cos(phi)
//! L: Jx p' - Jxz r' - Jxz p q + (Jz - Jy) q r - L_a
//! M: Jy q' + (Jx - Jz) p r + Jxz (p^2 - r^2) - M_a
//! N: Jz r' - Jxz p' + Jxz q r + (Jy - Jx) p q - N_a
//! kin_p: phi' - sin(th) psi' - p
//! kin_q: cos(phi) th' + cos(th) sin(phi) psi' - q
//! kin_r: -sin(phi) th' + cos(th) cos(phi) psi' - r
//! ```
//!
//! at `x0' = (0, ..., 0, e0')`, `e0' = S321^-1 omega0` written out by hand.
//! With chessboard derivatives the aerodynamic terms contribute no coupling
//! entry, and the non-zero ones are (dimensional, before scaling):
//!
//! ```text
//! K[X][V] = -m r0            K[X][r] = -m V0
//! K[Z][V] =  m p0            K[Z][p] =  m V0      K[Z][phi] = m g cos(th0) sin(phi0)
//! K[M][p] = (Jx - Jz) r0 + 2 Jxz p0               K[M][r] = (Jx - Jz) p0 - 2 Jxz r0
//! K[kin_q][phi] = -sin(phi0) th0' + cos(th0) cos(phi0) psi0'   (= r0)
//! M[kin_q][psi] = cos(th0) sin(phi0)
//! K[Y][U] = m r0             K[Y][W] = -m p0      K[Y][theta] = m g sin(th0) sin(phi0)
//! K[L][q] = (Jz - Jy) r0 - Jxz p0                 K[N][q] = Jxz r0 + (Jy - Jx) p0
//! K[kin_p][theta] = -cos(th0) psi0'
//! K[kin_r][theta] = -sin(th0) cos(phi0) psi0'     M[kin_r][theta] = -sin(phi0)
//! ```

use crate::common;

use common::{aircraft_with, derivative_table, general_reference, symmetric_reference, CASES};
use flightlin::aero::stability_derivatives::{
    DerivativeAircraft, DerivativeTable, Reference, N_ARGUMENTS, N_COEFFICIENTS,
};
use flightlin::analysis::chapter::{
    coupling_entries, decouples, ChapterScaling, LON_COLS, LON_IN, LON_ROWS,
};
use flightlin::analysis::linearize::{linearize_aircraft, Linearization};
use flightlin::model::equations::{input, row, state};
use flightlin::model::rigid_body::MassProperties;
use nalgebra::SVector;
use proptest::prelude::*;
use std::collections::{BTreeMap, BTreeSet};

/// `(matrix, row, column)` of an entry.
type Key = (&'static str, &'static str, &'static str);

/// A hand-derived coupling entry: its scaled value, the scale of the terms
/// that make it (for the rounding tolerance), and whether it is non-zero by
/// its structure (a condition such as `Jxz != 0` or `p0 != 0`).
#[derive(Debug, Clone, Copy)]
struct Hand {
    value: f64,
    terms: f64,
    nonzero: bool,
}

fn linearize(ac: &DerivativeAircraft) -> Linearization<9, 4> {
    linearize_aircraft(&ac.rigid_aircraft(), &ac.reference.x0(), &SVector::zeros())
        .expect("regular M")
}

/// Every coupling entry by key, from `chapter::coupling_entries`.
fn actual(ac: &DerivativeAircraft) -> BTreeMap<Key, f64> {
    let lin = linearize(ac);
    let s = ChapterScaling::of(ac);
    let mut out = BTreeMap::new();
    for e in coupling_entries(&lin, &s) {
        let previous = out.insert((e.matrix, e.row, e.col), e.value);
        assert!(previous.is_none(), "entry listed twice: {e:?}");
    }
    out
}

/// The keys of every coupling entry, enumerated here from the chapter's
/// split of rows, states and inputs (2.99), (2.106).
fn all_coupling_keys() -> BTreeSet<Key> {
    let lon_row = |i: usize| matches!(i, row::X | row::Z | row::M | row::KIN_Q);
    let lon_state = |j: usize| matches!(j, state::U | state::W | state::Q | state::THETA);
    let lon_input = |j: usize| matches!(j, input::DT | input::DE);
    let mut keys = BTreeSet::new();
    for i in 0..9 {
        for j in 0..9 {
            if lon_row(i) != lon_state(j) {
                keys.insert(("M", row::NAMES[i], state::NAMES[j]));
                keys.insert(("K", row::NAMES[i], state::NAMES[j]));
            }
        }
        for j in 0..4 {
            if lon_row(i) != lon_input(j) {
                keys.insert(("U", row::NAMES[i], input::NAMES[j]));
            }
        }
    }
    keys
}

/// The hand-derived non-zero coupling entries (see the module docs) at the
/// aircraft's reference, scaled as the chapter; every other coupling entry
/// is zero with chessboard derivatives.
fn hand_coupling(ac: &DerivativeAircraft) -> BTreeMap<Key, Hand> {
    let r = &ac.reference;
    let MassProperties { m, jx, jy, jz, jxz } = ac.mass;
    let (b, c, s) = (ac.geometry.b, ac.geometry.c, ac.geometry.s);
    let vref = r.speed;
    let qs = 0.5 * r.rho * vref * vref * s;
    let g = r.g;
    let (p0, q0, r0) = (r.p, r.q, r.r);
    let v0 = vref * r.beta.sin();
    let (sf, cf) = r.phi.sin_cos();
    let (st, ct) = r.theta.sin_cos();
    // e0' = S321^-1 omega0, (2.2)-(2.3)
    let th_dot = cf * q0 - sf * r0;
    let psi_dot = (sf * q0 + cf * r0) / ct;
    let mut h = BTreeMap::new();
    let mut put = |k: Key, value: f64, terms: f64, nonzero: bool| {
        h.insert(
            k,
            Hand {
                value,
                terms,
                nonzero,
            },
        );
    };
    // force rows / (qbar S), U V W columns * Vref
    put(
        ("K", "X", "V"),
        -m * r0 * vref / qs,
        m * r0.abs() * vref / qs,
        r0 != 0.0,
    );
    put(("K", "X", "r"), -m * v0 / qs, m * v0.abs() / qs, v0 != 0.0);
    put(
        ("K", "Z", "V"),
        m * p0 * vref / qs,
        m * p0.abs() * vref / qs,
        p0 != 0.0,
    );
    put(("K", "Z", "p"), m * v0 / qs, m * v0.abs() / qs, v0 != 0.0);
    let zphi = m * g * ct * sf / qs;
    put(("K", "Z", "phi"), zphi, zphi.abs(), sf != 0.0);
    put(
        ("K", "Y", "U"),
        m * r0 * vref / qs,
        m * r0.abs() * vref / qs,
        r0 != 0.0,
    );
    put(
        ("K", "Y", "W"),
        -m * p0 * vref / qs,
        m * p0.abs() * vref / qs,
        p0 != 0.0,
    );
    let yth = m * g * st * sf / qs;
    put(("K", "Y", "theta"), yth, yth.abs(), st != 0.0 && sf != 0.0);
    // pitching-moment row / (qbar S c)
    let qsc = qs * c;
    put(
        ("K", "M", "p"),
        ((jx - jz) * r0 + 2.0 * jxz * p0) / qsc,
        ((jx + jz) * r0.abs() + 2.0 * (jxz * p0).abs()) / qsc,
        (jx != jz && r0 != 0.0) || (jxz != 0.0 && p0 != 0.0),
    );
    put(
        ("K", "M", "r"),
        ((jx - jz) * p0 - 2.0 * jxz * r0) / qsc,
        ((jx + jz) * p0.abs() + 2.0 * (jxz * r0).abs()) / qsc,
        (jx != jz && p0 != 0.0) || (jxz != 0.0 && r0 != 0.0),
    );
    // rolling and yawing rows / (qbar S b)
    let qsb = qs * b;
    put(
        ("K", "L", "q"),
        ((jz - jy) * r0 - jxz * p0) / qsb,
        ((jz + jy) * r0.abs() + (jxz * p0).abs()) / qsb,
        (jz != jy && r0 != 0.0) || (jxz != 0.0 && p0 != 0.0),
    );
    put(
        ("K", "N", "q"),
        (jxz * r0 + (jy - jx) * p0) / qsb,
        ((jxz * r0).abs() + (jy + jx) * p0.abs()) / qsb,
        (jxz != 0.0 && r0 != 0.0) || (jy != jx && p0 != 0.0),
    );
    // kinematic rows, unscaled
    let kin_terms = th_dot.abs() + psi_dot.abs();
    put(
        ("K", "kin_q", "phi"),
        -sf * th_dot + ct * cf * psi_dot,
        kin_terms,
        r0 != 0.0,
    );
    put(("M", "kin_q", "psi"), ct * sf, (ct * sf).abs(), sf != 0.0);
    put(
        ("K", "kin_p", "theta"),
        -ct * psi_dot,
        kin_terms,
        psi_dot != 0.0,
    );
    put(
        ("K", "kin_r", "theta"),
        -st * cf * psi_dot,
        kin_terms,
        st != 0.0 && psi_dot != 0.0,
    );
    put(("M", "kin_r", "theta"), -sf, sf.abs(), sf != 0.0);
    h
}

/// The entries whose magnitude exceeds the decoupling threshold.
fn nonzero_keys(entries: &BTreeMap<Key, f64>) -> BTreeSet<Key> {
    entries
        .iter()
        .filter(|(_, v)| v.abs() > 1e-12)
        .map(|(k, _)| *k)
        .collect()
}

fn keys(list: &[(&'static str, &'static str, &'static str)]) -> BTreeSet<Key> {
    list.iter().copied().collect()
}

/// The hand prediction against the dual-number linearization: the set of
/// non-zero coupling entries (by name) is `expected` when given, and is in
/// any case the set of structurally non-zero hand entries; every coupling
/// entry has the hand value (the others are exactly 0.0).
fn check_against_hand(
    ac: &DerivativeAircraft,
    expected: Option<BTreeSet<Key>>,
) -> Result<(), TestCaseError> {
    let hand = hand_coupling(ac);
    // keep clear of the 1e-12 threshold: a structurally non-zero entry must
    // not be accidentally tiny (e.g. Jx = Jz to 12 digits)
    for h in hand.values() {
        prop_assume!(!h.nonzero || h.value.abs() > 1e-9);
    }
    let got = actual(ac);
    prop_assert_eq!(
        got.keys().copied().collect::<BTreeSet<_>>(),
        all_coupling_keys()
    );
    let predicted: BTreeSet<Key> = hand
        .iter()
        .filter(|(_, h)| h.nonzero)
        .map(|(k, _)| *k)
        .collect();
    if let Some(e) = expected {
        prop_assert_eq!(&predicted, &e, "hand formulas vs the stated set");
    }
    prop_assert_eq!(
        nonzero_keys(&got),
        predicted.clone(),
        "non-zero coupling entries"
    );
    for (k, v) in &got {
        match hand.get(k) {
            // an entry with a hand formula, possibly zero by cancellation of
            // its terms (K[kin_q][phi] = r0 is a difference of two products)
            Some(h) => prop_assert!(
                (v - h.value).abs() <= 1e-12 * h.terms,
                "{k:?}: linearization {v}, hand {}",
                h.value
            ),
            // no term at all: exactly zero
            None => prop_assert!(*v == 0.0, "{k:?} = {v}, expected exactly 0"),
        }
    }
    let lin = linearize(ac);
    prop_assert_eq!(
        decouples(&lin, &ChapterScaling::of(ac)),
        predicted.is_empty()
    );
    Ok(())
}

/// A magnitude in `lo..hi` with either sign.
fn signed(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo..hi, prop::bool::ANY).prop_map(|(x, neg)| if neg { -x } else { x })
}

/// A (2.92) reference with `q0 = 0` and `|theta0|` in 0.1..1.2 rad, to
/// which one violation is then added.
fn level_reference() -> impl Strategy<Value = Reference> {
    (symmetric_reference(), signed(0.1, 1.2)).prop_map(|(mut r, th)| {
        r.q = 0.0;
        r.theta = th;
        r
    })
}

/// A physically realizable inertia with principal body axes (`Jxz = 0`) and
/// `Jx = Jz`, so the inertia-conditional coupling terms vanish.
fn axisymmetric_mass() -> impl Strategy<Value = MassProperties> {
    (500.0f64..400_000.0, 1e3f64..1e7, 0.3f64..2.0)
        .prop_map(|(m, j, k)| MassProperties::new(m, j, j * k, j, 0.0).unwrap())
}

fn with_mass(
    mass: impl Strategy<Value = MassProperties>,
    ac: impl Strategy<Value = DerivativeAircraft>,
) -> impl Strategy<Value = DerivativeAircraft> {
    (mass, ac).prop_map(|(mass, mut ac)| {
        ac.mass = mass;
        ac
    })
}

fn chessboard_aircraft(
    reference: impl Strategy<Value = Reference>,
) -> impl Strategy<Value = DerivativeAircraft> {
    aircraft_with(reference, derivative_table(true, true))
}

/// The off-chessboard entries `(coefficient, argument)` of (2.88).
fn off_chessboard() -> Vec<(usize, usize)> {
    (0..N_COEFFICIENTS)
        .flat_map(|i| (0..N_ARGUMENTS).map(move |j| (i, j)))
        .filter(|&(i, j)| !DerivativeTable::chessboard_allows(i, j))
        .collect()
}

/// The single coupling entry through which the derivative `C_i/arg_j`
/// enters, and its scaled value for derivative value `v`, by hand from
/// (2.87): `f_a = qbar S C`, `m_a = qbar S D C`. State arguments `(u, beta,
/// alpha)` give `K = -v` after scaling (`d arg / dV = 1/Vref`, times the
/// column's `Vref`); rates give `K = -v D_k / (2 Vref)`; `v'` arguments give
/// `M = -v E_k / (2 Vref)` (`E = diag(c, b, c)`); controls give `U = +v`.
fn derivative_entry(ac: &DerivativeAircraft, i: usize, j: usize, v: f64) -> (Key, f64) {
    let (b, c) = (ac.geometry.b, ac.geometry.c);
    let vref = ac.reference.speed;
    let rowname = row::NAMES[i];
    let d = [b, c, b];
    let e = [c, b, c];
    match j {
        0..=2 => (("K", rowname, state::NAMES[j]), -v),
        3..=5 => (
            ("K", rowname, state::NAMES[j]),
            -v * d[j - 3] / (2.0 * vref),
        ),
        6..=8 => (
            ("M", rowname, state::NAMES[j - 6]),
            -v * e[j - 6] / (2.0 * vref),
        ),
        _ => (("U", rowname, input::NAMES[j - 9]), v),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(CASES))]

    /// (a) At any (2.92) reference (`q0 != 0`, `W0` of either sign) with
    /// chessboard derivatives (the `udot` column included) every
    /// longitudinal-lateral coupling entry of the full `M`, `K`, `U` is
    /// exactly 0.0, and `decouples` is true. The entries are checked both
    /// through `coupling_entries` (which must list all 98 of them) and
    /// directly in the unscaled matrices.
    #[test]
    fn symmetric_reference_with_chessboard_decouples_exactly(
        ac in chessboard_aircraft(symmetric_reference())
    ) {
        let got = actual(&ac);
        prop_assert_eq!(got.len(), 98);
        prop_assert_eq!(got.keys().copied().collect::<BTreeSet<_>>(), all_coupling_keys());
        for (k, v) in &got {
            prop_assert!(*v == 0.0, "{k:?} = {v}");
        }
        let lin = linearize(&ac);
        for i in 0..9 {
            for j in 0..9 {
                if LON_ROWS.contains(&i) != LON_COLS.contains(&j) {
                    prop_assert!(lin.m[(i, j)] == 0.0 && lin.k[(i, j)] == 0.0, "({i}, {j})");
                }
            }
            for j in 0..4 {
                if LON_ROWS.contains(&i) != LON_IN.contains(&j) {
                    prop_assert!(lin.u[(i, j)] == 0.0, "U ({i}, {j})");
                }
            }
        }
        prop_assert!(decouples(&lin, &ChapterScaling::of(&ac)));
    }

    /// (b) A sideslip derivative of the axial force, `CX_beta != 0`, at a
    /// (2.92) reference: `decouples` is false and the only non-zero coupling
    /// entry is `K[X][V] = -CX_beta` (scaled: `-qbar S CX_beta / Vref` times
    /// `Vref / (qbar S)`).
    #[test]
    fn axial_force_sideslip_derivative_couples_x_row_to_v(
        ac in chessboard_aircraft(symmetric_reference()), cx_beta in signed(1e-3, 5.0)
    ) {
        let mut ac = ac;
        ac.derivatives.set("CX_beta", cx_beta).unwrap();
        let got = actual(&ac);
        prop_assert_eq!(nonzero_keys(&got), keys(&[("K", "X", "V")]));
        let v = got[&("K", "X", "V")];
        prop_assert!((v + cx_beta).abs() <= 1e-12 * cx_beta.abs(), "{v} vs {}", -cx_beta);
        prop_assert!(!decouples(&linearize(&ac), &ChapterScaling::of(&ac)));
    }

    /// (b) Every off-chessboard derivative, set alone on a chessboard table
    /// at a (2.92) reference, couples through exactly its own entry with the
    /// hand-scaled value (see `derivative_entry`).
    #[test]
    fn each_off_chessboard_derivative_couples_through_its_own_entry(
        ac in chessboard_aircraft(symmetric_reference()),
        pick in 0usize..39,
        value in signed(1e-3, 5.0),
    ) {
        let list = off_chessboard();
        // 3 longitudinal coefficients x 6 lateral arguments + 3 lateral x 7
        // longitudinal
        prop_assert_eq!(list.len(), 39);
        let (i, j) = list[pick];
        let mut ac = ac;
        ac.derivatives.values[(i, j)] = value;
        let (key, expected) = derivative_entry(&ac, i, j, value);
        let got = actual(&ac);
        prop_assert_eq!(nonzero_keys(&got), keys(&[key]), "{}", DerivativeTable::name_of(i, j));
        let v = got[&key];
        prop_assert!(
            (v - expected).abs() <= 1e-12 * expected.abs(),
            "{}: {v} vs {expected}",
            DerivativeTable::name_of(i, j)
        );
        prop_assert!(!decouples(&linearize(&ac), &ChapterScaling::of(&ac)));
    }

    /// (c) Bank angle alone (`q0 = 0`, `theta0 != 0`): gravity couples Z to
    /// phi and Y to theta, and the kinematic rows couple through `M`:
    /// `K[Z][phi] = m1 g/Vref cos(th0) sin(phi0)`, `K[Y][theta] = m1 g/Vref
    /// sin(th0) sin(phi0)`, `M[kin_q][psi] = cos(th0) sin(phi0)`,
    /// `M[kin_r][theta] = -sin(phi0)`.
    #[test]
    fn bank_angle_couples_through_gravity_and_kinematics(
        ac in chessboard_aircraft(level_reference()), phi in signed(0.05, 1.0)
    ) {
        let mut ac = ac;
        ac.reference.phi = phi;
        check_against_hand(&ac, Some(keys(&[
            ("K", "Z", "phi"),
            ("K", "Y", "theta"),
            ("M", "kin_q", "psi"),
            ("M", "kin_r", "theta"),
        ])))?;
    }

    /// (c) Sideslip alone (`V0 != 0`): the `omega x v` terms give `K[X][r] =
    /// -m V0 / (qbar S)` and `K[Z][p] = m V0 / (qbar S)`.
    #[test]
    fn sideslip_couples_through_the_velocity_cross_product(
        ac in chessboard_aircraft(level_reference()), beta in signed(0.02, 0.3)
    ) {
        let mut ac = ac;
        ac.reference.beta = beta;
        check_against_hand(&ac, Some(keys(&[("K", "X", "r"), ("K", "Z", "p")])))?;
    }

    /// (c) Roll rate alone: `K[Y][W] = -m1 p0`, `K[Z][V] = m1 p0` and the
    /// gyroscopic terms `K[M][r] = (Jx - Jz) p0`, `K[M][p] = 2 Jxz p0`,
    /// `K[L][q] = -Jxz p0`, `K[N][q] = (Jy - Jx) p0` (scaled).
    #[test]
    fn roll_rate_couples_through_velocity_and_gyroscopic_terms(
        ac in chessboard_aircraft(level_reference()), p in signed(0.02, 0.5)
    ) {
        let mut ac = ac;
        ac.reference.p = p;
        prop_assume!(ac.mass.jxz != 0.0);
        check_against_hand(&ac, Some(keys(&[
            ("K", "Y", "W"),
            ("K", "Z", "V"),
            ("K", "M", "r"),
            ("K", "M", "p"),
            ("K", "L", "q"),
            ("K", "N", "q"),
        ])))?;
    }

    /// (c) Roll rate with principal axes `Jxz = 0` and `Jx = Jz`: of the
    /// gyroscopic terms only `K[N][q] = (Jy - Jx) p0` remains.
    #[test]
    fn roll_rate_with_jx_equal_jz_and_principal_axes(
        ac in with_mass(axisymmetric_mass(), chessboard_aircraft(level_reference())),
        p in signed(0.02, 0.5)
    ) {
        let mut ac = ac;
        ac.reference.p = p;
        prop_assume!(ac.mass.jy != ac.mass.jx);
        check_against_hand(&ac, Some(keys(&[("K", "Y", "W"), ("K", "Z", "V"), ("K", "N", "q")])))?;
    }

    /// (c) Yaw rate alone (`theta0 != 0`): `K[X][V] = -m1 r0`, `K[Y][U] = m1
    /// r0`, the gyroscopic `K[L][q] = (Jz - Jy) r0`, `K[M][p] = (Jx - Jz) r0`,
    /// `K[M][r] = -2 Jxz r0`, `K[N][q] = Jxz r0`, and the kinematic rows
    /// through `psi0' = r0 / cos(th0)`: `K[kin_p][theta] = -r0`,
    /// `K[kin_q][phi] = r0`, `K[kin_r][theta] = -tan(th0) r0`.
    #[test]
    fn yaw_rate_couples_through_velocity_gyroscopic_and_kinematic_terms(
        ac in chessboard_aircraft(level_reference()), r in signed(0.02, 0.5)
    ) {
        let mut ac = ac;
        ac.reference.r = r;
        prop_assume!(ac.mass.jxz != 0.0);
        check_against_hand(&ac, Some(keys(&[
            ("K", "X", "V"),
            ("K", "Y", "U"),
            ("K", "L", "q"),
            ("K", "M", "p"),
            ("K", "M", "r"),
            ("K", "N", "q"),
            ("K", "kin_p", "theta"),
            ("K", "kin_q", "phi"),
            ("K", "kin_r", "theta"),
        ])))?;
        // the kinematic entries in closed form
        let got = actual(&ac);
        let th = ac.reference.theta;
        prop_assert!((got[&("K", "kin_p", "theta")] + r).abs() <= 1e-14);
        prop_assert!((got[&("K", "kin_q", "phi")] - r).abs() <= 1e-14);
        prop_assert!((got[&("K", "kin_r", "theta")] + th.tan() * r).abs() <= 1e-13);
    }

    /// (c) Yaw rate with `Jxz = 0`, `Jx = Jz`, and `theta0 = 0`: the
    /// `Jxz` and `Jx - Jz` terms and `K[kin_r][theta]` drop out.
    #[test]
    fn yaw_rate_with_jx_equal_jz_principal_axes_and_level_pitch(
        ac in with_mass(axisymmetric_mass(), chessboard_aircraft(level_reference())),
        r in signed(0.02, 0.5)
    ) {
        let mut ac = ac;
        ac.reference.r = r;
        ac.reference.theta = 0.0;
        prop_assume!(ac.mass.jz != ac.mass.jy);
        check_against_hand(&ac, Some(keys(&[
            ("K", "X", "V"),
            ("K", "Y", "U"),
            ("K", "L", "q"),
            ("K", "kin_p", "theta"),
            ("K", "kin_q", "phi"),
        ])))?;
    }

    /// With a pitch rate, a bank angle also couples the kinematic rows
    /// through `K`: `theta0' = q0 cos(phi0)`, `psi0' = q0 sin(phi0) /
    /// cos(th0)` give `K[kin_p][theta] = -q0 sin(phi0)` and `K[kin_r][theta]
    /// = -q0 tan(th0) sin(phi0) cos(phi0)`, while `K[kin_q][phi] = r0 = 0`.
    #[test]
    fn bank_angle_with_pitch_rate_adds_kinematic_theta_coupling(
        ac in chessboard_aircraft(level_reference()),
        phi in signed(0.05, 1.0),
        q in signed(0.02, 0.5),
    ) {
        let mut ac = ac;
        ac.reference.phi = phi;
        ac.reference.q = q;
        check_against_hand(&ac, Some(keys(&[
            ("K", "Z", "phi"),
            ("K", "Y", "theta"),
            ("M", "kin_q", "psi"),
            ("M", "kin_r", "theta"),
            ("K", "kin_p", "theta"),
            ("K", "kin_r", "theta"),
        ])))?;
        let got = actual(&ac);
        let th = ac.reference.theta;
        prop_assert!((got[&("K", "kin_p", "theta")] + q * phi.sin()).abs() <= 1e-14);
        let kr = -q * th.tan() * phi.sin() * phi.cos();
        prop_assert!((got[&("K", "kin_r", "theta")] - kr).abs() <= 1e-13 * (1.0 + kr.abs()));
        prop_assert!(got[&("K", "kin_q", "phi")].abs() <= 1e-16);
    }

    /// Every coupling entry at a general reference (sideslip, bank, roll,
    /// pitch and yaw rate together, random inertia) equals the hand formula,
    /// with chessboard derivatives.
    #[test]
    fn coupling_at_general_reference_equals_hand_formulas(
        ac in chessboard_aircraft(general_reference())
    ) {
        check_against_hand(&ac, None)?;
    }

    /// Same with principal body axes and `Jx = Jz` (the inertia-conditional
    /// terms vanish), every violation of (2.92) present.
    #[test]
    fn coupling_at_general_reference_equals_hand_formulas_principal_axes(
        ac in with_mass(axisymmetric_mass(), chessboard_aircraft(general_reference()))
    ) {
        check_against_hand(&ac, None)?;
    }
}
