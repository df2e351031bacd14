//! The printed bias terms c1, c2, c3 of eqs. (13)-(15), term by term beside ours.
//!
//! Each printed c_i is transcribed literally as a list of terms, reading the scan as it stands
//! except for the two print errors the seed's reading notes document ("/" between trigonometric
//! factors is a product; the rope length l is constant). Every term carries the fixes that turn
//! it into the term of our derivation; the tests assert that
//!
//! - the terms marked as matching are, exactly, terms of our normal form,
//! - the fixed terms add up to our bias row exactly (nothing of ours is missing from the print),
//! - each term that differs is, as printed, not a term of ours, has the wrong units, and its
//!   fixed form has the right ones,
//! - the terms that vanish in ours are the rope-length-rate terms of a derivation with l(t),
//! - our rows reduce to the spherical pendulum on a cart in calm water, and the printed terms
//!   that survive there contradict it,
//! - our rows agree with a numerical Euler-Lagrange oracle at random states, and each printed
//!   term that differs moves the row off it by a non-zero amount.
//!
//! The mass matrix is checked against the paper in `paper.rs`; here only the row scaling.
//! `cargo test -p model --test paper_bias -- --nocapture errata_table` prints the figures of
//! the tables in docs/paper-errata.md.

use std::collections::HashMap;

use derive::{DynamicSymbol, Expr, LagrangesMethod, Rational, diff, eval, half, simplify, subs};
use model::{Symbols, crane, rope, t_ns, trolley_position, velocity};
use nalgebra::{Matrix3, Vector3};

// ---- the symbols ----------------------------------------------------------------------

/// Every symbol of eqs. (13)-(15), built the way the model builds them.
struct Sym {
    m_t: Expr,
    m_p: Expr,
    h: Expr,
    l: Expr,
    x: Expr,
    g: Expr,
    y: DynamicSymbol,
    th: DynamicSymbol,
    de: DynamicSymbol,
    z: DynamicSymbol,
    phi: DynamicSymbol,
    psi: DynamicSymbol,
    /// The rope length as a function of time, for the derivation with l(t) only.
    l_t: DynamicSymbol,
}

impl Sym {
    fn new() -> Sym {
        let s = Symbols::new();
        Sym {
            m_t: s.m_t,
            m_p: s.m_p,
            h: s.h,
            l: s.l,
            x: s.x,
            g: s.g,
            y: DynamicSymbol::coordinate("y"),
            th: DynamicSymbol::coordinate("theta"),
            de: DynamicSymbol::coordinate("delta"),
            z: s.z,
            phi: s.phi,
            psi: s.psi,
            l_t: DynamicSymbol::prescribed("l"),
        }
    }

    fn sphi(&self) -> Expr {
        self.phi.q.sin()
    }
    fn cphi(&self) -> Expr {
        self.phi.q.cos()
    }
    fn sth(&self) -> Expr {
        self.th.q.sin()
    }
    fn cth(&self) -> Expr {
        self.th.q.cos()
    }
    /// sin(delta - psi)
    fn sdp(&self) -> Expr {
        (self.de.q - self.psi.q).sin()
    }
    /// cos(delta - psi)
    fn cdp(&self) -> Expr {
        (self.de.q - self.psi.q).cos()
    }
}

fn int(n: i64) -> Expr {
    Expr::int(n)
}

// ---- the printed terms ----------------------------------------------------------------

/// A correction that turns a printed term into the term of our derivation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Fix {
    /// psi-dot printed where psi-double-dot belongs.
    PsiDdot,
    /// y-dot printed where y belongs.
    YNotYdot,
    /// The term stands after the closing parenthesis of c2's m_p(...): it lacks the factor m_p.
    TimesMp,
    /// A rope-length-rate term: one factor l is l-dot (or l-double-dot) in a derivation with
    /// l(t); it is zero at constant l and absent in ours.
    RopeRate,
}

struct Term {
    /// The printed term in LaTeX, for the table.
    tex: &'static str,
    /// The term as printed (with the row's prefactor: m_p in c2, m_p l in c3).
    printed: Expr,
    fixes: &'static [Fix],
    /// For [`Fix::RopeRate`]: the term with the rope-length rate restored (symbols of `l_t`).
    rope_rate: Option<Expr>,
}

impl Term {
    fn ours(&self, s: &Sym) -> Expr {
        let mut e = self.printed;
        for f in self.fixes {
            e = match f {
                Fix::PsiDdot => subs(e, &[(s.psi.qd, s.psi.qdd)]),
                Fix::YNotYdot => subs(e, &[(s.y.qd, s.y.q)]),
                Fix::TimesMp => s.m_p * e,
                Fix::RopeRate => Expr::ZERO,
            };
        }
        e
    }

    fn matches(&self) -> bool {
        self.fixes.is_empty()
    }

    fn verdict(&self) -> String {
        if self.matches() {
            return "matches".into();
        }
        let v: Vec<&str> = self
            .fixes
            .iter()
            .map(|f| match f {
                Fix::PsiDdot => "$\\dot\\psi$ printed for $\\ddot\\psi$",
                Fix::YNotYdot => "$\\dot y$ printed for $y$",
                Fix::TimesMp => "lacks $m_p$ (outside the parenthesis)",
                Fix::RopeRate => "absent in ours: rope-length rate, zero at constant $l$",
            })
            .collect();
        v.join("; ")
    }
}

