//! Generated trim equations ([`GeneratedKernels`]): the two setups they are
//! traced from (straight flight in `(alpha, de, dT)`, the reduced
//! coordinated turn in `(alpha, beta, dT, de, da, dr)`), the generic
//! equations of each in the kernels' argument order for tracing
//! ([`level_equations`], [`turn_equations`]), and the evaluators through
//! which Newton runs on dual numbers or on the kernels.

use super::condition::TrimPoint;
use super::equations::{equations, equations_and_rows, Evaluated, Params, RowScale, Rule, Setup};
use super::turn::reduced_turn_setup;
use crate::aero::buildup::GeneratedKernels;
use crate::analysis::linearize::values;
use crate::error::Result;
use crate::model::aerodynamics::{AeroModel, Ambient};
use crate::model::equations::RigidAircraft;
use crate::model::jet::ForwardDual;
use crate::model::rigid_body::MassProperties;
use crate::model::scalar::Scalar;
use nalgebra::{SMatrix, SVector};

/// Unknowns of the level kernel: `(alpha, de, dT)`.
pub const LEVEL_UNKNOWNS: [&str; 3] = ["alpha", "de", "dT"];
/// Parameters of the level kernel: airspeed `V` (m/s), flight-path angle
/// `gamma` (rad), air density `rho` (kg/m^3).
pub const LEVEL_PARAMETERS: [&str; 3] = ["V", "gamma", "rho"];
/// Unknowns of the turn kernel: `(alpha, beta, dT, de, da, dr)`.
pub const TURN_UNKNOWNS: [&str; 6] = ["alpha", "beta", "dT", "de", "da", "dr"];
/// Parameters of the turn kernel: airspeed `V` (m/s), flight-path angle
/// `gamma` (rad), air density `rho` (kg/m^3), turn rate `psi'` (rad/s).
pub const TURN_PARAMETERS: [&str; 4] = ["V", "gamma", "rho", "psi_dot"];

/// The setup of the level kernel: straight flight, as
/// [`super::equations::build`] makes it for [`super::Maneuver::Straight`].
fn level_setup() -> Setup<3> {
    Setup::straight(Rule::None)
}

/// The base point of a kernel: every fixed quantity zero but the turn rate.
fn base<D: Scalar>(speed: D, turn_rate: D) -> TrimPoint<D> {
    let z = D::zero();
    TrimPoint {
        airspeed: speed,
        alpha: z,
        beta: z,
        phi: z,
        theta: z,
        psi: z,
        theta_rate: z,
        turn_rate,
        controls: [z; 4],
    }
}

fn params<D: Scalar>(speed: D, gamma: D, rho: D, turn_rate: D) -> Params<D> {
    Params {
        base: base(speed, turn_rate),
        speed,
        gamma,
        load_factor: D::one(),
        air: Ambient::density(rho),
    }
}

/// The scaled equations of straight flight (`U'`, `W'` in m/s^2, `q'` in
/// rad/s^2; (2.36a-f) with the force rows over `m` and the moment rows
/// through `J^-1`, `theta = alpha + gamma`, wings level, no sideslip, at
/// the density `rho` alone) at `z = (alpha, de, dT)`, `p = (V, gamma,
/// rho)`: what `NAME_trim_level` computes. Generic over the scalar, for
/// tracing and as the reference of the generated kernels.
///
/// [`crate::Error::InvalidParameter`] when the inertia tensor is singular.
pub fn level_equations<D: Scalar, A: AeroModel>(
    mass: &MassProperties,
    g: f64,
    aero: &A,
    z: &[D; 3],
    p: &[D; 3],
) -> Result<[D; 3]> {
    kernel_equations(
        mass,
        g,
        aero,
        &level_setup(),
        &params(p[0], p[1], p[2], D::zero()),
        z,
    )
}

