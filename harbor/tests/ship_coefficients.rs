//! RAOs solved from WAMIT's hydrodynamic coefficients (`.1`, `.3`, `.hst`, `.frc`, `.out`):
//! the dimensionalisation on a synthetic body with ULEN != 1 solved by hand, the semisub
//! against WAMIT's own `.4`, and the refusal of malformed, truncated and mismatched files.
//!
//! The semisub data live outside the repository, at ../shared/data/mss-semisub from the
//! repository root or where HARBOR_WAMIT_DIR points; tests that need them say so and are
//! skipped when the files are absent. Modified copies for the refusal tests are written to a
//! temporary directory, never into the repository.

use harbor::sea::Spectrum;
use harbor::ship::{MODE_NAMES, RaoSource, RaoTable, WamitCoefficients, spectral_sigmas};
use num_complex::Complex64;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

fn wamit_dir() -> PathBuf {
    match std::env::var_os("HARBOR_WAMIT_DIR") {
        Some(d) => PathBuf::from(d),
        None => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/mss-semisub"),
    }
}

fn present() -> bool {
    let ok = ["1", "3", "4", "hst", "frc", "out"]
        .iter()
        .all(|e| wamit_dir().join(format!("semisub.{e}")).exists());
    if !ok {
        eprintln!(
            "SKIPPED: the semisub files are absent from {} (set HARBOR_WAMIT_DIR to the \
             mss-semisub folder)",
            wamit_dir().display()
        );
    }
    ok
}

fn from_rao_file() -> &'static RaoTable {
    static T: OnceLock<RaoTable> = OnceLock::new();
    T.get_or_init(|| RaoTable::from_file(&wamit_dir().join("semisub.4")).expect("semisub.4"))
}

fn from_coefficients() -> &'static RaoTable {
    static T: OnceLock<RaoTable> = OnceLock::new();
    T.get_or_init(|| {
        RaoTable::from_coefficients(&wamit_dir().join("semisub")).expect("semisub coefficients")
    })
}

/// A fresh temporary directory for one test.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("harbor-coef-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The semisub files copied to `dir` as `dir/s.*`, each passed through `edit(ext, text)`.
fn copy_edited(dir: &Path, edit: impl Fn(&str, String) -> String) -> PathBuf {
    for ext in ["1", "3", "hst", "frc", "out", "cfg"] {
        let text = std::fs::read_to_string(wamit_dir().join(format!("semisub.{ext}"))).unwrap();
        let text = edit(ext, text);
        if !text.is_empty() || ext != "cfg" {
            std::fs::write(dir.join(format!("s.{ext}")), text).unwrap();
        }
    }
    dir.join("s")
}

fn error_of(prefix: &Path) -> String {
    WamitCoefficients::read(prefix)
        .and_then(|c| c.rao_table())
        .expect_err("the files must be refused")
        .to_string()
}

/// The largest relative difference of |xi| between two tables over all periods x headings x
/// modes where the reference |xi| is above 1 % of that mode's largest, with its place and the
/// phase difference there, and the largest phase difference over the same nodes.
struct Agreement {
    worst_modulus: f64,
    at: (usize, f64, f64),
    phase_there_deg: f64,
    worst_phase_deg: f64,
    phase_at: (usize, f64, f64),
    per_mode: [f64; 6],
}

