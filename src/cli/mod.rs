//! The command-line interface of the `flightlin` binary (clap derive).
//!
//! ```text
//! flightlin                                   linearize the built-in default aircraft (text)
//! flightlin linearize [FILE] [--format text|json|csv|markdown|latex|matlab|python]
//!                     [--digits N] [--outputs Va,alpha,...]
//! flightlin tf [FILE] --output q --input de [--full] [--digits N] [--format text|json]
//! flightlin plot poles|response|shape|sweep [FILE] -o PATH [kind options]
//! flightlin modes [FILE] [--format text|json] [--class I] [--category B]
//! flightlin modes NONLINEAR.toml --speed V --altitude H [condition options] --twelve-state
//! flightlin sensitivities [FILE] [--top 10]
//! flightlin verify [FILE] --hand HAND.toml | --chapter [--samples 20]
//! ```
//!
//! Each subcommand is one variant of [`Command`] and one function returning
//! the whole of its standard output as a `String` (so nothing reaches
//! stdout when it fails), but for `sweep` without `--out`, which [`run`]
//! streams to stdout row by row (its arguments are checked before the
//! first row; an interrupted one leaves the rows written so far, and
//! `--out` writes all or nothing); [`run`] maps errors to the exit status:
//!
//! * `0`: success;
//! * `1`: a failure that is not the input's fault (writing the output, a
//!   solver that did not converge);
//! * `2`: an input error: a bad command line (clap usage errors included), a
//!   missing, unreadable or invalid aircraft file, an Euler-angle
//!   singularity, a singular `M`.
//!
//! Errors go to standard error as `flightlin: error: MESSAGE`.

use crate::aero::stability_derivatives::DerivativeAircraft;
use crate::error::{Error, Result};
use crate::io::aircraft_file::{
    self, DEFAULT_AIRCRAFT_CITATION, DEFAULT_AIRCRAFT_SOURCE, DEFAULT_AIRCRAFT_TOML,
};
use crate::io::report::linearize_report;
use clap::{Args, Parser, Subcommand, ValueEnum};

pub mod actions;
pub mod codegen;
pub mod flight;
pub mod load;
pub mod modes;
pub mod tools;
use std::ffi::OsString;
use std::io::Write;
use std::path::PathBuf;

/// Exit status: success.
pub const EXIT_OK: u8 = 0;
/// Exit status: a failure that is not an input error.
pub const EXIT_FAILURE: u8 = 1;
/// Exit status: an input error (command line, aircraft file, reference).
pub const EXIT_INPUT: u8 = 2;
/// Exit status of `verify` when a hand entry differs from the exact one.
pub const EXIT_MISMATCH: u8 = 1;
/// Exit status of a run stopped by SIGINT (Ctrl-C) before it finished: 128
/// plus the signal number, as a shell reports it. No output file is left.
pub const EXIT_INTERRUPTED: u8 = 130;

/// `flightlin`: rigid-aircraft flight dynamics and exact dual-number
/// linearization. Without a subcommand, linearizes the built-in default
/// aircraft.
#[derive(Debug, Parser)]
#[command(
    name = "flightlin",
    version,
    about = "Rigid-aircraft flight dynamics: exact dual-number linearization into M x' + K x = U u, \
             x' = A x + B u, and the chapter's decoupled forms",
    long_about = None
)]
pub struct Cli {
    /// The subcommand; none runs `linearize` on the built-in default aircraft.
    #[command(subcommand)]
    pub command: Option<Command>,
    /// For a JSBSim aircraft (`.xml`): the JSBSim root, the folder holding
    /// `aircraft/`, `engine/` and `systems/` (default: found from the
    /// file's place, `ROOT/aircraft/NAME/NAME.xml`).
    #[arg(long, global = true, value_name = "DIR")]
    pub jsbsim_root: Option<std::path::PathBuf>,
    /// For a JSBSim aircraft: hold a property at a value in JSBSim's units,
    /// cutting out what writes it (`--set fcs/flap-cmd-norm=0.5`,
    /// `--set fcs/elevator-pos-rad=-0.02`); repeatable.
    #[arg(long = "set", global = true, value_name = "PROPERTY=VALUE", value_parser = flight::parse_set)]
    pub set: Vec<(String, f64)>,
}

