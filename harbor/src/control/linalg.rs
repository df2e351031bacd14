//! Dense linear algebra the control module needs beyond nalgebra: input checks, a real Schur
//! form that cannot hang, eigenvalues, and the Lyapunov equation (Bartels-Stewart).

use super::error::ControlError;
use nalgebra::{Complex, DMatrix, Schur};

/// `m` has `rows x cols` entries, or a [`ControlError::Dimension`] naming `what`.
pub(crate) fn check_shape(
    what: &str,
    m: &DMatrix<f64>,
    rows: usize,
    cols: usize,
) -> Result<(), ControlError> {
    if m.nrows() != rows || m.ncols() != cols {
        return Err(ControlError::Dimension {
            what: what.to_string(),
            expected: format!("{rows} x {cols}"),
            got: format!("{} x {}", m.nrows(), m.ncols()),
        });
    }
    Ok(())
}

/// Every entry of `m` is finite, or a [`ControlError::NonFinite`] naming the first that is not.
pub(crate) fn check_finite(what: &str, m: &DMatrix<f64>) -> Result<(), ControlError> {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            let v = m[(i, j)];
            if !v.is_finite() {
                return Err(ControlError::NonFinite {
                    what: what.to_string(),
                    row: i,
                    col: j,
                    value: v,
                });
            }
        }
    }
    Ok(())
}

/// Every entry of the slice is finite, or an error naming `what()` and the index (the name
/// is built only on failure: this runs in the controllers' hot path).
pub(crate) fn check_finite_slice(
    what: impl FnOnce() -> String,
    v: &[f64],
) -> Result<(), ControlError> {
    match v.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(i) => Err(ControlError::NonFinite {
            what: what(),
            row: i,
            col: 0,
            value: v[i],
        }),
    }
}

/// `m` is symmetric to `1e-10` relative to its largest entry (round-off from forming
/// `C^T C` and the like is far below that; a matrix typed wrong is far above).
pub(crate) fn check_symmetric(what: &str, m: &DMatrix<f64>) -> Result<(), ControlError> {
    let scale = m.amax();
    for j in 0..m.ncols() {
        for i in 0..j {
            let d = (m[(i, j)] - m[(j, i)]).abs();
            if d > 1e-10 * scale {
                return Err(ControlError::NotSymmetric {
                    what: what.to_string(),
                    row: i,
                    col: j,
                    difference: d,
                });
            }
        }
    }
    Ok(())
}

/// `(m + m^T) / 2`.
pub(crate) fn symmetrize(m: &mut DMatrix<f64>) {
    let n = m.nrows();
    for j in 0..n {
        for i in 0..j {
            let s = 0.5 * (m[(i, j)] + m[(j, i)]);
            m[(i, j)] = s;
            m[(j, i)] = s;
        }
    }
}

/// A deterministic orthogonal matrix (the Q of the QR factorization of a fixed pseudo-random
/// matrix), to move a matrix on which the Schur iteration stalls to another basis.
fn scrambler(n: usize, seed: u64) -> DMatrix<f64> {
    let mut state = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    let m = DMatrix::from_fn(n, n, |_, _| {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    });
    m.qr().q()
}

/// The real Schur form `a = u t u^T` (`u` orthogonal, `t` quasi-upper-triangular).
///
/// nalgebra's implicit double-shift QR has no exceptional shifts, so on some matrices (cyclic
/// permutations, for one) it would iterate forever; here it is capped at `40 n + 100` sweeps
/// and, when it stalls, rerun on `z^T a z` for a fixed orthogonal `z` (then `u = z u'`).
pub(crate) fn schur(a: &DMatrix<f64>) -> Result<(DMatrix<f64>, DMatrix<f64>), ControlError> {
    let n = a.nrows();
    let max_iter = 40 * n + 100;
    if let Some(s) = Schur::try_new(a.clone(), f64::EPSILON, max_iter) {
        return Ok(s.unpack());
    }
    for seed in 1..=3u64 {
        let z = scrambler(n, seed);
        let b = z.transpose() * a * &z;
        if let Some(s) = Schur::try_new(b, f64::EPSILON, max_iter) {
            let (u, t) = s.unpack();
            return Ok((z * u, t));
        }
    }
    Err(ControlError::NoConvergence {
        method: "the real Schur decomposition (QR algorithm)".into(),
        iterations: max_iter,
        detail: format!("a {n} x {n} matrix, also after three changes of basis"),
    })
}

