//! Trim: the reference conditions of the chapter (2.37) for a nonlinear
//! aircraft, found by Newton's method (with backtracking, and a
//! Levenberg-Marquardt step as fallback) on the residual `F(x', x, u)` of
//! (2.36), with the exact Jacobian of the residual with respect to the
//! unknowns from static vector dual numbers (`DualSVec64<N>`, or
//! [`crate::model::jet::Jet64`] for 3 and 6 unknowns, seeded by hand; nothing is
//! allocated in the loop). Near the solution a full step that contracts the
//! residual 100-fold is followed by up to two chord steps, which reuse the
//! last Jacobian and its factors with one real evaluation each (each must
//! contract the residual 10-fold, else Newton resumes with a new Jacobian).
//!
//! # The trim variables and the state they give
//!
//! A trim is a [`TrimPoint`]: airspeed `V` (m/s), angle of attack `alpha`
//! and sideslip `beta` (rad), Euler angles `phi, theta, psi` (rad), the
//! Euler-angle rates `theta' ` and `psi'` (rad/s; `phi' = 0`), and the
//! controls `(dT, de, da, dr)`. The state follows from them:
//!
//! * `U = V cos(alpha) cos(beta)`, `V = V sin(beta)`, `W = V sin(alpha)
//!   cos(beta)` (body axes, m/s);
//! * `omega = S321(e) (0, theta', psi')` (2.4): for a steady turn `p =
//!   -psi' sin(theta)`, `q = psi' cos(theta) sin(phi)`, `r = psi' cos(theta)
//!   cos(phi)` (bench W3); for a pull-up at `phi = 0`, `q = theta'`;
//! * `x' = (v' = 0, omega' = 0, e' = (0, theta', psi'))`, the reference
//!   derivative of [`crate::analysis::linearize::reference_xdot`], so the kinematic
//!   rows vanish by construction.
//!
//! # Equations and scaling
//!
//! The dynamic rows of (2.36a-f) are scaled to accelerations: the force rows
//! divided by the mass (m/s^2), the moment rows multiplied by `J^-1`
//! (rad/s^2). Constraints: the climb rate `h' = U sin(theta) - V sin(phi)
//! cos(theta) - W cos(phi) cos(theta)` (m/s) equal to `V sin(gamma)`
//! ([`Constraint::ClimbRate`]), and the lateral load factor (the ball
//! centred, [`Constraint::LateralLoadFactor`]) `n_y = (V' + r U - p W) / g -
//! cos(theta) sin(phi)`, which equals `Y / (m g)` (aerodynamic and
//! propulsive side force) wherever the `Y` row holds; the result reports
//! `Y / (m g)` itself. Newton stops when the largest scaled residual is
//! below `1e-12` or the step below `1e-14` (bench README); every residual
//! is reported by name.
//!
//! # Flight conditions ([`Maneuver`])
//!
//! * [`Maneuver::Straight`]: straight flight at flight-path angle `gamma`
//!   (level at 0): unknowns `alpha, de, dT`, `theta = alpha + gamma`, wings
//!   level, no sideslip; equations `U' = W' = q' = 0` (bench W2).
//! * [`Maneuver::Turn`]: a steady coordinated turn at `gamma` given the turn
//!   rate `psi'`, the bank angle or the load factor: unknowns `alpha, beta,
//!   phi (or psi'), theta, dT, de, da, dr`; equations: the six accelerations,
//!   the climb rate, and zero lateral load factor (bench W3) or, with
//!   [`Coordination::ZeroSideslip`], `beta = 0` (then `beta` is not an
//!   unknown). A zero-lateral-load turn whose rate is given (by itself or by
//!   the load factor) is solved first in reduced form: the two kinematic
//!   constraints give `phi` and `theta` in closed form from `alpha` and
//!   `beta` ([`coordinated_turn_attitude`]), which leaves six unknowns
//!   `alpha, beta, dT, de, da, dr` for the six accelerations (the start's
//!   `phi` and `theta` are then not used). If that form fails, the turn is
//!   solved in the full form above from the start as given (so a turn that
//!   cannot be trimmed runs up to twice `max_iterations`, and its error is
//!   the full form's). Every solution of the reduced form is one of the
//!   full form (its residuals, both constraints among them, are checked the
//!   same way); [`trim_jacobian`], [`free_variables`] and [`tangent`] use
//!   the full form.
//! * [`Maneuver::PullUp`]: a pull-up or push-over at normal load factor `n`,
//!   wings level: `q0 = theta' = (n - cos(gamma)) g / V`; a frozen-time
//!   reference (`theta' = q0 != 0`), flagged `steady = false`.
//! * [`Maneuver::Sideslip`]: steady-heading sideslip at a given `beta`:
//!   unknowns `alpha, phi, theta, dT, de, da, dr`, the six accelerations and
//!   the climb rate.
//! * [`GeneralTrim`]: the user names the free [`TrimVariable`]s and as many
//!   [`Constraint`]s.
//!
//! Failures are typed: [`Error::TrimNotConverged`] (with how close it got
//! and the worst equation), [`Error::OutOfRange`] (a control beyond its
//! limit, naming it and the value it would need; an altitude or model
//! argument outside its range; a solution with an angle beyond 90 deg).
//! A result is never NaN.
//!
//! The tangent `d(trim)/d(speed, altitude, gamma, turn rate, ...)` comes
//! from the implicit-function theorem with the same Jacobians
//! ([`tangent`]).
//!
//! ```
//! use flightlin::io::aircraft_file::buildup::load;
//! use flightlin::analysis::trim::{trim, FlightCondition, TrimOptions};
//! let ac = load(concat!(env!("CARGO_MANIFEST_DIR"), "/aircraft/trainer.toml")).unwrap();
//! let r = trim(&ac, &FlightCondition::level(60.0, 1000.0), &TrimOptions::default()).unwrap();
//! assert!((r.alpha - 1.532827555808268e-2).abs() < 1e-12);
//! assert!(r.max_residual < 1e-12);
//! ```

use crate::aero::buildup::{ModelChecks, NonlinearAircraft};
use crate::aero::stability_derivatives::Reference;
use crate::analysis::linearize::{
    all_finite, jacobian_of, linearize_aircraft, seed, values, Linearization,
};
use crate::error::{Error, Result};
use crate::model::aerodynamics::{AeroModel, AirData, N_CONTROLS};
use crate::model::atmosphere;
use crate::model::equations::{
    residual, residual_with_trig, row, InputVector, RigidAircraft, StateVector, N_STATES,
};
use crate::model::jet::{ForwardDual, Jet64};
use crate::model::kinematics::{check_theta, EulerTrig};
use crate::model::scalar::{lift, sin_cos, Scalar};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use num_dual::{Dual64, DualSVec64};

/// Every quantity that defines a trimmed flight condition; generic over the
/// scalar (the solver evaluates it with dual numbers), `f64` by default.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimPoint<D = f64> {
    /// Airspeed `V = |v|` (m/s).
    pub airspeed: D,
    /// Angle of attack `alpha` (rad): `W = V sin(alpha) cos(beta)`.
    pub alpha: D,
    /// Sideslip `beta` (rad): `V = V sin(beta)`.
    pub beta: D,
    /// Bank angle `phi` (rad).
    pub phi: D,
    /// Pitch angle `theta` (rad).
    pub theta: D,
    /// Heading `psi` (rad); enters nothing but the state.
    pub psi: D,
    /// Euler pitch rate `theta'` (rad/s): `q0` of a pull-up (at `phi = 0`);
    /// 0 for a steady condition.
    pub theta_rate: D,
    /// Turn rate `psi'` (rad/s), positive turning right.
    pub turn_rate: D,
    /// Controls `(dT, de, da, dr)` (throttle 0..1, rad).
    pub controls: [D; N_CONTROLS],
}

impl Default for TrimPoint<f64> {
    /// The bench start: every angle, rate and deflection zero, `dT = 0.5`,
    /// airspeed 0 (a condition always sets it).
    fn default() -> Self {
        Self {
            airspeed: 0.0,
            alpha: 0.0,
            beta: 0.0,
            phi: 0.0,
            theta: 0.0,
            psi: 0.0,
            theta_rate: 0.0,
            turn_rate: 0.0,
            controls: [0.5, 0.0, 0.0, 0.0],
        }
    }
}

impl<D: Scalar> TrimPoint<D> {
    /// The value of one variable.
    pub fn get(&self, v: TrimVariable) -> D {
        match v {
            TrimVariable::Airspeed => self.airspeed,
            TrimVariable::Alpha => self.alpha,
            TrimVariable::Beta => self.beta,
            TrimVariable::Phi => self.phi,
            TrimVariable::Theta => self.theta,
            TrimVariable::ThetaRate => self.theta_rate,
            TrimVariable::TurnRate => self.turn_rate,
            TrimVariable::DT => self.controls[0],
            TrimVariable::De => self.controls[1],
            TrimVariable::Da => self.controls[2],
            TrimVariable::Dr => self.controls[3],
        }
    }

    /// Set one variable.
    pub fn set(&mut self, v: TrimVariable, x: D) {
        match v {
            TrimVariable::Airspeed => self.airspeed = x,
            TrimVariable::Alpha => self.alpha = x,
            TrimVariable::Beta => self.beta = x,
            TrimVariable::Phi => self.phi = x,
            TrimVariable::Theta => self.theta = x,
            TrimVariable::ThetaRate => self.theta_rate = x,
            TrimVariable::TurnRate => self.turn_rate = x,
            TrimVariable::DT => self.controls[0] = x,
            TrimVariable::De => self.controls[1] = x,
            TrimVariable::Da => self.controls[2] = x,
            TrimVariable::Dr => self.controls[3] = x,
        }
    }

    /// The body velocity `(U, V, W) = V (cos(alpha) cos(beta), sin(beta),
    /// sin(alpha) cos(beta))` (m/s).
    pub fn velocity(&self) -> Vector3<D> {
        let (sa, ca) = sin_cos(self.alpha);
        let (sb, cb) = sin_cos(self.beta);
        body_velocity(self.airspeed, sa, ca, sb, cb)
    }

    /// The Euler angles `(phi, theta, psi)` (rad).
    pub fn euler(&self) -> Vector3<D> {
        Vector3::new(self.phi, self.theta, self.psi)
    }

    /// The Euler-angle rates `e' = (0, theta', psi')` (rad/s).
    pub fn euler_rates(&self) -> Vector3<D> {
        Vector3::new(D::zero(), self.theta_rate, self.turn_rate)
    }

    /// The state `x`, its reference derivative `x'` (zero accelerations,
    /// `e' = (0, theta', psi')`) and the input `u`, with `omega = S321(e) e'`
    /// (2.4).
    pub fn state(&self) -> (StateVector<D>, StateVector<D>, InputVector<D>) {
        self.state_with(&EulerTrig::of(&self.euler()))
    }

    /// [`TrimPoint::state`] with the sines and cosines of `phi` and
    /// `theta` supplied (`EulerTrig::of(&self.euler())`).
    #[inline]
    fn state_with(&self, trig: &EulerTrig<D>) -> (StateVector<D>, StateVector<D>, InputVector<D>) {
        self.state_from(trig, &self.velocity())
    }

    /// [`TrimPoint::state_with`] with the body velocity supplied
    /// ([`TrimPoint::velocity`]).
    #[inline]
    fn state_from(
        &self,
        trig: &EulerTrig<D>,
        v: &Vector3<D>,
    ) -> (StateVector<D>, StateVector<D>, InputVector<D>) {
        // omega = S321(e) (0, theta', psi'), (2.4)-(2.5), written out (a
        // nalgebra matrix-vector product of duals is ~20x slower).
        let (sf, cf, st, ct) = (trig.sf, trig.cf, trig.st, trig.ct);
        let (td, pd) = (self.theta_rate, self.turn_rate);
        let c = &self.controls;
        let z = D::zero();
        let x = StateVector::from_column_slice(&[
            v[0],
            v[1],
            v[2],
            -st * pd,
            cf * td + ct * sf * pd,
            ct * cf * pd - sf * td,
            self.phi,
            self.theta,
            self.psi,
        ]);
        let xd = StateVector::from_column_slice(&[z, z, z, z, z, z, z, td, pd]);
        (x, xd, InputVector::new(c[0], c[1], c[2], c[3]))
    }
}

impl TrimPoint<f64> {
    /// Lift every value into the scalar `D` (derivative part zero).
    pub fn lifted<D: Scalar>(&self) -> TrimPoint<D> {
        TrimPoint {
            airspeed: lift(self.airspeed),
            alpha: lift(self.alpha),
            beta: lift(self.beta),
            phi: lift(self.phi),
            theta: lift(self.theta),
            psi: lift(self.psi),
            theta_rate: lift(self.theta_rate),
            turn_rate: lift(self.turn_rate),
            controls: self.controls.map(lift),
        }
    }

    /// A first-order prediction `self + dp * tangent` (for warm starts
    /// along a sweep).
    pub fn predicted(&self, tangent: &TrimTangent, dp: f64) -> TrimPoint {
        let d = &tangent.point;
        let mut p = *self;
        for v in TrimVariable::ALL {
            p.set(v, self.get(v) + dp * d.get(v));
        }
        p
    }
}

/// A quantity of a [`TrimPoint`] that can be an unknown of the trim.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TrimVariable {
    /// Airspeed (m/s).
    Airspeed,
    /// Angle of attack (rad).
    Alpha,
    /// Sideslip (rad).
    Beta,
    /// Bank angle (rad).
    Phi,
    /// Pitch angle (rad).
    Theta,
    /// Euler pitch rate `theta'` (rad/s).
    ThetaRate,
    /// Turn rate `psi'` (rad/s).
    TurnRate,
    /// Throttle (0..1).
    DT,
    /// Elevator (rad).
    De,
    /// Aileron (rad).
    Da,
    /// Rudder (rad).
    Dr,
}

impl TrimVariable {
    /// Every variable.
    pub const ALL: [TrimVariable; 11] = [
        TrimVariable::Airspeed,
        TrimVariable::Alpha,
        TrimVariable::Beta,
        TrimVariable::Phi,
        TrimVariable::Theta,
        TrimVariable::ThetaRate,
        TrimVariable::TurnRate,
        TrimVariable::DT,
        TrimVariable::De,
        TrimVariable::Da,
        TrimVariable::Dr,
    ];

    /// Its name in outputs.
    pub fn name(self) -> &'static str {
        match self {
            TrimVariable::Airspeed => "airspeed",
            TrimVariable::Alpha => "alpha",
            TrimVariable::Beta => "beta",
            TrimVariable::Phi => "phi",
            TrimVariable::Theta => "theta",
            TrimVariable::ThetaRate => "theta_rate",
            TrimVariable::TurnRate => "turn_rate",
            TrimVariable::DT => "dT",
            TrimVariable::De => "de",
            TrimVariable::Da => "da",
            TrimVariable::Dr => "dr",
        }
    }
}