fn t(tex: &'static str, printed: Expr) -> Term {
    Term {
        tex,
        printed,
        fixes: &[],
        rope_rate: None,
    }
}

fn fixed(tex: &'static str, printed: Expr, fixes: &'static [Fix]) -> Term {
    Term {
        tex,
        printed,
        fixes,
        rope_rate: None,
    }
}

fn rope_term(tex: &'static str, printed: Expr, with_rate: Expr) -> Term {
    Term {
        tex,
        printed,
        fixes: &[Fix::RopeRate],
        rope_rate: Some(with_rate),
    }
}

/// One printed row: its terms, the factor that scales it to our (unscaled) Euler-Lagrange row,
/// and the units each printed term must have, as (mass, length, time) exponents.
struct Row {
    name: &'static str,
    terms: Vec<Term>,
    scale: Expr,
    units: [i32; 3],
}

/// c1 of eq. (13), term by term as printed.
fn c1(s: &Sym) -> Row {
    let (sphi, cphi, sth, cth, sdp, cdp) = (s.sphi(), s.cphi(), s.sth(), s.cth(), s.sdp(), s.cdp());
    let (mp, l) = (s.m_p, s.l);
    let m = s.m_t + s.m_p;
    let (yd, thd, ded) = (s.y.q, s.th.qd, s.de.qd);
    let (phd, phdd, psd, psdd) = (s.phi.qd, s.phi.qdd, s.psi.qd, s.psi.qdd);
    let (ld, ldd) = (s.l_t.qd, s.l_t.qdd);
    let two = int(2);
    Row {
        name: "c1",
        scale: Expr::ONE,
        units: [1, 1, -2],
        terms: vec![
            t(
                "$-(m_t+m_p)\\,x\\ddot\\psi\\sin\\phi$",
                -(m * s.x * psdd * sphi),
            ),
            t("$-(m_t+m_p)\\,h\\ddot\\phi$", -(m * s.h * phdd)),
            t(
                "$-(m_t+m_p)\\,h\\dot\\psi^2\\sin\\phi\\cos\\phi$",
                -(m * s.h * psd.powi(2) * sphi * cphi),
            ),
            t(
                "$(m_t+m_p)(g+\\ddot z)\\cos\\psi\\sin\\phi$",
                m * (s.g + s.z.qdd) * s.psi.q.cos() * sphi,
            ),
            t(
                "$-(m_t+m_p)\\,\\dot\\psi^2\\sin^2\\phi\\,y$",
                -(m * psd.powi(2) * sphi.powi(2) * yd),
            ),
            t("$-(m_t+m_p)\\,\\dot\\phi^2 y$", -(m * phd.powi(2) * yd)),
            rope_term(
                "$m_p l\\cos\\phi\\sin\\theta$",
                mp * l * cphi * sth,
                mp * ldd * cphi * sth,
            ),
            rope_term(
                "$-m_p l\\sin\\phi\\cos\\theta\\cos(\\delta-\\psi)$",
                -(mp * l * sphi * cth * cdp),
                -(mp * ldd * sphi * cth * cdp),
            ),
            rope_term(
                "$2m_p l\\dot\\delta\\sin\\phi\\cos\\theta\\sin(\\delta-\\psi)$",
                two * mp * l * ded * sphi * cth * sdp,
                two * mp * ld * ded * sphi * cth * sdp,
            ),
            rope_term(
                "$2m_p l\\dot\\theta\\sin\\phi\\sin\\theta\\cos(\\delta-\\psi)$",
                two * mp * l * thd * sphi * sth * cdp,
                two * mp * ld * thd * sphi * sth * cdp,
            ),
            rope_term(
                "$2m_p l\\dot\\theta\\cos\\phi\\cos\\theta$",
                two * mp * l * thd * cphi * cth,
                two * mp * ld * thd * cphi * cth,
            ),
            t(
                "$m_p l\\dot\\theta^2\\sin\\phi\\cos\\theta\\cos(\\delta-\\psi)$",
                mp * l * thd.powi(2) * sphi * cth * cdp,
            ),
            t(
                "$m_p l\\dot\\delta^2\\sin\\phi\\cos\\theta\\cos(\\delta-\\psi)$",
                mp * l * ded.powi(2) * sphi * cth * cdp,
            ),
            t(
                "$-m_p l\\dot\\theta^2\\cos\\phi\\sin\\theta$",
                -(mp * l * thd.powi(2) * cphi * sth),
            ),
            t(
                "$-2m_p l\\dot\\theta\\dot\\delta\\sin\\phi\\sin\\theta\\sin(\\delta-\\psi)$",
                -(two * mp * l * thd * ded * sphi * sth * sdp),
            ),
        ],
    }
}

