//! LQR weights (Bryson's rule), gains against closed forms, closed-loop modes, and errors that
//! name the state.

use harbor::control::{ControlError, LqrWeights, Weight, lqr, lqr_matrices};
use nalgebra::DMatrix;

fn double_integrator() -> (DMatrix<f64>, DMatrix<f64>) {
    (
        DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]),
        DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
    )
}

/// The crane's trolley and load as a cart-pendulum, SI units: states (y, theta, y',
/// theta'), input the trolley force f_y (N).
fn cart_pendulum() -> (DMatrix<f64>, DMatrix<f64>) {
    let (mt, mp, l, g) = (6000.0, 20000.0, 8.0, 9.81);
    let a = DMatrix::from_row_slice(
        4,
        4,
        &[
            0.0,
            0.0,
            1.0,
            0.0, //
            0.0,
            0.0,
            0.0,
            1.0, //
            0.0,
            mp * g / mt,
            0.0,
            0.0, //
            0.0,
            -(mt + mp) * g / (mt * l),
            0.0,
            0.0,
        ],
    );
    let b = DMatrix::from_row_slice(4, 1, &[0.0, 0.0, 1.0 / mt, -1.0 / (mt * l)]);
    (a, b)
}

#[test]
fn bryson_weights_are_one_over_the_square_of_the_limit() {
    let w = LqrWeights::bryson(&[("y", 0.5), ("theta", 0.02)], &[("f_y", 4e4)]).unwrap();
    assert_eq!(w.q()[(0, 0)], 4.0);
    assert!((w.q()[(1, 1)] - 2500.0).abs() < 1e-9);
    assert_eq!(w.q()[(0, 1)], 0.0);
    assert!((w.r()[(0, 0)] - 1.0 / 1.6e9).abs() < 1e-24);
    assert_eq!(Weight::bryson("y", f64::INFINITY).unwrap().value, 0.0);
    assert_eq!(Weight::free("y").value, 0.0);
    for bad in [0.0, -1.0, f64::NAN] {
        match Weight::bryson("theta", bad) {
            Err(ControlError::BadParameter { what, .. }) => assert!(what.contains("theta")),
            other => panic!("{other:?}"),
        }
    }
}

#[test]
fn double_integrator_gain_and_modes() {
    // q1 = q2 = r = 1: K = (1, sqrt 3), s^2 + sqrt(3) s + 1: w_n = 1, zeta = sqrt(3) / 2.
    let (a, b) = double_integrator();
    let w = LqrWeights::bryson(&[("y", 1.0), ("y'", 1.0)], &[("u", 1.0)]).unwrap();
    let d = lqr(&a, &b, &w).unwrap();
    assert!((d.k[(0, 0)] - 1.0).abs() < 1e-13);
    assert!((d.k[(0, 1)] - 3f64.sqrt()).abs() < 1e-13);
    assert_eq!(d.modes.len(), 2);
    for m in &d.modes {
        assert!((m.natural_frequency - 1.0).abs() < 1e-12, "{m:?}");
        assert!((m.damping_ratio - 3f64.sqrt() / 2.0).abs() < 1e-12, "{m:?}");
    }
    assert!(
        d.modes[0].eigenvalue.im > 0.0,
        "positive imaginary part first"
    );
    assert!((d.min_damping_ratio() - 3f64.sqrt() / 2.0).abs() < 1e-12);
    assert!(d.relative_residual < 1e-14);
}

#[test]
fn cart_pendulum_with_bryson_weights() {
    let (a, b) = cart_pendulum();
    let w = LqrWeights::bryson(
        &[("y", 0.5), ("theta", 0.02), ("y'", 1.0), ("theta'", 0.05)],
        &[("f_y", 4e4)],
    )
    .unwrap();
    let d = lqr(&a, &b, &w).unwrap();
    assert!(d.relative_residual < 1e-13, "{:e}", d.relative_residual);
    assert!(d.modes.iter().all(|m| m.eigenvalue.re < 0.0));
    // closed-loop modes are the eigenvalues of A - B K, recomputed independently
    let ac = &a - &b * &d.k;
    let mut eig: Vec<f64> = ac.complex_eigenvalues().iter().map(|z| z.norm()).collect();
    eig.sort_by(f64::total_cmp);
    for (m, e) in d.modes.iter().zip(&eig) {
        assert!(
            (m.natural_frequency - e).abs() < 1e-9 * e,
            "{} vs {e}",
            m.natural_frequency
        );
    }
    // the pendulum (w = sqrt(g (mt + mp) / (mt l)) = 2.30 rad/s open loop) gets damped
    assert!(d.min_damping_ratio() > 0.1, "{}", d.min_damping_ratio());
}

