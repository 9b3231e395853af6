//! The `tf` and `plot` subcommands, and the export formats of `linearize`
//! (`--format csv|markdown|latex|matlab|python`).
//!
//! ```text
//! flightlin linearize [FILE] --format csv|markdown|latex|matlab|python [--digits N] [--outputs Va,alpha,...]
//! flightlin tf [FILE] --output q --input de [--full] [--digits N] [--format text|json]
//! flightlin plot poles    [FILE] -o PATH
//! flightlin plot response [FILE] -o PATH [--input de] [--signal doublet|step|impulse] [--amplitude RAD] ...
//! flightlin plot shape    [FILE] -o PATH --mode "dutch roll"
//! flightlin plot sweep    [FILE] -o PATH --mode "short period" --from 35 --to 105 [--steps 14]
//! ```
//!
//! Option values that do not parse (an unknown output, control or format
//! name, a number that is not finite or out of range) are usage errors of
//! clap (exit status 2, the message names the option and the valid values);
//! values that are wrong only in combination (`--digits` with a lossless
//! format, `--width` with a step, an unknown mode) are
//! [`Error::InvalidParameter`] naming the option (exit status 2). A plot
//! that cannot be drawn or written is exit status 1 ([`PlotFailure`]): the
//! input was fine, the output failed; no file is left behind.

use super::{exit_status, load_or_default, OutputFormat, EXIT_FAILURE};
use crate::aero::stability_derivatives::DerivativeAircraft;
use crate::analysis::chapter::{self, project_lateral, project_longitudinal, ChapterScaling};
use crate::analysis::linearize::linearize_aircraft;
use crate::analysis::modes::{lateral_modes, longitudinal_modes, Mode};
use crate::analysis::outputs::Output;
use crate::analysis::response::{
    compare_derivative_aircraft, Control, InputSignal, SimulationOptions,
};
use crate::analysis::transfer::{aircraft_transfer_function, format_tf, Reduction};
use crate::error::{Error, Result};
use crate::io::export::{self, ExportFormat};
use crate::io::plot::{
    plot_mode_shape, plot_pole_map, plot_response, plot_sweep, PlotFormat, SweepPoint,
    LATERAL_STATES, LONGITUDINAL_STATES, MAX_PANELS,
};
use crate::model::equations::state;
use clap::{Args, Subcommand, ValueEnum};
use nalgebra::SVector;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

// ---------------------------------------------------------------------------
// option parsers (clap value parsers: errors become usage errors, exit 2)

/// Most significant digits `--digits` accepts (17 round-trip every `f64`).
pub const MAX_DIGITS: usize = 17;

/// Parse `--digits`: an integer from 1 to [`MAX_DIGITS`].
pub fn parse_digits(s: &str) -> std::result::Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if (1..=MAX_DIGITS).contains(&n) => Ok(n),
        _ => Err(format!(
            "`{s}` is not a number of significant digits from 1 to {MAX_DIGITS}"
        )),
    }
}

/// Parse an output name ([`Output::from_name`]: `Va`, `alpha`, `beta`,
/// `gamma`, `hdot`, `nz`, `ny` or a state name).
pub fn parse_output(s: &str) -> std::result::Result<Output, String> {
    Output::from_name(s.trim()).map_err(reason_of)
}

/// Parse a control name ([`Control::from_name`]: `dT`, `de`, `da`, `dr` or
/// `throttle`, `elevator`, `aileron`, `rudder`).
pub fn parse_control(s: &str) -> std::result::Result<Control, String> {
    Control::from_name(s).map_err(reason_of)
}

/// Parse a finite number.
pub fn parse_finite(s: &str) -> std::result::Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(v) => Err(format!("must be finite, got {v}")),
        Err(_) => Err(format!("`{s}` is not a number")),
    }
}

/// Parse a finite number `> 0`.
pub fn parse_positive(s: &str) -> std::result::Result<f64, String> {
    let v = parse_finite(s)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(format!("must be > 0, got {v}"))
    }
}

/// Parse a finite number `>= 0`.
pub fn parse_non_negative(s: &str) -> std::result::Result<f64, String> {
    let v = parse_finite(s)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(format!("must be >= 0, got {v}"))
    }
}

fn reason_of(e: Error) -> String {
    match e {
        Error::InvalidParameter { reason, .. } => reason,
        other => other.to_string(),
    }
}

