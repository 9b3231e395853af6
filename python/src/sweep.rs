//! `Aircraft.sweep`: the envelope sweep of `flightlin sweep` as numpy
//! columns, in parallel with the GIL released, stopped by Ctrl-C.

use crate::errors::{input_error, to_py, OrRaise};
use flightlin::aero::buildup::NonlinearAircraft;
use flightlin::aero::flight_model::FlightModel;
use flightlin::analysis::sweep::{csv_header, sweep, SweepPoint};
use flightlin::cli::flight::sweep_ranges;
use flightlin::Error;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

/// A range argument, `(start, stop, count)` or a single number, as the
/// command line's `start:stop:count` text (numbers written to round-trip
/// exactly, so the values are the same bits).
fn range_text(py: Python<'_>, option: &str, v: &Bound<'_, PyAny>) -> PyResult<String> {
    let bad = || {
        input_error(
            py,
            option,
            format!(
                "expected (start, stop, count) with numbers start <= stop and a whole count >= 1, or a single number; got {}",
                v.repr().map(|r| r.to_string()).unwrap_or_else(|_| "?".into())
            ),
        )
    };
    if let Ok(x) = v.extract::<f64>() {
        return Ok(format!("{x:?}"));
    }
    if v.is_instance_of::<PyString>() {
        return Err(bad());
    }
    let items: Vec<Bound<'_, PyAny>> = v.extract().map_err(|_| bad())?;
    let [start, stop, count] = items.as_slice() else {
        return Err(bad());
    };
    let start: f64 = start.extract().map_err(|_| bad())?;
    let stop: f64 = stop.extract().map_err(|_| bad())?;
    // a whole number (an int, or a float such as 10.0 that is one)
    let count: i64 = match count.extract::<i64>() {
        Ok(n) => n,
        Err(_) => match count.extract::<f64>() {
            Ok(f) if f.fract() == 0.0 && f.abs() < 9e15 => f as i64,
            _ => return Err(bad()),
        },
    };
    if count < 0 {
        return Err(bad());
    }
    Ok(format!("{start:?}:{stop:?}:{count}"))
}

/// The columns of a sweep, in the order of the command line's CSV.
#[derive(Default)]
struct Columns {
    speed: Vec<f64>,
    altitude: Vec<f64>,
    ok: Vec<bool>,
    alpha: Vec<f64>,
    theta: Vec<f64>,
    dt: Vec<f64>,
    de: Vec<f64>,
    iterations: Vec<i64>,
    max_residual: Vec<f64>,
    /// lon1_re, lon1_im, ..., lat4_im
    eigen: [Vec<f64>; 16],
    reason: Vec<String>,
}

impl Columns {
    fn len(&self) -> usize {
        self.speed.len()
    }

    fn push(&mut self, rows: &[SweepPoint]) {
        for p in rows {
            self.speed.push(p.speed);
            self.altitude.push(p.altitude);
            match &p.result {
                Ok(r) => {
                    self.ok.push(true);
                    self.alpha.push(r.alpha);
                    self.theta.push(r.theta);
                    self.dt.push(r.dt);
                    self.de.push(r.de);
                    self.iterations.push(r.iterations as i64);
                    self.max_residual.push(r.max_residual);
                    for (k, e) in r.longitudinal.iter().chain(r.lateral.iter()).enumerate() {
                        self.eigen[2 * k].push(e.0);
                        self.eigen[2 * k + 1].push(e.1);
                    }
                    self.reason.push(String::new());
                }
                Err(reason) => {
                    self.ok.push(false);
                    for c in [
                        &mut self.alpha,
                        &mut self.theta,
                        &mut self.dt,
                        &mut self.de,
                        &mut self.max_residual,
                    ] {
                        c.push(f64::NAN);
                    }
                    self.iterations.push(-1);
                    for c in self.eigen.iter_mut() {
                        c.push(f64::NAN);
                    }
                    self.reason.push(reason.clone());
                }
            }
        }
    }

