//! Checks at a (trimmed) point: a model's domain and one-sided derivatives
//! ([`ModelChecks`]), the build-up's air data ([`check_air_data`],
//! [`MIN_AIRSPEED`]) and the limits of the controls ([`ControlLimits`]).

use super::tables::{OutOfRangePolicy, Table};
use super::terms::Variable;
use super::BuildUp;
use crate::error::{Error, Result};
use crate::model::aerodynamics::{AirData, N_CONTROLS};
use crate::model::equations::InputVector;
use crate::model::symbolic::Sym;
use nalgebra::Vector3;

/// One bound of a model's domain in traced form, as a model reports it
/// ([`ModelChecks::traced_domain`]): inside when `lower <= quantity <=
/// upper`.
#[derive(Debug, Clone)]
pub struct TracedBound {
    /// What is bounded and why, e.g. `airspeed V_a (m/s) within [0.001,
    /// 1e150]`.
    pub description: String,
    /// The quantity, traced from the air data.
    pub quantity: Sym,
    /// Lowest value inside.
    pub lower: f64,
    /// Highest value inside.
    pub upper: f64,
}

/// Checks of a model's domain at a (trimmed) point, and the list of its
/// one-sided derivatives there. Both have default bodies (no checks, no
/// kinks), so a user model needs only `impl ModelChecks for MyModel {}`.
pub trait ModelChecks {
    /// `Ok` when the point lies where the model is defined; otherwise the
    /// typed error ([`Error::OutOfRange`]) naming the quantity.
    fn check_domain(&self, air: &AirData<f64>) -> Result<()> {
        let _ = air;
        Ok(())
    }

    /// Human-readable notes on the derivatives that are one-sided at this
    /// point (table breakpoints, kinks, clamped arguments).
    fn one_sided(&self, air: &AirData<f64>) -> Vec<String> {
        let _ = air;
        Vec::new()
    }

    /// `Ok` when the model can be trimmed and linearized at this airspeed
    /// (m/s); otherwise [`Error::OutOfRange`] naming the airspeed. For a
    /// check before a solve (the domain of the final point is
    /// [`ModelChecks::check_domain`]).
    fn check_airspeed(&self, airspeed: f64) -> Result<()> {
        let _ = airspeed;
        Ok(())
    }

    /// The bounds of [`ModelChecks::check_domain`] as traced quantities of
    /// the air data (symbolic, [`crate::model::symbolic::Sym`]), for
    /// generated code (`analysis::codegen`): the point is inside when every
    /// `lower <= quantity <= upper`. None by default.
    fn traced_domain(&self, air: &AirData<Sym>) -> Vec<TracedBound> {
        let _ = air;
        Vec::new()
    }

    /// Generated functions of the whole aircraft ([`GeneratedKernels`]):
    /// the trim equations in the unknowns of a trim, which the trim uses
    /// instead of dual numbers over the generic model, and the state-space
    /// form, which the sweep uses, when the aircraft's mass properties and
    /// gravity are those they were generated for. None by default.
    fn generated_kernels(&self) -> Option<&GeneratedKernels> {
        None
    }

    /// Why the model's values cannot be traced symbolically (for generated
    /// code), if so: a step solved numerically or rounded inside the
    /// model, whose traced value would hold only at the trace's sample
    /// point. None by default.
    fn untraceable(&self) -> Option<String> {
        None
    }

    /// The controls `(dT, de, da, dr)` a trim starts from when the caller
    /// gives no start, for a model whose inputs are not the bench start's
    /// (a throttle of 0.5, surfaces at 0): a thrust in newtons, say. None
    /// by default (the bench start).
    fn start_controls(&self) -> Option<[f64; N_CONTROLS]> {
        None
    }
}

impl<T: ModelChecks> ModelChecks for &T {
    fn check_domain(&self, air: &AirData<f64>) -> Result<()> {
        (**self).check_domain(air)
    }
    fn one_sided(&self, air: &AirData<f64>) -> Vec<String> {
        (**self).one_sided(air)
    }
    fn check_airspeed(&self, airspeed: f64) -> Result<()> {
        (**self).check_airspeed(airspeed)
    }
    fn traced_domain(&self, air: &AirData<Sym>) -> Vec<TracedBound> {
        (**self).traced_domain(air)
    }
    fn generated_kernels(&self) -> Option<&GeneratedKernels> {
        (**self).generated_kernels()
    }
    fn start_controls(&self) -> Option<[f64; N_CONTROLS]> {
        (**self).start_controls()
    }
}

