//! The symbolic linearization against two other methods: its formulas,
//! evaluated at random aircraft, references and derivatives, against the
//! dual-number `M`, `K`, `U` (the full model at a general reference, and
//! the chapter's forms at (2.92)), and against the corrected hand forms of
//! `chapter`; and the exact normal form against random identities.

use crate::common;

use common::{aircraft_with, derivative_table, general_reference, symmetric_reference, CASES};
use flightlin::aero::stability_derivatives::{DerivativeAircraft, DerivativeTable};
use flightlin::analysis::chapter::{
    corrected_lateral, corrected_longitudinal, project_lateral, project_longitudinal,
    ChapterScaling,
};
use flightlin::analysis::linearize::linearize_aircraft;
use flightlin::analysis::symbolic::normal::{Atoms, Poly, Relations};
use flightlin::analysis::symbolic::print::Formulas;
use flightlin::analysis::symbolic::{derive, Derivation, Form};
use flightlin::model::symbolic::{Graph, NodeId};
use nalgebra::{DMatrix, SVector};
use proptest::prelude::*;
use std::sync::OnceLock;

/// The symbols' values for an aircraft (`None` for a name it has not).
fn values(ac: &DerivativeAircraft) -> impl Fn(&str) -> Option<f64> + '_ {
    move |n: &str| {
        let r = &ac.reference;
        let v0 = r.v0();
        Some(match n {
            "m" => ac.mass.m,
            "S" => ac.geometry.s,
            "b" => ac.geometry.b,
            "c" => ac.geometry.c,
            "rho" => r.rho,
            "g" => r.g,
            "Jx" => ac.mass.jx,
            "Jy" => ac.mass.jy,
            "Jz" => ac.mass.jz,
            "Jxz" => ac.mass.jxz,
            "Vref" => r.speed,
            "U0" => v0[0],
            "V0" => v0[1],
            "W0" => v0[2],
            "p0" => r.p,
            "q0" => r.q,
            "r0" => r.r,
            "phi0" => r.phi,
            "theta0" => r.theta,
            "psi0" => r.psi,
            _ => return ac.derivatives.get(n),
        })
    }
}

fn derivation(form: Form) -> &'static Derivation {
    static D: OnceLock<[Derivation; 3]> = OnceLock::new();
    let all = D.get_or_init(|| Form::ALL.map(derive));
    &all[Form::ALL.iter().position(|f| *f == form).unwrap()]
}

fn formulas(form: Form) -> &'static Formulas {
    static F: OnceLock<[Formulas; 3]> = OnceLock::new();
    let all = F.get_or_init(|| Form::ALL.map(|f| Formulas::of(derivation(f))));
    &all[Form::ALL.iter().position(|f| *f == form).unwrap()]
}

/// `|a - b| <= 1e-12 max(|a|, |b|)` entry by entry, with an absolute floor
/// of 1e-14 of the matrix's largest entry (an entry that is a difference
/// of large terms).
fn assert_close(what: &str, sym: &[Vec<f64>], num: &DMatrix<f64>) {
    let scale = num.abs().max().max(1e-300);
    for (i, row) in sym.iter().enumerate() {
        for (j, s) in row.iter().enumerate() {
            let n = num[(i, j)];
            let tol = 1e-12 * s.abs().max(n.abs()) + 1e-14 * scale;
            assert!(
                (s - n).abs() <= tol,
                "{what}[{i}][{j}]: symbolic {s:e}, numeric {n:e}"
            );
        }
    }
}

