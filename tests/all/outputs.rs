//! Outputs and their exact `C`, `D`: against central finite differences of
//! the f64 output functions (with `x'` from the linear model, and from the
//! nonlinear residual), against hand formulas at a level reference, and
//! against kinematic identities that hold at any reference.

use crate::common;

use common::{aircraft_with, derivative_table, general_reference, symmetric_reference, CASES};
use flightlin::aero::stability_derivatives::{arg, coef, DerivativeAircraft, LinearAero};
use flightlin::analysis::linearize::{
    jacobians, linearize_aircraft, reference_xdot, Linearization,
};
use flightlin::analysis::outputs::*;
use flightlin::io::aircraft_file::default_aircraft;
use flightlin::model::equations::{residual, state, RigidAircraft, StateVector};
use flightlin::Error;
use nalgebra::{DMatrix, SVector};
use proptest::prelude::*;

struct Setup {
    ac: RigidAircraft<LinearAero>,
    lin: Linearization<9, 4>,
    xd0: StateVector<f64>,
    x0: StateVector<f64>,
    u0: SVector<f64, 4>,
    c: DMatrix<f64>,
    d: DMatrix<f64>,
}

fn setup(dac: &DerivativeAircraft) -> Setup {
    let ac = dac.rigid_aircraft();
    let x0 = dac.reference.x0();
    let u0 = SVector::zeros();
    let lin = linearize_aircraft(&ac, &x0, &u0).unwrap();
    let xd0 = reference_xdot(&x0).unwrap();
    let (c, d) = output_matrices(&ac, &lin, &Output::ALL, &xd0, &x0, &u0).unwrap();
    Setup {
        ac,
        lin,
        xd0,
        x0,
        u0,
        c,
        d,
    }
}

/// The outputs at `(x0 + dx, u0 + du)` with `x' = x0' + A dx + B du`.
fn y_linear_xdot(s: &Setup, dx: &StateVector<f64>, du: &SVector<f64, 4>) -> Vec<f64> {
    let xd = s.xd0 + s.lin.a * dx + s.lin.b * du;
    output_values(&s.ac, &Output::ALL, &xd, &(s.x0 + dx), &(s.u0 + du))
}

/// The outputs at `(x, u)` with the nonlinear `x'` solving `F(x', x, u) = 0`
/// (the residual is affine in `x'`: `x' = -M(x, u)^-1 F(0, x, u)`).
fn y_nonlinear(s: &Setup, dx: &StateVector<f64>, du: &SVector<f64, 4>) -> Vec<f64> {
    let (x, u) = (s.x0 + dx, s.u0 + du);
    let z = StateVector::zeros();
    let (m, _, _) = jacobians(&s.ac, &z, &x, &u);
    let f0 = residual(&s.ac, &z, &x, &u);
    let xd = -(m.try_inverse().unwrap() * f0);
    output_values(&s.ac, &Output::ALL, &xd, &x, &u)
}

/// Central differences of `y` with respect to each state and input.
fn central(
    s: &Setup,
    y: impl Fn(&Setup, &StateVector<f64>, &SVector<f64, 4>) -> Vec<f64>,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let p = Output::ALL.len();
    let mut c = DMatrix::zeros(p, 9);
    let mut d = DMatrix::zeros(p, 4);
    for j in 0..9 {
        let h = 1e-6 * s.x0[j].abs().max(1.0);
        let mut dx = StateVector::zeros();
        dx[j] = h;
        let (yp, ym) = (
            y(s, &dx, &SVector::zeros()),
            y(s, &(-dx), &SVector::zeros()),
        );
        for i in 0..p {
            c[(i, j)] = (yp[i] - ym[i]) / (2.0 * h);
        }
    }
    for j in 0..4 {
        let h = 1e-6;
        let mut du = SVector::<f64, 4>::zeros();
        du[j] = h;
        let (yp, ym) = (
            y(s, &StateVector::zeros(), &du),
            y(s, &StateVector::zeros(), &(-du)),
        );
        for i in 0..p {
            d[(i, j)] = (yp[i] - ym[i]) / (2.0 * h);
        }
    }
    (c, d)
}

