//! Generated code (`flightlin codegen`, `analysis::codegen`): the generated
//! Rust (the checked-in trainer) and the generated C (compiled here with
//! the system C compiler) against the crate's dual-number `F`, `M`, `K`,
//! `U` at random points, `A`, `B` against the generic linearization, the
//! domain codes at points outside each bound, byte-identical regeneration,
//! and the command's bad inputs.

use flightlin::analysis::codegen::generated::{trainer_model, GeneratedModel};
use flightlin::analysis::linearize::{jacobians, linearize_aircraft, ImplicitSystem};
use flightlin::analysis::trim::{trim, FlightCondition, TrimOptions};
use flightlin::buildup::{load, BuildUp, NonlinearAircraft};
use flightlin::cli::codegen::{generate, generate_split, generate_with, LangArg, LayoutArg};
use flightlin::model::equations::residual;
use nalgebra::{SMatrix, SVector};
use std::path::{Path, PathBuf};
use std::process::Command;

const TRAINER: &str = "aircraft/trainer.toml";

/// Deterministic uniform numbers in [0, 1) (a 64-bit LCG, top 53 bits).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

/// A point `(x', x, u, rho)`: sideslip, rates and bank spread widely.
type Point = ([f64; 9], [f64; 9], [f64; 4], f64);

fn random_point(r: &mut Lcg, alpha_range: (f64, f64)) -> Point {
    random_point_in(r, alpha_range, 0.3, 0.4)
}

/// A point with alpha in `alpha_range`, |beta| below `beta_max` and |de|,
/// |da|, |dr| below `deflection` (rad).
fn random_point_in(r: &mut Lcg, alpha_range: (f64, f64), beta_max: f64, deflection: f64) -> Point {
    let va = r.range(25.0, 95.0);
    let alpha = r.range(alpha_range.0, alpha_range.1);
    let beta = r.range(-beta_max, beta_max);
    let x = [
        va * alpha.cos() * beta.cos(),
        va * beta.sin(),
        va * alpha.sin() * beta.cos(),
        r.range(-1.5, 1.5),
        r.range(-1.0, 1.0),
        r.range(-1.0, 1.0),
        r.range(-1.5, 1.5),
        r.range(-1.2, 1.2),
        r.range(-3.0, 3.0),
    ];
    let xd: [f64; 9] = std::array::from_fn(|_| r.range(-5.0, 5.0));
    let u = [
        r.range(0.0, 1.0),
        r.range(-deflection, deflection),
        r.range(-deflection, deflection),
        r.range(-deflection, deflection),
    ];
    (xd, x, u, r.range(0.4, 1.3))
}

/// The crate's `F`, `M`, `K`, `U` by the generic model and dual numbers.
fn reference(
    ac: &NonlinearAircraft<BuildUp>,
    p: &Point,
) -> (
    SVector<f64, 9>,
    SMatrix<f64, 9, 9>,
    SMatrix<f64, 9, 9>,
    SMatrix<f64, 9, 4>,
) {
    let rigid = ac.at_density(p.3);
    let (xd, x, u) = (
        SVector::from(p.0),
        SVector::from(p.1),
        SVector::<f64, 4>::from(p.2),
    );
    let f = residual(&rigid, &xd, &x, &u);
    let (m, k, uu) = jacobians(&rigid, &xd, &x, &u);
    (f, m, k, uu)
}

/// Largest difference relative to the largest entry of `b`.
fn rel(a: &[f64], b: &[f64]) -> f64 {
    let big = b.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs() / big))
}

fn row_major<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> Vec<f64> {
    (0..R * C).map(|q| m[(q / C, q % C)]).collect()
}