fn dm<const R: usize, const C: usize>(m: &nalgebra::SMatrix<f64, R, C>) -> DMatrix<f64> {
    DMatrix::from_fn(R, C, |i, j| m[(i, j)])
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(CASES))]

    /// The full 9-state form at a general reference (every one of U0, V0,
    /// W0, p0, q0, r0, phi0, theta0 free): the formulas equal the
    /// dual-number linearization.
    #[test]
    fn full_form_equals_dual_numbers(ac in aircraft_with(general_reference(), derivative_table(true, true))) {
        let lin = linearize_aircraft(&ac.rigid_aircraft(), &ac.reference.x0(), &SVector::zeros()).unwrap();
        let [m, k, u] = derivation(Form::Full).eval(&values(&ac));
        assert_close("M", &m, &dm(&lin.m));
        assert_close("K", &k, &dm(&lin.k));
        assert_close("U", &u, &dm(&lin.u));
        // and printed in base symbols, through the normal form
        let f = formulas(Form::Full);
        let v = values(&ac);
        for (which, num) in [(0, dm(&lin.m)), (1, dm(&lin.k)), (2, dm(&lin.u))] {
            let sym: Vec<Vec<f64>> = f.mats[which].iter().map(|r| r.iter().map(|e| f.eval(e, &v)).collect()).collect();
            assert_close("normal form", &sym, &num);
        }
    }

    /// The chapter's forms at (2.92), W0 != 0 and q0 != 0 included, in the
    /// groups: equal to the dual-number projection and to the corrected
    /// hand forms of `chapter`.
    #[test]
    fn chapter_forms_equal_projection_and_corrected_forms(ac in aircraft_with(symmetric_reference(), derivative_table(true, true))) {
        let lin = linearize_aircraft(&ac.rigid_aircraft(), &ac.reference.x0(), &SVector::zeros()).unwrap();
        let s = ChapterScaling::of(&ac);
        let lon = project_longitudinal(&lin, &s).unwrap();
        let lat = project_lateral(&lin, &s).unwrap();
        let (clm, clk, clu) = corrected_longitudinal(&ac);
        let (cam, cak, cau) = corrected_lateral(&ac);
        let v = values(&ac);
        for (form, nums) in [
            (Form::Longitudinal, [dm(&lon.m), dm(&lon.k), dm(&lon.u)]),
            (Form::Lateral, [dm(&lat.m), dm(&lat.k), dm(&lat.u)]),
        ] {
            let f = formulas(form);
            let hand = if form == Form::Longitudinal { [dm(&clm), dm(&clk), dm(&clu)] } else { [dm(&cam), dm(&cak), dm(&cau)] };
            // the base-symbol derivation too
            let raw = derivation(form).eval(&v);
            for w in 0..3 {
                let sym: Vec<Vec<f64>> = f.mats[w].iter().map(|r| r.iter().map(|e| f.eval(e, &v)).collect()).collect();
                assert_close("groups vs projection", &sym, &nums[w]);
                assert_close("groups vs corrected hand form", &sym, &hand[w]);
                assert_close("base symbols vs projection", &raw[w], &nums[w]);
            }
        }
    }
}

/// The formulas of the chapter's own entries come out as the chapter
/// prints them (with the errata corrected): a few by text.
#[test]
fn chapter_entries_read_as_the_chapter_prints_them() {
    use flightlin::analysis::symbolic::print::Style;
    let lon = formulas(Form::Longitudinal);
    let t = |f: &Formulas, w: usize, i: usize, j: usize| f.text(&f.mats[w][i][j], Style::Plain);
    assert_eq!(t(lon, 1, 1, 2), "-c1*CZ_q - m1*U0/Vref"); // K_LON[Z][q], E1
    assert_eq!(t(lon, 0, 1, 1), "m1 - c1*CZ_alphadot"); // M_LON[Z][alpha]
    assert_eq!(t(lon, 1, 0, 3), "m1*g*cos(theta0)/Vref"); // K_LON[X][theta]
    assert_eq!(t(lon, 0, 2, 2), "Jy1");
    let lat = formulas(Form::Lateral);
    assert_eq!(t(lat, 1, 1, 2), "-b1*Cl_r + Jz1*q0 - Jy1*c1*q0/b1"); // E3
    assert_eq!(t(lat, 1, 4, 3), "-q0"); // E5
    assert_eq!(t(lat, 0, 4, 4), "cos(theta0)");
}

/// Random polynomial-trigonometric expressions in a graph.
#[derive(Debug, Clone)]
enum E {
    Sym(usize),
    Int(i64),
    Sin(usize),
    Cos(usize),
    Add(Box<E>, Box<E>),
    Mul(Box<E>, Box<E>),
    Div(Box<E>, Box<E>),
}

const NAMES: [&str; 5] = ["x", "y", "U0", "W0", "Vref"];
const ANGLES: [&str; 2] = ["theta0", "phi0"];

