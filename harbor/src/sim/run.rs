//! One simulation run: a [`Plant`] integrated from a state, its output rows streamed.
//!
//! Memory does not grow with the duration: every output row updates the statistics of
//! every channel (RMS, largest magnitude, and the RMS of each half of the run) and, when a
//! writer is given, is written as CSV at once; the [`Record`] keeps at most
//! [`Options::keep_rows`] rows (every `stride`-th one) for figures.

use super::input::MotionInput;
use super::ode::{self, IntegrationError, Method};
use super::plant::{Plant, PlantError, ROPE_LENGTH, SHIP_MOTIONS};
use std::fmt;
use std::io::Write;

/// A recorded quantity: its name and SI unit.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Channel {
    /// `theta`, `z_d`, `f_y`.
    pub name: String,
    /// SI unit: `rad`, `m/s`.
    pub unit: String,
}

impl Channel {
    fn new(name: impl Into<String>, unit: impl Into<String>) -> Channel {
        Channel {
            name: name.into(),
            unit: unit.into(),
        }
    }

    /// Whether the channel is an angle or an angular rate (reported in degrees).
    pub fn is_angle(&self) -> bool {
        self.unit.starts_with("rad")
    }

    /// The unit in reports: degrees for angles.
    pub fn display_unit(&self) -> String {
        if self.is_angle() {
            self.unit.replacen("rad", "deg", 1)
        } else {
            self.unit.clone()
        }
    }

    /// The factor from SI to the display unit.
    pub fn display_scale(&self) -> f64 {
        if self.is_angle() {
            180.0 / std::f64::consts::PI
        } else {
            1.0
        }
    }
}

/// Running statistics of one channel, in SI units.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ChannelStats {
    /// Sum, sum of squares and count, over the whole run.
    pub sum: f64,
    pub sum_sq: f64,
    pub count: usize,
    /// Largest magnitude.
    pub max_abs: f64,
    /// Sums of squares and counts of the first and second half of the output rows.
    pub halves: [(f64, usize); 2],
}

impl ChannelStats {
    fn add(&mut self, v: f64, second_half: bool) {
        self.sum += v;
        self.sum_sq += v * v;
        self.count += 1;
        self.max_abs = self.max_abs.max(v.abs());
        let h = &mut self.halves[usize::from(second_half)];
        h.0 += v * v;
        h.1 += 1;
    }

    /// Root mean square about zero.
    pub fn rms(&self) -> f64 {
        (self.sum_sq / self.count.max(1) as f64).sqrt()
    }

    /// The mean.
    pub fn mean(&self) -> f64 {
        self.sum / self.count.max(1) as f64
    }

    /// The standard deviation (about the mean).
    pub fn std(&self) -> f64 {
        (self.sum_sq / self.count.max(1) as f64 - self.mean().powi(2))
            .max(0.0)
            .sqrt()
    }

    /// RMS of the first (0) or second (1) half of the run.
    pub fn rms_half(&self, k: usize) -> f64 {
        let (s, n) = self.halves[k];
        (s / n.max(1) as f64).sqrt()
    }
}

/// A run: the channels, the rows kept, and the exact statistics of every row.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Record {
    /// `t` first, then the ship's motions, the coordinates, the rope length (when the
    /// model prescribes it), their rates, and the inputs.
    pub channels: Vec<Channel>,
    /// Every `stride`-th output row (the first included), in the order of `channels`.
    pub rows: Vec<Vec<f64>>,
    /// Output rows per kept row.
    pub stride: usize,
    /// Statistics of every channel over every output row (`t` included, for uniformity).
    pub stats: Vec<ChannelStats>,
    /// What the integration cost.
    pub ode: ode::Stats,
}

impl Record {
    /// The index of channel `name`.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.channels.iter().position(|c| c.name == name)
    }

    /// Channel `name` over the kept rows.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.index(name)?;
        Some(self.rows.iter().map(|r| r[j]).collect())
    }

    /// The statistics of channel `name`.
    pub fn stat(&self, name: &str) -> Option<&ChannelStats> {
        Some(&self.stats[self.index(name)?])
    }
}

/// A run that ended early: when, in which state, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct RunError {
    /// Simulated time at which it happened, when known.
    pub t: Option<f64>,
    /// The state there, by name, when known.
    pub state: Vec<(String, f64)>,
    pub message: String,
}