/// `NAME::trim_level`: the scaled level-trim equations `(U', W', q')` in
/// m/s^2, m/s^2 and rad/s^2, at the unknowns `z = (alpha, de, dT)` (rad,
/// rad, throttle) and the parameters `p = (V, gamma, rho)` (m/s, rad,
/// kg/m^3), into the third argument; 0, or 1 if a result is not finite.
pub type TrimLevelFn = fn(&[f64; 3], &[f64; 3], &mut [f64; 3]) -> i32;
/// `NAME::trim_level_jacobian`: [`TrimLevelFn`] and its Jacobian in `z`
/// (3 x 3, column-major).
pub type TrimLevelJacobianFn = fn(&[f64; 3], &[f64; 3], &mut [f64; 3], &mut [f64; 9]) -> i32;
/// `NAME::trim_turn`: the six scaled accelerations `(U', V', W', p', q',
/// r')` of a steady coordinated turn in reduced form (bank and pitch from
/// the zero-lateral-load and climb-rate constraints in closed form) at `z
/// = (alpha, beta, dT, de, da, dr)` and `p = (V, gamma, rho, psi')` (m/s,
/// rad, kg/m^3, rad/s); 0, or 1 if a result is not finite.
pub type TrimTurnFn = fn(&[f64; 6], &[f64; 4], &mut [f64; 6]) -> i32;
/// `NAME::trim_turn_jacobian`: [`TrimTurnFn`] and its Jacobian in `z` (6 x
/// 6, column-major).
pub type TrimTurnJacobianFn = fn(&[f64; 6], &[f64; 4], &mut [f64; 6], &mut [f64; 36]) -> i32;

/// `NAME::state_space`: `M`, `K`, `U`, `A = -M^-1 K`, `B = M^-1 U` (2.42),
/// (2.103), column-major, at `(x', x, u; rho)`; 0, or 1 if an output is not
/// finite.
pub type StateSpaceFn = fn(
    &[f64; 9],
    &[f64; 9],
    &[f64; 4],
    f64,
    &mut [f64; 81],
    &mut [f64; 81],
    &mut [f64; 36],
    &mut [f64; 81],
    &mut [f64; 36],
) -> i32;

/// Generated functions of one aircraft (`flightlin codegen`) that the
/// crate's analyses run on: the trim equations (the trim's own generic
/// equations, (2.36a-f) scaled to accelerations with the level and turn
/// constraints, traced in the trim's unknowns) and the state-space form
/// (for the sweep), with the mass properties and gravity they were
/// generated with: they are used only for an aircraft with exactly these
/// (a changed mass falls back to dual numbers over the generic model).
#[derive(Debug, Clone, Copy)]
pub struct GeneratedKernels {
    /// Mass properties the kernels were generated with (kg, kg m^2).
    pub mass: crate::model::rigid_body::MassProperties,
    /// Gravity the kernels were generated with (m/s^2).
    pub g: f64,
    /// Straight flight (level or at a flight-path angle): `U' = W' = q' =
    /// 0` in `(alpha, de, dT)`, wings level, no sideslip.
    pub level: TrimLevelFn,
    /// [`GeneratedKernels::level`] with its Jacobian.
    pub level_jacobian: TrimLevelJacobianFn,
    /// The reduced coordinated turn of given rate.
    pub turn: TrimTurnFn,
    /// [`GeneratedKernels::turn`] with its Jacobian.
    pub turn_jacobian: TrimTurnJacobianFn,
    /// `M`, `K`, `U`, `A`, `B` in one call (column-major).
    pub state_space: StateSpaceFn,
}

impl GeneratedKernels {
    /// Whether the kernels were generated for an aircraft of these mass
    /// properties and gravity (exactly: they are constants of the code).
    pub fn fits(&self, mass: &crate::model::rigid_body::MassProperties, g: f64) -> bool {
        self.mass == *mass && self.g == g
    }
}

/// The lowest airspeed (m/s) at which the build-up's air data are used:
/// below it, or at `U = W = 0`, [`check_air_data`] refuses the point.
pub const MIN_AIRSPEED: f64 = 1e-3;

/// The highest airspeed (m/s) the build-up computes with: above it the
/// squares of the velocity in `V_a^2 = U^2 + V^2 + W^2` and the dynamic
/// pressure `rho V_a^2 / 2` (times the wing area and span) approach the
/// largest `f64`, about `1.8e308`, and overflow to infinity.
pub const MAX_AIRSPEED: f64 = 1e150;

