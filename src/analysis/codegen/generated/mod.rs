//! Generated models checked into the crate, and the type through which the
//! crate runs on one ([`GeneratedModel`]).
//!
//! [`trainer`] is `flightlin codegen aircraft/trainer.toml --lang rust
//! --name trainer --layout column-major --split --out
//! src/analysis/codegen/generated/trainer` (nalgebra's storage order, so
//! that the matrices are built by a plain copy; one file per function),
//! the benchmark's aircraft; a test regenerates it and
//! compares the bytes (a build script cannot run the crate's own tracer).
//! A model of your own: generate its module with
//! [`crate::analysis::codegen::emit`] (after
//! [`crate::analysis::codegen::trace_aircraft`]) or the command, include it
//! in your crate, and fill a [`GeneratedFunctions`] with its functions as
//! [`trainer_functions`] does; [`GeneratedModel`] and [`GeneratedAero`] then
//! run the crate on it.

#[rustfmt::skip]
pub mod trainer;

use crate::aero::buildup::{GeneratedKernels, ModelChecks, TracedBound};
use crate::analysis::linearize::{
    diagnose_mass_matrix, reference_xdot, ImplicitSystem, Linearization,
};
use crate::error::{Error, Result};
use crate::model::aerodynamics::{Actions, AeroModel, AirData};
use crate::model::equations::{input, state, N_STATES};
use crate::model::scalar::{lift, Scalar};
use crate::model::symbolic::Sym;
use nalgebra::{SMatrix, SVector, Vector3};

/// `NAME::residual`: `F(x', x, u; rho)` into the last argument; 0 or 1 (not
/// finite).
pub type ResidualFn = fn(&[f64; 9], &[f64; 9], &[f64; 4], f64, &mut [f64; 9]) -> i32;
/// `NAME::jacobians`: `M`, `K`, `U` (column-major, as the checked-in
/// modules are generated) at `(x', x, u; rho)`.
pub type JacobiansFn =
    fn(&[f64; 9], &[f64; 9], &[f64; 4], f64, &mut [f64; 81], &mut [f64; 81], &mut [f64; 36]) -> i32;
pub use crate::aero::buildup::StateSpaceFn;
/// `NAME::domain`: 0 inside the model's domain, else the code of the bound
/// violated (listed in the module's header).
pub type DomainFn = fn(&[f64; 9], &[f64; 4], f64) -> i32;

/// `NAME::actions`: the aerodynamic and propulsive force and moment `(X,
/// Y, Z, L, M, N)` alone (N, N m, body axes at G, (2.35)).
pub type ActionsFn = fn(&[f64; 9], &[f64; 9], &[f64; 4], f64, &mut [f64; 6]) -> i32;
/// `NAME::actions_jacobian`: the actions and their Jacobian (6 x 14,
/// column-major, columns `U, V, W, p, q, r, U', V', W', dT, de, da, dr, rho`).
pub type ActionsJacobianFn =
    fn(&[f64; 9], &[f64; 9], &[f64; 4], f64, &mut [f64; 6], &mut [f64; 84]) -> i32;

/// The functions of a generated Rust module.
#[derive(Debug, Clone, Copy)]
pub struct GeneratedFunctions {
    /// `actions`.
    pub actions: ActionsFn,
    /// `actions_jacobian`.
    pub actions_jacobian: ActionsJacobianFn,
    /// `residual`.
    pub residual: ResidualFn,
    /// `jacobians`.
    pub jacobians: JacobiansFn,
    /// `state_space`.
    pub state_space: StateSpaceFn,
    /// `domain`.
    pub domain: DomainFn,
}

/// A generated model at air density `rho` (kg/m^3): the 9-state rigid
/// aircraft (2.36a-i) as an [`ImplicitSystem`] evaluated by generated
/// straight-line code instead of the generic model.
#[derive(Debug, Clone, Copy)]
pub struct GeneratedModel {
    /// The generated functions.
    pub functions: GeneratedFunctions,
    /// Air density (kg/m^3).
    pub rho: f64,
}

/// The checked-in generated `trainer` ([`trainer`]).
pub fn trainer_functions() -> GeneratedFunctions {
    GeneratedFunctions {
        actions: trainer::actions,
        actions_jacobian: trainer::actions_jacobian,
        residual: trainer::residual,
        jacobians: trainer::jacobians,
        state_space: trainer::state_space,
        domain: trainer::domain,
    }
}

