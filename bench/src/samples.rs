//! Pre-generated, varied inputs: every timed call sees a different point.

/// One input point, in the order of the API (and of the CasADi function's inputs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// m_t, m_p, h, l, x, g
    pub p: [f64; 6],
    /// y, theta, delta
    pub q: [f64; 3],
    /// y', theta', delta'
    pub q_d: [f64; 3],
    /// z, z', z'', phi, phi', phi'', psi, psi', psi''
    pub s: [f64; 9],
    /// trolley force (for `accelerations`)
    pub f_y: f64,
}

/// SplitMix64: small, fast and reproducible; the quality is ample for test points.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

/// `n` points around Table 1 of the paper and sea state 3 ship motions, widened so that
/// every term of M and c matters: parameters vary too, sway angles stay within +-60 deg
/// (M is singular at theta = +-90 deg), roll and pitch within +-0.2 rad.
pub fn generate(n: usize, seed: u64) -> Vec<Sample> {
    let mut r = Rng::new(seed);
    (0..n)
        .map(|_| {
            let ang = 60f64.to_radians();
            Sample {
                p: [
                    r.range(2_000.0, 10_000.0), // m_t
                    r.range(5_000.0, 40_000.0), // m_p
                    r.range(5.0, 20.0),         // h
                    r.range(2.0, 25.0),         // l
                    r.range(-10.0, 10.0),       // x
                    r.range(9.78, 9.83),        // g
                ],
                q: [r.range(-20.0, 20.0), r.range(-ang, ang), r.range(-ang, ang)],
                q_d: [r.range(-2.0, 2.0), r.range(-1.0, 1.0), r.range(-1.0, 1.0)],
                s: [
                    r.range(-1.5, 1.5), // z
                    r.range(-1.0, 1.0), // z'
                    r.range(-2.0, 2.0), // z''
                    r.range(-0.2, 0.2), // phi
                    r.range(-0.2, 0.2), // phi'
                    r.range(-0.3, 0.3), // phi''
                    r.range(-0.2, 0.2), // psi
                    r.range(-0.2, 0.2), // psi'
                    r.range(-0.3, 0.3), // psi''
                ],
                f_y: r.range(-5.0e4, 5.0e4),
            }
        })
        .collect()
}
