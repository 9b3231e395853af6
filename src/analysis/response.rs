//! Time responses of the nonlinear model `F(x', x, u) = 0` (2.36) and of its
//! linearization `dx' = A dx + B du` (2.103) to step, impulse and doublet
//! inputs on any control, and the difference between the two: where the
//! linear model stops holding.
//!
//! **What is integrated.** Both models are integrated as perturbations from
//! the reference trajectory `x_ref(t) = x0 + x0' t`, with `x0'` from
//! [`reference_xdot`]:
//!
//! * nonlinear: `dx' = x'(x_ref(t) + dx, u0 + du(t)) - x0'`, where `x'` is
//!   the solution of the implicit equations `F(x', x, u) = 0` (the
//!   alpha-dot and beta-dot terms make them implicit), found at every stage
//!   by Newton's method on `F` with `M = dF/dx'` from dual numbers;
//! * linear: `dx' = A dx + B du` with `A`, `B` from
//!   [`linearize_aircraft`] at `(x0, u0)`.
//!
//! `x_ref` is the exact reference motion when the reference is steady
//! (level flight, a steady climb, a steady turn: only `psi` moves, at a
//! constant rate); with `q0 != 0` the reference is not steady (a pull-up
//! changes `theta`), `x_ref` is its first-order (frozen-time) form, and the
//! nonlinear perturbation drifts even with no input.
//!
//! **Inputs** ([`InputSignal`]) are piecewise constant; the integrators stop
//! at every switching time, so a step, pulse or doublet costs no accuracy.
//!
//! **Integrators** ([`Integrator`]): classical fourth-order Runge-Kutta with
//! a fixed step, and the Dormand-Prince 5(4) embedded pair with step-size
//! control (J. R. Dormand and P. J. Prince, "A family of embedded
//! Runge-Kutta formulae", *J. Comp. Appl. Math.* 6, 1980; E. Hairer, S. P.
//! Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*, 2nd ed.,
//! 1993, II.4-5).
//!
//! **Units**: SI and radians, as the states of [`equations`](crate::model::equations):
//! `U, V, W` (m/s), `p, q, r` (rad/s), `phi, theta, psi` (rad); time (s);
//! throttle (0..1), surfaces (rad).
//!
//! **Errors**: a state that stops being finite ends the integration with an
//! [`Error::OutOfRange`] naming the state, the model and the time (no NaN is
//! passed on); a singular `M = dF/dx'` is [`Error::SingularMass`]; bad
//! options are [`Error::InvalidParameter`] naming the option.
//!
//! ```
//! use flightlin::io::aircraft_file::default_aircraft;
//! use flightlin::model::equations::state;
//! use flightlin::analysis::response::{compare_derivative_aircraft, Control, InputSignal, SimulationOptions};
//!
//! let ac = default_aircraft().unwrap();
//! // a 1 degree elevator doublet, 0.5 s each way, starting at t = 1 s
//! let input = InputSignal::doublet(Control::Elevator, 1f64.to_radians(), 1.0, 0.5);
//! let opts = SimulationOptions { duration: 10.0, ..Default::default() };
//! let cmp = compare_derivative_aircraft(&ac, &input, &opts).unwrap();
//! let q = &cmp.differences[state::Q];
//! assert!(q.max_abs < 0.05 * q.linear_peak); // the linear model holds for 1 degree
//! ```

use crate::aero::stability_derivatives::DerivativeAircraft;
use crate::analysis::linearize::{
    constant, diagnose_mass_matrix, invert_checked, jacobian_of, linearize_aircraft,
    reference_xdot, seed, values, ImplicitSystem, Linearization,
};
use crate::error::{Error, Result};
use crate::model::aerodynamics::{AeroModel, N_CONTROLS};
use crate::model::equations::{state, InputVector, RigidAircraft, StateVector, N_STATES};
use nalgebra::{SMatrix, SVector};
use std::fmt::Write as _;

/// A control of `u = (dT, de, da, dr)` (2.75).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Control {
    /// Throttle `dT` (fraction of full throttle, 0..1).
    Throttle,
    /// Elevator `de` (rad).
    Elevator,
    /// Aileron `da` (rad).
    Aileron,
    /// Rudder `dr` (rad).
    Rudder,
}

impl Control {
    /// Every control, in the order of the input vector.
    pub const ALL: [Control; N_CONTROLS] = [
        Control::Throttle,
        Control::Elevator,
        Control::Aileron,
        Control::Rudder,
    ];

    /// Index in the input vector (see [`input`](crate::model::equations::input)).
    pub fn index(self) -> usize {
        match self {
            Control::Throttle => 0,
            Control::Elevator => 1,
            Control::Aileron => 2,
            Control::Rudder => 3,
        }
    }

