//! crane_gantry (the gantry driven along the ship's x axis, the trolley along the boom, the
//! ship in six motions, the rope hoisted, the sway damped) against the independent oracle:
//! `M q'' + c - f` row by row, the parts of `c`, the mass matrix, the energies, the
//! dissipation and the forces; the solve; the reduction to crane6 with the gantry still; and
//! the power of the comparison to see the gantry's own terms wrong.

mod support;

use harbor_eom::{crane_gantry, crane6};
use nalgebra::{DVector, Matrix4, Vector3, Vector4};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, TestRunner};
use std::cell::Cell;
use support::*;

/// Runs `check` on `cases` random cases and returns the largest value it reported.
fn sweep(cases: u32, check: impl Fn(&CaseGantry) -> Result<f64, TestCaseError>) -> f64 {
    let worst = Cell::new(0.0f64);
    let mut runner = TestRunner::new(Config::with_cases(cases));
    if let Err(e) = runner.run(&case_gantry(), |c| {
        let r = check(&c)?;
        worst.set(worst.get().max(r));
        Ok(())
    }) {
        panic!("{e}");
    }
    worst.get()
}

#[test]
fn residual_matches_oracle() {
    let worst = sweep(1000, |c| {
        let (r, tol) = c.oracle_residual(&oracle_gantry(&c.p));
        let got = c.generated_residual();
        let ratio = error_ratio(&dv4(&got), &r, &tol);
        prop_assert!(
            ratio <= 1.0,
            "M q'' + c - f = {got:?}, oracle {r:?}, tolerance {tol:?}"
        );
        Ok(ratio)
    });
    println!("crane_gantry: worst |generated - oracle| / tolerance over 1000 cases = {worst:.3e}");
}

#[test]
fn parts_of_c_match_oracle() {
    let worst = sweep(300, |c| {
        let o = oracle_gantry(&c.p);
        let (q, qd) = (dv4(&c.q), dv4(&c.q_d));
        let zero = DVector::zeros(4);
        let still = as_gantry(&still6(&as_six(&c.s)));
        let (s, s0) = (prescribed6(&as_six(&c.s)), prescribed6(&as_six(&still)));
        let at_rest = o.bias(&q, &zero, &s0);
        let still_ship = o.bias(&q, &qd, &s0);
        let moving = o.bias(&q, &qd, &s);
        let tol = o.residual_tolerance(&q, &qd, &zero, &s, &zero)
            + o.residual_tolerance(&q, &qd, &zero, &s0, &zero);
        let parts = [
            (
                "gravity",
                crane_gantry::gravity(&c.p, &c.q, &c.s),
                at_rest.clone(),
            ),
            (
                "coriolis",
                crane_gantry::coriolis(&c.p, &c.q, &c.q_d, &c.s),
                &still_ship - &at_rest,
            ),
            (
                "excitation",
                crane_gantry::excitation(&c.p, &c.q, &c.q_d, &c.s),
                &moving - &still_ship,
            ),
        ];
        let mut worst = 0.0f64;
        for (name, generated, want) in parts {
            let ratio = error_ratio(&dv4(&generated), &want, &tol);
            prop_assert!(
                ratio <= 1.0,
                "{name}: generated {generated:?}, oracle {want:?}"
            );
            worst = worst.max(ratio);
        }
        Ok(worst)
    });
    println!("crane_gantry parts of c: worst ratio over 300 cases = {worst:.3e}");
}

#[test]
fn mass_matrix_energies_and_dissipation_are_the_oracles() {
    let worst = sweep(500, |c| {
        let o = oracle_gantry(&c.p);
        let (q, qd, s) = (dv4(&c.q), dv4(&c.q_d), prescribed6(&as_six(&c.s)));
        let m: Matrix4<f64> = crane_gantry::mass_matrix(&c.p, &c.q, &c.s);
        prop_assert_eq!(m, m.transpose(), "not symmetric");
        let min = m.symmetric_eigenvalues().min();
        prop_assert!(min > 0.0, "smallest eigenvalue {}", min);
        let om = o.mass_matrix(&q, &s);
        let scale = (c.p.m_g + c.p.m_t + c.p.m_p) * (1.0 + c.s.l * c.s.l);
        let mut worst = 0.0f64;
        for i in 0..4 {
            for j in 0..4 {
                let e = (m[(i, j)] - om[(i, j)]).abs() / (1e-12 * scale);
                prop_assert!(e <= 1.0, "M[{},{}] = {} vs {}", i, j, m[(i, j)], om[(i, j)]);
                worst = worst.max(e);
            }
        }
        let t = o.kinetic_energy(&q, &qd, &s);
        let u = o.potential_energy(&q, &s);
        let scale = 1e-12 * (t.abs() + u.abs());
        let t_gen = crane_gantry::kinetic_energy(&c.p, &c.q, &c.q_d, &c.s);
        let u_gen = crane_gantry::potential_energy(&c.p, &c.q, &c.s);
        prop_assert!((t_gen - t).abs() <= scale, "T {} vs {}", t_gen, t);
        prop_assert!((u_gen - u).abs() <= scale, "U {} vs {}", u_gen, u);
        let d = crane_gantry::dissipation(&c.p, &c.q, &c.q_d, &c.s);
        prop_assert!((d - o.dissipation(&qd)).abs() <= 4.0 * f64::EPSILON * d);
        Ok(worst.max((t_gen - t).abs() / scale))
    });
    println!("crane_gantry M, T, U vs the oracle: worst {worst:.3e} of the tolerance");
}

