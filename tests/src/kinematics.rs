//! Homogeneous transforms of eqs. (5)-(7), built as products of 4x4 matrices.
//!
//! Velocities come from the product rule on the same products: the derivative of
//! `Rot(a, w)` with respect to `w` is `Rot(a, w) G_a`, with `G_a` the constant generator of the
//! rotation about axis `a`, and the derivative of `Trans(z_n, z)` with respect to `z` is the
//! constant matrix `G_z` with a single 1 in the translation column. Nothing is expanded by
//! hand.

use nalgebra::{Matrix4, Vector3, Vector4};

/// `Trans(z_n, z)`: translation by `z` along the inertial z axis.
pub fn trans_z(z: f64) -> Matrix4<f64> {
    let mut m = Matrix4::identity();
    m[(2, 3)] = z;
    m
}

/// `Rot(x_n, a)`, as printed under eq. (5).
pub fn rot_x(a: f64) -> Matrix4<f64> {
    let (s, c) = a.sin_cos();
    #[rustfmt::skip]
    let m = Matrix4::new(
        1.0, 0.0, 0.0, 0.0,
        0.0, c,   -s,  0.0,
        0.0, s,   c,   0.0,
        0.0, 0.0, 0.0, 1.0,
    );
    m
}

/// `Rot(y_n, a)`, as printed under eq. (5).
pub fn rot_y(a: f64) -> Matrix4<f64> {
    let (s, c) = a.sin_cos();
    #[rustfmt::skip]
    let m = Matrix4::new(
        c,   0.0, s,   0.0,
        0.0, 1.0, 0.0, 0.0,
        -s,  0.0, c,   0.0,
        0.0, 0.0, 0.0, 1.0,
    );
    m
}

/// `G_x`: `d/da rot_x(a) = rot_x(a) * G_x`.
pub fn gen_x() -> Matrix4<f64> {
    let mut g = Matrix4::zeros();
    g[(1, 2)] = -1.0;
    g[(2, 1)] = 1.0;
    g
}

/// `G_y`: `d/da rot_y(a) = rot_y(a) * G_y`.
pub fn gen_y() -> Matrix4<f64> {
    let mut g = Matrix4::zeros();
    g[(0, 2)] = 1.0;
    g[(2, 0)] = -1.0;
    g
}

/// `G_z`: `d/dz trans_z(z) = G_z`.
pub fn gen_trans_z() -> Matrix4<f64> {
    let mut g = Matrix4::zeros();
    g[(2, 3)] = 1.0;
    g
}

/// Heave, roll and pitch of the ship with their first two time derivatives (SI, radians).
///
/// The oracle's own type, so that the oracle does not depend on the crate it checks.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ShipState {
    pub z: f64,
    pub z_d: f64,
    pub z_dd: f64,
    pub phi: f64,
    pub phi_d: f64,
    pub phi_dd: f64,
    pub psi: f64,
    pub psi_d: f64,
    pub psi_dd: f64,
}

impl ShipState {
    /// The ship `tau` seconds later along the quadratic Taylor path of its motion (constant
    /// second derivatives): exact first derivative in `tau` at 0, which is all the
    /// Euler-Lagrange residual needs.
    pub fn advanced(&self, tau: f64) -> ShipState {
        let walk = |x: f64, v: f64, a: f64| (x + v * tau + 0.5 * a * tau * tau, v + a * tau, a);
        let (z, z_d, z_dd) = walk(self.z, self.z_d, self.z_dd);
        let (phi, phi_d, phi_dd) = walk(self.phi, self.phi_d, self.phi_dd);
        let (psi, psi_d, psi_dd) = walk(self.psi, self.psi_d, self.psi_dd);
        ShipState {
            z,
            z_d,
            z_dd,
            phi,
            phi_d,
            phi_dd,
            psi,
            psi_d,
            psi_dd,
        }
    }

    /// Explicit time dependence at fixed crane state: positions move with the ship's rates,
    /// rates with its accelerations (accelerations held fixed).
    pub fn shifted(&self, eps: f64) -> ShipState {
        ShipState {
            z: self.z + eps * self.z_d,
            z_d: self.z_d + eps * self.z_dd,
            phi: self.phi + eps * self.phi_d,
            phi_d: self.phi_d + eps * self.phi_dd,
            psi: self.psi + eps * self.psi_d,
            psi_d: self.psi_d + eps * self.psi_dd,
            ..*self
        }
    }