/// An equation of a trim.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Constraint {
    /// A dynamic row of (2.36a-f), scaled to an acceleration: index
    /// [`row::X`] .. [`row::N`] (0 to 5): `U' V' W'` (m/s^2) and `p' q' r'`
    /// (rad/s^2) zero.
    Dynamics(usize),
    /// Climb rate `h' = V sin(gamma)` (m/s), `gamma` of the condition.
    ClimbRate,
    /// Zero lateral load factor (the ball centred): `Y / (m g) = 0`.
    LateralLoadFactor,
}

impl Constraint {
    /// The six dynamic rows.
    pub const DYNAMICS: [Constraint; 6] = [
        Constraint::Dynamics(0),
        Constraint::Dynamics(1),
        Constraint::Dynamics(2),
        Constraint::Dynamics(3),
        Constraint::Dynamics(4),
        Constraint::Dynamics(5),
    ];

    /// Its name in outputs (rows as [`crate::model::equations::row::NAMES`]).
    pub fn name(self) -> &'static str {
        match self {
            Constraint::Dynamics(i) => row::NAMES.get(i).copied().unwrap_or("?"),
            Constraint::ClimbRate => "climb_rate",
            Constraint::LateralLoadFactor => "lateral_load_factor",
        }
    }
}

/// How a turn is specified.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TurnSpec {
    /// Turn rate `psi'` (rad/s), positive to the right.
    TurnRate(f64),
    /// Bank angle `phi` (rad), positive right wing down; the turn rate is an
    /// unknown.
    Bank(f64),
    /// Load factor `n >= 1`, the specific force `|a - g| / g`; a right turn
    /// with `psi' = g sqrt(n^2 - 1) / (V cos(gamma))` (exact for a steady
    /// turn, whatever the sideslip).
    LoadFactor(f64),
}

/// What "coordinated" means in a turn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Coordination {
    /// Zero lateral load factor: no body-axis side force, the ball centred
    /// (bench W3).
    #[default]
    ZeroLateralForce,
    /// Zero sideslip instead.
    ZeroSideslip,
}

/// The maneuver of a [`FlightCondition`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Maneuver {
    /// Straight, wings level, no sideslip; level when `gamma = 0`.
    Straight,
    /// A steady coordinated turn.
    Turn {
        /// Turn rate, bank angle or load factor.
        spec: TurnSpec,
        /// Zero lateral force or zero sideslip.
        coordination: Coordination,
    },
    /// A pull-up (`n > cos(gamma)`) or push-over at normal load factor `n`,
    /// frozen time.
    PullUp {
        /// Normal load factor `n = (q V + g cos(gamma)) / g`.
        load_factor: f64,
    },
    /// Steady-heading sideslip at `beta` (rad).
    Sideslip {
        /// Sideslip `beta` (rad).
        beta: f64,
    },
}

/// A flight condition to trim at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightCondition {
    /// Airspeed `V` (m/s).
    pub airspeed: f64,
    /// Altitude `h` (m), for the ISA density.
    pub altitude: f64,
    /// Flight-path angle `gamma` (rad), positive climbing.
    pub gamma: f64,
    /// The maneuver.
    pub maneuver: Maneuver,
}

impl FlightCondition {
    /// Straight and level flight at airspeed `v` (m/s), altitude `h` (m)
    /// (bench W2).
    pub fn level(v: f64, h: f64) -> Self {
        Self::climb(v, h, 0.0)
    }

    /// Straight climb (`gamma > 0`) or descent at flight-path angle `gamma`
    /// (rad).
    pub fn climb(v: f64, h: f64, gamma: f64) -> Self {
        Self {
            airspeed: v,
            altitude: h,
            gamma,
            maneuver: Maneuver::Straight,
        }
    }

    /// A level coordinated turn (zero lateral force) at turn rate `psi'`
    /// (rad/s) (bench W3).
    pub fn turn_rate(v: f64, h: f64, rate: f64) -> Self {
        Self::turn(v, h, TurnSpec::TurnRate(rate))
    }

    /// A level coordinated turn at bank angle `phi` (rad).
    pub fn bank(v: f64, h: f64, phi: f64) -> Self {
        Self::turn(v, h, TurnSpec::Bank(phi))
    }

    /// A level coordinated right turn at load factor `n`.
    pub fn load_factor(v: f64, h: f64, n: f64) -> Self {
        Self::turn(v, h, TurnSpec::LoadFactor(n))
    }

    fn turn(v: f64, h: f64, spec: TurnSpec) -> Self {
        Self {
            airspeed: v,
            altitude: h,
            gamma: 0.0,
            maneuver: Maneuver::Turn {
                spec,
                coordination: Coordination::ZeroLateralForce,
            },
        }
    }

    /// A pull-up (or push-over, `n < 1`) at normal load factor `n`, wings
    /// level, at the bottom of the manoeuvre (`gamma = 0`).
    pub fn pull_up(v: f64, h: f64, n: f64) -> Self {
        Self {
            airspeed: v,
            altitude: h,
            gamma: 0.0,
            maneuver: Maneuver::PullUp { load_factor: n },
        }
    }

    /// Steady-heading, level sideslip at `beta` (rad).
    pub fn sideslip(v: f64, h: f64, beta: f64) -> Self {
        Self {
            airspeed: v,
            altitude: h,
            gamma: 0.0,
            maneuver: Maneuver::Sideslip { beta },
        }
    }

    /// The same condition at flight-path angle `gamma` (rad).
    pub fn with_gamma(mut self, gamma: f64) -> Self {
        self.gamma = gamma;
        self
    }

    /// For a turn, coordinate by zero sideslip instead of zero lateral force.
    pub fn with_zero_sideslip(mut self) -> Self {
        if let Maneuver::Turn { coordination, .. } = &mut self.maneuver {
            *coordination = Coordination::ZeroSideslip;
        }
        self
    }

    /// Validate the numbers (finite, positive speed, angles within 90 deg,
    /// turn load factor at least 1) and the altitude range.
    pub fn validate(&self) -> Result<()> {
        let bad = |field: &str, value: f64, reason: &str| {
            Err(Error::OutOfRange {
                field: field.into(),
                value,
                reason: reason.into(),
            })
        };
        if !(self.airspeed.is_finite() && self.airspeed > 0.0) {
            return bad(
                "airspeed",
                self.airspeed,
                "must be finite and positive (m/s)",
            );
        }
        atmosphere::check_altitude(self.altitude)?;
        let half_pi = std::f64::consts::FRAC_PI_2;
        if !below(self.gamma.abs(), half_pi) {
            return bad("gamma", self.gamma, "must be within (-pi/2, pi/2) rad");
        }
        match self.maneuver {
            Maneuver::Straight => Ok(()),
            Maneuver::Turn { spec, .. } => match spec {
                TurnSpec::TurnRate(r) if !r.is_finite() => {
                    bad("turn_rate", r, "must be finite (rad/s)")
                }
                TurnSpec::Bank(p) if !below(p.abs(), half_pi) => {
                    bad("bank", p, "must be within (-pi/2, pi/2) rad")
                }
                TurnSpec::LoadFactor(n) if !(n.is_finite() && n >= 1.0) => {
                    bad("load_factor", n, "a turn needs a finite load factor n >= 1")
                }
                _ => Ok(()),
            },
            Maneuver::PullUp { load_factor } if !load_factor.is_finite() => {
                bad("load_factor", load_factor, "must be finite")
            }
            Maneuver::Sideslip { beta } if !below(beta.abs(), half_pi) => {
                bad("beta", beta, "must be within (-pi/2, pi/2) rad")
            }
            _ => Ok(()),
        }
    }
}

/// Options of the solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimOptions {
    /// Most Newton iterations (accepted steps).
    pub max_iterations: usize,
    /// Converged when the largest scaled residual is below this (1e-12).
    pub tolerance: f64,
    /// Converged when the largest step is below this (1e-14), provided the
    /// largest residual is below [`TrimOptions::stall_tolerance`].
    pub step_tolerance: f64,
    /// The largest residual accepted with the step criterion (1e-9);
    /// above it a vanishing step is a failure (a stall), never a result.
    pub stall_tolerance: f64,
    /// Starting values of the unknowns (the fixed quantities come from the
    /// condition). `None` is the bench start (`dT = 0.5`, all else 0, the
    /// [`TrimPoint::default`]) with the coordinated-turn relations for the
    /// turn's unknown angle or rate: `tan(phi) = V psi' cos(gamma) / g` for
    /// a turn given by its rate, `tan(phi) = sqrt(n^2 - 1)` for one given by
    /// its load factor (from `phi = 0` these take one Newton iteration
    /// more in the full form; the reduced form of a zero-lateral-force turn
    /// does not use the start's `phi`), and `psi' = g tan(phi) / V` for one given by its bank. A given
    /// start keeps its own values, except that a zero turn rate of a
    /// bank-given turn becomes `g tan(phi) / V`; `Some(TrimPoint::default())`
    /// is the bench start exactly (benchmark W3 starts there).
    pub start: Option<TrimPoint>,
}

impl Default for TrimOptions {
    fn default() -> Self {
        Self {
            max_iterations: 50,
            tolerance: 1e-12,
            step_tolerance: 1e-14,
            stall_tolerance: 1e-9,
            start: None,
        }
    }
}

/// Why the solver stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Convergence {
    /// The largest scaled residual fell below the tolerance.
    Residual,
    /// The step fell below the step tolerance.
    Step,
}

/// Largest number of residuals a trim reports.
pub const MAX_RESIDUALS: usize = 12;

/// The residual of every equation at a trim, by name, scaled as in the
/// module docs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Residuals {
    names: [&'static str; MAX_RESIDUALS],
    units: [&'static str; MAX_RESIDUALS],
    values: [f64; MAX_RESIDUALS],
    len: usize,
}

impl Residuals {
    fn new() -> Self {
        Self {
            names: [""; MAX_RESIDUALS],
            units: [""; MAX_RESIDUALS],
            values: [0.0; MAX_RESIDUALS],
            len: 0,
        }
    }

    fn push(&mut self, name: &'static str, unit: &'static str, v: f64) {
        if self.len < MAX_RESIDUALS {
            self.names[self.len] = name;
            self.units[self.len] = unit;
            self.values[self.len] = v;
            self.len += 1;
        }
    }

    /// `(name, unit, value)` of each equation: the nine rows of (2.36)
    /// (`X Y Z` as `U' V' W'` in m/s^2, `L M N` as `J^-1` times the moment
    /// rows in rad/s^2, the kinematic rows in rad/s), then the constraints.
    pub fn iter(&self) -> impl Iterator<Item = (&'static str, &'static str, f64)> + '_ {
        (0..self.len).map(|i| (self.names[i], self.units[i], self.values[i]))
    }

    /// The residual of the named equation.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.iter().find(|(n, _, _)| *n == name).map(|(_, _, v)| v)
    }

    /// Number of equations reported.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when nothing is reported.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The largest absolute residual and its equation.
    pub fn max_abs(&self) -> (&'static str, f64) {
        let mut best = ("", 0.0);
        for (n, _, v) in self.iter() {
            if !at_most(v.abs(), best.1) {
                best = (n, v.abs());
            }
        }
        best
    }
}

/// The chapter's reference quantities at a trim (2.37), (2.92), body axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceQuantities {
    /// Reference speed `V0 = |v0|` (m/s).
    pub speed: f64,
    /// `U0` (m/s).
    pub u0: f64,
    /// `V0` side velocity (m/s).
    pub v0: f64,
    /// `W0` (m/s).
    pub w0: f64,
    /// `p0` (rad/s).
    pub p0: f64,
    /// `q0` (rad/s).
    pub q0: f64,
    /// `r0` (rad/s).
    pub r0: f64,
    /// `phi0` (rad).
    pub phi0: f64,
    /// `theta0` (rad).
    pub theta0: f64,
}

/// A trimmed flight condition.
#[derive(Debug, Clone, PartialEq)]
pub struct TrimResult {
    /// The condition (`None` for a [`GeneralTrim`]).
    pub condition: Option<FlightCondition>,
    /// Altitude (m).
    pub altitude: f64,
    /// Air density there (kg/m^3).
    pub rho: f64,
    /// Flight-path angle of the condition (rad).
    pub gamma: f64,
    /// The trimmed state `x = (U, V, W, p, q, r, phi, theta, psi)`.
    pub state: StateVector<f64>,
    /// The reference derivative `x0'` (zero accelerations, `e' = (0,
    /// theta', psi')`), equal to [`crate::analysis::linearize::reference_xdot`] of
    /// the state up to rounding (that recomputes `e'` from the body rates).
    pub xdot: StateVector<f64>,
    /// The trimmed controls `(dT, de, da, dr)`.
    pub controls: InputVector<f64>,
    /// Angle of attack (rad).
    pub alpha: f64,
    /// Sideslip (rad).
    pub beta: f64,
    /// Airspeed (m/s).
    pub airspeed: f64,
    /// Every trim quantity.
    pub point: TrimPoint,
    /// The residual of each equation.
    pub residual: Residuals,
    /// The largest absolute residual.
    pub max_residual: f64,
    /// Newton iterations made, chord steps (which reuse the last Jacobian)
    /// included.
    pub iterations: usize,
    /// Why it stopped.
    pub converged_by: Convergence,
    /// Which controls sit at a limit (order `dT de da dr`).
    pub at_limit: [bool; N_CONTROLS],
    /// The chapter's reference quantities.
    pub reference: ReferenceQuantities,
    /// False for a frozen-time reference (`theta' != 0`: pull-up, push-over),
    /// whose `x0'` is not zero in `theta` and which is not an equilibrium.
    pub steady: bool,
    /// Notes on one-sided derivatives at this point (table breakpoints, the
    /// tropopause kink, clamped tables); empty when all are two-sided.
    pub one_sided: Vec<String>,
}

impl TrimResult {
    /// Names of the controls at a limit.
    pub fn controls_at_limit(&self) -> Vec<&'static str> {
        (0..N_CONTROLS)
            .filter(|&i| self.at_limit[i])
            .map(|i| crate::model::equations::input::NAMES[i])
            .collect()
    }

    /// The chapter's [`Reference`] of this trim (speed, angles, rates,
    /// density, `g`).
    pub fn chapter_reference(&self, g: f64) -> Reference {
        let s = &self.state;
        Reference {
            speed: self.airspeed,
            alpha: self.alpha,
            beta: self.beta,
            phi: s[6],
            theta: s[7],
            psi: s[8],
            p: s[3],
            q: s[4],
            r: s[5],
            rho: self.rho,
            g,
        }
    }

    /// The full 9-state linearization `M, K, U, A, B` at this trim, with
    /// `x0'` of [`crate::analysis::linearize::reference_xdot`].
    pub fn linearize<A: AeroModel>(
        &self,
        ac: &NonlinearAircraft<A>,
    ) -> Result<Linearization<N_STATES, N_CONTROLS>> {
        linearize_aircraft(&ac.at_density(self.rho), &self.state, &self.controls)
    }
}

/// A trim in general form: the user names the free variables and as many
/// constraints; every other quantity of `point` is held fixed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneralTrim<const N: usize> {
    /// Altitude (m).
    pub altitude: f64,
    /// Flight-path angle `gamma` (rad) of [`Constraint::ClimbRate`].
    pub gamma: f64,
    /// Fixed values, and the starting values of the free variables.
    pub point: TrimPoint,
    /// The unknowns.
    pub free: [TrimVariable; N],
    /// The equations, as many as unknowns.
    pub constraints: [Constraint; N],
}

