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
//! - hydrostatic restoring from the waterplane of the columns and the displaced volume
//!   (volume cells and waterplane patches);
//! - added mass, radiation damping and excitation from a low-order panel method on the
//!   wetted hull with the free-surface Green function (`panel`): the radiation problem of the
//!   six modes on a frequency table, the excitation from the radiation potentials by the
//!   Haskind relation (Froude-Krylov plus diffraction); no viscous damping.
//!
//! The six rigid-body modes are solved together, [-w^2 (M + A) + i w B + C] xi = X. Above the
//! table's highest frequency (1.5 rad/s, a period of 4.2 s, below the first irregular
//! frequency of the columns) the RAOs are zero, as for a WAMIT table beyond its last period.

// Index loops mirror the matrix formulas.
#![allow(clippy::needless_range_loop)]

use super::panel::{Panel, PanelModel};
use super::{Rao6, RaoSource, solve6};
use crate::sea::GRAVITY;
use num_complex::Complex64;
use std::f64::consts::PI;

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

/// Frequencies (rad/s) of the radiation table (w = 0, the rigid-lid limit, comes first).
const TABLE_OMEGAS: [f64; 22] = [
    0.15, 0.25, 0.35, 0.42, 0.48, 0.54, 0.6, 0.66, 0.72, 0.78, 0.84, 0.9, 0.96, 1.02, 1.08, 1.14,
    1.2, 1.26, 1.32, 1.38, 1.44, 1.5,
];

/// A volume cell (centroid, volume) for the hydrostatics.
#[derive(Clone, Copy, Debug)]
struct Cell {
    r: [f64; 3],
    vol: f64,
}

/// A waterplane patch at z = 0.
#[derive(Clone, Copy, Debug)]
struct Patch {
    x: f64,
    y: f64,
    area: f64,
}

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
    mass: [[f64; 6]; 6],
    restoring: [[f64; 6]; 6],
    volume: f64,
    panels: std::sync::Arc<PanelModel>,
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
    /// Undamped natural periods of heave, roll and pitch (s), with the zero-frequency added
    /// mass.
    pub natural_periods: [f64; 3],
}

impl Default for BuiltinVessel {
    fn default() -> Self {
        Self::new()
    }
}

/// Nodes from `a` to `b` in `n` equal steps.
fn nodes(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..=n).map(|i| a + (b - a) * i as f64 / n as f64).collect()
}

/// The panels of the quadrant x >= 0, y >= 0 of the wetted hull (the other three follow by
/// symmetry): the pontoon's bottom, top (less the column's footprint), sides and rounded end,
/// and the column's wall. The column is a 16-sided prism of the circle's area (so that the
/// waterplane, and with it the long-wave Froude-Krylov force, is the hydrostatics' own); the
/// pontoon end a 12-sided half polygon inscribed in its half circle.
pub fn quadrant_mesh() -> Vec<Panel> {
    let mut out = Vec::new();
    let (y0, y1) = PONTOON_Y;
    let (zb, zt) = PONTOON_Z;
    let yc = 0.5 * (y0 + y1);
    let half_w = 0.5 * (y1 - y0);
    let x_end = 0.5 * PONTOON_LENGTH - half_w;
    let xc = 0.5 * COLUMN_SPACING;
    let nc = 16;
    let rp = COLUMN_RADIUS * (2.0 * PI / (nc as f64 * (2.0 * PI / nc as f64).sin())).sqrt();
    let up = [0.0, 0.0, 1.0];
    let down = [0.0, 0.0, -1.0];
    // Straight pontoon: x stations.
    let mut xs = nodes(0.0, xc - half_w, 4);
    xs.extend(nodes(xc - half_w, xc + half_w, 4).into_iter().skip(1));
    xs.extend(nodes(xc + half_w, x_end, 2).into_iter().skip(1));
    let ys = nodes(y0, y1, 4);
    let zs = nodes(zb, zt, 2);
    for w in xs.windows(2) {
        let (xa, xb) = (w[0], w[1]);
        for v in ys.windows(2) {
            let (ya, yb) = (v[0], v[1]);
            out.push(Panel::new(
                vec![[xa, ya, zb], [xb, ya, zb], [xb, yb, zb], [xa, yb, zb]],
                down,
            ));
            let in_box = xa >= xc - half_w - 1e-9 && xb <= xc + half_w + 1e-9;
            if !in_box {
                out.push(Panel::new(
                    vec![[xa, ya, zt], [xb, ya, zt], [xb, yb, zt], [xa, yb, zt]],
                    up,
                ));
            }
        }
        for u in zs.windows(2) {
            let (za, zz) = (u[0], u[1]);
            for (y, ny) in [(y0, -1.0), (y1, 1.0)] {
                out.push(Panel::new(
                    vec![[xa, y, za], [xb, y, za], [xb, y, zz], [xa, y, zz]],
                    [0.0, ny, 0.0],
                ));
            }
        }
    }
    // Pontoon top around the column: from the column's polygon out to the square box.
    for k in 0..nc {
        let (ta, tb) = (
            2.0 * PI * k as f64 / nc as f64,
            2.0 * PI * (k + 1) as f64 / nc as f64,
        );
        let sq = |t: f64| half_w / t.cos().abs().max(t.sin().abs());
        let pt = |r: f64, t: f64| [xc + r * t.cos(), yc + r * t.sin(), zt];
        let gap = (sq(ta) - rp).max(sq(tb) - rp);
        let m = if gap > 2.5 { 2 } else { 1 };
        for j in 0..m {
            let f0 = j as f64 / m as f64;
            let f1 = (j + 1) as f64 / m as f64;
            let ra = |t: f64, f: f64| rp + (sq(t) - rp) * f;
            out.push(Panel::new(
                vec![
                    pt(ra(ta, f0), ta),
                    pt(ra(ta, f1), ta),
                    pt(ra(tb, f1), tb),
                    pt(ra(tb, f0), tb),
                ],
                up,
            ));
        }
        // Column wall, finer towards the waterline.
        let zc = [zt, -6.5, -3.5, -1.5, 0.0];
        for u in zc.windows(2) {
            let (za, zz) = (u[0], u[1]);
            let c = |t: f64, z: f64| [xc + rp * t.cos(), yc + rp * t.sin(), z];
            let tm = 0.5 * (ta + tb);
            out.push(Panel::new(
                vec![c(ta, za), c(tb, za), c(tb, zz), c(ta, zz)],
                [tm.cos(), tm.sin(), 0.0],
            ));
        }
    }
    // Rounded end: half polygon of 12 sides.
    let ne = 12;
    for k in 0..ne {
        let (ta, tb) = (
            -0.5 * PI + PI * k as f64 / ne as f64,
            -0.5 * PI + PI * (k + 1) as f64 / ne as f64,
        );
        let p = |t: f64, z: f64| [x_end + half_w * t.cos(), yc + half_w * t.sin(), z];
        let centre = |z: f64| [x_end, yc, z];
        out.push(Panel::new(vec![centre(zb), p(ta, zb), p(tb, zb)], down));
        out.push(Panel::new(vec![centre(zt), p(ta, zt), p(tb, zt)], up));
        let tm = 0.5 * (ta + tb);
        for u in zs.windows(2) {
            out.push(Panel::new(
                vec![p(ta, u[0]), p(tb, u[0]), p(tb, u[1]), p(ta, u[1])],
                [tm.cos(), tm.sin(), 0.0],
            ));
        }
    }
    out
}

