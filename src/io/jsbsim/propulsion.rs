//! `<propulsion>` (FGPropulsion): the tanks' contents, and each engine with
//! its thruster as a [`Thruster`] of the model: where it acts, along which
//! axis, and its thrust.
//!
//! flightlin has no engine models of JSBSim's yet: every engine gives its
//! thrust as an input, the control `dT` being the thrust of each engine in
//! newtons along its thruster's axis, and the outputs say so.

use super::mass::{location_in, native, structural_to_body, PointMass};
use super::xml::{elements, Ctx, Source};
use crate::error::Error;
use nalgebra::{Matrix3, Vector3};
use roxmltree::Node;
use std::path::{Path, PathBuf};

/// An engine of the file: its kind (`turbine_engine`, `piston_engine`,
/// ...), name, thruster kind, and where its thrust acts.
#[derive(Debug, Clone)]
pub struct EngineSpec {
    /// The engine file's name.
    pub file: String,
    /// The engine element's kind (`turbine_engine`, ...).
    pub kind: String,
    /// The thruster's kind (`direct`, `nozzle`, `propeller`, ...).
    pub thruster: String,
    /// The thruster's location (in, structural frame).
    pub location: Vector3<f64>,
    /// The thrust's unit direction, body axes.
    pub direction: Vector3<f64>,
}

/// The tanks and engines of `<propulsion>`.
#[derive(Debug, Clone, Default)]
pub struct Propulsion {
    /// The tanks' contents as point masses.
    pub tanks: Vec<PointMass>,
    /// The engines, in order.
    pub engines: Vec<EngineSpec>,
}

/// The first of `dirs` that holds `name` or `name.xml`.
pub fn find_include(dirs: &[PathBuf], name: &str) -> Option<PathBuf> {
    for d in dirs {
        for cand in [d.join(format!("{name}.xml")), d.join(name)] {
            if cand.is_file() {
                return Some(cand);
            }
        }
    }
    None
}

/// The thrust direction of a thruster's `<orient>` (JSBSim's FGForce: `(cos
/// pitch cos yaw, cos pitch sin yaw, -sin pitch)`), body axes.
fn direction(ctx: &Ctx, orient: Option<Node>) -> Result<Vector3<f64>, Error> {
    let Some(o) = orient else {
        return Ok(Vector3::x());
    };
    let unit = o.attribute("unit").unwrap_or("DEG");
    let conv = super::xml::convert(unit, "RAD")
        .ok_or_else(|| ctx.err(o, format!("unit `{unit}` is not an angle")))?;
    let ang = |k: &str| -> Result<f64, Error> {
        Ok(ctx
            .child(o, k)
            .map(|c| ctx.number(c))
            .transpose()?
            .map_or(0.0, |x| x * conv))
    };
    let (pitch, yaw) = (ang("pitch")?, ang("yaw")?);
    Ok(Vector3::new(
        pitch.cos() * yaw.cos(),
        pitch.cos() * yaw.sin(),
        -pitch.sin(),
    ))
}

/// Read `<propulsion>`; `engine_dirs` are the folders engines and
/// thrusters are looked for in.
pub fn propulsion(ctx: &Ctx, node: Node, engine_dirs: &[PathBuf]) -> Result<Propulsion, Error> {
    let mut p = Propulsion::default();
    for c in elements(node) {
        match c.tag_name().name() {
            "tank" => {
                let loc = match ctx.child(c, "location") {
                    Some(l) => location_in(ctx, l)?,
                    None => Vector3::zeros(),
                };
                let contents = ctx
                    .child(c, "contents")
                    .map(|n| native(ctx, n, "LBS"))
                    .transpose()?
                    .unwrap_or(0.0);
                if contents < 0.0 {
                    return Err(ctx.err(
                        c,
                        format!("tank contents must not be negative, got {contents} lbs"),
                    ));
                }
                p.tanks.push(PointMass {
                    weight: contents,
                    location: loc,
                    inertia: Matrix3::zeros(),
                });
            }
            "engine" => {
                let file = c
                    .attribute("file")
                    .ok_or_else(|| ctx.err(c, "an <engine> needs a file attribute"))?;
                let kind = root_name(ctx, c, "engine", file, engine_dirs)?;
                let th = ctx.need(c, "thruster")?;
                let tfile = th
                    .attribute("file")
                    .ok_or_else(|| ctx.err(th, "a <thruster> needs a file attribute"))?;
                let thruster = root_name(ctx, th, "thruster", tfile, engine_dirs)?;
                let location = match ctx.child(th, "location") {
                    Some(l) => location_in(ctx, l)?,
                    None => match ctx.child(c, "location") {
                        Some(l) => location_in(ctx, l)?,
                        None => Vector3::zeros(),
                    },
                };
                let direction = direction(ctx, ctx.child(th, "orient"))?;
                p.engines.push(EngineSpec {
                    file: file.to_string(),
                    kind,
                    thruster,
                    location,
                    direction,
                });
            }
            _ => {}
        }
    }
    Ok(p)
}

/// The root element's name of the `what` file `file` (an engine or a
/// thruster) that `node` names, found in `dirs`.
fn root_name(
    ctx: &Ctx,
    node: Node,
    what: &str,
    file: &str,
    dirs: &[PathBuf],
) -> Result<String, Error> {
    let path = find_include(dirs, file).ok_or_else(|| {
        ctx.err(
            node,
            format!("{what} file `{file}` not found in {}", list(dirs)),
        )
    })?;
    let source = Source::read(&path)?;
    let doc = source.parse()?;
    Ok(doc.root_element().tag_name().name().to_string())
}

/// The thruster's position relative to the CG (ft, body axes).
pub fn position_from_cg(e: &EngineSpec, cg: &Vector3<f64>) -> Vector3<f64> {
    structural_to_body(e.location - cg)
}

/// A list of folders for a message.
pub fn list(dirs: &[PathBuf]) -> String {
    dirs.iter()
        .map(|d| d.display().to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The folder of a path (`.` when none).
pub fn folder(p: &Path) -> PathBuf {
    p.parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}
