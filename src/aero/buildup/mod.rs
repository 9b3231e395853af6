//! A coefficient build-up model of the aerodynamic and propulsive actions,
//! generic over the scalar, its aircraft file, and the nonlinear aircraft
//! (mass, geometry, model, control limits, gravity) that the trim solver
//! works on.
//!
//! # The model
//!
//! Air data from the body-axis velocity `v = (U, V, W)`, its derivative `v'`
//! and the body rates `(p, q, r)` (the bench README's formulas):
//!
//! * `V_a = |v|`, `alpha = atan2(W, U)`, `beta = asin(V / V_a)`,
//!   `alphadot = (U W' - W U') / (U^2 + W^2)`, `qbar = rho V_a^2 / 2`;
//! * nondimensional rates `ph = p b / (2 V_a)`, `qh = q c / (2 V_a)`,
//!   `rh = r b / (2 V_a)`, `adh = alphadot c / (2 V_a)`.
//!
//! Each of the six coefficients `CL, CD, CY, Cl, Cm, Cn` is a sum of
//! [`Term`]s, each term a gain times a monomial in the [`Variable`]s
//! `alpha, beta, ph, qh, rh, adh, dT, de, da, dr` (each power 0 to 3, so
//! polynomials in `alpha` up to degree 3, products such as `alpha*de`),
//! optionally times a 1-D or 2-D interpolation [`Table`] of any of the
//! variables. Drag is the polar plus optional extra terms,
//! `CD = CD0 + k CL^2 + sum(terms)`, with the full `CL`.
//!
//! Force (N), body axes, [`WindToBody`]:
//!
//! * [`WindToBody::Alpha`] (the trainer): lift and drag rotated by alpha
//!   only, `X = qbar S (-CD cos(alpha) + CL sin(alpha))`, `Y = qbar S CY`,
//!   `Z = qbar S (-CD sin(alpha) - CL cos(alpha))`; `CY` is a body-axis
//!   coefficient.
//! * [`WindToBody::AlphaBeta`]: the full wind-to-body rotation of the
//!   wind-axis force `(-D, C, -L)`,
//!   `X = qbar S (-CD ca cb - CY ca sb + CL sa)`,
//!   `Y = qbar S (-CD sb + CY cb)`,
//!   `Z = qbar S (-CD sa cb - CY sa sb - CL ca)`
//!   (`ca = cos(alpha)`, `sb = sin(beta)`, ...); `CY` is then the
//!   wind-axis (crosswind) coefficient.
//!
//! The sines and cosines are taken from the velocity without a
//! trigonometric call, by the identities `(sin alpha, cos alpha) = (W, U) /
//! sqrt(U^2 + W^2)` and `(sin beta, cos beta) = (V, sqrt(U^2 + W^2)) / V_a`
//! (exact for `alpha = atan2(W, U)`, `beta = asin(V / V_a)`; the values agree
//! with `sin(alpha)`, ... to rounding, and so do their derivatives).
//!
//! Moments about G (N m), body axes: `L = qbar S b Cl`, `M = qbar S c Cm`,
//! `N = qbar S b Cn`.
//!
//! Thrust ([`Thrust`]): `T = dT Tmax (rho / 1.225)^n` (N) along the unit
//! vector `direction` (body axes) through the point `position` (m from G,
//! body axes), adding `T direction` to the force and `position x (T
//! direction)` to the moment: a thrust line below G (`position.z > 0`)
//! gives a nose-up pitching moment. The trainer: `n = 1`, along body x
//! through G.
//!
//! # One-sided derivatives
//!
//! Dual numbers see only the branch of the real part. In a table, between
//! breakpoints the derivative is exact; **at an interior breakpoint it is
//! that of the segment above** (right-sided); at the last breakpoint that of
//! the last segment (left-sided). Outside the table a `clamp` table is
//! constant (derivative zero); an `error` table is evaluated by linear
//! extrapolation of its end segment (so that a Newton iterate may step
//! outside), and [`ModelChecks::check_domain`] rejects a final point
//! outside it with [`Error::OutOfRange`]. [`ModelChecks::one_sided`] lists
//! the tables whose argument sits on a breakpoint or is clamped.
//!
//! The segment and the clamp are chosen by [`Scalar::piecewise`] and
//! [`Scalar::select`], not by branches on the value: the numbers take them
//! as the branches above, and the tracing scalar
//! [`crate::model::symbolic::Sym`] records them as selections over every
//! segment and both sides of a clamp, so that a traced formula is right
//! outside the sample's segment too (`aircraft/tables.toml` is an aircraft
//! made of tables for testing that).
//!
//! # Aircraft file (TOML)
//!
//! Every key in SI units and radians; angles in degrees only through keys
//! that say so (`_deg`). An unknown key is an error that names it
//! ([`Error::File`] with the file's path and the dotted key). The trainer
//! (`aircraft/trainer.toml`), with a table added as an illustration:
//!
//! ```toml
//! model = "buildup"          # optional; if present, must be "buildup"
//! name = "trainer"           # optional (default: the file stem)
//! g = 9.80665                # optional, m/s^2 (default 9.80665)
//!
//! [mass]                     # at G, body axes (2.24): kg, kg m^2
//! m = 1100.0
//! Jx = 1285.0
//! Jy = 1825.0
//! Jz = 2667.0
//! Jxz = 0.0                  # optional, default 0
//!
//! [geometry]                 # m^2, m, m
//! S = 16.2
//! b = 11.0
//! c = 1.49
//!
//! [thrust]
//! Tmax = 2500.0              # N at dT = 1 and rho = 1.225
//! density_exponent = 1.0     # n of (rho/1.225)^n, optional (default 1)
//! direction = [1.0, 0.0, 0.0]  # body axes, optional (default body x), normalized
//! position = [0.0, 0.0, 0.0]   # m from G, body axes, optional (default 0)
//!
//! [aero]
//! rotation = "alpha"         # "alpha" (lift/drag rotated by alpha only) or "alpha-beta"
//!
//! [aero.CL]                  # a term per key: gain of the monomial the key names
//! const = 0.25
//! alpha = 4.6                # per rad
//! qh = 3.9
//! adh = 1.7
//! de = 0.43
//! # "alpha^2" = -1.0         # powers 1..3, products with "*": "alpha*de" = 0.1
//! # alpha_deg = 0.08         # per degree: converted to 0.08 * 180/pi per rad
//!
//! [aero.CD]
//! CD0 = 0.027
//! k = 0.054                  # CD = CD0 + k CL^2 + sum of any other terms
//!
//! [aero.CY]
//! beta = -0.31
//! # ... and [aero.Cl], [aero.Cm], [aero.Cn] alike
//!
//! # [[aero.Cm.tables]]       # any number of tables per coefficient
//! # args = ["alpha", "de"]   # one or two variables
//! # alpha = [-0.2, 0.0, 0.2] # breakpoints (rad), strictly increasing;
//! #                          # or alpha_deg = [...]
//! # de = [-0.3, 0.3]
//! # values = [[0.1, 0.0], [0.05, -0.05], [0.0, -0.1]]  # values[i][j] at (alpha_i, de_j)
//! # times = "qh"             # optional monomial multiplying the table
//! # out_of_range = "clamp"   # or "error"; required
//!
//! [limits]                   # [lower, upper]; de, da, dr in rad (or de_deg = [..])
//! dT = [0.0, 1.0]
//! de = [-0.35, 0.35]
//! da = [-0.35, 0.35]
//! dr = [-0.35, 0.35]
//! ```
//!
//! Key grammar of a term: `const`, or factors joined by `*`, each factor a
//! variable name (`alpha beta ph qh rh adh dT de da dr`) with an optional
//! power `^1`, `^2` or `^3`; the angle variables (`alpha beta de da dr`) may
//! be written `NAME_deg`, which makes the gain per degree. Keys containing
//! `*` or `^` are quoted in TOML.

