//! The controllers: Off, PD (today's trolley law), LQR with references and the ship-motion
//! feedforward, the drive limits, and closed loops on linear models integrated here by RK4.

use harbor::control::{
    AxisMove, ControlError, Controller, DriveLimits, InputLimit, Lqr, LqrWeights, Off, Pd, PdTerm,
    Prescribed, Profile, Setpoint, Shaped, Shaper, ShipFeedforward, Trapezoid, lqr,
};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use std::sync::Arc;

fn cart_pendulum() -> (DMatrix<f64>, DMatrix<f64>) {
    let (mt, mp, l, g) = (6000.0, 20000.0, 8.0, 9.81);
    let a = DMatrix::from_row_slice(
        4,
        4,
        &[
            0.0,
            0.0,
            1.0,
            0.0, //
            0.0,
            0.0,
            0.0,
            1.0, //
            0.0,
            mp * g / mt,
            0.0,
            0.0, //
            0.0,
            -(mt + mp) * g / (mt * l),
            0.0,
            0.0,
        ],
    );
    let b = DMatrix::from_row_slice(4, 1, &[0.0, 0.0, 1.0 / mt, -1.0 / (mt * l)]);
    (a, b)
}

/// RK4 of x' = A x + B u(t, x) + d(t) with a controller; calls `watch(t, x, u)` every step.
#[allow(clippy::too_many_arguments)]
fn simulate(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    ctrl: &mut dyn Controller,
    ship: &dyn Fn(f64) -> [f64; 3],
    e: Option<&DMatrix<f64>>,
    x0: &[f64],
    t_end: f64,
    h: f64,
    mut watch: impl FnMut(f64, &DVector<f64>, &[f64]),
) -> DVector<f64> {
    let m = b.ncols();
    let mut u = vec![0.0; m];
    let mut rhs = |t: f64, x: &DVector<f64>, u: &mut Vec<f64>| -> DVector<f64> {
        let w = ship(t);
        let (s, sd, sdd) = ([w[0]], [w[1]], [w[2]]);
        let p = Prescribed {
            s: &s,
            s_d: &sd,
            s_dd: &sdd,
        };
        ctrl.evaluate(t, x.as_slice(), Some(&p), u).unwrap();
        let mut dx = a * x + b * DVector::from_column_slice(u);
        if let Some(e) = e {
            dx += e * DVector::from_column_slice(&w);
        }
        dx
    };
    let n = (t_end / h).round() as usize;
    let mut x = DVector::from_column_slice(x0);
    for k in 0..n {
        let t = k as f64 * h;
        let k1 = rhs(t, &x, &mut u);
        watch(t, &x, &u);
        let k2 = rhs(t + 0.5 * h, &(&x + &k1 * (0.5 * h)), &mut u);
        let k3 = rhs(t + 0.5 * h, &(&x + &k2 * (0.5 * h)), &mut u);
        let k4 = rhs(t + h, &(&x + &k3 * h), &mut u);
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    }
    x
}

#[test]
fn off_gives_zeros_and_checks_its_arguments() {
    let mut c = Off {
        inputs: 2,
        states: 6,
    };
    let mut u = [1.0, 2.0];
    c.evaluate(0.0, &[0.1; 6], None, &mut u).unwrap();
    assert_eq!(u, [0.0, 0.0]);
    assert!(matches!(
        c.evaluate(0.0, &[0.1; 4], None, &mut u),
        Err(ControlError::Dimension { .. })
    ));
    let mut x = [0.0; 6];
    x[4] = f64::NAN;
    match c.evaluate(0.0, &x, None, &mut u) {
        Err(ControlError::NonFinite { row: 4, .. }) => {}
        other => panic!("{other:?}"),
    }
}

proptest! {
    #[test]
    fn pd_is_the_trolley_law(
        x in proptest::collection::vec(-5.0f64..5.0, 6),
        kp in 0.0f64..1e5, kd in 0.0f64..1e5, set in -10.0f64..10.0,
    ) {
        let mut pd = Pd::new(
            3,
            vec![PdTerm { input: 0, coordinate: 0, kp, kd, set_point: set }],
            DriveLimits::unlimited(&["f_y"]),
        ).unwrap();
        let mut u = [0.0];
        pd.evaluate(1.0, &x, None, &mut u).unwrap();
        let want = -kp * (x[0] - set) - kd * x[3];
        prop_assert!((u[0] - want).abs() <= 1e-12 * want.abs().max(1.0));
    }
}

