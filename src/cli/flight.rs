//! The `trim`, `sweep` and `derivatives` subcommands, for nonlinear
//! (coefficient build-up) aircraft files such as `aircraft/trainer.toml`.
//! Every option is in SI units and radians.

use crate::aero::buildup::NonlinearAircraft;
use crate::aero::flight_model::FlightModel;
use crate::analysis::chapter::{
    decouples, max_coupling, project_lateral, project_longitudinal, ChapterScaling, LAT_ROWS,
    LON_ROWS,
};
use crate::analysis::eigen::eigenvalues;
use crate::analysis::extract::derivative_aircraft;
use crate::analysis::sweep::{csv_header, csv_row, json_row, sweep, Range};
use crate::analysis::trim::{trim, trim_in, FlightCondition, TrimOptions, TrimResult};
use crate::error::{Error, Result};
use crate::io::report::NamedSystem;
use crate::model::atmosphere::FixedDensity;
use crate::model::equations::{row, state};
use crate::text;
use clap::Args;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// The flight condition of `trim`, `derivatives` and `linearize` on a
/// nonlinear aircraft: straight and level unless one manoeuvre is given.
#[derive(Debug, Args, Clone)]
pub struct FlightArgs {
    /// Airspeed (m/s); required for a nonlinear aircraft.
    #[arg(long, allow_negative_numbers = true)]
    pub speed: Option<f64>,
    /// Altitude (m), 0 to 20000 (ISA).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub altitude: f64,
    /// Flight-path angle (rad), positive climbing.
    #[arg(long, allow_negative_numbers = true)]
    pub gamma: Option<f64>,
    /// Coordinated level turn at this turn rate psi' (rad/s).
    #[arg(long, allow_negative_numbers = true)]
    pub turn_rate: Option<f64>,
    /// Coordinated level turn at this bank angle (rad).
    #[arg(long, allow_negative_numbers = true)]
    pub bank: Option<f64>,
    /// Coordinated level turn at this load factor.
    #[arg(long, allow_negative_numbers = true)]
    pub load_factor: Option<f64>,
    /// Pull-up (n > 1) or push-over (n < 1) at this load factor: a
    /// frozen-time reference with q0 != 0.
    #[arg(long, allow_negative_numbers = true)]
    pub pull_up: Option<f64>,
    /// Steady-heading sideslip at this beta (rad).
    #[arg(long, allow_negative_numbers = true)]
    pub sideslip: Option<f64>,
    /// In a turn, coordinate by zero sideslip instead of zero lateral force.
    #[arg(long)]
    pub zero_sideslip: bool,
    /// Linearize the 12-state model (the 9 states plus north, east, down
    /// position, density following altitude: the height mode appears); for
    /// `linearize`, `modes` and `plot poles` only (elsewhere a usage error).
    #[arg(long)]
    pub twelve_state: bool,
    /// A fixed air density (kg/m^3) instead of the ISA density of
    /// --altitude, for `trim` and `linearize` of a nonlinear aircraft (the
    /// model's air data then have no altitude or speed of sound).
    #[arg(long, allow_negative_numbers = true)]
    pub density: Option<f64>,
}

impl FlightArgs {
    /// The fixed density of `--density`, validated
    /// ([`FixedDensity::new`]; the error names `--density`), or `None` for
    /// the ISA.
    pub fn fixed_density(&self) -> Result<Option<FixedDensity>> {
        self.density
            .map(|rho| {
                FixedDensity::new(rho).map_err(|e| match e {
                    Error::OutOfRange { value, reason, .. } => Error::OutOfRange {
                        field: "--density".into(),
                        value,
                        reason,
                    },
                    e => e,
                })
            })
            .transpose()
    }

    /// `--density` refused by a command that keeps the ISA.
    pub fn refuse_density(&self, command: &str) -> Result<()> {
        match self.density {
            Some(_) => Err(Error::InvalidParameter {
                field: "--density".into(),
                reason: format!("`{command}` uses the ISA density of --altitude; a fixed density is for `trim` and `linearize` (9-state)"),
            }),
            None => Ok(()),
        }
    }

