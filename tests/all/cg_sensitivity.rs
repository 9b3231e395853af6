//! Eigenvalue sensitivities with respect to the position of the centre of
//! gravity, checked by methods that do not use `flightlin::analysis::sensitivity`'s
//! CG transfer:
//!
//! 1. a *second model*: the equations of motion about the pole P, (2.23)
//!    (`rigid_body::PoleMass`), with P the point the derivatives are given
//!    at and G at `d` from it, the derivative model evaluated with P's own
//!    motion (no velocity or moment transfer written anywhere), its
//!    reference coefficients solved from its own residual; its eigenvalues
//!    at a moved CG equal those of `CgShifted`, and their central finite
//!    differences equal the hyper-dual sensitivities;
//! 2. the textbook CG-shift rule `Cm_alpha(G) = Cm_alpha + CZ_alpha dx / c -
//!    CX_alpha dz / c` (with `h` positive aft, `dh = -dx/c`, Nelson 1998
//!    ch. 2: `Cm_alpha - CZ_alpha dh`) and the other first-order transfer
//!    rules, derived by hand below, against `dK/dp`, `dM/dp`;
//! 3. symmetry: `dy` only couples, so its first-order effect on the decoupled
//!    eigenvalues is zero.

use crate::common;

use flightlin::aero::stability_derivatives::{arg, coef, DerivativeAircraft, LinearAero};
use flightlin::analysis::chapter::ChapterScaling;
use flightlin::analysis::eigen::eigenvalues;
use flightlin::analysis::linearize::{jacobians, reference_xdot, state_space, ImplicitSystem};
use flightlin::analysis::sensitivity::*;
use flightlin::io::aircraft_file::default_aircraft;
use flightlin::model::aerodynamics::{AeroModel, AirData, Ambient};
use flightlin::model::equations::{residual, row, state, N_STATES};
use flightlin::model::gravity::gravity_body_p;
use flightlin::model::kinematics::s321;
use flightlin::model::rigid_body::{cross, mat_vec, PoleMass};
use flightlin::model::scalar::{lift, Scalar};
use nalgebra::{SMatrix, SVector, Vector3, Vector6};

/// The aircraft written about the pole P (the point its derivatives are
/// given at), with G at `d` (m, body axes) from P: state `(v_P, omega, e)`,
/// residual rows (2.23) and the kinematic rows of (2.36).
struct PoleForm {
    pole_mass: PoleMass,
    d: Vector3<f64>,
    weight: f64,
    rho: f64,
    aero: LinearAero,
}

impl PoleForm {
    fn new(ac: &DerivativeAircraft, d: Vector3<f64>) -> (Self, SVector<f64, 9>) {
        let r = &ac.reference;
        // P's reference velocity: v_P0 = v_G0 - omega0 x d
        let v_p0 = r.v0() - cross(&r.omega0(), &d);
        let mut aero = ac.aero();
        aero.v0 = v_p0;
        aero.cf0 = Vector3::zeros();
        aero.cm0 = Vector3::zeros();
        let mut pf = PoleForm {
            pole_mass: PoleMass::about_pole(&ac.mass, &d),
            d,
            weight: ac.mass.m * r.g,
            rho: r.rho,
            aero,
        };
        let mut x0 = r.x0();
        for k in 0..3 {
            x0[state::U + k] = v_p0[k];
        }
        // the reference coefficients: with none, the residual is minus the
        // aerodynamic action the equilibrium needs
        let f = pf.residual(&reference_xdot(&x0).unwrap(), &x0, &SVector::zeros());
        let qs = pf.aero.qbar_s;
        let dd = ac.geometry.d();
        pf.aero.cf0 = Vector3::new(f[0], f[1], f[2]) / qs;
        pf.aero.cm0 = Vector3::new(f[3] / dd[0], f[4] / dd[1], f[5] / dd[2]) / qs;
        (pf, x0)
    }
}