#[test]
fn pd_sums_terms_per_input_and_applies_limits() {
    // two inputs on a model with q = (x, y, theta): input 0 on x and theta, input 1 on y
    let terms = vec![
        PdTerm {
            input: 0,
            coordinate: 0,
            kp: 10.0,
            kd: 1.0,
            set_point: 1.0,
        },
        PdTerm {
            input: 0,
            coordinate: 2,
            kp: -100.0,
            kd: 0.0,
            set_point: 0.0,
        },
        PdTerm {
            input: 1,
            coordinate: 1,
            kp: 5.0,
            kd: 2.0,
            set_point: -1.0,
        },
    ];
    let limits = DriveLimits {
        inputs: vec![InputLimit::force("f_x", 3.0), InputLimit::unlimited("f_y")],
    };
    let mut pd = Pd::new(3, terms.clone(), limits).unwrap();
    let x = [0.5, 0.0, 0.01, 0.2, 0.3, 0.0];
    let mut u = [0.0, 0.0];
    pd.evaluate(0.0, &x, None, &mut u).unwrap();
    // -10 (0.5 - 1) - 0.2 + 100 * 0.01 = 5.8 -> clipped to 3
    assert_eq!(u[0], 3.0);
    assert!((u[1] - (-5.0 * 1.0 - 2.0 * 0.3)).abs() < 1e-14);
    // a term on a coordinate that does not exist is an error, not a panic
    let bad = vec![PdTerm {
        input: 0,
        coordinate: 3,
        kp: 1.0,
        kd: 0.0,
        set_point: 0.0,
    }];
    assert!(matches!(
        Pd::new(3, bad, DriveLimits::unlimited(&["f"])),
        Err(ControlError::Dimension { .. })
    ));
    let nan = vec![PdTerm {
        input: 0,
        coordinate: 0,
        kp: f64::NAN,
        kd: 0.0,
        set_point: 0.0,
    }];
    assert!(Pd::new(3, nan, DriveLimits::unlimited(&["f"])).is_err());
}

#[test]
fn drive_limit_rule() {
    let limits = DriveLimits {
        inputs: vec![InputLimit::force_and_travel("f_y", 4e4, 0, -10.0, 10.0)],
    };
    limits.check(1, 3).unwrap();
    let case = |y: f64, u0: f64| {
        let mut u = [u0];
        let changed = limits.apply(&[y, 0.0, 0.0], &mut u);
        (u[0], changed)
    };
    assert_eq!(case(0.0, 1e4), (1e4, false)); // inside: untouched
    assert_eq!(case(0.0, 1e5), (4e4, true)); // saturated
    assert_eq!(case(0.0, -1e5), (-4e4, true));
    assert_eq!(case(10.0, 1e4), (0.0, true)); // at the upper end: no pushing out
    assert_eq!(case(12.0, 1e5), (0.0, true));
    assert_eq!(case(12.0, -1e5), (-4e4, true)); // pushing back in is allowed, saturated
    assert_eq!(case(-10.5, -1.0), (0.0, true));
    assert_eq!(case(-10.5, 2.0), (2.0, false));
    // bad limits are named
    for bad in [
        DriveLimits {
            inputs: vec![InputLimit::force("f_y", 0.0)],
        },
        DriveLimits {
            inputs: vec![InputLimit::force("f_y", f64::NAN)],
        },
        DriveLimits {
            inputs: vec![InputLimit::force_and_travel("f_y", 1.0, 0, 5.0, -5.0)],
        },
        DriveLimits {
            inputs: vec![InputLimit::force_and_travel("f_y", 1.0, 7, -5.0, 5.0)],
        },
    ] {
        let e = bad.check(1, 3).unwrap_err();
        assert!(e.to_string().contains("f_y"), "{e}");
    }
    assert!(DriveLimits::unlimited(&["a", "b"]).check(1, 3).is_err());
}

