//! Expressions: a hash-consed DAG with canonical construction.
//!
//! Every distinct node is stored once in a per-thread arena; an [`Expr`] is a `Copy` handle to
//! it, so equal expressions are equal handles and comparison is one integer compare. Sums and
//! products are built in canonical form: flattened, like terms collected, sorted by a
//! structural order (see [`Expr::structural_cmp`]) that never looks at addresses, hashes or
//! insertion order, with `0 + x`, `1 * x` and `x^1` folded away at construction.
//!
//! Handles are tied to the thread that made them (the type is not `Send`).

use std::cell::RefCell;
use std::cmp::Ordering;
use std::collections::HashMap;
use std::fmt;
use std::marker::PhantomData;
use std::rc::Rc;

use crate::rational::Rational;

/// What a symbol stands for in a mechanical model.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug, PartialOrd, Ord)]
pub enum SymbolKind {
    /// A constant of the model (masses, lengths, g).
    Parameter,
    /// A generalized coordinate q_i(t); its time derivatives are symbols of the same name with
    /// a higher order.
    Coordinate,
    /// A prescribed function of time (the motion of a moving base) and its derivatives.
    Prescribed,
    /// An input: a generalized force or control.
    Input,
}

/// A symbol: a name, its kind and, for functions of time, the order of the time derivative.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub struct Symbol {
    /// The name in ASCII: `theta`, `m_p`.
    pub name: Rc<str>,
    /// What the symbol stands for.
    pub kind: SymbolKind,
    /// Order of the time derivative: 0 for the function itself, 1 for its rate, ...
    pub order: u8,
}

impl Symbol {
    /// The Rust identifier of the symbol: the name with `_d` per derivative order.
    pub fn ident(&self) -> String {
        let mut s = self.name.to_string();
        for _ in 0..self.order {
            s.push_str(if s.ends_with("_d") { "d" } else { "_d" });
        }
        s
    }

    /// Whether the symbol depends on time.
    pub fn is_time_function(&self) -> bool {
        matches!(self.kind, SymbolKind::Coordinate | SymbolKind::Prescribed)
    }
}

/// One node of the DAG. Children are handles.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub enum Node {
    /// An exact rational constant.
    Num(Rational),
    /// A symbol.
    Sym(Symbol),
    /// A linear combination `sum c_i t_i`: each `t_i` is [`Expr::ONE`] (the constant term) or a
    /// node that is neither a number nor a sum; coefficients are non-zero; terms are sorted by
    /// the structural order and distinct. A single term with coefficient one never occurs.
    Add(Box<[(Expr, Rational)]>),
    /// A product `prod b_j^e_j` with coefficient one: bases are neither numbers nor products,
    /// exponents are non-zero; bases sorted and distinct. A single base with exponent one never
    /// occurs.
    Mul(Box<[(Expr, i32)]>),
    /// `sin(arg)`.
    Sin(Expr),
    /// `cos(arg)`.
    Cos(Expr),
}

/// A handle to a node of the per-thread expression arena.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Expr {
    id: u32,
    _not_send: PhantomData<*const ()>,
}

struct Arena {
    nodes: Vec<Rc<Node>>,
    memo: crate::hash::FastMap<Rc<Node>, u32>,
}

thread_local! {
    static ARENA: RefCell<Arena> = RefCell::new(Arena::new());
}

impl Arena {
    fn new() -> Arena {
        let mut a = Arena {
            nodes: Vec::new(),
            memo: Default::default(),
        };
        // Ids 0 and 1 are the constants zero and one, so `Expr::ZERO`/`ONE` can be consts.
        a.intern(Node::Num(Rational::ZERO));
        a.intern(Node::Num(Rational::ONE));
        a
    }