/// Check that the build-up's air data have derivatives at the body velocity
/// `v = (U, V, W)` (m/s, body axes): `V_a = |v| = sqrt(U^2 + V^2 + W^2)`
/// and `alpha = atan2(W, U)` have none at `V_a = 0`, nor `alpha` and
/// `beta = asin(V / V_a)` at `U = W = 0`, and the nondimensional rates
/// `p b / (2 V_a)` blow up as `V_a -> 0`. [`Error::OutOfRange`] naming the
/// airspeed (a component not finite, `V_a` above [`MAX_AIRSPEED`] or below
/// [`MIN_AIRSPEED`], each message naming the bound it violates) or alpha
/// (`U = W = 0`); linearizing or trimming there would put NaN or inf in
/// the matrices.
pub fn check_air_data(v: &Vector3<f64>) -> Result<()> {
    let (u, vs, w) = (v[0], v[1], v[2]);
    if let Some((name, x)) = [("U", u), ("V", vs), ("W", w)]
        .into_iter()
        .find(|(_, x)| !x.is_finite())
    {
        return Err(Error::OutOfRange {
            field: "airspeed".into(),
            value: x,
            reason: format!(
                "the body velocity component {name} is not finite: the build-up model needs a \
                 finite airspeed of at least {MIN_AIRSPEED} m/s and at most {} m/s",
                crate::text::compact(MAX_AIRSPEED)
            ),
        });
    }
    // |v| without squaring, which would overflow to inf for huge components
    // (`hypot`); where the sum of squares is far inside both bounds, its
    // square root (within an ulp of it, and there no bound is near: the
    // decisions below are the same; two `hypot` calls cost about 25 ns of
    // a 700 ns trim)
    let s2 = u * u + vs * vs + w * w;
    let va = if s2 > 4e-6 && s2 < 1e298 {
        s2.sqrt()
    } else {
        u.hypot(w).hypot(vs)
    };
    if va > MAX_AIRSPEED {
        return Err(Error::OutOfRange {
            field: "airspeed".into(),
            value: va,
            reason: format!(
                "too large: the build-up model takes an airspeed of at most {} m/s (above it \
                 V_a^2 and the dynamic pressure rho V_a^2 / 2 overflow to infinity)",
                crate::text::compact(MAX_AIRSPEED)
            ),
        });
    }
    let uw2 = u * u + w * w;
    if va < MIN_AIRSPEED {
        return Err(Error::OutOfRange {
            field: "airspeed".into(),
            value: va,
            reason: format!(
                "too small: the build-up model needs an airspeed of at least {MIN_AIRSPEED} m/s: \
                 at V_a = 0 sqrt(U^2 + V^2 + W^2) and atan2(W, U) have no derivative, and the \
                 nondimensional rates p b / (2 V_a) are unbounded near it"
            ),
        });
    }
    if !(uw2 > 0.0 && (1.0 / uw2).is_finite()) {
        return Err(Error::OutOfRange {
            field: "U^2 + W^2 (alpha)".into(),
            value: uw2,
            reason: format!(
                "U = W = 0 at airspeed {} m/s (pure sideslip): alpha = atan2(W, U) and \
                 beta = asin(V / V_a) have no derivative there",
                crate::text::compact(va)
            ),
        });
    }
    Ok(())
}

impl ModelChecks for BuildUp {
    /// At least [`MIN_AIRSPEED`], at most [`MAX_AIRSPEED`], finite.
    fn check_airspeed(&self, airspeed: f64) -> Result<()> {
        // a negative airspeed is refused as such, not as its magnitude (a
        // NaN or infinite one as not finite: NaN.max(0) would be 0)
        let a = if airspeed.is_finite() {
            airspeed.max(0.0)
        } else {
            airspeed
        };
        check_air_data(&Vector3::new(a, 0.0, 0.0)).map_err(|e| match e {
            Error::OutOfRange { field, reason, .. } => Error::OutOfRange {
                field,
                value: airspeed,
                reason,
            },
            e => e,
        })
    }

    fn check_domain(&self, air: &AirData<f64>) -> Result<()> {
        check_air_data(&air.v)?;
        if !self.has_tables() {
            return Ok(());
        }
        let st = self.state(air);
        for t in self.all_tables() {
            t.check(&st.values)?;
        }
        Ok(())
    }

