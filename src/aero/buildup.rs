//! A coefficient build-up model of the aerodynamic and propulsive actions,
//! generic over the scalar, its aircraft file, and the nonlinear aircraft
//! (mass, geometry, model, control limits, gravity) that the trim solver
//! works on.
//!
//! # The model
//!
//! Air data from the body-axis velocity `v = (U, V, W)`, its derivative `v'`
//! and the body rates `(p, q, r)` (the bench README's formulas):
//!
//! * `V_a = |v|`, `alpha = atan2(W, U)`, `beta = asin(V / V_a)`,
//!   `alphadot = (U W' - W U') / (U^2 + W^2)`, `qbar = rho V_a^2 / 2`;
//! * nondimensional rates `ph = p b / (2 V_a)`, `qh = q c / (2 V_a)`,
//!   `rh = r b / (2 V_a)`, `adh = alphadot c / (2 V_a)`.
//!
//! Each of the six coefficients `CL, CD, CY, Cl, Cm, Cn` is a sum of
//! [`Term`]s, each term a gain times a monomial in the [`Variable`]s
//! `alpha, beta, ph, qh, rh, adh, dT, de, da, dr` (each power 0 to 3, so
//! polynomials in `alpha` up to degree 3, products such as `alpha*de`),
//! optionally times a 1-D or 2-D interpolation [`Table`] of any of the
//! variables. Drag is the polar plus optional extra terms,
//! `CD = CD0 + k CL^2 + sum(terms)`, with the full `CL`.
//!
//! Force (N), body axes, [`WindToBody`]:
//!
//! * [`WindToBody::Alpha`] (the trainer): lift and drag rotated by alpha
//!   only, `X = qbar S (-CD cos(alpha) + CL sin(alpha))`, `Y = qbar S CY`,
//!   `Z = qbar S (-CD sin(alpha) - CL cos(alpha))`; `CY` is a body-axis
//!   coefficient.
//! * [`WindToBody::AlphaBeta`]: the full wind-to-body rotation of the
//!   wind-axis force `(-D, C, -L)`,
//!   `X = qbar S (-CD ca cb - CY ca sb + CL sa)`,
//!   `Y = qbar S (-CD sb + CY cb)`,
//!   `Z = qbar S (-CD sa cb - CY sa sb - CL ca)`
//!   (`ca = cos(alpha)`, `sb = sin(beta)`, ...); `CY` is then the
//!   wind-axis (crosswind) coefficient.
//!
//! The sines and cosines are taken from the velocity without a
//! trigonometric call, by the identities `(sin alpha, cos alpha) = (W, U) /
//! sqrt(U^2 + W^2)` and `(sin beta, cos beta) = (V, sqrt(U^2 + W^2)) / V_a`
//! (exact for `alpha = atan2(W, U)`, `beta = asin(V / V_a)`; the values agree
//! with `sin(alpha)`, ... to rounding, and so do their derivatives).
//!
//! Moments about G (N m), body axes: `L = qbar S b Cl`, `M = qbar S c Cm`,
//! `N = qbar S b Cn`.
//!
//! Thrust ([`Thrust`]): `T = dT Tmax (rho / 1.225)^n` (N) along the unit
//! vector `direction` (body axes) through the point `position` (m from G,
//! body axes), adding `T direction` to the force and `position x (T
//! direction)` to the moment: a thrust line below G (`position.z > 0`)
//! gives a nose-up pitching moment. The trainer: `n = 1`, along body x
//! through G.
//!
//! # One-sided derivatives
//!
//! Dual numbers see only the branch of the real part. In a table, between
//! breakpoints the derivative is exact; **at an interior breakpoint it is
//! that of the segment above** (right-sided); at the last breakpoint that of
//! the last segment (left-sided). Outside the table a `clamp` table is
//! constant (derivative zero); an `error` table is evaluated by linear
//! extrapolation of its end segment (so that a Newton iterate may step
//! outside), and [`ModelChecks::check_domain`] rejects a final point
//! outside it with [`Error::OutOfRange`]. [`ModelChecks::one_sided`] lists
//! the tables whose argument sits on a breakpoint or is clamped.
//!
//! # Aircraft file (TOML)
//!
//! Every key in SI units and radians; angles in degrees only through keys
//! that say so (`_deg`). An unknown key is an error that names it
//! ([`Error::File`] with the file's path and the dotted key). The trainer
//! (`aircraft/trainer.toml`), with a table added as an illustration:
//!
//! ```toml
//! model = "buildup"          # optional; if present, must be "buildup"
//! name = "trainer"           # optional (default: the file stem)
//! g = 9.80665                # optional, m/s^2 (default 9.80665)
//!
//! [mass]                     # at G, body axes (2.24): kg, kg m^2
//! m = 1100.0
//! Jx = 1285.0
//! Jy = 1825.0
//! Jz = 2667.0
//! Jxz = 0.0                  # optional, default 0
//!
//! [geometry]                 # m^2, m, m
//! S = 16.2
//! b = 11.0
//! c = 1.49
//!
//! [thrust]
//! Tmax = 2500.0              # N at dT = 1 and rho = 1.225
//! density_exponent = 1.0     # n of (rho/1.225)^n, optional (default 1)
//! direction = [1.0, 0.0, 0.0]  # body axes, optional (default body x), normalized
//! position = [0.0, 0.0, 0.0]   # m from G, body axes, optional (default 0)
//!
//! [aero]
//! rotation = "alpha"         # "alpha" (lift/drag rotated by alpha only) or "alpha-beta"
//!
//! [aero.CL]                  # a term per key: gain of the monomial the key names
//! const = 0.25
//! alpha = 4.6                # per rad
//! qh = 3.9
//! adh = 1.7
//! de = 0.43
//! # "alpha^2" = -1.0         # powers 1..3, products with "*": "alpha*de" = 0.1
//! # alpha_deg = 0.08         # per degree: converted to 0.08 * 180/pi per rad
//!
//! [aero.CD]
//! CD0 = 0.027
//! k = 0.054                  # CD = CD0 + k CL^2 + sum of any other terms
//!
//! [aero.CY]
//! beta = -0.31
//! # ... and [aero.Cl], [aero.Cm], [aero.Cn] alike
//!
//! # [[aero.Cm.tables]]       # any number of tables per coefficient
//! # args = ["alpha", "de"]   # one or two variables
//! # alpha = [-0.2, 0.0, 0.2] # breakpoints (rad), strictly increasing;
//! #                          # or alpha_deg = [...]
//! # de = [-0.3, 0.3]
//! # values = [[0.1, 0.0], [0.05, -0.05], [0.0, -0.1]]  # values[i][j] at (alpha_i, de_j)
//! # times = "qh"             # optional monomial multiplying the table
//! # out_of_range = "clamp"   # or "error"; required
//!
//! [limits]                   # [lower, upper]; de, da, dr in rad (or de_deg = [..])
//! dT = [0.0, 1.0]
//! de = [-0.35, 0.35]
//! da = [-0.35, 0.35]
//! dr = [-0.35, 0.35]
//! ```
//!
//! Key grammar of a term: `const`, or factors joined by `*`, each factor a
//! variable name (`alpha beta ph qh rh adh dT de da dr`) with an optional
//! power `^1`, `^2` or `^3`; the angle variables (`alpha beta de da dr`) may
//! be written `NAME_deg`, which makes the gain per degree. Keys containing
//! `*` or `^` are quoted in TOML.

