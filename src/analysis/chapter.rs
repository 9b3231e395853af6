//! The chapter's decoupled longitudinal and lateral-directional forms,
//! (2.90)-(2.112), two ways:
//!
//! * **exact**: the dual-number Jacobians of the full residual projected on
//!   the chapter's variables ([`project_longitudinal`], [`project_lateral`]);
//! * **printed**: the hand formulas (2.104a-c) and (2.111a-c) as the chapter
//!   prints them, with the minus signs the extraction lost restored
//!   ([`printed_longitudinal`], [`printed_lateral`]), and the same formulas
//!   with every erratum corrected ([`corrected_longitudinal`],
//!   [`corrected_lateral`]), which equal the exact form at every reference
//!   of the form (2.92).
//!
//! Variables: longitudinal `x = (u, alpha, q, theta)` with `u = dU/Vref`,
//! `alpha = dW/Vref`, inputs `(dT, de)`, equations X, Z, M and the `q` row of
//! `S321(e) e' - omega` (2.100); lateral-directional `x = (beta, p, r, phi,
//! psi)` with `beta = dV/Vref`, inputs `(da, dr)`, equations Y, L, N and the
//! `p` and `r` kinematic rows (2.107). Force rows are divided by `1/2 rho
//! Vref^2 S`, the pitching-moment row by `1/2 rho Vref^2 S c`, the rolling
//! and yawing rows by `1/2 rho Vref^2 S b`; `p, q, r` stay in rad/s, time in
//! seconds, and the kinematic rows are unscaled.
//!
//! **Reading of `U0`.** In the groups `m1, c1, b1, Jx1, Jy1, Jz1, Jxz1`
//! (2.105), (2.112) and in the ratios `W0/U0` and `g/U0` of (2.104b),
//! (2.111b) the chapter's `U0` is read as the reference speed `Vref`;
//! elsewhere `U0` and `W0` are the body-axis components of `v0` (2.92). With
//! that reading the printed forms differ from the exact ones only in the
//! entries listed in [`ERRATA`] (and `docs/errata.md`).

use crate::aero::stability_derivatives::{arg, coef, DerivativeAircraft};
use crate::analysis::linearize::Linearization;
use crate::error::Result;
use crate::model::equations::{input, row, state, N_STATES};
use crate::model::scalar::Scalar;
use nalgebra::SMatrix;

/// Longitudinal state names `(u, alpha, q, theta)` (2.99a).
pub const LON_STATES: [&str; 4] = ["u", "alpha", "q", "theta"];
/// Longitudinal input names `(dT, de)` (2.99b).
pub const LON_INPUTS: [&str; 2] = ["dT", "de"];
/// Lateral-directional state names `(beta, p, r, phi, psi)` (2.106a).
pub const LAT_STATES: [&str; 5] = ["beta", "p", "r", "phi", "psi"];
/// Lateral-directional input names `(da, dr)` (2.106b).
pub const LAT_INPUTS: [&str; 2] = ["da", "dr"];

/// Rows of the full residual that form the longitudinal equations (2.100).
pub const LON_ROWS: [usize; 4] = [row::X, row::Z, row::M, row::KIN_Q];
/// Full states behind the longitudinal variables.
pub const LON_COLS: [usize; 4] = [state::U, state::W, state::Q, state::THETA];
/// Full inputs behind the longitudinal inputs.
pub const LON_IN: [usize; 2] = [input::DT, input::DE];
/// Rows of the full residual that form the lateral equations (2.107).
pub const LAT_ROWS: [usize; 5] = [row::Y, row::L, row::N, row::KIN_P, row::KIN_R];
/// Full states behind the lateral variables.
pub const LAT_COLS: [usize; 5] = [state::V, state::P, state::R, state::PHI, state::PSI];
/// Full inputs behind the lateral inputs.
pub const LAT_IN: [usize; 2] = [input::DA, input::DR];

