//! `harbor control`: the anti-sway controllers in a random sea, side by side. Per heading and
//! seed the same sea is run with the drives held, the travel servo (`pd`), the LQR designed
//! from the emitted linearization, and the LQR with the ship-motion feedforward (exact and
//! measured); the table gives sway, travel and force, and the reduction against the held
//! drives. `--move` runs point-to-point moves instead (unshaped, ZV-shaped, LQR tracking), in
//! calm water and in the sea, and reports the residual sway after the move.

use super::common::{self, Progress, ScenarioArgs, SeaFlags, check_count};
use harbor::config::{ControlMode, Feedforward, Scenario, ShaperName, ShipMotions};
use harbor::limits;
use harbor::plot::{self, Curve, Panel, TimeSeries};
use harbor::ship::Vessel;
use harbor::sim::control::{self, Design};
use harbor::sim::output;
use harbor::sim::run::{Options, Record};
use harbor::sim::scenario;
use rayon::prelude::*;
use serde_json::json;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Arguments of `harbor control`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Headings chi (deg), comma-separated: 90 beam, 45 quartering, 180 heading sea. With
    /// --move, the first is the sea of the moves.
    #[arg(
        long,
        value_name = "DEG,...",
        value_delimiter = ',',
        default_values_t = [90.0, 45.0, 180.0],
        allow_negative_numbers = true
    )]
    pub headings: Vec<f64>,
    /// Seeds per heading (1, 2, ..., N).
    #[arg(long, value_name = "N", default_value_t = 5)]
    pub seeds: u64,
    /// Point-to-point moves of control.move (default: the trolley y, 10 m in 20 s from
    /// t = 10 s) instead of station keeping.
    #[arg(long = "move")]
    pub moves: bool,
    /// Time after a move over which its residual sway is measured (s).
    #[arg(long, value_name = "S", default_value_t = 30.0)]
    pub settle: f64,
    /// Output directory: control.md, control.json, figures.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// One controller of the comparison.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Case {
    label: &'static str,
    mode: ControlMode,
    feedforward: Feedforward,
    shaper: ShaperName,
}

const fn case(
    label: &'static str,
    mode: ControlMode,
    feedforward: Feedforward,
    shaper: ShaperName,
) -> Case {
    Case {
        label,
        mode,
        feedforward,
        shaper,
    }
}

const SEA_CASES: [Case; 5] = [
    case(
        "held",
        ControlMode::Held,
        Feedforward::None,
        ShaperName::None,
    ),
    case("pd", ControlMode::Pd, Feedforward::None, ShaperName::None),
    case("lqr", ControlMode::Lqr, Feedforward::None, ShaperName::None),
    case(
        "lqr + ff exact",
        ControlMode::Lqr,
        Feedforward::Exact,
        ShaperName::None,
    ),
    case(
        "lqr + ff measured",
        ControlMode::Lqr,
        Feedforward::Measured,
        ShaperName::None,
    ),
];

/// Indices in [`SEA_CASES`]: the figures compare the held drives with the LQR.
const HELD: usize = 0;
const PD: usize = 1;
const LQR: usize = 2;

const MOVE_CASES: [Case; 4] = [
    case("pd", ControlMode::Pd, Feedforward::None, ShaperName::None),
    case(
        "pd + zv",
        ControlMode::Pd,
        Feedforward::None,
        ShaperName::Zv,
    ),
    case("lqr", ControlMode::Lqr, Feedforward::None, ShaperName::None),
    case(
        "lqr + zv",
        ControlMode::Lqr,
        Feedforward::None,
        ShaperName::Zv,
    ),
];

/// RMS and largest magnitude.
#[derive(Clone, Copy, Debug, Default)]
struct Pair {
    rms: f64,
    max: f64,
}

/// What one run gives: per sway angle, per drive (travel from the start, force).
#[derive(Clone, Debug, Default)]
struct Outcome {
    sway: Vec<Pair>,
    travel: Vec<Pair>,
    force: Vec<Pair>,
    /// Moves: the position error at the end (the residual sway is `sway` after the move).
    end_error: f64,
}

fn with_case(base: &Scenario, c: Case) -> Result<Scenario, String> {
    let mut sc = base.clone();
    sc.control.mode = c.mode;
    sc.control.feedforward = c.feedforward;
    sc.control.travel.shaper = c.shaper;
    sc.validate().map_err(|e| e.to_string())?;
    Ok(sc)
}