    /// Short name as in files and outputs: `dT`, `de`, `da`, `dr`.
    pub fn name(self) -> &'static str {
        crate::model::equations::input::NAMES[self.index()]
    }

    /// Long name: `throttle`, `elevator`, `aileron`, `rudder`.
    pub fn long_name(self) -> &'static str {
        match self {
            Control::Throttle => "throttle",
            Control::Elevator => "elevator",
            Control::Aileron => "aileron",
            Control::Rudder => "rudder",
        }
    }

    /// Unit of the control: `-` (fraction) for the throttle, `rad` for the
    /// surfaces.
    pub fn unit(self) -> &'static str {
        match self {
            Control::Throttle => "-",
            _ => "rad",
        }
    }

    /// Parse a short (`dT`, `de`, `da`, `dr`) or long (`throttle`, ...) name,
    /// case-insensitively; an unknown name is [`Error::InvalidParameter`].
    pub fn from_name(name: &str) -> Result<Self> {
        let n = name.trim().to_ascii_lowercase();
        Self::ALL
            .into_iter()
            .find(|c| c.name().to_ascii_lowercase() == n || c.long_name() == n)
            .ok_or_else(|| Error::InvalidParameter {
                field: "control".into(),
                reason: format!(
                    "unknown control `{name}`: use dT, de, da, dr (or throttle, elevator, aileron, rudder)"
                ),
            })
    }
}

impl std::str::FromStr for Control {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Self::from_name(s)
    }
}

/// The time shape of an input perturbation (all piecewise constant).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SignalShape {
    /// `du = amplitude` for `t >= start`.
    Step,
    /// A short rectangular pulse standing for an impulse: `du = amplitude /
    /// width` for `start <= t < start + width`, 0 otherwise, so that the
    /// *area* of the pulse is `amplitude` (rad s, or throttle s). As `width`
    /// goes to 0 the response tends to the impulse response times
    /// `amplitude`; keep `width` well below the fastest time constant of
    /// interest (e.g. 0.05 s for a light aircraft).
    Impulse {
        /// Duration of the pulse (s), > 0.
        width: f64,
    },
    /// A doublet: `du = +amplitude` for `start <= t < start + width`,
    /// `-amplitude` for `start + width <= t < start + 2 width`, 0 otherwise.
    Doublet {
        /// Duration of each half (s), > 0.
        width: f64,
    },
}

/// A perturbation `du(t)` of one control about the reference input `u0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputSignal {
    /// The control that moves.
    pub control: Control,
    /// The time shape.
    pub shape: SignalShape,
    /// Amplitude in the control's unit (rad, or throttle fraction); for an
    /// [`SignalShape::Impulse`], the area of the pulse (unit times s).
    /// Positive elevator is trailing edge down (nose-down moment for a
    /// conventional aircraft, `Cm_de < 0`).
    pub amplitude: f64,
    /// Time the input starts (s), >= 0.
    pub start: f64,
}

impl InputSignal {
    /// A step of `amplitude` (rad or throttle fraction) at `start` (s).
    pub fn step(control: Control, amplitude: f64, start: f64) -> Self {
        Self {
            control,
            shape: SignalShape::Step,
            amplitude,
            start,
        }
    }

    /// A rectangular pulse of area `area` (rad s or throttle s) and duration
    /// `width` (s) starting at `start` (s): height `area / width`.
    pub fn impulse(control: Control, area: f64, start: f64, width: f64) -> Self {
        Self {
            control,
            shape: SignalShape::Impulse { width },
            amplitude: area,
            start,
        }
    }

    /// A doublet of `amplitude` (rad or throttle fraction), `width` (s) each
    /// way, starting at `start` (s).
    pub fn doublet(control: Control, amplitude: f64, start: f64, width: f64) -> Self {
        Self {
            control,
            shape: SignalShape::Doublet { width },
            amplitude,
            start,
        }
    }

    /// No input at all (a zero step on the elevator): the reference motion.
    pub fn none() -> Self {
        Self::step(Control::Elevator, 0.0, 0.0)
    }

    /// Check: finite amplitude, finite `start >= 0`, finite `width > 0`.
    pub fn validate(&self) -> Result<()> {
        let bad = |field: &str, reason: String| {
            Err(Error::InvalidParameter {
                field: field.into(),
                reason,
            })
        };
        if !self.amplitude.is_finite() {
            return bad(
                "amplitude",
                format!("must be finite, got {}", self.amplitude),
            );
        }
        if !(self.start.is_finite() && self.start >= 0.0) {
            return bad(
                "start",
                format!("must be finite and >= 0 s, got {}", self.start),
            );
        }
        match self.shape {
            SignalShape::Step => {}
            SignalShape::Impulse { width } | SignalShape::Doublet { width } => {
                if !(width.is_finite() && width > 0.0) {
                    return bad("width", format!("must be finite and > 0 s, got {width}"));
                }
            }
        }
        Ok(())
    }

