//! Table lookups as code a tracer records (the generated code of issue 19
//! needs every segment of every table, not the sample's): the residual of
//! `aircraft/tables.toml` traced with `Sym` at one sample point evaluates,
//! and its graph derivatives differentiate, to the f64 residual and the
//! dual-number Jacobians on every segment of every table, exactly on the
//! breakpoints and outside both ends, for both out-of-range policies; each
//! table traced alone does the same; and the numeric scalars compute the
//! tables bit for bit as the branch on `.re()` that the selections replaced.

use flightlin::aero::buildup::{
    BuildUp, NonlinearAircraft, OutOfRangePolicy, Table, Table1, Table2, Variable, N_VARIABLES,
};
use flightlin::analysis::linearize::jacobians;
use flightlin::io::aircraft_file::buildup::load;
use flightlin::model::aerodynamics::{AirData, Ambient};
use flightlin::model::equations::{residual, InputVector, StateVector, N_STATES};
use flightlin::model::jet::Jet64;
use flightlin::model::scalar::{lift, Scalar};
use flightlin::model::symbolic::{Graph, NodeId, Sym, Trace};
use nalgebra::{SMatrix, SVector, Vector3};
use num_dual::{Derivative, Dual64, DualSVec64};
use std::collections::HashMap;

const TABLES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/aircraft/tables.toml");

/// Air density of the traced residual (kg/m^3), about the ISA at 1000 m.
const RHO: f64 = 1.1116;

/// Symbols of the traced residual: `x'` (9), `x` (9), `u` (4), in this
/// order (so a symbol's index in the graph is its index in a point).
const N_SYMBOLS: usize = 2 * N_STATES + 4;
const X0: usize = N_STATES;
const U0: usize = 2 * N_STATES;

fn aircraft() -> NonlinearAircraft<BuildUp> {
    load(TABLES).unwrap()
}

/// A small deterministic generator (splitmix64).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `[lo, hi)`.
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next() >> 11) as f64 / (1u64 << 53) as f64)
    }

    /// Uniform in `lo..=hi`.
    fn int(&mut self, lo: usize, hi: usize) -> usize {
        lo + (self.next() % (hi - lo + 1) as u64) as usize
    }
}

/// Every table of the model, in the order of the coefficients.
fn tables(bu: &BuildUp) -> Vec<&Table> {
    [
        &bu.lift,
        &bu.drag.extra,
        &bu.side,
        &bu.roll,
        &bu.pitch,
        &bu.yaw,
    ]
    .into_iter()
    .flat_map(|c| c.terms().iter().filter_map(|t| t.table.as_ref()))
    .collect()
}

/// The axes of a table: each argument with its breakpoints.
fn axes(t: &Table) -> Vec<(Variable, &[f64])> {
    match t {
        Table::One(t) => vec![(t.arg, &t.x[..])],
        Table::Two(t) => vec![(t.args[0], &t.x[..]), (t.args[1], &t.y[..])],
    }
}

/// Values of an argument that visit every part of an axis: each breakpoint
/// exactly, the middle of each segment, and beyond both ends.
fn visits(bp: &[f64]) -> Vec<f64> {
    let n = bp.len();
    let span = bp[n - 1] - bp[0];
    let mut v = bp.to_vec();
    v.extend(bp.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    v.push(bp[0] - 0.25 * span);
    v.push(bp[n - 1] + 0.25 * span);
    v
}

/// Where an argument value lies on an axis: `2k` on breakpoint `k`, `2k+1`
/// strictly inside segment `k` (`-1` below the first breakpoint, `2n-1`
/// above the last).
fn region(bp: &[f64], a: f64) -> i64 {
    if let Some(k) = bp.iter().position(|&b| b == a) {
        return 2 * k as i64;
    }
    let k = bp.partition_point(|&b| b < a) as i64;
    2 * k - 1
}

/// The model's `alpha` and `beta` of a body velocity `(U, V, W)`, as the
/// f64 code computes them and as a graph traced from the same code
/// evaluates them (a small graph of its own, so that a search for a
/// velocity on a breakpoint does not evaluate the whole residual).
struct Angles<'a> {
    bu: &'a BuildUp,
    graph: Graph,
    roots: [NodeId; 2],
}

