//! Exact eigenvalue sensitivities of the chapter's decoupled models with
//! respect to the aircraft's parameters: every stability and control
//! derivative, the mass, the inertias and the position of the centre of
//! gravity.
//!
//! `dA/dp = -M^-1 (dK/dp + dM/dp A)` with `dM/dp = d^2 F / dx' dp` and
//! `dK/dp = d^2 F / dx dp` from second-order (hyper-)dual numbers
//! (`HyperDualSVec64<9, 1>`: the first direction seeds the states, the second
//! the parameter) through the same residual (2.36) and derivative model
//! (2.87) as the linearization; then the eigenvalue derivative by the
//! left/right eigenvector formula `d lambda = w^H dA v / (w^H v)` (`A v =
//! lambda v`, `w^H A = lambda w^H`), and `d wn = Re(conj(lambda) d lambda) /
//! |lambda|`, `d zeta = -(d Re lambda) / |lambda| + Re(lambda) d|lambda| /
//! |lambda|^2`. No finite differences. Frozen with the parameter: the
//! reference state, speed, density and geometry; the reference coefficients
//! `Cf0`, `Cm0` follow the mass, inertia and CG position (they keep the
//! reference an equilibrium).
//!
//! # The centre-of-gravity shift
//!
//! A derivative aircraft's data are given at its centre of gravity. For the
//! CG parameters ([`Parameter::CgX`], [`Parameter::CgY`], [`Parameter::CgZ`])
//! that point becomes a fixed airframe point R, the *aerodynamic reference
//! point*, to which the derivative table stays referred, and the centre of
//! gravity G moves to `r_G = r_R + d` with `d = (dx, dy, dz)` (m) in the body
//! axes of the reference (x forward, y right, z down; `d = 0` is the aircraft
//! as given). Held fixed: the derivative table (about R, with R's velocity
//! and rates as arguments), the geometry, the mass and the inertia tensor
//! about G (a CG shift here is a parameter of its own, not a moved mass),
//! the reference state of G (`v0`, `omega0`, Euler angles: the state vector
//! stays that of G), the reference speed `Vref` and density (the frozen
//! dynamic pressure). The equations of motion stay (2.36) at G; the
//! aerodynamic model is evaluated at R and its actions brought to G
//! ([`cg_shifted_actions`]):
//!
//! * velocity of R: `v_R = v_G + omega x (r_R - r_G) = v_G - omega x d`, and
//!   in the body frame `v_R' = v_G' - omega' x d` (for the `udot`,
//!   `betadot`, `alphadot` columns), so a pitch rate changes the angle of
//!   attack at R (`W_R = W_G + q dx`) and the rate derivatives change: e.g.
//!   `Cm_q` about G is `Cm_q + 2 Cm_alpha dx/c + CZ_q dx/c + ...`;
//! * the arguments of (2.87) are the perturbations of R's motion from R's
//!   reference, `v_R0 = v0 - omega0 x d`;
//! * force unchanged, moment transferred `m_G = m_R + (r_R - r_G) x f_a =
//!   m_R - d x f_a` (gravity acts at G and has no moment about it);
//! * the reference re-balanced as [`DerivativeAircraft::reference_coefficients`]
//!   does: `Cf0` unchanged (the force balance does not involve the point)
//!   and `Cm0` about R such that the moment about G balances, `D Cm0_R =
//!   D Cm0_G + d x Cf0`.
//!
//! In pitch, `Cm(G) = Cm(R) + (dx CZ - dz CX) / c`, so `Cm_alpha(G) =
//! Cm_alpha + CZ_alpha dx / c - CX_alpha dz / c`: with `dx` positive
//! *forward* a forward CG (`dx > 0`, `CZ_alpha < 0`) makes `Cm_alpha` more
//! negative. The textbook form `Cm_alpha - CZ_alpha dh` (or `Cm_alpha +
//! CL_alpha (h - h_ref)`) measures `h = x/c` positive *aft*, `dh = -dx/c`.
//! For an aircraft symmetric about its x-z plane at a symmetric reference,
//! `dy` enters only the longitudinal-lateral coupling blocks, so the first
//! derivatives of the decoupled eigenvalues with respect to it are exactly
//! zero (the eigenvalues are even in `dy`).

