//! An independent numerical oracle for the equations of motion of the ship-mounted crane,
//! and the support the property tests of `harbor-eom` need.
//!
//! The oracle starts from the paper's definitions only: the transforms of eqs. (5)-(7) as
//! products of `Matrix4<f64>` ([`kinematics`]), the energies (10)-(11) and the Euler-Lagrange
//! residual `d/dt (dL/dq') - dL/dq - Q` by finite differences of `L` ([`crane`], error model
//! in [`fd`]). It shares no code and no expansion with the symbolic engine or the generated
//! crate. It covers:
//!
//! * the ship in all six motions (surge, sway, heave, roll, pitch, yaw:
//!   `T_n^s = Trans(x_s, y_s, z) Rot(z, chi) Rot(y, psi) Rot(x, phi)`, [`ShipState`]), the
//!   paper's three being the case of zero surge, sway and yaw, to the bit;
//! * the rope length prescribed in time with its rate and acceleration ([`Hoist`],
//!   [`Prescribed`]), or the crane's own constant length;
//! * Rayleigh's dissipation `D = b/2 (theta'^2 + delta'^2)` ([`Crane::damping`]) and the
//!   trolley force `f_y`, as generalized forces of its own ([`Crane::generalized_forces`]:
//!   virtual work and `-dD/dq'`);
//! * the free trolley, the held trolley and a hanging chain of `K` links.
//!
//! Its own unit tests pin it to closed forms: the corrected mass matrix of the paper, the
//! spherical and the planar double pendulum, heave acceleration acting as gravity, surge and
//! sway accelerations acting as a tilt of gravity, the rotating frame of a yawing ship
//! (centrifugal force along the boom, Coriolis force on the load), the pendulum of varying
//! length, the damping forces, and d'Alembert's form of Lagrange's equations written out by
//! hand for a level ship that translates and yaws with the rope hoisted and the sway damped
//! (also at accelerations to 2000 rad/s^2, where the time step shrinks).
//!
//! The property tests of the generated crate are in `tests/`:
//!
//! * `equations.rs`: `M q'' + c - f` of `crane` and `crane_held` against the oracle's
//!   residual (1000 random cases), the parts of `c`, the solve, the mass matrix, the typed
//!   errors, and corruptions of the generated equations and of the oracle that the comparison
//!   must detect;
//! * `crane6.rs`: the same for `crane6` (six ship motions, hoisting, damping; the oracle's own
//!   damping and force), its reduction to `crane`, and corruptions of its damping, hoisting,
//!   surge, sway and yaw terms;
//! * `energy.rs`: conservation of `T + U` in calm water over 100 s with the integrators of
//!   [`integrate`], its convergence order, and the energy balance
//!   `dh/dt = -dL/dt|explicit + f.q'` on a ship moving as [`ship::SineShip`];
//! * `energy6.rs`: for `crane6`, `d(T + U)/dt = -2D + f_y y'` in calm water (conserved
//!   without damping, decaying with it), the balance `dh/dt = -dL/dt|explicit + Q.q'` with the
//!   ship in six motions and the rope hoisted ([`ship::SineMotion`]), and the held swing as
//!   the damped linear pendulum;
//! * `linearization.rs`: the emitted linearizations of the three models (free, and with the
//!   trolley held) against finite differences of `accelerations`, closed forms at the still
//!   equilibrium (spherical pendulum, trolley-pendulum pair, damping), held coordinates,
//!   lookup by name, and the `Model` trait's typed errors (dimension, non-finite, overflow);
//! * `lanes.rs`: the AVX2 and baseline lanes give the same bits; `chain.rs`: the engine's
//!   K-link chain against the oracle's.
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