fn invalid(option: &str, reason: impl Into<String>) -> Error {
    Error::InvalidParameter {
        field: option.into(),
        reason: reason.into(),
    }
}

// ---------------------------------------------------------------------------
// linearize --format ...

/// Output formats of `flightlin linearize`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LinearizeFormat {
    /// Labelled matrices, for people (at most 100 columns).
    Text,
    /// The JSON schema of [`crate::io::report`], for programs.
    Json,
    /// CSV, one block per matrix and model, lossless ([`export::to_csv`]).
    Csv,
    /// Markdown tables ([`export::to_markdown`]).
    #[value(alias = "md")]
    Markdown,
    /// LaTeX `bmatrix` equations ([`export::to_latex`]).
    #[value(alias = "tex")]
    Latex,
    /// A MATLAB/Octave script building `ss` objects ([`export::to_matlab`]).
    #[value(alias = "octave")]
    Matlab,
    /// A Python script building `control.ss` objects ([`export::to_python`]).
    #[value(alias = "py")]
    Python,
}

impl LinearizeFormat {
    /// The export format behind this format; `None` for the report formats
    /// `text` and `json`.
    pub fn export_format(self) -> Option<ExportFormat> {
        match self {
            LinearizeFormat::Text | LinearizeFormat::Json => None,
            LinearizeFormat::Csv => Some(ExportFormat::Csv),
            LinearizeFormat::Markdown => Some(ExportFormat::Markdown),
            LinearizeFormat::Latex => Some(ExportFormat::Latex),
            LinearizeFormat::Matlab => Some(ExportFormat::Matlab),
            LinearizeFormat::Python => Some(ExportFormat::Python),
        }
    }

    /// True for the text views that take `--digits` (Markdown, LaTeX).
    pub fn takes_digits(self) -> bool {
        matches!(self, LinearizeFormat::Markdown | LinearizeFormat::Latex)
    }

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            LinearizeFormat::Text => "text",
            LinearizeFormat::Json => "json",
            LinearizeFormat::Csv => "csv",
            LinearizeFormat::Markdown => "markdown",
            LinearizeFormat::Latex => "latex",
            LinearizeFormat::Matlab => "matlab",
            LinearizeFormat::Python => "python",
        }
    }
}

/// Check that `--digits` and `--outputs` are given only with formats that
/// use them: `--digits` with `markdown` and `latex`, `--outputs` with the
/// export formats (not with the `text` and `json` reports).
pub fn check_linearize_options(
    format: LinearizeFormat,
    digits: Option<usize>,
    outputs: &[Output],
) -> Result<()> {
    if digits.is_some() && !format.takes_digits() {
        return Err(invalid(
            "--digits",
            format!(
                "applies only to the text views --format markdown and latex; --format {} is {}",
                format.name(),
                if format.export_format().is_some() {
                    "always lossless (17 significant digits where needed)"
                } else {
                    "the report, printed as it is"
                }
            ),
        ));
    }
    if !outputs.is_empty() && format.export_format().is_none() {
        return Err(invalid(
            "--outputs",
            format!(
                "applies only to the exports --format csv, markdown, latex, matlab and python, not to --format {}",
                format.name()
            ),
        ));
    }
    Ok(())
}

/// The exports of `flightlin linearize --format csv|markdown|latex|matlab|
/// python`: [`export::aircraft_models`] (`full` with the outputs `outputs`,
/// every output when empty, and `lon`, `lat` when the reference decouples)
/// through [`export::export`]. `digits` only for Markdown and LaTeX.
pub fn export_linearization(
    ac: &DerivativeAircraft,
    format: ExportFormat,
    digits: Option<usize>,
    outputs: &[Output],
) -> Result<String> {
    let models = export::aircraft_models(ac, outputs)?;
    let refs: Vec<(&str, &crate::analysis::outputs::StateSpace)> =
        models.iter().map(|(n, m)| (n.as_str(), m)).collect();
    let mut s = export::export(&refs, format, digits)?;
    if !s.ends_with('\n') {
        s.push('\n');
    }
    Ok(s)
}

// ---------------------------------------------------------------------------
// tf

