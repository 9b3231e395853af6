//! Aircraft files: a [`DerivativeAircraft`] (the chapter's stability- and
//! control-derivative model, (2.65)-(2.89)) read from and written to TOML or
//! JSON. Both formats hold the same structure; the format is chosen by the
//! file's extension (`.toml` or `.json`).
//!
//! ```toml
//! name = "Ryan Navion"
//!
//! [mass]          # kg, kg m^2, body axes of the reference, at G
//! m = 1247.3790175
//! Jx = 1420.8972098513075
//! Jy = 4067.453844994201
//! Jz = 4786.037357609844
//! Jxz = 0.0       # integral of x z dm; enters J with a minus sign (2.24)
//!
//! [geometry]      # m^2, m, m
//! S = 17.09415936
//! b = 10.18032
//! c = 1.73736
//!
//! [reference]
//! speed = 53.6448 # Vref = |v0| (m/s)
//! alpha = 0.0     # rad (or alpha_deg): U0 = Vref cos(alpha) cos(beta), W0 = Vref sin(alpha) cos(beta)
//! theta = 0.0     # rad (or theta_deg)
//! rho = 1.225     # kg/m^3
//! # optional: q, p, r (rad/s, default 0), g (m/s^2, default 9.80665),
//! # beta, phi, psi (rad, default 0, or *_deg)
//!
//! [derivatives]   # C{X,Y,Z,l,m,n}_{u,beta,alpha,p,q,r,udot,betadot,alphadot,dT,de,da,dr}; missing = 0
//! CX_u = -0.1
//! CZ_alpha = -4.49
//! Cm_q = -9.96
//! ```
//!
//! The file is parsed into a generic value tree and walked key by key, so
//! every error names the file, the table and the key: malformed TOML or JSON
//! (with the parser's line and column), an unknown key (with a "did you
//! mean" suggestion for a near miss), a missing required key, a value of the
//! wrong type, a non-finite value, a key given both in radians and in
//! degrees, and whatever [`DerivativeAircraft::validate`] rejects
//! (non-positive mass, `S`, `b`, `c`, `rho` or `speed`, an inertia tensor
//! that is not positive definite, `theta` at the Euler-angle singularity).
//! All of them are [`Error::File`].

use crate::aero::stability_derivatives::DerivativeAircraft;
use crate::error::{Error, Result};
pub use crate::text::suggest;
use std::path::Path;

pub mod buildup;
mod derivative;
mod json;
mod write;

use derivative::{parse_toml, KeyIndex, Walker};
use json::parse_json;
pub use write::{save, to_json_string, to_toml_string};

/// The built-in default aircraft, `aircraft/navion.toml`, embedded in the
/// binary: the Ryan Navion of R. C. Nelson, *Flight Stability and Automatic
/// Control*, 2nd ed., McGraw-Hill 1998, Appendix B, at sea level in
/// stability axes.
pub const DEFAULT_AIRCRAFT_TOML: &str = include_str!("../../../aircraft/navion.toml");

/// Where [`DEFAULT_AIRCRAFT_TOML`] comes from (a path in the source tree),
/// used as its "path" in messages.
pub const DEFAULT_AIRCRAFT_SOURCE: &str = "aircraft/navion.toml";

/// The citation of the default aircraft's data.
pub const DEFAULT_AIRCRAFT_CITATION: &str =
    "R. C. Nelson, Flight Stability and Automatic Control, 2nd ed., McGraw-Hill 1998, Appendix B";

/// Default gravitational acceleration `g` (m/s^2) when `[reference] g` is
/// not given: standard gravity.
pub const DEFAULT_G: f64 = 9.80665;

/// The largest magnitude a number of an aircraft file may have (mass in
/// kg, inertia in kg m^2, lengths in m, speed in m/s, ...): beyond it the
/// products of the linearization overflow (and a non-finite matrix has no
/// eigenvalues). A plausibility limit, far above any aircraft.
pub const MAX_MAGNITUDE: f64 = 1e12;

