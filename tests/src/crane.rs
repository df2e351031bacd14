//! The crane's Lagrangian, eqs. (6)-(11), its dissipation and applied force, and its
//! Euler-Lagrange residual by finite differences.
//!
//! The paper's crane is a trolley at `(x, y, h)` in the ship frame carrying one point load on
//! a rope of length `l` whose direction is given by `(theta, delta)` in the inertial frame. The
//! oracle generalizes the rope to a chain of `K` massive links (link `k` hangs from the end of
//! link `k - 1` with its own inertial angles `(theta_k, delta_k)`), with `K = 1` the paper's
//! model. Coordinates are `q = (y, theta_1, delta_1, ..., theta_K, delta_K)` for the free
//! trolley and `q = (theta_1, delta_1, ...)` for the held one (`y` a parameter). With the
//! gantry driven ([`Crane::with_gantry`]) its position `x` along the ship's x axis comes
//! first, `q = (x, y, theta_1, ...)`, and its moving mass `m_g` is one more point, at
//! `(x, 0, h)` in the ship frame.
//!
//! The ship moves in six degrees of freedom ([`ShipState`]); the rope length may be prescribed
//! in time ([`Hoist`], with `l'` and `l''`): the links then keep their proportions, link `k`
//! having the length `l(t) length_k / sum(length)`. The sway may be damped by Rayleigh's
//! `D = b/2 sum_k (theta_k'^2 + delta_k'^2)` ([`Crane::damping`]), and the force `f_y` pushes
//! the trolley along the boom.
//!
//! # How the residual is formed
//!
//! `L(q, q', s, s') = T - U` with `T` from eq. (10) (velocities by the product rule on the
//! transforms, see [`crate::kinematics`], and `l' dir + l dir'` for a hoisted rope) and `U`
//! from eq. (11). Row `i` of the residual is `d/dt (dL/dq_i') - dL/dq_i - Q_i`:
//!
//! * `dL/dq_i' = dT/dq_i'` (`U` takes no velocities). `T` is a quadratic form in the
//!   velocities `(q', s')` (every position depends on `(q, s)` only, the rope length being
//!   one of the `s`), so a single central difference with a step of one velocity unit
//!   ([`VELOCITY_STEP`]) is exact up to round-off (`~ eps |T|`).
//! * `d/dt` is the derivative in `tau` of those momenta along the path
//!   `q + q' tau + q'' tau^2 / 2`, `q' + q'' tau`, with the ship and the rope length on their
//!   own quadratic paths ([`Prescribed::advanced`]): Richardson-extrapolated with
//!   [`TIME_STEP`], shrunk for large accelerations ([`time_step`]).
//! * `dL/dq_i`: Richardson-extrapolated with [`COORDINATE_STEP`].
//! * `Q_i`, the generalized force ([`Crane::generalized_forces_xy`]): the virtual work of the
//!   trolley force, `f_y e_boom . dp_T/dq_i` (a central difference of the trolley position,
//!   exact: it is linear in `y` and does not depend on the sway angles), and
//!   `-dD/dq_i'` (a central difference of the quadratic `D`, exact up to round-off); the
//!   gantry's force `f_x` likewise, `f_x e_x . dp_G/dq_i` at the gantry's point `p_G`.
//!
//! See [`crate::fd`] for the error model and [`Crane::residual_tolerance`] for the tolerance
//! derived from it.

use crate::fd;
use crate::kinematics::{
    Prescribed, rope_direction, rope_direction_rate, ship_transform, ship_transform_rate, xyz,
};
use nalgebra::{DMatrix, DVector, Vector3, Vector4};

#[cfg(doc)]
use crate::kinematics::{Hoist, ShipState};

/// Step in the velocities (m/s or rad/s) for `dT/dq'` and `dD/dq'`; exact for quadratic forms.
pub const VELOCITY_STEP: f64 = 1.0;
/// Step in time (s) for `d/dt` of the momenta, Richardson over `h, h/2, h/4`, for
/// accelerations up to [`VALIDATED_ACCELERATION`]; see [`time_step`] beyond.
pub const TIME_STEP: f64 = 0.007;
/// The largest coordinate or ship-angle acceleration (rad/s^2, or m/s^2 for `y`) at which
/// [`TIME_STEP`] was validated against closed forms.
pub const VALIDATED_ACCELERATION: f64 = 5.0;

/// The time step for the momenta along the path `q + q' t + q'' t^2 / 2` with the ship's
/// angles on theirs: [`TIME_STEP`] while every acceleration `a` is within
/// [`VALIDATED_ACCELERATION`], else shrunk by `sqrt(VALIDATED_ACCELERATION / a)`. The path's
/// angles change by `a t^2 / 2`, so its high derivatives grow like `sqrt(a)` per unit of
/// time, and the shrunk step keeps `sqrt(a) h`, hence the relative truncation error of the
/// validated range (a test checks closed forms at accelerations to 2000 rad/s^2). The
/// round-off grows by the same factor, relative to momenta whose rates grow as `a`.
pub fn time_step(q_dd: &DVector<f64>, s: &Prescribed) -> f64 {
    let ship = &s.ship;
    let a = [ship.phi_dd, ship.psi_dd, ship.chi_dd]
        .iter()
        .chain(q_dd.iter())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    if a > VALIDATED_ACCELERATION {
        TIME_STEP * (VALIDATED_ACCELERATION / a).sqrt()
    } else {
        TIME_STEP
    }
}
/// Step in the coordinates (rad, or m for `y`) for `dL/dq`, Richardson over `h, h/2, h/4`.
pub const COORDINATE_STEP: f64 = 0.05;

/// Relative part of the tolerance: a term of the equations larger than this fraction of the
/// row's terms is detected. The oracle's own error, measured against closed forms, stays
/// below 1/60 of the whole tolerance (see [`crate::fd`]).
pub const RELATIVE_TOLERANCE: f64 = 1e-9;
/// Round-off part of the tolerance, per unit of `|T| + |U|` (per rad or m): the model gives
/// `8 eps / h_min ~ 1.4e-13` (`h_min = 0.0125`); this is that times 70.
pub const ROUNDOFF_TOLERANCE: f64 = 1e-11;

/// Whether the trolley moves along the boom (a coordinate) or is held at `y` (a parameter).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Trolley {
    Free,
    Held { y: f64 },
}

/// A link of the hanging chain: a point mass at the end of a massless rod.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Link {
    pub mass: f64,
    pub length: f64,
}

/// Parameters of the crane (SI units).
#[derive(Clone, Debug, PartialEq)]
pub struct Crane {
    /// Trolley mass `m_t`.
    pub m_t: f64,
    /// Crane height `h` (trolley's z in the ship frame).
    pub h: f64,
    /// Gantry position `x` (trolley's x in the ship frame), unless the gantry moves.
    pub x: f64,
    /// `Some(m_g)`: the gantry runs along the ship's x axis as the first coordinate, its
    /// moving mass `m_g` a point at `(x, 0, h)` in the ship frame, the trolley at `(x, y, h)`,
    /// driven by `f_x` along the ship's x axis. `None`: the gantry stands at the parameter `x`.
    pub gantry: Option<f64>,
    /// Gravity `g`.
    pub g: f64,
    pub trolley: Trolley,
    /// The chain, trolley side first; one link of mass `m_p` and length `l` in the paper.
    /// With a [`Hoist`] the lengths are proportions of the hoisted rope length.
    pub links: Vec<Link>,
    /// `b` of Rayleigh's dissipation `D = b/2 sum (theta_k'^2 + delta_k'^2)`; 0 in the paper.
    pub damping: f64,
}