impl<'a> Angles<'a> {
    fn new(bu: &'a BuildUp) -> Self {
        let t = Trace::new().unwrap();
        let (u, v, w) = (t.symbol("U", 50.0), t.symbol("V", 1.0), t.symbol("W", 2.0));
        let zero = Vector3::new(lift::<Sym>(0.0), lift(0.0), lift(0.0));
        let air = AirData::new(
            Vector3::new(u, v, w),
            zero,
            zero,
            SVector::from_element(lift(0.0)),
            Ambient::density(lift(RHO)),
        );
        let st = bu.state(&air);
        let roots = [
            st.values[Variable::Alpha.index()].id(),
            st.values[Variable::Beta.index()].id(),
        ];
        Angles {
            bu,
            graph: t.finish(),
            roots,
        }
    }

    fn numeric(&self, uvw: [f64; 3]) -> [f64; 2] {
        let air = AirData::new(
            Vector3::from(uvw),
            Vector3::zeros(),
            Vector3::zeros(),
            SVector::zeros(),
            Ambient::density(RHO),
        );
        let st = self.bu.state(&air);
        [
            st.values[Variable::Alpha.index()],
            st.values[Variable::Beta.index()],
        ]
    }

    fn traced(&self, uvw: [f64; 3]) -> [f64; 2] {
        let r = self.graph.eval_many(&self.roots, &|k: u32| uvw[k as usize]);
        [r[0], r[1]]
    }

    /// Both computations give `target` for angle `k` (0 alpha, 1 beta).
    fn exact(&self, uvw: [f64; 3], k: usize, target: f64) -> bool {
        self.numeric(uvw)[k] == target && self.traced(uvw)[k] == target
    }

    /// A body velocity of airspeed about `va` (m/s) with these angles (rad),
    /// `alpha` (`exact[0]`) and `beta` (`exact[1]`) exactly so in both
    /// computations: the components are moved by a few ulps until they
    /// are, at slightly different airspeeds if need be.
    fn place(&self, va: f64, alpha: f64, beta: f64, exact: [bool; 2]) -> [f64; 3] {
        let (sa, ca) = alpha.sin_cos();
        let (sb, cb) = beta.sin_cos();
        'speeds: for m in 0..400 {
            let va = va * (1.0 + 1e-5 * m as f64);
            let mut uvw = [va * ca * cb, va * sb, va * sa * cb];
            // alpha depends on (U, W) only: W first, then V for beta
            for (k, c, target) in [(0, 2, alpha), (1, 1, beta)] {
                if exact[k] {
                    match nudge(uvw, c, |p| self.exact(p, k, target)) {
                        Some(p) => uvw = p,
                        None => continue 'speeds,
                    }
                }
            }
            return uvw;
        }
        panic!("no velocity near {va} m/s with alpha = {alpha}, beta = {beta} exactly");
    }
}

/// `p` with component `c` moved by up to 16 ulps either way, the first
/// that satisfies `good`.
fn nudge(p: [f64; 3], c: usize, good: impl Fn([f64; 3]) -> bool) -> Option<[f64; 3]> {
    for d in 0..=16i64 {
        for s in [d, -d] {
            let mut q = p;
            q[c] = f64::from_bits((p[c].to_bits() as i64 + s) as u64);
            if good(q) {
                return Some(q);
            }
        }
    }
    None
}

/// The residual traced at one sample point, with its derivatives with
/// respect to every symbol.
struct Traced {
    graph: Graph,
    /// The 9 residual rows, then `d row / d symbol` row by row.
    roots: Vec<NodeId>,
}

fn split(p: &[f64; N_SYMBOLS]) -> (StateVector<f64>, StateVector<f64>, InputVector<f64>) {
    (
        StateVector::from_fn(|i, _| p[i]),
        StateVector::from_fn(|i, _| p[X0 + i]),
        InputVector::from_fn(|i, _| p[U0 + i]),
    )
}