fn agreement(reference: &RaoTable, other: &RaoTable, floor: f64, min_period: f64) -> Agreement {
    let (nw, nh) = (reference.frequencies().len(), reference.headings().len());
    assert_eq!(reference.frequencies(), other.frequencies());
    assert_eq!(reference.headings(), other.headings());
    let mut a = Agreement {
        worst_modulus: 0.0,
        at: (0, 0.0, 0.0),
        phase_there_deg: 0.0,
        worst_phase_deg: 0.0,
        phase_at: (0, 0.0, 0.0),
        per_mode: [0.0; 6],
    };
    for m in 0..6 {
        let largest = (0..nh)
            .flat_map(|h| (0..nw).map(move |w| (h, w)))
            .map(|(h, w)| reference.at_node(m, h, w).norm())
            .fold(0.0, f64::max);
        for h in 0..nh {
            for w in 0..nw {
                let (r, o) = (reference.at_node(m, h, w), other.at_node(m, h, w));
                let per = 2.0 * std::f64::consts::PI / reference.frequencies()[w];
                if r.norm() <= floor * largest || per < min_period {
                    continue;
                }
                let rel = (o.norm() / r.norm() - 1.0).abs();
                let dphi = ((o / r).arg()).to_degrees().abs();
                let place = (
                    m,
                    2.0 * std::f64::consts::PI / reference.frequencies()[w],
                    reference.headings()[h],
                );
                a.per_mode[m] = a.per_mode[m].max(rel);
                if rel > a.worst_modulus {
                    a.worst_modulus = rel;
                    a.at = place;
                    a.phase_there_deg = dphi;
                }
                if dphi > a.worst_phase_deg {
                    a.worst_phase_deg = dphi;
                    a.phase_at = place;
                }
            }
        }
    }
    a
}

fn print_agreement(label: &str, a: &Agreement) {
    println!(
        "{label}: largest |xi| difference {:.2} % ({} at {} s, {} deg; phase there {:.2} deg); \
         largest phase difference {:.2} deg ({} at {} s, {} deg); per mode (%) {:?}",
        100.0 * a.worst_modulus,
        MODE_NAMES[a.at.0],
        a.at.1,
        a.at.2,
        a.phase_there_deg,
        a.worst_phase_deg,
        MODE_NAMES[a.phase_at.0],
        a.phase_at.1,
        a.phase_at.2,
        a.per_mode.map(|x| (x * 1e4).round() / 100.0)
    );
}

/// The RAOs solved from semisub.1, .3, .hst, .frc against WAMIT's semisub.4, over all 29
/// periods x 19 headings x 6 modes where |xi| is above a floor (a fraction of that mode's
/// largest |xi|). Measured (`--nocapture` prints them):
/// - floor 1 %, all periods: |xi| within 16.60 % (roll at 5.8 s, 60 deg, where the roll is
///   1.3 % of its largest; phase there 4.49 deg), phases within 10.26 deg (sway, 6.2 s, 60 deg);
/// - floor 10 %, all periods: 5.03 % (yaw at 5.5 s, 40 deg; phase 1.71 deg), phases 3.56 deg;
/// - floor 1 %, periods from 7 s: 2.47 % (heave at 7 s, 30 deg), phases 2.15 deg.
///
/// The differences are those of the excitation, not of the solve: see
/// `rao_file_used_another_excitation_at_short_periods`.
#[test]
fn coefficients_reproduce_the_rao_file() {
    if !present() {
        return;
    }
    let (t4, tc) = (from_rao_file(), from_coefficients());
    let all = agreement(t4, tc, 0.01, 0.0);
    print_agreement("floor 1 %, all periods", &all);
    assert!(
        all.worst_modulus < 0.17,
        "{:.4} %",
        100.0 * all.worst_modulus
    );
    assert!(all.phase_there_deg < 5.0, "{} deg", all.phase_there_deg);
    assert!(all.worst_phase_deg < 10.5, "{} deg", all.worst_phase_deg);
    let big = agreement(t4, tc, 0.1, 0.0);
    print_agreement("floor 10 %, all periods", &big);
    assert!(
        big.worst_modulus < 0.051,
        "{:.4} %",
        100.0 * big.worst_modulus
    );
    assert!(big.worst_phase_deg < 3.6, "{} deg", big.worst_phase_deg);
    let long = agreement(t4, tc, 0.01, 7.0);
    print_agreement("floor 1 %, periods from 7 s", &long);
    assert!(
        long.worst_modulus < 0.025,
        "{:.4} %",
        100.0 * long.worst_modulus
    );
    assert!(long.worst_phase_deg < 2.2, "{} deg", long.worst_phase_deg);
}

