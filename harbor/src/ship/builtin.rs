//! The paper's semi-submersible computed from first principles, so that the simulator needs
//! no file.
//!
//! Geometry (WAMIT's built-in semisub, as in semisub.gdf): two pontoons 115 m long, 18 m wide
//! (y from 22 to 40 m each side), 10 m high (z from -21 to -11 m); four columns of radius
//! 8.8 m at x = +-31 m, y = +-31 m, from the pontoon top to the waterline. The pontoon ends
//! are rounded (half circles of radius 9 m): square ends would displace 52,104 m^3, 1,390 m^3
//! more than Table 1's 50,712 m^3, which is what two such roundings per pontoon remove.
//! Mass, radii of gyration (about the waterline origin) and KG are Table 1's (mass as
//! corrected in NOTES.md).
//!
//! Hydrodynamics, per metre of wave amplitude, time factor e^{i w t} (WAMIT's convention):
//! - hydrostatic restoring from the waterplane of the columns and the displaced volume;
//! - excitation = Froude-Krylov (the undisturbed pressure on the wetted surface, written by
//!   Gauss's theorem as rho a dV on every volume cell plus rho g zeta on the waterplane) plus
//!   the inertia (diffraction) force of the long-wave approximation, C_a rho dV a, a the
//!   undisturbed fluid acceleration at the cell: the Morison inertia term with C_M = 1 + C_a;
//! - added mass from the same strip coefficients: 2-D rectangles for the pontoons
//!   (DNV-RP-C205, Table A-1), 1 for the columns sideways, 0 for the columns vertically (their
//!   ends are closed by the pontoon and the waterline), the pontoons lengthwise as a prolate
//!   spheroid of the same slenderness; frequency independent, no free-surface or interaction
//!   correction;
//! - radiation damping from the excitation by the Haskind relation for deep water,
//!   B_ij = w k / (4 pi rho g^2) * integral over beta of Re(X_i conj(X_j)), so damping and
//!   excitation are consistent; no viscous damping.
//!
//! The six rigid-body modes are solved together, [-w^2 (M + A) + i w B + C] xi = X: the surge
//! and sway coupling is what makes the long-wave roll and pitch follow the wave slope.

// Index loops mirror the matrix formulas (J^T D J, Gaussian elimination).
#![allow(clippy::needless_range_loop)]

use super::{Rao3, RaoSource};
use crate::sea::GRAVITY;
use num_complex::Complex64;

/// Water density (kg/m^3), Table 1.
pub const RHO: f64 = 1025.0;
/// Mass (kg), Table 1 as corrected (1025 x 50,712).
pub const MASS: f64 = 51_979_800.0;
/// Radii of gyration in roll, pitch and yaw (m), Table 1.
pub const RADII_OF_GYRATION: [f64; 3] = [33.0, 34.0, 37.5];
/// Draught (m), Table 1.
pub const DRAUGHT: f64 = 21.0;
/// Height of the centre of gravity above the baseline, KG (m), Table 1.
pub const KG: f64 = 20.5;

const PONTOON_LENGTH: f64 = 115.0;
const PONTOON_Y: (f64, f64) = (22.0, 40.0);
const PONTOON_Z: (f64, f64) = (-21.0, -11.0);
const COLUMN_RADIUS: f64 = 8.8;
const COLUMN_SPACING: f64 = 62.0;

/// A volume cell: centroid, volume and added-mass coefficients (relative to rho dV) along
/// x, y, z.
#[derive(Clone, Copy, Debug)]
struct Cell {
    r: [f64; 3],
    vol: f64,
    ca: [f64; 3],
}

/// A waterplane patch at z = 0.
#[derive(Clone, Copy, Debug)]
struct Patch {
    x: f64,
    y: f64,
    area: f64,
}

/// Added-mass coefficient C_A of a 2-D rectangle moving normal to its side 2a, with side 2b
/// along the motion: A = C_A rho pi a^2 per unit length (DNV-RP-C205 Table A-1, linear in a/b
/// between the tabulated ratios).
pub fn rectangle_added_mass_coefficient(a: f64, b: f64) -> f64 {
    // (a/b, C_A)
    const TABLE: [(f64, f64); 8] = [
        (0.1, 2.23),
        (0.2, 1.98),
        (0.5, 1.70),
        (1.0, 1.51),
        (2.0, 1.36),
        (5.0, 1.21),
        (10.0, 1.14),
        (f64::INFINITY, 1.0),
    ];
    let r = a / b;
    if r <= TABLE[0].0 {
        return TABLE[0].1;
    }
    for pair in TABLE.windows(2) {
        let ((r0, c0), (r1, c1)) = (pair[0], pair[1]);
        if r <= r1 {
            if r1.is_infinite() {
                // 10 -> infinity: interpolate in b/a.
                let t = (1.0 / r) / (1.0 / r0);
                return c1 + (c0 - c1) * t;
            }
            return c0 + (c1 - c0) * (r - r0) / (r1 - r0);
        }
    }
    1.0
}

