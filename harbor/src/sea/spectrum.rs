//! Wave spectra: the modified Pierson-Moskowitz (ITTC) spectrum of the paper's eq. (3) and
//! JONSWAP, with their spectral moments and the usual period conversions.

use super::SeaError;

/// Ratio of the mean period T1 = 2 pi m0 / m1 to the peak period Tp of the ITTC spectrum.
pub const T1_OVER_TP: f64 = 0.772;
/// Ratio of the zero-crossing period Tz = 2 pi sqrt(m0 / m2) to the peak period Tp.
pub const TZ_OVER_TP: f64 = 0.710;

/// Mean period T1 from the peak (modal) period Tp: T1 = 0.772 Tp.
pub fn t1_from_tp(tp: f64) -> f64 {
    T1_OVER_TP * tp
}

/// Peak period Tp from the mean period T1.
pub fn tp_from_t1(t1: f64) -> f64 {
    t1 / T1_OVER_TP
}

/// Zero-crossing period Tz from the peak period Tp: Tz = 0.710 Tp.
pub fn tz_from_tp(tp: f64) -> f64 {
    TZ_OVER_TP * tp
}

/// Peak period Tp from the zero-crossing period Tz.
pub fn tp_from_tz(tz: f64) -> f64 {
    tz / TZ_OVER_TP
}

/// Mean period T1 from the zero-crossing period Tz.
pub fn t1_from_tz(tz: f64) -> f64 {
    t1_from_tp(tp_from_tz(tz))
}

/// A one-sided wave elevation spectrum S(w) in m^2 s / rad, w in rad/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Spectrum {
    /// Modified Pierson-Moskowitz (ITTC 1978), eq. (3): S = A / w^5 exp(-B / w^4),
    /// A = 173 H^2 / T1^4, B = 691 / T1^4.
    Ittc { hs: f64, t1: f64 },
    /// JONSWAP: the Pierson-Moskowitz shape of peak period `tp` times the peak enhancement
    /// gamma^exp(-(w - wp)^2 / (2 sigma^2 wp^2)), sigma = 0.07 below and 0.09 above the
    /// peak, scaled so that 4 sqrt(m0) = hs exactly.
    Jonswap {
        hs: f64,
        tp: f64,
        gamma: f64,
        scale: f64,
    },
}

fn check_positive(name: &'static str, value: f64) -> Result<(), SeaError> {
    if !value.is_finite() || value <= 0.0 {
        return Err(SeaError::Parameter {
            name,
            value,
            expected: "a finite number > 0",
        });
    }
    Ok(())
}

impl Spectrum {
    /// ITTC spectrum from significant wave height `hs` (m) and mean period `t1` (s).
    pub fn ittc(hs: f64, t1: f64) -> Result<Self, SeaError> {
        check_positive("significant wave height Hs (m)", hs)?;
        check_positive("mean period T1 (s)", t1)?;
        Ok(Spectrum::Ittc { hs, t1 })
    }

    /// ITTC spectrum from `hs` (m) and the peak period `tp` (s), T1 = 0.772 Tp.
    pub fn ittc_from_tp(hs: f64, tp: f64) -> Result<Self, SeaError> {
        check_positive("peak period Tp (s)", tp)?;
        Self::ittc(hs, t1_from_tp(tp))
    }

    /// JONSWAP spectrum from `hs` (m), peak period `tp` (s) and peak enhancement `gamma`
    /// (1 gives Pierson-Moskowitz; the North Sea mean is 3.3; accepted range 1 to 10).
    pub fn jonswap(hs: f64, tp: f64, gamma: f64) -> Result<Self, SeaError> {
        check_positive("significant wave height Hs (m)", hs)?;
        check_positive("peak period Tp (s)", tp)?;
        if !(1.0..=10.0).contains(&gamma) {
            return Err(SeaError::Parameter {
                name: "JONSWAP peak enhancement gamma",
                value: gamma,
                expected: "a number from 1 to 10",
            });
        }
        let unscaled = Spectrum::Jonswap {
            hs,
            tp,
            gamma,
            scale: 1.0,
        };
        let m0 = unscaled.moment(0);
        let scale = hs * hs / 16.0 / m0;
        Ok(Spectrum::Jonswap {
            hs,
            tp,
            gamma,
            scale,
        })
    }

    /// Significant wave height (m).
    pub fn hs(&self) -> f64 {
        match *self {
            Spectrum::Ittc { hs, .. } | Spectrum::Jonswap { hs, .. } => hs,
        }
    }

    /// Peak frequency (rad/s), where S is largest.
    pub fn peak_frequency(&self) -> f64 {
        match *self {
            // dS/dw = 0 at w^4 = 4 B / 5.
            Spectrum::Ittc { t1, .. } => (4.0 * 691.0 / t1.powi(4) / 5.0).powf(0.25),
            Spectrum::Jonswap { tp, .. } => 2.0 * std::f64::consts::PI / tp,
        }
    }

