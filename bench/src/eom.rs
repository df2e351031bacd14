//! The `eom` benchmark: M + c and accelerations of the crane, ours against CasADi's C,
//! on the same pre-generated varied inputs in the same run.
//!
//! Order: generate samples; check the peer against closed forms, ours against the peer
//! (and both CasADi variants against each other); then time everything interleaved and
//! print ns per call (median of runs) and the ratios CasADi / ours.

use std::hint::black_box;
use std::time::Duration;

use crate::checks::{self, Agreement, Eval};
use crate::peer::{self, Casadi, Variant};
use crate::samples::{self, Sample};
use crate::timing::{self, Contender, Stats};

/// Relative agreement required before timing.
pub const TOL: f64 = 1e-9;
/// Tolerance of the checks that use finite differences.
pub const FD_TOL: f64 = 1e-6;

/// Command-line options (`--n`, `--runs`, `--seed`, `--run-ms`); others are ignored
/// (`cargo bench` passes `--bench`).
#[derive(Clone, Copy, Debug)]
pub struct Options {
    pub n: usize,
    pub seed: u64,
    pub timing: timing::Config,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            n: 4096,
            seed: 0x5eed_c4a7e,
            timing: timing::Config::default(),
        }
    }
}

impl Options {
    pub fn from_args(args: impl IntoIterator<Item = String>) -> Result<Self, String> {
        let mut o = Options::default();
        let mut it = args.into_iter();
        while let Some(a) = it.next() {
            let mut value = |name: &str| {
                it.next()
                    .ok_or_else(|| format!("{name} needs a value"))
                    .and_then(|v| v.parse::<u64>().map_err(|e| format!("{name} {v}: {e}")))
            };
            match a.as_str() {
                "--n" => o.n = value("--n")? as usize,
                "--runs" => o.timing.runs = value("--runs")? as usize,
                "--seed" => o.seed = value("--seed")?,
                "--run-ms" => o.timing.run_time = Duration::from_millis(value("--run-ms")?),
                "-h" | "--help" => {
                    return Err("options: --n SAMPLES (4096) --runs RUNS (31) \
                                --run-ms MS_PER_RUN (20) --seed SEED"
                        .into());
                }
                _ => {}
            }
        }
        if o.n == 0 || o.timing.runs == 0 {
            return Err("--n and --runs must be positive".into());
        }
        Ok(o)
    }
}

fn casadi_eval(f: &mut Casadi, x: &Sample) -> Eval {
    let (mut m, mut c) = ([0.0; 9], [0.0; 3]);
    f.eval(x, &mut m, &mut c);
    Eval::from_col_major(&m, &c)
}

/// q'' from M and c by LU (nalgebra), as a user of the peer would get accelerations.
fn solve(e: &Eval, f_y: f64) -> Option<nalgebra::Vector3<f64>> {
    let m = nalgebra::Matrix3::from_row_slice(&e.m);
    let rhs = nalgebra::Vector3::new(f_y - e.c[0], -e.c[1], -e.c[2]);
    m.lu().solve(&rhs)
}

