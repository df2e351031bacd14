//! The engine on random expressions: simplification, factoring, CSE and emission preserve the
//! numerical value; derivatives agree with finite differences; the normal form is canonical.

use std::collections::HashMap;

use derive::{
    Expr, Lowering, Output, SymbolKind, clear_caches, compact, diff, dt, eval, horner, lower,
    simplify,
};
use proptest::prelude::*;

const NAMES: [&str; 4] = ["a", "b", "theta", "phi"];

fn symbols() -> Vec<Expr> {
    NAMES.iter().map(|n| Expr::parameter(n)).collect()
}

/// A random expression as a recipe (proptest shrinks the recipe; the arena is per thread).
#[derive(Clone, Debug)]
enum Recipe {
    Sym(usize),
    Int(i64),
    Frac(i64, i64),
    Add(Box<Recipe>, Box<Recipe>),
    Sub(Box<Recipe>, Box<Recipe>),
    Mul(Box<Recipe>, Box<Recipe>),
    Pow(Box<Recipe>, i32),
    Sin(Box<Recipe>),
    Cos(Box<Recipe>),
    /// sin or cos of an integer combination of two symbols: exercises angle addition.
    TrigSum(bool, usize, i64, usize, i64),
}

fn recipe() -> impl Strategy<Value = Recipe> {
    let leaf = prop_oneof![
        (0..NAMES.len()).prop_map(Recipe::Sym),
        (-3i64..4).prop_map(Recipe::Int),
        (-3i64..4, 1i64..4).prop_map(|(p, q)| Recipe::Frac(p, q)),
        (
            any::<bool>(),
            0..NAMES.len(),
            -2i64..3,
            0..NAMES.len(),
            -2i64..3
        )
            .prop_map(|(s, i, m, j, n)| Recipe::TrigSum(s, i, m, j, n)),
    ];
    leaf.prop_recursive(5, 40, 2, |inner| {
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Recipe::Add(a.into(), b.into())),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Recipe::Sub(a.into(), b.into())),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Recipe::Mul(a.into(), b.into())),
            (inner.clone(), 0i32..4).prop_map(|(a, n)| Recipe::Pow(a.into(), n)),
            inner.clone().prop_map(|a| Recipe::Sin(a.into())),
            inner.prop_map(|a| Recipe::Cos(a.into())),
        ]
    })
}

fn build(r: &Recipe, s: &[Expr]) -> Expr {
    match r {
        Recipe::Sym(i) => s[*i],
        Recipe::Int(n) => Expr::int(*n),
        Recipe::Frac(p, q) => Expr::rational(*p, *q),
        Recipe::Add(a, b) => build(a, s) + build(b, s),
        Recipe::Sub(a, b) => build(a, s) - build(b, s),
        Recipe::Mul(a, b) => build(a, s) * build(b, s),
        Recipe::Pow(a, n) => build(a, s).powi(*n),
        Recipe::Sin(a) => build(a, s).sin(),
        Recipe::Cos(a) => build(a, s).cos(),
        Recipe::TrigSum(is_sin, i, m, j, n) => {
            let arg = s[*i] * Expr::int(*m) + s[*j] * Expr::int(*n);
            if *is_sin { arg.sin() } else { arg.cos() }
        }
    }
}

fn point() -> impl Strategy<Value = [f64; 4]> {
    [-1.5f64..1.5, -1.5f64..1.5, -3.2f64..3.2, -3.2f64..3.2]
}

fn value_at(e: Expr, x: &[f64; 4]) -> f64 {
    let s = symbols();
    eval(e, &|v| s.iter().position(|&t| t == v).map(|i| x[i])).expect("all symbols known")
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + scale)
}

/// Magnitude of the terms of a value, for a tolerance that follows cancellation.
fn scale_of(e: Expr, x: &[f64; 4]) -> f64 {
    e.terms()
        .iter()
        .map(|(t, c)| (c.to_f64() * value_at(*t, x)).abs())
        .sum::<f64>()
        .max(value_at(e, x).abs())
}

// ---- an interpreter of the emitted Rust, so CSE and printing are checked as code ----------