use crate::aero::stability_derivatives::{
    arg, linear_actions, DerivativeAircraft, DerivativeTable, N_ARGUMENTS, N_COEFFICIENTS,
};
use crate::analysis::chapter::{
    project_lateral, project_lateral_matrices, project_longitudinal, project_longitudinal_matrices,
    ChapterScaling,
};
use crate::analysis::linearize::{
    constant, jacobians, linearize_aircraft, reference_xdot, ImplicitSystem, Linearization,
};
use crate::analysis::modes::{eigenvector, lateral_modes, longitudinal_modes, Mode};
use crate::error::Result;
use crate::model::aerodynamics::{Actions, AirData, Ambient};
use crate::model::equations::{residual_with, state, InputVector, StateVector, N_STATES};
use crate::model::rigid_body::{cross, inertia_tensor};
use crate::model::scalar::{lift, Scalar};
use nalgebra::{Complex, DMatrix, DVector, SMatrix, SVector, Vector3};
use num_dual::{Derivative, HyperDualSVec64};

/// A parameter of a derivative aircraft.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Parameter {
    /// The stability or control derivative at (coefficient, argument) of
    /// [`DerivativeTable`].
    Derivative(usize, usize),
    /// Mass `m` (kg).
    Mass,
    /// `Jx` (kg m^2).
    Jx,
    /// `Jy` (kg m^2).
    Jy,
    /// `Jz` (kg m^2).
    Jz,
    /// `Jxz` (kg m^2).
    Jxz,
    /// Shift `dx` (m) of the centre of gravity along body x (forward) from
    /// the point the derivatives are referred to (module docs: what is held
    /// fixed).
    CgX,
    /// Shift `dy` (m) of the centre of gravity along body y (right).
    CgY,
    /// Shift `dz` (m) of the centre of gravity along body z (down).
    CgZ,
}

/// The CG-shift parameters, in the order of [`Parameter::all`].
pub const CG_PARAMETERS: [Parameter; 3] = [Parameter::CgX, Parameter::CgY, Parameter::CgZ];

impl Parameter {
    /// Every parameter: the 78 derivatives, then `m, Jx, Jy, Jz, Jxz`, then
    /// the CG shifts `dx_cg, dy_cg, dz_cg`.
    pub fn all() -> Vec<Parameter> {
        let mut v: Vec<Parameter> = (0..N_COEFFICIENTS)
            .flat_map(|i| (0..N_ARGUMENTS).map(move |j| Parameter::Derivative(i, j)))
            .collect();
        v.extend([
            Parameter::Mass,
            Parameter::Jx,
            Parameter::Jy,
            Parameter::Jz,
            Parameter::Jxz,
        ]);
        v.extend(CG_PARAMETERS);
        v
    }

    /// The parameter's name, as in the aircraft file (`dx_cg`, `dy_cg`,
    /// `dz_cg` for the CG shifts, which are not in the file).
    pub fn name(&self) -> String {
        match self {
            Parameter::Derivative(i, j) => DerivativeTable::name_of(*i, *j),
            Parameter::Mass => "m".into(),
            Parameter::Jx => "Jx".into(),
            Parameter::Jy => "Jy".into(),
            Parameter::Jz => "Jz".into(),
            Parameter::Jxz => "Jxz".into(),
            Parameter::CgX => "dx_cg".into(),
            Parameter::CgY => "dy_cg".into(),
            Parameter::CgZ => "dz_cg".into(),
        }
    }

    /// The unit of the parameter: `1` for a derivative (nondimensional, per
    /// rad for angles and controls), `kg`, `kg m^2`, `m`.
    pub fn unit(&self) -> &'static str {
        match self {
            Parameter::Derivative(..) => "1",
            Parameter::Mass => "kg",
            Parameter::Jx | Parameter::Jy | Parameter::Jz | Parameter::Jxz => "kg m^2",
            Parameter::CgX | Parameter::CgY | Parameter::CgZ => "m",
        }
    }

    /// Its value in the aircraft (0 for the CG shifts: the aircraft as
    /// given).
    pub fn value(&self, ac: &DerivativeAircraft) -> f64 {
        match self {
            Parameter::Derivative(i, j) => ac.derivatives.values[(*i, *j)],
            Parameter::Mass => ac.mass.m,
            Parameter::Jx => ac.mass.jx,
            Parameter::Jy => ac.mass.jy,
            Parameter::Jz => ac.mass.jz,
            Parameter::Jxz => ac.mass.jxz,
            Parameter::CgX | Parameter::CgY | Parameter::CgZ => 0.0,
        }
    }

    /// The change of the parameter by which [`ModeSensitivities::largest`]
    /// ranks it: `|value|` (a 100 % change), and for a CG shift the
    /// reference length of its axis, the chord `c` for `dx`, `dz` and the
    /// span `b` for `dy` (a change of one in the textbook's nondimensional
    /// CG position `h = x / c`).
    pub fn ranking_scale(&self, ac: &DerivativeAircraft) -> f64 {
        match self {
            Parameter::CgX | Parameter::CgZ => ac.geometry.c,
            Parameter::CgY => ac.geometry.b,
            _ => self.value(ac).abs(),
        }
    }
}

