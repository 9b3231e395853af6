//! The pole map: the eigenvalues of groups of modes in the complex plane,
//! with a zoomed second panel for the slow modes.

use super::draw::{
    bad_data, color, emptiest_corner, font, header, label_box, render, text_size, ticks, Ctx,
    DrawResult, Figure, Placer, AXIS, GRID_BOLD, GRID_LIGHT,
};
#[cfg(doc)]
use super::PlotFormat;
use crate::analysis::modes::Mode;
#[cfg(doc)]
use crate::error::Error;
use crate::error::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

struct Pole {
    re: f64,
    im: f64,
    group: usize,
    label: Option<String>,
}

struct PoleMap<'a> {
    title: &'a str,
    groups: Vec<&'a str>,
    poles: Vec<Pole>,
}

fn marker<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    group: usize,
    (x, y): (i32, i32),
) -> DrawResult {
    let c = color(group);
    match group % 3 {
        0 => root.draw(&Cross::new((x, y), 6, c.stroke_width(3))).ctx(),
        1 => root
            .draw(&TriangleMarker::new((x, y), 7, c.stroke_width(2)))
            .ctx(),
        _ => root.draw(&Circle::new((x, y), 5, c.stroke_width(2))).ctx(),
    }
}

impl PoleMap<'_> {
    #[allow(clippy::too_many_arguments)]
    fn panel<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        area: &DrawingArea<DB, Shift>,
        caption: &str,
        subset: &[usize],
        labelled: &[usize],
        legend: bool,
    ) -> DrawResult {
        let re_lo = subset
            .iter()
            .map(|&i| self.poles[i].re)
            .fold(0.0f64, f64::min);
        let re_hi = subset
            .iter()
            .map(|&i| self.poles[i].re)
            .fold(0.0f64, f64::max);
        let im_hi = subset
            .iter()
            .map(|&i| self.poles[i].im.abs())
            .fold(0.0f64, f64::max);
        let span = (re_hi - re_lo).max(im_hi).max(1e-12);
        let (x0, x1) = (re_lo - 0.12 * span, re_hi + 0.12 * span);
        let y = if im_hi > 0.0 {
            (im_hi * 1.3).max(0.25 * span)
        } else {
            0.4 * span
        };
        let mut chart = ChartBuilder::on(area)
            .caption(caption, font(15.0))
            .margin(8)
            .margin_right(14)
            .x_label_area_size(48)
            .y_label_area_size(62)
            .build_cartesian_2d(x0..x1, -y..y)
            .ctx()?;
        chart
            .configure_mesh()
            .x_desc("real part σ (1/s)")
            .y_desc("imaginary part ω (rad/s)")
            .axis_desc_style(font(15.0))
            .label_style(font(12.0))
            .x_label_formatter(&ticks(x1 - x0))
            .y_label_formatter(&ticks(2.0 * y))
            .x_labels(6)
            .y_labels(7)
            .light_line_style(GRID_LIGHT)
            .bold_line_style(GRID_BOLD)
            .draw()
            .ctx()?;
        // the axes through the origin; the imaginary axis is the stability
        // boundary
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(x0, 0.0), (x1, 0.0)],
                AXIS.stroke_width(1),
            )))
            .ctx()?;
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(0.0, -y), (0.0, y)],
                BLACK.stroke_width(2),
            )))
            .ctx()?;
        // legend entries: one per group, drawn by plotters
        if legend {
            for (g, name) in self.groups.iter().enumerate() {
                let c = color(g);
                let shape = g % 3;
                chart
                    .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
                    .ctx()?
                    .label(*name)
                    .legend(move |(px, py)| -> DynElement<'static, DB, (i32, i32)> {
                        match shape {
                            0 => Cross::new((px + 8, py), 6, c.stroke_width(3)).into_dyn(),
                            1 => TriangleMarker::new((px + 8, py), 7, c.stroke_width(2)).into_dyn(),
                            _ => Circle::new((px + 8, py), 5, c.stroke_width(2)).into_dyn(),
                        }
                    });
            }
        }
        // markers, in pixels
        let (px, py) = chart.plotting_area().get_pixel_range();
        let mut placer = Placer::new((px.start, py.start, px.end, py.end));
        let mut pix = Vec::new();
        for &i in subset {
            let p = &self.poles[i];
            let c = chart.backend_coord(&(p.re, p.im));
            placer.reserve((c.0 - 7, c.1 - 7, c.0 + 7, c.1 + 7));
            pix.push((i, c));
        }
        for &(i, c) in &pix {
            marker(root, self.poles[i].group, c)?;
        }
        if legend {
            let pts: Vec<(f64, f64)> = subset
                .iter()
                .map(|&i| (self.poles[i].re, self.poles[i].im))
                .collect();
            let corner = emptiest_corner(&pts, (x0, x1), (-y, y));
            chart
                .configure_series_labels()
                .position(corner.clone())
                .background_style(WHITE.mix(0.9))
                .border_style(AXIS)
                .label_font(font(14.0))
                .margin(8)
                .draw()
                .ctx()?;
            // keep labels off the legend box (its size, estimated)
            let (w, h) = (170, 24 * self.groups.len() as i32 + 20);
            let (l, t) = match corner {
                SeriesLabelPosition::UpperLeft => (px.start, py.start),
                SeriesLabelPosition::UpperRight => (px.end - w, py.start),
                SeriesLabelPosition::LowerLeft => (px.start, py.end - h),
                _ => (px.end - w, py.end - h),
            };
            placer.reserve((l, t, l + w, t + h));
        }
        let style = font(14.0);
        for (c, l) in self.labels(labelled, &pix, chart.backend_coord(&(0.0, 0.0))) {
            let size = text_size(root, &l, &style)?;
            let (lx, ly) = placer.place(c, size, (0.0, 0.0));
            label_box(root, &l, (lx, ly), size, &style)?;
        }
        Ok(())
    }
}

