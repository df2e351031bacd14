//! Input shapers and shaped references against the oscillator they are meant for:
//! x'' + 2 zeta w x' + w^2 x = w^2 r(t) (the load under a trolley at r, linearized), solved
//! analytically for steps and with a fine RK4 written here for smooth moves.

use harbor::control::{ControlError, Impulse, MinimumJerk, Profile, Shaped, Shaper, Trapezoid};
use proptest::prelude::*;
use std::f64::consts::PI;

/// The step response of the oscillator from rest (r jumps from 0 to 1 at t = 0).
fn step_response(w: f64, zeta: f64, t: f64) -> (f64, f64) {
    if t <= 0.0 {
        return (0.0, 0.0);
    }
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let s = zeta * w;
    let e = (-s * t).exp();
    let (sn, cs) = (wd * t).sin_cos();
    let x = 1.0 - e * (cs + s / wd * sn);
    let v = e * (s * cs + s * s / wd * sn + wd * sn - s * cs);
    (x, v)
}

/// Envelope of the oscillation about `x_final` at time t: sqrt(e^2 + ((e' + s e) / wd)^2).
fn envelope(w: f64, zeta: f64, x: f64, v: f64, x_final: f64) -> f64 {
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let e = x - x_final;
    e.hypot((v + zeta * w * e) / wd)
}

/// The residual envelope at `t_end` after a step convolved with `shaper`, by superposition.
fn shaped_step_residual(shaper: &Shaper, w: f64, zeta: f64, t_end: f64) -> f64 {
    let (mut x, mut v) = (0.0, 0.0);
    for p in shaper.impulses() {
        let (xi, vi) = step_response(w, zeta, t_end - p.time);
        x += p.amplitude * xi;
        v += p.amplitude * vi;
    }
    envelope(w, zeta, x, v, 1.0)
}

/// RK4 of the oscillator driven by a profile, from rest at its start; returns the envelope
/// of the residual at the end of the profile (and the largest |x - r| on the way).
fn rk4_residual(profile: &dyn Profile, w: f64, zeta: f64, h: f64) -> (f64, f64) {
    let t_end = profile.duration();
    let n = (t_end / h).ceil() as usize;
    let h = t_end / n as f64;
    let r = |t: f64| profile.sample(t).position;
    let f = |t: f64, x: f64, v: f64| (v, -2.0 * zeta * w * v + w * w * (r(t) - x));
    let (mut x, mut v) = (profile.sample(0.0).position, 0.0);
    let mut worst: f64 = 0.0;
    for k in 0..n {
        let t = k as f64 * h;
        let (k1x, k1v) = f(t, x, v);
        let (k2x, k2v) = f(t + 0.5 * h, x + 0.5 * h * k1x, v + 0.5 * h * k1v);
        let (k3x, k3v) = f(t + 0.5 * h, x + 0.5 * h * k2x, v + 0.5 * h * k2v);
        let (k4x, k4v) = f(t + h, x + h * k3x, v + h * k3v);
        x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        worst = worst.max((x - r(t + h)).abs());
    }
    (
        envelope(w, zeta, x, v, profile.sample(t_end).position),
        worst,
    )
}

#[test]
fn zv_and_zvd_closed_forms() {
    let w = 1.107;
    let zv = Shaper::zv(w, 0.0).unwrap();
    assert_eq!(zv.impulses().len(), 2);
    assert_eq!(
        zv.impulses()[0],
        Impulse {
            time: 0.0,
            amplitude: 0.5
        }
    );
    assert!((zv.impulses()[1].time - PI / w).abs() < 1e-15);
    assert_eq!(zv.impulses()[1].amplitude, 0.5);
    let zeta = 0.1;
    let k = (-zeta * PI / (1.0 - zeta * zeta).sqrt()).exp();
    let zv = Shaper::zv(w, zeta).unwrap();
    assert!((zv.impulses()[0].amplitude - 1.0 / (1.0 + k)).abs() < 1e-15);
    assert!((zv.impulses()[1].amplitude - k / (1.0 + k)).abs() < 1e-15);
    assert!((zv.duration() - PI / (w * (1.0f64 - zeta * zeta).sqrt())).abs() < 1e-14);
    // ZVD is ZV convolved with itself
    let zvd = Shaper::zvd(w, zeta).unwrap();
    let conv = zv.convolve(&zv);
    assert_eq!(conv.impulses().len(), 3);
    for (a, b) in conv.impulses().iter().zip(zvd.impulses()) {
        assert!((a.time - b.time).abs() < 1e-14 && (a.amplitude - b.amplitude).abs() < 1e-15);
    }
}