/// Arguments of `flightlin tf`.
#[derive(Debug, Args)]
pub struct TfArgs {
    /// Aircraft file (.toml or .json); the built-in default aircraft when omitted.
    pub file: Option<PathBuf>,
    /// The output y of y(s)/u(s): Va, alpha, beta, gamma, hdot, nz, ny, or a
    /// state U, V, W, p, q, r, phi, theta, psi (body axes, SI, rad).
    #[arg(long, value_parser = parse_output, value_name = "NAME")]
    pub output: Output,
    /// The input u: dT, de, da, dr (or throttle, elevator, aileron, rudder).
    #[arg(long, value_parser = parse_control, value_name = "NAME")]
    pub input: Control,
    /// Keep every state of the 9-state model (denominator det(sI - A));
    /// by default states structurally unreachable from the input or
    /// unobservable at the output are removed (their modes cancel exactly).
    #[arg(long)]
    pub full: bool,
    /// Significant digits of the text output (1 to 17; 17 is lossless); 6
    /// when omitted (`crate::text::human`).
    #[arg(long, value_parser = parse_digits, value_name = "N")]
    pub digits: Option<usize>,
    /// Output format (`json`: numbers lossless; see `TransferFunction::to_json`).
    #[arg(long, value_enum, default_value_t = OutputFormat::Text)]
    pub format: OutputFormat,
}

/// `flightlin tf`: the transfer function `output(s)/input(s)` of the full
/// model at the reference ([`aircraft_transfer_function`]), as
/// [`format_tf`] or JSON.
pub fn tf(args: &TfArgs) -> Result<String> {
    if args.digits.is_some() && args.format == OutputFormat::Json {
        return Err(invalid(
            "--digits",
            "applies only to --format text; the JSON output is always lossless",
        ));
    }
    let (ac, _) = load_or_default(&args.file)?;
    let reduction = if args.full {
        Reduction::Full
    } else {
        Reduction::Structural
    };
    let t = aircraft_transfer_function(&ac, args.output.name(), args.input.name(), reduction)?;
    Ok(match args.format {
        // the text view for people: 6 significant digits unless --digits
        OutputFormat::Text => format_tf(&t, Some(args.digits.unwrap_or(crate::text::HUMAN_DIGITS))),
        OutputFormat::Json => format!("{}\n", t.to_json()),
    })
}

// ---------------------------------------------------------------------------
// plot

/// A failed plot command and the exit status it gives: 1 when the plot
/// could not be drawn or written ([`Error::File`] from [`crate::io::plot`]), the
/// status of [`exit_status`] otherwise.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotFailure {
    /// What went wrong.
    pub error: Error,
    /// The exit status.
    pub status: u8,
}

impl From<Error> for PlotFailure {
    fn from(error: Error) -> Self {
        let status = exit_status(&error);
        Self { error, status }
    }
}

/// The result of a plot command.
pub type PlotResult<T> = std::result::Result<T, PlotFailure>;

/// Arguments of `flightlin plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// The kind of plot.
    #[command(subcommand)]
    pub kind: PlotKind,
}

/// The kinds of plot.
#[derive(Debug, Subcommand)]
pub enum PlotKind {
    /// Pole map: the eigenvalues of the chapter's longitudinal and lateral
    /// forms, each labelled with its mode (real part 1/s, imaginary rad/s).
    Poles(PolesArgs),
    /// Nonlinear against linear time response to a doublet, step or impulse
    /// on one control; also prints the table of their differences.
    Response(ResponseArgs),
    /// Mode-shape phasor diagram of one mode.
    Shape(ShapeArgs),
    /// Natural frequency and damping ratio of one or more modes across the
    /// reference speed; also prints the points.
    ///
    /// At each reference speed V the aircraft is the file's with the speed
    /// changed (mass, density, alpha0, theta0 held), and flightlin
    /// recomputes the reference coefficients CX0, CZ0, Cm0 so that
    /// each point is an equilibrium. The lift coefficient CL0 = CX0
    /// sin(alpha0) - CZ0 cos(alpha0) (m g / (qbar S) in level flight) then
    /// changes with the dynamic pressure, and with it, as examples/modes.rs
    /// does, the derivatives that contain it (Nelson 1998, table 3.3,
    /// stability axes): CZ_u = -(CL_u + 2 CL0) is shifted by -2 dCL0 and
    /// CX_alpha = CL0 - CD_alpha by +dCL0, dCL0 = CL0(V) - CL0(Vref), so
    /// that the file's values hold at its own speed. Every other derivative
    /// is held at its value in the file.
    Sweep(SweepArgs),
}

