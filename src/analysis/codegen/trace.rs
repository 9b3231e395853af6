//! Tracing a whole aircraft: the residual `F(x', x, u; rho)` of (2.36a-i),
//! run once on the symbolic scalar [`Sym`] with the aircraft's numbers as
//! exact constants, its Jacobians `M = dF/dx'`, `K = dF/dx`, `U = -dF/du`
//! (2.42) by the chain rule on the graph, the state-space form `A = -M^-1
//! K`, `B = M^-1 U` (2.103) by block elimination on the graph, and the
//! model's domain as comparisons.

use super::blocks;
use crate::aero::buildup::ModelChecks;
use crate::error::{Error, Result};
use crate::model::aerodynamics::{AeroModel, AirData, Ambient};
use crate::model::equations::{input, residual_with, state, InputVector, StateVector};
use crate::model::rigid_body::MassProperties;
use crate::model::scalar::lift;
use crate::model::symbolic::{Cmp, Graph, Node, NodeId, Sym, Trace};
use nalgebra::Vector3;
use std::collections::HashMap;

/// Number of states `x = (U, V, W, p, q, r, phi, theta, psi)`.
pub const NX: usize = 9;
/// Number of inputs `u = (dT, de, da, dr)`.
pub const NU: usize = 4;

/// Which argument of the generated functions a symbol of the trace is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Argument {
    /// `xdot[i]`: the state derivative (SI units per second).
    Xdot(usize),
    /// `x[i]`: the state (m/s, rad/s, rad), order of [`state`].
    X(usize),
    /// `u[i]`: the input `(dT, de, da, dr)` (1, rad), order of [`input`].
    U(usize),
    /// `rho`: the air density (kg/m^3).
    Rho,
    /// `z[i]`: an unknown of a trim kernel (its order in
    /// [`crate::analysis::trim::kernels`]).
    Z(usize),
    /// `p[i]`: a parameter of a trim kernel.
    P(usize),
}

/// One bound of the model's domain, as generated code checks it: the point
/// is inside when `lower <= quantity <= upper` (a NaN quantity is outside).
#[derive(Debug, Clone)]
pub struct DomainBound {
    /// What is bounded and why, for the generated file's header.
    pub description: String,
    /// The bounded quantity (a node of the trace).
    pub quantity: NodeId,
    /// Lowest value inside (may be `-inf`).
    pub lower: f64,
    /// Highest value inside (may be `inf`).
    pub upper: f64,
}

/// A condition the generic code relied on while it was traced (a branch on
/// the sample, [`crate::model::scalar::Scalar::assume`]): the generated
/// formulas hold where `lhs op rhs`.
#[derive(Debug, Clone)]
pub struct Assumption {
    /// Left side.
    pub lhs: NodeId,
    /// The comparison that must hold.
    pub op: Cmp,
    /// Right side.
    pub rhs: NodeId,
    /// The condition as a formula, for the header.
    pub text: String,
}

/// A traced aircraft: the graph and the nodes of every output.
#[derive(Debug, Clone)]
pub struct TracedModel {
    /// The expression graph (hash-consed: equal subexpressions are one node).
    pub graph: Graph,
    /// The argument each symbol index of the graph stands for.
    pub arguments: Vec<Argument>,
    /// `F` (9 rows, order of [`crate::model::equations::row`]).
    pub residual: Vec<NodeId>,
    /// `M = dF/dx'`, row-major 9 x 9.
    pub m: Vec<NodeId>,
    /// `K = dF/dx`, row-major 9 x 9.
    pub k: Vec<NodeId>,
    /// `U = -dF/du`, row-major 9 x 4.
    pub u: Vec<NodeId>,
    /// `A = -M^-1 K`, row-major 9 x 9 (block elimination, [`blocks`]).
    pub a: Vec<NodeId>,
    /// `B = M^-1 U`, row-major 9 x 4.
    pub b: Vec<NodeId>,
    /// The aerodynamic and propulsive actions `(X, Y, Z, L, M, N)` (N, N m,
    /// body axes at G, (2.35)) of the model alone.
    pub actions: Vec<NodeId>,
    /// Their Jacobian, row-major 6 x 14, columns [`ACTION_ARGUMENTS`].
    pub actions_jacobian: Vec<NodeId>,
    /// The diagonal blocks of `M` by which `A`, `B` were solved (state
    /// indices), in the order solved.
    pub blocks: Vec<Vec<usize>>,
    /// The model's own bounds ([`ModelChecks::traced_domain`]).
    pub domain: Vec<DomainBound>,
    /// Conditions the generic code assumed while traced.
    pub assumptions: Vec<Assumption>,
    /// The trim kernels (`NAME_trim_level`, `NAME_trim_turn`); `Err` with
    /// the reason when tracing the trim equations recorded an assumption (a
    /// branch on the sample, which a kernel would have no domain function
    /// to check).
    pub trim: std::result::Result<TracedTrim, String>,
    /// The mass properties traced (kg, kg m^2).
    pub mass: MassProperties,
    /// The gravity traced (m/s^2).
    pub g: f64,
}

