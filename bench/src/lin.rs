//! The `linearization` benchmark: the crane's state-space matrices A, B, E (and, apart, the
//! residual's partial derivatives they are made of), ours against CasADi's C, on the same
//! pre-generated varied inputs in the same run.
//!
//! Order: generate samples (those of `eom`); check the peer against central differences of
//! its own accelerations and against its own M and c, its variants against each other,
//! and ours against the peer; then time everything interleaved and print ns per call
//! (median of runs) and the ratios CasADi / ours.

use std::hint::black_box;

use crate::checks::EntryAgreement;
use crate::eom::Options;
use crate::lin_peer::{self, JacOut, Kind, LinOut, LinPeer};
use crate::peer::Variant;
use crate::samples::{self, Sample};
use crate::timing::{self, Contender, Stats};

/// Relative agreement required before timing.
pub const TOL: f64 = 1e-9;
/// Tolerance of the check against central differences.
pub const FD_TOL: f64 = 1e-6;
/// The floor of the relative error, as a fraction of the largest entry of its group in the
/// same sample: for A, B and E the same row (the derivatives of one acceleration), for the
/// partial derivatives of the residual the same block (M, c - f, each derivative), as the
/// `eom` benchmark does for M and c.
pub const FLOOR: f64 = 1e-3;

/// How to produce the peer of the linearization, printed when it is missing.
pub const LIN_PEER_HELP: &str = "the CasADi peer of the linearization is missing \
(bench/peer/out/crane_casadi_lin.c): run `bench/peer/setup.sh` (SKIP_SYMPY=1 is enough \
here), then run this benchmark again (build.rs compiles the C)";

const OURS_LIN: &str = "ours: linearization";
const OURS_LIN_STATIC: &str = "ours: linearization_static (no heap)";
const OURS_JAC: &str = "ours: jacobians alone";
const OURS_JAC_STATIC: &str = "ours: jacobians_static alone (no heap)";
const OURS_SOLVE_STATIC: &str = "ours: runtime linearize_static of given jacobians";

/// The contender's name of a CasADi function.
fn contender_name(kind: Kind, variant: Variant) -> String {
    let build = match variant {
        Variant::Plain | Variant::Cse => "casadi C",
        Variant::PlainAvx2 | Variant::CseAvx2 => "casadi C -mavx2",
    };
    let what = match kind {
        Kind::Lin => "A, B, E, q''",
        Kind::Jac => "partials of r",
    };
    format!("{build}: {} ({what})", lin_peer::name(kind, variant))
}

fn lin_of(f: &mut LinPeer, x: &Sample) -> LinOut {
    let mut o = LinOut::default();
    f.lin(x, &mut o);
    o
}

fn jac_of(f: &mut LinPeer, x: &Sample) -> JacOut {
    let mut o = JacOut::default();
    f.jac(x, &mut o);
    o
}

/// A variable of the linearization: a coordinate or rate (a column of A), the trolley force
/// (B) or an entry of s (a column of E0, E1 or E2).
#[derive(Clone, Copy)]
enum Var {
    Q(usize),
    QD(usize),
    Force,
    /// s = (z, z', z'', phi, phi', phi'', psi, psi', psi''): entry 3k + order is column k of
    /// E_order.
    S(usize),
}

impl Var {
    const ALL: [Var; 16] = [
        Var::Q(0),
        Var::Q(1),
        Var::Q(2),
        Var::QD(0),
        Var::QD(1),
        Var::QD(2),
        Var::Force,
        Var::S(0),
        Var::S(1),
        Var::S(2),
        Var::S(3),
        Var::S(4),
        Var::S(5),
        Var::S(6),
        Var::S(7),
        Var::S(8),
    ];

    fn of(self, x: &mut Sample) -> &mut f64 {
        match self {
            Var::Q(i) => &mut x.q[i],
            Var::QD(i) => &mut x.q_d[i],
            Var::Force => &mut x.f_y,
            Var::S(i) => &mut x.s[i],
        }
    }

