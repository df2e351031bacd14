//! Low-order panel method for the built-in semi-submersible: constant source strength on flat
//! panels of the wetted hull, the deep-water free-surface Green function, the radiation
//! problem for the six rigid-body modes, and the excitation from the radiation potentials by
//! the Haskind relation.
//!
//! Time factor e^{i w t}, K = w^2 / g, normal n out of the hull into the fluid. The radiation
//! potential of mode j per unit velocity is psi_j = (1 / 4 pi) int sigma_j G dS with
//! d psi_j / dn = n_j (n_j the generalized normal: n and r x n) on the hull, G = 1/r + 1/r1
//! + 2 K F - 2 pi i K e^{K Z} J0(K R) (see `interaction`). Then
//! - added mass and damping: w^2 A_ij - i w B_ij = -w^2 rho int psi_j n_i dS, i.e.
//!   A_ij = -rho Re int psi_j n_i dS, B_ij = w rho Im int psi_j n_i dS;
//! - excitation (Haskind): X_i = i w rho int (phi_I n_i - psi_i d phi_I / dn) dS, the incident
//!   potential phi_I = (i g / w) e^{k z - i k (x cos b + y sin b)} for unit amplitude, so that
//!   the first term is the Froude-Krylov force and the second the diffraction force.
//!
//! The Rankine parts 1/r and 1/r1 are integrated over each panel in closed form (the
//! potential of a uniform source on a plane polygon: the edge logarithms and the solid angle)
//! where the field point is near, by the centroid rule elsewhere; the wave part 2 K F is taken
//! at the centroid from a table of the dimensionless F(K R, K Z) (bilinear, with its
//! logarithmic singularity subtracted), except that its 1/r1 part in d/dZ is integrated with
//! the image. The hull is symmetric about x = 0 and y = 0: the unknowns live on one quadrant
//! and the four symmetry classes (even or odd in x and in y) are solved separately.

use super::interaction::{bessel01, kernel};
use crate::sea::GRAVITY;
use nalgebra::DMatrix;
use num_complex::Complex64;
use rayon::prelude::*;
use std::f64::consts::PI;

type V3 = [f64; 3];

fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}
fn scale(a: V3, s: f64) -> V3 {
    [a[0] * s, a[1] * s, a[2] * s]
}

/// A flat panel: vertices (3 or 4), centroid, unit normal into the fluid, area, size (largest
/// centroid-to-vertex distance) and quadrature points with weights (summing to the area).
#[derive(Clone, Debug)]
pub struct Panel {
    pub verts: Vec<V3>,
    pub c: V3,
    pub n: V3,
    pub area: f64,
    pub size: f64,
    pub gauss: Vec<(V3, f64)>,
}

impl Panel {
    /// A panel from its vertices (in either order), the normal turned towards `outward`.
    pub fn new(verts: Vec<V3>, outward: V3) -> Panel {
        let nv = verts.len();
        let mut n = if nv == 4 {
            cross(sub(verts[2], verts[0]), sub(verts[3], verts[1]))
        } else {
            cross(sub(verts[1], verts[0]), sub(verts[2], verts[0]))
        };
        let l = norm(n);
        n = scale(n, 1.0 / l);
        if dot(n, outward) < 0.0 {
            n = scale(n, -1.0);
        }
        let mut area = 0.0;
        let mut c = [0.0; 3];
        let mut gauss = Vec::new();
        for k in 1..nv - 1 {
            let (a, b, d) = (verts[0], verts[k], verts[k + 1]);
            let t = 0.5 * norm(cross(sub(b, a), sub(d, a)));
            if t <= 0.0 {
                continue;
            }
            area += t;
            for i in 0..3 {
                c[i] += t * (a[i] + b[i] + d[i]) / 3.0;
            }
            // Three-point rule (degree 2) on the triangle.
            for (p, q, r) in [(a, b, d), (b, d, a), (d, a, b)] {
                let x = std::array::from_fn(|i| (4.0 * p[i] + q[i] + r[i]) / 6.0);
                gauss.push((x, t / 3.0));
            }
        }
        c = scale(c, 1.0 / area);
        let size = verts.iter().map(|v| norm(sub(*v, c))).fold(0.0, f64::max);
        Panel {
            verts,
            c,
            n,
            area,
            size,
            gauss,
        }
    }

