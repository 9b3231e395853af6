//! Shared proptest strategies: random aircraft, references and derivative
//! tables, used by every property-test module (`use crate::common;`), and small
//! helpers shared by the CLI and export tests.
#![allow(dead_code)]

use flightlin::aero::stability_derivatives::{
    DerivativeAircraft, DerivativeTable, Geometry, Reference, N_ARGUMENTS, N_COEFFICIENTS,
};
use flightlin::model::rigid_body::MassProperties;
use proptest::prelude::*;

/// Number of cases for every property test (the issue asks for >= 256).
pub const CASES: u32 = 256;

/// A physically realizable mass distribution: mass 500..400000 kg, principal
/// moments from a random ellipsoid-like body (so the triangle inequalities
/// hold), rotated in the x-z plane to give a product of inertia `Jxz`.
pub fn mass_properties() -> impl Strategy<Value = MassProperties> {
    (
        500.0f64..400_000.0,
        0.5f64..20.0,
        0.5f64..20.0,
        0.2f64..5.0,
        -0.3f64..0.3,
    )
        .prop_map(|(m, a, b, c, tilt)| {
            // second moments of a body with semi-axes a (x), b (y), c (z)
            let (sx, sy, sz) = (a * a * m / 5.0, b * b * m / 5.0, c * c * m / 5.0);
            // principal moments
            let (i1, i2, i3) = (sy + sz, sx + sz, sx + sy);
            // rotate the x-z principal pair by `tilt`
            let (s, co) = tilt.sin_cos();
            let jx = i1 * co * co + i3 * s * s;
            let jz = i1 * s * s + i3 * co * co;
            let jxz = (i1 - i3) * s * co;
            MassProperties::new(m, jx, i2, jz, jxz).expect("valid by construction")
        })
}

/// Reference geometry: S 5..600 m^2, b 5..70 m, c 0.5..10 m.
pub fn geometry() -> impl Strategy<Value = Geometry> {
    (5.0f64..600.0, 5.0f64..70.0, 0.5f64..10.0).prop_map(|(s, b, c)| Geometry { s, b, c })
}

/// A reference of the form (2.92): speed 20..300 m/s, alpha -0.3..0.3 rad
/// (W0 of either sign), theta0 within +-1.2 rad, pitch rate q0 within +-0.5
/// rad/s, density 0.2..1.3 kg/m^3, g 9..10.
pub fn symmetric_reference() -> impl Strategy<Value = Reference> {
    (
        20.0f64..300.0,
        -0.3f64..0.3,
        -1.2f64..1.2,
        -0.5f64..0.5,
        0.2f64..1.3,
        9.0f64..10.0,
    )
        .prop_map(|(v, a, th, q, rho, g)| Reference::symmetric(v, a, th, q, rho, g))
}

/// A (2.92) reference with q0 = 0 and W0 = 0: where the printed forms hold.
pub fn stability_axes_reference() -> impl Strategy<Value = Reference> {
    symmetric_reference().prop_map(|mut r| {
        r.q = 0.0;
        r.alpha = 0.0;
        r
    })
}

/// A derivative table with every entry random in -5..5, then masked by the
/// chessboard of (2.88) when `chessboard` is true; the `udot` column is
/// zeroed when `udot` is false.
pub fn derivative_table(chessboard: bool, udot: bool) -> impl Strategy<Value = DerivativeTable> {
    proptest::collection::vec(-5.0f64..5.0, N_COEFFICIENTS * N_ARGUMENTS).prop_map(move |v| {
        let mut t = DerivativeTable::default();
        for i in 0..N_COEFFICIENTS {
            for j in 0..N_ARGUMENTS {
                let allowed = !chessboard || DerivativeTable::chessboard_allows(i, j);
                let udot_ok = udot || j != flightlin::aero::stability_derivatives::arg::UDOT;
                if allowed && udot_ok {
                    t.values[(i, j)] = v[i * N_ARGUMENTS + j];
                }
            }
        }
        t
    })
}

/// A random derivative aircraft about the given reference strategy.
pub fn aircraft_with(
    reference: impl Strategy<Value = Reference>,
    table: impl Strategy<Value = DerivativeTable>,
) -> impl Strategy<Value = DerivativeAircraft> {
    (mass_properties(), geometry(), reference, table).prop_map(
        |(mass, geometry, reference, derivatives)| DerivativeAircraft {
            name: "random".into(),
            mass,
            geometry,
            reference,
            derivatives,
        },
    )
}

/// Relative difference `|a - b| / max(1, |a|, |b|)` entry by entry, maximum.
pub fn max_rel_diff<const R: usize, const C: usize>(
    a: &nalgebra::SMatrix<f64, R, C>,
    b: &nalgebra::SMatrix<f64, R, C>,
) -> f64 {
    let scale = a.abs().max().max(b.abs().max()).max(1e-300);
    (a - b).abs().max() / scale
}

/// A reference that need not satisfy (2.92): the parameters of
/// [`symmetric_reference`] (speed, `alpha`, `theta0`, `q0`, density, `g`)
/// plus sideslip `beta0` within +-0.3 rad, bank angle `phi0` within +-1 rad,
/// heading `psi0` within +-3 rad and roll and yaw rates `p0`, `r0` within
/// +-0.5 rad/s.
pub fn general_reference() -> impl Strategy<Value = Reference> {
    (
        symmetric_reference(),
        -0.3f64..0.3,
        -1.0f64..1.0,
        -3.0f64..3.0,
        -0.5f64..0.5,
        -0.5f64..0.5,
    )
        .prop_map(|(mut r, beta, phi, psi, p, rr)| {
            r.beta = beta;
            r.phi = phi;
            r.psi = psi;
            r.p = p;
            r.r = rr;
            r
        })
}

/// A Navion-like aircraft (Nelson 1998, Appendix B numbers, SI) at a
/// reference with W0 != 0 and q0 != 0, with a product of inertia, for tests
/// that need one fixed, conventional aircraft.
pub fn navion_like() -> DerivativeAircraft {
    let mut t = DerivativeTable::default();
    for (n, v) in [
        ("CX_u", -0.1),
        ("CX_alpha", 0.08),
        ("CZ_u", -0.82),
        ("CZ_alpha", -4.49),
        ("CZ_q", -3.8),
        ("CZ_alphadot", -0.7),
        ("CZ_de", -0.355),
        ("Cm_alpha", -0.683),
        ("Cm_alphadot", -4.36),
        ("Cm_q", -9.96),
        ("Cm_de", -0.923),
        ("CY_beta", -0.564),
        ("CY_dr", 0.157),
        ("Cl_beta", -0.074),
        ("Cl_p", -0.41),
        ("Cl_r", 0.107),
        ("Cl_da", -0.134),
        ("Cl_dr", 0.107),
        ("Cn_beta", 0.071),
        ("Cn_p", -0.0575),
        ("Cn_r", -0.125),
        ("Cn_da", -0.0035),
        ("Cn_dr", -0.072),
    ] {
        t.set(n, v).unwrap();
    }
    DerivativeAircraft {
        name: "navion-like".into(),
        mass: MassProperties::new(1247.0, 1421.0, 4067.0, 4786.0, 120.0).unwrap(),
        geometry: Geometry {
            s: 17.09,
            b: 10.18,
            c: 1.737,
        },
        reference: Reference::symmetric(53.64, 0.04, 0.06, 0.05, 1.225, 9.80665),
        derivatives: t,
    }
}

/// Whether `python3` can import numpy and python-control (the export tests
/// run the generated Python script only then).
pub fn python_with_control() -> bool {
    std::process::Command::new("python3")
        .args(["-c", "import numpy, control"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}