impl PoleMap<'_> {
    /// The labels of a panel, at their poles' pixels: poles at the same
    /// eigenvalue (the neutral roots of the 12-state model at the origin)
    /// share one label listing their names, one per line; a non-zero pole drawn within a
    /// marker of the origin (the height mode beside the phugoid) has its
    /// eigenvalue added, `name (λ = -5.74e-4)`, since the scale cannot show
    /// it.
    fn labels(
        &self,
        labelled: &[usize],
        pix: &[(usize, (i32, i32))],
        origin: (i32, i32),
    ) -> Vec<((i32, i32), String)> {
        /// A label being built: its pole's pixel, its text, its eigenvalue.
        struct Label {
            at: (i32, i32),
            text: String,
            eigenvalue: (f64, f64),
        }
        let mut out: Vec<Label> = Vec::new();
        for &(i, c) in pix {
            if !labelled.contains(&i) {
                continue;
            }
            let p = &self.poles[i];
            let Some(name) = &p.label else {
                continue;
            };
            if let Some(same) = out.iter_mut().find(|o| o.eigenvalue == (p.re, p.im)) {
                same.text = format!("{}\n{name}", same.text);
                continue;
            }
            let near_origin = (c.0 - origin.0).abs() <= 7 && (c.1 - origin.1).abs() <= 7;
            let text = if near_origin && p.re.hypot(p.im) > 0.0 {
                if p.im == 0.0 {
                    format!("{name} (λ = {:.2e})", p.re)
                } else {
                    format!("{name} (λ = {:.2e} ± {:.2e}i)", p.re, p.im.abs())
                }
            } else {
                name.clone()
            };
            out.push(Label {
                at: c,
                text,
                eigenvalue: (p.re, p.im),
            });
        }
        out.into_iter().map(|l| (l.at, l.text)).collect()
    }
}

impl Figure for PoleMap<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        header(
            root,
            self.title,
            Some("eigenvalues λ = σ ± iω of the state matrices; left of the thick line is stable"),
        )?;
        let body = root.margin(55, 0, 0, 0);
        let rmax = self
            .poles
            .iter()
            .map(|p| p.re.hypot(p.im))
            .fold(0.0f64, f64::max);
        let all: Vec<usize> = (0..self.poles.len()).collect();
        let slow: Vec<usize> = all
            .iter()
            .copied()
            .filter(|&i| self.poles[i].re.hypot(self.poles[i].im) < 0.12 * rmax)
            .collect();
        if slow.is_empty() || slow.len() == all.len() {
            return self.panel(root, &body, "all modes", &all, &all, true);
        }
        let fast: Vec<usize> = all.iter().copied().filter(|i| !slow.contains(i)).collect();
        let (left, right) = body.split_horizontally(430);
        self.panel(
            root,
            &left,
            "all modes (the slow ones zoomed at right)",
            &all,
            &fast,
            true,
        )?;
        self.panel(root, &right, "slow modes (zoom)", &slow, &slow, false)
    }
}

/// A pole map: the eigenvalues of each group of modes (e.g.
/// `("longitudinal", &lon_modes)`, `("lateral", &lat_modes)` from
/// [`longitudinal_modes`](crate::analysis::modes::longitudinal_modes) and
/// [`lateral_modes`](crate::analysis::modes::lateral_modes)) in the complex plane,
/// real part (1/s) against imaginary part (rad/s), each labelled with its
/// mode name, one marker shape and colour per group (legend). A complex
/// mode is drawn at both conjugates and labelled once. When some poles are
/// much slower than the fastest (|λ| below 12 % of the largest), a second
/// panel zooms on them (the phugoid, spiral and heading modes of a
/// conventional aircraft).
///
/// Errors: no finite eigenvalue ([`Error::InvalidParameter`]); the path
/// ([`PlotFormat::resolve`]) or writing it ([`Error::File`]).
pub fn plot_pole_map(
    path: impl AsRef<Path>,
    title: &str,
    groups: &[(&str, &[Mode])],
) -> Result<PathBuf> {
    let mut poles = Vec::new();
    for (g, (_, modes)) in groups.iter().enumerate() {
        for m in modes.iter() {
            let (re, im) = m.eigenvalue;
            if !(re.is_finite() && im.is_finite()) {
                continue;
            }
            poles.push(Pole {
                re,
                im: im.abs(),
                group: g,
                label: Some(m.name.clone()),
            });
            if im != 0.0 {
                poles.push(Pole {
                    re,
                    im: -im.abs(),
                    group: g,
                    label: None,
                });
            }
        }
    }
    if poles.is_empty() {
        return Err(bad_data("modes", "no finite eigenvalue to plot"));
    }
    let fig = PoleMap {
        title,
        groups: groups.iter().map(|(n, _)| *n).collect(),
        poles,
    };
    render(path.as_ref(), &fig)
}