    /// The perturbation of the control at time `t` (s), right-continuous at
    /// the switching times.
    pub fn value(&self, t: f64) -> f64 {
        let a = self.amplitude;
        let s = self.start;
        match self.shape {
            SignalShape::Step => {
                if t >= s {
                    a
                } else {
                    0.0
                }
            }
            SignalShape::Impulse { width } => {
                if t >= s && t < s + width {
                    a / width
                } else {
                    0.0
                }
            }
            SignalShape::Doublet { width } => {
                if t >= s && t < s + width {
                    a
                } else if t >= s + width && t < s + 2.0 * width {
                    -a
                } else {
                    0.0
                }
            }
        }
    }

    /// The input perturbation vector `du(t)` (only the chosen control non-zero).
    pub fn perturbation(&self, t: f64) -> InputVector<f64> {
        let mut du = InputVector::zeros();
        du[self.control.index()] = self.value(t);
        du
    }

    /// The times (s) at which the input switches.
    pub fn breakpoints(&self) -> Vec<f64> {
        match self.shape {
            SignalShape::Step => vec![self.start],
            SignalShape::Impulse { width } => vec![self.start, self.start + width],
            SignalShape::Doublet { width } => {
                vec![self.start, self.start + width, self.start + 2.0 * width]
            }
        }
    }

    /// A one-line description, e.g. `elevator doublet, 0.0175 rad, 0.5 s each
    /// way from t = 1 s`.
    pub fn describe(&self) -> String {
        let c = self.control;
        let deg = if c.unit() == "rad" {
            format!(" ({:.3} deg)", self.amplitude.to_degrees())
        } else {
            String::new()
        };
        let u = format!("{}{deg}", c.unit());
        match self.shape {
            SignalShape::Step => format!(
                "{} step, {:.4} {u} at t = {} s",
                c.long_name(),
                self.amplitude,
                self.start
            ),
            SignalShape::Impulse { width } => format!(
                "{} impulse, area {:.4} {} s{deg} ({} s pulse) at t = {} s",
                c.long_name(),
                self.amplitude,
                c.unit(),
                width,
                self.start
            ),
            SignalShape::Doublet { width } => format!(
                "{} doublet, {:.4} {u}, {} s each way from t = {} s",
                c.long_name(),
                self.amplitude,
                width,
                self.start
            ),
        }
    }
}

/// The integration method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator {
    /// Classical fourth-order Runge-Kutta with a fixed step of at most
    /// `step` (s): each interval between output times (and input switching
    /// times) is cut into the fewest equal steps no longer than `step`.
    Rk4 {
        /// Largest step (s), > 0.
        step: f64,
    },
    /// Dormand-Prince 5(4) with step-size control: a step is accepted when
    /// every state's local error estimate is below `atol + rtol |dx|`,
    /// `dx` the perturbation from the reference in the state's unit (m/s,
    /// rad/s, rad). Local extrapolation (the fifth-order solution is kept).
    DormandPrince {
        /// Relative tolerance (-), > 0.
        rtol: f64,
        /// Absolute tolerance, in the unit of each state, > 0.
        atol: f64,
    },
}

/// Options of a simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulationOptions {
    /// Simulated time (s), > 0; the histories run from 0 to `duration`.
    pub duration: f64,
    /// Interval between output samples (s), > 0; the input switching times
    /// are added to the samples.
    pub output_interval: f64,
    /// The integrator.
    pub integrator: Integrator,
    /// Initial perturbation `dx(0)` from the reference state (state units);
    /// zero by default.
    pub initial_perturbation: StateVector<f64>,
    /// Largest number of integrator steps (accepted and rejected) before
    /// giving up.
    pub max_steps: usize,
}

impl Default for SimulationOptions {
    /// 20 s, samples every 0.02 s, Dormand-Prince with `rtol = 1e-8`, `atol
    /// = 1e-10`, no initial perturbation, at most 10^6 steps.
    fn default() -> Self {
        Self {
            duration: 20.0,
            output_interval: 0.02,
            integrator: Integrator::DormandPrince {
                rtol: 1e-8,
                atol: 1e-10,
            },
            initial_perturbation: StateVector::zeros(),
            max_steps: 1_000_000,
        }
    }
}

/// Most output samples a simulation may ask for.
pub const MAX_SAMPLES: usize = 10_000_000;

