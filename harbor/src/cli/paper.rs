//! `harbor paper`: the paper's Section 3 in one command.

use super::common::{self, Progress, ScenarioArgs, SeaFlags, check_count};
use harbor::config::Scenario;
use harbor::limits;
use harbor::ship::Vessel;
use harbor::sim::paper::{self, Case, Observation, SEAS, TABLE};
use harbor::sim::run::Options;
use harbor::sim::{output, scenario};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Arguments of `harbor paper`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Number of seeds (1, 2, ..., N); the figures show seed 1.
    #[arg(long, value_name = "N", default_value_t = 5)]
    pub seeds: u64,
    /// Output directory.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

const LABELS: [(&str, &str); 6] = [
    ("z", "heave (m)"),
    ("phi", "roll (deg)"),
    ("psi", "pitch (deg)"),
    ("y", "trolley y (m)"),
    ("theta", "theta (deg)"),
    ("delta", "delta (deg)"),
];

fn markdown(cases: &[Case], obs: &[Observation], seeds: u64, command: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Made by `{command}`. RMS / maximum magnitude, mean over seeds 1 to {seeds}.\n"
    );
    s.push_str("| sea (chi) |");
    for (_, l) in LABELS {
        let _ = write!(s, " {l} |");
    }
    s.push_str("\n|---|");
    for _ in LABELS {
        s.push_str("---|");
    }
    s.push('\n');
    for (sea, chi, _, _) in SEAS {
        let _ = write!(s, "| {sea} ({chi:.0} deg) |");
        for name in TABLE {
            let (r, m) = paper::mean_stat(cases, sea, name);
            let _ = write!(s, " {r:.4} / {m:.4} |");
        }
        s.push('\n');
    }
    s.push_str("\n| observation | claim | seeds where it holds | verdict |\n|---|---|---|---|\n");
    for o in obs {
        let _ = writeln!(
            s,
            "| {} | {} | {} of {} | {} |",
            o.id,
            o.claim,
            o.held,
            o.seeds,
            o.verdict()
        );
    }
    s
}

