//! # `general_pole`: the equations of motion about a pole P away from G
//!
//! What this example teaches:
//!
//! 1. The chapter first writes the rigid-body equations about any
//!    body-fixed pole P, (2.23): `M_P w' + w^sw (M_P w) = r_P`, with the
//!    generalized velocity `w = (v_P, omega)` and force `r_P = (f, m_P)`
//!    (2.20), the generalized mass matrix `M_P = [[m I, S_P^T], [S_P, J_P]]`
//!    (2.21) and the south-west cross operator (2.22). Only with P = G does
//!    the static moment `S_P` vanish and (2.23) become the familiar CG form
//!    (2.25): `m (v' + omega x v) = f`, `J omega' + omega x J omega = m_G`.
//! 2. Both describe the same motion. With `r_PG` the position of G from P
//!    (body axes, constant), the pole moves with `v_P = v_G - omega x r_PG`,
//!    `v_P' = v_G' - omega' x r_PG` (derivatives in the body frame), the
//!    force is the same and the moment moves as `m_P = m_G + r_PG x f`. Put
//!    these in (2.23) with `rigid_body::PoleMass::about_pole` and the
//!    residual is zero to rounding.
//! 3. Both transfers matter: keep `m_G` instead of `m_P`, or `v_G` instead of
//!    `v_P`, and (2.23) is violated by newtons and newton-metres.
//!
//! The motion is the Navion's own, away from trim: a disturbed state and
//! control setting, with the accelerations `v_G'`, `omega'` solved from its
//! equations (2.36) and the force `f = f_a + f_g` and moment `m_G = m_a` from
//! its aerodynamic model and gravity (no wind, so the air-relative velocity
//! is the inertial one).
//!
//! What to look at: `M_P` with its static-moment blocks `S_P^T`, `S_P`
//! (skew, `m [r_PG]x`) and the parallel-axis `J_P`; the residual lines, the
//! first two at rounding level, the last two large.
//!
//! Run with `cargo run --release --example general_pole`.

use flightlin::analysis::linearize::{invert_checked, jacobians};
use flightlin::io::aircraft_file;
use flightlin::model::aerodynamics::{AeroModel, AirData};
use flightlin::model::equations::{residual, state};
use flightlin::model::gravity::gravity_body;
use flightlin::model::rigid_body::{cross, PoleMass};
use nalgebra::{SVector, Vector3, Vector6};
use std::error::Error;

