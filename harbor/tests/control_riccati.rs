//! The Riccati and Lyapunov solvers of `harbor::control` against closed forms, an
//! independent Lyapunov solve (Kronecker form), Newton-Kleinman from Bass's stabilizing gain,
//! residuals of random systems, badly scaled data, and every error it must report.

use harbor::control::{
    CareOptions, ControlError, care, care_newton_kleinman, care_residual, care_with, solve_lyapunov,
};
use nalgebra::{DMatrix, SymmetricEigen};
use proptest::prelude::*;

/// A small deterministic generator (xorshift64*), uniform in [-1, 1).
struct Rng(u64);
impl Rng {
    fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E3779B97F4A7C15) | 1)
    }
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545F4914F6CDD1D);
        (x >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
    fn matrix(&mut self, r: usize, c: usize) -> DMatrix<f64> {
        DMatrix::from_fn(r, c, |_, _| self.next())
    }
    /// Symmetric positive definite, eigenvalues in [0.1, ~n].
    fn spd(&mut self, n: usize) -> DMatrix<f64> {
        let c = self.matrix(n, n);
        c.transpose() * &c + DMatrix::identity(n, n) * 0.1
    }
}

fn diag(v: &[f64]) -> DMatrix<f64> {
    DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(v))
}

/// (A - B K)^T P + P (A - B K) + Q + K^T R K - N K - K^T N^T: zero for the LQR's P and K.
fn closed_loop_lyapunov_residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n: Option<&DMatrix<f64>>,
    p: &DMatrix<f64>,
    k: &DMatrix<f64>,
) -> f64 {
    let ac = a - b * k;
    let mut e = ac.transpose() * p + p * &ac + q + k.transpose() * r * k;
    if let Some(n) = n {
        e -= n * k + k.transpose() * n.transpose();
    }
    e.norm() / (q.norm() + 2.0 * ac.norm() * p.norm() + (k.transpose() * r * k).norm())
}

/// The smallest singular value of the closed-loop Lyapunov operator X -> Ac^T X + X Ac
/// (Kronecker form): 1 / ||L^-1||, the sensitivity of P to a residual.
fn lyapunov_sep(ac: &DMatrix<f64>) -> f64 {
    let n = ac.nrows();
    let mut big = DMatrix::<f64>::zeros(n * n, n * n);
    for j in 0..n {
        for i in 0..n {
            for k in 0..n {
                big[(i + n * j, k + n * j)] += ac[(k, i)];
                big[(i + n * j, i + n * k)] += ac[(k, j)];
            }
        }
    }
    big.singular_values().min()
}

/// Two solutions of the same CARE agree as far as its conditioning allows: with
/// L(X) = Ac^T X + X Ac at p1, L(p2 - p1) = Res(p2) - Res(p1) + second order, so
/// ||p2 - p1|| <= (||Res(p1)|| + ||Res(p2)||) / sep(L), each residual counted with its own
/// rounding floor (4 eps times the size of its terms). Returns the ratio to that bound.
#[allow(clippy::too_many_arguments)]
fn disagreement_over_bound(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    nc: Option<&DMatrix<f64>>,
    p1: &DMatrix<f64>,
    k1: &DMatrix<f64>,
    p2: &DMatrix<f64>,
) -> f64 {
    let floor = |p: &DMatrix<f64>| {
        let (abs, rel) = care_residual(a, b, q, r, nc, p).unwrap();
        let size = if rel > 0.0 {
            abs / rel
        } else {
            q.norm() + a.norm() * p.norm()
        };
        abs + 4.0 * f64::EPSILON * size
    };
    let sep = lyapunov_sep(&(a - b * k1));
    let bound = (floor(p1) + floor(p2)) / sep;
    (p2 - p1).norm() / bound
}

fn min_eigenvalue(p: &DMatrix<f64>) -> f64 {
    SymmetricEigen::new(p.clone())
        .eigenvalues
        .iter()
        .cloned()
        .fold(f64::INFINITY, f64::min)
}

fn asymmetry(p: &DMatrix<f64>) -> f64 {
    (p - p.transpose()).norm() / p.norm()
}

