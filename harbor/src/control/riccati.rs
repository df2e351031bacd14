//! The continuous algebraic Riccati equation (CARE) of the infinite-horizon LQR,
//!
//! ```text
//! A^T P + P A - (P B + N) R^-1 (B^T P + N^T) + Q = 0,
//! ```
//!
//! for its stabilizing solution P (A - B K stable, K = R^-1 (B^T P + N^T)).
//!
//! # Method
//! The cross term is removed first (A~ = A - B R^-1 N^T, Q~ = Q - N R^-1 N^T, the same P),
//! leaving `A~^T P + P A~ - P G P + Q~ = 0` with G = B R^-1 B^T. Then:
//!
//! 1. **Checks** before any iteration: shapes, finite entries, symmetric Q and R, R positive
//!    definite (and not numerically singular), Q~ positive semidefinite, and the PBH rank
//!    tests of every eigenvalue lambda of A~ with Re lambda >= -1e-6 ||A~||: rank
//!    [A~ - lambda I, B] < n is [`ControlError::NotStabilizable`], and, for lambda on the
//!    imaginary axis, rank [A~ - lambda I; Q~^(1/2)] < n is [`ControlError::NotDetectable`]:
//!    exactly the two cases in which no stabilizing solution exists (with Q~ >= 0, R > 0).
//!    An undetectable mode strictly in the right half plane does not prevent one: the LQR
//!    then mirrors that mode into the left half plane, and the solver returns that solution.
//! 2. **Scaling**: a power-of-two factor between Q~ and G (P is scaled by it) and a symplectic
//!    diagonal balancing of the Hamiltonian H = [A~, -G; -Q~, -A~^T] (state i scaled by d_i
//!    and its costate by 1/d_i, so H stays Hamiltonian), to equalise row and column norms;
//!    exact in floating point, undone at the end. This is what makes metres against
//!    radians and forces of 1e5 N harmless.
//! 3. **Matrix sign function** of H by Newton's iteration Z <- (mu Z + (mu Z)^-1) / 2 with
//!    determinant scaling mu = |det Z|^(-1/2n) (Byers 1987), Hamiltonian structure restored
//!    after every step. sign(H) = W gives the stable invariant subspace as the kernel of
//!    W + I, so P solves the overdetermined [W12; W22 + I] P = -[W11 + I; W21] (least
//!    squares, by SVD). No eigenvalue reordering is needed, which is why this method is
//!    used here: nalgebra's real Schur form cannot be reordered, and the sign function
//!    needs only LU inverses.
//! 4. **Newton refinement** on the residual (defect correction): with Ac = A~ - G P, solve
//!    the Lyapunov equation Ac^T X + X Ac = -Res(P) (Bartels-Stewart,
//!    [`solve_lyapunov`](super::solve_lyapunov)) and set P <- P + X; quadratic, and it
//!    brings the residual of the sign function's P (about 1e-10) down to round-off. Steps
//!    are kept only while the residual falls.
//!
//! The result carries the residual norm of the original equation (with N), absolute and
//! relative to ||Q|| + 2 (||A|| + ||B K||) ||P|| + ||K^T R K|| (Frobenius norms; the terms
//! of the closed-loop form of the equation), and is refused with
//! [`ControlError::NoConvergence`] when the relative residual is above
//! [`CareOptions::residual_tolerance`], or [`ControlError::NotStabilizing`] when A - B K is
//! not stable.
//!
//! [`care_newton_kleinman`] is the classical Newton-Kleinman iteration from a given
//! stabilizing gain (a Lyapunov equation of the closed loop per step), an independent route
//! to the same P.

use super::error::{ControlError, Named};
use super::linalg::{
    check_finite, check_shape, check_symmetric, eigenvalues, schur, solve_lyapunov, symmetrize,
};
use nalgebra::{Cholesky, Complex, DMatrix, Dyn, SVD, SymmetricEigen};

/// Sweeps per singular value allowed to nalgebra's SVD (0 would mean no limit).
const SVD_MAX_ITER: usize = 200;

