//! The crate's one error type.

use thiserror::Error;

/// Every way a flightlin call can fail. Model functions themselves are pure
/// and infallible; errors arise where files are read, matrices inverted,
/// Euler angles inverted or equations solved.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// The 3-2-1 Euler kinematics (2.3) cannot be inverted: `|cos theta| <
    /// 1e-8`, the gimbal-lock attitude `theta = +-90 deg`.
    #[error("Euler-angle singularity: theta = {} rad has |cos(theta)| = {cos_theta:e} < 1e-8, so S321^-1 (2.3) does not exist; pick a reference with theta away from +-90 deg", crate::text::compact(*.theta))]
    EulerSingularity {
        /// Pitch angle theta (rad) at which the inverse was asked for.
        theta: f64,
        /// `|cos theta|` there.
        cos_theta: f64,
    },
    /// The generalized mass matrix `M = dF/dx'` of the linearization is
    /// singular or too ill-conditioned to give `A = -M^-1 K`.
    #[error("singular M = dF/dx': {condition} (1-norm condition number {cond:e})")]
    SingularMass {
        /// Which physical condition makes it singular.
        condition: String,
        /// The 1-norm condition number estimate (inf where no inverse exists).
        cond: f64,
    },
    /// A non-physical or invalid model parameter.
    #[error("invalid parameter `{field}`: {reason}")]
    InvalidParameter {
        /// The name of the offending field, as in the aircraft file.
        field: String,
        /// Why it is rejected.
        reason: String,
    },
    /// An aircraft or hand-matrix file that cannot be used.
    #[error("{path}: {reason}")]
    File {
        /// The file's path.
        path: String,
        /// What is wrong, naming the key (and line) where known.
        reason: String,
    },
    /// A Newton/Levenberg-Marquardt solve that did not converge.
    #[error("trim did not converge: {reason}; after {iterations} iterations the largest scaled residual was {residual:e} ({worst_equation})")]
    TrimNotConverged {
        /// Why it stopped.
        reason: String,
        /// Iterations made.
        iterations: usize,
        /// The largest scaled residual reached (m/s^2 or rad/s^2).
        residual: f64,
        /// The equation with that residual.
        worst_equation: String,
    },
    /// A verification found entries of a hand linearization that differ from
    /// the exact one; `report` lists them.
    #[error("hand linearization differs from the exact one:\n{report}")]
    Mismatch {
        /// The verification report.
        report: String,
    },
    /// A long computation stopped by an interrupt (SIGINT, Ctrl-C) before
    /// it finished; what it was writing was removed.
    #[error("interrupted (SIGINT): {what}")]
    Interrupted {
        /// What was stopped and what became of its output.
        what: String,
    },
    /// A value outside the range where a model is defined. The message
    /// writes the value compactly and losslessly ([`crate::text::compact`]:
    /// `1e308`, not 309 digits); `reason` says which bound it violates.
    #[error("`{field}` = {} is out of range: {reason}", crate::text::compact(*.value))]
    OutOfRange {
        /// The quantity.
        field: String,
        /// Its value.
        value: f64,
        /// The admissible range.
        reason: String,
    },
}

/// `Result` with the crate's [`enum@Error`].
pub type Result<T> = std::result::Result<T, Error>;