impl BuiltinVessel {
    /// The vessel. It is computed once per process (the panel solutions take a few seconds
    /// in an unoptimised build) and cloned after that.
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
                        cells.push(Cell { r: [x, y, z], vol });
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
                    let area = PI * (r1 * r1 - r0 * r0) / nt as f64;
                    for t in 0..nt {
                        let th = 2.0 * PI * (t as f64 + 0.5) / nt as f64;
                        let (x, y) = (xc + rc * th.cos(), yc + rc * th.sin());
                        patches.push(Patch { x, y, area });
                        for &(gz, wz) in &gl4 {
                            cells.push(Cell {
                                r: [x, y, -0.5 * col_h + gz * 0.5 * col_h],
                                vol: area * wz * 0.5 * col_h,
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
        let panels = std::sync::Arc::new(PanelModel::new(quadrant_mesh(), &TABLE_OMEGAS, RHO));
        BuiltinVessel {
            cells,
            patches,
            mass: m,
            restoring: c,
            volume,
            panels,
        }
    }

    /// Excitation forces and moments about the origin per metre of wave amplitude.
    pub fn excitation(&self, omega: f64, heading_deg: f64) -> [Complex64; 6] {
        self.panels.excitation(omega, heading_deg)
    }

    /// Radiation damping at `omega` (zero at w = 0).
    pub fn damping(&self, omega: f64) -> [[f64; 6]; 6] {
        self.panels.damping(omega)
    }

    /// Added mass at `omega` (kg, kg m, kg m^2, about the origin).
    pub fn added_mass_at(&self, omega: f64) -> [[f64; 6]; 6] {
        self.panels.added_mass(omega)
    }

    /// Zero-frequency (rigid-lid) added mass.
    pub fn added_mass(&self) -> [[f64; 6]; 6] {
        self.panels.added_mass(0.0)
    }

    /// Number of panels on the wetted hull.
    pub fn panel_count(&self) -> usize {
        self.panels.panel_count()
    }

    /// The highest frequency (rad/s) with a panel solution; the RAOs are zero above it.
    pub fn omega_max(&self) -> f64 {
        self.panels.omega_max()
    }

    /// All six RAOs (surge, sway, heave, roll, pitch, yaw) about the waterline origin.
    pub fn rao6(&self, omega: f64, heading_deg: f64) -> [Complex64; 6] {
        if !(omega > 0.0 && omega.is_finite() && heading_deg.is_finite())
            || omega > self.omega_max()
        {
            return [Complex64::new(0.0, 0.0); 6];
        }
        let x = self.excitation(omega, heading_deg);
        let b = self.damping(omega);
        let a = self.added_mass_at(omega);
        let mut z = [[Complex64::new(0.0, 0.0); 6]; 6];
        for p in 0..6 {
            for q in 0..6 {
                z[p][q] = Complex64::new(
                    -omega * omega * (self.mass[p][q] + a[p][q]) + self.restoring[p][q],
                    omega * b[p][q],
                );
            }
        }
        solve6(z, x).unwrap_or([Complex64::new(0.0, 0.0); 6])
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
        let a = self.added_mass();
        let period =
            |i: usize| 2.0 * PI * ((self.mass[i][i] + a[i][i]) / self.restoring[i][i]).sqrt();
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
    fn rao(&self, omega: f64, heading_deg: f64) -> Rao6 {
        Rao6::from_array(self.rao6(omega, heading_deg))
    }
    fn name(&self) -> String {
        "built-in semi-submersible".to_string()
    }
}
