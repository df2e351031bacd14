//! The rope as a chain of K links: the engine's equations (derived on demand, not checked in)
//! against the oracle's Euler-Lagrange residual for the same chain.

use derive::{Expr, eval};
use harbor_tests::crane::{Crane, Link};
use harbor_tests::kinematics::{Prescribed, ShipState};
use nalgebra::DVector;
use proptest::prelude::*;

struct Derived {
    m: Vec<Vec<Expr>>,
    c: Vec<Expr>,
    f: Vec<Expr>,
    q: Vec<(Expr, Expr)>,
}

fn derive_chain(k: usize) -> Derived {
    let sys = model::chain(k);
    let eom = sys.equations_of_motion().expect("the chain derives");
    Derived {
        m: eom.mass_matrix,
        c: eom.bias,
        f: eom.forcing,
        q: eom.coordinates.iter().map(|d| (d.q, d.qd)).collect(),
    }
}

#[derive(Clone, Debug)]
struct Case {
    params: [f64; 6],
    q: Vec<f64>,
    q_d: Vec<f64>,
    q_dd: Vec<f64>,
    ship: [f64; 9],
    f_y: f64,
}

fn case(k: usize) -> impl Strategy<Value = Case> {
    let n = 1 + 2 * k;
    let angle = -1.2f64..1.2;
    (
        [
            1000.0f64..9000.0,
            5000.0..30000.0,
            5.0..15.0,
            3.0..12.0,
            -8.0..8.0,
            9.0..10.0,
        ],
        proptest::collection::vec(angle, n),
        proptest::collection::vec(-1.0f64..1.0, n),
        proptest::collection::vec(-2.0f64..2.0, n),
        [
            -1.0f64..1.0,
            -0.5..0.5,
            -1.0..1.0,
            -0.2..0.2,
            -0.2..0.2,
            -0.5..0.5,
            -0.2..0.2,
            -0.2..0.2,
            -0.5..0.5,
        ],
        -5e4f64..5e4,
    )
        .prop_map(|(params, q, q_d, q_dd, ship, f_y)| Case {
            params,
            q,
            q_d,
            q_dd,
            ship,
            f_y,
        })
}

fn check(k: usize, d: &Derived, c: &Case) -> Result<(), TestCaseError> {
    let [m_t, m_p, h, l, x, g] = c.params;
    let s: Prescribed = ShipState::paper(
        (c.ship[0], c.ship[1], c.ship[2]),
        (c.ship[3], c.ship[4], c.ship[5]),
        (c.ship[6], c.ship[7], c.ship[8]),
    )
    .into();
    let value = |e: Expr| -> Option<f64> {
        let sym = e.as_symbol()?;
        let named = match (sym.kind, &*sym.name, sym.order) {
            (derive::SymbolKind::Parameter, "m_t", _) => m_t,
            (derive::SymbolKind::Parameter, "m_p", _) => m_p,
            (derive::SymbolKind::Parameter, "h", _) => h,
            (derive::SymbolKind::Parameter, "l", _) => l,
            (derive::SymbolKind::Parameter, "x", _) => x,
            (derive::SymbolKind::Parameter, "g", _) => g,
            (derive::SymbolKind::Input, "f_y", _) => c.f_y,
            (derive::SymbolKind::Prescribed, name, o) => {
                let i = match name {
                    "z" => 0,
                    "phi" => 3,
                    "psi" => 6,
                    _ => return None,
                };
                c.ship[i + o as usize]
            }
            (derive::SymbolKind::Coordinate, _, _) => {
                let i = d.q.iter().position(|(q, qd)| *q == e || *qd == e)?;
                if d.q[i].0 == e { c.q[i] } else { c.q_d[i] }
            }
            _ => return None,
        };
        Some(named)
    };
    let n = d.q.len();
    let oracle = Crane {
        links: vec![
            Link {
                mass: m_p / k as f64,
                length: l / k as f64,
            };
            k
        ],
        ..Crane::free(m_t, m_p, h, l, x, g)
    };
    let (q, q_d, q_dd) = (
        DVector::from_vec(c.q.clone()),
        DVector::from_vec(c.q_d.clone()),
        DVector::from_vec(c.q_dd.clone()),
    );
    let mut f = DVector::zeros(n);
    f[0] = c.f_y;
    let expected = oracle.euler_lagrange(&q, &q_d, &q_dd, &s) - &f;
    let tol = oracle.residual_tolerance(&q, &q_d, &q_dd, &s, &f);
    for i in 0..n {
        let mut row =
            eval(d.c[i], &value).expect("all symbols known") - eval(d.f[i], &value).expect("f");
        for j in 0..n {
            row += eval(d.m[i][j], &value).expect("M") * c.q_dd[j];
        }
        prop_assert!(
            (row - expected[i]).abs() <= tol[i],
            "K = {k}, row {i}: engine {row}, oracle {}, tolerance {}",
            expected[i],
            tol[i]
        );
    }
    Ok(())
}

#[test]
fn chain_of_two_links_agrees_with_the_oracle() {
    let d = derive_chain(2);
    proptest!(ProptestConfig::with_cases(150), |(c in case(2))| { check(2, &d, &c)?; });
}

#[test]
fn chain_of_three_links_agrees_with_the_oracle() {
    let d = derive_chain(3);
    proptest!(ProptestConfig::with_cases(60), |(c in case(3))| { check(3, &d, &c)?; });
}
