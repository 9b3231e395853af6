//! The generated trim kernels (`NAME_trim_level`, `NAME_trim_turn` and
//! their Jacobians): the checked-in trainer's and generated C for the
//! table aircraft against the crate's generic trim equations
//! (`analysis::trim::kernels`) with dual numbers, their Jacobians against
//! central differences too, and the trim's use of them (taken when the
//! aircraft fits, not taken when its mass differs).

use flightlin::aero::buildup::GeneratedKernels;
use flightlin::analysis::codegen::generated::{trainer, trainer_aircraft};
use flightlin::analysis::trim::kernels::{level_equations, turn_equations};
use flightlin::analysis::trim::{trim, FlightCondition, TrimOptions};
use flightlin::buildup::{load, BuildUp, NonlinearAircraft};
use flightlin::cli::codegen::{generate, LangArg};
use flightlin::model::jet::ForwardDual;
use nalgebra::SVector;
use num_dual::DualSVec64;
use std::path::Path;
use std::process::Command;

/// Deterministic uniform numbers in [0, 1) (a 64-bit LCG, top 53 bits).
struct Lcg(u64);
impl Lcg {
    fn range(&mut self, a: f64, b: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        a + (b - a) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// A level point `(z, p)`: alpha, de, dT; V, gamma, rho.
fn level_point(r: &mut Lcg, alpha: (f64, f64), de: f64) -> ([f64; 3], [f64; 3]) {
    (
        [
            r.range(alpha.0, alpha.1),
            r.range(-de, de),
            r.range(0.0, 1.0),
        ],
        [r.range(25.0, 95.0), r.range(-0.2, 0.2), r.range(0.4, 1.3)],
    )
}

/// A turn point `(z, p)`: alpha, beta, dT, de, da, dr; V, gamma, rho, psi'.
fn turn_point(r: &mut Lcg, alpha: (f64, f64), beta: f64, de: f64) -> ([f64; 6], [f64; 4]) {
    (
        [
            r.range(alpha.0, alpha.1),
            r.range(-beta, beta),
            r.range(0.0, 1.0),
            r.range(-de, de),
            r.range(-0.3, 0.3),
            r.range(-0.3, 0.3),
        ],
        [
            r.range(30.0, 95.0),
            r.range(-0.15, 0.15),
            r.range(0.4, 1.3),
            r.range(-0.4, 0.4),
        ],
    )
}

/// The crate's level equations and their Jacobian (row-major) by dual
/// numbers.
fn level_reference(
    ac: &NonlinearAircraft<BuildUp>,
    z: &[f64; 3],
    p: &[f64; 3],
) -> (Vec<f64>, Vec<f64>) {
    let zd = DualSVec64::<3>::seed_vector(&SVector::from(*z));
    let pd = p.map(DualSVec64::<3>::from);
    let f = level_equations(&ac.mass, ac.g, &ac.aero, &[zd[0], zd[1], zd[2]], &pd).unwrap();
    let f = SVector::from(f);
    let j = DualSVec64::<3>::jacobian(&f);
    (
        f.iter().map(|v| v.re).collect(),
        (0..9).map(|q| j[(q / 3, q % 3)]).collect(),
    )
}

/// The crate's turn equations and their Jacobian (row-major).
fn turn_reference(
    ac: &NonlinearAircraft<BuildUp>,
    z: &[f64; 6],
    p: &[f64; 4],
) -> (Vec<f64>, Vec<f64>) {
    let zd = DualSVec64::<6>::seed_vector(&SVector::from(*z));
    let pd = p.map(DualSVec64::<6>::from);
    let za: [DualSVec64<6>; 6] = std::array::from_fn(|i| zd[i]);
    let f = SVector::from(turn_equations(&ac.mass, ac.g, &ac.aero, &za, &pd).unwrap());
    let j = DualSVec64::<6>::jacobian(&f);
    (
        f.iter().map(|v| v.re).collect(),
        (0..36).map(|q| j[(q / 6, q % 6)]).collect(),
    )
}

/// Largest difference relative to the largest entry of `b`.
fn rel(a: &[f64], b: &[f64]) -> f64 {
    let big = b.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs() / big))
}