    /// The flight condition; more than one manoeuvre is an error naming them.
    pub fn condition(&self) -> Result<FlightCondition> {
        if self.twelve_state {
            // the 12-state model has the density follow the altitude
            self.refuse_density("--twelve-state")?;
        }
        let given: Vec<&str> = [
            ("--turn-rate", self.turn_rate.is_some()),
            ("--bank", self.bank.is_some()),
            ("--load-factor", self.load_factor.is_some()),
            ("--pull-up", self.pull_up.is_some()),
            ("--sideslip", self.sideslip.is_some()),
        ]
        .iter()
        .filter(|x| x.1)
        .map(|x| x.0)
        .collect();
        if given.len() > 1 {
            return Err(Error::InvalidParameter {
                field: given.join(", "),
                reason: "give at most one manoeuvre".into(),
            });
        }
        let v = self.speed.ok_or_else(|| Error::InvalidParameter {
            field: "--speed".into(),
            reason: "a nonlinear aircraft is trimmed at a flight condition: give --speed (m/s) and --altitude (m)".into(),
        })?;
        let h = self.altitude;
        let mut c = if let Some(r) = self.turn_rate {
            FlightCondition::turn_rate(v, h, r)
        } else if let Some(p) = self.bank {
            FlightCondition::bank(v, h, p)
        } else if let Some(n) = self.load_factor {
            FlightCondition::load_factor(v, h, n)
        } else if let Some(n) = self.pull_up {
            FlightCondition::pull_up(v, h, n)
        } else if let Some(b) = self.sideslip {
            FlightCondition::sideslip(v, h, b)
        } else {
            FlightCondition::level(v, h)
        };
        if let Some(g) = self.gamma {
            if !given.is_empty() {
                return Err(Error::InvalidParameter {
                    field: "--gamma".into(),
                    reason: format!(
                        "a flight-path angle goes with straight flight only, not with {}",
                        given[0]
                    ),
                });
            }
            c = c.with_gamma(g);
        }
        if self.zero_sideslip {
            c = c.with_zero_sideslip();
        }
        c.validate().map_err(|e| match e {
            // name the option, not the field of the condition
            Error::OutOfRange {
                field,
                value,
                reason,
            } => {
                let option = match field.as_str() {
                    "airspeed" => "--speed",
                    "altitude" => "--altitude",
                    "gamma" => "--gamma",
                    "turn_rate" => "--turn-rate",
                    "bank" => "--bank",
                    "beta" => "--sideslip",
                    "load_factor" if self.pull_up.is_some() => "--pull-up",
                    "load_factor" => "--load-factor",
                    _ => "",
                };
                let reason = format!("{}{reason}", bound_violated(&field, value));
                if option.is_empty() {
                    Error::OutOfRange {
                        field,
                        value,
                        reason,
                    }
                } else {
                    Error::OutOfRange {
                        field: format!("{option} ({field})"),
                        value,
                        reason,
                    }
                }
            }
            e => e,
        })?;
        Ok(c)
    }
}

/// Which bound of [`FlightCondition::validate`] a refused altitude
/// violates, as the head of the message (`"not finite; "`, `"too high: at
/// most ... ; "`, `"too low: at least ...; "`), empty otherwise (the
/// condition's own reasons name the bound of the other fields).
fn bound_violated(field: &str, value: f64) -> String {
    use crate::model::atmosphere::{MAX_ALTITUDE, MIN_ALTITUDE};
    if !value.is_finite() {
        return "not finite; ".into();
    }
    match field {
        "altitude" if value < MIN_ALTITUDE => {
            format!("too low: at least {} m; ", text::compact(MIN_ALTITUDE))
        }
        "altitude" if value > MAX_ALTITUDE => {
            format!("too high: at most {} m; ", text::compact(MAX_ALTITUDE))
        }
        _ => String::new(),
    }
}

/// True when any flight-condition option was given (for a derivative
/// aircraft, whose reference is in the file, they are refused).
impl FlightArgs {
    /// Whether any option of the flight condition was given.
    pub fn any(&self) -> bool {
        self.speed.is_some()
            || self.altitude != 0.0
            || self.gamma.is_some()
            || self.turn_rate.is_some()
            || self.bank.is_some()
            || self.load_factor.is_some()
            || self.pull_up.is_some()
            || self.sideslip.is_some()
            || self.zero_sideslip
            || self.twelve_state
            || self.density.is_some()
    }
}

/// True when the file is a nonlinear (build-up) aircraft: a TOML file with
/// an `[aero]` table (a derivative aircraft has `[derivatives]`). A file
/// that is not valid TOML counts as nonlinear when a line opens an `[aero`
/// table and none `[derivatives]`, so that the build-up reader reports its
/// syntax error (with the line) rather than the derivative reader.
pub fn is_nonlinear_file(path: &Path) -> bool {
    if crate::io::jsbsim::is_jsbsim_file(path) {
        return true;
    }
    let Ok(text) = std::fs::read_to_string(path) else {
        return false;
    };
    match text.parse::<toml::Table>() {
        Ok(t) => t.contains_key("aero") && !t.contains_key("derivatives"),
        Err(_) => {
            let opens = |name: &str| {
                text.lines().any(|l| {
                    l.trim_start().trim_start_matches('[').starts_with(name)
                        && l.trim_start().starts_with('[')
                })
            };
            opens("aero") && !opens("derivatives")
        }
    }
}

pub use super::load::{jsbsim_options, load_nonlinear, parse_set, set_jsbsim_options};