#[test]
fn no_residual_vibration_at_the_design_mode() {
    for &zeta in &[0.0, 0.02, 0.1, 0.5] {
        for &w in &[0.3, 1.107, 5.0] {
            for s in [Shaper::zv(w, zeta).unwrap(), Shaper::zvd(w, zeta).unwrap()] {
                let v = s.residual_vibration(w, zeta).unwrap();
                assert!(v < 1e-15, "formula: w {w} zeta {zeta}: {v:e}");
                let sim = shaped_step_residual(&s, w, zeta, s.duration() + 0.37);
                assert!(sim < 1e-14, "superposed step responses: {sim:e}");
            }
            // the unshaped step keeps all of it: envelope exp(-zeta w t) / sqrt(1 - zeta^2)
            let u = Shaper::unshaped();
            assert_eq!(u.residual_vibration(w, zeta).unwrap(), 1.0);
            let t = 3.0;
            let sim = shaped_step_residual(&u, w, zeta, t);
            let want = (-zeta * w * t).exp() / (1.0 - zeta * zeta).sqrt();
            assert!((sim - want).abs() < 1e-13, "{sim} vs {want}");
        }
    }
}

/// The insensitivity curves. Undamped ZV: V(r) = |cos(pi r / 2)|; ZVD: cos^2(pi r / 2), for
/// r = w_actual / w_design. At +-10 %: ZV 15.6 %, ZVD 2.45 %.
#[test]
fn insensitivity_curves() {
    let w = 1.107;
    let zv = Shaper::zv(w, 0.0).unwrap();
    let zvd = Shaper::zvd(w, 0.0).unwrap();
    for i in 0..=100 {
        let r = 0.5 + i as f64 * 0.01;
        let c = (PI * r / 2.0).cos();
        let v_zv = zv.residual_vibration(r * w, 0.0).unwrap();
        let v_zvd = zvd.residual_vibration(r * w, 0.0).unwrap();
        assert!((v_zv - c.abs()).abs() < 1e-12, "ZV at {r}");
        assert!((v_zvd - c * c).abs() < 1e-12, "ZVD at {r}");
        // and the oscillator itself agrees with the formula
        let sim = shaped_step_residual(&zv, r * w, 0.0, zv.duration() + 1.0);
        assert!(
            (sim - v_zv).abs() < 1e-12,
            "ZV simulated at {r}: {sim} vs {v_zv}"
        );
    }
    for r in [0.9, 1.1] {
        let v_zv = zv.residual_vibration(r * w, 0.0).unwrap();
        let v_zvd = zvd.residual_vibration(r * w, 0.0).unwrap();
        assert!((v_zv - 0.15643).abs() < 1e-5, "{v_zv}");
        assert!((v_zvd - 0.024472).abs() < 1e-6, "{v_zvd}");
    }
    // the 5 % band: ZV within +-3.2 %, ZVD within about +-14 %
    assert!(zv.residual_vibration(1.031 * w, 0.0).unwrap() < 0.05);
    assert!(zv.residual_vibration(1.033 * w, 0.0).unwrap() > 0.05);
    assert!(zvd.residual_vibration(1.143 * w, 0.0).unwrap() < 0.05);
    assert!(zvd.residual_vibration(1.146 * w, 0.0).unwrap() > 0.05);
    // with damping in the plant that the design ignored (zeta 0.05): still small
    let v = zv.residual_vibration(w, 0.05).unwrap();
    assert!(v < 0.1, "{v}");
}

