//! The normal form against identities: pairs of expressions that are equal by a
//! trigonometric or algebraic identity must simplify to the same handle, and identities
//! inserted anywhere into a random expression must leave its normal form unchanged. The
//! scope stated in the documentation of `simplify` is checked from both sides: what it says
//! is found is found, and what it says is not found is not (though equal in value).

use derive::{Expr, MAX_ANGLE_MULTIPLE, Node, Rational, clear_caches, eval, simplify};
use proptest::prelude::*;

const NAMES: [&str; 4] = ["a", "b", "x", "y"];

// The strategies below keep multiples within 8.
const _: () = assert!(MAX_ANGLE_MULTIPLE >= 8);

fn symbols() -> Vec<Expr> {
    NAMES.iter().map(|n| Expr::parameter(n)).collect()
}

fn value_at(e: Expr, p: &[f64; 4]) -> f64 {
    let s = symbols();
    eval(e, &|v| s.iter().position(|&t| t == v).map(|i| p[i])).expect("all symbols known")
}

// ---- angles in scope: integer combinations of monomials of symbols and of 1 ---------------

/// `sum c_i * prod_j s_j^e_ij + offset`, with the exponents of each monomial listed per
/// symbol (a zero row is the constant 1).
#[derive(Clone, Debug)]
struct Angle {
    terms: Vec<([i32; 4], i64)>,
    offset: i64,
}

fn monomial() -> impl Strategy<Value = [i32; 4]> {
    // Mostly single symbols; sometimes products and quotients (`a b`, `x / y`, `a^2`).
    prop_oneof![
        3 => (0usize..4).prop_map(|i| {
            let mut m = [0; 4];
            m[i] = 1;
            m
        }),
        2 => (0usize..4, -1i32..3, 0usize..4, -1i32..3).prop_map(|(i, p, j, q)| {
            let mut m = [0; 4];
            m[i] += p;
            m[j] += q;
            m
        }),
    ]
}

/// An angle with coefficients in `-k..=k` and an offset in `-o..=o`. A monomial can occur
/// twice, so a sum of two angles has multiples up to `4 k` and offsets up to `2 o`: the
/// tests keep those within `MAX_ANGLE_MULTIPLE`, the bound of the scope.
fn angle(k: i64, o: i64) -> impl Strategy<Value = Angle> {
    (prop::collection::vec((monomial(), -k..=k), 1..=2), -o..=o)
        .prop_map(|(terms, offset)| Angle { terms, offset })
}

fn build_angle(a: &Angle, s: &[Expr]) -> Expr {
    let mut e = Expr::int(a.offset);
    for (m, c) in &a.terms {
        let mono = Expr::product_of(m.iter().enumerate().map(|(j, &x)| (s[j], x)));
        e += mono * Expr::int(*c);
    }
    e
}

// ---- random expressions, in scope or not ----------------------------------------------------

#[derive(Clone, Debug)]
enum Recipe {
    Sym(usize),
    Int(i64),
    Frac(i64, i64),
    /// A symbol to a negative power (in scope).
    Inv(usize, i32),
    /// `sin` or `cos` of an angle in scope.
    Trig(bool, Angle),
    Add(Box<Recipe>, Box<Recipe>),
    Sub(Box<Recipe>, Box<Recipe>),
    Mul(Box<Recipe>, Box<Recipe>),
    Pow(Box<Recipe>, i32),
    /// `sin` or `cos` of anything: out of scope unless the argument happens to be an angle.
    AnyTrig(bool, Box<Recipe>),
    /// `1 / (1 + r^2)`: a negative power of a sum, out of scope.
    Recip(Box<Recipe>),
}

fn leaf() -> impl Strategy<Value = Recipe> {
    prop_oneof![
        (0usize..4).prop_map(Recipe::Sym),
        (-3i64..4).prop_map(Recipe::Int),
        (-3i64..4, 1i64..4).prop_map(|(p, q)| Recipe::Frac(p, q)),
        (0usize..4, -2i32..0).prop_map(|(i, n)| Recipe::Inv(i, n)),
        // Small angles: a product of a few expanded leaves is already hundreds of terms.
        (any::<bool>(), angle(1, 1)).prop_map(|(s, a)| Recipe::Trig(s, a)),
    ]
}

