//! The generated equations against the independent oracle, and the contract's algebraic
//! properties: decomposition of `c`, the solve, the mass matrix, the typed errors, and the
//! power of the comparison to detect wrong terms.

mod support;

use crane::Prescribed as ShipMotion;
use harbor_eom::{EomError, crane, crane_held};
use harbor_tests::Crane;
use nalgebra::{DVector, Matrix3, Vector2, Vector3};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use std::cell::Cell;
use support::*;

/// Runs `check` on `cases` random free-trolley cases and returns the largest value it
/// reported (its error ratio).
fn sweep(cases: u32, check: impl Fn(&Case) -> Result<f64, TestCaseError>) -> f64 {
    let worst = Cell::new(0.0f64);
    let mut runner = TestRunner::new(Config::with_cases(cases));
    let result = runner.run(&case(), |c| {
        let r = check(&c)?;
        worst.set(worst.get().max(r));
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    worst.get()
}

#[test]
fn residual_matches_oracle() {
    let worst = sweep(1000, |c| {
        let (r, tol) = c.oracle_residual(&oracle(&c.p));
        let ratio = error_ratio(&dv3(&c.generated_residual()), &r, &tol);
        prop_assert!(
            ratio <= 1.0,
            "M q'' + c - f = {:?}, oracle {:?}, tolerance {:?}",
            c.generated_residual(),
            r,
            tol
        );
        Ok(ratio)
    });
    println!("free trolley: worst |generated - oracle| / tolerance over 1000 cases = {worst:.3e}");
}

#[test]
fn held_residual_matches_oracle() {
    let worst = Cell::new(0.0f64);
    let mut runner = TestRunner::new(Config::with_cases(500));
    let strategy = (held_params(), state2(), ship());
    runner
        .run(&strategy, |(p, (q, qd, qdd), s)| {
            let gen_r = crane_held::mass_matrix(&p, &q, &held_s(&s)) * qdd
                + crane_held::bias(&p, &q, &qd, &held_s(&s));
            let o = held_oracle(&p);
            let (q, qd, qdd) = (dv2(&q), dv2(&qd), dv2(&qdd));
            let ss = ship_state(&s);
            let r = o.euler_lagrange(&q, &qd, &qdd, &ss);
            let tol = o.residual_tolerance(&q, &qd, &qdd, &ss, &DVector::zeros(2));
            let ratio = error_ratio(&dv2(&gen_r), &r, &tol);
            prop_assert!(
                ratio <= 1.0,
                "generated {gen_r:?}, oracle {r:?}, tolerance {tol:?}"
            );
            worst.set(worst.get().max(ratio));
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{e}"));
    println!(
        "held trolley: worst |generated - oracle| / tolerance over 500 cases = {:.3e}",
        worst.get()
    );
}

#[test]
fn parts_of_c_match_oracle() {
    // gravity = c at q' = 0, ship still; coriolis = the rest at ship still; excitation =
    // what the ship's rates add.
    sweep(300, |c| {
        let o = oracle(&c.p);
        let (q, qd) = (dv3(&c.q), dv3(&c.q_d));
        let zero = DVector::zeros(3);
        let (s, s0) = (ship_state(&c.s), ship_state(&still(&c.s)));
        let at_rest = o.bias(&q, &zero, &s0);
        let still_ship = o.bias(&q, &qd, &s0);
        let moving = o.bias(&q, &qd, &s);
        let tol = o.residual_tolerance(&q, &qd, &zero, &s, &zero)
            + o.residual_tolerance(&q, &qd, &zero, &s0, &zero);
        let parts = [
            ("gravity", crane::gravity(&c.p, &c.q, &c.s), at_rest.clone()),
            (
                "coriolis",
                crane::coriolis(&c.p, &c.q, &c.q_d, &c.s),
                &still_ship - &at_rest,
            ),
            (
                "excitation",
                crane::excitation(&c.p, &c.q, &c.q_d, &c.s),
                &moving - &still_ship,
            ),
        ];
        let mut worst = 0.0f64;
        for (name, generated, want) in parts {
            let ratio = error_ratio(&dv3(&generated), &want, &tol);
            prop_assert!(
                ratio <= 1.0,
                "{name}: generated {generated:?}, oracle {want:?}"
            );
            worst = worst.max(ratio);
        }
        Ok(worst)
    });
}

/// `|a - b| / (eps (|a| + |b| + |parts|))`, row by row: how many units of round-off of the
/// operands two evaluations of the same polynomial differ by.
fn rounding_units(a: &Vector3<f64>, b: &Vector3<f64>, parts: &[Vector3<f64>]) -> f64 {
    (0..3)
        .map(|i| {
            let scale = a[i].abs() + b[i].abs() + parts.iter().map(|p| p[i].abs()).sum::<f64>();
            if a[i] == b[i] {
                0.0
            } else {
                (a[i] - b[i]).abs() / (f64::EPSILON * scale)
            }
        })
        .fold(0.0, f64::max)
}

/// The generated code evaluates `bias` and its three parts as separately factored
/// polynomials, so they agree to round-off, not bit for bit. Round-off of a factored
/// polynomial of a few dozen terms is bounded by (number of operations) * eps * (sum of the
/// absolute values of its terms); those term sums are not visible from outside, so the bound
/// is taken relative to the values themselves. Measured worst over 40 runs of 1000 cases:
/// 8.5 eps (sum of parts), 1.0 eps (gravity). The check allows 256 eps (6e-14 relative): a
/// heavy tail of cancellation must not make it flaky, and it stays four orders of magnitude
/// below the smallest term the oracle comparison resolves.
const ROUNDING_UNITS: f64 = 256.0;

#[test]
fn bias_is_the_sum_of_its_parts() {
    let worst = sweep(1000, |c| {
        let (p, q, qd, s) = (&c.p, &c.q, &c.q_d, &c.s);
        let parts = [
            crane::coriolis(p, q, qd, s),
            crane::gravity(p, q, s),
            crane::excitation(p, q, qd, s),
        ];
        let units = rounding_units(
            &crane::bias(p, q, qd, s),
            &(parts[0] + parts[1] + parts[2]),
            &parts,
        );
        prop_assert!(
            units <= ROUNDING_UNITS,
            "bias and the sum of its parts differ by {} eps",
            units
        );
        Ok(units)
    });
    println!("bias vs coriolis + gravity + excitation: worst {worst:.1} eps");
}

#[test]
fn gravity_is_c_at_rest_on_a_still_ship() {
    let worst = sweep(1000, |c| {
        let s = still(&c.s);
        let g = crane::gravity(&c.p, &c.q, &s);
        let b = crane::bias(&c.p, &c.q, &Vector3::zeros(), &s);
        let units = rounding_units(&g, &b, &[]);
        prop_assert!(
            units <= ROUNDING_UNITS,
            "gravity {g:?} vs bias at rest {b:?}"
        );
        // and gravity does not see the ship's rates
        prop_assert_eq!(crane::gravity(&c.p, &c.q, &c.s), g);
        Ok(units)
    });
    println!("gravity vs bias at rest: worst {worst:.1} eps");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn excitation_vanishes_on_a_still_ship(c in case()) {
        let s = still(&c.s);
        prop_assert_eq!(crane::excitation(&c.p, &c.q, &c.q_d, &s), Vector3::zeros());
        let s = ShipMotion { z: c.s.z, phi: c.s.phi, psi: c.s.psi, ..ShipMotion::default() };
        let hp = held(&c.p, c.q[0]);
        let (q2, qd2) = (Vector2::new(c.q[1], c.q[2]), Vector2::new(c.q_d[1], c.q_d[2]));
        prop_assert_eq!(crane_held::excitation(&hp, &q2, &qd2, &held_s(&s)), Vector2::zeros());
    }

    #[test]
    fn coriolis_is_quadratic_in_the_rates(c in case(), k in -3.0..3.0f64) {
        let a = crane::coriolis(&c.p, &c.q, &(c.q_d * k), &c.s);
        let b = crane::coriolis(&c.p, &c.q, &c.q_d, &c.s) * (k * k);
        prop_assert!((a - b).amax() <= 1e-12 * (b.amax() + a.amax()) + f64::MIN_POSITIVE);
    }

    #[test]
    fn accelerations_solve_the_equations(c in case()) {
        let (p, q, qd, s) = (&c.p, &c.q, &c.q_d, &c.s);
        let a = crane::accelerations(p, q, qd, s, &c.u).expect("regular state");
        let m = crane::mass_matrix(p, q, s);
        let rhs = crane::generalized_forces(&c.u) - crane::bias(p, q, qd, s);
        // backward error of a stable 3x3 solve: a few eps of |M| |a| + |rhs|
        let scale = m.abs() * a.abs() + rhs.abs();
        for i in 0..3 {
            prop_assert!((m * a - rhs)[i].abs() <= 1e-13 * scale[i], "row {}", i);
        }
        // and the oracle agrees these accelerations satisfy Lagrange's equations
        let solved = Case { q_dd: a, ..c.clone() };
        let (r, tol) = solved.oracle_residual(&oracle(p));
        prop_assert!(error_ratio(&r, &DVector::zeros(3), &tol) <= 1.0, "oracle residual {r:?}");
    }

    #[test]
    fn held_accelerations_solve_the_equations(
        p in held_params(), (q, qd, _) in state2(), s in ship()
    ) {
        let a = crane_held::accelerations(&p, &q, &qd, &held_s(&s)).expect("regular state");
        let m = crane_held::mass_matrix(&p, &q, &held_s(&s));
        let rhs = -crane_held::bias(&p, &q, &qd, &held_s(&s));
        let scale = m.abs() * a.abs() + rhs.abs();
        for i in 0..2 {
            prop_assert!((m * a - rhs)[i].abs() <= 1e-13 * scale[i], "row {}", i);
        }
    }

    #[test]
    fn held_model_is_the_free_model_with_the_trolley_stopped(c in case()) {
        // rows theta and delta of the free model at y' = y'' = 0 are the held model's
        let hp = held(&c.p, c.q[0]);
        let qd = Vector3::new(0.0, c.q_d[1], c.q_d[2]);
        let qdd = Vector3::new(0.0, c.q_dd[1], c.q_dd[2]);
        let free = crane::mass_matrix(&c.p, &c.q, &c.s) * qdd + crane::bias(&c.p, &c.q, &qd, &c.s);
        let (q2, qd2, qdd2) = (
            Vector2::new(c.q[1], c.q[2]),
            Vector2::new(c.q_d[1], c.q_d[2]),
            Vector2::new(c.q_dd[1], c.q_dd[2]),
        );
        let h = crane_held::mass_matrix(&hp, &q2, &held_s(&c.s)) * qdd2 + crane_held::bias(&hp, &q2, &qd2, &held_s(&c.s));
        for i in 0..2 {
            prop_assert!((free[i + 1] - h[i]).abs() <= 1e-12 * (free[i + 1].abs() + h[i].abs()) + 1e-9);
        }
    }

    #[test]
    fn energies_match_oracle(c in case()) {
        let o = oracle(&c.p);
        let s = ship_state(&c.s);
        let t = o.kinetic_energy(&dv3(&c.q), &dv3(&c.q_d), &s);
        let u = o.potential_energy(&dv3(&c.q), &s);
        let scale = 1e-12 * (t.abs() + u.abs());
        prop_assert!((crane::kinetic_energy(&c.p, &c.q, &c.q_d, &c.s) - t).abs() <= scale);
        prop_assert!((crane::potential_energy(&c.p, &c.q, &c.s) - u).abs() <= scale);
    }
}

fn held(p: &crane::Params, y: f64) -> crane_held::Params {
    crane_held::Params {
        m_t: p.m_t,
        m_p: p.m_p,
        h: p.h,
        l: p.l,
        x: p.x,
        g: p.g,
        y,
    }
}

/// Whether `m` is symmetric (exactly: the generated code writes each product once) and
/// positive definite (Cholesky succeeds and the smallest eigenvalue is positive).
fn check_spd<const N: usize>(m: &nalgebra::SMatrix<f64, N, N>) -> Result<(), TestCaseError>
where
    nalgebra::Const<N>: nalgebra::DimMin<nalgebra::Const<N>, Output = nalgebra::Const<N>>,
{
    prop_assert_eq!(m, &m.transpose(), "not symmetric");
    prop_assert!(m.cholesky().is_some(), "Cholesky fails: {m:?}");
    let dm = nalgebra::DMatrix::from_column_slice(N, N, m.as_slice());
    let min = dm.symmetric_eigenvalues().min();
    prop_assert!(min > 0.0, "smallest eigenvalue {min}");
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    #[test]
    fn mass_matrix_and_bias_together_are_the_same(c in case()) {
        let (m, b) = crane::mass_matrix_and_bias(&c.p, &c.q, &c.q_d, &c.s);
        let m1 = crane::mass_matrix(&c.p, &c.q, &c.s);
        let b1 = crane::bias(&c.p, &c.q, &c.q_d, &c.s);
        for i in 0..3 {
            prop_assert!(rounding_units(&m.column(i).into_owned(), &m1.column(i).into_owned(), &[]) <= ROUNDING_UNITS);
        }
        prop_assert!(rounding_units(&b, &b1, &[]) <= ROUNDING_UNITS, "{b:?} vs {b1:?}");
        let hp = held(&c.p, c.q[0]);
        let (q2, qd2) = (Vector2::new(c.q[1], c.q[2]), Vector2::new(c.q_d[1], c.q_d[2]));
        let (m, b) = crane_held::mass_matrix_and_bias(&hp, &q2, &qd2, &held_s(&c.s));
        prop_assert_eq!(m, crane_held::mass_matrix(&hp, &q2, &held_s(&c.s)));
        let b1 = crane_held::bias(&hp, &q2, &qd2, &held_s(&c.s));
        prop_assert!((b - b1).amax() <= ROUNDING_UNITS * f64::EPSILON * (b.amax() + b1.amax()), "{b:?} vs {b1:?}");
    }

    #[test]
    fn mass_matrix_is_symmetric_positive_definite_and_the_oracles(c in case()) {
        let m: Matrix3<f64> = crane::mass_matrix(&c.p, &c.q, &c.s);
        check_spd(&m)?;
        let om = oracle(&c.p).mass_matrix(&dv3(&c.q), &ship_state(&c.s));
        let scale = (c.p.m_t + c.p.m_p) * (1.0 + c.p.l * c.p.l);
        for i in 0..3 {
            for j in 0..3 {
                prop_assert!((m[(i, j)] - om[(i, j)]).abs() <= 1e-12 * scale, "M[{},{}]", i, j);
            }
        }
    }

    #[test]
    fn held_mass_matrix_is_symmetric_positive_definite(
        p in held_params(), (q, _, _) in state2(), s in ship()
    ) {
        check_spd(&crane_held::mass_matrix(&p, &q, &held_s(&s)))?;
    }
}

// ---------------------------------------------------------------------------------------
// Typed errors.

/// Every named input of `crane::accelerations`, with a setter.
type Setter = fn(&mut Case, f64);

fn free_inputs() -> Vec<(&'static str, Setter)> {
    vec![
        ("m_t", |c, v| c.p.m_t = v),
        ("m_p", |c, v| c.p.m_p = v),
        ("h", |c, v| c.p.h = v),
        ("l", |c, v| c.p.l = v),
        ("x", |c, v| c.p.x = v),
        ("g", |c, v| c.p.g = v),
        ("y", |c, v| c.q[0] = v),
        ("theta", |c, v| c.q[1] = v),
        ("delta", |c, v| c.q[2] = v),
        ("y_d", |c, v| c.q_d[0] = v),
        ("theta_d", |c, v| c.q_d[1] = v),
        ("delta_d", |c, v| c.q_d[2] = v),
        ("z", |c, v| c.s.z = v),
        ("z_d", |c, v| c.s.z_d = v),
        ("z_dd", |c, v| c.s.z_dd = v),
        ("phi", |c, v| c.s.phi = v),
        ("phi_d", |c, v| c.s.phi_d = v),
        ("phi_dd", |c, v| c.s.phi_dd = v),
        ("psi", |c, v| c.s.psi = v),
        ("psi_d", |c, v| c.s.psi_d = v),
        ("psi_dd", |c, v| c.s.psi_dd = v),
        ("f_y", |c, v| c.u.f_y = v),
    ]
}

fn same_value(a: f64, b: f64) -> bool {
    a == b || (a.is_nan() && b.is_nan())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(50))]

    #[test]
    fn non_finite_inputs_are_typed_errors(c in case()) {
        for (name, set) in free_inputs() {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut b = c.clone();
                set(&mut b, bad);
                let got = crane::accelerations(&b.p, &b.q, &b.q_d, &b.s, &b.u);
                match got {
                    Err(EomError::NonFinite { name: n, value }) => {
                        prop_assert_eq!(n, name);
                        prop_assert!(same_value(value, bad), "{}: value {}", name, value);
                    }
                    other => prop_assert!(false, "{} = {}: got {:?}", name, bad, other),
                }
                if !matches!(name, "y" | "y_d" | "f_y") {
                    // the held model reports the same names for the inputs it has
                    let hp = held(&b.p, b.q[0]);
                    let q2 = Vector2::new(b.q[1], b.q[2]);
                    let qd2 = Vector2::new(b.q_d[1], b.q_d[2]);
                    let got = crane_held::accelerations(&hp, &q2, &qd2, &held_s(&b.s));
                    prop_assert!(
                        matches!(got, Err(EomError::NonFinite { name: n, value }) if n == name && same_value(value, bad)),
                        "held, {} = {}: got {:?}", name, bad, got
                    );
                }
            }
        }
        let mut hp = held(&c.p, c.q[0]);
        hp.y = f64::NAN;
        let q2 = Vector2::new(c.q[1], c.q[2]);
        let got = crane_held::accelerations(&hp, &q2, &q2, &held_s(&c.s));
        prop_assert!(matches!(got, Err(EomError::NonFinite { name: "y", .. })), "held y: {:?}", got);
    }

    #[test]
    fn vertical_rope_is_a_singular_mass_matrix(c in case(), sign in prop::bool::ANY) {
        let theta = if sign { std::f64::consts::FRAC_PI_2 } else { -std::f64::consts::FRAC_PI_2 };
        let q = Vector3::new(c.q[0], theta, c.q[2]);
        let got = crane::accelerations(&c.p, &q, &c.q_d, &c.s, &c.u);
        prop_assert!(matches!(got, Err(EomError::SingularMassMatrix { model: "crane", .. })), "{:?}", got);
        let hp = held(&c.p, c.q[0]);
        let got = crane_held::accelerations(&hp, &Vector2::new(theta, c.q[2]), &Vector2::new(c.q_d[1], c.q_d[2]), &held_s(&c.s));
        prop_assert!(matches!(got, Err(EomError::SingularMassMatrix { model: "crane_held", .. })), "{:?}", got);
    }

    #[test]
    fn never_nan_near_the_vertical(c in case(), k in 0u32..40) {
        // theta walks towards 90 deg in floating point steps: either finite accelerations or
        // the typed error, never a NaN
        let theta = std::f64::consts::FRAC_PI_2 * (1.0 - 2f64.powi(-(k as i32)));
        for th in [theta, -theta] {
            let q = Vector3::new(c.q[0], th, c.q[2]);
            match crane::accelerations(&c.p, &q, &c.q_d, &c.s, &c.u) {
                Ok(a) => prop_assert!(a.iter().all(|v| v.is_finite()), "theta {}: {:?}", th, a),
                Err(e) => prop_assert!(matches!(e, EomError::SingularMassMatrix { .. }), "{:?}", e),
            }
        }
    }
}

#[test]
fn errors_display_their_cause() {
    let e = EomError::NonFinite {
        name: "theta",
        value: f64::NAN,
    };
    assert!(e.to_string().contains("theta"), "{e}");
    let e = EomError::SingularMassMatrix {
        model: "crane",
        condition: crane::SINGULAR,
    };
    assert!(e.to_string().contains("crane"), "{e}");
    let _: &dyn std::error::Error = &e;
}

// ---------------------------------------------------------------------------------------
// The comparison can fail: deliberate corruptions of the generated equations and of the
// oracle are detected.

/// A perturbation of 3 tolerances in one row of `M q'' + c - f` (a term of relative size
/// 3e-9 of the row) is detected in every row of every case: the oracle's own error leaves
/// room for it.
#[test]
fn dropped_term_sized_perturbations_are_detected() {
    sweep(200, |c| {
        let (r, tol) = c.oracle_residual(&oracle(&c.p));
        let generated = dv3(&c.generated_residual());
        for i in 0..3 {
            for sign in [-1.0, 1.0] {
                let mut g = generated.clone();
                g[i] += sign * 3.0 * tol[i];
                prop_assert!(
                    error_ratio(&g, &r, &tol) > 1.0,
                    "row {} perturbation missed",
                    i
                );
            }
        }
        Ok(0.0)
    });
}

/// A corrupted copy of the generated equations: `M q'' + c - f` with one part of one row
/// changed.
type Corruption = (&'static str, fn(&Case) -> Vector3<f64>);

/// The generated parts of `M q'' + c - f`, to be corrupted one at a time.
struct Parts {
    m: Matrix3<f64>,
    coriolis: Vector3<f64>,
    gravity: Vector3<f64>,
    excitation: Vector3<f64>,
    f: Vector3<f64>,
}

fn corruptions() -> Vec<Corruption> {
    fn with(c: &Case, edit: impl Fn(&mut Parts)) -> Vector3<f64> {
        let mut p = Parts {
            m: crane::mass_matrix(&c.p, &c.q, &c.s),
            coriolis: crane::coriolis(&c.p, &c.q, &c.q_d, &c.s),
            gravity: crane::gravity(&c.p, &c.q, &c.s),
            excitation: crane::excitation(&c.p, &c.q, &c.q_d, &c.s),
            f: crane::generalized_forces(&c.u),
        };
        edit(&mut p);
        p.m * c.q_dd + p.coriolis + p.gravity + p.excitation - p.f
    }
    vec![
        ("M[0][1] sign flipped", |c| {
            with(c, |p| p.m[(0, 1)] = -p.m[(0, 1)])
        }),
        ("M[1][2] = 0 replaced by M[0][2]", |c| {
            with(c, |p| p.m[(1, 2)] = p.m[(0, 2)])
        }),
        ("M[2][2] dropped", |c| with(c, |p| p.m[(2, 2)] = 0.0)),
        ("coriolis row 0 sign flipped", |c| {
            with(c, |p| p.coriolis[0] = -p.coriolis[0])
        }),
        ("coriolis row 1 dropped", |c| {
            with(c, |p| p.coriolis[1] = 0.0)
        }),
        ("coriolis row 2 halved", |c| {
            with(c, |p| p.coriolis[2] *= 0.5)
        }),
        ("gravity row 1 sign flipped", |c| {
            with(c, |p| p.gravity[1] = -p.gravity[1])
        }),
        ("ship excitation row 0 dropped", |c| {
            with(c, |p| p.excitation[0] = 0.0)
        }),
        ("ship excitation row 1 sign flipped", |c| {
            with(c, |p| p.excitation[1] = -p.excitation[1])
        }),
        ("ship excitation row 2 dropped", |c| {
            with(c, |p| p.excitation[2] = 0.0)
        }),
        ("force sign flipped", |c| with(c, |p| p.f = -p.f)),
        // single terms of the generated c (as its doc comment lists them)
        ("term m_p z_dd sin(phi) cos(psi) of row 0 flipped", |c| {
            let t = c.p.m_p * c.s.z_dd * c.s.phi.sin() * c.s.psi.cos();
            with(c, |p| p.excitation[0] -= 2.0 * t)
        }),
        (
            "term 2 l m_p y_d phi_d sin(phi) cos(theta) of row 1 dropped",
            |c| {
                let t = 2.0 * c.p.l * c.p.m_p * c.q_d[0] * c.s.phi_d * c.s.phi.sin() * c.q[1].cos();
                with(c, |p| p.excitation[1] += t)
            },
        ),
        (
            "term l m_p x psi_dd sin(psi) cos(delta) cos(theta) of row 2 flipped",
            |c| {
                let (p_, q) = (&c.p, &c.q);
                let t = p_.l * p_.m_p * p_.x * c.s.psi_dd * c.s.psi.sin() * q[2].cos() * q[1].cos();
                with(c, |p| p.excitation[2] -= 2.0 * t)
            },
        ),
    ]
}

/// Tallies of a detection experiment: a change whose size exceeds `SIGNIFICANT` tolerances in
/// some row must be detected, always; smaller ones (where the changed term happens to
/// vanish in the random state) may not be, and must be rare.
const SIGNIFICANT: f64 = 3.0;

#[derive(Default)]
struct Tally {
    detected: Cell<u32>,
    negligible: Cell<u32>,
}

impl Tally {
    fn record(&self, change: f64, detected: bool) -> Result<(), TestCaseError> {
        if detected {
            self.detected.set(self.detected.get() + 1);
        } else {
            prop_assert!(
                change <= SIGNIFICANT,
                "a change of {change:.1} tolerances went undetected"
            );
            self.negligible.set(self.negligible.get() + 1);
        }
        Ok(())
    }

    fn report(&self, name: &str, cases: u32) {
        println!(
            "{name}: detected in {} of {cases} cases ({} where the change is below {SIGNIFICANT} tolerances)",
            self.detected.get(),
            self.negligible.get()
        );
        assert!(
            self.negligible.get() <= cases / 50,
            "{name}: too often negligible"
        );
    }
}

#[test]
fn corruptions_of_the_generated_equations_are_detected() {
    let list = corruptions();
    let tallies: Vec<Tally> = list.iter().map(|_| Tally::default()).collect();
    let cases = 300;
    sweep(cases, |c| {
        let (r, tol) = c.oracle_residual(&oracle(&c.p));
        let good = dv3(&c.generated_residual());
        for ((name, corrupt), tally) in list.iter().zip(&tallies) {
            let bad = dv3(&corrupt(c));
            let detected = error_ratio(&bad, &r, &tol) > 1.0;
            tally
                .record(error_ratio(&bad, &good, &tol), detected)
                .map_err(|e| TestCaseError::fail(format!("{name}: {e}")))?;
        }
        Ok(0.0)
    });
    for ((name, _), tally) in list.iter().zip(&tallies) {
        tally.report(name, cases);
    }
}

/// The oracle with one parameter off by ten parts in a million disagrees with the generated
/// equations: every parameter reaches the rows it should, with its own value.
#[test]
fn perturbed_oracle_parameters_are_detected() {
    type Edit = (&'static str, fn(&mut Crane));
    let perturb: Vec<Edit> = vec![
        ("m_t", |o| o.m_t *= 1.0 + 1e-5),
        ("m_p", |o| o.links[0].mass *= 1.0 + 1e-5),
        ("l", |o| o.links[0].length *= 1.0 + 1e-5),
        ("h", |o| o.h *= 1.0 + 1e-5),
        ("x", |o| o.x += 1e-5 * (1.0 + o.x.abs())),
        ("g", |o| o.g *= 1.0 + 1e-5),
    ];
    let tallies: Vec<Tally> = perturb.iter().map(|_| Tally::default()).collect();
    let cases = 200;
    sweep(cases, |c| {
        let generated = dv3(&c.generated_residual());
        let (good, _) = c.oracle_residual(&oracle(&c.p));
        for ((name, edit), tally) in perturb.iter().zip(&tallies) {
            let mut o = oracle(&c.p);
            edit(&mut o);
            let (r, tol) = c.oracle_residual(&o);
            let detected = error_ratio(&generated, &r, &tol) > 1.0;
            tally
                .record(error_ratio(&r, &good, &tol), detected)
                .map_err(|e| TestCaseError::fail(format!("oracle {name}: {e}")))?;
        }
        Ok(0.0)
    });
    for ((name, _), tally) in perturb.iter().zip(&tallies) {
        tally.report(&format!("oracle {name} * (1 + 1e-5)"), cases);
    }
}
