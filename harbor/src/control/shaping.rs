//! Input shaping: impulse sequences that cancel the residual vibration of a lightly damped
//! mode, and shaped point-to-point references.
//!
//! A shaper is a sequence of impulses `(t_i, A_i)`, `sum A_i = 1`, `t_0 = 0`; a command
//! convolved with it reaches the same end value, later by the shaper's duration, and excites
//! the mode `(w, zeta)` it was designed on far less. For the mode `(w, zeta)` of the plant,
//! the residual vibration relative to the unshaped command's, each measured when it ends
//! (the shaped one `t_N` later, so the factor includes the decay over the shaper), is
//! (Singer and Seering 1990)
//!
//! ```text
//! V = exp(-zeta w t_N) | sum_i A_i exp(zeta w t_i) exp(i w_d t_i) |,  w_d = w sqrt(1 - zeta^2).
//! ```
//!
//! - ZV (zero vibration): `K = exp(-zeta pi / sqrt(1 - zeta^2))`, amplitudes `1/(1+K)`,
//!   `K/(1+K)` at `0` and half the damped period `pi / w_d`. V = 0 at the design mode;
//!   undamped, `V(r) = |cos(pi r / 2)|` for a frequency ratio r = w_actual / w_design:
//!   15.6 % at +-10 % frequency error, under 5 % only within +-3.2 %.
//! - ZVD (zero vibration and derivative): amplitudes `(1, 2K, K^2) / (1+K)^2` at `0`,
//!   `pi / w_d`, `2 pi / w_d` (ZV convolved with itself); undamped, `V(r) = cos^2(pi r / 2)`:
//!   2.4 % at +-10 %, under 5 % within -14 % .. +14 %, at the price of one more half period
//!   of delay.
//!
//! The rope length changes the pendulum frequency (w = sqrt(g / l)), and a closed loop moves
//! it: design the shaper on the lightly damped mode the reference actually excites (an LQR
//! design lists its closed-loop modes).

use super::error::ControlError;
use std::f64::consts::PI;
use std::fmt::Debug;

/// One impulse of a shaper.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Impulse {
    /// Time (s) after the start of the command.
    pub time: f64,
    pub amplitude: f64,
}

/// A sequence of impulses with amplitudes summing to 1.
#[derive(Clone, Debug, PartialEq)]
pub struct Shaper {
    impulses: Vec<Impulse>,
}

fn check_mode(w: f64, zeta: f64) -> Result<(f64, f64), ControlError> {
    if !(w > 0.0 && w.is_finite()) {
        return Err(ControlError::BadParameter {
            what: "shaper: natural frequency w (rad/s)".into(),
            value: w,
            requirement: "positive and finite".into(),
        });
    }
    if !(0.0..1.0).contains(&zeta) {
        return Err(ControlError::BadParameter {
            what: "shaper: damping ratio zeta".into(),
            value: zeta,
            requirement: "in [0, 1) (a mode that oscillates)".into(),
        });
    }
    let root = (1.0 - zeta * zeta).sqrt();
    Ok((w * root, (-zeta * PI / root).exp()))
}

impl Shaper {
    /// The unit impulse: no shaping.
    pub fn unshaped() -> Self {
        Self {
            impulses: vec![Impulse {
                time: 0.0,
                amplitude: 1.0,
            }],
        }
    }

    /// The ZV shaper of the mode `(w, zeta)` (rad/s, damping ratio in [0, 1)).
    pub fn zv(w: f64, zeta: f64) -> Result<Self, ControlError> {
        let (wd, k) = check_mode(w, zeta)?;
        Ok(Self {
            impulses: vec![
                Impulse {
                    time: 0.0,
                    amplitude: 1.0 / (1.0 + k),
                },
                Impulse {
                    time: PI / wd,
                    amplitude: k / (1.0 + k),
                },
            ],
        })
    }

    /// The ZVD shaper of the mode `(w, zeta)`.
    pub fn zvd(w: f64, zeta: f64) -> Result<Self, ControlError> {
        let (wd, k) = check_mode(w, zeta)?;
        let d = (1.0 + k) * (1.0 + k);
        Ok(Self {
            impulses: vec![
                Impulse {
                    time: 0.0,
                    amplitude: 1.0 / d,
                },
                Impulse {
                    time: PI / wd,
                    amplitude: 2.0 * k / d,
                },
                Impulse {
                    time: 2.0 * PI / wd,
                    amplitude: k * k / d,
                },
            ],
        })
    }

