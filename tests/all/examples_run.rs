//! The teaching examples `decoupling`, `verify_hand`, `inertia_coupling`,
//! `general_pole`, `pull_up`, `mach_thrust` and `symbolic_chapter` run, exit with success, and print the lines
//! a student is told to look at, with the right values.
//!
//! Each example is run as `cargo run --release --quiet --example NAME`.
//! Under `cargo test --release` the examples are already built in the
//! release profile, so this rebuilds nothing; under a plain `cargo test` the
//! first run builds them in release once (slower, same result).

use std::process::Command;

/// Run an example; panic with its stderr if it fails; return its stdout.
fn run(name: &str) -> String {
    let out = Command::new(env!("CARGO"))
        .args(["run", "--release", "--quiet", "--example", name])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap_or_else(|e| panic!("cannot start cargo for example {name}: {e}"));
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "example {name} failed ({}):\n{}\n{stdout}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

/// The line of `out` containing `marker` (panics naming it when absent).
fn line<'a>(out: &'a str, marker: &str) -> &'a str {
    out.lines()
        .find(|l| l.contains(marker))
        .unwrap_or_else(|| panic!("no line with {marker:?} in:\n{out}"))
}

/// The number that follows `key` on `line`.
fn number_after(line: &str, key: &str) -> f64 {
    let rest = line
        .split_once(key)
        .map(|(_, r)| r)
        .unwrap_or_else(|| panic!("no {key:?} in {line:?}"));
    let tok = rest.split_whitespace().next().unwrap_or("");
    tok.trim_end_matches([',', ';', ')'])
        .parse()
        .unwrap_or_else(|e| panic!("cannot read a number after {key:?} in {line:?}: {e}"))
}

#[test]
fn decoupling_level_flight_decouples_and_the_turn_couples_by_named_terms() {
    let out = run("decoupling");
    let (level, turn) = out
        .split_once("== banked turn")
        .unwrap_or_else(|| panic!("no turn section in:\n{out}"));
    assert!(level.contains("decouples: yes"), "{out}");
    assert!(level.contains("no coupling entry"), "{out}");
    assert_eq!(
        number_after(line(level, "largest coupling entry"), ":"),
        0.0
    );
    assert!(turn.contains("decouples: no"), "{out}");
    for (entry, cause) in [
        ("K[Z][phi]", "gravity"),
        ("K[X][V]", "omega x v"),
        ("K[Y][U]", "omega x v"),
        ("K[M][p]", "gyroscopic"),
        ("K[L][q]", "gyroscopic"),
        ("K[kin_q][phi]", "kinematics"),
        ("M[kin_r][theta]", "kinematics"),
    ] {
        assert!(line(turn, entry).contains(cause), "{entry}: {out}");
    }
    assert!(!turn.contains("aerodynamics ("), "{out}");
    // M[kin_q][psi] = cos(theta0) sin(phi0) = 0.5 at 30 deg of bank
    let largest = number_after(line(turn, "largest coupling entry"), ":");
    assert!((largest - 0.5).abs() < 1e-9, "{largest}");
}

#[test]
fn verify_hand_finds_the_sign_error_and_only_it() {
    let out = run("verify_hand");
    let wrong: Vec<&str> = out
        .lines()
        .filter(|l| l.starts_with("wrong.toml: mismatch"))
        .collect();
    assert_eq!(wrong.len(), 1, "{out}");
    assert!(wrong[0].contains("K[2][1] (M, alpha)"), "{out}");
    let detail = line(&out, "your value");
    assert!(
        detail.contains("even under the chapter's assumptions"),
        "{out}"
    );
    let user = number_after(detail, "your value");
    let exact = number_after(detail, "exact");
    assert!(exact != 0.0 && user == -exact, "{detail}");
    assert!(out.contains("right.toml: no mismatch"), "{out}");
    assert!(!out.contains("right.toml: mismatch"), "{out}");
}

#[test]
fn inertia_coupling_entries_match_the_hand_formulas() {
    let out = run("inertia_coupling");
    let worst: Vec<f64> = out
        .lines()
        .filter(|l| l.contains("largest relative difference"))
        .map(|l| number_after(l, ":"))
        .collect();
    assert_eq!(worst.len(), 2, "{out}");
    assert!(worst.iter().all(|w| *w < 1e-12), "{worst:?}");
    // the Navion, Jxz = 0: K[M][r] = (Jx - Jz) p0 = (1420.897 - 4786.037) 0.5
    let kmr = number_after(line(&out, "K[M][r]"), "K[M][r]");
    assert!((kmr + 1682.57).abs() < 0.01, "{kmr}");
    for e in ["K[M][p]", "K[N][q]", "K[L][q]", "K[N][p]", "K[L][r]"] {
        assert!(out.contains(e), "{e}: {out}");
    }
}

