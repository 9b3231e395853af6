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
use crate::model::symbolic::Cmp;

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
    /// Calibrated airspeed (kt): FGAuxiliary's `VcalibratedFromMach`, the
    /// pitot's impact pressure (isentropic below Mach 1, Rayleigh's normal
    /// shock above) read at the standard day's sea level.
    VcKts => "velocities/vc-kts",
    /// True airspeed (kt).
    VtrueKts => "velocities/vtrue-kts",
    /// Body velocity, x (ft/s): that relative to the air (no wind).
    U => "velocities/u-fps",
    /// Body velocity, y (ft/s): that relative to the air (no wind).
    V => "velocities/v-fps",
    /// Body velocity, z (ft/s): that relative to the air (no wind).
    W => "velocities/w-fps",
    /// Static pressure (lbf/ft^2): `rho a^2 / 1.4`, the pressure of
    /// FGAtmosphere's gas law at the density and speed of sound.
    Pressure => "atmosphere/P-psf",
    /// Temperature (R): `a^2 / (1.4 Reng0)`.
    Temperature => "atmosphere/T-R",
    /// Pressure over the standard day's sea-level pressure (1).
    Delta => "atmosphere/delta",
    /// Temperature over the standard day's sea-level temperature (1).
    Theta => "atmosphere/theta",
    /// Density over the standard day's sea-level density (1).
    Sigma => "atmosphere/sigma",
    /// Speed of sound over the standard day's sea-level value (1).
    SoundRatio => "atmosphere/a-ratio",
    /// The standard day's sea-level density (slug/ft^3).
    RhoSl => "atmosphere/rho-sl-slugs_ft3",
    /// The standard day's sea-level temperature (R).
    TemperatureSl => "atmosphere/T-sl-R",
    /// The standard day's sea-level speed of sound (ft/s).
    SoundSpeedSl => "atmosphere/a-sl-fps",
    /// Velocity north (ft/s), at zero attitude (see [`Builtin::at_zero_attitude`]).
    VNorth => "velocities/v-north-fps",
    /// Velocity east (ft/s), at zero attitude.
    VEast => "velocities/v-east-fps",
    /// Velocity down (ft/s), at zero attitude.
    VDown => "velocities/v-down-fps",
    /// Rate of climb (ft/s), at zero attitude.
    HDot => "velocities/h-dot-fps",
    /// Ground speed (ft/s), at zero attitude (no wind).
    Vg => "velocities/vg-fps",
    /// Density altitude (ft): the geometric altitude of the standard
    /// atmosphere with this density (FGStandardAtmosphere's
    /// `CalculateDensityAltitude`, layer by layer).
    DensityAltitude => "atmosphere/density-altitude",
}

impl Builtin {
    /// Whether the property depends on the attitude, which the air data do
    /// not hold: it is computed at zero attitude (wings level, zero pitch,
    /// heading north), where the local axes are the body axes.
    pub fn at_zero_attitude(self) -> bool {
        matches!(
            self,
            Builtin::VNorth | Builtin::VEast | Builtin::VDown | Builtin::HDot | Builtin::Vg
        )
    }
}

/// FGAtmosphere's ratio of specific heats.
const SH_RATIO: f64 = 1.4;
/// FGAtmosphere's standard-day sea-level pressure (lbf/ft^2).
const SL_PRESSURE: f64 = 2116.228;
/// FGAtmosphere's standard-day sea-level temperature (R).
const SL_TEMPERATURE: f64 = 518.67;
/// JSBSim's feet-per-second-to-knots factor (FGJSBBase).
const FPS_TO_KTS: f64 = 1.0 / (1852.0 / (3600.0 * FT));

/// The standard day's sea-level density (slug/ft^3), as FGAtmosphere
/// computes it.
fn rho_sl() -> f64 {
    SL_PRESSURE / (reng0() * SL_TEMPERATURE)
}

/// The standard day's sea-level speed of sound (ft/s).
fn sound_sl() -> f64 {
    (SH_RATIO * reng0() * SL_TEMPERATURE).sqrt()
}