/// The trim kernels and state space of the checked-in `trainer` ([`trainer`]), with the
/// mass properties and gravity it was generated with.
pub fn trainer_kernels() -> GeneratedKernels {
    let [m, jx, jy, jz, jxz] = trainer::MASS;
    GeneratedKernels {
        mass: crate::model::rigid_body::MassProperties { m, jx, jy, jz, jxz },
        g: trainer::G,
        level: trainer::trim_level,
        level_jacobian: trainer::trim_level_jacobian,
        turn: trainer::trim_turn,
        turn_jacobian: trainer::trim_turn_jacobian,
        state_space: trainer::state_space,
    }
}

/// The generated `trainer` at density `rho` (kg/m^3).
pub fn trainer_model(rho: f64) -> GeneratedModel {
    GeneratedModel {
        functions: trainer_functions(),
        rho,
    }
}

/// The storage of an `R x C` matrix (column-major) as the array of `RC =
/// R C` entries a generated function fills.
fn storage<const R: usize, const C: usize, const RC: usize>(
    m: &mut SMatrix<f64, R, C>,
) -> Option<&mut [f64; RC]> {
    m.as_mut_slice().try_into().ok()
}

fn arr<const N: usize, D: Scalar>(v: &SVector<D, N>) -> [f64; N] {
    std::array::from_fn(|i| v[i].re())
}

/// A linearization of the 9-state aircraft with every matrix zero, for
/// [`state_space_into`] to fill.
pub fn zero_linearization() -> Linearization<N_STATES, 4> {
    Linearization {
        states: state::NAMES,
        inputs: input::NAMES,
        m: SMatrix::zeros(),
        k: SMatrix::zeros(),
        u: SMatrix::zeros(),
        a: SMatrix::zeros(),
        b: SMatrix::zeros(),
    }
}

/// The linearization at `(x0, u0)` by a generated `state_space` at density
/// `rho` (kg/m^3), with the reference derivative of [`reference_xdot`],
/// into `lin`: `M`, `K`, `U`, `A`, `B` (2.42), (2.103); `Ok(true)` when an
/// entry is not finite (then the caller explains or falls back). The
/// generated code writes straight into the result's matrices
/// (column-major, nalgebra's storage): no copy of the 2.5 kB (returning a
/// filled result by value cost W1 200 ns).
///
/// [`Error::EulerSingularity`] at `cos(theta0) = 0`.
#[inline(always)]
pub fn state_space_into(
    f: StateSpaceFn,
    rho: f64,
    x0: &SVector<f64, N_STATES>,
    u0: &SVector<f64, 4>,
    lin: &mut Linearization<N_STATES, 4>,
) -> Result<bool> {
    let xd0 = reference_xdot(x0)?;
    let (xd, x, u) = (arr(&xd0), arr(x0), arr(u0));
    let bad = match (
        storage(&mut lin.m),
        storage(&mut lin.k),
        storage(&mut lin.u),
        storage(&mut lin.a),
        storage(&mut lin.b),
    ) {
        (Some(m), Some(k), Some(uu), Some(a), Some(b)) => f(&xd, &x, &u, rho, m, k, uu, a, b),
        _ => 1,
    };
    Ok(bad != 0)
}

impl GeneratedModel {
    /// `F` at `(x', x, u)` (f64), and whether every row is finite.
    pub fn residual_f64(&self, xdot: &[f64; 9], x: &[f64; 9], u: &[f64; 4]) -> ([f64; 9], bool) {
        let mut f = [0.0; 9];
        let bad = (self.functions.residual)(xdot, x, u, self.rho, &mut f);
        (f, bad == 0)
    }

    /// `M`, `K`, `U` at `(x', x, u)` as matrices, and whether every entry
    /// is finite.
    #[allow(clippy::type_complexity)]
    pub fn jacobians_f64(
        &self,
        xdot: &[f64; 9],
        x: &[f64; 9],
        u: &[f64; 4],
    ) -> (
        SMatrix<f64, 9, 9>,
        SMatrix<f64, 9, 9>,
        SMatrix<f64, 9, 4>,
        bool,
    ) {
        let (mut m, mut k, mut uu) = ([0.0; 81], [0.0; 81], [0.0; 36]);
        let bad = (self.functions.jacobians)(xdot, x, u, self.rho, &mut m, &mut k, &mut uu);
        (
            SMatrix::from_column_slice(&m),
            SMatrix::from_column_slice(&k),
            SMatrix::from_column_slice(&uu),
            bad == 0,
        )
    }

