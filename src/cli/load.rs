//! Loading the nonlinear aircraft files of a command: flightlin's build-up
//! TOML or a JSBSim `.xml`, with the command's JSBSim options
//! (`--jsbsim-root`, `--set`).

use crate::aero::buildup::NonlinearAircraft;
use crate::aero::flight_model::FlightModel;
use crate::error::Result;
use crate::io::aircraft_file::buildup;
use std::path::Path;

thread_local! {
    /// The JSBSim options of the command being run (`--jsbsim-root`,
    /// `--set`), for every load of a JSBSim file it makes.
    static JSBSIM_OPTIONS: std::cell::RefCell<crate::io::jsbsim::Options> =
        std::cell::RefCell::new(crate::io::jsbsim::Options::default());
}

/// Set the JSBSim options for the loads of this thread's command.
pub fn set_jsbsim_options(opts: crate::io::jsbsim::Options) {
    JSBSIM_OPTIONS.with(|o| *o.borrow_mut() = opts);
}

/// The JSBSim options of this thread's command.
pub fn jsbsim_options() -> crate::io::jsbsim::Options {
    JSBSIM_OPTIONS.with(|o| o.borrow().clone())
}

/// `NAME=VALUE` of `--set`: a property name and a finite number.
pub fn parse_set(s: &str) -> std::result::Result<(String, f64), String> {
    let (n, v) = s
        .split_once('=')
        .ok_or_else(|| format!("`{s}` is not PROPERTY=VALUE"))?;
    let n = n.trim();
    if n.is_empty() {
        return Err(format!("`{s}`: empty property name"));
    }
    let x: f64 = v
        .trim()
        .parse()
        .map_err(|_| format!("`{s}`: `{}` is not a number", v.trim()))?;
    if !x.is_finite() {
        return Err(format!("`{s}`: the value must be finite"));
    }
    Ok((n.to_string(), x))
}

/// Load a nonlinear aircraft file: flightlin's build-up TOML, or a JSBSim
/// aircraft (`.xml`, with this command's `--jsbsim-root` and `--set`).
pub fn load_nonlinear(path: &Path) -> Result<NonlinearAircraft<FlightModel>> {
    if crate::io::jsbsim::is_jsbsim_file(path) {
        let opts = JSBSIM_OPTIONS.with(|o| o.borrow().clone());
        return Ok(crate::io::jsbsim::load_with(path, &opts)?.into());
    }
    refuse_jsbsim_options(path)?;
    Ok(buildup::load(path)?.into())
}

/// An error when `--set` or `--jsbsim-root` is given for a file that is
/// not a JSBSim aircraft (they would have no effect).
pub fn refuse_jsbsim_options(path: &Path) -> Result<()> {
    let opts = JSBSIM_OPTIONS.with(|o| o.borrow().clone());
    let field = if !opts.set.is_empty() {
        "--set"
    } else if opts.root.is_some() {
        "--jsbsim-root"
    } else {
        return Ok(());
    };
    Err(crate::error::Error::InvalidParameter {
        field: field.into(),
        reason: format!(
            "applies to a JSBSim aircraft (.xml); {} is not one",
            path.display()
        ),
    })
}