/// Bass's stabilizing gain, independent of any Riccati solver: with beta > max(-Re lambda(A)),
/// (A + beta I) Z + Z (A + beta I)^T = 2 B B^T has Z > 0, and A - B B^T Z^-1 has every
/// eigenvalue at real part -beta. (Z is a controllability Gramian: for one input and eight
/// states it is ill-conditioned, so beta is kept just above what is needed.)
fn bass_gain(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    let min_re = a
        .complex_eigenvalues()
        .iter()
        .map(|z| z.re)
        .fold(f64::INFINITY, f64::min);
    let beta = (-min_re).max(0.0) + 0.5;
    let shifted = a + DMatrix::identity(n, n) * beta;
    // solve_lyapunov(X, C) solves X^T Z + Z X + C = 0; take X = -(A + beta I)^T.
    let z = solve_lyapunov(&(-shifted.transpose()), &(b * b.transpose() * 2.0)).unwrap();
    b.transpose() * z.try_inverse().unwrap()
}

/// The Lyapunov equation by its Kronecker form (I (x) A^T + A^T (x) I) vec X = -vec C, LU.
fn lyapunov_kronecker(a: &DMatrix<f64>, c: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    let mut big = DMatrix::<f64>::zeros(n * n, n * n);
    for j in 0..n {
        for i in 0..n {
            let row = i + n * j;
            for k in 0..n {
                big[(row, k + n * j)] += a[(k, i)]; // (A^T X)_ij = sum_k A_ki X_kj
                big[(row, i + n * k)] += a[(k, j)]; // (X A)_ij = sum_k X_ik A_kj
            }
        }
    }
    let rhs = -DMatrix::from_column_slice(n * n, 1, c.as_slice());
    let x = big.lu().solve(&rhs).unwrap();
    DMatrix::from_column_slice(n, n, x.as_slice())
}

// ---------------------------------------------------------------- Lyapunov

#[test]
fn lyapunov_matches_the_kronecker_solve_with_complex_eigenvalues() {
    for seed in 1..20u64 {
        let mut rng = Rng::new(seed);
        let n = 2 + (seed as usize % 7);
        // a stable matrix with complex pairs: random minus a shift
        let a = rng.matrix(n, n) * 2.0 - DMatrix::identity(n, n) * (n as f64);
        let c = rng.spd(n);
        let x = solve_lyapunov(&a, &c).unwrap();
        let xk = lyapunov_kronecker(&a, &c);
        let err = (&x - &xk).norm() / xk.norm();
        assert!(err < 1e-11, "seed {seed}: relative difference {err:e}");
        let res =
            (a.transpose() * &x + &x * &a + &c).norm() / (c.norm() + 2.0 * a.norm() * x.norm());
        assert!(res < 1e-14, "seed {seed}: residual {res:e}");
    }
}

#[test]
fn lyapunov_reports_a_singular_operator() {
    // eigenvalues +-1 add up to zero
    let a = diag(&[1.0, -1.0]);
    let c = DMatrix::identity(2, 2);
    assert!(matches!(
        solve_lyapunov(&a, &c),
        Err(ControlError::Singular { .. })
    ));
    // a centre (+-i) too
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]);
    assert!(matches!(
        solve_lyapunov(&a, &c),
        Err(ControlError::Singular { .. })
    ));
}

#[test]
fn lyapunov_rejects_bad_input() {
    let a = DMatrix::identity(2, 2) * -1.0;
    let c = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 0.0, 1.0]);
    assert!(matches!(
        solve_lyapunov(&a, &c),
        Err(ControlError::NotSymmetric { .. })
    ));
    let mut a2 = a.clone();
    a2[(1, 0)] = f64::NAN;
    match solve_lyapunov(&a2, &DMatrix::identity(2, 2)) {
        Err(ControlError::NonFinite { row: 1, col: 0, .. }) => {}
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        solve_lyapunov(&a, &DMatrix::identity(3, 3)),
        Err(ControlError::Dimension { .. })
    ));
}

// ---------------------------------------------------------------- closed forms

/// x' = a x + b u, cost q x^2 + r u^2: P = r (a + sqrt(a^2 + b^2 q / r)) / b^2.
/// For a < 0 in the rationalised form q / (-a + sqrt(...)), which does not cancel.
fn scalar_p(a: f64, b: f64, q: f64, r: f64) -> f64 {
    let root = (a * a + b * b * q / r).sqrt();
    if a < 0.0 {
        q / (-a + root)
    } else {
        r * (a + root) / (b * b)
    }
}