/// A short description of a flight condition, e.g. `coordinated level turn,
/// turn rate 0.1 rad/s, V = 60 m/s, h = 1000 m`.
pub fn describe(c: &Option<FlightCondition>) -> String {
    use crate::analysis::trim::{Coordination, Maneuver, TurnSpec};
    let Some(c) = c else {
        return "general trim".into();
    };
    let what = match c.maneuver {
        Maneuver::Straight if c.gamma == 0.0 => "straight and level".to_string(),
        Maneuver::Straight => format!("straight, gamma = {} rad", c.gamma),
        Maneuver::Turn { spec, coordination } => {
            let s = match spec {
                TurnSpec::TurnRate(r) => format!("turn rate {r} rad/s"),
                TurnSpec::Bank(p) => format!("bank {p} rad"),
                TurnSpec::LoadFactor(n) => format!("load factor {n}"),
            };
            let k = match coordination {
                Coordination::ZeroLateralForce => "zero lateral force",
                Coordination::ZeroSideslip => "zero sideslip",
            };
            format!("coordinated level turn ({k}), {s}")
        }
        Maneuver::PullUp { load_factor } => {
            format!("pull-up at load factor {load_factor} (frozen-time)")
        }
        Maneuver::Sideslip { beta } => format!("steady-heading sideslip, beta = {beta} rad"),
    };
    format!("{what}, V = {} m/s, h = {} m", c.airspeed, c.altitude)
}

/// [`describe`] for the text views: the numbers by [`text::human`], angles
/// in degrees beside radians (e.g. `coordinated level turn (zero lateral
/// force), bank 30 deg (0.523599 rad), V = 60 m/s, h = 1000 m`). The JSON
/// keeps [`describe`], whose numbers are lossless.
pub fn describe_human(c: &Option<FlightCondition>) -> String {
    use crate::analysis::trim::{Coordination, Maneuver, TurnSpec};
    use crate::text::{human, human_angle};
    let Some(c) = c else {
        return "general trim".into();
    };
    let what = match c.maneuver {
        Maneuver::Straight if c.gamma == 0.0 => "straight and level".to_string(),
        Maneuver::Straight => format!("straight, gamma = {}", human_angle(c.gamma)),
        Maneuver::Turn { spec, coordination } => {
            let s = match spec {
                TurnSpec::TurnRate(r) => format!(
                    "turn rate {} deg/s ({} rad/s)",
                    human(r.to_degrees()),
                    human(r)
                ),
                TurnSpec::Bank(p) => format!("bank {}", human_angle(p)),
                TurnSpec::LoadFactor(n) => format!("load factor {} (1, in g)", human(n)),
            };
            let k = match coordination {
                Coordination::ZeroLateralForce => "zero lateral force",
                Coordination::ZeroSideslip => "zero sideslip",
            };
            format!("coordinated level turn ({k}), {s}")
        }
        Maneuver::PullUp { load_factor } => {
            format!(
                "pull-up at load factor {} (1, in g; frozen-time)",
                human(load_factor)
            )
        }
        Maneuver::Sideslip { beta } => {
            format!("steady-heading sideslip, beta = {}", human_angle(beta))
        }
    };
    format!(
        "{what}, V = {} m/s, h = {} m",
        human(c.airspeed),
        human(c.altitude)
    )
}

/// The airspeed of a condition checked against the model
/// ([`crate::aero::buildup::ModelChecks::check_airspeed`]: the build-up has no
/// derivatives at zero airspeed), the error naming `--speed`.
pub fn check_speed(ac: &NonlinearAircraft<FlightModel>, cond: &FlightCondition) -> Result<()> {
    use crate::aero::buildup::ModelChecks;
    ac.aero.check_airspeed(cond.airspeed).map_err(|e| match e {
        Error::OutOfRange {
            field,
            value,
            reason,
        } => Error::OutOfRange {
            field: format!("--speed ({field})"),
            value,
            reason,
        },
        e => e,
    })
}

/// The trim in the ISA, or at a fixed density when one is given.
fn trim_at(
    ac: &NonlinearAircraft<FlightModel>,
    cond: &FlightCondition,
    density: Option<FixedDensity>,
) -> Result<TrimResult> {
    match density {
        Some(d) => trim_in(ac, cond, &TrimOptions::default(), &d),
        None => trim(ac, cond, &TrimOptions::default()),
    }
}

/// Trim and the text or JSON of the result.
pub fn trim_output(
    ac: &NonlinearAircraft<FlightModel>,
    cond: &FlightCondition,
    density: Option<FixedDensity>,
    json: bool,
) -> Result<String> {
    check_speed(ac, cond)?;
    let t = trim_at(ac, cond, density)?;
    Ok(if json {
        format!("{}\n", trim_json(ac, &t))
    } else {
        trim_text(ac, &t)
    })
}

