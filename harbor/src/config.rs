//! Scenario settings: a TOML file whose every field defaults to the paper's case.
//!
//! ```toml
//! [crane]       # Table 1
//! m_t = 6000.0  # trolley mass, kg
//! m_p = 20000.0 # payload, kg
//! h = 10.0      # crane height, m
//! l = 8.0       # rope length, m
//! x = 5.0       # gantry position, m
//! g = 9.81      # m/s^2
//!
//! [trolley]
//! mode = "free"       # "free" (f_y = 0, the paper's case), "held" (locked), "pd"
//! y0 = 0.0            # initial (free, pd) or held (held) trolley position, m
//! set_point = 0.0     # pd: target position, m
//! kp = 26000.0        # pd: N/m
//! kd = 36400.0        # pd: N s/m
//!
//! [vessel]
//! rao = "builtin"     # or the path of a WAMIT .4 file (relative to this file)
//! # wamit = "semisub" # or, instead of rao: the prefix of WAMIT's coefficient files
//! #                   # semisub.1, .3, .hst, .frc (.out or .gdf), the RAOs solved from them
//!
//! [sea]
//! hs = 0.88           # significant wave height H_1/3, m (sea state 3)
//! t1 = 5.79           # mean period T1, s; or give tp (modal period, T1 = 0.772 Tp)
//! heading = 180.0     # chi, deg: direction the waves travel (180 heading, 90 beam sea)
//! components = 100    # number of wave components
//! seed = 1            # random phases
//!
//! [simulation]
//! duration = 600.0    # s
//! method = "rk4"      # or "dopri5"
//! step = 0.01         # rk4 step, s
//! rtol = 1e-8         # dopri5
//! atol = 1e-10        # dopri5
//! max_step = 0.1      # dopri5, s
//!
//! [initial]           # initial load state, degrees and deg/s; trolley speed m/s
//! theta = 0.0
//! delta = 0.0
//! theta_rate = 0.0
//! delta_rate = 0.0
//! y_rate = 0.0
//!
//! [output]
//! interval = 0.1      # s between rows of the time series (a multiple of step)
//! ```
//! Unknown keys are errors, and so is every value out of its range; the message names the key.

use serde::Deserialize;
use std::fmt;
use std::path::{Path, PathBuf};

/// Ratio of the mean period T1 to the modal period Tp for the ITTC (modified
/// Pierson-Moskowitz) spectrum of eq. (3).
pub const T1_OVER_TP: f64 = 0.772;

/// The whole scenario.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    pub crane: Crane,
    pub trolley: Trolley,
    pub vessel: Vessel,
    pub sea: Sea,
    pub simulation: Simulation,
    pub initial: Initial,
    pub output: Output,
}

/// Crane parameters of Table 1.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Crane {
    pub m_t: f64,
    pub m_p: f64,
    pub h: f64,
    pub l: f64,
    pub x: f64,
    pub g: f64,
}

impl Default for Crane {
    fn default() -> Self {
        Self {
            m_t: 6000.0,
            m_p: 20000.0,
            h: 10.0,
            l: 8.0,
            x: 5.0,
            g: 9.81,
        }
    }
}

/// How the trolley moves.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum TrolleyMode {
    /// f_y = 0: the paper's Section 3.
    #[default]
    Free,
    /// Locked at `y0`: the model `crane_held` (the paper's Section 4).
    Held,
    /// f_y = -kp (y - set_point) - kd y'.
    Pd,
}

impl fmt::Display for TrolleyMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Free => "free",
            Self::Held => "held",
            Self::Pd => "pd",
        })
    }
}

/// The trolley settings.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Trolley {
    pub mode: TrolleyMode,
    pub y0: f64,
    pub set_point: f64,
    pub kp: f64,
    pub kd: f64,
}

impl Default for Trolley {
    fn default() -> Self {
        // kp, kd: 1 rad/s and damping ratio 0.7 for the trolley and payload mass together.
        Self {
            mode: TrolleyMode::Free,
            y0: 0.0,
            set_point: 0.0,
            kp: 26000.0,
            kd: 36400.0,
        }
    }
}

/// Where the RAOs come from.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub enum RaoSource {
    /// The vessel built into the program (the paper's semi-submersible).
    #[default]
    Builtin,
    /// A WAMIT `.4` file.
    Wamit(PathBuf),
    /// The prefix of WAMIT's hydrodynamic coefficient files (PREFIX.1, .3, .hst, .frc and .out
    /// or .gdf), from which the RAOs are solved.
    WamitCoefficients(PathBuf),
}

