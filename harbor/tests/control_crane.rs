//! The control module on the crane's own equations (`harbor_eom::crane`, the free trolley):
//! a linearization by central differences about the still, level ship, the LQR on it, and
//! the nonlinear model integrated (by the simulator's RK4) under the LQR controller.

use harbor::control::{
    AxisMove, ControlError, Controller, DriveLimits, InputLimit, Lqr, LqrWeights, Prescribed,
    Profile, Shaped, Shaper, ShipFeedforward, Trapezoid, lqr,
};
use harbor::sim::ode::{Method, OdeSystem, integrate};
use harbor_eom::crane;
use harbor_eom::crane::Prescribed as ShipMotion;
use nalgebra::{DMatrix, Vector3};
use std::sync::Arc;

const NAMES: [&str; 6] = ["y", "theta", "delta", "y'", "theta'", "delta'"];

fn ship_of(w: &[f64; 9]) -> ShipMotion {
    // w = (z, phi, psi, z', phi', psi', z'', phi'', psi'')
    ShipMotion {
        z: w[0],
        phi: w[1],
        psi: w[2],
        z_d: w[3],
        phi_d: w[4],
        psi_d: w[5],
        z_dd: w[6],
        phi_dd: w[7],
        psi_dd: w[8],
    }
}

/// x' = f(x, u, w) of the crane.
fn rhs(p: &crane::Params, x: &[f64; 6], f_y: f64, w: &[f64; 9]) -> [f64; 6] {
    let q = Vector3::new(x[0], x[1], x[2]);
    let qd = Vector3::new(x[3], x[4], x[5]);
    let a = crane::accelerations(p, &q, &qd, &ship_of(w), &crane::Inputs { f_y }).unwrap();
    [x[3], x[4], x[5], a[0], a[1], a[2]]
}

