//! `flightlin actions AIRCRAFT --points FILE|-`: the aerodynamic and
//! propulsive actions of any nonlinear aircraft at given states, one JSON
//! object per input line, one per output line: the user's look inside a
//! model (JSBSim's property dump), and how the JSBSim import is checked
//! against JSBSim itself.
//!
//! Input keys: `altitude` (m), `airspeed` (m/s), `alpha`, `beta` (rad),
//! `p`, `q`, `r` (rad/s), `phi`, `theta`, `psi` (rad, accepted: the
//! actions do not depend on them), `alphadot`, `betadot` (rad/s, default
//! 0), `rho` (kg/m^3) and `speed_of_sound` (m/s) overriding the ISA at the
//! altitude, `controls` (input names and values: `dT`, `de`, `da`, `dr`,
//! or JSBSim's command properties for a JSBSim file), `set` (JSBSim
//! properties held at a value). Output keys: `aero_force` `[X, Y, Z]` (N,
//! body axes), `aero_moment` `[L, M, N]` (N m, body axes, about G),
//! `thrust_force`, `thrust_moment`, `mass` (kg), `properties` (a JSBSim
//! file's properties, in its own units), `notes`.

use super::flight::load_nonlinear;
use crate::aero::buildup::NonlinearAircraft;
use crate::aero::flight_model::FlightModel;
use crate::analysis::outputs::body_velocity;
use crate::error::{Error, Result};
use crate::model::aerodynamics::{Actions, AeroModel, AirData, Ambient, N_CONTROLS};
use crate::model::atmosphere;
use clap::Args;
use nalgebra::{SVector, Vector3};
use serde_json::{json, Map, Value};
use std::collections::BTreeMap;
use std::io::BufRead;
use std::path::PathBuf;

/// Arguments of `flightlin actions`.
#[derive(Debug, Args)]
pub struct ActionsArgs {
    /// The aircraft file: flightlin's TOML build-up or a JSBSim `.xml`.
    pub file: PathBuf,
    /// The points: a file of JSON lines, or `-` for standard input.
    #[arg(long)]
    pub points: PathBuf,
}

/// One input point, parsed.
struct Point {
    altitude: f64,
    airspeed: f64,
    alpha: f64,
    beta: f64,
    pqr: [f64; 3],
    alphadot: f64,
    betadot: f64,
    rho: Option<f64>,
    sound: Option<f64>,
    controls: [f64; N_CONTROLS],
    set: Vec<(String, f64)>,
}

/// An error of input line `line`, naming the key.
fn bad(line: usize, key: &str, reason: impl Into<String>) -> Error {
    Error::InvalidParameter {
        field: format!("points line {line}: {key}"),
        reason: reason.into(),
    }
}

/// A finite number under `key`, or `default` when absent.
fn number(obj: &Map<String, Value>, key: &str, line: usize, default: Option<f64>) -> Result<f64> {
    match obj.get(key) {
        None => default.ok_or_else(|| bad(line, key, "missing")),
        Some(v) => v
            .as_f64()
            .filter(|x| x.is_finite())
            .ok_or_else(|| bad(line, key, format!("`{v}` is not a finite number"))),
    }
}

