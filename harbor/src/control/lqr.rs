//! The linear-quadratic regulator: weights a user can read, the gain, the closed-loop modes.
//!
//! For `x' = A x + B u` and the cost integral of `x^T Q x + 2 x^T N u + u^T R u`, the optimal
//! law is `u = -K (x - x_ref)` with `K = R^-1 (B^T P + N^T)` and P the stabilizing solution
//! of the CARE ([`care`](super::care)).
//!
//! # Weights: Bryson's rule
//! Q and R are diagonal here, one [`Weight`] per state and per input, in the model's order
//! (for the crane `(y, theta, delta, y', theta', delta')` and `(f_y)`). The documented
//! default is Bryson's rule: the weight of a quantity is `1 / (largest acceptable value)^2`,
//! so that each term of the cost is 1 when its quantity is at its limit
//! ([`Weight::bryson`]). A state that may wander (any value acceptable) gets weight 0
//! ([`Weight::free`]); an explicit weight ([`Weight::value`]) is there for tuning.
//! Full matrices Q, R, N go through [`lqr_matrices`].

use super::error::{ControlError, Named};
use super::riccati::{CareOptions, care_with};
use nalgebra::{Complex, DMatrix};

/// The weight of one state or input, named for errors and reports.
#[derive(Clone, Debug, PartialEq)]
pub struct Weight {
    /// What it weighs, e.g. "theta (sway, rad)".
    pub name: String,
    /// The diagonal entry of Q or R.
    pub value: f64,
}

impl Weight {
    /// Bryson's rule: `1 / max_acceptable^2`. `max_acceptable` must be positive (infinite
    /// is allowed: weight 0, the quantity is free).
    pub fn bryson(name: &str, max_acceptable: f64) -> Result<Self, ControlError> {
        if !(max_acceptable > 0.0) {
            return Err(ControlError::BadParameter {
                what: format!("largest acceptable value of {name}"),
                value: max_acceptable,
                requirement: "positive (infinite for an unweighted quantity)".into(),
            });
        }
        Ok(Self {
            name: name.to_string(),
            value: 1.0 / (max_acceptable * max_acceptable),
        })
    }

    /// Weight 0: any value of this state is acceptable (not allowed for inputs).
    pub fn free(name: &str) -> Self {
        Self {
            name: name.to_string(),
            value: 0.0,
        }
    }

    /// An explicit weight (>= 0 for states, > 0 for inputs; checked by [`lqr`]).
    pub fn value(name: &str, value: f64) -> Self {
        Self {
            name: name.to_string(),
            value,
        }
    }
}

/// Diagonal weights per state and per input, in the model's order.
#[derive(Clone, Debug, PartialEq)]
pub struct LqrWeights {
    pub states: Vec<Weight>,
    pub inputs: Vec<Weight>,
}

impl LqrWeights {
    /// Bryson's rule from `(name, largest acceptable value)` pairs (units of the state:
    /// m, rad, m/s, rad/s, N).
    pub fn bryson(states: &[(&str, f64)], inputs: &[(&str, f64)]) -> Result<Self, ControlError> {
        Ok(Self {
            states: states
                .iter()
                .map(|(n, v)| Weight::bryson(n, *v))
                .collect::<Result<_, _>>()?,
            inputs: inputs
                .iter()
                .map(|(n, v)| Weight::bryson(n, *v))
                .collect::<Result<_, _>>()?,
        })
    }

    fn check(&self) -> Result<(), ControlError> {
        for w in &self.states {
            if !(w.value >= 0.0 && w.value.is_finite()) {
                return Err(ControlError::BadParameter {
                    what: format!("state weight of {}", w.name),
                    value: w.value,
                    requirement: "finite and >= 0".into(),
                });
            }
        }
        for w in &self.inputs {
            if !(w.value > 0.0 && w.value.is_finite()) {
                return Err(ControlError::BadParameter {
                    what: format!("input weight of {}", w.name),
                    value: w.value,
                    requirement: "finite and > 0 (an input without cost has no optimum)".into(),
                });
            }
        }
        Ok(())
    }

    /// Q = diag(state weights).
    pub fn q(&self) -> DMatrix<f64> {
        DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
            self.states.len(),
            self.states.iter().map(|w| w.value),
        ))
    }

    /// R = diag(input weights).
    pub fn r(&self) -> DMatrix<f64> {
        DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
            self.inputs.len(),
            self.inputs.iter().map(|w| w.value),
        ))
    }
}

