//! Scenario settings: a TOML file whose every field defaults to the paper's case.
//!
//! ```toml
//! [crane]
//! model = "crane"     # crane (3 ship motions), crane_held, crane6 (6 motions, hoisting,
//!                     # damping): any model of the generated crate
//! m_t = 6000.0        # trolley mass, kg (Table 1)
//! m_p = 20000.0       # payload, kg
//! h = 10.0            # crane height, m
//! l = 8.0             # rope length, m (the initial one when hoisting)
//! x = 5.0             # gantry position, m (the initial one for crane_gantry)
//! m_g = 40000.0       # moving mass of the gantry, kg (crane_gantry)
//! g = 9.81            # m/s^2
//! damping = 0.0       # sway damping ratio zeta (crane6): b = 2 zeta m_p l^2 sqrt(g / l)
//!
//! [hoist]             # crane6 only: the rope length over time
//! profile = "constant" # or "move": from crane.l to `to`
//! to = 4.0            # m
//! speed = 0.5         # m/s, at most
//! accel = 0.2         # m/s^2, at most
//! start = 10.0        # s
//!
//! [trolley]
//! mode = "free"       # "free" (f_y = 0, the paper's case), "held" (locked), "pd";
//!                     # the default is "held" for a model where y is a parameter
//! y0 = 0.0            # initial (free, pd) or held (held) trolley position, m
//! set_point = 0.0     # pd: target position, m
//! kp = 26000.0        # pd: N/m
//! kd = 36400.0        # pd: N s/m
//!
//! [vessel]
//! rao = "builtin"     # or the path of a WAMIT .4 file (relative to this file)
//! # wamit = "semisub" # or, instead of rao: the prefix of WAMIT's coefficient files
//! #                   # semisub.1, .3, .hst, .frc (.out or .gdf), the RAOs solved from them
//! motions = "all"     # the ship motions that drive the crane: "all" six (what the model
//!                     # prescribes of them), "paper" (heave, roll, pitch only) or "none"
//!                     # (the ship still: calm water)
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
//!
//! [control]           # the drives: an input f_<name> drives the coordinate <name>
//! mode = "none"       # "none" ([trolley] decides), "held" (every drive braked), "pd" (a
//!                     # travel servo on each drive), "lqr" (from the emitted linearization)
//! sway_max = 1.0      # lqr: largest acceptable sway angle, deg (Bryson's rule)
//! travel_max = 0.5    # lqr: largest acceptable travel of a drive, m
//! speed_max = 0.5     # lqr: largest acceptable drive speed, m/s
//! force_g = 0.15      # drive force limit (and its Bryson weight): this many g times the
//!                     # drive's moving mass (its entry of the mass matrix at rest)
//! travel_limit = 1.0  # the drives push no further than this from where they start, m
//! servo_frequency = 1.0 # pd: natural frequency of the travel servo, rad/s (damping 0.7)
//! feedforward = "none" # lqr: ship-motion feedforward, "none", "exact" (the true motion),
//!                     # "measured" (sampled, its rates and accelerations smoothed)
//! sample_interval = 0.05 # measured: sampling interval of the ship motion, s
//!
//! [control.move]      # a point-to-point move of one drive (pd or lqr)
//! coordinate = "y"    # the driven coordinate; no move without it
//! distance = 10.0     # m
//! duration = 20.0     # s, the whole move, the shaper's delay included
//! ramp = 2.0          # s of acceleration of the trapezoid
//! start = 10.0        # s
//! shaper = "none"     # or "zv": zero vibration on the sway mode (pendulum frequency under
//!                     # pd, the closed loop's sway mode under lqr)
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
    pub hoist: HoistSettings,
    pub trolley: Trolley,
    pub vessel: Vessel,
    pub sea: Sea,
    pub simulation: Simulation,
    pub initial: Initial,
    pub output: Output,
    pub control: Control,
}

/// Crane parameters of Table 1.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Crane {
    /// The model of the generated crate (`harbor_eom::MODELS`).
    pub model: String,
    pub m_t: f64,
    pub m_p: f64,
    pub h: f64,
    pub l: f64,
    pub x: f64,
    pub g: f64,
    /// Moving mass of the gantry (crane_gantry).
    pub m_g: f64,
    /// Sway damping ratio zeta.
    pub damping: f64,
}

