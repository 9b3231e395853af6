//! # `modes`: the default aircraft's modes, their classic approximations,
//! and the plots that show them
//!
//! `cargo run --example modes` linearizes the default aircraft (the Navion
//! of `aircraft/navion.toml`) at its reference, finds the modes of the
//! chapter's longitudinal and lateral-directional forms, prints each one
//! beside its classic approximation, and writes plots into `target/plots/`
//! (SVG and PNG):
//!
//! * `poles`: the eigenvalues, each labelled with the mode's name;
//! * `shape_*`: the mode shapes as phasors;
//! * `response_elevator`, `response_aileron`: nonlinear against linear
//!   responses to doublets, and how far they part;
//! * `sweep_*`: frequency and damping of a mode against speed.
//!
//! What to look at: the short period is fast and well damped, the phugoid
//! slow and lightly damped, mostly speed and pitch angle with almost no
//! angle of attack; the Dutch roll is sideslip and yaw, the roll
//! subsidence fast, the spiral so slow it is nearly neutral. Lanchester's
//! phugoid and the 2x2 short period land within a few per cent; the 2
//! degree-of-freedom Dutch roll is coarser than the 3 degree-of-freedom one.

use flightlin::aero::stability_derivatives::DerivativeAircraft;
use flightlin::analysis::chapter::{project_lateral, project_longitudinal, ChapterScaling};
use flightlin::analysis::linearize::{linearize_aircraft, Linearization};
use flightlin::analysis::modes::{
    lateral_approximations, lateral_modes, longitudinal_approximations, longitudinal_modes,
    Approximation, Mode,
};
use flightlin::analysis::response::{
    compare_derivative_aircraft, Control, InputSignal, SimulationOptions,
};
use flightlin::io::aircraft_file;
use flightlin::io::plot::{
    plot_mode_shape, plot_pole_map, plot_response, plot_sweep, SweepPoint, LATERAL_STATES,
    LONGITUDINAL_STATES,
};
use nalgebra::SVector;
use std::error::Error;
use std::path::{Path, PathBuf};

/// The chapter's longitudinal and lateral forms of an aircraft at its
/// reference.
fn forms(ac: &DerivativeAircraft) -> flightlin::Result<(Linearization<4, 2>, Linearization<5, 2>)> {
    let lin = linearize_aircraft(&ac.rigid_aircraft(), &ac.reference.x0(), &SVector::zeros())?;
    let s = ChapterScaling::of(ac);
    Ok((project_longitudinal(&lin, &s)?, project_lateral(&lin, &s)?))
}

fn print_modes(title: &str, modes: &[Mode], approx: &[Approximation]) {
    println!("\n{title}");
    println!(
        "  {:<26} {:>22} {:>9} {:>8} {:>9} {:>10}",
        "mode", "eigenvalue (1/s)", "wn rad/s", "zeta", "period s", "t_half s"
    );
    for m in modes {
        // a neutral root (heading) computes as ~1e-15: its time is "inf"
        let opt = |v: Option<f64>| match v {
            Some(x) if x.abs() < 1e6 => format!("{x:.2}"),
            Some(_) => "inf".into(),
            None => "-".into(),
        };
        println!(
            "  {:<26} {:>10.4} {:>+10.4}i {:>9.4} {:>8.4} {:>9} {:>10}",
            m.name,
            m.eigenvalue.0,
            m.eigenvalue.1,
            m.wn,
            m.zeta,
            opt(m.period),
            opt(m.t_half)
        );
    }
    println!("  approximations (relative error against the exact eigenvalue):");
    for a in approx {
        let err = a
            .relative_error
            .map(|e| format!("{:.2} %", 100.0 * e))
            .unwrap_or_else(|| "-".into());
        println!(
            "  {:<12} {:>10.4} {:>+10.4}i  error {:>8}  {}",
            a.mode, a.eigenvalue.0, a.eigenvalue.1, err, a.method
        );
    }
}

fn find<'a>(modes: &'a [Mode], name: &str) -> Option<&'a Mode> {
    modes.iter().find(|m| m.name == name)
}

/// Write a plot as SVG and as PNG; print both paths.
fn both(
    dir: &Path,
    stem: &str,
    draw: impl Fn(&Path) -> flightlin::Result<PathBuf>,
) -> flightlin::Result<()> {
    for ext in ["svg", "png"] {
        let p = draw(&dir.join(format!("{stem}.{ext}")))?;
        println!("  wrote {}", p.display());
    }
    Ok(())
}

