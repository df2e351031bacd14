//! Emission of Rust source: common subexpressions, `let` bindings with stable names, tokens
//! through `quote`, parsed into a `syn::File` (invalid Rust fails here) and formatted.

use std::collections::{BTreeMap, HashMap};

use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

use crate::compact::compact;
use crate::expr::{Expr, Node};
use crate::factor::horner;
use crate::names::Names;
use crate::rational::Rational;
use crate::trig::simplify;

/// Operation counts of emitted code.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpCount {
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications (a power x^n counts n - 1).
    pub mul: usize,
    /// Divisions.
    pub div: usize,
    /// Calls of sin or cos (`sin_cos` counts two).
    pub trig: usize,
}

impl OpCount {
    /// Arithmetic operations: additions, multiplications, divisions.
    pub fn arithmetic(&self) -> usize {
        self.add + self.mul + self.div
    }

    fn plus(&mut self, o: OpCount) {
        self.add += o.add;
        self.mul += o.mul;
        self.div += o.div;
        self.trig += o.trig;
    }
}

/// Operation count of an expression tree evaluated without sharing: each node as many times
/// as it is reached. This is the cost "before CSE".
pub fn tree_ops(e: Expr) -> OpCount {
    let mut memo: HashMap<Expr, OpCount> = HashMap::new();
    tree_ops_rec(e, &mut memo)
}

fn tree_ops_rec(e: Expr, memo: &mut HashMap<Expr, OpCount>) -> OpCount {
    if let Some(&c) = memo.get(&e) {
        return c;
    }
    let mut c = own_ops(e);
    for ch in e.children() {
        c.plus(tree_ops_rec(ch, memo));
    }
    memo.insert(e, c);
    c
}

/// The coefficient shared by every term of a sum of two or more non-constant terms, when it
/// is not one and multiplies exactly (an integer or a binary fraction): emitted once.
fn common_factor_of_sum(terms: &[(Expr, Rational)]) -> Option<Rational> {
    let k = terms.first()?.1.abs();
    let d = k.denom();
    let exact = k.is_integer() || d & (d - 1) == 0;
    (terms.len() >= 2
        && !k.is_one()
        && exact
        && terms.iter().all(|(t, c)| !t.is_one() && c.abs() == k))
    .then_some(k)
}

/// The operations of a node itself, children excluded.
fn own_ops(e: Expr) -> OpCount {
    let mut c = OpCount::default();
    match &*e.node() {
        Node::Num(_) | Node::Sym(_) => {}
        Node::Sin(_) | Node::Cos(_) => c.trig = 1,
        Node::Add(terms) if common_factor_of_sum(terms).is_some() => {
            c.add = terms.len() - 1;
            c.mul = 1;
        }
        Node::Add(terms) => {
            c.add = terms.len().saturating_sub(1);
            // As emitted: `2.0 * t`, `0.5 * t`, `t / 3.0`, `2.0 * t / 3.0`.
            for (t, q) in terms.iter() {
                let a = q.abs();
                if t.is_one() || a.is_one() {
                    continue;
                }
                let d = a.denom();
                if a.is_integer() || d & (d - 1) == 0 {
                    c.mul += 1;
                } else {
                    c.div += 1;
                    c.mul += usize::from(a.numer() != 1);
                }
            }
        }
        Node::Mul(factors) => {
            let num: i32 = factors.iter().filter(|f| f.1 > 0).map(|f| f.1).sum();
            let den: i32 = factors.iter().filter(|f| f.1 < 0).map(|f| -f.1).sum();
            c.mul = (num.max(1) - 1 + (den.max(1) - 1)) as usize;
            c.div = usize::from(den > 0);
        }
    }
    c
}

/// A value computed by a function: a name for docs and the expression.
#[derive(Clone, Debug)]
pub struct Output {
    /// Label used to name the subexpressions first needed by this output: `m12`, `c1`.
    pub label: String,
    /// The expression.
    pub expr: Expr,
}

/// The body of one emitted function: bindings, then the result expressions.
pub struct Body {
    /// `let` statements in dependency order.
    pub lets: Vec<TokenStream>,
    /// One expression per output.
    pub results: Vec<TokenStream>,
    /// Symbols the body reads (leaves), sorted by the structural order.
    pub symbols: Vec<Expr>,
    /// Operations after CSE.
    pub ops: OpCount,
    /// Operations of the same outputs without sharing (before CSE, after factoring).
    pub ops_before_cse: OpCount,
}

