//! Outputs `y = h(x', x, u)` of the rigid aircraft and their exact
//! linearization into the `C`, `D` of `dy = C dx + D du` (issue item 6).
//!
//! Each output is one function generic over the scalar, so that the same
//! code gives its value (`f64`) and, with dual numbers, its exact
//! derivatives. State `x = (U, V, W, p, q, r, phi, theta, psi)` and input
//! `u = (dT, de, da, dr)` as in [`crate::model::equations`]; body axes at G, SI
//! units, angles in rad.
//!
//! | name    | output | unit | definition |
//! |---------|--------|------|------------|
//! | `Va`    | airspeed | m/s | `|v| = sqrt(U^2 + V^2 + W^2)` |
//! | `alpha` | angle of attack | rad | `atan2(W, U)` |
//! | `beta`  | sideslip | rad | `asin(V / |v|)` |
//! | `gamma` | flight-path angle | rad | `asin(-v_down / |v|)`, `v_N = R^T v` (2.34) |
//! | `hdot`  | climb rate | m/s | `-v_down = U sin(theta) - V sin(phi) cos(theta) - W cos(phi) cos(theta)` |
//! | `nz`    | normal load factor | 1 | `-Z_a / (m g)`, positive up |
//! | `ny`    | lateral load factor | 1 | `Y_a / (m g)`, positive to the right |
//! | `U` ... `psi` | a state | as the state | the state itself |
//!
//! `Z_a`, `Y_a` are the body-axis components of the aerodynamic and
//! propulsive force of the aircraft's [`AeroModel`] (2.35a), which may
//! depend on `v'` (the alpha-dot and beta-dot derivatives): that is why the
//! outputs take `x'` and why `C` and `D` carry the term through `x' = A x +
//! B u`. In body axes `nz = cos(theta0)` in steady level flight (1 in
//! stability axes, `theta0 = alpha0 = 0`).
//!
//! **Linearization.** With `H_xd = dh/dx'`, `H_x = dh/dx`, `H_u = dh/du`
//! (exact, by dual numbers) and `dx' = A dx + B du`:
//! `C = H_xd A + H_x`, `D = H_xd B + H_u`.
//!
//! **Naming.** `V` is the body-axis velocity component (the state, as in the
//! chapter's `(U, V, W)`); the airspeed is `Va` (aliases `airspeed`, `TAS`).
//!
//! **Kinks.** `Va`, `alpha`, `beta` and `gamma` have no derivative at zero
//! airspeed (`sqrt(0)`, `atan2(0, 0)`), `beta` and `gamma` none at `+-90
//! deg`: [`output_matrices`] refuses a reference where an entry of `C` or
//! `D` is not finite, naming the output.

use crate::analysis::linearize::{
    constant, linearize_aircraft, reference_xdot, seed, Linearization,
};
use crate::error::{Error, Result};
use crate::model::aerodynamics::{AeroModel, AirData};
use crate::model::equations::{state, InputVector, RigidAircraft, State, StateVector, N_STATES};
use crate::model::kinematics::body_to_ned;
use crate::model::scalar::{lift, Scalar};
use nalgebra::{DMatrix, SVector, Vector3};
use num_dual::{Derivative, DualSVec64};

/// An output of the rigid aircraft (see the module table for definitions).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Output {
    /// Airspeed `Va = |v|` (m/s).
    Airspeed,
    /// Angle of attack `alpha = atan2(W, U)` (rad).
    Alpha,
    /// Sideslip angle `beta = asin(V / |v|)` (rad).
    Beta,
    /// Flight-path angle `gamma = asin(-v_down / |v|)` (rad), positive
    /// climbing; `v_down` is the down component of `R^T v` (2.34).
    Gamma,
    /// Climb rate `hdot = -v_down` (m/s).
    ClimbRate,
    /// Normal load factor `nz = -Z_a / (m g)` (1), body axes, positive up.
    Nz,
    /// Lateral load factor `ny = Y_a / (m g)` (1), body axes, positive right.
    Ny,
    /// State `U`, body x velocity (m/s).
    U,
    /// State `V`, body y velocity (m/s).
    V,
    /// State `W`, body z velocity (m/s).
    W,
    /// State `p`, roll rate (rad/s).
    P,
    /// State `q`, pitch rate (rad/s).
    Q,
    /// State `r`, yaw rate (rad/s).
    R,
    /// State `phi`, bank angle (rad).
    Phi,
    /// State `theta`, pitch angle (rad).
    Theta,
    /// State `psi`, heading (rad).
    Psi,
}

