//! The assembly of a JSBSim aircraft: the main file's sections read in
//! JSBSim's order (FGFDMExec::LoadModel: metrics, mass balance, propulsion,
//! systems, flight control, aerodynamics), the includes found, every
//! property's source resolved, and the program sorted into dependency
//! order.
//!
//! A property's value comes from, first to last: a value the user holds
//! ([`Options::set`]); the four commands that are the model's controls; the
//! air data ([`Builtin`]); the last flight-control or system component that
//! writes it, or the function that defines it; a constant of the file
//! (metrics, mass balance, a `<property value=...>` declaration); a property
//! JSBSim ties with a default (the surface positions 0, the gear down, ...);
//! and a surface position JSBSim keeps in several units (writing
//! `fcs/elevator-pos-deg` sets `fcs/elevator-pos-rad` and
//! `fcs/mag-elevator-pos-rad`). A property none of these gives is an error
//! naming it and where it is first read.

use super::fcs::{self, Def};
use super::function::{canonical, function_body, place_of, Names, Place};
use super::mass::{mass_balance, metrics, structural_to_body};
use super::propulsion::{find_include, folder, list, position_from_cg, propulsion, Propulsion};
use super::xml::{elements, Ctx, Source};
use crate::aero::buildup::{ControlLimits, NonlinearAircraft};
use crate::aero::flight_model::JSBSIM_INPUTS;
use crate::aero::jsbsim::catalogue::Builtin;
use crate::aero::jsbsim::expr::{Expr, PropId, Unary};
use crate::aero::jsbsim::{
    ForceAxes, JsbsimModel, Loop, MomentAxes, Property, PropertyTable, Source as PropSource,
    Thruster, FT, LBF, SLUG,
};
use crate::aero::stability_derivatives::Geometry;
use crate::error::{Error, Result};
use crate::model::gravity::STANDARD_GRAVITY;
use crate::model::rigid_body::MassProperties;
use crate::model::symbolic::Cmp;
use roxmltree::Node;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// How a JSBSim aircraft is loaded.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Options {
    /// The JSBSim root (the folder with `aircraft/`, `engine/`, `systems/`);
    /// `None` finds it from the file's place (`ROOT/aircraft/NAME/NAME.xml`).
    pub root: Option<PathBuf>,
    /// Properties held at a value, in JSBSim's units (`fcs/flap-cmd-norm`,
    /// `fcs/elevator-pos-rad`, `aero/stall-hyst-norm`, ...): what writes
    /// them is cut out.
    pub set: Vec<(String, f64)>,
}

/// The JSBSim root of an aircraft file at `ROOT/aircraft/NAME/NAME.xml`.
fn infer_root(path: &Path) -> Option<PathBuf> {
    let abs = path.canonicalize().ok()?;
    let dir = abs.parent()?;
    let aircraft = dir.parent()?;
    if aircraft.file_name()?.to_str()? == "aircraft" {
        aircraft.parent().map(Path::to_path_buf)
    } else {
        None
    }
}

/// Everything read from the files, before the sources are resolved.
#[derive(Default)]
struct Gathered {
    names: Names,
    /// Component outputs and named functions, in execution order.
    defs: Vec<Def>,
    /// Constants: `(name, value)`, later ones override earlier.
    held: Vec<(String, f64)>,
    force: [Vec<Expr>; 3],
    force_at_cg: [Vec<Expr>; 3],
    moment: [Vec<Expr>; 3],
    force_axes: Option<ForceAxes>,
    moment_axes: Option<MomentAxes>,
    arp_shift: Option<Expr>,
    notes: Vec<String>,
}

/// Call `f` on the element `node`, or, if it has a `file` attribute, on the
/// included file's root element (which must have the same name) and then on
/// the local element (JSBSim merges the local children after the file's).
fn with_include(
    ctx: &Ctx,
    node: Node,
    dirs: &[PathBuf],
    f: &mut dyn FnMut(&Ctx, Node) -> Result<()>,
) -> Result<()> {
    let Some(file) = node.attribute("file") else {
        return f(ctx, node);
    };
    let path = find_include(dirs, file).ok_or_else(|| {
        ctx.err(
            node,
            format!("include `{file}` not found in {}", list(dirs)),
        )
    })?;
    let src = Source::read(&path)?;
    let doc = src.parse()?;
    let inner = Ctx { path: &path };
    let top = doc.root_element();
    if top.tag_name().name() != node.tag_name().name() {
        return Err(inner.err(
            top,
            format!(
                "expected <{}> (included from {})",
                node.tag_name().name(),
                ctx.path.display()
            ),
        ));
    }
    f(&inner, top)?;
    f(ctx, node)
}

/// `f` on the element `node`, or, if it has a `file` attribute, on the
/// included file's root element (FGModelLoader: a model's file is found
/// in `dirs`). A local element with children besides the include is an
/// error: JSBSim merges the two, which flightlin does only for the
/// sections of functions and components ([`with_include`]).
fn one_of_include<T>(
    ctx: &Ctx,
    node: Node,
    dirs: &[PathBuf],
    f: impl FnOnce(&Ctx, Node) -> Result<T>,
) -> Result<T> {
    let Some(file) = node.attribute("file") else {
        return f(ctx, node);
    };
    if elements(node).next().is_some() {
        return Err(ctx.err(
            node,
            "an element with both a `file` include and children of its own (flightlin reads one or the other here)",
        ));
    }
    let path = find_include(dirs, file).ok_or_else(|| {
        ctx.err(
            node,
            format!("include `{file}` not found in {}", list(dirs)),
        )
    })?;
    let src = Source::read(&path)?;
    let doc = src.parse()?;
    let inner = Ctx { path: &path };
    let top = doc.root_element();
    if top.tag_name().name() != node.tag_name().name() {
        return Err(inner.err(
            top,
            format!(
                "expected <{}> (included from {})",
                node.tag_name().name(),
                ctx.path.display()
            ),
        ));
    }
    f(&inner, top)
}

