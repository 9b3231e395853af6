//! `trim`, `sweep`, `derivatives` and `linearize` at a trim, on the
//! benchmark's trainer (expected values of benches/README.md, three
//! independent tools).

use std::process::Command;

fn run_env(args: &[&str], env: &[(&str, &str)]) -> (i32, String, String) {
    let mut c = Command::new(env!("CARGO_BIN_EXE_flightlin"));
    c.args(args).current_dir(env!("CARGO_MANIFEST_DIR"));
    for (k, v) in env {
        c.env(k, v);
    }
    let o = c.output().unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn run(args: &[&str]) -> (i32, String, String) {
    run_env(args, &[])
}

fn tmpdir(tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("flightlin-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn trim_json_matches_the_bench_w2_values() {
    let (code, out, err) = run(&[
        "trim",
        "aircraft/trainer.toml",
        "--speed",
        "60",
        "--altitude",
        "1000",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for k in [
        "aircraft",
        "condition",
        "state",
        "controls",
        "residual",
        "iterations",
    ] {
        assert!(v.get(k).is_some(), "{k}");
    }
    for k in [
        "U", "V", "W", "p", "q", "r", "phi", "theta", "psi", "alpha", "beta", "airspeed",
    ] {
        assert!(v["state"].get(k).is_some(), "state.{k}");
    }
    // benches/README.md, W2 (agreeing between three tools to 1e-13)
    let close = |a: f64, b: f64| (a - b).abs() < 1e-13;
    assert!(close(
        v["state"]["alpha"].as_f64().unwrap(),
        1.532827555808268e-02
    ));
    assert!(close(
        v["controls"]["de"].as_f64().unwrap(),
        2.736584991925854e-02
    ));
    assert!(close(
        v["controls"]["dT"].as_f64().unwrap(),
        4.710302326921375e-01
    ));
}

#[test]
fn turn_trim_matches_w3_and_a_30_degree_bank_trims() {
    let (code, out, _) = run(&[
        "trim",
        "aircraft/trainer.toml",
        "--speed",
        "60",
        "--altitude",
        "1000",
        "--turn-rate",
        "0.1",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let close = |a: f64, b: f64| (a - b).abs() < 1e-13;
    assert!(close(
        v["state"]["phi"].as_f64().unwrap(),
        5.490729089727449e-01
    ));
    assert!(close(
        v["state"]["beta"].as_f64().unwrap(),
        -1.59315124832371e-02
    ));
    assert!(close(
        v["controls"]["dr"].as_f64().unwrap(),
        -3.521935901965053e-02
    ));
    let (code, out, _) = run(&[
        "trim",
        "aircraft/trainer.toml",
        "--speed",
        "60",
        "--altitude",
        "1000",
        "--bank",
        "0.5235987755982988",
    ]);
    assert_eq!(code, 0);
    assert!(out.contains("coordinated level turn"));
}

#[test]
fn infeasible_trim_is_a_typed_error_with_how_close_it_got() {
    let (code, out, err) = run(&[
        "trim",
        "aircraft/trainer.toml",
        "--speed",
        "15",
        "--altitude",
        "1000",
    ]);
    assert_eq!(code, 2);
    assert!(out.is_empty());
    assert!(err.contains("dT") && err.contains("limit"), "{err}");
    let (code, _, err) = run(&[
        "trim",
        "aircraft/trainer.toml",
        "--speed",
        "60",
        "--bank",
        "0.3",
        "--turn-rate",
        "0.1",
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("--turn-rate") && err.contains("--bank"),
        "{err}"
    );
    let (code, _, err) = run(&[
        "trim",
        "aircraft/trainer.toml",
        "--speed",
        "60",
        "--altitude",
        "30000",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("altitude"), "{err}");
}

#[test]
fn pull_up_says_it_is_frozen_time() {
    let (code, out, _) = run(&[
        "trim",
        "aircraft/trainer.toml",
        "--speed",
        "60",
        "--altitude",
        "1000",
        "--pull-up",
        "2",
    ]);
    assert_eq!(code, 0);
    assert!(out.contains("frozen-time"), "{out}");
}

#[test]
fn sweep_is_identical_on_one_and_two_threads_and_records_failures() {
    let d = tmpdir("sweep");
    let one = d.join("one.csv");
    let two = d.join("two.csv");
    // 15 m/s is below the trainer's minimum speed: those points fail and
    // the sweep goes on
    let args = |p: &std::path::Path| {
        vec![
            "sweep".to_string(),
            "aircraft/trainer.toml".into(),
            "--speed".into(),
            "15:90:6".into(),
            "--altitude".into(),
            "0:4000:5".into(),
            "--out".into(),
            p.display().to_string(),
        ]
    };
    let a1 = args(&one);
    let a2 = args(&two);
    let (c1, _, e1) = run_env(
        &a1.iter().map(|s| s.as_str()).collect::<Vec<_>>(),
        &[("RAYON_NUM_THREADS", "1")],
    );
    let (c2, _, e2) = run_env(
        &a2.iter().map(|s| s.as_str()).collect::<Vec<_>>(),
        &[("RAYON_NUM_THREADS", "2")],
    );
    assert_eq!((c1, c2), (0, 0), "{e1}{e2}");
    let t1 = std::fs::read(&one).unwrap();
    let t2 = std::fs::read(&two).unwrap();
    assert_eq!(t1, t2, "output differs between 1 and 2 threads");
    let text = String::from_utf8(t1).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 1 + 30);
    let failed: Vec<&&str> = lines.iter().filter(|l| l.contains(",failed,")).collect();
    assert!(failed.iter().all(|l| l.starts_with("15.0,")), "{failed:?}");
    assert_eq!(failed.len(), 5);
    assert!(failed[0].contains("dT"), "{}", failed[0]);
    // no temporary file left behind
    let left: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), 2, "{left:?}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn bad_sweep_ranges_are_refused() {
    for (s, want) in [
        ("90:35:10", "inverted"),
        ("35:90:0", "empty"),
        ("35:x:10", "not a number"),
    ] {
        let (code, out, err) = run(&[
            "sweep",
            "aircraft/trainer.toml",
            "--speed",
            s,
            "--altitude",
            "0:1000:2",
        ]);
        assert_eq!(code, 2, "{s}");
        assert!(out.is_empty());
        assert!(err.contains("--speed") && err.contains(want), "{s}: {err}");
    }
}

#[test]
fn derivatives_file_linearizes_to_the_same_model() {
    let d = tmpdir("deriv");
    let f = d.join("trainer_w2.toml");
    let (code, _, err) = run(&[
        "derivatives",
        "aircraft/trainer.toml",
        "--speed",
        "60",
        "--altitude",
        "1000",
        "--out",
        f.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let (c1, j1, e1) = run(&["linearize", f.to_str().unwrap(), "--format", "json"]);
    let (c2, j2, e2) = run(&[
        "linearize",
        "aircraft/trainer.toml",
        "--speed",
        "60",
        "--altitude",
        "1000",
        "--format",
        "json",
    ]);
    assert_eq!((c1, c2), (0, 0), "{e1}{e2}");
    let v1: serde_json::Value = serde_json::from_str(&j1).unwrap();
    let v2: serde_json::Value = serde_json::from_str(&j2).unwrap();
    let a1 = &v1["full"]["A"];
    let a2 = &v2["full"]["A"];
    for i in 0..9 {
        for j in 0..9 {
            let (x, y) = (a1[i][j].as_f64().unwrap(), a2[i][j].as_f64().unwrap());
            assert!(
                (x - y).abs() <= 1e-9 * (1.0 + y.abs()),
                "A[{i}][{j}] {x} vs {y}"
            );
        }
    }
    assert!(v2.get("longitudinal").is_some(), "level trim decouples");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn modes_of_the_trainer_at_w2() {
    let (code, out, err) = run(&[
        "modes",
        "aircraft/trainer.toml",
        "--speed",
        "60",
        "--altitude",
        "1000",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let names: Vec<&str> = v["longitudinal"]
        .as_array()
        .unwrap()
        .iter()
        .chain(v["lateral"].as_array().unwrap())
        .map(|m| m["name"].as_str().unwrap())
        .collect();
    for n in [
        "short period",
        "phugoid",
        "dutch roll",
        "roll",
        "spiral",
        "heading",
    ] {
        assert!(names.contains(&n), "{n} missing from {names:?}");
    }
    // the modes of the derivative aircraft at the trim are the eigenvalues
    // of the nonlinear model's 9-state A there
    let (_, lin, _) = run(&[
        "linearize",
        "aircraft/trainer.toml",
        "--speed",
        "60",
        "--altitude",
        "1000",
        "--format",
        "json",
    ]);
    let l: serde_json::Value = serde_json::from_str(&lin).unwrap();
    let full: Vec<(f64, f64)> = l["full"]["eigenvalues"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| (e[0].as_f64().unwrap(), e[1].as_f64().unwrap()))
        .collect();
    for m in v["longitudinal"]
        .as_array()
        .unwrap()
        .iter()
        .chain(v["lateral"].as_array().unwrap())
    {
        let (re, im) = (
            m["eigenvalue"][0].as_f64().unwrap(),
            m["eigenvalue"][1].as_f64().unwrap(),
        );
        let d = full
            .iter()
            .map(|(a, b)| (a - re).hypot(b - im))
            .fold(f64::INFINITY, f64::min);
        assert!(d < 1e-9, "{} {re} {im} not in {full:?}", m["name"]);
    }
    let (code, _, err) = run(&["modes", "aircraft/navion.toml", "--speed", "60"]);
    assert_eq!(code, 2);
    assert!(err.contains("--speed"), "{err}");
}

#[test]
fn sweep_to_stdout_streams_the_rows_of_the_file() {
    let d = tmpdir("sweep-stdout");
    let file = d.join("s.csv");
    let base = [
        "sweep",
        "aircraft/trainer.toml",
        "--speed",
        "15:90:4",
        "--altitude",
        "0:4000:3",
    ];
    let mut with_out: Vec<String> = base.iter().map(|s| s.to_string()).collect();
    with_out.extend(["--out".to_string(), file.display().to_string()]);
    let (c1, _, e1) = run(&with_out.iter().map(|s| s.as_str()).collect::<Vec<_>>());
    let (c2, out, e2) = run(&base);
    assert_eq!((c1, c2), (0, 0), "{e1}{e2}");
    assert_eq!(
        out.as_bytes(),
        std::fs::read(&file).unwrap(),
        "stdout and file differ"
    );
    assert_eq!(out.lines().count(), 1 + 12);
    std::fs::remove_dir_all(&d).unwrap();
}

/// A standard output that takes `room` bytes and then fails with `kind`,
/// and records the largest single write it was offered.
struct Failing {
    room: usize,
    kind: std::io::ErrorKind,
    got: Vec<u8>,
    largest: usize,
}

impl std::io::Write for Failing {
    fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
        self.largest = self.largest.max(b.len());
        if self.room == 0 {
            return Err(std::io::Error::new(self.kind, "test writer full"));
        }
        let n = b.len().min(self.room);
        self.room -= n;
        self.got.extend_from_slice(&b[..n]);
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

#[test]
fn sweep_to_stdout_stops_on_a_write_error_and_not_on_a_closed_pipe() {
    let args = [
        "flightlin",
        "sweep",
        "aircraft/trainer.toml",
        "--speed",
        "35:90:40",
        "--altitude",
        "0:4000:40",
    ];
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/aircraft/trainer.toml");
    let args: Vec<&str> = args
        .iter()
        .map(|a| {
            if *a == "aircraft/trainer.toml" {
                path
            } else {
                a
            }
        })
        .collect();
    for (kind, status) in [
        (std::io::ErrorKind::Other, 1u8),
        (std::io::ErrorKind::BrokenPipe, 0u8),
    ] {
        let mut out = Failing {
            room: 5000,
            kind,
            got: Vec::new(),
            largest: 0,
        };
        let mut err = Vec::new();
        let code = flightlin::cli::run(args.iter(), &mut out, &mut err);
        let err = String::from_utf8_lossy(&err);
        assert_eq!(code, status, "{kind:?}: {err}");
        // the rows stop where the output failed (1600 rows are ~1 MB)
        assert_eq!(out.got.len(), 5000, "{kind:?}");
        if status == 1 {
            assert!(err.contains("cannot write the output"), "{err}");
        } else {
            assert!(err.is_empty(), "{err}");
        }
    }
}

#[test]
fn sweep_to_stdout_writes_in_chunks_not_all_at_once() {
    // 1600 rows, about 0.8 MB: streamed, no single write is larger than
    // the 64 KiB buffer (a sweep that held its output wrote it in one go)
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/aircraft/trainer.toml");
    let args = [
        "flightlin",
        "sweep",
        path,
        "--speed",
        "35:90:40",
        "--altitude",
        "0:4000:40",
    ];
    let mut out = Failing {
        room: usize::MAX,
        kind: std::io::ErrorKind::Other,
        got: Vec::new(),
        largest: 0,
    };
    let mut err = Vec::new();
    let code = flightlin::cli::run(args.iter(), &mut out, &mut err);
    assert_eq!(code, 0, "{}", String::from_utf8_lossy(&err));
    let text = String::from_utf8(out.got).unwrap();
    assert_eq!(text.lines().count(), 1 + 1600);
    assert!(text.len() > 500_000, "{} bytes", text.len());
    assert!(out.largest <= 1 << 16, "a write of {} bytes", out.largest);
}

/// `--density` trims at that density: at the ISA density of 1000 m the same
/// trim as `--altitude 1000` (to rounding); a bad density is a usage error
/// naming `--density`, and commands that keep the ISA refuse it.
#[test]
fn trim_at_a_fixed_density_and_its_errors() {
    let alpha = |args: &[&str]| {
        let (code, out, err) = run(args);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        v["state"]["alpha"].as_f64().unwrap()
    };
    let rho = format!("{}", flightlin::model::atmosphere::density(1000.0f64));
    let isa = alpha(&[
        "trim",
        "aircraft/trainer.toml",
        "--speed",
        "60",
        "--altitude",
        "1000",
        "--format",
        "json",
    ]);
    let fixed = alpha(&[
        "trim",
        "aircraft/trainer.toml",
        "--speed",
        "60",
        "--density",
        &rho,
        "--format",
        "json",
    ]);
    assert!((isa - fixed).abs() < 1e-13, "{isa} {fixed}");
    for bad in ["nan", "-1", "0", "5"] {
        let (code, _, err) = run(&[
            "trim",
            "aircraft/trainer.toml",
            "--speed",
            "60",
            "--density",
            bad,
        ]);
        assert_ne!(code, 0, "{bad}");
        assert!(err.contains("--density"), "{bad}: {err}");
    }
    let (code, _, err) = run(&[
        "linearize",
        "aircraft/trainer.toml",
        "--speed",
        "60",
        "--density",
        "1.0",
    ]);
    assert_eq!(code, 0, "{err}");
    for cmd in [
        &[
            "derivatives",
            "aircraft/trainer.toml",
            "--speed",
            "60",
            "--density",
            "1.0",
        ][..],
        &[
            "linearize",
            "aircraft/trainer.toml",
            "--speed",
            "60",
            "--density",
            "1.0",
            "--twelve-state",
        ][..],
    ] {
        let (code, _, err) = run(cmd);
        assert_ne!(code, 0, "{cmd:?}");
        assert!(err.contains("--density"), "{cmd:?}: {err}");
    }
}