mod aircraft;
mod checks;
mod tables;
mod terms;
mod thrust;

pub use aircraft::NonlinearAircraft;
pub use checks::{
    check_air_data, ControlLimits, GeneratedKernels, ModelChecks, StateSpaceFn, TracedBound,
    TrimLevelFn, TrimLevelJacobianFn, TrimTurnFn, TrimTurnJacobianFn, MAX_AIRSPEED, MIN_AIRSPEED,
};
pub use tables::{OutOfRangePolicy, Table, Table1, Table2};
pub use terms::{Coefficient, Drag, Term, Variable, MAX_POWER, N_VARIABLES};
pub use thrust::Thrust;

use crate::aero::stability_derivatives::Geometry;
use crate::error::{Error, Result};
use crate::model::aerodynamics::{Actions, AeroModel, AirData};
use crate::model::rigid_body::cross;
use crate::model::scalar::{lift, Scalar};
use nalgebra::Vector3;

/// How the lift, drag and side force are rotated into body axes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WindToBody {
    /// Lift and drag rotated by alpha only; `CY` in body axes (the bench
    /// trainer).
    #[default]
    Alpha,
    /// The full alpha-beta wind-to-body rotation; `CY` in wind axes.
    AlphaBeta,
}

/// Air data derived by the build-up from an [`AirData`] (the bench
/// formulas).
#[derive(Debug, Clone, Copy)]
pub struct AeroState<D: Scalar> {
    /// Airspeed `V_a = |v|` (m/s).
    pub airspeed: D,
    /// Dynamic pressure `qbar = rho V_a^2 / 2` (Pa).
    pub qbar: D,
    /// The build-up variables, indexed by [`Variable::index`].
    pub values: [D; N_VARIABLES],
}

