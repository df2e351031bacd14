//! Transfer functions of linear models against closed forms and a direct complex solve, the
//! poles of A (zero, damped, undamped, unstable) and the model's checks.

use harbor::linear::{
    Channel, GridSpec, LinearError, LinearModel, PoleKind, ResponseSpec, response, transfer,
};
use harbor::sea::Spectrum;
use nalgebra::{DMatrix, Matrix2};
use num_complex::Complex64;
use proptest::prelude::*;

fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

/// x'' + 2 zeta wn x' + wn^2 x = e0 s + e1 s' + e2 s'', s the heave.
fn sdof(wn: f64, zeta: f64, e: [f64; 3]) -> LinearModel {
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -wn * wn, -2.0 * zeta * wn]);
    let e = [0, 1, 2].map(|k| DMatrix::from_row_slice(2, 1, &[0.0, e[k]]));
    LinearModel::new(
        vec![Channel::new("x", "m", "relative displacement")],
        vec![Channel::ship_motion(3).unwrap()],
        a,
        e,
    )
    .unwrap()
}

fn rel(a: Complex64, b: Complex64) -> f64 {
    (a - b).norm() / b.norm().max(1e-300)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// A damped oscillator driven by base acceleration, x'' + 2 zeta wn x' + wn^2 x = -s''
    /// (x relative to the base): H = w^2 / (wn^2 - w^2 + 2 i zeta wn w), and the rate row is
    /// i w H.
    #[test]
    fn base_acceleration_oscillator(wn in 0.3f64..3.0, zeta in 0.005f64..0.7, w in 0.02f64..6.0) {
        let h = transfer(&sdof(wn, zeta, [0.0, 0.0, -1.0]), w).unwrap();
        let exact = c(w * w, 0.0) / c(wn * wn - w * w, 2.0 * zeta * wn * w);
        prop_assert!(rel(h[(0, 0)], exact) < 1e-11, "{} vs {}", h[(0, 0)], exact);
        prop_assert!(rel(h[(1, 0)], c(0.0, w) * exact) < 1e-11);
        // |H| of the textbook: r^2 / sqrt((1 - r^2)^2 + (2 zeta r)^2), r = w / wn.
        let r = w / wn;
        let mag = r * r / ((1.0 - r * r).powi(2) + (2.0 * zeta * r).powi(2)).sqrt();
        prop_assert!((h[(0, 0)].norm() / mag - 1.0).abs() < 1e-11);
    }

    /// E0, E1 and E2 enter as E0 + i w E1 - w^2 E2: a force e0 s + e1 s' + e2 s'' on the
    /// oscillator gives H = (e0 + i w e1 - w^2 e2) / (wn^2 - w^2 + 2 i zeta wn w).
    #[test]
    fn all_three_input_matrices(wn in 0.3f64..3.0, zeta in 0.01f64..0.5, w in 0.05f64..5.0,
                                e0 in -3.0f64..3.0, e1 in -3.0f64..3.0, e2 in -3.0f64..3.0) {
        let h = transfer(&sdof(wn, zeta, [e0, e1, e2]), w).unwrap();
        let exact = c(e0 - w * w * e2, w * e1) / c(wn * wn - w * w, 2.0 * zeta * wn * w);
        prop_assert!((h[(0, 0)] - exact).norm() < 1e-11 * (1.0 + exact.norm()));
    }

    /// Two degrees of freedom, M q'' + C q' + K q = F0 s + F1 s' + F2 s'' with three motions,
    /// written as x' = A x + E s: H_q agrees with (-w^2 M + i w C + K)^{-1} (F0 + i w F1 -
    /// w^2 F2), solved independently by Cramer's rule.
    #[test]
    fn two_dof_against_a_direct_solve(
        m in prop::array::uniform4(-1.0f64..1.0),
        cc in prop::array::uniform4(-0.3f64..0.3),
        k in prop::array::uniform4(-1.0f64..1.0),
        f in prop::array::uniform::<_, 18>(-2.0f64..2.0),
        w in 0.05f64..4.0,
    ) {
        // Symmetric positive definite M, C, K from random factors.
        let spd = |v: [f64; 4], d: f64| {
            let l = Matrix2::new(v[0], 0.0, v[1], v[2]);
            l * l.transpose() + Matrix2::identity() * (d + v[3].abs())
        };
        let (mm, cm, km) = (spd(m, 1.0), spd(cc, 0.05), spd(k, 0.5));
        let fk = |i: usize| nalgebra::Matrix2x3::from_row_slice(&f[6 * i..6 * i + 6]);
        let minv = mm.try_inverse().unwrap();
        let mut a = DMatrix::zeros(4, 4);
        a[(0, 2)] = 1.0;
        a[(1, 3)] = 1.0;
        let (mk, mc) = (-minv * km, -minv * cm);
        for i in 0..2 {
            for j in 0..2 {
                a[(2 + i, j)] = mk[(i, j)];
                a[(2 + i, 2 + j)] = mc[(i, j)];
            }
        }
        let e = [0, 1, 2].map(|q| {
            let g = minv * fk(q);
            DMatrix::from_fn(4, 3, |i, j| if i < 2 { 0.0 } else { g[(i - 2, j)] })
        });
        let motions = vec![
            Channel::ship_motion(3).unwrap(),
            Channel::ship_motion(4).unwrap(),
            Channel::ship_motion(5).unwrap(),
        ];
        let model = LinearModel::new(
            vec![Channel::new("q1", "m", ""), Channel::new("q2", "rad", "")],
            motions, a, e,
        ).unwrap();
        let h = transfer(&model, w).unwrap();
        // Oracle: Z = -w^2 M + i w C + K, its inverse by Cramer's rule.
        let z = |i: usize, j: usize| c(km[(i, j)] - w * w * mm[(i, j)], w * cm[(i, j)]);
        let det = z(0, 0) * z(1, 1) - z(0, 1) * z(1, 0);
        let zinv = [[z(1, 1) / det, -z(0, 1) / det], [-z(1, 0) / det, z(0, 0) / det]];
        for col in 0..3 {
            let rhs = |i: usize| c(fk(0)[(i, col)] - w * w * fk(2)[(i, col)], w * fk(1)[(i, col)]);
            for row in 0..2 {
                let q = zinv[row][0] * rhs(0) + zinv[row][1] * rhs(1);
                let scale = 1.0 + q.norm();
                prop_assert!((h[(row, col)] - q).norm() < 1e-10 * scale,
                    "H[{row},{col}] {} vs {}", h[(row, col)], q);
                prop_assert!((h[(2 + row, col)] - c(0.0, w) * q).norm() < 1e-10 * scale * (1.0 + w));
            }
        }
    }
}

