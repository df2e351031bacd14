//! Homogeneous transforms of eqs. (5)-(7), built as products of 4x4 matrices, for the ship in
//! all six of its motions.
//!
//! The paper's eq. (5) is `T_n^s = Trans(z_n, z) Rot(y_n, psi) Rot(x_n, phi)`: heave, pitch and
//! roll. With surge `x_s`, sway `y_s` and yaw `chi` the same product gains a translation in x
//! and y and a rotation about the vertical, in the order of the usual zyx convention
//! (Fossen's `R_b^n = R_z R_y R_x`):
//! `T_n^s = Trans(x_s, y_s, z) Rot(z_n, chi) Rot(y_n, psi) Rot(x_n, phi)`. With
//! `x_s = y_s = chi = 0` the two factors added are identity matrices and the product is eq. (5)
//! to the bit.
//!
//! Velocities come from the product rule on the same products: the derivative of
//! `Rot(a, w)` with respect to `w` is `Rot(a, w) G_a`, with `G_a` the constant generator of the
//! rotation about axis `a`, and the derivative of `Trans(x, y, z)` with respect to one of its
//! offsets is the constant matrix with a single 1 in the translation column. Nothing is
//! expanded by hand.

use nalgebra::{Matrix4, Vector3, Vector4};

/// `Trans(x, y, z)`: translation in the inertial frame.
pub fn trans(x: f64, y: f64, z: f64) -> Matrix4<f64> {
    let mut m = Matrix4::identity();
    m[(0, 3)] = x;
    m[(1, 3)] = y;
    m[(2, 3)] = z;
    m
}