fn trace_residual(ac: &NonlinearAircraft<BuildUp>, sample: &[f64; N_SYMBOLS]) -> Traced {
    let t = Trace::new().unwrap();
    let s: Vec<Sym> = (0..N_SYMBOLS)
        .map(|k| t.symbol(&format!("s{k}"), sample[k]))
        .collect();
    let xdot = StateVector::<Sym>::from_fn(|i, _| s[i]);
    let x = StateVector::<Sym>::from_fn(|i, _| s[X0 + i]);
    let u = InputVector::<Sym>::from_fn(|i, _| s[U0 + i]);
    let f = residual(&ac.at_density(RHO), &xdot, &x, &u);
    // the traced values at the sample are the f64 residual's
    let (xd0, x0, u0) = split(sample);
    let f0 = residual(&ac.at_density(RHO), &xd0, &x0, &u0);
    for i in 0..N_STATES {
        assert!(
            (f[i].sample() - f0[i]).abs() <= 1e-12 * f0.amax(),
            "row {i} at the sample"
        );
    }
    let mut graph = t.finish();
    // no branch of the generic code was decided at the sample
    assert!(
        graph.conditions().is_empty(),
        "the trace relied on {} conditions",
        graph.conditions().len()
    );
    let mut roots: Vec<NodeId> = f.iter().map(|x| x.id()).collect();
    let mut d = vec![vec![NodeId(0); N_SYMBOLS]; N_STATES];
    for (k, sym) in s.iter().enumerate() {
        let mut memo = HashMap::new();
        for (i, row) in d.iter_mut().enumerate() {
            row[k] = graph.diff(f[i].id(), sym.id(), &mut memo);
        }
    }
    roots.extend(d.into_iter().flatten());
    Traced { graph, roots }
}

/// A random point of the whole domain, beyond every table's ends: airspeed
/// 25..90 m/s, alpha -0.35..0.55 rad, beta -0.4..0.4 rad, rates, attitudes,
/// state derivatives, controls beyond their limits.
fn random_point(rng: &mut Rng, angles: &Angles) -> [f64; N_SYMBOLS] {
    let mut p = [0.0; N_SYMBOLS];
    for (k, half) in [3.0, 3.0, 3.0, 1.0, 1.0, 1.0, 0.5, 0.5, 0.5]
        .into_iter()
        .enumerate()
    {
        p[k] = rng.uniform(-half, half);
    }
    for (k, half) in [0.4, 0.4, 0.4, 1.2, 0.6, 3.0].into_iter().enumerate() {
        p[X0 + 3 + k] = rng.uniform(-half, half);
    }
    p[U0] = rng.uniform(0.0, 1.0);
    p[U0 + 1] = rng.uniform(-0.5, 0.5);
    p[U0 + 2] = rng.uniform(-0.4, 0.4);
    p[U0 + 3] = rng.uniform(-0.4, 0.4);
    let va = rng.uniform(25.0, 90.0);
    let uvw = angles.place(
        va,
        rng.uniform(-0.35, 0.55),
        rng.uniform(-0.4, 0.4),
        [false; 2],
    );
    p[X0..X0 + 3].copy_from_slice(&uvw);
    p
}

/// A random point with the given build-up variables set to the given
/// values (exactly, in both the f64 code and the graph, where `exact`).
fn point_with(rng: &mut Rng, angles: &Angles, set: &[(Variable, f64, bool)]) -> [f64; N_SYMBOLS] {
    let mut p = random_point(rng, angles);
    let st = angles.numeric([p[X0], p[X0 + 1], p[X0 + 2]]);
    let (mut alpha, mut beta) = (st[0], st[1]);
    let mut exact = [false; 2];
    let va = (p[X0] * p[X0] + p[X0 + 1] * p[X0 + 1] + p[X0 + 2] * p[X0 + 2]).sqrt();
    for &(v, value, ex) in set {
        match v {
            Variable::Alpha => (alpha, exact[0]) = (value, ex),
            Variable::Beta => (beta, exact[1]) = (value, ex),
            Variable::DT => p[U0] = value,
            Variable::De => p[U0 + 1] = value,
            Variable::Da => p[U0 + 2] = value,
            Variable::Dr => p[U0 + 3] = value,
            _ => panic!("the test places no table argument {}", v.name()),
        }
    }
    let uvw = angles.place(va, alpha, beta, exact);
    p[X0..X0 + 3].copy_from_slice(&uvw);
    p
}

