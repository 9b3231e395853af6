//! The built-in properties of a JSBSim model: the air data, attitude and
//! atmosphere that FGAuxiliary, FGAtmosphere and FGPropagate publish, in
//! JSBSim's names and units, computed generically from the crate's
//! [`AirData`] (body axes at G, SI) with the same formulas:
//!
//! * `alpha = atan2(w, u)`, `beta = atan2(v, sqrt(u^2 + w^2))` (rad),
//!   `alphadot = (u w' - w u') / (u^2 + w^2)`, `betadot = (v' V - v V') /
//!   (V sqrt(u^2 + w^2))` with `V' = (u u' + v v' + w w') / V` (rad/s);
//! * `qbar = rho V^2 / 2` (lbf/ft^2), `bi2vel = b / (2 V)`, `ci2vel = cbar /
//!   (2 V)` (s), `mach = V / a`;
//! * rates relative to the air equal the body rates (no wind).
//!
//! Altitudes: the air data's altitude (m, above the terrain at sea level)
//! is JSBSim's `position/h-sl-ft` and `position/h-agl-ft`, and the ground
//! effect's `aero/h_b-cg-ft` is it over the span; `aero/h_b-mac-ft` is the
//! height of the aerodynamic reference point over the span, `(h - z_rp) /
//! b` with `z_rp` its body z from the CG (FGAuxiliary's `Tb2l RPBody` at
//! wings level and zero pitch: the air data hold no attitude); a
//! condition at a fixed density has no altitude, and these are then those
//! of sea level (as is the speed of sound, 340.294 m/s).

use super::{FT, SLUG_FT3};
use crate::model::aerodynamics::AirData;
use crate::model::scalar::{atan2, lift, Scalar};

/// The lowest airspeed (m/s) at which a JSBSim aircraft is evaluated: its
/// air data divide by the airspeed.
pub const MIN_AIRSPEED: f64 = 0.01;

/// The ISA's speed of sound at sea level (m/s), for a condition that has
/// none.
pub const SEA_LEVEL_SPEED_OF_SOUND: f64 = 340.29398;

