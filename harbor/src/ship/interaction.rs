//! The deep-water free-surface Green function, used by the panel method (`panel`).
//!
//! Green function for the time factor e^{i w t}, K = w^2 / g, source at xi, field at x, both
//! below the surface (Wehausen and Laitone; Newman):
//! G = 1/r + 1/r1 + 2 K F(R, Z) - 2 pi i K e^{K Z} J0(K R), Z = z + zeta < 0,
//! F = PV int_0^inf e^{k Z} J0(k R) / (k - K) dk.
//! Since (d/dZ - K) F = 1/r1, F = e^{K Z} [F(R, 0) - int_0^{|Z|} e^{K s} / sqrt(R^2 + s^2) ds]
//! with Havelock's F(R, 0) = -(pi/2) [H0(K R) + Y0(K R)] (H Struve, Y Bessel). `kernel` gives
//! G - 1/r and its derivatives; the panel method tabulates its wave part once and integrates
//! the Rankine parts 1/r and 1/r1 over the panels itself.

use num_complex::Complex64;
use std::f64::consts::PI;

const EULER: f64 = 0.577_215_664_901_532_9;

/// Gauss-Legendre 8 points on [-1, 1].
const GL8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (-0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
];

/// Composite 8-point Gauss-Legendre over [a, b] in `n` panels.
fn quad(a: f64, b: f64, n: usize, f: impl Fn(f64) -> f64) -> f64 {
    let h = (b - a) / n as f64;
    let mut s = 0.0;
    for p in 0..n {
        let c = a + (p as f64 + 0.5) * h;
        for &(x, w) in &GL8 {
            s += w * f(c + 0.5 * h * x);
        }
    }
    0.5 * h * s
}

/// Bessel J0, J1, Y0, Y1 (Abramowitz and Stegun 9.4.1 to 9.4.6).
pub fn bessel01(x: f64) -> (f64, f64, f64, f64) {
    if x <= 3.0 {
        let t = (x / 3.0).powi(2);
        let j0 = 1.0
            + t * (-2.249_999_7
                + t * (1.265_620_8
                    + t * (-0.316_386_6 + t * (0.044_447_9 + t * (-0.003_944_4 + t * 0.000_21)))));
        let j1 = x
            * (0.5
                + t * (-0.562_499_85
                    + t * (0.210_935_73
                        + t * (-0.039_542_89
                            + t * (0.004_433_19 + t * (-0.000_317_61 + t * 0.000_011_09))))));
        let y0 = 2.0 / PI * (0.5 * x).ln() * j0
            + 0.367_466_91
            + t * (0.605_593_66
                + t * (-0.743_503_84
                    + t * (0.253_001_17
                        + t * (-0.042_612_14 + t * (0.004_279_16 - t * 0.000_248_46)))));
        let xy1 = 2.0 / PI * x * (0.5 * x).ln() * j1 - std::f64::consts::FRAC_2_PI
            + t * (0.221_209_1
                + t * (2.168_270_9
                    + t * (-1.316_482_7
                        + t * (0.312_395_1 + t * (-0.040_097_6 + t * 0.002_787_3)))));
        (j0, j1, y0, xy1 / x)
    } else {
        let u = 3.0 / x;
        let f0 = 0.797_884_56
            + u * (-0.000_000_77
                + u * (-0.005_527_4
                    + u * (-0.000_095_12
                        + u * (0.001_372_37 + u * (-0.000_728_05 + u * 0.000_144_76)))));
        let t0 = x - std::f64::consts::FRAC_PI_4
            + u * (-0.041_663_97
                + u * (-0.000_039_54
                    + u * (0.002_625_73
                        + u * (-0.000_541_25 + u * (-0.000_293_33 + u * 0.000_135_58)))));
        let f1 = 0.797_884_56
            + u * (0.000_001_56
                + u * (0.016_596_67
                    + u * (0.000_171_05
                        + u * (-0.002_495_11 + u * (0.001_136_53 - u * 0.000_200_33)))));
        let t1 = x - 2.356_194_49
            + u * (0.124_996_12
                + u * (0.000_056_5
                    + u * (-0.006_378_79
                        + u * (0.000_743_48 + u * (0.000_798_24 - u * 0.000_291_66)))));
        let s = x.sqrt();
        (
            f0 * t0.cos() / s,
            f1 * t1.cos() / s,
            f0 * t0.sin() / s,
            f1 * t1.sin() / s,
        )
    }
}

