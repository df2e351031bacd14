//! The frequency grid of the spectral integrals and its quadrature weights.
//!
//! The grid is built from a point density rho(w) (points per rad/s) and is uniform in the
//! variable u(w) = integral_{omega_min}^{w} rho: nodes w_k = u^{-1}(k du), and the integral
//! is the trapezoidal rule in u, integral f dw = integral f / rho du ~ sum_k f(w_k) du /
//! rho(w_k). The density is the sum of
//!
//! - a base part uniform in ln w, rho_b = N_b / (w ln(omega_max / omega_min)): a wave
//!   spectrum of peak frequency wp has a fixed shape in w / wp, so equal steps in ln w
//!   resolve a 3 s sea and a 25 s swell equally well (300 points from 0.05 to 4 rad/s are
//!   steps of 1.5 %);
//! - for every damped pole lambda = -sigma + i w_d of A with w_d > 0, a Lorentzian
//!   (K / pi) sigma / (sigma^2 + (w - w_d)^2) holding K = `points_per_pole` points. Near
//!   w_d, |H|^2 carries the factor |1 / (i w - lambda)|^2 = 1 / (sigma^2 + (w - w_d)^2), a
//!   peak of half-width sigma = zeta w_n: 0.022 rad/s for 2 % damping at 1.1 rad/s, which a
//!   uniform grid of 200 points over 0.2-3 rad/s (steps of 0.014 rad/s) still integrates to
//!   1e-3, but at 0.2 % damping the peak falls between two such points and the integral is
//!   off by a factor of two. Divided by rho the peak becomes a smooth function of u, so the
//!   rule integrates it to the accuracy of a smooth integrand whatever zeta (1e-6 or better
//!   from zeta = 0.3 down to 1e-4 in the tests, with 40 points per pole);
//! - the same for any resonance given in `refine` (the ship's own, say, which A does not
//!   know).
//!
//! w = 0 is never on the grid (`omega_min` > 0): a pole at zero (a free trolley) has no finite
//! static response, while its response at every w > 0 is finite. Where the excitation of such
//! a coordinate does not vanish as w -> 0 its spectrum grows towards `omega_min`, and the
//! result depends on that cut; docs/linear-analysis.md discusses it.

use super::LinearError;
use super::model::{Pole, PoleKind};
use serde::{Deserialize, Serialize};

/// A resonance to refine the grid at: a Lorentzian of half-width `half_width` (rad/s) at
/// `omega` (rad/s), like a pole -half_width + i omega of A.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Refine {
    pub omega: f64,
    pub half_width: f64,
}

/// How to build a [`FrequencyGrid`]. Read from JSON or TOML, omitted fields take their
/// defaults.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GridSpec {
    /// Lowest frequency (rad/s), > 0.
    pub omega_min: f64,
    /// Highest frequency (rad/s).
    pub omega_max: f64,
    /// Points of the base density, uniform in ln w (at least 2).
    pub base_points: usize,
    /// Points added by each damped pole of A with w_d > 0 and by each `refine` entry, over its
    /// whole Lorentzian (the part inside the band is what is added).
    pub points_per_pole: usize,
    /// Further resonances to refine at.
    pub refine: Vec<Refine>,
}

impl Default for GridSpec {
    /// 0.05 to 4 rad/s (periods 1.6 to 126 s), 300 base points, 40 points per pole.
    fn default() -> Self {
        GridSpec {
            omega_min: 0.05,
            omega_max: 4.0,
            base_points: 300,
            points_per_pole: 40,
            refine: Vec::new(),
        }
    }
}

/// Frequencies in increasing order with quadrature weights, so that integral f dw ~
/// sum_i weight_i f(w_i).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FrequencyGrid {
    /// The frequencies (rad/s), strictly increasing, all > 0.
    pub omega: Vec<f64>,
    /// Quadrature weights (rad/s).
    pub weight: Vec<f64>,
    /// The frequencies (rad/s) of the poles and `refine` entries whose Lorentzians shaped the
    /// grid.
    pub refined_at: Vec<f64>,
}

fn param(name: &str, value: f64, expected: &'static str) -> LinearError {
    LinearError::Parameter {
        name: name.to_string(),
        value,
        expected,
    }
}

/// The point density rho(w) and its integral u(w) from omega_min.
struct Density {
    lo: f64,
    base: f64,
    /// (w_d, sigma, K / pi) per Lorentzian.
    peaks: Vec<(f64, f64, f64)>,
}

impl Density {
    fn rho(&self, w: f64) -> f64 {
        self.base / w
            + self
                .peaks
                .iter()
                .map(|&(wd, s, c)| c * s / (s * s + (w - wd) * (w - wd)))
                .sum::<f64>()
    }

    fn u(&self, w: f64) -> f64 {
        self.base * (w / self.lo).ln()
            + self
                .peaks
                .iter()
                .map(|&(wd, s, c)| c * (((w - wd) / s).atan() - ((self.lo - wd) / s).atan()))
                .sum::<f64>()
    }
}

