//! The simulator on the generated equations: known solutions and error paths.

use harbor::config::{Scenario, TrolleyMode};
use harbor::ship::MotionSample;
use harbor::sim::eom::GeneratedCrane;
use harbor::sim::ode::Method;
use harbor::sim::run::{CraneSystem, TrolleyLaw, simulate};
use std::f64::consts::PI;

fn still(_t: f64) -> MotionSample {
    MotionSample::default()
}

/// Ship still, trolley held, small swing: a pendulum of period 2 pi sqrt(l / g).
#[test]
fn held_pendulum_has_the_small_swing_period() {
    let crane = GeneratedCrane::new(&Default::default());
    for method in [
        Method::Rk4 { step: 0.01 },
        Method::DormandPrince {
            rtol: 1e-9,
            atol: 1e-12,
            max_step: 0.1,
        },
    ] {
        let mut sys = CraneSystem {
            equations: &crane,
            motion: still,
            law: TrolleyLaw::Held,
        };
        let a = 1e-3;
        let rec = simulate(&mut sys, [0.0, a, 0.0, 0.0, 0.0, 0.0], 0.01, 1200, method).unwrap();
        let w = (9.81f64 / 8.0).sqrt();
        for r in &rec.rows {
            let expect = a * (w * r[0]).cos();
            assert!(
                (r[5] - expect).abs() < 1e-8,
                "{method:?} t = {}: {}",
                r[0],
                r[5]
            );
        }
    }
}

/// Free trolley on a still ship: momentum in y is conserved, so the trolley moves against the
/// swinging load and (m_t + m_p) y + m_p l sin(theta) stays at its initial value.
#[test]
fn free_trolley_conserves_momentum_on_a_still_ship() {
    let crane = GeneratedCrane::new(&Default::default());
    let mut sys = CraneSystem {
        equations: &crane,
        motion: still,
        law: TrolleyLaw::Free,
    };
    let rec = simulate(
        &mut sys,
        [0.0, 0.2, 0.0, 0.0, 0.0, 0.0],
        0.05,
        200,
        Method::Rk4 { step: 0.005 },
    )
    .unwrap();
    let (mt, mp, l) = (6000.0, 20000.0, 8.0);
    let c0 = mp * l * 0.2f64.sin();
    let mut moved = 0.0f64;
    for r in &rec.rows {
        let c = (mt + mp) * r[4] + mp * l * r[5].sin();
        assert!((c - c0).abs() < 1e-6 * c0, "t = {}: {c} vs {c0}", r[0]);
        moved = moved.max(r[4].abs());
    }
    assert!(moved > 0.5, "the trolley should move, moved {moved}");
}

/// A PD law brings the trolley to its set point.
#[test]
fn pd_law_reaches_the_set_point() {
    let crane = GeneratedCrane::new(&Default::default());
    let mut sys = CraneSystem {
        equations: &crane,
        motion: |t: f64| MotionSample {
            roll: [
                0.01 * (0.5 * t).sin(),
                0.005 * (0.5 * t).cos(),
                -0.0025 * (0.5 * t).sin(),
            ],
            ..Default::default()
        },
        law: TrolleyLaw::Pd {
            set_point: 2.0,
            kp: 26000.0,
            kd: 36400.0,
        },
    };
    let rec = simulate(&mut sys, [0.0; 6], 0.1, 400, Method::Rk4 { step: 0.01 }).unwrap();
    let y_end = rec.rows.last().unwrap()[4];
    assert!((y_end - 2.0).abs() < 0.1, "y at the end {y_end}");
}

/// A load released at theta = 90 deg is singular: the run ends with the time and the reason.
#[test]
fn singular_state_ends_the_run_with_its_time() {
    let crane = GeneratedCrane::new(&Default::default());
    let mut sys = CraneSystem {
        equations: &crane,
        motion: still,
        law: TrolleyLaw::Held,
    };
    let e = simulate(
        &mut sys,
        [0.0, PI / 2.0, 0.0, 0.0, 0.0, 0.0],
        0.1,
        10,
        Method::Rk4 { step: 0.01 },
    )
    .unwrap_err();
    assert_eq!(e.t, Some(0.0));
    assert!(e.to_string().contains("singular"), "{e}");
}

/// The scenario runner: the same settings give the same numbers, RK4 and Dormand-Prince agree.
#[test]
fn scenario_is_reproducible_and_methods_agree() {
    use harbor::sim::scenario;
    let mut sc = Scenario::default();
    sc.sea.heading = 45.0;
    sc.sea.components = 40;
    sc.simulation.duration = 20.0;
    let vessel = scenario::load_vessel(&sc.vessel.rao).unwrap();
    let motion = scenario::ship_motion(&sc, &vessel).unwrap();
    let crane = GeneratedCrane::new(&sc.crane);
    let a = scenario::run_on(&sc, &crane, &motion).unwrap();
    let b = scenario::run_on(&sc, &crane, &motion).unwrap();
    assert_eq!(a, b);
    sc.simulation.method = harbor::config::MethodName::Dopri5;
    let c = scenario::run_on(&sc, &crane, &motion).unwrap();
    let max_sway = a.rows.iter().map(|r| r[6].abs()).fold(0.0, f64::max);
    assert!(max_sway > 1e-5, "the quartering sea should sway the load");
    for (ra, rc) in a.rows.iter().zip(&c.rows) {
        for j in 4..7 {
            assert!(
                (ra[j] - rc[j]).abs() < 1e-6 * max_sway.max(1.0),
                "t = {} col {j}",
                ra[0]
            );
        }
    }
    assert_eq!(sc.trolley.mode, TrolleyMode::Free);
}
