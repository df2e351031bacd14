//! Accuracy of the emitted sine-and-cosine kernel against `f64::sin` and `f64::cos`.
//!
//! Run with `--nocapture` to see the largest error of each range.

use derive::{Lanes, sin_cos, sin_cos_n, sin_cos_tokens};
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};

/// Largest error allowed against std, in units in the last place.
const MAX_ULPS: u64 = 1;
/// The reduction bound of the kernel: at and above it the result is std's own.
const BOUND: f64 = 1.0e5;

/// Distance in ulps between two finite doubles (consecutive doubles are 1 apart; +0 and -0
/// are 0 apart).
fn ulps(a: f64, b: f64) -> u64 {
    fn key(x: f64) -> i128 {
        let b = x.to_bits() as i64;
        i128::from(if b < 0 { i64::MIN - b } else { b })
    }
    (key(a) - key(b)).unsigned_abs() as u64
}

/// The largest errors of sin and cos over some points, and where they occur.
#[derive(Default)]
struct Worst {
    sin: (u64, f64),
    cos: (u64, f64),
    points: usize,
    rounded_alike: usize,
}

impl Worst {
    fn add(&mut self, x: f64) {
        let (s, c) = sin_cos(x);
        let (es, ec) = (ulps(s, x.sin()), ulps(c, x.cos()));
        if es > self.sin.0 {
            self.sin = (es, x);
        }
        if ec > self.cos.0 {
            self.cos = (ec, x);
        }
        self.points += 1;
        self.rounded_alike += usize::from(es == 0) + usize::from(ec == 0);
    }

    fn check(&self, range: &str) {
        eprintln!(
            "{range}: {} points, max error sin {} ulp (x = {:e}), cos {} ulp (x = {:e}), \
             {:.2}% equal to std",
            self.points,
            self.sin.0,
            self.sin.1,
            self.cos.0,
            self.cos.1,
            50.0 * self.rounded_alike as f64 / self.points as f64
        );
        assert!(
            self.sin.0 <= MAX_ULPS && self.cos.0 <= MAX_ULPS,
            "{range}: sin {} ulp at {:e}, cos {} ulp at {:e}",
            self.sin.0,
            self.sin.1,
            self.cos.0,
            self.cos.1
        );
    }
}

/// SplitMix64, for reproducible points without a dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi).
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next() >> 11) as f64 / (1u64 << 53) as f64)
    }

    /// Log-uniform magnitude in [2^lo, 2^hi) with a random sign.
    fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let m = self.uniform(lo, hi).exp2();
        if self.next() & 1 == 0 { m } else { -m }
    }
}

fn random_range(seed: u64, n: usize, lo: f64, hi: f64, range: &str) {
    let mut rng = Rng(seed);
    let mut w = Worst::default();
    for _ in 0..n {
        w.add(rng.uniform(lo, hi));
    }
    w.check(range);
}

#[test]
fn random_in_minus_pi_to_pi() {
    random_range(1, 300_000, -PI, PI, "[-pi, pi]");
}

#[test]
fn random_in_minus_10_to_10() {
    random_range(2, 200_000, -10.0, 10.0, "[-10, 10]");
}

#[test]
fn random_up_to_the_bound() {
    random_range(3, 100_000, -BOUND, BOUND, "[-1e5, 1e5]");
    let mut rng = Rng(4);
    let mut w = Worst::default();
    for _ in 0..100_000 {
        w.add(rng.log_uniform(-30.0, BOUND.log2()));
    }
    w.check("log-uniform 2^-30 .. 1e5");
}

#[test]
fn dense_grid_over_a_period() {
    // Every 2^-16 over [-2 pi, 2 pi]: all quadrants and octant edges, with r = +-pi/4.
    let mut w = Worst::default();
    let step = 2f64.powi(-16);
    let n = (2.0 * PI / step) as i64;
    for i in -n..=n {
        w.add(i as f64 * step);
    }
    for k in -8..=8 {
        let edge = k as f64 * std::f64::consts::FRAC_PI_4;
        let mut x = edge;
        for _ in 0..64 {
            w.add(x);
            x = f64::from_bits(x.to_bits() + 1);
        }
    }
    w.check("grid over [-2 pi, 2 pi] and around k pi/4");
}

