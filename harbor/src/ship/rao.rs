//! RAOs from a WAMIT `.4` file (motion response per unit wave amplitude).
//!
//! Each data line holds `PER BETA I |xi| phase_deg Re Im`: wave period (s), heading (deg, the
//! direction in which the waves travel, counter-clockwise from +x), mode I = 1..6 (surge,
//! sway, heave, roll, pitch, yaw), modulus, phase and the real and imaginary parts; rotations
//! in rad per metre (ULEN = 1). The reader keeps heave, roll and pitch, checks that modulus
//! and phase agree with Re and Im, and requires a full grid of periods x headings covering
//! headings 0 to 180 deg. Headings in (180, 360) follow by the symmetry of the hull about the
//! x-z plane: H_j(360 - beta) = H_j(beta) for heave and pitch, -H_j(beta) for roll.
//!
//! Interpolation: linear in Re and Im, in frequency and in heading. Outside the tabulated
//! frequencies the RAO is zero (no extrapolation): the caller integrates a spectrum against
//! it, and the semisub table ends at 4.5 s, where its RAOs are already small.

use super::{Rao3, RaoSource};
use num_complex::Complex64;
use std::collections::BTreeMap;
use std::path::Path;

/// An error reading a WAMIT file: the file, the line (1-based, 0 = the file as a whole) and
/// what is wrong.
#[derive(Clone, Debug, PartialEq)]
pub struct WamitError {
    pub file: String,
    pub line: usize,
    pub message: String,
}

impl std::fmt::Display for WamitError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.line > 0 {
            write!(f, "{}:{}: {}", self.file, self.line, self.message)
        } else {
            write!(f, "{}: {}", self.file, self.message)
        }
    }
}

impl std::error::Error for WamitError {}

/// Heave, roll and pitch RAOs on a grid of frequencies x headings.
#[derive(Clone, Debug, PartialEq)]
pub struct RaoTable {
    name: String,
    /// Frequencies (rad/s), ascending.
    omega: Vec<f64>,
    /// Headings (deg), ascending, from 0 to 180.
    heading: Vec<f64>,
    /// values[m][h * omega.len() + w], m = 0 heave, 1 roll, 2 pitch.
    values: [Vec<Complex64>; 3],
}

/// Modes kept: WAMIT 3, 4, 5 -> index 0, 1, 2.
fn mode_index(i: u32) -> Option<usize> {
    match i {
        3 => Some(0),
        4 => Some(1),
        5 => Some(2),
        _ => None,
    }
}

