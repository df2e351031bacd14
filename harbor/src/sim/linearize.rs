//! From a generated model to the frequency domain: the emitted linearization (derived
//! symbolically, `harbor_eom::Model::linearization`) about the still-ship equilibrium, as the
//! [`LinearModel`] of [`crate::linear`], its prescribed motions matched with the ship's six
//! motions by name.

use super::plant::{ROPE_LENGTH, SHIP_MOTIONS};
use crate::linear::{Channel, LinearModel};
use harbor_eom::{Linearization, Model};
use nalgebra::DMatrix;

/// The prescribed motions (s, s', s'' of each) of the ship still and level with the rope at
/// length `rope`.
pub fn still_prescribed(model: &dyn Model, rope: f64) -> Vec<f64> {
    let mut s = vec![0.0; 3 * model.prescribed().len()];
    for (k, q) in model.prescribed().iter().enumerate() {
        if q.name == ROPE_LENGTH {
            s[3 * k] = rope;
        }
    }
    s
}

/// The linearization of `model` at rest at positions `q0`: q' = 0, the ship still and level,
/// the rope at length `rope`, the inputs zero, the coordinates marked in `held` kept still.
/// Errors say why (the state is not an equilibrium, the mass matrix is singular).
pub fn rest_linearization(
    model: &dyn Model,
    q0: &[f64],
    held: &[bool],
    rope: f64,
) -> Result<Linearization, String> {
    let n = model.coordinates().len();
    let s = still_prescribed(model, rope);
    let u = vec![0.0; model.inputs().len()];
    let lin = model
        .linearization(q0, &vec![0.0; n], &s, &u, held)
        .map_err(|e| e.to_string())?;
    let scale = lin.a.amax().max(1.0);
    if lin.q_dd.amax() > 1e-9 * scale {
        return Err(format!(
            "model `{}` is not at rest at q = {q0:?} with the ship still: q'' = {:?}",
            model.name(),
            lin.q_dd.as_slice()
        ));
    }
    Ok(lin)
}

/// The linearization of `model` about the still equilibrium q = 0 ([`rest_linearization`]).
pub fn still_linearization(
    model: &dyn Model,
    held: &[bool],
    rope: f64,
) -> Result<Linearization, String> {
    rest_linearization(model, &vec![0.0; model.coordinates().len()], held, rope)
}

/// The [`LinearModel`] of [`still_linearization`]: the moving coordinates, driven by the
/// ship's six motions (surge, sway, heave, roll, pitch, yaw; a motion the model does not
/// prescribe has zero columns). The hoisting is held at `rope`: the linear analysis is about a
/// rope of constant length.
pub fn still_linear_model(
    model: &dyn Model,
    held: &[bool],
    rope: f64,
) -> Result<LinearModel, String> {
    let lin = still_linearization(model, held, rope)?;
    let coords: Vec<Channel> = lin
        .coordinates
        .iter()
        .map(|&i| {
            let q = &model.coordinates()[i];
            Channel::new(q.name, q.unit, q.doc)
        })
        .collect();
    let rows = lin.a.nrows();
    let mut e = [
        DMatrix::zeros(rows, 6),
        DMatrix::zeros(rows, 6),
        DMatrix::zeros(rows, 6),
    ];
    for (k, q) in model.prescribed().iter().enumerate() {
        let Some(mode) = SHIP_MOTIONS.iter().position(|&n| n == q.name) else {
            continue;
        };
        for (order, e) in e.iter_mut().enumerate() {
            e.column_mut(mode).copy_from(&lin.e[order].column(k));
        }
    }
    LinearModel::new(coords, Channel::ship_motions(), lin.a, e).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_held_pendulum_has_omega_squared_g_over_l() {
        let m = harbor_eom::model("crane_held").unwrap();
        let lm = still_linear_model(&*m, &[false, false], 8.0).unwrap();
        // theta'' = -(g / l) theta, delta'' = -(g / l) delta.
        assert!((lm.a[(2, 0)] + 9.81 / 8.0).abs() < 1e-12, "{}", lm.a);
        assert!((lm.a[(3, 1)] + 9.81 / 8.0).abs() < 1e-12, "{}", lm.a);
        // Heave does not move the load at rest; pitch acceleration swings delta.
        assert_eq!(lm.e[2][(2, 2)], 0.0);
        assert!(lm.e[2][(3, 4)] != 0.0);
    }

    #[test]
    fn crane6_with_damping_has_damped_sway_and_all_six_motions() {
        let mut m = harbor_eom::model("crane6").unwrap();
        let zeta = 0.02;
        m.set_parameter(
            "b",
            super::super::scenario::sway_damping(zeta, 20000.0, 8.0, 9.81),
        )
        .unwrap();
        let lm = still_linear_model(&*m, &[true, false, false], 8.0).unwrap();
        let w = (9.81f64 / 8.0).sqrt();
        assert!((lm.a[(2, 2)] + 2.0 * zeta * w).abs() < 1e-12, "{}", lm.a);
        // Surge acceleration swings delta (the load lags behind the ship), sway swings theta.
        assert!(lm.e[2][(3, 0)] != 0.0 && lm.e[2][(2, 1)] != 0.0);
        let poles = lm.poles().unwrap();
        assert!(poles.iter().all(|p| p.re < 0.0));
    }
}
