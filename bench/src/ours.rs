//! Our generated code, `harbor_eom::crane`, on the benchmark's samples.

use harbor_eom::crane::Prescribed as ShipMotion;
use harbor_eom::crane::{self, Inputs, Params};
use nalgebra::{Matrix3, Vector3};

use crate::checks::Eval;
use crate::lin_peer::{JacOut, LinOut};
use crate::samples::Sample;

/// A sample in the types of the `harbor_eom` API, converted before timing.
#[derive(Clone, Copy, Debug)]
pub struct OurSample {
    pub p: Params,
    pub q: Vector3<f64>,
    pub q_d: Vector3<f64>,
    pub s: ShipMotion,
    pub u: Inputs,
}

impl From<&Sample> for OurSample {
    fn from(x: &Sample) -> Self {
        let [m_t, m_p, h, l, xg, g] = x.p;
        let [z, z_d, z_dd, phi, phi_d, phi_dd, psi, psi_d, psi_dd] = x.s;
        OurSample {
            p: Params {
                m_t,
                m_p,
                h,
                l,
                x: xg,
                g,
            },
            q: Vector3::from(x.q),
            q_d: Vector3::from(x.q_d),
            s: ShipMotion {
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
            u: Inputs { f_y: x.f_y },
        }
    }
}

/// M (row-major) and c from `mass_matrix` and `bias`.
pub fn eval(x: &OurSample) -> Eval {
    let m = crane::mass_matrix(&x.p, &x.q, &x.s);
    let c = crane::bias(&x.p, &x.q, &x.q_d, &x.s);
    to_eval(&m, &c)
}

/// M (row-major) and c from `mass_matrix_and_bias`.
pub fn eval_combined(x: &OurSample) -> Eval {
    let (m, c) = crane::mass_matrix_and_bias(&x.p, &x.q, &x.q_d, &x.s);
    to_eval(&m, &c)
}

fn to_eval(m: &Matrix3<f64>, c: &Vector3<f64>) -> Eval {
    let mut r = Eval::default();
    for i in 0..3 {
        for j in 0..3 {
            r.m[3 * i + j] = m[(i, j)];
        }
        r.c[i] = c[i];
    }
    r
}

/// `accelerations`, or None where it reports an error.
pub fn accelerations(x: &OurSample) -> Option<Vector3<f64>> {
    crane::accelerations(&x.p, &x.q, &x.q_d, &x.s, &x.u).ok()
}

/// `linearization` in the layout of the CasADi peer (column-major blocks), or None where
/// it reports an error.
pub fn linearization(x: &OurSample) -> Option<LinOut> {
    let l = crane::linearization(&x.p, &x.q, &x.q_d, &x.s, &x.u).ok()?;
    assert_eq!(l.coordinates, [0, 1, 2], "nothing is held");
    let mut o = LinOut::default();
    o.a.copy_from_slice(l.a.as_slice());
    o.b.copy_from_slice(l.b.as_slice());
    for (e, le) in o.e.iter_mut().zip(&l.e) {
        e.copy_from_slice(le.as_slice());
    }
    o.q_dd.copy_from_slice(l.q_dd.as_slice());
    Some(o)
}

/// `jacobians` in the layout of the CasADi peer (column-major blocks).
pub fn jacobians(x: &OurSample) -> JacOut {
    let j = crane::jacobians(&x.p, &x.q, &x.q_d, &x.s, &x.u);
    let mut o = JacOut::default();
    o.m.copy_from_slice(j.m.as_slice());
    o.c_minus_f.copy_from_slice(j.c_minus_f.as_slice());
    o.q.copy_from_slice(j.q.as_slice());
    o.q_d.copy_from_slice(j.q_d.as_slice());
    for k in 0..3 {
        o.s[k].copy_from_slice(j.s[k].as_slice());
        o.m_q[k].copy_from_slice(j.m_q[k].as_slice());
        o.m_s[k].copy_from_slice(j.m_s[k].as_slice());
    }
    o.u.copy_from_slice(j.u.as_slice());
    o
}
