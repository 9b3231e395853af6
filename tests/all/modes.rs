//! Modal analysis: eigenpairs satisfy `A v = lambda v`, modes are named by
//! their physics, and the Navion's modes match the published ones.

use flightlin::aero::stability_derivatives::{
    DerivativeAircraft, DerivativeTable, Geometry, Reference,
};
use flightlin::analysis::chapter::{project_lateral, project_longitudinal, ChapterScaling};
use flightlin::analysis::linearize::linearize_aircraft;
use flightlin::analysis::modes::*;
use flightlin::model::rigid_body::MassProperties;
use nalgebra::SVector;

const FT: f64 = 0.3048;
const SLUG: f64 = 14.593_902_94;

/// The Navion of Nelson, *Flight Stability and Automatic Control*, 2nd ed.
/// (1998), Appendix B, converted to SI and to the chapter's body-axis
/// coefficients in stability axes (CX_u = -2 CD0, CZ_u = -2 CL0, CX_alpha =
/// CL0 - CD_alpha, CZ_alpha = -(CL_alpha + CD0)). `with_zq` keeps CZ_q =
/// -CL_q; Nelson's worked examples neglect Z_q, Z_wdot, Y_p, Y_r.
fn navion(with_zq: bool) -> DerivativeAircraft {
    let mut t = DerivativeTable::default();
    for (n, v) in [
        ("CX_u", -0.1),
        ("CX_alpha", 0.41 - 0.33),
        ("CZ_u", -0.82),
        ("CZ_alpha", -(4.44 + 0.05)),
        ("CZ_q", if with_zq { -3.8 } else { 0.0 }),
        ("CZ_de", -0.355),
        ("Cm_alpha", -0.683),
        ("Cm_alphadot", -4.36),
        ("Cm_q", -9.96),
        ("Cm_de", -0.923),
        ("CY_beta", -0.564),
        ("CY_dr", 0.157),
        ("Cl_beta", -0.074),
        ("Cl_p", -0.410),
        ("Cl_r", 0.107),
        ("Cl_da", -0.134),
        ("Cl_dr", 0.107),
        ("Cn_beta", 0.071),
        ("Cn_p", -0.0575),
        ("Cn_r", -0.125),
        ("Cn_da", -0.0035),
        ("Cn_dr", -0.072),
    ] {
        t.set(n, v).unwrap();
    }
    let i = SLUG * FT * FT;
    DerivativeAircraft {
        name: "Navion".into(),
        mass: MassProperties::new(
            2750.0 / 32.174 * SLUG,
            1048.0 * i,
            3000.0 * i,
            3530.0 * i,
            0.0,
        )
        .unwrap(),
        geometry: Geometry {
            s: 184.0 * FT * FT,
            b: 33.4 * FT,
            c: 5.7 * FT,
        },
        reference: Reference::symmetric(
            176.0 * FT,
            0.0,
            0.0,
            0.0,
            0.002377 * SLUG / FT.powi(3),
            32.174 * FT,
        ),
        derivatives: t,
    }
}

fn modes_of(
    ac: &DerivativeAircraft,
) -> (
    Vec<Mode>,
    Vec<Mode>,
    flightlin::analysis::linearize::Linearization<4, 2>,
    flightlin::analysis::linearize::Linearization<5, 2>,
) {
    let sys = ac.rigid_aircraft();
    let lin = linearize_aircraft(&sys, &ac.reference.x0(), &SVector::zeros()).unwrap();
    let s = ChapterScaling::of(ac);
    let lon = project_longitudinal(&lin, &s).unwrap();
    let lat = project_lateral(&lin, &s).unwrap();
    (longitudinal_modes(&lon), lateral_modes(&lat), lon, lat)
}

fn find<'a>(m: &'a [Mode], name: &str) -> &'a Mode {
    m.iter()
        .find(|x| x.name == name)
        .unwrap_or_else(|| panic!("no mode {name} in {m:?}"))
}

