//! `harbor measured`: the held-trolley sway on a measured ship motion (Section 4).

use harbor::config::Scenario;
use harbor::sim::smoother::SavitzkyGolay;
use harbor::sim::{measured, output, scenario};
use std::path::PathBuf;

/// Arguments of `harbor measured`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Measured motion: CSV with the header t,z,phi,psi (s, m, rad, rad), uniform sampling.
    #[arg(long, value_name = "FILE")]
    pub motion: PathBuf,
    /// Scenario TOML for the crane parameters and the held position (trolley.y0).
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Savitzky-Golay half window (samples); default about 0.25 s.
    #[arg(long, value_name = "N")]
    pub half_window: Option<usize>,
    /// Savitzky-Golay polynomial order.
    #[arg(long, default_value_t = 3)]
    pub order: usize,
    /// Output directory for sway.csv, the figure and summary.json.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// Runs the subcommand.
pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let sc = match &args.config {
        Some(p) => Scenario::load(p)?,
        None => Scenario::default(),
    };
    let m = measured::read_csv(&args.motion)?;
    let mut sg = SavitzkyGolay::for_interval(m.dt);
    sg.order = args.order;
    if let Some(h) = args.half_window {
        sg.half_window = h;
    }
    let motion = measured::estimate(&m, &sg)?;
    // The held trolley: the scenario's model with its trolley held (the default, crane, held
    // at y0 is the paper's Section 4).
    let mut held_sc = sc.clone();
    held_sc.trolley.mode = Some(harbor::config::TrolleyMode::Held);
    let setup = scenario::setup(&held_sc)?;
    let record = measured::simulate_held(&*setup.model, setup.held.clone(), sc.crane.l, motion)?;
    let stats = scenario::summarize(&record);
    print!("{}", output::summary_table(&stats));
    if let Some(dir) = &args.out {
        output::ensure_dir(dir)?;
        output::write_text(&dir.join("sway.csv"), &output::csv_of_rows(&record))?;
        output::sway_figure(
            &dir.join("measured_sway"),
            &format!(
                "Held trolley on the measured motion {}",
                args.motion.display()
            ),
            &record,
        )?;
        let json = serde_json::json!({
            "motion": args.motion.display().to_string(),
            "samples": m.z.len(),
            "dt_s": output::round6(m.dt),
            "smoother": {"method": "savitzky-golay", "order": sg.order, "half_window": sg.half_window},
            "summary": output::summary_json(&stats),
        });
        output::write_text(
            &dir.join("summary.json"),
            &(serde_json::to_string_pretty(&json)? + "\n"),
        )?;
        println!("wrote {}", dir.display());
    }
    Ok(())
}
