//! `cargo run --release -p bench --bin derive_scaling`
//!
//! Derive + emit time against model size, for a chain of K links under the trolley
//! (K = 1 is the paper's crane). Only the peers' side exists so far: it prints what
//! `peer/casadi_crane.py` and `peer/sympy_crane.py` measured (peer/out/peer.json). Our side waits for the derive
//! engine's API (derive a chain model, emit Rust, time both).

use bench::peer_report;

fn main() {
    let report = match peer_report::load() {
        Ok(r) => r,
        Err(e) => {
            eprintln!("derive_scaling: {e}");
            eprintln!("{}", bench::PEER_HELP);
            std::process::exit(1);
        }
    };
    let rows = peer_report::chain(&report);
    println!(
        "derive + emit scaling, chain of K links; peer CasADi {} (SX), median wall times",
        report["casadi_version"].as_str().unwrap_or("?")
    );
    println!(
        "{:>3} {:>4} | {:>10} {:>10} {:>8} {:>8} {:>7} | {:>10} {:>8} {:>8} {:>7}",
        "K",
        "n",
        "derive ms",
        "emit C ms",
        "instr",
        "arith",
        "sin/cos",
        "cse der ms",
        "instr",
        "arith",
        "sin/cos"
    );
    for r in &rows {
        println!(
            "{:>3} {:>4} | {:>10.2} {:>10.2} {:>8} {:>8} {:>7} | {:>10.2} {:>8} {:>8} {:>7}",
            r.k,
            r.n_coordinates,
            r.derive_ms,
            r.emit_ms,
            r.instructions,
            r.arithmetic,
            r.sin_cos,
            r.cse_derive_ms,
            r.cse_instructions,
            r.cse_arithmetic,
            r.cse_sin_cos
        );
    }
    let sym = peer_report::sympy_chain(&report);
    if sym.is_empty() {
        println!("sympy: not run (bench/peer/setup.sh without SKIP_SYMPY=1)");
    } else {
        println!(
            "peer SymPy {} (expand, trigsimp of M, cse, C printer), wall times of one run",
            report["sympy"]["sympy_version"].as_str().unwrap_or("?")
        );
        println!(
            "{:>3} | {:>10} {:>8} {:>12} {:>10}",
            "K", "derive s", "emit s", "ops", "after cse"
        );
        for r in &sym {
            println!(
                "{:>3} | {:>10.2} {:>8.2} {:>12} {:>10}",
                r.k, r.derive_s, r.emit_s, r.ops_before_cse, r.ops_after_cse
            );
        }
    }
    println!("ours: not measured yet (the derive engine's API for a chain model is pending)");
}
