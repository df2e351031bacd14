//! Benchmark of `harbor paper`'s work: three headings x 600 s at 100 Hz (RK4, step 0.01 s),
//! 100 wave components, built-in vessel, free trolley. Target: under 1 s on 2 cores.
//! Run: `cargo bench -p harbor --bench paper`.

use harbor::config::Scenario;
use harbor::sim::eom::GeneratedCrane;
use harbor::sim::ode::{Method, integrate};
use harbor::sim::run::{CraneSystem, Direct, Stepped, TrolleyLaw};
use harbor::sim::{paper, scenario};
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
        "  three runs         {:8.1} ms  ({:.1} us per simulated second)",
        1e3 * t_all,
        1e6 * t_all / simulated
    );

    // Where the time goes, one heading, serial.
    sc.sea.heading = 45.0;
    let crane = GeneratedCrane::new(&sc.crane);
    let (t_motion, motion) = best_of(3, || scenario::ship_motion(&sc, &vessel).unwrap());
    let n = 60_000;
    let (t_run, _) = best_of(3, || scenario::run_on(&sc, &crane, &motion).unwrap());
    let (t_stepped, _) = best_of(3, || {
        let mut sys = CraneSystem {
            equations: &crane,
            motion: Stepped::new(&motion, 0.0, 0.005),
            law: TrolleyLaw::Free,
        };
        integrate(
            &mut sys,
            0.0,
            [0.0; 6],
            0.01,
            n,
            Method::Rk4 { step: 0.01 },
            |_, _| {},
        )
        .unwrap()
    });
    let (t_direct, _) = best_of(3, || {
        let mut sys = CraneSystem {
            equations: &crane,
            motion: Direct(&motion),
            law: TrolleyLaw::Free,
        };
        integrate(
            &mut sys,
            0.0,
            [0.0; 6],
            0.01,
            n,
            Method::Rk4 { step: 0.01 },
            |_, _| {},
        )
        .unwrap()
    });
    let (t_eom, _) = best_of(3, || {
        let s = motion.sample(1.0);
        let mut sys = CraneSystem {
            equations: &crane,
            motion: move |_t: f64| s,
            law: TrolleyLaw::Free,
        };
        integrate(
            &mut sys,
            0.0,
            [0.0; 6],
            0.01,
            n,
            Method::Rk4 { step: 0.01 },
            |_, _| {},
        )
        .unwrap()
    });
    let (t_dopri, stats) = best_of(3, || {
        let mut sys = CraneSystem {
            equations: &crane,
            motion: Direct(&motion),
            law: TrolleyLaw::Free,
        };
        integrate(
            &mut sys,
            0.0,
            [0.0; 6],
            0.01,
            n,
            Method::DormandPrince {
                rtol: 1e-8,
                atol: 1e-10,
                max_step: 0.1,
            },
            |_, _| {},
        )
        .unwrap()
    });
    println!("one heading (45 deg), serial:");
    println!("  sea + RAOs setup   {:8.1} ms", 1e3 * t_motion);
    println!("  run_on (+ record)  {:8.1} ms", 1e3 * t_run);
    println!("  RK4, recurrence    {:8.1} ms", 1e3 * t_stepped);
    println!("  RK4, direct sines  {:8.1} ms", 1e3 * t_direct);
    println!(
        "  RK4, EOM only      {:8.1} ms  (ship motion frozen)",
        1e3 * t_eom
    );
    println!(
        "  DOPRI5 direct      {:8.1} ms  ({} steps, {} rejected, {} evaluations)",
        1e3 * t_dopri,
        stats.steps,
        stats.rejected,
        stats.evaluations
    );
}
