use flightlin::buildup::load;
use flightlin::equations::residual;
use flightlin::jet::Jet64;
use flightlin::linearize::reference_xdot;
use flightlin::trim::{trim, FlightCondition, TrimOptions};
use nalgebra::SVector;
use num_dual::DualSVec64;
use std::hint::black_box;
use std::time::Instant;

fn med<F: FnMut()>(mut f: F) -> f64 {
    let mut t: Vec<f64> = (0..11)
        .map(|_| {
            let s = Instant::now();
            for _ in 0..20000 {
                f();
            }
            s.elapsed().as_nanos() as f64 / 20000.0
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[5]
}

macro_rules! probe {
    ($n:expr, $rigid:expr, $x0:expr, $u0:expr, $xd0:expr) => {{
        const N: usize = $n;
        let tj = med(|| {
            let x =
                SVector::<Jet64<N>, 9>::from_fn(|i, _| Jet64::<N>::variable($x0[i], (i + 3) % N));
            let xd = SVector::<Jet64<N>, 9>::from_fn(|i, _| {
                if i < 3 {
                    Jet64::<N>::variable($xd0[i], i)
                } else {
                    Jet64::<N>::from_re($xd0[i])
                }
            });
            let u =
                SVector::<Jet64<N>, 4>::from_fn(|i, _| Jet64::<N>::variable($u0[i], (12 + i) % N));
            black_box(residual(
                $rigid,
                black_box(&xd),
                black_box(&x),
                black_box(&u),
            ));
        });
        let td = med(|| {
            let x = SVector::<DualSVec64<N>, 9>::from_fn(|i, _| {
                DualSVec64::<N>::from_re($x0[i]).derivative((i + 3) % N)
            });
            let xd = SVector::<DualSVec64<N>, 9>::from_fn(|i, _| {
                if i < 3 {
                    DualSVec64::<N>::from_re($xd0[i]).derivative(i)
                } else {
                    DualSVec64::<N>::from_re($xd0[i])
                }
            });
            let u = SVector::<DualSVec64<N>, 4>::from_fn(|i, _| {
                DualSVec64::<N>::from_re($u0[i]).derivative((12 + i) % N)
            });
            black_box(residual(
                $rigid,
                black_box(&xd),
                black_box(&x),
                black_box(&u),
            ));
        });
        println!("N={:2} jet {:7.1} ns  dualvec {:7.1} ns", N, tj, td);
    }};
}

fn main() {
    let ac = load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/aircraft/trainer.toml"
    ))
    .unwrap();
    let t2 = trim(
        &ac,
        &FlightCondition::level(60.0, 1000.0),
        &TrimOptions::default(),
    )
    .unwrap();
    let rigid = ac.at_density(t2.rho);
    let (x0, u0) = (t2.state, t2.controls);
    let xd0 = reference_xdot(&x0).unwrap();
    let tf = med(|| {
        black_box(residual(
            &rigid,
            black_box(&xd0),
            black_box(&x0),
            black_box(&u0),
        ));
    });
    println!("f64 {tf:.1} ns");
    probe!(3, &rigid, x0, u0, xd0);
    probe!(4, &rigid, x0, u0, xd0);
    probe!(7, &rigid, x0, u0, xd0);
    probe!(8, &rigid, x0, u0, xd0);
    probe!(16, &rigid, x0, u0, xd0);
}
