//! Generation-time name resolution of an emitted module: every identifier must be bound
//! before the file is written, so that a model derive accepts never gives a crate that rustc
//! rejects for a name.
//!
//! The check walks every function of the module in order: a name is bound when it is an
//! argument, an earlier `let` (or a pattern of `if let`, `for`, `match`), an item of the
//! module, an imported name or one of the prelude's (`Some`, `Ok`, ...). A field read through
//! a binding of one of the model's structs (`p.m_t`, `s.phi_d`) must be a field of that
//! struct, and a literal index into a state vector (`q[2]`) must be below its dimension.
//! Constructs the emitter does not write are reported rather than skipped, so the check
//! cannot pass by not looking.

use std::collections::{BTreeMap, BTreeSet};

use quote::ToTokens;

/// What the module declares for its structs: name -> fields; and the dimension of q.
pub struct Items {
    /// Struct name -> its fields.
    pub structs: BTreeMap<String, BTreeSet<String>>,
    /// Length of the coordinate vectors.
    pub dimension: usize,
}

/// (function, identifier, what is wrong).
pub type Unresolved = (String, String, String);

const PRELUDE: [&str; 8] = ["Some", "None", "Ok", "Err", "Box", "Vec", "Default", "Self"];
const CRATES: [&str; 4] = ["crate", "nalgebra", "std", "core"];

/// A binding's type, as far as the check needs it.
#[derive(Clone, Debug, PartialEq)]
enum Ty {
    /// One of the module's structs.
    Struct(String),
    /// A vector of the state's dimension.
    State,
    /// A number: a field of a struct, arithmetic, a literal.
    Scalar,
    Other,
}

struct Checker<'a> {
    items: &'a Items,
    globals: BTreeSet<String>,
    function: String,
    scopes: Vec<BTreeMap<String, Ty>>,
    /// Whether a binding may shadow another: never in the module's functions, whose every
    /// name the emitter makes fresh (a shadowed name computes wrong numbers silently);
    /// the trait methods rebind their slices as typed values on purpose.
    may_shadow: bool,
}

/// Checks every function and method of `file`.
pub fn check_module(file: &syn::File, items: &Items) -> Result<(), Unresolved> {
    let mut globals: BTreeSet<String> = PRELUDE.iter().map(|s| s.to_string()).collect();
    for item in &file.items {
        match item {
            syn::Item::Fn(f) => {
                globals.insert(f.sig.ident.to_string());
            }
            syn::Item::Const(c) => {
                globals.insert(c.ident.to_string());
            }
            syn::Item::Struct(s) => {
                globals.insert(s.ident.to_string());
            }
            syn::Item::Use(u) => use_names(&u.tree, &mut globals),
            _ => {}
        }
    }
    let mut c = Checker {
        items,
        globals,
        function: String::new(),
        scopes: Vec::new(),
        may_shadow: false,
    };
    for item in &file.items {
        match item {
            syn::Item::Fn(f) => {
                c.may_shadow = false;
                c.function(&f.sig, &f.block, None)?
            }
            syn::Item::Impl(i) => {
                let self_ty = match &*i.self_ty {
                    syn::Type::Path(p) => p.path.segments.last().map(|s| s.ident.to_string()),
                    _ => None,
                };
                c.may_shadow = true;
                for it in &i.items {
                    if let syn::ImplItem::Fn(f) = it {
                        c.function(&f.sig, &f.block, self_ty.clone())?;
                    }
                }
            }
            syn::Item::Const(_)
            | syn::Item::Struct(_)
            | syn::Item::Use(_)
            | syn::Item::Mod(_)
            | syn::Item::Type(_) => {}
            other => {
                return Err((
                    "(module)".into(),
                    other
                        .to_token_stream()
                        .to_string()
                        .chars()
                        .take(60)
                        .collect(),
                    "an item the resolution check does not know".into(),
                ));
            }
        }
    }
    Ok(())
}