    fn intern(&mut self, node: Node) -> u32 {
        if let Some(&id) = self.memo.get(&node) {
            return id;
        }
        let id = u32::try_from(self.nodes.len()).expect("expression arena exceeded 2^32 nodes");
        let rc = Rc::new(node);
        self.nodes.push(rc.clone());
        self.memo.insert(rc, id);
        id
    }
}

fn intern(node: Node) -> Expr {
    Expr::from_id(ARENA.with(|a| a.borrow_mut().intern(node)))
}

/// Number of nodes in this thread's arena (for statistics and tests).
pub fn arena_len() -> usize {
    ARENA.with(|a| a.borrow().nodes.len())
}

impl Expr {
    /// The constant zero.
    pub const ZERO: Expr = Expr::from_id(0);
    /// The constant one.
    pub const ONE: Expr = Expr::from_id(1);

    pub(crate) const fn from_id(id: u32) -> Expr {
        Expr {
            id,
            _not_send: PhantomData,
        }
    }

    /// The arena index of this node: stable within one thread's run, used only as a key in
    /// memo tables, never to order anything.
    pub fn id(self) -> u32 {
        self.id
    }

    /// The node behind the handle.
    pub fn node(self) -> Rc<Node> {
        ARENA.with(|a| a.borrow().nodes[self.id as usize].clone())
    }

    /// A rational constant.
    pub fn num(q: Rational) -> Expr {
        intern(Node::Num(q))
    }

    /// An integer constant.
    pub fn int(n: i64) -> Expr {
        Expr::num(Rational::int(n))
    }

    /// The rational `p / q`.
    pub fn rational(p: i64, q: i64) -> Expr {
        Expr::num(Rational::new(p, q))
    }

    /// A symbol of the given kind (order 0).
    pub fn symbol(name: &str, kind: SymbolKind) -> Expr {
        Expr::symbol_of_order(name, kind, 0)
    }

    /// A symbol with a given time-derivative order.
    pub fn symbol_of_order(name: &str, kind: SymbolKind, order: u8) -> Expr {
        assert!(
            order == 0 || matches!(kind, SymbolKind::Coordinate | SymbolKind::Prescribed),
            "only functions of time have derivatives: {name}"
        );
        intern(Node::Sym(Symbol {
            name: Rc::from(name),
            kind,
            order,
        }))
    }

    /// A constant parameter, such as `m_t`.
    pub fn parameter(name: &str) -> Expr {
        Expr::symbol(name, SymbolKind::Parameter)
    }

    /// An input, such as a drive force `f_y`.
    pub fn input(name: &str) -> Expr {
        Expr::symbol(name, SymbolKind::Input)
    }

    /// The rational value, if this is a constant.
    pub fn as_num(self) -> Option<Rational> {
        match &*self.node() {
            Node::Num(q) => Some(*q),
            _ => None,
        }
    }

    /// The symbol, if this is one.
    pub fn as_symbol(self) -> Option<Symbol> {
        match &*self.node() {
            Node::Sym(s) => Some(s.clone()),
            _ => None,
        }
    }

    /// Whether this is the literal zero.
    pub fn is_zero(self) -> bool {
        self == Expr::ZERO
    }

    /// Whether this is the literal one.
    pub fn is_one(self) -> bool {
        self == Expr::ONE
    }

    /// This expression as a coefficient times a term with coefficient one:
    /// `3 x y` gives `(x y, 3)`, `5` gives `(1, 5)`.
    pub fn split_coeff(self) -> (Expr, Rational) {
        match &*self.node() {
            Node::Num(q) => (Expr::ONE, *q),
            Node::Add(terms) if terms.len() == 1 => terms[0],
            _ => (self, Rational::ONE),
        }
    }

    /// The terms of a sum (a single term for anything else): `(term, coefficient)` pairs.
    pub fn terms(self) -> Vec<(Expr, Rational)> {
        match &*self.node() {
            Node::Add(terms) => terms.to_vec(),
            Node::Num(q) if q.is_zero() => Vec::new(),
            Node::Num(q) => vec![(Expr::ONE, *q)],
            _ => vec![(self, Rational::ONE)],
        }
    }

