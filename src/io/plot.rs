//! Plots with `plotters`: pole maps, linear versus nonlinear time
//! responses, mode-shape phasor diagrams and parameter sweeps.
//!
//! Every plot is [`WIDTH`] x [`HEIGHT`] pixels (800 x 600), with a title,
//! axes labelled with their units and a legend. The format follows the
//! file extension: `.svg` (the default; a path without an extension gets
//! `.svg` appended) or `.png`; any other extension is refused. Each function
//! returns the path it wrote.
//!
//! **No partial files.** The plot is drawn in memory, written to a hidden
//! temporary file in the target directory and renamed onto the target, so
//! a failure (a missing or unwritable directory, a full disk, bad data)
//! leaves no file behind and an existing target untouched. The directory
//! must exist: it is not created.
//!
//! Text is laid out with DejaVu Sans, embedded in the crate
//! (`assets/DejaVuSans.ttf`, Bitstream Vera licence,
//! `assets/DejaVuSans-LICENSE.txt`), so PNG output needs no system fonts;
//! SVG output names the `sans-serif` family and lets the viewer pick it.
//!
//! **Units.** Response plots show `U, V, W` in m/s and convert angles and
//! rates to degrees (`deg`, `deg/s`) for reading; pole maps show the real
//! part in 1/s and the imaginary part in rad/s; mode shapes are in the
//! units of the [`Mode`] (state unit per unit of the normalizing state).

use crate::analysis::modes::Mode;
use crate::analysis::response::Comparison;
use crate::error::{Error, Result};
use crate::model::equations::{state, N_STATES};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::OnceLock;

/// Width of every plot (pixels).
pub const WIDTH: u32 = 800;
/// Height of every plot (pixels).
pub const HEIGHT: u32 = 600;

/// The font embedded for text layout and PNG rendering (DejaVu Sans).
static FONT_DATA: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";

/// Output format of a plot, chosen by the file extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlotFormat {
    /// Scalable vector graphics (`.svg`), the default.
    Svg,
    /// 8-bit RGB PNG bitmap (`.png`).
    Png,
}

impl PlotFormat {
    /// The format for `path` and the path that will be written: `.svg` and
    /// `.png` (any case) choose the format, no extension means SVG with
    /// `.svg` appended, any other extension is [`Error::InvalidParameter`].
    pub fn resolve(path: &Path) -> Result<(PlotFormat, PathBuf)> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase());
        match ext.as_deref() {
            Some("svg") => Ok((PlotFormat::Svg, path.to_path_buf())),
            Some("png") => Ok((PlotFormat::Png, path.to_path_buf())),
            None => {
                let mut p = path.as_os_str().to_owned();
                p.push(".svg");
                Ok((PlotFormat::Svg, PathBuf::from(p)))
            }
            Some(other) => Err(Error::InvalidParameter {
                field: "plot path".into(),
                reason: format!(
                    "unknown plot format `.{other}` in {}: use .svg or .png",
                    path.display()
                ),
            }),
        }
    }
}

// ---------------------------------------------------------------------------
// rendering and atomic writing

type DrawResult = std::result::Result<(), String>;

trait Ctx<T> {
    fn ctx(self) -> std::result::Result<T, String>;
}

impl<T, E: std::fmt::Display> Ctx<T> for std::result::Result<T, E> {
    fn ctx(self) -> std::result::Result<T, String> {
        self.map_err(|e| e.to_string())
    }
}

/// A figure drawn on any plotters backend.
trait Figure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult;
}

fn register_fonts() -> Result<()> {
    static OK: OnceLock<bool> = OnceLock::new();
    let ok = *OK.get_or_init(|| {
        [FontStyle::Normal, FontStyle::Bold]
            .into_iter()
            .all(|s| plotters::style::register_font(FAMILY, s, FONT_DATA).is_ok())
    });
    if ok {
        Ok(())
    } else {
        Err(Error::File {
            path: "assets/DejaVuSans.ttf".into(),
            reason: "the embedded font could not be loaded".into(),
        })
    }
}

