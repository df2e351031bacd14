//! The WAMIT reader against the real semisub files, the conventions of the RAOs (heading,
//! axis signs, phase reference) and the built-in vessel against WAMIT.
//!
//! The data live outside the repository, at ../shared/data/mss-semisub from the repository
//! root or where HARBOR_WAMIT_DIR points; tests that need them say so and are skipped when
//! the files are absent.

use harbor::sea::{Spectrum, WaveComponent, WaveField};
use harbor::ship::{
    BuiltinVessel, MIRROR_XZ_SIGN, MIRROR_YZ_SIGN, RaoSource, RaoTable, ShipMotionSource,
    spectral_sigmas,
};
use std::path::PathBuf;
use std::sync::OnceLock;

fn wamit_dir() -> PathBuf {
    match std::env::var_os("HARBOR_WAMIT_DIR") {
        Some(d) => PathBuf::from(d),
        None => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/mss-semisub"),
    }
}

fn table() -> Option<&'static RaoTable> {
    static T: OnceLock<Option<RaoTable>> = OnceLock::new();
    T.get_or_init(|| {
        let path = wamit_dir().join("semisub.4");
        if !path.exists() {
            eprintln!(
                "SKIPPED: {} is absent (set HARBOR_WAMIT_DIR to the mss-semisub folder)",
                path.display()
            );
            return None;
        }
        Some(RaoTable::from_file(&path).expect("the real semisub.4 parses"))
    })
    .as_ref()
}

fn builtin() -> &'static BuiltinVessel {
    static V: OnceLock<BuiltinVessel> = OnceLock::new();
    V.get_or_init(BuiltinVessel::new)
}

const HEADINGS: [f64; 3] = [180.0, 45.0, 90.0];

fn sea_state_3() -> Spectrum {
    Spectrum::ittc_from_tp(0.88, 7.5).unwrap()
}

/// Prints the comparison table of docs/ship-motion.md:
/// `cargo test -p harbor --test ship_wamit -- --ignored --nocapture comparison_table`.
#[test]
#[ignore]
fn comparison_table() {
    let Some(t) = table() else { return };
    let v = builtin();
    println!("{:?}", v.hydrostatics());
    println!("{} panels", v.panel_count());
    let a = v.added_mass();
    println!(
        "A33 {:.4e} A44 {:.4e} A55 {:.4e}",
        a[2][2], a[3][3], a[4][4]
    );
    let periods = [5.0, 6.0, 7.0, 7.5, 8.0, 9.0, 10.0, 12.0, 15.0, 20.0, 30.0];
    let deg = 180.0 / std::f64::consts::PI;
    for (m, name, unit, scale) in [
        (0, "surge", "m/m", 1.0),
        (1, "sway", "m/m", 1.0),
        (2, "heave", "m/m", 1.0),
        (3, "roll", "deg/m", deg),
        (4, "pitch", "deg/m", deg),
        (5, "yaw", "deg/m", deg),
    ] {
        println!(
            "\n| {name} ({unit}) | chi = 180: WAMIT | built-in | chi = 45: WAMIT | built-in | chi = 90: WAMIT | built-in |"
        );
        println!("|---|---|---|---|---|---|---|");
        for per in periods {
            let w = 2.0 * std::f64::consts::PI / per;
            let mut row = format!("| {per} s |");
            for h in HEADINGS {
                let a = t.rao(w, h).to_array()[m].norm() * scale;
                let b = v.rao(w, h).to_array()[m].norm() * scale;
                row += &format!(" {a:.4} | {b:.4} |");
            }
            println!("{row}");
        }
    }
    println!("\n| sea state 3 | chi | WAMIT | built-in | ratio |");
    println!("|---|---|---|---|---|");
    for h in HEADINGS {
        let a = spectral_sigmas(&sea_state_3(), t, h).to_array();
        let b = spectral_sigmas(&sea_state_3(), v, h).to_array();
        for (m, name) in [
            "surge (m)",
            "sway (m)",
            "heave (m)",
            "roll (deg)",
            "pitch (deg)",
            "yaw (deg)",
        ]
        .iter()
        .enumerate()
        {
            println!(
                "| {name} | {h} | {:.4} | {:.4} | {:.2} |",
                a[m],
                b[m],
                b[m] / a[m]
            );
        }
    }
}

