//! From the scenario's `[control]` table to a controller, for any model: the drives (an
//! input `f_<name>` drives the coordinate `<name>`), what each moves (its entry of the mass
//! matrix at rest) and its force limit, the LQR designed from the emitted linearization about
//! the still ship, the travel servo, the ship-motion feedforward (exact, or measured and
//! smoothed as in the paper's Section 4) and the point-to-point moves with their shaper.
//!
//! Nothing here knows a model by name: the drives, the weights and the modes all come from
//! what the model declares and from its linearization.

use super::linearize::{rest_linearization, still_prescribed};
use super::plant::SHIP_MOTIONS;
use super::scenario::Setup;
use super::smoother::SavitzkyGolay;
use crate::config::{ControlMode, Feedforward, Scenario, ShaperName};
use crate::control::{
    AxisMove, ControlError, Controller, DriveLimits, InputLimit, Lqr, LqrDesign, LqrWeights, Mode,
    Prescribed, Profile, RefSample, Setpoint, Shaped, Shaper, ShipFeedforward, Trapezoid, lqr,
    modes,
};
use crate::ship::ShipMotionSource;
use harbor_eom::{Linearization, Model};
use nalgebra::DMatrix;
use std::sync::Arc;

/// Damping ratio of the travel servo of `control.mode = "pd"`.
pub const SERVO_DAMPING: f64 = 0.7;

/// The most samples of a measured ship motion held for the feedforward (about 300 MB with
/// the rates and accelerations of six motions): a longer run needs a longer interval.
pub const MAX_MEASURED_SAMPLES: f64 = 2e6;

/// An input that pushes one coordinate.
#[derive(Clone, Debug, PartialEq)]
pub struct Drive {
    /// Index among the model's inputs.
    pub input: usize,
    /// Index of the coordinate it drives.
    pub coordinate: usize,
    pub input_name: &'static str,
    pub coordinate_name: &'static str,
    /// The coordinate's diagonal entry of the mass matrix at rest (kg): what the drive
    /// accelerates (for the trolley m_t + m_p, for the gantry m_g + m_t + m_p).
    pub mass: f64,
    /// The force limit (N): `control.force_g` g times `mass`.
    pub force_max: f64,
}

/// The controller of a scenario, designed: everything a report needs to say what it is.
#[derive(Clone, Debug)]
pub struct Design {
    pub mode: ControlMode,
    pub drives: Vec<Drive>,
    /// The gain on the model's whole state x = (q, q') (inputs x 2n; zero columns for held
    /// coordinates): u = u_ref - K (x - x_ref).
    pub k: DMatrix<f64>,
    pub limits: DriveLimits,
    /// The LQR's solution (`lqr` only).
    pub lqr: Option<LqrDesign>,
    /// The modes with every drive held: the pendulum.
    pub open_loop: Vec<Mode>,
    /// The modes of the closed loop (A - B K).
    pub closed_loop: Vec<Mode>,
    /// The linearization about the rest state with the drives free.
    pub linearization: Linearization,
    /// The rest state (q, q') and prescribed motions (s, s', s'') it is taken at.
    pub x0: Vec<f64>,
    pub s0: Vec<f64>,
}

impl Design {
    /// The mode an input shaper is designed on: the least damped oscillatory mode of the
    /// closed loop under `lqr`, of the drives held (the pendulum) under `pd`.
    pub fn sway_mode(&self) -> Option<Mode> {
        let set = match self.mode {
            ControlMode::Lqr => &self.closed_loop,
            _ => &self.open_loop,
        };
        set.iter()
            .filter(|m| m.eigenvalue.im > 1e-9)
            .min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio))
            .copied()
    }
}

