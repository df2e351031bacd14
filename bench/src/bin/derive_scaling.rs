//! `cargo run --release -p bench --bin derive_scaling -- [--kmax K] [--limit S] [--repeat R]`
//!
//! Derive + emit time against model size, for a chain of K links under the trolley
//! (K = 1 is the paper's crane): ours (`model::chain(k)`, Lagrange's method, Rust emission;
//! one fresh process per K and repeat, at most `--limit` seconds each) beside what the
//! peers measured (`peer/casadi_crane.py`, `peer/sympy_crane.py`, in peer/out/peer.json).

use std::collections::BTreeMap;
use std::time::Duration;

use bench::peer_report;
use bench::scaling::{self, OursRow, Outcome};

struct Options {
    kmax: usize,
    limit: Duration,
    repeat: usize,
}

fn parse(args: &[String]) -> Result<Options, String> {
    let mut o = Options {
        kmax: 12,
        limit: Duration::from_secs(60),
        repeat: 3,
    };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut value = |name: &str| -> Result<u64, String> {
            let v = it.next().ok_or_else(|| format!("{name} needs a value"))?;
            v.parse().map_err(|e| format!("{name} {v}: {e}"))
        };
        match a.as_str() {
            "--kmax" => o.kmax = value("--kmax")? as usize,
            "--limit" => o.limit = Duration::from_secs(value("--limit")?),
            "--repeat" => o.repeat = (value("--repeat")? as usize).max(1),
            "-h" | "--help" => {
                return Err(
                    "options: --kmax K (12) --limit SECONDS_PER_K (60) --repeat R (3)".into(),
                );
            }
            _ => {}
        }
    }
    Ok(o)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Ours for K = 1..kmax; stops at the first K that times out or fails.
fn measure_ours(opt: &Options) -> (Vec<OursRow>, Option<String>) {
    let exe = match std::env::current_exe() {
        Ok(e) => e,
        Err(e) => return (Vec::new(), Some(format!("current_exe: {e}"))),
    };
    let mut rows = Vec::new();
    for k in 1..=opt.kmax {
        let mut runs = Vec::new();
        for r in 0..opt.repeat {
            match scaling::run_child(&exe, k, opt.limit) {
                Outcome::Done(row) => {
                    let slow = row.derive_s + row.emit_s > 2.0;
                    runs.push(row);
                    // A slow K is timed once: its spread is small against its size.
                    if slow && r == 0 {
                        break;
                    }
                }
                Outcome::TimedOut(d) => {
                    return (
                        rows,
                        Some(format!("K={k}: stopped after {} s", d.as_secs())),
                    );
                }
                Outcome::Failed(e) => return (rows, Some(format!("K={k}: {e}"))),
            }
        }
        let mut row = runs[0].clone();
        row.derive_s = median(runs.iter().map(|r| r.derive_s).collect());
        row.emit_s = median(runs.iter().map(|r| r.emit_s).collect());
        row.module_s = median(runs.iter().map(|r| r.module_s).collect());
        eprintln!(
            "ours K={k:2}: derive {:.3} s, emit M + c {:.3} s (whole module {:.3} s more), \
             M + c {} arithmetic, {} sin/cos after cse",
            row.derive_s, row.emit_s, row.module_s, row.arithmetic, row.trig
        );
        rows.push(row);
    }
    (rows, None)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if let Some(i) = args.iter().position(|a| a == "--ours-one") {
        let k = args.get(i + 1).and_then(|v| v.parse().ok()).unwrap_or(1);
        println!("{}", scaling::run_one(k));
        return;
    }
    let opt = match parse(&args) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };

    let report = peer_report::load();
    let (casadi, sympy, version) = match &report {
        Ok(r) => (
            peer_report::chain(r),
            peer_report::sympy_chain(r),
            format!(
                "CasADi {} / SymPy {}",
                r["casadi_version"].as_str().unwrap_or("?"),
                r["sympy"]["sympy_version"].as_str().unwrap_or("not run")
            ),
        ),
        Err(e) => {
            println!("peers: not read ({e}); {}", bench::PEER_HELP);
            (Vec::new(), Vec::new(), String::from("peers missing"))
        }
    };
    let (ours, stopped) = measure_ours(&opt);

    let casadi: BTreeMap<u64, _> = casadi.into_iter().map(|r| (r.k, r)).collect();
    let sympy: BTreeMap<u64, _> = sympy.into_iter().map(|r| (r.k, r)).collect();
    println!(
        "derive + emit, chain of K links (n = 2K + 1 coordinates); ours: median of fresh \
         processes; peers: {version}"
    );
    println!(
        "{:>3} {:>3} | {:>9} {:>9} {:>8} {:>6} | {:>9} {:>9} {:>8} {:>8} | {:>9} {:>9}",
        "K",
        "n",
        "ours der",
        "ours emit",
        "arith",
        "trig",
        "cas der",
        "cas emit",
        "instr",
        "cse inst",
        "sympy d+e",
        "sym ops"
    );
    let kmax = opt.kmax as u64;
    for k in 1..=kmax {
        let o = ours.iter().find(|r| r.k as u64 == k);
        let c = casadi.get(&k);
        let s = sympy.get(&k);
        if o.is_none() && c.is_none() && s.is_none() {
            continue;
        }
        let ms = |v: f64| format!("{:.1} ms", v * 1e3);
        let dash = || "-".to_string();
        println!(
            "{:>3} {:>3} | {:>9} {:>9} {:>8} {:>6} | {:>9} {:>9} {:>8} {:>8} | {:>9} {:>9}",
            k,
            2 * k + 1,
            o.map_or_else(dash, |o| ms(o.derive_s)),
            o.map_or_else(dash, |o| ms(o.emit_s)),
            o.map_or_else(dash, |o| o.arithmetic.to_string()),
            o.map_or_else(dash, |o| o.trig.to_string()),
            c.map_or_else(dash, |c| format!("{:.1} ms", c.derive_ms)),
            c.map_or_else(dash, |c| format!("{:.1} ms", c.emit_ms)),
            c.map_or_else(dash, |c| c.instructions.to_string()),
            c.map_or_else(dash, |c| c.cse_instructions.to_string()),
            s.map_or_else(dash, |s| format!("{:.2} s", s.derive_s + s.emit_s)),
            s.map_or_else(dash, |s| s.ops_after_cse.to_string()),
        );
    }
    println!(
        "ours: emit = mass_matrix_and_bias alone (M and c, as the peers emit); arith/trig = its \
         operations after CSE (sin_cos counts two); casadi: instructions of its SX function for \
         M + c, plain and with cse"
    );
    if let Some(s) = stopped {
        println!("ours stopped: {s}");
    }
}
