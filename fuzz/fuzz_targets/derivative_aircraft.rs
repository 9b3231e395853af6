//! Fuzz the derivative-aircraft loader (`flightlin::io::aircraft_file::parse`)
//! on TOML and JSON text. The first byte picks the format; the rest is the
//! file. An accepted aircraft must be finite and physical, and must
//! linearize without a panic.
#![no_main]

use flightlin::io::aircraft_file::{parse, FileFormat};
use flightlin::aero::stability_derivatives::DerivativeAircraft;
use libfuzzer_sys::fuzz_target;

fn check_physical(ac: &DerivativeAircraft) {
    let m = &ac.mass;
    let g = &ac.geometry;
    let r = &ac.reference;
    for v in [
        m.m, m.jx, m.jy, m.jz, m.jxz, g.s, g.b, g.c, r.speed, r.alpha, r.beta, r.phi, r.theta,
        r.psi, r.p, r.q, r.r, r.rho, r.g,
    ] {
        assert!(v.is_finite(), "accepted a non-finite value: {ac:?}");
    }
    assert!(ac.derivatives.values.iter().all(|v| v.is_finite()));
    assert!(m.m > 0.0 && m.jx > 0.0 && m.jy > 0.0 && m.jz > 0.0);
    assert!(m.jx * m.jz > m.jxz * m.jxz, "inertia not positive definite");
    assert!(g.s > 0.0 && g.b > 0.0 && g.c > 0.0);
    assert!(r.speed > 0.0 && r.rho > 0.0 && r.g >= 0.0);
    assert!(r.theta.cos().abs() >= 1e-8);
    ac.validate().expect("an accepted aircraft validates");
}

fuzz_target!(|data: &[u8]| {
    let Some((&sel, rest)) = data.split_first() else {
        return;
    };
    let Ok(text) = std::str::from_utf8(rest) else {
        return;
    };
    let format = if sel & 1 == 0 {
        FileFormat::Toml
    } else {
        FileFormat::Json
    };
    match parse(text, format, "fuzz") {
        Ok(ac) => {
            check_physical(&ac);
            // the linearization must give a typed error or finite matrices
            if let Ok(lin) = flightlin::analysis::linearize::linearize_aircraft(
                &ac.rigid_aircraft(),
                &ac.reference.x0(),
                &nalgebra::SVector::zeros(),
            ) {
                // the eigenvalues of A must come back (a non-finite A once
                // made the solver loop for ever: Cm_q = -1e308)
                let _ = flightlin::analysis::eigen::eigenvalues(&lin.a);
            }
        }
        Err(flightlin::Error::File { path, reason }) => {
            assert_eq!(path, "fuzz");
            assert!(!reason.is_empty());
        }
        Err(e) => panic!("untyped loader error (not Error::File): {e:?}"),
    }
});
