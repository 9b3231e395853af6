//! `Jet64<N>` (the dual number without `num-dual`'s optional derivative)
//! against `num-dual`'s `DualSVec64<N>`, the second method: every
//! arithmetic operation and elementary function on random operands, and
//! whole residual Jacobians of random aircraft states. The two types use
//! the same first-derivative formulas, so values and derivatives must agree
//! exactly (up to the sign of a zero, which `==` ignores), except where an
//! absent derivative (`None`) meets an infinite factor.

mod common;

use flightlin::buildup::load;
use flightlin::equations::residual;
use flightlin::jet::{jacobian_of as jet_jacobian, seed as jet_seed, ForwardDual, Jet64};
use flightlin::linearize::{jacobian_of as dual_jacobian, seed as dual_seed};
use flightlin::scalar::Scalar;
use flightlin::trim::{trim, FlightCondition, TrimOptions};
use nalgebra::SVector;
use num_dual::{Derivative, DualNum, DualSVec64};
use proptest::prelude::*;

const N: usize = 3;

fn jet(re: f64, d: [f64; N]) -> Jet64<N> {
    let mut j = Jet64::<N>::from_re(re);
    j.eps.0 = SVector::from(d);
    j
}

fn dual(re: f64, d: [f64; N]) -> DualSVec64<N> {
    DualSVec64::new(re, Derivative::some(SVector::from(d)))
}

/// Value and derivatives of a jet and a dual agree bit for bit (NaN equal
/// to NaN, -0 equal to 0).
fn same(a: Jet64<N>, b: DualSVec64<N>) -> Result<(), TestCaseError> {
    let eq = |x: f64, y: f64| x == y || (x.is_nan() && y.is_nan());
    prop_assert!(eq(a.re, b.re), "value {} vs {}", a.re, b.re);
    let db = match b.eps {
        Derivative(Some(d)) => d,
        Derivative(None) => SVector::zeros(),
    };
    for k in 0..N {
        prop_assert!(eq(a.eps.0[k], db[k]), "d{} {} vs {}", k, a.eps.0[k], db[k]);
    }
    Ok(())
}

