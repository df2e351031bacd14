//! Options shared by the simulation subcommands: a scenario file and overrides of it.

use harbor::config::{MethodName, RaoSource, Scenario, TrolleyMode};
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
    /// Simulated time (s) [default: 600].
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// The model of the generated crate: crane (the paper's, 3 ship motions), crane_held
    /// (trolley braked), crane6 (6 ship motions, hoisting, damping) [default: crane].
    #[arg(long, value_name = "NAME")]
    pub model: Option<String>,
    /// Trolley: free (f_y = 0), held (braked), pd (a PD law on y) [default: free, or held
    /// for crane_held].
    #[arg(long, value_name = "MODE")]
    pub trolley: Option<TrolleyMode>,
    /// Integrator: rk4 (fixed step) or dopri5 (adaptive) [default: rk4].
    #[arg(long, value_name = "METHOD")]
    pub method: Option<MethodName>,
    /// RK4 step (s) [default: 0.01].
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub step: Option<f64>,
    /// Sway damping ratio zeta, b = 2 zeta m_p l^2 sqrt(g / l) (crane6) [default: 0].
    #[arg(long, value_name = "ZETA", allow_negative_numbers = true)]
    pub damping: Option<f64>,
}

/// Scenario keys and the flags that set them, for errors found after the flags.
const FLAGS: [(&str, &str); 9] = [
    ("sea.hs", "--hs"),
    ("sea.t1", "--t1"),
    ("sea.tp", "--tp"),
    ("sea.components", "--components"),
    ("simulation.duration", "--duration"),
    ("simulation.step", "--step"),
    ("crane.model", "--model"),
    ("crane.damping", "--damping"),
    ("sea.heading", "--heading"),
];

/// `key` in `message` followed by the flag that sets it.
pub fn name_flags(message: &str) -> String {
    let mut m = message.to_string();
    for (key, flag) in FLAGS {
        if m.contains(key) && !m.contains(flag) {
            m = m.replacen(key, &format!("{key} ({flag})"), 1);
        }
    }
    m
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
        if let Some(m) = &self.model {
            sc.crane.model = m.clone();
        }
        if let Some(t) = self.trolley {
            sc.trolley.mode = Some(t);
        }
        if let Some(m) = self.method {
            sc.simulation.method = m;
        }
        if let Some(h) = self.step {
            sc.simulation.step = h;
        }
        if let Some(z) = self.damping {
            sc.crane.damping = z;
        }
        sc.validate().map_err(|e| name_flags(&e.to_string()))?;
        Ok(sc)
    }
}
