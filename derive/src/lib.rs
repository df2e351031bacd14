//! Symbolic engine (work in progress).