/// Why the two differ: heave is decoupled from the other modes (A_3j = B_3j = C_3j = 0 for
/// j != 3 by the double symmetry), so xi_3 = X_3 / Z_33 with Z_33 = C_33 - w^2 (m + A_33) +
/// i w B_33 the same for every heading. The ratio xi_3(.4) Z_33 / X_3(.3) is then 1 at every
/// heading if the `.4` was solved with the `.3` excitation, whatever the coefficients. From
/// 10 s on it is the same at every heading to within 0.41 % (at 20 s, where the heave force
/// nearly cancels; 0.27 % at 10 s, below 0.1 % elsewhere); at 4.5 to 6 s it varies with the
/// heading by 4 to 37 %: there WAMIT's
/// motions used an excitation other than the printed diffraction forces (most likely the
/// Haskind forces, which the run did not write), and no coefficient, scale or sign changes
/// that.
#[test]
fn rao_file_used_another_excitation_at_short_periods() {
    if !present() {
        return;
    }
    let c = WamitCoefficients::read(&wamit_dir().join("semisub")).unwrap();
    let t4 = from_rao_file();
    let nw = c.omega.len();
    let spread = |w: usize| {
        let om = c.omega[w];
        let z33 = Complex64::new(
            c.restoring[2][2] - om * om * (c.mass[2][2] + c.added_mass[w][2][2]),
            om * c.damping[w][2][2],
        );
        let r: Vec<f64> = (0..c.heading.len())
            .map(|h| (t4.at_node(2, h, w) * z33 / c.excitation[h * nw + w][2]).norm())
            .collect();
        (
            r.iter().copied().fold(f64::MAX, f64::min),
            r.iter().copied().fold(0.0, f64::max),
        )
    };
    for w in 0..nw {
        let (lo, hi) = spread(w);
        let per = c.period[w];
        println!("T {per} s: xi_3(.4) Z_33 / X_3(.3) from {lo:.4} to {hi:.4}");
        if per >= 10.0 {
            assert!(lo > 0.997 && hi < 1.014, "T {per}: {lo} to {hi}");
            assert!(hi - lo < 0.005, "T {per}: {lo} to {hi}");
        }
        if per <= 6.0 {
            assert!(hi - lo > 0.03, "T {per}: {lo} to {hi}");
        }
    }
}

/// The sea-state-3 sigmas of all six motions from the solved RAOs and from semisub.4 agree
/// within 1 % wherever they are not negligible (above 1e-6 m or deg), at every 15 deg from
/// following to head sea (measured: 0.88 %, sway at 165 deg; all others within 0.6 %).
#[test]
fn coefficients_give_the_sigmas_of_the_rao_file() {
    if !present() {
        return;
    }
    let s = Spectrum::ittc_from_tp(0.88, 7.5).unwrap();
    let mut worst: (f64, usize, f64) = (0.0, 0, 0.0);
    for h in (0..=12).map(|i| 15.0 * i as f64) {
        let a = spectral_sigmas(&s, from_rao_file(), h).to_array();
        let b = spectral_sigmas(&s, from_coefficients(), h).to_array();
        println!(
            "{h} deg: {}",
            (0..6)
                .map(|m| format!("{} {:.4e} / {:.4e}", MODE_NAMES[m], a[m], b[m]))
                .collect::<Vec<_>>()
                .join(", ")
        );
        for m in 0..6 {
            if a[m] > 1e-6 {
                let r = (b[m] / a[m] - 1.0).abs();
                if r > worst.0 {
                    worst = (r, m, h);
                }
            } else {
                assert!(
                    b[m] < 1e-6,
                    "{} at {h} deg: {} vs {}",
                    MODE_NAMES[m],
                    b[m],
                    a[m]
                );
            }
        }
    }
    println!(
        "largest sigma difference {:.4} % ({} at {} deg)",
        100.0 * worst.0,
        MODE_NAMES[worst.1],
        worst.2
    );
    assert!(worst.0 < 0.01, "{:.4} %", 100.0 * worst.0);
}