    /// The panel mirrored by x -> sx x, y -> sy y.
    fn mirrored(&self, sx: f64, sy: f64) -> Panel {
        let m = |v: &V3| [v[0] * sx, v[1] * sy, v[2]];
        Panel {
            verts: self.verts.iter().map(m).collect(),
            c: m(&self.c),
            n: m(&self.n),
            area: self.area,
            size: self.size,
            gauss: self.gauss.iter().map(|(x, w)| (m(x), *w)).collect(),
        }
    }
}

/// int over the panel of 1 / |p - q| dS_q and its gradient with respect to p: in the panel's
/// plane frame (p at height z over it) sum over edges of d_k Q_k - z Omega, with d_k the
/// distance of p's projection inside edge k, Q_k = ln((r_k + r_k+1 + s_k) / (r_k + r_k+1 -
/// s_k)) and Omega the signed solid angle; the gradient is sum Q_k grad d_k - Omega e_z.
/// Far from the panel (4 sizes) the centroid rule.
pub fn rankine(p: V3, pan: &Panel) -> (f64, V3) {
    let d = sub(p, pan.c);
    let r = norm(d);
    if r > 4.0 * pan.size {
        let r3 = r * r * r;
        return (pan.area / r, scale(d, -pan.area / r3));
    }
    let e3 = pan.n;
    let v0 = sub(pan.verts[1], pan.verts[0]);
    let e1 = scale(v0, 1.0 / norm(v0));
    let e2 = cross(e3, e1);
    let (x, y, z) = (dot(d, e1), dot(d, e2), dot(d, e3));
    let mut loc: Vec<(f64, f64)> = pan
        .verts
        .iter()
        .map(|v| {
            let q = sub(*v, pan.c);
            (dot(q, e1), dot(q, e2))
        })
        .collect();
    let nv = loc.len();
    let signed: f64 = (0..nv)
        .map(|k| {
            let (a, b) = (loc[k], loc[(k + 1) % nv]);
            a.0 * b.1 - b.0 * a.1
        })
        .sum();
    if signed < 0.0 {
        loc.reverse();
    }
    let rv: Vec<f64> = loc
        .iter()
        .map(|&(xk, yk)| ((x - xk).powi(2) + (y - yk).powi(2) + z * z).sqrt())
        .collect();
    let (mut phi, mut gx, mut gy) = (0.0, 0.0, 0.0);
    for k in 0..nv {
        let (a, b) = (loc[k], loc[(k + 1) % nv]);
        let (ex, ey) = (b.0 - a.0, b.1 - a.1);
        let s = (ex * ex + ey * ey).sqrt();
        if s <= 0.0 {
            continue;
        }
        let dk = ((y - a.1) * ex - (x - a.0) * ey) / s;
        let rs = rv[k] + rv[(k + 1) % nv];
        let q = ((rs + s) / (rs - s).max(1e-14 * s)).ln();
        phi += dk * q;
        gx -= q * ey / s;
        gy += q * ex / s;
    }
    let mut omega = 0.0;
    if z.abs() > 1e-10 * pan.size {
        for k in 1..nv - 1 {
            let a = [loc[0].0 - x, loc[0].1 - y, -z];
            let b = [loc[k].0 - x, loc[k].1 - y, -z];
            let c = [loc[k + 1].0 - x, loc[k + 1].1 - y, -z];
            let (la, lb, lc) = (norm(a), norm(b), norm(c));
            let det = dot(a, cross(b, c));
            let den = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
            omega -= 2.0 * det.atan2(den);
        }
    }
    phi -= z * omega;
    let g = [
        gx * e1[0] + gy * e2[0] - omega * e3[0],
        gx * e1[1] + gy * e2[1] - omega * e3[1],
        gx * e1[2] + gy * e2[2] - omega * e3[2],
    ];
    (phi, g)
}

/// The dimensionless wave term f(x, y) = PV int_0^inf e^{-s y} J0(s x) / (s - 1) ds (so that
/// F(R, Z) = f(K R, -K Z)) and f_x, tabulated without their singular parts:
/// f + ln(rho + y) and f_x + x / (rho (rho + y)), rho = sqrt(x^2 + y^2). f_y = -f - 1/rho.
struct WaveTable {
    h: f64,
    nx: usize,
    ny: usize,
    freg: Vec<f64>,
    fxreg: Vec<f64>,
}

