//! JSBSim's flight-control and system components (FGFCS, FGFCSComponent
//! and its kinds) read as static maps, each into the [`Expr`] of its
//! output property at steady state:
//!
//! * `summer`: the sum of the inputs plus `bias`;
//! * `pure_gain`: `gain` times the input; `scheduled_gain`: `gain` times
//!   the table times the input; `aerosurface_scale`: the input mapped from
//!   `domain` to `range` (zero-centered by default), times `gain`;
//! * `fcs_function`: its function; `switch`: the value of the first test
//!   that holds, else the default; `deadband`: the input less half the
//!   width towards zero (zero inside), times `gain`;
//! * `kinematic`: the input (times the last position unless `noscale`)
//!   within the positions, which is where the surface comes to rest;
//! * `actuator`, `sensor`: the input plus `bias` (their lag, rate limit,
//!   hysteresis and noise at rest); `lag_filter`: the input (DC gain 1);
//!   `lead_lag_filter`: `c2 / c4` times the input; `washout_filter`: 0;
//!   `second_order_filter`: `c3 / c6` times the input;
//! * then each component's `<clipto>`, and its output written to
//!   `fcs/NAME` and to every `<output>`.
//!
//! * `pid` without integral gain (`ki` absent or 0): `kp` times the input,
//!   plus `kd` times `<pvdot>` if given (the derivative of a steady input
//!   is 0).
//!
//! `integrator` and `pid` with `ki` have no steady state as a map of their input:
//! they load, and are an error naming the component only if the
//! aerodynamics or the engines depend on them (hold the property they
//! feed with `--set` to cut them out).

use super::function::{canonical, function_body, parameter, place_of, table, Names, Place};
use super::xml::{elements, Ctx};
use crate::aero::jsbsim::expr::Expr;
use crate::error::Error;
use crate::model::symbolic::Cmp;
use roxmltree::Node;

/// A definition of a property: the expression that gives it, where it is
/// written, and why it cannot be evaluated (for a component with no static
/// map), if so.
#[derive(Debug, Clone)]
pub struct Def {
    /// The property's canonical name.
    pub name: String,
    /// Its expression.
    pub expr: Expr,
    /// Where it is defined.
    pub place: Place,
    /// For a component without a steady-state map: why.
    pub unsupported: Option<String>,
    /// Whether this is a component's own `fcs/NAME` property, which JSBSim
    /// ties to the component (FGFCSComponent::bind): the first tie of a
    /// name wins over every other writer.
    pub tied: bool,
}

/// A property declared with a value (`<property value="1">name</property>`)
/// in a system or flight-control section.
#[derive(Debug, Clone)]
pub struct Declared {
    /// The property's canonical name.
    pub name: String,
    /// Its initial value.
    pub value: f64,
}

/// The definitions and declarations of one `<flight_control>` or
/// `<system>` section, in document order.
#[derive(Debug, Clone, Default)]
pub struct Section {
    /// The definitions, in execution order.
    pub defs: Vec<Def>,
    /// The declared properties.
    pub declared: Vec<Declared>,
}

/// The default output property of a component named `name`: `fcs/` and the
/// name lower-cased with spaces as dashes, or the name itself when it has a
/// `/` (FGFCSComponent::bind).
pub fn component_property(name: &str) -> String {
    if name.contains('/') {
        return canonical(name);
    }
    let mut out = String::from("fcs/");
    for c in name.trim().chars() {
        out.push(match c {
            ' ' => '-',
            c => c.to_ascii_lowercase(),
        });
    }
    out
}

/// Read a `<flight_control>` or `<system>` section.
pub fn section(ctx: &Ctx, node: Node, names: &mut Names) -> Result<Section, Error> {
    let mut out = Section::default();
    for c in elements(node) {
        match c.tag_name().name() {
            "channel" => {
                for comp in elements(c) {
                    match comp.tag_name().name() {
                        "description" | "documentation" => {}
                        "property" => declared(ctx, comp, &mut out)?,
                        _ => component(ctx, comp, names, &mut out)?,
                    }
                }
            }
            "property" => declared(ctx, c, &mut out)?,
            _ => {}
        }
    }
    Ok(out)
}

