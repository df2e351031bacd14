//! Frequency-domain analysis of a linearized crane: transfer functions, response RAOs and
//! spectra, short-term statistics, scatter diagrams and operability.
//!
//! The input is a [`LinearModel`] about an equilibrium, x = (q, q') with n coordinates,
//! driven by m prescribed ship motions s: x' = A x + E0 s + E1 s' + E2 s''. For a harmonic
//! motion s = Re{S e^{i w t}} the steady state is x = Re{X e^{i w t}} with
//!
//! ```text
//! X = H(w) S,   H(w) = (i w I - A)^{-1} (E0 + i w E1 - w^2 E2)        (2n x m)
//! ```
//!
//! the time convention of WAMIT and of [`crate::ship`]. Combined with the ship's complex RAOs
//! (per metre of wave amplitude, modes surge, sway, heave, roll, pitch, yaw) it gives the
//! crane's response RAOs R_j(w, beta) = sum_k H_jk(w) RAO_k(w, beta), the response spectra
//! S_j = |R_j|^2 S_zeta and, from their moments, sigma, the significant amplitude, the
//! zero-crossing period and the most probable maximum over a duration.
//!
//! Module map: [`model`] (the input type, its checks and poles), [`transfer`] (H(w)),
//! [`grid`] (the frequency grid, refined at the poles), [`stats`] (moments and Rayleigh
//! statistics), [`response`] (ship RAOs, response RAOs, one sea state), [`scatter`] (scatter
//! diagrams and their CSV format), [`operability`] (limits over a scatter diagram and
//! headings) and [`report`] (tables and the polar figure). The method, conventions and file
//! formats are described in docs/linear-analysis.md.
//!
//! Every function returns a plain result struct (serializable with serde) or a
//! [`LinearError`] that names what is wrong and where; nothing here panics on bad input or
//! passes on a NaN.

pub mod grid;
pub mod model;
pub mod operability;
pub mod report;
pub mod response;
pub mod scatter;
pub mod stats;
pub mod transfer;

mod error;

pub use error::LinearError;
pub use grid::{FrequencyGrid, GridSpec, Refine};
pub use model::{Channel, LinearModel, Pole, PoleKind, SHIP_MOTIONS};
pub use operability::{
    DEFAULT_DURATION_S, Limit, OperabilityResult, OperabilitySpec, SpectrumFamily, Statistic,
    headings_every, operability, operability_on, sea_state_spectrum, study_grid,
};
pub use response::{
    HeadingResponse, RaoGrid, ResponseRaos, ResponseResult, ResponseSpec, ShipRao, response,
    response_rao_at, response_raos,
};
pub use scatter::{Cells, PeriodKind, ScatterDiagram};
pub use stats::{Moments, ResponseStats};
pub use transfer::{TransferSet, transfer};
