//! Spectral integrals and statistics of linear models: white noise on an oscillator against
//! the closed form (and why the grid is refined at the poles), a sea-state sigma against a
//! fine direct integration, the Rayleigh most probable maximum, and the conventions end to
//! end against the time domain (a regular wave's steady state and a random sea).

use harbor::linear::grid::{FrequencyGrid, Refine};
use harbor::linear::stats::{Moments, rayleigh_mpm};
use harbor::linear::{
    Channel, GridSpec, LinearModel, ResponseSpec, ShipRao, response, response_rao_at, transfer,
};
use harbor::sea::spectrum::t1_from_tz;
use harbor::sea::{SeaSpec, Spectrum, WaveComponent, WaveField};
use harbor::ship::{Rao6, RaoSource, ShipMotionSource};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use std::f64::consts::PI;

fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

fn sdof(wn: f64, zeta: f64, e: [f64; 3]) -> LinearModel {
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -wn * wn, -2.0 * zeta * wn]);
    let e = [0, 1, 2].map(|k| DMatrix::from_row_slice(2, 1, &[0.0, e[k]]));
    LinearModel::new(
        vec![Channel::new("x", "m", "")],
        vec![Channel::ship_motion(3).unwrap()],
        a,
        e,
    )
    .unwrap()
}

/// Composite Simpson on [a, b] with n (even) intervals.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        s += if i % 2 == 1 { 4.0 } else { 2.0 } * f(a + i as f64 * h);
    }
    s * h / 3.0
}

/// |H|^2 of x'' + 2 zeta wn x' + wn^2 x = s.
fn h2(w: f64, wn: f64, zeta: f64) -> f64 {
    1.0 / ((wn * wn - w * w).powi(2) + (2.0 * zeta * wn * w).powi(2))
}

/// White noise of one-sided density S0 on x'' + 2 zeta wn x' + wn^2 x = s gives
/// sigma^2 = integral_0^inf S0 |H|^2 dw = pi S0 / (4 zeta wn^3). On the default grid (0.05 to
/// 4 rad/s, refined at the poles) the integral over the band matches the closed form less
/// its two tails (integrated apart; they are smooth) to 1e-5, from heavy damping down to
/// zeta = 1e-4 (measured: 1e-6 or better).
#[test]
fn white_noise_oscillator_against_the_closed_form() {
    let (wn, s0) = (1.1, 0.7);
    for zeta in [0.3, 0.05, 0.02, 0.005, 1e-3, 1e-4] {
        let model = sdof(wn, zeta, [1.0, 0.0, 0.0]);
        let grid = FrequencyGrid::new(&GridSpec::default(), &model.poles().unwrap()).unwrap();
        let m = Moments::of(&grid, |_, w| {
            s0 * transfer(&model, w).unwrap()[(0, 0)].norm_sqr()
        });
        let exact = PI * s0 / (4.0 * zeta * wn.powi(3));
        let (lo, hi) = grid.band();
        let below = simpson(|w| s0 * h2(w, wn, zeta), 0.0, lo, 2000);
        // Above the band, w = 1/u: integral_0^{1/hi} S0 |H(1/u)|^2 / u^2 du.
        let above = simpson(
            |u| {
                if u == 0.0 {
                    0.0
                } else {
                    s0 * h2(1.0 / u, wn, zeta) / (u * u)
                }
            },
            0.0,
            1.0 / hi,
            2000,
        );
        let want = exact - below - above;
        let err = m.m0 / want - 1.0;
        assert!(
            err.abs() < 1e-5,
            "zeta {zeta}: m0 {} vs {want} ({err:e})",
            m.m0
        );
        assert!(grid.len() >= 300, "{} points", grid.len());
    }
}

