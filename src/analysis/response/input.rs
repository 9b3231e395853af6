//! The inputs of a response: a [`Control`] of `u = (dT, de, da, dr)` and a
//! piecewise-constant perturbation of it ([`InputSignal`]: step, impulse or
//! doublet, [`SignalShape`]).

use crate::error::{Error, Result};
use crate::model::aerodynamics::N_CONTROLS;
use crate::model::equations::InputVector;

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