#[test]
fn scalar_care_closed_form() {
    for &(a, b, q, r) in &[
        (1.0, 1.0, 1.0, 1.0),
        (-2.0, 0.5, 3.0, 0.1),
        (0.0, 2.0, 1.0, 4.0),
        (5.0, 1e-3, 1e4, 1e-8),
        (-1e3, 1.0, 1e-6, 1e2),
    ] {
        let m = |x: f64| DMatrix::from_element(1, 1, x);
        let s = care(&m(a), &m(b), &m(q), &m(r), None).unwrap();
        let p = scalar_p(a, b, q, r);
        assert!(
            (s.p[(0, 0)] - p).abs() <= 1e-12 * p,
            "a {a} b {b} q {q} r {r}: {} vs {p}",
            s.p[(0, 0)]
        );
        assert!((s.k[(0, 0)] - b * p / r).abs() <= 1e-12 * (b * p / r));
        assert!(s.closed_loop_eigenvalues[0].re < 0.0);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    #[test]
    fn scalar_care_closed_form_random(
        a in -100.0f64..100.0,
        b_exp in -4.0f64..4.0,
        q_exp in -6.0f64..6.0,
        r_exp in -6.0f64..6.0,
    ) {
        let (b, q, r) = (10f64.powf(b_exp), 10f64.powf(q_exp), 10f64.powf(r_exp));
        let m = |x: f64| DMatrix::from_element(1, 1, x);
        let s = care(&m(a), &m(b), &m(q), &m(r), None).unwrap();
        let p = scalar_p(a, b, q, r);
        prop_assert!((s.p[(0, 0)] - p).abs() <= 1e-10 * p, "{} vs {p}", s.p[(0, 0)]);
    }
}

#[test]
fn double_integrator_closed_form() {
    // y'' = u, Q = diag(q1, q2), R = r:
    // p12 = sqrt(q1 r), p22 = sqrt(r (q2 + 2 p12)), p11 = p12 p22 / r
    for &(q1, q2, r) in &[
        (1.0, 1.0, 1.0),
        (4.0, 0.0, 1.0),
        (1e4, 1.0, 1e-6),
        (1e-4, 1e2, 10.0),
    ] {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let s = care(&a, &b, &diag(&[q1, q2]), &diag(&[r]), None).unwrap();
        let p12 = (q1 * r).sqrt();
        let p22 = (r * (q2 + 2.0 * p12)).sqrt();
        let p11 = p12 * p22 / r;
        let want = DMatrix::from_row_slice(2, 2, &[p11, p12, p12, p22]);
        let err = (&s.p - &want).abs().component_div(&want.abs()).max();
        assert!(
            err < 1e-11,
            "q1 {q1} q2 {q2} r {r}: entrywise error {err:e}\n{}",
            s.p
        );
        assert!(s.relative_residual < 1e-13, "{:e}", s.relative_residual);
        // K = (sqrt(q1 / r), sqrt((q2 + 2 sqrt(q1 r)) / r))
        let kw = [(q1 / r).sqrt(), ((q2 + 2.0 * (q1 * r).sqrt()) / r).sqrt()];
        for (j, kj) in kw.iter().enumerate() {
            assert!((s.k[(0, j)] - kj).abs() < 1e-11 * kj);
        }
    }
}

#[test]
fn mass_spring_damper_closed_form() {
    // m x'' + c x' + k x = u, Q = diag(q1, q2), R = r; with w = k/m, d = c/m, beta = 1/m:
    // p12 = r/beta^2 (-w + sqrt(w^2 + beta^2 q1 / r)),
    // p22 = r/beta^2 (-d + sqrt(d^2 + beta^2 (q2 + 2 p12) / r)),
    // p11 = w p22 + d p12 + beta^2 p12 p22 / r.
    for &(mass, c, k, q1, q2, r) in &[
        (1.0, 0.2, 4.0, 1.0, 1.0, 1.0),
        (
            26000.0,
            0.0,
            26000.0 * 9.81 / 8.0,
            1.0 / 0.25,
            1.0,
            1.0 / 4e4f64.powi(2),
        ),
        (2.0, 5.0, 0.5, 100.0, 0.0, 1e-3),
    ] {
        let (w, d, beta) = (k / mass, c / mass, 1.0 / mass);
        let p12 = r / (beta * beta) * (-w + (w * w + beta * beta * q1 / r).sqrt());
        let p22 = r / (beta * beta) * (-d + (d * d + beta * beta * (q2 + 2.0 * p12) / r).sqrt());
        let p11 = w * p22 + d * p12 + beta * beta * p12 * p22 / r;
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -w, -d]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, beta]);
        let s = care(&a, &b, &diag(&[q1, q2]), &diag(&[r]), None).unwrap();
        let want = DMatrix::from_row_slice(2, 2, &[p11, p12, p12, p22]);
        let err = (&s.p - &want).norm() / want.norm();
        assert!(err < 1e-10, "mass {mass}: {err:e}\n{}\n{want}", s.p);
    }
}

