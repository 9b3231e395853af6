//! The chapter's errata as formulas: the printed (2.104), (2.111) traced
//! symbolically ([`crate::analysis::chapter::hand_longitudinal`],
//! [`crate::analysis::chapter::hand_lateral`] on the symbols of the groups)
//! and compared with the derived exact forms in the normal form. Every
//! entry where they differ is listed with the printed formula, the exact
//! one, their difference, and which of the named assumptions makes the
//! difference vanish, found by substituting each one.

use super::normal::{Poly, RatFn, Relations};
use super::print::{Formulas, Style};
use super::{derive, Form};
use crate::aero::stability_derivatives::{DerivativeTable, N_ARGUMENTS, N_COEFFICIENTS};
use crate::analysis::chapter::{hand_lateral, hand_longitudinal, Groups};
use crate::model::symbolic::{NodeId, Sym, Trace};
use nalgebra::SMatrix;

/// The named assumptions under which the printed forms may hold.
pub const ASSUMPTIONS: [&str; 4] = ["W0 = 0", "q0 = 0", "b = c", "zero udot derivatives"];

/// One entry where the printed form differs from the exact one.
#[derive(Debug, Clone, PartialEq)]
pub struct FormulaErratum {
    /// The form (longitudinal or lateral).
    pub form: Form,
    /// `"M"`, `"K"` or `"U"`.
    pub matrix: &'static str,
    /// Row (equation) name.
    pub row: &'static str,
    /// Column (state or input) name.
    pub col: &'static str,
    /// The printed formula (signs restored, `U0` read as `Vref`).
    pub printed: String,
    /// The exact formula.
    pub exact: String,
    /// `printed - exact`, simplified, common factors taken out.
    pub difference: String,
    /// The assumptions of [`ASSUMPTIONS`] under which the difference is
    /// zero.
    pub vanishes_when: Vec<&'static str>,
}

/// The printed form of `form` traced in the graph of `f` (so that the same
/// symbols and functions are the same atoms): `(M, K, U)` as node ids.
fn printed_nodes(f: &mut Formulas, form: Form) -> [Vec<Vec<NodeId>>; 3] {
    let t = Trace::resume(std::mem::take(&mut f.graph))
        .expect("flightlin::analysis::symbolic::errata: a Trace is already active on this thread");
    let s = |n: &str| t.symbol(n, 1.0);
    let zero = t.constant(0.0);
    let g = Groups::<Sym> {
        m1: s("m1"),
        c1: s("c1"),
        b1: s("b1"),
        jx1: s("Jx1"),
        jy1: s("Jy1"),
        jz1: s("Jz1"),
        jxz1: s("Jxz1"),
        jy1_lateral: s("Jy1") * s("c1") / s("b1"),
        vref: s("Vref"),
        u0: s("U0"),
        w0: s("W0"),
        q0: s("q0"),
        theta0: s("theta0"),
        g: s("g"),
    };
    let mut tab = SMatrix::<Sym, N_COEFFICIENTS, N_ARGUMENTS>::from_element(zero);
    for i in 0..N_COEFFICIENTS {
        for j in 0..N_ARGUMENTS {
            if DerivativeTable::chessboard_allows(i, j) {
                tab[(i, j)] = s(&DerivativeTable::name_of(i, j));
            }
        }
    }
    fn ids<const R: usize, const C: usize>(m: &SMatrix<Sym, R, C>) -> Vec<Vec<NodeId>> {
        (0..R)
            .map(|i| (0..C).map(|j| m[(i, j)].id()).collect())
            .collect()
    }
    let out = match form {
        Form::Longitudinal => {
            let (m, k, u) = hand_longitudinal(&g, &tab, false);
            [ids(&m), ids(&k), ids(&u)]
        }
        _ => {
            let (m, k, u) = hand_lateral(&g, &tab, false);
            [ids(&m), ids(&k), ids(&u)]
        }
    };
    f.graph = t.finish();
    out
}

/// The substitutions of an assumption: `(name, value)` pairs, `value` a
/// name or `"0"`.
fn substitutions(assumption: &str) -> Vec<(&'static str, &'static str)> {
    match assumption {
        // stability axes: W0 = 0 and so U0 = Vref
        "W0 = 0" => vec![("W0", "0"), ("U0", "Vref")],
        "q0 = 0" => vec![("q0", "0")],
        "b = c" => vec![("b1", "c1")],
        _ => vec![("CX_udot", "0"), ("CZ_udot", "0"), ("Cm_udot", "0")],
    }
}

fn assume(f: &mut Formulas, r: &RatFn, assumption: &str) -> RatFn {
    let mut out = r.clone();
    for (name, value) in substitutions(assumption) {
        let Some(a) = f.atoms.find(name) else {
            continue;
        };
        let v = if value == "0" {
            RatFn::zero()
        } else {
            RatFn::poly(Poly::atom(f.atoms.symbol(value)))
        };
        if let Some(s) = out.substitute(a, &v) {
            out = s;
        }
    }
    out
}

/// The printed form of `form` in the normal form, entry by entry.
pub fn printed_formulas(f: &mut Formulas) -> [Vec<Vec<RatFn>>; 3] {
    let nodes = printed_nodes(f, f.form);
    let g = f.graph.clone();
    nodes.map(|m| {
        m.iter()
            .map(|r| {
                r.iter()
                    .map(|e| f.atoms.of(&g, *e).unwrap_or_else(RatFn::zero))
                    .collect()
            })
            .collect()
    })
}

/// Every erratum of (2.104) and (2.111), in order (longitudinal first,
/// then `M`, `K`, `U`, row by row).
///
/// # Panics
///
/// As [`derive()`], when the calling thread holds a [`Trace`].
pub fn errata(style: Style) -> Vec<FormulaErratum> {
    let mut out = Vec::new();
    for form in [Form::Longitudinal, Form::Lateral] {
        let d = derive(form);
        let mut f = Formulas::of(&d);
        let printed = printed_formulas(&mut f);
        let rel: Relations = f.relations();
        for (w, name) in ["M", "K", "U"].iter().enumerate() {
            let cols = if w == 2 {
                f.inputs.clone()
            } else {
                f.states.clone()
            };
            #[allow(clippy::needless_range_loop)]
            for i in 0..f.rows.len() {
                for j in 0..cols.len() {
                    let (p, e) = (&printed[w][i][j], &f.mats[w][i][j].clone());
                    if rel.equal(p, e) {
                        continue;
                    }
                    let diff = p.sub(e);
                    let vanishes_when = ASSUMPTIONS
                        .iter()
                        .copied()
                        .filter(|a| {
                            let r = assume(&mut f, &diff, a);
                            rel.is_zero(&r)
                        })
                        .collect();
                    out.push(FormulaErratum {
                        form,
                        matrix: name,
                        row: f.rows[i],
                        col: cols[j],
                        printed: f.text(p, style),
                        exact: f.text(e, style),
                        difference: f.factored_text(&diff, style),
                        vanishes_when,
                    });
                }
            }
        }
    }
    out
}
