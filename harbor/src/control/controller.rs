//! The controllers the simulator calls at every evaluation of the right-hand side.
//!
//! [`Controller`] is object safe (`&mut dyn Controller`, `Box<dyn Controller>`): the
//! simulator holds one controller chosen at run time from a scenario, and a virtual call
//! per step costs nothing next to the equations of motion. The output goes into a slice the
//! caller owns, and every implementation keeps its scratch space, so an evaluation does not
//! allocate.
//!
//! Contract: a controller is a static law `u = u(t, x, s)`. Integrators evaluate it at stage
//! times out of order (RK4 at t, t + h/2 twice, t + h; Dormand-Prince also at rejected
//! steps), so an implementation must not keep state between calls beyond scratch space.
//! Sampled (zero-order-hold) or integrating controllers need state advanced by the
//! simulator once per accepted step; none is provided here.

use super::error::ControlError;
use super::limits::DriveLimits;
use super::linalg::{check_finite, check_finite_slice};
use super::shaping::Profile;
use nalgebra::DMatrix;
use std::fmt::Debug;
use std::sync::Arc;

/// The prescribed motion (the ship's) as measured or predicted, in the model's order (for
/// the crane (z, phi, psi)): values, rates and accelerations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prescribed<'a> {
    pub s: &'a [f64],
    pub s_d: &'a [f64],
    pub s_dd: &'a [f64],
}

/// A control law the simulator calls each step.
pub trait Controller {
    /// Number of inputs u (the model's input order).
    fn input_count(&self) -> usize;
    /// Number of states x = (q, q').
    fn state_count(&self) -> usize;
    /// Writes the inputs at time `t` and state `x` into `u` (`input_count` long). `ship` is
    /// the prescribed motion, when the caller has it; a law that needs it and gets `None`
    /// returns [`ControlError::MissingShipMotion`].
    fn evaluate(
        &mut self,
        t: f64,
        x: &[f64],
        ship: Option<&Prescribed<'_>>,
        u: &mut [f64],
    ) -> Result<(), ControlError>;
}

impl<C: Controller + ?Sized> Controller for Box<C> {
    fn input_count(&self) -> usize {
        (**self).input_count()
    }
    fn state_count(&self) -> usize {
        (**self).state_count()
    }
    fn evaluate(
        &mut self,
        t: f64,
        x: &[f64],
        ship: Option<&Prescribed<'_>>,
        u: &mut [f64],
    ) -> Result<(), ControlError> {
        (**self).evaluate(t, x, ship, u)
    }
}

fn check_call(
    who: &str,
    states: usize,
    inputs: usize,
    x: &[f64],
    u: &[f64],
) -> Result<(), ControlError> {
    if x.len() != states {
        return Err(ControlError::Dimension {
            what: format!("{who}: state x"),
            expected: states.to_string(),
            got: x.len().to_string(),
        });
    }
    if u.len() != inputs {
        return Err(ControlError::Dimension {
            what: format!("{who}: input buffer u"),
            expected: inputs.to_string(),
            got: u.len().to_string(),
        });
    }
    check_finite_slice(|| format!("{who}: state x"), x)
}

/// Every input zero. (The trolley "held" by its brake is a constraint of the model, not a
/// force; this is the free trolley.)
#[derive(Clone, Debug, PartialEq)]
pub struct Off {
    pub inputs: usize,
    pub states: usize,
}

impl Controller for Off {
    fn input_count(&self) -> usize {
        self.inputs
    }
    fn state_count(&self) -> usize {
        self.states
    }
    fn evaluate(
        &mut self,
        _t: f64,
        x: &[f64],
        _ship: Option<&Prescribed<'_>>,
        u: &mut [f64],
    ) -> Result<(), ControlError> {
        check_call("Off controller", self.states, self.inputs, x, u)?;
        u.fill(0.0);
        Ok(())
    }
}

/// One PD term: `u[input] += -kp (q[coordinate] - set_point) - kd q'[coordinate]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PdTerm {
    pub input: usize,
    pub coordinate: usize,
    pub kp: f64,
    pub kd: f64,
    pub set_point: f64,
}

/// Sums of PD terms per input, then the drive limits. With the single term
/// `(input 0, coordinate y)` this is the simulator's trolley law
/// `f_y = -kp (y - y_set) - kd y'`.
#[derive(Clone, Debug, PartialEq)]
pub struct Pd {
    n_q: usize,
    terms: Vec<PdTerm>,
    limits: DriveLimits,
}

