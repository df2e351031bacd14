//! The crane's Lagrangian, eqs. (6)-(11), and its Euler-Lagrange residual by finite
//! differences.
//!
//! The paper's crane is a trolley at `(x, y, h)` in the ship frame carrying one point load on
//! a rope of length `l` whose direction is given by `(theta, delta)` in the inertial frame. The
//! oracle generalizes the rope to a chain of `K` massive links (link `k` hangs from the end of
//! link `k - 1` with its own inertial angles `(theta_k, delta_k)`), with `K = 1` the paper's
//! model. Coordinates are `q = (y, theta_1, delta_1, ..., theta_K, delta_K)` for the free
//! trolley and `q = (theta_1, delta_1, ...)` for the held one (`y` a parameter).
//!
//! # How the residual is formed
//!
//! `L(q, q', s, s') = T - U` with `T` from eq. (10) (velocities by the product rule on the
//! transforms, see [`crate::kinematics`]) and `U` from eq. (11). Row `i` of the residual is
//! `d/dt (dL/dq_i') - dL/dq_i`:
//!
//! * `dL/dq_i' = dT/dq_i'` (`U` takes no velocities). `T` is a quadratic form in the
//!   velocities `(q', s')`, because every position depends on `(q, s)` only, so a single
//!   central difference with a step of one velocity unit ([`VELOCITY_STEP`]) is exact up to
//!   round-off (`~ eps |T|`).
//! * `d/dt` is the derivative in `tau` of those momenta along the path
//!   `q + q' tau + q'' tau^2 / 2`, `q' + q'' tau`, with the ship on its own quadratic path
//!   ([`ShipState::advanced`]): Richardson-extrapolated with [`TIME_STEP`].
//! * `dL/dq_i`: Richardson-extrapolated with [`COORDINATE_STEP`].
//!
//! See [`crate::fd`] for the error model and [`Crane::residual_tolerance`] for the tolerance
//! derived from it.

use crate::fd;
use crate::kinematics::{
    ShipState, rope_direction, rope_direction_rate, ship_transform, ship_transform_rate, xyz,
};
use nalgebra::{DMatrix, DVector, Vector3, Vector4};

/// Step in the velocities (m/s or rad/s) for `dT/dq'`; exact for the quadratic `T`.
pub const VELOCITY_STEP: f64 = 1.0;
/// Step in time (s) for `d/dt` of the momenta, Richardson over `h, h/2, h/4`.
pub const TIME_STEP: f64 = 0.007;
/// Step in the coordinates (rad, or m for `y`) for `dL/dq`, Richardson over `h, h/2, h/4`.
pub const COORDINATE_STEP: f64 = 0.05;

/// Relative part of the tolerance: a term of the equations larger than this fraction of the
/// row's terms is detected. The oracle's own error, measured against closed forms, stays
/// below 1/250 of the whole tolerance (see [`crate::fd`]).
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
    /// Gantry position `x` (trolley's x in the ship frame).
    pub x: f64,
    /// Gravity `g`.
    pub g: f64,
    pub trolley: Trolley,
    /// The chain, trolley side first; one link of mass `m_p` and length `l` in the paper.
    pub links: Vec<Link>,
}

impl Crane {
    /// The paper's model with the trolley free: `q = (y, theta, delta)`.
    pub fn free(m_t: f64, m_p: f64, h: f64, l: f64, x: f64, g: f64) -> Crane {
        Crane {
            m_t,
            h,
            x,
            g,
            trolley: Trolley::Free,
            links: vec![Link {
                mass: m_p,
                length: l,
            }],
        }
    }

    /// The paper's model with the trolley held at `y`: `q = (theta, delta)`.
    pub fn held(m_t: f64, m_p: f64, h: f64, l: f64, x: f64, g: f64, y: f64) -> Crane {
        Crane {
            trolley: Trolley::Held { y },
            ..Crane::free(m_t, m_p, h, l, x, g)
        }
    }

    /// Number of generalized coordinates.
    pub fn dof(&self) -> usize {
        self.offset() + 2 * self.links.len()
    }

    fn offset(&self) -> usize {
        match self.trolley {
            Trolley::Free => 1,
            Trolley::Held { .. } => 0,
        }
    }

