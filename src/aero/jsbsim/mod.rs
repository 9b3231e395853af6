//! An aircraft of JSBSim's file format evaluated by the crate's generic
//! code: its aerodynamics, its flight controls read as static maps, and
//! its engines' thrust, as one [`AeroModel`] over the scalar, so that dual
//! numbers give exact Jacobians and the tracer generated code for it.
//!
//! The model is a list of [`Expr`]s over a table of properties
//! ([`PropertyTable`]), in JSBSim's own units (ft, lbf, slug, s, rad unless
//! a name says otherwise): the *built-in* properties are computed from the
//! air data ([`catalogue`]); the four *controls* are JSBSim's commands
//! `fcs/throttle-cmd-norm`, `fcs/elevator-cmd-norm`,
//! `fcs/aileron-cmd-norm`, `fcs/rudder-cmd-norm` (the crate's `dT`, `de`,
//! `da`, `dr`); *held* properties are constants (metrics, mass balance,
//! configuration set by the user or JSBSim's defaults); every other
//! property is *derived*, defined by one expression of the program, which
//! runs in dependency order. The aerodynamic axes, the moment transfer from
//! the aerodynamic reference point to the centre of gravity and the
//! thrusters then give the body-axis force and moment about G of (2.35).
//!
//! Reading the XML files into this model is `crate::io::jsbsim`; how the
//! import maps JSBSim's model onto the chapter's is `docs/jsbsim.md`.

pub mod catalogue;
pub mod expr;
pub mod table;

use crate::aero::buildup::ModelChecks;
use crate::error::{Error, Result};
use crate::model::aerodynamics::{Actions, AeroModel, AirData, N_CONTROLS};
use crate::model::scalar::{lift, Scalar};
use catalogue::{Builtin, Flight};
pub use expr::{Expr, PropId};
use nalgebra::Vector3;

/// Newtons per pound-force.
pub const LBF: f64 = 4.4482216152605;
/// Metres per foot.
pub const FT: f64 = 0.3048;
/// Kilograms per slug.
pub const SLUG: f64 = 14.593902937206364;
/// Newton metres per pound-force foot.
pub const LBF_FT: f64 = LBF * FT;
/// Kilograms per cubic metre per slug per cubic foot.
pub const SLUG_FT3: f64 = SLUG / (FT * FT * FT);

/// Where the value of a property comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    /// Computed from the air data (see [`catalogue::Builtin`]).
    Builtin(Builtin),
    /// One of the four controls, the index into `(dT, de, da, dr)`.
    Control(usize),
    /// A constant: a metric, the mass balance, configuration (set by the
    /// user, or JSBSim's default), a property no one writes (JSBSim's
    /// initial value).
    Held(f64),
    /// Defined by the program's expression at this index.
    Derived(usize),
}

/// A property of the model: its JSBSim name and where its value comes
/// from.
#[derive(Debug, Clone, PartialEq)]
pub struct Property {
    /// The property's name, as JSBSim writes it (`aero/qbar-psf`).
    pub name: String,
    /// Where its value comes from.
    pub source: Source,
}

/// The properties of a model, indexed by [`PropId`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PropertyTable {
    /// The properties, in index order.
    pub props: Vec<Property>,
}

impl PropertyTable {
    /// The id of the property named `name`, if the model has it.
    pub fn find(&self, name: &str) -> Option<PropId> {
        self.props
            .iter()
            .position(|p| p.name == name)
            .map(|i| PropId(i as u32))
    }
}

/// How the forces of the `<aerodynamics>` axes are given
/// (FGAerodynamics' axis systems).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ForceAxes {
    /// `DRAG`, `SIDE`, `LIFT` in wind axes: the body force is `T_wb (-D, S,
    /// -L)` with `T_wb` the wind-to-body rotation by alpha and beta.
    LiftDrag,
    /// `X`, `Y`, `Z`: body axes as they are.
    BodyXyz,
    /// `AXIAL`, `SIDE`, `NORMAL`: body axes with `X = -AXIAL`, `Z =
    /// -NORMAL`.
    AxialNormal,
    /// `X`, `Y`, `Z` with `frame="STABILITY"`: drag, side force and lift
    /// in stability axes, `T_sb (-D, S, -L)` with `T_sb` the rotation by
    /// alpha.
    Stability,
}

/// The frame of the `<aerodynamics>` moment axes `ROLL`, `PITCH`, `YAW`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MomentAxes {
    /// Body axes (JSBSim's default).
    Body,
    /// Stability axes: rotated to body by alpha.
    Stability,
    /// Wind axes: rotated to body by alpha and beta.
    Wind,
}