/// The points of the comparison: random ones, and for every table every
/// combination of the visits of its axes (every cell of a 2-D table, each
/// breakpoint exactly, beyond both ends), the other variables random.
fn points(
    ac: &NonlinearAircraft<BuildUp>,
    angles: &Angles,
    rng: &mut Rng,
) -> Vec<[f64; N_SYMBOLS]> {
    let mut out: Vec<[f64; N_SYMBOLS]> = (0..300).map(|_| random_point(rng, angles)).collect();
    // a value within 1e-9 of a breakpoint of any table is that breakpoint,
    // placed exactly (the middle of one table's segment may be another's
    // breakpoint, to rounding: 0.5 * (0.2 + 0.4) is 0.30000000000000004,
    // one ulp above 0.3, where the f64 code's atan2 and the graph's may
    // round to different sides)
    let snap = |v: Variable, a: f64| {
        tables(&ac.aero)
            .into_iter()
            .flat_map(axes)
            .filter(|(w, _)| *w == v)
            .flat_map(|(_, bp)| bp.iter().copied())
            .find(|b| (b - a).abs() <= 1e-9)
            .map_or((a, false), |b| (b, true))
    };
    for t in tables(&ac.aero) {
        let ax = axes(t);
        let lists: Vec<Vec<(Variable, f64, bool)>> = ax
            .iter()
            .map(|(v, bp)| {
                visits(bp)
                    .into_iter()
                    .map(|a| {
                        let (a, exact) = snap(*v, a);
                        (*v, a, exact)
                    })
                    .collect()
            })
            .collect();
        match lists.as_slice() {
            [l] => out.extend(l.iter().map(|s| point_with(rng, angles, &[*s]))),
            [l0, l1] => {
                for s0 in l0 {
                    for s1 in l1 {
                        out.push(point_with(rng, angles, &[*s0, *s1]));
                    }
                }
            }
            _ => unreachable!(),
        }
    }
    out
}

/// The build-up variables of a point, in f64.
fn variables(bu: &BuildUp, p: &[f64; N_SYMBOLS]) -> [f64; N_VARIABLES] {
    let (xd, x, u) = split(p);
    let air = AirData::new(
        Vector3::new(x[0], x[1], x[2]),
        Vector3::new(x[3], x[4], x[5]),
        Vector3::new(xd[0], xd[1], xd[2]),
        u,
        Ambient::density(RHO),
    );
    bu.state(&air).values
}

fn assert_close<const R: usize, const C: usize>(
    what: &str,
    k: usize,
    got: &SMatrix<f64, R, C>,
    want: &SMatrix<f64, R, C>,
) -> f64 {
    let scale = want.amax();
    let err = (got - want).amax();
    assert!(
        err <= 1e-13 * scale,
        "point {k}: {what} differs by {err:e} (largest entry {scale:e})\ngraph {got}\nnumeric {want}"
    );
    err / scale
}

/// The tentpole: one trace of the residual is the residual everywhere.
/// Traced at a sample inside one segment of each table, the graph's values
/// and derivatives match the f64 residual and the dual-number Jacobians
/// (to 1e-13 of the largest entry) at random points and at points on every
/// segment, breakpoint and end of every table; a formula frozen at the
/// sample's segment or policy branch fails this at the first point
/// elsewhere.
#[test]
fn traced_residual_of_the_table_aircraft_is_right_on_every_segment() {
    let ac = aircraft();
    let bu = &ac.aero;
    let angles = Angles::new(bu);
    let mut rng = Rng(19);
    // the sample: near the 55 m/s trim, alpha and de inside a segment
    let mut sample = [0.0; N_SYMBOLS];
    sample[X0..X0 + 3].copy_from_slice(&angles.place(55.0, 0.03, 0.02, [false; 2]));
    sample[X0 + 4] = 0.01;
    sample[X0 + 7] = 0.03;
    sample[U0] = 0.4;
    sample[U0 + 1] = 0.025;
    let traced = trace_residual(&ac, &sample);
    let pts = points(&ac, &angles, &mut rng);
    // both policies are there to be visited beyond the ends
    for p in [OutOfRangePolicy::Clamp, OutOfRangePolicy::Error] {
        assert!(tables(bu).iter().any(|t| t.policy() == p), "{p:?}");
    }

    // the points visit every region of every axis: below, each breakpoint,
    // each segment's inside, above
    for t in tables(bu) {
        for (v, bp) in axes(t) {
            let mut seen = vec![0usize; 2 * bp.len() + 1];
            for p in &pts {
                let a = variables(bu, p)[v.index()];
                seen[(region(bp, a) + 1) as usize] += 1;
            }
            assert!(
                seen.iter().all(|&n| n > 0),
                "table `{}`, {}: regions visited {seen:?}",
                t.name(),
                v.name()
            );
        }
    }

    let ad = ac.at_density(RHO);
    let (mut worst_f, mut worst_j) = (0.0f64, 0.0f64);
    for (k, p) in pts.iter().enumerate() {
        let g = traced
            .graph
            .eval_many(&traced.roots, &|s: u32| p[s as usize]);
        let (xd, x, u) = split(p);
        let f = residual(&ad, &xd, &x, &u);
        let fg = StateVector::from_fn(|i, _| g[i]);
        worst_f = worst_f.max(assert_close("the residual", k, &fg, &f));
        let (m, kk, uu) = jacobians(&ad, &xd, &x, &u);

        let d = |i: usize, s: usize| g[N_STATES + i * N_SYMBOLS + s];
        let mg = SMatrix::<f64, N_STATES, N_STATES>::from_fn(d);
        let kg = SMatrix::<f64, N_STATES, N_STATES>::from_fn(|i, j| d(i, X0 + j));
        let ug = SMatrix::<f64, N_STATES, 4>::from_fn(|i, j| -d(i, U0 + j));
        worst_j = worst_j
            .max(assert_close("M = dF/dx'", k, &mg, &m))
            .max(assert_close("K = dF/dx", k, &kg, &kk))
            .max(assert_close("U = -dF/du", k, &ug, &uu));
    }
    eprintln!(
        "{} points, graph of {} nodes: worst residual {worst_f:e}, worst Jacobian {worst_j:e} (relative to the largest entry)",
        pts.len(),
        traced.graph.len()
    );
}