/// Why the refinement: 200 points uniform over 0.2-3 rad/s (steps of 0.014 rad/s) still
/// integrate a 2 % damped resonance at 1.1 rad/s (half-width 0.022 rad/s) to 1e-3, but a
/// 0.2 % one (half-width 0.0022 rad/s, between two points) is off by about a factor of two;
/// the same 200 base points refined at the pole get it to 1e-6.
#[test]
fn a_uniform_grid_misses_a_narrow_resonance() {
    let (wn, s0) = (1.1, 1.0);
    let uniform: Vec<f64> = (0..200).map(|i| 0.2 + 2.8 * i as f64 / 199.0).collect();
    let grid = FrequencyGrid::from_points(uniform).unwrap();
    let mut errors = Vec::new();
    for zeta in [0.02, 0.002] {
        let m = Moments::of(&grid, |_, w| s0 * h2(w, wn, zeta));
        let fine = simpson(|w| s0 * h2(w, wn, zeta), 0.2, 3.0, 2_000_000);
        errors.push(m.m0 / fine - 1.0);
    }
    assert!(
        errors[0].abs() < 1e-3 && errors[1].abs() > 0.5,
        "{errors:?}"
    );
    let refined = FrequencyGrid::new(
        &GridSpec {
            omega_min: 0.2,
            omega_max: 3.0,
            base_points: 200,
            ..GridSpec::default()
        },
        &sdof(wn, 0.002, [1.0, 0.0, 0.0]).poles().unwrap(),
    )
    .unwrap();
    let m = Moments::of(&refined, |_, w| s0 * h2(w, wn, 0.002));
    let fine = simpson(|w| s0 * h2(w, wn, 0.002), 0.2, 3.0, 2_000_000);
    assert!(
        (m.m0 / fine - 1.0).abs() < 1e-6,
        "refined {} vs {fine}",
        m.m0
    );
}

/// A resonance that A does not know (the ship's own, in its RAO) is refined on request:
/// a 0.5 % peak at 0.5 rad/s given in `refine` integrates to 1e-6, and without it the base
/// grid (1.5 % steps, three times the half-width) is off by more than 1e-4.
#[test]
fn refinement_at_a_given_resonance() {
    let (w0, zeta) = (0.5f64, 0.005);
    let f = |w: f64| w0.powi(4) * h2(w, w0, zeta);
    let fine = simpson(f, 0.05, 4.0, 4_000_000);
    let spec = GridSpec {
        refine: vec![Refine {
            omega: w0,
            half_width: zeta * w0,
        }],
        ..GridSpec::default()
    };
    let refined = FrequencyGrid::new(&spec, &[]).unwrap();
    let plain = FrequencyGrid::new(&GridSpec::default(), &[]).unwrap();
    let (a, b) = (refined.integrate(|_, w| f(w)), plain.integrate(|_, w| f(w)));
    assert!((a / fine - 1.0).abs() < 1e-6, "refined {a} vs {fine}");
    assert!((b / fine - 1.0).abs() > 1e-4, "plain {b} vs {fine}");
    assert_eq!(refined.refined_at, vec![w0]);
    assert_eq!((refined.len(), plain.len()), (340, 300));
}