// ---------------------------------------------------------------- random systems

fn random_problem(seed: u64, n: usize, m: usize) -> [DMatrix<f64>; 4] {
    let mut rng = Rng::new(seed);
    let a = rng.matrix(n, n) * 2.0; // typically unstable
    let b = rng.matrix(n, m);
    let c = rng.matrix(1 + (seed as usize % n), n);
    let q = c.transpose() * c;
    let r = rng.spd(m);
    [a, b, q, r]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn random_systems_residual_stability_psd_and_newton_kleinman(
        seed in 1u64..1_000_000, n in 2usize..9, m in 1usize..4,
    ) {
        let [a, b, q, r] = random_problem(seed, n, m);
        let s = care(&a, &b, &q, &r, None).unwrap();
        prop_assert!(s.relative_residual < 1e-12, "relative residual {:e}", s.relative_residual);
        prop_assert!(s.closed_loop_eigenvalues.iter().all(|z| z.re < 0.0));
        prop_assert!(asymmetry(&s.p) < 1e-15);
        prop_assert!(min_eigenvalue(&s.p) > -1e-10 * s.p.norm(), "P not PSD: {:e}", min_eigenvalue(&s.p));
        let lyap = closed_loop_lyapunov_residual(&a, &b, &q, &r, None, &s.p, &s.k);
        prop_assert!(lyap < 1e-12, "closed-loop Lyapunov residual {lyap:e}");
        // an independent route: Newton-Kleinman from Bass's gain
        let k0 = bass_gain(&a, &b);
        let nk = care_newton_kleinman(&a, &b, &q, &r, None, &k0, &CareOptions::default()).unwrap();
        prop_assert!(nk.relative_residual < 1e-12, "Newton-Kleinman residual {:e}", nk.relative_residual);
        let ratio = disagreement_over_bound(&a, &b, &q, &r, None, &s.p, &s.k, &nk.p);
        prop_assert!(ratio < 1.0, "sign function vs Newton-Kleinman: {ratio} times the bound");
        // the residual function agrees with the solver's own figure
        let (abs, rel) = care_residual(&a, &b, &q, &r, None, &s.p).unwrap();
        prop_assert!((abs - s.residual_norm).abs() <= 1e-12 * abs.max(1e-300) + 1e-300);
        prop_assert!((rel - s.relative_residual).abs() <= 1e-12 * rel.max(1e-300) + 1e-300);
    }

    #[test]
    fn random_systems_with_cross_term(seed in 1u64..1_000_000, n in 2usize..7, m in 1usize..3) {
        let [a, b, q0, r] = random_problem(seed, n, m);
        let mut rng = Rng::new(seed ^ 0xABCDEF);
        // [Q N; N^T R] >= 0 by construction: Q = Q0 + N R^-1 N^T
        let nc = rng.matrix(n, m) * 0.5;
        let q = &q0 + &nc * r.clone().try_inverse().unwrap() * nc.transpose();
        let q = (&q + q.transpose()) * 0.5;
        let s = care(&a, &b, &q, &r, Some(&nc)).unwrap();
        prop_assert!(s.relative_residual < 1e-12, "{:e}", s.relative_residual);
        prop_assert!(s.closed_loop_eigenvalues.iter().all(|z| z.re < 0.0));
        let lyap = closed_loop_lyapunov_residual(&a, &b, &q, &r, Some(&nc), &s.p, &s.k);
        prop_assert!(lyap < 1e-12, "{lyap:e}");
        // K = R^-1 (B^T P + N^T)
        let k = r.clone().try_inverse().unwrap() * (b.transpose() * &s.p + nc.transpose());
        prop_assert!((&k - &s.k).norm() < 1e-10 * k.norm());
        let nk = care_newton_kleinman(&a, &b, &q, &r, Some(&nc), &bass_gain(&a, &b), &CareOptions::default()).unwrap();
        let ratio = disagreement_over_bound(&a, &b, &q, &r, Some(&nc), &s.p, &s.k, &nk.p);
        prop_assert!(ratio < 1.0, "sign function vs Newton-Kleinman: {ratio} times the bound");
    }

    /// The same problem in other units: x' = S x (mm, mrad, ...), u' = s_u u (kN). The
    /// solution must transform as P' = S^-1 P S^-1, K' = s_u K S^-1.
    #[test]
    fn badly_scaled_units_give_the_transformed_solution(
        seed in 1u64..1_000_000, n in 2usize..8, exps in proptest::collection::vec(-5i32..=5, 8),
        u_exp in -5i32..=5,
    ) {
        let [a, b, q, r] = random_problem(seed, n, 1);
        let s = care(&a, &b, &q, &r, None).unwrap();
        let sv: Vec<f64> = (0..n).map(|i| 10f64.powi(exps[i])).collect();
        let su = 10f64.powi(u_exp);
        let a2 = DMatrix::from_fn(n, n, |i, j| sv[i] * a[(i, j)] / sv[j]);
        let b2 = DMatrix::from_fn(n, 1, |i, j| sv[i] * b[(i, j)] / su);
        let q2 = DMatrix::from_fn(n, n, |i, j| q[(i, j)] / (sv[i] * sv[j]));
        let r2 = &r * (1.0 / (su * su));
        let s2 = care(&a2, &b2, &q2, &r2, None).unwrap();
        prop_assert!(s2.relative_residual < 1e-12, "scaled: {:e}", s2.relative_residual);
        let back = DMatrix::from_fn(n, n, |i, j| sv[i] * s2.p[(i, j)] * sv[j]);
        // the solution in the new units, transformed back, solves the original problem
        let (_, rel_back) = care_residual(&a, &b, &q, &r, None, &back).unwrap();
        prop_assert!(rel_back < 1e-12, "transformed back: residual {rel_back:e}");
        let ratio = disagreement_over_bound(&a, &b, &q, &r, None, &s.p, &s.k, &back);
        prop_assert!(ratio < 1.0, "P transformed back: {ratio} times the bound");
        let kback = DMatrix::from_fn(1, n, |i, j| s2.k[(i, j)] * sv[j] / su);
        // K = R^-1 B^T P: its difference follows from that of P
        let gain_map = r.clone().try_inverse().unwrap() * b.transpose();
        let kdiff = (&kback - &s.k).norm();
        let bound = gain_map.norm() * (&back - &s.p).norm() + 1e-12 * s.k.norm();
        prop_assert!(kdiff <= bound, "K transformed back differs by {kdiff:e} > {bound:e}");
    }
}