/// One input line; `inputs` are the model's input names
/// ([`FlightModel::input_names`]), `jsbsim` whether it has properties.
fn parse_point(text: &str, line: usize, inputs: &[&str; 4], jsbsim: bool) -> Result<Point> {
    let v: Value =
        serde_json::from_str(text).map_err(|e| bad(line, "(line)", format!("not JSON: {e}")))?;
    let obj = v
        .as_object()
        .ok_or_else(|| bad(line, "(line)", "not a JSON object"))?;
    let known = [
        "altitude",
        "airspeed",
        "alpha",
        "beta",
        "p",
        "q",
        "r",
        "phi",
        "theta",
        "psi",
        "alphadot",
        "betadot",
        "rho",
        "speed_of_sound",
        "controls",
        "set",
    ];
    if let Some(k) = obj.keys().find(|k| !known.contains(&k.as_str())) {
        return Err(bad(
            line,
            k,
            format!("unknown key (known: {})", known.join(", ")),
        ));
    }
    let mut controls = [0.0; N_CONTROLS];
    if let Some(c) = obj.get("controls") {
        let c = c
            .as_object()
            .ok_or_else(|| bad(line, "controls", "not an object of input names and values"))?;
        for (k, x) in c {
            let i = inputs.iter().position(|c| c == k).ok_or_else(|| {
                bad(
                    line,
                    &format!("controls.{k}"),
                    format!("not an input (inputs: {})", inputs.join(", ")),
                )
            })?;
            controls[i] = x.as_f64().filter(|x| x.is_finite()).ok_or_else(|| {
                bad(
                    line,
                    &format!("controls.{k}"),
                    format!("`{x}` is not a finite number"),
                )
            })?;
        }
    }
    let mut set = Vec::new();
    if let Some(s) = obj.get("set") {
        if !jsbsim {
            return Err(bad(
                line,
                "set",
                "only a JSBSim aircraft has properties to hold",
            ));
        }
        let s = s
            .as_object()
            .ok_or_else(|| bad(line, "set", "not an object of property names and values"))?;
        for (k, x) in s {
            let x = x.as_f64().filter(|x| x.is_finite()).ok_or_else(|| {
                bad(
                    line,
                    &format!("set.{k}"),
                    format!("`{x}` is not a finite number"),
                )
            })?;
            set.push((k.clone(), x));
        }
    }
    let airspeed = number(obj, "airspeed", line, None)?;
    if airspeed <= 0.0 {
        return Err(bad(
            line,
            "airspeed",
            format!("must be positive, got {airspeed}"),
        ));
    }
    let opt = |k: &str| -> Result<Option<f64>> {
        obj.get(k).map(|_| number(obj, k, line, None)).transpose()
    };
    let rho = opt("rho")?;
    if let Some(r) = rho {
        if r <= 0.0 {
            return Err(bad(line, "rho", format!("must be positive, got {r}")));
        }
    }
    let sound = opt("speed_of_sound")?;
    if let Some(a) = sound {
        if a <= 0.0 {
            return Err(bad(
                line,
                "speed_of_sound",
                format!("must be positive, got {a}"),
            ));
        }
    }
    for k in ["phi", "theta", "psi"] {
        number(obj, k, line, Some(0.0))?;
    }
    Ok(Point {
        altitude: number(obj, "altitude", line, None)?,
        airspeed,
        alpha: number(obj, "alpha", line, None)?,
        beta: number(obj, "beta", line, None)?,
        pqr: [
            number(obj, "p", line, Some(0.0))?,
            number(obj, "q", line, Some(0.0))?,
            number(obj, "r", line, Some(0.0))?,
        ],
        alphadot: number(obj, "alphadot", line, Some(0.0))?,
        betadot: number(obj, "betadot", line, Some(0.0))?,
        rho,
        sound,
        controls,
        set,
    })
}

/// The air data of a point: the body velocity from airspeed, alpha and
/// beta, its derivative from alphadot and betadot at constant airspeed.
fn air_data(pt: &Point, line: usize) -> Result<AirData<f64>> {
    let (sa, ca) = pt.alpha.sin_cos();
    let (sb, cb) = pt.beta.sin_cos();
    let v = pt.airspeed;
    let uw = v * cb;
    let vel = body_velocity(&Vector3::new(v, pt.alpha, pt.beta));
    let uw_dot = -v * sb * pt.betadot;
    let v_dot = Vector3::new(
        uw_dot * ca - uw * sa * pt.alphadot,
        v * cb * pt.betadot,
        uw_dot * sa + uw * ca * pt.alphadot,
    );
    let rho = match pt.rho {
        Some(r) => r,
        None => atmosphere::density_checked(pt.altitude)
            .map_err(|e| bad(line, "altitude", e.to_string()))?,
    };
    let sound = match pt.sound {
        Some(a) => a,
        None => {
            atmosphere::check_altitude(pt.altitude)
                .map_err(|e| bad(line, "altitude", e.to_string()))?;
            atmosphere::speed_of_sound(pt.altitude)
        }
    };
    Ok(AirData::new(
        vel,
        Vector3::from(pt.pqr),
        v_dot,
        SVector::from(pt.controls),
        Ambient::at(pt.altitude, rho, sound),
    ))
}