use crate::aero::stability_derivatives::Geometry;
use crate::error::{Error, Result};
use crate::model::aerodynamics::{Actions, AeroModel, AirData, N_CONTROLS};
use crate::model::atmosphere;
use crate::model::equations::{InputVector, RigidAircraft};
use crate::model::rigid_body::{cross, MassProperties};
use crate::model::scalar::{lift, Scalar};
use nalgebra::Vector3;

/// Number of [`Variable`]s a term may depend on.
pub const N_VARIABLES: usize = 10;

/// Highest power of a variable in a term.
pub const MAX_POWER: u8 = 3;

/// The variables of the build-up: aerodynamic angles (rad), nondimensional
/// rates, and the controls (throttle 0..1, deflections in rad).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Variable {
    /// Angle of attack `alpha = atan2(W, U)` (rad).
    Alpha = 0,
    /// Sideslip `beta = asin(V / V_a)` (rad).
    Beta = 1,
    /// Nondimensional roll rate `ph = p b / (2 V_a)`.
    Ph = 2,
    /// Nondimensional pitch rate `qh = q c / (2 V_a)`.
    Qh = 3,
    /// Nondimensional yaw rate `rh = r b / (2 V_a)`.
    Rh = 4,
    /// Nondimensional alpha-dot `adh = alphadot c / (2 V_a)`.
    Adh = 5,
    /// Throttle `dT` (0..1).
    DT = 6,
    /// Elevator `de` (rad).
    De = 7,
    /// Aileron `da` (rad).
    Da = 8,
    /// Rudder `dr` (rad).
    Dr = 9,
}

impl Variable {
    /// Every variable, in index order.
    pub const ALL: [Variable; N_VARIABLES] = [
        Variable::Alpha,
        Variable::Beta,
        Variable::Ph,
        Variable::Qh,
        Variable::Rh,
        Variable::Adh,
        Variable::DT,
        Variable::De,
        Variable::Da,
        Variable::Dr,
    ];

