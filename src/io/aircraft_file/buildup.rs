//! Build-up aircraft files: a [`NonlinearAircraft`] with a [`BuildUp`]
//! model read from TOML (the format is in the docs of
//! [`crate::aero::buildup`]).

use crate::aero::buildup::*;
use crate::aero::stability_derivatives::Geometry;
use crate::error::{Error, Result};
use crate::io::aircraft_file::{implausible, Plausible};
use crate::model::aerodynamics::N_CONTROLS;
use crate::model::gravity::STANDARD_GRAVITY;
use crate::model::rigid_body::MassProperties;
use nalgebra::Vector3;
use std::path::Path;

impl NonlinearAircraft<BuildUp> {
    /// Load a build-up aircraft file (format in the module docs).
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self> {
        load(path)
    }
}

/// Load a build-up aircraft file (format in the module docs). Errors are
/// [`Error::File`] naming the path and the offending key.
pub fn load(path: impl AsRef<Path>) -> Result<NonlinearAircraft<BuildUp>> {
    let path = path.as_ref();
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| Error::File {
        path: shown.clone(),
        reason: format!("cannot read: {e}"),
    })?;
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "aircraft".into());
    parse(&text, &shown, &stem)
}

/// Parse the text of a build-up aircraft file; `path` names it in errors,
/// `default_name` is the name when the file has none. Every error is an
/// [`Error::File`] whose reason names the dotted key (`aero.CL.alpha`) and,
/// where the key is in the file, its line (`line 31: ...`).
pub fn parse(text: &str, path: &str, default_name: &str) -> Result<NonlinearAircraft<BuildUp>> {
    let table: toml::Table = toml::from_str(text).map_err(|e| {
        let at = e
            .span()
            .map(|s| {
                let (l, c) = line_col(text, s.start);
                format!(" at line {l}, column {c}")
            })
            .unwrap_or_default();
        Error::File {
            path: path.into(),
            reason: format!("malformed TOML{at}: {}", e.message().trim()),
        }
    })?;
    file::parse_root(
        Section::new(path, text, Vec::new(), String::new(), table),
        default_name,
    )
    .map_err(|e| match e {
        Error::InvalidParameter { field, reason } => {
            let segments = field_segments(&field);
            let shown = segments_display(&segments);
            let refs: Vec<&str> = segments.iter().map(|s| s.as_str()).collect();
            let line = crate::io::aircraft_file::toml_key_line(text, &refs)
                .map(|l| format!("line {l}: "))
                .unwrap_or_default();
            Error::File {
                path: path.into(),
                reason: format!("{line}`{shown}`: {reason}"),
            }
        }
        e => e,
    })
}

/// 1-based line and column of a byte offset of `text`.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = text.get(..offset.min(text.len())).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// A key as path segments: `tables[2]` is `tables`, `2`.
fn split_key(k: &str) -> Vec<String> {
    if let Some((name, rest)) = k.split_once('[') {
        if let Some(i) = rest.strip_suffix(']') {
            if !name.is_empty() && !i.is_empty() && i.bytes().all(|b| b.is_ascii_digit()) {
                return vec![name.to_string(), i.to_string()];
            }
        }
    }
    vec![k.to_string()]
}

/// The dotted form of path segments (`aero.Cm.tables[0].values`).
fn segments_display(segments: &[String]) -> String {
    let mut out = String::new();
    for s in segments {
        if !out.is_empty() && s.bytes().all(|b| b.is_ascii_digit()) {
            out.push_str(&format!("[{s}]"));
        } else {
            if !out.is_empty() {
                out.push('.');
            }
            out.push_str(s);
        }
    }
    out
}