/// Settings of [`care_with`]; `Default` is what [`care`] uses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CareOptions {
    /// Largest number of sign-function iterations (default 100; 10-30 are typical).
    pub max_sign_iterations: usize,
    /// The sign iteration stops when the relative change of Z falls below this (1e-12), or
    /// stops falling below 1e-7 (rounding floor; the Newton refinement does the rest).
    pub sign_tolerance: f64,
    /// Largest number of Newton refinement steps (default 10; 1-3 are typical).
    pub max_newton_steps: usize,
    /// The relative residual above which the solution is refused (default 1e-9).
    pub residual_tolerance: f64,
    /// Scale and balance the Hamiltonian first (default true; off only to study its effect).
    pub balance: bool,
}

impl Default for CareOptions {
    fn default() -> Self {
        Self {
            max_sign_iterations: 100,
            sign_tolerance: 1e-12,
            max_newton_steps: 10,
            residual_tolerance: 1e-9,
            balance: true,
        }
    }
}

/// The stabilizing solution and what it cost.
#[derive(Clone, Debug, PartialEq)]
pub struct CareSolution {
    /// P, symmetric positive semidefinite (for Q~ >= 0).
    pub p: DMatrix<f64>,
    /// K = R^-1 (B^T P + N^T): u = -K x.
    pub k: DMatrix<f64>,
    /// ||A^T P + P A - (P B + N) R^-1 (B^T P + N^T) + Q||_F.
    pub residual_norm: f64,
    /// `residual_norm / (||Q|| + 2 (||A|| + ||B K||) ||P|| + ||K^T R K||)` (Frobenius norms):
    /// relative to the size of the terms of the equation written for the closed loop,
    /// `(A - B K)^T P + P (A - B K) + Q + K^T R K - N K - K^T N^T = 0` (N = 0; with N the
    /// same denominator). Rounding P alone to double precision leaves a residual of about
    /// `2 eps ||A - B K|| ||P||`, so this is the measure whose floor is round-off for any
    /// method; with `||A||` alone in place of `||A|| + ||B K||` ill-conditioned problems
    /// (P spanning seven decades, a single input) stay near 1e-12.
    pub relative_residual: f64,
    /// Eigenvalues of A - B K (all with negative real part).
    pub closed_loop_eigenvalues: Vec<Complex<f64>>,
    /// Iterations of the sign function (0 for Newton-Kleinman).
    pub sign_iterations: usize,
    /// Newton steps taken (refinement, or the Newton-Kleinman iterations).
    pub newton_steps: usize,
}

/// The checked problem with the cross term removed.
struct Problem {
    n: usize,
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    q: DMatrix<f64>,
    r: DMatrix<f64>,
    nx: Option<DMatrix<f64>>,
    r_chol: Cholesky<f64, Dyn>,
    /// A~ = A - B R^-1 N^T.
    at: DMatrix<f64>,
    /// Q~ = Q - N R^-1 N^T.
    qt: DMatrix<f64>,
    /// G = B R^-1 B^T.
    g: DMatrix<f64>,
}