    /// The airspeed within [[`MIN_AIRSPEED`], [`MAX_AIRSPEED`]], `U^2 + W^2`
    /// positive (alpha defined), and the arguments of every table with the
    /// `error` policy within its breakpoints, as [`check_domain`] checks.
    ///
    /// [`check_domain`]: ModelChecks::check_domain
    fn traced_domain(&self, air: &AirData<Sym>) -> Vec<TracedBound> {
        let (u, w) = (air.v[0], air.v[2]);
        let mut out = vec![
            TracedBound {
                description: format!(
                    "airspeed V_a = sqrt(U^2 + V^2 + W^2) outside [{MIN_AIRSPEED}, {}] m/s",
                    crate::text::compact(MAX_AIRSPEED)
                ),
                quantity: air.airspeed(),
                lower: MIN_AIRSPEED,
                upper: MAX_AIRSPEED,
            },
            TracedBound {
                description: "U = W = 0: alpha = atan2(W, U) undefined (pure sideslip)".into(),
                quantity: u * u + w * w,
                lower: f64::MIN_POSITIVE,
                upper: f64::INFINITY,
            },
        ];
        if !self.has_tables() {
            return out;
        }
        let st = self.state(air);
        for t in self.all_tables() {
            if t.policy() != OutOfRangePolicy::Error {
                continue;
            }
            let axes: Vec<(Variable, &[f64])> = match t {
                Table::One(t) => vec![(t.arg, &t.x[..])],
                Table::Two(t) => vec![(t.args[0], &t.x[..]), (t.args[1], &t.y[..])],
            };
            for (v, bp) in axes {
                let (lo, hi) = (bp[0], bp[bp.len() - 1]);
                out.push(TracedBound {
                    description: format!(
                        "{} outside the breakpoints [{lo}, {hi}] of table `{}` (policy: error)",
                        v.name(),
                        t.name()
                    ),
                    quantity: st.values[v.index()],
                    lower: lo,
                    upper: hi,
                });
            }
        }
        out
    }

    fn one_sided(&self, air: &AirData<f64>) -> Vec<String> {
        if !self.has_tables() {
            return Vec::new();
        }
        let st = self.state(air);
        let mut out = Vec::new();
        for t in self.all_tables() {
            t.one_sided(&st.values, &mut out);
        }
        out
    }
}

impl ModelChecks for crate::aero::stability_derivatives::LinearAero {}

/// Limits of the controls `(dT, de, da, dr)`: throttle (0..1) and
/// deflections (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlLimits {
    /// Lower limits, in the order of [`crate::model::equations::input::NAMES`].
    pub lower: [f64; N_CONTROLS],
    /// Upper limits.
    pub upper: [f64; N_CONTROLS],
}

impl Default for ControlLimits {
    /// `dT` in `[0, 1]`, the surfaces unlimited.
    fn default() -> Self {
        Self {
            lower: [0.0, f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY],
            upper: [1.0, f64::INFINITY, f64::INFINITY, f64::INFINITY],
        }
    }
}

impl ControlLimits {
    /// Build and validate (`lower <= upper`, no NaN).
    pub fn new(lower: [f64; N_CONTROLS], upper: [f64; N_CONTROLS]) -> Result<Self> {
        let l = Self { lower, upper };
        l.validate()?;
        Ok(l)
    }

    /// Validate: no NaN, `lower <= upper`.
    pub fn validate(&self) -> Result<()> {
        for i in 0..N_CONTROLS {
            if !self.lower[i].le(&self.upper[i]) {
                return Err(Error::InvalidParameter {
                    field: crate::model::equations::input::NAMES[i].into(),
                    reason: format!(
                        "control limits must satisfy lower <= upper, got [{}, {}]",
                        self.lower[i], self.upper[i]
                    ),
                });
            }
        }
        Ok(())
    }

    /// [`Error::OutOfRange`] naming the first control beyond its limits.
    pub fn check(&self, u: &InputVector<f64>) -> Result<()> {
        for i in 0..N_CONTROLS {
            if !(self.lower[i] <= u[i] && u[i] <= self.upper[i]) {
                let name = crate::model::equations::input::NAMES[i];
                let unit = if i == 0 { "" } else { " rad" };
                let hint = match (i, u[i] > self.upper[i]) {
                    (0, true) => ": more thrust than available (beyond the maximum thrust, or below the minimum speed)",
                    (0, false) => ": less than idle thrust (a descent too steep for this speed)",
                    (1, _) => ": the elevator cannot balance the pitching moment (speed or load factor out of reach)",
                    _ => ": the lateral controls cannot balance this condition",
                };
                return Err(Error::OutOfRange {
                    field: name.into(),
                    value: u[i],
                    reason: format!(
                        "the trim needs {name} = {}{unit}, beyond its limits [{}, {}]{unit}{hint}",
                        u[i], self.lower[i], self.upper[i]
                    ),
                });
            }
        }
        Ok(())
    }

    /// For each control, whether it sits at a limit (within `1e-12` of the
    /// range, or `1e-12` absolute for an unbounded one).
    pub fn at_limit(&self, u: &InputVector<f64>) -> [bool; N_CONTROLS] {
        let mut out = [false; N_CONTROLS];
        for i in 0..N_CONTROLS {
            let span = self.upper[i] - self.lower[i];
            let tol = if span.is_finite() {
                1e-12 * span.max(1.0)
            } else {
                1e-12
            };
            out[i] = (u[i] - self.lower[i]).abs() <= tol || (u[i] - self.upper[i]).abs() <= tol;
        }
        out
    }
}
