//! Human-readable rendering: LaTeX of expressions and a Markdown page per model, so that a
//! model change shows up in review as a change of formulas.

use crate::compact::compact;
use crate::expr::{Expr, Node, Symbol};
use crate::lagrange::EquationsOfMotion;
use crate::rational::Rational;
use crate::system::System;
use crate::trig::simplify;

const GREEK: [&str; 24] = [
    "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa",
    "lambda", "mu", "nu", "xi", "omicron", "pi", "rho", "sigma", "tau", "upsilon", "phi", "chi",
    "psi", "omega",
];

/// LaTeX of a symbol: `theta_d` as `\dot{\theta}`, `m_p` as `m_{p}`.
pub fn latex_symbol(s: &Symbol) -> String {
    let (base, sub) = match s.name.split_once('_') {
        Some((b, r)) => (b, Some(r)),
        None => (&*s.name, None),
    };
    let word = |w: &str| {
        if GREEK.contains(&w) {
            format!("\\{w}")
        } else {
            w.to_string()
        }
    };
    let mut out = word(base);
    if let Some(sub) = sub {
        out = format!("{out}_{{{}}}", word(sub));
    }
    match s.order {
        0 => out,
        1 => format!("\\dot{{{out}}}"),
        2 => format!("\\ddot{{{out}}}"),
        n => format!("{out}^{{({n})}}"),
    }
}

fn latex_rational(q: Rational) -> String {
    if q.is_integer() {
        q.numer().to_string()
    } else {
        format!("\\tfrac{{{}}}{{{}}}", q.numer(), q.denom())
    }
}

/// LaTeX of an expression.
pub fn latex(e: Expr) -> String {
    latex_prec(e, 0)
}

fn latex_prec(e: Expr, prec: u8) -> String {
    match &*e.node() {
        Node::Num(q) => {
            let s = latex_rational(*q);
            if q.is_negative() && prec > 0 {
                format!("\\left({s}\\right)")
            } else {
                s
            }
        }
        Node::Sym(s) => latex_symbol(s),
        Node::Sin(a) | Node::Cos(a) => {
            let f = if matches!(&*e.node(), Node::Sin(_)) {
                "\\sin"
            } else {
                "\\cos"
            };
            trig_latex(f, *a, None)
        }
        Node::Mul(factors) => {
            let mut num = Vec::new();
            let mut den = Vec::new();
            for &(b, x) in factors.iter() {
                let n = x.unsigned_abs() as i32;
                let t = match &*b.node() {
                    Node::Sin(a) | Node::Cos(a) if n > 1 => {
                        let f = if matches!(&*b.node(), Node::Sin(_)) {
                            "\\sin"
                        } else {
                            "\\cos"
                        };
                        trig_latex(f, *a, Some(n))
                    }
                    _ => {
                        let base = latex_prec(b, 2);
                        if n == 1 {
                            base
                        } else {
                            format!("{base}^{{{n}}}")
                        }
                    }
                };
                if x > 0 { num.push(t) } else { den.push(t) }
            }
            let n = if num.is_empty() {
                "1".to_string()
            } else {
                num.join(" ")
            };
            if den.is_empty() {
                n
            } else {
                format!("\\frac{{{n}}}{{{}}}", den.join(" "))
            }
        }
        Node::Add(terms) => {
            let mut s = String::new();
            for (i, &(t, c)) in terms.iter().enumerate() {
                let neg = c.is_negative();
                if i > 0 {
                    s.push_str(if neg { " - " } else { " + " });
                } else if neg {
                    s.push('-');
                }
                let a = c.abs();
                if t.is_one() {
                    s.push_str(&latex_rational(a));
                } else {
                    if !a.is_one() {
                        s.push_str(&latex_rational(a));
                        s.push(' ');
                    }
                    s.push_str(&latex_prec(t, 1));
                }
            }
            let single_scaled = terms.len() == 1;
            if prec > 0 && !(single_scaled && prec == 1) {
                format!("\\left({s}\\right)")
            } else {
                s
            }
        }
    }
}

fn trig_latex(f: &str, arg: Expr, power: Option<i32>) -> String {
    let p = power.map(|n| format!("^{{{n}}}")).unwrap_or_default();
    if arg.as_symbol().is_some() {
        format!("{f}{p} {}", latex(arg))
    } else {
        format!("{f}{p}\\left({}\\right)", latex(arg))
    }
}

/// The factor common to every term of a sum (shared bases at their lowest positive power and
/// the common numeric factor), and the sum divided by it.
pub fn common_factor(e: Expr) -> (Expr, Expr) {
    let terms = e.terms();
    if terms.len() < 2 {
        return (Expr::ONE, e);
    }
    let mut common: Vec<(Expr, i32)> = terms[0]
        .0
        .factors()
        .into_iter()
        .filter(|f| f.1 > 0)
        .collect();
    if terms[0].0.is_one() {
        common.clear();
    }
    for (t, _) in &terms[1..] {
        let f = if t.is_one() { Vec::new() } else { t.factors() };
        common = common
            .into_iter()
            .filter_map(|(b, x)| {
                f.iter()
                    .find(|(fb, fx)| *fb == b && *fx > 0)
                    .map(|&(_, fx)| (b, x.min(fx)))
            })
            .collect();
    }
    let factor = Expr::product_of(common);
    if factor.is_one() {
        return (Expr::ONE, e);
    }
    (factor, simplify_div(e, factor))
}

