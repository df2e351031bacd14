//! The measured-motion pipeline recovers the sway of a known motion from noisy samples.

use harbor::ship::MotionSample;
use harbor::sim::input::Tabulated;
use harbor::sim::measured::{self, Measured};
use harbor::sim::smoother::SavitzkyGolay;

const Z: [(f64, f64, f64); 2] = [(0.03, 0.4, 0.3), (0.01, 1.0, 2.0)];
const PHI: [(f64, f64, f64); 2] = [(0.004, 0.5, 0.5), (0.002, 1.1, 2.2)];
const PSI: [(f64, f64, f64); 2] = [(0.003, 0.45, 1.5), (0.0015, 0.9, 0.1)];

fn channel(c: &[(f64, f64, f64)], t: f64) -> [f64; 3] {
    let mut out = [0.0; 3];
    for &(a, w, p) in c {
        out[0] += a * (w * t + p).sin();
        out[1] += a * w * (w * t + p).cos();
        out[2] -= a * w * w * (w * t + p).sin();
    }
    out
}

/// Deterministic noise: xorshift64, uniform on [-1, 1).
struct Noise(u64);
impl Noise {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

#[test]
fn sway_is_recovered_from_a_noisy_motion() {
    let dt = 0.01;
    let n = 3001; // 30 s
    let ts: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
    let exact = Tabulated {
        t0: 0.0,
        dt,
        samples: ts
            .iter()
            .map(|&t| MotionSample {
                heave: channel(&Z, t),
                roll: channel(&PHI, t),
                pitch: channel(&PSI, t),
                ..Default::default()
            })
            .collect(),
    };
    let mut noise = Noise(0x9e3779b97f4a7c15);
    let noisy = Measured {
        t0: 0.0,
        dt,
        z: ts
            .iter()
            .map(|&t| channel(&Z, t)[0] + 5e-4 * noise.next())
            .collect(),
        phi: ts
            .iter()
            .map(|&t| channel(&PHI, t)[0] + 3e-5 * noise.next())
            .collect(),
        psi: ts
            .iter()
            .map(|&t| channel(&PSI, t)[0] + 3e-5 * noise.next())
            .collect(),
    };
    let crane = harbor_eom::model("crane_held").unwrap();
    let reference = measured::simulate_held(&*crane, vec![false; 2], 8.0, exact).unwrap();
    let estimated = measured::estimate(&noisy, &SavitzkyGolay::for_interval(dt)).unwrap();
    let recovered = measured::simulate_held(&*crane, vec![false; 2], 8.0, estimated).unwrap();
    for name in ["theta", "delta"] {
        let a = reference.column(name).unwrap();
        let b = recovered.column(name).unwrap();
        let rms = (a.iter().map(|x| x * x).sum::<f64>() / a.len() as f64).sqrt();
        let err =
            (a.iter().zip(&b).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / a.len() as f64).sqrt();
        assert!(
            rms > 1e-3,
            "{name}: the motion should make the load sway (rms {rms})"
        );
        // Measured: about 5 % for delta, 2 % for theta (noise through the second derivative).
        assert!(
            err < 0.1 * rms,
            "{name}: error {err} against sway rms {rms}"
        );
    }
    // Without smoothing (a window too short to average the noise) the error is larger: the
    // check above depends on the smoother.
    let raw = measured::estimate(
        &noisy,
        &SavitzkyGolay {
            order: 2,
            half_window: 2,
        },
    )
    .unwrap();
    let rough = measured::simulate_held(&*crane, vec![false; 2], 8.0, raw).unwrap();
    let a = reference.column("delta").unwrap();
    let b = rough.column("delta").unwrap();
    let err_rough = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    let c = recovered.column("delta").unwrap();
    let err_smooth = a
        .iter()
        .zip(&c)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(err_rough > 2.0 * err_smooth, "{err_rough} vs {err_smooth}");
}

#[test]
fn bad_motion_files_are_named_errors() {
    let e = measured::parse_csv("t,z,phi\n0,0,0\n", "m.csv").unwrap_err();
    assert!(e.contains("m.csv:1") && e.contains("header"), "{e}");
    let mut text = String::from("t,z,phi,psi\n");
    for i in 0..30 {
        text.push_str(&format!("{},0,0,0\n", i as f64 * 0.1));
    }
    text.push_str("3.0,0,nan,0\n");
    let e = measured::parse_csv(&text, "m.csv").unwrap_err();
    assert!(e.contains("m.csv:32") && e.contains("phi"), "{e}");
    let mut text = String::from("t,z,phi,psi\n");
    for i in 0..30 {
        let t = if i == 10 { 1.05 } else { i as f64 * 0.1 };
        text.push_str(&format!("{t},0,0,0\n"));
    }
    let e = measured::parse_csv(&text, "m.csv").unwrap_err();
    assert!(e.contains("interval"), "{e}");
}

#[test]
fn shipped_example_parses() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/measured_motion.csv");
    let m = measured::read_csv(&path).unwrap();
    assert_eq!(m.z.len(), 6001);
    assert!((m.dt - 0.01).abs() < 1e-12);
}
