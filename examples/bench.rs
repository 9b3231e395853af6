//! Benchmark of the five workloads of `benches/README.md` on the
//! `trainer` aircraft (`aircraft/trainer.toml`):
//!
//! * W1: linearization `M, K, U, A, B` at the W2 trim (one-pass duals);
//! * W2: straight-and-level trim at 60 m/s, 1000 m from the cold start;
//! * W3: coordinated level turn at 0.1 rad/s from the cold start;
//! * W4: 100 x 100 sweep (35..90 m/s, 0..4000 m) of trim, linearization and
//!   the eigenvalues of the two 4x4 blocks, on all cores (rayon), with warm
//!   starts along each speed row (`W4_s`) and every point cold (`W4_cold_s`);
//! * W5: largest relative difference of `A`, `B` against a second, explicit
//!   derivation (`linearize::state_space_explicit`);
//! * `W1_gen_ns`: W1 on the generated trainer (`flightlin codegen`, checked
//!   in as `analysis::codegen::generated::trainer`): one straight-line call
//!   returning a new result; `W1_gen_into_ns` the same into a result the
//!   caller keeps (`state_space_into`, as the peer's harness preallocates);
//!   `W2_gen_ns`, `W3_gen_ns`, `W4_gen_s` (warm chains): the same trims and
//!   sweep on `generated::trainer_aircraft` (Newton on the generated trim
//!   kernels, the sweep's A and B from the generated state space);
//!   `W2_gen_bare_ns`, `W3_gen_bare_ns`: the same Newton on the kernels
//!   alone (`trim::kernels::solve_level`, `solve_turn`: no checks of the
//!   solution, no report, as the peer's harness), the ISA density included;
//! * `J737_trim_ns`, `J737_linearize_ns`: JSBSim's 737 (`aircraft/737/737.xml`
//!   of the jsbsim package, `flightlin::aero::FlightModel::Jsbsim`) on the
//!   generic dual-number path: the level trim at 230 m/s, 10,000 m and the
//!   9-state linearization at it; `JC172P_trim_ns`, `JC172P_linearize_ns`:
//!   the c172p at 50 m/s, 1000 m, trimmed straight and level in all six axes
//!   (its CG is off the centreline: no symmetric trim balances its roll).
//!   The root is `FLIGHTLIN_JSBSIM_ROOT`, else the installed jsbsim
//!   package's (`python3 -c "import jsbsim; ..."`); with neither one line
//!   says so and the J* workloads are left out (the bench does not fail).
//!   There are no generated-code J* figures: the trainer's generated code
//!   is checked into the crate, and another aircraft's would need a build
//!   step (`flightlin codegen`, then compiling it into this binary);
//! * `residual_ns`: one `f64` evaluation of the residual, the floor;
//! * `symbolic_ms`: the symbolic derivation of both chapter forms (all 100
//!   entries of `M`, `K`, `U`, in the normal form and the groups).
//!
//! `cargo run --profile perf --example bench -- --json` prints one JSON object
//! on stdout; without `--json` a readable table. `--quick` runs a few
//! repetitions on a 10 x 10 grid (for CI: it checks that the benchmark runs,
//! it does not judge times). Times are medians over batches. The figures of
//! the README are measured in the `perf` profile (`Cargo.toml`: one code
//! generation unit, fat link-time optimisation); CI runs the quick mode in
//! the release profile its tests were built in.
//! `--profile W1|W1_gen|W2|W2_gen|W2_bare|W3|W3_gen|W4|W4_gen` runs one workload in a loop for 5 s (for a
//! profiler), `--profile W2 --calls N` exactly N times (for instruction
//! counts).

use flightlin::analysis::linearize::{linearize_rigid_fast, reference_xdot, state_space_explicit};
use flightlin::analysis::sweep::{sweep, Range};
use flightlin::analysis::trim::{trim, FlightCondition, TrimOptions, TrimPoint};
use flightlin::io::aircraft_file::buildup::load;
use flightlin::model::equations::residual;
use std::hint::black_box;
use std::time::Instant;

