//! Options shared by the simulation subcommands: a scenario file and overrides of it.

use harbor::config::{RaoSource, Scenario};
use std::path::PathBuf;

/// Scenario file and the overrides every simulation subcommand accepts.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct ScenarioArgs {
    /// Scenario TOML file; every field defaults to the paper's case.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// WAMIT `.4` RAO file instead of the built-in vessel.
    #[arg(long, value_name = "FILE", conflicts_with = "wamit")]
    pub rao: Option<PathBuf>,
    /// WAMIT coefficient files PREFIX.1, .3, .hst, .frc (.out or .gdf) instead of the
    /// built-in vessel: the RAOs are solved from them.
    #[arg(long, value_name = "PREFIX")]
    pub wamit: Option<PathBuf>,
    /// Significant wave height H_1/3 (m).
    #[arg(long, value_name = "H", allow_negative_numbers = true)]
    pub hs: Option<f64>,
    /// Mean wave period T1 (s).
    #[arg(long, value_name = "T", conflicts_with = "tp")]
    pub t1: Option<f64>,
    /// Modal (peak) wave period Tp (s), T1 = 0.772 Tp.
    #[arg(long, value_name = "T")]
    pub tp: Option<f64>,
    /// Number of wave components.
    #[arg(long, value_name = "N")]
    pub components: Option<usize>,
    /// Simulated time (s).
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub duration: Option<f64>,
}

impl ScenarioArgs {
    /// The scenario of the file (or the default) with the overrides applied, checked.
    pub fn scenario(&self) -> Result<Scenario, String> {
        let mut sc = match &self.config {
            Some(p) => Scenario::load(p).map_err(|e| e.to_string())?,
            None => Scenario::default(),
        };
        if let Some(p) = &self.rao {
            sc.vessel.rao = RaoSource::Wamit(p.clone());
        }
        if let Some(p) = &self.wamit {
            sc.vessel.rao = RaoSource::WamitCoefficients(p.clone());
        }
        if let Some(h) = self.hs {
            sc.sea.hs = h;
        }
        if let Some(t) = self.t1 {
            sc.sea.t1 = Some(t);
            sc.sea.tp = None;
        }
        if let Some(t) = self.tp {
            sc.sea.tp = Some(t);
            sc.sea.t1 = None;
        }
        if let Some(n) = self.components {
            sc.sea.components = n;
        }
        if let Some(d) = self.duration {
            sc.simulation.duration = d;
        }
        sc.validate().map_err(|e| {
            format!(
                "{} (after the command-line options)",
                e.message
                    .replace("sea.hs", "sea.hs / --hs")
                    .replace("simulation.duration", "simulation.duration / --duration")
                    .replace("sea.components", "sea.components / --components")
            )
        })?;
        Ok(sc)
    }
}
