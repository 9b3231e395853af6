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
use crate::model::aerodynamics::Ambient;
use crate::model::scalar::{lift, Scalar};
use crate::model::symbolic::Cmp;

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
    D::select(
        h,
        Cmp::Le,
        TROPOPAUSE,
        || lift::<D>(T0) - h * LAPSE_RATE,
        || lift::<D>(T11),
    )
}

/// Density `rho(h)` (kg/m^3) at geopotential altitude `h` (m):
/// `1.225 (T/288.15)^4.25588` up to 11000 m, `rho11 exp(-g0 (h - 11000)/(R
/// T11))` above. Continuous at 11000 m, derivative one-sided there (from
/// below). Range not checked: see [`check_altitude`].
pub fn density<D: Scalar>(h: D) -> D {
    D::select(
        h,
        Cmp::Le,
        TROPOPAUSE,
        || troposphere_density(h),
        || ((h - TROPOPAUSE) * (-G0 / (R_AIR * T11))).exp() * rho11(),
    )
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

/// A model of the atmosphere: the air at an altitude. One required method,
/// pure and generic over the scalar so that density and speed of sound can
/// vary with altitude inside a Jacobian (the 12-state model, the altitude
/// tangent of a trim). The trims, linearizations and sweeps of a nonlinear
/// aircraft take one (`trim_in` and friends in `analysis::trim`);
/// their forms without it use [`Isa`].
///
/// ```
/// use flightlin::model::aerodynamics::Ambient;
/// use flightlin::model::atmosphere::Atmosphere;
/// use flightlin::model::scalar::{lift, Scalar};
///
/// /// An isothermal atmosphere at 250 K with a 8 km scale height.
/// struct Isothermal;
///
/// impl Atmosphere for Isothermal {
///     fn ambient<D: Scalar>(&self, h: D) -> Ambient<D> {
///         let rho = (h * (-1.0 / 8000.0)).exp() * 1.2;
///         Ambient::at(h, rho, lift::<D>((1.4 * 287.05287 * 250.0f64).sqrt()))
///     }
/// }
/// let air = Isothermal.ambient(8000.0);
/// assert!((air.rho - 1.2 / std::f64::consts::E).abs() < 1e-12);
/// ```
pub trait Atmosphere {
    /// The ambient air at geopotential altitude `h` (m): density (kg/m^3),
    /// and for an atmosphere `Ambient::at(h, rho, a)` with the altitude and
    /// the speed of sound `a` (m/s); a fixed density gives
    /// `Ambient::density(rho)` (no altitude, no speed of sound).
    fn ambient<D: Scalar>(&self, h: D) -> Ambient<D>;

    /// Check that the model covers altitude `h` (m): by default any finite
    /// altitude ([`Error::OutOfRange`] for NaN or infinity); [`Isa`] allows
    /// `[0, 20000]` m ([`check_altitude`]).
    fn check_altitude(&self, h: f64) -> Result<()> {
        if h.is_finite() {
            Ok(())
        } else {
            Err(Error::OutOfRange {
                field: "altitude".into(),
                value: h,
                reason: "must be finite (m)".into(),
            })
        }
    }

    /// A note when `h` (m) sits on a kink of the model, where its
    /// derivatives are one-sided (listed with a trim's one-sided
    /// derivatives); by default none, for [`Isa`] the tropopause
    /// ([`on_kink`]).
    fn one_sided(&self, _h: f64) -> Option<String> {
        None
    }
}

/// The International Standard Atmosphere of this module as an
/// [`Atmosphere`]: [`density`] and [`speed_of_sound`], range `[0, 20000]` m,
/// one-sided at the tropopause. The default of every trim, linearization
/// and sweep.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Isa;

impl Atmosphere for Isa {
    #[inline(always)]
    fn ambient<D: Scalar>(&self, h: D) -> Ambient<D> {
        Ambient::at(h, density(h), speed_of_sound(h))
    }

    fn check_altitude(&self, h: f64) -> Result<()> {
        check_altitude(h)
    }

    fn one_sided(&self, h: f64) -> Option<String> {
        on_kink(h).then(|| {
            "altitude = 11000 m is on the tropopause: density derivative one-sided (from below)"
                .into()
        })
    }
}

/// Lowest density accepted by [`FixedDensity::new`] (kg/m^3), about the ISA
/// density at 45 km.
pub const MIN_FIXED_DENSITY: f64 = 1e-3;
/// Highest density accepted by [`FixedDensity::new`] (kg/m^3), above any
/// air at the surface (about 1.5 kg/m^3 at -50 C and 1050 hPa).
pub const MAX_FIXED_DENSITY: f64 = 2.0;

/// A fixed air density, the same at every altitude, with no altitude and no
/// speed of sound in the air data ([`Ambient::density`]): a model that reads
/// the Mach number sees `None`. The condition's altitude is then only
/// recorded, and any finite altitude is accepted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedDensity {
    rho: f64,
}

impl FixedDensity {
    /// A fixed density `rho` (kg/m^3): [`Error::OutOfRange`] with field
    /// `density` unless finite and within `[MIN_FIXED_DENSITY,
    /// MAX_FIXED_DENSITY]`.
    pub fn new(rho: f64) -> Result<Self> {
        if (MIN_FIXED_DENSITY..=MAX_FIXED_DENSITY).contains(&rho) {
            Ok(Self { rho })
        } else {
            Err(Error::OutOfRange {
                field: "density".into(),
                value: rho,
                reason: format!(
                    "an air density must be finite and within {MIN_FIXED_DENSITY} to {MAX_FIXED_DENSITY} kg/m^3"
                ),
            })
        }
    }

    /// The density (kg/m^3).
    pub fn rho(&self) -> f64 {
        self.rho
    }
}

impl Atmosphere for FixedDensity {
    #[inline(always)]
    fn ambient<D: Scalar>(&self, _h: D) -> Ambient<D> {
        Ambient::density(lift(self.rho))
    }
}

impl<T: Atmosphere> Atmosphere for &T {
    #[inline(always)]
    fn ambient<D: Scalar>(&self, h: D) -> Ambient<D> {
        (**self).ambient(h)
    }

    fn check_altitude(&self, h: f64) -> Result<()> {
        (**self).check_altitude(h)
    }

    fn one_sided(&self, h: f64) -> Option<String> {
        (**self).one_sided(h)
    }
}
