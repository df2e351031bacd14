//! Control numerics for the crane: LQR from a linearization, input shaping, drive limits and
//! the controllers the simulator calls each step.
//!
//! Independent of the generated equations: everything works on `nalgebra::DMatrix<f64>`
//! linearizations `x' = A x + B u` (x = (q, q'), u in the model's input order) and plain
//! slices at run time. The methods and the API are described in `docs/control.md`.
//!
//! - [`riccati`]: the continuous algebraic Riccati equation (matrix sign function of the
//!   Hamiltonian, Newton refinement; Newton-Kleinman as an independent route);
//! - [`lyapunov`](solve_lyapunov): `A^T X + X A + C = 0` (Bartels-Stewart);
//! - [`lqr`]: weights (Bryson's rule), gains, closed-loop modes;
//! - [`shaping`]: ZV and ZVD input shapers, point-to-point profiles, shaped references;
//! - [`limits`]: force saturation and travel limits;
//! - [`controller`]: the [`Controller`] trait and its implementations `Off`, `Pd`, `Lqr`.

// `!(x > 0.0)` is meant: it is true for NaN too, so one test rejects both.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Index loops read like the linear algebra they do.
#![allow(clippy::needless_range_loop)]

pub mod controller;
mod error;
pub mod limits;
mod linalg;
pub mod lqr;
pub mod riccati;
pub mod shaping;

pub use controller::{
    AxisMove, Controller, Lqr, Off, Pd, PdTerm, Prescribed, Reference, Setpoint, ShipFeedforward,
};
pub use error::{ControlError, Named};
pub use limits::{DriveLimits, InputLimit, TravelLimit};
pub use linalg::solve_lyapunov;
pub use lqr::{LqrDesign, LqrWeights, Mode, Weight, lqr, lqr_matrices, modes};
pub use riccati::{
    CareOptions, CareSolution, care, care_newton_kleinman, care_residual, care_with,
};
pub use shaping::{Impulse, MinimumJerk, Profile, RefSample, Shaped, Shaper, Trapezoid};
