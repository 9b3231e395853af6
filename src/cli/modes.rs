//! The `modes`, `sensitivities` and `verify` subcommands.

use crate::aero::buildup::NonlinearAircraft;
use crate::aero::flight_model::FlightModel;
use crate::aero::stability_derivatives::{arg, coef, DerivativeAircraft};
use crate::analysis::chapter::{project_lateral, project_longitudinal, ChapterScaling};
use crate::analysis::handling::{self, AircraftClass, Category};
use crate::analysis::linearize::linearize_aircraft;
use crate::analysis::modes::{
    approximation_json, lateral_approximations, lateral_modes, longitudinal_approximations,
    longitudinal_modes, mode_json, twelve_state_modes, Approximation, Mode, TwelveStateModes,
};
use crate::analysis::position::{linearize12, state12, NAMES_12};
use crate::analysis::trim::{trim, FlightCondition, TrimOptions};
use crate::error::{Error, Result};
use crate::io::verify::exact::verify_exact;
use crate::io::verify::{load_hand, parse_hand};
use crate::text::human;
use nalgebra::SVector;
use std::fmt::Write as _;

/// The modes of a derivative aircraft's decoupled forms, their
/// approximations, and the handling-quality levels.
#[derive(Debug, Clone)]
pub struct ModesReport {
    /// Aircraft name.
    pub aircraft: String,
    /// Longitudinal modes (chapter variables).
    pub longitudinal: Vec<Mode>,
    /// Lateral-directional modes.
    pub lateral: Vec<Mode>,
    /// Classic approximations, longitudinal then lateral.
    pub approximations: Vec<Approximation>,
    /// Handling-quality criteria.
    pub handling: Vec<handling::Criterion>,
}

/// Modal analysis of a derivative aircraft at its reference, which must
/// decouple (the modes are those of (2.102) and (2.109)).
pub fn modes_report(
    ac: &DerivativeAircraft,
    class: AircraftClass,
    cat: Category,
) -> Result<ModesReport> {
    let lin = linearize_aircraft(&ac.rigid_aircraft(), &ac.reference.x0(), &SVector::zeros())?;
    let sc = ChapterScaling::of(ac);
    if !crate::analysis::chapter::decouples(&lin, &sc) {
        return Err(Error::InvalidParameter {
            field: "reference".into(),
            reason: format!(
                "the reference does not decouple (largest coupling entry {:e}); modes are named in the decoupled forms (2.102), (2.109)",
                crate::analysis::chapter::max_coupling(&lin, &sc)
            ),
        });
    }
    let lon = project_longitudinal(&lin, &sc)?;
    let lat = project_lateral(&lin, &sc)?;
    let lm = longitudinal_modes(&lon);
    let tm = lateral_modes(&lat);
    let mut approximations = longitudinal_approximations(&lon, &lm);
    approximations.extend(lateral_approximations(&lat, &tm));
    // n/alpha (g/rad): normal load factor per unit alpha, -CZ_alpha qbar S / (m g)
    let n_alpha =
        -ac.derivatives.values[(coef::CZ, arg::ALPHA)] * sc.qbar_s / (ac.mass.m * ac.reference.g);
    let mut hq = handling::longitudinal(&lm, Some(n_alpha), cat);
    hq.extend(handling::lateral(&tm, class, cat));
    Ok(ModesReport {
        aircraft: ac.name.clone(),
        longitudinal: lm,
        lateral: tm,
        approximations,
        handling: hq,
    })
}

impl ModesReport {
    /// `{"longitudinal": [MODE...], "lateral": [MODE...]}`.
    pub fn to_json_string(&self) -> String {
        let v = serde_json::json!({
            "longitudinal": self.longitudinal.iter().map(mode_json).collect::<Vec<_>>(),
            "lateral": self.lateral.iter().map(mode_json).collect::<Vec<_>>(),
        });
        format!("{v}\n")
    }

    /// The approximations and handling qualities as JSON (for `--all`).
    pub fn extras_json(&self) -> serde_json::Value {
        serde_json::json!({
            "approximations": self.approximations.iter().map(approximation_json).collect::<Vec<_>>(),
            "handling_qualities": self.handling.iter().map(handling::criterion_json).collect::<Vec<_>>(),
        })
    }