#[test]
fn generalized_forces_are_the_oracles() {
    // f = (f_x, f_y, -b theta', -b delta') against the oracle's virtual work through the
    // gantry's and the trolley's points and its -dD/dq'
    let worst = sweep(1000, |c| {
        let o = oracle_gantry(&c.p);
        let (q, qd, s) = (dv4(&c.q), dv4(&c.q_d), prescribed6(&as_six(&c.s)));
        let want = o.generalized_forces_xy(&q, &qd, &s, c.u.f_x, c.u.f_y);
        let got = crane_gantry::generalized_forces(&c.p, &c.q_d, &c.u);
        let p_t = o.positions(&q, &s)[0].amax();
        let force = c.u.f_x.abs() + c.u.f_y.abs();
        let scale = f64::EPSILON * (force * (1.0 + p_t) + c.p.b * (1.0 + c.q_d.amax()).powi(2))
            + f64::MIN_POSITIVE;
        let mut worst = 0.0f64;
        for i in 0..4 {
            let units = (got[i] - want[i]).abs() / scale;
            prop_assert!(units <= 8.0, "row {}: {} vs {}", i, got[i], want[i]);
            worst = worst.max(units);
        }
        Ok(worst)
    });
    println!(
        "crane_gantry generalized forces vs the oracle's: worst {worst:.2} units of round-off"
    );
}

#[test]
fn accelerations_satisfy_the_oracles_equations() {
    let worst = sweep(300, |c| {
        let a = crane_gantry::accelerations(&c.p, &c.q, &c.q_d, &c.s, &c.u).expect("regular");
        let solved = CaseGantry {
            q_dd: a,
            ..c.clone()
        };
        let (r, tol) = solved.oracle_residual(&oracle_gantry(&c.p));
        let ratio = error_ratio(&r, &DVector::zeros(4), &tol);
        prop_assert!(ratio <= 1.0, "oracle residual {r:?} at q'' = {a:?}");
        Ok(ratio)
    });
    println!(
        "crane_gantry: the oracle's residual at the solved q'', worst {worst:.3e} of tolerance"
    );
}

#[test]
fn with_the_gantry_still_it_is_crane6() {
    // The gantry's mass and force enter its own row only, so at x' = x'' = 0 the rows of
    // y, theta, delta are crane6's with x the gantry's position, to round-off.
    let worst = sweep(500, |c| {
        let p6 = crane6::Params {
            m_t: c.p.m_t,
            m_p: c.p.m_p,
            h: c.p.h,
            x: c.q[0],
            g: c.p.g,
            b: c.p.b,
        };
        let (s6, u6) = (as_six(&c.s), crane6::Inputs { f_y: c.u.f_y });
        let sub = |v: &Vector4<f64>| Vector3::new(v[1], v[2], v[3]);
        let still = |v: &Vector4<f64>| Vector4::new(0.0, v[1], v[2], v[3]);
        let g = CaseGantry {
            q_d: still(&c.q_d),
            q_dd: still(&c.q_dd),
            ..c.clone()
        };
        let r = sub(&g.generated_residual());
        let (q, qd, qdd) = (sub(&c.q), sub(&g.q_d), sub(&g.q_dd));
        let m6 = crane6::mass_matrix(&p6, &q, &s6);
        let r6 =
            m6 * qdd + crane6::bias(&p6, &q, &qd, &s6) - crane6::generalized_forces(&p6, &qd, &u6);
        let parts = m6.abs() * qdd.abs()
            + crane6::coriolis(&p6, &q, &qd, &s6).abs()
            + crane6::gravity(&p6, &q, &s6).abs()
            + crane6::excitation(&p6, &q, &qd, &s6).abs()
            + crane6::generalized_forces(&p6, &qd, &u6).abs();
        let mut worst = 0.0f64;
        for i in 0..3 {
            let units = (r[i] - r6[i]).abs() / (f64::EPSILON * parts[i] + f64::MIN_POSITIVE);
            prop_assert!(units <= 1e3, "row {}: {} vs crane6 {}", i + 1, r[i], r6[i]);
            worst = worst.max(units);
        }
        Ok(worst)
    });
    println!("crane_gantry with the gantry still vs crane6: worst {worst:.1} eps of the terms");
}

/// How many of `cases` random cases the comparison rejects when the oracle is `wrong`.
fn rejected(cases: u32, wrong: impl Fn(&crane_gantry::Params) -> harbor_tests::Crane) -> u32 {
    let mut runner = TestRunner::new(Config::with_cases(cases));
    let mut n = 0;
    for _ in 0..cases {
        let c = case_gantry()
            .new_tree(&mut runner)
            .expect("a case")
            .current();
        let (r, tol) = c.oracle_residual(&wrong(&c.p));
        if error_ratio(&dv4(&c.generated_residual()), &r, &tol) > 1.0 {
            n += 1;
        }
    }
    n
}

#[test]
fn the_gantrys_own_terms_are_seen_when_wrong() {
    // The oracle with the gantry's mass off by one part in a million, or the gantry
    // standing (its rate and acceleration ignored, the gantry's mass gone): the comparison
    // must see it in most cases, or it could not see an error of the emitted code there.
    let heavier = rejected(200, |p| {
        let mut o = oracle_gantry(p);
        o.gantry = Some(p.m_g * (1.0 + 1e-6) + 1e-3);
        o
    });
    let no_gantry_mass = rejected(200, |p| {
        let mut o = oracle_gantry(p);
        o.gantry = Some(0.0);
        o
    });
    println!("rejected: m_g + 1e-6 relative {heavier}/200, m_g = 0 {no_gantry_mass}/200");
    assert!(
        heavier >= 150,
        "m_g off by 1e-6 seen in {heavier} of 200 cases"
    );
    assert_eq!(
        no_gantry_mass, 200,
        "m_g = 0 seen in {no_gantry_mass} of 200"
    );
}