/// The poles of a damped oscillator: -zeta wn +- i wn sqrt(1 - zeta^2), with their natural
/// frequency and damping ratio.
#[test]
fn poles_of_a_damped_oscillator() {
    let (wn, zeta) = (1.1, 0.02);
    let p = sdof(wn, zeta, [1.0, 0.0, 0.0]).poles().unwrap();
    assert_eq!(p.len(), 2);
    for (pole, sign) in p.iter().zip([-1.0, 1.0]) {
        assert_eq!(pole.kind, PoleKind::Damped);
        assert!((pole.re + zeta * wn).abs() < 1e-12);
        assert!((pole.im - sign * wn * (1.0 - zeta * zeta).sqrt()).abs() < 1e-12);
        assert!((pole.natural_frequency - wn).abs() < 1e-12);
        assert!((pole.damping_ratio - zeta).abs() < 1e-12);
    }
}

/// A free trolley, y'' = -s'' (a double integrator, a double pole at zero): the relative
/// displacement is exactly minus the base motion at every w > 0 (H = -1), both poles are
/// classed as zero, the analysis runs, and a grid that reaches w = 0 is refused.
#[test]
fn double_integrator_has_a_finite_response_away_from_zero() {
    let model = sdof(0.0, 0.0, [0.0, 0.0, -1.0]);
    let p = model.poles().unwrap();
    assert!(p.iter().all(|p| p.kind == PoleKind::Zero), "{p:?}");
    for w in [1e-3, 0.05, 0.7, 3.0, 40.0] {
        let h = transfer(&model, w).unwrap();
        assert!(rel(h[(0, 0)], c(-1.0, 0.0)) < 1e-12, "w {w}: {}", h[(0, 0)]);
        assert!(rel(h[(1, 0)], c(0.0, -w)) < 1e-12);
    }
    let rao = |_w: f64, _b: f64| {
        let mut r = [c(0.0, 0.0); 6];
        r[2] = c(1.0, 0.0);
        r
    };
    let spec = ResponseSpec {
        spectrum: Spectrum::ittc(2.0, 6.0).unwrap(),
        headings_deg: vec![180.0],
        duration_s: 10_800.0,
        grid: GridSpec::default(),
    };
    let r = response(&model, &rao, &spec).unwrap();
    // The displacement follows the wave: sigma = sqrt(m0 of the spectrum inside the band).
    let s = &r.headings[0].stats[0];
    let m0_band = r.wave_m0 * r.wave_m0_captured;
    assert!((s.sigma / m0_band.sqrt() - 1.0).abs() < 1e-12, "{s:?}");
    assert!(transfer(&model, 0.0).is_err());
    let g = GridSpec {
        omega_min: 0.0,
        ..GridSpec::default()
    };
    let spec0 = ResponseSpec { grid: g, ..spec };
    let e = response(&model, &rao, &spec0).unwrap_err();
    assert!(e.to_string().contains("omega_min"), "{e}");
}