    /// The factors of a product (a single factor for anything else).
    pub fn factors(self) -> Vec<(Expr, i32)> {
        match &*self.node() {
            Node::Mul(f) => f.to_vec(),
            Node::Num(q) if q.is_one() => Vec::new(),
            _ => vec![(self, 1)],
        }
    }

    /// The canonical sum of `(term, coefficient)` pairs.
    pub fn sum_of(pairs: impl IntoIterator<Item = (Expr, Rational)>) -> Expr {
        let mut flat: Vec<(Expr, Rational)> = Vec::new();
        for (t, c) in pairs {
            if c.is_zero() {
                continue;
            }
            match &*t.node() {
                Node::Num(q) => flat.push((Expr::ONE, *q * c)),
                Node::Add(inner) => flat.extend(inner.iter().map(|&(ti, ci)| (ti, ci * c))),
                _ => flat.push((t, c)),
            }
        }
        flat.sort_by(|a, b| a.0.structural_cmp(b.0));
        let mut out: Vec<(Expr, Rational)> = Vec::with_capacity(flat.len());
        for (t, c) in flat {
            match out.last_mut() {
                Some(last) if last.0 == t => last.1 = last.1 + c,
                _ => out.push((t, c)),
            }
        }
        out.retain(|(_, c)| !c.is_zero());
        match out.as_slice() {
            [] => Expr::ZERO,
            [(t, c)] if t.is_one() => Expr::num(*c),
            [(t, c)] if c.is_one() => *t,
            _ => intern(Node::Add(out.into_boxed_slice())),
        }
    }

    /// The canonical product of `(base, exponent)` pairs.
    pub fn product_of(pairs: impl IntoIterator<Item = (Expr, i32)>) -> Expr {
        let mut coeff = Rational::ONE;
        let mut flat: Vec<(Expr, i32)> = Vec::new();
        for (b, e) in pairs {
            if e == 0 {
                continue;
            }
            match &*b.node() {
                Node::Num(q) => {
                    if q.is_zero() && e < 0 {
                        panic!("division by zero in a symbolic expression");
                    }
                    coeff = coeff * q.powi(e);
                }
                Node::Mul(inner) => flat.extend(inner.iter().map(|&(bi, ei)| (bi, ei * e))),
                Node::Add(terms) if terms.len() == 1 => {
                    let (t, c) = terms[0];
                    coeff = coeff * c.powi(e);
                    match &*t.node() {
                        Node::Mul(inner) => flat.extend(inner.iter().map(|&(bi, ei)| (bi, ei * e))),
                        _ => flat.push((t, e)),
                    }
                }
                _ => flat.push((b, e)),
            }
        }
        if coeff.is_zero() {
            return Expr::ZERO;
        }
        flat.sort_by(|a, b| a.0.structural_cmp(b.0));
        let mut out: Vec<(Expr, i32)> = Vec::with_capacity(flat.len());
        for (b, e) in flat {
            match out.last_mut() {
                Some(last) if last.0 == b => last.1 += e,
                _ => out.push((b, e)),
            }
        }
        out.retain(|(_, e)| *e != 0);
        let term = match out.as_slice() {
            [] => Expr::ONE,
            [(b, 1)] => *b,
            _ => intern(Node::Mul(out.into_boxed_slice())),
        };
        Expr::sum_of([(term, coeff)])
    }

    /// `self^n` for an integer `n`.
    pub fn powi(self, n: i32) -> Expr {
        Expr::product_of([(self, n)])
    }

    /// `sin(self)`, with `sin(0) = 0` and the odd symmetry `sin(-x) = -sin(x)` applied.
    pub fn sin(self) -> Expr {
        if self.is_zero() {
            return Expr::ZERO;
        }
        if self.leading_sign_negative() {
            return -intern(Node::Sin(-self));
        }
        intern(Node::Sin(self))
    }

