//! The propulsive force of the build-up: `T = dT Tmax (rho / 1.225)^n`
//! along a thrust line ([`Thrust`]).

use crate::model::atmosphere;
use crate::model::scalar::Scalar;
use nalgebra::Vector3;

/// The propulsive force `T = dT Tmax (rho / 1.225)^n` along a thrust line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Thrust {
    /// Maximum thrust at sea-level density `Tmax` (N).
    pub tmax: f64,
    /// Exponent `n` of the density ratio `(rho / 1.225)^n`.
    pub density_exponent: f64,
    /// Unit vector of the thrust line, body axes.
    pub direction: Vector3<f64>,
    /// A point of the thrust line relative to G (m), body axes.
    pub position: Vector3<f64>,
}

impl Thrust {
    /// Thrust along body x through G with the density ratio to the power
    /// one (the trainer's model).
    pub fn along_x(tmax: f64) -> Self {
        Self {
            tmax,
            density_exponent: 1.0,
            direction: Vector3::x(),
            position: Vector3::zeros(),
        }
    }

    /// The thrust magnitude (N) at throttle `dt` and density `rho` (kg/m^3).
    #[inline]
    pub fn magnitude<D: Scalar>(&self, dt: D, rho: D) -> D {
        let ratio = if self.density_exponent == 1.0 {
            rho / atmosphere::RHO0
        } else {
            (rho / atmosphere::RHO0).powf(self.density_exponent)
        };
        dt * ratio * self.tmax
    }
}