/// Doubles next to k pi/2, where the reduction cancels most bits: for every k below the
/// bound, the double nearest (within a few ulps) and three on each side.
#[test]
fn near_multiples_of_pi_over_2() {
    let mut w = Worst::default();
    let kmax = (BOUND / FRAC_PI_2) as i64;
    for k in 1..=kmax {
        let x0 = k as f64 * FRAC_PI_2;
        let b = x0.to_bits();
        for d in -3i64..=3 {
            let x = f64::from_bits(b.wrapping_add_signed(d));
            if x < BOUND {
                w.add(x);
                w.add(-x);
            }
        }
    }
    w.check("next to k pi/2, k < 63662");
}

/// The doubles closest to a multiple of pi/2 in each binade below the bound (found with
/// exact arithmetic over every k): |x - k pi/2| down to 2^-60.5.
#[test]
fn worst_cases_of_the_reduction() {
    const HARDEST: [f64; 17] = [
        FRAC_PI_2,
        PI,
        4.71238898038469,
        9.42477796076938,
        29.845130209103036,
        45.553093477052,
        91.106186954104,
        182.212373908208,
        364.424747816416,
        728.849495632832,
        1457.698991265664,
        2915.397982531328,
        5830.795965062656,
        11661.591930125313,
        22743.560015663308,
        46066.74387591393,
        91553.86390724055,
    ];
    let mut w = Worst::default();
    for x in HARDEST {
        for d in -2i64..=2 {
            let y = f64::from_bits(x.to_bits().wrapping_add_signed(d));
            w.add(y);
            w.add(-y);
        }
    }
    w.check("hardest reductions");
    // At x = 45.553093477052 (k = 29), cos is about 2^-60.5: all its bits come from the
    // tail of the reduction.
    let (_, c) = sin_cos(45.553093477052);
    assert!(c.abs() < 1e-18 && c.abs() > 1e-19, "cos = {c:e}");
    assert!(ulps(c, 45.553093477052f64.cos()) <= MAX_ULPS);
}

#[test]
fn tiny_arguments() {
    let mut w = Worst::default();
    let mut rng = Rng(5);
    for _ in 0..50_000 {
        w.add(rng.log_uniform(-1074.0, -10.0));
    }
    for x in [
        f64::MIN_POSITIVE,
        5e-324,
        1e-310,
        2f64.powi(-26),
        2f64.powi(-27),
    ] {
        w.add(x);
        w.add(-x);
    }
    w.check("tiny |x| (2^-1074 .. 2^-10)");
    for x in [0.0, -0.0, 5e-324, -5e-324, 1e-200, -1e-200] {
        let (s, c) = sin_cos(x);
        assert_eq!(s.to_bits(), x.to_bits(), "sin({x:e}) = {s:e}");
        assert_eq!(c, 1.0);
    }
}

/// At and beyond the bound the result is `f64::sin_cos`, bit for bit.
#[test]
fn beyond_the_bound_is_std() {
    let below = f64::from_bits(BOUND.to_bits() - 1);
    let (s, c) = sin_cos(below);
    assert!(ulps(s, below.sin()) <= MAX_ULPS && ulps(c, below.cos()) <= MAX_ULPS);
    let mut rng = Rng(6);
    let mut xs: Vec<f64> = (0..20_000)
        .map(|_| rng.log_uniform(BOUND.log2(), 1023.9))
        .collect();
    xs.extend([BOUND, -BOUND, f64::MAX, f64::MIN, 1e22, 2f64.powi(60)]);
    for x in xs {
        if x.abs() < BOUND {
            continue;
        }
        let (s, c) = sin_cos(x);
        let (es, ec) = x.sin_cos();
        assert_eq!(
            (s.to_bits(), c.to_bits()),
            (es.to_bits(), ec.to_bits()),
            "x = {x:e}"
        );
    }
}

