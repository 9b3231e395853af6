//! The input/output layer: files in, files and text out.
//!
//! What lives here: aircraft files of both kinds, derivative and build-up
//! ([`aircraft_file`]), lossless exports of state-space models ([`export`]),
//! the reports of `flightlin linearize` ([`report`]), plots ([`plot`]) and
//! the check of a hand linearization against the exact one ([`verify`]).
//!
//! May use: [`crate::model`], [`crate::aero`] and [`crate::analysis`] (and
//! [`crate::error`], [`crate::text`]); never [`crate::cli`].

pub mod aircraft_file;
pub mod export;
pub mod plot;
pub mod report;
pub mod symbolic;
pub mod verify;

use crate::error::{Error, Result};
use std::path::Path;

/// Write `bytes` to `path` through a temporary file beside it, renamed over
/// it: a failed or interrupted write leaves the old file (or none), never
/// half a file. [`Error::File`] naming the path on failure.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let written = std::fs::write(&tmp, bytes).and_then(|_| std::fs::rename(&tmp, path));
    written.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::File {
            path: path.display().to_string(),
            reason: format!("cannot write the file: {e}"),
        }
    })
}
