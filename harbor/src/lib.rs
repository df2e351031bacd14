//! Sea, ship motion and simulation of the mobile harbor crane.

pub mod config;
pub mod control;
pub mod limits;
pub mod linear;
pub mod plot;
pub mod sea;
pub mod ship;
pub mod sim;