fn main() -> Result<(), Box<dyn Error>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    // the default aircraft: the file when it is there, else the built-in copy
    let file = root.join("aircraft/navion.toml");
    let ac = if file.exists() {
        aircraft_file::load(&file)?
    } else {
        aircraft_file::default_aircraft()?
    };
    let r = &ac.reference;
    println!(
        "{}: V = {:.2} m/s, rho = {:.4} kg/m^3, alpha0 = {:.2} deg, theta0 = {:.2} deg",
        ac.name,
        r.speed,
        r.rho,
        r.alpha.to_degrees(),
        r.theta.to_degrees()
    );

    // 1. modes and approximations
    let (lon, lat) = forms(&ac)?;
    let lon_modes = longitudinal_modes(&lon);
    let lat_modes = lateral_modes(&lat);
    print_modes(
        "longitudinal modes, (u, alpha, q, theta)",
        &lon_modes,
        &longitudinal_approximations(&lon, &lon_modes),
    );
    print_modes(
        "lateral-directional modes, (beta, p, r, phi, psi)",
        &lat_modes,
        &lateral_approximations(&lat, &lat_modes),
    );

    // 2. plots
    let dir = root.join("target/plots");
    std::fs::create_dir_all(&dir)?;
    println!("\nplots:");
    both(&dir, "poles", |p| {
        plot_pole_map(
            p,
            &format!("{}: poles of the linearized model", ac.name),
            &[("longitudinal", &lon_modes), ("lateral", &lat_modes)],
        )
    })?;
    for m in lon_modes.iter().chain(&lat_modes) {
        if m.name == "heading" {
            continue; // a neutral mode: all psi, nothing to see
        }
        let stem = format!("shape_{}", m.name.replace([' ', '(', ')'], "_"));
        both(&dir, stem.trim_end_matches('_'), |p| {
            plot_mode_shape(p, &format!("{}: {} mode shape", ac.name, m.name), m)
        })?;
    }

    // 3. responses: where does the linear model stop holding?
    let opts = SimulationOptions {
        duration: 20.0,
        ..Default::default()
    };
    let de = InputSignal::doublet(Control::Elevator, 2f64.to_radians(), 1.0, 0.5);
    let cmp = compare_derivative_aircraft(&ac, &de, &opts)?;
    println!("\n{}", cmp.difference_table());
    both(&dir, "response_elevator", |p| {
        plot_response(
            p,
            &format!("{}: nonlinear vs linear", ac.name),
            &cmp,
            &LONGITUDINAL_STATES,
        )
    })?;
    let da = InputSignal::doublet(Control::Aileron, 5f64.to_radians(), 1.0, 1.0);
    let cmp = compare_derivative_aircraft(&ac, &da, &opts)?;
    println!("\n{}", cmp.difference_table());
    both(&dir, "response_aileron", |p| {
        plot_response(
            p,
            &format!("{}: nonlinear vs linear", ac.name),
            &cmp,
            &LATERAL_STATES,
        )
    })?;

    // 4. a sweep in speed at constant weight and altitude: the lift
    // coefficient CL0 = W / (qbar S) changes with speed, and with it
    // CZ_u = -2 CL0 and CX_alpha = CL0 - CD_alpha (Nelson 1998, table 3.3);
    // the other derivatives are held at their reference values.
    let cl0_ref = ac.mass.m * r.g / (r.qbar() * ac.geometry.s);
    let cd_alpha = cl0_ref - ac.derivatives.get("CX_alpha").unwrap_or(0.0);
    let mut sweeps: Vec<(&str, Vec<SweepPoint>)> = ["short period", "phugoid", "dutch roll"]
        .iter()
        .map(|n| (*n, Vec::new()))
        .collect();
    for k in 0..=14 {
        let v = 35.0 + 5.0 * k as f64;
        let mut a = ac.clone();
        a.reference.speed = v;
        let cl0 = a.mass.m * a.reference.g / (a.reference.qbar() * a.geometry.s);
        a.derivatives.set("CZ_u", -2.0 * cl0)?;
        a.derivatives.set("CX_alpha", cl0 - cd_alpha)?;
        let (lo, la) = forms(&a)?;
        let (lm, lam) = (longitudinal_modes(&lo), lateral_modes(&la));
        for (name, pts) in sweeps.iter_mut() {
            if let Some(m) = find(&lm, name).or_else(|| find(&lam, name)) {
                pts.push((v, m.wn, m.zeta));
            }
        }
    }
    for (name, pts) in &sweeps {
        let stem = format!("sweep_{}", name.replace(' ', "_"));
        both(&dir, &stem, |p| {
            plot_sweep(
                p,
                &format!("{}: {name} across speed", ac.name),
                "true airspeed V",
                "m/s",
                &[(name, pts)],
            )
        })?;
    }
    Ok(())
}