/// The diagonal blocks of a quasi-triangular `t`: (first index, size 1 or 2).
pub(crate) fn schur_blocks(t: &DMatrix<f64>) -> Result<Vec<(usize, usize)>, ControlError> {
    let n = t.nrows();
    let mut blocks = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        if i + 1 < n && t[(i + 1, i)] != 0.0 {
            if i + 2 < n && t[(i + 2, i + 1)] != 0.0 {
                return Err(ControlError::NoConvergence {
                    method: "the real Schur decomposition".into(),
                    iterations: 0,
                    detail: format!("two consecutive subdiagonal entries at row {}", i + 1),
                });
            }
            blocks.push((i, 2));
            i += 2;
        } else {
            blocks.push((i, 1));
            i += 1;
        }
    }
    Ok(blocks)
}

/// The eigenvalues of the quasi-triangular `t`, block by block.
pub(crate) fn schur_eigenvalues(t: &DMatrix<f64>) -> Result<Vec<Complex<f64>>, ControlError> {
    let mut out = Vec::with_capacity(t.nrows());
    for (i, size) in schur_blocks(t)? {
        if size == 1 {
            out.push(Complex::new(t[(i, i)], 0.0));
        } else {
            let (a, b, c, d) = (t[(i, i)], t[(i, i + 1)], t[(i + 1, i)], t[(i + 1, i + 1)]);
            let half = 0.5 * (a - d);
            let disc = half * half + b * c;
            let mean = 0.5 * (a + d);
            if disc >= 0.0 {
                let s = disc.sqrt();
                out.push(Complex::new(mean + s, 0.0));
                out.push(Complex::new(mean - s, 0.0));
            } else {
                let s = (-disc).sqrt();
                out.push(Complex::new(mean, s));
                out.push(Complex::new(mean, -s));
            }
        }
    }
    Ok(out)
}

/// The eigenvalues of `a` (balanced first, which changes no eigenvalue and sharpens them for
/// badly scaled matrices).
pub(crate) fn eigenvalues(a: &DMatrix<f64>) -> Result<Vec<Complex<f64>>, ControlError> {
    let mut b = a.clone();
    nalgebra::linalg::balancing::balance_parlett_reinsch(&mut b);
    let (_, t) = schur(&b)?;
    schur_eigenvalues(&t)
}

/// Solves the small Sylvester equation `t1^T y + y t2 = rhs` (`t1` is p x p, `t2` q x q,
/// p, q <= 2) by Gaussian elimination with complete pivoting on its Kronecker form.
/// `None` when the pivot falls below `tiny` (t1 and -t2 share an eigenvalue).
fn small_sylvester(
    t1: &[[f64; 2]; 2],
    p: usize,
    t2: &[[f64; 2]; 2],
    q: usize,
    rhs: &[[f64; 2]; 2],
    tiny: f64,
) -> Option<[[f64; 2]; 2]> {
    let size = p * q;
    let idx = |a: usize, b: usize| a + p * b;
    let mut m = [[0.0f64; 4]; 4];
    let mut v = [0.0f64; 4];
    for a in 0..p {
        for b in 0..q {
            let r = idx(a, b);
            v[r] = rhs[a][b];
            for a2 in 0..p {
                m[r][idx(a2, b)] += t1[a2][a];
            }
            for b2 in 0..q {
                m[r][idx(a, b2)] += t2[b2][b];
            }
        }
    }
    let mut col_perm = [0usize, 1, 2, 3];
    for k in 0..size {
        // complete pivoting
        let (mut pr, mut pc, mut best) = (k, k, -1.0);
        for (i, row) in m.iter().enumerate().take(size).skip(k) {
            for (j, &x) in row.iter().enumerate().take(size).skip(k) {
                if x.abs() > best {
                    best = x.abs();
                    pr = i;
                    pc = j;
                }
            }
        }
        if !(best > tiny) {
            return None;
        }
        m.swap(k, pr);
        v.swap(k, pr);
        if pc != k {
            for row in m.iter_mut() {
                row.swap(k, pc);
            }
            col_perm.swap(k, pc);
        }
        for i in k + 1..size {
            let f = m[i][k] / m[k][k];
            if f != 0.0 {
                for j in k..size {
                    m[i][j] -= f * m[k][j];
                }
                v[i] -= f * v[k];
            }
        }
    }
    let mut z = [0.0f64; 4];
    for k in (0..size).rev() {
        let mut s = v[k];
        for j in k + 1..size {
            s -= m[k][j] * z[j];
        }
        z[k] = s / m[k][k];
    }
    let mut sol = [0.0f64; 4];
    for k in 0..size {
        sol[col_perm[k]] = z[k];
    }
    let mut y = [[0.0f64; 2]; 2];
    for a in 0..p {
        for b in 0..q {
            y[a][b] = sol[idx(a, b)];
        }
    }
    Some(y)
}

