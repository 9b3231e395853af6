//! Symbolic linearization: the crate's generic residual (2.36), run on the
//! tracing scalar [`crate::model::symbolic::Sym`] with every parameter a
//! symbol, differentiated on its graph, and printed as formulas.
//!
//! * [`derive()`]: the full dimensional `M`, `K`, `U` (2.38)-(2.64) at a
//!   general reference (`U0, V0, W0, p0, q0, r0, phi0, theta0, psi0` all
//!   free) with the chessboard derivatives of (2.88), or the chapter's
//!   longitudinal and lateral-directional forms (2.101), (2.108) at the
//!   reference (2.92) (`V0 = p0 = r0 = phi0 = 0`), scaled as
//!   [`crate::analysis::chapter`] scales the numbers.
//! * [`normal`]: the exact normal form (rational functions with exact
//!   rational coefficients, reduced modulo `sin^2 + cos^2 = 1` and
//!   `Vref^2 = U0^2 + V0^2 + W0^2`) that decides equality.
//! * [`mod@print`]: the formulas rewritten into the chapter's groups `m1, c1,
//!   b1, Jx1, Jy1, Jz1, Jxz1` (2.105), (2.112) and printed as text, LaTeX
//!   or JSON.
//!
//! **How the derivatives are taken.** By differentiating the graph
//! ([`crate::model::symbolic::Graph::diff`]): the trace of one residual
//! evaluation is a graph whose shared subexpressions are stored once, and
//! the chain rule on it (each node once per variable, results shared)
//! gives the derivative graphs directly, simplified as they are built.
//! Dual numbers over the symbolic scalar would carry 22 derivative
//! graphs through every operation of the model, most of them zero, and
//! need a second scalar type; the graph is already there.
//!
//! The physics is the crate's: [`crate::model::equations::residual_with`]
//! with the model of [`crate::aero::stability_derivatives::LinearAero`]
//! (its parameters symbols) and the reference coefficients of
//! [`crate::aero::stability_derivatives::reference_coefficients_of`].

pub mod errata;
pub mod normal;
pub mod print;
pub mod state_space;

use crate::aero::stability_derivatives::{
    reference_coefficients_of, DerivativeTable, Geometry, LinearAero, N_ARGUMENTS, N_COEFFICIENTS,
};
use crate::analysis::chapter::{
    LAT_COLS, LAT_IN, LAT_INPUTS, LAT_ROWS, LAT_STATES, LON_COLS, LON_IN, LON_INPUTS, LON_ROWS,
    LON_STATES,
};
use crate::model::aerodynamics::Ambient;
use crate::model::equations::{input, residual_with, row, state, N_STATES};
use crate::model::kinematics::euler_rates;
use crate::model::rigid_body::inertia_tensor;
use crate::model::symbolic::{Graph, NodeId, Sym, Trace};
use nalgebra::{SVector, Vector3};
use num_dual::DualNum;
use std::collections::HashMap;

/// Which matrices to derive.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Form {
    /// The chapter's longitudinal form (2.101) at the reference (2.92).
    Longitudinal,
    /// The chapter's lateral-directional form (2.108) at (2.92).
    Lateral,
    /// The dimensional 9-state `M`, `K`, `U` at a general reference.
    Full,
}

impl Form {
    /// Every form, in order.
    pub const ALL: [Form; 3] = [Form::Longitudinal, Form::Lateral, Form::Full];

    /// The form's name on the command line and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Form::Longitudinal => "longitudinal",
            Form::Lateral => "lateral",
            Form::Full => "full",
        }
    }
}

/// The reference symbols (2.37), in the state order: `U0 V0 W0 p0 q0 r0
/// phi0 theta0 psi0`.
pub const REFERENCE_NAMES: [&str; N_STATES] =
    ["U0", "V0", "W0", "p0", "q0", "r0", "phi0", "theta0", "psi0"];

/// The parameter symbols other than the derivatives and the reference:
/// mass (kg), wing area (m^2), span and chord (m), density (kg/m^3),
/// gravity (m/s^2), the inertias (kg m^2) and the reference speed (m/s).
pub const PARAMETER_NAMES: [&str; 11] = [
    "m", "S", "b", "c", "rho", "g", "Jx", "Jy", "Jz", "Jxz", "Vref",
];

