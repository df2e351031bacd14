//! The options of the frequency-domain subcommands (`response`, `operability`): the model and
//! its operating point, the vessel, and the linear model they give.

use harbor::config::{RaoSource, Scenario, TrolleyMode};
use harbor::limits;
use harbor::linear::{LinearError, LinearModel};
use harbor::ship::{RaoSource as _, Vessel};
use harbor::sim::{linearize, scenario};
use num_complex::Complex64;
use std::path::PathBuf;

/// The crane and vessel of a frequency-domain study.
#[derive(clap::Args, Debug, Clone)]
pub struct CraneArgs {
    /// Scenario TOML file for the crane's parameters (its [crane], [trolley] and [vessel]).
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// The model: crane6 (six ship motions, sway damping) or crane_gantry; crane and
    /// crane_held have no damping, and an undamped resonance has no finite response.
    #[arg(long, value_name = "NAME", default_value = "crane6")]
    pub model: String,
    /// Trolley: free or held [default: free, or held for crane_held].
    #[arg(long, value_name = "MODE")]
    pub trolley: Option<TrolleyMode>,
    /// Sway damping ratio zeta, b = 2 zeta m_p l^2 sqrt(g / l).
    #[arg(
        long,
        value_name = "ZETA",
        default_value_t = 0.02,
        allow_negative_numbers = true
    )]
    pub damping: f64,
    /// WAMIT `.4` RAO file instead of the built-in vessel.
    #[arg(long, value_name = "FILE", conflicts_with = "wamit")]
    pub rao: Option<PathBuf>,
    /// WAMIT coefficient files PREFIX.1, .3, .hst, .frc instead of the built-in vessel.
    #[arg(long, value_name = "PREFIX")]
    pub wamit: Option<PathBuf>,
}

impl CraneArgs {
    /// The scenario these options describe, checked.
    pub fn scenario(&self) -> Result<Scenario, String> {
        let mut sc = match &self.config {
            Some(p) => Scenario::load(p).map_err(|e| e.to_string())?,
            None => Scenario::default(),
        };
        sc.crane.model = self.model.clone();
        sc.crane.damping = self.damping;
        if let Some(t) = self.trolley {
            sc.trolley.mode = Some(t);
        }
        if let Some(p) = &self.rao {
            sc.vessel.rao = RaoSource::Wamit(p.clone());
        }
        if let Some(p) = &self.wamit {
            sc.vessel.rao = RaoSource::WamitCoefficients(p.clone());
        }
        sc.validate().map_err(|e| {
            e.message
                .replace("crane.model", "--model")
                .replace("crane.damping", "--damping")
        })?;
        Ok(sc)
    }

    /// The linear model of the crane about the still ship, and the vessel.
    pub fn linear_model(&self, sc: &Scenario) -> Result<(LinearModel, Vessel), String> {
        let setup = scenario::setup(sc)?;
        let lm = linearize::still_linear_model(&*setup.model, &setup.held, sc.crane.l)?;
        let vessel = scenario::load_vessel(&sc.vessel.rao)?;
        Ok((lm, vessel))
    }
}

/// The ship's six RAOs of `vessel` as the linear analysis reads them.
pub fn ship_rao(vessel: &Vessel) -> impl Fn(f64, f64) -> [Complex64; 6] + Sync + '_ {
    move |w, h| vessel.rao(w, h).to_array()
}

/// A linear-analysis error, with the remedy where there is one.
pub fn explain(e: LinearError) -> String {
    match e {
        LinearError::UndampedResonance { .. } => format!(
            "{e}\nan undamped resonance has no finite response: give a sway damping ratio \
             (--damping, e.g. 0.02) with a model that has one (crane6, crane_gantry)"
        ),
        other => other.to_string(),
    }
}

/// The most probable maximum's duration (s), checked against the shared limits.
pub fn duration(d: f64) -> Result<f64, String> {
    limits::DURATION
        .check("--duration", d)
        .map_err(|e| e.to_string())
}

/// `<name>_<unit>` of a coordinate in the units of reports: degrees for angles.
pub fn key(name: &str, unit: &str) -> (String, f64) {
    if unit.starts_with("rad") {
        (
            format!(
                "{name}_{}",
                unit.replacen("rad", "deg", 1).replace('/', "_per_")
            ),
            180.0 / std::f64::consts::PI,
        )
    } else {
        (format!("{name}_{}", unit.replace('/', "_per_")), 1.0)
    }
}
