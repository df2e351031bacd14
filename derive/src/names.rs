//! The names bound in one emitted function.
//!
//! Every name the emitter makes (the function's arguments, sines and cosines, CSE bindings,
//! shared products) is taken from one [`Names`] per function, which already holds every
//! symbol of the model: a name that is taken is never handed out again, whatever made it.
//! A clash is resolved deterministically by a numeric suffix (`c_delta` -> `c_delta_2`), so
//! the same model always gives the same text.

use std::collections::BTreeSet;

/// One scope of bound names.
#[derive(Clone, Debug, Default)]
pub struct Names {
    taken: BTreeSet<String>,
}

impl Names {
    /// An empty scope.
    pub fn new() -> Names {
        Names::default()
    }

    /// A scope holding `names` (the model's symbols: they keep their own names).
    pub fn with_reserved<I: IntoIterator<Item = String>>(names: I) -> Names {
        Names {
            taken: names.into_iter().collect(),
        }
    }

    /// Whether `name` is bound.
    pub fn is_taken(&self, name: &str) -> bool {
        self.taken.contains(name)
    }

    /// Binds `preferred` if it is free, else the first free `preferred_2`, `preferred_3`, ...
    /// (skipping suffixes that are themselves taken), and returns the name bound.
    pub fn fresh(&mut self, preferred: &str) -> String {
        let name = if self.taken.contains(preferred) {
            (2..)
                .map(|k| format!("{preferred}_{k}"))
                .find(|n| !self.taken.contains(n))
                .expect("an unbounded sequence has a free name")
        } else {
            preferred.to_string()
        };
        self.taken.insert(name.clone());
        name
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clashes_get_the_first_free_suffix() {
        let mut n = Names::with_reserved(["c_delta".to_string(), "c_delta_2".to_string()]);
        assert_eq!(n.fresh("s_delta"), "s_delta");
        assert_eq!(n.fresh("c_delta"), "c_delta_3");
        assert_eq!(n.fresh("c_delta"), "c_delta_4");
        assert_eq!(n.fresh("s_delta"), "s_delta_2");
        assert!(n.is_taken("c_delta_3"));
    }
}
