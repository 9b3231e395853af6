//! JSBSim aircraft files (`aircraft/NAME/NAME.xml`) read into a
//! [`NonlinearAircraft`] whose model is a [`JsbsimModel`]: metrics, mass
//! balance, aerodynamics, flight controls and systems as static maps, and
//! propulsion. How the import maps JSBSim's model onto the chapter's, and
//! what is and is not modelled: `docs/jsbsim.md`.
//!
//! Includes (`file=` on systems, flight control, engines, thrusters and
//! aerodynamics) are looked for in JSBSim's order: the aircraft's folder,
//! its `Systems/` (or `Engines/`), then the JSBSim root's `systems/` (or
//! `engine/`). The root is [`Options::root`], or found from the file's
//! place in the tree (`ROOT/aircraft/NAME/NAME.xml`).
//!
//! Every error is an [`Error::File`] naming the file, the line and the
//! element: malformed XML, an unsupported element, a missing include, a
//! property that nothing defines, a table whose breakpoints are not
//! increasing, an unknown unit.

mod build;
mod fcs;
mod function;
mod mass;
mod propulsion;
mod resolve;
mod xml;

pub use build::Options;
pub use function::canonical;

use crate::aero::buildup::NonlinearAircraft;
use crate::aero::jsbsim::JsbsimModel;
use crate::error::{Error, Result};
use std::path::Path;

/// True when the path names a JSBSim file: an `.xml` extension (any case).
pub fn is_jsbsim_file(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("xml"))
}

/// Load a JSBSim aircraft with the default options (JSBSim's defaults for
/// every configuration property, the root found from the file's place).
pub fn load(path: impl AsRef<Path>) -> Result<NonlinearAircraft<JsbsimModel>> {
    load_with(path, &Options::default())
}

/// Load a JSBSim aircraft with `opts` (root, properties held).
pub fn load_with(path: impl AsRef<Path>, opts: &Options) -> Result<NonlinearAircraft<JsbsimModel>> {
    let path = path.as_ref();
    if !path.exists() {
        return Err(Error::File {
            path: path.display().to_string(),
            reason: "no such file".into(),
        });
    }
    build::build(path, opts)
}
