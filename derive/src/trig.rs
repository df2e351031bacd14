//! The trigonometric normal form: exact simplification that always terminates.
//!
//! [`simplify`] expands an expression into a polynomial over *atoms* with exact rational
//! coefficients. The atoms are symbols (with integer, possibly negative, exponents), `sin` and
//! `cos` of single symbols, and any other irreducible node (a `sin` of a non-linear argument,
//! a negative power of a sum). Sines and cosines of integer combinations of symbols are
//! expanded by the angle-addition formulas into atoms of the single symbols, and every
//! product is reduced with `sin(a)^2 = 1 - cos(a)^2`, so each monomial carries `sin(a)` at most
//! to the first power. That reduction only lowers degrees, so it terminates, and since the
//! relations `sin(a)^2 + cos(a)^2 - 1` for distinct angles form a Groebner basis, the result is
//! a normal form: two polynomial expressions in sines and cosines are equal as functions
//! exactly when their normal forms are the same node. `M23 = 0` comes out as the literal zero.

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::rc::Rc;

use crate::expr::{Expr, Node};
use crate::rational::Rational;

/// A monomial: `(atom id, exponent)` pairs sorted by atom id (ids are only keys here; the
/// order of the output comes from the canonical constructors).
type Mono = Vec<(u32, i32)>;
/// A polynomial over atoms.
type Poly = BTreeMap<Mono, Rational>;

thread_local! {
    static SIMPLIFIED: RefCell<crate::hash::FastMap<Expr, Expr>> = RefCell::new(Default::default());
}

/// The trigonometric normal form of `e` (see the module documentation).
pub fn simplify(e: Expr) -> Expr {
    if let Some(r) = SIMPLIFIED.with(|m| m.borrow().get(&e).copied()) {
        return r;
    }
    let mut ctx = Ctx::default();
    let p = ctx.poly_of(e);
    let r = from_poly(&p);
    SIMPLIFIED.with(|m| {
        let mut m = m.borrow_mut();
        m.insert(e, r);
        m.insert(r, r);
    });
    r
}

/// Empties this thread's memo of [`simplify`].
pub(crate) fn clear_cache() {
    SIMPLIFIED.with(|m| *m.borrow_mut() = Default::default());
}

/// Whether `a` and `b` are equal as functions (their normal forms coincide).
pub fn equivalent(a: Expr, b: Expr) -> bool {
    simplify(a - b).is_zero()
}

fn from_poly(p: &Poly) -> Expr {
    Expr::sum_of(p.iter().map(|(mono, &c)| {
        (
            Expr::product_of(mono.iter().map(|&(a, x)| (Expr::from_id(a), x))),
            c,
        )
    }))
}

#[derive(Default)]
struct Ctx {
    memo: crate::hash::FastMap<Expr, Rc<Poly>>,
    /// For each `sin` atom, the id of the `cos` of the same argument.
    partner: crate::hash::FastMap<u32, Option<u32>>,
}

fn constant(q: Rational) -> Poly {
    let mut p = Poly::new();
    if !q.is_zero() {
        p.insert(Vec::new(), q);
    }
    p
}

fn atom(e: Expr, x: i32) -> Poly {
    let mut p = Poly::new();
    p.insert(vec![(e.id(), x)], Rational::ONE);
    p
}

fn add_into(acc: &mut Poly, mono: Mono, c: Rational) {
    if c.is_zero() {
        return;
    }
    match acc.entry(mono) {
        std::collections::btree_map::Entry::Occupied(mut o) => {
            let v = *o.get() + c;
            if v.is_zero() {
                o.remove();
            } else {
                *o.get_mut() = v;
            }
        }
        std::collections::btree_map::Entry::Vacant(v) => {
            v.insert(c);
        }
    }
}

fn mono_mul(a: &Mono, b: &Mono) -> Mono {
    let mut out = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        match a[i].0.cmp(&b[j].0) {
            std::cmp::Ordering::Less => {
                out.push(a[i]);
                i += 1;
            }
            std::cmp::Ordering::Greater => {
                out.push(b[j]);
                j += 1;
            }
            std::cmp::Ordering::Equal => {
                let x = a[i].1 + b[j].1;
                if x != 0 {
                    out.push((a[i].0, x));
                }
                i += 1;
                j += 1;
            }
        }
    }
    out.extend_from_slice(&a[i..]);
    out.extend_from_slice(&b[j..]);
    out
}

impl Ctx {
    fn cos_partner(&mut self, id: u32) -> Option<u32> {
        *self
            .partner
            .entry(id)
            .or_insert_with(|| match &*Expr::from_id(id).node() {
                Node::Sin(a) => Some(a.cos().id()),
                _ => None,
            })
    }

    /// Add `c * mono` to `acc`, reducing `sin(a)^k` (k >= 2) with `sin^2 = 1 - cos^2`.
    fn add_reduced(&mut self, acc: &mut Poly, mono: Mono, c: Rational) {
        let hit = mono.iter().enumerate().find_map(|(i, &(a, x))| {
            if x >= 2 {
                self.cos_partner(a).map(|cid| (i, cid))
            } else {
                None
            }
        });
        let Some((i, cid)) = hit else {
            add_into(acc, mono, c);
            return;
        };
        // s^x = s^(x-2) * (1 - c^2)
        let mut lowered = mono.clone();
        lowered[i].1 -= 2;
        if lowered[i].1 == 0 {
            lowered.remove(i);
        }
        let with_cos2 = mono_mul(&lowered, &vec![(cid, 2)]);
        self.add_reduced(acc, lowered, c);
        self.add_reduced(acc, with_cos2, -c);
    }