/// The scalings that take the full dimensional model to the chapter's
/// nondimensional variables and equations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChapterScaling {
    /// Reference speed `Vref` (m/s).
    pub vref: f64,
    /// `1/2 rho Vref^2 S` (N).
    pub qbar_s: f64,
    /// Span `b` (m).
    pub b: f64,
    /// Chord `c` (m).
    pub c: f64,
}

impl ChapterScaling {
    /// The scaling of a derivative aircraft's reference.
    pub fn of(ac: &DerivativeAircraft) -> Self {
        Self {
            vref: ac.reference.speed,
            qbar_s: ac.reference.qbar() * ac.geometry.s,
            b: ac.geometry.b,
            c: ac.geometry.c,
        }
    }

    /// The factor that divides full residual row `i`.
    pub fn row_factor(&self, i: usize) -> f64 {
        match i {
            row::X | row::Y | row::Z => 1.0 / self.qbar_s,
            row::L | row::N => 1.0 / (self.qbar_s * self.b),
            row::M => 1.0 / (self.qbar_s * self.c),
            _ => 1.0,
        }
    }

    /// The factor from the chapter's variable to full state `j`
    /// (`dU = Vref u`, ...).
    pub fn col_factor(&self, j: usize) -> f64 {
        match j {
            state::U | state::V | state::W => self.vref,
            _ => 1.0,
        }
    }

    /// The full `M`, `K`, `U` in the chapter's scaling (rows and columns in
    /// the full order): the matrices in which coupling is judged.
    pub fn scale_full(
        &self,
        lin: &Linearization<N_STATES, 4>,
    ) -> (
        SMatrix<f64, N_STATES, N_STATES>,
        SMatrix<f64, N_STATES, N_STATES>,
        SMatrix<f64, N_STATES, 4>,
    ) {
        let m = SMatrix::from_fn(|i, j| self.row_factor(i) * lin.m[(i, j)] * self.col_factor(j));
        let k = SMatrix::from_fn(|i, j| self.row_factor(i) * lin.k[(i, j)] * self.col_factor(j));
        let u = SMatrix::from_fn(|i, j| self.row_factor(i) * lin.u[(i, j)]);
        (m, k, u)
    }
}

type Mku<const N: usize> = (SMatrix<f64, N, N>, SMatrix<f64, N, N>, SMatrix<f64, N, 2>);

/// Project full 9-state `M`, `K`, `U` matrices (or their derivatives with
/// respect to a parameter) on the chapter's longitudinal variables.
pub fn project_longitudinal_matrices(
    lin: &Linearization<N_STATES, 4>,
    s: &ChapterScaling,
) -> Form<4> {
    project(lin, s, LON_ROWS, LON_COLS, LON_IN)
}

/// Project full 9-state `M`, `K`, `U` matrices on the chapter's lateral
/// variables.
pub fn project_lateral_matrices(lin: &Linearization<N_STATES, 4>, s: &ChapterScaling) -> Form<5> {
    project(lin, s, LAT_ROWS, LAT_COLS, LAT_IN)
}

fn project<const N: usize>(
    lin: &Linearization<N_STATES, 4>,
    s: &ChapterScaling,
    rows: [usize; N],
    cols: [usize; N],
    ins: [usize; 2],
) -> Mku<N> {
    let m = SMatrix::from_fn(|i, j| {
        s.row_factor(rows[i]) * lin.m[(rows[i], cols[j])] * s.col_factor(cols[j])
    });
    let k = SMatrix::from_fn(|i, j| {
        s.row_factor(rows[i]) * lin.k[(rows[i], cols[j])] * s.col_factor(cols[j])
    });
    let u = SMatrix::from_fn(|i, j| s.row_factor(rows[i]) * lin.u[(rows[i], ins[j])]);
    (m, k, u)
}

/// The exact longitudinal model (2.101): the full dual-number `M`, `K`, `U`
/// projected on `(u, alpha, q, theta)`, `(dT, de)` and scaled as the chapter.
pub fn project_longitudinal(
    lin: &Linearization<N_STATES, 4>,
    s: &ChapterScaling,
) -> Result<Linearization<4, 2>> {
    let (m, k, u) = project(lin, s, LON_ROWS, LON_COLS, LON_IN);
    Linearization::from_mku(LON_STATES, LON_INPUTS, m, k, u)
}

