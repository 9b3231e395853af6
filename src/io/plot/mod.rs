//! Plots with `plotters`: pole maps, linear versus nonlinear time
//! responses, mode-shape phasor diagrams and parameter sweeps.
//!
//! Every plot is [`WIDTH`] x [`HEIGHT`] pixels (800 x 600), with a title,
//! axes labelled with their units and a legend. The format follows the
//! file extension: `.svg` (the default; a path without an extension gets
//! `.svg` appended) or `.png`; any other extension is refused. Each function
//! returns the path it wrote.
//!
//! **No partial files.** The plot is drawn in memory, written to a hidden
//! temporary file in the target directory and renamed onto the target, so
//! a failure (a missing or unwritable directory, a full disk, bad data)
//! leaves no file behind and an existing target untouched. The directory
//! must exist: it is not created.
//!
//! Text is laid out with DejaVu Sans, embedded in the crate
//! (`assets/DejaVuSans.ttf`, Bitstream Vera licence,
//! `assets/DejaVuSans-LICENSE.txt`), so PNG output needs no system fonts;
//! SVG output names the `sans-serif` family and lets the viewer pick it.
//!
//! **Units.** Response plots show `U, V, W` in m/s and convert angles and
//! rates to degrees (`deg`, `deg/s`) for reading; pole maps show the real
//! part in 1/s and the imaginary part in rad/s; mode shapes are in the
//! units of the [`Mode`] (state unit per unit of the normalizing state).

#[cfg(doc)]
use crate::analysis::modes::Mode;

mod draw;
mod poles;
mod response;
mod shape;
mod sweep;

pub use draw::{PlotFormat, HEIGHT, WIDTH};
pub use poles::plot_pole_map;
pub use response::{display_unit, plot_response, LATERAL_STATES, LONGITUDINAL_STATES, MAX_PANELS};
pub use shape::{plot_mode_shape, state_unit};
pub use sweep::{plot_sweep, SweepPoint, SweepSeries};