/// What the reader takes from the files: the scales, the mass matrix, the limits.
#[test]
fn semisub_coefficients_are_read_dimensional() {
    if !present() {
        return;
    }
    let c = WamitCoefficients::read(&wamit_dir().join("semisub")).unwrap();
    assert_eq!((c.rho, c.gravity, c.ulen), (1025.0, 9.81, 1.0));
    assert_eq!(c.period.len(), 29);
    assert_eq!(c.heading.len(), 19);
    assert_eq!(c.mass[0][0], 51_979_800.0);
    assert_eq!(c.centre_of_gravity, [0.0, 0.0, -0.5]);
    assert_eq!(c.external_damping[3][3], 2e9);
    assert!(c.external_stiffness.iter().flatten().all(|&v| v == 0.0));
    // No restoring in surge, sway, yaw: a free-floating body.
    for m in [0, 1, 5] {
        assert!(c.restoring[m].iter().all(|&v| v == 0.0));
    }
    // C33 = rho g A_wp, A_wp = 973.14 m^2; A33 at 100 s = rho 6.656e4.
    assert!((c.restoring[2][2] / (1025.0 * 9.81 * 973.1387) - 1.0).abs() < 1e-12);
    let a0 = c.added_mass_zero_frequency.unwrap();
    let ainf = c.added_mass_infinite_frequency.unwrap();
    assert!((a0[2][2] / (1025.0 * 6.486900e4) - 1.0).abs() < 1e-12);
    assert!((ainf[3][3] / (1025.0 * 5.917383e7) - 1.0).abs() < 1e-12);
    // B = rho w B_bar: at 4.5 s, B33_bar = 2.189750e3.
    let w = c.period.iter().position(|&p| p == 4.5).unwrap();
    let om = 2.0 * std::f64::consts::PI / 4.5;
    assert!((c.damping[w][2][2] / (1025.0 * om * 2.189750e3) - 1.0).abs() < 1e-12);
}

/// The synthetic body's mass (kg) and moments of inertia (kg m^2), about its centre of
/// gravity at the origin.
fn mass_diagonal(i: usize) -> f64 {
    if i < 3 {
        5000.0
    } else {
        5000.0 * (i + 1) as f64
    }
}

/// Writes a synthetic body with ULEN = `ulen`: diagonal non-dimensional coefficients, two
/// periods, headings 0, 90 and 180, and returns the prefix.
fn synthetic(dir: &Path, ulen: f64) -> PathBuf {
    let (rho, g) = (1000.0, 9.8);
    let mut one = String::new();
    let mut three = String::new();
    for per in [8.0, 20.0] {
        for m in 1..=6 {
            // A_bar = 10 m, B_bar = m + per / 10
            one += &format!(
                "{per} {m} {m} {} {}\n",
                10.0 * m as f64,
                m as f64 + per / 10.0
            );
        }
        for beta in [0.0, 90.0, 180.0] {
            for m in 1..=6 {
                let x =
                    Complex64::from_polar(0.01 * (3.0 + m as f64 + beta / 90.0), 0.1 * m as f64);
                three += &format!(
                    "{per} {beta} {m} {} {} {} {}\n",
                    x.norm(),
                    x.arg().to_degrees(),
                    x.re,
                    x.im
                );
            }
        }
    }
    let limits: String = (1..=6)
        .map(|m| format!("-1 {m} {m} 25.0\n0 {m} {m} 35.0\n"))
        .collect();
    one = limits + &one;
    let mut hst = String::new();
    for i in 1..=6 {
        for j in 1..=6 {
            let c = if i == j && (3..=5).contains(&i) {
                100.0 * i as f64
            } else {
                0.0
            };
            hst += &format!("{i} {j} {c}\n");
        }
    }
    let mut frc = format!("synthetic\n1 0 1 1 0 0 0 0 1\n{rho}\n0 0 0\n1\n");
    for i in 0..6 {
        let row: Vec<String> = (0..6)
            .map(|j| {
                if i == j {
                    format!("{}", mass_diagonal(i))
                } else {
                    "0".into()
                }
            })
            .collect();
        frc += &(row.join(" ") + "\n");
    }
    frc += "0\n1\n";
    for i in 0..6 {
        let row: Vec<String> = (0..6)
            .map(|j| {
                if i == j {
                    format!("{}", 7.0 * (i + 1) as f64)
                } else {
                    "0".into()
                }
            })
            .collect();
        frc += &(row.join(" ") + "\n");
    }
    frc += "0\n0\n";
    let p = dir.join("box");
    std::fs::write(dir.join("box.1"), one).unwrap();
    std::fs::write(dir.join("box.3"), three).unwrap();
    std::fs::write(dir.join("box.hst"), hst).unwrap();
    std::fs::write(dir.join("box.frc"), frc).unwrap();
    std::fs::write(
        dir.join("box.gdf"),
        format!("synthetic box\n{ulen} {g} ULEN GRAV\n0 0\n"),
    )
    .unwrap();
    p
}

