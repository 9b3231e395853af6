//! The grid of a sweep: a closed [`Range`] of speeds or altitudes, and what
//! a grid point gives ([`PointResult`], [`SweepPoint`]).

use crate::analysis::trim::TrimPoint;
use crate::error::{Error, Result};

/// A closed range `start:stop:count` (both ends included).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// First value.
    pub start: f64,
    /// Last value.
    pub stop: f64,
    /// Number of values (>= 1; 1 means just `start`, which must equal `stop`).
    pub count: usize,
}

impl Range {
    /// Parse `start:stop:count` (or a single value); `name` names the option
    /// in errors. The range must be finite, not inverted (`start <= stop`) and
    /// not empty (`count >= 1`).
    pub fn parse(name: &str, s: &str) -> Result<Range> {
        let bad = |reason: String| Error::InvalidParameter {
            field: name.to_string(),
            reason,
        };
        let parts: Vec<&str> = s.split(':').collect();
        let num = |t: &str| -> Result<f64> {
            let v: f64 = t
                .trim()
                .parse()
                .map_err(|_| bad(format!("`{t}` is not a number (expected start:stop:count)")))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(bad(format!("`{t}` is not finite")))
            }
        };
        let r = match parts.as_slice() {
            [one] => {
                let v = num(one)?;
                Range {
                    start: v,
                    stop: v,
                    count: 1,
                }
            }
            [a, b, c] => {
                let count: usize = c.trim().parse().map_err(|_| {
                    bad(format!(
                        "count `{c}` is not a whole number (expected start:stop:count)"
                    ))
                })?;
                Range {
                    start: num(a)?,
                    stop: num(b)?,
                    count,
                }
            }
            _ => {
                return Err(bad(format!(
                    "`{s}`: expected start:stop:count or a single value"
                )))
            }
        };
        r.validate(name)?;
        Ok(r)
    }

    /// Check the range; `name` names it in errors.
    pub fn validate(&self, name: &str) -> Result<()> {
        let bad = |reason: String| Error::InvalidParameter {
            field: name.to_string(),
            reason,
        };
        if self.count == 0 {
            return Err(bad("empty range: count must be at least 1".into()));
        }
        if self.start > self.stop {
            return Err(bad(format!(
                "inverted range: start {} > stop {}",
                self.start, self.stop
            )));
        }
        if self.count == 1 && self.start != self.stop {
            return Err(bad("a count of 1 needs start = stop".into()));
        }
        Ok(())
    }

    /// The `i`-th value (`start + i (stop - start) / (count - 1)`).
    pub fn value(&self, i: usize) -> f64 {
        if self.count <= 1 {
            self.start
        } else if i + 1 == self.count {
            self.stop
        } else {
            self.start + (self.stop - self.start) * i as f64 / (self.count - 1) as f64
        }
    }
}

/// What a grid point gives: the trim, and the eigenvalues of the two 4x4
/// blocks of `A`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointResult {
    /// Angle of attack (rad).
    pub alpha: f64,
    /// Pitch angle (rad).
    pub theta: f64,
    /// Throttle (0..1).
    pub dt: f64,
    /// Elevator (rad).
    pub de: f64,
    /// Newton iterations.
    pub iterations: usize,
    /// Largest scaled residual.
    pub max_residual: f64,
    /// Eigenvalues `(re, im)` (1/s) of the `(U, W, q, theta)` block, sorted
    /// by real part then imaginary part, pairs exact conjugates.
    pub longitudinal: [(f64, f64); 4],
    /// Eigenvalues of the `(V, p, r, phi)` block.
    pub lateral: [(f64, f64); 4],
    /// The trimmed point (the next start of the chain).
    pub point: TrimPoint,
}

/// One grid point: its condition and its result or the reason it failed.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    /// Airspeed (m/s).
    pub speed: f64,
    /// Altitude (m).
    pub altitude: f64,
    /// The result, or the error message.
    pub result: std::result::Result<PointResult, String>,
}