/// Largest difference of rows `i` of (C, D) relative to the row's scale.
fn worst_row_error(
    c: &DMatrix<f64>,
    d: &DMatrix<f64>,
    fc: &DMatrix<f64>,
    fd: &DMatrix<f64>,
) -> (usize, f64) {
    let mut worst = (0, 0.0);
    for i in 0..c.nrows() {
        let scale = c.row(i).amax().max(d.row(i).amax()).max(1e-12);
        let e = (c.row(i) - fc.row(i))
            .amax()
            .max((d.row(i) - fd.row(i)).amax())
            / scale;
        if e > worst.1 {
            worst = (i, e);
        }
    }
    worst
}

fn row_of(s: &Setup, o: Output) -> (Vec<f64>, Vec<f64>) {
    let i = Output::ALL.iter().position(|x| *x == o).unwrap();
    (
        s.c.row(i).iter().copied().collect(),
        s.d.row(i).iter().copied().collect(),
    )
}

fn assert_row(got: &[f64], want: &[f64], tol: f64, what: &str) {
    let scale = want
        .iter()
        .chain(got)
        .fold(1e-300f64, |m, x| m.max(x.abs()));
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= tol * scale,
            "{what}[{k}]: dual {g:e}, hand {w:e} (scale {scale:e})"
        );
    }
}

/// Hand rows valid at any reference, from the airspeed, angles and
/// kinematics: `alpha = atan2(W, U)`, `Va = |v|`, `beta = asin(V/Va)`,
/// climb rate and flight-path angle; and the load factors from the force
/// equations (2.36b-c): `nz = -(W' + pV - qU)/g + cos(theta) cos(phi)`,
/// `ny = (V' + rU - pW)/g - cos(theta) sin(phi)`.
fn check_identities(s: &Setup, tol: f64) {
    let x = &s.x0;
    let (u, v, w) = (x[state::U], x[state::V], x[state::W]);
    let (p, q, r) = (x[state::P], x[state::Q], x[state::R]);
    let (sf, cf) = x[state::PHI].sin_cos();
    let (st, ct) = x[state::THETA].sin_cos();
    let va = (u * u + v * v + w * w).sqrt();
    let g = s.ac.g;
    let e = |k: usize| {
        let mut z = vec![0.0; 9];
        z[k] = 1.0;
        z
    };
    let lin = |rows: &[(f64, Vec<f64>)]| {
        let mut out = vec![0.0; 9];
        for (a, v) in rows {
            for k in 0..9 {
                out[k] += a * v[k];
            }
        }
        out
    };
    let zero4 = vec![0.0; 4];
    // alpha
    let uw2 = u * u + w * w;
    let want = lin(&[(-w / uw2, e(state::U)), (u / uw2, e(state::W))]);
    let (c, d) = row_of(s, Output::Alpha);
    assert_row(&c, &want, tol, "C_alpha");
    assert_row(&d, &zero4, tol, "D_alpha");
    // airspeed
    let want_va = lin(&[
        (u / va, e(state::U)),
        (v / va, e(state::V)),
        (w / va, e(state::W)),
    ]);
    let (c, _) = row_of(s, Output::Airspeed);
    assert_row(&c, &want_va, tol, "C_Va");
    // beta = asin(V/Va): d beta = (dV/Va - V dVa/Va^2) / cos(beta)
    let cb = (1.0 - (v / va).powi(2)).sqrt();
    let mut want = lin(&[(1.0 / (va * cb), e(state::V))]);
    for k in 0..9 {
        want[k] -= v / (va * va * cb) * want_va[k];
    }
    let (c, _) = row_of(s, Output::Beta);
    assert_row(&c, &want, tol, "C_beta");
    // climb rate
    let want_h = lin(&[
        (st, e(state::U)),
        (-sf * ct, e(state::V)),
        (-cf * ct, e(state::W)),
        (-v * cf * ct + w * sf * ct, e(state::PHI)),
        (u * ct + v * sf * st + w * cf * st, e(state::THETA)),
    ]);
    let (c, _) = row_of(s, Output::ClimbRate);
    assert_row(&c, &want_h, tol, "C_hdot");
    // gamma = asin(hdot/Va)
    let hd = u * st - v * sf * ct - w * cf * ct;
    let cg = (1.0 - (hd / va).powi(2)).sqrt();
    let want: Vec<f64> = (0..9)
        .map(|k| (want_h[k] / va - hd * want_va[k] / (va * va)) / cg)
        .collect();
    let (c, _) = row_of(s, Output::Gamma);
    assert_row(&c, &want, tol, "C_gamma");
    // nz from the Z equation
    let aw: Vec<f64> = (0..9).map(|k| s.lin.a[(state::W, k)]).collect();
    let want = lin(&[
        (-1.0 / g, aw),
        (-p / g, e(state::V)),
        (-v / g, e(state::P)),
        (q / g, e(state::U)),
        (u / g, e(state::Q)),
        (-st * cf, e(state::THETA)),
        (-ct * sf, e(state::PHI)),
    ]);
    let want_d: Vec<f64> = (0..4).map(|k| -s.lin.b[(state::W, k)] / g).collect();
    let (c, d) = row_of(s, Output::Nz);
    assert_row(&c, &want, tol, "C_nz");
    assert_row(&d, &want_d, tol, "D_nz");
    // ny from the Y equation
    let av: Vec<f64> = (0..9).map(|k| s.lin.a[(state::V, k)]).collect();
    let want = lin(&[
        (1.0 / g, av),
        (r / g, e(state::U)),
        (u / g, e(state::R)),
        (-p / g, e(state::W)),
        (-w / g, e(state::P)),
        (st * sf, e(state::THETA)),
        (-ct * cf, e(state::PHI)),
    ]);
    let want_d: Vec<f64> = (0..4).map(|k| s.lin.b[(state::V, k)] / g).collect();
    let (c, d) = row_of(s, Output::Ny);
    assert_row(&c, &want, tol, "C_ny");
    assert_row(&d, &want_d, tol, "D_ny");
    // the values of the load factors at the reference (v' = 0)
    let y = output_values(&s.ac, &Output::ALL, &s.xd0, &s.x0, &s.u0);
    let nz = y[Output::ALL.iter().position(|o| *o == Output::Nz).unwrap()];
    let ny = y[Output::ALL.iter().position(|o| *o == Output::Ny).unwrap()];
    let nz_want = (q * u - p * v) / g + ct * cf;
    let ny_want = (r * u - p * w) / g - ct * sf;
    assert!(
        (nz - nz_want).abs() < 1e-10 * nz_want.abs().max(1.0),
        "nz {nz} vs {nz_want}"
    );
    assert!(
        (ny - ny_want).abs() < 1e-10 * ny_want.abs().max(1.0),
        "ny {ny} vs {ny_want}"
    );
    // states: C = e_j, D = 0
    for j in 0..9 {
        let (c, d) = row_of(s, Output::state(j).unwrap());
        assert_row(&c, &e(j), 0.0, "C_state");
        assert_row(&d, &zero4, 0.0, "D_state");
    }
}