fn wave_direct(x: f64, y: f64) -> (f64, f64) {
    let y = y.max(1e-4);
    let rho = (x * x + y * y).sqrt();
    let k = kernel(1.0, x, -y);
    (
        0.5 * (k.g.re - 1.0 / rho),
        0.5 * (k.gr.re + x / rho.powi(3)),
    )
}

impl WaveTable {
    fn new(xmax: f64, ymax: f64, h: f64) -> WaveTable {
        let nx = (xmax / h).ceil() as usize + 1;
        let ny = (ymax / h).ceil() as usize + 1;
        let rows: Vec<Vec<(f64, f64)>> = (0..ny)
            .into_par_iter()
            .map(|j| {
                (0..nx)
                    .map(|i| {
                        let (x, y) = (i as f64 * h, (j as f64 * h).max(1e-4));
                        let (f, fx) = wave_direct(x, y);
                        let rho = (x * x + y * y).sqrt();
                        (f + (rho + y).ln(), fx + x / (rho * (rho + y)))
                    })
                    .collect()
            })
            .collect();
        let mut freg = Vec::with_capacity(nx * ny);
        let mut fxreg = Vec::with_capacity(nx * ny);
        for row in rows {
            for (a, b) in row {
                freg.push(a);
                fxreg.push(b);
            }
        }
        WaveTable {
            h,
            nx,
            ny,
            freg,
            fxreg,
        }
    }

    /// (f, f_x) at (x, y), y > 0, or None outside the table.
    fn eval(&self, x: f64, y: f64) -> Option<(f64, f64)> {
        let (u, v) = (x / self.h, y / self.h);
        if u >= (self.nx - 1) as f64 || v >= (self.ny - 1) as f64 {
            return None;
        }
        let (i, j) = (u as usize, v as usize);
        let (s, t) = (u - i as f64, v - j as f64);
        let at = |tab: &[f64]| {
            let k = j * self.nx + i;
            (tab[k] * (1.0 - s) + tab[k + 1] * s) * (1.0 - t)
                + (tab[k + self.nx] * (1.0 - s) + tab[k + self.nx + 1] * s) * t
        };
        let rho = (x * x + y * y).sqrt();
        Some((
            at(&self.freg) - (rho + y).ln(),
            at(&self.fxreg) - x / (rho * (rho + y)),
        ))
    }
}

/// A fine table near the origin (where the remainder still bends) inside a coarse one.
struct WaveTables {
    fine: WaveTable,
    coarse: WaveTable,
}

impl WaveTables {
    fn new(xmax: f64, ymax: f64) -> WaveTables {
        WaveTables {
            fine: WaveTable::new(1.0, 1.0, 0.01),
            coarse: WaveTable::new(xmax, ymax, 0.1),
        }
    }

    fn eval(&self, x: f64, y: f64) -> (f64, f64) {
        self.fine
            .eval(x, y)
            .or_else(|| self.coarse.eval(x, y))
            .unwrap_or_else(|| wave_direct(x, y))
    }
}

/// Symmetry classes: (parity in x, parity in y).
const CLASSES: [(f64, f64); 4] = [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)];
/// Images of the quadrant: (sx, sy).
const IMAGES: [(f64, f64); 4] = [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)];
/// The class of each mode: surge, sway, heave, roll, pitch, yaw.
const MODE_CLASS: [usize; 6] = [1, 2, 0, 2, 1, 3];

fn parity(class: usize, image: usize) -> f64 {
    let (a, b) = CLASSES[class];
    let (sx, sy) = IMAGES[image];
    (if sx < 0.0 { a } else { 1.0 }) * (if sy < 0.0 { b } else { 1.0 })
}

/// Generalized normal (n, r x n) at point r.
fn gen_normal(r: V3, n: V3) -> [f64; 6] {
    let m = cross(r, n);
    [n[0], n[1], n[2], m[0], m[1], m[2]]
}

/// Frequency-independent data of one (field panel, source image) pair.
#[derive(Clone, Copy, Debug)]
struct Pair {
    phi_r: f64,
    vn_r: f64,
    r: f64,
    z: f64,
    nh: f64,
    nz: f64,
    area: f64,
    phi_img: f64,
}

/// Radiation solution at one frequency: potentials per unit velocity on the quadrant panels,
/// added mass and damping.
#[derive(Clone, Debug)]
struct Solution {
    psi: [Vec<Complex64>; 6],
    added: [[f64; 6]; 6],
    damping: [[f64; 6]; 6],
}

