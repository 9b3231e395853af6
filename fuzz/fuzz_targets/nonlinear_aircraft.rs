//! Fuzz the nonlinear (coefficient build-up) aircraft loader
//! (`flightlin::io::aircraft_file::buildup::parse`). An accepted aircraft must be finite and
//! physical; a trim of it must return `Ok` with finite numbers or a typed
//! error, never panic.
#![no_main]

use flightlin::aero::buildup::{BuildUp, NonlinearAircraft};
use flightlin::io::aircraft_file::buildup::parse;
use flightlin::analysis::trim::{trim, FlightCondition, TrimOptions};
use libfuzzer_sys::fuzz_target;

fn check_physical(ac: &NonlinearAircraft<BuildUp>) {
    let m = &ac.mass;
    for v in [m.m, m.jx, m.jy, m.jz, m.jxz, ac.g] {
        assert!(v.is_finite(), "accepted a non-finite value: {ac:?}");
    }
    assert!(m.m > 0.0 && m.jx > 0.0 && m.jy > 0.0 && m.jz > 0.0);
    assert!(m.jx * m.jz > m.jxz * m.jxz);
    let g = &ac.geometry;
    assert!(g.s > 0.0 && g.b > 0.0 && g.c > 0.0);
    assert!(g.s.is_finite() && g.b.is_finite() && g.c.is_finite());
    let t = &ac.aero.thrust;
    assert!(t.tmax.is_finite() && t.tmax >= 0.0);
    assert!(t.direction.iter().all(|x| x.is_finite()));
    assert!(t.position.iter().all(|x| x.is_finite()));
    for i in 0..4 {
        let (lo, hi) = (ac.limits.lower[i], ac.limits.upper[i]);
        assert!(!lo.is_nan() && !hi.is_nan() && lo <= hi, "limits {lo} {hi}");
    }
    ac.validate().expect("an accepted aircraft validates");
    ac.aero.validate().expect("an accepted model validates");
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match parse(text, "fuzz.toml", "fuzz") {
        Ok(ac) => {
            check_physical(&ac);
            let opts = TrimOptions {
                max_iterations: 20,
                ..TrimOptions::default()
            };
            if let Ok(t) = trim(&ac, &FlightCondition::level(50.0, 1000.0), &opts) {
                assert!(t.state.iter().all(|x| x.is_finite()), "{t:?}");
                assert!(t.controls.iter().all(|x| x.is_finite()), "{t:?}");
                if let Ok(lin) = t.linearize(&ac) {
                    assert!(lin.a.iter().all(|x| x.is_finite()), "NaN in A: {lin:?}");
                    assert!(lin.b.iter().all(|x| x.is_finite()), "NaN in B: {lin:?}");
                    let _ = flightlin::analysis::eigen::eigenvalues(&lin.a);
                }
            }
        }
        Err(flightlin::Error::File { path, reason }) => {
            assert_eq!(path, "fuzz.toml");
            assert!(!reason.is_empty());
        }
        Err(e) => panic!("untyped loader error (not Error::File): {e:?}"),
    }
});