/// The chapter's model (2.87): `nz = -qbar S CZ / (m g)`, `ny = qbar S CY /
/// (m g)`, with `CZ` affine in the nondimensional arguments; the `v'`
/// arguments carry `A` and `B` into `C` and `D`.
fn check_model_load_factors(dac: &DerivativeAircraft, s: &Setup) {
    let t = &dac.derivatives.values;
    let v = dac.reference.speed;
    let (b, c) = (dac.geometry.b, dac.geometry.c);
    let k = dac.reference.qbar() * dac.geometry.s / (dac.mass.m * dac.reference.g);
    for (out, cf, sign) in [(Output::Nz, coef::CZ, -1.0), (Output::Ny, coef::CY, 1.0)] {
        let d = |a: usize| t[(cf, a)];
        let mut want = vec![0.0; 9];
        let mut want_d = vec![0.0; 4];
        let direct = [
            (state::U, d(arg::U) / v),
            (state::V, d(arg::BETA) / v),
            (state::W, d(arg::ALPHA) / v),
            (state::P, d(arg::P) * b / (2.0 * v)),
            (state::Q, d(arg::Q) * c / (2.0 * v)),
            (state::R, d(arg::R) * b / (2.0 * v)),
        ];
        for (j, val) in direct {
            want[j] += sign * k * val;
        }
        for (i, a) in [arg::DT, arg::DE, arg::DA, arg::DR].iter().enumerate() {
            want_d[i] += sign * k * d(*a);
        }
        let rates = [
            (state::U, d(arg::UDOT) * c),
            (state::V, d(arg::BETADOT) * b),
            (state::W, d(arg::ALPHADOT) * c),
        ];
        for (row, coef_len) in rates {
            let f = sign * k * coef_len / (2.0 * v * v);
            for (j, w) in want.iter_mut().enumerate() {
                *w += f * s.lin.a[(row, j)];
            }
            for (j, w) in want_d.iter_mut().enumerate() {
                *w += f * s.lin.b[(row, j)];
            }
        }
        let (cr, dr) = row_of(s, out);
        assert_row(&cr, &want, 1e-10, "C_load");
        assert_row(&dr, &want_d, 1e-10, "D_load");
    }
}

