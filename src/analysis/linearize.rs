//! Exact linearization of an implicit model `F(x', x, u) = 0` by dual
//! numbers, (2.37)-(2.42) generalized: `M dx' + K dx = U du` with
//! `M = dF/dx'`, `K = dF/dx`, `U = -dF/du`, and the state-space form
//! `A = -M^-1 K`, `B = M^-1 U` (2.103), (2.110).
//!
//! The derivatives are those of the residual itself, evaluated with vector
//! dual numbers (`DualSVec64`): exact to rounding, with no step size.

use crate::error::{Error, Result};
use crate::model::aerodynamics::AeroModel;
use crate::model::equations::{residual, RigidAircraft, N_STATES};
use crate::model::kinematics::euler_rates;
use crate::model::scalar::Scalar;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use num_dual::{Derivative, DualSVec64};

pub use crate::model::scalar::{constant, jacobian_of, seed, values};

/// A model written as an implicit residual `F(x', x, u)` with `NX` states
/// and `NU` inputs: one required method, generic over the scalar, and its
/// Jacobians (2.42), by dual numbers over the residual unless the model
/// has them otherwise (a generated model,
/// [`crate::analysis::codegen::generated::GeneratedModel`], computes them
/// in straight-line code).
pub trait ImplicitSystem<const NX: usize, const NU: usize> {
    /// The residual `F(x', x, u)`; zero along a solution.
    fn residual<D: Scalar>(
        &self,
        xdot: &SVector<D, NX>,
        x: &SVector<D, NX>,
        u: &SVector<D, NU>,
    ) -> SVector<D, NX>;

    /// `M = dF/dx'`, `K = dF/dx`, `U = -dF/du` at `(x0', x0, u0)`: by
    /// default one dual-number pass of [`ImplicitSystem::residual`] per
    /// argument.
    fn jacobians(
        &self,
        xdot0: &SVector<f64, NX>,
        x0: &SVector<f64, NX>,
        u0: &SVector<f64, NU>,
    ) -> (
        SMatrix<f64, NX, NX>,
        SMatrix<f64, NX, NX>,
        SMatrix<f64, NX, NU>,
    ) {
        let fm = self.residual(&seed(xdot0), &constant(x0), &constant(u0));
        let fk = self.residual(&constant(xdot0), &seed(x0), &constant(u0));
        let fu = self.residual(&constant(xdot0), &constant(x0), &seed(u0));
        (jacobian_of(&fm), jacobian_of(&fk), -jacobian_of(&fu))
    }
}

impl<A: AeroModel> ImplicitSystem<N_STATES, 4> for RigidAircraft<A> {
    fn residual<D: Scalar>(
        &self,
        xdot: &SVector<D, N_STATES>,
        x: &SVector<D, N_STATES>,
        u: &SVector<D, 4>,
    ) -> SVector<D, N_STATES> {
        residual(self, xdot, x, u)
    }
}

/// The three Jacobians of an implicit model at `(x0', x0, u0)`: `M = dF/dx'`,
/// `K = dF/dx`, `U = -dF/du` (the minus sign so that `M dx' + K dx = U du`),
/// as [`ImplicitSystem::jacobians`] computes them.
pub fn jacobians<S: ImplicitSystem<NX, NU>, const NX: usize, const NU: usize>(
    sys: &S,
    xdot0: &SVector<f64, NX>,
    x0: &SVector<f64, NX>,
    u0: &SVector<f64, NU>,
) -> (
    SMatrix<f64, NX, NX>,
    SMatrix<f64, NX, NX>,
    SMatrix<f64, NX, NU>,
) {
    sys.jacobians(xdot0, x0, u0)
}

/// The state-space form `A = -M^-1 K`, `B = M^-1 U` of `M x' + K x = U u`.
///
/// `M` is refused ([`Error::SingularMass`]) when it has no LU inverse or its
/// 1-norm condition number exceeds `1e14`; the message names the condition
/// (for the rigid aircraft, see [`diagnose_mass_matrix`]).
pub fn state_space<const NX: usize, const NU: usize>(
    m: &SMatrix<f64, NX, NX>,
    k: &SMatrix<f64, NX, NX>,
    u: &SMatrix<f64, NX, NU>,
) -> Result<(SMatrix<f64, NX, NX>, SMatrix<f64, NX, NU>)> {
    let minv = invert_checked(m, "M")?;
    Ok((-(minv * k), minv * u))
}