/// Longitudinal added-mass coefficient k1 of a prolate spheroid of slenderness L / D (Lamb).
fn spheroid_k1(l_over_d: f64) -> f64 {
    let e = (1.0 - 1.0 / (l_over_d * l_over_d)).sqrt();
    let alpha0 = 2.0 * (1.0 - e * e) / e.powi(3) * (0.5 * ((1.0 + e) / (1.0 - e)).ln() - e);
    alpha0 / (2.0 - alpha0)
}

/// Gauss-Legendre nodes and weights on [-1, 1].
const GL3: [(f64, f64); 3] = [
    (-0.774_596_669_241_483_4, 5.0 / 9.0),
    (0.0, 8.0 / 9.0),
    (0.774_596_669_241_483_4, 5.0 / 9.0),
];
const GL2: [(f64, f64); 2] = [
    (-0.577_350_269_189_625_8, 1.0),
    (0.577_350_269_189_625_8, 1.0),
];

/// The built-in semi-submersible.
#[derive(Clone, Debug)]
pub struct BuiltinVessel {
    cells: Vec<Cell>,
    patches: Vec<Patch>,
    mass_plus_added: [[f64; 6]; 6],
    added: [[f64; 6]; 6],
    restoring: [[f64; 6]; 6],
    volume: f64,
    /// Radiation damping tabulated on `damping_omega`.
    damping_omega: Vec<f64>,
    damping: Vec<[[f64; 6]; 6]>,
}

/// Hydrostatic and inertial summary of the built-in vessel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hydrostatics {
    /// Displaced volume (m^3).
    pub volume: f64,
    /// Waterplane area (m^2).
    pub waterplane_area: f64,
    /// Centre of buoyancy below the waterline, z_b (m, negative).
    pub z_b: f64,
    /// Transverse and longitudinal metacentric heights GM (m).
    pub gm_t: f64,
    pub gm_l: f64,
    /// Undamped natural periods of heave, roll and pitch (s), with the added mass.
    pub natural_periods: [f64; 3],
}

impl Default for BuiltinVessel {
    fn default() -> Self {
        Self::new()
    }
}

impl BuiltinVessel {
    /// The vessel. It is computed once per process (the tables take a fraction of a second
    /// in an optimised build, seconds in an unoptimised one) and cloned after that.
    pub fn new() -> Self {
        static CACHE: std::sync::OnceLock<BuiltinVessel> = std::sync::OnceLock::new();
        CACHE.get_or_init(Self::compute).clone()
    }