/// The sigma of a lightly damped oscillator (2 % at 1.1 rad/s) in an ITTC sea, from
/// `response`, against a direct Simpson integration of |H|^2 S on 2,000,000 intervals of the
/// same band; the zero-crossing period likewise.
#[test]
fn sea_state_sigma_against_a_fine_integration() {
    let (wn, zeta) = (1.1, 0.02);
    let model = sdof(wn, zeta, [0.0, 0.0, -1.0]);
    let rao = |_w: f64, _b: f64| {
        let mut r = [c(0.0, 0.0); 6];
        r[2] = c(0.6, -0.8); // |RAO| = 1 with a phase
        r
    };
    for tz in [4.0, 7.0, 12.0] {
        let spectrum = Spectrum::ittc(2.0, t1_from_tz(tz)).unwrap();
        let spec = ResponseSpec {
            spectrum,
            headings_deg: vec![180.0],
            duration_s: 10_800.0,
            grid: GridSpec::default(),
        };
        let r = response(&model, &rao, &spec).unwrap();
        let s = &r.headings[0].stats[0];
        let base_h2 = |w: f64| w.powi(4) * h2(w, wn, zeta);
        let (lo, hi) = (r.grid.omega_min, r.grid.omega_max);
        let m0 = simpson(|w| base_h2(w) * spectrum.density(w), lo, hi, 2_000_000);
        let m2 = simpson(
            |w| w * w * base_h2(w) * spectrum.density(w),
            lo,
            hi,
            2_000_000,
        );
        assert!(
            (s.sigma / m0.sqrt() - 1.0).abs() < 1e-5,
            "Tz {tz}: {} vs {}",
            s.sigma,
            m0.sqrt()
        );
        let tz_r = 2.0 * PI * (m0 / m2).sqrt();
        assert!((s.zero_crossing_period.unwrap() / tz_r - 1.0).abs() < 1e-5);
        let n = 10_800.0 / s.zero_crossing_period.unwrap();
        assert_eq!(s.cycles, Some(n));
        assert!((s.most_probable_maximum - s.sigma * (2.0 * n.ln()).sqrt()).abs() < 1e-15);
        assert_eq!(s.significant_amplitude, 2.0 * s.sigma);
        assert!(s.band_edge_ratio.unwrap() < 1e-3, "{s:?}");
    }
}

/// sigma sqrt(2 ln N) is the large-N mode of the largest of N Rayleigh amplitudes: against
/// that mode found numerically (golden section on the density N F^(N-1) f) it is within
/// 1.2 % at N = 100 and 0.6 % at N = 1000, and the chance that the largest stays below it,
/// (1 - 1/N)^N, tends to 1/e.
#[test]
fn rayleigh_most_probable_maximum() {
    for (n, tol) in [(100.0f64, 0.012), (1000.0, 0.006), (10_000.0, 0.0031)] {
        let sigma = 0.37;
        let log_density = |x: f64| {
            let u = x * x / (2.0 * sigma * sigma);
            (n - 1.0) * (-(-u).exp_m1()).ln() + (x / (sigma * sigma)).ln() - u
        };
        let (mut a, mut b) = (0.01 * sigma, 10.0 * sigma);
        for _ in 0..300 {
            let (x1, x2) = (a + (b - a) / 3.0, b - (b - a) / 3.0);
            if log_density(x1) < log_density(x2) {
                a = x1;
            } else {
                b = x2;
            }
        }
        let mode = 0.5 * (a + b);
        let mpm = rayleigh_mpm(sigma, n);
        assert_eq!(mpm, sigma * (2.0 * n.ln()).sqrt());
        assert!(
            (mpm / mode - 1.0).abs() < tol,
            "N {n}: {mpm} vs mode {mode}"
        );
        let below = (1.0 - (-(mpm * mpm) / (2.0 * sigma * sigma)).exp()).powf(n);
        assert!(
            (below - (-1.0f64).exp()).abs() < 0.2 / n.sqrt(),
            "N {n}: {below}"
        );
    }
}

/// A ship with analytic RAOs that have phases and depend on heading (not a real vessel).
struct TestShip;

impl RaoSource for TestShip {
    fn rao(&self, w: f64, b: f64) -> Rao6 {
        let b = b.to_radians();
        Rao6 {
            heave: c(0.8, 0.3) * (-0.5 * w).exp() * (1.0 + 0.3 * b.cos()),
            roll: c(0.05, -0.08) * w * b.sin(),
            pitch: c(-0.04, 0.07) * w * b.cos(),
            ..Rao6::ZERO
        }
    }
    fn name(&self) -> String {
        "test ship".into()
    }
}

/// The six-mode RAO of a three-mode source: heave, roll, pitch in modes 3, 4, 5.
fn six<'a>(s: &'a (impl RaoSource + Sync)) -> impl ShipRao + 'a {
    move |w: f64, b: f64| {
        let r = s.rao(w, b);
        [
            c(0.0, 0.0),
            c(0.0, 0.0),
            r.heave,
            r.roll,
            r.pitch,
            c(0.0, 0.0),
        ]
    }
}