#[test]
fn nan_and_infinities_give_nan() {
    for x in [
        f64::NAN,
        -f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::from_bits(0x7ff0_0000_0000_0001),
    ] {
        let (s, c) = sin_cos(x);
        assert!(s.is_nan() && c.is_nan(), "sin_cos({x}) = ({s}, {c})");
        let (s4, c4) = sin_cos_n([0.5, x, 1e6, x]);
        assert!(s4[1].is_nan() && c4[1].is_nan() && s4[3].is_nan() && c4[3].is_nan());
        assert_eq!((s4[0], c4[0]), sin_cos(0.5));
        assert_eq!((s4[2], c4[2]), 1e6f64.sin_cos());
    }
}

#[test]
fn identities_hold() {
    let mut rng = Rng(7);
    let eps = f64::EPSILON;
    for _ in 0..100_000 {
        let x = rng.uniform(-1000.0, 1000.0);
        let (s, c) = sin_cos(x);
        let one = s.mul_add(s, c * c);
        assert!(
            (one - 1.0).abs() <= 2.0 * eps,
            "x = {x:e}: s^2 + c^2 - 1 = {:e}",
            one - 1.0
        );
        assert!(s.abs() <= 1.0 && c.abs() <= 1.0);
    }
}

#[test]
fn sine_is_odd_and_cosine_even_exactly() {
    let mut rng = Rng(8);
    for _ in 0..100_000 {
        let x = rng.log_uniform(-40.0, 17.0);
        let (s, c) = sin_cos(x);
        let (sm, cm) = sin_cos(-x);
        assert_eq!(sm.to_bits(), (-s).to_bits(), "sin(-{x:e})");
        assert_eq!(cm.to_bits(), c.to_bits(), "cos(-{x:e})");
    }
}

/// Each lane of the many-angle form is the scalar form, in and out of range.
#[test]
fn lanes_match_the_scalar_form() {
    fn check<const N: usize>(rng: &mut Rng) {
        let pool = [
            f64::NAN,
            f64::INFINITY,
            -1e7,
            1e5,
            -0.0,
            0.0,
            5e-324,
            45.553093477052,
        ];
        for _ in 0..2_000 {
            let x: [f64; N] = std::array::from_fn(|_| {
                if rng.next().is_multiple_of(8) {
                    pool[(rng.next() % pool.len() as u64) as usize]
                } else {
                    rng.uniform(-20.0, 20.0)
                }
            });
            let (s, c) = sin_cos_n(x);
            for i in 0..N {
                let (es, ec) = sin_cos(x[i]);
                assert_eq!(s[i].to_bits(), es.to_bits(), "sin lane {i} of {x:?}");
                assert_eq!(c[i].to_bits(), ec.to_bits(), "cos lane {i} of {x:?}");
            }
        }
    }
    let mut rng = Rng(9);
    check::<1>(&mut rng);
    check::<2>(&mut rng);
    check::<3>(&mut rng);
    check::<4>(&mut rng);
    check::<5>(&mut rng);
    check::<8>(&mut rng);
    assert_eq!(sin_cos_n::<0>([]), ([], []));
}

