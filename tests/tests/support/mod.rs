//! Shared support of the property tests: conversions from the generated crate's types to the
//! oracle's, and proptest strategies for parameters, states, ship motions and forces.

#![allow(dead_code)] // each test crate uses a part of the support

pub use crane::Prescribed as ShipMotion;
use harbor_eom::{crane, crane_held};
use harbor_tests::{Crane, Prescribed, ShipState};
use nalgebra::{DVector, Vector2, Vector3};
use proptest::prelude::*;

/// The bound on the sway angles of the random states.
pub const DEG80: f64 = 80.0 * std::f64::consts::PI / 180.0;

/// The paper's ship motion of `crane` and `crane_held`, in the oracle's terms (surge, sway
/// and yaw zero, the rope the crane's own).
pub fn ship_state(s: &ShipMotion) -> Prescribed {
    ShipState::paper(
        (s.z, s.z_d, s.z_dd),
        (s.phi, s.phi_d, s.phi_dd),
        (s.psi, s.psi_d, s.psi_dd),
    )
    .into()
}

pub fn ship_motion(s: &ShipState) -> ShipMotion {
    ShipMotion {
        z: s.z,
        z_d: s.z_d,
        z_dd: s.z_dd,
        phi: s.phi,
        phi_d: s.phi_d,
        phi_dd: s.phi_dd,
        psi: s.psi,
        psi_d: s.psi_d,
        psi_dd: s.psi_dd,
    }
}

/// The same ship motion in the held model's type.
pub fn held_s(s: &ShipMotion) -> crane_held::Prescribed {
    crane_held::Prescribed {
        z: s.z,
        z_d: s.z_d,
        z_dd: s.z_dd,
        phi: s.phi,
        phi_d: s.phi_d,
        phi_dd: s.phi_dd,
        psi: s.psi,
        psi_d: s.psi_d,
        psi_dd: s.psi_dd,
    }
}

/// The same pose, ship still.
pub fn still(s: &ShipMotion) -> ShipMotion {
    ShipMotion {
        z: s.z,
        phi: s.phi,
        psi: s.psi,
        ..ShipMotion::default()
    }
}

pub fn oracle(p: &crane::Params) -> Crane {
    Crane::free(p.m_t, p.m_p, p.h, p.l, p.x, p.g)
}

pub fn held_oracle(p: &crane_held::Params) -> Crane {
    Crane::held(p.m_t, p.m_p, p.h, p.l, p.x, p.g, p.y)
}

pub fn dv3(v: &Vector3<f64>) -> DVector<f64> {
    DVector::from_column_slice(v.as_slice())
}

pub fn dv2(v: &Vector2<f64>) -> DVector<f64> {
    DVector::from_column_slice(v.as_slice())
}

/// Positive parameters over a few decades around Table 1 (g too, so that a hard-wired
/// 9.81 cannot pass).
pub fn params() -> impl Strategy<Value = crane::Params> {
    (
        500.0..20000.0f64,
        500.0..50000.0f64,
        2.0..40.0f64,
        1.0..25.0f64,
        -20.0..20.0f64,
        1.0..25.0f64,
    )
        .prop_map(|(m_t, m_p, h, l, x, g)| crane::Params {
            m_t,
            m_p,
            h,
            l,
            x,
            g,
        })
}

pub fn held_params() -> impl Strategy<Value = crane_held::Params> {
    (params(), -20.0..20.0f64).prop_map(|(p, y)| crane_held::Params {
        m_t: p.m_t,
        m_p: p.m_p,
        h: p.h,
        l: p.l,
        x: p.x,
        g: p.g,
        y,
    })
}

