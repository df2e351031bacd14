//! Central differences with Richardson extrapolation.
//!
//! # Error model
//!
//! The central difference `D(h) = (f(a + h) - f(a - h)) / 2h` of a smooth `f` has the even
//! error series `D(h) = f'(a) + h^2 f'''/6 + h^4 f^(5)/120 + h^6 f^(7)/5040 + ...`.
//! [`derivative`] evaluates `D(h)`, `D(h/2)`, `D(h/4)` and eliminates the `h^2` and `h^4`
//! terms (`R = (64 D(h/4) - 20 D(h/2) + D(h)) / 45`), leaving the truncation error
//! `h^6 f^(7) / 5040 * (64/4^6 - 20/2^6 + 1) / 45 = 3.1e-6 h^6 f^(7)`: for an `f` that
//! oscillates with angular rate `w` per unit of its argument, `3.1e-6 (w h)^6` relative to
//! the derivative's own scale `w |f|`.
//!
//! Round-off: each `f` value carries a relative error of a few `eps` (`eps = 2.2e-16`), so
//! `D(h/4)` carries `~ 2 eps |f| / (h/2)`; the weights of `R` sum in magnitude to `85/45`,
//! hence a round-off of about `8 eps |f| / h`.
//!
//! The steps of [`crate::crane`] sit near the balance point of the two errors. In the
//! coordinates (0.05 rad; trigonometric factors have `w <= 2` per rad) the truncation is below
//! `4e-12` of the derivative's scale and the round-off about `8 eps |L| / 0.05 = 3.5e-14 |L|`
//! per rad. In time the differenced momenta run along `q + q' t + q'' t^2 / 2` with `|q''|` up
//! to 5 rad/s^2, the ship's angles and the rope length on their own quadratic paths, which
//! makes their high derivatives large; the time step (0.007 s) was chosen by measuring the
//! worst error over 3000 random states against closed forms, relative to the tolerance of
//! [`crate::crane::Crane::residual_tolerance`]. For the held crane against the spherical
//! pendulum (the paper's three motions): 0.49 at 0.02 s (truncation, shrinking as `h^6`),
//! 0.011 at 0.01 s, 0.0030 at 0.007 s, 0.0046 at 0.005 s (round-off, growing as `1/h`). For
//! the free trolley against d'Alembert's form on a ship that surges, sways, heaves and yaws
//! (yaw rates to 0.5 rad/s, any heading), the rope hoisted at up to 2 m/s and 2 m/s^2 and
//! the sway damped: 0.29 at 0.02 s, 0.012 at 0.01 s, 0.0076 at 0.007 s, 0.013 at 0.005 s.
//! Over 3000 cases of each of the oracle's closed forms at 0.007 s the worst ratios are
//! 0.0030 (spherical pendulum), 0.0034 (double pendulum), 0.0037 (pendulum of varying
//! length), 0.0080 (translation as tilted gravity), 0.011 (yaw at constant rate), 0.0056
//! (d'Alembert's form) and 0.016 (d'Alembert's form at accelerations to 2000 rad/s^2, with
//! the step shrunk as [`crate::crane::time_step`] says). The tolerance is therefore 60 to
//! 300 times the worst error observed.
//!
//! For a function that is a polynomial of degree two in its argument (the kinetic energy in
//! the velocities), a single central difference is exact whatever the step, and only the
//! round-off `eps |f| / h` remains: [`central`] with a step of the order of the argument's
//! own scale is then the best choice.

use nalgebra::DVector;

/// Plain central difference `(f(h) - f(-h)) / 2h`: the derivative of `f` at 0.
pub fn central(f: impl Fn(f64) -> f64, h: f64) -> f64 {
    (f(h) - f(-h)) / (2.0 * h)
}

/// Richardson-extrapolated central difference (steps `h`, `h/2`, `h/4`, error `O(h^6)`):
/// the derivative of `f` at 0.
pub fn derivative(f: impl Fn(f64) -> f64, h: f64) -> f64 {
    let d = |k: f64| central(&f, h / k);
    (64.0 * d(4.0) - 20.0 * d(2.0) + d(1.0)) / 45.0
}

/// [`derivative`] of a vector-valued function, component by component, sharing the
/// evaluations.
pub fn derivative_vec(f: impl Fn(f64) -> DVector<f64>, h: f64) -> DVector<f64> {
    let d = |k: f64| (f(h / k) - f(-h / k)) / (2.0 * h / k);
    (d(4.0) * 64.0 - d(2.0) * 20.0 + d(1.0)) / 45.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn richardson_is_sixth_order() {
        // d/dx sin(1 + x) at 0 is cos(1); halving h must divide the error by ~64.
        let f = |x: f64| (1.0 + x).sin();
        let e1 = (derivative(f, 0.4) - 1f64.cos()).abs();
        let e2 = (derivative(f, 0.2) - 1f64.cos()).abs();
        let order = (e1 / e2).log2();
        assert!((5.5..6.5).contains(&order), "observed order {order}");
    }

    #[test]
    fn central_is_exact_for_quadratics() {
        let f = |x: f64| 3.0 * (2.0 + x) * (2.0 + x) - 7.0 * x + 1.0;
        assert!((central(f, 1.0) - 5.0).abs() < 1e-13);
    }

    #[test]
    fn vector_and_scalar_agree() {
        let f = |x: f64| DVector::from_vec(vec![(x * 2.0).exp(), (0.3 + x).cos()]);
        let d = derivative_vec(f, 0.05);
        assert!((d[0] - 2.0).abs() < 1e-10);
        assert!((d[1] + 0.3f64.sin()).abs() < 1e-12);
        assert!((d[1] - derivative(|x| (0.3 + x).cos(), 0.05)).abs() < 1e-15);
    }
}