impl SimulationOptions {
    /// Check every option; errors name the option.
    pub fn validate(&self) -> Result<()> {
        let bad = |field: &str, reason: String| {
            Err(Error::InvalidParameter {
                field: field.into(),
                reason,
            })
        };
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return bad(
                "duration",
                format!("must be finite and > 0 s, got {}", self.duration),
            );
        }
        if !(self.output_interval.is_finite() && self.output_interval > 0.0) {
            return bad(
                "output_interval",
                format!("must be finite and > 0 s, got {}", self.output_interval),
            );
        }
        if self.duration / self.output_interval > MAX_SAMPLES as f64 {
            return bad(
                "output_interval",
                format!(
                    "{} s over {} s gives more than {MAX_SAMPLES} samples",
                    self.output_interval, self.duration
                ),
            );
        }
        match self.integrator {
            Integrator::Rk4 { step } => {
                if !(step.is_finite() && step > 0.0) {
                    return bad("step", format!("must be finite and > 0 s, got {step}"));
                }
                if self.duration / step > self.max_steps as f64 {
                    return bad(
                        "step",
                        format!(
                            "{step} s over {} s needs more than max_steps = {} steps",
                            self.duration, self.max_steps
                        ),
                    );
                }
            }
            Integrator::DormandPrince { rtol, atol } => {
                if !(rtol.is_finite() && rtol > 0.0) {
                    return bad("rtol", format!("must be finite and > 0, got {rtol}"));
                }
                if !(atol.is_finite() && atol > 0.0) {
                    return bad("atol", format!("must be finite and > 0, got {atol}"));
                }
            }
        }
        if let Some(i) = self
            .initial_perturbation
            .iter()
            .position(|v| !v.is_finite())
        {
            return bad(
                "initial_perturbation",
                format!("state {} must be finite", state::NAMES[i]),
            );
        }
        Ok(())
    }
}

/// A time history: samples of the state and input perturbations from the
/// reference.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeHistory {
    /// `"nonlinear"` or `"linear"`.
    pub model: &'static str,
    /// Sample times (s), increasing from 0 to the duration.
    pub times: Vec<f64>,
    /// State perturbations `dx = x - x_ref(t)` at each sample, in the order
    /// of [`state`] (m/s, rad/s, rad; body axes, Euler angles 3-2-1 from NED).
    pub states: Vec<StateVector<f64>>,
    /// Input perturbations `du = u - u0` at each sample (right-continuous).
    pub inputs: Vec<InputVector<f64>>,
    /// Integrator steps accepted.
    pub steps: usize,
    /// Integrator steps rejected (adaptive integrator only).
    pub rejected: usize,
    /// Evaluations of the right-hand side `dx'` (each one a Newton solve for
    /// the nonlinear model).
    pub evaluations: usize,
}

impl TimeHistory {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// The samples of one state (index from [`state`]), in its unit.
    pub fn state(&self, i: usize) -> Vec<f64> {
        self.states.iter().map(|x| x[i]).collect()
    }

    /// The samples of one input (index from
    /// [`input`](crate::model::equations::input)), in its unit.
    pub fn input(&self, i: usize) -> Vec<f64> {
        self.inputs.iter().map(|u| u[i]).collect()
    }
}

/// How far the nonlinear response of one state departs from the linear one.
#[derive(Debug, Clone, PartialEq)]
pub struct StateDifference {
    /// State name (from [`state::NAMES`]).
    pub state: &'static str,
    /// Its unit (from [`state::UNITS`]).
    pub unit: &'static str,
    /// `max |dx_nonlinear - dx_linear|` over the samples (state unit).
    pub max_abs: f64,
    /// Time of that largest difference (s).
    pub time_of_max: f64,
    /// Root mean square of the difference over time (trapezoidal rule over
    /// the samples), in the state's unit.
    pub rms: f64,
    /// `max |dx_linear|`: the size of the linear response (state unit).
    pub linear_peak: f64,
    /// `max |dx_nonlinear|` (state unit).
    pub nonlinear_peak: f64,
    /// `max_abs / linear_peak` (-); `None` when the linear response of the
    /// state is zero.
    pub relative: Option<f64>,
}

/// The nonlinear and linear responses to the same input, sampled at the
/// same times, and their difference per state.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// The input.
    pub input: InputSignal,
    /// Nonlinear response.
    pub nonlinear: TimeHistory,
    /// Linear response, at the same times.
    pub linear: TimeHistory,
    /// Difference nonlinear minus linear for every state, in the order of
    /// [`state`].
    pub differences: Vec<StateDifference>,
    /// `x'(x0, u0) - x0'`: the state acceleration of the nonlinear model at
    /// the reference with no input (state units per s). Zero at an
    /// equilibrium (and for the chapter's derivative model, whose reference
    /// coefficients are computed to make it one); a non-zero value means
    /// the reference is not an equilibrium and the nonlinear response
    /// drifts without input.
    pub reference_acceleration: StateVector<f64>,
}

impl Comparison {
    /// The difference nonlinear minus linear of one state at every sample.
    pub fn difference(&self, i: usize) -> Vec<f64> {
        self.nonlinear
            .states
            .iter()
            .zip(&self.linear.states)
            .map(|(a, b)| a[i] - b[i])
            .collect()
    }

    /// The state whose difference is largest relative to its linear
    /// response (`None` when every linear response is zero).
    pub fn worst(&self) -> Option<&StateDifference> {
        self.differences
            .iter()
            .filter(|d| d.relative.is_some())
            .max_by(|a, b| {
                a.relative
                    .unwrap_or(0.0)
                    .total_cmp(&b.relative.unwrap_or(0.0))
            })
    }