/// The smallest value a positive quantity (mass, moments of inertia,
/// `S`, `b`, `c`, density, speed) may have; below it its reciprocal
/// overflows the linearization.
pub const MIN_POSITIVE: f64 = 1e-9;

/// The largest magnitude of a nondimensional coefficient, derivative or
/// gain (per rad): a plausibility limit, far above any aircraft's.
pub const MAX_DERIVATIVE: f64 = 1e20;

/// What kind of number a plausibility check is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Plausible {
    /// A positive physical quantity: `MIN_POSITIVE <= x <= MAX_MAGNITUDE`
    /// (non-positive values are left to the model's own validation).
    Positive,
    /// A signed physical quantity: `|x| <= MAX_MAGNITUDE`.
    Signed,
    /// A nondimensional coefficient or derivative: `|x| <= MAX_DERIVATIVE`.
    Coefficient,
}

/// `None` when the finite number `x` lies in the plausible range of its
/// kind, else the reason (`out of range: ...`) naming the range. Used by
/// the aircraft loaders.
pub fn implausible(x: f64, kind: Plausible) -> Option<String> {
    let ok = match kind {
        Plausible::Positive => x <= 0.0 || (MIN_POSITIVE..=MAX_MAGNITUDE).contains(&x),
        Plausible::Signed => x.abs() <= MAX_MAGNITUDE,
        Plausible::Coefficient => x.abs() <= MAX_DERIVATIVE,
    };
    if ok {
        return None;
    }
    let low = x < MIN_POSITIVE;
    let x = crate::text::compact(x);
    Some(match kind {
        Plausible::Positive if low => format!(
            "out of range: {x} is below the lower bound {MIN_POSITIVE:e} of the plausible range [{MIN_POSITIVE:e}, {MAX_MAGNITUDE:e}] (beyond it the linearization overflows)"
        ),
        Plausible::Positive => format!(
            "out of range: {x} is above the upper bound {MAX_MAGNITUDE:e} of the plausible range [{MIN_POSITIVE:e}, {MAX_MAGNITUDE:e}] (beyond it the linearization overflows)"
        ),
        Plausible::Signed => format!(
            "out of range: |{x}| is above the plausible limit {MAX_MAGNITUDE:e} (beyond it the linearization overflows)"
        ),
        Plausible::Coefficient => format!(
            "out of range: |{x}| is above the plausible limit {MAX_DERIVATIVE:e} of a nondimensional coefficient or derivative"
        ),
    })
}

/// The keys of `[mass]`, all required: `m` (kg), `Jx`, `Jy`, `Jz`, `Jxz`
/// (kg m^2).
pub const MASS_KEYS: [&str; 5] = ["m", "Jx", "Jy", "Jz", "Jxz"];
/// The keys of `[geometry]`, all required: `S` (m^2), `b`, `c` (m).
pub const GEOMETRY_KEYS: [&str; 3] = ["S", "b", "c"];
/// The keys of `[reference]` (see the module docs for units and defaults).
pub const REFERENCE_KEYS: [&str; 16] = [
    "speed",
    "alpha",
    "alpha_deg",
    "theta",
    "theta_deg",
    "q",
    "rho",
    "g",
    "beta",
    "beta_deg",
    "phi",
    "phi_deg",
    "psi",
    "psi_deg",
    "p",
    "r",
];
/// The top-level keys.
pub const TOP_KEYS: [&str; 5] = ["name", "mass", "geometry", "reference", "derivatives"];

/// The two file formats, same structure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileFormat {
    /// TOML (`.toml`).
    Toml,
    /// JSON (`.json`).
    Json,
}

impl FileFormat {
    /// The format of a path, by its extension (case-insensitive): `.toml` or
    /// `.json`; anything else is an [`Error::File`].
    pub fn from_path(path: &Path) -> Result<Self> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase());
        match ext.as_deref() {
            Some("toml") => Ok(Self::Toml),
            Some("json") => Ok(Self::Json),
            _ => Err(Error::File {
                path: path.display().to_string(),
                reason: "unknown file type: an aircraft file must end in .toml or .json".into(),
            }),
        }
    }
}