/// A parameter of the condition for [`tangent`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Parameter {
    /// Airspeed (m/s).
    Speed,
    /// Altitude (m), through the density.
    Altitude,
    /// Flight-path angle (rad).
    Gamma,
    /// Turn rate `psi'` (rad/s), when given.
    TurnRate,
    /// Bank angle (rad), when given.
    Bank,
    /// Load factor of a turn or pull-up, when given.
    LoadFactor,
    /// Sideslip (rad), when given.
    Sideslip,
}

/// The derivative of a trim with respect to one [`Parameter`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimTangent {
    /// The parameter.
    pub parameter: Parameter,
    /// Derivative of every trim quantity (units of the quantity per unit of
    /// the parameter).
    pub point: TrimPoint,
    /// Derivative of the state `x`.
    pub state: StateVector<f64>,
    /// Derivative of the controls.
    pub controls: InputVector<f64>,
}

// ---------------------------------------------------------------------------
// The problem

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Rule {
    None,
    TurnFromLoadFactor,
    PullUpFromLoadFactor,
}

#[derive(Debug, Clone, Copy)]
struct Setup<const N: usize> {
    free: [TrimVariable; N],
    eqs: [Constraint; N],
    theta_from_gamma: bool,
    /// `phi` and `theta` from the coordination and climb-rate constraints
    /// in closed form ([`coordinated_turn_attitude`]) instead of being
    /// unknowns: the reduced form of a coordinated turn of given rate.
    turn_attitude: bool,
    rule: Rule,
}

/// The parameters of the equations: the base point (fixed values) and the
/// condition's numbers, in the scalar `D`.
#[derive(Debug, Clone, Copy)]
struct Params<D> {
    base: TrimPoint<D>,
    speed: D,
    gamma: D,
    load_factor: D,
    rho: D,
}

impl Params<f64> {
    fn lifted<D: Scalar>(&self) -> Params<D> {
        Params {
            base: self.base.lifted(),
            speed: lift(self.speed),
            gamma: lift(self.gamma),
            load_factor: lift(self.load_factor),
            rho: lift(self.rho),
        }
    }
}

/// Row scaling to accelerations: `1/m` on the force rows, `J^-1` on the
/// moment rows.
#[derive(Debug, Clone, Copy)]
struct RowScale {
    inv_m: f64,
    jinv: Matrix3<f64>,
}

impl RowScale {
    fn of(mass: &crate::model::rigid_body::MassProperties) -> Result<Self> {
        let jinv = mass
            .inertia()
            .try_inverse()
            .ok_or_else(|| Error::InvalidParameter {
                field: "Jx".into(),
                reason: "inertia tensor is singular".into(),
            })?;
        Ok(Self {
            inv_m: 1.0 / mass.m,
            jinv,
        })
    }

    #[inline(always)]
    fn apply<D: Scalar>(&self, f: &StateVector<D>) -> StateVector<D> {
        let mut s = *f;
        for i in 0..3 {
            s[i] = f[i] * self.inv_m;
        }
        for i in 0..3 {
            s[3 + i] =
                f[3] * self.jinv[(i, 0)] + f[4] * self.jinv[(i, 1)] + f[5] * self.jinv[(i, 2)];
        }
        s
    }
}

#[inline(always)]
fn point_of<D: Scalar, const N: usize>(
    setup: &Setup<N>,
    par: &Params<D>,
    g: f64,
    z: &SVector<D, N>,
) -> TrimPoint<D> {
    point_with_trig(setup, par, g, z).0
}

/// [`point_of`] with the sines and cosines of the point's `phi`, `theta`
/// and its body velocity (each computed once: the reduced turn's
/// attitude comes with its sines and cosines).
#[inline(always)]
fn point_with_trig<D: Scalar, const N: usize>(
    setup: &Setup<N>,
    par: &Params<D>,
    g: f64,
    z: &SVector<D, N>,
) -> (TrimPoint<D>, EulerTrig<D>, Vector3<D>) {
    let mut p = par.base;
    p.airspeed = par.speed;
    match setup.rule {
        Rule::None => {}
        Rule::TurnFromLoadFactor => {
            p.turn_rate = turn_rate_of_load_factor(par, g);
        }
        Rule::PullUpFromLoadFactor => {
            p.theta_rate = (par.load_factor - par.gamma.cos()) * g / par.speed;
        }
    }
    for i in 0..N {
        p.set(setup.free[i], z[i]);
    }
    if setup.theta_from_gamma {
        p.theta = p.alpha + par.gamma;
    }
    let (sa, ca) = sin_cos(p.alpha);
    let (sb, cb) = sin_cos(p.beta);
    let velocity = body_velocity(p.airspeed, sa, ca, sb, cb);
    let trig = if setup.turn_attitude {
        let gg = p.turn_rate * p.airspeed * (1.0 / g);
        let t = turn_attitude_trig(sa, ca, sb, cb, sin_cos(par.gamma).0, gg);
        (p.phi, p.theta) = (t.phi, t.theta);
        t.trig
    } else {
        EulerTrig::of(&p.euler())
    };
    (p, trig, velocity)
}

/// The bank and pitch angles `(phi, theta)` (rad) of a steady coordinated
/// turn at turn rate `psi'` (rad/s), flight-path angle `gamma` (rad) and
/// airspeed `V` (m/s), given the aerodynamic angles `alpha`, `beta` (rad)
/// and gravity `g` (m/s^2): the two kinematic constraints of the turn
/// solved in closed form, generic over the scalar.
///
/// The constraints are those of [`Constraint::LateralLoadFactor`] and
/// [`Constraint::ClimbRate`] with the body rates of the turn (`p = -psi'
/// sin(theta)`, `r = psi' cos(theta) cos(phi)`, from (2.4)) and `V' = 0`:
/// `r U - p W = g cos(theta) sin(phi)` and `U sin(theta) - (V sin(phi) + W
/// cos(phi)) cos(theta) = V_a sin(gamma)`, with the body velocity of
/// `alpha`, `beta`. Their solution is the turn-coordination and rate-of-climb
/// constraint of Stevens and Lewis (*Aircraft Control and Simulation*,
/// section 3.6; also de Marco, Duke and Berndt, "A General Solution to the
/// Aircraft Trim Problem", AIAA 2007-6703): with `G = psi' V / g`,
///
/// * `tan(phi) = G cos(beta) / cos(alpha) ((a - b^2) + b tan(alpha)
///   sqrt(c (1 - b^2) + G^2 sin^2(beta))) / (a^2 - b^2 (1 + c tan^2(alpha)))`,
///   `a = 1 - G tan(alpha) sin(beta)`, `b = sin(gamma) / cos(beta)`, `c = 1 +
///   G^2 cos^2(beta)`;
/// * `tan(theta) = (A B + sin(gamma) sqrt(A^2 - sin^2(gamma) + B^2)) / (A^2 -
///   sin^2(gamma))`, `A = cos(alpha) cos(beta)`, `B = sin(phi) sin(beta) +
///   cos(phi) sin(alpha) cos(beta)`.
///
/// `phi` is the principal branch of its tangent, `|phi| < 90 deg` (by
/// `atan2` with a non-negative second argument: the tangent alone does not
/// fix the half turn, and only this branch satisfies the constraints).
/// `theta` is `atan2` of its numerator and denominator as written, which
/// solves the climb constraint on either side of 90 deg: a climb so steep
/// that `A^2 < sin^2(gamma)` has `|theta| > 90 deg`, as the full form would
/// find it. Where no attitude satisfies the constraints the square roots
/// give NaN or the angles miss the constraints; a trim then refuses them
/// (its residuals include both constraints) and tries the full form. Where
/// there are two (steep dives in tight turns) this gives one of them.
/// Checked by substitution into both constraints, and against a 2D Newton
/// on the constraints themselves at 3000 random points with `|gamma|` up
/// to 51 deg and up to 7 g (unit tests). In steeper dives the `+` root of
/// the `theta` formula can belong to the other root of the `phi` quadratic
/// (one sample in 3000 with `|gamma|` up to 69 deg: a 67 deg dive at `alpha
/// = -20 deg`, `beta = 15 deg`); the trim then falls back to the full form.
pub fn coordinated_turn_attitude<D: Scalar>(
    alpha: D,
    beta: D,
    gamma: D,
    airspeed: D,
    turn_rate: D,
    g: f64,
) -> (D, D) {
    let (sa, ca) = sin_cos(alpha);
    let (sb, cb) = sin_cos(beta);
    let t = turn_attitude_trig(
        sa,
        ca,
        sb,
        cb,
        sin_cos(gamma).0,
        turn_rate * airspeed * (1.0 / g),
    );
    (t.phi, t.theta)
}

/// The body velocity `(U, V, W) = V (cos(alpha) cos(beta), sin(beta),
/// sin(alpha) cos(beta))` (m/s) from the airspeed `v` and the sines and
/// cosines of `alpha` and `beta`.
#[inline(always)]
fn body_velocity<D: Scalar>(v: D, sa: D, ca: D, sb: D, cb: D) -> Vector3<D> {
    Vector3::new(v * ca * cb, v * sb, v * sa * cb)
}

/// The turn rate `psi' = sqrt(n^2 - 1) g / (V cos(gamma))` (rad/s) of a
/// level or climbing turn at load factor `n` ([`Rule::TurnFromLoadFactor`]).
#[inline]
fn turn_rate_of_load_factor<D: Scalar>(par: &Params<D>, g: f64) -> D {
    let n = par.load_factor;
    (n * n - 1.0).sqrt() * g / (par.speed * par.gamma.cos())
}

/// [`coordinated_turn_attitude`] from the sines and cosines of `alpha` and
/// `beta`, `sin(gamma)` and `G = psi' V / g`, with the sines and cosines of
/// the angles it gives: `sin(phi) = n / sqrt(n^2 + d^2)`, `cos(phi) = d /
/// sqrt(n^2 + d^2)` for `phi = atan2(n, d)` (likewise `theta`), equal to
/// `sin_cos(phi)` to rounding and without the library calls.
#[inline(always)]
fn turn_attitude_trig<D: Scalar>(sa: D, ca: D, sb: D, cb: D, sg: D, gg: D) -> TurnAttitude<D> {
    let ta = sa / ca;
    let a = D::one() - gg * ta * sb;
    let b = sg / cb;
    let c = D::one() + gg * gg * cb * cb;
    let b2 = b * b;
    let root = (c * (D::one() - b2) + gg * gg * sb * sb).sqrt();
    let num = gg * cb * ((a - b2) + b * ta * root);
    let den = ca * (a * a - b2 * (D::one() + c * ta * ta));
    // the principal branch of the tangent, `|phi| < 90 deg` (a negative
    // `den` would put `atan2` a half turn away, where the constraints do not
    // hold)
    let (num, den) = if den.re() < 0.0 {
        (-num, -den)
    } else {
        (num, den)
    };
    let inv = (num * num + den * den).sqrt().recip();
    let (sf, cf) = (num * inv, den * inv);
    let aa = ca * cb;
    let bb = sf * sb + cf * sa * cb;
    let sg2 = sg * sg;
    let tn = aa * bb + sg * (aa * aa - sg2 + bb * bb).sqrt();
    let td = aa * aa - sg2;
    let tinv = (tn * tn + td * td).sqrt().recip();
    TurnAttitude {
        phi: crate::model::scalar::atan2(num, den),
        theta: crate::model::scalar::atan2(tn, td),
        trig: EulerTrig {
            sf,
            cf,
            st: tn * tinv,
            ct: td * tinv,
        },
    }
}

/// The attitude of a coordinated turn ([`turn_attitude_trig`]).
struct TurnAttitude<D> {
    phi: D,
    theta: D,
    trig: EulerTrig<D>,
}

/// Climb rate `h' = U sin(theta) - V sin(phi) cos(theta) - W cos(phi)
/// cos(theta)` (m/s) of a state.
pub fn climb_rate<D: Scalar>(x: &StateVector<D>) -> D {
    climb_rate_trig(x, &EulerTrig::of(&Vector3::new(x[6], x[7], x[8])))
}

/// [`climb_rate`] with the sines and cosines of the state's `phi`, `theta`.
#[inline]
fn climb_rate_trig<D: Scalar>(x: &StateVector<D>, t: &EulerTrig<D>) -> D {
    x[0] * t.st - x[1] * t.sf * t.ct - x[2] * t.cf * t.ct
}

/// Lateral load factor from the kinematics, `n_y = (V' + r U - p W) / g -
/// cos(theta) sin(phi)`: the body-y specific force over `g`.
fn lateral_load<D: Scalar>(x: &StateVector<D>, xd: &StateVector<D>, g: f64, t: &EulerTrig<D>) -> D {
    (xd[1] + x[5] * x[0] - x[3] * x[2]) * (1.0 / g) - t.ct * t.sf
}

/// `Y / (m g)` from the scaled residual rows `f` without another
/// evaluation of the model: the body-y row is `f_y = V' + r U - p W - g
/// cos(theta) sin(phi) - Y / m`, so `Y / (m g)` is the kinematic lateral
/// load factor minus `f_y / g` (equal up to rounding).
fn side_load_from_row(
    x: &StateVector<f64>,
    xd: &StateVector<f64>,
    g: f64,
    t: &EulerTrig<f64>,
    f: &StateVector<f64>,
) -> f64 {
    lateral_load(x, xd, g, t) - f[row::Y] / g
}

#[inline(always)]
fn equations<D: Scalar, A: AeroModel, const N: usize>(
    ac: &RigidAircraft<&A>,
    sc: &RowScale,
    setup: &Setup<N>,
    par: &Params<D>,
    z: &SVector<D, N>,
) -> SVector<D, N> {
    equations_and_rows(ac, sc, setup, par, z).0
}

/// One evaluation of the trim equations, kept for the report of a
/// converged trim: the trim point, the state, its derivative and the
/// controls it was built from, the sines and cosines of its attitude, and
/// the nine scaled rows of the residual.
#[derive(Clone, Copy)]
struct Evaluated<D> {
    point: TrimPoint<D>,
    x: StateVector<D>,
    xd: StateVector<D>,
    u: InputVector<D>,
    trig: EulerTrig<D>,
    rows: StateVector<D>,
}

/// The trim equations at `z` and what they were computed from (reused for
/// the report of a converged trim).
#[inline(always)]
fn equations_and_rows<D: Scalar, A: AeroModel, const N: usize>(
    ac: &RigidAircraft<&A>,
    sc: &RowScale,
    setup: &Setup<N>,
    par: &Params<D>,
    z: &SVector<D, N>,
) -> (SVector<D, N>, Evaluated<D>) {
    // sines and cosines of phi and theta once, for the state, the residual
    // and the climb and lateral-load constraints
    let (p, trig, v) = point_with_trig(setup, par, ac.g, z);
    let (x, xd, u) = p.state_from(&trig, &v);
    let j = ac.mass.inertia().map(lift::<D>);
    let f = residual_with_trig(
        lift(ac.mass.m),
        &j,
        lift(ac.mass.m * ac.g),
        par.rho,
        |air| ac.aero.actions(air),
        &xd,
        &x,
        &u,
        &trig,
    );
    let f = sc.apply(&f);
    let mut out = SVector::<D, N>::zeros();
    for k in 0..N {
        out[k] = match setup.eqs[k] {
            Constraint::Dynamics(i) => f[i],
            // (`sin_cos` skips the library call at gamma = 0, bit-identical)
            Constraint::ClimbRate => climb_rate_trig(&x, &trig) - p.airspeed * sin_cos(par.gamma).0,
            Constraint::LateralLoadFactor => lateral_load(&x, &xd, ac.g, &trig),
        };
    }
    (
        out,
        Evaluated {
            point: p,
            x,
            xd,
            u,
            trig,
            rows: f,
        },
    )
}

