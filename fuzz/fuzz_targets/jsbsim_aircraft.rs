//! Fuzz the JSBSim aircraft loader (`flightlin::io::jsbsim::load`): the
//! bytes are written to a `.xml` file in a private folder (with the engine
//! and thruster files the seeds include) and loaded. The loader must not
//! panic and must refuse with an `Error::File`; an accepted aircraft must
//! be finite and physical, and its actions at one plain state evaluate
//! without a panic (finite for a tame model) and linearize without a
//! panic. The contract is `fuzz/common/jsbsim.rs`, which
//! `tests/all/loader_bytes.rs` replays the seeds through.
#![no_main]

#[path = "../common/jsbsim.rs"]
mod jsbsim;

use libfuzzer_sys::fuzz_target;
use std::path::PathBuf;
use std::sync::OnceLock;

/// The file the bytes go to, in a folder of this process.
fn file() -> &'static PathBuf {
    static FILE: OnceLock<PathBuf> = OnceLock::new();
    FILE.get_or_init(|| {
        let dir =
            std::env::temp_dir().join(format!("flightlin-fuzz-jsbsim-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("a temporary folder");
        jsbsim::prepare_dir(&dir);
        dir.join("fuzz.xml")
    })
}

fuzz_target!(|data: &[u8]| {
    let path = file();
    std::fs::write(path, data).expect("write the input");
    let _ = jsbsim::check_file(path);
});
