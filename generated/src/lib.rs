//! Generated equations (not yet generated).