#[test]
fn real_file_grid() {
    let Some(t) = table() else { return };
    assert_eq!(t.frequencies().len(), 29);
    assert_eq!(t.headings().len(), 19);
    assert!((t.frequencies()[0] - 2.0 * std::f64::consts::PI / 100.0).abs() < 1e-12);
    // Interpolation returns node values at the nodes.
    let w = t.frequencies()[7];
    for (h, &beta) in t.headings().iter().enumerate() {
        let r = t.rao(w, beta).to_array();
        for (m, v) in r.iter().enumerate() {
            assert!((v - t.at_node(m, h, 7)).norm() < 1e-15);
        }
    }
}

/// The conventions of the file and of its use: in a 100 s wave (the longest in the table)
/// the WAMIT vessel rides the surface of eq. (1), within the dynamic amplification left at
/// that period.
#[test]
fn wamit_long_wave_follows_the_surface() {
    let Some(t) = table() else { return };
    for chi in [0.0, 30.0, 90.0, 150.0, 180.0, 200.0, 300.0] {
        for phase in [0.0, 1.0, -2.5] {
            let w = 2.0 * std::f64::consts::PI / 100.0;
            let f = WaveField::from_components(
                chi,
                vec![WaveComponent {
                    omega: w,
                    k: w * w / 9.81,
                    amplitude: 1.0,
                    phase,
                }],
            )
            .unwrap();
            let src = ShipMotionSource::new(&f, t);
            let c = f.components()[0];
            let d = 0.5;
            let (sn, cs) = f64::to_radians(chi).sin_cos();
            for i in 0..24 {
                let tt = i as f64 * 100.0 / 24.0;
                let s = src.sample(tt);
                let zeta = f.elevation(0.0, 0.0, tt);
                let sy = (f.elevation(0.0, d, tt) - f.elevation(0.0, -d, tt)) / (2.0 * d);
                let sx = (f.elevation(d, 0.0, tt) - f.elevation(-d, 0.0, tt)) / (2.0 * d);
                assert!((s.heave[0] - zeta).abs() < 0.02, "chi {chi}: heave");
                assert!(
                    (s.roll[0] - sy).abs() < 0.12 * c.k,
                    "chi {chi}: roll {} vs {sy}",
                    s.roll[0]
                );
                assert!(
                    (s.pitch[0] + sx).abs() < 0.12 * c.k,
                    "chi {chi}: pitch {} vs {}",
                    s.pitch[0],
                    -sx
                );
                // A free body moves with the water: the surge and sway rates are the particle
                // velocity at the surface, w zeta (cos chi, sin chi); no yaw.
                let u = c.omega * zeta;
                assert!(
                    (s.surge[1] - u * cs).abs() < 0.02 * c.omega,
                    "chi {chi}: surge rate {} vs {}",
                    s.surge[1],
                    u * cs
                );
                assert!(
                    (s.sway[1] - u * sn).abs() < 0.02 * c.omega,
                    "chi {chi}: sway rate {} vs {}",
                    s.sway[1],
                    u * sn
                );
                // Yaw is a small fraction of the slope (0.125 k |sin 2 chi| at 100 s).
                assert!(s.yaw[0].abs() < 0.15 * c.k, "chi {chi}: yaw {}", s.yaw[0]);
            }
        }
    }
}