#[test]
fn free_trolley_travel_is_named_as_undetectable() {
    let (a, b) = cart_pendulum();
    let w = LqrWeights {
        states: vec![
            Weight::free("y (trolley travel)"),
            Weight::bryson("theta", 0.02).unwrap(),
            Weight::bryson("y'", 1.0).unwrap(),
            Weight::bryson("theta'", 0.05).unwrap(),
        ],
        inputs: vec![Weight::bryson("f_y", 4e4).unwrap()],
    };
    let e = lqr(&a, &b, &w).unwrap_err();
    match &e {
        ControlError::NotDetectable { state, .. } => {
            assert_eq!(state.index, 0);
            assert_eq!(state.name.as_deref(), Some("y (trolley travel)"));
        }
        other => panic!("{other:?}"),
    }
    assert!(
        e.to_string().contains("y (trolley travel) (state 0)"),
        "{e}"
    );
}

#[test]
fn undriven_swing_is_named_as_not_stabilizable() {
    // the trolley-only crane with its second swing delta, which f_y cannot reach
    let (a4, b4) = cart_pendulum();
    let mut a = DMatrix::<f64>::zeros(6, 6);
    let mut b = DMatrix::<f64>::zeros(6, 1);
    let map = [0, 1, 3, 4]; // (y, theta, y', theta') into (y, theta, delta, y', theta', delta')
    for (i, &mi) in map.iter().enumerate() {
        for (j, &mj) in map.iter().enumerate() {
            a[(mi, mj)] = a4[(i, j)];
        }
        b[(mi, 0)] = b4[(i, 0)];
    }
    a[(2, 5)] = 1.0;
    a[(5, 2)] = -9.81 / 8.0;
    let names = ["y", "theta", "delta", "y'", "theta'", "delta'"];
    let w = LqrWeights::bryson(
        &names.iter().map(|n| (*n, 1.0)).collect::<Vec<_>>(),
        &[("f_y", 4e4)],
    )
    .unwrap();
    match lqr(&a, &b, &w) {
        Err(ControlError::NotStabilizable { eigenvalue, state }) => {
            assert!((eigenvalue.im - (9.81f64 / 8.0).sqrt()).abs() < 1e-9);
            let name = state.name.unwrap();
            assert!(name == "delta" || name == "delta'", "{name}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn weights_are_checked() {
    let (a, b) = double_integrator();
    let short = LqrWeights::bryson(&[("y", 1.0)], &[("u", 1.0)]).unwrap();
    assert!(matches!(
        lqr(&a, &b, &short),
        Err(ControlError::Dimension { .. })
    ));
    let no_input_cost = LqrWeights {
        states: vec![Weight::value("y", 1.0), Weight::value("y'", 1.0)],
        inputs: vec![Weight::value("u", 0.0)],
    };
    match lqr(&a, &b, &no_input_cost) {
        Err(ControlError::BadParameter { what, .. }) => assert!(what.contains("u")),
        other => panic!("{other:?}"),
    }
    let negative = LqrWeights {
        states: vec![Weight::value("y", -1.0), Weight::value("y'", 1.0)],
        inputs: vec![Weight::value("u", 1.0)],
    };
    assert!(matches!(
        lqr(&a, &b, &negative),
        Err(ControlError::BadParameter { .. })
    ));
    // full matrices with a cross term go through lqr_matrices
    let q = DMatrix::identity(2, 2);
    let r = DMatrix::identity(1, 1);
    let n = DMatrix::from_row_slice(2, 1, &[0.1, 0.2]);
    let d = lqr_matrices(&a, &b, &q, &r, Some(&n), None).unwrap();
    assert!(d.relative_residual < 1e-13);
}