    /// `cos(self)`, with `cos(0) = 1` and `cos(-x) = cos(x)` applied.
    pub fn cos(self) -> Expr {
        if self.is_zero() {
            return Expr::ONE;
        }
        if self.leading_sign_negative() {
            return intern(Node::Cos(-self));
        }
        intern(Node::Cos(self))
    }

    /// Whether the first term (in structural order) has a negative coefficient: the sign
    /// convention that makes `sin(-x)` and `sin(x)` share one node.
    fn leading_sign_negative(self) -> bool {
        match &*self.node() {
            Node::Num(q) => q.is_negative(),
            Node::Add(terms) => terms
                .iter()
                .find(|(t, _)| !t.is_one())
                .or(terms.first())
                .is_some_and(|(_, c)| c.is_negative()),
            _ => false,
        }
    }

    /// The structural order: numbers < symbols < products < sums < sin < cos; numbers by
    /// value, symbols by kind, name and order, compound nodes by their children
    /// lexicographically. It depends only on the content of the expressions.
    pub fn structural_cmp(self, other: Expr) -> Ordering {
        if self == other {
            return Ordering::Equal;
        }
        ARENA.with(|a| cmp_nodes(&a.borrow().nodes, self.id, other.id))
    }

    /// Whether `sym` (a symbol) occurs in the expression.
    pub fn contains(self, sym: Expr) -> bool {
        let mut memo = HashMap::new();
        contains_rec(self, sym, &mut memo)
    }

    /// The symbols that occur in the expression, sorted by the structural order.
    pub fn free_symbols(self) -> Vec<Expr> {
        let mut seen = std::collections::HashSet::new();
        let mut out = Vec::new();
        let mut stack = vec![self];
        while let Some(e) = stack.pop() {
            if !seen.insert(e) {
                continue;
            }
            match &*e.node() {
                Node::Num(_) => {}
                Node::Sym(_) => out.push(e),
                Node::Add(t) => stack.extend(t.iter().map(|p| p.0)),
                Node::Mul(f) => stack.extend(f.iter().map(|p| p.0)),
                Node::Sin(a) | Node::Cos(a) => stack.push(*a),
            }
        }
        out.sort_by(|a, b| a.structural_cmp(*b));
        out
    }

    /// The children of this node, in order.
    pub fn children(self) -> Vec<Expr> {
        match &*self.node() {
            Node::Num(_) | Node::Sym(_) => Vec::new(),
            Node::Add(t) => t.iter().map(|p| p.0).collect(),
            Node::Mul(f) => f.iter().map(|p| p.0).collect(),
            Node::Sin(a) | Node::Cos(a) => vec![*a],
        }
    }
}

/// The structural order on nodes of one arena, borrowed once for the whole comparison.
fn cmp_nodes(nodes: &[Rc<Node>], x: u32, y: u32) -> Ordering {
    if x == y {
        return Ordering::Equal;
    }
    fn rank(n: &Node) -> u8 {
        match n {
            Node::Num(_) => 0,
            Node::Sym(_) => 1,
            Node::Mul(_) => 2,
            Node::Add(_) => 3,
            Node::Sin(_) => 4,
            Node::Cos(_) => 5,
        }
    }
    match (&*nodes[x as usize], &*nodes[y as usize]) {
        (Node::Num(a), Node::Num(b)) => a.cmp(b),
        (Node::Sym(a), Node::Sym(b)) => (a.kind, &a.name, a.order).cmp(&(b.kind, &b.name, b.order)),
        (Node::Mul(a), Node::Mul(b)) => lex(nodes, a, b),
        (Node::Add(a), Node::Add(b)) => lex(nodes, a, b),
        (Node::Sin(a), Node::Sin(b)) | (Node::Cos(a), Node::Cos(b)) => cmp_nodes(nodes, a.id, b.id),
        (a, b) => rank(a).cmp(&rank(b)),
    }
}

