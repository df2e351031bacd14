//! Operability over scatter diagrams: a 2 x 2 table computed by hand, monotonicity in the
//! limits, port-starboard symmetry, the Hs scaling against a direct sea-state computation,
//! the outputs (tables, CSV, polar figure) and the errors.

use harbor::linear::operability::headings_every;
use harbor::linear::report::{
    envelope_csv, operability_csv, operability_table, write_operability_polar,
};
use harbor::linear::{
    Channel, GridSpec, Limit, LinearError, LinearModel, OperabilitySpec, PeriodKind, RaoGrid,
    ResponseSpec, ScatterDiagram, SpectrumFamily, Statistic, operability, operability_on, response,
    sea_state_spectrum, study_grid,
};
use nalgebra::DMatrix;
use num_complex::Complex64;
use proptest::prelude::*;

fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

/// Coordinates that follow the heave with gains g_j: q_j'' = g_j s'', so H = g_j at every
/// w > 0 (double poles at zero).
fn followers(gains: &[f64]) -> LinearModel {
    let n = gains.len();
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    let mut e2 = DMatrix::zeros(2 * n, 1);
    for (j, g) in gains.iter().enumerate() {
        a[(j, n + j)] = 1.0;
        e2[(n + j, 0)] = *g;
    }
    let z = DMatrix::zeros(2 * n, 1);
    LinearModel::new(
        (1..=n)
            .map(|j| Channel::new(&format!("q{j}"), "m", "follows the heave"))
            .collect(),
        vec![Channel::ship_motion(3).unwrap()],
        a,
        [z.clone(), z, e2],
    )
    .unwrap()
}

/// A heave RAO independent of frequency: 1 in head sea (180 deg), 0.25 in beam sea.
fn flat_heave(_w: f64, b: f64) -> [Complex64; 6] {
    let mut r = [c(0.0, 0.0); 6];
    r[2] = c(if (b - 90.0).abs() < 1e-9 { 0.25 } else { 1.0 }, 0.0);
    r
}

fn two_by_two() -> ScatterDiagram {
    ScatterDiagram::parse("tz counts, 6, 8\n1, 10, 20\n3, 30, 40\n", "two-by-two").unwrap()
}

fn spec(limits: Vec<Limit>, statistic: Statistic) -> OperabilitySpec {
    OperabilitySpec {
        headings_deg: vec![180.0, 90.0],
        limits,
        statistic,
        family: SpectrumFamily::Ittc,
        grid: GridSpec::default(),
    }
}

/// m0 and m2 of the ITTC spectrum of Hs = 1 m and zero-crossing period `tz` over
/// (0, w_max), in closed form: with A = 173 / T1^4, B = 691 / T1^4 and x = w^-4,
/// m0 = A / (4 B) exp(-B / w_max^4) and m2 = (A / 4) sqrt(pi / B) erfc(sqrt(B) / w_max^2)
/// (erfc by Simpson on its defining integral; the band's lower end, 0.05 rad/s, cuts
/// nothing measurable).
fn ittc_band_moments(tz: f64, w_max: f64) -> (f64, f64) {
    let t1 = harbor::sea::spectrum::t1_from_tz(tz);
    let (a, b) = (173.0 / t1.powi(4), 691.0 / t1.powi(4));
    let z = b.sqrt() / (w_max * w_max);
    let n = 2000;
    let h = z / n as f64;
    let mut erf = 0.0;
    for i in 0..=n {
        let wgt = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        erf += wgt * (-(i as f64 * h).powi(2)).exp();
    }
    let erfc = 1.0 - erf * h / 3.0 * 2.0 / std::f64::consts::PI.sqrt();
    (
        a / (4.0 * b) * (-b / w_max.powi(4)).exp(),
        a / 4.0 * (std::f64::consts::PI / b).sqrt() * erfc,
    )
}