    /// The name used in aircraft files (`alpha`, `beta`, `ph`, `qh`, `rh`,
    /// `adh`, `dT`, `de`, `da`, `dr`).
    pub fn name(self) -> &'static str {
        match self {
            Variable::Alpha => "alpha",
            Variable::Beta => "beta",
            Variable::Ph => "ph",
            Variable::Qh => "qh",
            Variable::Rh => "rh",
            Variable::Adh => "adh",
            Variable::DT => "dT",
            Variable::De => "de",
            Variable::Da => "da",
            Variable::Dr => "dr",
        }
    }

    /// The variable of a file name, if any.
    pub fn from_name(s: &str) -> Option<Self> {
        Self::ALL.iter().copied().find(|v| v.name() == s)
    }

    /// True for the angles (rad), which may be given in degrees through
    /// `_deg` keys.
    pub fn is_angle(self) -> bool {
        matches!(
            self,
            Variable::Alpha | Variable::Beta | Variable::De | Variable::Da | Variable::Dr
        )
    }

    /// Index into [`AeroState::values`].
    pub fn index(self) -> usize {
        self as usize
    }
}

/// What a table does with an argument outside its breakpoints.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutOfRangePolicy {
    /// Hold the end value (derivative zero outside).
    Clamp,
    /// Extrapolate the end segment linearly while iterating, and reject a
    /// final (trimmed) point outside the range with [`Error::OutOfRange`]
    /// ([`ModelChecks::check_domain`]).
    Error,
}

/// The segment `[x_i, x_{i+1}]` used for the real argument `x`: the one
/// above at an interior breakpoint, the last one at the upper end, the end
/// segments outside.
fn segment(x: &[f64], xr: f64) -> usize {
    let k = x.partition_point(|&b| b <= xr);
    k.saturating_sub(1).min(x.len() - 2)
}

fn check_breakpoints(name: &str, arg: &str, x: &[f64]) -> Result<()> {
    if x.len() < 2 {
        return Err(Error::InvalidParameter {
            field: format!("{name}.{arg}"),
            reason: format!("a table needs at least 2 breakpoints, got {}", x.len()),
        });
    }
    for w in x.windows(2) {
        if !(w[0].is_finite() && w[1].is_finite() && w[1] > w[0]) {
            return Err(Error::InvalidParameter {
                field: format!("{name}.{arg}"),
                reason: format!(
                    "breakpoints must be finite and strictly increasing, got {} then {}",
                    w[0], w[1]
                ),
            });
        }
    }
    Ok(())
}

/// A 1-D linear interpolation table `f(arg)`, generic over the scalar.
/// Exact derivative between breakpoints; at a breakpoint see the module
/// docs (right-sided inside, left-sided at the upper end).
#[derive(Debug, Clone, PartialEq)]
pub struct Table1 {
    /// A name for messages (the file key, e.g. `aero.CL.tables[0]`).
    pub name: String,
    /// The argument.
    pub arg: Variable,
    /// Breakpoints of the argument, strictly increasing (rad for angles).
    pub x: Vec<f64>,
    /// Values at the breakpoints.
    pub values: Vec<f64>,
    /// Out-of-range policy.
    pub policy: OutOfRangePolicy,
}

impl Table1 {
    /// Build and validate (at least 2 strictly increasing finite
    /// breakpoints, as many finite values).
    pub fn new(
        name: impl Into<String>,
        arg: Variable,
        x: Vec<f64>,
        values: Vec<f64>,
        policy: OutOfRangePolicy,
    ) -> Result<Self> {
        let t = Self {
            name: name.into(),
            arg,
            x,
            values,
            policy,
        };
        t.validate()?;
        Ok(t)
    }

    /// Check breakpoints and values.
    pub fn validate(&self) -> Result<()> {
        check_breakpoints(&self.name, self.arg.name(), &self.x)?;
        if self.values.len() != self.x.len() || self.values.iter().any(|v| !v.is_finite()) {
            return Err(Error::InvalidParameter {
                field: format!("{}.values", self.name),
                reason: format!(
                    "need {} finite values (one per breakpoint), got {}",
                    self.x.len(),
                    self.values.len()
                ),
            });
        }
        Ok(())
    }

