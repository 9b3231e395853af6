//! The coefficient build-up model: the shipped trainer against the bench
//! numbers and formulas, its dual-number Jacobians against finite
//! differences, tables, the aircraft-file reader and its errors.

use flightlin::aero::buildup::*;
use flightlin::analysis::linearize::{jacobian_of, seed, values};
use flightlin::analysis::trim::{trim, FlightCondition, TrimOptions};
use flightlin::io::aircraft_file::buildup::{load, parse, parse_monomial};
use flightlin::model::aerodynamics::{AeroModel, AirData, Ambient};
use flightlin::model::atmosphere;
use flightlin::model::scalar::Scalar;
use flightlin::Error;
use nalgebra::{SVector, Vector3};
use num_dual::Dual64;
use proptest::prelude::*;

const TRAINER: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/aircraft/trainer.toml");

fn trainer() -> NonlinearAircraft<BuildUp> {
    load(TRAINER).unwrap()
}

fn trainer_text() -> String {
    std::fs::read_to_string(TRAINER).unwrap()
}

/// A build-up using every feature: polynomial and product terms, 1-D and
/// 2-D tables (clamp and error), a table times a monomial, `_deg` keys,
/// the full alpha-beta rotation, an inclined thrust line below G with a
/// density exponent, and a product of inertia.
const RICH: &str = r#"
model = "buildup"
name = "rich"
[mass]
m = 1100.0
Jx = 1285.0
Jy = 1825.0
Jz = 2667.0
Jxz = 120.0
[geometry]
S = 16.2
b = 11.0
c = 1.49
[thrust]
Tmax = 2500.0
density_exponent = 0.75
direction = [0.998, 0.0, -0.0523]
position = [0.0, 0.0, 0.25]
[aero]
rotation = "alpha-beta"
[aero.CL]
const = 0.25
alpha = 4.6
"alpha^2" = -0.8
"alpha^3" = -2.0
qh = 3.9
adh = 1.7
de = 0.43
"alpha*de" = 0.2
[[aero.CL.tables]]
args = ["alpha"]
alpha_deg = [-10.0, 0.0, 5.0, 12.0]
values = [0.0, 0.0, 0.02, -0.1]
out_of_range = "clamp"
[aero.CD]
CD0 = 0.027
k = 0.054
"beta^2" = 0.3
"de^2" = 0.05
[aero.CY]
beta = -0.31
ph = -0.037
rh = 0.21
dr = 0.187
[aero.Cl]
beta = -0.089
ph = -0.47
rh = 0.096
da = -0.178
dr = 0.0147
"alpha*beta" = -0.1
[aero.Cm]
const = 0.04
alpha = -0.61
qh = -12.4
adh = -7.27
de = -1.12
[[aero.Cm.tables]]
args = ["alpha", "de"]
alpha = [-0.2, 0.0, 0.1, 0.3]
de_deg = [-20.0, 0.0, 20.0]
values = [[0.01, 0.0, -0.01], [0.0, 0.0, 0.0], [-0.01, 0.005, 0.0], [-0.03, -0.02, 0.01]]
out_of_range = "error"
[[aero.Cm.tables]]
args = ["alpha"]
alpha = [-0.2, 0.2]
values = [-1.0, 1.0]
times = "qh"
out_of_range = "clamp"
[aero.Cn]
beta = 0.065
ph = -0.03
rh = -0.099
da = -0.053
dr = -0.0657
"beta^3" = 0.2
[limits]
dT = [0.0, 1.0]
de_deg = [-25.0, 20.0]
da = [-0.35, 0.35]
dr = [-0.35, 0.35]
"#;

fn rich() -> NonlinearAircraft<BuildUp> {
    parse(RICH, "rich.toml", "rich").unwrap()
}

/// The gain of the term with exactly these factors and no table.
fn gain(c: &Coefficient, factors: &[(Variable, u8)]) -> Option<f64> {
    c.terms()
        .iter()
        .find(|t| t.table.is_none() && t.factors == factors)
        .map(|t| t.gain)
}