/// The vessel.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Vessel {
    pub rao: RaoSource,
}

impl<'de> Deserialize<'de> for Vessel {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct Raw {
            #[serde(default)]
            rao: Option<String>,
            #[serde(default)]
            wamit: Option<String>,
        }
        let raw = Raw::deserialize(d)?;
        Ok(Vessel {
            rao: match (raw.rao.as_deref(), raw.wamit.as_deref()) {
                (Some(_), Some(_)) => {
                    return Err(serde::de::Error::custom(
                        "vessel.rao and vessel.wamit are both given; give one (rao: a WAMIT .4 \
                         file or \"builtin\"; wamit: the prefix of WAMIT's coefficient files)",
                    ));
                }
                (None, Some("")) => {
                    return Err(serde::de::Error::custom(
                        "vessel.wamit: empty; give the prefix of WAMIT's coefficient files \
                         (PREFIX.1, .3, .hst, .frc)",
                    ));
                }
                (None, Some(p)) => RaoSource::WamitCoefficients(PathBuf::from(p)),
                (None | Some("builtin"), None) => RaoSource::Builtin,
                (Some(""), None) => {
                    return Err(serde::de::Error::custom(
                        "vessel.rao: empty; use \"builtin\" or the path of a WAMIT .4 file",
                    ));
                }
                (Some(p), None) => RaoSource::Wamit(PathBuf::from(p)),
            },
        })
    }
}

/// The sea state.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Sea {
    pub hs: f64,
    pub t1: Option<f64>,
    pub tp: Option<f64>,
    pub heading: f64,
    pub components: usize,
    pub seed: u64,
}

impl Default for Sea {
    fn default() -> Self {
        Self {
            hs: 0.88,
            t1: None,
            tp: None,
            heading: 180.0,
            components: 100,
            seed: 1,
        }
    }
}

impl Sea {
    /// Sea state 3 as in the reading notes: H_1/3 = 0.88 m, Tp = 7.5 s.
    pub const DEFAULT_TP: f64 = 7.5;

    /// The mean period T1 (s): `t1`, or `0.772 tp`, or the default sea state 3.
    pub fn mean_period(&self) -> f64 {
        match (self.t1, self.tp) {
            (Some(t1), _) => t1,
            (None, Some(tp)) => T1_OVER_TP * tp,
            (None, None) => T1_OVER_TP * Self::DEFAULT_TP,
        }
    }
}

/// The integration method.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum MethodName {
    #[default]
    Rk4,
    Dopri5,
}

/// Duration and integrator.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Simulation {
    pub duration: f64,
    pub method: MethodName,
    pub step: f64,
    pub rtol: f64,
    pub atol: f64,
    pub max_step: f64,
}

impl Default for Simulation {
    fn default() -> Self {
        Self {
            duration: 600.0,
            method: MethodName::Rk4,
            step: 0.01,
            rtol: 1e-8,
            atol: 1e-10,
            max_step: 0.1,
        }
    }
}

/// Initial state of the load and trolley (angles in degrees).
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Initial {
    pub theta: f64,
    pub delta: f64,
    pub theta_rate: f64,
    pub delta_rate: f64,
    pub y_rate: f64,
}

/// What is written.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Output {
    pub interval: f64,
}

impl Default for Output {
    fn default() -> Self {
        Self { interval: 0.1 }
    }
}

/// A configuration that cannot be used: where, and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ConfigError {
    /// The file, when the scenario came from one.
    pub file: Option<PathBuf>,
    /// What is wrong, naming the key.
    pub message: String,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.file {
            Some(p) => write!(f, "{}: {}", p.display(), self.message),
            None => write!(f, "scenario: {}", self.message),
        }
    }
}

impl std::error::Error for ConfigError {}

fn err(message: String) -> ConfigError {
    ConfigError {
        file: None,
        message,
    }
}

fn in_range(key: &str, v: f64, lo: f64, hi: f64, what: &str) -> Result<(), ConfigError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(err(format!("{key} = {v}: {what} (allowed {lo} to {hi})")))
    }
}

fn positive(key: &str, v: f64, hi: f64) -> Result<(), ConfigError> {
    if v.is_finite() && v > 0.0 && v <= hi {
        Ok(())
    } else {
        Err(err(format!(
            "{key} = {v}: must be positive and at most {hi}"
        )))
    }
}