/// Options of every plot.
#[derive(Debug, Args)]
pub struct PlotCommon {
    /// Aircraft file (.toml or .json); the built-in default aircraft when omitted.
    pub file: Option<PathBuf>,
    /// The plot file: .svg (the default; `.svg` is appended to a path without
    /// an extension) or .png, 800x600. Its directory must exist.
    #[arg(short = 'o', long = "output", value_name = "PATH")]
    pub output: PathBuf,
    /// Title of the plot (default: the aircraft's name and what is shown).
    #[arg(long)]
    pub title: Option<String>,
}

/// Arguments of `flightlin plot poles`.
#[derive(Debug, Args)]
pub struct PolesArgs {
    /// File, output path and title.
    #[command(flatten)]
    pub common: PlotCommon,
    /// The flight condition, for the 12-state model of a nonlinear aircraft
    /// (`--speed V --altitude H ... --twelve-state`).
    #[command(flatten)]
    pub flight: crate::cli::flight::FlightArgs,
}

/// The time shape of the input of `flightlin plot response`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SignalKind {
    /// +amplitude for --width s, then -amplitude for --width s.
    Doublet,
    /// amplitude from --start on.
    Step,
    /// A rectangular pulse of area --amplitude (unit times s) and duration --width.
    Impulse,
}

/// Default doublet half-width (s).
pub const DEFAULT_DOUBLET_WIDTH: f64 = 0.5;
/// Default impulse pulse width (s).
pub const DEFAULT_IMPULSE_WIDTH: f64 = 0.05;
/// Default amplitude of a control surface (rad): 1 degree.
pub const DEFAULT_SURFACE_AMPLITUDE: f64 = std::f64::consts::PI / 180.0;
/// Default amplitude of the throttle (fraction of full throttle).
pub const DEFAULT_THROTTLE_AMPLITUDE: f64 = 0.05;
/// Longest simulated time of `plot response` (s).
pub const MAX_DURATION: f64 = 3600.0;

/// Arguments of `flightlin plot response`.
#[derive(Debug, Args)]
pub struct ResponseArgs {
    /// File, output path and title.
    #[command(flatten)]
    pub common: PlotCommon,
    /// The control moved: dT, de, da, dr (or throttle, elevator, aileron, rudder).
    #[arg(long, value_parser = parse_control, default_value = "de", value_name = "NAME")]
    pub input: Control,
    /// Time shape of the input perturbation.
    #[arg(long, value_enum, default_value_t = SignalKind::Doublet)]
    pub signal: SignalKind,
    /// Amplitude in the control's unit (rad for de, da, dr; fraction of full
    /// throttle for dT); for an impulse, the pulse area (rad s, or s).
    /// Default: 1 deg (0.017453 rad) for a surface, 0.05 for the throttle;
    /// for an impulse that times --width.
    #[arg(long, value_parser = parse_finite, allow_negative_numbers = true, value_name = "RAD")]
    pub amplitude: Option<f64>,
    /// The amplitude of a surface in degrees instead (impulse: deg s).
    #[arg(long, value_parser = parse_finite, allow_negative_numbers = true,
          conflicts_with = "amplitude", value_name = "DEG")]
    pub amplitude_deg: Option<f64>,
    /// Time the input starts (s).
    #[arg(long, value_parser = parse_non_negative, default_value_t = 1.0, allow_negative_numbers = true, value_name = "S")]
    pub start: f64,
    /// Doublet: duration of each half (s, default 0.5); impulse: pulse
    /// duration (s, default 0.05, keep it below the fastest time constant).
    #[arg(long, value_parser = parse_positive, allow_negative_numbers = true, value_name = "S")]
    pub width: Option<f64>,
    /// Simulated time (s, at most 3600).
    #[arg(long, value_parser = parse_positive, default_value_t = 20.0, allow_negative_numbers = true, value_name = "S")]
    pub duration: f64,
    /// States to plot, comma-separated, 1 to 6 of U, V, W, p, q, r, phi,
    /// theta, psi (default: U, W, q, theta for dT and de; V, p, r, phi for
    /// da and dr).
    #[arg(long, value_delimiter = ',', value_name = "NAMES")]
    pub states: Vec<String>,
}

/// Arguments of `flightlin plot shape`.
#[derive(Debug, Args)]
pub struct ShapeArgs {
    /// File, output path and title.
    #[command(flatten)]
    pub common: PlotCommon,
    /// The mode, by name: short period, phugoid, dutch roll, roll, spiral,
    /// heading (or the names `flightlin modes` prints; case and `_`/`-` for
    /// spaces do not matter).
    #[arg(long, value_name = "NAME")]
    pub mode: String,
}