/// A `<property value="...">name</property>` declaration.
fn declared(ctx: &Ctx, node: Node, out: &mut Section) -> Result<(), Error> {
    let name = canonical(&ctx.text(node));
    if name.is_empty() {
        return Err(ctx.err(node, "empty property name"));
    }
    let value = match node.attribute("value") {
        None => 0.0,
        Some(v) => super::xml::parse_number(v)
            .ok_or_else(|| ctx.err(node, format!("value `{v}` is not a finite number")))?,
    };
    out.declared.push(Declared { name, value });
    Ok(())
}

/// The inputs of a component (`<input>`), as expressions.
fn inputs(ctx: &Ctx, node: Node, names: &mut Names) -> Result<Vec<Expr>, Error> {
    let mut v = Vec::new();
    for c in elements(node).filter(|c| c.tag_name().name() == "input") {
        v.push(parameter(ctx, c, &ctx.text(c), names)?);
    }
    Ok(v)
}

/// A number or a property (`<gain>`, `<min>`, `<bias>`, ...) child, or
/// `default` when absent.
fn param_child(
    ctx: &Ctx,
    node: Node,
    tag: &str,
    default: Option<f64>,
    names: &mut Names,
) -> Result<Option<Expr>, Error> {
    match ctx.child(node, tag) {
        Some(c) => Ok(Some(parameter(ctx, c, &ctx.text(c), names)?)),
        None => Ok(default.map(Expr::Const)),
    }
}

/// A number child (`<c1>`, `<width>`, ...), required.
fn number_child(ctx: &Ctx, node: Node, tag: &str) -> Result<f64, Error> {
    ctx.number(ctx.need(node, tag)?)
}

/// The single input of a component that takes one.
fn one_input(ctx: &Ctx, node: Node, names: &mut Names) -> Result<Expr, Error> {
    let mut v = inputs(ctx, node, names)?;
    match v.len() {
        1 => Ok(v.remove(0)),
        0 => Err(ctx.err(node, "missing element <input>")),
        n => Err(ctx.err(node, format!("takes one <input>, got {n}"))),
    }
}

/// `<gain>` (a number or a property), 1 when absent.
fn g_or_one(ctx: &Ctx, node: Node, names: &mut Names) -> Result<Expr, Error> {
    Ok(param_child(ctx, node, "gain", Some(1.0), names)?.unwrap_or(Expr::Const(1.0)))
}

fn bx(e: Expr) -> Box<Expr> {
    Box::new(e)
}

fn times(a: Expr, b: Expr) -> Expr {
    match (&a, &b) {
        (Expr::Const(x), _) if *x == 1.0 => b,
        (_, Expr::Const(y)) if *y == 1.0 => a,
        _ => Expr::Product(vec![a, b]),
    }
}

