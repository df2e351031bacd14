//! Derivatives of a measured, uniformly sampled signal by a Savitzky-Golay smoother.
#![allow(clippy::needless_range_loop)] // index loops read like the linear algebra they do
//!
//! The paper (Section 4, step IV) estimates the first and second derivatives of the
//! platform motion measured by the IMU with a Kalman filter. Here a Savitzky-Golay smoother
//! does the same job: at every sample a polynomial of degree `order` is fitted by least squares
//! to the `2 * half_window + 1` samples centred on it, and its value and first two derivatives
//! at the centre are the estimates. The fit is a fixed linear filter (the convolution weights
//! are computed once), it is non-causal like a Kalman smoother (the off-line case of the
//! paper), and it passes polynomials up to `order` through exactly. Near the ends the window
//! is shifted inside the record and the polynomial evaluated off-centre, so every sample gets
//! an estimate.
//!
//! Noise gain: for white noise of standard deviation s and sample interval dt, the second
//! derivative's error grows like s / (dt^2 * half_window^2.5): a longer window trades
//! noise for bandwidth. The default (order 3, half-window 0.25 s) keeps the 0.05-0.3 Hz band of
//! ship motion at sea state 3 and suppresses IMU-grade noise.

use std::fmt;

/// Smoothed value, first and second derivative at each sample.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Smoothed {
    pub value: Vec<f64>,
    pub rate: Vec<f64>,
    pub accel: Vec<f64>,
}

/// Smoother settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SavitzkyGolay {
    /// Polynomial degree (2 to 6).
    pub order: usize,
    /// Samples on each side of the centre.
    pub half_window: usize,
}

/// Why a signal cannot be smoothed.
#[derive(Clone, Debug, PartialEq)]
pub enum SmoothError {
    /// The window or the order cannot be used.
    Settings(String),
    /// Fewer samples than the window.
    TooShort { samples: usize, window: usize },
    /// The sample interval is not positive and finite.
    BadInterval(f64),
}

impl fmt::Display for SmoothError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Settings(m) => write!(f, "smoother settings: {m}"),
            Self::TooShort { samples, window } => write!(
                f,
                "{samples} samples, fewer than the smoother window of {window}"
            ),
            Self::BadInterval(dt) => write!(f, "sample interval {dt} is not positive"),
        }
    }
}

impl std::error::Error for SmoothError {}

/// Solves the (order+1)^2 normal equations by Gauss-Jordan elimination with partial pivoting.
fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    for col in 0..n {
        let piv = (col..n).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if a[piv][col].abs() < 1e-300 {
            return None;
        }
        a.swap(col, piv);
        b.swap(col, piv);
        for row in 0..n {
            if row != col {
                let f = a[row][col] / a[col][col];
                for k in col..n {
                    a[row][k] -= f * a[col][k];
                }
                b[row] -= f * b[col];
            }
        }
    }
    Some((0..n).map(|i| b[i] / a[i][i]).collect())
}

impl SavitzkyGolay {
    /// Order 3 over a window of about `0.5 s` at sample interval `dt`.
    pub fn for_interval(dt: f64) -> Self {
        let half = ((0.25 / dt).round() as usize).max(3);
        Self {
            order: 3,
            half_window: half,
        }
    }

    /// Weights `w[d][j]` such that the d-th derivative (times dt^d) of the polynomial fitted
    /// to samples at offsets `j - centre` (j in 0..window), evaluated at offset `at`, is
    /// `sum_j w[d][j] y_j`.
    fn weights(&self, centre: usize, at: f64) -> Option<[Vec<f64>; 3]> {
        let m = 2 * self.half_window + 1;
        let p = self.order + 1;
        // Normal matrix of the Vandermonde basis (offset)^k, scaled by half_window for
        // conditioning.
        let s = self.half_window as f64;
        let xs: Vec<f64> = (0..m).map(|j| (j as f64 - centre as f64) / s).collect();
        let mut ata = vec![vec![0.0; p]; p];
        for &x in &xs {
            for r in 0..p {
                for c in 0..p {
                    ata[r][c] += x.powi((r + c) as i32);
                }
            }
        }
        let a = at / s;
        let mut out: [Vec<f64>; 3] = Default::default();
        for (d, w) in out.iter_mut().enumerate() {
            // d-th derivative of sum_k c_k a^k, per unit of x, then per sample: / s^d.
            let mut e = vec![0.0; p];
            for (k, ek) in e.iter_mut().enumerate().skip(d) {
                let falling: f64 = (0..d).map(|i| (k - i) as f64).product();
                *ek = falling * a.powi((k - d) as i32) / s.powi(d as i32);
            }
            // w_j = e^T (A^T A)^{-1} x_j-basis.
            let z = solve(ata.clone(), e)?;
            *w = xs
                .iter()
                .map(|&x| (0..p).map(|k| z[k] * x.powi(k as i32)).sum())
                .collect();
        }
        Some(out)
    }