/// Largest `--steps` of `plot sweep`.
pub const MAX_STEPS: usize = 1000;

/// Arguments of `flightlin plot sweep` (see [`PlotKind::Sweep`] for how the
/// aircraft changes with speed).
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// File, output path and title.
    #[command(flatten)]
    pub common: PlotCommon,
    /// The mode(s) to follow (repeat the option for more than one): short
    /// period, phugoid, dutch roll, roll, spiral.
    #[arg(long, value_name = "NAME", required = true)]
    pub mode: Vec<String>,
    /// First reference speed (m/s).
    #[arg(long, value_parser = parse_positive, allow_negative_numbers = true, value_name = "M/S")]
    pub from: f64,
    /// Last reference speed (m/s), above --from.
    #[arg(long, value_parser = parse_positive, allow_negative_numbers = true, value_name = "M/S")]
    pub to: f64,
    /// Number of equal speed steps from --from to --to (N + 1 speeds, both
    /// ends included; 1 to 1000).
    #[arg(long, default_value_t = 20, value_name = "N")]
    pub steps: usize,
}

/// `flightlin plot KIND`: draw the plot, write it, and return the path
/// written (one line), followed for `response` by the difference table and
/// for `sweep` by the points plotted.
pub fn plot(args: &PlotArgs) -> PlotResult<String> {
    match &args.kind {
        PlotKind::Poles(a) => plot_poles(a),
        PlotKind::Response(a) => plot_response_cmd(a),
        PlotKind::Shape(a) => plot_shape(a),
        PlotKind::Sweep(a) => plot_sweep_cmd(a),
    }
}

/// The path a plot will be written to, checked before any work: the
/// extension (`.svg`, `.png`, none) is an input error (exit 2); a directory
/// that does not exist is an output failure (exit 1).
pub fn plot_target(path: &Path) -> PlotResult<PathBuf> {
    let (_, target) = PlotFormat::resolve(path).map_err(|e| match e {
        Error::InvalidParameter { reason, .. } => PlotFailure::from(invalid("--output", reason)),
        other => PlotFailure::from(other),
    })?;
    let dir = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !dir.is_dir() {
        return Err(PlotFailure {
            error: Error::File {
                path: target.display().to_string(),
                reason: format!(
                    "cannot write the plot: the directory {} does not exist or is not a directory",
                    dir.display()
                ),
            },
            status: EXIT_FAILURE,
        });
    }
    Ok(target)
}

/// The result of a `crate::io::plot` call: its [`Error::File`] (the plot could
/// not be drawn or written) is exit status 1, anything else as usual.
fn written(r: Result<PathBuf>) -> PlotResult<PathBuf> {
    r.map_err(|e| match e {
        e @ Error::File { .. } => PlotFailure {
            error: e,
            status: EXIT_FAILURE,
        },
        other => PlotFailure::from(other),
    })
}

/// The named modes of the chapter's longitudinal and lateral forms at the
/// reference of `ac`, which must decouple.
pub fn decoupled_modes(ac: &DerivativeAircraft) -> Result<(Vec<Mode>, Vec<Mode>)> {
    ac.validate()?;
    let lin = linearize_aircraft(&ac.rigid_aircraft(), &ac.reference.x0(), &SVector::zeros())?;
    let sc = ChapterScaling::of(ac);
    if !chapter::decouples(&lin, &sc) {
        return Err(invalid(
            "reference",
            format!(
                "the reference does not decouple (largest coupling entry {:e}); modes are named in the decoupled forms (2.102), (2.109)",
                chapter::max_coupling(&lin, &sc)
            ),
        ));
    }
    let lon = project_longitudinal(&lin, &sc)?;
    let lat = project_lateral(&lin, &sc)?;
    Ok((longitudinal_modes(&lon), lateral_modes(&lat)))
}

fn normalize_name(s: &str) -> String {
    s.trim()
        .to_lowercase()
        .replace(['_', '-'], " ")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

/// The mode named `name` ([`normalize_name`]d: case, `_` and `-` do not
/// matter); the first one when a name appears twice (two aperiodic roots).
fn find_mode<'a>(modes: &'a [Mode], name: &str) -> Option<&'a Mode> {
    let want = normalize_name(name);
    modes.iter().find(|m| normalize_name(&m.name) == want)
}