/// c2 of eq. (14), term by term as printed: m_p( ... ) closes before the last eight terms.
fn c2(s: &Sym) -> Row {
    use Fix::*;
    let (sphi, cphi, sth, cth, sdp, cdp) = (s.sphi(), s.cphi(), s.sth(), s.cth(), s.sdp(), s.cdp());
    let (mp, l, h, x) = (s.m_p, s.l, s.h, s.x);
    let (y, yd, thd, ded) = (s.y.q, s.y.qd, s.th.qd, s.de.qd);
    let (phd, phdd, psd) = (s.phi.qd, s.phi.qdd, s.psi.qd);
    let two = int(2);
    Row {
        name: "c2",
        scale: s.l,
        units: [1, 1, -2],
        terms: vec![
            rope_term(
                "$m_p\\,2l\\dot\\theta$",
                mp * two * l * thd,
                mp * two * s.l_t.qd * thd,
            ),
            t(
                "$m_p\\,2\\dot y\\dot\\psi\\sin\\phi\\sin\\theta\\sin(\\delta-\\psi)$",
                mp * two * yd * psd * sphi * sth * sdp,
            ),
            t(
                "$m_p\\,2\\dot y\\dot\\phi\\cos\\phi\\sin\\theta\\cos(\\delta-\\psi)$",
                mp * two * yd * phd * cphi * sth * cdp,
            ),
            t(
                "$-m_p\\,2\\dot y\\dot\\phi\\sin\\phi\\cos\\theta$",
                -(mp * two * yd * phd * sphi * cth),
            ),
            fixed(
                "$m_p\\,2\\dot y\\dot\\psi\\dot\\phi\\cos\\phi\\sin\\theta\\sin(\\delta-\\psi)$",
                mp * two * yd * psd * phd * cphi * sth * sdp,
                &[YNotYdot],
            ),
            t(
                "$-m_p\\,2h\\dot\\psi\\dot\\phi\\sin\\phi\\sin\\theta\\sin(\\delta-\\psi)$",
                -(mp * two * h * psd * phd * sphi * sth * sdp),
            ),
            t(
                "$-m_p\\,y\\dot\\phi^2\\cos\\phi\\cos\\theta$",
                -(mp * y * phd.powi(2) * cphi * cth),
            ),
            t(
                "$-m_p\\,y\\dot\\phi^2\\sin\\phi\\sin\\theta\\cos(\\delta-\\psi)$",
                -(mp * y * phd.powi(2) * sphi * sth * cdp),
            ),
            t(
                "$m_p\\,h\\dot\\phi^2\\sin\\phi\\cos\\theta$",
                mp * h * phd.powi(2) * sphi * cth,
            ),
            t(
                "$-m_p\\,h\\dot\\phi^2\\cos\\phi\\sin\\theta\\cos(\\delta-\\psi)$",
                -(mp * h * phd.powi(2) * cphi * sth * cdp),
            ),
            t(
                "$-m_p\\,y\\dot\\psi^2\\sin\\phi\\sin\\theta\\cos(\\delta-\\psi)$",
                -(mp * y * psd.powi(2) * sphi * sth * cdp),
            ),
            t(
                "$-m_p\\,x\\dot\\psi^2\\sin\\theta\\sin(\\delta-\\psi)$",
                -(mp * x * psd.powi(2) * sth * sdp),
            ),
            t(
                "$-m_p\\,h\\dot\\psi^2\\cos\\phi\\sin\\theta\\cos(\\delta-\\psi)$",
                -(mp * h * psd.powi(2) * cphi * sth * cdp),
            ),
            fixed(
                "$-m_p\\,x\\dot\\psi\\sin\\theta\\cos(\\delta-\\psi)$",
                -(mp * x * psd * sth * cdp),
                &[PsiDdot],
            ),
            fixed(
                "$m_p\\,y\\dot\\psi\\sin\\phi\\sin\\theta\\sin(\\delta-\\psi)$",
                mp * y * psd * sphi * sth * sdp,
                &[PsiDdot],
            ),
            fixed(
                "$h\\dot\\psi\\cos\\phi\\sin\\theta\\sin(\\delta-\\psi)$",
                h * psd * cphi * sth * sdp,
                &[TimesMp, PsiDdot],
            ),
            fixed(
                "$-h\\ddot\\phi\\cos\\phi\\cos\\theta$",
                -(h * phdd * cphi * cth),
                &[TimesMp],
            ),
            fixed(
                "$-h\\ddot\\phi\\sin\\phi\\sin\\theta\\cos(\\delta-\\psi)$",
                -(h * phdd * sphi * sth * cdp),
                &[TimesMp],
            ),
            fixed(
                "$y\\ddot\\phi\\cos\\phi\\sin\\theta\\cos(\\delta-\\psi)$",
                y * phdd * cphi * sth * cdp,
                &[TimesMp],
            ),
            fixed(
                "$-y\\ddot\\phi\\sin\\phi\\cos\\theta$",
                -(y * phdd * sphi * cth),
                &[TimesMp],
            ),
            fixed(
                "$l\\dot\\delta^2\\sin\\theta\\cos\\theta$",
                l * ded.powi(2) * sth * cth,
                &[TimesMp],
            ),
            fixed(
                "$(g+\\ddot z)\\sin\\theta\\cos\\delta$",
                (s.g + s.z.qdd) * sth * s.de.q.cos(),
                &[TimesMp],
            ),
        ],
    }
}