impl RunError {
    /// An error before any time was simulated.
    pub fn setup(message: impl Into<String>) -> RunError {
        RunError {
            t: None,
            state: Vec::new(),
            message: message.into(),
        }
    }
}

impl fmt::Display for RunError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.t {
            Some(t) => write!(f, "simulation stopped at t = {t:.4} s: {}", self.message)?,
            None => write!(f, "simulation: {}", self.message)?,
        }
        if !self.state.is_empty() {
            let s: Vec<String> = self
                .state
                .iter()
                .map(|(n, v)| {
                    if n.starts_with("theta") || n.starts_with("delta") {
                        format!("{n} = {:.4} deg", v.to_degrees())
                    } else {
                        format!("{n} = {v:.6}")
                    }
                })
                .collect();
            write!(f, "; state: {}", s.join(", "))?;
        }
        Ok(())
    }
}

impl std::error::Error for RunError {}

/// How a run reports.
pub struct Options<'w> {
    /// Rows kept in the record (at least 2); the rest are summarized in the statistics.
    pub keep_rows: usize,
    /// Where to stream every output row as CSV (header first), if anywhere.
    pub csv: Option<&'w mut dyn Write>,
    /// Called with the fraction of the run done, now and then.
    pub progress: Option<&'w mut dyn FnMut(f64)>,
}

impl Default for Options<'_> {
    fn default() -> Self {
        Options {
            keep_rows: 20_001,
            csv: None,
            progress: None,
        }
    }
}

/// The channels of a plant's record.
pub fn channels<M: MotionInput>(plant: &Plant<'_, M>) -> Vec<Channel> {
    let model = plant.model();
    let ship_units = ["m", "m", "m", "rad", "rad", "rad"];
    // The paper's three first, then surge, sway and yaw.
    let ship_order = [2usize, 3, 4, 0, 1, 5];
    let hoists = model.prescribed().iter().any(|q| q.name == ROPE_LENGTH);
    let mut ch = vec![Channel::new("t", "s")];
    for &m in &ship_order {
        ch.push(Channel::new(SHIP_MOTIONS[m], ship_units[m]));
    }
    for c in model.coordinates() {
        ch.push(Channel::new(c.name, c.unit));
    }
    if hoists {
        ch.push(Channel::new(ROPE_LENGTH, "m"));
    }
    for &m in &ship_order {
        ch.push(Channel::new(
            format!("{}_d", SHIP_MOTIONS[m]),
            format!("{}/s", ship_units[m]),
        ));
    }
    for c in model.coordinates() {
        ch.push(Channel::new(
            format!("{}_d", c.name),
            format!("{}/s", c.unit),
        ));
    }
    if hoists {
        ch.push(Channel::new(format!("{ROPE_LENGTH}_d"), "m/s"));
    }
    for u in model.inputs() {
        ch.push(Channel::new(u.name, u.unit));
    }
    ch
}

/// The decimals that print `k * dt` exactly for every k: those of `dt` (at most 9).
pub fn time_decimals(dt: f64) -> usize {
    (0..=9)
        .find(|&d| {
            let scaled = dt * 10f64.powi(d as i32);
            (scaled - scaled.round()).abs() < 1e-9 * scaled.max(1.0)
        })
        .unwrap_or(9)
}

/// The CSV header of `channels`: `t_s,z_m,phi_rad,...`.
pub fn csv_header(channels: &[Channel]) -> String {
    let cols: Vec<String> = channels
        .iter()
        .map(|c| {
            format!(
                "{}_{}",
                c.name,
                c.unit.replace('/', "_per_").replace('^', "")
            )
        })
        .collect();
    cols.join(",")
}