/// `Trans(z_n, z)`: translation by `z` along the inertial z axis.
pub fn trans_z(z: f64) -> Matrix4<f64> {
    trans(0.0, 0.0, z)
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

/// `Rot(z_n, a)`: the rotation about the vertical (yaw), right-handed like the other two.
pub fn rot_z(a: f64) -> Matrix4<f64> {
    let (s, c) = a.sin_cos();
    #[rustfmt::skip]
    let m = Matrix4::new(
        c,   -s,  0.0, 0.0,
        s,   c,   0.0, 0.0,
        0.0, 0.0, 1.0, 0.0,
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

/// `G_z`: `d/da rot_z(a) = rot_z(a) * G_z`.
pub fn gen_z() -> Matrix4<f64> {
    let mut g = Matrix4::zeros();
    g[(0, 1)] = -1.0;
    g[(1, 0)] = 1.0;
    g
}

/// `d/dx trans(x, y, z)` along inertial axis `axis` (0, 1, 2): a 1 in the translation column.
pub fn gen_trans(axis: usize) -> Matrix4<f64> {
    let mut g = Matrix4::zeros();
    g[(axis, 3)] = 1.0;
    g
}

/// `G_z` of the translation: `d/dz trans_z(z)`.
pub fn gen_trans_z() -> Matrix4<f64> {
    gen_trans(2)
}

/// The six motions of the ship with their first two time derivatives (SI, radians), in
/// WAMIT's order: surge `x_s`, sway `y_s`, heave `z`, roll `phi`, pitch `psi`, yaw `chi`.
///
/// The oracle's own type, so that the oracle does not depend on the crate it checks. The
/// paper's ship (eq. 4) is the one with surge, sway and yaw zero.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ShipState {
    pub x_s: f64,
    pub x_s_d: f64,
    pub x_s_dd: f64,
    pub y_s: f64,
    pub y_s_d: f64,
    pub y_s_dd: f64,
    pub z: f64,
    pub z_d: f64,
    pub z_dd: f64,
    pub phi: f64,
    pub phi_d: f64,
    pub phi_dd: f64,
    pub psi: f64,
    pub psi_d: f64,
    pub psi_dd: f64,
    pub chi: f64,
    pub chi_d: f64,
    pub chi_dd: f64,
}

/// One prescribed channel `(value, rate, acceleration)` moved along its quadratic Taylor
/// path by `tau`.
fn walk((x, v, a): (f64, f64, f64), tau: f64) -> (f64, f64, f64) {
    (x + v * tau + 0.5 * a * tau * tau, v + a * tau, a)
}

/// One channel moved at fixed crane state by `eps` of explicit time: the value with the
/// rate, the rate with the acceleration, the acceleration held.
fn shift((x, v, a): (f64, f64, f64), eps: f64) -> (f64, f64, f64) {
    (x + eps * v, v + eps * a, a)
}

impl ShipState {
    /// The paper's ship (eq. 4): heave, roll and pitch only.
    pub fn paper(z: (f64, f64, f64), phi: (f64, f64, f64), psi: (f64, f64, f64)) -> ShipState {
        ShipState::default().with_channels([
            (0.0, 0.0, 0.0),
            (0.0, 0.0, 0.0),
            z,
            phi,
            psi,
            (0.0, 0.0, 0.0),
        ])
    }

    /// The six channels `(value, rate, acceleration)` in WAMIT's order.
    pub fn channels(&self) -> [(f64, f64, f64); 6] {
        [
            (self.x_s, self.x_s_d, self.x_s_dd),
            (self.y_s, self.y_s_d, self.y_s_dd),
            (self.z, self.z_d, self.z_dd),
            (self.phi, self.phi_d, self.phi_dd),
            (self.psi, self.psi_d, self.psi_dd),
            (self.chi, self.chi_d, self.chi_dd),
        ]
    }

    /// The ship with the six channels of [`ShipState::channels`].
    pub fn with_channels(&self, c: [(f64, f64, f64); 6]) -> ShipState {
        let [x, y, z, phi, psi, chi] = c;
        ShipState {
            x_s: x.0,
            x_s_d: x.1,
            x_s_dd: x.2,
            y_s: y.0,
            y_s_d: y.1,
            y_s_dd: y.2,
            z: z.0,
            z_d: z.1,
            z_dd: z.2,
            phi: phi.0,
            phi_d: phi.1,
            phi_dd: phi.2,
            psi: psi.0,
            psi_d: psi.1,
            psi_dd: psi.2,
            chi: chi.0,
            chi_d: chi.1,
            chi_dd: chi.2,
        }
    }

    /// The ship `tau` seconds later along the quadratic Taylor path of its motion (constant
    /// second derivatives): exact first derivative in `tau` at 0, which is all the
    /// Euler-Lagrange residual needs.
    pub fn advanced(&self, tau: f64) -> ShipState {
        self.with_channels(self.channels().map(|c| walk(c, tau)))
    }

    /// Explicit time dependence at fixed crane state: positions move with the ship's rates,
    /// rates with its accelerations (accelerations held fixed).
    pub fn shifted(&self, eps: f64) -> ShipState {
        self.with_channels(self.channels().map(|c| shift(c, eps)))
    }

    /// The same pose with zero rates and accelerations.
    pub fn frozen(&self) -> ShipState {
        self.with_channels(self.channels().map(|(x, _, _)| (x, 0.0, 0.0)))
    }
}

/// The rope length `l(t)` paid out by the hoist, with its rates (m, m/s, m/s^2).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Hoist {
    pub l: f64,
    pub l_d: f64,
    pub l_dd: f64,
}

impl Hoist {
    /// A rope of constant length `l`.
    pub fn fixed(l: f64) -> Hoist {
        Hoist {
            l,
            l_d: 0.0,
            l_dd: 0.0,
        }
    }

    fn with(&self, (l, l_d, l_dd): (f64, f64, f64)) -> Hoist {
        Hoist { l, l_d, l_dd }
    }

    fn channel(&self) -> (f64, f64, f64) {
        (self.l, self.l_d, self.l_dd)
    }
}

/// Everything the crane sees prescribed in time: the ship's six motions and, when the hoist
/// works, the rope length. `hoist: None` keeps the rope lengths of the crane itself (the
/// paper's constant `l`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Prescribed {
    pub ship: ShipState,
    pub hoist: Option<Hoist>,
}

impl From<ShipState> for Prescribed {
    fn from(ship: ShipState) -> Prescribed {
        Prescribed { ship, hoist: None }
    }
}

impl Prescribed {
    /// The ship with the rope hoisted as `hoist`.
    pub fn hoisting(ship: ShipState, hoist: Hoist) -> Prescribed {
        Prescribed {
            ship,
            hoist: Some(hoist),
        }
    }

    /// See [`ShipState::advanced`]; the rope length moves on its own quadratic path.
    pub fn advanced(&self, tau: f64) -> Prescribed {
        Prescribed {
            ship: self.ship.advanced(tau),
            hoist: self.hoist.map(|h| h.with(walk(h.channel(), tau))),
        }
    }

    /// See [`ShipState::shifted`]; the rope length with it.
    pub fn shifted(&self, eps: f64) -> Prescribed {
        Prescribed {
            ship: self.ship.shifted(eps),
            hoist: self.hoist.map(|h| h.with(shift(h.channel(), eps))),
        }
    }

    /// The same pose and rope length, nothing moving.
    pub fn frozen(&self) -> Prescribed {
        Prescribed {
            ship: self.ship.frozen(),
            hoist: self.hoist.map(|h| Hoist::fixed(h.l)),
        }
    }
}

/// `T_n^s = Trans(x_s, y_s, z) Rot(z_n, chi) Rot(y_n, psi) Rot(x_n, phi)`: eq. (5) with surge,
/// sway and yaw.
pub fn ship_transform(s: &ShipState) -> Matrix4<f64> {
    trans(s.x_s, s.y_s, s.z) * rot_z(s.chi) * rot_y(s.psi) * rot_x(s.phi)
}