#[test]
fn the_checked_in_trainer_equals_the_dual_numbers_at_1000_points() {
    let ac = load(TRAINER).unwrap();
    let mut r = Lcg(17);
    let mut worst = [0.0f64; 4];
    for _ in 0..1000 {
        let p = random_point(&mut r, (-0.3, 0.5));
        let (f, m, k, u) = reference(&ac, &p);
        let g = trainer_model(p.3);
        let (gf, ok) = g.residual_f64(&p.0, &p.1, &p.2);
        assert!(ok);
        let (gm, gk, gu, ok) = g.jacobians_f64(&p.0, &p.1, &p.2);
        assert!(ok);
        let e = [
            rel(&gf, f.as_slice()),
            rel(gm.as_slice(), m.as_slice()),
            rel(gk.as_slice(), k.as_slice()),
            rel(gu.as_slice(), u.as_slice()),
        ];
        for i in 0..4 {
            worst[i] = worst[i].max(e[i]);
        }
    }
    assert!(worst.iter().all(|e| *e <= 1e-13), "F, M, K, U: {worst:?}");
}

#[test]
fn generated_a_and_b_equal_the_generic_linearization_at_the_bench_trims() {
    let ac = load(TRAINER).unwrap();
    let level = FlightCondition::level(60.0, 1000.0);
    let turn = FlightCondition::turn_rate(60.0, 1000.0, 0.1);
    for cond in [level, turn] {
        let t = trim(&ac, &cond, &TrimOptions::default()).unwrap();
        let rho = t.rho;
        let generic = linearize_aircraft(&ac.at_density(rho), &t.state, &t.controls).unwrap();
        let gen = trainer_model(rho).linearize(&t.state, &t.controls).unwrap();
        for (name, a, b) in [
            ("M", row_major(&gen.m), row_major(&generic.m)),
            ("K", row_major(&gen.k), row_major(&generic.k)),
            ("U", row_major(&gen.u), row_major(&generic.u)),
            ("A", row_major(&gen.a), row_major(&generic.a)),
            ("B", row_major(&gen.b), row_major(&generic.b)),
        ] {
            let e = rel(&a, &b);
            assert!(e <= 1e-13, "{name}: {e:e} at {cond:?}");
        }
    }
}

#[test]
fn the_generated_model_as_an_implicit_system_has_the_generic_jacobians() {
    // the trait's default Jacobians (dual numbers through the first-order
    // expansion) equal the generated ones, and both the generic model's
    let ac = load(TRAINER).unwrap();
    let mut r = Lcg(5);
    for _ in 0..50 {
        let p = random_point(&mut r, (-0.2, 0.3));
        let g: GeneratedModel = trainer_model(p.3);
        let (xd, x, u) = (
            SVector::from(p.0),
            SVector::from(p.1),
            SVector::<f64, 4>::from(p.2),
        );
        let fm = g.residual(
            &flightlin::analysis::linearize::seed(&xd),
            &flightlin::analysis::linearize::constant(&x),
            &flightlin::analysis::linearize::constant(&u),
        );
        let m_dual = flightlin::analysis::linearize::jacobian_of(&fm);
        let (m, _, _) = jacobians(&g, &xd, &x, &u);
        let (_, mref, _, _) = reference(&ac, &p);
        assert!(rel(m_dual.as_slice(), mref.as_slice()) <= 1e-13);
        assert!(rel(m.as_slice(), mref.as_slice()) <= 1e-13);
    }
}

#[test]
fn regenerating_the_trainer_gives_the_same_bytes() {
    const DIR: &str = "src/analysis/codegen/generated/trainer";
    let files =
        generate_split(Path::new(TRAINER), LayoutArg::ColumnMajor, Some("trainer")).unwrap();
    let stale = format!(
        "{DIR}/ is stale: regenerate it with `flightlin codegen aircraft/trainer.toml --lang rust \
         --name trainer --layout column-major --split --out {DIR}`"
    );
    for (name, src) in &files {
        let checked_in = std::fs::read_to_string(format!("{DIR}/{name}")).unwrap_or_default();
        assert!(*src == checked_in, "{name}: {stale}");
    }
    // nothing else in the directory
    let mut names: Vec<String> = std::fs::read_dir(DIR)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let mut want: Vec<String> = files.iter().map(|f| f.0.clone()).collect();
    want.sort();
    assert_eq!(names, want, "{stale}");
    // the split module has the single file's functions, byte for byte
    let single = generate_with(
        Path::new(TRAINER),
        LangArg::Rust,
        LayoutArg::ColumnMajor,
        Some("trainer"),
    )
    .unwrap();
    for (name, src) in &files[1..] {
        let body = &src[src.find("\n\n").unwrap()..];
        assert!(single.contains(body), "{name}");
    }
    // and twice in a row the same C
    let c1 = generate(Path::new(TRAINER), LangArg::C, Some("trainer")).unwrap();
    let c2 = generate(Path::new(TRAINER), LangArg::C, Some("trainer")).unwrap();
    assert_eq!(c1, c2);
}