fn pair(values: impl Iterator<Item = f64>) -> Pair {
    let (mut sum, mut n, mut max) = (0.0, 0usize, 0.0f64);
    for v in values {
        sum += v * v;
        n += 1;
        max = max.max(v.abs());
    }
    Pair {
        rms: if n > 0 { (sum / n as f64).sqrt() } else { 0.0 },
        max,
    }
}

/// The sway angles of a model: its coordinates in rad that no input drives.
fn sway_names(model: &dyn harbor_eom::Model, driven: &[usize]) -> Vec<&'static str> {
    model
        .coordinates()
        .iter()
        .enumerate()
        .filter(|(i, q)| q.unit == "rad" && !driven.contains(i))
        .map(|(_, q)| q.name)
        .collect()
}

struct Layout {
    sway: Vec<&'static str>,
    drives: Vec<(&'static str, &'static str, f64)>,
}

/// The outcome of a run; with `after` (moves), the sway counts only from that time on.
fn outcome(rec: &Record, lay: &Layout, after: Option<f64>, target: &[f64]) -> Outcome {
    let col = |n: &str| rec.column(n).unwrap_or_default();
    let t = col("t");
    let inside = |k: usize| after.is_none_or(|a| t[k] >= a - 1e-9);
    let mut o = Outcome::default();
    for s in &lay.sway {
        let v = col(s);
        o.sway.push(pair(
            v.iter()
                .enumerate()
                .filter(|(k, _)| inside(*k))
                .map(|(_, x)| x.to_degrees()),
        ));
    }
    for (k, (coord, input, start)) in lay.drives.iter().enumerate() {
        let x = col(coord);
        o.travel.push(pair(x.iter().map(|v| v - start - target[k])));
        if target[k] != 0.0 {
            o.end_error = x.last().map_or(0.0, |v| v - start - target[k]);
        }
        if let Some(j) = rec.index(input) {
            let st = &rec.stats[j];
            o.force.push(Pair {
                rms: st.rms(),
                max: st.max_abs,
            });
        }
    }
    o
}

fn mean(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    if n == 0 { 0.0 } else { s / n as f64 }
}

