//! Ship motion in a random sea: heave, roll and pitch from response amplitude operators.
//!
//! Axes are the paper's ship frame, which are WAMIT's: x forward, y to port, z up; roll phi
//! about x (positive lifts the port side), pitch psi about y (positive puts the bow down), as
//! in T_n^s = Trans(z) Rot(y, psi) Rot(x, phi). An RAO H is complex, per metre of wave
//! amplitude, in WAMIT's convention: motion = Re{H A e^{i w t}} for the incident elevation
//! Re{A e^{i w t}} at the origin. The paper's sea writes a component as
//! zeta_i sin(w_i t + theta_i) = Re{zeta_i e^{i (theta_i - pi/2)} e^{i w_i t}}, so the motion is
//! |H| zeta_i sin(w_i t + theta_i + arg H): the phase maps across unchanged.

pub mod builtin;
pub mod interaction;
pub mod motion;
pub mod panel;
pub mod rao;
pub mod stats;

pub use builtin::BuiltinVessel;
pub use motion::{MotionSample, MotionStepper, ShipMotionSource};
pub use rao::{RaoTable, WamitError};
pub use stats::{MotionSigmas, spectral_sigmas, time_domain_sigmas};

use num_complex::Complex64;

/// Complex RAOs of heave (m/m), roll (rad/m) and pitch (rad/m) at one frequency and heading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rao3 {
    pub heave: Complex64,
    pub roll: Complex64,
    pub pitch: Complex64,
}

impl Rao3 {
    /// All three zero.
    pub const ZERO: Rao3 = Rao3 {
        heave: Complex64::new(0.0, 0.0),
        roll: Complex64::new(0.0, 0.0),
        pitch: Complex64::new(0.0, 0.0),
    };

    /// As an array in the order heave, roll, pitch.
    pub fn to_array(self) -> [Complex64; 3] {
        [self.heave, self.roll, self.pitch]
    }
}

/// Anything that gives the ship's RAOs.
pub trait RaoSource {
    /// RAOs at circular frequency `omega` (rad/s) for waves travelling in direction
    /// `heading_deg` (deg, any value; 180 = head sea).
    fn rao(&self, omega: f64, heading_deg: f64) -> Rao3;
    /// Name for reports.
    fn name(&self) -> String;
}

/// The vessel whose RAOs drive the ship motion: the built-in semi-submersible or a WAMIT table.
#[derive(Clone, Debug)]
pub enum Vessel {
    /// The semi-submersible computed from its geometry (no file needed).
    Builtin(Box<BuiltinVessel>),
    /// RAOs read from a WAMIT `.4` file.
    Wamit(RaoTable),
}

impl RaoSource for Vessel {
    fn rao(&self, omega: f64, heading_deg: f64) -> Rao3 {
        match self {
            Vessel::Builtin(v) => v.rao(omega, heading_deg),
            Vessel::Wamit(t) => t.rao(omega, heading_deg),
        }
    }
    fn name(&self) -> String {
        match self {
            Vessel::Builtin(v) => v.name(),
            Vessel::Wamit(t) => t.name(),
        }
    }
}