/// `{"aircraft", "condition", "state": {...}, "controls": {...}, "residual",
/// "iterations", ...}` of a trim.
pub fn trim_json(ac: &NonlinearAircraft<FlightModel>, t: &TrimResult) -> serde_json::Value {
    let mut st = serde_json::Map::new();
    for (i, n) in state::NAMES.iter().enumerate() {
        st.insert((*n).into(), serde_json::json!(t.state[i]));
    }
    st.insert("alpha".into(), serde_json::json!(t.alpha));
    st.insert("beta".into(), serde_json::json!(t.beta));
    st.insert("airspeed".into(), serde_json::json!(t.airspeed));
    let mut ct = serde_json::Map::new();
    for (i, n) in ac.aero.input_names().iter().enumerate() {
        ct.insert((*n).into(), serde_json::json!(t.controls[i]));
    }
    let mut res = serde_json::Map::new();
    for (n, _, v) in t.residual.iter() {
        res.insert(n.into(), serde_json::json!(v));
    }
    let r = &t.reference;
    serde_json::json!({
        "aircraft": ac.name,
        "condition": describe(&t.condition),
        "state": st,
        "controls": ct,
        "residual": res,
        "iterations": t.iterations,
        "max_residual": t.max_residual,
        "controls_at_limit": (0..4)
            .filter(|&i| t.at_limit[i])
            .map(|i| ac.aero.input_names()[i])
            .collect::<Vec<_>>(),
        "steady": t.steady,
        "reference": {"V0": r.speed, "U0": r.u0, "V0_side": r.v0, "W0": r.w0, "q0": r.q0, "theta0": r.theta0},
        "one_sided": t.one_sided,
        "altitude": t.altitude,
        "rho": t.rho,
        "notes": ac.aero.notes(),
    })
}

/// A readable trim report, numbers for people ([`text::human`]: 6
/// significant digits, fixed-point from 1e-4 to below 1e6), angles in
/// degrees beside radians, a unit on every value. `--format json` gives
/// the lossless numbers.
pub fn trim_text(ac: &NonlinearAircraft<FlightModel>, t: &TrimResult) -> String {
    use crate::text::{human, human_angle};
    let mut s = String::new();
    let _ = writeln!(s, "Aircraft: {}", ac.name);
    let _ = writeln!(s, "Condition: {}", describe_human(&t.condition));
    let _ = writeln!(
        s,
        "Altitude {} m, rho = {} kg/m^3",
        human(t.altitude),
        human(t.rho)
    );
    if !t.steady {
        let _ = writeln!(
            s,
            "NOTE: frozen-time reference (theta' = {} rad/s != 0): an instantaneous trim, not an equilibrium",
            human(t.xdot[state::THETA])
        );
    }
    // an angle in degrees beside radians, any other value with its unit
    let value = |x: f64, unit: &str| {
        if unit == "rad" {
            human_angle(x)
        } else {
            format!("{} {unit}", human(x))
        }
    };
    let _ = writeln!(s, "\nState:");
    for (i, n) in state::NAMES.iter().enumerate() {
        let _ = writeln!(s, "  {n:<6} = {}", value(t.state[i], state::UNITS[i]));
    }
    let _ = writeln!(s, "  alpha  = {}", human_angle(t.alpha));
    let _ = writeln!(s, "  beta   = {}", human_angle(t.beta));
    let _ = writeln!(s, "  Va     = {} m/s (airspeed)", human(t.airspeed));
    let _ = writeln!(s, "Controls:");
    let units = ac.aero.input_units();
    for (i, n) in ac.aero.input_names().iter().enumerate() {
        let lim = if t.at_limit[i] { "  AT LIMIT" } else { "" };
        let _ = writeln!(s, "  {n:<6} = {}{lim}", value(t.controls[i], units[i]));
    }
    for n in ac.aero.notes() {
        let _ = writeln!(s, "Note: {n}");
    }
    let _ = writeln!(s, "Residuals (scaled):");
    for (n, u, v) in t.residual.iter() {
        let _ = writeln!(s, "  {n:<14} {:>12} {u}", human(v));
    }
    let _ = writeln!(
        s,
        "Converged in {} iterations ({:?}), largest residual {} (scaled: m/s^2, rad/s^2, rad/s, m/s)",
        t.iterations,
        t.converged_by,
        human(t.max_residual)
    );
    let r = &t.reference;
    let _ = writeln!(
        s,
        "Chapter reference: V0 = {} m/s, U0 = {} m/s, W0 = {} m/s, q0 = {} rad/s, theta0 = {}",
        human(r.speed),
        human(r.u0),
        human(r.w0),
        human(r.q0),
        human_angle(r.theta0)
    );
    for n in &t.one_sided {
        let _ = writeln!(s, "one-sided derivative: {n}");
    }
    s
}

