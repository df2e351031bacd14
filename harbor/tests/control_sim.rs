//! The `[control]` table in the simulator (harbor::sim::control): the LQR designed from the
//! emitted linearization against one designed from central differences of the generated
//! accelerations; the sway it removes in a random sea, within its force and travel limits;
//! the drive limits saturating the command; the ship-motion feedforward, exact and measured;
//! point-to-point moves, shaped and tracked; and the refusals of settings that cannot work.

use harbor::config::{ControlMode, Feedforward, Scenario, ShaperName, ShipMotions};
use harbor::control::{LqrWeights, lqr};
use harbor::ship::{BuiltinVessel, ShipMotionSource, Vessel};
use harbor::sim::control::{self, design};
use harbor::sim::run::{Options, Record};
use harbor::sim::scenario;
use nalgebra::DMatrix;

fn gantry(mode: ControlMode) -> Scenario {
    let mut sc = Scenario::default();
    sc.crane.model = "crane_gantry".into();
    sc.control.mode = mode;
    sc
}

fn vessel() -> Vessel {
    Vessel::Builtin(BuiltinVessel::new().into())
}

fn motion(sc: &Scenario) -> ShipMotionSource {
    scenario::ship_motion(sc, &vessel()).expect("ship motion")
}

fn run(sc: &Scenario) -> Result<Record, String> {
    sc.validate().map_err(|e| e.to_string())?;
    let setup = scenario::setup(sc)?;
    let m = motion(sc);
    let ctl = scenario::controller(sc, &setup, &m)?;
    scenario::run_setup(sc, &setup, ctl, &m, Options::default()).map_err(|e| e.to_string())
}

fn rms(rec: &Record, name: &str) -> f64 {
    rec.stat(name).expect(name).rms()
}

fn max_abs(rec: &Record, name: &str) -> f64 {
    rec.stat(name).expect(name).max_abs
}

