//! RAOs from a WAMIT `.4` file (motion response per unit wave amplitude).
//!
//! Each data line holds `PER BETA I |xi| phase_deg Re Im`: wave period (s), heading (deg, the
//! direction in which the waves travel, counter-clockwise from +x), mode I = 1..6 (surge,
//! sway, heave, roll, pitch, yaw), modulus, phase and the real and imaginary parts; rotations
//! in rad per metre (ULEN = 1). The reader keeps all six modes, checks that modulus and phase
//! agree with Re and Im, and requires a full grid of periods x headings x modes covering
//! headings 0 to 180 deg. Headings in (180, 360) follow by the symmetry of the hull about the
//! x-z plane: H_j(360 - beta) = s_j H_j(beta) with s_j = +1 for surge, heave and pitch and -1
//! for sway, roll and yaw (`MIRROR_XZ_SIGN`).
//!
//! A `.3` file (excitation forces per unit wave amplitude) has the same seven columns; it is
//! refused by its magnitudes: a motion RAO is O(1) (heave tends to 1 m/m in long waves, roll
//! and pitch to the wave slope k, well below 1 rad/m), while WAMIT's forces are in units of
//! rho g ULEN^2 (moments rho g ULEN^3), of the order of the waterplane area (973 for the
//! semisub's heave in long waves). See `check_motion_magnitudes`.
//!
//! Interpolation: linear in Re and Im, in frequency and in heading. Outside the tabulated
//! frequencies the RAO is zero (no extrapolation): the caller integrates a spectrum against
//! it, and the semisub table ends at 4.5 s, where its RAOs are already small.

use super::{MIRROR_XZ_SIGN, MODE_IS_ROTATION, MODE_NAMES, Rao6, RaoSource};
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

/// The six RAOs on a grid of frequencies x headings.
#[derive(Clone, Debug, PartialEq)]
pub struct RaoTable {
    name: String,
    /// Frequencies (rad/s), ascending.
    omega: Vec<f64>,
    /// Headings (deg), ascending, from 0 to 180.
    heading: Vec<f64>,
    /// values[m][h * omega.len() + w], m = WAMIT mode - 1 (0 surge ... 5 yaw).
    values: [Vec<Complex64>; 6],
}

/// Largest |RAO| a motion table may hold for a translation (m/m). Heave tends to 1 in long
/// waves and stays O(1) at resonance with radiation damping; surge and sway tend to
/// 1 / tanh(k h), a few metres per metre even in shallow water.
pub const MAX_TRANSLATION_RAO: f64 = 50.0;
/// Largest |RAO| a motion table may hold for a rotation (rad/m): 57 deg per metre of wave
/// amplitude, far above any ship's roll resonance (the semisub's largest roll is 0.011 rad/m).
pub const MAX_ROTATION_RAO: f64 = 1.0;
/// Largest heave RAO (m/m) at the longest tabulated period: in a long wave a floating body
/// rises and falls with the surface, |xi_3| -> 1 (less if it is tethered).
pub const MAX_LONG_WAVE_HEAVE: f64 = 5.0;