/// Trim then linearize: the full 9-state A, B and, when the trim decouples,
/// the chapter's longitudinal and lateral forms (exact, projected); when it
/// does not, the size of the coupling.
pub fn linearize_at_trim(
    ac: &NonlinearAircraft<FlightModel>,
    cond: &FlightCondition,
    density: Option<FixedDensity>,
    json: bool,
) -> Result<String> {
    check_speed(ac, cond)?;
    let t = trim_at(ac, cond, density)?;
    let mut lin = t.linearize(ac)?;
    // the model's own input names (JSBSim's commands for a JSBSim file)
    lin.inputs = ac.aero.input_names();
    let da = derivative_aircraft(ac, &t)?;
    let sc = ChapterScaling::of(&da);
    let dec = decouples(&lin, &sc);
    if json {
        let mut v = serde_json::json!({
            "aircraft": ac.name,
            "trim": trim_json(ac, &t),
            "full": NamedSystem::new(&lin, row::NAMES).to_json(),
            "max_coupling": max_coupling(&lin, &sc),
        });
        if dec {
            let lon = project_longitudinal(&lin, &sc)?;
            let lat = project_lateral(&lin, &sc)?;
            v["longitudinal"] = NamedSystem::new(&lon, LON_ROWS.map(|i| row::NAMES[i])).to_json();
            v["lateral"] = NamedSystem::new(&lat, LAT_ROWS.map(|i| row::NAMES[i])).to_json();
        }
        return Ok(format!("{v}\n"));
    }
    // text: the trim, then the derivative aircraft's report (the same A, B)
    let mut s = trim_text(ac, &t);
    let _ = writeln!(
        s,
        "\nLinearization at the trim (the derivative aircraft extracted at the trim has exactly these M, K, U):"
    );
    let names = ac.aero.input_names();
    if names != crate::model::equations::input::NAMES {
        let cols: Vec<String> = crate::model::equations::input::NAMES
            .iter()
            .zip(names.iter().zip(ac.aero.input_units()))
            .map(|(c, (n, u))| format!("{c} = {n} ({u})"))
            .collect();
        let _ = writeln!(s, "Input columns: {}", cols.join(", "));
    }
    if !dec {
        let _ = writeln!(
            s,
            "The trim does NOT decouple: the largest longitudinal-lateral coupling entry (chapter scaling) is {} (1).",
            text::human(max_coupling(&lin, &sc))
        );
        let mut ent = crate::analysis::chapter::coupling_entries(&lin, &sc);
        ent.sort_by(|a, b| b.value.abs().total_cmp(&a.value.abs()));
        for e in ent
            .iter()
            .take(8)
            .filter(|e| e.value.abs() >= crate::analysis::chapter::DECOUPLING_TOLERANCE)
        {
            let _ = writeln!(
                s,
                "  {}[{}][{}] = {} (1, scaled)",
                e.matrix,
                e.row,
                e.col,
                text::human(e.value)
            );
        }
    }
    let rep = crate::io::report::linearize_report(&da)?;
    s.push_str(&rep.to_text());
    Ok(s)
}

/// Trim, then linearize the 12-state model ([`crate::analysis::position`]): the full
/// A, B with state names and the eigenvalues (the height mode among them).
pub fn linearize12_at_trim(
    ac: &NonlinearAircraft<FlightModel>,
    cond: &FlightCondition,
    json: bool,
) -> Result<String> {
    use crate::analysis::position::{linearize12, state12, NAMES_12};
    check_speed(ac, cond)?;
    let t = trim(ac, cond, &TrimOptions::default())?;
    let mut l = linearize12(ac, &state12(&t.state, 0.0, 0.0, t.altitude), &t.controls)?;
    l.inputs = ac.aero.input_names();
    let ev = eigenvalues(&l.a);
    if json {
        let v = serde_json::json!({
            "aircraft": ac.name,
            "trim": trim_json(ac, &t),
            "full": NamedSystem::new(&l, NAV_ROWS).to_json(),
        });
        return Ok(format!("{v}\n"));
    }
    let mut s = trim_text(ac, &t);
    let _ = writeln!(
        s,
        "\n12-state linearization (states {}):",
        NAMES_12.join(" ")
    );
    let _ = writeln!(
        s,
        "A (entry [i][j] in the unit of state i per s per unit of state j; m/s, rad/s, rad, m):"
    );
    for (i, name) in NAMES_12.iter().enumerate() {
        let r: Vec<String> = (0..12)
            .map(|j| format!("{:>10}", crate::io::report::short_number(l.a[(i, j)])))
            .collect();
        let _ = writeln!(s, "  {name:<6}{}", r.join(" "));
    }
    let _ = writeln!(s, "eigenvalues (1/s):");
    for e in &ev {
        let im = if e.1 < 0.0 {
            format!("- {}", text::human(-e.1))
        } else {
            format!("+ {}", text::human(e.1))
        };
        let _ = writeln!(s, "  {:>12} {im}i", text::human(e.0));
    }
    let _ = writeln!(
        s,
        "(north and east are exact zeros, like the heading; the height mode is the extra slow real root)"
    );
    Ok(s)
}

/// Equation names of the 12-state model: those of (2.36) and the three
/// navigation rows `p_NED' - R^T v`.
pub const NAV_ROWS: [&str; 12] = [
    "X",
    "Y",
    "Z",
    "L",
    "M",
    "N",
    "kin_p",
    "kin_q",
    "kin_r",
    "nav_north",
    "nav_east",
    "nav_down",
];

