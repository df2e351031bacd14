//! The trigonometric normal form: exact simplification that always terminates.
//!
//! [`simplify`] expands an expression into a polynomial over *atoms* with exact rational
//! coefficients and rebuilds it with the canonical constructors, so equal polynomials are
//! equal handles. `M23 = 0` comes out as the literal zero.
//!
//! # Angles
//!
//! The argument of a `sin` or `cos` is brought to normal form first. If that is an integer
//! combination `n_0 + n_1 m_1 + ... + n_k m_k` of the constant 1 and of distinct monomials
//! `m_i` of symbols (products of symbols with integer exponents: `theta`, `a b`, `l / m`), with
//! every `|n_i| <= MAX_ANGLE_MULTIPLE` (8), it is expanded by the angle-addition formulas into a
//! polynomial in `sin(m_i)`, `cos(m_i)`, `sin(1)` and `cos(1)`: each monomial is an angle unit
//! and an integer offset is a multiple of the unit angle 1. So `sin(2 a b)` becomes
//! `2 sin(a b) cos(a b)` and `sin(x + 1)` becomes `sin(x) cos(1) + cos(x) sin(1)`. The units are
//! determined by the argument alone, so the expansion is canonical. It can be large: the sine
//! of a polynomial has a factor per monomial (`sin((1 + x + y)^2)`, six units, has 108 terms).
//!
//! Any other argument is kept whole: `sin(A)` and `cos(A)` are atoms, with `A` in normal form
//! and the sign normalized (`sin(-A) = -sin(A)`). That covers rational multiples and offsets
//! (`x / 2`, `x + 1/2`), multiples above the bound (`9 x`, `x + 9`) and arguments with
//! anything but symbols in a monomial (`x + sin(y)`, `1 / (1 + x)`).
//!
//! # Atoms and reduction
//!
//! The atoms are the symbols (with integer, possibly negative, exponents), the sines and
//! cosines above, and the negative powers `b^-k` of any `b` whose normal form is not a single
//! monomial of symbols (`(2 l m)^-1` is `l^-1 m^-1 / 2`; `(1 + x)^-1` is an atom). Every product
//! is reduced with `sin(A)^2 = 1 - cos(A)^2` for each sine atom, so each monomial carries
//! `sin(A)` at most to the first power. The reduction only lowers degrees, so it terminates;
//! the relations `sin(A)^2 + cos(A)^2 - 1` for distinct `A` have pairwise coprime leading
//! monomials, so they form a Groebner basis and the reduced polynomial is unique.
//!
//! # Exact scope
//!
//! An expression is *in scope* when every `sin` and `cos` in it has an argument that is
//! expanded (see Angles) and every negative power in it is of an expression whose normal form
//! is a single monomial of symbols. For expressions `a` and `b` in scope, `simplify(a - b)` is
//! the literal zero, and `simplify(a) == simplify(b)`, exactly when `a = b` as functions of
//! real symbols (wherever both are defined). The reason: the symbols, the exponentials
//! `e^(i m)` of distinct non-constant monomials `m` of symbols and the number `e^i` are
//! algebraically independent (exponentials of distinct polynomial phases are linearly
//! independent over the rational functions; `e^i` is transcendental by Lindemann's theorem),
//! so the Pythagorean relations are the only relations among the atoms.
//!
//! Outside the scope the result is still exact (it has the value of the input), deterministic
//! and idempotent, but it is not a normal form of the function. A kept-whole pair `sin(A)`,
//! `cos(A)` is a new variable pair with only `sin(A)^2 + cos(A)^2 = 1` known, unrelated to the
//! sines of other arguments; an inverse power of a sum is a new variable; an inverse power of
//! a sine or cosine (`sin(x)^-1`) shares the sine's atom and cancels only against literally
//! equal factors. So these pairs, equal as functions, keep different normal forms:
//! `sin(x)` and `2 sin(x/2) cos(x/2)`; `sin(x + 1/2)` and `sin(x) cos(1/2) + cos(x) sin(1/2)`;
//! `sin(9 x)` and `sin(8 x) cos(x) + cos(8 x) sin(x)`; `sin(x + sin(y))` and
//! `sin(x) cos(sin(y)) + cos(x) sin(sin(y))`; `a / (a + b) + b / (a + b)` and `1`;
//! `1 / sin(x) - sin(x)` and `cos(x)^2 / sin(x)`.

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