fn generic_ops<D: Scalar>(x: D, y: D, c: f64) -> Vec<D> {
    let (s, co) = x.sin_cos();
    let mut acc = x;
    acc += y;
    acc -= x * c;
    acc *= y;
    acc /= y + 3.0;
    vec![
        x + y,
        x - y,
        x * y,
        x / y,
        -x,
        x * c,
        x / c,
        x + c,
        x - c,
        acc,
        s,
        co,
        x.sin(),
        x.cos(),
        x.tan(),
        x.atan2(y),
        (x / (y.abs() + x.abs() + 1.0)).asin(),
        (x / (y.abs() + x.abs() + 1.0)).acos(),
        x.atan(),
        x.abs().sqrt(),
        x.abs().powf(c.abs() + 0.5),
        x.powi(3),
        x.powi(2),
        x.recip(),
        x.exp(),
        x.abs().ln(),
        x.tanh(),
        x.abs().cbrt(),
        x.mul_add(y, D::from(c)),
        x.abs(),
        x.signum(),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(common::CASES))]

    #[test]
    fn every_operation_matches_dual_vec(
        xr in -3.0f64..3.0, yr in 0.1f64..3.0, c in -2.0f64..2.0,
        dx in prop::array::uniform3(-2.0f64..2.0),
        dy in prop::array::uniform3(-2.0f64..2.0),
        ysign in prop::bool::ANY,
    ) {
        let yr = if ysign { yr } else { -yr };
        let a = generic_ops(jet(xr, dx), jet(yr, dy), c);
        let b = generic_ops(dual(xr, dx), dual(yr, dy), c);
        prop_assert_eq!(a.len(), b.len());
        for (i, (ja, db)) in a.into_iter().zip(b).enumerate() {
            same(ja, db).map_err(|e| TestCaseError::fail(format!("operation {i}: {e}")))?;
        }
    }

    /// Whole residual Jacobians of the trainer at random states, inputs and
    /// state derivatives: the jet and num-dual agree exactly.
    #[test]
    fn residual_jacobians_match_dual_vec(
        u in 20.0f64..90.0, v in -10.0f64..10.0, w in -10.0f64..15.0,
        rates in prop::array::uniform3(-1.0f64..1.0),
        euler in prop::array::uniform3(-1.2f64..1.2),
        ctl in prop::array::uniform4(-0.3f64..0.3),
        xd in prop::array::uniform9(-2.0f64..2.0),
    ) {
        let ac = load(concat!(env!("CARGO_MANIFEST_DIR"), "/aircraft/trainer.toml")).unwrap();
        let rigid = ac.at_density(1.1);
        let x = SVector::<f64, 9>::from_column_slice(&[
            u, v, w, rates[0], rates[1], rates[2], euler[0], euler[1], euler[2],
        ]);
        let uu = SVector::<f64, 4>::from(ctl);
        let xdot = SVector::<f64, 9>::from(xd);
        // seed x (9 directions)
        let fj = residual(&rigid, &xdot.map(Jet64::<9>::from_re), &jet_seed(&x), &uu.map(Jet64::<9>::from_re));
        let fd = residual(&rigid, &xdot.map(DualSVec64::<9>::from_re), &dual_seed(&x), &uu.map(DualSVec64::<9>::from_re));
        prop_assert_eq!(jet_jacobian(&fj), dual_jacobian(&fd));
        prop_assert_eq!(fj.map(|f| f.re), fd.map(|f| f.re));
        // seed u (4 directions) and x' (9 directions)
        let fj = residual(&rigid, &xdot.map(Jet64::<4>::from_re), &x.map(Jet64::<4>::from_re), &jet_seed(&uu));
        let fd = residual(&rigid, &xdot.map(DualSVec64::<4>::from_re), &x.map(DualSVec64::<4>::from_re), &dual_seed(&uu));
        prop_assert_eq!(jet_jacobian(&fj), dual_jacobian(&fd));
        let fj = residual(&rigid, &jet_seed(&xdot), &x.map(Jet64::<9>::from_re), &uu.map(Jet64::<9>::from_re));
        let fd = residual(&rigid, &dual_seed(&xdot), &x.map(DualSVec64::<9>::from_re), &uu.map(DualSVec64::<9>::from_re));
        prop_assert_eq!(jet_jacobian(&fj), dual_jacobian(&fd));
    }

    /// A jet padded beyond its unknowns (`Jet64<4>` for 3, as the level
    /// trims use it, and `Jet64<8>` for 6) through `ForwardDual`: the
    /// Jacobian of its seeded directions equals `DualSVec64`'s, and the
    /// padding directions stay exactly zero.
    #[test]
    fn padded_jets_match_dual_vec(
        u in 20.0f64..90.0, w in -10.0f64..15.0, q in -1.0f64..1.0,
        theta in -1.2f64..1.2,
        ctl in prop::array::uniform4(-0.3f64..0.3),
    ) {
        let ac = load(concat!(env!("CARGO_MANIFEST_DIR"), "/aircraft/trainer.toml")).unwrap();
        let rigid = ac.at_density(1.1);
        // unknowns (U, W, theta) of a longitudinal state
        let z = SVector::<f64, 3>::new(u, w, theta);
        let uu = SVector::<f64, 4>::from(ctl);
        fn run<J: ForwardDual<3>>(
            rigid: &flightlin::equations::RigidAircraft<&flightlin::buildup::BuildUp>,
            z: &SVector<f64, 3>,
            q: f64,
            uu: &SVector<f64, 4>,
        ) -> SVector<J, 9> {
            let s = J::seed_vector(z);
            let c = |v: f64| J::from(v);
            let x = SVector::<J, 9>::from_column_slice(&[
                s[0], c(0.0), s[1], c(0.0), c(q), c(0.0), c(0.0), s[2], c(0.0),
            ]);
            residual(rigid, &SVector::<J, 9>::from_element(c(0.0)), &x, &uu.map(c))
        }
        let fj = run::<Jet64<4>>(&rigid, &z, q, &uu);
        let fd = run::<DualSVec64<3>>(&rigid, &z, q, &uu);
        prop_assert_eq!(<Jet64<4> as ForwardDual<3>>::jacobian(&fj), dual_jacobian(&fd));
        for f in fj.iter() {
            prop_assert_eq!(f.eps.0[3], 0.0);
        }
        let z6 = SVector::<f64, 6>::from_column_slice(&[u, w, theta, ctl[0], ctl[1], ctl[2]]);
        let s8 = <Jet64<8> as ForwardDual<6>>::seed_vector(&z6);
        let s6 = dual_seed(&z6);
        for k in 0..6 {
            prop_assert_eq!(s8[k].re, s6[k].re);
            prop_assert_eq!(s8[k].partials(), std::array::from_fn(|i| if i == k { 1.0 } else { 0.0 }));
        }
    }
}