/// FGStandardAtmosphere's temperature table: geopotential altitude (ft)
/// and temperature (R) at the base of each layer.
const STD_LAYERS: [(f64, f64); 9] = [
    (0.0, 518.67),
    (36089.2388, 389.97),
    (65616.7979, 389.97),
    (104986.8766, 411.57),
    (154199.4751, 487.17),
    (167322.8346, 487.17),
    (232939.6325, 386.37),
    (278385.8268, 336.5028),
    (298556.4304, 336.5028),
];

/// FGStandardAtmosphere's `g0` (ft/s^2).
const G0_FT: f64 = 9.80665 / FT;

/// FGStandardAtmosphere's Earth radius for geopotential altitude (ft).
const EARTH_RADIUS_FT: f64 = 6356766.0 / FT;

/// The standard atmosphere's lapse rate of each layer (R/ft) and density
/// at the base of each layer (slug/ft^3), computed once as
/// FGStandardAtmosphere does (`CalculateLapseRates`,
/// `CalculatePressureBreakpoints`, `CalculateStdDensityBreakpoints`).
fn std_layers() -> &'static ([f64; 8], [f64; 9]) {
    static LAYERS: std::sync::OnceLock<([f64; 8], [f64; 9])> = std::sync::OnceLock::new();
    LAYERS.get_or_init(compute_std_layers)
}

/// [`std_layers`], computed.
fn compute_std_layers() -> ([f64; 8], [f64; 9]) {
    let r = reng0();
    let mut lapse = [0.0; 8];
    for (b, l) in lapse.iter_mut().enumerate() {
        let ((h0, t0), (h1, t1)) = (STD_LAYERS[b], STD_LAYERS[b + 1]);
        *l = (t1 - t0) / (h1 - h0);
    }
    let mut p = [0.0; 9];
    p[0] = SL_PRESSURE;
    for b in 0..8 {
        let ((h0, tmb), (h1, _)) = (STD_LAYERS[b], STD_LAYERS[b + 1]);
        let dh = h1 - h0;
        p[b + 1] = if lapse[b] != 0.0 {
            let e = G0_FT / (r * lapse[b]);
            p[b] * (tmb / (tmb + lapse[b] * dh)).powf(e)
        } else {
            p[b] * (-G0_FT * dh / (r * tmb)).exp()
        };
    }
    let mut rho = [0.0; 9];
    for (i, d) in rho.iter_mut().enumerate() {
        *d = p[i] / (r * STD_LAYERS[i].1);
    }
    (lapse, rho)
}

/// FGStandardAtmosphere's `CalculateDensityAltitude(rho)`: the layer whose
/// base density is the first at or below `rho`, the barometric formula for
/// density solved for the geopotential altitude there, then the geometric
/// altitude (ft).
fn density_altitude<D: Scalar>(rho: D) -> D {
    let (lapse, base) = std_layers();
    let r = reng0();
    let layer = |b: usize| {
        let (hb, tmb) = STD_LAYERS[b];
        let (l, pb) = (lapse[b], base[b]);
        let h = if l != 0.0 {
            let e = -1.0 / (1.0 + G0_FT / (r * l));
            ((rho * (1.0 / pb)).powf(e) - 1.0) * (tmb / l) + hb
        } else {
            (rho * (1.0 / pb)).ln() * (-r * tmb / G0_FT) + hb
        };
        h * EARTH_RADIUS_FT / (-h + EARTH_RADIUS_FT)
    };
    // b = the first layer with rho >= the next one's base density, else 7
    let mut out = layer(7);
    for b in (0..7).rev() {
        out = D::select(rho, Cmp::Ge, base[b + 1], || layer(b), || out);
    }
    out
}

/// FGAuxiliary's `PitotTotalPressure(mach, p)`: isentropic below Mach 1,
/// behind a normal shock (Rayleigh's pitot formula) above.
fn pitot_total_pressure<D: Scalar>(mach: D, p: D) -> D {
    let (a, b) = ((SH_RATIO - 1.0) / 2.0, SH_RATIO / (SH_RATIO - 1.0));
    let (c, d) = (2.0 * b, 1.0 / (SH_RATIO - 1.0));
    let coeff = (0.5 * (SH_RATIO + 1.0)).powf(b) * ((SH_RATIO + 1.0) / (SH_RATIO - 1.0)).powf(d);
    D::select(
        mach,
        Cmp::Lt,
        1.0,
        || p * (mach * mach * a + 1.0).powf(b),
        || p * coeff * mach.powf(c) / (mach * mach * c - 1.0).powf(d),
    )
}

