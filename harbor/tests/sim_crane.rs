//! The simulator on the generated equations, through the one interface of every model:
//! known solutions, equivalences between models, and the ways a run must stop loudly.

use harbor::config::{HoistProfile, MethodName, Scenario, TrolleyMode};
use harbor::control::{DriveLimits, Off, Pd, PdTerm};
use harbor::ship::MotionSample;
use harbor::sim::hoist::Hoist;
use harbor::sim::ode::Method;
use harbor::sim::plant::Plant;
use harbor::sim::run::{Options, Record, RunError, simulate};
use harbor::sim::scenario;
use harbor_eom::Model;

fn still(_t: f64) -> MotionSample {
    MotionSample::default()
}

fn model(name: &str) -> Box<dyn Model> {
    harbor_eom::model(name).expect("a model of the crate")
}

fn off(m: &dyn Model) -> Box<Off> {
    Box::new(Off {
        inputs: m.inputs().len(),
        states: 2 * m.coordinates().len(),
    })
}

/// Runs `m` on `motion` from `x0`, every row kept.
#[allow(clippy::too_many_arguments)]
fn run<F: FnMut(f64) -> MotionSample>(
    m: &dyn Model,
    held: Vec<bool>,
    motion: F,
    hoist: Hoist,
    x0: &[f64],
    dt: f64,
    n: usize,
    method: Method,
) -> Result<Record, RunError> {
    let mut plant = Plant::new(m, held, motion, hoist, off(m)).expect("the plant builds");
    simulate(
        &mut plant,
        x0,
        dt,
        n,
        method,
        Options {
            keep_rows: n + 1,
            ..Options::default()
        },
    )
}

const RK4: Method = Method::Rk4 { step: 0.01 };
const DOPRI: Method = Method::DormandPrince {
    rtol: 1e-9,
    atol: 1e-12,
    max_step: 0.1,
};

/// Ship still, trolley held, small swing: a pendulum of period 2 pi sqrt(l / g), whether
/// the trolley is held by the model (crane_held) or by the simulator (crane, y held).
#[test]
fn held_pendulum_has_the_small_swing_period() {
    let a = 1e-3;
    let w = (9.81f64 / 8.0).sqrt();
    let crane = model("crane");
    let held = model("crane_held");
    for method in [RK4, DOPRI] {
        for (m, held_flags, x0) in [
            (
                &*crane,
                vec![true, false, false],
                vec![0.0, a, 0.0, 0.0, 0.0, 0.0],
            ),
            (&*held, vec![false, false], vec![a, 0.0, 0.0, 0.0]),
        ] {
            let rec = run(
                m,
                held_flags,
                still,
                Hoist::Constant(8.0),
                &x0,
                0.01,
                1200,
                method,
            )
            .unwrap();
            let theta = rec.column("theta").unwrap();
            for (t, th) in rec.column("t").unwrap().iter().zip(&theta) {
                let expect = a * (w * t).cos();
                assert!(
                    (th - expect).abs() < 1e-8,
                    "{} {method:?} t = {t}: {th}",
                    m.name()
                );
            }
        }
    }
}

/// Holding the trolley in the simulator is the held model: the same rows of the same
/// equations, so the same trajectory to rounding, on a moving ship.
#[test]
fn holding_a_coordinate_is_the_held_model() {
    let ship = |t: f64| MotionSample {
        roll: [
            0.02 * (0.6 * t).sin(),
            0.012 * (0.6 * t).cos(),
            -0.0072 * (0.6 * t).sin(),
        ],
        pitch: [
            0.01 * (0.5 * t).cos(),
            -0.005 * (0.5 * t).sin(),
            -0.0025 * (0.5 * t).cos(),
        ],
        heave: [
            0.3 * (0.4 * t).sin(),
            0.12 * (0.4 * t).cos(),
            -0.048 * (0.4 * t).sin(),
        ],
        ..Default::default()
    };
    let crane = model("crane");
    let held = model("crane_held");
    let x_free = [0.0, 0.1, -0.05, 0.0, 0.02, 0.03];
    let x_held = [0.1, -0.05, 0.02, 0.03];
    let a = run(
        &*crane,
        vec![true, false, false],
        ship,
        Hoist::Constant(8.0),
        &x_free,
        0.1,
        300,
        RK4,
    )
    .unwrap();
    let b = run(
        &*held,
        vec![false, false],
        ship,
        Hoist::Constant(8.0),
        &x_held,
        0.1,
        300,
        RK4,
    )
    .unwrap();
    for name in ["theta", "delta", "theta_d", "delta_d"] {
        for (x, y) in a.column(name).unwrap().iter().zip(b.column(name).unwrap()) {
            assert!((x - y).abs() < 1e-12, "{name}: {x} vs {y}");
        }
    }
    assert!(a.column("y").unwrap().iter().all(|&y| y == 0.0));
}

