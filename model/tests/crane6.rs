//! crane6 is the paper's crane when the ship neither surges, sways nor yaws, the rope keeps
//! its length and the sway is undamped: the same equations, symbol for symbol.

use derive::{DynamicSymbol, Expr, simplify, subs};

#[test]
fn without_surge_sway_yaw_hoisting_and_damping_it_is_the_papers_crane() {
    let crane = model::crane().equations_of_motion().expect("crane derives");
    let six = model::crane6()
        .equations_of_motion()
        .expect("crane6 derives");
    let l = DynamicSymbol::prescribed("l");
    let mut map: Vec<(Expr, Expr)> = vec![
        (l.q, Expr::parameter("l")),
        (l.qd, Expr::ZERO),
        (l.qdd, Expr::ZERO),
        (Expr::parameter("b"), Expr::ZERO),
    ];
    for name in ["x_s", "y_s", "chi"] {
        let s = DynamicSymbol::prescribed(name);
        map.extend([(s.q, Expr::ZERO), (s.qd, Expr::ZERO), (s.qdd, Expr::ZERO)]);
    }
    let reduce = |e: Expr| simplify(subs(e, &map));
    for i in 0..3 {
        for j in 0..3 {
            assert_eq!(
                reduce(six.mass_matrix[i][j]),
                crane.mass_matrix[i][j],
                "M{i}{j}"
            );
        }
        assert_eq!(reduce(six.bias[i]), crane.bias[i], "c{i}");
        assert_eq!(reduce(six.forcing[i]), crane.forcing[i], "f{i}");
        assert_eq!(reduce(six.parts.gravity[i]), crane.parts.gravity[i]);
        assert_eq!(reduce(six.parts.coriolis[i]), crane.parts.coriolis[i]);
        assert_eq!(reduce(six.parts.excitation[i]), crane.parts.excitation[i]);
    }
}

#[test]
fn the_damping_is_minus_b_times_the_sway_rates() {
    let six = model::crane6()
        .equations_of_motion()
        .expect("crane6 derives");
    let b = Expr::parameter("b");
    let theta = DynamicSymbol::coordinate("theta");
    let delta = DynamicSymbol::coordinate("delta");
    assert_eq!(six.forcing_parts.dissipation[0], Expr::ZERO);
    assert_eq!(six.forcing_parts.dissipation[1], simplify(-(b * theta.qd)));
    assert_eq!(six.forcing_parts.dissipation[2], simplify(-(b * delta.qd)));
    assert_eq!(six.forcing[0], Expr::input("f_y"));
}

#[test]
fn hoisting_enters_through_the_rope_rate() {
    // With a rope of varying length, theta's row gains 2 m_p l l' theta' (the Coriolis term
    // of a pendulum of varying length) and the ship-still gravity term stays m_p g l sin(theta)
    // cos(delta).
    let six = model::crane6()
        .equations_of_motion()
        .expect("crane6 derives");
    let l = DynamicSymbol::prescribed("l");
    let theta = DynamicSymbol::coordinate("theta");
    let m_p = Expr::parameter("m_p");
    let d = derive::diff(derive::diff(six.parts.excitation[1], l.qd), theta.qd);
    assert_eq!(simplify(d), simplify(Expr::int(2) * m_p * l.q));
}