/// One component: its expression at steady state, written to its default
/// property and its outputs.
fn component(ctx: &Ctx, node: Node, names: &mut Names, out: &mut Section) -> Result<(), Error> {
    let kind = node.tag_name().name();
    // a component without a name writes only its <output>s
    let cname = node.attribute("name").unwrap_or("");
    let mut unsupported = None;
    let expr = match kind {
        "summer" => {
            let ins = inputs(ctx, node, names)?;
            let mut terms = ins;
            if let Some(b) = param_child(ctx, node, "bias", None, names)? {
                terms.push(b);
            }
            Expr::Sum(terms)
        }
        "pure_gain" => {
            let i = one_input(ctx, node, names)?;
            let g = g_or_one(ctx, node, names)?;
            times(g, i)
        }
        "scheduled_gain" => {
            let i = one_input(ctx, node, names)?;
            let g = g_or_one(ctx, node, names)?;
            let t = table(ctx, ctx.need(node, "table")?, names)?;
            times(g, times(Expr::Table(Box::new(t)), i))
        }
        "aerosurface_scale" => aerosurface_scale(ctx, node, names)?,
        "fcs_function" => function_body(ctx, ctx.need(node, "function")?, names)?,
        "switch" => switch(ctx, node, names)?,
        "deadband" => {
            let i = one_input(ctx, node, names)?;
            let w = param_child(ctx, node, "width", None, names)?
                .ok_or_else(|| ctx.err(node, "missing element <width>"))?;
            let half = times(Expr::Const(0.5), w);
            let neg_half = Expr::Neg(bx(half.clone()));
            let lower = Expr::Sum(vec![i.clone(), half.clone()]);
            let upper = Expr::Difference(vec![i.clone(), half.clone()]);
            let inner = Expr::IfThen(
                bx(Expr::Compare(Cmp::Lt, bx(i.clone()), bx(neg_half))),
                bx(lower),
                bx(Expr::IfThen(
                    bx(Expr::Compare(Cmp::Gt, bx(i), bx(half))),
                    bx(upper),
                    bx(Expr::Const(0.0)),
                )),
            );
            times(g_or_one(ctx, node, names)?, inner)
        }
        "kinematic" => kinematic(ctx, node, names)?,
        "actuator" | "sensor" => {
            let i = one_input(ctx, node, names)?;
            match param_child(ctx, node, "bias", None, names)? {
                Some(b) => Expr::Sum(vec![i, b]),
                None => i,
            }
        }
        "lag_filter" => one_input(ctx, node, names)?,
        "lead_lag_filter" => {
            let i = one_input(ctx, node, names)?;
            let c2 = number_child(ctx, node, "c2")?;
            let c4 = number_child(ctx, node, "c4")?;
            if c4 == 0.0 {
                return Err(ctx.err(node, "c4 = 0: the lead-lag filter has no steady state"));
            }
            times(Expr::Const(c2 / c4), i)
        }
        "washout_filter" => {
            one_input(ctx, node, names)?;
            Expr::Const(0.0)
        }
        "second_order_filter" => {
            let i = one_input(ctx, node, names)?;
            let c3 = number_child(ctx, node, "c3")?;
            let c6 = number_child(ctx, node, "c6")?;
            if c6 == 0.0 {
                return Err(ctx.err(node, "c6 = 0: the filter has no steady state"));
            }
            times(Expr::Const(c3 / c6), i)
        }
        "pid"
            if !matches!(
                param_child(ctx, node, "ki", Some(0.0), names)?,
                Some(Expr::Const(k)) if k == 0.0
            ) =>
        {
            unsupported = Some(format!(
                "the pid `{cname}` integrates (ki is not 0): it has no steady state as a map of its input (hold the property it feeds with --set to cut it out)"
            ));
            Expr::Const(0.0)
        }
        "pid" => pid(ctx, node, names)?,
        "integrator" => {
            unsupported = Some(format!(
                "the {kind} `{cname}` has no steady state as a map of its input (hold the property it feeds with --set to cut it out)"
            ));
            Expr::Const(0.0)
        }
        "accelerometer" | "gyro" | "magnetometer" | "distributor" | "waypoint_heading"
        | "waypoint_distance" | "angle" | "linear_actuator" => {
            unsupported = Some(format!("the component <{kind}> `{cname}` is not supported"));
            Expr::Const(0.0)
        }
        other => {
            return Err(ctx.err(
                node,
                format!("unsupported flight-control component <{other}>"),
            ));
        }
    };
    let expr = match ctx.child(node, "clipto") {
        Some(c) => {
            let lo = param_child(ctx, c, "min", None, names)?
                .ok_or_else(|| ctx.err(c, "missing element <min>"))?;
            let hi = param_child(ctx, c, "max", None, names)?
                .ok_or_else(|| ctx.err(c, "missing element <max>"))?;
            Expr::Clip(bx(expr), bx(lo), bx(hi))
        }
        None => expr,
    };
    let place = place_of(ctx, node);
    let own = if cname.trim().is_empty() {
        format!("fcs/unnamed-{}", place.line)
    } else {
        component_property(cname)
    };
    let mut targets = vec![own.clone()];
    for o in elements(node).filter(|c| c.tag_name().name() == "output") {
        let t = canonical(&ctx.text(o));
        if t.is_empty() {
            return Err(ctx.err(o, "empty output property"));
        }
        if !targets.contains(&t) {
            targets.push(t);
        }
    }
    names.intern(&own, || place.clone());
    // each output is the component's value itself (not its own property,
    // which an earlier component of the same name may hold)
    for (k, t) in targets.into_iter().enumerate() {
        out.defs.push(Def {
            name: t,
            expr: expr.clone(),
            place: place.clone(),
            unsupported: unsupported.clone(),
            tied: k == 0,
        });
    }
    Ok(())
}

