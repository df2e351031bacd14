//! The chain of links reduces to the paper's crane at K = 1.

use derive::{DynamicSymbol, Expr, simplify, subs};

#[test]
fn one_link_is_the_papers_crane() {
    let crane = model::crane()
        .equations_of_motion()
        .expect("the model derives");
    let chain = model::chain(1)
        .equations_of_motion()
        .expect("the model derives");
    // Rename theta_1, delta_1 (and their rates and accelerations) to theta, delta.
    let mut map: Vec<(Expr, Expr)> = Vec::new();
    for (from, to) in [("theta_1", "theta"), ("delta_1", "delta")] {
        let (a, b) = (
            DynamicSymbol::coordinate(from),
            DynamicSymbol::coordinate(to),
        );
        map.extend([(a.q, b.q), (a.qd, b.qd), (a.qdd, b.qdd)]);
    }
    let rename = |e: Expr| simplify(subs(e, &map));
    for i in 0..3 {
        assert_eq!(rename(chain.bias[i]), crane.bias[i], "c{}", i + 1);
        for j in 0..3 {
            assert_eq!(rename(chain.mass_matrix[i][j]), crane.mass_matrix[i][j]);
        }
    }
}

#[test]
fn chain_mass_matrix_is_symmetric() {
    let eom = model::chain(3)
        .equations_of_motion()
        .expect("the model derives");
    let n = eom.mass_matrix.len();
    assert_eq!(n, 7);
    for i in 0..n {
        for j in 0..n {
            assert_eq!(eom.mass_matrix[i][j], eom.mass_matrix[j][i], "M{i}{j}");
        }
    }
}