/// `d/dt T_n^s` by the product rule on the four factors of [`ship_transform`].
pub fn ship_transform_rate(s: &ShipState) -> Matrix4<f64> {
    let (t, rz, ry, rx) = (
        trans(s.x_s, s.y_s, s.z),
        rot_z(s.chi),
        rot_y(s.psi),
        rot_x(s.phi),
    );
    let t_d = gen_trans(0) * s.x_s_d + gen_trans(1) * s.y_s_d + gen_trans(2) * s.z_d;
    t_d * rz * ry * rx
        + t * rz * gen_z() * ry * rx * s.chi_d
        + t * rz * ry * gen_y() * rx * s.psi_d
        + t * rz * ry * rx * gen_x() * s.phi_d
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
        ShipState::paper((z, 0.3, 0.0), (phi, -0.2, 0.0), (psi, 0.15, 0.0))
    }

    fn ship6() -> ShipState {
        ShipState::default().with_channels([
            (1.3, -0.4, 0.2),
            (-2.1, 0.7, -0.3),
            (0.7, 0.3, 0.1),
            (0.3, -0.2, 0.4),
            (-0.4, 0.15, -0.6),
            (2.2, 0.35, 0.25),
        ])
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
        // the two factors that surge, sway and yaw add are identities at zero: the same bits
        let paper = trans_z(s.z) * rot_y(s.psi) * rot_x(s.phi);
        assert_eq!(ship_transform(&s), paper);
    }

    #[test]
    fn six_motion_rotation_is_fossens_zyx() {
        // Fossen (1994), eq. (2.18): R_b^n(phi, theta, psi) for roll phi, pitch theta and yaw
        // psi (here phi, psi and chi), written out entry by entry.
        let s = ship6();
        let (sf, cf) = s.phi.sin_cos();
        let (st, ct) = s.psi.sin_cos();
        let (sy, cy) = s.chi.sin_cos();
        #[rustfmt::skip]
        let fossen = Matrix4::new(
            cy * ct, -sy * cf + cy * st * sf, sy * sf + cy * cf * st, s.x_s,
            sy * ct, cy * cf + sf * st * sy,  -cy * sf + st * sy * cf, s.y_s,
            -st,     ct * sf,                 ct * cf,                 s.z,
            0.0,     0.0,                     0.0,                     1.0,
        );
        assert!((ship_transform(&s) - fossen).norm() < 1e-14);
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
        for s in [ship(0.7, 0.3, -0.4), ship6()] {
            let fd = (ship_transform(&s.shifted(1e-6)) - ship_transform(&s.shifted(-1e-6))) / 2e-6;
            assert!((ship_transform_rate(&s) - fd).norm() < 1e-8);
        }
        let (th, de, thd, ded) = (0.5, -0.7, 0.9, -1.3);
        let e = 1e-6;
        let fd = (rope_direction(th + thd * e, de + ded * e)
            - rope_direction(th - thd * e, de - ded * e))
            / (2.0 * e);
        assert!((rope_direction_rate(th, de, thd, ded) - fd).norm() < 1e-8);
    }

    #[test]
    fn generators_are_the_derivatives_of_the_factors() {
        let a = 0.83;
        let e = 1e-6;
        for (rot, g) in [
            (rot_x as fn(f64) -> Matrix4<f64>, gen_x()),
            (rot_y, gen_y()),
            (rot_z, gen_z()),
        ] {
            let fd = (rot(a + e) - rot(a - e)) / (2.0 * e);
            assert!((rot(a) * g - fd).norm() < 1e-9);
        }
        for axis in 0..3 {
            let mut v = [0.5, -1.25, 2.5];
            let t0 = trans(v[0], v[1], v[2]);
            v[axis] += 1.0;
            assert_eq!(trans(v[0], v[1], v[2]) - t0, gen_trans(axis));
        }
    }

    #[test]
    fn advanced_and_shifted_move_every_channel() {
        let s = ship6();
        let tau = 0.3;
        let a = s.advanced(tau);
        let e = s.shifted(tau);
        for ((c, ca), ce) in s.channels().iter().zip(a.channels()).zip(e.channels()) {
            assert_eq!(ca.0, c.0 + c.1 * tau + 0.5 * c.2 * tau * tau);
            assert_eq!(ca.1, c.1 + c.2 * tau);
            assert_eq!(ce.0, c.0 + tau * c.1);
            assert_eq!(ce.1, c.1 + tau * c.2);
            assert_eq!((ca.2, ce.2), (c.2, c.2));
        }
        assert!(
            s.frozen()
                .channels()
                .iter()
                .all(|c| c.1 == 0.0 && c.2 == 0.0)
        );
    }
}
