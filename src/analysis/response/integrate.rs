//! The integrators of the perturbation equations `dx' = f(t, dx, du)`:
//! fixed-step RK4 and Dormand-Prince 5(4) with step-size control, stopping
//! at every input switching time, and the [`TimeHistory`] they give.

use super::input::InputSignal;
use super::options::{Integrator, SimulationOptions};
use crate::error::{Error, Result};
use crate::model::equations::{state, InputVector, StateVector, N_STATES};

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

pub(super) fn integrate(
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
