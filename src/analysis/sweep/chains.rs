//! The sweep's driver: a grid point trimmed and linearized
//! ([`sweep_point`], [`sweep_point_near`]), warm-start chains along a speed
//! row ([`sweep_segment`], [`sweep_row`], [`CHAIN_LENGTH`]) and the whole
//! grid in parallel chunks, handed on in grid order ([`sweep`]).

use super::eigenvalues::{blocks, eigenvalues_with};
use super::grid::{PointResult, Range, SweepPoint};
use crate::aero::buildup::{ModelChecks, NonlinearAircraft};
use crate::analysis::codegen::generated::{state_space_into, zero_linearization};
use crate::analysis::linearize::linearize_rigid_fast;
use crate::analysis::trim::{trim_in, FlightCondition, TrimOptions, TrimPoint, TrimResult};
use crate::error::{Error, Result};
use crate::model::aerodynamics::AeroModel;
use crate::model::atmosphere::{Atmosphere, Isa};
use crate::model::equations::state;
use rayon::prelude::*;

/// Approximate eigenvalues `(longitudinal, lateral)` of the two 4x4
/// blocks, `(re, im)` in 1/s, for [`sweep_point_near`].
pub type Guess = ([(f64, f64); 4], [(f64, f64); 4]);

/// The start and the eigenvalues of the next point of a warm chain: the
/// last point's trim, and its eigenvalues predicted from the last two
/// (`2 e1 - e0`, entry by entry in their sorted order; the altitudes of a
/// chain are equally spaced, so this is the linear extrapolation), or the
/// last alone, or none (a cold start). The eigenvalues only steer the QR
/// shifts.
pub(super) fn predict(prev: &[(TrimPoint, Guess)]) -> (Option<TrimPoint>, Option<Guess>) {
    let lin = |a: f64, b: f64| 2.0 * b - a;
    let eig = |a: &[(f64, f64); 4], b: &[(f64, f64); 4]| {
        std::array::from_fn(|k| (lin(a[k].0, b[k].0), lin(a[k].1, b[k].1)))
    };
    match prev {
        // (the trim starts from the last point: a start extrapolated like
        // the eigenvalues measured no faster)
        [.., (_, e0), (p1, e1)] => (Some(*p1), Some((eig(&e0.0, &e1.0), eig(&e0.1, &e1.1)))),
        [(p1, e1)] => (Some(*p1), Some(*e1)),
        [] => (None, None),
    }
}

/// Trim straight and level flight at `(v, h)` from `start` (the cold W2
/// start when `None`), linearize (one-pass dual numbers) and take the block
/// eigenvalues.
pub fn sweep_point<A: AeroModel + ModelChecks>(
    ac: &NonlinearAircraft<A>,
    v: f64,
    h: f64,
    start: Option<TrimPoint>,
) -> Result<(TrimResult, PointResult)> {
    sweep_point_near(ac, v, h, start, None)
}

/// [`sweep_point`] with approximate eigenvalues of the two blocks,
/// `(longitudinal, lateral)`, to steer their QR iterations
/// ([`eigenvalues4_near`]; the same eigenvalues to rounding, in fewer
/// iterations when the guesses are close). The warm chains of a sweep pass
/// a linear prediction from the two previous points.
///
/// [`eigenvalues4_near`]: super::eigenvalues4_near
pub fn sweep_point_near<A: AeroModel + ModelChecks>(
    ac: &NonlinearAircraft<A>,
    v: f64,
    h: f64,
    start: Option<TrimPoint>,
    guess: Option<&Guess>,
) -> Result<(TrimResult, PointResult)> {
    sweep_point_near_in(ac, v, h, start, guess, &Isa)
}

/// [`sweep_point_near`] in the atmosphere `atm` (the trim's air data, and
/// so the linearization's, are `atm.ambient(h)`; see
/// [`crate::analysis::trim::trim_in`]). With [`Isa`] this is
/// [`sweep_point_near`], bit for bit.
pub fn sweep_point_near_in<A: AeroModel + ModelChecks, M: Atmosphere>(
    ac: &NonlinearAircraft<A>,
    v: f64,
    h: f64,
    start: Option<TrimPoint>,
    guess: Option<&Guess>,
    atm: &M,
) -> Result<(TrimResult, PointResult)> {
    let opts = TrimOptions {
        start,
        ..TrimOptions::default()
    };
    let t = trim_in(ac, &FlightCondition::level(v, h), &opts, atm)?;
    // the generated state space when the model has one for this aircraft
    // (a non-finite entry: the generic linearization, with its typed error)
    let generated = ac
        .aero
        .generated_kernels()
        .filter(|k| k.fits(&ac.mass, ac.g))
        .and_then(|k| {
            let mut lin = zero_linearization();
            let bad = state_space_into(k.state_space, t.air.rho, &t.state, &t.controls, &mut lin);
            (bad.ok() == Some(false)).then_some(lin)
        });
    let lin = match generated {
        Some(lin) => lin,
        None => linearize_rigid_fast(&ac.in_air(t.air), &t.state, &t.controls)?,
    };
    let (lon, lat) = blocks(&lin.a);
    let p = PointResult {
        alpha: t.alpha,
        theta: t.state[state::THETA],
        dt: t.controls[0],
        de: t.controls[1],
        iterations: t.iterations,
        max_residual: t.max_residual,
        longitudinal: eigenvalues_with(&lon, guess.map(|g| &g.0)),
        lateral: eigenvalues_with(&lat, guess.map(|g| &g.1)),
        point: t.point,
    };
    let finite = |v: &[(f64, f64); 4]| v.iter().all(|(re, im)| re.is_finite() && im.is_finite());
    if !finite(&p.longitudinal) || !finite(&p.lateral) {
        return Err(Error::OutOfRange {
            field: "eigenvalues".into(),
            value: f64::NAN,
            reason: "the eigenvalues of A could not be computed (a non-finite or enormous entry, or no convergence of the QR iteration)".into(),
        });
    }
    Ok((t, p))
}