/// A fresh directory of its own for each call (tests run in parallel).
fn scratch(name: &str) -> PathBuf {
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let d = std::env::temp_dir().join(format!(
        "flightlin-codegen-{}-{name}-{k}",
        std::process::id()
    ));
    std::fs::create_dir_all(&d).unwrap();
    d
}

const HARNESS: &str = r#"
#include <stdio.h>
int NAME_residual(const double xdot[9], const double x[9], const double u[4], double rho, double F[9]);
int NAME_jacobians(const double xdot[9], const double x[9], const double u[4], double rho,
                   double M[81], double K[81], double U[36]);
int NAME_state_space(const double xdot[9], const double x[9], const double u[4], double rho,
                     double M[81], double K[81], double U[36], double A[81], double B[36]);
int NAME_domain(const double x[9], const double u[4], double rho);
int main(void)
{
    double xd[9], x[9], u[4], rho, F[9], M[81], K[81], U[36], A[81], B[36];
    for (;;) {
        int i;
        for (i = 0; i < 9; ++i) if (scanf("%lf", &xd[i]) != 1) return 0;
        for (i = 0; i < 9; ++i) if (scanf("%lf", &x[i]) != 1) return 1;
        for (i = 0; i < 4; ++i) if (scanf("%lf", &u[i]) != 1) return 1;
        if (scanf("%lf", &rho) != 1) return 1;
        int s1 = NAME_residual(xd, x, u, rho, F);
        int s2 = NAME_jacobians(xd, x, u, rho, M, K, U);
        int s3 = NAME_state_space(xd, x, u, rho, M, K, U, A, B);
        printf("%d %d %d %d", s1, s2, s3, NAME_domain(x, u, rho));
        for (i = 0; i < 9; ++i) printf(" %.17g", F[i]);
        for (i = 0; i < 81; ++i) printf(" %.17g", M[i]);
        for (i = 0; i < 81; ++i) printf(" %.17g", K[i]);
        for (i = 0; i < 36; ++i) printf(" %.17g", U[i]);
        printf("\n");
    }
}
"#;

/// The C compiler: `$CC` or `cc`.
fn cc() -> String {
    std::env::var("CC").unwrap_or_else(|_| "cc".into())
}

/// Generate C for `file`, compile it with the strict flags of the issue and
/// the harness, run it on `points`; one line of numbers per point.
fn run_c(file: &str, name: &str, points: &[Point]) -> Vec<Vec<f64>> {
    let src = generate(Path::new(file), LangArg::C, Some(name)).unwrap();
    run_c_source(&src, name, points)
}

/// Compile the generated C `src` (functions `name_...`) with the harness
/// and run it on `points`.
fn run_c_source(src: &str, name: &str, points: &[Point]) -> Vec<Vec<f64>> {
    let dir = scratch(name);
    std::fs::write(dir.join("gen.c"), src).unwrap();
    std::fs::write(dir.join("harness.c"), HARNESS.replace("NAME", name)).unwrap();
    let obj = Command::new(cc())
        .args([
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            "-O2",
            "-c",
        ])
        .arg(dir.join("gen.c"))
        .arg("-o")
        .arg(dir.join("gen.o"))
        .output()
        .expect("a C compiler (cc or $CC) is needed for this test");
    assert!(
        obj.status.success(),
        "the generated C does not compile cleanly:\n{}",
        String::from_utf8_lossy(&obj.stderr)
    );
    let exe = dir.join("harness");
    let link = Command::new(cc())
        .args(["-std=c99", "-O2"])
        .arg(dir.join("harness.c"))
        .arg(dir.join("gen.o"))
        .arg("-o")
        .arg(&exe)
        .arg("-lm")
        .output()
        .unwrap();
    assert!(
        link.status.success(),
        "{}",
        String::from_utf8_lossy(&link.stderr)
    );
    let mut input = String::new();
    for p in points {
        for v in p.0.iter().chain(p.1.iter()).chain(p.2.iter()) {
            input.push_str(&format!("{v:e} "));
        }
        input.push_str(&format!("{:e}\n", p.3));
    }
    // the points from a file: writing them to a pipe while the harness
    // fills its output pipe would deadlock
    let points_file = dir.join("points.txt");
    std::fs::write(&points_file, input).unwrap();
    let out = Command::new(&exe)
        .stdin(std::fs::File::open(&points_file).unwrap())
        .output()
        .unwrap();
    assert!(out.status.success());
    let _ = std::fs::remove_dir_all(&dir);
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| l.split_whitespace().map(|t| t.parse().unwrap()).collect())
        .collect()
}