/// The AVX2 lanes (four at a time, then two, then one) give each lane the bits of the
/// scalar form, like the baseline lanes: a generated function's results do not depend on
/// the CPU it runs on.
#[cfg(target_arch = "x86_64")]
#[test]
fn avx2_lanes_match_the_scalar_form() {
    let Some(avx2) = derive::Avx2::detect() else {
        eprintln!(
            "NOTE: this CPU has no AVX2 (or HARBOR_EOM_BASELINE is set): the AVX2 lanes are \
             not checked here"
        );
        return;
    };
    fn check<const N: usize>(lanes: derive::Avx2, rng: &mut Rng) {
        let pool = [
            f64::NAN,
            f64::NEG_INFINITY,
            1e5,
            -1e7,
            -0.0,
            0.0,
            5e-324,
            -45.553093477052,
        ];
        for _ in 0..2_000 {
            let x: [f64; N] = std::array::from_fn(|_| {
                if rng.next().is_multiple_of(8) {
                    pool[(rng.next() % pool.len() as u64) as usize]
                } else {
                    rng.uniform(-2000.0, 2000.0)
                }
            });
            let (s, c) = lanes.sin_cos_n(x);
            for i in 0..N {
                let (es, ec) = sin_cos(x[i]);
                assert_eq!(s[i].to_bits(), es.to_bits(), "sin lane {i} of {x:?}");
                assert_eq!(c[i].to_bits(), ec.to_bits(), "cos lane {i} of {x:?}");
            }
        }
    }
    let mut rng = Rng(10);
    check::<1>(avx2, &mut rng);
    check::<2>(avx2, &mut rng);
    check::<3>(avx2, &mut rng);
    check::<4>(avx2, &mut rng);
    check::<5>(avx2, &mut rng);
    check::<7>(avx2, &mut rng);
    check::<8>(avx2, &mut rng);
    check::<26>(avx2, &mut rng);
    assert_eq!(avx2.sin_cos_n::<0>([]), ([], []));
}

/// The emitted tokens are the kernel's items and parse as a file.
#[test]
fn tokens_are_the_items() {
    let file: syn::File = syn::parse2(sin_cos_tokens()).expect("the kernel parses");
    let names: Vec<String> = file
        .items
        .iter()
        .filter_map(|i| match i {
            syn::Item::Fn(f) => Some(f.sig.ident.to_string()),
            syn::Item::Const(c) => Some(c.ident.to_string()),
            _ => None,
        })
        .collect();
    for n in ["sin_cos", "sin_cos_n", "sin_cos_reduced", "SIN_COS_PIO2_1"] {
        assert!(names.iter().any(|m| m == n), "{n} missing from {names:?}");
    }
    assert!(!names.iter().any(|m| m == "sin_cos_tokens"));
    let text = prettyplease::unparse(&file);
    assert!(
        text.contains("pub fn sin_cos(x: f64) -> (f64, f64)"),
        "{text}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4096))]

    #[test]
    fn within_one_ulp_below_the_bound(x in -BOUND..BOUND) {
        let (s, c) = sin_cos(x);
        prop_assert!(ulps(s, x.sin()) <= MAX_ULPS, "sin({x:e}) = {s:e}, std {:e}", x.sin());
        prop_assert!(ulps(c, x.cos()) <= MAX_ULPS, "cos({x:e}) = {c:e}, std {:e}", x.cos());
    }

    #[test]
    fn any_double(bits in any::<u64>()) {
        let x = f64::from_bits(bits);
        let (s, c) = sin_cos(x);
        let (es, ec) = x.sin_cos();
        if x.is_nan() || x.is_infinite() {
            prop_assert!(s.is_nan() && c.is_nan());
        } else if x.abs() < BOUND {
            prop_assert!(ulps(s, es) <= MAX_ULPS && ulps(c, ec) <= MAX_ULPS, "x = {x:e}");
        } else {
            prop_assert_eq!((s.to_bits(), c.to_bits()), (es.to_bits(), ec.to_bits()));
        }
    }

    #[test]
    fn four_angles_at_once(
        theta in -1.6f64..1.6, delta in -1.6f64..1.6, phi in -0.2f64..0.2, psi in -0.2f64..0.2,
    ) {
        let x = [theta, delta, phi, psi];
        let (s, c) = sin_cos_n(x);
        for i in 0..4 {
            prop_assert!(ulps(s[i], x[i].sin()) <= MAX_ULPS && ulps(c[i], x[i].cos()) <= MAX_ULPS);
        }
    }
}
