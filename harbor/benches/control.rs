//! Benchmark of the controlled simulation against the uncontrolled one: crane_gantry, sea
//! state 3, quartering sea, 600 s at 100 Hz (RK4, step 0.01 s), 100 wave components, built-in
//! vessel, serial. Uncontrolled: the drives held (no controller to evaluate); controlled:
//! the LQR from the emitted linearization, with and without the measured ship-motion
//! feedforward. Target: the controlled run costs at most twice the uncontrolled one.
//! Run: `cargo bench -p harbor --bench control`.

use harbor::config::{ControlMode, Feedforward, Scenario};
use harbor::sim::run::Options;
use harbor::sim::scenario;
use std::time::Instant;

fn best_of(n: usize, mut f: impl FnMut()) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..n {
        let t = Instant::now();
        f();
        best = best.min(t.elapsed().as_secs_f64());
    }
    best
}

fn main() {
    let mut base = Scenario::default();
    base.crane.model = "crane_gantry".into();
    base.sea.heading = 45.0;
    base.simulation.duration = 600.0;
    let vessel = scenario::load_vessel(&base.vessel.rao).expect("vessel");
    let motion = scenario::ship_motion(&base, &vessel).expect("motion");
    let time = |mode: ControlMode, ff: Feedforward| -> f64 {
        let mut sc = base.clone();
        sc.control.mode = mode;
        sc.control.feedforward = ff;
        let setup = scenario::setup(&sc).expect("setup");
        best_of(5, || {
            // The controller is built per run, as every run of `harbor control` does: the
            // design (linearization, Riccati) and the measured motion's smoothing count.
            let ctl = scenario::controller(&sc, &setup, &motion).expect("controller");
            scenario::run_setup(&sc, &setup, ctl, &motion, Options::default()).expect("run");
        })
    };
    let held = time(ControlMode::Held, Feedforward::None);
    let free = time(ControlMode::None, Feedforward::None);
    let lqr = time(ControlMode::Lqr, Feedforward::None);
    let ff = time(ControlMode::Lqr, Feedforward::Exact);
    let measured = time(ControlMode::Lqr, Feedforward::Measured);
    println!("crane_gantry, 600 s at 100 Hz, quartering sea, serial (best of 5):");
    println!("  drives held (held rows solved)  {:7.1} ms", 1e3 * held);
    println!("  drives free, no force           {:7.1} ms", 1e3 * free);
    for (name, t) in [
        ("LQR", lqr),
        ("LQR + feedforward, exact", ff),
        ("LQR + feedforward, measured", measured),
    ] {
        println!(
            "  {name:<31} {:7.1} ms  = {:.2}x drives free, {:.2}x drives held",
            1e3 * t,
            t / free,
            t / held
        );
    }
}