fn vec3(v: &Vector3<f64>) -> Value {
    json!([v.x, v.y, v.z])
}

/// The output object of one point (line `line`); actions that are not
/// finite are an error naming the first property that is not.
fn output(ac: &NonlinearAircraft<FlightModel>, air: &AirData<f64>, line: usize) -> Result<Value> {
    let mut o = Map::new();
    let mut first_bad = None;
    let (aero, thrust, props) = match &ac.aero {
        FlightModel::Jsbsim(j) => {
            let vals = j.properties(air);
            let [a, t] = j.split_actions(air, &vals);
            let mut props = BTreeMap::new();
            for (p, v) in j.table.props.iter().zip(&vals) {
                if !v.is_finite() && first_bad.is_none() {
                    first_bad = Some(format!(" (first: `{}` = {v})", p.name));
                }
                props.insert(p.name.clone(), json!(v));
            }
            (a, t, Some(props))
        }
        FlightModel::BuildUp(_) => (ac.aero.actions(air), Actions::zero(), None),
    };
    let all = [aero.force, aero.moment, thrust.force, thrust.moment];
    if all.iter().any(|v| v.iter().any(|x| !x.is_finite())) {
        return Err(bad(
            line,
            "point",
            format!(
                "the model's actions are not finite at this point{}",
                first_bad.unwrap_or_default()
            ),
        ));
    }
    o.insert("aero_force".into(), vec3(&aero.force));
    o.insert("aero_moment".into(), vec3(&aero.moment));
    o.insert("thrust_force".into(), vec3(&thrust.force));
    o.insert("thrust_moment".into(), vec3(&thrust.moment));
    o.insert("mass".into(), json!(ac.mass.m));
    if let Some(p) = props {
        o.insert("properties".into(), json!(p));
    }
    Ok(Value::Object(o))
}

/// Run `flightlin actions`: every output line, or the first error (nothing
/// is printed then).
pub fn actions_cmd(a: &ActionsArgs) -> Result<String> {
    let base = load_nonlinear(&a.file)?;
    let jsbsim = base.aero.jsbsim().is_some();
    let inputs = base.aero.input_names();
    let reader: Box<dyn BufRead> = if a.points.as_os_str() == "-" {
        Box::new(std::io::BufReader::new(std::io::stdin()))
    } else {
        let f = std::fs::File::open(&a.points).map_err(|e| Error::File {
            path: a.points.display().to_string(),
            reason: format!("cannot read: {e}"),
        })?;
        Box::new(std::io::BufReader::new(f))
    };
    let mut out = String::new();
    // aircraft loaded with a point's extra held properties, by their list
    let mut variants: BTreeMap<String, NonlinearAircraft<FlightModel>> = BTreeMap::new();
    let opts = super::flight::jsbsim_options();
    for (k, line) in reader.lines().enumerate() {
        let n = k + 1;
        let line = line.map_err(|e| Error::File {
            path: a.points.display().to_string(),
            reason: format!("line {n}: cannot read: {e}"),
        })?;
        if line.trim().is_empty() {
            continue;
        }
        let pt = parse_point(&line, n, &inputs, jsbsim)?;
        let air = air_data(&pt, n)?;
        let ac = if pt.set.is_empty() {
            &base
        } else {
            let key = format!("{:?}", pt.set);
            if !variants.contains_key(&key) {
                let mut o = opts.clone();
                o.set.extend(pt.set.iter().cloned());
                let v = crate::io::jsbsim::load_with(&a.file, &o)
                    .map_err(|e| bad(n, "set", e.to_string()))?;
                variants.insert(key.clone(), v.into());
            }
            &variants[&key]
        };
        let mut o = output(ac, &air, n)?;
        if let Some(notes) = o.as_object_mut() {
            notes.insert("notes".into(), json!(ac.aero.notes()));
        }
        out.push_str(&o.to_string());
        out.push('\n');
    }
    Ok(out)
}