fn prepare(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n_cross: Option<&DMatrix<f64>>,
) -> Result<Problem, ControlError> {
    let n = a.nrows();
    if n == 0 {
        return Err(ControlError::Dimension {
            what: "CARE: A".into(),
            expected: "at least one state".into(),
            got: "0 x 0".into(),
        });
    }
    check_shape("CARE: A", a, n, n)?;
    let m = b.ncols();
    if m == 0 {
        return Err(ControlError::Dimension {
            what: "CARE: B".into(),
            expected: format!("{n} x m with at least one input"),
            got: format!("{} x 0", b.nrows()),
        });
    }
    check_shape("CARE: B", b, n, m)?;
    check_shape("CARE: Q", q, n, n)?;
    check_shape("CARE: R", r, m, m)?;
    if let Some(nc) = n_cross {
        check_shape("CARE: N (cross weight)", nc, n, m)?;
    }
    check_finite("CARE: A", a)?;
    check_finite("CARE: B", b)?;
    check_finite("CARE: Q", q)?;
    check_finite("CARE: R", r)?;
    if let Some(nc) = n_cross {
        check_finite("CARE: N (cross weight)", nc)?;
    }
    check_symmetric("CARE: Q", q)?;
    check_symmetric("CARE: R", r)?;
    let mut r_sym = r.clone();
    symmetrize(&mut r_sym);
    let r_eig = SymmetricEigen::new(r_sym.clone()).eigenvalues;
    let (r_min, r_max) = r_eig.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &x| {
        (lo.min(x), hi.max(x.abs()))
    });
    if !(r_min > 0.0) || r_min <= 1e-14 * r_max {
        return Err(ControlError::NotPositiveDefinite {
            what: format!(
                "CARE: the input weight R (eigenvalues from {r_min:e} to {r_max:e}; every one must be positive and above 1e-14 of the largest)"
            ),
        });
    }
    let r_chol = Cholesky::new(r_sym.clone()).ok_or_else(|| ControlError::NotPositiveDefinite {
        what: "CARE: the input weight R (Cholesky factorization failed)".into(),
    })?;
    let mut q_sym = q.clone();
    symmetrize(&mut q_sym);
    let (at, mut qt) = match n_cross {
        None => (a.clone(), q_sym.clone()),
        Some(nc) => {
            let rinv_nt = r_chol.solve(&nc.transpose());
            (a - b * &rinv_nt, &q_sym - nc * &rinv_nt)
        }
    };
    symmetrize(&mut qt);
    let q_eig = SymmetricEigen::new(qt.clone()).eigenvalues;
    let q_min = q_eig.iter().cloned().fold(f64::INFINITY, f64::min);
    let q_scale =
        q_sym.norm() + n_cross.map_or(0.0, |nc| (nc * r_chol.solve(&nc.transpose())).norm());
    if q_min < -1e-10 * q_scale {
        return Err(ControlError::NotPositiveSemidefinite {
            what: if n_cross.is_some() {
                "CARE: the state weight Q - N R^-1 N^T".into()
            } else {
                "CARE: the state weight Q".into()
            },
            eigenvalue: q_min,
        });
    }
    let mut g = b * r_chol.solve(&b.transpose());
    symmetrize(&mut g);
    Ok(Problem {
        n,
        a: a.clone(),
        b: b.clone(),
        q: q_sym,
        r: r_sym,
        nx: n_cross.cloned(),
        r_chol,
        at,
        qt,
        g,
    })
}

fn argmax_abs(v: impl Iterator<Item = f64>) -> usize {
    let mut best = (0, -1.0);
    for (i, x) in v.enumerate() {
        if x > best.1 {
            best = (i, x);
        }
    }
    best.0
}

