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

/// The Markdown page of one model: coordinates, M entry by entry, c in its parts, f, T, U.
pub fn markdown(sys: &System, eom: &EquationsOfMotion, header: &str) -> String {
    let n = eom.coordinates.len();
    let q: Vec<String> = eom.coordinates.iter().map(|c| latex(c.q)).collect();
    let mut md = String::from(header);
    let title = sys.doc.lines().next().unwrap_or_default();
    md.push_str(&format!(
        "# `{}`: equations of motion\n\n{title}\n\n",
        sys.name
    ));
    md.push_str(&format!(
        "Coordinates $q = ({})$; ship motion $s = (z, \\phi, \\psi)$ prescribed. The equations \
         are $M(q, s)\\,\\ddot q + c(q, \\dot q, s, \\dot s, \\ddot s) = f$, row $i$ being the \
         Euler-Lagrange expression $\\frac{{d}}{{dt}}\\frac{{\\partial L}}{{\\partial \\dot q_i}} \
         - \\frac{{\\partial L}}{{\\partial q_i}}$ of $q_i$, not rescaled. Products of sines and \
         cosines are recombined into functions of angle sums and differences where that is \
         shorter.\n\n",
        q.join(", ")
    ));
    md.push_str("Parameters: ");
    let ps: Vec<String> = sys
        .parameters
        .iter()
        .map(|p| format!("${}$ = {} {}", latex(p.symbol), p.default, p.unit))
        .collect();
    md.push_str(&ps.join(", "));
    md.push_str(".\n\n## Mass matrix\n\n");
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
    let parts = [
        (
            "Coriolis and centrifugal terms",
            "\\mathrm{cor}",
            &eom.parts.coriolis,
        ),
        ("Gravity", "\\mathrm{grav}", &eom.parts.gravity),
        (
            "Ship excitation (vanishes when the ship is still)",
            "\\mathrm{ship}",
            &eom.parts.ship_excitation,
        ),
    ];
    md.push_str("\n## Bias c, in its parts\n\n$c = c^{\\mathrm{cor}} + c^{\\mathrm{grav}} + c^{\\mathrm{ship}}$.\n");
    for (title, tag, exprs) in parts {
        md.push_str(&format!("\n### {title}\n\n"));
        for (i, &e) in exprs.iter().enumerate() {
            md.push_str(&aligned(&format!("c^{{{tag}}}_{{{}}}", i + 1), e, 3));
        }
    }
    md.push_str("\n## Generalized forces\n\n");
    let f: Vec<String> = eom.forcing.iter().map(|&e| latex(e)).collect();
    md.push_str(&format!("$$\nf = ({})\n$$\n", f.join(",\\ ")));
    md.push_str("\n## Energies\n\n");
    md.push_str(&aligned("T", simplify(sys.kinetic_energy), 3));
    md.push_str(&aligned("U", simplify(sys.potential_energy), 3));
    md
}