fn lex<T: Copy + Ord>(nodes: &[Rc<Node>], x: &[(Expr, T)], y: &[(Expr, T)]) -> Ordering {
    for (p, q) in x.iter().zip(y.iter()) {
        let o = cmp_nodes(nodes, p.0.id, q.0.id).then_with(|| p.1.cmp(&q.1));
        if o != Ordering::Equal {
            return o;
        }
    }
    x.len().cmp(&y.len())
}

fn contains_rec(e: Expr, sym: Expr, memo: &mut HashMap<Expr, bool>) -> bool {
    if e == sym {
        return true;
    }
    if let Some(&r) = memo.get(&e) {
        return r;
    }
    let r = e.children().into_iter().any(|c| contains_rec(c, sym, memo));
    memo.insert(e, r);
    r
}

// ---- operators -------------------------------------------------------------------------

impl std::ops::Add for Expr {
    type Output = Expr;
    fn add(self, o: Expr) -> Expr {
        if self.is_zero() {
            return o;
        }
        if o.is_zero() {
            return self;
        }
        Expr::sum_of([(self, Rational::ONE), (o, Rational::ONE)])
    }
}

impl std::ops::Sub for Expr {
    type Output = Expr;
    fn sub(self, o: Expr) -> Expr {
        if o.is_zero() {
            return self;
        }
        Expr::sum_of([(self, Rational::ONE), (o, Rational::MINUS_ONE)])
    }
}

impl std::ops::Mul for Expr {
    type Output = Expr;
    fn mul(self, o: Expr) -> Expr {
        if self.is_one() {
            return o;
        }
        if o.is_one() {
            return self;
        }
        if self.is_zero() || o.is_zero() {
            return Expr::ZERO;
        }
        Expr::product_of([(self, 1), (o, 1)])
    }
}

impl std::ops::Div for Expr {
    type Output = Expr;
    fn div(self, o: Expr) -> Expr {
        Expr::product_of([(self, 1), (o, -1)])
    }
}

impl std::ops::Neg for Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        Expr::sum_of([(self, Rational::MINUS_ONE)])
    }
}

impl std::ops::Mul<Rational> for Expr {
    type Output = Expr;
    fn mul(self, q: Rational) -> Expr {
        Expr::sum_of([(self, q)])
    }
}

impl std::ops::AddAssign for Expr {
    fn add_assign(&mut self, o: Expr) {
        *self = *self + o;
    }
}

impl std::ops::SubAssign for Expr {
    fn sub_assign(&mut self, o: Expr) {
        *self = *self - o;
    }
}

impl std::ops::MulAssign for Expr {
    fn mul_assign(&mut self, o: Expr) {
        *self = *self * o;
    }
}

impl std::ops::DivAssign for Expr {
    fn div_assign(&mut self, o: Expr) {
        *self = *self / o;
    }
}

impl std::iter::Sum for Expr {
    fn sum<I: Iterator<Item = Expr>>(iter: I) -> Expr {
        Expr::sum_of(iter.map(|e| (e, Rational::ONE)))
    }
}

impl std::iter::Product for Expr {
    fn product<I: Iterator<Item = Expr>>(iter: I) -> Expr {
        Expr::product_of(iter.map(|e| (e, 1)))
    }
}

impl From<i64> for Expr {
    fn from(n: i64) -> Expr {
        Expr::int(n)
    }
}

impl From<Rational> for Expr {
    fn from(q: Rational) -> Expr {
        Expr::num(q)
    }
}

/// The literal zero, so that models can be built with `..Default::default()`.
impl Default for Expr {
    fn default() -> Expr {
        Expr::ZERO
    }
}

impl num_traits::Zero for Expr {
    fn zero() -> Expr {
        Expr::ZERO
    }
    fn is_zero(&self) -> bool {
        *self == Expr::ZERO
    }
}