/// Whether the normal forms of `a` and `b` coincide: for expressions in the scope of the
/// module documentation, whether they are equal as functions. Outside it, `false` may also
/// mean an identity the normal form does not know.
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

    /// `sin(arg)` (or `cos`): expanded by angle addition when `arg` is an angle of the
    /// scope (see [`angle_units`]), an atom otherwise.
    fn trig(&mut self, arg: Expr, is_sin: bool) -> Poly {
        let pa = self.poly_of(arg);
        let Some(units) = angle_units(&pa) else {
            let a = from_poly(&pa);
            let e = if is_sin { a.sin() } else { a.cos() };
            // The constructors may have flipped a sign: sin(-x) = -sin(x).
            let (t, c) = e.split_coeff();
            let mut p = Poly::new();
            add_into(&mut p, vec![(t.id(), 1)], c);
            return p;
        };
        // (sin, cos) of the running sum of angles, starting from the angle zero.
        let mut s = constant(Rational::ZERO);
        let mut co = constant(Rational::ONE);
        for (u, n) in units {
            let (su, cu) = (atom(u.sin(), 1), atom(u.cos(), 1));
            let sign = if n < 0 {
                Rational::MINUS_ONE
            } else {
                Rational::ONE
            };
            for _ in 0..n.unsigned_abs() {
                // sin(A + sign*u) = sA cu + sign cA su ; cos(A + sign*u) = cA cu - sign sA su
                let s_cu = self.mul(&s, &cu);
                let c_su = self.mul(&co, &su);
                let c_cu = self.mul(&co, &cu);
                let s_su = self.mul(&s, &su);
                let mut ns = s_cu;
                for (m, v) in c_su {
                    add_into(&mut ns, m, v * sign);
                }
                let mut nc = c_cu;
                for (m, v) in s_su {
                    add_into(&mut nc, m, -(v * sign));
                }
                s = ns;
                co = nc;
            }
        }
        if is_sin { s } else { co }
    }
}

/// The largest multiple of one angle unit that angle addition expands: `sin(8 x)` is a
/// polynomial in `sin(x)` and `cos(x)`, `sin(9 x)` is an atom, and so is `sin(x + 9)`.
///
/// The expansion of `cos(n x)` has coefficients whose magnitudes add up to about
/// `(1 + sqrt 2)^n / 2` (577 for n = 8): a larger bound would trade exact rational
/// coefficients for overflow (`cos(64)` alone has a coefficient of `2^63`) and the evaluation
/// of the expanded form for lost digits. The bound depends on the argument alone, so the
/// normal form stays canonical; it is part of the scope the module documentation states.
pub const MAX_ANGLE_MULTIPLE: u32 = 8;

/// An argument (in normal form) as an integer combination of angle units, if it is one: each
/// monomial of symbols (with integer exponents, `theta`, `a b`, `l / m`) is a unit, and so is
/// the constant 1, so `2 a b - theta + 3` is `2 (a b) - theta + 3 (1)`. Every coefficient
/// must be an integer of magnitude at most [`MAX_ANGLE_MULTIPLE`]. The units are determined
/// by the argument alone, so the expansion is canonical. The empty combination is the angle
/// zero.
fn angle_units(pa: &Poly) -> Option<Vec<(Expr, i64)>> {
    let mut units = Vec::with_capacity(pa.len());
    for (m, c) in pa.iter() {
        if !c.is_integer() || c.numer().unsigned_abs() > u128::from(MAX_ANGLE_MULTIPLE) {
            return None;
        }
        let unit = match m.as_slice() {
            [] => Expr::ONE,
            [(a, 1)] if is_symbol(*a) => Expr::from_id(*a),
            _ if m.iter().all(|&(a, _)| is_symbol(a)) => {
                Expr::product_of(m.iter().map(|&(a, x)| (Expr::from_id(a), x)))
            }
            _ => return None,
        };
        // In range by the check above.
        units.push((unit, c.numer() as i64));
    }
    Some(units)
}

fn is_symbol(id: u32) -> bool {
    matches!(&*Expr::from_id(id).node(), Node::Sym(_))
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
