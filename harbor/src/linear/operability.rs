//! Operability over a scatter diagram: the fraction of time the crane stays within limits,
//! per heading, and the limiting Hs per period class and heading.
//!
//! For a linear model every response statistic is proportional to Hs at a fixed spectral
//! shape: the wave spectrum of a sea state is Hs^2 times the spectrum of Hs = 1 m with the
//! same period (ITTC and JONSWAP alike), so m0 and m2 scale with Hs^2 and the zero-crossing
//! period Tz = 2 pi sqrt(m0 / m2) of a response does not depend on Hs, nor therefore the
//! number of cycles N = D / Tz of the most probable maximum. A study computes, per heading,
//! period class and limited channel, the statistic per metre of Hs, k (once, from
//! H(w), the ship's RAOs at that heading and the unit spectrum of that period class); a cell
//! (Hs, T) is within the limits when Hs k_c <= limit_c for every limited channel c, and the
//! limiting Hs of a period class is min_c limit_c / k_c.
//!
//! The work is split so that nothing is computed twice: H(w) depends on neither heading nor
//! sea state, the ship's RAOs on the heading only ([`RaoGrid`]), the unit spectra on the
//! period class only.

use super::grid::{FrequencyGrid, GridSpec};
use super::model::Pole;
use super::response::{GridSummary, Prepared, RaoGrid, ShipRao, check_headings, prepare};
use super::scatter::{PeriodKind, ScatterDiagram};
use super::stats::{Moments, check_duration, rayleigh_mpm};
use super::{LinearError, LinearModel};
use crate::sea::Spectrum;
use crate::sea::spectrum::{t1_from_tp, t1_from_tz};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The default duration of the most probable maximum: a 3 h sea state.
pub const DEFAULT_DURATION_S: f64 = 10_800.0;

/// An upper limit on the chosen statistic of one state: a coordinate (`theta`) or a rate
/// (`theta_rate`), in its SI unit (rad, m, rad/s, m/s).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limit {
    pub channel: String,
    pub max: f64,
}

impl Limit {
    /// A limit in the channel's SI unit.
    pub fn new(channel: &str, max: f64) -> Self {
        Limit {
            channel: channel.to_string(),
            max,
        }
    }

    /// A limit on an angle given in degrees (stored in rad).
    pub fn degrees(channel: &str, max_deg: f64) -> Self {
        Limit::new(channel, max_deg.to_radians())
    }
}

/// The statistic the limits apply to.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Statistic {
    /// The most probable maximum over `duration_s`: sigma sqrt(2 ln(D / Tz)).
    MostProbableMaximum { duration_s: f64 },
    /// The significant amplitude 2 sigma.
    SignificantAmplitude,
}

impl Default for Statistic {
    /// The most probable maximum over 3 h: the largest swing an operator should expect in a
    /// sea state, which is what a limit on the load's sway is about.
    fn default() -> Self {
        Statistic::MostProbableMaximum {
            duration_s: DEFAULT_DURATION_S,
        }
    }
}

/// The wave spectrum of a scatter diagram's sea states.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum SpectrumFamily {
    /// ITTC (modified Pierson-Moskowitz), eq. (3) of the paper, with T1 = 0.772 Tp and
    /// Tz = 0.710 Tp.
    #[default]
    Ittc,
    /// JONSWAP with peak enhancement `gamma`; Tz and T1 are converted to Tp by the ratios of
    /// the JONSWAP spectrum itself.
    Jonswap { gamma: f64 },
}

/// The wave spectrum of a sea state of significant height `hs` and period `period` of
/// `kind` in `family`.
pub fn sea_state_spectrum(
    kind: PeriodKind,
    period: f64,
    hs: f64,
    family: SpectrumFamily,
) -> Result<Spectrum, LinearError> {
    let sp = |e: crate::sea::SeaError| {
        LinearError::Spectrum(format!("{} {period} s, Hs {hs} m: {e}", kind.name()))
    };
    match family {
        SpectrumFamily::Ittc => {
            let t1 = match kind {
                PeriodKind::Tz => t1_from_tz(period),
                PeriodKind::Tp => t1_from_tp(period),
                PeriodKind::T1 => period,
            };
            Spectrum::ittc(hs, t1).map_err(sp)
        }
        SpectrumFamily::Jonswap { gamma } => {
            let unit = Spectrum::jonswap(1.0, 1.0, gamma).map_err(sp)?;
            let tp = match kind {
                PeriodKind::Tp => period,
                PeriodKind::Tz => period / unit.zero_crossing_period(),
                PeriodKind::T1 => period / unit.mean_period(),
            };
            Spectrum::jonswap(hs, tp, gamma).map_err(sp)
        }
    }
}