/// The exact lateral-directional model (2.108): the full dual-number `M`,
/// `K`, `U` projected on `(beta, p, r, phi, psi)`, `(da, dr)`.
pub fn project_lateral(
    lin: &Linearization<N_STATES, 4>,
    s: &ChapterScaling,
) -> Result<Linearization<5, 2>> {
    let (m, k, u) = project(lin, s, LAT_ROWS, LAT_COLS, LAT_IN);
    Linearization::from_mku(LAT_STATES, LAT_INPUTS, m, k, u)
}

/// One longitudinal-lateral coupling entry of the full model in the
/// chapter's scaling.
#[derive(Debug, Clone, PartialEq)]
pub struct CouplingEntry {
    /// `"M"`, `"K"` or `"U"`.
    pub matrix: &'static str,
    /// Equation (row) name, from [`row::NAMES`].
    pub row: &'static str,
    /// State or input (column) name.
    pub col: &'static str,
    /// The scaled value.
    pub value: f64,
}

fn is_lon_row(i: usize) -> bool {
    LON_ROWS.contains(&i)
}
fn is_lon_state(j: usize) -> bool {
    LON_COLS.contains(&j)
}
fn is_lon_input(j: usize) -> bool {
    LON_IN.contains(&j)
}

/// Every longitudinal-lateral coupling entry of the full `M`, `K`, `U` (rows
/// of one subsystem, columns of the other) in the chapter's scaling,
/// including the zero ones.
pub fn coupling_entries(
    lin: &Linearization<N_STATES, 4>,
    s: &ChapterScaling,
) -> Vec<CouplingEntry> {
    let (m, k, u) = s.scale_full(lin);
    let mut out = Vec::new();
    for i in 0..N_STATES {
        for j in 0..N_STATES {
            if is_lon_row(i) != is_lon_state(j) {
                out.push(CouplingEntry {
                    matrix: "M",
                    row: row::NAMES[i],
                    col: state::NAMES[j],
                    value: m[(i, j)],
                });
                out.push(CouplingEntry {
                    matrix: "K",
                    row: row::NAMES[i],
                    col: state::NAMES[j],
                    value: k[(i, j)],
                });
            }
        }
        for j in 0..4 {
            if is_lon_row(i) != is_lon_input(j) {
                out.push(CouplingEntry {
                    matrix: "U",
                    row: row::NAMES[i],
                    col: input::NAMES[j],
                    value: u[(i, j)],
                });
            }
        }
    }
    out
}

/// The threshold below which a scaled coupling entry counts as zero.
pub const DECOUPLING_TOLERANCE: f64 = 1e-12;

/// The largest coupling entry in absolute value (0 when fully decoupled).
pub fn max_coupling(lin: &Linearization<N_STATES, 4>, s: &ChapterScaling) -> f64 {
    coupling_entries(lin, s)
        .iter()
        .map(|e| e.value.abs())
        .fold(0.0, f64::max)
}

/// True when every coupling entry is below [`DECOUPLING_TOLERANCE`]: the
/// longitudinal and lateral forms then describe the full model exactly.
pub fn decouples(lin: &Linearization<N_STATES, 4>, s: &ChapterScaling) -> bool {
    max_coupling(lin, s) < DECOUPLING_TOLERANCE
}