    /// Trolley position `y` and rate `y'` in the ship frame.
    fn trolley_coordinate(&self, q: &DVector<f64>, q_d: &DVector<f64>) -> (f64, f64) {
        match self.trolley {
            Trolley::Free => (q[0], q_d[0]),
            Trolley::Held { y } => (y, 0.0),
        }
    }

    /// Inertial positions: the trolley (eq. 6), then the end of each link (eq. 7 for `K = 1`).
    pub fn positions(&self, q: &DVector<f64>, s: &ShipState) -> Vec<Vector3<f64>> {
        assert_eq!(q.len(), self.dof(), "wrong number of coordinates");
        let (y, _) = self.trolley_coordinate(q, q);
        let mut p = ship_transform(s) * Vector4::new(self.x, y, self.h, 1.0);
        let mut out = vec![xyz(&p)];
        for (k, link) in self.links.iter().enumerate() {
            let j = self.offset() + 2 * k;
            p += rope_direction(q[j], q[j + 1]) * link.length;
            out.push(xyz(&p));
        }
        out
    }

    /// Inertial velocities of the points of [`Crane::positions`] (eqs. 8-9 for `K = 1`).
    pub fn velocities(
        &self,
        q: &DVector<f64>,
        q_d: &DVector<f64>,
        s: &ShipState,
    ) -> Vec<Vector3<f64>> {
        assert_eq!(q.len(), self.dof(), "wrong number of coordinates");
        assert_eq!(q_d.len(), self.dof(), "wrong number of velocities");
        let (y, y_d) = self.trolley_coordinate(q, q_d);
        let mut v = ship_transform_rate(s) * Vector4::new(self.x, y, self.h, 1.0)
            + ship_transform(s) * Vector4::new(0.0, y_d, 0.0, 0.0);
        let mut out = vec![xyz(&v)];
        for (k, link) in self.links.iter().enumerate() {
            let j = self.offset() + 2 * k;
            v += rope_direction_rate(q[j], q[j + 1], q_d[j], q_d[j + 1]) * link.length;
            out.push(xyz(&v));
        }
        out
    }

