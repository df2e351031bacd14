//! A sine-and-cosine kernel emitted into the generated crate, so that the four `sin_cos` of
//! an evaluation of M and c cost a few nanoseconds instead of a libm call each.
//!
//! The items are written once, inside [`kernel!`]: they are compiled here (the tests call
//! them) and [`sin_cos_tokens`] returns the same items as tokens for emission, so what is
//! tested is what is emitted.
//!
//! # Method
//!
//! For `|x| < 1e5` (the bound is explained below), with `a = |x|`:
//!
//! 1. `k = round(a * 2/pi)`, by adding and subtracting `1.5 * 2^52` (no libm `round`, and the
//!    low two bits of the sum are `k mod 4`, the quadrant).
//! 2. Cody-Waite reduction `r = a - k * pi/2` with `pi/2 = P1 + P2 + P3`: P1 and P2 carry 35
//!    significant bits each, P3 the next 53 bits. As `k < 2^16`, `k * P1` and `k * P2` are
//!    exact; `a - k * P1` is exact (Sterbenz); the subtraction of `k * P2` is done as an
//!    error-free sum, and its rounding error together with `k * P3` forms a tail `lo`, so `r`
//!    is carried as `h + lo`. The only roundings are those of `k * P3` and of the tail
//!    (both below 2^-113 absolute) and the truncation of pi/2 after P3 (2^-130.5 per unit of
//!    k). The closest any double below 1e5 comes to a multiple of pi/2 is 2^-60.5
//!    (x = 45.553093477052, k = 29); checked over every k with exact arithmetic, the reduced
//!    argument is accurate to 2^-60.2 relative for every double below the bound, i.e. the
//!    reduction adds less than 0.01 ulp. With `k < 2^18` the products would still be exact,
//!    but no angle of a mechanical model comes near 1e5 rad, so the bound stays round.
//! 3. On `|r| <= 0.786` (pi/4 plus slack for the rounding of `k`):
//!    `sin r = r + r^3 S(r^2)` and `cos r = 1 - r^2/2 + r^4 C(r^2)`, S and C of degree 5,
//!    minimax (Remez) for the relative error of sin and cos, computed with 60-digit
//!    arithmetic and rounded to f64: 2^-56.7 for sin, 2^-59.2 for cos. The tail enters
//!    to first order: `sin(h + lo) = sin h + lo cos h`, `cos(h + lo) = cos h - lo sin h`;
//!    `1 - r^2/2` is evaluated with its rounding error added back.
//! 4. Quadrant: swap sin and cos when k is odd and flip signs by k mod 4 with bit masks,
//!    then give sin the sign of x, so sin is exactly odd and cos exactly even. No branch
//!    depends on the data.
//!
//! # Lanes
//!
//! The method is written once, generic over a lane type (`f64`, two doubles in SSE2, four
//! in AVX2), so every lane performs the same IEEE operations in the same order as the
//! scalar form and rounds alike, bit for bit; nothing is fused into multiply-adds. The
//! generated functions are generic over [`Lanes`]: [`Baseline`] (SSE2 pairs, on every
//! x86-64 CPU; scalar elsewhere) or [`Avx2`], whose token exists only when the CPU has AVX2
//! and which the generated code uses inside functions compiled with AVX2 enabled. Results
//! therefore do not depend on the CPU; only the speed does (derive/tests/kernel.rs,
//! tests/tests/lanes.rs). The lanes are written with `std::arch` intrinsics rather than left
//! to the auto-vectorizer, which vectorized one pair of angles and serialized the other.
//!
//! Outside the bound, and for NaN and infinities, the result is `f64::sin_cos` itself.
//! The error against `f64::sin`/`f64::cos` is at most 1 ulp (derive/tests/kernel.rs).

/// Defines the kernel's items and, beside them, [`sin_cos_tokens`] returning them as tokens.
macro_rules! kernel {
    ($($t:tt)*) => {
        $($t)*

        /// The kernel's items ([`sin_cos`], [`sin_cos_n`] and their constants and helpers)
        /// as tokens, for emission into generated code: the same items that are compiled
        /// and tested here.
        pub fn sin_cos_tokens() -> proc_macro2::TokenStream {
            quote::quote! { $($t)* }
        }
    };
}