    fn compute() -> Self {
        let mut cells = Vec::new();
        let mut patches = Vec::new();
        let width = PONTOON_Y.1 - PONTOON_Y.0;
        let height = PONTOON_Z.1 - PONTOON_Z.0;
        let half_w = 0.5 * width;
        // Pontoon coefficients: moving sideways (y) the side normal to the motion is the
        // height; moving vertically it is the width.
        let ca_y = rectangle_added_mass_coefficient(0.5 * height, half_w)
            * std::f64::consts::PI
            * (0.5 * height).powi(2)
            / (width * height);
        // Vertically, the free surface above works at wave frequencies (well above the heave
        // natural frequency) like a plane where the potential vanishes: its image, of opposite
        // sign at twice the depth h of the pontoon axis, lowers the 2-D added mass by the
        // factor 1 - a^2 / (2 h^2) to first order (a the half width).
        let h_axis = -0.5 * (PONTOON_Z.0 + PONTOON_Z.1);
        let ca_z = rectangle_added_mass_coefficient(half_w, 0.5 * height)
            * std::f64::consts::PI
            * half_w.powi(2)
            / (width * height)
            * (1.0 - half_w * half_w / (2.0 * h_axis * h_axis));
        let d_equiv = (4.0 * width * height / std::f64::consts::PI).sqrt();
        let ca_x = spheroid_k1(PONTOON_LENGTH / d_equiv);
        let nx = 115;
        let dx = PONTOON_LENGTH / nx as f64;
        let straight = 0.5 * PONTOON_LENGTH - half_w;
        for side in [-1.0, 1.0] {
            let yc = side * 0.5 * (PONTOON_Y.0 + PONTOON_Y.1);
            for i in 0..nx {
                let x = -0.5 * PONTOON_LENGTH + (i as f64 + 0.5) * dx;
                let hw = if x.abs() <= straight {
                    half_w
                } else {
                    (half_w * half_w - (x.abs() - straight).powi(2))
                        .max(0.0)
                        .sqrt()
                };
                for &(gy, wy) in &GL2 {
                    for &(gz, wz) in &GL3 {
                        let y = yc + gy * hw;
                        let z = 0.5 * (PONTOON_Z.0 + PONTOON_Z.1) + gz * 0.5 * height;
                        let vol = dx * (wy * hw) * (wz * 0.5 * height);
                        cells.push(Cell {
                            r: [x, y, z],
                            vol,
                            ca: [ca_x, ca_y, ca_z],
                        });
                    }
                }
            }
        }
        // Columns: polar cells, 3 rings x 16 sectors, 4 Gauss points in depth.
        let (nr, nt) = (3, 16);
        let gl4: [(f64, f64); 4] = [
            (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
            (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
            (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
            (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
        ];
        let col_h = -PONTOON_Z.1;
        for &xc in &[-0.5 * COLUMN_SPACING, 0.5 * COLUMN_SPACING] {
            for &yc in &[-0.5 * COLUMN_SPACING, 0.5 * COLUMN_SPACING] {
                for j in 0..nr {
                    let (r0, r1) = (
                        COLUMN_RADIUS * j as f64 / nr as f64,
                        COLUMN_RADIUS * (j + 1) as f64 / nr as f64,
                    );
                    let rc = 2.0 / 3.0 * (r1.powi(3) - r0.powi(3)) / (r1 * r1 - r0 * r0);
                    let area = std::f64::consts::PI * (r1 * r1 - r0 * r0) / nt as f64;
                    for t in 0..nt {
                        let th = 2.0 * std::f64::consts::PI * (t as f64 + 0.5) / nt as f64;
                        let (x, y) = (xc + rc * th.cos(), yc + rc * th.sin());
                        patches.push(Patch { x, y, area });
                        for &(gz, wz) in &gl4 {
                            cells.push(Cell {
                                r: [x, y, -0.5 * col_h + gz * 0.5 * col_h],
                                vol: area * wz * 0.5 * col_h,
                                ca: [1.0, 1.0, 0.0],
                            });
                        }
                    }
                }
            }
        }
        let volume: f64 = cells.iter().map(|c| c.vol).sum();
        // Rigid-body mass about the origin, CG at z_g = KG - T.
        let zg = KG - DRAUGHT;
        let mut m = [[0.0; 6]; 6];
        for (i, row) in m.iter_mut().enumerate().take(3) {
            row[i] = MASS;
        }
        m[0][4] = MASS * zg;
        m[4][0] = MASS * zg;
        m[1][3] = -MASS * zg;
        m[3][1] = -MASS * zg;
        for i in 0..3 {
            m[3 + i][3 + i] = MASS * RADII_OF_GYRATION[i].powi(2);
        }
        // Added mass: sum over cells of J^T diag(rho dV ca) J, J = [I, -[r]x].
        let mut a = [[0.0; 6]; 6];
        for c in &cells {
            let j = jacobian(c.r);
            for d in 0..3 {
                let md = RHO * c.vol * c.ca[d];
                for p in 0..6 {
                    for q in 0..6 {
                        a[p][q] += j[d][p] * md * j[d][q];
                    }
                }
            }
        }
        let mut mass_plus_added = m;
        for p in 0..6 {
            for q in 0..6 {
                mass_plus_added[p][q] += a[p][q];
            }
        }
        // Restoring.
        let rg = RHO * GRAVITY;
        let awp: f64 = patches.iter().map(|p| p.area).sum();
        let sx: f64 = patches.iter().map(|p| p.area * p.x).sum();
        let sy: f64 = patches.iter().map(|p| p.area * p.y).sum();
        let ixx: f64 = patches.iter().map(|p| p.area * p.y * p.y).sum();
        let iyy: f64 = patches.iter().map(|p| p.area * p.x * p.x).sum();
        let ixy: f64 = patches.iter().map(|p| p.area * p.x * p.y).sum();
        let vzb: f64 = cells.iter().map(|c| c.vol * c.r[2]).sum();
        let mut c = [[0.0; 6]; 6];
        c[2][2] = rg * awp;
        c[2][3] = rg * sy;
        c[3][2] = rg * sy;
        c[2][4] = -rg * sx;
        c[4][2] = -rg * sx;
        c[3][3] = rg * (ixx + vzb) - MASS * GRAVITY * zg;
        c[4][4] = rg * (iyy + vzb) - MASS * GRAVITY * zg;
        c[3][4] = -rg * ixy;
        c[4][3] = -rg * ixy;
        let mut v = BuiltinVessel {
            cells,
            patches,
            mass_plus_added,
            added: a,
            restoring: c,
            volume,
            damping_omega: Vec::new(),
            damping: Vec::new(),
        };
        // Damping table: log-spaced frequencies from 0.02 to 8 rad/s.
        let n = 120;
        let (w0, w1) = (0.02f64.ln(), 8.0f64.ln());
        for i in 0..n {
            let w = (w0 + (w1 - w0) * i as f64 / (n - 1) as f64).exp();
            v.damping_omega.push(w);
            let b = v.haskind_damping(w);
            v.damping.push(b);
        }
        v
    }

    /// Excitation forces and moments about the origin per metre of wave amplitude.
    pub fn excitation(&self, omega: f64, heading_deg: f64) -> [Complex64; 6] {
        let k = omega * omega / GRAVITY;
        let (sb, cb) = heading_deg.to_radians().sin_cos();
        let mut f = [Complex64::new(0.0, 0.0); 6];
        let w2 = omega * omega;
        for c in &self.cells {
            let [x, y, z] = c.r;
            let e = Complex64::from_polar((k * z).exp(), -k * (x * cb + y * sb));
            // Undisturbed fluid acceleration: w^2 E (i cos b, i sin b, -1).
            let acc = [
                e * Complex64::new(0.0, w2 * cb),
                e * Complex64::new(0.0, w2 * sb),
                e * (-w2),
            ];
            let mut fc = [Complex64::new(0.0, 0.0); 3];
            for d in 0..3 {
                fc[d] = acc[d] * (RHO * c.vol * (1.0 + c.ca[d]));
                f[d] += fc[d];
            }
            f[3] += fc[2] * y - fc[1] * z;
            f[4] += fc[0] * z - fc[2] * x;
            f[5] += fc[1] * x - fc[0] * y;
        }
        for p in &self.patches {
            let e = Complex64::from_polar(1.0, -k * (p.x * cb + p.y * sb));
            let fz = e * (RHO * GRAVITY * p.area);
            f[2] += fz;
            f[3] += fz * p.y;
            f[4] -= fz * p.x;
        }
        f
    }

    fn haskind_damping(&self, omega: f64) -> [[f64; 6]; 6] {
        let k = omega * omega / GRAVITY;
        let nb = 36;
        let mut b = [[0.0; 6]; 6];
        let factor = omega * k / (4.0 * std::f64::consts::PI * RHO * GRAVITY * GRAVITY)
            * (2.0 * std::f64::consts::PI / nb as f64);
        // The hull is symmetric about the x-z plane: X_i(360 - beta) = s_i X_i(beta) with
        // s = +1 for surge, heave, pitch and -1 for sway, roll, yaw. Headings 0 to 180 suffice;
        // the pair (beta, 360 - beta) adds (1 + s_i s_j) Re(X_i conj X_j).
        const S: [f64; 6] = [1.0, -1.0, 1.0, -1.0, 1.0, -1.0];
        for m in 0..=nb / 2 {
            let beta = 360.0 * m as f64 / nb as f64;
            let x = self.excitation(omega, beta);
            let pair = if m == 0 || 2 * m == nb { 0.5 } else { 1.0 };
            for i in 0..6 {
                for j in 0..6 {
                    b[i][j] += factor * pair * (1.0 + S[i] * S[j]) * (x[i] * x[j].conj()).re;
                }
            }
        }
        b
    }

    /// Radiation damping at `omega` (interpolated in the table, zero at w = 0).
    pub fn damping(&self, omega: f64) -> [[f64; 6]; 6] {
        let ws = &self.damping_omega;
        let last = ws.len() - 1;
        let (i0, t) = if omega <= ws[0] {
            return scale6(&self.damping[0], (omega / ws[0]).max(0.0));
        } else if omega >= ws[last] {
            return self.damping[last];
        } else {
            let i = ws.partition_point(|&x| x <= omega) - 1;
            (i, (omega - ws[i]) / (ws[i + 1] - ws[i]))
        };
        let mut b = [[0.0; 6]; 6];
        for p in 0..6 {
            for q in 0..6 {
                b[p][q] = self.damping[i0][p][q] * (1.0 - t) + self.damping[i0 + 1][p][q] * t;
            }
        }
        b
    }

    /// All six RAOs (surge, sway, heave, roll, pitch, yaw) about the waterline origin.
    pub fn rao6(&self, omega: f64, heading_deg: f64) -> [Complex64; 6] {
        if !(omega > 0.0 && omega.is_finite() && heading_deg.is_finite()) {
            return [Complex64::new(0.0, 0.0); 6];
        }
        let x = self.excitation(omega, heading_deg);
        let b = self.damping(omega);
        let mut z = [[Complex64::new(0.0, 0.0); 6]; 6];
        for p in 0..6 {
            for q in 0..6 {
                z[p][q] = Complex64::new(
                    -omega * omega * self.mass_plus_added[p][q] + self.restoring[p][q],
                    omega * b[p][q],
                );
            }
        }
        solve6(z, x)
    }

    /// Added-mass matrix (kg, kg m, kg m^2) about the origin.
    pub fn added_mass(&self) -> [[f64; 6]; 6] {
        self.added
    }

    /// Hydrostatic restoring matrix (N/m, N m/rad) about the origin.
    pub fn restoring(&self) -> [[f64; 6]; 6] {
        self.restoring
    }

    /// Volume, GM and natural periods.
    pub fn hydrostatics(&self) -> Hydrostatics {
        let awp: f64 = self.patches.iter().map(|p| p.area).sum();
        let vzb: f64 = self.cells.iter().map(|c| c.vol * c.r[2]).sum();
        let rgv = RHO * GRAVITY * self.volume;
        let period = |i: usize| {
            2.0 * std::f64::consts::PI * (self.mass_plus_added[i][i] / self.restoring[i][i]).sqrt()
        };
        Hydrostatics {
            volume: self.volume,
            waterplane_area: awp,
            z_b: vzb / self.volume,
            gm_t: self.restoring[3][3] / rgv,
            gm_l: self.restoring[4][4] / rgv,
            natural_periods: [period(2), period(3), period(4)],
        }
    }
}

impl RaoSource for BuiltinVessel {
    fn rao(&self, omega: f64, heading_deg: f64) -> Rao3 {
        let r = self.rao6(omega, heading_deg);
        Rao3 {
            heave: r[2],
            roll: r[3],
            pitch: r[4],
        }
    }
    fn name(&self) -> String {
        "built-in semi-submersible".to_string()
    }
}

/// J = [I, -[r]x]: the velocity of a point r of the body from the six body velocities.
fn jacobian(r: [f64; 3]) -> [[f64; 6]; 3] {
    let [x, y, z] = r;
    [
        [1.0, 0.0, 0.0, 0.0, z, -y],
        [0.0, 1.0, 0.0, -z, 0.0, x],
        [0.0, 0.0, 1.0, y, -x, 0.0],
    ]
}

fn scale6(m: &[[f64; 6]; 6], s: f64) -> [[f64; 6]; 6] {
    let mut out = *m;
    for row in out.iter_mut() {
        for v in row.iter_mut() {
            *v *= s;
        }
    }
    out
}

/// Gaussian elimination with partial pivoting.
fn solve6(mut a: [[Complex64; 6]; 6], mut b: [Complex64; 6]) -> [Complex64; 6] {
    for col in 0..6 {
        let piv = (col..6)
            .max_by(|&i, &j| a[i][col].norm().total_cmp(&a[j][col].norm()))
            .expect("non-empty");
        a.swap(col, piv);
        b.swap(col, piv);
        let d = a[col][col];
        if d.norm() == 0.0 {
            return [Complex64::new(0.0, 0.0); 6];
        }
        for row in col + 1..6 {
            let f = a[row][col] / d;
            if f.norm() == 0.0 {
                continue;
            }
            for k in col..6 {
                let v = a[col][k];
                a[row][k] -= f * v;
            }
            let v = b[col];
            b[row] -= f * v;
        }
    }
    let mut x = [Complex64::new(0.0, 0.0); 6];
    for row in (0..6).rev() {
        let mut s = b[row];
        for k in row + 1..6 {
            s -= a[row][k] * x[k];
        }
        x[row] = s / a[row][row];
    }
    x
}
