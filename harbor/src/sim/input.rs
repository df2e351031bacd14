//! The ship motion as the integrator asks for it: at any time (adaptive steps), on a grid
//! (fixed steps, through the rotation recurrence), or tabulated from a measurement.

use crate::ship::{MotionSample, MotionStepper, ShipMotionSource};

/// Ship motion at any time, possibly in increasing order.
pub trait MotionInput {
    /// The six motions and their derivatives at time `t`.
    fn motion(&mut self, t: f64) -> MotionSample;
    /// The motion at `t0 + k dt`, k = 0..=n, for the recorded rows (after the run).
    fn replay(&mut self, t0: f64, dt: f64, n: usize) -> Vec<MotionSample> {
        (0..=n).map(|k| self.motion(t0 + k as f64 * dt)).collect()
    }
}

impl<F: FnMut(f64) -> MotionSample> MotionInput for F {
    fn motion(&mut self, t: f64) -> MotionSample {
        self(t)
    }
}

/// Direct evaluation of every component at every call (any time, as the adaptive method
/// needs).
pub struct Direct<'a>(pub &'a ShipMotionSource);

impl MotionInput for Direct<'_> {
    fn motion(&mut self, t: f64) -> MotionSample {
        self.0.sample(t)
    }
}

/// For fixed steps: the samples on the grid `t0 + k dt` come from the rotation recurrence of
/// [`MotionStepper`] (no sine recomputed per step); the last three are cached, since RK4 asks
/// for t, t + h/2 (twice) and t + h, and t + h is the next step's t. Times off the grid, or
/// behind the cache, are evaluated directly.
pub struct Stepped<'a> {
    source: &'a ShipMotionSource,
    stepper: MotionStepper<'a>,
    t0: f64,
    dt: f64,
    /// (grid index, sample) of the most recent grid samples.
    cache: [(u64, MotionSample); 3],
    next_index: u64,
}

impl<'a> Stepped<'a> {
    /// A cursor on the grid `t0 + k dt`.
    pub fn new(source: &'a ShipMotionSource, t0: f64, dt: f64) -> Self {
        Self {
            source,
            stepper: source.stepper(t0, dt),
            t0,
            dt,
            cache: [(u64::MAX, MotionSample::default()); 3],
            next_index: 0,
        }
    }
}

impl MotionInput for Stepped<'_> {
    fn replay(&mut self, t0: f64, dt: f64, n: usize) -> Vec<MotionSample> {
        self.source
            .stepper(t0, dt)
            .take(n + 1)
            .map(|(_, s)| s)
            .collect()
    }

    fn motion(&mut self, t: f64) -> MotionSample {
        let x = (t - self.t0) / self.dt;
        let k = x.round();
        if k < 0.0 || (x - k).abs() > 1e-6 {
            return self.source.sample(t);
        }
        let k = k as u64;
        if let Some((_, s)) = self.cache.iter().find(|(i, _)| *i == k) {
            return *s;
        }
        if k < self.next_index || k > self.next_index + 4 {
            return self.source.sample(t);
        }
        let mut last = MotionSample::default();
        while self.next_index <= k {
            last = self.stepper.next_sample();
            self.cache.rotate_left(1);
            self.cache[2] = (self.next_index, last);
            self.next_index += 1;
        }
        last
    }
}

/// A measured motion on a uniform grid, linearly interpolated between samples.
#[derive(Clone, Debug)]
pub struct Tabulated {
    pub t0: f64,
    pub dt: f64,
    pub samples: Vec<MotionSample>,
}

impl MotionInput for Tabulated {
    fn motion(&mut self, t: f64) -> MotionSample {
        let n = self.samples.len();
        let x = ((t - self.t0) / self.dt).clamp(0.0, (n - 1) as f64);
        let i = (x.floor() as usize).min(n.saturating_sub(2));
        let f = x - i as f64;
        if n == 1 || f.abs() < 1e-9 {
            return self.samples[i.min(n - 1)];
        }
        let (a, b) = (&self.samples[i], &self.samples[i + 1]);
        let lerp = |p: &[f64; 3], q: &[f64; 3]| {
            [
                p[0] + f * (q[0] - p[0]),
                p[1] + f * (q[1] - p[1]),
                p[2] + f * (q[2] - p[2]),
            ]
        };
        let (a, b) = (a.to_array(), b.to_array());
        MotionSample::from_array(std::array::from_fn(|j| lerp(&a[j], &b[j])))
    }
}