/// The C of `file` at the `points` equals the crate's `F`, `M`, `K`, `U`.
fn c_equals_the_crate(file: &str, name: &str, points: &[Point]) {
    let ac = load(file).unwrap();
    let rows = run_c(file, name, points);
    assert_eq!(rows.len(), points.len());
    let mut worst = [0.0f64; 4];
    for (p, row) in points.iter().zip(&rows) {
        assert_eq!(&row[..3], &[0.0, 0.0, 0.0], "status at {p:?}");
        let (f, m, k, u) = reference(&ac, p);
        let e = [
            rel(&row[4..13], f.as_slice()),
            rel(&row[13..94], &row_major(&m)),
            rel(&row[94..175], &row_major(&k)),
            rel(&row[175..211], &row_major(&u)),
        ];
        for i in 0..4 {
            worst[i] = worst[i].max(e[i]);
        }
    }
    assert!(
        worst.iter().all(|e| *e <= 1e-13),
        "{file}: F, M, K, U {worst:?}"
    );
}

#[test]
fn generated_c_for_the_trainer_equals_the_crate_at_1000_points() {
    let mut r = Lcg(99);
    let points: Vec<Point> = (0..1000)
        .map(|_| random_point(&mut r, (-0.3, 0.5)))
        .collect();
    c_equals_the_crate(TRAINER, "trainer", &points);
}

