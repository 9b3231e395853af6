//! The options of a simulation ([`SimulationOptions`]): duration, output
//! interval, the integration method ([`Integrator`]: RK4 or Dormand-Prince
//! 5(4)), initial perturbation and step limit.

use crate::error::{Error, Result};
use crate::model::equations::{state, StateVector};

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
