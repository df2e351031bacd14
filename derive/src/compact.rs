//! Compact trigonometric forms: the normal form's products recombined into sines and cosines
//! of angle sums and differences, and `cos^2 - 1` written as `-sin^2`.
//!
//! The normal form is canonical but long: `sin(delta) cos(psi) - cos(delta) sin(psi)` is two
//! terms where a textbook writes `sin(delta - psi)`. [`compact`] pairs such terms greedily, in
//! a deterministic order, until no pair is left; the value is unchanged.

use std::collections::HashMap;

use crate::expr::{Expr, Node};
use crate::rational::Rational;

/// A term as (factors sorted by structural order, coefficient).
type Term = (Vec<(Expr, i32)>, Rational);

#[derive(Clone, Copy, PartialEq, Eq)]
enum Trig {
    Sin,
    Cos,
}

/// `sin` or `cos` of a single symbol.
fn trig_of_symbol(e: Expr) -> Option<(Trig, Expr)> {
    match &*e.node() {
        Node::Sin(a) if a.as_symbol().is_some() => Some((Trig::Sin, *a)),
        Node::Cos(a) if a.as_symbol().is_some() => Some((Trig::Cos, *a)),
        _ => None,
    }
}

fn key(f: &[(Expr, i32)]) -> Vec<u32> {
    // Ids are used only to find equal factor lists; the order of the output does not depend
    // on them (terms are rebuilt by the canonical constructors).
    f.iter().flat_map(|(b, x)| [b.id(), *x as u32]).collect()
}

fn without(f: &[(Expr, i32)], drop: &[usize]) -> Vec<(Expr, i32)> {
    f.iter()
        .enumerate()
        .filter(|(i, _)| !drop.contains(i))
        .map(|(_, p)| *p)
        .collect()
}

/// The factor list `f` (canonical: sorted by the structural order, distinct bases) times
/// `extra^x`, canonical again: what `Expr::product_of` would give, without making the node
/// (the candidates' keys are only looked up).
fn with(f: &[(Expr, i32)], extra: Expr, x: i32) -> Vec<(Expr, i32)> {
    let mut v = f.to_vec();
    match v.binary_search_by(|(b, _)| b.structural_cmp(extra)) {
        Ok(i) => {
            v[i].1 += x;
            if v[i].1 == 0 {
                v.remove(i);
            }
        }
        Err(i) => v.insert(i, (extra, x)),
    }
    v
}

thread_local! {
    static CACHE: std::cell::RefCell<crate::hash::FastMap<Expr, Expr>> =
        std::cell::RefCell::new(Default::default());
}

/// Empties this thread's memo of [`compact`].
pub(crate) fn clear_cache() {
    CACHE.with(|c| *c.borrow_mut() = Default::default());
}

/// Recombine a normal-form sum into sines and cosines of sums and differences of angles.
/// Results are cached per expression (per thread).
pub fn compact(e: Expr) -> Expr {
    if let Some(r) = CACHE.with(|c| c.borrow().get(&e).copied()) {
        return r;
    }
    let r = compact_uncached(e);
    CACHE.with(|c| c.borrow_mut().insert(e, r));
    r
}

/// The live terms with an index from factor list to term positions. Merges remove two terms
/// and append one, so every term is looked at a bounded number of times.
struct Pool {
    terms: Vec<Option<Term>>,
    index: HashMap<Vec<u32>, Vec<usize>>,
}

impl Pool {
    fn push(&mut self, t: Term) -> usize {
        let i = self.terms.len();
        self.index.entry(key(&t.0)).or_default().push(i);
        self.terms.push(Some(t));
        i
    }

    fn remove(&mut self, i: usize) {
        if let Some((f, _)) = self.terms[i].take()
            && let Some(v) = self.index.get_mut(&key(&f))
        {
            v.retain(|&j| j != i);
        }
    }

    /// A live term other than `me` with this factor list and coefficient.
    fn partner(&self, k: &[u32], me: usize, want: Rational) -> Option<usize> {
        self.index
            .get(k)?
            .iter()
            .copied()
            .find(|&j| j != me && self.terms[j].as_ref().is_some_and(|t| t.1 == want))
    }
}