/// Options of [`lower`].
#[derive(Clone, Copy, Debug)]
pub struct Lowering<'a> {
    /// Recombine products of sines and cosines into functions of angle sums and differences
    /// (see [`crate::compact`]); each such function is computed once from the sines and
    /// cosines of the single angles, so no sin/cos call is added.
    pub compact: bool,
    /// Factor each output with the greedy Horner scheme before CSE.
    pub factor: bool,
    /// The name of a value implementing the emitted kernel's [`crate::Lanes`] (`lanes`):
    /// with it, the sines and cosines of all angles come from one call in vector lanes,
    /// `lanes.sin_cos_n([..])`; without it, from `f64::sin_cos` per angle.
    pub trig_kernel: Option<&'a str>,
}

impl Default for Lowering<'_> {
    fn default() -> Self {
        Lowering {
            compact: true,
            factor: true,
            trig_kernel: None,
        }
    }
}

/// The name of an angle combination: `delta - psi` gives `delta_m_psi`.
fn angle_name(arg: Expr) -> Option<String> {
    let mut name = String::new();
    for (i, (t, c)) in arg.terms().into_iter().enumerate() {
        let s = t.as_symbol()?;
        if !c.is_integer() {
            return None;
        }
        if i > 0 {
            name.push_str(if c.is_negative() { "_m_" } else { "_p_" });
        } else if c.is_negative() {
            name.push_str("m_");
        }
        let n = c.numer().abs();
        if n != 1 {
            name.push_str(&n.to_string());
        }
        name.push_str(&s.ident());
    }
    Some(name)
}

/// Lower outputs to Rust: factor, find shared subexpressions, name them, emit tokens. The
/// names are bound in a scope of their own that holds the outputs' symbols; see
/// [`lower_in`] to lower into the scope of a whole function.
pub fn lower(outputs: &[Output], opts: Lowering<'_>) -> Body {
    let mut names = Names::with_reserved(outputs.iter().flat_map(|o| {
        o.expr
            .free_symbols()
            .into_iter()
            .map(|s| s.as_symbol().expect("symbol").ident())
    }));
    if let Some(lanes) = opts.trig_kernel {
        names.fresh(lanes);
    }
    lower_in(outputs, opts, &mut names)
}

/// [`lower`] into the scope `names`, which must already hold every symbol the outputs read
/// and the function's arguments: every name made here is taken from it.
///
/// Sin and cos of a symbol are always bound, preferably as `s_<name>` and `c_<name>` (one
/// `sin_cos` call when both are used); any other node that is used twice or more becomes a
/// binding named `<label>_<k>` after the first output that needs it, so a change in one
/// output renames only that output's subexpressions.
pub fn lower_in(outputs: &[Output], opts: Lowering<'_>, names: &mut Names) -> Body {
    if !opts.compact {
        return lower_forms(outputs, false, opts, names);
    }
    // The compact forms read better, but among many angles their combinations can cost more
    // than the sharing they prevent: keep whichever evaluates with fewer operations (ties go
    // to the compact forms). Counting is cheap; only the winner is lowered to tokens.
    let short = cse_ops(&forms(outputs, true, opts.factor));
    let plain = cse_ops(&forms(outputs, false, opts.factor));
    lower_forms(outputs, short <= plain, opts, names)
}

/// The expressions as they will be evaluated: compact or plain, factored or not.
fn forms(outputs: &[Output], use_compact: bool, factor: bool) -> Vec<Expr> {
    outputs
        .iter()
        .map(|o| {
            let e = if use_compact { compact(o.expr) } else { o.expr };
            if factor { horner(e) } else { e }
        })
        .collect()
}

/// Arithmetic operations of the outputs with every distinct node evaluated once: what
/// [`lower`] emits (sines and cosines of angle combinations from their expansions).
fn cse_ops(exprs: &[Expr]) -> usize {
    let mut seen = std::collections::HashSet::new();
    let mut stack: Vec<Expr> = exprs.to_vec();
    let mut ops = OpCount::default();
    while let Some(e) = stack.pop() {
        if !seen.insert(e) {
            continue;
        }
        if combination_angle(e).is_some() {
            stack.push(horner(simplify(e)));
            continue;
        }
        if !is_trig_of_symbol(e) {
            ops.plus(own_ops(e));
        }
        stack.extend(e.children());
    }
    ops.arithmetic()
}

fn is_trig_of_symbol(e: Expr) -> bool {
    matches!(&*e.node(), Node::Sin(a) | Node::Cos(a) if a.as_symbol().is_some())
}

/// The argument of a sine or cosine of an integer combination of two or more symbols (not
/// of a single symbol): such a node is computed from the single angles' sines and cosines.
fn combination_angle(e: Expr) -> Option<Expr> {
    match &*e.node() {
        Node::Sin(a) | Node::Cos(a) if a.as_symbol().is_none() && angle_name(*a).is_some() => {
            Some(*a)
        }
        _ => None,
    }
}