/// A flight-control or system section, and its top-level functions.
fn read_section(ctx: &Ctx, node: Node, g: &mut Gathered) -> Result<()> {
    let sec = fcs::section(ctx, node, &mut g.names)?;
    for d in sec.declared {
        g.held.push((d.name, d.value));
    }
    functions(ctx, node, g)?;
    g.defs.extend(sec.defs);
    Ok(())
}

/// The named top-level `<function>`s of a section (FGModelFunctions): each
/// defines its property.
fn functions(ctx: &Ctx, node: Node, g: &mut Gathered) -> Result<()> {
    for f in elements(node).filter(|c| c.tag_name().name() == "function") {
        let expr = function_body(ctx, f, &mut g.names)?;
        if let Some(name) = f.attribute("name") {
            g.defs.push(Def {
                name: canonical(name),
                expr,
                place: place_of(ctx, f),
                unsupported: None,
                tied: false,
            });
        }
    }
    Ok(())
}

/// Record an axis system, or error on a mix (JSBSim warns and uses the
/// last; a file that mixes them has no one meaning).
fn set_axes<T: PartialEq + Copy + std::fmt::Debug>(
    ctx: &Ctx,
    node: Node,
    slot: &mut Option<T>,
    v: T,
) -> Result<()> {
    match slot {
        Some(old) if *old != v => Err(ctx.err(
            node,
            format!("mixed aerodynamic axis systems ({old:?} and {v:?})"),
        )),
        _ => {
            *slot = Some(v);
            Ok(())
        }
    }
}

/// `<aerodynamics>` (FGAerodynamics::Load).
fn read_aero(ctx: &Ctx, node: Node, g: &mut Gathered) -> Result<()> {
    functions(ctx, node, g)?;
    let alpha = g.names.intern("aero/alpha-rad", || place_of(ctx, node));
    for c in elements(node) {
        match c.tag_name().name() {
            "alphalimits" => {
                let (lo, hi) = limits(ctx, c)?;
                g.held.push(("aero/alpha-min-rad".into(), lo));
                g.held.push(("aero/alpha-max-rad".into(), hi));
                if hi != 0.0 {
                    // impending_stall = 10 (alpha / alphaclmax - 0.85) above
                    // 0.85 alphaclmax, else 0
                    let a = Expr::Prop(alpha);
                    let warn = Expr::IfThen(
                        Box::new(Expr::Compare(
                            Cmp::Gt,
                            Box::new(a.clone()),
                            Box::new(Expr::Const(0.85 * hi)),
                        )),
                        Box::new(Expr::Product(vec![
                            Expr::Const(10.0),
                            Expr::Sum(vec![
                                Expr::Product(vec![a, Expr::Const(1.0 / hi)]),
                                Expr::Const(-0.85),
                            ]),
                        ])),
                        Box::new(Expr::Const(0.0)),
                    );
                    g.defs.push(Def {
                        name: "systems/stall-warn-norm".into(),
                        expr: warn,
                        place: place_of(ctx, c),
                        unsupported: None,
                        tied: false,
                    });
                }
            }
            "hysteresis_limits" => {
                let (lo, hi) = limits(ctx, c)?;
                if lo != 0.0 && hi != 0.0 {
                    // from rest (0), the hysteresis is 1 once alpha exceeds
                    // its maximum: the state JSBSim reaches from a reset
                    let a = Expr::Prop(alpha);
                    g.defs.push(Def {
                        name: "aero/stall-hyst-norm".into(),
                        expr: Expr::Compare(Cmp::Gt, Box::new(a), Box::new(Expr::Const(hi))),
                        place: place_of(ctx, c),
                        unsupported: None,
                        tied: false,
                    });
                    g.notes.push(format!(
                        "aero/stall-hyst-norm is 1 above alpha = {hi} rad and 0 below, as from rest (JSBSim's hysteresis is a state; hold it with --set aero/stall-hyst-norm=...)"
                    ));
                }
            }
            "aero_ref_pt_shift_x" => {
                g.arp_shift = Some(function_body(ctx, ctx.need(c, "function")?, &mut g.names)?);
            }
            "axis" => {
                let name = c.attribute("name").unwrap_or("");
                let frame = c.attribute("frame").unwrap_or("");
                let (slot, idx) = match name {
                    "DRAG" => (0, 0),
                    "SIDE" => (0, 1),
                    "LIFT" => (0, 2),
                    "X" => (0, 0),
                    "Y" => (0, 1),
                    "Z" => (0, 2),
                    "AXIAL" => (0, 0),
                    "NORMAL" => (0, 2),
                    "ROLL" => (1, 0),
                    "PITCH" => (1, 1),
                    "YAW" => (1, 2),
                    o => {
                        return Err(ctx.err(
                            c,
                            format!("unknown axis `{o}` (DRAG SIDE LIFT, X Y Z, AXIAL NORMAL, ROLL PITCH YAW)"),
                        ))
                    }
                };
                match name {
                    "DRAG" | "LIFT" => set_axes(ctx, c, &mut g.force_axes, ForceAxes::LiftDrag)?,
                    "AXIAL" | "NORMAL" => {
                        set_axes(ctx, c, &mut g.force_axes, ForceAxes::AxialNormal)?
                    }
                    "X" | "Y" | "Z" => {
                        let v = match frame {
                            "" | "BODY" => ForceAxes::BodyXyz,
                            "STABILITY" => ForceAxes::Stability,
                            "WIND" => ForceAxes::LiftDrag,
                            o => {
                                return Err(ctx.err(
                                    c,
                                    format!("unknown axis frame `{o}` (BODY, STABILITY, WIND)"),
                                ))
                            }
                        };
                        set_axes(ctx, c, &mut g.force_axes, v)?
                    }
                    "ROLL" | "PITCH" | "YAW" => {
                        let v = match frame {
                            "" | "BODY" => MomentAxes::Body,
                            "STABILITY" => MomentAxes::Stability,
                            "WIND" => MomentAxes::Wind,
                            o => {
                                return Err(ctx.err(
                                    c,
                                    format!("unknown axis frame `{o}` (BODY, STABILITY, WIND)"),
                                ))
                            }
                        };
                        set_axes(ctx, c, &mut g.moment_axes, v)?
                    }
                    _ => {}
                }
                for f in elements(c).filter(|f| f.tag_name().name() == "function") {
                    let expr = function_body(ctx, f, &mut g.names)?;
                    let term = match f.attribute("name") {
                        Some(n) => {
                            let place = place_of(ctx, f);
                            let id = g.names.intern(n, || place.clone());
                            g.defs.push(Def {
                                name: canonical(n),
                                expr,
                                place,
                                unsupported: None,
                                tied: false,
                            });
                            Expr::Prop(id)
                        }
                        None => expr,
                    };
                    let at_cg = f.attribute("apply_at_cg") == Some("true");
                    match (slot, at_cg) {
                        (0, false) => g.force[idx].push(term),
                        (0, true) => g.force_at_cg[idx].push(term),
                        (_, true) => {
                            return Err(ctx.err(f, "apply_at_cg is for the force axes only"))
                        }
                        _ => g.moment[idx].push(term),
                    }
                }
            }
            _ => {}
        }
    }
    Ok(())
}