/// Checks the peer against closed forms and the two CasADi variants against each other.
fn check_peer(samples: &[Sample], plain: &mut Casadi, cse: &mut Casadi) -> bool {
    let mut closed_m = Agreement::new("CasADi M vs closed form (reading notes)");
    let mut closed_g = Agreement::new("CasADi c at rest vs grad U (eq. 11)");
    let mut variants = Agreement::new("crane_casadi vs crane_casadi_cse (M, c)");
    let mut heave = Agreement::new("CasADi c vs c with heave folded into g");
    let mut power_worst = (0.0f64, 0usize);
    const EPS: f64 = 1e-5;
    for (i, x) in samples.iter().enumerate() {
        let e = casadi_eval(plain, x);
        let closed = Eval {
            m: checks::mass_matrix_closed_form(x),
            c: e.c,
        };
        closed_m.add(i, &e, &closed);
        variants.add(i, &e, &casadi_eval(cse, x));
        let rest = checks::at_rest(x);
        let g = Eval::vector(casadi_eval(plain, &rest).c);
        closed_g.add(i, &g, &Eval::vector(checks::gravity_closed_form(&rest)));
        heave.add(i, &e, &casadi_eval(plain, &checks::heave_as_gravity(x)));
        let still = checks::ship_still(x);
        let err = checks::power_balance(
            &still,
            &casadi_eval(plain, &still),
            &casadi_eval(plain, &rest),
            &casadi_eval(plain, &checks::moved(&still, -EPS)),
            &casadi_eval(plain, &checks::moved(&still, EPS)),
            EPS,
        );
        let err = if err.is_nan() { f64::INFINITY } else { err };
        if err > power_worst.0 {
            power_worst = (err, i);
        }
    }
    let a = closed_m.report(0..9, TOL);
    let b = closed_g.report(9..12, TOL);
    let mut c = variants.report(0..12, TOL) & heave.report(0..12, TOL);
    for variant in [Variant::PlainAvx2, Variant::CseAvx2] {
        if let Some(mut f) = Casadi::new(variant) {
            let label = format!("crane_casadi vs {} (-mavx2)", variant.name());
            let mut same = Agreement::new(label);
            for (i, x) in samples.iter().enumerate() {
                same.add(i, &casadi_eval(plain, x), &casadi_eval(&mut f, x));
            }
            c &= same.report(0..12, TOL);
        }
    }
    // Central differences: truncation and rounding allow about 1e-8 here.
    let d = power_worst.0 <= FD_TOL;
    println!(
        "  {:<44} {:>5} samples, max rel. error {:.2e}  {}",
        "CasADi q'.c_v = q'.(dM/dt).q'/2, ship still",
        samples.len(),
        power_worst.0,
        if d {
            "ok".to_string()
        } else {
            format!(
                "DISAGREE (worst at sample {}; tolerance {FD_TOL:.0e})",
                power_worst.1
            )
        }
    );
    a && b && c && d
}

fn print_stats(stats: &[Stats]) {
    println!(
        "  {:<48} {:>9} {:>9} {:>9}",
        "ns per call (median of runs)", "median", "min", "max"
    );
    for s in stats {
        println!(
            "  {:<48} {:>9.1} {:>9.1} {:>9.1}",
            s.name,
            s.median(),
            s.min(),
            s.max()
        );
    }
}

fn find<'a>(stats: &'a [Stats], name: &str) -> Option<&'a Stats> {
    stats.iter().find(|s| s.name == name)
}

const OURS_MC: &str = "ours: mass_matrix + bias";
const OURS_ACC: &str = "ours: accelerations";
const OURS_MCB: &str = "ours: mass_matrix_and_bias";
const OURS_M: &str = "ours: mass_matrix alone";
const OURS_C: &str = "ours: bias alone";
const CAS_PLAIN: &str = "casadi C: crane_casadi (M + c)";
const CAS_CSE: &str = "casadi C: crane_casadi_cse (M + c)";
const CAS_PLAIN_AVX2: &str = "casadi C -mavx2: crane_casadi (M + c)";
const CAS_CSE_AVX2: &str = "casadi C -mavx2: crane_casadi_cse (M + c)";
/// Every timed CasADi variant of M + c; the target is judged against the fastest.
const CASADI: [(&str, Variant); 4] = [
    (CAS_PLAIN, Variant::Plain),
    (CAS_CSE, Variant::Cse),
    (CAS_PLAIN_AVX2, Variant::PlainAvx2),
    (CAS_CSE_AVX2, Variant::CseAvx2),
];
const TRIG_FLOOR: &str = "reference: sin_cos of theta, delta, phi, psi";
const CAS_ACC: &str = "casadi C (cse) M + c, then LU solve (nalgebra)";