#[test]
fn trainer_file_has_exactly_the_bench_numbers() {
    let j: serde_json::Value =
        serde_json::from_str(include_str!("../../benches/trainer.json")).unwrap();
    let num = |v: &serde_json::Value| v.as_f64().unwrap();
    let ac = trainer();
    assert_eq!(ac.name, "trainer");
    assert_eq!(ac.g, 9.80665);
    assert_eq!(ac.mass.m, num(&j["mass"]));
    assert_eq!(ac.mass.jx, num(&j["inertia"]["Jx"]));
    assert_eq!(ac.mass.jy, num(&j["inertia"]["Jy"]));
    assert_eq!(ac.mass.jz, num(&j["inertia"]["Jz"]));
    assert_eq!(ac.mass.jxz, num(&j["inertia"]["Jxz"]));
    let g = &ac.aero.geometry;
    assert_eq!(
        (g.s, g.b, g.c),
        (
            num(&j["geometry"]["S"]),
            num(&j["geometry"]["b"]),
            num(&j["geometry"]["c"])
        )
    );
    assert_eq!(ac.geometry, *g);
    let t = &ac.aero.thrust;
    assert_eq!(t.tmax, num(&j["thrust"]["Tmax"]));
    assert_eq!(t.density_exponent, 1.0);
    assert_eq!(t.direction, Vector3::x());
    assert_eq!(t.position, Vector3::zeros());
    assert_eq!(ac.aero.rotation, WindToBody::Alpha);
    // every bench coefficient, by its name: C{L,Y,l,m,n} + suffix
    let m = &ac.aero;
    let coef = |prefix: &str| -> &Coefficient {
        match prefix {
            "CL" => &m.lift,
            "CY" => &m.side,
            "Cl" => &m.roll,
            "Cm" => &m.pitch,
            "Cn" => &m.yaw,
            _ => unreachable!(),
        }
    };
    let aero = j["aero"].as_object().unwrap();
    let mut counted = std::collections::HashMap::new();
    for (name, v) in aero {
        let v = num(v);
        match name.as_str() {
            "CD0" => assert_eq!(m.drag.cd0, v),
            "k" => assert_eq!(m.drag.k, v),
            _ => {
                let (p, suffix) = name.split_at(2);
                let factors: Vec<(Variable, u8)> = match suffix {
                    "0" => vec![],
                    "a" => vec![(Variable::Alpha, 1)],
                    "b" => vec![(Variable::Beta, 1)],
                    "p" => vec![(Variable::Ph, 1)],
                    "q" => vec![(Variable::Qh, 1)],
                    "r" => vec![(Variable::Rh, 1)],
                    "ad" => vec![(Variable::Adh, 1)],
                    "de" => vec![(Variable::De, 1)],
                    "da" => vec![(Variable::Da, 1)],
                    "dr" => vec![(Variable::Dr, 1)],
                    s => panic!("unexpected bench name {name} ({s})"),
                };
                assert_eq!(gain(coef(p), &factors), Some(v), "{name}");
                *counted.entry(p.to_string()).or_insert(0) += 1;
            }
        }
    }
    // and nothing else
    for p in ["CL", "CY", "Cl", "Cm", "Cn"] {
        assert_eq!(coef(p).terms().len(), counted[p], "{p} has extra terms");
    }
    assert!(m.drag.extra.terms().is_empty());
    for (i, name) in ["dT", "de", "da", "dr"].iter().enumerate() {
        let lim = &j["limits"][name];
        assert_eq!(ac.limits.lower[i], num(&lim[0]));
        assert_eq!(ac.limits.upper[i], num(&lim[1]));
    }
}