/// Recipes built from the constructions of the scope only.
fn in_scope() -> impl Strategy<Value = Recipe> {
    leaf().prop_recursive(4, 24, 2, |inner| {
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Recipe::Add(a.into(), b.into())),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Recipe::Sub(a.into(), b.into())),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Recipe::Mul(a.into(), b.into())),
            (inner, 0i32..3).prop_map(|(a, n)| Recipe::Pow(a.into(), n)),
        ]
    })
}

/// Recipes that may leave the scope: sines of anything, inverses of sums.
fn any_recipe() -> impl Strategy<Value = Recipe> {
    leaf().prop_recursive(3, 16, 2, |inner| {
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Recipe::Add(a.into(), b.into())),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Recipe::Sub(a.into(), b.into())),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Recipe::Mul(a.into(), b.into())),
            (inner.clone(), 0i32..3).prop_map(|(a, n)| Recipe::Pow(a.into(), n)),
            (any::<bool>(), inner.clone()).prop_map(|(s, a)| Recipe::AnyTrig(s, a.into())),
            inner.prop_map(|a| Recipe::Recip(a.into())),
        ]
    })
}

/// Small recipes of either kind, for identities that raise them to the fourth degree or take
/// their sines.
fn small_recipe() -> impl Strategy<Value = Recipe> {
    leaf().prop_recursive(2, 6, 2, |inner| {
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Recipe::Add(a.into(), b.into())),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Recipe::Mul(a.into(), b.into())),
            (any::<bool>(), inner.clone()).prop_map(|(s, a)| Recipe::AnyTrig(s, a.into())),
            inner.prop_map(|a| Recipe::Recip(a.into())),
        ]
    })
}

fn size(r: &Recipe) -> usize {
    match r {
        Recipe::Add(a, b) | Recipe::Sub(a, b) | Recipe::Mul(a, b) => 1 + size(a) + size(b),
        Recipe::Pow(a, _) | Recipe::AnyTrig(_, a) | Recipe::Recip(a) => 1 + size(a),
        _ => 1,
    }
}

fn build(r: &Recipe, s: &[Expr]) -> Expr {
    build_at(r, s, &mut 0, usize::MAX, &|e| e)
}

/// Build `r`, applying `wrap` to the subexpression at preorder position `at`.
fn build_at(
    r: &Recipe,
    s: &[Expr],
    next: &mut usize,
    at: usize,
    wrap: &dyn Fn(Expr) -> Expr,
) -> Expr {
    let me = *next;
    *next += 1;
    let mut go = |x: &Recipe| build_at(x, s, next, at, wrap);
    let e = match r {
        Recipe::Sym(i) => s[*i],
        Recipe::Int(n) => Expr::int(*n),
        Recipe::Frac(p, q) => Expr::rational(*p, *q),
        Recipe::Inv(i, n) => s[*i].powi(*n),
        Recipe::Trig(is_sin, a) => {
            let a = build_angle(a, s);
            if *is_sin { a.sin() } else { a.cos() }
        }
        Recipe::Add(a, b) => go(a) + go(b),
        Recipe::Sub(a, b) => go(a) - go(b),
        Recipe::Mul(a, b) => go(a) * go(b),
        Recipe::Pow(a, n) => go(a).powi(*n),
        Recipe::AnyTrig(is_sin, a) => {
            let a = go(a);
            if *is_sin { a.sin() } else { a.cos() }
        }
        Recipe::Recip(a) => (Expr::ONE + go(a).powi(2)).powi(-1),
    };
    if me == at { wrap(e) } else { e }
}

fn sin2_plus_cos2(a: Expr) -> Expr {
    a.sin().powi(2) + a.cos().powi(2)
}