/// crane6 with the ship neither surging, swaying nor yawing, the rope of constant length and
/// no damping runs as the paper's crane.
#[test]
fn crane6_on_the_papers_ship_is_the_papers_crane() {
    let ship = |t: f64| MotionSample {
        roll: [
            0.02 * (0.6 * t).sin(),
            0.012 * (0.6 * t).cos(),
            -0.0072 * (0.6 * t).sin(),
        ],
        pitch: [
            0.01 * (0.5 * t).cos(),
            -0.005 * (0.5 * t).sin(),
            -0.0025 * (0.5 * t).cos(),
        ],
        ..Default::default()
    };
    let crane = model("crane");
    let six = model("crane6");
    let x0 = [0.5, 0.1, -0.05, 0.1, 0.02, 0.03];
    let a = run(
        &*crane,
        vec![false; 3],
        ship,
        Hoist::Constant(8.0),
        &x0,
        0.1,
        300,
        RK4,
    )
    .unwrap();
    let b = run(
        &*six,
        vec![false; 3],
        ship,
        Hoist::Constant(8.0),
        &x0,
        0.1,
        300,
        RK4,
    )
    .unwrap();
    for name in ["y", "theta", "delta"] {
        for (x, y) in a.column(name).unwrap().iter().zip(b.column(name).unwrap()) {
            assert!((x - y).abs() < 1e-11, "{name}: {x} vs {y}");
        }
    }
}

/// Free trolley on a still ship: momentum in y is conserved, so the trolley moves against the
/// swinging load and (m_t + m_p) y + m_p l sin(theta) stays at its initial value.
#[test]
fn free_trolley_conserves_momentum_on_a_still_ship() {
    let crane = model("crane");
    let rec = run(
        &*crane,
        vec![false; 3],
        still,
        Hoist::Constant(8.0),
        &[0.0, 0.2, 0.0, 0.0, 0.0, 0.0],
        0.05,
        200,
        Method::Rk4 { step: 0.005 },
    )
    .unwrap();
    let (mt, mp, l) = (6000.0, 20000.0, 8.0);
    let c0 = mp * l * 0.2f64.sin();
    let (y, th) = (rec.column("y").unwrap(), rec.column("theta").unwrap());
    for (yi, ti) in y.iter().zip(&th) {
        let c = (mt + mp) * yi + mp * l * ti.sin();
        assert!((c - c0).abs() < 1e-6 * c0, "{c} vs {c0}");
    }
    assert!(y.iter().fold(0.0f64, |m, v| m.max(v.abs())) > 0.5);
}

/// A PD law brings the trolley to its set point.
#[test]
fn pd_law_reaches_the_set_point() {
    let crane = model("crane");
    let pd = Pd::new(
        3,
        vec![PdTerm {
            input: 0,
            coordinate: 0,
            kp: 26000.0,
            kd: 36400.0,
            set_point: 2.0,
        }],
        DriveLimits::unlimited(&["f_y"]),
    )
    .unwrap();
    let ship = |t: f64| MotionSample {
        roll: [
            0.01 * (0.5 * t).sin(),
            0.005 * (0.5 * t).cos(),
            -0.0025 * (0.5 * t).sin(),
        ],
        ..Default::default()
    };
    let mut plant = Plant::new(
        &*crane,
        vec![false; 3],
        ship,
        Hoist::Constant(8.0),
        Box::new(pd),
    )
    .unwrap();
    let rec = simulate(&mut plant, &[0.0; 6], 0.1, 400, RK4, Options::default()).unwrap();
    let y_end = *rec.column("y").unwrap().last().unwrap();
    assert!((y_end - 2.0).abs() < 0.1, "y at the end {y_end}");
    // The force is recorded.
    assert!(rec.stat("f_y").unwrap().max_abs > 1e3);
}

