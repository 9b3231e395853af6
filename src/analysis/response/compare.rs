//! The nonlinear and linear responses to the same input compared: the
//! per-state differences ([`StateDifference`], [`differences`]) and the
//! [`Comparison`] of the two models ([`compare_responses`]).

use super::input::InputSignal;
use super::integrate::TimeHistory;
use super::options::SimulationOptions;
use super::simulate::{check_reference, simulate_linear, simulate_nonlinear, solve_xdot};
use crate::aero::stability_derivatives::DerivativeAircraft;
use crate::analysis::linearize::{linearize_aircraft, reference_xdot};
use crate::error::Result;
use crate::model::aerodynamics::AeroModel;
use crate::model::equations::{state, InputVector, RigidAircraft, StateVector, N_STATES};
use nalgebra::SVector;
use std::fmt::Write as _;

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
