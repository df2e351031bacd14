//! Smooth prescribed motions: the ship's six channels and the rope length as sums of sines
//! with analytic derivatives.

use crate::kinematics::{Hoist, Prescribed, ShipState};

/// One harmonic `a sin(w t + p)` of one prescribed channel.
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

fn h(amplitude: f64, omega: f64, phase: f64) -> Harmonic {
    Harmonic {
        amplitude,
        omega,
        phase,
    }
}

/// The ship's six motions as sums of harmonics (a regular sea seen by the ship); channels
/// left empty stay at zero.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SineShip {
    pub surge: Vec<Harmonic>,
    pub sway: Vec<Harmonic>,
    pub heave: Vec<Harmonic>,
    pub roll: Vec<Harmonic>,
    pub pitch: Vec<Harmonic>,
    pub yaw: Vec<Harmonic>,
}

fn sum(hs: &[Harmonic], t: f64) -> (f64, f64, f64) {
    hs.iter()
        .map(|h| h.at(t))
        .fold((0.0, 0.0, 0.0), |(a, b, c), (x, y, z)| {
            (a + x, b + y, c + z)
        })
}

impl SineShip {
    /// A beam-to-quartering sea of a few metres and degrees, two harmonics per channel, in
    /// the paper's three motions (heave, roll, pitch).
    pub fn example() -> SineShip {
        SineShip {
            heave: vec![h(0.6, 0.8, 0.3), h(0.25, 1.3, -1.1)],
            roll: vec![h(0.08, 0.6, 1.0), h(0.03, 1.1, 0.2)],
            pitch: vec![h(0.04, 0.9, -0.5), h(0.02, 1.7, 2.0)],
            ..SineShip::default()
        }
    }

    /// [`SineShip::example`] with surge, sway and yaw as well: a metre or two of drift and a
    /// few degrees of yaw, at the frequencies of the sea and one slower (a moored ship's).
    pub fn example6() -> SineShip {
        SineShip {
            surge: vec![h(1.5, 0.3, 0.4), h(0.3, 0.9, -2.0)],
            sway: vec![h(1.2, 0.25, -0.7), h(0.4, 1.2, 1.3)],
            yaw: vec![h(0.06, 0.35, 2.2), h(0.02, 1.0, -0.3)],
            ..SineShip::example()
        }
    }

    /// The ship state at time `t`.
    pub fn at(&self, t: f64) -> ShipState {
        ShipState::default().with_channels([
            sum(&self.surge, t),
            sum(&self.sway, t),
            sum(&self.heave, t),
            sum(&self.roll, t),
            sum(&self.pitch, t),
            sum(&self.yaw, t),
        ])
    }
}

/// A rope hoisted and lowered about a mean length.
#[derive(Clone, Debug, PartialEq)]
pub struct SineHoist {
    pub mean: f64,
    pub harmonics: Vec<Harmonic>,
}

impl SineHoist {
    /// About the paper's 8 m, by up to 2.5 m at up to 1 m/s.
    pub fn example() -> SineHoist {
        SineHoist {
            mean: 8.0,
            harmonics: vec![h(2.0, 0.4, 0.1), h(0.5, 0.9, -1.4)],
        }
    }

    /// The rope length at time `t`.
    pub fn at(&self, t: f64) -> Hoist {
        let (l, l_d, l_dd) = sum(&self.harmonics, t);
        Hoist {
            l: self.mean + l,
            l_d,
            l_dd,
        }
    }
}

/// A ship and, optionally, a hoist moving together.
#[derive(Clone, Debug, PartialEq)]
pub struct SineMotion {
    pub ship: SineShip,
    pub hoist: Option<SineHoist>,
}

impl SineMotion {
    /// Everything prescribed at time `t`.
    pub fn at(&self, t: f64) -> Prescribed {
        Prescribed {
            ship: self.ship.at(t),
            hoist: self.hoist.as_ref().map(|h| h.at(t)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fd;

    #[test]
    fn derivatives_are_consistent() {
        let motion = SineMotion {
            ship: SineShip::example6(),
            hoist: Some(SineHoist::example()),
        };
        let t = 3.7;
        let s = motion.at(t);
        let d = |f: &dyn Fn(&Prescribed) -> f64| fd::derivative(|e| f(&motion.at(t + e)), 0.05);
        for k in 0..6 {
            let (_, v, a) = s.ship.channels()[k];
            assert!(
                (d(&|s| s.ship.channels()[k].0) - v).abs() < 1e-10,
                "channel {k}"
            );
            assert!(
                (d(&|s| s.ship.channels()[k].1) - a).abs() < 1e-10,
                "channel {k}"
            );
            assert!(v != 0.0 && a != 0.0, "channel {k} moves");
        }
        let hoist = s.hoist.expect("hoisting");
        assert!((d(&|s| s.hoist.unwrap().l) - hoist.l_d).abs() < 1e-10);
        assert!((d(&|s| s.hoist.unwrap().l_d) - hoist.l_dd).abs() < 1e-10);
        // the paper's example keeps surge, sway and yaw at zero
        let paper = SineShip::example().at(t);
        assert_eq!((paper.x_s, paper.y_s_d, paper.chi_dd), (0.0, 0.0, 0.0));
    }
}