/// `a < b`, false when either is NaN.
#[inline(always)]
fn below(a: f64, b: f64) -> bool {
    a < b
}

/// `a <= b`, false when either is NaN.
#[inline(always)]
fn at_most(a: f64, b: f64) -> bool {
    a <= b
}

/// Solve `a x = b` by Gaussian elimination with partial pivoting, on the
/// stack; `None` when a pivot is below `1e-14` of the largest entry (or not
/// finite).
fn solve_linear<const N: usize>(
    a: SMatrix<f64, N, N>,
    b: SVector<f64, N>,
) -> Option<SVector<f64, N>> {
    if N <= ROW_WIDTH {
        solve_keeping(&a, &b, &mut Factors::<N, ROW_WIDTH>::new())
    } else {
        solve_keeping(&a, &b, &mut Factors::<N, N>::new())
    }
}

/// The row length of the eliminations of up to this many unknowns (rows
/// padded with zeros): rows of 8 `f64` are two whole 256-bit vectors. With
/// rows of 6 (the reduced turn) every row exchange was copied through
/// overlapping 32- and 16-byte moves whose reloads could not be forwarded
/// from the store buffer: a quarter of the elimination's time.
const ROW_WIDTH: usize = 8;

/// The factors of a Newton matrix kept for more right-hand sides (the
/// chord steps): for 3 unknowns its closed-form inverse ([`Inverse3`]),
/// otherwise the factors of [`solve_keeping`]'s elimination.
///
/// `W` is the length of the stored rows, `W >= N` (the columns from `N` on
/// are zero padding, see [`ROW_WIDTH`]).
struct Factors<const N: usize, const W: usize> {
    /// `N == 3`: the closed-form inverse, when `closed3` (else the 3x3
    /// was eliminated like the others: see [`solve_keeping`]).
    a3: Inverse3,
    closed3: bool,
    /// The eliminated rows in pivot order: row `k` holds the (scaled) upper
    /// factor from column `k` on; the entries left of it are dead.
    m: [[f64; W]; N],
    /// `l[i][k]`: the multiplier of row `k` that pivot `k` subtracted from
    /// row `i` (pivot order; `w_k m_ik`, see [`eliminate`]); swapped with
    /// its row.
    l: [[f64; W]; N],
    /// The factor each row below pivot `k` was multiplied by (`w_k p_k`,
    /// or 1 in the dividing form).
    piv: [f64; N],
    /// `1 / m[k][k]`.
    inv: [f64; N],
    /// `perm[k]`: the original row of pivot row `k`.
    perm: [usize; N],
}

impl<const N: usize, const W: usize> Factors<N, W> {
    fn new() -> Self {
        Self {
            a3: Inverse3 {
                adj: [[0.0; 3]; 3],
                inv_det: 0.0,
            },
            closed3: false,
            m: [[0.0; W]; N],
            l: [[0.0; W]; N],
            piv: [0.0; N],
            inv: [0.0; N],
            perm: [0; N],
        }
    }

    /// Solve `a x = b` with the factors of the last [`solve_keeping`],
    /// which must have succeeded (a failed one leaves them partly
    /// overwritten).
    fn solve(&self, b: &SVector<f64, N>) -> Option<SVector<f64, N>> {
        if N == 3 && self.closed3 {
            let x = self.a3.apply(&[b[0], b[1], b[2]]);
            return Some(SVector::from_fn(|i, _| x[i]));
        }
        // the row operations of the elimination on b
        let mut y = [0.0f64; N];
        for (yk, &r) in y.iter_mut().zip(self.perm.iter()) {
            *yk = b[r];
        }
        for k in 0..N {
            let (yk, p) = (y[k], self.piv[k]);
            for (yi, li) in y[k + 1..].iter_mut().zip(self.l[k + 1..].iter()) {
                *yi = p * *yi - li[k] * yk;
            }
        }
        Some(SVector::from_column_slice(&back_substitute(
            &self.m, &self.inv, &y,
        )))
    }
}

/// Back substitution through the eliminated rows (pivot order), by
/// columns: `out[k] = r[k] / m[k][k]`, then column `k` leaves the rows
/// above (whole columns, a constant trip count).
#[inline(always)]
fn back_substitute<const N: usize, const W: usize>(
    m: &[[f64; W]; N],
    inv: &[f64; N],
    y: &[f64; N],
) -> [f64; N] {
    let mut out = [0.0f64; N];
    let mut r = *y;
    for k in (0..N).rev() {
        let o = r[k] * inv[k];
        out[k] = o;
        for (ri, mi) in r.iter_mut().zip(m.iter()) {
            *ri -= mi[k] * o;
        }
    }
    out
}

/// [`solve_linear`], with the factors in `keep` for [`Factors::solve`]
/// (the elimination works in `keep` itself: valid after a successful solve,
/// overwritten by every call).
fn solve_keeping<const N: usize, const W: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SVector<f64, N>,
    keep: &mut Factors<N, W>,
) -> Option<SVector<f64, N>> {
    if N == 3 {
        // closed form; a nearly singular matrix is refused here, one whose
        // products leave the range goes to the elimination below (whose
        // pivot test is weaker than Hadamard's bound: it would accept
        // matrices the closed form refuses as singular)
        keep.closed3 = false;
        match Inverse3::of(&a.fixed_view::<3, 3>(0, 0).into_owned()) {
            Ok(inv) => {
                keep.a3 = inv;
                keep.closed3 = true;
                let x = inv.apply(&[b[0], b[1], b[2]]);
                return Some(SVector::from_fn(|i, _| x[i]));
            }
            Err(Refused3::Singular) => return None,
            Err(Refused3::OutOfRange) => {}
        }
    }
    // a NaN or an infinity refuses the system outright
    if !all_finite(a.as_slice()) {
        return None;
    }
    let amax = load_rows(a, &mut keep.m);
    if amax == 0.0 {
        return None;
    }
    // the fast form first; the dividing one when the common factor of the
    // rows leaves the normal range (matrices with entries or pivot
    // products beyond about 1e+-300: never a trim's Jacobian)
    match eliminate::<N, W, false>(b, amax, keep) {
        Eliminated::Solved(x) => Some(x),
        Eliminated::Singular => None,
        Eliminated::OutOfRange => {
            load_rows(a, &mut keep.m);
            eliminate_dividing(b, amax, keep)
        }
    }
}

/// `a` into the rows `m` (row-major: plain arrays index without nalgebra's
/// (row, column) overhead; the columns from `N` on zero), and its largest
/// `|a_ij|`, as `N` independent row maxima (one serial chain of `N^2`
/// `max` was a fifth of the solve).
#[inline(always)]
fn load_rows<const N: usize, const W: usize>(a: &SMatrix<f64, N, N>, m: &mut [[f64; W]; N]) -> f64 {
    debug_assert!(W >= N, "rows of {W} for {N} unknowns");
    let s = a.as_slice();
    let mut rowmax = [0.0f64; N];
    for (i, row) in m.iter_mut().enumerate() {
        row[N..].fill(0.0);
        for j in 0..N {
            let v = s[j * N + i];
            row[j] = v;
            let av = v.abs();
            rowmax[i] = if av > rowmax[i] { av } else { rowmax[i] };
        }
    }
    rowmax
        .iter()
        .fold(0.0f64, |acc, &v| if v > acc { v } else { acc })
}

/// [`eliminate`] in the dividing form, out of line (it is the rare path).
#[cold]
#[inline(never)]
fn eliminate_dividing<const N: usize, const W: usize>(
    b: &SVector<f64, N>,
    amax: f64,
    keep: &mut Factors<N, W>,
) -> Option<SVector<f64, N>> {
    match eliminate::<N, W, true>(b, amax, keep) {
        Eliminated::Solved(x) => Some(x),
        _ => None,
    }
}

/// The outcome of [`eliminate`].
enum Eliminated<const N: usize> {
    Solved(SVector<f64, N>),
    /// A pivot at or below `1e-14` of the largest entry (relative), or not
    /// finite in the dividing form.
    Singular,
    /// The scaled form's common factor, a pivot or the solution left the
    /// range of normal, finite numbers (the dividing form is then used).
    OutOfRange,
}

/// Gaussian elimination with partial pivoting of the row-major rows
/// `keep.m` (`amax` their largest `|m_ij|`), in place in `keep`, with `b`
/// as it goes, then back substitution; `keep` then holds the factors (when
/// the result is [`Eliminated::Solved`]). Rows are swapped in place and every
/// update runs over whole rows (a constant trip count: one vector
/// operation per row); the entries left of the pivot column are dead.
///
/// `DIVIDE = false`, the fast form, has no division on the chain from one
/// pivot to the next (a division was its longest latency). The remaining
/// rows carry a common factor `c` against the usual Schur complement (1 at
/// first). With `w_k` the power of two with `w_k |c|` in `[1, 2)` (exact to
/// apply, from the exponent bits, and known before the pivot is), pivot
/// `p_k` turns every row below into `(w_k p_k) row_i - (w_k m_ik) row_k`,
/// which is `w_k c p_k` times the usual update: the new factor, which so
/// grows like the product of the true pivots (a partial determinant) and
/// never squares from one pivot to the next. Being common to all remaining
/// rows, it changes neither the pivot choice nor the solution (a row's
/// scale does not matter), as long as it stays a normal number: otherwise
/// [`Eliminated::OutOfRange`]. `DIVIDE = true` is the usual form (`p_k`
/// divides, `c = 1`), scale-invariant. The pivot test is relative in both,
/// `|p_k| > 1e-14 max|a_ij| |c|`.
#[inline]
fn eliminate<const N: usize, const W: usize, const DIVIDE: bool>(
    b: &SVector<f64, N>,
    amax: f64,
    keep: &mut Factors<N, W>,
) -> Eliminated<N> {
    let Factors {
        m,
        l,
        piv,
        inv,
        perm,
        ..
    } = keep;
    let range = if DIVIDE {
        Eliminated::Singular
    } else {
        Eliminated::OutOfRange
    };
    let mut x = [0.0f64; N];
    x.copy_from_slice(b.as_slice());
    for (k, p) in perm.iter_mut().enumerate() {
        *p = k;
    }
    // the factor common to the remaining rows
    let mut c = 1.0f64;
    // the pivot tests, gathered without branching and read at the end (a
    // singular or out-of-range system runs on to the end, harmlessly)
    let (mut singular, mut in_range) = (false, true);
    for k in 0..N {
        let mut p = k;
        let mut pv = m[k][k].abs();
        for (i, row) in m.iter().enumerate().skip(k + 1) {
            let v = row[k].abs();
            if v > pv {
                p = i;
                pv = v;
            }
        }
        in_range &= pv.is_finite();
        singular |= !below(1e-14 * amax * c.abs(), pv);
        if p != k {
            m.swap(k, p);
            l.swap(k, p);
            x.swap(k, p);
            perm.swap(k, p);
        }
        let (ak, wk) = if DIVIDE {
            (1.0, 1.0 / m[k][k])
        } else {
            // `w_k`, from the factor before this pivot (known early, so
            // off the chain)
            let wk = pow2_recip(c);
            let ak = m[k][k] * wk;
            c = (wk * c) * m[k][k];
            in_range &= c.is_normal();
            (ak, wk)
        };
        piv[k] = ak;
        let (rk, xk) = (m[k], x[k]);
        for i in k + 1..N {
            let mik = m[i][k] * wk;
            l[i][k] = mik;
            for (mij, rkj) in m[i].iter_mut().zip(rk.iter()) {
                *mij = ak * *mij - mik * rkj;
            }
            x[i] = ak * x[i] - mik * xk;
        }
    }
    if !in_range {
        return range;
    }
    if singular {
        return Eliminated::Singular;
    }
    for (k, (v, row)) in inv.iter_mut().zip(m.iter()).enumerate() {
        *v = 1.0 / row[k];
    }
    let out = back_substitute(m, inv, &x);
    if !all_finite(&out) || !all_finite(inv) {
        return range;
    }
    Eliminated::Solved(SVector::from_column_slice(&out))
}

/// `2^-e` for `|p| = 1.f 2^e`: the power of two with `2^-e |p|` in `[1,
/// 2)`, from the exponent bits (exact, and no division). Meant for normal
/// `p` (the elimination checks that its factor is); 0 when `|p| >=
/// 2^1023` or `p` is not finite.
#[inline(always)]
fn pow2_recip(p: f64) -> f64 {
    let e = (p.to_bits() >> 52) & 0x7ff;
    f64::from_bits(2046u64.saturating_sub(e) << 52)
}

/// Why [`Inverse3::of`] refused a matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Refused3 {
    /// Nearly singular by Hadamard's bound: no solution is returned.
    Singular,
    /// The closed form's products leave the normal range (or an entry is
    /// not finite): the elimination decides.
    OutOfRange,
}

/// A 3x3 matrix inverted in closed form, `a^-1 = adj(a) / det(a)`: the
/// adjugate (row `i` gives `x_i`) and `1 / det(a)`.
#[derive(Clone, Copy)]
struct Inverse3 {
    adj: [[f64; 3]; 3],
    inv_det: f64,
}