fn design_md(d: &Design) -> String {
    let mut s = String::new();
    for dr in &d.drives {
        let _ = writeln!(
            s,
            "- drive {} on {}: moving mass {:.0} kg, force limit {:.1} kN",
            dr.input_name,
            dr.coordinate_name,
            dr.mass,
            dr.force_max / 1e3
        );
    }
    let list = |modes: &[harbor::control::Mode]| -> String {
        modes
            .iter()
            .filter(|m| m.eigenvalue.im >= 0.0)
            .map(|m| {
                // An undamped pendulum's eigenvalues carry rounding (zeta ~ -1e-33).
                let zeta = if m.damping_ratio.abs() < 1e-9 {
                    0.0
                } else {
                    m.damping_ratio
                };
                format!("{:.3} rad/s (zeta {zeta:.3})", m.natural_frequency)
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(s, "- drives held, modes: {}", list(&d.open_loop));
    let _ = writeln!(
        s,
        "- closed loop ({}), modes: {}",
        d.mode,
        list(&d.closed_loop)
    );
    if let Some(l) = &d.lqr {
        let _ = writeln!(
            s,
            "- Riccati relative residual {:.1e}, smallest closed-loop damping ratio {:.3}",
            l.relative_residual,
            l.min_damping_ratio()
        );
    }
    s
}

/// Runs the subcommand.
pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    check_count(limits::SEEDS, "--seeds", args.seeds)?;
    let settle = common::check_flag(limits::DURATION, "--settle", args.settle)?;
    for &h in &args.headings {
        common::check_flag(limits::HEADING, "--headings", h)?;
    }
    let mut sargs = args.scenario.clone();
    if sargs.model.is_none() && sargs.config.is_none() {
        sargs.model = Some("crane_gantry".into());
    }
    let mut base = sargs.scenario_with(SeaFlags::default())?;
    if base.control.mode != ControlMode::None {
        return Err(format!(
            "control.mode = \"{}\": `harbor control` runs every mode itself; leave it unset",
            base.control.mode
        )
        .into());
    }
    if args.moves && base.control.travel.coordinate.is_none() {
        base.control.travel.coordinate = Some("y".into());
    }
    if args.moves {
        let mv = &base.control.travel;
        base.simulation.duration = ((mv.start + mv.duration + settle) / base.output.interval)
            .ceil()
            * base.output.interval;
    }
    let setup = sargs.setup(&base, SeaFlags::default())?;
    let model = &*setup.model;
    let pairs = control::drive_pairs(model)?;
    let driven: Vec<usize> = pairs.iter().map(|p| p.1).collect();
    let lay = Layout {
        sway: sway_names(model, &driven),
        drives: pairs
            .iter()
            .map(|&(i, c)| {
                (
                    model.coordinates()[c].name,
                    model.inputs()[i].name,
                    setup.x0[c],
                )
            })
            .collect(),
    };
    let progress = Progress::runs(
        "control",
        if args.moves {
            (2 * MOVE_CASES.len()) as u64
        } else {
            (args.headings.len() * SEA_CASES.len()) as u64 * args.seeds
        },
    )?;
    progress.stage(Some("preparing the vessel"));
    let vessel = sargs.vessel(&base)?;
    progress.stage(None);
    let lqr_design = control::design(&with_case(&base, SEA_CASES[LQR])?, &setup)?;
    let pd_design = control::design(&with_case(&base, SEA_CASES[PD])?, &setup)?;
    output::ensure_dir(&args.out)?;
    let (md, js) = if args.moves {
        moves(args, &base, &vessel, &lay, settle, &progress)?
    } else {
        sea(args, &base, &vessel, &lay, &progress)?
    };
    progress.finish();
    let header = format!(
        "# `harbor control`: {} on `{}`\n\n{}, Hs {} m, T1 {:.2} s, {} wave components, {} s, \
         RK4 at {} s, vessel {}, ship motions: {}, sway damping ratio {}. Drive limits: \
         {} g of the moving mass, {} m of travel about the start; LQR weights (Bryson): sway \
         {} deg, travel {} m, speed {} m/s, force at its limit; servo (pd) {} rad/s, damping \
         0.7.\n\nLQR:\n{}\nServo (pd):\n{}\n",
        if args.moves {
            "point-to-point moves"
        } else {
            "station keeping in a random sea"
        },
        model.name(),
        if args.moves {
            format!(
                "Calm water and heading {} deg",
                args.headings.first().copied().unwrap_or(90.0)
            )
        } else {
            format!(
                "Headings {} deg, seeds 1 to {}",
                args.headings
                    .iter()
                    .map(|h| limits::readable(*h))
                    .collect::<Vec<_>>()
                    .join(", "),
                args.seeds
            )
        },
        base.sea.hs,
        base.sea.mean_period(),
        base.sea.components,
        base.simulation.duration,
        base.simulation.step,
        harbor::ship::RaoSource::name(&vessel),
        match base.vessel.motions {
            ShipMotions::All => "all six",
            ShipMotions::Paper => "the paper's three",
            ShipMotions::None => "none",
        },
        base.crane.damping,
        base.control.force_g,
        base.control.travel_limit,
        base.control.sway_max,
        base.control.travel_max,
        base.control.speed_max,
        base.control.servo_frequency,
        design_md(&lqr_design),
        design_md(&pd_design),
    );
    let text = header + &md;
    output::write_text(&args.out.join("control.md"), &text)?;
    let mut json = common::settings_json(&base, &setup, &vessel);
    if let Some(o) = json.as_object_mut() {
        o.insert("results".into(), js);
    }
    output::write_text(
        &args.out.join("control.json"),
        &(serde_json::to_string_pretty(&json)? + "\n"),
    )?;
    common::print(&format!("{md}wrote {}\n", args.out.display()))?;
    Ok(())
}

fn run_case(
    base: &Scenario,
    vessel: &Vessel,
    c: Case,
    heading: f64,
    seed: u64,
) -> Result<Record, String> {
    let mut sc = with_case(base, c)?;
    sc.sea.heading = heading;
    sc.sea.seed = seed;
    let setup = scenario::setup(&sc)?;
    let motion = scenario::ship_motion(&sc, vessel)?;
    let ctl = scenario::controller(&sc, &setup, &motion)?;
    scenario::run_setup(&sc, &setup, ctl, &motion, Options::default())
        .map_err(|e| format!("{}, heading {heading} deg, seed {seed}: {e}", c.label))
}

fn sea(
    args: &Args,
    base: &Scenario,
    vessel: &Vessel,
    lay: &Layout,
    progress: &Progress,
) -> Result<(String, serde_json::Value), String> {
    let jobs: Vec<(usize, usize, u64)> = (0..args.headings.len())
        .flat_map(|h| {
            (0..SEA_CASES.len()).flat_map(move |c| (1..=args.seeds).map(move |s| (h, c, s)))
        })
        .collect();
    let zero = vec![0.0; lay.drives.len()];
    let results: Vec<(Outcome, Option<Record>)> = jobs
        .par_iter()
        .map(|&(h, c, seed)| {
            let rec = run_case(base, vessel, SEA_CASES[c], args.headings[h], seed)?;
            progress.inc();
            let o = outcome(&rec, lay, None, &zero);
            Ok((o, (seed == 1 && (c == HELD || c == LQR)).then_some(rec)))
        })
        .collect::<Result<_, String>>()?;
    let at = |h: usize, c: usize| -> Vec<&(Outcome, Option<Record>)> {
        jobs.iter()
            .zip(&results)
            .filter(|((hh, cc, _), _)| *hh == h && *cc == c)
            .map(|(_, r)| r)
            .collect()
    };
    let mut md = String::new();
    let mut js = Vec::new();
    let _ = write!(md, "\n| heading | controller |");
    for s in &lay.sway {
        let _ = write!(md, " {s} RMS (deg) | {s} max (deg) | {s} reduction |");
    }
    for (coord, input, _) in &lay.drives {
        let _ = write!(
            md,
            " {coord} travel RMS / max (m) | {input} RMS / max (kN) |"
        );
    }
    md.push('\n');
    let cols = 1 + 3 * lay.sway.len() + 2 * lay.drives.len();
    md.push_str(&format!("|---|{}\n", "---|".repeat(cols)));
    for (h, &heading) in args.headings.iter().enumerate() {
        let held = at(h, HELD);
        let held_rms: Vec<f64> = (0..lay.sway.len())
            .map(|k| mean(held.iter().map(|r| r.0.sway[k].rms)))
            .collect();
        for (c, case) in SEA_CASES.iter().enumerate() {
            let rs = at(h, c);
            let _ = write!(md, "| {heading} | {} |", case.label);
            let mut entry = json!({"heading_deg": heading, "controller": case.label});
            for k in 0..lay.sway.len() {
                let rms = mean(rs.iter().map(|r| r.0.sway[k].rms));
                let max = rs.iter().map(|r| r.0.sway[k].max).fold(0.0, f64::max);
                let red = if held_rms[k] > 1e-6 {
                    Some(1.0 - rms / held_rms[k])
                } else {
                    None
                };
                let red_s = red.map_or("-".to_string(), |r| format!("{:.1} %", 100.0 * r));
                let _ = write!(md, " {rms:.3} | {max:.3} | {red_s} |");
                entry[format!("rms_{}_deg", lay.sway[k])] = json!(rms);
                entry[format!("max_{}_deg", lay.sway[k])] = json!(max);
                entry[format!("reduction_{}", lay.sway[k])] = json!(red);
            }
            for (k, (coord, input, _)) in lay.drives.iter().enumerate() {
                let trms = mean(rs.iter().map(|r| r.0.travel[k].rms));
                let tmax = rs.iter().map(|r| r.0.travel[k].max).fold(0.0, f64::max);
                let frms = mean(rs.iter().map(|r| r.0.force[k].rms));
                let fmax = rs.iter().map(|r| r.0.force[k].max).fold(0.0, f64::max);
                let _ = write!(
                    md,
                    " {trms:.3} / {tmax:.3} | {:.2} / {:.2} |",
                    frms / 1e3,
                    fmax / 1e3
                );
                entry[format!("rms_travel_{coord}_m")] = json!(trms);
                entry[format!("max_travel_{coord}_m")] = json!(tmax);
                entry[format!("rms_{input}_n")] = json!(frms);
                entry[format!("max_{input}_n")] = json!(fmax);
            }
            md.push('\n');
            js.push(entry);
        }
        // The figure: held against the LQR, seed 1.
        let rec_of = |c: usize| at(h, c).into_iter().find_map(|r| r.1.as_ref());
        if let (Some(held), Some(lqr)) = (rec_of(HELD), rec_of(LQR)) {
            let t = held.column("t").unwrap_or_default();
            let panels: Vec<Panel> = lay
                .sway
                .iter()
                .map(|s| Panel {
                    y_label: format!("{s} (deg)"),
                    curves: [("drives held", held), ("LQR", lqr)]
                        .iter()
                        .map(|(label, r)| Curve {
                            label: label.to_string(),
                            values: r
                                .column(s)
                                .unwrap_or_default()
                                .iter()
                                .map(|v| v.to_degrees())
                                .collect(),
                        })
                        .collect(),
                })
                .collect();
            let name = format!("sway_heading_{heading}");
            plot::write(
                &args.out.join(&name),
                &TimeSeries {
                    title: &format!(
                        "Sway, drives held against LQR, heading {heading} deg, Hs {} m, seed 1",
                        base.sea.hs
                    ),
                    t: &t,
                    panels: &panels,
                },
            )
            .map_err(|e| e.to_string())?;
        }
    }
    md.push_str(
        "\nMeans over the seeds of the RMS; maxima over all seeds. Reduction: 1 - RMS / RMS \
         with the drives held. Travel from the start. Figures: sway_heading_<deg>.svg.\n",
    );
    Ok((md, json!(js)))
}

fn moves(
    args: &Args,
    base: &Scenario,
    vessel: &Vessel,
    lay: &Layout,
    settle: f64,
    progress: &Progress,
) -> Result<(String, serde_json::Value), String> {
    let mv = &base.control.travel;
    let coord = mv.coordinate.clone().unwrap_or_default();
    let end = mv.start + mv.duration;
    let target: Vec<f64> = lay
        .drives
        .iter()
        .map(|(c, _, _)| if *c == coord { mv.distance } else { 0.0 })
        .collect();
    let heading = args.headings.first().copied().unwrap_or(90.0);
    let seas = [("calm", ShipMotions::None), ("sea", base.vessel.motions)];
    let jobs: Vec<(usize, usize)> = (0..seas.len())
        .flat_map(|s| (0..MOVE_CASES.len()).map(move |c| (s, c)))
        .collect();
    let results: Vec<(Outcome, Record)> = jobs
        .par_iter()
        .map(|&(s, c)| {
            let mut b = base.clone();
            b.vessel.motions = seas[s].1;
            let rec = run_case(&b, vessel, MOVE_CASES[c], heading, 1)?;
            progress.inc();
            Ok((outcome(&rec, lay, Some(end), &target), rec))
        })
        .collect::<Result<_, String>>()?;
    let mut md = format!(
        "\nMove of {coord} by {} m in {} s (trapezoid, {} s ramps) from t = {} s; residual: the \
         largest sway in the {settle} s after the move ends (t = {end} s); end error: \
         position at the end of the run minus target. Sea: heading {heading} deg, seed 1.\n\n\
         | water | controller |",
        mv.distance, mv.duration, mv.ramp, mv.start
    );
    for s in &lay.sway {
        let _ = write!(md, " {s} residual max (deg) | {s} RMS after (deg) |");
    }
    let _ = write!(md, " largest force (kN) | end error (mm) |\n|---|---|");
    md.push_str(&"---|".repeat(2 * lay.sway.len() + 2));
    md.push('\n');
    let mut js = Vec::new();
    for (&(s, c), (o, _)) in jobs.iter().zip(&results) {
        let _ = write!(md, "| {} | {} |", seas[s].0, MOVE_CASES[c].label);
        let mut entry = json!({"water": seas[s].0, "controller": MOVE_CASES[c].label});
        for (k, name) in lay.sway.iter().enumerate() {
            let _ = write!(md, " {:.3} | {:.3} |", o.sway[k].max, o.sway[k].rms);
            entry[format!("residual_max_{name}_deg")] = json!(o.sway[k].max);
            entry[format!("rms_after_{name}_deg")] = json!(o.sway[k].rms);
        }
        let fmax = o.force.iter().map(|p| p.max).fold(0.0, f64::max);
        let _ = writeln!(md, " {:.2} | {:.1} |", fmax / 1e3, 1e3 * o.end_error);
        entry["max_force_n"] = json!(fmax);
        entry["end_error_m"] = json!(o.end_error);
        js.push(entry);
    }
    // The figure: sway during and after the move, calm water, every controller.
    let t = results[0].1.column("t").unwrap_or_default();
    let mut panels: Vec<Panel> = Vec::new();
    for s in lay.sway.iter().chain(std::iter::once(&coord.as_str())) {
        let angle = *s != coord.as_str();
        panels.push(Panel {
            y_label: if angle {
                format!("{s} (deg)")
            } else {
                format!("{s} (m)")
            },
            curves: jobs
                .iter()
                .zip(&results)
                .filter(|((sea, _), _)| *sea == 0)
                .map(|((_, c), (_, r))| Curve {
                    label: MOVE_CASES[*c].label.to_string(),
                    values: r
                        .column(s)
                        .unwrap_or_default()
                        .iter()
                        .map(|v| if angle { v.to_degrees() } else { *v })
                        .collect(),
                })
                .collect(),
        });
    }
    plot::write(
        &args.out.join("move_calm"),
        &TimeSeries {
            title: &format!(
                "Move of {coord} by {} m in {} s, calm water",
                mv.distance, mv.duration
            ),
            t: &t,
            panels: &panels,
        },
    )
    .map_err(|e| e.to_string())?;
    md.push_str("\nFigure: move_calm.svg.\n");
    Ok((md, json!(js)))
}