impl Pd {
    /// A PD law on a model with `n_q` coordinates; the input count is that of `limits`.
    pub fn new(n_q: usize, terms: Vec<PdTerm>, limits: DriveLimits) -> Result<Self, ControlError> {
        let m = limits.inputs.len();
        limits.check(m, n_q)?;
        for (i, t) in terms.iter().enumerate() {
            if t.input >= m || t.coordinate >= n_q {
                return Err(ControlError::Dimension {
                    what: format!("PD term {i} (input, coordinate)"),
                    expected: format!("input < {m}, coordinate < {n_q}"),
                    got: format!("({}, {})", t.input, t.coordinate),
                });
            }
            for (what, v) in [("kp", t.kp), ("kd", t.kd), ("set_point", t.set_point)] {
                if !v.is_finite() {
                    return Err(ControlError::BadParameter {
                        what: format!("PD term {i}: {what}"),
                        value: v,
                        requirement: "finite".into(),
                    });
                }
            }
        }
        Ok(Self { n_q, terms, limits })
    }
}

impl Controller for Pd {
    fn input_count(&self) -> usize {
        self.limits.inputs.len()
    }
    fn state_count(&self) -> usize {
        2 * self.n_q
    }
    fn evaluate(
        &mut self,
        _t: f64,
        x: &[f64],
        _ship: Option<&Prescribed<'_>>,
        u: &mut [f64],
    ) -> Result<(), ControlError> {
        check_call("PD controller", 2 * self.n_q, self.input_count(), x, u)?;
        u.fill(0.0);
        for t in &self.terms {
            u[t.input] +=
                -t.kp * (x[t.coordinate] - t.set_point) - t.kd * x[self.n_q + t.coordinate];
        }
        check_finite_slice(|| "PD controller: output u".into(), u)?;
        self.limits.apply(&x[..self.n_q], u);
        Ok(())
    }
}

/// A reference for the LQR: the state to track and the input that goes with it.
pub trait Reference: Debug + Send + Sync {
    fn state_count(&self) -> usize;
    fn input_count(&self) -> usize;
    /// Writes x_ref(t) and u_ref(t) (the feedforward input of the reference motion).
    fn sample(&self, t: f64, x_ref: &mut [f64], u_ref: &mut [f64]);
}

/// A constant reference (an equilibrium and its input).
#[derive(Clone, Debug, PartialEq)]
pub struct Setpoint {
    pub x: Vec<f64>,
    pub u: Vec<f64>,
}

impl Reference for Setpoint {
    fn state_count(&self) -> usize {
        self.x.len()
    }
    fn input_count(&self) -> usize {
        self.u.len()
    }
    fn sample(&self, _t: f64, x_ref: &mut [f64], u_ref: &mut [f64]) {
        x_ref.copy_from_slice(&self.x);
        u_ref.copy_from_slice(&self.u);
    }
}

/// A point-to-point move of one coordinate: x_ref is `rest` with the coordinate's position
/// and rate taken from `profile`; optionally u_ref[input] = mass * acceleration (the force
/// that accelerates the moving mass along the profile, swing-free: for the trolley the
/// trolley and load masses together), every other u_ref zero.
#[derive(Clone, Debug)]
pub struct AxisMove {
    rest: Vec<f64>,
    n_inputs: usize,
    position: usize,
    rate: usize,
    profile: Arc<dyn Profile>,
    force: Option<(usize, f64)>,
}

impl AxisMove {
    /// `rest`: the reference state apart from the moving coordinate (length 2 n_q);
    /// `coordinate`: index in q of the moving coordinate (its rate is at n_q + coordinate).
    pub fn new(
        rest: Vec<f64>,
        n_inputs: usize,
        coordinate: usize,
        profile: Arc<dyn Profile>,
    ) -> Result<Self, ControlError> {
        if rest.is_empty() || !rest.len().is_multiple_of(2) || coordinate >= rest.len() / 2 {
            return Err(ControlError::Dimension {
                what: "axis move: rest state (q, q') and coordinate".into(),
                expected: "an even, non-zero length 2 n_q and a coordinate < n_q".into(),
                got: format!("length {}, coordinate {coordinate}", rest.len()),
            });
        }
        check_finite_slice(|| "axis move: rest state".into(), &rest)?;
        let n_q = rest.len() / 2;
        Ok(Self {
            rest,
            n_inputs,
            position: coordinate,
            rate: n_q + coordinate,
            profile,
            force: None,
        })
    }

