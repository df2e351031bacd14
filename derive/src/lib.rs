//! A symbolic engine made for Lagrangian mechanics.
//!
//! Expressions ([`Expr`]) are hash-consed and canonical; [`simplify`] brings them to an exact
//! trigonometric normal form; [`diff`] and [`dt`] differentiate; [`LagrangesMethod`] forms
//! `M(q, s) q'' + c(q, q', s, s', s'') = f`; [`emit`] writes Rust through `syn`.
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
pub use trig::{equivalent, simplify};
mod codegen;
mod compact;
mod emit;
mod factor;
mod hash;
mod kernel;
mod lagrange;
mod system;

pub use codegen::{
    FunctionStats, HEADER, Module, emit_mass_matrix_and_bias, emit_root, emit_system, emit_trig,
};
pub use compact::compact;
pub use emit::{Body, Lowering, OpCount, Output, format_file, lower, tree_ops};
pub use factor::horner;
#[cfg(target_arch = "x86_64")]
pub use kernel::Avx2;
pub use kernel::{Baseline, Lanes, sin_cos, sin_cos_n, sin_cos_tokens};
pub use lagrange::{
    BiasParts, DynamicSymbol, EquationsOfMotion, LagrangesMethod, energy_function, half,
};
pub use system::{Coordinate, Input, Parameter, System};