/// The six scaled accelerations of the reduced coordinated turn (bank and
/// pitch from the zero-lateral-load and climb-rate constraints in closed
/// form, [`super::coordinated_turn_attitude`]; at the density `rho` alone)
/// at `z = (alpha, beta, dT, de, da, dr)`, `p = (V, gamma, rho, psi')`:
/// what `NAME_trim_turn` computes. Generic over the scalar.
///
/// [`crate::Error::InvalidParameter`] when the inertia tensor is singular.
pub fn turn_equations<D: Scalar, A: AeroModel>(
    mass: &MassProperties,
    g: f64,
    aero: &A,
    z: &[D; 6],
    p: &[D; 4],
) -> Result<[D; 6]> {
    kernel_equations(
        mass,
        g,
        aero,
        &reduced_turn_setup(),
        &params(p[0], p[1], p[2], p[3]),
        z,
    )
}

/// The scaled trim equations of `setup` at `par` and `z` for the aircraft
/// of `mass`, `g`, `aero` ([`level_equations`], [`turn_equations`]).
fn kernel_equations<D: Scalar, A: AeroModel, const N: usize>(
    mass: &MassProperties,
    g: f64,
    aero: &A,
    setup: &Setup<N>,
    par: &Params<D>,
    z: &[D; N],
) -> Result<[D; N]> {
    let sc = RowScale::of(mass)?;
    // the air is the parameters' (`par.air`): the aircraft's own is unused
    let ac = RigidAircraft {
        mass: *mass,
        g,
        rho: f64::NAN,
        altitude: None,
        speed_of_sound: None,
        aero,
    };
    Ok(equations(&ac, &sc, setup, par, &SVector::from(*z)).into())
}

/// The trim equations as Newton evaluates them: with their Jacobian, and
/// the value alone (with what it was computed from, when at hand, for the
/// report).
pub(super) trait TrimEquations<const N: usize> {
    /// The equations and their Jacobian at `z`.
    fn with_jacobian(&self, z: &SVector<f64, N>) -> (SVector<f64, N>, SMatrix<f64, N, N>);
    /// The equations at `z`.
    fn value(&self, z: &SVector<f64, N>) -> (SVector<f64, N>, Option<Evaluated<f64>>);
}

/// The generic equations, the Jacobian from the dual type `J`.
pub(super) struct DualEquations<'a, A, J, const N: usize> {
    pub(super) ac: &'a RigidAircraft<&'a A>,
    pub(super) sc: &'a RowScale,
    pub(super) setup: &'a Setup<N>,
    pub(super) par: &'a Params<f64>,
    pub(super) lifted: Params<J>,
}

impl<A: AeroModel, J: ForwardDual<N>, const N: usize> TrimEquations<N>
    for DualEquations<'_, A, J, N>
{
    #[inline(always)]
    fn with_jacobian(&self, z: &SVector<f64, N>) -> (SVector<f64, N>, SMatrix<f64, N, N>) {
        let g = equations(
            self.ac,
            self.sc,
            self.setup,
            &self.lifted,
            &J::seed_vector(z),
        );
        (values(&g), J::jacobian(&g))
    }
    #[inline(always)]
    fn value(&self, z: &SVector<f64, N>) -> (SVector<f64, N>, Option<Evaluated<f64>>) {
        let (f, rows) = equations_and_rows(self.ac, self.sc, self.setup, self.par, z);
        (f, Some(rows))
    }
}

/// A kernel's value: `(z, p) -> r`, 0 or 1 (not finite).
type KernelFn<const K: usize, const P: usize> = fn(&[f64; K], &[f64; P], &mut [f64; K]) -> i32;
/// A kernel's value and Jacobian (column-major).
type KernelJacobianFn<const K: usize, const P: usize, const KK: usize> =
    fn(&[f64; K], &[f64; P], &mut [f64; K], &mut [f64; KK]) -> i32;

/// A generated kernel of `K` unknowns and `P` parameters (`KK = K * K`
/// Jacobian entries), for Newton on `N = K` unknowns (a kernel is only
/// built for a setup of `K` unknowns; at another `N` every entry is NaN).
pub(super) struct KernelEquations<const K: usize, const P: usize, const KK: usize> {
    pub(super) value: KernelFn<K, P>,
    pub(super) jacobian: KernelJacobianFn<K, P, KK>,
    pub(super) p: [f64; P],
}