    /// A shaper from its impulses: times finite, >= 0, increasing, the first at 0;
    /// amplitudes finite and summing to 1 (to 1e-12).
    pub fn from_impulses(impulses: Vec<Impulse>) -> Result<Self, ControlError> {
        if impulses.is_empty() {
            return Err(ControlError::Dimension {
                what: "shaper impulses".into(),
                expected: "at least one".into(),
                got: "0".into(),
            });
        }
        for (i, p) in impulses.iter().enumerate() {
            if !(p.time.is_finite() && p.amplitude.is_finite()) {
                return Err(ControlError::NonFinite {
                    what: "shaper impulse (time, amplitude)".into(),
                    row: i,
                    col: if p.time.is_finite() { 1 } else { 0 },
                    value: if p.time.is_finite() {
                        p.amplitude
                    } else {
                        p.time
                    },
                });
            }
            let ok = if i == 0 {
                p.time == 0.0
            } else {
                p.time > impulses[i - 1].time
            };
            if !ok {
                return Err(ControlError::BadParameter {
                    what: format!("shaper: time of impulse {i}"),
                    value: p.time,
                    requirement: "0 for the first impulse, increasing after it".into(),
                });
            }
        }
        let sum: f64 = impulses.iter().map(|p| p.amplitude).sum();
        if (sum - 1.0).abs() > 1e-12 {
            return Err(ControlError::BadParameter {
                what: "shaper: sum of the amplitudes".into(),
                value: sum,
                requirement: "1 (so that the command keeps its end value)".into(),
            });
        }
        Ok(Self { impulses })
    }

    pub fn impulses(&self) -> &[Impulse] {
        &self.impulses
    }

    /// Time of the last impulse: how much later the shaped command ends.
    pub fn duration(&self) -> f64 {
        self.impulses.last().map_or(0.0, |p| p.time)
    }

    /// The convolution of two shapers (impulses at all sums of times, products of
    /// amplitudes, coincident times merged): ZV of a mode convolved with itself is its ZVD;
    /// shapers of two modes convolved cancel both.
    pub fn convolve(&self, other: &Shaper) -> Shaper {
        let mut out: Vec<Impulse> = Vec::new();
        for p in &self.impulses {
            for q in &other.impulses {
                out.push(Impulse {
                    time: p.time + q.time,
                    amplitude: p.amplitude * q.amplitude,
                });
            }
        }
        out.sort_by(|a, b| a.time.total_cmp(&b.time));
        let mut merged: Vec<Impulse> = Vec::with_capacity(out.len());
        let scale = out.last().map_or(1.0, |p| p.time.max(1.0));
        for p in out {
            match merged.last_mut() {
                Some(last) if (p.time - last.time).abs() <= 1e-12 * scale => {
                    last.amplitude += p.amplitude
                }
                _ => merged.push(p),
            }
        }
        Shaper { impulses: merged }
    }

    /// The residual vibration V of the mode `(w, zeta)` at the last impulse, relative to the
    /// unshaped command's at its end (1 = no reduction, 0 = none left); see the module
    /// documentation. Frequencies of any sign are taken as |w|; `zeta` must be in [0, 1).
    pub fn residual_vibration(&self, w: f64, zeta: f64) -> Result<f64, ControlError> {
        let (wd, _) = check_mode(w.abs(), zeta)?;
        let sigma = zeta * w.abs();
        let tn = self.duration();
        let (mut c, mut s) = (0.0, 0.0);
        for p in &self.impulses {
            let e = (sigma * (p.time - tn)).exp();
            c += p.amplitude * e * (wd * p.time).cos();
            s += p.amplitude * e * (wd * p.time).sin();
        }
        Ok(c.hypot(s))
    }

    /// `sum_i A_i f(t - t_i)`, the convolution applied to a sampled function.
    fn apply(&self, t: f64, f: impl Fn(f64) -> RefSample) -> RefSample {
        let mut out = RefSample::default();
        for p in &self.impulses {
            let s = f(t - p.time);
            out.position += p.amplitude * s.position;
            out.velocity += p.amplitude * s.velocity;
            out.acceleration += p.amplitude * s.acceleration;
        }
        out
    }
}

/// A reference at one time: position, velocity, acceleration (m, m/s, m/s^2 or rad, ...).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RefSample {
    pub position: f64,
    pub velocity: f64,
    pub acceleration: f64,
}

/// A point-to-point motion: at rest at its start before t = 0, at rest at its end after
/// [`duration`](Profile::duration).
pub trait Profile: Debug + Send + Sync {
    /// How long the motion lasts (s).
    fn duration(&self) -> f64;
    /// Position, velocity and acceleration at time `t` (any t, before 0 and after the end
    /// included).
    fn sample(&self, t: f64) -> RefSample;
}

