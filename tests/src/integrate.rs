//! Explicit Runge-Kutta integration with a fixed step, for the energy tests.

use nalgebra::DVector;

/// An explicit Runge-Kutta method: Butcher tableau (strictly lower `a`, weights `b`,
/// nodes `c`) and its classical order.
#[derive(Clone, Debug, PartialEq)]
pub struct Tableau {
    pub name: &'static str,
    pub order: u32,
    pub a: Vec<Vec<f64>>,
    pub b: Vec<f64>,
    pub c: Vec<f64>,
}

impl Tableau {
    /// The classical fourth-order method.
    pub fn rk4() -> Tableau {
        Tableau {
            name: "RK4",
            order: 4,
            a: vec![vec![], vec![0.5], vec![0.0, 0.5], vec![0.0, 0.0, 1.0]],
            b: vec![1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0],
            c: vec![0.0, 0.5, 0.5, 1.0],
        }
    }

    /// Dormand-Prince 5(4), used with its fifth-order weights at a fixed step.
    pub fn dopri5() -> Tableau {
        Tableau {
            name: "Dormand-Prince 5",
            order: 5,
            a: vec![
                vec![],
                vec![1.0 / 5.0],
                vec![3.0 / 40.0, 9.0 / 40.0],
                vec![44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0],
                vec![
                    19372.0 / 6561.0,
                    -25360.0 / 2187.0,
                    64448.0 / 6561.0,
                    -212.0 / 729.0,
                ],
                vec![
                    9017.0 / 3168.0,
                    -355.0 / 33.0,
                    46732.0 / 5247.0,
                    49.0 / 176.0,
                    -5103.0 / 18656.0,
                ],
            ],
            b: vec![
                35.0 / 384.0,
                0.0,
                500.0 / 1113.0,
                125.0 / 192.0,
                -2187.0 / 6784.0,
                11.0 / 84.0,
            ],
            c: vec![0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0],
        }
    }

    /// One step of `y' = f(t, y)` from `(t, y)` with step `dt`.
    pub fn step<F>(&self, f: &mut F, t: f64, y: &DVector<f64>, dt: f64) -> DVector<f64>
    where
        F: FnMut(f64, &DVector<f64>) -> DVector<f64>,
    {
        let mut k: Vec<DVector<f64>> = Vec::with_capacity(self.b.len());
        for (i, row) in self.a.iter().enumerate() {
            let mut yi = y.clone();
            for (aij, kj) in row.iter().zip(&k) {
                if *aij != 0.0 {
                    yi.axpy(dt * aij, kj, 1.0);
                }
            }
            k.push(f(t + self.c[i] * dt, &yi));
        }
        let mut out = y.clone();
        for (bi, ki) in self.b.iter().zip(&k) {
            if *bi != 0.0 {
                out.axpy(dt * bi, ki, 1.0);
            }
        }
        out
    }

    /// Integrates from `t0` over `steps` steps of `dt`, calling `observe(t, y)` at the start
    /// and after every step.
    pub fn integrate<F, O>(
        &self,
        mut f: F,
        t0: f64,
        y0: DVector<f64>,
        dt: f64,
        steps: usize,
        mut observe: O,
    ) -> DVector<f64>
    where
        F: FnMut(f64, &DVector<f64>) -> DVector<f64>,
        O: FnMut(f64, &DVector<f64>),
    {
        let mut y = y0;
        observe(t0, &y);
        for n in 0..steps {
            let t = t0 + n as f64 * dt;
            y = self.step(&mut f, t, &y, dt);
            observe(t + dt, &y);
        }
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Global error at t = 1 of y' = -y + cos t, y(0) = 1 (exact y = (e^-t + sin t + cos t)/2).
    fn error(tab: &Tableau, steps: usize) -> f64 {
        let dt = 1.0 / steps as f64;
        let f = |t: f64, y: &DVector<f64>| DVector::from_element(1, -y[0] + t.cos());
        let y = tab.integrate(f, 0.0, DVector::from_element(1, 1.0), dt, steps, |_, _| {});
        let exact = 0.5 * ((-1f64).exp() + 1f64.sin() + 1f64.cos());
        (y[0] - exact).abs()
    }

    #[test]
    fn observed_orders_match_the_tableaux() {
        for tab in [Tableau::rk4(), Tableau::dopri5()] {
            let order = (error(&tab, 10) / error(&tab, 20)).log2();
            assert!(
                (order - tab.order as f64).abs() < 0.3,
                "{}: observed order {order}",
                tab.name
            );
        }
    }

    #[test]
    fn consistent_tableaux() {
        for tab in [Tableau::rk4(), Tableau::dopri5()] {
            assert!((tab.b.iter().sum::<f64>() - 1.0).abs() < 1e-15);
            for (row, c) in tab.a.iter().zip(&tab.c) {
                assert!((row.iter().sum::<f64>() - c).abs() < 1e-15);
            }
        }
    }
}
