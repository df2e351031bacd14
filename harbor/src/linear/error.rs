//! The one error type of the linear analysis.

use std::fmt;

/// Why a linear analysis could not be done. Every variant names what is wrong and where.
#[derive(Clone, Debug, PartialEq)]
pub enum LinearError {
    /// The linear model is malformed: a dimension, a name, a non-finite entry or a state
    /// layout that is not x = (q, q').
    Model(String),
    /// A pole of A lies on the imaginary axis away from zero: an undamped resonance, whose
    /// steady response is unbounded. The poles as (real, imaginary) parts, 1/s.
    UndampedResonance { poles: Vec<(f64, f64)> },
    /// A pole of A has a positive real part: the equilibrium is unstable and has no
    /// stationary response.
    Unstable { poles: Vec<(f64, f64)> },
    /// The eigenvalue iteration for the poles of A did not converge.
    Eigenvalues(String),
    /// A parameter is out of range (the name says which, with its unit).
    Parameter {
        name: String,
        value: f64,
        expected: &'static str,
    },
    /// The ship's RAO is not finite at a frequency and heading.
    Rao {
        omega: f64,
        heading_deg: f64,
        mode: &'static str,
        value: String,
    },
    /// A scatter diagram is malformed: its name (file), where (line and column, or row and
    /// column of the table) and what is wrong.
    Scatter {
        source: String,
        location: String,
        message: String,
    },
    /// A limit names no channel of the model, or its value is not usable.
    Limit(String),
    /// The wave spectrum of a sea state could not be built.
    Spectrum(String),
    /// A figure could not be written.
    Plot(String),
}

fn fmt_poles(poles: &[(f64, f64)]) -> String {
    poles
        .iter()
        .map(|(re, im)| {
            if *im >= 0.0 {
                format!("{re:.6e} + {im:.6}i")
            } else {
                format!("{re:.6e} - {:.6}i", -im)
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

impl fmt::Display for LinearError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LinearError::Model(m) => write!(f, "linear model: {m}"),
            LinearError::UndampedResonance { poles } => write!(
                f,
                "linear model: undamped resonance, poles of A on the imaginary axis at {} \
                 (1/s; natural periods {}); its steady response is unbounded: add damping",
                fmt_poles(poles),
                poles
                    .iter()
                    .filter(|(_, im)| *im > 0.0)
                    .map(|(_, im)| format!("{:.4} s", 2.0 * std::f64::consts::PI / im))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            LinearError::Unstable { poles } => write!(
                f,
                "linear model: unstable equilibrium, poles of A with a positive real part at \
                 {} (1/s); there is no stationary response",
                fmt_poles(poles)
            ),
            LinearError::Eigenvalues(m) => write!(f, "poles of A: {m}"),
            LinearError::Parameter {
                name,
                value,
                expected,
            } => write!(f, "{name} is {value}, expected {expected}"),
            LinearError::Rao {
                omega,
                heading_deg,
                mode,
                value,
            } => write!(
                f,
                "ship RAO of {mode} at omega {omega} rad/s, heading {heading_deg} deg is {value}, \
                 expected a finite complex number"
            ),
            LinearError::Scatter {
                source,
                location,
                message,
            } => {
                if location.is_empty() {
                    write!(f, "scatter diagram {source}: {message}")
                } else {
                    write!(f, "scatter diagram {source}: {location}: {message}")
                }
            }
            LinearError::Limit(m) => write!(f, "limit: {m}"),
            LinearError::Spectrum(m) => write!(f, "wave spectrum: {m}"),
            LinearError::Plot(m) => write!(f, "figure: {m}"),
        }
    }
}

impl std::error::Error for LinearError {}