/// Integrates `plant` from `x0` at t = 0 and records every `dt_out` for `n_out` intervals.
pub fn simulate<M: MotionInput>(
    plant: &mut Plant<'_, M>,
    x0: &[f64],
    dt_out: f64,
    n_out: usize,
    method: Method,
    mut opts: Options<'_>,
) -> Result<Record, RunError> {
    let channels = channels(plant);
    let n = plant.model().coordinates().len();
    let hoists = channels.iter().any(|c| c.name == ROPE_LENGTH);
    let nu = plant.model().inputs().len();
    let rope_slot = plant
        .model()
        .prescribed()
        .iter()
        .position(|q| q.name == ROPE_LENGTH);
    let stride = (n_out + 1).div_ceil(opts.keep_rows.max(2));
    let decimals = time_decimals(dt_out);
    let mut record = Record {
        stats: vec![ChannelStats::default(); channels.len()],
        channels,
        rows: Vec::with_capacity((n_out / stride + 2).min(opts.keep_rows + 1)),
        stride,
        ode: ode::Stats::default(),
    };
    if let Some(w) = opts.csv.as_deref_mut() {
        writeln!(w, "{}", csv_header(&record.channels))
            .map_err(|e| RunError::setup(format!("cannot write the time series: {e}")))?;
    }
    let ship_order = [2usize, 3, 4, 0, 1, 5];
    let mut row: Vec<f64> = Vec::with_capacity(record.channels.len());
    let mut line = String::new();
    let report_every = (n_out / 200).max(1);
    let result = ode::integrate(plant, 0.0, x0, dt_out, n_out, method, |plant, k, t, x| {
        let (ship, s) = plant.prescribed_at(t);
        let modes = ship.to_array();
        let rope = rope_slot.map(|j| [s[3 * j], s[3 * j + 1]]);
        row.clear();
        row.push(k as f64 * dt_out);
        row.extend(ship_order.iter().map(|&m| modes[m][0]));
        row.extend_from_slice(&x[..n]);
        if hoists {
            row.push(rope.map_or(f64::NAN, |r| r[0]));
        }
        row.extend(ship_order.iter().map(|&m| modes[m][1]));
        row.extend_from_slice(&x[n..]);
        if hoists {
            row.push(rope.map_or(f64::NAN, |r| r[1]));
        }
        if nu > 0 {
            row.extend_from_slice(plant.inputs_at(t, x).map_err(|e| e.to_string())?);
        }
        let second = 2 * k > n_out;
        for (st, &v) in record.stats.iter_mut().zip(&row) {
            st.add(v, second);
        }
        if k % stride == 0 || k == n_out {
            record.rows.push(row.clone());
        }
        if let Some(w) = opts.csv.as_deref_mut() {
            use std::fmt::Write as _;
            line.clear();
            let _ = write!(line, "{:.*}", decimals, k as f64 * dt_out);
            // Shortest round-trip form, in exponent form where that is shorter (5e-17).
            for v in &row[1..] {
                let _ = write!(line, ",{v:?}");
            }
            line.push('\n');
            w.write_all(line.as_bytes())
                .map_err(|e| format!("cannot write the time series: {e}"))?;
        }
        if let Some(p) = opts.progress.as_deref_mut()
            && k % report_every == 0
        {
            p(k as f64 / n_out.max(1) as f64);
        }
        Ok(())
    });
    match result {
        Ok(stats) => {
            record.ode = stats;
            Ok(record)
        }
        Err(e) => Err(run_error(e, &record)),
    }
}

fn run_error(e: IntegrationError<PlantError>, record: &Record) -> RunError {
    let names = |y: &[f64]| -> Vec<(String, f64)> {
        // The state is (q, q'): the coordinate channels follow the six ship channels.
        let n = y.len() / 2;
        (0..y.len())
            .map(|i| {
                let base = &record.channels[1 + 6 + (i % n)].name;
                let name = if i < n {
                    base.clone()
                } else {
                    format!("{base}_d")
                };
                (name, y[i])
            })
            .collect()
    };
    match e {
        IntegrationError::Model { t, y, source } => RunError {
            t: Some(t),
            state: names(&y),
            message: source.0,
        },
        IntegrationError::StepSizeUnderflow { t, h, y } => RunError {
            t: Some(t),
            state: names(&y),
            message: format!("the adaptive step fell to {h:e} s (stiff or singular state)"),
        },
        IntegrationError::Diverged { t, name, value } => RunError {
            t: Some(t),
            state: Vec::new(),
            message: format!("the state diverged ({name} = {value:e})"),
        },
        IntegrationError::TooManySteps { t, steps } => RunError {
            t: Some(t),
            state: Vec::new(),
            message: format!(
                "{steps:.3e} steps, beyond the limit of {:.0e}: choose a larger step or a \
                 shorter duration",
                ode::MAX_STEPS
            ),
        },
        IntegrationError::BadSettings(m) => RunError::setup(m),
        IntegrationError::Output(m) => RunError::setup(m),
    }
}
