//! The International Standard Atmosphere from 0 to 20 km: the troposphere
//! and the isothermal layer above the tropopause, generic over the scalar so
//! that density can vary with altitude inside a Jacobian.
//!
//! Altitude `h` (m) is geopotential altitude above mean sea level, as in the
//! ISA and the bench README (for a flat-Earth model with constant `g` the
//! difference from geometric altitude does not arise; to compare with tables
//! in geometric altitude `z`, use [`geopotential_altitude`]).
//!
//! * Troposphere, `0 <= h <= 11000 m`, exactly the bench formulas:
//!   `T = 288.15 - 0.0065 h` (K), `rho = 1.225 (T / 288.15)^4.25588`
//!   (kg/m^3).
//! * Isothermal layer, `11000 m < h <= 20000 m`: `T = 216.65 K`,
//!   `rho = rho11 exp(-g0 (h - 11000) / (R T11))` with `rho11` the
//!   tropospheric formula at 11000 m, so density and temperature are
//!   continuous at the tropopause; `g0 = 9.80665 m/s^2`,
//!   `R = 287.05287 J/(kg K)` (ISO 2533 / U.S. Standard Atmosphere 1976).
//!
//! # The kink at 11 km
//!
//! Density is continuous at `h = 11000 m` but its slope is not: the
//! temperature gradient jumps from `-0.0065 K/m` to `0`, so
//! `d ln(rho)/dh` jumps from `-4.25588 * 0.0065 / 216.65 = -1.277e-4 1/m`
//! to `-g0 / (R T11) = -1.577e-4 1/m`. Dual numbers see only the branch
//! taken by the real part: **at exactly 11000 m the derivative is the
//! tropospheric one (from below)**; above it is the isothermal one. A trim
//! at exactly 11000 m reports this in its list of one-sided derivatives.
//!
//! The evaluation functions ([`temperature`], [`density`], [`pressure`]) are
//! infallible and defined for any `h`; callers check the range first with
//! [`check_altitude`] (the trim solver does).
//!
//! ```
//! use flightlin::model::atmosphere::{check_altitude, density};
//! check_altitude(1000.0).unwrap();
//! let rho: f64 = density(1000.0);
//! assert!((rho - 1.1116).abs() < 1e-4);
//! assert!(check_altitude(25_000.0).is_err());
//! ```

use crate::error::{Error, Result};
use crate::model::scalar::{lift, Scalar};

/// Sea-level density `rho0` (kg/m^3); also the reference of the thrust
/// density ratio `rho / 1.225`.
pub const RHO0: f64 = 1.225;
/// Sea-level temperature `T0` (K).
pub const T0: f64 = 288.15;
/// Tropospheric lapse rate `L` (K/m): `T = T0 - L h`.
pub const LAPSE_RATE: f64 = 0.0065;
/// Density exponent of the troposphere, `g0 / (R L) - 1`, as the bench
/// README writes it: `rho = rho0 (T/T0)^4.25588`.
pub const DENSITY_EXPONENT: f64 = 4.25588;
/// Altitude of the tropopause (m), where the isothermal layer begins.
pub const TROPOPAUSE: f64 = 11_000.0;
/// Temperature of the isothermal layer `T11` (K).
pub const T11: f64 = 216.65;
/// Specific gas constant of air `R` (J/(kg K)), ISO 2533 / USSA 1976.
pub const R_AIR: f64 = 287.05287;
/// Standard gravity `g0` (m/s^2) of the hydrostatic equation.
pub const G0: f64 = 9.80665;
/// Lowest altitude of the model (m).
pub const MIN_ALTITUDE: f64 = 0.0;
/// Highest altitude of the model (m).
pub const MAX_ALTITUDE: f64 = 20_000.0;
/// Effective Earth radius of the geopotential conversion (m), USSA 1976.
pub const EARTH_RADIUS: f64 = 6_356_766.0;

/// Check that an altitude (m) lies in the model's range `[0, 20000]`:
/// [`Error::OutOfRange`] with field `altitude` otherwise (also for NaN).
pub fn check_altitude(h: f64) -> Result<()> {
    if (MIN_ALTITUDE..=MAX_ALTITUDE).contains(&h) {
        Ok(())
    } else {
        Err(Error::OutOfRange {
            field: "altitude".into(),
            value: h,
            reason: format!(
                "the ISA model covers {MIN_ALTITUDE} to {MAX_ALTITUDE} m (troposphere and the isothermal layer)"
            ),
        })
    }
}

/// True when `h` (m) sits exactly on the tropopause, where the density's
/// derivative is one-sided (see the module docs).
pub fn on_kink(h: f64) -> bool {
    h == TROPOPAUSE
}

/// Density at the tropopause `rho11` (kg/m^3), from the tropospheric
/// formula at 11000 m, `1.225 (216.65 / 288.15)^4.25588` (the same
/// floating-point evaluation, so [`density`] is continuous there to the
/// last bit).
pub fn rho11() -> f64 {
    troposphere_density(TROPOPAUSE)
}

#[inline]
fn troposphere_density<D: Scalar>(h: D) -> D {
    ((lift::<D>(T0) - h * LAPSE_RATE) * (1.0 / T0)).powf(DENSITY_EXPONENT) * RHO0
}

/// Temperature `T(h)` (K) at geopotential altitude `h` (m): `288.15 -
/// 0.0065 h` up to 11000 m, `216.65` above. Derivative one-sided at 11000 m
/// (from below). Range not checked: see [`check_altitude`].
pub fn temperature<D: Scalar>(h: D) -> D {
    if h.re() <= TROPOPAUSE {
        lift::<D>(T0) - h * LAPSE_RATE
    } else {
        lift::<D>(T11)
    }
}

/// Density `rho(h)` (kg/m^3) at geopotential altitude `h` (m):
/// `1.225 (T/288.15)^4.25588` up to 11000 m, `rho11 exp(-g0 (h - 11000)/(R
/// T11))` above. Continuous at 11000 m, derivative one-sided there (from
/// below). Range not checked: see [`check_altitude`].
pub fn density<D: Scalar>(h: D) -> D {
    if h.re() <= TROPOPAUSE {
        troposphere_density(h)
    } else {
        ((h - TROPOPAUSE) * (-G0 / (R_AIR * T11))).exp() * rho11()
    }
}

/// Static pressure `p = rho R T` (Pa) at geopotential altitude `h` (m), the
/// ideal-gas law with the density and temperature of this model.
pub fn pressure<D: Scalar>(h: D) -> D {
    density(h) * temperature(h) * R_AIR
}

/// Speed of sound `a = sqrt(1.4 R T)` (m/s) at geopotential altitude `h` (m).
pub fn speed_of_sound<D: Scalar>(h: D) -> D {
    (temperature(h) * (1.4 * R_AIR)).sqrt()
}

/// Geopotential altitude `H = r0 z / (r0 + z)` (m) of a geometric altitude
/// `z` (m), `r0 = 6356766 m` (USSA 1976, eq. 18): for comparing with tables
/// given in geometric altitude.
pub fn geopotential_altitude(z: f64) -> f64 {
    EARTH_RADIUS * z / (EARTH_RADIUS + z)
}

/// Density (kg/m^3) at altitude `h` (m), range-checked: [`check_altitude`]
/// then [`density`].
pub fn density_checked(h: f64) -> Result<f64> {
    check_altitude(h)?;
    Ok(density(h))
}
