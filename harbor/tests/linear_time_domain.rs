//! The frequency-domain response of the emitted linearization against the nonlinear
//! simulator, in CI: crane6 with the trolley held, 2 % sway damping, sea state 3 in the
//! paper's three seas; the spectral sigma of each excited coordinate agrees with the time
//! domain within the 10 %. (`harbor study linear` runs the full comparison: 3 h, five
//! seeds, both trolley modes, Hs 0.88 and 4 m, in docs/linear-analysis.md.)

use harbor::config::{RaoSource, Scenario, TrolleyMode};
use harbor::sim::{scenario, study};

#[test]
fn spectral_sigma_matches_the_nonlinear_runs_at_sea_state_3() {
    let mut base = Scenario::default();
    base.crane.model = "crane6".into();
    base.crane.damping = 0.02;
    base.sea.components = 400;
    // 1800 s, forty decay times of the 2 % damped sway (1 / (zeta w) = 45 s), one seed: the
    // start from rest and the one realization put the ratios at 0.95-0.96 (measured; at 3 h
    // over five seeds they are 1.000 +- 0.003), inside the 10 % with room, in 30 s of CI
    base.simulation.duration = 1800.0;
    base.output.interval = 0.1;
    let vessel = scenario::load_vessel(&RaoSource::Builtin).expect("the built-in vessel");
    let rows = study::linear_against_time_domain(
        &base,
        &vessel,
        &[1],
        &[TrolleyMode::Held],
        &[0.88],
        &mut |_| {},
    )
    .expect("the comparison runs");
    assert_eq!(rows.len(), 6, "theta and delta in three seas");
    let mut compared = 0;
    for r in &rows {
        assert_eq!(r.stopped, 0, "{} sea: {:?}", r.sea, r.reason);
        match r.ratio() {
            Some(ratio) => {
                println!(
                    "{} sea, {}: spectral {:.4} deg, time domain {:.4} deg, ratio {ratio:.3}",
                    r.sea, r.coordinate, r.spectral, r.time_domain
                );
                assert!(
                    (ratio - 1.0).abs() <= 0.10,
                    "{} sea, {}: time / spectral = {ratio}",
                    r.sea,
                    r.coordinate
                );
                compared += 1;
            }
            // not excited (delta in a beam sea, theta in a heading sea): zero both ways
            None => assert!(
                r.time_domain < study::NEGLIGIBLE_SIGMA,
                "{} sea, {}: spectral {} but time domain {}",
                r.sea,
                r.coordinate,
                r.spectral,
                r.time_domain
            ),
        }
    }
    assert_eq!(
        compared, 4,
        "theta in beam and quartering, delta in quartering and heading"
    );
}