/// An operability study. Read from JSON or TOML, every field but `limits` may be left out
/// and takes its default ([`OperabilitySpec::new`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OperabilitySpec {
    /// Headings (deg; the direction the waves travel, 180 = head sea).
    pub headings_deg: Vec<f64>,
    pub limits: Vec<Limit>,
    pub statistic: Statistic,
    pub family: SpectrumFamily,
    pub grid: GridSpec,
}

impl Default for OperabilitySpec {
    /// [`OperabilitySpec::new`] without limits (a study needs at least one).
    fn default() -> Self {
        OperabilitySpec::new(Vec::new())
    }
}

impl OperabilitySpec {
    /// `limits` at 72 headings (every 5 deg) with the defaults: the most probable maximum
    /// over 3 h, the ITTC spectrum, the default grid.
    pub fn new(limits: Vec<Limit>) -> Self {
        OperabilitySpec {
            headings_deg: (0..72).map(|k| k as f64 * 5.0).collect(),
            limits,
            statistic: Statistic::default(),
            family: SpectrumFamily::default(),
            grid: GridSpec::default(),
        }
    }
}

/// Headings 0, step, 2 step, ... below 360 deg; `step_deg` must divide 360.
pub fn headings_every(step_deg: f64) -> Result<Vec<f64>, LinearError> {
    let n = 360.0 / step_deg;
    if !(step_deg.is_finite() && step_deg > 0.0 && (n - n.round()).abs() < 1e-9 && n <= 3600.5) {
        return Err(LinearError::Parameter {
            name: "heading step (deg)".into(),
            value: step_deg,
            expected: "a divisor of 360 of at least 0.1",
        });
    }
    Ok((0..n.round() as usize)
        .map(|k| k as f64 * step_deg)
        .collect())
}

/// The result of an operability study. Indices: h heading, p period class, l limit.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OperabilityResult {
    /// The scatter diagram's name, period kind and classes.
    pub scatter: String,
    pub period_kind: PeriodKind,
    pub hs: Vec<f64>,
    pub periods: Vec<f64>,
    pub statistic: Statistic,
    pub family: SpectrumFamily,
    pub limits: Vec<Limit>,
    /// The unit of each limit's channel.
    pub limit_units: Vec<String>,
    pub poles: Vec<Pole>,
    pub grid: GridSummary,
    /// Per period class, the fraction of the unit wave spectrum's m0 inside the grid's band.
    pub wave_m0_captured: Vec<f64>,
    pub headings_deg: Vec<f64>,
    /// operability[h]: the probability that every statistic is within its limit.
    pub operability: Vec<f64>,
    /// operability_by_limit[l][h]: the same for limit l alone.
    pub operability_by_limit: Vec<Vec<f64>>,
    /// limiting_hs[h][p] (m): the largest Hs within every limit; `None`: no limit binds (the
    /// limited responses are zero).
    pub limiting_hs: Vec<Vec<Option<f64>>>,
    /// limiting_channel[h][p]: the channel that sets limiting_hs.
    pub limiting_channel: Vec<Vec<Option<String>>>,
    /// per_metre[h][p][l]: the statistic of limit l's channel per metre of Hs.
    pub per_metre: Vec<Vec<Vec<f64>>>,
    /// response_tz[h][p][l] (s): the zero-crossing period of limit l's channel (`None` for a
    /// zero response).
    pub response_tz: Vec<Vec<Vec<Option<f64>>>>,
}

/// The frequency grid an operability study of `model` uses (refined at its poles): evaluate
/// the ship's RAOs on it ([`RaoGrid::evaluate`]) to call [`operability_on`].
pub fn study_grid(model: &LinearModel, grid: &GridSpec) -> Result<FrequencyGrid, LinearError> {
    Ok(prepare(model, grid)?.grid)
}

