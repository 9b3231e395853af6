//! The reduced form of a coordinated turn of given rate: its bank and pitch
//! angles in closed form from the two kinematic constraints
//! ([`coordinated_turn_attitude`], Stevens and Lewis section 3.6), which
//! leaves six unknowns for the six accelerations of (2.36a-f).

use super::equations::{Params, Rule, Setup};
use super::{Constraint, TrimVariable};
use crate::model::kinematics::EulerTrig;
use crate::model::scalar::{sin_cos, Scalar};
use crate::model::symbolic::Cmp;

/// The bank and pitch angles `(phi, theta)` (rad) of a steady coordinated
/// turn at turn rate `psi'` (rad/s), flight-path angle `gamma` (rad) and
/// airspeed `V` (m/s), given the aerodynamic angles `alpha`, `beta` (rad)
/// and gravity `g` (m/s^2): the two kinematic constraints of the turn
/// solved in closed form, generic over the scalar.
///
/// The constraints are those of [`Constraint::LateralLoadFactor`] and
/// [`Constraint::ClimbRate`] with the body rates of the turn (`p = -psi'
/// sin(theta)`, `r = psi' cos(theta) cos(phi)`, from (2.4)) and `V' = 0`:
/// `r U - p W = g cos(theta) sin(phi)` and `U sin(theta) - (V sin(phi) + W
/// cos(phi)) cos(theta) = V_a sin(gamma)`, with the body velocity of
/// `alpha`, `beta`. Their solution is the turn-coordination and rate-of-climb
/// constraint of Stevens and Lewis (*Aircraft Control and Simulation*,
/// section 3.6; also de Marco, Duke and Berndt, "A General Solution to the
/// Aircraft Trim Problem", AIAA 2007-6703): with `G = psi' V / g`,
///
/// * `tan(phi) = G cos(beta) / cos(alpha) ((a - b^2) + b tan(alpha)
///   sqrt(c (1 - b^2) + G^2 sin^2(beta))) / (a^2 - b^2 (1 + c tan^2(alpha)))`,
///   `a = 1 - G tan(alpha) sin(beta)`, `b = sin(gamma) / cos(beta)`, `c = 1 +
///   G^2 cos^2(beta)`;
/// * `tan(theta) = (A B + sin(gamma) sqrt(A^2 - sin^2(gamma) + B^2)) / (A^2 -
///   sin^2(gamma))`, `A = cos(alpha) cos(beta)`, `B = sin(phi) sin(beta) +
///   cos(phi) sin(alpha) cos(beta)`.
///
/// `phi` is the principal branch of its tangent, `|phi| < 90 deg` (by
/// `atan2` with a non-negative second argument: the tangent alone does not
/// fix the half turn, and only this branch satisfies the constraints).
/// `theta` is `atan2` of its numerator and denominator as written, which
/// solves the climb constraint on either side of 90 deg: a climb so steep
/// that `A^2 < sin^2(gamma)` has `|theta| > 90 deg`, as the full form would
/// find it. Where no attitude satisfies the constraints the square roots
/// give NaN or the angles miss the constraints; a trim then refuses them
/// (its residuals include both constraints) and tries the full form. Where
/// there are two (steep dives in tight turns) this gives one of them.
/// Checked by substitution into both constraints, and against a 2D Newton
/// on the constraints themselves at 3000 random points with `|gamma|` up
/// to 51 deg and up to 7 g (unit tests). In steeper dives the `+` root of
/// the `theta` formula can belong to the other root of the `phi` quadratic
/// (one sample in 3000 with `|gamma|` up to 69 deg: a 67 deg dive at `alpha
/// = -20 deg`, `beta = 15 deg`); the trim then falls back to the full form.
pub fn coordinated_turn_attitude<D: Scalar>(
    alpha: D,
    beta: D,
    gamma: D,
    airspeed: D,
    turn_rate: D,
    g: f64,
) -> (D, D) {
    let (sa, ca) = sin_cos(alpha);
    let (sb, cb) = sin_cos(beta);
    let t = turn_attitude_trig(
        sa,
        ca,
        sb,
        cb,
        sin_cos(gamma).0,
        turn_rate * airspeed * (1.0 / g),
    );
    (t.phi, t.theta)
}

/// The turn rate `psi' = sqrt(n^2 - 1) g / (V cos(gamma))` (rad/s) of a
/// level or climbing turn at load factor `n` ([`Rule::TurnFromLoadFactor`]).
#[inline]
pub(super) fn turn_rate_of_load_factor<D: Scalar>(par: &Params<D>, g: f64) -> D {
    let n = par.load_factor;
    (n * n - 1.0).sqrt() * g / (par.speed * par.gamma.cos())
}

