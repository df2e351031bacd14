//! CasADi's generated C for the crane's linearization, called through its C API.
//!
//! `peer/casadi_crane.py` emits four functions into `crane_casadi_lin.c`, all with the inputs
//! (p[6], q[3], q_d[3], s[9], u[1]):
//! * `crane_casadi_lin` and `crane_casadi_lin_cse`: A (6 x 6), B (6 x 1), E0, E1, E2 (6 x 3
//!   each) and q'' (3), the jacobians of x' = (q', solve(M, f - c)) (see [`LinOut`]);
//! * `crane_casadi_jac` and `crane_casadi_jac_cse`: the partial derivatives of the residual
//!   that our `jacobians` returns (see [`JacOut`]).
//!
//! Every matrix is dense and column-major, as nalgebra's. `build.rs` compiles the file at
//! -O3 (`cfg(peer_casadi_lin)`) and, on x86-64, a renamed copy at -O3 -mavx2
//! (`cfg(peer_casadi_lin_avx2)`).

use crate::peer::Variant;
use crate::samples::Sample;

/// Which pair of functions: the linearization or the residual's partial derivatives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A, B, E0..E2, q''.
    Lin,
    /// M, c - f and their partial derivatives.
    Jac,
}

/// The name of the C function of `kind` in build `variant`.
pub fn name(kind: Kind, variant: Variant) -> &'static str {
    match (kind, variant) {
        (Kind::Lin, Variant::Plain) => "crane_casadi_lin",
        (Kind::Lin, Variant::Cse) => "crane_casadi_lin_cse",
        (Kind::Lin, Variant::PlainAvx2) => "crane_casadi_avx2_lin",
        (Kind::Lin, Variant::CseAvx2) => "crane_casadi_avx2_lin_cse",
        (Kind::Jac, Variant::Plain) => "crane_casadi_jac",
        (Kind::Jac, Variant::Cse) => "crane_casadi_jac_cse",
        (Kind::Jac, Variant::PlainAvx2) => "crane_casadi_avx2_jac",
        (Kind::Jac, Variant::CseAvx2) => "crane_casadi_avx2_jac_cse",
    }
}

/// Whether the peer of the linearization was compiled in (see `build.rs`).
pub const AVAILABLE: bool = cfg!(peer_casadi_lin);

/// The outputs of `crane_casadi_lin`, column-major: x' = A x + B u + E0 s + E1 s' + E2 s''
/// with x = (q, q') = (y, theta, delta, y', theta', delta'), u = (f_y), s = (z, phi, psi).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinOut {
    pub a: [f64; 36],
    pub b: [f64; 6],
    pub e: [[f64; 18]; 3],
    pub q_dd: [f64; 3],
}

impl Default for LinOut {
    fn default() -> Self {
        LinOut {
            a: [0.0; 36],
            b: [0.0; 6],
            e: [[0.0; 18]; 3],
            q_dd: [0.0; 3],
        }
    }
}

impl LinOut {
    /// Every entry in a fixed order (A, B, E0, E1, E2, q''), for comparisons.
    pub fn entries(&self) -> Vec<f64> {
        let mut v = Vec::with_capacity(99);
        v.extend_from_slice(&self.a);
        v.extend_from_slice(&self.b);
        for e in &self.e {
            v.extend_from_slice(e);
        }
        v.extend_from_slice(&self.q_dd);
        v
    }

    /// The names of [`LinOut::entries`], each with its group: the block (A, B, E0, E1, E2,
    /// q'') and, in a matrix, the row it belongs to, `8 * block + row` (a vector is one
    /// group).
    pub fn names() -> Vec<(String, usize)> {
        let x = ["y", "theta", "delta", "y'", "theta'", "delta'"];
        let s = [
            ["z", "phi", "psi"],
            ["z'", "phi'", "psi'"],
            ["z''", "phi''", "psi''"],
        ];
        let mut v = Vec::with_capacity(99);
        for xc in x {
            for (r, xr) in x.iter().enumerate() {
                v.push((format!("A[{xr}'/d{xc}]"), r));
            }
        }
        for xr in x {
            v.push((format!("B[{xr}'/df_y]"), 8));
        }
        for (k, sk) in s.iter().enumerate() {
            for sc in sk {
                for (r, xr) in x.iter().enumerate() {
                    v.push((format!("E{k}[{xr}'/d{sc}]"), 8 * (2 + k) + r));
                }
            }
        }
        for xr in &x[..3] {
            v.push((format!("{xr}''"), 8 * 5));
        }
        v
    }
}

