//! Benchmark of a full operability study (`harbor::linear`): 72 headings x the IACS Rec. 34
//! North Atlantic scatter diagram (17 Hs x 18 Tz classes) on the built-in vessel, for a
//! 3-coordinate and a 6-coordinate linear model, against the time-domain estimate of the same
//! study with the nonlinear simulator. Target: the analysis under 0.1 s on 2 cores once the
//! ship's RAOs are loaded. Run: `cargo bench -p harbor --bench linear`.
//!
//! The 3-coordinate model is crane6 (free trolley, Table 1, sway damping ratio 2 %) from the
//! generated crate's emitted linearization about the still ship. The 6-coordinate model is a
//! synthetic damped chain driven by all six ship motions: the cost depends on the sizes, not on
//! the values.

use harbor::config::Scenario;
use harbor::linear::{
    Channel, Limit, LinearModel, OperabilitySpec, RaoGrid, ScatterDiagram, operability,
    operability_on, study_grid,
};
use harbor::ship::{BuiltinVessel, RaoSource, RaoTable, Vessel};
use harbor::sim::linearize::still_linear_model;
use harbor::sim::run::Options;
use harbor::sim::scenario;
use nalgebra::DMatrix;
use std::path::PathBuf;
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

/// crane6 (six ship motions, trolley free, Table 1) linearized by the generated crate about
/// the still ship, the sway damped at 2 % (b from the damping ratio): the emitted, symbolically
/// derived Jacobians.
fn linearized_crane() -> LinearModel {
    let mut sc = Scenario::default();
    sc.crane.model = "crane6".into();
    sc.crane.damping = 0.02;
    let setup = scenario::setup(&sc).expect("the scenario's model");
    still_linear_model(&*setup.model, &setup.held, sc.crane.l).expect("the still linearization")
}

/// A synthetic 6-coordinate damped chain (natural periods 4-17 s, 2-5 % damping) driven by
/// the six ship motions through fixed pseudo-random input matrices.
fn chain6() -> LinearModel {
    let n = 6;
    let mut seed = 0x9e37_79b9_7f4a_7c15u64;
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    for j in 0..n {
        a[(j, n + j)] = 1.0;
        let w = 0.35 + 0.2 * j as f64;
        a[(n + j, j)] = -w * w;
        a[(n + j, n + j)] = -2.0 * (0.02 + 0.006 * j as f64) * w;
        if j + 1 < n {
            a[(n + j, j + 1)] = 0.05;
            a[(n + j + 1, j)] = 0.05;
        }
    }
    let e = [0, 1, 2]
        .map(|_| DMatrix::from_fn(2 * n, 6, |i, _| if i < n { 0.0 } else { 0.02 * rnd() }));
    let model = LinearModel::new(
        (0..n)
            .map(|j| Channel::new(&format!("q{}", j + 1), "rad", "synthetic"))
            .collect(),
        Channel::ship_motions(),
        a,
        e,
    )
    .expect("a well-formed model");
    model.stable_poles().expect("stable chain");
    model
}