/// The file path of a field named by a validation ([`Error::InvalidParameter`]):
/// `Tmax` is `thrust.Tmax`, `CD0` is `aero.CD.CD0`, `CL` is `aero.CL`,
/// `dT` is `limits.dT`, a dotted name is split at its dots and indices.
fn field_segments(field: &str) -> Vec<String> {
    let top: &[&str] = match field {
        "Tmax" | "density_exponent" | "direction" | "position" => &["thrust"],
        "CD0" | "k" => &["aero", "CD"],
        "CL" | "CD" | "CY" | "Cl" | "Cm" | "Cn" => &["aero"],
        "dT" | "de" | "da" | "dr" => &["limits"],
        "S" | "b" | "c" => &["geometry"],
        "m" | "Jx" | "Jy" | "Jz" | "Jxz" => &["mass"],
        _ => &[],
    };
    let mut out: Vec<String> = top.iter().map(|s| s.to_string()).collect();
    for part in field.split('.') {
        out.extend(split_key(part));
    }
    out
}

/// A TOML table being read: keys are taken out as they are used, and any
/// key left at the end is an unknown key.
struct Section<'t> {
    path: String,
    /// The whole file, for the line numbers of messages.
    text: &'t str,
    /// The table's path from the top level, as segments.
    segments: Vec<String>,
    prefix: String,
    table: toml::Table,
}

impl<'t> Section<'t> {
    fn new(
        path: &str,
        text: &'t str,
        segments: Vec<String>,
        prefix: String,
        table: toml::Table,
    ) -> Self {
        Self {
            path: path.into(),
            text,
            segments,
            prefix,
            table,
        }
    }

    fn key(&self, k: &str) -> String {
        if self.prefix.is_empty() {
            k.into()
        } else {
            format!("{}.{k}", self.prefix)
        }
    }

    /// The segments of key `k` of this table.
    fn child(&self, k: &str) -> Vec<String> {
        let mut s = self.segments.clone();
        s.extend(split_key(k));
        s
    }

    /// The line of key `k` of this table, or of the table itself when `k`
    /// is not written (a missing key).
    fn line(&self, k: &str) -> Option<usize> {
        let of = |segs: &[String]| {
            let refs: Vec<&str> = segs.iter().map(|s| s.as_str()).collect();
            crate::io::aircraft_file::toml_key_line(self.text, &refs)
        };
        of(&self.child(k)).or_else(|| {
            if self.segments.is_empty() {
                None
            } else {
                of(&self.segments)
            }
        })
    }

    fn err(&self, k: &str, msg: impl std::fmt::Display) -> Error {
        let line = self
            .line(k)
            .map(|l| format!("line {l}: "))
            .unwrap_or_default();
        Error::File {
            path: self.path.clone(),
            reason: format!("{line}`{}`: {msg}", self.key(k)),
        }
    }

    fn take(&mut self, k: &str) -> Option<toml::Value> {
        self.table.remove(k)
    }

    fn number(&self, k: &str, v: &toml::Value) -> Result<f64> {
        let x = match v {
            toml::Value::Float(x) => *x,
            toml::Value::Integer(i) => *i as f64,
            _ => return Err(self.err(k, format!("expected a number, got {}", v.type_str()))),
        };
        if !x.is_finite() {
            return Err(self.err(
                k,
                format!("must be finite, got {}", crate::text::compact(x)),
            ));
        }
        if let Some(why) = implausible(x, Plausible::Signed) {
            return Err(self.err(k, why));
        }
        Ok(x)
    }

    /// [`Section::req_f64`] of a positive quantity, with its plausible range.
    fn req_positive(&mut self, k: &str) -> Result<f64> {
        let x = self.req_f64(k)?;
        match implausible(x, Plausible::Positive) {
            Some(why) => Err(self.err(k, why)),
            None => Ok(x),
        }
    }

    /// [`Section::opt_f64`] of a nondimensional coefficient.
    fn opt_coefficient(&mut self, k: &str) -> Result<Option<f64>> {
        let x = self.opt_f64(k)?;
        match x.and_then(|x| implausible(x, Plausible::Coefficient)) {
            Some(why) => Err(self.err(k, why)),
            None => Ok(x),
        }
    }