/// In long waves WAMIT's yaw vanishes like the wave slope: |yaw| / k is the same at 50 and
/// 100 s, c |sin 2 beta| with c = 0.125.
#[test]
fn wamit_yaw_vanishes_like_the_wave_slope() {
    let Some(t) = table() else { return };
    for beta in [30.0, 40.0, 60.0, 130.0] {
        let ratio = |per: f64| {
            let w = 2.0 * std::f64::consts::PI / per;
            t.rao(w, beta).yaw.norm() / (w * w / 9.81)
        };
        let (a, b) = (ratio(100.0), ratio(50.0));
        let c = a / f64::to_radians(2.0 * beta).sin().abs();
        println!("beta {beta}: |yaw| / k = {a:.5} at 100 s, {b:.5} at 50 s; c = {c:.4}");
        assert!((a / b - 1.0).abs() < 0.05, "beta {beta}: {a} vs {b}");
        assert!((c - 0.125).abs() < 0.005, "beta {beta}: c = {c}");
    }
}

/// The table's own data have the symmetries the reader assumes: about the x-z plane, sway,
/// roll and yaw vanish in head and following sea (H(0) = -H(360) = -H(0)); about the y-z
/// plane (the semisub is symmetric fore and aft), H(180 - beta) = s H(beta) with surge, pitch
/// and yaw changing sign. Within 1e-4 of each mode's largest |xi| (the file's round-off).
#[test]
fn wamit_table_has_the_hull_symmetries() {
    let Some(t) = table() else { return };
    let (nw, nh) = (t.frequencies().len(), t.headings().len());
    for m in 0..6 {
        let largest = (0..nh)
            .flat_map(|h| (0..nw).map(move |w| (h, w)))
            .map(|(h, w)| t.at_node(m, h, w).norm())
            .fold(0.0, f64::max);
        for w in 0..nw {
            for h in 0..nh {
                let g = nh - 1 - h; // 180 - beta
                assert_eq!(t.headings()[g], 180.0 - t.headings()[h]);
                let d = t.at_node(m, h, w) - t.at_node(m, g, w) * MIRROR_YZ_SIGN[m];
                assert!(d.norm() < 1e-4 * largest, "mode {} w {w} h {h}: {d}", m + 1);
            }
            if MIRROR_XZ_SIGN[m] < 0.0 {
                for h in [0, nh - 1] {
                    let v = t.at_node(m, h, w).norm();
                    assert!(v < 1e-4 * largest, "mode {} w {w} h {h}: {v}", m + 1);
                }
            }
        }
    }
}

#[test]
fn headings_above_180_by_symmetry_and_no_extrapolation() {
    let Some(t) = table() else { return };
    let w = 2.0 * std::f64::consts::PI / 9.0;
    for beta in [10.0, 45.0, 135.0] {
        let (a, b) = (t.rao(w, beta), t.rao(w, 360.0 - beta));
        let (ar, br) = (a.to_array(), b.to_array());
        for m in 0..6 {
            assert_eq!(ar[m], br[m] * MIRROR_XZ_SIGN[m], "mode {}", m + 1);
        }
        assert_eq!(a.sway, -b.sway);
        assert_eq!(a.yaw, -b.yaw);
        assert_eq!(a.surge, b.surge);
        assert_eq!(t.rao(w, beta - 360.0), a);
    }
    // Beyond the table (T < 4.5 s or T > 100 s) the RAO is zero.
    assert_eq!(
        t.rao(2.0 * std::f64::consts::PI / 4.0, 90.0).heave.norm(),
        0.0
    );
    assert_eq!(
        t.rao(2.0 * std::f64::consts::PI / 150.0, 90.0).heave.norm(),
        0.0
    );
    // Midway between headings, the mean of the neighbours.
    let m = t.rao(w, 45.0).roll;
    let mean = (t.rao(w, 40.0).roll + t.rao(w, 50.0).roll) * 0.5;
    assert!((m - mean).norm() < 1e-15);
}

/// Headings from head to beam sea (the hull is symmetric fore and aft and about the x-z
/// plane, so these cover every heading).
const ORDER_HEADINGS: [f64; 7] = [180.0, 165.0, 150.0, 135.0, 120.0, 105.0, 90.0];

