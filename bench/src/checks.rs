//! Agreement checks, run before anything is timed.
//!
//! Two kinds: the peer against closed forms that need no derivation (the mass matrix as
//! corrected in the reading notes of the paper, and c at rest, which is the gradient of U),
//! and the peer against ours, entry by entry. Nothing is tuned to make them agree: a
//! disagreement is reported with the entry and the worst sample.

use std::collections::BTreeMap;
use std::ops::Range;

use crate::samples::Sample;

/// Names of the 12 compared entries: M_ij (row i, column j, 1-based) then c_i.
pub const ENTRY_NAMES: [&str; 12] = [
    "M11", "M12", "M13", "M21", "M22", "M23", "M31", "M32", "M33", "c1", "c2", "c3",
];

/// M and c of one sample, M row-major (`m[3 * i + j]` is M_ij).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Eval {
    pub m: [f64; 9],
    pub c: [f64; 3],
}

impl Eval {
    /// A vector of three compared in the slots of c (M left zero), e.g. accelerations.
    pub fn vector(v: [f64; 3]) -> Self {
        Eval { m: [0.0; 9], c: v }
    }

    /// From CasADi's column-major M.
    pub fn from_col_major(m: &[f64; 9], c: &[f64; 3]) -> Self {
        let mut r = [0.0; 9];
        for i in 0..3 {
            for j in 0..3 {
                r[3 * i + j] = m[i + 3 * j];
            }
        }
        Eval { m: r, c: *c }
    }

    fn entries(&self) -> [f64; 12] {
        let mut e = [0.0; 12];
        e[..9].copy_from_slice(&self.m);
        e[9..].copy_from_slice(&self.c);
        e
    }
}

/// The mass matrix in closed form (eq. (13) with the reading notes' corrections).
pub fn mass_matrix_closed_form(x: &Sample) -> [f64; 9] {
    let [m_t, m_p, _h, l, _x, _g] = x.p;
    let [_y, th, de] = x.q;
    let (phi, psi) = (x.s[3], x.s[6]);
    let m12 = m_p * l * (phi.sin() * th.sin() * (de - psi).cos() + phi.cos() * th.cos());
    let m13 = m_p * l * phi.sin() * th.cos() * (de - psi).sin();
    let m22 = m_p * l * l;
    let m33 = m_p * l * l * th.cos() * th.cos();
    [m_t + m_p, m12, m13, m12, m22, 0.0, m13, 0.0, m33]
}

/// c with q' = 0 and the ship at rest in its (tilted) pose: the gradient of U (eq. (11)).
pub fn gravity_closed_form(x: &Sample) -> [f64; 3] {
    let [m_t, m_p, _h, l, _x, g] = x.p;
    let [_y, th, de] = x.q;
    let (phi, psi) = (x.s[3], x.s[6]);
    [
        g * (m_t + m_p) * psi.cos() * phi.sin(),
        m_p * g * l * th.sin() * de.cos(),
        m_p * g * l * th.cos() * de.sin(),
    ]
}

/// The same sample with q' = 0 and the ship's rates and accelerations zero.
pub fn at_rest(x: &Sample) -> Sample {
    let mut r = ship_still(x);
    r.q_d = [0.0; 3];
    r
}

/// The ship's still (rates and accelerations zero), pose and q' kept.
pub fn ship_still(x: &Sample) -> Sample {
    let mut r = *x;
    for i in [1, 2, 4, 5, 7, 8] {
        r.s[i] = 0.0;
    }
    r
}

/// Heave folded into gravity: z and z' drop out of the equations and z'' acts as a change
/// of g, so c at this point must equal c at the returned one (z = z' = z'' = 0, g + z'').
pub fn heave_as_gravity(x: &Sample) -> Sample {
    let mut r = *x;
    r.p[5] += x.s[2];
    r.s[0] = 0.0;
    r.s[1] = 0.0;
    r.s[2] = 0.0;
    r
}

/// The point moved along q' by `t` (q + t q'), for finite differences of M.
pub fn moved(x: &Sample, t: f64) -> Sample {
    let mut r = *x;
    for i in 0..3 {
        r.q[i] += t * x.q_d[i];
    }
    r
}

/// Energy balance of the velocity terms with the ship still: q'^T (c - c_rest) must equal
/// q'^T (dM/dt) q' / 2 (dM/dt = dM/dq q', by central differences with step `eps`), since
/// dM/dt - 2C is skew. Takes the evaluations at x, at rest, and at q -+ eps q'; returns
/// the difference of the two sides relative to the sum of the magnitudes of their terms.
pub fn power_balance(x: &Sample, e: &Eval, rest: &Eval, back: &Eval, fwd: &Eval, eps: f64) -> f64 {
    let v = x.q_d;
    let (mut lhs, mut rhs, mut scale) = (0.0, 0.0, 0.0);
    for i in 0..3 {
        let t = v[i] * (e.c[i] - rest.c[i]);
        lhs += t;
        scale += t.abs();
        for j in 0..3 {
            let m_dot = (fwd.m[3 * i + j] - back.m[3 * i + j]) / (2.0 * eps);
            let t = 0.5 * v[i] * m_dot * v[j];
            rhs += t;
            scale += t.abs();
        }
    }
    if scale > 0.0 {
        (lhs - rhs).abs() / scale
    } else {
        0.0
    }
}