/// `<min>` and `<max>` of `alphalimits` or `hysteresis_limits` (rad).
fn limits(ctx: &Ctx, node: Node) -> Result<(f64, f64)> {
    let unit = node.attribute("unit").unwrap_or("RAD");
    let k = super::xml::convert(unit, "RAD")
        .ok_or_else(|| ctx.err(node, format!("unit `{unit}` is not an angle")))?;
    let lo = ctx.number(ctx.need(node, "min")?)? * k;
    let hi = ctx.number(ctx.need(node, "max")?)? * k;
    Ok((lo, hi))
}

/// The surfaces JSBSim keeps in several units (FGFCS's `Set*Pos`).
const SURFACES: [&str; 7] = [
    "left-aileron",
    "right-aileron",
    "elevator",
    "rudder",
    "flap",
    "speedbrake",
    "spoiler",
];

/// A property JSBSim ties with a default value, which keeps it when nothing
/// writes it.
fn jsbsim_default(name: &str) -> Option<f64> {
    if name.starts_with("fcs/throttle-cmd-norm") || name.starts_with("fcs/mixture-cmd-norm") {
        return Some(0.0);
    }
    let fcs_defaults = [
        "fcs/flap-cmd-norm",
        "fcs/speedbrake-cmd-norm",
        "fcs/spoiler-cmd-norm",
        "fcs/pitch-trim-cmd-norm",
        "fcs/roll-trim-cmd-norm",
        "fcs/yaw-trim-cmd-norm",
        "fcs/left-brake-cmd-norm",
        "fcs/right-brake-cmd-norm",
        "fcs/center-brake-cmd-norm",
        "fcs/wing-fold-pos-norm",
        "gear/tailhook-pos-norm",
        "aero/stall-hyst-norm",
        "systems/stall-warn-norm",
    ];
    if fcs_defaults.contains(&name) {
        return Some(0.0);
    }
    if name == "gear/gear-pos-norm" || name == "gear/gear-cmd-norm" {
        // FGFCS: GearCmd = GearPos = 1, gear down
        return Some(1.0);
    }
    let s = name.strip_prefix("fcs/")?;
    let s = s.strip_prefix("mag-").unwrap_or(s);
    for surf in SURFACES {
        if let Some(unit) = s.strip_prefix(surf).and_then(|r| r.strip_prefix("-pos-")) {
            if ["rad", "deg", "norm"].contains(&unit) {
                return Some(0.0);
            }
        }
    }
    None
}

/// Why a property JSBSim computes but flightlin does not model is read as
/// 0 (JSBSim's value with the engines off and the attitude level), if it
/// is one of those.
fn held_at_zero(name: &str) -> Option<&'static str> {
    if name.starts_with("propulsion/engine") || name.starts_with("propulsion/tank") {
        return Some("the engines are not modelled (their value with the engines off)");
    }
    if name.starts_with("forces/fb") && name.ends_with("-prop-lbs")
        || name.starts_with("moments/") && name.ends_with("-prop-lbsft")
    {
        return Some("the engines are not modelled (their value with the engines off)");
    }
    if name.starts_with("attitude/") || name.starts_with("flight-path/") {
        return Some("the air data hold no attitude (wings level, zero pitch)");
    }
    if name.starts_with("simulation/") {
        return Some("the model is evaluated at a steady state, at time 0");
    }
    if name == "gear/wow" || name.starts_with("gear/unit") && name.ends_with("/WOW") {
        return Some(
            "the aircraft is airborne (no weight on the wheels; ground reactions are not modelled)",
        );
    }
    None
}

/// For a surface position in one unit, the same position in JSBSim's other
/// units that would give it: `(other name, expression of it)` candidates.
/// A surface position in another unit and the expression of this one in it.
type Alias = (String, Box<dyn Fn(PropId) -> Expr>);