#[test]
fn general_pole_residual_vanishes_only_with_both_transfers() {
    let out = run("general_pole");
    let about_p = line(&out, "(2.23) about P, v_P and m_P transferred");
    let rel = number_after(about_p, "relative");
    assert!(rel < 1e-9, "{about_p}");
    let at_g = line(&out, "CG form (2.25)");
    assert!(number_after(at_g, "relative") < 1e-9, "{at_g}");
    assert!(
        number_after(line(&out, "with m_G, not m_P"), ":") > 1.0,
        "{out}"
    );
    assert!(
        number_after(line(&out, "with v_G, not v_P"), ":") > 1.0,
        "{out}"
    );
    assert!(out.contains("generalized mass matrix M_P (2.21)"), "{out}");
}

#[test]
fn pull_up_lists_the_q0_entries_with_errata_e3_e4_e5() {
    let out = run("pull_up");
    assert!(out.contains("M and U: unchanged by q0"), "{out}");
    for (entry, verdict) in [
        ("K[X][alpha]", "prints it"),
        ("K[Z][u]", "prints it"),
        ("K[L][r]", "misses it: E3"),
        ("K[N][p]", "misses it: E4"),
        ("K[kin_r][phi]", "misses it: E5"),
    ] {
        assert!(line(&out, entry).contains(verdict), "{entry}: {out}");
    }
    assert!(!out.contains("no erratum listed"), "{out}");
    // exact K[kin_r][phi] = -q0
    let kin = line(&out, "K[kin_r][phi]");
    let exact = kin
        .split_whitespace()
        .nth(2)
        .and_then(|t| t.parse::<f64>().ok());
    assert_eq!(exact, Some(-0.15), "{kin}");
    let th = number_after(line(&out, "theta0' ="), "theta0' =");
    assert_eq!(th, 0.15);
}

/// `mach_thrust`: at each trim the printed Mach number is the airspeed over
/// the speed of sound of the ISA formula `sqrt(1.4 R T(h))` (hot day: `T +
/// 20 K`), and the printed thrust is the model's formula `dT T0 (rho /
/// 1.225) (1 - k M)` at the printed throttle, density and Mach; the density
/// is the ISA's (hot day: the ISA pressure over `R (T + 20)`), and a fixed
/// density, which has no Mach number, is refused.
#[test]
fn mach_thrust_trims_with_the_thrust_of_its_mach_number() {
    let out = run("mach_thrust");
    let r_air = 287.05287;
    let (t0, k) = (8000.0, 0.5);
    let mut machs = Vec::new();
    for (label, h, dt_temp) in [
        ("ISA: h = 0 ", 0.0, 0.0),
        ("ISA: h = 6000 ", 6000.0, 0.0),
        ("hot day: h = 3000 ", 3000.0, 20.0),
    ] {
        let l = line(&out, label);
        let t_isa: f64 = 288.15 - 0.0065 * h;
        let t = t_isa + dt_temp;
        let a = (1.4 * r_air * t).sqrt();
        let rho_isa = 1.225 * (t_isa / 288.15).powf(4.25588);
        // the ISA pressure rho_isa R T_isa at temperature t
        let rho = rho_isa * t_isa / t;
        let mach = number_after(l, "mach =");
        let dt = number_after(l, "dT =");
        let thrust = number_after(l, "thrust =");
        assert!((number_after(l, "rho =") - rho).abs() < 1e-11, "{l}");
        assert!((number_after(l, "a =") - a).abs() < 1e-9, "{l}");
        assert!((mach - 100.0 / a).abs() < 1e-11, "{l}");
        let formula = dt * t0 * (rho / 1.225) * (1.0 - k * mach);
        assert!((thrust - formula).abs() < 1e-7 * formula, "{l}: {formula}");
        assert!(dt > 0.0 && dt < 1.0, "{l}");
        machs.push(mach);
    }
    // higher: colder, a lower speed of sound, a higher Mach number; the
    // hot day at 3000 m is warmer than the ISA sea level (288.65 K)
    assert!(machs[1] > machs[0] && machs[2] < machs[0], "{machs:?}");
    assert!(line(&out, "fixed density:").contains("no trim"), "{out}");
    assert!(
        line(&out, "fixed density:").contains("speed_of_sound"),
        "{out}"
    );
}

/// `symbolic_chapter`: the exact entries of the errata (E1, E3 as the
/// chapter's corrected forms give them) and the errata as differences with
/// their assumptions.
#[test]
fn symbolic_chapter_prints_the_formulas_and_the_errata() {
    let out = run("symbolic_chapter");
    assert!(out.contains("K[Z][q] = -c1*CZ_q - m1*U0/Vref"), "{out}");
    assert!(
        out.contains("K[L][r] = -b1*Cl_r + Jz1*q0 - Jy1*c1*q0/b1"),
        "{out}"
    );
    assert!(out.contains("M[Z][alpha] = m1 - c1*CZ_alphadot"), "{out}");
    assert!(
        out.contains("K_LON[Z][q]: m1*(U0 - Vref)/Vref   (vanishes when W0 = 0)"),
        "{out}"
    );
    assert!(
        out.contains("K_LAT[kin_r][phi]: q0   (vanishes when q0 = 0)"),
        "{out}"
    );
    assert_eq!(
        out.lines().filter(|l| l.contains("(vanishes when")).count(),
        8,
        "{out}"
    );
}