impl ImplicitSystem<9, 4> for PoleForm {
    fn residual<D: Scalar>(
        &self,
        xdot: &SVector<D, 9>,
        x: &SVector<D, 9>,
        u: &SVector<D, 4>,
    ) -> SVector<D, 9> {
        let v = Vector3::new(x[0], x[1], x[2]);
        let om = Vector3::new(x[3], x[4], x[5]);
        let e = Vector3::new(x[6], x[7], x[8]);
        let vd = Vector3::new(xdot[0], xdot[1], xdot[2]);
        let ed = Vector3::new(xdot[6], xdot[7], xdot[8]);
        let act = self.aero.actions(&AirData::new(
            v,
            om,
            vd,
            *u,
            Ambient::density(lift(self.rho)),
        ));
        let fg = gravity_body_p(lift::<D>(self.weight), &e);
        // gravity acts at G: its moment about P is d x f_g
        let mg = cross(&self.d.map(lift::<D>), &fg);
        let mut rp = Vector6::<D>::zeros();
        for k in 0..3 {
            rp[k] = act.force[k] + fg[k];
            rp[3 + k] = act.moment[k] + mg[k];
        }
        let w = Vector6::new(x[0], x[1], x[2], x[3], x[4], x[5]);
        let wd = Vector6::new(xdot[0], xdot[1], xdot[2], xdot[3], xdot[4], xdot[5]);
        let r6 = self.pole_mass.residual(&wd, &w, &rp);
        let se = mat_vec(&s321(&e), &ed);
        let kin = se - om;
        let mut f = SVector::<D, 9>::zeros();
        for k in 0..6 {
            f[k] = r6[k];
        }
        for k in 0..3 {
            f[6 + k] = kin[k];
        }
        f
    }
}

fn pole_form_eigenvalues(ac: &DerivativeAircraft, d: Vector3<f64>) -> Vec<(f64, f64)> {
    let (pf, x0) = PoleForm::new(ac, d);
    let xd0 = reference_xdot(&x0).unwrap();
    // P's reference residual is zero by construction of cf0, cm0
    assert!(pf.residual(&xd0, &x0, &SVector::zeros()).amax() < 1e-9);
    let (m, k, u) = jacobians(&pf, &xd0, &x0, &SVector::zeros());
    eigenvalues(&state_space(&m, &k, &u).unwrap().0)
}

fn nearest(v: &[(f64, f64)], e: (f64, f64)) -> (f64, f64) {
    *v.iter()
        .min_by(|a, b| {
            (a.0 - e.0)
                .hypot(a.1 - e.1)
                .total_cmp(&(b.0 - e.0).hypot(b.1 - e.1))
        })
        .unwrap()
}

fn aircraft() -> Vec<DerivativeAircraft> {
    // the Navion of the file (level, stability axes) and a Navion-like
    // aircraft in a pull-up (q0 != 0) with W0 != 0, where R's reference
    // velocity differs from G's
    vec![default_aircraft().unwrap(), common::navion_like()]
}

#[test]
fn a_moved_cg_keeps_the_reference_an_equilibrium() {
    for ac in aircraft() {
        let x0 = ac.reference.x0();
        let xd0 = reference_xdot(&x0).unwrap();
        for d in [
            Vector3::new(0.3, 0.0, 0.0),
            Vector3::new(0.0, 0.0, -0.2),
            Vector3::new(-0.2, 0.05, 0.1),
        ] {
            let sys = CgShifted {
                aircraft: &ac,
                shift: d,
            };
            let f = sys.residual(&xd0, &x0, &SVector::<f64, 4>::zeros());
            assert!(f.amax() < 1e-9, "{}: {d:?} {f:?}", ac.name);
        }
        // zero shift is the aircraft as given, at any state
        let x = x0 + SVector::<f64, 9>::from_fn(|i, _| 0.02 * (i as f64 - 4.0));
        let xd = SVector::<f64, 9>::from_fn(|i, _| 0.01 * (i as f64 + 1.0));
        let u = SVector::<f64, 4>::new(0.1, 0.02, -0.01, 0.03);
        let a = CgShifted {
            aircraft: &ac,
            shift: Vector3::zeros(),
        }
        .residual(&xd, &x, &u);
        let b = residual(&ac.rigid_aircraft(), &xd, &x, &u);
        assert!((a - b).amax() <= 1e-12 * b.amax());
    }
}

/// The same physical motion: the pole-form eigenvalues at a moved CG are
/// those of `CgShifted` (eigenvalues do not depend on the point whose
/// velocity is the state).
#[test]
fn moved_cg_eigenvalues_equal_those_of_the_pole_form() {
    for ac in aircraft() {
        for d in [
            Vector3::new(0.25, 0.0, 0.0),
            Vector3::new(0.0, 0.0, 0.15),
            Vector3::new(-0.3, 0.1, -0.1),
        ] {
            let ours = eigenvalues(&linearize_cg_shifted(&ac, &d).unwrap().a);
            let theirs = pole_form_eigenvalues(&ac, d);
            for e in &ours {
                let n = nearest(&theirs, *e);
                let err = (n.0 - e.0).hypot(n.1 - e.1);
                assert!(
                    err <= 1e-9 * e.0.hypot(e.1).max(1.0),
                    "{} d = {d:?}: {e:?} vs {n:?}",
                    ac.name
                );
            }
        }
    }
}

