//! The shared drawing helpers of the plots: the plot size, the embedded
//! font, the output format and backend with the atomic writing of the
//! file, colours, text styles, tick labels, axis ranges, label placement,
//! headers and legends.

use crate::error::{Error, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// Width of every plot (pixels).
pub const WIDTH: u32 = 800;
/// Height of every plot (pixels).
pub const HEIGHT: u32 = 600;

/// The font embedded for text layout and PNG rendering (DejaVu Sans).
static FONT_DATA: &[u8] = include_bytes!("../../../assets/DejaVuSans.ttf");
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

pub(super) type DrawResult = std::result::Result<(), String>;

pub(super) trait Ctx<T> {
    fn ctx(self) -> std::result::Result<T, String>;
}

impl<T, E: std::fmt::Display> Ctx<T> for std::result::Result<T, E> {
    fn ctx(self) -> std::result::Result<T, String> {
        self.map_err(|e| e.to_string())
    }
}

/// A figure drawn on any plotters backend.
pub(super) trait Figure {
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

pub(super) fn render<F: Figure>(path: &Path, fig: &F) -> Result<PathBuf> {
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
    crate::io::write_atomically(&target, &bytes, "plot")?;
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

// ---------------------------------------------------------------------------
// shared helpers

/// Colours (the "tab10" palette).
pub(super) const COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
    RGBColor(23, 190, 207),
    RGBColor(127, 127, 127),
];
pub(super) const GRID_LIGHT: RGBColor = RGBColor(238, 238, 238);
pub(super) const GRID_BOLD: RGBColor = RGBColor(215, 215, 215);
pub(super) const AXIS: RGBColor = RGBColor(120, 120, 120);

pub(super) fn color(i: usize) -> RGBColor {
    COLORS[i % COLORS.len()]
}

pub(super) fn font(size: f64) -> TextStyle<'static> {
    TextStyle::from((FAMILY, size).into_font()).color(&BLACK)
}

pub(super) fn bold(size: f64) -> TextStyle<'static> {
    TextStyle::from((FAMILY, size, FontStyle::Bold).into_font()).color(&BLACK)
}

/// A tick label formatter for an axis spanning `span`: rounding noise
/// below `1e-9 span` prints as 0.
pub(super) fn ticks(span: f64) -> impl Fn(&f64) -> String {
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
pub(super) fn tick(v: &f64) -> String {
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
pub(super) fn sig(v: f64) -> String {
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
pub(super) fn padded(lo: f64, hi: f64, frac: f64) -> (f64, f64) {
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
pub(super) fn emptiest_corner(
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

pub(super) fn bad_data(field: &str, reason: &str) -> Error {
    Error::InvalidParameter {
        field: field.into(),
        reason: reason.into(),
    }
}

/// Places text labels in pixel space so that they do not overlap each
/// other or reserved boxes (markers), staying inside `bounds`.
pub(super) struct Placer {
    taken: Vec<(i32, i32, i32, i32)>,
    bounds: (i32, i32, i32, i32),
}

impl Placer {
    pub(super) fn new(bounds: (i32, i32, i32, i32)) -> Self {
        Self {
            taken: Vec::new(),
            bounds,
        }
    }

    pub(super) fn reserve(&mut self, r: (i32, i32, i32, i32)) {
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
    pub(super) fn place(
        &mut self,
        anchor: (i32, i32),
        (w, h): (i32, i32),
        prefer: (f64, f64),
    ) -> (i32, i32) {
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
pub(super) fn label_box<DB: DrawingBackend>(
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
pub(super) fn text_size<DB: DrawingBackend>(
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
pub(super) fn header<DB: DrawingBackend>(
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
pub(super) fn header_legend<DB: DrawingBackend>(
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

pub(super) fn greek(name: &str) -> &str {
    match name {
        "alpha" => "α",
        "beta" => "β",
        "theta" => "θ",
        "phi" => "φ",
        "psi" => "ψ",
        n => n,
    }
}
