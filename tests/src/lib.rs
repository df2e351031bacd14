//! An independent numerical oracle for the equations of motion of the ship-mounted crane,
//! and the support the property tests of `harbor-eom` need.
//!
//! The oracle starts from the paper's definitions only: the transforms of eqs. (5)-(7) as
//! products of `Matrix4<f64>` ([`kinematics`]), the energies (10)-(11) and the Euler-Lagrange
//! residual `d/dt (dL/dq') - dL/dq` by finite differences of `L` ([`crane`], error model in
//! [`fd`]). It shares no code and no expansion with the symbolic engine or the generated
//! crate.

pub mod crane;
pub mod fd;
pub mod integrate;
pub mod kinematics;
pub mod ship;

pub use crane::{Crane, Link, Trolley};
pub use kinematics::ShipState;