/// A `pid` without integral gain (FGPID) at steady state: `kp input +
/// kd pvdot`, or `kp (input + kd pvdot)` for `type="standard"`; without
/// `<pvdot>` the derivative of a steady input is 0.
fn pid(ctx: &Ctx, node: Node, names: &mut Names) -> Result<Expr, Error> {
    let i = one_input(ctx, node, names)?;
    let kp = param_child(ctx, node, "kp", Some(0.0), names)?.unwrap_or(Expr::Const(0.0));
    let kd = param_child(ctx, node, "kd", Some(0.0), names)?.unwrap_or(Expr::Const(0.0));
    let d = match ctx.child(node, "pvdot") {
        Some(c) => times(kd, parameter(ctx, c, &ctx.text(c), names)?),
        None => Expr::Const(0.0),
    };
    Ok(if node.attribute("type") == Some("standard") {
        times(kp, Expr::Sum(vec![i, d]))
    } else {
        Expr::Sum(vec![times(kp, i), d])
    })
}

/// `aerosurface_scale` (FGGain): the input mapped from the domain
/// `[in_min, in_max]` (default `[-1, 1]`) to the range `[out_min, out_max]`,
/// zero-centered by default (each sign by its own half), times `gain`.
fn aerosurface_scale(ctx: &Ctx, node: Node, names: &mut Names) -> Result<Expr, Error> {
    let i = one_input(ctx, node, names)?;
    let g = g_or_one(ctx, node, names)?;
    let (mut in_min, mut in_max) = (-1.0, 1.0);
    if let Some(d) = ctx.child(node, "domain") {
        in_min = number_child(ctx, d, "min")?;
        in_max = number_child(ctx, d, "max")?;
    }
    let r = ctx.need(node, "range")?;
    let out_min = number_child(ctx, r, "min")?;
    let out_max = number_child(ctx, r, "max")?;
    let zero_centered = match ctx.child(node, "zero_centered") {
        Some(z) => {
            let t = ctx.text(z).to_ascii_lowercase();
            !(t == "0" || t == "false")
        }
        None => true,
    };
    let mapped = if zero_centered {
        // JSBSim: 0 at an input of exactly 0, else each side by its own
        // half. Both halves are 0 at 0, so the value there is the same
        // without that case; leaving it out gives the derivative at 0 from
        // the positive side instead of 0 (with which a trim started at 0
        // would see no control power)
        Expr::IfThen(
            bx(Expr::Compare(Cmp::Ge, bx(i.clone()), bx(Expr::Const(0.0)))),
            bx(times(
                Expr::Quotient(bx(i.clone()), bx(Expr::Const(in_max))),
                Expr::Const(out_max),
            )),
            bx(times(
                Expr::Quotient(bx(i), bx(Expr::Const(in_min))),
                Expr::Const(out_min),
            )),
        )
    } else {
        // out_min + (input - in_min) / (in_max - in_min) * (out_max - out_min)
        Expr::Sum(vec![
            Expr::Const(out_min),
            times(
                Expr::Quotient(
                    bx(Expr::Sum(vec![i, Expr::Const(-in_min)])),
                    bx(Expr::Const(in_max - in_min)),
                ),
                Expr::Const(out_max - out_min),
            ),
        ])
    };
    Ok(times(mapped, g))
}