    /// The interpolated value at `a`.
    pub fn eval<D: Scalar>(&self, a: D) -> D {
        let (x, y) = (&self.x, &self.values);
        let n = x.len();
        let ar = a.re();
        if self.policy == OutOfRangePolicy::Clamp {
            if ar < x[0] {
                return lift(y[0]);
            }
            if ar > x[n - 1] {
                return lift(y[n - 1]);
            }
        }
        let i = segment(x, ar);
        let slope = (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
        (a - x[i]) * slope + y[i]
    }
}

/// A 2-D bilinear interpolation table `f(arg0, arg1)`, generic over the
/// scalar; within a cell it is bilinear (exact derivative), at cell edges
/// one-sided as [`Table1`] in each argument.
#[derive(Debug, Clone, PartialEq)]
pub struct Table2 {
    /// A name for messages.
    pub name: String,
    /// The two arguments.
    pub args: [Variable; 2],
    /// Breakpoints of the first argument, strictly increasing.
    pub x: Vec<f64>,
    /// Breakpoints of the second argument, strictly increasing.
    pub y: Vec<f64>,
    /// Values, row-major: `values[i * y.len() + j]` at `(x_i, y_j)`.
    pub values: Vec<f64>,
    /// Out-of-range policy (both arguments).
    pub policy: OutOfRangePolicy,
}

impl Table2 {
    /// Build and validate.
    pub fn new(
        name: impl Into<String>,
        args: [Variable; 2],
        x: Vec<f64>,
        y: Vec<f64>,
        values: Vec<f64>,
        policy: OutOfRangePolicy,
    ) -> Result<Self> {
        let t = Self {
            name: name.into(),
            args,
            x,
            y,
            values,
            policy,
        };
        t.validate()?;
        Ok(t)
    }

    /// Check breakpoints and values.
    pub fn validate(&self) -> Result<()> {
        check_breakpoints(&self.name, self.args[0].name(), &self.x)?;
        check_breakpoints(&self.name, self.args[1].name(), &self.y)?;
        if self.args[0] == self.args[1] {
            return Err(Error::InvalidParameter {
                field: format!("{}.args", self.name),
                reason: "the two arguments of a 2-D table must differ".into(),
            });
        }
        let n = self.x.len() * self.y.len();
        if self.values.len() != n || self.values.iter().any(|v| !v.is_finite()) {
            return Err(Error::InvalidParameter {
                field: format!("{}.values", self.name),
                reason: format!(
                    "need {} x {} finite values, got {}",
                    self.x.len(),
                    self.y.len(),
                    self.values.len()
                ),
            });
        }
        Ok(())
    }

    fn coordinate<D: Scalar>(&self, bp: &[f64], a: D) -> (usize, D) {
        let n = bp.len();
        let ar = a.re();
        let a = if self.policy == OutOfRangePolicy::Clamp && ar < bp[0] {
            lift(bp[0])
        } else if self.policy == OutOfRangePolicy::Clamp && ar > bp[n - 1] {
            lift(bp[n - 1])
        } else {
            a
        };
        let i = segment(bp, a.re());
        (i, (a - bp[i]) * (1.0 / (bp[i + 1] - bp[i])))
    }

    /// The interpolated value at `(a0, a1)`.
    pub fn eval<D: Scalar>(&self, a0: D, a1: D) -> D {
        let (i, tx) = self.coordinate(&self.x, a0);
        let (j, ty) = self.coordinate(&self.y, a1);
        let m = self.y.len();
        let f = |ii: usize, jj: usize| self.values[ii * m + jj];
        let one = D::one();
        (one - tx) * (one - ty) * f(i, j)
            + tx * (one - ty) * f(i + 1, j)
            + (one - tx) * ty * f(i, j + 1)
            + tx * ty * f(i + 1, j + 1)
    }
}

/// A 1-D or 2-D table.
#[derive(Debug, Clone, PartialEq)]
pub enum Table {
    /// `f(arg)`.
    One(Table1),
    /// `f(arg0, arg1)`.
    Two(Table2),
}

impl Table {
    /// The value at the given variables.
    pub fn eval<D: Scalar>(&self, vars: &[D; N_VARIABLES]) -> D {
        match self {
            Table::One(t) => t.eval(vars[t.arg.index()]),
            Table::Two(t) => t.eval(vars[t.args[0].index()], vars[t.args[1].index()]),
        }
    }

    fn axes(&self) -> Vec<(Variable, &[f64])> {
        match self {
            Table::One(t) => vec![(t.arg, &t.x[..])],
            Table::Two(t) => vec![(t.args[0], &t.x[..]), (t.args[1], &t.y[..])],
        }
    }

    /// The table's name.
    pub fn name(&self) -> &str {
        match self {
            Table::One(t) => &t.name,
            Table::Two(t) => &t.name,
        }
    }

    /// Its out-of-range policy.
    pub fn policy(&self) -> OutOfRangePolicy {
        match self {
            Table::One(t) => t.policy,
            Table::Two(t) => t.policy,
        }
    }

    /// Validate.
    pub fn validate(&self) -> Result<()> {
        match self {
            Table::One(t) => t.validate(),
            Table::Two(t) => t.validate(),
        }
    }

    /// For a table with the `error` policy, an [`Error::OutOfRange`] when
    /// an argument lies outside its breakpoints.
    pub fn check(&self, vars: &[f64; N_VARIABLES]) -> Result<()> {
        if self.policy() != OutOfRangePolicy::Error {
            return Ok(());
        }
        for (v, bp) in self.axes() {
            let a = vars[v.index()];
            let (lo, hi) = (bp[0], bp[bp.len() - 1]);
            if !(lo..=hi).contains(&a) {
                return Err(Error::OutOfRange {
                    field: v.name().into(),
                    value: a,
                    reason: format!(
                        "outside the breakpoints [{lo}, {hi}] of table `{}` (policy: error)",
                        self.name()
                    ),
                });
            }
        }
        Ok(())
    }