/// [`coordinated_turn_attitude`] from the sines and cosines of `alpha` and
/// `beta`, `sin(gamma)` and `G = psi' V / g`, with the sines and cosines of
/// the angles it gives: `sin(phi) = n / sqrt(n^2 + d^2)`, `cos(phi) = d /
/// sqrt(n^2 + d^2)` for `phi = atan2(n, d)` (likewise `theta`), equal to
/// `sin_cos(phi)` to rounding and without the library calls.
#[inline(always)]
pub(super) fn turn_attitude_trig<D: Scalar>(
    sa: D,
    ca: D,
    sb: D,
    cb: D,
    sg: D,
    gg: D,
) -> TurnAttitude<D> {
    let ta = sa / ca;
    let a = D::one() - gg * ta * sb;
    let b = sg / cb;
    let c = D::one() + gg * gg * cb * cb;
    let b2 = b * b;
    let root = (c * (D::one() - b2) + gg * gg * sb * sb).sqrt();
    let num = gg * cb * ((a - b2) + b * ta * root);
    let den = ca * (a * a - b2 * (D::one() + c * ta * ta));
    // the principal branch of the tangent, `|phi| < 90 deg` (a negative
    // `den` would put `atan2` a half turn away, where the constraints do not
    // hold)
    // (a selection, so that a traced kernel keeps both branches)
    let (num, den) = (
        D::select(den, Cmp::Lt, 0.0, || -num, || num),
        D::select(den, Cmp::Lt, 0.0, || -den, || den),
    );
    let inv = (num * num + den * den).sqrt().recip();
    let (sf, cf) = (num * inv, den * inv);
    let aa = ca * cb;
    let bb = sf * sb + cf * sa * cb;
    let sg2 = sg * sg;
    let tn = aa * bb + sg * (aa * aa - sg2 + bb * bb).sqrt();
    let td = aa * aa - sg2;
    let tinv = (tn * tn + td * td).sqrt().recip();
    TurnAttitude {
        phi: crate::model::scalar::atan2(num, den),
        theta: crate::model::scalar::atan2(tn, td),
        trig: EulerTrig {
            sf,
            cf,
            st: tn * tinv,
            ct: td * tinv,
        },
    }
}

/// The attitude of a coordinated turn ([`turn_attitude_trig`]).
pub(super) struct TurnAttitude<D> {
    pub(super) phi: D,
    pub(super) theta: D,
    pub(super) trig: EulerTrig<D>,
}

/// The reduced form of a coordinated turn whose rate is given (by itself
/// or by the load factor): the unknowns `alpha, beta, dT, de, da, dr` and
/// the six accelerations, with `phi` and `theta` from the two kinematic
/// constraints (zero lateral load factor, the climb rate) by
/// [`coordinated_turn_attitude`], which then hold by construction (and
/// are still reported). Its solutions are solutions of the eight-unknown
/// form, found with a 6x6 Newton matrix instead of 8x8 and a start that is only `alpha`,
/// `beta` and the controls (`phi` and `theta` follow from them). `None`
/// for any other condition.
///
/// The turn rate of a load-factor turn, `sqrt(n^2 - 1) g / (V cos(gamma))`,
/// is computed here once in `f64` (the same expression as
/// [`Rule::TurnFromLoadFactor`], so the same value; once instead of at
/// every evaluation). At `n = 1` the jets' `sqrt` of the constant 0 gave
/// NaN derivatives (`0 * inf`) until the jets' chain rule kept a
/// constant's zero partials zero.
pub(super) fn reduced_turn(
    s: &Setup<8>,
    par: &Params<f64>,
    g: f64,
) -> Option<(Setup<6>, Params<f64>)> {
    use TrimVariable as T;
    let full_turn = s.free
        == [
            T::Alpha,
            T::Beta,
            T::Phi,
            T::Theta,
            T::DT,
            T::De,
            T::Da,
            T::Dr,
        ]
        && s.eqs[..6] == Constraint::DYNAMICS
        && s.eqs[6..] == [Constraint::ClimbRate, Constraint::LateralLoadFactor]
        && !s.theta_from_gamma
        && !s.turn_attitude
        && matches!(s.rule, Rule::None | Rule::TurnFromLoadFactor);
    if !full_turn {
        return None;
    }
    let mut par = *par;
    if s.rule == Rule::TurnFromLoadFactor {
        par.base.turn_rate = turn_rate_of_load_factor(&par, g);
    }
    Some((reduced_turn_setup(), par))
}

