//! The sea surface of eqs. (1)-(2): a sum of regular long-crested components with random
//! phases, deep-water dispersion w^2 = g k.

use super::spectrum::CumulativeEnergy;
use super::{GRAVITY, SeaError, Spectrum};
use rand_chacha::ChaCha20Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};
use std::f64::consts::PI;

/// How the frequency band is cut into components.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Discretization {
    /// Bins of equal width dw; amplitude zeta_i = sqrt(2 E_i), E_i the spectral energy of
    /// the bin (to first order sqrt(2 S(w_i) dw)).
    EqualFrequency,
    /// Bins of equal energy m0 / N: every component has amplitude sqrt(2 m0 / N).
    EqualEnergy,
}

/// What a realization of the sea is made from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeaSpec {
    /// The wave spectrum.
    pub spectrum: Spectrum,
    /// Number of components N (1 to 100,000).
    pub components: usize,
    /// Seed of the random generator (ChaCha20): the same seed gives the same sea everywhere.
    pub seed: u64,
    /// How the band is cut into bins.
    pub discretization: Discretization,
    /// Direction chi in which the waves travel (deg), as in eq. (1).
    pub heading_deg: f64,
    /// Fractions of m0 below the lower and above the upper end of the band that are left
    /// out, e.g. (1e-5, 0.01). The low end is cut far out on purpose: the slow heave of a
    /// semi-submersible feeds on the low-frequency flank of the spectrum.
    pub cut: (f64, f64),
}

impl SeaSpec {
    /// The defaults used by the simulator: 200 equal-frequency components, cut (1e-5, 0.01).
    pub fn new(spectrum: Spectrum, heading_deg: f64, seed: u64) -> Self {
        SeaSpec {
            spectrum,
            components: 200,
            seed,
            discretization: Discretization::EqualFrequency,
            heading_deg,
            cut: (1e-5, 0.01),
        }
    }
}

/// One regular component: zeta_i sin(w_i t + theta_i - k_i (x cos chi + y sin chi)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaveComponent {
    /// Circular frequency w_i (rad/s).
    pub omega: f64,
    /// Wave number k_i = w_i^2 / g (rad/m).
    pub k: f64,
    /// Amplitude zeta_i (m).
    pub amplitude: f64,
    /// Random phase theta_i, uniform on [-pi, pi).
    pub phase: f64,
}

/// A realization of a long-crested random sea.
#[derive(Clone, Debug, PartialEq)]
pub struct WaveField {
    heading_deg: f64,
    components: Vec<WaveComponent>,
    band: (f64, f64),
}

