//! Interpolation tables of the build-up: 1-D linear ([`Table1`]) and 2-D
//! bilinear ([`Table2`]), their out-of-range policy and the one-sided
//! derivatives at their breakpoints (see the module docs of the build-up).

use super::terms::{Variable, N_VARIABLES};
use crate::error::{Error, Result};
use crate::model::scalar::{lift, Scalar};
use crate::model::symbolic::Cmp;

/// What a table does with an argument outside its breakpoints.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutOfRangePolicy {
    /// Hold the end value (derivative zero outside).
    Clamp,
    /// Extrapolate the end segment linearly while iterating, and reject a
    /// final (trimmed) point outside the range with [`Error::OutOfRange`]
    /// ([`ModelChecks::check_domain`]).
    ///
    /// [`ModelChecks::check_domain`]: super::ModelChecks::check_domain
    Error,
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

    /// The interpolated value at `a`: on the segment `i` of `a`
    /// ([`Scalar::piecewise`]) `(a - x_i) (y_{i+1} - y_i) / (x_{i+1} - x_i) +
    /// y_i`; with the `clamp` policy `y_0` below `x_0` and `y_{n-1}` above
    /// `x_{n-1}` ([`Scalar::select`]). The choices are those two methods,
    /// not branches on the value: a number takes them as branches, a
    /// tracing scalar records every segment and both sides of the clamp.
    pub fn eval<D: Scalar>(&self, a: D) -> D {
        let (x, y) = (&self.x, &self.values);
        let n = x.len();
        // the piece is inlined into both arms below, so that a number's
        // lookup makes no call (the large duals included)
        let inside = || {
            D::piecewise(
                a,
                x,
                #[inline(always)]
                |i| {
                    let slope = (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
                    (a - x[i]) * slope + y[i]
                },
            )
        };
        match self.policy {
            OutOfRangePolicy::Clamp => D::select(
                a,
                Cmp::Lt,
                x[0],
                || lift(y[0]),
                || D::select(a, Cmp::Gt, x[n - 1], || lift(y[n - 1]), inside),
            ),
            OutOfRangePolicy::Error => inside(),
        }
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

    /// The argument `a` of the breakpoints `bp` as the table uses it:
    /// with the `clamp` policy held at `bp_0` below and at `bp_{n-1}` above
    /// ([`Scalar::select`]), else `a` itself.
    #[inline(always)]
    fn argument<D: Scalar>(&self, bp: &[f64], a: D) -> D {
        match self.policy {
            OutOfRangePolicy::Clamp => {
                let n = bp.len();
                D::select(
                    a,
                    Cmp::Lt,
                    bp[0],
                    || lift(bp[0]),
                    || D::select(a, Cmp::Gt, bp[n - 1], || lift(bp[n - 1]), || a),
                )
            }
            OutOfRangePolicy::Error => a,
        }
    }

    /// The coordinate `(a - bp_i) / (bp_{i+1} - bp_i)` of `a` in the
    /// segment `i` of the breakpoints `bp` (0 at `bp_i`, 1 at `bp_{i+1}`).
    #[inline(always)]
    fn coordinate<D: Scalar>(bp: &[f64], i: usize, a: D) -> D {
        (a - bp[i]) * (1.0 / (bp[i + 1] - bp[i]))
    }

    /// The interpolated value at `(a0, a1)`: the arguments clamped (policy
    /// `clamp`), then on the cell `(i, j)` of their segments (a
    /// [`Scalar::piecewise`] over the first argument of a piecewise over
    /// the second) the bilinear `(1 - tx)(1 - ty) f_ij + tx (1 - ty)
    /// f_{i+1,j} + (1 - tx) ty f_{i,j+1} + tx ty f_{i+1,j+1}` in the cell's
    /// coordinates `tx`, `ty`. The choices are [`Scalar::select`] and
    /// [`Scalar::piecewise`], not branches on the value: a number takes them
    /// as branches, a tracing scalar records every cell and both sides of
    /// the clamps.
    pub fn eval<D: Scalar>(&self, a0: D, a1: D) -> D {
        let m = self.y.len();
        let f = |ii: usize, jj: usize| self.values[ii * m + jj];
        // the first argument clamped, its segment and coordinate, then the
        // second's, and the cell's formula: for a number these operations in
        // this order, and no call (the pieces are inlined)
        let a0 = self.argument(&self.x, a0);
        D::piecewise(
            a0,
            &self.x,
            #[inline(always)]
            |i| {
                let tx = Self::coordinate(&self.x, i, a0);
                let a1 = self.argument(&self.y, a1);
                D::piecewise(
                    a1,
                    &self.y,
                    #[inline(always)]
                    |j| {
                        let ty = Self::coordinate(&self.y, j, a1);
                        let one = D::one();
                        (one - tx) * (one - ty) * f(i, j)
                            + tx * (one - ty) * f(i + 1, j)
                            + (one - tx) * ty * f(i, j + 1)
                            + tx * ty * f(i + 1, j + 1)
                    },
                )
            },
        )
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