impl<const K: usize, const P: usize, const KK: usize, const N: usize> TrimEquations<N>
    for KernelEquations<K, P, KK>
{
    #[inline(always)]
    fn with_jacobian(&self, z: &SVector<f64, N>) -> (SVector<f64, N>, SMatrix<f64, N, N>) {
        let mut f = SVector::<f64, N>::repeat(f64::NAN);
        let mut j = SMatrix::<f64, N, N>::repeat(f64::NAN);
        let zz: std::result::Result<&[f64; K], _> = z.as_slice().try_into();
        let fa: std::result::Result<&mut [f64; K], _> = f.as_mut_slice().try_into();
        let ja: std::result::Result<&mut [f64; KK], _> = j.as_mut_slice().try_into();
        if let (Ok(zz), Ok(fa), Ok(ja)) = (zz, fa, ja) {
            // a non-finite entry is caught by Newton's own finiteness checks
            let _ = (self.jacobian)(zz, &self.p, fa, ja);
        }
        (f, j)
    }
    #[inline(always)]
    fn value(&self, z: &SVector<f64, N>) -> (SVector<f64, N>, Option<Evaluated<f64>>) {
        let mut f = SVector::<f64, N>::repeat(f64::NAN);
        let zz: std::result::Result<&[f64; K], _> = z.as_slice().try_into();
        let fa: std::result::Result<&mut [f64; K], _> = f.as_mut_slice().try_into();
        if let (Ok(zz), Ok(fa)) = (zz, fa) {
            let _ = (self.value)(zz, &self.p, fa);
        }
        (f, None)
    }
}

/// Whether `setup` is `kernel`'s (the same unknowns, equations, rule and
/// derived angles).
fn same_setup<const N: usize, const K: usize>(setup: &Setup<N>, kernel: &Setup<K>) -> bool {
    setup.free[..] == kernel.free[..]
        && setup.eqs[..] == kernel.eqs[..]
        && setup.theta_from_gamma == kernel.theta_from_gamma
        && setup.turn_attitude == kernel.turn_attitude
        && setup.rule == kernel.rule
}

/// The level kernel of `k` at `p = (V, gamma, rho)`.
fn level_of(k: &GeneratedKernels, p: [f64; 3]) -> KernelEquations<3, 3, 9> {
    KernelEquations {
        value: k.level,
        jacobian: k.level_jacobian,
        p,
    }
}

/// The turn kernel of `k` at `p = (V, gamma, rho, psi')`.
fn turn_of(k: &GeneratedKernels, p: [f64; 4]) -> KernelEquations<6, 4, 36> {
    KernelEquations {
        value: k.turn,
        jacobian: k.turn_jacobian,
        p,
    }
}

/// The level kernel when it computes the equations of `setup` at `par`
/// for this aircraft: the setup of straight flight with every fixed
/// quantity zero (`psi` enters no equation).
pub(super) fn level_kernel<A, const N: usize>(
    k: &GeneratedKernels,
    ac: &RigidAircraft<&A>,
    setup: &Setup<N>,
    par: &Params<f64>,
) -> Option<KernelEquations<3, 3, 9>> {
    let b = &par.base;
    let fixed = [
        b.beta,
        b.phi,
        b.theta_rate,
        b.turn_rate,
        b.controls[2],
        b.controls[3],
    ];
    let fits = k.fits(&ac.mass, ac.g)
        && same_setup(setup, &level_setup())
        && fixed.iter().all(|v| *v == 0.0);
    fits.then(|| level_of(k, [par.speed, par.gamma, par.air.rho]))
}

/// The turn kernel when it computes the equations of `setup` at `par` for
/// this aircraft: the reduced coordinated turn at zero Euler pitch rate.
pub(super) fn turn_kernel<A, const N: usize>(
    k: &GeneratedKernels,
    ac: &RigidAircraft<&A>,
    setup: &Setup<N>,
    par: &Params<f64>,
) -> Option<KernelEquations<6, 4, 36>> {
    let fits = k.fits(&ac.mass, ac.g)
        && same_setup(setup, &reduced_turn_setup())
        && par.base.theta_rate == 0.0;
    let p = [par.speed, par.gamma, par.air.rho, par.base.turn_rate];
    fits.then(|| turn_of(k, p))
}

