//! The one error type of the control module.

use nalgebra::Complex;
use std::fmt;

/// A state (or input) named by its index and, where the caller gave one, its name.
#[derive(Clone, Debug, PartialEq)]
pub struct Named {
    pub index: usize,
    pub name: Option<String>,
}

impl Named {
    pub(crate) fn index(index: usize) -> Self {
        Self { index, name: None }
    }
}

impl fmt::Display for Named {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.name {
            Some(name) => write!(f, "{name} (state {})", self.index),
            None => write!(f, "state {}", self.index),
        }
    }
}

/// Everything that can go wrong in `control`: bad input (named, with where it is), problems
/// without a solution, and numerical methods that did not converge. Never a panic or a NaN.
#[derive(Clone, Debug, PartialEq)]
pub enum ControlError {
    /// `what` has the wrong shape: `expected`, got `got` (both as "rows x cols" or a length).
    Dimension {
        what: String,
        expected: String,
        got: String,
    },
    /// Entry `(row, col)` of `what` is NaN or infinite (`col` is 0 for vectors).
    NonFinite {
        what: String,
        row: usize,
        col: usize,
        value: f64,
    },
    /// `what` must be symmetric; entries `(row, col)` and `(col, row)` differ by `difference`.
    NotSymmetric {
        what: String,
        row: usize,
        col: usize,
        difference: f64,
    },
    /// `what` (the input weight R) must be positive definite.
    NotPositiveDefinite { what: String },
    /// `what` must be positive semidefinite; its smallest eigenvalue is `eigenvalue`.
    NotPositiveSemidefinite { what: String, eigenvalue: f64 },
    /// A parameter out of its range: `what` = `value`, which must satisfy `requirement`.
    BadParameter {
        what: String,
        value: f64,
        requirement: String,
    },
    /// The mode `eigenvalue` of A (Re >= 0) cannot be moved by the inputs (PBH test);
    /// `state` is the state the mode's left eigenvector weighs most.
    NotStabilizable {
        eigenvalue: Complex<f64>,
        state: Named,
    },
    /// The mode `eigenvalue` of A on the imaginary axis is not seen by the state weight Q
    /// (PBH test on (Q^(1/2), A)): no stabilizing solution exists; `state` is the state the
    /// mode moves most. Weight that state (or its rate).
    NotDetectable {
        eigenvalue: Complex<f64>,
        state: Named,
    },
    /// An iteration (`method`) did not converge in `iterations` steps; `detail` says how far.
    NoConvergence {
        method: String,
        iterations: usize,
        detail: String,
    },
    /// A linear system of `what` is singular or numerically so (`detail`).
    Singular { what: String, detail: String },
    /// The computed solution does not stabilize: the largest real part of A - B K is
    /// `max_real_part` (the problem is at the edge of stabilizability or detectability).
    NotStabilizing { max_real_part: f64 },
    /// The controller has a ship-motion feedforward but was called without the ship motion.
    MissingShipMotion,
}

impl fmt::Display for ControlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Dimension {
                what,
                expected,
                got,
            } => write!(f, "{what}: expected {expected}, got {got}"),
            Self::NonFinite {
                what,
                row,
                col,
                value,
            } => write!(
                f,
                "{what}: entry ({row}, {col}) is {value}, not a finite number"
            ),
            Self::NotSymmetric {
                what,
                row,
                col,
                difference,
            } => write!(
                f,
                "{what} is not symmetric: entries ({row}, {col}) and ({col}, {row}) differ by {difference:e}"
            ),
            Self::NotPositiveDefinite { what } => {
                write!(f, "{what} is not positive definite")
            }
            Self::NotPositiveSemidefinite { what, eigenvalue } => write!(
                f,
                "{what} is not positive semidefinite (smallest eigenvalue {eigenvalue:e})"
            ),
            Self::BadParameter {
                what,
                value,
                requirement,
            } => write!(f, "{what} = {value}: must be {requirement}"),
            Self::NotStabilizable { eigenvalue, state } => write!(
                f,
                "not stabilizable: the mode {} of A is not moved by any input (it shows most in {state})",
                fmt_complex(*eigenvalue)
            ),
            Self::NotDetectable { eigenvalue, state } => write!(
                f,
                "not detectable: the mode {} of A on the imaginary axis is not weighted by Q \
                 (it moves {state} most; weight that state or its rate)",
                fmt_complex(*eigenvalue)
            ),
            Self::NoConvergence {
                method,
                iterations,
                detail,
            } => write!(
                f,
                "{method} did not converge in {iterations} iterations: {detail}"
            ),
            Self::Singular { what, detail } => write!(f, "{what} is singular: {detail}"),
            Self::NotStabilizing { max_real_part } => write!(
                f,
                "the computed gain does not stabilize: an eigenvalue of A - B K has real part {max_real_part:e}"
            ),
            Self::MissingShipMotion => write!(
                f,
                "the controller has a ship-motion feedforward but was given no ship motion"
            ),
        }
    }
}

impl std::error::Error for ControlError {}

pub(crate) fn fmt_complex(z: Complex<f64>) -> String {
    if z.im == 0.0 {
        format!("{:.6e}", z.re)
    } else {
        format!(
            "{:.6e} {} {:.6e} i",
            z.re,
            if z.im < 0.0 { '-' } else { '+' },
            z.im.abs()
        )
    }
}
