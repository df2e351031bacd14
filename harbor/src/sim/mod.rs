//! Simulation of the crane on the moving ship: integrators, scenario runs, statistics.

pub mod eom;
pub mod measured;
pub mod ode;
pub mod output;
pub mod paper;
pub mod run;
pub mod scenario;
pub mod smoother;
