//! Fuzz the command-line parser (`flightlin::cli::Cli` through clap's
//! `try_parse_from`) with arbitrary argument vectors (the input split at
//! NUL bytes), then the validation of what it accepted: the flight
//! condition of the trim options and the sweep ranges. Nothing is run, so
//! no file is read or written.
#![no_main]

use clap::Parser;
use flightlin::cli::{Cli, Command};
use flightlin::analysis::sweep::Range;
use libfuzzer_sys::fuzz_target;

fn check_condition(c: &flightlin::analysis::trim::FlightCondition) {
    assert!(c.airspeed.is_finite() && c.airspeed > 0.0, "{c:?}");
    assert!((0.0..=20_000.0).contains(&c.altitude), "{c:?}");
    assert!(c.gamma.is_finite(), "{c:?}");
}

fn check_range(r: &Range) {
    assert!(r.start.is_finite() && r.stop.is_finite() && r.start <= r.stop);
    assert!(r.count >= 1);
}

fuzz_target!(|data: &[u8]| {
    let args: Vec<std::ffi::OsString> = std::iter::once("flightlin".into())
        .chain(
            data.split(|&b| b == 0)
                .map(|a| String::from_utf8_lossy(a).into_owned().into()),
        )
        .collect();
    let Ok(cli) = Cli::try_parse_from(args) else {
        return;
    };
    match &cli.command {
        Some(Command::Trim(a)) => {
            if let Ok(c) = a.flight.condition() {
                check_condition(&c);
            }
        }
        Some(Command::Derivatives(a)) => {
            if let Ok(c) = a.flight.condition() {
                check_condition(&c);
            }
        }
        Some(Command::Linearize(a)) => {
            if let Ok(c) = a.flight.condition() {
                check_condition(&c);
            }
            let _ = flightlin::cli::tools::check_linearize_options(a.format, a.digits, &a.outputs);
        }
        Some(Command::Sweep(a)) => {
            if let Ok(r) = Range::parse("--speed", &a.speed) {
                check_range(&r);
            }
            if let Ok(r) = Range::parse("--altitude", &a.altitude) {
                check_range(&r);
            }
        }
        Some(Command::Tf(a)) => {
            let _ = format!("{a:?}");
        }
        Some(Command::Plot(a)) => {
            if let flightlin::cli::tools::PlotKind::Response(r) = &a.kind {
                let _ = flightlin::cli::tools::response_signal(r);
            }
        }
        _ => {}
    }
});