    /// Descriptions of the arguments that sit exactly on a breakpoint
    /// (one-sided derivative) or are clamped (derivative zero).
    pub fn one_sided(&self, vars: &[f64; N_VARIABLES], out: &mut Vec<String>) {
        for (v, bp) in self.axes() {
            let a = vars[v.index()];
            let (lo, hi) = (bp[0], bp[bp.len() - 1]);
            if bp.contains(&a) {
                let side = if a == hi {
                    "from the last segment, below"
                } else {
                    "from the segment above"
                };
                out.push(format!(
                    "table `{}`: {} = {a} is on a breakpoint (derivative one-sided, {side})",
                    self.name(),
                    v.name()
                ));
            } else if self.policy() == OutOfRangePolicy::Clamp && (a < lo || a > hi) {
                out.push(format!(
                    "table `{}`: {} = {a} is clamped to [{lo}, {hi}] (derivative zero)",
                    self.name(),
                    v.name()
                ));
            }
        }
    }
}

/// One term of a coefficient: `gain * prod(var^power) * table`, the table
/// factor omitted when `table` is `None`.
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    /// The gain (per rad^power for angles).
    pub gain: f64,
    /// The monomial: variables with their powers (1 to 3).
    pub factors: Vec<(Variable, u8)>,
    /// An optional table factor.
    pub table: Option<Table>,
}

impl Term {
    /// A constant term.
    pub fn constant(gain: f64) -> Self {
        Self {
            gain,
            factors: Vec::new(),
            table: None,
        }
    }

    /// `gain * var`.
    pub fn linear(var: Variable, gain: f64) -> Self {
        Self {
            gain,
            factors: vec![(var, 1)],
            table: None,
        }
    }

    /// `gain * var^power`.
    pub fn power(var: Variable, power: u8, gain: f64) -> Self {
        Self {
            gain,
            factors: vec![(var, power)],
            table: None,
        }
    }

    /// A table, times an optional monomial, times `gain`.
    pub fn table(table: Table, factors: Vec<(Variable, u8)>, gain: f64) -> Self {
        Self {
            gain,
            factors,
            table: Some(table),
        }
    }

    /// The term's value at the given variables.
    #[inline]
    pub fn eval<D: Scalar>(&self, vars: &[D; N_VARIABLES]) -> D {
        if self.table.is_none() {
            match self.factors.as_slice() {
                [] => return lift(self.gain),
                [(var, 1)] => return vars[var.index()] * self.gain,
                _ => {}
            }
        }
        let mut v: Option<D> = None;
        for &(var, p) in &self.factors {
            let x = vars[var.index()];
            for _ in 0..p {
                v = Some(match v {
                    None => x,
                    Some(a) => a * x,
                });
            }
        }
        if let Some(t) = &self.table {
            let tv = t.eval(vars);
            v = Some(match v {
                None => tv,
                Some(a) => a * tv,
            });
        }
        match v {
            None => lift(self.gain),
            Some(a) => a * self.gain,
        }
    }

    /// Validate: finite gain, powers 1..=3, valid table.
    pub fn validate(&self, coefficient: &str) -> Result<()> {
        if !self.gain.is_finite() {
            return Err(Error::InvalidParameter {
                field: coefficient.into(),
                reason: format!("term gain must be finite, got {}", self.gain),
            });
        }
        for &(v, p) in &self.factors {
            if p == 0 || p > MAX_POWER {
                return Err(Error::InvalidParameter {
                    field: coefficient.into(),
                    reason: format!("power of {} must be 1 to {MAX_POWER}, got {p}", v.name()),
                });
            }
        }
        if let Some(t) = &self.table {
            t.validate()?;
        }
        Ok(())
    }
}

/// A coefficient as a sum of terms (nondimensional).
///
/// The terms are compiled, on construction, into a flat list of operations
/// in the same order (constant terms summed apart, `gain * var` terms
/// inline, the rest evaluated as terms), so that the evaluation does not
/// walk the terms' vectors; the result is the same, operation for
/// operation, as summing [`Term::eval`] over the terms.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Coefficient {
    terms: Vec<Term>,
    ops: Vec<Op>,
    /// The `(index, gain)` of every operation when all are linear (the
    /// common case, the trainer's), else empty: evaluated without matching
    /// on the operation.
    linear: Vec<(usize, f64)>,
    constant: f64,
    has_tables: bool,
}