/// The setup of the reduced coordinated turn: the unknowns `alpha, beta,
/// dT, de, da, dr` for the six accelerations, `phi` and `theta` in closed
/// form ([`turn_attitude_trig`]).
pub(super) fn reduced_turn_setup() -> Setup<6> {
    use TrimVariable as T;
    Setup {
        free: [T::Alpha, T::Beta, T::DT, T::De, T::Da, T::Dr],
        eqs: Constraint::DYNAMICS,
        theta_from_gamma: false,
        turn_attitude: true,
        rule: Rule::None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::trim::equations::{build, climb_rate_trig, lateral_load, Built};
    use crate::analysis::trim::{random, solve, trim, FlightCondition, TrimOptions, TrimPoint};
    use crate::model::atmosphere::{Atmosphere, Isa};
    use nalgebra::{Matrix2, Vector2, Vector3};

    /// [`coordinated_turn_attitude`] against the two constraints it solves
    /// (substituted back: the climb rate and the lateral load factor of the
    /// state it gives vanish), and the sines and cosines that come with it
    /// against the library's, at random angles, speeds, turn rates and
    /// flight-path angles.
    #[test]
    fn coordinated_turn_attitude_solves_its_constraints() {
        let mut rnd = random();
        let g = 9.80665;
        // the climb rate (over V) and the lateral load factor of the turn's
        // state at the given attitude
        let constraints = |phi: f64, theta: f64, alpha, beta, gamma: f64, v: f64, rate| {
            let p = TrimPoint {
                airspeed: v,
                alpha,
                beta,
                phi,
                theta,
                turn_rate: rate,
                ..TrimPoint::default()
            };
            let (x, xd, _) = p.state();
            let trig = EulerTrig::of(&p.euler());
            [
                (climb_rate_trig(&x, &trig) - v * gamma.sin()) / v,
                lateral_load(&x, &xd, g, &trig),
            ]
        };
        for case in 0..2000 {
            let alpha = 0.6 * rnd() + 0.1;
            let beta = 0.6 * rnd();
            let gamma = 0.6 * rnd();
            let v = 60.0 + 80.0 * rnd();
            let rate = 0.6 * rnd();
            let (phi, theta) = coordinated_turn_attitude(alpha, beta, gamma, v, rate, g);
            assert!(phi.is_finite() && theta.is_finite(), "case {case}");
            let [climb, ny] = constraints(phi, theta, alpha, beta, gamma, v, rate);
            assert!(climb.abs() < 1e-13, "case {case}: climb rate / V {climb}");
            assert!(ny.abs() < 1e-13, "case {case}: lateral load {ny}");
            let trig = EulerTrig::of(&Vector3::new(phi, theta, 0.0));
            // (the same sines and cosines as `coordinated_turn_attitude`)
            let (sa, ca) = sin_cos(alpha);
            let (sb, cb) = sin_cos(beta);
            let t = turn_attitude_trig(sa, ca, sb, cb, sin_cos(gamma).0, rate * v * (1.0 / g));
            assert_eq!((t.phi, t.theta), (phi, theta));
            for (a, b) in [
                (t.trig.sf, trig.sf),
                (t.trig.cf, trig.cf),
                (t.trig.st, trig.st),
                (t.trig.ct, trig.ct),
            ] {
                assert!((a - b).abs() < 1e-15, "case {case}: {a} against {b}");
            }
        }
        // Wider: steep climbs and descents, tight turns (up to 7 g). Wherever a 2D
        // Newton on the two constraints themselves (finite-difference
        // Jacobian, from a grid of starts) finds an attitude with |phi|,
        // |theta| below 89 deg, the closed form must give one too (the
        // principal branch; a half turn away the constraints fail): the
        // same one, or, where there are two (steep dives in tight turns),
        // another that satisfies both constraints.
        let (mut roots, mut closed) = (0, 0);
        for case in 0..3000 {
            let alpha = 0.8 * rnd();
            let beta = 0.6 * rnd();
            // (|gamma| up to 51 deg: in a 67 deg dive at alpha = -20 deg,
            // beta = 15 deg one sample had its theta on the other root of
            // the climb constraint, see the function's docs)
            let gamma = 1.8 * rnd();
            let v = 80.0 + 120.0 * rnd();
            let rate = rnd();
            let f = |e: [f64; 2]| constraints(e[0], e[1], alpha, beta, gamma, v, rate);
            let mut root = None;
            'starts: for s0 in [-1.2, -0.6, 0.0, 0.6, 1.2] {
                for s1 in [-1.2, -0.6, 0.0, 0.6, 1.2] {
                    let mut e = [s0, s1];
                    for _ in 0..40 {
                        let r = f(e);
                        let h = 1e-7;
                        let d0 = f([e[0] + h, e[1]]);
                        let d1 = f([e[0], e[1] + h]);
                        let j = Matrix2::new(
                            (d0[0] - r[0]) / h,
                            (d1[0] - r[0]) / h,
                            (d0[1] - r[1]) / h,
                            (d1[1] - r[1]) / h,
                        );
                        let Some(step) = j.lu().solve(&Vector2::new(-r[0], -r[1])) else {
                            break;
                        };
                        e = [e[0] + step[0], e[1] + step[1]];
                        if !(e[0].is_finite() && e[1].is_finite()) {
                            break;
                        }
                    }
                    let r = f(e);
                    let lim = 89f64.to_radians();
                    if r[0].abs() < 1e-12
                        && r[1].abs() < 1e-12
                        && e[0].abs() < lim
                        && e[1].abs() < lim
                    {
                        root = Some(e);
                        break 'starts;
                    }
                }
            }
            let Some(e) = root else { continue };
            roots += 1;
            let (phi, theta) = coordinated_turn_attitude(alpha, beta, gamma, v, rate, g);
            let r = constraints(phi, theta, alpha, beta, gamma, v, rate);
            let half_pi = std::f64::consts::FRAC_PI_2;
            assert!(
                r[0].abs() < 1e-12 && r[1].abs() < 1e-12 && phi.abs() < half_pi && theta.abs() < half_pi,
                "case {case}: alpha {alpha} beta {beta} gamma {gamma} V {v} rate {rate}: closed form ({phi}, {theta}) leaves {r:?}, Newton found ({}, {})",
                e[0],
                e[1]
            );
            if (phi - e[0]).abs() < 1e-8 && (theta - e[1]).abs() < 1e-8 {
                closed += 1;
            }
        }
        // most cases have one attitude, and it is the same
        assert!(
            roots > 1500 && closed > roots * 9 / 10,
            "{closed} of {roots} roots"
        );
        // a climb steeper than cos(alpha) cos(beta) allows below 90 deg of
        // pitch (A^2 < sin^2(gamma)): theta beyond 90 deg, as atan2 gives
        // it (the principal branch of its tangent would be a dive)
        for (alpha, beta, gamma, rate) in [(0.4, 0.3, 1.2, 0.05), (0.3, -0.2, 1.3, -0.1)] {
            let (phi, theta) = coordinated_turn_attitude(alpha, beta, gamma, 60.0, rate, g);
            let r = constraints(phi, theta, alpha, beta, gamma, 60.0, rate);
            assert!(
                r[0].abs() < 1e-12
                    && r[1].abs() < 1e-12
                    && theta.abs() > std::f64::consts::FRAC_PI_2,
                "steep climb {gamma}: ({phi}, {theta}) leaves {r:?}"
            );
        }
        // level, no sideslip: tan(phi) = V psi' / g exactly, theta = alpha
        // (the small-angle check of the formula's shape)
        let (phi, theta) = coordinated_turn_attitude(0.0, 0.0, 0.0, 60.0, 0.1, g);
        assert!((phi - (6.0f64 / g).atan()).abs() < 1e-15);
        assert_eq!(theta, 0.0);
        // beyond its domain (|sin(gamma)| > cos(beta)) it gives NaN, which
        // the trim refuses (and then tries the full form)
        let (phi, _) = coordinated_turn_attitude(0.0f64, 1.4, 0.5, 60.0, 0.1, g);
        assert!(phi.is_nan());
    }

    /// The reduced form of a coordinated turn (six unknowns, `phi` and
    /// `theta` in closed form) against the full form (eight unknowns, the
    /// two kinematic constraints as equations), solved separately from
    /// the same start: the same trim, and [`trim`] returns the reduced one.
    #[test]
    fn reduced_and_full_turns_agree() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/aircraft/trainer.toml");
        let ac = crate::io::aircraft_file::buildup::load(path).unwrap();
        let opts = TrimOptions {
            start: Some(TrimPoint::default()),
            ..TrimOptions::default()
        };
        let mut conds = Vec::new();
        for v in [42.0, 60.0, 85.0] {
            for h in [0.0, 3000.0] {
                for rate in [-0.15, -0.03, 0.05, 0.2] {
                    for gamma in [-0.06, 0.0, 0.08] {
                        conds.push(FlightCondition::turn_rate(v, h, rate).with_gamma(gamma));
                    }
                }
                conds.push(FlightCondition::load_factor(v, h, 1.4));
                conds.push(FlightCondition::load_factor(v, h, 1.1).with_gamma(0.05));
                // wings level (a jet's sqrt(n^2 - 1) at n = 1 must not give
                // NaN derivatives), no turn at all, a steep descending turn
                conds.push(FlightCondition::load_factor(v, h, 1.0));
                conds.push(FlightCondition::turn_rate(v, h, 0.0).with_gamma(0.04));
                conds.push(FlightCondition::load_factor(v, h, 4.0).with_gamma(-0.45));
            }
        }
        let mut trimmed = 0;
        for (n, cond) in conds.iter().enumerate() {
            let (built, par) = build(
                cond,
                Isa.ambient(cond.altitude),
                ac.g,
                &TrimPoint::default(),
                false,
            );
            let Built::S8(s8) = built else {
                panic!("case {n}: not an eight-unknown turn")
            };
            let (s6, par6) =
                reduced_turn(&s8, &par, ac.g).expect("a coordinated turn of given rate");
            let c = Some(*cond);
            let full = solve(&ac, &Isa, cond.altitude, &s8, &par, &opts, c);
            let reduced = solve(&ac, &Isa, cond.altitude, &s6, &par6, &opts, c);
            let (full, reduced) = match (full, reduced) {
                (Ok(f), Ok(r)) => (f, r),
                (Err(f), Err(_)) => {
                    // the error is the full form's
                    let e = trim(&ac, cond, &opts).unwrap_err();
                    assert_eq!(format!("{e:?}"), format!("{f:?}"), "case {n}");
                    continue;
                }
                (f, r) => panic!(
                    "case {n} {cond:?}: one form trims, the other not: full {:?}, reduced {:?}",
                    f.err(),
                    r.err()
                ),
            };
            trimmed += 1;
            for v in TrimVariable::ALL {
                let (a, b) = (full.point.get(v), reduced.point.get(v));
                assert!(
                    (a - b).abs() <= 1e-11 * a.abs().max(1.0),
                    "case {n} {cond:?}: {} full {a} reduced {b}",
                    v.name()
                );
            }
            let names: Vec<_> = full.residual.iter().map(|(name, _, _)| name).collect();
            let reduced_names: Vec<_> = reduced.residual.iter().map(|(name, _, _)| name).collect();
            assert_eq!(
                names, reduced_names,
                "case {n}: the same residuals reported"
            );
            let t = trim(&ac, cond, &opts).unwrap();
            assert_eq!(
                t.point, reduced.point,
                "case {n}: trim takes the reduced form"
            );
        }
        assert!(
            trimmed >= 60,
            "only {trimmed} of {} turns trimmed",
            conds.len()
        );
    }

    /// When the reduced form fails, [`trim`] returns the full form's trim:
    /// here a start from which the reduced form needs more than the two
    /// iterations allowed and the full form does not (found by a search
    /// over perturbed starts).
    #[test]
    fn a_failed_reduced_turn_falls_back_to_the_full_form() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/aircraft/trainer.toml");
        let ac = crate::io::aircraft_file::buildup::load(path).unwrap();
        let cond = FlightCondition::turn_rate(60.0, 1000.0, 0.1);
        let start = TrimPoint {
            airspeed: 60.0,
            alpha: 0.06838455198305296,
            beta: 0.006244854451856779,
            phi: 0.6466111444582943,
            theta: 0.038912236532360325,
            psi: 0.0,
            theta_rate: 0.0,
            turn_rate: 0.1,
            controls: [
                0.47328456453001677,
                0.07253748730918322,
                -0.07566413633554299,
                0.038356499026139836,
            ],
        };
        let opts = TrimOptions {
            start: Some(start),
            max_iterations: 2,
            ..TrimOptions::default()
        };
        let (built, par) = build(&cond, Isa.ambient(cond.altitude), ac.g, &start, false);
        let Built::S8(s8) = built else {
            panic!("not an eight-unknown turn")
        };
        let (s6, par6) = reduced_turn(&s8, &par, ac.g).unwrap();
        let c = Some(cond);
        assert!(
            solve(&ac, &Isa, cond.altitude, &s6, &par6, &opts, c).is_err(),
            "this start no longer makes the reduced form fail: the test needs another"
        );
        let full = solve(&ac, &Isa, cond.altitude, &s8, &par, &opts, c).unwrap();
        let t = trim(&ac, &cond, &opts).unwrap();
        assert_eq!(t.point, full.point);
        assert_eq!(t.iterations, full.iterations);
    }
}