// ---- identities ---------------------------------------------------------------------------

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn angle_addition_is_found(p in angle(2, 2), q in angle(2, 2)) {
        let s = symbols();
        let (a, b) = (build_angle(&p, &s), build_angle(&q, &s));
        let (sa, ca, sb, cb) = (a.sin(), a.cos(), b.sin(), b.cos());
        prop_assert_eq!(simplify((a + b).sin()), simplify(sa * cb + ca * sb));
        prop_assert_eq!(simplify((a - b).sin()), simplify(sa * cb - ca * sb));
        prop_assert_eq!(simplify((a + b).cos()), simplify(ca * cb - sa * sb));
        prop_assert_eq!(simplify((a - b).cos()), simplify(ca * cb + sa * sb));
        // Product to sum: 2 sin a cos b = sin(a + b) + sin(a - b).
        prop_assert_eq!(
            simplify(Expr::int(2) * sa * cb),
            simplify((a + b).sin() + (a - b).sin())
        );
    }

    #[test]
    fn multiple_angles_are_found(p in angle(1, 1), n in 2i64..5) {
        let s = symbols();
        let a = build_angle(&p, &s);
        let (sa, ca) = (a.sin(), a.cos());
        let k = |m: i64| Expr::int(m);
        prop_assert_eq!(simplify((k(2) * a).sin()), simplify(k(2) * sa * ca));
        prop_assert_eq!(simplify((k(2) * a).cos()), simplify(ca.powi(2) - sa.powi(2)));
        prop_assert_eq!(
            simplify((k(3) * a).cos()),
            simplify(k(4) * ca.powi(3) - k(3) * ca)
        );
        prop_assert_eq!(
            simplify((k(3) * a).sin()),
            simplify(k(3) * sa - k(4) * sa.powi(3))
        );
        // Chebyshev's recurrence: cos(n a) = 2 cos(a) cos((n-1) a) - cos((n-2) a).
        prop_assert_eq!(
            simplify((k(n) * a).cos()),
            simplify(k(2) * ca * (k(n - 1) * a).cos() - (k(n - 2) * a).cos())
        );
        // De Moivre's half: sin(n a) = sin((n-1) a) cos(a) + cos((n-1) a) sin(a).
        prop_assert_eq!(
            simplify((k(n) * a).sin()),
            simplify((k(n - 1) * a).sin() * ca + (k(n - 1) * a).cos() * sa)
        );
    }

    /// Pythagoras holds for every argument, in scope or not: each sine atom knows its cosine.
    /// (Small arguments: the sine of a polynomial in scope expands into a product of sums
    /// per monomial, and the identity squares it.)
    #[test]
    fn pythagoras_in_disguise_is_one(r in small_recipe(), q in small_recipe()) {
        let s = symbols();
        let (a, b) = (build(&r, &s), build(&q, &s));
        let (sa, ca, sb, cb) = (a.sin(), a.cos(), b.sin(), b.cos());
        // The point (sin a cos b, sin a sin b, cos a) of the unit sphere.
        prop_assert_eq!(
            simplify((sa * cb).powi(2) + (sa * sb).powi(2) + ca.powi(2)),
            Expr::ONE
        );
        // Products of sums of squares.
        prop_assert_eq!(simplify(sin2_plus_cos2(a) * sin2_plus_cos2(b)), Expr::ONE);
        prop_assert_eq!(
            simplify(sin2_plus_cos2(a).powi(3) - sin2_plus_cos2(b).powi(2)),
            Expr::ZERO
        );
        // |e^(ia) e^(ib)| = 1 written out.
        prop_assert_eq!(
            simplify((ca * cb - sa * sb).powi(2) + (sa * cb + ca * sb).powi(2)),
            Expr::ONE
        );
    }

    /// The two-square identity (x^2 + y^2)(u^2 + v^2) = (x u - y v)^2 + (x v + y u)^2 on
    /// arbitrary expressions, and on sines and cosines of different angles.
    #[test]
    fn products_of_sums_of_squares(
        r in small_recipe(), q in small_recipe(), p in angle(2, 1), o in angle(2, 1)
    ) {
        let s = symbols();
        let two_squares = |x: Expr, y: Expr, u: Expr, v: Expr| {
            let lhs = (x.powi(2) + y.powi(2)) * (u.powi(2) + v.powi(2));
            let rhs = (x * u - y * v).powi(2) + (x * v + y * u).powi(2);
            (simplify(lhs), simplify(rhs))
        };
        let (a, b) = (build(&r, &s), build(&q, &s));
        let (l, rr) = two_squares(a, b, b, a);
        prop_assert_eq!(l, rr);
        let (t, w) = (build_angle(&p, &s), build_angle(&o, &s));
        let (l, rr) = two_squares(t.cos(), t.sin(), w.sin(), a);
        prop_assert_eq!(l, rr);
    }

    /// An identity inserted at a random place of a random expression (in or out of scope),
    /// inside sums, products, powers, arguments of sines and inverses alike, changes nothing.
    #[test]
    fn inserted_identities_change_nothing(
        r in any_recipe(),
        at in any::<prop::sample::Index>(),
        x in any_recipe(),
        p in angle(2, 2),
        q in angle(2, 2),
        z in any_recipe(),
        which in 0usize..3,
    ) {
        let s = symbols();
        let plain = simplify(build(&r, &s));
        let at = at.index(size(&r));
        let (xe, ze) = (build(&x, &s), build(&z, &s));
        let (a, b) = (build_angle(&p, &s), build_angle(&q, &s));
        // A zero that needs angle addition, and one that needs a multiple angle.
        let zero_sum = (a + b).sin() - a.sin() * b.cos() - a.cos() * b.sin();
        let zero_double = (Expr::int(2) * a).cos() - Expr::ONE + Expr::int(2) * a.sin().powi(2);
        let wrap = |e: Expr| match which {
            0 => e * sin2_plus_cos2(xe),
            1 => e + zero_sum * ze,
            _ => (e + zero_double * ze) * sin2_plus_cos2(a),
        };
        let inserted = simplify(build_at(&r, &s, &mut 0, at, &wrap));
        prop_assert_eq!(inserted, plain, "inserting at node {} changed the normal form", at);
    }
}

