//! `harbor simulate`: one scenario; CSV time series, figures, and a summary.

use super::common::{self, Progress, ScenarioArgs, SeaFlags};
use harbor::sim::run::Options;
use harbor::sim::{output, scenario};
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `harbor simulate`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Direction the waves travel, chi (deg): 180 heading, 45 quartering, 90 beam sea
    /// [default: 180].
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub heading: Option<f64>,
    /// Seed of the random wave phases [default: 1].
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// Output directory.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// Runs the subcommand.
pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let sea = SeaFlags {
        heading: args.heading,
        seed: args.seed,
    };
    let sc = args.scenario.scenario_with(sea)?;
    let setup = args.scenario.setup(&sc, sea)?;
    let progress = Progress::fraction("simulate")?;
    progress.stage(Some("preparing the vessel"));
    let vessel = args.scenario.vessel(&sc)?;
    progress.stage(None);
    let motion = scenario::ship_motion(&sc, &vessel)?;
    let controller = args.scenario.controller(&sc, &setup, &motion, sea)?;
    output::ensure_dir(&args.out)?;
    let csv_path = args.out.join("timeseries.csv");
    let file = std::fs::File::create(&csv_path)
        .map_err(|e| format!("cannot write {}: {e}", csv_path.display()))?;
    let mut csv = std::io::BufWriter::new(file);
    let mut report = |f: f64| progress.set_fraction(f);
    let record = scenario::run_setup(
        &sc,
        &setup,
        controller,
        &motion,
        Options {
            csv: Some(&mut csv),
            progress: Some(&mut report),
            ..Options::default()
        },
    )?;
    csv.flush()
        .map_err(|e| format!("cannot write {}: {e}", csv_path.display()))?;
    progress.finish();
    let stats = scenario::summarize(&record);
    let title = format!(
        "{}, chi = {} deg, Hs = {} m, T1 = {:.3} s, seed {}",
        sc.crane.model,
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
        &format!("Trolley and sway ({} trolley), {title}", setup.trolley),
        &record,
    )?;
    let mut json = common::settings_json(&sc, &setup, &vessel);
    if let Some(o) = json.as_object_mut() {
        let config = args
            .scenario
            .config
            .as_ref()
            .map(|p| p.display().to_string());
        o.insert("config".into(), serde_json::json!(config));
        o.insert("heading_deg".into(), serde_json::json!(sc.sea.heading));
        o.insert("seed".into(), serde_json::json!(sc.sea.seed));
        o.insert("steps".into(), serde_json::json!(record.ode.steps));
        o.insert(
            "rejected_steps".into(),
            serde_json::json!(record.ode.rejected),
        );
        o.insert("summary".into(), output::summary_json(&stats));
    }
    output::write_text(
        &args.out.join("summary.json"),
        &(serde_json::to_string_pretty(&json)? + "\n"),
    )?;
    common::print(&format!(
        "{}wrote {}\n",
        output::summary_table(&stats),
        args.out.display()
    ))?;
    Ok(())
}
