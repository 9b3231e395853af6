//! Criterion benchmark of workloads W1 to W4 of `benches/README.md` on
//! the `trainer` aircraft (`cargo bench`). `examples/bench.rs` gives the
//! same figures as one JSON object.

use criterion::{criterion_group, criterion_main, Criterion};
use flightlin::analysis::linearize::linearize_rigid_fast;
use flightlin::analysis::sweep::{sweep, Range};
use flightlin::analysis::trim::{trim, FlightCondition, TrimOptions, TrimPoint};
use flightlin::io::aircraft_file::buildup::load;
use std::hint::black_box;

fn workloads(c: &mut Criterion) {
    let ac = load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/aircraft/trainer.toml"
    ))
    .expect("the trainer aircraft file loads");
    // the bench start exactly (see examples/bench.rs)
    let opts = TrimOptions {
        start: Some(TrimPoint::default()),
        ..TrimOptions::default()
    };
    let w2 = FlightCondition::level(60.0, 1000.0);
    let w3 = FlightCondition::turn_rate(60.0, 1000.0, 0.1);
    let t2 = trim(&ac, &w2, &opts).expect("W2 trims");
    let rigid = ac.at_density(t2.rho);
    let (x0, u0) = (t2.state, t2.controls);

    c.bench_function("W1 linearize", |b| {
        // results kept by reference, as in `examples/bench.rs` (not copied
        // through `.ok()`)
        b.iter(|| {
            let r = linearize_rigid_fast(&rigid, black_box(&x0), black_box(&u0));
            black_box(&r);
        })
    });
    c.bench_function("W2 level trim", |b| {
        b.iter(|| {
            let r = trim(black_box(&ac), black_box(&w2), black_box(&opts));
            black_box(&r);
        })
    });
    c.bench_function("W3 turn trim", |b| {
        b.iter(|| {
            let r = trim(black_box(&ac), black_box(&w3), black_box(&opts));
            black_box(&r);
        })
    });
    let speeds = Range {
        start: 35.0,
        stop: 90.0,
        count: 100,
    };
    let alts = Range {
        start: 0.0,
        stop: 4000.0,
        count: 100,
    };
    let threads = rayon::current_num_threads();
    let mut g = c.benchmark_group("W4");
    g.sample_size(10);
    g.bench_function("sweep 100x100 warm", |b| {
        b.iter(|| {
            sweep(&ac, &speeds, &alts, true, 4 * threads, |rows| {
                black_box(rows);
                Ok(())
            })
            .ok()
        })
    });
    g.finish();
}

criterion_group!(benches, workloads);
criterion_main!(benches);