fn use_names(tree: &syn::UseTree, out: &mut BTreeSet<String>) {
    match tree {
        syn::UseTree::Path(p) => use_names(&p.tree, out),
        syn::UseTree::Name(n) => {
            out.insert(n.ident.to_string());
        }
        syn::UseTree::Rename(r) => {
            out.insert(r.rename.to_string());
        }
        syn::UseTree::Group(g) => g.items.iter().for_each(|t| use_names(t, out)),
        syn::UseTree::Glob(_) => {}
    }
}

/// The type a parameter is declared with, as the check sees it.
fn ty_of(ty: &syn::Type, items: &Items) -> Ty {
    match ty {
        syn::Type::Reference(r) => ty_of(&r.elem, items),
        syn::Type::Path(p) => {
            let last = p
                .path
                .segments
                .last()
                .map(|s| s.ident.to_string())
                .unwrap_or_default();
            if items.structs.contains_key(&last) {
                Ty::Struct(last)
            } else if last.starts_with("Vector") || last == "SVector" {
                Ty::State
            } else {
                Ty::Other
            }
        }
        _ => Ty::Other,
    }
}

impl Checker<'_> {
    fn fail<T>(
        &self,
        what: impl Into<String>,
        message: impl Into<String>,
    ) -> Result<T, Unresolved> {
        Err((self.function.clone(), what.into(), message.into()))
    }

    fn bind(&mut self, name: String, ty: Ty) -> Result<(), Unresolved> {
        if !self.may_shadow && self.lookup(&name).is_some() {
            return self.fail(
                name,
                "is bound twice: the second binding would shadow the first",
            );
        }
        self.scopes.last_mut().expect("a scope").insert(name, ty);
        Ok(())
    }

    fn lookup(&self, name: &str) -> Option<&Ty> {
        self.scopes.iter().rev().find_map(|s| s.get(name))
    }

    fn function(
        &mut self,
        sig: &syn::Signature,
        block: &syn::Block,
        self_ty: Option<String>,
    ) -> Result<(), Unresolved> {
        self.function = sig.ident.to_string();
        self.scopes = vec![BTreeMap::new()];
        for input in &sig.inputs {
            match input {
                syn::FnArg::Receiver(_) => {
                    let ty = match &self_ty {
                        Some(t) if self.items.structs.contains_key(t) => Ty::Struct(t.clone()),
                        _ => Ty::Other,
                    };
                    self.bind("self".into(), ty)?;
                }
                syn::FnArg::Typed(t) => {
                    let ty = ty_of(&t.ty, self.items);
                    self.pattern(&t.pat, ty)?;
                }
            }
        }
        self.block(block)
    }

    fn block(&mut self, b: &syn::Block) -> Result<(), Unresolved> {
        self.scopes.push(BTreeMap::new());
        for stmt in &b.stmts {
            match stmt {
                syn::Stmt::Local(l) => {
                    let ty = match &l.init {
                        Some(init) => {
                            self.expr(&init.expr)?;
                            self.type_of_init(&init.expr)
                        }
                        None => Ty::Other,
                    };
                    self.pattern(&l.pat, ty)?;
                }
                syn::Stmt::Expr(e, _) => self.expr(e)?,
                syn::Stmt::Macro(m) => self.macro_args(&m.mac)?,
                syn::Stmt::Item(_) => return self.fail("(item)", "an item inside a function"),
            }
        }
        self.scopes.pop();
        Ok(())
    }

    fn type_of_init(&self, e: &syn::Expr) -> Ty {
        match e {
            syn::Expr::Field(_)
            | syn::Expr::Binary(_)
            | syn::Expr::Lit(_)
            | syn::Expr::Unary(_)
            | syn::Expr::Paren(_) => Ty::Scalar,
            syn::Expr::Index(i) => match &*i.expr {
                syn::Expr::Path(p)
                    if p.path
                        .get_ident()
                        .is_some_and(|id| self.lookup(&id.to_string()) == Some(&Ty::State)) =>
                {
                    Ty::Scalar
                }
                _ => Ty::Other,
            },
            syn::Expr::Struct(s) => {
                let name = s
                    .path
                    .segments
                    .last()
                    .map(|x| x.ident.to_string())
                    .unwrap_or_default();
                if self.items.structs.contains_key(&name) {
                    Ty::Struct(name)
                } else {
                    Ty::Other
                }
            }
            syn::Expr::Call(c) => {
                // `Vector3::<f64>::from_column_slice(q)` is a state vector.
                let text = c.func.to_token_stream().to_string();
                if text.contains("from_column_slice") && text.contains("Vector") {
                    Ty::State
                } else {
                    Ty::Other
                }
            }
            _ => Ty::Other,
        }
    }

    fn pattern(&mut self, p: &syn::Pat, ty: Ty) -> Result<(), Unresolved> {
        match p {
            syn::Pat::Ident(i) => self.bind(i.ident.to_string(), ty),
            syn::Pat::Wild(_) => Ok(()),
            syn::Pat::Tuple(t) => t.elems.iter().try_for_each(|e| self.pattern(e, Ty::Other)),
            syn::Pat::Slice(s) => s.elems.iter().try_for_each(|e| self.pattern(e, Ty::Other)),
            syn::Pat::Type(t) => {
                let ty = ty_of(&t.ty, self.items);
                self.pattern(&t.pat, ty)
            }
            syn::Pat::Reference(r) => self.pattern(&r.pat, Ty::Other),
            syn::Pat::TupleStruct(t) => {
                self.path(&t.path)?;
                t.elems.iter().try_for_each(|e| self.pattern(e, Ty::Other))
            }
            syn::Pat::Lit(_) => Ok(()),
            syn::Pat::Or(o) => o.cases.iter().try_for_each(|c| self.pattern(c, Ty::Other)),
            syn::Pat::Path(p) => self.path(&p.path),
            other => self.fail(
                other.to_token_stream().to_string(),
                "a pattern the resolution check does not know",
            ),
        }
    }

    fn path(&self, p: &syn::Path) -> Result<(), Unresolved> {
        let first = p
            .segments
            .first()
            .map(|s| s.ident.to_string())
            .unwrap_or_default();
        if p.leading_colon.is_some() || CRATES.contains(&first.as_str()) {
            return Ok(());
        }
        if p.segments.len() == 1 && self.lookup(&first).is_some() {
            return Ok(());
        }
        if self.globals.contains(&first) {
            return Ok(());
        }
        self.fail(
            first,
            "is not bound: not an argument, a `let`, or an item of the module",
        )
    }

    fn macro_args(&mut self, m: &syn::Macro) -> Result<(), Unresolved> {
        let name = m
            .path
            .segments
            .last()
            .map(|s| s.ident.to_string())
            .unwrap_or_default();
        match name.as_str() {
            "vec" => {
                let args = m
                    .parse_body_with(
                        syn::punctuated::Punctuated::<syn::Expr, syn::Token![,]>::parse_terminated,
                    )
                    .or_else(|_| self.fail("vec!", "arguments that do not parse"))?;
                args.iter().try_for_each(|a| self.expr(a))
            }
            other => self.fail(
                format!("{other}!"),
                "a macro the resolution check does not know",
            ),
        }
    }

    fn expr(&mut self, e: &syn::Expr) -> Result<(), Unresolved> {
        use syn::Expr as E;
        match e {
            E::Lit(_) => Ok(()),
            E::Path(p) => self.path(&p.path),
            E::Paren(p) => self.expr(&p.expr),
            E::Unary(u) => self.expr(&u.expr),
            E::Binary(b) => {
                self.expr(&b.left)?;
                self.expr(&b.right)
            }
            E::Assign(a) => {
                self.expr(&a.left)?;
                self.expr(&a.right)
            }
            E::MethodCall(m) => {
                self.expr(&m.receiver)?;
                m.args.iter().try_for_each(|a| self.expr(a))
            }
            E::Call(c) => {
                self.expr(&c.func)?;
                c.args.iter().try_for_each(|a| self.expr(a))
            }
            E::Field(f) => {
                self.expr(&f.base)?;
                if let E::Path(p) = &*f.base
                    && let Some(id) = p.path.get_ident()
                    && self.lookup(&id.to_string()) == Some(&Ty::Scalar)
                {
                    return self.fail(
                        format!("{id}.{}", f.member.to_token_stream()),
                        format!("`{id}` is a number here: it has no fields"),
                    );
                }
                if let (E::Path(p), syn::Member::Named(member)) = (&*f.base, &f.member)
                    && let Some(id) = p.path.get_ident()
                    && let Some(Ty::Struct(s)) = self.lookup(&id.to_string())
                {
                    let fields = &self.items.structs[s];
                    if !fields.contains(&member.to_string()) {
                        return self.fail(
                            format!("{id}.{member}"),
                            format!("`{s}` has no field `{member}`"),
                        );
                    }
                }
                Ok(())
            }
            E::Index(i) => {
                self.expr(&i.expr)?;
                self.expr(&i.index)?;
                if let E::Path(p) = &*i.expr
                    && let Some(id) = p.path.get_ident()
                    && let Some(Ty::State) = self.lookup(&id.to_string())
                    && let E::Lit(syn::ExprLit {
                        lit: syn::Lit::Int(k),
                        ..
                    }) = &*i.index
                    && k.base10_parse::<usize>()
                        .is_ok_and(|k| k >= self.items.dimension)
                {
                    return self.fail(
                        format!("{id}[{k}]"),
                        format!("index beyond the {} coordinates", self.items.dimension),
                    );
                }
                Ok(())
            }
            E::Tuple(t) => t.elems.iter().try_for_each(|x| self.expr(x)),
            E::Array(a) => a.elems.iter().try_for_each(|x| self.expr(x)),
            E::Repeat(r) => {
                self.expr(&r.expr)?;
                self.expr(&r.len)
            }
            E::Reference(r) => self.expr(&r.expr),
            E::Try(t) => self.expr(&t.expr),
            E::Cast(c) => self.expr(&c.expr),
            E::Return(r) => r.expr.as_ref().map_or(Ok(()), |x| self.expr(x)),
            E::Unsafe(u) => self.block(&u.block),
            E::Block(b) => self.block(&b.block),
            E::Range(r) => {
                if let Some(a) = &r.start {
                    self.expr(a)?;
                }
                if let Some(b) = &r.end {
                    self.expr(b)?;
                }
                Ok(())
            }
            E::Struct(s) => {
                self.path(&s.path)?;
                let name = s
                    .path
                    .segments
                    .last()
                    .map(|x| x.ident.to_string())
                    .unwrap_or_default();
                for f in &s.fields {
                    if let (Some(fields), syn::Member::Named(m)) =
                        (self.items.structs.get(&name), &f.member)
                        && !fields.contains(&m.to_string())
                    {
                        return self.fail(
                            format!("{name}.{m}"),
                            format!("`{name}` has no field `{m}`"),
                        );
                    }
                    self.expr(&f.expr)?;
                }
                if let Some(rest) = &s.rest {
                    self.expr(rest)?;
                }
                Ok(())
            }
            E::If(i) => {
                self.scopes.push(BTreeMap::new());
                self.expr(&i.cond)?;
                self.block(&i.then_branch)?;
                self.scopes.pop();
                if let Some((_, other)) = &i.else_branch {
                    self.expr(other)?;
                }
                Ok(())
            }
            E::Let(l) => {
                self.expr(&l.expr)?;
                self.pattern(&l.pat, Ty::Other)
            }
            E::ForLoop(f) => {
                self.expr(&f.expr)?;
                self.scopes.push(BTreeMap::new());
                self.pattern(&f.pat, Ty::Other)?;
                self.block(&f.body)?;
                self.scopes.pop();
                Ok(())
            }
            E::Match(m) => {
                self.expr(&m.expr)?;
                for arm in &m.arms {
                    self.scopes.push(BTreeMap::new());
                    self.pattern(&arm.pat, Ty::Other)?;
                    self.expr(&arm.body)?;
                    self.scopes.pop();
                }
                Ok(())
            }
            E::Macro(m) => self.macro_args(&m.mac),
            other => self.fail(
                other
                    .to_token_stream()
                    .to_string()
                    .chars()
                    .take(60)
                    .collect::<String>(),
                "an expression the resolution check does not know",
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn items() -> Items {
        let mut structs = BTreeMap::new();
        structs.insert(
            "Params".to_string(),
            ["m".to_string(), "l".to_string()].into_iter().collect(),
        );
        Items {
            structs,
            dimension: 2,
        }
    }

    fn check(tokens: proc_macro2::TokenStream) -> Result<(), Unresolved> {
        check_module(&syn::parse2(tokens).unwrap(), &items())
    }

    #[test]
    fn bound_names_pass() {
        check(quote::quote! {
            use nalgebra::Vector2;
            pub struct Params { pub m: f64, pub l: f64 }
            pub fn f(p: &Params, q: &Vector2<f64>) -> f64 {
                let m = p.m;
                let x = q[1];
                let (a, _) = x.sin_cos();
                m * a + helper()
            }
            fn helper() -> f64 { 1.0 }
        })
        .unwrap();
    }

    #[test]
    fn an_unbound_name_is_named_with_its_function() {
        let e = check(quote::quote! {
            pub struct Params { pub m: f64, pub l: f64 }
            pub fn generalized_forces(u: &Params) -> f64 { let b = p.m; b * q_d[0] }
        })
        .unwrap_err();
        assert_eq!(e.0, "generalized_forces");
        assert_eq!(e.1, "p");
    }

    #[test]
    fn a_missing_field_and_an_index_beyond_the_state_are_found() {
        let e = check(quote::quote! {
            use nalgebra::Vector2;
            pub struct Params { pub m: f64, pub l: f64 }
            pub fn f(p: &Params) -> f64 { p.b }
        })
        .unwrap_err();
        assert_eq!((e.0.as_str(), e.1.as_str()), ("f", "p.b"));
        let e = check(quote::quote! {
            use nalgebra::Vector2;
            pub fn f(q: &Vector2<f64>) -> f64 { q[2] }
        })
        .unwrap_err();
        assert_eq!(e.1, "q[2]");
    }

    #[test]
    fn shadowing_is_refused_in_the_equations() {
        // A parameter named `c` times delta named as the cosine of delta: compiles, wrong.
        let e = check(quote::quote! {
            pub fn f(delta: f64, c: f64) -> f64 {
                let c_delta = delta.cos();
                let c_delta = c * delta;
                c_delta
            }
        })
        .unwrap_err();
        assert_eq!(e.1, "c_delta");
        // A parameter named `s` bound before the prescribed motions are read through `s`.
        let mut it = items();
        it.structs
            .insert("Prescribed".into(), ["z".to_string()].into_iter().collect());
        let e = check_module(
            &syn::parse2(quote::quote! {
                pub struct Params { pub m: f64, pub l: f64 }
                pub struct Prescribed { pub z: f64 }
                pub fn f(p: &Params, t: &Prescribed) -> f64 { let s = p.m; let z = s.z; z }
            })
            .unwrap(),
            &it,
        )
        .unwrap_err();
        assert_eq!(e.1, "s.z");
    }

    #[test]
    fn a_let_is_bound_only_after_it() {
        let e = check(quote::quote! {
            pub fn f() -> f64 { let a = b; let b = 1.0; a }
        })
        .unwrap_err();
        assert_eq!(e.1, "b");
    }
}