impl Scenario {
    /// Parses TOML text; `file` is named in errors and anchors relative paths.
    pub fn from_toml(text: &str, file: Option<&Path>) -> Result<Self, ConfigError> {
        let mut s: Scenario = toml::from_str(text).map_err(|e| ConfigError {
            file: file.map(Path::to_path_buf),
            message: e.to_string().trim_end().to_string(),
        })?;
        if let Some(dir) = file.and_then(Path::parent) {
            match &s.vessel.rao {
                RaoSource::Wamit(p) if p.is_relative() => {
                    s.vessel.rao = RaoSource::Wamit(dir.join(p));
                }
                RaoSource::WamitCoefficients(p) if p.is_relative() => {
                    s.vessel.rao = RaoSource::WamitCoefficients(dir.join(p));
                }
                _ => {}
            }
        }
        s.validate().map_err(|mut e| {
            e.file = file.map(Path::to_path_buf);
            e
        })?;
        Ok(s)
    }

    /// Reads and checks a scenario file.
    pub fn load(path: &Path) -> Result<Self, ConfigError> {
        let text = std::fs::read_to_string(path).map_err(|e| ConfigError {
            file: Some(path.to_path_buf()),
            message: format!("cannot read: {e}"),
        })?;
        Self::from_toml(&text, Some(path))
    }