    /// A plain-text table of the differences, one row per state.
    pub fn difference_table(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "{}", self.input.describe());
        let _ = writeln!(
            s,
            "{:<6} {:<6} {:>13} {:>9} {:>13} {:>13} {:>10}",
            "state", "unit", "max|nl-lin|", "at t (s)", "rms", "max|lin|", "relative"
        );
        for d in &self.differences {
            let rel = d
                .relative
                .map(|r| format!("{r:.3e}"))
                .unwrap_or_else(|| "-".into());
            let _ = writeln!(
                s,
                "{:<6} {:<6} {:>13.4e} {:>9.3} {:>13.4e} {:>13.4e} {:>10}",
                d.state, d.unit, d.max_abs, d.time_of_max, d.rms, d.linear_peak, rel
            );
        }
        s
    }

    /// The histories as CSV: `t`, the input perturbation, then every state
    /// of the nonlinear model (`U_nl`, ...) and of the linear model
    /// (`U_lin`, ...), 17 significant digits.
    pub fn csv(&self) -> String {
        let mut s = String::from("t");
        let _ = write!(s, ",{}", self.input.control.name());
        for m in ["nl", "lin"] {
            for n in state::NAMES {
                let _ = write!(s, ",{n}_{m}");
            }
        }
        s.push('\n');
        let c = self.input.control.index();
        for k in 0..self.nonlinear.len() {
            let _ = write!(
                s,
                "{:.16e},{:.16e}",
                self.nonlinear.times[k], self.nonlinear.inputs[k][c]
            );
            for h in [&self.nonlinear, &self.linear] {
                for i in 0..N_STATES {
                    let _ = write!(s, ",{:.16e}", h.states[k][i]);
                }
            }
            s.push('\n');
        }
        s
    }
}

// ---------------------------------------------------------------------------
// the implicit solve

/// Most Newton iterations for `x'` in one evaluation.
pub const MAX_NEWTON_ITERATIONS: usize = 20;

/// Solve the implicit equations `F(x', x, u) = 0` for `x'` by Newton's
/// method from the guess `xdot`, with `M = dF/dx'` from vector dual numbers
/// seeded on `x'` only (one residual evaluation gives `F` and `M`).
/// Converged when the last Newton correction is below `1e-12 (1 +
/// max|x'|)` in every component (one correction for a model affine in
/// `x'`, such as the chapter's).
///
/// Errors: [`Error::SingularMass`] when `M` is singular or has a condition
/// number above `1e14` (the message names the physical cause:
/// Euler singularity, or an alpha-dot/beta-dot force derivative cancelling
/// the mass); [`Error::OutOfRange`] when the iteration does not converge
/// or gives a non-finite `x'`.
pub fn solve_xdot<S: ImplicitSystem<N_STATES, N_CONTROLS>>(
    sys: &S,
    xdot: &StateVector<f64>,
    x: &StateVector<f64>,
    u: &InputVector<f64>,
) -> Result<StateVector<f64>> {
    let xc = constant(x);
    let uc = constant(u);
    let mut xd = *xdot;
    let mut last = f64::INFINITY;
    for _ in 0..MAX_NEWTON_ITERATIONS {
        let f = sys.residual(&seed(&xd), &xc, &uc);
        let m: SMatrix<f64, N_STATES, N_STATES> = jacobian_of(&f);
        let r = values(&f);
        let minv = invert_checked(&m, "M = dF/dx'").map_err(|e| match e {
            Error::SingularMass { condition, cond } => Error::SingularMass {
                condition: diagnose_mass_matrix(&m).unwrap_or(condition),
                cond,
            },
            e => e,
        })?;
        let dx = minv * r;
        xd -= dx;
        if let Some(i) = xd.iter().position(|v| !v.is_finite()) {
            return Err(Error::OutOfRange {
                field: format!("d{}/dt", state::NAMES[i]),
                value: xd[i],
                reason: "Newton on F(x', x, u) = 0 gave a non-finite state derivative".into(),
            });
        }
        last = dx.amax();
        if last <= 1e-12 * (1.0 + xd.amax()) {
            return Ok(xd);
        }
    }
    Err(Error::OutOfRange {
        field: "x' (Newton correction)".into(),
        value: last,
        reason: format!(
            "Newton on F(x', x, u) = 0 did not converge in {MAX_NEWTON_ITERATIONS} iterations"
        ),
    })
}

// ---------------------------------------------------------------------------
// integrators

fn diverged(model: &str, what: &str, i: usize, t: f64, v: f64) -> Error {
    Error::OutOfRange {
        field: format!("{what}{} at t = {t:.6} s ({model} model)", state::NAMES[i]),
        value: v,
        reason: "the response diverged (not finite); integration stopped: reduce the step or tolerance, the amplitude, or the duration".into(),
    }
}