/// Longest warm-start chain of a sweep: along each speed row the trims
/// chain over at most this many consecutive altitudes, then the next
/// altitude starts cold. The chains are fixed by the grid alone, so the
/// results do not depend on the number of threads, and the sweep holds at
/// most `chunk * CHAIN_LENGTH` points in memory whatever the grid's size.
pub const CHAIN_LENGTH: usize = 256;

/// Altitudes `k0..k1` of one speed row: a warm-start chain (each trim
/// starts from the previous one; a failed point restarts the chain cold),
/// or every point cold when `warm` is false.
pub fn sweep_segment<A: AeroModel + ModelChecks>(
    ac: &NonlinearAircraft<A>,
    v: f64,
    altitudes: &Range,
    k0: usize,
    k1: usize,
    warm: bool,
) -> Vec<SweepPoint> {
    sweep_segment_in(ac, v, altitudes, k0, k1, warm, &Isa)
}

/// [`sweep_segment`] in the atmosphere `atm` ([`sweep_point_near_in`]).
pub fn sweep_segment_in<A: AeroModel + ModelChecks, M: Atmosphere>(
    ac: &NonlinearAircraft<A>,
    v: f64,
    altitudes: &Range,
    k0: usize,
    k1: usize,
    warm: bool,
    atm: &M,
) -> Vec<SweepPoint> {
    let mut out = Vec::with_capacity(k1.saturating_sub(k0));
    // the trim points and eigenvalues of the last two points of the chain
    // (warm only), oldest first
    let mut last: Vec<(TrimPoint, Guess)> = Vec::with_capacity(2);
    for k in k0..k1 {
        let h = altitudes.value(k);
        let r = if warm {
            let (start, guess) = predict(&last);
            sweep_point_near_in(ac, v, h, start, guess.as_ref(), atm)
        } else {
            sweep_point_near_in(ac, v, h, None, None, atm)
        };
        let result = match r {
            Ok((_, p)) => {
                if last.len() == 2 {
                    last.remove(0);
                }
                last.push((p.point, (p.longitudinal, p.lateral)));
                Ok(p)
            }
            Err(e) => {
                last.clear();
                Err(e.to_string())
            }
        };
        out.push(SweepPoint {
            speed: v,
            altitude: h,
            result,
        });
    }
    out
}

/// One whole speed row, as [`sweep`] computes it: warm-start chains of at
/// most [`CHAIN_LENGTH`] altitudes (or every point cold when `warm` is
/// false).
pub fn sweep_row<A: AeroModel + ModelChecks>(
    ac: &NonlinearAircraft<A>,
    v: f64,
    altitudes: &Range,
    warm: bool,
) -> Vec<SweepPoint> {
    sweep_row_in(ac, v, altitudes, warm, &Isa)
}

/// [`sweep_row`] in the atmosphere `atm` ([`sweep_point_near_in`]).
pub fn sweep_row_in<A: AeroModel + ModelChecks, M: Atmosphere>(
    ac: &NonlinearAircraft<A>,
    v: f64,
    altitudes: &Range,
    warm: bool,
    atm: &M,
) -> Vec<SweepPoint> {
    let mut out = Vec::with_capacity(altitudes.count);
    for (k0, k1) in segments(altitudes.count) {
        out.extend(sweep_segment_in(ac, v, altitudes, k0, k1, warm, atm));
    }
    out
}

/// The chains `[k0, k1)` of a row of `n` altitudes.
fn segments(n: usize) -> impl Iterator<Item = (usize, usize)> {
    (0..n.div_ceil(CHAIN_LENGTH)).map(move |s| segment(s, n))
}

/// Chain `s` of a row of `n` altitudes: `[k0, k1)`.
fn segment(s: usize, n: usize) -> (usize, usize) {
    let k0 = s * CHAIN_LENGTH;
    (k0, (k0 + CHAIN_LENGTH).min(n))
}