/// Invert a square matrix, refusing a singular or ill-conditioned one
/// (1-norm condition number above `1e14`).
pub fn invert_checked<const N: usize>(
    m: &SMatrix<f64, N, N>,
    what: &str,
) -> Result<SMatrix<f64, N, N>> {
    if m.iter().any(|x| !x.is_finite()) {
        return Err(Error::SingularMass {
            condition: format!("{what} has a non-finite entry"),
            cond: f64::INFINITY,
        });
    }
    let inv = m.try_inverse().ok_or_else(|| Error::SingularMass {
        condition: format!("{what} has no inverse (exactly singular)"),
        cond: f64::INFINITY,
    })?;
    let cond = norm1(m) * norm1(&inv);
    if !cond.is_finite() || cond > 1e14 {
        return Err(Error::SingularMass {
            condition: format!("{what} is numerically singular"),
            cond,
        });
    }
    Ok(inv)
}

/// Value of [`mass_condition`] at which a report warns that `M` is nearly
/// singular (an aerodynamic `v'`-derivative all but cancels the mass); `M`
/// is refused when its own condition number exceeds `1e14`.
pub const ILL_CONDITIONED: f64 = 1e8;

/// How close the 9-state `M = dF/dx'` is to singular, as the 1-norm
/// condition number of `R^-1 M`, with `R = diag(m I, J, S321(e0))` the
/// rigid-body part of `M` (its blocks `M[3..6, 3..6]` and `M[6..9, 6..9]`,
/// and `m I` for the force rows): this is `I` plus the aerodynamic
/// `v'`-derivatives (alpha-dot, beta-dot, u-dot) over the mass, so it does
/// not depend on units, is about 1 for an ordinary aircraft, and grows like
/// `1 / eps` when a pivot such as `m1 - c1 CZ_alphadot` of (2.104a) is `eps`
/// times `m1`. `mass` is `m` (kg). Infinite when `M` has no inverse.
pub fn mass_condition(m: &SMatrix<f64, N_STATES, N_STATES>, mass: f64) -> f64 {
    if m.iter().any(|x| !x.is_finite()) || !(mass.is_finite() && mass > 0.0) {
        return f64::INFINITY;
    }
    let mut r = SMatrix::<f64, N_STATES, N_STATES>::zeros();
    for i in 0..3 {
        r[(i, i)] = mass;
        for j in 0..3 {
            r[(3 + i, 3 + j)] = m[(3 + i, 3 + j)];
            r[(6 + i, 6 + j)] = m[(6 + i, 6 + j)];
        }
    }
    let n = match r.try_inverse() {
        Some(ri) => ri * m,
        None => return f64::INFINITY,
    };
    match n.try_inverse() {
        Some(inv) => {
            let c = norm1(&n) * norm1(&inv);
            if c.is_finite() {
                c
            } else {
                f64::INFINITY
            }
        }
        None => f64::INFINITY,
    }
}

