//! The chapter's stability- and control-derivative model of the aerodynamic
//! and propulsive actions, (2.65)-(2.89), and the reference condition it is
//! written about.
//!
//! `f_a = 1/2 rho Vref^2 S Cf` (2.67), `m_a = 1/2 rho Vref^2 S D Cm` (2.70)
//! with `D = diag(b, c, b)` (2.69), the dynamic pressure frozen at the
//! reference speed `Vref = |v0|`, and the coefficients affine in the
//! nondimensional perturbations (2.87):
//!
//! * `(u, beta, alpha) = (U - U0, V - V0, W - W0) / Vref` (2.80);
//! * `(p, q, r)` made nondimensional by `D / (2 Vref)`: `(p - p0) b / (2
//!   Vref)`, `(q - q0) c / (2 Vref)`, `(r - r0) b / (2 Vref)` (2.82);
//! * `(udot, betadot, alphadot) = E v' / (2 Vref^2)` with `E = diag(c, b, c)`
//!   (2.85)-(2.86);
//! * the controls `(dT, de, da, dr)` as perturbations from the reference.
//!
//! Because the dynamic pressure is frozen, `CX_u`, `CZ_u`, `Cm_u` include
//! the terms from the change of dynamic pressure with speed (the `2 C_X0`
//! terms some textbooks write apart), and `_alpha`, `_beta` are derivatives
//! with respect to `dW/Vref`, `dV/Vref`, which equal the perturbations of the
//! aerodynamic angles only in stability axes (`W0 = 0`).
//!
//! The reference coefficients `Cf0`, `Cm0` are computed so that the
//! reference is an equilibrium (2.37), never typed by the user.

use crate::error::{Error, Result};
use crate::model::aerodynamics::{Actions, AeroModel, AirData};
use crate::model::equations::{RigidAircraft, StateVector};
use crate::model::gravity::gravity_body_p;
use crate::model::kinematics::check_theta;
use crate::model::rigid_body::{cross, MassProperties};
use crate::model::scalar::{lift, Scalar};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// Number of coefficients `(CX, CY, CZ, Cl, Cm, Cn)`.
pub const N_COEFFICIENTS: usize = 6;
/// Number of arguments of the derivative table (2.87).
pub const N_ARGUMENTS: usize = 13;

/// Names of the coefficients, rows of the table: body-axis force
/// coefficients `CX, CY, CZ` (2.68) and moment coefficients `Cl, Cm, Cn`
/// (2.71) (the chapter's `C_L` for rolling moment is `Cl` here, keeping `CL`
/// free for lift).
pub const COEFFICIENT_NAMES: [&str; N_COEFFICIENTS] = ["CX", "CY", "CZ", "Cl", "Cm", "Cn"];

/// Names of the arguments, columns of the table, as they appear in
/// derivative names (`CX_u`, `Cm_alphadot`, `Cn_dr`, ...).
pub const ARGUMENT_NAMES: [&str; N_ARGUMENTS] = [
    "u", "beta", "alpha", "p", "q", "r", "udot", "betadot", "alphadot", "dT", "de", "da", "dr",
];

/// Named indices of the coefficients.
pub mod coef {
    /// Axial force coefficient.
    pub const CX: usize = 0;
    /// Side force coefficient.
    pub const CY: usize = 1;
    /// Normal (z) force coefficient.
    pub const CZ: usize = 2;
    /// Rolling moment coefficient (chapter's `C_L`).
    pub const CL: usize = 3;
    /// Pitching moment coefficient.
    pub const CM: usize = 4;
    /// Yawing moment coefficient.
    pub const CN: usize = 5;
}