/// Median time per call (ns) over `batches` batches of `n` calls.
fn median_ns<F: FnMut()>(mut f: F, n: usize, batches: usize) -> f64 {
    let mut t: Vec<f64> = (0..batches)
        .map(|_| {
            let s = Instant::now();
            for _ in 0..n {
                f();
            }
            s.elapsed().as_nanos() as f64 / n as f64
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

fn rel_err<const R: usize, const C: usize>(
    a: &nalgebra::SMatrix<f64, R, C>,
    b: &nalgebra::SMatrix<f64, R, C>,
) -> f64 {
    // entrywise relative error on the entries that are not structurally
    // zero (|b| above 1e-13 of the matrix's largest entry); absolute,
    // scaled by the largest entry, elsewhere
    let big = b.abs().max().max(1e-300);
    let mut e: f64 = 0.0;
    for i in 0..R {
        for j in 0..C {
            let d = (a[(i, j)] - b[(i, j)]).abs();
            let s = if b[(i, j)].abs() > 1e-13 * big {
                b[(i, j)].abs()
            } else {
                big
            };
            e = e.max(d / s);
        }
    }
    e
}

/// The JSBSim root holding `aircraft/`: `FLIGHTLIN_JSBSIM_ROOT`, else the
/// installed jsbsim package's; `Err` says why there is none.
fn jsbsim_root() -> Result<std::path::PathBuf, String> {
    if let Some(r) = std::env::var_os("FLIGHTLIN_JSBSIM_ROOT") {
        let r = std::path::PathBuf::from(r);
        return if r.join("aircraft").is_dir() {
            Ok(r)
        } else {
            Err(format!(
                "FLIGHTLIN_JSBSIM_ROOT={} has no aircraft/ directory",
                r.display()
            ))
        };
    }
    let out = std::process::Command::new("python3")
        .args(["-c", "import jsbsim; print(jsbsim.get_default_root_dir())"])
        .stderr(std::process::Stdio::null())
        .output()
        .map_err(|e| format!("FLIGHTLIN_JSBSIM_ROOT is not set and python3 cannot run ({e})"))?;
    if !out.status.success() {
        return Err("FLIGHTLIN_JSBSIM_ROOT is not set and python3 has no jsbsim package".into());
    }
    let r = std::path::PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    if r.join("aircraft").is_dir() {
        Ok(r)
    } else {
        Err(format!(
            "the jsbsim package's root {} has no aircraft/",
            r.display()
        ))
    }
}

/// A JSBSim workload's figures: the trim and the linearization at it (ns),
/// the trim's iterations, `alpha` and controls.
struct JsbsimFigures {
    trim_ns: f64,
    linearize_ns: f64,
    iterations: usize,
    alpha: f64,
    controls: [f64; 4],
}

/// Time the trim of the JSBSim aircraft `name` (from `root`) at `cond`
/// from `alpha` and the controls `(model's start thrust, de, da, dr)`, and
/// the 9-state linearization at it (dual numbers, `linearize_rigid_fast`
/// in the trim's air: density, altitude and speed of sound).
fn jsbsim_workload(
    root: &std::path::Path,
    name: &str,
    cond: &FlightCondition,
    alpha: f64,
    surfaces: [f64; 3],
    (n, batches): (usize, usize),
) -> Result<JsbsimFigures, String> {
    use flightlin::aero::buildup::{ModelChecks, NonlinearAircraft};
    use flightlin::aero::flight_model::FlightModel;
    let file = root.join("aircraft").join(name).join(format!("{name}.xml"));
    let ac: NonlinearAircraft<FlightModel> = flightlin::io::jsbsim::load(&file)
        .map_err(|e| e.to_string())?
        .into();
    let mut start = TrimPoint {
        alpha,
        ..TrimPoint::default()
    };
    start.controls = ac.aero.start_controls().unwrap_or(start.controls);
    start.controls[1..].copy_from_slice(&surfaces);
    let opts = TrimOptions {
        start: Some(start),
        ..TrimOptions::default()
    };
    let t = trim(&ac, cond, &opts).map_err(|e| e.to_string())?;
    let trim_ns = median_ns(
        || {
            let r = trim(black_box(&ac), black_box(cond), black_box(&opts));
            black_box(&r);
        },
        n,
        batches,
    );
    let rigid = ac.in_air(t.air);
    linearize_rigid_fast(&rigid, &t.state, &t.controls).map_err(|e| e.to_string())?;
    let linearize_ns = median_ns(
        || {
            let r = linearize_rigid_fast(&rigid, black_box(&t.state), black_box(&t.controls));
            black_box(&r);
        },
        n,
        batches,
    );
    Ok(JsbsimFigures {
        trim_ns,
        linearize_ns,
        iterations: t.iterations,
        alpha: t.alpha,
        controls: t.controls.into(),
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let json = args.iter().any(|a| a == "--json");
    let quick = args.iter().any(|a| a == "--quick");
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/aircraft/trainer.toml");
    let ac = load(path)?;
    let (n, batches) = if quick { (50, 3) } else { (20_000, 15) };
    // `--profile W1|W2|W3|W4`: run one workload in a loop (for a profiler)
    let profile = args
        .iter()
        .position(|a| a == "--profile")
        .and_then(|i| args.get(i + 1).cloned());

    // W2 trim and the W1 point
    let w2c = FlightCondition::level(60.0, 1000.0);
    // the bench start of W2 and W3, `(alpha, beta, phi, theta) = 0, dT =
    // 0.5, de = da = dr = 0` exactly (the turn is solved in reduced form,
    // with phi and theta from its kinematic constraints, so only the start's
    // alpha, beta and controls enter it)
    let opts = TrimOptions {
        start: Some(TrimPoint::default()),
        ..TrimOptions::default()
    };
    let t2 = trim(&ac, &w2c, &opts)?;
    let rigid = ac.at_density(t2.rho);
    let (x0, u0) = (t2.state, t2.controls);
    let xd0 = reference_xdot(&x0)?;

    if let Some(w) = profile {
        let w3c = FlightCondition::turn_rate(60.0, 1000.0, 0.1);
        let gac = flightlin::analysis::codegen::generated::trainer_aircraft(&ac);
        // `--calls N`: exactly N calls (for instruction counts under
        // `valgrind --tool=callgrind`), else calls for 5 s
        let calls: Option<usize> = args
            .iter()
            .position(|a| a == "--calls")
            .and_then(|i| args.get(i + 1))
            .map(|n| n.parse())
            .transpose()?;
        let (rounds, per_round) = match calls {
            Some(n) => (1, n),
            None => (usize::MAX, 1000),
        };
        let s = Instant::now();
        for _ in 0..rounds {
            if calls.is_none() && s.elapsed().as_secs_f64() >= 5.0 {
                break;
            }
            for _ in 0..per_round {
                match w.as_str() {
                    "W1" => {
                        let r = linearize_rigid_fast(&rigid, black_box(&x0), black_box(&u0));
                        black_box(&r);
                    }
                    "W1_gen" => {
                        let g = flightlin::analysis::codegen::generated::trainer_model(t2.rho);
                        let r = black_box(&g).linearize(black_box(&x0), black_box(&u0));
                        black_box(&r);
                    }
                    "W2" => {
                        let r = trim(black_box(&ac), black_box(&w2c), black_box(&opts));
                        black_box(&r);
                    }
                    "W3" => {
                        let r = trim(black_box(&ac), black_box(&w3c), black_box(&opts));
                        black_box(&r);
                    }
                    "W2_gen" => {
                        let r = trim(black_box(&gac), black_box(&w2c), black_box(&opts));
                        black_box(&r);
                    }
                    "W2_bare" => {
                        let k = gac.aero.kernels.expect("kernels");
                        let rho = flightlin::model::atmosphere::density(black_box(1000.0f64));
                        let r = flightlin::analysis::trim::kernels::solve_level(
                            black_box(&k),
                            [black_box(60.0), 0.0, rho],
                            [0.0, 0.0, 0.5],
                            black_box(&opts),
                        );
                        black_box(&r);
                    }
                    "W3_gen" => {
                        let r = trim(black_box(&gac), black_box(&w3c), black_box(&opts));
                        black_box(&r);
                    }
                    _ => {
                        let r = Range {
                            start: 35.0,
                            stop: 90.0,
                            count: 10,
                        };
                        let h = Range {
                            start: 0.0,
                            stop: 4000.0,
                            count: 10,
                        };
                        let rows = |rows: &[flightlin::analysis::sweep::SweepPoint]| {
                            black_box(rows);
                            Ok(())
                        };
                        if w == "W4_gen" {
                            black_box(sweep(&gac, &r, &h, true, 1, rows)?);
                        } else {
                            black_box(sweep(&ac, &r, &h, true, 1, rows)?);
                        }
                    }
                }
            }
        }
        return Ok(());
    }

    let residual_ns = median_ns(
        || {
            black_box(residual(
                &rigid,
                black_box(&xd0),
                black_box(&x0),
                black_box(&u0),
            ));
        },
        n * 5,
        batches,
    );
    let w1_ns = median_ns(
        || {
            // the result is kept by reference: moving the 2.5 kB result
            // through `.ok()` and `black_box` by value would time two copies
            // that a caller does not make
            let r = linearize_rigid_fast(&rigid, black_box(&x0), black_box(&u0));
            black_box(&r);
        },
        n,
        batches,
    );
    // W1 on the generated trainer (`analysis::codegen::generated::trainer`):
    // M, K, U, A, B in one straight-line call
    let gen = flightlin::analysis::codegen::generated::trainer_model(t2.rho);
    let w1_gen_ns = median_ns(
        || {
            let r = black_box(&gen).linearize(black_box(&x0), black_box(&u0));
            black_box(&r);
        },
        n,
        batches,
    );
    // the same into a result the caller keeps (`state_space_into`: the
    // generated call fills its matrices; no new 2.5 kB result to zero), as
    // an optimisation loop would call it and as the peer's harness calls
    // CasADi's function with preallocated outputs
    let mut kept = flightlin::analysis::codegen::generated::zero_linearization();
    let w1_gen_into_ns = median_ns(
        || {
            let bad = flightlin::analysis::codegen::generated::state_space_into(
                gen.functions.state_space,
                black_box(gen.rho),
                black_box(&x0),
                black_box(&u0),
                &mut kept,
            );
            black_box((&bad, &kept));
        },
        n,
        batches,
    );
    // every input of a timed trim goes through `black_box`: the options
    // are built from constants here, and with them visible to the
    // optimizer the W3 figure moved by 20 % with the shape of the timing
    // closure alone (2.33 against 2.8 us, the same library code); opaque, it is what a caller with options from elsewhere
    // sees
    let w2_ns = median_ns(
        || {
            let r = trim(black_box(&ac), black_box(&w2c), black_box(&opts));
            black_box(&r);
        },
        n / 4,
        batches,
    );
    let w3c = FlightCondition::turn_rate(60.0, 1000.0, 0.1);
    let t3 = trim(&ac, &w3c, &opts)?;
    let w3_ns = median_ns(
        || {
            let r = trim(black_box(&ac), black_box(&w3c), black_box(&opts));
            black_box(&r);
        },
        n / 8,
        batches,
    );

    // W2, W3 on the generated trainer: the same trims with the build-up's
    // actions from generated code (`generated::GeneratedAero`)
    let gac = flightlin::analysis::codegen::generated::trainer_aircraft(&ac);
    let w2_gen_ns = median_ns(
        || {
            let r = trim(black_box(&gac), black_box(&w2c), black_box(&opts));
            black_box(&r);
        },
        n / 4,
        batches,
    );
    let w3_gen_ns = median_ns(
        || {
            let r = trim(black_box(&gac), black_box(&w3c), black_box(&opts));
            black_box(&r);
        },
        n / 8,
        batches,
    );

    // W2, W3 solved on the generated kernels alone (`trim::kernels::
    // solve_level`, `solve_turn`): the same Newton without the trim's
    // checks and report, as the peer's harness runs CasADi's functions (the
    // ISA density at the altitude inside the timed call, as the peer's
    // `trim2` computes it)
    let kernels = gac.aero.kernels.expect("the generated trainer has kernels");
    let w2_gen_bare_ns = median_ns(
        || {
            let rho = flightlin::model::atmosphere::density(black_box(1000.0f64));
            let r = flightlin::analysis::trim::kernels::solve_level(
                black_box(&kernels),
                [black_box(60.0), 0.0, rho],
                [0.0, 0.0, 0.5],
                black_box(&opts),
            );
            black_box(&r);
        },
        n / 4,
        batches,
    );
    let w3_gen_bare_ns = median_ns(
        || {
            let rho = flightlin::model::atmosphere::density(black_box(1000.0f64));
            let r = flightlin::analysis::trim::kernels::solve_turn(
                black_box(&kernels),
                [black_box(60.0), 0.0, rho, 0.1],
                [0.0, 0.0, 0.5, 0.0, 0.0, 0.0],
                black_box(&opts),
            );
            black_box(&r);
        },
        n / 8,
        batches,
    );

    // the JSBSim aircraft (benches/README.md): the 737's level trim from
    // alpha 0.05, de -0.2 (the trim's first retry start: at a command of
    // exactly 0 a zero-centred aerosurface_scale has derivative 0) and
    // the model's start thrust; the c172p's six-axis straight trim (a
    // coordinated turn at psi' = 0: alpha, beta, dT, de, da, dr) from the
    // same with da = dr = 0.01
    let jn = if quick { (5, 3) } else { (2000, 15) };
    let mut jsbsim_lines: Vec<String> = Vec::new();
    let mut jsbsim_json = serde_json::Map::new();
    match jsbsim_root() {
        Err(why) => jsbsim_lines.push(format!("J* workloads not run: {why}")),
        Ok(root) => {
            let cases = [
                (
                    "J737",
                    "737",
                    FlightCondition::level(230.0, 10000.0),
                    [-0.2, 0.0, 0.0],
                ),
                (
                    "JC172P",
                    "c172p",
                    FlightCondition::turn_rate(50.0, 1000.0, 0.0),
                    [-0.2, 0.01, 0.01],
                ),
            ];
            for (key, name, cond, surfaces) in cases {
                match jsbsim_workload(&root, name, &cond, 0.05, surfaces, jn) {
                    Err(why) => jsbsim_lines.push(format!("{key} not run: {name}: {why}")),
                    Ok(f) => {
                        jsbsim_lines.push(format!(
                            "{key:<7} trim       {:>10.1} ns   ({} iterations; alpha {:.6e}, controls {:?})",
                            f.trim_ns, f.iterations, f.alpha, f.controls
                        ));
                        jsbsim_lines
                            .push(format!("{key:<7} linearize  {:>10.1} ns", f.linearize_ns));
                        jsbsim_json.insert(format!("{key}_trim_ns"), f.trim_ns.into());
                        jsbsim_json.insert(format!("{key}_linearize_ns"), f.linearize_ns.into());
                        jsbsim_json.insert(format!("{key}_iterations"), f.iterations.into());
                    }
                }
            }
        }
    }

    // W5: A, B against the explicit derivation
    let lin = linearize_rigid_fast(&rigid, &x0, &u0)?;
    let (ar, br) = state_space_explicit(&rigid, &x0, &u0)?;
    let w5 = rel_err(&lin.a, &ar).max(rel_err(&lin.b, &br));

    // W4
    let grid = if quick { 10 } else { 100 };
    let speeds = Range {
        start: 35.0,
        stop: 90.0,
        count: grid,
    };
    let alts = Range {
        start: 0.0,
        stop: 4000.0,
        count: grid,
    };
    let reps = if quick { 1 } else { 5 };
    let threads = rayon::current_num_threads();
    let run = |warm: bool| -> Result<(f64, usize), flightlin::Error> {
        let mut best = f64::INFINITY;
        let mut trimmed = 0;
        for _ in 0..reps {
            let s = Instant::now();
            trimmed = sweep(&ac, &speeds, &alts, warm, 4 * threads, |rows| {
                black_box(rows);
                Ok(())
            })?;
            best = best.min(s.elapsed().as_secs_f64());
        }
        Ok((best, trimmed))
    };
    let (w4_s, w4_trimmed) = run(true)?;
    let (w4_cold_s, w4_cold_trimmed) = run(false)?;
    let w4_gen_s = {
        let mut best = f64::INFINITY;
        for _ in 0..reps {
            let s = Instant::now();
            sweep(&gac, &speeds, &alts, true, 4 * threads, |rows| {
                black_box(rows);
                Ok(())
            })?;
            best = best.min(s.elapsed().as_secs_f64());
        }
        best
    };
    let points = (grid * grid) as f64;
    // the symbolic derivation of both chapter forms (all 100 entries of M,
    // K, U, in the normal form and the groups): median of single runs
    let symbolic_ms = {
        use flightlin::analysis::symbolic::print::Formulas;
        use flightlin::analysis::symbolic::{derive, Form};
        let reps = if quick { 3 } else { 41 };
        let mut times: Vec<f64> = (0..reps)
            .map(|_| {
                let t0 = std::time::Instant::now();
                let fs = [Form::Longitudinal, Form::Lateral].map(|f| Formulas::of(&derive(f)));
                black_box(&fs);
                t0.elapsed().as_secs_f64() * 1e3
            })
            .collect();
        times.sort_by(f64::total_cmp);
        times[times.len() / 2]
    };

    if json {
        // a J* workload that did not run says why on stderr (stdout holds
        // the one JSON object)
        for l in jsbsim_lines.iter().filter(|l| l.contains("not run")) {
            eprintln!("{l}");
        }
        let mut out = serde_json::json!({
                "W1_ns": w1_ns,
                "W1_gen_ns": w1_gen_ns,
                "W1_gen_into_ns": w1_gen_into_ns,
                "W2_ns": w2_ns,
                "W2_gen_ns": w2_gen_ns,
                "W2_gen_bare_ns": w2_gen_bare_ns,
                "W3_ns": w3_ns,
                "W3_gen_ns": w3_gen_ns,
                "W3_gen_bare_ns": w3_gen_bare_ns,
                "W4_s": w4_s,
                "W4_gen_s": w4_gen_s,
                "W4_cold_s": w4_cold_s,
                "W4_points_per_s": points / w4_s,
                "W4_trimmed": w4_trimmed,
                "W4_threads": threads,
                "W5_max_rel_err": w5,
                "residual_ns": residual_ns,
                "symbolic_ms": symbolic_ms,
        });
        if let Some(o) = out.as_object_mut() {
            o.extend(jsbsim_json);
        }
        println!("{out}");
    } else {
        println!(
            "flightlin benchmark (trainer){}",
            if quick { ", quick mode" } else { "" }
        );
        println!("residual (f64)          {residual_ns:>10.1} ns");
        println!(
            "W1 linearize            {w1_ns:>10.1} ns   ({:.1} x residual)",
            w1_ns / residual_ns
        );
        println!(
            "W1 generated trainer    {w1_gen_ns:>10.1} ns   ({:.2} x generic W1)",
            w1_gen_ns / w1_ns
        );
        println!(
            "W1 generated, kept out {w1_gen_into_ns:>10.1} ns   (state_space_into a kept result)"
        );
        println!("W2 level trim           {w2_ns:>10.1} ns   ({} iterations; alpha {:.15e}, de {:.15e}, dT {:.15e})",
            t2.iterations, t2.alpha, t2.controls[1], t2.controls[0]);
        println!(
            "W3 turn trim            {w3_ns:>10.1} ns   ({} iterations)",
            t3.iterations
        );
        println!("W2 generated trainer    {w2_gen_ns:>10.1} ns");
        println!("W2 generated, bare      {w2_gen_bare_ns:>10.1} ns   (kernels::solve_level)");
        println!("W3 generated trainer    {w3_gen_ns:>10.1} ns");
        println!("W3 generated, bare      {w3_gen_bare_ns:>10.1} ns   (kernels::solve_turn)");
        println!("W4 generated trainer    {w4_gen_s:>10.4} s");
        println!("W4 sweep {grid}x{grid} warm     {w4_s:>10.4} s    ({:.0} points/s, {w4_trimmed} trimmed, {threads} threads)", points / w4_s);
        println!("W4 sweep {grid}x{grid} cold     {w4_cold_s:>10.4} s    ({:.0} points/s, {w4_cold_trimmed} trimmed)", points / w4_cold_s);
        println!("W5 max rel err A, B     {w5:>10.2e}");
        println!("symbolic chapter forms  {symbolic_ms:>10.2} ms   (both, 100 entries, derived and in the groups)");
        for l in &jsbsim_lines {
            println!("{l}");
        }
    }
    Ok(())
}