    /// A text report: each mode with its characteristics and shape, the
    /// approximations with their errors, and the handling-quality levels.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "Aircraft: {}", self.aircraft);
        for (title, modes) in [
            (
                "Longitudinal modes (u, alpha, q, theta)",
                &self.longitudinal,
            ),
            (
                "Lateral-directional modes (beta, p, r, phi, psi)",
                &self.lateral,
            ),
        ] {
            write_modes(&mut s, title, modes);
        }
        let _ = writeln!(s, "\n== Classic approximations ==");
        for a in &self.approximations {
            let err = a
                .relative_error
                .map(|e| format!("{} %", human(100.0 * e)))
                .unwrap_or("-".into());
            let _ = writeln!(
                s,
                "{:<12} {} +- {}i 1/s  error {err}  {}",
                a.mode,
                human(a.eigenvalue.0),
                human(a.eigenvalue.1),
                a.method
            );
        }
        let _ = writeln!(s, "\n== Handling qualities (MIL-F-8785C) ==");
        for c in &self.handling {
            let lvl = if c.level > 3 {
                "worse than Level 3".to_string()
            } else {
                format!("Level {}", c.level)
            };
            let _ = writeln!(
                s,
                "{:<32} {:>12} {:<10} {lvl:<20} [{}; {}]",
                c.name,
                human(c.value),
                if c.unit == "-" { "1" } else { c.unit },
                c.limits,
                c.source
            );
        }
        s
    }
}

/// One block of modes as text: a `== title ==` line, then per mode its
/// eigenvalue (1/s), `wn` (rad/s), `zeta`, period and time to half
/// amplitude (s, negative: to double), and its shape (magnitude / phase).
fn write_modes(s: &mut String, title: &str, modes: &[Mode]) {
    let _ = writeln!(s, "\n== {title} ==");
    for m in modes.iter() {
        let opt = |x: Option<f64>| x.map(|v| format!("{} s", human(v))).unwrap_or("-".into());
        let _ = writeln!(
            s,
            "{:<24} lambda = {} {} {}i 1/s  wn = {} rad/s  zeta = {} (1)  period = {}  t_half = {}",
            m.name,
            human(m.eigenvalue.0),
            if m.eigenvalue.1 > 0.0 { "+-" } else { "+" },
            human(m.eigenvalue.1),
            human(m.wn),
            human(m.zeta),
            opt(m.period),
            opt(m.t_half)
        );
        let shape: Vec<String> = m
            .shape
            .iter()
            .map(|(n, mag, ph)| format!("{n} {}/{} deg", human(*mag), human(*ph)))
            .collect();
        let _ = writeln!(
            s,
            "    shape (normalized on {}): {}",
            m.normalized_on,
            shape.join(", ")
        );
    }
}

/// The modes of a nonlinear aircraft's 12-state model
/// ([`crate::analysis::position`]) at a trim, named by
/// [`crate::analysis::modes::twelve_state_modes`].
#[derive(Debug, Clone)]
pub struct TwelveStateReport {
    /// Aircraft name.
    pub aircraft: String,
    /// The flight condition of the trim, in words, numbers lossless (the
    /// JSON's; [`crate::cli::flight::describe`]).
    pub condition: String,
    /// The same for people: numbers by [`crate::text::human`], angles in
    /// degrees beside radians ([`crate::cli::flight::describe_human`]).
    pub condition_text: String,
    /// The modes.
    pub modes: TwelveStateModes,
}

/// Trim a nonlinear aircraft at `cond` and name the modes of its 12-state
/// model there (position north 0, east 0, altitude of the condition), as
/// `flightlin linearize FILE --twelve-state` linearizes it.
pub fn twelve_state_report(
    ac: &NonlinearAircraft<FlightModel>,
    cond: &FlightCondition,
) -> Result<TwelveStateReport> {
    let t = trim(ac, cond, &TrimOptions::default())?;
    let x0 = state12(&t.state, 0.0, 0.0, t.altitude);
    let lin = linearize12(ac, &x0, &t.controls)?;
    Ok(TwelveStateReport {
        aircraft: ac.name.clone(),
        condition: crate::cli::flight::describe(&Some(*cond)),
        condition_text: crate::cli::flight::describe_human(&Some(*cond)),
        modes: twelve_state_modes(&lin, &x0, ac.g),
    })
}

impl TwelveStateReport {
    /// `{"model": "12-state", "states": [...], "longitudinal": [MODE...],
    /// "lateral": [MODE...], "position": [MODE...]}` with `MODE` as for the
    /// decoupled forms and shapes over the twelve states.
    pub fn to_json_string(&self) -> String {
        let v = serde_json::json!({
            "aircraft": self.aircraft,
            "condition": self.condition,
            "model": "12-state",
            "states": NAMES_12,
            "longitudinal": self.modes.longitudinal.iter().map(mode_json).collect::<Vec<_>>(),
            "lateral": self.modes.lateral.iter().map(mode_json).collect::<Vec<_>>(),
            "position": self.modes.position.iter().map(mode_json).collect::<Vec<_>>(),
        });
        format!("{v}\n")
    }

    /// The modes as text, by group; shapes in SI units (m/s, rad/s, rad, m)
    /// per unit of the state they are normalized on.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "Aircraft: {}", self.aircraft);
        let _ = writeln!(
            s,
            "12-state model (states {}; air density following the altitude) at the trim: {}",
            NAMES_12.join(" "),
            self.condition_text
        );
        let _ = writeln!(
            s,
            "Shapes in SI units (m/s, rad/s, rad, m) per unit of the state they are normalized on; \
             the classic approximations and handling qualities are those of the decoupled forms (flightlin modes FILE without --twelve-state)."
        );
        write_modes(
            &mut s,
            "Longitudinal modes (with the height mode)",
            &self.modes.longitudinal,
        );
        write_modes(
            &mut s,
            "Lateral-directional modes (with the heading)",
            &self.modes.lateral,
        );
        write_modes(
            &mut s,
            "Position modes (neutral: nothing depends on north or east)",
            &self.modes.position,
        );
        s
    }
}