/// Named indices of the arguments.
pub mod arg {
    /// `u = dU / Vref`.
    pub const U: usize = 0;
    /// `beta = dV / Vref`.
    pub const BETA: usize = 1;
    /// `alpha = dW / Vref`.
    pub const ALPHA: usize = 2;
    /// `dp b / (2 Vref)`.
    pub const P: usize = 3;
    /// `dq c / (2 Vref)`.
    pub const Q: usize = 4;
    /// `dr b / (2 Vref)`.
    pub const R: usize = 5;
    /// `U' c / (2 Vref^2)`.
    pub const UDOT: usize = 6;
    /// `V' b / (2 Vref^2)`.
    pub const BETADOT: usize = 7;
    /// `W' c / (2 Vref^2)`.
    pub const ALPHADOT: usize = 8;
    /// Throttle perturbation.
    pub const DT: usize = 9;
    /// Elevator perturbation (rad).
    pub const DE: usize = 10;
    /// Aileron perturbation (rad).
    pub const DA: usize = 11;
    /// Rudder perturbation (rad).
    pub const DR: usize = 12;
}

/// The table of stability and control derivatives (2.87)-(2.89): entry
/// `(i, j)` is `dC_i / d arg_j`, nondimensional (per rad for angles and
/// controls). The entries are `f64` by default, or any scalar `P` (symbols
/// of a trace, [`crate::model::symbolic::Sym`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DerivativeTable<P = f64> {
    /// The derivatives; rows [`COEFFICIENT_NAMES`], columns [`ARGUMENT_NAMES`].
    pub values: SMatrix<P, N_COEFFICIENTS, N_ARGUMENTS>,
}

impl Default for DerivativeTable<f64> {
    fn default() -> Self {
        Self {
            values: SMatrix::zeros(),
        }
    }
}

impl DerivativeTable<f64> {
    /// Parse a derivative name such as `CZ_alphadot` into its (row, column).
    pub fn index_of(name: &str) -> Option<(usize, usize)> {
        let (c, a) = name.split_once('_')?;
        let i = COEFFICIENT_NAMES.iter().position(|n| *n == c)?;
        let j = ARGUMENT_NAMES.iter().position(|n| *n == a)?;
        Some((i, j))
    }

    /// The name of entry `(i, j)`, e.g. `(4, 2)` is `Cm_alpha`.
    pub fn name_of(i: usize, j: usize) -> String {
        format!("{}_{}", COEFFICIENT_NAMES[i], ARGUMENT_NAMES[j])
    }

    /// Every valid derivative name, row by row.
    pub fn all_names() -> Vec<String> {
        (0..N_COEFFICIENTS)
            .flat_map(|i| (0..N_ARGUMENTS).map(move |j| Self::name_of(i, j)))
            .collect()
    }

    /// The derivative by name (`None` for an unknown name).
    pub fn get(&self, name: &str) -> Option<f64> {
        Self::index_of(name).map(|(i, j)| self.values[(i, j)])
    }

    /// Set the derivative by name; an unknown name is an error.
    pub fn set(&mut self, name: &str, value: f64) -> Result<()> {
        let (i, j) = Self::index_of(name).ok_or_else(|| Error::InvalidParameter {
            field: name.into(),
            reason: "not a derivative name C{X,Y,Z,l,m,n}_{u,beta,alpha,p,q,r,udot,betadot,alphadot,dT,de,da,dr}".into(),
        })?;
        self.values[(i, j)] = value;
        Ok(())
    }

    /// The longitudinal-lateral symmetry ("chessboard") mask of (2.88): true
    /// where a derivative may be non-zero for an aircraft symmetric about
    /// its x-z plane at a symmetric reference. Longitudinal coefficients
    /// (`CX, CZ, Cm`) depend on longitudinal arguments (`u, alpha, q, udot,
    /// alphadot, dT, de`); lateral ones (`CY, Cl, Cn`) on lateral arguments
    /// (`beta, p, r, betadot, da, dr`). The chapter's (2.88) also sets the
    /// `udot` column to zero; that is the usual choice, not a requirement.
    pub fn chessboard_allows(i: usize, j: usize) -> bool {
        let lon_coef = matches!(i, coef::CX | coef::CZ | coef::CM);
        let lon_arg = matches!(
            j,
            arg::U | arg::ALPHA | arg::Q | arg::UDOT | arg::ALPHADOT | arg::DT | arg::DE
        );
        lon_coef == lon_arg
    }