/// The subcommands (more to come: trim, sweep, modes, ...).
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Linearize an aircraft at its reference: full 9-state model, the
    /// chapter's longitudinal and lateral forms (exact and as printed), and
    /// eigenvalues.
    Linearize(LinearizeArgs),
    /// Modes of the decoupled forms (named by their physics), classic
    /// approximations and MIL-F-8785C handling-quality levels.
    Modes(ModesArgs),
    /// Exact eigenvalue sensitivities to every derivative, mass and inertia;
    /// lists the largest for each mode.
    Sensitivities(SensitivitiesArgs),
    /// Check a hand linearization (M, K, U or A, B of the chapter's
    /// longitudinal or lateral form) against the exact one; exit status 1 on
    /// a mismatch. `--chapter` checks the chapter's printed (2.104), (2.111).
    Verify(VerifyArgs),
    /// Transfer function output(s)/input(s) of the full model at the
    /// reference: numerator, denominator, zeros, poles, static gain.
    Tf(tools::TfArgs),
    /// Write a plot (SVG, or PNG for a .png path) and print its path: pole
    /// map, nonlinear-vs-linear response, mode shape, or a speed sweep.
    Plot(tools::PlotArgs),
    /// Trim a nonlinear aircraft (e.g. aircraft/trainer.toml) at a flight
    /// condition: state, controls, residual of each equation, iterations.
    Trim(TrimArgs),
    /// Trim and linearize every point of a speed x altitude grid in parallel,
    /// streaming CSV (or JSON Lines) rows with the eigenvalues of the
    /// (U, W, q, theta) and (V, p, r, phi) blocks; failed points are marked.
    Sweep(flight::SweepArgs),
    /// Write the stability and control derivatives of a nonlinear aircraft
    /// at a trim as a derivative aircraft file (same A and B).
    Derivatives(DerivativesArgs),
    /// The chapter's model as formulas: M, K, U (and A, B) of the
    /// longitudinal or lateral form at the reference (2.92), or the full
    /// 9-state model at a general reference, derived from the residual by
    /// the symbolic scalar; `--errata` the chapter's errata as formulas.
    Symbolic(SymbolicArgs),
    /// Generate C99 or Rust source for one aircraft: its residual, exact
    /// Jacobians M, K, U, A, B and domain check as straight-line code,
    /// traced from the generic model (deterministic: the same file gives
    /// the same bytes).
    Codegen(codegen::CodegenArgs),
    /// The aerodynamic and propulsive forces and moments of an aircraft at
    /// given states (JSON lines in, JSON lines out), with a JSBSim file's
    /// properties: a look inside the model, as JSBSim's property dump.
    Actions(actions::ActionsArgs),
}

/// The form of `flightlin symbolic`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SymbolicFormArg {
    /// `(u, alpha, q, theta)`, `(dT, de)` at (2.92) (2.101).
    Longitudinal,
    /// `(beta, p, r, phi, psi)`, `(da, dr)` at (2.92) (2.108).
    Lateral,
    /// The dimensional 9-state model at a general reference.
    Full,
}

/// The output syntax of `flightlin symbolic`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SymbolicFormatArg {
    /// Aligned matrices under their row and column names.
    Text,
    /// LaTeX bmatrix equations with the chapter's symbols.
    Latex,
    /// One JSON object (formulas as plain infix strings).
    Json,
}