impl num_traits::One for Expr {
    fn one() -> Expr {
        Expr::ONE
    }
}

// ---- printing --------------------------------------------------------------------------

impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_expr(f, *self, 0)
    }
}

impl fmt::Debug for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{self}")
    }
}

/// Precedence levels: 0 sum context, 1 product context, 2 power base.
fn write_expr(f: &mut fmt::Formatter<'_>, e: Expr, prec: u8) -> fmt::Result {
    match &*e.node() {
        Node::Num(q) => {
            if (q.is_negative() || !q.is_integer()) && prec > 0 {
                write!(f, "({q})")
            } else {
                write!(f, "{q}")
            }
        }
        Node::Sym(s) => write!(f, "{}", s.ident()),
        Node::Sin(a) => {
            write!(f, "sin(")?;
            write_expr(f, *a, 0)?;
            write!(f, ")")
        }
        Node::Cos(a) => {
            write!(f, "cos(")?;
            write_expr(f, *a, 0)?;
            write!(f, ")")
        }
        Node::Mul(factors) => {
            if prec > 1 {
                write!(f, "(")?;
            }
            for (i, (b, ex)) in factors.iter().enumerate() {
                if i > 0 {
                    write!(f, "*")?;
                }
                if *ex == 1 {
                    write_expr(f, *b, 2)?;
                } else {
                    write_expr(f, *b, 2)?;
                    write!(f, "^{ex}")?;
                }
            }
            if prec > 1 {
                write!(f, ")")?;
            }
            Ok(())
        }
        Node::Add(terms) => {
            let paren = prec > 0 && !(terms.len() == 1 && prec == 1);
            if paren {
                write!(f, "(")?;
            }
            for (i, (t, c)) in terms.iter().enumerate() {
                let neg = c.is_negative();
                if i > 0 {
                    write!(f, "{}", if neg { " - " } else { " + " })?;
                } else if neg {
                    write!(f, "-")?;
                }
                let a = c.abs();
                if t.is_one() {
                    write!(f, "{a}")?;
                } else if a.is_one() {
                    write_expr(f, *t, 1)?;
                } else {
                    if a.is_integer() {
                        write!(f, "{a}*")?;
                    } else {
                        write!(f, "({a})*")?;
                    }
                    write_expr(f, *t, 1)?;
                }
            }
            if paren {
                write!(f, ")")?;
            }
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn x() -> Expr {
        Expr::parameter("x")
    }
    fn y() -> Expr {
        Expr::parameter("y")
    }

    #[test]
    fn identities_fold_at_construction() {
        assert_eq!(Expr::ZERO + x(), x());
        assert_eq!(Expr::ONE * x(), x());
        assert_eq!(x() - x(), Expr::ZERO);
        assert_eq!(x() * Expr::ZERO, Expr::ZERO);
        assert_eq!(x().powi(1), x());
        assert_eq!(x().powi(0), Expr::ONE);
    }

    #[test]
    fn sums_and_products_are_canonical() {
        assert_eq!(x() + y(), y() + x());
        assert_eq!(x() * y(), y() * x());
        assert_eq!(x() + x(), Expr::int(2) * x());
        assert_eq!(x() * x() / x(), x());
        assert_eq!((x() + y()) + x(), Expr::int(2) * x() + y());
        assert_eq!(Expr::int(3) * (x() * y()), (Expr::int(3) * x()) * y());
        assert_eq!(format!("{}", Expr::int(2) * x() - y()), "2*x - y");
    }

    #[test]
    fn trig_parity() {
        assert_eq!((-x()).sin(), -x().sin());
        assert_eq!((-x()).cos(), x().cos());
        assert_eq!((y() - x()).cos(), (x() - y()).cos());
        assert_eq!(Expr::ZERO.cos(), Expr::ONE);
    }
}
