//! JSBSim's interpolation tables (FGTable) of one, two and three
//! dimensions, generic over the scalar.
//!
//! Linear interpolation between breakpoints in each dimension, and at and
//! beyond the ends the end value (each argument is clamped to its
//! breakpoints before the lookup, so the derivative outside is zero, as
//! JSBSim's table is flat there). The clamp is [`Scalar::select`] and the
//! segment [`Scalar::piecewise`], so the tracing scalar records every
//! segment and both sides of each end. Breakpoints are strictly increasing
//! (the loader checks them and names the table where they are not).

use super::expr::{Expr, PropId};
use crate::model::scalar::{lift, Scalar};
use crate::model::symbolic::Cmp;

/// One lookup argument of a table (`<independentVar>`) and its breakpoints.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The argument (a property, possibly negated).
    pub arg: Expr,
    /// The breakpoints, strictly increasing, at least one.
    pub breakpoints: Vec<f64>,
}

/// An interpolation table: 1-D (`row`), 2-D (`row`, `column`) or 3-D (`row`,
/// `column`, `table`), with its data in row-major order `data[(t * rows +
/// r) * cols + c]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The axes in JSBSim's order `row`, `column`, `table` (one to three).
    pub axes: Vec<Axis>,
    /// The values, `data[(t * rows + r) * cols + c]` (`cols = 1` for a 1-D
    /// table, one block for a 1-D or 2-D table).
    pub data: Vec<f64>,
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
        (xc - x0) * (1.0 / (x1 - x0)) * (y1 - y0) + y0
    })
}

impl Table {
    /// Number of rows (breakpoints of the first axis).
    fn rows(&self) -> usize {
        self.axes[0].breakpoints.len()
    }

    /// Number of columns (1 for a 1-D table).
    fn cols(&self) -> usize {
        self.axes.get(1).map_or(1, |a| a.breakpoints.len())
    }

    /// The value of the table at the arguments' values.
    pub fn eval<D: Scalar>(&self, vals: &[D]) -> D {
        let (rows, cols) = (self.rows(), self.cols());
        let row = self.axes[0].arg.eval::<D>(vals);
        let col = self.axes.get(1).map(|a| a.arg.eval::<D>(vals));
        let tab = self.axes.get(2).map(|a| a.arg.eval::<D>(vals));
        let block = |t: usize| {
            let base = t * rows * cols;
            let at_row = |r: usize| match (col, self.axes.get(1)) {
                (Some(c), Some(ax)) => interp(c, &ax.breakpoints, |k| {
                    lift::<D>(self.data[base + r * cols + k])
                }),
                _ => lift::<D>(self.data[base + r]),
            };
            interp(row, &self.axes[0].breakpoints, at_row)
        };
        match (tab, self.axes.get(2)) {
            (Some(t), Some(ax)) => interp(t, &ax.breakpoints, block),
            _ => block(0),
        }
    }

    /// Every property the table's arguments read, appended to `out`.
    pub fn reads(&self, out: &mut Vec<PropId>) {
        for a in &self.axes {
            a.arg.reads(out);
        }
    }

    /// The table with its arguments' properties renamed by `f`.
    pub fn map_props(&mut self, f: &impl Fn(PropId) -> PropId) {
        for a in &mut self.axes {
            a.arg.map_props(f);
        }
    }
}