#[test]
fn the_lqr_is_designed_from_the_emitted_linearization() {
    // The same weights on A, B by central differences of the generated `accelerations`: the
    // gains agree to the differences' truncation error.
    let sc = gantry(ControlMode::Lqr);
    let setup = scenario::setup(&sc).expect("setup");
    let d = design(&sc, &setup).expect("design");
    let model = &*setup.model;
    let n = model.coordinates().len();
    let (x0, s0) = control::rest(&setup);
    let nu = model.inputs().len();
    let f = |x: &[f64], u: &[f64]| -> Vec<f64> {
        let mut q_dd = vec![0.0; n];
        model
            .accelerations(&x[..n], &x[n..], &s0, u, &mut q_dd)
            .expect("accelerations");
        x[n..].iter().copied().chain(q_dd).collect()
    };
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    for j in 0..2 * n {
        let h = 1e-6;
        let (mut xp, mut xm) = (x0.clone(), x0.clone());
        xp[j] += h;
        xm[j] -= h;
        let (fp, fm) = (f(&xp, &[0.0, 0.0]), f(&xm, &[0.0, 0.0]));
        for i in 0..2 * n {
            a[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    let mut b = DMatrix::zeros(2 * n, nu);
    for j in 0..nu {
        let mut up = vec![0.0; nu];
        let mut um = vec![0.0; nu];
        up[j] = 100.0;
        um[j] = -100.0;
        let (fp, fm) = (f(&x0, &up), f(&x0, &um));
        for i in 0..2 * n {
            b[(i, j)] = (fp[i] - fm[i]) / 200.0;
        }
    }
    // Bryson's weights as the scenario's defaults give them (x, y travel; theta, delta sway).
    let w_fast = (9.81f64 / 8.0).sqrt();
    let sway = 1f64.to_radians();
    let weights = LqrWeights::bryson(
        &[
            ("x", 0.5),
            ("y", 0.5),
            ("theta", sway),
            ("delta", sway),
            ("x'", 0.5),
            ("y'", 0.5),
            ("theta'", sway * w_fast),
            ("delta'", sway * w_fast),
        ],
        &[
            ("f_x", d.drives[0].force_max),
            ("f_y", d.drives[1].force_max),
        ],
    )
    .expect("weights");
    let fd = lqr(&a, &b, &weights).expect("lqr on differences");
    let scale = d.k.amax();
    let worst = (&d.k - &fd.k).amax() / scale;
    assert!(worst < 1e-5, "K emitted vs differences: {worst:.2e}");
    assert_eq!(d.k.shape(), (2, 8));
    // What each drive moves: the gantry with everything on it, the trolley with the load.
    assert!((d.drives[0].mass - (40000.0 + 6000.0 + 20000.0)).abs() < 1e-6);
    assert!((d.drives[1].mass - (6000.0 + 20000.0)).abs() < 1e-6);
    let lqr = d.lqr.as_ref().expect("an LQR design");
    assert!(
        lqr.min_damping_ratio() > 0.3,
        "closed loop {:?}",
        d.closed_loop
    );
}

#[test]
fn lqr_calms_a_quartering_sea_within_its_limits() {
    // Sea state 3, quartering (both swings excited), 300 s, seed 1: against the drives held,
    // the LQR takes out most of both sway angles, moving the drives by centimetres with a
    // force far below the limit.
    let mut held = gantry(ControlMode::Held);
    held.sea.heading = 45.0;
    held.simulation.duration = 300.0;
    let mut lqr = held.clone();
    lqr.control.mode = ControlMode::Lqr;
    let (h, c) = (run(&held).expect("held"), run(&lqr).expect("lqr"));
    assert_eq!(max_abs(&h, "f_x"), 0.0);
    assert!(
        (max_abs(&h, "x") - 5.0).abs() < 1e-12,
        "held gantry moved: {}",
        max_abs(&h, "x")
    );
    for s in ["theta", "delta"] {
        let r = 1.0 - rms(&c, s) / rms(&h, s);
        assert!(r > 0.8, "{s}: reduction {r:.3}");
    }
    let x = c.column("x").expect("x");
    let y = c.column("y").expect("y");
    let travel = x
        .iter()
        .map(|v| (v - 5.0).abs())
        .chain(y.iter().map(|v| v.abs()))
        .fold(0.0, f64::max);
    assert!(travel < 1.0, "travel {travel}");
    assert!(max_abs(&c, "f_y") < 38_259.0 && max_abs(&c, "f_x") < 97_119.0);
}

#[test]
fn the_force_limit_saturates_the_command() {
    let mut sc = gantry(ControlMode::Lqr);
    sc.sea.heading = 90.0;
    sc.simulation.duration = 200.0;
    sc.control.force_g = 0.0005; // 12.8 N on the trolley
    let rec = run(&sc).expect("run");
    let limit = 0.0005 * 9.81 * 26_000.0;
    let f = max_abs(&rec, "f_y");
    assert!(f <= limit * (1.0 + 1e-12), "f_y {f} above {limit}");
    assert!(f > 0.99 * limit, "the limit was never reached: {f}");
}

#[test]
fn the_measured_feedforward_is_close_to_the_exact_one() {
    let mut sc = gantry(ControlMode::Lqr);
    sc.sea.heading = 180.0;
    sc.simulation.duration = 200.0;
    let mut exact = sc.clone();
    exact.control.feedforward = Feedforward::Exact;
    let mut measured = sc.clone();
    measured.control.feedforward = Feedforward::Measured;
    let (a, b, c) = (
        run(&sc).expect("lqr"),
        run(&exact).expect("exact"),
        run(&measured).expect("measured"),
    );
    let (d0, d1, d2) = (rms(&a, "delta"), rms(&b, "delta"), rms(&c, "delta"));
    // The feedforward changes the response (it is in the loop) ...
    assert!((d1 - d0).abs() > 1e-4 * d0, "{d0} {d1}");
    // ... and the smoothed estimate of the motion gives nearly the same.
    assert!((d2 - d1).abs() < 0.01 * d1, "exact {d1}, measured {d2}");
}

#[test]
fn a_shaped_move_leaves_far_less_sway_than_an_unshaped_one() {
    // Calm water, the trolley 10 m in 20 s under a stiff travel servo (5 rad/s): a ZV shaper
    // on the pendulum frequency removes most of the residual sway; the LQR tracking ends on
    // the target.
    let mut sc = gantry(ControlMode::Pd);
    sc.vessel.motions = ShipMotions::None;
    sc.simulation.duration = 60.0;
    sc.control.servo_frequency = 5.0;
    sc.control.travel.coordinate = Some("y".into());
    let residual = |rec: &Record| -> f64 {
        let t = rec.column("t").expect("t");
        let th = rec.column("theta").expect("theta");
        t.iter()
            .zip(&th)
            .filter(|(t, _)| **t >= 30.0)
            .map(|(_, v)| v.abs())
            .fold(0.0, f64::max)
    };
    let plain = run(&sc).expect("unshaped");
    let mut zv = sc.clone();
    zv.control.travel.shaper = ShaperName::Zv;
    let shaped = run(&zv).expect("zv");
    let (r0, r1) = (residual(&plain), residual(&shaped));
    assert!(r0 > 1e-2, "the unshaped move swings: {r0}");
    assert!(r1 < 0.2 * r0, "shaped {r1} against unshaped {r0}");
    let mut lq = sc.clone();
    lq.control.mode = ControlMode::Lqr;
    let tracked = run(&lq).expect("lqr");
    let y = tracked.column("y").expect("y");
    let end = *y.last().expect("rows");
    assert!((end - 10.0).abs() < 0.01, "lqr move ends at {end}");
}

#[test]
fn settings_that_cannot_work_are_refused_by_name() {
    let err = |sc: Scenario| -> String { run(&sc).expect_err("refused") };
    let mut sc = gantry(ControlMode::Lqr);
    sc.crane.model = "crane_held".into();
    let e = err(sc);
    assert!(e.contains("crane_held") && e.contains("no inputs"), "{e}");
    let mut sc = gantry(ControlMode::Lqr);
    sc.trolley.mode = Some(harbor::config::TrolleyMode::Pd);
    let e = err(sc);
    assert!(
        e.contains("control.mode") && e.contains("trolley.mode"),
        "{e}"
    );
    let mut sc = gantry(ControlMode::Pd);
    sc.control.feedforward = Feedforward::Exact;
    let e = err(sc);
    assert!(e.contains("control.feedforward"), "{e}");
    let mut sc = gantry(ControlMode::Lqr);
    sc.control.travel.coordinate = Some("theta".into());
    let e = err(sc);
    assert!(
        e.contains("control.move.coordinate") && e.contains("x, y"),
        "{e}"
    );
    let mut sc = gantry(ControlMode::Lqr);
    sc.control.feedforward = Feedforward::Measured;
    sc.simulation.duration = 86_400.0;
    sc.output.interval = 10.0;
    sc.control.sample_interval = 0.01;
    let setup = scenario::setup(&sc).expect("setup");
    let m = motion(&sc);
    let e = scenario::controller(&sc, &setup, &m)
        .map(|_| ())
        .expect_err("too many samples");
    assert!(e.contains("control.sample_interval"), "{e}");
    let mut sc = gantry(ControlMode::Lqr);
    sc.control.sway_max = 0.0;
    let e = sc.validate().expect_err("zero").to_string();
    assert!(e.contains("control.sway_max"), "{e}");
    // The paper's crane: its only drive is the trolley, which cannot reach delta.
    let mut sc = gantry(ControlMode::Lqr);
    sc.crane.model = "crane".into();
    let e = err(sc);
    assert!(e.contains("delta"), "{e}");
}