fn level_aircraft(alpha: f64) -> DerivativeAircraft {
    let mut ac = default_aircraft().unwrap();
    ac.reference.alpha = alpha;
    ac.reference.theta = alpha; // level: gamma = theta - alpha = 0
    ac
}

#[test]
fn hand_values_at_a_level_reference_in_body_axes() {
    let dac = level_aircraft(0.08);
    let s = setup(&dac);
    let v = dac.reference.speed;
    let (u0, w0) = (v * 0.08f64.cos(), v * 0.08f64.sin());
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-14 * b.abs().max(1e-300);
    let (c, _) = row_of(&s, Output::Alpha);
    assert!(close(c[state::W], u0 / (v * v)), "d alpha/dW = U0/V^2");
    assert!(close(c[state::U], -w0 / (v * v)), "d alpha/dU = -W0/V^2");
    let (c, _) = row_of(&s, Output::Airspeed);
    assert!(
        close(c[state::U], u0 / v) && close(c[state::W], w0 / v),
        "dVa/dU = U0/V"
    );
    assert_eq!(c[state::V], 0.0);
    let (c, _) = row_of(&s, Output::Beta);
    assert!(close(c[state::V], 1.0 / v), "d beta/dV = 1/V");
    // wings level, no sideslip: gamma = theta - alpha, row by row
    let (cg, dg) = row_of(&s, Output::Gamma);
    let (ct, _) = row_of(&s, Output::Theta);
    let (ca, _) = row_of(&s, Output::Alpha);
    for k in 0..9 {
        assert!((cg[k] - (ct[k] - ca[k])).abs() < 1e-15, "gamma row {k}");
    }
    assert!(dg.iter().all(|x| *x == 0.0));
    // climb rate: dh' = sin(theta0) dU - cos(theta0) dW + Va dtheta
    let (ch, _) = row_of(&s, Output::ClimbRate);
    let th = 0.08f64;
    assert!(close(ch[state::U], th.sin()) && close(ch[state::W], -th.cos()));
    assert!(close(ch[state::THETA], v));
    // nz = cos(theta0) in level flight, body axes
    let y = output_values(&s.ac, &Output::ALL, &s.xd0, &s.x0, &s.u0);
    assert!(
        (y[5] - th.cos()).abs() < 1e-12,
        "nz = {} in level flight",
        y[5]
    );
    assert!(
        y[6].abs() < 1e-12 && y[3].abs() < 1e-15,
        "ny = 0, gamma = 0"
    );
    check_identities(&s, 1e-12);
    check_model_load_factors(&dac, &s);
}

#[test]
fn nz_is_one_in_level_flight_in_stability_axes() {
    let s = setup(&level_aircraft(0.0));
    let nz = output_value(&s.ac, Output::Nz, &s.xd0, &s.x0, &s.u0);
    assert!((nz - 1.0).abs() < 1e-12, "nz = {nz}");
}