    fn mul(&mut self, a: &Poly, b: &Poly) -> Poly {
        let mut out = Poly::new();
        for (ma, &ca) in a {
            for (mb, &cb) in b {
                let m = mono_mul(ma, mb);
                self.add_reduced(&mut out, m, ca * cb);
            }
        }
        out
    }

    fn pow(&mut self, p: &Poly, n: u32) -> Poly {
        let mut acc = constant(Rational::ONE);
        for _ in 0..n {
            acc = self.mul(&acc, p);
        }
        acc
    }

    fn poly_of(&mut self, e: Expr) -> Rc<Poly> {
        if let Some(p) = self.memo.get(&e) {
            return p.clone();
        }
        let p = match &*e.node() {
            Node::Num(q) => constant(*q),
            Node::Sym(_) => atom(e, 1),
            Node::Add(terms) => {
                let mut acc = Poly::new();
                for &(t, c) in terms.iter() {
                    let pt = self.poly_of(t);
                    for (m, &ct) in pt.iter() {
                        add_into(&mut acc, m.clone(), ct * c);
                    }
                }
                acc
            }
            Node::Mul(factors) => {
                let mut acc = constant(Rational::ONE);
                for &(b, x) in factors.iter() {
                    let f = if x > 0 {
                        let pb = self.poly_of(b);
                        self.pow(&pb, x as u32)
                    } else {
                        self.negative_power(b, x)
                    };
                    acc = self.mul(&acc, &f);
                }
                acc
            }
            Node::Sin(a) => self.trig(*a, true),
            Node::Cos(a) => self.trig(*a, false),
        };
        let rc = Rc::new(p);
        self.memo.insert(e, rc.clone());
        rc
    }

    /// `b^x` for `x < 0`: a monomial inverts exactly; anything else is an atom.
    fn negative_power(&mut self, b: Expr, x: i32) -> Poly {
        let pb = self.poly_of(b);
        if pb.len() == 1 {
            let (m, c) = pb.iter().next().expect("one term");
            let all_symbols = m
                .iter()
                .all(|&(a, _)| matches!(&*Expr::from_id(a).node(), Node::Sym(_)));
            if all_symbols {
                let inv: Mono = m.iter().map(|&(a, xa)| (a, xa * x)).collect();
                let mut p = Poly::new();
                p.insert(inv, c.powi(x));
                return p;
            }
        }
        atom(from_poly(&pb), x)
    }

    /// `sin(arg)` (or `cos`): expanded by angle addition when `arg` is an integer
    /// combination of symbols, an atom otherwise.
    fn trig(&mut self, arg: Expr, is_sin: bool) -> Poly {
        let pa = self.poly_of(arg);
        let mut linear: Vec<(Expr, i64)> = Vec::new();
        let mut ok = !pa.is_empty();
        for (m, c) in pa.iter() {
            match m.as_slice() {
                [(a, 1)]
                    if c.is_integer() && matches!(&*Expr::from_id(*a).node(), Node::Sym(_)) =>
                {
                    linear.push((Expr::from_id(*a), c.numer() as i64))
                }
                _ => ok = false,
            }
        }
        if !ok {
            let a = from_poly(&pa);
            let e = if is_sin { a.sin() } else { a.cos() };
            // The constructors may have flipped a sign: sin(-x) = -sin(x).
            let (t, c) = e.split_coeff();
            let mut p = atom(t, 1);
            for v in p.values_mut() {
                *v = c;
            }
            return p;
        }
        // (sin, cos) of the running sum of angles.
        let mut s = constant(Rational::ZERO);
        let mut co = constant(Rational::ONE);
        for (x, n) in linear {
            let (sx, cx) = (atom(x.sin(), 1), atom(x.cos(), 1));
            let sign = if n < 0 {
                Rational::MINUS_ONE
            } else {
                Rational::ONE
            };
            for _ in 0..n.unsigned_abs() {
                // sin(A + sign*x) = sA cx + sign cA sx ; cos(A + sign*x) = cA cx - sign sA sx
                let s_cx = self.mul(&s, &cx);
                let c_sx = self.mul(&co, &sx);
                let c_cx = self.mul(&co, &cx);
                let s_sx = self.mul(&s, &sx);
                let mut ns = s_cx;
                for (m, v) in c_sx {
                    add_into(&mut ns, m, v * sign);
                }
                let mut nc = c_cx;
                for (m, v) in s_sx {
                    add_into(&mut nc, m, -(v * sign));
                }
                s = ns;
                co = nc;
            }
        }
        if is_sin { s } else { co }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pythagoras_cancels_exactly() {
        let a = Expr::parameter("a");
        let e = a.sin().powi(2) + a.cos().powi(2);
        assert_eq!(simplify(e), Expr::ONE);
        let b = Expr::parameter("b");
        let lhs = (a - b).sin();
        let rhs = a.sin() * b.cos() - a.cos() * b.sin();
        assert!(equivalent(lhs, rhs));
        assert!(equivalent(
            (Expr::int(2) * a).cos(),
            Expr::ONE - Expr::int(2) * a.sin().powi(2)
        ));
    }

    #[test]
    fn normal_form_keeps_cos_squared() {
        let t = Expr::parameter("theta");
        assert_eq!(simplify(Expr::ONE - t.sin().powi(2)), t.cos().powi(2));
    }
}
