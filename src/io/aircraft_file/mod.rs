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

use crate::aero::stability_derivatives::{
    DerivativeAircraft, DerivativeTable, Geometry, Reference, N_ARGUMENTS, N_COEFFICIENTS,
};
use crate::error::{Error, Result};
use crate::model::rigid_body::MassProperties;
pub use crate::text::suggest;
use std::path::Path;

pub mod buildup;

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
    let x = if (1e-4..1e15).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    };
    Some(match kind {
        Plausible::Positive => format!(
            "out of range: {x} is outside the plausible range [{MIN_POSITIVE:e}, {MAX_MAGNITUDE:e}] (beyond it the linearization overflows)"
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

// ---------------------------------------------------------------------------
// The value tree both formats are read into.

/// A parsed value, independent of the format.
enum Node {
    Table(Vec<(String, Node)>),
    Number(f64),
    Text(String),
    /// Anything else, by the name of its type ("a boolean", "an array", ...).
    Other(&'static str),
}

impl Node {
    fn kind(&self) -> &'static str {
        match self {
            Node::Table(_) => "a table",
            Node::Number(_) => "a number",
            Node::Text(_) => "a string",
            Node::Other(k) => k,
        }
    }
}

fn from_toml(v: toml::Value) -> Node {
    match v {
        toml::Value::Float(x) => Node::Number(x),
        toml::Value::Integer(i) => Node::Number(i as f64),
        toml::Value::String(s) => Node::Text(s),
        toml::Value::Boolean(_) => Node::Other("a boolean"),
        toml::Value::Datetime(_) => Node::Other("a date-time"),
        toml::Value::Array(_) => Node::Other("an array"),
        toml::Value::Table(t) => {
            Node::Table(t.into_iter().map(|(k, v)| (k, from_toml(v))).collect())
        }
    }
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

fn parse_toml(text: &str, path: &str) -> Result<Node> {
    match text.parse::<toml::Table>() {
        Ok(t) => Ok(from_toml(toml::Value::Table(t))),
        Err(e) => {
            let at = match e.span() {
                Some(s) => {
                    let (l, c) = line_col(text, s.start);
                    format!(" at line {l}, column {c}")
                }
                None => String::new(),
            };
            Err(Error::File {
                path: path.into(),
                reason: format!("malformed TOML{at}: {}", e.message().trim()),
            })
        }
    }
}

/// Parse JSON: serde_json checks the syntax (and gives the line and column
/// of an error); the value tree is then read by [`JsonReader`], which
/// parses each number literal with Rust's correctly rounded `f64` parser
/// (serde_json without its `float_roundtrip` feature can be one ulp off for
/// 17-digit numbers, which would break exact round trips).
fn parse_json(text: &str, path: &str) -> Result<(Node, Vec<(String, usize)>)> {
    if let Err(e) = serde_json::from_str::<serde::de::IgnoredAny>(text) {
        return Err(Error::File {
            path: path.into(),
            reason: format!(
                "malformed JSON at line {}, column {}: {}",
                e.line(),
                e.column(),
                e
            ),
        });
    }
    let mut r = JsonReader {
        text,
        bytes: text.as_bytes(),
        pos: 0,
        stack: Vec::new(),
        keys: Vec::new(),
    };
    let root = r.value().map_err(|reason| Error::File {
        path: path.into(),
        reason,
    })?;
    Ok((root, r.keys))
}

/// A reader of JSON text that serde_json has already accepted as valid.
struct JsonReader<'t> {
    text: &'t str,
    bytes: &'t [u8],
    pos: usize,
    /// The keys of the objects being read, outermost first.
    stack: Vec<String>,
    /// Every key read, as a dotted path (`mass.m`), with its byte offset.
    keys: Vec<(String, usize)>,
}

impl JsonReader<'_> {
    fn skip_ws(&mut self) {
        while self
            .bytes
            .get(self.pos)
            .is_some_and(|b| b.is_ascii_whitespace())
        {
            self.pos += 1;
        }
    }

    fn peek(&mut self) -> Option<u8> {
        self.skip_ws();
        self.bytes.get(self.pos).copied()
    }

    fn here(&self) -> String {
        let (l, c) = line_col(self.text, self.pos);
        format!("line {l}, column {c}")
    }

    fn string(&mut self) -> std::result::Result<String, String> {
        let start = self.pos;
        self.pos += 1; // opening quote
        while let Some(&b) = self.bytes.get(self.pos) {
            self.pos += 1;
            match b {
                b'\\' => self.pos += 1,
                b'"' => {
                    let lit = self.text.get(start..self.pos).unwrap_or("\"\"");
                    return serde_json::from_str::<String>(lit)
                        .map_err(|e| format!("malformed JSON string at {}: {e}", self.here()));
                }
                _ => {}
            }
        }
        Err(format!("unterminated JSON string at {}", self.here()))
    }

    fn value(&mut self) -> std::result::Result<Node, String> {
        match self.peek() {
            Some(b'{') => {
                self.pos += 1;
                let mut entries: Vec<(String, Node)> = Vec::new();
                if self.peek() == Some(b'}') {
                    self.pos += 1;
                    return Ok(Node::Table(entries));
                }
                loop {
                    self.skip_ws();
                    let offset = self.pos;
                    let key = self.string()?;
                    if entries.iter().any(|(k, _)| *k == key) {
                        let (l, c) = line_col(self.text, offset);
                        return Err(format!(
                            "line {l}: duplicate key `{key}` (line {l}, column {c})"
                        ));
                    }
                    let mut dotted = self.stack.join(".");
                    if !dotted.is_empty() {
                        dotted.push('.');
                    }
                    dotted.push_str(&key);
                    self.keys.push((dotted, offset));
                    if self.peek() == Some(b':') {
                        self.pos += 1;
                    }
                    self.stack.push(key.clone());
                    let v = self.value();
                    self.stack.pop();
                    entries.push((key, v?));
                    match self.peek() {
                        Some(b',') => self.pos += 1,
                        _ => {
                            self.pos += 1; // closing brace
                            return Ok(Node::Table(entries));
                        }
                    }
                }
            }
            Some(b'[') => {
                let mut depth = 0usize;
                let mut in_string = false;
                while let Some(&b) = self.bytes.get(self.pos) {
                    self.pos += 1;
                    match (in_string, b) {
                        (true, b'\\') => self.pos += 1,
                        (true, b'"') => in_string = false,
                        (false, b'"') => in_string = true,
                        (false, b'[') | (false, b'{') => depth += 1,
                        (false, b']') | (false, b'}') => {
                            depth -= 1;
                            if depth == 0 {
                                break;
                            }
                        }
                        _ => {}
                    }
                }
                Ok(Node::Other("an array"))
            }
            Some(b'"') => Ok(Node::Text(self.string()?)),
            Some(b't') | Some(b'f') => {
                self.pos += if self.bytes[self.pos] == b't' { 4 } else { 5 };
                Ok(Node::Other("a boolean"))
            }
            Some(b'n') => {
                self.pos += 4;
                Ok(Node::Other("null"))
            }
            Some(_) => {
                let start = self.pos;
                while self
                    .bytes
                    .get(self.pos)
                    .is_some_and(|b| matches!(b, b'-' | b'+' | b'.' | b'e' | b'E' | b'0'..=b'9'))
                {
                    self.pos += 1;
                }
                let lit = self.text.get(start..self.pos).unwrap_or("");
                lit.parse::<f64>()
                    .map(Node::Number)
                    .map_err(|e| format!("malformed JSON number `{lit}` at {}: {e}", self.here()))
            }
            None => Err("unexpected end of JSON".into()),
        }
    }
}

// ---------------------------------------------------------------------------
// Walking the tree.

struct Walker<'p> {
    path: &'p str,
    keys: KeyIndex<'p>,
}

/// Where the keys of a parsed file are, for the line numbers of messages.
enum KeyIndex<'t> {
    /// TOML text: looked up (only when an error is reported) with
    /// [`toml_key_line`].
    Toml(&'t str),
    /// JSON text and the byte offset of every key, by dotted path.
    Json(&'t str, Vec<(String, usize)>),
}

impl KeyIndex<'_> {
    /// The 1-based line of `key` in `table` (`""` for the top level).
    fn line(&self, table: &str, key: &str) -> Option<usize> {
        let mut segments: Vec<&str> = Vec::new();
        if !table.is_empty() {
            segments.push(table);
        }
        segments.push(key);
        match self {
            KeyIndex::Toml(text) => toml_key_line(text, &segments),
            KeyIndex::Json(text, offsets) => {
                let dotted = segments.join(".");
                offsets
                    .iter()
                    .find(|(k, _)| *k == dotted)
                    .map(|(_, o)| line_col(text, *o).0)
            }
        }
    }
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

/// The table (without brackets) in which a validated field lives.
fn table_of(field: &str) -> &'static str {
    if MASS_KEYS.contains(&field) {
        "mass"
    } else if GEOMETRY_KEYS.contains(&field) {
        "geometry"
    } else if DerivativeTable::index_of(field).is_some() {
        "derivatives"
    } else {
        "reference"
    }
}

fn where_(table: &str) -> String {
    if table.is_empty() {
        "at the top level".into()
    } else {
        format!("in [{table}]")
    }
}

/// The keys allowed in a table.
fn allowed_in(table: &str) -> Vec<String> {
    match table {
        "" => TOP_KEYS.iter().map(|s| s.to_string()).collect(),
        "mass" => MASS_KEYS.iter().map(|s| s.to_string()).collect(),
        "geometry" => GEOMETRY_KEYS.iter().map(|s| s.to_string()).collect(),
        "reference" => REFERENCE_KEYS.iter().map(|s| s.to_string()).collect(),
        _ => DerivativeTable::all_names(),
    }
}

impl Walker<'_> {
    fn err(&self, reason: String) -> Error {
        Error::File {
            path: self.path.to_string(),
            reason,
        }
    }

    /// An error about `key` of `table`, with the key's line when known
    /// (`line N: ` before the reason).
    fn err_at(&self, table: &str, key: &str, reason: String) -> Error {
        match self.keys.line(table, key) {
            Some(l) => self.err(format!("line {l}: {reason}")),
            None => self.err(reason),
        }
    }

    /// Refuse any key of `entries` that is not allowed in `table`.
    fn check_keys(&self, table: &str, entries: &[(String, Node)]) -> Result<()> {
        let allowed = allowed_in(table);
        for (k, _) in entries {
            if allowed.iter().any(|a| a == k) {
                continue;
            }
            let mut reason = format!("unknown key `{k}` {}", where_(table));
            // a key of another table?
            let home = ["", "mass", "geometry", "reference", "derivatives"]
                .into_iter()
                .find(|t| *t != table && allowed_in(t).iter().any(|a| a == k));
            if let Some(t) = home {
                if t.is_empty() {
                    reason.push_str(&format!("; `{k}` belongs at the top level"));
                } else {
                    reason.push_str(&format!("; `{k}` belongs in [{t}]"));
                }
            } else if let Some(s) = suggest(k, allowed.iter().map(|s| s.as_str())) {
                reason.push_str(&format!("; did you mean `{s}`?"));
            } else if table == "derivatives" {
                reason.push_str(
                    "; derivative names are C{X,Y,Z,l,m,n}_{u,beta,alpha,p,q,r,udot,betadot,alphadot,dT,de,da,dr}",
                );
            } else {
                reason.push_str(&format!("; expected one of: {}", allowed.join(", ")));
            }
            if table == "derivatives" && (k.starts_with("CL_") || k.starts_with("CD_")) {
                reason.push_str(
                    " (lift and drag derivatives `CL_*`, `CD_*` are not file keys: give the body-axis \
                     coefficients, e.g. CZ_alpha = -(CL_alpha + CD0) in stability axes; `Cl_*` is the rolling moment)",
                );
            }
            return Err(self.err_at(table, k, reason));
        }
        Ok(())
    }

    fn find<'n>(entries: &'n [(String, Node)], key: &str) -> Option<&'n Node> {
        entries.iter().find(|(k, _)| k == key).map(|(_, v)| v)
    }

    /// A sub-table (required unless `optional`).
    fn table<'n>(
        &self,
        root: &'n [(String, Node)],
        name: &str,
        optional: bool,
    ) -> Result<Option<&'n [(String, Node)]>> {
        match Self::find(root, name) {
            Some(Node::Table(t)) => {
                self.check_keys(name, t)?;
                Ok(Some(t.as_slice()))
            }
            Some(other) => Err(self.err_at(
                "",
                name,
                format!(
                    "`{name}` must be a table ([{name}]), found {}",
                    other.kind()
                ),
            )),
            None if optional => Ok(None),
            None => Err(self.err(format!("missing required table [{name}]"))),
        }
    }

    /// An optional number: wrong type and non-finite values are errors.
    fn number(
        &self,
        table: &str,
        entries: &[(String, Node)],
        key: &str,
        unit: &str,
    ) -> Result<Option<f64>> {
        match Self::find(entries, key) {
            None => Ok(None),
            Some(Node::Number(x)) if x.is_finite() => Ok(Some(*x)),
            Some(Node::Number(x)) => Err(self.err_at(
                table,
                key,
                format!(
                    "`{key}` {} must be a finite number ({unit}), found {x}",
                    where_(table)
                ),
            )),
            Some(other) => Err(self.err_at(
                table,
                key,
                format!(
                    "`{key}` {} must be a number ({unit}), found {}",
                    where_(table),
                    other.kind()
                ),
            )),
        }
    }

    fn required(
        &self,
        table: &str,
        entries: &[(String, Node)],
        key: &str,
        what: &str,
    ) -> Result<f64> {
        self.number(table, entries, key, what)?.ok_or_else(|| {
            // the line of the table's header, where the key is missing
            self.err_at(
                "",
                table,
                format!("missing required key `{key}` {} ({what})", where_(table)),
            )
        })
    }

    /// An angle given as `key` (rad) or `key_deg` (deg), not both. Returns
    /// the value in rad and the key as given.
    fn angle(&self, entries: &[(String, Node)], key: &str) -> Result<Option<(f64, String)>> {
        let deg_key = format!("{key}_deg");
        let rad = self.number("reference", entries, key, "rad")?;
        let deg = self.number("reference", entries, &deg_key, "deg")?;
        match (rad, deg) {
            (Some(_), Some(_)) => Err(self.err_at(
                "reference",
                &deg_key,
                format!(
                    "both `{key}` and `{deg_key}` are given in [reference]: give the angle once, in rad (`{key}`) or in degrees (`{deg_key}`)"
                ),
            )),
            (Some(r), None) => Ok(Some((r, key.to_string()))),
            (None, Some(d)) => Ok(Some((d.to_radians(), deg_key))),
            (None, None) => Ok(None),
        }
    }

    fn required_angle(&self, entries: &[(String, Node)], key: &str) -> Result<(f64, String)> {
        self.angle(entries, key)?.ok_or_else(|| {
            self.err_at(
                "",
                "reference",
                format!(
                    "missing required key `{key}` in [reference] (rad; or `{key}_deg` in degrees)"
                ),
            )
        })
    }

    fn aircraft(&self, root: &Node) -> Result<DerivativeAircraft> {
        let root = match root {
            Node::Table(t) => t.as_slice(),
            other => {
                return Err(self.err(format!(
                    "the file must hold a table (object) at the top level, found {}",
                    other.kind()
                )))
            }
        };
        self.check_keys("", root)?;
        let name = match Self::find(root, "name") {
            Some(Node::Text(s)) => s.clone(),
            Some(other) => {
                return Err(self.err_at(
                    "",
                    "name",
                    format!(
                        "`name` at the top level must be a string, found {}",
                        other.kind()
                    ),
                ))
            }
            None => return Err(self.err("missing required key `name` at the top level".into())),
        };

        let mt = self.table(root, "mass", false)?.unwrap_or(&[]);
        let m = self.required("mass", mt, "m", "mass, kg")?;
        let jx = self.required("mass", mt, "Jx", "kg m^2")?;
        let jy = self.required("mass", mt, "Jy", "kg m^2")?;
        let jz = self.required("mass", mt, "Jz", "kg m^2")?;
        let jxz = self.required("mass", mt, "Jxz", "integral of x z dm, kg m^2")?;

        let gt = self.table(root, "geometry", false)?.unwrap_or(&[]);
        let s = self.required("geometry", gt, "S", "wing area, m^2")?;
        let b = self.required("geometry", gt, "b", "span, m")?;
        let c = self.required("geometry", gt, "c", "mean aerodynamic chord, m")?;

        let rt = self.table(root, "reference", false)?.unwrap_or(&[]);
        let speed = self.required("reference", rt, "speed", "reference speed Vref, m/s")?;
        let (alpha, alpha_key) = self.required_angle(rt, "alpha")?;
        let (theta, theta_key) = self.required_angle(rt, "theta")?;
        let rho = self.required("reference", rt, "rho", "air density, kg/m^3")?;
        let q = self.number("reference", rt, "q", "rad/s")?.unwrap_or(0.0);
        let p = self.number("reference", rt, "p", "rad/s")?.unwrap_or(0.0);
        let r = self.number("reference", rt, "r", "rad/s")?.unwrap_or(0.0);
        let g = self
            .number("reference", rt, "g", "m/s^2")?
            .unwrap_or(DEFAULT_G);
        let beta = self.angle(rt, "beta")?;
        let phi = self.angle(rt, "phi")?;
        let psi = self.angle(rt, "psi")?;

        let mut table = DerivativeTable::default();
        if let Some(dt) = self.table(root, "derivatives", true)? {
            for (k, _) in dt {
                let v = self.required("derivatives", dt, k, "nondimensional, per rad")?;
                if let Some((i, j)) = DerivativeTable::index_of(k) {
                    table.values[(i, j)] = v;
                }
            }
        }

        // keys as the user wrote them, for the messages of validate()
        let mut given: Vec<(&str, String)> =
            vec![("alpha", alpha_key.clone()), ("theta", theta_key.clone())];
        for (n, a) in [("beta", &beta), ("phi", &phi), ("psi", &psi)] {
            if let Some((_, k)) = a {
                given.push((n, k.clone()));
            }
        }

        // plausibility limits (finite values whose products overflow)
        {
            use Plausible::{Coefficient, Positive, Signed};
            let mut checks: Vec<(&str, String, f64, Plausible)> = vec![
                ("mass", "m".into(), m, Positive),
                ("mass", "Jx".into(), jx, Positive),
                ("mass", "Jy".into(), jy, Positive),
                ("mass", "Jz".into(), jz, Positive),
                ("mass", "Jxz".into(), jxz, Signed),
                ("geometry", "S".into(), s, Positive),
                ("geometry", "b".into(), b, Positive),
                ("geometry", "c".into(), c, Positive),
                ("reference", "speed".into(), speed, Positive),
                ("reference", "rho".into(), rho, Positive),
                ("reference", "g".into(), g, Signed),
                ("reference", "p".into(), p, Signed),
                ("reference", "q".into(), q, Signed),
                ("reference", "r".into(), r, Signed),
                ("reference", alpha_key.clone(), alpha, Signed),
                ("reference", theta_key.clone(), theta, Signed),
            ];
            for (x, k) in [&beta, &phi, &psi].into_iter().flatten() {
                checks.push(("reference", k.clone(), *x, Signed));
            }
            for i in 0..N_COEFFICIENTS {
                for j in 0..N_ARGUMENTS {
                    let name = DerivativeTable::name_of(i, j);
                    checks.push(("derivatives", name, table.values[(i, j)], Coefficient));
                }
            }
            for (t, k, x, kind) in checks {
                if let Some(why) = implausible(x, kind) {
                    return Err(self.err_at(t, &k, format!("`{k}` {} is {why}", where_(t))));
                }
            }
        }

        let ac = DerivativeAircraft {
            name,
            mass: MassProperties { m, jx, jy, jz, jxz },
            geometry: Geometry { s, b, c },
            reference: Reference {
                speed,
                alpha,
                beta: beta.map(|x| x.0).unwrap_or(0.0),
                phi: phi.map(|x| x.0).unwrap_or(0.0),
                theta,
                psi: psi.map(|x| x.0).unwrap_or(0.0),
                p,
                q,
                r,
                rho,
                g,
            },
            derivatives: table,
        };
        ac.validate().map_err(|e| {
            let key_as_given = |field: &str| -> String {
                given
                    .iter()
                    .find(|(n, _)| *n == field)
                    .map(|(_, k)| k.clone())
                    .unwrap_or_else(|| field.to_string())
            };
            match e {
                Error::InvalidParameter { field, reason } => {
                    let key = key_as_given(&field);
                    let table = table_of(&field);
                    self.err_at(
                        table,
                        &key,
                        format!("invalid `{key}` in [{table}]: {reason}"),
                    )
                }
                e @ Error::EulerSingularity { .. } => {
                    let k = key_as_given("theta");
                    let shown = if k == "theta" {
                        format!("`theta` = {theta} rad")
                    } else {
                        format!("`{k}` (theta = {theta} rad)")
                    };
                    self.err_at(
                        "reference",
                        &k,
                        format!("invalid {shown} in [reference]: {e}"),
                    )
                }
                other => self.err(other.to_string()),
            }
        })?;
        Ok(ac)
    }
}