/// Each table of the file traced alone (all ten variables symbols, the
/// sample in its first cell) gives the f64 table and, by `Graph::diff`, the
/// `Dual64` derivatives on every breakpoint, every segment, beyond both
/// ends and at NaN.
#[test]
fn every_table_traced_alone_is_right_everywhere() {
    let ac = aircraft();
    for table in tables(&ac.aero) {
        let ax = axes(table);
        let t = Trace::new().unwrap();
        let mut sample = [0.1; N_VARIABLES];
        for (v, bp) in &ax {
            sample[v.index()] = 0.5 * (bp[0] + bp[1]);
        }
        let vars: [Sym; N_VARIABLES] =
            std::array::from_fn(|k| t.symbol(Variable::ALL[k].name(), sample[k]));
        let f = table.eval(&vars);
        let syms: Vec<NodeId> = ax.iter().map(|(v, _)| vars[v.index()].id()).collect();
        let mut g = t.finish();
        assert!(g.conditions().is_empty());
        let mut roots = vec![f.id()];
        roots.extend(syms.iter().map(|&s| g.diff(f.id(), s, &mut HashMap::new())));

        let lists: Vec<Vec<f64>> = ax
            .iter()
            .map(|(_, bp)| {
                let mut v = visits(bp);
                v.push(f64::NAN);
                v
            })
            .collect();
        let mut combos: Vec<Vec<f64>> = vec![vec![]];
        for l in &lists {
            combos = combos
                .iter()
                .flat_map(|c| {
                    l.iter().map(move |&a| {
                        let mut c = c.clone();
                        c.push(a);
                        c
                    })
                })
                .collect();
        }
        let mut rows = Vec::new();
        for c in &combos {
            let mut x = sample;
            for ((v, _), &a) in ax.iter().zip(c) {
                x[v.index()] = a;
            }
            let got = g.eval_many(&roots, &|k: u32| x[k as usize]);
            let mut want = vec![table.eval(&x)];
            if c.iter().any(|a| a.is_nan()) {
                // the value only: the graph folds `0 * x` to 0, so its
                // derivatives at a NaN argument may be finite where the
                // duals' `0 * NaN` are not
                assert!(
                    got[0].is_nan() && want[0].is_nan(),
                    "table `{}` at {c:?}",
                    table.name()
                );
                continue;
            }
            for (v, _) in &ax {
                let xd: [Dual64; N_VARIABLES] = std::array::from_fn(|k| {
                    let d = Dual64::from_re(x[k]);
                    if k == v.index() {
                        d.derivative()
                    } else {
                        d
                    }
                });
                want.push(table.eval(&xd).eps);
            }
            rows.push((c.clone(), got, want));
        }
        let scale = |j: usize| {
            rows.iter()
                .map(|r| r.2[j].abs())
                .filter(|a| a.is_finite())
                .fold(0.0f64, f64::max)
        };
        for j in 0..roots.len() {
            let s = scale(j);
            for (c, got, want) in &rows {
                let ok = if want[j].is_nan() {
                    got[j].is_nan()
                } else {
                    (got[j] - want[j]).abs() <= 1e-13 * s
                };
                assert!(
                    ok,
                    "table `{}` at {c:?}: {} graph {} vs numeric {}",
                    table.name(),
                    if j == 0 { "value" } else { "derivative" },
                    got[j],
                    want[j]
                );
            }
        }
    }
}

