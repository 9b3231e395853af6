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
pub mod jsbsim;
pub mod plot;
pub mod report;
pub mod symbolic;
pub mod verify;

use crate::error::{Error, Result};
use std::path::Path;

/// Write `bytes` to `path` through a temporary file beside it (created new,
/// named by the process and a counter, synced), renamed over it: a failed or
/// interrupted write leaves the old file (or none), never half a file, and
/// the temporary file is removed. [`Error::File`] naming the path on
/// failure; `what` names the file in the message ("cannot write the
/// {what}: ...").
pub fn write_atomically(path: &Path, bytes: &[u8], what: &str) -> Result<()> {
    use std::io::Write;
    use std::sync::atomic::{AtomicUsize, Ordering};
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let err = |reason: String| Error::File {
        path: path.display().to_string(),
        reason,
    };
    let name = path
        .file_name()
        .ok_or_else(|| err(format!("the {what} path has no file name")))?;
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let tmp = dir.join(format!(
        ".{}.{}-{}.tmp",
        name.to_string_lossy(),
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    let write = || -> std::io::Result<()> {
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        drop(f);
        std::fs::rename(&tmp, path)
    };
    write().map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        err(format!("cannot write the {what}: {e}"))
    })
}