/// The traced trim equations of one aircraft (their own graph): the level
/// kernel `(alpha, de, dT; V, gamma, rho)` and the reduced coordinated
/// turn `(alpha, beta, dT, de, da, dr; V, gamma, rho, psi')` of
/// [`crate::analysis::trim::kernels`], each with its Jacobian in the
/// unknowns (row-major).
#[derive(Debug, Clone)]
pub struct TracedTrim {
    /// The expression graph of both kernels.
    pub graph: Graph,
    /// The argument each symbol index stands for ([`Argument::Z`],
    /// [`Argument::P`]).
    pub arguments: Vec<Argument>,
    /// The level equations (3).
    pub level: Vec<NodeId>,
    /// Their Jacobian, row-major 3 x 3.
    pub level_jacobian: Vec<NodeId>,
    /// The turn equations (6).
    pub turn: Vec<NodeId>,
    /// Their Jacobian, row-major 6 x 6.
    pub turn_jacobian: Vec<NodeId>,
}

/// Sample points of the trim trace (only recorded assumptions depend on
/// them).
const SAMPLE_LEVEL: ([f64; 3], [f64; 3]) = ([0.05, 0.01, 0.5], [50.0, 0.0, 1.1]);
const SAMPLE_TURN: ([f64; 6], [f64; 4]) =
    ([0.05, 0.01, 0.5, 0.01, 0.0, 0.0], [50.0, 0.0, 1.1, 0.1]);

/// `N` symbols `prefix_name` of the trace `t` at their samples, recorded in
/// `arguments` as `arg(i)`.
fn symbols<const N: usize>(
    t: &Trace,
    arguments: &mut Vec<Argument>,
    prefix: &str,
    names: &[&str; N],
    samples: &[f64; N],
    arg: fn(usize) -> Argument,
) -> [Sym; N] {
    std::array::from_fn(|i| {
        arguments.push(arg(i));
        t.symbol(&format!("{prefix}_{}", names[i]), samples[i])
    })
}

/// The Jacobian `df/dz` of the nodes `f` in the symbols `z`, row-major
/// (`f.len()` x `z.len()`), by the chain rule on the graph: one column (one
/// memo) per symbol, in the order of `z`.
fn jacobian_rows(gr: &mut Graph, f: &[NodeId], z: &[NodeId]) -> Vec<NodeId> {
    let cols: Vec<Vec<NodeId>> = z
        .iter()
        .map(|v| {
            let mut memo = HashMap::new();
            f.iter().map(|r| gr.diff(*r, *v, &mut memo)).collect()
        })
        .collect();
    let n = z.len();
    (0..f.len() * n).map(|q| cols[q % n][q / n]).collect()
}

