//! The 9-state model in other state variables, with exact transformations
//! (issue item 5).
//!
//! Every form is a constant change of the perturbation variables `dx = T
//! dz` about the reference `x0`, with the equations (rows of `M`, `K`, `U`)
//! combined by a constant invertible `L`:
//!
//! ```text
//! M_z = L M T,   K_z = L K T,   U_z = L U,
//! A_z = -M_z^-1 K_z = T^-1 A T,   B_z = M_z^-1 U_z = T^-1 B,   C_z = C T,   D_z = D.
//! ```
//! `A_z` is similar to `A`, so every form has the same eigenvalues.
//!
//! | form | states `z` | `T` (`dx = T dz`) | rows `L` |
//! |------|-----------|-------------------|----------|
//! | [`StateForm::Body`] (default) | `U, V, W, p, q, r, phi, theta, psi` (m/s, rad/s, rad) | `I` | `I` (N, N m, rad/s) |
//! | [`StateForm::Chapter`] | `u, beta, alpha` `= (dU, dV, dW)/Vref`, then `p, q, r, phi, theta, psi` | `diag(Vref, Vref, Vref, 1, ...)` | the chapter's row scaling ([`ChapterScaling::row_factor`]) |
//! | [`StateForm::Stability`] | `U_s, V_s, W_s, p_s, q_s, r_s`, then `phi, theta, psi` | `diag(R_y(alpha0)^T, R_y(alpha0)^T, I)` | `diag(R_y(alpha0), R_y(alpha0), I)` |
//! | [`StateForm::AirData`] | `Va, alpha, beta` (m/s, rad, rad), then `p, q, r, phi, theta, psi` | `diag(d(U,V,W)/d(Va,alpha,beta), I)` | `I` |
//!
//! * **Chapter**: the variables of (2.80), (2.99a), (2.106a) with `p, q, r`
//!   kept in rad/s, and the rows divided by `1/2 rho Vref^2 S` (forces),
//!   `... S c` (pitch), `... S b` (roll, yaw), as [`crate::analysis::chapter`] (its
//!   [`ChapterScaling`] is reused, so `M_z`, `K_z`, `U_z` are exactly
//!   [`ChapterScaling::scale_full`]).
//! * **Stability**: velocity and angular velocity components in the
//!   stability axes of the reference, the body axes rotated about body y by
//!   the reference angle of attack `alpha0 = atan2(W0, U0)`: `x_s = R_y
//!   x_b`, `R_y = [[cos a, 0, sin a], [0, 1, 0], [-sin a, 0, cos a]]`; so
//!   `W_s0 = 0`. The Euler angles stay those of the body axes; the force
//!   and moment equations are rotated the same way.
//! * **AirData**: `(U, V, W)` replaced by airspeed, angle of attack and
//!   sideslip; the Jacobian `d(U,V,W)/d(Va,alpha,beta)` of
//!   [`outputs::body_velocity`] and its inverse `d(Va,alpha,beta)/d(U,V,W)`
//!   of [`outputs::air_data`] (the functions of the outputs) at the
//!   reference, both by dual numbers. The rows stay the body equations.
//!
//! [`outputs::body_velocity`]: crate::analysis::outputs::body_velocity
//! [`outputs::air_data`]: crate::analysis::outputs::air_data

use crate::analysis::chapter::ChapterScaling;
use crate::analysis::linearize::{jacobian_of, seed, Linearization};
use crate::analysis::outputs::{air_data, body_velocity, default_unit, StateSpace};
use crate::error::{Error, Result};
use crate::model::equations::{state, StateVector, N_STATES};
use nalgebra::{DMatrix, Matrix3, SMatrix, Vector3};

/// A 9 x 9 matrix.
pub type Matrix9 = SMatrix<f64, N_STATES, N_STATES>;

/// The state variables of a form (see the module table).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StateForm {
    /// Dimensional body axes `(U, V, W, p, q, r, phi, theta, psi)`: the
    /// crate's default.
    Body,
    /// The chapter's nondimensional velocities and scaled equations, with
    /// the given scaling (`ChapterScaling::of(&aircraft)`).
    Chapter(ChapterScaling),
    /// Stability axes of the reference.
    Stability,
    /// `(Va, alpha, beta)` in place of `(U, V, W)`.
    AirData,
}

/// State names of [`StateForm::Chapter`].
pub const CHAPTER_STATES: [&str; N_STATES] =
    ["u", "beta", "alpha", "p", "q", "r", "phi", "theta", "psi"];