fn surface_aliases(name: &str) -> Vec<Alias> {
    let mut out: Vec<Alias> = Vec::new();
    let Some(s) = name.strip_prefix("fcs/") else {
        return out;
    };
    let deg = 180.0 / std::f64::consts::PI;
    for surf in SURFACES {
        if s == format!("{surf}-pos-rad") {
            out.push((
                format!("fcs/{surf}-pos-deg"),
                Box::new(move |id| Expr::Product(vec![Expr::Prop(id), Expr::Const(1.0 / deg)])),
            ));
        } else if s == format!("{surf}-pos-deg") {
            out.push((
                format!("fcs/{surf}-pos-rad"),
                Box::new(move |id| Expr::Product(vec![Expr::Prop(id), Expr::Const(deg)])),
            ));
        } else if s == format!("mag-{surf}-pos-rad") {
            let abs = |id| Expr::Unary(Unary::Abs, Box::new(Expr::Prop(id)));
            out.push((format!("fcs/{surf}-pos-rad"), Box::new(abs)));
            out.push((
                format!("fcs/{surf}-pos-deg"),
                Box::new(move |id| {
                    Expr::Unary(
                        Unary::Abs,
                        Box::new(Expr::Product(vec![Expr::Prop(id), Expr::Const(1.0 / deg)])),
                    )
                }),
            ));
        }
    }
    out
}

/// The index of a control command, if `name` is one.
fn control_index(name: &str) -> Option<usize> {
    let base = name.split('[').next().unwrap_or(name);
    JSBSIM_INPUTS
        .iter()
        .position(|c| *c == base)
        .filter(|i| *i == 0 || base == name)
}