/// Two coupled coordinates driven by heave (through s''), roll (s) and pitch (s'): every
/// input matrix and every motion matters, with phases.
fn coupled() -> LinearModel {
    let k = [[1.2, -0.3], [-0.3, 0.8]];
    let cc = [[0.15, 0.02], [0.02, 0.1]];
    let mut a = DMatrix::zeros(4, 4);
    a[(0, 2)] = 1.0;
    a[(1, 3)] = 1.0;
    for i in 0..2 {
        for j in 0..2 {
            a[(2 + i, j)] = -k[i][j];
            a[(2 + i, 2 + j)] = -cc[i][j];
        }
    }
    // Motions in the model's own order: pitch, heave, roll.
    let mut e0 = DMatrix::zeros(4, 3);
    let mut e1 = DMatrix::zeros(4, 3);
    let mut e2 = DMatrix::zeros(4, 3);
    e2[(2, 1)] = -1.0; // heave acceleration on q1
    e0[(3, 2)] = 9.81; // roll angle on q2 (gravity)
    e1[(2, 0)] = 2.0; // pitch rate on q1
    e2[(3, 0)] = -0.5; // pitch acceleration on q2
    LinearModel::new(
        vec![Channel::new("q1", "m", ""), Channel::new("q2", "rad", "")],
        vec![
            Channel::ship_motion(5).unwrap(),
            Channel::ship_motion(3).unwrap(),
            Channel::ship_motion(4).unwrap(),
        ],
        a,
        [e0, e1, e2],
    )
    .unwrap()
}

/// x' = A x + E0 s + E1 s' + E2 s'' by RK4 with the ship motion of `src` on the half-step
/// grid; calls `visit(t, x)` after every step.
fn simulate(
    model: &LinearModel,
    src: &ShipMotionSource,
    dt: f64,
    steps: usize,
    mut visit: impl FnMut(f64, &DVector<f64>),
) {
    let order = [4usize, 2, 3]; // pitch, heave, roll as indices of (.., heave, roll, pitch)
    let mut stepper = src.stepper(0.0, 0.5 * dt);
    let input = |s: &harbor::ship::MotionSample| {
        let modes = [[0.0; 3], [0.0; 3], s.heave, s.roll, s.pitch, [0.0; 3]];
        let mut u = DVector::zeros(4);
        for (j, &mode) in order.iter().enumerate() {
            for (e, v) in model.e.iter().zip(modes[mode]) {
                u += e.column(j) * v;
            }
        }
        u
    };
    let f = |x: &DVector<f64>, u: &DVector<f64>| &model.a * x + u;
    let mut x = DVector::zeros(4);
    let mut u0 = input(&stepper.next_sample());
    for k in 0..steps {
        let um = input(&stepper.next_sample());
        let u1 = input(&stepper.next_sample());
        let k1 = f(&x, &u0);
        let k2 = f(&(&x + &k1 * (0.5 * dt)), &um);
        let k3 = f(&(&x + &k2 * (0.5 * dt)), &um);
        let k4 = f(&(&x + &k3 * dt), &u1);
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
        u0 = u1;
        visit((k + 1) as f64 * dt, &x);
    }
}