/// Runs the benchmark. Err when there was nothing to time, or when a check failed (the
/// figures are then still printed).
pub fn run(opt: Options) -> Result<(), String> {
    println!("eom benchmark: crane M + c and accelerations, ns per call");
    println!(
        "  {} pre-generated varied inputs (seed {:#x}), {} runs of ~{} ms per contender, \
         interleaved; median of runs",
        opt.n,
        opt.seed,
        opt.timing.runs,
        opt.timing.run_time.as_millis()
    );
    let samples = samples::generate(opt.n, opt.seed);
    let mut ok = true;

    match crate::peer_report::load() {
        Ok(r) => crate::peer_report::print_crane(&r),
        Err(e) => println!("CasADi peer report not read ({e})"),
    }

    let mut peers = match (Casadi::new(Variant::Plain), Casadi::new(Variant::Cse)) {
        (Some(plain), Some(cse)) => Some((plain, cse)),
        _ => {
            println!("NOTE: {}", crate::PEER_HELP);
            None
        }
    };

    println!(
        "checks before timing (tolerance {TOL:.0e} relative; {FD_TOL:.0e} where finite differences are used):"
    );
    if let Some((plain, cse)) = peers.as_mut() {
        ok &= check_peer(&samples, plain, cse);
    }
    ok &= check_ours(&samples, peers.as_mut().map(|p| &mut p.1));

    let mut contenders: Vec<Contender<'_>> = Vec::new();
    add_ours(&mut contenders, &samples);
    // Each timed CasADi contender owns its function object and work arrays.
    for (name, variant) in CASADI {
        if let Some(mut f) = Casadi::new(variant) {
            let xs = samples.clone();
            contenders.push(Contender::new(name, xs.len(), move || {
                let (mut m, mut c) = ([0.0; 9], [0.0; 3]);
                for x in &xs {
                    f.eval(black_box(x), &mut m, &mut c);
                    black_box((&mut m, &mut c));
                }
                m[0] + c[0]
            }));
        }
    }
    if let Some(mut f) = Casadi::new(Variant::Cse) {
        let xs = samples.clone();
        contenders.push(Contender::new(CAS_ACC, xs.len(), move || {
            let mut acc = 0.0;
            for x in &xs {
                let e = casadi_eval(&mut f, black_box(x));
                if let Some(a) = solve(&e, x.f_y) {
                    acc += black_box(a)[1];
                }
            }
            acc
        }));
    }
    if !contenders.is_empty() {
        // Not a peer: the trig that any M + c needs once, to read the figures against.
        let xs = samples.clone();
        contenders.push(Contender::new(TRIG_FLOOR, xs.len(), move || {
            let mut acc = 0.0;
            for x in &xs {
                let x = black_box(x);
                for a in [x.q[1], x.q[2], x.s[3], x.s[6]] {
                    let (s, c) = a.sin_cos();
                    acc += s * c;
                }
            }
            acc
        }));
    }
    if contenders.is_empty() {
        return Err("nothing to time: neither our generated code nor the peer is built".into());
    }

    let stats = timing::measure(&mut contenders, opt.timing);
    drop(contenders);
    print_stats(&stats);
    print_ratios(&stats);
    if ok {
        Ok(())
    } else {
        Err("a check before timing failed (see above)".into())
    }
}

fn print_ratios(stats: &[Stats]) {
    if !peer::AVAILABLE {
        return;
    }
    let ours: Vec<&Stats> = [OURS_MC, OURS_MCB]
        .iter()
        .filter_map(|n| find(stats, n))
        .collect();
    if ours.is_empty() {
        return;
    }
    println!("ratios CasADi / ours: median of per-round ratios (> 1 means ours is faster):");
    for o in &ours {
        let mut worst: Option<f64> = None;
        for (name, _) in CASADI {
            if let Some(p) = find(stats, name) {
                let r = timing::paired_ratio(p, o);
                worst = Some(worst.map_or(r, |b: f64| b.min(r)));
                let (rmed, rmin) = (p.median() / o.median(), p.min() / o.min());
                println!(
                    "  {name:<42} / {:<28}: {r:5.2}x (of medians {rmed:.2}x, of minima {rmin:.2}x)",
                    o.name
                );
            }
        }
        if let Some(b) = worst {
            println!(
                "  target (3x against the fastest CasADi variant) for {}: {:.2}x, {}",
                o.name,
                b,
                if b >= 3.0 { "met" } else { "NOT met" }
            );
        }
    }
    if let (Some(a), Some(p)) = (find(stats, OURS_ACC), find(stats, CAS_ACC)) {
        println!(
            "  {CAS_ACC} / {OURS_ACC}: {:.2}x (of medians {:.2}x, of minima {:.2}x)",
            timing::paired_ratio(p, a),
            p.median() / a.median(),
            p.min() / a.min()
        );
    }
}