/// The PBH tests of stabilizability of (A~, B) and of detectability of (Q~^(1/2), A~) on the
/// imaginary axis, in the balanced basis, with the columns of B and the rows of Q~^(1/2)
/// normalised (neither changes a rank) and scaled to ||A||.
fn pbh_checks(pr: &Problem) -> Result<(), ControlError> {
    let n = pr.n;
    let mut ab = pr.at.clone();
    let d = nalgebra::linalg::balancing::balance_parlett_reinsch(&mut ab);
    let norm_a = {
        let x = ab.norm();
        if x > 0.0 { x } else { 1.0 }
    };
    // B in the balanced basis: D^-1 B, columns normalised to ||A||.
    let mut bb = DMatrix::<f64>::zeros(n, pr.b.ncols());
    for j in 0..pr.b.ncols() {
        for i in 0..n {
            bb[(i, j)] = pr.b[(i, j)] / d[i];
        }
        let cn = bb.column(j).norm();
        if cn > 0.0 {
            let f = norm_a / cn;
            bb.column_mut(j).scale_mut(f);
        }
    }
    // Q~^(1/2) in the balanced basis: the eigen-directions of Q~ with eigenvalues above 1e-13
    // of the largest, as rows v_i^T D, normalised to ||A||.
    let qe = SymmetricEigen::new(pr.qt.clone());
    let q_max = qe.eigenvalues.iter().cloned().fold(0.0f64, f64::max);
    let kept: Vec<usize> = (0..n)
        .filter(|&i| q_max > 0.0 && qe.eigenvalues[i] > 1e-13 * q_max)
        .collect();
    let mut cb = DMatrix::<f64>::zeros(kept.len(), n);
    for (r, &i) in kept.iter().enumerate() {
        for j in 0..n {
            cb[(r, j)] = qe.eigenvectors[(j, i)] * d[j];
        }
        let rn = cb.row(r).norm();
        let f = norm_a / rn;
        cb.row_mut(r).scale_mut(f);
    }
    let (_, t) = schur(&ab)?;
    let lambdas = super::linalg::schur_eigenvalues(&t)?;
    let axis = 1e-6 * norm_a;
    let rank_tol = 1e-9 * norm_a;
    for lam in lambdas.iter().filter(|l| l.im >= 0.0 && l.re >= -axis) {
        // stabilizability: [A - lam I, B], n x (n + m)
        let m = pr.b.ncols();
        let mut mat = DMatrix::<Complex<f64>>::zeros(n, n + m);
        for i in 0..n {
            for j in 0..n {
                mat[(i, j)] = Complex::new(ab[(i, j)], 0.0);
            }
            mat[(i, i)] -= lam;
            for j in 0..m {
                mat[(i, n + j)] = Complex::new(bb[(i, j)], 0.0);
            }
        }
        let svd =
            SVD::try_new(mat, true, false, f64::EPSILON, SVD_MAX_ITER * n).ok_or_else(|| {
                ControlError::NoConvergence {
                    method: "the SVD of the PBH test".into(),
                    iterations: 0,
                    detail: format!("no convergence in {} sweeps", SVD_MAX_ITER * n),
                }
            })?;
        let smin = svd.singular_values[n - 1];
        if smin <= rank_tol {
            let u = svd.u.as_ref().expect("u requested");
            // left eigenvector in the original basis: w = D^-1 w_b
            let state = argmax_abs((0..n).map(|i| u[(i, n - 1)].norm() / d[i]));
            return Err(ControlError::NotStabilizable {
                eigenvalue: *lam,
                state: Named::index(state),
            });
        }
        if lam.re.abs() <= axis {
            let rows = n + kept.len();
            let mut mat = DMatrix::<Complex<f64>>::zeros(rows, n);
            for i in 0..n {
                for j in 0..n {
                    mat[(i, j)] = Complex::new(ab[(i, j)], 0.0);
                }
                mat[(i, i)] -= lam;
            }
            for r in 0..kept.len() {
                for j in 0..n {
                    mat[(n + r, j)] = Complex::new(cb[(r, j)], 0.0);
                }
            }
            let svd = SVD::try_new(mat, false, true, f64::EPSILON, SVD_MAX_ITER * n).ok_or_else(
                || ControlError::NoConvergence {
                    method: "the SVD of the PBH test".into(),
                    iterations: 0,
                    detail: format!("no convergence in {} sweeps", SVD_MAX_ITER * n),
                },
            )?;
            let smin = svd.singular_values[n - 1];
            if smin <= rank_tol {
                let vt = svd.v_t.as_ref().expect("v requested");
                // mode shape in the original basis: v = D v_b
                let state = argmax_abs((0..n).map(|j| vt[(n - 1, j)].norm() * d[j]));
                return Err(ControlError::NotDetectable {
                    eigenvalue: *lam,
                    state: Named::index(state),
                });
            }
        }
    }
    Ok(())
}