/// Number of [`Output`] variants.
pub const N_OUTPUTS: usize = 16;

impl Output {
    /// Every output, in the order of the module table.
    pub const ALL: [Output; N_OUTPUTS] = [
        Output::Airspeed,
        Output::Alpha,
        Output::Beta,
        Output::Gamma,
        Output::ClimbRate,
        Output::Nz,
        Output::Ny,
        Output::U,
        Output::V,
        Output::W,
        Output::P,
        Output::Q,
        Output::R,
        Output::Phi,
        Output::Theta,
        Output::Psi,
    ];

    /// The outputs that are not states: `Va, alpha, beta, gamma, hdot, nz, ny`.
    pub const AIR_DATA: [Output; 7] = [
        Output::Airspeed,
        Output::Alpha,
        Output::Beta,
        Output::Gamma,
        Output::ClimbRate,
        Output::Nz,
        Output::Ny,
    ];

    /// The output that reads state `index` (see [`state`]); `None` when
    /// `index >= 9`.
    pub fn state(index: usize) -> Option<Output> {
        Self::ALL.get(7 + index).copied()
    }

    /// The state index read by a state output, `None` for the others.
    pub fn state_index(self) -> Option<usize> {
        Self::ALL
            .iter()
            .position(|o| *o == self)
            .and_then(|i| i.checked_sub(7))
    }

    /// The output's name, as in files, exports and on the command line
    /// (`Va`, `alpha`, `beta`, `gamma`, `hdot`, `nz`, `ny`, then the state
    /// names of [`state::NAMES`]).
    pub fn name(self) -> &'static str {
        match self {
            Output::Airspeed => "Va",
            Output::Alpha => "alpha",
            Output::Beta => "beta",
            Output::Gamma => "gamma",
            Output::ClimbRate => "hdot",
            Output::Nz => "nz",
            Output::Ny => "ny",
            s => s.state_index().map(|i| state::NAMES[i]).unwrap_or("?"),
        }
    }

    /// The output's unit (SI; `1` for the load factors).
    pub fn unit(self) -> &'static str {
        match self {
            Output::Airspeed | Output::ClimbRate => "m/s",
            Output::Alpha | Output::Beta | Output::Gamma => "rad",
            Output::Nz | Output::Ny => "1",
            s => s.state_index().map(|i| state::UNITS[i]).unwrap_or("?"),
        }
    }

    /// A one-line description with the sign convention.
    pub fn description(self) -> &'static str {
        match self {
            Output::Airspeed => "airspeed |v|",
            Output::Alpha => "angle of attack atan2(W, U)",
            Output::Beta => "sideslip asin(V/|v|)",
            Output::Gamma => "flight-path angle asin(-v_down/|v|), positive climbing",
            Output::ClimbRate => "climb rate -v_down, positive up",
            Output::Nz => "normal load factor -Z/(m g), body axes, positive up",
            Output::Ny => "lateral load factor Y/(m g), body axes, positive right",
            Output::U => "body x velocity",
            Output::V => "body y velocity",
            Output::W => "body z velocity",
            Output::P => "roll rate",
            Output::Q => "pitch rate",
            Output::R => "yaw rate",
            Output::Phi => "bank angle",
            Output::Theta => "pitch angle",
            Output::Psi => "heading angle",
        }
    }

    /// The output named `name` (a name of [`Output::name`], or an alias
    /// `airspeed`, `TAS`, `V_a`, `climb_rate`, `h_dot`); case-sensitive
    /// because `V` (the state) and `v` differ. An unknown name is an
    /// [`Error::InvalidParameter`] listing the valid names and the closest.
    pub fn from_name(name: &str) -> Result<Output> {
        if let Some(o) = Self::lookup(name) {
            return Ok(o);
        }
        let names: Vec<&str> = Self::ALL.iter().map(|o| o.name()).collect();
        let hint = crate::text::suggest(name, names.iter().copied())
            .map(|s| format!(" (did you mean `{s}`?)"))
            .unwrap_or_default();
        Err(Error::InvalidParameter {
            field: "output".into(),
            reason: format!(
                "unknown output `{name}`{hint}; outputs are {}",
                names.join(", ")
            ),
        })
    }

    fn lookup(name: &str) -> Option<Output> {
        match name {
            "airspeed" | "TAS" | "V_a" => Some(Output::Airspeed),
            "climb_rate" | "h_dot" => Some(Output::ClimbRate),
            _ => Self::ALL.iter().find(|o| o.name() == name).copied(),
        }
    }

    /// True for `nz` and `ny`, which call the aerodynamic model.
    pub fn needs_actions(self) -> bool {
        matches!(self, Output::Nz | Output::Ny)
    }
}

