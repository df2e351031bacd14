//! Crane models (work in progress).