    /// Adds the feedforward `u_ref[input] = mass * acceleration`.
    pub fn with_force_feedforward(mut self, input: usize, mass: f64) -> Result<Self, ControlError> {
        if input >= self.n_inputs {
            return Err(ControlError::Dimension {
                what: "axis move: feedforward input".into(),
                expected: format!("an index below {}", self.n_inputs),
                got: input.to_string(),
            });
        }
        if !mass.is_finite() {
            return Err(ControlError::BadParameter {
                what: "axis move: feedforward mass".into(),
                value: mass,
                requirement: "finite".into(),
            });
        }
        self.force = Some((input, mass));
        Ok(self)
    }
}

impl Reference for AxisMove {
    fn state_count(&self) -> usize {
        self.rest.len()
    }
    fn input_count(&self) -> usize {
        self.n_inputs
    }
    fn sample(&self, t: f64, x_ref: &mut [f64], u_ref: &mut [f64]) {
        let s = self.profile.sample(t);
        x_ref.copy_from_slice(&self.rest);
        x_ref[self.position] = s.position;
        x_ref[self.rate] = s.velocity;
        u_ref.fill(0.0);
        if let Some((i, mass)) = self.force {
            u_ref[i] = mass * s.acceleration;
        }
    }
}

/// The ship-motion feedforward `u_ff = F w`, w = (s, s', s'') stacked (3 n_s long).
#[derive(Clone, Debug, PartialEq)]
pub struct ShipFeedforward {
    gain: DMatrix<f64>,
    n_s: usize,
}

impl ShipFeedforward {
    /// Any gain F (inputs x 3 n_s), e.g. computed by the caller from the linearization.
    pub fn new(gain: DMatrix<f64>, n_s: usize) -> Result<Self, ControlError> {
        if gain.ncols() != 3 * n_s || n_s == 0 {
            return Err(ControlError::Dimension {
                what: "ship feedforward gain".into(),
                expected: format!("m x {} (s, s', s'' of {n_s} motions)", 3 * n_s),
                got: format!("{} x {}", gain.nrows(), gain.ncols()),
            });
        }
        check_finite("ship feedforward gain", &gain)?;
        Ok(Self { gain, n_s })
    }

    /// Static cancellation: for `x' = A x + B u + E w` (E: states x 3 n_s, the derivative
    /// of the linearized right-hand side with respect to the ship motion, its rates and
    /// accelerations), `F = -B^+ E`, the input that removes the part of the excitation
    /// `E w` that the inputs can reach, in the least-squares sense: `B u_ff + E w` is then
    /// orthogonal to the columns of B, and zero when the excitation enters where the inputs
    /// do (a matched disturbance, E = B G). Unweighted: rows of mixed units (m/s^2, rad/s^2)
    /// count alike; scale the rows of B and E before the call to weigh them otherwise.
    /// B must have independent columns.
    pub fn static_cancellation(b: &DMatrix<f64>, e: &DMatrix<f64>) -> Result<Self, ControlError> {
        if e.nrows() != b.nrows()
            || !e.ncols().is_multiple_of(3)
            || e.ncols() == 0
            || b.ncols() == 0
        {
            return Err(ControlError::Dimension {
                what: "ship feedforward: B and E".into(),
                expected: "the same rows, E with 3 n_s columns".into(),
                got: format!(
                    "B {} x {}, E {} x {}",
                    b.nrows(),
                    b.ncols(),
                    e.nrows(),
                    e.ncols()
                ),
            });
        }
        check_finite("ship feedforward: B", b)?;
        check_finite("ship feedforward: E", e)?;
        let svd = b.clone().svd(true, true);
        let smax = svd.singular_values.max();
        let smin = svd.singular_values.min();
        if !(smin > 1e-12 * smax) {
            return Err(ControlError::Singular {
                what: "ship feedforward: B".into(),
                detail: format!("its columns are dependent (singular values {smax:e} .. {smin:e})"),
            });
        }
        let pinv = svd
            .pseudo_inverse(0.0)
            .map_err(|m| ControlError::Singular {
                what: "ship feedforward: B".into(),
                detail: m.to_string(),
            })?;
        Self::new(-(pinv * e), e.ncols() / 3)
    }

    pub fn gain(&self) -> &DMatrix<f64> {
        &self.gain
    }
}

