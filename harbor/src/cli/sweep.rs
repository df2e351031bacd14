//! `harbor sweep`: headings 0-360 deg times several seeds, in parallel; polar plots and the
//! recommended heading.

use super::common::{self, Progress, ScenarioArgs, SeaFlags, check_count, check_flag};
use harbor::limits;
use harbor::plot::{self, Curve, Mark, MarkedPolar, Polar};
use harbor::sim::run::{Options, time_decimals};
use harbor::sim::{output, scenario};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Arguments of `harbor sweep`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Heading increment (deg); must divide 360.
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 5.0,
        allow_negative_numbers = true
    )]
    pub step_deg: f64,
    /// Number of seeds per heading (1, 2, ..., N).
    #[arg(long, value_name = "N", default_value_t = 3)]
    pub seeds: u64,
    /// Output directory.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

const QUANTITIES: [&str; 4] = ["theta", "delta", "phi", "psi"];

/// The headings 0, step, 2 step, ... below 360 deg, each the double nearest to its decimal
/// value (0.3, not 0.30000000000000004), so that they print and compare as written.
fn headings(step: f64) -> Vec<f64> {
    let n = (360.0 / step).round() as usize;
    let scale = 10f64.powi(time_decimals(step) as i32);
    (0..n)
        .map(|k| (k as f64 * step * scale).round() / scale)
        .collect()
}

/// Runs the subcommand.
pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let step = check_flag(limits::HEADING_STEP, "--step-deg", args.step_deg)?;
    let n_head = 360.0 / step;
    if (n_head - n_head.round()).abs() > 1e-9 * n_head {
        return Err(format!(
            "--step-deg = {}: must divide 360 (e.g. 1, 2.5, 5, 7.5, 10, 15, 30)",
            limits::readable(step)
        )
        .into());
    }
    check_count(limits::SEEDS, "--seeds", args.seeds)?;
    let base = args.scenario.scenario()?;
    let setup = args.scenario.setup(&base, SeaFlags::default())?;
    let headings = headings(step);
    let decimals = time_decimals(step);
    let jobs: Vec<(usize, u64)> = (0..headings.len())
        .flat_map(|i| (1..=args.seeds).map(move |s| (i, s)))
        .collect();
    let progress = Progress::runs("sweep", jobs.len() as u64)?;
    progress.stage(Some("preparing the vessel"));
    let vessel = args.scenario.vessel(&base)?;
    progress.stage(None);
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
            progress.inc();
            let mut r = [0.0; 4];
            for (v, q) in r.iter_mut().zip(QUANTITIES) {
                *v = scenario::stat(&st, q)
                    .ok_or_else(|| format!("model `{}` records no {q}", base.crane.model))?
                    .rms;
            }
            Ok(r)
        })
        .collect();
    progress.finish();
    let results = results?;
    // Per heading, the mean over seeds of the RMS of each quantity and of the total sway
    // sqrt(theta^2 + delta^2), whose RMS over a run is hypot(RMS theta, RMS delta).
    let s = args.seeds as usize;
    let mut mean = vec![[0.0; 4]; headings.len()];
    let mut total = vec![0.0; headings.len()];
    for (i, (m, t)) in mean.iter_mut().zip(&mut total).enumerate() {
        for r in &results[i * s..(i + 1) * s] {
            for k in 0..4 {
                m[k] += r[k] / s as f64;
            }
            *t += r[0].hypot(r[1]) / s as f64;
        }
    }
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
            "{:.*},{seed},{:?},{:?},{:?},{:?}",
            decimals, headings[i], r[0], r[1], r[2], r[3]
        );
    }
    // Values with every digit, in exponent form when tiny (`{:?}`): 5.4e-17, not 17 zeros.
    output::write_text(&args.out.join("sweep.csv"), &csv)?;
    let series = |k: usize| mean.iter().map(|m| m[k]).collect::<Vec<_>>();
    let curve = |label: &str, values: Vec<f64>| Curve {
        label: label.into(),
        values,
    };
    let charts = [
        (
            "RMS total sway sqrt(theta^2 + delta^2) (deg)".to_string(),
            vec![curve("total sway", total.clone())],
        ),
        (
            "RMS longitudinal sway theta (deg)".to_string(),
            vec![curve("theta", series(0))],
        ),
        (
            "RMS lateral sway delta (deg)".to_string(),
            vec![curve("delta", series(1))],
        ),
        (
            "RMS ship motion (deg)".to_string(),
            vec![curve("roll phi", series(2)), curve("pitch psi", series(3))],
        ),
    ];
    let best_heading = headings[best];
    let title = format!(
        "RMS against wave heading chi: {} model, {} trolley, mean of {} seed{}, {} s each",
        base.crane.model,
        setup.trolley,
        args.seeds,
        if args.seeds == 1 { "" } else { "s" },
        limits::readable(base.simulation.duration)
    );
    plot::write(
        &args.out.join("sweep_polar"),
        &MarkedPolar {
            polar: Polar {
                title: &title,
                headings_deg: &headings,
                charts: &charts,
            },
            mark: Mark {
                heading_deg: best_heading,
                label: format!("recommended {best_heading}°"),
                on_chart: 0,
            },
        },
    )?;
    let mut json = common::settings_json(&base, &setup, &vessel);
    let study = serde_json::json!({
        "seeds": args.seeds,
        "step_deg": step,
        "recommended_heading_deg": best_heading,
        "criterion": "smallest mean over the seeds of the RMS of sqrt(theta^2 + delta^2)",
        "headings": headings.iter().zip(&mean).zip(&total).map(|((h, m), t)| serde_json::json!({
            "heading_deg": h, "rms_total_sway_deg": output::round6(*t),
            "rms_theta_deg": output::round6(m[0]), "rms_delta_deg": output::round6(m[1]),
            "rms_roll_deg": output::round6(m[2]), "rms_pitch_deg": output::round6(m[3]),
        })).collect::<Vec<_>>(),
    });
    if let (Some(o), serde_json::Value::Object(study)) = (json.as_object_mut(), study) {
        o.extend(study);
    }
    output::write_text(
        &args.out.join("sweep.json"),
        &(serde_json::to_string_pretty(&json)? + "\n"),
    )?;
    common::print(&format!(
        "recommended heading: {best_heading} deg (RMS total sway {:.4} deg); wrote {}\n",
        total[best],
        args.out.display()
    ))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn headings_are_exact_decimals() {
        let h = headings(0.1);
        assert_eq!(h.len(), 3600);
        assert_eq!(h[3], 0.3);
        assert_eq!(format!("{}", h[3599]), "359.9");
        assert_eq!(headings(7.5)[3], 22.5);
        assert_eq!(headings(90.0), [0.0, 90.0, 180.0, 270.0]);
    }
}
