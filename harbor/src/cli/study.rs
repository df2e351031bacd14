//! `harbor study`: the paper's questions asked again, as Markdown tables.
//!
//! - `robustness`: the verdicts of observations (i)-(iii) and the sway RMS per heading against
//!   the sway damping ratio, the duration and the number of ship motions;
//! - `linear`: the frequency-domain sigma of every coordinate against 3 h nonlinear runs;
//! - `headings`: which heading is best in the frequency domain, at sea state 3 and over a
//!   year of North Atlantic weather.

use harbor::config::{RaoSource, Scenario, ShipMotions, TrolleyMode};
use harbor::limits;
use harbor::linear::{Limit, ScatterDiagram};
use harbor::sim::study::{self, Config};
use harbor::sim::{output, scenario};
use std::fmt::Write as _;
use std::path::PathBuf;

/// The studies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Kind {
    /// Verdicts and sway against damping (0, 0.5, 1, 2 %), duration (600 s, 3 h) and ship
    /// motions (3, 6), crane6 with the trolley free.
    Robustness,
    /// Frequency-domain sigma against 3 h nonlinear runs, zeta = 2 %, sea state 3 and Hs 4 m.
    Linear,
    /// The best heading in the frequency domain: free, held and damped.
    Headings,
}

/// Arguments of `harbor study`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Which study.
    #[arg(value_enum)]
    pub kind: Kind,
    /// Seeds per case (1, 2, ..., N).
    #[arg(long, value_name = "N", default_value_t = 5)]
    pub seeds: u64,
    /// Wave components of the time-domain runs [default: 100 for robustness (the paper's),
    /// 400 for linear, to resolve the 2 % resonance].
    #[arg(long, value_name = "N")]
    pub components: Option<usize>,
    /// The long duration (s) of the robustness and linear studies.
    #[arg(long, value_name = "S", default_value_t = 10_800.0)]
    pub long: f64,
    /// WAMIT `.4` RAO file instead of the built-in vessel.
    #[arg(long, value_name = "FILE", conflicts_with = "wamit")]
    pub rao: Option<PathBuf>,
    /// WAMIT coefficient files PREFIX.1, .3, .hst, .frc instead of the built-in vessel.
    #[arg(long, value_name = "PREFIX")]
    pub wamit: Option<PathBuf>,
    /// Output directory for the Markdown.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// Runs the subcommand.
pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let seeds_n = limits::SEEDS.check("--seeds", args.seeds as f64)? as u64;
    let long = limits::DURATION.check("--long", args.long)?;
    if let Some(n) = args.components {
        limits::COMPONENTS.check("--components", n as f64)?;
    }
    let seeds: Vec<u64> = (1..=seeds_n).collect();
    let mut base = Scenario::default();
    base.crane.model = "crane6".into();
    base.output.interval = 0.1;
    if let Some(p) = &args.rao {
        base.vessel.rao = RaoSource::Wamit(p.clone());
    }
    if let Some(p) = &args.wamit {
        base.vessel.rao = RaoSource::WamitCoefficients(p.clone());
    }
    let vessel = scenario::load_vessel(&base.vessel.rao)?;
    let vessel_name = harbor::ship::RaoSource::name(&vessel);
    let started = std::time::Instant::now();
    let md = match args.kind {
        Kind::Robustness => {
            base.sea.components = args.components.unwrap_or(100);
            let mut configs = Vec::new();
            for trolley in [TrolleyMode::Free, TrolleyMode::Held] {
                for motions in [ShipMotions::Paper, ShipMotions::All] {
                    for duration in [600.0, long] {
                        for damping in [0.0, 0.005, 0.01, 0.02] {
                            configs.push(Config {
                                trolley,
                                damping,
                                duration,
                                motions,
                            });
                        }
                    }
                }
            }
            let total = configs.len();
            let results = study::robustness(&base, &vessel, &seeds, &configs, &mut |k, c| {
                eprintln!(
                    "study robustness: {}/{total}: {} trolley, zeta {} %, {} s, {} motions ({:.0} s \
                     elapsed)",
                    k + 1,
                    c.trolley,
                    100.0 * c.damping,
                    c.duration,
                    motions_name(c.motions),
                    started.elapsed().as_secs_f64()
                );
            })?;
            robustness_md(&results, &seeds, base.sea.components, &vessel_name)
        }
        Kind::Linear => {
            base.sea.components = args.components.unwrap_or(400);
            base.simulation.duration = long;
            base.crane.damping = 0.02;
            let rows = study::linear_against_time_domain(
                &base,
                &vessel,
                &seeds,
                &[TrolleyMode::Held, TrolleyMode::Free],
                &[0.88, 4.0],
                &mut |what| {
                    eprintln!(
                        "study linear: {what} ({:.0} s elapsed)",
                        started.elapsed().as_secs_f64()
                    )
                },
            )?;
            linear_md(&rows, &seeds, base.sea.components, long, &vessel_name)
        }
        Kind::Headings => {
            let scatter = ScatterDiagram::iacs_rec34_north_atlantic()?;
            let limits = vec![Limit::degrees("theta", 2.0), Limit::degrees("delta", 2.0)];
            let cases = [
                ("free, zeta 0.5 %", TrolleyMode::Free, 0.005),
                ("held, zeta 0.5 %", TrolleyMode::Held, 0.005),
                ("free, zeta 2 %", TrolleyMode::Free, 0.02),
                ("held, zeta 2 %", TrolleyMode::Held, 0.02),
            ];
            let r = study::headings(&base, &vessel, &cases, &scatter, &limits, 15.0)?;
            headings_md(&r, &vessel_name)
        }
    };
    if let Some(dir) = &args.out {
        output::ensure_dir(dir)?;
        let name = match args.kind {
            Kind::Robustness => "study-robustness.md",
            Kind::Linear => "study-linear.md",
            Kind::Headings => "study-headings.md",
        };
        output::write_text(&dir.join(name), &md)?;
    }
    super::common::print(&md)?;
    eprintln!("study done in {:.0} s", started.elapsed().as_secs_f64());
    Ok(())
}

