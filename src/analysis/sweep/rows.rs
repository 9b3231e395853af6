//! Output rows of a sweep: a CSV line ([`csv_row`], [`csv_header`]) or a
//! JSON Lines object ([`json_row`]) per grid point.

use super::grid::SweepPoint;

/// The CSV header of [`csv_row`].
pub fn csv_header() -> String {
    let mut h = String::from("speed,altitude,status,alpha,theta,dT,de,iterations,max_residual");
    for b in ["lon", "lat"] {
        for k in 1..=4 {
            h.push_str(&format!(",{b}{k}_re,{b}{k}_im"));
        }
    }
    h.push_str(",reason");
    h
}

fn num(x: f64) -> String {
    // shortest round-trip representation
    format!("{x:?}")
}

/// One CSV line for a point (17-significant-digit round-trip numbers; empty
/// fields and the reason, quoted, for a failed point).
pub fn csv_row(p: &SweepPoint) -> String {
    let mut s = format!("{},{}", num(p.speed), num(p.altitude));
    match &p.result {
        Ok(r) => {
            s.push_str(&format!(
                ",ok,{},{},{},{},{},{}",
                num(r.alpha),
                num(r.theta),
                num(r.dt),
                num(r.de),
                r.iterations,
                num(r.max_residual)
            ));
            for e in r.longitudinal.iter().chain(r.lateral.iter()) {
                s.push_str(&format!(",{},{}", num(e.0), num(e.1)));
            }
            s.push(',');
        }
        Err(reason) => {
            s.push_str(",failed,,,,,,");
            for _ in 0..16 {
                s.push(',');
            }
            s.push_str(&format!(",\"{}\"", reason.replace('"', "'")));
        }
    }
    s
}

/// One JSON object (a line of JSON Lines) for a point.
pub fn json_row(p: &SweepPoint) -> serde_json::Value {
    let pairs = |v: &[(f64, f64); 4]| v.iter().map(|e| [e.0, e.1]).collect::<Vec<_>>();
    match &p.result {
        Ok(r) => serde_json::json!({
            "speed": p.speed, "altitude": p.altitude, "status": "ok",
            "alpha": r.alpha, "theta": r.theta, "dT": r.dt, "de": r.de,
            "iterations": r.iterations, "max_residual": r.max_residual,
            "longitudinal": pairs(&r.longitudinal), "lateral": pairs(&r.lateral),
        }),
        Err(reason) => serde_json::json!({
            "speed": p.speed, "altitude": p.altitude, "status": "failed", "reason": reason,
        }),
    }
}
