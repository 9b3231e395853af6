//! The model layer: the chapter's rigid aircraft as equations, generic over
//! the scalar.
//!
//! What lives here: the scalar bound, the crate's own dual number and the
//! tracing scalar ([`scalar`], [`jet`], [`symbolic`]), the 3-2-1 Euler kinematics ([`kinematics`],
//! (2.1)-(2.5)), the rigid body ([`rigid_body`], (2.6)-(2.30)), gravity
//! ([`gravity`], (2.33)-(2.34)), the standard atmosphere ([`atmosphere`]),
//! the interface to the models of aerodynamic and propulsive actions
//! ([`aerodynamics`], (2.31)-(2.35)) and the residual `F(x', x, u)` of the
//! equations of motion ([`equations`], (2.36)).
//!
//! May use: nothing of the crate above it (only [`crate::error`] and
//! [`crate::text`]). Every other layer builds on this one.

pub mod aerodynamics;
pub mod atmosphere;
pub mod equations;
pub mod gravity;
pub mod jet;
pub mod kinematics;
pub mod rigid_body;
pub mod scalar;
pub mod symbolic;
