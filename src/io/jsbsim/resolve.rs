//! The sources of a JSBSim aircraft's properties, resolved (first to
//! last: a value the user holds, the four commands, the air data, the
//! component or function that writes it, a constant of the file, JSBSim's
//! default, a surface position in another unit, a property read as 0 with
//! a note), the conditions that are constants folded, the algebraic loops
//! found, and the program sorted into dependency order.

use super::build::Gathered;
use super::function::{canonical, Place};
use super::Options;
use crate::aero::flight_model::JSBSIM_INPUTS;
use crate::aero::jsbsim::catalogue::Builtin;
use crate::aero::jsbsim::expr::{Expr, PropId, Unary};
use crate::aero::jsbsim::{Loop, Property, PropertyTable, Source as PropSource};
use crate::error::{Error, Result};
use std::collections::HashMap;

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
pub(super) fn jsbsim_default(name: &str) -> Option<f64> {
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
pub(super) fn control_index(name: &str) -> Option<usize> {
    let base = name.split('[').next().unwrap_or(name);
    JSBSIM_INPUTS
        .iter()
        .position(|c| *c == base)
        .filter(|i| *i == 0 || base == name)
}

/// The resolved properties: the compact table, the program in dependency
/// order, and the map from the interned ids.
pub(super) struct Resolved {
    /// The properties reached, compacted.
    pub(super) table: PropertyTable,
    /// The program, in dependency order.
    pub(super) program: Vec<(PropId, Expr)>,
    /// The algebraic loops, in program order.
    pub(super) loops: Vec<Loop>,
    /// The compact id of each interned one reached.
    pub(super) map: HashMap<PropId, PropId>,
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
    /// How deep [`Konst::value`] has recursed: a chain of definitions
    /// deeper than [`MAX_FOLD_DEPTH`] is taken as not constant (no stack
    /// overflow on a pathological file).
    depth: usize,
}

/// The deepest chain of definitions folded to a constant.
const MAX_FOLD_DEPTH: usize = 200;

impl Konst<'_> {
    /// The value of `id` if its source is a constant: held by `--set`,
    /// declared or JSBSim's default and written by nothing, or written by a
    /// definition that folds to a number.
    fn value(&mut self, id: PropId) -> Option<f64> {
        if let Some(v) = self.memo.get(&id) {
            return *v;
        }
        if self.depth >= MAX_FOLD_DEPTH {
            return None;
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
                self.depth += 1;
                let e = self.fold(&d.expr);
                let v = self.eval(&e);
                self.depth -= 1;
                v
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
        let mut e = e.clone();
        self.fold_in_place(&mut e);
        e
    }

    /// [`Konst::fold`] on `e` itself.
    fn fold_in_place(&mut self, e: &mut Expr) {
        e.for_each_child_mut(&mut |c| self.fold_in_place(c));
        let taken = match e {
            Expr::IfThen(c, a, b) => match self.eval(c) {
                Some(v) if v != 0.0 => Some(std::mem::replace(&mut **a, Expr::Const(0.0))),
                Some(_) => Some(std::mem::replace(&mut **b, Expr::Const(0.0))),
                None => None,
            },
            // JSBSim's switch: the argument at the index rounded to
            // nearest, the first below 0, the last beyond
            Expr::Switch(i, arms) if !arms.is_empty() => self.eval(i).map(|v| {
                let k = if v < 0.0 {
                    0
                } else {
                    (v.round() as usize).min(arms.len() - 1)
                };
                arms.swap_remove(k)
            }),
            _ => None,
        };
        if let Some(t) = taken {
            *e = t;
        }
    }
}

/// Where a property's value comes from, as the resolver finds it: a fixed
/// source, or a definition (its expression, why it has no steady state if
/// so, and where it is written).
enum Src {
    Fixed(PropSource),
    Def(Expr, Option<String>, Place),
}

/// A property's state in the resolver's depth-first walk.
#[derive(Clone, Copy, PartialEq)]
enum Mark {
    New,
    Visiting,
    Done,
}

/// The resolver's depth-first walk over the properties.
#[derive(Default)]
struct Walk {
    marks: HashMap<PropId, Mark>,
    /// The fixed sources found.
    sources: HashMap<PropId, PropSource>,
    /// The expressions of the definitions found.
    exprs: HashMap<PropId, Expr>,
    /// The definitions in dependency order.
    order: Vec<PropId>,
    /// Where each definition's steps begin in `order` (for loops).
    begins: HashMap<PropId, usize>,
    /// The definitions being visited, with their reads still to visit.
    stack: Vec<(PropId, Vec<PropId>)>,
}

impl Walk {
    /// Enter `id`, whose source is `src`: a fixed source is done; a
    /// definition is visited (its reads pushed), or an error if it has no
    /// steady state.
    fn push(&mut self, id: PropId, src: Src) -> Result<()> {
        self.begins.insert(id, self.order.len());
        match src {
            Src::Fixed(s) => {
                self.sources.insert(id, s);
                self.marks.insert(id, Mark::Done);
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
                self.exprs.insert(id, e);
                self.marks.insert(id, Mark::Visiting);
                self.stack.push((id, kids));
            }
        }
        Ok(())
    }
}

/// The source of each property reached from `roots`, and the program in
/// dependency order.
pub(super) fn resolve(g: &mut Gathered, opts: &Options, roots: &[&Expr]) -> Result<Resolved> {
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
                depth: 0,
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

    let mut w = Walk::default();
    // the open loop: (target, the id standing for it in the loop, path)
    let mut open: Option<(PropId, PropId, String)> = None;
    // the loops found: (var, target, first step, last step, initial, path)
    let mut loops: Vec<(PropId, PropId, usize, usize, f64, String)> = Vec::new();
    let mut reads: Vec<PropId> = Vec::new();
    for r in roots {
        r.reads(&mut reads);
    }
    for &start in &reads {
        if w.marks.contains_key(&start) {
            continue;
        }
        let src = source_of(g, start)?;
        w.push(start, src)?;
        while let Some((id, kids)) = w.stack.last_mut() {
            let id = *id;
            match kids.pop() {
                None => {
                    w.marks.insert(id, Mark::Done);
                    w.order.push(id);
                    w.stack.pop();
                    if let Some((target, var, path)) = open.take_if(|o| o.0 == id) {
                        let initial = held
                            .get(&g.names.names[target.index()])
                            .copied()
                            .unwrap_or(0.0);
                        loops.push((
                            var,
                            target,
                            w.begins[&target],
                            w.order.len() - 1,
                            initial,
                            path,
                        ));
                    }
                }
                Some(k) => match w.marks.get(&k).copied().unwrap_or(Mark::New) {
                    Mark::Done => {}
                    Mark::Visiting => {
                        let pos = w.stack.iter().position(|(s, _)| *s == k).unwrap_or(0);
                        let cycle: Vec<&str> = w.stack[pos..]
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
                                w.sources.insert(var, PropSource::Held(0.0));
                                w.marks.insert(var, Mark::Done);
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
                        if let Some(e) = w.exprs.get_mut(&id) {
                            e.map_props(&|p| if p == k { var } else { p });
                        }
                    }
                    Mark::New => {
                        let src = source_of(g, k)?;
                        w.push(k, src)?;
                    }
                },
            }
        }
    }
    // compact ids: every property reached, in the order first named
    let Walk {
        sources,
        mut exprs,
        order,
        ..
    } = w;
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
            let mut e = exprs.remove(id).expect("every step has its expression");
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
