//! The six motions (surge, sway, heave, roll, pitch, yaw) as time series with their first and
//! second derivatives:
//! eta_j(t) = sum_i |H_j(w_i, chi)| zeta_i sin(w_i t + theta_i + arg H_j(w_i, chi)),
//! with the phases theta_i of the sea surface.

use super::RaoSource;
use crate::sea::WaveField;

/// Ship motion at one instant: [value, first derivative, second derivative] of each of the
/// six motions in WAMIT's conventions: surge x_s, sway y_s, heave z (m), roll phi, pitch psi,
/// yaw chi (rad).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MotionSample {
    pub surge: [f64; 3],
    pub sway: [f64; 3],
    pub heave: [f64; 3],
    pub roll: [f64; 3],
    pub pitch: [f64; 3],
    pub yaw: [f64; 3],
}

impl MotionSample {
    /// The six motions in WAMIT's order (surge, sway, heave, roll, pitch, yaw), each
    /// [value, rate, acceleration].
    pub fn to_array(&self) -> [[f64; 3]; 6] {
        [
            self.surge, self.sway, self.heave, self.roll, self.pitch, self.yaw,
        ]
    }

    /// From the six motions in WAMIT's order.
    pub fn from_array(m: [[f64; 3]; 6]) -> MotionSample {
        MotionSample {
            surge: m[0],
            sway: m[1],
            heave: m[2],
            roll: m[3],
            pitch: m[4],
            yaw: m[5],
        }
    }
}

/// Series carried per component: the six motions and the wave elevation at the origin.
const SERIES: usize = 7;

/// The ship motion of one sea realization, ready for evaluation at any time.
///
/// Each motion j is stored as sum_i P_ij sin(w_i t) + Q_ij cos(w_i t) with
/// P = a cos(phase), Q = a sin(phase): one sine and cosine per component serves all six
/// motions and their derivatives. The wave elevation at the origin is carried along as a
/// seventh series for checks.
#[derive(Clone, Debug, PartialEq)]
pub struct ShipMotionSource {
    omega: Vec<f64>,
    /// p[i] = [P surge, P sway, P heave, P roll, P pitch, P yaw, P elevation], likewise q.
    p: Vec<[f64; SERIES]>,
    q: Vec<[f64; SERIES]>,
}

impl ShipMotionSource {
    /// The motion of a ship at the origin of the inertial frame in the sea `waves`, with the
    /// RAOs of `rao` at the sea's heading.
    pub fn new(waves: &WaveField, rao: &dyn RaoSource) -> Self {
        let heading = waves.heading_deg();
        let mut omega = Vec::new();
        let mut p = Vec::new();
        let mut q = Vec::new();
        for c in waves.components() {
            let h = rao.rao(c.omega, heading).to_array();
            let mut pi = [0.0; SERIES];
            let mut qi = [0.0; SERIES];
            for j in 0..6 {
                let a = h[j].norm() * c.amplitude;
                let ph = c.phase + h[j].arg();
                pi[j] = a * ph.cos();
                qi[j] = a * ph.sin();
            }
            pi[6] = c.amplitude * c.phase.cos();
            qi[6] = c.amplitude * c.phase.sin();
            omega.push(c.omega);
            p.push(pi);
            q.push(qi);
        }
        ShipMotionSource { omega, p, q }
    }

    /// Number of components.
    pub fn len(&self) -> usize {
        self.omega.len()
    }

    /// True when there are no components.
    pub fn is_empty(&self) -> bool {
        self.omega.is_empty()
    }

    fn combine(&self, sc: impl Iterator<Item = (f64, f64)>) -> [[f64; SERIES]; 3] {
        let mut v = [0.0; SERIES];
        let mut d = [0.0; SERIES];
        let mut dd = [0.0; SERIES];
        for (i, (s, c)) in sc.enumerate() {
            let w = self.omega[i];
            let (p, q) = (&self.p[i], &self.q[i]);
            for j in 0..SERIES {
                let val = p[j] * s + q[j] * c;
                v[j] += val;
                d[j] += w * (p[j] * c - q[j] * s);
                dd[j] -= w * w * val;
            }
        }
        [v, d, dd]
    }

    /// Direct evaluation at time `t` (s).
    pub fn sample(&self, t: f64) -> MotionSample {
        to_sample(&self.combine(self.omega.iter().map(|w| (w * t).sin_cos())))
    }

    /// Wave elevation at the origin (m) at time `t`, from the same components.
    pub fn elevation(&self, t: f64) -> f64 {
        self.omega
            .iter()
            .zip(&self.p)
            .zip(&self.q)
            .map(|((w, p), q)| {
                let (s, c) = (w * t).sin_cos();
                p[6] * s + q[6] * c
            })
            .sum()
    }

    /// A stepper that yields the samples at t0, t0 + dt, t0 + 2 dt, ... cheaply.
    pub fn stepper(&self, t0: f64, dt: f64) -> MotionStepper<'_> {
        MotionStepper::new(self, t0, dt)
    }
}

fn to_sample(vdd: &[[f64; SERIES]; 3]) -> MotionSample {
    let [v, d, dd] = vdd;
    MotionSample::from_array(std::array::from_fn(|j| [v[j], d[j], dd[j]]))
}

/// Steps sin(w_i t), cos(w_i t) by a fixed dt with the rotation recurrence
/// (s, c) <- (s cos + c sin, c cos - s sin)(w_i dt), re-synchronised from direct sin_cos
/// every `RESYNC` steps so that rounding does not accumulate.
#[derive(Clone, Debug)]
pub struct MotionStepper<'a> {
    source: &'a ShipMotionSource,
    t0: f64,
    dt: f64,
    step: u64,
    sc: Vec<(f64, f64)>,
    rot: Vec<(f64, f64)>,
}

/// Steps between re-synchronisations of the recurrence.
pub const RESYNC: u64 = 1024;

impl<'a> MotionStepper<'a> {
    fn new(source: &'a ShipMotionSource, t0: f64, dt: f64) -> Self {
        let rot = source.omega.iter().map(|w| (w * dt).sin_cos()).collect();
        let sc = source.omega.iter().map(|w| (w * t0).sin_cos()).collect();
        MotionStepper {
            source,
            t0,
            dt,
            step: 0,
            sc,
            rot,
        }
    }

    /// Time of the sample that `next_sample` returns next.
    pub fn time(&self) -> f64 {
        self.t0 + self.step as f64 * self.dt
    }

    /// The sample at `time()`, then advances by dt.
    pub fn next_sample(&mut self) -> MotionSample {
        let vdd = self.source.combine(self.sc.iter().copied());
        self.step += 1;
        if self.step.is_multiple_of(RESYNC) {
            let t = self.time();
            for (sc, w) in self.sc.iter_mut().zip(&self.source.omega) {
                *sc = (w * t).sin_cos();
            }
        } else {
            for (sc, r) in self.sc.iter_mut().zip(&self.rot) {
                let (s, c) = *sc;
                *sc = (s * r.1 + c * r.0, c * r.1 - s * r.0);
            }
        }
        to_sample(&vdd)
    }
}

impl Iterator for MotionStepper<'_> {
    type Item = (f64, MotionSample);
    fn next(&mut self) -> Option<Self::Item> {
        let t = self.time();
        Some((t, self.next_sample()))
    }
}