    /// The dict of numpy columns, keyed by the CSV header's names.
    fn into_dict(self, py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
        let d = PyDict::new(py);
        let f = |v: &Vec<f64>| PyArray1::from_slice(py, v).into_any();
        let strings = |v: Vec<&str>| {
            let objs: Vec<Py<PyAny>> = v
                .into_iter()
                .map(|s| PyString::new(py, s).into_any().unbind())
                .collect();
            PyArray1::from_vec(py, objs).into_any()
        };
        for name in csv_header().split(',') {
            let col = match name {
                "speed" => f(&self.speed),
                "altitude" => f(&self.altitude),
                "status" => strings(
                    self.ok
                        .iter()
                        .map(|&ok| if ok { "ok" } else { "failed" })
                        .collect(),
                ),
                "alpha" => f(&self.alpha),
                "theta" => f(&self.theta),
                "dT" => f(&self.dt),
                "de" => f(&self.de),
                "iterations" => PyArray1::from_slice(py, &self.iterations).into_any(),
                "max_residual" => f(&self.max_residual),
                "reason" => strings(self.reason.iter().map(|s| s.as_str()).collect()),
                eig => {
                    // lonK_re, lonK_im, latK_re, latK_im
                    let k = eigen_index(eig).ok_or_else(|| {
                        pyo3::exceptions::PyRuntimeError::new_err(format!(
                            "unknown sweep column `{eig}`"
                        ))
                    })?;
                    f(&self.eigen[k])
                }
            };
            d.set_item(name, col)?;
        }
        Ok(d)
    }
}

/// The index into `Columns::eigen` of `lonK_re` ... `latK_im`.
fn eigen_index(name: &str) -> Option<usize> {
    let (block, rest) = if let Some(r) = name.strip_prefix("lon") {
        (0, r)
    } else {
        (4, name.strip_prefix("lat")?)
    };
    let (k, part) = rest.split_once('_')?;
    let k: usize = k.parse().ok().filter(|k| (1..=4).contains(k))?;
    let part = match part {
        "re" => 0,
        "im" => 1,
        _ => return None,
    };
    Some(2 * (block + k - 1) + part)
}

/// Run the sweep of `flightlin sweep FILE --speed S --altitude H [--cold]`.
pub fn run(
    py: Python<'_>,
    ac: &NonlinearAircraft<FlightModel>,
    speed: &Bound<'_, PyAny>,
    altitude: &Bound<'_, PyAny>,
    cold: bool,
) -> PyResult<Py<PyDict>> {
    let s = range_text(py, "--speed", speed)?;
    let h = range_text(py, "--altitude", altitude)?;
    let (speeds, alts, total) = sweep_ranges(ac, &s, &h).or_input(py)?;
    let mut cols = Columns::default();
    let mut signal: Option<PyErr> = None;
    // as `flightlin sweep`: chunks of four chains per thread, handed on in
    // grid order (the result does not depend on the chunk or the threads)
    let chunk = 4 * rayon::current_num_threads();
    let result = py.detach(|| {
        sweep(ac, &speeds, &alts, !cold, chunk, |rows| {
            cols.push(rows);
            // Python's signal handlers run here, on the calling thread,
            // between chunks (a few milliseconds apart): a Ctrl-C raises
            // KeyboardInterrupt from its handler
            match Python::attach(|py| py.check_signals()) {
                Ok(()) => Ok(()),
                Err(e) => {
                    signal = Some(e);
                    Err(Error::Interrupted {
                        what: format!(
                            "the sweep stopped after {} of {total} points; no result was returned",
                            cols.len()
                        ),
                    })
                }
            }
        })
    });
    match (result, signal) {
        (Ok(_), _) => Ok(cols.into_dict(py)?.unbind()),
        (Err(e), Some(sig)) => {
            // the handler's exception (KeyboardInterrupt), caused by
            // flightlin.Interrupted saying how far the sweep got
            sig.set_cause(py, Some(to_py(py, e)));
            Err(sig)
        }
        (Err(e), None) => Err(to_py(py, e)),
    }
}