/// A cart-pendulum with the crane's masses in SI units (m_t 6 t, m_p 20 t, l 8 m, forces of
/// 1e4 N): Bryson weights, checked against Newton-Kleinman and the unbalanced solver.
#[test]
fn cart_pendulum_in_si_units() {
    let (mt, mp, l, g) = (6000.0, 20000.0, 8.0, 9.81);
    // states (y, theta, y', theta'), theta the rope angle from the vertical, positive when the
    // load is displaced toward +y: (mt + mp) y'' + mp l theta'' = f, y'' + l theta'' + g theta = 0.
    // y'' = (f + mp g theta) / mt, theta'' = -(f + (mt + mp) g theta) / (mt l)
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
    let q = diag(&[
        1.0 / 0.5f64.powi(2),
        1.0 / 0.02f64.powi(2),
        1.0,
        1.0 / 0.05f64.powi(2),
    ]);
    let r = diag(&[1.0 / 4e4f64.powi(2)]);
    let s = care(&a, &b, &q, &r, None).unwrap();
    assert!(s.relative_residual < 1e-13, "{:e}", s.relative_residual);
    assert!(s.closed_loop_eigenvalues.iter().all(|z| z.re < 0.0));
    let lyap = closed_loop_lyapunov_residual(&a, &b, &q, &r, None, &s.p, &s.k);
    assert!(lyap < 1e-13, "{lyap:e}");
    let nk = care_newton_kleinman(
        &a,
        &b,
        &q,
        &r,
        None,
        &bass_gain(&a, &b),
        &CareOptions::default(),
    )
    .unwrap();
    assert!((&nk.p - &s.p).norm() < 1e-10 * s.p.norm());
    let raw = care_with(
        &a,
        &b,
        &q,
        &r,
        None,
        &CareOptions {
            balance: false,
            ..Default::default()
        },
    )
    .unwrap();
    assert!((&raw.p - &s.p).norm() < 1e-9 * s.p.norm());
}

