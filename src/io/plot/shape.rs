//! Mode-shape phasor diagrams: one arrow per state of a mode's shape, and
//! the units of the states.

use super::draw::{
    bad_data, bold, color, font, greek, header, label_box, render, sig, text_size, ticks, Ctx,
    DrawResult, Figure, Placer, AXIS, COLORS, GRID_BOLD, GRID_LIGHT,
};
use crate::analysis::modes::Mode;
#[cfg(doc)]
use crate::error::Error;
use crate::error::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// The unit of a state of the chapter's variables (2.99a), (2.106a) or of
/// the full model (`-` for the nondimensional `u = dU/Vref`).
pub fn state_unit(name: &str) -> &'static str {
    match name {
        "u" => "-",
        "alpha" | "beta" | "theta" | "phi" | "psi" => "rad",
        "p" | "q" | "r" => "rad/s",
        "U" | "V" | "W" => "m/s",
        _ => "",
    }
}

struct ShapePlot<'a> {
    title: &'a str,
    mode: &'a Mode,
    rows: Vec<(&'static str, f64, f64)>,
}

impl Figure for ShapePlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        let m = self.mode;
        let period = m
            .period
            .map(|p| format!(", period {} s", sig(p)))
            .unwrap_or_default();
        let sub = format!(
            "{}: λ = {} {} {}i 1/s, ωn = {} rad/s, ζ = {}{period}",
            m.name,
            sig(m.eigenvalue.0),
            if m.eigenvalue.1 < 0.0 { "−" } else { "+" },
            sig(m.eigenvalue.1.abs()),
            sig(m.wn),
            sig(m.zeta),
        );
        header(root, self.title, Some(&sub))?;
        let body = root.margin(55, 0, 0, 0);
        let (left, _) = body.split_horizontally(545);
        let rmax = self.rows.iter().map(|r| r.1).fold(0.0f64, f64::max);
        let r = if rmax > 0.0 { 1.25 * rmax } else { 1.0 };
        let on = greek(m.normalized_on);
        let mut chart = ChartBuilder::on(&left)
            .margin(10)
            .x_label_area_size(50)
            .y_label_area_size(50)
            .build_cartesian_2d(-r..r, -r..r)
            .ctx()?;
        let xd = format!("real part (state unit per unit {on})");
        let yd = format!("imaginary part (per unit {on})");
        chart
            .configure_mesh()
            .x_desc(xd.as_str())
            .y_desc(yd.as_str())
            .axis_desc_style(font(14.0))
            .label_style(font(12.0))
            .x_label_formatter(&ticks(2.0 * r))
            .y_label_formatter(&ticks(2.0 * r))
            .x_labels(7)
            .y_labels(7)
            .light_line_style(GRID_LIGHT)
            .bold_line_style(GRID_BOLD)
            .draw()
            .ctx()?;
        chart
            .draw_series([
                PathElement::new(vec![(-r, 0.0), (r, 0.0)], AXIS.stroke_width(1)),
                PathElement::new(vec![(0.0, -r), (0.0, r)], AXIS.stroke_width(1)),
            ])
            .ctx()?;
        let o = chart.backend_coord(&(0.0, 0.0));
        let (px, py) = chart.plotting_area().get_pixel_range();
        let mut placer = Placer::new((px.start, py.start, px.end, py.end));
        let mut tips = Vec::new();
        for (k, (_, mag, ph)) in self.rows.iter().enumerate() {
            let (s, c) = ph.to_radians().sin_cos();
            let tip = chart.backend_coord(&(mag * c, mag * s));
            tips.push((k, tip));
            let (dx, dy) = ((tip.0 - o.0) as f64, (tip.1 - o.1) as f64);
            let len = dx.hypot(dy);
            let col = color(k);
            if len < 12.0 {
                root.draw(&Circle::new(tip, 4, col.filled())).ctx()?;
                placer.reserve((tip.0 - 5, tip.1 - 5, tip.0 + 5, tip.1 + 5));
                continue;
            }
            let (ux, uy) = (dx / len, dy / len);
            let head = 13.0f64.min(0.4 * len);
            let base = (tip.0 as f64 - ux * head, tip.1 as f64 - uy * head);
            root.draw(&PathElement::new(
                vec![o, (base.0 as i32, base.1 as i32)],
                col.stroke_width(3),
            ))
            .ctx()?;
            let wing = 0.42 * head;
            root.draw(&Polygon::new(
                vec![
                    tip,
                    ((base.0 - uy * wing) as i32, (base.1 + ux * wing) as i32),
                    ((base.0 + uy * wing) as i32, (base.1 - ux * wing) as i32),
                ],
                col.filled(),
            ))
            .ctx()?;
            placer.reserve((
                tip.0.min(base.0 as i32) - 2,
                tip.1.min(base.1 as i32) - 2,
                tip.0.max(base.0 as i32) + 2,
                tip.1.max(base.1 as i32) + 2,
            ));
        }
        // origin marker
        root.draw(&Circle::new(o, 3, BLACK.filled())).ctx()?;
        for &(k, tip) in &tips {
            let name = greek(self.rows[k].0);
            let col = color(k);
            let style = bold(15.0).color(&col);
            let size = text_size(root, name, &style)?;
            let dir = ((tip.0 - o.0) as f64, (tip.1 - o.1) as f64);
            let (lx, ly) = placer.place(tip, size, dir);
            label_box(root, name, (lx, ly), size, &style)?;
        }
        // legend and table on the right
        let x0 = 550;
        let mut y = 80;
        root.draw(&Text::new("legend: mode shape", (x0, y), bold(15.0)))
            .ctx()?;
        y += 26;
        for (k, (name, mag, ph)) in self.rows.iter().enumerate() {
            let col = color(k);
            root.draw(&PathElement::new(
                vec![(x0, y + 9), (x0 + 24, y + 9)],
                col.stroke_width(3),
            ))
            .ctx()?;
            root.draw(&Text::new(
                format!("{} ({})", greek(name), state_unit(name)),
                (x0 + 32, y),
                bold(14.0).color(&col),
            ))
            .ctx()?;
            root.draw(&Text::new(
                format!("|·| = {}   ∠ {:+.1}°", sig(*mag), ph),
                (x0 + 32, y + 19),
                font(13.0),
            ))
            .ctx()?;
            y += 46;
        }
        y += 6;
        for line in [
            format!("normalized on {on}: |{on}| = 1, ∠ 0°"),
            "arrow length: magnitude in the".to_string(),
            format!("state's unit per unit of {on}"),
            "angle: phase, counterclockwise".to_string(),
            "from the real axis (deg)".to_string(),
        ] {
            root.draw(&Text::new(line, (x0, y), font(12.0))).ctx()?;
            y += 17;
        }
        Ok(())
    }
}

/// A mode-shape phasor diagram: for each state of `mode.shape`, an arrow
/// from the origin of length the magnitude (state unit per unit of
/// `mode.normalized_on`) at the phase angle (counterclockwise from the real
/// axis), labelled with the state; a legend table lists magnitude, unit
/// and phase (deg). Arrows too short to draw are shown as dots (their values
/// are in the table).
///
/// Errors: no finite shape component ([`Error::InvalidParameter`]); the path
/// or writing it ([`Error::File`]).
pub fn plot_mode_shape(path: impl AsRef<Path>, title: &str, mode: &Mode) -> Result<PathBuf> {
    let rows: Vec<(&'static str, f64, f64)> = mode
        .shape
        .iter()
        .copied()
        .filter(|(_, m, p)| m.is_finite() && p.is_finite())
        .collect();
    if rows.is_empty() {
        return Err(bad_data("mode.shape", "no finite component to plot"));
    }
    if rows.len() > COLORS.len() {
        return Err(bad_data(
            "mode.shape",
            &format!("at most {} states can be drawn", COLORS.len()),
        ));
    }
    render(path.as_ref(), &ShapePlot { title, mode, rows })
}