fn expr() -> impl Strategy<Value = E> {
    let leaf = prop_oneof![
        (0..NAMES.len()).prop_map(E::Sym),
        (-3i64..4).prop_map(E::Int),
        (0..ANGLES.len()).prop_map(E::Sin),
        (0..ANGLES.len()).prop_map(E::Cos),
    ];
    leaf.prop_recursive(4, 24, 2, |inner| {
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(|(a, b)| E::Add(Box::new(a), Box::new(b))),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| E::Mul(Box::new(a), Box::new(b))),
            // divide only by Vref-powers or 1 + x^2 (never zero)
            inner
                .clone()
                .prop_map(|a| E::Div(Box::new(a), Box::new(E::Sym(4)))),
        ]
    })
}

fn build(g: &mut Graph, e: &E) -> NodeId {
    match e {
        E::Sym(k) => g.symbol(NAMES[*k]),
        E::Int(n) => g.integer(*n),
        E::Sin(k) => {
            let a = g.symbol(ANGLES[*k]);
            g.sin(a)
        }
        E::Cos(k) => {
            let a = g.symbol(ANGLES[*k]);
            g.cos(a)
        }
        E::Add(a, b) => {
            let (a, b) = (build(g, a), build(g, b));
            g.add(a, b)
        }
        E::Mul(a, b) => {
            let (a, b) = (build(g, a), build(g, b));
            g.mul(a, b)
        }
        E::Div(a, b) => {
            let (a, b) = (build(g, a), build(g, b));
            g.div(a, b)
        }
    }
}

/// `e` rewritten by a valid identity, chosen by `k`: multiplied by
/// `sin^2 + cos^2`, plus `x - x`, `Vref^2 / (U0^2 + W0^2)` times, or
/// expanded by `(a + b) c = a c + b c`.
fn rewrite(g: &mut Graph, e: NodeId, k: usize, angle: usize) -> NodeId {
    let th = g.symbol(ANGLES[angle]);
    match k % 4 {
        0 => {
            let s = g.sin(th);
            let c = g.cos(th);
            let s2 = g.pow(s, 2);
            let c2 = g.pow(c, 2);
            let one = g.add(s2, c2);
            g.mul(e, one)
        }
        1 => {
            let x = g.symbol("x");
            let c = g.cos(th);
            let xc = g.mul(x, c);
            let zero = g.sub(xc, xc);
            let t = g.add(e, zero);
            // and (1 - sin^2) - cos^2 = 0 added
            let s = g.sin(th);
            let s2 = g.pow(s, 2);
            let c2 = g.pow(c, 2);
            let one = g.integer(1);
            let a = g.sub(one, s2);
            let z = g.sub(a, c2);
            g.add(t, z)
        }
        2 => {
            // Vref^2 = U0^2 + W0^2 in the decoupled forms (V0 = 0)
            let v = g.symbol("Vref");
            let u = g.symbol("U0");
            let w = g.symbol("W0");
            let v2 = g.pow(v, 2);
            let u2 = g.pow(u, 2);
            let w2 = g.pow(w, 2);
            let uw = g.add(u2, w2);
            let r = g.div(v2, uw);
            g.mul(e, r)
        }
        _ => {
            let y = g.symbol("y");
            let one = g.integer(1);
            let y1 = g.add(y, one);
            // e (y + 1) - e y
            let a = g.mul(e, y1);
            let b = g.mul(e, y);
            let nb = g.neg(b);
            g.add(a, nb)
        }
    }
}