/// One regular wave: after the transient the time-domain state is Re{R A e^{i w t}} with
/// R = sum_k H_k RAO_k and A = zeta_a e^{i (theta - pi/2)} for the elevation
/// zeta_a sin(w t + theta) of the sea module. A sign, a conjugate, a swapped motion column
/// or a wrong derivative order in E shows here.
#[test]
fn regular_wave_steady_state_matches_the_response_rao() {
    let model = coupled();
    let ship = TestShip;
    for (heading, w, theta) in [(45.0, 0.8, 0.3), (130.0, 1.3, -2.0), (250.0, 0.5, 1.0)] {
        let waves = WaveField::from_components(
            heading,
            vec![WaveComponent {
                omega: w,
                k: w * w / 9.81,
                amplitude: 0.7,
                phase: theta,
            }],
        )
        .unwrap();
        let src = ShipMotionSource::new(&waves, &ship);
        let amp = c(0.0, theta - PI / 2.0).exp() * 0.7;
        let x_exact: Vec<Complex64> = response_rao_at(&model, &six(&ship), w, heading)
            .unwrap()
            .into_iter()
            .map(|r| r * amp)
            .collect();
        // The library's combination against the sum written out here.
        let h = transfer(&model, w).unwrap();
        let r6 = six(&ship).rao6(w, heading);
        let modes = model.ship_modes().unwrap();
        for (j, x) in x_exact.iter().enumerate() {
            let by_hand: Complex64 =
                (0..3).map(|k| h[(j, k)] * r6[modes[k]]).sum::<Complex64>() * amp;
            assert!((x - by_hand).norm() <= 1e-12 * by_hand.norm());
        }
        let mut worst = 0.0f64;
        let dt = 0.005;
        simulate(&model, &src, dt, 120_000, |t, x| {
            if t > 500.0 {
                for j in 0..4 {
                    let e = (x_exact[j] * c(0.0, w * t).exp()).re;
                    worst = worst.max((x[j] - e).abs() / x_exact[j].norm());
                }
            }
        });
        assert!(
            worst < 1e-6,
            "heading {heading}, w {w}: relative error {worst:e}"
        );
    }
}

/// A random sea (ITTC, 400 components, 3 h): the time-domain sigma of every state agrees with
/// the variance of the realized components, sum a_i^2 |R(w_i)|^2 / 2, to 2 % (the beating of
/// neighbouring components over a finite record; measured 0.5-0.8 %), and that with the
/// spectral sigma of `response` to 1 % (the 400-component discretization; measured 0.2 %).
#[test]
fn random_sea_sigma_agrees_with_the_time_domain() {
    let model = coupled();
    let ship = TestShip;
    let spectrum = Spectrum::ittc(1.5, 6.5).unwrap();
    let heading = 60.0;
    let mut sea = SeaSpec::new(spectrum, heading, 7);
    sea.components = 400;
    let waves = WaveField::generate(&sea).unwrap();
    let src = ShipMotionSource::new(&waves, &ship);
    let modes = model.ship_modes().unwrap();
    let mut realized = [0.0; 4];
    for comp in waves.components() {
        let h = transfer(&model, comp.omega).unwrap();
        let r6 = six(&ship).rao6(comp.omega, heading);
        for (j, v) in realized.iter_mut().enumerate() {
            let r: Complex64 = (0..3).map(|k| h[(j, k)] * r6[modes[k]]).sum();
            *v += 0.5 * comp.amplitude * comp.amplitude * r.norm_sqr();
        }
    }
    let (dt, spin_up, duration) = (0.05, 300.0, 10_800.0);
    let mut sum = [0.0; 4];
    let mut sum2 = [0.0; 4];
    let mut count = 0.0;
    simulate(
        &model,
        &src,
        dt,
        ((spin_up + duration) / dt) as usize,
        |t, x| {
            if t > spin_up {
                for j in 0..4 {
                    sum[j] += x[j];
                    sum2[j] += x[j] * x[j];
                }
                count += 1.0;
            }
        },
    );
    let spec = ResponseSpec {
        spectrum,
        headings_deg: vec![heading],
        duration_s: 10_800.0,
        grid: GridSpec::default(),
    };
    let r = response(&model, &six(&ship), &spec).unwrap();
    for j in 0..4 {
        let var = sum2[j] / count - (sum[j] / count).powi(2);
        let td = var.sqrt();
        let re = realized[j].sqrt();
        let sp = r.headings[0].stats[j].sigma;
        assert!(
            (td / re - 1.0).abs() < 0.02,
            "state {j}: time domain {td} vs realized {re}"
        );
        assert!(
            (re / sp - 1.0).abs() < 0.01,
            "state {j}: realized {re} vs spectral {sp}"
        );
    }
}