/// One compiled operation of a [`Coefficient`].
#[derive(Debug, Clone, Copy, PartialEq)]
enum Op {
    /// `s += vars[index] * gain`.
    Linear(usize, f64),
    /// `s += terms[k].eval(vars)`.
    Term(usize),
}

impl Coefficient {
    /// A coefficient from its terms.
    pub fn new(terms: Vec<Term>) -> Self {
        let mut ops = Vec::with_capacity(terms.len());
        let mut constant = 0.0;
        for (k, t) in terms.iter().enumerate() {
            if t.table.is_none() {
                match t.factors.as_slice() {
                    [] => {
                        constant += t.gain;
                        continue;
                    }
                    [(var, 1)] => {
                        ops.push(Op::Linear(var.index(), t.gain));
                        continue;
                    }
                    _ => {}
                }
            }
            ops.push(Op::Term(k));
        }
        let has_tables = terms.iter().any(|t| t.table.is_some());
        let linear = ops
            .iter()
            .map(|op| match *op {
                Op::Linear(i, gain) => Some((i, gain)),
                Op::Term(_) => None,
            })
            .collect::<Option<Vec<_>>>()
            .unwrap_or_default();
        Self {
            terms,
            ops,
            linear,
            constant,
            has_tables,
        }
    }

    /// The coefficient `c0 + sum gain_i var_i`, the trainer's form.
    pub fn affine(c0: f64, linear: &[(Variable, f64)]) -> Self {
        let mut terms = Vec::with_capacity(linear.len() + 1);
        if c0 != 0.0 {
            terms.push(Term::constant(c0));
        }
        terms.extend(linear.iter().map(|&(v, g)| Term::linear(v, g)));
        Self::new(terms)
    }

    /// The terms, in the order of the file.
    pub fn terms(&self) -> &[Term] {
        &self.terms
    }

    /// Whether any term has a table factor.
    pub fn has_tables(&self) -> bool {
        self.has_tables
    }

    /// The value at the given variables.
    #[inline]
    pub fn eval<D: Scalar>(&self, vars: &[D; N_VARIABLES]) -> D {
        let mut s = D::zero();
        if self.linear.len() == self.ops.len() {
            // all linear (same operations, same order)
            for &(i, gain) in &self.linear {
                s += vars[i] * gain;
            }
            return s + self.constant;
        }
        for op in &self.ops {
            match *op {
                // the common linear term, accumulated in place (no
                // temporary dual)
                Op::Linear(i, gain) => s += vars[i] * gain,
                Op::Term(k) => s += self.terms[k].eval(vars),
            }
        }
        s + self.constant
    }

    fn tables(&self) -> impl Iterator<Item = &Table> {
        self.terms.iter().filter_map(|t| t.table.as_ref())
    }
}

/// Drag: the polar `CD0 + k CL^2` plus optional extra terms.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Drag {
    /// Zero-lift drag coefficient `CD0`.
    pub cd0: f64,
    /// Induced-drag factor `k` of `k CL^2`.
    pub k: f64,
    /// Extra terms added to the polar.
    pub extra: Coefficient,
}

/// How the lift, drag and side force are rotated into body axes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WindToBody {
    /// Lift and drag rotated by alpha only; `CY` in body axes (the bench
    /// trainer).
    #[default]
    Alpha,
    /// The full alpha-beta wind-to-body rotation; `CY` in wind axes.
    AlphaBeta,
}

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

/// Air data derived by the build-up from an [`AirData`] (the bench
/// formulas).
#[derive(Debug, Clone, Copy)]
pub struct AeroState<D: Scalar> {
    /// Airspeed `V_a = |v|` (m/s).
    pub airspeed: D,
    /// Dynamic pressure `qbar = rho V_a^2 / 2` (Pa).
    pub qbar: D,
    /// The build-up variables, indexed by [`Variable::index`].
    pub values: [D; N_VARIABLES],
}

/// The coefficient build-up model (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct BuildUp {
    /// Reference geometry `S` (m^2), `b`, `c` (m).
    pub geometry: Geometry,
    /// Lift coefficient `CL` (wind axes).
    pub lift: Coefficient,
    /// Drag coefficient `CD` (wind axes).
    pub drag: Drag,
    /// Side-force coefficient `CY` (body axes with [`WindToBody::Alpha`],
    /// wind axes with [`WindToBody::AlphaBeta`]).
    pub side: Coefficient,
    /// Rolling-moment coefficient `Cl` (body axes).
    pub roll: Coefficient,
    /// Pitching-moment coefficient `Cm` (body axes).
    pub pitch: Coefficient,
    /// Yawing-moment coefficient `Cn` (body axes).
    pub yaw: Coefficient,
    /// Wind-to-body rotation of the force.
    pub rotation: WindToBody,
    /// Thrust.
    pub thrust: Thrust,
}