    fn opt_f64(&mut self, k: &str) -> Result<Option<f64>> {
        match self.take(k) {
            None => Ok(None),
            Some(v) => self.number(k, &v).map(Some),
        }
    }

    fn req_f64(&mut self, k: &str) -> Result<f64> {
        self.opt_f64(k)?
            .ok_or_else(|| self.missing(k, "missing (required)"))
    }

    /// The error of a missing key `k`: when a key of this table is a near
    /// miss of it, that key (and its line) is named as a likely misspelling.
    fn missing(&self, k: &str, msg: &str) -> Error {
        let near = self
            .table
            .keys()
            .find(|g| crate::text::suggest(g, [k]).is_some());
        match near {
            Some(g) => {
                let line = self
                    .line(g)
                    .map(|l| format!("line {l}: "))
                    .unwrap_or_default();
                Error::File {
                    path: self.path.clone(),
                    reason: format!(
                        "{line}`{}`: {msg}; `{}` is given: did you mean `{k}`?",
                        self.key(k),
                        self.key(g)
                    ),
                }
            }
            None => self.err(k, msg),
        }
    }

    fn array_f64(&self, k: &str, v: &toml::Value) -> Result<Vec<f64>> {
        match v {
            toml::Value::Array(a) => a.iter().map(|x| self.number(k, x)).collect(),
            _ => Err(self.err(
                k,
                format!("expected an array of numbers, got {}", v.type_str()),
            )),
        }
    }

    fn opt_string(&mut self, k: &str) -> Result<Option<String>> {
        match self.take(k) {
            None => Ok(None),
            Some(toml::Value::String(s)) => Ok(Some(s)),
            Some(v) => Err(self.err(k, format!("expected a string, got {}", v.type_str()))),
        }
    }

    fn opt_section(&mut self, k: &str) -> Result<Option<Section<'t>>> {
        match self.take(k) {
            None => Ok(None),
            Some(toml::Value::Table(t)) => Ok(Some(Section::new(
                &self.path,
                self.text,
                self.child(k),
                self.key(k),
                t,
            ))),
            Some(v) => Err(self.err(k, format!("expected a table, got {}", v.type_str()))),
        }
    }

    fn req_section(&mut self, k: &str) -> Result<Section<'t>> {
        self.opt_section(k)?
            .ok_or_else(|| self.missing(k, "missing section (required)"))
    }

    fn finish(self) -> Result<()> {
        let mut keys: Vec<&String> = self.table.keys().collect();
        keys.sort();
        match keys.first() {
            None => Ok(()),
            Some(k) => Err(self.err(k, self.unknown(k))),
        }
    }

    /// "unknown key", with a suggestion for a near miss among the keys this
    /// table takes.
    fn unknown(&self, k: &str) -> String {
        let known: &[&str] = match self.prefix.as_str() {
            "" => &[
                "model", "name", "g", "mass", "geometry", "thrust", "aero", "limits",
            ],
            "mass" => &["m", "Jx", "Jy", "Jz", "Jxz"],
            "geometry" => &["S", "b", "c"],
            "thrust" => &["Tmax", "density_exponent", "direction", "position"],
            "aero" => &["rotation", "CL", "CD", "CY", "Cl", "Cm", "Cn"],
            "limits" => &["dT", "de", "da", "dr", "de_deg", "da_deg", "dr_deg"],
            p if p.contains("tables[") => &[
                "args",
                "values",
                "times",
                "out_of_range",
                "alpha",
                "beta",
                "ph",
                "qh",
                "rh",
                "adh",
                "dT",
                "de",
                "da",
                "dr",
                "alpha_deg",
                "beta_deg",
                "de_deg",
                "da_deg",
                "dr_deg",
            ],
            _ => &[],
        };
        match crate::text::suggest(k, known.iter().copied()) {
            Some(s) => format!("unknown key; did you mean `{s}`?"),
            None if known.is_empty() => "unknown key".to_string(),
            None => format!("unknown key (expected one of: {})", known.join(", ")),
        }
    }
}