fn html(md_table: &str, figures: &[(String, String)]) -> String {
    let mut s = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>Mobile harbor crane: Section 3 reproduced</title>\n<style>\n\
         body { font-family: sans-serif; max-width: 1100px; margin: 2em auto; }\n\
         table { border-collapse: collapse; margin: 1em 0; }\n\
         td, th { border: 1px solid #bbb; padding: 4px 8px; }\n\
         img { width: 100%; border: 1px solid #ddd; }\n</style>\n</head>\n<body>\n\
         <h1>Ship motion and load sway in heading, quartering and beam seas</h1>\n",
    );
    // The markdown tables, as HTML tables.
    let mut in_table = false;
    for line in md_table.lines() {
        if line.starts_with('|') {
            if line.starts_with("|---") {
                continue;
            }
            if !in_table {
                s.push_str("<table>\n");
                in_table = true;
            }
            s.push_str("<tr>");
            for cell in line.trim_matches('|').split('|') {
                let _ = write!(s, "<td>{}</td>", escape(cell.trim()));
            }
            s.push_str("</tr>\n");
        } else {
            if in_table {
                s.push_str("</table>\n");
                in_table = false;
            }
            if !line.trim().is_empty() {
                let _ = writeln!(s, "<p>{}</p>", escape(line).replace('`', ""));
            }
        }
    }
    if in_table {
        s.push_str("</table>\n");
    }
    for (caption, file) in figures {
        let _ = writeln!(
            s,
            "<figure><img src=\"{file}\" alt=\"{0}\"><figcaption>{0}</figcaption></figure>",
            escape(caption)
        );
    }
    s.push_str("</body>\n</html>\n");
    s
}

fn escape(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// [`paper::run_cases`] with progress: every (sea, seed) pair in parallel, the record kept
/// for the first seed (the figures).
fn run_cases(
    base: &Scenario,
    vessel: &Vessel,
    seeds: &[u64],
    progress: &Progress,
) -> Result<Vec<Case>, String> {
    let jobs: Vec<(usize, u64)> = (0..SEAS.len())
        .flat_map(|i| seeds.iter().map(move |&s| (i, s)))
        .collect();
    jobs.par_iter()
        .map(|&(i, seed)| {
            let (sea, heading, _, _) = SEAS[i];
            let mut sc = base.clone();
            sc.sea.heading = heading;
            sc.sea.seed = seed;
            let motion = scenario::ship_motion(&sc, vessel)?;
            let record = scenario::run_on(&sc, &motion, Options::default())
                .map_err(|e| format!("{sea} sea, seed {seed}: {e}"))?;
            let stats = scenario::summarize(&record);
            progress.inc();
            Ok(Case {
                sea,
                heading,
                seed,
                stats,
                record: (seed == seeds[0]).then_some(record),
            })
        })
        .collect()
}

fn file_name(p: &Path) -> String {
    p.file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Runs the subcommand.
pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    check_count(limits::SEEDS, "--seeds", args.seeds)?;
    let base = args.scenario.scenario()?;
    let setup = args.scenario.setup(&base, SeaFlags::default())?;
    let seeds: Vec<u64> = (1..=args.seeds).collect();
    let progress = Progress::runs("paper", (SEAS.len() * seeds.len()) as u64)?;
    progress.stage(Some("preparing the vessel"));
    let vessel = args.scenario.vessel(&base)?;
    progress.stage(None);
    let cases = run_cases(&base, &vessel, &seeds, &progress)?;
    progress.finish();
    let trolley = setup.trolley;
    let obs = paper::observations(&cases, &seeds);
    output::ensure_dir(&args.out)?;
    let mut figures = Vec::new();
    for (sea, chi, fig_ship, fig_sway) in SEAS {
        let case = cases
            .iter()
            .find(|c| c.sea == sea && c.record.is_some())
            .ok_or("no record kept for the figures")?;
        let record = case.record.as_ref().ok_or("no record kept")?;
        let what = format!("{sea} sea (chi = {chi:.0} deg), seed {}", case.seed);
        let caption = format!("Fig. {fig_ship}: ship motions (heave, roll, pitch), {what}");
        let png = output::ship_figure(
            &args.out.join(format!("fig{fig_ship}_ship_{sea}")),
            &caption,
            record,
        )?;
        figures.push((caption, file_name(&png)));
        let caption =
            format!("Fig. {fig_sway}: trolley ({trolley} trolley) and sway of the payload, {what}");
        let png = output::sway_figure(
            &args.out.join(format!("fig{fig_sway}_sway_{sea}")),
            &caption,
            record,
        )?;
        figures.push((caption, file_name(&png)));
    }
    figures.sort_by_key(|(c, _)| {
        c.split(':')
            .next()
            .and_then(|f| f.trim_start_matches("Fig. ").parse::<u32>().ok())
            .unwrap_or(0)
    });
    let mut command = String::from("harbor paper");
    if let Some(p) = &args.scenario.rao {
        let _ = write!(command, " --rao {}", p.display());
    }
    if let Some(p) = &args.scenario.wamit {
        let _ = write!(command, " --wamit {}", p.display());
    }
    if args.seeds != 5 {
        let _ = write!(command, " --seeds {}", args.seeds);
    }
    command.push_str(" --out DIR");
    let md = markdown(&cases, &obs, args.seeds, &command);
    output::write_text(&args.out.join("paper.md"), &md)?;
    output::write_text(&args.out.join("index.html"), &html(&md, &figures))?;
    let mut json = common::settings_json(&base, &setup, &vessel);
    let study = serde_json::json!({
        "seeds": seeds,
        "cases": cases.iter().map(|c| serde_json::json!({
            "sea": c.sea, "heading_deg": c.heading, "seed": c.seed,
            "summary": output::summary_json(&c.stats),
        })).collect::<Vec<_>>(),
        "observations": obs.iter().map(|o| serde_json::json!({
            "id": o.id, "claim": o.claim, "held": o.held, "seeds": o.seeds,
            "verdict": o.verdict(),
        })).collect::<Vec<_>>(),
    });
    if let (Some(o), serde_json::Value::Object(study)) = (json.as_object_mut(), study) {
        o.extend(study);
    }
    output::write_text(
        &args.out.join("paper.json"),
        &(serde_json::to_string_pretty(&json)? + "\n"),
    )?;
    common::print(&format!(
        "{md}\nwrote {}\n",
        args.out.join("index.html").display()
    ))?;
    Ok(())
}
