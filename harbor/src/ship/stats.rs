//! Standard deviations of the ship motion: from the spectrum and the RAOs
//! (sigma_j^2 = integral |H_j|^2 S dw) and from a time series.

use super::{RaoSource, ShipMotionSource};
use crate::sea::Spectrum;

/// Standard deviations of heave (m), roll (deg) and pitch (deg).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionSigmas {
    pub heave_m: f64,
    pub roll_deg: f64,
    pub pitch_deg: f64,
}

impl MotionSigmas {
    /// As an array heave, roll, pitch.
    pub fn to_array(self) -> [f64; 3] {
        [self.heave_m, self.roll_deg, self.pitch_deg]
    }
}

/// sigma_j = sqrt(integral over w of |H_j(w, chi)|^2 S(w) dw), Simpson's rule in ln w over the
/// band holding all but 1e-9 of the spectrum's energy below and 1e-6 above.
pub fn spectral_sigmas(spectrum: &Spectrum, rao: &dyn RaoSource, heading_deg: f64) -> MotionSigmas {
    let lo = spectrum.quantile(1e-9).ln();
    let hi = spectrum.quantile(1.0 - 1e-6).ln();
    let steps = 1200;
    let h = (hi - lo) / steps as f64;
    let mut acc = [0.0; 3];
    for i in 0..=steps {
        let wgt = if i == 0 || i == steps {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let w = (lo + i as f64 * h).exp();
        let s = spectrum.density(w) * w; // dw = w d(ln w)
        let r = rao.rao(w, heading_deg).to_array();
        for j in 0..3 {
            acc[j] += wgt * r[j].norm_sqr() * s;
        }
    }
    let sig = acc.map(|a| (a * h / 3.0).sqrt());
    MotionSigmas {
        heave_m: sig[0],
        roll_deg: sig[1].to_degrees(),
        pitch_deg: sig[2].to_degrees(),
    }
}

/// Standard deviations of `source` sampled every `dt` over `duration` (s), about the sample
/// mean.
pub fn time_domain_sigmas(source: &ShipMotionSource, duration: f64, dt: f64) -> MotionSigmas {
    let n = (duration / dt).floor() as u64;
    let mut sum = [0.0; 3];
    let mut sum2 = [0.0; 3];
    for (_, s) in source.stepper(0.0, dt).take(n as usize) {
        for (j, v) in [s.heave[0], s.roll[0], s.pitch[0]].into_iter().enumerate() {
            sum[j] += v;
            sum2[j] += v * v;
        }
    }
    let nf = n.max(1) as f64;
    let sig: [f64; 3] =
        std::array::from_fn(|j| (sum2[j] / nf - (sum[j] / nf).powi(2)).max(0.0).sqrt());
    MotionSigmas {
        heave_m: sig[0],
        roll_deg: sig[1].to_degrees(),
        pitch_deg: sig[2].to_degrees(),
    }
}