/// By hand: with H = g and a flat heave RAO c the response spectrum is (g c)^2 times the
/// wave spectrum, so the significant amplitude per metre of Hs is k = 2 g c sqrt(m0) with m0
/// of the unit ITTC spectrum inside the band, in closed form (about 1/16: k ~ g c / 2).
/// Limits q1 <= 1 m (g = 1) and q2 <= 2.5 m (g = 2): in head sea (c = 1) Hs_lim =
/// min(2, 2.5) ~ 2 m, set by q1, so only the Hs = 1 m row (10 + 20 of 100) is operable: 30 %;
/// in beam sea (c = 0.25) Hs_lim ~ 8 m and every cell is: 100 %. With q2 <= 1.6 m instead,
/// q2 limits (1.6 m and 6.4 m).
#[test]
fn two_by_two_by_hand() {
    let model = followers(&[1.0, 2.0]);
    let sd = two_by_two();
    let r = operability(
        &model,
        &flat_heave,
        &sd,
        &spec(
            vec![Limit::new("q1", 1.0), Limit::new("q2", 2.5)],
            Statistic::SignificantAmplitude,
        ),
    )
    .unwrap();
    let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-5;
    for (p, tz) in [6.0, 8.0].into_iter().enumerate() {
        let (m0, _) = ittc_band_moments(tz, 4.0);
        let k = 2.0 * m0.sqrt();
        assert!((k / 0.5 - 1.0).abs() < 3e-3, "k {k}");
        assert!(close(r.per_metre[0][p][0], k) && close(r.per_metre[0][p][1], 2.0 * k));
        assert!(close(r.per_metre[1][p][0], 0.25 * k) && close(r.per_metre[1][p][1], 0.5 * k));
        assert!(
            close(r.limiting_hs[0][p].unwrap(), 1.0 / k),
            "{:?}",
            r.limiting_hs
        );
        assert!(close(r.limiting_hs[1][p].unwrap(), 4.0 / k));
        assert_eq!(r.limiting_channel[0][p].as_deref(), Some("q1"));
        let t1 = harbor::sea::spectrum::t1_from_tz(tz);
        let captured = (-691.0 / t1.powi(4) / 4.0f64.powi(4)).exp();
        assert!(
            (r.wave_m0_captured[p] / captured - 1.0).abs() < 1e-5,
            "{:?}",
            r.wave_m0_captured
        );
    }
    assert!(
        (r.operability[0] - 0.3).abs() < 1e-12,
        "{:?}",
        r.operability
    );
    assert!((r.operability[1] - 1.0).abs() < 1e-12);
    assert!((r.operability_by_limit[0][0] - 0.3).abs() < 1e-12);
    assert!((r.operability_by_limit[1][0] - 0.3).abs() < 1e-12);
    let r = operability(
        &model,
        &flat_heave,
        &sd,
        &spec(
            vec![Limit::new("q1", 1.0), Limit::new("q2", 1.6)],
            Statistic::SignificantAmplitude,
        ),
    )
    .unwrap();
    for (p, tz) in [6.0, 8.0].into_iter().enumerate() {
        let k = 2.0 * ittc_band_moments(tz, 4.0).0.sqrt();
        assert!(close(r.limiting_hs[0][p].unwrap(), 1.6 / (2.0 * k)));
        assert!(close(r.limiting_hs[1][p].unwrap(), 1.6 / (0.5 * k)));
        assert_eq!(r.limiting_channel[1][p].as_deref(), Some("q2"));
    }
    assert!((r.operability[0] - 0.3).abs() < 1e-12);
}

/// By hand with the default statistic, the most probable maximum over 3 h: the response's
/// m0 and m2 are the band's in closed form, Tz = 2 pi sqrt(m0 / m2) (a little above the
/// class Tz: the band's cut at 4 rad/s removes 4 % of m2 at Tz = 6 s) and
/// k = sqrt(m0) sqrt(2 ln(10800 / Tz)), about 0.97 at Tz = 6 s; with q1 <= 1.5 m the
/// limiting Hs is about 1.55 m and again only the first row is operable in head sea.
#[test]
fn two_by_two_most_probable_maximum_by_hand() {
    let r = operability(
        &followers(&[1.0]),
        &flat_heave,
        &two_by_two(),
        &spec(vec![Limit::new("q1", 1.5)], Statistic::default()),
    )
    .unwrap();
    for (p, tz) in [6.0f64, 8.0].into_iter().enumerate() {
        let (m0, m2) = ittc_band_moments(tz, 4.0);
        let tz_band = 2.0 * std::f64::consts::PI * (m0 / m2).sqrt();
        let k = m0.sqrt() * (2.0 * (10_800.0 / tz_band).ln()).sqrt();
        assert!((r.response_tz[0][p][0].unwrap() / tz_band - 1.0).abs() < 1e-5);
        assert!(
            (r.per_metre[0][p][0] / k - 1.0).abs() < 1e-5,
            "{:?} vs {k}",
            r.per_metre
        );
        assert!((r.limiting_hs[0][p].unwrap() / (1.5 / k) - 1.0).abs() < 1e-5);
        assert!(k > 0.9 && k < 1.0);
    }
    assert!((r.operability[0] - 0.3).abs() < 1e-12);
    assert!((r.operability[1] - 1.0).abs() < 1e-12);
}