/// A right-hand side `dx' = f(t, dx, du)`.
type RhsFn<'a> =
    dyn FnMut(f64, &StateVector<f64>, &InputVector<f64>) -> Result<StateVector<f64>> + 'a;

/// A right-hand side with its bookkeeping.
struct Rhs<'a> {
    model: &'static str,
    f: &'a mut RhsFn<'a>,
    evaluations: usize,
}

impl Rhs<'_> {
    fn eval(
        &mut self,
        t: f64,
        x: &StateVector<f64>,
        du: &InputVector<f64>,
    ) -> Result<StateVector<f64>> {
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(diverged(self.model, "", i, t, x[i]));
        }
        self.evaluations += 1;
        let d = (self.f)(t, x, du)?;
        if let Some(i) = d.iter().position(|v| !v.is_finite()) {
            return Err(diverged(self.model, "d/dt ", i, t, d[i]));
        }
        Ok(d)
    }
}

/// Output grid: `k * output_interval` up to the duration, plus the input
/// switching times inside it; sorted, without near-duplicates.
fn output_grid(input: &InputSignal, opts: &SimulationOptions) -> Vec<f64> {
    let t_end = opts.duration;
    let n = (t_end / opts.output_interval - 1e-9).ceil().max(1.0) as usize;
    let mut g: Vec<f64> = (0..n)
        .map(|k| k as f64 * opts.output_interval)
        .filter(|t| *t < t_end)
        .collect();
    g.push(t_end);
    g.extend(
        input
            .breakpoints()
            .into_iter()
            .filter(|t| *t > 0.0 && *t < t_end),
    );
    g.sort_by(f64::total_cmp);
    let tol = 1e-12 * t_end.max(1.0);
    g.dedup_by(|b, a| (*b - *a).abs() <= tol);
    g
}

fn rk4_step(
    rhs: &mut Rhs<'_>,
    t: f64,
    x: &StateVector<f64>,
    h: f64,
    du: &InputVector<f64>,
) -> Result<StateVector<f64>> {
    let k1 = rhs.eval(t, x, du)?;
    let k2 = rhs.eval(t + 0.5 * h, &(x + k1 * (0.5 * h)), du)?;
    let k3 = rhs.eval(t + 0.5 * h, &(x + k2 * (0.5 * h)), du)?;
    let k4 = rhs.eval(t + h, &(x + k3 * h), du)?;
    Ok(x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0))
}

// Dormand-Prince 5(4) tableau (Hairer, Nørsett & Wanner 1993, table II.5.2).
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// Fifth-order weights minus fourth-order weights.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

struct Counters {
    steps: usize,
    rejected: usize,
}