impl Crane {
    /// The paper's model with the trolley free: `q = (y, theta, delta)`.
    pub fn free(m_t: f64, m_p: f64, h: f64, l: f64, x: f64, g: f64) -> Crane {
        Crane {
            m_t,
            h,
            x,
            g,
            gantry: None,
            trolley: Trolley::Free,
            links: vec![Link {
                mass: m_p,
                length: l,
            }],
            damping: 0.0,
        }
    }

    /// The paper's model with the trolley held at `y`: `q = (theta, delta)`.
    pub fn held(m_t: f64, m_p: f64, h: f64, l: f64, x: f64, g: f64, y: f64) -> Crane {
        Crane {
            trolley: Trolley::Held { y },
            ..Crane::free(m_t, m_p, h, l, x, g)
        }
    }

    /// The same crane with the sway damped by `D = b/2 sum (theta_k'^2 + delta_k'^2)`.
    pub fn with_damping(self, b: f64) -> Crane {
        Crane { damping: b, ..self }
    }

    /// The same crane with the gantry driven along the ship's x axis, its moving mass `m_g`:
    /// `q = (x, y, theta, delta)` for the free trolley.
    pub fn with_gantry(self, m_g: f64) -> Crane {
        Crane {
            gantry: Some(m_g),
            ..self
        }
    }

    /// Number of generalized coordinates.
    pub fn dof(&self) -> usize {
        self.offset() + 2 * self.links.len()
    }

    /// The number of coordinates before the sway angles: the gantry's and the trolley's.
    fn offset(&self) -> usize {
        self.gantry_offset() + usize::from(self.trolley == Trolley::Free)
    }

    fn gantry_offset(&self) -> usize {
        usize::from(self.gantry.is_some())
    }

    /// Gantry position `x` and rate `x'` in the ship frame.
    fn gantry_coordinate(&self, q: &DVector<f64>, q_d: &DVector<f64>) -> (f64, f64) {
        match self.gantry {
            Some(_) => (q[0], q_d[0]),
            None => (self.x, 0.0),
        }
    }

    /// Trolley position `y` and rate `y'` in the ship frame.
    fn trolley_coordinate(&self, q: &DVector<f64>, q_d: &DVector<f64>) -> (f64, f64) {
        let i = self.gantry_offset();
        match self.trolley {
            Trolley::Free => (q[i], q_d[i]),
            Trolley::Held { y } => (y, 0.0),
        }
    }

    /// Length and rate of length of each link: the crane's own (constant), or the hoisted
    /// rope's in the links' proportions.
    fn link_lengths(&self, s: &Prescribed) -> Vec<(f64, f64)> {
        match s.hoist {
            None => self.links.iter().map(|l| (l.length, 0.0)).collect(),
            Some(hoist) => {
                let total: f64 = self.links.iter().map(|l| l.length).sum();
                self.links
                    .iter()
                    .map(|l| {
                        let share = l.length / total;
                        (hoist.l * share, hoist.l_d * share)
                    })
                    .collect()
            }
        }
    }

    /// Inertial positions: the trolley (eq. 6), then the end of each link (eq. 7 for `K = 1`),
    /// then the gantry's moving mass if it moves.
    pub fn positions(&self, q: &DVector<f64>, s: &Prescribed) -> Vec<Vector3<f64>> {
        assert_eq!(q.len(), self.dof(), "wrong number of coordinates");
        let (x, _) = self.gantry_coordinate(q, q);
        let (y, _) = self.trolley_coordinate(q, q);
        let t = ship_transform(&s.ship);
        let mut p = t * Vector4::new(x, y, self.h, 1.0);
        let mut out = vec![xyz(&p)];
        for (k, (length, _)) in self.link_lengths(s).into_iter().enumerate() {
            let j = self.offset() + 2 * k;
            p += rope_direction(q[j], q[j + 1]) * length;
            out.push(xyz(&p));
        }
        if self.gantry.is_some() {
            out.push(xyz(&(t * Vector4::new(x, 0.0, self.h, 1.0))));
        }
        out
    }

    /// Inertial velocities of the points of [`Crane::positions`] (eqs. 8-9 for `K = 1`).
    pub fn velocities(
        &self,
        q: &DVector<f64>,
        q_d: &DVector<f64>,
        s: &Prescribed,
    ) -> Vec<Vector3<f64>> {
        assert_eq!(q.len(), self.dof(), "wrong number of coordinates");
        assert_eq!(q_d.len(), self.dof(), "wrong number of velocities");
        let (x, x_d) = self.gantry_coordinate(q, q_d);
        let (y, y_d) = self.trolley_coordinate(q, q_d);
        let (t, t_d) = (ship_transform(&s.ship), ship_transform_rate(&s.ship));
        let mut v = t_d * Vector4::new(x, y, self.h, 1.0) + t * Vector4::new(x_d, y_d, 0.0, 0.0);
        let mut out = vec![xyz(&v)];
        for (k, (length, length_d)) in self.link_lengths(s).into_iter().enumerate() {
            let j = self.offset() + 2 * k;
            v += rope_direction_rate(q[j], q[j + 1], q_d[j], q_d[j + 1]) * length
                + rope_direction(q[j], q[j + 1]) * length_d;
            out.push(xyz(&v));
        }
        if self.gantry.is_some() {
            out.push(xyz(
                &(t_d * Vector4::new(x, 0.0, self.h, 1.0) + t * Vector4::new(x_d, 0.0, 0.0, 0.0))
            ));
        }
        out
    }

