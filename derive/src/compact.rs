//! Compact trigonometric forms: the normal form's products recombined into sines and cosines
//! of angle sums and differences, and `cos^2 - 1` written as `-sin^2`.
//!
//! The normal form is canonical but long: `sin(delta) cos(psi) - cos(delta) sin(psi)` is two
//! terms where the paper writes `sin(delta - psi)`. [`compact`] pairs such terms greedily, in
//! a deterministic order, until no pair is left; the value is unchanged.

use std::collections::BTreeMap;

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

fn with(f: &[(Expr, i32)], extra: Expr, x: i32) -> Vec<(Expr, i32)> {
    let mut v = f.to_vec();
    v.push((extra, x));
    // Re-canonicalize through the constructor.
    Expr::product_of(v).factors()
}

/// Recombine a normal-form sum into sines and cosines of sums and differences of angles.
pub fn compact(e: Expr) -> Expr {
    let mut terms: Vec<Term> = e
        .terms()
        .into_iter()
        .map(|(t, c)| (if t.is_one() { Vec::new() } else { t.factors() }, c))
        .collect();
    loop {
        if !pair_once(&mut terms) {
            break;
        }
    }
    Expr::sum_of(terms.into_iter().map(|(f, c)| (Expr::product_of(f), c)))
}

/// Find and merge one pair; false when none is left.
fn pair_once(terms: &mut Vec<Term>) -> bool {
    // Index of every term by its factor list, for partner look-up.
    let mut index: BTreeMap<Vec<u32>, Vec<usize>> = BTreeMap::new();
    for (i, (f, _)) in terms.iter().enumerate() {
        index.entry(key(f)).or_default().push(i);
    }
    for i in 0..terms.len() {
        let (f, c) = terms[i].clone();
        // cos(a)^k * R - R  ->  -sin(a)^2 cos(a)^(k-2) R
        for (p, &(b, x)) in f.iter().enumerate() {
            if x >= 2
                && let Some((Trig::Cos, a)) = trig_of_symbol(b)
            {
                let mut rest = f.clone();
                rest[p].1 -= 2;
                let rest = Expr::product_of(rest).factors();
                let rest_key = key(&rest);
                if let Some(j) = partner(&index, &rest_key, i, terms, -c) {
                    let merged = with(&rest, a.sin(), 2);
                    replace(terms, i, j, (merged, -c));
                    return true;
                }
            }
        }
        // Pairs of trig factors of two different angles.
        for p in 0..f.len() {
            for q in 0..f.len() {
                if p == q || f[p].1 != 1 || f[q].1 != 1 {
                    continue;
                }
                let (Some((tp, a)), Some((tq, b))) =
                    (trig_of_symbol(f[p].0), trig_of_symbol(f[q].0))
                else {
                    continue;
                };
                if a == b || a.structural_cmp(b) != std::cmp::Ordering::Less {
                    continue;
                }
                let rest = without(&f, &[p, q]);
                // The partner has the other functions of both angles.
                let flip = |t: Trig, x: Expr| match t {
                    Trig::Sin => x.cos(),
                    Trig::Cos => x.sin(),
                };
                let partner_f = with(&with(&rest, flip(tp, a), 1), flip(tq, b), 1);
                let pk = key(&partner_f);
                for sign in [Rational::ONE, Rational::MINUS_ONE] {
                    let Some(j) = partner(&index, &pk, i, terms, c * sign) else {
                        continue;
                    };
                    // sin a cos b + s cos a sin b = sin(a + s b)
                    // cos a cos b - s sin a sin b = cos(a + s b)
                    let plus = sign == Rational::ONE;
                    let merged = match (tp, tq) {
                        (Trig::Sin, Trig::Cos) | (Trig::Cos, Trig::Sin) => {
                            // this term: sin a cos b (or cos a sin b, then the roles swap).
                            let (arg, coeff) = if tp == Trig::Sin {
                                (if plus { a + b } else { a - b }, c)
                            } else {
                                // cos a sin b + s sin a cos b = s (sin a cos b + s cos a sin b)
                                (if plus { a + b } else { a - b }, c * sign)
                            };
                            let s = arg.sin();
                            let (t, k) = s.split_coeff();
                            (with(&rest, t, 1), coeff * k)
                        }
                        (Trig::Cos, Trig::Cos) | (Trig::Sin, Trig::Sin) => {
                            // cos a cos b + s' sin a sin b with s' = sign (from this term's view)
                            let (arg, coeff) = if tp == Trig::Cos {
                                (if plus { a - b } else { a + b }, c)
                            } else {
                                (if plus { a - b } else { a + b }, c * sign)
                            };
                            (with(&rest, arg.cos(), 1), coeff)
                        }
                    };
                    replace(terms, i, j, merged);
                    return true;
                }
            }
        }
    }
    false
}

fn partner(
    index: &BTreeMap<Vec<u32>, Vec<usize>>,
    k: &[u32],
    me: usize,
    terms: &[Term],
    want: Rational,
) -> Option<usize> {
    index
        .get(k)?
        .iter()
        .copied()
        .find(|&j| j != me && terms[j].1 == want)
}

fn replace(terms: &mut Vec<Term>, i: usize, j: usize, merged: Term) {
    let (lo, hi) = if i < j { (i, j) } else { (j, i) };
    terms.remove(hi);
    terms[lo] = merged;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trig::simplify;

    #[test]
    fn recombines_the_papers_angle_differences() {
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