/// A derivation: the graph and the entries of `M`, `K`, `U` as its nodes
/// (in base symbols, before the groups), with the rows, states and inputs.
#[derive(Debug, Clone)]
pub struct Derivation {
    /// The form derived.
    pub form: Form,
    /// The graph holding every formula.
    pub graph: Graph,
    /// Row (equation) names.
    pub rows: Vec<&'static str>,
    /// State (column) names.
    pub states: Vec<&'static str>,
    /// Input names.
    pub inputs: Vec<&'static str>,
    /// `M`, row-major (`rows x states`).
    pub m: Vec<Vec<NodeId>>,
    /// `K`, row-major.
    pub k: Vec<Vec<NodeId>>,
    /// `U`, row-major (`rows x inputs`).
    pub u: Vec<Vec<NodeId>>,
}

/// Sample values of the symbols (used only where the generic code branches
/// on a value, and recorded as conditions): a plausible aircraft at a
/// reference with every component non-zero, `Vref = |v0|`.
fn sample(name: &str) -> f64 {
    match name {
        "m" => 1247.0,
        "S" => 17.1,
        "b" => 10.2,
        "c" => 1.74,
        "rho" => 1.112,
        "g" => 9.80665,
        "Jx" => 1420.0,
        "Jy" => 4067.0,
        "Jz" => 4786.0,
        "Jxz" => 65.0,
        "U0" => 52.0,
        "V0" => 1.5,
        "W0" => 3.2,
        "Vref" => (52.0f64 * 52.0 + 1.5 * 1.5 + 3.2 * 3.2).sqrt(),
        "p0" => 0.013,
        "q0" => 0.021,
        "r0" => -0.017,
        "phi0" => 0.07,
        "theta0" => 0.05,
        "psi0" => 0.3,
        // derivatives: distinct values of typical sizes
        _ => {
            let h = name
                .bytes()
                .fold(7u32, |h, b| h.wrapping_mul(31).wrapping_add(b as u32));
            -0.5 + (h % 1000) as f64 / 1000.0
        }
    }
}

/// The full residual (2.36) traced with symbolic parameters at a symbolic
/// state: returns the residual rows and the variables `(x', x, u)` as
/// symbol nodes. Derivatives off the chessboard of (2.88) are zero.
fn trace_residual(t: &Trace) -> (Vec<Sym>, [Vec<Sym>; 3], Vec<Sym>) {
    let s = |n: &str| t.symbol(n, sample(n));
    let (m, area, b, c, rho, g) = (s("m"), s("S"), s("b"), s("c"), s("rho"), s("g"));
    let j = inertia_tensor(s("Jx"), s("Jy"), s("Jz"), s("Jxz"));
    let vref = s("Vref");
    let r: Vec<Sym> = REFERENCE_NAMES.iter().map(|n| s(n)).collect();
    let zero = t.constant(0.0);
    let mut table = DerivativeTable {
        values: nalgebra::SMatrix::<Sym, N_COEFFICIENTS, N_ARGUMENTS>::from_element(zero),
    };
    for i in 0..N_COEFFICIENTS {
        for k in 0..N_ARGUMENTS {
            if DerivativeTable::chessboard_allows(i, k) {
                table.values[(i, k)] = s(&DerivativeTable::name_of(i, k));
            }
        }
    }
    let v0 = Vector3::new(r[0], r[1], r[2]);
    let omega0 = Vector3::new(r[3], r[4], r[5]);
    let e0 = Vector3::new(r[6], r[7], r[8]);
    let geometry = Geometry { s: area, b, c };
    let qbar_s = rho * vref * vref * area * 0.5;
    let d = geometry.d();
    let inv_qs = qbar_s.recip();
    let inv_dqs = Vector3::new(
        (d[0] * qbar_s).recip(),
        (d[1] * qbar_s).recip(),
        (d[2] * qbar_s).recip(),
    );
    let (cf0, cm0) = reference_coefficients_of(m, &j, m * g, &v0, &omega0, &e0, inv_qs, &inv_dqs);
    let aero = LinearAero {
        geometry,
        table,
        v0,
        omega0,
        vref,
        qbar_s,
        cf0,
        cm0,
    };
    let xd: Vec<Sym> = state::NAMES
        .iter()
        .map(|n| t.symbol(&format!("{n}'"), 0.0))
        .collect();
    let x: Vec<Sym> = state::NAMES
        .iter()
        .zip(r.iter())
        .map(|(n, r0)| t.symbol(n, r0.sample()))
        .collect();
    let u: Vec<Sym> = input::NAMES.iter().map(|n| t.symbol(n, 0.0)).collect();
    let f = residual_with(
        m,
        &j,
        m * g,
        Ambient::density(rho),
        |air| aero.actions_of(air),
        &SVector::<Sym, N_STATES>::from_column_slice(&xd),
        &SVector::<Sym, N_STATES>::from_column_slice(&x),
        &SVector::<Sym, 4>::from_column_slice(&u),
    );
    // the reference's state derivative: v0' = omega0' = 0, e0' = S321(e0)^-1
    // omega0 (2.3); valid where cos(theta0) != 0 (recorded)
    let ed0 = euler_rates(&e0, &omega0).unwrap_or_else(|_| Vector3::from_element(zero));
    let mut xd0 = vec![zero; N_STATES];
    for k in 0..3 {
        xd0[state::PHI + k] = ed0[k];
    }
    (f.iter().copied().collect(), [xd, x, u], xd0)
}