/// Airspeed, angle of attack and sideslip `(Va, alpha, beta)` (m/s, rad,
/// rad) of a body velocity `v = (U, V, W)` (m/s): `Va = |v|`, `alpha =
/// atan2(W, U)`, `beta = asin(V / Va)`. The inverse of [`body_velocity`]
/// for `Va > 0`, `|alpha| < pi`, `|beta| < pi/2`.
pub fn air_data<D: Scalar>(v: &Vector3<D>) -> Vector3<D> {
    let va = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    Vector3::new(va, v[2].atan2(v[0]), (v[1] / va).asin())
}

/// Body velocity `(U, V, W) = Va (cos(alpha) cos(beta), sin(beta),
/// sin(alpha) cos(beta))` (m/s) from airspeed `Va` (m/s), angle of attack
/// and sideslip (rad): the inverse of [`air_data`].
pub fn body_velocity<D: Scalar>(z: &Vector3<D>) -> Vector3<D> {
    let (sa, ca) = z[1].sin_cos();
    let (sb, cb) = z[2].sin_cos();
    Vector3::new(z[0] * ca * cb, z[0] * sb, z[0] * sa * cb)
}

/// The velocity relative to the air in NED components, `v_N = R^T v_B`
/// (m/s) (2.34), of a state vector.
pub fn ned_velocity<D: Scalar>(x: &StateVector<D>) -> Vector3<D> {
    let s = State::from_vector(x);
    body_to_ned(&s.euler) * s.v
}

/// The values of the outputs `which` at `(x', x, u)`, in order. `x'` enters
/// only `nz` and `ny`, through the aerodynamic model's `v'` dependence. The
/// aerodynamic model is called once, and only when `nz` or `ny` is asked.
pub fn output_values<D: Scalar, A: AeroModel>(
    ac: &RigidAircraft<A>,
    which: &[Output],
    xdot: &StateVector<D>,
    x: &StateVector<D>,
    u: &InputVector<D>,
) -> Vec<D> {
    let s = State::from_vector(x);
    let ad = air_data(&s.v);
    let vn = ned_velocity(x);
    let force = if which.iter().any(|o| o.needs_actions()) {
        let sd = State::from_vector(xdot);
        let air = AirData::new(s.v, s.omega, sd.v, *u, ac.ambient().lifted());
        ac.aero.actions(&air).force
    } else {
        Vector3::zeros()
    };
    let inv_w = lift::<D>(1.0 / (ac.mass.m * ac.g));
    which
        .iter()
        .map(|o| match o {
            Output::Airspeed => ad[0],
            Output::Alpha => ad[1],
            Output::Beta => ad[2],
            Output::Gamma => (-vn[2] / ad[0]).asin(),
            Output::ClimbRate => -vn[2],
            Output::Nz => -force[2] * inv_w,
            Output::Ny => force[1] * inv_w,
            other => match other.state_index() {
                Some(i) => x[i],
                None => D::zero(),
            },
        })
        .collect()
}

