//! Criterion benchmark of the symbolic derivation (`cargo bench --bench
//! symbolic`): both chapter forms (all 100 entries of the longitudinal and
//! lateral-directional `M`, `K`, `U`) traced from the generic residual,
//! differentiated, taken to the reference (2.92), put in the normal form
//! and rewritten into the groups; and the same with every entry printed.

use criterion::{criterion_group, criterion_main, Criterion};
use flightlin::analysis::symbolic::print::{Formulas, Style};
use flightlin::analysis::symbolic::{derive, Form};
use std::hint::black_box;

fn both_forms() -> [Formulas; 2] {
    [Form::Longitudinal, Form::Lateral].map(|f| Formulas::of(&derive(f)))
}

fn symbolic(c: &mut Criterion) {
    c.bench_function(
        "symbolic: both chapter forms, derived and in the groups",
        |b| b.iter(|| black_box(both_forms())),
    );
    c.bench_function("symbolic: both chapter forms, derived and printed", |b| {
        b.iter(|| {
            let fs = both_forms();
            let mut n = 0;
            for f in &fs {
                for m in &f.mats {
                    for r in m {
                        for e in r {
                            n += f.text(e, Style::Plain).len();
                        }
                    }
                }
            }
            black_box(n)
        })
    });
}

criterion_group!(benches, symbolic);
criterion_main!(benches);