/// The table code before `Scalar::select` and `Scalar::piecewise`: a branch
/// on the real part for the policy and a binary search for the segment (the
/// reference of the bit-identity test).
mod old {
    use super::*;

    fn segment(x: &[f64], xr: f64) -> usize {
        let k = x.partition_point(|&b| b <= xr);
        k.saturating_sub(1).min(x.len() - 2)
    }

    pub fn eval1<D: Scalar>(t: &Table1, a: D) -> D {
        let (x, y) = (&t.x, &t.values);
        let n = x.len();
        let ar = a.re();
        if t.policy == OutOfRangePolicy::Clamp {
            if ar < x[0] {
                return lift(y[0]);
            }
            if ar > x[n - 1] {
                return lift(y[n - 1]);
            }
        }
        let i = segment(x, ar);
        let slope = (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
        (a - x[i]) * slope + y[i]
    }

    fn coordinate<D: Scalar>(policy: OutOfRangePolicy, bp: &[f64], a: D) -> (usize, D) {
        let n = bp.len();
        let ar = a.re();
        let a = if policy == OutOfRangePolicy::Clamp && ar < bp[0] {
            lift(bp[0])
        } else if policy == OutOfRangePolicy::Clamp && ar > bp[n - 1] {
            lift(bp[n - 1])
        } else {
            a
        };
        let i = segment(bp, a.re());
        (i, (a - bp[i]) * (1.0 / (bp[i + 1] - bp[i])))
    }

    pub fn eval2<D: Scalar>(t: &Table2, a0: D, a1: D) -> D {
        let (i, tx) = coordinate(t.policy, &t.x, a0);
        let (j, ty) = coordinate(t.policy, &t.y, a1);
        let m = t.y.len();
        let f = |ii: usize, jj: usize| t.values[ii * m + jj];
        let one = D::one();
        (one - tx) * (one - ty) * f(i, j)
            + tx * (one - ty) * f(i + 1, j)
            + (one - tx) * ty * f(i, j + 1)
            + tx * ty * f(i + 1, j + 1)
    }
}

/// The bits of a scalar: value and derivative parts (an absent `num-dual`
/// derivative marked apart from a zero one).
trait Bits {
    fn bits(&self) -> Vec<u64>;
}

impl Bits for f64 {
    fn bits(&self) -> Vec<u64> {
        vec![self.to_bits()]
    }
}

impl Bits for Dual64 {
    fn bits(&self) -> Vec<u64> {
        vec![self.re.to_bits(), self.eps.to_bits()]
    }
}

impl<const N: usize> Bits for DualSVec64<N> {
    fn bits(&self) -> Vec<u64> {
        let mut b = vec![self.re.to_bits()];
        match &self.eps {
            Derivative(Some(d)) => b.extend(d.iter().map(|x| x.to_bits())),
            Derivative(None) => b.push(u64::MAX),
        }
        b
    }
}

impl<const N: usize> Bits for Jet64<N> {
    fn bits(&self) -> Vec<u64> {
        let mut b = vec![self.re.to_bits()];
        b.extend(self.partials().iter().map(|x| x.to_bits()));
        b
    }
}

/// Random tables of both policies and kinds (2 to 8 breakpoints, some gaps
/// tiny, some breakpoints at 0), and the tables of the file.
fn bit_tables(rng: &mut Rng) -> (Vec<Table1>, Vec<Table2>) {
    let breakpoints = |rng: &mut Rng| {
        let n = rng.int(2, 8);
        let mut x = vec![rng.uniform(-1.0, 0.3)];
        for _ in 1..n {
            let gap = if rng.int(0, 5) == 0 {
                rng.uniform(1e-6, 1e-3)
            } else {
                rng.uniform(0.01, 0.5)
            };
            x.push(x.last().unwrap() + gap);
        }
        if rng.int(0, 2) == 0 {
            // a breakpoint exactly at 0 (and arguments at -0 and +0)
            let k = rng.int(0, n - 1);
            let shift = x[k];
            for b in x.iter_mut() {
                *b -= shift;
            }
            x[k] = 0.0;
        }
        x
    };
    let policy = |rng: &mut Rng| {
        if rng.int(0, 1) == 0 {
            OutOfRangePolicy::Clamp
        } else {
            OutOfRangePolicy::Error
        }
    };
    let mut t1 = Vec::new();
    let mut t2 = Vec::new();
    for k in 0..60 {
        let x = breakpoints(rng);
        let values = x.iter().map(|_| rng.uniform(-2.0, 2.0)).collect();
        let p = policy(rng);
        t1.push(Table1::new(format!("t1[{k}]"), Variable::Alpha, x, values, p).unwrap());
        let (x, y) = (breakpoints(rng), breakpoints(rng));
        let values = (0..x.len() * y.len())
            .map(|_| rng.uniform(-2.0, 2.0))
            .collect();
        let p = policy(rng);
        t2.push(
            Table2::new(
                format!("t2[{k}]"),
                [Variable::Alpha, Variable::De],
                x,
                y,
                values,
                p,
            )
            .unwrap(),
        );
    }
    let ac = aircraft();
    for t in tables(&ac.aero) {
        match t {
            Table::One(t) => t1.push(t.clone()),
            Table::Two(t) => t2.push(t.clone()),
        }
    }
    (t1, t2)
}

/// Arguments for one axis: the breakpoints, their neighbours one ulp away,
/// the middles, beyond the ends, random ones across and beyond, -0, +0,
/// NaN and the infinities.
fn bit_arguments(bp: &[f64], rng: &mut Rng) -> Vec<f64> {
    let n = bp.len();
    let span = bp[n - 1] - bp[0];
    let mut v = visits(bp);
    for &b in bp {
        v.push(b.next_up());
        v.push(b.next_down());
    }
    for _ in 0..20 {
        v.push(rng.uniform(bp[0] - 0.5 * span, bp[n - 1] + 0.5 * span));
    }
    v.extend([-0.0, 0.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY]);
    v
}

fn check_bits<D: Scalar + Bits>(
    what: &str,
    t1: &[Table1],
    t2: &[Table2],
    make: impl Fn(f64, usize) -> D,
    rng: &mut Rng,
) -> usize {
    let mut compared = 0;
    for t in t1 {
        for a in bit_arguments(&t.x, rng) {
            let a = make(a, 0);
            assert_eq!(
                t.eval(a).bits(),
                old::eval1(t, a).bits(),
                "{what}: table `{}` at {}",
                t.name,
                a.re()
            );
            compared += 1;
        }
    }
    for t in t2 {
        let l1 = bit_arguments(&t.y, rng);
        for a0 in bit_arguments(&t.x, rng) {
            for &a1 in &l1 {
                let (a0, a1) = (make(a0, 0), make(a1, 1));
                assert_eq!(
                    t.eval(a0, a1).bits(),
                    old::eval2(t, a0, a1).bits(),
                    "{what}: table `{}` at ({}, {})",
                    t.name,
                    a0.re(),
                    a1.re()
                );
                compared += 1;
            }
        }
    }
    compared
}

/// The numeric scalars compute the tables bit for bit as the old branch
/// on `.re()` did (values and every derivative part, NaN payloads and
/// signed zeros included): `f64`, `Dual64`, `DualSVec64<3>` and `Jet64<3>`,
/// at the breakpoints and one ulp either side, in every segment, beyond both
/// ends, at -0, +0, NaN and the infinities.
#[test]
fn numeric_tables_are_bit_identical_to_the_branch_on_re() {
    let mut rng = Rng(7);
    let (t1, t2) = bit_tables(&mut rng);
    let seed = |k: usize| {
        if k == 0 {
            [1.0, -0.75, 0.3]
        } else {
            [0.2, 1.0, -1.5]
        }
    };
    let mut n = 0;
    n += check_bits("f64", &t1, &t2, |a, _| a, &mut rng);
    n += check_bits(
        "Dual64",
        &t1,
        &t2,
        |a, k| Dual64::new(a, seed(k)[0] + seed(k)[1]),
        &mut rng,
    );
    n += check_bits(
        "DualSVec64",
        &t1,
        &t2,
        |a, k| DualSVec64::<3>::new(a, Derivative::some(SVector::from(seed(k)))),
        &mut rng,
    );
    n += check_bits(
        "Jet64",
        &t1,
        &t2,
        |a, k| {
            let mut j = Jet64::<3>::from_re(a);
            j.eps.0 = SVector::from(seed(k));
            j
        },
        &mut rng,
    );
    assert!(n > 100_000, "{n} comparisons");
}
