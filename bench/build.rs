//! Build script of the benchmarks.
//!
//! * If the CasADi peer's C code exists (`peer/out/crane_casadi.c`, written by
//!   `peer/setup.sh`), compile it at -O3 and set `cfg(peer_casadi)`. Otherwise build
//!   without it: the binaries then say that the peer is missing and how to produce it.
//! * If the generated crane module exists (`generated/src/crane.rs`, written by
//!   `cargo xtask regen`), set `cfg(harbor_crane)`, so that the CasADi side can be built
//!   and checked alone before the generated code is there.

use std::path::Path;

fn main() {
    println!("cargo::rustc-check-cfg=cfg(peer_casadi)");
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
        cc::Build::new()
            .file(&peer_c)
            .opt_level(3)
            // The code CasADi emits has unused helpers and parameters.
            .warnings(false)
            .compile("crane_casadi");
        println!("cargo::rustc-cfg=peer_casadi");
    }
    // No warning when the peer is absent (the usual case on CI): the binaries say it.

    if generated_src.join("crane.rs").is_file() {
        println!("cargo::rustc-cfg=harbor_crane");
    }
}