/// The chapter's nondimensional groups (2.105), (2.112), with `U0` read as
/// `Vref`, and the reference quantities that enter (2.104), (2.111);
/// `f64` by default, or any scalar `P` (the symbols of a trace, for the
/// printed forms as formulas).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Groups<P = f64> {
    /// `m1 = m / (1/2 rho Vref S)` (s) (2.105a).
    pub m1: P,
    /// `c1 = c / (2 Vref)` (s) (2.105b).
    pub c1: P,
    /// `b1 = b / (2 Vref)` (s) (2.112a).
    pub b1: P,
    /// `Jx1 = Jx / (1/2 rho Vref^2 S b)` (s^2) (2.112b).
    pub jx1: P,
    /// `Jy1 = Jy / (1/2 rho Vref^2 S c)` (s^2) (2.105c), the pitch normalization.
    pub jy1: P,
    /// `Jz1 = Jz / (1/2 rho Vref^2 S b)` (s^2) (2.112c).
    pub jz1: P,
    /// `Jxz1 = Jxz / (1/2 rho Vref^2 S b)` (s^2) (2.112d).
    pub jxz1: P,
    /// `Jy / (1/2 rho Vref^2 S b)` (s^2): `Jy` normalized as the lateral
    /// moment rows are, which the exact (2.111b) needs (see erratum E3).
    pub jy1_lateral: P,
    /// Reference speed `Vref` (m/s).
    pub vref: P,
    /// Body-axis reference velocity `U0` (m/s).
    pub u0: P,
    /// Body-axis reference velocity `W0` (m/s).
    pub w0: P,
    /// Reference pitch rate `q0` (rad/s).
    pub q0: P,
    /// Reference pitch angle `theta0` (rad).
    pub theta0: P,
    /// Gravity `g` (m/s^2).
    pub g: P,
}

impl Groups<f64> {
    /// The groups of a derivative aircraft.
    pub fn of(ac: &DerivativeAircraft) -> Self {
        let r = &ac.reference;
        let v0 = r.v0();
        Self::from_parameters(
            &ac.mass,
            &ac.geometry,
            r.rho,
            r.speed,
            [v0[0], v0[2], r.q, r.theta, r.g],
        )
    }

    /// The groups from the mass properties, the geometry, the density
    /// `rho` (kg/m^3), the reference speed `vref` (m/s) and `[U0 (m/s), W0
    /// (m/s), q0 (rad/s), theta0 (rad), g (m/s^2)]`.
    pub fn from_parameters(
        mass: &crate::model::rigid_body::MassProperties,
        geometry: &crate::aero::stability_derivatives::Geometry,
        rho: f64,
        vref: f64,
        [u0, w0, q0, theta0, g]: [f64; 5],
    ) -> Self {
        let v = vref;
        let hrv = 0.5 * rho * v;
        let qs = 0.5 * rho * v * v * geometry.s;
        Self {
            m1: mass.m / (hrv * geometry.s),
            c1: geometry.c / (2.0 * v),
            b1: geometry.b / (2.0 * v),
            jx1: mass.jx / (qs * geometry.b),
            jy1: mass.jy / (qs * geometry.c),
            jz1: mass.jz / (qs * geometry.b),
            jxz1: mass.jxz / (qs * geometry.b),
            jy1_lateral: mass.jy / (qs * geometry.b),
            vref: v,
            u0,
            w0,
            q0,
            theta0,
            g,
        }
    }
}

/// The `M`, `K`, `U` of a decoupled form.
pub type Form<const N: usize> = Mku<N>;

fn lon_hand(ac: &DerivativeAircraft, exact: bool) -> Form<4> {
    hand_longitudinal(&Groups::of(ac), &ac.derivatives.values, exact)
}

/// The `M`, `K`, `U` of a decoupled form in the scalar `P`.
pub type FormOf<P, const N: usize> = (SMatrix<P, N, N>, SMatrix<P, N, N>, SMatrix<P, N, 2>);