/// The operability of `model` on the ship `rao` over `scatter` (see the module
/// documentation).
pub fn operability(
    model: &LinearModel,
    rao: &dyn ShipRao,
    scatter: &ScatterDiagram,
    spec: &OperabilitySpec,
) -> Result<OperabilityResult, LinearError> {
    check_spec(model, spec)?;
    let p = prepare(model, &spec.grid)?;
    let raos = RaoGrid::evaluate(rao, &p.grid.omega, &spec.headings_deg)?;
    study(model, &p, &raos, scatter, spec)
}

/// [`operability`] with the ship's RAOs already tabulated on the study's grid
/// ([`study_grid`]) at `spec.headings_deg`.
pub fn operability_on(
    model: &LinearModel,
    raos: &RaoGrid,
    scatter: &ScatterDiagram,
    spec: &OperabilitySpec,
) -> Result<OperabilityResult, LinearError> {
    check_spec(model, spec)?;
    let p = prepare(model, &spec.grid)?;
    if raos.omega != p.grid.omega {
        return Err(LinearError::Parameter {
            name: "number of frequencies of the tabulated RAOs (they must be the study grid's, \
                   from study_grid)"
                .into(),
            value: raos.omega.len() as f64,
            expected: "the frequencies of the study grid",
        });
    }
    if raos.headings_deg != spec.headings_deg {
        return Err(LinearError::Parameter {
            name: "number of headings of the tabulated RAOs (they must be the study's)".into(),
            value: raos.headings_deg.len() as f64,
            expected: "the headings of the study",
        });
    }
    study(model, &p, raos, scatter, spec)
}

fn check_spec(model: &LinearModel, spec: &OperabilitySpec) -> Result<(), LinearError> {
    model.validate()?;
    check_headings(&spec.headings_deg)?;
    if spec.limits.is_empty() {
        return Err(LinearError::Limit(
            "no limits: give at least one (e.g. theta <= 1 deg)".into(),
        ));
    }
    let states = model.state_channels();
    for (i, l) in spec.limits.iter().enumerate() {
        if !states.iter().any(|c| c.name == l.channel) {
            return Err(LinearError::Limit(format!(
                "`{}` is not a state of the model; the states are {}",
                l.channel,
                super::model::names(&states)
            )));
        }
        if !(l.max.is_finite() && l.max > 0.0) {
            return Err(LinearError::Limit(format!(
                "the limit on `{}` is {}, expected a finite number > 0 (in {})",
                l.channel,
                l.max,
                states
                    .iter()
                    .find(|c| c.name == l.channel)
                    .map_or("", |c| c.unit.as_str())
            )));
        }
        if spec.limits[..i].iter().any(|m| m.channel == l.channel) {
            return Err(LinearError::Limit(format!(
                "`{}` has two limits; give one",
                l.channel
            )));
        }
    }
    if let SpectrumFamily::Jonswap { gamma } = spec.family
        && !(1.0..=10.0).contains(&gamma)
    {
        return Err(LinearError::Parameter {
            name: "JONSWAP peak enhancement gamma".into(),
            value: gamma,
            expected: "a number from 1 to 10",
        });
    }
    Ok(())
}

struct HeadingOutcome {
    per_metre: Vec<Vec<f64>>,
    tz: Vec<Vec<Option<f64>>>,
    limiting_hs: Vec<Option<f64>>,
    limiting_channel: Vec<Option<String>>,
    operability: f64,
    by_limit: Vec<f64>,
}

