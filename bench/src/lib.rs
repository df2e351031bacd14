//! Benchmarks of the generated equations of motion (`harbor-eom`) against peers.
//!
//! The peer is CasADi's generated C for the same M and c (see `peer/casadi_crane.py`),
//! compiled by `build.rs` when `peer/out/crane_casadi.c` exists (`cfg(peer_casadi)`).
//! The binaries are `eom` (M + c and accelerations, ns per call) and `derive_scaling`
//! (derive + emit time for a chain of K links, ours beside the peers).

pub mod checks;
pub mod eom;
#[cfg(harbor_crane)]
pub mod ours;
pub mod peer;
pub mod peer_report;
pub mod samples;
pub mod scaling;
pub mod timing;

/// How to produce the CasADi peer, printed when it is missing.
pub const PEER_HELP: &str = "the CasADi peer is missing (bench/peer/out/crane_casadi.c): \
run `bench/peer/setup.sh` (it makes a venv in bench/peer/out/venv, pip-installs casadi and \
writes the C code and peer.json), then run this benchmark again (build.rs compiles the C)";