/// (2.104a-c) from the groups `g` and the derivative table `t` in any
/// scalar: as printed (`exact = false`; signs restored, `U0` read as
/// `Vref`) or with every erratum corrected (`exact = true`). With `f64`
/// these are [`printed_longitudinal`] and [`corrected_longitudinal`]; with
/// the symbols of a trace, their formulas.
pub fn hand_longitudinal<P: Scalar>(
    g: &Groups<P>,
    t: &SMatrix<P, 6, 13>,
    exact: bool,
) -> FormOf<P, 4> {
    let d = |c: usize, a: usize| t[(c, a)];
    let zero = P::zero();
    let one = P::one();
    let (x, z, m) = (coef::CX, coef::CZ, coef::CM);
    let (ct, st) = (g.theta0.cos(), g.theta0.sin());
    // exact-only terms: the udot column (zero on the chessboard of (2.88))
    // and U0/Vref in the Z-q entry (erratum E1).
    let ud = |c: usize| if exact { d(c, arg::UDOT) } else { zero };
    let u0_over_v = if exact { g.u0 / g.vref } else { one };
    #[rustfmt::skip]
    let mm = SMatrix::<P, 4, 4>::new(
        g.m1 - g.c1 * ud(x), -g.c1 * d(x, arg::ALPHADOT),        zero,   zero,
        -g.c1 * ud(z),       g.m1 - g.c1 * d(z, arg::ALPHADOT),  zero,   zero,
        -g.c1 * ud(m),       -g.c1 * d(m, arg::ALPHADOT),        g.jy1, zero,
        zero,                 zero,                                zero,   one,
    );
    #[rustfmt::skip]
    let kk = SMatrix::<P, 4, 4>::new(
        -d(x, arg::U),              -d(x, arg::ALPHA) + g.m1 * g.q0, -g.c1 * d(x, arg::Q) + g.m1 * g.w0 / g.vref,    g.m1 * g.g / g.vref * ct,
        -d(z, arg::U) - g.m1 * g.q0, -d(z, arg::ALPHA),              -g.c1 * d(z, arg::Q) - g.m1 * u0_over_v,        g.m1 * g.g / g.vref * st,
        -d(m, arg::U),              -d(m, arg::ALPHA),               -g.c1 * d(m, arg::Q),                           zero,
        zero,                        zero,                             -one,                                           zero,
    );
    #[rustfmt::skip]
    let uu = SMatrix::<P, 4, 2>::new(
        d(x, arg::DT), d(x, arg::DE),
        d(z, arg::DT), d(z, arg::DE),
        d(m, arg::DT), d(m, arg::DE),
        zero,           zero,
    );
    (mm, kk, uu)
}

fn lat_hand(ac: &DerivativeAircraft, exact: bool) -> Form<5> {
    hand_lateral(&Groups::of(ac), &ac.derivatives.values, exact)
}

/// (2.111a-c) from the groups `g` and the derivative table `t` in any
/// scalar, as printed (`exact = false`; `Jy1` of (2.105c)) or corrected
/// ([`hand_longitudinal`]).
pub fn hand_lateral<P: Scalar>(g: &Groups<P>, t: &SMatrix<P, 6, 13>, exact: bool) -> FormOf<P, 5> {
    let d = |c: usize, a: usize| t[(c, a)];
    let zero = P::zero();
    let one = P::one();
    let (y, l, n) = (coef::CY, coef::CL, coef::CN);
    let (ct, st) = (g.theta0.cos(), g.theta0.sin());
    let u0_over_v = if exact { g.u0 / g.vref } else { one };
    let jy = if exact { g.jy1_lateral } else { g.jy1 };
    let kin_r_phi = if exact { -g.q0 } else { zero };
    #[rustfmt::skip]
    let mm = SMatrix::<P, 5, 5>::new(
        g.m1 - g.b1 * d(y, arg::BETADOT), zero,     zero,     zero, zero,
        -g.b1 * d(l, arg::BETADOT),       g.jx1,   -g.jxz1, zero, zero,
        -g.b1 * d(n, arg::BETADOT),       -g.jxz1, g.jz1,   zero, zero,
        zero,                              zero,     zero,     one, -st,
        zero,                              zero,     zero,     zero, ct,
    );
    #[rustfmt::skip]
    let kk = SMatrix::<P, 5, 5>::new(
        -d(y, arg::BETA), -g.b1 * d(y, arg::P) - g.m1 * g.w0 / g.vref, -g.b1 * d(y, arg::R) + g.m1 * u0_over_v, -g.m1 * g.g / g.vref * ct, zero,
        -d(l, arg::BETA), -g.b1 * d(l, arg::P) - g.q0 * g.jxz1,        -g.b1 * d(l, arg::R) + g.q0 * (g.jz1 - jy), zero,                    zero,
        -d(n, arg::BETA), -g.b1 * d(n, arg::P) + g.q0 * (jy - g.jx1),  -g.b1 * d(n, arg::R) + g.q0 * g.jxz1,    zero,                       zero,
        zero,              -one,                                        zero,                                     zero,                       zero,
        zero,              zero,                                         -one,                                    kin_r_phi,                 zero,
    );
    #[rustfmt::skip]
    let uu = SMatrix::<P, 5, 2>::new(
        d(y, arg::DA), d(y, arg::DR),
        d(l, arg::DA), d(l, arg::DR),
        d(n, arg::DA), d(n, arg::DR),
        zero,           zero,
        zero,           zero,
    );
    (mm, kk, uu)
}

