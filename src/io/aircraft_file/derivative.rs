//! The derivative file's value tree and its walk: the format-independent
//! [`Node`] tree (and the TOML reader into it), the keys allowed in each
//! table, and the [`Walker`] that checks every key and builds the aircraft.

use super::{
    implausible, line_col, suggest, toml_key_line, Plausible, DEFAULT_G, GEOMETRY_KEYS, MASS_KEYS,
    REFERENCE_KEYS, TOP_KEYS,
};
use crate::aero::stability_derivatives::{
    DerivativeAircraft, DerivativeTable, Geometry, Reference, N_ARGUMENTS, N_COEFFICIENTS,
};
use crate::error::{Error, Result};
use crate::model::rigid_body::MassProperties;

/// A parsed value, independent of the format.
pub(super) enum Node {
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

pub(super) fn parse_toml(text: &str, path: &str) -> Result<Node> {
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

pub(super) struct Walker<'p> {
    pub(super) path: &'p str,
    pub(super) keys: KeyIndex<'p>,
}

/// Where the keys of a parsed file are, for the line numbers of messages.
pub(super) enum KeyIndex<'t> {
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

    pub(super) fn aircraft(&self, root: &Node) -> Result<DerivativeAircraft> {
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