impl RaoTable {
    /// Reads a WAMIT `.4` file.
    pub fn from_file(path: &Path) -> Result<Self, WamitError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| WamitError {
            file: file.clone(),
            line: 0,
            message: format!("cannot read the file: {e}"),
        })?;
        Self::parse(&text, &file)
    }

    /// Parses the text of a WAMIT `.4` file; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Self, WamitError> {
        let err = |line: usize, message: String| WamitError {
            file: file.to_string(),
            line,
            message,
        };
        // Key: (period bits, heading bits) -> [Option<(value, line)>; 3].
        type Entry = [Option<(Complex64, usize)>; 3];
        let mut grid: BTreeMap<(u64, u64), Entry> = BTreeMap::new();
        let mut periods: BTreeMap<u64, f64> = BTreeMap::new();
        let mut headings: BTreeMap<u64, f64> = BTreeMap::new();
        let mut lines_read = 0usize;
        // (line, mode, phase_deg, value): checked once the largest modulus of each mode is
        // known, since WAMIT prints the phase of values at round-off level (1e-11) coarsely.
        let mut phase_checks: Vec<(usize, u32, f64, Complex64)> = Vec::new();
        for (idx, raw) in text.lines().enumerate() {
            let ln = idx + 1;
            let line = raw.trim();
            if line.is_empty() {
                continue;
            }
            let fields: Vec<&str> = line.split_whitespace().collect();
            if fields.len() != 7 {
                return Err(err(
                    ln,
                    format!(
                        "expected 7 columns `PER BETA I |xi| phase Re Im`, found {}",
                        fields.len()
                    ),
                ));
            }
            let num = |k: usize, what: &str| -> Result<f64, WamitError> {
                let v: f64 = fields[k].parse().map_err(|_| {
                    err(
                        ln,
                        format!("column {} ({what}) `{}` is not a number", k + 1, fields[k]),
                    )
                })?;
                if !v.is_finite() {
                    return Err(err(ln, format!("column {} ({what}) is not finite", k + 1)));
                }
                Ok(v)
            };
            let per = num(0, "period PER")?;
            let beta = num(1, "heading BETA")?;
            let mode: u32 = fields[2].parse().map_err(|_| {
                err(
                    ln,
                    format!("column 3 (mode I) `{}` is not an integer 1..6", fields[2]),
                )
            })?;
            let modulus = num(3, "modulus |xi|")?;
            let phase = num(4, "phase (deg)")?;
            let re = num(5, "Re")?;
            let im = num(6, "Im")?;
            if per <= 0.0 {
                return Err(err(
                    ln,
                    format!(
                        "period {per} s: a .4 file has positive periods (PER <= 0 marks the \
                         zero/infinite-frequency limits of a .1 file)"
                    ),
                ));
            }
            if !(0.0..=180.0).contains(&beta) {
                return Err(err(
                    ln,
                    format!(
                        "heading {beta} deg outside 0..180 deg (headings above 180 are taken \
                         by symmetry; give the table for 0..180)"
                    ),
                ));
            }
            if !(1..=6).contains(&mode) {
                return Err(err(ln, format!("mode {mode} is not one of 1..6")));
            }
            if modulus < 0.0 {
                return Err(err(ln, format!("modulus {modulus} is negative")));
            }
            let z = Complex64::new(re, im);
            let scale = modulus.max(z.norm());
            if (z.norm() - modulus).abs() > 2e-4 * scale + 1e-30 {
                return Err(err(
                    ln,
                    format!(
                        "modulus {modulus} disagrees with |Re + i Im| = {} (columns out of order?)",
                        z.norm()
                    ),
                ));
            }
            phase_checks.push((ln, mode, phase, z));
            lines_read += 1;
            let Some(m) = mode_index(mode) else {
                continue;
            };
            let key = (per.to_bits(), beta.to_bits());
            periods.insert(per.to_bits(), per);
            headings.insert(beta.to_bits(), beta);
            let entry = grid.entry(key).or_insert([None; 3]);
            if let Some((_, first)) = entry[m] {
                return Err(err(
                    ln,
                    format!(
                        "duplicate entry for period {per} s, heading {beta} deg, mode {mode} \
                         (first on line {first})"
                    ),
                ));
            }
            entry[m] = Some((z, ln));
        }
        if lines_read == 0 {
            return Err(err(0, "no data lines".to_string()));
        }
        let mut largest = [0.0f64; 7];
        for &(_, mode, _, z) in &phase_checks {
            largest[mode as usize] = largest[mode as usize].max(z.norm());
        }
        for &(ln, mode, phase, z) in &phase_checks {
            if z.norm() > 1e-6 * largest[mode as usize] {
                let d = (z.arg().to_degrees() - phase + 540.0).rem_euclid(360.0) - 180.0;
                if d.abs() > 0.1 {
                    return Err(err(
                        ln,
                        format!(
                            "phase {phase} deg disagrees with arg(Re + i Im) = {:.4} deg",
                            z.arg().to_degrees()
                        ),
                    ));
                }
            }
        }
        let mut omega: Vec<(f64, f64)> = periods
            .values()
            .map(|&p| (2.0 * std::f64::consts::PI / p, p))
            .collect();
        omega.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut heading: Vec<f64> = headings.values().copied().collect();
        heading.sort_by(f64::total_cmp);
        if omega.len() < 2 {
            return Err(err(
                0,
                "fewer than two periods: cannot interpolate".to_string(),
            ));
        }
        if heading.first() != Some(&0.0) || heading.last() != Some(&180.0) {
            return Err(err(
                0,
                format!(
                    "headings must cover 0 to 180 deg, found {:?} to {:?}",
                    heading.first(),
                    heading.last()
                ),
            ));
        }
        let nw = omega.len();
        let mut values = [
            vec![Complex64::new(0.0, 0.0); nw * heading.len()],
            vec![Complex64::new(0.0, 0.0); nw * heading.len()],
            vec![Complex64::new(0.0, 0.0); nw * heading.len()],
        ];
        for (h, &beta) in heading.iter().enumerate() {
            for (w, &(_, per)) in omega.iter().enumerate() {
                let entry = grid.get(&(per.to_bits(), beta.to_bits()));
                for (m, vals) in values.iter_mut().enumerate() {
                    match entry.and_then(|e| e[m]) {
                        Some((z, _)) => vals[h * nw + w] = z,
                        None => {
                            return Err(err(
                                0,
                                format!(
                                    "missing mode {} at period {per} s, heading {beta} deg \
                                     (the table must be a full grid)",
                                    m + 3
                                ),
                            ));
                        }
                    }
                }
            }
        }
        Ok(RaoTable {
            name: format!("WAMIT {file}"),
            omega: omega.iter().map(|p| p.0).collect(),
            heading,
            values,
        })
    }

    /// Tabulated frequencies (rad/s), ascending.
    pub fn frequencies(&self) -> &[f64] {
        &self.omega
    }

    /// Tabulated headings (deg), ascending.
    pub fn headings(&self) -> &[f64] {
        &self.heading
    }

    /// The tabulated value of mode m (0 heave, 1 roll, 2 pitch) at grid point (h, w).
    pub fn at_node(&self, m: usize, h: usize, w: usize) -> Complex64 {
        self.values[m][h * self.omega.len() + w]
    }

    fn interp_heading(&self, m: usize, h: f64, w: usize, tw: f64) -> Complex64 {
        let nw = self.omega.len();
        let k = self
            .heading
            .partition_point(|&x| x < h)
            .clamp(1, self.heading.len() - 1);
        let (h0, h1) = (self.heading[k - 1], self.heading[k]);
        let th = if h1 > h0 { (h - h0) / (h1 - h0) } else { 0.0 };
        let v = &self.values[m];
        let at = |hh: usize| {
            let a = v[hh * nw + w];
            if tw > 0.0 {
                a + (v[hh * nw + w + 1] - a) * tw
            } else {
                a
            }
        };
        at(k - 1) * (1.0 - th) + at(k) * th
    }
}

impl RaoSource for RaoTable {
    fn rao(&self, omega: f64, heading_deg: f64) -> Rao3 {
        let (lo, hi) = (self.omega[0], *self.omega.last().expect("two or more"));
        if !(omega >= lo && omega <= hi && heading_deg.is_finite()) {
            return Rao3::ZERO;
        }
        let mut w = self
            .omega
            .partition_point(|&x| x <= omega)
            .saturating_sub(1);
        if w >= self.omega.len() - 1 {
            w = self.omega.len() - 2;
        }
        let tw = (omega - self.omega[w]) / (self.omega[w + 1] - self.omega[w]);
        let beta = heading_deg.rem_euclid(360.0);
        let (b, roll_sign) = if beta > 180.0 {
            (360.0 - beta, -1.0)
        } else {
            (beta, 1.0)
        };
        Rao3 {
            heave: self.interp_heading(0, b, w, tw),
            roll: self.interp_heading(1, b, w, tw) * roll_sign,
            pitch: self.interp_heading(2, b, w, tw),
        }
    }

    fn name(&self) -> String {
        self.name.clone()
    }
}