    /// Spectral density S(w) (m^2 s/rad); zero for w <= 0.
    pub fn density(&self, w: f64) -> f64 {
        if w <= 0.0 || !w.is_finite() {
            return 0.0;
        }
        match *self {
            Spectrum::Ittc { hs, t1 } => {
                let t4 = t1.powi(4);
                let a = 173.0 * hs * hs / t4;
                let b = 691.0 / t4;
                a / w.powi(5) * (-b / w.powi(4)).exp()
            }
            Spectrum::Jonswap {
                hs,
                tp,
                gamma,
                scale,
                ..
            } => {
                let wp = 2.0 * std::f64::consts::PI / tp;
                let pm = 5.0 / 16.0 * hs * hs * wp.powi(4) / w.powi(5)
                    * (-1.25 * (wp / w).powi(4)).exp();
                let sigma = if w <= wp { 0.07 } else { 0.09 };
                let r = (-(w - wp).powi(2) / (2.0 * sigma * sigma * wp * wp)).exp();
                scale * pm * gamma.powf(r)
            }
        }
    }

    /// Spectral moment m_n = integral of w^n S(w) dw over (0, inf), n = 0..3.
    ///
    /// Simpson's rule in ln w from wp/20 to 40 wp, plus the w^-5 tail beyond, integrated
    /// analytically.
    pub fn moment(&self, n: i32) -> f64 {
        assert!((0..4).contains(&n), "spectral moments m0..m3 only");
        let wp = self.peak_frequency();
        let (lo, hi) = ((wp / 20.0).ln(), (40.0 * wp).ln());
        let steps = 4000;
        let h = (hi - lo) / steps as f64;
        let f = |x: f64| {
            let w = x.exp();
            self.density(w) * w.powi(n + 1)
        };
        let mut sum = f(lo) + f(hi);
        for i in 1..steps {
            let x = lo + i as f64 * h;
            sum += if i % 2 == 1 { 4.0 } else { 2.0 } * f(x);
        }
        let w_hi = hi.exp();
        // For w > w_hi, S ~ S(w_hi) (w_hi / w)^5.
        let tail = self.density(w_hi) * w_hi.powi(5) * w_hi.powi(n - 4) / f64::from(4 - n);
        sum * h / 3.0 + tail
    }

    /// Mean period T1 = 2 pi m0 / m1 (s).
    pub fn mean_period(&self) -> f64 {
        2.0 * std::f64::consts::PI * self.moment(0) / self.moment(1)
    }

    /// Zero-crossing period Tz = 2 pi sqrt(m0 / m2) (s).
    pub fn zero_crossing_period(&self) -> f64 {
        2.0 * std::f64::consts::PI * (self.moment(0) / self.moment(2)).sqrt()
    }

    /// Frequency below which the fraction `p` (0 < p < 1) of m0 lies, by bisection on the
    /// cumulative energy.
    pub fn quantile(&self, p: f64) -> f64 {
        let cumulative = CumulativeEnergy::new(self);
        cumulative.frequency_at(p * cumulative.total())
    }
}

/// The cumulative energy E(w) = integral_0^w S, tabulated on a logarithmic grid.
pub(crate) struct CumulativeEnergy {
    w: Vec<f64>,
    e: Vec<f64>,
}

impl CumulativeEnergy {
    pub(crate) fn new(s: &Spectrum) -> Self {
        let wp = s.peak_frequency();
        let (lo, hi) = ((wp / 20.0).ln(), (40.0 * wp).ln());
        let steps = 8000;
        let h = (hi - lo) / steps as f64;
        let mut w = Vec::with_capacity(steps + 1);
        let mut e = Vec::with_capacity(steps + 1);
        let g = |x: f64| {
            let wx = x.exp();
            s.density(wx) * wx
        };
        let mut acc = 0.0;
        w.push(lo.exp());
        e.push(0.0);
        for i in 0..steps {
            let (a, b) = (lo + i as f64 * h, lo + (i + 1) as f64 * h);
            // Simpson on each cell.
            acc += h / 6.0 * (g(a) + 4.0 * g(0.5 * (a + b)) + g(b));
            w.push(b.exp());
            e.push(acc);
        }
        CumulativeEnergy { w, e }
    }

    /// Energy within the tabulated range.
    pub(crate) fn total(&self) -> f64 {
        *self.e.last().expect("non-empty table")
    }

    /// Energy between w = 0 and `w` (piecewise linear between table nodes).
    pub(crate) fn energy_below(&self, w: f64) -> f64 {
        if w <= self.w[0] {
            return 0.0;
        }
        let i = self.w.partition_point(|&x| x < w);
        if i >= self.w.len() {
            return self.total();
        }
        let t = (w - self.w[i - 1]) / (self.w[i] - self.w[i - 1]);
        self.e[i - 1] + t * (self.e[i] - self.e[i - 1])
    }

    /// Frequency at which the cumulative energy reaches `energy`.
    pub(crate) fn frequency_at(&self, energy: f64) -> f64 {
        let i = self.e.partition_point(|&x| x < energy);
        if i == 0 {
            return self.w[0];
        }
        if i >= self.e.len() {
            return *self.w.last().expect("non-empty table");
        }
        let de = self.e[i] - self.e[i - 1];
        let t = if de > 0.0 {
            (energy - self.e[i - 1]) / de
        } else {
            0.0
        };
        self.w[i - 1] + t * (self.w[i] - self.w[i - 1])
    }
}