fn relations(g: &Graph, atoms: &mut Atoms) -> Relations {
    let mut vsq = Poly::zero();
    for n in ["U0", "W0"] {
        let a = atoms.symbol(n);
        vsq = vsq.add(&Poly::atom(a).pow(2));
    }
    atoms.symbol("Vref");
    Relations::of(g, atoms, &[("Vref".to_string(), vsq)])
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(CASES))]

    /// Random expressions rewritten by random valid identities reach a zero
    /// difference in the normal form.
    #[test]
    fn normal_form_proves_valid_identities(e in expr(), ks in proptest::collection::vec((0usize..4, 0usize..2), 1..4)) {
        let mut g = Graph::new();
        let a = build(&mut g, &e);
        let mut b = a;
        for (k, angle) in ks {
            b = rewrite(&mut g, b, k, angle);
        }
        // make sure sin and cos of both angles exist for the relations
        for n in ANGLES {
            let t = g.symbol(n);
            g.sin(t);
            g.cos(t);
        }
        let mut atoms = Atoms::new();
        let (ra, rb) = (atoms.of(&g, a).unwrap(), atoms.of(&g, b).unwrap());
        let rel = relations(&g, &mut atoms);
        prop_assert!(rel.equal(&ra, &rb), "{} vs {}", g.infix(a), g.infix(b));
    }

    /// Random pairs that differ numerically are not equal in the normal
    /// form.
    #[test]
    fn normal_form_separates_unequal_expressions(e1 in expr(), e2 in expr()) {
        let mut g = Graph::new();
        let (a, b) = (build(&mut g, &e1), build(&mut g, &e2));
        for n in ANGLES {
            let t = g.symbol(n);
            g.sin(t);
            g.cos(t);
        }
        // two sample points on the relations' variety (Vref = |(U0, W0)|)
        let points = [
            [("x", 0.7), ("y", -1.3), ("U0", 3.0), ("W0", 4.0), ("Vref", 5.0), ("theta0", 0.4), ("phi0", -0.9)],
            [("x", 2.1), ("y", 0.35), ("U0", 5.0), ("W0", 12.0), ("Vref", 13.0), ("theta0", -1.1), ("phi0", 0.25)],
        ];
        let names = g.names().to_vec();
        let differs = points.iter().any(|p| {
            let v = |k: u32| p.iter().find(|(n, _)| *n == names[k as usize]).map(|(_, x)| *x).unwrap_or(f64::NAN);
            let (x, y) = (g.eval(a, &v), g.eval(b, &v));
            (x - y).abs() > 1e-9 * (1.0 + x.abs().max(y.abs()))
        });
        let mut atoms = Atoms::new();
        let (ra, rb) = (atoms.of(&g, a).unwrap(), atoms.of(&g, b).unwrap());
        let rel = relations(&g, &mut atoms);
        if differs {
            prop_assert!(!rel.equal(&ra, &rb), "{} vs {}", g.infix(a), g.infix(b));
        }
    }
}

/// The derivative table's chessboard: a derivative off it does not appear
/// in any formula.
#[test]
fn only_chessboard_derivatives_appear() {
    for form in Form::ALL {
        for n in formulas(form).names_used() {
            if let Some((i, j)) = DerivativeTable::index_of(&n) {
                assert!(DerivativeTable::chessboard_allows(i, j), "{n}");
            }
        }
    }
}

// ---- the command line: `flightlin symbolic` ----

fn flightlin(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_flightlin"))
        .args(args)
        .output()
        .expect("flightlin runs")
}