/// A sine or cosine of an angle combination, with its name and its expansion into the
/// single angles' sines and cosines.
struct Combo {
    node: Expr,
    name: String,
    expansion: Expr,
}

/// The statements and costs of a body as they are written.
struct Writer {
    lets: Vec<TokenStream>,
    ops: OpCount,
}

fn lower_forms(
    outputs: &[Output],
    use_compact: bool,
    opts: Lowering<'_>,
    names: &mut Names,
) -> Body {
    let exprs = forms(outputs, use_compact, opts.factor);
    let mut refs: HashMap<Expr, usize> = HashMap::new();
    let mut order: Vec<Expr> = Vec::new();
    for &e in &exprs {
        count_refs(e, &mut refs, &mut order);
    }
    let mut ops_before_cse = OpCount::default();
    for &e in &exprs {
        ops_before_cse.plus(tree_ops(e));
    }
    let mut scope = Bindings::default();
    let mut out = Writer {
        lets: Vec::new(),
        ops: OpCount::default(),
    };
    let mut combos = angle_combinations(&order);
    let (symbols, angles) = trig_atoms(&order, &combos, &mut scope, names);
    trig_calls(&angles, opts.trig_kernel, &mut out);
    for c in &mut combos {
        c.name = names.fresh(&c.name);
        scope.names.insert(c.node, c.name.clone());
    }
    plan_pairs(&exprs, &combos, &refs, &mut scope, names);
    for c in &combos {
        let (tokens, _) = tokens_of(c.expansion, &scope, true);
        let ident = format_ident!("{}", c.name);
        out.lets.extend(scope.take_pending());
        out.lets.push(quote! { let #ident = #tokens; });
        out.ops.plus(unshared_ops(c.expansion, &scope));
    }
    let results = shared_bindings_and_results(outputs, &exprs, &refs, &mut scope, names, &mut out);
    out.ops.plus(scope.temp_ops.get());
    Body {
        lets: out.lets,
        results,
        symbols,
        ops: out.ops,
        ops_before_cse,
    }
}

/// Step 1: the sines and cosines of angle combinations in the outputs, with their preferred
/// names `s_<angles>` / `c_<angles>` and expanded into the single angles' atoms, in the order
/// of their names.
fn angle_combinations(order: &[Expr]) -> Vec<Combo> {
    let mut combos: Vec<(Expr, String, Expr)> = Vec::new();
    for &e in order {
        if let Some(a) = combination_angle(e) {
            let f = if matches!(&*e.node(), Node::Sin(_)) {
                "s"
            } else {
                "c"
            };
            let n = angle_name(a).expect("combination angles have names");
            combos.push((e, format!("{f}_{n}"), horner(simplify(e))));
        }
    }
    combos.sort_by(|a, b| a.1.cmp(&b.1));
    combos
        .into_iter()
        .map(|(node, name, expansion)| Combo {
            node,
            name,
            expansion,
        })
        .collect()
}

/// The angles whose sine (first) or cosine (second) is used, by angle identifier, with the
/// bound names of those atoms.
type Angles = BTreeMap<String, (Option<String>, Option<String>)>;

/// Step 2: the symbols the body reads and the sines and cosines of single symbols, named
/// `s_<angle>` and `c_<angle>`.
fn trig_atoms(
    order: &[Expr],
    combos: &[Combo],
    scope: &mut Bindings,
    names: &mut Names,
) -> (Vec<Expr>, Angles) {
    let mut combo_nodes: Vec<Expr> = Vec::new();
    for c in combos {
        let mut seen = std::collections::HashSet::new();
        post_order(c.expansion, &mut seen, &mut combo_nodes);
    }
    let mut symbols = Vec::new();
    let mut angles = Angles::new();
    for &e in order.iter().chain(&combo_nodes) {
        match &*e.node() {
            Node::Sym(_) if !symbols.contains(&e) => symbols.push(e),
            Node::Sin(a) | Node::Cos(a)
                if a.as_symbol().is_some() && !scope.names.contains_key(&e) =>
            {
                let id = a.as_symbol().expect("symbol").ident();
                let is_sin = matches!(&*e.node(), Node::Sin(_));
                let name = names.fresh(&format!("{}_{id}", if is_sin { "s" } else { "c" }));
                let entry = angles.entry(id).or_insert((None, None));
                if is_sin {
                    entry.0 = Some(name.clone());
                } else {
                    entry.1 = Some(name.clone());
                }
                scope.names.insert(e, name);
            }
            _ => {}
        }
    }
    symbols.sort_by(|a, b| a.structural_cmp(*b));
    (symbols, angles)
}

/// Step 3: the calls that compute the sines and cosines of every angle.
fn trig_calls(angles: &Angles, kernel: Option<&str>, out: &mut Writer) {
    let side = |name: &Option<String>| match name {
        Some(n) => {
            let id = format_ident!("{}", n);
            quote! { #id }
        }
        None => quote! { _ },
    };
    match kernel {
        Some(lanes) if angles.len() >= 2 => {
            // One call for every angle: `let ([s_a, s_b], [c_a, c_b]) = lanes.sin_cos_n([a, b]);`
            let lanes = format_ident!("{}", lanes);
            let args: Vec<TokenStream> = angles
                .keys()
                .map(|id| {
                    let a = format_ident!("{}", id);
                    quote! { #a }
                })
                .collect();
            let sins: Vec<TokenStream> = angles.values().map(|(s, _)| side(s)).collect();
            let coss: Vec<TokenStream> = angles.values().map(|(_, c)| side(c)).collect();
            out.lets.push(
                quote! { let ([#(#sins),*], [#(#coss),*]) = #lanes.sin_cos_n([#(#args),*]); },
            );
            out.ops.trig += 2 * angles.len();
        }
        Some(lanes) => {
            // One angle: the same kernel, so every function rounds its sines alike.
            let lanes = format_ident!("{}", lanes);
            for (id, (s, c)) in angles {
                let a = format_ident!("{}", id);
                let (sn, cn) = (side(s), side(c));
                out.lets
                    .push(quote! { let (#sn, #cn) = #lanes.sin_cos(#a); });
                out.ops.trig += 2;
            }
        }
        None => {
            for (id, (s, c)) in angles {
                let a = format_ident!("{}", id);
                match (s, c) {
                    (Some(_), Some(_)) => {
                        let (sn, cn) = (side(s), side(c));
                        out.lets.push(quote! { let (#sn, #cn) = #a.sin_cos(); });
                        out.ops.trig += 2;
                    }
                    (Some(_), None) => {
                        let sn = side(s);
                        out.lets.push(quote! { let #sn = #a.sin(); });
                        out.ops.trig += 1;
                    }
                    (None, Some(_)) => {
                        let cn = side(c);
                        out.lets.push(quote! { let #cn = #a.cos(); });
                        out.ops.trig += 1;
                    }
                    (None, None) => {}
                }
            }
        }
    }
}

/// Step 4: the products among the outputs (and the combinations' expansions) regroup their
/// factors into pairs shared across products (`let l_m_p = l * m_p;`), named after their
/// factors.
fn plan_pairs(
    exprs: &[Expr],
    combos: &[Combo],
    refs: &HashMap<Expr, usize>,
    scope: &mut Bindings,
    names: &mut Names,
) {
    let bound = |n: Expr| {
        scope.names.contains_key(&n) || (is_compound(n) && refs.get(&n).copied().unwrap_or(0) >= 2)
    };
    let mut muls: Vec<Expr> = Vec::new();
    let mut seen = std::collections::HashSet::new();
    let mut stack: Vec<Expr> = exprs.to_vec();
    stack.extend(combos.iter().map(|c| c.expansion));
    while let Some(e) = stack.pop() {
        if !seen.insert(e) {
            continue;
        }
        if is_trig_of_symbol(e) || combos.iter().any(|c| c.node == e) {
            continue;
        }
        if matches!(&*e.node(), Node::Mul(_)) {
            muls.push(e);
        }
        stack.extend(eval_children(e));
    }
    muls.sort_by(|a, b| a.structural_cmp(*b));
    let label = |it: Item, temps: &[Pair]| -> String {
        match it {
            Item::Temp(t) => temps[t].2.clone(),
            Item::Factor(b, x) => {
                let base = match (b.as_symbol(), scope.names.get(&b)) {
                    (Some(s), _) => s.ident(),
                    (None, Some(n)) => n.clone(),
                    (None, None) if bound(b) => "t".to_string(),
                    (None, None) => "x".to_string(),
                };
                if x == 1 { base } else { format!("{base}{x}") }
            }
        }
    };
    let (plan, temps) = pair_products(&muls, &label, names);
    scope.muls = plan;
    scope.emitted = std::cell::RefCell::new(vec![false; temps.len()]);
    scope.temps = temps;
}

/// Step 5: the compound nodes used twice or more, bound in the order the outputs first need
/// them (post-order) and named `<label>_<k>` after that output; then the results.
fn shared_bindings_and_results(
    outputs: &[Output],
    exprs: &[Expr],
    refs: &HashMap<Expr, usize>,
    scope: &mut Bindings,
    names: &mut Names,
    out: &mut Writer,
) -> Vec<TokenStream> {
    let mut counters: HashMap<String, usize> = HashMap::new();
    let mut results = Vec::new();
    for (o, &e) in outputs.iter().zip(exprs) {
        let mut stack_order = Vec::new();
        post_order(e, &mut std::collections::HashSet::new(), &mut stack_order);
        for n in stack_order {
            if scope.contains_key(&n) || !is_compound(n) || refs.get(&n).copied().unwrap_or(0) < 2 {
                continue;
            }
            let k = counters.entry(o.label.clone()).or_insert(0);
            let name = names.fresh(&format!("{}_{}", o.label, k));
            *k += 1;
            let (tokens, _) = tokens_of(n, scope, true);
            let ident = format_ident!("{}", name);
            out.lets.extend(scope.take_pending());
            out.lets.push(quote! { let #ident = #tokens; });
            // The node's own operations and those of its children evaluated inline.
            let mut own = planned_ops(n, scope);
            for ch in eval_children(n) {
                if !scope.contains_key(&ch) {
                    own.plus(unshared_ops(ch, scope));
                }
            }
            out.ops.plus(own);
            scope.names.insert(n, name);
        }
        let (tokens, _) = result_tokens(e, scope);
        out.lets.extend(scope.take_pending());
        results.push(tokens);
        if !scope.contains_key(&e) {
            out.ops.plus(unshared_ops(e, scope));
        }
    }
    results
}

fn is_compound(e: Expr) -> bool {
    matches!(
        &*e.node(),
        Node::Add(_) | Node::Mul(_) | Node::Sin(_) | Node::Cos(_)
    )
}

fn count_refs(e: Expr, refs: &mut HashMap<Expr, usize>, order: &mut Vec<Expr>) {
    let n = refs.entry(e).or_insert(0);
    *n += 1;
    if *n > 1 {
        return;
    }
    order.push(e);
    // A sine or cosine of an angle combination is computed from the single angles' atoms:
    // its argument is not evaluated, so it is not counted as a use.
    if combination_angle(e).is_some() {
        return;
    }
    for c in eval_children(e) {
        count_refs(c, refs, order);
    }
}

fn post_order(e: Expr, seen: &mut std::collections::HashSet<Expr>, out: &mut Vec<Expr>) {
    if !seen.insert(e) {
        return;
    }
    for c in eval_children(e) {
        post_order(c, seen, out);
    }
    out.push(e);
}

/// The node of a factor's power, `b^x` for `|x| >= 2`: shared like any other node when two
/// products (or a product and a sum) use the same power.
fn power_node(b: Expr, x: i32) -> Option<Expr> {
    (x.abs() >= 2).then(|| Expr::product_of([(b, x.abs())]))
}

/// The values a node is computed from: its children, with a product's powers `b^x` as nodes
/// of their own (a lone power `b^x` is computed from `b`).
fn eval_children(e: Expr) -> Vec<Expr> {
    match &*e.node() {
        Node::Mul(f) if f.len() == 1 => vec![f[0].0],
        Node::Mul(f) => f
            .iter()
            .map(|&(b, x)| power_node(b, x).unwrap_or(b))
            .collect(),
        _ => e.children(),
    }
}

/// The operations of a node itself as emitted: a product with regrouped factors costs one
/// multiplication per item after the first (the pairs' own cost is counted once, when they
/// are written).
fn planned_ops(e: Expr, scope: &Bindings) -> OpCount {
    if !matches!(&*e.node(), Node::Mul(_)) {
        return own_ops(e);
    }
    let factors = e.factors();
    let items: Vec<Item> = scope.muls.get(&e).cloned().unwrap_or_else(|| {
        factors
            .iter()
            .filter(|f| f.1 > 0)
            .map(|&(b, x)| Item::Factor(b, x))
            .collect()
    });
    let den: Vec<Item> = factors
        .iter()
        .filter(|f| f.1 < 0)
        .map(|&(b, x)| Item::Factor(b, -x))
        .collect();
    let cost = |list: &[Item]| -> usize {
        list.len().saturating_sub(1)
            + list
                .iter()
                .map(|&it| scope.item_cost(it, Some(e)))
                .sum::<usize>()
    };
    OpCount {
        mul: cost(&items) + cost(&den),
        div: usize::from(!den.is_empty()),
        ..OpCount::default()
    }
}

/// Operations of an output expression that are not inside a named binding.
fn unshared_ops(e: Expr, names: &Bindings) -> OpCount {
    let mut c = planned_ops(e, names);
    for ch in eval_children(e) {
        if !names.contains_key(&ch) {
            c.plus(unshared_ops(ch, names));
        }
    }
    c
}

/// A factor of a product after pairing: a base with its exponent, or a shared pair.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
enum Item {
    Factor(Expr, i32),
    Temp(usize),
}

impl Item {
    /// A total order on items that depends only on content: factors by the structural order
    /// of their base, then exponent; pairs by the order they were made.
    fn order(self, other: Item) -> std::cmp::Ordering {
        match (self, other) {
            (Item::Factor(a, x), Item::Factor(b, y)) => a.structural_cmp(b).then(x.cmp(&y)),
            (Item::Factor(..), Item::Temp(_)) => std::cmp::Ordering::Less,
            (Item::Temp(_), Item::Factor(..)) => std::cmp::Ordering::Greater,
            (Item::Temp(a), Item::Temp(b)) => a.cmp(&b),
        }
    }
}

/// What the emitter knows while writing tokens: the names of bound nodes and the products
/// whose factors were regrouped into shared pairs (`let l_m_p = l * m_p;`).
#[derive(Default)]
struct Bindings {
    names: HashMap<Expr, String>,
    /// Product node -> its positive-exponent factors regrouped.
    muls: HashMap<Expr, Vec<Item>>,
    /// Each shared pair: its two items and its name.
    temps: Vec<Pair>,
    /// Pairs already written, and `let`s waiting to be written before the next statement.
    emitted: std::cell::RefCell<Vec<bool>>,
    pending: std::cell::RefCell<Vec<TokenStream>>,
    /// Operations of the pairs written so far.
    temp_ops: std::cell::Cell<OpCount>,
}

impl Bindings {
    fn contains_key(&self, e: &Expr) -> bool {
        self.names.contains_key(e)
    }

    fn get(&self, e: &Expr) -> Option<&String> {
        self.names.get(e)
    }

    /// The name of a factor's power node, unless that node is the product being written.
    fn power_name(&self, b: Expr, x: i32, owner: Option<Expr>) -> Option<&String> {
        let p = power_node(b, x)?;
        if Some(p) == owner {
            return None;
        }
        self.names.get(&p)
    }

    /// Multiplications of an item's own power (`x.powi(3)` is two) charged to the product
    /// `owner`: only a lone power `b^x` pays for itself; inside a larger product the power is
    /// a child node of its own, named or costed once where it is evaluated.
    fn item_cost(&self, it: Item, owner: Option<Expr>) -> usize {
        match it {
            Item::Factor(b, x) if x > 1 && power_node(b, x) == owner => (x - 1) as usize,
            _ => 0,
        }
    }

    /// Multiplications of a pair's factor: a power that is not a named node is computed in
    /// the pair itself.
    fn pair_item_cost(&self, it: Item) -> usize {
        match it {
            Item::Factor(b, x) if x > 1 && self.power_name(b, x, None).is_none() => {
                (x - 1) as usize
            }
            _ => 0,
        }
    }

    /// Tokens of a factor item (writing the pair's `let` first if needed).
    fn item_tokens(&self, it: Item, owner: Option<Expr>) -> TokenStream {
        match it {
            Item::Temp(t) => {
                self.ensure_temp(t);
                let id = format_ident!("{}", self.temps[t].2);
                quote! { #id }
            }
            Item::Factor(b, x) if self.power_name(b, x, owner).is_some() => {
                let id = format_ident!("{}", self.power_name(b, x, owner).expect("checked"));
                quote! { #id }
            }
            Item::Factor(b, x) => {
                let (t, p) = tokens_of(b, self, false);
                let t = paren(t, p, 2);
                if x == 1 {
                    t
                } else {
                    let n = Literal::i32_unsuffixed(x);
                    quote! { #t.powi(#n) }
                }
            }
        }
    }

    fn ensure_temp(&self, t: usize) {
        if self.emitted.borrow()[t] {
            return;
        }
        self.emitted.borrow_mut()[t] = true;
        let (a, b, name) = self.temps[t].clone();
        let (ta, tb) = (self.item_tokens(a, None), self.item_tokens(b, None));
        let id = format_ident!("{}", name);
        self.pending
            .borrow_mut()
            .push(quote! { let #id = #ta * #tb; });
        let mut c = self.temp_ops.get();
        c.mul += 1 + self.pair_item_cost(a) + self.pair_item_cost(b);
        self.temp_ops.set(c);
    }

    fn take_pending(&self) -> Vec<TokenStream> {
        std::mem::take(&mut *self.pending.borrow_mut())
    }
}

/// A shared pair of factors: its two items and its name.
type Pair = (Item, Item, String);
/// Names an item for the name of a pair, given the pairs made so far.
type Labeler<'a> = dyn Fn(Item, &[Pair]) -> String + 'a;

/// Regroup the factors of the products in `muls` into pairs shared by two or more products,
/// round by round (most shared pair first, ties in the items' order) until no pair is shared.
fn pair_products(
    muls: &[Expr],
    label: &Labeler<'_>,
    names: &mut Names,
) -> (HashMap<Expr, Vec<Item>>, Vec<Pair>) {
    let mut lists: Vec<(Expr, Vec<Item>)> = muls
        .iter()
        .map(|&m| {
            let items: Vec<Item> = m
                .factors()
                .into_iter()
                .filter(|f| f.1 > 0)
                .map(|(b, x)| Item::Factor(b, x))
                .collect();
            (m, items)
        })
        .filter(|(_, items)| items.len() >= 2)
        .collect();
    let mut temps: Vec<Pair> = Vec::new();
    let mut used_names: std::collections::HashSet<String> = std::collections::HashSet::new();
    loop {
        let mut counts: HashMap<(Item, Item), usize> = HashMap::new();
        for (_, items) in &lists {
            for i in 0..items.len() {
                for j in i + 1..items.len() {
                    let (a, b) = if items[i].order(items[j]).is_lt() {
                        (items[i], items[j])
                    } else {
                        (items[j], items[i])
                    };
                    *counts.entry((a, b)).or_insert(0) += 1;
                }
            }
        }
        let mut cands: Vec<((Item, Item), usize)> =
            counts.into_iter().filter(|&(_, n)| n >= 2).collect();
        if cands.is_empty() {
            break;
        }
        cands.sort_by(|x, y| {
            y.1.cmp(&x.1)
                .then_with(|| x.0.0.order(y.0.0))
                .then_with(|| x.0.1.order(y.0.1))
        });
        let mut consumed: Vec<Vec<Item>> = vec![Vec::new(); lists.len()];
        let mut made = false;
        for ((a, b), _) in cands {
            let hits: Vec<usize> = (0..lists.len())
                .filter(|&k| {
                    let items = &lists[k].1;
                    items.contains(&a)
                        && items.contains(&b)
                        && !consumed[k].contains(&a)
                        && !consumed[k].contains(&b)
                })
                .collect();
            if hits.len() < 2 {
                continue;
            }
            let t = temps.len();
            let mut name = format!("{}_{}", label(a, &temps), label(b, &temps));
            if name.len() > 28 || used_names.contains(&name) {
                name = format!("p{t}");
            }
            used_names.insert(name.clone());
            let name = names.fresh(&name);
            temps.push((a, b, name));
            for k in hits {
                let items = &mut lists[k].1;
                items.retain(|&it| it != a && it != b);
                items.push(Item::Temp(t));
                consumed[k].extend([a, b, Item::Temp(t)]);
            }
            made = true;
        }
        if !made {
            break;
        }
    }
    (lists.into_iter().collect(), temps)
}

/// Precedence of emitted tokens: 0 sum, 1 product, 2 primary (ident, call, parenthesized).
type Prec = u8;

fn paren(t: TokenStream, prec: Prec, need: Prec) -> TokenStream {
    if prec < need {
        quote! { (#t) }
    } else {
        t
    }
}

/// A float literal without suffix noise: `2.0`, `0.5`.
pub fn float_literal(v: f64) -> TokenStream {
    assert!(v.is_finite(), "non-finite constant in generated code");
    let lit = Literal::f64_unsuffixed(v.abs());
    if v < 0.0 {
        quote! { -#lit }
    } else {
        quote! { #lit }
    }
}

/// A positive rational as tokens that stand alone: `2.0`, `0.5`, `1.0 / 3.0`.
fn bare_rational_tokens(q: Rational) -> (TokenStream, Prec) {
    let d = q.denom();
    let binary = d & (d - 1) == 0;
    if q.is_integer() || binary {
        (float_literal(q.to_f64()), 2)
    } else {
        let (n, d) = (float_literal(q.numer() as f64), float_literal(d as f64));
        (quote! { #n / #d }, 1)
    }
}

/// A positive rational as an operand: `2.0`, `0.5`, `(1.0 / 3.0)`.
fn rational_tokens(q: Rational) -> (TokenStream, Prec) {
    let (t, p) = bare_rational_tokens(q);
    (paren(t, p, 2), 2)
}

/// Tokens of an output `e`, which stands alone (a return value, an array entry, the left
/// factor or a term of a sum in the code that uses it): a positive fraction is written
/// `1.0 / 3.0`, without the parentheses it needs as an operand (rustc warns about them).
fn result_tokens(e: Expr, names: &Bindings) -> (TokenStream, Prec) {
    if let Node::Num(q) = &*e.node()
        && !q.is_negative()
        && names.get(&e).is_none()
    {
        return bare_rational_tokens(*q);
    }
    tokens_of(e, names, false)
}

/// Tokens of `e`: a bound node is written by its name unless `expand_self` (the binding's
/// own `let` statement); children always by name when bound.
fn tokens_of(e: Expr, names: &Bindings, expand_self: bool) -> (TokenStream, Prec) {
    if !expand_self && let Some(n) = names.get(&e) {
        let id = format_ident!("{}", n);
        return (quote! { #id }, 2);
    }
    match &*e.node() {
        Node::Num(q) => {
            if q.is_negative() {
                let (t, _) = rational_tokens(q.abs());
                (quote! { -#t }, 0)
            } else {
                rational_tokens(*q)
            }
        }
        Node::Sym(s) => {
            let id = format_ident!("{}", s.ident());
            (quote! { #id }, 2)
        }
        Node::Sin(a) | Node::Cos(a) => {
            let (t, p) = tokens_of(*a, names, false);
            let t = paren(t, p, 2);
            if matches!(&*e.node(), Node::Sin(_)) {
                (quote! { #t.sin() }, 2)
            } else {
                (quote! { #t.cos() }, 2)
            }
        }
        Node::Mul(factors) => {
            let mut num: Vec<TokenStream> = Vec::new();
            let mut den: Vec<TokenStream> = Vec::new();
            if let Some(items) = names.muls.get(&e) {
                num = items
                    .iter()
                    .map(|&it| names.item_tokens(it, Some(e)))
                    .collect();
            }
            for &(b, x) in factors.iter() {
                if x > 0 && names.muls.contains_key(&e) {
                    continue;
                }
                let f = names.item_tokens(Item::Factor(b, x.abs()), Some(e));
                if x > 0 { num.push(f) } else { den.push(f) }
            }
            let numer = if num.is_empty() {
                quote! { 1.0 }
            } else {
                join(&num, quote! { * })
            };
            if den.is_empty() {
                (numer, if num.len() == 1 { 2 } else { 1 })
            } else {
                let d = join(&den, quote! { * });
                let d = if den.len() > 1 {
                    quote! { (#d) }
                } else {
                    d
                };
                (quote! { #numer / #d }, 1)
            }
        }
        Node::Add(terms) if common_factor_of_sum(terms).is_some() => {
            // `2.0 * (a - b)` rather than `2.0 * a - 2.0 * b`.
            let k = common_factor_of_sum(terms).expect("checked");
            let inner = Expr::sum_of(terms.iter().map(|&(t, c)| (t, c / k)));
            let (tt, _) = tokens_of(inner, names, true);
            let lit = float_literal(k.to_f64());
            (quote! { #lit * (#tt) }, 1)
        }
        Node::Add(terms) => {
            // A positive term first reads better: `a - b` rather than `-b + a`.
            let mut ts: Vec<(Expr, Rational)> = terms.to_vec();
            if let Some(i) = ts.iter().position(|(_, c)| !c.is_negative()) {
                let t = ts.remove(i);
                ts.insert(0, t);
            }
            let mut out = TokenStream::new();
            let single = ts.len() == 1;
            for (i, (t, c)) in ts.iter().enumerate() {
                let a = c.abs();
                let body = if t.is_one() {
                    rational_tokens(a).0
                } else {
                    let (tt, p) = tokens_of(*t, names, false);
                    if a.is_one() {
                        paren(tt, p, 1)
                    } else if a.is_integer() || a.denom() & (a.denom() - 1) == 0 {
                        let lit = float_literal(a.to_f64());
                        let tt = paren(tt, p, 1);
                        quote! { #lit * #tt }
                    } else {
                        let n = float_literal(a.numer() as f64);
                        let d = float_literal(a.denom() as f64);
                        let tt = paren(tt, p, 1);
                        if a.numer() == 1 {
                            quote! { #tt / #d }
                        } else {
                            quote! { #n * #tt / #d }
                        }
                    }
                };
                if i == 0 {
                    if c.is_negative() {
                        out.extend(quote! { -#body });
                    } else {
                        out.extend(body);
                    }
                } else if c.is_negative() {
                    out.extend(quote! { - #body });
                } else {
                    out.extend(quote! { + #body });
                }
            }
            (out, if single { 1 } else { 0 })
        }
    }
}

fn join(items: &[TokenStream], sep: TokenStream) -> TokenStream {
    let mut out = TokenStream::new();
    for (i, t) in items.iter().enumerate() {
        if i > 0 {
            out.extend(sep.clone());
        }
        out.extend(t.clone());
    }
    out
}

/// Parse tokens as a Rust file and format them; invalid Rust is an error naming the cause.
pub fn format_file(tokens: TokenStream) -> Result<String, String> {
    let file: syn::File = syn::parse2(tokens).map_err(|e| format!("emitted invalid Rust: {e}"))?;
    Ok(prettyplease::unparse(&file))
}
