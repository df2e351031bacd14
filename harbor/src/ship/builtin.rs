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

use super::interaction::dipole_tensor;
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
/// Pontoon cells (slices of 1 m, 6 cells each) per interacting element.
const SLICES_PER_ELEMENT: usize = 5;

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
    /// Interaction tables on `inter_omega`: excitation on headings 0, 5, .., 180 deg,
    /// added mass and the radiation damping of the interacting parts.
    inter_omega: Vec<f64>,
    inter_x: Vec<Vec<[Complex64; 6]>>,
    inter_a: Vec<[[f64; 6]; 6]>,
    inter_b: Vec<[[f64; 6]; 6]>,
    inter_low: Option<std::sync::Arc<LowFrequency>>,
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
        // Vertically the unbounded-fluid coefficient: the free surface's effect on it comes
        // from the interaction kernel (see `interaction`), which holds the surface's image and
        // its waves, not from a correction factor here.
        let ca_z = rectangle_added_mass_coefficient(half_w, 0.5 * height)
            * std::f64::consts::PI
            * half_w.powi(2)
            / (width * height);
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
        let n_pontoon_cells = cells.len();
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
            inter_omega: Vec::new(),
            inter_x: Vec::new(),
            inter_a: Vec::new(),
            inter_b: Vec::new(),
            inter_low: None,
        };
        v.interaction_tables(n_pontoon_cells);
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
        let dx = self.interaction_excitation(omega, heading_deg);
        for i in 0..6 {
            f[i] += dx[i];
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
        let da = self.interaction_added_mass(omega);
        let mut z = [[Complex64::new(0.0, 0.0); 6]; 6];
        for p in 0..6 {
            for q in 0..6 {
                z[p][q] = Complex64::new(
                    -omega * omega * (self.mass_plus_added[p][q] + da[p][q]) + self.restoring[p][q],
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

/// Interacting element: a group of pontoon cells.
#[derive(Clone, Debug)]
struct Element {
    r: [f64; 3],
    m: [f64; 3],
    cells: std::ops::Range<usize>,
    /// Which dipole components the element carries.
    mask: [f64; 3],
}

const INTER_HEADINGS: usize = 37;

/// The interaction response at one wavenumber: P = rho M T (I - M T)^{-1}, so that the
/// extra force on the elements is i w P b for the dipole right-hand side b = M (u - v)
/// summed over the cells of each element.
type Response = nalgebra::DMatrix<Complex64>;

impl BuiltinVessel {
    fn elements(&self, n_pontoon_cells: usize) -> Vec<Element> {
        let per = 6 * SLICES_PER_ELEMENT;
        (0..n_pontoon_cells / per)
            .map(|e| {
                let cells = e * per..(e + 1) * per;
                let mut r = [0.0; 3];
                let mut m = [0.0; 3];
                let mut vol = 0.0;
                for c in &self.cells[cells.clone()] {
                    vol += c.vol;
                    for d in 0..3 {
                        r[d] += c.vol * c.r[d];
                        m[d] += c.vol * (1.0 + c.ca[d]);
                    }
                }
                Element {
                    r: r.map(|x| x / vol),
                    m,
                    cells,
                    mask: [1.0; 3],
                }
            })
            .collect()
    }

    /// P = rho M T (I - M T)^{-1} at wavenumber `k` (k = 0: the rigid-lid limit, where
    /// G - 1/r is the image 1/r1 alone).
    fn response(el: &[Element], k: f64) -> Response {
        let n = el.len();
        let mut t = Response::zeros(3 * n, 3 * n);
        for e in 0..n {
            for f in e..n {
                let tt = dipole_tensor(k, el[e].r, el[f].r);
                for a in 0..3 {
                    for b in 0..3 {
                        t[(3 * e + a, 3 * f + b)] = tt[a][b];
                        t[(3 * f + b, 3 * e + a)] = tt[a][b];
                    }
                }
            }
        }
        // T is symmetric and M diagonal, so P^T = rho (I - T M)^{-1} T M.
        let mut tm = t;
        for e in 0..n {
            for a in 0..3 {
                let m = el[e].m[a];
                for i in 0..3 * n {
                    tm[(i, 3 * e + a)] *= m;
                }
            }
        }
        let mut s = -tm.clone();
        for i in 0..3 * n {
            s[(i, i)] += Complex64::new(1.0, 0.0);
        }
        let x = s
            .lu()
            .solve(&(tm * Complex64::new(RHO, 0.0)))
            .expect("interaction system is regular");
        x.transpose()
    }

    /// Dipole right-hand side b = sum over an element's cells of M_cell u for the incident wave
    /// (frequency `w`, wavenumber `k`, heading `beta_deg`).
    fn incident_rhs(
        &self,
        el: &[Element],
        w: f64,
        k: f64,
        beta_deg: f64,
    ) -> nalgebra::DVector<Complex64> {
        let (sb, cb) = beta_deg.to_radians().sin_cos();
        let mut b = nalgebra::DVector::<Complex64>::zeros(3 * el.len());
        for (e, ele) in el.iter().enumerate() {
            for c in &self.cells[ele.cells.clone()] {
                let [x, y, z] = c.r;
                // Undisturbed velocity w E (cos b, sin b, i), E = e^{kz - ik(x cos b + y sin b)}.
                let ee = Complex64::from_polar(w * (k * z).exp(), -k * (x * cb + y * sb));
                let u = [ee * cb, ee * sb, ee * Complex64::new(0.0, 1.0)];
                for a in 0..3 {
                    b[3 * e + a] += u[a] * (c.vol * (1.0 + c.ca[a]) * ele.mask[a]);
                }
            }
        }
        b
    }

    /// Right-hand side -M v for the unit motion `mode` at frequency `w`.
    fn motion_rhs(&self, el: &[Element], w: f64, mode: usize) -> nalgebra::DVector<Complex64> {
        let mut b = nalgebra::DVector::<Complex64>::zeros(3 * el.len());
        for (e, ele) in el.iter().enumerate() {
            for c in &self.cells[ele.cells.clone()] {
                let j = jacobian(c.r);
                for a in 0..3 {
                    // v = i w J e_mode for unit motion.
                    b[3 * e + a] -=
                        Complex64::new(0.0, w * j[a][mode] * c.vol * (1.0 + c.ca[a]) * ele.mask[a]);
                }
            }
        }
        b
    }

    /// Forces and moments about the origin of the element forces i w P b.
    fn element_forces(
        el: &[Element],
        w: f64,
        p: &Response,
        b: &nalgebra::DVector<Complex64>,
    ) -> [Complex64; 6] {
        let f = p * b;
        let mut fo = [Complex64::new(0.0, 0.0); 6];
        for (e, ele) in el.iter().enumerate() {
            let fc: [Complex64; 3] = std::array::from_fn(|a| f[3 * e + a] * Complex64::new(0.0, w));
            let [x, y, z] = ele.r;
            for a in 0..3 {
                fo[a] += fc[a];
            }
            fo[3] += fc[2] * y - fc[1] * z;
            fo[4] += fc[0] * z - fc[2] * x;
            fo[5] += fc[1] * x - fc[0] * y;
        }
        fo
    }

    /// Added mass and damping of the interaction from the response `p` at frequency `w`.
    fn radiation(&self, el: &[Element], w: f64, p: &Response) -> ([[f64; 6]; 6], [[f64; 6]; 6]) {
        let mut am = [[0.0; 6]; 6];
        let mut bm = [[0.0; 6]; 6];
        for mode in 0..6 {
            let fo = Self::element_forces(el, w, p, &self.motion_rhs(el, w, mode));
            for i in 0..6 {
                // F = (w^2 A - i w B) xi.
                am[i][mode] = fo[i].re / (w * w);
                bm[i][mode] = -fo[i].im / w;
            }
        }
        (am, bm)
    }

    /// Point-dipole interaction of the pontoon elements through G - 1/r: each element's dipole
    /// is D = M (u - v), M = V (1 + C_a), u the incident velocity plus the field of all
    /// dipoles (itself included, through its free-surface image and waves); the extra force on
    /// an element is i w rho M (u - u_incident).
    fn interaction_tables(&mut self, n_pontoon_cells: usize) {
        let el = self.elements(n_pontoon_cells);
        let nw = 48;
        let (w0, w1) = (0.15f64.ln(), 3.0f64.ln());
        for iw in 0..nw {
            let w = (w0 + (w1 - w0) * iw as f64 / (nw - 1) as f64).exp();
            let k = w * w / GRAVITY;
            let p = Self::response(&el, k);
            let forces: Vec<[Complex64; 6]> = (0..INTER_HEADINGS)
                .map(|h| {
                    Self::element_forces(&el, w, &p, &self.incident_rhs(&el, w, k, 5.0 * h as f64))
                })
                .collect();
            let (am, bm) = self.radiation(&el, w, &p);
            self.inter_omega.push(w);
            self.inter_x.push(forces);
            self.inter_a.push(am);
            self.inter_b.push(bm);
            if iw == 0 {
                self.inter_low = Some(std::sync::Arc::new(LowFrequency {
                    p0: Self::response(&el, 0.0),
                    p1: p,
                    a0: self.radiation(&el, 1.0, &Self::response(&el, 0.0)).0,
                    elements: el.clone(),
                }));
            }
        }
    }

    fn inter_index(&self, omega: f64) -> Option<(usize, f64)> {
        let ws = &self.inter_omega;
        if ws.is_empty() {
            return None;
        }
        let last = ws.len() - 1;
        if omega <= ws[0] {
            Some((0, 0.0))
        } else if omega >= ws[last] {
            Some((last - 1, 1.0))
        } else {
            let i = ws.partition_point(|&x| x <= omega) - 1;
            Some((i, (omega - ws[i]) / (ws[i + 1] - ws[i])))
        }
    }

    /// Below the table: the response interpolated linearly in w between the rigid-lid limit
    /// (w = 0) and the table's first frequency, the same in excitation and added mass.
    fn low_weight(&self, omega: f64) -> f64 {
        omega / self.inter_omega[0]
    }

    /// The interaction part of the excitation.
    pub fn interaction_excitation(&self, omega: f64, heading_deg: f64) -> [Complex64; 6] {
        const S: [f64; 6] = [1.0, -1.0, 1.0, -1.0, 1.0, -1.0];
        let Some((i, t)) = self.inter_index(omega) else {
            return [Complex64::new(0.0, 0.0); 6];
        };
        if omega < self.inter_omega[0] {
            let low = self.inter_low.as_ref().expect("low-frequency response");
            let s = self.low_weight(omega);
            let p = &low.p0 * Complex64::new(1.0 - s, 0.0) + &low.p1 * Complex64::new(s, 0.0);
            let k = omega * omega / GRAVITY;
            let b = self.incident_rhs(&low.elements, omega, k, heading_deg);
            return Self::element_forces(&low.elements, omega, &p, &b);
        }
        let mut b = heading_deg.rem_euclid(360.0);
        let mirror = b > 180.0;
        if mirror {
            b = 360.0 - b;
        }
        let hb = (b / 5.0).floor().min((INTER_HEADINGS - 2) as f64);
        let (h, u) = (hb as usize, b / 5.0 - hb);
        std::array::from_fn(|m| {
            let x = &self.inter_x;
            let v = (x[i][h][m] * (1.0 - u) + x[i][h + 1][m] * u) * (1.0 - t)
                + (x[i + 1][h][m] * (1.0 - u) + x[i + 1][h + 1][m] * u) * t;
            v * if mirror { S[m] } else { 1.0 }
        })
    }

    /// Frequency-dependent added mass of the interaction (below the table, between the
    /// rigid-lid limit and the first value; above it, held at the last value).
    pub fn interaction_added_mass(&self, omega: f64) -> [[f64; 6]; 6] {
        if let Some(low) = &self.inter_low
            && omega < self.inter_omega[0]
        {
            let s = self.low_weight(omega);
            let a1 = &self.inter_a[0];
            return std::array::from_fn(|p| {
                std::array::from_fn(|q| low.a0[p][q] * (1.0 - s) + a1[p][q] * s)
            });
        }
        self.inter_table(&self.inter_a, omega)
    }

    /// Radiation damping of the interacting pontoons alone, from the radiation solution (a
    /// check on the Haskind damping of their excitation).
    pub fn interaction_damping(&self, omega: f64) -> [[f64; 6]; 6] {
        self.inter_table(&self.inter_b, omega)
    }

    fn inter_table(&self, tab: &[[[f64; 6]; 6]], omega: f64) -> [[f64; 6]; 6] {
        let Some((i, t)) = self.inter_index(omega) else {
            return [[0.0; 6]; 6];
        };
        std::array::from_fn(|p| {
            std::array::from_fn(|q| tab[i][p][q] * (1.0 - t) + tab[i + 1][p][q] * t)
        })
    }
}

/// The interaction below the table's lowest frequency.
#[derive(Debug)]
struct LowFrequency {
    /// Rigid-lid response (w = 0) and the response at the table's first frequency.
    p0: Response,
    p1: Response,
    /// Rigid-lid added mass.
    a0: [[f64; 6]; 6],
    elements: Vec<Element>,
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

#[cfg(test)]
mod interaction_check {
    use super::*;

    /// Haskind on the pontoons alone: B from the radiation solution against the far-field
    /// integral of their excitation.
    #[test]
    fn pontoon_haskind() {
        let v = BuiltinVessel::new();
        let npc = v
            .cells
            .iter()
            .filter(|c| c.r[2] < PONTOON_Z.1 - 1e-9)
            .count();
        for per in [
            5.5, 6.0, 6.5, 7.0, 7.5, 8.0, 9.0, 10.0, 12.0, 15.0, 30.0, 100.0,
        ] {
            let w = 2.0 * std::f64::consts::PI / per;
            let k = w * w / GRAVITY;
            let nb = 72;
            let mut b = 0.0;
            for m in 0..nb {
                let beta = 360.0 * m as f64 / nb as f64;
                let (sb, cb) = beta.to_radians().sin_cos();
                let mut x3 = v.interaction_excitation(w, beta)[2];
                for c in &v.cells[..npc] {
                    let [x, y, z] = c.r;
                    let e = Complex64::from_polar((k * z).exp(), -k * (x * cb + y * sb));
                    x3 += e * (-w * w * RHO * c.vol * (1.0 + c.ca[2]));
                }
                b += x3.norm_sqr();
            }
            b *= w * k / (4.0 * std::f64::consts::PI * RHO * GRAVITY * GRAVITY)
                * (2.0 * std::f64::consts::PI / nb as f64);
            let a = v.interaction_added_mass(w)[2][2] + v.added_mass()[2][2];
            println!(
                "T {per}: B33 radiation {:.4e} Haskind {:.4e}; A33 {:.4e} total B33 {:.4e}",
                v.interaction_damping(w)[2][2],
                b,
                a,
                v.damping(w)[2][2]
            );
        }
    }
}