/// Read a JSBSim aircraft file into a [`NonlinearAircraft`].
pub(super) fn build(path: &Path, opts: &Options) -> Result<NonlinearAircraft<JsbsimModel>> {
    let src = Source::read(path)?;
    let doc = src.parse()?;
    let ctx = Ctx { path };
    let top = doc.root_element();
    if top.tag_name().name() != "fdm_config" {
        return Err(ctx.err(
            top,
            "not a JSBSim aircraft: the root element must be <fdm_config>",
        ));
    }
    let name = top
        .attribute("name")
        .map(str::to_string)
        .or_else(|| path.file_stem().map(|s| s.to_string_lossy().into_owned()))
        .unwrap_or_default();
    let dir = folder(path);
    let root = opts.root.clone().or_else(|| infer_root(path));
    let mut system_dirs = vec![dir.clone(), dir.join("Systems"), dir.join("systems")];
    let mut engine_dirs = vec![dir.clone(), dir.join("Engines")];
    if let Some(r) = &root {
        system_dirs.push(r.join("systems"));
        engine_dirs.push(r.join("engine"));
    }
    if let Some(b) = ctx.child(top, "buoyant_forces") {
        return Err(ctx.err(
            b,
            "unsupported element <buoyant_forces>: gas cells (their lift, and the gas's mass and inertia) are not modelled",
        ));
    }
    let mut g = Gathered::default();

    let here = std::slice::from_ref(&dir);
    let m = one_of_include(&ctx, ctx.need(top, "metrics")?, here, metrics)?;
    g.held.extend(m.props.iter().cloned());
    let prop = match ctx.child(top, "propulsion") {
        Some(n) => one_of_include(&ctx, n, here, |c, n| propulsion(c, n, &engine_dirs))?,
        None => Propulsion::default(),
    };
    let mb = one_of_include(&ctx, ctx.need(top, "mass_balance")?, here, |c, n| {
        mass_balance(c, n, &prop.tanks)
    })?;
    g.held.push(("inertia/weight-lbs".into(), mb.weight));
    g.held.push((
        "inertia/mass-slugs".into(),
        mb.weight / super::mass::SLUG_TO_LB,
    ));
    for (i, ax) in ["x", "y", "z"].iter().enumerate() {
        g.held.push((format!("inertia/cg-{ax}-in"), mb.cg[i]));
    }
    // `<property value=...>` declarations of the other sections
    // (FGModel::Load reads them in every model element)
    for sec in elements(top) {
        let tag = sec.tag_name().name();
        if ["system", "flight_control", "autopilot"].contains(&tag) {
            continue;
        }
        let dirs = if tag == "aerodynamics" {
            vec![dir.clone()]
        } else {
            system_dirs.clone()
        };
        let mut decl = |c: &Ctx, n: Node| -> Result<()> {
            for p in elements(n).filter(|p| p.tag_name().name() == "property") {
                let name = canonical(&c.text(p));
                let value = match p.attribute("value") {
                    None => 0.0,
                    Some(v) => super::xml::parse_number(v)
                        .ok_or_else(|| c.err(p, format!("value `{v}` is not a finite number")))?,
                };
                g.held.push((name, value));
            }
            Ok(())
        };
        if sec.attribute("file").is_some() && tag == "aerodynamics" {
            with_include(&ctx, sec, &dirs, &mut decl)?;
        } else {
            decl(&ctx, sec)?;
        }
    }
    // the autopilot is left out: what it writes keeps its initial value
    for ap in elements(top).filter(|c| c.tag_name().name() == "autopilot") {
        let mut outs: Vec<String> = Vec::new();
        with_include(&ctx, ap, &system_dirs, &mut |c, n| {
            let mut scratch = Names::default();
            let sec = fcs::section(c, n, &mut scratch)?;
            for d in sec.declared {
                g.held.push((d.name, d.value));
            }
            outs.extend(sec.defs.into_iter().map(|d| d.name));
            Ok(())
        })?;
        for o in outs {
            if !g.held.iter().any(|(n, _)| *n == o) {
                g.held.push((o, 0.0));
            }
        }
        g.notes.push(
            "the <autopilot> is left out: the properties it writes keep their initial values"
                .into(),
        );
    }
    for sys in elements(top).filter(|c| c.tag_name().name() == "system") {
        with_include(&ctx, sys, &system_dirs, &mut |c, n| {
            read_section(c, n, &mut g)
        })?;
    }
    if let Some(fc) = ctx.child(top, "flight_control") {
        with_include(&ctx, fc, &system_dirs, &mut |c, n| {
            read_section(c, n, &mut g)
        })?;
    }
    let aero = ctx.need(top, "aerodynamics")?;
    with_include(&ctx, aero, std::slice::from_ref(&dir), &mut |c, n| {
        read_aero(c, n, &mut g)
    })?;
    if g.force_axes == Some(ForceAxes::LiftDrag) && g.moment_axes.is_none() {
        g.moment_axes = Some(MomentAxes::Body);
    }
    let force_axes = g.force_axes.unwrap_or(ForceAxes::BodyXyz);
    let moment_axes = g.moment_axes.unwrap_or(MomentAxes::Body);
    let iw = m
        .props
        .iter()
        .find(|(n, _)| n == "metrics/iw-rad")
        .map_or(0.0, |p| p.1);
    let place0 = Place {
        file: path.display().to_string(),
        line: 0,
        element: "aerodynamics".into(),
    };
    let alpha = g.names.intern("aero/alpha-rad", || place0.clone());
    g.defs.push(Def {
        name: "aero/alpha-wing-rad".into(),
        expr: Expr::Sum(vec![Expr::Prop(alpha), Expr::Const(iw)]),
        place: place0.clone(),
        unsupported: None,
        tied: false,
    });
    // aero/cl-squared at its steady state: the square of the lift
    // coefficient of this evaluation, where qbar > 1 psf (else JSBSim
    // leaves it at rest, 0)
    let sum = |v: &[Expr]| match v.len() {
        0 => Expr::Const(0.0),
        1 => v[0].clone(),
        _ => Expr::Sum(v.to_vec()),
    };
    let total = |k: usize| Expr::Sum(vec![sum(&g.force[k]), sum(&g.force_at_cg[k])]);
    let lift = match force_axes {
        ForceAxes::LiftDrag | ForceAxes::Stability => total(2),
        ForceAxes::BodyXyz | ForceAxes::AxialNormal => {
            let s = if force_axes == ForceAxes::BodyXyz {
                1.0
            } else {
                -1.0
            };
            // L = sin(alpha) Fx - cos(alpha) Fz, body force (X, Z) = s (f0, f2)
            let a = Expr::Prop(alpha);
            Expr::Product(vec![
                Expr::Const(s),
                Expr::Difference(vec![
                    Expr::Product(vec![Expr::Unary(Unary::Sin, Box::new(a.clone())), total(0)]),
                    Expr::Product(vec![Expr::Unary(Unary::Cos, Box::new(a)), total(2)]),
                ]),
            ])
        }
    };
    // forces/load-factor (FGAuxiliary::GetNlf): the lift of this
    // evaluation over the weight, its steady state (JSBSim reads the
    // previous step's lift)
    let weight = g.names.intern("inertia/weight-lbs", || place0.clone());
    g.defs.push(Def {
        name: "forces/load-factor".into(),
        expr: Expr::Quotient(Box::new(lift.clone()), Box::new(Expr::Prop(weight))),
        place: place0.clone(),
        unsupported: None,
        tied: false,
    });
    let qa = g.names.intern("aero/qbar-area", || place0.clone());
    let qbar = g.names.intern("aero/qbar-psf", || place0.clone());
    let cl = Expr::Quotient(Box::new(lift), Box::new(Expr::Prop(qa)));
    g.defs.push(Def {
        name: "aero/cl-squared".into(),
        expr: Expr::IfThen(
            Box::new(Expr::Compare(
                Cmp::Gt,
                Box::new(Expr::Prop(qbar)),
                Box::new(Expr::Const(1.0)),
            )),
            Box::new(Expr::Product(vec![cl.clone(), cl])),
            Box::new(Expr::Const(0.0)),
        ),
        place: place0.clone(),
        unsupported: None,
        tied: false,
    });

    // thrusters: every engine's thrust is an input, dT newtons each
    let dt = g.names.intern(JSBSIM_INPUTS[0], || place0.clone());
    let mut thrusters = Vec::new();
    for (i, e) in prop.engines.iter().enumerate() {
        let thrust = Expr::Product(vec![Expr::Prop(dt), Expr::Const(1.0 / LBF)]);
        let key = if i == 0 {
            "propulsion/engine/thrust-lbs".to_string()
        } else {
            format!("propulsion/engine[{i}]/thrust-lbs")
        };
        let id = g.names.intern(&key, || place0.clone());
        g.defs.push(Def {
            name: canonical(&key),
            expr: thrust,
            place: place0.clone(),
            unsupported: None,
            tied: false,
        });
        thrusters.push(Thruster {
            name: format!("engine {i}: {} ({}), {}", e.file, e.kind, e.thruster),
            thrust: Expr::Prop(id),
            direction: e.direction,
            position: position_from_cg(e, &mb.cg),
        });
    }
    if !prop.engines.is_empty() {
        g.notes.push(format!(
            "thrust is an input: dT is the thrust of each of the {} engine(s) in newtons along its thruster's axis (engine models are not imported yet)",
            prop.engines.len()
        ));
    }

    let force = [0, 1, 2].map(|k| sum(&g.force[k]));
    let force_at_cg = [0, 1, 2].map(|k| sum(&g.force_at_cg[k]));
    let moment = [0, 1, 2].map(|k| sum(&g.moment[k]));
    let mut roots: Vec<&Expr> = force.iter().chain(&force_at_cg).chain(&moment).collect();
    roots.extend(thrusters.iter().map(|t| &t.thrust));
    let arp_shift = g.arp_shift.take();
    if let Some(s) = &arp_shift {
        roots.push(s);
    }
    let resolved = resolve(&mut g, opts, &roots)?;

    let remap = |e: &Expr| {
        let mut e = e.clone();
        e.map_props(&|id| resolved.map[&id]);
        e
    };
    let arp_from_cg = structural_to_body(m.aero_rp - mb.cg);
    let jsb = JsbsimModel {
        table: resolved.table,
        program: resolved.program,
        loops: resolved.loops,
        force_axes,
        moment_axes,
        force: force.each_ref().map(remap),
        force_at_cg: force_at_cg.each_ref().map(remap),
        moment: moment.each_ref().map(remap),
        arp_from_cg,
        arp_shift: arp_shift.as_ref().map(remap),
        metrics: m.reference,
        thrusters: thrusters
            .into_iter()
            .map(|mut t| {
                t.thrust = remap(&t.thrust);
                t
            })
            .collect(),
        notes: g.notes,
        start_thrust: if prop.engines.is_empty() {
            0.0
        } else {
            0.1 * mb.weight * LBF / prop.engines.len() as f64
        },
    };
    let j = mb.inertia * (SLUG * FT * FT);
    let mut jsb = jsb;
    if j[(0, 1)] != 0.0 || j[(1, 2)] != 0.0 {
        jsb.notes.push(format!(
            "the products of inertia Ixy = {} and Iyz = {} slug ft^2 are left out (the chapter's aircraft is symmetric)",
            -mb.inertia[(0, 1)],
            -mb.inertia[(1, 2)]
        ));
    }
    let (m_kg, jx, jy, jz, jxz) = (
        mb.weight / super::mass::SLUG_TO_LB * SLUG,
        j[(0, 0)],
        j[(1, 1)],
        j[(2, 2)],
        -j[(0, 2)],
    );
    let mass = match MassProperties::new(m_kg, jx, jy, jz, jxz) {
        Ok(mp) => mp,
        Err(e) => {
            // JSBSim accepts any positive definite inertia; several of its
            // aircraft have moments that no mass distribution has (one
            // exceeds the sum of the other two): kept, and said
            let pd = m_kg > 0.0 && jx > 0.0 && jy > 0.0 && jz > 0.0 && jx * jz > jxz * jxz;
            if !(pd && m_kg.is_finite() && jx.is_finite() && jy.is_finite() && jz.is_finite()) {
                return Err(Error::File {
                    path: path.display().to_string(),
                    reason: format!("<mass_balance>: {e}"),
                });
            }
            jsb.notes.push(format!(
                "the inertia is kept as JSBSim uses it although no mass distribution has it: {e}"
            ));
            MassProperties {
                m: m_kg,
                jx,
                jy,
                jz,
                jxz,
            }
        }
    };
    let geometry = Geometry {
        s: m.reference[0] * FT * FT,
        b: m.reference[1] * FT,
        c: m.reference[2] * FT,
    };
    Ok(NonlinearAircraft {
        name,
        mass,
        geometry,
        aero: jsb,
        limits: ControlLimits {
            lower: [0.0, -1.0, -1.0, -1.0],
            upper: [f64::INFINITY, 1.0, 1.0, 1.0],
        },
        // the standard gravity: JSBSim's own varies with latitude and
        // altitude, the chapter's `g` is one constant
        g: STANDARD_GRAVITY,
    })
}