fn motions_name(m: ShipMotions) -> &'static str {
    match m {
        ShipMotions::Paper => "3",
        ShipMotions::All => "6",
        ShipMotions::None => "0",
    }
}

fn config_cells(c: &Config) -> String {
    format!(
        "| {} | {} | {} s | {} % |",
        c.trolley,
        motions_name(c.motions),
        c.duration,
        100.0 * c.damping
    )
}

fn robustness_md(
    results: &[study::ConfigResult],
    seeds: &[u64],
    components: usize,
    vessel: &str,
) -> String {
    let mut s = format!(
        "Model crane6, vessel: {vessel}, sea state 3 (Hs 0.88 m, Tp 7.5 s, ITTC), {components} \
         wave components, RK4 at 0.01 s, seeds 1 to {}; `harbor study robustness`. A \
         configuration where a run stopped is marked, its first reason listed below the \
         verdicts.\n\n",
        seeds.len()
    );
    let Some((obs0, seas0)) = results.iter().find_map(|r| r.outcome.as_ref().ok()) else {
        s.push_str("Every configuration stopped.\n");
        return s;
    };
    let head = "| trolley | ship motions | duration | zeta |";
    let rule = |n: usize| format!("\n|---|---|---|---|{}\n", "---|".repeat(n));
    s.push_str("Verdicts (seeds where the observation holds):\n\n");
    let mut stopped: Vec<String> = Vec::new();
    s.push_str(head);
    for o in obs0 {
        let _ = write!(s, " {} |", o.id);
    }
    s.push_str(&rule(obs0.len()));
    for r in results {
        s.push_str(&config_cells(&r.config));
        match &r.outcome {
            Ok((obs, _)) => {
                for o in obs {
                    let _ = write!(s, " {}/{} |", o.held, o.seeds);
                }
            }
            Err(e) => {
                stopped.push(e.replace('|', "/"));
                let _ = write!(s, " stopped [{}] |", stopped.len());
                s.push_str(&" - |".repeat(obs0.len() - 1));
            }
        }
        s.push('\n');
    }
    if !stopped.is_empty() {
        s.push_str("\nThe first run that stopped, per configuration:\n\n");
        for (k, why) in stopped.iter().enumerate() {
            let _ = writeln!(s, "{}. {why}", k + 1);
        }
    }
    s.push_str(
        "\nSway RMS (deg), mean over the seeds: theta / delta (delta's smallest-largest over the \
         seeds):\n\n",
    );
    s.push_str(head);
    for sea in seas0 {
        let _ = write!(s, " {} ({} deg) |", sea.sea, sea.heading);
    }
    s.push_str(&rule(seas0.len()));
    for r in results {
        let Ok((_, seas)) = &r.outcome else {
            continue;
        };
        s.push_str(&config_cells(&r.config));
        for sea in seas {
            let _ = write!(
                s,
                " {:.4} / {:.4} ({:.3}-{:.3}) |",
                sea.rms_theta, sea.rms_delta, sea.delta_range.0, sea.delta_range.1
            );
        }
        s.push('\n');
    }
    s.push_str(
        "\nStationarity: RMS of the second half over the first, mean over the seeds, theta / \
         delta (1 for a stationary response):\n\n",
    );
    s.push_str(head);
    for sea in seas0 {
        let _ = write!(s, " {} |", sea.sea);
    }
    s.push_str(&rule(seas0.len()));
    for r in results {
        let Ok((_, seas)) = &r.outcome else {
            continue;
        };
        s.push_str(&config_cells(&r.config));
        // a coordinate the sea does not excite has no ratio (one rounding over another)
        let ratio = |rms: f64, r: f64| {
            if rms < study::NEGLIGIBLE_SIGMA {
                "-".to_string()
            } else {
                format!("{r:.2}")
            }
        };
        for sea in seas {
            let _ = write!(
                s,
                " {} / {} |",
                ratio(sea.rms_theta, sea.halves_theta),
                ratio(sea.rms_delta, sea.halves_delta)
            );
        }
        s.push('\n');
    }
    s
}

