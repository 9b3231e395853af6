//! Generated trim equations ([`GeneratedKernels`]): the two setups they are
//! traced from (straight flight in `(alpha, de, dT)`, the reduced
//! coordinated turn in `(alpha, beta, dT, de, da, dr)`), the generic
//! equations of each in the kernels' argument order for tracing
//! ([`level_equations`], [`turn_equations`]), and the evaluators through
//! which Newton runs on dual numbers or on the kernels.

use super::condition::{Constraint, TrimPoint, TrimVariable};
use super::equations::{equations, equations_and_rows, Evaluated, Params, RowScale, Rule, Setup};
use crate::aero::buildup::GeneratedKernels;
use crate::analysis::linearize::values;
use crate::error::Result;
use crate::model::aerodynamics::{AeroModel, Ambient};
use crate::model::equations::{row, RigidAircraft};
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

/// The setup of straight flight ([`super::Maneuver::Straight`], as
/// [`super::equations::build`] makes it).
fn level_setup() -> Setup<3> {
    use TrimVariable as T;
    Setup {
        free: [T::Alpha, T::De, T::DT],
        eqs: [
            Constraint::Dynamics(row::X),
            Constraint::Dynamics(row::Z),
            Constraint::Dynamics(row::M),
        ],
        theta_from_gamma: true,
        turn_attitude: false,
        rule: Rule::None,
    }
}

/// The setup of the reduced coordinated turn (as
/// [`super::turn::reduced_turn`] makes it).
fn turn_setup() -> Setup<6> {
    use TrimVariable as T;
    Setup {
        free: [T::Alpha, T::Beta, T::DT, T::De, T::Da, T::Dr],
        eqs: Constraint::DYNAMICS,
        theta_from_gamma: false,
        turn_attitude: true,
        rule: Rule::None,
    }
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

fn rigid<'a, A: AeroModel>(mass: &MassProperties, g: f64, aero: &'a A) -> RigidAircraft<&'a A> {
    RigidAircraft {
        mass: *mass,
        g,
        rho: f64::NAN,
        altitude: None,
        speed_of_sound: None,
        aero,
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
    let sc = RowScale::of(mass)?;
    let par = params(p[0], p[1], p[2], D::zero());
    let f = equations(
        &rigid(mass, g, aero),
        &sc,
        &level_setup(),
        &par,
        &SVector::from(*z),
    );
    Ok(f.into())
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
    let sc = RowScale::of(mass)?;
    let par = params(p[0], p[1], p[2], p[3]);
    let f = equations(
        &rigid(mass, g, aero),
        &sc,
        &turn_setup(),
        &par,
        &SVector::from(*z),
    );
    Ok(f.into())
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

/// Whether the kernels were generated for this aircraft's numbers.
fn kernels_fit<A>(k: &GeneratedKernels, ac: &RigidAircraft<&A>) -> bool {
    k.mass == ac.mass && k.g == ac.g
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
    let fits = N == 3
        && kernels_fit(k, ac)
        && setup.free[..] == level_setup().free[..]
        && setup.eqs[..] == level_setup().eqs[..]
        && setup.theta_from_gamma
        && !setup.turn_attitude
        && setup.rule == Rule::None
        && [
            b.beta,
            b.phi,
            b.theta_rate,
            b.turn_rate,
            b.controls[2],
            b.controls[3],
        ]
        .iter()
        .all(|v| *v == 0.0);
    fits.then_some(KernelEquations {
        value: k.level,
        jacobian: k.level_jacobian,
        p: [par.speed, par.gamma, par.air.rho],
    })
}

/// The turn kernel when it computes the equations of `setup` at `par` for
/// this aircraft: the reduced coordinated turn at zero Euler pitch rate.
pub(super) fn turn_kernel<A, const N: usize>(
    k: &GeneratedKernels,
    ac: &RigidAircraft<&A>,
    setup: &Setup<N>,
    par: &Params<f64>,
) -> Option<KernelEquations<6, 4, 36>> {
    let fits = N == 6
        && kernels_fit(k, ac)
        && setup.free[..] == turn_setup().free[..]
        && setup.eqs[..] == turn_setup().eqs[..]
        && !setup.theta_from_gamma
        && setup.turn_attitude
        && setup.rule == Rule::None
        && par.base.theta_rate == 0.0;
    fits.then_some(KernelEquations {
        value: k.turn,
        jacobian: k.turn_jacobian,
        p: [par.speed, par.gamma, par.air.rho, par.base.turn_rate],
    })
}
