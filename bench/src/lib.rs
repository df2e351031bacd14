//! Benchmarks of the generated equations of motion (`harbor-eom`) against peers.
//!
//! The peer is CasADi's generated C for the same M and c (see `peer/casadi_crane.py`),
//! compiled by `build.rs` when `peer/out/crane_casadi.c` exists (`cfg(peer_casadi)`).
//! The peer of the linearization is CasADi's C for A, B, E and for the residual's partial
//! derivatives (`peer/out/crane_casadi_lin.c`, `cfg(peer_casadi_lin)`).
//! The binaries are `eom` (M + c and accelerations, ns per call), `linearization`
//! (`linearization` and `jacobians`, ns per call) and `derive_scaling` (derive + emit time
//! for a chain of K links, ours beside the peers).

pub mod checks;
pub mod eom;
pub mod lin;
pub mod lin_peer;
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