/// Arguments of `flightlin sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Nonlinear aircraft file (e.g. aircraft/trainer.toml).
    pub file: PathBuf,
    /// Airspeeds `start:stop:count` (m/s), both ends included.
    #[arg(long, allow_hyphen_values = true)]
    pub speed: String,
    /// Altitudes `start:stop:count` (m).
    #[arg(long, allow_hyphen_values = true)]
    pub altitude: String,
    /// Output file (.csv or .json, JSON Lines); standard output when omitted.
    /// Written to a temporary file and renamed, so an interrupted sweep
    /// leaves the complete file or none.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Trim every point from the cold start instead of warm chains.
    #[arg(long)]
    pub cold: bool,
}

/// The SIGINT (Ctrl-C) handling of a sweep that writes a file: a first
/// interrupt during the sweep makes it stop at the next finished chunk of
/// rows and remove its temporary file ([`Error::Interrupted`]); a second
/// one, or one outside a sweep, removes the temporary file at once and
/// exits with status 130.
mod interrupt {
    use std::path::PathBuf;
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::{Mutex, OnceLock};

    /// An interrupt arrived during the current sweep.
    static INTERRUPTED: AtomicBool = AtomicBool::new(false);
    /// A sweep is writing its temporary file.
    static ACTIVE: AtomicBool = AtomicBool::new(false);
    /// The temporary file being written.
    static TEMP: Mutex<Option<PathBuf>> = Mutex::new(None);
    /// Whether the handler could be installed (once per process).
    static INSTALLED: OnceLock<bool> = OnceLock::new();

    fn remove_temp() {
        if let Ok(mut t) = TEMP.lock() {
            if let Some(p) = t.take() {
                let _ = std::fs::remove_file(p);
            }
        }
    }

    /// Install the handler (once) and mark a sweep writing `tmp` as
    /// running. A handler that cannot be installed (another one is) leaves
    /// SIGINT as it was.
    pub(super) fn begin(tmp: PathBuf) {
        INSTALLED.get_or_init(|| {
            ctrlc::set_handler(|| {
                if ACTIVE.load(Ordering::SeqCst) && !INTERRUPTED.swap(true, Ordering::SeqCst) {
                    return; // the sweep stops and cleans up itself
                }
                remove_temp();
                eprintln!("flightlin: interrupted (SIGINT)");
                std::process::exit(130);
            })
            .is_ok()
        });
        if let Ok(mut t) = TEMP.lock() {
            *t = Some(tmp);
        }
        INTERRUPTED.store(false, Ordering::SeqCst);
        ACTIVE.store(true, Ordering::SeqCst);
    }

    /// Whether an interrupt asked the sweep to stop.
    pub(super) fn requested() -> bool {
        INTERRUPTED.load(Ordering::SeqCst)
    }

    /// The sweep is over (its temporary file renamed or removed).
    pub(super) fn end() {
        ACTIVE.store(false, Ordering::SeqCst);
        if let Ok(mut t) = TEMP.lock() {
            *t = None;
        }
    }
}

/// A sweep's validated input: the aircraft, the two ranges, the point
/// count, the row format and the progress bar (on a terminal only).
struct SweepJob {
    ac: NonlinearAircraft<FlightModel>,
    speeds: Range,
    alts: Range,
    total: u64,
    json: bool,
    bar: Option<indicatif::ProgressBar>,
    threads: usize,
    cold: bool,
}

impl SweepJob {
    /// Run the sweep (warm chains unless `--cold`, chunks of four rows per
    /// thread), handing each finished chunk to `sink`.
    fn run<F>(&self, sink: F) -> Result<usize>
    where
        F: FnMut(&[crate::analysis::sweep::SweepPoint]) -> Result<()>,
    {
        sweep(
            &self.ac,
            &self.speeds,
            &self.alts,
            !self.cold,
            4 * self.threads,
            sink,
        )
    }

    /// One output row (CSV or a JSON line), with its newline.
    fn line(&self, p: &crate::analysis::sweep::SweepPoint) -> String {
        if self.json {
            format!("{}\n", json_row(p))
        } else {
            format!("{}\n", csv_row(p))
        }
    }
}

/// Check the arguments of a sweep (format, file, ranges, size) before any
/// row is computed or written.
fn sweep_job(a: &SweepArgs) -> Result<SweepJob> {
    let json = match &a.out {
        None => false,
        Some(p) => match p
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase())
            .as_deref()
        {
            Some("csv") => false,
            Some("json") | Some("jsonl") => true,
            other => {
                return Err(Error::InvalidParameter {
                    field: "--out".into(),
                    reason: format!(
                    "unknown output format {} of {}: use .csv (CSV) or .json, .jsonl (JSON Lines)",
                    other.map_or("(no extension)".to_string(), |e| format!("`.{e}`")),
                    p.display()
                ),
                })
            }
        },
    };
    let ac = load_nonlinear(&a.file)?;
    let (speeds, alts, total) = sweep_ranges(&ac, &a.speed, &a.altitude)?;
    let bar = if std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        let b = indicatif::ProgressBar::new(total);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} points {elapsed}/{eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Some(b)
    } else {
        None
    };
    let threads = rayon::current_num_threads();
    Ok(SweepJob {
        ac,
        speeds,
        alts,
        total,
        json,
        bar,
        threads,
        cold: a.cold,
    })
}

