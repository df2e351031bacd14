//! `harbor measured`: the held-trolley sway on a measured ship motion (Section 4).

use super::common::{self, check_count};
use harbor::config::Scenario;
use harbor::limits;
use harbor::sim::run::{Record, csv_header, time_decimals};
use harbor::sim::smoother::SavitzkyGolay;
use harbor::sim::{measured, output, scenario};
use std::fmt::Write as _;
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
    /// Savitzky-Golay half window (samples) [default: about 0.25 s of samples].
    #[arg(long, value_name = "N")]
    pub half_window: Option<u64>,
    /// Savitzky-Golay polynomial order, 2 to 6.
    #[arg(long, value_name = "N", default_value_t = 3)]
    pub order: u64,
    /// Output directory for sway.csv, the figure and summary.json.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// The record as CSV, times printed to the decimals of the start and the sample interval
/// (`0.35`, not `0.35000000000000003`): row k of the record is the sample at t0 + k dt.
fn csv_of(record: &Record, t0: f64, dt: f64) -> String {
    let decimals = time_decimals(dt).max(time_decimals(t0));
    let mut s = csv_header(&record.channels);
    s.push('\n');
    for (k, row) in record.rows.iter().enumerate() {
        let t = t0 + (k * record.stride) as f64 * dt;
        let _ = write!(s, "{t:.decimals$}");
        for v in &row[1..] {
            // Every digit, in exponent form when tiny: 5.4e-17, not 17 zeros.
            let _ = write!(s, ",{v:?}");
        }
        s.push('\n');
    }
    s
}

/// Runs the subcommand.
pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let order = check_count(limits::SMOOTHER_ORDER, "--order", args.order)?;
    let half_window = args
        .half_window
        .map(|h| check_count(limits::SMOOTHER_HALF_WINDOW, "--half-window", h))
        .transpose()?;
    let sc = match &args.config {
        Some(p) => Scenario::load(p)?,
        None => Scenario::default(),
    };
    let m = measured::read_csv(&args.motion)?;
    let mut sg = SavitzkyGolay::for_interval(m.dt);
    sg.order = order as usize;
    if let Some(h) = half_window {
        sg.half_window = h as usize;
    }
    let motion = measured::estimate(&m, &sg)?;
    // The held trolley: the scenario's model with its trolley held (the default, crane, held
    // at y0 is the paper's Section 4).
    let mut held_sc = sc.clone();
    held_sc.trolley.mode = Some(harbor::config::TrolleyMode::Held);
    let setup = scenario::setup(&held_sc)?;
    let record = measured::simulate_held(&*setup.model, setup.held.clone(), sc.crane.l, motion)?;
    let stats = scenario::summarize(&record);
    // The files first: a closed standard output loses the report, not the results.
    let mut report = output::summary_table(&stats);
    if let Some(dir) = &args.out {
        output::ensure_dir(dir)?;
        output::write_text(&dir.join("sway.csv"), &csv_of(&record, m.t0, m.dt))?;
        output::sway_figure(
            &dir.join("measured_sway"),
            &format!(
                "Held trolley on the measured motion {}",
                args.motion.display()
            ),
            &record,
        )?;
        let json = serde_json::json!({
            "harbor_version": env!("CARGO_PKG_VERSION"),
            "model": setup.model.name(),
            "parameters": common::parameters_json(&*setup.model),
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
        let _ = writeln!(report, "wrote {}", dir.display());
    }
    common::print(&report)?;
    Ok(())
}