    /// The linearization at `(x0, u0)` with the reference derivative of
    /// [`reference_xdot`] (as [`crate::analysis::linearize::linearize_aircraft`]):
    /// `M`, `K`, `U`, `A`, `B` (2.42), (2.103) in one generated call.
    ///
    /// [`Error::EulerSingularity`] at `cos(theta0) = 0`, [`Error::OutOfRange`]
    /// outside the model's domain (naming its code), [`Error::SingularMass`]
    /// when `M` is singular.
    pub fn linearize(
        &self,
        x0: &SVector<f64, N_STATES>,
        u0: &SVector<f64, 4>,
    ) -> Result<Linearization<N_STATES, 4>> {
        let mut lin = zero_linearization();
        if state_space_into(self.functions.state_space, self.rho, x0, u0, &mut lin)? {
            return Err(self.explain(&arr(x0), &arr(u0), &lin));
        }
        Ok(lin)
    }

    #[cold]
    fn explain(&self, x: &[f64; 9], u: &[f64; 4], lin: &Linearization<9, 4>) -> Error {
        let code = (self.functions.domain)(x, u, self.rho);
        if code != 0 {
            return Error::OutOfRange {
                field: "state".into(),
                value: code as f64,
                reason: format!(
                    "outside the generated model's domain (code {code}, listed in its module's header)"
                ),
            };
        }
        let finite = |s: &[f64]| s.iter().all(|v| v.is_finite());
        if finite(lin.m.as_slice()) && finite(lin.k.as_slice()) && finite(lin.u.as_slice()) {
            let condition = diagnose_mass_matrix(&lin.m)
                .unwrap_or_else(|| "M is singular (A, B not finite)".into());
            return Error::SingularMass {
                condition,
                cond: f64::INFINITY,
            };
        }
        Error::OutOfRange {
            field: "M, K, U".into(),
            value: f64::NAN,
            reason: "the generated model gave a non-finite entry".into(),
        }
    }
}

/// The generated model as an implicit system: the value from the generated
/// residual, and for a dual-number argument the first-order expansion `F0 +
/// M dx' + K dx - U du` with the generated Jacobians (exact first
/// derivatives; a second-order scalar gets zero second derivatives, so
/// only first-order duals, as the trim, linearization and sweep use, are
/// meaningful).
impl ImplicitSystem<N_STATES, 4> for GeneratedModel {
    fn residual<D: Scalar>(
        &self,
        xdot: &SVector<D, N_STATES>,
        x: &SVector<D, N_STATES>,
        u: &SVector<D, 4>,
    ) -> SVector<D, N_STATES> {
        let (xd0, x0, u0) = (arr(xdot), arr(x), arr(u));
        let (f0, _) = self.residual_f64(&xd0, &x0, &u0);
        if std::any::TypeId::of::<D>() == std::any::TypeId::of::<f64>() {
            return SVector::from_fn(|i, _| lift(f0[i]));
        }
        let (m, k, uu, _) = self.jacobians_f64(&xd0, &x0, &u0);
        let dxd: [D; 9] = std::array::from_fn(|j| xdot[j] - lift::<D>(xd0[j]));
        let dx: [D; 9] = std::array::from_fn(|j| x[j] - lift::<D>(x0[j]));
        let du: [D; 4] = std::array::from_fn(|j| u[j] - lift::<D>(u0[j]));
        SVector::from_fn(|i, _| {
            let mut s: D = lift(f0[i]);
            for j in 0..9 {
                s += dxd[j] * m[(i, j)] + dx[j] * k[(i, j)];
            }
            for j in 0..4 {
                s -= du[j] * uu[(i, j)];
            }
            s
        })
    }

    fn jacobians(
        &self,
        xdot0: &SVector<f64, N_STATES>,
        x0: &SVector<f64, N_STATES>,
        u0: &SVector<f64, 4>,
    ) -> (
        SMatrix<f64, N_STATES, N_STATES>,
        SMatrix<f64, N_STATES, N_STATES>,
        SMatrix<f64, N_STATES, 4>,
    ) {
        let (m, k, u, _) = self.jacobians_f64(&arr(xdot0), &arr(x0), &arr(u0));
        (m, k, u)
    }
}

