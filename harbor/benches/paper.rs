//! Benchmark of `harbor paper`'s work: three headings x 600 s at 100 Hz (RK4, step 0.01 s),
//! 100 wave components, built-in vessel, free trolley. Target: under 1 s on 2 cores.
//! Run: `cargo bench -p harbor --bench paper`.

use harbor::config::Scenario;
use harbor::control::Off;
use harbor::sim::hoist::Hoist;
use harbor::sim::input::{Direct, MotionInput, Stepped};
use harbor::sim::ode::{Method, integrate};
use harbor::sim::plant::Plant;
use harbor::sim::run::Options;
use harbor::sim::{paper, scenario};
use harbor_eom::Model;
use std::time::Instant;

fn best_of<T>(n: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..n {
        let t = Instant::now();
        let r = f();
        best = best.min(t.elapsed().as_secs_f64());
        out = Some(r);
    }
    (best, out.expect("n > 0"))
}

/// RK4 over `n` steps of 0.01 s of the plant of `model` on `motion`, nothing recorded.
fn bare<M: MotionInput>(model: &dyn Model, motion: M, n: usize, method: Method) -> usize {
    let dim = 2 * model.coordinates().len();
    let off = Off {
        inputs: model.inputs().len(),
        states: dim / 2 * 2,
    };
    let held = vec![false; dim / 2];
    let mut plant = Plant::new(model, held, motion, Hoist::Constant(8.0), Box::new(off))
        .expect("the plant builds");
    integrate(
        &mut plant,
        0.0,
        &vec![0.0; dim],
        0.01,
        n,
        method,
        |_, _, _, _| Ok(()),
    )
    .expect("the run succeeds")
    .steps
}

fn main() {
    let mut sc = Scenario::default();
    sc.simulation.duration = 600.0;
    sc.simulation.step = 0.01;
    sc.output.interval = 0.01;
    sc.sea.components = 100;
    // The built-in vessel is computed once per process and cloned after that, so only the
    // first call measures its construction.
    let (t_vessel, vessel) = best_of(1, || scenario::load_vessel(&sc.vessel.rao).unwrap());
    let (t_all, cases) = best_of(3, || paper::run_cases(&sc, &vessel, &[1]).unwrap());
    assert_eq!(cases.len(), 3);
    let simulated = 3.0 * sc.simulation.duration;
    println!("paper work (3 headings x 600 s, 100 Hz, 100 components, rayon):");
    println!(
        "  vessel build       {:8.1} ms  (first call; cached after)",
        1e3 * t_vessel
    );
    println!(
        "  crane, 3 motions   {:8.1} ms  ({:.1} us per simulated second)",
        1e3 * t_all,
        1e6 * t_all / simulated
    );
    let mut six = sc.clone();
    six.crane.model = "crane6".into();
    six.crane.damping = 0.01;
    let (t_six, cases) = best_of(3, || paper::run_cases(&six, &vessel, &[1]).unwrap());
    assert_eq!(cases.len(), 3);
    println!(
        "  crane6, 6 motions, zeta 1 % {:8.1} ms  ({:.1} us per simulated second)",
        1e3 * t_six,
        1e6 * t_six / simulated
    );
    let mut long = six.clone();
    long.simulation.duration = 10_800.0;
    long.output.interval = 0.1;
    long.sea.heading = 45.0;
    let long_motion = scenario::ship_motion(&long, &vessel).unwrap();
    let (t_long, _) = best_of(1, || {
        scenario::run_on(&long, &long_motion, Options::default()).unwrap()
    });
    println!(
        "  crane6, one 3 h run (study case, serial) {:8.2} s",
        t_long
    );

    // Where the time goes, one heading, serial.
    sc.sea.heading = 45.0;
    let setup = scenario::setup(&sc).unwrap();
    let model = &*setup.model;
    let (t_motion, motion) = best_of(3, || scenario::ship_motion(&sc, &vessel).unwrap());
    let n = 60_000;
    let rk4 = Method::Rk4 { step: 0.01 };
    let (t_run, _) = best_of(3, || {
        scenario::run_on(&sc, &motion, Options::default()).unwrap()
    });
    let (t_stepped, _) = best_of(3, || bare(model, Stepped::new(&motion, 0.0, 0.005), n, rk4));
    let (t_direct, _) = best_of(3, || bare(model, Direct(&motion), n, rk4));
    let frozen = motion.sample(1.0);
    let (t_eom, _) = best_of(3, || bare(model, move |_t: f64| frozen, n, rk4));
    let dopri = Method::DormandPrince {
        rtol: 1e-8,
        atol: 1e-10,
        max_step: 0.1,
    };
    let (t_dopri, steps) = best_of(3, || bare(model, Direct(&motion), n, dopri));
    println!("one heading (45 deg), crane, serial:");
    println!("  sea + RAOs setup   {:8.1} ms", 1e3 * t_motion);
    println!("  run_on (+ record)  {:8.1} ms", 1e3 * t_run);
    println!("  RK4, recurrence    {:8.1} ms", 1e3 * t_stepped);
    println!("  RK4, direct sines  {:8.1} ms", 1e3 * t_direct);
    println!(
        "  RK4, EOM only      {:8.1} ms  (ship motion frozen)",
        1e3 * t_eom
    );
    println!(
        "  DOPRI5 direct      {:8.1} ms  ({steps} steps)",
        1e3 * t_dopri
    );
}