/// The aircraft-file reader (format in the module docs).
mod file {
    use super::*;

    pub(super) fn parse_root(
        mut root: Section,
        default_name: &str,
    ) -> Result<NonlinearAircraft<BuildUp>> {
        if let Some(m) = root.opt_string("model")? {
            if m != "buildup" {
                return Err(root.err(
                    "model",
                    format!("this reader takes `model = \"buildup\"`, got \"{m}\""),
                ));
            }
        }
        let name = root.opt_string("name")?;
        let g = root.opt_f64("g")?.unwrap_or(STANDARD_GRAVITY);
        let mass = parse_mass(root.req_section("mass")?)?;
        let geometry = parse_geometry(root.req_section("geometry")?)?;
        let thrust = parse_thrust(root.req_section("thrust")?)?;
        let mut aero = root.req_section("aero")?;
        let rotation = match aero.opt_string("rotation")?.as_deref() {
            None | Some("alpha") => WindToBody::Alpha,
            Some("alpha-beta") => WindToBody::AlphaBeta,
            Some(o) => {
                return Err(aero.err(
                    "rotation",
                    format!("expected \"alpha\" or \"alpha-beta\", got \"{o}\""),
                ))
            }
        };
        let mut coefs: [Coefficient; 6] = Default::default();
        let mut drag = Drag::default();
        for (i, key) in ["CL", "CD", "CY", "Cl", "Cm", "Cn"].iter().enumerate() {
            if let Some(mut s) = aero.opt_section(key)? {
                if *key == "CD" {
                    drag.cd0 = s.opt_coefficient("CD0")?.unwrap_or(0.0);
                    drag.k = s.opt_coefficient("k")?.unwrap_or(0.0);
                }
                coefs[i] = parse_coefficient(s)?;
            }
        }
        aero.finish()?;
        let limits = parse_limits(root.req_section("limits")?)?;
        root.finish()?;
        let [lift, extra, side, roll, pitch, yaw] = coefs;
        drag.extra = extra;
        let model = BuildUp {
            geometry,
            lift,
            drag,
            side,
            roll,
            pitch,
            yaw,
            rotation,
            thrust,
        };
        model.validate()?;
        let ac = NonlinearAircraft {
            name: name.unwrap_or_else(|| default_name.to_string()),
            mass,
            geometry,
            aero: model,
            limits,
            g,
        };
        ac.validate()?;
        Ok(ac)
    }

    fn parse_mass(mut s: Section) -> Result<MassProperties> {
        let m = s.req_positive("m")?;
        let jx = s.req_positive("Jx")?;
        let jy = s.req_positive("Jy")?;
        let jz = s.req_positive("Jz")?;
        let jxz = s.opt_f64("Jxz")?.unwrap_or(0.0);
        let prefix = s.prefix.clone();
        s.finish()?;
        MassProperties::new(m, jx, jy, jz, jxz).map_err(|e| match e {
            Error::InvalidParameter { field, reason } => Error::InvalidParameter {
                field: format!("{prefix}.{field}"),
                reason,
            },
            e => e,
        })
    }

    fn parse_geometry(mut s: Section) -> Result<Geometry> {
        let g = Geometry {
            s: s.req_positive("S")?,
            b: s.req_positive("b")?,
            c: s.req_positive("c")?,
        };
        let prefix = s.prefix.clone();
        s.finish()?;
        g.validate().map_err(|e| match e {
            Error::InvalidParameter { field, reason } => Error::InvalidParameter {
                field: format!("{prefix}.{field}"),
                reason,
            },
            e => e,
        })?;
        Ok(g)
    }