/// The value of one output at `(x', x, u)` (see [`output_values`]).
pub fn output_value<D: Scalar, A: AeroModel>(
    ac: &RigidAircraft<A>,
    which: Output,
    xdot: &StateVector<D>,
    x: &StateVector<D>,
    u: &InputVector<D>,
) -> D {
    output_values(ac, &[which], xdot, x, u)[0]
}

/// The exact Jacobians of the outputs at `(x0', x0, u0)` by dual numbers:
/// `(H_xd, H_x, H_u) = (dh/dx', dh/dx, dh/du)`, one row per output of
/// `which` (units of the output per unit of the state, state rate or input).
pub fn output_jacobians<A: AeroModel>(
    ac: &RigidAircraft<A>,
    which: &[Output],
    xdot0: &StateVector<f64>,
    x0: &StateVector<f64>,
    u0: &InputVector<f64>,
) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    fn rows<const N: usize>(y: &[DualSVec64<N>]) -> DMatrix<f64> {
        let mut m = DMatrix::zeros(y.len(), N);
        for (i, yi) in y.iter().enumerate() {
            if let Derivative(Some(d)) = &yi.eps {
                for k in 0..N {
                    m[(i, k)] = d[k];
                }
            }
        }
        m
    }
    let yxd = output_values(ac, which, &seed(xdot0), &constant(x0), &constant(u0));
    let yx = output_values(ac, which, &constant(xdot0), &seed(x0), &constant(u0));
    let yu = output_values(ac, which, &constant(xdot0), &constant(x0), &seed(u0));
    (rows(&yxd), rows(&yx), rows(&yu))
}

/// `C = H_xd A + H_x` and `D = H_xd B + H_u` of the outputs `which` for the
/// linearization `lin` of `ac` at `(x0', x0, u0)` (the same reference as
/// `lin`'s; [`reference_xdot`] for [`linearize_aircraft`]). Rows follow
/// `which`; columns the states and inputs of `lin`.
///
/// Errors: `nz` or `ny` asked with `m g <= 0` or non-finite
/// ([`Error::InvalidParameter`] on `g`), or a non-finite entry of `C` or
/// `D` (zero airspeed, `beta` or `gamma` at 90 deg) ([`Error::OutOfRange`]
/// naming the output).
pub fn output_matrices<A: AeroModel>(
    ac: &RigidAircraft<A>,
    lin: &Linearization<N_STATES, 4>,
    which: &[Output],
    xdot0: &StateVector<f64>,
    x0: &StateVector<f64>,
    u0: &InputVector<f64>,
) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
    let w = ac.mass.m * ac.g;
    if which.iter().any(|o| o.needs_actions()) && !(w.is_finite() && w > 0.0) {
        return Err(Error::InvalidParameter {
            field: "g".into(),
            reason: format!(
                "the load factors nz, ny divide by the weight m g, which is {w} N here"
            ),
        });
    }
    let (hxd, hx, hu) = output_jacobians(ac, which, xdot0, x0, u0);
    let a = DMatrix::from_fn(N_STATES, N_STATES, |i, j| lin.a[(i, j)]);
    let b = DMatrix::from_fn(N_STATES, 4, |i, j| lin.b[(i, j)]);
    let c = &hxd * &a + hx;
    let d = &hxd * &b + hu;
    for (i, o) in which.iter().enumerate() {
        let bad = c
            .row(i)
            .iter()
            .chain(d.row(i).iter())
            .any(|v| !v.is_finite());
        if bad {
            let ad = air_data(&Vector3::new(x0[0], x0[1], x0[2]));
            return Err(Error::OutOfRange {
                field: o.name().into(),
                value: ad[0],
                reason: format!(
                    "the derivative of `{}` is not finite at this reference (airspeed {} m/s, beta {} rad): \
                     Va, alpha, beta, gamma need a non-zero airspeed and beta, gamma away from +-90 deg",
                    o.name(),
                    ad[0],
                    ad[2]
                ),
            });
        }
    }
    Ok((c, d))
}