impl BuildUp {
    /// The air data and build-up variables at `air` (bench formulas).
    /// `V_a = 0` or `U = W = 0` give NaN (no airflow, no angle of attack).
    #[inline]
    pub fn state<D: Scalar>(&self, air: &AirData<D>) -> AeroState<D> {
        let (u, v, w) = (air.v[0], air.v[1], air.v[2]);
        let uw2 = u * u + w * w;
        let va2 = uw2 + v * v;
        let va = va2.sqrt();
        let alpha = crate::model::scalar::atan2(w, u);
        let beta = crate::model::scalar::asin(v / va);
        let alphadot = (u * air.v_dot[2] - w * air.v_dot[0]) / uw2;
        let g = &self.geometry;
        let inv2v = va.recip() * 0.5;
        let hb = inv2v * g.b;
        let hc = inv2v * g.c;
        let c = &air.controls;
        AeroState {
            airspeed: va,
            qbar: air.rho * va2 * 0.5,
            values: [
                alpha,
                beta,
                air.omega[0] * hb,
                air.omega[1] * hc,
                air.omega[2] * hb,
                alphadot * hc,
                c[0],
                c[1],
                c[2],
                c[3],
            ],
        }
    }

    /// The six coefficients `(CL, CD, CY, Cl, Cm, Cn)` at the given
    /// variables.
    #[inline]
    pub fn coefficients<D: Scalar>(&self, vars: &[D; N_VARIABLES]) -> [D; 6] {
        let cl = self.lift.eval(vars);
        let cd = cl * cl * self.drag.k + self.drag.cd0 + self.drag.extra.eval(vars);
        [
            cl,
            cd,
            self.side.eval(vars),
            self.roll.eval(vars),
            self.pitch.eval(vars),
            self.yaw.eval(vars),
        ]
    }

    /// The six term lists: `CL`, the extra terms of `CD`, `CY`, `Cl`, `Cm`,
    /// `Cn`.
    fn parts(&self) -> [&Coefficient; 6] {
        [
            &self.lift,
            &self.drag.extra,
            &self.side,
            &self.roll,
            &self.pitch,
            &self.yaw,
        ]
    }

    /// Whether any coefficient has a table factor.
    pub fn has_tables(&self) -> bool {
        self.parts().iter().any(|c| c.has_tables())
    }

    fn all_tables(&self) -> impl Iterator<Item = &Table> {
        self.parts().into_iter().flat_map(|c| c.tables())
    }

    /// Validate geometry, terms, thrust.
    pub fn validate(&self) -> Result<()> {
        self.geometry.validate()?;
        for (name, c) in [
            ("CL", &self.lift),
            ("CD", &self.drag.extra),
            ("CY", &self.side),
            ("Cl", &self.roll),
            ("Cm", &self.pitch),
            ("Cn", &self.yaw),
        ] {
            for t in c.terms() {
                t.validate(name)?;
            }
        }
        for (n, v) in [("CD0", self.drag.cd0), ("k", self.drag.k)] {
            if !v.is_finite() {
                return Err(Error::InvalidParameter {
                    field: n.into(),
                    reason: format!("must be finite, got {v}"),
                });
            }
        }
        let t = &self.thrust;
        if !(t.tmax.is_finite() && t.tmax >= 0.0) {
            return Err(Error::InvalidParameter {
                field: "Tmax".into(),
                reason: format!("must be finite and non-negative, got {} N", t.tmax),
            });
        }
        if !t.density_exponent.is_finite() {
            return Err(Error::InvalidParameter {
                field: "density_exponent".into(),
                reason: format!("must be finite, got {}", t.density_exponent),
            });
        }
        let dn = t.direction.norm();
        if !(dn - 1.0).abs().lt(&1e-12) || t.position.iter().any(|x| !x.is_finite()) {
            return Err(Error::InvalidParameter {
                field: "direction".into(),
                reason: format!(
                    "thrust direction must be a unit vector and position finite, got |direction| = {dn}"
                ),
            });
        }
        Ok(())
    }
}