/// The bench README's trainer, written again from its formulas (f64).
fn bench_actions(air: &AirData<f64>) -> ([f64; 3], [f64; 3]) {
    // aero coefficients of trainer.json
    let (cl0, cla, clq, clad, clde) = (0.25, 4.6, 3.9, 1.7, 0.43);
    let (cd0, k) = (0.027, 0.054);
    let (cyb, cyp, cyr, cydr) = (-0.31, -0.037, 0.21, 0.187);
    let (clb, clp, clr, clda, cldr) = (-0.089, -0.47, 0.096, -0.178, 0.0147);
    let (cm0, cma, cmq, cmad, cmde) = (0.04, -0.61, -12.4, -7.27, -1.12);
    let (cnb, cnp, cnr, cnda, cndr) = (0.065, -0.03, -0.099, -0.053, -0.0657);
    let (s, b, c, tmax) = (16.2, 11.0, 1.49, 2500.0);
    let (u, v, w) = (air.v[0], air.v[1], air.v[2]);
    let (ud, wd) = (air.v_dot[0], air.v_dot[2]);
    let (p, q, r) = (air.omega[0], air.omega[1], air.omega[2]);
    let (dt, de, da, dr) = (
        air.controls[0],
        air.controls[1],
        air.controls[2],
        air.controls[3],
    );
    let rho = air.rho;
    let va = (u * u + v * v + w * w).sqrt();
    let alpha = w.atan2(u);
    let beta = (v / va).asin();
    let alphadot = (u * wd - w * ud) / (u * u + w * w);
    let qbar = rho * va * va / 2.0;
    let (ph, qh, rh, adh) = (
        p * b / (2.0 * va),
        q * c / (2.0 * va),
        r * b / (2.0 * va),
        alphadot * c / (2.0 * va),
    );
    let cl = cl0 + cla * alpha + clq * qh + clad * adh + clde * de;
    let cd = cd0 + k * cl * cl;
    let cy = cyb * beta + cyp * ph + cyr * rh + cydr * dr;
    let croll = clb * beta + clp * ph + clr * rh + clda * da + cldr * dr;
    let cm = cm0 + cma * alpha + cmq * qh + cmad * adh + cmde * de;
    let cn = cnb * beta + cnp * ph + cnr * rh + cnda * da + cndr * dr;
    let x = qbar * s * (-cd * alpha.cos() + cl * alpha.sin()) + dt * tmax * rho / 1.225;
    let y = qbar * s * cy;
    let z = qbar * s * (-cd * alpha.sin() - cl * alpha.cos());
    (
        [x, y, z],
        [qbar * s * b * croll, qbar * s * c * cm, qbar * s * b * cn],
    )
}

/// Random air data: speeds 20..100 m/s, angles within about +-25 deg, rates,
/// accelerations, controls and density of a normal flight.
fn air_data() -> impl Strategy<Value = [f64; 14]> {
    (
        (20.0f64..100.0, -10.0f64..10.0, -8.0f64..20.0),
        (-0.8f64..0.8, -0.8f64..0.8, -0.8f64..0.8),
        (-3.0f64..3.0, -3.0f64..3.0, -3.0f64..3.0),
        (0.0f64..1.0, -0.3f64..0.3, -0.3f64..0.3, -0.3f64..0.3),
        0.4f64..1.3,
    )
        .prop_map(|(v, w, vd, c, rho)| {
            [
                v.0, v.1, v.2, w.0, w.1, w.2, vd.0, vd.1, vd.2, c.0, c.1, c.2, c.3, rho,
            ]
        })
}

fn air_of<D: Scalar>(x: &SVector<D, 14>) -> AirData<D> {
    AirData::new(
        Vector3::new(x[0], x[1], x[2]),
        Vector3::new(x[3], x[4], x[5]),
        Vector3::new(x[6], x[7], x[8]),
        SVector::<D, 4>::new(x[9], x[10], x[11], x[12]),
        Ambient::density(x[13]),
    )
}

fn actions_vec<D: Scalar>(m: &BuildUp, x: &SVector<D, 14>) -> SVector<D, 6> {
    let a = m.actions(&air_of(x));
    SVector::<D, 6>::new(
        a.force[0],
        a.force[1],
        a.force[2],
        a.moment[0],
        a.moment[1],
        a.moment[2],
    )
}