/// Derive the matrices of `form` from the traced residual.
///
/// # Panics
///
/// When the calling thread holds a [`Trace`] of its own (a derivation
/// needs the thread's trace for itself).
pub fn derive(form: Form) -> Derivation {
    let t = Trace::new().unwrap_or_else(|| {
        // a trace left active on this thread by a caller: the derivation
        // needs its own
        panic!("flightlin::analysis::symbolic::derive: a Trace is already active on this thread")
    });
    let (f, vars, xd0) = trace_residual(&t);
    let mut g = t.finish();
    let [xd, x, u] = vars;
    // d F / d var for every row, one memo per variable
    let jac = |g: &mut Graph, vars: &[Sym]| -> Vec<Vec<NodeId>> {
        let mut cols: Vec<Vec<NodeId>> = Vec::new();
        for v in vars {
            let mut memo = HashMap::new();
            cols.push(
                f.iter()
                    .map(|fi| g.diff(fi.id(), v.id(), &mut memo))
                    .collect(),
            );
        }
        // transpose to rows
        (0..f.len())
            .map(|i| cols.iter().map(|c| c[i]).collect())
            .collect()
    };
    let dm = jac(&mut g, &xd);
    let dk = jac(&mut g, &x);
    let du = jac(&mut g, &u);
    // the reference: x = x0, x' = 0, u = 0 (and (2.92) for the chapter's forms)
    let mut map: HashMap<u32, NodeId> = HashMap::new();
    let sym_index = |g: &Graph, id: NodeId| match g.node(id) {
        crate::model::symbolic::Node::Symbol(k) => *k,
        _ => unreachable!("a traced variable is a symbol"),
    };
    for (k, v) in x.iter().enumerate() {
        let r0 = g.symbol(REFERENCE_NAMES[k]);
        map.insert(sym_index(&g, v.id()), r0);
    }
    for (v, v0) in xd.iter().zip(xd0.iter()) {
        map.insert(sym_index(&g, v.id()), v0.id());
    }
    for v in u.iter() {
        map.insert(sym_index(&g, v.id()), crate::model::symbolic::graph::ZERO);
    }
    // then, for the chapter's forms, the reference (2.92)
    let mut map92: HashMap<u32, NodeId> = HashMap::new();
    if form != Form::Full {
        for n in ["V0", "p0", "r0", "phi0"] {
            let id = g.symbol(n);
            map92.insert(sym_index(&g, id), crate::model::symbolic::graph::ZERO);
        }
    }
    let mut memo = HashMap::new();
    let mut memo92 = HashMap::new();
    let mut at_ref = |g: &mut Graph, m: &[Vec<NodeId>]| -> Vec<Vec<NodeId>> {
        m.iter()
            .map(|r| {
                r.iter()
                    .map(|e| {
                        let e = g.substitute(*e, &map, &mut memo);
                        g.substitute(e, &map92, &mut memo92)
                    })
                    .collect()
            })
            .collect()
    };
    let m_full = at_ref(&mut g, &dm);
    let k_full = at_ref(&mut g, &dk);
    let u_full: Vec<Vec<NodeId>> = at_ref(&mut g, &du)
        .into_iter()
        .map(|r| r.into_iter().map(|e| g.neg(e)).collect())
        .collect();
    match form {
        Form::Full => Derivation {
            form,
            graph: g,
            rows: row::NAMES.to_vec(),
            states: state::NAMES.to_vec(),
            inputs: input::NAMES.to_vec(),
            m: m_full,
            k: k_full,
            u: u_full,
        },
        Form::Longitudinal => project(
            form,
            g,
            (&m_full, &k_full, &u_full),
            &LON_ROWS,
            &LON_COLS,
            &LON_IN,
            LON_STATES.to_vec(),
            LON_INPUTS.to_vec(),
        ),
        Form::Lateral => project(
            form,
            g,
            (&m_full, &k_full, &u_full),
            &LAT_ROWS,
            &LAT_COLS,
            &LAT_IN,
            LAT_STATES.to_vec(),
            LAT_INPUTS.to_vec(),
        ),
    }
}

