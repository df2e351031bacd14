//! One simulation run: the crane on the moving ship, integrated from a scenario.
//!
//! The state is always `(y, theta, delta, y', theta', delta')`. With the trolley free
//! (`f_y = 0`, the paper's Section 3) or under a PD law `f_y = -kp (y - y_set) - kd y'` the
//! free-trolley model (`crane`) gives all three accelerations; with the trolley held (the
//! paper's Section 4) the model `crane_held` gives theta'' and delta'' and y stays where it is.

use super::ode::{self, IntegrationError, Method, OdeSystem};
use crate::ship::{MotionSample, MotionStepper, ShipMotionSource};
use std::fmt;

/// Names of the state components, in order.
pub const STATE_NAMES: [&str; 6] = ["y", "theta", "delta", "y_d", "theta_d", "delta_d"];

/// How the trolley moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TrolleyLaw {
    /// `f_y = 0`.
    Free,
    /// Locked at its initial position.
    Held,
    /// `f_y = -kp (y - set_point) - kd y'`.
    Pd { set_point: f64, kp: f64, kd: f64 },
}

/// The equations of motion the simulator integrates (implemented on the generated crate).
pub trait CraneEquations {
    /// Free trolley: `(y'', theta'', delta'')` for `q = (y, theta, delta)` and force `f_y`.
    fn free(
        &self,
        q: [f64; 3],
        q_d: [f64; 3],
        ship: &MotionSample,
        f_y: f64,
    ) -> Result<[f64; 3], String>;
    /// Held trolley at `y`: `(theta'', delta'')`.
    fn held(
        &self,
        y: f64,
        q: [f64; 2],
        q_d: [f64; 2],
        ship: &MotionSample,
    ) -> Result<[f64; 2], String>;
}

/// Ship motion as the integrator asks for it: at any time, possibly in increasing order.
pub trait MotionInput {
    /// Heave, roll, pitch and their derivatives at time `t`.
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

/// The first-order system integrated.
pub struct CraneSystem<'m, E, M> {
    pub equations: &'m E,
    pub motion: M,
    pub law: TrolleyLaw,
}

/// A right-hand side that cannot be evaluated.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelError(pub String);

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

/// |cos theta| below this: the load is at the height of the trolley, the mass matrix is
/// singular (M33 = m_p l^2 cos^2 theta).
pub const SINGULAR_COS_THETA: f64 = 1e-6;

impl<E: CraneEquations, M: MotionInput> OdeSystem<6> for CraneSystem<'_, E, M> {
    type Error = ModelError;

    fn derivative(&mut self, t: f64, x: &[f64; 6]) -> Result<[f64; 6], ModelError> {
        if x[1].cos().abs() < SINGULAR_COS_THETA {
            return Err(ModelError(format!(
                "singular state: theta = {:.4} deg, the load is level with the trolley",
                x[1].to_degrees()
            )));
        }
        let s = self.motion.motion(t);
        let q = [x[0], x[1], x[2]];
        let q_d = [x[3], x[4], x[5]];
        let acc = match self.law {
            TrolleyLaw::Free => self.equations.free(q, q_d, &s, 0.0),
            TrolleyLaw::Pd { set_point, kp, kd } => {
                let f_y = -kp * (x[0] - set_point) - kd * x[3];
                self.equations.free(q, q_d, &s, f_y)
            }
            TrolleyLaw::Held => self
                .equations
                .held(x[0], [x[1], x[2]], [x[4], x[5]], &s)
                .map(|a| [0.0, a[0], a[1]]),
        }
        .map_err(ModelError)?;
        let y_d = if self.law == TrolleyLaw::Held {
            0.0
        } else {
            x[3]
        };
        Ok([y_d, x[4], x[5], acc[0], acc[1], acc[2]])
    }

    fn component_name(&self, i: usize) -> String {
        STATE_NAMES.get(i).copied().unwrap_or("?").to_string()
    }
}

/// Columns of a recorded time series, SI units (m, rad, m/s, rad/s).
pub const COLUMNS: [&str; 13] = [
    "t", "z", "phi", "psi", "y", "theta", "delta", "z_d", "phi_d", "psi_d", "y_d", "theta_d",
    "delta_d",
];

/// A recorded run: one row per output time, in the order of [`COLUMNS`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Record {
    pub rows: Vec<[f64; 13]>,
    pub stats: ode::Stats,
}

impl Record {
    /// Column `name` as a vector.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = COLUMNS.iter().position(|c| *c == name)?;
        Some(self.rows.iter().map(|r| r[j]).collect())
    }
}

/// A run that ended early: when and why.
#[derive(Clone, Debug, PartialEq)]
pub struct RunError {
    /// Simulated time at which it happened, when known.
    pub t: Option<f64>,
    pub message: String,
}

impl fmt::Display for RunError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.t {
            Some(t) => write!(f, "simulation stopped at t = {t:.4} s: {}", self.message),
            None => write!(f, "simulation: {}", self.message),
        }
    }
}

impl std::error::Error for RunError {}

impl From<IntegrationError<ModelError>> for RunError {
    fn from(e: IntegrationError<ModelError>) -> Self {
        let t = match &e {
            IntegrationError::Model { t, .. }
            | IntegrationError::Diverged { t, .. }
            | IntegrationError::StepSizeUnderflow { t, .. } => Some(*t),
            IntegrationError::BadSettings(_) => None,
        };
        let message = match e {
            IntegrationError::Model { source, .. } => source.0,
            IntegrationError::Diverged { name, value, .. } => {
                format!("the state diverged ({name} = {value})")
            }
            IntegrationError::StepSizeUnderflow { h, .. } => {
                format!("the adaptive step fell to {h:e} s (stiff or singular state)")
            }
            IntegrationError::BadSettings(m) => m,
        };
        RunError { t, message }
    }
}

/// Integrates `system` from `x0` at t = 0 and records every `dt_out` for `n_out` intervals.
pub fn simulate<E: CraneEquations, M: MotionInput>(
    system: &mut CraneSystem<'_, E, M>,
    x0: [f64; 6],
    dt_out: f64,
    n_out: usize,
    method: Method,
) -> Result<Record, RunError> {
    let mut rows = Vec::with_capacity(n_out + 1);
    // The ship motion of the rows is replayed on the output grid after the run.
    let mut times_states = Vec::with_capacity(n_out + 1);
    let stats = ode::integrate(system, 0.0, x0, dt_out, n_out, method, |t, x| {
        times_states.push((t, *x))
    })?;
    let motions = system.motion.replay(0.0, dt_out, n_out);
    for ((t, x), s) in times_states.into_iter().zip(motions) {
        rows.push([
            t, s.heave[0], s.roll[0], s.pitch[0], x[0], x[1], x[2], s.heave[1], s.roll[1],
            s.pitch[1], x[3], x[4], x[5],
        ]);
    }
    Ok(Record { rows, stats })
}
