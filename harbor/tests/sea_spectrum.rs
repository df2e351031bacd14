//! The wave spectra: significant height, periods and bad parameters.

use harbor::sea::Spectrum;
use harbor::sea::spectrum::{t1_from_tp, tp_from_t1, tz_from_tp};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// 4 sqrt(m0) = H for eq. (3), and m0 agrees with the closed form A / (4 B).
    #[test]
    fn ittc_significant_height(hs in 0.1f64..15.0, t1 in 2.0f64..20.0) {
        let s = Spectrum::ittc(hs, t1).unwrap();
        let m0 = s.moment(0);
        let exact = 173.0 * hs * hs / (4.0 * 691.0);
        prop_assert!((m0 / exact - 1.0).abs() < 1e-6, "m0 {m0} vs {exact}");
        prop_assert!((4.0 * m0.sqrt() / hs - 1.0).abs() < 1e-3);
    }

    /// The ITTC constants make T = T1 = 2 pi m0 / m1, Tp = T1 / 0.772 and Tz = 0.710 Tp.
    #[test]
    fn ittc_periods(hs in 0.1f64..15.0, t1 in 2.0f64..20.0) {
        let s = Spectrum::ittc(hs, t1).unwrap();
        prop_assert!((s.mean_period() / t1 - 1.0).abs() < 2e-3, "T1 {}", s.mean_period());
        let tp = 2.0 * std::f64::consts::PI / s.peak_frequency();
        prop_assert!((tp / tp_from_t1(t1) - 1.0).abs() < 2e-3, "Tp {tp}");
        prop_assert!((s.zero_crossing_period() / tz_from_tp(tp) - 1.0).abs() < 5e-3);
    }

    /// JONSWAP is scaled to 4 sqrt(m0) = Hs and peaks at 2 pi / Tp.
    #[test]
    fn jonswap_height_and_peak(hs in 0.1f64..15.0, tp in 3.0f64..20.0, gamma in 1.0f64..7.0) {
        let s = Spectrum::jonswap(hs, tp, gamma).unwrap();
        prop_assert!((4.0 * s.moment(0).sqrt() / hs - 1.0).abs() < 1e-6);
        let wp = 2.0 * std::f64::consts::PI / tp;
        let peak = s.density(wp);
        for f in [0.97, 1.03] {
            prop_assert!(s.density(wp * f) < peak);
        }
    }
}

/// gamma = 1 is the Pierson-Moskowitz spectrum of the same peak period (the ITTC form with
/// the T1 whose peak, (4 B / 5)^(1/4), is exactly 2 pi / Tp; 0.772 is that ratio rounded).
#[test]
fn jonswap_gamma_one_is_pierson_moskowitz() {
    let j = Spectrum::jonswap(2.0, 9.0, 1.0).unwrap();
    let wp = 2.0 * std::f64::consts::PI / 9.0;
    let t1 = (4.0 * 691.0 / 5.0f64).powf(0.25) / wp;
    assert!((t1 / t1_from_tp(9.0) - 1.0).abs() < 1e-3);
    let p = Spectrum::ittc(2.0, t1).unwrap();
    for i in 1..60 {
        let w = 0.1 * i as f64;
        let (a, b) = (j.density(w), p.density(w));
        assert!((a - b).abs() <= 0.005 * b.max(1e-6), "w {w}: {a} vs {b}");
    }
}

#[test]
fn bad_parameters_are_named() {
    for (hs, t1) in [
        (0.0, 5.0),
        (-1.0, 5.0),
        (f64::NAN, 5.0),
        (1.0, 0.0),
        (1.0, f64::INFINITY),
    ] {
        let e = Spectrum::ittc(hs, t1).unwrap_err().to_string();
        assert!(e.contains("Hs") || e.contains("T1"), "{e}");
    }
    let e = Spectrum::jonswap(1.0, 8.0, 0.5).unwrap_err().to_string();
    assert!(e.contains("gamma"), "{e}");
}
