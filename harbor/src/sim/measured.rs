//! The paper's Section 4 check: a measured ship motion (t, z, phi, psi), its derivatives
//! estimated by the Savitzky-Golay smoother, and the sway of the held-trolley model on it.

use super::hoist::Hoist;
use super::input::Tabulated;
use super::ode::Method;
use super::plant::Plant;
use super::run::{Options, Record, RunError};
use super::smoother::SavitzkyGolay;
use crate::control::Off;
use crate::ship::MotionSample;
use harbor_eom::Model;
use std::path::Path;

/// A measured motion: uniform times and heave (m), roll (rad), pitch (rad).
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    pub t0: f64,
    pub dt: f64,
    pub z: Vec<f64>,
    pub phi: Vec<f64>,
    pub psi: Vec<f64>,
}

/// Reads a CSV with the header `t,z,phi,psi` (s, m, rad, rad), uniformly sampled.
/// Errors name the file and line.
pub fn read_csv(path: &Path) -> Result<Measured, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    parse_csv(&text, &path.display().to_string())
}

/// Parses the CSV text; `name` is used in errors.
pub fn parse_csv(text: &str, name: &str) -> Result<Measured, String> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.starts_with('#'));
    let (hl, header) = lines
        .next()
        .ok_or_else(|| format!("{name}: empty file, expected a header t,z,phi,psi"))?;
    let cols: Vec<&str> = header.split(',').map(str::trim).collect();
    if cols != ["t", "z", "phi", "psi"] {
        return Err(format!(
            "{name}:{}: header is {header:?}, expected exactly t,z,phi,psi (s, m, rad, rad)",
            hl + 1
        ));
    }
    let mut t = Vec::new();
    let (mut z, mut phi, mut psi) = (Vec::new(), Vec::new(), Vec::new());
    for (i, line) in lines {
        let vals: Vec<&str> = line.split(',').map(str::trim).collect();
        if vals.len() != 4 {
            return Err(format!(
                "{name}:{}: {} fields, expected 4",
                i + 1,
                vals.len()
            ));
        }
        let mut row = [0.0; 4];
        for (k, v) in vals.iter().enumerate() {
            row[k] = v
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    format!(
                        "{name}:{}: {} = {v:?} is not a finite number",
                        i + 1,
                        cols[k]
                    )
                })?;
        }
        if let Some(&last) = t.last()
            && row[0] <= last
        {
            return Err(format!(
                "{name}:{}: time {} does not increase",
                i + 1,
                row[0]
            ));
        }
        t.push(row[0]);
        z.push(row[1]);
        phi.push(row[2]);
        psi.push(row[3]);
    }
    if t.len() < 20 {
        return Err(format!("{name}: {} samples, need at least 20", t.len()));
    }
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    for (k, w) in t.windows(2).enumerate() {
        if ((w[1] - w[0]) - dt).abs() > 0.01 * dt {
            return Err(format!(
                "{name}: sample {} at t = {}: interval {} differs from the mean {dt} by more \
                 than 1 %; resample the record uniformly",
                k + 2,
                w[1],
                w[1] - w[0]
            ));
        }
    }
    Ok(Measured {
        t0: t[0],
        dt,
        z,
        phi,
        psi,
    })
}

/// The motion with its derivatives estimated by `smoother`.
pub fn estimate(m: &Measured, smoother: &SavitzkyGolay) -> Result<Tabulated, String> {
    let sz = smoother
        .smooth(&m.z, m.dt)
        .map_err(|e| format!("heave: {e}"))?;
    let sr = smoother
        .smooth(&m.phi, m.dt)
        .map_err(|e| format!("roll: {e}"))?;
    let sp = smoother
        .smooth(&m.psi, m.dt)
        .map_err(|e| format!("pitch: {e}"))?;
    let samples = (0..m.z.len())
        .map(|i| MotionSample {
            heave: [sz.value[i], sz.rate[i], sz.accel[i]],
            roll: [sr.value[i], sr.rate[i], sr.accel[i]],
            pitch: [sp.value[i], sp.rate[i], sp.accel[i]],
            // The record has no surge, sway or yaw: zero.
            ..MotionSample::default()
        })
        .collect();
    Ok(Tabulated {
        t0: m.t0,
        dt: m.dt,
        samples,
    })
}

/// Simulates `model` (the held trolley, its parameters as given) on the motion from rest:
/// RK4 with the record's sample interval as step (the half steps are linear
/// interpolations), one row per sample; `held` marks the coordinates kept still.
pub fn simulate_held(
    model: &dyn Model,
    held: Vec<bool>,
    rope: f64,
    motion: Tabulated,
) -> Result<Record, RunError> {
    let dt = motion.dt;
    let n = motion.samples.len() - 1;
    let t0 = motion.t0;
    let nq = model.coordinates().len();
    // Times of the run start at 0: shift the table.
    let shifted = Tabulated { t0: 0.0, ..motion };
    let off = Off {
        inputs: model.inputs().len(),
        states: 2 * nq,
    };
    let mut plant = Plant::new(model, held, shifted, Hoist::Constant(rope), Box::new(off))
        .map_err(|e| RunError::setup(e.0))?;
    let mut rec = super::run::simulate(
        &mut plant,
        &vec![0.0; 2 * nq],
        dt,
        n,
        Method::Rk4 { step: dt },
        Options {
            keep_rows: n + 1,
            ..Options::default()
        },
    )?;
    for r in &mut rec.rows {
        r[0] += t0;
    }
    Ok(rec)
}