    /// Names of the non-zero derivatives that break the chessboard (and so
    /// couple the longitudinal and lateral motions).
    pub fn off_chessboard(&self) -> Vec<String> {
        let mut out = Vec::new();
        for i in 0..N_COEFFICIENTS {
            for j in 0..N_ARGUMENTS {
                if !Self::chessboard_allows(i, j) && self.values[(i, j)] != 0.0 {
                    out.push(Self::name_of(i, j));
                }
            }
        }
        out
    }
}

/// Reference geometry: wing area `S` (m^2), span `b` (m), mean aerodynamic
/// chord `c` (m); `f64` by default, or any scalar `P` (symbols of a trace).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry<P = f64> {
    /// Wing area `S` (m^2).
    pub s: P,
    /// Wing span `b` (m).
    pub b: P,
    /// Mean aerodynamic chord `c` (m).
    pub c: P,
}

impl Geometry<f64> {
    /// Validate: all finite and positive; the error names the field.
    pub fn validate(&self) -> Result<()> {
        for (n, v) in [("S", self.s), ("b", self.b), ("c", self.c)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::InvalidParameter {
                    field: n.into(),
                    reason: format!(
                        "must be finite and positive, got {} m or m^2",
                        crate::text::compact(v)
                    ),
                });
            }
        }
        Ok(())
    }
}

impl<P: nalgebra::Scalar + Copy> Geometry<P> {
    /// `D = diag(b, c, b)` (2.69) (m).
    pub fn d(&self) -> Vector3<P> {
        Vector3::new(self.b, self.c, self.b)
    }

    /// `E = diag(c, b, c)` (2.85) (m).
    pub fn e(&self) -> Vector3<P> {
        Vector3::new(self.c, self.b, self.c)
    }
}

/// The reference (equilibrium) condition about which the chapter's model is
/// written, (2.37), (2.92). Body axes at G.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    /// Reference speed `Vref = |v0|` (m/s), the chapter's `U` of (2.67).
    pub speed: f64,
    /// Angle of attack of the body axes at the reference (rad): `W0 = Vref
    /// sin(alpha) cos(beta)`; 0 means the body axes are stability axes.
    pub alpha: f64,
    /// Sideslip at the reference (rad): `V0 = Vref sin(beta)`; 0 for (2.92).
    pub beta: f64,
    /// Bank angle `phi0` (rad); 0 for (2.92).
    pub phi: f64,
    /// Pitch angle `theta0` (rad).
    pub theta: f64,
    /// Heading `psi0` (rad); enters nothing but the state vector.
    pub psi: f64,
    /// Roll rate `p0` (rad/s); 0 for (2.92).
    pub p: f64,
    /// Pitch rate `q0` (rad/s): a pull-up (`q0 > 0`) or push-over.
    pub q: f64,
    /// Yaw rate `r0` (rad/s); 0 for (2.92).
    pub r: f64,
    /// Air density `rho` (kg/m^3).
    pub rho: f64,
    /// Gravitational acceleration `g` (m/s^2).
    pub g: f64,
}

impl Reference {
    /// A symmetric reference of the form (2.92): `V0 = 0`, `p0 = r0 = 0`,
    /// `phi0 = 0`.
    pub fn symmetric(speed: f64, alpha: f64, theta: f64, q: f64, rho: f64, g: f64) -> Self {
        Self {
            speed,
            alpha,
            beta: 0.0,
            phi: 0.0,
            theta,
            psi: 0.0,
            p: 0.0,
            q,
            r: 0.0,
            rho,
            g,
        }
    }