#[test]
fn navion_modes_match_nelson() {
    let (lon, lat, lonsys, latsys) = modes_of(&navion(false));
    for m in lon.iter().chain(lat.iter()) {
        println!(
            "{:<26} {:>12.6} {:>12.6}i wn {:.4} zeta {:.4}",
            m.name, m.eigenvalue.0, m.eigenvalue.1, m.wn, m.zeta
        );
    }
    for a in longitudinal_approximations(&lonsys, &lon)
        .iter()
        .chain(lateral_approximations(&latsys, &lat).iter())
    {
        println!(
            "{:<12} {:<60} {:?} err {:?}",
            a.mode, a.method, a.eigenvalue, a.relative_error
        );
    }
    // Nelson (1998), Navion examples: short period -2.5 +- 2.59i,
    // phugoid -0.017 +- 0.213i (ch. 4); roll -8.43, spiral -0.0088, Dutch
    // roll -0.49 +- 2.34i (ch. 5). Nelson rounds his dimensional
    // derivatives to 2-3 digits, so 3 % agreement is expected.
    let sp = find(&lon, "short period").eigenvalue;
    assert!(
        (sp.0 + 2.5).abs() < 0.1 && (sp.1 - 2.59).abs() < 0.1,
        "{sp:?}"
    );
    let ph = find(&lon, "phugoid").eigenvalue;
    assert!(
        (ph.0 + 0.017).abs() < 0.004 && (ph.1 - 0.213).abs() < 0.01,
        "{ph:?}"
    );
    assert!((find(&lat, "roll").eigenvalue.0 + 8.43).abs() < 0.25);
    assert!((find(&lat, "spiral").eigenvalue.0 + 0.0088).abs() < 0.002);
    let dr = find(&lat, "dutch roll").eigenvalue;
    assert!(
        (dr.0 + 0.49).abs() < 0.05 && (dr.1 - 2.34).abs() < 0.08,
        "{dr:?}"
    );
    let h = find(&lat, "heading").eigenvalue;
    assert!(h.0.abs() < 1e-12 && h.1 == 0.0);
}

fn count_eigs(m: &[Mode]) -> usize {
    m.iter()
        .map(|x| if x.eigenvalue.1 > 0.0 { 2 } else { 1 })
        .sum()
}

#[test]
fn heavy_speed_damping_splits_the_phugoid_and_it_is_named_so() {
    let mut ac = navion(false);
    ac.derivatives.set("CX_u", -3.0).unwrap();
    let (lon, _, lonsys, _) = modes_of(&ac);
    assert_eq!(count_eigs(&lon), 4);
    let names: Vec<&str> = lon.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(
        names
            .iter()
            .filter(|n| **n == "phugoid (aperiodic)")
            .count(),
        2,
        "{names:?}"
    );
    assert!(names.contains(&"short period"), "{names:?}");
    for m in &lon {
        let v: Vec<nalgebra::Complex<f64>> = m
            .shape
            .iter()
            .map(|(_, mag, ph)| nalgebra::Complex::from_polar(*mag, ph.to_radians()))
            .collect();
        assert!(eigen_residual(&lonsys.a, m.eigenvalue, &v) < 1e-10);
    }
}

#[test]
fn merged_roll_and_spiral_are_named_a_roll_spiral_oscillation() {
    let mut ac = navion(false);
    // an unconventional aircraft (found by a scan of the Navion's lateral
    // derivatives) whose roll and spiral roots merge into a complex pair
    for (n, v) in [
        ("Cl_beta", -0.2),
        ("Cn_beta", 0.2),
        ("Cn_p", 0.3),
        ("Cl_r", -0.3),
    ] {
        ac.derivatives.set(n, v).unwrap();
    }
    let (_, lat, _, _) = modes_of(&ac);
    assert_eq!(count_eigs(&lat), 5);
    let names: Vec<&str> = lat.iter().map(|m| m.name.as_str()).collect();
    assert!(
        names.contains(&"roll-spiral oscillation"),
        "{names:?} {lat:?}"
    );
    assert!(
        names.contains(&"dutch roll") && names.contains(&"heading"),
        "{names:?}"
    );
    assert!(
        !names.contains(&"roll") && !names.contains(&"spiral"),
        "{names:?}"
    );
    // the Dutch roll is the pair with more sideslip per unit bank
    let beta_of = |m: &Mode| m.shape[0].1;
    assert!(beta_of(find(&lat, "dutch roll")) > beta_of(find(&lat, "roll-spiral oscillation")));
}

#[test]
fn mode_characteristics_follow_their_definitions() {
    // lambda = -0.5 +- 2i: wn = sqrt(4.25), zeta = 0.5 / wn, period = pi,
    // t_half = ln 2 / 0.5
    let (wn, z, p, t) = characteristics(-0.5, 2.0);
    assert!((wn - 4.25f64.sqrt()).abs() < 1e-15);
    assert!((z - 0.5 / 4.25f64.sqrt()).abs() < 1e-15);
    assert!((p.unwrap() - std::f64::consts::PI).abs() < 1e-15);
    assert!((t.unwrap() - 2.0 * std::f64::consts::LN_2).abs() < 1e-15);
    // unstable real root: time to double is reported as a negative t_half
    let (_, z, p, t) = characteristics(0.1, 0.0);
    assert_eq!(z, -1.0);
    assert!(p.is_none());
    assert!((t.unwrap() + 10.0 * std::f64::consts::LN_2).abs() < 1e-12);
}
