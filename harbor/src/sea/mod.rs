//! The random sea: wave spectra (paper eq. 3) and the sea surface as a sum of regular
//! components with random phases (eqs. 1-2).
//!
//! Conventions: SI units, angles of the API in degrees, the inertial frame of the paper
//! (x forward, y to port, z up, origin on the mean free surface). A component travels in the
//! direction chi measured from +x towards +y (chi = 180 deg: head sea, 90 deg: beam sea
//! travelling towards +y, 0 deg: following sea), the WAMIT heading convention.

pub mod spectrum;
pub mod waves;

pub use spectrum::Spectrum;
pub use waves::{Discretization, SeaSpec, WaveComponent, WaveField};

/// Acceleration of gravity (m/s^2), Table 1.
pub const GRAVITY: f64 = 9.81;

/// An invalid sea parameter.
#[derive(Clone, Debug, PartialEq)]
pub enum SeaError {
    /// A parameter is out of its range.
    Parameter {
        name: &'static str,
        value: f64,
        expected: &'static str,
    },
}

impl std::fmt::Display for SeaError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SeaError::Parameter {
                name,
                value,
                expected,
            } => write!(f, "{name} is {value}, expected {expected}"),
        }
    }
}

impl std::error::Error for SeaError {}