/// The ranges of a sweep, `start:stop:count` (m/s, m), parsed and checked
/// as `flightlin sweep` checks them before any point is computed (errors
/// name `--speed` and `--altitude`): positive airspeeds the model accepts
/// at both ends, altitudes inside the atmosphere table at both ends, and at
/// most a billion points; with the number of points. For library callers
/// (the Python package) that run [`sweep`] themselves.
pub fn sweep_ranges(
    ac: &NonlinearAircraft<FlightModel>,
    speed: &str,
    altitude: &str,
) -> Result<(Range, Range, u64)> {
    let speeds = Range::parse("--speed", speed)?;
    let alts = Range::parse("--altitude", altitude)?;
    if speeds.start <= 0.0 {
        return Err(Error::InvalidParameter {
            field: "--speed".into(),
            reason: format!(
                "too small: airspeeds must be positive (greater than 0 m/s), the range `{}` starts at {}",
                speed,
                text::compact(speeds.start)
            ),
        });
    }
    {
        use crate::aero::buildup::ModelChecks;
        for (end, v) in [("starts", speeds.start), ("ends", speeds.stop)] {
            ac.aero
                .check_airspeed(v)
                .map_err(|e| Error::InvalidParameter {
                    field: "--speed".into(),
                    reason: format!(
                        "the range `{}` {end} at {} m/s: {e}",
                        speed,
                        text::compact(v)
                    ),
                })?;
        }
    }
    for (end, h) in [("starts", alts.start), ("ends", alts.stop)] {
        if crate::model::atmosphere::check_altitude(h).is_err() {
            return Err(Error::InvalidParameter {
                field: "--altitude".into(),
                reason: format!(
                    "the range `{}` {end} at {} m, {} the atmosphere table ({} to {} m, ISA)",
                    altitude,
                    text::compact(h),
                    if h < crate::model::atmosphere::MIN_ALTITUDE {
                        "below the lowest altitude of"
                    } else if h > crate::model::atmosphere::MAX_ALTITUDE {
                        "above the highest altitude of"
                    } else {
                        "outside"
                    },
                    crate::model::atmosphere::MIN_ALTITUDE,
                    crate::model::atmosphere::MAX_ALTITUDE
                ),
            });
        }
    }
    /// The most points a sweep takes (about an hour on two cores).
    const MAX_POINTS: usize = 1_000_000_000;
    let total = match speeds.count.checked_mul(alts.count) {
        Some(n) if n <= MAX_POINTS => n as u64,
        _ => {
            return Err(Error::InvalidParameter {
                field: "--speed, --altitude".into(),
                reason: format!(
                    "{} x {} points is more than a sweep takes ({MAX_POINTS}); use coarser ranges",
                    speeds.count, alts.count
                ),
            })
        }
    };
    Ok((speeds, alts, total))
}

/// Run a sweep and return its text (the data when no `--out`, else a
/// summary line); for standard output the binary streams the rows instead
/// ([`sweep_to_stdout`]), so that a large sweep is not held in memory.
///
/// With `--out`, the rows go to a temporary file beside the output
/// (`.NAME.tmp-PID`), renamed to the output at the end; on any error, and
/// on SIGINT (Ctrl-C), the temporary file is removed and the output is not
/// written ([`Error::Interrupted`] for an interrupt).
pub fn sweep_cmd(a: &SweepArgs) -> Result<String> {
    let job = sweep_job(a)?;
    match &a.out {
        None => {
            let mut buf = Vec::new();
            let mut io = None;
            stream_rows(job, &mut buf, &mut io)?;
            // (the rows are ASCII: no copy)
            Ok(String::from_utf8(buf)
                .unwrap_or_else(|e| String::from_utf8_lossy(e.as_bytes()).into_owned()))
        }
        Some(path) => sweep_to_file(job, path),
    }
}