    fn masses(&self) -> impl Iterator<Item = f64> + '_ {
        std::iter::once(self.m_t)
            .chain(self.links.iter().map(|l| l.mass))
            .chain(self.gantry)
    }

    /// Kinetic energy, eq. (10).
    pub fn kinetic_energy(&self, q: &DVector<f64>, q_d: &DVector<f64>, s: &Prescribed) -> f64 {
        self.masses()
            .zip(self.velocities(q, q_d, s))
            .map(|(m, v)| 0.5 * m * v.norm_squared())
            .sum()
    }

    /// Potential energy, eq. (11).
    pub fn potential_energy(&self, q: &DVector<f64>, s: &Prescribed) -> f64 {
        self.masses()
            .zip(self.positions(q, s))
            .map(|(m, p)| self.g * m * p.z)
            .sum()
    }

    /// `L = T - U`.
    pub fn lagrangian(&self, q: &DVector<f64>, q_d: &DVector<f64>, s: &Prescribed) -> f64 {
        self.kinetic_energy(q, q_d, s) - self.potential_energy(q, s)
    }

    /// Rayleigh's dissipation function `D = b/2 sum_k (theta_k'^2 + delta_k'^2)`: the sway
    /// rates of every link, not the trolley's.
    pub fn dissipation(&self, q_d: &DVector<f64>) -> f64 {
        assert_eq!(q_d.len(), self.dof(), "wrong number of velocities");
        let sway = q_d.rows(self.offset(), 2 * self.links.len());
        0.5 * self.damping * sway.norm_squared()
    }

    /// The generalized forces `Q` with the trolley driven by `f_y` alone
    /// ([`Crane::generalized_forces_xy`] with `f_x = 0`).
    pub fn generalized_forces(
        &self,
        q: &DVector<f64>,
        q_d: &DVector<f64>,
        s: &Prescribed,
        f_y: f64,
    ) -> DVector<f64> {
        self.generalized_forces_xy(q, q_d, s, 0.0, f_y)
    }

    /// The generalized forces `Q`: the virtual work of the force `f_y` pushing the trolley
    /// along the boom (the ship's y axis, `T_n^s (0, 1, 0, 0)` in the inertial frame) and of
    /// `f_x` pushing the gantry along the ship's x axis, `Q_i = f_y e_y . dp_T/dq_i +
    /// f_x e_x . dp_G/dq_i` (`p_G` the gantry's point; the drives' reactions act on the
    /// gantry across the boom and on the ship, and do no virtual work), and the dissipation's
    /// `-dD/dq_i'`. By central differences: the positions are linear in the coordinates they
    /// depend on and `D` is quadratic in the rates, so the differences are exact up to
    /// round-off. A held trolley takes no work from `f_y` (its brake does), a standing
    /// gantry none from `f_x`.
    pub fn generalized_forces_xy(
        &self,
        q: &DVector<f64>,
        q_d: &DVector<f64>,
        s: &Prescribed,
        f_x: f64,
        f_y: f64,
    ) -> DVector<f64> {
        let t = ship_transform(&s.ship);
        let e_x = xyz(&(t * Vector4::new(1.0, 0.0, 0.0, 0.0)));
        let e_y = xyz(&(t * Vector4::new(0.0, 1.0, 0.0, 0.0)));
        let h = self.h;
        let points = |q: &DVector<f64>| {
            let (x, _) = self.gantry_coordinate(q, q);
            let (y, _) = self.trolley_coordinate(q, q);
            (
                xyz(&(t * Vector4::new(x, y, h, 1.0))),
                xyz(&(t * Vector4::new(x, 0.0, h, 1.0))),
            )
        };
        DVector::from_fn(self.dof(), |i, _| {
            let at = |e: f64| {
                let mut qe = q.clone();
                qe[i] += e;
                points(&qe)
            };
            // a unit step: exact for the linear dependence, least round-off
            let ((t_plus, g_plus), (t_minus, g_minus)) = (at(1.0), at(-1.0));
            let work = f_y * e_y.dot(&((t_plus - t_minus) / 2.0))
                + f_x * e_x.dot(&((g_plus - g_minus) / 2.0));
            let dissipative = fd::central(
                |e| {
                    let mut v = q_d.clone();
                    v[i] += e;
                    self.dissipation(&v)
                },
                VELOCITY_STEP,
            );
            work - dissipative
        })
    }

    /// Generalized momenta `dL/dq'` (exact central differences of the quadratic `T`).
    pub fn momenta(&self, q: &DVector<f64>, q_d: &DVector<f64>, s: &Prescribed) -> DVector<f64> {
        DVector::from_fn(self.dof(), |i, _| {
            fd::central(
                |e| {
                    let mut v = q_d.clone();
                    v[i] += e;
                    self.kinetic_energy(q, &v, s)
                },
                VELOCITY_STEP,
            )
        })
    }

    /// `d/dt (dL/dq')` at `(q, q', q'')` with the ship and the rope moving as `s`.
    pub fn momenta_rate(
        &self,
        q: &DVector<f64>,
        q_d: &DVector<f64>,
        q_dd: &DVector<f64>,
        s: &Prescribed,
    ) -> DVector<f64> {
        fd::derivative_vec(
            |tau| {
                let qt = q + q_d * tau + q_dd * (0.5 * tau * tau);
                let qt_d = q_d + q_dd * tau;
                self.momenta(&qt, &qt_d, &s.advanced(tau))
            },
            time_step(q_dd, s),
        )
    }

    /// `dL/dq` at fixed velocities and prescribed motion.
    pub fn lagrangian_gradient(
        &self,
        q: &DVector<f64>,
        q_d: &DVector<f64>,
        s: &Prescribed,
    ) -> DVector<f64> {
        DVector::from_fn(self.dof(), |i, _| {
            fd::derivative(
                |e| {
                    let mut qe = q.clone();
                    qe[i] += e;
                    self.lagrangian(&qe, q_d, s)
                },
                COORDINATE_STEP,
            )
        })
    }

    /// The Euler-Lagrange expression `d/dt (dL/dq') - dL/dq`, which equals `M q'' + c`; the
    /// equations of motion set it equal to the generalized forces `f`.
    pub fn euler_lagrange(
        &self,
        q: &DVector<f64>,
        q_d: &DVector<f64>,
        q_dd: &DVector<f64>,
        s: &Prescribed,
    ) -> DVector<f64> {
        self.momenta_rate(q, q_d, q_dd, s) - self.lagrangian_gradient(q, q_d, s)
    }

    /// `d/dt (dL/dq') - dL/dq - Q`: zero on the motions of the crane, `M q'' + c - f` of the
    /// equations of motion.
    pub fn residual(
        &self,
        q: &DVector<f64>,
        q_d: &DVector<f64>,
        q_dd: &DVector<f64>,
        s: &Prescribed,
        f_y: f64,
    ) -> DVector<f64> {
        self.euler_lagrange(q, q_d, q_dd, s) - self.generalized_forces(q, q_d, s, f_y)
    }

    /// Mass matrix `M = d^2 T / dq' dq'` by second central differences of `T` at `q' = 0`,
    /// nothing prescribed moving (exact for the quadratic `T`; `M` depends on `q`, the ship's
    /// pose and the rope length only).
    pub fn mass_matrix(&self, q: &DVector<f64>, s: &Prescribed) -> DMatrix<f64> {
        let n = self.dof();
        let still = s.frozen();
        let t = |i: usize, a: f64, j: usize, b: f64| {
            let mut v = DVector::zeros(n);
            v[i] += a;
            v[j] += b;
            self.kinetic_energy(q, &v, &still)
        };
        let e = VELOCITY_STEP;
        DMatrix::from_fn(n, n, |i, j| {
            (t(i, e, j, e) - t(i, e, j, -e) - t(i, -e, j, e) + t(i, -e, j, -e)) / (4.0 * e * e)
        })
    }

    /// `c = M q'' + c` at `q'' = 0`.
    pub fn bias(&self, q: &DVector<f64>, q_d: &DVector<f64>, s: &Prescribed) -> DVector<f64> {
        self.euler_lagrange(q, q_d, &DVector::zeros(self.dof()), s)
    }

    /// The energy function (Jacobi integral) `h = q' . dL/dq' - L`.
    pub fn energy_function(&self, q: &DVector<f64>, q_d: &DVector<f64>, s: &Prescribed) -> f64 {
        q_d.dot(&self.momenta(q, q_d, s)) - self.lagrangian(q, q_d, s)
    }

    /// The explicit time derivative of `L` at fixed `(q, q')`: through the ship's pose and
    /// rates and the rope length and its rate, `dL/ds . s' + dL/ds' . s''`.
    pub fn lagrangian_explicit_rate(
        &self,
        q: &DVector<f64>,
        q_d: &DVector<f64>,
        s: &Prescribed,
    ) -> f64 {
        fd::derivative(|e| self.lagrangian(q, q_d, &s.shifted(e)), TIME_STEP)
    }

    /// Per-row tolerance for comparing `euler_lagrange(q, q', q'') - f` with another
    /// evaluation of the same equations:
    /// `RELATIVE_TOLERANCE (|d/dt dL/dq_i'| + |dL/dq_i| + |f_i|) + ROUNDOFF_TOLERANCE (|T| + |U|)`.
    ///
    /// The first part scales with the terms that make up the row, so a term dropped from or
    /// wrongly signed in the row is detected as soon as it exceeds `1e-9` of them; the second
    /// is the floor set by round-off of the differenced energies.
    pub fn residual_tolerance(
        &self,
        q: &DVector<f64>,
        q_d: &DVector<f64>,
        q_dd: &DVector<f64>,
        s: &Prescribed,
        f: &DVector<f64>,
    ) -> DVector<f64> {
        let dp = self.momenta_rate(q, q_d, q_dd, s);
        let dl = self.lagrangian_gradient(q, q_d, s);
        let energy = self.kinetic_energy(q, q_d, s).abs() + self.potential_energy(q, s).abs();
        DVector::from_fn(self.dof(), |i, _| {
            RELATIVE_TOLERANCE * (dp[i].abs() + dl[i].abs() + f[i].abs())
                + ROUNDOFF_TOLERANCE * energy
        })
    }
}