/// The air data at the aerodynamic reference point R from those at the
/// centre of gravity G, with `d` (m, body axes) the position of G from R:
/// `v_R = v_G - omega x d`, `v_R' = v_G' - omega' x d` (`omega'`, rad/s^2,
/// is not part of [`AirData`] and is passed apart); angular velocity,
/// controls and the ambient air (density, altitude, speed of sound)
/// unchanged. Rigid-body kinematics, as in (2.9).
pub fn air_data_at_reference_point<D: Scalar>(
    air: &AirData<D>,
    omega_dot: &Vector3<D>,
    d: &Vector3<D>,
) -> AirData<D> {
    let wd = cross(&air.omega, d);
    let wdd = cross(omega_dot, d);
    AirData {
        v: Vector3::from_fn(|k, _| air.v[k] - wd[k]),
        omega: air.omega,
        v_dot: Vector3::from_fn(|k, _| air.v_dot[k] - wdd[k]),
        ..*air
    }
}

/// The actions about G of actions about R, with `d` (m, body axes) the
/// position of G from R: force unchanged, `m_G = m_R + (r_R - r_G) x f =
/// m_R - d x f` (N m).
pub fn actions_about_cg<D: Scalar>(at_r: &Actions<D>, d: &Vector3<D>) -> Actions<D> {
    let df = cross(d, &at_r.force);
    Actions {
        force: at_r.force,
        moment: Vector3::from_fn(|k, _| at_r.moment[k] - df[k]),
    }
}

/// An aerodynamic model referred to the point R seen from the centre of
/// gravity G at `d` (m, body axes) from R: the model receives the air data
/// at R ([`air_data_at_reference_point`]) and its actions are moved to G
/// ([`actions_about_cg`]). Generic over the scalar, the shift included.
pub fn cg_shifted_actions<D: Scalar, F: FnOnce(&AirData<D>) -> Actions<D>>(
    d: &Vector3<D>,
    omega_dot: &Vector3<D>,
    air: &AirData<D>,
    model_at_r: F,
) -> Actions<D> {
    actions_about_cg(
        &model_at_r(&air_data_at_reference_point(air, omega_dot, d)),
        d,
    )
}

/// Every parameter of a derivative aircraft as a scalar: the derivative
/// table, the mass properties and the CG shift.
#[derive(Debug, Clone, Copy)]
pub struct ParameterValues<D: Scalar> {
    /// The stability and control derivatives (rows [`crate::aero::stability_derivatives::coef`], columns [`arg`]).
    pub table: SMatrix<D, N_COEFFICIENTS, N_ARGUMENTS>,
    /// Mass `m` (kg).
    pub m: D,
    /// `(Jx, Jy, Jz, Jxz)` (kg m^2) about G.
    pub inertia: [D; 4],
    /// Position `d = (dx, dy, dz)` (m, body axes) of G from the point the
    /// derivatives are referred to.
    pub cg_shift: Vector3<D>,
}

impl<D: Scalar> ParameterValues<D> {
    /// The aircraft's own values (zero CG shift), lifted to `D`.
    pub fn of(ac: &DerivativeAircraft) -> Self {
        Self {
            table: ac.derivatives.values.map(lift::<D>),
            m: lift(ac.mass.m),
            inertia: [ac.mass.jx, ac.mass.jy, ac.mass.jz, ac.mass.jxz].map(lift::<D>),
            cg_shift: Vector3::zeros(),
        }
    }

    /// `delta` added to the parameter `which`.
    pub fn add(&mut self, which: Parameter, delta: D) {
        match which {
            Parameter::Derivative(i, j) => self.table[(i, j)] += delta,
            Parameter::Mass => self.m += delta,
            Parameter::Jx => self.inertia[0] += delta,
            Parameter::Jy => self.inertia[1] += delta,
            Parameter::Jz => self.inertia[2] += delta,
            Parameter::Jxz => self.inertia[3] += delta,
            Parameter::CgX => self.cg_shift[0] += delta,
            Parameter::CgY => self.cg_shift[1] += delta,
            Parameter::CgZ => self.cg_shift[2] += delta,
        }
    }
}