fn json_of(args: &[&str]) -> serde_json::Value {
    let out = flightlin(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON")
}

/// The names a formula may use: the aircraft file's, the reference's and
/// the groups.
fn allowed_names() -> Vec<String> {
    let mut v: Vec<String> = [
        "m", "S", "b", "c", "rho", "g", "Jx", "Jy", "Jz", "Jxz", "Vref", "U0", "V0", "W0", "p0",
        "q0", "r0", "phi0", "theta0", "psi0", "m1", "c1", "b1", "Jx1", "Jy1", "Jz1", "Jxz1",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    v.extend(DerivativeTable::all_names());
    v
}

/// A group of (2.105), (2.112) from the base symbols, written here from
/// the chapter's definitions (with `Vref`), independently of the crate.
fn group(name: &str, v: &dyn Fn(&str) -> Option<f64>) -> Option<f64> {
    let (rho, vref, s) = (v("rho")?, v("Vref")?, v("S")?);
    let qs = rho * vref * vref * s / 2.0;
    Some(match name {
        "m1" => 2.0 * v("m")? / (rho * vref * s),
        "c1" => v("c")? / (2.0 * vref),
        "b1" => v("b")? / (2.0 * vref),
        "Jx1" => v("Jx")? / (qs * v("b")?),
        "Jy1" => v("Jy")? / (qs * v("c")?),
        "Jz1" => v("Jz")? / (qs * v("b")?),
        "Jxz1" => v("Jxz")? / (qs * v("b")?),
        _ => return None,
    })
}

/// Evaluate a JSON formula with `exmex` (a parser independent of the
/// crate's printer) at the symbols' values; groups from the base symbols.
fn eval_expr(expr: &str, v: &dyn Fn(&str) -> Option<f64>) -> f64 {
    use exmex::prelude::*;
    let e = exmex::parse::<f64>(expr).unwrap_or_else(|err| panic!("`{expr}`: {err}"));
    let allowed = allowed_names();
    let vals: Vec<f64> = e
        .var_names()
        .iter()
        .map(|n| {
            assert!(
                allowed.contains(n),
                "`{n}` in `{expr}` is not an allowed name"
            );
            v(n).or_else(|| group(n, v))
                .unwrap_or_else(|| panic!("no value for {n}"))
        })
        .collect();
    e.eval(&vals).unwrap()
}

fn json_matrix(
    v: &serde_json::Value,
    key: &str,
    values: &dyn Fn(&str) -> Option<f64>,
) -> Vec<Vec<f64>> {
    v[key]
        .as_array()
        .unwrap_or_else(|| panic!("{key}"))
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|e| eval_expr(e.as_str().unwrap(), values))
                .collect()
        })
        .collect()
}

/// The JSON of both decoupled forms (with `--ab`) and of the full form,
/// evaluated by an independent expression parser at random aircraft and
/// references, equals the dual-number matrices, `A` and `B` included.
#[test]
fn cli_json_formulas_evaluate_to_the_dual_number_matrices() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let lon = json_of(&[
        "symbolic",
        "--form",
        "longitudinal",
        "--format",
        "json",
        "--ab",
    ]);
    let lat = json_of(&["symbolic", "--form", "lateral", "--format", "json", "--ab"]);
    let full = json_of(&["symbolic", "--form", "full", "--format", "json"]);
    for (v, form) in [(&lon, "longitudinal"), (&lat, "lateral"), (&full, "full")] {
        let keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
        let mut want = vec![
            "form",
            "reference",
            "states",
            "inputs",
            "rows",
            "conditions",
            "symbols",
            "M",
            "K",
            "U",
        ];
        if form != "full" {
            want.extend(["A", "B"]);
        }
        let mut k2 = keys.clone();
        k2.sort();
        want.sort();
        assert_eq!(k2, want, "{form}");
        assert_eq!(v["form"], form);
        for n in v["symbols"].as_object().unwrap().keys() {
            assert!(allowed_names().contains(n), "{n}");
        }
    }
    let mut runner = TestRunner::deterministic();
    let strat = aircraft_with(symmetric_reference(), derivative_table(true, true));
    let gstrat = aircraft_with(general_reference(), derivative_table(true, true));
    for _ in 0..24 {
        let ac = strat.new_tree(&mut runner).unwrap().current();
        let vals = values(&ac);
        let lin = linearize_aircraft(&ac.rigid_aircraft(), &ac.reference.x0(), &SVector::zeros())
            .unwrap();
        let s = ChapterScaling::of(&ac);
        let plon = project_longitudinal(&lin, &s).unwrap();
        let plat = project_lateral(&lin, &s).unwrap();
        for (v, nums) in [
            (
                &lon,
                [
                    dm(&plon.m),
                    dm(&plon.k),
                    dm(&plon.u),
                    dm(&plon.a),
                    dm(&plon.b),
                ],
            ),
            (
                &lat,
                [
                    dm(&plat.m),
                    dm(&plat.k),
                    dm(&plat.u),
                    dm(&plat.a),
                    dm(&plat.b),
                ],
            ),
        ] {
            for (key, num) in ["M", "K", "U", "A", "B"].iter().zip(nums.iter()) {
                // A and B: 1e-12 of the matrix's largest entry per entry
                // (an entry of A is a sum of products of several formulas)
                let sym = json_matrix(v, key, &vals);
                let scale = num.abs().max();
                for (i, r) in sym.iter().enumerate() {
                    for (j, x) in r.iter().enumerate() {
                        let n = num[(i, j)];
                        assert!(
                            (x - n).abs() <= 1e-10 * (x.abs().max(n.abs())) + 1e-12 * scale,
                            "{}[{}][{}] = {} vs {}",
                            key,
                            i,
                            j,
                            x,
                            n
                        );
                    }
                }
            }
        }
        let g = gstrat.new_tree(&mut runner).unwrap().current();
        let gl =
            linearize_aircraft(&g.rigid_aircraft(), &g.reference.x0(), &SVector::zeros()).unwrap();
        let gv = values(&g);
        for (key, num) in [("M", dm(&gl.m)), ("K", dm(&gl.k)), ("U", dm(&gl.u))] {
            assert_close(key, &json_matrix(&full, key, &gv), &num);
        }
    }
}

