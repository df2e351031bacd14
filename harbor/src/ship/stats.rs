//! Standard deviations of the ship motion: from the spectrum and the RAOs
//! (sigma_j^2 = integral |H_j|^2 S dw) and from a time series.

use super::{RaoSource, ShipMotionSource};
use crate::sea::Spectrum;

/// Standard deviations of the six motions: surge, sway, heave (m), roll, pitch, yaw (deg).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionSigmas {
    pub surge_m: f64,
    pub sway_m: f64,
    pub heave_m: f64,
    pub roll_deg: f64,
    pub pitch_deg: f64,
    pub yaw_deg: f64,
}

impl MotionSigmas {
    /// As an array in WAMIT's order: surge, sway, heave (m), roll, pitch, yaw (deg).
    pub fn to_array(self) -> [f64; 6] {
        [
            self.surge_m,
            self.sway_m,
            self.heave_m,
            self.roll_deg,
            self.pitch_deg,
            self.yaw_deg,
        ]
    }

    /// From the standard deviations in WAMIT's order, rotations in rad.
    fn from_si(sig: [f64; 6]) -> MotionSigmas {
        MotionSigmas {
            surge_m: sig[0],
            sway_m: sig[1],
            heave_m: sig[2],
            roll_deg: sig[3].to_degrees(),
            pitch_deg: sig[4].to_degrees(),
            yaw_deg: sig[5].to_degrees(),
        }
    }
}

/// sigma_j = sqrt(integral over w of |H_j(w, chi)|^2 S(w) dw), Simpson's rule in ln w over the
/// band holding all but 1e-9 of the spectrum's energy below and 1e-6 above.
pub fn spectral_sigmas(spectrum: &Spectrum, rao: &dyn RaoSource, heading_deg: f64) -> MotionSigmas {
    let lo = spectrum.quantile(1e-9).ln();
    let hi = spectrum.quantile(1.0 - 1e-6).ln();
    let steps = 1200;
    let h = (hi - lo) / steps as f64;
    let mut acc = [0.0; 6];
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
        for j in 0..6 {
            acc[j] += wgt * r[j].norm_sqr() * s;
        }
    }
    MotionSigmas::from_si(acc.map(|a| (a * h / 3.0).sqrt()))
}

/// Standard deviations of `source` sampled every `dt` over `duration` (s), about the sample
/// mean.
pub fn time_domain_sigmas(source: &ShipMotionSource, duration: f64, dt: f64) -> MotionSigmas {
    let n = (duration / dt).floor() as u64;
    let mut sum = [0.0; 6];
    let mut sum2 = [0.0; 6];
    for (_, s) in source.stepper(0.0, dt).take(n as usize) {
        for (j, m) in s.to_array().into_iter().enumerate() {
            sum[j] += m[0];
            sum2[j] += m[0] * m[0];
        }
    }
    let nf = n.max(1) as f64;
    MotionSigmas::from_si(std::array::from_fn(|j| {
        (sum2[j] / nf - (sum[j] / nf).powi(2)).max(0.0).sqrt()
    }))
}