/// A thruster: the thrust (lbf, an expression of the model) along a unit
/// direction through a point, body axes.
#[derive(Debug, Clone, PartialEq)]
pub struct Thruster {
    /// A name for outputs (`engine 0: CFM56 (turbine), direct`).
    pub name: String,
    /// The thrust (lbf) along `direction`.
    pub thrust: Expr,
    /// The thrust's unit direction, body axes.
    pub direction: Vector3<f64>,
    /// The thruster's position relative to the centre of gravity (ft),
    /// body axes.
    pub position: Vector3<f64>,
}

/// A JSBSim aircraft's model of the aerodynamic and propulsive actions
/// (2.74), evaluated generically over the scalar.
#[derive(Debug, Clone, PartialEq)]
pub struct JsbsimModel {
    /// The properties.
    pub table: PropertyTable,
    /// The program: `(property, expression)` in evaluation order.
    pub program: Vec<(PropId, Expr)>,
    /// How the force axes are given.
    pub force_axes: ForceAxes,
    /// The frame of the moment axes.
    pub moment_axes: MomentAxes,
    /// The sums of the functions of the three force axes (lbf), in the
    /// order of [`JsbsimModel::force_axes`] (`DRAG, SIDE, LIFT`, `X, Y, Z`
    /// or `AXIAL, SIDE, NORMAL`).
    pub force: [Expr; 3],
    /// The sums of the force functions applied at the CG
    /// (`apply_at_cg="true"`, lbf), same axes: no moment about G.
    pub force_at_cg: [Expr; 3],
    /// The sums of the functions of `ROLL`, `PITCH`, `YAW` (lbf ft) about
    /// the aerodynamic reference point.
    pub moment: [Expr; 3],
    /// The aerodynamic reference point relative to the centre of gravity
    /// (ft), body axes: the moments about G are `m + r x f` (FGAerodynamics).
    pub arp_from_cg: Vector3<f64>,
    /// `<aero_ref_pt_shift_x>`: a shift of the reference point aft, in
    /// chords (FGAerodynamics' `AeroRPShift`), if the file has one.
    pub arp_shift: Option<Expr>,
    /// Wing area `S` (ft^2), span `b` (ft), chord `cbar` (ft): the
    /// metrics the built-in properties use.
    pub metrics: [f64; 3],
    /// The thrusters.
    pub thrusters: Vec<Thruster>,
    /// What the import left out or replaced, one line each (thrust as an
    /// input, products of inertia dropped, ...), for outputs.
    pub notes: Vec<String>,
    /// The thrust (N per engine) a trim starts from: a tenth of the weight
    /// shared by the engines, 0 without engines.
    pub start_thrust: f64,
    /// The algebraic loops of the flight controls (a gain scheduled on the
    /// surface it drives), each solved at its steady state, in program
    /// order.
    pub loops: Vec<Loop>,
}

/// An algebraic loop of the flight controls: a stretch of the program
/// that computes `target` from `var`, the value of `target` read where
/// it is not yet computed (JSBSim reads the previous step's value there).
/// Its steady state is the fixed point `target = var`, which JSBSim's
/// repeated evaluation reaches when it converges.
///
/// The fixed point is found as JSBSim finds it, by the iteration `x <-
/// f(x)` from JSBSim's initial value, and where that does not converge by
/// Newton's method from its last iterate (a dual number in `var` for the
/// slope); the
/// derivatives then come from three steps of the implicit-function
/// correction `x <- x + (f(x) - x) / (1 - f'(x*))` in the scalar (each
/// step makes one more order of derivatives exact: first to third).
/// The loop's value is a numerical solution, which the symbolic tracer
/// cannot follow: generated code and formulas refuse such a model.
#[derive(Debug, Clone, PartialEq)]
pub struct Loop {
    /// The property that stands for the target's value in the loop.
    pub var: PropId,
    /// The property the loop computes.
    pub target: PropId,
    /// The first program step of the loop.
    pub start: usize,
    /// The last program step of the loop (the one that computes `target`).
    pub end: usize,
    /// Where Newton's method starts: JSBSim's initial value of the target.
    pub initial: f64,
    /// The loop's properties, for messages (`a -> b -> a`).
    pub path: String,
}

/// The most iterations of a loop: half by JSBSim's iteration, then
/// Newton's.
const LOOP_ITERATIONS: usize = 400;

