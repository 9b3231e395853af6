//! Newton's method on the scaled trim equations: backtracking, chord steps
//! near the solution and a Levenberg-Marquardt fallback, with the exact
//! Jacobian from the faster dual type for the number of unknowns.

use super::at_most;
use super::equations::{Evaluated, Params, RowScale, Setup};
use super::kernels::{level_kernel, turn_kernel, DualEquations, TrimEquations};
use super::linear_solve::{solve_keeping, solve_linear, Factors, ROW_WIDTH};
use super::{Convergence, TrimOptions};
use crate::aero::buildup::GeneratedKernels;
use crate::analysis::linearize::all_finite;
use crate::error::{Error, Result};
use crate::model::aerodynamics::AeroModel;
use crate::model::equations::RigidAircraft;
use crate::model::jet::{ForwardDual, Jet64};
use nalgebra::SVector;
use num_dual::DualSVec64;

fn max_abs<const N: usize>(v: &SVector<f64, N>) -> f64 {
    v.iter().fold(0.0f64, |m, x| {
        if x.abs() > m || x.is_nan() {
            x.abs()
        } else {
            m
        }
    })
}

fn worst<const N: usize>(setup: &Setup<N>, f: &SVector<f64, N>) -> String {
    let mut k = 0;
    for i in 0..N {
        if !at_most(f[i].abs(), f[k].abs()) {
            k = i;
        }
    }
    if N == 0 {
        return String::new();
    }
    setup.eqs[k].name().to_string()
}

pub(super) struct Solved<const N: usize> {
    pub(super) z: SVector<f64, N>,
    pub(super) iterations: usize,
    pub(super) by: Convergence,
    /// The last evaluation when it was the real one at `z` (so the report
    /// need not build the state and evaluate the residual again).
    pub(super) last: Option<Evaluated<f64>>,
}

/// Whether the Newton iteration for `n` unknowns uses [`Jet64`] rather
/// than `DualSVec64`. Measured on the trainer: with 3 unknowns (the level
/// trims) the jet halves the trim time (padded or not: see
/// [`PAD_3_UNKNOWNS`]); with 6 (the reduced coordinated
/// turn) the turn takes 1.6 us with the jet against 2.7 us with
/// `DualSVec64<6>` (2.4 us with a `DualSVec64<8>`, 2.1 us with a
/// `Jet64<8>` and 2.06 us with a `Jet64<7>`, each seeded in its first six
/// directions; on the AMD EPYC (Zen 3, AVX2) a `Jet64<8>`
/// took W3 from 2.4 to 3.0 us); with 8 (the full turn) the jet is about
/// 15 % slower. Sizes not measured (general trims of 4, 5 or 7 unknowns)
/// keep `DualSVec64`.
const fn uses_jet(n: usize) -> bool {
    n <= 3 || n == 6
}

/// Whether the jet of 3 unknowns is padded to a `Jet64<4>` (its partials
/// one 256-bit vector). Without AVX-512VL a 3-lane vector is split into a
/// 2-lane and a scalar operation, and the padded jet took W2 from 1250 to
/// 1140 ns on the AMD EPYC (Zen 3); on an AVX-512 machine the unpadded
/// jet was the faster, 727
/// against 807 ns (presumably because AVX-512VL masks a 3-lane operation
/// into one). The crate is built for the host CPU (`.cargo/config.toml`),
/// so the choice follows the machine it runs on.
const PAD_3_UNKNOWNS: bool = !cfg!(target_feature = "avx512vl");

/// Newton with backtracking, Levenberg-Marquardt as fallback, on the
/// generated `kernels` when they compute these equations for this aircraft
/// ([`level_kernel`], [`turn_kernel`]), else with the Jacobian from the
/// faster dual type for `N` unknowns.
pub(super) fn newton<A: AeroModel, const N: usize>(
    ac: &RigidAircraft<&A>,
    sc: &RowScale,
    setup: &Setup<N>,
    par: &Params<f64>,
    z0: SVector<f64, N>,
    opts: &TrimOptions,
    kernels: Option<&GeneratedKernels>,
) -> Result<Solved<N>> {
    if let Some(k) = kernels {
        if let Some(e) = level_kernel(k, ac, setup, par) {
            return newton_on(&e, setup, z0, opts);
        }
        if let Some(e) = turn_kernel(k, ac, setup, par) {
            return newton_on(&e, setup, z0, opts);
        }
    }
    if N == 3 && PAD_3_UNKNOWNS {
        dual::<A, Jet64<4>, N>(ac, sc, setup, par, z0, opts)
    } else if uses_jet(N) {
        dual::<A, Jet64<N>, N>(ac, sc, setup, par, z0, opts)
    } else {
        dual::<A, DualSVec64<N>, N>(ac, sc, setup, par, z0, opts)
    }
}

