//! `harbor simulate`: one scenario; CSV time series, figures, and a summary.

use super::common::{ScenarioArgs, name_flags};
use harbor::sim::run::Options;
use harbor::sim::{output, scenario};
use std::io::Write;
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
    sc.validate().map_err(|e| name_flags(&e.message))?;
    let setup = scenario::setup(&sc)?;
    let vessel = scenario::load_vessel(&sc.vessel.rao)?;
    let motion = scenario::ship_motion(&sc, &vessel)?;
    output::ensure_dir(&args.out)?;
    let csv_path = args.out.join("timeseries.csv");
    let file = std::fs::File::create(&csv_path)
        .map_err(|e| format!("cannot write {}: {e}", csv_path.display()))?;
    let mut csv = std::io::BufWriter::new(file);
    let controller = scenario::controller(&sc, &setup)?;
    let record = scenario::run_setup(
        &sc,
        &setup,
        controller,
        &motion,
        Options {
            csv: Some(&mut csv),
            ..Options::default()
        },
    )?;
    csv.flush()
        .map_err(|e| format!("cannot write {}: {e}", csv_path.display()))?;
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
    let json = serde_json::json!({
        "model": sc.crane.model,
        "heading_deg": sc.sea.heading,
        "hs_m": sc.sea.hs,
        "t1_s": output::round6(sc.sea.mean_period()),
        "seed": sc.sea.seed,
        "components": sc.sea.components,
        "duration_s": sc.simulation.duration,
        "trolley": setup.trolley.to_string(),
        "vessel": harbor::ship::RaoSource::name(&vessel),
        "steps": record.ode.steps,
        "rejected_steps": record.ode.rejected,
        "summary": output::summary_json(&stats),
    });
    output::write_text(
        &args.out.join("summary.json"),
        &(serde_json::to_string_pretty(&json)? + "\n"),
    )?;
    let mut out = std::io::stdout().lock();
    write!(out, "{}", output::summary_table(&stats))?;
    writeln!(out, "wrote {}", args.out.display())?;
    Ok(())
}