/// The hull's radiation solutions on a frequency table and its mesh.
#[derive(Clone, Debug)]
pub struct PanelModel {
    quad: Vec<Panel>,
    /// Full-mesh quadrature points: position, weight, generalized normal, and the panel
    /// (quadrant index, image) they belong to.
    points: Vec<(V3, f64, [f64; 6], usize, usize)>,
    omegas: Vec<f64>,
    sols: Vec<Solution>,
    rho: f64,
}

impl PanelModel {
    /// Solves the radiation problem on `quad` (panels of the quadrant x >= 0, y >= 0) at
    /// w = 0 (rigid lid) and at each of `omegas`.
    pub fn new(quad: Vec<Panel>, omegas: &[f64], rho: f64) -> PanelModel {
        let nq = quad.len();
        let kmax = omegas.iter().fold(0.0f64, |a, &w| a.max(w * w / GRAVITY));
        let images: Vec<Vec<Panel>> = IMAGES
            .iter()
            .map(|&(sx, sy)| quad.iter().map(|p| p.mirrored(sx, sy)).collect())
            .collect();
        let rmax = images
            .iter()
            .flatten()
            .flat_map(|a| {
                quad.iter()
                    .map(move |b| (a.c[0] - b.c[0]).hypot(a.c[1] - b.c[1]))
            })
            .fold(0.0, f64::max);
        let zmax = quad.iter().map(|p| -p.c[2]).fold(0.0, f64::max) * 2.0;
        let table = WaveTables::new(kmax * rmax * 1.02 + 0.2, kmax * zmax * 1.02 + 0.2);
        // Pairs, field panel i (quadrant) against source panel j in image s.
        let pairs: Vec<Pair> = (0..nq)
            .into_par_iter()
            .flat_map_iter(|i| {
                let pi = &quad[i];
                let images = &images;
                (0..nq).flat_map(move |j| {
                    (0..4).map(move |s| {
                        let pj = &images[s][j];
                        let x = pi.c;
                        let xi = [x[0], x[1], -x[2]];
                        let (p1, g1) = rankine(x, pj);
                        let (p2, g2) = rankine(xi, pj);
                        let g = [g1[0] + g2[0], g1[1] + g2[1], g1[2] - g2[2]];
                        let vn_r = if i == j && s == 0 {
                            // Own panel, fluid side: -2 pi, plus the image.
                            -2.0 * PI - pi.n[2] * g2[2] + pi.n[0] * g2[0] + pi.n[1] * g2[1]
                        } else {
                            dot(pi.n, g)
                        };
                        let (dx, dy) = (x[0] - pj.c[0], x[1] - pj.c[1]);
                        let r = dx.hypot(dy);
                        let nh = if r > 0.0 {
                            (pi.n[0] * dx + pi.n[1] * dy) / r
                        } else {
                            0.0
                        };
                        Pair {
                            phi_r: p1 + p2,
                            vn_r,
                            r,
                            z: x[2] + pj.c[2],
                            nh,
                            nz: pi.n[2],
                            area: pj.area,
                            phi_img: p2,
                        }
                    })
                })
            })
            .collect();
        let mut all = vec![0.0];
        all.extend_from_slice(omegas);
        let sols: Vec<Solution> = all
            .par_iter()
            .map(|&w| Self::solve(&quad, &pairs, &table, w, rho))
            .collect();
        let mut points = Vec::new();
        for (s, img) in images.iter().enumerate() {
            for (q, p) in img.iter().enumerate() {
                for &(x, wgt) in &p.gauss {
                    points.push((x, wgt, gen_normal(x, p.n), q, s));
                }
            }
        }
        PanelModel {
            quad,
            points,
            omegas: all,
            sols,
            rho,
        }
    }