#[test]
fn lqr_law_by_hand() {
    let k = DMatrix::from_row_slice(1, 4, &[2.0, -3.0, 0.5, 7.0]);
    let reference = Setpoint {
        x: vec![1.0, 0.0, 0.0, 0.0],
        u: vec![10.0],
    };
    let mut c = Lqr::new(k, DriveLimits::unlimited(&["f_y"]))
        .unwrap()
        .with_reference(Arc::new(reference))
        .unwrap();
    let x = [1.5, 0.1, -0.2, 0.01];
    let mut u = [0.0];
    c.evaluate(0.0, &x, None, &mut u).unwrap();
    let want = 10.0 - (2.0 * 0.5 - 3.0 * 0.1 + 0.5 * -0.2 + 7.0 * 0.01);
    assert!((u[0] - want).abs() < 1e-14);
    // a wrong reference size is refused when built, not when run
    let wrong = Setpoint {
        x: vec![0.0; 6],
        u: vec![0.0],
    };
    let k = DMatrix::from_row_slice(1, 4, &[2.0, -3.0, 0.5, 7.0]);
    assert!(
        Lqr::new(k, DriveLimits::unlimited(&["f_y"]))
            .unwrap()
            .with_reference(Arc::new(wrong))
            .is_err()
    );
}

#[test]
fn axis_move_reference_with_force_feedforward() {
    let profile = Arc::new(Trapezoid::new(0.0, 10.0, 20.0, 2.0).unwrap());
    let mv = AxisMove::new(vec![0.0; 6], 1, 0, profile.clone())
        .unwrap()
        .with_force_feedforward(0, 26000.0)
        .unwrap();
    let k = DMatrix::from_row_slice(1, 6, &[1e4, 0.0, 0.0, 2e4, 0.0, 0.0]);
    let mut c = Lqr::new(k, DriveLimits::unlimited(&["f_y"]))
        .unwrap()
        .with_reference(Arc::new(mv))
        .unwrap();
    for t in [0.5, 5.0, 19.0] {
        let r = profile.sample(t);
        // on the reference, the feedback is zero and u is the feedforward
        let x = [r.position, 0.0, 0.0, r.velocity, 0.0, 0.0];
        let mut u = [0.0];
        c.evaluate(t, &x, None, &mut u).unwrap();
        assert!(
            (u[0] - 26000.0 * r.acceleration).abs() < 1e-9,
            "t {t}: {}",
            u[0]
        );
    }
    assert!(AxisMove::new(vec![0.0; 6], 1, 3, profile.clone()).is_err());
    assert!(
        AxisMove::new(vec![0.0; 6], 1, 0, profile)
            .unwrap()
            .with_force_feedforward(1, 1.0)
            .is_err()
    );
}

/// Matched ship disturbance: E = B G. The static cancellation F = -B^+ E removes it exactly,
/// so from rest the regulated state stays at zero; without it, the state moves.
#[test]
fn ship_feedforward_cancels_a_matched_disturbance() {
    let (a, b) = cart_pendulum();
    let g = DMatrix::from_row_slice(1, 3, &[2e4, -5e3, 3e4]); // (s, s', s'') -> force
    let e = &b * &g;
    let w = LqrWeights::bryson(
        &[("y", 0.5), ("theta", 0.02), ("y'", 1.0), ("theta'", 0.05)],
        &[("f_y", 4e4)],
    )
    .unwrap();
    let d = lqr(&a, &b, &w).unwrap();
    let ship = |t: f64| {
        let (s, c) = (0.8 * t).sin_cos();
        [0.05 * s, 0.05 * 0.8 * c, -0.05 * 0.64 * s]
    };
    let ff = ShipFeedforward::static_cancellation(&b, &e).unwrap();
    assert!(
        (ff.gain() + &g).norm() < 1e-9 * g.norm(),
        "F = -G: {}",
        ff.gain()
    );
    let mut with_ff = Lqr::new(d.k.clone(), DriveLimits::unlimited(&["f_y"]))
        .unwrap()
        .with_ship_feedforward(ff)
        .unwrap();
    let mut without = Lqr::new(d.k.clone(), DriveLimits::unlimited(&["f_y"])).unwrap();
    let (mut worst_ff, mut worst) = (0.0f64, 0.0f64);
    simulate(
        &a,
        &b,
        &mut with_ff,
        &ship,
        Some(&e),
        &[0.0; 4],
        30.0,
        0.01,
        |_, x, _| worst_ff = worst_ff.max(x.amax()),
    );
    simulate(
        &a,
        &b,
        &mut without,
        &ship,
        Some(&e),
        &[0.0; 4],
        30.0,
        0.01,
        |_, x, _| worst = worst.max(x.amax()),
    );
    println!(
        "matched ship disturbance: largest |x| {worst:.3e} without, {worst_ff:.3e} with feedforward"
    );
    assert!(worst > 1e-3, "{worst}");
    assert!(worst_ff < 1e-12 * worst.max(1.0), "{worst_ff:e}");
}