fn simplify_div(e: Expr, f: Expr) -> Expr {
    Expr::sum_of(e.terms().into_iter().map(|(t, c)| (t / f, c)))
}

/// A long sum as an `aligned` block of lines of at most `per_line` terms.
fn aligned(lhs: &str, e: Expr, per_line: usize) -> String {
    let (factor, rest) = common_factor(compact(e));
    let terms = rest.terms();
    if terms.len() <= per_line {
        let body = if factor.is_one() {
            latex(rest)
        } else if terms.len() == 1 {
            latex(factor * rest)
        } else {
            format!("{} \\left({}\\right)", latex(factor), latex(rest))
        };
        return format!("$$\n{lhs} = {body}\n$$\n");
    }
    let mut lines = Vec::new();
    for chunk in terms.chunks(per_line) {
        let part = Expr::sum_of(chunk.iter().copied());
        let mut s = latex(part);
        if !lines.is_empty() && !s.starts_with('-') {
            s = format!("+ {s}");
        }
        lines.push(s);
    }
    let (open, close) = if factor.is_one() {
        (String::new(), String::new())
    } else {
        (format!("{} \\Big(", latex(factor)), "\\Big)".to_string())
    };
    let mut out = format!("$$\n\\begin{{aligned}}\n{lhs} = {open}&{}", lines[0]);
    for l in &lines[1..] {
        out.push_str(&format!(" \\\\\n&{l}"));
    }
    out.push_str(&format!("{close}\n\\end{{aligned}}\n$$\n"));
    out
}

/// The Markdown page of one model: coordinates, M entry by entry, c in its parts, f in its
/// parts, the energies and dissipation, and the partial derivatives of the linearization.
pub fn markdown(sys: &System, eom: &EquationsOfMotion, header: &str) -> String {
    let n = eom.coordinates.len();
    let q: Vec<String> = eom.coordinates.iter().map(|c| latex(c.q)).collect();
    let s: Vec<String> = sys.prescribed.iter().map(|p| latex(p.symbol.q)).collect();
    let mut md = String::from(header);
    let title = sys.doc.lines().next().unwrap_or_default();
    md.push_str(&format!(
        "# `{}`: equations of motion\n\n{title}\n\n",
        sys.name
    ));
    let presc = if s.is_empty() {
        String::new()
    } else {
        format!("; prescribed motions $s = ({})$", s.join(", "))
    };
    md.push_str(&format!(
        "Coordinates $q = ({}){presc}. The equations are $M\\,\\ddot q + c = f$, row $i$ \
         being the Euler-Lagrange expression $\\frac{{d}}{{dt}}\\frac{{\\partial L}}{{\\partial \\dot q_i}} \
         - \\frac{{\\partial L}}{{\\partial q_i}}$ of $q_i$, not rescaled. Products of sines and \
         cosines are recombined into functions of angle sums and differences where that is \
         shorter.\n\n",
        q.join(", ")
    ));
    let list = |items: Vec<String>| items.join(", ");
    md.push_str("Parameters: ");
    md.push_str(&list(
        sys.parameters
            .iter()
            .map(|p| format!("${}$ = {} {}", latex(p.symbol), p.default, p.unit))
            .collect(),
    ));
    md.push_str(".\n\n");
    if !sys.prescribed.is_empty() {
        md.push_str("Prescribed motions: ");
        md.push_str(&list(
            sys.prescribed
                .iter()
                .map(|p| format!("${}$ ({}, {})", latex(p.symbol.q), p.doc, p.unit))
                .collect(),
        ));
        md.push_str(".\n\n");
    }
    if !sys.inputs.is_empty() {
        md.push_str("Inputs: ");
        md.push_str(&list(
            sys.inputs
                .iter()
                .map(|i| format!("${}$ ({}, {})", latex(i.symbol), i.doc, i.unit))
                .collect(),
        ));
        md.push_str(".\n\n");
    }
    md.push_str("## Mass matrix\n\n");
    for i in 0..n {
        for j in i..n {
            md.push_str(&aligned(
                &format!("M_{{{}{}}}", i + 1, j + 1),
                eom.mass_matrix[i][j],
                4,
            ));
        }
    }
    md.push_str("\n$M$ is symmetric: $M_{ji} = M_{ij}$.\n");
    let mut parts = vec![
        (
            "Coriolis and centrifugal terms",
            "\\mathrm{cor}",
            &eom.parts.coriolis,
        ),
        (
            "Gravity (forces of the potential)",
            "\\mathrm{grav}",
            &eom.parts.gravity,
        ),
    ];
    if !sys.prescribed.is_empty() {
        parts.push((
            "Excitation by the prescribed motions (vanishes when they stand still)",
            "\\mathrm{exc}",
            &eom.parts.excitation,
        ));
    }
    let sum: Vec<String> = parts
        .iter()
        .map(|(_, tag, _)| format!("c^{{{tag}}}"))
        .collect();
    md.push_str(&format!(
        "\n## Bias c, in its parts\n\n$c = {}$.\n",
        sum.join(" + ")
    ));
    for (title, tag, exprs) in parts {
        md.push_str(&format!("\n### {title}\n\n"));
        for (i, &e) in exprs.iter().enumerate() {
            md.push_str(&aligned(&format!("c^{{{tag}}}_{{{}}}", i + 1), e, 3));
        }
    }
    md.push_str("\n## Generalized forces\n\n");
    let fp = &eom.forcing_parts;
    let render_column = |v: &[Expr]| -> String {
        let f: Vec<String> = v.iter().map(|&e| latex(e)).collect();
        format!("\\left({}\\right)", f.join(",\\ "))
    };
    if fp.applied.is_empty() {
        md.push_str(&format!("$$\nf = {}\n$$\n", render_column(&eom.forcing)));
    } else {
        md.push_str(&format!(
            "$f = f^{{\\mathrm{{app}}}} + f^{{\\mathrm{{dis}}}}$: the applied forces (with the \
             virtual work of applied loads) and $-\\partial D / \\partial \\dot q$ of the \
             dissipation function.\n\n$$\nf^{{\\mathrm{{app}}}} = {}\n$$\n$$\nf^{{\\mathrm{{dis}}}} = {}\n$$\n",
            render_column(&fp.applied),
            render_column(&fp.dissipation)
        ));
    }
    md.push_str("\n## Energies and dissipation\n\n");
    md.push_str(&aligned("T", simplify(sys.kinetic_energy), 3));
    md.push_str(&aligned("U", simplify(sys.potential_energy), 3));
    let d = simplify(sys.dissipation);
    if !d.is_zero() {
        md.push_str(&aligned("D", d, 3));
    }
    md.push_str(&linearization_section(sys, eom));
    md
}