/// Column-major (the checked-in layout) to row-major.
fn transposed(j: &[f64], n: usize) -> Vec<f64> {
    (0..n * n).map(|q| j[(q % n) * n + q / n]).collect()
}

#[test]
fn the_checked_in_trim_kernels_equal_the_dual_numbers_at_1000_points() {
    let ac = load("aircraft/trainer.toml").unwrap();
    let mut r = Lcg(7);
    let (mut worst_f, mut worst_j) = (0.0f64, 0.0f64);
    for _ in 0..1000 {
        let (z, p) = level_point(&mut r, (-0.2, 0.3), 0.35);
        let (f0, j0) = level_reference(&ac, &z, &p);
        let (mut f, mut j) = ([0.0; 3], [0.0; 9]);
        assert_eq!(trainer::trim_level_jacobian(&z, &p, &mut f, &mut j), 0);
        let mut fv = [0.0; 3];
        assert_eq!(trainer::trim_level(&z, &p, &mut fv), 0);
        worst_f = worst_f.max(rel(&f, &f0)).max(rel(&fv, &f0));
        worst_j = worst_j.max(rel(&transposed(&j, 3), &j0));

        let (z, p) = turn_point(&mut r, (-0.1, 0.3), 0.2, 0.35);
        let (f0, j0) = turn_reference(&ac, &z, &p);
        let (mut f, mut j) = ([0.0; 6], [0.0; 36]);
        assert_eq!(trainer::trim_turn_jacobian(&z, &p, &mut f, &mut j), 0);
        let mut fv = [0.0; 6];
        assert_eq!(trainer::trim_turn(&z, &p, &mut fv), 0);
        worst_f = worst_f.max(rel(&f, &f0)).max(rel(&fv, &f0));
        worst_j = worst_j.max(rel(&transposed(&j, 6), &j0));
    }
    assert!(worst_f <= 1e-13, "equations: {worst_f:e}");
    assert!(worst_j <= 1e-13, "Jacobians: {worst_j:e}");
}

/// A second method: the kernels' Jacobians against central differences of
/// their own values (step 1e-6 relative; truncation and rounding leave
/// about 1e-8).
#[test]
fn the_kernel_jacobians_equal_central_differences() {
    let mut r = Lcg(11);
    for _ in 0..100 {
        let (z, p) = turn_point(&mut r, (-0.1, 0.3), 0.2, 0.35);
        let (mut f, mut j) = ([0.0; 6], [0.0; 36]);
        trainer::trim_turn_jacobian(&z, &p, &mut f, &mut j);
        let mut fd = [0.0; 36];
        for c in 0..6 {
            let h = 1e-6 * z[c].abs().max(1e-2);
            let (mut zp, mut zm) = (z, z);
            zp[c] += h;
            zm[c] -= h;
            let (mut fp, mut fm) = ([0.0; 6], [0.0; 6]);
            trainer::trim_turn(&zp, &p, &mut fp);
            trainer::trim_turn(&zm, &p, &mut fm);
            for i in 0..6 {
                fd[c * 6 + i] = (fp[i] - fm[i]) / (2.0 * h);
            }
        }
        assert!(rel(&fd, &j) <= 1e-6, "{z:?} {p:?}: {:e}", rel(&fd, &j));
        let (z, p) = level_point(&mut r, (-0.2, 0.3), 0.35);
        let (mut f, mut j) = ([0.0; 3], [0.0; 9]);
        trainer::trim_level_jacobian(&z, &p, &mut f, &mut j);
        let mut fd = [0.0; 9];
        for c in 0..3 {
            let h = 1e-6 * z[c].abs().max(1e-2);
            let (mut zp, mut zm) = (z, z);
            zp[c] += h;
            zm[c] -= h;
            let (mut fp, mut fm) = ([0.0; 3], [0.0; 3]);
            trainer::trim_level(&zp, &p, &mut fp);
            trainer::trim_level(&zm, &p, &mut fm);
            for i in 0..3 {
                fd[c * 3 + i] = (fp[i] - fm[i]) / (2.0 * h);
            }
        }
        assert!(rel(&fd, &j) <= 1e-6, "{z:?} {p:?}: {:e}", rel(&fd, &j));
    }
}