/// The drives of `model`: each input `f_<name>` with the coordinate `<name>`. Errors name the
/// model and the input that drives no coordinate.
pub fn drive_pairs(model: &dyn Model) -> Result<Vec<(usize, usize)>, String> {
    let coords = model.coordinates();
    if model.inputs().is_empty() {
        return Err(format!(
            "model `{}` has no inputs: there is no drive to control (crane_gantry drives x \
             and y, crane and crane6 drive y)",
            model.name()
        ));
    }
    model
        .inputs()
        .iter()
        .enumerate()
        .map(|(i, u)| {
            u.name
                .strip_prefix("f_")
                .and_then(|c| coords.iter().position(|q| q.name == c))
                .map(|c| (i, c))
                .ok_or_else(|| {
                    format!(
                        "model `{}`: input `{}` drives no coordinate; control needs every \
                         input named f_<coordinate> (f_y drives y)",
                        model.name(),
                        u.name
                    )
                })
        })
        .collect()
}

/// The rest state of `setup`: its initial positions with every rate zero, and the prescribed
/// motions of the still ship with the rope at its initial length.
pub fn rest(setup: &Setup) -> (Vec<f64>, Vec<f64>) {
    let m = &*setup.model;
    let n = m.coordinates().len();
    let mut x0 = setup.x0.clone();
    x0[n..].fill(0.0);
    (x0, still_prescribed(m, setup.hoist.at(0.0)[0]))
}

fn eigen_modes(a: &DMatrix<f64>) -> Vec<Mode> {
    if a.nrows() == 0 {
        return Vec::new();
    }
    let ev: Vec<_> = a.clone().complex_eigenvalues().iter().copied().collect();
    modes(&ev)
}

fn control_error(e: ControlError) -> String {
    format!("control: {e}")
}