    fn vec3(s: &mut Section, k: &str) -> Result<Option<Vector3<f64>>> {
        match s.take(k) {
            None => Ok(None),
            Some(v) => {
                let a = s.array_f64(k, &v)?;
                if a.len() != 3 {
                    return Err(s.err(k, format!("expected 3 numbers, got {}", a.len())));
                }
                Ok(Some(Vector3::new(a[0], a[1], a[2])))
            }
        }
    }

    fn parse_thrust(mut s: Section) -> Result<Thrust> {
        let tmax = s.req_f64("Tmax")?;
        let n = s.opt_f64("density_exponent")?.unwrap_or(1.0);
        if n.abs() > 10.0 {
            return Err(s.err(
                "density_exponent",
                format!("out of range: |{}| is above the plausible limit 10 of the exponent of (rho/1.225)^n", crate::text::compact(n)),
            ));
        }
        let dir = vec3(&mut s, "direction")?.unwrap_or_else(Vector3::x);
        let norm = dir.norm();
        if norm == 0.0 {
            return Err(s.err("direction", "must not be the zero vector"));
        }
        let pos = vec3(&mut s, "position")?.unwrap_or_else(Vector3::zeros);
        s.finish()?;
        Ok(Thrust {
            tmax,
            density_exponent: n,
            direction: dir / norm,
            position: pos,
        })
    }

    fn parse_limits(mut s: Section) -> Result<ControlLimits> {
        let mut lower = [0.0; N_CONTROLS];
        let mut upper = [0.0; N_CONTROLS];
        for (i, name) in crate::model::equations::input::NAMES.iter().enumerate() {
            let deg_key = format!("{name}_deg");
            let rad = s.take(name);
            let deg = if i == 0 { None } else { s.take(&deg_key) };
            let (k, v, scale) = match (rad, deg) {
                (Some(v), None) => (name.to_string(), v, 1.0),
                (None, Some(v)) => (deg_key, v, std::f64::consts::PI / 180.0),
                (Some(_), Some(_)) => {
                    return Err(s.err(name, format!("given twice (also as `{deg_key}`)")))
                }
                (None, None) => return Err(s.err(name, "missing control limits [lower, upper]")),
            };
            let a = s.array_f64(&k, &v)?;
            if a.len() != 2 {
                return Err(s.err(
                    &k,
                    format!("expected [lower, upper], got {} numbers", a.len()),
                ));
            }
            if a[0] > a[1] {
                return Err(s.err(
                    &k,
                    format!(
                        "expected [lower, upper] with lower <= upper, got min {} > max {}",
                        a[0], a[1]
                    ),
                ));
            }
            lower[i] = a[0] * scale;
            upper[i] = a[1] * scale;
        }
        s.finish()?;
        ControlLimits::new(lower, upper)
    }

    /// Parse a monomial key; returns the factors (sorted by variable) and
    /// the factor converting a per-degree gain to per-radian.
    pub(super) fn monomial(key: &str) -> std::result::Result<(Vec<(Variable, u8)>, f64), String> {
        if key == "const" {
            return Ok((Vec::new(), 1.0));
        }
        let mut powers = [0u8; N_VARIABLES];
        let mut scale = 1.0;
        for f in key.split('*') {
            let f = f.trim();
            let (name, p) = match f.split_once('^') {
                None => (f, 1u8),
                Some((n, p)) => (
                    n.trim(),
                    p.trim()
                        .parse::<u8>()
                        .ok()
                        .filter(|p| (1..=MAX_POWER).contains(p))
                        .ok_or_else(|| format!("power `{p}` must be 1, 2 or 3"))?,
                ),
            };
            let (base, deg) = match name.strip_suffix("_deg") {
                Some(b) => (b, true),
                None => (name, false),
            };
            let v = Variable::from_name(base).ok_or_else(|| {
                format!(
                    "unknown key: `{name}` is not a variable (alpha beta ph qh rh adh dT de da dr, or const)"
                )
            })?;
            if deg {
                if !v.is_angle() {
                    return Err(format!("`{base}` is not an angle; `_deg` is not allowed"));
                }
                scale *= (180.0 / std::f64::consts::PI).powi(p as i32);
            }
            powers[v.index()] += p;
            if powers[v.index()] > MAX_POWER {
                return Err(format!("power of `{base}` above {MAX_POWER}"));
            }
        }
        let factors = Variable::ALL
            .iter()
            .filter(|v| powers[v.index()] > 0)
            .map(|v| (*v, powers[v.index()]))
            .collect();
        Ok((factors, scale))
    }