/// `A^T P + P A - P G P + Q`, its Frobenius norm, and the norm relative to
/// `||Q|| + 2 (||A|| + ||G P||) ||P|| + ||P G P||` (see [`CareSolution::relative_residual`]).
fn reduced_residual(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> (DMatrix<f64>, f64, f64) {
    let pa = p * a;
    let pgp = p * g * p;
    let mut res = pa.transpose() + &pa - &pgp + q;
    symmetrize(&mut res);
    let abs = res.norm();
    let denom = q.norm() + 2.0 * (a.norm() + (g * p).norm()) * p.norm() + pgp.norm();
    let rel = if denom > 0.0 { abs / denom } else { abs };
    (res, abs, rel)
}

/// Newton steps on the residual: Ac^T X + X Ac = -Res(P), P <- P + X, kept while the
/// residual norm falls. Returns the best P and the steps kept.
fn newton_refine(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    mut p: DMatrix<f64>,
    max_steps: usize,
) -> (DMatrix<f64>, usize) {
    let (mut res, mut abs, mut rel) = reduced_residual(a, g, q, &p);
    let mut steps = 0;
    while steps < max_steps && rel > 4.0 * f64::EPSILON {
        let ac = a - g * &p;
        let Ok(x) = solve_lyapunov(&ac, &res) else {
            break;
        };
        let p_new = &p + x;
        let (res_new, abs_new, rel_new) = reduced_residual(a, g, q, &p_new);
        if !(abs_new < abs) {
            break;
        }
        p = p_new;
        res = res_new;
        abs = abs_new;
        rel = rel_new;
        steps += 1;
    }
    (p, steps)
}

/// Residual of the original equation (with N), K, and the relative residual.
fn full_residual(pr: &Problem, p: &DMatrix<f64>) -> (DMatrix<f64>, f64, f64) {
    let mut bt_p_nt = pr.b.transpose() * p;
    if let Some(nc) = &pr.nx {
        bt_p_nt += nc.transpose();
    }
    let k = pr.r_chol.solve(&bt_p_nt);
    let pa = p * &pr.a;
    let ktrk = bt_p_nt.transpose() * &k;
    let mut res = pa.transpose() + &pa - &ktrk + &pr.q;
    symmetrize(&mut res);
    let abs = res.norm();
    let pn = p.norm();
    let denom = pr.q.norm() + 2.0 * (pr.a.norm() + (&pr.b * &k).norm()) * pn + ktrk.norm();
    let rel = if denom > 0.0 { abs / denom } else { abs };
    (k, abs, rel)
}

fn finish(
    pr: &Problem,
    mut p: DMatrix<f64>,
    opts: &CareOptions,
    sign_iterations: usize,
    mut newton_steps: usize,
) -> Result<CareSolution, ControlError> {
    symmetrize(&mut p);
    check_finite("CARE solution P", &p).map_err(|e| ControlError::NoConvergence {
        method: "the CARE solver".into(),
        iterations: sign_iterations + newton_steps,
        detail: e.to_string(),
    })?;
    let (mut k, mut abs, mut rel) = full_residual(pr, &p);
    // Polish in the original coordinates, kept only when the original residual falls.
    for _ in 0..2 {
        if rel <= 4.0 * f64::EPSILON {
            break;
        }
        let (p2, s) = newton_refine(&pr.at, &pr.g, &pr.qt, p.clone(), 1);
        if s == 0 {
            break;
        }
        let (k2, abs2, rel2) = full_residual(pr, &p2);
        if rel2 < rel {
            p = p2;
            k = k2;
            abs = abs2;
            rel = rel2;
            newton_steps += 1;
        } else {
            break;
        }
    }
    if !(rel <= opts.residual_tolerance) {
        return Err(ControlError::NoConvergence {
            method: "the CARE solver".into(),
            iterations: sign_iterations + newton_steps,
            detail: format!(
                "relative residual {rel:e} above the tolerance {:e}",
                opts.residual_tolerance
            ),
        });
    }
    let ac = &pr.a - &pr.b * &k;
    let closed = eigenvalues(&ac)?;
    let max_re = closed
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max);
    if !(max_re < 0.0) {
        return Err(ControlError::NotStabilizing {
            max_real_part: max_re,
        });
    }
    Ok(CareSolution {
        p,
        k,
        residual_norm: abs,
        relative_residual: rel,
        closed_loop_eigenvalues: closed,
        sign_iterations,
        newton_steps,
    })
}

