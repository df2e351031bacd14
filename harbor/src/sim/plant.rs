//! The crane as the integrator sees it: any generated model behind the one interface of
//! [`harbor_eom::Model`], its prescribed motions taken from the ship's six motions and the
//! hoisting profile, its inputs from a controller, its held coordinates kept still.
//!
//! This is the one module where the simulator meets the generated crate. Nothing here knows
//! a model by name: a prescribed motion is supplied by what it is called (`x_s`, `y_s`, `z`,
//! `phi`, `psi`, `chi` for the ship's surge, sway, heave, roll, pitch and yaw in WAMIT's order;
//! `l` for the rope length), and a model that prescribes anything else is refused when the
//! plant is built.

use super::hoist::Hoist;
use super::input::MotionInput;
use crate::control::{Controller, Prescribed};
use crate::ship::MotionSample;
use harbor_eom::{EomError, Model};
use std::fmt;

/// The names under which the ship's motions are prescribed, in WAMIT's mode order.
pub const SHIP_MOTIONS: [&str; 6] = ["x_s", "y_s", "z", "phi", "psi", "chi"];
/// The name of the prescribed rope length.
pub const ROPE_LENGTH: &str = "l";

/// A run stops when a regularity condition changes sign or comes within this much of zero
/// (conditions are written to be of order one where the equations are regular: cos(theta)
/// stops the run within 0.6 deg of theta = 90 deg). Near its singular set a chart's
/// coordinates turn ill-conditioned (delta' grows as 1 / cos(theta)), and for a crane a load
/// level with its trolley is outside what a rope can do.
pub const REGULARITY_MARGIN: f64 = 1e-2;

/// Where a prescribed motion of the model comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// Ship mode 0..6 (surge, sway, heave, roll, pitch, yaw).
    Ship(usize),
    /// The hoisting profile.
    Hoist,
}

/// Why the plant cannot be built or evaluated.
#[derive(Clone, Debug, PartialEq)]
pub struct PlantError(pub String);

impl fmt::Display for PlantError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for PlantError {}

impl From<EomError> for PlantError {
    fn from(e: EomError) -> Self {
        PlantError(e.to_string())
    }
}

/// Where each prescribed motion of `model` comes from, or an error naming the one the
/// simulator cannot supply.
pub fn sources(model: &dyn Model) -> Result<Vec<Source>, PlantError> {
    model
        .prescribed()
        .iter()
        .map(|q| {
            if let Some(k) = SHIP_MOTIONS.iter().position(|&n| n == q.name) {
                Ok(Source::Ship(k))
            } else if q.name == ROPE_LENGTH {
                Ok(Source::Hoist)
            } else {
                Err(PlantError(format!(
                    "model `{}` prescribes `{}` ({}), which the simulator cannot supply: it \
                     supplies the ship's motions {} and the rope length `{ROPE_LENGTH}`",
                    model.name(),
                    q.name,
                    q.doc,
                    SHIP_MOTIONS.join(", ")
                )))
            }
        })
        .collect()
}

/// The crane on the moving ship, ready for the integrator.
pub struct Plant<'a, M> {
    model: &'a dyn Model,
    n: usize,
    held: Vec<bool>,
    sources: Vec<Source>,
    motion: M,
    /// The ship modes that drive the crane (surge..yaw); the others are held at zero.
    modes: [bool; 6],
    hoist: Hoist,
    controller: Box<dyn Controller + 'a>,
    /// The signs of the regularity conditions at the start.
    signs: Vec<f64>,
    /// The last accepted time, for the error of a sign change.
    last_accepted: f64,
    // Scratch.
    s: Vec<f64>,
    s_split: [Vec<f64>; 3],
    u: Vec<f64>,
    q_dd: Vec<f64>,
    g: Vec<f64>,
}

impl<'a, M: MotionInput> Plant<'a, M> {
    /// The plant of `model` with the coordinates marked in `held` kept still, the ship
    /// moving as `motion`, the rope as `hoist` and the inputs from `controller`.
    pub fn new(
        model: &'a dyn Model,
        held: Vec<bool>,
        motion: M,
        hoist: Hoist,
        controller: Box<dyn Controller + 'a>,
    ) -> Result<Self, PlantError> {
        let n = model.coordinates().len();
        if held.len() != n {
            return Err(PlantError(format!(
                "{} held flags for the {n} coordinates of `{}`",
                held.len(),
                model.name()
            )));
        }
        if held.iter().all(|&h| h) {
            return Err(PlantError(format!(
                "every coordinate of `{}` is held: nothing moves",
                model.name()
            )));
        }
        let nu = model.inputs().len();
        if controller.input_count() != nu || controller.state_count() != 2 * n {
            return Err(PlantError(format!(
                "the controller drives {} inputs from {} states; model `{}` has {nu} inputs \
                 and {} states",
                controller.input_count(),
                controller.state_count(),
                model.name(),
                2 * n
            )));
        }
        let sources = sources(model)?;
        let ns = sources.len();
        let ng = model.regularity_conditions().len();
        Ok(Plant {
            model,
            n,
            held,
            sources,
            motion,
            modes: [true; 6],
            hoist,
            controller,
            signs: Vec::new(),
            last_accepted: f64::NAN,
            s: vec![0.0; 3 * ns],
            s_split: std::array::from_fn(|_| vec![0.0; ns]),
            u: vec![0.0; nu],
            q_dd: vec![0.0; n],
            g: vec![0.0; ng],
        })
    }