const HARNESS: &str = r#"
#include <stdio.h>
int NAME_trim_level(const double z[3], const double p[3], double r[3]);
int NAME_trim_level_jacobian(const double z[3], const double p[3], double r[3], double J[9]);
int NAME_trim_turn(const double z[6], const double p[4], double r[6]);
int NAME_trim_turn_jacobian(const double z[6], const double p[4], double r[6], double J[36]);
int main(void)
{
    double zl[3], pl[3], zt[6], pt[4], rl[3], rl2[3], Jl[9], rt[6], rt2[6], Jt[36];
    for (;;) {
        int i;
        for (i = 0; i < 3; ++i) if (scanf("%lf", &zl[i]) != 1) return 0;
        for (i = 0; i < 3; ++i) if (scanf("%lf", &pl[i]) != 1) return 1;
        for (i = 0; i < 6; ++i) if (scanf("%lf", &zt[i]) != 1) return 1;
        for (i = 0; i < 4; ++i) if (scanf("%lf", &pt[i]) != 1) return 1;
        int s = NAME_trim_level(zl, pl, rl2) | NAME_trim_level_jacobian(zl, pl, rl, Jl)
              | NAME_trim_turn(zt, pt, rt2) | NAME_trim_turn_jacobian(zt, pt, rt, Jt);
        printf("%d", s);
        for (i = 0; i < 3; ++i) printf(" %.17g", rl[i]);
        for (i = 0; i < 3; ++i) printf(" %.17g", rl2[i]);
        for (i = 0; i < 9; ++i) printf(" %.17g", Jl[i]);
        for (i = 0; i < 6; ++i) printf(" %.17g", rt[i]);
        for (i = 0; i < 6; ++i) printf(" %.17g", rt2[i]);
        for (i = 0; i < 36; ++i) printf(" %.17g", Jt[i]);
        printf("\n");
    }
}
"#;

