//! Linear versus nonlinear time responses, one panel per state, and the
//! display units and default states of those plots.

use super::draw::{
    bad_data, color, font, greek, header, header_legend, padded, render, sig, tick, ticks, Ctx,
    DrawResult, Figure, GRID_BOLD, GRID_LIGHT,
};
use crate::analysis::response::Comparison;
use crate::error::Result;
use crate::model::equations::{state, N_STATES};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Display factor and unit of a state in response plots: angles and rates
/// in degrees, speeds in m/s.
pub fn display_unit(i: usize) -> (f64, &'static str) {
    match i {
        state::U | state::V | state::W => (1.0, "m/s"),
        state::P | state::Q | state::R => (180.0 / std::f64::consts::PI, "deg/s"),
        _ => (180.0 / std::f64::consts::PI, "deg"),
    }
}

/// The longitudinal states shown by default for a symmetric input (`U, W,
/// q, theta`).
pub const LONGITUDINAL_STATES: [usize; 4] = [state::U, state::W, state::Q, state::THETA];
/// The lateral-directional states shown by default for an asymmetric input
/// (`V, p, r, phi`).
pub const LATERAL_STATES: [usize; 4] = [state::V, state::P, state::R, state::PHI];
/// Most panels in one response plot.
pub const MAX_PANELS: usize = 6;

struct ResponsePlot<'a> {
    title: &'a str,
    cmp: &'a Comparison,
    states: &'a [usize],
}

impl Figure for ResponsePlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        let c = self.cmp;
        header(root, self.title, Some(&c.input.describe()))?;
        // legend of the whole figure, in the header band
        let (nl, lin) = (color(0), color(1));
        header_legend(
            root,
            60,
            &[
                ("nonlinear F(x', x, u) = 0".to_string(), nl, false),
                ("linear x' = Ax + Bu".to_string(), lin, true),
            ],
        )?;
        let body = root.margin(72, 4, 4, 4);
        let panels = body.split_evenly((self.states.len(), 1));
        let t_end = c.nonlinear.times.last().copied().unwrap_or(1.0);
        let n = self.states.len();
        for (k, (&i, area)) in self.states.iter().zip(panels.iter()).enumerate() {
            let (f, unit) = display_unit(i);
            let a: Vec<(f64, f64)> = c
                .nonlinear
                .times
                .iter()
                .zip(&c.nonlinear.states)
                .map(|(t, x)| (*t, x[i] * f))
                .collect();
            let b: Vec<(f64, f64)> = c
                .linear
                .times
                .iter()
                .zip(&c.linear.states)
                .map(|(t, x)| (*t, x[i] * f))
                .collect();
            let lo = a
                .iter()
                .chain(&b)
                .map(|p| p.1)
                .fold(f64::INFINITY, f64::min);
            let hi = a
                .iter()
                .chain(&b)
                .map(|p| p.1)
                .fold(f64::NEG_INFINITY, f64::max);
            let (lo, hi) = if hi - lo <= 0.0 {
                (lo - 1.0, hi + 1.0)
            } else {
                padded(lo, hi, 0.1)
            };
            let last = k + 1 == n;
            // how far apart, as the panel's caption
            let d = &c.differences[i];
            let rel = d
                .relative
                .map(|r| format!(" ({:.1} % of the linear peak)", 100.0 * r))
                .unwrap_or_default();
            let note = format!(
                "Δ{}: max |nonlinear − linear| = {} {unit} at t = {:.2} s{rel}",
                greek(state::NAMES[i]),
                sig(d.max_abs * f),
                d.time_of_max
            );
            let mut chart = ChartBuilder::on(area)
                .caption(note, font(12.0))
                .margin(2)
                .margin_right(16)
                .x_label_area_size(if last { 40 } else { 22 })
                .y_label_area_size(78)
                .build_cartesian_2d(0.0..t_end, lo..hi)
                .ctx()?;
            let ydesc = format!("Δ{} ({unit})", greek(state::NAMES[i]));
            let fy = ticks(hi - lo);
            let mut mesh = chart.configure_mesh();
            mesh.y_desc(ydesc.as_str())
                .axis_desc_style(font(14.0))
                .label_style(font(12.0))
                .x_label_formatter(&tick)
                .y_label_formatter(&fy)
                .y_labels((area.dim_in_pixel().1 as usize / 40).max(3))
                .x_labels(10)
                .light_line_style(GRID_LIGHT)
                .bold_line_style(GRID_BOLD);
            if last {
                mesh.x_desc("time t (s)");
            }
            mesh.draw().ctx()?;
            chart
                .draw_series(LineSeries::new(a, nl.stroke_width(2)))
                .ctx()?;
            chart
                .draw_series(DashedLineSeries::new(b, 7, 4, lin.stroke_width(2)))
                .ctx()?;
        }
        Ok(())
    }
}

/// Linear versus nonlinear time responses (from
/// [`compare_responses`](crate::analysis::response::compare_responses)): one panel per
/// state in `states` (indices from [`state`], at most [`MAX_PANELS`]), the
/// perturbation from the reference against time (s), angles and rates in
/// degrees (see [`display_unit`]); the nonlinear response solid, the linear
/// one dashed (legend at the top), the input described under the title, and
/// in each panel the largest difference and when it occurs.
pub fn plot_response(
    path: impl AsRef<Path>,
    title: &str,
    cmp: &Comparison,
    states: &[usize],
) -> Result<PathBuf> {
    if states.is_empty() || states.len() > MAX_PANELS {
        return Err(bad_data(
            "states",
            &format!("choose 1 to {MAX_PANELS} states to plot"),
        ));
    }
    if let Some(&i) = states.iter().find(|&&i| i >= N_STATES) {
        return Err(bad_data(
            "states",
            &format!("state index {i} is not one of 0..{N_STATES}"),
        ));
    }
    if cmp.nonlinear.is_empty()
        || cmp.nonlinear.len() != cmp.linear.len()
        || cmp
            .nonlinear
            .states
            .iter()
            .chain(&cmp.linear.states)
            .any(|x| x.iter().any(|v| !v.is_finite()))
    {
        return Err(bad_data(
            "responses",
            "the two histories must be non-empty, of equal length and finite",
        ));
    }
    render(path.as_ref(), &ResponsePlot { title, cmp, states })
}