/// The resolved properties: the compact table, the program in dependency
/// order, and the map from the interned ids.
struct Resolved {
    table: PropertyTable,
    program: Vec<(PropId, Expr)>,
    loops: Vec<Loop>,
    map: HashMap<PropId, PropId>,
}

/// The constants of a model, for folding the conditions of switches and
/// `ifthen`s whose properties are all constant (an autopilot's engage
/// switch held at 0, a configuration property): the branch not taken is
/// then not on the path, nor is what only it reads (a PID of the
/// disengaged autopilot).
struct Konst<'a> {
    g: &'a Gathered,
    set: &'a HashMap<String, f64>,
    held: &'a HashMap<String, f64>,
    last: &'a HashMap<String, usize>,
    /// Known values (`None`: not a constant, or being computed).
    memo: &'a mut HashMap<PropId, Option<f64>>,
}

impl Konst<'_> {
    /// The value of `id` if its source is a constant: held by `--set`,
    /// declared or JSBSim's default and written by nothing, or written by a
    /// definition that folds to a number.
    fn value(&mut self, id: PropId) -> Option<f64> {
        if let Some(v) = self.memo.get(&id) {
            return *v;
        }
        self.memo.insert(id, None);
        let name = &self.g.names.names[id.index()];
        let v = if let Some(v) = self.set.get(name) {
            Some(*v)
        } else if control_index(name).is_some() || Builtin::from_name(name).is_some() {
            None
        } else if let Some(i) = self.last.get(name) {
            let d = &self.g.defs[*i];
            if d.unsupported.is_some() {
                None
            } else {
                let e = self.fold(&d.expr);
                self.eval(&e)
            }
        } else if let Some(v) = self.held.get(name) {
            Some(*v)
        } else {
            jsbsim_default(name)
        };
        self.memo.insert(id, v);
        v
    }

    /// The value of `e` when every property it reads is a constant.
    fn eval(&mut self, e: &Expr) -> Option<f64> {
        if let Expr::Const(c) = e {
            return Some(*c);
        }
        let mut reads = Vec::new();
        e.reads(&mut reads);
        let mut vals = vec![f64::NAN; self.g.names.names.len()];
        for r in reads {
            vals[r.index()] = self.value(r)?;
        }
        let v = e.eval::<f64>(&vals);
        v.is_finite().then_some(v)
    }

    /// `e` with every `ifthen` and `switch` of constant condition replaced
    /// by its branch taken.
    fn fold(&mut self, e: &Expr) -> Expr {
        let mut f = |x: &Expr| Box::new(self.fold(x));
        match e {
            Expr::IfThen(c, a, b) => {
                let c = self.fold(c);
                match self.eval(&c) {
                    Some(v) if v != 0.0 => self.fold(a),
                    Some(_) => self.fold(b),
                    None => {
                        Expr::IfThen(Box::new(c), Box::new(self.fold(a)), Box::new(self.fold(b)))
                    }
                }
            }
            Expr::Switch(i, arms) => {
                let i = self.fold(i);
                let arms: Vec<Expr> = arms.iter().map(|a| self.fold(a)).collect();
                match self.eval(&i) {
                    Some(v) if !arms.is_empty() => {
                        let k = if v < 0.0 {
                            0
                        } else {
                            (v.round() as usize).min(arms.len() - 1)
                        };
                        arms[k].clone()
                    }
                    _ => Expr::Switch(Box::new(i), arms),
                }
            }
            Expr::Neg(a) => Expr::Neg(f(a)),
            Expr::Quotient(a, b) => Expr::Quotient(f(a), f(b)),
            Expr::Pow(a, b) => Expr::Pow(f(a), f(b)),
            Expr::Atan2(a, b) => Expr::Atan2(f(a), f(b)),
            Expr::Mod(a, b) => Expr::Mod(f(a), f(b)),
            Expr::Unary(u, a) => Expr::Unary(*u, f(a)),
            Expr::Compare(op, a, b) => Expr::Compare(*op, f(a), f(b)),
            Expr::Clip(x, lo, hi) => Expr::Clip(f(x), f(lo), f(hi)),
            Expr::Sum(v) => Expr::Sum(v.iter().map(|x| self.fold(x)).collect()),
            Expr::Product(v) => Expr::Product(v.iter().map(|x| self.fold(x)).collect()),
            Expr::Difference(v) => Expr::Difference(v.iter().map(|x| self.fold(x)).collect()),
            Expr::Min(v) => Expr::Min(v.iter().map(|x| self.fold(x)).collect()),
            Expr::Max(v) => Expr::Max(v.iter().map(|x| self.fold(x)).collect()),
            Expr::Avg(v) => Expr::Avg(v.iter().map(|x| self.fold(x)).collect()),
            Expr::And(v) => Expr::And(v.iter().map(|x| self.fold(x)).collect()),
            Expr::Or(v) => Expr::Or(v.iter().map(|x| self.fold(x)).collect()),
            Expr::Const(_) | Expr::Prop(_) | Expr::Table(_) => e.clone(),
        }
    }
}