fn run_emitted(outputs: &[Output], env: &HashMap<String, f64>, opts: Lowering) -> Vec<f64> {
    let body = lower(outputs, opts);
    let lets = &body.lets;
    let results = &body.results;
    let block: syn::Block =
        syn::parse2(quote::quote! { { #(#lets)* (#(#results,)*) } }).expect("emitted code parses");
    let mut env = env.clone();
    let mut out = Vec::new();
    for stmt in &block.stmts {
        match stmt {
            syn::Stmt::Local(local) => {
                let init = &local.init.as_ref().expect("let with a value").expr;
                match &local.pat {
                    syn::Pat::Ident(p) => {
                        let v = interp(init, &env);
                        env.insert(p.ident.to_string(), v);
                    }
                    syn::Pat::Tuple(t) if matches!(&**init, syn::Expr::MethodCall(c) if matches!(c.args.first(), Some(syn::Expr::Array(_)))) =>
                    {
                        // let ([s_a, s_b], [c_a, c_b]) = lanes.sin_cos_n([a, b]);
                        let syn::Expr::MethodCall(call) = &**init else {
                            unreachable!()
                        };
                        assert_eq!(call.method, "sin_cos_n");
                        let syn::Expr::Array(args) = &call.args[0] else {
                            panic!("array argument")
                        };
                        let x: Vec<f64> = args.elems.iter().map(|a| interp(a, &env)).collect();
                        for (k, side) in t.elems.iter().enumerate() {
                            let syn::Pat::Slice(names) = side else {
                                panic!("slice pattern")
                            };
                            for (p, &v) in names.elems.iter().zip(&x) {
                                if let syn::Pat::Ident(i) = p {
                                    env.insert(
                                        i.ident.to_string(),
                                        if k == 0 { v.sin() } else { v.cos() },
                                    );
                                }
                            }
                        }
                    }
                    syn::Pat::Tuple(t) => {
                        // let (s_x, c_x) = x.sin_cos(); or = lanes.sin_cos(x), `_` for a side
                        // that is not used.
                        let x = match &**init {
                            syn::Expr::MethodCall(m) if m.method == "sin_cos" => {
                                match m.args.first() {
                                    None => interp(&m.receiver, &env),
                                    Some(a) => interp(a, &env),
                                }
                            }
                            _ => panic!("tuple from sin_cos"),
                        };
                        for (k, p) in t.elems.iter().enumerate() {
                            if let syn::Pat::Ident(i) = p {
                                env.insert(
                                    i.ident.to_string(),
                                    if k == 0 { x.sin() } else { x.cos() },
                                );
                            }
                        }
                    }
                    _ => panic!("unexpected pattern"),
                }
            }
            syn::Stmt::Expr(syn::Expr::Tuple(t), None) => {
                out = t.elems.iter().map(|e| interp(e, &env)).collect();
            }
            other => panic!("unexpected statement {}", quote::quote!(#other)),
        }
    }
    out
}

/// Arithmetic operations in emitted code, counted on the syn tree: binary `+ - * /` between
/// non-constant operands, and `n - 1` multiplications per `powi(n)`.
fn count_ops(outputs: &[Output]) -> (usize, usize) {
    let body = lower(outputs, Lowering::default());
    let lets = &body.lets;
    let results = &body.results;
    let block: syn::Block =
        syn::parse2(quote::quote! { { #(#lets)* (#(#results,)*) } }).expect("emitted code parses");
    fn constant(e: &syn::Expr) -> bool {
        match e {
            syn::Expr::Lit(_) => true,
            syn::Expr::Paren(p) => constant(&p.expr),
            syn::Expr::Unary(u) => constant(&u.expr),
            syn::Expr::Binary(b) => constant(&b.left) && constant(&b.right),
            _ => false,
        }
    }
    fn walk(e: &syn::Expr) -> usize {
        match e {
            syn::Expr::Binary(b) => {
                let own = usize::from(!(constant(&b.left) && constant(&b.right)));
                own + walk(&b.left) + walk(&b.right)
            }
            syn::Expr::Paren(p) => walk(&p.expr),
            syn::Expr::Unary(u) => walk(&u.expr),
            syn::Expr::MethodCall(m) => {
                let n = match (m.method.to_string().as_str(), m.args.first()) {
                    ("powi", Some(syn::Expr::Lit(l))) => match &l.lit {
                        syn::Lit::Int(i) => i.base10_parse::<usize>().expect("int") - 1,
                        _ => 0,
                    },
                    _ => 0,
                };
                n + walk(&m.receiver)
            }
            syn::Expr::Tuple(t) => t.elems.iter().map(walk).sum(),
            _ => 0,
        }
    }
    let mut n = 0;
    for stmt in &block.stmts {
        match stmt {
            syn::Stmt::Local(l) => n += walk(&l.init.as_ref().expect("init").expr),
            syn::Stmt::Expr(e, _) => n += walk(e),
            _ => {}
        }
    }
    (n, body.ops.arithmetic())
}

fn interp(e: &syn::Expr, env: &HashMap<String, f64>) -> f64 {
    use syn::{BinOp, Expr as E, Lit, UnOp};
    match e {
        E::Lit(l) => match &l.lit {
            Lit::Float(f) => f.base10_parse().expect("float"),
            Lit::Int(i) => i.base10_parse::<i64>().expect("int") as f64,
            _ => panic!("literal"),
        },
        E::Path(p) => {
            let name = p.path.get_ident().expect("ident").to_string();
            *env.get(&name).unwrap_or_else(|| panic!("unbound {name}"))
        }
        E::Paren(p) => interp(&p.expr, env),
        E::Unary(u) => match u.op {
            UnOp::Neg(_) => -interp(&u.expr, env),
            _ => panic!("unary"),
        },
        E::Binary(b) => {
            let (l, r) = (interp(&b.left, env), interp(&b.right, env));
            match b.op {
                BinOp::Add(_) => l + r,
                BinOp::Sub(_) => l - r,
                BinOp::Mul(_) => l * r,
                BinOp::Div(_) => l / r,
                _ => panic!("binary op"),
            }
        }
        E::MethodCall(m) => {
            let x = interp(&m.receiver, env);
            match m.method.to_string().as_str() {
                "sin" => x.sin(),
                "cos" => x.cos(),
                "powi" => {
                    let n = interp(&m.args[0], env);
                    x.powi(n as i32)
                }
                other => panic!("method {other}"),
            }
        }
        other => panic!("unexpected expression {}", quote::quote!(#other)),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn simplify_and_factor_preserve_value(r in recipe(), x in point()) {
        let e = build(&r, &symbols());
        let s = simplify(e);
        let scale = scale_of(s, &x);
        let (v, vs) = (value_at(e, &x), value_at(s, &x));
        prop_assert!(close(v, vs, scale), "{e} = {v} but simplified {s} = {vs}");
        let h = horner(s);
        prop_assert!(close(v, value_at(h, &x), scale), "horner changed the value of {s}");
        let c = compact(s);
        prop_assert!(close(v, value_at(c, &x), scale), "compact changed the value of {s}: {c}");
        prop_assert_eq!(simplify(c), s, "compact form has a different normal form");
    }

    /// Idempotence that the memo cannot answer: `simplify` records `r -> r` for each result
    /// `r`, so the caches are emptied before the result is simplified again.
    #[test]
    fn simplify_is_idempotent_on_fresh_caches(r in recipe()) {
        let e = build(&r, &symbols());
        let s = simplify(e);
        clear_caches();
        let again = simplify(s);
        prop_assert_eq!(again, s, "the normal form {} simplifies to {}", s, again);
        clear_caches();
        prop_assert_eq!(simplify(e), s, "recomputed without the caches, {} changed", e);
    }

    /// The same recipe in another thread (another arena, with the symbols and an unrelated
    /// expression made first, so the ids differ) prints the same normal form.
    #[test]
    fn simplify_is_the_same_in_a_fresh_thread(r in recipe(), decoy in recipe()) {
        let here = format!("{}", simplify(build(&r, &symbols())));
        let there = std::thread::spawn(move || {
            let mut s: Vec<Expr> = NAMES.iter().rev().map(|n| Expr::parameter(n)).collect();
            s.reverse();
            let _ = simplify(build(&decoy, &s) + Expr::parameter("unrelated"));
            format!("{}", simplify(build(&r, &s)))
        })
        .join()
        .expect("the other thread does not panic");
        prop_assert_eq!(there, here);
    }

    /// Algebraic laws whose two sides are different nodes before simplification.
    #[test]
    fn simplify_respects_the_laws_of_a_ring(r in recipe(), q in recipe(), p in recipe()) {
        let s = symbols();
        let (a, b, c) = (build(&r, &s), build(&q, &s), build(&p, &s));
        // Simplifying the parts first changes nothing.
        prop_assert_eq!(simplify(a + b), simplify(simplify(a) + simplify(b)));
        prop_assert_eq!(simplify(a * b), simplify(simplify(b) * simplify(a)));
        // Distributivity and a difference of squares (construction distributes nothing).
        prop_assert_eq!(simplify(a * (b + c)), simplify(a * b + a * c));
        prop_assert_eq!(
            simplify((a + b) * (a - b) - (a.powi(2) - b.powi(2))),
            Expr::ZERO
        );
    }

    #[test]
    fn derivatives_agree_with_finite_differences(r in recipe(), x in point(), k in 0usize..4) {
        let s = symbols();
        let e = build(&r, &s);
        let d = simplify(diff(e, s[k]));
        // Central difference with Richardson extrapolation: error O(h^4). The difference of
        // two step sizes estimates that error; the oracle is held to it, and cases it cannot
        // resolve (fast oscillation) are discarded rather than judged.
        let f = |h: f64| {
            let mut y = x;
            y[k] += h;
            value_at(e, &y)
        };
        let fd = |h: f64| (f(h) - f(-h)) / (2.0 * h);
        let rich = |h: f64| (4.0 * fd(h / 2.0) - fd(h)) / 3.0;
        let (coarse, fine) = (rich(2e-3), rich(1e-3));
        let estimate = (coarse - fine).abs();
        let exact = value_at(d, &x);
        let scale = scale_of(d, &x) + scale_of(simplify(e), &x);
        prop_assume!(estimate < 1e-4 * (1.0 + scale));
        prop_assert!((fine - exact).abs() <= 1e-6 * (1.0 + scale) + 2.0 * estimate,
            "d/d{} of {e}: exact {exact}, finite difference {fine} (estimate {estimate})", NAMES[k]);
    }

    #[test]
    fn emitted_code_computes_the_expressions(r in recipe(), q in recipe(), x in point()) {
        let s = symbols();
        let (a, b) = (simplify(build(&r, &s)), simplify(build(&q, &s)));
        // Shared subexpressions between outputs exercise the bindings.
        let outputs = vec![
            Output { label: "o1".into(), expr: a },
            Output { label: "o2".into(), expr: simplify(a * b + b) },
            Output { label: "o3".into(), expr: b },
        ];
        let env: HashMap<String, f64> =
            NAMES.iter().zip(x.iter()).map(|(n, v)| (n.to_string(), *v)).collect();
        let (counted, reported) = count_ops(&outputs);
        prop_assert_eq!(counted, reported, "reported operation count differs from the code");
        let kernel = Lowering { trig_kernel: Some("lanes"), ..Lowering::default() };
        for opts in [Lowering::default(), kernel] {
            let got = run_emitted(&outputs, &env, opts);
            for (o, g) in outputs.iter().zip(&got) {
                let want = value_at(o.expr, &x);
                let scale = scale_of(o.expr, &x);
                prop_assert!(close(want, *g, scale), "{}: emitted {g}, expected {want} for {}", o.label, o.expr);
            }
        }
    }
}

#[test]
fn time_derivative_of_a_pendulum_position() {
    let th = Expr::symbol("theta", SymbolKind::Coordinate);
    let thd = Expr::symbol_of_order("theta", SymbolKind::Coordinate, 1);
    let thdd = Expr::symbol_of_order("theta", SymbolKind::Coordinate, 2);
    let l = Expr::parameter("l");
    let x = l * th.sin();
    assert_eq!(
        simplify(dt(dt(x))),
        simplify(l * th.cos() * thdd - l * th.sin() * thd * thd)
    );
}

#[test]
fn angle_sum_identities_are_exact() {
    let d = Expr::parameter("delta");
    let p = Expr::parameter("psi");
    let lhs = (d - p).cos();
    let rhs = d.cos() * p.cos() + d.sin() * p.sin();
    assert_eq!(simplify(lhs), simplify(rhs));
    assert_eq!(
        simplify((Expr::int(3) * d).sin()),
        simplify(Expr::int(3) * d.sin() - Expr::int(4) * d.sin().powi(3))
    );
}