fn main() {
    let (t_vessel, vessel) = best_of(1, BuiltinVessel::new);
    let rao = |w: f64, b: f64| vessel.rao6(w, b);
    let sd = ScatterDiagram::iacs_rec34_north_atlantic().expect("shipped table");
    println!(
        "operability study: 72 headings x {} ({} Hs x {} Tz classes, {} occupied), built-in \
         vessel (built in {:.0} ms, once per process)",
        sd.name,
        sd.hs.len(),
        sd.periods.len(),
        sd.occupied_cells(),
        1e3 * t_vessel
    );
    let crane = linearized_crane();
    let chain = chain6();
    // The sway only: the free trolley's position has a pole at zero frequency (no restoring
    // force along the boom), so its statistic depends on how far down the band reaches.
    let crane_spec = OperabilitySpec::new(vec![
        Limit::degrees("theta", 1.0),
        Limit::degrees("delta", 1.0),
    ]);
    let chain_spec = OperabilitySpec::new(
        (1..=6)
            .map(|j| Limit::degrees(&format!("q{j}"), 2.0))
            .collect(),
    );
    let mut analysis = Vec::new();
    for (name, model, spec) in [
        ("3 coordinates (crane6)", &crane, &crane_spec),
        ("6 coordinates (chain)", &chain, &chain_spec),
    ] {
        let grid = study_grid(model, &spec.grid).expect("grid");
        let (t_rao, raos) = best_of(3, || {
            RaoGrid::evaluate(&rao, &grid.omega, &spec.headings_deg).expect("RAOs")
        });
        let (t_on, r) = best_of(7, || {
            operability_on(model, &raos, &sd, spec).expect("study on tabulated RAOs")
        });
        let (t_full, r_full) = best_of(2, || operability(model, &rao, &sd, spec).expect("study"));
        assert_eq!(
            r, r_full,
            "tabulated and evaluated RAOs give the same study"
        );
        println!("{name}: {} frequencies", grid.len());
        let modes: Vec<String> = r
            .poles
            .iter()
            .filter(|p| p.im > 0.0)
            .map(|p| format!("{:.3} rad/s {:.1} %", p.im, 100.0 * p.damping_ratio))
            .collect();
        println!("  modes: {}", modes.join(", "));
        println!(
            "  analysis, RAOs loaded    {:8.2} ms  (target < 100 ms: {})",
            1e3 * t_on,
            if t_on < 0.1 { "met" } else { "NOT met" }
        );
        println!(
            "  ship RAOs on the grid    {:8.2} ms  ({} x {} built-in rao6 calls)",
            1e3 * t_rao,
            spec.headings_deg.len(),
            grid.len()
        );
        println!("  whole study, RAOs inside {:8.2} ms", 1e3 * t_full);
        let best = r
            .operability
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .expect("72 headings");
        println!(
            "  operability: head sea {:.1} %, beam sea {:.1} %, quartering (45 deg) {:.1} %; \
             best {:.1} % at {} deg",
            100.0 * r.operability[36],
            100.0 * r.operability[18],
            100.0 * r.operability[9],
            100.0 * best.1,
            r.headings_deg[best.0]
        );
        analysis.push((t_on, t_rao));
    }

    // The same 3-coordinate study on the WAMIT table of the semi-submersible (all six motions;
    // interpolated, so cheap to evaluate), where the data are present.
    let wamit = match std::env::var_os("HARBOR_WAMIT_DIR") {
        Some(d) => PathBuf::from(d),
        None => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/mss-semisub"),
    }
    .join("semisub.4");
    if let Ok(table) = RaoTable::from_file(&wamit) {
        let rao6 = |w: f64, b: f64| table.rao(w, b).to_array();
        let (t, r) = best_of(5, || {
            operability(&crane, &rao6, &sd, &crane_spec).expect("study on the WAMIT table")
        });
        println!(
            "3 coordinates on the WAMIT table semisub.4: whole study, RAOs inside {:.2} ms; \
             operability head sea {:.1} %, beam sea {:.1} %",
            1e3 * t,
            100.0 * r.operability[36],
            100.0 * r.operability[18]
        );
    } else {
        println!(
            "(WAMIT table {} absent: set HARBOR_WAMIT_DIR)",
            wamit.display()
        );
    }

    // The time-domain estimate: one sea state of 600 s at 100 Hz (RK4, 100 components, built-in
    // vessel, free trolley, recorded every step), scaled to 3 h per sea state and to every
    // occupied cell at every heading, one realization each.
    let mut sc = Scenario::default();
    sc.simulation.duration = 600.0;
    sc.simulation.step = 0.01;
    sc.output.interval = 0.01;
    sc.sea.components = 100;
    let v = Vessel::Builtin(Box::new(vessel.clone()));
    let (t600, _) = best_of(3, || {
        let motion = scenario::ship_motion(&sc, &v).expect("ship motion");
        scenario::run_on(&sc, &motion, Options::default()).expect("run")
    });
    let runs = 72.0 * sd.occupied_cells() as f64;
    let t_td = t600 * (10_800.0 / 600.0) * runs;
    println!(
        "time domain: one 600 s run {:.1} ms; 3 h per sea state x 72 headings x {} occupied \
         cells = {:.0} runs: {:.0} s serial, {:.0} s on 2 cores",
        1e3 * t600,
        sd.occupied_cells(),
        runs,
        t_td,
        t_td / 2.0
    );
    println!(
        "ratio time domain (2 cores) / frequency domain, 3 coordinates: {:.1e} with the RAOs \
         loaded, {:.0} counting the built-in vessel's RAO evaluation",
        t_td / 2.0 / analysis[0].0,
        t_td / 2.0 / (analysis[0].0 + analysis[0].1)
    );
}
