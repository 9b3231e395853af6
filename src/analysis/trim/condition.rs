//! The flight condition of a trim: the trim quantities ([`TrimPoint`], the
//! state they give by (2.4)), the [`TrimVariable`]s and [`Constraint`]s of a
//! trim, and the built-in conditions ([`FlightCondition`], [`Maneuver`],
//! [`TurnSpec`], [`Coordination`]).

use super::below;
use super::tangents::TrimTangent;
use crate::error::{Error, Result};
use crate::model::aerodynamics::N_CONTROLS;
use crate::model::atmosphere;
use crate::model::equations::{row, InputVector, StateVector};
use crate::model::kinematics::EulerTrig;
use crate::model::scalar::{lift, sin_cos, Scalar};
use nalgebra::Vector3;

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
    pub(super) fn state_with(
        &self,
        trig: &EulerTrig<D>,
    ) -> (StateVector<D>, StateVector<D>, InputVector<D>) {
        self.state_from(trig, &self.velocity())
    }

    /// [`TrimPoint::state_with`] with the body velocity supplied
    /// ([`TrimPoint::velocity`]).
    #[inline]
    pub(super) fn state_from(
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

/// The body velocity `(U, V, W) = V (cos(alpha) cos(beta), sin(beta),
/// sin(alpha) cos(beta))` (m/s) from the airspeed `v` and the sines and
/// cosines of `alpha` and `beta`.
#[inline(always)]
pub(super) fn body_velocity<D: Scalar>(v: D, sa: D, ca: D, sb: D, cb: D) -> Vector3<D> {
    Vector3::new(v * ca * cb, v * sb, v * sa * cb)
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
    /// Altitude `h` (m), for the density (and speed of sound) of the
    /// trim's atmosphere, the ISA by default.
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
    /// turn load factor at least 1) and the altitude range of the ISA.
    pub fn validate(&self) -> Result<()> {
        self.validate_in(&atmosphere::Isa)
    }

    /// [`FlightCondition::validate`] with the altitude range of the
    /// atmosphere `atm` ([`atmosphere::Atmosphere::check_altitude`]).
    pub fn validate_in<M: atmosphere::Atmosphere>(&self, atm: &M) -> Result<()> {
        let bad = |field: &str, value: f64, reason: &str| {
            Err(Error::OutOfRange {
                field: field.into(),
                value,
                reason: reason.into(),
            })
        };
        // the reason names the violated bound (or non-finiteness)
        let half_pi = std::f64::consts::FRAC_PI_2;
        let angle = |field: &str, v: f64| {
            if below(v.abs(), half_pi) {
                Ok(())
            } else if v.is_nan() {
                bad(
                    field,
                    v,
                    "is not a number (NaN); must be within (-pi/2, pi/2) rad",
                )
            } else if v > 0.0 {
                bad(
                    field,
                    v,
                    "too large: must be less than pi/2 = 1.5708 rad (90 deg), the vertical",
                )
            } else {
                bad(
                    field,
                    v,
                    "too small: must be greater than -pi/2 = -1.5708 rad (-90 deg), the vertical",
                )
            }
        };
        if !self.airspeed.is_finite() {
            return bad(
                "airspeed",
                self.airspeed,
                "is not finite; must be a finite, positive airspeed (greater than 0 m/s)",
            );
        }
        if self.airspeed <= 0.0 {
            return bad(
                "airspeed",
                self.airspeed,
                "too small: must be positive (greater than 0 m/s)",
            );
        }
        atm.check_altitude(self.altitude)?;
        angle("gamma", self.gamma)?;
        match self.maneuver {
            Maneuver::Straight => Ok(()),
            Maneuver::Turn { spec, .. } => match spec {
                TurnSpec::TurnRate(r) if !r.is_finite() => bad(
                    "turn_rate",
                    r,
                    "is not finite; must be a finite turn rate (rad/s)",
                ),
                TurnSpec::Bank(p) => angle("bank", p),
                TurnSpec::LoadFactor(n) if !n.is_finite() => bad(
                    "load_factor",
                    n,
                    "is not finite; a turn needs a finite load factor of at least 1",
                ),
                TurnSpec::LoadFactor(n) if n < 1.0 => bad(
                    "load_factor",
                    n,
                    "too small: must be at least 1 (a level turn's load factor is 1/cos(bank))",
                ),
                _ => Ok(()),
            },
            Maneuver::PullUp { load_factor } if !load_factor.is_finite() => bad(
                "load_factor",
                load_factor,
                "is not finite; must be a finite load factor",
            ),
            Maneuver::Sideslip { beta } => angle("beta", beta),
            _ => Ok(()),
        }
    }
}