/// The source of each property reached from `roots`, and the program in
/// dependency order.
fn resolve(g: &mut Gathered, opts: &Options, roots: &[&Expr]) -> Result<Resolved> {
    // the user's held values: each must name a property the model has
    for (n, _) in &opts.set {
        let c = canonical(n);
        if g.names.get(&c).is_none() {
            return Err(Error::InvalidParameter {
                field: format!("set {n}"),
                reason: "no part of the aircraft reads or writes this property".into(),
            });
        }
    }
    let set: HashMap<String, f64> = opts.set.iter().map(|(n, v)| (canonical(n), *v)).collect();
    let held: HashMap<String, f64> = g.held.iter().cloned().collect();
    // the writer of each property: the first component tied to the name
    // (FGFCSComponent::bind; a tied property ignores other writers), else
    // the last writer
    let mut last: HashMap<String, usize> = HashMap::new();
    let mut tied: std::collections::HashSet<&str> = Default::default();
    for (i, d) in g.defs.iter().enumerate() {
        if tied.contains(d.name.as_str()) {
            continue;
        }
        if d.tied {
            tied.insert(&d.name);
        }
        last.insert(d.name.clone(), i);
    }
    enum Src {
        Fixed(PropSource),
        Def(Expr, Option<String>, Place),
    }
    let mut memo: HashMap<PropId, Option<f64>> = HashMap::new();
    // the source of an interned id; may intern more (aliases)
    let mut source_of = |g: &mut Gathered, id: PropId| -> Result<Src> {
        let name = g.names.names[id.index()].clone();
        if let Some(v) = set.get(&name) {
            return Ok(Src::Fixed(PropSource::Held(*v)));
        }
        if let Some(i) = control_index(&name) {
            return Ok(Src::Fixed(PropSource::Control(i)));
        }
        if let Some(b) = Builtin::from_name(&name) {
            if b.at_zero_attitude() {
                g.notes.push(format!(
                    "{name} is computed at zero attitude (wings level, zero pitch, heading north): the air data hold no attitude"
                ));
            }
            return Ok(Src::Fixed(PropSource::Builtin(b)));
        }
        if let Some(i) = last.get(&name) {
            let d = &g.defs[*i];
            let mut k = Konst {
                g,
                set: &set,
                held: &held,
                last: &last,
                memo: &mut memo,
            };
            return Ok(Src::Def(
                k.fold(&d.expr),
                d.unsupported.clone(),
                d.place.clone(),
            ));
        }
        if let Some(v) = held.get(&name) {
            return Ok(Src::Fixed(PropSource::Held(*v)));
        }
        if let Some(rest) = name.strip_prefix("fcs/throttle-pos-norm") {
            let cmd = format!("fcs/throttle-cmd-norm{rest}");
            let place = g.names.places[id.index()].clone();
            let cid = g.names.intern(&cmd, || place.clone());
            return Ok(Src::Def(Expr::Prop(cid), None, place));
        }
        for (other, f) in surface_aliases(&name) {
            if set.contains_key(&other) || last.contains_key(&other) {
                let place = g.names.places[id.index()].clone();
                let oid = g.names.intern(&other, || place.clone());
                return Ok(Src::Def(f(oid), None, place));
            }
        }
        if let Some(v) = jsbsim_default(&name) {
            return Ok(Src::Fixed(PropSource::Held(v)));
        }
        if let Some(why) = held_at_zero(&name) {
            g.notes.push(format!(
                "{name} is read as 0: {why} (hold it with --set {name}=VALUE)"
            ));
            return Ok(Src::Fixed(PropSource::Held(0.0)));
        }
        let p = &g.names.places[id.index()];
        Err(Error::File {
            path: p.file.clone(),
            reason: format!(
                "line {}: <{}>: property `{name}` is not defined by the aircraft nor one flightlin computes (see docs/jsbsim.md); hold it with --set {name}=VALUE",
                p.line, p.element
            ),
        })
    };

    #[derive(Clone, Copy, PartialEq)]
    enum Mark {
        New,
        Visiting,
        Done,
    }
    let mut marks: HashMap<PropId, Mark> = HashMap::new();
    let mut sources: HashMap<PropId, PropSource> = HashMap::new();
    let mut exprs: HashMap<PropId, Expr> = HashMap::new();
    let mut order: Vec<PropId> = Vec::new();
    // where each definition's steps begin in `order` (for loops)
    let mut begins: HashMap<PropId, usize> = HashMap::new();
    // the open loop: (target, the id standing for it in the loop, path)
    let mut open: Option<(PropId, PropId, String)> = None;
    // the loops found: (var, target, first step, last step, initial, path)
    let mut loops: Vec<(PropId, PropId, usize, usize, f64, String)> = Vec::new();
    let mut reads: Vec<PropId> = Vec::new();
    for r in roots {
        r.reads(&mut reads);
    }
    // iterative DFS: (id, children pending)
    let mut stack: Vec<(PropId, Vec<PropId>)> = Vec::new();
    for &start in &reads {
        if marks.contains_key(&start) {
            continue;
        }
        let mut push = |g: &mut Gathered,
                        id: PropId,
                        marks: &mut HashMap<PropId, Mark>,
                        sources: &mut HashMap<PropId, PropSource>,
                        exprs: &mut HashMap<PropId, Expr>,
                        stack: &mut Vec<(PropId, Vec<PropId>)>,
                        begins: &mut HashMap<PropId, usize>,
                        at: usize|
         -> Result<()> {
            begins.insert(id, at);
            match source_of(g, id)? {
                Src::Fixed(s) => {
                    sources.insert(id, s);
                    marks.insert(id, Mark::Done);
                }
                Src::Def(e, unsupported, place) => {
                    if let Some(why) = unsupported {
                        return Err(Error::File {
                            path: place.file.clone(),
                            reason: format!("line {}: <{}>: {why}", place.line, place.element),
                        });
                    }
                    let mut kids = Vec::new();
                    e.reads(&mut kids);
                    kids.reverse();
                    exprs.insert(id, e);
                    marks.insert(id, Mark::Visiting);
                    stack.push((id, kids));
                }
            }
            Ok(())
        };
        push(
            g,
            start,
            &mut marks,
            &mut sources,
            &mut exprs,
            &mut stack,
            &mut begins,
            order.len(),
        )?;
        while let Some((id, kids)) = stack.last_mut() {
            let id = *id;
            match kids.pop() {
                None => {
                    marks.insert(id, Mark::Done);
                    order.push(id);
                    stack.pop();
                    if let Some((target, var, path)) = open.take_if(|o| o.0 == id) {
                        let initial = held
                            .get(&g.names.names[target.index()])
                            .copied()
                            .unwrap_or(0.0);
                        loops.push((var, target, begins[&target], order.len() - 1, initial, path));
                    }
                }
                Some(k) => match marks.get(&k).copied().unwrap_or(Mark::New) {
                    Mark::Done => {}
                    Mark::Visiting => {
                        let pos = stack.iter().position(|(s, _)| *s == k).unwrap_or(0);
                        let cycle: Vec<&str> = stack[pos..]
                            .iter()
                            .map(|(s, _)| g.names.names[s.index()].as_str())
                            .chain(std::iter::once(g.names.names[k.index()].as_str()))
                            .collect();
                        let path = cycle.join(" -> ");
                        // one loop at a time: the value of `k` read here
                        // is the loop's unknown (JSBSim: the previous
                        // step's value), solved where `k` is computed
                        let var = match &open {
                            None => {
                                let place = g.names.places[k.index()].clone();
                                let name = format!("{} (loop)", g.names.names[k.index()]);
                                let var = g.names.intern(&name, || place);
                                sources.insert(var, PropSource::Held(0.0));
                                marks.insert(var, Mark::Done);
                                open = Some((k, var, path));
                                var
                            }
                            Some((t, var, _)) if *t == k => *var,
                            Some((t, _, first)) => {
                                let p = &g.names.places[k.index()];
                                return Err(Error::File {
                                    path: p.file.clone(),
                                    reason: format!(
                                        "line {}: <{}>: the properties depend on each other in a loop ({path}) inside another loop ({first}, through {}); flightlin solves one loop at a time; hold one with --set",
                                        p.line,
                                        p.element,
                                        g.names.names[t.index()]
                                    ),
                                });
                            }
                        };
                        if let Some(e) = exprs.get_mut(&id) {
                            e.map_props(&|p| if p == k { var } else { p });
                        }
                    }
                    Mark::New => {
                        push(
                            g,
                            k,
                            &mut marks,
                            &mut sources,
                            &mut exprs,
                            &mut stack,
                            &mut begins,
                            order.len(),
                        )?;
                    }
                },
            }
        }
    }
    // compact ids: every property reached, in the order first named
    let mut reached: Vec<PropId> = sources.keys().chain(order.iter()).copied().collect();
    reached.sort_by_key(|id| id.0);
    reached.dedup();
    let map: HashMap<PropId, PropId> = reached
        .iter()
        .enumerate()
        .map(|(i, id)| (*id, PropId(i as u32)))
        .collect();
    let derived_index: HashMap<PropId, usize> =
        order.iter().enumerate().map(|(k, id)| (*id, k)).collect();
    let props = reached
        .iter()
        .map(|id| Property {
            name: g.names.names[id.index()].clone(),
            source: sources
                .get(id)
                .cloned()
                .unwrap_or_else(|| PropSource::Derived(derived_index[id])),
        })
        .collect();
    let program = order
        .iter()
        .map(|id| {
            let mut e = exprs[id].clone();
            e.map_props(&|p| map[&p]);
            (map[id], e)
        })
        .collect();
    let loops = loops
        .into_iter()
        .map(|(var, target, start, end, initial, path)| Loop {
            var: map[&var],
            target: map[&target],
            start,
            end,
            initial,
            path,
        })
        .collect();
    Ok(Resolved {
        table: PropertyTable { props },
        program,
        loops,
        map,
    })
}