/// The residual (2.36) of a derivative aircraft, at G, with every parameter
/// a scalar: the derivative model (2.87) referred to the point R at
/// `-cg_shift` from G ([`cg_shifted_actions`], module docs), its arguments
/// the perturbations of R's motion from R's reference `v_R0 = v0 - omega0 x
/// d`, and the reference coefficients re-balanced for the mass, inertia and
/// CG position. With the aircraft's own values it is
/// [`crate::model::equations::residual`] of [`DerivativeAircraft::rigid_aircraft`].
pub fn residual_with_parameters<D: Scalar>(
    ac: &DerivativeAircraft,
    p: &ParameterValues<D>,
    xdot: &StateVector<D>,
    x: &StateVector<D>,
    u: &InputVector<D>,
) -> StateVector<D> {
    let shift = p.cg_shift;
    let j = inertia_tensor(p.inertia[0], p.inertia[1], p.inertia[2], p.inertia[3]);
    let (cf0, cm0_g) = ac.reference_coefficients_p(p.m, &j);
    let d = ac.geometry.d();
    // D Cm0_R = D Cm0_G + d x Cf0: the moment about R that balances at G
    let dxc = cross(&shift, &cf0);
    let cm0 = Vector3::from_fn(|k, _| cm0_g[k] + dxc[k] * (1.0 / d[k]));
    let aero = ac.aero();
    let inv_v = lift::<D>(1.0 / ac.reference.speed);
    // (omega0 x d) / Vref: `aero.arguments` subtracts v0 from the velocity
    // of R; R's reference is v0 - omega0 x d
    let w0d = cross(&ac.reference.omega0().map(lift::<D>), &shift);
    let omega_dot = Vector3::new(xdot[state::P], xdot[state::Q], xdot[state::R]);
    residual_with(
        p.m,
        &j,
        p.m * ac.reference.g,
        Ambient::density(lift(ac.reference.rho)),
        |air| {
            cg_shifted_actions(&shift, &omega_dot, air, |air_r| {
                let mut args = aero.arguments(air_r);
                for k in 0..3 {
                    args[arg::U + k] += w0d[k] * inv_v;
                }
                linear_actions::<D, D, f64>(&args, &p.table, &cf0, &cm0, aero.qbar_s, &d)
            })
        },
        xdot,
        x,
        u,
    )
}

/// The residual (2.36) of a derivative aircraft with its parameters as
/// scalars; `seed` is added to the parameter `which` (a dual number with a
/// zero real part and a unit derivative part, or zero).
pub fn parametric_residual<D: Scalar>(
    ac: &DerivativeAircraft,
    which: Parameter,
    seed: D,
    xdot: &StateVector<D>,
    x: &StateVector<D>,
    u: &InputVector<D>,
) -> StateVector<D> {
    let mut p = ParameterValues::of(ac);
    p.add(which, seed);
    residual_with_parameters(ac, &p, xdot, x, u)
}

/// A derivative aircraft with its centre of gravity moved by `shift = (dx,
/// dy, dz)` (m, body axes) from the point its derivatives are referred to
/// (module docs: what is held fixed), as an [`ImplicitSystem`] with the
/// states of G.
#[derive(Debug, Clone, Copy)]
pub struct CgShifted<'a> {
    /// The aircraft as given (derivatives about R).
    pub aircraft: &'a DerivativeAircraft,
    /// Position of G from R (m, body axes).
    pub shift: Vector3<f64>,
}

impl ImplicitSystem<N_STATES, 4> for CgShifted<'_> {
    fn residual<D: Scalar>(
        &self,
        xdot: &StateVector<D>,
        x: &StateVector<D>,
        u: &InputVector<D>,
    ) -> StateVector<D> {
        let mut p = ParameterValues::of(self.aircraft);
        p.cg_shift = self.shift.map(lift::<D>);
        residual_with_parameters(self.aircraft, &p, xdot, x, u)
    }
}

/// The full 9-state linearization of [`CgShifted`] at the aircraft's
/// reference (the state of G, controls zero).
pub fn linearize_cg_shifted(
    ac: &DerivativeAircraft,
    shift: &Vector3<f64>,
) -> Result<Linearization<N_STATES, 4>> {
    let x0 = ac.reference.x0();
    let xd0 = reference_xdot(&x0)?;
    let sys = CgShifted {
        aircraft: ac,
        shift: *shift,
    };
    let (m, k, u) = jacobians(&sys, &xd0, &x0, &SVector::zeros());
    Linearization::from_mku(
        crate::model::equations::state::NAMES,
        crate::model::equations::input::NAMES,
        m,
        k,
        u,
    )
}