/// A crane-like model with the symmetry of the ship: the trolley y and the sway theta respond
/// to the antisymmetric motions (sway, roll, yaw), delta to the symmetric ones (surge, heave,
/// pitch); damped, with a pole at zero in y.
fn crane_like() -> LinearModel {
    let names = [("y", "m"), ("theta", "rad"), ("delta", "rad")];
    let mut a = DMatrix::zeros(6, 6);
    for j in 0..3 {
        a[(j, 3 + j)] = 1.0;
    }
    // y'' = -0.3 y' + 3 theta; theta'' = -1.3 theta + 0.1 y' - 0.2 theta';
    // delta'' = -1.2 delta - 0.2 delta'.
    a[(3, 3)] = -0.3;
    a[(3, 1)] = 3.0;
    a[(4, 1)] = -1.3;
    a[(4, 3)] = 0.1;
    a[(4, 4)] = -0.2;
    a[(5, 2)] = -1.2;
    a[(5, 5)] = -0.2;
    let mut e = [0, 1, 2].map(|_| DMatrix::zeros(6, 6));
    // Motion columns in WAMIT order.
    e[2][(3, 1)] = 0.5; // sway'' on y
    e[0][(3, 3)] = 9.81; // roll on y
    e[0][(4, 3)] = 1.2; // roll on theta
    e[1][(4, 5)] = 0.1; // yaw' on theta
    e[2][(4, 1)] = -0.12; // sway'' on theta
    e[0][(5, 4)] = 1.1; // pitch on delta
    e[2][(5, 0)] = -0.12; // surge'' on delta
    e[2][(5, 2)] = 0.02; // heave'' on delta
    LinearModel::new(
        names.iter().map(|(n, u)| Channel::new(n, u, "")).collect(),
        Channel::ship_motions(),
        a,
        e,
    )
    .unwrap()
}

/// Analytic RAOs with the ship's port-starboard symmetry: surge, heave, pitch are even in the
/// heading about 0/180 deg, sway, roll, yaw odd.
fn symmetric_ship(w: f64, b: f64) -> [Complex64; 6] {
    let b = b.to_radians();
    let taper = (-w * w).exp(); // a large vessel barely moves in short waves
    [
        c(0.3, 0.1) * w * b.cos() * taper,
        c(0.2, -0.1) * w * b.sin() * taper,
        c(0.9, 0.2) * (1.0 + 0.2 * b.cos()) * taper,
        c(0.01, 0.004) * w * b.sin() * taper,
        c(0.008, -0.006) * w * b.cos() * taper,
        c(0.002, 0.002) * w * (2.0 * b).sin() * taper,
    ]
}

fn crane_limits() -> Vec<Limit> {
    vec![
        Limit::degrees("theta", 1.0),
        Limit::degrees("delta", 1.0),
        Limit::new("y", 0.5),
    ]
}