macro_rules! builtins {
    ($($(#[$doc:meta])* $var:ident => $name:literal,)*) => {
        /// A built-in property (see the module docs for the formulas).
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum Builtin {
            $($(#[$doc])* $var,)*
        }

        impl Builtin {
            /// Every built-in property.
            pub const ALL: &'static [Builtin] = &[$(Builtin::$var,)*];

            /// The property's JSBSim name.
            pub fn name(self) -> &'static str {
                match self {
                    $(Builtin::$var => $name,)*
                }
            }

            /// The built-in property of this name, if there is one.
            pub fn from_name(name: &str) -> Option<Builtin> {
                match name {
                    $($name => Some(Builtin::$var),)*
                    _ => None,
                }
            }
        }
    };
}

builtins! {
    /// Angle of attack (rad).
    AlphaRad => "aero/alpha-rad",
    /// Angle of attack (deg).
    AlphaDeg => "aero/alpha-deg",
    /// Sideslip angle (rad).
    BetaRad => "aero/beta-rad",
    /// Sideslip angle (deg).
    BetaDeg => "aero/beta-deg",
    /// `|beta|` (rad).
    MagBetaRad => "aero/mag-beta-rad",
    /// `|beta|` (deg).
    MagBetaDeg => "aero/mag-beta-deg",
    /// Rate of the angle of attack (rad/s).
    AlphaDotRad => "aero/alphadot-rad_sec",
    /// Rate of the angle of attack (deg/s).
    AlphaDotDeg => "aero/alphadot-deg_sec",
    /// Rate of the sideslip angle (rad/s).
    BetaDotRad => "aero/betadot-rad_sec",
    /// Rate of the sideslip angle (deg/s).
    BetaDotDeg => "aero/betadot-deg_sec",
    /// Dynamic pressure (lbf/ft^2).
    Qbar => "aero/qbar-psf",
    /// Dynamic pressure of the velocity in the x-z plane (lbf/ft^2).
    QbarUw => "aero/qbarUW-psf",
    /// Dynamic pressure of the velocity in the x-y plane (lbf/ft^2).
    QbarUv => "aero/qbarUV-psf",
    /// `b / (2 V)` (s).
    Bi2Vel => "aero/bi2vel",
    /// `cbar / (2 V)` (s).
    Ci2Vel => "aero/ci2vel",
    /// `qbar S` (lbf).
    QbarArea => "aero/qbar-area",
    /// Height of the CG above the ground over the span (1).
    HbCg => "aero/h_b-cg-ft",
    /// Height of the aerodynamic reference point above the ground over the span (1).
    HbMac => "aero/h_b-mac-ft",
    /// Body velocity relative to the air, x (ft/s).
    UAero => "velocities/u-aero-fps",
    /// Body velocity relative to the air, y (ft/s).
    VAero => "velocities/v-aero-fps",
    /// Body velocity relative to the air, z (ft/s).
    WAero => "velocities/w-aero-fps",
    /// Airspeed (ft/s).
    Vt => "velocities/vt-fps",
    /// Mach number (1).
    Mach => "velocities/mach",
    /// Roll rate relative to the air (rad/s).
    PAero => "velocities/p-aero-rad_sec",
    /// Pitch rate relative to the air (rad/s).
    QAero => "velocities/q-aero-rad_sec",
    /// Yaw rate relative to the air (rad/s).
    RAero => "velocities/r-aero-rad_sec",
    /// Roll rate (rad/s).
    P => "velocities/p-rad_sec",
    /// Pitch rate (rad/s).
    Q => "velocities/q-rad_sec",
    /// Yaw rate (rad/s).
    R => "velocities/r-rad_sec",
    /// Air density (slug/ft^3).
    Rho => "atmosphere/rho-slugs_ft3",
    /// Speed of sound (ft/s).
    SoundSpeed => "atmosphere/a-fps",
    /// Altitude above sea level (ft).
    HSl => "position/h-sl-ft",
    /// Altitude above sea level (m).
    HSlMeters => "position/h-sl-meters",
    /// Altitude above the ground (ft).
    HAgl => "position/h-agl-ft",
    /// Equivalent airspeed (kt): `sqrt(2 qbar / rho_SL)` with JSBSim's
    /// standard-day sea-level density.
    VeKts => "velocities/ve-kts",
    /// Reynolds number on the chord (1): `V cbar / nu`, the kinematic
    /// viscosity by Sutherland's law at the temperature of the speed of
    /// sound (FGAtmosphere's constants).
    Reynolds => "aero/Re",
}

/// JSBSim's kilograms-to-slugs factor (FGJSBBase).
const KG_TO_SLUG: f64 = 0.06852168;
/// JSBSim's gas constant of dry air `Reng0 = Rstar / Mair` (ft lbf / (slug
/// R)), computed as FGAtmosphere does.
fn reng0() -> f64 {
    let rstar = 8.31432 * KG_TO_SLUG / (FT * FT * 1.8);
    let mair = 28.9645 * KG_TO_SLUG / 1000.0;
    rstar / mair
}

/// The air data of one evaluation in JSBSim's units, from which the
/// built-in properties are read.
#[derive(Debug, Clone, Copy)]
pub struct Flight<D> {
    /// Body velocity relative to the air (ft/s).
    pub uvw: [D; 3],
    /// Airspeed (ft/s).
    pub vt: D,
    /// Angle of attack (rad).
    pub alpha: D,
    /// Sideslip (rad).
    pub beta: D,
    /// `cos alpha`, `sin alpha`, `cos beta`, `sin beta`.
    pub cos_alpha: D,
    /// `sin alpha`.
    pub sin_alpha: D,
    /// `cos beta`.
    pub cos_beta: D,
    /// `sin beta`.
    pub sin_beta: D,
    /// Rate of alpha (rad/s).
    pub alphadot: D,
    /// Rate of beta (rad/s).
    pub betadot: D,
    /// Body rates (rad/s).
    pub pqr: [D; 3],
    /// Density (slug/ft^3).
    pub rho: D,
    /// Speed of sound (ft/s).
    pub sound: D,
    /// Altitude (ft).
    pub h: D,
    /// `S` (ft^2), `b` (ft), `cbar` (ft).
    pub metrics: [f64; 3],
    /// The body z of the aerodynamic reference point from the CG (ft,
    /// down), for `aero/h_b-mac-ft`.
    pub rp_z: f64,
}

impl<D: Scalar> Flight<D> {
    /// The air data in JSBSim's units; `metrics` are `S` (ft^2), `b`,
    /// `cbar` (ft).
    #[inline]
    pub fn new(air: &AirData<D>, metrics: [f64; 3], rp_z: f64) -> Self {
        let k = 1.0 / FT;
        let (u, v, w) = (air.v[0] * k, air.v[1] * k, air.v[2] * k);
        let (ud, vd, wd) = (air.v_dot[0] * k, air.v_dot[1] * k, air.v_dot[2] * k);
        let uw2 = u * u + w * w;
        let uw = uw2.sqrt();
        let vt2 = uw2 + v * v;
        let vt = vt2.sqrt();
        let alpha = atan2(w, u);
        let beta = atan2(v, uw);
        let vtd = (u * ud + v * vd + w * wd) / vt;
        Flight {
            uvw: [u, v, w],
            vt,
            alpha,
            beta,
            cos_alpha: u / uw,
            sin_alpha: w / uw,
            cos_beta: uw / vt,
            sin_beta: v / vt,
            alphadot: (u * wd - w * ud) / uw2,
            betadot: (vd * vt - v * vtd) / (vt * uw),
            pqr: [air.omega[0], air.omega[1], air.omega[2]],
            rho: air.rho * (1.0 / SLUG_FT3),
            sound: air.speed_of_sound.unwrap_or(lift(SEA_LEVEL_SPEED_OF_SOUND)) * k,
            h: air.altitude.unwrap_or(lift(0.0)) * k,
            metrics,
            rp_z,
        }
    }

    /// The value of a built-in property.
    pub fn value(&self, b: Builtin) -> D {
        let deg = 180.0 / std::f64::consts::PI;
        let abs = super::expr::abs::<D>;
        let [u, v, w] = self.uvw;
        match b {
            Builtin::AlphaRad => self.alpha,
            Builtin::AlphaDeg => self.alpha * deg,
            Builtin::BetaRad => self.beta,
            Builtin::BetaDeg => self.beta * deg,
            Builtin::MagBetaRad => abs(self.beta),
            Builtin::MagBetaDeg => abs(self.beta) * deg,
            Builtin::AlphaDotRad => self.alphadot,
            Builtin::AlphaDotDeg => self.alphadot * deg,
            Builtin::BetaDotRad => self.betadot,
            Builtin::BetaDotDeg => self.betadot * deg,
            Builtin::Qbar => self.rho * self.vt * self.vt * 0.5,
            Builtin::QbarUw => self.rho * (u * u + w * w) * 0.5,
            Builtin::QbarUv => self.rho * (u * u + v * v) * 0.5,
            Builtin::Bi2Vel => self.vt.recip() * (0.5 * self.metrics[1]),
            Builtin::Ci2Vel => self.vt.recip() * (0.5 * self.metrics[2]),
            Builtin::QbarArea => self.rho * self.vt * self.vt * (0.5 * self.metrics[0]),
            Builtin::HbCg => self.h * (1.0 / self.metrics[1]),
            Builtin::HbMac => (self.h - self.rp_z) * (1.0 / self.metrics[1]),
            Builtin::UAero => u,
            Builtin::VAero => v,
            Builtin::WAero => w,
            Builtin::Vt => self.vt,
            Builtin::Mach => self.vt / self.sound,
            Builtin::PAero | Builtin::P => self.pqr[0],
            Builtin::QAero | Builtin::Q => self.pqr[1],
            Builtin::RAero | Builtin::R => self.pqr[2],
            Builtin::Rho => self.rho,
            Builtin::SoundSpeed => self.sound,
            Builtin::HSl | Builtin::HAgl => self.h,
            Builtin::HSlMeters => self.h * FT,
            Builtin::VeKts => {
                let rho_sl = 2116.228 / (reng0() * 518.67);
                let fps_to_kts = 1.0 / (1852.0 / (3600.0 * FT));
                (self.rho * self.vt * self.vt * 0.5 * (2.0 / rho_sl)).sqrt() * fps_to_kts
            }
            Builtin::Reynolds => {
                let t = self.sound * self.sound * (1.0 / (1.4 * reng0()));
                let mu = t.powf(1.5) * 2.269690e-08 / (t + 198.72);
                self.vt * self.metrics[2] * self.rho / mu
            }
        }
    }
}