fn render<F: Figure>(path: &Path, fig: &F) -> Result<PathBuf> {
    let (format, target) = PlotFormat::resolve(path)?;
    register_fonts()?;
    let fail = |reason: String| Error::File {
        path: target.display().to_string(),
        reason: format!("cannot draw the plot: {reason}"),
    };
    let bytes = match format {
        PlotFormat::Svg => {
            let mut s = String::new();
            {
                let root = SVGBackend::with_string(&mut s, (WIDTH, HEIGHT)).into_drawing_area();
                root.fill(&WHITE).ctx().map_err(fail)?;
                fig.draw(&root).map_err(fail)?;
                root.present().ctx().map_err(fail)?;
            }
            s.into_bytes()
        }
        PlotFormat::Png => {
            let mut buf = vec![0u8; (WIDTH * HEIGHT * 3) as usize];
            {
                let root =
                    BitMapBackend::with_buffer(&mut buf, (WIDTH, HEIGHT)).into_drawing_area();
                root.fill(&WHITE).ctx().map_err(fail)?;
                fig.draw(&root).map_err(fail)?;
                root.present().ctx().map_err(fail)?;
            }
            encode_png(&buf).map_err(fail)?
        }
    };
    write_atomically(&target, &bytes)?;
    Ok(target)
}

fn encode_png(rgb: &[u8]) -> std::result::Result<Vec<u8>, String> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, WIDTH, HEIGHT);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut w = enc.write_header().ctx()?;
        w.write_image_data(rgb).ctx()?;
        w.finish().ctx()?;
    }
    Ok(out)
}

/// Write `bytes` to a temporary file beside `target`, then rename it onto
/// `target`; on any failure remove the temporary file.
fn write_atomically(target: &Path, bytes: &[u8]) -> Result<()> {
    use std::io::Write;
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let err = |reason: String| Error::File {
        path: target.display().to_string(),
        reason,
    };
    let name = target
        .file_name()
        .ok_or_else(|| err("the plot path has no file name".into()))?;
    let dir = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let tmp = dir.join(format!(
        ".{}.{}-{}.tmp",
        name.to_string_lossy(),
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    let write = || -> std::io::Result<()> {
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        drop(f);
        std::fs::rename(&tmp, target)
    };
    write().map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        err(format!("cannot write the plot: {e}"))
    })
}

// ---------------------------------------------------------------------------
// shared helpers

/// Colours (the "tab10" palette).
const COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
    RGBColor(23, 190, 207),
    RGBColor(127, 127, 127),
];
const GRID_LIGHT: RGBColor = RGBColor(238, 238, 238);
const GRID_BOLD: RGBColor = RGBColor(215, 215, 215);
const AXIS: RGBColor = RGBColor(120, 120, 120);

fn color(i: usize) -> RGBColor {
    COLORS[i % COLORS.len()]
}

fn font(size: f64) -> TextStyle<'static> {
    TextStyle::from((FAMILY, size).into_font()).color(&BLACK)
}

fn bold(size: f64) -> TextStyle<'static> {
    TextStyle::from((FAMILY, size, FontStyle::Bold).into_font()).color(&BLACK)
}

/// A tick label formatter for an axis spanning `span`: rounding noise
/// below `1e-9 span` prints as 0.
fn ticks(span: f64) -> impl Fn(&f64) -> String {
    move |v: &f64| {
        if v.abs() <= 1e-9 * span.abs() {
            "0".to_string()
        } else {
            tick(v)
        }
    }
}

/// A tick label with few digits: plain for moderate magnitudes, otherwise
/// scientific.
fn tick(v: &f64) -> String {
    let v = *v;
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.1e}");
    }
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

/// A number with 4 significant digits.
fn sig(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        format!("{v:.3e}")
    } else {
        let d = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{v:.d$}")
    }
}

/// `[lo, hi]` padded by `frac` of the span, never empty.
fn padded(lo: f64, hi: f64, frac: f64) -> (f64, f64) {
    let (lo, hi) = if lo.is_finite() && hi.is_finite() {
        (lo, hi)
    } else {
        (-1.0, 1.0)
    };
    let span = hi - lo;
    if span <= 1e-300 * (lo.abs() + hi.abs()).max(1.0) || span == 0.0 {
        let d = if lo.abs() > 0.0 { 0.1 * lo.abs() } else { 1.0 };
        return (lo - d, hi + d);
    }
    (lo - frac * span, hi + frac * span)
}