/// Worst relative disagreement per entry over many samples.
#[derive(Clone, Debug)]
pub struct Agreement {
    pub label: String,
    pub names: [&'static str; 12],
    /// per entry: (worst relative error, sample index, value a, value b)
    pub worst: [(f64, usize, f64, f64); 12],
    pub samples: usize,
}

impl Agreement {
    pub fn new(label: impl Into<String>) -> Self {
        Agreement {
            label: label.into(),
            names: ENTRY_NAMES,
            worst: [(0.0, 0, 0.0, 0.0); 12],
            samples: 0,
        }
    }

    /// Error of an entry relative to its own size, with a floor of 1e-3 of the largest
    /// entry of the same output (M or c) so that structural zeros compare sensibly.
    pub fn add(&mut self, index: usize, a: &Eval, b: &Eval) {
        let (ea, eb) = (a.entries(), b.entries());
        let scale = |r: Range<usize>| r.map(|k| ea[k].abs().max(eb[k].abs())).fold(0.0, f64::max);
        let (sm, sc) = (scale(0..9), scale(9..12));
        for k in 0..12 {
            let floor = 1e-3 * if k < 9 { sm } else { sc };
            let den = ea[k].abs().max(eb[k].abs()).max(floor);
            let err = if den > 0.0 {
                (ea[k] - eb[k]).abs() / den
            } else {
                0.0
            };
            // NaN counts as the worst possible.
            let err = if err.is_nan() { f64::INFINITY } else { err };
            if err > self.worst[k].0 {
                self.worst[k] = (err, index, ea[k], eb[k]);
            }
        }
        self.samples += 1;
    }

    /// Worst error over a range of entries (`0..9` for M, `9..12` for c).
    pub fn max(&self, entries: Range<usize>) -> f64 {
        self.worst[entries].iter().map(|w| w.0).fold(0.0, f64::max)
    }

    /// Prints the result; returns whether all entries in the range are within `tol`.
    pub fn report(&self, entries: Range<usize>, tol: f64) -> bool {
        let ok = self.max(entries.clone()) <= tol;
        println!(
            "  {:<44} {:>5} samples, max rel. error {:.2e}  {}",
            self.label,
            self.samples,
            self.max(entries.clone()),
            if ok { "ok" } else { "DISAGREE" }
        );
        if !ok {
            for k in entries {
                let w = &self.worst[k];
                if w.0 > tol {
                    println!(
                        "      {}: rel. error {:.3e} at sample {}: {:.12e} vs {:.12e}",
                        self.names[k], w.0, w.1, w.2, w.3
                    );
                }
            }
        }
        ok
    }
}

/// Worst relative disagreement per entry over many samples, for outputs of any length
/// (the linearization's): each entry has a name and a group (a row of one matrix, or one
/// vector), and its error is relative to its own size with a floor of `floor` times the
/// largest entry of its group in the same sample, so that structural zeros and entries
/// that are small by cancellation compare sensibly.
#[derive(Clone, Debug)]
pub struct EntryAgreement {
    pub label: String,
    names: Vec<(String, usize)>,
    floor: f64,
    /// per entry: (worst relative error, sample index, value a, value b)
    worst: Vec<(f64, usize, f64, f64)>,
    pub samples: usize,
}

impl EntryAgreement {
    pub fn new(label: impl Into<String>, names: Vec<(String, usize)>, floor: f64) -> Self {
        let n = names.len();
        EntryAgreement {
            label: label.into(),
            names,
            floor,
            worst: vec![(0.0, 0, 0.0, 0.0); n],
            samples: 0,
        }
    }

    pub fn add(&mut self, index: usize, a: &[f64], b: &[f64]) {
        assert!(a.len() == self.names.len() && b.len() == self.names.len());
        let mut scale: BTreeMap<usize, f64> = BTreeMap::new();
        for (k, (_, g)) in self.names.iter().enumerate() {
            let s = scale.entry(*g).or_insert(0.0);
            *s = s.max(a[k].abs()).max(b[k].abs());
        }
        for k in 0..a.len() {
            let floor = self.floor * scale[&self.names[k].1];
            let den = a[k].abs().max(b[k].abs()).max(floor);
            let err = if a[k] == b[k] {
                0.0
            } else if den > 0.0 {
                (a[k] - b[k]).abs() / den
            } else {
                f64::INFINITY
            };
            // NaN counts as the worst possible.
            let err = if err.is_nan() { f64::INFINITY } else { err };
            if err > self.worst[k].0 {
                self.worst[k] = (err, index, a[k], b[k]);
            }
        }
        self.samples += 1;
    }

    /// The worst error over all entries.
    pub fn max(&self) -> f64 {
        self.worst.iter().map(|w| w.0).fold(0.0, f64::max)
    }

    /// Prints the result, and every entry above `tol` with its worst sample; returns
    /// whether all entries are within `tol`.
    pub fn report(&self, tol: f64) -> bool {
        let ok = self.max() <= tol;
        println!(
            "  {:<60} {:>5} samples, max rel. error {:.2e}  {}",
            self.label,
            self.samples,
            self.max(),
            if ok { "ok" } else { "DISAGREE" }
        );
        if !ok {
            for (k, w) in self.worst.iter().enumerate() {
                if w.0 > tol {
                    println!(
                        "      {}: rel. error {:.3e} at sample {}: {:.12e} vs {:.12e}",
                        self.names[k].0, w.0, w.1, w.2, w.3
                    );
                }
            }
        }
        ok
    }
}