    /// Validate: finite values, positive speed, density and gravity, and
    /// `theta` away from the Euler singularity. Errors name the field.
    pub fn validate(&self) -> Result<()> {
        let fields = [
            ("speed", self.speed),
            ("alpha", self.alpha),
            ("beta", self.beta),
            ("phi", self.phi),
            ("theta", self.theta),
            ("psi", self.psi),
            ("p", self.p),
            ("q", self.q),
            ("r", self.r),
            ("rho", self.rho),
            ("g", self.g),
        ];
        for (n, v) in fields {
            if !v.is_finite() {
                return Err(Error::InvalidParameter {
                    field: n.into(),
                    reason: format!("must be finite, got {}", crate::text::compact(v)),
                });
            }
        }
        for (n, v, u) in [("speed", self.speed, "m/s"), ("rho", self.rho, "kg/m^3")] {
            if v <= 0.0 {
                return Err(Error::InvalidParameter {
                    field: n.into(),
                    reason: format!(
                        "too small: must be positive (greater than 0 {u}), got {}",
                        crate::text::compact(v)
                    ),
                });
            }
        }
        if self.g < 0.0 {
            return Err(Error::InvalidParameter {
                field: "g".into(),
                reason: format!(
                    "too small: must not be negative (at least 0 m/s^2), got {}",
                    crate::text::compact(self.g)
                ),
            });
        }
        check_theta(self.theta)
    }

    /// Reference body velocity `v0 = Vref (cos(alpha) cos(beta), sin(beta),
    /// sin(alpha) cos(beta))` (m/s).
    pub fn v0(&self) -> Vector3<f64> {
        let (sa, ca) = self.alpha.sin_cos();
        let (sb, cb) = self.beta.sin_cos();
        self.speed * Vector3::new(ca * cb, sb, sa * cb)
    }

    /// Reference angular velocity `omega0 = (p0, q0, r0)` (rad/s).
    pub fn omega0(&self) -> Vector3<f64> {
        Vector3::new(self.p, self.q, self.r)
    }

    /// Reference Euler angles `e0 = (phi0, theta0, psi0)` (rad).
    pub fn euler0(&self) -> Vector3<f64> {
        Vector3::new(self.phi, self.theta, self.psi)
    }

    /// The reference state vector `x0`.
    pub fn x0(&self) -> StateVector<f64> {
        crate::model::equations::State {
            v: self.v0(),
            omega: self.omega0(),
            euler: self.euler0(),
        }
        .to_vector()
    }

    /// Reference dynamic pressure `1/2 rho Vref^2` (Pa).
    pub fn qbar(&self) -> f64 {
        0.5 * self.rho * self.speed * self.speed
    }

    /// True when the reference has the form (2.92): `V0 = 0`, `p0 = r0 = 0`,
    /// `phi0 = 0`.
    pub fn is_symmetric(&self) -> bool {
        self.beta == 0.0 && self.phi == 0.0 && self.p == 0.0 && self.r == 0.0
    }
}

/// The chapter's linear aerodynamic model about a reference, (2.87), with the
/// dynamic pressure frozen at the reference. Its parameters are `f64` by
/// default, or any scalar `P`: with the symbols of a trace
/// ([`crate::model::symbolic::Sym`]) the same code ([`LinearAero::arguments`],
/// [`LinearAero::actions_of`]) gives the model's formulas.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearAero<P = f64> {
    /// Reference geometry.
    pub geometry: Geometry<P>,
    /// The derivatives.
    pub table: DerivativeTable<P>,
    /// Reference velocity `v0` (m/s).
    pub v0: Vector3<P>,
    /// Reference angular velocity `omega0` (rad/s).
    pub omega0: Vector3<P>,
    /// Reference speed `Vref` (m/s).
    pub vref: P,
    /// Frozen dynamic pressure times area, `1/2 rho Vref^2 S` (N).
    pub qbar_s: P,
    /// Reference force coefficients `Cf0` that make the reference an
    /// equilibrium.
    pub cf0: Vector3<P>,
    /// Reference moment coefficients `Cm0`.
    pub cm0: Vector3<P>,
}

