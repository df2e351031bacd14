//! Factoring a normal-form polynomial for evaluation: a greedy multivariate Horner scheme.
//!
//! The normal form is a flat sum of monomials, which is exact and canonical but costly to
//! evaluate. [`horner`] pulls out, again and again, the factor shared by the most terms
//! (ties broken by the structural order, so the result is deterministic): `m_p l (...)` comes
//! out first when every term carries `m_p l`. The value is unchanged; only the shape is.

use std::cmp::Ordering;

use crate::expr::Expr;
use crate::rational::Rational;

type Term = (Vec<(Expr, i32)>, Rational);

thread_local! {
    static CACHE: std::cell::RefCell<crate::hash::FastMap<Expr, Expr>> =
        std::cell::RefCell::new(Default::default());
}

/// Empties this thread's memo of [`horner`].
pub(crate) fn clear_cache() {
    CACHE.with(|c| *c.borrow_mut() = Default::default());
}

/// The expression rewritten as nested products and sums with fewer operations. Results are
/// cached per expression (per thread).
pub fn horner(e: Expr) -> Expr {
    if let Some(r) = CACHE.with(|c| c.borrow().get(&e).copied()) {
        return r;
    }
    let r = horner_uncached(e);
    CACHE.with(|c| c.borrow_mut().insert(e, r));
    r
}

fn horner_uncached(e: Expr) -> Expr {
    let terms: Vec<Term> = e
        .terms()
        .into_iter()
        .map(|(t, c)| {
            let f = if t.is_one() { Vec::new() } else { t.factors() };
            (f, c)
        })
        .collect();
    build(terms)
}

fn product(f: &[(Expr, i32)]) -> Expr {
    Expr::product_of(f.iter().copied())
}

fn build(mut terms: Vec<Term>) -> Expr {
    if terms.len() <= 1 {
        return Expr::sum_of(terms.iter().map(|(f, c)| (product(f), *c)));
    }
    // A common numeric factor is pulled out first: 2 a + 2 b = 2 (a + b).
    let g = common_coefficient(&terms);
    if !g.is_one() {
        for t in &mut terms {
            t.1 = t.1 / g;
        }
        return Expr::sum_of([(build(terms), g)]);
    }
    // The base (with positive exponent) that occurs in the most terms; ties go to the first
    // in the structural order, so the choice does not depend on the map's iteration order.
    let mut counts: crate::hash::FastMap<Expr, usize> = Default::default();
    for (f, _) in &terms {
        for &(b, x) in f {
            if x > 0 {
                *counts.entry(b).or_insert(0) += 1;
            }
        }
    }
    let mut best: Option<(Expr, usize)> = None;
    for (&b, &n) in &counts {
        let better = match best {
            None => true,
            Some((bb, bn)) => n > bn || (n == bn && b.structural_cmp(bb) == Ordering::Less),
        };
        if better {
            best = Some((b, n));
        }
    }
    let Some((base, _)) = best.filter(|&(_, n)| n >= 2) else {
        return Expr::sum_of(terms.iter().map(|(f, c)| (product(f), *c)));
    };
    let (mut with, mut without) = (Vec::new(), Vec::new());
    for (f, c) in terms {
        if let Some(i) = f.iter().position(|(fb, x)| *fb == base && *x > 0) {
            let mut f = f;
            f[i].1 -= 1;
            if f[i].1 == 0 {
                f.remove(i);
            }
            with.push((f, c));
        } else {
            without.push((f, c));
        }
    }
    let inner = build(with);
    let factored = nest(base, inner);
    if without.is_empty() {
        factored
    } else {
        Expr::sum_of([(factored, Rational::ONE), (build(without), Rational::ONE)])
    }
}

/// `base * inner`, kept as a product node even when `inner` is a sum.
fn nest(base: Expr, inner: Expr) -> Expr {
    if inner.is_one() {
        return base;
    }
    // A scaled inner form `c t` keeps its coefficient outside: c * (base * t).
    let (t, c) = inner.split_coeff();
    Expr::sum_of([(Expr::product_of([(base, 1), (t, 1)]), c)])
}

fn common_coefficient(terms: &[Term]) -> Rational {
    fn gcd(a: i128, b: i128) -> i128 {
        if b == 0 { a.abs() } else { gcd(b, a % b) }
    }
    let mut num = 0i128;
    let mut den = 0i128;
    for (_, c) in terms {
        num = gcd(num, c.numer());
        den = gcd(den, c.denom());
    }
    // Only pull out a factor that makes every coefficient an integer or keeps the sign
    // positive-leading; the gcd of numerators over the lcm of denominators would do, but the
    // simple gcd(num)/gcd(den) is exact when all denominators are equal, the common case.
    let all_same_den = terms.iter().all(|(_, c)| c.denom() == den);
    let g = if all_same_den {
        Rational::from_parts(num, den)
    } else {
        Rational::from_parts(num, 1)
    };
    if terms.iter().all(|(_, c)| c.is_negative()) {
        -g
    } else {
        g
    }
}
