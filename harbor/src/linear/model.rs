//! The linear model about an equilibrium, its checks, and the poles of A.

use super::LinearError;
use nalgebra::DMatrix;
use num_complex::Complex64;
use serde::{Deserialize, Serialize};

/// The six ship motions in WAMIT's mode order (modes 1 to 6). A model's prescribed motions
/// are named with these to be matched with the ship's RAOs.
pub const SHIP_MOTIONS: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];

/// The units of [`SHIP_MOTIONS`], per metre of wave amplitude in an RAO.
pub const SHIP_MOTION_UNITS: [&str; 6] = ["m", "m", "m", "rad", "rad", "rad"];

/// A named quantity: a coordinate of the crane or a prescribed motion of the ship.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Channel {
    /// Short name, as in the equations ("theta").
    pub name: String,
    /// SI unit ("rad" or "m").
    pub unit: String,
    /// What it is, for reports.
    pub description: String,
}

impl Channel {
    /// A channel from its parts.
    pub fn new(name: &str, unit: &str, description: &str) -> Self {
        Channel {
            name: name.to_string(),
            unit: unit.to_string(),
            description: description.to_string(),
        }
    }

    /// The ship motion of WAMIT mode `mode` (1 = surge ... 6 = yaw), or `None` past 6.
    pub fn ship_motion(mode: usize) -> Option<Self> {
        let i = mode.checked_sub(1)?;
        let descriptions = [
            "surge, along x (forward)",
            "sway, along y (to port)",
            "heave, along z (up)",
            "roll about x (port side up)",
            "pitch about y (bow down)",
            "yaw about z (bow to port)",
        ];
        Some(Channel::new(
            SHIP_MOTIONS.get(i)?,
            SHIP_MOTION_UNITS[i],
            descriptions[i],
        ))
    }

    /// All six ship motions in WAMIT order.
    pub fn ship_motions() -> Vec<Self> {
        (1..=6).filter_map(Channel::ship_motion).collect()
    }
}

/// A linear model about an equilibrium: x = (q, q') with n coordinates, driven by m prescribed
/// motions s (here the six ship motions surge, sway, heave, roll, pitch, yaw, in that order):
/// x' = A x + E0 s + E1 s' + E2 s''.
///
/// The first n rows of A are (0 I) and the first n rows of every E are zero (q' is the rate
/// of q); [`LinearModel::validate`] checks this, the dimensions, the names and that every
/// entry is finite. The motions are matched with the ship's RAOs by name (see
/// [`SHIP_MOTIONS`]), so a model may use any of the six in any order.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearModel {
    /// The n coordinates q: name ("theta"), unit ("rad" or "m"), what it is.
    pub coordinates: Vec<Channel>,
    /// The m prescribed motions, same order as E's columns.
    pub motions: Vec<Channel>,
    /// 2n x 2n.
    pub a: DMatrix<f64>,
    /// E0, E1, E2, each 2n x m: the coefficients of s, s' and s''.
    pub e: [DMatrix<f64>; 3],
}

/// The kind of a pole of A.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PoleKind {
    /// At zero: a neutral coordinate (a free trolley is a double integrator). Its response is
    /// finite at every w > 0; the frequency grid never contains w = 0.
    Zero,
    /// Negative real part: a damped mode.
    Damped,
    /// On the imaginary axis away from zero: an undamped resonance (an error for the analysis).
    Undamped,
    /// Positive real part: unstable (an error for the analysis).
    Unstable,
}

/// A pole of A (an eigenvalue, 1/s) with its natural frequency and damping ratio.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pole {
    pub re: f64,
    pub im: f64,
    pub kind: PoleKind,
    /// |lambda| (rad/s).
    pub natural_frequency: f64,
    /// -Re(lambda) / |lambda| (zero for a pole at zero).
    pub damping_ratio: f64,
}

/// Relative tolerance below which |lambda| counts as zero. A double pole at zero (a Jordan
/// block) is computed to about sqrt(eps) ~ 1.5e-8 times the scale of A, so the margin is
/// wide; a genuine mode below 1e-6 times that scale (rad/s) would be taken for neutral.
pub const ZERO_POLE_TOLERANCE: f64 = 1e-6;
/// Relative tolerance below which |Re lambda| counts as zero (an undamped pole). Rounding
/// puts an undamped pole about 1e-15 off the axis; a damping ratio below about 1e-9 is
/// treated as none.
pub const AXIS_TOLERANCE: f64 = 1e-9;