/// The corner of the axes `x`, `y` with the fewest data points, for the
/// legend: upper right, upper left, lower right, lower left, in that order
/// of preference.
fn emptiest_corner(
    pts: &[(f64, f64)],
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> SeriesLabelPosition {
    let (wx, wy) = (0.42 * (x1 - x0), 0.38 * (y1 - y0));
    let count = |right: bool, upper: bool| {
        pts.iter()
            .filter(|(x, y)| {
                let inx = if right { *x >= x1 - wx } else { *x <= x0 + wx };
                let iny = if upper { *y >= y1 - wy } else { *y <= y0 + wy };
                inx && iny
            })
            .count()
    };
    let mut best = (usize::MAX, SeriesLabelPosition::UpperRight);
    for (right, upper, pos) in [
        (true, true, SeriesLabelPosition::UpperRight),
        (false, true, SeriesLabelPosition::UpperLeft),
        (true, false, SeriesLabelPosition::LowerRight),
        (false, false, SeriesLabelPosition::LowerLeft),
    ] {
        let c = count(right, upper);
        if c < best.0 {
            best = (c, pos);
        }
    }
    best.1
}

fn bad_data(field: &str, reason: &str) -> Error {
    Error::InvalidParameter {
        field: field.into(),
        reason: reason.into(),
    }
}

/// Places text labels in pixel space so that they do not overlap each
/// other or reserved boxes (markers), staying inside `bounds`.
struct Placer {
    taken: Vec<(i32, i32, i32, i32)>,
    bounds: (i32, i32, i32, i32),
}

impl Placer {
    fn new(bounds: (i32, i32, i32, i32)) -> Self {
        Self {
            taken: Vec::new(),
            bounds,
        }
    }

    fn reserve(&mut self, r: (i32, i32, i32, i32)) {
        self.taken.push(r);
    }

    fn overlap(a: &(i32, i32, i32, i32), b: &(i32, i32, i32, i32)) -> i64 {
        let w = (a.2.min(b.2) - a.0.max(b.0)).max(0) as i64;
        let h = (a.3.min(b.3) - a.1.max(b.1)).max(0) as i64;
        w * h
    }

    /// Top-left corner for a `w x h` label near `anchor`, trying right,
    /// left, above and below, then further away; `prefer` is an outward
    /// direction (pixels) tried first.
    fn place(&mut self, anchor: (i32, i32), (w, h): (i32, i32), prefer: (f64, f64)) -> (i32, i32) {
        let (ax, ay) = anchor;
        let gap = 7;
        let mut cands: Vec<(i32, i32)> = Vec::new();
        let n = prefer.0.hypot(prefer.1);
        if n > 0.0 {
            let (ux, uy) = (prefer.0 / n, prefer.1 / n);
            let cx = ax as f64 + ux * (gap as f64 + w as f64 / 2.0 + 2.0);
            let cy = ay as f64 + uy * (gap as f64 + h as f64 / 2.0 + 2.0);
            cands.push(((cx - w as f64 / 2.0) as i32, (cy - h as f64 / 2.0) as i32));
        }
        for k in 0..12 {
            let dy = (h + 2) * k;
            for (x, y) in [
                (ax + gap, ay - h - 2 - dy),
                (ax + gap, ay + 2 + dy),
                (ax - gap - w, ay - h - 2 - dy),
                (ax - gap - w, ay + 2 + dy),
                (ax - w / 2, ay - gap - h - dy),
                (ax - w / 2, ay + gap + dy),
            ] {
                cands.push((x, y));
            }
        }
        let (bx0, by0, bx1, by1) = self.bounds;
        let mut best = cands[0];
        let mut best_cost = i64::MAX;
        for (i, &(x, y)) in cands.iter().enumerate() {
            let r = (x, y, x + w, y + h);
            let outside = r.0 < bx0 || r.1 < by0 || r.2 > bx1 || r.3 > by1;
            let ov: i64 = self.taken.iter().map(|t| Self::overlap(&r, t)).sum();
            let cost = ov * 1000 + if outside { 10_000_000 } else { 0 } + i as i64;
            if cost < best_cost {
                best_cost = cost;
                best = (x, y);
                if ov == 0 && !outside {
                    break;
                }
            }
        }
        self.taken.push((best.0, best.1, best.0 + w, best.1 + h));
        best
    }
}

/// Pixels between the lines of a multi-line label.
const LINE_GAP: i32 = 2;

/// Draw `text` (one line, or several separated by `\n`) with a white halo
/// box at top-left `(x, y)` (pixels); `(w, h)` is its [`text_size`].
fn label_box<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    text: &str,
    (x, y): (i32, i32),
    (w, h): (i32, i32),
    style: &TextStyle,
) -> DrawResult {
    root.draw(&Rectangle::new(
        [(x - 1, y - 1), (x + w + 1, y + h + 1)],
        WHITE.mix(0.8).filled(),
    ))
    .ctx()?;
    let mut ly = y;
    for line in text.split('\n') {
        root.draw(&Text::new(line.to_string(), (x, ly), style.clone()))
            .ctx()?;
        let (_, lh) = root.estimate_text_size(line, style).ctx()?;
        ly += lh as i32 + LINE_GAP;
    }
    Ok(())
}

