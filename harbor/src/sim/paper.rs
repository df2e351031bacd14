//! The paper's Section 3 as one computation: heading, quartering and beam seas at sea
//! state 3 over several seeds, the statistics per heading, and the observations checked.

use super::run::{Options, Record, RunError};
use super::scenario::{self, Stat};
use crate::config::Scenario;
use crate::ship::Vessel;
use rayon::prelude::*;

/// The three seas of Section 3: (name, chi in degrees, figure numbers ship / sway).
pub const SEAS: [(&str, f64, u32, u32); 3] = [
    ("beam", 90.0, 5, 6),
    ("quartering", 45.0, 7, 8),
    ("heading", 180.0, 9, 10),
];

/// The quantities of the table.
pub const TABLE: [&str; 6] = ["z", "phi", "psi", "y", "theta", "delta"];

/// One run of the study.
#[derive(Clone, Debug)]
pub struct Case {
    pub sea: &'static str,
    pub heading: f64,
    pub seed: u64,
    pub stats: Vec<Stat>,
    /// Kept for the first seed only (the figures).
    pub record: Option<Record>,
}

/// Runs every (sea, seed) pair in parallel; `base` gives everything but heading and seed.
pub fn run_cases(base: &Scenario, vessel: &Vessel, seeds: &[u64]) -> Result<Vec<Case>, String> {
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
                .map_err(|e: RunError| format!("{sea} sea, seed {seed}: {e}"))?;
            let stats = scenario::summarize(&record);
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

/// An observation of the paper and how often it held.
#[derive(Clone, Debug, PartialEq)]
pub struct Observation {
    pub id: &'static str,
    pub claim: &'static str,
    /// Seeds for which it held.
    pub held: usize,
    pub seeds: usize,
}

impl Observation {
    /// "holds" (every seed), "does not hold" (no seed) or "mixed".
    pub fn verdict(&self) -> &'static str {
        if self.held == self.seeds {
            "holds"
        } else if self.held == 0 {
            "does not hold"
        } else {
            "mixed"
        }
    }
}

/// The RMS of `name` in one case; zero for a quantity the model does not have (the trolley
/// of a model that holds it, the sway of a model without it).
fn rms(cases: &[Case], sea: &str, seed: u64, name: &str) -> f64 {
    let c = cases
        .iter()
        .find(|c| c.sea == sea && c.seed == seed)
        .expect("every sea was run for every seed");
    scenario::stat(&c.stats, name).map_or(0.0, |s| s.rms)
}

fn combined(cases: &[Case], sea: &str, seed: u64) -> f64 {
    rms(cases, sea, seed, "theta").hypot(rms(cases, sea, seed, "delta"))
}

/// Checks the observations of Section 3 on RMS values, seed by seed.
pub fn observations(cases: &[Case], seeds: &[u64]) -> Vec<Observation> {
    type Check = fn(&[Case], u64) -> bool;
    let checks: [(&str, &str, Check); 5] = [
        (
            "(i) roll",
            "roll largest in beam sea, smallest in heading sea",
            |c, s| {
                let (b, q, h) = (
                    rms(c, "beam", s, "phi"),
                    rms(c, "quartering", s, "phi"),
                    rms(c, "heading", s, "phi"),
                );
                b > q && q > h
            },
        ),
        ("(i) pitch", "pitch largest in heading sea", |c, s| {
            let h = rms(c, "heading", s, "psi");
            h > rms(c, "beam", s, "psi") && h > rms(c, "quartering", s, "psi")
        }),
        (
            "(ii) lateral sway",
            "lateral sway delta largest in beam sea, smallest in heading sea",
            |c, s| {
                let (b, q, h) = (
                    rms(c, "beam", s, "delta"),
                    rms(c, "quartering", s, "delta"),
                    rms(c, "heading", s, "delta"),
                );
                b > q.max(h) && h < b.min(q)
            },
        ),
        (
            "(ii) longitudinal sway",
            "longitudinal sway theta smallest in heading sea",
            |c, s| {
                let h = rms(c, "heading", s, "theta");
                h < rms(c, "beam", s, "theta") && h < rms(c, "quartering", s, "theta")
            },
        ),
        (
            "(iii) conclusion",
            "heading sea recommended: smallest total sway sqrt(theta^2 + delta^2)",
            |c, s| {
                let h = combined(c, "heading", s);
                h < combined(c, "beam", s) && h < combined(c, "quartering", s)
            },
        ),
    ];
    checks
        .iter()
        .map(|&(id, claim, f)| Observation {
            id,
            claim,
            held: seeds.iter().filter(|&&s| f(cases, s)).count(),
            seeds: seeds.len(),
        })
        .collect()
}

/// Mean over seeds of the RMS and of the maximum of `name` in `sea` (zero where the model
/// has no such quantity).
pub fn mean_stat(cases: &[Case], sea: &str, name: &str) -> (f64, f64) {
    let sel: Vec<&Stat> = cases
        .iter()
        .filter(|c| c.sea == sea)
        .filter_map(|c| scenario::stat(&c.stats, name))
        .collect();
    let n = sel.len().max(1) as f64;
    (
        sel.iter().map(|s| s.rms).sum::<f64>() / n,
        sel.iter().map(|s| s.max_abs).sum::<f64>() / n,
    )
}