fn check_jacobian(m: &BuildUp, x: &SVector<f64, 14>) -> std::result::Result<(), TestCaseError> {
    let fd_ = actions_vec(m, &seed(x));
    let j = jacobian_of(&fd_);
    let f0 = values(&fd_);
    prop_assert!((f0 - actions_vec(m, x)).norm() <= 1e-12 * (1.0 + f0.norm()));
    for k in 0..14 {
        // central differences of step 1e-4 (relative): truncation error
        // about h^2 f'''/6, and a rounding error eps |terms| / h small even
        // where an output is a small difference of large terms (a yawing
        // moment of 40 N m from terms of 1e4 N m, where a step of 1e-6 left
        // a rounding error of 1e-6 relative)
        let h = 1e-4 * (1.0 + x[k].abs());
        let at = |t: f64| {
            let mut xt = *x;
            xt[k] += t * h;
            actions_vec(m, &xt)
        };
        let (fp, fm) = (at(1.0), at(-1.0));
        let d = (fp - fm) / (2.0 * h);
        for i in 0..6 {
            let scale = 1.0 + j[(i, k)].abs() + f0[i].abs() * 1e-3;
            if (d[i] - j[(i, k)]).abs() <= 1e-6 * scale {
                continue;
            }
            // A central difference that disagrees is allowed only across a
            // kink (a table breakpoint or clamp edge within the step, such as
            // alpha = 0 at W = 0 of the rich model's tables): the exact
            // derivative is one-sided there (the crate's documented rule for
            // branches), so it must equal the second-order one-sided
            // difference of one side, and the two sides must differ by more
            // than their error (a kink, not an inaccurate derivative).
            let (fp2, fm2) = (at(2.0)[i], at(-2.0)[i]);
            // Richardson's extrapolation of the central difference (error
            // O(h^4)): a smooth but strongly curved output, such as the
            // thrust's density power (rho / 1.225)^n, leaves the plain central
            // difference a truncation error h^2 f''' / 6 above the bound
            let d2 = (fp2 - fm2) / (4.0 * h);
            let richardson = (4.0 * d[i] - d2) / 3.0;
            if (richardson - j[(i, k)]).abs() <= 1e-6 * scale {
                continue;
            }
            let forward = (-3.0 * f0[i] + 4.0 * fp[i] - fp2) / (2.0 * h);
            let backward = (3.0 * f0[i] - 4.0 * fm[i] + fm2) / (2.0 * h);
            let kink = (forward - backward).abs() > 2e-6 * scale;
            let one_sided = (forward - j[(i, k)])
                .abs()
                .min((backward - j[(i, k)]).abs())
                <= 1e-6 * scale;
            prop_assert!(
                kink && one_sided,
                "d f{i} / d x{k}: exact {:e}, central fd {:e}, forward {:e}, backward {:e}",
                j[(i, k)],
                d[i],
                forward,
                backward
            );
        }
    }
    Ok(())
}

