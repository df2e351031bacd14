//! Ship motion in a random sea: the six rigid-body motions from response amplitude operators.
//!
//! Axes are the paper's ship frame, which are WAMIT's: x forward, y to port, z up, origin on
//! the mean waterline. The motions are WAMIT's modes 1 to 6 in WAMIT's order and signs: surge
//! x_s, sway y_s, heave z (m), roll phi about x (positive lifts the port side), pitch psi about
//! y (positive puts the bow down), yaw chi about z (positive turns the bow to port) (rad), the
//! rotations as in T_n^s = Trans(z) Rot(y, psi) Rot(x, phi) for the three the crane model
//! reads. An RAO H is complex, per metre of wave amplitude, in WAMIT's convention:
//! motion = Re{H A e^{i w t}} for the incident elevation Re{A e^{i w t}} at the origin. The
//! paper's sea writes a component as zeta_i sin(w_i t + theta_i) = Re{zeta_i e^{i (theta_i -
//! pi/2)} e^{i w_i t}}, so the motion is |H| zeta_i sin(w_i t + theta_i + arg H): the phase
//! maps across unchanged.

pub mod builtin;
pub mod coefficients;
pub mod interaction;
pub mod motion;
pub mod panel;
pub mod rao;
pub mod stats;

pub use builtin::BuiltinVessel;
pub use coefficients::WamitCoefficients;
pub use motion::{MotionSample, MotionStepper, ShipMotionSource};
pub use rao::{RaoTable, WamitError};
pub use stats::{MotionSigmas, spectral_sigmas, time_domain_sigmas};

use num_complex::Complex64;

/// The names of the six modes in WAMIT's order (mode I = index + 1).
pub const MODE_NAMES: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];

/// True for the rotational modes (roll, pitch, yaw: rad), false for the translations (m).
pub const MODE_IS_ROTATION: [bool; 6] = [false, false, false, true, true, true];

/// The sign each mode takes when the wave heading beta becomes 360 - beta (-beta), for a hull
/// symmetric about its x-z plane: mirroring y -> -y keeps x and z displacements (surge,
/// heave) and the rotation about y (pitch), and reverses the y displacement (sway) and the
/// rotations about x and z (roll, yaw: an axial vector mirrored gains the sign of the
/// reflection). So H_j(360 - beta) = s_j H_j(beta), s = (+, -, +, -, +, -).
pub const MIRROR_XZ_SIGN: [f64; 6] = [1.0, -1.0, 1.0, -1.0, 1.0, -1.0];

/// The sign each mode takes when beta becomes 180 - beta, for a hull symmetric about its y-z
/// plane (fore and aft): x -> -x reverses surge, pitch and yaw and keeps sway, heave, roll.
pub const MIRROR_YZ_SIGN: [f64; 6] = [-1.0, 1.0, 1.0, 1.0, -1.0, -1.0];

/// Complex RAOs of the six rigid-body motions at one frequency and heading: surge, sway and
/// heave in m/m, roll, pitch and yaw in rad/m, WAMIT's modes 1 to 6.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rao6 {
    pub surge: Complex64,
    pub sway: Complex64,
    pub heave: Complex64,
    pub roll: Complex64,
    pub pitch: Complex64,
    pub yaw: Complex64,
}

impl Rao6 {
    /// All six zero.
    pub const ZERO: Rao6 = Rao6::from_array([Complex64::new(0.0, 0.0); 6]);

    /// From an array in WAMIT's order (surge, sway, heave, roll, pitch, yaw).
    pub const fn from_array(m: [Complex64; 6]) -> Rao6 {
        Rao6 {
            surge: m[0],
            sway: m[1],
            heave: m[2],
            roll: m[3],
            pitch: m[4],
            yaw: m[5],
        }
    }

    /// As an array in WAMIT's order (surge, sway, heave, roll, pitch, yaw).
    pub fn to_array(self) -> [Complex64; 6] {
        [
            self.surge, self.sway, self.heave, self.roll, self.pitch, self.yaw,
        ]
    }
}

/// Anything that gives the ship's RAOs.
pub trait RaoSource {
    /// RAOs at circular frequency `omega` (rad/s) for waves travelling in direction
    /// `heading_deg` (deg, any value; 180 = head sea).
    fn rao(&self, omega: f64, heading_deg: f64) -> Rao6;
    /// Name for reports.
    fn name(&self) -> String;
}

/// The vessel whose RAOs drive the ship motion: the built-in semi-submersible or a WAMIT table.
#[derive(Clone, Debug)]
pub enum Vessel {
    /// The semi-submersible computed from its geometry (no file needed).
    Builtin(Box<BuiltinVessel>),
    /// RAOs read from a WAMIT `.4` file, or solved from WAMIT's hydrodynamic coefficients
    /// (`RaoTable::from_coefficients`).
    Wamit(Box<RaoTable>),
}

impl RaoSource for Vessel {
    fn rao(&self, omega: f64, heading_deg: f64) -> Rao6 {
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

/// Solves the 6 x 6 complex system a x = b by Gaussian elimination with partial pivoting;
/// None when a pivot vanishes or the solution is not finite.
#[allow(clippy::needless_range_loop)] // index loops mirror the elimination formulas
pub(crate) fn solve6(mut a: [[Complex64; 6]; 6], mut b: [Complex64; 6]) -> Option<[Complex64; 6]> {
    for col in 0..6 {
        let piv = (col..6)
            .max_by(|&i, &j| a[i][col].norm().total_cmp(&a[j][col].norm()))
            .expect("non-empty");
        a.swap(col, piv);
        b.swap(col, piv);
        let d = a[col][col];
        if d.norm() == 0.0 || !d.norm().is_finite() {
            return None;
        }
        for row in col + 1..6 {
            let f = a[row][col] / d;
            if f.norm() == 0.0 {
                continue;
            }
            for k in col..6 {
                let v = a[col][k];
                a[row][k] -= f * v;
            }
            let v = b[col];
            b[row] -= f * v;
        }
    }
    let mut x = [Complex64::new(0.0, 0.0); 6];
    for row in (0..6).rev() {
        let mut s = b[row];
        for k in row + 1..6 {
            s -= a[row][k] * x[k];
        }
        x[row] = s / a[row][row];
    }
    x.iter()
        .all(|v| v.re.is_finite() && v.im.is_finite())
        .then_some(x)
}