impl Inverse3 {
    /// The closed-form inverse of `a` (the level trims have three unknowns:
    /// about a third of the time of the elimination, whose pivot searches
    /// are one long dependency chain). Refused as [`Refused3::Singular`]
    /// when `|det a|` is below `1e-14` of the product of the row norms
    /// (Hadamard's bound, so the test does not depend on the scaling of the
    /// rows), and as [`Refused3::OutOfRange`] when that bound or the
    /// determinant is not a normal number (entries so large or small that
    /// the products of three leave the range, a zero row, a non-finite
    /// entry). The bound is compared squared (`1e-28 prod |a_i|^2 <
    /// det^2`, no square roots) while that product is well inside the
    /// range, else with the norms themselves.
    #[inline]
    fn of(a: &Matrix3<f64>) -> std::result::Result<Self, Refused3> {
        let m = |i: usize, j: usize| a[(i, j)];
        // cofactors
        let c00 = m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1);
        let c01 = m(1, 2) * m(2, 0) - m(1, 0) * m(2, 2);
        let c02 = m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0);
        let c10 = m(0, 2) * m(2, 1) - m(0, 1) * m(2, 2);
        let c11 = m(0, 0) * m(2, 2) - m(0, 2) * m(2, 0);
        let c12 = m(0, 1) * m(2, 0) - m(0, 0) * m(2, 1);
        let c20 = m(0, 1) * m(1, 2) - m(0, 2) * m(1, 1);
        let c21 = m(0, 2) * m(1, 0) - m(0, 0) * m(1, 2);
        let c22 = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0);
        let det = m(0, 0) * c00 + m(0, 1) * c01 + m(0, 2) * c02;
        let row2 = |i: usize| m(i, 0) * m(i, 0) + m(i, 1) * m(i, 1) + m(i, 2) * m(i, 2);
        let bound2 = row2(0) * row2(1) * row2(2);
        let regular = if bound2.is_normal() && bound2 > 1e-250 && bound2 < 1e250 {
            // (then |det| <= sqrt(bound2): det^2 cannot overflow)
            below(1e-28 * bound2, det * det)
        } else {
            let bound = row2(0).sqrt() * row2(1).sqrt() * row2(2).sqrt();
            if !(bound.is_normal() && det.is_finite() && (det == 0.0 || det.is_normal())) {
                return Err(Refused3::OutOfRange);
            }
            below(1e-14 * bound, det.abs())
        };
        if !regular {
            return Err(Refused3::Singular);
        }
        Ok(Self {
            adj: [[c00, c10, c20], [c01, c11, c21], [c02, c12, c22]],
            inv_det: 1.0 / det,
        })
    }

    /// `a^-1 b`, as `adj(a) b` times `1 / det(a)`.
    #[inline]
    fn apply(&self, b: &[f64; 3]) -> [f64; 3] {
        let r = |i: usize| {
            let a = &self.adj[i];
            (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) * self.inv_det
        };
        [r(0), r(1), r(2)]
    }
}

fn max_abs<const N: usize>(v: &SVector<f64, N>) -> f64 {
    v.iter().fold(0.0f64, |m, x| {
        if x.abs() > m || x.is_nan() {
            x.abs()
        } else {
            m
        }
    })
}

fn worst<const N: usize>(setup: &Setup<N>, f: &SVector<f64, N>) -> String {
    let mut k = 0;
    for i in 0..N {
        if !at_most(f[i].abs(), f[k].abs()) {
            k = i;
        }
    }
    if N == 0 {
        return String::new();
    }
    setup.eqs[k].name().to_string()
}

struct Solved<const N: usize> {
    z: SVector<f64, N>,
    iterations: usize,
    by: Convergence,
    /// The last evaluation when it was the real one at `z` (so the report
    /// need not build the state and evaluate the residual again).
    last: Option<Evaluated<f64>>,
}

/// Whether the Newton iteration for `n` unknowns uses [`Jet64`] rather
/// than `DualSVec64`. Measured on the trainer: with 3 unknowns (the level
/// trims) the jet halves the trim time (padded or not: see
/// [`PAD_3_UNKNOWNS`]); with 6 (the reduced coordinated
/// turn) the turn takes 1.6 us with the jet against 2.7 us with
/// `DualSVec64<6>` (2.4 us with a `DualSVec64<8>`, 2.1 us with a
/// `Jet64<8>` and 2.06 us with a `Jet64<7>`, each seeded in its first six
/// directions; on the AVX2 machine of the seventh session a `Jet64<8>`
/// took W3 from 2.4 to 3.0 us); with 8 (the full turn) the jet is about
/// 15 % slower. Sizes not measured (general trims of 4, 5 or 7 unknowns)
/// keep `DualSVec64`.
const fn uses_jet(n: usize) -> bool {
    n <= 3 || n == 6
}

/// Whether the jet of 3 unknowns is padded to a `Jet64<4>` (its partials
/// one 256-bit vector). Without AVX-512VL a 3-lane vector is split into a
/// 2-lane and a scalar operation, and the padded jet took W2 from 1250 to
/// 1140 ns (the AMD EPYC, Zen 3, of the seventh session); on the AVX-512
/// machine of the earlier sessions the unpadded jet was the faster, 727
/// against 807 ns (presumably because AVX-512VL masks a 3-lane operation
/// into one). The crate is built for the host CPU (`.cargo/config.toml`),
/// so the choice follows the machine it runs on.
const PAD_3_UNKNOWNS: bool = !cfg!(target_feature = "avx512vl");

/// Newton with backtracking, Levenberg-Marquardt as fallback, with the
/// Jacobian from the faster dual type for `N` unknowns.
fn newton<A: AeroModel, const N: usize>(
    ac: &RigidAircraft<&A>,
    sc: &RowScale,
    setup: &Setup<N>,
    par: &Params<f64>,
    z0: SVector<f64, N>,
    opts: &TrimOptions,
) -> Result<Solved<N>> {
    if N == 3 && PAD_3_UNKNOWNS {
        newton_with::<A, Jet64<4>, N, ROW_WIDTH>(ac, sc, setup, par, z0, opts)
    } else if uses_jet(N) {
        newton_with::<A, Jet64<N>, N, ROW_WIDTH>(ac, sc, setup, par, z0, opts)
    } else if N <= ROW_WIDTH {
        newton_with::<A, DualSVec64<N>, N, ROW_WIDTH>(ac, sc, setup, par, z0, opts)
    } else {
        newton_with::<A, DualSVec64<N>, N, N>(ac, sc, setup, par, z0, opts)
    }
}

/// Newton with backtracking, Levenberg-Marquardt as fallback; the Jacobian
/// from the dual type `J`, eliminated in rows of `W >= N` (see
/// [`ROW_WIDTH`]).
fn newton_with<A: AeroModel, J: ForwardDual<N>, const N: usize, const W: usize>(
    ac: &RigidAircraft<&A>,
    sc: &RowScale,
    setup: &Setup<N>,
    par: &Params<f64>,
    z0: SVector<f64, N>,
    opts: &TrimOptions,
) -> Result<Solved<N>> {
    let pd = par.lifted::<J>();
    let eval = |z: &SVector<f64, N>| {
        let g = equations(ac, sc, setup, &pd, &J::seed_vector(z));
        (values(&g), J::jacobian(&g))
    };
    let norm2 = |f: &SVector<f64, N>| {
        let n = f.norm_squared();
        if n.is_finite() {
            n
        } else {
            f64::INFINITY
        }
    };
    let fail = |reason: String, it: usize, f: &SVector<f64, N>| Error::TrimNotConverged {
        reason,
        iterations: it,
        residual: max_abs(f),
        worst_equation: worst(setup, f),
    };
    let mut z = z0;
    let (mut f, mut j) = eval(&z);
    if !all_finite(f.as_slice()) || !all_finite(j.as_slice()) {
        return Err(fail(
            "non-finite residual or Jacobian at the starting point".into(),
            0,
            &f,
        ));
    }
    let mut phi = norm2(&f);
    let mut mu = 1e-3;
    let mut it = 0;
    // `|f_new| / |f|^2` of the last full Newton step (none yet)
    let mut k_quad = f64::INFINITY;
    // the factors of the last Newton matrix, for the chord steps
    let mut factors = Factors::<N, W>::new();
    loop {
        if max_abs(&f) < opts.tolerance {
            return Ok(Solved {
                z,
                iterations: it,
                by: Convergence::Residual,
                last: None,
            });
        }
        if it >= opts.max_iterations {
            return Err(fail(
                format!("no convergence within {} iterations", opts.max_iterations),
                it,
                &f,
            ));
        }
        let mut accepted = false;
        let mut step_size = f64::INFINITY;
        if let Some(dz) = solve_keeping(&j, &-f, &mut factors) {
            if all_finite(dz.as_slice()) {
                if max_abs(&dz) < opts.step_tolerance {
                    if max_abs(&f) < opts.stall_tolerance {
                        return Ok(Solved {
                            z,
                            iterations: it,
                            by: Convergence::Step,
                            last: None,
                        });
                    }
                    return Err(fail(
                        "the Newton step vanished with the residual still large (a stall: no solution near here)".into(),
                        it,
                        &f,
                    ));
                }
                // Near the solution, Newton converges quadratically: check
                // the full step with a plain f64 evaluation first, and skip
                // the Jacobian when it lands. "Near" is a residual below
                // 1e-4, or one that the last full step predicts below it
                // (`|f_new| ~ k |f|^2`, `k` from that step).
                let fmax = max_abs(&f);
                if fmax < 1e-4 || k_quad * fmax * fmax < 1e-4 {
                    let zn = z + dz;
                    let (fnew, rows) = equations_and_rows(ac, sc, setup, par, &zn);
                    let fnmax = max_abs(&fnew);
                    if fnmax < opts.tolerance {
                        return Ok(Solved {
                            z: zn,
                            iterations: it + 1,
                            by: Convergence::Residual,
                            last: Some(rows),
                        });
                    }
                    // Chord steps: when the full step contracted the
                    // residual by 100 or more, the Jacobian here is still
                    // good at `zn` (the chord contracts about as the step
                    // did), so the next steps reuse it and its factors, each
                    // with one f64 evaluation and a substitution instead of
                    // a Jacobian and an elimination; the level trim (W2)
                    // lands with 2 Jacobians instead of 3, the reduced turn
                    // (W3) likewise. Each chord step must contract by
                    // 10 or more, else Newton resumes (with a Jacobian) from
                    // the best point reached.
                    if fnmax <= 1e-2 * fmax {
                        let (mut zc, mut fc, mut fcmax) = (zn, fnew, fnmax);
                        let mut chords = 0;
                        for _ in 0..2 {
                            let Some(dc) = factors.solve(&-fc) else {
                                break;
                            };
                            if !all_finite(dc.as_slice()) {
                                break;
                            }
                            let zt = zc + dc;
                            let (ft, rows) = equations_and_rows(ac, sc, setup, par, &zt);
                            let ftmax = max_abs(&ft);
                            chords += 1;
                            if ftmax < opts.tolerance {
                                return Ok(Solved {
                                    z: zt,
                                    iterations: it + 1 + chords,
                                    by: Convergence::Residual,
                                    last: Some(rows),
                                });
                            }
                            if !at_most(ftmax, 0.1 * fcmax) {
                                break;
                            }
                            (zc, fc, fcmax) = (zt, ft, ftmax);
                        }
                        let (fz, jz) = eval(&zc);
                        if all_finite(fz.as_slice()) && all_finite(jz.as_slice()) {
                            step_size = max_abs(&(zc - z));
                            k_quad = fcmax / (fmax * fmax);
                            z = zc;
                            f = fz;
                            j = jz;
                            phi = norm2(&f);
                            accepted = true;
                        }
                    }
                }
                let mut a = if accepted { 0.0 } else { 1.0 };
                while a > 1e-3 {
                    let zn = z + dz * a;
                    let (fnew, jnew) = eval(&zn);
                    let pn = norm2(&fnew);
                    if pn <= phi * (1.0 - 1e-4 * a) && all_finite(jnew.as_slice()) {
                        if a == 1.0 {
                            k_quad = max_abs(&fnew) / (fmax * fmax);
                        }
                        z = zn;
                        f = fnew;
                        j = jnew;
                        phi = pn;
                        accepted = true;
                        step_size = a * max_abs(&dz);
                        break;
                    }
                    a *= 0.5;
                }
            }
        }
        if !accepted {
            // Levenberg-Marquardt on 1/2 |f|^2.
            let jt = j.transpose();
            let jtj = jt * j;
            let grad = jt * f;
            for _ in 0..40 {
                let mut h = jtj;
                for i in 0..N {
                    h[(i, i)] += mu * (jtj[(i, i)] + 1e-12);
                }
                if let Some(dz) = solve_linear(h, -grad) {
                    let zn = z + dz;
                    let (fnew, jnew) = eval(&zn);
                    let pn = norm2(&fnew);
                    if pn < phi && all_finite(jnew.as_slice()) {
                        z = zn;
                        f = fnew;
                        j = jnew;
                        phi = pn;
                        accepted = true;
                        step_size = max_abs(&dz);
                        mu = (mu / 3.0).max(1e-12);
                        break;
                    }
                }
                mu *= 4.0;
                if mu > 1e16 {
                    break;
                }
            }
        }
        if !accepted {
            return Err(fail(
                "no step reduces the residual (a local minimum of |F| that is not a solution: no trim near here)".into(),
                it,
                &f,
            ));
        }
        it += 1;
        if step_size < opts.step_tolerance && max_abs(&f) >= opts.tolerance {
            if max_abs(&f) < opts.stall_tolerance {
                return Ok(Solved {
                    z,
                    iterations: it,
                    by: Convergence::Step,
                    last: None,
                });
            }
            return Err(fail(
                "the step vanished with the residual still large (a stall)".into(),
                it,
                &f,
            ));
        }
    }
}

/// What the built-in conditions become.
enum Built {
    S3(Setup<3>),
    S7(Setup<7>),
    S8(Setup<8>),
}

/// The setup and parameters of a built-in condition from `start`; `cold`
/// (no start given) adds the coordinated-turn bank of a turn given by its
/// rate or load factor (see [`TrimOptions::start`]).
fn build(cond: &FlightCondition, g: f64, start: &TrimPoint, cold: bool) -> (Built, Params<f64>) {
    use Constraint as C;
    use TrimVariable as T;
    let dynamics = Constraint::DYNAMICS;
    let mut base = *start;
    base.airspeed = cond.airspeed;
    let mut load_factor = 1.0;
    let lon_free = [T::Alpha, T::De, T::DT];
    let lon_eqs = [
        C::Dynamics(row::X),
        C::Dynamics(row::Z),
        C::Dynamics(row::M),
    ];
    let with = |extra: &[C]| {
        let mut e = [C::ClimbRate; 8];
        e[..6].copy_from_slice(&dynamics);
        e[6..6 + extra.len()].copy_from_slice(extra);
        e
    };
    let e7 = {
        let e = with(&[C::ClimbRate]);
        [e[0], e[1], e[2], e[3], e[4], e[5], e[6]]
    };
    let e8 = with(&[C::ClimbRate, C::LateralLoadFactor]);
    let built = match cond.maneuver {
        Maneuver::Straight | Maneuver::PullUp { .. } => {
            base.beta = 0.0;
            base.phi = 0.0;
            base.turn_rate = 0.0;
            base.theta_rate = 0.0;
            base.controls[2] = 0.0;
            base.controls[3] = 0.0;
            let rule = if let Maneuver::PullUp { load_factor: n } = cond.maneuver {
                load_factor = n;
                Rule::PullUpFromLoadFactor
            } else {
                Rule::None
            };
            Built::S3(Setup {
                free: lon_free,
                eqs: lon_eqs,
                theta_from_gamma: true,
                turn_attitude: false,
                rule,
            })
        }
        Maneuver::Turn { spec, coordination } => {
            base.theta_rate = 0.0;
            let (rule, angle_free) = match spec {
                TurnSpec::TurnRate(r) => {
                    base.turn_rate = r;
                    // the bank of a coordinated turn, tan(phi) = V psi'
                    // cos(gamma) / g (exact at zero alpha and sideslip),
                    // as the start: from phi = 0 the full form takes one
                    // Newton iteration more (the reduced form computes phi)
                    if cold {
                        base.phi = (cond.airspeed * r * cond.gamma.cos() / g).atan();
                    }
                    (Rule::None, T::Phi)
                }
                TurnSpec::Bank(phi) => {
                    base.phi = phi;
                    if base.turn_rate == 0.0 {
                        base.turn_rate = g * phi.tan() / cond.airspeed;
                    }
                    (Rule::None, T::TurnRate)
                }
                TurnSpec::LoadFactor(n) => {
                    load_factor = n;
                    // likewise tan(phi) = sqrt(n^2 - 1) (cos(phi) = 1/n)
                    if cold {
                        base.phi = (n * n - 1.0).max(0.0).sqrt().atan();
                    }
                    (Rule::TurnFromLoadFactor, T::Phi)
                }
            };
            match coordination {
                Coordination::ZeroLateralForce => Built::S8(Setup {
                    free: [
                        T::Alpha,
                        T::Beta,
                        angle_free,
                        T::Theta,
                        T::DT,
                        T::De,
                        T::Da,
                        T::Dr,
                    ],
                    eqs: e8,
                    theta_from_gamma: false,
                    turn_attitude: false,
                    rule,
                }),
                Coordination::ZeroSideslip => {
                    base.beta = 0.0;
                    Built::S7(Setup {
                        free: [T::Alpha, angle_free, T::Theta, T::DT, T::De, T::Da, T::Dr],
                        eqs: e7,
                        theta_from_gamma: false,
                        turn_attitude: false,
                        rule,
                    })
                }
            }
        }
        Maneuver::Sideslip { beta } => {
            base.beta = beta;
            base.turn_rate = 0.0;
            base.theta_rate = 0.0;
            Built::S7(Setup {
                free: [T::Alpha, T::Phi, T::Theta, T::DT, T::De, T::Da, T::Dr],
                eqs: e7,
                theta_from_gamma: false,
                turn_attitude: false,
                rule: Rule::None,
            })
        }
    };
    (
        built,
        Params {
            base,
            speed: cond.airspeed,
            gamma: cond.gamma,
            load_factor,
            rho: atmosphere::density(cond.altitude),
        },
    )
}

