//! Transfer functions H(w) = (i w I - A)^{-1} (E0 + i w E1 - w^2 E2) from each prescribed
//! motion to each state (coordinate and rate).

use super::{LinearError, LinearModel};
use nalgebra::DMatrix;
use num_complex::Complex64;

/// H(w) of `model` at one frequency `omega` (rad/s, finite and > 0): 2n x m, rows the states
/// (coordinates then rates), columns the motions. For s = Re{S e^{i w t}} the steady state
/// is x = Re{H S e^{i w t}}.
pub fn transfer(model: &LinearModel, omega: f64) -> Result<DMatrix<Complex64>, LinearError> {
    model.validate()?;
    transfer_unchecked(model, omega)
}

pub(crate) fn transfer_unchecked(
    model: &LinearModel,
    omega: f64,
) -> Result<DMatrix<Complex64>, LinearError> {
    if !(omega.is_finite() && omega > 0.0) {
        return Err(LinearError::Parameter {
            name: "frequency omega (rad/s)".into(),
            value: omega,
            expected: "a finite number > 0 (w = 0 is excluded: a pole at zero has no finite \
                       static response)",
        });
    }
    let s = 2 * model.n();
    let m = model.m();
    let iw = Complex64::new(0.0, omega);
    let lhs = DMatrix::from_fn(s, s, |i, j| {
        let d = if i == j { iw } else { Complex64::new(0.0, 0.0) };
        d - Complex64::new(model.a[(i, j)], 0.0)
    });
    let rhs = DMatrix::from_fn(s, m, |i, j| {
        Complex64::new(model.e[0][(i, j)] - omega * omega * model.e[2][(i, j)], 0.0)
            + iw * model.e[1][(i, j)]
    });
    let h = lhs.lu().solve(&rhs).ok_or_else(|| {
        LinearError::Model(format!(
            "i w I - A is singular at omega = {omega} rad/s: a pole of A lies on the \
             imaginary axis there"
        ))
    })?;
    if let Some(v) = h.iter().find(|v| !(v.re.is_finite() && v.im.is_finite())) {
        return Err(LinearError::Model(format!(
            "the transfer function at omega = {omega} rad/s is not finite ({v}): i w I - A \
             is numerically singular there"
        )));
    }
    Ok(h)
}

/// H(w) at every frequency of a grid, stored frequency by frequency.
#[derive(Clone, Debug, PartialEq)]
pub struct TransferSet {
    /// The frequencies (rad/s).
    pub omega: Vec<f64>,
    /// Number of states (2n) and of motions (m).
    pub states: usize,
    pub motions: usize,
    /// h[i * states * motions + state * motions + motion].
    h: Vec<Complex64>,
}

impl TransferSet {
    /// H(w) of `model` at each of `omegas`.
    pub fn new(model: &LinearModel, omegas: &[f64]) -> Result<Self, LinearError> {
        model.validate()?;
        let (s, m) = (2 * model.n(), model.m());
        let mut h = Vec::with_capacity(omegas.len() * s * m);
        for &w in omegas {
            let hw = transfer_unchecked(model, w)?;
            for i in 0..s {
                for j in 0..m {
                    h.push(hw[(i, j)]);
                }
            }
        }
        Ok(TransferSet {
            omega: omegas.to_vec(),
            states: s,
            motions: m,
            h,
        })
    }

    /// H_{state, motion} at the i-th frequency.
    pub fn get(&self, i: usize, state: usize, motion: usize) -> Complex64 {
        self.h[(i * self.states + state) * self.motions + motion]
    }

    /// The 2n x m block at the i-th frequency, row-major.
    pub fn block(&self, i: usize) -> &[Complex64] {
        let len = self.states * self.motions;
        &self.h[i * len..(i + 1) * len]
    }
}
