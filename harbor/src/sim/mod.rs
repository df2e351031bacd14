//! Simulation of the crane on the moving ship: integrators, the plant (any generated model
//! behind one interface), hoisting, scenario runs, statistics.

pub mod control;
pub mod hoist;
pub mod input;
pub mod linearize;
pub mod measured;
pub mod ode;
pub mod output;
pub mod paper;
pub mod plant;
pub mod run;
pub mod scenario;
pub mod smoother;
pub mod study;