    /// The same pose with zero rates and accelerations.
    pub fn frozen(&self) -> ShipState {
        ShipState {
            z: self.z,
            phi: self.phi,
            psi: self.psi,
            ..ShipState::default()
        }
    }
}

/// `T_n^s = Trans(z_n, z) Rot(y_n, psi) Rot(x_n, phi)`, eq. (5).
pub fn ship_transform(s: &ShipState) -> Matrix4<f64> {
    trans_z(s.z) * rot_y(s.psi) * rot_x(s.phi)
}

/// `d/dt T_n^s` by the product rule on eq. (5).
pub fn ship_transform_rate(s: &ShipState) -> Matrix4<f64> {
    let (t, ry, rx) = (trans_z(s.z), rot_y(s.psi), rot_x(s.phi));
    gen_trans_z() * ry * rx * s.z_d
        + t * ry * gen_y() * rx * s.psi_d
        + t * ry * rx * gen_x() * s.phi_d
}

/// The rope direction of eq. (7), `(-cos th sin de, sin th, -cos th cos de, 0)`, written as
/// printed (with the print error in the last component corrected: a direction, not a point).
pub fn rope_direction(theta: f64, delta: f64) -> Vector4<f64> {
    Vector4::new(
        -theta.cos() * delta.sin(),
        theta.sin(),
        -theta.cos() * delta.cos(),
        0.0,
    )
}

/// `d/dt` of [`rope_direction`], from its rotation form `Rot(y, de) Rot(x, th) (0, 0, -1, 0)`
/// (a test checks that form against eq. (7)) by the product rule.
pub fn rope_direction_rate(theta: f64, delta: f64, theta_d: f64, delta_d: f64) -> Vector4<f64> {
    let down = Vector4::new(0.0, 0.0, -1.0, 0.0);
    let (ry, rx) = (rot_y(delta), rot_x(theta));
    (ry * gen_y() * rx * delta_d + ry * rx * gen_x() * theta_d) * down
}

/// The 3-vector part of a homogeneous vector.
pub fn xyz(v: &Vector4<f64>) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ship(z: f64, phi: f64, psi: f64) -> ShipState {
        ShipState {
            z,
            phi,
            psi,
            z_d: 0.3,
            phi_d: -0.2,
            psi_d: 0.15,
            ..ShipState::default()
        }
    }

    #[test]
    fn product_matches_printed_eq5() {
        let s = ship(0.7, 0.3, -0.4);
        let (sf, cf) = s.phi.sin_cos();
        let (sp, cp) = s.psi.sin_cos();
        #[rustfmt::skip]
        let printed = Matrix4::new(
            cp,  sp * sf, sp * cf, 0.0,
            0.0, cf,      -sf,     0.0,
            -sp, cp * sf, cp * cf, s.z,
            0.0, 0.0,     0.0,     1.0,
        );
        assert!((ship_transform(&s) - printed).norm() < 1e-15);
    }

    #[test]
    fn rope_rotation_form_matches_eq7() {
        for &(th, de) in &[(0.3, -1.1), (-1.2, 0.4), (1.39, 1.39)] {
            let rotated = rot_y(de) * rot_x(th) * Vector4::new(0.0, 0.0, -1.0, 0.0);
            assert!((rotated - rope_direction(th, de)).norm() < 1e-15);
        }
    }

    #[test]
    fn rates_match_finite_differences() {
        let s = ship(0.7, 0.3, -0.4);
        let fd = (ship_transform(&s.shifted(1e-6)) - ship_transform(&s.shifted(-1e-6))) / 2e-6;
        assert!((ship_transform_rate(&s) - fd).norm() < 1e-8);
        let (th, de, thd, ded) = (0.5, -0.7, 0.9, -1.3);
        let e = 1e-6;
        let fd = (rope_direction(th + thd * e, de + ded * e)
            - rope_direction(th - thd * e, de - ded * e))
            / (2.0 * e);
        assert!((rope_direction_rate(th, de, thd, ded) - fd).norm() < 1e-8);
    }
}