/// A constant jet has zero derivatives; `variable` seeds one direction.
#[test]
fn seeding() {
    let c = Jet64::<4>::from_re(2.5);
    assert_eq!(c.re, 2.5);
    assert_eq!(c.partials(), [0.0; 4]);
    let v = Jet64::<4>::variable(-1.0, 2);
    assert_eq!(v.partials(), [0.0, 0.0, 1.0, 0.0]);
    // out of range seeds nothing
    assert_eq!(Jet64::<4>::variable(1.0, 9).partials(), [0.0; 4]);
    // d/dx (x^2 sin x) at x = 0.7, by hand: 2x sin x + x^2 cos x
    let x = Jet64::<1>::variable(0.7, 0);
    let y = x * x * x.sin();
    let hand = 2.0 * 0.7 * 0.7f64.sin() + 0.49 * 0.7f64.cos();
    assert!((y.partials()[0] - hand).abs() < 1e-15);
}

/// The trims the jet now drives (three unknowns) give the published W2
/// values of `shared/bench/README.md` (agreeing between three tools to
/// 1e-13).
#[test]
fn level_trim_with_jets_matches_the_published_values() {
    let ac = load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/aircraft/trainer.toml"
    ))
    .unwrap();
    let t = trim(
        &ac,
        &FlightCondition::level(60.0, 1000.0),
        &TrimOptions::default(),
    )
    .unwrap();
    assert!((t.alpha - 1.532827555808268e-02).abs() < 1e-13);
    assert!((t.controls[1] - 2.736584991925854e-02).abs() < 1e-13);
    assert!((t.controls[0] - 4.710302326921375e-01).abs() < 1e-13);
}

/// `scalar::sin_cos` equals `sin_cos()` bit for bit at +0 and -0 (where it
/// skips the library) and elsewhere, for f64 and the first-order duals; a
/// second-order dual keeps `cos'' 0 = -1`.
#[test]
fn sin_cos_at_zero_is_exact() {
    use flightlin::scalar::sin_cos;
    use num_dual::{Dual2_64, Dual64};
    for x in [0.0f64, -0.0, 1e-300, 0.3, -2.0] {
        let (a, b) = sin_cos(x);
        let (c, d) = x.sin_cos();
        assert_eq!(
            (a.to_bits(), b.to_bits()),
            (c.to_bits(), d.to_bits()),
            "f64 at {x}"
        );
        let j = jet(x, [1.0, -2.5, 0.0]);
        let (a, b) = sin_cos(j);
        let (c, d) = j.sin_cos();
        assert_eq!(
            (a.re.to_bits(), b.re.to_bits()),
            (c.re.to_bits(), d.re.to_bits())
        );
        let jbits = |x: &Jet64<N>| x.partials().map(f64::to_bits);
        assert_eq!(jbits(&a), jbits(&c), "jet sin at {x}");
        assert_eq!(jbits(&b), jbits(&d), "jet cos at {x}");
        let v = dual(x, [1.0, -2.5, 0.0]);
        let (a, b) = sin_cos(v);
        let (c, d) = v.sin_cos();
        let bits = |x: &DualSVec64<N>| {
            let e = x.eps.unwrap_generic(nalgebra::Const::<N>, nalgebra::U1);
            (x.re.to_bits(), e.map(f64::to_bits))
        };
        assert_eq!(bits(&a), bits(&c), "dual sin at {x}");
        assert_eq!(bits(&b), bits(&d), "dual cos at {x}");
        let s = Dual64::from(x).derivative();
        let (a, b) = sin_cos(s);
        let (c, d) = s.sin_cos();
        assert_eq!((a.re, a.eps, b.re, b.eps), (c.re, c.eps, d.re, d.eps));
    }
    // second order: cos(x) = 1 - x^2/2 + ..., so d2/dx2 cos at 0 is -1
    let h = Dual2_64::from(0.0).derivative();
    let (_, c) = sin_cos(h);
    assert_eq!(c.v2, -1.0);
}