    /// Smooths `y` sampled every `dt` seconds.
    pub fn smooth(&self, y: &[f64], dt: f64) -> Result<Smoothed, SmoothError> {
        if !(2..=6).contains(&self.order) {
            return Err(SmoothError::Settings(format!(
                "order {} must be 2 to 6 (second derivatives need at least 2)",
                self.order
            )));
        }
        let m = 2 * self.half_window + 1;
        if m < self.order + 2 {
            return Err(SmoothError::Settings(format!(
                "window of {m} samples is too short for order {}",
                self.order
            )));
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(SmoothError::BadInterval(dt));
        }
        if y.len() < m {
            return Err(SmoothError::TooShort {
                samples: y.len(),
                window: m,
            });
        }
        let n = y.len();
        let h = self.half_window;
        let fail = || SmoothError::Settings("singular least-squares fit".into());
        let centre_w = self.weights(h, 0.0).ok_or_else(fail)?;
        let mut out = Smoothed {
            value: vec![0.0; n],
            rate: vec![0.0; n],
            accel: vec![0.0; n],
        };
        let scale = [1.0, 1.0 / dt, 1.0 / (dt * dt)];
        let mut apply = |i: usize, start: usize, w: &[Vec<f64>; 3]| {
            let win = &y[start..start + m];
            let dots: Vec<f64> = w
                .iter()
                .zip(scale)
                .map(|(wd, sc)| sc * wd.iter().zip(win).map(|(a, b)| a * b).sum::<f64>())
                .collect();
            out.value[i] = dots[0];
            out.rate[i] = dots[1];
            out.accel[i] = dots[2];
        };
        for i in h..n - h {
            apply(i, i - h, &centre_w);
        }
        // Ends: the first (last) window, evaluated off-centre.
        for i in 0..h {
            let w = self.weights(h, i as f64 - h as f64).ok_or_else(fail)?;
            apply(i, 0, &w);
            let j = n - 1 - i;
            let w = self.weights(h, h as f64 - i as f64).ok_or_else(fail)?;
            apply(j, n - m, &w);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cubic_passes_exactly_including_the_ends() {
        let dt = 0.01;
        let f = |t: f64| 1.0 - 2.0 * t + 0.5 * t * t + 0.3 * t * t * t;
        let y: Vec<f64> = (0..200).map(|i| f(i as f64 * dt)).collect();
        let sg = SavitzkyGolay {
            order: 3,
            half_window: 10,
        };
        let s = sg.smooth(&y, dt).unwrap();
        for i in [0, 5, 100, 195, 199] {
            let t = i as f64 * dt;
            assert!((s.value[i] - f(t)).abs() < 1e-9, "value at {i}");
            assert!(
                (s.rate[i] - (-2.0 + t + 0.9 * t * t)).abs() < 1e-7,
                "rate at {i}"
            );
            assert!((s.accel[i] - (1.0 + 1.8 * t)).abs() < 1e-5, "accel at {i}");
        }
    }

    #[test]
    fn sine_derivatives_are_recovered() {
        let dt = 0.01;
        let w = 1.0;
        let y: Vec<f64> = (0..2000).map(|i| (w * i as f64 * dt).sin()).collect();
        let s = SavitzkyGolay::for_interval(dt).smooth(&y, dt).unwrap();
        // Interior: the window is centred; the cubic fit over 0.5 s biases the second
        // derivative of a 1 rad/s sine by about 0.5 %. Ends: evaluated off-centre, less exact.
        for i in 0..2000 {
            let t = i as f64 * dt;
            let (tol_rate, tol_accel) = if (25..1975).contains(&i) {
                (1e-4, 5e-3)
            } else {
                (2e-3, 5e-2)
            };
            let e_rate = (s.rate[i] - (w * t).cos()).abs();
            let e_accel = (s.accel[i] + (w * t).sin()).abs();
            assert!(e_rate < tol_rate, "rate at {t}: error {e_rate}");
            assert!(e_accel < tol_accel, "accel at {t}: error {e_accel}");
        }
    }

    #[test]
    fn bad_settings_are_errors() {
        let sg = SavitzkyGolay {
            order: 3,
            half_window: 10,
        };
        assert!(matches!(
            sg.smooth(&[0.0; 5], 0.01),
            Err(SmoothError::TooShort { .. })
        ));
        assert!(matches!(
            sg.smooth(&[0.0; 50], 0.0),
            Err(SmoothError::BadInterval(_))
        ));
        let sg = SavitzkyGolay {
            order: 1,
            half_window: 10,
        };
        assert!(sg.smooth(&[0.0; 50], 0.01).is_err());
    }
}
