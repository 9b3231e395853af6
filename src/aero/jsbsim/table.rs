//! JSBSim's interpolation tables (FGTable) of one dimension or more
//! (nested sub-tables from three), generic over the scalar.
//!
//! Linear interpolation between breakpoints in each dimension, and at and
//! beyond the ends the end value (each argument is clamped to its
//! breakpoints before the lookup, so the derivative outside is zero, as
//! JSBSim's table is flat there). The clamp is [`Scalar::select`] and the
//! segment [`Scalar::piecewise`], so the tracing scalar records every
//! segment and both sides of each end. Breakpoints are strictly increasing
//! (the loader checks them and names the table where they are not).

use super::expr::Expr;
use crate::model::scalar::{lift, Scalar};
use crate::model::symbolic::Cmp;

/// The data of a table: a leaf of one or two dimensions, or, for three
/// dimensions and more, one sub-table per breakpoint of the last axis
/// (JSBSim's nested `<tableData breakPoint="...">`, each with breakpoints
/// of its own).
#[derive(Debug, Clone, PartialEq)]
pub enum Grid {
    /// A 1-D (`cols` empty) or 2-D table: values row by row, `data[r *
    /// cols.len().max(1) + c]`.
    Leaf {
        /// Row breakpoints, strictly increasing, at least one.
        rows: Vec<f64>,
        /// Column breakpoints (empty for 1-D), strictly increasing.
        cols: Vec<f64>,
        /// The values.
        data: Vec<f64>,
    },
    /// One sub-table (of one dimension less) per breakpoint of this
    /// table's last axis.
    Nested {
        /// The breakpoints of the last axis, strictly increasing.
        breakpoints: Vec<f64>,
        /// The sub-tables, one per breakpoint.
        subs: Vec<Grid>,
    },
}

impl Grid {
    /// The number of dimensions.
    pub fn dims(&self) -> usize {
        match self {
            Grid::Leaf { cols, .. } => 1 + usize::from(!cols.is_empty()),
            Grid::Nested { subs, .. } => 1 + subs[0].dims(),
        }
    }

    /// The value at the arguments `args` (row, column, table, axis 4, ...).
    fn eval<D: Scalar>(&self, args: &[D]) -> D {
        match self {
            Grid::Leaf { rows, cols, data } => {
                if cols.is_empty() {
                    return interp(args[0], rows, |r| lift::<D>(data[r]));
                }
                let n = cols.len();
                interp(args[0], rows, |r| {
                    interp(args[1], cols, |c| lift::<D>(data[r * n + c]))
                })
            }
            Grid::Nested { breakpoints, subs } => {
                let d = self.dims();
                interp(args[d - 1], breakpoints, |k| subs[k].eval(args))
            }
        }
    }
}

/// An interpolation table (FGTable) of one dimension or more: its
/// arguments in JSBSim's axis order (`row`, `column`, `table`, `axis4`,
/// ...) and its data.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The arguments (properties, possibly negated), one per dimension.
    pub args: Vec<Expr>,
    /// The breakpoints and values.
    pub grid: Grid,
}

/// `x` clamped to `[bp[0], bp[n-1]]`.
#[inline]
fn clamp_arg<D: Scalar>(x: D, bp: &[f64]) -> D {
    let (lo, hi) = (bp[0], bp[bp.len() - 1]);
    D::select(
        x,
        Cmp::Lt,
        lo,
        || lift(lo),
        || D::select(x, Cmp::Gt, hi, || lift(hi), || x),
    )
}

/// Interpolate over one axis: `f(i)` is the value at breakpoint `i`.
#[inline]
fn interp<D: Scalar>(x: D, bp: &[f64], mut f: impl FnMut(usize) -> D) -> D {
    if bp.len() == 1 {
        return f(0);
    }
    let xc = clamp_arg(x, bp);
    D::piecewise(xc, bp, |i| {
        let (x0, x1) = (bp[i], bp[i + 1]);
        let (y0, y1) = (f(i), f(i + 1));
        // JSBSim: factor = (key - x0) / (x1 - x0); value = factor (y1 - y0) + y0
        (xc - x0) / (x1 - x0) * (y1 - y0) + y0
    })
}

impl Table {
    /// The value of the table at the arguments' values.
    pub fn eval<D: Scalar>(&self, vals: &[D]) -> D {
        let mut args = [lift::<D>(0.0); 8];
        for (a, e) in args.iter_mut().zip(&self.args) {
            *a = e.eval::<D>(vals);
        }
        self.grid.eval(&args[..self.args.len()])
    }
}