type H = HyperDualSVec64<N_STATES, 1>;

fn seed_states(v: &SVector<f64, N_STATES>) -> SVector<H, N_STATES> {
    SVector::from_fn(|i, _| {
        let mut e = SVector::<f64, N_STATES>::zeros();
        e[i] = 1.0;
        H::new(
            v[i],
            Derivative::some(e),
            Derivative::none(),
            Derivative::none(),
        )
    })
}

/// `(dM/dp, dK/dp)` of the full 9-state model at the aircraft's reference, by
/// hyper-dual numbers.
pub fn mass_stiffness_derivatives(
    ac: &DerivativeAircraft,
    which: Parameter,
) -> Result<(
    SMatrix<f64, N_STATES, N_STATES>,
    SMatrix<f64, N_STATES, N_STATES>,
)> {
    let x0 = ac.reference.x0();
    let xd0 = reference_xdot(&x0)?;
    let u0: InputVector<H> = constant(&SVector::<f64, 4>::zeros());
    let p = H::new(
        0.0,
        Derivative::none(),
        Derivative::some(nalgebra::SMatrix::<f64, 1, 1>::new(1.0)),
        Derivative::none(),
    );
    let second = |f: &StateVector<H>| {
        let mut out = SMatrix::<f64, N_STATES, N_STATES>::zeros();
        for i in 0..N_STATES {
            if let Derivative(Some(d)) = &f[i].eps1eps2 {
                for j in 0..N_STATES {
                    out[(i, j)] = d[(j, 0)];
                }
            }
        }
        out
    };
    let fm = parametric_residual(ac, which, p, &seed_states(&xd0), &constant(&x0), &u0);
    let fk = parametric_residual(ac, which, p, &constant(&xd0), &seed_states(&x0), &u0);
    Ok((second(&fm), second(&fk)))
}

/// The sensitivity of one mode's eigenvalue to one parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensitivity {
    /// Parameter name.
    pub parameter: String,
    /// Parameter value (0 for a CG shift).
    pub value: f64,
    /// Unit of the parameter ([`Parameter::unit`]); the derivatives below
    /// are per this unit (per metre for a CG shift).
    pub unit: &'static str,
    /// The change of the parameter used for ranking
    /// ([`Parameter::ranking_scale`]), in its unit.
    pub scale: f64,
    /// `d lambda / dp` `(re, im)` (1/s per unit of the parameter).
    pub d_eigenvalue: (f64, f64),
    /// `d wn / dp`.
    pub d_wn: f64,
    /// `d zeta / dp`.
    pub d_zeta: f64,
}

/// All sensitivities of the modes of one decoupled form.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeSensitivities {
    /// The mode.
    pub mode: Mode,
    /// Its sensitivities to every parameter, in [`Parameter::all`] order.
    pub sensitivities: Vec<Sensitivity>,
}

impl ModeSensitivities {
    /// The `n` parameters with the largest effect `|scale d lambda / dp|`:
    /// the change of the eigenvalue per 100 % change of the parameter, or
    /// for a CG shift per shift of one chord (`dx`, `dz`) or one span (`dy`)
    /// ([`Parameter::ranking_scale`]); parameters with a zero scale (a
    /// derivative at zero) are ranked by `|d lambda / dp|` after them.
    pub fn largest(&self, n: usize) -> Vec<&Sensitivity> {
        let mut v: Vec<&Sensitivity> = self.sensitivities.iter().collect();
        let key = |s: &Sensitivity| {
            let d = s.d_eigenvalue.0.hypot(s.d_eigenvalue.1);
            if s.scale != 0.0 {
                (1, d * s.scale)
            } else {
                (0, d)
            }
        };
        v.sort_by(|a, b| {
            let (ka, kb) = (key(a), key(b));
            kb.0.cmp(&ka.0).then(kb.1.total_cmp(&ka.1))
        });
        v.truncate(n);
        v
    }
}

