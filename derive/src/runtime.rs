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
    use nalgebra::{
        allocator::Allocator, DMatrix, DVector, DefaultAllocator, DimName, OMatrix, OVector, SMatrix,
        SVector,
    };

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

    /// [`check_finite`] with its common case, every value finite, inlined into the caller:
    /// for the functions where the call itself is a measurable part of their time.
    #[inline(always)]
    pub fn check_finite_inline<const N: usize>(
        names: &[&'static str; N],
        values: [f64; N],
    ) -> Result<(), EomError> {
        if values.iter().fold(true, |all, v| all & v.is_finite()) {
            Ok(())
        } else {
            check_finite(names, values)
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

    /// The partial derivatives of the residual `r = M q'' + c - f` at one state, as
    /// [`Jacobians`] but in the model's dimensions (N coordinates, NS prescribed motions, NU
    /// inputs), without the heap: what the generated `jacobians_static` functions compute
    /// and [`linearize_static`] takes.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct StaticJacobians<const N: usize, const NS: usize, const NU: usize> {
        /// M.
        pub m: SMatrix<f64, N, N>,
        /// c - f.
        pub c_minus_f: SVector<f64, N>,
        /// d(c - f)/dq.
        pub q: SMatrix<f64, N, N>,
        /// d(c - f)/dq'.
        pub q_d: SMatrix<f64, N, N>,
        /// d(c - f)/ds, /ds', /ds''.
        pub s: [SMatrix<f64, N, NS>; 3],
        /// d(c - f)/du: minus the input matrix.
        pub u: SMatrix<f64, N, NU>,
        /// dM/dq_k for each coordinate k.
        pub m_q: [SMatrix<f64, N, N>; N],
        /// dM/ds_k for each prescribed motion k.
        pub m_s: [SMatrix<f64, N, N>; NS],
    }

    impl<const N: usize, const NS: usize, const NU: usize> From<StaticJacobians<N, NS, NU>>
        for Jacobians
    {
        fn from(j: StaticJacobians<N, NS, NU>) -> Self {
            let dynamic = |m: &[f64], cols: usize| DMatrix::from_column_slice(N, cols, m);
            Jacobians {
                m: dynamic(j.m.as_slice(), N),
                c_minus_f: DVector::from_column_slice(j.c_minus_f.as_slice()),
                q: dynamic(j.q.as_slice(), N),
                q_d: dynamic(j.q_d.as_slice(), N),
                s: j.s.map(|s| dynamic(s.as_slice(), NS)),
                u: dynamic(j.u.as_slice(), NU),
                m_q: j.m_q.iter().map(|m| dynamic(m.as_slice(), N)).collect(),
                m_s: j.m_s.iter().map(|m| dynamic(m.as_slice(), N)).collect(),
            }
        }
    }

    /// The linearization of `M q'' + c = f` about a state with every coordinate moving, in
    /// the model's dimensions and without the heap: the accelerations and their
    /// derivatives, which are the lower rows of [`Linearization`]'s A, B and E (the upper
    /// rows, d q'/d(q, q', u, s), are (0, I) and zeros). [`Linearization::from`] assembles
    /// them.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct StaticLinearization<const N: usize, const NS: usize, const NU: usize> {
        /// The accelerations q''.
        pub q_dd: SVector<f64, N>,
        /// d q''/dq: the lower left of A.
        pub q_dd_q: SMatrix<f64, N, N>,
        /// d q''/dq': the lower right of A.
        pub q_dd_q_d: SMatrix<f64, N, N>,
        /// d q''/du: the lower rows of B.
        pub q_dd_u: SMatrix<f64, N, NU>,
        /// d q''/ds, /ds', /ds'': the lower rows of E.
        pub q_dd_s: [SMatrix<f64, N, NS>; 3],
    }

    impl<const N: usize, const NS: usize, const NU: usize> From<StaticLinearization<N, NS, NU>>
        for Linearization
    {
        fn from(l: StaticLinearization<N, NS, NU>) -> Self {
            // Each matrix written once, column by column: (0, I) over the lower rows of A,
            // zeros over those of B and E.
            let a = DMatrix::from_fn(2 * N, 2 * N, |r, c| match (r < N, c < N) {
                (true, _) => if c == N + r { 1.0 } else { 0.0 },
                (false, true) => l.q_dd_q[(r - N, c)],
                (false, false) => l.q_dd_q_d[(r - N, c - N)],
            });
            let lower = |d: &[f64], cols: usize| {
                DMatrix::from_fn(2 * N, cols, |r, c| if r < N { 0.0 } else { d[c * N + r - N] })
            };
            Linearization {
                coordinates: (0..N).collect(),
                a,
                b: lower(l.q_dd_u.as_slice(), NU),
                e: l.q_dd_s.map(|e| lower(e.as_slice(), NS)),
                q_dd: DVector::from_column_slice(l.q_dd.as_slice()),
            }
        }
    }

    /// M = L D L^T of a statically sized M, with the checks of [`solve_mass_matrix_dyn`],
    /// for solving many right-hand sides with one factorization (see
    /// [`accelerations_static`]).
    #[derive(Clone, Copy, Debug)]
    pub struct StaticFactor<const N: usize> {
        /// L below the diagonal (unit diagonal implied), D on it.
        l: SMatrix<f64, N, N>,
        inv_d: SVector<f64, N>,
    }

    impl<const N: usize> StaticFactor<N> {
        /// The factorization of a finite M, or the error of [`solve_mass_matrix_dyn`]; the
        /// same operations in the same order, so the same bits.
        #[inline(always)]
        fn new(
            m: &SMatrix<f64, N, N>,
            model: &'static str,
            condition: &'static str,
        ) -> Result<Self, EomError> {
            let singular = EomError::SingularMassMatrix { model, condition };
            let mut l = *m;
            let mut inv_d = SVector::<f64, N>::zeros();
            for j in 0..N {
                let mut d = m[(j, j)];
                for k in 0..j {
                    d -= l[(j, k)] * l[(j, k)] * l[(k, k)];
                }
                if d.is_nan() || d <= 0.0 {
                    return Err(singular);
                }
                l[(j, j)] = d;
                inv_d[j] = 1.0 / d;
                for i in j + 1..N {
                    let mut v = m[(i, j)];
                    for k in 0..j {
                        v -= l[(i, k)] * l[(j, k)] * l[(k, k)];
                    }
                    l[(i, j)] = v * inv_d[j];
                }
            }
            let largest = (0..N).map(|i| l[(i, i)]).fold(0.0, f64::max);
            if (0..N).any(|i| l[(i, i)] <= 1e-12 * largest) {
                return Err(singular);
            }
            Ok(StaticFactor { l, inv_d })
        }

        /// Solves `M X = B` in place for the C right-hand sides in the columns of `x`, with
        /// the operations of [`solve_mass_matrix_dyn`] in its order (the columns are
        /// independent: compiled with the lanes, they become vector operations).
        #[inline(always)]
        fn solve_columns<const C: usize>(&self, x: &mut SMatrix<f64, N, C>) {
            let l = &self.l;
            for c in 0..C {
                for i in 0..N {
                    for k in 0..i {
                        x[(i, c)] -= l[(i, k)] * x[(k, c)];
                    }
                }
                for i in 0..N {
                    x[(i, c)] *= self.inv_d[i];
                }
                for i in (0..N).rev() {
                    for k in i + 1..N {
                        x[(i, c)] -= l[(k, i)] * x[(k, c)];
                    }
                }
            }
        }
    }

    /// dr/dz = d(c - f)/dz + (dM/dz) q'' over the columns z of `base`; `dm[c]` is dM/dz_c
    /// where M depends on z_c (none: `dm` empty).
    #[inline(always)]
    fn with_mass_terms<const N: usize, const C: usize>(
        base: &SMatrix<f64, N, C>,
        dm: &[SMatrix<f64, N, N>],
        q_dd: &SVector<f64, N>,
    ) -> SMatrix<f64, N, C> {
        let mut r = *base;
        for (c, d) in dm.iter().enumerate().take(C) {
            for a in 0..N {
                let mut v = r[(a, c)];
                for b in 0..N {
                    v += d[(a, b)] * q_dd[b];
                }
                r[(a, c)] = v;
            }
        }
        r
    }

    /// Whether every entry is finite, in one pass without branches.
    #[inline(always)]
    fn all_finite(values: &[f64]) -> bool {
        values.iter().fold(true, |all, v| all & v.is_finite())
    }

    /// q'' solving `M q'' = f - c` for a statically sized M, and the factorization of M for
    /// the right-hand sides of the derivatives ([`linearize_columns`]): the checks,
    /// operations and errors of the first solve of [`linearize`].
    #[inline(always)]
    pub fn accelerations_static<const N: usize>(
        m: SMatrix<f64, N, N>,
        c_minus_f: SVector<f64, N>,
        model: &'static str,
        condition: &'static str,
    ) -> Result<(StaticFactor<N>, SVector<f64, N>), EomError> {
        check_result(m.as_slice(), model, "the mass matrix M")?;
        let rhs = -c_minus_f;
        check_result(rhs.as_slice(), model, "the right-hand side")?;
        let factor = StaticFactor::new(&m, model, condition)?;
        let mut q_dd = rhs;
        factor.solve_columns(&mut q_dd);
        check_result(q_dd.as_slice(), model, "the solution of M X = B")?;
        Ok((factor, q_dd))
    }

    /// -M^-1 dr for one block of right-hand sides dr/dz, with the checks of
    /// [`solve_mass_matrix_dyn`] (of dr, then of the solution).
    #[inline(always)]
    fn solved_block<const N: usize, const C: usize>(
        factor: &StaticFactor<N>,
        dr: SMatrix<f64, N, C>,
        model: &'static str,
    ) -> Result<SMatrix<f64, N, C>, EomError> {
        check_result(dr.as_slice(), model, "the right-hand side")?;
        let mut x = dr;
        factor.solve_columns(&mut x);
        check_result(x.as_slice(), model, "the solution of M X = B")?;
        Ok(negated_columns(&x, 0))
    }

    /// [`linearize`] with nothing held, in the model's dimensions and without the heap: the
    /// same operations in the same order, so the same bits and the same errors, with M
    /// factored once.
    pub fn linearize_static<const N: usize, const NS: usize, const NU: usize>(
        j: &StaticJacobians<N, NS, NU>,
        model: &'static str,
        condition: &'static str,
    ) -> Result<StaticLinearization<N, NS, NU>, EomError> {
        let (factor, q_dd) = accelerations_static(j.m, j.c_minus_f, model, condition)?;
        let dr_q = with_mass_terms(&j.q, &j.m_q, &q_dd);
        let dr_s = with_mass_terms(&j.s[0], &j.m_s, &q_dd);
        // In the order in which linearize solves them.
        let q_dd_q = solved_block(&factor, dr_q, model)?;
        let q_dd_q_d = solved_block(&factor, j.q_d, model)?;
        let q_dd_u = solved_block(&factor, j.u, model)?;
        let q_dd_s = [
            solved_block(&factor, dr_s, model)?,
            solved_block(&factor, j.s[1], model)?,
            solved_block(&factor, j.s[2], model)?,
        ];
        Ok(StaticLinearization { q_dd, q_dd_q, q_dd_q_d, q_dd_u, q_dd_s })
    }

    /// The error of [`linearize_static`] for jacobians where [`linearize_columns`] found a
    /// solution that is not finite: the generated code computes them again for it, so that
    /// the common case need not keep its right-hand sides.
    #[cold]
    #[inline(never)]
    pub fn linearization_error<const N: usize, const NS: usize, const NU: usize>(
        jacobians: StaticJacobians<N, NS, NU>,
        model: &'static str,
        condition: &'static str,
    ) -> EomError {
        match linearize_static(&jacobians, model, condition) {
            Err(e) => e,
            Ok(_) => EomError::Overflow { model, quantity: "the solution of M X = B" },
        }
    }

    /// Columns `col..col + C` of `x`, negated: one block of d q''/dz.
    #[inline(always)]
    fn negated_columns<const N: usize, const C: usize, const W: usize>(
        x: &SMatrix<f64, N, W>,
        col: usize,
    ) -> SMatrix<f64, N, C> {
        let mut out = SMatrix::<f64, N, C>::zeros();
        for c in 0..C {
            for i in 0..N {
                out[(i, c)] = -x[(i, col + c)];
            }
        }
        out
    }

    /// The derivatives d q''/dz = -M^-1 dr/dz, given the factorization of M and q'' of
    /// [`accelerations_static`] and the W = 2N + NU + 3NS right-hand sides dr/dz as the
    /// columns of `dr` (z = q, q', u, s, s', s'' in turn): per right-hand side the
    /// operations of [`linearize`] in its order, solved side by side. None where the
    /// solution is not all finite (a non-finite right-hand side gives a non-finite
    /// solution): [`linearization_error`] then gives the error.
    #[inline(always)]
    pub fn linearize_columns<const N: usize, const NS: usize, const NU: usize, const W: usize>(
        factor: &StaticFactor<N>,
        q_dd: SVector<f64, N>,
        dr: SMatrix<f64, N, W>,
    ) -> Option<StaticLinearization<N, NS, NU>> {
        const { assert!(W == 2 * N + NU + 3 * NS, "W counts the right-hand sides") };
        let mut x = dr;
        factor.solve_columns(&mut x);
        if !all_finite(x.as_slice()) {
            return None;
        }
        let s = 2 * N + NU;
        Some(StaticLinearization {
            q_dd,
            q_dd_q: negated_columns(&x, 0),
            q_dd_q_d: negated_columns(&x, N),
            q_dd_u: negated_columns(&x, 2 * N),
            q_dd_s: [
                negated_columns(&x, s),
                negated_columns(&x, s + NS),
                negated_columns(&x, s + 2 * NS),
            ],
        })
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

    /// SplitMix64 in [-1, 1): reproducible test values.
    struct Rng(u64);

    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^= z >> 31;
            2.0 * (z >> 11) as f64 / (1u64 << 53) as f64 - 1.0
        }

        fn matrix<const R: usize, const C: usize>(&mut self) -> SMatrix<f64, R, C> {
            SMatrix::from_fn(|_, _| self.next())
        }
    }

    /// Random jacobians with a symmetric positive definite M of varied scale (B B^T plus a
    /// diagonal) and some exact zeros, as a model's structural zeros.
    fn random_jacobians<const N: usize, const NS: usize, const NU: usize>(
        rng: &mut Rng,
    ) -> StaticJacobians<N, NS, NU> {
        let b = rng.matrix::<N, N>();
        let scale = SVector::<f64, N>::from_fn(|i, _| 10f64.powi(i as i32));
        let mut m = b * b.transpose() + SMatrix::<f64, N, N>::identity() * 0.1;
        for i in 0..N {
            for k in 0..N {
                m[(i, k)] *= scale[i] * scale[k];
            }
        }
        let mut j = StaticJacobians {
            m,
            c_minus_f: rng.matrix(),
            q: rng.matrix(),
            q_d: rng.matrix(),
            s: [rng.matrix(), rng.matrix(), rng.matrix()],
            u: rng.matrix(),
            m_q: [(); N].map(|_| rng.matrix()),
            m_s: [(); NS].map(|_| rng.matrix()),
        };
        j.m_q[0] = SMatrix::zeros();
        j.q_d[(0, 0)] = 0.0;
        j
    }

    /// The right-hand sides dr/dz as the columns [`linearize_columns`] takes (as the
    /// generated code writes them): z = q, q', u, s, s', s'' with the mass terms.
    fn columns<const N: usize, const NS: usize, const NU: usize, const W: usize>(
        j: &StaticJacobians<N, NS, NU>,
        q_dd: &SVector<f64, N>,
    ) -> SMatrix<f64, N, W> {
        let dr_q = with_mass_terms(&j.q, &j.m_q, q_dd);
        let dr_s = with_mass_terms(&j.s[0], &j.m_s, q_dd);
        let blocks: [&[f64]; 6] = [
            dr_q.as_slice(),
            j.q_d.as_slice(),
            j.u.as_slice(),
            dr_s.as_slice(),
            j.s[1].as_slice(),
            j.s[2].as_slice(),
        ];
        SMatrix::from_iterator(blocks.into_iter().flatten().copied())
    }

    /// The column path: accelerations_static, then linearize_columns (None on a solution
    /// that is not finite, then linearization_error).
    fn by_columns<const N: usize, const NS: usize, const NU: usize, const W: usize>(
        j: &StaticJacobians<N, NS, NU>,
        condition: &'static str,
    ) -> Result<StaticLinearization<N, NS, NU>, EomError> {
        let (factor, q_dd) = accelerations_static(j.m, j.c_minus_f, "t", condition)?;
        linearize_columns(&factor, q_dd, columns::<N, NS, NU, W>(j, &q_dd))
            .ok_or_else(|| linearization_error(*j, "t", condition))
    }

    fn bits(l: &Linearization) -> Vec<u64> {
        let mut v: Vec<f64> = l.a.iter().chain(l.b.iter()).copied().collect();
        for e in &l.e {
            v.extend(e.iter());
        }
        v.extend(l.q_dd.iter());
        v.into_iter().map(f64::to_bits).collect()
    }

    /// Both static paths give the dynamic path's bits, for random jacobians.
    fn static_is_dynamic<const N: usize, const NS: usize, const NU: usize, const W: usize>(
        seed: u64,
    ) {
        let mut rng = Rng(seed);
        for _ in 0..200 {
            let j = random_jacobians::<N, NS, NU>(&mut rng);
            let want = linearize(&Jacobians::from(j), &[false; N], "t", "never").unwrap();
            let got = Linearization::from(linearize_static(&j, "t", "never").unwrap());
            let cols = Linearization::from(by_columns::<N, NS, NU, W>(&j, "never").unwrap());
            for l in [&got, &cols] {
                assert_eq!(l.coordinates, want.coordinates);
                assert_eq!((l.a.shape(), l.b.shape()), (want.a.shape(), want.b.shape()));
                for (g, w) in l.e.iter().zip(&want.e) {
                    assert_eq!(g.shape(), w.shape());
                }
                assert_eq!(bits(l), bits(&want));
            }
        }
    }

    #[test]
    fn linearize_static_gives_the_bits_of_linearize() {
        static_is_dynamic::<3, 3, 1, 16>(1);
        static_is_dynamic::<3, 7, 1, 28>(2);
        static_is_dynamic::<2, 3, 0, 13>(3);
        static_is_dynamic::<1, 0, 2, 4>(4);
        static_is_dynamic::<5, 1, 3, 16>(5);
    }

    #[test]
    fn linearize_static_gives_the_errors_of_linearize() {
        let mut rng = Rng(6);
        let base = random_jacobians::<3, 2, 1>(&mut rng);
        let both = |j: StaticJacobians<3, 2, 1>| {
            let want = linearize(&Jacobians::from(j), &[false; 3], "t", "cond").unwrap_err();
            assert_eq!(linearize_static(&j, "t", "cond").unwrap_err(), want);
            assert_eq!(by_columns::<3, 2, 1, 13>(&j, "cond").unwrap_err(), want);
            want
        };
        let mut j = base;
        j.m[(2, 2)] = -1.0;
        assert!(matches!(both(j), EomError::SingularMassMatrix { .. }));
        let mut j = base;
        j.m[(1, 1)] *= 1e-20;
        j.m[(0, 1)] = 0.0;
        j.m[(1, 0)] = 0.0;
        j.m[(1, 2)] = 0.0;
        j.m[(2, 1)] = 0.0;
        assert!(matches!(both(j), EomError::SingularMassMatrix { .. }));
        let mut j = base;
        j.m[(0, 2)] = f64::NAN;
        assert!(matches!(
            both(j),
            EomError::Overflow {
                quantity: "the mass matrix M",
                ..
            }
        ));
        // Each right-hand side, in the order linearize solves them.
        let mut j = base;
        j.c_minus_f[1] = f64::INFINITY;
        assert!(matches!(
            both(j),
            EomError::Overflow {
                quantity: "the right-hand side",
                ..
            }
        ));
        for k in 0..6 {
            let mut j = base;
            match k {
                0 => j.q[(1, 0)] = f64::INFINITY,
                1 => j.q_d[(2, 1)] = f64::NAN,
                2 => j.u[(0, 0)] = f64::INFINITY,
                3 => j.m_s[1][(1, 1)] = f64::INFINITY,
                4 => j.s[1][(2, 1)] = f64::NAN,
                _ => j.s[2][(0, 0)] = f64::INFINITY,
            }
            assert!(
                matches!(
                    both(j),
                    EomError::Overflow {
                        quantity: "the right-hand side",
                        ..
                    }
                ),
                "{k}"
            );
        }
        // A finite right-hand side whose solution overflows.
        let mut j = base;
        j.m = SMatrix::identity() * 1e-300;
        j.q_d[(0, 0)] = 1e300;
        assert!(matches!(
            both(j),
            EomError::Overflow {
                quantity: "the solution of M X = B",
                ..
            }
        ));
        // The solution of d/dq overflows before the right-hand side of d/ds'' is checked.
        let mut j = base;
        j.m = SMatrix::identity() * 1e-300;
        j.q[(1, 1)] = 1e300;
        j.s[2][(0, 1)] = f64::NAN;
        assert!(matches!(
            both(j),
            EomError::Overflow {
                quantity: "the solution of M X = B",
                ..
            }
        ));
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