/// Solves the Lyapunov equation `A^T X + X A + C = 0` for symmetric `C` (Bartels-Stewart:
/// the real Schur form `A = U T U^T`, then `T^T Y + Y T = -U^T C U` block by block, upper
/// blocks only since `Y` is symmetric, and `X = U Y U^T`). The solution is unique when no
/// two eigenvalues of A add up to zero; otherwise (a stable A never has such a pair) the
/// error is [`ControlError::Singular`].
pub fn solve_lyapunov(a: &DMatrix<f64>, c: &DMatrix<f64>) -> Result<DMatrix<f64>, ControlError> {
    let n = a.nrows();
    check_shape("Lyapunov equation: A", a, n, n)?;
    check_shape("Lyapunov equation: C", c, n, n)?;
    if n == 0 {
        return Err(ControlError::Dimension {
            what: "Lyapunov equation: A".into(),
            expected: "at least 1 x 1".into(),
            got: "0 x 0".into(),
        });
    }
    check_finite("Lyapunov equation: A", a)?;
    check_finite("Lyapunov equation: C", c)?;
    check_symmetric("Lyapunov equation: C", c)?;
    let (u, t) = schur(a)?;
    lyapunov_schur(&u, &t, c)
}

/// [`solve_lyapunov`] on a Schur form already computed.
pub(crate) fn lyapunov_schur(
    u: &DMatrix<f64>,
    t: &DMatrix<f64>,
    c: &DMatrix<f64>,
) -> Result<DMatrix<f64>, ControlError> {
    let n = t.nrows();
    let blocks = schur_blocks(t)?;
    let ct = u.transpose() * c * u;
    let tiny = (f64::EPSILON * t.norm()).max(f64::MIN_POSITIVE);
    let mut y = DMatrix::<f64>::zeros(n, n);
    let get2 = |m: &DMatrix<f64>, i0: usize, p: usize| {
        let mut out = [[0.0; 2]; 2];
        for (a, row) in out.iter_mut().enumerate().take(p) {
            for (b, x) in row.iter_mut().enumerate().take(p) {
                *x = m[(i0 + a, i0 + b)];
            }
        }
        out
    };
    for (bk, &(k0, p)) in blocks.iter().enumerate() {
        let tk = get2(t, k0, p);
        for &(l0, q) in &blocks[bk..] {
            let tl = get2(t, l0, q);
            let mut rhs = [[0.0; 2]; 2];
            for (a, row) in rhs.iter_mut().enumerate().take(p) {
                for (b, r) in row.iter_mut().enumerate().take(q) {
                    let (i, j) = (k0 + a, l0 + b);
                    let mut s = -ct[(i, j)];
                    for r2 in 0..k0 {
                        s -= t[(r2, i)] * y[(r2, j)];
                    }
                    for c2 in 0..l0 {
                        s -= y[(i, c2)] * t[(c2, j)];
                    }
                    *r = s;
                }
            }
            let sol = small_sylvester(&tk, p, &tl, q, &rhs, tiny).ok_or_else(|| {
                ControlError::Singular {
                    what: "the Lyapunov operator A^T X + X A".into(),
                    detail: format!(
                        "eigenvalues of A add up to zero (diagonal blocks at {k0} and {l0} of its Schur form)"
                    ),
                }
            })?;
            for (a, row) in sol.iter().enumerate().take(p) {
                for (b, &x) in row.iter().enumerate().take(q) {
                    y[(k0 + a, l0 + b)] = x;
                    y[(l0 + b, k0 + a)] = x;
                }
            }
        }
    }
    let mut x = u * y * u.transpose();
    symmetrize(&mut x);
    if let Err(e) = check_finite("Lyapunov solution", &x) {
        return Err(ControlError::Singular {
            what: "the Lyapunov operator A^T X + X A".into(),
            detail: format!("the solution overflowed ({e})"),
        });
    }
    Ok(x)
}