fn sigmas(rao: &dyn RaoSource) -> Vec<[f64; 6]> {
    ORDER_HEADINGS
        .iter()
        .map(|&h| spectral_sigmas(&sea_state_3(), rao, h).to_array())
        .collect()
}

/// Pairs of headings (i, j) whose sea-state-3 sigma of `motion` differ in their order
/// between WAMIT (`w`) and the built-in vessel (`b`), among the pairs where WAMIT's values
/// are not negligible (1 % of the largest) and differ by more than 10 %.
fn order_disagreements(w: &[[f64; 6]], b: &[[f64; 6]], motion: usize) -> Vec<(f64, f64)> {
    let largest = w.iter().map(|x| x[motion]).fold(0.0, f64::max);
    let mut out = Vec::new();
    for i in 0..w.len() {
        for j in i + 1..w.len() {
            let (wi, wj) = (w[i][motion], w[j][motion]);
            if wi.min(wj) < 0.01 * largest || wi.max(wj) < 1.1 * wi.min(wj) {
                continue;
            }
            if (wi > wj) != (b[i][motion] > b[j][motion]) {
                out.push((ORDER_HEADINGS[i], ORDER_HEADINGS[j]));
            }
        }
    }
    out
}

/// Heave, roll and pitch (indices 2, 3, 4 of the six).
fn check_factor_two(headings: &[f64], w: &[[f64; 6]], b: &[[f64; 6]]) {
    for m in 2..5 {
        let largest = w.iter().map(|x| x[m]).fold(0.0, f64::max);
        for h in 0..w.len() {
            if w[h][m] > 0.01 * largest {
                let r = b[h][m] / w[h][m];
                assert!(
                    (0.5..2.0).contains(&r),
                    "motion {m} heading {}: ratio {r}",
                    headings[h]
                );
            } else {
                assert!(
                    b[h][m] < 0.01 * largest,
                    "motion {m} heading {}",
                    headings[h]
                );
            }
        }
    }
}

/// The built-in vessel against WAMIT in sea state 3 at the headings (head,
/// quartering, beam): within a factor of two wherever the WAMIT motion is not negligible
/// (1 % of its largest over these headings), negligible where WAMIT's is.
#[test]
fn builtin_within_factor_two_of_wamit() {
    let Some(t) = table() else { return };
    let s = |rao: &dyn RaoSource| -> Vec<[f64; 6]> {
        HEADINGS
            .iter()
            .map(|&h| spectral_sigmas(&sea_state_3(), rao, h).to_array())
            .collect()
    };
    check_factor_two(&HEADINGS, &s(t), &s(builtin()));
}

/// The same at every 15 deg from head to beam sea.
#[test]
fn builtin_within_factor_two_of_wamit_every_15_deg() {
    let Some(t) = table() else { return };
    check_factor_two(&ORDER_HEADINGS, &sigmas(t), &sigmas(builtin()));
}

/// Surge, sway and yaw of the built-in vessel (a free body like WAMIT's: no restoring in
/// these modes, semisub.frc has no external stiffness) against WAMIT's in sea state 3 at
/// every 15 deg from head to beam sea: within 15 % wherever WAMIT's is above 1 % of its
/// largest over these headings, negligible where WAMIT's is (`--nocapture` prints them;
/// measured: surge at 105 deg 11.5 % above WAMIT's, where it is a fifth of its head-sea
/// value; every other one within 7.4 %).
#[test]
fn builtin_surge_sway_yaw_near_wamits() {
    let Some(t) = table() else { return };
    let (w, b) = (sigmas(t), sigmas(builtin()));
    for m in [0, 1, 5] {
        let largest = w.iter().map(|x| x[m]).fold(0.0, f64::max);
        for h in 0..w.len() {
            println!(
                "mode {} at {} deg: WAMIT {:.5} built-in {:.5} ratio {:.3}",
                m + 1,
                ORDER_HEADINGS[h],
                w[h][m],
                b[h][m],
                b[h][m] / w[h][m]
            );
            if w[h][m] > 0.01 * largest {
                let r = b[h][m] / w[h][m];
                assert!(
                    (r - 1.0).abs() < 0.15,
                    "mode {} at {}: ratio {r}",
                    m + 1,
                    ORDER_HEADINGS[h]
                );
            } else {
                assert!(
                    b[h][m] < 0.01 * largest,
                    "mode {} at {}",
                    m + 1,
                    ORDER_HEADINGS[h]
                );
            }
        }
    }
}