impl LinearModel {
    /// A checked model (see [`LinearModel::validate`]).
    pub fn new(
        coordinates: Vec<Channel>,
        motions: Vec<Channel>,
        a: DMatrix<f64>,
        e: [DMatrix<f64>; 3],
    ) -> Result<Self, LinearError> {
        let m = LinearModel {
            coordinates,
            motions,
            a,
            e,
        };
        m.validate()?;
        Ok(m)
    }

    /// Number of coordinates n.
    pub fn n(&self) -> usize {
        self.coordinates.len()
    }

    /// Number of prescribed motions m.
    pub fn m(&self) -> usize {
        self.motions.len()
    }

    /// The 2n state channels: the coordinates, then their rates (named `<name>_rate`, unit
    /// `<unit>/s`).
    pub fn state_channels(&self) -> Vec<Channel> {
        let mut out = self.coordinates.clone();
        out.extend(self.coordinates.iter().map(|c| Channel {
            name: format!("{}_rate", c.name),
            unit: format!("{}/s", c.unit),
            description: format!("rate of {}", c.name),
        }));
        out
    }

    /// Checks dimensions, names, finiteness and the layout x = (q, q').
    pub fn validate(&self) -> Result<(), LinearError> {
        let (n, m) = (self.n(), self.m());
        if n == 0 {
            return Err(LinearError::Model("no coordinates (n = 0)".into()));
        }
        if m == 0 {
            return Err(LinearError::Model("no prescribed motions (m = 0)".into()));
        }
        let states = self.state_channels();
        check_names("coordinate", &states)?;
        check_names("motion", &self.motions)?;
        if self.a.shape() != (2 * n, 2 * n) {
            return Err(LinearError::Model(format!(
                "A is {}x{}, expected {}x{} (2n for n = {n} coordinates)",
                self.a.nrows(),
                self.a.ncols(),
                2 * n,
                2 * n
            )));
        }
        for (k, e) in self.e.iter().enumerate() {
            if e.shape() != (2 * n, m) {
                return Err(LinearError::Model(format!(
                    "E{k} is {}x{}, expected {}x{m} (2n x m for n = {n} coordinates, m = {m} \
                     motions)",
                    e.nrows(),
                    e.ncols(),
                    2 * n
                )));
            }
        }
        for i in 0..2 * n {
            for j in 0..2 * n {
                let v = self.a[(i, j)];
                if !v.is_finite() {
                    return Err(LinearError::Model(format!(
                        "A[{}, {}] (row of d{}/dt, column {}) is {v}",
                        i, j, states[i].name, states[j].name
                    )));
                }
            }
        }
        for (k, e) in self.e.iter().enumerate() {
            for i in 0..2 * n {
                for j in 0..m {
                    let v = e[(i, j)];
                    if !v.is_finite() {
                        return Err(LinearError::Model(format!(
                            "E{k}[{i}, {j}] (row of d{}/dt, motion {}) is {v}",
                            states[i].name, self.motions[j].name
                        )));
                    }
                }
            }
        }
        // x = (q, q'): dq_i/dt = q'_i exactly.
        for i in 0..n {
            for j in 0..2 * n {
                let want = if j == n + i { 1.0 } else { 0.0 };
                let v = self.a[(i, j)];
                if (v - want).abs() > 1e-9 {
                    return Err(LinearError::Model(format!(
                        "the state must be x = (q, q'): row {i} of A (d{}/dt) must be {}, but \
                         A[{i}, {j}] (column {}) is {v}, expected {want}",
                        states[i].name,
                        states[n + i].name,
                        states[j].name
                    )));
                }
            }
            for (k, e) in self.e.iter().enumerate() {
                let scale = e.amax().max(1.0);
                for j in 0..m {
                    let v = e[(i, j)];
                    if v.abs() > 1e-9 * scale {
                        return Err(LinearError::Model(format!(
                            "the state must be x = (q, q'): d{}/dt = {} has no motion term, \
                             but E{k}[{i}, {j}] (motion {}) is {v}",
                            states[i].name,
                            states[n + i].name,
                            self.motions[j].name
                        )));
                    }
                }
            }
        }
        Ok(())
    }