/// Sway damping: a free swing of the held trolley decays as exp(-zeta w t).
#[test]
fn damping_ratio_sets_the_decay() {
    let mut six = model("crane6");
    let zeta = 0.05;
    six.set_parameter("b", scenario::sway_damping(zeta, 20000.0, 8.0, 9.81))
        .unwrap();
    let a = 1e-3;
    let rec = run(
        &*six,
        vec![true, false, false],
        still,
        Hoist::Constant(8.0),
        &[0.0, a, 0.0, 0.0, 0.0, 0.0],
        0.01,
        3000,
        DOPRI,
    )
    .unwrap();
    let w = (9.81f64 / 8.0).sqrt();
    let wd = w * (1.0 - zeta * zeta).sqrt();
    for (t, th) in rec
        .column("t")
        .unwrap()
        .iter()
        .zip(rec.column("theta").unwrap())
    {
        let expect = a * (-zeta * w * t).exp() * ((wd * t).cos() + zeta * w / wd * (wd * t).sin());
        assert!((th - expect).abs() < 1e-8, "t = {t}: {th} vs {expect}");
    }
}

/// Hoisting: the rope follows the profile, and lowering the load at the top of a swing
/// lengthens its period (the recorded l is the profile's).
#[test]
fn hoisting_follows_the_profile() {
    let six = model("crane6");
    let hoist = Hoist::moving(8.0, 4.0, 2.0, 0.5, 0.2).unwrap();
    let rec = run(
        &*six,
        vec![true, false, false],
        still,
        hoist,
        &[0.0, 0.05, 0.0, 0.0, 0.0, 0.0],
        0.1,
        300,
        RK4,
    )
    .unwrap();
    for (t, l) in rec
        .column("t")
        .unwrap()
        .iter()
        .zip(rec.column("l").unwrap())
    {
        assert_eq!(l, hoist.at(*t)[0]);
    }
    // A pendulum shortened while it swings gains amplitude in angle (the adiabatic invariant
    // E / w grows as l shrinks): the swing after the move exceeds the swing before.
    let th = rec.column("theta").unwrap();
    let before = th[..20].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let after = th[250..].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(after > 1.2 * before, "{before} -> {after}");
}

/// A load released at theta = 90 deg is singular: the run ends at once with the reason.
#[test]
fn singular_state_ends_the_run_with_its_time() {
    let held = model("crane_held");
    let e = run(
        &*held,
        vec![false; 2],
        still,
        Hoist::Constant(8.0),
        &[std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0],
        0.1,
        10,
        RK4,
    )
    .unwrap_err();
    assert_eq!(e.t, Some(0.0));
    assert!(e.to_string().contains("singular"), "{e}");
}

/// Thrown up through theta = 90 deg, every integrator stops there, with the time and the
/// state, instead of running through it (RK4 steps over the singular point otherwise).
#[test]
fn every_integrator_stops_at_the_singularity() {
    for rate in [40.0f64, 150.0, 2000.0] {
        for method in [RK4, DOPRI] {
            let mut sc = Scenario::default();
            sc.initial.theta = 85.0;
            sc.initial.theta_rate = rate;
            sc.simulation.duration = 10.0;
            sc.simulation.method = match method {
                Method::Rk4 { .. } => MethodName::Rk4,
                _ => MethodName::Dopri5,
            };
            sc.trolley.mode = Some(TrolleyMode::Held);
            sc.sea.components = 10;
            let vessel = scenario::load_vessel(&sc.vessel.rao).unwrap();
            let motion = scenario::ship_motion(&sc, &vessel).unwrap();
            let e = scenario::run_on(&sc, &motion, Options::default()).unwrap_err();
            let t = e.t.expect("a time");
            // theta reaches 90 deg after about 5 / rate seconds.
            assert!(
                t < 10.0 / rate + 0.05,
                "rate {rate}, {method:?}: stopped at {t}: {e}"
            );
            let theta = e
                .state
                .iter()
                .find(|(n, _)| n == "theta")
                .map(|s| s.1.to_degrees())
                .expect("the state names theta");
            assert!((80.0..110.0).contains(&theta), "{e}");
            let text = e.to_string();
            assert!(
                text.contains("singular configuration"),
                "rate {rate}, {method:?}: {text}"
            );
        }
    }
}