fn check_move(distance: f64, start: f64, duration: f64) -> Result<(), ControlError> {
    if !start.is_finite() {
        return Err(ControlError::BadParameter {
            what: "profile: start position".into(),
            value: start,
            requirement: "finite".into(),
        });
    }
    if !distance.is_finite() {
        return Err(ControlError::BadParameter {
            what: "profile: distance".into(),
            value: distance,
            requirement: "finite".into(),
        });
    }
    if !(duration > 0.0 && duration.is_finite()) {
        return Err(ControlError::BadParameter {
            what: "profile: duration (s)".into(),
            value: duration,
            requirement: "positive and finite".into(),
        });
    }
    Ok(())
}

/// Trapezoidal velocity: constant acceleration for `accel_time`, constant speed, the mirror
/// deceleration; `accel_time = duration / 2` is the triangle (bang-bang).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trapezoid {
    start: f64,
    distance: f64,
    duration: f64,
    accel_time: f64,
    speed: f64,
    accel: f64,
}

impl Trapezoid {
    /// From `start` to `start + distance` in `duration` s, accelerating for `accel_time` s
    /// (0 < accel_time <= duration / 2). Peak speed `distance / (duration - accel_time)`.
    pub fn new(
        start: f64,
        distance: f64,
        duration: f64,
        accel_time: f64,
    ) -> Result<Self, ControlError> {
        check_move(distance, start, duration)?;
        if !(accel_time > 0.0 && accel_time <= 0.5 * duration) {
            return Err(ControlError::BadParameter {
                what: "trapezoid: acceleration time (s)".into(),
                value: accel_time,
                requirement: format!("in (0, duration / 2 = {}]", 0.5 * duration),
            });
        }
        let speed = distance / (duration - accel_time);
        Ok(Self {
            start,
            distance,
            duration,
            accel_time,
            speed,
            accel: speed / accel_time,
        })
    }

    /// Peak speed.
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Acceleration magnitude (signed like the distance).
    pub fn acceleration(&self) -> f64 {
        self.accel
    }
}

impl Profile for Trapezoid {
    fn duration(&self) -> f64 {
        self.duration
    }

    fn sample(&self, t: f64) -> RefSample {
        let (ta, tt, a, v) = (self.accel_time, self.duration, self.accel, self.speed);
        if t <= 0.0 {
            RefSample {
                position: self.start,
                ..Default::default()
            }
        } else if t < ta {
            RefSample {
                position: self.start + 0.5 * a * t * t,
                velocity: a * t,
                acceleration: a,
            }
        } else if t <= tt - ta {
            RefSample {
                position: self.start + 0.5 * a * ta * ta + v * (t - ta),
                velocity: v,
                acceleration: 0.0,
            }
        } else if t < tt {
            let tau = tt - t;
            RefSample {
                position: self.start + self.distance - 0.5 * a * tau * tau,
                velocity: a * tau,
                acceleration: -a,
            }
        } else {
            RefSample {
                position: self.start + self.distance,
                ..Default::default()
            }
        }
    }
}

/// The quintic with zero velocity and acceleration at both ends (minimum jerk):
/// `s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5`, `tau = t / duration`. Peak speed
/// 1.875 distance / duration, peak acceleration 5.77 distance / duration^2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MinimumJerk {
    start: f64,
    distance: f64,
    duration: f64,
}

impl MinimumJerk {
    pub fn new(start: f64, distance: f64, duration: f64) -> Result<Self, ControlError> {
        check_move(distance, start, duration)?;
        Ok(Self {
            start,
            distance,
            duration,
        })
    }
}

impl Profile for MinimumJerk {
    fn duration(&self) -> f64 {
        self.duration
    }

    fn sample(&self, t: f64) -> RefSample {
        let tt = self.duration;
        let tau = (t / tt).clamp(0.0, 1.0);
        let (t2, t3) = (tau * tau, tau * tau * tau);
        let d = self.distance;
        RefSample {
            position: self.start + d * t3 * (10.0 - 15.0 * tau + 6.0 * t2),
            velocity: d / tt * 30.0 * t2 * (1.0 - tau) * (1.0 - tau),
            acceleration: d / (tt * tt) * 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau),
        }
    }
}

/// A profile convolved with a shaper: `sum_i A_i base(t - t_i)`; it lasts the base's
/// duration plus the shaper's. To end a move by a deadline T, give the base
/// `T - shaper.duration()`.
#[derive(Clone, Debug, PartialEq)]
pub struct Shaped<P> {
    pub base: P,
    pub shaper: Shaper,
}

impl<P: Profile> Shaped<P> {
    pub fn new(base: P, shaper: Shaper) -> Self {
        Self { base, shaper }
    }
}

impl<P: Profile> Profile for Shaped<P> {
    fn duration(&self) -> f64 {
        self.base.duration() + self.shaper.duration()
    }

    fn sample(&self, t: f64) -> RefSample {
        self.shaper.apply(t, |s| self.base.sample(s))
    }
}
