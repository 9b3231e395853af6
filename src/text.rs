//! Text helpers shared by every layer: the "did you mean" suggestion of the
//! error messages and the lossless number format of the exports and
//! reports. They depend on nothing else in the crate.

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
            let a = x.abs();
            let s = if a == 0.0 || (1e-4..1e16).contains(&a) {
                format!("{x}")
            } else {
                format!("{x:e}")
            };
            if s.contains(['.', 'e']) {
                s
            } else {
                s + ".0"
            }
        }
        Some(n) => {
            let p = n.max(1);
            if x == 0.0 {
                return "0".into();
            }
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
            if exp < -4 || exp >= p as i32 {
                format!("{}e{exp}", trim(mant))
            } else {
                let dec = (p as i32 - 1 - exp).max(0) as usize;
                trim(&format!("{x:.dec$}"))
            }
        }
    }
}