/// The 1-norm (largest absolute column sum) of a matrix.
pub fn norm1<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> f64 {
    (0..C)
        .map(|j| (0..R).map(|i| m[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// A linearized model `M x' + K x = U u`, `x' = A x + B u`, with the names
/// of its states and inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct Linearization<const NX: usize, const NU: usize> {
    /// State names, in order.
    pub states: [&'static str; NX],
    /// Input names, in order.
    pub inputs: [&'static str; NU],
    /// `M = dF/dx'`.
    pub m: SMatrix<f64, NX, NX>,
    /// `K = dF/dx`.
    pub k: SMatrix<f64, NX, NX>,
    /// `U = -dF/du`.
    pub u: SMatrix<f64, NX, NU>,
    /// `A = -M^-1 K`.
    pub a: SMatrix<f64, NX, NX>,
    /// `B = M^-1 U`.
    pub b: SMatrix<f64, NX, NU>,
}

impl<const NX: usize, const NU: usize> Linearization<NX, NU> {
    /// Build from `M`, `K`, `U`, computing `A` and `B` (errors as
    /// [`state_space`]).
    pub fn from_mku(
        states: [&'static str; NX],
        inputs: [&'static str; NU],
        m: SMatrix<f64, NX, NX>,
        k: SMatrix<f64, NX, NX>,
        u: SMatrix<f64, NX, NU>,
    ) -> Result<Self> {
        let (a, b) = state_space(&m, &k, &u)?;
        check_finite("K", &k)?;
        check_finite("U", &u)?;
        check_finite("A", &a)?;
        check_finite("B", &b)?;
        Ok(Self {
            states,
            inputs,
            m,
            k,
            u,
            a,
            b,
        })
    }
}

/// Whether every entry is finite, without branches: `v * 0` is 0 for a
/// finite `v` and NaN for an infinity or a NaN, and eight independent
/// partial sums keep it vectorizable (it is on the hot path of the sweep).
#[inline]
pub(crate) fn all_finite(x: &[f64]) -> bool {
    if x.len() < 16 {
        // short (a trim's residual, step or Jacobian): the exponent bits of
        // each, without the serial chain of additions below (measured: a
        // twentieth of a level trim on generated kernels)
        return x.iter().fold(true, |ok, v| ok & v.is_finite());
    }
    let mut acc = [0.0f64; 8];
    let mut it = x.chunks_exact(8);
    for c in &mut it {
        for k in 0..8 {
            acc[k] += c[k] * 0.0;
        }
    }
    let mut tail = 0.0;
    for v in it.remainder() {
        tail += v * 0.0;
    }
    acc.iter().sum::<f64>() + tail == 0.0
}

/// Refuse a matrix of a linearization with a non-finite entry (NaN from a
/// model evaluated outside its domain, or an overflow from enormous
/// parameters), naming the matrix and the first such entry.
#[inline]
fn check_finite<const R: usize, const C: usize>(name: &str, x: &SMatrix<f64, R, C>) -> Result<()> {
    if all_finite(x.as_slice()) {
        Ok(())
    } else {
        Err(non_finite(name, x.as_slice(), R))
    }
}

#[cold]
fn non_finite(name: &str, column_major: &[f64], rows: usize) -> Error {
    let k = column_major
        .iter()
        .position(|v| !v.is_finite())
        .unwrap_or(0);
    Error::OutOfRange {
        field: format!("{name}[{}][{}]", k % rows, k / rows),
        value: column_major.get(k).copied().unwrap_or(f64::NAN),
        reason: "the linearization has a non-finite entry (a model evaluated outside its domain, or parameters so large that the arithmetic overflows)".into(),
    }
}

/// The reference state derivative `x0'` at which a rigid aircraft is
/// linearized: zero accelerations (`v' = 0`, `omega' = 0`, (2.37)) and
/// Euler-angle rates from the reference body rates, `e0' = S321^-1 omega0`
/// (2.2). With `q0 != 0` this gives `theta0' = q0 cos(phi0)`: the chapter's
/// assumption `e0' = 0` of (2.48) does not hold, and the reference is a
/// frozen-time one. Fails at the Euler singularity.
pub fn reference_xdot(x0: &SVector<f64, N_STATES>) -> Result<SVector<f64, N_STATES>> {
    use crate::model::equations::state;
    let e = Vector3::new(x0[state::PHI], x0[state::THETA], x0[state::PSI]);
    Ok(xdot_with(x0, &crate::model::kinematics::s321_inv(&e)?))
}

/// [`reference_xdot`] with `S321(e0)^-1` supplied: `e' = S321^-1 omega0`
/// (2.2), everything else zero.
fn xdot_with(x0: &SVector<f64, N_STATES>, sinv: &Matrix3<f64>) -> SVector<f64, N_STATES> {
    use crate::model::equations::state;
    let om = Vector3::new(x0[state::P], x0[state::Q], x0[state::R]);
    let mut xd = SVector::<f64, N_STATES>::zeros();
    xd.fixed_rows_mut::<3>(state::PHI).copy_from(&(sinv * om));
    xd
}

/// Names the physical condition that makes the rigid aircraft's `M` singular.
/// `M` is block lower triangular (the force rows depend on `v'` only, the
/// moment rows on `v'` and `omega'`, the kinematic rows on `e'`), so it is
/// singular exactly when one of its diagonal blocks is: the kinematic block
/// `S321(e0)` (determinant `cos(theta0)`), the inertia `J` (excluded by
/// validation), or the force block `m I - dF_a/dv'`, which is singular when
/// the added mass of the `udot`/`betadot`/`alphadot` derivatives cancels the
/// mass (for the chapter's model with only `CZ_alphadot`: `m1 - c1
/// CZ_alphadot = 0`). The force block is judged by its smallest singular
/// value relative to its largest, and the direction of its null vector names
/// the derivative.
pub fn diagnose_mass_matrix(m: &SMatrix<f64, N_STATES, N_STATES>) -> Option<String> {
    let kin = m.fixed_view::<3, 3>(6, 6).into_owned();
    let dkin = kin.determinant();
    if dkin.abs() < crate::model::kinematics::SINGULAR_COS_THETA {
        return Some(format!(
            "kinematic block S321(e0) has determinant cos(theta0) = {dkin:e}: Euler-angle singularity at theta0 = +-90 deg"
        ));
    }
    let fb = m.fixed_view::<3, 3>(0, 0).into_owned();
    let svd = fb.svd(false, true);
    let smax = svd.singular_values.max();
    let (kmin, smin) = svd
        .singular_values
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(k, s)| (k, *s))
        .unwrap_or((0, 0.0));
    if smax == 0.0 || smin / smax < 1e-12 {
        let dir = svd
            .v_t
            .map(|vt| {
                let row = vt.row(kmin);
                let k = (0..3)
                    .max_by(|&a, &b| row[a].abs().total_cmp(&row[b].abs()))
                    .unwrap_or(2);
                ["U' (u-dot)", "V' (beta-dot)", "W' (alpha-dot)"][k]
            })
            .unwrap_or("W' (alpha-dot)");
        return Some(format!(
            "the force block m I - dF_a/dv' of M is singular (smallest/largest singular value {:e}) along {dir}: the added mass of the u-dot, beta-dot or alpha-dot derivatives cancels the mass (for the chapter's model, e.g. m1 - c1 CZ_alphadot = 0 with CZ_udot = CZ_betadot = 0, or m1 - b1 CY_betadot = 0)",
            if smax == 0.0 { 0.0 } else { smin / smax },
        ));
    }
    let jb = m.fixed_view::<3, 3>(3, 3).into_owned();
    if jb.determinant().abs() <= 1e-12 * jb.abs().max().powi(3) {
        return Some("the inertia block J of M is singular".into());
    }
    None
}

/// Linearize a rigid aircraft at `(x0, u0)` with the reference derivative of
/// [`reference_xdot`]: the full 9-state dimensional `M`, `K`, `U`, `A`, `B`.
pub fn linearize_aircraft<A: AeroModel>(
    ac: &RigidAircraft<A>,
    x0: &SVector<f64, N_STATES>,
    u0: &SVector<f64, 4>,
) -> Result<Linearization<N_STATES, 4>> {
    let xd0 = reference_xdot(x0)?;
    let (m, k, u) = jacobians(ac, &xd0, x0, u0);
    Linearization::from_mku(
        crate::model::equations::state::NAMES,
        crate::model::equations::input::NAMES,
        m,
        k,
        u,
    )
    .map_err(|e| match (e, diagnose_mass_matrix(&m)) {
        (Error::SingularMass { cond, .. }, Some(c)) => Error::SingularMass { condition: c, cond },
        (e, _) => e,
    })
}

/// Directions of the one-pass Jacobian of [`linearize_rigid_fast`]: `v'` (3),
/// `x` (9), `u` (4).
const FAST_DIRS: usize = 16;

/// The same linearization as [`linearize_aircraft`], computed in one pass of
/// 16-wide static vector duals and with `M` inverted by blocks; for sweeps
/// and benchmarks.
///
/// It uses the structure of the residual (2.36): `omega'` enters only the
/// moment rows, as `J omega'`, and `e'` only the kinematic rows, as `S321(e)
/// e'` (the aerodynamic model receives `v'` but not `omega'` or `e'`), so
/// `dF/domega' = [0; J; 0]` and `dF/de' = [0; 0; S321(e0)]` exactly and only
/// the three `v'` directions need seeding. `M` is then block lower
/// triangular, `[[F, 0, 0], [G, J, 0], [0, 0, S]]`, and `M^-1 R` is solved
/// block by block with `S321^-1` in closed form (2.3). Tested equal to
/// [`linearize_aircraft`].
pub fn linearize_rigid_fast<A: AeroModel>(
    ac: &RigidAircraft<A>,
    x0: &SVector<f64, N_STATES>,
    u0: &SVector<f64, 4>,
) -> Result<Linearization<N_STATES, 4>> {
    use crate::model::equations::state;
    type D = DualSVec64<FAST_DIRS>;
    // the sines and cosines of the attitude once, for x0' = (0, 0, 0, 0, 0,
    // 0, S321^-1 omega0) (as `reference_xdot`, same operations), S321 and
    // S321^-1
    let e0 = Vector3::new(x0[state::PHI], x0[state::THETA], x0[state::PSI]);
    let trig = crate::model::kinematics::EulerTrig::of(&e0);
    let sinv = crate::model::kinematics::s321_inv_of(e0[crate::model::kinematics::THETA], &trig)?;
    let xd0 = xdot_with(x0, &sinv);
    let mut xd = SVector::<D, N_STATES>::from_fn(|i, _| D::from_re(xd0[i]));
    for k in 0..3 {
        xd[state::U + k] = D::from_re(xd0[state::U + k]).derivative(k);
    }
    let x = SVector::<D, N_STATES>::from_fn(|i, _| D::from_re(x0[i]).derivative(3 + i));
    let u = SVector::<D, 4>::from_fn(|i, _| D::from_re(u0[i]).derivative(12 + i));
    let f = residual(ac, &xd, &x, &u);
    // The derivative parts, read straight out of the duals (row-major
    // arrays: no nalgebra views or iterators on the hot path).
    let d: [[f64; FAST_DIRS]; N_STATES] = std::array::from_fn(|i| match &f[i].eps {
        Derivative(Some(e)) => (*e).into(),
        Derivative(None) => [0.0; FAST_DIRS],
    });
    let j = ac.mass.inertia();
    let s = crate::model::kinematics::s321_of(&trig);
    // Every matrix is built from its values (`from_fn`), not zeroed and
    // then filled: zeroing the 2.5 kB of the five matrices first was a
    // twentieth of the linearization.
    // M = [[F, 0, 0], [G, J, 0], [0, 0, S]]: its first three columns from
    // the v' seeds (all rows), J and S321(e0) exactly
    let m = SMatrix::<f64, N_STATES, N_STATES>::from_fn(|r, c| match (r / 3, c / 3) {
        (_, 0) => d[r][c],
        (1, 1) => j[(r - 3, c - 3)],
        (2, 2) => s[(r - 6, c - 6)],
        _ => 0.0,
    });
    // block solve
    let fblk = Matrix3::from_fn(|r, c| d[r][c]);
    let g = Matrix3::from_fn(|r, c| d[3 + r][c]);
    let sing = |condition: String| Error::SingularMass {
        condition,
        cond: f64::INFINITY,
    };
    let finv = fblk
        .try_inverse()
        .filter(|fi| norm1(&fblk) * norm1(fi) < 1e14)
        .ok_or_else(|| Error::SingularMass {
            condition: diagnose_mass_matrix(&m)
                .unwrap_or_else(|| "force block of M is singular".into()),
            cond: mass_condition(&m, ac.mass.m),
        })?;
    let jinv = j
        .try_inverse()
        .ok_or_else(|| sing("the inertia J is singular".into()))?;
    // `Y = -M^-1 D` for all sixteen seeded columns `D` at once, by block
    // rows: `Y1 = F^-1 R1`, `Y2 = J^-1 (R2 - G Y1)`, `Y3 = S^-1 R3` with
    // `R = -D`. Each block row is three 16-wide rows combined, the same
    // products and sums in the same order as a column at a time, so that
    // the compiler vectorizes along the columns. Columns 3..12 of `Y` are
    // `A = -M^-1 K` (the x seeds) and 12..16 are `B = M^-1 U` with `U =
    // -dF/du` (the u seeds); columns 0..3 (the v' seeds) are not used.
    // (Negating `D` first measured faster than folding the signs into the
    // 3x3 factors, 470 against 515 ns for W1, though both give the same
    // bits.)
    let neg: [[f64; FAST_DIRS]; N_STATES] = std::array::from_fn(|i| d[i].map(|v| -v));
    let y1 = mat3_rows(&finv, [&neg[0], &neg[1], &neg[2]]);
    let gy = mat3_rows(&g, [&y1[0], &y1[1], &y1[2]]);
    let r2: [[f64; FAST_DIRS]; 3] =
        std::array::from_fn(|k| std::array::from_fn(|c| neg[3 + k][c] - gy[k][c]));
    let y2 = mat3_rows(&jinv, [&r2[0], &r2[1], &r2[2]]);
    let y3 = mat3_rows(&sinv, [&neg[6], &neg[7], &neg[8]]);
    let y = [
        y1[0], y1[1], y1[2], y2[0], y2[1], y2[2], y3[0], y3[1], y3[2],
    ];
    // a non-finite entry of M, K or U propagates into A or B (checked on
    // all of `Y` at once, then, only if that fails, on A and B themselves,
    // so that the error names the matrix and entry)
    let a = SMatrix::<f64, N_STATES, N_STATES>::from_fn(|r, c| y[r][3 + c]);
    let b = SMatrix::<f64, N_STATES, 4>::from_fn(|r, c| y[r][12 + c]);
    if !all_finite(y.as_flattened()) {
        if !all_finite(a.as_slice()) {
            return Err(non_finite("A", a.as_slice(), N_STATES));
        }
        if !all_finite(b.as_slice()) {
            return Err(non_finite("B", b.as_slice(), N_STATES));
        }
    }
    Ok(Linearization {
        states: crate::model::equations::state::NAMES,
        inputs: crate::model::equations::input::NAMES,
        m,
        k: SMatrix::from_fn(|r, c| d[r][3 + c]),
        u: SMatrix::from_fn(|r, c| -d[r][12 + c]),
        a,
        b,
    })
}

/// Three rows `out[k] = a[k][0] src[0] + a[k][1] src[1] + a[k][2] src[2]`
/// (a 3x3 matrix times three 16-wide rows, the sums left to right): one
/// block row of the block solve in [`linearize_rigid_fast`].
#[inline(always)]
fn mat3_rows(a: &Matrix3<f64>, src: [&[f64; FAST_DIRS]; 3]) -> [[f64; FAST_DIRS]; 3] {
    std::array::from_fn(|k| {
        let (a0, a1, a2) = (a[(k, 0)], a[(k, 1)], a[(k, 2)]);
        std::array::from_fn(|c| a0 * src[0][c] + a1 * src[1][c] + a2 * src[2][c])
    })
}

/// A second, independent derivation of `A` and `B` for a rigid aircraft:
/// differentiate the explicit state derivative `x' = G(x, u)` itself, with
/// the Euler-angle rates written as `e' = S321(e)^-1 omega` (2.2) instead of
/// the implicit rows `S321(e) e' - omega`, and `v', omega'` obtained by
/// solving the six dynamic rows of (2.36) by Newton iterations carried out in
/// dual arithmetic (so the derivative parts converge to `d x'/dx`,
/// `d x'/du`). No `M`, `K`, `U` are assembled and no `-M^-1 K` is formed;
/// used as the reference of benchmark W5 and in the tests.
pub fn state_space_explicit<A: AeroModel>(
    ac: &RigidAircraft<A>,
    x0: &SVector<f64, N_STATES>,
    u0: &SVector<f64, 4>,
) -> Result<(SMatrix<f64, N_STATES, N_STATES>, SMatrix<f64, N_STATES, 4>)> {
    use crate::model::equations::state;
    type D = DualSVec64<13>;
    // the real 6x6 dynamic block of M by its own dual pass over (v', omega')
    let xd0 = reference_xdot(x0)?;
    let f6 = {
        type E = DualSVec64<6>;
        let xd = SVector::<E, N_STATES>::from_fn(|i, _| {
            if i < 6 {
                E::from_re(xd0[i]).derivative(i)
            } else {
                E::from_re(xd0[i])
            }
        });
        let f = residual(ac, &xd, &constant(x0), &constant(u0));
        let j = jacobian_of(&f);
        j.fixed_view::<6, 6>(0, 0).into_owned()
    };
    let f6inv = invert_checked(&f6, "the dynamic block of M")?;
    let x = SVector::<D, N_STATES>::from_fn(|i, _| D::from_re(x0[i]).derivative(i));
    let u = SVector::<D, 4>::from_fn(|i, _| D::from_re(u0[i]).derivative(9 + i));
    let e = Vector3::new(x[state::PHI], x[state::THETA], x[state::PSI]);
    let om = Vector3::new(x[state::P], x[state::Q], x[state::R]);
    let ed = euler_rates(&e, &om)?;
    let mut xd = SVector::<D, N_STATES>::zeros();
    xd.fixed_rows_mut::<3>(state::PHI).copy_from(&ed);
    for _ in 0..4 {
        let f = residual(ac, &xd, &x, &u);
        for i in 0..6 {
            let mut step = D::from_re(0.0);
            for k in 0..6 {
                step += f[k] * f6inv[(i, k)];
            }
            xd[i] -= step;
        }
    }
    let j = jacobian_of(&xd);
    Ok((
        j.fixed_view::<9, 9>(0, 0).into_owned(),
        j.fixed_view::<9, 4>(0, 9).into_owned(),
    ))
}