impl FrequencyGrid {
    /// The grid of `spec`, refined at the damped poles among `poles` (and at `spec.refine`).
    pub fn new(spec: &GridSpec, poles: &[Pole]) -> Result<Self, LinearError> {
        let (lo, hi) = (spec.omega_min, spec.omega_max);
        if !(lo.is_finite() && lo > 0.0) {
            return Err(param(
                "grid omega_min (rad/s)",
                lo,
                "a finite number > 0 (w = 0 is excluded from the grid)",
            ));
        }
        if !(hi.is_finite() && hi > lo) {
            return Err(param(
                "grid omega_max (rad/s)",
                hi,
                "a finite number > omega_min",
            ));
        }
        if !(2..=1_000_000).contains(&spec.base_points) {
            return Err(param(
                "grid base_points",
                spec.base_points as f64,
                "from 2 to 1,000,000",
            ));
        }
        if spec.points_per_pole > 100_000 {
            return Err(param(
                "grid points_per_pole",
                spec.points_per_pole as f64,
                "at most 100,000",
            ));
        }
        let mut peaks = Vec::new();
        let c = spec.points_per_pole as f64 / std::f64::consts::PI;
        for p in poles {
            if p.kind == PoleKind::Damped && p.im > 0.0 {
                peaks.push((p.im, -p.re, c));
            }
        }
        for r in &spec.refine {
            if !(r.omega.is_finite() && r.omega > 0.0) {
                return Err(param(
                    "grid refine omega (rad/s)",
                    r.omega,
                    "a finite number > 0",
                ));
            }
            if !(r.half_width.is_finite() && r.half_width > 0.0) {
                return Err(param(
                    "grid refine half_width (rad/s)",
                    r.half_width,
                    "a finite number > 0",
                ));
            }
            peaks.push((r.omega, r.half_width, c));
        }
        if c == 0.0 {
            peaks.clear();
        }
        let refined_at = peaks.iter().map(|p| p.0).collect();
        let d = Density {
            lo,
            base: (spec.base_points - 1) as f64 / (hi / lo).ln(),
            peaks,
        };
        let total = d.u(hi);
        let n = (total.round() as usize + 1).max(spec.base_points);
        let du = total / (n - 1) as f64;
        let mut omega = Vec::with_capacity(n);
        let mut weight = Vec::with_capacity(n);
        for k in 0..n {
            let w = if k == 0 {
                lo
            } else if k + 1 == n {
                hi
            } else {
                // u is increasing with u' = rho: Newton from the previous node, kept inside
                // the bracket [previous node, omega_max] and bisected when it leaves it.
                let target = k as f64 * du;
                let (mut a, mut b) = (omega[k - 1], hi);
                let mut x: f64 = omega[k - 1];
                for _ in 0..200 {
                    let f = d.u(x) - target;
                    if f < 0.0 {
                        a = x;
                    } else {
                        b = x;
                    }
                    let mut next = x - f / d.rho(x);
                    if !(next > a && next < b) {
                        next = 0.5 * (a + b);
                    }
                    if (next - x).abs() <= 1e-15 * x || b - a <= 1e-15 * b {
                        x = next;
                        break;
                    }
                    x = next;
                }
                x
            };
            let end = if k == 0 || k + 1 == n { 0.5 } else { 1.0 };
            omega.push(w);
            weight.push(end * du / d.rho(w));
        }
        if omega.windows(2).any(|p| p[1] <= p[0]) {
            return Err(param(
                "grid point count (the density puts two points at one frequency; lower \
                 points_per_pole or base_points)",
                n as f64,
                "distinct frequencies",
            ));
        }
        Ok(FrequencyGrid {
            omega,
            weight,
            refined_at,
        })
    }

    /// A grid of the given frequencies (rad/s, finite, > 0, at least two distinct), sorted,
    /// with the weights of the trapezoidal rule in w (no refinement).
    pub fn from_points(omegas: Vec<f64>) -> Result<Self, LinearError> {
        for &x in &omegas {
            if !(x.is_finite() && x > 0.0) {
                return Err(param("grid frequency (rad/s)", x, "a finite number > 0"));
            }
        }
        Self::from_points_inner(omegas, Vec::new())
    }

    fn from_points_inner(mut w: Vec<f64>, refined_at: Vec<f64>) -> Result<Self, LinearError> {
        w.sort_by(f64::total_cmp);
        w.dedup_by(|b, a| (*b - *a).abs() <= 1e-12 * a.abs());
        if w.len() < 2 {
            return Err(param(
                "grid point count",
                w.len() as f64,
                "at least two distinct frequencies",
            ));
        }
        let n = w.len();
        let weight = (0..n)
            .map(|i| {
                let left = if i > 0 { w[i] - w[i - 1] } else { 0.0 };
                let right = if i + 1 < n { w[i + 1] - w[i] } else { 0.0 };
                0.5 * (left + right)
            })
            .collect();
        Ok(FrequencyGrid {
            omega: w,
            weight,
            refined_at,
        })
    }

    /// Number of frequencies.
    pub fn len(&self) -> usize {
        self.omega.len()
    }

    /// Never true: a grid has at least two frequencies.
    pub fn is_empty(&self) -> bool {
        self.omega.is_empty()
    }

    /// Lowest and highest frequency (rad/s).
    pub fn band(&self) -> (f64, f64) {
        (self.omega[0], self.omega[self.omega.len() - 1])
    }

    /// integral f dw by the grid's quadrature, f given at its frequencies.
    pub fn integrate(&self, f: impl Fn(usize, f64) -> f64) -> f64 {
        self.omega
            .iter()
            .zip(&self.weight)
            .enumerate()
            .map(|(i, (&w, &h))| h * f(i, w))
            .sum()
    }
}
