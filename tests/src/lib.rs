//! An independent numerical oracle for the equations of motion of the ship-mounted crane,
//! and the support the property tests of `harbor-eom` need.
//!
//! The oracle starts from the paper's definitions only: the transforms of eqs. (5)-(7) as
//! products of `Matrix4<f64>` ([`kinematics`]), the energies (10)-(11) and the Euler-Lagrange
//! residual `d/dt (dL/dq') - dL/dq` by finite differences of `L` ([`crane`], error model in
//! [`fd`]). It shares no code and no expansion with the symbolic engine or the generated
//! crate, and it covers the free trolley, the held trolley and a hanging chain of `K` links.
//! Its own unit tests pin it to closed forms: the corrected mass matrix of the paper, the
//! spherical and the planar double pendulum, heave acceleration acting as gravity.
//!
//! The property tests of the generated crate are in `tests/`:
//!
//! * `equations.rs`: `M q'' + c - f` against the oracle's residual (1000 random cases), the
//!   parts of `c`, the solve, the mass matrix, the typed errors, and corruptions of the
//!   generated equations and of the oracle that the comparison must detect;
//! * `energy.rs`: conservation of `T + U` in calm water over 100 s with the integrators of
//!   [`integrate`], its convergence order, and the energy balance
//!   `dh/dt = -dL/dt|explicit + f.q'` on a ship moving as [`ship::SineShip`].
//!
//! Run them with `cargo test -p harbor-tests`; `-- --nocapture` prints the measured error
//! ratios, drifts and orders.

pub mod crane;
pub mod fd;
pub mod integrate;
pub mod kinematics;
pub mod ship;

pub use crane::{Crane, Link, Trolley};
pub use kinematics::{Hoist, Prescribed, ShipState};