/// Newton on the generic equations with the Jacobian from the dual type
/// `J` ([`newton_on`]).
#[inline(always)]
fn dual<A: AeroModel, J: ForwardDual<N>, const N: usize>(
    ac: &RigidAircraft<&A>,
    sc: &RowScale,
    setup: &Setup<N>,
    par: &Params<f64>,
    z0: SVector<f64, N>,
    opts: &TrimOptions,
) -> Result<Solved<N>> {
    let eq = DualEquations {
        ac,
        sc,
        setup,
        par,
        lifted: par.lifted::<J>(),
    };
    newton_on(&eq, setup, z0, opts)
}

/// Newton on the equations `eq` of `setup` (eliminated in rows of
/// [`ROW_WIDTH`], or `N` beyond it).
#[inline(always)]
pub(super) fn newton_on<E: TrimEquations<N>, const N: usize>(
    eq: &E,
    setup: &Setup<N>,
    z0: SVector<f64, N>,
    opts: &TrimOptions,
) -> Result<Solved<N>> {
    if N <= ROW_WIDTH {
        newton_with::<_, N, ROW_WIDTH>(eq, setup, z0, opts)
    } else {
        newton_with::<_, N, N>(eq, setup, z0, opts)
    }
}

/// Newton with backtracking, Levenberg-Marquardt as fallback, on the
/// equations `eq` of `setup`, eliminated in rows of `W >= N`.
fn newton_with<E: TrimEquations<N>, const N: usize, const W: usize>(
    eq: &E,
    setup: &Setup<N>,
    z0: SVector<f64, N>,
    opts: &TrimOptions,
) -> Result<Solved<N>> {
    let eval = |z: &SVector<f64, N>| eq.with_jacobian(z);
    let norm2 = |f: &SVector<f64, N>| {
        let n = f.norm_squared();
        if n.is_finite() {
            n
        } else {
            f64::INFINITY
        }
    };
    let fail = |reason: String, it: usize, f: &SVector<f64, N>| Error::TrimNotConverged {
        reason,
        iterations: it,
        residual: max_abs(f),
        worst_equation: worst(setup, f),
    };
    let mut z = z0;
    let (mut f, mut j) = eval(&z);
    if !all_finite(f.as_slice()) || !all_finite(j.as_slice()) {
        return Err(fail(
            "non-finite residual or Jacobian at the starting point".into(),
            0,
            &f,
        ));
    }
    let mut phi = norm2(&f);
    let mut mu = 1e-3;
    let mut it = 0;
    // `|f_new| / |f|^2` of the last full Newton step (none yet)
    let mut k_quad = f64::INFINITY;
    // the factors of the last Newton matrix, for the chord steps
    let mut factors = Factors::<N, W>::new();
    loop {
        if max_abs(&f) < opts.tolerance {
            return Ok(Solved {
                z,
                iterations: it,
                by: Convergence::Residual,
                last: None,
            });
        }
        if it >= opts.max_iterations {
            return Err(fail(
                format!("no convergence within {} iterations", opts.max_iterations),
                it,
                &f,
            ));
        }
        let mut accepted = false;
        let mut step_size = f64::INFINITY;
        if let Some(dz) = solve_keeping(&j, &-f, &mut factors) {
            if all_finite(dz.as_slice()) {
                if max_abs(&dz) < opts.step_tolerance {
                    if max_abs(&f) < opts.stall_tolerance {
                        return Ok(Solved {
                            z,
                            iterations: it,
                            by: Convergence::Step,
                            last: None,
                        });
                    }
                    return Err(fail(
                        "the Newton step vanished with the residual still large (a stall: no solution near here)".into(),
                        it,
                        &f,
                    ));
                }
                // Near the solution, Newton converges quadratically: check
                // the full step with a plain f64 evaluation first, and skip
                // the Jacobian when it lands. "Near" is a residual below
                // 1e-4, or one that the last full step predicts below it
                // (`|f_new| ~ k |f|^2`, `k` from that step).
                let fmax = max_abs(&f);
                if fmax < 1e-4 || k_quad * fmax * fmax < 1e-4 {
                    let zn = z + dz;
                    let (fnew, rows) = eq.value(&zn);
                    let fnmax = max_abs(&fnew);
                    if fnmax < opts.tolerance {
                        return Ok(Solved {
                            z: zn,
                            iterations: it + 1,
                            by: Convergence::Residual,
                            last: rows,
                        });
                    }
                    // Chord steps: when the full step contracted the
                    // residual by 100 or more, the Jacobian here is still
                    // good at `zn` (the chord contracts about as the step
                    // did), so the next steps reuse it and its factors, each
                    // with one f64 evaluation and a substitution instead of
                    // a Jacobian and an elimination; the level trim (W2)
                    // lands with 2 Jacobians instead of 3, the reduced turn
                    // (W3) likewise. Each chord step must contract by
                    // 10 or more, else Newton resumes (with a Jacobian) from
                    // the best point reached.
                    if fnmax <= 1e-2 * fmax {
                        let (mut zc, mut fc, mut fcmax) = (zn, fnew, fnmax);
                        let mut chords = 0;
                        for _ in 0..2 {
                            let Some(dc) = factors.solve(&-fc) else {
                                break;
                            };
                            if !all_finite(dc.as_slice()) {
                                break;
                            }
                            let zt = zc + dc;
                            let (ft, rows) = eq.value(&zt);
                            let ftmax = max_abs(&ft);
                            chords += 1;
                            if ftmax < opts.tolerance {
                                return Ok(Solved {
                                    z: zt,
                                    iterations: it + 1 + chords,
                                    by: Convergence::Residual,
                                    last: rows,
                                });
                            }
                            if !at_most(ftmax, 0.1 * fcmax) {
                                break;
                            }
                            (zc, fc, fcmax) = (zt, ft, ftmax);
                        }
                        let (fz, jz) = eval(&zc);
                        if all_finite(fz.as_slice()) && all_finite(jz.as_slice()) {
                            step_size = max_abs(&(zc - z));
                            k_quad = fcmax / (fmax * fmax);
                            z = zc;
                            f = fz;
                            j = jz;
                            phi = norm2(&f);
                            accepted = true;
                        }
                    }
                }
                let mut a = if accepted { 0.0 } else { 1.0 };
                while a > 1e-3 {
                    let zn = z + dz * a;
                    let (fnew, jnew) = eval(&zn);
                    let pn = norm2(&fnew);
                    if pn <= phi * (1.0 - 1e-4 * a) && all_finite(jnew.as_slice()) {
                        if a == 1.0 {
                            k_quad = max_abs(&fnew) / (fmax * fmax);
                        }
                        z = zn;
                        f = fnew;
                        j = jnew;
                        phi = pn;
                        accepted = true;
                        step_size = a * max_abs(&dz);
                        break;
                    }
                    a *= 0.5;
                }
            }
        }
        if !accepted {
            // Levenberg-Marquardt on 1/2 |f|^2.
            let jt = j.transpose();
            let jtj = jt * j;
            let grad = jt * f;
            for _ in 0..40 {
                let mut h = jtj;
                for i in 0..N {
                    h[(i, i)] += mu * (jtj[(i, i)] + 1e-12);
                }
                if let Some(dz) = solve_linear(h, -grad) {
                    let zn = z + dz;
                    let (fnew, jnew) = eval(&zn);
                    let pn = norm2(&fnew);
                    if pn < phi && all_finite(jnew.as_slice()) {
                        z = zn;
                        f = fnew;
                        j = jnew;
                        phi = pn;
                        accepted = true;
                        step_size = max_abs(&dz);
                        mu = (mu / 3.0).max(1e-12);
                        break;
                    }
                }
                mu *= 4.0;
                if mu > 1e16 {
                    break;
                }
            }
        }
        if !accepted {
            return Err(fail(
                "no step reduces the residual (a local minimum of |F| that is not a solution: no trim near here)".into(),
                it,
                &f,
            ));
        }
        it += 1;
        if step_size < opts.step_tolerance && max_abs(&f) >= opts.tolerance {
            if max_abs(&f) < opts.stall_tolerance {
                return Ok(Solved {
                    z,
                    iterations: it,
                    by: Convergence::Step,
                    last: None,
                });
            }
            return Err(fail(
                "the step vanished with the residual still large (a stall)".into(),
                it,
                &f,
            ));
        }
    }
}