/// H0 - Y0 = (2/pi) int_0^inf e^{-x sinh u} du and H1 - Y1 = (2x/pi) int e^{-x sinh u}
/// cosh^2 u du (Abramowitz and Stegun 12.1.8 with t = sinh u), x > 0.
fn struve_minus_y(x: f64) -> (f64, f64) {
    let umax = (60.0 / x).asinh();
    let n = 24;
    let a = quad(0.0, umax, n, |u| (-x * u.sinh()).exp());
    let b = quad(0.0, umax, n, |u| {
        let c = u.cosh();
        (-x * u.sinh()).exp() * c * c
    });
    (2.0 / PI * a, 2.0 * x / PI * b)
}

/// Exponential integral Ei(x), x > 0.
fn ei(x: f64) -> f64 {
    if x < 40.0 {
        let mut term = 1.0;
        let mut s = 0.0;
        for n in 1..200 {
            term *= x / n as f64;
            s += term / n as f64;
            if term < 1e-17 * s {
                break;
            }
        }
        EULER + x.ln() + s
    } else {
        let mut s = 1.0;
        let mut term = 1.0;
        for n in 1..12 {
            term *= n as f64 / x;
            s += term;
        }
        x.exp() / x * s
    }
}

/// The part G - 1/r of the Green function and the derivatives needed for dipoles:
/// (G, G_R, G_Z, G_RR, G_RZ, G_ZZ, G_R / R).
#[derive(Clone, Copy, Debug)]
pub struct Kernel {
    pub g: Complex64,
    pub gr: Complex64,
    pub gz: Complex64,
    pub grr: Complex64,
    pub grz: Complex64,
    pub gzz: Complex64,
    pub gr_over_r: Complex64,
}