/// The nearest power of two to `x > 0`.
fn pow2(x: f64) -> f64 {
    2f64.powi(x.log2().round() as i32)
}

/// Scaling of step 2: returns (alpha, d) with P = alpha D^-1 P_b D^-1.
fn balance_hamiltonian(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
) -> (f64, Vec<f64>, DMatrix<f64>) {
    let n = a.nrows();
    let (gn, qn) = (g.norm(), q.norm());
    let alpha = if gn > 0.0 && qn > 0.0 {
        pow2((qn / gn).sqrt())
    } else {
        1.0
    };
    let mut h = DMatrix::<f64>::zeros(2 * n, 2 * n);
    for i in 0..n {
        for j in 0..n {
            h[(i, j)] = a[(i, j)];
            h[(i, n + j)] = -alpha * g[(i, j)];
            h[(n + i, j)] = -q[(i, j)] / alpha;
            h[(n + i, n + j)] = -a[(j, i)];
        }
    }
    let mut d = vec![1.0; n];
    let off_norm2 = |h: &DMatrix<f64>, k: usize, col: bool| {
        let mut s = 0.0;
        for i in 0..2 * n {
            if i != k {
                let x = if col { h[(i, k)] } else { h[(k, i)] };
                s += x * x;
            }
        }
        s
    };
    for _ in 0..64 {
        let mut changed = false;
        for i in 0..n {
            let (c1, r1) = (off_norm2(&h, i, true), off_norm2(&h, i, false));
            let (c2, r2) = (off_norm2(&h, n + i, true), off_norm2(&h, n + i, false));
            let up = c1 + r2;
            let down = r1 + c2;
            if up == 0.0 || down == 0.0 {
                continue;
            }
            let f = pow2((down / up).powf(0.25));
            if f == 1.0 {
                continue;
            }
            let before = up + down;
            let after = f * f * up + down / (f * f);
            if after >= 0.95 * before {
                continue;
            }
            for k in 0..2 * n {
                h[(k, i)] *= f;
                h[(i, k)] /= f;
                h[(k, n + i)] /= f;
                h[(n + i, k)] *= f;
            }
            d[i] *= f;
            changed = true;
        }
        if !changed {
            break;
        }
    }
    (alpha, d, h)
}

/// Restores the Hamiltonian structure of Z (J Z symmetric): Z11 = -Z22^T, Z12 and Z21
/// symmetric.
fn make_hamiltonian(z: &mut DMatrix<f64>, n: usize) {
    for i in 0..n {
        for j in 0..n {
            let avg = 0.5 * (z[(i, j)] - z[(n + j, n + i)]);
            z[(i, j)] = avg;
            z[(n + j, n + i)] = -avg;
        }
        for j in 0..i {
            let s = 0.5 * (z[(i, n + j)] + z[(j, n + i)]);
            z[(i, n + j)] = s;
            z[(j, n + i)] = s;
            let s = 0.5 * (z[(n + i, j)] + z[(n + j, i)]);
            z[(n + i, j)] = s;
            z[(n + j, i)] = s;
        }
    }
}