/// In long waves the built-in vessel's yaw tends to the same c k |sin 2 beta| as WAMIT's
/// (0.130 against 0.1245 at 400 and 100 s): within 10 %.
#[test]
fn builtin_long_wave_yaw_is_wamits() {
    let Some(t) = table() else { return };
    let c = |rao: &dyn RaoSource, per: f64| {
        let w = 2.0 * std::f64::consts::PI / per;
        rao.rao(w, 45.0).yaw.norm() / (w * w / 9.81)
    };
    let (a, b) = (c(t, 100.0), c(builtin(), 400.0));
    println!("yaw / k at 45 deg: WAMIT {a:.4}, built-in {b:.4}");
    assert!((b / a - 1.0).abs() < 0.1, "{b} vs {a}");
}

/// Roll and pitch: the heading order of the sea-state-3 sigmas is WAMIT's, pair by pair.
#[test]
fn builtin_roll_and_pitch_heading_order_is_wamits() {
    let Some(t) = table() else { return };
    let (w, b) = (sigmas(t), sigmas(builtin()));
    for m in [3, 4] {
        let d = order_disagreements(&w, &b, m);
        assert!(
            d.is_empty(),
            "motion {m}: order differs for heading pairs {d:?}"
        );
    }
}

/// Heave at the paper's headings (heading, quartering, beam sea): the order of the
/// sea-state-3 sigmas is WAMIT's (90 > 180 > 45 deg).
#[test]
fn builtin_heave_order_at_the_papers_headings_is_wamits() {
    let Some(t) = table() else { return };
    let sigma = |rao: &dyn RaoSource| -> Vec<f64> {
        HEADINGS
            .iter()
            .map(|&h| spectral_sigmas(&sea_state_3(), rao, h).heave_m)
            .collect()
    };
    let (w, b) = (sigma(t), sigma(builtin()));
    for i in 0..3 {
        for j in i + 1..3 {
            assert_eq!(
                w[i] > w[j],
                b[i] > b[j],
                "heave at {} vs {} deg: WAMIT {w:?}, built-in {b:?}",
                HEADINGS[i],
                HEADINGS[j]
            );
        }
    }
}

/// Heave at every 15 deg from head to beam sea: the order of the sea-state-3 sigmas is
/// WAMIT's, pair by pair (`--nocapture` prints them).
#[test]
fn builtin_heave_heading_order_is_wamits() {
    let Some(t) = table() else { return };
    let (w, b) = (sigmas(t), sigmas(builtin()));
    for (i, h) in ORDER_HEADINGS.iter().enumerate() {
        println!("heave {h}: WAMIT {:.5} built-in {:.5}", w[i][2], b[i][2]);
    }
    let d = order_disagreements(&w, &b, 2);
    assert!(d.is_empty(), "heave: order differs for heading pairs {d:?}");
}

fn parse_err(text: &str) -> String {
    RaoTable::parse(text, "bad.4").unwrap_err().to_string()
}