/// The non-zero partial derivatives of the residual `r = M q'' + c - f` that the emitted
/// `jacobians` computes.
fn linearization_section(sys: &System, eom: &EquationsOfMotion) -> String {
    let presc: Vec<crate::DynamicSymbol> = sys.prescribed.iter().map(|p| p.symbol).collect();
    let inputs: Vec<Expr> = sys.inputs.iter().map(|i| i.symbol).collect();
    let j = eom.jacobians(&presc, &inputs);
    let mut md = String::from(
        "\n## Linearization\n\nThe partial derivatives of $c - f$ and of $M$ from which \
         `jacobians` and `linearization` form the state-space matrices, with \
         $\\partial r / \\partial z = \\partial (c - f) / \\partial z + (\\partial M / \\partial z)\\, \\ddot q$; \
         entries not listed are zero.\n",
    );
    let q: Vec<Expr> = eom.coordinates.iter().map(|c| c.q).collect();
    let qd: Vec<Expr> = eom.coordinates.iter().map(|c| c.qd).collect();
    let block = |md: &mut String, title: &str, rows: &[Vec<Expr>], vars: &[Expr], what: &str| {
        let mut body = String::new();
        for (i, row) in rows.iter().enumerate() {
            for (k, &e) in row.iter().enumerate() {
                if !e.is_zero() {
                    let lhs = format!(
                        "\\frac{{\\partial {what}_{{{}}}}}{{\\partial {}}}",
                        i + 1,
                        latex(vars[k])
                    );
                    body.push_str(&aligned(&lhs, e, 3));
                }
            }
        }
        if !body.is_empty() {
            md.push_str(&format!("\n### {title}\n\n{body}"));
        }
    };
    block(
        &mut md,
        "With respect to the coordinates",
        &j.q,
        &q,
        "(c - f)",
    );
    block(&mut md, "With respect to the rates", &j.q_d, &qd, "(c - f)");
    let orders = ["values", "rates", "accelerations"];
    for (o, rows) in j.s.iter().enumerate() {
        let vars: Vec<Expr> = presc.iter().map(|p| [p.q, p.qd, p.qdd][o]).collect();
        block(
            &mut md,
            &format!("With respect to the prescribed motions' {}", orders[o]),
            rows,
            &vars,
            "(c - f)",
        );
    }
    block(
        &mut md,
        "With respect to the inputs",
        &j.u,
        &inputs,
        "(c - f)",
    );
    let mut dm = String::new();
    let by_var = j.m_q.iter().zip(q.iter().copied());
    for (m, var) in by_var.chain(j.m_s.iter().zip(presc.iter().map(|p| p.q))) {
        for (a, row) in m.iter().enumerate() {
            for (b, &e) in row.iter().enumerate() {
                if b >= a && !e.is_zero() {
                    let lhs = format!(
                        "\\frac{{\\partial M_{{{}{}}}}}{{\\partial {}}}",
                        a + 1,
                        b + 1,
                        latex(var)
                    );
                    dm.push_str(&aligned(&lhs, e, 3));
                }
            }
        }
    }
    if !dm.is_empty() {
        md.push_str(&format!("\n### Of the mass matrix\n\n{dm}"));
    }
    md
}