/// Arguments of `flightlin symbolic`.
#[derive(Debug, Args)]
pub struct SymbolicArgs {
    /// Which matrices.
    #[arg(long, value_enum, default_value_t = SymbolicFormArg::Longitudinal)]
    pub form: SymbolicFormArg,
    /// Output syntax.
    #[arg(long, value_enum, default_value_t = SymbolicFormatArg::Text)]
    pub format: SymbolicFormatArg,
    /// Add A = -M^-1 K and B = M^-1 U (longitudinal and lateral forms only).
    #[arg(long)]
    pub ab: bool,
    /// Print the errata of (2.104), (2.111) as formulas: printed, exact,
    /// their difference, and the assumptions that make it vanish.
    #[arg(long)]
    pub errata: bool,
}

/// Arguments of `flightlin trim`.
#[derive(Debug, Args)]
pub struct TrimArgs {
    /// Nonlinear aircraft file (e.g. aircraft/trainer.toml).
    pub file: PathBuf,
    /// The flight condition.
    #[command(flatten)]
    pub flight: flight::FlightArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = OutputFormat::Text)]
    pub format: OutputFormat,
}

/// Arguments of `flightlin derivatives`.
#[derive(Debug, Args)]
pub struct DerivativesArgs {
    /// Nonlinear aircraft file.
    pub file: PathBuf,
    /// The flight condition.
    #[command(flatten)]
    pub flight: flight::FlightArgs,
    /// Write the derivative aircraft here (.toml or .json); standard output
    /// when omitted.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Arguments of `flightlin modes`.
#[derive(Debug, Args)]
pub struct ModesArgs {
    /// Aircraft file (.toml or .json); the built-in default aircraft when omitted.
    pub file: Option<PathBuf>,
    /// Output format (`json`: `{"longitudinal": [MODE...], "lateral": [MODE...]}`).
    #[arg(long, value_enum, default_value_t = OutputFormat::Text)]
    pub format: OutputFormat,
    /// MIL-F-8785C aircraft class: I, II-L, II-C, III, IV.
    #[arg(long, default_value = "I")]
    pub class: String,
    /// MIL-F-8785C flight-phase category: A, B, C.
    #[arg(long, default_value = "B")]
    pub category: String,
    /// For a nonlinear aircraft: the flight condition to trim at first (the
    /// modes are those of its derivative aircraft there, same A and B). With
    /// `--twelve-state`, the modes of the 12-state model there instead
    /// (height, heading, north and east position and the usual ones; JSON
    /// `{"longitudinal", "lateral", "position"}`, shapes over the twelve
    /// states; --class and --category do not apply).
    #[command(flatten)]
    pub flight: flight::FlightArgs,
}

/// Arguments of `flightlin sensitivities`.
#[derive(Debug, Args)]
pub struct SensitivitiesArgs {
    /// Aircraft file (.toml or .json); the built-in default aircraft when omitted.
    pub file: Option<PathBuf>,
    /// For a nonlinear aircraft: the flight condition to trim at first.
    #[command(flatten)]
    pub flight: flight::FlightArgs,
    /// How many parameters to list per mode.
    #[arg(long, default_value_t = 10)]
    pub top: usize,
}

/// Arguments of `flightlin verify`.
#[derive(Debug, Args)]
pub struct VerifyArgs {
    /// Aircraft file (unused by the random-aircraft check; accepted for
    /// symmetry with the other subcommands).
    pub file: Option<PathBuf>,
    /// The hand file (TOML), see `flightlin::io::verify`.
    #[arg(long)]
    pub hand: Option<PathBuf>,
    /// Check the chapter's own printed matrices (2.104), (2.111).
    #[arg(long)]
    pub chapter: bool,
    /// Random aircraft per condition.
    #[arg(long, default_value_t = 20)]
    pub samples: usize,
}

/// Arguments of `flightlin linearize`.
#[derive(Debug, Args)]
pub struct LinearizeArgs {
    /// Aircraft file (.toml or .json); the built-in default aircraft when
    /// omitted.
    pub file: Option<PathBuf>,
    /// Output format: the report (`text`, `json`) or an export of the full
    /// model with outputs and, when the reference decouples, the
    /// longitudinal and lateral ones (`csv`, `markdown`, `latex`, `matlab`,
    /// `python`; numbers lossless unless --digits).
    #[arg(long, value_enum, default_value_t = tools::LinearizeFormat::Text)]
    pub format: tools::LinearizeFormat,
    /// Significant digits of the text views `markdown` and `latex` (1 to
    /// 17); lossless (shortest round-trip) when omitted.
    #[arg(long, value_parser = tools::parse_digits, value_name = "N")]
    pub digits: Option<usize>,
    /// Outputs (rows of C, D) of the exported full model, comma-separated:
    /// Va, alpha, beta, gamma, hdot, nz, ny or a state (U V W p q r phi theta
    /// psi); all of them when omitted. Export formats only.
    #[arg(long, value_delimiter = ',', value_parser = tools::parse_output, value_name = "NAMES")]
    pub outputs: Vec<crate::analysis::outputs::Output>,
    /// The flight condition at which a nonlinear aircraft is trimmed first
    /// (a derivative aircraft is linearized at its file's reference).
    #[command(flatten)]
    pub flight: flight::FlightArgs,
}

/// Output formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum OutputFormat {
    /// Labelled matrices, for people (at most 100 columns).
    Text,
    /// The JSON schema of [`crate::io::report`], for programs.
    Json,
}