fn stack(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector6<f64> {
    Vector6::new(a[0], a[1], a[2], b[0], b[1], b[2])
}

/// Largest absolute component.
fn max_abs(v: &Vector6<f64>) -> f64 {
    v.amax()
}

fn main() -> Result<(), Box<dyn Error>> {
    let ac = aircraft_file::default_aircraft()?;
    let sys = ac.rigid_aircraft();

    // a disturbed state: sideslipping, rolling, yawing, banked
    let mut x = ac.reference.x0();
    x[state::U] += 2.0;
    x[state::V] = 1.5;
    x[state::W] = 3.0;
    x[state::P] = 0.3;
    x[state::Q] = -0.1;
    x[state::R] = 0.2;
    x[state::PHI] = 0.2;
    x[state::THETA] = 0.05;
    let u = SVector::<f64, 4>::new(0.05, -0.03, 0.02, 0.01);

    // its accelerations: F(x', x, u) is affine in x', so x' = -M^-1 F(0, x, u)
    let zero = SVector::<f64, 9>::zeros();
    let (m, _, _) = jacobians(&sys, &zero, &x, &u);
    let xdot = -(invert_checked(&m, "M")? * residual(&sys, &zero, &x, &u));
    let check = residual(&sys, &xdot, &x, &u).amax();
    let v_g = Vector3::new(x[0], x[1], x[2]);
    let omega = Vector3::new(x[3], x[4], x[5]);
    let v_g_dot = Vector3::new(xdot[0], xdot[1], xdot[2]);
    let omega_dot = Vector3::new(xdot[3], xdot[4], xdot[5]);
    println!("{}: a disturbed motion (SI units, body axes)", ac.name);
    println!(
        "  v_G    = {:>10.4} {:>10.4} {:>10.4}",
        v_g[0], v_g[1], v_g[2]
    );
    println!(
        "  omega  = {:>10.4} {:>10.4} {:>10.4}",
        omega[0], omega[1], omega[2]
    );
    println!(
        "  v_G'   = {:>10.4} {:>10.4} {:>10.4}",
        v_g_dot[0], v_g_dot[1], v_g_dot[2]
    );
    println!(
        "  omega' = {:>10.4} {:>10.4} {:>10.4}",
        omega_dot[0], omega_dot[1], omega_dot[2]
    );
    println!("  (residual of (2.36) at these accelerations: {check:.1e})");

    // the actions on it: aerodynamics and gravity
    let air = AirData::new(v_g, omega, v_g_dot, u, sys.ambient());
    let act = sys.aero.actions(&air);
    let e = Vector3::new(x[state::PHI], x[state::THETA], x[state::PSI]);
    let f = act.force + gravity_body(ac.mass.m, sys.g, &e);
    let m_g = act.moment;

    // 1. the CG form (2.25) is (2.23) about G, S_G = 0
    let at_g = PoleMass::at_cg(&ac.mass);
    let res_g = at_g.residual(
        &stack(&v_g_dot, &omega_dot),
        &stack(&v_g, &omega),
        &stack(&f, &m_g),
    );

    // 2. the same motion about P, 1.2 m ahead of G and 0.3 m above it (z down)
    let r_pg = Vector3::new(-1.2, 0.0, 0.3); // position of G from P
    let pole = PoleMass::about_pole(&ac.mass, &r_pg);
    let v_p = v_g - cross(&omega, &r_pg);
    let v_p_dot = v_g_dot - cross(&omega_dot, &r_pg);
    let m_p = m_g + cross(&r_pg, &f);
    let w = stack(&v_p, &omega);
    let w_dot = stack(&v_p_dot, &omega_dot);
    let r_p = stack(&f, &m_p);
    let res_p = pole.residual(&w_dot, &w, &r_p);

    println!(
        "\nP: r_PG = ({}, {}, {}) m, the position of G from P",
        r_pg[0], r_pg[1], r_pg[2]
    );
    println!("generalized mass matrix M_P (2.21): [[m I, S_P^T], [S_P, J_P]]");
    let mp = pole.mass_matrix();
    // + 0.0 turns a -0 into 0 for printing
    for i in 0..6 {
        let left: String = (0..3)
            .map(|j| format!("{:>10.1}", mp[(i, j)] + 0.0))
            .collect();
        let right: String = (3..6)
            .map(|j| format!("{:>10.1}", mp[(i, j)] + 0.0))
            .collect();
        println!("  {left} |{right}");
        if i == 2 {
            println!("  {}", "-".repeat(62));
        }
    }
    println!("  upper right S_P^T, lower left S_P = m [r_PG]x (kg m): skew, zero about G;");
    println!(
        "  J_P = J_G + m (|r|^2 I - r r^T): Jy grows by m |r|^2 = {:.1} kg m^2",
        ac.mass.m * r_pg.norm_squared()
    );
    println!(
        "  v_P = v_G - omega x r_PG = ({:.4}, {:.4}, {:.4}) m/s",
        v_p[0], v_p[1], v_p[2]
    );
    println!(
        "  m_P = m_G + r_PG x f     = ({:.2}, {:.2}, {:.2}) N m",
        m_p[0], m_p[1], m_p[2]
    );

    let scale = max_abs(&r_p);
    println!("\nresiduals, max |component| (N, N m), and relative to max |r_P| = {scale:.1}:");
    println!(
        "  CG form (2.25) = (2.23) about G:         {:.2e}   relative {:.2e}",
        max_abs(&res_g),
        max_abs(&res_g) / scale
    );
    println!(
        "  (2.23) about P, v_P and m_P transferred: {:.2e}   relative {:.2e}",
        max_abs(&res_p),
        max_abs(&res_p) / scale
    );
    let wrong_m = pole.residual(&w_dot, &w, &stack(&f, &m_g));
    println!(
        "  (2.23) about P but with m_G, not m_P:    {:.2e}   (the moment must move)",
        max_abs(&wrong_m)
    );
    let wrong_v = pole.residual(&stack(&v_g_dot, &omega_dot), &stack(&v_g, &omega), &r_p);
    println!(
        "  (2.23) about P but with v_G, not v_P:    {:.2e}   (the pole moves differently)",
        max_abs(&wrong_v)
    );
    Ok(())
}
