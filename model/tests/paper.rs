//! The derived equations set beside the paper's printed ones.
#![allow(clippy::needless_range_loop)] // M_ij indexing reads like the paper

use derive::{Expr, diff, simplify};
use model::{Symbols, crane, crane_held};

/// The mass matrix of eq. (13)-(15) as corrected in the seed's reading notes: the printed
/// "delta-dot squared" of eq. (13) is delta-double-dot, and eq. (14) is the theta row divided
/// by l.
fn paper_mass_matrix() -> [[Expr; 3]; 3] {
    let s = Symbols::new();
    let th = Expr::symbol("theta", derive::SymbolKind::Coordinate);
    let de = Expr::symbol("delta", derive::SymbolKind::Coordinate);
    let (phi, psi) = (s.phi.q, s.psi.q);
    let (m_t, m_p, l) = (s.m_t, s.m_p, s.l);
    let m12 = m_p * l * (phi.sin() * th.sin() * (de - psi).cos() + phi.cos() * th.cos());
    let m13 = m_p * l * phi.sin() * th.cos() * (de - psi).sin();
    [
        [m_t + m_p, m12, m13],
        [m12, m_p * l * l, Expr::ZERO],
        [m13, Expr::ZERO, m_p * l * l * th.cos().powi(2)],
    ]
}

#[test]
fn mass_matrix_equals_the_papers_exactly() {
    let eom = crane().equations_of_motion().expect("the model derives");
    let paper = paper_mass_matrix();
    for i in 0..3 {
        for j in 0..3 {
            assert_eq!(
                eom.mass_matrix[i][j],
                simplify(paper[i][j]),
                "M{}{} differs from the paper",
                i + 1,
                j + 1
            );
        }
    }
    // M23 comes out as the literal zero, not a sum that evaluates near zero.
    assert!(eom.mass_matrix[1][2].is_zero());
}

#[test]
fn held_trolley_mass_matrix_is_the_lower_block() {
    let eom = crane_held()
        .equations_of_motion()
        .expect("the model derives");
    let paper = paper_mass_matrix();
    for i in 0..2 {
        for j in 0..2 {
            assert_eq!(eom.mass_matrix[i][j], simplify(paper[i + 1][j + 1]));
        }
    }
}

#[test]
fn bias_parts_add_up_and_classify() {
    for sys in [crane(), crane_held()] {
        let eom = sys.equations_of_motion().expect("the model derives");
        for i in 0..eom.bias.len() {
            let p = &eom.parts;
            assert_eq!(
                simplify(p.coriolis[i] + p.gravity[i] + p.excitation[i]),
                eom.bias[i]
            );
            // Gravity is linear in g; the Coriolis part is quadratic in the rates.
            let g = Expr::parameter("g");
            assert_eq!(simplify(diff(diff(p.gravity[i], g), g)), Expr::ZERO);
            assert!(p.gravity[i].is_zero() || p.gravity[i].contains(g));
        }
    }
}

#[test]
fn the_static_load_hangs_plumb_in_calm_water() {
    // Ship level and still, load hanging straight down: no generalized force but f_y's.
    let eom = crane().equations_of_motion().expect("the model derives");
    let s = Symbols::new();
    let zero_ship = [s.phi.q, s.psi.q];
    for i in 0..3 {
        let g = derive::subs(
            eom.parts.gravity[i],
            &[
                (zero_ship[0], Expr::ZERO),
                (zero_ship[1], Expr::ZERO),
                (
                    Expr::symbol("theta", derive::SymbolKind::Coordinate),
                    Expr::ZERO,
                ),
                (
                    Expr::symbol("delta", derive::SymbolKind::Coordinate),
                    Expr::ZERO,
                ),
            ],
        );
        assert_eq!(simplify(g), Expr::ZERO, "row {i}");
    }
}
