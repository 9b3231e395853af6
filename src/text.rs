//! Text helpers shared by every layer: the "did you mean" suggestion of the
//! error messages, the lossless number format of the exports and JSON
//! ([`format_number`]), the compact lossless one of error messages
//! ([`compact`]) and the rounded one of the text views for people
//! ([`human`], [`human_angle`], [`human_digits`]). They depend on nothing
//! else in the crate.
//!
//! The rule of the text views: 6 significant digits ([`HUMAN_DIGITS`]),
//! trailing zeros removed; fixed-point for magnitudes (after rounding)
//! from `1e-4` to below `1e6` (`0.0153283`, `59.993`, `-123457`), compact
//! scientific otherwise (`1.23457e-7`, `2.5e6`: no `+`, no leading zeros
//! in the exponent); zero as `0`; `NaN`, `inf`, `-inf` as is.

/// The closest key among `candidates` when `key` is a near miss: the same
/// up to case, or at most one edit (keys of up to 4 characters) or two
/// edits (longer keys) away.
pub fn suggest<'a>(key: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let lk = key.to_lowercase();
    let mut best: Option<(usize, usize, &'a str)> = None;
    for c in candidates {
        let d = strsim::levenshtein(&lk, &c.to_lowercase());
        let exact = strsim::levenshtein(key, c);
        let better = match best {
            None => true,
            Some((bd, be, _)) => (d, exact) < (bd, be),
        };
        if better {
            best = Some((d, exact, c));
        }
    }
    let limit = if key.chars().count() <= 4 { 1 } else { 2 };
    best.filter(|(d, _, _)| *d <= limit).map(|(_, _, c)| c)
}

/// A number as text: with `digits = None` the shortest decimal that parses
/// back to the same bits (Rust's round-trip formatting; exponent form below
/// `1e-4` and from `1e16` on), with a `.0` added to integers so that it
/// reads as floating point; with `Some(n)` (`n >= 1`) `n` significant
/// digits, `%g` style, trailing zeros removed. `NaN`, `inf`, `-inf` as is.
pub fn format_number(x: f64, digits: Option<usize>) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    match digits {
        None => {
            let s = shortest(x, 1e16);
            if s.contains(['.', 'e']) {
                s
            } else {
                s + ".0"
            }
        }
        Some(n) => {
            let p = n.max(1) as i32;
            significant(x, n, |exp| exp < -4 || exp >= p)
        }
    }
}

/// Significant digits of the numbers of the text views ([`human`]).
pub const HUMAN_DIGITS: usize = 6;

/// A number for people: [`HUMAN_DIGITS`] (6) significant digits by the
/// rule of the module docs: fixed-point for magnitudes from `1e-4` to below
/// `1e6` after rounding, else compact scientific; zero as `0`. E.g.
/// `human(0.015328275558) == "0.0153283"`, `human(59.99295) == "59.993"`,
/// `human(-1.234567e-7) == "-1.23457e-7"`. Not lossless: for JSON, CSV and
/// the exports use [`format_number`].
pub fn human(x: f64) -> String {
    human_digits(x, HUMAN_DIGITS)
}

/// A number by the rule of [`human`] with `digits` significant digits
/// instead of 6 (at least 1; the tables of the text views use 4 to fit
/// their cells): fixed-point for magnitudes from `1e-4` to below `1e6`
/// after rounding to `digits` digits, else compact scientific; trailing
/// zeros removed; zero as `0`; `NaN`, `inf`, `-inf` as is. A fixed-point
/// integer part is never cut: `human_digits(123456.0, 4) == "123456"`.
pub fn human_digits(x: f64, digits: usize) -> String {
    significant(x, digits, |exp| !(-4..6).contains(&exp))
}

/// An angle for people: degrees first, radians beside, both by [`human`]:
/// `human_angle(0.015328275558) == "0.878245 deg (0.0153283 rad)"`.
/// `rad` in radians.
pub fn human_angle(rad: f64) -> String {
    format!("{} deg ({} rad)", human(rad.to_degrees()), human(rad))
}

/// A number as written in an error message: lossless (the shortest decimal
/// that parses back to the same bits, so the value the user gave reads as
/// given) and compact: fixed-point for magnitudes from `1e-4` to below
/// `1e6`, else scientific without `+` or padding (`1e308`, `-1e9`,
/// `1.5e-7`, not 300 digits); `NaN`, `inf`, `-inf` as is.
pub fn compact(x: f64) -> String {
    shortest(x, 1e6)
}

/// The shortest decimal that parses back to the same bits: fixed-point for
/// magnitudes from `1e-4` to below `upper` (and zero), else scientific;
/// `NaN`, `inf`, `-inf` as is.
fn shortest(x: f64, upper: f64) -> String {
    let a = x.abs();
    if !x.is_finite() || a == 0.0 || (1e-4..upper).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// `x` rounded to `digits` (at least 1) significant digits, trailing zeros
/// removed: scientific where `scientific(exponent)` holds for the decimal
/// exponent after rounding, else fixed-point; zero as `0`; `NaN`, `inf`,
/// `-inf` as is.
fn significant(x: f64, digits: usize, scientific: impl Fn(i32) -> bool) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".into();
    }
    let p = digits.max(1);
    let e = format!("{:.*e}", p - 1, x);
    let (mant, exp) = e.split_once('e').unwrap_or((e.as_str(), "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    let trim = |s: &str| {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s.to_string()
        }
    };
    if scientific(exp) {
        format!("{}e{exp}", trim(mant))
    } else {
        let dec = (p as i32 - 1 - exp).max(0) as usize;
        trim(&format!("{x:.dec$}"))
    }
}