/// Step 3: sign(H) by scaled Newton, then P_b from the kernel of sign(H) + I.
fn sign_function_p(
    h: DMatrix<f64>,
    n: usize,
    opts: &CareOptions,
) -> Result<(DMatrix<f64>, usize), ControlError> {
    let nn = 2 * n;
    let mut z = h;
    let mut scaled = true;
    let mut prev_change = f64::INFINITY;
    let mut iterations = 0;
    let mut converged = false;
    let singular = |detail: String| ControlError::Singular {
        what: "the Hamiltonian matrix of the CARE".into(),
        detail,
    };
    while iterations < opts.max_sign_iterations {
        iterations += 1;
        let lu = z.clone().lu();
        let u = lu.u();
        let mut logdet = 0.0;
        for i in 0..nn {
            logdet += u[(i, i)].abs().ln();
        }
        let zinv = lu.try_inverse().ok_or_else(|| {
            singular(format!(
                "Z is singular at sign iteration {iterations}: an eigenvalue on the imaginary axis"
            ))
        })?;
        if zinv.iter().any(|x| !x.is_finite()) || !logdet.is_finite() {
            return Err(singular(format!(
                "Z^-1 overflowed at sign iteration {iterations}: an eigenvalue on or near the imaginary axis"
            )));
        }
        let mu = if scaled {
            (-logdet / nn as f64).exp()
        } else {
            1.0
        };
        let mut z_new = (&z * mu + zinv / mu) * 0.5;
        make_hamiltonian(&mut z_new, n);
        let change = (&z_new - &z).norm() / z_new.norm();
        z = z_new;
        if change < 1e-2 {
            scaled = false;
        }
        if change <= opts.sign_tolerance || (change < 1e-7 && change >= prev_change) {
            converged = true;
            break;
        }
        prev_change = change;
    }
    if !converged {
        return Err(ControlError::NoConvergence {
            method: "the matrix sign function of the Hamiltonian".into(),
            iterations,
            detail: format!(
                "relative change {prev_change:e} (eigenvalues near the imaginary axis?)"
            ),
        });
    }
    // [W12; W22 + I] P = -[W11 + I; W21]
    let mut lhs = DMatrix::<f64>::zeros(nn, n);
    let mut rhs = DMatrix::<f64>::zeros(nn, n);
    for i in 0..n {
        for j in 0..n {
            lhs[(i, j)] = z[(i, n + j)];
            lhs[(n + i, j)] = z[(n + i, n + j)] + if i == j { 1.0 } else { 0.0 };
            rhs[(i, j)] = -(z[(i, j)] + if i == j { 1.0 } else { 0.0 });
            rhs[(n + i, j)] = -z[(n + i, j)];
        }
    }
    let svd = SVD::try_new(lhs, true, true, f64::EPSILON, SVD_MAX_ITER * n).ok_or_else(|| {
        ControlError::NoConvergence {
            method: "the SVD of the sign function's subspace".into(),
            iterations: 0,
            detail: "no convergence".into(),
        }
    })?;
    let (smax, smin) = (svd.singular_values[0], svd.singular_values[n - 1]);
    if !(smin > 1e-12 * smax) {
        return Err(singular(format!(
            "its stable invariant subspace is not the graph of a matrix (singular values of \
             [W12; W22 + I] from {smax:e} down to {smin:e}): no stabilizing solution"
        )));
    }
    let mut p = svd
        .solve(&rhs, 0.0)
        .map_err(|e| singular(format!("least-squares solve: {e}")))?;
    symmetrize(&mut p);
    Ok((p, iterations))
}

/// The stabilizing solution of the CARE with default options; `n_cross` is the optional
/// cross weight N of the cost integral of x^T Q x + 2 x^T N u + u^T R u.
pub fn care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n_cross: Option<&DMatrix<f64>>,
) -> Result<CareSolution, ControlError> {
    care_with(a, b, q, r, n_cross, &CareOptions::default())
}

/// [`care`] with explicit options.
pub fn care_with(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n_cross: Option<&DMatrix<f64>>,
    opts: &CareOptions,
) -> Result<CareSolution, ControlError> {
    let pr = prepare(a, b, q, r, n_cross)?;
    pbh_checks(&pr)?;
    let n = pr.n;
    let (alpha, d, h) = if opts.balance {
        balance_hamiltonian(&pr.at, &pr.g, &pr.qt)
    } else {
        let mut h = DMatrix::<f64>::zeros(2 * n, 2 * n);
        for i in 0..n {
            for j in 0..n {
                h[(i, j)] = pr.at[(i, j)];
                h[(i, n + j)] = -pr.g[(i, j)];
                h[(n + i, j)] = -pr.qt[(i, j)];
                h[(n + i, n + j)] = -pr.at[(j, i)];
            }
        }
        (1.0, vec![1.0; n], h)
    };
    // The balanced problem, read back from H: A_b, G_b = alpha D^-1 G D^-1, Q_b = D Q D / alpha.
    let ab = h.view((0, 0), (n, n)).into_owned();
    let gb = -h.view((0, n), (n, n)).into_owned();
    let qb = -h.view((n, 0), (n, n)).into_owned();
    let (pb, sign_iterations) = sign_function_p(h, n, opts)?;
    let (pb, steps) = newton_refine(&ab, &gb, &qb, pb, opts.max_newton_steps);
    let p = DMatrix::from_fn(n, n, |i, j| alpha * pb[(i, j)] / (d[i] * d[j]));
    finish(&pr, p, opts, sign_iterations, steps)
}