proptest! {
    /// Unmatched: B u_ff + E w is orthogonal to the columns of B (least squares).
    #[test]
    fn ship_feedforward_is_least_squares(
        seed in proptest::collection::vec(-1.0f64..1.0, 4 * 2 + 4 * 6 + 6),
    ) {
        let b = DMatrix::from_column_slice(4, 2, &seed[..8]);
        let e = DMatrix::from_column_slice(4, 6, &seed[8..32]);
        let w = DVector::from_column_slice(&seed[32..38]);
        let ff = match ShipFeedforward::static_cancellation(&b, &e) {
            Ok(f) => f,
            Err(ControlError::Singular { .. }) => return Ok(()),
            Err(other) => panic!("{other:?}"),
        };
        let left = &b * (ff.gain() * &w) + &e * &w;
        let proj = b.transpose() * &left;
        prop_assert!(proj.norm() <= 1e-10 * (b.norm() * (&e * &w).norm() + 1e-300), "{proj}");
    }
}

#[test]
fn ship_feedforward_errors() {
    let b = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 4.0]);
    let e = DMatrix::zeros(2, 3);
    assert!(matches!(
        ShipFeedforward::static_cancellation(&b, &e),
        Err(ControlError::Singular { .. })
    ));
    assert!(ShipFeedforward::new(DMatrix::zeros(1, 4), 1).is_err());
    let k = DMatrix::from_row_slice(1, 2, &[1.0, 1.0]);
    let mut c = Lqr::new(k, DriveLimits::unlimited(&["u"]))
        .unwrap()
        .with_ship_feedforward(ShipFeedforward::new(DMatrix::zeros(1, 3), 1).unwrap())
        .unwrap();
    let mut u = [0.0];
    assert_eq!(
        c.evaluate(0.0, &[0.0, 0.0], None, &mut u),
        Err(ControlError::MissingShipMotion)
    );
    let p = Prescribed {
        s: &[0.0, 0.0],
        s_d: &[0.0],
        s_dd: &[0.0],
    };
    assert!(matches!(
        c.evaluate(0.0, &[0.0, 0.0], Some(&p), &mut u),
        Err(ControlError::Dimension { .. })
    ));
    let p = Prescribed {
        s: &[f64::NAN],
        s_d: &[0.0],
        s_dd: &[0.0],
    };
    assert!(matches!(
        c.evaluate(0.0, &[0.0, 0.0], Some(&p), &mut u),
        Err(ControlError::NonFinite { .. })
    ));
}

