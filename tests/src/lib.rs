//! Independent numerical oracle (work in progress).
