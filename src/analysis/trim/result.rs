//! What a trim gives: the options of the solver ([`TrimOptions`]), the
//! trimmed condition ([`TrimResult`]) with its [`Residuals`] and the
//! chapter's reference quantities (2.37), (2.92), and the checks and report
//! of a converged trim ([`finish`]).

use super::equations::{
    climb_rate_trig, equations_and_rows, side_load_from_row, Evaluated, Params, RowScale, Setup,
};
use super::newton::Solved;
#[cfg(doc)]
use super::GeneralTrim;
use super::{at_most, below, Constraint, FlightCondition, TrimPoint};
use crate::aero::buildup::{ModelChecks, NonlinearAircraft};
use crate::aero::stability_derivatives::Reference;
use crate::analysis::linearize::{linearize_aircraft, Linearization};
use crate::error::{Error, Result};
use crate::model::aerodynamics::{AeroModel, AirData, Ambient, N_CONTROLS};
use crate::model::equations::{row, InputVector, RigidAircraft, StateVector, N_STATES};
use crate::model::kinematics::check_theta;
use crate::model::scalar::sin_cos;
use nalgebra::Vector3;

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
    /// Altitude (m) of the condition.
    pub altitude: f64,
    /// Air density there (kg/m^3).
    pub rho: f64,
    /// The ambient air the model was trimmed in: density `rho`, and in an
    /// atmosphere the altitude and its speed of sound (m/s); at a
    /// [`crate::model::atmosphere::FixedDensity`] no altitude and no speed
    /// of sound. The linearization at this trim uses the same air.
    pub air: Ambient<f64>,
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
        linearize_aircraft(&ac.in_air(self.air), &self.state, &self.controls)
    }
}

#[allow(clippy::too_many_arguments)]
pub(super) fn finish<A: AeroModel + ModelChecks, const N: usize>(
    ac: &NonlinearAircraft<A>,
    rigid: &RigidAircraft<&A>,
    sc: &RowScale,
    setup: &Setup<N>,
    par: &Params<f64>,
    altitude: f64,
    kink: Option<String>,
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
        // the evaluation Newton's value steps make (the same state, with
        // the sines and cosines of the attitude computed once, or from the
        // reduced turn's closed form)
        None => equations_and_rows(rigid, sc, setup, par, &solved.z).1,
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
    let air = AirData::new(
        p.velocity(),
        Vector3::new(x[3], x[4], x[5]),
        Vector3::zeros(),
        u,
        par.air,
    );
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
    if let Some(note) = kink {
        one_sided.push(note);
    }
    Ok(TrimResult {
        condition,
        altitude,
        rho: par.air.rho,
        air: par.air,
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
