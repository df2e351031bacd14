//! The ship's RAOs, the crane's response RAOs R_j(w, beta) = sum_k H_jk(w) RAO_k(w, beta),
//! and the response of the crane to one sea state at several headings.

use super::grid::{FrequencyGrid, GridSpec};
use super::model::{Pole, SHIP_MOTIONS};
use super::stats::{ResponseStats, check_duration};
use super::transfer::TransferSet;
use super::{Channel, LinearError, LinearModel};
use crate::sea::Spectrum;
use num_complex::Complex64;
use rayon::prelude::*;
use serde::Serialize;

/// The ship's complex RAOs per metre of wave amplitude for the six modes in WAMIT order
/// (surge, sway, heave in m/m; roll, pitch, yaw in rad/m), at circular frequency `omega`
/// (rad/s) for waves travelling in direction `heading_deg` (deg, 180 = head sea), in WAMIT's
/// time convention motion = Re{RAO A e^{i w t}} for the elevation Re{A e^{i w t}} at the
/// origin. Any `Fn(f64, f64) -> [Complex64; 6]` is one.
pub trait ShipRao: Sync {
    fn rao6(&self, omega: f64, heading_deg: f64) -> [Complex64; 6];
}

impl<F: Fn(f64, f64) -> [Complex64; 6] + Sync> ShipRao for F {
    fn rao6(&self, omega: f64, heading_deg: f64) -> [Complex64; 6] {
        self(omega, heading_deg)
    }
}

/// The ship's RAOs tabulated on a frequency grid for a list of headings: they depend on
/// neither the sea state nor the crane, so a study evaluates them once.
#[derive(Clone, Debug, PartialEq)]
pub struct RaoGrid {
    pub headings_deg: Vec<f64>,
    pub omega: Vec<f64>,
    /// values[h * omega.len() + i]: the six modes at heading h, frequency i.
    pub values: Vec<[Complex64; 6]>,
}

pub(crate) fn check_headings(headings_deg: &[f64]) -> Result<(), LinearError> {
    if headings_deg.is_empty() {
        return Err(LinearError::Parameter {
            name: "number of headings".into(),
            value: 0.0,
            expected: "at least one heading",
        });
    }
    for &h in headings_deg {
        if !h.is_finite() {
            return Err(LinearError::Parameter {
                name: "heading (deg)".into(),
                value: h,
                expected: "a finite angle",
            });
        }
    }
    Ok(())
}

impl RaoGrid {
    /// `rao` at every frequency of `omega` and heading of `headings_deg` (headings in
    /// parallel), checked to be finite.
    pub fn evaluate(
        rao: &dyn ShipRao,
        omega: &[f64],
        headings_deg: &[f64],
    ) -> Result<Self, LinearError> {
        check_headings(headings_deg)?;
        let per: Result<Vec<Vec<[Complex64; 6]>>, LinearError> = headings_deg
            .par_iter()
            .map(|&h| {
                omega
                    .iter()
                    .map(|&w| {
                        let r = rao.rao6(w, h);
                        for (k, v) in r.iter().enumerate() {
                            if !(v.re.is_finite() && v.im.is_finite()) {
                                return Err(LinearError::Rao {
                                    omega: w,
                                    heading_deg: h,
                                    mode: SHIP_MOTIONS[k],
                                    value: v.to_string(),
                                });
                            }
                        }
                        Ok(r)
                    })
                    .collect()
            })
            .collect();
        Ok(RaoGrid {
            headings_deg: headings_deg.to_vec(),
            omega: omega.to_vec(),
            values: per?.into_iter().flatten().collect(),
        })
    }

    /// The six RAOs at heading index `h`, frequency index `i`.
    pub fn get(&self, h: usize, i: usize) -> &[Complex64; 6] {
        &self.values[h * self.omega.len() + i]
    }
}

/// What a study needs from the model: its poles, the grid refined at them, H on the grid and
/// the WAMIT mode of each motion.
#[derive(Clone, Debug)]
pub(crate) struct Prepared {
    pub poles: Vec<Pole>,
    pub grid: FrequencyGrid,
    pub transfer: TransferSet,
    pub modes: Vec<usize>,
}