/// `--errata` lists exactly the entries of `docs/errata.md` (E1-E6; E6 is
/// a column of three entries), each vanishing under the assumption the
/// table names.
#[test]
fn cli_errata_are_exactly_the_entries_of_docs_errata() {
    let v = json_of(&["symbolic", "--errata", "--format", "json"]);
    let got: Vec<(String, Vec<String>)> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|e| {
            (
                e["entry"].as_str().unwrap().to_string(),
                e["vanishes_when"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|s| s.as_str().unwrap().to_string())
                    .collect(),
            )
        })
        .collect();
    // docs/errata.md's table rows: `| E1 | (2.104b) K_LON[Z][q] | ...`
    let doc =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/errata.md")).unwrap();
    let mut want: Vec<String> = Vec::new();
    for line in doc.lines().filter(|l| l.starts_with("| E")) {
        let entry = line.split('|').nth(2).unwrap().trim();
        let entry = entry.split_once(' ').unwrap().1; // drop "(2.104b)"
        if let Some(col) = entry.strip_prefix("M_LON column ") {
            for r in ["X", "Z", "M"] {
                want.push(format!("M_LON[{r}][{col}]"));
            }
        } else {
            want.push(entry.to_string());
        }
    }
    let mut names: Vec<String> = got.iter().map(|(e, _)| e.clone()).collect();
    names.sort();
    want.sort();
    assert_eq!(names, want);
    let when = |e: &str| got.iter().find(|(n, _)| n == e).unwrap().1.clone();
    assert_eq!(when("K_LON[Z][q]"), vec!["W0 = 0"]);
    assert_eq!(when("K_LAT[Y][r]"), vec!["W0 = 0"]);
    assert_eq!(when("K_LAT[L][r]"), vec!["q0 = 0", "b = c"]);
    assert_eq!(when("K_LAT[N][p]"), vec!["q0 = 0", "b = c"]);
    assert_eq!(when("K_LAT[kin_r][phi]"), vec!["q0 = 0"]);
    assert_eq!(when("M_LON[X][u]"), vec!["zero udot derivatives"]);
}

