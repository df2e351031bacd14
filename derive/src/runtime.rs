//! The runtime written into every generated crate (as its `common.rs`): the error type, the
//! finite checks, the solve of `M q'' = f - c`, and the [`Model`] trait that gives every
//! generated model one interface (its quantities, accelerations, energies, linearization).
//!
//! The items are written once, inside [`runtime!`]: they are compiled and tested here and
//! [`runtime_tokens`] returns the same items for emission, so what is tested is what is
//! emitted.

/// Defines the runtime's items and, beside them, [`runtime_tokens`] returning them as tokens.
macro_rules! runtime {
    ($($t:tt)*) => {
        $($t)*

        /// The runtime's items as tokens, for emission into generated code: the same items
        /// that are compiled and tested here.
        pub fn runtime_tokens() -> proc_macro2::TokenStream {
            quote::quote! { $($t)* }
        }
    };
}

runtime! {
    use nalgebra::{allocator::Allocator, DMatrix, DVector, DefaultAllocator, DimName, OMatrix, OVector};

    /// A named quantity of a model: a parameter, coordinate, prescribed motion or input.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub struct Quantity {
        /// The name, as in the model's structs (`theta`, `m_p`).
        pub name: &'static str,
        /// Its unit (`rad`, `kg`); rates and accelerations are per second and per second
        /// squared.
        pub unit: &'static str,
        /// What it is.
        pub doc: &'static str,
    }

    /// Why the equations of motion could not be evaluated or solved.
    #[derive(Clone, Debug, PartialEq)]
    pub enum EomError {
        /// An input (parameter, state, prescribed motion or input) is NaN or infinite.
        NonFinite {
            /// The name of the input, as in the model's structs.
            name: &'static str,
            /// Its value.
            value: f64,
        },
        /// The mass matrix is singular or not positive definite.
        SingularMassMatrix {
            /// The model.
            model: &'static str,
            /// Where the model's mass matrix is singular, as the model states it.
            condition: &'static str,
        },
        /// A finite input gave a result too large for a double (`M`, `c`, `f` or `q''`):
        /// the state is far outside the range the model is meant for.
        Overflow {
            /// The model.
            model: &'static str,
            /// What overflowed.
            quantity: &'static str,
        },
        /// A slice of the wrong length was passed through [`Model`].
        Dimension {
            /// The model.
            model: &'static str,
            /// Which argument.
            what: &'static str,
            /// The length the model needs.
            expected: usize,
            /// The length given.
            got: usize,
        },
        /// A parameter name the model does not have.
        UnknownParameter {
            /// The model.
            model: &'static str,
            /// The name given.
            name: String,
        },
    }

    impl std::fmt::Display for EomError {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            match self {
                EomError::NonFinite { name, value } => {
                    write!(f, "input `{name}` is not finite ({value})")
                }
                EomError::SingularMassMatrix { model, condition } => write!(
                    f,
                    "the mass matrix of model `{model}` is singular or not positive definite \
                     ({condition})"
                ),
                EomError::Overflow { model, quantity } => write!(
                    f,
                    "{quantity} of model `{model}` overflows: the state or the prescribed \
                     motion is far outside the model's range"
                ),
                EomError::Dimension { model, what, expected, got } => write!(
                    f,
                    "model `{model}` takes {expected} values for `{what}`, got {got}"
                ),
                EomError::UnknownParameter { model, name } => {
                    write!(f, "model `{model}` has no parameter `{name}`")
                }
            }
        }
    }

    impl std::error::Error for EomError {}

    /// `Err` naming the first of `values` that is NaN or infinite. The common case, all
    /// finite, is one pass without branches.
    #[inline]
    pub fn check_finite<const N: usize>(
        names: &[&'static str; N],
        values: [f64; N],
    ) -> Result<(), EomError> {
        if values.iter().fold(true, |all, v| all & v.is_finite()) {
            return Ok(());
        }
        match names.iter().zip(values).find(|(_, v)| !v.is_finite()) {
            Some((name, value)) => Err(EomError::NonFinite { name, value }),
            None => Ok(()),
        }
    }

    /// `Err(Overflow)` when any entry of `values` is not finite.
    #[inline]
    pub fn check_result(
        values: &[f64],
        model: &'static str,
        quantity: &'static str,
    ) -> Result<(), EomError> {
        if values.iter().fold(true, |all, v| all & v.is_finite()) {
            Ok(())
        } else {
            Err(EomError::Overflow { model, quantity })
        }
    }

    /// Solve `M x = rhs` by the square-root-free Cholesky factorization M = L D L^T, after
    /// checking that M and rhs are finite (else [`EomError::Overflow`]: their inputs were
    /// checked to be finite). M is rejected as singular when a pivot of D is not positive or
    /// falls below 1e-12 of the largest: where a whole row of M vanishes with one factor
    /// (cos(theta) = 0 for a pendulum), each pivot must be compared with the others, not
    /// with its own row.
    pub fn solve_mass_matrix<N: DimName>(
        m: OMatrix<f64, N, N>,
        rhs: OVector<f64, N>,
        model: &'static str,
        condition: &'static str,
    ) -> Result<OVector<f64, N>, EomError>
    where
        DefaultAllocator: Allocator<N, N> + Allocator<N>,
    {
        check_result(m.as_slice(), model, "the mass matrix M")?;
        check_result(rhs.as_slice(), model, "the bias c or the forces f")?;
        let n = m.nrows();
        // L below the diagonal (unit diagonal implied), D on it, 1 / D beside: one
        // division per pivot.
        let mut l = m.clone();
        let mut inv_d = OVector::<f64, N>::zeros();
        let singular = EomError::SingularMassMatrix { model, condition };
        for j in 0..n {
            let mut d = m[(j, j)];
            for k in 0..j {
                d -= l[(j, k)] * l[(j, k)] * l[(k, k)];
            }
            if d.is_nan() || d <= 0.0 {
                return Err(singular);
            }
            l[(j, j)] = d;
            inv_d[j] = 1.0 / d;
            for i in j + 1..n {
                let mut v = m[(i, j)];
                for k in 0..j {
                    v -= l[(i, k)] * l[(j, k)] * l[(k, k)];
                }
                l[(i, j)] = v * inv_d[j];
            }
        }
        let largest = (0..n).map(|i| l[(i, i)]).fold(0.0, f64::max);
        if (0..n).any(|i| l[(i, i)] <= 1e-12 * largest) {
            return Err(singular);
        }
        // L y = rhs, then D z = y, then L^T x = z, in place.
        let mut x = rhs;
        for i in 0..n {
            for k in 0..i {
                x[i] -= l[(i, k)] * x[k];
            }
        }
        for i in 0..n {
            x[i] *= inv_d[i];
        }
        for i in (0..n).rev() {
            for k in i + 1..n {
                x[i] -= l[(k, i)] * x[k];
            }
        }
        check_result(x.as_slice(), model, "the accelerations q''")?;
        Ok(x)
    }

    /// Solve `M X = B` for a dynamic symmetric M (row-major order is irrelevant: M is
    /// symmetric) and several right-hand sides, with the same factorization, checks and
    /// errors as [`solve_mass_matrix`].
    pub fn solve_mass_matrix_dyn(
        m: &DMatrix<f64>,
        b: &DMatrix<f64>,
        model: &'static str,
        condition: &'static str,
    ) -> Result<DMatrix<f64>, EomError> {
        check_result(m.as_slice(), model, "the mass matrix M")?;
        check_result(b.as_slice(), model, "the right-hand side")?;
        let n = m.nrows();
        let singular = EomError::SingularMassMatrix { model, condition };
        let mut l = m.clone();
        let mut inv_d = DVector::<f64>::zeros(n);
        for j in 0..n {
            let mut d = m[(j, j)];
            for k in 0..j {
                d -= l[(j, k)] * l[(j, k)] * l[(k, k)];
            }
            if d.is_nan() || d <= 0.0 {
                return Err(singular);
            }
            l[(j, j)] = d;
            inv_d[j] = 1.0 / d;
            for i in j + 1..n {
                let mut v = m[(i, j)];
                for k in 0..j {
                    v -= l[(i, k)] * l[(j, k)] * l[(k, k)];
                }
                l[(i, j)] = v * inv_d[j];
            }
        }
        let largest = (0..n).map(|i| l[(i, i)]).fold(0.0, f64::max);
        if (0..n).any(|i| l[(i, i)] <= 1e-12 * largest) {
            return Err(singular);
        }
        let mut x = b.clone();
        for c in 0..x.ncols() {
            for i in 0..n {
                for k in 0..i {
                    x[(i, c)] -= l[(i, k)] * x[(k, c)];
                }
            }
            for i in 0..n {
                x[(i, c)] *= inv_d[i];
            }
            for i in (0..n).rev() {
                for k in i + 1..n {
                    x[(i, c)] -= l[(k, i)] * x[(k, c)];
                }
            }
        }
        check_result(x.as_slice(), model, "the solution of M X = B")?;
        Ok(x)
    }

    /// The linearization of `M q'' + c = f` about a state, for the coordinates that move
    /// (all of them, or those not held): with x = (q, q'),
    /// `x' = a x + b u + e[0] s + e[1] s' + e[2] s''` to first order in the deviations, where
    /// s, s', s'' are the prescribed motions, their rates and accelerations.
    #[derive(Clone, Debug, PartialEq)]
    pub struct Linearization {
        /// Indices of the coordinates that move, in order: the state is (q_i, q_i') for them.
        pub coordinates: Vec<usize>,
        /// d x' / d x: 2k x 2k for k moving coordinates.
        pub a: DMatrix<f64>,
        /// d x' / d u: 2k x (inputs).
        pub b: DMatrix<f64>,
        /// d x' / d s, d x' / d s', d x' / d s'': each 2k x (prescribed motions).
        pub e: [DMatrix<f64>; 3],
        /// The accelerations q'' at the state (of the moving coordinates).
        pub q_dd: DVector<f64>,
    }

    /// The partial derivatives of the residual `r = M q'' + c - f` at one state, as the
    /// generated `jacobians` functions compute them: everything [`linearize`] needs.
    #[derive(Clone, Debug, PartialEq)]
    pub struct Jacobians {
        /// M (n x n).
        pub m: DMatrix<f64>,
        /// c - f (n).
        pub c_minus_f: DVector<f64>,
        /// d(c - f)/dq, d(c - f)/dq' (n x n each).
        pub q: DMatrix<f64>,
        /// See [`Jacobians::q`].
        pub q_d: DMatrix<f64>,
        /// d(c - f)/ds, /ds', /ds'' (n x prescribed each).
        pub s: [DMatrix<f64>; 3],
        /// d(c - f)/du (n x inputs): minus the input matrix.
        pub u: DMatrix<f64>,
        /// dM/dq_k for each coordinate k (n x n each).
        pub m_q: Vec<DMatrix<f64>>,
        /// dM/ds_k for each prescribed motion k (n x n each).
        pub m_s: Vec<DMatrix<f64>>,
    }

    /// A, B and E from the residual's partial derivatives, for the coordinates not `held`
    /// (held coordinates keep q_i' = q_i'' = 0: their rows and columns drop out, which is
    /// exactly the model with those coordinates fixed). The accelerations q'' of the moving
    /// coordinates solve M q'' = f - c; then d q''/dz = -M^{-1} (dr/dz) with
    /// dr/dz = d(c - f)/dz + (dM/dz) q'' for every variable z.
    pub fn linearize(
        j: &Jacobians,
        held: &[bool],
        model: &'static str,
        condition: &'static str,
    ) -> Result<Linearization, EomError> {
        let n = j.m.nrows();
        if held.len() != n {
            return Err(EomError::Dimension { model, what: "held", expected: n, got: held.len() });
        }
        let free: Vec<usize> = (0..n).filter(|&i| !held[i]).collect();
        let k = free.len();
        let (ns, nu) = (j.s[0].ncols(), j.u.ncols());
        let m = DMatrix::from_fn(k, k, |a, b| j.m[(free[a], free[b])]);
        let rhs = DMatrix::from_fn(k, 1, |a, _| -j.c_minus_f[free[a]]);
        let q_dd = solve_mass_matrix_dyn(&m, &rhs, model, condition)?.column(0).into_owned();
        // dr/dz for the moving rows, over the columns of z.
        let with_m = |base: &DMatrix<f64>, dm: &[DMatrix<f64>], cols: &[usize]| {
            DMatrix::from_fn(k, cols.len(), |a, c| {
                let mut v = base[(free[a], cols[c])];
                if let Some(d) = dm.get(cols[c]) {
                    for (b, &fb) in free.iter().enumerate() {
                        v += d[(free[a], fb)] * q_dd[b];
                    }
                }
                v
            })
        };
        let all_s: Vec<usize> = (0..ns).collect();
        let all_u: Vec<usize> = (0..nu).collect();
        let dr_q = with_m(&j.q, &j.m_q, &free);
        let dr_qd = with_m(&j.q_d, &[], &free);
        let dr_s = [
            with_m(&j.s[0], &j.m_s, &all_s),
            with_m(&j.s[1], &[], &all_s),
            with_m(&j.s[2], &[], &all_s),
        ];
        let dr_u = with_m(&j.u, &[], &all_u);
        let solve = |dr: &DMatrix<f64>| -> Result<DMatrix<f64>, EomError> {
            Ok(-solve_mass_matrix_dyn(&m, dr, model, condition)?)
        };
        let (d_q, d_qd) = (solve(&dr_q)?, solve(&dr_qd)?);
        let mut a = DMatrix::zeros(2 * k, 2 * k);
        for i in 0..k {
            a[(i, k + i)] = 1.0;
            for c in 0..k {
                a[(k + i, c)] = d_q[(i, c)];
                a[(k + i, k + c)] = d_qd[(i, c)];
            }
        }
        let lower = |d: DMatrix<f64>| {
            let mut out = DMatrix::zeros(2 * k, d.ncols());
            out.rows_mut(k, k).copy_from(&d);
            out
        };
        let b = lower(solve(&dr_u)?);
        let [s0, s1, s2] = dr_s;
        let e = [lower(solve(&s0)?), lower(solve(&s1)?), lower(solve(&s2)?)];
        Ok(Linearization { coordinates: free, a, b, e, q_dd })
    }

    /// The one interface of every generated model: what it is made of and what it computes,
    /// over slices, so that a simulator, a linear analysis or a controller works for any
    /// model. Slices are checked for length ([`EomError::Dimension`]) and inputs for being
    /// finite ([`EomError::NonFinite`]).
    ///
    /// `s` holds, for each prescribed motion in the order of [`Model::prescribed`], its value,
    /// rate and acceleration: `[s_1, s_1', s_1'', s_2, ...]`.
    pub trait Model: std::fmt::Debug + Send + Sync {
        /// The model's name (its module).
        fn name(&self) -> &'static str;
        /// The constants.
        fn parameters(&self) -> &'static [Quantity];
        /// The generalized coordinates q.
        fn coordinates(&self) -> &'static [Quantity];
        /// The prescribed motions.
        fn prescribed(&self) -> &'static [Quantity];
        /// The inputs.
        fn inputs(&self) -> &'static [Quantity];
        /// Where the mass matrix is singular, as the model states it.
        fn singular(&self) -> &'static str;
        /// The regularity conditions as formulas: functions that vanish where the mass
        /// matrix is singular.
        fn regularity_conditions(&self) -> &'static [&'static str];
        /// The values of the regularity conditions at (q, s): the equations hold while none
        /// of them changes sign.
        fn regularity(&self, q: &[f64], s: &[f64], g: &mut [f64]) -> Result<(), EomError>;
        /// The value of parameter `name`.
        fn parameter(&self, name: &str) -> Option<f64>;
        /// Sets parameter `name`.
        fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), EomError>;
        /// M (row-major, n x n) and c.
        fn mass_matrix_and_bias(
            &self,
            q: &[f64],
            q_d: &[f64],
            s: &[f64],
            m: &mut [f64],
            c: &mut [f64],
        ) -> Result<(), EomError>;
        /// The generalized forces f.
        fn generalized_forces(
            &self,
            q: &[f64],
            q_d: &[f64],
            s: &[f64],
            u: &[f64],
            f: &mut [f64],
        ) -> Result<(), EomError>;
        /// q'' solving `M q'' = f - c`.
        fn accelerations(
            &self,
            q: &[f64],
            q_d: &[f64],
            s: &[f64],
            u: &[f64],
            q_dd: &mut [f64],
        ) -> Result<(), EomError>;
        /// The kinetic and the potential energy.
        fn energies(&self, q: &[f64], q_d: &[f64], s: &[f64]) -> Result<(f64, f64), EomError>;
        /// The value of the dissipation function D (zero for a model without one).
        fn dissipation(&self, q: &[f64], q_d: &[f64], s: &[f64]) -> Result<f64, EomError>;
        /// The partial derivatives of `M q'' + c - f` at a state, derived symbolically.
        fn jacobians(
            &self,
            q: &[f64],
            q_d: &[f64],
            s: &[f64],
            u: &[f64],
        ) -> Result<Jacobians, EomError>;
        /// The linearization about a state, the coordinates marked in `held` kept still.
        fn linearization(
            &self,
            q: &[f64],
            q_d: &[f64],
            s: &[f64],
            u: &[f64],
            held: &[bool],
        ) -> Result<Linearization, EomError> {
            let n = self.coordinates().len();
            check_len(self.name(), "held", held.len(), n)?;
            check_len(self.name(), "q_d", q_d.len(), n)?;
            // Held coordinates stand still whatever `q_d` says for them, as in
            // `accelerations_held`.
            let still: Vec<f64> = (0..n).map(|i| if held[i] { 0.0 } else { q_d[i] }).collect();
            let j = self.jacobians(q, &still, s, u)?;
            linearize(&j, held, self.name(), self.singular())
        }
        /// q'' of the coordinates not `held`, the held ones kept still (q_i' = q_i'' = 0,
        /// whatever `q_d` says for them): the rows of the moving coordinates, solved.
        fn accelerations_held(
            &self,
            q: &[f64],
            q_d: &[f64],
            s: &[f64],
            u: &[f64],
            held: &[bool],
            q_dd: &mut [f64],
        ) -> Result<(), EomError> {
            let n = self.coordinates().len();
            check_len(self.name(), "held", held.len(), n)?;
            check_len(self.name(), "q_d", q_d.len(), n)?;
            check_len(self.name(), "q_dd", q_dd.len(), n)?;
            if !held.iter().any(|&h| h) {
                return self.accelerations(q, q_d, s, u, q_dd);
            }
            let still: Vec<f64> = (0..n).map(|i| if held[i] { 0.0 } else { q_d[i] }).collect();
            let mut m = vec![0.0; n * n];
            let mut c = vec![0.0; n];
            let mut f = vec![0.0; n];
            self.mass_matrix_and_bias(q, &still, s, &mut m, &mut c)?;
            self.generalized_forces(q, &still, s, u, &mut f)?;
            let free: Vec<usize> = (0..n).filter(|&i| !held[i]).collect();
            let k = free.len();
            let mm = DMatrix::from_fn(k, k, |a, b| m[free[a] * n + free[b]]);
            let rhs = DMatrix::from_fn(k, 1, |a, _| f[free[a]] - c[free[a]]);
            let x = solve_mass_matrix_dyn(&mm, &rhs, self.name(), self.singular())?;
            for (i, v) in q_dd.iter_mut().enumerate() {
                *v = 0.0;
                if let Some(a) = free.iter().position(|&fi| fi == i) {
                    *v = x[(a, 0)];
                }
            }
            Ok(())
        }
    }

    /// `Err(Dimension)` unless `got == expected`.
    #[inline]
    pub fn check_len(
        model: &'static str,
        what: &'static str,
        got: usize,
        expected: usize,
    ) -> Result<(), EomError> {
        if got == expected {
            Ok(())
        } else {
            Err(EomError::Dimension { model, what, expected, got })
        }
    }

    /// `Err(NonFinite)` naming the first entry of `values` that is not finite, by the
    /// `names` of its slot (`names[i % names.len()]` for prescribed triples).
    #[inline]
    pub fn check_finite_slice(names: &[&'static str], values: &[f64]) -> Result<(), EomError> {
        if values.iter().fold(true, |all, v| all & v.is_finite()) {
            return Ok(());
        }
        match names.iter().zip(values).find(|(_, v)| !v.is_finite()) {
            Some((name, &value)) => Err(EomError::NonFinite { name, value }),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Vector3};

    #[test]
    fn solve_matches_an_lu_solve() {
        let m = Matrix3::new(4.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 2.0);
        let rhs = Vector3::new(1.0, -2.0, 0.5);
        let x = solve_mass_matrix(m, rhs, "t", "never").unwrap();
        let want = m.lu().solve(&rhs).unwrap();
        assert!((x - want).norm() < 1e-14);
        let xd = solve_mass_matrix_dyn(
            &DMatrix::from_column_slice(3, 3, m.as_slice()),
            &DMatrix::from_column_slice(3, 1, rhs.as_slice()),
            "t",
            "never",
        )
        .unwrap();
        assert!((xd.column(0) - want).norm() < 1e-14);
    }

    #[test]
    fn singular_and_overflow_are_told_apart() {
        let singular = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0);
        let e = solve_mass_matrix(singular, Vector3::zeros(), "t", "z = 0").unwrap_err();
        assert_eq!(
            e,
            EomError::SingularMassMatrix {
                model: "t",
                condition: "z = 0"
            }
        );
        let ok = Matrix3::identity();
        let e = solve_mass_matrix(ok, Vector3::new(f64::INFINITY, 0.0, 0.0), "t", "z").unwrap_err();
        assert!(matches!(e, EomError::Overflow { .. }), "{e:?}");
        // A finite rhs whose solution overflows.
        let tiny = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0) * 1e-300;
        let e = solve_mass_matrix(tiny, Vector3::new(1e300, 0.0, 0.0), "t", "z").unwrap_err();
        assert!(
            matches!(
                e,
                EomError::Overflow {
                    quantity: "the accelerations q''",
                    ..
                }
            ),
            "{e:?}"
        );
    }

    #[test]
    fn linearize_a_pendulum_on_a_cart() {
        // x'' (M + m) + m l cos(th) th'' - m l sin(th) th'^2 = u, m l cos(th) x'' + m l^2 th''
        // + m g l sin(th) = 0, at th = 0: A's lower rows are known in closed form.
        let (mc, mp, l, g) = (3.0, 1.0, 2.0, 9.81);
        let m = DMatrix::from_row_slice(2, 2, &[mc + mp, mp * l, mp * l, mp * l * l]);
        let j = Jacobians {
            m: m.clone(),
            c_minus_f: DVector::zeros(2),
            q: DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, mp * g * l]),
            q_d: DMatrix::zeros(2, 2),
            s: [
                DMatrix::zeros(2, 0),
                DMatrix::zeros(2, 0),
                DMatrix::zeros(2, 0),
            ],
            u: DMatrix::from_row_slice(2, 1, &[-1.0, 0.0]),
            m_q: vec![DMatrix::zeros(2, 2), DMatrix::zeros(2, 2)],
            m_s: vec![],
        };
        let lin = linearize(&j, &[false, false], "cart", "never").unwrap();
        // th'' = -(mc + mp) g / (mc l) th, x'' = mp g / mc th.
        assert!((lin.a[(3, 1)] + (mc + mp) * g / (mc * l)).abs() < 1e-12);
        assert!((lin.a[(2, 1)] - mp * g / mc).abs() < 1e-12);
        assert!((lin.b[(2, 0)] - 1.0 / mc).abs() < 1e-12);
        assert!((lin.b[(3, 0)] + 1.0 / (mc * l)).abs() < 1e-12);
        // Cart held: the pendulum alone, th'' = -g / l th.
        let held = linearize(&j, &[true, false], "cart", "never").unwrap();
        assert_eq!(held.coordinates, vec![1]);
        assert!((held.a[(1, 0)] + g / l).abs() < 1e-12);
    }
}