/// `u = u_ref(t) - K (x - x_ref(t)) + F w`, then the drive limits.
#[derive(Clone, Debug)]
pub struct Lqr {
    k: DMatrix<f64>,
    n_q: usize,
    reference: Option<Arc<dyn Reference>>,
    ship: Option<ShipFeedforward>,
    limits: DriveLimits,
    x_ref: Vec<f64>,
    u_ref: Vec<f64>,
}

impl Lqr {
    /// A regulator to x = 0 with gain `k` (inputs x states, states = 2 n_q).
    pub fn new(k: DMatrix<f64>, limits: DriveLimits) -> Result<Self, ControlError> {
        let (m, nx) = k.shape();
        if m == 0 || nx == 0 || nx % 2 != 0 {
            return Err(ControlError::Dimension {
                what: "LQR controller: gain K".into(),
                expected: "m x 2 n_q, m >= 1".into(),
                got: format!("{m} x {nx}"),
            });
        }
        check_finite("LQR controller: gain K", &k)?;
        limits.check(m, nx / 2)?;
        Ok(Self {
            k,
            n_q: nx / 2,
            reference: None,
            ship: None,
            limits,
            x_ref: vec![0.0; nx],
            u_ref: vec![0.0; m],
        })
    }

    /// Tracks `reference` instead of x = 0.
    pub fn with_reference(mut self, reference: Arc<dyn Reference>) -> Result<Self, ControlError> {
        if reference.state_count() != self.k.ncols() || reference.input_count() != self.k.nrows() {
            return Err(ControlError::Dimension {
                what: "LQR controller: reference (states, inputs)".into(),
                expected: format!("({}, {})", self.k.ncols(), self.k.nrows()),
                got: format!("({}, {})", reference.state_count(), reference.input_count()),
            });
        }
        self.reference = Some(reference);
        Ok(self)
    }

    /// Adds the ship-motion feedforward.
    pub fn with_ship_feedforward(mut self, ff: ShipFeedforward) -> Result<Self, ControlError> {
        if ff.gain.nrows() != self.k.nrows() {
            return Err(ControlError::Dimension {
                what: "LQR controller: ship feedforward gain rows".into(),
                expected: self.k.nrows().to_string(),
                got: ff.gain.nrows().to_string(),
            });
        }
        self.ship = Some(ff);
        Ok(self)
    }

    pub fn gain(&self) -> &DMatrix<f64> {
        &self.k
    }
}

impl Controller for Lqr {
    fn input_count(&self) -> usize {
        self.k.nrows()
    }
    fn state_count(&self) -> usize {
        self.k.ncols()
    }
    fn evaluate(
        &mut self,
        t: f64,
        x: &[f64],
        ship: Option<&Prescribed<'_>>,
        u: &mut [f64],
    ) -> Result<(), ControlError> {
        let (m, nx) = self.k.shape();
        check_call("LQR controller", nx, m, x, u)?;
        if let Some(r) = &self.reference {
            r.sample(t, &mut self.x_ref, &mut self.u_ref);
            check_finite_slice(
                || "LQR controller: reference state x_ref(t)".into(),
                &self.x_ref,
            )?;
            check_finite_slice(
                || "LQR controller: reference input u_ref(t)".into(),
                &self.u_ref,
            )?;
        }
        for (i, ui) in u.iter_mut().enumerate() {
            let mut s = self.u_ref[i];
            for j in 0..nx {
                s -= self.k[(i, j)] * (x[j] - self.x_ref[j]);
            }
            *ui = s;
        }
        if let Some(ff) = &self.ship {
            let w = ship.ok_or(ControlError::MissingShipMotion)?;
            let n_s = ff.n_s;
            for (what, v) in [("s", w.s), ("s'", w.s_d), ("s''", w.s_dd)] {
                if v.len() != n_s {
                    return Err(ControlError::Dimension {
                        what: format!("LQR controller: ship motion {what}"),
                        expected: n_s.to_string(),
                        got: v.len().to_string(),
                    });
                }
                check_finite_slice(|| format!("LQR controller: ship motion {what}"), v)?;
            }
            for (i, ui) in u.iter_mut().enumerate() {
                let mut s = 0.0;
                for j in 0..n_s {
                    s += ff.gain[(i, j)] * w.s[j]
                        + ff.gain[(i, n_s + j)] * w.s_d[j]
                        + ff.gain[(i, 2 * n_s + j)] * w.s_dd[j];
                }
                *ui += s;
            }
        }
        check_finite_slice(|| "LQR controller: output u".into(), u)?;
        self.limits.apply(&x[..self.n_q], u);
        Ok(())
    }
}
