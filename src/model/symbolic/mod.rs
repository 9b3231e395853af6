//! The symbolic scalar: [`Sym`], a handle into an expression graph
//! ([`graph::Graph`]) owned by a [`Trace`], so that the crate's generic
//! model code, run on `Sym` values, records its own formulas.
//!
//! * [`graph`]: the hash-consed nodes (exact rational constants, symbols,
//!   `+ * ^`, `sqrt sin cos asin atan2`, other elementary functions, and a
//!   piecewise selection `select(a CMP b, c, d)` by which a branch of a
//!   model stays a branch), their evaluation, their derivatives (by the
//!   chain rule on the graph) and substitution.
//! * [`Sym`] and [`Trace`]: the scalar and its context. A `Sym` is a
//!   [`crate::model::scalar::Scalar`] like `f64` and the dual numbers: it
//!   implements `num-dual`'s `DualNum` (as [`crate::model::jet`] does), and
//!   its [`crate::model::scalar::Scalar::TRACED`] makes the scalar module's
//!   fast paths (libm values, the `x == 0` shortcuts) record the function
//!   itself instead of its value at the sample.
//!
//! The exact normal form of the formulas, their rewriting into the
//! chapter's groups and the chapter's forms are in `analysis::symbolic`.
//!
//! ```
//! use flightlin::model::symbolic::Trace;
//! use flightlin::model::scalar::sin_cos;
//! let t = Trace::new().unwrap();
//! let th = t.symbol("theta0", 0.1);
//! let (s, c) = sin_cos(th);
//! let e = s * s + c * c;
//! assert_eq!(format!("{e}"), "sin(theta0)^2 + cos(theta0)^2");
//! ```

pub mod graph;
mod sym;

pub use graph::{Cmp, Condition, Func, Graph, Node, NodeId};
pub use sym::{Sym, Trace};