#[cfg(test)]
mod tests {
    //! The oracle against closed forms it must reproduce: the paper's mass matrix (as
    //! corrected in the reading notes), the spherical pendulum, the planar double pendulum,
    //! the equivalence of heave acceleration and gravity, and for the six motions, hoisting
    //! and damping: translation as a tilt of gravity, the rotating frame of a yawing ship,
    //! the pendulum of varying length, the damping forces, and d'Alembert's form of
    //! Lagrange's equations, `sum_b m_b (a_b + g e_z) . dp_b/dq_i = Q_i`, written out by hand
    //! for a level ship translating and yawing, with the rope hoisted and the gantry driven.

    use super::*;
    use crate::kinematics::{Hoist, ShipState};
    use proptest::prelude::*;
    use std::cell::Cell;

    fn dv(v: &[f64]) -> DVector<f64> {
        DVector::from_column_slice(v)
    }

    const DEG80: f64 = 80.0 * std::f64::consts::PI / 180.0;

    fn channel(x: f64, v: f64, a: f64) -> impl Strategy<Value = (f64, f64, f64)> {
        (-x..x, -v..v, -a..a)
    }

    /// The paper's ship: heave, roll and pitch.
    fn ship_strategy() -> impl Strategy<Value = ShipState> {
        (
            channel(3.0, 2.0, 3.0),
            channel(0.6, 0.5, 0.8),
            channel(0.6, 0.5, 0.8),
        )
            .prop_map(|(z, phi, psi)| ShipState::paper(z, phi, psi))
    }

    /// All six motions: surge and sway within 10 m, 2 m/s, 3 m/s^2, any heading, yaw rates
    /// and accelerations like roll's and pitch's.
    fn ship6_strategy() -> impl Strategy<Value = ShipState> {
        (
            (
                channel(10.0, 2.0, 3.0),
                channel(10.0, 2.0, 3.0),
                channel(3.0, 2.0, 3.0),
            ),
            (
                channel(0.6, 0.5, 0.8),
                channel(0.6, 0.5, 0.8),
                (
                    -std::f64::consts::PI..std::f64::consts::PI,
                    -0.5..0.5f64,
                    -0.8..0.8f64,
                ),
            ),
        )
            .prop_map(|((x, y, z), (phi, psi, chi))| {
                ShipState::default().with_channels([x, y, z, phi, psi, chi])
            })
    }

    /// A level ship translating and yawing (the motions of the hand-written closed form).
    fn level_ship_strategy() -> impl Strategy<Value = ShipState> {
        ship6_strategy().prop_map(|s| ShipState {
            phi: 0.0,
            phi_d: 0.0,
            phi_dd: 0.0,
            psi: 0.0,
            psi_d: 0.0,
            psi_dd: 0.0,
            ..s
        })
    }

    /// Rope length 1 to 25 m, paid out or hauled in at up to 2 m/s and 2 m/s^2.
    fn hoist_strategy() -> impl Strategy<Value = Hoist> {
        (1.0..25.0f64, -2.0..2.0f64, -2.0..2.0f64).prop_map(|(l, l_d, l_dd)| Hoist { l, l_d, l_dd })
    }

    fn crane_strategy() -> impl Strategy<Value = Crane> {
        (
            500.0..20000.0f64,
            500.0..50000.0f64,
            2.0..40.0f64,
            1.0..25.0f64,
            -20.0..20.0f64,
            1.0..25.0f64,
        )
            .prop_map(|(m_t, m_p, h, l, x, g)| Crane::free(m_t, m_p, h, l, x, g))
    }

    fn state_strategy() -> impl Strategy<Value = (DVector<f64>, DVector<f64>, DVector<f64>)> {
        (
            (-20.0..20.0f64, -DEG80..DEG80, -DEG80..DEG80),
            (-3.0..3.0f64, -2.0..2.0f64, -2.0..2.0f64),
            (-5.0..5.0f64, -5.0..5.0f64, -5.0..5.0f64),
        )
            .prop_map(|(q, qd, qdd)| {
                (
                    dv(&[q.0, q.1, q.2]),
                    dv(&[qd.0, qd.1, qd.2]),
                    dv(&[qdd.0, qdd.1, qdd.2]),
                )
            })
    }

    thread_local! {
        /// The worst `|oracle - closed form| / tolerance` of the running test.
        static WORST: Cell<f64> = const { Cell::new(0.0) };
    }

    fn assert_within(what: &str, got: &DVector<f64>, want: &DVector<f64>, tol: &DVector<f64>) {
        for i in 0..got.len() {
            let ratio = (got[i] - want[i]).abs() / tol[i];
            WORST.with(|w| w.set(w.get().max(ratio)));
            assert!(
                ratio <= 1.0,
                "{what}, row {i}: oracle {} vs closed form {} (tolerance {})",
                got[i],
                want[i],
                tol[i]
            );
        }
    }