/// Port and starboard are mirror images: with symmetric RAOs and a model that respects the
/// symmetry, heading beta and 360 - beta have the same operability and envelope.
#[test]
fn heading_symmetry() {
    let headings = headings_every(15.0).unwrap();
    let sd = ScatterDiagram::iacs_rec34_north_atlantic().unwrap();
    let mut s = OperabilitySpec::new(crane_limits());
    s.headings_deg = headings.clone();
    let r = operability(&crane_like(), &symmetric_ship, &sd, &s).unwrap();
    let n = headings.len();
    for h in 1..n {
        let m = n - h; // 360 - beta
        assert!((r.operability[h] - r.operability[m]).abs() < 1e-12, "{h}");
        for p in 0..sd.periods.len() {
            match (r.limiting_hs[h][p], r.limiting_hs[m][p]) {
                (Some(a), Some(b)) => assert!((a / b - 1.0).abs() < 1e-9, "{a} vs {b}"),
                (a, b) => assert_eq!(a, b),
            }
        }
    }
    // Not trivially symmetric: the operability does vary with heading.
    let (lo, hi) = r
        .operability
        .iter()
        .fold((1.0f64, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
    assert!(hi - lo > 0.05, "{:?}", r.operability);
}

/// The statistic of a cell is its Hs times the per-metre value: against `response` run on
/// the spectrum of that very sea state (Hs and Tz), the most probable maximum and Tz agree.
#[test]
fn hs_scaling_against_a_direct_sea_state() {
    let model = crane_like();
    let sd = ScatterDiagram::iacs_rec34_north_atlantic().unwrap();
    let mut s = OperabilitySpec::new(crane_limits());
    s.headings_deg = vec![30.0, 135.0];
    let r = operability(&model, &symmetric_ship, &sd, &s).unwrap();
    let states = model.state_channels();
    for (h, &beta) in s.headings_deg.iter().enumerate() {
        for (p, hs) in [(4usize, 1.5), (7, 3.5), (12, 9.5)] {
            let tz = sd.periods[p];
            let spectrum =
                sea_state_spectrum(PeriodKind::Tz, tz, hs, SpectrumFamily::Ittc).unwrap();
            let direct = response(
                &model,
                &symmetric_ship,
                &ResponseSpec {
                    spectrum,
                    headings_deg: vec![beta],
                    duration_s: 10_800.0,
                    grid: GridSpec::default(),
                },
            )
            .unwrap();
            for (l, lim) in s.limits.iter().enumerate() {
                let j = states.iter().position(|c| c.name == lim.channel).unwrap();
                let st = &direct.headings[0].stats[j];
                let scaled = hs * r.per_metre[h][p][l];
                assert!(
                    (scaled / st.most_probable_maximum - 1.0).abs() < 1e-9,
                    "{} at {beta} deg, Tz {tz}: {scaled} vs {}",
                    lim.channel,
                    st.most_probable_maximum
                );
                let tz_r = r.response_tz[h][p][l].unwrap();
                assert!((tz_r / st.zero_crossing_period.unwrap() - 1.0).abs() < 1e-9);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    /// A stricter limit never raises operability nor the limiting Hs; all limits together
    /// are never more operable than any one of them; fractions lie in [0, 1].
    #[test]
    fn stricter_limits_never_raise_operability(
        theta in 0.05f64..5.0, delta in 0.05f64..5.0, y in 0.05f64..3.0,
        f in 0.05f64..1.0, which in 0usize..4,
    ) {
        let sd = ScatterDiagram::iacs_rec34_north_atlantic().unwrap();
        let limits = vec![Limit::degrees("theta", theta), Limit::degrees("delta", delta), Limit::new("y", y)];
        let mut strict = limits.clone();
        for (l, lim) in strict.iter_mut().enumerate() {
            if which == 3 || which == l {
                lim.max *= f;
            }
        }
        let mut s = OperabilitySpec::new(limits);
        s.headings_deg = headings_every(45.0).unwrap();
        let model = crane_like();
        let a = operability(&model, &symmetric_ship, &sd, &s).unwrap();
        s.limits = strict;
        let b = operability(&model, &symmetric_ship, &sd, &s).unwrap();
        for h in 0..s.headings_deg.len() {
            prop_assert!(b.operability[h] <= a.operability[h] + 1e-15);
            prop_assert!((0.0..=1.0 + 1e-12).contains(&a.operability[h]));
            for l in 0..3 {
                prop_assert!(a.operability[h] <= a.operability_by_limit[l][h] + 1e-15);
            }
            for p in 0..sd.periods.len() {
                if let (Some(x), Some(z)) = (a.limiting_hs[h][p], b.limiting_hs[h][p]) {
                    prop_assert!(z <= x * (1.0 + 1e-12));
                }
            }
        }
    }
}

/// Tables, CSV and the polar figure; the same inputs give the same bytes.
#[test]
fn outputs_are_complete_and_deterministic() {
    let sd = ScatterDiagram::iacs_rec34_north_atlantic().unwrap();
    let s = OperabilitySpec::new(crane_limits());
    let r1 = operability(&crane_like(), &symmetric_ship, &sd, &s).unwrap();
    let r2 = operability(&crane_like(), &symmetric_ship, &sd, &s).unwrap();
    assert_eq!(r1, r2);
    assert_eq!(r1.headings_deg.len(), 72);
    let csv = operability_csv(&r1);
    assert_eq!(csv, operability_csv(&r2));
    assert_eq!(csv.lines().count(), 73);
    assert!(csv.starts_with("heading_deg,all,theta,delta,y\n"), "{csv}");
    let env = envelope_csv(&r1);
    assert_eq!(env.lines().count(), 73);
    assert_eq!(env.lines().next().unwrap().split(',').count(), 19);
    let table = operability_table(&r1);
    assert!(
        table.contains("theta <= 1 deg") && table.contains("y <= 0.5 m"),
        "{table}"
    );
    assert_eq!(
        serde_json::to_string(&r1).unwrap(),
        serde_json::to_string(&r2).unwrap()
    );
    let dir = std::env::temp_dir().join(format!("harbor-linear-polar-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (svg, png) = write_operability_polar(&dir.join("operability"), &r1).unwrap();
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.contains("all limits") && text.contains("theta &lt;= 1 deg"),
        "svg"
    );
    assert_eq!(&std::fs::read(&png).unwrap()[1..4], b"PNG");
    let _ = std::fs::remove_dir_all(&dir);
}

/// RAOs tabulated once on the study grid give the same result as evaluating them inside; RAOs
/// on another grid or for other headings are refused.
#[test]
fn tabulated_raos() {
    let model = crane_like();
    let sd = ScatterDiagram::iacs_rec34_north_atlantic().unwrap();
    let s = OperabilitySpec::new(crane_limits());
    let grid = study_grid(&model, &s.grid).unwrap();
    let raos = RaoGrid::evaluate(&symmetric_ship, &grid.omega, &s.headings_deg).unwrap();
    let a = operability_on(&model, &raos, &sd, &s).unwrap();
    let b = operability(&model, &symmetric_ship, &sd, &s).unwrap();
    assert_eq!(a, b);
    let other = RaoGrid::evaluate(&symmetric_ship, &grid.omega[1..], &s.headings_deg).unwrap();
    assert!(operability_on(&model, &other, &sd, &s).is_err());
    let other = RaoGrid::evaluate(&symmetric_ship, &grid.omega, &[0.0, 90.0]).unwrap();
    assert!(operability_on(&model, &other, &sd, &s).is_err());
}

/// A limit on a rate works like one on a coordinate; the JONSWAP family and a table of Tp
/// classes run; sea_state_spectrum honours the period kind.
#[test]
fn rates_families_and_period_kinds() {
    let model = crane_like();
    let sd = ScatterDiagram::parse(
        "tp probability, 8, 11\n1.5, 0.3, 0.2\n3.5, 0.25, 0.25\n",
        "tp-table",
    )
    .unwrap();
    let mut s = OperabilitySpec::new(vec![Limit::degrees("theta_rate", 2.0)]);
    s.headings_deg = vec![90.0];
    s.family = SpectrumFamily::Jonswap { gamma: 3.3 };
    let r = operability(&model, &symmetric_ship, &sd, &s).unwrap();
    assert!(r.operability[0] > 0.0 && r.operability[0] <= 1.0);
    assert_eq!(r.limit_units, vec!["rad/s".to_string()]);
    for (kind, t) in [
        (PeriodKind::Tz, 8.0),
        (PeriodKind::T1, 9.0),
        (PeriodKind::Tp, 10.0),
    ] {
        for fam in [SpectrumFamily::Ittc, SpectrumFamily::Jonswap { gamma: 3.3 }] {
            let sp = sea_state_spectrum(kind, t, 2.0, fam).unwrap();
            let got = match kind {
                PeriodKind::Tz => sp.zero_crossing_period(),
                PeriodKind::T1 => sp.mean_period(),
                PeriodKind::Tp => 2.0 * std::f64::consts::PI / sp.peak_frequency(),
            };
            assert!((got / t - 1.0).abs() < 6e-3, "{kind:?} {fam:?}: {got}");
            assert!((4.0 * sp.moment(0).sqrt() / 2.0 - 1.0).abs() < 1e-3);
        }
    }
}

/// Bad studies are errors that say what is wrong.
#[test]
fn bad_studies_are_named() {
    let model = crane_like();
    let sd = two_by_two();
    let run = |s: &OperabilitySpec| {
        operability(&model, &symmetric_ship, &sd, s)
            .unwrap_err()
            .to_string()
    };
    let base = OperabilitySpec::new(crane_limits());
    let mut s = base.clone();
    s.limits.clear();
    assert!(run(&s).contains("no limits"));
    let mut s = base.clone();
    s.limits[0].channel = "phi".into();
    let e = run(&s);
    assert!(
        e.contains("`phi` is not a state") && e.contains("theta_rate"),
        "{e}"
    );
    let mut s = base.clone();
    s.limits[1].channel = "theta".into();
    assert!(run(&s).contains("`theta` has two limits"));
    let mut s = base.clone();
    s.limits[2].max = 0.0;
    assert!(run(&s).contains("the limit on `y` is 0"));
    let mut s = base.clone();
    s.limits[2].max = f64::NAN;
    assert!(run(&s).contains("the limit on `y` is NaN"));
    let mut s = base.clone();
    s.statistic = Statistic::MostProbableMaximum { duration_s: 60.0 };
    assert!(run(&s).contains("duration D (s)"), "{}", run(&s));
    let mut s = base.clone();
    s.family = SpectrumFamily::Jonswap { gamma: 0.5 };
    assert!(run(&s).contains("gamma is 0.5"));
    let mut s = base.clone();
    s.headings_deg = vec![];
    assert!(run(&s).contains("at least one heading"));
    let mut s = base.clone();
    s.headings_deg = vec![0.0, f64::INFINITY];
    assert!(run(&s).contains("heading (deg) is inf"));
    assert!(headings_every(7.0).is_err() && headings_every(-5.0).is_err());
    assert_eq!(headings_every(90.0).unwrap(), vec![0.0, 90.0, 180.0, 270.0]);
    // A ship RAO that is not finite is named by frequency, heading and mode.
    let nan_roll = |w: f64, b: f64| {
        let mut r = symmetric_ship(w, b);
        if w > 1.0 && b == 90.0 {
            r[3] = c(f64::NAN, 0.0);
        }
        r
    };
    let mut s = base.clone();
    s.headings_deg = vec![0.0, 90.0];
    let e = operability(&model, &nan_roll, &sd, &s).unwrap_err();
    assert!(
        matches!(e, LinearError::Rao { mode: "roll", heading_deg, .. } if heading_deg == 90.0),
        "{e}"
    );
    // Motions must be ship motions to meet the RAOs.
    let mut m = followers(&[1.0]);
    m.motions[0].name = "z".into();
    let e = operability(
        &m,
        &flat_heave,
        &sd,
        &spec(vec![Limit::new("q1", 1.0)], Statistic::default()),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("motion `z` is not a ship motion"), "{e}");
}

/// A study read from JSON needs only its limits; unknown keys are refused.
#[test]
fn spec_from_json() {
    let s: OperabilitySpec =
        serde_json::from_str(r#"{"limits": [{"channel": "theta", "max": 0.01745}]}"#).unwrap();
    assert_eq!(s, OperabilitySpec::new(vec![Limit::new("theta", 0.01745)]));
    let s: OperabilitySpec = serde_json::from_str(
        r#"{"limits": [{"channel": "y", "max": 0.5}],
            "statistic": {"kind": "significant_amplitude"},
            "family": {"kind": "jonswap", "gamma": 3.3},
            "grid": {"base_points": 400}}"#,
    )
    .unwrap();
    assert_eq!(s.statistic, Statistic::SignificantAmplitude);
    assert_eq!(s.family, SpectrumFamily::Jonswap { gamma: 3.3 });
    assert_eq!((s.grid.base_points, s.grid.omega_max), (400, 4.0));
    let e = serde_json::from_str::<OperabilitySpec>(r#"{"limits": [], "headings": [0]}"#)
        .unwrap_err()
        .to_string();
    assert!(e.contains("unknown field `headings`"), "{e}");
}