/// A uniform number in [0, 1) from the top 53 bits of the generator's next u64: defined by
/// this code, not by a distribution implementation that may change between crate versions.
fn uniform(rng: &mut ChaCha20Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

impl WaveField {
    /// Draws a realization.
    ///
    /// The band is cut into N bins (equal width or equal energy). Within bin i the frequency
    /// w_i is drawn uniformly, then the phase theta_i; both from one ChaCha20 stream seeded by
    /// `seed`, in the order (w_0, theta_0, w_1, theta_1, ...). The random placement inside the
    /// bins makes the frequencies incommensurate, so the record does not repeat (a regular
    /// grid w_i = i dw would repeat after 2 pi / dw).
    pub fn generate(spec: &SeaSpec) -> Result<Self, SeaError> {
        let n = spec.components;
        if !(1..=100_000).contains(&n) {
            return Err(SeaError::Parameter {
                name: "number of wave components N",
                value: n as f64,
                expected: "an integer from 1 to 100000",
            });
        }
        if !spec.heading_deg.is_finite() {
            return Err(SeaError::Parameter {
                name: "wave heading chi (deg)",
                value: spec.heading_deg,
                expected: "a finite angle",
            });
        }
        let (lo_cut, hi_cut) = spec.cut;
        for (name, v) in [
            ("energy left out below the band", lo_cut),
            ("energy left out above the band", hi_cut),
        ] {
            if !(0.0..0.5).contains(&v) {
                return Err(SeaError::Parameter {
                    name,
                    value: v,
                    expected: "a fraction of m0 in [0, 0.5)",
                });
            }
        }
        let cum = CumulativeEnergy::new(&spec.spectrum);
        let total = cum.total();
        let e_lo = lo_cut * total;
        let e_hi = (1.0 - hi_cut) * total;
        let w_lo = cum.frequency_at(e_lo);
        let w_hi = cum.frequency_at(e_hi);
        let mut rng = ChaCha20Rng::seed_from_u64(spec.seed);
        let mut components = Vec::with_capacity(n);
        for i in 0..n {
            let (a, b) = match spec.discretization {
                Discretization::EqualFrequency => {
                    let dw = (w_hi - w_lo) / n as f64;
                    (w_lo + i as f64 * dw, w_lo + (i + 1) as f64 * dw)
                }
                Discretization::EqualEnergy => {
                    let de = (e_hi - e_lo) / n as f64;
                    (
                        cum.frequency_at(e_lo + i as f64 * de),
                        cum.frequency_at(e_lo + (i + 1) as f64 * de),
                    )
                }
            };
            let omega = a + uniform(&mut rng) * (b - a);
            let phase = -PI + 2.0 * PI * uniform(&mut rng);
            let energy = (cum.energy_below(b) - cum.energy_below(a)).max(0.0);
            components.push(WaveComponent {
                omega,
                k: omega * omega / GRAVITY,
                amplitude: (2.0 * energy).sqrt(),
                phase,
            });
        }
        Ok(WaveField {
            heading_deg: spec.heading_deg,
            components,
            band: (w_lo, w_hi),
        })
    }

    /// A field of the given components (for tests and for replaying a known sea).
    pub fn from_components(
        heading_deg: f64,
        components: Vec<WaveComponent>,
    ) -> Result<Self, SeaError> {
        for c in &components {
            for (name, v) in [
                ("component frequency (rad/s)", c.omega),
                ("component amplitude (m)", c.amplitude),
            ] {
                if !v.is_finite() || v < 0.0 || (name.contains("frequency") && v == 0.0) {
                    return Err(SeaError::Parameter {
                        name,
                        value: v,
                        expected: "a finite number > 0 (amplitude >= 0)",
                    });
                }
            }
            if !c.phase.is_finite() {
                return Err(SeaError::Parameter {
                    name: "component phase (rad)",
                    value: c.phase,
                    expected: "a finite angle",
                });
            }
        }
        let lo = components
            .iter()
            .map(|c| c.omega)
            .fold(f64::INFINITY, f64::min);
        let hi = components.iter().map(|c| c.omega).fold(0.0, f64::max);
        Ok(WaveField {
            heading_deg,
            components,
            band: (lo, hi),
        })
    }

    /// The direction of travel chi (deg).
    pub fn heading_deg(&self) -> f64 {
        self.heading_deg
    }

    /// The components.
    pub fn components(&self) -> &[WaveComponent] {
        &self.components
    }

    /// The frequency band (rad/s) the components were drawn from.
    pub fn band(&self) -> (f64, f64) {
        self.band
    }

    /// Variance of the elevation that the components carry: sum of zeta_i^2 / 2 (m^2).
    pub fn variance(&self) -> f64 {
        self.components
            .iter()
            .map(|c| 0.5 * c.amplitude * c.amplitude)
            .sum()
    }

    /// Elevation zeta(x, y, t) of eq. (1) (m) at a point of the inertial frame.
    pub fn elevation(&self, x: f64, y: f64, t: f64) -> f64 {
        let (s, c) = self.heading_deg.to_radians().sin_cos();
        self.components
            .iter()
            .map(|w| w.amplitude * (w.omega * t + w.phase - w.k * (x * c + y * s)).sin())
            .sum()
    }
}