/// A named linear state-space model `x' = A x + B u`, `y = C x + D u`, as it
/// leaves the crate (to [`crate::analysis::transfer`] and [`crate::io::export`]): names
/// and units of its states, inputs and outputs, and dynamic-size matrices.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    /// State names, the columns of `A` and `C` (and rows of `A`, `B`).
    pub states: Vec<String>,
    /// State units, in order (`""` where unknown).
    pub state_units: Vec<String>,
    /// Input names, the columns of `B` and `D`.
    pub inputs: Vec<String>,
    /// Input units, in order.
    pub input_units: Vec<String>,
    /// Output names, the rows of `C` and `D`.
    pub outputs: Vec<String>,
    /// Output units, in order.
    pub output_units: Vec<String>,
    /// State matrix `A` (1/s in consistent units), `n x n`.
    pub a: DMatrix<f64>,
    /// Input matrix `B`, `n x m`.
    pub b: DMatrix<f64>,
    /// Output matrix `C`, `p x n`.
    pub c: DMatrix<f64>,
    /// Feedthrough matrix `D`, `p x m`.
    pub d: DMatrix<f64>,
}

/// The unit of a state or input of this crate's models by name (`m/s` for
/// `U, V, W, Va`; `rad/s` for `p, q, r`; `rad` for angles and `de, da, dr`;
/// `1` for the chapter's nondimensional `u`, for `dT` and the load factors;
/// `""` for a name it does not know). The chapter's `alpha = dW/Vref` and
/// `beta = dV/Vref` are read as angles (rad), as the chapter does.
pub fn default_unit(name: &str) -> &'static str {
    if let Some(i) = state::NAMES.iter().position(|n| *n == name) {
        return state::UNITS[i];
    }
    if let Some(o) = Output::lookup(name) {
        return o.unit();
    }
    match name {
        "U_s" | "V_s" | "W_s" => "m/s",
        "p_s" | "q_s" | "r_s" => "rad/s",
        "u" | "dT" => "1",
        "de" | "da" | "dr" => "rad",
        _ => "",
    }
}

impl StateSpace {
    /// The model of a linearization with every state as an output (`C = I`,
    /// `D = 0`), units from [`default_unit`].
    pub fn from_linearization<const NX: usize, const NU: usize>(
        lin: &Linearization<NX, NU>,
    ) -> Self {
        let strings = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let units = |v: &[&str]| {
            v.iter()
                .map(|s| default_unit(s).to_string())
                .collect::<Vec<_>>()
        };
        Self {
            states: strings(&lin.states),
            state_units: units(&lin.states),
            inputs: strings(&lin.inputs),
            input_units: units(&lin.inputs),
            outputs: strings(&lin.states),
            output_units: units(&lin.states),
            a: DMatrix::from_fn(NX, NX, |i, j| lin.a[(i, j)]),
            b: DMatrix::from_fn(NX, NU, |i, j| lin.b[(i, j)]),
            c: DMatrix::identity(NX, NX),
            d: DMatrix::zeros(NX, NU),
        }
    }

    /// Replace the outputs by `names` (with units) and `C`, `D`; checked as
    /// [`StateSpace::validate`].
    pub fn with_outputs(
        mut self,
        names: Vec<String>,
        units: Vec<String>,
        c: DMatrix<f64>,
        d: DMatrix<f64>,
    ) -> Result<Self> {
        self.outputs = names;
        self.output_units = units;
        self.c = c;
        self.d = d;
        self.validate()?;
        Ok(self)
    }