/// Trim a nonlinear aircraft at a flight condition (see the module docs for
/// the unknowns and equations of each [`Maneuver`]).
pub fn trim<A: AeroModel + ModelChecks>(
    ac: &NonlinearAircraft<A>,
    cond: &FlightCondition,
    opts: &TrimOptions,
) -> Result<TrimResult> {
    cond.validate()?;
    // the air data have no derivative at (or near) zero airspeed
    ac.aero.check_airspeed(cond.airspeed)?;
    let start = opts.start.unwrap_or_default();
    let (built, par) = build(cond, ac.g, &start, opts.start.is_none());
    // the condition goes into the result where it is built (setting it
    // afterwards moved the whole result once more)
    let c = Some(*cond);
    match built {
        Built::S3(s) => solve(ac, cond.altitude, &s, &par, opts, c),
        Built::S7(s) => solve(ac, cond.altitude, &s, &par, opts, c),
        Built::S8(s) => {
            // a coordinated turn of given rate: first in reduced form, six
            // unknowns with `phi`, `theta` from the turn's kinematic
            // constraints in closed form; the full form of eight unknowns
            // (from the start as given) when that fails
            if let Some((r, par_r)) = reduced_turn(&s, &par, ac.g) {
                if let Ok(t) = solve(ac, cond.altitude, &r, &par_r, opts, c) {
                    return Ok(t);
                }
            }
            solve(ac, cond.altitude, &s, &par, opts, c)
        }
    }
}

/// The reduced form of a coordinated turn whose rate is given (by itself
/// or by the load factor): the unknowns `alpha, beta, dT, de, da, dr` and
/// the six accelerations, with `phi` and `theta` from the two kinematic
/// constraints (zero lateral load factor, the climb rate) by
/// [`coordinated_turn_attitude`], which then hold by construction (and
/// are still reported). Its solutions are solutions of the eight-unknown
/// form, found with a 6x6 Newton matrix instead of 8x8 and a start that is only `alpha`,
/// `beta` and the controls (`phi` and `theta` follow from them). `None`
/// for any other condition.
///
/// The turn rate of a load-factor turn, `sqrt(n^2 - 1) g / (V cos(gamma))`,
/// is computed here once in `f64` (the same expression as
/// [`Rule::TurnFromLoadFactor`], so the same value; once instead of at
/// every evaluation). At `n = 1` the jets' `sqrt` of the constant 0 gave
/// NaN derivatives (`0 * inf`) until the jets' chain rule kept a
/// constant's zero partials zero.
fn reduced_turn(s: &Setup<8>, par: &Params<f64>, g: f64) -> Option<(Setup<6>, Params<f64>)> {
    use TrimVariable as T;
    let full_turn = s.free
        == [
            T::Alpha,
            T::Beta,
            T::Phi,
            T::Theta,
            T::DT,
            T::De,
            T::Da,
            T::Dr,
        ]
        && s.eqs[..6] == Constraint::DYNAMICS
        && s.eqs[6..] == [Constraint::ClimbRate, Constraint::LateralLoadFactor]
        && !s.theta_from_gamma
        && !s.turn_attitude
        && matches!(s.rule, Rule::None | Rule::TurnFromLoadFactor);
    if !full_turn {
        return None;
    }
    let mut par = *par;
    if s.rule == Rule::TurnFromLoadFactor {
        par.base.turn_rate = turn_rate_of_load_factor(&par, g);
    }
    let setup = Setup {
        free: [T::Alpha, T::Beta, T::DT, T::De, T::Da, T::Dr],
        eqs: Constraint::DYNAMICS,
        theta_from_gamma: false,
        turn_attitude: true,
        rule: Rule::None,
    };
    Some((setup, par))
}

fn check_general<const N: usize>(spec: &GeneralTrim<N>) -> Result<()> {
    for i in 0..N {
        for k in 0..i {
            if spec.free[i] == spec.free[k] {
                return Err(Error::InvalidParameter {
                    field: spec.free[i].name().into(),
                    reason: "named twice as a free variable".into(),
                });
            }
            if spec.constraints[i] == spec.constraints[k] {
                return Err(Error::InvalidParameter {
                    field: spec.constraints[i].name().into(),
                    reason: "named twice as a constraint".into(),
                });
            }
        }
        if let Constraint::Dynamics(r) = spec.constraints[i] {
            if r > row::N {
                return Err(Error::InvalidParameter {
                    field: "constraints".into(),
                    reason: format!("Dynamics({r}): dynamic rows are 0 (X) to 5 (N)"),
                });
            }
        }
    }
    let p = &spec.point;
    for v in TrimVariable::ALL {
        if !p.get(v).is_finite() {
            return Err(Error::InvalidParameter {
                field: v.name().into(),
                reason: format!("must be finite, got {}", p.get(v)),
            });
        }
    }
    if !p.psi.is_finite() || !spec.gamma.is_finite() {
        return Err(Error::InvalidParameter {
            field: "psi/gamma".into(),
            reason: "must be finite".into(),
        });
    }
    if !spec.free.contains(&TrimVariable::Airspeed) && !below(0.0, p.airspeed) {
        return Err(Error::OutOfRange {
            field: "airspeed".into(),
            value: p.airspeed,
            reason: "must be positive (m/s)".into(),
        });
    }
    atmosphere::check_altitude(spec.altitude)
}

/// Trim in general form: the free variables of `spec` are found so that its
/// constraints hold; every other quantity of `spec.point` stays fixed.
/// Residuals of the equations not among the constraints are reported, and
/// must vanish too (otherwise [`Error::TrimNotConverged`] names the one
/// that does not).
pub fn trim_general<A: AeroModel + ModelChecks, const N: usize>(
    ac: &NonlinearAircraft<A>,
    spec: &GeneralTrim<N>,
    opts: &TrimOptions,
) -> Result<TrimResult> {
    check_general(spec)?;
    if !spec.free.contains(&TrimVariable::Airspeed) {
        ac.aero.check_airspeed(spec.point.airspeed)?;
    }
    let (setup, par) = general_setup(spec, opts);
    solve(ac, spec.altitude, &setup, &par, opts, None)
}

fn general_setup<const N: usize>(
    spec: &GeneralTrim<N>,
    opts: &TrimOptions,
) -> (Setup<N>, Params<f64>) {
    let mut base = spec.point;
    if let Some(s) = &opts.start {
        for v in spec.free {
            base.set(v, s.get(v));
        }
    }
    (
        Setup {
            free: spec.free,
            eqs: spec.constraints,
            theta_from_gamma: false,
            turn_attitude: false,
            rule: Rule::None,
        },
        Params {
            base,
            speed: base.airspeed,
            gamma: spec.gamma,
            load_factor: 1.0,
            rho: atmosphere::density(spec.altitude),
        },
    )
}

fn solve<A: AeroModel + ModelChecks, const N: usize>(
    ac: &NonlinearAircraft<A>,
    altitude: f64,
    setup: &Setup<N>,
    par: &Params<f64>,
    opts: &TrimOptions,
    condition: Option<FlightCondition>,
) -> Result<TrimResult> {
    // `par.rho` is the density at `altitude` (set up with it), so only the
    // check remains
    atmosphere::check_altitude(altitude)?;
    let rho = par.rho;
    let rigid = ac.at_density(rho);
    let sc = RowScale::of(&ac.mass)?;
    let mut z0 = SVector::<f64, N>::zeros();
    for i in 0..N {
        z0[i] = par.base.get(setup.free[i]);
    }
    let solved = newton(&rigid, &sc, setup, par, z0, opts)?;
    finish(
        ac, &rigid, &sc, setup, par, altitude, rho, solved, opts, condition,
    )
}

#[allow(clippy::too_many_arguments)]
fn finish<A: AeroModel + ModelChecks, const N: usize>(
    ac: &NonlinearAircraft<A>,
    rigid: &RigidAircraft<&A>,
    sc: &RowScale,
    setup: &Setup<N>,
    par: &Params<f64>,
    altitude: f64,
    rho: f64,
    solved: Solved<N>,
    opts: &TrimOptions,
    condition: Option<FlightCondition>,
) -> Result<TrimResult> {
    // the state and the residual rows of the last evaluation when it was
    // the real one at the solution, else built here (with the sines and
    // cosines of the attitude once, for the state and the climb rate)
    let Evaluated {
        point: p,
        x,
        xd,
        u,
        trig,
        rows: f,
    } = match solved.last {
        Some(e) => e,
        None => {
            let p = point_of(setup, par, ac.g, &solved.z);
            let trig = EulerTrig::of(&p.euler());
            let (x, xd, u) = p.state_with(&trig);
            let rows = sc.apply(&residual(rigid, &xd, &x, &u));
            Evaluated {
                point: p,
                x,
                xd,
                u,
                trig,
                rows,
            }
        }
    };
    let mut res = Residuals::new();
    for i in 0..N_STATES {
        let unit = match i {
            0..=2 => "m/s^2",
            3..=5 => "rad/s^2",
            _ => "rad/s",
        };
        res.push(row::NAMES[i], unit, f[i]);
    }
    let air = AirData {
        v: p.velocity(),
        omega: Vector3::new(x[3], x[4], x[5]),
        v_dot: Vector3::zeros(),
        controls: u,
        rho,
    };
    let has = |c: Constraint| setup.eqs.contains(&c);
    let climb = climb_rate_trig(&x, &trig) - p.airspeed * sin_cos(par.gamma).0;
    if has(Constraint::ClimbRate) || setup.theta_from_gamma || setup.turn_attitude {
        res.push("climb_rate", "m/s", climb);
    }
    if has(Constraint::LateralLoadFactor) || setup.turn_attitude {
        res.push(
            "lateral_load_factor",
            "1",
            side_load_from_row(&x, &xd, ac.g, &trig, &f),
        );
    }
    let (worst_eq, max_res) = res.max_abs();
    let all_finite = res.iter().all(|(_, _, v)| v.is_finite())
        && x.iter().all(|v| v.is_finite())
        && u.iter().all(|v| v.is_finite());
    let limit = match solved.by {
        Convergence::Residual => opts.tolerance,
        Convergence::Step => opts.stall_tolerance,
    };
    if !all_finite || !below(max_res, limit) {
        return Err(Error::TrimNotConverged {
            reason: if all_finite {
                "the unknowns solve their equations but another equation is not satisfied (an asymmetric model in a symmetric condition? use trim_general with more unknowns)".into()
            } else {
                "non-finite value at the solution".into()
            },
            iterations: solved.iterations,
            residual: max_res,
            worst_equation: worst_eq.into(),
        });
    }
    let half_pi = std::f64::consts::FRAC_PI_2;
    for (name, v) in [("alpha", p.alpha), ("beta", p.beta), ("phi", p.phi)] {
        if !below(v.abs(), half_pi) {
            return Err(Error::OutOfRange {
                field: name.into(),
                value: v,
                reason: "the equations are solved only beyond 90 deg: no physical trim (below the minimum speed?)".into(),
            });
        }
    }
    if !below(0.0, p.airspeed) {
        return Err(Error::OutOfRange {
            field: "airspeed".into(),
            value: p.airspeed,
            reason: "the solution has a non-positive airspeed".into(),
        });
    }
    check_theta(p.theta)?;
    ac.limits.check(&u)?;
    rigid.aero.check_domain(&air)?;
    let mut one_sided = rigid.aero.one_sided(&air);
    if atmosphere::on_kink(altitude) {
        one_sided.push(
            "altitude = 11000 m is on the tropopause: density derivative one-sided (from below)"
                .into(),
        );
    }
    Ok(TrimResult {
        condition,
        altitude,
        rho,
        gamma: par.gamma,
        state: x,
        xdot: xd,
        controls: u,
        alpha: p.alpha,
        beta: p.beta,
        airspeed: p.airspeed,
        point: p,
        residual: res,
        max_residual: max_res,
        iterations: solved.iterations,
        converged_by: solved.by,
        at_limit: ac.limits.at_limit(&u),
        reference: ReferenceQuantities {
            speed: p.airspeed,
            u0: x[0],
            v0: x[1],
            w0: x[2],
            p0: x[3],
            q0: x[4],
            r0: x[5],
            phi0: x[6],
            theta0: x[7],
        },
        steady: p.theta_rate == 0.0,
        one_sided,
    })
}

// ---------------------------------------------------------------------------
// Tangent

/// The tangent of a trim with respect to a parameter of its condition, by
/// the implicit-function theorem: `dz/dp = -(dG/dz)^-1 dG/dp` with `G` the
/// scaled equations of the trim, `dG/dz` from `DualSVec64<N>` and `dG/dp`
/// from `Dual64` (for the altitude, through `drho/dh` of the ISA, one-sided
/// at 11000 m). A parameter that is not given by the condition (the turn
/// rate of a bank-given turn, say) is [`Error::InvalidParameter`].
pub fn tangent<A: AeroModel>(
    ac: &NonlinearAircraft<A>,
    result: &TrimResult,
    parameter: Parameter,
) -> Result<TrimTangent> {
    let cond = result.condition.ok_or_else(|| Error::InvalidParameter {
        field: "condition".into(),
        reason: "a general-form trim: use tangent_general with its spec".into(),
    })?;
    let (built, mut par) = build(&cond, ac.g, &result.point, false);
    match built {
        Built::S3(s) => {
            fix_base(&mut par, &s, &result.point);
            tangent_of(ac, result, &s, &par, parameter)
        }
        Built::S7(s) => {
            fix_base(&mut par, &s, &result.point);
            tangent_of(ac, result, &s, &par, parameter)
        }
        Built::S8(s) => {
            fix_base(&mut par, &s, &result.point);
            tangent_of(ac, result, &s, &par, parameter)
        }
    }
}

