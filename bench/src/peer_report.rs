//! The peer's own report, `peer/out/peer.json`, written by `peer/casadi_crane.py`:
//! its derive and emit times and operation counts.

use serde_json::Value;

/// Where `peer/setup.sh` writes the peer's output.
pub const OUT_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/peer/out");

/// The parsed report, or None (with the reason) when it is missing or unreadable.
pub fn load() -> Result<Value, String> {
    let path = format!("{OUT_DIR}/peer.json");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("peer/out/peer.json: {e}"))?;
    serde_json::from_str(&text).map_err(|e| format!("peer/out/peer.json: {e}"))
}

fn f(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or(f64::NAN)
}

fn u(v: &Value, key: &str) -> u64 {
    v[key].as_u64().unwrap_or(0)
}

/// One line of counts: instructions, arithmetic, sin/cos.
pub fn counts_line(c: &Value) -> String {
    format!(
        "{} instructions, {} arithmetic, {} sin/cos",
        u(c, "n_instructions"),
        u(c, "arithmetic"),
        u(c, "sin_cos")
    )
}

/// Prints what the peer reported for the crane (K = 1).
pub fn print_crane(r: &Value) {
    let c = &r["crane"];
    println!(
        "CasADi {} (SX, C codegen; C compiled by build.rs at -O3):",
        r["casadi_version"].as_str().unwrap_or("?")
    );
    println!(
        "  derive {:.2} ms, emit C {:.2} ms",
        f(c, "derive_s") * 1e3,
        f(c, "emit_s") * 1e3
    );
    println!("  crane_casadi:     {}", counts_line(&c["counts"]));
    println!("  crane_casadi_cse: {}", counts_line(&c["cse"]["counts"]));
}

/// One row of the chain table.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainRow {
    pub k: u64,
    pub n_coordinates: u64,
    pub derive_ms: f64,
    pub emit_ms: f64,
    pub instructions: u64,
    pub arithmetic: u64,
    pub sin_cos: u64,
    pub cse_derive_ms: f64,
    pub cse_instructions: u64,
    pub cse_arithmetic: u64,
    pub cse_sin_cos: u64,
}

/// The chain-of-K-links rows of the report.
pub fn chain(r: &Value) -> Vec<ChainRow> {
    r["chain"]
        .as_array()
        .map(|rows| {
            rows.iter()
                .map(|v| ChainRow {
                    k: u(v, "k"),
                    n_coordinates: u(v, "n_coordinates"),
                    derive_ms: f(v, "derive_s") * 1e3,
                    emit_ms: f(v, "emit_s") * 1e3,
                    instructions: u(&v["counts"], "n_instructions"),
                    arithmetic: u(&v["counts"], "arithmetic"),
                    sin_cos: u(&v["counts"], "sin_cos"),
                    cse_derive_ms: f(v, "cse_derive_s") * 1e3,
                    cse_instructions: u(&v["cse_counts"], "n_instructions"),
                    cse_arithmetic: u(&v["cse_counts"], "arithmetic"),
                    cse_sin_cos: u(&v["cse_counts"], "sin_cos"),
                })
                .collect()
        })
        .unwrap_or_default()
}

/// One row of SymPy's chain table (derive + emit only).
#[derive(Clone, Debug, PartialEq)]
pub struct SympyRow {
    pub k: u64,
    pub derive_s: f64,
    pub emit_s: f64,
    pub ops_before_cse: u64,
    pub ops_after_cse: u64,
}

/// SymPy's rows, if `sympy_crane.py` ran.
pub fn sympy_chain(r: &Value) -> Vec<SympyRow> {
    r["sympy"]["chain"]
        .as_array()
        .map(|rows| {
            rows.iter()
                .map(|v| SympyRow {
                    k: u(v, "k"),
                    derive_s: f(v, "derive_s"),
                    emit_s: f(v, "emit_s"),
                    ops_before_cse: u(v, "ops_before_cse"),
                    ops_after_cse: u(v, "ops_after_cse"),
                })
                .collect()
        })
        .unwrap_or_default()
}

/// Prints what the peer reported for the crane's linearization and partial derivatives.
pub fn print_linearization(r: &Value) {
    let l = &r["linearization"];
    if l.is_null() {
        println!("CasADi peer report has no linearization (re-run bench/peer/setup.sh)");
        return;
    }
    println!(
        "CasADi {} (SX, C codegen; C compiled by build.rs at -O3):",
        r["casadi_version"].as_str().unwrap_or("?")
    );
    for key in ["lin", "jac"] {
        let e = &l[key];
        println!(
            "  {}: derive {:.2} ms (cse {:.2} ms), emit C {:.2} ms",
            e["function"].as_str().unwrap_or("?"),
            f(e, "derive_s") * 1e3,
            f(&e["cse"], "derive_s") * 1e3,
            f(e, "emit_s") * 1e3
        );
        println!("    plain: {}", counts_line(&e["counts"]));
        println!("    cse:   {}", counts_line(&e["cse"]["counts"]));
    }
}