// ---------------------------------------------------------------- errors

#[test]
fn uncontrollable_unstable_mode_is_not_stabilizable() {
    let a = diag(&[1.0, -1.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    match care(&a, &b, &DMatrix::identity(2, 2), &diag(&[1.0]), None) {
        Err(ControlError::NotStabilizable { eigenvalue, state }) => {
            assert!((eigenvalue.re - 1.0).abs() < 1e-12 && eigenvalue.im == 0.0);
            assert_eq!(state.index, 0);
        }
        other => panic!("{other:?}"),
    }
    // The same mode stable is fine: stabilizable, not controllable.
    let a = diag(&[-1.0, 1.0]);
    care(&a, &b, &DMatrix::identity(2, 2), &diag(&[1.0]), None).unwrap();
}

#[test]
fn second_pendulum_without_a_drive_is_not_stabilizable() {
    // The trolley-only crane: the cart-pendulum in (y, theta) and a second, undriven swing
    // delta (an undamped pendulum): its modes +-i w sit on the imaginary axis, out of reach.
    let w2 = 9.81 / 8.0;
    let mut a = DMatrix::<f64>::zeros(6, 6);
    // order (y, theta, delta, y', theta', delta')
    a[(0, 3)] = 1.0;
    a[(1, 4)] = 1.0;
    a[(2, 5)] = 1.0;
    a[(3, 1)] = 20000.0 * 9.81 / 6000.0;
    a[(4, 1)] = -26000.0 * 9.81 / (6000.0 * 8.0);
    a[(5, 2)] = -w2;
    let mut b = DMatrix::<f64>::zeros(6, 1);
    b[(3, 0)] = 1.0 / 6000.0;
    b[(4, 0)] = -1.0 / 48000.0;
    let q = DMatrix::identity(6, 6);
    match care(&a, &b, &q, &diag(&[1e-9]), None) {
        Err(ControlError::NotStabilizable { eigenvalue, state }) => {
            assert!(eigenvalue.re.abs() < 1e-9, "{eigenvalue}");
            assert!(
                (eigenvalue.im.abs() - w2.sqrt()).abs() < 1e-9,
                "{eigenvalue}"
            );
            assert!(state.index == 2 || state.index == 5, "{state}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn unweighted_position_is_not_detectable() {
    // Double integrator with only the rate weighted: the mode lambda = 0 (position) is not
    // seen by Q, and no stabilizing solution exists.
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let e = care(&a, &b, &diag(&[0.0, 1.0]), &diag(&[1.0]), None).unwrap_err();
    match &e {
        ControlError::NotDetectable { eigenvalue, state } => {
            assert!(eigenvalue.norm() < 1e-9);
            assert_eq!(state.index, 0);
        }
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("weight that state"), "{e}");
    // An undamped oscillator with Q = 0: its modes +-i are unobservable on the axis.
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]);
    assert!(matches!(
        care(&a, &b, &DMatrix::zeros(2, 2), &diag(&[1.0]), None),
        Err(ControlError::NotDetectable { .. })
    ));
}

#[test]
fn unobservable_unstable_mode_is_mirrored() {
    // x' = x + u, Q = 0: the stabilizing solution exists (P = 2, A - B K = -1), the minimum
    // control effort that stabilizes.
    let m = |x: f64| DMatrix::from_element(1, 1, x);
    let s = care(&m(1.0), &m(1.0), &m(0.0), &m(1.0), None).unwrap();
    assert!((s.p[(0, 0)] - 2.0).abs() < 1e-13);
    assert!((s.closed_loop_eigenvalues[0].re + 1.0).abs() < 1e-13);
}

#[test]
fn bad_weights_are_named() {
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let q = DMatrix::identity(2, 2);
    for r in [diag(&[0.0]), diag(&[-1.0]), diag(&[1e-300 * 0.0])] {
        assert!(matches!(
            care(&a, &b, &q, &r, None),
            Err(ControlError::NotPositiveDefinite { .. })
        ));
    }
    let b2 = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 1.0, 0.0]);
    let r_indef = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
    assert!(matches!(
        care(&a, &b2, &q, &r_indef, None),
        Err(ControlError::NotPositiveDefinite { .. })
    ));
    let q_indef = diag(&[1.0, -0.5]);
    assert!(matches!(
        care(&a, &b, &q_indef, &diag(&[1.0]), None),
        Err(ControlError::NotPositiveSemidefinite { .. })
    ));
    // [Q N; N^T R] indefinite through the cross term
    let nc = DMatrix::from_row_slice(2, 1, &[2.0, 0.0]);
    match care(&a, &b, &q, &diag(&[1.0]), Some(&nc)) {
        Err(ControlError::NotPositiveSemidefinite { what, eigenvalue }) => {
            assert!(what.contains("N R^-1 N^T"), "{what}");
            assert!((eigenvalue + 3.0).abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
    let q_asym = DMatrix::from_row_slice(2, 2, &[1.0, 0.1, 0.0, 1.0]);
    assert!(matches!(
        care(&a, &b, &q_asym, &diag(&[1.0]), None),
        Err(ControlError::NotSymmetric { .. })
    ));
}

#[test]
fn non_finite_and_misshapen_input_is_named() {
    let mut a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let q = DMatrix::identity(2, 2);
    let r = diag(&[1.0]);
    a[(1, 0)] = f64::INFINITY;
    let e = care(&a, &b, &q, &r, None).unwrap_err();
    match &e {
        ControlError::NonFinite {
            what,
            row: 1,
            col: 0,
            ..
        } => assert!(what.contains("A")),
        other => panic!("{other:?}"),
    }
    a[(1, 0)] = 0.0;
    let mut r_nan = r.clone();
    r_nan[(0, 0)] = f64::NAN;
    assert!(matches!(
        care(&a, &b, &q, &r_nan, None),
        Err(ControlError::NonFinite { .. })
    ));
    assert!(matches!(
        care(&a, &DMatrix::zeros(3, 1), &q, &r, None),
        Err(ControlError::Dimension { .. })
    ));
    assert!(matches!(
        care(&a, &b, &DMatrix::identity(3, 3), &r, None),
        Err(ControlError::Dimension { .. })
    ));
    assert!(matches!(
        care(&a, &DMatrix::zeros(2, 0), &q, &DMatrix::zeros(0, 0), None),
        Err(ControlError::Dimension { .. })
    ));
    // Newton-Kleinman needs a stabilizing start
    let k0 = DMatrix::from_row_slice(1, 2, &[-1.0, 0.0]);
    assert!(matches!(
        care_newton_kleinman(&a, &b, &q, &r, None, &k0, &CareOptions::default()),
        Err(ControlError::BadParameter { .. })
    ));
}

/// A cyclic permutation minus 2 I: the Francis double-shift iteration without exceptional
/// shifts stalls on permutation matrices (nalgebra's does for the 4 x 4 shifted and the 6 x 6
/// plain one); the solver must still answer, by a change of basis.
#[test]
fn lyapunov_and_care_on_a_cyclic_permutation() {
    for n in [3usize, 4, 5, 6] {
        let mut a = DMatrix::<f64>::zeros(n, n);
        for i in 0..n {
            a[((i + 1) % n, i)] = 1.0;
        }
        let shifted = &a - DMatrix::identity(n, n) * 2.0;
        let c = DMatrix::identity(n, n);
        let x = solve_lyapunov(&shifted, &c).unwrap();
        let xk = lyapunov_kronecker(&shifted, &c);
        assert!((&x - &xk).norm() < 1e-12 * xk.norm(), "n {n}");
        // the permutation itself (eigenvalues on the unit circle) in a CARE
        let mut b = DMatrix::<f64>::zeros(n, 1);
        b[(0, 0)] = 1.0;
        let s = care(&a, &b, &DMatrix::identity(n, n), &diag(&[1.0]), None).unwrap();
        assert!(
            s.relative_residual < 1e-13,
            "n {n}: {:e}",
            s.relative_residual
        );
    }
}