impl Default for Crane {
    fn default() -> Self {
        Self {
            model: "crane".into(),
            m_t: 6000.0,
            m_p: 20000.0,
            h: 10.0,
            l: 8.0,
            x: 5.0,
            g: 9.81,
            m_g: 40000.0,
            damping: 0.0,
        }
    }
}

/// How the rope length changes.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum HoistProfile {
    /// l = crane.l throughout.
    #[default]
    Constant,
    /// From crane.l to hoist.to.
    Move,
}

/// The hoisting settings.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct HoistSettings {
    pub profile: HoistProfile,
    pub to: f64,
    pub speed: f64,
    pub accel: f64,
    pub start: f64,
}

impl Default for HoistSettings {
    fn default() -> Self {
        // A container lowered by 4 m at a typical main-hoist speed with load.
        Self {
            profile: HoistProfile::Constant,
            to: 4.0,
            speed: 0.5,
            accel: 0.2,
            start: 10.0,
        }
    }
}

/// How the trolley moves.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq, clap::ValueEnum)]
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
    /// `None`: free where the trolley is a coordinate, held where it is a parameter.
    pub mode: Option<TrolleyMode>,
    pub y0: f64,
    pub set_point: f64,
    pub kp: f64,
    pub kd: f64,
}

impl Default for Trolley {
    fn default() -> Self {
        // kp, kd: 1 rad/s and damping ratio 0.7 for the trolley and payload mass together.
        Self {
            mode: None,
            y0: 0.0,
            set_point: 0.0,
            kp: 26000.0,
            kd: 36400.0,
        }
    }
}

/// How the drives are controlled.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum ControlMode {
    /// No controller of its own: the `[trolley]` table decides (the paper's laws).
    #[default]
    None,
    /// Every driven coordinate held (the drives braked).
    Held,
    /// A travel servo on each drive: f = -m w^2 (q - q0) - 1.4 m w q'.
    Pd,
    /// LQR from the emitted linearization about the still ship.
    Lqr,
}

impl fmt::Display for ControlMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::None => "none",
            Self::Held => "held",
            Self::Pd => "pd",
            Self::Lqr => "lqr",
        })
    }
}

/// The ship-motion feedforward of the LQR.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Feedforward {
    #[default]
    None,
    /// The true ship motion, its rates and accelerations.
    Exact,
    /// The motion sampled every `sample_interval`, its rates and accelerations estimated by
    /// the Savitzky-Golay smoother (the paper's Section 4).
    Measured,
}

impl fmt::Display for Feedforward {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::None => "none",
            Self::Exact => "exact",
            Self::Measured => "measured",
        })
    }
}

/// The input shaper of a move.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum ShaperName {
    #[default]
    None,
    /// Zero vibration (two impulses) on the sway mode.
    Zv,
}

impl fmt::Display for ShaperName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::None => "none",
            Self::Zv => "zv",
        })
    }
}

/// A point-to-point move of one drive.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct MoveSettings {
    /// The driven coordinate that moves; `None`: no move.
    pub coordinate: Option<String>,
    pub distance: f64,
    pub duration: f64,
    pub ramp: f64,
    pub start: f64,
    pub shaper: ShaperName,
}

impl Default for MoveSettings {
    fn default() -> Self {
        Self {
            coordinate: None,
            distance: 10.0,
            duration: 20.0,
            ramp: 2.0,
            start: 10.0,
            shaper: ShaperName::None,
        }
    }
}

/// The `[control]` table.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Control {
    pub mode: ControlMode,
    /// Largest acceptable sway angle (deg), for Bryson's weights.
    pub sway_max: f64,
    /// Largest acceptable travel of a drive (m).
    pub travel_max: f64,
    /// Largest acceptable drive speed (m/s).
    pub speed_max: f64,
    /// The force limit of each drive in g times its moving mass.
    pub force_g: f64,
    /// How far from its start a drive may push (m).
    pub travel_limit: f64,
    /// The travel servo's natural frequency (rad/s).
    pub servo_frequency: f64,
    pub feedforward: Feedforward,
    /// Sampling interval of the measured ship motion (s).
    pub sample_interval: f64,
    #[serde(rename = "move")]
    pub travel: MoveSettings,
}