/// The exit status of an error: [`EXIT_INPUT`] for everything caused by the
/// input, [`EXIT_FAILURE`] otherwise.
pub fn exit_status(e: &Error) -> u8 {
    match e {
        Error::File { .. }
        | Error::InvalidParameter { .. }
        | Error::EulerSingularity { .. }
        | Error::OutOfRange { .. }
        | Error::SingularMass { .. } => EXIT_INPUT,
        Error::Mismatch { .. } => EXIT_MISMATCH,
        Error::Interrupted { .. } => EXIT_INTERRUPTED,
        _ => EXIT_FAILURE,
    }
}

/// The lines printed first by a run on the built-in default aircraft: which
/// aircraft, from which file, and the source of its data.
pub fn default_aircraft_banner(ac: &DerivativeAircraft) -> String {
    format!(
        "Default aircraft: {}, built in from {DEFAULT_AIRCRAFT_SOURCE}\n\
         Data: {DEFAULT_AIRCRAFT_CITATION}\n\
         (flightlin linearize FILE [--format text|json] for another aircraft; --help for more)\n\n",
        ac.name
    )
}

impl Command {
    /// Run the subcommand; the `String` is its whole standard output.
    pub fn run(&self) -> Result<String> {
        match self {
            Command::Linearize(a) => linearize(a),
            Command::Modes(a) if a.flight.twelve_state => {
                let file = twelve_state_file(&a.file, "modes")?;
                let ac = flight::load_nonlinear(file)?;
                let r = modes::twelve_state_report(&ac, &a.flight.condition()?)?;
                Ok(match a.format {
                    OutputFormat::Text => r.to_text(),
                    OutputFormat::Json => r.to_json_string(),
                })
            }
            Command::Modes(a) => {
                let ac = derivative_or_trimmed(&a.file, &a.flight)?;
                let r = modes::modes_report(
                    &ac,
                    modes::parse_class(&a.class)?,
                    modes::parse_category(&a.category)?,
                )?;
                Ok(match a.format {
                    OutputFormat::Text => r.to_text(),
                    OutputFormat::Json => r.to_json_string(),
                })
            }
            Command::Sensitivities(a) => {
                refuse_twelve_state(
                    &a.flight,
                    "sensitivities are those of the decoupled 9-state forms",
                )?;
                let ac = derivative_or_trimmed(&a.file, &a.flight)?;
                modes::sensitivities_text(&ac, a.top)
            }
            Command::Verify(a) => {
                let hands: Vec<(String, Option<String>)> = match (&a.hand, a.chapter) {
                    (Some(h), false) => vec![(h.display().to_string(), None)],
                    (None, true) => modes::CHAPTER_HAND_FILES
                        .iter()
                        .map(|(p, t)| (p.to_string(), Some(t.to_string())))
                        .collect(),
                    _ => {
                        return Err(Error::InvalidParameter {
                            field: "--hand".into(),
                            reason: "give exactly one of --hand HAND.toml or --chapter".into(),
                        })
                    }
                };
                let (text, clean) = modes::verify_text(&hands, a.samples.max(1))?;
                if clean {
                    Ok(text)
                } else {
                    Err(Error::Mismatch { report: text })
                }
            }
            Command::Tf(a) => tools::tf(a),
            Command::Plot(a) => tools::plot(a).map_err(|f| f.error),
            Command::Trim(a) => {
                refuse_twelve_state(
                    &a.flight,
                    "a trim is the same for the 9- and the 12-state model (linearize or modes it with --twelve-state)",
                )?;
                let ac = flight::load_nonlinear(&a.file)?;
                let cond = a.flight.condition()?;
                let density = a.flight.fixed_density()?;
                flight::trim_output(&ac, &cond, density, a.format == OutputFormat::Json)
            }
            Command::Sweep(a) => flight::sweep_cmd(a),
            Command::Symbolic(a) => {
                use crate::analysis::symbolic::Form;
                use crate::io::symbolic::{symbolic_output, SymbolicFormat, SymbolicRequest};
                symbolic_output(&SymbolicRequest {
                    form: match a.form {
                        SymbolicFormArg::Longitudinal => Form::Longitudinal,
                        SymbolicFormArg::Lateral => Form::Lateral,
                        SymbolicFormArg::Full => Form::Full,
                    },
                    format: match a.format {
                        SymbolicFormatArg::Text => SymbolicFormat::Text,
                        SymbolicFormatArg::Latex => SymbolicFormat::Latex,
                        SymbolicFormatArg::Json => SymbolicFormat::Json,
                    },
                    ab: a.ab,
                    errata: a.errata,
                })
            }
            Command::Codegen(a) => codegen::codegen_cmd(a),
            Command::Actions(a) => actions::actions_cmd(a),
            Command::Derivatives(a) => {
                refuse_twelve_state(
                    &a.flight,
                    "the stability derivatives are those of the chapter's 9-state form (2.65-2.89)",
                )?;
                a.flight.refuse_density("derivatives")?;
                let ac = flight::load_nonlinear(&a.file)?;
                let cond = a.flight.condition()?;
                flight::derivatives_cmd(&ac, &cond, a.out.as_deref())
            }
        }
    }