fn mode_names(modes: &[Mode]) -> String {
    let mut v: Vec<&str> = Vec::new();
    for m in modes {
        if !v.contains(&m.name.as_str()) {
            v.push(&m.name);
        }
    }
    v.join(", ")
}

fn plot_poles(a: &PolesArgs) -> PlotResult<String> {
    let target = plot_target(&a.common.output)?;
    if a.flight.twelve_state {
        let file = a
            .common
            .file
            .as_ref()
            .filter(|f| crate::cli::flight::is_nonlinear_file(f))
            .ok_or_else(|| {
                invalid(
                    "--twelve-state",
                    "the 12-state model needs a nonlinear (build-up) aircraft file, e.g. aircraft/trainer.toml",
                )
            })?;
        let ac = crate::cli::flight::load_nonlinear(file)?;
        let r = crate::cli::modes::twelve_state_report(&ac, &a.flight.condition()?)?;
        let title = a.common.title.clone().unwrap_or_else(|| {
            format!(
                "{}: poles of the 12-state model ({})",
                r.aircraft, r.condition
            )
        });
        let p = written(plot_pole_map(
            &target,
            &title,
            &[
                ("longitudinal", &r.modes.longitudinal),
                ("lateral", &r.modes.lateral),
                ("position (neutral)", &r.modes.position),
            ],
        ))?;
        return Ok(format!("{}\n", p.display()));
    }
    if a.flight.any() {
        return Err(invalid(
            "--speed",
            "flight-condition options of `plot poles` apply to the 12-state model only: add --twelve-state and give a nonlinear aircraft file",
        )
        .into());
    }
    let (ac, _) = load_or_default(&a.common.file)?;
    let (lon, lat) = decoupled_modes(&ac)?;
    let title = a
        .common
        .title
        .clone()
        .unwrap_or_else(|| format!("{}: poles of the linearized model", ac.name));
    let p = written(plot_pole_map(
        &target,
        &title,
        &[("longitudinal", &lon), ("lateral", &lat)],
    ))?;
    Ok(format!("{}\n", p.display()))
}

fn plot_shape(a: &ShapeArgs) -> PlotResult<String> {
    let target = plot_target(&a.common.output)?;
    let (ac, _) = load_or_default(&a.common.file)?;
    let (lon, lat) = decoupled_modes(&ac)?;
    let all: Vec<Mode> = lon.into_iter().chain(lat).collect();
    let m = find_mode(&all, &a.mode).ok_or_else(|| {
        PlotFailure::from(invalid(
            "--mode",
            format!(
                "no mode `{}` at the reference of {}; its modes are {}",
                a.mode,
                ac.name,
                mode_names(&all)
            ),
        ))
    })?;
    let title = a
        .common
        .title
        .clone()
        .unwrap_or_else(|| format!("{}: {} mode shape", ac.name, m.name));
    let p = written(plot_mode_shape(&target, &title, m))?;
    Ok(format!("{}\n", p.display()))
}

/// The input signal of `plot response` from its options (defaults
/// resolved); errors name the option.
pub fn response_signal(a: &ResponseArgs) -> Result<InputSignal> {
    let c = a.input;
    let width = match (a.signal, a.width) {
        (SignalKind::Step, Some(_)) => {
            return Err(invalid(
                "--width",
                "does not apply to --signal step (only to doublet and impulse)",
            ))
        }
        (SignalKind::Step, None) => 0.0,
        (SignalKind::Doublet, w) => w.unwrap_or(DEFAULT_DOUBLET_WIDTH),
        (SignalKind::Impulse, w) => w.unwrap_or(DEFAULT_IMPULSE_WIDTH),
    };
    let amplitude = match (a.amplitude, a.amplitude_deg) {
        (Some(v), _) => v,
        (None, Some(d)) => {
            if c == Control::Throttle {
                return Err(invalid(
                    "--amplitude-deg",
                    "the throttle dT is a fraction of full throttle, not an angle: use --amplitude",
                ));
            }
            d.to_radians()
        }
        (None, None) => {
            let base = if c == Control::Throttle {
                DEFAULT_THROTTLE_AMPLITUDE
            } else {
                DEFAULT_SURFACE_AMPLITUDE
            };
            if a.signal == SignalKind::Impulse {
                base * width
            } else {
                base
            }
        }
    };
    if a.duration > MAX_DURATION {
        return Err(invalid(
            "--duration",
            format!("at most {MAX_DURATION} s, got {}", a.duration),
        ));
    }
    if a.start >= a.duration {
        return Err(invalid(
            "--start",
            format!(
                "the input starts at {} s, not before the end of the simulation (--duration {} s)",
                a.start, a.duration
            ),
        ));
    }
    let sig = match a.signal {
        SignalKind::Step => InputSignal::step(c, amplitude, a.start),
        SignalKind::Impulse => InputSignal::impulse(c, amplitude, a.start, width),
        SignalKind::Doublet => InputSignal::doublet(c, amplitude, a.start, width),
    };
    sig.validate()
        .map_err(|e| match e {
            Error::InvalidParameter { field, reason } => invalid(&format!("--{field}"), reason),
            other => other,
        })
        .map(|_| sig)
}