/// Trace the trim kernels of the aircraft (mass properties `mass`, gravity
/// `g`, model `aero`): the generic trim equations
/// ([`crate::analysis::trim::kernels::level_equations`],
/// [`crate::analysis::trim::kernels::turn_equations`]) on the symbolic
/// scalar, and their Jacobians by the chain rule on the graph.
///
/// `Err` with the reason when the trace recorded an assumption, or a trace
/// is already active on this thread.
pub fn trace_trim<A: AeroModel>(
    mass: &MassProperties,
    g: f64,
    aero: &A,
) -> std::result::Result<TracedTrim, String> {
    use crate::analysis::trim::kernels::{
        level_equations, turn_equations, LEVEL_PARAMETERS, LEVEL_UNKNOWNS, TURN_PARAMETERS,
        TURN_UNKNOWNS,
    };
    let t = Trace::new().ok_or("a symbolic trace is already active on this thread")?;
    let mut arguments = Vec::new();
    let (zl, pl) = (
        symbols(
            &t,
            &mut arguments,
            "level",
            &LEVEL_UNKNOWNS,
            &SAMPLE_LEVEL.0,
            Argument::Z,
        ),
        symbols(
            &t,
            &mut arguments,
            "level",
            &LEVEL_PARAMETERS,
            &SAMPLE_LEVEL.1,
            Argument::P,
        ),
    );
    let (zt, pt) = (
        symbols(
            &t,
            &mut arguments,
            "turn",
            &TURN_UNKNOWNS,
            &SAMPLE_TURN.0,
            Argument::Z,
        ),
        symbols(
            &t,
            &mut arguments,
            "turn",
            &TURN_PARAMETERS,
            &SAMPLE_TURN.1,
            Argument::P,
        ),
    );
    let fl = level_equations(mass, g, aero, &zl, &pl).map_err(|e| e.to_string())?;
    let ft = turn_equations(mass, g, aero, &zt, &pt).map_err(|e| e.to_string())?;
    let ids = |v: &[Sym]| v.iter().map(|s| s.id()).collect::<Vec<NodeId>>();
    let (level, turn) = (ids(&fl), ids(&ft));
    let (level_jacobian, turn_jacobian) = t.with_graph(|gr| {
        (
            jacobian_rows(gr, &level, &ids(&zl)),
            jacobian_rows(gr, &turn, &ids(&zt)),
        )
    });
    let graph = t.finish();
    if let Some(c) = graph.conditions().first() {
        return Err(format!(
            "the trim equations assumed {} {} {} while traced",
            graph.infix(c.lhs),
            c.op.symbol(),
            graph.infix(c.rhs)
        ));
    }
    Ok(TracedTrim {
        graph,
        arguments,
        level,
        level_jacobian,
        turn,
        turn_jacobian,
    })
}

/// The columns of the actions' Jacobian: what the aerodynamic model sees
/// (`AirData`): `v = (U, V, W)`, `omega = (p, q, r)`, `v' = (U', V', W')`,
/// the inputs and the density.
pub const ACTION_ARGUMENTS: [&str; 14] = [
    "U", "V", "W", "p", "q", "r", "U_dot", "V_dot", "W_dot", "dT", "de", "da", "dr", "rho",
];

/// The sample point of the trace: a plausible flight state (only the
/// recorded assumptions depend on it; the formulas do not, as every branch
/// of the model is a selection).
const SAMPLE_X: [f64; NX] = [50.0, 1.0, 3.0, 0.01, 0.02, 0.03, 0.1, 0.05, 0.0];
const SAMPLE_U: [f64; NU] = [0.5, 0.01, 0.0, 0.0];
const SAMPLE_RHO: f64 = 1.1;