    /// Only the ship modes marked in `modes` (surge, sway, heave, roll, pitch, yaw) drive
    /// the crane; the others are held at zero (the paper's three: heave, roll, pitch).
    pub fn with_ship_modes(mut self, modes: [bool; 6]) -> Self {
        self.modes = modes;
        self
    }

    /// The model.
    pub fn model(&self) -> &dyn Model {
        self.model
    }

    /// Which coordinates are held.
    pub fn held(&self) -> &[bool] {
        &self.held
    }

    /// The ship motion and the rope length at `t`: the ship's sample and the prescribed
    /// values of the model (value, rate, acceleration of each).
    pub fn prescribed_at(&mut self, t: f64) -> (MotionSample, &[f64]) {
        let mut modes = self.motion.motion(t).to_array();
        for (m, used) in modes.iter_mut().zip(self.modes) {
            if !used {
                *m = [0.0; 3];
            }
        }
        let ship = MotionSample::from_array(modes);
        let rope = self.hoist.at(t);
        for (k, src) in self.sources.iter().enumerate() {
            let v = match src {
                Source::Ship(m) => modes[*m],
                Source::Hoist => rope,
            };
            self.s[3 * k..3 * k + 3].copy_from_slice(&v);
            for (split, vo) in self.s_split.iter_mut().zip(v) {
                split[k] = vo;
            }
        }
        (ship, &self.s)
    }

    /// The inputs at `(t, x)` with the prescribed motions already in place.
    fn inputs(&mut self, t: f64, x: &[f64]) -> Result<(), PlantError> {
        let ship = Prescribed {
            s: &self.s_split[0],
            s_d: &self.s_split[1],
            s_dd: &self.s_split[2],
        };
        self.controller
            .evaluate(t, x, Some(&ship), &mut self.u)
            .map_err(|e| PlantError(format!("controller: {e}")))
    }

    /// The inputs the controller gives at `(t, x)` (for the record).
    pub fn inputs_at(&mut self, t: f64, x: &[f64]) -> Result<&[f64], PlantError> {
        self.prescribed_at(t);
        self.inputs(t, x)?;
        Ok(&self.u)
    }

    fn regularity_error(&self, t: f64, k: usize) -> PlantError {
        let condition = self.model.regularity_conditions()[k];
        let when = if self.last_accepted.is_finite() && self.last_accepted < t {
            format!("between t = {:.6} and {t:.6} s", self.last_accepted)
        } else {
            format!("at t = {t:.6} s")
        };
        PlantError(format!(
            "the state reached the singular configuration of `{}` {when}: {condition} fell \
             below {REGULARITY_MARGIN} or changed sign ({})",
            self.model.name(),
            self.model.singular()
        ))
    }
}

impl<M: MotionInput> super::ode::OdeSystem for Plant<'_, M> {
    type Error = PlantError;

    fn dimension(&self) -> usize {
        2 * self.n
    }

    fn derivative(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), PlantError> {
        let n = self.n;
        self.prescribed_at(t);
        self.inputs(t, x)?;
        let (q, q_d) = x.split_at(n);
        self.model
            .accelerations_held(q, q_d, &self.s, &self.u, &self.held, &mut self.q_dd)?;
        for i in 0..n {
            dx[i] = if self.held[i] { 0.0 } else { q_d[i] };
            dx[n + i] = self.q_dd[i];
        }
        Ok(())
    }

    fn accept(&mut self, t: f64, x: &[f64]) -> Result<(), PlantError> {
        if self.g.is_empty() {
            return Ok(());
        }
        self.prescribed_at(t);
        self.model.regularity(&x[..self.n], &self.s, &mut self.g)?;
        if self.signs.is_empty() {
            if let Some(k) = self.g.iter().position(|&g| g.abs() <= REGULARITY_MARGIN) {
                return Err(self.regularity_error(t, k));
            }
            self.signs = self.g.iter().map(|g| g.signum()).collect();
        } else if let Some(k) =
            (0..self.g.len()).find(|&k| self.g[k] * self.signs[k] <= REGULARITY_MARGIN)
        {
            return Err(self.regularity_error(t, k));
        }
        self.last_accepted = t;
        Ok(())
    }

    fn component_name(&self, i: usize) -> String {
        let c = self.model.coordinates();
        if i < self.n {
            c[i].name.to_string()
        } else {
            format!("{}_d", c[i - self.n].name)
        }
    }
}