/// Parse an aircraft class name (`I`, `II-L`, `II-C`, `III`, `IV`).
pub fn parse_class(s: &str) -> Result<AircraftClass> {
    Ok(match s.to_ascii_uppercase().as_str() {
        "I" | "1" => AircraftClass::I,
        "II-L" | "IIL" | "II" | "2" => AircraftClass::IIL,
        "II-C" | "IIC" => AircraftClass::IIC,
        "III" | "3" => AircraftClass::III,
        "IV" | "4" => AircraftClass::IV,
        _ => {
            return Err(Error::InvalidParameter {
                field: "--class".into(),
                reason: format!("`{s}` is not an aircraft class: I, II-L, II-C, III or IV"),
            })
        }
    })
}

/// Parse a flight-phase category (`A`, `B`, `C`).
pub fn parse_category(s: &str) -> Result<Category> {
    Ok(match s.to_ascii_uppercase().as_str() {
        "A" => Category::A,
        "B" => Category::B,
        "C" => Category::C,
        _ => {
            return Err(Error::InvalidParameter {
                field: "--category".into(),
                reason: format!("`{s}` is not a flight-phase category: A, B or C"),
            })
        }
    })
}

/// The `n` largest sensitivities of each mode, as text: parameter, its unit
/// and value, `d lambda / dp` (1/s per unit of the parameter), `d wn / dp`,
/// `d zeta / dp`. The CG shifts `dx_cg`, `dy_cg`, `dz_cg` (m, body axes,
/// derivatives about the fixed point they were given at) are candidates
/// like the others, ranked by the change per chord (span for `dy`) of shift.
pub fn sensitivities_text(ac: &DerivativeAircraft, n: usize) -> Result<String> {
    let (lon, lat) = crate::analysis::sensitivity::mode_sensitivities(ac)?;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Aircraft: {}\nEigenvalue sensitivities by hyper-dual numbers (exact); ranked by |p d(lambda)/dp|, the change per 100 % change of the parameter\n\
         (for the CG shifts dx_cg, dy_cg, dz_cg, body axes from the point the derivatives are given at: the change per shift of one chord c = {} m, one span b = {} m for dy_cg).\n\
         Derivatives are per unit of the parameter (per metre for the CG shifts); lambda in 1/s, wn in rad/s.",
        ac.name,
        human(ac.geometry.c),
        human(ac.geometry.b)
    );
    for ms in lon.iter().chain(lat.iter()) {
        let m = &ms.mode;
        let _ = writeln!(
            s,
            "\n{} (lambda = {} +- {}i 1/s, wn = {} rad/s, zeta = {} (1)):",
            m.name,
            human(m.eigenvalue.0),
            human(m.eigenvalue.1),
            human(m.wn),
            human(m.zeta)
        );
        let _ = writeln!(
            s,
            "  {:<14} {:<7} {:>12} {:>14} {:>14} {:>12} {:>12}",
            "parameter", "unit", "value", "dRe/dp", "dIm/dp", "dwn/dp", "dzeta/dp"
        );
        for x in ms.largest(n) {
            let _ = writeln!(
                s,
                "  {:<14} {:<7} {:>12} {:>14} {:>14} {:>12} {:>12}",
                x.parameter,
                x.unit,
                human(x.value),
                human(x.d_eigenvalue.0),
                human(x.d_eigenvalue.1),
                human(x.d_wn),
                human(x.d_zeta)
            );
        }
    }
    Ok(s)
}

/// The built-in chapter hand files (2.104), (2.111).
pub const CHAPTER_HAND_FILES: [(&str, &str); 2] = [
    (
        "hand/chapter_longitudinal.toml",
        include_str!("../../hand/chapter_longitudinal.toml"),
    ),
    (
        "hand/chapter_lateral.toml",
        include_str!("../../hand/chapter_lateral.toml"),
    ),
];

/// Verify hand files: each entry decided exactly and checked at random
/// points ([`verify_exact`]); returns the report text and whether all
/// entries agree.
pub fn verify_text(hands: &[(String, Option<String>)], samples: usize) -> Result<(String, bool)> {
    let mut s = String::new();
    let mut clean = true;
    for (path, text) in hands {
        let h = match text {
            Some(t) => parse_hand(path, t)?,
            None => load_hand(path)?,
        };
        let report = verify_exact(&h, samples, 0x5eed)?;
        clean &= report.differing().is_empty();
        s.push_str(&report.text());
    }
    Ok((s, clean))
}