impl<P: Scalar> LinearAero<P> {
    /// The nondimensional arguments of (2.87) at the given air data
    /// (2.80), (2.82), (2.85): `(v - v0) / Vref`, `(omega - omega0) D / (2
    /// Vref)`, `v' E / (2 Vref^2)`, the controls.
    pub fn arguments<D: Scalar + From<P>>(&self, air: &AirData<D>) -> SVector<D, N_ARGUMENTS> {
        let inv_v = D::from(P::one() / self.vref);
        let d = self.geometry.d();
        let e = self.geometry.e();
        let mut a = SVector::<D, N_ARGUMENTS>::zeros();
        for k in 0..3 {
            a[arg::U + k] = (air.v[k] - D::from(self.v0[k])) * inv_v;
            a[arg::P + k] =
                (air.omega[k] - D::from(self.omega0[k])) * D::from(d[k] / (self.vref * 2.0));
            a[arg::UDOT + k] = air.v_dot[k] * D::from(e[k] / (self.vref * 2.0 * self.vref));
        }
        for k in 0..4 {
            a[arg::DT + k] = air.controls[k];
        }
        a
    }

    /// The actions (2.67), (2.70) of the model at the given air data: body
    /// axes at G, N and N m.
    pub fn actions_of<D>(&self, air: &AirData<D>) -> Actions<D>
    where
        D: Scalar + From<P> + std::ops::Mul<P, Output = D>,
    {
        let args = self.arguments(air);
        linear_actions(
            &args,
            &self.table.values,
            &self.cf0,
            &self.cm0,
            self.qbar_s,
            &self.geometry.d(),
        )
    }
}

impl AeroModel for LinearAero {
    fn actions<D: Scalar>(&self, air: &AirData<D>) -> Actions<D> {
        self.actions_of(air)
    }
}

/// The affine coefficient model (2.87) and the actions (2.67), (2.70): `Cf =
/// Cf0 + T_f args`, `Cm = Cm0 + T_m args`, `f_a = qbar S Cf`, `m_a = qbar S D
/// Cm`. The table and reference coefficients may be `f64` or the scalar `D`
/// itself (for derivatives with respect to them); `qbar S` (N) and `D` (m)
/// `f64` or any scalar `Q` (symbols of a trace).
pub fn linear_actions<D, T, Q>(
    args: &SVector<D, N_ARGUMENTS>,
    table: &SMatrix<T, N_COEFFICIENTS, N_ARGUMENTS>,
    cf0: &Vector3<T>,
    cm0: &Vector3<T>,
    qbar_s: Q,
    d: &Vector3<Q>,
) -> Actions<D>
where
    D: Scalar + From<T> + std::ops::Mul<T, Output = D> + std::ops::Mul<Q, Output = D>,
    T: nalgebra::Scalar + Copy,
    Q: nalgebra::Scalar + Copy + std::ops::Mul<Output = Q>,
{
    let mut act = Actions::zero();
    for i in 0..3 {
        let mut cf = D::from(cf0[i]);
        let mut cm = D::from(cm0[i]);
        for j in 0..N_ARGUMENTS {
            cf += args[j] * table[(i, j)];
            cm += args[j] * table[(i + 3, j)];
        }
        act.force[i] = cf * qbar_s;
        act.moment[i] = cm * (qbar_s * d[i]);
    }
    act
}

/// The reference coefficients that make a reference an equilibrium
/// (2.37), with every quantity a scalar: `Cf0 = (m omega0 x v0 - f_g(e0))
/// / (qbar S)` and `Cm0 = D^-1 (omega0 x J omega0) / (qbar S)`, from the
/// mass `m` (kg), inertia tensor `j` (kg m^2), weight `m g` (N), the
/// reference velocity `v0` (m/s), angular velocity `omega0` (rad/s) and
/// Euler angles `e0` (rad), `inv_qs = 1 / (qbar S)` (1/N) and `inv_dqs[k] =
/// 1 / (D_k qbar S)` (1/(N m)). The factors may be `f64` or the scalar
/// itself (symbols of a trace).
#[allow(clippy::too_many_arguments)]
pub fn reference_coefficients_of<D, P>(
    m: D,
    j: &Matrix3<D>,
    weight: D,
    v0: &Vector3<D>,
    omega0: &Vector3<D>,
    e0: &Vector3<D>,
    inv_qs: P,
    inv_dqs: &Vector3<P>,
) -> (Vector3<D>, Vector3<D>)
where
    D: Scalar + From<P> + std::ops::Mul<P, Output = D>,
    P: nalgebra::Scalar + Copy,
{
    let fg = gravity_body_p(weight, e0);
    let cf0 = (cross(omega0, v0) * m - fg) * D::from(inv_qs);
    let gm = cross(omega0, &(j * omega0));
    let cm0 = Vector3::new(gm[0] * inv_dqs[0], gm[1] * inv_dqs[1], gm[2] * inv_dqs[2]);
    (cf0, cm0)
}