/// A, B, E by central differences about x = 0, u = 0, w = 0 (steps scaled to each variable).
fn linearize(p: &crane::Params) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let x0 = [0.0; 6];
    let w0 = [0.0; 9];
    let mut a = DMatrix::zeros(6, 6);
    for j in 0..6 {
        let h = 1e-6;
        let (mut xp, mut xm) = (x0, x0);
        xp[j] += h;
        xm[j] -= h;
        let (fp, fm) = (rhs(p, &xp, 0.0, &w0), rhs(p, &xm, 0.0, &w0));
        for i in 0..6 {
            a[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    let mut b = DMatrix::zeros(6, 1);
    let hf = 1.0; // N: the right-hand side is affine in f_y
    let (fp, fm) = (rhs(p, &x0, hf, &w0), rhs(p, &x0, -hf, &w0));
    for i in 0..6 {
        b[(i, 0)] = (fp[i] - fm[i]) / (2.0 * hf);
    }
    let mut e = DMatrix::zeros(6, 9);
    for j in 0..9 {
        let h = 1e-6;
        let (mut wp, mut wm) = (w0, w0);
        wp[j] += h;
        wm[j] -= h;
        let (fp, fm) = (rhs(p, &x0, 0.0, &wp), rhs(p, &x0, 0.0, &wm));
        for i in 0..6 {
            e[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    (a, b, e)
}

/// The trolley-and-sway subsystem (y, theta, y', theta') of a full-state matrix.
fn sub(m: &DMatrix<f64>, rows: bool, cols: bool) -> DMatrix<f64> {
    let idx = [0usize, 1, 3, 4];
    let r: Vec<usize> = if rows {
        idx.to_vec()
    } else {
        (0..m.nrows()).collect()
    };
    let c: Vec<usize> = if cols {
        idx.to_vec()
    } else {
        (0..m.ncols()).collect()
    };
    DMatrix::from_fn(r.len(), c.len(), |i, j| m[(r[i], c[j])])
}

fn weights4() -> LqrWeights {
    LqrWeights::bryson(
        &[("y", 0.05), ("theta", 1.0), ("y'", 0.5), ("theta'", 0.05)],
        &[("f_y", 4e4)],
    )
    .unwrap()
}

#[test]
fn the_trolley_cannot_reach_the_second_swing() {
    let p = crane::Params::default();
    let (a, b, _) = linearize(&p);
    let w = LqrWeights::bryson(&NAMES.map(|n| (n, 1.0)), &[("f_y", 4e4)]).unwrap();
    match lqr(&a, &b, &w) {
        Err(ControlError::NotStabilizable { eigenvalue, state }) => {
            // delta swings in the ship's x-z plane at sqrt(g / l)
            let wd = (p.g / p.l).sqrt();
            assert!((eigenvalue.im.abs() - wd).abs() < 1e-6, "{eigenvalue}");
            let name = state.name.unwrap();
            assert!(name.starts_with("delta"), "{name}");
        }
        other => panic!("{other:?}"),
    }
    // on (y, theta) alone the design exists
    let d = lqr(&sub(&a, true, true), &sub(&b, true, false), &weights4()).unwrap();
    assert!(d.relative_residual < 1e-12);
}

struct ClosedLoop<'a> {
    p: crane::Params,
    ctrl: &'a mut dyn Controller,
    ship: &'a dyn Fn(f64) -> [f64; 9],
    u_max: f64,
}

impl OdeSystem for ClosedLoop<'_> {
    type Error = String;
    fn dimension(&self) -> usize {
        6
    }
    fn derivative(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), String> {
        let w = (self.ship)(t);
        let p = Prescribed {
            s: &w[0..3],
            s_d: &w[3..6],
            s_dd: &w[6..9],
        };
        let mut u = [0.0];
        self.ctrl
            .evaluate(t, x, Some(&p), &mut u)
            .map_err(|e| e.to_string())?;
        self.u_max = self.u_max.max(u[0].abs());
        let x: &[f64; 6] = x.try_into().map_err(|_| "six states".to_string())?;
        dx.copy_from_slice(&rhs(&self.p, x, u[0], &w));
        Ok(())
    }
}

/// Runs the nonlinear crane for `t_end` s; returns the largest |theta| after `t_move` and
/// the final state.
fn run(
    ctrl: &mut dyn Controller,
    ship: &dyn Fn(f64) -> [f64; 9],
    t_end: f64,
    t_move: f64,
) -> (f64, [f64; 6], f64, f64) {
    let mut sys = ClosedLoop {
        p: crane::Params::default(),
        ctrl,
        ship,
        u_max: 0.0,
    };
    let mut late = 0.0f64;
    let mut sum2 = 0.0;
    let mut count = 0usize;
    let mut last = [0.0; 6];
    let n = (t_end / 0.01).round() as usize;
    integrate(
        &mut sys,
        0.0,
        &[0.0; 6],
        0.01,
        n,
        Method::Rk4 { step: 0.005 },
        |_, _, t, x| {
            if t >= t_move {
                late = late.max(x[1].abs());
                sum2 += x[1] * x[1];
                count += 1;
            }
            last.copy_from_slice(x);
            Ok(())
        },
    )
    .unwrap();
    (late, last, sys.u_max, (sum2 / count.max(1) as f64).sqrt())
}

/// A trolley move of 10 m in 20 s on the nonlinear crane: the LQR of the linearization with
/// the reference ZV-shaped on its closed-loop sway mode leaves far less sway than the plain
/// trapezoid, within a 38 kN force limit.
#[test]
fn shaped_trolley_move_on_the_nonlinear_crane() {
    let p = crane::Params::default();
    let (a, b, _) = linearize(&p);
    let d = lqr(&sub(&a, true, true), &sub(&b, true, false), &weights4()).unwrap();
    // the gain on the full state: zero on delta and delta'
    let k = DMatrix::from_row_slice(
        1,
        6,
        &[d.k[(0, 0)], d.k[(0, 1)], 0.0, d.k[(0, 2)], d.k[(0, 3)], 0.0],
    );
    let sway = *d.modes.iter().find(|m| m.eigenvalue.im > 0.0).unwrap();
    let zv = Shaper::zv(sway.natural_frequency, sway.damping_ratio).unwrap();
    let f_max = 0.15 * p.g * (p.m_t + p.m_p);
    let limits = DriveLimits {
        inputs: vec![InputLimit::force_and_travel("f_y", f_max, 0, -1.0, 11.0)],
    };
    let still = |_: f64| [0.0; 9];
    let go = |profile: Arc<dyn Profile>| {
        let mv = AxisMove::new(vec![0.0; 6], 1, 0, profile)
            .unwrap()
            .with_force_feedforward(0, p.m_t + p.m_p)
            .unwrap();
        let mut c = Lqr::new(k.clone(), limits.clone())
            .unwrap()
            .with_reference(Arc::new(mv))
            .unwrap();
        run(&mut c, &still, 40.0, 20.0)
    };
    let plain = go(Arc::new(Trapezoid::new(0.0, 10.0, 20.0, 3.0).unwrap()));
    let shaped = go(Arc::new(Shaped::new(
        Trapezoid::new(0.0, 10.0, 20.0 - zv.duration(), 3.0).unwrap(),
        zv,
    )));
    println!(
        "nonlinear crane, 10 m in 20 s, closed-loop sway mode {:.3} rad/s zeta {:.3}: \
         plain: sway after 20 s <= {:.2e} rad, |f| <= {:.0} N, y(40) = {:.4} m; \
         ZV: sway <= {:.2e} rad, |f| <= {:.0} N, y(40) = {:.4} m",
        sway.natural_frequency,
        sway.damping_ratio,
        plain.0,
        plain.2,
        plain.1[0],
        shaped.0,
        shaped.2,
        shaped.1[0]
    );
    for r in [&plain, &shaped] {
        assert!(r.2 <= f_max);
        assert!((r.1[0] - 10.0).abs() < 1e-2, "y(40) = {}", r.1[0]);
        assert!(
            r.1[2].abs() < 1e-12,
            "delta stays at rest with the ship still"
        );
    }
    assert!(shaped.0 < 0.05 * plain.0, "{:e} vs {:e}", shaped.0, plain.0);
}

/// Beam-sea roll on the held position (y_ref = 0): the static-cancellation feedforward of
/// the linearization's roll terms, on top of the LQR. Reports the RMS sway with and without;
/// asserts only that the run stays bounded and within the limit (the one input cannot cancel
/// the roll's excitation of both y and theta; see docs/control.md).
#[test]
fn roll_feedforward_on_the_nonlinear_crane() {
    let p = crane::Params::default();
    let (a, b, e) = linearize(&p);
    let d = lqr(&sub(&a, true, true), &sub(&b, true, false), &weights4()).unwrap();
    let k = DMatrix::from_row_slice(
        1,
        6,
        &[d.k[(0, 0)], d.k[(0, 1)], 0.0, d.k[(0, 2)], d.k[(0, 3)], 0.0],
    );
    let f_max = 0.15 * p.g * (p.m_t + p.m_p);
    let limits = DriveLimits {
        inputs: vec![InputLimit::force("f_y", f_max)],
    };
    // roll 1 deg at 8 s period
    let (amp, om) = (1f64.to_radians(), 2.0 * std::f64::consts::PI / 8.0);
    let roll = move |t: f64| {
        let (s, c) = (om * t).sin_cos();
        [
            0.0,
            amp * s,
            0.0,
            0.0,
            amp * om * c,
            0.0,
            0.0,
            -amp * om * om * s,
            0.0,
        ]
    };
    let ff = ShipFeedforward::static_cancellation(&b, &e).unwrap();
    let mut with_ff = Lqr::new(k.clone(), limits.clone())
        .unwrap()
        .with_ship_feedforward(ff)
        .unwrap();
    let mut without = Lqr::new(k, limits).unwrap();
    let r_ff = run(&mut with_ff, &roll, 120.0, 40.0);
    let r_no = run(&mut without, &roll, 120.0, 40.0);
    println!(
        "roll 1 deg at 8 s: RMS theta after 40 s {:.3e} rad without feedforward, {:.3e} rad with; \
         |f| <= {:.0} / {:.0} N",
        r_no.3, r_ff.3, r_no.2, r_ff.2
    );
    for r in [&r_ff, &r_no] {
        assert!(r.0 < 0.1 && r.2 <= f_max);
    }
}

/// theta is measured from the inertial vertical (eq. 7 adds the rope in the inertial frame):
/// with the ship rolled and the trolley held by the force that cancels the slope, the load
/// hangs at theta = 0. (So the sway the controller regulates needs no correction for roll.)
#[test]
fn the_load_hangs_at_theta_zero_on_a_rolled_ship() {
    let p = crane::Params::default();
    for phi in [0.01, -0.03, 0.1] {
        let w = [0.0, phi, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        // at theta = 0 and rest, the force m g sin(phi) (sign from the model) holds the
        // trolley: find it from the affine dependence on f_y, then check theta'' = 0 too
        let a0 = rhs(&p, &[0.0; 6], 0.0, &w);
        let df = 1e4; // N: a secant over a step that moves y'' by O(1)
        let a1 = rhs(&p, &[0.0; 6], df, &w);
        let f = -a0[3] * df / (a1[3] - a0[3]);
        let a = rhs(&p, &[0.0; 6], f, &w);
        assert!(
            a[3].abs() < 1e-12 && a[4].abs() < 1e-12 && a[5].abs() < 1e-12,
            "{a:?}"
        );
        let mg = (p.m_t + p.m_p) * p.g;
        assert!(
            (f.abs() - mg * phi.abs().sin()).abs() < 1e-9 * mg,
            "f {f} vs {}",
            mg * phi.sin()
        );
    }
}
