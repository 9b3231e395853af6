//! Handling qualities: the modal characteristics checked against the levels
//! of MIL-F-8785C, *Military Specification: Flying Qualities of Piloted
//! Airplanes* (5 November 1980), for an aircraft class and flight-phase
//! category.
//!
//! Criteria and limits (as tabulated in the specification; also reproduced
//! in Nelson, *Flight Stability and Automatic Control*, 2nd ed., 1998,
//! tables of ch. 4 and 5):
//!
//! * phugoid, 3.2.1.2: Level 1 `zeta >= 0.04`, Level 2 `zeta >= 0`, Level 3
//!   time to double `T2 >= 55 s`;
//! * short-period damping, 3.2.2.1.2: Categories A and C: Level 1 `0.35 <=
//!   zeta <= 1.30`, Level 2 `0.25 <= zeta <= 2.00`, Level 3 `zeta >= 0.15`;
//!   Category B: `0.30..2.00`, `0.20..2.00`, `>= 0.15`;
//! * control anticipation parameter `CAP = wn_sp^2 / (n/alpha)`, 3.2.2.1.1
//!   (the CAP bounds of its figures; the separate minimum-frequency bounds
//!   are not checked): Category A: Level 1 `0.28..3.6`, Level 2 `0.16..10`;
//!   Category B: `0.085..3.6`, `0.038..10`; Category C: `0.16..3.6`,
//!   `0.096..10`;
//! * Dutch roll, 3.3.1.1 (minimum `zeta`, `zeta wn`, `wn`): Level 1, Category
//!   A, Classes I and IV: `0.19, 0.35, 1.0`; Classes II and III: `0.19, 0.35,
//!   0.4`; Category B: `0.08, 0.15, 0.4`; Category C, Classes I, II-C and IV:
//!   `0.08, 0.15, 1.0`; Classes II-L and III: `0.08, 0.10, 0.4`; Level 2:
//!   `0.02, 0.05, 0.4`; Level 3: `0, -, 0.4`;
//! * roll-mode time constant, 3.3.1.2 (maximum, s): Category A, Classes I and
//!   IV: `1.0, 1.4, 10`; Classes II and III: `1.4, 3.0, 10`; Category B:
//!   `1.4, 3.0, 10`; Category C, Classes I, II-C and IV: `1.0, 1.4, 10`;
//!   Classes II-L and III: `1.4, 3.0, 10`;
//! * spiral stability, 3.3.1.3 (minimum time to double, s): Categories A and
//!   C: `12, 8, 4`; Category B: `20, 8, 4`.
//!
//! The Category A, Class IV Dutch-roll damping of 0.4 for the CO/GA
//! sub-phases is not modelled.

use crate::analysis::modes::Mode;

/// Aircraft class of MIL-F-8785C 1.3.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AircraftClass {
    /// Class I: small, light airplanes.
    I,
    /// Class II, land-based (II-L): medium weight, low to medium manoeuvrability.
    IIL,
    /// Class II, carrier-based (II-C).
    IIC,
    /// Class III: large, heavy, low to medium manoeuvrability.
    III,
    /// Class IV: high manoeuvrability.
    IV,
}

/// Flight-phase category of MIL-F-8785C 1.4.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    /// Category A: non-terminal, rapid manoeuvring, precision tracking.
    A,
    /// Category B: non-terminal, gradual manoeuvres (climb, cruise, descent).
    B,
    /// Category C: terminal (take-off, approach, landing).
    C,
}

/// One criterion checked.
#[derive(Debug, Clone, PartialEq)]
pub struct Criterion {
    /// What is checked, e.g. `short-period damping ratio`.
    pub name: &'static str,
    /// The value (unit in `unit`).
    pub value: f64,
    /// Its unit.
    pub unit: &'static str,
    /// The level met: 1, 2, 3, or 4 for "worse than Level 3".
    pub level: u8,
    /// The limits of each level, as text.
    pub limits: String,
    /// The specification paragraph.
    pub source: &'static str,
}