#[test]
fn bad_files_name_the_line_and_the_fault() {
    let good = "  4.5 0.0 3 1.0 0.0 1.0 0.0\n";
    let e = parse_err(&format!("{good}  4.5 0.0 3 1.0 0.0 1.0\n"));
    assert!(e.starts_with("bad.4:2:") && e.contains("7 columns"), "{e}");
    let e = parse_err("  4.5 0.0 3 abc 0.0 1.0 0.0\n");
    assert!(e.starts_with("bad.4:1:") && e.contains("modulus"), "{e}");
    let e = parse_err("  4.5 0.0 3 2.0 0.0 1.0 0.0\n");
    assert!(e.contains("bad.4:1:") && e.contains("disagrees"), "{e}");
    let e = parse_err("  4.5 0.0 3 1.0 90.0 1.0 0.0\n");
    assert!(e.contains("bad.4:1:") && e.contains("phase"), "{e}");
    let e = parse_err("  4.5 0.0 9 1.0 0.0 1.0 0.0\n");
    assert!(e.contains("bad.4:1:") && e.contains("mode 9"), "{e}");
    let e = parse_err("  -1.0 0.0 3 1.0 0.0 1.0 0.0\n");
    assert!(e.contains("bad.4:1:") && e.contains("period"), "{e}");
    let e = parse_err("  4.5 200.0 3 1.0 0.0 1.0 0.0\n");
    assert!(e.contains("bad.4:1:") && e.contains("heading"), "{e}");
    let e = parse_err(&format!("{good}{good}"));
    assert!(
        e.contains("bad.4:2:") && e.contains("duplicate") && e.contains("line 1"),
        "{e}"
    );
    let mut grid = String::new();
    for per in ["4.5", "9.0"] {
        for beta in ["0.0", "180.0"] {
            for mode in 1..=6 {
                if !(per == "9.0" && beta == "180.0" && mode == 4) {
                    grid += &format!("{per} {beta} {mode} 1.0 0.0 1.0 0.0\n");
                }
            }
        }
    }
    let e = parse_err(&grid);
    assert!(
        e.contains("missing mode 4") && e.contains("period 9 s"),
        "{e}"
    );
    assert!(parse_err("").contains("no data"));
    let e = RaoTable::from_file(std::path::Path::new("no/such/file.4"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("no/such/file.4") && e.contains("cannot read"),
        "{e}"
    );
}

/// Added mass and damping of heave, roll and pitch against WAMIT's (semisub.1, dimensional
/// A = rho A_bar, B = rho w B_bar with ULEN = 1) at every tabulated period: added mass within
/// 10 %, damping within 20 % wherever it is above a fifth of its largest value.
#[test]
fn builtin_added_mass_and_damping_near_wamits() {
    let path = wamit_dir().join("semisub.1");
    let Ok(text) = std::fs::read_to_string(&path) else {
        eprintln!("SKIPPED: {} is absent", path.display());
        return;
    };
    let v = builtin();
    let mut rows = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let f: Vec<f64> = line
            .split_whitespace()
            .map(|x| {
                x.parse()
                    .unwrap_or_else(|_| panic!("semisub.1:{}: {x}", n + 1))
            })
            .collect();
        let (per, i, j) = (f[0], f[1] as usize, f[2] as usize);
        if per > 0.0 && i == j && (3..=5).contains(&i) {
            rows.push((
                per,
                i - 1,
                1025.0 * f[3],
                1025.0 * 2.0 * std::f64::consts::PI / per * f[4],
            ));
        }
    }
    assert!(rows.len() > 60, "{} rows", rows.len());
    for m in 2..5 {
        let bmax = rows
            .iter()
            .filter(|r| r.1 == m)
            .map(|r| r.3)
            .fold(0.0, f64::max);
        for &(per, _, a, b) in rows.iter().filter(|r| r.1 == m) {
            let w = 2.0 * std::f64::consts::PI / per;
            let (ab, bb) = (v.added_mass_at(w)[m][m], v.damping(w)[m][m]);
            assert!(
                (ab / a - 1.0).abs() < 0.1,
                "mode {m} T {per}: A {ab:.4e} vs WAMIT {a:.4e}"
            );
            if b > 0.2 * bmax {
                assert!(
                    (bb / b - 1.0).abs() < 0.2,
                    "mode {m} T {per}: B {bb:.4e} vs WAMIT {b:.4e}"
                );
            }
        }
    }
}