/// The dimensionalisation of every coefficient, by hand: with ULEN = 2, rho = 1000, g = 9.8
/// and a diagonal system, xi_i = X_i / (C_i + C_ext - w^2 (M_i + A_i) + i w B_i) with
/// A = rho L^k A_bar, B = rho w L^k B_bar (k = 3, 5 for translations, rotations), C = rho g
/// L^k C_bar (k = 2, 4), X = rho g L^k X_bar (k = 2, 3). Headings above 180 by the sign rule.
#[test]
fn synthetic_body_is_dimensionalised_as_wamit_says() {
    let dir = scratch("synthetic");
    let (rho, g, l) = (1000.0, 9.8, 2.0f64);
    let prefix = synthetic(&dir, l);
    let c = WamitCoefficients::read(&prefix).unwrap();
    assert_eq!((c.rho, c.gravity, c.ulen), (rho, g, l));
    assert!((c.added_mass_zero_frequency.unwrap()[2][2] - rho * 8.0 * 25.0).abs() < 1e-9);
    let t = c.rao_table().unwrap();
    for per in [8.0, 20.0] {
        let w = 2.0 * std::f64::consts::PI / per;
        for beta in [0.0, 90.0, 180.0] {
            let r = t.rao(w, beta).to_array();
            let mirrored = t.rao(w, 360.0 - beta).to_array();
            for i in 0..6 {
                let rot = i >= 3;
                let m = i as f64 + 1.0;
                let a = rho * l.powi(if rot { 5 } else { 3 }) * 10.0 * m;
                let b = rho * w * l.powi(if rot { 5 } else { 3 }) * (m + per / 10.0);
                let cc = if (2..=4).contains(&i) {
                    rho * g * l.powi(if rot { 4 } else { 2 }) * 100.0 * m
                } else {
                    0.0
                };
                let x = Complex64::from_polar(0.01 * (3.0 + m + beta / 90.0), 0.1 * m)
                    * (rho * g * l.powi(if rot { 3 } else { 2 }));
                let want = x / Complex64::new(cc + 7.0 * m - w * w * (mass_diagonal(i) + a), w * b);
                assert!(
                    (r[i] - want).norm() < 1e-12 * want.norm(),
                    "T {per} beta {beta} mode {}: {} vs {want}",
                    i + 1,
                    r[i]
                );
                if beta == 90.0 {
                    let s = [1.0, -1.0, 1.0, -1.0, 1.0, -1.0][i];
                    assert_eq!(mirrored[i], r[i] * s);
                }
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// How a test case changes the text of one of the copied files (extension, text).
type Edit = Box<dyn Fn(&str, String) -> String>;

/// Malformed, truncated and mismatched coefficient files are refused, naming the file and
/// the line.
#[test]
fn bad_coefficient_files_are_refused_with_file_and_line() {
    if !present() {
        return;
    }
    let cases: Vec<(&str, Edit, Vec<&str>)> = vec![
        (
            "truncated-1",
            Box::new(|e, t| {
                if e == "1" {
                    t.lines().take(100).collect::<Vec<_>>().join("\n")
                } else {
                    t
                }
            }),
            vec!["s.3:", "is not in", "s.1"],
        ),
        (
            "cut-line-1",
            Box::new(|e, t| {
                if e == "1" {
                    let mut l: Vec<String> = t.lines().map(str::to_string).collect();
                    l[40] = l[40][..30].to_string();
                    l.join("\n")
                } else {
                    t
                }
            }),
            vec!["s.1:41:", "5 columns"],
        ),
        (
            "periods-differ",
            Box::new(|e, t| {
                if e == "3" {
                    t.replace("  0.750000E+01  ", "  0.760000E+01  ")
                } else {
                    t
                }
            }),
            vec!["s.3:", "period 7.6 s is not in"],
        ),
        (
            "mode-missing-1",
            Box::new(|e, t| {
                if e == "1" {
                    t.lines()
                        .filter(|l| !(l.starts_with("  0.800000E+01     6     6")))
                        .collect::<Vec<_>>()
                        .join("\n")
                } else {
                    t
                }
            }),
            vec!["s.1:", "period 8 s", "mode 6 (yaw"],
        ),
        (
            "mode-missing-3",
            Box::new(|e, t| {
                if e == "3" {
                    t.lines()
                        .filter(|l| !l.starts_with("  0.900000E+01  0.900000E+02     4"))
                        .collect::<Vec<_>>()
                        .join("\n")
                } else {
                    t
                }
            }),
            vec!["s.3", "missing mode 4 (roll) at period 9 s, heading 90 deg"],
        ),
        (
            "hst-short",
            Box::new(|e, t| {
                if e == "hst" {
                    t.lines().take(30).collect::<Vec<_>>().join("\n")
                } else {
                    t
                }
            }),
            vec!["s.hst:30:", "modes (6, 1)"],
        ),
        (
            "frc-truncated",
            Box::new(|e, t| {
                if e == "frc" {
                    t.lines().take(12).collect::<Vec<_>>().join("\n")
                } else {
                    t
                }
            }),
            vec!["s.frc:12:", "ends here", "row 1 of the external damping"],
        ),
        (
            "frc-form-1",
            Box::new(|e, _t| {
                if e == "frc" {
                    "semisub form 1\n1 0 1 1 0 0 0 0 1\n-0.5\n33 0 0\n0 34 0\n0 0 37.5\n0\n0\n"
                        .to_string()
                } else if e == "cfg" {
                    String::new()
                } else {
                    _t
                }
            }),
            vec!["s.frc:5:", "alternative form 1", "not supported"],
        ),
        (
            "frc-about-cg",
            Box::new(|e, t| {
                if e == "frc" {
                    t.replace("-25989900.00", "0.00")
                        .replace("25989900.00", "0.00")
                } else {
                    t
                }
            }),
            vec!["s.frc:5:", "about the body origin"],
        ),
        (
            "frc-no-mass",
            Box::new(|e, t| {
                if e == "frc" {
                    let l: Vec<&str> = t.lines().collect();
                    let mut out: Vec<&str> = l[..4].to_vec();
                    out.push("0");
                    out.extend_from_slice(&l[11..]);
                    out.join("\n")
                } else {
                    t
                }
            }),
            vec!["s.frc:5:", "IMASS = 0"],
        ),
        (
            "cfg-frequency",
            Box::new(|e, t| {
                if e == "cfg" {
                    t.replace("IPERIO=1", "IPERIO=2")
                } else {
                    t
                }
            }),
            vec!["s.cfg:12:", "IPERIO = 2"],
        ),
        (
            "rao-as-excitation",
            Box::new(|e, t| {
                if e == "3" {
                    std::fs::read_to_string(wamit_dir().join("semisub.4")).unwrap()
                } else {
                    t
                }
            }),
            vec!["s.3:", "heave excitation", "longest period 100 s"],
        ),
        (
            "rho-mismatch",
            Box::new(|e, t| {
                if e == "frc" {
                    t.replace("1025.00\n", "1000.00\n")
                } else {
                    t
                }
            }),
            vec!["s.frc:3:", "RHO = 1000", "s.out:"],
        ),
        (
            "not-a-number",
            Box::new(|e, t| {
                if e == "hst" {
                    t.replacen("9.731387E+02", "9.73x387E+02", 1)
                } else {
                    t
                }
            }),
            vec!["s.hst:15:", "not a number"],
        ),
        (
            "empty-3",
            Box::new(|e, t| if e == "3" { String::new() } else { t }),
            vec!["s.3:", "no data lines"],
        ),
    ];
    for (name, edit, want) in cases {
        let dir = scratch(name);
        let prefix = copy_edited(&dir, edit);
        let e = error_of(&prefix);
        for w in want {
            assert!(e.contains(w), "{name}: `{w}` not in {e}");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
    // Without a log or a geometry file the scales are unknown.
    let dir = scratch("no-scales");
    let prefix = copy_edited(&dir, |_, t| t);
    std::fs::remove_file(dir.join("s.out")).unwrap();
    let e = error_of(&prefix);
    assert!(
        e.contains("s.out") && e.contains("s.gdf") && e.contains("ULEN"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
    // A missing file is named.
    let e = error_of(&wamit_dir().join("no-such-prefix"));
    assert!(e.contains("no-such-prefix"), "{e}");
}

/// The `.4` reader refuses the `.3` force file (same seven columns) by its magnitudes, an
/// empty file and a truncated one, naming the file and the line.
#[test]
fn rao_reader_refuses_files_that_are_not_motions() {
    if !present() {
        return;
    }
    let e = RaoTable::from_file(&wamit_dir().join("semisub.3"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("semisub.3:") && e.contains("excitation-force file") && e.contains("100 s"),
        "{e}"
    );
    let text = std::fs::read_to_string(wamit_dir().join("semisub.4")).unwrap();
    let cut: String = text.lines().take(3000).collect::<Vec<_>>().join("\n");
    let e = RaoTable::parse(&cut, "cut.4").unwrap_err().to_string();
    assert!(
        e.contains("cut.4") && e.contains("line 3000") && e.contains("missing mode"),
        "{e}"
    );
    let e = RaoTable::parse("\n\n", "empty.4").unwrap_err().to_string();
    assert!(e.contains("empty.4") && e.contains("no data lines"), "{e}");
    // Forces of a full grid but only short periods: refused by the magnitudes of any mode.
    let short: String = std::fs::read_to_string(wamit_dir().join("semisub.3"))
        .unwrap()
        .lines()
        .filter(|l| l.starts_with("  0.450000E+01") || l.starts_with("  0.480000E+01"))
        .collect::<Vec<_>>()
        .join("\n");
    let e = RaoTable::parse(&short, "short.3").unwrap_err().to_string();
    assert!(
        e.contains("short.3:") && e.contains("excitation-force file"),
        "{e}"
    );
}

/// The RaoSource of the solved table is usable like the `.4` one (name, zero outside).
#[test]
fn solved_table_behaves_like_the_rao_file() {
    if !present() {
        return;
    }
    let t = from_coefficients();
    assert!(t.name().contains("semisub"));
    assert_eq!(
        t.rao(2.0 * std::f64::consts::PI / 4.0, 90.0).heave.norm(),
        0.0
    );
    assert_eq!(t.frequencies(), from_rao_file().frequencies());
}

/// A scenario's `[vessel] wamit = "PREFIX"` loads the solved table; a bad prefix is an error
/// that names the key and the file.
#[test]
fn scenario_vessel_from_coefficients() {
    use harbor::config::{RaoSource as Source, Scenario};
    use harbor::sim::scenario::load_vessel;
    if !present() {
        return;
    }
    let file = wamit_dir().join("scenario.toml");
    let sc = Scenario::from_toml("[vessel]\nwamit = \"semisub\"\n", Some(&file)).unwrap();
    assert_eq!(
        sc.vessel.rao,
        Source::WamitCoefficients(wamit_dir().join("semisub"))
    );
    let v = load_vessel(&sc.vessel.rao).unwrap();
    assert!(v.name().contains("coefficients"), "{}", v.name());
    let w = 2.0 * std::f64::consts::PI / 9.0;
    assert_eq!(v.rao(w, 45.0), from_coefficients().rao(w, 45.0));
    let e = load_vessel(&Source::WamitCoefficients(wamit_dir().join("nothing"))).unwrap_err();
    assert!(
        e.starts_with("vessel.wamit:") && e.contains("nothing"),
        "{e}"
    );
}