// ---- the scope, from both sides ----------------------------------------------------------

fn points() -> Vec<[f64; 4]> {
    vec![
        [0.3, -1.1, 0.7, 2.1],
        [-0.8, 0.45, -2.3, 0.2],
        [1.3, 0.9, 1.9, -0.6],
    ]
}

/// `lhs` and `rhs` have the same value at a few points (so the pair is an identity).
fn equal_in_value(lhs: Expr, rhs: Expr) -> bool {
    points().iter().all(|p| {
        let (u, v) = (value_at(lhs, p), value_at(rhs, p));
        (u - v).abs() <= 1e-12 * (1.0 + u.abs() + v.abs())
    })
}

#[test]
fn identities_inside_the_scope_are_found() {
    let s = symbols();
    let (a, b, x, y) = (s[0], s[1], s[2], s[3]);
    let k = Expr::int;
    let one = Expr::ONE;
    let pairs = [
        // Monomials of symbols are angle units.
        ((k(2) * a * b).sin(), k(2) * (a * b).sin() * (a * b).cos()),
        (
            (a * b + x / y).cos(),
            (a * b).cos() * (x / y).cos() - (a * b).sin() * (x / y).sin(),
        ),
        (
            (k(2) * x.powi(2)).cos(),
            k(2) * (x.powi(2)).cos().powi(2) - one,
        ),
        // Integer offsets are multiples of the unit angle 1.
        ((x + one).sin(), x.sin() * one.cos() + x.cos() * one.sin()),
        (
            (x - k(2)).cos(),
            x.cos() * k(2).cos() + x.sin() * k(2).sin(),
        ),
        (k(3).sin(), k(3) * one.sin() - k(4) * one.sin().powi(3)),
        (k(2).cos(), one.cos().powi(2) - one.sin().powi(2)),
        // The largest multiple that is expanded.
        (
            (k(i64::from(MAX_ANGLE_MULTIPLE)) * x).cos(),
            k(2) * (k(i64::from(MAX_ANGLE_MULTIPLE) / 2) * x).cos().powi(2) - one,
        ),
        // An inverse of what normalizes to a monomial of symbols is exact.
        (
            (a * b * sin2_plus_cos2(y) + a * b).powi(-1) * a,
            (k(2) * b).powi(-1),
        ),
        // Arguments are normalized before they are looked at.
        ((x + sin2_plus_cos2(y)).sin(), (x + one).sin()),
    ];
    for (lhs, rhs) in pairs {
        assert!(equal_in_value(lhs, rhs), "not an identity: {lhs} = {rhs}");
        assert_eq!(simplify(lhs), simplify(rhs), "{lhs} = {rhs} not found");
        assert_eq!(simplify(lhs - rhs), Expr::ZERO);
    }
}