/// The one case of `dual_jacobians_match_finite_differences` that proptest
/// found failing before the test knew of kinks (saved in
/// `tests/proptest-regressions/buildup.txt` too): at `W = 0` the rich
/// model's tables have a breakpoint at alpha = 0, so the derivative in `W`
/// is one-sided; it equals the backward or forward difference, and a
/// smooth direction (here `U`) still has to match the central one.
#[test]
fn jacobian_at_a_table_breakpoint_is_one_sided() {
    let mut x = [0.0; 14];
    x[0] = 76.3473339306286;
    x[1] = -9.988856175648122;
    x[13] = 0.4;
    let xv = SVector::<f64, 14>::from_row_slice(&x);
    let m = rich().aero;
    check_jacobian(&m, &xv).unwrap();
    // and the kink is real: central and exact differ in d X / d W
    let fd_ = actions_vec(&m, &seed(&xv));
    let j = jacobian_of(&fd_);
    let h = 1e-4;
    let (mut xp, mut xm) = (xv, xv);
    xp[2] += h;
    xm[2] -= h;
    let central = (actions_vec(&m, &xp)[0] - actions_vec(&m, &xm)[0]) / (2.0 * h);
    assert!(
        (central - j[(0, 2)]).abs() > 0.1,
        "{central} vs {}",
        j[(0, 2)]
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn trainer_is_the_bench_model(x in air_data()) {
        let ac = trainer();
        let xv = SVector::<f64, 14>::from_row_slice(&x);
        let got = actions_vec(&ac.aero, &xv);
        let (f, m) = bench_actions(&air_of(&xv));
        let want = SVector::<f64, 6>::new(f[0], f[1], f[2], m[0], m[1], m[2]);
        let scale = want.abs().max();
        prop_assert!((got - want).abs().max() <= 1e-13 * scale, "{got} vs {want}");
    }

    #[test]
    fn dual_jacobians_match_finite_differences(x in air_data()) {
        let xv = SVector::<f64, 14>::from_row_slice(&x);
        check_jacobian(&trainer().aero, &xv)?;
        check_jacobian(&rich().aero, &xv)?;
    }

    #[test]
    fn full_rotation_is_a_rotation(x in air_data()) {
        // With no thrust, the body force has the magnitude of the wind-axis
        // force (CD, CY, CL) qbar S; at zero sideslip both rotations agree.
        let mut m = rich().aero;
        m.thrust.tmax = 0.0;
        let xv = SVector::<f64, 14>::from_row_slice(&x);
        let air = air_of(&xv);
        let st = m.state(&air);
        let [cl, cd, cy, ..] = m.coefficients(&st.values);
        let qs = st.qbar * m.geometry.s;
        let f = m.actions(&air).force;
        let mag = qs * (cl * cl + cd * cd + cy * cy).sqrt();
        prop_assert!((f.norm() - mag).abs() <= 1e-12 * mag);
        let mut x0 = xv;
        x0[1] = 0.0; // V = 0: beta = 0
        let mut a = m.clone();
        a.rotation = WindToBody::Alpha;
        let fa = actions_vec(&a, &x0);
        let fb = actions_vec(&m, &x0);
        prop_assert!((fa - fb).abs().max() <= 1e-12 * fb.abs().max());
    }
}

#[test]
fn thrust_line_offset_and_density_exponent() {
    let mut m = trainer().aero;
    m.thrust = Thrust {
        tmax: 2000.0,
        density_exponent: 0.7,
        direction: Vector3::x(),
        position: Vector3::new(0.5, 0.0, 0.3),
    };
    let mut no_thrust = m.clone();
    no_thrust.thrust.tmax = 0.0;
    let air = AirData::new(
        Vector3::new(60.0, 0.0, 1.0),
        Vector3::zeros(),
        Vector3::zeros(),
        SVector::<f64, 4>::new(0.6, 0.0, 0.0, 0.0),
        Ambient::density(0.9),
    );
    let t = 0.6 * 2000.0 * (0.9f64 / 1.225).powf(0.7);
    let a = m.actions(&air);
    let b = no_thrust.actions(&air);
    assert!((a.force[0] - b.force[0] - t).abs() < 1e-9);
    assert!((a.force[2] - b.force[2]).abs() < 1e-9);
    // position x (T, 0, 0) = (0, z T, -y T): a thrust line below G pitches up
    assert!((a.moment[1] - b.moment[1] - 0.3 * t).abs() < 1e-9);
    assert!((a.moment[0] - b.moment[0]).abs() < 1e-12);
    assert!((a.moment[2] - b.moment[2]).abs() < 1e-12);
    // n = 1 is the bench's rho / 1.225 exactly
    let th = Thrust::along_x(2500.0);
    assert_eq!(th.magnitude(1.0, 1.1), 1.1 / 1.225 * 2500.0);
}

#[test]
fn one_dimensional_tables() {
    let t = Table1::new(
        "t",
        Variable::Alpha,
        vec![0.0, 1.0, 3.0],
        vec![1.0, 3.0, 2.0],
        OutOfRangePolicy::Clamp,
    )
    .unwrap();
    let d = |x: f64| {
        let r = t.eval(Dual64::from_re(x).derivative());
        (r.re, r.eps)
    };
    assert_eq!(d(0.0), (1.0, 2.0));
    assert_eq!(d(0.5), (2.0, 2.0));
    // at the interior breakpoint: the segment above
    assert_eq!(d(1.0), (3.0, -0.5));
    assert_eq!(d(2.0), (2.5, -0.5));
    // at the upper end: the last segment (from below)
    assert_eq!(d(3.0), (2.0, -0.5));
    // clamped outside: end values, derivative zero
    assert_eq!(d(-1.0), (1.0, 0.0));
    assert_eq!(d(4.0), (2.0, 0.0));
    // error policy: linear extrapolation while iterating, an error at the end
    let mut e = t.clone();
    e.policy = OutOfRangePolicy::Error;
    let r = e.eval(Dual64::from_re(4.0).derivative());
    assert_eq!((r.re, r.eps), (1.5, -0.5));
    let tab = Table::One(e);
    let mut vars = [0.0; N_VARIABLES];
    vars[Variable::Alpha.index()] = 4.0;
    assert!(matches!(tab.check(&vars), Err(Error::OutOfRange { field, .. }) if field == "alpha"));
    vars[Variable::Alpha.index()] = 1.0;
    assert!(tab.check(&vars).is_ok());
    let mut notes = Vec::new();
    tab.one_sided(&vars, &mut notes);
    assert_eq!(notes.len(), 1, "{notes:?}");
    // invalid tables are refused
    assert!(Table1::new(
        "t",
        Variable::Alpha,
        vec![0.0, 0.0],
        vec![1.0, 2.0],
        OutOfRangePolicy::Clamp
    )
    .is_err());
    assert!(Table1::new(
        "t",
        Variable::Alpha,
        vec![0.0, 1.0],
        vec![1.0],
        OutOfRangePolicy::Clamp
    )
    .is_err());
    assert!(Table1::new(
        "t",
        Variable::Alpha,
        vec![0.0],
        vec![1.0],
        OutOfRangePolicy::Clamp
    )
    .is_err());
}

#[test]
fn two_dimensional_tables_are_exact_on_bilinear_functions() {
    let f = |x: f64, y: f64| 0.3 - 1.2 * x + 0.7 * y + 2.5 * x * y;
    let xs = vec![-0.2, 0.0, 0.15, 0.4];
    let ys = vec![-0.3, 0.1, 0.3];
    let vals: Vec<f64> = xs
        .iter()
        .flat_map(|&x| ys.iter().map(move |&y| f(x, y)))
        .collect();
    let t = Table2::new(
        "t2",
        [Variable::Alpha, Variable::De],
        xs,
        ys,
        vals,
        OutOfRangePolicy::Error,
    )
    .unwrap();
    for (x, y) in [
        (0.05, 0.2),
        (-0.1, -0.1),
        (0.3, 0.25),
        (0.0, 0.1),
        (0.4, 0.3),
    ] {
        let vx = t.eval(Dual64::from_re(x).derivative(), Dual64::from_re(y));
        let vy = t.eval(Dual64::from_re(x), Dual64::from_re(y).derivative());
        assert!((vx.re - f(x, y)).abs() < 1e-14);
        assert!((vx.eps - (-1.2 + 2.5 * y)).abs() < 1e-12, "{x} {y}");
        assert!((vy.eps - (0.7 + 2.5 * x)).abs() < 1e-12);
    }
    let tab = Table::Two(t);
    let mut vars = [0.0; N_VARIABLES];
    vars[Variable::De.index()] = 0.5;
    assert!(matches!(tab.check(&vars), Err(Error::OutOfRange { field, .. }) if field == "de"));
}

#[test]
fn rich_file_loads_with_its_conversions() {
    let ac = rich();
    let m = &ac.aero;
    assert_eq!(m.rotation, WindToBody::AlphaBeta);
    assert!((m.thrust.direction.norm() - 1.0).abs() < 1e-15);
    assert_eq!(ac.mass.jxz, 120.0);
    assert_eq!(gain(&m.lift, &[(Variable::Alpha, 3)]), Some(-2.0));
    assert_eq!(
        gain(&m.lift, &[(Variable::Alpha, 1), (Variable::De, 1)]),
        Some(0.2)
    );
    assert_eq!(m.drag.extra.terms().len(), 2);
    // de_deg limits in radians
    assert!((ac.limits.lower[1] + 25f64.to_radians()).abs() < 1e-15);
    assert!((ac.limits.upper[1] - 20f64.to_radians()).abs() < 1e-15);
    // alpha_deg breakpoints in radians
    let t = m
        .lift
        .terms()
        .iter()
        .find_map(|t| t.table.as_ref())
        .unwrap();
    match t {
        Table::One(t) => assert!((t.x[3] - 12f64.to_radians()).abs() < 1e-15),
        _ => panic!("expected a 1-D table"),
    }
    assert_eq!(t.name(), "aero.CL.tables[0]");
    // a per-degree gain is converted to per radian
    let (f, scale) = parse_monomial("alpha_deg^2").unwrap();
    assert_eq!(f, vec![(Variable::Alpha, 2)]);
    assert!((scale - (180.0 / std::f64::consts::PI).powi(2)).abs() < 1e-9);
}

fn file_error(text: &str) -> String {
    match parse(text, "bad.toml", "bad") {
        Err(Error::File { path, reason }) => {
            assert_eq!(path, "bad.toml");
            reason
        }
        Err(other) => panic!("not a file error: {other:?}"),
        Ok(_) => panic!("accepted"),
    }
}

#[test]
fn file_errors_name_the_key() {
    let base = trainer_text();
    let cases: [(&str, &str, &str); 12] = [
        (
            "alpha = 4.6\nqh = 3.9",
            "alfa = 4.6\nqh = 3.9",
            "`aero.CL.alfa`",
        ),
        ("[geometry]", "[wings]\nspan = 1.0\n[geometry]", "`wings`"),
        ("Jxz = 0.0", "Jxz = 0.0\nJyz = 1.0", "`mass.Jyz`"),
        ("Tmax = 2500.0", "Tmax = \"big\"", "`thrust.Tmax`"),
        ("m = 1100.0", "", "`mass.m`"),
        (
            "rotation = \"alpha\"",
            "rotation = \"beta\"",
            "`aero.rotation`",
        ),
        ("dT = [0.0, 1.0]", "dT = [1.0, 0.0]", "`limits.dT`"),
        (
            "de = [-0.35, 0.35]",
            "de = [-0.35, 0.35]\nde_deg = [-20, 20]",
            "`limits.de`",
        ),
        ("qh = 3.9\nadh", "\"qh^4\" = 3.9\nadh", "`aero.CL.qh^4`"),
        ("qh = 3.9\nadh", "qh_deg = 3.9\nadh", "`aero.CL.qh_deg`"),
        (
            "qh = 3.9\nadh",
            "qh = 3.9\n\"alpha^1\" = 1.0\nadh",
            "`aero.CL.alpha^1`",
        ),
        ("model = \"buildup\"", "model = \"derivatives\"", "`model`"),
    ];
    for (from, to, key) in cases {
        assert!(base.contains(from), "{from}");
        let reason = file_error(&base.replacen(from, to, 1));
        assert!(reason.contains(key), "{key}: {reason}");
    }
    // a table without its policy, and with the wrong number of values
    let t = format!(
        "{base}\n[[aero.Cn.tables]]\nargs = [\"beta\"]\nbeta = [-0.1, 0.1]\nvalues = [0.0, 0.0]\n"
    );
    assert!(file_error(&t).contains("out_of_range"));
    let t = format!(
        "{base}\n[[aero.Cn.tables]]\nargs = [\"beta\"]\nbeta = [-0.1, 0.1]\nvalues = [0.0]\nout_of_range = \"clamp\"\n"
    );
    assert!(file_error(&t).contains("values"));
    let t = format!(
        "{base}\n[[aero.Cn.tables]]\nargs = [\"beta\"]\nbeta = [-0.1, 0.1]\nvalues = [0.0, 0.0]\nout_of_range = \"clamp\"\nextra = 1\n"
    );
    assert!(file_error(&t).contains("`aero.Cn.tables[0].extra`"));
    // not TOML at all, and a missing file
    assert!(file_error("this is = = not toml").contains("TOML"));
    assert!(matches!(
        load("/nonexistent/x.toml"),
        Err(Error::File { .. })
    ));
    // a non-physical inertia names the field
    let reason = file_error(&base.replacen("Jy = 1825.0", "Jy = -1.0", 1));
    assert!(reason.contains("mass.Jy"), "{reason}");
}

#[test]
fn tables_in_a_trim_report_breakpoints_and_range_errors() {
    // A Cn(beta) table with a breakpoint at beta = 0: a symmetric trim sits
    // on it, and says so.
    let text = format!(
        "{}\n[[aero.Cn.tables]]\nargs = [\"beta\"]\nbeta = [-0.1, 0.0, 0.1]\nvalues = [-0.01, 0.0, 0.006]\nout_of_range = \"clamp\"\n",
        trainer_text()
    );
    let ac = parse(&text, "t.toml", "t").unwrap();
    let r = trim(
        &ac,
        &FlightCondition::level(60.0, 1000.0),
        &TrimOptions::default(),
    )
    .unwrap();
    assert!(
        r.one_sided
            .iter()
            .any(|s| s.contains("aero.Cn.tables[0]") && s.contains("beta")),
        "{:?}",
        r.one_sided
    );
    // A CL(alpha) table with the error policy over [-0.1, 0.1]: a slow trim
    // needs more alpha and is refused with the table named.
    let text = format!(
        "{}\n[[aero.CL.tables]]\nargs = [\"alpha\"]\nalpha = [-0.1, 0.1]\nvalues = [0.0, 0.0]\nout_of_range = \"error\"\n",
        trainer_text()
    );
    let ac = parse(&text, "t.toml", "t").unwrap();
    assert!(trim(
        &ac,
        &FlightCondition::level(60.0, 1000.0),
        &TrimOptions::default()
    )
    .is_ok());
    match trim(
        &ac,
        &FlightCondition::level(30.0, 1000.0),
        &TrimOptions::default(),
    ) {
        Err(Error::OutOfRange { field, reason, .. }) => {
            assert_eq!(field, "alpha");
            assert!(reason.contains("aero.CL.tables[0]"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn nonlinear_aircraft_at_an_altitude() {
    let ac = trainer();
    let r = ac.at_altitude(1000.0).unwrap();
    assert_eq!(r.rho, atmosphere::density::<f64>(1000.0));
    assert_eq!(r.g, ac.g);
    assert_eq!(r.mass, ac.mass);
    assert!(
        matches!(ac.at_altitude(-5.0), Err(Error::OutOfRange { field, .. }) if field == "altitude")
    );
    assert!(ac.validate().is_ok());
    let l = ControlLimits::default();
    assert!(l
        .check(&SVector::<f64, 4>::new(0.5, 1.0, -1.0, 2.0))
        .is_ok());
    assert!(matches!(
        ac.limits.check(&SVector::<f64, 4>::new(0.5, 0.4, 0.0, 0.0)),
        Err(Error::OutOfRange { field, .. }) if field == "de"
    ));
}