/// The outputs of `crane_casadi_jac`, column-major: M, c - f, d(c - f)/dq, /dq',
/// /d(z, phi, psi), /d(rates), /d(accelerations), /df_y, dM/dq_k (k = y, theta, delta) and
/// dM/ds_k (k = z, phi, psi).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JacOut {
    pub m: [f64; 9],
    pub c_minus_f: [f64; 3],
    pub q: [f64; 9],
    pub q_d: [f64; 9],
    pub s: [[f64; 9]; 3],
    pub u: [f64; 3],
    pub m_q: [[f64; 9]; 3],
    pub m_s: [[f64; 9]; 3],
}

impl Default for JacOut {
    fn default() -> Self {
        JacOut {
            m: [0.0; 9],
            c_minus_f: [0.0; 3],
            q: [0.0; 9],
            q_d: [0.0; 9],
            s: [[0.0; 9]; 3],
            u: [0.0; 3],
            m_q: [[0.0; 9]; 3],
            m_s: [[0.0; 9]; 3],
        }
    }
}

impl JacOut {
    /// The blocks in output order with their names.
    fn blocks(&self) -> Vec<(String, &[f64])> {
        let mut v: Vec<(String, &[f64])> = vec![
            ("M".into(), &self.m[..]),
            ("c-f".into(), &self.c_minus_f[..]),
            ("dr/dq".into(), &self.q[..]),
            ("dr/dq'".into(), &self.q_d[..]),
        ];
        for (k, name) in ["dr/ds", "dr/ds'", "dr/ds''"].iter().enumerate() {
            v.push((name.to_string(), &self.s[k][..]));
        }
        v.push(("dr/du".into(), &self.u[..]));
        for (k, q) in ["y", "theta", "delta"].iter().enumerate() {
            v.push((format!("dM/d{q}"), &self.m_q[k][..]));
        }
        for (k, s) in ["z", "phi", "psi"].iter().enumerate() {
            v.push((format!("dM/d{s}"), &self.m_s[k][..]));
        }
        v
    }

    /// Every entry in output order, for comparisons.
    pub fn entries(&self) -> Vec<f64> {
        self.blocks()
            .into_iter()
            .flat_map(|(_, b)| b.to_vec())
            .collect()
    }

    /// The names of [`JacOut::entries`] (`dr/dq[2,3]`: row 2, column 3, 1-based), each with
    /// its group: the block it belongs to (M, c - f, each partial derivative).
    pub fn names() -> Vec<(String, usize)> {
        let mut v = Vec::new();
        for (k, (name, b)) in JacOut::default().blocks().into_iter().enumerate() {
            let cols = b.len() / 3;
            for c in 0..cols {
                for r in 0..3 {
                    v.push((format!("{name}[{},{}]", r + 1, c + 1), k));
                }
            }
        }
        v
    }
}

#[cfg(peer_casadi_lin)]
mod ffi {
    // The C file is generated with casadi_int = long long int and casadi_real = double.
    pub type CasadiInt = std::ffi::c_longlong;

    pub type EvalFn = unsafe extern "C" fn(
        arg: *const *const f64,
        res: *const *mut f64,
        iw: *mut CasadiInt,
        w: *mut f64,
        mem: std::ffi::c_int,
    ) -> std::ffi::c_int;
    pub type WorkFn = unsafe extern "C" fn(
        sz_arg: *mut CasadiInt,
        sz_res: *mut CasadiInt,
        sz_iw: *mut CasadiInt,
        sz_w: *mut CasadiInt,
    ) -> std::ffi::c_int;

