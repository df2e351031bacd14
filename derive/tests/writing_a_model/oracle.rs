//! The emitted pendulum against an independent numerical Lagrangian: positions written by
//! hand, velocities, momenta and the Euler-Lagrange residual by central differences. Nothing
//! here uses the symbolic engine or the emitted expressions but through their results.

use cart_pendulum::pendulum::{self as m, Inputs, Params, Prescribed};
use nalgebra::Vector2;

// ANCHOR: oracle
/// The cart and the bob for (x, theta) on the deck at (z, psi), by hand.
fn positions(p: &Params, q: [f64; 2], z: f64, psi: f64) -> [[f64; 3]; 2] {
    let cart = [q[0] * psi.cos(), 0.0, z - q[0] * psi.sin()];
    let bob = [cart[0] + p.l * q[1].sin(), 0.0, cart[2] - p.l * q[1].cos()];
    [cart, bob]
}

/// df/dx at 0: central differences of steps h and h/2, Richardson-extrapolated (error h^4).
fn derivative(f: impl Fn(f64) -> f64, h: f64) -> f64 {
    let d = |h: f64| (f(h) - f(-h)) / (2.0 * h);
    (4.0 * d(h / 2.0) - d(h)) / 3.0
}

/// The state of the deck `t` seconds later along its quadratic path.
fn deck(s: &Prescribed, t: f64) -> (f64, f64, f64, f64) {
    let z = s.z + s.z_d * t + 0.5 * s.z_dd * t * t;
    let psi = s.psi + s.psi_d * t + 0.5 * s.psi_dd * t * t;
    (z, s.z_d + s.z_dd * t, psi, s.psi_d + s.psi_dd * t)
}

/// L = T - U, the velocities from the derivatives of the positions along every variable.
fn lagrangian(p: &Params, q: [f64; 2], qd: [f64; 2], z: f64, zd: f64, psi: f64, psid: f64) -> f64 {
    let along = |k: usize, e: f64| match k {
        0 => positions(p, [q[0] + e, q[1]], z, psi),
        1 => positions(p, [q[0], q[1] + e], z, psi),
        2 => positions(p, q, z + e, psi),
        _ => positions(p, q, z, psi + e),
    };
    let rates = [qd[0], qd[1], zd, psid];
    let mut v = [[0.0; 3]; 2];
    for (k, rate) in rates.iter().enumerate() {
        for (i, vi) in v.iter_mut().enumerate() {
            for (j, vij) in vi.iter_mut().enumerate() {
                *vij += rate * derivative(|e| along(k, e)[i][j], 1e-3);
            }
        }
    }
    let r = positions(p, q, z, psi);
    let sq = |v: [f64; 3]| v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    0.5 * p.m_c * sq(v[0]) + 0.5 * p.m * sq(v[1]) - p.g * (p.m_c * r[0][2] + p.m * r[1][2])
}

/// d/dt (dL/dq') - dL/dq - Q: zero on the equations of motion.
fn residual(p: &Params, q: [f64; 2], qd: [f64; 2], qdd: [f64; 2], s: &Prescribed, u: &Inputs) -> [f64; 2] {
    let momentum = |t: f64, i: usize| {
        let qt = [0, 1].map(|k| q[k] + qd[k] * t + 0.5 * qdd[k] * t * t);
        let vt = [0, 1].map(|k| qd[k] + qdd[k] * t);
        let (z, zd, psi, psid) = deck(s, t);
        // L is quadratic in the rates: a unit step gives the derivative exactly.
        let l = |dv: f64| {
            let mut v = vt;
            v[i] += dv;
            lagrangian(p, qt, v, z, zd, psi, psid)
        };
        (l(1.0) - l(-1.0)) / 2.0
    };
    let shifted = |i: usize, e: f64| {
        let mut qe = q;
        qe[i] += e;
        qe
    };
    [0, 1].map(|i| {
        let dp_dt = derivative(|t| momentum(t, i), 1e-2);
        let dl_dq = derivative(|e| lagrangian(p, shifted(i, e), qd, s.z, s.z_d, s.psi, s.psi_d), 1e-2);
        // The forces: the drive on x, friction and pivot damping, the gust at the bob by
        // virtual work (w times the horizontal displacement of the bob per unit of q_i).
        let gust = u.w * derivative(|e| positions(p, shifted(i, e), s.z, s.psi)[1][0], 1e-2);
        let force = [u.f - p.c * qd[0], -p.b * qd[1]][i] + gust;
        dp_dt - dl_dq - force
    })
}
// ANCHOR_END: oracle

/// A small generator of varied states (no dependency needed).
fn draw(seed: &mut u64) -> f64 {
    *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

// ANCHOR: test
#[test]
fn the_equations_are_the_lagrangians() {
    let p = Params::default();
    let mut seed = 7;
    let mut worst = 0.0f64;
    for _ in 0..200 {
        let mut r = || draw(&mut seed);
        let (q, qd, qdd) = ([r(), r()], [r(), r()], [r(), r()]);
        let s = Prescribed { z: r(), z_d: r(), z_dd: r(), psi: 0.2 * r(), psi_d: 0.2 * r(), psi_dd: 0.2 * r() };
        let u = Inputs { f: 100.0 * r(), w: 50.0 * r() };
        let (qv, qdv, qddv) = (Vector2::from(q), Vector2::from(qd), Vector2::from(qdd));
        let emitted = m::mass_matrix(&p, &qv, &s) * qddv + m::bias(&p, &qv, &qdv, &s)
            - m::generalized_forces(&p, &qv, &qdv, &s, &u);
        let oracle = residual(&p, q, qd, qdd, &s, &u);
        for i in 0..2 {
            worst = worst.max((emitted[i] - oracle[i]).abs());
        }
    }
    // The oracle's extrapolated differences are good to about 1e-8 N here.
    assert!(worst < 1e-6, "emitted and oracle differ by {worst:e}");
    println!("emitted against the oracle: worst difference {worst:e} N");
}
// ANCHOR_END: test
