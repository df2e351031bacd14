//! Studies that ask the paper's questions again: how robust its observations are to damping,
//! duration and the number of ship motions; whether the linear (frequency-domain) model agrees
//! with the nonlinear time domain; which heading is best in the frequency domain. Each
//! returns plain rows; `harbor study` writes them as Markdown.

use super::linearize::still_linear_model;
use super::paper::{self, Case, Observation, SEAS};
use super::run::{Options, RunError};
use super::scenario;
use crate::config::{Scenario, ShipMotions, TrolleyMode};
use crate::linear::{
    GridSpec, Limit, OperabilitySpec, ResponseSpec, ScatterDiagram, operability, response,
};
use crate::sea::Spectrum;
use crate::ship::{RaoSource as _, Vessel};
use rayon::prelude::*;

/// One configuration of the robustness study.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// The trolley: free (the paper's Section 3) or held (braked, as in operation).
    pub trolley: TrolleyMode,
    /// Sway damping ratio.
    pub damping: f64,
    /// Simulated duration (s).
    pub duration: f64,
    /// The ship motions that drive the crane.
    pub motions: ShipMotions,
}

/// The sway of one sea over the seeds of one configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct SeaSway {
    pub sea: &'static str,
    pub heading: f64,
    /// Mean over seeds of the RMS of theta and delta (deg).
    pub rms_theta: f64,
    pub rms_delta: f64,
    /// Smallest and largest RMS of delta over the seeds (deg).
    pub delta_range: (f64, f64),
    /// Mean over seeds of RMS(second half) / RMS(first half) of theta and delta.
    pub halves_theta: f64,
    pub halves_delta: f64,
}

/// The result of one configuration: the verdicts and the sway, or why a run stopped (a
/// free trolley with nothing to hold it drifts along the boom without bound).
#[derive(Clone, Debug, PartialEq)]
pub struct ConfigResult {
    pub config: Config,
    pub outcome: Result<(Vec<Observation>, Vec<SeaSway>), String>,
}

fn sway_of(cases: &[Case], sea: &'static str, heading: f64) -> SeaSway {
    let sel: Vec<&Case> = cases.iter().filter(|c| c.sea == sea).collect();
    let n = sel.len().max(1) as f64;
    let get = |c: &Case, name: &str| scenario::stat(&c.stats, name).cloned();
    let mean = |f: &dyn Fn(&Case) -> f64| sel.iter().map(|c| f(c)).sum::<f64>() / n;
    let rms = |name: &'static str| move |c: &Case| get(c, name).map_or(0.0, |s| s.rms);
    let halves = |name: &'static str| {
        move |c: &Case| {
            get(c, name).map_or(1.0, |s| {
                if s.rms_halves[0] > 0.0 {
                    s.rms_halves[1] / s.rms_halves[0]
                } else {
                    1.0
                }
            })
        }
    };
    let deltas: Vec<f64> = sel.iter().map(|c| rms("delta")(c)).collect();
    SeaSway {
        sea,
        heading,
        rms_theta: mean(&rms("theta")),
        rms_delta: mean(&rms("delta")),
        delta_range: (
            deltas.iter().copied().fold(f64::INFINITY, f64::min),
            deltas.iter().copied().fold(0.0, f64::max),
        ),
        halves_theta: mean(&halves("theta")),
        halves_delta: mean(&halves("delta")),
    }
}

/// The paper's Section 3 for each configuration: `base` (the crane, its trolley, the sea
/// state) with the damping, duration and ship motions of the configuration, over `seeds`.
pub fn robustness(
    base: &Scenario,
    vessel: &Vessel,
    seeds: &[u64],
    configs: &[Config],
    progress: &mut dyn FnMut(usize, &Config),
) -> Result<Vec<ConfigResult>, String> {
    let mut out = Vec::new();
    for (k, c) in configs.iter().enumerate() {
        progress(k, c);
        let mut sc = base.clone();
        sc.trolley.mode = Some(c.trolley);
        sc.crane.damping = c.damping;
        sc.simulation.duration = c.duration;
        sc.vessel.motions = c.motions;
        sc.validate().map_err(|e| e.to_string())?;
        let outcome = paper::run_cases(&sc, vessel, seeds).map(|cases| {
            let observations = paper::observations(&cases, seeds);
            let seas = SEAS
                .iter()
                .map(|&(sea, heading, _, _)| sway_of(&cases, sea, heading))
                .collect();
            (observations, seas)
        });
        out.push(ConfigResult {
            config: *c,
            outcome,
        });
    }
    Ok(out)
}