/// `kinematic` (FGKinematic) at rest: the input, times the last position
/// unless `<noscale/>`, within the first and last positions.
fn kinematic(ctx: &Ctx, node: Node, names: &mut Names) -> Result<Expr, Error> {
    let i = one_input(ctx, node, names)?;
    let tr = ctx.need(node, "traverse")?;
    let mut pos = Vec::new();
    for s in elements(tr).filter(|c| c.tag_name().name() == "setting") {
        pos.push(number_child(ctx, s, "position")?);
    }
    if pos.is_empty() {
        return Err(ctx.err(tr, "a traverse needs at least one <setting>"));
    }
    let last = pos[pos.len() - 1];
    let scaled = if ctx.child(node, "noscale").is_some() {
        i
    } else {
        times(i, Expr::Const(last))
    };
    Ok(Expr::Clip(
        bx(scaled),
        bx(Expr::Const(pos[0])),
        bx(Expr::Const(last)),
    ))
}

/// `switch` (FGSwitch): the value of the first `<test>` whose conditions
/// hold, else the `<default>` (0 when absent).
fn switch(ctx: &Ctx, node: Node, names: &mut Names) -> Result<Expr, Error> {
    let mut tests = Vec::new();
    let mut default = Expr::Const(0.0);
    for c in elements(node) {
        match c.tag_name().name() {
            "default" => {
                let v = c
                    .attribute("value")
                    .ok_or_else(|| ctx.err(c, "a <default> needs a value attribute"))?;
                default = parameter(ctx, c, v, names)?;
            }
            "test" => {
                let v = c
                    .attribute("value")
                    .ok_or_else(|| ctx.err(c, "a <test> needs a value attribute"))?;
                let value = parameter(ctx, c, v, names)?;
                tests.push((condition(ctx, c, names)?, value));
            }
            _ => {}
        }
    }
    let mut e = default;
    for (cond, value) in tests.into_iter().rev() {
        e = Expr::IfThen(bx(cond), bx(value), bx(e));
    }
    Ok(e)
}

/// The conditions of a `<test>` (FGCondition): lines `a OP b` and nested
/// `<test>`s, joined by the `logic` attribute (`AND` by default).
pub fn condition(ctx: &Ctx, node: Node, names: &mut Names) -> Result<Expr, Error> {
    let logic = node
        .attribute("logic")
        .unwrap_or("AND")
        .to_ascii_uppercase();
    let mut terms = Vec::new();
    for line in ctx.text(node).lines() {
        let toks: Vec<&str> = line.split_whitespace().collect();
        if toks.is_empty() {
            continue;
        }
        if toks.len() != 3 {
            return Err(ctx.err(
                node,
                format!("a condition is `property OP value`, got `{}`", line.trim()),
            ));
        }
        let op = match toks[1] {
            "EQ" | "eq" | "==" => Cmp::Eq,
            "NE" | "ne" | "!=" => Cmp::Ne,
            "GT" | "gt" | ">" => Cmp::Gt,
            "GE" | "ge" | ">=" => Cmp::Ge,
            "LT" | "lt" | "<" => Cmp::Lt,
            "LE" | "le" | "<=" => Cmp::Le,
            o => {
                return Err(ctx.err(
                    node,
                    format!("unknown comparison `{o}` (EQ, NE, GT, GE, LT, LE)"),
                ))
            }
        };
        let a = parameter(ctx, node, toks[0], names)?;
        let b = parameter(ctx, node, toks[2], names)?;
        terms.push(Expr::Compare(op, bx(a), bx(b)));
    }
    for c in elements(node).filter(|c| c.tag_name().name() == "test") {
        terms.push(condition(ctx, c, names)?);
    }
    match logic.as_str() {
        "AND" => Ok(Expr::And(terms)),
        "OR" => Ok(Expr::Or(terms)),
        o => Err(ctx.err(node, format!("unknown logic `{o}` (AND or OR)"))),
    }
}
