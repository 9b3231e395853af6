//! The nonlinear aircraft the trim solver works on: mass, geometry, a model
//! of the actions, control limits and gravity; the rigid aircraft of (2.36)
//! at a given air density.

use super::checks::ControlLimits;
use crate::aero::stability_derivatives::Geometry;
use crate::error::{Error, Result};
use crate::model::aerodynamics::{AeroModel, Ambient};
use crate::model::atmosphere::{Atmosphere, Isa};
use crate::model::equations::RigidAircraft;
use crate::model::rigid_body::MassProperties;

/// A nonlinear aircraft: mass properties, geometry, a model of the
/// aerodynamic and propulsive actions, control limits and gravity. It
/// becomes the rigid aircraft of (2.36) at a given air density.
#[derive(Debug, Clone, PartialEq)]
pub struct NonlinearAircraft<A> {
    /// A name, for outputs.
    pub name: String,
    /// Mass and inertia at G, body axes (2.24).
    pub mass: MassProperties,
    /// Reference geometry (for the build-up model, the same as its own).
    pub geometry: Geometry,
    /// The model of the aerodynamic and propulsive actions.
    pub aero: A,
    /// Control limits.
    pub limits: ControlLimits,
    /// Gravitational acceleration `g` (m/s^2).
    pub g: f64,
}

impl<A> NonlinearAircraft<A> {
    /// The same aircraft (mass, geometry, limits, `g`) with its model
    /// mapped by `f`.
    pub fn map_model<B>(self, f: impl FnOnce(A) -> B) -> NonlinearAircraft<B> {
        NonlinearAircraft {
            name: self.name,
            mass: self.mass,
            geometry: self.geometry,
            aero: f(self.aero),
            limits: self.limits,
            g: self.g,
        }
    }
}

impl<A: AeroModel> NonlinearAircraft<A> {
    /// The rigid aircraft (2.36) at air density `rho` (kg/m^3), with no
    /// altitude and no speed of sound in its air data, borrowing the model.
    pub fn at_density(&self, rho: f64) -> RigidAircraft<&A> {
        self.in_air(Ambient::density(rho))
    }

    /// The rigid aircraft (2.36) in the ambient air `air` (density, and
    /// altitude and speed of sound where known), borrowing the model.
    #[inline(always)]
    pub fn in_air(&self, air: Ambient<f64>) -> RigidAircraft<&A> {
        RigidAircraft {
            mass: self.mass,
            g: self.g,
            rho: air.rho,
            altitude: air.altitude,
            speed_of_sound: air.speed_of_sound,
            aero: &self.aero,
        }
    }

    /// The rigid aircraft in the ISA at altitude `h` (m) (density, altitude
    /// and speed of sound); an altitude outside `[0, 20000]` m is
    /// [`Error::OutOfRange`].
    pub fn at_altitude(&self, h: f64) -> Result<RigidAircraft<&A>> {
        self.at_altitude_in(h, &Isa)
    }

    /// The rigid aircraft in the atmosphere `atm` at altitude `h` (m): its
    /// [`Atmosphere::check_altitude`] error outside the model's range.
    pub fn at_altitude_in<M: Atmosphere>(&self, h: f64, atm: &M) -> Result<RigidAircraft<&A>> {
        atm.check_altitude(h)?;
        Ok(self.in_air(atm.ambient(h)))
    }

    /// Validate mass, geometry, limits and `g`.
    pub fn validate(&self) -> Result<()> {
        self.mass.validate()?;
        self.geometry.validate()?;
        self.limits.validate()?;
        if !(self.g.is_finite() && self.g >= 0.0) {
            return Err(Error::InvalidParameter {
                field: "g".into(),
                reason: format!(
                    "must be finite and non-negative (at least 0 m/s^2), got {}",
                    crate::text::compact(self.g)
                ),
            });
        }
        Ok(())
    }
}