/// The classical Newton-Kleinman iteration from a stabilizing gain `k0` (m x n, u = -K0 x):
/// solve (A - B K)^T P + P (A - B K) + Q + K^T R K - N K - K^T N^T = 0 for P, set
/// K = R^-1 (B^T P + N^T), repeat until P changes by less than 1e-14 relative or, below
/// 1e-5, the change stops halving (the rounding floor of an ill-conditioned problem); at most
/// `opts.max_newton_steps` + 40 steps. The same checks and final verification as [`care`].
pub fn care_newton_kleinman(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n_cross: Option<&DMatrix<f64>>,
    k0: &DMatrix<f64>,
    opts: &CareOptions,
) -> Result<CareSolution, ControlError> {
    let pr = prepare(a, b, q, r, n_cross)?;
    check_shape("Newton-Kleinman: initial gain K0", k0, b.ncols(), pr.n)?;
    check_finite("Newton-Kleinman: initial gain K0", k0)?;
    pbh_checks(&pr)?;
    // In the reduced problem the gain is K~ = K - R^-1 N^T and A - B K = A~ - B K~.
    let shift = match &pr.nx {
        Some(nc) => pr.r_chol.solve(&nc.transpose()),
        None => DMatrix::zeros(b.ncols(), pr.n),
    };
    let mut kt = k0 - &shift;
    let start = eigenvalues(&(&pr.at - &pr.b * &kt))?;
    let max_re = start.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
    if !(max_re < 0.0) {
        return Err(ControlError::BadParameter {
            what: "Newton-Kleinman: initial gain K0, largest real part of A - B K0".into(),
            value: max_re,
            requirement: "negative (K0 must stabilize)".into(),
        });
    }
    let max_steps = opts.max_newton_steps + 40;
    let mut p = DMatrix::<f64>::zeros(pr.n, pr.n);
    let mut steps = 0;
    let mut prev_change = f64::INFINITY;
    loop {
        let ac = &pr.at - &pr.b * &kt;
        let c = &pr.qt + kt.transpose() * &pr.r * &kt;
        let p_new = solve_lyapunov(&ac, &c)?;
        kt = pr.r_chol.solve(&(pr.b.transpose() * &p_new));
        let change = (&p_new - &p).norm();
        p = p_new;
        steps += 1;
        let rel_change = change / p.norm();
        // Converged, or at the rounding floor: quadratic convergence has stopped (from a
        // change of 1e-5 the next would be far below half of it).
        if rel_change <= 1e-14 || (rel_change < 1e-5 && rel_change > 0.5 * prev_change) {
            break;
        }
        prev_change = rel_change;
        if steps >= max_steps {
            return Err(ControlError::NoConvergence {
                method: "Newton-Kleinman".into(),
                iterations: steps,
                detail: format!("last change of P {:e} relative", change / p.norm()),
            });
        }
    }
    finish(&pr, p, opts, 0, steps)
}

/// The residual of the CARE at a given P: (||Res||_F, relative residual) as in
/// [`CareSolution`]. For checks of solutions from elsewhere.
pub fn care_residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n_cross: Option<&DMatrix<f64>>,
    p: &DMatrix<f64>,
) -> Result<(f64, f64), ControlError> {
    let pr = prepare(a, b, q, r, n_cross)?;
    check_shape("CARE residual: P", p, pr.n, pr.n)?;
    check_finite("CARE residual: P", p)?;
    let (_, abs, rel) = full_residual(&pr, p);
    Ok((abs, rel))
}