    /// Checks every value against its range; the error names the key.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let c = &self.crane;
        positive("crane.m_t", c.m_t, 1e8)?;
        positive("crane.m_p", c.m_p, 1e8)?;
        positive("crane.h", c.h, 1e3)?;
        positive("crane.l", c.l, 1e3)?;
        in_range("crane.x", c.x, -1e3, 1e3, "gantry position")?;
        positive("crane.g", c.g, 100.0)?;
        let t = &self.trolley;
        in_range("trolley.y0", t.y0, -1e3, 1e3, "trolley position")?;
        in_range(
            "trolley.set_point",
            t.set_point,
            -1e3,
            1e3,
            "trolley set point",
        )?;
        in_range("trolley.kp", t.kp, 0.0, 1e12, "must not be negative")?;
        in_range("trolley.kd", t.kd, 0.0, 1e12, "must not be negative")?;
        let s = &self.sea;
        positive("sea.hs", s.hs, 30.0)?;
        if s.t1.is_some() && s.tp.is_some() {
            return Err(err("sea.t1 and sea.tp are both given; give one".into()));
        }
        if let Some(t1) = s.t1 {
            in_range("sea.t1", t1, 1.0, 40.0, "mean wave period, s")?;
        }
        if let Some(tp) = s.tp {
            in_range("sea.tp", tp, 1.0, 50.0, "modal wave period, s")?;
        }
        in_range("sea.heading", s.heading, -360.0, 720.0, "wave heading, deg")?;
        if s.components == 0 || s.components > 100_000 {
            return Err(err(format!(
                "sea.components = {}: must be 1 to 100000",
                s.components
            )));
        }
        let m = &self.simulation;
        positive("simulation.duration", m.duration, 1e7)?;
        positive("simulation.step", m.step, 10.0)?;
        in_range("simulation.rtol", m.rtol, 1e-14, 0.1, "relative tolerance")?;
        in_range("simulation.atol", m.atol, 1e-16, 1.0, "absolute tolerance")?;
        positive("simulation.max_step", m.max_step, 100.0)?;
        let i = &self.initial;
        in_range("initial.theta", i.theta, -89.0, 89.0, "deg")?;
        in_range("initial.delta", i.delta, -180.0, 180.0, "deg")?;
        in_range("initial.theta_rate", i.theta_rate, -1e3, 1e3, "deg/s")?;
        in_range("initial.delta_rate", i.delta_rate, -1e3, 1e3, "deg/s")?;
        in_range("initial.y_rate", i.y_rate, -100.0, 100.0, "m/s")?;
        let dt = self.output.interval;
        positive("output.interval", dt, m.duration)?;
        if crate::sim::ode::output_count(0.0, m.duration, dt).is_err() {
            return Err(err(format!(
                "output.interval = {dt}: must divide simulation.duration = {}",
                m.duration
            )));
        }
        if m.method == MethodName::Rk4 {
            let r = (dt / m.step).round();
            if r < 1.0 || (r * m.step - dt).abs() > 1e-9 * dt {
                return Err(err(format!(
                    "output.interval = {dt}: must be a whole multiple of simulation.step = {}",
                    m.step
                )));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_file_is_the_paper_case() {
        let s = Scenario::from_toml("", None).unwrap();
        assert_eq!(s, Scenario::default());
        assert_eq!(s.crane.m_p, 20000.0);
        assert_eq!(s.trolley.mode, TrolleyMode::Free);
        assert_eq!(s.vessel.rao, RaoSource::Builtin);
        assert!((s.sea.mean_period() - 5.79).abs() < 1e-12);
        assert_eq!(s.sea.heading, 180.0);
    }

    #[test]
    fn values_are_read() {
        let s = Scenario::from_toml(
            "[sea]\nheading = 90\ntp = 8.0\nseed = 7\n[trolley]\nmode = \"pd\"\nkp = 1000\n\
             [simulation]\nmethod = \"dopri5\"\n[vessel]\nrao = \"semisub.4\"\n",
            Some(Path::new("cases/beam.toml")),
        )
        .unwrap();
        assert_eq!(s.sea.heading, 90.0);
        assert!((s.sea.mean_period() - 0.772 * 8.0).abs() < 1e-12);
        assert_eq!(s.sea.seed, 7);
        assert_eq!(s.trolley.mode, TrolleyMode::Pd);
        assert_eq!(s.trolley.kp, 1000.0);
        assert_eq!(s.simulation.method, MethodName::Dopri5);
        assert_eq!(
            s.vessel.rao,
            RaoSource::Wamit(PathBuf::from("cases/semisub.4"))
        );
    }

    #[test]
    fn wamit_prefix_is_relative_to_the_file_and_exclusive_with_rao() {
        let s = Scenario::from_toml(
            "[vessel]\nwamit = \"data/semisub\"\n",
            Some(Path::new("cases/beam.toml")),
        )
        .unwrap();
        assert_eq!(
            s.vessel.rao,
            RaoSource::WamitCoefficients(PathBuf::from("cases/data/semisub"))
        );
        let s = Scenario::from_toml(
            "[vessel]\nwamit = \"/abs/semisub\"\n",
            Some(Path::new("x.toml")),
        )
        .unwrap();
        assert_eq!(
            s.vessel.rao,
            RaoSource::WamitCoefficients(PathBuf::from("/abs/semisub"))
        );
        let e = error_of("[vessel]\nrao = \"a.4\"\nwamit = \"semisub\"\n");
        assert!(
            e.contains("x.toml") && e.contains("vessel.rao and vessel.wamit"),
            "{e}"
        );
        let e = error_of("[vessel]\nrao = \"builtin\"\nwamit = \"semisub\"\n");
        assert!(e.contains("both given"), "{e}");
        let e = error_of("[vessel]\nwamit = \"\"\n");
        assert!(e.contains("vessel.wamit: empty"), "{e}");
    }

    fn error_of(text: &str) -> String {
        Scenario::from_toml(text, Some(Path::new("x.toml")))
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn unknown_keys_are_named() {
        let e = error_of("[sea]\nhss = 1.0\n");
        assert!(e.contains("x.toml") && e.contains("hss"), "{e}");
        let e = error_of("[seas]\nhs = 1.0\n");
        assert!(e.contains("seas"), "{e}");
        let e = error_of("[vessel]\nraos = \"a\"\n");
        assert!(e.contains("raos"), "{e}");
    }

    #[test]
    fn out_of_range_values_are_named() {
        for (text, key) in [
            ("[sea]\nhs = -1.0", "sea.hs"),
            ("[sea]\nt1 = 0.1", "sea.t1"),
            ("[sea]\nt1 = 5.0\ntp = 7.0", "sea.t1"),
            ("[sea]\ncomponents = 0", "sea.components"),
            ("[crane]\nl = 0.0", "crane.l"),
            ("[simulation]\nduration = -5.0", "simulation.duration"),
            ("[simulation]\nstep = 0.03", "output.interval"),
            ("[output]\ninterval = 0.7", "output.interval"),
            ("[initial]\ntheta = 95.0", "initial.theta"),
            ("[trolley]\nkd = -1.0", "trolley.kd"),
            ("[trolley]\nmode = \"loose\"", "mode"),
            ("[sea]\nhs = \"big\"", "hs"),
        ] {
            let e = error_of(text);
            assert!(e.contains(key), "{text:?} gave {e:?}");
        }
    }
}