/// The spectral and the time-domain sigma of one coordinate in one sea.
#[derive(Clone, Debug, PartialEq)]
pub struct SigmaRow {
    pub trolley: TrolleyMode,
    pub hs: f64,
    pub sea: &'static str,
    pub heading: f64,
    pub coordinate: String,
    /// Display unit (deg or m).
    pub unit: String,
    /// From the linear model (frequency domain).
    pub spectral: f64,
    /// Mean over the seeds of the standard deviation of the nonlinear run, and its range
    /// (over the runs that did not stop).
    pub time_domain: f64,
    pub time_range: (f64, f64),
    /// The runs of this sea (one per seed), those that stopped, and the first reason.
    pub runs: usize,
    pub stopped: usize,
    pub reason: Option<String>,
}

/// Below this (in the row's display unit, deg or m) a sigma is zero for the comparison: a
/// coordinate the sea does not excite (delta in a beam sea, theta in a heading sea), whose
/// ratio would be one rounding error over another.
pub const NEGLIGIBLE_SIGMA: f64 = 1e-4;

impl SigmaRow {
    /// time_domain / spectral, when the spectral sigma is not negligible and some run of the
    /// sea completed.
    pub fn ratio(&self) -> Option<f64> {
        (self.completed() > 0 && self.spectral >= NEGLIGIBLE_SIGMA)
            .then(|| self.time_domain / self.spectral)
    }

    /// The number of runs that completed.
    pub fn completed(&self) -> usize {
        self.runs - self.stopped
    }
}

/// Sigma of every coordinate from the linear model of `base` against the nonlinear
/// simulation of `base` over `seeds` (each run as long as `base` says), in the paper's three
/// seas, for each trolley mode and significant wave height.
pub fn linear_against_time_domain(
    base: &Scenario,
    vessel: &Vessel,
    seeds: &[u64],
    trolleys: &[TrolleyMode],
    heights: &[f64],
    progress: &mut dyn FnMut(&str),
) -> Result<Vec<SigmaRow>, String> {
    let rao = |w: f64, h: f64| vessel.rao(w, h).to_array();
    let mut rows = Vec::new();
    for &trolley in trolleys {
        for &hs in heights {
            let mut sc = base.clone();
            sc.trolley.mode = Some(trolley);
            sc.sea.hs = hs;
            sc.validate().map_err(|e| e.to_string())?;
            let setup = scenario::setup(&sc)?;
            let lm = still_linear_model(&*setup.model, &setup.held, sc.crane.l)?;
            let spectrum = Spectrum::ittc(hs, sc.sea.mean_period()).map_err(|e| e.to_string())?;
            let spec = ResponseSpec {
                spectrum,
                headings_deg: SEAS.iter().map(|s| s.1).collect(),
                duration_s: sc.simulation.duration,
                grid: GridSpec::default(),
            };
            let lin = response(&lm, &rao, &spec).map_err(|e| e.to_string())?;
            progress(&format!("{trolley} trolley, Hs {hs} m"));
            let jobs: Vec<(usize, u64)> = (0..SEAS.len())
                .flat_map(|i| seeds.iter().map(move |&s| (i, s)))
                .collect();
            let runs: Vec<Result<super::run::Record, String>> = jobs
                .par_iter()
                .map(|&(i, seed)| {
                    let mut run_sc = sc.clone();
                    run_sc.sea.heading = SEAS[i].1;
                    run_sc.sea.seed = seed;
                    let motion = scenario::ship_motion(&run_sc, vessel)?;
                    scenario::run_on(&run_sc, &motion, Options::default())
                        .map_err(|e: RunError| format!("{} sea, seed {seed}: {e}", SEAS[i].0))
                })
                .collect();
            for (i, &(sea, heading, _, _)) in SEAS.iter().enumerate() {
                let mine: Vec<&Result<super::run::Record, String>> = jobs
                    .iter()
                    .zip(&runs)
                    .filter(|((k, _), _)| *k == i)
                    .map(|(_, r)| r)
                    .collect();
                let stopped = mine.iter().filter(|r| r.is_err()).count();
                let reason = mine.iter().find_map(|r| r.as_ref().err().cloned());
                for (j, c) in lm.coordinates.iter().enumerate() {
                    let scale = if c.unit.starts_with("rad") {
                        180.0 / std::f64::consts::PI
                    } else {
                        1.0
                    };
                    let stds: Vec<f64> = mine
                        .iter()
                        .filter_map(|r| r.as_ref().ok())
                        .map(|r| {
                            r.stat(&c.name).map(|s| scale * s.std()).ok_or_else(|| {
                                format!("a run of {} has no channel {}", sea, c.name)
                            })
                        })
                        .collect::<Result<_, String>>()?;
                    let n = stds.len().max(1) as f64;
                    let range = if stds.is_empty() {
                        (0.0, 0.0)
                    } else {
                        (
                            stds.iter().copied().fold(f64::INFINITY, f64::min),
                            stds.iter().copied().fold(0.0, f64::max),
                        )
                    };
                    rows.push(SigmaRow {
                        trolley,
                        hs,
                        sea,
                        heading,
                        coordinate: c.name.clone(),
                        unit: if scale == 1.0 {
                            c.unit.clone()
                        } else {
                            "deg".into()
                        },
                        spectral: scale * lin.headings[i].stats[j].sigma,
                        time_domain: stds.iter().sum::<f64>() / n,
                        time_range: range,
                        runs: mine.len(),
                        stopped,
                        reason: reason.clone(),
                    });
                }
            }
        }
    }
    Ok(rows)
}

