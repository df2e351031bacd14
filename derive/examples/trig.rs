//! Micro-benchmark of the emitted sine-and-cosine kernel against `f64::sin_cos`, for four
//! angles at once (two sway angles within +-60 deg, two small ones within +-0.2 rad, as the
//! four angles of the project's `eom` benchmark), ns per set of four.
//!
//! `cargo run --release -p derive --example trig -- [--runs R] [--run-ms MS]`
//!
//! 4096 pre-drawn angle sets (theta, delta within +-60 deg, phi, psi within +-0.2 rad, as in
//! the `eom` benchmark); the contenders run interleaved in a rotating order, each run
//! calibrated to about `--run-ms`; the figure is the median over `--runs` runs.

use std::hint::black_box;
use std::time::Instant;

type Pass = Box<dyn FnMut() -> f64>;

fn angles(n: usize) -> Vec<[f64; 4]> {
    let mut state = 0x5eed_u64;
    let mut unit = move || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let sway = 60f64.to_radians();
    (0..n)
        .map(|_| {
            [
                sway * (2.0 * unit() - 1.0),
                sway * (2.0 * unit() - 1.0),
                0.2 * (2.0 * unit() - 1.0),
                0.2 * (2.0 * unit() - 1.0),
            ]
        })
        .collect()
}

fn contender(xs: &[[f64; 4]], f: impl Fn([f64; 4]) -> ([f64; 4], [f64; 4]) + 'static) -> Pass {
    let xs = xs.to_vec();
    Box::new(move || {
        let mut acc = 0.0;
        for x in &xs {
            let (s, c) = f(*black_box(x));
            black_box((&s, &c));
            acc += s[0] * c[1] + s[2] * c[3];
        }
        acc
    })
}

fn time(pass: &mut Pass, passes: usize) -> f64 {
    let start = Instant::now();
    for _ in 0..passes {
        black_box(pass());
    }
    start.elapsed().as_secs_f64()
}

fn arg(args: &[String], name: &str, default: usize) -> usize {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .map(|v| v.parse().expect("a whole number"))
        .unwrap_or(default)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let runs = arg(&args, "--runs", 31);
    let run_s = arg(&args, "--run-ms", 20) as f64 * 1e-3;
    let xs = angles(4096);
    let mut contenders: Vec<(&str, Pass)> = vec![
        (
            "std: f64::sin_cos x 4",
            contender(&xs, |x| {
                let r = x.map(f64::sin_cos);
                (r.map(|p| p.0), r.map(|p| p.1))
            }),
        ),
        (
            "kernel: sin_cos x 4",
            contender(&xs, |x| {
                let r = x.map(derive::sin_cos);
                (r.map(|p| p.0), r.map(|p| p.1))
            }),
        ),
        ("kernel: sin_cos_n::<4>", contender(&xs, derive::sin_cos_n)),
    ];
    let passes: Vec<usize> = contenders
        .iter_mut()
        .map(|(_, p)| {
            time(p, 2);
            let one = time(p, 3) / 3.0;
            ((run_s / one.max(1e-9)).ceil() as usize).max(1)
        })
        .collect();
    let n = contenders.len();
    let mut ns: Vec<Vec<f64>> = vec![Vec::new(); n];
    for r in 0..runs {
        for k in 0..n {
            let i = (k + r) % n;
            let t = time(&mut contenders[i].1, passes[i]);
            ns[i].push(t * 1e9 / (passes[i] * xs.len()) as f64);
        }
    }
    println!("sin and cos of four angles, ns per set of four ({runs} runs, median [min, max]):");
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let mut medians = Vec::new();
    for ((name, _), v) in contenders.iter().zip(ns.iter_mut()) {
        let m = median(v);
        medians.push(m);
        println!("  {name:<24} {m:6.2}  [{:.2}, {:.2}]", v[0], v[v.len() - 1]);
    }
    println!(
        "  std / kernel: {:.1}x (scalar calls), {:.1}x (sin_cos_n)",
        medians[0] / medians[1],
        medians[0] / medians[2]
    );
}