    /// [`Command::run`] with the exit status of a failure: that of
    /// [`exit_status`], except that a plot that cannot be drawn or written
    /// is [`EXIT_FAILURE`] (an [`Error::File`] naming the plot, not an input
    /// file; see [`tools::PlotFailure`]).
    pub fn run_with_status(&self) -> std::result::Result<String, (Error, u8)> {
        match self {
            Command::Plot(a) => tools::plot(a).map_err(|f| (f.error, f.status)),
            other => other.run().map_err(|e| {
                let s = exit_status(&e);
                (e, s)
            }),
        }
    }
}

/// `--twelve-state` given to a command it does not apply to: a usage error
/// naming the flag and why (it was ignored silently before).
fn refuse_twelve_state(flight: &flight::FlightArgs, why: &str) -> Result<()> {
    if flight.twelve_state {
        return Err(Error::InvalidParameter {
            field: "--twelve-state".into(),
            reason: format!(
                "{why}; the 12-state model is for `linearize` and `modes` (and `plot poles`)"
            ),
        });
    }
    Ok(())
}

/// The file of a `--twelve-state` run: it must be a nonlinear aircraft (the
/// 12-state model needs the density as a function of altitude, which a
/// derivative aircraft, frozen at its reference, does not have).
fn twelve_state_file<'a>(file: &'a Option<PathBuf>, command: &str) -> Result<&'a PathBuf> {
    match file {
        Some(p) if flight::is_nonlinear_file(p) => Ok(p),
        _ => Err(Error::InvalidParameter {
            field: "--twelve-state".into(),
            reason: format!(
                "`{command} --twelve-state` needs a nonlinear aircraft file (e.g. aircraft/trainer.toml) and a flight condition: the 12-state model has the density follow the altitude, a derivative aircraft has it frozen at its reference"
            ),
        }),
    }
}

