//! The linearization of the bench `trainer` at the W1 point against an
//! independent derivation: CasADi's symbolic (SX) Jacobians, generated and
//! evaluated by the peer benchmark `benches/casadi/peer.py` (CasADi 3.8.2,
//! form (a): `M`, `K`, `U` by CasADi's algorithmic differentiation of its own
//! expression graph of the model of `benches/README.md`, `A` and `B` by
//! CasADi's symbolic solve), written with 17 significant digits to
//! `tests/data/casadi_w1_trainer.json` by `peer.py --dump`. No flightlin code
//! produced those numbers: the model was written a second time in CasADi,
//! with the kinematic rows in flightlin's form `S321(e) e' - omega`.

use flightlin::analysis::linearize::{linearize_aircraft, linearize_rigid_fast};
use flightlin::io::aircraft_file::buildup::load;
use flightlin::model::atmosphere::density;
use nalgebra::{DMatrix, SVector};

fn matrix(v: &serde_json::Value, key: &str) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = serde_json::from_value(v[key].clone()).unwrap();
    DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

/// Largest entrywise relative difference; entries below 1e-13 of the
/// matrix's largest (structural zeros, up to rounding) are compared
/// absolutely against that largest entry.
fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    assert_eq!(a.shape(), b.shape());
    let big = b.abs().max().max(1e-300);
    a.iter()
        .zip(b.iter())
        .map(|(x, y)| {
            let s = if y.abs() > 1e-13 * big { y.abs() } else { big };
            (x - y).abs() / s
        })
        .fold(0.0, f64::max)
}

#[test]
fn w1_linearization_equals_casadis_symbolic_one() {
    let text = include_str!("../data/casadi_w1_trainer.json");
    let v: serde_json::Value = serde_json::from_str(text).unwrap();
    let x: Vec<f64> = serde_json::from_value(v["x"].clone()).unwrap();
    let u: Vec<f64> = serde_json::from_value(v["u"].clone()).unwrap();
    let h: f64 = serde_json::from_value(v["h"].clone()).unwrap();
    let ac = load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/aircraft/trainer.toml"
    ))
    .unwrap();
    let rigid = ac.at_density(density(h));
    let x0 = SVector::<f64, 9>::from_column_slice(&x);
    let u0 = SVector::<f64, 4>::from_column_slice(&u);
    for (name, lin) in [
        ("one-pass", linearize_rigid_fast(&rigid, &x0, &u0).unwrap()),
        ("three-pass", linearize_aircraft(&rigid, &x0, &u0).unwrap()),
    ] {
        let ours = [
            ("M", DMatrix::from_column_slice(9, 9, lin.m.as_slice())),
            ("K", DMatrix::from_column_slice(9, 9, lin.k.as_slice())),
            ("U", DMatrix::from_column_slice(9, 4, lin.u.as_slice())),
            ("A", DMatrix::from_column_slice(9, 9, lin.a.as_slice())),
            ("B", DMatrix::from_column_slice(9, 4, lin.b.as_slice())),
        ];
        for (key, m) in ours {
            let theirs = matrix(&v, key);
            let e = rel(&m, &theirs);
            // measured: at most 6e-16 (a few roundings apart)
            let tol = 1e-14;
            assert!(
                e < tol,
                "{name} {key}: {e:e}\nflightlin {m}\nCasADi {theirs}"
            );
        }
    }
}