/// One case of the frequency-domain heading study.
#[derive(Clone, Debug, PartialEq)]
pub struct HeadingCase {
    pub label: String,
    pub trolley: TrolleyMode,
    pub damping: f64,
    pub headings: Vec<f64>,
    /// Sigma of theta and delta (deg) at the sea state, per heading.
    pub sigma_theta: Vec<f64>,
    pub sigma_delta: Vec<f64>,
    /// Operability over the scatter diagram per heading (fraction of time).
    pub operability: Vec<f64>,
}

impl HeadingCase {
    /// The heading of the smallest total sway sqrt(sigma_theta^2 + sigma_delta^2).
    pub fn calmest(&self) -> f64 {
        let total: Vec<f64> = self
            .sigma_theta
            .iter()
            .zip(&self.sigma_delta)
            .map(|(a, b)| a.hypot(*b))
            .collect();
        let k = (0..total.len())
            .min_by(|&a, &b| total[a].total_cmp(&total[b]))
            .unwrap_or(0);
        self.headings[k]
    }

    /// The heading of the largest operability.
    pub fn most_operable(&self) -> f64 {
        let k = (0..self.operability.len())
            .max_by(|&a, &b| self.operability[a].total_cmp(&self.operability[b]))
            .unwrap_or(0);
        self.headings[k]
    }
}

/// The paper's question in the frequency domain: per case (trolley, damping), sigma of the
/// sway at the sea state of `base` and the operability over `scatter` within `limits`, every
/// `step` degrees.
#[allow(clippy::too_many_arguments)]
pub fn headings(
    base: &Scenario,
    vessel: &Vessel,
    cases: &[(&str, TrolleyMode, f64)],
    scatter: &ScatterDiagram,
    limits: &[Limit],
    step: f64,
) -> Result<Vec<HeadingCase>, String> {
    let rao = |w: f64, h: f64| vessel.rao(w, h).to_array();
    let headings = crate::linear::headings_every(step).map_err(|e| e.to_string())?;
    let mut out = Vec::new();
    for &(label, trolley, damping) in cases {
        let mut sc = base.clone();
        sc.trolley.mode = Some(trolley);
        sc.crane.damping = damping;
        sc.validate().map_err(|e| e.to_string())?;
        let setup = scenario::setup(&sc)?;
        let lm = still_linear_model(&*setup.model, &setup.held, sc.crane.l)?;
        let spectrum =
            Spectrum::ittc(sc.sea.hs, sc.sea.mean_period()).map_err(|e| e.to_string())?;
        let spec = ResponseSpec {
            spectrum,
            headings_deg: headings.clone(),
            duration_s: crate::linear::DEFAULT_DURATION_S,
            grid: GridSpec::default(),
        };
        let r = response(&lm, &rao, &spec).map_err(|e| e.to_string())?;
        let index = |name: &str| lm.coordinates.iter().position(|c| c.name == name);
        let (it, id) = (index("theta"), index("delta"));
        let sigma = |i: Option<usize>| -> Vec<f64> {
            r.headings
                .iter()
                .map(|h| i.map_or(0.0, |i| h.stats[i].sigma.to_degrees()))
                .collect()
        };
        let op = operability(
            &lm,
            &rao,
            scatter,
            &OperabilitySpec {
                headings_deg: headings.clone(),
                ..OperabilitySpec::new(limits.to_vec())
            },
        )
        .map_err(|e| e.to_string())?;
        out.push(HeadingCase {
            label: label.to_string(),
            trolley,
            damping,
            headings: headings.clone(),
            sigma_theta: sigma(it),
            sigma_delta: sigma(id),
            operability: op.operability,
        });
    }
    Ok(out)
}