/// c3 of eq. (15), term by term as printed, each with the prefactor m_p l.
fn c3(s: &Sym) -> Row {
    use Fix::*;
    let (sphi, cphi, sth, cth, sdp, cdp) = (s.sphi(), s.cphi(), s.sth(), s.cth(), s.sdp(), s.cdp());
    let (h, l, x) = (s.h, s.l, s.x);
    let k = s.m_p * s.l;
    let (y, yd, thd, ded) = (s.y.q, s.y.qd, s.th.qd, s.de.qd);
    let (phd, phdd, psd, psdd) = (s.phi.qd, s.phi.qdd, s.psi.qd, s.psi.qdd);
    let two = int(2);
    Row {
        name: "c3",
        scale: Expr::ONE,
        units: [1, 2, -2],
        terms: vec![
            t(
                "$-m_p l\\,2l\\dot\\delta\\dot\\theta\\sin\\theta\\cos\\theta$",
                -(k * two * l * ded * thd * sth * cth),
            ),
            rope_term(
                "$m_p l\\,2l\\dot\\delta\\cos^2\\theta$",
                k * two * l * ded * cth.powi(2),
                k * two * s.l_t.qd * ded * cth.powi(2),
            ),
            t(
                "$m_p l\\,2\\dot y\\dot\\phi\\cos\\theta\\cos\\phi\\sin(\\delta-\\psi)$",
                k * two * yd * phd * cth * cphi * sdp,
            ),
            t(
                "$-m_p l\\,2\\dot y\\dot\\psi\\sin\\phi\\cos\\theta\\cos(\\delta-\\psi)$",
                -(k * two * yd * psd * sphi * cth * cdp),
            ),
            fixed(
                "$-m_p l\\,y\\dot\\psi\\sin\\phi\\cos\\theta\\cos(\\delta-\\psi)$",
                -(k * y * psd * sphi * cth * cdp),
                &[PsiDdot],
            ),
            t(
                "$m_p l\\,y\\ddot\\phi\\cos\\phi\\cos\\theta\\sin(\\delta-\\psi)$",
                k * y * phdd * cphi * cth * sdp,
            ),
            t(
                "$-m_p l\\,y\\dot\\phi^2\\sin\\phi\\cos\\theta\\sin(\\delta-\\psi)$",
                -(k * y * phd.powi(2) * sphi * cth * sdp),
            ),
            t(
                "$-m_p l\\,y\\dot\\psi^2\\sin\\phi\\cos\\theta\\sin(\\delta-\\psi)$",
                -(k * y * psd.powi(2) * sphi * cth * sdp),
            ),
            fixed(
                "$-m_p l\\,2\\dot y\\dot\\psi\\dot\\phi\\cos\\phi\\cos\\theta\\cos(\\delta-\\psi)$",
                -(k * two * yd * psd * phd * cphi * cth * cdp),
                &[YNotYdot],
            ),
            fixed(
                "$-m_p l\\,h\\dot\\psi\\cos\\phi\\cos\\theta\\cos(\\delta-\\psi)$",
                -(k * h * psd * cphi * cth * cdp),
                &[PsiDdot],
            ),
            t(
                "$-m_p l\\,h\\ddot\\phi\\sin\\phi\\cos\\theta\\sin(\\delta-\\psi)$",
                -(k * h * phdd * sphi * cth * sdp),
            ),
            t(
                "$-m_p l\\,h\\dot\\phi^2\\cos\\phi\\cos\\theta\\sin(\\delta-\\psi)$",
                -(k * h * phd.powi(2) * cphi * cth * sdp),
            ),
            t(
                "$-m_p l\\,h\\dot\\psi^2\\cos\\phi\\cos\\theta\\sin(\\delta-\\psi)$",
                -(k * h * psd.powi(2) * cphi * cth * sdp),
            ),
            t(
                "$m_p l\\,2h\\dot\\phi\\dot\\psi\\sin\\phi\\cos\\theta\\cos(\\delta-\\psi)$",
                k * two * h * phd * psd * sphi * cth * cdp,
            ),
            t(
                "$-m_p l\\,x\\ddot\\psi\\cos\\theta\\sin(\\delta-\\psi)$",
                -(k * x * psdd * cth * sdp),
            ),
            t(
                "$m_p l\\,x\\dot\\psi^2\\cos\\theta\\cos(\\delta-\\psi)$",
                k * x * psd.powi(2) * cth * cdp,
            ),
            t(
                "$m_p l\\,(g+\\ddot z)\\cos\\theta\\sin\\delta$",
                k * (s.g + s.z.qdd) * cth * s.de.q.sin(),
            ),
        ],
    }
}

fn rows(s: &Sym) -> [Row; 3] {
    [c1(s), c2(s), c3(s)]
}

// ---- helpers --------------------------------------------------------------------------

/// Whether every monomial of `part`'s normal form is a monomial of `whole` (a normal form)
/// with the same coefficient.
fn contained(part: Expr, whole: Expr) -> bool {
    let terms: HashMap<Expr, Rational> = whole.terms().into_iter().collect();
    let p = simplify(part);
    !p.is_zero() && p.terms().iter().all(|(m, c)| terms.get(m) == Some(c))
}

/// The physical dimension of every symbol: (mass, length, time) exponents, angles none.
fn dimension(sym: &derive::Symbol) -> [i32; 3] {
    let base = match &*sym.name {
        "m_t" | "m_p" => [1, 0, 0],
        "h" | "l" | "x" | "y" | "z" => [0, 1, 0],
        "g" => [0, 1, -2],
        _ => [0, 0, 0],
    };
    [base[0], base[1], base[2] - i32::from(sym.order)]
}