/// The cart-pendulum with the crane's masses under an LQR that tracks the trolley position
/// tightly and weighs the sway little (its closed-loop sway mode is lightly damped, as with
/// a plain position drive), tracking a trolley move of 10 m in 20 s within a force limit.
/// Shaping the reference with ZV on that closed-loop mode (from the design's modes) leaves
/// almost no sway after the move; the plain trapezoid leaves a lot.
#[test]
fn lqr_tracks_a_shaped_move_within_the_force_limit() {
    let (a, b) = cart_pendulum();
    let w = LqrWeights::bryson(
        &[("y", 0.05), ("theta", 1.0), ("y'", 0.5), ("theta'", 0.05)],
        &[("f_y", 4e4)],
    )
    .unwrap();
    let d = lqr(&a, &b, &w).unwrap();
    let sway = d
        .modes
        .iter()
        .find(|m| m.eigenvalue.im > 0.0)
        .copied()
        .expect("an oscillating closed-loop mode");
    assert!(sway.damping_ratio < 0.1, "{sway:?}");
    let f_max = 0.15 * 9.81 * 26000.0; // 38 kN: 0.15 g of the moving mass
    let zv = Shaper::zv(sway.natural_frequency, sway.damping_ratio).unwrap();
    let run = |profile: Arc<dyn Profile>| {
        let mv = AxisMove::new(vec![0.0; 4], 1, 0, profile)
            .unwrap()
            .with_force_feedforward(0, 26000.0)
            .unwrap();
        let mut c = Lqr::new(
            d.k.clone(),
            DriveLimits {
                inputs: vec![InputLimit::force_and_travel("f_y", f_max, 0, -1.0, 11.0)],
            },
        )
        .unwrap()
        .with_reference(Arc::new(mv))
        .unwrap();
        let mut u_max = 0.0f64;
        let mut late_sway = 0.0f64;
        let x_end = simulate(
            &a,
            &b,
            &mut c,
            &|_| [0.0; 3],
            None,
            &[0.0; 4],
            40.0,
            0.005,
            |t, x, u| {
                u_max = u_max.max(u[0].abs());
                if t >= 20.0 {
                    late_sway = late_sway.max(x[1].abs());
                }
            },
        );
        (u_max, late_sway, x_end[0])
    };
    let plain = run(Arc::new(Trapezoid::new(0.0, 10.0, 20.0, 3.0).unwrap()));
    let shaped = run(Arc::new(Shaped::new(
        Trapezoid::new(0.0, 10.0, 20.0 - zv.duration(), 3.0).unwrap(),
        zv,
    )));
    // too fast for the drive: 10 m in 6 s needs 52 kN, the limit holds it to 38 kN
    let fast = run(Arc::new(Trapezoid::new(0.0, 10.0, 6.0, 1.0).unwrap()));
    println!(
        "LQR (closed-loop sway mode {:.3} rad/s, zeta {:.3}), 10 m in 20 s: plain trapezoid |f| <= {:.0} N, \
         sway after 20 s <= {:.2e} rad; ZV-shaped |f| <= {:.0} N, sway <= {:.2e} rad; \
         10 m in 6 s: |f| <= {:.0} N (limit {f_max:.0} N), y(40 s) = {:.4} m",
        sway.natural_frequency,
        sway.damping_ratio,
        plain.0,
        plain.1,
        shaped.0,
        shaped.1,
        fast.0,
        fast.2
    );
    for (u_max, _, y_end) in [plain, shaped, fast] {
        assert!(u_max <= f_max * (1.0 + 1e-12));
        assert!((y_end - 10.0).abs() < 1e-2, "{y_end}");
    }
    assert!(fast.0 == f_max, "the limit was reached");
    assert!(shaped.1 < 0.05 * plain.1, "{shaped:?} vs {plain:?}");
}

#[test]
fn controllers_live_behind_one_trait_object() {
    let (a, b) = cart_pendulum();
    let w = LqrWeights::bryson(
        &[("y", 0.5), ("theta", 0.02), ("y'", 1.0), ("theta'", 0.05)],
        &[("f_y", 4e4)],
    )
    .unwrap();
    let d = lqr(&a, &b, &w).unwrap();
    let mut list: Vec<Box<dyn Controller>> = vec![
        Box::new(Off {
            inputs: 1,
            states: 4,
        }),
        Box::new(
            Pd::new(
                2,
                vec![PdTerm {
                    input: 0,
                    coordinate: 0,
                    kp: 1e4,
                    kd: 2e4,
                    set_point: 0.0,
                }],
                DriveLimits::unlimited(&["f_y"]),
            )
            .unwrap(),
        ),
        Box::new(Lqr::new(d.k, DriveLimits::unlimited(&["f_y"])).unwrap()),
    ];
    for c in list.iter_mut() {
        let mut u = [f64::NAN];
        c.evaluate(0.0, &[0.1, 0.0, 0.0, 0.0], None, &mut u)
            .unwrap();
        assert!(u[0].is_finite());
        assert_eq!((c.input_count(), c.state_count()), (1, 4));
    }
}