/// `M_LON`, `K_LON`, `U_LON` exactly as printed in (2.104a-c), signs
/// restored, `U0` read as `Vref` in the groups and ratios.
pub fn printed_longitudinal(ac: &DerivativeAircraft) -> Form<4> {
    lon_hand(ac, false)
}

/// `M_LAT`, `K_LAT`, `U_LAT` exactly as printed in (2.111a-c), signs
/// restored, `U0` read as `Vref`, `Jy1` as defined in (2.105c).
pub fn printed_lateral(ac: &DerivativeAircraft) -> Form<5> {
    lat_hand(ac, false)
}

/// (2.104a-c) with every erratum of [`ERRATA`] corrected: equal to
/// [`project_longitudinal`] at every reference of the form (2.92), for any
/// derivatives (the `udot` column included).
pub fn corrected_longitudinal(ac: &DerivativeAircraft) -> Form<4> {
    lon_hand(ac, true)
}

/// (2.111a-c) with every erratum corrected: equal to [`project_lateral`] at
/// every reference of the form (2.92).
pub fn corrected_lateral(ac: &DerivativeAircraft) -> Form<5> {
    lat_hand(ac, true)
}

/// Build a [`Linearization`] (with `A`, `B`) from a hand form.
pub fn longitudinal_system(form: Form<4>) -> Result<Linearization<4, 2>> {
    Linearization::from_mku(LON_STATES, LON_INPUTS, form.0, form.1, form.2)
}

/// Build a [`Linearization`] (with `A`, `B`) from a hand form.
pub fn lateral_system(form: Form<5>) -> Result<Linearization<5, 2>> {
    Linearization::from_mku(LAT_STATES, LAT_INPUTS, form.0, form.1, form.2)
}

/// One place where the chapter's printed matrices differ from the exact
/// linearization.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Erratum {
    /// Short identifier, `E1`...
    pub id: &'static str,
    /// Equation and entry, e.g. `(2.104b) K_LON[Z][q]`.
    pub entry: &'static str,
    /// The printed form (signs restored, `U0` read as `Vref`).
    pub printed: &'static str,
    /// The exact form.
    pub exact: &'static str,
    /// The condition under which the two agree.
    pub holds_when: &'static str,
    /// Why they differ.
    pub cause: &'static str,
    /// The test that proves the row.
    pub test: &'static str,
}