/// The brief's case: the trolley moves 10 m in 20 s, the load hangs on 8 m of rope
/// (w = sqrt(9.81 / 8) = 1.107 rad/s, period 5.68 s).
#[test]
fn trolley_move_of_10_m_in_20_s() {
    let w = (9.81f64 / 8.0).sqrt();
    let zv = Shaper::zv(w, 0.0).unwrap();
    let zvd = Shaper::zvd(w, 0.0).unwrap();
    // bases chosen to finish by 20 s
    let trap = Trapezoid::new(0.0, 10.0, 20.0, 2.0).unwrap();
    let (unshaped, swing_unshaped) = rk4_residual(&trap, w, 0.0, 1e-3);
    let zv_move = Shaped::new(
        Trapezoid::new(0.0, 10.0, 20.0 - zv.duration(), 2.0).unwrap(),
        zv.clone(),
    );
    let (shaped, swing_shaped) = rk4_residual(&zv_move, w, 0.0, 1e-3);
    let zvd_move = Shaped::new(
        Trapezoid::new(0.0, 10.0, 20.0 - zvd.duration(), 2.0).unwrap(),
        zvd.clone(),
    );
    let (shaped_zvd, _) = rk4_residual(&zvd_move, w, 0.0, 1e-3);
    println!(
        "10 m in 20 s, 2 s ramps, l = 8 m: residual load swing unshaped {unshaped:.4} m \
         (largest {swing_unshaped:.4} m on the way), ZV {shaped:.2e} m (largest {swing_shaped:.4} m), ZVD {shaped_zvd:.2e} m"
    );
    assert!(unshaped > 0.1, "{unshaped}");
    assert!(
        shaped < 1e-6 && shaped_zvd < 1e-6,
        "{shaped:e} {shaped_zvd:e}"
    );
    assert!((zv_move.duration() - 20.0).abs() < 1e-12);
    let end = zv_move.sample(20.0);
    assert!((end.position - 10.0).abs() < 1e-12 && end.velocity.abs() < 1e-12);

    // with the rope 10 % longer or shorter than designed for, the residual is the unshaped
    // base's times V(r), exactly so for a linear plant
    for l in [8.0 * 1.21, 8.0 / 1.21] {
        let wa = (9.81f64 / l).sqrt();
        let (base, _) = rk4_residual(&zv_move.base, wa, 0.0, 1e-3);
        let (res, _) = rk4_residual(&zv_move, wa, 0.0, 1e-3);
        let v = zv.residual_vibration(wa, 0.0).unwrap();
        assert!(
            (res - v * base).abs() < 1e-6 * base.max(1e-3),
            "l {l}: {res} vs {v} x {base}"
        );
    }
}

#[test]
fn damped_plant_shaped_residual_matches_the_formula() {
    let (w, zeta) = (2.0, 0.08);
    let zv = Shaper::zv(w, zeta).unwrap();
    let base = MinimumJerk::new(1.0, -3.0, 2.5).unwrap();
    let shaped = Shaped::new(base, zv.clone());
    for r in [0.8, 1.0, 1.25] {
        let (b, _) = rk4_residual(&base, r * w, zeta, 1e-4);
        let (s, _) = rk4_residual(&shaped, r * w, zeta, 1e-4);
        // each measured when it ends (the shaped move zv.duration() later): V includes the
        // decay over the shaper's duration
        let v = zv.residual_vibration(r * w, zeta).unwrap();
        assert!(
            (s - v * b).abs() < 1e-8 + 1e-6 * b,
            "r {r}: {s} vs {}",
            v * b
        );
    }
}

fn fd_check(p: &dyn Profile, t: f64) -> (f64, f64) {
    let h = 1e-6;
    let (a, b) = (p.sample(t - h), p.sample(t + h));
    let s = p.sample(t);
    (
        ((b.position - a.position) / (2.0 * h) - s.velocity).abs(),
        ((b.velocity - a.velocity) / (2.0 * h) - s.acceleration).abs(),
    )
}

