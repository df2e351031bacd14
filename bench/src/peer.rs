//! CasADi's generated C for M and c, called through its C API.
//!
//! `peer/casadi_crane.py` emits two functions into one C file: `crane_casadi` (the SX
//! function as built) and `crane_casadi_cse` (the same with CasADi's common subexpression
//! elimination). Both have the inputs (p[6], q[3], q_d[3], s[9]) and the outputs
//! (M dense 3x3 column-major, c[3]).

use crate::samples::Sample;

/// Which of the two emitted CasADi functions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variant {
    /// The SX graph as built by the derivation.
    Plain,
    /// With CasADi's `cse` option.
    Cse,
    /// `Plain` compiled with -mavx2 (x86-64 with AVX2 only).
    PlainAvx2,
    /// `Cse` compiled with -mavx2 (x86-64 with AVX2 only).
    CseAvx2,
}

impl Variant {
    pub const ALL: [Variant; 4] = [
        Variant::Plain,
        Variant::Cse,
        Variant::PlainAvx2,
        Variant::CseAvx2,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Variant::Plain => "crane_casadi",
            Variant::Cse => "crane_casadi_cse",
            Variant::PlainAvx2 => "crane_casadi_avx2",
            Variant::CseAvx2 => "crane_casadi_avx2_cse",
        }
    }
}

/// Whether the peer was compiled in (see `build.rs`).
pub const AVAILABLE: bool = cfg!(peer_casadi);

#[cfg(peer_casadi)]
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

    unsafe extern "C" {
        pub fn crane_casadi(
            arg: *const *const f64,
            res: *const *mut f64,
            iw: *mut CasadiInt,
            w: *mut f64,
            mem: std::ffi::c_int,
        ) -> std::ffi::c_int;
        pub fn crane_casadi_work(
            sz_arg: *mut CasadiInt,
            sz_res: *mut CasadiInt,
            sz_iw: *mut CasadiInt,
            sz_w: *mut CasadiInt,
        ) -> std::ffi::c_int;
        pub fn crane_casadi_cse(
            arg: *const *const f64,
            res: *const *mut f64,
            iw: *mut CasadiInt,
            w: *mut f64,
            mem: std::ffi::c_int,
        ) -> std::ffi::c_int;
        pub fn crane_casadi_cse_work(
            sz_arg: *mut CasadiInt,
            sz_res: *mut CasadiInt,
            sz_iw: *mut CasadiInt,
            sz_w: *mut CasadiInt,
        ) -> std::ffi::c_int;
    }

    // The -mavx2 copy (see build.rs): the same functions under a prefixed name.
    #[cfg(peer_casadi_avx2)]
    unsafe extern "C" {
        pub fn crane_casadi_avx2(
            arg: *const *const f64,
            res: *const *mut f64,
            iw: *mut CasadiInt,
            w: *mut f64,
            mem: std::ffi::c_int,
        ) -> std::ffi::c_int;
        pub fn crane_casadi_avx2_work(
            sz_arg: *mut CasadiInt,
            sz_res: *mut CasadiInt,
            sz_iw: *mut CasadiInt,
            sz_w: *mut CasadiInt,
        ) -> std::ffi::c_int;
        pub fn crane_casadi_avx2_cse(
            arg: *const *const f64,
            res: *const *mut f64,
            iw: *mut CasadiInt,
            w: *mut f64,
            mem: std::ffi::c_int,
        ) -> std::ffi::c_int;
        pub fn crane_casadi_avx2_cse_work(
            sz_arg: *mut CasadiInt,
            sz_res: *mut CasadiInt,
            sz_iw: *mut CasadiInt,
            sz_w: *mut CasadiInt,
        ) -> std::ffi::c_int;
    }
}

/// One CasADi function with its work arrays, allocated once.
#[cfg(peer_casadi)]
pub struct Casadi {
    eval: ffi::EvalFn,
    arg: Vec<*const f64>,
    res: Vec<*mut f64>,
    iw: Vec<ffi::CasadiInt>,
    w: Vec<f64>,
}

#[cfg(peer_casadi)]
impl Casadi {
    /// The function with its work arrays; None when the peer is not compiled in, or for
    /// the AVX2 copy when it is not built or the CPU lacks AVX2.
    pub fn new(variant: Variant) -> Option<Self> {
        let (eval, work): (ffi::EvalFn, ffi::WorkFn) = match variant {
            Variant::Plain => (ffi::crane_casadi, ffi::crane_casadi_work),
            Variant::Cse => (ffi::crane_casadi_cse, ffi::crane_casadi_cse_work),
            Variant::PlainAvx2 | Variant::CseAvx2 => avx2(variant)?,
        };
        let (mut n_arg, mut n_res, mut n_iw, mut n_w) = (0, 0, 0, 0);
        // SAFETY: the work query only writes the four sizes.
        let rc = unsafe { work(&mut n_arg, &mut n_res, &mut n_iw, &mut n_w) };
        assert_eq!(rc, 0, "{}_work failed", variant.name());
        assert!(n_arg >= 4 && n_res >= 2, "unexpected CasADi signature");
        let size = |n: ffi::CasadiInt| usize::try_from(n).expect("CasADi work size");
        Some(Casadi {
            eval,
            arg: vec![std::ptr::null(); size(n_arg)],
            res: vec![std::ptr::null_mut(); size(n_res)],
            iw: vec![0; size(n_iw).max(1)],
            w: vec![0.0; size(n_w).max(1)],
        })
    }

    /// M (column-major, so `m[i + 3 * j]` is M_ij) and c at one sample.
    #[inline]
    pub fn eval(&mut self, x: &Sample, m: &mut [f64; 9], c: &mut [f64; 3]) {
        self.arg[0] = x.p.as_ptr();
        self.arg[1] = x.q.as_ptr();
        self.arg[2] = x.q_d.as_ptr();
        self.arg[3] = x.s.as_ptr();
        self.res[0] = m.as_mut_ptr();
        self.res[1] = c.as_mut_ptr();
        // SAFETY: the argument and result arrays hold at least n_arg / n_res pointers to
        // arrays of the sizes the function declares (6, 3, 3, 9 in; 9, 3 out); the work
        // arrays have the sizes the function asked for.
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
}

/// The entry points of the -mavx2 copy, where it is built and the CPU can run it.
#[cfg(peer_casadi)]
fn avx2(variant: Variant) -> Option<(ffi::EvalFn, ffi::WorkFn)> {
    #[cfg(peer_casadi_avx2)]
    if std::is_x86_feature_detected!("avx2") {
        return Some(match variant {
            Variant::PlainAvx2 => (ffi::crane_casadi_avx2, ffi::crane_casadi_avx2_work),
            _ => (ffi::crane_casadi_avx2_cse, ffi::crane_casadi_avx2_cse_work),
        });
    }
    let _ = variant;
    None
}

/// Stand-in when the peer is not compiled in: `new` gives None.
#[cfg(not(peer_casadi))]
pub struct Casadi(());

#[cfg(not(peer_casadi))]
impl Casadi {
    /// The function with its work arrays; None when the peer is not compiled in.
    pub fn new(_variant: Variant) -> Option<Self> {
        None
    }

    pub fn eval(&mut self, _x: &Sample, _m: &mut [f64; 9], _c: &mut [f64; 3]) {
        unreachable!("{}", crate::PEER_HELP)
    }
}
