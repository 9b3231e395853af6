//! The one-pass, block-inverted linearization used by sweeps and benchmarks
//! equals the plain three-pass dual-number linearization.

use crate::common;

use common::{aircraft_with, derivative_table, general_reference, max_rel_diff, CASES};
use flightlin::analysis::linearize::{linearize_aircraft, linearize_rigid_fast};
use nalgebra::SVector;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(CASES))]
    #[test]
    fn fast_linearization_equals_the_plain_one(
        ac in aircraft_with(general_reference(), derivative_table(false, true)),
        du in proptest::collection::vec(-0.1f64..0.1, 4),
        dx in proptest::collection::vec(-0.05f64..0.05, 9),
    ) {
        let sys = ac.rigid_aircraft();
        // away from the reference too, so every term of the residual is active
        let x0 = ac.reference.x0() + SVector::<f64, 9>::from_fn(|i, _| dx[i] * ac.reference.speed.max(1.0).min(if i < 3 { 1e3 } else { 1.0 }));
        let u0 = SVector::<f64, 4>::from_fn(|i, _| du[i]);
        let slow = linearize_aircraft(&sys, &x0, &u0);
        let fast = linearize_rigid_fast(&sys, &x0, &u0);
        match (slow, fast) {
            (Ok(s), Ok(f)) => {
                prop_assert!(max_rel_diff(&s.m, &f.m) < 1e-14);
                prop_assert!(max_rel_diff(&s.k, &f.k) < 1e-14);
                prop_assert!(max_rel_diff(&s.u, &f.u) < 1e-14);
                prop_assert!(max_rel_diff(&s.a, &f.a) < 1e-10, "A {} vs {}", s.a, f.a);
                prop_assert!(max_rel_diff(&s.b, &f.b) < 1e-10);
            }
            (Err(flightlin::Error::EulerSingularity { .. }), Err(flightlin::Error::EulerSingularity { .. })) => {}
            (s, f) => prop_assert!(false, "one failed: {s:?} / {f:?}"),
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(CASES))]
    /// A and B by the explicit state derivative (a second derivation, with
    /// e' = S^-1 omega and no M^-1 K) equal those of the implicit form.
    #[test]
    fn explicit_derivation_gives_the_same_a_and_b(
        ac in aircraft_with(general_reference(), derivative_table(false, true)),
    ) {
        let sys = ac.rigid_aircraft();
        let x0 = ac.reference.x0();
        let u0 = SVector::<f64, 4>::zeros();
        let lin = linearize_aircraft(&sys, &x0, &u0).unwrap();
        let (a, b) = flightlin::analysis::linearize::state_space_explicit(&sys, &x0, &u0).unwrap();
        prop_assert!(max_rel_diff(&lin.a, &a) < 1e-11, "A {} vs {}", lin.a, a);
        prop_assert!(max_rel_diff(&lin.b, &b) < 1e-11);
    }
}
