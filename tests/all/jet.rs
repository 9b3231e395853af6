//! `Jet64<N>` (the dual number without `num-dual`'s optional derivative)
//! against `num-dual`'s `DualSVec64<N>`, the second method: every
//! arithmetic operation and elementary function on random operands, and
//! whole residual Jacobians of random aircraft states. The two types use
//! the same first-derivative formulas, so values and derivatives must agree
//! exactly (up to the sign of a zero, which `==` ignores), except where an
//! absent derivative (`None`), or a present zero partial, meets a
//! non-finite slope (the jet keeps a zero partial zero there).

use crate::common;

use flightlin::analysis::linearize::{jacobian_of as dual_jacobian, seed as dual_seed};
use flightlin::analysis::trim::{trim, FlightCondition, TrimOptions};
use flightlin::io::aircraft_file::buildup::load;
use flightlin::model::equations::residual;
use flightlin::model::jet::{jacobian_of as jet_jacobian, seed as jet_seed, ForwardDual, Jet64};
use flightlin::model::scalar::Scalar;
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
            rigid: &flightlin::model::equations::RigidAircraft<&flightlin::aero::buildup::BuildUp>,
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
/// values of `benches/README.md` (agreeing between three tools to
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

/// `scalar::sin_cos`, `atan2` and `asin` (values from the `libm` crate,
/// derivatives by the chain rule): for `f64` the values are libm's bit for
/// bit and within 1 ulp of the standard library's (glibc's); for the
/// first-order jets and duals the values are the same and every partial
/// equals `num-dual`'s own derivative (`x.sin_cos()`, `y.atan2(x)`,
/// `x.asin()`) to 2 ulp; the signs of zeros are kept (bit for bit); where
/// the derivative factor is not finite the value is `num-dual`'s (finite);
/// second-order duals take `num-dual`'s path (`cos'' 0 = -1`).
#[test]
fn elementary_functions_match_num_dual() {
    use flightlin::model::scalar::{asin, atan2, sin_cos};
    use num_dual::{Dual2_64, Dual64};
    let close = |a: f64, b: f64, what: &str| {
        assert!(
            a == b || (a - b).abs() <= 2.0 * f64::EPSILON * a.abs().max(b.abs()),
            "{what}: {a:e} against {b:e}"
        );
    };
    let djet = |a: &Jet64<N>, b: &Jet64<N>, what: &str| {
        close(a.re, b.re, what);
        for k in 0..N {
            close(a.eps.0[k], b.eps.0[k], what);
        }
    };
    let dvec = |a: &DualSVec64<N>, b: &DualSVec64<N>, what: &str| {
        let e = |x: &DualSVec64<N>| x.eps.unwrap_generic(nalgebra::Const::<N>, nalgebra::U1);
        close(a.re, b.re, what);
        let (ea, eb) = (e(a), e(b));
        for k in 0..N {
            close(ea[k], eb[k], what);
        }
    };
    for x in [0.0f64, -0.0, 1e-300, 0.3, -0.7, 0.9999, -2.0, 1e5] {
        // f64: libm's values, and within 1 ulp of glibc's
        let (a, b) = sin_cos(x);
        assert_eq!((a.to_bits(), b.to_bits()), {
            let (s, c) = libm::sincos(x);
            (s.to_bits(), c.to_bits())
        });
        let (c, d) = x.sin_cos();
        close(a, c, "sin");
        close(b, d, "cos");
        if x == 0.0 {
            assert_eq!(a.to_bits(), x.to_bits(), "sin keeps the sign of {x}");
        }
        let y = 0.4 - 0.3 * x;
        let t = atan2(x, y);
        assert_eq!(t.to_bits(), libm::atan2(x, y).to_bits());
        close(t, x.atan2(y), "atan2");
        if x.abs() <= 1.0 {
            assert_eq!(asin(x).to_bits(), libm::asin(x).to_bits());
            close(asin(x), x.asin(), "asin");
        }
        // first-order jets and duals: num-dual's derivatives
        let (jx, jy) = (jet(x, [1.0, -2.5, 0.0]), jet(y, [0.5, 3.0, 0.0]));
        let (a, b) = sin_cos(jx);
        let (c, d) = jx.sin_cos();
        djet(&a, &c, "jet sin");
        djet(&b, &d, "jet cos");
        djet(&atan2(jx, jy), &jx.atan2(jy), "jet atan2");
        let (vx, vy) = (dual(x, [1.0, -2.5, 0.0]), dual(y, [0.5, 3.0, 0.0]));
        let (a, b) = sin_cos(vx);
        let (c, d) = vx.sin_cos();
        dvec(&a, &c, "dual sin");
        dvec(&b, &d, "dual cos");
        dvec(&atan2(vx, vy), &vx.atan2(vy), "dual atan2");
        if x.abs() < 1.0 {
            djet(&asin(jx), &jx.asin(), "jet asin");
            dvec(&asin(vx), &vx.asin(), "dual asin");
        }
        let s = Dual64::from(x).derivative();
        let (a, b) = sin_cos(s);
        let (c, d) = s.sin_cos();
        for (p, q) in [(a.re, c.re), (a.eps, c.eps), (b.re, d.re), (b.eps, d.eps)] {
            close(p, q, "Dual64 sin_cos");
        }
    }
    // signs of zeros, bit for bit, for f64, jets and duals
    for z in [0.0f64, -0.0] {
        let j = jet(z, [1.0, -2.5, 0.0]);
        let d = dual(z, [1.0, -2.5, 0.0]);
        let one = jet(0.4, [0.5, 3.0, 0.0]);
        let oned = dual(0.4, [0.5, 3.0, 0.0]);
        for (what, v) in [
            ("asin f64", asin(z)),
            ("atan2 f64", atan2(z, 0.4)),
            ("sin f64", sin_cos(z).0),
            ("asin jet", asin(j).re),
            ("atan2 jet", atan2(j, one).re),
            ("sin jet", sin_cos(j).0.re),
            ("asin dual", asin(d).re),
            ("atan2 dual", atan2(d, oned).re),
            ("sin dual", sin_cos(d).0.re),
        ] {
            assert_eq!(v.to_bits(), z.to_bits(), "{what} at {z}");
        }
        // and the derivatives there: d asin = dx, d atan2(y, x) = dy / x
        djet(&asin(j), &j.asin(), "jet asin at zero");
        djet(&atan2(j, one), &j.atan2(one), "jet atan2 at zero");
    }
    // where the derivative factor is not finite the value stays num-dual's
    // (finite): atan2 at the origin and of an infinity, asin at +-1
    let o = jet(0.0, [1.0, 0.0, 0.0]);
    assert_eq!(atan2(o, o).re, 0.0f64.atan2(0.0));
    let inf = Jet64::<N>::from_re(f64::INFINITY);
    let c1 = jet(1.0, [0.0, 1.0, 0.0]);
    assert_eq!(atan2(inf, c1).re, std::f64::consts::FRAC_PI_2);
    assert_eq!(asin(c1).re, std::f64::consts::FRAC_PI_2);
    assert_eq!(asin(-c1).re, -std::f64::consts::FRAC_PI_2);
    let tiny = jet(1e-170, [1.0, 0.0, 0.0]);
    let tiny_x = jet(2e-170, [0.0, 1.0, 0.0]);
    assert_eq!(atan2(tiny, tiny_x).re, tiny.re.atan2(tiny_x.re));
    let dc = DualSVec64::<N>::from_re(1.0);
    assert_eq!(asin(dc).re, std::f64::consts::FRAC_PI_2);
    // second order: cos(x) = 1 - x^2/2 + ..., so d2/dx2 cos at 0 is -1
    let h = Dual2_64::from(0.0).derivative();
    let (_, c) = sin_cos(h);
    assert_eq!(c.v2, -1.0);
    let h = Dual2_64::from(0.5).derivative();
    // d2/dx2 asin = x / (1 - x^2)^(3/2)
    assert!((asin(h).v2 - 0.5 / 0.75f64.powf(1.5)).abs() < 1e-15);
}