/// `flightlin sweep` without `--out`: check the arguments, then write the
/// header and every row to `out` as the chunks of the sweep finish, so the
/// memory in use does not grow with the number of points. An error in the
/// arguments is returned before anything is written. A broken pipe (the
/// reader went away, as from `| head`) stops the sweep there and is not an
/// error; any other error writing `out` stops it and is returned as the
/// `std::io::Error`. No progress bar when standard
/// output is a terminal (it would draw over the rows). An interrupt
/// (SIGINT) ends the process with the rows written so far.
pub fn sweep_to_stdout(
    a: &SweepArgs,
    out: &mut dyn std::io::Write,
) -> std::result::Result<(), SweepStreamError> {
    let mut job = sweep_job(a).map_err(SweepStreamError::Sweep)?;
    // rows streaming to a terminal would be drawn over by the progress bar
    if std::io::IsTerminal::is_terminal(&std::io::stdout()) {
        job.bar = None;
    }
    let mut io = None;
    let r = stream_rows(job, out, &mut io);
    match io {
        Some(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Some(e) => Err(SweepStreamError::Write(e)),
        None => r.map(|_| ()).map_err(SweepStreamError::Sweep),
    }
}

/// Why a sweep streamed to standard output failed.
#[derive(Debug)]
pub enum SweepStreamError {
    /// Bad arguments or a failure of the sweep itself.
    Sweep(Error),
    /// Standard output could not be written.
    Write(std::io::Error),
}

/// Write the header and the rows of `job` to `out` through a buffer;
/// a failed write stops the sweep and is left in `io`.
fn stream_rows(
    job: SweepJob,
    out: &mut dyn std::io::Write,
    io: &mut Option<std::io::Error>,
) -> Result<usize> {
    let mut w = std::io::BufWriter::with_capacity(1 << 16, out);
    let stop = || Error::Interrupted {
        what: "the sweep stopped: standard output could not be written".into(),
    };
    if !job.json {
        if let Err(e) = writeln!(w, "{}", csv_header()) {
            *io = Some(e);
            return Err(stop());
        }
    }
    let trimmed = job.run(|rows| {
        for p in rows {
            if let Err(e) = w.write_all(job.line(p).as_bytes()) {
                *io = Some(e);
                return Err(stop());
            }
        }
        if let Some(b) = &job.bar {
            b.inc(rows.len() as u64);
        }
        Ok(())
    })?;
    if let Err(e) = w.flush() {
        *io = Some(e);
        return Err(stop());
    }
    if let Some(b) = &job.bar {
        b.finish_and_clear();
    }
    Ok(trimmed)
}

/// The rows of `job` to `path` through a temporary file and a rename (see
/// [`sweep_cmd`]).
fn sweep_to_file(job: SweepJob, path: &Path) -> Result<String> {
    let total = job.total;
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let io_err = |e: std::io::Error, p: &Path| Error::File {
        path: p.display().to_string(),
        reason: format!("cannot write: {e}"),
    };
    let file = std::fs::File::create(&tmp).map_err(|e| io_err(e, &tmp))?;
    interrupt::begin(tmp.clone());
    let mut w = std::io::BufWriter::new(file);
    let mut done: u64 = 0;
    let stopped = |done: u64| {
        Error::Interrupted {
                what: format!(
                    "the sweep stopped after {done} of {total} points; {} was not written (temporary file removed)",
                    path.display()
                ),
            }
    };
    let result = (|| -> Result<usize> {
        if !job.json {
            writeln!(w, "{}", csv_header()).map_err(|e| io_err(e, &tmp))?;
        }
        let trimmed = job.run(|rows| {
            if interrupt::requested() {
                return Err(stopped(done));
            }
            done += rows.len() as u64;
            for p in rows {
                w.write_all(job.line(p).as_bytes())
                    .map_err(|e| io_err(e, &tmp))?;
            }
            if let Some(b) = &job.bar {
                b.inc(rows.len() as u64);
            }
            Ok(())
        })?;
        w.flush().map_err(|e| io_err(e, &tmp))?;
        if interrupt::requested() {
            return Err(stopped(done));
        }
        Ok(trimmed)
    })();
    drop(w);
    let result = result.and_then(|trimmed| {
        std::fs::rename(&tmp, path).map_err(|e| io_err(e, path))?;
        Ok(trimmed)
    });
    interrupt::end();
    match result {
        Ok(trimmed) => {
            if let Some(b) = &job.bar {
                b.finish_and_clear();
            }
            Ok(format!(
                "{}: {trimmed} of {total} points trimmed, {} failed (reasons in the file)\n",
                path.display(),
                total as usize - trimmed
            ))
        }
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            Err(e)
        }
    }
}

/// Write the derivative aircraft of a trim (TOML) to `out` (temporary file
/// and rename) or return it for stdout.
pub fn derivatives_cmd(
    ac: &NonlinearAircraft<FlightModel>,
    cond: &FlightCondition,
    out: Option<&Path>,
) -> Result<String> {
    check_speed(ac, cond)?;
    let t = trim(ac, cond, &TrimOptions::default())?;
    let da = derivative_aircraft(ac, &t)?;
    let text = format!(
        "# Stability and control derivatives of {} at the trim: {}\n# extracted by dual numbers (flightlin::analysis::extract); the derivative aircraft has the same A, B.\n{}",
        ac.name,
        describe_human(&Some(*cond)),
        crate::io::aircraft_file::to_toml_string(&da)
    );
    match out {
        None => Ok(text),
        Some(p) => {
            crate::io::aircraft_file::save(&da, p)?;
            Ok(format!("{}\n", p.display()))
        }
    }
}