fn eig_sens<const N: usize>(
    a: &SMatrix<f64, N, N>,
    minv: &SMatrix<f64, N, N>,
    dm: &SMatrix<f64, N, N>,
    dk: &SMatrix<f64, N, N>,
    lambda: (f64, f64),
) -> (f64, f64) {
    let da = -(minv * (dk + dm * a));
    let v = eigenvector(a, lambda);
    let w = eigenvector(&a.transpose(), (lambda.0, -lambda.1));
    let vv = DVector::from_iterator(N, v);
    let ww = DVector::from_iterator(N, w);
    let dac = DMatrix::from_fn(N, N, |i, j| Complex::new(da[(i, j)], 0.0));
    let num = ww.adjoint() * dac * &vv;
    let den = ww.adjoint() * &vv;
    let d = num[(0, 0)] / den[(0, 0)];
    (d.re, d.im)
}

fn wn_zeta_derivs(l: (f64, f64), dl: (f64, f64)) -> (f64, f64) {
    let mag = l.0.hypot(l.1);
    if mag == 0.0 {
        return (0.0, 0.0);
    }
    let dmag = (l.0 * dl.0 + l.1 * dl.1) / mag;
    let dzeta = -dl.0 / mag + l.0 * dmag / (mag * mag);
    (dmag, dzeta)
}

/// One parameter's `dM/dp`, `dK/dp` projected on a decoupled form.
struct ParameterDerivatives<const N: usize> {
    parameter: Parameter,
    value: f64,
    scale: f64,
    dm: SMatrix<f64, N, N>,
    dk: SMatrix<f64, N, N>,
}

fn form_sens<const N: usize>(
    lin: &Linearization<N, 2>,
    modes: Vec<Mode>,
    derivs: &[ParameterDerivatives<N>],
) -> Result<Vec<ModeSensitivities>> {
    let minv = crate::analysis::linearize::invert_checked(&lin.m, "M")?;
    Ok(modes
        .into_iter()
        .map(|mode| {
            let sensitivities = derivs
                .iter()
                .map(|pd| {
                    let dl = eig_sens(&lin.a, &minv, &pd.dm, &pd.dk, mode.eigenvalue);
                    let (d_wn, d_zeta) = wn_zeta_derivs(mode.eigenvalue, dl);
                    Sensitivity {
                        parameter: pd.parameter.name(),
                        value: pd.value,
                        unit: pd.parameter.unit(),
                        scale: pd.scale,
                        d_eigenvalue: dl,
                        d_wn,
                        d_zeta,
                    }
                })
                .collect();
            ModeSensitivities {
                mode,
                sensitivities,
            }
        })
        .collect())
}

/// Sensitivities of every longitudinal and lateral mode (chapter form) of a
/// derivative aircraft at a decoupled reference to every parameter of
/// [`Parameter::all`]. For the CG shifts the chapter scaling stays that of
/// the aircraft as given (the reference state, speed and geometry are held
/// fixed), and the first-order eigenvalue change is that of the diagonal
/// blocks: a shift that couples the two motions (`dy`) does not move the
/// decoupled eigenvalues to first order.
pub fn mode_sensitivities(
    ac: &DerivativeAircraft,
) -> Result<(Vec<ModeSensitivities>, Vec<ModeSensitivities>)> {
    let sys = ac.rigid_aircraft();
    let lin = linearize_aircraft(&sys, &ac.reference.x0(), &SVector::zeros())?;
    let sc = ChapterScaling::of(ac);
    let lon = project_longitudinal(&lin, &sc)?;
    let lat = project_lateral(&lin, &sc)?;
    let mut dlon = Vec::new();
    let mut dlat = Vec::new();
    for p in Parameter::all() {
        let (dm, dk) = mass_stiffness_derivatives(ac, p)?;
        let fake = Linearization {
            states: lin.states,
            inputs: lin.inputs,
            m: dm,
            k: dk,
            u: SMatrix::zeros(),
            a: SMatrix::zeros(),
            b: SMatrix::zeros(),
        };
        let (m4, k4, _) = project_longitudinal_matrices(&fake, &sc);
        let (m5, k5, _) = project_lateral_matrices(&fake, &sc);
        let (value, scale) = (p.value(ac), p.ranking_scale(ac));
        dlon.push(ParameterDerivatives {
            parameter: p,
            value,
            scale,
            dm: m4,
            dk: k4,
        });
        dlat.push(ParameterDerivatives {
            parameter: p,
            value,
            scale,
            dm: m5,
            dk: k5,
        });
    }
    Ok((
        form_sens(&lon, longitudinal_modes(&lon), &dlon)?,
        form_sens(&lat, lateral_modes(&lat), &dlat)?,
    ))
}