/// Sweep the grid `speeds x altitudes` in row-major order (speed outer,
/// altitude inner). The work is cut into chains (a speed and at most
/// [`CHAIN_LENGTH`] consecutive altitudes, see [`sweep_segment`]), computed
/// in parallel `chunk` chains at a time and handed to `sink` in grid order,
/// so memory stays bounded (streaming) and the output does not depend on the
/// number of threads. Returns the number of points that trimmed. `sink` may
/// stop the sweep by returning an error (e.g. a write failure), which is
/// passed on.
pub fn sweep<A, F>(
    ac: &NonlinearAircraft<A>,
    speeds: &Range,
    altitudes: &Range,
    warm: bool,
    chunk: usize,
    sink: F,
) -> Result<usize>
where
    A: AeroModel + ModelChecks + Sync,
    F: FnMut(&[SweepPoint]) -> Result<()>,
{
    sweep_in(ac, speeds, altitudes, warm, chunk, &Isa, sink)
}

/// [`sweep`] in the atmosphere `atm`: every point's trim and linearization
/// use `atm.ambient(h)` at its altitude `h` (m) ([`sweep_point_near_in`]),
/// and each altitude of the grid is checked by `atm`
/// ([`Atmosphere::check_altitude`]; a point outside it is recorded as
/// failed, as with the ISA). With [`Isa`] this is [`sweep`], bit for bit.
pub fn sweep_in<A, M, F>(
    ac: &NonlinearAircraft<A>,
    speeds: &Range,
    altitudes: &Range,
    warm: bool,
    chunk: usize,
    atm: &M,
    mut sink: F,
) -> Result<usize>
where
    A: AeroModel + ModelChecks + Sync,
    M: Atmosphere + Sync,
    F: FnMut(&[SweepPoint]) -> Result<()>,
{
    speeds.validate("speed")?;
    altitudes.validate("altitude")?;
    let chunk = chunk.max(1);
    let per_row = altitudes.count.div_ceil(CHAIN_LENGTH);
    let units = speeds.count * per_row;
    let mut trimmed = 0;
    let mut i0 = 0;
    while i0 < units {
        let i1 = (i0 + chunk).min(units);
        let parts: Vec<Vec<SweepPoint>> = (i0..i1)
            .into_par_iter()
            .map(|i| {
                let (row, s) = (i / per_row, i % per_row);
                let (k0, k1) = segment(s, altitudes.count);
                sweep_segment_in(ac, speeds.value(row), altitudes, k0, k1, warm, atm)
            })
            .collect();
        for part in &parts {
            trimmed += part.iter().filter(|p| p.result.is_ok()).count();
            sink(part)?;
        }
        i0 = i1;
    }
    Ok(trimmed)
}

#[cfg(test)]
mod chain_tests {
    use super::*;

    fn trainer() -> NonlinearAircraft<crate::aero::buildup::BuildUp> {
        crate::io::aircraft_file::buildup::load(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/aircraft/trainer.toml"
        ))
        .expect("trainer loads")
    }

    fn collect(
        ac: &NonlinearAircraft<crate::aero::buildup::BuildUp>,
        chunk: usize,
    ) -> Vec<SweepPoint> {
        let speeds = Range::parse("speed", "50:60:2").unwrap();
        let alts = Range::parse("altitude", "0:3000:300").unwrap();
        let mut all = Vec::new();
        sweep(ac, &speeds, &alts, true, chunk, |part| {
            all.extend_from_slice(part);
            Ok(())
        })
        .unwrap();
        all
    }

    #[test]
    fn long_rows_are_cut_into_fixed_chains_independent_of_the_chunk() {
        let ac = trainer();
        let a = collect(&ac, 1);
        let b = collect(&ac, 7);
        assert_eq!(a.len(), 600);
        assert_eq!(a, b);
        // grid order: speed outer, altitude inner
        assert_eq!(a[299].speed, 50.0);
        assert_eq!(a[300].speed, 60.0);
        assert_eq!(a[300].altitude, 0.0);
        // the chain restarts cold at altitude index CHAIN_LENGTH: that point
        // equals a cold trim, its neighbour a warm one
        let alts = Range::parse("altitude", "0:3000:300").unwrap();
        let h = alts.value(CHAIN_LENGTH);
        let (_, cold) = sweep_point(&ac, 50.0, h, None).unwrap();
        assert_eq!(a[CHAIN_LENGTH].result.as_ref().unwrap(), &cold);
        let (_, cold_prev) = sweep_point(&ac, 50.0, alts.value(CHAIN_LENGTH - 1), None).unwrap();
        let warm_prev = a[CHAIN_LENGTH - 1].result.as_ref().unwrap();
        assert!(warm_prev.iterations < cold_prev.iterations);
        // and sweep_row gives the same row
        assert_eq!(sweep_row(&ac, 50.0, &alts, true), a[..300].to_vec());
    }
}