/// A generated aerodynamic model: the actions of a generated module as an
/// [`AeroModel`], so that every analysis of the crate (trim, linearization,
/// sweep, modes) runs on generated code with the rigid-body equations
/// (2.36) around it. The value comes from `actions`; for a dual-number
/// argument, the first-order expansion `A0 + J (a - a0)` over the air data
/// `a = (v, omega, v', u, rho)` with the generated Jacobian `J` (exact first
/// derivatives; a second-order scalar gets zero second derivatives, so
/// only the first-order duals of trim, linearization and sweep are
/// meaningful). The checks of the model's domain are those of `checks`
/// (the model it was generated from). With `kernels` the level and turn
/// trims run on the generated trim kernels and the sweep on the generated
/// state space (for an aircraft of the mass properties and gravity they
/// were generated with).
#[derive(Debug, Clone)]
pub struct GeneratedAero<C> {
    /// The generated functions.
    pub functions: GeneratedFunctions,
    /// The domain checks and one-sided notes ([`ModelChecks`]).
    pub checks: C,
    /// The generated kernels (trim equations, state space), if any
    /// ([`ModelChecks::generated_kernels`]).
    pub kernels: Option<GeneratedKernels>,
}

impl<C> AeroModel for GeneratedAero<C> {
    #[inline]
    fn actions<D: Scalar>(&self, air: &AirData<D>) -> Actions<D> {
        let mut x = [0.0; 9];
        let mut xd = [0.0; 9];
        for i in 0..3 {
            x[i] = air.v[i].re();
            x[3 + i] = air.omega[i].re();
            xd[i] = air.v_dot[i].re();
        }
        let u: [f64; 4] = std::array::from_fn(|i| air.controls[i].re());
        let rho = air.rho.re();
        let mut a0 = [0.0; 6];
        if std::any::TypeId::of::<D>() == std::any::TypeId::of::<f64>() {
            (self.functions.actions)(&xd, &x, &u, rho, &mut a0);
            return Actions {
                force: Vector3::new(lift(a0[0]), lift(a0[1]), lift(a0[2])),
                moment: Vector3::new(lift(a0[3]), lift(a0[4]), lift(a0[5])),
            };
        }
        let mut j = [0.0; 84];
        (self.functions.actions_jacobian)(&xd, &x, &u, rho, &mut a0, &mut j);
        let args: [D; 14] = [
            air.v[0],
            air.v[1],
            air.v[2],
            air.omega[0],
            air.omega[1],
            air.omega[2],
            air.v_dot[0],
            air.v_dot[1],
            air.v_dot[2],
            air.controls[0],
            air.controls[1],
            air.controls[2],
            air.controls[3],
            air.rho,
        ];
        let d: [D; 14] = std::array::from_fn(|k| args[k] - lift::<D>(args[k].re()));
        let out: [D; 6] = std::array::from_fn(|i| {
            let mut s: D = lift(a0[i]);
            for k in 0..14 {
                let c = j[k * 6 + i];
                if c != 0.0 {
                    s += d[k] * c;
                }
            }
            s
        });
        Actions {
            force: Vector3::new(out[0], out[1], out[2]),
            moment: Vector3::new(out[3], out[4], out[5]),
        }
    }
}

impl<C: ModelChecks> ModelChecks for GeneratedAero<C> {
    fn check_domain(&self, air: &AirData<f64>) -> Result<()> {
        self.checks.check_domain(air)
    }
    fn one_sided(&self, air: &AirData<f64>) -> Vec<String> {
        self.checks.one_sided(air)
    }
    fn check_airspeed(&self, airspeed: f64) -> Result<()> {
        self.checks.check_airspeed(airspeed)
    }
    fn traced_domain(&self, air: &AirData<Sym>) -> Vec<TracedBound> {
        self.checks.traced_domain(air)
    }
    fn generated_kernels(&self) -> Option<&GeneratedKernels> {
        self.kernels.as_ref()
    }
}

/// The trainer (`aircraft/trainer.toml`, loaded as `ac`) with its
/// aerodynamic model replaced by the checked-in generated one
/// ([`trainer`]); mass, geometry, limits and checks are `ac`'s. Level and
/// turn trims run on the generated trim kernels while `ac`'s mass
/// properties and gravity are the trainer's ([`trainer_kernels`]).
pub fn trainer_aircraft(
    ac: &crate::aero::buildup::NonlinearAircraft<crate::aero::buildup::BuildUp>,
) -> crate::aero::buildup::NonlinearAircraft<GeneratedAero<crate::aero::buildup::BuildUp>> {
    crate::aero::buildup::NonlinearAircraft {
        name: format!("{} (generated)", ac.name),
        mass: ac.mass,
        geometry: ac.geometry,
        aero: GeneratedAero {
            functions: trainer_functions(),
            checks: ac.aero.clone(),
            kernels: Some(trainer_kernels()),
        },
        limits: ac.limits,
        g: ac.g,
    }
}
