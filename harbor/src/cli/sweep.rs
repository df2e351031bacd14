//! `harbor sweep`: headings 0-360 deg times several seeds, in parallel; polar plots and the
//! recommended heading.

use super::common::ScenarioArgs;
use harbor::plot::{self, Curve, Polar};
use harbor::sim::run::Options;
use harbor::sim::{output, scenario};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Arguments of `harbor sweep`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Heading increment (deg); must divide 360.
    #[arg(long, value_name = "DEG", default_value_t = 5.0)]
    pub step_deg: f64,
    /// Number of seeds per heading (1, 2, ..., N).
    #[arg(long, value_name = "N", default_value_t = 3)]
    pub seeds: u64,
    /// Output directory.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

const QUANTITIES: [&str; 4] = ["theta", "delta", "phi", "psi"];

/// Runs the subcommand.
pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let n_head = 360.0 / args.step_deg;
    if !(args.step_deg > 0.0 && (n_head - n_head.round()).abs() < 1e-9 && n_head <= 3600.0) {
        return Err(format!(
            "--step-deg {}: must divide 360 (at least 0.1)",
            args.step_deg
        )
        .into());
    }
    if !(1..=1000).contains(&args.seeds) {
        return Err(format!("--seeds {}: expected 1 to 1000", args.seeds).into());
    }
    let base = args.scenario.scenario()?;
    let vessel = scenario::load_vessel(&base.vessel.rao)?;
    let setup = scenario::setup(&base)?;
    let headings: Vec<f64> = (0..n_head.round() as usize)
        .map(|k| k as f64 * args.step_deg)
        .collect();
    let jobs: Vec<(usize, u64)> = (0..headings.len())
        .flat_map(|i| (1..=args.seeds).map(move |s| (i, s)))
        .collect();
    let bar = ProgressBar::new(jobs.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {elapsed} elapsed, eta {eta}")
            .map_err(|e| e.to_string())?,
    );
    let results: Result<Vec<[f64; 4]>, String> = jobs
        .par_iter()
        .map(|&(i, seed)| {
            let mut sc = base.clone();
            sc.sea.heading = headings[i];
            sc.sea.seed = seed;
            let motion = scenario::ship_motion(&sc, &vessel)?;
            let rec = scenario::run_on(&sc, &motion, Options::default())
                .map_err(|e| format!("heading {} deg, seed {seed}: {e}", headings[i]))?;
            let st = scenario::summarize(&rec);
            bar.inc(1);
            Ok(QUANTITIES.map(|q| scenario::stat(&st, q).map_or(0.0, |s| s.rms)))
        })
        .collect();
    bar.finish_and_clear();
    let results = results?;
    // Mean over seeds per heading.
    let s = args.seeds as usize;
    let mean: Vec<[f64; 4]> = (0..headings.len())
        .map(|i| {
            let mut m = [0.0; 4];
            for r in &results[i * s..(i + 1) * s] {
                for k in 0..4 {
                    m[k] += r[k] / s as f64;
                }
            }
            m
        })
        .collect();
    let total: Vec<f64> = mean.iter().map(|m| m[0].hypot(m[1])).collect();
    let best = total
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, _)| i)
        .ok_or("no headings")?;
    output::ensure_dir(&args.out)?;
    let mut csv =
        String::from("heading_deg,seed,rms_theta_deg,rms_delta_deg,rms_roll_deg,rms_pitch_deg\n");
    for (&(i, seed), r) in jobs.iter().zip(&results) {
        let _ = writeln!(
            csv,
            "{},{seed},{},{},{},{}",
            headings[i], r[0], r[1], r[2], r[3]
        );
    }
    output::write_text(&args.out.join("sweep.csv"), &csv)?;
    let series = |k: usize| mean.iter().map(|m| m[k]).collect::<Vec<_>>();
    let charts = vec![
        (
            "RMS sway (deg)".to_string(),
            vec![
                Curve {
                    label: "longitudinal theta".into(),
                    values: series(0),
                },
                Curve {
                    label: "lateral delta".into(),
                    values: series(1),
                },
            ],
        ),
        (
            "RMS ship motion (deg)".to_string(),
            vec![
                Curve {
                    label: "roll phi".into(),
                    values: series(2),
                },
                Curve {
                    label: "pitch psi".into(),
                    values: series(3),
                },
            ],
        ),
    ];
    let title = format!(
        "RMS against wave heading chi (mean of {} seeds, {} s each); recommended {} deg",
        args.seeds, base.simulation.duration, headings[best]
    );
    plot::write(
        &args.out.join("sweep_polar"),
        &Polar {
            title: &title,
            headings_deg: &headings,
            charts: &charts,
        },
    )?;
    let json = serde_json::json!({
        "seeds": args.seeds,
        "duration_s": base.simulation.duration,
        "model": base.crane.model,
        "trolley": setup.trolley.to_string(),
        "recommended_heading_deg": headings[best],
        "criterion": "smallest mean RMS of sqrt(theta^2 + delta^2) over the seeds",
        "headings": headings.iter().zip(&mean).map(|(h, m)| serde_json::json!({
            "heading_deg": h, "rms_theta_deg": output::round6(m[0]), "rms_delta_deg": output::round6(m[1]),
            "rms_roll_deg": output::round6(m[2]), "rms_pitch_deg": output::round6(m[3]),
        })).collect::<Vec<_>>(),
    });
    output::write_text(
        &args.out.join("sweep.json"),
        &(serde_json::to_string_pretty(&json)? + "\n"),
    )?;
    println!(
        "recommended heading: {} deg (RMS total sway {:.4} deg); wrote {}",
        headings[best],
        total[best],
        args.out.display()
    );
    Ok(())
}