/// A trolley on a rolling boom, y'' = g phi: H_y = -g / w^2 grows without bound as w -> 0,
/// but the roll RAO of a long wave is the wave slope k = w^2 / g (beam sea), so the trolley's
/// response RAO tends to a finite limit (it follows the wave amplitude) where the excitation
/// vanishes.
#[test]
fn neutral_trolley_response_is_finite_where_the_excitation_vanishes() {
    let g = 9.81;
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let e0 = DMatrix::from_row_slice(2, 1, &[0.0, g]);
    let z = DMatrix::zeros(2, 1);
    let model = LinearModel::new(
        vec![Channel::new("y", "m", "trolley")],
        vec![Channel::ship_motion(4).unwrap()],
        a,
        [e0, z.clone(), z],
    )
    .unwrap();
    for w in [1e-3, 1e-2, 0.05, 0.1] {
        let h = transfer(&model, w).unwrap()[(0, 0)];
        assert!(rel(h, c(-g / (w * w), 0.0)) < 1e-12);
        let roll_rao = c(0.0, w * w / g); // slope of a beam-sea long wave, any phase
        let r = h * roll_rao;
        assert!((r.norm() - 1.0).abs() < 1e-12, "w {w}: |R_y| {}", r.norm());
    }
}

/// An undamped resonance has no finite response: the analysis names the poles on the
/// imaginary axis instead of returning inf or NaN.
#[test]
fn undamped_resonance_is_an_error_naming_the_poles() {
    let model = sdof(1.1, 0.0, [0.0, 0.0, -1.0]);
    let spec = ResponseSpec {
        spectrum: Spectrum::ittc(1.0, 6.0).unwrap(),
        headings_deg: vec![90.0],
        duration_s: 10_800.0,
        grid: GridSpec::default(),
    };
    let rao = |_w: f64, _b: f64| [c(0.1, 0.0); 6];
    let e = response(&model, &rao, &spec).unwrap_err();
    match &e {
        LinearError::UndampedResonance { poles } => {
            assert_eq!(poles.len(), 2);
            for (re, im) in poles {
                assert!(
                    re.abs() < 1e-12 && (im.abs() - 1.1).abs() < 1e-12,
                    "{poles:?}"
                );
            }
        }
        other => panic!("expected an undamped resonance, got {other}"),
    }
    let text = e.to_string();
    assert!(
        text.contains("1.100000i") && text.contains("5.7120 s"),
        "{text}"
    );
}

/// Negative damping: unstable, an error.
#[test]
fn unstable_equilibrium_is_an_error() {
    let model = sdof(1.0, -0.05, [1.0, 0.0, 0.0]);
    let e = model.stable_poles().unwrap_err();
    assert!(matches!(e, LinearError::Unstable { .. }), "{e}");
    assert!(e.to_string().contains("unstable"), "{e}");
}

fn base() -> LinearModel {
    sdof(1.0, 0.1, [0.0, 0.0, -1.0])
}

/// Malformed models are errors that say what is wrong where.
#[test]
fn malformed_models_are_named() {
    let check = |m: LinearModel, want: &str| {
        let e = m.validate().unwrap_err().to_string();
        assert!(e.contains(want), "expected `{want}` in: {e}");
    };
    let mut m = base();
    m.a = DMatrix::zeros(3, 3);
    check(m, "A is 3x3, expected 2x2");
    let mut m = base();
    m.e[1] = DMatrix::zeros(2, 2);
    check(m, "E1 is 2x2, expected 2x1");
    let mut m = base();
    m.a[(1, 0)] = f64::NAN;
    check(m, "A[1, 0] (row of dx_rate/dt, column x) is NaN");
    let mut m = base();
    m.e[2][(1, 0)] = f64::INFINITY;
    check(m, "E2[1, 0] (row of dx_rate/dt, motion heave) is inf");
    let mut m = base();
    m.a[(0, 0)] = 0.5;
    check(m, "the state must be x = (q, q')");
    let mut m = base();
    m.e[0][(0, 0)] = 1.0;
    check(m, "dx/dt = x_rate has no motion term");
    let mut m = base();
    m.coordinates.push(Channel::new("x", "m", ""));
    m.a = DMatrix::zeros(4, 4);
    check(m, "`x` is used twice");
    let mut m = base();
    m.coordinates.clear();
    check(m, "no coordinates");
    let mut m = base();
    m.motions[0].name = "heaves".into();
    let e = m.ship_modes().unwrap_err().to_string();
    assert!(
        e.contains("`heaves` is not a ship motion") && e.contains("surge, sway"),
        "{e}"
    );
}

/// Added damping gives the expected damping ratio; an unknown coordinate is named.
#[test]
fn added_damping() {
    let m = sdof(2.0, 0.0, [1.0, 0.0, 0.0])
        .with_damping("x", 0.08)
        .unwrap();
    let p = m.poles().unwrap();
    assert!((p[0].damping_ratio - 0.02).abs() < 1e-12, "{p:?}");
    let e = m.with_damping("theta", 0.1).unwrap_err().to_string();
    assert!(e.contains("no coordinate `theta`"), "{e}");
}