/// FGAuxiliary's `MachFromImpactPressure(qc, p)`: the isentropic Mach
/// number, refined by ten steps of the normal-shock relation above 1.
fn mach_from_impact_pressure<D: Scalar>(qc: D, p: f64) -> D {
    let (a, b) = (2.0 / (SH_RATIO - 1.0), (SH_RATIO - 1.0) / SH_RATIO);
    let (c, d) = (2.0 / b, 0.5 * a);
    let coeff = (0.5 * (SH_RATIO + 1.0)).powf(-0.25 * c)
        * (0.5 * (SH_RATIO + 1.0) / SH_RATIO).powf(-0.5 * d);
    let big_a = qc * (1.0 / p) + 1.0;
    let m0 = ((big_a.powf(b) - 1.0) * a).sqrt();
    D::select(
        m0,
        Cmp::Gt,
        1.0,
        || {
            let mut m = m0;
            for _ in 0..10 {
                m = (big_a * (-(m * m * c).recip() + 1.0).powf(d)).sqrt() * coeff;
            }
            m
        },
        || m0,
    )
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
                (self.rho * self.vt * self.vt * 0.5 * (2.0 / rho_sl())).sqrt() * FPS_TO_KTS
            }
            Builtin::Reynolds => {
                let t = self.value(Builtin::Temperature);
                let mu = t.powf(1.5) * 2.269690e-08 / (t + 198.72);
                self.vt * self.metrics[2] * self.rho / mu
            }
            Builtin::VcKts => {
                let p = self.value(Builtin::Pressure);
                let qc = pitot_total_pressure(self.vt / self.sound, p) - p;
                mach_from_impact_pressure(qc, SL_PRESSURE) * (sound_sl() * FPS_TO_KTS)
            }
            Builtin::VtrueKts => self.vt * FPS_TO_KTS,
            Builtin::U => u,
            Builtin::V => v,
            Builtin::W => w,
            Builtin::Pressure => self.rho * self.sound * self.sound * (1.0 / SH_RATIO),
            Builtin::Temperature => self.sound * self.sound * (1.0 / (SH_RATIO * reng0())),
            Builtin::Delta => self.value(Builtin::Pressure) * (1.0 / SL_PRESSURE),
            Builtin::Theta => self.value(Builtin::Temperature) * (1.0 / SL_TEMPERATURE),
            Builtin::Sigma => self.rho * (1.0 / rho_sl()),
            Builtin::SoundRatio => self.sound * (1.0 / sound_sl()),
            Builtin::RhoSl => lift(rho_sl()),
            Builtin::TemperatureSl => lift(SL_TEMPERATURE),
            Builtin::SoundSpeedSl => lift(sound_sl()),
            Builtin::VNorth => u,
            Builtin::VEast => v,
            Builtin::VDown => w,
            Builtin::HDot => -w,
            Builtin::Vg => (u * u + v * v).sqrt(),
            Builtin::DensityAltitude => density_altitude(self.rho),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::density_altitude;

    /// `atmosphere/rho-slugs_ft3` and `atmosphere/density-altitude` of
    /// JSBSim 1.3.3 (its Python package, the standard atmosphere, printed
    /// at `ic/h-sl-ft` = 0, 3000, 20000, 36089.2388, 40000, 65616.7979,
    /// 70000, 100000 ft): the same density altitudes from the same
    /// densities, in each layer and at the layers' bases.
    #[test]
    fn density_altitude_equals_jsbsims() {
        let jsbsim = [
            (0.0023769117527742576, 0.0),
            (0.002175180498847207, 3000.000000000004),
            (0.001267266057940496, 20000.000000003718),
            (0.000707834486542921, 36089.2388000004),
            (0.0005872788458015207, 40000.0),
            (0.00017251350672916008, 65616.79789999872),
            (0.00013920197169695707, 69999.9999999999),
            (3.3182274582540185e-05, 100000.00000000004),
        ];
        for (rho, h) in jsbsim {
            let got: f64 = density_altitude(rho);
            assert!(
                (got - h).abs() <= 1e-9 * h.max(1.0),
                "rho {rho}: {got} vs {h}"
            );
        }
    }
}
