//! The emitted linearizations (`jacobians`, derived symbolically, and `linearize`) against
//! central finite differences of the emitted `accelerations`, for every model, free and with
//! held coordinates; at the still equilibrium against closed forms; and the `Model` trait's
//! contract: held coordinates, lookup by name, typed errors for slices of the wrong length,
//! non-finite inputs and overflow.
//!
//! # Error model of the finite differences
//!
//! Each column of `x' = A x + B u + E0 s + E1 s' + E2 s''` is compared with the
//! Richardson-extrapolated central difference of `q''` in one variable `v` with step `h_v`
//! ([`harbor_tests::fd::derivative_vec`], steps `h, h/2, h/4`):
//!
//! * truncation, `3.1e-6 h^6 f^(7)`: zero for the rates (`q''` is quadratic in `q'` and in
//!   the prescribed rates), the prescribed accelerations and the inputs (linear). In angles
//!   the accelerations are analytic with singularities at a distance `d` from the real
//!   point: the pole of `M^-1` at theta = +-90 deg (`M33 = m_p l^2 cos^2 theta`), `d >= 0.17
//!   rad` from the sampled `|theta| <= 80 deg`; and the complex zeros of the Schur complement
//!   `m_t + m_p (1 - |a|^2)` of `M` (`|a| <= 1` a direction cosine of the boom and the rope),
//!   which near `|a| = 1` lie about `sqrt(m_t / m_p) >= 0.1 rad` away in any angle, the
//!   ship's too. For a double pole `f^(7) = 8!/(2 d^6) f'`, a truncation of
//!   `0.0625 (h/d)^6 |f'|`: with `h = 0.001 rad` below `1e-13 |f'|`. (Measured: at
//!   `h = 0.01 rad` the error reached 100 times the tolerance at theta = 80 deg, and 0.7 % of
//!   it in yaw with `m_t / m_p = 0.01`; the reason for the step.) The trolley position
//!   (`h = 0.5 m`) and the ship's translations (`h = 0.5 m`) enter as polynomials of degree
//!   one at most: exact. The rope length (`h = 0.01 m`) enters as polynomials and `1/l`
//!   (`l >= 1 m`): `0.0156 (h/l)^6 < 2e-14` relative.
//! * round-off: an evaluation of `q''_i` carries an error of at most `~ 256 eps N_i`, with
//!   `N_i = (|M^-1| (|M| |q''| + |c^cor| + |c^grav| + |c^exc| + |f|))_i` the componentwise
//!   bound of the solve (`c` taken as the sum of its parts' magnitudes, for the cancellation
//!   inside `c`); Richardson's weights turn an error `d` of the values into
//!   `(256 + 40 + 1)/45 d/h = 6.6 d / h`, so about `4e-13 N_i / h`.
//!
//! The tolerance of entry `(i, v)` is [`TOLERANCE`] `(N_i / h_v + |J_iv|)` with
//! `TOLERANCE = 1e-11` and `J_iv` the finite difference: 25 times the round-off bound and
//! 100 times the truncation bound. A wrong entry is seen once it exceeds `1e-11` of itself
//! plus the change of `q''_i` over one step. (The `|J_iv|` part covers the round-off of the
//! values sampled a step away: at the equilibrium `N_i` is zero, not the accelerations at
//! `q +- h`.) The measured worst ratios are printed; they are far below 1 because the bound
//! `256 eps N_i` on the round-off of `q''` is pessimistic.

mod support;

use harbor_eom::{
    EomError, Jacobians, Linearization, Model, crane, crane_gantry, crane_held, crane6, linearize,
};
use harbor_tests::fd;
use nalgebra::{DMatrix, DVector, Vector2, Vector3, Vector4};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use std::cell::Cell;
use support::*;

/// See the module's error model.
const TOLERANCE: f64 = 1e-11;

/// The models as their typed parameters, for the parts of `c` (the noise scale).
#[derive(Clone, Debug)]
enum Kind {
    Crane(crane::Params),
    Held(crane_held::Params),
    Six(crane6::Params),
    Gantry(crane_gantry::Params),
}

/// A model at one state, over the slices of [`Model`], with the coordinates it holds.
#[derive(Clone, Debug)]
struct Point {
    kind: Kind,
    q: Vec<f64>,
    q_d: Vec<f64>,
    s: Vec<f64>,
    u: Vec<f64>,
    held: Vec<bool>,
}

fn slots3(s: &ShipMotion) -> Vec<f64> {
    vec![
        s.z, s.z_d, s.z_dd, s.phi, s.phi_d, s.phi_dd, s.psi, s.psi_d, s.psi_dd,
    ]
}

fn slots6(s: &crane6::Prescribed) -> Vec<f64> {
    vec![
        s.x_s, s.x_s_d, s.x_s_dd, s.y_s, s.y_s_d, s.y_s_dd, s.z, s.z_d, s.z_dd, s.phi, s.phi_d,
        s.phi_dd, s.psi, s.psi_d, s.psi_dd, s.chi, s.chi_d, s.chi_dd, s.l, s.l_d, s.l_dd,
    ]
}

fn prescribed_of(s: &[f64]) -> crane6::Prescribed {
    crane6::Prescribed {
        x_s: s[0],
        x_s_d: s[1],
        x_s_dd: s[2],
        y_s: s[3],
        y_s_d: s[4],
        y_s_dd: s[5],
        z: s[6],
        z_d: s[7],
        z_dd: s[8],
        phi: s[9],
        phi_d: s[10],
        phi_dd: s[11],
        psi: s[12],
        psi_d: s[13],
        psi_dd: s[14],
        chi: s[15],
        chi_d: s[16],
        chi_dd: s[17],
        l: s[18],
        l_d: s[19],
        l_dd: s[20],
    }
}

fn ship_of(s: &[f64]) -> ShipMotion {
    ShipMotion {
        z: s[0],
        z_d: s[1],
        z_dd: s[2],
        phi: s[3],
        phi_d: s[4],
        phi_dd: s[5],
        psi: s[6],
        psi_d: s[7],
        psi_dd: s[8],
    }
}

fn v3(v: &[f64]) -> Vector3<f64> {
    Vector3::from_column_slice(v)
}

fn v2(v: &[f64]) -> Vector2<f64> {
    Vector2::from_column_slice(v)
}

impl Point {
    fn crane(c: &Case) -> Point {
        Point {
            kind: Kind::Crane(c.p),
            q: c.q.as_slice().to_vec(),
            q_d: c.q_d.as_slice().to_vec(),
            s: slots3(&c.s),
            u: vec![c.u.f_y],
            held: vec![false; 3],
        }
    }

    fn held(p: crane_held::Params, q: Vector2<f64>, q_d: Vector2<f64>, s: &ShipMotion) -> Point {
        Point {
            kind: Kind::Held(p),
            q: q.as_slice().to_vec(),
            q_d: q_d.as_slice().to_vec(),
            s: slots3(s),
            u: vec![],
            held: vec![false; 2],
        }
    }

    fn six(c: &Case6) -> Point {
        Point {
            kind: Kind::Six(c.p),
            q: c.q.as_slice().to_vec(),
            q_d: c.q_d.as_slice().to_vec(),
            s: slots6(&c.s),
            u: vec![c.u.f_y],
            held: vec![false; 3],
        }
    }