/// The state indices of `--states` (defaults by control); errors name the
/// option.
pub fn response_states(names: &[String], control: Control) -> Result<Vec<usize>> {
    if names.is_empty() {
        return Ok(match control {
            Control::Throttle | Control::Elevator => LONGITUDINAL_STATES.to_vec(),
            Control::Aileron | Control::Rudder => LATERAL_STATES.to_vec(),
        });
    }
    let mut out = Vec::new();
    for n in names {
        let n = n.trim();
        let i = state::NAMES.iter().position(|s| *s == n).ok_or_else(|| {
            invalid(
                "--states",
                format!(
                    "`{n}` is not a state; the states are {}",
                    state::NAMES.join(", ")
                ),
            )
        })?;
        if out.contains(&i) {
            return Err(invalid("--states", format!("`{n}` is given twice")));
        }
        out.push(i);
    }
    if out.len() > MAX_PANELS {
        return Err(invalid(
            "--states",
            format!("at most {MAX_PANELS} states, got {}", out.len()),
        ));
    }
    Ok(out)
}

fn plot_response_cmd(a: &ResponseArgs) -> PlotResult<String> {
    let target = plot_target(&a.common.output)?;
    let sig = response_signal(a)?;
    let states = response_states(&a.states, a.input)?;
    let (ac, _) = load_or_default(&a.common.file)?;
    let opts = SimulationOptions {
        duration: a.duration,
        output_interval: (a.duration / 1000.0).max(0.02),
        ..Default::default()
    };
    let cmp = compare_derivative_aircraft(&ac, &sig, &opts)?;
    let title = a
        .common
        .title
        .clone()
        .unwrap_or_else(|| format!("{}: nonlinear vs linear response", ac.name));
    let p = written(plot_response(&target, &title, &cmp, &states))?;
    Ok(format!(
        "{}\n\nnonlinear minus linear response ({}):\n{}",
        p.display(),
        ac.name,
        cmp.difference_table()
    ))
}

/// The lift coefficient of the reference, `CL0 = CX0 sin(alpha0) - CZ0
/// cos(alpha0)`, from the reference coefficients that make the reference
/// an equilibrium ([`DerivativeAircraft::reference_coefficients`]).
pub fn reference_lift_coefficient(ac: &DerivativeAircraft) -> f64 {
    let (cf0, _) = ac.reference_coefficients();
    let (s, c) = ac.reference.alpha.sin_cos();
    cf0[0] * s - cf0[2] * c
}

/// The aircraft of `ac` at the reference speed `speed` (m/s), as
/// [`PlotKind::Sweep`] describes: the reference coefficients recomputed by the
/// crate, `CZ_u` shifted by `-2 dCL0` and `CX_alpha` by `+dCL0`.
pub fn at_speed(ac: &DerivativeAircraft, speed: f64) -> Result<DerivativeAircraft> {
    let cl0_ref = reference_lift_coefficient(ac);
    let mut a = ac.clone();
    a.reference.speed = speed;
    a.reference.validate()?;
    let d = reference_lift_coefficient(&a) - cl0_ref;
    let czu = ac.derivatives.get("CZ_u").unwrap_or(0.0);
    let cxa = ac.derivatives.get("CX_alpha").unwrap_or(0.0);
    a.derivatives.set("CZ_u", czu - 2.0 * d)?;
    a.derivatives.set("CX_alpha", cxa + d)?;
    Ok(a)
}