impl AeroModel for BuildUp {
    fn actions<D: Scalar>(&self, air: &AirData<D>) -> Actions<D> {
        let st = self.state(air);
        let vars = &st.values;
        let [cl, cd, cy, croll, cm, cn] = self.coefficients(vars);
        let g = &self.geometry;
        let qs = st.qbar * g.s;
        // sin and cos of alpha = atan2(W, U) and beta = asin(V / V_a) by
        // the identities of the module docs (no library call; the velocity
        // was itself built from sin and cos of alpha in a trim, so this
        // was the same call a second time per evaluation)
        let (u, v, w) = (air.v[0], air.v[1], air.v[2]);
        let uw = (u * u + w * w).sqrt();
        let inv_uw = uw.recip();
        let (sa, ca) = (w * inv_uw, u * inv_uw);
        let force = match self.rotation {
            WindToBody::Alpha => {
                Vector3::new(qs * (cl * sa - cd * ca), qs * cy, qs * (-cd * sa - cl * ca))
            }
            WindToBody::AlphaBeta => {
                let inv_va = st.airspeed.recip();
                let (sb, cb) = (v * inv_va, uw * inv_va);
                Vector3::new(
                    qs * (cl * sa - cd * ca * cb - cy * ca * sb),
                    qs * (cy * cb - cd * sb),
                    qs * (-cd * sa * cb - cy * sa * sb - cl * ca),
                )
            }
        };
        let qsb = qs * g.b;
        let mut moment = Vector3::new(qsb * croll, qs * g.c * cm, qsb * cn);
        let t = self.thrust.magnitude(air.controls[0], air.rho);
        // thrust along its line: components of a zero direction or a thrust
        // line through G add exactly nothing, and are skipped
        let mut force = force;
        let dir = &self.thrust.direction;
        for i in 0..3 {
            if dir[i] != 0.0 {
                force[i] += t * dir[i];
            }
        }
        if self.thrust.position != Vector3::zeros() {
            let tf = dir.map(lift::<D>) * t;
            moment += cross(&self.thrust.position.map(lift::<D>), &tf);
        }
        Actions { force, moment }
    }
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
}

/// The lowest airspeed (m/s) at which the build-up's air data are used:
/// below it, or at `U = W = 0`, [`check_air_data`] refuses the point.
pub const MIN_AIRSPEED: f64 = 1e-3;

/// Check that the build-up's air data have derivatives at the body velocity
/// `v = (U, V, W)` (m/s, body axes): `V_a = |v| = sqrt(U^2 + V^2 + W^2)`
/// and `alpha = atan2(W, U)` have none at `V_a = 0`, nor `alpha` and
/// `beta = asin(V / V_a)` at `U = W = 0`, and the nondimensional rates
/// `p b / (2 V_a)` blow up as `V_a -> 0`. [`Error::OutOfRange`] naming the
/// airspeed (`V_a < MIN_AIRSPEED` or not finite) or alpha (`U = W = 0`);
/// linearizing or trimming there would put NaN or inf in the matrices.
pub fn check_air_data(v: &Vector3<f64>) -> Result<()> {
    let (u, vs, w) = (v[0], v[1], v[2]);
    let uw2 = u * u + w * w;
    let va = (uw2 + vs * vs).sqrt();
    if !(va.is_finite() && va >= MIN_AIRSPEED) {
        return Err(Error::OutOfRange {
            field: "airspeed".into(),
            value: va,
            reason: format!(
                "the build-up model needs an airspeed of at least {MIN_AIRSPEED} m/s: at V_a = 0 \
                 sqrt(U^2 + V^2 + W^2) and atan2(W, U) have no derivative, and the nondimensional \
                 rates p b / (2 V_a) are unbounded near it"
            ),
        });
    }
    if !(uw2 > 0.0 && (1.0 / uw2).is_finite()) {
        return Err(Error::OutOfRange {
            field: "U^2 + W^2 (alpha)".into(),
            value: uw2,
            reason: format!(
                "U = W = 0 at airspeed {va} m/s (pure sideslip): alpha = atan2(W, U) and \
                 beta = asin(V / V_a) have no derivative there"
            ),
        });
    }
    Ok(())
}

impl ModelChecks for BuildUp {
    /// At least [`MIN_AIRSPEED`], finite.
    fn check_airspeed(&self, airspeed: f64) -> Result<()> {
        // a negative airspeed is refused as such, not as its magnitude
        check_air_data(&Vector3::new(airspeed.max(0.0), 0.0, 0.0)).map_err(|e| match e {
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

impl<A: AeroModel> NonlinearAircraft<A> {
    /// The rigid aircraft (2.36) at air density `rho` (kg/m^3), borrowing
    /// the model.
    pub fn at_density(&self, rho: f64) -> RigidAircraft<&A> {
        RigidAircraft {
            mass: self.mass,
            g: self.g,
            rho,
            aero: &self.aero,
        }
    }

    /// The rigid aircraft at the ISA density of altitude `h` (m); an
    /// altitude outside `[0, 20000]` m is [`Error::OutOfRange`].
    pub fn at_altitude(&self, h: f64) -> Result<RigidAircraft<&A>> {
        Ok(self.at_density(atmosphere::density_checked(h)?))
    }

    /// Validate mass, geometry, limits and `g`.
    pub fn validate(&self) -> Result<()> {
        self.mass.validate()?;
        self.geometry.validate()?;
        self.limits.validate()?;
        if !(self.g.is_finite() && self.g >= 0.0) {
            return Err(Error::InvalidParameter {
                field: "g".into(),
                reason: format!("must be finite and non-negative, got {} m/s^2", self.g),
            });
        }
        Ok(())
    }
}
