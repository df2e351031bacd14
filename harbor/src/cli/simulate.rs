//! `harbor simulate`: one scenario; CSV time series, figures, and a summary.

use super::common::ScenarioArgs;
use harbor::sim::eom::GeneratedCrane;
use harbor::sim::{output, scenario};
use std::path::PathBuf;

/// Arguments of `harbor simulate`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Direction the waves travel, chi (deg): 180 heading, 45 quartering, 90 beam sea.
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub heading: Option<f64>,
    /// Seed of the random wave phases.
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// Output directory.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// Runs the subcommand.
pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let mut sc = args.scenario.scenario()?;
    if let Some(h) = args.heading {
        sc.sea.heading = h;
    }
    if let Some(s) = args.seed {
        sc.sea.seed = s;
    }
    sc.validate()
        .map_err(|e| e.message.replace("sea.heading", "sea.heading / --heading"))?;
    let vessel = scenario::load_vessel(&sc.vessel.rao)?;
    let motion = scenario::ship_motion(&sc, &vessel)?;
    let crane = GeneratedCrane::new(&sc.crane);
    let record = scenario::run_on(&sc, &crane, &motion)?;
    let stats = scenario::summarize(&record);
    output::ensure_dir(&args.out)?;
    output::write_text(&args.out.join("timeseries.csv"), &output::csv(&record))?;
    let title = format!(
        "chi = {} deg, Hs = {} m, T1 = {:.3} s, seed {}",
        sc.sea.heading,
        sc.sea.hs,
        sc.sea.mean_period(),
        sc.sea.seed
    );
    output::ship_figure(
        &args.out.join("ship_motion"),
        &format!("Ship motion, {title}"),
        &record,
    )?;
    output::sway_figure(
        &args.out.join("trolley_sway"),
        &format!("Trolley and sway ({} trolley), {title}", sc.trolley.mode),
        &record,
    )?;
    let json = serde_json::json!({
        "heading_deg": sc.sea.heading,
        "hs_m": sc.sea.hs,
        "t1_s": output::round6(sc.sea.mean_period()),
        "seed": sc.sea.seed,
        "components": sc.sea.components,
        "duration_s": sc.simulation.duration,
        "trolley": sc.trolley.mode.to_string(),
        "vessel": harbor::ship::RaoSource::name(&vessel),
        "steps": record.stats.steps,
        "rejected_steps": record.stats.rejected,
        "summary": output::summary_json(&stats),
    });
    output::write_text(
        &args.out.join("summary.json"),
        &(serde_json::to_string_pretty(&json)? + "\n"),
    )?;
    print!("{}", output::summary_table(&stats));
    println!("wrote {}", args.out.display());
    Ok(())
}
