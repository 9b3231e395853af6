//! Writing derivative aircraft files: [`to_toml_string`],
//! [`to_json_string`] and [`save`] (atomically, by the extension).

#[cfg(doc)]
use super::parse;
use super::FileFormat;
use crate::aero::stability_derivatives::{
    DerivativeAircraft, DerivativeTable, N_ARGUMENTS, N_COEFFICIENTS,
};
use crate::error::Result;
use std::path::Path;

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
    crate::io::write_atomically(path, text.as_bytes(), "file")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn toml_floats_are_floats() {
        for x in [1.0, 1e20, 1e-7, -0.0, 123456789.0, 5e-324] {
            let s = toml_float(x);
            let v: toml::Table = format!("x = {s}").parse().expect("valid TOML");
            assert_eq!(v["x"].as_float(), Some(x), "{s}");
        }
    }
}