    fn gantry(c: &CaseGantry) -> Point {
        Point {
            kind: Kind::Gantry(c.p),
            q: c.q.as_slice().to_vec(),
            q_d: c.q_d.as_slice().to_vec(),
            s: slots6(&as_six(&c.s)),
            u: vec![c.u.f_x, c.u.f_y],
            held: vec![false; 4],
        }
    }

    /// The same point with coordinate 0 held still: the trolley of crane and crane6, the
    /// gantry of crane_gantry.
    fn first_held(mut self) -> Point {
        self.held[0] = true;
        self.q_d[0] = 0.0;
        self
    }

    fn model(&self) -> Box<dyn Model> {
        match &self.kind {
            Kind::Crane(p) => Box::new(*p),
            Kind::Held(p) => Box::new(*p),
            Kind::Six(p) => Box::new(*p),
            Kind::Gantry(p) => Box::new(*p),
        }
    }

    fn free(&self) -> Vec<usize> {
        (0..self.q.len()).filter(|&i| !self.held[i]).collect()
    }

    /// `sum |c^part_i|` over coriolis, gravity and excitation, at the point's rates.
    fn parts_abs(&self) -> Vec<f64> {
        let sum = |parts: &[&[f64]]| -> Vec<f64> {
            (0..parts[0].len())
                .map(|i| parts.iter().map(|p| p[i].abs()).sum())
                .collect()
        };
        match &self.kind {
            Kind::Crane(p) => {
                let (q, qd, s) = (v3(&self.q), v3(&self.q_d), ship_of(&self.s));
                sum(&[
                    crane::coriolis(p, &q, &qd, &s).as_slice(),
                    crane::gravity(p, &q, &s).as_slice(),
                    crane::excitation(p, &q, &qd, &s).as_slice(),
                ])
            }
            Kind::Held(p) => {
                let (q, qd, s) = (v2(&self.q), v2(&self.q_d), held_s(&ship_of(&self.s)));
                sum(&[
                    crane_held::coriolis(p, &q, &qd, &s).as_slice(),
                    crane_held::gravity(p, &q, &s).as_slice(),
                    crane_held::excitation(p, &q, &qd, &s).as_slice(),
                ])
            }
            Kind::Six(p) => {
                let (q, qd, s) = (v3(&self.q), v3(&self.q_d), prescribed_of(&self.s));
                sum(&[
                    crane6::coriolis(p, &q, &qd, &s).as_slice(),
                    crane6::gravity(p, &q, &s).as_slice(),
                    crane6::excitation(p, &q, &qd, &s).as_slice(),
                ])
            }
            Kind::Gantry(p) => {
                let v4 = |v: &[f64]| Vector4::from_column_slice(v);
                let (q, qd) = (v4(&self.q), v4(&self.q_d));
                let s = as_gantry(&prescribed_of(&self.s));
                sum(&[
                    crane_gantry::coriolis(p, &q, &qd, &s).as_slice(),
                    crane_gantry::gravity(p, &q, &s).as_slice(),
                    crane_gantry::excitation(p, &q, &qd, &s).as_slice(),
                ])
            }
        }
    }

    /// q'' of the moving coordinates at the point with `edit` applied to its slices.
    fn accelerations(&self, edit: impl Fn(&mut Point)) -> DVector<f64> {
        let mut p = self.clone();
        edit(&mut p);
        let n = p.q.len();
        let mut q_dd = vec![0.0; n];
        self.model()
            .accelerations_held(&p.q, &p.q_d, &p.s, &p.u, &p.held, &mut q_dd)
            .expect("regular state");
        DVector::from_iterator(self.free().len(), self.free().iter().map(|&i| q_dd[i]))
    }

    /// `N_i` of the module's error model, for the moving coordinates.
    fn noise(&self) -> DVector<f64> {
        let model = self.model();
        let n = self.q.len();
        let (mut m, mut c, mut f) = (vec![0.0; n * n], vec![0.0; n], vec![0.0; n]);
        model
            .mass_matrix_and_bias(&self.q, &self.q_d, &self.s, &mut m, &mut c)
            .expect("finite");
        model
            .generalized_forces(&self.q, &self.q_d, &self.s, &self.u, &mut f)
            .expect("finite");
        let parts = self.parts_abs();
        let free = self.free();
        let k = free.len();
        let mm = DMatrix::from_fn(k, k, |a, b| m[free[a] * n + free[b]]);
        let a = self.accelerations(|_| {});
        let r = DVector::from_fn(k, |i, _| {
            (0..k).map(|j| mm[(i, j)].abs() * a[j].abs()).sum::<f64>()
                + parts[free[i]]
                + f[free[i]].abs()
        });
        let inv = mm.try_inverse().expect("regular M");
        inv.abs() * r
    }

    fn linearization(&self) -> Linearization {
        self.model()
            .linearization(&self.q, &self.q_d, &self.s, &self.u, &self.held)
            .expect("regular state")
    }
}

/// A variable of the linearization: which slice, which slot, its step, and where its column
/// sits in `A`, `B` or `E`.
#[derive(Clone, Copy, Debug)]
enum Var {
    Q(usize),
    Qd(usize),
    S(usize),
    U(usize),
}

/// The step of each variable (see the module's error model).
fn step(model: &dyn Model, v: Var) -> f64 {
    match v {
        Var::Q(i) => {
            if model.coordinates()[i].unit == "m" {
                0.5
            } else {
                0.001
            }
        }
        Var::Qd(_) => 0.5,
        Var::S(slot) => match slot % 3 {
            0 => match model.prescribed()[slot / 3].name {
                "l" => 0.01,
                _ if model.prescribed()[slot / 3].unit == "m" => 0.5,
                _ => 0.001,
            },
            1 => 0.5,
            _ => 1.0,
        },
        Var::U(_) => 1e3,
    }
}

/// The column of the linearization for `v`: the lower rows (the accelerations).
fn column(lin: &Linearization, k: usize, v: Var, free: &[usize]) -> DVector<f64> {
    let lower = |m: &DMatrix<f64>, c: usize| DVector::from_fn(k, |i, _| m[(k + i, c)]);
    match v {
        Var::Q(i) => lower(&lin.a, free.iter().position(|&f| f == i).expect("free")),
        Var::Qd(i) => lower(&lin.a, k + free.iter().position(|&f| f == i).expect("free")),
        Var::S(slot) => lower(&lin.e[slot % 3], slot / 3),
        Var::U(j) => lower(&lin.b, j),
    }
}

