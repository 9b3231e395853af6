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
//!
//! [`reference_xdot`]: crate::analysis::linearize::reference_xdot
//! [`linearize_aircraft`]: crate::analysis::linearize::linearize_aircraft
//! [`Error::OutOfRange`]: crate::error::Error::OutOfRange
//! [`Error::SingularMass`]: crate::error::Error::SingularMass
//! [`Error::InvalidParameter`]: crate::error::Error::InvalidParameter

mod compare;
mod input;
mod integrate;
mod options;
mod simulate;

pub use compare::{
    compare_derivative_aircraft, compare_responses, differences, Comparison, StateDifference,
};
pub use input::{Control, InputSignal, SignalShape};
pub use integrate::TimeHistory;
pub use options::{Integrator, SimulationOptions, MAX_SAMPLES};
pub use simulate::{
    simulate_linear, simulate_nonlinear, simulate_state_space, solve_xdot, MAX_NEWTON_ITERATIONS,
};