pub(crate) fn prepare(model: &LinearModel, spec: &GridSpec) -> Result<Prepared, LinearError> {
    let poles = model.stable_poles()?;
    let modes = model.ship_modes()?;
    let grid = FrequencyGrid::new(spec, &poles)?;
    let transfer = TransferSet::new(model, &grid.omega)?;
    Ok(Prepared {
        poles,
        grid,
        transfer,
        modes,
    })
}

/// The complex response RAOs R of the states `states` at heading index `h` of `raos`:
/// states.len() x grid frequencies, state-major.
pub(crate) fn response_at(
    p: &Prepared,
    raos: &RaoGrid,
    h: usize,
    states: &[usize],
) -> Vec<Complex64> {
    let nw = p.grid.len();
    let m = p.transfer.motions;
    let mut out = vec![Complex64::new(0.0, 0.0); states.len() * nw];
    for i in 0..nw {
        let r = raos.get(h, i);
        let block = p.transfer.block(i);
        for (l, &j) in states.iter().enumerate() {
            let row = &block[j * m..(j + 1) * m];
            let mut acc = Complex64::new(0.0, 0.0);
            for (hjk, &mode) in row.iter().zip(&p.modes) {
                acc += hjk * r[mode];
            }
            out[l * nw + i] = acc;
        }
    }
    out
}

/// |R|^2 of the states `states` at heading index `h` (states.len() x grid frequencies).
pub(crate) fn response_power_of(
    p: &Prepared,
    raos: &RaoGrid,
    h: usize,
    states: &[usize],
) -> Vec<f64> {
    response_at(p, raos, h, states)
        .iter()
        .map(|z| z.norm_sqr())
        .collect()
}

/// The grid a study used, in brief.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GridSummary {
    pub points: usize,
    pub omega_min: f64,
    pub omega_max: f64,
    /// Pole frequencies (rad/s) with refined points around them.
    pub refined_at: Vec<f64>,
}

impl GridSummary {
    pub(crate) fn of(g: &FrequencyGrid) -> Self {
        let (a, b) = g.band();
        GridSummary {
            points: g.len(),
            omega_min: a,
            omega_max: b,
            refined_at: g.refined_at.clone(),
        }
    }
}

/// One sea state at several headings.
#[derive(Clone, Debug, PartialEq)]
pub struct ResponseSpec {
    /// The wave spectrum (harbor's ITTC or JONSWAP).
    pub spectrum: Spectrum,
    /// Headings (deg, the direction the waves travel; 180 = head sea).
    pub headings_deg: Vec<f64>,
    /// Duration D (s) of the most probable maximum; 3 h = 10,800 s is usual.
    pub duration_s: f64,
    pub grid: GridSpec,
}

/// The statistics of every state at one heading.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HeadingResponse {
    pub heading_deg: f64,
    /// One per state: the coordinates, then the rates.
    pub stats: Vec<ResponseStats>,
}

/// The response of the crane to one sea state.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ResponseResult {
    pub states: Vec<Channel>,
    pub poles: Vec<Pole>,
    pub grid: GridSummary,
    /// The spectrum, as `Debug` prints it.
    pub spectrum: String,
    /// m0 of the wave spectrum over (0, inf), and the fraction of it inside the grid's band.
    pub wave_m0: f64,
    pub wave_m0_captured: f64,
    pub duration_s: f64,
    pub headings: Vec<HeadingResponse>,
}