/// The worst `|linearization - finite difference| / (TOLERANCE N_i / h_v)` over every entry
/// of `lin` (default: the point's own), and a check of the upper rows (`q' = q'`).
fn jacobian_error(p: &Point, lin: Option<&Linearization>) -> f64 {
    let own;
    let lin = match lin {
        Some(l) => l,
        None => {
            own = p.linearization();
            &own
        }
    };
    let model = p.model();
    let free = p.free();
    let k = free.len();
    assert_eq!(lin.coordinates, free);
    let noise = p.noise();
    let mut vars: Vec<Var> = free.iter().map(|&i| Var::Q(i)).collect();
    vars.extend(free.iter().map(|&i| Var::Qd(i)));
    vars.extend((0..p.s.len()).map(Var::S));
    vars.extend((0..p.u.len()).map(Var::U));
    let mut worst = 0.0f64;
    for v in vars {
        let h = step(model.as_ref(), v);
        let fd = fd::derivative_vec(
            |e| {
                p.accelerations(|x| match v {
                    Var::Q(i) => x.q[i] += e,
                    Var::Qd(i) => x.q_d[i] += e,
                    Var::S(j) => x.s[j] += e,
                    Var::U(j) => x.u[j] += e,
                })
            },
            h,
        );
        let lin_col = column(lin, k, v, &free);
        for i in 0..k {
            let ratio = (lin_col[i] - fd[i]).abs()
                / (TOLERANCE * (noise[i] / h + fd[i].abs()) + f64::MIN_POSITIVE);
            worst = worst.max(ratio);
        }
    }
    // the upper rows are x' = q': exactly [0 I], no B or E
    for i in 0..k {
        for c in 0..2 * k {
            let want = if c == k + i { 1.0 } else { 0.0 };
            assert_eq!(lin.a[(i, c)], want, "A[{i}][{c}]");
        }
        assert!(lin.b.row(i).iter().all(|&v| v == 0.0));
        assert!(lin.e.iter().all(|e| e.row(i).iter().all(|&v| v == 0.0)));
    }
    worst
}