/// State names of [`StateForm::Stability`].
pub const STABILITY_STATES: [&str; N_STATES] = [
    "U_s", "V_s", "W_s", "p_s", "q_s", "r_s", "phi", "theta", "psi",
];
/// State names of [`StateForm::AirData`].
pub const AIR_DATA_STATES: [&str; N_STATES] =
    ["Va", "alpha", "beta", "p", "q", "r", "phi", "theta", "psi"];

impl StateForm {
    /// The form named `name`: `body`, `chapter`, `stability`, `air-data`
    /// (also `air_data`, `airdata`, `wind`); `chapter` uses `scaling`.
    pub fn from_name(name: &str, scaling: &ChapterScaling) -> Result<Self> {
        match name.to_ascii_lowercase().as_str() {
            "body" => Ok(StateForm::Body),
            "chapter" => Ok(StateForm::Chapter(*scaling)),
            "stability" => Ok(StateForm::Stability),
            "air-data" | "air_data" | "airdata" | "wind" => Ok(StateForm::AirData),
            _ => Err(Error::InvalidParameter {
                field: "form".into(),
                reason: format!(
                    "unknown state form `{name}`; forms are body, chapter, stability, air-data"
                ),
            }),
        }
    }

    /// The form's short name (`body`, `chapter`, `stability`, `air-data`).
    pub fn name(&self) -> &'static str {
        match self {
            StateForm::Body => "body",
            StateForm::Chapter(_) => "chapter",
            StateForm::Stability => "stability",
            StateForm::AirData => "air-data",
        }
    }

    /// The state names of the form.
    pub fn states(&self) -> [&'static str; N_STATES] {
        match self {
            StateForm::Body => state::NAMES,
            StateForm::Chapter(_) => CHAPTER_STATES,
            StateForm::Stability => STABILITY_STATES,
            StateForm::AirData => AIR_DATA_STATES,
        }
    }

    /// The state units of the form (the chapter's `u` is `1`, its `beta`,
    /// `alpha` (`dV/Vref`, `dW/Vref`) are read as rad).
    pub fn units(&self) -> [&'static str; N_STATES] {
        match self {
            StateForm::Chapter(_) => [
                "1", "rad", "rad", "rad/s", "rad/s", "rad/s", "rad", "rad", "rad",
            ],
            other => other.states().map(default_unit),
        }
    }
}