#[allow(clippy::too_many_arguments)]
fn dopri_segment(
    rhs: &mut Rhs<'_>,
    a: f64,
    b: f64,
    x: &mut StateVector<f64>,
    du: &InputVector<f64>,
    h: &mut f64,
    (rtol, atol): (f64, f64),
    count: &mut Counters,
    max_steps: usize,
) -> Result<()> {
    let mut t = a;
    let mut k1 = rhs.eval(t, x, du)?;
    let tiny = 1e-14 * b.abs().max(1.0);
    while b - t > tiny {
        if count.steps + count.rejected >= max_steps {
            return Err(Error::OutOfRange {
                field: format!("steps at t = {t:.6} s ({} model)", rhs.model),
                value: max_steps as f64,
                reason: "the adaptive integrator reached max_steps: the response is stiff or diverging; loosen the tolerances or raise max_steps".into(),
            });
        }
        let hh = h.min(b - t);
        let last = hh >= b - t;
        let mut k = [k1; 7];
        for s in 1..7 {
            let mut xs = *x;
            for (j, kj) in k.iter().enumerate().take(s) {
                if A[s][j] != 0.0 {
                    xs += kj * (hh * A[s][j]);
                }
            }
            k[s] = rhs.eval(t + C[s] * hh, &xs, du)?;
            if s == 6 {
                // the stage-7 point xs is the fifth-order solution, and
                // k[6] = f(t + h, xs) is the next step's first stage (FSAL)
                let mut err = 0.0f64;
                for i in 0..N_STATES {
                    let e: f64 = (0..7).map(|j| E[j] * k[j][i]).sum::<f64>() * hh;
                    let sc = atol + rtol * x[i].abs().max(xs[i].abs());
                    err = err.max((e / sc).abs());
                }
                if !err.is_finite() {
                    err = f64::INFINITY;
                }
                if err <= 1.0 {
                    count.steps += 1;
                    t = if last { b } else { t + hh };
                    *x = xs;
                    k1 = k[6];
                    let fac = if err == 0.0 {
                        5.0
                    } else {
                        (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
                    };
                    // a step shortened to land on b does not shrink the next one
                    if !last || hh >= *h {
                        *h = hh * fac;
                    }
                } else {
                    count.rejected += 1;
                    let fac = if err.is_finite() {
                        (0.9 * err.powf(-0.2)).clamp(0.1, 0.9)
                    } else {
                        0.1
                    };
                    *h = hh * fac;
                    if *h < 1e-12 * t.abs().max(1.0) {
                        return Err(Error::OutOfRange {
                            field: format!("step size at t = {t:.6} s ({} model)", rhs.model),
                            value: *h,
                            reason: "the adaptive step fell below 1e-12 s: the response is diverging or the model is stiff".into(),
                        });
                    }
                }
            }
        }
    }
    Ok(())
}

fn integrate(
    model: &'static str,
    f: &mut RhsFn<'_>,
    input: &InputSignal,
    opts: &SimulationOptions,
) -> Result<TimeHistory> {
    input.validate()?;
    opts.validate()?;
    let grid = output_grid(input, opts);
    let mut rhs = Rhs {
        model,
        f,
        evaluations: 0,
    };
    let mut x = opts.initial_perturbation;
    let mut hist = TimeHistory {
        model,
        times: Vec::with_capacity(grid.len()),
        states: Vec::with_capacity(grid.len()),
        inputs: Vec::with_capacity(grid.len()),
        steps: 0,
        rejected: 0,
        evaluations: 0,
    };
    hist.times.push(grid[0]);
    hist.states.push(x);
    hist.inputs.push(input.perturbation(grid[0]));
    let mut count = Counters {
        steps: 0,
        rejected: 0,
    };
    let mut h_adapt = (0.01f64).min(opts.output_interval);
    for w in grid.windows(2) {
        let (a, b) = (w[0], w[1]);
        // inputs are constant between grid points: take the value inside
        let du = input.perturbation(0.5 * (a + b));
        match opts.integrator {
            Integrator::Rk4 { step } => {
                let n = ((b - a) / step - 1e-9).ceil().max(1.0) as usize;
                let hh = (b - a) / n as f64;
                for k in 0..n {
                    x = rk4_step(&mut rhs, a + k as f64 * hh, &x, hh, &du)?;
                }
                count.steps += n;
            }
            Integrator::DormandPrince { rtol, atol } => {
                dopri_segment(
                    &mut rhs,
                    a,
                    b,
                    &mut x,
                    &du,
                    &mut h_adapt,
                    (rtol, atol),
                    &mut count,
                    opts.max_steps,
                )?;
            }
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(diverged(model, "", i, b, x[i]));
        }
        hist.times.push(b);
        hist.states.push(x);
        hist.inputs.push(input.perturbation(b));
    }
    hist.steps = count.steps;
    hist.rejected = count.rejected;
    hist.evaluations = rhs.evaluations;
    Ok(hist)
}

// ---------------------------------------------------------------------------
// the two models

/// The nonlinear response of a rigid aircraft to `input` about the reference
/// `(x0, u0)` (state and input vectors, SI, in the order of [`state`] and
/// [`input`](crate::model::equations::input)): the perturbation `dx(t) = x(t) -
/// x_ref(t)` with `x_ref(t) = x0 + x0' t` (see the module documentation),
/// `x(0) = x0 + opts.initial_perturbation`, `u(t) = u0 + du(t)`.
///
/// Every evaluation of the right-hand side solves `F(x', x, u) = 0` for
/// `x'` with [`solve_xdot`], warm-started from the previous solution.
pub fn simulate_nonlinear<A: AeroModel>(
    ac: &RigidAircraft<A>,
    x0: &StateVector<f64>,
    u0: &InputVector<f64>,
    input: &InputSignal,
    opts: &SimulationOptions,
) -> Result<TimeHistory> {
    check_reference(x0, u0)?;
    let xd0 = reference_xdot(x0)?;
    let mut guess = xd0;
    let mut f = |t: f64, dx: &StateVector<f64>, du: &InputVector<f64>| {
        let x = x0 + xd0 * t + dx;
        let u = u0 + du;
        let xd = solve_xdot(ac, &guess, &x, &u).map_err(|e| at_time(e, t))?;
        guess = xd;
        Ok(xd - xd0)
    };
    integrate("nonlinear", &mut f, input, opts)
}

/// Add the time and the model to an error of the implicit solve.
fn at_time(e: Error, t: f64) -> Error {
    match e {
        Error::OutOfRange {
            field,
            value,
            reason,
        } => Error::OutOfRange {
            field: format!("{field} at t = {t:.6} s (nonlinear model)"),
            value,
            reason,
        },
        Error::SingularMass { condition, cond } => Error::SingularMass {
            condition: format!("{condition}, at t = {t:.6} s of the nonlinear response"),
            cond,
        },
        e => e,
    }
}

/// The response of a linear model `dx' = A dx + B du` (state units per s)
/// to `input`, from `dx(0) = opts.initial_perturbation`.
pub fn simulate_state_space(
    a: &SMatrix<f64, N_STATES, N_STATES>,
    b: &SMatrix<f64, N_STATES, N_CONTROLS>,
    input: &InputSignal,
    opts: &SimulationOptions,
) -> Result<TimeHistory> {
    if a.iter().chain(b.iter()).any(|v| !v.is_finite()) {
        return Err(Error::InvalidParameter {
            field: "A, B".into(),
            reason: "the state-space matrices have a non-finite entry".into(),
        });
    }
    let mut f = |_t: f64, dx: &StateVector<f64>, du: &InputVector<f64>| Ok(a * dx + b * du);
    integrate("linear", &mut f, input, opts)
}

/// The response of a linearization (from [`linearize_aircraft`]) to
/// `input`; see [`simulate_state_space`].
pub fn simulate_linear(
    lin: &Linearization<N_STATES, N_CONTROLS>,
    input: &InputSignal,
    opts: &SimulationOptions,
) -> Result<TimeHistory> {
    simulate_state_space(&lin.a, &lin.b, input, opts)
}

fn check_reference(x0: &StateVector<f64>, u0: &InputVector<f64>) -> Result<()> {
    if let Some(i) = x0.iter().position(|v| !v.is_finite()) {
        return Err(Error::InvalidParameter {
            field: format!("x0.{}", state::NAMES[i]),
            reason: format!("the reference state must be finite, got {}", x0[i]),
        });
    }
    if let Some(i) = u0.iter().position(|v| !v.is_finite()) {
        return Err(Error::InvalidParameter {
            field: format!("u0.{}", crate::model::equations::input::NAMES[i]),
            reason: format!("the reference input must be finite, got {}", u0[i]),
        });
    }
    Ok(())
}

/// The per-state differences of two histories sampled at the same times.
pub fn differences(nonlinear: &TimeHistory, linear: &TimeHistory) -> Vec<StateDifference> {
    let n = nonlinear.len().min(linear.len());
    (0..N_STATES)
        .map(|i| {
            let mut max_abs = 0.0f64;
            let mut time_of_max = 0.0;
            let mut lin_peak = 0.0f64;
            let mut nl_peak = 0.0f64;
            let mut integral = 0.0;
            let mut prev: Option<(f64, f64)> = None;
            for k in 0..n {
                let t = nonlinear.times[k];
                let d = nonlinear.states[k][i] - linear.states[k][i];
                if d.abs() > max_abs {
                    max_abs = d.abs();
                    time_of_max = t;
                }
                lin_peak = lin_peak.max(linear.states[k][i].abs());
                nl_peak = nl_peak.max(nonlinear.states[k][i].abs());
                if let Some((t0, d0)) = prev {
                    integral += 0.5 * (d0 * d0 + d * d) * (t - t0);
                }
                prev = Some((t, d));
            }
            let span = if n > 1 {
                nonlinear.times[n - 1] - nonlinear.times[0]
            } else {
                0.0
            };
            let rms = if span > 0.0 {
                (integral / span).sqrt()
            } else {
                max_abs
            };
            StateDifference {
                state: state::NAMES[i],
                unit: state::UNITS[i],
                max_abs,
                time_of_max,
                rms,
                linear_peak: lin_peak,
                nonlinear_peak: nl_peak,
                relative: if lin_peak > 0.0 {
                    Some(max_abs / lin_peak)
                } else {
                    None
                },
            }
        })
        .collect()
}

/// Simulate the nonlinear rigid aircraft and its linearization at `(x0,
/// u0)` with the same input and options, and compare them.
pub fn compare_responses<A: AeroModel>(
    ac: &RigidAircraft<A>,
    x0: &StateVector<f64>,
    u0: &InputVector<f64>,
    input: &InputSignal,
    opts: &SimulationOptions,
) -> Result<Comparison> {
    check_reference(x0, u0)?;
    input.validate()?;
    opts.validate()?;
    let lin = linearize_aircraft(ac, x0, u0)?;
    let xd0 = reference_xdot(x0)?;
    let reference_acceleration = solve_xdot(ac, &xd0, x0, u0)? - xd0;
    let nonlinear = simulate_nonlinear(ac, x0, u0, input, opts)?;
    let linear = simulate_linear(&lin, input, opts)?;
    let differences = differences(&nonlinear, &linear);
    Ok(Comparison {
        input: *input,
        nonlinear,
        linear,
        differences,
        reference_acceleration,
    })
}

/// [`compare_responses`] for an aircraft described by its derivatives, at
/// its reference (`x0` from [`Reference::x0`](crate::aero::stability_derivatives::Reference::x0),
/// `u0 = 0`); the aircraft is validated first.
pub fn compare_derivative_aircraft(
    ac: &DerivativeAircraft,
    input: &InputSignal,
    opts: &SimulationOptions,
) -> Result<Comparison> {
    ac.validate()?;
    let sys = ac.rigid_aircraft();
    compare_responses(&sys, &ac.reference.x0(), &SVector::zeros(), input, opts)
}