/// The coefficient build-up model (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct BuildUp {
    /// Reference geometry `S` (m^2), `b`, `c` (m).
    pub geometry: Geometry,
    /// Lift coefficient `CL` (wind axes).
    pub lift: Coefficient,
    /// Drag coefficient `CD` (wind axes).
    pub drag: Drag,
    /// Side-force coefficient `CY` (body axes with [`WindToBody::Alpha`],
    /// wind axes with [`WindToBody::AlphaBeta`]).
    pub side: Coefficient,
    /// Rolling-moment coefficient `Cl` (body axes).
    pub roll: Coefficient,
    /// Pitching-moment coefficient `Cm` (body axes).
    pub pitch: Coefficient,
    /// Yawing-moment coefficient `Cn` (body axes).
    pub yaw: Coefficient,
    /// Wind-to-body rotation of the force.
    pub rotation: WindToBody,
    /// Thrust.
    pub thrust: Thrust,
}

impl BuildUp {
    /// The air data and build-up variables at `air` (bench formulas).
    /// `V_a = 0` or `U = W = 0` give NaN (no airflow, no angle of attack).
    #[inline]
    pub fn state<D: Scalar>(&self, air: &AirData<D>) -> AeroState<D> {
        let (u, v, w) = (air.v[0], air.v[1], air.v[2]);
        let uw2 = u * u + w * w;
        let va2 = uw2 + v * v;
        let va = va2.sqrt();
        let alpha = crate::model::scalar::atan2(w, u);
        let beta = crate::model::scalar::asin(v / va);
        let alphadot = (u * air.v_dot[2] - w * air.v_dot[0]) / uw2;
        let g = &self.geometry;
        let inv2v = va.recip() * 0.5;
        let hb = inv2v * g.b;
        let hc = inv2v * g.c;
        let c = &air.controls;
        AeroState {
            airspeed: va,
            qbar: air.rho * va2 * 0.5,
            values: [
                alpha,
                beta,
                air.omega[0] * hb,
                air.omega[1] * hc,
                air.omega[2] * hb,
                alphadot * hc,
                c[0],
                c[1],
                c[2],
                c[3],
            ],
        }
    }

    /// The six coefficients `(CL, CD, CY, Cl, Cm, Cn)` at the given
    /// variables.
    #[inline]
    pub fn coefficients<D: Scalar>(&self, vars: &[D; N_VARIABLES]) -> [D; 6] {
        let cl = self.lift.eval(vars);
        let cd = cl * cl * self.drag.k + self.drag.cd0 + self.drag.extra.eval(vars);
        [
            cl,
            cd,
            self.side.eval(vars),
            self.roll.eval(vars),
            self.pitch.eval(vars),
            self.yaw.eval(vars),
        ]
    }

    /// The six term lists: `CL`, the extra terms of `CD`, `CY`, `Cl`, `Cm`,
    /// `Cn`.
    fn parts(&self) -> [&Coefficient; 6] {
        [
            &self.lift,
            &self.drag.extra,
            &self.side,
            &self.roll,
            &self.pitch,
            &self.yaw,
        ]
    }