    /// Where d x'_row / d(this) is in the outputs (column-major blocks of six rows).
    fn entry(self, out: &mut LinOut, row: usize) -> &mut f64 {
        match self {
            Var::Q(c) => &mut out.a[c * 6 + row],
            Var::QD(c) => &mut out.a[(3 + c) * 6 + row],
            Var::Force => &mut out.b[row],
            Var::S(i) => &mut out.e[i % 3][(i / 3) * 6 + row],
        }
    }
}

/// A, B, E of the peer by central differences of its own q'' (the lower rows), with the
/// upper rows d q'/d(...) as they must be: A's upper right the identity, all else zero.
/// Fourth-order differences, (q(-2h) - 8 q(-h) + 8 q(h) - q(2h)) / 12h with
/// h = 1e-3 max(1, |v|), which balances truncation (~h^4) against rounding (~1e-16 / h)
/// better than second order can (its h ~ 1e-5 rounds to ~1e-11 of q'' per unit of v).
fn central_differences(f: &mut LinPeer, x: &Sample) -> LinOut {
    let mut out = LinOut::default();
    for i in 0..3 {
        *Var::QD(i).entry(&mut out, i) = 1.0;
    }
    for var in Var::ALL {
        let v = *var.of(&mut x.clone());
        let h = 1e-3 * v.abs().max(1.0);
        let mut q_at = |t: f64| {
            let mut y = *x;
            *var.of(&mut y) = v + t * h;
            lin_of(f, &y).q_dd
        };
        let (qm2, qm1, qp1, qp2) = (q_at(-2.0), q_at(-1.0), q_at(1.0), q_at(2.0));
        for r in 0..3 {
            *var.entry(&mut out, 3 + r) =
                (qm2[r] - 8.0 * qm1[r] + 8.0 * qp1[r] - qp2[r]) / (12.0 * h);
        }
    }
    out.q_dd = lin_of(f, x).q_dd;
    out
}

/// q'' by LU (nalgebra) of the peer's own M and c - f (of `crane_casadi_jac`).
fn q_dd_of(j: &JacOut) -> Option<[f64; 3]> {
    let m = nalgebra::Matrix3::from_column_slice(&j.m);
    let rhs = -nalgebra::Vector3::from_column_slice(&j.c_minus_f);
    m.lu().solve(&rhs).map(Into::into)
}

/// Checks the peer: against central differences of its own q'', its q'' against an LU
/// solve of its own M and c - f, and every variant against the plain one.
fn check_peer(samples: &[Sample]) -> bool {
    let (Some(mut lin), Some(mut jac)) = (
        LinPeer::new(Kind::Lin, Variant::Plain),
        LinPeer::new(Kind::Jac, Variant::Plain),
    ) else {
        return true;
    };
    let mut fd = EntryAgreement::new(
        "crane_casadi_lin vs central differences of its q''",
        LinOut::names(),
        FLOOR,
    );
    let mut lu = EntryAgreement::new(
        "crane_casadi_lin q'' vs LU of crane_casadi_jac's M, c - f",
        LinOut::names()[96..].to_vec(),
        FLOOR,
    );
    let mut failed = 0usize;
    for (i, x) in samples.iter().enumerate() {
        let l = lin_of(&mut lin, x);
        fd.add(i, &l.entries(), &central_differences(&mut lin, x).entries());
        match q_dd_of(&jac_of(&mut jac, x)) {
            Some(q_dd) => lu.add(i, &l.q_dd, &q_dd),
            None => failed += 1,
        }
    }
    let mut ok = fd.report(FD_TOL) & lu.report(TOL);
    if failed > 0 {
        println!("  LU of CasADi's M failed on {failed} samples");
        ok = false;
    }
    for kind in [Kind::Lin, Kind::Jac] {
        let names = match kind {
            Kind::Lin => LinOut::names(),
            Kind::Jac => JacOut::names(),
        };
        for variant in [Variant::Cse, Variant::PlainAvx2, Variant::CseAvx2] {
            let Some(mut f) = LinPeer::new(kind, variant) else {
                continue;
            };
            let label = format!(
                "{} vs {}",
                lin_peer::name(kind, Variant::Plain),
                lin_peer::name(kind, variant)
            );
            let mut same = EntryAgreement::new(label, names.clone(), FLOOR);
            for (i, x) in samples.iter().enumerate() {
                let (a, b) = match kind {
                    Kind::Lin => (lin_of(&mut lin, x).entries(), lin_of(&mut f, x).entries()),
                    Kind::Jac => (jac_of(&mut jac, x).entries(), jac_of(&mut f, x).entries()),
                };
                same.add(i, &a, &b);
            }
            ok &= same.report(TOL);
        }
    }
    ok
}