impl JsbsimModel {
    /// Solve the loop `lp` at its steady state, with `vals` holding every
    /// property the loop reads from outside; writes the loop's properties.
    /// A loop without a fixed point from its start leaves them NaN.
    fn solve_loop<D: Scalar>(&self, lp: &Loop, vals: &mut [D]) {
        use num_dual::Dual64;
        let body = &self.program[lp.start..=lp.end];
        let mut re: Vec<Dual64> = vals.iter().map(|v| Dual64::from_re(v.re())).collect();
        let (mut x, mut slope, mut ok) = (lp.initial, 0.0, false);
        // JSBSim's own iteration `x <- f(x)` first (its fixed point where
        // that converges, which is the steady state JSBSim reaches), then
        // Newton's method from where it stopped
        for it in 0..LOOP_ITERATIONS {
            re[lp.var.index()] = Dual64::new(x, 1.0);
            for (id, e) in body {
                re[id.index()] = e.eval(&re);
            }
            let f = re[lp.target.index()];
            let r = f.re - x;
            slope = f.eps;
            if !r.is_finite() {
                break;
            }
            if r.abs() <= 1e-15 * (1.0 + x.abs()) {
                ok = true;
                break;
            }
            let d = slope - 1.0;
            x = if it < LOOP_ITERATIONS / 2 || d.abs() <= 1e-9 {
                f.re
            } else {
                x - r / d
            };
        }
        if !ok || !(slope - 1.0).is_normal() {
            for (id, _) in body {
                vals[id.index()] = lift(f64::NAN);
            }
            vals[lp.var.index()] = lift(f64::NAN);
            return;
        }
        let k = 1.0 / (1.0 - slope);
        let mut xd = lift::<D>(x);
        for _ in 0..3 {
            vals[lp.var.index()] = xd;
            for (id, e) in body {
                vals[id.index()] = e.eval(vals);
            }
            xd = xd + (vals[lp.target.index()] - xd) * k;
        }
        vals[lp.var.index()] = xd;
        for (id, e) in body {
            vals[id.index()] = e.eval(vals);
        }
    }
}

impl JsbsimModel {
    /// The values of every property at the air data (index [`PropId`]),
    /// JSBSim's units.
    pub fn properties<D: Scalar>(&self, air: &AirData<D>) -> Vec<D> {
        self.values(air, &self.flight(air))
    }

    /// The air data in JSBSim's units.
    #[inline]
    fn flight<D: Scalar>(&self, air: &AirData<D>) -> Flight<D> {
        Flight::new(air, self.metrics, self.arp_from_cg.z)
    }

    /// [`JsbsimModel::properties`] with the air data already in JSBSim's
    /// units.
    fn values<D: Scalar>(&self, air: &AirData<D>, flight: &Flight<D>) -> Vec<D> {
        let mut vals: Vec<D> = Vec::with_capacity(self.table.props.len());
        for p in &self.table.props {
            vals.push(match &p.source {
                Source::Builtin(b) => flight.value(*b),
                Source::Control(i) => air.controls[*i],
                Source::Held(c) => lift(*c),
                Source::Derived(_) => lift(0.0),
            });
        }
        if self.loops.is_empty() {
            for (id, e) in &self.program {
                let v = e.eval(&vals);
                vals[id.index()] = v;
            }
            return vals;
        }
        let (mut i, mut next) = (0, 0);
        while i < self.program.len() {
            if let Some(lp) = self.loops.get(next).filter(|l| l.start == i) {
                self.solve_loop(lp, &mut vals);
                i = lp.end + 1;
                next += 1;
                continue;
            }
            let (id, e) = &self.program[i];
            let v = e.eval(&vals);
            vals[id.index()] = v;
            i += 1;
        }
        vals
    }

    /// The aerodynamic force (N) and moment about G (N m), body axes, and
    /// the thrust's force and moment, from the property values `vals` of
    /// [`JsbsimModel::properties`] at the air data `air`.
    pub fn split_actions<D: Scalar>(&self, air: &AirData<D>, vals: &[D]) -> [Actions<D>; 2] {
        self.split(&self.flight(air), vals)
    }