/// A deterministic pseudo-random number in [-1, 1) for a symbol and a seed.
fn noise(name: &str, order: u8, seed: u64) -> f64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325 ^ seed.wrapping_mul(0x9e37_79b9_7f4a_7c15);
    for b in name.bytes().chain([order]) {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h ^= h >> 31;
    h = h.wrapping_mul(0xbf58_476d_1ce4_e5b9);
    h ^= h >> 29;
    (h >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// The units of `e` by scaling, as in a dimensional analysis: lengths by a = 2, times by
/// b = 3, masses by c = 5, one at a time; `None` if `e` is not homogeneous.
fn units(e: Expr) -> Option<[i32; 3]> {
    let value = |scale: [f64; 3]| {
        eval(e, &|x| {
            let sym = x.as_symbol()?;
            let d = dimension(&sym);
            let v = 0.5 + 0.4 * noise(&sym.name, sym.order, 7);
            Some(v * (0..3).map(|k| scale[k].powi(d[k])).product::<f64>())
        })
        .expect("known symbols")
    };
    let v0 = value([1.0; 3]);
    let factors = [5.0, 2.0, 3.0];
    let mut out = [0; 3];
    for k in 0..3 {
        let mut scale = [1.0; 3];
        scale[k] = factors[k];
        let d = (value(scale) / v0).abs().ln() / f64::ln(factors[k]);
        if (d - d.round()).abs() > 1e-9 {
            return None;
        }
        out[k] = d.round() as i32;
    }
    Some(out)
}

fn unit_text(u: [i32; 3]) -> String {
    let mut parts = Vec::new();
    for (k, name) in ["kg", "m", "s"].iter().enumerate() {
        match u[k] {
            0 => {}
            1 => parts.push(name.to_string()),
            n => parts.push(format!("{name}^{{{n}}}")),
        }
    }
    format!("${}$", parts.join("\\,"))
}

/// The ship still and level: every ship motion and its rates zero.
fn calm_water(e: Expr, s: &Sym) -> Expr {
    let mut map = Vec::new();
    for d in [s.z, s.phi, s.psi] {
        map.extend([(d.q, Expr::ZERO), (d.qd, Expr::ZERO), (d.qdd, Expr::ZERO)]);
    }
    simplify(subs(e, &map))
}

// ---- a numerical oracle ---------------------------------------------------------------

/// Table 1's parameters and a pseudo-random state of the crane and the ship.
struct State {
    m_t: f64,
    m_p: f64,
    h: f64,
    l: f64,
    x: f64,
    g: f64,
    /// (y, theta, delta), their rates and accelerations.
    q: [f64; 3],
    qd: [f64; 3],
    qdd: [f64; 3],
    /// (z, phi, psi), their rates and accelerations.
    s: [f64; 3],
    sd: [f64; 3],
    sdd: [f64; 3],
}

impl State {
    fn random(seed: u64) -> State {
        let n = |name: &str, order: u8, amp: f64| amp * noise(name, order, seed);
        State {
            m_t: 6000.0,
            m_p: 20000.0,
            h: 10.0,
            l: 8.0,
            x: 5.0,
            g: 9.81,
            q: [4.0 * n("y", 0, 1.0), n("theta", 0, 0.3), n("delta", 0, 0.3)],
            qd: [n("y", 1, 0.5), n("theta", 1, 0.3), n("delta", 1, 0.3)],
            qdd: [0.0; 3],
            s: [n("z", 0, 0.5), n("phi", 0, 0.3), n("psi", 0, 0.3)],
            sd: [n("z", 1, 0.3), n("phi", 1, 0.2), n("psi", 1, 0.2)],
            sdd: [n("z", 2, 0.3), n("phi", 2, 0.2), n("psi", 2, 0.2)],
        }
    }

    /// The state of the tables in docs/paper-errata.md: a sway of some 10 degrees on a ship
    /// rolling and pitching by a few degrees.
    fn documented() -> State {
        State {
            q: [2.0, 0.2, -0.15],
            qd: [0.4, 0.15, -0.2],
            s: [0.3, 0.1, -0.08],
            sd: [0.25, 0.06, -0.05],
            sdd: [-0.4, 0.05, 0.04],
            ..State::random(0)
        }
    }

    /// The value of a symbol at this state.
    fn value(&self, e: Expr) -> Option<f64> {
        let sym = e.as_symbol()?;
        let o = usize::from(sym.order);
        let pick = |v: [[f64; 3]; 3], i: usize| v.get(o).map(|r| r[i]);
        let q = [self.q, self.qd, self.qdd];
        let s = [self.s, self.sd, self.sdd];
        match &*sym.name {
            "m_t" => Some(self.m_t),
            "m_p" => Some(self.m_p),
            "h" => Some(self.h),
            "l" => Some(self.l),
            "x" => Some(self.x),
            "g" => Some(self.g),
            "y" => pick(q, 0),
            "theta" => pick(q, 1),
            "delta" => pick(q, 2),
            "z" => pick(s, 0),
            "phi" => pick(s, 1),
            "psi" => pick(s, 2),
            _ => None,
        }
    }

    fn eval(&self, e: Expr) -> f64 {
        eval(e, &|x| self.value(x)).expect("every symbol has a value")
    }

    /// The Lagrangian of eqs. (5)-(11) in plain floating point at time `tau` along the
    /// motion q + q' tau, s + s' tau + s'' tau^2 / 2, with the velocities `qd` of the
    /// coordinates: R = Rot_y(psi) Rot_x(phi), trolley (0, 0, z) + R (x, y, h), load at
    /// l (-cos th sin de, sin th, -cos th cos de) below it.
    fn lagrangian(&self, tau: f64, q: [f64; 3], qd: [f64; 3]) -> f64 {
        let sh: Vec<f64> = (0..3)
            .map(|i| self.s[i] + self.sd[i] * tau + 0.5 * self.sdd[i] * tau * tau)
            .collect();
        let shd: Vec<f64> = (0..3).map(|i| self.sd[i] + self.sdd[i] * tau).collect();
        let (z, phi, psi) = (sh[0], sh[1], sh[2]);
        let (zd, phid, psid) = (shd[0], shd[1], shd[2]);
        let (y, th, de) = (q[0], q[1], q[2]);
        let (sf, cf, sp, cp) = (phi.sin(), phi.cos(), psi.sin(), psi.cos());
        let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, cf, -sf, 0.0, sf, cf);
        let rx_d = Matrix3::new(0.0, 0.0, 0.0, 0.0, -sf, -cf, 0.0, cf, -sf);
        let ry = Matrix3::new(cp, 0.0, sp, 0.0, 1.0, 0.0, -sp, 0.0, cp);
        let ry_d = Matrix3::new(-sp, 0.0, cp, 0.0, 0.0, 0.0, -cp, 0.0, -sp);
        let b = Vector3::new(self.x, y, self.h);
        let p_t = Vector3::new(0.0, 0.0, z) + ry * rx * b;
        let v_t = Vector3::new(0.0, 0.0, zd)
            + (ry_d * rx * psid + ry * rx_d * phid) * b
            + ry * rx * Vector3::new(0.0, qd[0], 0.0);
        let (st, ct, sd, cd) = (th.sin(), th.cos(), de.sin(), de.cos());
        let u = Vector3::new(-ct * sd, st, -ct * cd);
        let u_th = Vector3::new(st * sd, ct, st * cd);
        let u_de = Vector3::new(-ct * cd, 0.0, ct * sd);
        let p_l = p_t + u * self.l;
        let v_l = v_t + (u_th * qd[1] + u_de * qd[2]) * self.l;
        let kinetic = 0.5 * self.m_t * v_t.norm_squared() + 0.5 * self.m_p * v_l.norm_squared();
        let potential = self.g * (self.m_t * p_t.z + self.m_p * p_l.z);
        kinetic - potential
    }

    /// d/dt (dL/dq_i') - dL/dq_i at tau = 0 with q'' = 0: the bias c_i, by differences.
    fn bias(&self, i: usize) -> f64 {
        fn d5(f: impl Fn(f64) -> f64, h: f64) -> f64 {
            (f(-2.0 * h) - 8.0 * f(-h) + 8.0 * f(h) - f(2.0 * h)) / (12.0 * h)
        }
        let along = |tau: f64| -> ([f64; 3], [f64; 3]) {
            let q = [0, 1, 2].map(|k| self.q[k] + self.qd[k] * tau);
            (q, self.qd)
        };
        // L is quadratic in q', so one central difference is exact up to round-off.
        let momentum = |tau: f64| {
            let (q, qd) = along(tau);
            let at = |e: f64| {
                let mut v = qd;
                v[i] += e;
                self.lagrangian(tau, q, v)
            };
            (at(1.0) - at(-1.0)) / 2.0
        };
        let force = d5(
            |e| {
                let (mut q, qd) = along(0.0);
                q[i] += e;
                self.lagrangian(0.0, q, qd)
            },
            1e-3,
        );
        d5(momentum, 1e-3) - force
    }
}

// ---- the tests ------------------------------------------------------------------------

#[test]
fn rows_are_scaled_as_noted() {
    // Eq. (14) as printed: m_p(...) y'' + m_p l theta'' + c2 = 0: our row is l times it.
    // Eq. (13) and (15) are printed unscaled (their M11 and M33 are ours).
    let eom = crane().equations_of_motion().expect("the model derives");
    let s = Sym::new();
    let printed_m22 = s.m_p * s.l;
    let printed_m21 = s.m_p * (s.sphi() * s.sth() * s.cdp() + s.cphi() * s.cth());
    assert_eq!(eom.mass_matrix[1][1], simplify(s.l * printed_m22));
    assert_eq!(eom.mass_matrix[1][0], simplify(s.l * printed_m21));
    assert_eq!(eom.mass_matrix[0][0], simplify(s.m_t + s.m_p));
    assert_eq!(
        eom.mass_matrix[2][2],
        simplify(s.m_p * s.l * s.l * s.cth().powi(2))
    );
    let r = rows(&s);
    assert!(r[1].scale == s.l && r[0].scale.is_one() && r[2].scale.is_one());
}

#[test]
fn matching_terms_are_terms_of_ours() {
    let eom = crane().equations_of_motion().expect("the model derives");
    let s = Sym::new();
    for (i, row) in rows(&s).iter().enumerate() {
        for term in &row.terms {
            let as_printed = contained(row.scale * term.printed, eom.bias[i]);
            assert_eq!(
                as_printed,
                term.matches(),
                "{}: {} is {}a term of ours",
                row.name,
                term.tex,
                if as_printed { "" } else { "not " }
            );
            let ours = term.ours(&s);
            if !ours.is_zero() {
                assert!(
                    contained(row.scale * ours, eom.bias[i]),
                    "{}: the fixed form of {} is not a term of ours",
                    row.name,
                    term.tex
                );
            }
        }
    }
}

#[test]
fn fixed_terms_add_up_to_our_rows_exactly() {
    // Nothing of ours is missing from the print, and nothing printed is left unexplained.
    let eom = crane().equations_of_motion().expect("the model derives");
    let s = Sym::new();
    for (i, row) in rows(&s).iter().enumerate() {
        let fixed: Expr = row.terms.iter().map(|t| t.ours(&s)).sum();
        assert_eq!(simplify(row.scale * fixed), eom.bias[i], "{}", row.name);
    }
}

#[test]
fn every_difference_has_the_wrong_units() {
    let s = Sym::new();
    for row in rows(&s) {
        for term in &row.terms {
            let printed = units(term.printed);
            if term.matches() {
                assert_eq!(printed, Some(row.units), "{}: {}", row.name, term.tex);
                continue;
            }
            assert!(
                printed.is_some(),
                "{}: {} is one monomial",
                row.name,
                term.tex
            );
            assert_ne!(printed, Some(row.units), "{}: {}", row.name, term.tex);
            let fixed = term.rope_rate.unwrap_or_else(|| term.ours(&s));
            assert_eq!(units(fixed), Some(row.units), "{}: {}", row.name, term.tex);
        }
    }
}

/// The crane with a rope of length l(t): the model's kinematics with l prescribed.
fn rope_rate_part_of_a_varying_rope(s: &Sym) -> Vec<Expr> {
    let sy = Symbols::new();
    let p_t = trolley_position(&t_ns(&sy), sy.x, s.y.q, sy.h);
    let p_l = p_t + rope(s.l_t.q, s.th.q, s.de.q);
    let (v_t, v_l) = (velocity(&p_t), velocity(&p_l));
    let kinetic = half() * s.m_t * v_t.dot(&v_t) + half() * s.m_p * v_l.dot(&v_l);
    let potential = s.m_t * s.g * p_t.z + s.m_p * s.g * p_l.z;
    let eom = LagrangesMethod::new(
        kinetic - potential,
        &[s.y, s.th, s.de],
        &[Expr::input("f_y"), Expr::ZERO, Expr::ZERO],
    )
    .form_lagranges_equations()
    .expect("the crane derives");
    eom.bias
        .iter()
        .map(|&c| {
            let rate_terms = c
                .terms()
                .into_iter()
                .filter(|(m, _)| m.contains(s.l_t.qd) || m.contains(s.l_t.qdd));
            simplify(subs(Expr::sum_of(rate_terms), &[(s.l_t.q, s.l)]))
        })
        .collect()
}

#[test]
fn absent_terms_are_the_rope_length_rate_terms() {
    // With l(t), the rows gain terms in l' and l''; they are exactly the printed terms that
    // our constant-length rows lack, with one factor l read as l' or l''.
    let s = Sym::new();
    let rate_part = rope_rate_part_of_a_varying_rope(&s);
    for (i, row) in rows(&s).iter().enumerate() {
        let restored: Expr = row.terms.iter().filter_map(|t| t.rope_rate).sum();
        assert_eq!(simplify(row.scale * restored), rate_part[i], "{}", row.name);
        for term in row
            .terms
            .iter()
            .filter(|t| t.fixes.contains(&Fix::RopeRate))
        {
            // and with l constant, each vanishes
            assert!(diff(term.rope_rate.unwrap(), s.l_t.q).is_zero());
        }
    }
}

/// The spherical pendulum on a cart (the ship still): c1 = -m_p l theta'^2 sin theta,
/// c2 = m_p l^2 delta'^2 sin theta cos theta + m_p g l sin theta cos delta,
/// c3 = -2 m_p l^2 theta' delta' sin theta cos theta + m_p g l cos theta sin delta.
fn pendulum_on_a_cart(s: &Sym) -> [Expr; 3] {
    let (mp, l, g) = (s.m_p, s.l, s.g);
    let (sth, cth) = (s.sth(), s.cth());
    let (thd, ded) = (s.th.qd, s.de.qd);
    [
        -(mp * l * thd.powi(2) * sth),
        mp * l * l * ded.powi(2) * sth * cth + mp * g * l * sth * s.de.q.cos(),
        -(int(2) * mp * l * l * thd * ded * sth * cth) + mp * g * l * cth * s.de.q.sin(),
    ]
}

/// The printed terms that survive in calm water but differ from ours there.
fn calm_water_contradictions(s: &Sym, row: &Row) -> Vec<usize> {
    (0..row.terms.len())
        .filter(|&k| {
            let t = &row.terms[k];
            let d = calm_water(row.scale * (t.printed - t.ours(s)), s);
            !d.is_zero()
        })
        .collect()
}

#[test]
fn calm_water_is_the_pendulum_on_a_cart() {
    let eom = crane().equations_of_motion().expect("the model derives");
    let s = Sym::new();
    let pendulum = pendulum_on_a_cart(&s);
    let mut contradicting = Vec::new();
    for (i, row) in rows(&s).iter().enumerate() {
        assert_eq!(
            calm_water(eom.bias[i], &s),
            simplify(pendulum[i]),
            "{}",
            row.name
        );
        let printed: Expr = row.terms.iter().map(|t| t.printed).sum();
        assert_ne!(calm_water(row.scale * printed, &s), simplify(pendulum[i]));
        contradicting.extend(
            calm_water_contradictions(&s, row)
                .into_iter()
                .map(|k| (row.name, row.terms[k].tex)),
        );
    }
    // Which printed terms the calm-water limit refutes on its own.
    let names: Vec<_> = contradicting
        .iter()
        .map(|(r, tex)| format!("{r} {tex}"))
        .collect();
    assert_eq!(
        names,
        [
            "c1 $m_p l\\cos\\phi\\sin\\theta$",
            "c1 $2m_p l\\dot\\theta\\cos\\phi\\cos\\theta$",
            "c2 $m_p\\,2l\\dot\\theta$",
            "c2 $l\\dot\\delta^2\\sin\\theta\\cos\\theta$",
            "c2 $(g+\\ddot z)\\sin\\theta\\cos\\delta$",
            "c3 $m_p l\\,2l\\dot\\delta\\cos^2\\theta$",
        ]
    );
}

#[test]
fn ours_agree_with_the_numerical_oracle_and_each_difference_moves_off_it() {
    let eom = crane().equations_of_motion().expect("the model derives");
    let s = Sym::new();
    for seed in [0, 1, 2, 3, 4, 5] {
        let st = if seed == 0 {
            State::documented()
        } else {
            State::random(seed)
        };
        for (i, row) in rows(&s).iter().enumerate() {
            let oracle = st.bias(i);
            let ours = st.eval(eom.bias[i]);
            let error = (ours - oracle).abs();
            assert!(
                error < 1e-8 * (1.0 + oracle.abs()),
                "{} seed {seed}: ours {ours}, oracle {oracle}",
                row.name
            );
            // Each printed difference is far above the oracle's resolution.
            let resolution = 1e3 * error.max(1e-12 * oracle.abs());
            for term in row.terms.iter().filter(|t| !t.matches()) {
                let delta = st.eval(row.scale * (term.printed - term.ours(&s)));
                assert!(
                    delta.abs() > resolution,
                    "{} seed {seed}: {} moves the row by only {delta}",
                    row.name,
                    term.tex
                );
            }
        }
    }
}

#[test]
fn the_documented_rows() {
    // docs/paper-errata.md quotes these: (ours = oracle, the printed row scaled as ours).
    let eom = crane().equations_of_motion().expect("the model derives");
    let s = Sym::new();
    let st = State::documented();
    let expected = [
        (10826.0, 75033.5),
        (218765.4, 390229.6),
        (-263747.2, -614141.4),
    ];
    for (i, row) in rows(&s).iter().enumerate() {
        let printed: Expr = row.terms.iter().map(|t| t.printed).sum();
        assert!((st.bias(i) - expected[i].0).abs() < 0.1, "{}", row.name);
        assert!(
            (st.eval(eom.bias[i]) - expected[i].0).abs() < 0.1,
            "{}",
            row.name
        );
        assert!(
            (st.eval(row.scale * printed) - expected[i].1).abs() < 0.1,
            "{}",
            row.name
        );
    }
}

/// Prints the figures of the tables in docs/paper-errata.md.
#[test]
fn errata_table() {
    let eom = crane().equations_of_motion().expect("the model derives");
    let s = Sym::new();
    let st = State::documented();
    println!("state: q = {:?}, q' = {:?}", st.q, st.qd);
    println!(
        "ship (z, phi, psi) = {:?}, rates {:?}, accelerations {:?}",
        st.s, st.sd, st.sdd
    );
    for (i, row) in rows(&s).iter().enumerate() {
        let unit = if i == 0 { "N" } else { "N m" };
        let printed: Expr = row.terms.iter().map(|t| t.printed).sum();
        let (oracle, ours) = (st.bias(i), st.eval(eom.bias[i]));
        println!(
            "\n{}: oracle {oracle:.1} {unit}, ours {ours:.1} {unit} (off by {:.1e}), \
             printed (x scale) {:.1} {unit}",
            row.name,
            (ours - oracle).abs(),
            st.eval(row.scale * printed)
        );
        let calm = calm_water_contradictions(&s, row);
        println!("\n| # | printed term | in our derivation | verdict | numerical check |");
        println!("|---|---|---|---|---|");
        for (k, term) in row.terms.iter().enumerate() {
            let ours = term.ours(&s);
            let ours_tex = if term.matches() {
                "same".to_string()
            } else if ours.is_zero() {
                "absent".to_string()
            } else {
                format!("`{ours}`")
            };
            let check = if term.matches() {
                String::new()
            } else {
                let u = units(term.printed).expect("monomial");
                let delta = st.eval(row.scale * (term.printed - ours));
                let mut c = format!(
                    "units {} (need {}); off the oracle by {delta:.1} {unit}",
                    unit_text(u),
                    unit_text(row.units)
                );
                if calm.contains(&k) {
                    c.push_str("; contradicts calm water");
                }
                c
            };
            println!(
                "| {} | {} | {} | {} | {} |",
                k + 1,
                term.tex,
                ours_tex,
                term.verdict(),
                check
            );
        }
    }
}