type Mats<'a> = (&'a [Vec<NodeId>], &'a [Vec<NodeId>], &'a [Vec<NodeId>]);

/// The chapter's projection and scaling ([`crate::analysis::chapter`]):
/// force rows divided by `1/2 rho Vref^2 S`, the pitching row by `1/2 rho
/// Vref^2 S c`, the rolling and yawing rows by `1/2 rho Vref^2 S b`, the
/// velocity columns multiplied by `Vref`.
#[allow(clippy::too_many_arguments)]
fn project(
    form: Form,
    mut g: Graph,
    (m, k, u): Mats<'_>,
    rows: &[usize],
    cols: &[usize],
    ins: &[usize],
    states: Vec<&'static str>,
    inputs: Vec<&'static str>,
) -> Derivation {
    let rho = g.symbol("rho");
    let vref = g.symbol("Vref");
    let area = g.symbol("S");
    let b = g.symbol("b");
    let c = g.symbol("c");
    let half = g.constant(num_rational::BigRational::new(1.into(), 2.into()));
    let v2 = g.pow(vref, 2);
    let q = g.mul(rho, v2);
    let q = g.mul(q, area);
    let qs = g.mul(half, q);
    let qsb = g.mul(qs, b);
    let qsc = g.mul(qs, c);
    let row_div = |i: usize| match i {
        row::X | row::Y | row::Z => Some(qs),
        row::L | row::N => Some(qsb),
        row::M => Some(qsc),
        _ => None,
    };
    let col_mul = |j: usize| match j {
        state::U | state::V | state::W => Some(vref),
        _ => None,
    };
    let scale = |g: &mut Graph, e: NodeId, i: usize, j: Option<usize>| {
        let mut e = e;
        if let Some(f) = j.and_then(col_mul) {
            e = g.mul(e, f);
        }
        if let Some(d) = row_div(i) {
            e = g.div(e, d);
        }
        e
    };
    let mm = rows
        .iter()
        .map(|&i| {
            cols.iter()
                .map(|&j| scale(&mut g, m[i][j], i, Some(j)))
                .collect()
        })
        .collect();
    let kk = rows
        .iter()
        .map(|&i| {
            cols.iter()
                .map(|&j| scale(&mut g, k[i][j], i, Some(j)))
                .collect()
        })
        .collect();
    let uu = rows
        .iter()
        .map(|&i| {
            ins.iter()
                .map(|&j| scale(&mut g, u[i][j], i, None))
                .collect()
        })
        .collect();
    Derivation {
        form,
        graph: g,
        rows: rows.iter().map(|&i| row::NAMES[i]).collect(),
        states,
        inputs,
        m: mm,
        k: kk,
        u: uu,
    }
}

impl Derivation {
    /// The value of every entry of `(M, K, U)` with the symbols' values
    /// from `value` (by name; a name it does not know is NaN).
    pub fn eval(&self, value: &dyn Fn(&str) -> Option<f64>) -> [Vec<Vec<f64>>; 3] {
        let names = self.graph.names();
        let v = |k: u32| value(&names[k as usize]).unwrap_or(f64::NAN);
        let ev = |m: &Vec<Vec<NodeId>>| {
            m.iter()
                .map(|r| self.graph.eval_many(r, &v))
                .collect::<Vec<Vec<f64>>>()
        };
        [ev(&self.m), ev(&self.k), ev(&self.u)]
    }

    /// The conditions the generic code recorded while tracing (a branch on
    /// a value), as text in the symbols.
    pub fn recorded_conditions(&self) -> Vec<String> {
        self.graph
            .conditions()
            .iter()
            .map(|c| {
                format!(
                    "{} {} {}",
                    self.graph.infix(c.lhs),
                    c.op.symbol(),
                    self.graph.infix(c.rhs)
                )
            })
            .collect()
    }
}