kernel! {
    /// |x| below which [`sin_cos`] reduces the argument itself (k = round(x 2/pi) < 2^16).
    const SIN_COS_REDUCED_BELOW: f64 = 1.0e5;
    /// pi/2 = P1 + P2 + P3: P1 and P2 have 35 significant bits, so k P1 and k P2 are exact
    /// for k < 2^18; P3 holds the next 53 bits.
    const SIN_COS_PIO2_1: f64 = 1.5707963267923333;
    /// The second part of pi/2.
    const SIN_COS_PIO2_2: f64 = 2.5633441515839558e-12;
    /// The third part of pi/2.
    const SIN_COS_PIO2_3: f64 = 1.0562999066987428e-23;
    /// 1.5 * 2^52: adding it rounds to an integer held in the low bits of the mantissa.
    const SIN_COS_ROUND: f64 = 6755399441055744.0;
    /// sin r = r + r^3 (S0 + S1 r^2 + ... + S5 r^10) on |r| <= 0.786 (minimax, relative).
    const SIN_COS_S: [f64; 6] = [
        -0.1666666666666663,
        0.008333333333322031,
        -0.0001984126982951753,
        2.7557313595525358e-6,
        -2.505074358421445e-8,
        1.5895980823653975e-10,
    ];
    /// cos r = 1 - r^2/2 + r^4 (C0 + C1 r^2 + ... + C5 r^10) on |r| <= 0.786 (minimax,
    /// relative).
    const SIN_COS_C: [f64; 6] = [
        0.041666666666666595,
        -0.0013888888888872932,
        2.4801587288772428e-5,
        -2.7557314155801227e-7,
        2.0875697570922263e-9,
        -1.1358363305680447e-11,
    ];

    /// The arithmetic the kernel needs, on one double (`f64`) or on vector lanes of
    /// doubles. [`sin_cos_reduced`] is written once against it, so every lane of every
    /// width performs the same IEEE operations in the same order as the scalar form and
    /// rounds alike, bit for bit. The bit operations act on the doubles' bit patterns.
    trait Lane:
        Copy
        + std::ops::Add<Output = Self>
        + std::ops::Sub<Output = Self>
        + std::ops::Mul<Output = Self>
    {
        fn splat(v: f64) -> Self;
        fn and(self, other: Self) -> Self;
        fn xor(self, other: Self) -> Self;
        /// All ones where the low bit is set, zero elsewhere: `0 - (bits & 1)`.
        fn low_bit_mask(self) -> Self;
        fn shl_62(self) -> Self;
        fn shl_63(self) -> Self;
    }

    impl Lane for f64 {
        #[inline(always)]
        fn splat(v: f64) -> Self {
            v
        }
        #[inline(always)]
        fn and(self, other: Self) -> Self {
            f64::from_bits(self.to_bits() & other.to_bits())
        }
        #[inline(always)]
        fn xor(self, other: Self) -> Self {
            f64::from_bits(self.to_bits() ^ other.to_bits())
        }
        #[inline(always)]
        fn low_bit_mask(self) -> Self {
            f64::from_bits(0u64.wrapping_sub(self.to_bits() & 1))
        }
        #[inline(always)]
        fn shl_62(self) -> Self {
            f64::from_bits(self.to_bits() << 62)
        }
        #[inline(always)]
        fn shl_63(self) -> Self {
            f64::from_bits(self.to_bits() << 63)
        }
    }

    /// sin and cos of x for |x| < 1e5; branch-free. Larger x gives finite garbage and NaN
    /// or infinite x gives NaN: callers check the bound.
    #[inline(always)]
    fn sin_cos_reduced<V: Lane>(x: V) -> (V, V) {
        let (s, c) = (SIN_COS_S, SIN_COS_C);
        let k1 = V::splat;
        let sign = k1(-0.0);
        let a = x.and(k1(f64::from_bits(!(-0.0f64).to_bits())));
        // k = round(a 2/pi); the low bits of t are k mod 4.
        let t = a * k1(std::f64::consts::FRAC_2_PI) + k1(SIN_COS_ROUND);
        let k = t - k1(SIN_COS_ROUND);
        // r = a - k pi/2 as h + lo. a - k P1 and k P2 are exact; the subtraction of k P2
        // is an error-free sum (Dekker's Fast2Sum: u is a multiple of 2^-53, a coarser
        // grid than that of |k P2| < 2^-22), its error joins -k P3 in the tail.
        let u = a - k * k1(SIN_COS_PIO2_1);
        let v = k * k1(SIN_COS_PIO2_2);
        let h = u - v;
        let lo = ((u - h) - v) - k * k1(SIN_COS_PIO2_3);
        // The polynomials on |h| <= 0.786 (Estrin's scheme: a short dependency chain), with
        // the tail to first order; 1 - z/2 has its rounding error added back.
        let z = h * h;
        let z2 = z * z;
        let z4 = z2 * z2;
        let half_z = k1(0.5) * z;
        let w = k1(1.0) - half_z;
        let pair = |p: f64, q: f64| k1(p) + z * k1(q);
        let ps = (pair(s[0], s[1]) + z2 * pair(s[2], s[3])) + z4 * pair(s[4], s[5]);
        let pc = (pair(c[0], c[1]) + z2 * pair(c[2], c[3])) + z4 * pair(c[4], c[5]);
        let sin_r = h + ((z * h) * ps + lo * w);
        let cos_r = w + (z2 * pc + (((k1(1.0) - w) - half_z) - h * lo));
        // Quadrant k mod 4: odd k swaps sin and cos; sin is negated for k mod 4 in {2, 3}
        // (bit 1 of k), cos for {1, 2} (bit 1 xor bit 0); sin takes the sign of x, so it is
        // exactly odd and cos exactly even.
        let swap = sin_r.xor(cos_r).and(t.low_bit_mask());
        let bit1 = t.shl_62();
        let sin_sign = bit1.xor(x).and(sign);
        let cos_sign = bit1.xor(t.shl_63()).and(sign);
        (sin_r.xor(swap).xor(sin_sign), cos_r.xor(swap).xor(cos_sign))
    }

    /// `(sin x, cos x)`, within 1 ulp of `f64::sin` and `f64::cos`; exactly `f64::sin_cos`
    /// for |x| >= 1e5, infinities and NaN.
    #[inline]
    pub fn sin_cos(x: f64) -> (f64, f64) {
        if x.abs() < SIN_COS_REDUCED_BELOW {
            sin_cos_reduced(x)
        } else {
            f64::sin_cos(x)
        }
    }

    /// [`sin_cos`] of N angles, `(sines, cosines)`, in the lanes of [`Baseline`]: two at
    /// a time with SSE2 on x86-64, one at a time elsewhere.
    #[inline(always)]
    pub fn sin_cos_n<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
        Baseline.sin_cos_n(x)
    }

    /// How a generated function computes its sines and cosines. Every implementation gives
    /// in each lane the bits of [`sin_cos`], so a function's results do not depend on the
    /// lanes it ran in; they differ only in speed.
    pub trait Lanes: Copy {
        /// [`sin_cos`] of one angle.
        #[inline(always)]
        fn sin_cos(self, x: f64) -> (f64, f64) {
            sin_cos(x)
        }

        /// [`sin_cos`] of N angles: `(sines, cosines)`.
        fn sin_cos_n<const N: usize>(self, x: [f64; N]) -> ([f64; N], [f64; N]);
    }

    /// The lanes every machine has: SSE2 (two doubles) on x86-64, scalar elsewhere.
    #[derive(Clone, Copy, Debug)]
    pub struct Baseline;

    impl Lanes for Baseline {
        #[inline(always)]
        fn sin_cos_n<const N: usize>(self, x: [f64; N]) -> ([f64; N], [f64; N]) {
            let mut sin = [0.0; N];
            let mut cos = [0.0; N];
            sin_cos_from(0, &x, &mut sin, &mut cos);
            (sin, cos)
        }
    }

    /// The lanes `from..N` in SSE2 pairs (on x86-64), the last one alone, then the lanes
    /// out of the reduced range by `f64::sin_cos`: the baseline lanes, and the rest of the
    /// AVX2 ones.
    #[inline(always)]
    fn sin_cos_from<const N: usize>(
        from: usize,
        x: &[f64; N],
        sin: &mut [f64; N],
        cos: &mut [f64; N],
    ) {
        let mut i = from;
        #[cfg(target_arch = "x86_64")]
        {
            while i + 2 <= N {
                let (s, c) = sin_cos_reduced(x86::F64x2::new([x[i], x[i + 1]]));
                [sin[i], sin[i + 1]] = s.to_array();
                [cos[i], cos[i + 1]] = c.to_array();
                i += 2;
            }
        }
        while i < N {
            (sin[i], cos[i]) = sin_cos_reduced(x[i]);
            i += 1;
        }
        sin_cos_out_of_range(x, sin, cos);
    }

    /// Four doubles at a time with AVX2. A value exists only when the CPU has AVX2
    /// ([`Avx2::detect`]), which is what makes its use sound.
    #[cfg(target_arch = "x86_64")]
    #[derive(Clone, Copy, Debug)]
    pub struct Avx2(());

    #[cfg(target_arch = "x86_64")]
    impl Avx2 {
        /// `Some` when the CPU has AVX2, unless the environment variable
        /// `HARBOR_EOM_BASELINE` is set (to anything), which keeps every function in the
        /// [`Baseline`] lanes. Decided once per process.
        #[inline]
        pub fn detect() -> Option<Avx2> {
            use std::sync::atomic::{AtomicU8, Ordering};
            // 0: not decided yet, 1: baseline, 2: AVX2.
            static CHOICE: AtomicU8 = AtomicU8::new(0);
            let mut choice = CHOICE.load(Ordering::Relaxed);
            if choice == 0 {
                let avx2 = std::env::var_os("HARBOR_EOM_BASELINE").is_none()
                    && std::is_x86_feature_detected!("avx2");
                choice = if avx2 { 2 } else { 1 };
                CHOICE.store(choice, Ordering::Relaxed);
            }
            (choice == 2).then_some(Avx2(()))
        }
    }

    #[cfg(target_arch = "x86_64")]
    impl Lanes for Avx2 {
        #[inline(always)]
        fn sin_cos_n<const N: usize>(self, x: [f64; N]) -> ([f64; N], [f64; N]) {
            let mut sin = [0.0; N];
            let mut cos = [0.0; N];
            let mut i = 0;
            while i + 4 <= N {
                let lanes = [x[i], x[i + 1], x[i + 2], x[i + 3]];
                let (s, c) = sin_cos_reduced(x86::F64x4::new(self, lanes));
                [sin[i], sin[i + 1], sin[i + 2], sin[i + 3]] = s.to_array();
                [cos[i], cos[i + 1], cos[i + 2], cos[i + 3]] = c.to_array();
                i += 4;
            }
            sin_cos_from(i, &x, &mut sin, &mut cos);
            (sin, cos)
        }
    }

    /// Vector lanes on x86-64.
    #[cfg(target_arch = "x86_64")]
    mod x86 {
        use super::{Avx2, Lane};
        use std::arch::x86_64::*;
        use std::ops::{Add, Mul, Sub};

        /// Two doubles in an SSE2 register (every x86-64 CPU has SSE2).
        #[derive(Clone, Copy)]
        pub struct F64x2(__m128d);

        /// Four doubles in an AVX register, made only from an [`Avx2`] token.
        #[derive(Clone, Copy)]
        pub struct F64x4(__m256d);

        // SAFETY (every `unsafe` block of this module): the F64x2 intrinsics need SSE2,
        // which the x86-64 target always enables; the F64x4 intrinsics need AVX2, and an
        // F64x4 exists only after an `Avx2` token, which exists only when the CPU has
        // AVX2. None of them reads or writes memory through a pointer.

        impl F64x2 {
            #[inline(always)]
            pub fn new(x: [f64; 2]) -> Self {
                F64x2(unsafe { _mm_set_pd(x[1], x[0]) })
            }
            #[inline(always)]
            pub fn to_array(self) -> [f64; 2] {
                unsafe { [_mm_cvtsd_f64(self.0), _mm_cvtsd_f64(_mm_unpackhi_pd(self.0, self.0))] }
            }
        }

        impl F64x4 {
            #[inline(always)]
            pub fn new(_proof: Avx2, x: [f64; 4]) -> Self {
                F64x4(unsafe { _mm256_set_pd(x[3], x[2], x[1], x[0]) })
            }
            #[inline(always)]
            pub fn to_array(self) -> [f64; 4] {
                unsafe {
                    let lo = _mm256_castpd256_pd128(self.0);
                    let hi = _mm256_extractf128_pd::<1>(self.0);
                    [
                        _mm_cvtsd_f64(lo),
                        _mm_cvtsd_f64(_mm_unpackhi_pd(lo, lo)),
                        _mm_cvtsd_f64(hi),
                        _mm_cvtsd_f64(_mm_unpackhi_pd(hi, hi)),
                    ]
                }
            }
        }

        impl Add for F64x2 {
            type Output = Self;
            #[inline(always)]
            fn add(self, o: Self) -> Self {
                F64x2(unsafe { _mm_add_pd(self.0, o.0) })
            }
        }
        impl Sub for F64x2 {
            type Output = Self;
            #[inline(always)]
            fn sub(self, o: Self) -> Self {
                F64x2(unsafe { _mm_sub_pd(self.0, o.0) })
            }
        }
        impl Mul for F64x2 {
            type Output = Self;
            #[inline(always)]
            fn mul(self, o: Self) -> Self {
                F64x2(unsafe { _mm_mul_pd(self.0, o.0) })
            }
        }
        impl Lane for F64x2 {
            #[inline(always)]
            fn splat(v: f64) -> Self {
                F64x2(unsafe { _mm_set1_pd(v) })
            }
            #[inline(always)]
            fn and(self, o: Self) -> Self {
                F64x2(unsafe { _mm_and_pd(self.0, o.0) })
            }
            #[inline(always)]
            fn xor(self, o: Self) -> Self {
                F64x2(unsafe { _mm_xor_pd(self.0, o.0) })
            }
            #[inline(always)]
            fn low_bit_mask(self) -> Self {
                unsafe {
                    let bit = _mm_and_si128(_mm_castpd_si128(self.0), _mm_set1_epi64x(1));
                    F64x2(_mm_castsi128_pd(_mm_sub_epi64(_mm_setzero_si128(), bit)))
                }
            }
            #[inline(always)]
            fn shl_62(self) -> Self {
                F64x2(unsafe { _mm_castsi128_pd(_mm_slli_epi64::<62>(_mm_castpd_si128(self.0))) })
            }
            #[inline(always)]
            fn shl_63(self) -> Self {
                F64x2(unsafe { _mm_castsi128_pd(_mm_slli_epi64::<63>(_mm_castpd_si128(self.0))) })
            }
        }

        impl Add for F64x4 {
            type Output = Self;
            #[inline(always)]
            fn add(self, o: Self) -> Self {
                F64x4(unsafe { _mm256_add_pd(self.0, o.0) })
            }
        }
        impl Sub for F64x4 {
            type Output = Self;
            #[inline(always)]
            fn sub(self, o: Self) -> Self {
                F64x4(unsafe { _mm256_sub_pd(self.0, o.0) })
            }
        }
        impl Mul for F64x4 {
            type Output = Self;
            #[inline(always)]
            fn mul(self, o: Self) -> Self {
                F64x4(unsafe { _mm256_mul_pd(self.0, o.0) })
            }
        }
        impl Lane for F64x4 {
            #[inline(always)]
            fn splat(v: f64) -> Self {
                F64x4(unsafe { _mm256_set1_pd(v) })
            }
            #[inline(always)]
            fn and(self, o: Self) -> Self {
                F64x4(unsafe { _mm256_and_pd(self.0, o.0) })
            }
            #[inline(always)]
            fn xor(self, o: Self) -> Self {
                F64x4(unsafe { _mm256_xor_pd(self.0, o.0) })
            }
            #[inline(always)]
            fn low_bit_mask(self) -> Self {
                unsafe {
                    let bit = _mm256_and_si256(_mm256_castpd_si256(self.0), _mm256_set1_epi64x(1));
                    F64x4(_mm256_castsi256_pd(_mm256_sub_epi64(_mm256_setzero_si256(), bit)))
                }
            }
            #[inline(always)]
            fn shl_62(self) -> Self {
                let bits = unsafe { _mm256_slli_epi64::<62>(_mm256_castpd_si256(self.0)) };
                F64x4(unsafe { _mm256_castsi256_pd(bits) })
            }
            #[inline(always)]
            fn shl_63(self) -> Self {
                let bits = unsafe { _mm256_slli_epi64::<63>(_mm256_castpd_si256(self.0)) };
                F64x4(unsafe { _mm256_castsi256_pd(bits) })
            }
        }
    }

    /// Redoes with `f64::sin_cos` the lanes that the reduction does not cover (|x| >= 1e5,
    /// infinities, NaN).
    #[inline(always)]
    fn sin_cos_out_of_range<const N: usize>(x: &[f64; N], sin: &mut [f64; N], cos: &mut [f64; N]) {
        let mut in_range = true;
        for v in x {
            in_range &= v.abs() < SIN_COS_REDUCED_BELOW;
        }
        if !in_range {
            sin_cos_std(x, sin, cos);
        }
    }

    /// The lanes of [`sin_cos_out_of_range`], off the hot path.
    #[cold]
    #[inline(never)]
    fn sin_cos_std<const N: usize>(x: &[f64; N], sin: &mut [f64; N], cos: &mut [f64; N]) {
        for ((x, s), c) in x.iter().zip(sin.iter_mut()).zip(cos.iter_mut()) {
            let reduced = x.abs() < SIN_COS_REDUCED_BELOW;
            if !reduced {
                (*s, *c) = f64::sin_cos(*x);
            }
        }
    }
}