/// The crane's response to `spec.spectrum` at each heading: sigma, significant amplitude,
/// zero-crossing period and most probable maximum over `spec.duration_s` of every state.
pub fn response(
    model: &LinearModel,
    rao: &dyn ShipRao,
    spec: &ResponseSpec,
) -> Result<ResponseResult, LinearError> {
    let p = prepare(model, &spec.grid)?;
    check_duration(spec.duration_s, &p.grid)?;
    let raos = RaoGrid::evaluate(rao, &p.grid.omega, &spec.headings_deg)?;
    let s_wave: Vec<f64> = p
        .grid
        .omega
        .iter()
        .map(|&w| spec.spectrum.density(w))
        .collect();
    let states = model.state_channels();
    let all: Vec<usize> = (0..states.len()).collect();
    let nw = p.grid.len();
    let headings = (0..spec.headings_deg.len())
        .into_par_iter()
        .map(|h| {
            let pow = response_power_of(&p, &raos, h, &all);
            let stats = states
                .iter()
                .enumerate()
                .map(|(j, c)| {
                    let d: Vec<f64> = (0..nw).map(|i| pow[j * nw + i] * s_wave[i]).collect();
                    ResponseStats::from_density(c, &p.grid, &d, spec.duration_s)
                })
                .collect();
            HeadingResponse {
                heading_deg: spec.headings_deg[h],
                stats,
            }
        })
        .collect();
    let wave_m0 = spec.spectrum.moment(0);
    let captured = p.grid.integrate(|i, _| s_wave[i]);
    Ok(ResponseResult {
        states,
        poles: p.poles,
        grid: GridSummary::of(&p.grid),
        spectrum: format!("{:?}", spec.spectrum),
        wave_m0,
        wave_m0_captured: captured / wave_m0,
        duration_s: spec.duration_s,
        headings,
    })
}

/// The complex response RAOs R_j(w, beta) of every state (coordinates, then rates) at one
/// frequency `omega` (rad/s, > 0) and heading, per metre of wave amplitude: the same path as
/// [`response`], for checks and tables at chosen frequencies.
pub fn response_rao_at(
    model: &LinearModel,
    rao: &dyn ShipRao,
    omega: f64,
    heading_deg: f64,
) -> Result<Vec<Complex64>, LinearError> {
    let poles = model.stable_poles()?;
    let modes = model.ship_modes()?;
    // A grid has two points; the second is not used.
    let grid = FrequencyGrid::from_points(vec![omega, 2.0 * omega])?;
    let transfer = TransferSet::new(model, &grid.omega)?;
    let p = Prepared {
        poles,
        grid,
        transfer,
        modes,
    };
    let raos = RaoGrid::evaluate(rao, &p.grid.omega, &[heading_deg])?;
    let all: Vec<usize> = (0..2 * model.n()).collect();
    let r = response_at(&p, &raos, 0, &all);
    let nw = p.grid.len();
    Ok(all.iter().map(|&j| r[j * nw]).collect())
}

/// The response RAOs of every state at one heading: amplitude (unit per metre of wave
/// amplitude) and phase (deg, WAMIT's convention) at each grid frequency.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ResponseRaos {
    pub heading_deg: f64,
    pub omega: Vec<f64>,
    pub states: Vec<Channel>,
    /// amplitude[state][i], phase_deg[state][i].
    pub amplitude: Vec<Vec<f64>>,
    pub phase_deg: Vec<Vec<f64>>,
}

/// The response RAOs R_j(w, beta) of `model` on the grid of `grid` at each heading.
pub fn response_raos(
    model: &LinearModel,
    rao: &dyn ShipRao,
    headings_deg: &[f64],
    grid: &GridSpec,
) -> Result<Vec<ResponseRaos>, LinearError> {
    let p = prepare(model, grid)?;
    let raos = RaoGrid::evaluate(rao, &p.grid.omega, headings_deg)?;
    let states = model.state_channels();
    let all: Vec<usize> = (0..states.len()).collect();
    let nw = p.grid.len();
    Ok((0..headings_deg.len())
        .map(|h| {
            let r = response_at(&p, &raos, h, &all);
            let rows = |f: &dyn Fn(Complex64) -> f64| -> Vec<Vec<f64>> {
                (0..states.len())
                    .map(|j| (0..nw).map(|i| f(r[j * nw + i])).collect())
                    .collect()
            };
            ResponseRaos {
                heading_deg: headings_deg[h],
                omega: p.grid.omega.clone(),
                states: states.clone(),
                amplitude: rows(&|z| z.norm()),
                phase_deg: rows(&|z| z.arg().to_degrees()),
            }
        })
        .collect())
}