    fn parse_coefficient(mut s: Section) -> Result<Coefficient> {
        let mut terms: Vec<Term> = Vec::new();
        if let Some(v) = s.take("tables") {
            let arr = match v {
                toml::Value::Array(a) => a,
                v => {
                    return Err(s.err(
                        "tables",
                        format!(
                            "expected an array of tables ([[...]]), got {}",
                            v.type_str()
                        ),
                    ))
                }
            };
            for (i, t) in arr.into_iter().enumerate() {
                let key = format!("tables[{i}]");
                let tab = match t {
                    toml::Value::Table(t) => t,
                    v => return Err(s.err(&key, format!("expected a table, got {}", v.type_str()))),
                };
                terms.push(parse_table(Section::new(
                    &s.path,
                    s.text,
                    s.child(&key),
                    s.key(&key),
                    tab,
                ))?);
            }
        }
        let mut seen: Vec<(Vec<(Variable, u8)>, String)> = Vec::new();
        let keys: Vec<String> = s.table.keys().cloned().collect();
        for k in keys {
            let v = s.take(&k).unwrap_or(toml::Value::Float(0.0));
            let (factors, scale) = monomial(&k).map_err(|m| {
                let mut names: Vec<String> = vec!["const".into()];
                for v in Variable::ALL {
                    names.push(v.name().into());
                    if v.is_angle() {
                        names.push(format!("{}_deg", v.name()));
                    }
                }
                if s.prefix.ends_with("CD") {
                    names.extend(["CD0".to_string(), "k".to_string()]);
                }
                let near = if k.contains('*') || k.contains('^') {
                    None
                } else {
                    crate::text::suggest(&k, names.iter().map(|n| n.as_str()))
                };
                match near {
                    Some(n) => s.err(&k, format!("{m}; did you mean `{n}`?")),
                    None => s.err(&k, m),
                }
            })?;
            let gain = s.number(&k, &v)? * scale;
            if let Some(why) = implausible(gain, Plausible::Coefficient) {
                return Err(s.err(&k, format!("{why} (the gain per rad)")));
            }
            if let Some((_, other)) = seen.iter().find(|(f, _)| *f == factors) {
                return Err(s.err(&k, format!("the same term as `{other}`")));
            }
            seen.push((factors.clone(), k.clone()));
            terms.push(Term {
                gain,
                factors,
                table: None,
            });
        }
        s.finish()?;
        Ok(Coefficient::new(terms))
    }

    /// Table values are coefficients: each within the plausible range.
    fn table_values_plausible(s: &Section, values: &[f64]) -> Result<()> {
        for x in values {
            if let Some(why) = implausible(*x, Plausible::Coefficient) {
                return Err(s.err("values", why));
            }
        }
        Ok(())
    }