/// Memory does not grow with the duration: a long run keeps a bounded number of rows and
/// the exact statistics of all of them.
#[test]
fn long_runs_keep_a_bounded_record() {
    let held = model("crane_held");
    let n = 100_000;
    let mut plant = Plant::new(
        &*held,
        vec![false; 2],
        still,
        Hoist::Constant(8.0),
        off(&*held),
    )
    .unwrap();
    let rec = simulate(
        &mut plant,
        &[1e-3, 0.0, 0.0, 0.0],
        0.01,
        n,
        Method::Rk4 { step: 0.01 },
        Options::default(),
    )
    .unwrap();
    assert!(rec.rows.len() <= 20_002, "{} rows kept", rec.rows.len());
    let th = rec.stat("theta").unwrap();
    assert_eq!(th.count, n + 1);
    // The RMS of a cosine of amplitude a is a / sqrt(2).
    assert!((th.rms() - 1e-3 / 2f64.sqrt()).abs() < 1e-5, "{}", th.rms());
    assert!((th.rms_half(0) - th.rms_half(1)).abs() < 1e-5);
}

/// A step count far beyond reason is refused before any work, with the estimate.
#[test]
fn absurd_step_counts_are_refused_up_front() {
    let mut sc = Scenario::default();
    sc.simulation.step = 1e-9;
    let e = sc.validate().unwrap_err().to_string();
    assert!(e.contains("simulation.step"), "{e}");
    let mut sc = Scenario::default();
    sc.simulation.duration = 86_400.0;
    sc.simulation.step = 1e-5;
    sc.output.interval = 0.1;
    let e = sc.validate().unwrap_err().to_string();
    assert!(e.contains("steps") && e.contains("minutes"), "{e}");
    let mut sc = Scenario::default();
    sc.simulation.duration = 1e7;
    let e = sc.validate().unwrap_err().to_string();
    assert!(e.contains("simulation.duration = 1e7"), "{e}");
}

/// The scenario runner: the same settings give the same numbers, RK4 and Dormand-Prince agree.
#[test]
fn scenario_is_reproducible_and_methods_agree() {
    let mut sc = Scenario::default();
    sc.sea.heading = 45.0;
    sc.sea.components = 40;
    sc.simulation.duration = 20.0;
    let vessel = scenario::load_vessel(&sc.vessel.rao).unwrap();
    let motion = scenario::ship_motion(&sc, &vessel).unwrap();
    let a = scenario::run_on(&sc, &motion, Options::default()).unwrap();
    let b = scenario::run_on(&sc, &motion, Options::default()).unwrap();
    assert_eq!(a, b);
    sc.simulation.method = MethodName::Dopri5;
    let c = scenario::run_on(&sc, &motion, Options::default()).unwrap();
    let delta = a.index("delta").unwrap();
    let max_sway = a.rows.iter().map(|r| r[delta].abs()).fold(0.0, f64::max);
    assert!(max_sway > 1e-5, "the quartering sea should sway the load");
    for name in ["y", "theta", "delta"] {
        let j = a.index(name).unwrap();
        for (ra, rc) in a.rows.iter().zip(&c.rows) {
            assert!((ra[j] - rc[j]).abs() < 1e-6 * max_sway.max(1.0), "{name}");
        }
    }
}

/// Settings a model cannot honour are refused, naming the setting and the model.
#[test]
fn settings_the_model_cannot_honour_are_named() {
    let mut sc = Scenario::default();
    sc.crane.damping = 0.02;
    let e = scenario::setup(&sc).err().unwrap();
    assert!(e.contains("crane.damping") && e.contains("crane6"), "{e}");
    let mut sc = Scenario::default();
    sc.hoist.profile = HoistProfile::Move;
    let e = scenario::setup(&sc).err().unwrap();
    assert!(e.contains("hoist.profile") && e.contains("`crane`"), "{e}");
    let mut sc = Scenario::default();
    sc.crane.model = "crane_held".into();
    sc.trolley.mode = Some(TrolleyMode::Free);
    let e = scenario::setup(&sc).err().unwrap();
    assert!(
        e.contains("trolley.mode") && e.contains("crane_held"),
        "{e}"
    );
    let mut sc = Scenario::default();
    sc.crane.model = "gantry9".into();
    assert!(
        sc.validate()
            .unwrap_err()
            .to_string()
            .contains("crane.model")
    );
}