/// One closed-loop eigenvalue with its natural frequency and damping ratio.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mode {
    pub eigenvalue: Complex<f64>,
    /// |lambda| (rad/s).
    pub natural_frequency: f64,
    /// -Re lambda / |lambda| (1 for a real stable eigenvalue).
    pub damping_ratio: f64,
}

impl Mode {
    pub fn new(eigenvalue: Complex<f64>) -> Self {
        let w = eigenvalue.norm();
        Self {
            eigenvalue,
            natural_frequency: w,
            damping_ratio: if w > 0.0 { -eigenvalue.re / w } else { 0.0 },
        }
    }
}

/// An LQR design.
#[derive(Clone, Debug, PartialEq)]
pub struct LqrDesign {
    /// The gain (inputs x states): u = -K (x - x_ref).
    pub k: DMatrix<f64>,
    /// The Riccati solution.
    pub p: DMatrix<f64>,
    /// The closed-loop modes of A - B K, by increasing natural frequency (conjugate pairs
    /// both listed, positive imaginary part first).
    pub modes: Vec<Mode>,
    /// The CARE's residual norm and relative residual (see [`CareSolution`](super::CareSolution)).
    pub residual_norm: f64,
    pub relative_residual: f64,
}

impl LqrDesign {
    /// The smallest damping ratio of the closed loop.
    pub fn min_damping_ratio(&self) -> f64 {
        self.modes
            .iter()
            .map(|m| m.damping_ratio)
            .fold(f64::INFINITY, f64::min)
    }
}

fn name_state(e: ControlError, names: &[String]) -> ControlError {
    let fix = |s: Named| Named {
        name: names.get(s.index).cloned(),
        index: s.index,
    };
    match e {
        ControlError::NotStabilizable { eigenvalue, state } => ControlError::NotStabilizable {
            eigenvalue,
            state: fix(state),
        },
        ControlError::NotDetectable { eigenvalue, state } => ControlError::NotDetectable {
            eigenvalue,
            state: fix(state),
        },
        other => other,
    }
}

/// The LQR gain for `x' = A x + B u` with diagonal weights (one per state and per input).
pub fn lqr(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    weights: &LqrWeights,
) -> Result<LqrDesign, ControlError> {
    weights.check()?;
    if weights.states.len() != a.nrows() {
        return Err(ControlError::Dimension {
            what: "LQR state weights".into(),
            expected: format!("{} (one per state of A)", a.nrows()),
            got: weights.states.len().to_string(),
        });
    }
    if weights.inputs.len() != b.ncols() {
        return Err(ControlError::Dimension {
            what: "LQR input weights".into(),
            expected: format!("{} (one per column of B)", b.ncols()),
            got: weights.inputs.len().to_string(),
        });
    }
    let names: Vec<String> = weights.states.iter().map(|w| w.name.clone()).collect();
    lqr_matrices(a, b, &weights.q(), &weights.r(), None, Some(&names))
}

/// The LQR gain for full weight matrices Q, R and an optional cross weight N;
/// `state_names` (if given) name the states in errors.
pub fn lqr_matrices(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n_cross: Option<&DMatrix<f64>>,
    state_names: Option<&[String]>,
) -> Result<LqrDesign, ControlError> {
    let s = care_with(a, b, q, r, n_cross, &CareOptions::default())
        .map_err(|e| name_state(e, state_names.unwrap_or(&[])))?;
    Ok(LqrDesign {
        modes: modes(&s.closed_loop_eigenvalues),
        k: s.k,
        p: s.p,
        residual_norm: s.residual_norm,
        relative_residual: s.relative_residual,
    })
}

/// Modes of a list of eigenvalues, by increasing natural frequency, then imaginary part
/// descending.
pub fn modes(eigenvalues: &[Complex<f64>]) -> Vec<Mode> {
    let mut m: Vec<Mode> = eigenvalues.iter().map(|&z| Mode::new(z)).collect();
    m.sort_by(|x, y| {
        x.natural_frequency
            .total_cmp(&y.natural_frequency)
            .then(y.eigenvalue.im.total_cmp(&x.eigenvalue.im))
    });
    m
}