// ---------------------------------------------------------------------------
// Writing.

/// A float in TOML syntax that reads back to the same `f64` (Rust's `Debug`
/// form is the shortest round-trip form and always has a `.` or an
/// exponent, so it is a TOML float, never an integer).
fn toml_float(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{x:?}")
    }
}

/// The non-zero derivatives of a table, row by row, with their names.
fn nonzero_derivatives(t: &DerivativeTable) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    for i in 0..N_COEFFICIENTS {
        for j in 0..N_ARGUMENTS {
            let v = t.values[(i, j)];
            if v != 0.0 {
                out.push((DerivativeTable::name_of(i, j), v));
            }
        }
    }
    out
}

/// The aircraft as a TOML aircraft file (every key of `[mass]`,
/// `[geometry]`, `[reference]` written, angles in rad; the non-zero
/// derivatives). [`parse`] reads it back to an equal aircraft.
pub fn to_toml_string(ac: &DerivativeAircraft) -> String {
    let r = &ac.reference;
    let m = &ac.mass;
    let g = &ac.geometry;
    let f = toml_float;
    let mut s = String::new();
    s.push_str(
        "# flightlin aircraft file: the chapter's stability-derivative model (2.65)-(2.89).\n",
    );
    s.push_str(
        "# Units: SI (kg, m, s, rad); derivatives nondimensional (per rad); missing ones are 0.\n",
    );
    s.push_str(&format!(
        "name = {}\n\n",
        toml::Value::String(ac.name.clone())
    ));
    s.push_str("[mass]  # at G, body axes of the reference; Jxz = integral of x z dm\n");
    for (k, v) in [
        ("m", m.m),
        ("Jx", m.jx),
        ("Jy", m.jy),
        ("Jz", m.jz),
        ("Jxz", m.jxz),
    ] {
        s.push_str(&format!("{k} = {}\n", f(v)));
    }
    s.push_str("\n[geometry]  # S (m^2), b, c (m)\n");
    for (k, v) in [("S", g.s), ("b", g.b), ("c", g.c)] {
        s.push_str(&format!("{k} = {}\n", f(v)));
    }
    s.push_str("\n[reference]  # speed m/s, angles rad, rates rad/s, rho kg/m^3, g m/s^2\n");
    for (k, v) in [
        ("speed", r.speed),
        ("alpha", r.alpha),
        ("beta", r.beta),
        ("phi", r.phi),
        ("theta", r.theta),
        ("psi", r.psi),
        ("p", r.p),
        ("q", r.q),
        ("r", r.r),
        ("rho", r.rho),
        ("g", r.g),
    ] {
        s.push_str(&format!("{k} = {}\n", f(v)));
    }
    s.push_str("\n[derivatives]\n");
    for (k, v) in nonzero_derivatives(&ac.derivatives) {
        s.push_str(&format!("{k} = {}\n", f(v)));
    }
    s
}