/// Heave within 3 m, roll and pitch within 0.6 rad (beyond any sea state: the equations are
/// exact, and larger angles make every trigonometric term count), rates and accelerations
/// of matching size.
pub fn ship() -> impl Strategy<Value = ShipMotion> {
    (
        (-3.0..3.0f64, -2.0..2.0f64, -3.0..3.0f64),
        (-0.6..0.6f64, -0.5..0.5f64, -0.8..0.8f64),
        (-0.6..0.6f64, -0.5..0.5f64, -0.8..0.8f64),
    )
        .prop_map(
            |((z, z_d, z_dd), (phi, phi_d, phi_dd), (psi, psi_d, psi_dd))| ShipMotion {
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

/// `(q, q', q'')` of the free trolley: `|y| < 20 m`, `|theta|, |delta| < 80 deg`.
pub fn state3() -> impl Strategy<Value = (Vector3<f64>, Vector3<f64>, Vector3<f64>)> {
    (
        (-20.0..20.0f64, -DEG80..DEG80, -DEG80..DEG80),
        (-3.0..3.0f64, -2.0..2.0f64, -2.0..2.0f64),
        (-5.0..5.0f64, -5.0..5.0f64, -5.0..5.0f64),
    )
        .prop_map(|(q, qd, qdd)| {
            (
                Vector3::new(q.0, q.1, q.2),
                Vector3::new(qd.0, qd.1, qd.2),
                Vector3::new(qdd.0, qdd.1, qdd.2),
            )
        })
}

/// `(q, q', q'')` of the held trolley.
pub fn state2() -> impl Strategy<Value = (Vector2<f64>, Vector2<f64>, Vector2<f64>)> {
    state3().prop_map(|(q, qd, qdd)| {
        (
            Vector2::new(q[1], q[2]),
            Vector2::new(qd[1], qd[2]),
            Vector2::new(qdd[1], qdd[2]),
        )
    })
}

/// Trolley force within 200 kN.
pub fn inputs() -> impl Strategy<Value = crane::Inputs> {
    (-2e5..2e5f64).prop_map(|f_y| crane::Inputs { f_y })
}

/// A random case of the free-trolley model.
#[derive(Clone, Debug)]
pub struct Case {
    pub p: crane::Params,
    pub q: Vector3<f64>,
    pub q_d: Vector3<f64>,
    pub q_dd: Vector3<f64>,
    pub s: ShipMotion,
    pub u: crane::Inputs,
}

pub fn case() -> impl Strategy<Value = Case> {
    (params(), state3(), ship(), inputs()).prop_map(|(p, (q, q_d, q_dd), s, u)| Case {
        p,
        q,
        q_d,
        q_dd,
        s,
        u,
    })
}

impl Case {
    /// The generated `M q'' + c - f`.
    pub fn generated_residual(&self) -> Vector3<f64> {
        let (p, q, qd, s) = (&self.p, &self.q, &self.q_d, &self.s);
        crane::mass_matrix(p, q, s) * self.q_dd + crane::bias(p, q, qd, s)
            - crane::generalized_forces(&self.u)
    }

    /// The oracle's `d/dt dL/dq' - dL/dq - Q` (its own `Q`: the virtual work of `f_y`) and
    /// its per-row tolerance.
    pub fn oracle_residual(&self, oracle: &Crane) -> (DVector<f64>, DVector<f64>) {
        let (q, qd, qdd) = (dv3(&self.q), dv3(&self.q_d), dv3(&self.q_dd));
        let s = ship_state(&self.s);
        let f = oracle.generalized_forces(&q, &qd, &s, self.u.f_y);
        let r = oracle.euler_lagrange(&q, &qd, &qdd, &s) - &f;
        let tol = oracle.residual_tolerance(&q, &qd, &qdd, &s, &f);
        (r, tol)
    }
}

/// `max_i |a_i - b_i| / tol_i`: at most 1 when the two agree.
pub fn error_ratio(a: &DVector<f64>, b: &DVector<f64>, tol: &DVector<f64>) -> f64 {
    (0..a.len())
        .map(|i| (a[i] - b[i]).abs() / tol[i])
        .fold(0.0, f64::max)
}

// ---------------------------------------------------------------------------------------
// crane6: the ship in six motions, the rope hoisted, the sway damped.

use harbor_eom::crane6;
use harbor_tests::Hoist;

/// crane6's prescribed motion in the oracle's terms: the six motions and the hoist.
pub fn prescribed6(s: &crane6::Prescribed) -> Prescribed {
    Prescribed::hoisting(
        ShipState::default().with_channels([
            (s.x_s, s.x_s_d, s.x_s_dd),
            (s.y_s, s.y_s_d, s.y_s_dd),
            (s.z, s.z_d, s.z_dd),
            (s.phi, s.phi_d, s.phi_dd),
            (s.psi, s.psi_d, s.psi_dd),
            (s.chi, s.chi_d, s.chi_dd),
        ]),
        Hoist {
            l: s.l,
            l_d: s.l_d,
            l_dd: s.l_dd,
        },
    )
}

/// The oracle's prescribed motion in crane6's type (a hoist is required: crane6's rope
/// length is prescribed).
pub fn motion6(s: &Prescribed) -> crane6::Prescribed {
    let [x, y, z, phi, psi, chi] = s.ship.channels();
    let hoist = s.hoist.expect("crane6 prescribes the rope length");
    crane6::Prescribed {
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
        l: hoist.l,
        l_d: hoist.l_d,
        l_dd: hoist.l_dd,
    }
}

/// The oracle of crane6 with parameters `p`: the free trolley, damped by `b`, its rope
/// length given by the hoist of each [`Prescribed`] (the nominal length here only sets the
/// proportions of a single link: all of it).
pub fn oracle6(p: &crane6::Params) -> Crane {
    Crane::free(p.m_t, p.m_p, p.h, 1.0, p.x, p.g).with_damping(p.b)
}

/// crane6's parameters without `b`, as [`params`] draws them.
pub fn params6(b: f64) -> impl Strategy<Value = crane6::Params> {
    params().prop_map(move |p| crane6::Params {
        m_t: p.m_t,
        m_p: p.m_p,
        h: p.h,
        x: p.x,
        g: p.g,
        b,
    })
}

fn channel(x: f64, v: f64, a: f64) -> impl Strategy<Value = (f64, f64, f64)> {
    (-x..x, -v..v, -a..a)
}

/// Six motions and a hoist: surge and sway within 10 m, 2 m/s, 3 m/s^2; heave, roll and
/// pitch as [`ship`]; any heading, yaw rates and accelerations like roll's; the rope 1 to
/// 25 m long, paid out or hauled in at up to 2 m/s and 2 m/s^2.
pub fn prescribed6_strategy() -> impl Strategy<Value = crane6::Prescribed> {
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
        (1.0..25.0f64, -2.0..2.0f64, -2.0..2.0f64),
    )
        .prop_map(|((x, y, z), (phi, psi, chi), l)| {
            motion6(&Prescribed::hoisting(
                ShipState::default().with_channels([x, y, z, phi, psi, chi]),
                Hoist {
                    l: l.0,
                    l_d: l.1,
                    l_dd: l.2,
                },
            ))
        })
}

/// The same pose and rope length, nothing moving (the ship still, the hoist stopped).
pub fn still6(s: &crane6::Prescribed) -> crane6::Prescribed {
    crane6::Prescribed {
        x_s: s.x_s,
        y_s: s.y_s,
        z: s.z,
        phi: s.phi,
        psi: s.psi,
        chi: s.chi,
        l: s.l,
        ..crane6::Prescribed::default()
    }
}

/// `b = 2 zeta m_p l^2 sqrt(g / l)`: the damping that gives the small-angle pendulum of
/// length `l` the damping ratio `zeta`.
pub fn damping_for(zeta: f64, m_p: f64, l: f64, g: f64) -> f64 {
    2.0 * zeta * m_p * l * l * (g / l).sqrt()
}

/// A random case of crane6.
#[derive(Clone, Debug)]
pub struct Case6 {
    pub p: crane6::Params,
    pub q: Vector3<f64>,
    pub q_d: Vector3<f64>,
    pub q_dd: Vector3<f64>,
    pub s: crane6::Prescribed,
    pub u: crane6::Inputs,
}

/// Parameters as [`params`], the damping ratio of the sway 0 to 1 (`b` from
/// [`damping_for`] at the case's rope length), states as [`state3`], the prescribed motion
/// of [`prescribed6_strategy`], `f_y` within 200 kN.
pub fn case6() -> impl Strategy<Value = Case6> {
    (
        params6(0.0),
        0.0..1.0f64,
        state3(),
        prescribed6_strategy(),
        -2e5..2e5f64,
    )
        .prop_map(|(p, zeta, (q, q_d, q_dd), s, f_y)| Case6 {
            p: crane6::Params {
                b: damping_for(zeta, p.m_p, s.l, p.g),
                ..p
            },
            q,
            q_d,
            q_dd,
            s,
            u: crane6::Inputs { f_y },
        })
}

impl Case6 {
    /// The generated `M q'' + c - f`, f with the damping.
    pub fn generated_residual(&self) -> Vector3<f64> {
        let (p, q, qd, s) = (&self.p, &self.q, &self.q_d, &self.s);
        crane6::mass_matrix(p, q, s) * self.q_dd + crane6::bias(p, q, qd, s)
            - crane6::generalized_forces(p, qd, &self.u)
    }

    /// The oracle's `d/dt dL/dq' - dL/dq - Q` (its own `Q`: the virtual work of `f_y` and
    /// `-dD/dq'` of its own `D`) and the per-row tolerance.
    pub fn oracle_residual(&self, oracle: &Crane) -> (DVector<f64>, DVector<f64>) {
        self.oracle_residual_at(oracle, &prescribed6(&self.s))
    }

    /// [`Case6::oracle_residual`] with the oracle's prescribed motion given.
    pub fn oracle_residual_at(
        &self,
        oracle: &Crane,
        s: &Prescribed,
    ) -> (DVector<f64>, DVector<f64>) {
        let (q, qd, qdd) = (dv3(&self.q), dv3(&self.q_d), dv3(&self.q_dd));
        let f = oracle.generalized_forces(&q, &qd, s, self.u.f_y);
        let r = oracle.euler_lagrange(&q, &qd, &qdd, s) - &f;
        let tol = oracle.residual_tolerance(&q, &qd, &qdd, s, &f);
        (r, tol)
    }
}

// ---------------------------------------------------------------------------------------
// crane_gantry: crane6 with the gantry driven along the ship's x axis.

use harbor_eom::crane_gantry;
use nalgebra::Vector4;

/// crane_gantry's prescribed motion (the same channels as crane6's) in crane6's type.
pub fn as_six(s: &crane_gantry::Prescribed) -> crane6::Prescribed {
    crane6::Prescribed {
        x_s: s.x_s,
        x_s_d: s.x_s_d,
        x_s_dd: s.x_s_dd,
        y_s: s.y_s,
        y_s_d: s.y_s_d,
        y_s_dd: s.y_s_dd,
        z: s.z,
        z_d: s.z_d,
        z_dd: s.z_dd,
        phi: s.phi,
        phi_d: s.phi_d,
        phi_dd: s.phi_dd,
        psi: s.psi,
        psi_d: s.psi_d,
        psi_dd: s.psi_dd,
        chi: s.chi,
        chi_d: s.chi_d,
        chi_dd: s.chi_dd,
        l: s.l,
        l_d: s.l_d,
        l_dd: s.l_dd,
    }
}

/// crane6's prescribed motion in crane_gantry's type.
pub fn as_gantry(s: &crane6::Prescribed) -> crane_gantry::Prescribed {
    crane_gantry::Prescribed {
        x_s: s.x_s,
        x_s_d: s.x_s_d,
        x_s_dd: s.x_s_dd,
        y_s: s.y_s,
        y_s_d: s.y_s_d,
        y_s_dd: s.y_s_dd,
        z: s.z,
        z_d: s.z_d,
        z_dd: s.z_dd,
        phi: s.phi,
        phi_d: s.phi_d,
        phi_dd: s.phi_dd,
        psi: s.psi,
        psi_d: s.psi_d,
        psi_dd: s.psi_dd,
        chi: s.chi,
        chi_d: s.chi_d,
        chi_dd: s.chi_dd,
        l: s.l,
        l_d: s.l_d,
        l_dd: s.l_dd,
    }
}

/// The oracle of crane_gantry: crane6's with the gantry's coordinate and mass.
pub fn oracle_gantry(p: &crane_gantry::Params) -> Crane {
    Crane::free(p.m_t, p.m_p, p.h, 1.0, 0.0, p.g)
        .with_damping(p.b)
        .with_gantry(p.m_g)
}

pub fn dv4(v: &Vector4<f64>) -> DVector<f64> {
    DVector::from_column_slice(v.as_slice())
}

/// A random case of crane_gantry.
#[derive(Clone, Debug)]
pub struct CaseGantry {
    pub p: crane_gantry::Params,
    pub q: Vector4<f64>,
    pub q_d: Vector4<f64>,
    pub q_dd: Vector4<f64>,
    pub s: crane_gantry::Prescribed,
    pub u: crane_gantry::Inputs,
}

/// A crane6 case (its `x` the gantry's position, within 20 m) with the gantry moving at up
/// to 2 m/s and 5 m/s^2, its moving mass 0 to 100 t, and `f_x` within 200 kN.
pub fn case_gantry() -> impl Strategy<Value = CaseGantry> {
    (
        case6(),
        0.0..1e5f64,
        (-2.0..2.0f64, -5.0..5.0f64),
        -2e5..2e5f64,
    )
        .prop_map(|(c, m_g, (x_d, x_dd), f_x)| CaseGantry {
            p: crane_gantry::Params {
                m_g,
                m_t: c.p.m_t,
                m_p: c.p.m_p,
                h: c.p.h,
                g: c.p.g,
                b: c.p.b,
            },
            q: Vector4::new(c.p.x, c.q[0], c.q[1], c.q[2]),
            q_d: Vector4::new(x_d, c.q_d[0], c.q_d[1], c.q_d[2]),
            q_dd: Vector4::new(x_dd, c.q_dd[0], c.q_dd[1], c.q_dd[2]),
            s: as_gantry(&c.s),
            u: crane_gantry::Inputs { f_x, f_y: c.u.f_y },
        })
}

impl CaseGantry {
    /// The generated `M q'' + c - f`.
    pub fn generated_residual(&self) -> Vector4<f64> {
        let (p, q, qd, s) = (&self.p, &self.q, &self.q_d, &self.s);
        crane_gantry::mass_matrix(p, q, s) * self.q_dd + crane_gantry::bias(p, q, qd, s)
            - crane_gantry::generalized_forces(p, qd, &self.u)
    }

    /// The oracle's `d/dt dL/dq' - dL/dq - Q` (the virtual work of `f_x` and `f_y` and
    /// `-dD/dq'`) and the per-row tolerance.
    pub fn oracle_residual(&self, oracle: &Crane) -> (DVector<f64>, DVector<f64>) {
        let (q, qd, qdd) = (dv4(&self.q), dv4(&self.q_d), dv4(&self.q_dd));
        let s = prescribed6(&as_six(&self.s));
        let f = oracle.generalized_forces_xy(&q, &qd, &s, self.u.f_x, self.u.f_y);
        let r = oracle.euler_lagrange(&q, &qd, &qdd, &s) - &f;
        let tol = oracle.residual_tolerance(&q, &qd, &qdd, &s, &f);
        (r, tol)
    }
}
