//! The sea surface: reproducibility, variance, direction of travel, no repetition.

use harbor::sea::{Discretization, SeaSpec, Spectrum, WaveComponent, WaveField};
use proptest::prelude::*;

fn ss3() -> Spectrum {
    Spectrum::ittc_from_tp(0.88, 7.5).unwrap()
}

#[test]
fn same_seed_same_sea_other_seed_other_sea() {
    let a = WaveField::generate(&SeaSpec::new(ss3(), 90.0, 7)).unwrap();
    let b = WaveField::generate(&SeaSpec::new(ss3(), 90.0, 7)).unwrap();
    let c = WaveField::generate(&SeaSpec::new(ss3(), 90.0, 8)).unwrap();
    assert_eq!(a, b);
    assert_ne!(a.components()[0].phase, c.components()[0].phase);
    for w in a.components() {
        assert!((-std::f64::consts::PI..std::f64::consts::PI).contains(&w.phase));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// The components carry m0 less what the cut leaves out.
    #[test]
    fn components_carry_m0(hs in 0.2f64..8.0, tp in 4.0f64..16.0, n in 20usize..400,
                           equal_energy: bool, seed: u64) {
        let s = Spectrum::ittc_from_tp(hs, tp).unwrap();
        let mut spec = SeaSpec::new(s, 45.0, seed);
        spec.components = n;
        if equal_energy {
            spec.discretization = Discretization::EqualEnergy;
        }
        let f = WaveField::generate(&spec).unwrap();
        let expect = s.moment(0) * (1.0 - spec.cut.0 - spec.cut.1);
        prop_assert!((f.variance() / expect - 1.0).abs() < 2e-3);
        let (lo, hi) = f.band();
        for c in f.components() {
            prop_assert!(c.omega >= lo && c.omega <= hi);
            prop_assert!((c.k - c.omega * c.omega / 9.81).abs() < 1e-12);
        }
    }
}

/// The realized elevation's variance over a long record matches m0.
#[test]
fn realized_variance_matches_m0() {
    let s = ss3();
    for (seed, disc) in [
        (1, Discretization::EqualFrequency),
        (2, Discretization::EqualEnergy),
    ] {
        let mut spec = SeaSpec::new(s, 180.0, seed);
        spec.components = 150;
        spec.discretization = disc;
        let f = WaveField::generate(&spec).unwrap();
        let n = 40_000;
        let dt = 0.5;
        let (mut s1, mut s2) = (0.0, 0.0);
        for i in 0..n {
            let z = f.elevation(3.0, -2.0, i as f64 * dt);
            s1 += z;
            s2 += z * z;
        }
        let var = s2 / n as f64 - (s1 / n as f64).powi(2);
        let m0 = s.moment(0);
        assert!(
            (var / m0 - 1.0).abs() < 0.05,
            "{disc:?}: variance {var} vs m0 {m0}"
        );
    }
}

/// A crest travels in the direction chi at the deep-water celerity g / w (eqs. 1-2).
#[test]
fn crests_travel_in_direction_chi() {
    for chi in [0.0f64, 45.0, 90.0, 180.0, 250.0] {
        let w = 0.8;
        let f = WaveField::from_components(
            chi,
            vec![WaveComponent {
                omega: w,
                k: w * w / 9.81,
                amplitude: 1.0,
                phase: 0.3,
            }],
        )
        .unwrap();
        let c = 9.81 / w;
        let (s, co) = chi.to_radians().sin_cos();
        for dt in [0.7, 2.9] {
            let z0 = f.elevation(1.0, 2.0, 5.0);
            let z1 = f.elevation(1.0 + co * c * dt, 2.0 + s * c * dt, 5.0 + dt);
            assert!((z0 - z1).abs() < 1e-9, "chi {chi}: {z0} vs {z1}");
            // Not so in the opposite direction.
            let z2 = f.elevation(1.0 - co * c * dt, 2.0 - s * c * dt, 5.0 + dt);
            assert!((z0 - z2).abs() > 1e-3, "chi {chi}");
        }
        // At the origin the component is a sin(w t + theta) (the phase reference).
        assert!((f.elevation(0.0, 0.0, 1.5) - (w * 1.5 + 0.3f64).sin()).abs() < 1e-12);
    }
}

/// A grid w_i = w_0 + i dw would repeat after 2 pi / dw; the jittered frequencies do not.
#[test]
fn record_does_not_repeat() {
    let mut spec = SeaSpec::new(ss3(), 90.0, 3);
    spec.components = 100;
    let f = WaveField::generate(&spec).unwrap();
    let (lo, hi) = f.band();
    let period = 2.0 * std::f64::consts::PI / ((hi - lo) / 100.0);
    let (mut num, mut da, mut db) = (0.0, 0.0, 0.0);
    for i in 0..4000 {
        let t = i as f64 * 0.5;
        let (a, b) = (f.elevation(0.0, 0.0, t), f.elevation(0.0, 0.0, t + period));
        num += a * b;
        da += a * a;
        db += b * b;
    }
    let corr = num / (da * db).sqrt();
    assert!(corr.abs() < 0.5, "correlation {corr} one grid period apart");
}

#[test]
fn bad_sea_parameters_are_named() {
    let mut spec = SeaSpec::new(ss3(), 90.0, 1);
    spec.components = 0;
    assert!(
        WaveField::generate(&spec)
            .unwrap_err()
            .to_string()
            .contains("components")
    );
    let mut spec = SeaSpec::new(ss3(), f64::NAN, 1);
    spec.components = 10;
    assert!(
        WaveField::generate(&spec)
            .unwrap_err()
            .to_string()
            .contains("heading")
    );
    let mut spec = SeaSpec::new(ss3(), 90.0, 1);
    spec.cut = (0.7, 0.0);
    assert!(
        WaveField::generate(&spec)
            .unwrap_err()
            .to_string()
            .contains("band")
    );
    let bad = WaveComponent {
        omega: -1.0,
        k: 0.1,
        amplitude: 1.0,
        phase: 0.0,
    };
    assert!(WaveField::from_components(0.0, vec![bad]).is_err());
}