    /// [`JsbsimModel::split_actions`] with the air data already in JSBSim's
    /// units.
    fn split<D: Scalar>(&self, flight: &Flight<D>, vals: &[D]) -> [Actions<D>; 2] {
        let rot = |f: [D; 3]| -> Vector3<D> {
            let (ca, sa, cb, sb) = (
                flight.cos_alpha,
                flight.sin_alpha,
                flight.cos_beta,
                flight.sin_beta,
            );
            match self.force_axes {
                ForceAxes::LiftDrag => wind_to_body(ca, sa, cb, sb, [-f[0], f[1], -f[2]]),
                ForceAxes::Stability => {
                    wind_to_body(ca, sa, lift(1.0), lift(0.0), [-f[0], f[1], -f[2]])
                }
                ForceAxes::BodyXyz => Vector3::new(f[0], f[1], f[2]),
                ForceAxes::AxialNormal => Vector3::new(-f[0], f[1], -f[2]),
            }
        };
        let force = rot([0, 1, 2].map(|i| self.force[i].eval::<D>(vals)));
        let at_cg = rot([0, 1, 2].map(|i| self.force_at_cg[i].eval::<D>(vals)));
        let m = [0, 1, 2].map(|i| self.moment[i].eval::<D>(vals));
        let (ca, sa, cb, sb) = (
            flight.cos_alpha,
            flight.sin_alpha,
            flight.cos_beta,
            flight.sin_beta,
        );
        let moment_arp: Vector3<D> = match self.moment_axes {
            MomentAxes::Body => Vector3::new(m[0], m[1], m[2]),
            MomentAxes::Stability => wind_to_body(ca, sa, lift(1.0), lift(0.0), [m[0], m[1], m[2]]),
            MomentAxes::Wind => wind_to_body(ca, sa, cb, sb, [m[0], m[1], m[2]]),
        };
        let mut r = self.arp_from_cg.map(lift::<D>);
        if let Some(shift) = &self.arp_shift {
            r.x -= shift.eval::<D>(vals) * self.metrics[2];
        }
        let moment = moment_arp + r.cross(&force);
        let force = force + at_cg;
        let mut thrust = Actions::zero();
        for t in &self.thrusters {
            let tv = t.thrust.eval::<D>(vals) * LBF;
            let fv = t.direction.map(|d| tv * d);
            thrust.force += fv;
            thrust.moment += t.position.map(|x| lift::<D>(x * FT)).cross(&fv);
        }
        [
            Actions {
                force: force * lift::<D>(LBF),
                moment: moment * lift::<D>(LBF_FT),
            },
            thrust,
        ]
    }
}

/// The wind-to-body rotation `T_wb v` (FGAuxiliary's `Tw2b`) of a vector
/// `v` given in wind axes, from the cosines and sines of alpha and beta.
#[inline]
pub fn wind_to_body<D: Scalar>(ca: D, sa: D, cb: D, sb: D, v: [D; 3]) -> Vector3<D> {
    Vector3::new(
        ca * cb * v[0] - ca * sb * v[1] - sa * v[2],
        sb * v[0] + cb * v[1],
        sa * cb * v[0] - sa * sb * v[1] + ca * v[2],
    )
}

impl AeroModel for JsbsimModel {
    fn actions<D: Scalar>(&self, air: &AirData<D>) -> Actions<D> {
        let flight = self.flight(air);
        let vals = self.values(air, &flight);
        let [a, t] = self.split(&flight, &vals);
        Actions {
            force: a.force + t.force,
            moment: a.moment + t.moment,
        }
    }
}

impl ModelChecks for JsbsimModel {
    fn untraceable(&self) -> Option<String> {
        if let Some(lp) = self.loops.first() {
            return Some(format!(
                "the flight controls have an algebraic loop ({}), solved numerically at each evaluation",
                lp.path
            ));
        }
        let rounded = self
            .program
            .iter()
            .find(|(_, e)| e.rounds())
            .map(|(id, _)| id);
        rounded.map(|id| {
            format!(
                "`{}` rounds a value (floor, ceil, integer or mod), which a trace holds only at its sample point",
                self.table.props[id.index()].name
            )
        })
    }

    fn check_airspeed(&self, airspeed: f64) -> Result<()> {
        if !(airspeed.is_finite() && airspeed > catalogue::MIN_AIRSPEED) {
            return Err(Error::OutOfRange {
                field: "airspeed".into(),
                value: airspeed,
                reason: format!(
                    "a JSBSim aircraft's air data (alpha, beta, qbar, b / 2V) need an airspeed above {} m/s",
                    catalogue::MIN_AIRSPEED
                ),
            });
        }
        Ok(())
    }

    fn check_domain(&self, air: &AirData<f64>) -> Result<()> {
        self.check_airspeed(air.airspeed())
    }

    fn start_controls(&self) -> Option<[f64; N_CONTROLS]> {
        Some([self.start_thrust, 0.0, 0.0, 0.0])
    }
}