    /// Number of states, inputs and outputs `(n, m, p)`.
    pub fn dims(&self) -> (usize, usize, usize) {
        (self.states.len(), self.inputs.len(), self.outputs.len())
    }

    /// Check the sizes of the matrices against the names (and units) and
    /// that names are unique within states, inputs and outputs; errors are
    /// [`Error::InvalidParameter`] naming the matrix or list.
    pub fn validate(&self) -> Result<()> {
        let (n, m, p) = self.dims();
        let bad = |field: &str, reason: String| {
            Err(Error::InvalidParameter {
                field: field.into(),
                reason,
            })
        };
        for (field, len, want) in [
            ("state_units", self.state_units.len(), n),
            ("input_units", self.input_units.len(), m),
            ("output_units", self.output_units.len(), p),
        ] {
            if len != want {
                return bad(field, format!("has {len} entries for {want} names"));
            }
        }
        for (field, mat, r, c) in [
            ("A", &self.a, n, n),
            ("B", &self.b, n, m),
            ("C", &self.c, p, n),
            ("D", &self.d, p, m),
        ] {
            if mat.shape() != (r, c) {
                return bad(
                    field,
                    format!(
                        "is {}x{}, expected {r}x{c} ({n} states, {m} inputs, {p} outputs)",
                        mat.nrows(),
                        mat.ncols()
                    ),
                );
            }
        }
        for (field, names) in [
            ("states", &self.states),
            ("inputs", &self.inputs),
            ("outputs", &self.outputs),
        ] {
            for (i, a) in names.iter().enumerate() {
                if names[..i].contains(a) {
                    return bad(field, format!("name `{a}` appears twice"));
                }
            }
        }
        Ok(())
    }

    /// Index of the output named `name`; an error lists the outputs.
    pub fn output_index(&self, name: &str) -> Result<usize> {
        index_in(&self.outputs, name, "output")
    }

    /// Index of the input named `name`; an error lists the inputs.
    pub fn input_index(&self, name: &str) -> Result<usize> {
        index_in(&self.inputs, name, "input")
    }
}

fn index_in(list: &[String], name: &str, what: &str) -> Result<usize> {
    list.iter().position(|n| n == name).ok_or_else(|| {
        let hint = crate::text::suggest(name, list.iter().map(|s| s.as_str()))
            .map(|s| format!(" (did you mean `{s}`?)"))
            .unwrap_or_default();
        Error::InvalidParameter {
            field: what.into(),
            reason: format!(
                "no {what} `{name}`{hint} in this model; its {what}s are {}",
                list.join(", ")
            ),
        }
    })
}

/// The full 9-state model of `ac` linearized at `(x0, u0)` (with `x0'` of
/// [`reference_xdot`]) with the outputs `which`: `A`, `B` of
/// [`linearize_aircraft`], `C`, `D` of [`output_matrices`]. Body axes, SI.
pub fn aircraft_model<A: AeroModel>(
    ac: &RigidAircraft<A>,
    x0: &StateVector<f64>,
    u0: &InputVector<f64>,
    which: &[Output],
) -> Result<StateSpace> {
    let lin = linearize_aircraft(ac, x0, u0)?;
    let xd0 = reference_xdot(x0)?;
    let (c, d) = output_matrices(ac, &lin, which, &xd0, x0, u0)?;
    StateSpace::from_linearization(&lin).with_outputs(
        which.iter().map(|o| o.name().to_string()).collect(),
        which.iter().map(|o| o.unit().to_string()).collect(),
        c,
        d,
    )
}

/// [`aircraft_model`] of a stability-derivative aircraft at its reference
/// (controls at their reference, `u0 = 0`). The aircraft is validated first.
pub fn derivative_aircraft_model(
    ac: &crate::aero::stability_derivatives::DerivativeAircraft,
    which: &[Output],
) -> Result<StateSpace> {
    ac.validate()?;
    aircraft_model(
        &ac.rigid_aircraft(),
        &ac.reference.x0(),
        &SVector::zeros(),
        which,
    )
}