    /// Declares CasADi's entry points `name` and `name_work` for each name.
    macro_rules! casadi_fns {
        ($($name:ident, $work:ident;)*) => {
            unsafe extern "C" {
                $(
                    pub fn $name(
                        arg: *const *const f64,
                        res: *const *mut f64,
                        iw: *mut CasadiInt,
                        w: *mut f64,
                        mem: std::ffi::c_int,
                    ) -> std::ffi::c_int;
                    pub fn $work(
                        sz_arg: *mut CasadiInt,
                        sz_res: *mut CasadiInt,
                        sz_iw: *mut CasadiInt,
                        sz_w: *mut CasadiInt,
                    ) -> std::ffi::c_int;
                )*
            }
        };
    }

    casadi_fns! {
        crane_casadi_lin, crane_casadi_lin_work;
        crane_casadi_lin_cse, crane_casadi_lin_cse_work;
        crane_casadi_jac, crane_casadi_jac_work;
        crane_casadi_jac_cse, crane_casadi_jac_cse_work;
    }

    // The -mavx2 copy (see build.rs): the same functions under a prefixed name.
    #[cfg(peer_casadi_lin_avx2)]
    pub mod avx2 {
        use super::CasadiInt;
        casadi_fns! {
            crane_casadi_avx2_lin, crane_casadi_avx2_lin_work;
            crane_casadi_avx2_lin_cse, crane_casadi_avx2_lin_cse_work;
            crane_casadi_avx2_jac, crane_casadi_avx2_jac_work;
            crane_casadi_avx2_jac_cse, crane_casadi_avx2_jac_cse_work;
        }
    }
}

/// One CasADi function of the linearization with its work arrays, allocated once.
#[cfg(peer_casadi_lin)]
pub struct LinPeer {
    eval: ffi::EvalFn,
    kind: Kind,
    arg: Vec<*const f64>,
    res: Vec<*mut f64>,
    iw: Vec<ffi::CasadiInt>,
    w: Vec<f64>,
}

#[cfg(peer_casadi_lin)]
impl LinPeer {
    /// The function with its work arrays; None when the peer is not compiled in, or for
    /// the AVX2 copy when it is not built or the CPU lacks AVX2.
    pub fn new(kind: Kind, variant: Variant) -> Option<Self> {
        use ffi::*;
        let (eval, work): (EvalFn, WorkFn) = match (kind, variant) {
            (Kind::Lin, Variant::Plain) => (crane_casadi_lin, crane_casadi_lin_work),
            (Kind::Lin, Variant::Cse) => (crane_casadi_lin_cse, crane_casadi_lin_cse_work),
            (Kind::Jac, Variant::Plain) => (crane_casadi_jac, crane_casadi_jac_work),
            (Kind::Jac, Variant::Cse) => (crane_casadi_jac_cse, crane_casadi_jac_cse_work),
            _ => avx2(kind, variant)?,
        };
        let (mut n_arg, mut n_res, mut n_iw, mut n_w) = (0, 0, 0, 0);
        // SAFETY: the work query only writes the four sizes.
        let rc = unsafe { work(&mut n_arg, &mut n_res, &mut n_iw, &mut n_w) };
        assert_eq!(rc, 0, "{}_work failed", name(kind, variant));
        let outputs = match kind {
            Kind::Lin => 6,
            Kind::Jac => 14,
        };
        assert!(
            n_arg >= 5 && n_res >= outputs,
            "unexpected CasADi signature"
        );
        let size = |n: CasadiInt| usize::try_from(n).expect("CasADi work size");
        Some(LinPeer {
            eval,
            kind,
            arg: vec![std::ptr::null(); size(n_arg)],
            res: vec![std::ptr::null_mut(); size(n_res)],
            iw: vec![0; size(n_iw).max(1)],
            w: vec![0.0; size(n_w).max(1)],
        })
    }