/// The period (s) of `omega`, rounded to 9 significant digits for messages.
fn period_of(omega: f64) -> f64 {
    let p = 2.0 * std::f64::consts::PI / omega;
    format!("{p:.8e}").parse().unwrap_or(p)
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
        let g = parse_grid(text, file, "a .4 motion RAO file")?;
        let nw = g.omega.len();
        let table = RaoTable {
            name: format!("WAMIT {file}"),
            omega: g.omega,
            heading: g.heading,
            values: g.values,
        };
        table
            .check_motion_magnitudes()
            .map_err(|((m, h, w), message)| WamitError {
                file: file.to_string(),
                line: g.lines[m][h * nw + w],
                message,
            })?;
        Ok(table)
    }

    /// A table from values on a grid: `omega` (rad/s) ascending, at least two; `heading`
    /// (deg) ascending from 0 to 180; `values[m][h * omega.len() + w]` for mode m (WAMIT mode
    /// m + 1). Used by the reader of WAMIT's hydrodynamic coefficients.
    pub(crate) fn from_grid(
        name: String,
        omega: Vec<f64>,
        heading: Vec<f64>,
        values: [Vec<Complex64>; 6],
    ) -> RaoTable {
        debug_assert!(omega.len() >= 2 && omega.windows(2).all(|p| p[0] < p[1]));
        debug_assert!(heading.first() == Some(&0.0) && heading.last() == Some(&180.0));
        debug_assert!(
            values
                .iter()
                .all(|v| v.len() == omega.len() * heading.len())
        );
        RaoTable {
            name,
            omega,
            heading,
            values,
        }
    }

    /// Refuses a table whose magnitudes are not those of motion RAOs per metre of wave
    /// amplitude: a heave above `MAX_LONG_WAVE_HEAVE` at the longest period (in a long wave
    /// a floating body follows the surface, |xi_3| -> 1), or any translation above
    /// `MAX_TRANSLATION_RAO` or rotation above `MAX_ROTATION_RAO`. WAMIT's `.3` excitation
    /// forces have the same layout and fail this by orders of magnitude for any full-scale
    /// hull (their heave is rho g A_wp per metre, in units of rho g ULEN^2). The error names
    /// the grid node (mode, heading, frequency index) and says what is wrong.
    pub(crate) fn check_motion_magnitudes(&self) -> Result<(), ((usize, usize, usize), String)> {
        let nw = self.omega.len();
        let hint = "this looks like an excitation-force file (WAMIT .3, forces per unit wave \
                    amplitude in units of rho g ULEN^2, moments rho g ULEN^3, same columns), \
                    not motion RAOs (.4)";
        let longest = 0; // omega ascending: the longest period first
        let per = period_of(self.omega[longest]);
        for h in 0..self.heading.len() {
            let v = self.values[2][h * nw + longest].norm();
            if v > MAX_LONG_WAVE_HEAVE {
                return Err((
                    (2, h, longest),
                    format!(
                        "heave |xi_3| = {v} m/m at the longest period ({per} s, heading {} \
                         deg): in a long wave a floating body rises with the surface, about \
                         1 m per metre of wave amplitude; {hint}",
                        self.heading[h]
                    ),
                ));
            }
        }
        for m in 0..6 {
            let (limit, unit) = if MODE_IS_ROTATION[m] {
                (MAX_ROTATION_RAO, "rad/m")
            } else {
                (MAX_TRANSLATION_RAO, "m/m")
            };
            let worst = (0..self.values[m].len())
                .max_by(|&a, &b| {
                    self.values[m][a]
                        .norm()
                        .total_cmp(&self.values[m][b].norm())
                })
                .expect("a full grid");
            let v = self.values[m][worst].norm();
            if v > limit {
                let (h, w) = (worst / nw, worst % nw);
                return Err((
                    (m, h, w),
                    format!(
                        "{} |xi_{}| = {v} {unit} at period {} s, heading {} deg is above any \
                         motion RAO ({limit} {unit}); {hint}",
                        MODE_NAMES[m],
                        m + 1,
                        period_of(self.omega[w]),
                        self.heading[h]
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Tabulated frequencies (rad/s), ascending.
    pub fn frequencies(&self) -> &[f64] {
        &self.omega
    }

    /// Tabulated headings (deg), ascending.
    pub fn headings(&self) -> &[f64] {
        &self.heading
    }

    /// The tabulated value of mode m (WAMIT mode m + 1: 0 surge ... 5 yaw) at grid point
    /// (h, w).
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

/// A full grid of complex values per period x heading x mode, read from a file of WAMIT's
/// seven-column layout `PER BETA I |v| phase_deg Re Im` (`.4` motions, `.3` forces).
#[derive(Clone, Debug)]
pub(crate) struct Grid {
    /// Frequencies (rad/s), ascending, and their periods (s) as written in the file.
    pub omega: Vec<f64>,
    pub period: Vec<f64>,
    /// Headings (deg), ascending, 0 to 180.
    pub heading: Vec<f64>,
    /// values[m][h * omega.len() + w] for WAMIT mode m + 1, and the line it came from.
    pub values: [Vec<Complex64>; 6],
    pub lines: [Vec<usize>; 6],
}

/// Reads a grid of WAMIT's seven-column layout; `file` names it in errors, `kind` ("a .4
/// file", "a .3 file") says in messages what the file is expected to be.
pub(crate) fn parse_grid(text: &str, file: &str, kind: &str) -> Result<Grid, WamitError> {
    let err = |line: usize, message: String| WamitError {
        file: file.to_string(),
        line,
        message,
    };
    // Key: (period bits, heading bits) -> [Option<(value, line)>; 6].
    type Entry = [Option<(Complex64, usize)>; 6];
    let mut grid: BTreeMap<(u64, u64), Entry> = BTreeMap::new();
    let mut periods: BTreeMap<u64, f64> = BTreeMap::new();
    let mut headings: BTreeMap<u64, f64> = BTreeMap::new();
    let mut lines_read = 0usize;
    let mut last_line = 0usize;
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
                    "period {per} s: {kind} has positive periods (PER = -1 and 0 mark the \
                     zero- and infinite-frequency limits of a .1 file)"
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
        last_line = ln;
        let m = mode as usize - 1;
        let key = (per.to_bits(), beta.to_bits());
        periods.insert(per.to_bits(), per);
        headings.insert(beta.to_bits(), beta);
        let entry = grid.entry(key).or_insert([None; 6]);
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
        return Err(err(0, format!("no data lines ({kind} was expected)")));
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
    let mut values: [Vec<Complex64>; 6] =
        std::array::from_fn(|_| vec![Complex64::new(0.0, 0.0); nw * heading.len()]);
    let mut lines: [Vec<usize>; 6] = std::array::from_fn(|_| vec![0; nw * heading.len()]);
    for (h, &beta) in heading.iter().enumerate() {
        for (w, &(_, per)) in omega.iter().enumerate() {
            let entry = grid.get(&(per.to_bits(), beta.to_bits()));
            for m in 0..6 {
                match entry.and_then(|e| e[m]) {
                    Some((z, ln)) => {
                        values[m][h * nw + w] = z;
                        lines[m][h * nw + w] = ln;
                    }
                    None => {
                        return Err(err(
                            0,
                            format!(
                                "missing mode {} ({}) at period {per} s, heading {beta} deg \
                                 (the table must be a full grid of periods x headings x modes; \
                                 the data end on line {last_line}: truncated?)",
                                m + 1,
                                MODE_NAMES[m]
                            ),
                        ));
                    }
                }
            }
        }
    }
    Ok(Grid {
        omega: omega.iter().map(|p| p.0).collect(),
        period: omega.iter().map(|p| p.1).collect(),
        heading,
        values,
        lines,
    })
}

impl RaoSource for RaoTable {
    fn rao(&self, omega: f64, heading_deg: f64) -> Rao6 {
        let (lo, hi) = (self.omega[0], *self.omega.last().expect("two or more"));
        if !(omega >= lo && omega <= hi && heading_deg.is_finite()) {
            return Rao6::ZERO;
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
        let (b, mirrored) = if beta > 180.0 {
            (360.0 - beta, true)
        } else {
            (beta, false)
        };
        Rao6::from_array(std::array::from_fn(|m| {
            let v = self.interp_heading(m, b, w, tw);
            if mirrored { v * MIRROR_XZ_SIGN[m] } else { v }
        }))
    }

    fn name(&self) -> String {
        self.name.clone()
    }
}