/// The errata of (2.104) and (2.111) against the exact linearization; the
/// same table is `docs/errata.md`.
pub const ERRATA: [Erratum; 6] = [
    Erratum {
        id: "E1",
        entry: "(2.104b) K_LON[Z][q]",
        printed: "-c1 CZ_q - m1",
        exact: "-c1 CZ_q - m1 U0/Vref",
        holds_when: "W0 = 0 (stability axes)",
        cause: "the -q U term of (omega x v)_z gives -m U0 dq; U0 = Vref only when W0 = 0",
        test: "tests/all/chapter_forms.rs::erratum_e1_k_lon_z_q",
    },
    Erratum {
        id: "E2",
        entry: "(2.111b) K_LAT[Y][r]",
        printed: "-b1 CY_r + m1",
        exact: "-b1 CY_r + m1 U0/Vref",
        holds_when: "W0 = 0 (stability axes)",
        cause: "the r U term of (omega x v)_y gives m U0 dr; U0 = Vref only when W0 = 0",
        test: "tests/all/chapter_forms.rs::erratum_e2_k_lat_y_r",
    },
    Erratum {
        id: "E3",
        entry: "(2.111b) K_LAT[L][r]",
        printed: "-b1 Cl_r + q0 (Jz1 - Jy1), Jy1 = Jy/(qbar S c) of (2.105c)",
        exact: "-b1 Cl_r + q0 (Jz - Jy)/(qbar S b)",
        holds_when: "q0 = 0, or b = c",
        cause: "the rolling row is divided by qbar S b, but (2.105c) defines Jy1 with c for the pitching row",
        test: "tests/all/chapter_forms.rs::erratum_e3_e4_jy_normalization",
    },
    Erratum {
        id: "E4",
        entry: "(2.111b) K_LAT[N][p]",
        printed: "-b1 Cn_p + q0 (Jy1 - Jx1), Jy1 = Jy/(qbar S c) of (2.105c)",
        exact: "-b1 Cn_p + q0 (Jy - Jx)/(qbar S b)",
        holds_when: "q0 = 0, or b = c",
        cause: "the yawing row is divided by qbar S b, but Jy1 is normalized with c",
        test: "tests/all/chapter_forms.rs::erratum_e3_e4_jy_normalization",
    },
    Erratum {
        id: "E5",
        entry: "(2.111b) K_LAT[kin_r][phi]",
        printed: "0",
        exact: "-q0",
        holds_when: "q0 = 0",
        cause: "(2.48) assumes e0' = 0, but at a reference with q0 != 0 the pitch angle changes, theta0' = q0; the dropped term dS321 e0' of (2.47) gives d r / d phi = -cos(phi0) theta0' = -q0",
        test: "tests/all/chapter_forms.rs::erratum_e5_kinematic_r_phi",
    },
    Erratum {
        id: "E6",
        entry: "(2.104a) M_LON column u",
        printed: "(m1, 0, 0, 0)",
        exact: "(m1 - c1 CX_udot, -c1 CZ_udot, -c1 Cm_udot, 0)",
        holds_when: "CX_udot = CZ_udot = Cm_udot = 0 (the chessboard of (2.88))",
        cause: "(2.88) sets the udot column to zero; a model whose coefficients depend on U' (e.g. through alpha-dot when W0 != 0) has these terms",
        test: "tests/all/chapter_forms.rs::erratum_e6_udot_column",
    },
];

/// Predicted difference `printed - exact` of the longitudinal form, entry by
/// entry, from the errata table (used by the tests and by `verify`).
pub fn longitudinal_errata_difference(ac: &DerivativeAircraft) -> Form<4> {
    let g = Groups::of(ac);
    let t = &ac.derivatives.values;
    let mut dm = SMatrix::<f64, 4, 4>::zeros();
    let mut dk = SMatrix::<f64, 4, 4>::zeros();
    // E1: printed -m1, exact -m1 U0/Vref
    dk[(1, 2)] = -g.m1 + g.m1 * g.u0 / g.vref;
    // E6: printed 0 for the udot column
    dm[(0, 0)] = g.c1 * t[(coef::CX, arg::UDOT)];
    dm[(1, 0)] = g.c1 * t[(coef::CZ, arg::UDOT)];
    dm[(2, 0)] = g.c1 * t[(coef::CM, arg::UDOT)];
    (dm, dk, SMatrix::zeros())
}

/// Predicted difference `printed - exact` of the lateral form.
pub fn lateral_errata_difference(ac: &DerivativeAircraft) -> Form<5> {
    let g = Groups::of(ac);
    let dm = SMatrix::<f64, 5, 5>::zeros();
    let mut dk = SMatrix::<f64, 5, 5>::zeros();
    // E2
    dk[(0, 2)] = g.m1 - g.m1 * g.u0 / g.vref;
    // E3, E4
    dk[(1, 2)] = -g.q0 * g.jy1 + g.q0 * g.jy1_lateral;
    dk[(2, 1)] = g.q0 * g.jy1 - g.q0 * g.jy1_lateral;
    // E5
    dk[(4, 3)] = g.q0;
    (dm, dk, SMatrix::zeros())
}