fn plot_sweep_cmd(a: &SweepArgs) -> PlotResult<String> {
    let target = plot_target(&a.common.output)?;
    if a.from >= a.to {
        return Err(invalid(
            "--to",
            format!(
                "the last speed ({} m/s) must be above --from ({} m/s)",
                a.to, a.from
            ),
        )
        .into());
    }
    if !(1..=MAX_STEPS).contains(&a.steps) {
        return Err(invalid(
            "--steps",
            format!("must be from 1 to {MAX_STEPS}, got {}", a.steps),
        )
        .into());
    }
    let (ac, _) = load_or_default(&a.common.file)?;
    let names: Vec<String> = {
        // the names as the crate spells them, checked at the file's reference
        let (lon, lat) = decoupled_modes(&ac)?;
        let all: Vec<Mode> = lon.into_iter().chain(lat).collect();
        let mut v: Vec<String> = Vec::new();
        for n in &a.mode {
            let name = match find_mode(&all, n) {
                Some(m) => m.name.clone(),
                None => {
                    // allow a mode that exists only elsewhere in the sweep
                    let want = normalize_name(n);
                    if !KNOWN_MODES.contains(&want.as_str()) {
                        return Err(invalid(
                            "--mode",
                            format!(
                                "no mode `{n}`; the modes at the reference of {} are {}",
                                ac.name,
                                mode_names(&all)
                            ),
                        )
                        .into());
                    }
                    want
                }
            };
            if !v.contains(&name) {
                v.push(name);
            }
        }
        v
    };
    let mut series: Vec<(String, Vec<SweepPoint>, Vec<f64>)> = names
        .iter()
        .map(|n| (n.clone(), Vec::new(), Vec::new()))
        .collect();
    for k in 0..=a.steps {
        let v = a.from + (a.to - a.from) * k as f64 / a.steps as f64;
        let at = at_speed(&ac, v)?;
        let (lon, lat) = decoupled_modes(&at)?;
        for (name, pts, missing) in series.iter_mut() {
            match find_mode(&lon, name).or_else(|| find_mode(&lat, name)) {
                Some(m) if m.wn.is_finite() && m.zeta.is_finite() => pts.push((v, m.wn, m.zeta)),
                _ => missing.push(v),
            }
        }
    }
    if let Some((n, _, _)) = series.iter().find(|s| s.1.is_empty()) {
        return Err(invalid(
            "--mode",
            format!(
                "the mode `{n}` is not found at any speed from {} to {} m/s",
                a.from, a.to
            ),
        )
        .into());
    }
    let title = a.common.title.clone().unwrap_or_else(|| {
        format!(
            "{}: {} across speed",
            ac.name,
            series
                .iter()
                .map(|s| s.0.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        )
    });
    let plotted: Vec<(&str, &[SweepPoint])> = series
        .iter()
        .map(|(n, p, _)| (n.as_str(), p.as_slice()))
        .collect();
    let p = written(plot_sweep(
        &target,
        &title,
        "reference speed Vref",
        "m/s",
        &plotted,
    ))?;
    let mut s = format!("{}\n\n", p.display());
    let _ = writeln!(
        s,
        "{}: modes across the reference speed (CZ_u, CX_alpha follow CL0 = {:.6} at Vref = {} m/s; see --help)",
        ac.name,
        reference_lift_coefficient(&ac),
        ac.reference.speed
    );
    let _ = writeln!(
        s,
        "{:<24} {:>12} {:>14} {:>12}",
        "mode", "Vref (m/s)", "wn (rad/s)", "zeta"
    );
    for (name, pts, missing) in &series {
        for (v, wn, z) in pts {
            let _ = writeln!(s, "{name:<24} {v:>12.4} {wn:>14.6} {z:>12.6}");
        }
        if !missing.is_empty() {
            let list: Vec<String> = missing.iter().map(|v| format!("{v:.4}")).collect();
            let _ = writeln!(
                s,
                "{name:<24} not found (named otherwise) at Vref = {} m/s",
                list.join(", ")
            );
        }
    }
    Ok(s)
}

/// The mode names the crate gives ([`crate::analysis::modes`]), normalized.
const KNOWN_MODES: [&str; 12] = [
    "short period",
    "phugoid",
    "short period (aperiodic)",
    "phugoid (aperiodic)",
    "dutch roll",
    "roll",
    "spiral",
    "heading",
    "roll spiral oscillation",
    "dutch roll (aperiodic)",
    "lateral oscillation",
    "lateral (real)",
];