/// Hyper-dual `d lambda / d(dx, dz)` of every mode against central finite
/// differences of the pole-form eigenvalues.
#[test]
fn cg_sensitivities_match_finite_differences_of_the_pole_form() {
    for ac in aircraft() {
        let (lon, lat) = mode_sensitivities(&ac).unwrap();
        let all = Parameter::all();
        for (axis, p) in [
            (0, Parameter::CgX),
            (1, Parameter::CgY),
            (2, Parameter::CgZ),
        ] {
            let k = all.iter().position(|q| *q == p).unwrap();
            let h = 1e-4;
            let mut dp = Vector3::zeros();
            dp[axis] = h;
            let plus = pole_form_eigenvalues(&ac, dp);
            let minus = pole_form_eigenvalues(&ac, -dp);
            for ms in lon.iter().chain(lat.iter()) {
                let e0 = ms.mode.eigenvalue;
                if e0.0.hypot(e0.1) < 1e-12 {
                    continue; // the heading root: exactly zero at any CG
                }
                let (a, b) = (nearest(&plus, e0), nearest(&minus, e0));
                let fd = ((a.0 - b.0) / (2.0 * h), (a.1 - b.1) / (2.0 * h));
                let s = &ms.sensitivities[k];
                assert_eq!(s.unit, "m");
                let err = (fd.0 - s.d_eigenvalue.0).hypot(fd.1 - s.d_eigenvalue.1);
                let scale = e0.0.hypot(e0.1) + fd.0.hypot(fd.1);
                assert!(
                    err <= 1e-5 * scale,
                    "{} {} / {}: dual {:?} fd {:?}",
                    ac.name,
                    ms.mode.name,
                    s.parameter,
                    s.d_eigenvalue,
                    fd
                );
            }
        }
    }
}

/// `dy` moves the decoupled eigenvalues only at second order (symmetric
/// aircraft): its sensitivities are exactly zero.
#[test]
fn lateral_cg_shift_has_no_first_order_effect() {
    for ac in aircraft() {
        let (lon, lat) = mode_sensitivities(&ac).unwrap();
        for ms in lon.iter().chain(lat.iter()) {
            let s = ms
                .sensitivities
                .iter()
                .find(|s| s.parameter == "dy_cg")
                .unwrap();
            assert_eq!(s.d_eigenvalue, (0.0, 0.0), "{}", ms.mode.name);
        }
    }
}