/// Designs the controller of `sc` (`control.mode` = "pd" or "lqr") for `setup`.
pub fn design(sc: &Scenario, setup: &Setup) -> Result<Design, String> {
    let k_set = &sc.control;
    let model = &*setup.model;
    let name = model.name();
    let n = model.coordinates().len();
    let pairs = drive_pairs(model)?;
    let (x0, s0) = rest(setup);
    let q0 = &x0[..n];
    let zeros = vec![0.0; n];
    let mut mm = vec![0.0; n * n];
    let mut c = vec![0.0; n];
    model
        .mass_matrix_and_bias(q0, &zeros, &s0, &mut mm, &mut c)
        .map_err(|e| format!("control: the rest state of `{name}`: {e}"))?;
    let drives: Vec<Drive> = pairs
        .iter()
        .map(|&(input, coordinate)| {
            let mass = mm[coordinate * n + coordinate];
            Drive {
                input,
                coordinate,
                input_name: model.inputs()[input].name,
                coordinate_name: model.coordinates()[coordinate].name,
                mass,
                force_max: k_set.force_g * sc.crane.g * mass,
            }
        })
        .collect();
    for d in &drives {
        if setup.held[d.coordinate] {
            return Err(format!(
                "control.mode = \"{}\": the coordinate {} of `{name}` that {} drives is held",
                k_set.mode, d.coordinate_name, d.input_name
            ));
        }
    }
    let rope = setup.hoist.at(0.0)[0];
    let lin = rest_linearization(model, q0, &setup.held, rope)
        .map_err(|e| format!("control: the linearization at rest: {e}"))?;
    let mut held_drives = setup.held.clone();
    for d in &drives {
        held_drives[d.coordinate] = true;
    }
    let open_loop = if held_drives.iter().all(|&h| h) {
        Vec::new()
    } else {
        let l = rest_linearization(model, q0, &held_drives, rope)
            .map_err(|e| format!("control: the linearization with the drives held: {e}"))?;
        eigen_modes(&l.a)
    };
    let limits = DriveLimits {
        inputs: drives
            .iter()
            .map(|d| {
                InputLimit::force_and_travel(
                    d.input_name,
                    d.force_max,
                    d.coordinate,
                    q0[d.coordinate] - k_set.travel_limit,
                    q0[d.coordinate] + k_set.travel_limit,
                )
            })
            .collect(),
    };
    let nu = drives.len();
    // The gain on the moving coordinates' state (lin.coordinates, then their rates).
    let kk = lin.coordinates.len();
    let moving = |i: usize| lin.coordinates.iter().position(|&c| c == i);
    let mut k_moving = DMatrix::zeros(nu, 2 * kk);
    let mut lqr_design = None;
    match k_set.mode {
        ControlMode::Pd => {
            let w = k_set.servo_frequency;
            for d in &drives {
                let a = moving(d.coordinate).expect("a drive's coordinate is not held");
                k_moving[(d.input, a)] = d.mass * w * w;
                k_moving[(d.input, kk + a)] = 2.0 * SERVO_DAMPING * d.mass * w;
            }
        }
        ControlMode::Lqr => {
            // Rates: the largest acceptable angle at the fastest mode of the pendulum.
            let w_fast = open_loop
                .iter()
                .map(|m| m.natural_frequency)
                .fold(0.0, f64::max);
            let w_fast = if w_fast > 0.0 { w_fast } else { 1.0 };
            let sway = k_set.sway_max.to_radians();
            let coords = model.coordinates();
            let mut positions = Vec::new();
            let mut rates = Vec::new();
            for &i in &lin.coordinates {
                let q = &coords[i];
                let driven = drives.iter().any(|d| d.coordinate == i);
                let (p, r) = if !driven && q.unit == "rad" {
                    (sway, sway * w_fast)
                } else {
                    (k_set.travel_max, k_set.speed_max)
                };
                positions.push((q.name.to_string(), p));
                rates.push((format!("{}'", q.name), r));
            }
            let states: Vec<(&str, f64)> = positions
                .iter()
                .chain(&rates)
                .map(|(s, v)| (s.as_str(), *v))
                .collect();
            let inputs: Vec<(&str, f64)> =
                drives.iter().map(|d| (d.input_name, d.force_max)).collect();
            let weights = LqrWeights::bryson(&states, &inputs).map_err(control_error)?;
            let design = lqr(&lin.a, &lin.b, &weights)
                .map_err(|e| format!("control.mode = \"lqr\" on `{name}`: {e}"))?;
            k_moving.copy_from(&design.k);
            lqr_design = Some(design);
        }
        ControlMode::None | ControlMode::Held => {
            return Err(format!(
                "control.mode = \"{}\" has no controller to design",
                k_set.mode
            ));
        }
    }
    let closed_loop = eigen_modes(&(&lin.a - &lin.b * &k_moving));
    // The same gain on the model's whole state, zero on held coordinates.
    let mut k = DMatrix::zeros(nu, 2 * n);
    for (a, &i) in lin.coordinates.iter().enumerate() {
        k.column_mut(i).copy_from(&k_moving.column(a));
        k.column_mut(n + i).copy_from(&k_moving.column(kk + a));
    }
    Ok(Design {
        mode: k_set.mode,
        drives,
        k,
        limits,
        lqr: lqr_design,
        open_loop,
        closed_loop,
        linearization: lin,
        x0,
        s0,
    })
}

/// A profile that starts at `start` instead of 0.
#[derive(Clone, Debug)]
struct Delayed<P> {
    start: f64,
    profile: P,
}

impl<P: Profile> Profile for Delayed<P> {
    fn duration(&self) -> f64 {
        self.start + self.profile.duration()
    }
    fn sample(&self, t: f64) -> RefSample {
        self.profile.sample(t - self.start)
    }
}

/// The controller of `sc` for `setup` on the ship motion `motion` (`pd` or `lqr`).
pub fn controller(
    sc: &Scenario,
    setup: &Setup,
    motion: &ShipMotionSource,
) -> Result<Box<dyn Controller>, String> {
    let d = design(sc, setup)?;
    controller_of(sc, setup, &d, motion)
}