/// The rotation `R_y(alpha0)` from body to stability components about body
/// y, `x_s = R_y x_b` (the stability x axis is the projection of the
/// reference velocity on the body x-z plane when `alpha0 = atan2(W0, U0)`).
pub fn stability_rotation(alpha0: f64) -> Matrix3<f64> {
    let (s, c) = alpha0.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// At a body velocity `v0` (m/s): `(J, H)` with `J = d(U,V,W)/d(Va,alpha,
/// beta)` (through [`body_velocity`]) and `H = d(Va,alpha,beta)/d(U,V,W)`
/// (through [`air_data`]), both exact by dual numbers; `H J = I`. Errors
/// ([`Error::OutOfRange`]) at zero airspeed, `U0 = W0 = 0` or `|beta0| = 90
/// deg`, where `(Va, alpha, beta)` are not coordinates.
pub fn air_data_jacobians(v0: &Vector3<f64>) -> Result<(Matrix3<f64>, Matrix3<f64>)> {
    let va = v0.norm();
    let uw = v0[0].hypot(v0[2]);
    if !(va.is_finite() && va > 0.0 && uw > 1e-8 * va) {
        return Err(Error::OutOfRange {
            field: "airspeed".into(),
            value: va,
            reason: format!(
                "(Va, alpha, beta) need a non-zero airspeed and |beta| < 90 deg; the reference velocity is ({}, {}, {}) m/s",
                v0[0], v0[1], v0[2]
            ),
        });
    }
    let z0 = air_data(v0);
    let j = jacobian_of(&body_velocity(&seed(&z0)));
    let h = jacobian_of(&air_data(&seed(v0)));
    Ok((j, h))
}

/// The change of variables and equations of one form at one reference.
#[derive(Debug, Clone, PartialEq)]
pub struct FormChange {
    /// The form.
    pub form: StateForm,
    /// Its state names.
    pub states: [&'static str; N_STATES],
    /// Its state units.
    pub units: [&'static str; N_STATES],
    /// `T`: body perturbations from the form's, `dx = T dz`.
    pub t: Matrix9,
    /// `T^-1`: the form's perturbations from the body ones, `dz = T^-1 dx`
    /// (built exactly, not by inverting `T`).
    pub t_inv: Matrix9,
    /// `L`: the form's equations are `L` times the body ones.
    pub rows: Matrix9,
}

impl FormChange {
    /// The change to `form` about the reference state `x0` (body axes).
    /// Errors: see [`air_data_jacobians`] for [`StateForm::AirData`]; a
    /// non-finite or non-positive chapter scaling ([`Error::InvalidParameter`]).
    pub fn new(form: StateForm, x0: &StateVector<f64>) -> Result<Self> {
        let mut t = Matrix9::identity();
        let mut t_inv = Matrix9::identity();
        let mut rows = Matrix9::identity();
        let v0 = Vector3::new(x0[state::U], x0[state::V], x0[state::W]);
        match form {
            StateForm::Body => {}
            StateForm::Chapter(s) => {
                for (n, v) in [
                    ("vref", s.vref),
                    ("qbar_s", s.qbar_s),
                    ("b", s.b),
                    ("c", s.c),
                ] {
                    if !(v.is_finite() && v > 0.0) {
                        return Err(Error::InvalidParameter {
                            field: n.into(),
                            reason: format!(
                                "the chapter scaling needs it finite and positive, got {v}"
                            ),
                        });
                    }
                }
                for i in 0..N_STATES {
                    t[(i, i)] = s.col_factor(i);
                    t_inv[(i, i)] = 1.0 / s.col_factor(i);
                    rows[(i, i)] = s.row_factor(i);
                }
            }
            StateForm::Stability => {
                let r = stability_rotation(v0[2].atan2(v0[0]));
                for k in [state::U, state::P] {
                    t.fixed_view_mut::<3, 3>(k, k).copy_from(&r.transpose());
                    t_inv.fixed_view_mut::<3, 3>(k, k).copy_from(&r);
                    rows.fixed_view_mut::<3, 3>(k, k).copy_from(&r);
                }
            }
            StateForm::AirData => {
                let (j, h) = air_data_jacobians(&v0)?;
                t.fixed_view_mut::<3, 3>(state::U, state::U).copy_from(&j);
                t_inv
                    .fixed_view_mut::<3, 3>(state::U, state::U)
                    .copy_from(&h);
            }
        }
        Ok(Self {
            form,
            states: form.states(),
            units: form.units(),
            t,
            t_inv,
            rows,
        })
    }

    /// The body linearization in this form: `M_z = L M T`, `K_z = L K T`,
    /// `U_z = L U`, `A_z = T^-1 A T`, `B_z = T^-1 B` (the state names become
    /// the form's; inputs unchanged).
    pub fn apply(&self, lin: &Linearization<N_STATES, 4>) -> Linearization<N_STATES, 4> {
        Linearization {
            states: self.states,
            inputs: lin.inputs,
            m: self.rows * lin.m * self.t,
            k: self.rows * lin.k * self.t,
            u: self.rows * lin.u,
            a: self.t_inv * lin.a * self.t,
            b: self.t_inv * lin.b,
        }
    }

    /// A body model with outputs (9 states named as [`state::NAMES`]) in
    /// this form: `A_z`, `B_z` as [`FormChange::apply`], `C_z = C T`, `D`
    /// unchanged. Errors when `ss` is not a body-axis 9-state model.
    pub fn state_space(&self, ss: &StateSpace) -> Result<StateSpace> {
        ss.validate()?;
        if ss.states.len() != N_STATES || ss.states.iter().zip(state::NAMES).any(|(a, b)| a != b) {
            return Err(Error::InvalidParameter {
                field: "states".into(),
                reason: format!(
                    "a state form applies to the body-axis 9-state model ({}), got {}",
                    state::NAMES.join(", "),
                    ss.states.join(", ")
                ),
            });
        }
        let t = DMatrix::from_fn(N_STATES, N_STATES, |i, j| self.t[(i, j)]);
        let ti = DMatrix::from_fn(N_STATES, N_STATES, |i, j| self.t_inv[(i, j)]);
        Ok(StateSpace {
            states: self.states.iter().map(|s| s.to_string()).collect(),
            state_units: self.units.iter().map(|s| s.to_string()).collect(),
            a: &ti * &ss.a * &t,
            b: &ti * &ss.b,
            c: &ss.c * &t,
            d: ss.d.clone(),
            ..ss.clone()
        })
    }

    /// `S` with `dz_to = S dz_from`: `S = T_to^-1 T_from` (both changes about
    /// the same reference).
    pub fn between(from: &FormChange, to: &FormChange) -> Matrix9 {
        to.t_inv * from.t
    }
}

/// The body linearization `lin` at `x0` in `form` (see [`FormChange::apply`]).
pub fn transform(
    lin: &Linearization<N_STATES, 4>,
    x0: &StateVector<f64>,
    form: StateForm,
) -> Result<Linearization<N_STATES, 4>> {
    Ok(FormChange::new(form, x0)?.apply(lin))
}