/// An aircraft described, as in the chapter, by its mass, geometry, a
/// reference condition and the stability and control derivatives there.
#[derive(Debug, Clone, PartialEq)]
pub struct DerivativeAircraft {
    /// A name, for outputs.
    pub name: String,
    /// Mass and inertia at G, in the body axes of the reference.
    pub mass: MassProperties,
    /// Reference geometry.
    pub geometry: Geometry,
    /// Reference condition.
    pub reference: Reference,
    /// The derivatives.
    pub derivatives: DerivativeTable,
}

impl DerivativeAircraft {
    /// Validate every part (mass, geometry, reference, finite derivatives).
    pub fn validate(&self) -> Result<()> {
        self.mass.validate()?;
        self.geometry.validate()?;
        self.reference.validate()?;
        for i in 0..N_COEFFICIENTS {
            for j in 0..N_ARGUMENTS {
                let v = self.derivatives.values[(i, j)];
                if !v.is_finite() {
                    return Err(Error::InvalidParameter {
                        field: DerivativeTable::name_of(i, j),
                        reason: format!("must be finite, got {}", crate::text::compact(v)),
                    });
                }
            }
        }
        Ok(())
    }

    /// The reference coefficients that make the reference an equilibrium
    /// (2.37): `Cf0 = (m omega0 x v0 - f_g) / (qbar S)`, `Cm0 = D^-1 (omega0 x
    /// J omega0) / (qbar S)`.
    pub fn reference_coefficients(&self) -> (Vector3<f64>, Vector3<f64>) {
        self.reference_coefficients_p(self.mass.m, &self.mass.inertia())
    }

    /// [`Self::reference_coefficients`] with the mass `m` (kg) and inertia
    /// tensor `j` (kg m^2) scalar-valued, for derivatives with respect to
    /// them.
    pub fn reference_coefficients_p<D: Scalar>(
        &self,
        m: D,
        j: &Matrix3<D>,
    ) -> (Vector3<D>, Vector3<D>) {
        let r = &self.reference;
        let qs = r.qbar() * self.geometry.s;
        let d = self.geometry.d();
        reference_coefficients_of(
            m,
            j,
            m * r.g,
            &r.v0().map(lift::<D>),
            &r.omega0().map(lift::<D>),
            &r.euler0().map(lift::<D>),
            1.0 / qs,
            &Vector3::new(1.0 / (d[0] * qs), 1.0 / (d[1] * qs), 1.0 / (d[2] * qs)),
        )
    }

    /// The chapter's aerodynamic model about the reference.
    pub fn aero(&self) -> LinearAero {
        let (cf0, cm0) = self.reference_coefficients();
        LinearAero {
            geometry: self.geometry,
            table: self.derivatives,
            v0: self.reference.v0(),
            omega0: self.reference.omega0(),
            vref: self.reference.speed,
            qbar_s: self.reference.qbar() * self.geometry.s,
            cf0,
            cm0,
        }
    }

    /// The rigid aircraft (2.36) with the chapter's aerodynamic model.
    pub fn rigid_aircraft(&self) -> RigidAircraft<LinearAero> {
        RigidAircraft {
            mass: self.mass,
            g: self.reference.g,
            rho: self.reference.rho,
            // linearized at the file's density: no altitude, no speed of sound
            altitude: None,
            speed_of_sound: None,
            aero: self.aero(),
        }
    }
}
