//! Simulation of the crane on the moving ship: integrators, scenario runs, statistics.

pub mod ode;
pub mod run;
pub mod smoother;