/// The aircraft as a JSON aircraft file, the same structure as
/// [`to_toml_string`]. Non-finite numbers cannot be written in JSON (they
/// become `null`, which [`parse`] refuses); a validated aircraft has none.
pub fn to_json_string(ac: &DerivativeAircraft) -> String {
    let r = &ac.reference;
    let m = &ac.mass;
    let g = &ac.geometry;
    let mut der = serde_json::Map::new();
    for (k, v) in nonzero_derivatives(&ac.derivatives) {
        der.insert(k, serde_json::json!(v));
    }
    let v = serde_json::json!({
        "name": ac.name,
        "mass": { "m": m.m, "Jx": m.jx, "Jy": m.jy, "Jz": m.jz, "Jxz": m.jxz },
        "geometry": { "S": g.s, "b": g.b, "c": g.c },
        "reference": {
            "speed": r.speed, "alpha": r.alpha, "beta": r.beta, "phi": r.phi,
            "theta": r.theta, "psi": r.psi, "p": r.p, "q": r.q, "r": r.r,
            "rho": r.rho, "g": r.g
        },
        "derivatives": der,
    });
    let mut s = serde_json::to_string_pretty(&v).unwrap_or_else(|_| v.to_string());
    s.push('\n');
    s
}

/// Write the aircraft to `path`, as JSON if the extension is `.json`, else
/// as TOML.
pub fn save(ac: &DerivativeAircraft, path: impl AsRef<Path>) -> Result<()> {
    let path = path.as_ref();
    let text = match FileFormat::from_path(path) {
        Ok(FileFormat::Json) => to_json_string(ac),
        _ => to_toml_string(ac),
    };
    // a temporary file beside the target, renamed over it: a failed or
    // interrupted write leaves the old file (or none), never half a file
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let written = std::fs::write(&tmp, text).and_then(|_| std::fs::rename(&tmp, path));
    written.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::File {
            path: path.display().to_string(),
            reason: format!("cannot write the file: {e}"),
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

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

    #[test]
    fn toml_floats_are_floats() {
        for x in [1.0, 1e20, 1e-7, -0.0, 123456789.0, 5e-324] {
            let s = toml_float(x);
            let v: toml::Table = format!("x = {s}").parse().expect("valid TOML");
            assert_eq!(v["x"].as_float(), Some(x), "{s}");
        }
    }
}