#[test]
fn names_units_and_aliases() {
    for o in Output::ALL {
        assert_eq!(Output::from_name(o.name()).unwrap(), o);
        assert!(!o.unit().is_empty() && !o.description().is_empty());
    }
    assert_eq!(
        Output::from_name("V").unwrap(),
        Output::V,
        "V is the body velocity state"
    );
    assert_eq!(Output::from_name("airspeed").unwrap(), Output::Airspeed);
    assert_eq!(Output::from_name("climb_rate").unwrap(), Output::ClimbRate);
    assert_eq!(Output::state(state::Q), Some(Output::Q));
    assert_eq!(Output::state(9), None);
    assert_eq!(Output::Q.state_index(), Some(state::Q));
    assert_eq!(Output::Nz.state_index(), None);
    assert_eq!(Output::Nz.unit(), "1");
    match Output::from_name("alpah") {
        Err(Error::InvalidParameter { reason, .. }) => {
            assert!(reason.contains("`alpha`"), "{reason}")
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_model_carries_names_and_units() {
    let ss = derivative_aircraft_model(&default_aircraft().unwrap(), &Output::ALL).unwrap();
    assert_eq!(ss.dims(), (9, 4, 16));
    assert_eq!(ss.outputs[0], "Va");
    assert_eq!(ss.output_units[0], "m/s");
    assert_eq!(ss.states[2], "W");
    assert_eq!(ss.input_units[1], "rad");
    assert_eq!(ss.output_index("nz").unwrap(), 5);
    assert!(ss.output_index("nx").is_err());
    assert!(ss.input_index("de").is_ok());
    let mut bad = ss.clone();
    bad.c = DMatrix::zeros(3, 9);
    assert!(bad.validate().is_err());
}

#[test]
fn refuses_what_has_no_derivative() {
    let mut dac = default_aircraft().unwrap();
    dac.reference.g = 0.0;
    let r = derivative_aircraft_model(&dac, &[Output::Nz]);
    assert!(
        matches!(r, Err(Error::InvalidParameter { ref field, .. }) if field == "g"),
        "{r:?}"
    );
    // g = 0 does not matter to the other outputs
    assert!(derivative_aircraft_model(&dac, &[Output::Alpha, Output::Q]).is_ok());
    // zero airspeed: alpha, beta, Va have no derivative
    let dac = default_aircraft().unwrap();
    let ac = dac.rigid_aircraft();
    let x0 = StateVector::zeros();
    let r = aircraft_model(&ac, &x0, &SVector::zeros(), &[Output::Alpha]);
    assert!(matches!(r, Err(Error::OutOfRange { .. })), "{r:?}");
    assert!(aircraft_model(&ac, &x0, &SVector::zeros(), &[Output::Q, Output::Nz]).is_ok());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(CASES))]

    /// `C`, `D` by dual numbers equal central differences of the f64 output
    /// functions, with `x'` from the linear model and with the nonlinear
    /// `x'` of the residual, at general references (sideslip, bank, rates)
    /// and full derivative tables (udot, betadot, alphadot, off-chessboard).
    #[test]
    fn c_d_match_central_differences(
        dac in aircraft_with(general_reference(), derivative_table(false, true))
    ) {
        let s = setup(&dac);
        for (kind, (fc, fd)) in [
            ("linear x'", central(&s, y_linear_xdot)),
            ("nonlinear x'", central(&s, y_nonlinear)),
        ] {
            let (i, e) = worst_row_error(&s.c, &s.d, &fc, &fd);
            prop_assert!(e < 1e-6, "{}: output {} off by {:e} relative", kind, Output::ALL[i].name(), e);
        }
    }

    /// The kinematic identities and the model's load-factor formulas hold
    /// at every reference.
    #[test]
    fn hand_rows_at_general_references(
        dac in aircraft_with(general_reference(), derivative_table(false, true))
    ) {
        let s = setup(&dac);
        check_identities(&s, 1e-10);
        check_model_load_factors(&dac, &s);
    }

    /// At symmetric wings-level references `gamma = theta - alpha` exactly,
    /// so its row is the difference of theirs.
    #[test]
    fn gamma_is_theta_minus_alpha_when_wings_level(
        dac in aircraft_with(symmetric_reference(), derivative_table(true, true))
    ) {
        let s = setup(&dac);
        let (cg, _) = row_of(&s, Output::Gamma);
        let (ct, _) = row_of(&s, Output::Theta);
        let (ca, _) = row_of(&s, Output::Alpha);
        for k in 0..9 {
            prop_assert!((cg[k] - (ct[k] - ca[k])).abs() < 1e-12 * (1.0 + ca[k].abs()));
        }
    }
}