    fn solve(quad: &[Panel], pairs: &[Pair], table: &WaveTables, w: f64, rho: f64) -> Solution {
        let nq = quad.len();
        let k = w * w / GRAVITY;
        let mut mvn: Vec<DMatrix<Complex64>> = (0..4).map(|_| DMatrix::zeros(nq, nq)).collect();
        let mut mphi: Vec<DMatrix<Complex64>> = (0..4).map(|_| DMatrix::zeros(nq, nq)).collect();
        let s4 = 1.0 / (4.0 * PI);
        for i in 0..nq {
            for j in 0..nq {
                for s in 0..4 {
                    let p = &pairs[(i * nq + j) * 4 + s];
                    let (mut phi, mut vn) =
                        (Complex64::new(p.phi_r, 0.0), Complex64::new(p.vn_r, 0.0));
                    if k > 0.0 {
                        let (x, y) = (k * p.r, -k * p.z);
                        let (f, fx) = table.eval(x, y);
                        let e = (k * p.z).exp();
                        let (j0, j1, _, _) = bessel01(x);
                        let a = p.area;
                        let gw = Complex64::new(2.0 * k * f * a, -2.0 * PI * k * e * j0 * a);
                        let gr =
                            Complex64::new(2.0 * k * k * fx * a, 2.0 * PI * k * k * e * j1 * a);
                        let gz = Complex64::new(
                            2.0 * k * k * f * a + 2.0 * k * p.phi_img,
                            -2.0 * PI * k * k * e * j0 * a,
                        );
                        phi += gw;
                        vn += gr * p.nh + gz * p.nz;
                    }
                    for c in 0..4 {
                        let sg = parity(c, s) * s4;
                        mvn[c][(i, j)] += vn * sg;
                        mphi[c][(i, j)] += phi * sg;
                    }
                }
            }
        }
        let mut psi: [Vec<Complex64>; 6] =
            std::array::from_fn(|_| vec![Complex64::new(0.0, 0.0); nq]);
        for c in 0..4 {
            let modes: Vec<usize> = (0..6).filter(|&m| MODE_CLASS[m] == c).collect();
            let mut rhs = DMatrix::<Complex64>::zeros(nq, modes.len());
            for (i, p) in quad.iter().enumerate() {
                let nn = gen_normal(p.c, p.n);
                for (col, &m) in modes.iter().enumerate() {
                    rhs[(i, col)] = Complex64::new(nn[m], 0.0);
                }
            }
            let lu = std::mem::replace(&mut mvn[c], DMatrix::zeros(0, 0)).lu();
            let sigma = lu.solve(&rhs).expect("panel system is regular");
            let phi = &mphi[c] * sigma;
            for (col, &m) in modes.iter().enumerate() {
                psi[m] = phi.column(col).iter().copied().collect();
            }
        }
        let mut added = [[0.0; 6]; 6];
        let mut damping = [[0.0; 6]; 6];
        for a in 0..6 {
            for b in 0..6 {
                if MODE_CLASS[a] != MODE_CLASS[b] {
                    continue;
                }
                // int psi_b n_a dS over the hull: four times the quadrant.
                let mut s = Complex64::new(0.0, 0.0);
                for (i, p) in quad.iter().enumerate() {
                    s += psi[b][i] * (gen_normal(p.c, p.n)[a] * p.area);
                }
                s *= 4.0;
                added[a][b] = -rho * s.re;
                damping[a][b] = w * rho * s.im;
            }
        }
        Solution {
            psi,
            added,
            damping,
        }
    }

    /// Highest frequency of the table (rad/s).
    pub fn omega_max(&self) -> f64 {
        *self.omegas.last().expect("table")
    }

    /// Number of panels on the whole hull.
    pub fn panel_count(&self) -> usize {
        4 * self.quad.len()
    }

    fn index(&self, w: f64) -> (usize, f64) {
        let ws = &self.omegas;
        let last = ws.len() - 1;
        if w >= ws[last] {
            return (last - 1, 1.0);
        }
        let i = ws.partition_point(|&x| x <= w).max(1) - 1;
        (i, (w - ws[i]) / (ws[i + 1] - ws[i]))
    }

    /// Added mass (linear in w between the table's frequencies, the first being w = 0).
    pub fn added_mass(&self, w: f64) -> [[f64; 6]; 6] {
        let (i, t) = self.index(w);
        let (a, b) = (&self.sols[i].added, &self.sols[i + 1].added);
        std::array::from_fn(|p| std::array::from_fn(|q| a[p][q] * (1.0 - t) + b[p][q] * t))
    }

    /// Radiation damping, interpolated like the added mass (zero at w = 0).
    pub fn damping(&self, w: f64) -> [[f64; 6]; 6] {
        let (i, t) = self.index(w);
        let (a, b) = (&self.sols[i].damping, &self.sols[i + 1].damping);
        std::array::from_fn(|p| std::array::from_fn(|q| a[p][q] * (1.0 - t) + b[p][q] * t))
    }

