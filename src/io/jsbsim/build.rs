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
use super::resolve::resolve;
use super::xml::{elements, Ctx, Source};
use crate::aero::buildup::{ControlLimits, NonlinearAircraft};
use crate::aero::flight_model::JSBSIM_INPUTS;
use crate::aero::jsbsim::expr::{Expr, Unary};
use crate::aero::jsbsim::{ForceAxes, JsbsimModel, MomentAxes, Thruster, FT, LBF, SLUG};
use crate::aero::stability_derivatives::Geometry;
use crate::error::{Error, Result};
use crate::model::gravity::STANDARD_GRAVITY;
use crate::model::rigid_body::MassProperties;
use crate::model::symbolic::Cmp;
use roxmltree::Node;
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
pub(super) struct Gathered {
    /// The properties named so far.
    pub(super) names: Names,
    /// Component outputs and named functions, in execution order.
    pub(super) defs: Vec<Def>,
    /// Constants: `(name, value)`, later ones override earlier.
    pub(super) held: Vec<(String, f64)>,
    pub(super) force: [Vec<Expr>; 3],
    pub(super) force_at_cg: [Vec<Expr>; 3],
    pub(super) moment: [Vec<Expr>; 3],
    pub(super) force_axes: Option<ForceAxes>,
    pub(super) moment_axes: Option<MomentAxes>,
    pub(super) arp_shift: Option<Expr>,
    pub(super) notes: Vec<String>,
}

/// `f` on the root element of the file `file` that `node` includes, found
/// in `dirs`; the root must have `node`'s name.
fn in_include<T>(
    ctx: &Ctx,
    node: Node,
    file: &str,
    dirs: &[PathBuf],
    f: impl FnOnce(&Ctx, Node) -> Result<T>,
) -> Result<T> {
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

/// Call `f` on the element `node`, or, if it has a `file` attribute, on the
/// included file's root element (which must have the same name) and then on
/// the local element (JSBSim merges the local children after the file's).
fn with_include(
    ctx: &Ctx,
    node: Node,
    dirs: &[PathBuf],
    f: &mut dyn FnMut(&Ctx, Node) -> Result<()>,
) -> Result<()> {
    if let Some(file) = node.attribute("file") {
        in_include(ctx, node, file, dirs, &mut *f)?;
    }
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
    in_include(ctx, node, file, dirs, f)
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
    // (FGModel::Load reads them in every model element; not in <output>,
    // whose <property> elements name what to log)
    const MODELS: [&str; 7] = [
        "metrics",
        "mass_balance",
        "propulsion",
        "aerodynamics",
        "ground_reactions",
        "external_reactions",
        "buoyant_forces",
    ];
    for sec in elements(top) {
        let tag = sec.tag_name().name();
        if !MODELS.contains(&tag) {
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