fn run<S: Strategy>(
    name: &str,
    cases: u32,
    strategy: S,
    check: impl Fn(S::Value) -> Result<f64, TestCaseError>,
) -> f64 {
    let worst = Cell::new(0.0f64);
    let mut runner = TestRunner::new(Config::with_cases(cases));
    runner
        .run(&strategy, |v| {
            let r = check(v)?;
            worst.set(worst.get().max(r));
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    println!(
        "{name}: worst ratio over {cases} cases = {:.3e}",
        worst.get()
    );
    worst.get()
}

fn held_points() -> impl Strategy<Value = Point> {
    (held_params(), state2(), ship()).prop_map(|(p, (q, qd, _), s)| Point::held(p, q, qd, &s))
}

fn agree(p: &Point) -> Result<f64, TestCaseError> {
    let ratio = jacobian_error(p, None);
    prop_assert!(ratio <= 1.0, "ratio {ratio} at {p:?}");
    // the accelerations it reports are those of the model
    let lin = p.linearization();
    let a = p.accelerations(|_| {});
    let noise = p.noise();
    for i in 0..a.len() {
        prop_assert!((lin.q_dd[i] - a[i]).abs() <= 1e3 * f64::EPSILON * noise[i]);
    }
    Ok(ratio)
}

#[test]
fn crane_linearization_matches_finite_differences() {
    run(
        "crane: |linearization - FD| / tolerance",
        1000,
        case(),
        |c| agree(&Point::crane(&c)),
    );
}

#[test]
fn crane_held_linearization_matches_finite_differences() {
    run(
        "crane_held: |linearization - FD| / tolerance",
        1000,
        held_points(),
        |p| agree(&p),
    );
}

#[test]
fn crane6_linearization_matches_finite_differences() {
    run(
        "crane6: |linearization - FD| / tolerance",
        1000,
        case6(),
        |c| agree(&Point::six(&c)),
    );
}

#[test]
fn crane_gantry_linearization_matches_finite_differences() {
    run(
        "crane_gantry: |linearization - FD| / tolerance",
        500,
        case_gantry(),
        |c| agree(&Point::gantry(&c)),
    );
}

#[test]
fn crane_gantry_with_the_gantry_held_matches_finite_differences() {
    run(
        "crane_gantry, x held: |linearization - FD| / tolerance",
        300,
        case_gantry(),
        |c| agree(&Point::gantry(&c).first_held()),
    );
}

#[test]
fn linearizations_with_the_trolley_held_match_finite_differences() {
    run(
        "crane, y held: |linearization - FD| / tolerance",
        300,
        case(),
        |c| agree(&Point::crane(&c).first_held()),
    );
    run(
        "crane6, y held: |linearization - FD| / tolerance",
        300,
        case6(),
        |c| agree(&Point::six(&c).first_held()),
    );
}

#[test]
fn typed_and_trait_linearizations_are_the_same() {
    run(
        "typed = trait (bit for bit)",
        200,
        (case(), case6()),
        |(c, c6)| {
            let typed = crane::linearization(&c.p, &c.q, &c.q_d, &c.s, &c.u).expect("regular");
            prop_assert_eq!(&typed, &Point::crane(&c).linearization());
            let typed =
                crane6::linearization(&c6.p, &c6.q, &c6.q_d, &c6.s, &c6.u).expect("regular");
            prop_assert_eq!(&typed, &Point::six(&c6).linearization());
            Ok(0.0)
        },
    );
}

// ---------------------------------------------------------------------------------------
// The comparison can fail: corrupted Jacobians, linearized by the crate's own `linearize`.

type Corrupt = (&'static str, fn(&mut Jacobians));

fn jacobian_corruptions() -> Vec<Corrupt> {
    vec![
        ("dM/dq dropped (the M'(q) q'' term of A)", |j| {
            j.m_q.iter_mut().for_each(|m| m.fill(0.0))
        }),
        ("dM/ds dropped (the M'(s) q'' term of E0)", |j| {
            j.m_s.iter_mut().for_each(|m| m.fill(0.0))
        }),
        ("d(c - f)/dq' row 1 sign flipped", |j| {
            let r = -j.q_d.row(1).into_owned();
            j.q_d.set_row(1, &r)
        }),
        ("d(c - f)/dq column 1 * (1 + 1e-5)", |j| {
            let c = j.q.column(1) * (1.0 + 1e-5);
            j.q.set_column(1, &c)
        }),
        ("d(c - f)/ds'' dropped", |j| j.s[2].fill(0.0)),
        ("d(c - f)/ds' row 2 sign flipped", |j| {
            let r = -j.s[1].row(2).into_owned();
            j.s[1].set_row(2, &r)
        }),
        ("d(c - f)/du sign flipped", |j| j.u.neg_mut()),
        ("M[0][1] sign flipped", |j| {
            j.m[(0, 1)] = -j.m[(0, 1)];
            j.m[(1, 0)] = -j.m[(1, 0)];
        }),
    ]
}

#[test]
fn corrupted_jacobians_are_detected() {
    let list = jacobian_corruptions();
    let cases = 200;
    for (model, points) in [("crane", 0), ("crane6", 1)] {
        let detected: Vec<Cell<u32>> = list.iter().map(|_| Cell::new(0)).collect();
        let strategy = (case(), case6());
        run(
            &format!("{model}, uncorrupted: |linearization - FD| / tolerance"),
            cases,
            strategy,
            |(c, c6)| {
                let p = if points == 0 {
                    Point::crane(&c)
                } else {
                    Point::six(&c6)
                };
                let model = p.model();
                let j = model.jacobians(&p.q, &p.q_d, &p.s, &p.u).expect("regular");
                let good = linearize(&j, &p.held, model.name(), model.singular()).expect("regular");
                let ratio = jacobian_error(&p, Some(&good));
                prop_assert!(ratio <= 1.0);
                for ((_, corrupt), seen) in list.iter().zip(&detected) {
                    let mut bad = j.clone();
                    corrupt(&mut bad);
                    let lin =
                        linearize(&bad, &p.held, model.name(), model.singular()).expect("regular");
                    if jacobian_error(&p, Some(&lin)) > 1.0 {
                        seen.set(seen.get() + 1);
                    }
                }
                Ok(ratio)
            },
        );
        for ((name, _), seen) in list.iter().zip(&detected) {
            println!(
                "{model}: {name}: detected in {} of {cases} cases",
                seen.get()
            );
            assert!(
                seen.get() >= cases - cases / 50,
                "{model}: {name} too often unseen"
            );
        }
    }
}

// ---------------------------------------------------------------------------------------
// Closed forms at the still equilibrium (q = q' = 0, ship level and still, no force).
//
// There the trolley is at (x, y, h), the load at (x, y, h - l); with the direction of eq. (7),
// d = (-cos th sin de, sin th, -cos th cos de) ~ (-de, th, -1), the load's velocity is
// (-l de', y' + l th', 0) to first order, so
//   T = m_t y'^2 / 2 + m_p ((y' + l th')^2 + l^2 de'^2) / 2,
//   U = const + m_p g l (th^2 + de^2) / 2          (from -m_p g l cos th cos de),
//   D = b (th'^2 + de'^2) / 2:
// M = [[m_t + m_p, m_p l, 0], [m_p l, m_p l^2, 0], [0, 0, m_p l^2]], K = m_p g l diag(0, 1, 1),
// C = b diag(0, 1, 1), and q'' = -M^-1 (K q + C q') + M^-1 (f_y, 0, 0).
//
// * Trolley held (the y row and column gone): th'' = -(g/l) th - b/(m_p l^2) th', and the same
//   for de: the spherical pendulum, w^2 = g/l.
// * Trolley free: the (y, th) block of M has det = m_t m_p l^2 and inverse
//   [[m_p l^2, -m_p l], [-m_p l, m_t + m_p]] / (m_t m_p l^2), so
//     y''  = (m_p g / m_t) th + (b / (m_t l)) th' + f_y / m_t,
//     th'' = -((m_t + m_p) g / (m_t l)) th - ((m_t + m_p) b / (m_t m_p l^2)) th' - f_y / (m_t l),
//     de'' = -(g/l) de - (b / (m_p l^2)) de':
//   the trolley-pendulum pair, w^2 = (m_t + m_p) g / (m_t l), B = (1/m_t, -1/(m_t l), 0).
//   (Check: from the th row, y'' = -l th'' - g th - b th'/(m_p l); in the y row,
//   (m_t + m_p) y'' + m_p l th'' = f_y gives -m_t l th'' = f_y + (m_t + m_p)(g th + b th'/(m_p l)).)
// * Ship accelerations move the suspension point; the angles are inertial, so the load sees
//   the point's acceleration, the free trolley the boom's: a surge acceleration a_x swings the
//   load aft, de'' = a_x / l; a sway acceleration a_y leaves the free trolley where it was in
//   the inertial frame, y'' = -a_y, th'' = 0; a yaw acceleration turns the point (x, y, h) by
//   (-chi'' y, chi'' x, 0): y'' = -x chi'', de'' = -y chi'' / l (free trolley); a roll
//   acceleration moves it by (0, -h phi'', y phi''): y'' = h phi'' (free), th'' = h phi'' / l
//   (held); a pitch acceleration by (h psi'', 0, -x psi''): de'' = h psi'' / l.
// * A static roll tilts the boom: gravity pulls the trolley along it with (m_t + m_p) g phi, a
//   force -(m_t + m_p) g phi in place of f_y: y'' = -(m_t + m_p) g phi / m_t,
//   th'' = (m_t + m_p) g phi / (m_t l).

thread_local! {
    /// The worst `|linearization - closed form| / scale` of the equilibrium test.
    static WORST_CLOSED: Cell<f64> = const { Cell::new(0.0) };
}

/// Compares `got` with `want` to `1e-12` of `scale`.
fn close(what: &str, got: f64, want: f64, scale: f64) {
    WORST_CLOSED.with(|w| w.set(w.get().max((got - want).abs() / scale)));
    assert!(
        (got - want).abs() <= 1e-12 * scale,
        "{what}: linearization {got}, closed form {want}"
    );
}

#[test]
fn equilibrium_matches_the_closed_forms() {
    let mut runner = TestRunner::new(Config::with_cases(200));
    let strategy = (params(), 0.0..1.0f64);
    runner
        .run(&strategy, |(p, zeta)| {
            let (m_t, m_p, l, g, x, h) = (p.m_t, p.m_p, p.l, p.g, p.x, p.h);
            let w2 = g / l;
            let b = damping_for(zeta, m_p, l, g);
            let y = 1.7;

            // crane_held: the spherical pendulum
            let hp = crane_held::Params {
                m_t,
                m_p,
                h,
                l,
                x,
                g,
                y,
            };
            let lin = crane_held::linearization(
                &hp,
                &Vector2::zeros(),
                &Vector2::zeros(),
                &Default::default(),
            )
            .expect("regular");
            let a = &lin.a;
            for (r, c, want) in [
                (2, 0, -w2),
                (3, 1, -w2),
                (2, 1, 0.0),
                (3, 0, 0.0),
                (2, 2, 0.0),
                (3, 3, 0.0),
            ] {
                close(&format!("crane_held A[{r}][{c}]"), a[(r, c)], want, w2);
            }
            // columns of E2: z'', phi'', psi''
            let e2 = &lin.e[2];
            close("held th''/phi''", e2[(2, 1)], h / l, h / l);
            close("held de''/psi''", e2[(3, 2)], h / l, h / l);
            close("held th''/z''", e2[(2, 0)], 0.0, h / l);
            assert!(
                lin.e[0].iter().all(|v| v.abs() <= 1e-12 * w2),
                "held E0 {:?}",
                lin.e[0]
            );

            // crane: the trolley-pendulum pair
            let cp = p;
            let lin = crane::linearization(
                &cp,
                &Vector3::zeros(),
                &Vector3::zeros(),
                &Default::default(),
                &Default::default(),
            )
            .expect("regular");
            let (a, bb, e0, e2) = (&lin.a, &lin.b, &lin.e[0], &lin.e[2]);
            let wt2 = (m_t + m_p) * g / (m_t * l);
            close("crane y''/th", a[(3, 1)], m_p * g / m_t, wt2 * l);
            close("crane th''/th", a[(4, 1)], -wt2, wt2);
            close("crane de''/de", a[(5, 2)], -w2, wt2);
            close("crane y''/y", a[(3, 0)], 0.0, wt2);
            close("crane B y''", bb[(3, 0)], 1.0 / m_t, 1.0 / m_t);
            close(
                "crane B th''",
                bb[(4, 0)],
                -1.0 / (m_t * l),
                1.0 / (m_t * l),
            );
            close("crane B de''", bb[(5, 0)], 0.0, 1.0 / (m_t * l));
            close("crane y''/phi", e0[(3, 1)], -(m_t + m_p) * g / m_t, wt2 * l);
            close(
                "crane th''/phi",
                e0[(4, 1)],
                (m_t + m_p) * g / (m_t * l),
                wt2,
            );
            close("crane y''/phi''", e2[(3, 1)], h, h);
            close("crane th''/phi''", e2[(4, 1)], 0.0, h);
            close("crane de''/psi''", e2[(5, 2)], h / l, h / l);

            // crane6 with damping, the free trolley and the trolley held
            let p6 = crane6::Params {
                m_t,
                m_p,
                h,
                x,
                g,
                b,
            };
            let s6 = crane6::Prescribed {
                l,
                ..Default::default()
            };
            let lin = crane6::linearization(
                &p6,
                &Vector3::zeros(),
                &Vector3::zeros(),
                &s6,
                &Default::default(),
            )
            .expect("regular");
            let (a, bb, e2) = (&lin.a, &lin.b, &lin.e[2]);
            let scale = wt2 + b / (m_t * l) + b / (m_p * l * l) * (1.0 + m_p / m_t);
            close("crane6 y''/th", a[(3, 1)], m_p * g / m_t, scale * l);
            close("crane6 th''/th", a[(4, 1)], -wt2, scale);
            close("crane6 de''/de", a[(5, 2)], -w2, scale);
            close("crane6 y''/th'", a[(3, 4)], b / (m_t * l), scale * l);
            close(
                "crane6 th''/th'",
                a[(4, 4)],
                -(m_t + m_p) * b / (m_t * m_p * l * l),
                scale,
            );
            close("crane6 de''/de'", a[(5, 5)], -b / (m_p * l * l), scale);
            close("crane6 th''/de'", a[(4, 5)], 0.0, scale);
            close("crane6 B y''", bb[(3, 0)], 1.0 / m_t, 1.0 / m_t);
            close(
                "crane6 B th''",
                bb[(4, 0)],
                -1.0 / (m_t * l),
                1.0 / (m_t * l),
            );
            // E2 columns: x_s'', y_s'', z'', phi'', psi'', chi'', l''
            let acc = h.max(x.abs()).max(1.0) / l;
            close("crane6 de''/x_s''", e2[(5, 0)], 1.0 / l, acc);
            close("crane6 y''/y_s''", e2[(3, 1)], -1.0, acc * l);
            close("crane6 th''/y_s''", e2[(4, 1)], 0.0, acc);
            close("crane6 y''/chi''", e2[(3, 5)], -x, acc * l);
            close("crane6 de''/chi''", e2[(5, 5)], 0.0, acc);
            close("crane6 y''/phi''", e2[(3, 3)], h, acc * l);
            close("crane6 de''/psi''", e2[(5, 4)], h / l, acc);
            close("crane6 /l''", e2.column(6).amax(), 0.0, acc);
            // the trolley held through the trait: the damped spherical pendulum
            let held = p6
                .linearization(
                    &[0.0; 3],
                    &[0.0; 3],
                    &slots6(&s6),
                    &[0.0],
                    &[true, false, false],
                )
                .expect("regular");
            assert_eq!(held.coordinates, vec![1, 2]);
            let a = &held.a;
            let damp = b / (m_p * l * l);
            close("held crane6 th''/th", a[(2, 0)], -w2, w2 + damp);
            close("held crane6 de''/de", a[(3, 1)], -w2, w2 + damp);
            close("held crane6 th''/th'", a[(2, 2)], -damp, w2 + damp);
            close("held crane6 de''/de'", a[(3, 3)], -damp, w2 + damp);
            close("held crane6 th''/de'", a[(2, 3)], 0.0, w2 + damp);
            // zeta is the damping ratio of the held swing: b/(m_p l^2) = 2 zeta w
            close("zeta", damp, 2.0 * zeta * w2.sqrt(), w2.sqrt());
            // with the trolley at y, a yaw acceleration swings the load: de'' = -y chi''/l
            let off = crane6::linearization(
                &p6,
                &Vector3::new(y, 0.0, 0.0),
                &Vector3::zeros(),
                &s6,
                &Default::default(),
            )
            .expect("regular");
            close(
                "crane6 de''/chi'' at y",
                off.e[2][(5, 5)],
                -y / l,
                acc + y / l,
            );
            close("crane6 y''/chi'' at y", off.e[2][(3, 5)], -x, acc * l);
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{e}"));
    println!(
        "still equilibrium, 200 random cranes, 41 entries each: worst |linearization - closed form| / scale = {:.1e}",
        WORST_CLOSED.with(|w| w.get())
    );
}

// ---------------------------------------------------------------------------------------
// Held coordinates: crane with the trolley held is crane_held.

#[test]
fn crane_with_the_trolley_held_is_crane_held() {
    // accelerations_held ignores the held coordinate's rate (the trolley is still, whatever
    // q_d says); the linearization drops its rows and columns. The two are different emitted
    // code for the same equations: they agree to round-off, measured in units of
    // eps N_i (accelerations) and eps N_i / h_v (the Jacobian's entries, the scale of the
    // finite-difference comparison above).
    let (worst_a, worst_j) = (Cell::new(0.0f64), Cell::new(0.0f64));
    run(
        "crane, y held vs crane_held: |difference| / FD tolerance",
        1000,
        case(),
        |c| {
            let hp = crane_held::Params {
                m_t: c.p.m_t,
                m_p: c.p.m_p,
                h: c.p.h,
                l: c.p.l,
                x: c.p.x,
                g: c.p.g,
                y: c.q[0],
            };
            let (q2, qd2) = (
                Vector2::new(c.q[1], c.q[2]),
                Vector2::new(c.q_d[1], c.q_d[2]),
            );
            let held_point = Point::held(hp, q2, qd2, &c.s);
            let noise = held_point.noise();
            // the trolley's rate as drawn, not zero: accelerations_held must ignore it
            let mut q_dd = [f64::NAN; 3];
            c.p.accelerations_held(
                c.q.as_slice(),
                c.q_d.as_slice(),
                &slots3(&c.s),
                &[c.u.f_y],
                &[true, false, false],
                &mut q_dd,
            )
            .expect("regular state");
            prop_assert_eq!(q_dd[0], 0.0);
            let want =
                crane_held::accelerations(&hp, &q2, &qd2, &held_s(&c.s)).expect("regular state");
            let mut units = 0.0f64;
            for i in 0..2 {
                units = units.max((q_dd[i + 1] - want[i]).abs() / (f64::EPSILON * noise[i]));
            }
            prop_assert!(units <= 1e3, "accelerations differ by {units} eps N");
            worst_a.set(worst_a.get().max(units));

            // the trolley's rate given as zero: see held_linearization_ignores_the_held_rate
            let still = [0.0, c.q_d[1], c.q_d[2]];
            let held =
                c.p.linearization(
                    c.q.as_slice(),
                    &still,
                    &slots3(&c.s),
                    &[c.u.f_y],
                    &[true, false, false],
                )
                .expect("regular state");
            let lin =
                crane_held::linearization(&hp, &q2, &qd2, &held_s(&c.s)).expect("regular state");
            prop_assert_eq!(&held.coordinates, &vec![1, 2]);
            prop_assert_eq!(&lin.coordinates, &vec![0, 1]);
            // f_y does no work on a held trolley: B is zero, exactly
            prop_assert!(held.b.iter().all(|&v| v == 0.0), "B {:?}", held.b);
            let model = held_point.model();
            let mut worst = 0.0f64;
            let entry = |i: usize, v: Var| -> (f64, f64) {
                let k = 2;
                let mine = column(
                    &held,
                    k,
                    match v {
                        Var::Q(j) => Var::Q(j + 1),
                        Var::Qd(j) => Var::Qd(j + 1),
                        other => other,
                    },
                    &[1, 2],
                )[i];
                let theirs = column(&lin, k, v, &[0, 1])[i];
                (mine, theirs)
            };
            let mut all: Vec<Var> = vec![Var::Q(0), Var::Q(1), Var::Qd(0), Var::Qd(1)];
            all.extend((0..9).map(Var::S));
            for v in all {
                let h = step(model.as_ref(), v);
                for i in 0..2 {
                    let (mine, theirs) = entry(i, v);
                    let ratio = (mine - theirs).abs()
                        / (TOLERANCE * (noise[i] / h + theirs.abs()) + f64::MIN_POSITIVE);
                    prop_assert!(
                        ratio <= 1e-2,
                        "{v:?} row {i}: held crane {mine}, crane_held {theirs}"
                    );
                    worst = worst.max(ratio);
                }
            }
            for i in 0..2 {
                prop_assert!((held.q_dd[i] - lin.q_dd[i]).abs() <= 1e3 * f64::EPSILON * noise[i]);
            }
            worst_j.set(worst_j.get().max(worst));
            Ok(worst)
        },
    );
    println!(
        "crane, y held vs crane_held: accelerations within {:.1} eps N, linearization within {:.2e} of the FD tolerance",
        worst_a.get(),
        worst_j.get()
    );
}

// ---------------------------------------------------------------------------------------
// The Model trait: lookup, parameters, typed errors over slices.

/// The default models of the crate, by name, with a regular state for each.
fn defaults() -> Vec<(Box<dyn Model>, Point)> {
    let c = Case {
        p: crane::Params::default(),
        q: Vector3::new(0.5, 0.3, -0.2),
        q_d: Vector3::new(0.1, -0.2, 0.3),
        q_dd: Vector3::zeros(),
        s: ShipMotion {
            z: 0.2,
            z_d: 0.1,
            phi: 0.05,
            phi_d: -0.02,
            psi: -0.03,
            psi_dd: 0.01,
            ..ShipMotion::default()
        },
        u: crane::Inputs { f_y: 1e3 },
    };
    let hp = crane_held::Params {
        y: 0.5,
        ..Default::default()
    };
    let c6 = Case6 {
        p: crane6::Params {
            b: 1e4,
            ..Default::default()
        },
        q: c.q,
        q_d: c.q_d,
        q_dd: c.q_dd,
        s: crane6::Prescribed {
            x_s_d: 0.3,
            chi: 0.4,
            chi_d: 0.05,
            l: 8.0,
            l_d: -0.5,
            ..Default::default()
        },
        u: crane6::Inputs { f_y: 1e3 },
    };
    let cg = CaseGantry {
        p: crane_gantry::Params {
            b: 1e4,
            ..Default::default()
        },
        q: Vector4::new(5.0, c.q[0], c.q[1], c.q[2]),
        q_d: Vector4::new(0.2, c.q_d[0], c.q_d[1], c.q_d[2]),
        q_dd: Vector4::zeros(),
        s: as_gantry(&c6.s),
        u: crane_gantry::Inputs {
            f_x: -2e3,
            f_y: 1e3,
        },
    };
    vec![
        (harbor_eom::model("crane").expect("crane"), Point::crane(&c)),
        (
            harbor_eom::model("crane_held").expect("crane_held"),
            Point::held(hp, Vector2::new(0.3, -0.2), Vector2::new(-0.2, 0.3), &c.s),
        ),
        (
            harbor_eom::model("crane6").expect("crane6"),
            Point::six(&c6),
        ),
        (
            harbor_eom::model("crane_gantry").expect("crane_gantry"),
            Point::gantry(&cg),
        ),
    ]
}

#[test]
fn every_model_is_found_by_name() {
    assert_eq!(
        harbor_eom::MODELS,
        ["crane", "crane_held", "crane6", "crane_gantry"]
    );
    for name in harbor_eom::MODELS {
        let mut m = harbor_eom::model(name).unwrap_or_else(|| panic!("{name} not found"));
        assert_eq!(m.name(), name);
        // the boxed model has the defaults of the typed one
        let defaults: Vec<(&str, f64)> = m
            .parameters()
            .iter()
            .map(|p| (p.name, m.parameter(p.name).expect("own parameter")))
            .collect();
        match name {
            "crane" => assert_eq!(defaults[0], ("m_t", crane::Params::default().m_t)),
            "crane_held" => assert_eq!(defaults.last().copied(), Some(("y", 0.0))),
            _ => assert_eq!(defaults.last().copied(), Some(("b", 0.0))),
        }
        for q in m.parameters() {
            m.set_parameter(q.name, 1.25).expect("known parameter");
            assert_eq!(m.parameter(q.name), Some(1.25));
        }
        assert_eq!(m.parameter("no_such"), None);
        assert!(
            matches!(m.set_parameter("no_such", 1.0), Err(EomError::UnknownParameter { model, name: n }) if model == name && n == "no_such")
        );
    }
    assert!(harbor_eom::model("crane7").is_none());
    assert!(harbor_eom::model("").is_none());
    let names: Vec<&str> = defaults().iter().map(|(m, _)| m.name()).collect();
    assert_eq!(names[..], harbor_eom::MODELS[..]);
    for name in harbor_eom::MODELS {
        assert_eq!(harbor_eom::model(name).map(|m| m.name()), Some(name));
    }
}

/// Every method of the trait called with the slices of `p`, some replaced; `Ok(())` or the
/// error, never a panic (a panic is caught and reported by `what`).
fn call_all(
    model: &dyn Model,
    p: &Point,
    edit: &dyn Fn(&str, &mut Vec<f64>),
) -> Vec<(&'static str, Result<(), EomError>)> {
    let n = model.coordinates().len();
    let slice = |what: &str, v: &[f64]| {
        let mut v = v.to_vec();
        edit(what, &mut v);
        v
    };
    let (q, q_d, s, u) = (
        slice("q", &p.q),
        slice("q_d", &p.q_d),
        slice("s", &p.s),
        slice("u", &p.u),
    );
    let (mut m, mut c, mut f, mut q_dd) = (
        slice("m", &vec![0.0; n * n]),
        slice("c", &vec![0.0; n]),
        slice("f", &vec![0.0; n]),
        slice("q_dd", &vec![0.0; n]),
    );
    let held_f: Vec<f64> = slice("held", &vec![0.0; n]);
    let held: Vec<bool> = held_f.iter().enumerate().map(|(i, _)| i == 0).collect();
    let mut out = Vec::new();
    let mut call = |what: &'static str, f: &mut dyn FnMut() -> Result<(), EomError>| {
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f))
            .unwrap_or_else(|_| panic!("{}::{what} panicked", model.name()));
        out.push((what, r));
    };
    call("mass_matrix_and_bias", &mut || {
        model.mass_matrix_and_bias(&q, &q_d, &s, &mut m, &mut c)
    });
    call("generalized_forces", &mut || {
        model.generalized_forces(&q, &q_d, &s, &u, &mut f)
    });
    call("accelerations", &mut || {
        model.accelerations(&q, &q_d, &s, &u, &mut q_dd)
    });
    call("energies", &mut || model.energies(&q, &q_d, &s).map(|_| ()));
    call("dissipation", &mut || {
        model.dissipation(&q, &q_d, &s).map(|_| ())
    });
    call("jacobians", &mut || {
        model.jacobians(&q, &q_d, &s, &u).map(|_| ())
    });
    call("linearization", &mut || {
        model.linearization(&q, &q_d, &s, &u, &held).map(|_| ())
    });
    call("accelerations_held", &mut || {
        model.accelerations_held(&q, &q_d, &s, &u, &held, &mut q_dd)
    });
    out
}

/// Which slices each method takes.
fn takes(method: &str, what: &str) -> bool {
    match what {
        "q" | "q_d" | "s" => true,
        "u" => !matches!(method, "mass_matrix_and_bias" | "energies" | "dissipation"),
        "m" | "c" => method == "mass_matrix_and_bias",
        "f" => method == "generalized_forces",
        "q_dd" => matches!(method, "accelerations" | "accelerations_held"),
        "held" => matches!(method, "linearization" | "accelerations_held"),
        _ => false,
    }
}

#[test]
fn slices_of_the_wrong_length_are_dimension_errors() {
    let mut checked = 0;
    for (model, p) in defaults() {
        let model = model.as_ref();
        for (_, r) in call_all(model, &p, &|_, _| {}) {
            assert!(r.is_ok(), "{}: {r:?}", model.name());
        }
        for what in ["q", "q_d", "s", "u", "m", "c", "f", "q_dd", "held"] {
            for delta in [-1i64, 1, 7] {
                let edit = |w: &str, v: &mut Vec<f64>| {
                    if w == what {
                        let len = (v.len() as i64 + delta).max(0) as usize;
                        v.resize(len, 0.1);
                    }
                };
                let expected = match what {
                    "q" | "q_d" | "c" | "f" | "q_dd" | "held" => p.q.len(),
                    "s" => p.s.len(),
                    "u" => p.u.len(),
                    _ => p.q.len() * p.q.len(),
                };
                let got_len = (expected as i64 + delta).max(0) as usize;
                if got_len == expected {
                    continue;
                }
                for (method, r) in call_all(model, &p, &edit) {
                    if !takes(method, what) {
                        assert!(
                            r.is_ok(),
                            "{}::{method} does not take {what}: {r:?}",
                            model.name()
                        );
                        continue;
                    }
                    let ok = matches!(&r, Err(EomError::Dimension { model: m, what: w, expected: e, got: g })
                        if *m == model.name() && *w == what && *e == expected && *g == got_len);
                    assert!(
                        ok,
                        "{}::{method} with {what} of length {got_len}: {r:?}",
                        model.name()
                    );
                    checked += 1;
                }
            }
        }
    }
    println!("{checked} calls with a slice of the wrong length: each a Dimension error naming it");
}

#[test]
fn non_finite_slots_are_typed_errors() {
    let mut checked = 0;
    for (model, p) in defaults() {
        let model = model.as_ref();
        let mut slots: Vec<(&str, usize, String)> = Vec::new();
        for (i, c) in model.coordinates().iter().enumerate() {
            slots.push(("q", i, c.name.to_string()));
            slots.push(("q_d", i, format!("{}_d", c.name)));
        }
        for (k, s) in model.prescribed().iter().enumerate() {
            for (d, suffix) in ["", "_d", "_dd"].iter().enumerate() {
                slots.push(("s", 3 * k + d, format!("{}{suffix}", s.name)));
            }
        }
        for (j, u) in model.inputs().iter().enumerate() {
            slots.push(("u", j, u.name.to_string()));
        }
        for (what, index, name) in &slots {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let edit = |w: &str, v: &mut Vec<f64>| {
                    if w == *what {
                        v[*index] = bad;
                    }
                };
                for (method, r) in call_all(model, &p, &edit) {
                    if !takes(method, what) {
                        continue;
                    }
                    // accelerations_held and the held linearization do not read the rate of
                    // a held coordinate ("whatever q_d says for them"), NaN included: see
                    // held_linearization_ignores_the_held_rate
                    if (method == "accelerations_held" || method == "linearization")
                        && *what == "q_d"
                        && *index == 0
                    {
                        assert!(
                            r.is_ok(),
                            "{}::{method} with {name} = {bad}: {r:?}",
                            model.name()
                        );
                        continue;
                    }
                    let ok = matches!(&r, Err(EomError::NonFinite { name: n, value }) if n == name && (value == &bad || value.is_nan() && bad.is_nan()));
                    assert!(ok, "{}::{method} with {name} = {bad}: {r:?}", model.name());
                    checked += 1;
                }
            }
        }
        // parameters
        for q in model.parameters() {
            let mut m = harbor_eom::model(model.name()).expect("model");
            m.set_parameter(q.name, f64::NAN).expect("known");
            for (method, r) in call_all(m.as_ref(), &p, &|_, _| {}) {
                let ok = matches!(&r, Err(EomError::NonFinite { name: n, .. }) if *n == q.name);
                assert!(
                    ok,
                    "{}::{method} with {} = NaN: {r:?}",
                    model.name(),
                    q.name
                );
                checked += 1;
            }
        }
    }
    println!("{checked} calls with a non-finite input: each a NonFinite error naming it");
}

/// `Model::linearization` with `held` keeps the held coordinates still, as
/// `accelerations_held` does (q_i' = q_i'' = 0 "whatever q_d says for them"): its result must
/// not depend on the rate given for a held coordinate.
///
/// It does: the default method evaluates `jacobians` at the `q_d` given, the held
/// coordinate's rate included, and `linearize` only drops that coordinate's rows and
/// columns. For `crane` with the trolley held and `y' != 0` the rows of theta and delta keep
/// the terms of `c` with `y'` (`2 m_p l y' (phi' ...)`, Coriolis terms of the trolley's motion
/// in the moving ship), so `A`, `E` and `q''` are those of a trolley moving at `y'` while held
/// still, and differ from `accelerations_held` and from `crane_held`. Example: Table 1's
/// crane at q = (0, 0.2, 0.1) with the ship rolling (phi = 0.1, phi' = 0.2) and the trolley
/// held, given y' = 1 m/s: the linearization's q'' = (-0.24240, -0.12491) against
/// `accelerations_held`'s (-0.23746, -0.11984), and E1[delta''][phi'] = 0.0253 against 0.0507
/// at y' = 0.
/// (The emitted runtime zeroes the held rates before `jacobians`, as `accelerations_held`
/// does; this test found that it did not.)
#[test]
fn held_linearization_ignores_the_held_rate() {
    run("held rate ignored", 300, case(), |c| {
        let held = [true, false, false];
        let s = slots3(&c.s);
        let moving =
            c.p.linearization(c.q.as_slice(), c.q_d.as_slice(), &s, &[c.u.f_y], &held)
                .expect("regular");
        let still = [0.0, c.q_d[1], c.q_d[2]];
        let kept =
            c.p.linearization(c.q.as_slice(), &still, &s, &[c.u.f_y], &held)
                .expect("regular");
        let mut q_dd = [0.0; 3];
        c.p.accelerations_held(
            c.q.as_slice(),
            c.q_d.as_slice(),
            &s,
            &[c.u.f_y],
            &held,
            &mut q_dd,
        )
        .expect("regular");
        let scale =
            1e-12 * (1.0 + kept.a.amax() + kept.e.iter().map(|e| e.amax()).fold(0.0, f64::max));
        prop_assert!(
            (&moving.a - &kept.a).amax() <= scale,
            "A depends on the held rate y' = {}",
            c.q_d[0]
        );
        for d in 0..3 {
            prop_assert!(
                (&moving.e[d] - &kept.e[d]).amax() <= scale,
                "E{d} depends on the held rate"
            );
        }
        for i in 0..2 {
            prop_assert!(
                (moving.q_dd[i] - q_dd[i + 1]).abs() <= 1e-12 * (1.0 + q_dd[i + 1].abs()),
                "q'' differs from accelerations_held"
            );
        }
        Ok(0.0)
    });
}

// ---------------------------------------------------------------------------------------
// Overflow is reported as overflow.

/// `q' = 1e200` (every rate) squares to infinity in `c`: `accelerations`
/// must say `Overflow`, not `SingularMassMatrix` (M is regular there) and not NaN; the same
/// through the trait, for `accelerations_held` and for `linearization`.
#[test]
fn huge_rates_are_overflow() {
    let overflow = |r: &Result<(), EomError>, model: &str| matches!(r, Err(EomError::Overflow { model: m, .. }) if *m == model);
    let mut checked = 0;
    for (model, p) in defaults() {
        let model = model.as_ref();
        let n = p.q.len();
        // one rate at a time: whether it overflows depends on whether its square appears
        // in c (the trolley runs on a straight boom, so y' enters c only times the ship's
        // rates; the held pendulum's theta row has delta'^2 but not theta'^2): either
        // finite accelerations or Overflow, never another error, never NaN
        for i in 0..n {
            let mut q = p.clone();
            q.q_d[i] = 1e200;
            let mut q_dd = vec![0.0; n];
            let r = model.accelerations(&q.q, &q.q_d, &q.s, &q.u, &mut q_dd);
            let fine = r.is_ok() && q_dd.iter().all(|v| v.is_finite());
            assert!(
                fine || overflow(&r, model.name()),
                "{}: q'[{i}] = 1e200: {r:?} {q_dd:?}",
                model.name()
            );
            println!(
                "{}: {}' = 1e200 alone: {}",
                model.name(),
                model.coordinates()[i].name,
                if fine { "finite" } else { "Overflow" }
            );
        }
        // every rate 1e200: the squares overflow
        let patterns: Vec<Vec<usize>> = vec![(0..n).collect()];
        for rates in patterns {
            let mut q = p.clone();
            for &i in &rates {
                q.q_d[i] = 1e200;
            }
            // typed
            let typed: Result<(), EomError> = match &q.kind {
                Kind::Crane(c) => crane::accelerations(
                    c,
                    &v3(&q.q),
                    &v3(&q.q_d),
                    &ship_of(&q.s),
                    &crane::Inputs { f_y: q.u[0] },
                )
                .map(|_| ()),
                Kind::Held(c) => {
                    crane_held::accelerations(c, &v2(&q.q), &v2(&q.q_d), &held_s(&ship_of(&q.s)))
                        .map(|_| ())
                }
                Kind::Six(c) => crane6::accelerations(
                    c,
                    &v3(&q.q),
                    &v3(&q.q_d),
                    &prescribed_of(&q.s),
                    &crane6::Inputs { f_y: q.u[0] },
                )
                .map(|_| ()),
                Kind::Gantry(c) => crane_gantry::accelerations(
                    c,
                    &Vector4::from_column_slice(&q.q),
                    &Vector4::from_column_slice(&q.q_d),
                    &as_gantry(&prescribed_of(&q.s)),
                    &crane_gantry::Inputs {
                        f_x: q.u[0],
                        f_y: q.u[1],
                    },
                )
                .map(|_| ()),
            };
            assert!(
                overflow(&typed, model.name()),
                "{}: q' = 1e200 at {rates:?}: {typed:?}",
                model.name()
            );
            let typed_lin: Result<(), EomError> = match &q.kind {
                Kind::Crane(c) => crane::linearization(
                    c,
                    &v3(&q.q),
                    &v3(&q.q_d),
                    &ship_of(&q.s),
                    &crane::Inputs { f_y: q.u[0] },
                )
                .map(|_| ()),
                Kind::Held(c) => {
                    crane_held::linearization(c, &v2(&q.q), &v2(&q.q_d), &held_s(&ship_of(&q.s)))
                        .map(|_| ())
                }
                Kind::Six(c) => crane6::linearization(
                    c,
                    &v3(&q.q),
                    &v3(&q.q_d),
                    &prescribed_of(&q.s),
                    &crane6::Inputs { f_y: q.u[0] },
                )
                .map(|_| ()),
                Kind::Gantry(c) => crane_gantry::linearization(
                    c,
                    &Vector4::from_column_slice(&q.q),
                    &Vector4::from_column_slice(&q.q_d),
                    &as_gantry(&prescribed_of(&q.s)),
                    &crane_gantry::Inputs {
                        f_x: q.u[0],
                        f_y: q.u[1],
                    },
                )
                .map(|_| ()),
            };
            assert!(
                overflow(&typed_lin, model.name()),
                "{}: linearization, q' = 1e200 at {rates:?}: {typed_lin:?}",
                model.name()
            );
            // through the trait
            let mut q_dd = vec![0.0; n];
            let r = model.accelerations(&q.q, &q.q_d, &q.s, &q.u, &mut q_dd);
            assert!(
                overflow(&r, model.name()),
                "{}: trait, q' = 1e200 at {rates:?}: {r:?}",
                model.name()
            );
            let none = vec![false; n];
            let r = model
                .linearization(&q.q, &q.q_d, &q.s, &q.u, &none)
                .map(|_| ());
            assert!(
                overflow(&r, model.name()),
                "{}: trait linearization at {rates:?}: {r:?}",
                model.name()
            );
            checked += 4;
        }
        // a held coordinate's huge rate is ignored; a moving one's is not
        let mut q = p.clone();
        q.q_d[n - 1] = 1e200;
        let mut held = vec![false; n];
        held[0] = true;
        let mut q_dd = vec![0.0; n];
        let r = model.accelerations_held(&q.q, &q.q_d, &q.s, &q.u, &held, &mut q_dd);
        assert!(
            overflow(&r, model.name()),
            "{}: accelerations_held: {r:?}",
            model.name()
        );
        // a huge prescribed rate overflows too (phi' for every model)
        let mut q = p.clone();
        let phi = model
            .prescribed()
            .iter()
            .position(|s| s.name == "phi")
            .expect("roll");
        q.s[3 * phi + 1] = 1e200;
        let r = model.accelerations(&q.q, &q.q_d, &q.s, &q.u, &mut q_dd);
        assert!(
            overflow(&r, model.name()),
            "{}: phi' = 1e200: {r:?}",
            model.name()
        );
        checked += 2;
    }
    println!("{checked} evaluations with rates of 1e200: each an Overflow error");
}