    /// Whether any coefficient has a table factor.
    pub fn has_tables(&self) -> bool {
        self.parts().iter().any(|c| c.has_tables())
    }

    fn all_tables(&self) -> impl Iterator<Item = &Table> {
        self.parts().into_iter().flat_map(|c| c.tables())
    }

    /// Validate geometry, terms, thrust.
    pub fn validate(&self) -> Result<()> {
        self.geometry.validate()?;
        for (name, c) in [
            ("CL", &self.lift),
            ("CD", &self.drag.extra),
            ("CY", &self.side),
            ("Cl", &self.roll),
            ("Cm", &self.pitch),
            ("Cn", &self.yaw),
        ] {
            for t in c.terms() {
                t.validate(name)?;
            }
        }
        for (n, v) in [("CD0", self.drag.cd0), ("k", self.drag.k)] {
            if !v.is_finite() {
                return Err(Error::InvalidParameter {
                    field: n.into(),
                    reason: format!("must be finite, got {}", crate::text::compact(v)),
                });
            }
        }
        let t = &self.thrust;
        if !(t.tmax.is_finite() && t.tmax >= 0.0) {
            return Err(Error::InvalidParameter {
                field: "Tmax".into(),
                reason: format!(
                    "must be finite and non-negative (at least 0 N), got {}",
                    crate::text::compact(t.tmax)
                ),
            });
        }
        if !t.density_exponent.is_finite() {
            return Err(Error::InvalidParameter {
                field: "density_exponent".into(),
                reason: format!(
                    "must be finite, got {}",
                    crate::text::compact(t.density_exponent)
                ),
            });
        }
        let dn = t.direction.norm();
        if !(dn - 1.0).abs().lt(&1e-12) || t.position.iter().any(|x| !x.is_finite()) {
            return Err(Error::InvalidParameter {
                field: "direction".into(),
                reason: format!(
                    "thrust direction must be a unit vector and position finite, got |direction| = {dn}"
                ),
            });
        }
        Ok(())
    }
}

impl AeroModel for BuildUp {
    fn actions<D: Scalar>(&self, air: &AirData<D>) -> Actions<D> {
        let st = self.state(air);
        let vars = &st.values;
        let [cl, cd, cy, croll, cm, cn] = self.coefficients(vars);
        let g = &self.geometry;
        let qs = st.qbar * g.s;
        // sin and cos of alpha = atan2(W, U) and beta = asin(V / V_a) by
        // the identities of the module docs (no library call; the velocity
        // was itself built from sin and cos of alpha in a trim, so this
        // was the same call a second time per evaluation)
        let (u, v, w) = (air.v[0], air.v[1], air.v[2]);
        let uw = (u * u + w * w).sqrt();
        let inv_uw = uw.recip();
        let (sa, ca) = (w * inv_uw, u * inv_uw);
        let force = match self.rotation {
            WindToBody::Alpha => {
                Vector3::new(qs * (cl * sa - cd * ca), qs * cy, qs * (-cd * sa - cl * ca))
            }
            WindToBody::AlphaBeta => {
                let inv_va = st.airspeed.recip();
                let (sb, cb) = (v * inv_va, uw * inv_va);
                Vector3::new(
                    qs * (cl * sa - cd * ca * cb - cy * ca * sb),
                    qs * (cy * cb - cd * sb),
                    qs * (-cd * sa * cb - cy * sa * sb - cl * ca),
                )
            }
        };
        let qsb = qs * g.b;
        let mut moment = Vector3::new(qsb * croll, qs * g.c * cm, qsb * cn);
        let t = self.thrust.magnitude(air.controls[0], air.rho);
        // thrust along its line: components of a zero direction or a thrust
        // line through G add exactly nothing, and are skipped
        let mut force = force;
        let dir = &self.thrust.direction;
        for i in 0..3 {
            if dir[i] != 0.0 {
                force[i] += t * dir[i];
            }
        }
        if self.thrust.position != Vector3::zeros() {
            let tf = dir.map(lift::<D>) * t;
            moment += cross(&self.thrust.position.map(lift::<D>), &tf);
        }
        Actions { force, moment }
    }
}