/// The first-order transfer rules, by hand, at zero shift. With `d = (dx,
/// dy, dz)` the position of G from R (x forward, z down) and `f = (X, Y,
/// Z)` the aerodynamic force:
///
/// * `M_G = M_R - (d x f)_y = M_R + dx Z - dz X`, so `Cm(G) = Cm + (dx/c)
///   CZ - (dz/c) CX` and `Cm_alpha(G) = Cm_alpha + CZ_alpha dx/c -
///   CX_alpha dz/c`. Sign check: a CG moved forward (`dx > 0`) with `CZ_alpha < 0`
///   makes `Cm_alpha` more negative, more stable, as it must; with the
///   textbook's `h` positive aft (`dh = -dx/c`) this is `Cm_alpha -
///   CZ_alpha dh` (Nelson 1998, ch. 2: `Cm_alpha = CL_alpha (h - h_n)`,
///   `CL_alpha ~ -CZ_alpha`).
/// * `v_R = v_G - omega x d`: `W_R = W + q dx - p dy`, `U_R = U - q dz + r
///   dy`, so a pitch rate adds `q dx / Vref = 2 (dx/c) qhat` to R's alpha
///   and `-2 (dz/c) qhat` to R's u: `Cm_q(G) = Cm_q + (2 Cm_alpha + CZ_q)
///   dx/c - (2 Cm_u + CX_q) dz/c`, `CZ_q(G) = CZ_q + 2 CZ_alpha dx/c - 2
///   CZ_u dz/c`.
/// * `W_R' = W' + q' dx`: the alpha-dot force `qbar S CZ_alphadot (c / (2
///   Vref^2)) W_R'` adds to the Z row of `M` the `q'` entry `-qbar S
///   CZ_alphadot (c / (2 Vref^2)) dx`.
///
/// In the dimensional residual `F = ... - f_a` (`K = dF/dx`) the rows are
/// scaled back to coefficients by `qbar S` (forces) and `qbar S c` (pitch),
/// the velocity columns by `Vref`.
#[test]
fn cg_shift_rules_by_hand() {
    for ac in aircraft() {
        let t = &ac.derivatives.values;
        let g = |i: usize, j: usize| t[(i, j)];
        let sc = ChapterScaling::of(&ac);
        let (c, v, qs) = (ac.geometry.c, sc.vref, sc.qbar_s);
        let (dmx, dkx) = mass_stiffness_derivatives(&ac, Parameter::CgX).unwrap();
        let (_, dkz) = mass_stiffness_derivatives(&ac, Parameter::CgZ).unwrap();
        let coef_k = |dk: &SMatrix<f64, N_STATES, N_STATES>, r: usize, s: usize| {
            // the change of the coefficient derivative: -K scaled
            let rowf = if r == row::M { qs * c } else { qs };
            let colf = if s <= state::W { v } else { 2.0 * v / c };
            -dk[(r, s)] * colf / rowf
        };
        let close = |a: f64, b: f64, what: &str| {
            assert!(
                (a - b).abs() <= 1e-12 * b.abs().max(1.0),
                "{}: {what}: {a} vs {b}",
                ac.name
            );
        };
        // d Cm_alpha / d dx = CZ_alpha / c (textbook: -CZ_alpha per unit dh)
        close(
            coef_k(&dkx, row::M, state::W),
            g(coef::CZ, arg::ALPHA) / c,
            "dCm_alpha/ddx",
        );
        close(
            coef_k(&dkz, row::M, state::W),
            -g(coef::CX, arg::ALPHA) / c,
            "dCm_alpha/ddz",
        );
        close(
            coef_k(&dkx, row::M, state::U),
            g(coef::CZ, arg::U) / c,
            "dCm_u/ddx",
        );
        // rate derivatives (per qhat = q c / (2 Vref))
        close(
            coef_k(&dkx, row::M, state::Q),
            (2.0 * g(coef::CM, arg::ALPHA) + g(coef::CZ, arg::Q)) / c,
            "dCm_q/ddx",
        );
        close(
            coef_k(&dkz, row::M, state::Q),
            -(2.0 * g(coef::CM, arg::U) + g(coef::CX, arg::Q)) / c,
            "dCm_q/ddz",
        );
        close(
            coef_k(&dkx, row::Z, state::Q),
            2.0 * g(coef::CZ, arg::ALPHA) / c,
            "dCZ_q/ddx",
        );
        close(
            coef_k(&dkz, row::Z, state::Q),
            -2.0 * g(coef::CZ, arg::U) / c,
            "dCZ_q/ddz",
        );
        // forces do not change with a pure translation of the CG
        close(coef_k(&dkx, row::Z, state::W), 0.0, "dCZ_alpha/ddx");
        // the alpha-dot term follows q'
        close(
            dmx[(row::Z, state::Q)],
            -qs * g(coef::CZ, arg::ALPHADOT) * c / (2.0 * v * v),
            "dM[Z][q']/ddx",
        );
        // yaw: N_G = N_R - dx Y, and V_R = V - r dx: dCn_beta/ddx = -CY_beta / b
        let b = ac.geometry.b;
        let colf = v;
        let rowf = qs * b;
        close(
            -dkx[(row::N, state::V)] * colf / rowf,
            -g(coef::CY, arg::BETA) / b,
            "dCn_beta/ddx",
        );
    }
}

/// The sensitivities list names the CG shifts with their unit and ranks
/// them per chord of shift.
#[test]
fn cg_parameters_are_candidates_with_units() {
    let ac = default_aircraft().unwrap();
    let (lon, _) = mode_sensitivities(&ac).unwrap();
    let sp = lon.iter().find(|m| m.mode.name == "short period").unwrap();
    let dx = sp
        .sensitivities
        .iter()
        .find(|s| s.parameter == "dx_cg")
        .unwrap();
    assert_eq!(dx.unit, "m");
    assert_eq!(dx.value, 0.0);
    assert_eq!(dx.scale, ac.geometry.c);
    // a forward CG stiffens the short period: wn grows with dx
    assert!(dx.d_wn > 0.0, "{dx:?}");
}