    #[inline]
    fn call(&mut self, x: &Sample) {
        self.arg[0] = x.p.as_ptr();
        self.arg[1] = x.q.as_ptr();
        self.arg[2] = x.q_d.as_ptr();
        self.arg[3] = x.s.as_ptr();
        self.arg[4] = &x.f_y;
        // SAFETY: the argument and result arrays hold at least n_arg / n_res pointers, set
        // by the caller to arrays of the sizes the function declares (6, 3, 3, 9, 1 in; see
        // LinOut and JacOut out); the work arrays have the sizes the function asked for.
        let rc = unsafe {
            (self.eval)(
                self.arg.as_ptr(),
                self.res.as_ptr(),
                self.iw.as_mut_ptr(),
                self.w.as_mut_ptr(),
                0,
            )
        };
        debug_assert_eq!(rc, 0);
    }

    /// The linearization at one sample (a function of [`Kind::Lin`]).
    #[inline]
    pub fn lin(&mut self, x: &Sample, out: &mut LinOut) {
        debug_assert_eq!(self.kind, Kind::Lin);
        self.res[0] = out.a.as_mut_ptr();
        self.res[1] = out.b.as_mut_ptr();
        for (k, e) in out.e.iter_mut().enumerate() {
            self.res[2 + k] = e.as_mut_ptr();
        }
        self.res[5] = out.q_dd.as_mut_ptr();
        self.call(x);
    }

    /// The residual's partial derivatives at one sample (a function of [`Kind::Jac`]).
    #[inline]
    pub fn jac(&mut self, x: &Sample, out: &mut JacOut) {
        debug_assert_eq!(self.kind, Kind::Jac);
        self.res[0] = out.m.as_mut_ptr();
        self.res[1] = out.c_minus_f.as_mut_ptr();
        self.res[2] = out.q.as_mut_ptr();
        self.res[3] = out.q_d.as_mut_ptr();
        for k in 0..3 {
            self.res[4 + k] = out.s[k].as_mut_ptr();
        }
        self.res[7] = out.u.as_mut_ptr();
        for k in 0..3 {
            self.res[8 + k] = out.m_q[k].as_mut_ptr();
            self.res[11 + k] = out.m_s[k].as_mut_ptr();
        }
        self.call(x);
    }
}

/// The entry points of the -mavx2 copy, where it is built and the CPU can run it.
#[cfg(peer_casadi_lin)]
fn avx2(kind: Kind, variant: Variant) -> Option<(ffi::EvalFn, ffi::WorkFn)> {
    #[cfg(peer_casadi_lin_avx2)]
    if std::is_x86_feature_detected!("avx2") {
        use ffi::avx2::*;
        return Some(match (kind, variant) {
            (Kind::Lin, Variant::PlainAvx2) => (crane_casadi_avx2_lin, crane_casadi_avx2_lin_work),
            (Kind::Lin, _) => (crane_casadi_avx2_lin_cse, crane_casadi_avx2_lin_cse_work),
            (Kind::Jac, Variant::PlainAvx2) => (crane_casadi_avx2_jac, crane_casadi_avx2_jac_work),
            (Kind::Jac, _) => (crane_casadi_avx2_jac_cse, crane_casadi_avx2_jac_cse_work),
        });
    }
    let _ = (kind, variant);
    None
}

/// Stand-in when the peer is not compiled in: `new` gives None.
#[cfg(not(peer_casadi_lin))]
pub struct LinPeer(());

#[cfg(not(peer_casadi_lin))]
impl LinPeer {
    /// The function with its work arrays; None when the peer is not compiled in.
    pub fn new(_kind: Kind, _variant: Variant) -> Option<Self> {
        None
    }

    pub fn lin(&mut self, _x: &Sample, _out: &mut LinOut) {
        unreachable!("{}", crate::PEER_HELP)
    }

    pub fn jac(&mut self, _x: &Sample, _out: &mut JacOut) {
        unreachable!("{}", crate::PEER_HELP)
    }
}