fn level_min(v: f64, l1: f64, l2: f64, l3: f64) -> u8 {
    if v >= l1 {
        1
    } else if v >= l2 {
        2
    } else if v >= l3 {
        3
    } else {
        4
    }
}

fn level_max(v: f64, l1: f64, l2: f64, l3: f64) -> u8 {
    if v <= l1 {
        1
    } else if v <= l2 {
        2
    } else if v <= l3 {
        3
    } else {
        4
    }
}

fn level_band(v: f64, b1: (f64, f64), b2: (f64, f64), l3min: f64) -> u8 {
    if v >= b1.0 && v <= b1.1 {
        1
    } else if v >= b2.0 && v <= b2.1 {
        2
    } else if v >= l3min {
        3
    } else {
        4
    }
}

fn find<'a>(modes: &'a [Mode], name: &str) -> Option<&'a Mode> {
    modes.iter().find(|m| m.name == name)
}

/// Check the longitudinal modes. `n_alpha` is the normal-load-factor
/// response to angle of attack (g/rad), e.g. `-CZ_alpha qbar S / (m g)` for
/// the chapter's model; `None` skips CAP.
pub fn longitudinal(modes: &[Mode], n_alpha: Option<f64>, cat: Category) -> Vec<Criterion> {
    let mut out = Vec::new();
    if let Some(ph) = find(modes, "phugoid") {
        let t2 = if ph.eigenvalue.0 > 0.0 {
            std::f64::consts::LN_2 / ph.eigenvalue.0
        } else {
            f64::INFINITY
        };
        let level = if ph.zeta >= 0.04 {
            1
        } else if ph.zeta >= 0.0 {
            2
        } else if t2 >= 55.0 {
            3
        } else {
            4
        };
        out.push(Criterion {
            name: "phugoid damping ratio",
            value: ph.zeta,
            unit: "-",
            level,
            limits: "L1 zeta >= 0.04; L2 zeta >= 0; L3 time to double >= 55 s".into(),
            source: "MIL-F-8785C 3.2.1.2",
        });
    }
    // the short period as (zeta, wn): a complex pair, or the equivalent of
    // two real roots l1, l2 (wn = sqrt(l1 l2), zeta = -(l1 + l2) / (2 wn))
    let sp = find(modes, "short period")
        .map(|m| (m.zeta, m.wn))
        .or_else(|| {
            let r: Vec<f64> = modes
                .iter()
                .filter(|m| m.name == "short period (aperiodic)")
                .map(|m| m.eigenvalue.0)
                .collect();
            (r.len() == 2 && r[0] * r[1] > 0.0).then(|| {
                let wn = (r[0] * r[1]).sqrt();
                (-(r[0] + r[1]) / (2.0 * wn), wn)
            })
        });
    if let Some((sp_zeta, sp_wn)) = sp {
        let (b1, b2) = match cat {
            Category::A | Category::C => ((0.35, 1.30), (0.25, 2.00)),
            Category::B => ((0.30, 2.00), (0.20, 2.00)),
        };
        out.push(Criterion {
            name: "short-period damping ratio",
            value: sp_zeta,
            unit: "-",
            level: level_band(sp_zeta, b1, b2, 0.15),
            limits: format!("L1 {}..{}; L2 {}..{}; L3 >= 0.15", b1.0, b1.1, b2.0, b2.1),
            source: "MIL-F-8785C 3.2.2.1.2",
        });
        if let Some(na) = n_alpha.filter(|x| *x > 0.0) {
            let cap = sp_wn * sp_wn / na;
            let (b1, b2) = match cat {
                Category::A => ((0.28, 3.6), (0.16, 10.0)),
                Category::B => ((0.085, 3.6), (0.038, 10.0)),
                Category::C => ((0.16, 3.6), (0.096, 10.0)),
            };
            let level = if cap >= b1.0 && cap <= b1.1 {
                1
            } else if cap >= b2.0 && cap <= b2.1 {
                2
            } else {
                3
            };
            out.push(Criterion {
                name: "control anticipation parameter",
                value: cap,
                unit: "1/(g s^2)",
                level,
                limits: format!("L1 {}..{}; L2 {}..{}; else L3", b1.0, b1.1, b2.0, b2.1),
                source: "MIL-F-8785C 3.2.2.1.1",
            });
        }
    }
    out
}