#[test]
fn domain_codes_of_the_generated_trainer() {
    use flightlin::analysis::codegen::generated::trainer;
    let x = [60.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.02, 0.0];
    let u = [0.5, 0.0, 0.0, 0.0];
    assert_eq!(trainer::domain(&x, &u, 1.1), 0);
    let mut nan = x;
    nan[4] = f64::NAN;
    assert_eq!(trainer::domain(&nan, &u, 1.1), 1);
    assert_eq!(trainer::domain(&x, &[f64::INFINITY, 0.0, 0.0, 0.0], 1.1), 1);
    assert_eq!(trainer::domain(&x, &u, 0.0), 2);
    assert_eq!(trainer::domain(&x, &u, -1.0), 2);
    let slow = [1e-4, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    assert_eq!(trainer::domain(&slow, &u, 1.1), 3);
    let fast = [1e151, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    assert_eq!(trainer::domain(&fast, &u, 1.1), 3);
    let sideways = [0.0, 30.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    assert_eq!(trainer::domain(&sideways, &u, 1.1), 4);
    // and the header lists exactly these codes
    let src = std::fs::read_to_string("src/analysis/codegen/generated/trainer/mod.rs").unwrap();
    for code in [
        "//!   0  inside",
        "//!   1  ",
        "//!   2  ",
        "//!   3  airspeed",
        "//!   4  U = W = 0",
    ] {
        assert!(src.contains(code), "{code}");
    }
}

fn flightlin(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_flightlin"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn codegen_bad_inputs() {
    for bad in ["1abc", "a-b", "", "int", "x y"] {
        let o = flightlin(&["codegen", TRAINER, "--name", bad]);
        assert_eq!(o.status.code(), Some(2), "--name {bad:?}");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(e.contains("--name"), "{e}");
    }
    let o = flightlin(&["codegen", TRAINER, "--lang", "fortran"]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("c") && e.contains("rust") && e.contains("fortran"),
        "{e}"
    );
    // --split is for a Rust module directory
    let o = flightlin(&["codegen", TRAINER, "--split"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--split"));
    // an unreadable aircraft: the same error as linearize
    let missing = "no/such/aircraft.toml";
    let a = flightlin(&["codegen", missing]);
    let b = flightlin(&["linearize", missing]);
    assert_eq!(a.status.code(), b.status.code());
    assert_eq!(a.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&a.stderr).contains(missing));
    // --out writes the file (and only a whole one), printing its path
    let dir = scratch("out");
    let out = dir.join("trainer.c");
    let o = flightlin(&[
        "codegen",
        TRAINER,
        "--name",
        "trainer",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let written = std::fs::read_to_string(&out).unwrap();
    assert_eq!(
        written,
        generate(Path::new(TRAINER), LangArg::C, Some("trainer")).unwrap()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn trims_on_the_generated_trainer_equal_the_generic_ones() {
    use flightlin::analysis::codegen::generated::trainer_aircraft;
    let ac = load(TRAINER).unwrap();
    let gac = trainer_aircraft(&ac);
    for cond in [
        FlightCondition::level(60.0, 1000.0),
        FlightCondition::turn_rate(60.0, 1000.0, 0.1),
        FlightCondition::climb(45.0, 2500.0, 0.05),
        FlightCondition::sideslip(55.0, 500.0, 0.05),
        FlightCondition::pull_up(70.0, 1000.0, 1.5),
    ] {
        let a = trim(&ac, &cond, &TrimOptions::default()).unwrap();
        let b = trim(&gac, &cond, &TrimOptions::default()).unwrap();
        let d = (a.state - b.state)
            .abs()
            .max()
            .max((a.controls - b.controls).abs().max());
        assert!(d <= 1e-12, "{cond:?}: {d:e}");
        // and the generated linearization at it equals the generic one
        let la = a.linearize(&ac).unwrap();
        let lb = b.linearize(&gac).unwrap();
        assert!(rel(lb.a.as_slice(), la.a.as_slice()) <= 1e-12, "{cond:?}");
        assert!(rel(lb.b.as_slice(), la.b.as_slice()) <= 1e-12, "{cond:?}");
    }
}

#[test]
fn a_sweep_on_the_generated_trainer_equals_the_generic_sweep() {
    use flightlin::analysis::codegen::generated::trainer_aircraft;
    use flightlin::analysis::sweep::{sweep, Range, SweepPoint};
    let ac = load(TRAINER).unwrap();
    let gac = trainer_aircraft(&ac);
    let speeds = Range {
        start: 35.0,
        stop: 90.0,
        count: 12,
    };
    let alts = Range {
        start: 0.0,
        stop: 4000.0,
        count: 9,
    };
    let collect = |gen: bool| {
        let mut rows: Vec<SweepPoint> = Vec::new();
        let sink = |r: &[SweepPoint]| {
            rows.extend_from_slice(r);
            Ok(())
        };
        let n = if gen {
            sweep(&gac, &speeds, &alts, true, 8, sink).unwrap()
        } else {
            sweep(&ac, &speeds, &alts, true, 8, sink).unwrap()
        };
        (n, rows)
    };
    let (na, a) = collect(false);
    let (nb, b) = collect(true);
    assert_eq!(na, nb);
    assert_eq!(na, 12 * 9);
    for (p, q) in a.iter().zip(&b) {
        let (r, s) = (p.result.as_ref().unwrap(), q.result.as_ref().unwrap());
        for (x, y) in [
            (r.alpha, s.alpha),
            (r.theta, s.theta),
            (r.dt, s.dt),
            (r.de, s.de),
        ] {
            assert!(
                (x - y).abs() <= 1e-12,
                "V {} h {}: {x} against {y}",
                p.speed,
                p.altitude
            );
        }
        for (e, f) in r
            .longitudinal
            .iter()
            .chain(&r.lateral)
            .zip(s.longitudinal.iter().chain(&s.lateral))
        {
            let scale = e.0.hypot(e.1).max(1.0);
            assert!(
                (e.0 - f.0).abs().max((e.1 - f.1).abs()) <= 1e-9 * scale,
                "{e:?} {f:?}"
            );
        }
    }
}

#[test]
fn the_readme_c_example_compiles_and_prints_the_crate_numbers() {
    let readme = include_str!("../../README.md");
    let start = readme.find("```c\n").expect("a C example in the README") + 5;
    let example = &readme[start..start + readme[start..].find("```").unwrap()];
    assert!(
        example.lines().count() <= 12,
        "the README's C example is about ten lines"
    );
    let dir = scratch("readme");
    let src = generate(Path::new(TRAINER), LangArg::C, Some("trainer")).unwrap();
    std::fs::write(dir.join("trainer.c"), src).unwrap();
    std::fs::write(dir.join("main.c"), example).unwrap();
    let exe = dir.join("example");
    let o = Command::new(cc())
        .args([
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            "-O2",
        ])
        .arg(dir.join("main.c"))
        .arg(dir.join("trainer.c"))
        .arg("-o")
        .arg(&exe)
        .arg("-lm")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let run = Command::new(&exe).output().unwrap();
    assert!(run.status.success());
    let out = String::from_utf8(run.stdout).unwrap();
    // the same two entries of K from the crate at the README's numbers
    let ac = load(TRAINER).unwrap();
    let p: Point = (
        [0.0; 9],
        [59.99295, 0.0, 0.919616, 0.0, 0.0, 0.0, 0.0, 0.01532828, 0.0],
        [0.47103, 0.0273658, 0.0, 0.0],
        1.111642,
    );
    let (_, _, k, _) = reference(&ac, &p);
    let want = format!(
        "dZ/dW = {} N s/m, dM/dq = {} N m s",
        c_g(k[(2, 2)]),
        c_g(k[(4, 4)])
    );
    assert_eq!(out.trim(), want);
    let _ = std::fs::remove_dir_all(&dir);
}

/// `x` as C's `%g` prints it (6 significant digits, trailing zeros dropped).
fn c_g(x: f64) -> String {
    let e = x.abs().log10().floor() as i32;
    if (-5..6).contains(&e) {
        let s = format!("{:.*}", (5 - e).max(0) as usize, x);
        let s = if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        };
        s
    } else {
        let m = format!("{:.5e}", x);
        let (mant, exp) = m.split_once('e').unwrap();
        let mant = mant.trim_end_matches('0').trim_end_matches('.');
        let exp: i32 = exp.parse().unwrap();
        format!("{mant}e{}{:02}", if exp < 0 { '-' } else { '+' }, exp.abs())
    }
}

/// A user's own model, traced through the library: drag along -x with a
/// speed-dependent coefficient and a pitch damping moment, `rho` used.
struct UserModel;

impl flightlin::model::aerodynamics::AeroModel for UserModel {
    fn actions<D: flightlin::model::scalar::Scalar>(
        &self,
        air: &flightlin::model::aerodynamics::AirData<D>,
    ) -> flightlin::model::aerodynamics::Actions<D> {
        let v2 = air.v.dot(&air.v);
        let va = v2.sqrt();
        let mut a = flightlin::model::aerodynamics::Actions::zero();
        let cd = D::from(0.03) + D::from(1e-4) * va + air.controls[1] * air.controls[1];
        a.force[0] = -air.rho * v2 * cd * 5.0 + air.controls[0] * 2000.0;
        a.force[2] = -air.rho * v2 * (D::from(0.4) + air.v[2] / va * 4.5) * 8.0;
        a.moment[1] = -air.rho * va * air.omega[1] * 300.0 - air.v_dot[2] * 20.0;
        a
    }
}
impl flightlin::buildup::ModelChecks for UserModel {}

#[test]
fn a_users_own_model_is_traced_through_the_library() {
    use flightlin::analysis::codegen::{emit, trace_aircraft, Lang, Provenance};
    use flightlin::model::equations::RigidAircraft;
    use flightlin::model::rigid_body::MassProperties;
    let mass = MassProperties::new(900.0, 1000.0, 1500.0, 2000.0, 50.0).unwrap();
    let traced = trace_aircraft(&mass, 9.80665, &UserModel).unwrap();
    let p = Provenance {
        aircraft: "user".into(),
        file: "(a Rust AeroModel)".into(),
        sha256: "-".into(),
        command: "flightlin::analysis::codegen::emit".into(),
    };
    let src = emit(&traced, Lang::C, "user", &p).unwrap();
    let mut r = Lcg(3);
    let points: Vec<Point> = (0..200)
        .map(|_| random_point(&mut r, (-0.3, 0.4)))
        .collect();
    let rows = run_c_source(&src, "user", &points);
    for (pt, row) in points.iter().zip(&rows) {
        let ac = RigidAircraft {
            mass,
            g: 9.80665,
            rho: pt.3,
            altitude: None,
            speed_of_sound: None,
            aero: UserModel,
        };
        let (xd, x, u) = (
            SVector::from(pt.0),
            SVector::from(pt.1),
            SVector::<f64, 4>::from(pt.2),
        );
        let f = residual(&ac, &xd, &x, &u);
        let (m, k, uu) = jacobians(&ac, &xd, &x, &u);
        assert!(rel(&row[4..13], f.as_slice()) <= 1e-13);
        assert!(rel(&row[13..94], &row_major(&m)) <= 1e-13);
        assert!(rel(&row[94..175], &row_major(&k)) <= 1e-13);
        assert!(rel(&row[175..211], &row_major(&uu)) <= 1e-13);
    }
}

const TABLES: &str = "aircraft/tables.toml";

#[test]
fn generated_c_for_the_table_aircraft_equals_the_crate_on_every_segment() {
    // alpha over [-0.3, 0.5] and beta over [-0.4, 0.4] cross every segment
    // of the alpha tables (breakpoints -0.2..0.4) and of the beta axis
    // (-0.3..0.3), and both ends beyond them; de over [-0.45, 0.45] the
    // de axis (-0.35..0.35). Not exactly on a breakpoint: there the crate
    // (libm's atan2) and the C (the system's) may differ by an ulp and
    // take the segments on either side.
    let mut r = Lcg(2024);
    let points: Vec<Point> = (0..1000)
        .map(|_| random_point_in(&mut r, (-0.3, 0.5), 0.4, 0.45))
        .collect();
    // every segment and both outsides of every axis are visited
    let alpha = |p: &Point| p.1[2].atan2(p.1[0]);
    let beta = |p: &Point| (p.1[1] / (p.1[0].hypot(p.1[1]).hypot(p.1[2]))).asin();
    type Of = Box<dyn Fn(&Point) -> f64>;
    let axes: [(&str, Vec<f64>, Of); 4] = [
        (
            "alpha",
            vec![-0.2, -0.1, 0.0, 0.1, 0.2, 0.3, 0.4],
            Box::new(alpha),
        ),
        ("Cl alpha", vec![-0.2, 0.0, 0.15, 0.3], Box::new(alpha)),
        ("beta", vec![-0.3, -0.1, 0.0, 0.1, 0.3], Box::new(beta)),
        (
            "de",
            vec![-0.35, -0.15, 0.0, 0.15, 0.35],
            Box::new(|p: &Point| p.2[1]),
        ),
    ];
    for (name, bp, of) in &axes {
        let mut seen = vec![0usize; bp.len() + 1];
        for p in &points {
            seen[bp.partition_point(|b| *b <= of(p))] += 1;
        }
        assert!(seen.iter().all(|n| *n > 0), "{name}: {seen:?}");
    }
    c_equals_the_crate(TABLES, "tables", &points);
}

#[test]
fn domain_codes_of_the_table_aircraft() {
    let src = generate(Path::new(TABLES), LangArg::C, Some("tables")).unwrap();
    for line in [
        "5  alpha outside the breakpoints [-0.2, 0.4] of table `aero.CL.tables[0]`",
        "6  alpha outside the breakpoints [-0.2, 0.4] of table `aero.Cn.tables[0]`",
        "7  beta outside the breakpoints [-0.3, 0.3] of table `aero.Cn.tables[0]`",
    ] {
        assert!(src.contains(line), "{line}");
    }
    let state = |alpha: f64, beta: f64| {
        let va = 50.0;
        (
            [0.0; 9],
            [
                va * alpha.cos() * beta.cos(),
                va * beta.sin(),
                va * alpha.sin() * beta.cos(),
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
            [0.5, 0.0, 0.0, 0.0],
            1.0,
        )
    };
    let pts = [
        state(0.05, 0.0),
        state(0.45, 0.0),
        state(-0.25, 0.0),
        state(0.05, 0.35),
        state(0.05, -0.35),
    ];
    let rows = run_c_source(&src, "tables", &pts);
    let codes: Vec<f64> = rows.iter().map(|r| r[3]).collect();
    // alpha beyond either end: the first error table (CL) names it
    assert_eq!(codes, vec![0.0, 5.0, 5.0, 7.0, 7.0]);
}

const RUST_HARNESS: &str = r#"
#[allow(dead_code)] // the harness calls three of the module's functions
mod NAME;
use std::io::Read;
fn main() {
    let mut s = String::new();
    std::io::stdin().read_to_string(&mut s).unwrap();
    let v: Vec<f64> = s.split_whitespace().map(|t| t.parse().unwrap()).collect();
    for p in v.chunks(23) {
        let xd: [f64; 9] = p[0..9].try_into().unwrap();
        let x: [f64; 9] = p[9..18].try_into().unwrap();
        let u: [f64; 4] = p[18..22].try_into().unwrap();
        let (mut f, mut m, mut k, mut uu) = ([0.0; 9], [0.0; 81], [0.0; 81], [0.0; 36]);
        let s1 = NAME::residual(&xd, &x, &u, p[22], &mut f);
        let s2 = NAME::jacobians(&xd, &x, &u, p[22], &mut m, &mut k, &mut uu);
        let mut line = format!("{s1} {s2} 0 {}", NAME::domain(&x, &u, p[22]));
        for y in f.iter().chain(&m).chain(&k).chain(&uu) {
            line.push_str(&format!(" {y:e}"));
        }
        println!("{line}");
    }
}
"#;

#[test]
fn generated_rust_for_the_table_aircraft_equals_the_crate_on_every_segment() {
    // the generated module compiled by rustc on its own (only std), with
    // the lints of the crate denied
    let name = "tables";
    let dir = scratch("rust");
    let src = generate(Path::new(TABLES), LangArg::Rust, Some(name)).unwrap();
    std::fs::write(dir.join(format!("{name}.rs")), &src).unwrap();
    std::fs::write(dir.join("main.rs"), RUST_HARNESS.replace("NAME", name)).unwrap();
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let exe = dir.join("harness");
    let o = Command::new(rustc)
        .args(["--edition", "2021", "-O", "-D", "warnings"])
        .arg(dir.join("main.rs"))
        .arg("-o")
        .arg(&exe)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "the generated Rust does not compile cleanly:\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let mut r = Lcg(77);
    let points: Vec<Point> = (0..1000)
        .map(|_| random_point_in(&mut r, (-0.3, 0.5), 0.4, 0.45))
        .collect();
    let mut input = String::new();
    for p in &points {
        for v in p.0.iter().chain(p.1.iter()).chain(p.2.iter()) {
            input.push_str(&format!("{v:e} "));
        }
        input.push_str(&format!("{:e}\n", p.3));
    }
    std::fs::write(dir.join("points.txt"), input).unwrap();
    let out = Command::new(&exe)
        .stdin(std::fs::File::open(dir.join("points.txt")).unwrap())
        .output()
        .unwrap();
    assert!(out.status.success());
    let ac = load(TABLES).unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .map(|l| l.split_whitespace().map(|t| t.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), points.len());
    for (p, row) in points.iter().zip(&rows) {
        assert_eq!(&row[..2], &[0.0, 0.0]);
        let (f, m, k, u) = reference(&ac, p);
        assert!(rel(&row[4..13], f.as_slice()) <= 1e-13, "F at {p:?}");
        assert!(rel(&row[13..94], &row_major(&m)) <= 1e-13, "M at {p:?}");
        assert!(rel(&row[94..175], &row_major(&k)) <= 1e-13, "K at {p:?}");
        assert!(rel(&row[175..211], &row_major(&u)) <= 1e-13, "U at {p:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