/// The tangent of a general-form trim (as [`tangent`]); the parameters are
/// the speed, altitude, gamma, and the fixed turn rate, bank or sideslip.
pub fn tangent_general<A: AeroModel, const N: usize>(
    ac: &NonlinearAircraft<A>,
    spec: &GeneralTrim<N>,
    result: &TrimResult,
    parameter: Parameter,
) -> Result<TrimTangent> {
    check_general(spec)?;
    let opts = TrimOptions {
        start: Some(result.point),
        ..TrimOptions::default()
    };
    let (setup, par) = general_setup(spec, &opts);
    if parameter == Parameter::LoadFactor {
        return Err(Error::InvalidParameter {
            field: "load_factor".into(),
            reason: "a general-form trim has no load-factor parameter".into(),
        });
    }
    tangent_of(ac, result, &setup, &par, parameter)
}

fn fix_base<const N: usize>(par: &mut Params<f64>, s: &Setup<N>, p: &TrimPoint) {
    for v in s.free {
        par.base.set(v, p.get(v));
    }
}

fn tangent_of<A: AeroModel, const N: usize>(
    ac: &NonlinearAircraft<A>,
    result: &TrimResult,
    setup: &Setup<N>,
    par: &Params<f64>,
    parameter: Parameter,
) -> Result<TrimTangent> {
    let invalid = |why: &str| Error::InvalidParameter {
        field: format!("{parameter:?}"),
        reason: why.into(),
    };
    let free = |v: TrimVariable| setup.free.contains(&v);
    let uses_gamma = setup.theta_from_gamma
        || setup.eqs.contains(&Constraint::ClimbRate)
        || setup.rule != Rule::None;
    match parameter {
        Parameter::Speed if free(TrimVariable::Airspeed) => {
            return Err(invalid("the airspeed is an unknown of this trim"))
        }
        Parameter::Gamma if !uses_gamma => {
            return Err(invalid("this trim does not depend on gamma"))
        }
        Parameter::TurnRate
            if free(TrimVariable::TurnRate) || setup.rule == Rule::TurnFromLoadFactor =>
        {
            return Err(invalid("the turn rate is not given in this condition"))
        }
        Parameter::Bank if free(TrimVariable::Phi) => {
            return Err(invalid("the bank angle is not given in this condition"))
        }
        Parameter::Sideslip if free(TrimVariable::Beta) => {
            return Err(invalid("the sideslip is not given in this condition"))
        }
        Parameter::LoadFactor if setup.rule == Rule::None => {
            return Err(invalid("the load factor is not given in this condition"))
        }
        _ => {}
    }
    let rigid = ac.at_density(result.rho);
    let sc = RowScale::of(&ac.mass)?;
    let mut z = SVector::<f64, N>::zeros();
    for i in 0..N {
        z[i] = result.point.get(setup.free[i]);
    }
    let pd = par.lifted::<DualSVec64<N>>();
    let jz = jacobian_of(&equations(&rigid, &sc, setup, &pd, &seed(&z)));
    // dG/dp
    let one = Dual64::from_re(0.0).derivative();
    let mut p1 = par.lifted::<Dual64>();
    let zc = z.map(Dual64::from_re);
    match parameter {
        Parameter::Speed => p1.speed += one,
        Parameter::Gamma => p1.gamma += one,
        Parameter::TurnRate => p1.base.turn_rate += one,
        Parameter::Bank => p1.base.phi += one,
        Parameter::Sideslip => p1.base.beta += one,
        Parameter::LoadFactor => p1.load_factor += one,
        Parameter::Altitude => p1.rho = atmosphere::density(Dual64::from_re(result.altitude) + one),
    }
    let gp = equations(&rigid, &sc, setup, &p1, &zc).map(|g| g.eps);
    let dz = solve_linear(jz, -gp).ok_or_else(|| Error::TrimNotConverged {
        reason:
            "the trim Jacobian dG/dz is singular: no tangent (a turning point of the trim curve)"
                .into(),
        iterations: result.iterations,
        residual: result.max_residual,
        worst_equation: String::new(),
    })?;
    // Derivatives of the point and the state along (dz, dp).
    let zt = SVector::<Dual64, N>::from_fn(|i, _| Dual64::new(z[i], dz[i]));
    let pdual = point_of(setup, &p1, ac.g, &zt);
    let (x, _, u) = pdual.state();
    let dpoint = TrimPoint {
        airspeed: pdual.airspeed.eps,
        alpha: pdual.alpha.eps,
        beta: pdual.beta.eps,
        phi: pdual.phi.eps,
        theta: pdual.theta.eps,
        psi: pdual.psi.eps,
        theta_rate: pdual.theta_rate.eps,
        turn_rate: pdual.turn_rate.eps,
        controls: pdual.controls.map(|c| c.eps),
    };
    Ok(TrimTangent {
        parameter,
        point: dpoint,
        state: x.map(|v| v.eps),
        controls: u.map(|v| v.eps),
    })
}

/// The Jacobian `dG/dz` of a trim's scaled equations with respect to its
/// unknowns at a result, by `DualSVec64<N>` (for tests and diagnostics),
/// with the values `G`. The unknowns of a built-in condition are as in the
/// module docs, in the order `alpha, de, dT` (straight, pull-up) or
/// `alpha, beta, phi|psi', theta, dT, de, da, dr` (turn; without `beta` at
/// zero sideslip), `alpha, phi, theta, dT, de, da, dr` (sideslip).
pub fn trim_jacobian<A: AeroModel, const N: usize>(
    ac: &NonlinearAircraft<A>,
    cond: &FlightCondition,
    z: &SVector<f64, N>,
) -> Result<(SVector<f64, N>, SMatrix<f64, N, N>)> {
    cond.validate()?;
    let (built, par) = build(cond, ac.g, &TrimPoint::default(), false);
    let rho = atmosphere::density_checked(cond.altitude)?;
    let rigid = ac.at_density(rho);
    let sc = RowScale::of(&ac.mass)?;
    let pd = par.lifted::<DualSVec64<N>>();
    let go = |eqs: SVector<DualSVec64<N>, N>| (values(&eqs), jacobian_of(&eqs));
    let wrong = |n: usize| Error::InvalidParameter {
        field: "N".into(),
        reason: format!("this condition has {n} unknowns, not {N}"),
    };
    macro_rules! arm {
        ($s:expr, $n:expr) => {{
            if $n != N {
                return Err(wrong($n));
            }
            let s = Setup::<N> {
                free: std::array::from_fn(|i| $s.free[i]),
                eqs: std::array::from_fn(|i| $s.eqs[i]),
                theta_from_gamma: $s.theta_from_gamma,
                turn_attitude: $s.turn_attitude,
                rule: $s.rule,
            };
            Ok(go(equations(&rigid, &sc, &s, &pd, &seed(z))))
        }};
    }
    match built {
        Built::S3(s) => arm!(s, 3),
        Built::S7(s) => arm!(s, 7),
        Built::S8(s) => arm!(s, 8),
    }
}

/// The unknowns of a built-in condition, in the order of [`trim_jacobian`]
/// and [`unknowns`].
pub fn free_variables(cond: &FlightCondition) -> Vec<TrimVariable> {
    let (built, _) = build(
        cond,
        crate::model::gravity::STANDARD_GRAVITY,
        &TrimPoint::default(),
        false,
    );
    match &built {
        Built::S3(s) => s.free.to_vec(),
        Built::S7(s) => s.free.to_vec(),
        Built::S8(s) => s.free.to_vec(),
    }
}