    /// The index of each motion in WAMIT's mode order (0 = surge ... 5 = yaw), matched by name
    /// with [`SHIP_MOTIONS`].
    pub fn ship_modes(&self) -> Result<Vec<usize>, LinearError> {
        self.motions
            .iter()
            .map(|c| {
                SHIP_MOTIONS
                    .iter()
                    .position(|s| *s == c.name)
                    .ok_or_else(|| {
                        LinearError::Model(format!(
                            "motion `{}` is not a ship motion; expected one of {}",
                            c.name,
                            SHIP_MOTIONS.join(", ")
                        ))
                    })
            })
            .collect()
    }

    /// The poles of A (its eigenvalues), classified, sorted by imaginary then real part.
    pub fn poles(&self) -> Result<Vec<Pole>, LinearError> {
        self.validate()?;
        let scale = self.a.row_iter().map(|r| r.abs().sum()).fold(1.0, f64::max);
        let schur = nalgebra::linalg::Schur::try_new(self.a.clone(), f64::EPSILON, 100_000)
            .ok_or_else(|| {
                LinearError::Eigenvalues(format!(
                    "the Schur iteration on the {}x{} matrix A did not converge",
                    self.a.nrows(),
                    self.a.ncols()
                ))
            })?;
        let mut poles: Vec<Pole> = schur
            .complex_eigenvalues()
            .iter()
            .map(|l| classify(*l, scale))
            .collect();
        poles.sort_by(|a, b| a.im.total_cmp(&b.im).then(a.re.total_cmp(&b.re)));
        Ok(poles)
    }

    /// The poles, or an error naming the undamped or unstable ones: the analysis needs every
    /// pole in the open left half-plane or at zero.
    pub fn stable_poles(&self) -> Result<Vec<Pole>, LinearError> {
        let poles = self.poles()?;
        let pick = |k: PoleKind| -> Vec<(f64, f64)> {
            poles
                .iter()
                .filter(|p| p.kind == k)
                .map(|p| (p.re, p.im))
                .collect()
        };
        let unstable = pick(PoleKind::Unstable);
        if !unstable.is_empty() {
            return Err(LinearError::Unstable { poles: unstable });
        }
        let undamped = pick(PoleKind::Undamped);
        if !undamped.is_empty() {
            return Err(LinearError::UndampedResonance { poles: undamped });
        }
        Ok(poles)
    }

    /// The model with a linear viscous damping `per_second` (1/s) added to coordinate
    /// `name`: q''_j gains -per_second q'_j. For a mode of natural frequency w_n mostly in
    /// q_j this is a damping ratio per_second / (2 w_n).
    pub fn with_damping(&self, name: &str, per_second: f64) -> Result<Self, LinearError> {
        if !per_second.is_finite() {
            return Err(LinearError::Parameter {
                name: format!("damping of `{name}` (1/s)"),
                value: per_second,
                expected: "a finite number",
            });
        }
        let j = self
            .coordinates
            .iter()
            .position(|c| c.name == name)
            .ok_or_else(|| {
                LinearError::Model(format!(
                    "no coordinate `{name}`; the coordinates are {}",
                    names(&self.coordinates)
                ))
            })?;
        let n = self.n();
        let mut out = self.clone();
        out.a[(n + j, n + j)] -= per_second;
        Ok(out)
    }
}

fn classify(l: Complex64, scale: f64) -> Pole {
    let r = l.norm();
    let kind = if r <= ZERO_POLE_TOLERANCE * scale {
        PoleKind::Zero
    } else if l.re > AXIS_TOLERANCE * scale {
        PoleKind::Unstable
    } else if l.re.abs() <= AXIS_TOLERANCE * scale {
        PoleKind::Undamped
    } else {
        PoleKind::Damped
    };
    Pole {
        re: l.re,
        im: l.im,
        kind,
        natural_frequency: r,
        damping_ratio: if kind == PoleKind::Zero {
            0.0
        } else {
            -l.re / r
        },
    }
}

pub(crate) fn names(c: &[Channel]) -> String {
    c.iter()
        .map(|c| c.name.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

fn check_names(what: &str, channels: &[Channel]) -> Result<(), LinearError> {
    for (i, c) in channels.iter().enumerate() {
        if c.name.trim().is_empty() {
            return Err(LinearError::Model(format!("{what} {i} has an empty name")));
        }
        if let Some(j) = channels[..i].iter().position(|d| d.name == c.name) {
            return Err(LinearError::Model(format!(
                "{what} name `{}` is used twice (positions {j} and {i}; a coordinate `x` \
                 names its rate `x_rate`)",
                c.name
            )));
        }
    }
    Ok(())
}