/// Load an aircraft file (TOML or JSON by extension) and validate it.
///
/// Every error is an [`Error::File`] whose message names the path and,
/// where there is one, the table and key.
pub fn load(path: impl AsRef<Path>) -> Result<DerivativeAircraft> {
    let path = path.as_ref();
    let label = path.display().to_string();
    let format = FileFormat::from_path(path)?;
    let text = std::fs::read_to_string(path).map_err(|e| Error::File {
        path: label.clone(),
        reason: format!("cannot read the file: {e}"),
    })?;
    parse(&text, format, &label)
}

/// The built-in default aircraft ([`DEFAULT_AIRCRAFT_TOML`]).
pub fn default_aircraft() -> Result<DerivativeAircraft> {
    parse(
        DEFAULT_AIRCRAFT_TOML,
        FileFormat::Toml,
        DEFAULT_AIRCRAFT_SOURCE,
    )
}

/// Parse and validate the text of an aircraft file; `path` is used in the
/// messages only.
pub fn parse(text: &str, format: FileFormat, path: &str) -> Result<DerivativeAircraft> {
    let (root, keys) = match format {
        FileFormat::Toml => (parse_toml(text, path)?, KeyIndex::Toml(text)),
        FileFormat::Json => {
            let (root, offsets) = parse_json(text, path)?;
            (root, KeyIndex::Json(text, offsets))
        }
    };
    let r = Walker { path, keys };
    r.aircraft(&root)
}

/// 1-based line and column of a byte offset.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = text.get(..offset).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let col = before
        .rsplit('\n')
        .next()
        .map(|l| l.chars().count() + 1)
        .unwrap_or(1);
    (line, col)
}

/// The 1-based line where the TOML key at `path` is written: `path` is the
/// chain of keys from the top level (`["aero", "CL", "alpha"]`), a
/// segment that is a whole number indexes an array (`["aero", "Cm",
/// "tables", "0", "values", "2"]`, an element's own line). `None` when the
/// text is not valid TOML or has no such key. Used for the line numbers of
/// the loaders' messages (only when an error is reported).
pub fn toml_key_line(text: &str, path: &[&str]) -> Option<usize> {
    use toml::de::{DeTable, DeValue};
    let root = DeTable::parse(text).ok()?;
    let mut offset: Option<usize> = None;
    let mut table: Option<&DeTable<'_>> = Some(root.get_ref());
    let mut array: Option<&toml::de::DeArray<'_>> = None;
    for seg in path {
        let value = if let Some(t) = table.take() {
            let (k, v) = t.iter().find(|(k, _)| k.get_ref().as_ref() == *seg)?;
            offset = Some(k.span().start);
            v
        } else if let Some(a) = array.take() {
            let v = a.get(seg.parse::<usize>().ok()?)?;
            offset = Some(v.span().start);
            v
        } else {
            return None;
        };
        match value.get_ref() {
            DeValue::Table(t) => table = Some(t),
            DeValue::Array(a) => array = Some(a),
            _ => {}
        }
    }
    offset.map(|o| line_col(text, o).0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::stability_derivatives::DerivativeTable;

    #[test]
    fn line_col_counts_from_one() {
        assert_eq!(line_col("ab\ncd", 0), (1, 1));
        assert_eq!(line_col("ab\ncd", 4), (2, 2));
    }

    #[test]
    fn suggestions() {
        let names = DerivativeTable::all_names();
        let it = || names.iter().map(|s| s.as_str());
        assert_eq!(suggest("CX_alpa", it()), Some("CX_alpha"));
        assert_eq!(suggest("cm_q", it()), Some("Cm_q"));
        assert_eq!(suggest("zzzzzz", it()), None);
        assert_eq!(suggest("spede", REFERENCE_KEYS), Some("speed"));
    }
}