fn study(
    model: &LinearModel,
    p: &Prepared,
    raos: &RaoGrid,
    scatter: &ScatterDiagram,
    spec: &OperabilitySpec,
) -> Result<OperabilityResult, LinearError> {
    let duration = match spec.statistic {
        Statistic::MostProbableMaximum { duration_s } => {
            check_duration(duration_s, &p.grid)?;
            Some(duration_s)
        }
        Statistic::SignificantAmplitude => None,
    };
    let states = model.state_channels();
    let channels: Vec<usize> = spec
        .limits
        .iter()
        .map(|l| {
            states
                .iter()
                .position(|c| c.name == l.channel)
                .expect("checked by check_spec")
        })
        .collect();
    // The unit spectra (Hs = 1 m) of the period classes, times the trapezoidal weights.
    let nw = p.grid.len();
    let mut w0 = Vec::with_capacity(scatter.periods.len());
    let mut captured = Vec::with_capacity(scatter.periods.len());
    for &t in &scatter.periods {
        let s = sea_state_spectrum(scatter.period_kind, t, 1.0, spec.family)?;
        let row: Vec<f64> = (0..nw)
            .map(|i| p.grid.weight[i] * s.density(p.grid.omega[i]))
            .collect();
        captured.push(row.iter().sum::<f64>() / s.moment(0));
        w0.push(row);
    }
    let outcomes: Vec<HeadingOutcome> = (0..spec.headings_deg.len())
        .into_par_iter()
        .map(|h| heading(p, raos, h, &channels, &w0, duration, scatter, spec))
        .collect();
    let mut result = OperabilityResult {
        scatter: scatter.name.clone(),
        period_kind: scatter.period_kind,
        hs: scatter.hs.clone(),
        periods: scatter.periods.clone(),
        statistic: spec.statistic,
        family: spec.family,
        limits: spec.limits.clone(),
        limit_units: channels.iter().map(|&c| states[c].unit.clone()).collect(),
        poles: p.poles.clone(),
        grid: GridSummary::of(&p.grid),
        wave_m0_captured: captured,
        headings_deg: spec.headings_deg.clone(),
        operability: Vec::new(),
        operability_by_limit: vec![Vec::new(); spec.limits.len()],
        limiting_hs: Vec::new(),
        limiting_channel: Vec::new(),
        per_metre: Vec::new(),
        response_tz: Vec::new(),
    };
    for o in outcomes {
        result.operability.push(o.operability);
        for (l, v) in o.by_limit.into_iter().enumerate() {
            result.operability_by_limit[l].push(v);
        }
        result.limiting_hs.push(o.limiting_hs);
        result.limiting_channel.push(o.limiting_channel);
        result.per_metre.push(o.per_metre);
        result.response_tz.push(o.tz);
    }
    Ok(result)
}

#[allow(clippy::too_many_arguments)]
fn heading(
    p: &Prepared,
    raos: &RaoGrid,
    h: usize,
    channels: &[usize],
    w0: &[Vec<f64>],
    duration: Option<f64>,
    scatter: &ScatterDiagram,
    spec: &OperabilitySpec,
) -> HeadingOutcome {
    let nw = p.grid.len();
    let pow = super::response::response_power_of(p, raos, h, channels);
    let np = scatter.periods.len();
    let nl = channels.len();
    let mut per_metre = vec![vec![0.0; nl]; np];
    let mut tz = vec![vec![None; nl]; np];
    for (pi, wrow) in w0.iter().enumerate() {
        for l in 0..nl {
            let r = &pow[l * nw..(l + 1) * nw];
            let mut m = Moments::default();
            for i in 0..nw {
                let v = r[i] * wrow[i];
                m.m0 += v;
                m.m2 += v * p.grid.omega[i] * p.grid.omega[i];
            }
            let t = m.zero_crossing_period();
            let sigma = m.sigma();
            per_metre[pi][l] = match (duration, t) {
                (_, None) => 0.0,
                (None, Some(_)) => 2.0 * sigma,
                (Some(d), Some(t)) => rayleigh_mpm(sigma, d / t),
            };
            tz[pi][l] = t;
        }
    }
    let mut limiting_hs = vec![None; np];
    let mut limiting_channel = vec![None; np];
    for pi in 0..np {
        let mut best: Option<(f64, usize)> = None;
        for (l, lim) in spec.limits.iter().enumerate() {
            let k = per_metre[pi][l];
            if k > 0.0 {
                let hs = lim.max / k;
                if best.is_none_or(|(b, _)| hs < b) {
                    best = Some((hs, l));
                }
            }
        }
        limiting_hs[pi] = best.map(|b| b.0);
        limiting_channel[pi] = best.map(|b| spec.limits[b.1].channel.clone());
    }
    let mut operability = 0.0;
    let mut by_limit = vec![0.0; nl];
    for (&hs, row) in scatter.hs.iter().zip(&scatter.probability) {
        for (&prob, k) in row.iter().zip(&per_metre) {
            let mut all = true;
            for (l, lim) in spec.limits.iter().enumerate() {
                if hs * k[l] <= lim.max {
                    by_limit[l] += prob;
                } else {
                    all = false;
                }
            }
            if all {
                operability += prob;
            }
        }
    }
    HeadingOutcome {
        per_metre,
        tz,
        limiting_hs,
        limiting_channel,
        operability,
        by_limit,
    }
}