/// The identities the documentation lists as not found: equal in value, different normal
/// forms. If one of these starts to be found, the scope grew: update the documentation.
#[test]
fn identities_outside_the_scope_are_not_found() {
    let s = symbols();
    let (a, b, x, y) = (s[0], s[1], s[2], s[3]);
    let k = Expr::int;
    let half = Expr::rational(1, 2);
    let over = k(i64::from(MAX_ANGLE_MULTIPLE));
    let pairs = [
        // Rational multiples and offsets are atoms.
        (x.sin(), k(2) * (half * x).sin() * (half * x).cos()),
        (
            (x + half).sin(),
            x.sin() * half.cos() + x.cos() * half.sin(),
        ),
        // Multiples above the bound are atoms.
        (
            ((over + Expr::ONE) * x).sin(),
            (over * x).sin() * x.cos() + (over * x).cos() * x.sin(),
        ),
        (
            (x + over + Expr::ONE).cos(),
            (x + over).cos() * Expr::ONE.cos() - (x + over).sin() * Expr::ONE.sin(),
        ),
        // A sine inside an argument.
        (
            (x + y.sin()).sin(),
            x.sin() * y.sin().cos() + x.cos() * y.sin().sin(),
        ),
        // Negative powers of sums and of sines.
        (a / (a + b) + b / (a + b), Expr::ONE),
        (x.sin().powi(-1) - x.sin(), x.cos().powi(2) / x.sin()),
    ];
    for (lhs, rhs) in pairs {
        assert!(equal_in_value(lhs, rhs), "not an identity: {lhs} = {rhs}");
        assert_ne!(
            simplify(lhs - rhs),
            Expr::ZERO,
            "{lhs} = {rhs} is found: the scope is wider than documented"
        );
    }
}

/// Multiples far above the bound are atoms at once (no expansion, no overflow), and a
/// multiple that does not fit 64 bits is not truncated into a small one.
#[test]
fn huge_multiples_are_atoms() {
    let x = Expr::parameter("x");
    for n in [
        9i128,
        1_000_000_000,
        1 << 64,
        (1 << 64) + 1,
        i128::from(i64::MAX) * 4,
    ] {
        let e = (Expr::num(Rational::from_parts(n, 1)) * x).sin();
        let s = simplify(e);
        assert_eq!(s, e, "sin({n} x) is not kept whole");
        assert!(matches!(&*s.node(), Node::Sin(_)));
    }
}

/// An angle unit: the constant 1 or a monomial of symbols (coefficient one).
fn is_unit(u: Expr) -> bool {
    u.is_one()
        || u.as_symbol().is_some()
        || matches!(&*u.node(), Node::Mul(f) if f.iter().all(|(b, _)| b.as_symbol().is_some()))
}

/// Every sine and cosine of the normal form of `e`, with its argument.
fn trig_atoms(e: Expr) -> Vec<(Expr, Expr)> {
    let mut out = Vec::new();
    let mut stack = vec![e];
    let mut seen = std::collections::HashSet::new();
    while let Some(t) = stack.pop() {
        if !seen.insert(t) {
            continue;
        }
        if let Node::Sin(u) | Node::Cos(u) = &*t.node() {
            out.push((t, *u));
        }
        stack.extend(t.children());
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// In scope, the only sines and cosines left are those of angle units, each at most to
    /// the first power for the sine.
    #[test]
    fn normal_forms_in_scope_have_only_unit_angles(r in in_scope()) {
        let n = simplify(build(&r, &symbols()));
        for (t, u) in trig_atoms(n) {
            prop_assert!(is_unit(u), "{} in {} is not the sine or cosine of a unit", t, n);
        }
        for (t, _) in n.terms() {
            for (b, x) in t.factors() {
                if matches!(&*b.node(), Node::Sin(_)) {
                    prop_assert!(x <= 1, "{}^{} in {}", b, x, n);
                }
            }
        }
    }

    /// Idempotence on fresh caches, for expressions in scope and out of it (with negative
    /// powers, which the recipes of the engine tests do not make).
    #[test]
    fn idempotent_on_fresh_caches(r in in_scope(), q in any_recipe()) {
        let s = symbols();
        for e in [build(&r, &s), build(&q, &s)] {
            let n = simplify(e);
            clear_caches();
            let again = simplify(n);
            prop_assert_eq!(again, n, "the normal form {} simplifies to {}", n, again);
        }
    }
}
