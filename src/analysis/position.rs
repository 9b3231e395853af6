//! The 12-state model: the chapter's 9 states plus the NED position of the
//! centre of gravity (north, east, down; m), with the air density following
//! the altitude `h = -down` through the ISA (so the linearization has the
//! height mode).
//!
//! Residual rows 10 to 12 are the navigation equations `p_NED' - R321^T v =
//! 0` (the body velocity rotated to NED with the rotation of (2.34)); rows 1
//! to 9 are those of (2.36) ([`crate::model::equations::residual_with`]) with `rho =
//! rho_ISA(-down)`. The 9-state model stays the default; its rows and
//! columns are the upper-left blocks of this one at the same point (test
//! `tests/all/position.rs`). The density's derivative is one-sided at the
//! tropopause (11 km).

use crate::aero::buildup::NonlinearAircraft;
use crate::analysis::linearize::{jacobians, reference_xdot, ImplicitSystem, Linearization};
use crate::error::Result;
use crate::model::aerodynamics::AeroModel;
use crate::model::atmosphere::{self, Atmosphere, Isa};
use crate::model::equations::{residual_with, state, N_STATES};
use crate::model::kinematics::body_to_ned;
use crate::model::scalar::{lift, Scalar};
use nalgebra::{SVector, Vector3};

/// Number of states of the 12-state model.
pub const N_STATES_12: usize = 12;

/// Index of the north position (m).
pub const NORTH: usize = 9;
/// Index of the east position (m).
pub const EAST: usize = 10;
/// Index of the down position (m); the altitude is `-down`.
pub const DOWN: usize = 11;

/// State names of the 12-state model.
pub const NAMES_12: [&str; 12] = [
    "U", "V", "W", "p", "q", "r", "phi", "theta", "psi", "north", "east", "down",
];

/// A nonlinear aircraft with position states and altitude-dependent density.
#[derive(Debug, Clone, Copy)]
pub struct Positioned<'a, A> {
    /// The aircraft.
    pub aircraft: &'a NonlinearAircraft<A>,
}

impl<A: AeroModel> ImplicitSystem<N_STATES_12, 4> for Positioned<'_, A> {
    fn residual<D: Scalar>(
        &self,
        xdot: &SVector<D, N_STATES_12>,
        x: &SVector<D, N_STATES_12>,
        u: &SVector<D, 4>,
    ) -> SVector<D, N_STATES_12> {
        let ac = self.aircraft;
        let x9: SVector<D, N_STATES> = x.fixed_rows::<N_STATES>(0).into_owned();
        let xd9: SVector<D, N_STATES> = xdot.fixed_rows::<N_STATES>(0).into_owned();
        // density and speed of sound follow the altitude `-down` inside the
        // Jacobian (the altitude and speed of sound of the air data are
        // scalars `D` for this)
        let air = Isa.ambient(-x[DOWN]);
        let j = ac.mass.inertia().map(lift::<D>);
        let f9 = residual_with(
            lift(ac.mass.m),
            &j,
            lift(ac.mass.m * ac.g),
            air,
            |air| ac.aero.actions(air),
            &xd9,
            &x9,
            u,
        );
        let e = Vector3::new(x[state::PHI], x[state::THETA], x[state::PSI]);
        let v = Vector3::new(x[state::U], x[state::V], x[state::W]);
        let vn = crate::model::rigid_body::mat_vec(&body_to_ned(&e), &v);
        let mut f = SVector::<D, N_STATES_12>::zeros();
        f.fixed_rows_mut::<N_STATES>(0).copy_from(&f9);
        for k in 0..3 {
            f[NORTH + k] = xdot[NORTH + k] - vn[k];
        }
        f
    }
}

/// The 12-state state vector of a 9-state state at a position (m, NED).
pub fn state12(
    x9: &SVector<f64, N_STATES>,
    north: f64,
    east: f64,
    altitude: f64,
) -> SVector<f64, 12> {
    let mut x = SVector::<f64, 12>::zeros();
    x.fixed_rows_mut::<N_STATES>(0).copy_from(x9);
    x[NORTH] = north;
    x[EAST] = east;
    x[DOWN] = -altitude;
    x
}

/// Linearize the 12-state model at `(x0, u0)`: the reference derivative has
/// zero accelerations, `e0' = S321^-1 omega0` and `p_NED' = R^T v0`. Fails on
/// an altitude outside the ISA table or at the Euler singularity.
pub fn linearize12<A: AeroModel>(
    ac: &NonlinearAircraft<A>,
    x0: &SVector<f64, 12>,
    u0: &SVector<f64, 4>,
) -> Result<Linearization<12, 4>> {
    atmosphere::check_altitude(-x0[DOWN])?;
    let x9: SVector<f64, N_STATES> = x0.fixed_rows::<N_STATES>(0).into_owned();
    let xd9 = reference_xdot(&x9)?;
    let e = Vector3::new(x0[state::PHI], x0[state::THETA], x0[state::PSI]);
    let v = Vector3::new(x0[state::U], x0[state::V], x0[state::W]);
    let vn = body_to_ned(&e) * v;
    let mut xd = SVector::<f64, 12>::zeros();
    xd.fixed_rows_mut::<N_STATES>(0).copy_from(&xd9);
    for k in 0..3 {
        xd[NORTH + k] = vn[k];
    }
    let sys = Positioned { aircraft: ac };
    let (m, k, u) = jacobians(&sys, &xd, x0, u0);
    Linearization::from_mku(NAMES_12, crate::model::equations::input::NAMES, m, k, u)
}