proptest! {
    #[test]
    fn profiles_are_consistent(
        start in -20.0f64..20.0, dist in -30.0f64..30.0, dur in 1.0f64..60.0,
        frac in 0.05f64..0.5, w in 0.2f64..5.0, zeta in 0.0f64..0.3, t in 0.0f64..1.0,
    ) {
        let trap = Trapezoid::new(start, dist, dur, frac * dur).unwrap();
        let mj = MinimumJerk::new(start, dist, dur).unwrap();
        let shaped = Shaped::new(trap, Shaper::zvd(w, zeta).unwrap());
        for p in [&trap as &dyn Profile, &mj, &shaped] {
            let before = p.sample(-1.0);
            let after = p.sample(p.duration() + 1.0);
            prop_assert!((before.position - start).abs() <= 1e-15 * start.abs());
            prop_assert!(before.velocity == 0.0 && before.acceleration == 0.0);
            prop_assert!((after.position - (start + dist)).abs() < 1e-12 * (1.0 + dist.abs() + start.abs()));
            prop_assert!(after.velocity.abs() < 1e-12 && after.acceleration == 0.0);
            let tt = t * p.duration();
            let (ev, _) = fd_check(p, tt);
            let scale = dist.abs() / dur;
            prop_assert!(ev < 1e-5 * (1.0 + scale), "velocity at {tt}: {ev}");
        }
        // the acceleration of the trapezoid jumps at the ramp ends; the quintic's is smooth
        let (_, ea) = fd_check(&mj, t * dur);
        prop_assert!(ea < 1e-4 * (1.0 + dist.abs() / (dur * dur)), "acceleration: {ea}");
        prop_assert!((trap.speed() - dist / (dur - frac * dur)).abs() < 1e-12 * (1.0 + dist.abs()));
    }
}

#[test]
fn bad_parameters_are_named() {
    for (w, z) in [
        (0.0, 0.0),
        (-1.0, 0.0),
        (f64::NAN, 0.0),
        (1.0, 1.0),
        (1.0, -0.1),
        (1.0, f64::NAN),
    ] {
        assert!(
            matches!(Shaper::zv(w, z), Err(ControlError::BadParameter { .. })),
            "{w} {z}"
        );
        assert!(matches!(
            Shaper::zvd(w, z),
            Err(ControlError::BadParameter { .. })
        ));
    }
    assert!(Trapezoid::new(0.0, 10.0, 20.0, 10.5).is_err());
    assert!(Trapezoid::new(0.0, 10.0, 20.0, 0.0).is_err());
    assert!(Trapezoid::new(0.0, 10.0, 0.0, 1.0).is_err());
    assert!(Trapezoid::new(0.0, f64::NAN, 20.0, 1.0).is_err());
    assert!(MinimumJerk::new(f64::INFINITY, 1.0, 1.0).is_err());
    assert!(Shaper::from_impulses(vec![]).is_err());
    let bad_sum = vec![
        Impulse {
            time: 0.0,
            amplitude: 0.5,
        },
        Impulse {
            time: 1.0,
            amplitude: 0.6,
        },
    ];
    match Shaper::from_impulses(bad_sum) {
        Err(ControlError::BadParameter { what, .. }) => assert!(what.contains("sum")),
        other => panic!("{other:?}"),
    }
    let unordered = vec![
        Impulse {
            time: 0.0,
            amplitude: 0.5,
        },
        Impulse {
            time: 0.0,
            amplitude: 0.5,
        },
    ];
    assert!(Shaper::from_impulses(unordered).is_err());
    let ok = Shaper::from_impulses(vec![
        Impulse {
            time: 0.0,
            amplitude: 0.25,
        },
        Impulse {
            time: 2.0,
            amplitude: 0.75,
        },
    ])
    .unwrap();
    assert_eq!(ok.duration(), 2.0);
}
