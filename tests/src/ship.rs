//! Smooth prescribed ship motions: sums of sines with analytic derivatives.

use crate::kinematics::ShipState;

/// One harmonic `a sin(w t + p)` of one ship channel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Harmonic {
    pub amplitude: f64,
    pub omega: f64,
    pub phase: f64,
}

impl Harmonic {
    /// Value, first and second time derivative at `t`.
    pub fn at(&self, t: f64) -> (f64, f64, f64) {
        let (s, c) = (self.omega * t + self.phase).sin_cos();
        let a = self.amplitude;
        let w = self.omega;
        (a * s, a * w * c, -a * w * w * s)
    }
}

/// Heave, roll and pitch as sums of harmonics (a regular sea seen by the ship).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SineShip {
    pub heave: Vec<Harmonic>,
    pub roll: Vec<Harmonic>,
    pub pitch: Vec<Harmonic>,
}

fn sum(hs: &[Harmonic], t: f64) -> (f64, f64, f64) {
    hs.iter()
        .map(|h| h.at(t))
        .fold((0.0, 0.0, 0.0), |(a, b, c), (x, y, z)| {
            (a + x, b + y, c + z)
        })
}

impl SineShip {
    /// A beam-to-quartering sea of a few metres and degrees, two harmonics per channel.
    pub fn example() -> SineShip {
        let h = |amplitude, omega, phase| Harmonic {
            amplitude,
            omega,
            phase,
        };
        SineShip {
            heave: vec![h(0.6, 0.8, 0.3), h(0.25, 1.3, -1.1)],
            roll: vec![h(0.08, 0.6, 1.0), h(0.03, 1.1, 0.2)],
            pitch: vec![h(0.04, 0.9, -0.5), h(0.02, 1.7, 2.0)],
        }
    }

    /// The ship state at time `t`.
    pub fn at(&self, t: f64) -> ShipState {
        let (z, z_d, z_dd) = sum(&self.heave, t);
        let (phi, phi_d, phi_dd) = sum(&self.roll, t);
        let (psi, psi_d, psi_dd) = sum(&self.pitch, t);
        ShipState {
            z,
            z_d,
            z_dd,
            phi,
            phi_d,
            phi_dd,
            psi,
            psi_d,
            psi_dd,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fd;

    #[test]
    fn derivatives_are_consistent() {
        let ship = SineShip::example();
        let t = 3.7;
        let s = ship.at(t);
        let d = |f: &dyn Fn(&ShipState) -> f64| fd::derivative(|e| f(&ship.at(t + e)), 0.05);
        assert!((d(&|s| s.z) - s.z_d).abs() < 1e-10);
        assert!((d(&|s| s.z_d) - s.z_dd).abs() < 1e-10);
        assert!((d(&|s| s.phi) - s.phi_d).abs() < 1e-10);
        assert!((d(&|s| s.phi_d) - s.phi_dd).abs() < 1e-10);
        assert!((d(&|s| s.psi) - s.psi_d).abs() < 1e-10);
        assert!((d(&|s| s.psi_d) - s.psi_dd).abs() < 1e-10);
    }
}