/// G - 1/r at horizontal distance `r` and Z = z + zeta < 0, wavenumber `k`.
/// At k = 0 this is the rigid-lid limit, the image 1/r1 alone.
pub fn kernel(k: f64, r: f64, z: f64) -> Kernel {
    let a = -z;
    let r1 = (r * r + z * z).sqrt();
    let c = |re: f64| Complex64::new(re, 0.0);
    if k == 0.0 {
        return Kernel {
            g: c(1.0 / r1),
            gr: c(-r / r1.powi(3)),
            gz: c(-z / r1.powi(3)),
            grr: c((2.0 * r * r - z * z) / r1.powi(5)),
            grz: c(3.0 * r * z / r1.powi(5)),
            gzz: c((2.0 * z * z - r * r) / r1.powi(5)),
            gr_over_r: c(-1.0 / r1.powi(3)),
        };
    }
    let ez = (k * z).exp();
    // Real part of the wave term: F, F_R (R > 0) or the axis values.
    let (f, f_r, f_r_over_r) = if r < 1e-6 * a {
        let f = -ez * ei(k * a);
        let fz = k * f + 1.0 / a;
        let fzz = k * fz - z / a.powi(3);
        (f, 0.0, -0.5 * fzz)
    } else {
        let x = k * r;
        let (_, _, y0, y1) = bessel01(x);
        let (hy0, hy1) = struve_minus_y(x);
        let (h0py0, h1py1) = (hy0 + 2.0 * y0, hy1 + 2.0 * y1);
        let umax = (a / r).asinh();
        let n = (6.0 + umax * (4.0 + 0.5 * k * r1)).min(400.0) as usize;
        // e^{K Z} int_0^{|Z|} e^{K s} / sqrt(R^2 + s^2) ds with s = R sinh u.
        let i0 = quad(0.0, umax, n, |u| (k * (r * u.sinh() - a)).exp());
        let i0r = -quad(0.0, umax, n, |u| {
            let c = u.cosh();
            (k * (r * u.sinh() - a)).exp() / (c * c)
        }) / r;
        let f = ez * (-0.5 * PI * h0py0) - i0;
        let f_r = ez * (-0.5 * PI * k * (2.0 / PI - h1py1)) - i0r;
        (f, f_r, f_r / r)
    };
    let f_z = k * f + 1.0 / r1;
    let f_zz = k * f_z - z / r1.powi(3);
    let f_rz = k * f_r - r / r1.powi(3);
    let f_rr = -f_zz - f_r_over_r;
    // Imaginary part -2 pi K e^{KZ} J0(KR).
    let (j0, j1, _, _) = bessel01(k * r);
    let gi = -2.0 * PI * k * ez * j0;
    let gi_r = 2.0 * PI * k * k * ez * j1;
    let gi_r_over_r = if r < 1e-6 * a {
        PI * k.powi(3) * ez
    } else {
        gi_r / r
    };
    let gi_z = k * gi;
    let gi_zz = k * gi_z;
    let gi_rz = k * gi_r;
    let gi_rr = -gi_zz - gi_r_over_r;
    // The 1/r1 image is in G - 1/r: add it to 2 K F.
    let c = |re: f64, im: f64| Complex64::new(re, im);
    Kernel {
        g: c(1.0 / r1 + 2.0 * k * f, gi),
        gr: c(-r / r1.powi(3) + 2.0 * k * f_r, gi_r),
        gz: c(-z / r1.powi(3) + 2.0 * k * f_z, gi_z),
        grr: c((2.0 * r * r - z * z) / r1.powi(5) + 2.0 * k * f_rr, gi_rr),
        grz: c(3.0 * r * z / r1.powi(5) + 2.0 * k * f_rz, gi_rz),
        gzz: c((2.0 * z * z - r * r) / r1.powi(5) + 2.0 * k * f_zz, gi_zz),
        gr_over_r: c(-1.0 / r1.powi(3) + 2.0 * k * f_r_over_r, gi_r_over_r),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// F by brute force: PV integral with the singularity subtracted.
    fn f_brute(k: f64, r: f64, z: f64) -> f64 {
        let f = |q: f64| (q * z).exp() * bessel01(q * r).0;
        let near = quad(0.0, 2.0 * k, 400, |q| (f(q) - f(k)) / (q - k));
        let far = quad(2.0 * k, 2.0 * k + 60.0 / -z, 4000, |q| f(q) / (q - k));
        near + far
    }

    #[test]
    fn wave_term_matches_the_integral() {
        for &(k, r, z) in &[
            (0.07, 40.0, -32.0),
            (0.04, 5.0, -22.0),
            (0.2, 62.0, -27.0),
            (0.1, 0.0, -32.0),
            (0.5, 10.0, -25.0),
        ] {
            let g = kernel(k, r, z).g.re;
            let r1 = (r * r + z * z).sqrt();
            let want = 1.0 / r1 + 2.0 * k * f_brute(k, r, z);
            assert!(
                (g - want).abs() < 1e-5 * (1.0 / r1),
                "{k} {r} {z}: {g} vs {want}"
            );
        }
    }

    #[test]
    fn derivatives_by_differences() {
        let (k, r, z) = (0.09, 30.0, -26.0);
        let h = 1e-3;
        let g = |r: f64, z: f64| kernel(k, r, z);
        let c = g(r, z);
        let dr = (g(r + h, z).g - g(r - h, z).g) / (2.0 * h);
        let dz = (g(r, z + h).g - g(r, z - h).g) / (2.0 * h);
        let drr = (g(r + h, z).gr - g(r - h, z).gr) / (2.0 * h);
        let drz = (g(r, z + h).gr - g(r, z - h).gr) / (2.0 * h);
        let dzz = (g(r, z + h).gz - g(r, z - h).gz) / (2.0 * h);
        for (a, b) in [
            (c.gr, dr),
            (c.gz, dz),
            (c.grr, drr),
            (c.grz, drz),
            (c.gzz, dzz),
        ] {
            assert!((a - b).norm() < 1e-6 * c.g.norm(), "{a} vs {b}");
        }
    }
}