/// A derivative aircraft: the file's (or the built-in one), or, for a
/// nonlinear aircraft file, its derivative aircraft at the trim of the
/// flight options (which has the same A and B).
pub fn derivative_or_trimmed(
    file: &Option<PathBuf>,
    fl: &flight::FlightArgs,
) -> Result<DerivativeAircraft> {
    if let Some(p) = file {
        if flight::is_nonlinear_file(p) {
            fl.refuse_density("this command")?;
            let ac = flight::load_nonlinear(p)?;
            let cond = fl.condition()?;
            let t = crate::analysis::trim::trim(
                &ac,
                &cond,
                &crate::analysis::trim::TrimOptions::default(),
            )?;
            return crate::analysis::extract::derivative_aircraft(&ac, &t);
        }
    }
    if fl.any() {
        return Err(Error::InvalidParameter {
            field: "--speed".into(),
            reason: "flight-condition options are for nonlinear aircraft; a derivative aircraft has its reference in the file".into(),
        });
    }
    Ok(load_or_default(file)?.0)
}

/// Load the aircraft file, or the built-in default aircraft.
pub fn load_or_default(file: &Option<PathBuf>) -> Result<(DerivativeAircraft, String)> {
    Ok(match file {
        Some(p) => {
            load::refuse_jsbsim_options(p)?;
            (aircraft_file::load(p)?, p.display().to_string())
        }
        None => (
            aircraft_file::default_aircraft()?,
            DEFAULT_AIRCRAFT_SOURCE.to_string(),
        ),
    })
}

/// `flightlin linearize`: load the file (or the default aircraft), linearize
/// it and format the report. Errors after loading are given the file's path.
pub fn linearize(args: &LinearizeArgs) -> Result<String> {
    tools::check_linearize_options(args.format, args.digits, &args.outputs)?;
    if let Some(p) = &args.file {
        if flight::is_nonlinear_file(p) {
            let ac = flight::load_nonlinear(p)?;
            let cond = args.flight.condition()?;
            if args.flight.twelve_state {
                return match args.format {
                    tools::LinearizeFormat::Json => flight::linearize12_at_trim(&ac, &cond, true),
                    _ => flight::linearize12_at_trim(&ac, &cond, false),
                };
            }
            let density = args.flight.fixed_density()?;
            return match args.format {
                tools::LinearizeFormat::Json => flight::linearize_at_trim(&ac, &cond, density, true),
                tools::LinearizeFormat::Text => {
                    flight::linearize_at_trim(&ac, &cond, density, false)
                }
                _ => Err(Error::InvalidParameter {
                    field: "--format".into(),
                    reason: "the export formats are for a derivative aircraft; write one with `flightlin derivatives FILE ... --out D.toml` and linearize that".into(),
                }),
            };
        }
    }
    if args.flight.any() {
        return Err(Error::InvalidParameter {
            field: "--speed".into(),
            reason: "a derivative aircraft is linearized at the reference of its file; flight-condition options are for nonlinear aircraft".into(),
        });
    }
    let (ac, label) = match &args.file {
        Some(p) => {
            load::refuse_jsbsim_options(p)?;
            (aircraft_file::load(p)?, p.display().to_string())
        }
        None => (
            aircraft_file::default_aircraft()?,
            DEFAULT_AIRCRAFT_SOURCE.to_string(),
        ),
    };
    let label_errors = |e: Error| match e {
        e @ Error::File { .. } => e,
        other => Error::File {
            path: label.clone(),
            reason: other.to_string(),
        },
    };
    if let Some(f) = args.format.export_format() {
        return tools::export_linearization(&ac, f, args.digits, &args.outputs)
            .map_err(label_errors);
    }
    let rep = linearize_report(&ac).map_err(label_errors)?;
    Ok(match args.format {
        tools::LinearizeFormat::Json => rep.to_json_string(),
        _ => rep.to_text(),
    })
}

