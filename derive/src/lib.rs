//! A symbolic engine made for Lagrangian mechanics.
//!
//! Expressions ([`Expr`]) are hash-consed and canonical; [`simplify`] brings them to an exact
//! trigonometric normal form; [`diff`] and [`dt`] differentiate; a [`System`] declares a
//! model (energies, forces, dissipation, loads) and [`LagrangesMethod`] forms
//! `M(q, s) q'' + c(q, q', s, s', s'') = f`; [`emit_crate`] writes a standalone Rust crate of
//! any set of systems, checked for unbound names before anything is written.
#![warn(missing_docs)]

mod calculus;
mod expr;
mod rational;
mod render;
mod trig;

pub use calculus::{diff, dt, eval, subs};
pub use expr::{Expr, Node, Symbol, SymbolKind, arena_len};
pub use rational::Rational;
pub use render::{common_factor, latex, latex_symbol, markdown};
pub use trig::{MAX_ANGLE_MULTIPLE, equivalent, simplify};
mod codegen;
mod compact;
mod emit;
mod factor;
mod hash;
mod kernel;
mod lagrange;
mod names;
mod resolve;
pub mod runtime;
mod system;

pub use codegen::{
    CrateSpec, FunctionStats, GeneratedCrate, GeneratedFile, Module, emit_common, emit_crate,
    emit_mass_matrix_and_bias, emit_root, emit_system, emit_trig, header,
};
pub use compact::compact;
pub use emit::{Body, Lowering, OpCount, Output, format_file, lower, lower_in, tree_ops};
pub use factor::horner;
#[cfg(target_arch = "x86_64")]
pub use kernel::Avx2;
pub use kernel::{Baseline, Lanes, sin_cos, sin_cos_n, sin_cos_tokens};
pub use lagrange::{
    BiasParts, DynamicSymbol, EquationsOfMotion, LagrangesMethod, ResidualJacobians,
    energy_function, half,
};
pub use names::Names;
pub use system::{
    Coordinate, ForcingParts, Input, Load, ModelError, Notes, Parameter, Prescribed, System,
    valid_identifier,
};

/// Empties this thread's memo tables of [`simplify`], [`compact`] and [`horner`].
///
/// For tests and for memory: the tables only ever save work (results do not depend on them),
/// so a test can clear them to check that a result is recomputed the same, and a long-running
/// program can clear them to release what they hold. Expressions stay valid (the arena of
/// nodes is not touched).
pub fn clear_caches() {
    trig::clear_cache();
    compact::clear_cache();
    factor::clear_cache();
}