    /// Runs `body` `cases` times on random values and prints the worst error ratio.
    fn closed_form<S: Strategy>(name: &str, cases: u32, strategy: S, body: impl Fn(S::Value)) {
        WORST.with(|w| w.set(0.0));
        let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig::with_cases(cases));
        runner
            .run(&strategy, |v| {
                body(v);
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{e}"));
        let worst = WORST.with(|w| w.get());
        println!(
            "{name}: worst |oracle - closed form| / tolerance over {cases} cases = {worst:.3e}"
        );
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        #[test]
        fn mass_matrix_is_the_papers(
            c in crane_strategy(),
            (y, th, de) in (-20.0..20.0f64, -DEG80..DEG80, -DEG80..DEG80),
            s in ship_strategy(),
        ) {
            let (m_p, l) = (c.links[0].mass, c.links[0].length);
            let (sf, cf) = s.phi.sin_cos();
            let m12 = m_p * l * (sf * th.sin() * (de - s.psi).cos() + cf * th.cos());
            let m13 = m_p * l * sf * th.cos() * (de - s.psi).sin();
            let paper = DMatrix::from_row_slice(3, 3, &[
                c.m_t + m_p, m12, m13,
                m12, m_p * l * l, 0.0,
                m13, 0.0, m_p * l * l * th.cos().powi(2),
            ]);
            let m = c.mass_matrix(&dv(&[y, th, de]), &s.into());
            let scale = (c.m_t + m_p) * (1.0 + l * l);
            prop_assert!((m - paper).amax() <= 1e-12 * scale);
        }

        #[test]
        fn heave_acceleration_acts_as_gravity(
            c in crane_strategy(),
            (q, qd, qdd) in state_strategy(),
            (z, z_d, a) in (-3.0..3.0f64, -2.0..2.0f64, -3.0..3.0f64),
        ) {
            let heaving = ShipState { z, z_d, z_dd: a, ..ShipState::default() }.into();
            let heavier = Crane { g: c.g + a, ..c.clone() };
            let got = c.euler_lagrange(&q, &qd, &qdd, &heaving);
            let want = heavier.euler_lagrange(&q, &qd, &qdd, &ShipState { z, ..ShipState::default() }.into());
            let tol = c.residual_tolerance(&q, &qd, &qdd, &heaving, &DVector::zeros(3));
            assert_within("heave as gravity", &got, &want, &tol);
        }

        #[test]
        fn velocities_are_derivatives_of_positions(
            c in crane_strategy(),
            (q, qd, _) in state_strategy(),
            s in ship6_strategy(),
            hoist in prop::option::of(hoist_strategy()),
        ) {
            let s = Prescribed { ship: s, hoist };
            let v = c.velocities(&q, &qd, &s);
            for (k, vk) in v.iter().enumerate() {
                for axis in 0..3 {
                    let fd = fd::derivative(
                        |t| c.positions(&(&q + &qd * t), &s.advanced(t))[k][axis],
                        TIME_STEP,
                    );
                    prop_assert!((fd - vk[axis]).abs() <= 1e-9 * (1.0 + vk.norm()));
                }
            }
        }

        #[test]
        fn the_six_motion_ship_without_surge_sway_yaw_is_the_papers(
            c in crane_strategy(),
            (q, qd, qdd) in state_strategy(),
            s in ship_strategy(),
        ) {
            // the same numbers to the bit: the added factors are identity matrices, and a
            // hoist at the crane's own constant length is the crane's rope
            let paper: Prescribed = s.into();
            let hoisted = Prescribed::hoisting(s, Hoist::fixed(c.links[0].length));
            prop_assert_eq!(c.positions(&q, &paper), c.positions(&q, &hoisted));
            prop_assert_eq!(c.velocities(&q, &qd, &paper), c.velocities(&q, &qd, &hoisted));
            prop_assert_eq!(
                c.euler_lagrange(&q, &qd, &qdd, &paper),
                c.euler_lagrange(&q, &qd, &qdd, &hoisted)
            );
        }
    }

    #[test]
    fn held_crane_on_a_still_ship_is_a_spherical_pendulum() {
        let strategy = (crane_strategy(), state_strategy(), -3.0..3.0f64);
        closed_form(
            "spherical pendulum",
            200,
            strategy,
            |(c, (q, qd, qdd), z)| {
                let (m, l, g) = (c.links[0].mass, c.links[0].length, c.g);
                let held = Crane {
                    trolley: Trolley::Held { y: q[0] },
                    ..c
                };
                let s = ShipState {
                    z,
                    ..ShipState::default()
                }
                .into();
                let (th, de, thd, ded, thdd, dedd) = (q[1], q[2], qd[1], qd[2], qdd[1], qdd[2]);
                let (q, qd, qdd) = (dv(&[th, de]), dv(&[thd, ded]), dv(&[thdd, dedd]));
                let (st, ct) = th.sin_cos();
                let want = dv(&[
                    m * l * l * (thdd + st * ct * ded * ded) + m * g * l * st * de.cos(),
                    m * l * l * (ct * ct * dedd - 2.0 * st * ct * thd * ded)
                        + m * g * l * ct * de.sin(),
                ]);
                let got = held.euler_lagrange(&q, &qd, &qdd, &s);
                let tol = held.residual_tolerance(&q, &qd, &qdd, &s, &DVector::zeros(2));
                assert_within("spherical pendulum", &got, &want, &tol);
            },
        );
    }

    #[test]
    fn planar_double_pendulum() {
        let strategy = (
            (1.0..1e4f64, 1.0..1e4f64, 0.5..20.0f64, 0.5..20.0f64),
            (
                -DEG80..DEG80,
                -DEG80..DEG80,
                -2.0..2.0f64,
                -2.0..2.0f64,
                -5.0..5.0f64,
                -5.0..5.0f64,
            ),
            1.0..25.0f64,
        );
        closed_form(
            "planar double pendulum",
            200,
            strategy,
            |((m1, m2, l1, l2), (a, b, ad, bd, add, bdd), g)| {
                // Two links in the y-z plane (delta = 0): the textbook double pendulum.
                let c = Crane {
                    m_t: 1.0,
                    h: 3.0,
                    x: 1.0,
                    g,
                    gantry: None,
                    trolley: Trolley::Held { y: 0.5 },
                    links: vec![
                        Link {
                            mass: m1,
                            length: l1,
                        },
                        Link {
                            mass: m2,
                            length: l2,
                        },
                    ],
                    damping: 0.0,
                };
                let q = dv(&[a, 0.0, b, 0.0]);
                let qd = dv(&[ad, 0.0, bd, 0.0]);
                let qdd = dv(&[add, 0.0, bdd, 0.0]);
                let (sab, cab) = (a - b).sin_cos();
                let want = dv(&[
                    (m1 + m2) * l1 * l1 * add
                        + m2 * l1 * l2 * (bdd * cab + bd * bd * sab)
                        + (m1 + m2) * g * l1 * a.sin(),
                    0.0,
                    m2 * l2 * l2 * bdd
                        + m2 * l1 * l2 * (add * cab - ad * ad * sab)
                        + m2 * g * l2 * b.sin(),
                    0.0,
                ]);
                let still = ShipState::default().into();
                let got = c.euler_lagrange(&q, &qd, &qdd, &still);
                let tol = c.residual_tolerance(&q, &qd, &qdd, &still, &DVector::zeros(4));
                assert_within("double pendulum", &got, &want, &tol);
            },
        );
    }

    #[test]
    fn translation_acts_as_a_tilt_of_gravity() {
        // The held trolley on a ship translating (surge, sway, heave at any rates and
        // accelerations a = (a_x, a_y, a_z), no rotation): the suspension point accelerates
        // by a, and in its frame the load is a spherical pendulum under the tilted gravity
        // g e_z + a. Its rows are m l^2 (inertia) + m (g e_z + a) . dr/dq_i with
        // r = l (-cos th sin de, sin th, -cos th cos de):
        // dr/dth = l (sin th sin de, cos th, sin th cos de), dr/dde = l (-cos th cos de, 0, cos th sin de).
        let strategy = (crane_strategy(), state_strategy(), level_ship_strategy());
        closed_form(
            "translation as tilted gravity",
            300,
            strategy,
            |(c, (q, qd, qdd), s)| {
                let ship = ShipState {
                    chi: 0.0,
                    chi_d: 0.0,
                    chi_dd: 0.0,
                    ..s
                };
                let (m, l, g) = (c.links[0].mass, c.links[0].length, c.g);
                let held = Crane {
                    trolley: Trolley::Held { y: q[0] },
                    ..c
                };
                let (th, de, thd, ded, thdd, dedd) = (q[1], q[2], qd[1], qd[2], qdd[1], qdd[2]);
                let (q, qd, qdd) = (dv(&[th, de]), dv(&[thd, ded]), dv(&[thdd, dedd]));
                let (st, ct) = th.sin_cos();
                let (sd, cd) = de.sin_cos();
                let (ax, ay, gz) = (ship.x_s_dd, ship.y_s_dd, g + ship.z_dd);
                let want = dv(&[
                    m * l * l * (thdd + st * ct * ded * ded)
                        + m * l * (ax * st * sd + ay * ct + gz * st * cd),
                    m * l * l * (ct * ct * dedd - 2.0 * st * ct * thd * ded)
                        + m * l * ct * (-ax * cd + gz * sd),
                ]);
                let s = ship.into();
                let got = held.euler_lagrange(&q, &qd, &qdd, &s);
                let tol = held.residual_tolerance(&q, &qd, &qdd, &s, &DVector::zeros(2));
                assert_within("translation as tilted gravity", &got, &want, &tol);
            },
        );
    }

    #[test]
    fn yaw_at_constant_rate_is_a_rotating_frame() {
        // The ship turning at w = chi' (chi'' = 0) about the vertical through its origin, at
        // the instant chi = 0, the load hanging plumb (theta = delta = 0 and their rates 0,
        // their accelerations free), the trolley running at y' on the boom. In the ship frame
        // the trolley at (x, y, h) accelerates by
        //   (-2 w y' - w^2 x, y'' - w^2 y, 0)  (Coriolis and centrifugal),
        // the load by that plus l (-delta'', theta'', 0). The rows are
        //   y:     (m_t + m_p) (y'' - w^2 y) + m_p l theta''   (only the centrifugal part
        //          along the boom: the Coriolis force is across it, taken by the boom)
        //   theta: m_p l (y'' - w^2 y + l theta'')
        //   delta: m_p l (2 w y' + w^2 x + l delta'')           (Coriolis and centrifugal
        //          push the load aft, to -x, which is +delta)
        let strategy = (
            crane_strategy(),
            (-20.0..20.0f64, -3.0..3.0f64, -5.0..5.0f64),
            (-5.0..5.0f64, -5.0..5.0f64),
            (-0.5..0.5f64, level_ship_strategy()),
        );
        closed_form(
            "yaw at constant rate",
            300,
            strategy,
            |(c, (y, yd, ydd), (thdd, dedd), (w, s))| {
                let (m_t, m_p, l, x) = (c.m_t, c.links[0].mass, c.links[0].length, c.x);
                // any translation at constant velocity (Galilean) and any position
                let ship = ShipState {
                    x_s_dd: 0.0,
                    y_s_dd: 0.0,
                    z_dd: 0.0,
                    chi: 0.0,
                    chi_d: w,
                    chi_dd: 0.0,
                    ..s
                };
                let (q, qd, qdd) = (
                    dv(&[y, 0.0, 0.0]),
                    dv(&[yd, 0.0, 0.0]),
                    dv(&[ydd, thdd, dedd]),
                );
                let want = dv(&[
                    (m_t + m_p) * (ydd - w * w * y) + m_p * l * thdd,
                    m_p * l * (ydd - w * w * y + l * thdd),
                    m_p * l * (2.0 * w * yd + w * w * x + l * dedd),
                ]);
                let s = ship.into();
                let got = c.euler_lagrange(&q, &qd, &qdd, &s);
                let tol = c.residual_tolerance(&q, &qd, &qdd, &s, &DVector::zeros(3));
                assert_within("yaw at constant rate", &got, &want, &tol);
            },
        );
    }

    #[test]
    fn pendulum_of_varying_length() {
        // A held trolley on a still ship, the load swinging in the plane delta = 0 while the
        // rope is hoisted: m l (l theta'' + 2 l' theta' + g sin theta) = 0 is the equation of
        // the pendulum of varying length (the Coriolis term 2 l' theta' speeds the swing up
        // while hauling in); the delta row vanishes.
        let strategy = (
            crane_strategy(),
            (-DEG80..DEG80, -2.0..2.0f64, -5.0..5.0f64),
            hoist_strategy(),
        );
        closed_form(
            "pendulum of varying length",
            300,
            strategy,
            |(c, (th, thd, thdd), hoist)| {
                let (m, g) = (c.links[0].mass, c.g);
                let held = Crane {
                    trolley: Trolley::Held { y: 1.5 },
                    ..c
                };
                let Hoist { l, l_d, .. } = hoist;
                let (q, qd, qdd) = (dv(&[th, 0.0]), dv(&[thd, 0.0]), dv(&[thdd, 0.0]));
                let want = dv(&[m * l * (l * thdd + 2.0 * l_d * thd + g * th.sin()), 0.0]);
                let s = Prescribed::hoisting(ShipState::default(), hoist);
                let got = held.euler_lagrange(&q, &qd, &qdd, &s);
                let tol = held.residual_tolerance(&q, &qd, &qdd, &s, &DVector::zeros(2));
                assert_within("pendulum of varying length", &got, &want, &tol);
            },
        );
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        #[test]
        fn damping_gives_minus_b_times_the_sway_rates(
            c in crane_strategy(),
            (q, qd, _) in state_strategy(),
            s in ship6_strategy(),
            hoist in hoist_strategy(),
            (b, f_y) in (0.0..1e6f64, -2e5..2e5f64),
        ) {
            // on any ship, at any rope length: Q = (f_y, -b theta', -b delta'), D = b/2 (theta'^2 +
            // delta'^2); held, the trolley takes no work: Q = (-b theta', -b delta')
            let c = c.with_damping(b);
            let s = Prescribed::hoisting(s, hoist);
            let got = c.generalized_forces(&q, &qd, &s, f_y);
            let want = [f_y, -b * qd[1], -b * qd[2]];
            for i in 0..3 {
                prop_assert!((got[i] - want[i]).abs() <= 1e-12 * (want[i].abs() + f_y.abs() + b), "row {}: {} vs {}", i, got[i], want[i]);
            }
            let d = 0.5 * b * (qd[1] * qd[1] + qd[2] * qd[2]);
            prop_assert!((c.dissipation(&qd) - d).abs() <= 1e-15 * d);
            let held = Crane { trolley: Trolley::Held { y: q[0] }, ..c };
            let (q2, qd2) = (dv(&[q[1], q[2]]), dv(&[qd[1], qd[2]]));
            let got = held.generalized_forces(&q2, &qd2, &s, f_y);
            prop_assert!((got[0] - want[1]).abs() <= 1e-12 * (want[1].abs() + b));
            prop_assert!((got[1] - want[2]).abs() <= 1e-12 * (want[2].abs() + b));
        }
    }

    /// `d/dt` and second derivative of the rope direction of eq. (7), by hand.
    fn direction_rates(
        th: f64,
        de: f64,
        thd: f64,
        ded: f64,
        thdd: f64,
        dedd: f64,
    ) -> [Vector3<f64>; 3] {
        let (st, ct) = th.sin_cos();
        let (sd, cd) = de.sin_cos();
        let w2 = thd * thd + ded * ded;
        [
            Vector3::new(-ct * sd, st, -ct * cd),
            Vector3::new(
                st * sd * thd - ct * cd * ded,
                ct * thd,
                st * cd * thd + ct * sd * ded,
            ),
            Vector3::new(
                st * sd * thdd - ct * cd * dedd + ct * sd * w2 + 2.0 * st * cd * thd * ded,
                ct * thdd - st * thd * thd,
                st * cd * thdd + ct * sd * dedd + ct * cd * w2 - 2.0 * st * sd * thd * ded,
            ),
        ]
    }

    /// Lagrange's equations in d'Alembert's form for the free trolley with one link on a
    /// level ship (surge, sway, heave and yaw at any rates and accelerations), the rope
    /// hoisted, the sway damped and f_y on the trolley: [`dalembert_gantry`] with the gantry
    /// standing at `x`, its row dropped.
    #[allow(clippy::too_many_arguments)]
    fn dalembert(
        m_t: f64,
        m_p: f64,
        x: f64,
        g: f64,
        b: f64,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
        s: &ShipState,
        hoist: &Hoist,
        f_y: f64,
    ) -> DVector<f64> {
        let with_x = |v: &DVector<f64>, x: f64| dv(&[x, v[0], v[1], v[2]]);
        let (q, qd, qdd) = (with_x(q, x), with_x(qd, 0.0), with_x(qdd, 0.0));
        let masses = (0.0, m_t, m_p);
        let rows = dalembert_gantry(masses, g, b, &q, &qd, &qdd, s, hoist, (0.0, f_y));
        rows.rows(1, 3).into_owned()
    }

    /// Lagrange's equations in d'Alembert's form for the gantry x and the free trolley y with
    /// one link on a level ship (surge, sway, heave and yaw at any rates and accelerations),
    /// the rope hoisted, the sway damped, f_x on the gantry and f_y on the trolley:
    /// row_i = m_g a_G . dp_G/dq_i + m_t a_T . dp_T/dq_i + m_p (a_L + g e_z) . dp_L/dq_i - Q_i,
    /// q = (x, y, theta, delta), masses (m_g, m_t, m_p), with
    /// * the ship's axes e_x = Rz(chi) e_x = (cos chi, sin chi, 0) and the boom
    ///   e_b = Rz(chi) e_y = (-sin chi, cos chi, 0); dp/dx = e_x and dp/dy = e_b for the
    ///   points that move with them (G: x only; T and L: both),
    /// * a point (x, y, h) of a frame turning at chi' accelerating at (x_s'', y_s'', z'') +
    ///   Rz(chi) (x'' - 2 chi' y' - chi'' y - chi'^2 x, y'' + 2 chi' x' + chi'' x - chi'^2 y, 0):
    ///   the trolley's a_T, and the gantry's a_G with y = 0,
    /// * a_L = a_T + l'' d + 2 l' d' + l d'' for the direction d of eq. (7),
    /// * dp_L/dth = l dd/dth = l (sin th sin de, cos th, sin th cos de),
    ///   dp_L/dde = l (-cos th cos de, 0, cos th sin de),
    /// * Q = (f_x, f_y, -b th', -b de').
    #[allow(clippy::too_many_arguments)]
    fn dalembert_gantry(
        (m_g, m_t, m_p): (f64, f64, f64),
        g: f64,
        b: f64,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
        s: &ShipState,
        hoist: &Hoist,
        (f_x, f_y): (f64, f64),
    ) -> DVector<f64> {
        let (x, y, th, de) = (q[0], q[1], q[2], q[3]);
        let (xd, yd, thd, ded) = (qd[0], qd[1], qd[2], qd[3]);
        let (xdd, ydd, thdd, dedd) = (qdd[0], qdd[1], qdd[2], qdd[3]);
        let (sc, cc) = s.chi.sin_cos();
        let (w, wd) = (s.chi_d, s.chi_dd);
        let inertial = |rel: (f64, f64)| {
            Vector3::new(
                s.x_s_dd + cc * rel.0 - sc * rel.1,
                s.y_s_dd + sc * rel.0 + cc * rel.1,
                s.z_dd,
            )
        };
        let turning = |y: f64, yd: f64, ydd: f64| {
            (
                xdd - 2.0 * w * yd - wd * y - w * w * x,
                ydd + 2.0 * w * xd + wd * x - w * w * y,
            )
        };
        let a_t = inertial(turning(y, yd, ydd));
        let a_g = inertial(turning(0.0, 0.0, 0.0));
        let [d, d1, d2] = direction_rates(th, de, thd, ded, thdd, dedd);
        let Hoist { l, l_d, l_dd } = *hoist;
        let a_l = a_t + d * l_dd + d1 * (2.0 * l_d) + d2 * l + Vector3::new(0.0, 0.0, g);
        let e_x = Vector3::new(cc, sc, 0.0);
        let boom = Vector3::new(-sc, cc, 0.0);
        let (st, ct) = th.sin_cos();
        let (sd, cd) = de.sin_cos();
        let dth = Vector3::new(st * sd, ct, st * cd) * l;
        let dde = Vector3::new(-ct * cd, 0.0, ct * sd) * l;
        dv(&[
            m_g * a_g.dot(&e_x) + m_t * a_t.dot(&e_x) + m_p * a_l.dot(&e_x) - f_x,
            m_t * a_t.dot(&boom) + m_p * a_l.dot(&boom) - f_y,
            m_p * a_l.dot(&dth) + b * thd,
            m_p * a_l.dot(&dde) + b * ded,
        ])
    }

    #[test]
    fn dalemberts_form_on_a_level_ship_translating_yawing_and_hoisting() {
        let strategy = (
            crane_strategy(),
            state_strategy(),
            (level_ship_strategy(), hoist_strategy()),
            (0.0..1e6f64, -2e5..2e5f64),
        );
        closed_form(
            "d'Alembert, level ship, yaw, hoist, damping",
            500,
            strategy,
            |(c, (q, qd, qdd), (ship, hoist), (b, f_y))| {
                let c = c.with_damping(b);
                let s = Prescribed::hoisting(ship, hoist);
                let want = dalembert(
                    c.m_t,
                    c.links[0].mass,
                    c.x,
                    c.g,
                    b,
                    &q,
                    &qd,
                    &qdd,
                    &ship,
                    &hoist,
                    f_y,
                );
                let got = c.residual(&q, &qd, &qdd, &s, f_y);
                let f = c.generalized_forces(&q, &qd, &s, f_y);
                let tol = c.residual_tolerance(&q, &qd, &qdd, &s, &f);
                assert_within("d'Alembert", &got, &want, &tol);
            },
        );
    }

    #[test]
    fn dalemberts_form_with_the_gantry_driven() {
        // the gantry's coordinate, mass and drive: x'' and the Coriolis term 2 chi' x' of the
        // turning frame enter every point, m_g the gantry's row only
        let strategy = (
            (crane_strategy(), 0.0..1e5f64),
            (state_strategy(), channel(20.0, 2.0, 5.0)),
            (level_ship_strategy(), hoist_strategy()),
            (0.0..1e6f64, -2e5..2e5f64, -2e5..2e5f64),
        );
        closed_form(
            "d'Alembert, gantry driven, level ship, yaw, hoist, damping",
            500,
            strategy,
            |((c, m_g), ((q, qd, qdd), x), (ship, hoist), (b, f_x, f_y))| {
                let c = c.with_damping(b).with_gantry(m_g);
                let s = Prescribed::hoisting(ship, hoist);
                let with_x = |v: &DVector<f64>, x: f64| dv(&[x, v[0], v[1], v[2]]);
                let (q, qd, qdd) = (with_x(&q, x.0), with_x(&qd, x.1), with_x(&qdd, x.2));
                let masses = (m_g, c.m_t, c.links[0].mass);
                let want =
                    dalembert_gantry(masses, c.g, b, &q, &qd, &qdd, &ship, &hoist, (f_x, f_y));
                let f = c.generalized_forces_xy(&q, &qd, &s, f_x, f_y);
                let got = c.euler_lagrange(&q, &qd, &qdd, &s) - &f;
                let tol = c.residual_tolerance(&q, &qd, &qdd, &s, &f);
                assert_within("d'Alembert, gantry", &got, &want, &tol);
            },
        );
    }

    #[test]
    fn dalemberts_form_at_large_accelerations() {
        // beyond the validated range of TIME_STEP: accelerations to 2000 rad/s^2 (a trolley
        // force of 200 kN on a light trolley with the rope near the horizontal gives such);
        // the shrunk time step keeps the error ratio of the validated range
        let strategy = (
            crane_strategy(),
            state_strategy(),
            prop::collection::vec(-2000.0..2000.0f64, 3),
            (level_ship_strategy(), hoist_strategy()),
            (0.0..1e6f64, -2e5..2e5f64),
        );
        closed_form(
            "d'Alembert, accelerations to 2000",
            300,
            strategy,
            |(c, (q, qd, _), qdd, (ship, hoist), (b, f_y))| {
                let qdd = DVector::from_vec(qdd);
                let c = c.with_damping(b);
                let s = Prescribed::hoisting(ship, hoist);
                assert!(time_step(&qdd, &s) < TIME_STEP || qdd.amax() <= VALIDATED_ACCELERATION);
                let want = dalembert(
                    c.m_t,
                    c.links[0].mass,
                    c.x,
                    c.g,
                    b,
                    &q,
                    &qd,
                    &qdd,
                    &ship,
                    &hoist,
                    f_y,
                );
                let got = c.residual(&q, &qd, &qdd, &s, f_y);
                let f = c.generalized_forces(&q, &qd, &s, f_y);
                let tol = c.residual_tolerance(&q, &qd, &qdd, &s, &f);
                assert_within("d'Alembert, large accelerations", &got, &want, &tol);
            },
        );
    }

    #[test]
    fn chain_of_three_links_conserves_its_energy() {
        // The oracle as a function of K: integrate its own equations M q'' = -c for a chain of
        // three links under a free trolley (7 coordinates), ship still; T + U must stay put to
        // the accuracy of RK4 at 0.01 s over 3 s. Any L without explicit time dependence
        // conserves h = T + U here, so this checks the difference machinery for K > 1 (a
        // wrong sign or index in the residual breaks it), not the kinematics, which the
        // closed forms above check.
        let c = Crane {
            m_t: 500.0,
            h: 10.0,
            x: 2.0,
            g: 9.81,
            gantry: None,
            trolley: Trolley::Free,
            links: vec![
                Link {
                    mass: 300.0,
                    length: 3.0,
                },
                Link {
                    mass: 200.0,
                    length: 2.0,
                },
                Link {
                    mass: 400.0,
                    length: 2.5,
                },
            ],
            damping: 0.0,
        };
        let n = c.dof();
        assert_eq!(n, 7);
        let still = ShipState::default().into();
        let rhs = |_: f64, y: &DVector<f64>| {
            let (q, qd) = (y.rows(0, n).into_owned(), y.rows(n, n).into_owned());
            let a = c
                .mass_matrix(&q, &still)
                .cholesky()
                .unwrap()
                .solve(&-c.bias(&q, &qd, &still));
            DVector::from_iterator(2 * n, qd.iter().chain(a.iter()).copied())
        };
        let energy = |y: &DVector<f64>| {
            let (q, qd) = (y.rows(0, n).into_owned(), y.rows(n, n).into_owned());
            c.kinetic_energy(&q, &qd, &still) + c.potential_energy(&q, &still)
        };
        let y0 = dv(&[
            0.0, 0.4, -0.2, 0.1, 0.3, -0.5, 0.2, 0.5, 0.1, 0.0, -0.3, 0.2, 0.0, 0.4,
        ]);
        let rest = c.potential_energy(&DVector::zeros(n), &still);
        let e0 = energy(&y0);
        let mut worst = 0.0f64;
        crate::integrate::Tableau::rk4().integrate(rhs, 0.0, y0, 0.01, 300, |_, y| {
            worst = worst.max((energy(y) - e0).abs())
        });
        let drift = worst / (e0 - rest);
        println!("chain of 3 links, RK4 at 0.01 s over 3 s: relative energy drift {drift:.3e}");
        assert!(drift < 1e-6, "relative energy drift {drift:e}");
    }

    #[test]
    fn chain_of_one_is_the_papers_load() {
        let c = Crane::free(6000.0, 20000.0, 10.0, 8.0, 5.0, 9.81);
        let p = c.positions(&dv(&[1.0, 0.3, -0.2]), &ShipState::default().into());
        let want = Vector3::new(
            5.0 - 8.0 * 0.3f64.cos() * (-0.2f64).sin(),
            1.0 + 8.0 * 0.3f64.sin(),
            10.0 - 8.0 * 0.3f64.cos() * (-0.2f64).cos(),
        );
        assert!((p[1] - want).norm() < 1e-14);
        assert_eq!(c.dof(), 3);
        assert_eq!(Crane::held(1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.0).dof(), 2);
    }

    #[test]
    fn a_hoisted_chain_keeps_its_proportions() {
        let c = Crane {
            links: vec![
                Link {
                    mass: 1.0,
                    length: 1.0,
                },
                Link {
                    mass: 2.0,
                    length: 3.0,
                },
            ],
            ..Crane::free(10.0, 1.0, 5.0, 1.0, 0.0, 9.81)
        };
        let s = Prescribed::hoisting(
            ShipState::default(),
            Hoist {
                l: 8.0,
                l_d: -0.4,
                l_dd: 0.0,
            },
        );
        let q = DVector::zeros(5);
        let p = c.positions(&q, &s);
        assert_eq!((p[0].z - p[1].z, p[1].z - p[2].z), (2.0, 6.0));
        let v = c.velocities(&q, &DVector::zeros(5), &s);
        assert_eq!((v[1].z, v[2].z), (0.1, 0.4));
    }
}