/// The unknowns `z` of a built-in condition at a trim result, in the order of
/// [`trim_jacobian`].
pub fn unknowns<const N: usize>(
    cond: &FlightCondition,
    result: &TrimResult,
) -> Result<SVector<f64, N>> {
    let free = free_variables(cond);
    if free.len() != N {
        return Err(Error::InvalidParameter {
            field: "N".into(),
            reason: format!("this condition has {} unknowns, not {N}", free.len()),
        });
    }
    Ok(SVector::from_fn(|i, _| result.point.get(free[i])))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};

    /// The report's `Y / (m g)` comes from the body-y residual row
    /// ([`side_load_from_row`]); check that identity against the model's side force at
    /// states that are not trimmed, where both sides are far from zero.
    #[test]
    fn side_force_from_the_y_row_matches_the_model() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/aircraft/trainer.toml");
        let ac = crate::io::aircraft_file::buildup::load(path).unwrap();
        let rigid = ac.at_density(1.1);
        let sc = RowScale::of(&ac.mass).unwrap();
        let states = [
            [55.0, 4.0, 3.0, 0.2, -0.1, 0.3, 0.4, 0.05, 0.0],
            [70.0, -6.0, 1.0, -0.3, 0.2, 0.1, -0.7, -0.2, 1.0],
        ];
        for (n, xs) in states.iter().enumerate() {
            let x = StateVector::from_column_slice(xs);
            let xd = StateVector::from_fn(|i, _| 0.1 * (i as f64 + 1.0) - 0.4);
            let u = InputVector::from_column_slice(&[0.6, 0.02, -0.03, 0.04]);
            let trig = EulerTrig::of(&Vector3::new(x[6], x[7], x[8]));
            let f = sc.apply(&residual(&rigid, &xd, &x, &u));
            let air = AirData {
                v: Vector3::new(x[0], x[1], x[2]),
                omega: Vector3::new(x[3], x[4], x[5]),
                v_dot: Vector3::new(xd[0], xd[1], xd[2]),
                controls: u,
                rho: 1.1,
            };
            let y = rigid.aero.actions(&air).force[1] / (ac.mass.m * ac.g);
            let from_row = side_load_from_row(&x, &xd, ac.g, &trig, &f);
            assert!(y.abs() > 1e-3, "state {n}: side force too small to test");
            assert!(
                (from_row - y).abs() <= 1e-12 * y.abs().max(1.0),
                "state {n}: {from_row} against {y}"
            );
        }
    }

    /// A fixed xorshift sequence in [-0.5, 0.5).
    fn random() -> impl FnMut() -> f64 {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        }
    }

    /// [`elimination_matches_nalgebra_lu`] for one size.
    fn check_elimination<const N: usize, const W: usize>() {
        let mut rnd = random();
        for case in 0..200 {
            let mut a = SMatrix::<f64, N, N>::from_fn(|_, _| rnd());
            if case % 3 == 0 && N > 1 {
                a[(0, 0)] = 0.0;
                a[(1, 1)] = 1e-17;
            }
            if case % 5 == 0 && N > 2 {
                // rows of very different scale (a moment row against an
                // angle row)
                for j in 0..N {
                    a[(2, j)] *= 1e6;
                    a[(N - 1, j)] *= 1e-5;
                }
            }
            if case % 7 == 0 {
                // the whole system scaled far up or down: the fast form's
                // common factor leaves the normal range, and the dividing
                // form must give the same solution
                let f = [1e40, 1e-40, 1e150, 1e-150, 1e300, 1e-300][(case / 7) % 6];
                a *= f;
            }
            let b = SVector::<f64, N>::from_fn(|_, _| rnd());
            let b2 = SVector::<f64, N>::from_fn(|_, _| rnd());
            if case % 3 == 0 && N == 1 {
                // a 1x1 zero: singular
                a[(0, 0)] = 0.0;
                assert!(solve_keeping(&a, &b, &mut Factors::<N, W>::new()).is_none());
                continue;
            }
            // (nalgebra's LU over a dynamic copy: its static form needs
            // typenum sizes)
            let reference = nalgebra::DMatrix::from_column_slice(N, N, a.as_slice()).lu();
            let solve_ref = |b: &SVector<f64, N>| {
                let x = reference
                    .solve(&nalgebra::DVector::from_column_slice(b.as_slice()))
                    .unwrap();
                SVector::<f64, N>::from_column_slice(x.as_slice())
            };
            let (x_ref, x2_ref) = (solve_ref(&b), solve_ref(&b2));
            let mut keep = Factors::<N, W>::new();
            let x = solve_keeping(&a, &b, &mut keep)
                .unwrap_or_else(|| panic!("case {case}: refused {a}"));
            let x2 = keep.solve(&b2).unwrap();
            // relative to the solution (which scales as 1 / the matrix)
            let scale = x_ref.amax().max(x2_ref.amax());
            assert!(
                (x - x_ref).amax() < 1e-9 * scale,
                "case {case}: {x} against {x_ref}"
            );
            assert!(
                (x2 - x2_ref).amax() < 1e-9 * scale,
                "case {case}, second rhs"
            );
            // and the residual of the system itself
            assert!(
                (a * x - b).amax() < 1e-10 * a.amax() * x.amax().max(1e-300) + 1e-12 * b.amax(),
                "case {case}: residual"
            );
        }
    }

    /// The closed-form 3x3 inverse accepts and refuses as Hadamard's bound
    /// says (`|det| >= 1e-14 |a_1| |a_2| |a_3|`), in the squared form and,
    /// for entries whose products leave its range, with the norms; a
    /// system it refuses for range alone is eliminated instead, one it
    /// refuses as nearly singular is not (the elimination's pivot test would
    /// pass it).
    #[test]
    fn closed_form_3x3_follows_hadamards_bound() {
        // rows (1, 0, 0), (0, 1, 0), (1, 1, e): det = e, bound = sqrt(2 + e^2)
        let near =
            |e: f64, scale: f64| Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 1.0, e) * scale;
        for scale in [1.0, 1e-30, 1e30, 1e-90, 1e90] {
            assert!(
                Inverse3::of(&near(1e-13, scale)).is_ok(),
                "{scale}: 7e-14 of the bound"
            );
            assert_eq!(
                Inverse3::of(&near(1e-15, scale)).err(),
                Some(Refused3::Singular),
                "{scale}: 7e-16 of the bound"
            );
        }
        // nearly singular by the bound (det / bound = 1e-16) though every
        // pivot of the elimination (1, 1e-8, 1e-8) passes its test: refused
        let graded = Matrix3::new(1.0, 0.0, 0.0, 1.0, 1e-8, 0.0, 1.0, 1e-8, 1e-8);
        assert_eq!(Inverse3::of(&graded).err(), Some(Refused3::Singular));
        let mut keep = Factors::<3, ROW_WIDTH>::new();
        let rhs = SVector::<f64, 3>::new(1.0, 0.0, 1.0);
        assert!(solve_keeping(&graded, &rhs, &mut keep).is_none());
        // the two regimes
        let row2 = |s: f64| s * s * s * s * s * s * 2.0;
        assert!(row2(1e30).is_normal() && row2(1e30) < 1e250);
        assert!(row2(1e90) > 1e250);
        // singular, at any scale: refused by both paths
        let sing = Matrix3::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 5.0, 7.0, 9.0);
        let b = SVector::<f64, 3>::new(1.0, 2.0, 3.0);
        for scale in [1.0, 1e200, 1e-200] {
            assert!(
                solve_keeping(&(sing * scale), &b, &mut Factors::<3, ROW_WIDTH>::new()).is_none()
            );
        }
        // far out of range: the closed form refuses, the elimination solves
        let a = Matrix3::new(2.0, 1.0, 0.0, 1.0, 3.0, 1.0, 0.0, 1.0, 4.0) * 1e200;
        assert_eq!(Inverse3::of(&a).err(), Some(Refused3::OutOfRange));
        let mut keep = Factors::<3, ROW_WIDTH>::new();
        let x = solve_keeping(&a, &b, &mut keep).unwrap();
        assert!(!keep.closed3);
        assert!((a * x - b).amax() < 1e-14);
        let x2 = keep.solve(&(b * 2.0)).unwrap();
        assert!((x2 - x * 2.0).amax() < 1e-14 * x.amax());
    }

    /// The division-free elimination and its kept factors against
    /// nalgebra's LU, on matrices that need row exchanges (a zero or tiny
    /// leading diagonal), badly scaled rows, and a singular one.
    /// Sizes 1 to 8 in rows padded to [`ROW_WIDTH`] (3 in closed form,
    /// [`Inverse3`], or eliminated where the closed form's products leave
    /// the range), and 6 and 10 unpadded, as the general trims allow.
    #[test]
    fn elimination_matches_nalgebra_lu() {
        // in rows padded to ROW_WIDTH (the trims of up to 8 unknowns)
        check_elimination::<1, ROW_WIDTH>();
        check_elimination::<2, ROW_WIDTH>();
        check_elimination::<3, ROW_WIDTH>();
        check_elimination::<4, ROW_WIDTH>();
        check_elimination::<5, ROW_WIDTH>();
        check_elimination::<6, ROW_WIDTH>();
        check_elimination::<7, ROW_WIDTH>();
        check_elimination::<8, ROW_WIDTH>();
        // unpadded (general trims of more unknowns)
        check_elimination::<6, 6>();
        check_elimination::<10, 10>();
        let mut rnd = random();
        // rank 7: row 7 is the sum of rows 0 and 1
        let mut a = SMatrix::<f64, 8, 8>::from_fn(|_, _| rnd());
        for j in 0..8 {
            a[(7, j)] = a[(0, j)] + a[(1, j)];
        }
        let b = SVector::<f64, 8>::from_fn(|_, _| rnd());
        assert!(solve_keeping(&a, &b, &mut Factors::<8, 8>::new()).is_none());
        assert!(solve_keeping(
            &SMatrix::<f64, 8, 8>::zeros(),
            &b,
            &mut Factors::<8, 8>::new()
        )
        .is_none());
        let mut nan = SMatrix::<f64, 8, 8>::identity();
        nan[(3, 4)] = f64::NAN;
        assert!(solve_keeping(&nan, &b, &mut Factors::<8, 8>::new()).is_none());
    }

    /// [`coordinated_turn_attitude`] against the two constraints it solves
    /// (substituted back: the climb rate and the lateral load factor of the
    /// state it gives vanish), and the sines and cosines that come with it
    /// against the library's, at random angles, speeds, turn rates and
    /// flight-path angles.
    #[test]
    fn coordinated_turn_attitude_solves_its_constraints() {
        let mut rnd = random();
        let g = 9.80665;
        // the climb rate (over V) and the lateral load factor of the turn's
        // state at the given attitude
        let constraints = |phi: f64, theta: f64, alpha, beta, gamma: f64, v: f64, rate| {
            let p = TrimPoint {
                airspeed: v,
                alpha,
                beta,
                phi,
                theta,
                turn_rate: rate,
                ..TrimPoint::default()
            };
            let (x, xd, _) = p.state();
            let trig = EulerTrig::of(&p.euler());
            [
                (climb_rate_trig(&x, &trig) - v * gamma.sin()) / v,
                lateral_load(&x, &xd, g, &trig),
            ]
        };
        for case in 0..2000 {
            let alpha = 0.6 * rnd() + 0.1;
            let beta = 0.6 * rnd();
            let gamma = 0.6 * rnd();
            let v = 60.0 + 80.0 * rnd();
            let rate = 0.6 * rnd();
            let (phi, theta) = coordinated_turn_attitude(alpha, beta, gamma, v, rate, g);
            assert!(phi.is_finite() && theta.is_finite(), "case {case}");
            let [climb, ny] = constraints(phi, theta, alpha, beta, gamma, v, rate);
            assert!(climb.abs() < 1e-13, "case {case}: climb rate / V {climb}");
            assert!(ny.abs() < 1e-13, "case {case}: lateral load {ny}");
            let trig = EulerTrig::of(&Vector3::new(phi, theta, 0.0));
            // (the same sines and cosines as `coordinated_turn_attitude`)
            let (sa, ca) = sin_cos(alpha);
            let (sb, cb) = sin_cos(beta);
            let t = turn_attitude_trig(sa, ca, sb, cb, sin_cos(gamma).0, rate * v * (1.0 / g));
            assert_eq!((t.phi, t.theta), (phi, theta));
            for (a, b) in [
                (t.trig.sf, trig.sf),
                (t.trig.cf, trig.cf),
                (t.trig.st, trig.st),
                (t.trig.ct, trig.ct),
            ] {
                assert!((a - b).abs() < 1e-15, "case {case}: {a} against {b}");
            }
        }
        // Wider: steep climbs and descents, tight turns (up to 7 g). Wherever a 2D
        // Newton on the two constraints themselves (finite-difference
        // Jacobian, from a grid of starts) finds an attitude with |phi|,
        // |theta| below 89 deg, the closed form must give one too (the
        // principal branch; a half turn away the constraints fail): the
        // same one, or, where there are two (steep dives in tight turns),
        // another that satisfies both constraints.
        let (mut roots, mut closed) = (0, 0);
        for case in 0..3000 {
            let alpha = 0.8 * rnd();
            let beta = 0.6 * rnd();
            // (|gamma| up to 51 deg: in a 67 deg dive at alpha = -20 deg,
            // beta = 15 deg one sample had its theta on the other root of
            // the climb constraint, see the function's docs)
            let gamma = 1.8 * rnd();
            let v = 80.0 + 120.0 * rnd();
            let rate = rnd();
            let f = |e: [f64; 2]| constraints(e[0], e[1], alpha, beta, gamma, v, rate);
            let mut root = None;
            'starts: for s0 in [-1.2, -0.6, 0.0, 0.6, 1.2] {
                for s1 in [-1.2, -0.6, 0.0, 0.6, 1.2] {
                    let mut e = [s0, s1];
                    for _ in 0..40 {
                        let r = f(e);
                        let h = 1e-7;
                        let d0 = f([e[0] + h, e[1]]);
                        let d1 = f([e[0], e[1] + h]);
                        let j = Matrix2::new(
                            (d0[0] - r[0]) / h,
                            (d1[0] - r[0]) / h,
                            (d0[1] - r[1]) / h,
                            (d1[1] - r[1]) / h,
                        );
                        let Some(step) = j.lu().solve(&Vector2::new(-r[0], -r[1])) else {
                            break;
                        };
                        e = [e[0] + step[0], e[1] + step[1]];
                        if !(e[0].is_finite() && e[1].is_finite()) {
                            break;
                        }
                    }
                    let r = f(e);
                    let lim = 89f64.to_radians();
                    if r[0].abs() < 1e-12
                        && r[1].abs() < 1e-12
                        && e[0].abs() < lim
                        && e[1].abs() < lim
                    {
                        root = Some(e);
                        break 'starts;
                    }
                }
            }
            let Some(e) = root else { continue };
            roots += 1;
            let (phi, theta) = coordinated_turn_attitude(alpha, beta, gamma, v, rate, g);
            let r = constraints(phi, theta, alpha, beta, gamma, v, rate);
            let half_pi = std::f64::consts::FRAC_PI_2;
            assert!(
                r[0].abs() < 1e-12 && r[1].abs() < 1e-12 && phi.abs() < half_pi && theta.abs() < half_pi,
                "case {case}: alpha {alpha} beta {beta} gamma {gamma} V {v} rate {rate}: closed form ({phi}, {theta}) leaves {r:?}, Newton found ({}, {})",
                e[0],
                e[1]
            );
            if (phi - e[0]).abs() < 1e-8 && (theta - e[1]).abs() < 1e-8 {
                closed += 1;
            }
        }
        // most cases have one attitude, and it is the same
        assert!(
            roots > 1500 && closed > roots * 9 / 10,
            "{closed} of {roots} roots"
        );
        // a climb steeper than cos(alpha) cos(beta) allows below 90 deg of
        // pitch (A^2 < sin^2(gamma)): theta beyond 90 deg, as atan2 gives
        // it (the principal branch of its tangent would be a dive)
        for (alpha, beta, gamma, rate) in [(0.4, 0.3, 1.2, 0.05), (0.3, -0.2, 1.3, -0.1)] {
            let (phi, theta) = coordinated_turn_attitude(alpha, beta, gamma, 60.0, rate, g);
            let r = constraints(phi, theta, alpha, beta, gamma, 60.0, rate);
            assert!(
                r[0].abs() < 1e-12
                    && r[1].abs() < 1e-12
                    && theta.abs() > std::f64::consts::FRAC_PI_2,
                "steep climb {gamma}: ({phi}, {theta}) leaves {r:?}"
            );
        }
        // level, no sideslip: tan(phi) = V psi' / g exactly, theta = alpha
        // (the small-angle check of the formula's shape)
        let (phi, theta) = coordinated_turn_attitude(0.0, 0.0, 0.0, 60.0, 0.1, g);
        assert!((phi - (6.0f64 / g).atan()).abs() < 1e-15);
        assert_eq!(theta, 0.0);
        // beyond its domain (|sin(gamma)| > cos(beta)) it gives NaN, which
        // the trim refuses (and then tries the full form)
        let (phi, _) = coordinated_turn_attitude(0.0f64, 1.4, 0.5, 60.0, 0.1, g);
        assert!(phi.is_nan());
    }

    /// The reduced form of a coordinated turn (six unknowns, `phi` and
    /// `theta` in closed form) against the full form (eight unknowns, the
    /// two kinematic constraints as equations), solved separately from
    /// the same start: the same trim, and [`trim`] returns the reduced one.
    #[test]
    fn reduced_and_full_turns_agree() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/aircraft/trainer.toml");
        let ac = crate::io::aircraft_file::buildup::load(path).unwrap();
        let opts = TrimOptions {
            start: Some(TrimPoint::default()),
            ..TrimOptions::default()
        };
        let mut conds = Vec::new();
        for v in [42.0, 60.0, 85.0] {
            for h in [0.0, 3000.0] {
                for rate in [-0.15, -0.03, 0.05, 0.2] {
                    for gamma in [-0.06, 0.0, 0.08] {
                        conds.push(FlightCondition::turn_rate(v, h, rate).with_gamma(gamma));
                    }
                }
                conds.push(FlightCondition::load_factor(v, h, 1.4));
                conds.push(FlightCondition::load_factor(v, h, 1.1).with_gamma(0.05));
                // wings level (a jet's sqrt(n^2 - 1) at n = 1 must not give
                // NaN derivatives), no turn at all, a steep descending turn
                conds.push(FlightCondition::load_factor(v, h, 1.0));
                conds.push(FlightCondition::turn_rate(v, h, 0.0).with_gamma(0.04));
                conds.push(FlightCondition::load_factor(v, h, 4.0).with_gamma(-0.45));
            }
        }
        let mut trimmed = 0;
        for (n, cond) in conds.iter().enumerate() {
            let (built, par) = build(cond, ac.g, &TrimPoint::default(), false);
            let Built::S8(s8) = built else {
                panic!("case {n}: not an eight-unknown turn")
            };
            let (s6, par6) =
                reduced_turn(&s8, &par, ac.g).expect("a coordinated turn of given rate");
            let c = Some(*cond);
            let full = solve(&ac, cond.altitude, &s8, &par, &opts, c);
            let reduced = solve(&ac, cond.altitude, &s6, &par6, &opts, c);
            let (full, reduced) = match (full, reduced) {
                (Ok(f), Ok(r)) => (f, r),
                (Err(f), Err(_)) => {
                    // the error is the full form's
                    let e = trim(&ac, cond, &opts).unwrap_err();
                    assert_eq!(format!("{e:?}"), format!("{f:?}"), "case {n}");
                    continue;
                }
                (f, r) => panic!(
                    "case {n} {cond:?}: one form trims, the other not: full {:?}, reduced {:?}",
                    f.err(),
                    r.err()
                ),
            };
            trimmed += 1;
            for v in TrimVariable::ALL {
                let (a, b) = (full.point.get(v), reduced.point.get(v));
                assert!(
                    (a - b).abs() <= 1e-11 * a.abs().max(1.0),
                    "case {n} {cond:?}: {} full {a} reduced {b}",
                    v.name()
                );
            }
            let names: Vec<_> = full.residual.iter().map(|(name, _, _)| name).collect();
            let reduced_names: Vec<_> = reduced.residual.iter().map(|(name, _, _)| name).collect();
            assert_eq!(
                names, reduced_names,
                "case {n}: the same residuals reported"
            );
            let t = trim(&ac, cond, &opts).unwrap();
            assert_eq!(
                t.point, reduced.point,
                "case {n}: trim takes the reduced form"
            );
        }
        assert!(
            trimmed >= 60,
            "only {trimmed} of {} turns trimmed",
            conds.len()
        );
    }

    /// When the reduced form fails, [`trim`] returns the full form's trim:
    /// here a start from which the reduced form needs more than the two
    /// iterations allowed and the full form does not (found by a search
    /// over perturbed starts).
    #[test]
    fn a_failed_reduced_turn_falls_back_to_the_full_form() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/aircraft/trainer.toml");
        let ac = crate::io::aircraft_file::buildup::load(path).unwrap();
        let cond = FlightCondition::turn_rate(60.0, 1000.0, 0.1);
        let start = TrimPoint {
            airspeed: 60.0,
            alpha: 0.06838455198305296,
            beta: 0.006244854451856779,
            phi: 0.6466111444582943,
            theta: 0.038912236532360325,
            psi: 0.0,
            theta_rate: 0.0,
            turn_rate: 0.1,
            controls: [
                0.47328456453001677,
                0.07253748730918322,
                -0.07566413633554299,
                0.038356499026139836,
            ],
        };
        let opts = TrimOptions {
            start: Some(start),
            max_iterations: 2,
            ..TrimOptions::default()
        };
        let (built, par) = build(&cond, ac.g, &start, false);
        let Built::S8(s8) = built else {
            panic!("not an eight-unknown turn")
        };
        let (s6, par6) = reduced_turn(&s8, &par, ac.g).unwrap();
        let c = Some(cond);
        assert!(
            solve(&ac, cond.altitude, &s6, &par6, &opts, c).is_err(),
            "this start no longer makes the reduced form fail: the test needs another"
        );
        let full = solve(&ac, cond.altitude, &s8, &par, &opts, c).unwrap();
        let t = trim(&ac, &cond, &opts).unwrap();
        assert_eq!(t.point, full.point);
        assert_eq!(t.iterations, full.iterations);
    }
}