    /// Excitation per metre of wave amplitude (Haskind), the potentials interpolated in w.
    pub fn excitation(&self, w: f64, heading_deg: f64) -> [Complex64; 6] {
        let (i, t) = self.index(w);
        let (sa, sb) = (&self.sols[i], &self.sols[i + 1]);
        let k = w * w / GRAVITY;
        let (sn, cs) = heading_deg.to_radians().sin_cos();
        let mut fk = [Complex64::new(0.0, 0.0); 6];
        let mut dif = [Complex64::new(0.0, 0.0); 6];
        let mut cache: Option<(usize, usize, [Complex64; 6])> = None;
        for &(x, wgt, gn, q, s) in &self.points {
            let e = Complex64::from_polar(wgt * (k * x[2]).exp(), -k * (x[0] * cs + x[1] * sn));
            // Normal of the panel (the first three generalized components).
            let dn = e * Complex64::new(cs * gn[0] + sn * gn[1], gn[2]);
            let psi = match cache {
                Some((cq, cs2, v)) if cq == q && cs2 == s => v,
                _ => {
                    let v: [Complex64; 6] = std::array::from_fn(|m| {
                        (sa.psi[m][q] * (1.0 - t) + sb.psi[m][q] * t) * parity(MODE_CLASS[m], s)
                    });
                    cache = Some((q, s, v));
                    v
                }
            };
            for m in 0..6 {
                fk[m] += e * gn[m];
                dif[m] += psi[m] * dn;
            }
        }
        let iwr = Complex64::new(0.0, w * self.rho);
        std::array::from_fn(|m| iwr * (Complex64::new(0.0, GRAVITY / w) * fk[m] - dif[m] * w))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Panel {
        Panel::new(
            vec![
                [-1.0, -1.0, -5.0],
                [1.0, -1.0, -5.0],
                [1.0, 1.0, -5.0],
                [-1.0, 1.0, -5.0],
            ],
            [0.0, 0.0, 1.0],
        )
    }

    fn brute(p: V3, pan: &Panel) -> f64 {
        // Midpoint rule on a fine grid of the square [-1, 1]^2 at z = -5.
        let n = 400;
        let h = 2.0 / n as f64;
        let mut s = 0.0;
        for i in 0..n {
            for j in 0..n {
                let q = [
                    -1.0 + (i as f64 + 0.5) * h,
                    -1.0 + (j as f64 + 0.5) * h,
                    pan.c[2],
                ];
                s += h * h / norm(sub(p, q));
            }
        }
        s
    }

    #[test]
    fn rankine_potential_and_gradient() {
        let pan = square();
        for p in [
            [0.3, 0.2, -4.5],
            [1.5, 0.4, -5.2],
            [2.5, -1.0, -5.0],
            [0.1, 0.1, -6.0],
        ] {
            let (phi, g) = rankine(p, &pan);
            let want = brute(p, &pan);
            assert!((phi - want).abs() < 2e-3 * want, "{p:?}: {phi} vs {want}");
            let h = 1e-5;
            for d in 0..3 {
                let mut a = p;
                let mut b = p;
                a[d] += h;
                b[d] -= h;
                let fd = (rankine(a, &pan).0 - rankine(b, &pan).0) / (2.0 * h);
                assert!(
                    (fd - g[d]).abs() < 1e-5 * (1.0 + fd.abs()),
                    "{p:?} d{d}: {fd} vs {}",
                    g[d]
                );
            }
        }
        // Centre, in the plane: 8 a asinh(1) for half-side a = 1.
        let (phi, _) = rankine([0.0, 0.0, -5.0], &pan);
        assert!((phi - 8.0 * 1f64.asinh()).abs() < 1e-12);
    }

    #[test]
    fn wave_table_matches_direct() {
        let t = WaveTables::new(12.0, 4.0);
        for &(x, y) in &[
            (0.05, 0.03),
            (3.3, 0.7),
            (9.71, 2.2),
            (0.5, 3.1),
            (1.0, 0.01),
        ] {
            let (a, ax) = t.eval(x, y);
            let (b, bx) = wave_direct(x, y);
            assert!(
                (a - b).abs() < 3e-3 * (1.0 + b.abs()),
                "{x} {y}: {a} vs {b}"
            );
            assert!(
                (ax - bx).abs() < 3e-3 * (1.0 + bx.abs()),
                "{x} {y}: {ax} vs {bx}"
            );
        }
    }
}
