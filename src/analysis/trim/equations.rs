//! The trim problem: the unknowns and equations of a built-in condition
//! ([`build`]), their parameters, the row scaling to accelerations, and the
//! scaled equations of (2.36a-f) with the climb-rate and lateral-load
//! constraints ([`equations`]).

use super::condition::body_velocity;
use super::turn::{turn_attitude_trig, turn_rate_of_load_factor};
#[cfg(doc)]
use super::{coordinated_turn_attitude, TrimOptions};
use super::{
    Constraint, Coordination, FlightCondition, Maneuver, TrimPoint, TrimVariable, TurnSpec,
};
use crate::error::{Error, Result};
use crate::model::aerodynamics::{AeroModel, Ambient};
use crate::model::equations::{residual_with_trig, row, InputVector, RigidAircraft, StateVector};
use crate::model::kinematics::EulerTrig;
use crate::model::scalar::{lift, sin_cos, Scalar};
use nalgebra::{Matrix3, SVector, Vector3};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Rule {
    None,
    TurnFromLoadFactor,
    PullUpFromLoadFactor,
}

#[derive(Debug, Clone, Copy)]
pub(super) struct Setup<const N: usize> {
    pub(super) free: [TrimVariable; N],
    pub(super) eqs: [Constraint; N],
    pub(super) theta_from_gamma: bool,
    /// `phi` and `theta` from the coordination and climb-rate constraints
    /// in closed form ([`coordinated_turn_attitude`]) instead of being
    /// unknowns: the reduced form of a coordinated turn of given rate.
    pub(super) turn_attitude: bool,
    pub(super) rule: Rule,
}

impl Setup<3> {
    /// Straight flight (and the pull-up, by its `rule`): the unknowns
    /// `alpha, de, dT` for `U' = W' = q' = 0`, `theta = alpha + gamma`.
    pub(super) fn straight(rule: Rule) -> Self {
        use TrimVariable as T;
        Self {
            free: [T::Alpha, T::De, T::DT],
            eqs: [
                Constraint::Dynamics(row::X),
                Constraint::Dynamics(row::Z),
                Constraint::Dynamics(row::M),
            ],
            theta_from_gamma: true,
            turn_attitude: false,
            rule,
        }
    }
}

/// The parameters of the equations: the base point (fixed values) and the
/// condition's numbers, in the scalar `D`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Params<D> {
    pub(super) base: TrimPoint<D>,
    pub(super) speed: D,
    pub(super) gamma: D,
    pub(super) load_factor: D,
    /// The ambient air (density, and altitude and speed of sound where
    /// known) from the trim's atmosphere at its altitude.
    pub(super) air: Ambient<D>,
}

impl Params<f64> {
    pub(super) fn lifted<D: Scalar>(&self) -> Params<D> {
        Params {
            base: self.base.lifted(),
            speed: lift(self.speed),
            gamma: lift(self.gamma),
            load_factor: lift(self.load_factor),
            air: self.air.lifted(),
        }
    }
}

/// Row scaling to accelerations: `1/m` on the force rows, `J^-1` on the
/// moment rows.
#[derive(Debug, Clone, Copy)]
pub(super) struct RowScale {
    inv_m: f64,
    jinv: Matrix3<f64>,
}

impl RowScale {
    pub(super) fn of(mass: &crate::model::rigid_body::MassProperties) -> Result<Self> {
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
    pub(super) fn apply<D: Scalar>(&self, f: &StateVector<D>) -> StateVector<D> {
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
pub(super) fn point_of<D: Scalar, const N: usize>(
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

/// Climb rate `h' = U sin(theta) - V sin(phi) cos(theta) - W cos(phi)
/// cos(theta)` (m/s) of a state.
pub fn climb_rate<D: Scalar>(x: &StateVector<D>) -> D {
    climb_rate_trig(x, &EulerTrig::of(&Vector3::new(x[6], x[7], x[8])))
}

/// [`climb_rate`] with the sines and cosines of the state's `phi`, `theta`.
#[inline]
pub(super) fn climb_rate_trig<D: Scalar>(x: &StateVector<D>, t: &EulerTrig<D>) -> D {
    x[0] * t.st - x[1] * t.sf * t.ct - x[2] * t.cf * t.ct
}

/// Lateral load factor from the kinematics, `n_y = (V' + r U - p W) / g -
/// cos(theta) sin(phi)`: the body-y specific force over `g`.
pub(super) fn lateral_load<D: Scalar>(
    x: &StateVector<D>,
    xd: &StateVector<D>,
    g: f64,
    t: &EulerTrig<D>,
) -> D {
    (xd[1] + x[5] * x[0] - x[3] * x[2]) * (1.0 / g) - t.ct * t.sf
}

/// `Y / (m g)` from the scaled residual rows `f` without another
/// evaluation of the model: the body-y row is `f_y = V' + r U - p W - g
/// cos(theta) sin(phi) - Y / m`, so `Y / (m g)` is the kinematic lateral
/// load factor minus `f_y / g` (equal up to rounding).
pub(super) fn side_load_from_row(
    x: &StateVector<f64>,
    xd: &StateVector<f64>,
    g: f64,
    t: &EulerTrig<f64>,
    f: &StateVector<f64>,
) -> f64 {
    lateral_load(x, xd, g, t) - f[row::Y] / g
}

#[inline(always)]
pub(super) fn equations<D: Scalar, A: AeroModel, const N: usize>(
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
pub(super) struct Evaluated<D> {
    pub(super) point: TrimPoint<D>,
    pub(super) x: StateVector<D>,
    pub(super) xd: StateVector<D>,
    pub(super) u: InputVector<D>,
    pub(super) trig: EulerTrig<D>,
    pub(super) rows: StateVector<D>,
}

/// The trim equations at `z` and what they were computed from (reused for
/// the report of a converged trim).
#[inline(always)]
pub(super) fn equations_and_rows<D: Scalar, A: AeroModel, const N: usize>(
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
        par.air,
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

/// What the built-in conditions become.
pub(super) enum Built {
    S3(Setup<3>),
    S7(Setup<7>),
    S8(Setup<8>),
}

/// The setup and parameters of a built-in condition from `start` in the
/// ambient air `air`; `cold` (no start given) adds the coordinated-turn
/// bank of a turn given by its rate or load factor (see
/// [`TrimOptions::start`]).
pub(super) fn build(
    cond: &FlightCondition,
    air: Ambient<f64>,
    g: f64,
    start: &TrimPoint,
    cold: bool,
) -> (Built, Params<f64>) {
    use Constraint as C;
    use TrimVariable as T;
    let dynamics = Constraint::DYNAMICS;
    let mut base = *start;
    base.airspeed = cond.airspeed;
    let mut load_factor = 1.0;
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
            Built::S3(Setup::straight(rule))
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
            air,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::aerodynamics::AirData;
    use crate::model::equations::residual;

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
            let air = AirData::new(
                Vector3::new(x[0], x[1], x[2]),
                Vector3::new(x[3], x[4], x[5]),
                Vector3::new(xd[0], xd[1], xd[2]),
                u,
                Ambient::density(1.1),
            );
            let y = rigid.aero.actions(&air).force[1] / (ac.mass.m * ac.g);
            let from_row = side_load_from_row(&x, &xd, ac.g, &trig, &f);
            assert!(y.abs() > 1e-3, "state {n}: side force too small to test");
            assert!(
                (from_row - y).abs() <= 1e-12 * y.abs().max(1.0),
                "state {n}: {from_row} against {y}"
            );
        }
    }
}