impl Default for Control {
    fn default() -> Self {
        // 0.15 g: trolley drives are sized for 0.1-0.2 g of the moving mass; 1 m of travel:
        // the target of station keeping under sway control (the rails are far longer).
        Self {
            mode: ControlMode::None,
            sway_max: 1.0,
            travel_max: 0.5,
            speed_max: 0.5,
            force_g: 0.15,
            travel_limit: 1.0,
            servo_frequency: 1.0,
            feedforward: Feedforward::None,
            sample_interval: 0.05,
            travel: MoveSettings::default(),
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
    /// The ship motions that drive the crane: all six, or the paper's three (heave, roll,
    /// pitch; surge, sway and yaw held at zero).
    pub motions: ShipMotions,
}

/// Which ship motions drive the crane.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
pub enum ShipMotions {
    /// Surge, sway, heave, roll, pitch and yaw: what the model prescribes of them.
    #[default]
    #[serde(rename = "all")]
    All,
    /// Heave, roll and pitch only, as in the paper (eq. 4).
    #[serde(rename = "paper")]
    Paper,
    /// None: the ship is still (calm water), for moves and checks.
    #[serde(rename = "none")]
    None,
}

impl ShipMotions {
    /// Which of the six modes (surge..yaw) are used.
    pub fn mask(self) -> [bool; 6] {
        match self {
            ShipMotions::All => [true; 6],
            ShipMotions::Paper => [false, false, true, true, true, false],
            ShipMotions::None => [false; 6],
        }
    }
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
            #[serde(default)]
            motions: ShipMotions,
        }
        let raw = Raw::deserialize(d)?;
        Ok(Vessel {
            motions: raw.motions,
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
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq, clap::ValueEnum)]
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

fn check(limit: crate::limits::Limit, key: &str, v: f64) -> Result<(), ConfigError> {
    limit
        .check(key, v)
        .map(|_| ())
        .map_err(|e| err(e.to_string()))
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

    /// Checks every value against its range (the shared [`crate::limits`]); the error names
    /// the key.
    pub fn validate(&self) -> Result<(), ConfigError> {
        use crate::limits as lim;
        let c = &self.crane;
        if !harbor_eom::MODELS.contains(&c.model.as_str()) {
            return Err(err(format!(
                "crane.model = {:?}: not a model of the generated crate ({})",
                c.model,
                harbor_eom::MODELS.join(", ")
            )));
        }
        check(lim::MASS, "crane.m_t", c.m_t)?;
        check(lim::MASS, "crane.m_p", c.m_p)?;
        check(lim::LENGTH, "crane.h", c.h)?;
        check(lim::ROPE, "crane.l", c.l)?;
        check(lim::POSITION, "crane.x", c.x)?;
        check(lim::GRAVITY, "crane.g", c.g)?;
        check(lim::MASS, "crane.m_g", c.m_g)?;
        check(lim::DAMPING, "crane.damping", c.damping)?;
        let h = &self.hoist;
        if h.profile == HoistProfile::Move {
            check(lim::ROPE, "hoist.to", h.to)?;
            check(lim::HOIST_SPEED, "hoist.speed", h.speed)?;
            check(lim::HOIST_ACCEL, "hoist.accel", h.accel)?;
            check(lim::START, "hoist.start", h.start)?;
        }
        let t = &self.trolley;
        check(lim::POSITION, "trolley.y0", t.y0)?;
        check(lim::POSITION, "trolley.set_point", t.set_point)?;
        check(lim::GAIN, "trolley.kp", t.kp)?;
        check(lim::GAIN, "trolley.kd", t.kd)?;
        let s = &self.sea;
        check(lim::HS, "sea.hs", s.hs)?;
        if s.t1.is_some() && s.tp.is_some() {
            return Err(err("sea.t1 and sea.tp are both given; give one".into()));
        }
        if let Some(t1) = s.t1 {
            check(lim::T1, "sea.t1", t1)?;
        }
        if let Some(tp) = s.tp {
            check(lim::TP, "sea.tp", tp)?;
        }
        check(lim::HEADING, "sea.heading", s.heading)?;
        check(lim::COMPONENTS, "sea.components", s.components as f64)?;
        lim::SEED
            .check_integer("sea.seed", s.seed)
            .map_err(|e| err(e.to_string()))?;
        let m = &self.simulation;
        check(lim::DURATION, "simulation.duration", m.duration)?;
        check(lim::STEP, "simulation.step", m.step)?;
        check(lim::RTOL, "simulation.rtol", m.rtol)?;
        check(lim::ATOL, "simulation.atol", m.atol)?;
        check(lim::MAX_STEP, "simulation.max_step", m.max_step)?;
        let i = &self.initial;
        check(lim::SWAY_ANGLE, "initial.theta", i.theta)?;
        check(lim::SWAY_ANGLE, "initial.delta", i.delta)?;
        check(lim::ANGULAR_RATE, "initial.theta_rate", i.theta_rate)?;
        check(lim::ANGULAR_RATE, "initial.delta_rate", i.delta_rate)?;
        check(lim::SPEED, "initial.y_rate", i.y_rate)?;
        let k = &self.control;
        check(lim::CONTROL_ANGLE, "control.sway_max", k.sway_max)?;
        check(lim::LENGTH, "control.travel_max", k.travel_max)?;
        check(lim::DRIVE_SPEED, "control.speed_max", k.speed_max)?;
        check(lim::FORCE_G, "control.force_g", k.force_g)?;
        check(lim::LENGTH, "control.travel_limit", k.travel_limit)?;
        check(
            lim::SERVO_FREQUENCY,
            "control.servo_frequency",
            k.servo_frequency,
        )?;
        check(
            lim::SAMPLE_INTERVAL,
            "control.sample_interval",
            k.sample_interval,
        )?;
        let mv = &k.travel;
        if mv.coordinate.is_some() {
            check(lim::POSITION, "control.move.distance", mv.distance)?;
            check(lim::DURATION, "control.move.duration", mv.duration)?;
            check(lim::DURATION, "control.move.ramp", mv.ramp)?;
            check(lim::START, "control.move.start", mv.start)?;
            if mv.ramp > 0.5 * mv.duration {
                return Err(err(format!(
                    "control.move.ramp = {}: longer than half of control.move.duration = {}",
                    lim::readable(mv.ramp),
                    lim::readable(mv.duration)
                )));
            }
        }
        if k.mode != ControlMode::None && self.trolley.mode.is_some() {
            return Err(err(format!(
                "control.mode = \"{}\" and trolley.mode are both given: control.mode governs \
                 every drive, the trolley's too; give one",
                k.mode
            )));
        }
        if mv.coordinate.is_some() && !matches!(k.mode, ControlMode::Pd | ControlMode::Lqr) {
            return Err(err(format!(
                "control.move needs control.mode = \"pd\" or \"lqr\" (it is \"{}\")",
                k.mode
            )));
        }
        if k.feedforward != Feedforward::None && k.mode != ControlMode::Lqr {
            return Err(err(format!(
                "control.feedforward = \"{}\" needs control.mode = \"lqr\" (it is \"{}\")",
                k.feedforward, k.mode
            )));
        }
        let dt = self.output.interval;
        check(lim::OUTPUT_INTERVAL, "output.interval", dt)?;
        if dt > m.duration {
            return Err(err(format!(
                "output.interval = {}: longer than simulation.duration = {}",
                lim::readable(dt),
                lim::readable(m.duration)
            )));
        }
        if crate::sim::ode::output_count(0.0, m.duration, dt).is_err() {
            return Err(err(format!(
                "output.interval = {}: must divide simulation.duration = {}",
                lim::readable(dt),
                lim::readable(m.duration)
            )));
        }
        let rows = m.duration / dt;
        if rows > lim::MAX_OUTPUT_ROWS {
            return Err(err(format!(
                "simulation.duration / output.interval = {:.3e} output rows (about {:.0} GB of \
                 CSV), beyond the limit of {:.0e}: raise output.interval",
                rows,
                rows * 250.0 / 1e9,
                lim::MAX_OUTPUT_ROWS
            )));
        }
        let steps = match m.method {
            MethodName::Rk4 => m.duration / m.step,
            MethodName::Dopri5 => m.duration / m.max_step,
        };
        if steps > crate::sim::ode::MAX_STEPS {
            return Err(err(format!(
                "simulation.duration / step = {steps:.3e} steps (about {:.0} minutes of \
                 computing), beyond the limit of {:.0e}: choose a larger step or a shorter \
                 duration",
                steps * 2e-6 / 60.0,
                crate::sim::ode::MAX_STEPS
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
        assert_eq!(s.trolley.mode, None);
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
        assert_eq!(s.trolley.mode, Some(TrolleyMode::Pd));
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