/// The run without arguments: a line naming the default aircraft and its
/// source, then the text report of `linearize` on it.
pub fn default_run() -> Result<String> {
    let ac = aircraft_file::parse(
        DEFAULT_AIRCRAFT_TOML,
        aircraft_file::FileFormat::Toml,
        DEFAULT_AIRCRAFT_SOURCE,
    )?;
    let mut s = default_aircraft_banner(&ac);
    s.push_str(&linearize(&LinearizeArgs {
        file: None,
        format: tools::LinearizeFormat::Text,
        digits: None,
        outputs: Vec::new(),
        flight: flight::FlightArgs {
            speed: None,
            altitude: 0.0,
            gamma: None,
            turn_rate: None,
            bank: None,
            load_factor: None,
            pull_up: None,
            sideslip: None,
            zero_sideslip: false,
            twelve_state: false,
            density: None,
        },
    })?);
    Ok(s)
}

/// Parse `args` (the first is the program name), run, write the output to
/// `out` or the error to `err`, and return the exit status.
pub fn run<I, T>(args: I, out: &mut dyn Write, err: &mut dyn Write) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            return match e.kind() {
                ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
                    let _ = write!(out, "{e}");
                    EXIT_OK
                }
                _ => {
                    let _ = write!(err, "{e}");
                    EXIT_INPUT
                }
            };
        }
    };
    flight::set_jsbsim_options(crate::io::jsbsim::Options {
        root: cli.jsbsim_root.clone(),
        set: cli.set.clone(),
    });
    let result = match &cli.command {
        // a sweep to standard output streams its rows (its memory does not
        // grow with the number of points)
        Some(Command::Sweep(a)) if a.out.is_none() => {
            return match flight::sweep_to_stdout(a, out) {
                Ok(()) => EXIT_OK,
                Err(flight::SweepStreamError::Write(e)) => {
                    let _ = writeln!(err, "flightlin: error: cannot write the output: {e}");
                    EXIT_FAILURE
                }
                Err(flight::SweepStreamError::Sweep(e)) => {
                    let _ = writeln!(err, "flightlin: error: {e}");
                    exit_status(&e)
                }
            };
        }
        Some(c) => c.run_with_status(),
        None => default_run().map_err(|e| {
            let s = exit_status(&e);
            (e, s)
        }),
    };
    match result {
        Ok(text) => match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
            Ok(()) => EXIT_OK,
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => EXIT_OK,
            Err(e) => {
                let _ = writeln!(err, "flightlin: error: cannot write the output: {e}");
                EXIT_FAILURE
            }
        },
        Err((Error::Mismatch { report }, _)) => {
            // the verification report is the output; the status says it failed
            let _ = out.write_all(report.as_bytes());
            let _ = writeln!(
                err,
                "flightlin: verify: some entries differ from the exact linearization"
            );
            EXIT_MISMATCH
        }
        Err((e, status)) => {
            let _ = writeln!(err, "flightlin: error: {e}");
            status
        }
    }
}

/// The binary's entry point: [`run`] on the process's arguments, stdout and
/// stderr.
pub fn main_exit_code() -> std::process::ExitCode {
    let stdout = std::io::stdout();
    let stderr = std::io::stderr();
    let code = run(std::env::args_os(), &mut stdout.lock(), &mut stderr.lock());
    std::process::ExitCode::from(code)
}