/// Trace the rigid aircraft of mass properties `mass`, gravity `g` (m/s^2)
/// and aerodynamic model `aero`: the residual (2.36a-i) with `rho` a
/// symbol, its Jacobians (2.42), `A` and `B` (2.103), and the domain.
///
/// [`Error::InvalidParameter`] when a trace is already active on this
/// thread, or the mass properties are not physical.
pub fn trace_aircraft<A: AeroModel + ModelChecks>(
    mass: &MassProperties,
    g: f64,
    aero: &A,
) -> Result<TracedModel> {
    mass.validate()?;
    if let Some(why) = aero.untraceable() {
        return Err(Error::InvalidParameter {
            field: "codegen".into(),
            reason: format!("the aircraft's model cannot be traced: {why}"),
        });
    }
    if !(g.is_finite() && g > 0.0) {
        return Err(Error::InvalidParameter {
            field: "g".into(),
            reason: format!("must be positive and finite, got {g}"),
        });
    }
    let t = Trace::new().ok_or_else(|| Error::InvalidParameter {
        field: "codegen".into(),
        reason: "a symbolic trace is already active on this thread".into(),
    })?;
    let mut arguments = Vec::new();
    let mut sym = |name: String, sample: f64, arg: Argument| {
        arguments.push(arg);
        t.symbol(&name, sample)
    };
    let xd: StateVector<Sym> = StateVector::from_fn(|i, _| {
        sym(format!("{}_dot", state::NAMES[i]), 0.0, Argument::Xdot(i))
    });
    let x: StateVector<Sym> =
        StateVector::from_fn(|i, _| sym(state::NAMES[i].to_string(), SAMPLE_X[i], Argument::X(i)));
    let u: InputVector<Sym> =
        InputVector::from_fn(|i, _| sym(input::NAMES[i].to_string(), SAMPLE_U[i], Argument::U(i)));
    let rho = sym("rho".into(), SAMPLE_RHO, Argument::Rho);
    let j = mass.inertia().map(lift::<Sym>);
    let f = residual_with(
        lift(mass.m),
        &j,
        lift(mass.m * g),
        Ambient::density(rho),
        |air| aero.actions(air),
        &xd,
        &x,
        &u,
    );
    let air = AirData::new(
        Vector3::new(x[state::U], x[state::V], x[state::W]),
        Vector3::new(x[state::P], x[state::Q], x[state::R]),
        Vector3::new(xd[state::U], xd[state::V], xd[state::W]),
        u,
        Ambient::density(rho),
    );
    let bounds = aero.traced_domain(&air);
    let act = aero.actions(&air);
    let actions: Vec<NodeId> = act
        .force
        .iter()
        .chain(act.moment.iter())
        .map(|s| s.id())
        .collect();
    let action_vars: Vec<NodeId> = (0..6)
        .map(|i| x[i].id())
        .chain((0..3).map(|i| xd[i].id()))
        .chain(u.iter().map(|s| s.id()))
        .chain(std::iter::once(rho.id()))
        .collect();
    let residual: Vec<NodeId> = f.iter().map(|s| s.id()).collect();
    let vars: Vec<NodeId> = xd
        .iter()
        .chain(x.iter())
        .chain(u.iter())
        .map(|s| s.id())
        .collect();
    let (m, k, uu, a, b, blocks, actions_jacobian) = t.with_graph(|gr| {
        // dF/d(x', x, u), row-major 9 x 22
        let nv = vars.len();
        let jac = jacobian_rows(gr, &residual, &vars);
        let entry = |c: usize, r: usize| jac[r * nv + c];
        let m: Vec<NodeId> = (0..NX * NX).map(|i| entry(i % NX, i / NX)).collect();
        let k: Vec<NodeId> = (0..NX * NX).map(|i| entry(NX + i % NX, i / NX)).collect();
        let uu: Vec<NodeId> = (0..NX * NU)
            .map(|i| {
                let d = entry(2 * NX + i % NU, i / NU);
                gr.neg(d)
            })
            .collect();
        let (a, b, blocks) = blocks::state_space(gr, &m, &k, &uu);
        let aj = jacobian_rows(gr, &actions, &action_vars);
        (m, k, uu, a, b, blocks, aj)
    });
    let domain = bounds
        .into_iter()
        .map(|b| DomainBound {
            description: b.description,
            quantity: b.quantity.id(),
            lower: b.lower,
            upper: b.upper,
        })
        .collect();
    let graph = t.finish();
    let assumptions = graph
        .conditions()
        .iter()
        .map(|c| Assumption {
            lhs: c.lhs,
            op: c.op,
            rhs: c.rhs,
            text: format!(
                "{} {} {}",
                graph.infix(c.lhs),
                c.op.symbol(),
                graph.infix(c.rhs)
            ),
        })
        .collect();
    // every symbol of the graph is an argument (a model cannot add its own)
    debug_assert!(graph.names().len() == arguments.len());
    debug_assert!(!matches!(graph.node(residual[0]), Node::NonFinite(_)));
    let trim = trace_trim(mass, g, aero);
    Ok(TracedModel {
        graph,
        arguments,
        residual,
        m,
        k,
        u: uu,
        a,
        b,
        actions,
        actions_jacobian,
        blocks,
        domain,
        assumptions,
        trim,
        mass: *mass,
        g,
    })
}
