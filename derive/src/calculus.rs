//! Differentiation, substitution and numerical evaluation.
//!
//! All three walk the DAG once, memoized by node, so shared subexpressions are visited once.

use crate::expr::{Expr, Node, SymbolKind};
use crate::rational::Rational;

/// The partial derivative `d e / d sym`, where `sym` is a symbol (any kind, any order).
///
/// The result is in construction-canonical form, not in the trigonometric normal form: call
/// [`crate::simplify`] when exact cancellation matters.
pub fn diff(e: Expr, sym: Expr) -> Expr {
    assert!(sym.as_symbol().is_some(), "diff: {sym} is not a symbol");
    let mut memo = crate::hash::FastMap::default();
    diff_rec(
        e,
        &|s: Expr| if s == sym { Expr::ONE } else { Expr::ZERO },
        &mut memo,
    )
}

/// The total time derivative `d e / dt`: the chain rule through every function of time in
/// `e` (coordinates, their rates, prescribed motions), each symbol of order k mapping to the
/// same symbol of order k + 1. Parameters are constant.
///
/// Panics on an input symbol: inputs have no time derivative in a mechanical model.
pub fn dt(e: Expr) -> Expr {
    let mut memo = crate::hash::FastMap::default();
    diff_rec(e, &time_derivative_of_symbol, &mut memo)
}

fn time_derivative_of_symbol(s: Expr) -> Expr {
    let sym = s.as_symbol().expect("leaf is a symbol");
    match sym.kind {
        SymbolKind::Parameter => Expr::ZERO,
        SymbolKind::Input => panic!("dt: the input {} has no time derivative", sym.name),
        SymbolKind::Coordinate | SymbolKind::Prescribed => {
            Expr::symbol_of_order(&sym.name, sym.kind, sym.order + 1)
        }
    }
}

/// One rule for both derivatives: `leaf` gives the derivative of each symbol.
fn diff_rec(
    e: Expr,
    leaf: &dyn Fn(Expr) -> Expr,
    memo: &mut crate::hash::FastMap<Expr, Expr>,
) -> Expr {
    if let Some(&d) = memo.get(&e) {
        return d;
    }
    let d = match &*e.node() {
        Node::Num(_) => Expr::ZERO,
        Node::Sym(_) => leaf(e),
        Node::Add(terms) => Expr::sum_of(
            terms
                .iter()
                .map(|&(t, c)| (diff_rec(t, leaf, memo), c))
                .collect::<Vec<_>>(),
        ),
        Node::Mul(factors) => {
            let mut sum = Vec::new();
            for (j, &(b, ex)) in factors.iter().enumerate() {
                let db = diff_rec(b, leaf, memo);
                if db.is_zero() {
                    continue;
                }
                let mut prod: Vec<(Expr, i32)> = factors
                    .iter()
                    .enumerate()
                    .map(|(k, &(bk, ek))| if k == j { (bk, ek - 1) } else { (bk, ek) })
                    .collect();
                prod.push((db, 1));
                sum.push((Expr::product_of(prod), Rational::int(ex as i64)));
            }
            Expr::sum_of(sum)
        }
        Node::Sin(a) => a.cos() * diff_rec(*a, leaf, memo),
        Node::Cos(a) => -(a.sin() * diff_rec(*a, leaf, memo)),
    };
    memo.insert(e, d);
    d
}

/// Replace symbols by expressions: `subs(e, &[(y, 0), ...])`.
pub fn subs(e: Expr, map: &[(Expr, Expr)]) -> Expr {
    let table: crate::hash::FastMap<Expr, Expr> = map.iter().copied().collect();
    let mut memo = crate::hash::FastMap::default();
    subs_rec(e, &table, &mut memo)
}

fn subs_rec(
    e: Expr,
    table: &crate::hash::FastMap<Expr, Expr>,
    memo: &mut crate::hash::FastMap<Expr, Expr>,
) -> Expr {
    if let Some(&r) = table.get(&e) {
        return r;
    }
    if let Some(&r) = memo.get(&e) {
        return r;
    }
    let r = match &*e.node() {
        Node::Num(_) | Node::Sym(_) => e,
        Node::Add(terms) => Expr::sum_of(
            terms
                .iter()
                .map(|&(t, c)| (subs_rec(t, table, memo), c))
                .collect::<Vec<_>>(),
        ),
        Node::Mul(factors) => Expr::product_of(
            factors
                .iter()
                .map(|&(b, x)| (subs_rec(b, table, memo), x))
                .collect::<Vec<_>>(),
        ),
        Node::Sin(a) => subs_rec(*a, table, memo).sin(),
        Node::Cos(a) => subs_rec(*a, table, memo).cos(),
    };
    memo.insert(e, r);
    r
}

/// Evaluate numerically; `value` gives each symbol's value. Returns `Err(symbol)` naming the
/// first symbol that `value` does not know.
pub fn eval(e: Expr, value: &dyn Fn(Expr) -> Option<f64>) -> Result<f64, String> {
    let mut memo = crate::hash::FastMap::default();
    eval_rec(e, value, &mut memo)
}

fn eval_rec(
    e: Expr,
    value: &dyn Fn(Expr) -> Option<f64>,
    memo: &mut crate::hash::FastMap<Expr, f64>,
) -> Result<f64, String> {
    if let Some(&v) = memo.get(&e) {
        return Ok(v);
    }
    let v = match &*e.node() {
        Node::Num(q) => q.to_f64(),
        Node::Sym(s) => value(e).ok_or_else(|| s.ident())?,
        Node::Add(terms) => {
            let mut acc = 0.0;
            for &(t, c) in terms.iter() {
                acc += c.to_f64() * eval_rec(t, value, memo)?;
            }
            acc
        }
        Node::Mul(factors) => {
            let mut acc = 1.0;
            for &(b, x) in factors.iter() {
                acc *= eval_rec(b, value, memo)?.powi(x);
            }
            acc
        }
        Node::Sin(a) => eval_rec(*a, value, memo)?.sin(),
        Node::Cos(a) => eval_rec(*a, value, memo)?.cos(),
    };
    memo.insert(e, v);
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivative_rules() {
        let x = Expr::parameter("x");
        let y = Expr::parameter("y");
        assert_eq!(diff(x * x * y, x), Expr::int(2) * x * y);
        assert_eq!(diff(x.sin(), x), x.cos());
        assert_eq!(diff(x.cos() * y, x), -(x.sin() * y));
        assert_eq!(diff(y.powi(-1), y), -(y.powi(-2)));
    }

    #[test]
    fn time_derivative_follows_the_chain_rule() {
        let q = Expr::symbol("theta", SymbolKind::Coordinate);
        let qd = Expr::symbol_of_order("theta", SymbolKind::Coordinate, 1);
        let l = Expr::parameter("l");
        assert_eq!(dt(l * q.sin()), l * q.cos() * qd);
        assert_eq!(dt(l), Expr::ZERO);
    }
}