/// Check the lateral-directional modes for an aircraft class and category.
pub fn lateral(modes: &[Mode], class: AircraftClass, cat: Category) -> Vec<Criterion> {
    use AircraftClass::*;
    let mut out = Vec::new();
    if let Some(dr) = find(modes, "dutch roll") {
        let l1 = match (cat, class) {
            (Category::A, I | IV) => (0.19, 0.35, 1.0),
            (Category::A, _) => (0.19, 0.35, 0.4),
            (Category::B, _) => (0.08, 0.15, 0.4),
            (Category::C, I | IIC | IV) => (0.08, 0.15, 1.0),
            (Category::C, _) => (0.08, 0.10, 0.4),
        };
        let zwn = dr.zeta * dr.wn;
        let meets = |l: (f64, f64, f64)| dr.zeta >= l.0 && zwn >= l.1 && dr.wn >= l.2;
        let level = if meets(l1) {
            1
        } else if meets((0.02, 0.05, 0.4)) {
            2
        } else if dr.zeta >= 0.0 && dr.wn >= 0.4 {
            3
        } else {
            4
        };
        for (name, value, unit, lim) in [
            (
                "Dutch-roll damping ratio",
                dr.zeta,
                "-",
                format!("L1 >= {}; L2 >= 0.02; L3 >= 0", l1.0),
            ),
            (
                "Dutch-roll zeta*wn",
                zwn,
                "rad/s",
                format!("L1 >= {}; L2 >= 0.05", l1.1),
            ),
            (
                "Dutch-roll natural frequency",
                dr.wn,
                "rad/s",
                format!("L1 >= {}; L2, L3 >= 0.4", l1.2),
            ),
        ] {
            out.push(Criterion {
                name,
                value,
                unit,
                level,
                limits: lim,
                source: "MIL-F-8785C 3.3.1.1",
            });
        }
    }
    if let Some(roll) = find(modes, "roll") {
        let tau = if roll.eigenvalue.0 < 0.0 {
            -1.0 / roll.eigenvalue.0
        } else {
            f64::INFINITY
        };
        let (a, b) = match (cat, class) {
            (Category::A, I | IV) | (Category::C, I | IIC | IV) => (1.0, 1.4),
            _ => (1.4, 3.0),
        };
        out.push(Criterion {
            name: "roll-mode time constant",
            value: tau,
            unit: "s",
            level: level_max(tau, a, b, 10.0),
            limits: format!("L1 <= {a}; L2 <= {b}; L3 <= 10"),
            source: "MIL-F-8785C 3.3.1.2",
        });
    }
    if let Some(sp) = find(modes, "spiral") {
        let t2 = if sp.eigenvalue.0 > 0.0 {
            std::f64::consts::LN_2 / sp.eigenvalue.0
        } else {
            f64::INFINITY
        };
        let l1 = if cat == Category::B { 20.0 } else { 12.0 };
        out.push(Criterion {
            name: "spiral time to double",
            value: t2,
            unit: "s",
            level: level_min(t2, l1, 8.0, 4.0),
            limits: format!("L1 >= {l1}; L2 >= 8; L3 >= 4 (infinite when stable)"),
            source: "MIL-F-8785C 3.3.1.3",
        });
    }
    out
}

/// A criterion as JSON: `{"name", "value", "unit", "level", "limits",
/// "source"}` (an infinite value is written as null).
pub fn criterion_json(c: &Criterion) -> serde_json::Value {
    serde_json::json!({
        "name": c.name,
        "value": if c.value.is_finite() { Some(c.value) } else { None },
        "unit": c.unit,
        "level": c.level,
        "limits": c.limits,
        "source": c.source,
    })
}
