//! Drive limits: force saturation and travel limits, applied to every controller's output.
//!
//! The rule, per input i (a generalized force acting on coordinate `travel.coordinate`,
//! positive in the coordinate's positive direction):
//! 1. `u_i` is clipped to `[-force_max, force_max]`;
//! 2. at or beyond the travel limit the drive does not push further out: if
//!    `q >= travel.max` a positive `u_i` becomes 0, if `q <= travel.min` a negative one does.
//!    Pushing back toward the range is always allowed.
//!
//! The rule does not brake: a trolley that reaches its limit at speed coasts beyond it
//! (the end buffers are outside this model); a controller that tracks a reference inside the
//! range keeps it inside. No value is a hidden default: [`InputLimit::unlimited`] says so
//! explicitly, and the lead sets the crane's figures (docs/control.md proposes some).

use super::error::ControlError;

/// The travel range of the coordinate an input drives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TravelLimit {
    /// Index of the coordinate in q (not in the state x = (q, q')).
    pub coordinate: usize,
    /// Lower and upper end of the range (m or rad).
    pub min: f64,
    pub max: f64,
}

/// The limits of one input.
#[derive(Clone, Debug, PartialEq)]
pub struct InputLimit {
    /// The input's name, for errors (e.g. "f_y").
    pub name: String,
    /// Largest magnitude of the force (N, or N m); `f64::INFINITY` for none.
    pub force_max: f64,
    /// The travel range, if any.
    pub travel: Option<TravelLimit>,
}

impl InputLimit {
    /// No limit at all (explicitly).
    pub fn unlimited(name: &str) -> Self {
        Self {
            name: name.to_string(),
            force_max: f64::INFINITY,
            travel: None,
        }
    }

    /// A force limit only.
    pub fn force(name: &str, force_max: f64) -> Self {
        Self {
            name: name.to_string(),
            force_max,
            travel: None,
        }
    }

    /// A force limit and a travel range on coordinate `coordinate` of q.
    pub fn force_and_travel(
        name: &str,
        force_max: f64,
        coordinate: usize,
        min: f64,
        max: f64,
    ) -> Self {
        Self {
            name: name.to_string(),
            force_max,
            travel: Some(TravelLimit {
                coordinate,
                min,
                max,
            }),
        }
    }
}

/// The limits of every input, in the model's input order.
#[derive(Clone, Debug, PartialEq)]
pub struct DriveLimits {
    pub inputs: Vec<InputLimit>,
}

impl DriveLimits {
    /// No limits on any of the named inputs.
    pub fn unlimited(names: &[&str]) -> Self {
        Self {
            inputs: names.iter().map(|n| InputLimit::unlimited(n)).collect(),
        }
    }

    /// Checks the limits against a model with `n_inputs` inputs and `n_q` coordinates.
    pub fn check(&self, n_inputs: usize, n_q: usize) -> Result<(), ControlError> {
        if self.inputs.len() != n_inputs {
            return Err(ControlError::Dimension {
                what: "drive limits".into(),
                expected: format!("{n_inputs} (one per input)"),
                got: self.inputs.len().to_string(),
            });
        }
        for l in &self.inputs {
            if !(l.force_max > 0.0) {
                return Err(ControlError::BadParameter {
                    what: format!("drive limits: force_max of {}", l.name),
                    value: l.force_max,
                    requirement: "positive (infinite for no limit)".into(),
                });
            }
            if let Some(t) = &l.travel {
                if t.coordinate >= n_q {
                    return Err(ControlError::Dimension {
                        what: format!("drive limits: travel coordinate of {}", l.name),
                        expected: format!("an index below {n_q}"),
                        got: t.coordinate.to_string(),
                    });
                }
                if !(t.min.is_finite() && t.max.is_finite() && t.min < t.max) {
                    return Err(ControlError::BadParameter {
                        what: format!("drive limits: travel range of {} (min {})", l.name, t.min),
                        value: t.max,
                        requirement: "finite, with min < max".into(),
                    });
                }
            }
        }
        Ok(())
    }

    /// Applies the rule of the module documentation to `u` in place, given the coordinates
    /// `q`. Returns whether any input was changed. Assumes [`check`](Self::check) passed
    /// for these sizes (indices out of range are skipped, never a panic).
    pub fn apply(&self, q: &[f64], u: &mut [f64]) -> bool {
        let mut changed = false;
        for (ui, l) in u.iter_mut().zip(&self.inputs) {
            let before = *ui;
            *ui = ui.clamp(-l.force_max, l.force_max);
            if let Some(t) = &l.travel
                && let Some(&x) = q.get(t.coordinate)
                && ((x >= t.max && *ui > 0.0) || (x <= t.min && *ui < 0.0))
            {
                *ui = 0.0;
            }
            changed |= *ui != before;
        }
        changed
    }
}