#[cfg(harbor_crane)]
fn check_ours(samples: &[Sample], peer: Option<&mut Casadi>) -> bool {
    use crate::ours::{self, OurSample};
    let Some(cse) = peer else {
        println!("  ours vs CasADi: skipped (peer missing)");
        return true;
    };
    let mut mc = Agreement::new("ours (mass_matrix, bias) vs CasADi (M, c)");
    let mut mcb = Agreement::new("ours mass_matrix_and_bias vs CasADi (M, c)");
    let mut acc = Agreement::new("ours accelerations vs LU of CasADi's M, c");
    acc.names[9..12].copy_from_slice(&["y''", "theta''", "delta''"]);
    let mut failed = 0usize;
    for (i, x) in samples.iter().enumerate() {
        let o = OurSample::from(x);
        let e = casadi_eval(cse, x);
        mc.add(i, &ours::eval(&o), &e);
        mcb.add(i, &ours::eval_combined(&o), &e);
        match (ours::accelerations(&o), solve(&e, x.f_y)) {
            (Some(a), Some(b)) => acc.add(i, &Eval::vector(a.into()), &Eval::vector(b.into())),
            _ => failed += 1,
        }
    }
    let a = mc.report(0..12, TOL) & mcb.report(0..12, TOL);
    let b = acc.report(9..12, TOL);
    if failed > 0 {
        println!("  accelerations failed (ours or LU) on {failed} samples");
    }
    a && b && failed == 0
}

#[cfg(not(harbor_crane))]
fn check_ours(_samples: &[Sample], _peer: Option<&mut Casadi>) -> bool {
    println!(
        "  ours: not built (generated/src/crane.rs missing: run `cargo xtask regen`); \
         timing the peer alone"
    );
    true
}

#[cfg(harbor_crane)]
fn add_ours<'a>(contenders: &mut Vec<Contender<'a>>, samples: &[Sample]) {
    use crate::ours::OurSample;
    use harbor_eom::crane;
    let xs: Vec<OurSample> = samples.iter().map(OurSample::from).collect();
    let ys = xs.clone();
    let (ms_src, cs_src, bs) = (xs.clone(), xs.clone(), xs.clone());
    contenders.push(Contender::new(OURS_MC, xs.len(), move || {
        for x in &xs {
            let x = black_box(x);
            let m = crane::mass_matrix(&x.p, &x.q, &x.s);
            let c = crane::bias(&x.p, &x.q, &x.q_d, &x.s);
            black_box((m, c));
        }
        0.0
    }));

    contenders.push(Contender::new(OURS_MCB, bs.len(), move || {
        for x in &bs {
            let x = black_box(x);
            black_box(crane::mass_matrix_and_bias(&x.p, &x.q, &x.q_d, &x.s));
        }
        0.0
    }));
    // The two halves apart, to see where the time of M + c goes.
    let ms = ms_src;
    contenders.push(Contender::new(OURS_M, ms.len(), move || {
        for x in &ms {
            let x = black_box(x);
            black_box(crane::mass_matrix(&x.p, &x.q, &x.s));
        }
        0.0
    }));
    let cs = cs_src;
    contenders.push(Contender::new(OURS_C, cs.len(), move || {
        for x in &cs {
            let x = black_box(x);
            black_box(crane::bias(&x.p, &x.q, &x.q_d, &x.s));
        }
        0.0
    }));
    contenders.push(Contender::new(OURS_ACC, ys.len(), move || {
        let mut acc = 0.0;
        for x in &ys {
            let x = black_box(x);
            if let Ok(a) = crane::accelerations(&x.p, &x.q, &x.q_d, &x.s, &x.u) {
                acc += black_box(a)[1];
            }
        }
        acc
    }));
}

#[cfg(not(harbor_crane))]
fn add_ours(_contenders: &mut Vec<Contender<'_>>, _samples: &[Sample]) {}
