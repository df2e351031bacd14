//! Build script of the benchmarks.
//!
//! * If the CasADi peer's C code exists (`peer/out/crane_casadi.c`, written by
//!   `peer/setup.sh`), compile it at -O3 and set `cfg(peer_casadi)`. Otherwise build
//!   without it: the binaries then say that the peer is missing and how to produce it.
//!   On x86-64 also compile a renamed copy at -O3 -mavx2 and set `cfg(peer_casadi_avx2)`.
//! * Likewise for the peer of the linearization (`peer/out/crane_casadi_lin.c`):
//!   `cfg(peer_casadi_lin)`, and `cfg(peer_casadi_lin_avx2)` for its -mavx2 copy.
//! * If the generated crane module exists (`generated/src/crane.rs`, written by
//!   `cargo xtask regen`), set `cfg(harbor_crane)`, so that the CasADi side can be built
//!   and checked alone before the generated code is there.

use std::path::Path;

/// Compiles CasADi's C file `src` at -O3 as library `lib`; on x86-64 also a copy with the
/// exported names prefixed `crane_casadi_avx2` (for `crane_casadi`) at -O3 -mavx2, as our
/// generated code runs in AVX2 where the CPU has it (no -mfma, so that gcc contracts
/// nothing into fused multiply-adds, as neither side does at baseline). Returns whether the
/// copy was built.
fn compile_peer(src: &Path, lib: &str) -> bool {
    cc::Build::new()
        .file(src)
        .opt_level(3)
        // The code CasADi emits has unused helpers and parameters.
        .warnings(false)
        .compile(lib);
    if std::env::var("CARGO_CFG_TARGET_ARCH").as_deref() != Ok("x86_64") {
        return false;
    }
    let text = std::fs::read_to_string(src).expect("peer C is readable");
    let avx2 = lib.replacen("crane_casadi", "crane_casadi_avx2", 1);
    let out = Path::new(&std::env::var("OUT_DIR").expect("OUT_DIR is set by cargo"))
        .join(format!("{avx2}.c"));
    std::fs::write(&out, text.replace("crane_casadi", "crane_casadi_avx2"))
        .expect("OUT_DIR is writable");
    cc::Build::new()
        .file(&out)
        .opt_level(3)
        .flag("-mavx2")
        .warnings(false)
        .compile(&avx2);
    true
}

fn main() {
    println!("cargo::rustc-check-cfg=cfg(peer_casadi)");
    println!("cargo::rustc-check-cfg=cfg(peer_casadi_avx2)");
    println!("cargo::rustc-check-cfg=cfg(peer_casadi_lin)");
    println!("cargo::rustc-check-cfg=cfg(peer_casadi_lin_avx2)");
    println!("cargo::rustc-check-cfg=cfg(harbor_crane)");

    let manifest = std::env::var("CARGO_MANIFEST_DIR").expect("CARGO_MANIFEST_DIR is set by cargo");
    let manifest = Path::new(&manifest);

    // A missing path makes cargo rerun this script on every build, which is cheap here;
    // once the file exists it reruns only when the file changes.
    let peer_c = manifest.join("peer/out/crane_casadi.c");
    println!("cargo::rerun-if-changed={}", peer_c.display());
    let generated_src = manifest.join("../generated/src");
    println!("cargo::rerun-if-changed={}", generated_src.display());

    if peer_c.is_file() {
        println!("cargo::rustc-cfg=peer_casadi");
        if compile_peer(&peer_c, "crane_casadi") {
            println!("cargo::rustc-cfg=peer_casadi_avx2");
        }
    }
    let lin_c = manifest.join("peer/out/crane_casadi_lin.c");
    println!("cargo::rerun-if-changed={}", lin_c.display());
    if lin_c.is_file() {
        println!("cargo::rustc-cfg=peer_casadi_lin");
        if compile_peer(&lin_c, "crane_casadi_lin") {
            println!("cargo::rustc-cfg=peer_casadi_lin_avx2");
        }
    }
    // No warning when the peer is absent (the usual case on CI): the binaries say it.

    if generated_src.join("crane.rs").is_file() {
        println!("cargo::rustc-cfg=harbor_crane");
    }
}
