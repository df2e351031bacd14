//! Spectral moments and the short-term statistics of a stationary Gaussian response.
//!
//! From the response spectrum S_j(w) (one-sided, per rad/s) on the grid: m_k = integral
//! w^k S_j dw, sigma = sqrt(m0), significant amplitude 2 sigma (half the significant double
//! amplitude 4 sqrt(m0), as Hs is for the sea), zero-crossing period Tz = 2 pi sqrt(m0 / m2),
//! and the most probable maximum over a duration D from the Rayleigh distribution of the
//! N = D / Tz amplitudes: sigma sqrt(2 ln N), the mode of the largest of N (for large N; its
//! probability of being exceeded in D tends to 1 - 1/e = 63 %).

use super::grid::FrequencyGrid;
use super::{Channel, LinearError};
use serde::Serialize;

/// The moments m0 and m2 of a response spectrum.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Moments {
    pub m0: f64,
    pub m2: f64,
}

impl Moments {
    /// m0 and m2 of the spectral density `s(i, w)` on `grid`.
    pub fn of(grid: &FrequencyGrid, s: impl Fn(usize, f64) -> f64) -> Self {
        let mut m = Moments::default();
        for (i, (&w, &h)) in grid.omega.iter().zip(&grid.weight).enumerate() {
            let v = h * s(i, w);
            m.m0 += v;
            m.m2 += v * w * w;
        }
        m
    }

    /// sqrt(m0).
    pub fn sigma(&self) -> f64 {
        self.m0.sqrt()
    }

    /// 2 pi sqrt(m0 / m2), or `None` for a response that is identically zero.
    pub fn zero_crossing_period(&self) -> Option<f64> {
        (self.m0 > 0.0 && self.m2 > 0.0)
            .then(|| 2.0 * std::f64::consts::PI * (self.m0 / self.m2).sqrt())
    }
}

/// The most probable maximum of a narrow-band Gaussian process of standard deviation
/// `sigma` over `cycles` = D / Tz zero crossings: sigma sqrt(2 ln N). `cycles` must be at
/// least 1 (callers check the duration against the grid, see [`check_duration`]).
pub fn rayleigh_mpm(sigma: f64, cycles: f64) -> f64 {
    sigma * (2.0 * cycles.max(1.0).ln()).sqrt()
}

/// Checks that a duration D (s) gives at least one cycle for every response on `grid`:
/// Tz = 2 pi sqrt(m0 / m2) <= 2 pi / omega_min, so D >= 2 pi / omega_min suffices.
pub fn check_duration(duration_s: f64, grid: &FrequencyGrid) -> Result<(), LinearError> {
    let longest = 2.0 * std::f64::consts::PI / grid.band().0;
    if !(duration_s.is_finite() && duration_s >= longest) {
        return Err(LinearError::Parameter {
            name: format!(
                "duration D (s) of the most probable maximum (the grid admits zero-crossing \
                 periods up to 2 pi / omega_min = {longest:.1} s)"
            ),
            value: duration_s,
            expected: "a finite number of at least 2 pi / omega_min, so that D / Tz >= 1",
        });
    }
    Ok(())
}

/// The statistics of one state in one sea state.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ResponseStats {
    /// The state (a coordinate, or a rate `<name>_rate`) and its unit.
    pub channel: String,
    pub unit: String,
    pub m0: f64,
    pub m2: f64,
    /// sqrt(m0), in the channel's unit.
    pub sigma: f64,
    /// 2 sigma.
    pub significant_amplitude: f64,
    /// 2 pi sqrt(m0 / m2) (s); `None` where the response is identically zero.
    pub zero_crossing_period: Option<f64>,
    /// D / Tz; `None` where the response is identically zero.
    pub cycles: Option<f64>,
    /// sigma sqrt(2 ln(D / Tz)); zero where the response is identically zero.
    pub most_probable_maximum: f64,
    /// The response spectral density at the band's ends relative to its peak on the grid
    /// (`None` for a zero response): well below 1e-3 when the band holds the response.
    pub band_edge_ratio: Option<f64>,
}

impl ResponseStats {
    /// The statistics of channel `c` from the response spectrum `density` at the grid's
    /// frequencies, over a duration `duration_s` (checked with [`check_duration`]).
    pub(crate) fn from_density(
        c: &Channel,
        grid: &FrequencyGrid,
        density: &[f64],
        duration_s: f64,
    ) -> Self {
        let m = Moments::of(grid, |i, _| density[i]);
        let peak = density.iter().copied().fold(0.0, f64::max);
        let edge = density[0].max(density[density.len() - 1]);
        let tz = m.zero_crossing_period();
        let cycles = tz.map(|t| duration_s / t);
        let sigma = m.sigma();
        ResponseStats {
            channel: c.name.clone(),
            unit: c.unit.clone(),
            m0: m.m0,
            m2: m.m2,
            sigma,
            significant_amplitude: 2.0 * sigma,
            zero_crossing_period: tz,
            cycles,
            most_probable_maximum: cycles.map_or(0.0, |n| rayleigh_mpm(sigma, n)),
            band_edge_ratio: (peak > 0.0).then(|| edge / peak),
        }
    }
}