    fn masses(&self) -> impl Iterator<Item = f64> + '_ {
        std::iter::once(self.m_t).chain(self.links.iter().map(|l| l.mass))
    }

    /// Kinetic energy, eq. (10).
    pub fn kinetic_energy(&self, q: &DVector<f64>, q_d: &DVector<f64>, s: &ShipState) -> f64 {
        self.masses()
            .zip(self.velocities(q, q_d, s))
            .map(|(m, v)| 0.5 * m * v.norm_squared())
            .sum()
    }

    /// Potential energy, eq. (11).
    pub fn potential_energy(&self, q: &DVector<f64>, s: &ShipState) -> f64 {
        self.masses()
            .zip(self.positions(q, s))
            .map(|(m, p)| self.g * m * p.z)
            .sum()
    }

    /// `L = T - U`.
    pub fn lagrangian(&self, q: &DVector<f64>, q_d: &DVector<f64>, s: &ShipState) -> f64 {
        self.kinetic_energy(q, q_d, s) - self.potential_energy(q, s)
    }

    /// Generalized momenta `dL/dq'` (exact central differences of the quadratic `T`).
    pub fn momenta(&self, q: &DVector<f64>, q_d: &DVector<f64>, s: &ShipState) -> DVector<f64> {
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

    /// `d/dt (dL/dq')` at `(q, q', q'')` with the ship moving as `s`.
    pub fn momenta_rate(
        &self,
        q: &DVector<f64>,
        q_d: &DVector<f64>,
        q_dd: &DVector<f64>,
        s: &ShipState,
    ) -> DVector<f64> {
        fd::derivative_vec(
            |tau| {
                let qt = q + q_d * tau + q_dd * (0.5 * tau * tau);
                let qt_d = q_d + q_dd * tau;
                self.momenta(&qt, &qt_d, &s.advanced(tau))
            },
            TIME_STEP,
        )
    }

    /// `dL/dq` at fixed velocities and ship.
    pub fn lagrangian_gradient(
        &self,
        q: &DVector<f64>,
        q_d: &DVector<f64>,
        s: &ShipState,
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
        s: &ShipState,
    ) -> DVector<f64> {
        self.momenta_rate(q, q_d, q_dd, s) - self.lagrangian_gradient(q, q_d, s)
    }

    /// Mass matrix `M = d^2 T / dq' dq'` by second central differences of `T` at `q' = 0`,
    /// ship still (exact for the quadratic `T`; `M` depends on `q` and the ship's pose only).
    pub fn mass_matrix(&self, q: &DVector<f64>, s: &ShipState) -> DMatrix<f64> {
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
    pub fn bias(&self, q: &DVector<f64>, q_d: &DVector<f64>, s: &ShipState) -> DVector<f64> {
        self.euler_lagrange(q, q_d, &DVector::zeros(self.dof()), s)
    }

    /// The energy function (Jacobi integral) `h = q' . dL/dq' - L`.
    pub fn energy_function(&self, q: &DVector<f64>, q_d: &DVector<f64>, s: &ShipState) -> f64 {
        q_d.dot(&self.momenta(q, q_d, s)) - self.lagrangian(q, q_d, s)
    }

    /// The explicit time derivative of `L` at fixed `(q, q')`: through the ship's pose and
    /// rates, `dL/ds . s' + dL/ds' . s''`.
    pub fn lagrangian_explicit_rate(
        &self,
        q: &DVector<f64>,
        q_d: &DVector<f64>,
        s: &ShipState,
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
        s: &ShipState,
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
    //! and the equivalence of heave acceleration and gravity.

    use super::*;
    use proptest::prelude::*;

    fn dv(v: &[f64]) -> DVector<f64> {
        DVector::from_column_slice(v)
    }

    const DEG80: f64 = 80.0 * std::f64::consts::PI / 180.0;

    fn ship_strategy() -> impl Strategy<Value = ShipState> {
        (
            (-3.0..3.0f64, -2.0..2.0f64, -3.0..3.0f64),
            (-0.6..0.6f64, -0.5..0.5f64, -0.8..0.8f64),
            (-0.6..0.6f64, -0.5..0.5f64, -0.8..0.8f64),
        )
            .prop_map(
                |((z, z_d, z_dd), (phi, phi_d, phi_dd), (psi, psi_d, psi_dd))| ShipState {
                    z,
                    z_d,
                    z_dd,
                    phi,
                    phi_d,
                    phi_dd,
                    psi,
                    psi_d,
                    psi_dd,
                },
            )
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

    fn assert_within(what: &str, got: &DVector<f64>, want: &DVector<f64>, tol: &DVector<f64>) {
        for i in 0..got.len() {
            assert!(
                (got[i] - want[i]).abs() <= tol[i],
                "{what}, row {i}: oracle {} vs closed form {} (tolerance {})",
                got[i],
                want[i],
                tol[i]
            );
        }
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
            let m = c.mass_matrix(&dv(&[y, th, de]), &s);
            let scale = (c.m_t + m_p) * (1.0 + l * l);
            prop_assert!((m - paper).amax() <= 1e-12 * scale);
        }

        #[test]
        fn held_crane_on_a_still_ship_is_a_spherical_pendulum(
            c in crane_strategy(),
            (y, th, de) in (-20.0..20.0f64, -DEG80..DEG80, -DEG80..DEG80),
            (thd, ded, thdd, dedd) in (-2.0..2.0f64, -2.0..2.0f64, -5.0..5.0f64, -5.0..5.0f64),
            z in -3.0..3.0f64,
        ) {
            let (m, l, g) = (c.links[0].mass, c.links[0].length, c.g);
            let held = Crane { trolley: Trolley::Held { y }, ..c };
            let s = ShipState { z, ..ShipState::default() };
            let (q, qd, qdd) = (dv(&[th, de]), dv(&[thd, ded]), dv(&[thdd, dedd]));
            let (st, ct) = th.sin_cos();
            let want = dv(&[
                m * l * l * (thdd + st * ct * ded * ded) + m * g * l * st * de.cos(),
                m * l * l * (ct * ct * dedd - 2.0 * st * ct * thd * ded) + m * g * l * ct * de.sin(),
            ]);
            let got = held.euler_lagrange(&q, &qd, &qdd, &s);
            let tol = held.residual_tolerance(&q, &qd, &qdd, &s, &DVector::zeros(2));
            assert_within("spherical pendulum", &got, &want, &tol);
        }

        #[test]
        fn planar_double_pendulum(
            (m1, m2, l1, l2) in (1.0..1e4f64, 1.0..1e4f64, 0.5..20.0f64, 0.5..20.0f64),
            (a, b, ad, bd, add, bdd) in (
                -DEG80..DEG80, -DEG80..DEG80, -2.0..2.0f64, -2.0..2.0f64, -5.0..5.0f64, -5.0..5.0f64
            ),
            g in 1.0..25.0f64,
        ) {
            // Two links in the y-z plane (delta = 0): the textbook double pendulum.
            let c = Crane {
                m_t: 1.0, h: 3.0, x: 1.0, g,
                trolley: Trolley::Held { y: 0.5 },
                links: vec![Link { mass: m1, length: l1 }, Link { mass: m2, length: l2 }],
            };
            let q = dv(&[a, 0.0, b, 0.0]);
            let qd = dv(&[ad, 0.0, bd, 0.0]);
            let qdd = dv(&[add, 0.0, bdd, 0.0]);
            let (sab, cab) = (a - b).sin_cos();
            let want = dv(&[
                (m1 + m2) * l1 * l1 * add + m2 * l1 * l2 * (bdd * cab + bd * bd * sab)
                    + (m1 + m2) * g * l1 * a.sin(),
                0.0,
                m2 * l2 * l2 * bdd + m2 * l1 * l2 * (add * cab - ad * ad * sab)
                    + m2 * g * l2 * b.sin(),
                0.0,
            ]);
            let got = c.euler_lagrange(&q, &qd, &qdd, &ShipState::default());
            let tol = c.residual_tolerance(&q, &qd, &qdd, &ShipState::default(), &DVector::zeros(4));
            assert_within("double pendulum", &got, &want, &tol);
        }

        #[test]
        fn heave_acceleration_acts_as_gravity(
            c in crane_strategy(),
            (y, th, de) in (-20.0..20.0f64, -DEG80..DEG80, -DEG80..DEG80),
            (yd, thd, ded) in (-3.0..3.0f64, -2.0..2.0f64, -2.0..2.0f64),
            (z, z_d, a) in (-3.0..3.0f64, -2.0..2.0f64, -3.0..3.0f64),
            qdd in prop::collection::vec(-5.0..5.0f64, 3),
        ) {
            let (q, qd, qdd) = (dv(&[y, th, de]), dv(&[yd, thd, ded]), DVector::from_vec(qdd));
            let heaving = ShipState { z, z_d, z_dd: a, ..ShipState::default() };
            let heavier = Crane { g: c.g + a, ..c.clone() };
            let got = c.euler_lagrange(&q, &qd, &qdd, &heaving);
            let want = heavier.euler_lagrange(&q, &qd, &qdd, &ShipState { z, ..ShipState::default() });
            let tol = c.residual_tolerance(&q, &qd, &qdd, &heaving, &DVector::zeros(3));
            assert_within("heave as gravity", &got, &want, &tol);
        }

        #[test]
        fn velocities_are_derivatives_of_positions(
            c in crane_strategy(),
            (y, th, de) in (-20.0..20.0f64, -DEG80..DEG80, -DEG80..DEG80),
            (yd, thd, ded) in (-3.0..3.0f64, -2.0..2.0f64, -2.0..2.0f64),
            s in ship_strategy(),
        ) {
            let (q, qd) = (dv(&[y, th, de]), dv(&[yd, thd, ded]));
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
        };
        let n = c.dof();
        assert_eq!(n, 7);
        let still = ShipState::default();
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
        let p = c.positions(&dv(&[1.0, 0.3, -0.2]), &ShipState::default());
        let want = Vector3::new(
            5.0 - 8.0 * 0.3f64.cos() * (-0.2f64).sin(),
            1.0 + 8.0 * 0.3f64.sin(),
            10.0 - 8.0 * 0.3f64.cos() * (-0.2f64).cos(),
        );
        assert!((p[1] - want).norm() < 1e-14);
        assert_eq!(c.dof(), 3);
        assert_eq!(Crane::held(1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.0).dof(), 2);
    }
}