fn linear_md(
    rows: &[study::SigmaRow],
    seeds: &[u64],
    components: usize,
    long: f64,
    vessel: &str,
) -> String {
    let mut s = format!(
        "Model crane6, zeta = 2 %, six ship motions, vessel: {vessel}, ITTC spectrum with Tp 7.5 s; \
         frequency domain from the emitted linearization about the still ship; time domain: \
         {long} s nonlinear runs, {components} wave components, seeds 1 to {} (standard \
         deviation of each run, then the mean; range over the seeds); `harbor study linear`.\n\n\
         | trolley | Hs (m) | sea | coordinate | spectral sigma | time-domain sigma (range) | \
         time / spectral | runs stopped |\n|---|---|---|---|---|---|---|---|\n",
        seeds.len()
    );
    for r in rows {
        let time = if r.completed() == 0 {
            "no run completed".to_string()
        } else {
            format!(
                "{:.4} ({:.4}-{:.4})",
                r.time_domain, r.time_range.0, r.time_range.1
            )
        };
        let ratio = match r.ratio() {
            Some(x) => format!("{x:.3}"),
            None if r.completed() == 0 => "-".into(),
            None => format!("- (spectral below {})", study::NEGLIGIBLE_SIGMA),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} ({} deg) | {} ({}) | {:.4} | {time} | {ratio} | {} of {} |",
            r.trolley, r.hs, r.sea, r.heading, r.coordinate, r.unit, r.spectral, r.stopped, r.runs
        );
    }
    // One line per sea whose runs stopped: every coordinate of that sea shares the reason.
    let mut listed: Vec<(String, String, &str)> = Vec::new();
    for r in rows {
        let Some(why) = &r.reason else { continue };
        let key = (r.trolley.to_string(), r.hs.to_string(), r.sea);
        if listed.contains(&key) {
            continue;
        }
        if listed.is_empty() {
            s.push_str("\nRuns that stopped (the sigmas above are over the others):\n\n");
        }
        let _ = writeln!(
            s,
            "- {} trolley, Hs {} m, {} sea: {} of {}; first: {why}",
            r.trolley, r.hs, r.sea, r.stopped, r.runs
        );
        listed.push(key);
    }
    s
}

fn headings_md(cases: &[study::HeadingCase], vessel: &str) -> String {
    let mut s = format!(
        "Model crane6, six ship motions, vessel: {vessel}; sigma at sea state 3 (Hs 0.88 m, \
         Tp 7.5 s, ITTC); operability over IACS Rec. 34 North Atlantic with theta, delta <= 2 \
         deg (most probable maximum over 3 h); `harbor study headings`.\n\n| heading (deg) |",
    );
    for c in cases {
        let _ = write!(
            s,
            " {}: sigma theta / delta (deg), operability (%) |",
            c.label
        );
    }
    s.push_str("\n|---|");
    for _ in cases {
        s.push_str("---|");
    }
    s.push('\n');
    for (k, h) in cases[0].headings.iter().enumerate() {
        let _ = write!(s, "| {h} |");
        for c in cases {
            let _ = write!(
                s,
                " {:.3} / {:.3}, {:.1} |",
                c.sigma_theta[k],
                c.sigma_delta[k],
                100.0 * c.operability[k]
            );
        }
        s.push('\n');
    }
    s.push_str("\n| case | calmest heading at sea state 3 | most operable heading over a year |\n|---|---|---|\n");
    for c in cases {
        let _ = writeln!(
            s,
            "| {} | {} deg | {} deg |",
            c.label,
            c.calmest(),
            c.most_operable()
        );
    }
    s
}