/// The controller of a design: the gain, the reference (rest, or the move), the limits, the
/// feedforward.
pub fn controller_of(
    sc: &Scenario,
    setup: &Setup,
    d: &Design,
    motion: &ShipMotionSource,
) -> Result<Box<dyn Controller>, String> {
    let model = &*setup.model;
    let nu = model.inputs().len();
    let mv = &sc.control.travel;
    let reference: Arc<dyn crate::control::Reference> = match &mv.coordinate {
        None => Arc::new(Setpoint {
            x: d.x0.clone(),
            u: vec![0.0; nu],
        }),
        Some(cname) => {
            let drive = d
                .drives
                .iter()
                .find(|dr| dr.coordinate_name == cname)
                .ok_or_else(|| {
                    format!(
                        "control.move.coordinate = {cname:?}: not a driven coordinate of `{}` \
                         (driven: {})",
                        model.name(),
                        d.drives
                            .iter()
                            .map(|dr| dr.coordinate_name)
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                })?;
            let shaper = match mv.shaper {
                ShaperName::None => Shaper::unshaped(),
                ShaperName::Zv => {
                    let m = d.sway_mode().ok_or_else(|| {
                        format!(
                            "control.move.shaper = \"zv\": `{}` has no oscillatory mode to \
                             shape for",
                            model.name()
                        )
                    })?;
                    // An undamped pendulum's eigenvalues carry rounding (zeta ~ -1e-33).
                    let zeta = if m.damping_ratio.abs() < 1e-9 {
                        0.0
                    } else {
                        m.damping_ratio
                    };
                    Shaper::zv(m.natural_frequency, zeta).map_err(control_error)?
                }
            };
            let base_duration = mv.duration - shaper.duration();
            if base_duration < 2.0 * mv.ramp {
                return Err(format!(
                    "control.move.duration = {} s: the shaper takes {:.3} s of it, too little \
                     is left for two ramps of control.move.ramp = {} s",
                    mv.duration,
                    shaper.duration(),
                    mv.ramp
                ));
            }
            let base = Trapezoid::new(d.x0[drive.coordinate], mv.distance, base_duration, mv.ramp)
                .map_err(control_error)?;
            let profile = Delayed {
                start: mv.start,
                profile: Shaped::new(base, shaper),
            };
            let axis = AxisMove::new(d.x0.clone(), nu, drive.coordinate, Arc::new(profile))
                .and_then(|a| a.with_force_feedforward(drive.input, drive.mass))
                .map_err(control_error)?;
            Arc::new(axis)
        }
    };
    let mut limits = d.limits.clone();
    if let Some(cname) = &mv.coordinate {
        // A move's travel limit is about its path, not its start.
        for l in &mut limits.inputs {
            if let Some(t) = &mut l.travel
                && model.coordinates()[t.coordinate].name == cname
            {
                let (a, b) = (d.x0[t.coordinate], d.x0[t.coordinate] + mv.distance);
                t.min = a.min(b) - sc.control.travel_limit;
                t.max = a.max(b) + sc.control.travel_limit;
            }
        }
    }
    let mut law = Lqr::new(d.k.clone(), limits)
        .and_then(|l| l.with_reference(reference))
        .map_err(control_error)?;
    if sc.control.feedforward == Feedforward::None {
        return Ok(Box::new(law));
    }
    let lin = &d.linearization;
    let ns = model.prescribed().len();
    let ship_slot: Vec<bool> = model
        .prescribed()
        .iter()
        .map(|q| SHIP_MOTIONS.contains(&q.name))
        .collect();
    // The excitation by the ship's motions only (the rope's length is not a disturbance).
    let rows = lin.a.nrows();
    let e = DMatrix::from_fn(rows, 3 * ns, |r, col| {
        let (order, k) = (col / ns, col % ns);
        if ship_slot[k] {
            lin.e[order][(r, k)]
        } else {
            0.0
        }
    });
    let ff = ShipFeedforward::static_cancellation(&lin.b, &e).map_err(control_error)?;
    law = law.with_ship_feedforward(ff).map_err(control_error)?;
    match sc.control.feedforward {
        Feedforward::Measured => Ok(Box::new(Measured::new(law, sc, setup, motion)?)),
        _ => Ok(Box::new(law)),
    }
}

/// A controller whose ship motion is measured: sampled every `sample_interval` and smoothed
/// (values, rates and accelerations by the Savitzky-Golay smoother, as the paper's Section 4
/// does with the IMU's record), interpolated linearly between samples. The smoother is
/// centred, so this is the off-line estimate: a causal one lags and can only do worse.
pub struct Measured<C> {
    inner: C,
    dt: f64,
    /// Per prescribed motion of the model: the smoothed value, rate and acceleration, or
    /// `None` for one that is not a ship motion (passed through as given).
    tables: Vec<Option<[Vec<f64>; 3]>>,
    s: [Vec<f64>; 3],
}

impl<C: Controller> Measured<C> {
    /// Samples `motion` over the scenario's duration.
    pub fn new(
        inner: C,
        sc: &Scenario,
        setup: &Setup,
        motion: &ShipMotionSource,
    ) -> Result<Self, String> {
        let dt = sc.control.sample_interval;
        let samples = (sc.simulation.duration / dt).ceil() + 2.0;
        if samples > MAX_MEASURED_SAMPLES {
            return Err(format!(
                "control.feedforward = \"measured\": {samples:.3e} samples of the ship motion \
                 (about {:.0} MB) for simulation.duration = {} s at control.sample_interval = \
                 {dt} s, beyond the limit of {MAX_MEASURED_SAMPLES:.0e}: raise the interval",
                samples * 6.0 * 3.0 * 8.0 / 1e6,
                sc.simulation.duration
            ));
        }
        let count = samples as usize;
        let mask = sc.vessel.motions.mask();
        let mut raw = vec![vec![0.0; count]; 6];
        for j in 0..count {
            let m = motion.sample(j as f64 * dt).to_array();
            for (mode, r) in raw.iter_mut().enumerate() {
                r[j] = if mask[mode] { m[mode][0] } else { 0.0 };
            }
        }
        let smoother = SavitzkyGolay::for_interval(dt);
        let mut by_mode: Vec<Option<[Vec<f64>; 3]>> = vec![None; 6];
        let tables = setup
            .model
            .prescribed()
            .iter()
            .map(|q| {
                let Some(mode) = SHIP_MOTIONS.iter().position(|&m| m == q.name) else {
                    return Ok(None);
                };
                if by_mode[mode].is_none() {
                    let s = smoother
                        .smooth(&raw[mode], dt)
                        .map_err(|e| format!("control: measured ship motion: {e}"))?;
                    by_mode[mode] = Some([s.value, s.rate, s.accel]);
                }
                Ok(by_mode[mode].clone())
            })
            .collect::<Result<Vec<_>, String>>()?;
        let ns = tables.len();
        Ok(Self {
            inner,
            dt,
            tables,
            s: std::array::from_fn(|_| vec![0.0; ns]),
        })
    }
}

impl<C: Controller> Controller for Measured<C> {
    fn input_count(&self) -> usize {
        self.inner.input_count()
    }
    fn state_count(&self) -> usize {
        self.inner.state_count()
    }
    fn evaluate(
        &mut self,
        t: f64,
        x: &[f64],
        ship: Option<&Prescribed<'_>>,
        u: &mut [f64],
    ) -> Result<(), ControlError> {
        let w = ship.ok_or(ControlError::MissingShipMotion)?;
        let f = (t / self.dt).max(0.0);
        for (k, table) in self.tables.iter().enumerate() {
            match table {
                Some(tab) => {
                    let last = tab[0].len() - 1;
                    let j = (f.floor() as usize).min(last - 1);
                    let a = (f - j as f64).clamp(0.0, 1.0);
                    for (order, col) in tab.iter().enumerate() {
                        self.s[order][k] = col[j] + a * (col[j + 1] - col[j]);
                    }
                }
                None => {
                    self.s[0][k] = w.s[k];
                    self.s[1][k] = w.s_d[k];
                    self.s[2][k] = w.s_dd[k];
                }
            }
        }
        let measured = Prescribed {
            s: &self.s[0],
            s_d: &self.s[1],
            s_dd: &self.s[2],
        };
        self.inner.evaluate(t, x, Some(&measured), u)
    }
}