/// Bad options: an unknown form or format is a usage error (exit 2)
/// listing the valid values; `--ab` with the full form is refused.
#[test]
fn cli_symbolic_bad_options() {
    let out = flightlin(&["symbolic", "--form", "longitudinl"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("longitudinal") && err.contains("lateral") && err.contains("full"),
        "{err}"
    );
    let out = flightlin(&["symbolic", "--format", "yaml"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("text") && err.contains("latex") && err.contains("json"),
        "{err}"
    );
    let out = flightlin(&["symbolic", "--form", "full", "--ab"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--ab"));
}

/// The text and LaTeX views: every entry under its row and column, the
/// chapter's symbols in LaTeX.
#[test]
fn cli_symbolic_text_and_latex() {
    let out = flightlin(&["symbolic", "--form", "lateral"]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("K_LAT:"), "{text}");
    assert!(
        text.lines()
            .any(|l| l.starts_with("L ") && l.contains("-b1*Cl_r + Jz1*q0 - Jy1*c1*q0/b1")),
        "{text}"
    );
    let out = flightlin(&["symbolic", "--form", "longitudinal", "--format", "latex"]);
    let tex = String::from_utf8(out.stdout).unwrap();
    assert!(
        tex.contains("\\begin{bmatrix}")
            && tex.contains("C_{Z_{q}}")
            && tex.contains("C_{Z_{\\dot\\alpha}}")
            && tex.contains("m_1"),
        "{tex}"
    );
}

/// Tracing did not change the numbers: `M, K, U, A, B` of the full model
/// and both chapter forms at the benchmark's W1 and W3 points, the Navion
/// and a Navion at a reference with `W0 != 0`, `q0 != 0` and `udot`
/// derivatives, bit for bit equal to `tests/data/before_symbolic/*.json`,
/// the output of `flightlin linearize --format json` (lossless) built from
/// commit 9a01be6, whose numeric code has `f64` parameters and the blanket
/// `Scalar` implementation.
#[test]
fn numeric_matrices_are_bit_identical_to_the_f64_parameter_code() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/before_symbolic");
    let cases: [(&str, Vec<String>); 4] = [
        ("navion", vec!["linearize".into()]),
        (
            "trainer_w1",
            [
                "linearize",
                "aircraft/trainer.toml",
                "--speed",
                "60",
                "--altitude",
                "1000",
            ]
            .map(String::from)
            .to_vec(),
        ),
        (
            "trainer_w3",
            [
                "linearize",
                "aircraft/trainer.toml",
                "--speed",
                "60",
                "--altitude",
                "1000",
                "--turn-rate",
                "0.1",
            ]
            .map(String::from)
            .to_vec(),
        ),
        (
            "navion_w0_q0",
            vec!["linearize".into(), format!("{dir}/navion_w0_q0.toml")],
        ),
    ];
    for (name, mut args) in cases {
        args.extend(["--format".to_string(), "json".to_string()]);
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_flightlin"))
            .args(&args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let now: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let before: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(format!("{dir}/{name}.json")).unwrap())
                .unwrap();
        let mut compared = 0;
        for part in ["full", "longitudinal", "lateral"] {
            if before[part].is_null() {
                assert!(now[part].is_null(), "{name} {part}");
                continue;
            }
            for key in ["M", "K", "U", "A", "B"] {
                let (a, b) = (&before[part][key], &now[part][key]);
                let (ra, rb) = (a.as_array().unwrap(), b.as_array().unwrap());
                assert_eq!(ra.len(), rb.len());
                for (x, y) in ra.iter().zip(rb) {
                    for (p, q) in x.as_array().unwrap().iter().zip(y.as_array().unwrap()) {
                        let (p, q) = (p.as_f64().unwrap(), q.as_f64().unwrap());
                        assert_eq!(
                            p.to_bits(),
                            q.to_bits(),
                            "{name} {part}.{key}: {p:e} vs {q:e}"
                        );
                        compared += 1;
                    }
                }
            }
        }
        assert!(compared > 100, "{name}: {compared}");
    }
}

/// A branch of a model stays a branch: the ISA density traced at a sample
/// in the troposphere is a selection whose formula gives the density, and
/// its derivative on the graph the dual-number derivative, on both sides
/// of the tropopause.
#[test]
fn a_traced_branch_is_right_on_both_sides() {
    use flightlin::model::atmosphere::density;
    use flightlin::model::symbolic::Trace;
    use num_dual::Dual64;
    let t = Trace::new().unwrap();
    let h = t.symbol("h", 5000.0);
    let rho = density(h);
    let (hid, rid) = (h.id(), rho.id());
    let mut g = t.finish();
    let d = g.diff(rid, hid, &mut std::collections::HashMap::new());
    for alt in [
        0.0, 3000.0, 10_999.0, 11_000.0, 11_001.0, 15_000.0, 20_000.0,
    ] {
        let v = |_: u32| alt;
        let (x, dx) = (g.eval(rid, &v), g.eval(d, &v));
        let want = density(alt);
        let dual = density(Dual64::from_re(alt).derivative());
        assert!((x - want).abs() <= 1e-15 * want, "{alt}: {x} vs {want}");
        assert!(
            (dx - dual.eps).abs() <= 1e-13 * dual.eps.abs(),
            "{alt}: {dx} vs {}",
            dual.eps
        );
    }
    assert!(
        g.infix(rid).starts_with("select(h <= 11000"),
        "{}",
        g.infix(rid)
    );
}