/// Width and height (pixels) of a label, its lines stacked.
fn text_size<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    text: &str,
    style: &TextStyle,
) -> std::result::Result<(i32, i32), String> {
    let (mut w, mut h) = (0i32, -LINE_GAP);
    for line in text.split('\n') {
        let (lw, lh) = root.estimate_text_size(line, style).ctx()?;
        w = w.max(lw as i32);
        h += lh as i32 + LINE_GAP;
    }
    Ok((w, h.max(0)))
}

/// A title line and an optional subtitle, centred in the top band.
fn header<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    subtitle: Option<&str>,
) -> DrawResult {
    let center = Pos::new(HPos::Center, VPos::Top);
    root.draw(&Text::new(
        title.to_string(),
        (WIDTH as i32 / 2, 8),
        bold(20.0).pos(center),
    ))
    .ctx()?;
    if let Some(s) = subtitle {
        root.draw(&Text::new(
            s.to_string(),
            (WIDTH as i32 / 2, 33),
            font(14.0).pos(center),
        ))
        .ctx()?;
    }
    Ok(())
}

/// A legend in a header row at height `y` (pixels), centred, wrapped onto
/// more rows when wide: one entry per `(label, colour, dashed)`. Returns
/// the height used (pixels).
fn header_legend<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    y: i32,
    entries: &[(String, RGBColor, bool)],
) -> std::result::Result<i32, String> {
    let style = font(14.0);
    let mut rows: Vec<Vec<(usize, i32)>> = vec![Vec::new()];
    let mut width = 0;
    for (k, (label, _, _)) in entries.iter().enumerate() {
        let w = 36 + text_size(root, label, &style)?.0;
        if width > 0 && width + w > WIDTH as i32 - 40 {
            rows.push(Vec::new());
            width = 0;
        }
        if let Some(r) = rows.last_mut() {
            r.push((k, w));
        }
        width += w + 28;
    }
    for (j, row) in rows.iter().enumerate() {
        let total: i32 = row.iter().map(|(_, w)| w + 28).sum::<i32>() - 28;
        let mut x = (WIDTH as i32 - total) / 2;
        let ly = y + 20 * j as i32;
        for &(k, w) in row {
            let (label, col, dashed) = &entries[k];
            if *dashed {
                for d in 0..3 {
                    root.draw(&PathElement::new(
                        vec![(x + 11 * d, ly), (x + 11 * d + 7, ly)],
                        col.stroke_width(2),
                    ))
                    .ctx()?;
                }
            } else {
                root.draw(&PathElement::new(
                    vec![(x, ly), (x + 30, ly)],
                    col.stroke_width(2),
                ))
                .ctx()?;
            }
            root.draw(&Text::new(
                label.clone(),
                (x + 36, ly),
                style.clone().pos(Pos::new(HPos::Left, VPos::Center)),
            ))
            .ctx()?;
            x += w + 28;
        }
    }
    Ok(20 * rows.len() as i32)
}

// ---------------------------------------------------------------------------
// pole map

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

// ---------------------------------------------------------------------------
// time responses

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

// ---------------------------------------------------------------------------
// mode shapes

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

fn greek(name: &str) -> &str {
    match name {
        "alpha" => "α",
        "beta" => "β",
        "theta" => "θ",
        "phi" => "φ",
        "psi" => "ψ",
        n => n,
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

// ---------------------------------------------------------------------------
// sweeps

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