/// The unknowns of a trim solved on generated kernels alone
/// ([`solve_level`], [`solve_turn`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KernelSolution<const N: usize> {
    /// The unknowns, in the kernel's order ([`LEVEL_UNKNOWNS`],
    /// [`TURN_UNKNOWNS`]; rad, throttle 0..1).
    pub z: [f64; N],
    /// Newton iterations (chord steps counted).
    pub iterations: usize,
    /// Why Newton stopped (residual below the tolerance, or a vanishing
    /// step with the residual below the stall tolerance).
    pub converged_by: super::Convergence,
}

/// `Ok` when every parameter is finite and the airspeed and density are
/// positive; else [`crate::Error::OutOfRange`] naming the parameter.
fn check_parameters(names: &[&str], p: &[f64]) -> Result<()> {
    for (name, v) in names.iter().zip(p) {
        let positive = matches!(*name, "V" | "rho");
        if !v.is_finite() || (positive && *v <= 0.0) {
            return Err(crate::Error::OutOfRange {
                field: (*name).into(),
                value: *v,
                reason: if positive {
                    "must be positive and finite".into()
                } else {
                    "must be finite".into()
                },
            });
        }
    }
    Ok(())
}

/// `Ok` when every start value is finite; else [`crate::Error::OutOfRange`]
/// naming it.
fn check_start(names: &[&str], z: &[f64]) -> Result<()> {
    match names.iter().zip(z).find(|(_, v)| !v.is_finite()) {
        Some((name, v)) => Err(crate::Error::OutOfRange {
            field: format!("start {name}"),
            value: *v,
            reason: "must be finite".into(),
        }),
        None => Ok(()),
    }
}

/// Straight flight solved on the generated level kernel alone: Newton
/// (the trim's own: backtracking, chord steps, Levenberg-Marquardt
/// fallback, `opts`' tolerances and iteration limit) on `NAME_trim_level`
/// with its Jacobian, at `p = (V, gamma, rho)` (m/s, rad, kg/m^3) from
/// `start = (alpha, de, dT)`. The bare solve of an optimisation loop: the
/// unknowns only, with none of [`super::trim`]'s checks of the solution
/// (angles within 90 deg, control limits, the model's domain, the other
/// residual rows) and no report; use [`super::trim`] on the aircraft for
/// those. `opts.start` is not read.
///
/// [`crate::Error::OutOfRange`] for a non-finite parameter or start value,
/// or a non-positive airspeed or density; [`crate::Error::TrimNotConverged`]
/// (how close it got, the worst equation) when Newton fails.
pub fn solve_level(
    k: &GeneratedKernels,
    p: [f64; 3],
    start: [f64; 3],
    opts: &super::TrimOptions,
) -> Result<KernelSolution<3>> {
    check_parameters(&LEVEL_PARAMETERS, &p)?;
    check_start(&LEVEL_UNKNOWNS, &start)?;
    solve_on(&level_of(k, p), &level_setup(), start, opts)
}

/// The reduced coordinated turn solved on the generated turn kernel alone,
/// at `p = (V, gamma, rho, psi')` (m/s, rad, kg/m^3, rad/s) from `start =
/// (alpha, beta, dT, de, da, dr)`: as [`solve_level`] (the unknowns only,
/// no checks of the solution, no report). Bank and pitch follow from the
/// unknowns ([`super::coordinated_turn_attitude`]).
///
/// Errors as [`solve_level`].
pub fn solve_turn(
    k: &GeneratedKernels,
    p: [f64; 4],
    start: [f64; 6],
    opts: &super::TrimOptions,
) -> Result<KernelSolution<6>> {
    check_parameters(&TURN_PARAMETERS, &p)?;
    check_start(&TURN_UNKNOWNS, &start)?;
    solve_on(&turn_of(k, p), &reduced_turn_setup(), start, opts)
}

/// Newton on the kernel `e` of `setup` from `start`.
fn solve_on<const K: usize, const P: usize, const KK: usize>(
    e: &KernelEquations<K, P, KK>,
    setup: &Setup<K>,
    start: [f64; K],
    opts: &super::TrimOptions,
) -> Result<KernelSolution<K>> {
    let s = super::newton::newton_on(e, setup, SVector::from(start), opts)?;
    Ok(KernelSolution {
        z: s.z.into(),
        iterations: s.iterations,
        converged_by: s.by,
    })
}
