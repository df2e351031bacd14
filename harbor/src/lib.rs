//! Sea, ship motion and simulation of the mobile harbor crane.