fn compact_uncached(e: Expr) -> Expr {
    let mut pool = Pool {
        terms: Vec::new(),
        index: HashMap::new(),
    };
    for (t, c) in e.terms() {
        pool.push((if t.is_one() { Vec::new() } else { t.factors() }, c));
    }
    // Terms are visited in order (the canonical order first, merged terms after), so the
    // merges chosen are deterministic.
    let mut i = 0;
    while i < pool.terms.len() {
        if let Some(t) = pool.terms[i].clone()
            && let Some((j, merged)) = find_merge(&pool, i, &t)
        {
            pool.remove(i);
            pool.remove(j);
            pool.push(merged);
        }
        i += 1;
    }
    Expr::sum_of(
        pool.terms
            .into_iter()
            .flatten()
            .map(|(f, c)| (Expr::product_of(f), c)),
    )
}

/// A partner of term `i` and the merged term, if any rule applies.
fn find_merge(pool: &Pool, i: usize, term: &Term) -> Option<(usize, Term)> {
    let (f, c) = (&term.0, term.1);
    // cos(a)^k * R - R  ->  -sin(a)^2 cos(a)^(k-2) R
    for (p, &(b, x)) in f.iter().enumerate() {
        if x >= 2
            && let Some((Trig::Cos, a)) = trig_of_symbol(b)
        {
            let mut rest = f.clone();
            rest[p].1 -= 2;
            rest.retain(|f| f.1 != 0);
            if let Some(j) = pool.partner(&key(&rest), i, -c) {
                return Some((j, (with(&rest, a.sin(), 2), -c)));
            }
        }
    }
    // Pairs of trig factors of two different angles.
    for p in 0..f.len() {
        for q in 0..f.len() {
            if p == q || f[p].1 != 1 || f[q].1 != 1 {
                continue;
            }
            let (Some((tp, a)), Some((tq, b))) = (trig_of_symbol(f[p].0), trig_of_symbol(f[q].0))
            else {
                continue;
            };
            if a == b || a.structural_cmp(b) != std::cmp::Ordering::Less {
                continue;
            }
            let rest = without(f, &[p, q]);
            // The partner has the other functions of both angles.
            let flip = |t: Trig, x: Expr| match t {
                Trig::Sin => x.cos(),
                Trig::Cos => x.sin(),
            };
            let pk = key(&with(&with(&rest, flip(tp, a), 1), flip(tq, b), 1));
            for sign in [Rational::ONE, Rational::MINUS_ONE] {
                let Some(j) = pool.partner(&pk, i, c * sign) else {
                    continue;
                };
                let plus = sign == Rational::ONE;
                let merged = match (tp, tq) {
                    // sin a cos b + s cos a sin b = sin(a + s b);
                    // cos a sin b + s sin a cos b = s sin(a + s b).
                    (Trig::Sin, Trig::Cos) | (Trig::Cos, Trig::Sin) => {
                        let arg = if plus { a + b } else { a - b };
                        let coeff = if tp == Trig::Sin { c } else { c * sign };
                        let (t, k) = arg.sin().split_coeff();
                        (with(&rest, t, 1), coeff * k)
                    }
                    // cos a cos b + s sin a sin b = cos(a - s b);
                    // sin a sin b + s cos a cos b = s cos(a - s b).
                    (Trig::Cos, Trig::Cos) | (Trig::Sin, Trig::Sin) => {
                        let arg = if plus { a - b } else { a + b };
                        let coeff = if tp == Trig::Cos { c } else { c * sign };
                        (with(&rest, arg.cos(), 1), coeff)
                    }
                };
                return Some((j, merged));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trig::simplify;

    #[test]
    fn recombines_angle_differences() {
        let d = Expr::parameter("delta");
        let p = Expr::parameter("psi");
        let k = Expr::parameter("k");
        let e = simplify(k * (d - p).sin() + (d - p).cos());
        assert_eq!(compact(e), k * (d - p).sin() + (d - p).cos());
        let f = simplify(Expr::int(3) * (d + p).cos());
        assert_eq!(compact(f), Expr::int(3) * (d + p).cos());
    }

    #[test]
    fn cos_squared_minus_one_is_minus_sin_squared() {
        let a = Expr::parameter("phi");
        let y = Expr::parameter("y");
        let e = simplify(y * a.cos().powi(2) - y);
        assert_eq!(compact(e), -(y * a.sin().powi(2)));
    }
}