/// Generated C (strict flags) of the trim kernels for the table aircraft
/// equals the crate's equations and dual-number Jacobians over every
/// segment of its tables (alpha over [-0.3, 0.5], beta +-0.4, de +-0.45
/// cross every breakpoint and both outsides).
#[test]
fn generated_c_trim_kernels_for_the_table_aircraft_equal_the_crate() {
    let file = "aircraft/tables.toml";
    let ac = load(file).unwrap();
    let src = generate(Path::new(file), LangArg::C, Some("tab")).unwrap();
    assert!(
        src.contains("int tab_trim_turn_jacobian("),
        "no trim kernels"
    );
    let dir = std::env::temp_dir().join(format!("flightlin-trim-kernels-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("gen.c"), &src).unwrap();
    std::fs::write(dir.join("harness.c"), HARNESS.replace("NAME", "tab")).unwrap();
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let exe = dir.join("harness");
    let build = Command::new(&cc)
        .args([
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            "-O2",
        ])
        .arg(dir.join("gen.c"))
        .arg(dir.join("harness.c"))
        .arg("-o")
        .arg(&exe)
        .arg("-lm")
        .output()
        .expect("a C compiler (cc or $CC) is needed for this test");
    assert!(
        build.status.success(),
        "{}",
        String::from_utf8_lossy(&build.stderr)
    );
    let mut r = Lcg(99);
    let points: Vec<_> = (0..1000)
        .map(|_| {
            (
                level_point(&mut r, (-0.3, 0.5), 0.45),
                turn_point(&mut r, (-0.3, 0.5), 0.4, 0.45),
            )
        })
        .collect();
    let mut input = String::new();
    for ((zl, pl), (zt, pt)) in &points {
        for v in zl.iter().chain(pl).chain(zt).chain(pt) {
            input.push_str(&format!("{v:e} "));
        }
        input.push('\n');
    }
    let pf = dir.join("points.txt");
    std::fs::write(&pf, input).unwrap();
    let out = Command::new(&exe)
        .stdin(std::fs::File::open(&pf).unwrap())
        .output()
        .unwrap();
    assert!(out.status.success());
    let _ = std::fs::remove_dir_all(&dir);
    let text = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .map(|l| l.split_whitespace().map(|t| t.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), points.len());
    let mut worst = 0.0f64;
    for (row, ((zl, pl), (zt, pt))) in rows.iter().zip(&points) {
        // the points are parsed back from their printed form, as C read them
        let back = |v: &[f64]| -> Vec<f64> {
            v.iter()
                .map(|x| format!("{x:e}").parse().unwrap())
                .collect()
        };
        let (zl, pl, zt, pt) = (back(zl), back(pl), back(zt), back(pt));
        let zl: [f64; 3] = zl.try_into().unwrap();
        let pl: [f64; 3] = pl.try_into().unwrap();
        let zt: [f64; 6] = zt.try_into().unwrap();
        let pt: [f64; 4] = pt.try_into().unwrap();
        assert_eq!(row[0], 0.0, "a kernel reported a non-finite result");
        let (fl, jl) = level_reference(&ac, &zl, &pl);
        let (ft, jt) = turn_reference(&ac, &zt, &pt);
        worst = worst
            .max(rel(&row[1..4], &fl))
            .max(rel(&row[4..7], &fl))
            .max(rel(&row[7..16], &jl))
            .max(rel(&row[16..22], &ft))
            .max(rel(&row[22..28], &ft))
            .max(rel(&row[28..64], &jt));
    }
    assert!(worst <= 1e-13, "{worst:e}");
}

fn nan_level(_: &[f64; 3], _: &[f64; 3], r: &mut [f64; 3]) -> i32 {
    *r = [f64::NAN; 3];
    1
}
fn nan_level_jacobian(_: &[f64; 3], _: &[f64; 3], r: &mut [f64; 3], j: &mut [f64; 9]) -> i32 {
    *r = [f64::NAN; 3];
    *j = [f64::NAN; 9];
    1
}
fn nan_turn(_: &[f64; 6], _: &[f64; 4], r: &mut [f64; 6]) -> i32 {
    *r = [f64::NAN; 6];
    1
}
fn nan_turn_jacobian(_: &[f64; 6], _: &[f64; 4], r: &mut [f64; 6], j: &mut [f64; 36]) -> i32 {
    *r = [f64::NAN; 6];
    *j = [f64::NAN; 36];
    1
}

/// The trim runs on the kernels when the aircraft fits them: kernels that
/// return NaN make the level and turn trims fail (a sideslip, which has
/// no kernel, still trims); with the mass changed by a gram the same
/// kernels are not used and every trim succeeds on dual numbers.
#[test]
fn the_trim_runs_on_the_kernels_only_for_the_aircraft_they_were_generated_for() {
    let ac = load("aircraft/trainer.toml").unwrap();
    let mut gac = trainer_aircraft(&ac);
    let k = gac.aero.kernels.expect("the trainer has kernels");
    gac.aero.kernels = Some(GeneratedKernels {
        level: nan_level,
        level_jacobian: nan_level_jacobian,
        turn: nan_turn,
        turn_jacobian: nan_turn_jacobian,
        ..k
    });
    let opts = TrimOptions::default();
    let level = FlightCondition::level(60.0, 1000.0);
    let climb = FlightCondition::climb(50.0, 1000.0, 0.05);
    let turn = FlightCondition::turn_rate(60.0, 1000.0, 0.1);
    let side = FlightCondition::sideslip(55.0, 500.0, 0.05);
    assert!(trim(&gac, &level, &opts).is_err());
    assert!(trim(&gac, &climb, &opts).is_err());
    // the turn falls back to the full form (8 unknowns, no kernel), which
    // converges: the reduced form's kernel was tried first
    let t = trim(&gac, &turn, &opts).unwrap();
    assert!(t.max_residual < 1e-12);
    assert!(trim(&gac, &side, &opts).is_ok());
    gac.mass.m += 1e-3;
    for c in [level, climb, turn, side] {
        assert!(trim(&gac, &c, &opts).is_ok(), "{c:?}");
    }
}

#[allow(clippy::too_many_arguments)]
fn zero_state_space(
    _: &[f64; 9],
    _: &[f64; 9],
    _: &[f64; 4],
    _: f64,
    m: &mut [f64; 81],
    k: &mut [f64; 81],
    u: &mut [f64; 36],
    a: &mut [f64; 81],
    b: &mut [f64; 36],
) -> i32 {
    for (i, v) in m.iter_mut().enumerate() {
        *v = if i % 10 == 0 { 1.0 } else { 0.0 };
    }
    *k = [0.0; 81];
    *u = [0.0; 36];
    *a = [0.0; 81];
    *b = [0.0; 36];
    0
}

#[allow(clippy::too_many_arguments)]
fn failing_state_space(
    _: &[f64; 9],
    _: &[f64; 9],
    _: &[f64; 4],
    _: f64,
    m: &mut [f64; 81],
    _: &mut [f64; 81],
    _: &mut [f64; 36],
    _: &mut [f64; 81],
    _: &mut [f64; 36],
) -> i32 {
    m[0] = f64::NAN;
    1
}

/// The largest eigenvalue modulus (1/s) of each point of a sweep.
fn largest_moduli<A>(
    a: &NonlinearAircraft<A>,
    speeds: &flightlin::analysis::sweep::Range,
    alts: &flightlin::analysis::sweep::Range,
) -> Vec<f64>
where
    A: flightlin::model::aerodynamics::AeroModel + flightlin::aero::buildup::ModelChecks + Sync,
{
    use flightlin::analysis::sweep::{sweep, SweepPoint};
    let mut rows: Vec<SweepPoint> = Vec::new();
    sweep(a, speeds, alts, true, 2, |r: &[SweepPoint]| {
        rows.extend_from_slice(r);
        Ok(())
    })
    .unwrap();
    rows.iter()
        .map(|p| {
            let r = p.result.as_ref().unwrap();
            r.longitudinal
                .iter()
                .chain(&r.lateral)
                .fold(0.0f64, |m, e| m.max(e.0.hypot(e.1)))
        })
        .collect()
}

/// The sweep linearizes by the generated state space when the aircraft
/// fits it: a state space of `A = 0` gives zero eigenvalues; one that
/// reports a non-finite entry falls back to the generic linearization
/// (the eigenvalues of the build-up itself, by dual numbers); with the mass
/// changed it is not used.
#[test]
fn the_sweep_runs_on_the_generated_state_space_only_for_its_aircraft() {
    use flightlin::analysis::sweep::Range;
    let ac = load("aircraft/trainer.toml").unwrap();
    let speeds = Range {
        start: 50.0,
        stop: 60.0,
        count: 2,
    };
    let alts = Range {
        start: 0.0,
        stop: 1000.0,
        count: 2,
    };
    let run = |a: &NonlinearAircraft<_>| largest_moduli(a, &speeds, &alts);
    // the reference: the build-up itself, linearized by dual numbers
    let generic = largest_moduli(&ac, &speeds, &alts);
    assert!(generic.iter().all(|m| *m > 1e-3), "{generic:?}");
    let mut gac = trainer_aircraft(&ac);
    let k = gac.aero.kernels.unwrap();
    gac.aero.kernels = Some(GeneratedKernels {
        state_space: zero_state_space,
        ..k
    });
    assert!(run(&gac).iter().all(|m| *m == 0.0));
    gac.aero.kernels = Some(GeneratedKernels {
        state_space: failing_state_space,
        ..k
    });
    let fallback = run(&gac);
    for (a, b) in fallback.iter().zip(&generic) {
        assert!((a - b).abs() <= 1e-9 * b, "{a} against {b}");
    }
    gac.aero.kernels = Some(GeneratedKernels {
        state_space: zero_state_space,
        ..k
    });
    gac.mass.m += 1e-3;
    assert!(run(&gac).iter().all(|m| *m > 1e-3));
}

/// The bare kernel solves give the trim's unknowns (the same Newton on the
/// same kernels, without the report) at level, climbing and turning
/// conditions, and typed errors for bad parameters and a failed solve.
#[test]
fn the_bare_kernel_solves_equal_the_trim() {
    use flightlin::analysis::trim::kernels::{solve_level, solve_turn};
    use flightlin::analysis::trim::Maneuver;
    use flightlin::model::atmosphere::density;
    let ac = load("aircraft/trainer.toml").unwrap();
    let gac = trainer_aircraft(&ac);
    let k = gac.aero.kernels.unwrap();
    let opts = TrimOptions::default();
    for (v, h, gamma) in [
        (60.0, 1000.0, 0.0),
        (40.0, 0.0, 0.05),
        (85.0, 3500.0, -0.03),
    ] {
        let cond = if gamma == 0.0 {
            FlightCondition::level(v, h)
        } else {
            FlightCondition::climb(v, h, gamma)
        };
        let t = trim(&ac, &cond, &opts).unwrap();
        let s = solve_level(&k, [v, gamma, density(h)], [0.0, 0.0, 0.5], &opts).unwrap();
        for (a, b) in s.z.iter().zip([t.alpha, t.controls[1], t.controls[0]]) {
            assert!((a - b).abs() <= 1e-12, "{cond:?}: {a} against {b}");
        }
    }
    for (v, h, rate) in [(60.0, 1000.0, 0.1), (45.0, 500.0, -0.2)] {
        let cond = FlightCondition::turn_rate(v, h, rate);
        assert!(matches!(cond.maneuver, Maneuver::Turn { .. }));
        let t = trim(&ac, &cond, &opts).unwrap();
        let s = solve_turn(
            &k,
            [v, 0.0, density(h), rate],
            [0.0, 0.0, 0.5, 0.0, 0.0, 0.0],
            &opts,
        )
        .unwrap();
        let c = t.controls;
        for (a, b) in s.z.iter().zip([t.alpha, t.beta, c[0], c[1], c[2], c[3]]) {
            assert!((a - b).abs() <= 1e-12, "{cond:?}: {a} against {b}");
        }
    }
    let field = |e: flightlin::Error| match e {
        flightlin::Error::OutOfRange { field, .. } => field,
        e => panic!("{e:?}"),
    };
    let e = solve_level(&k, [-1.0, 0.0, 1.1], [0.0, 0.0, 0.5], &opts).unwrap_err();
    assert_eq!(field(e), "V");
    let e = solve_turn(&k, [60.0, 0.0, f64::NAN, 0.1], [0.0; 6], &opts).unwrap_err();
    assert_eq!(field(e), "rho");
    let e = solve_level(&k, [60.0, 0.0, 1.1], [0.0, f64::INFINITY, 0.5], &opts).unwrap_err();
    assert_eq!(field(e), "start de");
    let few = TrimOptions {
        max_iterations: 1,
        ..TrimOptions::default()
    };
    match solve_level(&k, [60.0, 0.0, 1.1], [0.0, 0.0, 0.5], &few) {
        Err(flightlin::Error::TrimNotConverged { residual, .. }) => assert!(residual > 0.0),
        r => panic!("{r:?}"),
    }
}