    fn parse_table(mut s: Section) -> Result<Term> {
        let args: Vec<Variable> = match s.take("args") {
            Some(toml::Value::Array(a)) => {
                let mut out = Vec::new();
                for x in a {
                    match x.as_str().and_then(Variable::from_name) {
                        Some(v) => out.push(v),
                        None => return Err(s.err("args", format!("not a variable name: {x}"))),
                    }
                }
                out
            }
            Some(v) => {
                return Err(s.err(
                    "args",
                    format!("expected an array of names, got {}", v.type_str()),
                ))
            }
            None => {
                return Err(s.err(
                    "args",
                    "missing (required): [\"alpha\"] or [\"alpha\", \"de\"]",
                ))
            }
        };
        if args.is_empty() || args.len() > 2 {
            return Err(s.err(
                "args",
                format!("a table has 1 or 2 arguments, got {}", args.len()),
            ));
        }
        let mut axes = Vec::new();
        for a in &args {
            let deg_key = format!("{}_deg", a.name());
            let rad = s.take(a.name());
            let deg = if a.is_angle() { s.take(&deg_key) } else { None };
            let (k, v, scale) = match (rad, deg) {
                (Some(v), None) => (a.name().to_string(), v, 1.0),
                (None, Some(v)) => (deg_key, v, std::f64::consts::PI / 180.0),
                (Some(_), Some(_)) => {
                    return Err(s.err(a.name(), format!("given twice (also as `{deg_key}`)")))
                }
                (None, None) => return Err(s.err(a.name(), "missing breakpoints of this argument")),
            };
            let bp: Vec<f64> = s
                .array_f64(&k, &v)?
                .into_iter()
                .map(|x| x * scale)
                .collect();
            axes.push(bp);
        }
        let policy = match s.opt_string("out_of_range")?.as_deref() {
            Some("clamp") => OutOfRangePolicy::Clamp,
            Some("error") => OutOfRangePolicy::Error,
            Some(o) => {
                return Err(s.err(
                    "out_of_range",
                    format!("expected \"clamp\" or \"error\", got \"{o}\""),
                ))
            }
            None => return Err(s.err("out_of_range", "missing (required): \"clamp\" or \"error\"")),
        };
        let (factors, scale) = match s.opt_string("times")? {
            None => (Vec::new(), 1.0),
            Some(m) => monomial(&m).map_err(|e| s.err("times", e))?,
        };
        let values_v = s
            .take("values")
            .ok_or_else(|| s.err("values", "missing (required)"))?;
        let name = s.prefix.clone();
        let table = if args.len() == 1 {
            let vals = s.array_f64("values", &values_v)?;
            table_values_plausible(&s, &vals)?;
            Table::One(Table1::new(name, args[0], axes.remove(0), vals, policy)?)
        } else {
            let rows = match &values_v {
                toml::Value::Array(a) => a,
                v => {
                    return Err(s.err(
                        "values",
                        format!("expected an array of arrays, got {}", v.type_str()),
                    ))
                }
            };
            let ny = axes[1].len();
            if rows.len() != axes[0].len() {
                return Err(s.err(
                    "values",
                    format!(
                        "expected {} rows (one per breakpoint of {}), got {}",
                        axes[0].len(),
                        args[0].name(),
                        rows.len()
                    ),
                ));
            }
            let mut vals = Vec::with_capacity(rows.len() * ny);
            for r in rows {
                let row = s.array_f64("values", r)?;
                table_values_plausible(&s, &row)?;
                if row.len() != ny {
                    return Err(s.err(
                        "values",
                        format!(
                            "expected {ny} values per row (one per breakpoint of {}), got {}",
                            args[1].name(),
                            row.len()
                        ),
                    ));
                }
                vals.extend(row);
            }
            let y = axes.remove(1);
            let x = axes.remove(0);
            Table::Two(Table2::new(name, [args[0], args[1]], x, y, vals, policy)?)
        };
        s.finish()?;
        Ok(Term {
            gain: scale,
            factors,
            table: Some(table),
        })
    }
}

/// Parse a monomial key of the file grammar (`const`, `alpha`, `"alpha^2"`,
/// `"alpha*de"`, `alpha_deg`, ...) into its factors and the factor that
/// converts a per-degree gain to per radian. The message of the error says
/// why the key is not a term.
pub fn parse_monomial(key: &str) -> std::result::Result<(Vec<(Variable, u8)>, f64), String> {
    file::monomial(key)
}
