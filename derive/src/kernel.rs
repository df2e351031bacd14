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
//!    but nothing in the crane's state comes near 1e5 rad, so the bound stays round.
//! 3. On `|r| <= 0.786` (pi/4 plus slack for the rounding of `k`):
//!    `sin r = r + r^3 S(r^2)` and `cos r = 1 - r^2/2 + r^4 C(r^2)`, S and C of degree 5,
//!    minimax (Remez) for the relative error of sin and cos, computed with 60-digit
//!    arithmetic and rounded to f64: 2^-56.7 for sin, 2^-59.2 for cos. The tail enters
//!    to first order: `sin(h + lo) = sin h + lo cos h`, `cos(h + lo) = cos h - lo sin h`;
//!    `1 - r^2/2` is evaluated with its rounding error added back.
//! 4. Quadrant: swap sin and cos when k is odd and flip signs by k mod 4 with bit masks,
//!    then give sin the sign of x. No branch depends on the data, so [`sin_cos_n`] runs
//!    two lanes at once on baseline x86-64 (SSE2) and sin is exactly odd, cos exactly even.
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

    /// sin and cos of x for |x| < 1e5; branch-free. Larger x gives finite garbage and NaN
    /// or infinite x gives NaN: callers check the bound.
    #[inline(always)]
    fn sin_cos_reduced(x: f64) -> (f64, f64) {
        const SIGN: u64 = 1 << 63;
        let (s, c) = (SIN_COS_S, SIN_COS_C);
        let a = x.abs();
        // k = round(a 2/pi); the low bits of t are k mod 4.
        let t = a * std::f64::consts::FRAC_2_PI + SIN_COS_ROUND;
        let quadrant = t.to_bits();
        let k = t - SIN_COS_ROUND;
        // r = a - k pi/2 as h + lo. a - k P1 and k P2 are exact; the subtraction of k P2
        // is an error-free sum (Dekker's Fast2Sum: u is a multiple of 2^-53, a coarser
        // grid than that of |v| < 2^-22), its error joins -k P3 in the tail.
        let u = a - k * SIN_COS_PIO2_1;
        let v = -(k * SIN_COS_PIO2_2);
        let h = u + v;
        let lo = ((u - h) + v) - k * SIN_COS_PIO2_3;
        // The polynomials on |h| <= 0.786 (Estrin's scheme: a short dependency chain), with
        // the tail to first order; 1 - z/2 has its rounding error added back.
        let z = h * h;
        let z2 = z * z;
        let z4 = z2 * z2;
        let half_z = 0.5 * z;
        let w = 1.0 - half_z;
        let ps = ((s[0] + z * s[1]) + z2 * (s[2] + z * s[3])) + z4 * (s[4] + z * s[5]);
        let pc = ((c[0] + z * c[1]) + z2 * (c[2] + z * c[3])) + z4 * (c[4] + z * c[5]);
        let sin_r = h + ((z * h) * ps + lo * w);
        let cos_r = w + (z2 * pc + (((1.0 - w) - half_z) - h * lo));
        // Quadrant: odd k swaps sin and cos; sin is negated for k mod 4 in {2, 3}, cos for
        // {1, 2}; sin takes the sign of x.
        let (sb, cb) = (sin_r.to_bits(), cos_r.to_bits());
        let swap = (sb ^ cb) & 0u64.wrapping_sub(quadrant & 1);
        let (sin_bits, cos_bits) = (sb ^ swap, cb ^ swap);
        let sin_sign = ((quadrant << 62) ^ x.to_bits()) & SIGN;
        let cos_sign = (quadrant.wrapping_add(1) << 62) & SIGN;
        (
            f64::from_bits(sin_bits ^ sin_sign),
            f64::from_bits(cos_bits ^ cos_sign),
        )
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

    /// [`sin_cos`] of N angles: `(sines, cosines)`. The lanes are computed without branches
    /// (two at a time with SSE2); lanes out of the reduced range are then redone by
    /// `f64::sin_cos`.
    // Always inlined: called from every generated function, LLVM would otherwise keep one
    // out-of-line copy and pass the lanes through memory (measured 55 ns instead of 32 ns
    // for M + c).
    #[inline(always)]
    pub fn sin_cos_n<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
        let mut sin = [0.0; N];
        let mut cos = [0.0; N];
        let mut in_range = true;
        for i in 0..N {
            (sin[i], cos[i]) = sin_cos_reduced(x[i]);
            in_range &= x[i].abs() < SIN_COS_REDUCED_BELOW;
        }
        if !in_range {
            sin_cos_out_of_range(&x, &mut sin, &mut cos);
        }
        (sin, cos)
    }

    /// The lanes of [`sin_cos_n`] that the reduction does not cover.
    #[cold]
    #[inline(never)]
    fn sin_cos_out_of_range<const N: usize>(
        x: &[f64; N],
        sin: &mut [f64; N],
        cos: &mut [f64; N],
    ) {
        for ((x, s), c) in x.iter().zip(sin.iter_mut()).zip(cos.iter_mut()) {
            let reduced = x.abs() < SIN_COS_REDUCED_BELOW;
            if !reduced {
                (*s, *c) = f64::sin_cos(*x);
            }
        }
    }
}
