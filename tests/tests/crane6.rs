//! crane6 (the ship in six motions, the rope hoisted, the sway damped) against the
//! independent oracle, as `equations.rs` checks the crane: `M q'' + c - f` row by row, the
//! parts of `c`, the solve, the mass matrix, the energies and the dissipation, the reduction
//! to `crane`, the typed errors, and the power of the comparison to detect wrong terms.

mod support;

use harbor_eom::{EomError, crane, crane6};
use harbor_tests::Crane;
use nalgebra::{DVector, Matrix3, Vector3};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use std::cell::Cell;
use support::*;

/// Runs `check` on `cases` random crane6 cases and returns the largest value it reported.
fn sweep(cases: u32, check: impl Fn(&Case6) -> Result<f64, TestCaseError>) -> f64 {
    let worst = Cell::new(0.0f64);
    let mut runner = TestRunner::new(Config::with_cases(cases));
    let result = runner.run(&case6(), |c| {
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
        let (r, tol) = c.oracle_residual(&oracle6(&c.p));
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
    println!("crane6: worst |generated - oracle| / tolerance over 1000 cases = {worst:.3e}");
}

#[test]
fn parts_of_c_match_oracle() {
    // gravity = c at q' = 0, nothing prescribed moving; coriolis = the rest with nothing
    // prescribed moving; excitation = what the ship's and the hoist's rates add
    let worst = sweep(300, |c| {
        let o = oracle6(&c.p);
        let (q, qd) = (dv3(&c.q), dv3(&c.q_d));
        let zero = DVector::zeros(3);
        let (s, s0) = (prescribed6(&c.s), prescribed6(&still6(&c.s)));
        let at_rest = o.bias(&q, &zero, &s0);
        let still_ship = o.bias(&q, &qd, &s0);
        let moving = o.bias(&q, &qd, &s);
        let tol = o.residual_tolerance(&q, &qd, &zero, &s, &zero)
            + o.residual_tolerance(&q, &qd, &zero, &s0, &zero);
        let parts = [
            (
                "gravity",
                crane6::gravity(&c.p, &c.q, &c.s),
                at_rest.clone(),
            ),
            (
                "coriolis",
                crane6::coriolis(&c.p, &c.q, &c.q_d, &c.s),
                &still_ship - &at_rest,
            ),
            (
                "excitation",
                crane6::excitation(&c.p, &c.q, &c.q_d, &c.s),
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
    println!(
        "crane6 parts of c: worst |generated - oracle| / tolerance over 300 cases = {worst:.3e}"
    );
}

#[test]
fn generalized_forces_are_the_oracles() {
    // f = (f_y, -b theta', -b delta'): the generated forces against the oracle's virtual work
    // and -dD/dq' (exact differences: agreement to a few eps of the terms)
    let worst = sweep(1000, |c| {
        let o = oracle6(&c.p);
        let (q, qd, s) = (dv3(&c.q), dv3(&c.q_d), prescribed6(&c.s));
        let want = o.generalized_forces(&q, &qd, &s, c.u.f_y);
        let got = crane6::generalized_forces(&c.p, &c.q_d, &c.u);
        // round-off: the difference of trolley positions (up to |p_T|) over a unit step,
        // and of D over a unit step in the rates
        let p_t = o.positions(&q, &s)[0].amax();
        let mut worst = 0.0f64;
        for i in 0..3 {
            let scale = f64::EPSILON
                * (c.u.f_y.abs() * (1.0 + p_t) + c.p.b * (1.0 + c.q_d.amax()).powi(2))
                + f64::MIN_POSITIVE;
            let units = (got[i] - want[i]).abs() / scale;
            prop_assert!(units <= 8.0, "row {i}: {} vs {}", got[i], want[i]);
            worst = worst.max(units);
        }
        let d = crane6::dissipation(&c.p, &c.q, &c.q_d, &c.s);
        prop_assert!((d - o.dissipation(&qd)).abs() <= 4.0 * f64::EPSILON * d);
        Ok(worst)
    });
    println!("crane6 generalized forces vs the oracle's: worst {worst:.2} units of round-off");
}

/// `|a - b| / (eps (|a| + |b| + |parts|))`, row by row (see `equations.rs`).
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

/// As in `equations.rs`: separately factored polynomials agree to round-off; 256 eps
/// leaves room for a heavy tail of cancellation and stays four orders of magnitude below
/// what the oracle comparison resolves.
const ROUNDING_UNITS: f64 = 256.0;

#[test]
fn bias_is_the_sum_of_its_parts() {
    let worst = sweep(1000, |c| {
        let (p, q, qd, s) = (&c.p, &c.q, &c.q_d, &c.s);
        let parts = [
            crane6::coriolis(p, q, qd, s),
            crane6::gravity(p, q, s),
            crane6::excitation(p, q, qd, s),
        ];
        let units = rounding_units(
            &crane6::bias(p, q, qd, s),
            &(parts[0] + parts[1] + parts[2]),
            &parts,
        );
        prop_assert!(units <= ROUNDING_UNITS, "differ by {units} eps");
        Ok(units)
    });
    println!("crane6 bias vs coriolis + gravity + excitation: worst {worst:.1} eps");
}

#[test]
fn gravity_is_c_at_rest_with_nothing_moving() {
    let worst = sweep(1000, |c| {
        let s = still6(&c.s);
        let g = crane6::gravity(&c.p, &c.q, &s);
        let b = crane6::bias(&c.p, &c.q, &Vector3::zeros(), &s);
        let units = rounding_units(&g, &b, &[]);
        prop_assert!(
            units <= ROUNDING_UNITS,
            "gravity {g:?} vs bias at rest {b:?}"
        );
        prop_assert_eq!(crane6::gravity(&c.p, &c.q, &c.s), g);
        Ok(units)
    });
    println!("crane6 gravity vs bias at rest: worst {worst:.1} eps");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn excitation_vanishes_when_nothing_moves(c in case6()) {
        let s = still6(&c.s);
        prop_assert_eq!(crane6::excitation(&c.p, &c.q, &c.q_d, &s), Vector3::zeros());
    }

    #[test]
    fn coriolis_is_quadratic_in_the_rates(c in case6(), k in -3.0..3.0f64) {
        let a = crane6::coriolis(&c.p, &c.q, &(c.q_d * k), &c.s);
        let b = crane6::coriolis(&c.p, &c.q, &c.q_d, &c.s) * (k * k);
        prop_assert!((a - b).amax() <= 1e-12 * (b.amax() + a.amax()) + f64::MIN_POSITIVE);
    }

    #[test]
    fn accelerations_solve_the_equations(c in case6()) {
        let (p, q, qd, s) = (&c.p, &c.q, &c.q_d, &c.s);
        let a = crane6::accelerations(p, q, qd, s, &c.u).expect("regular state");
        let m = crane6::mass_matrix(p, q, s);
        let rhs = crane6::generalized_forces(p, qd, &c.u) - crane6::bias(p, q, qd, s);
        let scale = m.abs() * a.abs() + rhs.abs();
        for i in 0..3 {
            prop_assert!((m * a - rhs)[i].abs() <= 1e-13 * scale[i], "row {}", i);
        }
        // and the oracle agrees these accelerations satisfy Lagrange's equations with
        // its own damping and force
        let solved = Case6 { q_dd: a, ..c.clone() };
        let (r, tol) = solved.oracle_residual(&oracle6(p));
        prop_assert!(error_ratio(&r, &DVector::zeros(3), &tol) <= 1.0, "oracle residual {r:?}");
    }

    #[test]
    fn energies_match_oracle(c in case6()) {
        let o = oracle6(&c.p);
        let s = prescribed6(&c.s);
        let t = o.kinetic_energy(&dv3(&c.q), &dv3(&c.q_d), &s);
        let u = o.potential_energy(&dv3(&c.q), &s);
        let scale = 1e-12 * (t.abs() + u.abs());
        prop_assert!((crane6::kinetic_energy(&c.p, &c.q, &c.q_d, &c.s) - t).abs() <= scale);
        prop_assert!((crane6::potential_energy(&c.p, &c.q, &c.s) - u).abs() <= scale);
    }

    #[test]
    fn without_surge_sway_yaw_hoisting_and_damping_it_is_the_crane(c in case()) {
        // the emitted crane6 at x_s = y_s = chi = 0, l constant, b = 0 is the emitted crane,
        // to round-off (different factorings of the same polynomials)
        let p6 = crane6::Params { m_t: c.p.m_t, m_p: c.p.m_p, h: c.p.h, x: c.p.x, g: c.p.g, b: 0.0 };
        let s6 = crane6::Prescribed {
            z: c.s.z, z_d: c.s.z_d, z_dd: c.s.z_dd,
            phi: c.s.phi, phi_d: c.s.phi_d, phi_dd: c.s.phi_dd,
            psi: c.s.psi, psi_d: c.s.psi_d, psi_dd: c.s.psi_dd,
            l: c.p.l,
            ..crane6::Prescribed::default()
        };
        let u6 = crane6::Inputs { f_y: c.u.f_y };
        let (m, b) = crane6::mass_matrix_and_bias(&p6, &c.q, &c.q_d, &s6);
        let (m0, b0) = crane::mass_matrix_and_bias(&c.p, &c.q, &c.q_d, &c.s);
        for i in 0..3 {
            prop_assert!(rounding_units(&m.column(i).into_owned(), &m0.column(i).into_owned(), &[]) <= ROUNDING_UNITS);
        }
        // c is a sum of terms that cancel: its round-off is relative to the parts
        let parts = [
            crane::coriolis(&c.p, &c.q, &c.q_d, &c.s),
            crane::gravity(&c.p, &c.q, &c.s),
            crane::excitation(&c.p, &c.q, &c.q_d, &c.s),
            crane6::coriolis(&p6, &c.q, &c.q_d, &s6),
            crane6::excitation(&p6, &c.q, &c.q_d, &s6),
        ];
        prop_assert!(rounding_units(&b, &b0, &parts) <= ROUNDING_UNITS, "{b:?} vs {b0:?}");
        prop_assert_eq!(crane6::generalized_forces(&p6, &c.q_d, &u6), crane::generalized_forces(&c.u));
        let a = crane6::accelerations(&p6, &c.q, &c.q_d, &s6, &u6).expect("regular");
        let a0 = crane::accelerations(&c.p, &c.q, &c.q_d, &c.s, &c.u).expect("regular");
        // the solve amplifies the round-off of M and c by M's condition (large near the
        // horizontal rope): compare the residuals of the two solutions in crane's equations
        let (r, r0) = (m0 * a - (crane::generalized_forces(&c.u) - b0), m0 * a0 - (crane::generalized_forces(&c.u) - b0));
        let scale = m0.abs() * a0.abs() + b0.abs() + parts.iter().map(|p| p.abs()).sum::<Vector3<f64>>();
        for i in 0..3 {
            prop_assert!((r[i] - r0[i]).abs() <= 1e3 * f64::EPSILON * scale[i], "row {i}: {a:?} vs {a0:?}");
        }
        let t = crane6::kinetic_energy(&p6, &c.q, &c.q_d, &s6);
        let t0 = crane::kinetic_energy(&c.p, &c.q, &c.q_d, &c.s);
        prop_assert!((t - t0).abs() <= 1e-13 * t0.abs());
        prop_assert_eq!(crane6::dissipation(&p6, &c.q, &c.q_d, &s6), 0.0);
    }
}

/// Whether `m` is symmetric (exactly) and positive definite.
fn check_spd(m: &Matrix3<f64>) -> Result<(), TestCaseError> {
    prop_assert_eq!(m, &m.transpose(), "not symmetric");
    prop_assert!(m.cholesky().is_some(), "Cholesky fails: {m:?}");
    let min = m.symmetric_eigenvalues().min();
    prop_assert!(min > 0.0, "smallest eigenvalue {min}");
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    #[test]
    fn mass_matrix_and_bias_together_are_the_same(c in case6()) {
        let (m, b) = crane6::mass_matrix_and_bias(&c.p, &c.q, &c.q_d, &c.s);
        let m1 = crane6::mass_matrix(&c.p, &c.q, &c.s);
        let b1 = crane6::bias(&c.p, &c.q, &c.q_d, &c.s);
        for i in 0..3 {
            prop_assert!(rounding_units(&m.column(i).into_owned(), &m1.column(i).into_owned(), &[]) <= ROUNDING_UNITS);
        }
        prop_assert!(rounding_units(&b, &b1, &[]) <= ROUNDING_UNITS, "{b:?} vs {b1:?}");
    }

    #[test]
    fn mass_matrix_is_symmetric_positive_definite_and_the_oracles(c in case6()) {
        let m: Matrix3<f64> = crane6::mass_matrix(&c.p, &c.q, &c.s);
        check_spd(&m)?;
        let om = oracle6(&c.p).mass_matrix(&dv3(&c.q), &prescribed6(&c.s));
        let scale = (c.p.m_t + c.p.m_p) * (1.0 + c.s.l * c.s.l);
        for i in 0..3 {
            for j in 0..3 {
                prop_assert!((m[(i, j)] - om[(i, j)]).abs() <= 1e-12 * scale, "M[{},{}]", i, j);
            }
        }
        // M depends on the pose and the rope length, not on any rate or acceleration
        prop_assert_eq!(crane6::mass_matrix(&c.p, &c.q, &still6(&c.s)), m);
    }
}

// ---------------------------------------------------------------------------------------
// Typed errors.

type Setter = fn(&mut Case6, f64);

/// Every named input of `crane6::accelerations`, with a setter.
fn inputs6() -> Vec<(&'static str, Setter)> {
    vec![
        ("m_t", |c, v| c.p.m_t = v),
        ("m_p", |c, v| c.p.m_p = v),
        ("h", |c, v| c.p.h = v),
        ("x", |c, v| c.p.x = v),
        ("g", |c, v| c.p.g = v),
        ("b", |c, v| c.p.b = v),
        ("y", |c, v| c.q[0] = v),
        ("theta", |c, v| c.q[1] = v),
        ("delta", |c, v| c.q[2] = v),
        ("y_d", |c, v| c.q_d[0] = v),
        ("theta_d", |c, v| c.q_d[1] = v),
        ("delta_d", |c, v| c.q_d[2] = v),
        ("x_s", |c, v| c.s.x_s = v),
        ("x_s_d", |c, v| c.s.x_s_d = v),
        ("x_s_dd", |c, v| c.s.x_s_dd = v),
        ("y_s", |c, v| c.s.y_s = v),
        ("y_s_d", |c, v| c.s.y_s_d = v),
        ("y_s_dd", |c, v| c.s.y_s_dd = v),
        ("z", |c, v| c.s.z = v),
        ("z_d", |c, v| c.s.z_d = v),
        ("z_dd", |c, v| c.s.z_dd = v),
        ("phi", |c, v| c.s.phi = v),
        ("phi_d", |c, v| c.s.phi_d = v),
        ("phi_dd", |c, v| c.s.phi_dd = v),
        ("psi", |c, v| c.s.psi = v),
        ("psi_d", |c, v| c.s.psi_d = v),
        ("psi_dd", |c, v| c.s.psi_dd = v),
        ("chi", |c, v| c.s.chi = v),
        ("chi_d", |c, v| c.s.chi_d = v),
        ("chi_dd", |c, v| c.s.chi_dd = v),
        ("l", |c, v| c.s.l = v),
        ("l_d", |c, v| c.s.l_d = v),
        ("l_dd", |c, v| c.s.l_dd = v),
        ("f_y", |c, v| c.u.f_y = v),
    ]
}

fn same_value(a: f64, b: f64) -> bool {
    a == b || (a.is_nan() && b.is_nan())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(50))]

    #[test]
    fn non_finite_inputs_are_typed_errors(c in case6()) {
        prop_assert_eq!(inputs6().len(), 6 + 6 + 21 + 1);
        for (name, set) in inputs6() {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut b = c.clone();
                set(&mut b, bad);
                for got in [
                    crane6::accelerations(&b.p, &b.q, &b.q_d, &b.s, &b.u).map(|_| ()),
                    crane6::linearization(&b.p, &b.q, &b.q_d, &b.s, &b.u).map(|_| ()),
                ] {
                    match got {
                        Err(EomError::NonFinite { name: n, value }) => {
                            prop_assert_eq!(n, name);
                            prop_assert!(same_value(value, bad), "{}: value {}", name, value);
                        }
                        other => prop_assert!(false, "{} = {}: got {:?}", name, bad, other),
                    }
                }
            }
        }
    }

    #[test]
    fn level_rope_or_no_rope_is_a_singular_mass_matrix(c in case6(), sign in prop::bool::ANY) {
        let theta = if sign { std::f64::consts::FRAC_PI_2 } else { -std::f64::consts::FRAC_PI_2 };
        let q = Vector3::new(c.q[0], theta, c.q[2]);
        let got = crane6::accelerations(&c.p, &q, &c.q_d, &c.s, &c.u);
        prop_assert!(matches!(got, Err(EomError::SingularMassMatrix { model: "crane6", .. })), "{:?}", got);
        let no_rope = crane6::Prescribed { l: 0.0, ..c.s };
        let got = crane6::accelerations(&c.p, &c.q, &c.q_d, &no_rope, &c.u);
        prop_assert!(matches!(got, Err(EomError::SingularMassMatrix { model: "crane6", .. })), "l = 0: {:?}", got);
    }

    #[test]
    fn never_nan_near_the_vertical(c in case6(), k in 0u32..40) {
        let theta = std::f64::consts::FRAC_PI_2 * (1.0 - 2f64.powi(-(k as i32)));
        for th in [theta, -theta] {
            let q = Vector3::new(c.q[0], th, c.q[2]);
            match crane6::accelerations(&c.p, &q, &c.q_d, &c.s, &c.u) {
                Ok(a) => prop_assert!(a.iter().all(|v| v.is_finite()), "theta {}: {:?}", th, a),
                Err(e) => prop_assert!(matches!(e, EomError::SingularMassMatrix { .. }), "{:?}", e),
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// The comparison can fail.

/// A perturbation of 3 tolerances in one row is detected in every row of every case.
#[test]
fn dropped_term_sized_perturbations_are_detected() {
    sweep(200, |c| {
        let (r, tol) = c.oracle_residual(&oracle6(&c.p));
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

/// The generated parts of `M q'' + c - f`, to be corrupted one at a time.
struct Parts {
    m: Matrix3<f64>,
    coriolis: Vector3<f64>,
    gravity: Vector3<f64>,
    excitation: Vector3<f64>,
    f: Vector3<f64>,
}

type Corruption = (&'static str, fn(&Case6) -> Vector3<f64>);

fn with(c: &Case6, edit: impl Fn(&mut Parts)) -> Vector3<f64> {
    let mut p = Parts {
        m: crane6::mass_matrix(&c.p, &c.q, &c.s),
        coriolis: crane6::coriolis(&c.p, &c.q, &c.q_d, &c.s),
        gravity: crane6::gravity(&c.p, &c.q, &c.s),
        excitation: crane6::excitation(&c.p, &c.q, &c.q_d, &c.s),
        f: crane6::generalized_forces(&c.p, &c.q_d, &c.u),
    };
    edit(&mut p);
    p.m * c.q_dd + p.coriolis + p.gravity + p.excitation - p.f
}

fn corruptions() -> Vec<Corruption> {
    vec![
        ("damping dropped", |c| {
            with(c, |p| {
                p.f[1] = 0.0;
                p.f[2] = 0.0
            })
        }),
        ("damping sign flipped", |c| {
            with(c, |p| {
                p.f[1] = -p.f[1];
                p.f[2] = -p.f[2]
            })
        }),
        ("damping of delta dropped", |c| with(c, |p| p.f[2] = 0.0)),
        ("force sign flipped", |c| with(c, |p| p.f[0] = -p.f[0])),
        ("M[0][1] sign flipped", |c| {
            with(c, |p| p.m[(0, 1)] = -p.m[(0, 1)])
        }),
        ("M[0][2] sign flipped", |c| {
            with(c, |p| p.m[(0, 2)] = -p.m[(0, 2)])
        }),
        ("coriolis row 0 sign flipped", |c| {
            with(c, |p| p.coriolis[0] = -p.coriolis[0])
        }),
        ("gravity row 0 sign flipped", |c| {
            with(c, |p| p.gravity[0] = -p.gravity[0])
        }),
        ("excitation row 0 dropped", |c| {
            with(c, |p| p.excitation[0] = 0.0)
        }),
        ("excitation row 1 dropped", |c| {
            with(c, |p| p.excitation[1] = 0.0)
        }),
        ("excitation row 2 sign flipped", |c| {
            with(c, |p| p.excitation[2] = -p.excitation[2])
        }),
        // single terms of the generated c, as its doc comment lists them
        ("hoisting term 2 m_p l l' theta' of row 1 dropped", |c| {
            let t = 2.0 * c.p.m_p * c.s.l * c.s.l_d * c.q_d[1];
            with(c, |p| p.excitation[1] -= t)
        }),
        (
            "hoisting term 2 m_p l l' cos^2(theta) delta' of row 2 dropped",
            |c| {
                let t = 2.0 * c.p.m_p * c.s.l * c.s.l_d * c.q[1].cos().powi(2) * c.q_d[2];
                with(c, |p| p.excitation[2] -= t)
            },
        ),
        (
            "hoisting term m_p l'' sin(theta) cos(chi) cos(phi) of row 0 flipped",
            |c| {
                let t = c.p.m_p * c.s.l_dd * c.q[1].sin() * c.s.chi.cos() * c.s.phi.cos();
                with(c, |p| p.excitation[0] -= 2.0 * t)
            },
        ),
        (
            "surge term -m_p l cos(theta) x_s'' cos(delta) of row 2 flipped",
            |c| {
                let t = -c.p.m_p * c.s.l * c.q[1].cos() * c.s.x_s_dd * c.q[2].cos();
                with(c, |p| p.excitation[2] -= 2.0 * t)
            },
        ),
        (
            "sway term (m_t + m_p) y_s'' cos(chi) cos(phi) of row 0 dropped",
            |c| {
                let t = (c.p.m_t + c.p.m_p) * c.s.y_s_dd * c.s.chi.cos() * c.s.phi.cos();
                with(c, |p| p.excitation[0] -= t)
            },
        ),
        (
            "yaw term (m_t + m_p) x chi'' cos(phi) cos(psi) of row 0 dropped",
            |c| {
                let t = (c.p.m_t + c.p.m_p) * c.p.x * c.s.chi_dd * c.s.phi.cos() * c.s.psi.cos();
                with(c, |p| p.excitation[0] -= t)
            },
        ),
        ("yaw term -(m_t + m_p) y chi'^2 of row 0 dropped", |c| {
            let t = -(c.p.m_t + c.p.m_p) * c.q[0] * c.s.chi_d * c.s.chi_d;
            with(c, |p| p.excitation[0] -= t)
        }),
    ]
}

/// A change above `SIGNIFICANT` tolerances must be detected, always; smaller ones (the
/// changed term vanishing in the random state) may not be, and must be rare.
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
        let (r, tol) = c.oracle_residual(&oracle6(&c.p));
        // the uncorrupted sum of the parts passes
        let good = dv3(&with(c, |_| {}));
        prop_assert!(
            error_ratio(&good, &r, &tol) <= 1.0,
            "the parts themselves fail"
        );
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

/// The oracle with one parameter or prescribed quantity off by ten parts in a million
/// disagrees with the generated equations: each reaches the rows it should.
#[test]
fn perturbed_oracle_inputs_are_detected() {
    type Edit = (&'static str, fn(&mut Crane, &mut Case6));
    let perturb: Vec<Edit> = vec![
        ("m_t", |o, _| o.m_t *= 1.0 + 1e-5),
        ("m_p", |o, _| o.links[0].mass *= 1.0 + 1e-5),
        ("h", |o, _| o.h *= 1.0 + 1e-5),
        ("x", |o, _| o.x += 1e-5 * (1.0 + o.x.abs())),
        ("g", |o, _| o.g *= 1.0 + 1e-5),
        ("b", |o, _| o.damping *= 1.0 + 1e-5),
        ("l", |_, c| c.s.l *= 1.0 + 1e-5),
        ("l_d", |_, c| c.s.l_d += 1e-5 * (1.0 + c.s.l_d.abs())),
        ("l_dd", |_, c| c.s.l_dd += 1e-5 * (1.0 + c.s.l_dd.abs())),
        ("x_s_dd", |_, c| {
            c.s.x_s_dd += 1e-5 * (1.0 + c.s.x_s_dd.abs())
        }),
        ("y_s_dd", |_, c| {
            c.s.y_s_dd += 1e-5 * (1.0 + c.s.y_s_dd.abs())
        }),
        ("chi", |_, c| c.s.chi += 1e-5),
        ("chi_d", |_, c| c.s.chi_d += 1e-5 * (1.0 + c.s.chi_d.abs())),
        ("chi_dd", |_, c| {
            c.s.chi_dd += 1e-5 * (1.0 + c.s.chi_dd.abs())
        }),
    ];
    let tallies: Vec<Tally> = perturb.iter().map(|_| Tally::default()).collect();
    let cases = 200;
    sweep(cases, |c| {
        let generated = dv3(&c.generated_residual());
        let (good, _) = c.oracle_residual(&oracle6(&c.p));
        for ((name, edit), tally) in perturb.iter().zip(&tallies) {
            let (mut o, mut moved) = (oracle6(&c.p), c.clone());
            edit(&mut o, &mut moved);
            let (r, tol) = moved.oracle_residual(&o);
            let detected = error_ratio(&generated, &r, &tol) > 1.0;
            tally
                .record(error_ratio(&r, &good, &tol), detected)
                .map_err(|e| TestCaseError::fail(format!("oracle {name}: {e}")))?;
        }
        Ok(0.0)
    });
    for ((name, _), tally) in perturb.iter().zip(&tallies) {
        tally.report(&format!("oracle {name} nudged by 1e-5"), cases);
    }
}
