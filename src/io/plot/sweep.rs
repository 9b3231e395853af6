//! Parameter sweeps: natural frequency and damping ratio of modes against
//! a swept parameter.

use super::draw::{
    bad_data, color, font, header, header_legend, padded, render, ticks, Ctx, DrawResult, Figure,
    GRID_BOLD, GRID_LIGHT,
};
#[cfg(doc)]
use crate::error::Error;
use crate::error::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// One point of a sweep: `(x, wn, zeta)`, the swept parameter (in its
/// unit), natural frequency (rad/s) and damping ratio (-).
pub type SweepPoint = (f64, f64, f64);

/// One series of a sweep plot: its legend label and its points.
pub type SweepSeries<'a> = (&'a str, &'a [SweepPoint]);

struct SweepPlot<'a> {
    title: &'a str,
    xdesc: String,
    series: Vec<(&'a str, Vec<SweepPoint>)>,
}

impl Figure for SweepPlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        header(
            root,
            self.title,
            Some("natural frequency ωn = |λ| and damping ratio ζ = −Re λ / |λ|"),
        )?;
        let entries: Vec<(String, RGBColor, bool)> = self
            .series
            .iter()
            .enumerate()
            .map(|(k, (n, _))| (n.to_string(), color(k), false))
            .collect();
        let used = header_legend(root, 60, &entries)?;
        let body = root.margin(52 + used as u32, 4, 4, 4);
        let h = body.dim_in_pixel().1;
        let (top, bottom) = body.split_vertically(h / 2);
        let all = || self.series.iter().flat_map(|s| s.1.iter());
        let (xlo, xhi) = padded(
            all().map(|p| p.0).fold(f64::INFINITY, f64::min),
            all().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max),
            0.03,
        );
        for (k, area) in [top, bottom].iter().enumerate() {
            let val = |p: &SweepPoint| if k == 0 { p.1 } else { p.2 };
            let lo = all().map(val).fold(f64::INFINITY, f64::min);
            let hi = all().map(val).fold(f64::NEG_INFINITY, f64::max);
            let (lo, hi) = if k == 0 {
                padded(lo.min(0.0), hi, 0.08)
            } else {
                padded(lo.min(0.0), hi.max(0.0), 0.1)
            };
            let mut chart = ChartBuilder::on(area)
                .margin(6)
                .margin_right(16)
                .x_label_area_size(if k == 1 { 44 } else { 30 })
                .y_label_area_size(70)
                .build_cartesian_2d(xlo..xhi, lo..hi)
                .ctx()?;
            let (fx, fy) = (ticks(xhi - xlo), ticks(hi - lo));
            let mut mesh = chart.configure_mesh();
            mesh.y_desc(if k == 0 {
                "natural frequency ωn (rad/s)"
            } else {
                "damping ratio ζ (-)"
            })
            .axis_desc_style(font(14.0))
            .label_style(font(12.0))
            .x_label_formatter(&fx)
            .y_label_formatter(&fy)
            .x_labels(8)
            .y_labels(6)
            .light_line_style(GRID_LIGHT)
            .bold_line_style(GRID_BOLD);
            if k == 1 {
                mesh.x_desc(self.xdesc.as_str());
            }
            mesh.draw().ctx()?;
            if k == 1 && lo < 0.0 && hi > 0.0 {
                chart
                    .draw_series(DashedLineSeries::new(
                        vec![(xlo, 0.0), (xhi, 0.0)],
                        6,
                        4,
                        BLACK.stroke_width(1),
                    ))
                    .ctx()?;
                let (x, y) = chart.backend_coord(&(xlo, 0.0));
                root.draw(&Text::new(
                    "ζ = 0: stability boundary (unstable below)",
                    (x + 6, y + 3),
                    font(12.0),
                ))
                .ctx()?;
            }
            for (s, (_, pts)) in self.series.iter().enumerate() {
                let col = color(s);
                let line: Vec<(f64, f64)> = pts.iter().map(|p| (p.0, val(p))).collect();
                chart
                    .draw_series(LineSeries::new(line.clone(), col.stroke_width(2)))
                    .ctx()?;
                chart
                    .draw_series(line.into_iter().map(|p| Circle::new(p, 3, col.filled())))
                    .ctx()?;
            }
        }
        Ok(())
    }
}

/// A sweep plot: the natural frequency `wn` (rad/s, top panel) and damping
/// ratio `zeta` (-, bottom panel) of one or more modes against a swept
/// parameter, from points `(x, wn, zeta)`, one series per mode (legend),
/// `x` in `unit` (the axis reads `parameter (unit)`, e.g. `speed (m/s)`).
/// Points are sorted by `x`; non-finite points are skipped.
///
/// Errors: no series or no finite point ([`Error::InvalidParameter`]); the
/// path or writing it ([`Error::File`]).
pub fn plot_sweep(
    path: impl AsRef<Path>,
    title: &str,
    parameter: &str,
    unit: &str,
    series: &[SweepSeries<'_>],
) -> Result<PathBuf> {
    let series: Vec<(&str, Vec<SweepPoint>)> = series
        .iter()
        .map(|(n, pts)| {
            let mut v: Vec<SweepPoint> = pts
                .iter()
                .copied()
                .filter(|p| p.0.is_finite() && p.1.is_finite() && p.2.is_finite())
                .collect();
            v.sort_by(|a, b| a.0.total_cmp(&b.0));
            (*n, v)
        })
        .filter(|(_, v)| !v.is_empty())
        .collect();
    if series.is_empty() {
        return Err(bad_data("sweep", "no finite point (x, wn, zeta) to plot"));
    }
    let xdesc = if unit.is_empty() {
        parameter.to_string()
    } else {
        format!("{parameter} ({unit})")
    };
    render(
        path.as_ref(),
        &SweepPlot {
            title,
            xdesc,
            series,
        },
    )
}
