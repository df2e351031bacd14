//! Ship motion of the built-in vessel: conventions (long waves follow the surface and the
//! water particles), symmetry, derivatives, the stepper, statistics and hydrostatics against
//! Table 1.

use harbor::sea::{SeaSpec, Spectrum, WaveComponent, WaveField};
use harbor::ship::{
    BuiltinVessel, MIRROR_XZ_SIGN, MIRROR_YZ_SIGN, RaoSource, ShipMotionSource, spectral_sigmas,
    time_domain_sigmas,
};
use proptest::prelude::*;
use std::sync::OnceLock;

fn vessel() -> &'static BuiltinVessel {
    static V: OnceLock<BuiltinVessel> = OnceLock::new();
    V.get_or_init(BuiltinVessel::new)
}

fn single(chi: f64, period: f64, phase: f64) -> WaveField {
    let w = 2.0 * std::f64::consts::PI / period;
    WaveField::from_components(
        chi,
        vec![WaveComponent {
            omega: w,
            k: w * w / 9.81,
            amplitude: 1.0,
            phase,
        }],
    )
    .unwrap()
}

/// Checks that heave follows the elevation, roll the slope dzeta/dy and pitch -dzeta/dx,
/// computed from the sea surface of eq. (1) itself, to within `tol` of the slope amplitude;
/// that the hull moves with the water horizontally, surge and sway rates equal to the
/// particle velocity at the surface, u = w zeta (cos chi, sin chi) in deep water, to within
/// `tol` of its amplitude; and that its yaw is a small fraction of the wave slope k (below
/// 0.15 k: yaw tends to zero like k, as c k sin 2 chi, c = 0.125 for WAMIT's semisub, see
/// `yaw_vanishes_like_the_wave_slope`).
pub fn follows_surface(f: &WaveField, src: &ShipMotionSource, tol: f64) -> Result<(), String> {
    let c = f.components()[0];
    let d = 0.5;
    let (sn, cs) = f.heading_deg().to_radians().sin_cos();
    for i in 0..24 {
        let t = i as f64 * 2.0 * std::f64::consts::PI / c.omega / 24.0;
        let s = src.sample(t);
        let zeta = f.elevation(0.0, 0.0, t);
        let u = c.omega * zeta;
        if (s.surge[1] - u * cs).abs() > tol * c.omega {
            return Err(format!(
                "t {t}: surge rate {} vs u_x {}",
                s.surge[1],
                u * cs
            ));
        }
        if (s.sway[1] - u * sn).abs() > tol * c.omega {
            return Err(format!("t {t}: sway rate {} vs u_y {}", s.sway[1], u * sn));
        }
        if s.yaw[0].abs() > 0.15 * c.k {
            return Err(format!("t {t}: yaw {} in a long wave", s.yaw[0]));
        }
        let slope_y = (f.elevation(0.0, d, t) - f.elevation(0.0, -d, t)) / (2.0 * d);
        let slope_x = (f.elevation(d, 0.0, t) - f.elevation(-d, 0.0, t)) / (2.0 * d);
        if (s.heave[0] - zeta).abs() > tol {
            return Err(format!("t {t}: heave {} vs elevation {zeta}", s.heave[0]));
        }
        if (s.roll[0] - slope_y).abs() > tol * c.k {
            return Err(format!("t {t}: roll {} vs dzeta/dy {slope_y}", s.roll[0]));
        }
        if (s.pitch[0] + slope_x).abs() > tol * c.k {
            return Err(format!(
                "t {t}: pitch {} vs -dzeta/dx {}",
                s.pitch[0], -slope_x
            ));
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    /// In a long wave the built-in vessel rides the surface: heave = zeta, roll = dzeta/dy
    /// (port side up), pitch = -dzeta/dx (bow down), surge and sway with the water particles
    /// (a free body: no restoring in surge, sway, yaw), no yaw, for any heading and phase. A
    /// wrong heading convention, axis sign or sin/cos phase reference fails this.
    #[test]
    fn long_wave_follows_the_surface(chi in 0.0f64..360.0, phase in -std::f64::consts::PI..std::f64::consts::PI) {
        let f = single(chi, 400.0, phase);
        let src = ShipMotionSource::new(&f, vessel());
        prop_assert!(follows_surface(&f, &src, 0.05).is_ok(), "{:?}", follows_surface(&f, &src, 0.05));
    }

    /// Mirror symmetry about the x-z plane: surge, heave and pitch at 360 - chi equal those
    /// at chi, sway, roll and yaw change sign; and about the y-z plane (the hull is symmetric
    /// fore and aft): at 180 - chi surge, pitch and yaw change sign. The panel method computes
    /// each heading on its own, so this checks the excitation and the solve.
    #[test]
    fn mirror_symmetry(chi in 0.0f64..180.0, period in 4.0f64..30.0) {
        let w = 2.0 * std::f64::consts::PI / period;
        let a = vessel().rao(w, chi).to_array();
        let b = vessel().rao(w, 360.0 - chi).to_array();
        let c = vessel().rao(w, 180.0 - chi).to_array();
        for m in 0..6 {
            let tol = 1e-9 * (a[m].norm() + 1e-6);
            prop_assert!((a[m] - b[m] * MIRROR_XZ_SIGN[m]).norm() < tol, "mode {}: {} vs {}", m + 1, a[m], b[m]);
            prop_assert!((a[m] - c[m] * MIRROR_YZ_SIGN[m]).norm() < 1e-6 * (a[m].norm() + 1e-6), "mode {}: {} vs {}", m + 1, a[m], c[m]);
        }
    }

    /// The derivatives are the derivatives of the values (central differences).
    #[test]
    fn derivatives_are_consistent(seed: u64, chi in 0.0f64..360.0, t in 0.0f64..5000.0) {
        let mut spec = SeaSpec::new(Spectrum::ittc_from_tp(0.88, 7.5).unwrap(), chi, seed);
        spec.components = 60;
        let src = ShipMotionSource::new(&WaveField::generate(&spec).unwrap(), vessel());
        let h = 1e-3;
        let (a, b, c) = (src.sample(t - h), src.sample(t), src.sample(t + h));
        for j in 0..6 {
            let (pa, pb, pc) = (a.to_array()[j], b.to_array()[j], c.to_array()[j]);
            let scale = pb[2].abs() + pb[1].abs() + pb[0].abs() + 1e-12;
            prop_assert!(((pc[0] - pa[0]) / (2.0 * h) - pb[1]).abs() < 1e-4 * scale);
            prop_assert!(((pc[1] - pa[1]) / (2.0 * h) - pb[2]).abs() < 1e-4 * scale);
        }
    }
}

/// In long waves the yaw RAO vanishes like the wave slope: |yaw| / k tends to a constant
/// c |sin 2 chi| (the strain of the long wave turns a hull whose waterline is not square),
/// so the ratio at 400 s and at 800 s agree, and c is small (below 0.15; WAMIT's semisub has
/// 0.125). `--nocapture` prints c.
#[test]
fn yaw_vanishes_like_the_wave_slope() {
    for chi in [30.0, 45.0, 60.0, 135.0] {
        let ratio = |per: f64| {
            let w = 2.0 * std::f64::consts::PI / per;
            vessel().rao(w, chi).yaw.norm() / (w * w / 9.81)
        };
        let (a, b) = (ratio(400.0), ratio(800.0));
        let c = a / f64::to_radians(2.0 * chi).sin().abs();
        println!("chi {chi}: |yaw| / k = {a:.5} at 400 s, {b:.5} at 800 s; c = {c:.4}");
        assert!((a / b - 1.0).abs() < 0.05, "chi {chi}: {a} vs {b}");
        assert!(c < 0.15 && c > 0.01, "chi {chi}: c = {c}");
    }
    // Head, beam and following sea: no yaw at all (the hull is symmetric).
    for chi in [0.0, 90.0, 180.0] {
        let w = 2.0 * std::f64::consts::PI / 400.0;
        assert!(vessel().rao(w, chi).yaw.norm() < 1e-12, "chi {chi}");
    }
}

/// The rotation-recurrence stepper agrees with direct evaluation over a 600 s run at 100 Hz.
#[test]
fn stepper_matches_direct_evaluation() {
    let mut spec = SeaSpec::new(Spectrum::ittc_from_tp(0.88, 7.5).unwrap(), 45.0, 11);
    spec.components = 120;
    let src = ShipMotionSource::new(&WaveField::generate(&spec).unwrap(), vessel());
    let mut worst: f64 = 0.0;
    for (i, (t, s)) in src.stepper(0.0, 0.01).take(60_001).enumerate() {
        if i % 997 == 0 || i == 60_000 {
            let d = src.sample(t);
            for (x, y) in s.to_array().iter().zip(d.to_array()) {
                for k in 0..3 {
                    worst = worst.max((x[k] - y[k]).abs() / (y[k].abs() + 1e-6));
                }
            }
        }
    }
    assert!(worst < 1e-8, "stepper drifts by {worst}");
}

/// Time-domain standard deviations of a long realization agree with the spectral ones
/// within 5 %.
#[test]
fn time_domain_agrees_with_spectrum() {
    let s = Spectrum::ittc_from_tp(0.88, 7.5).unwrap();
    let mut spec = SeaSpec::new(s, 45.0, 5);
    spec.components = 300;
    let src = ShipMotionSource::new(&WaveField::generate(&spec).unwrap(), vessel());
    let td = time_domain_sigmas(&src, 20_000.0, 0.25).to_array();
    let sp = spectral_sigmas(&s, vessel(), 45.0).to_array();
    for j in 0..6 {
        assert!(
            (td[j] / sp[j] - 1.0).abs() < 0.05,
            "motion {j}: {} vs {}",
            td[j],
            sp[j]
        );
    }
}

/// Hydrostatics from the geometry reproduce Table 1; the natural periods lie far above the
/// sea-state-3 spectrum.
#[test]
fn hydrostatics_match_table_1() {
    let h = vessel().hydrostatics();
    assert!(
        (h.volume / 50_712.0 - 1.0).abs() < 0.005,
        "volume {}",
        h.volume
    );
    assert!((h.z_b + 21.0 - 7.2162).abs() < 0.1, "KB {}", h.z_b + 21.0);
    assert!((h.gm_t / 5.5284 - 1.0).abs() < 0.02, "GM_T {}", h.gm_t);
    assert!((h.gm_l / 5.5284 - 1.0).abs() < 0.02, "GM_L {}", h.gm_l);
    for p in h.natural_periods {
        assert!(p > 2.0 * 7.5, "natural period {p} s");
    }
}

/// Sea-state-3 heading order of the paper's section 3: roll largest in beam sea, then
/// quartering, then head sea; pitch largest in head sea, smallest in beam sea.
#[test]
fn heading_order_of_roll_and_pitch() {
    let s = Spectrum::ittc_from_tp(0.88, 7.5).unwrap();
    let [h, q, b] = [180.0, 45.0, 90.0].map(|chi| spectral_sigmas(&s, vessel(), chi));
    assert!(b.roll_deg > q.roll_deg && q.roll_deg > h.roll_deg);
    assert!(h.pitch_deg > q.pitch_deg && q.pitch_deg > b.pitch_deg);
}

/// Haskind: the radiation damping of the panel solution and the one from the far field of its
/// excitation, B_jj = w k / (4 pi rho g^2) * integral over the headings of |X_j|^2, agree for
/// heave, roll and pitch (two independent routes through the same potentials).
#[test]
fn damping_agrees_with_haskind() {
    let v = vessel();
    let (rho, g) = (1025.0, 9.81);
    let mut rows = Vec::new();
    for per in [
        5.0, 5.5, 6.0, 6.5, 7.0, 7.5, 8.0, 9.0, 10.0, 11.0, 12.0, 15.0,
    ] {
        let w = 2.0 * std::f64::consts::PI / per;
        let k = w * w / g;
        let nb = 72;
        let mut b = [0.0; 6];
        for m in 0..nb {
            let x = v.excitation(w, 360.0 * m as f64 / nb as f64);
            for j in 0..6 {
                b[j] += x[j].norm_sqr();
            }
        }
        let f = w * k / (4.0 * std::f64::consts::PI * rho * g * g)
            * (2.0 * std::f64::consts::PI / nb as f64);
        let rad = v.damping(w);
        for j in 2..5 {
            rows.push((per, j, rad[j][j], f * b[j]));
        }
    }
    // Within 10 % of the mode's largest damping over these periods.
    for j in 2..5 {
        let big = rows
            .iter()
            .filter(|r| r.1 == j)
            .map(|r| r.2)
            .fold(0.0, f64::max);
        for &(per, _, r, h) in rows.iter().filter(|r| r.1 == j) {
            println!("T {per} mode {j}: radiation {r:.4e} Haskind {h:.4e}");
            assert!(
                (r - h).abs() < 0.1 * big,
                "T {per} mode {j}: {r:.4e} vs {h:.4e}"
            );
        }
    }
}