fn print_stats(stats: &[Stats]) {
    println!(
        "  {:<60} {:>9} {:>9} {:>9}",
        "ns per call (median of runs)", "median", "min", "max"
    );
    for s in stats {
        println!(
            "  {:<60} {:>9.1} {:>9.1} {:>9.1}",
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

/// Ratios of every CasADi function of `kind` to ours `name`; with `target`, whether ours
/// is at least that many times faster than the fastest of them.
fn print_ratios(stats: &[Stats], ours: &str, kind: Kind, target: Option<f64>) {
    let Some(o) = find(stats, ours) else {
        return;
    };
    let mut worst: Option<f64> = None;
    for variant in Variant::ALL {
        let name = contender_name(kind, variant);
        if let Some(p) = find(stats, &name) {
            let r = timing::paired_ratio(p, o);
            worst = Some(worst.map_or(r, |b: f64| b.min(r)));
            let (rmed, rmin) = (p.median() / o.median(), p.min() / o.min());
            println!(
                "  {name:<58} / {ours:<38}: {r:5.2}x (of medians {rmed:.2}x, of minima {rmin:.2}x)"
            );
        }
    }
    if let (Some(b), Some(t)) = (worst, target) {
        println!(
            "  target ({t}x against the fastest CasADi variant) for {ours}: {b:.2}x, {}",
            if b >= t { "met" } else { "NOT met" }
        );
    }
}

/// Runs the benchmark. Err when there was nothing to time, or when a check failed (the
/// figures are then still printed).
pub fn run(opt: Options) -> Result<(), String> {
    println!(
        "linearization benchmark: the crane's A, B, E and the residual's partials, ns per call"
    );
    println!(
        "  {} pre-generated varied inputs (seed {:#x}), {} runs of ~{} ms per contender, \
         interleaved; median of runs",
        opt.n,
        opt.seed,
        opt.timing.runs,
        opt.timing.run_time.as_millis()
    );
    let samples = samples::generate(opt.n, opt.seed);
    match crate::peer_report::load() {
        Ok(r) => crate::peer_report::print_linearization(&r),
        Err(e) => println!("CasADi peer report not read ({e})"),
    }
    if !lin_peer::AVAILABLE {
        println!("NOTE: {LIN_PEER_HELP}");
    }
    println!(
        "checks before timing (tolerance {TOL:.0e} relative, {FD_TOL:.0e} against central \
         differences; floor {FLOOR:.0e} of the largest entry of the same row of A, B, E, or of the same block \
         of the partial derivatives):"
    );
    let mut ok = check_peer(&samples);
    ok &= check_ours(&samples);
    ok &= check_static_paths(&samples);

    let mut contenders: Vec<Contender<'_>> = Vec::new();
    add_ours(&mut contenders, &samples);
    for kind in [Kind::Lin, Kind::Jac] {
        for variant in Variant::ALL {
            let Some(mut f) = LinPeer::new(kind, variant) else {
                continue;
            };
            let xs = samples.clone();
            let name = contender_name(kind, variant);
            contenders.push(match kind {
                Kind::Lin => Contender::new(name, xs.len(), move || {
                    let mut o = LinOut::default();
                    for x in &xs {
                        f.lin(black_box(x), &mut o);
                        black_box(&mut o);
                    }
                    o.a[0]
                }),
                Kind::Jac => Contender::new(name, xs.len(), move || {
                    let mut o = JacOut::default();
                    for x in &xs {
                        f.jac(black_box(x), &mut o);
                        black_box(&mut o);
                    }
                    o.m[0]
                }),
            });
        }
    }
    if contenders.is_empty() {
        return Err("nothing to time: neither our generated code nor the peer is built".into());
    }

    let stats = timing::measure(&mut contenders, opt.timing);
    drop(contenders);
    print_stats(&stats);
    if lin_peer::AVAILABLE {
        println!("ratios CasADi / ours: median of per-round ratios (> 1 means ours is faster):");
        print_ratios(&stats, OURS_LIN, Kind::Lin, Some(3.0));
        print_ratios(&stats, OURS_LIN_STATIC, Kind::Lin, Some(3.0));
        print_ratios(&stats, OURS_JAC, Kind::Lin, None);
        print_ratios(&stats, OURS_JAC, Kind::Jac, None);
        print_ratios(&stats, OURS_JAC_STATIC, Kind::Jac, None);
    }
    if ok {
        Ok(())
    } else {
        Err("a check before timing failed (see above)".into())
    }
}

/// Ours, three ways, entry by entry: `linearization` (the static path, assembled), the
/// dynamic path of the `Model` trait (`linearize` of `jacobians`) and `linearize_static`
/// of `jacobians_static`. The last two must agree bit for bit (the same operations in the
/// same order); the static path skips the mass terms where dM/dz is zero, which can change
/// only the sign of a zero, so it must agree with `==`.
#[cfg(harbor_crane)]
fn check_static_paths(samples: &[Sample]) -> bool {
    use crate::ours::OurSample;
    use harbor_eom::{Linearization, Model, crane};
    let entries = |l: &Linearization| -> Vec<f64> {
        let mut v: Vec<f64> = l.a.iter().chain(l.b.iter()).copied().collect();
        for e in &l.e {
            v.extend(e.iter());
        }
        v.extend(l.q_dd.iter());
        v
    };
    let (mut unequal, mut signed_zeros, mut bits, mut failed) = (0usize, 0usize, 0usize, 0usize);
    for x in samples {
        let o = OurSample::from(x);
        let dynamic = o.p.linearization(&x.q, &x.q_d, &x.s, &[x.f_y], &[false; 3]);
        let ours = crane::linearization(&o.p, &o.q, &o.q_d, &o.s, &o.u);
        let generic = harbor_eom::linearize_static(
            &crane::jacobians_static(&o.p, &o.q, &o.q_d, &o.s, &o.u),
            crane::MODEL,
            crane::SINGULAR,
        )
        .map(Linearization::from);
        let (Ok(dynamic), Ok(ours), Ok(generic)) = (dynamic, ours, generic) else {
            failed += 1;
            continue;
        };
        let (d, o, g) = (entries(&dynamic), entries(&ours), entries(&generic));
        for k in 0..d.len() {
            unequal += usize::from(o[k] != d[k]);
            signed_zeros += usize::from(o[k] == d[k] && o[k].to_bits() != d[k].to_bits());
            bits += usize::from(g[k].to_bits() != d[k].to_bits());
        }
    }
    let ok = unequal == 0 && bits == 0 && failed == 0;
    println!(
        "  {:<60} {:>5} samples: {unequal} entries differ, {signed_zeros} zeros differ in sign; \
         linearize_static of jacobians_static: {bits} entries differ in their bits  {}",
        "ours linearization (static path) vs the Model trait's",
        samples.len(),
        if ok { "ok" } else { "DISAGREE" }
    );
    if failed > 0 {
        println!("  ours: a linearization failed on {failed} samples");
    }
    ok
}

#[cfg(not(harbor_crane))]
fn check_static_paths(_samples: &[Sample]) -> bool {
    true
}

#[cfg(harbor_crane)]
fn check_ours(samples: &[Sample]) -> bool {
    use crate::ours::{self, OurSample};
    let (Some(mut lin), Some(mut jac)) = (
        LinPeer::new(Kind::Lin, Variant::Cse),
        LinPeer::new(Kind::Jac, Variant::Cse),
    ) else {
        println!("  ours vs CasADi: skipped (peer missing)");
        return true;
    };
    let mut l_agree = EntryAgreement::new(
        "ours linearization vs crane_casadi_lin_cse",
        LinOut::names(),
        FLOOR,
    );
    let mut j_agree = EntryAgreement::new(
        "ours jacobians vs crane_casadi_jac_cse",
        JacOut::names(),
        FLOOR,
    );
    let mut failed = 0usize;
    for (i, x) in samples.iter().enumerate() {
        let o = OurSample::from(x);
        match ours::linearization(&o) {
            Some(l) => l_agree.add(i, &l.entries(), &lin_of(&mut lin, x).entries()),
            None => failed += 1,
        }
        j_agree.add(
            i,
            &ours::jacobians(&o).entries(),
            &jac_of(&mut jac, x).entries(),
        );
    }
    let ok = l_agree.report(TOL) & j_agree.report(TOL);
    if failed > 0 {
        println!("  ours: linearization failed on {failed} samples");
    }
    ok && failed == 0
}

#[cfg(not(harbor_crane))]
fn check_ours(_samples: &[Sample]) -> bool {
    println!(
        "  ours: not built (generated/src/crane.rs missing: run `cargo xtask regen`); \
         timing the peer alone"
    );
    true
}

/// Our contenders. Each result is consumed as `black_box(&result)`, in place, as CasADi's
/// outputs are through `black_box(&mut buffer)`; the heap-backed results are then dropped,
/// which is part of their cost.
#[cfg(harbor_crane)]
fn add_ours<'a>(contenders: &mut Vec<Contender<'a>>, samples: &[Sample]) {
    use crate::ours::OurSample;
    use harbor_eom::crane;
    let xs: Vec<OurSample> = samples.iter().map(OurSample::from).collect();
    let (ys, zs, ws) = (xs.clone(), xs.clone(), xs.clone());
    contenders.push(Contender::new(OURS_LIN, xs.len(), move || {
        for x in &xs {
            let x = black_box(x);
            black_box(&crane::linearization(&x.p, &x.q, &x.q_d, &x.s, &x.u));
        }
        0.0
    }));
    contenders.push(Contender::new(OURS_JAC, ys.len(), move || {
        for x in &ys {
            let x = black_box(x);
            black_box(&crane::jacobians(&x.p, &x.q, &x.q_d, &x.s, &x.u));
        }
        0.0
    }));
    contenders.push(Contender::new(OURS_LIN_STATIC, zs.len(), move || {
        for x in &zs {
            let x = black_box(x);
            black_box(&crane::linearization_static(&x.p, &x.q, &x.q_d, &x.s, &x.u));
        }
        0.0
    }));
    // Where the time of linearization_static goes: the jacobians alone, and the generic
    // runtime's linearize_static of given jacobians (which the emitted function does not
    // call: it solves in the same function, in AVX2 lanes).
    let js: Vec<_> = ws
        .iter()
        .map(|x| crane::jacobians_static(&x.p, &x.q, &x.q_d, &x.s, &x.u))
        .collect();
    contenders.push(Contender::new(OURS_JAC_STATIC, ws.len(), move || {
        for x in &ws {
            let x = black_box(x);
            black_box(&crane::jacobians_static(&x.p, &x.q, &x.q_d, &x.s, &x.u));
        }
        0.0
    }));
    contenders.push(Contender::new(OURS_SOLVE_STATIC, js.len(), move || {
        for j in &js {
            let j = black_box(j);
            black_box(&harbor_eom::linearize_static(
                j,
                crane::MODEL,
                crane::SINGULAR,
            ));
        }
        0.0
    }));
}

#[cfg(not(harbor_crane))]
fn add_ours(_contenders: &mut Vec<Contender<'_>>, _samples: &[Sample]) {}
