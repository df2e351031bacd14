//! Energy and power along integrated trajectories of crane6's generated `accelerations`:
//! the ship in six motions, the rope hoisted, the sway damped.
//!
//! * Calm water, the rope at a constant length: `d(T + U)/dt = -2D + f_y y'` (the oracle's
//!   `T`, `U`, `D`). Without damping and force `T + U` is conserved; with damping it decays,
//!   never rising; with a force as well both sides, integrated, agree.
//! * Ship moving in all six motions and the rope hoisted: the energy function
//!   `h = q'.dL/dq' - L` obeys `dh/dt = -dL/dt|explicit + Q.q'` with `Q.q' = f_y y' - 2D`,
//!   both sides integrated along the trajectory, with and without damping.
//! * The damping's size: with the trolley held (through `Model::accelerations_held`) a small
//!   swing is the damped linear pendulum `theta'' + 2 zeta w theta' + w^2 theta = 0` for
//!   `b = 2 zeta m_p l^2 w`, `w^2 = g/l`, whose solution is known in closed form.
//!
//! Corruptions of the generated equations (the damping dropped or of the wrong sign, a
//! hoisting, surge or yaw term dropped, an excitation row off by 1e-4) break the balances.

mod support;

use harbor_eom::{Model, crane6};
use harbor_tests::Crane;
use harbor_tests::integrate::Tableau;
use harbor_tests::ship::{SineHoist, SineMotion, SineShip};
use nalgebra::{DVector, Matrix3, Vector3};
use support::*;

/// The generated parts of `M q'' + c = f`, which a corruption may edit.
struct Parts {
    m: Matrix3<f64>,
    coriolis: Vector3<f64>,
    gravity: Vector3<f64>,
    excitation: Vector3<f64>,
    f: Vector3<f64>,
}

type Edit = fn(&mut Parts, &crane6::Params, &Vector3<f64>, &Vector3<f64>, &crane6::Prescribed);

/// No corruption: the generated `accelerations` themselves.
const NONE: Option<Edit> = None;

/// The accelerations of crane6: the generated ones, or `M^-1 (f - c)` from the generated
/// parts with `edit` applied.
fn accel(
    edit: Option<Edit>,
    p: &crane6::Params,
    q: &Vector3<f64>,
    qd: &Vector3<f64>,
    s: &crane6::Prescribed,
    u: &crane6::Inputs,
) -> Vector3<f64> {
    let Some(edit) = edit else {
        return crane6::accelerations(p, q, qd, s, u).expect("regular state");
    };
    let mut parts = Parts {
        m: crane6::mass_matrix(p, q, s),
        coriolis: crane6::coriolis(p, q, qd, s),
        gravity: crane6::gravity(p, q, s),
        excitation: crane6::excitation(p, q, qd, s),
        f: crane6::generalized_forces(p, qd, u),
    };
    edit(&mut parts, p, q, qd, s);
    let c = parts.coriolis + parts.gravity + parts.excitation;
    parts
        .m
        .cholesky()
        .expect("regular state")
        .solve(&(parts.f - c))
}

fn split3(y: &DVector<f64>) -> (Vector3<f64>, Vector3<f64>) {
    (
        Vector3::new(y[0], y[1], y[2]),
        Vector3::new(y[3], y[4], y[5]),
    )
}

/// The initial swing: 30 deg and -17 deg, with rates, the trolley moving.
fn swing() -> DVector<f64> {
    DVector::from_vec(vec![0.0, 0.5, -0.3, 0.3, 0.2, 0.4])
}

/// Table 1's crane (l = 8 m) with the damping ratio `zeta` of the 8 m pendulum.
fn params(zeta: f64) -> crane6::Params {
    let p = crane6::Params::default();
    crane6::Params {
        b: damping_for(zeta, p.m_p, 8.0, p.g),
        ..p
    }
}

/// What a balance integration found.
struct Balance {
    /// Worst `|E(t) - E(0) - W(t)| / A(t)` over whole seconds.
    error: f64,
    /// `E(end) - E(0)`, relative to `E(0) - E_rest` (calm water) or to `A(end)`.
    change: f64,
    /// The largest rise of `E` from one step to the next, relative to `E(0) - E_rest`.
    rise: f64,
}

/// Calm water, rope at 8 m: integrates the crane and `W = int (-2D + f_y y') dt`,
/// `A = int (2D + |f_y y'|) dt` over `seconds`; `E = T + U`.
fn calm(edit: Option<Edit>, zeta: f64, force: fn(f64) -> f64, seconds: f64) -> Balance {
    let p = params(zeta);
    let o: Crane = oracle6(&p);
    let s6 = crane6::Prescribed {
        l: 8.0,
        ..crane6::Prescribed::default()
    };
    let s = prescribed6(&s6);
    let energy = |y: &DVector<f64>| {
        let (q, qd) = split3(y);
        o.kinetic_energy(&dv3(&q), &dv3(&qd), &s) + o.potential_energy(&dv3(&q), &s)
    };
    let y0 = swing().push(0.0).push(0.0);
    let e0 = energy(&y0);
    let rest = o.potential_energy(&DVector::from_vec(vec![y0[0], 0.0, 0.0]), &s);
    let dt: f64 = 0.01;
    let per_second = (1.0 / dt).round() as usize;
    let (mut error, mut rise, mut last, mut n) = (0.0f64, 0.0f64, e0, 0usize);
    let end = Tableau::dopri5().integrate(
        |t, y| {
            let (q, qd) = split3(y);
            let f_y = force(t);
            let a = accel(edit, &p, &q, &qd, &s6, &crane6::Inputs { f_y });
            let power = o
                .generalized_forces(&dv3(&q), &dv3(&qd), &s, f_y)
                .dot(&dv3(&qd));
            let dissipated = 2.0 * o.dissipation(&dv3(&qd));
            let input = f_y * qd[0];
            DVector::from_vec(vec![
                qd[0],
                qd[1],
                qd[2],
                a[0],
                a[1],
                a[2],
                power,
                dissipated + input.abs(),
            ])
        },
        0.0,
        y0,
        dt,
        (seconds / dt).round() as usize,
        |_, y| {
            let e = energy(y);
            rise = rise.max(e - last);
            last = e;
            if n.is_multiple_of(per_second) && n > 0 {
                error = error.max((e - e0 - y[6]).abs() / y[7]);
            }
            n += 1;
        },
    );
    Balance {
        error,
        change: (energy(&end) - e0) / (e0 - rest),
        rise: rise / (e0 - rest),
    }
}

fn no_force(_: f64) -> f64 {
    0.0
}

fn trolley_force(t: f64) -> f64 {
    5000.0 * (0.7 * t).sin()
}

/// Tolerance of the balances, relative to the integrated power `A`: Dormand-Prince 5 at
/// 0.01 s and the oracle's difference errors are far below it (measured worst: see the
/// printed figures, 1e-11 to 1e-12), as for the crane in `energy.rs`.
const BALANCE_TOLERANCE: f64 = 1e-9;

#[test]
fn calm_water_energy_is_conserved_without_damping() {
    let b = calm(NONE, 0.0, no_force, 100.0);
    println!(
        "crane6, b = 0, calm water, l = 8 m, Dormand-Prince 5, dt = 0.01 s, 100 s: relative energy change {:.3e}, largest rise {:.3e}",
        b.change, b.rise
    );
    assert!(b.change.abs() <= 1e-8, "relative drift {:e}", b.change);
}

#[test]
fn calm_water_energy_decays_with_damping() {
    // dE/dt = -2D <= 0: E never rises (beyond the integrator's error) and the balance holds
    let b = calm(NONE, 0.05, no_force, 100.0);
    println!(
        "crane6, zeta = 0.05, calm water, 100 s: E - E_rest falls to {:.3e} of its start, largest rise per step {:.1e}, balance error {:.3e}",
        1.0 + b.change,
        b.rise,
        b.error
    );
    assert!(b.change < -0.5, "energy did not decay: change {}", b.change);
    assert!(b.rise <= 1e-10, "energy rose by {:e}", b.rise);
    assert!(b.error <= BALANCE_TOLERANCE, "balance error {:e}", b.error);
}

#[test]
fn calm_water_power_balance_with_damping_and_force() {
    let b = calm(NONE, 0.05, trolley_force, 100.0);
    println!(
        "crane6, zeta = 0.05, f_y = 5 kN sin(0.7 t), calm water, 100 s: worst |E - E0 - int(-2D + f_y y')| / int(2D + |f_y y'|) = {:.3e}",
        b.error
    );
    assert!(b.error <= BALANCE_TOLERANCE, "balance error {:e}", b.error);
}

fn drop_damping(
    p: &mut Parts,
    _: &crane6::Params,
    _: &Vector3<f64>,
    _: &Vector3<f64>,
    _: &crane6::Prescribed,
) {
    p.f[1] = 0.0;
    p.f[2] = 0.0;
}

fn flip_damping(
    p: &mut Parts,
    _: &crane6::Params,
    _: &Vector3<f64>,
    _: &Vector3<f64>,
    _: &crane6::Prescribed,
) {
    p.f[1] = -p.f[1];
    p.f[2] = -p.f[2];
}

fn flip_coriolis_0(
    p: &mut Parts,
    _: &crane6::Params,
    _: &Vector3<f64>,
    _: &Vector3<f64>,
    _: &crane6::Prescribed,
) {
    p.coriolis[0] = -p.coriolis[0];
}

fn drop_hoisting_theta(
    p: &mut Parts,
    c: &crane6::Params,
    _: &Vector3<f64>,
    qd: &Vector3<f64>,
    s: &crane6::Prescribed,
) {
    p.excitation[1] -= 2.0 * c.m_p * s.l * s.l_d * qd[1];
}

fn drop_hoisting_trolley(
    p: &mut Parts,
    c: &crane6::Params,
    q: &Vector3<f64>,
    _: &Vector3<f64>,
    s: &crane6::Prescribed,
) {
    p.excitation[0] -= c.m_p * s.l_dd * q[1].sin() * s.chi.cos() * s.phi.cos();
}

fn drop_surge_delta(
    p: &mut Parts,
    c: &crane6::Params,
    q: &Vector3<f64>,
    _: &Vector3<f64>,
    s: &crane6::Prescribed,
) {
    p.excitation[2] -= -c.m_p * s.l * q[1].cos() * s.x_s_dd * q[2].cos();
}

fn drop_yaw_trolley(
    p: &mut Parts,
    c: &crane6::Params,
    _: &Vector3<f64>,
    _: &Vector3<f64>,
    s: &crane6::Prescribed,
) {
    p.excitation[0] -= (c.m_t + c.m_p) * c.x * s.chi_dd * s.phi.cos() * s.psi.cos();
}

fn nudge_excitation_0(
    p: &mut Parts,
    _: &crane6::Params,
    _: &Vector3<f64>,
    _: &Vector3<f64>,
    _: &crane6::Prescribed,
) {
    p.excitation[0] *= 1.0 + 1e-4;
}

fn nudge_excitation_1(
    p: &mut Parts,
    _: &crane6::Params,
    _: &Vector3<f64>,
    _: &Vector3<f64>,
    _: &crane6::Prescribed,
) {
    p.excitation[1] *= 1.0 + 1e-4;
}

fn nudge_excitation_2(
    p: &mut Parts,
    _: &crane6::Params,
    _: &Vector3<f64>,
    _: &Vector3<f64>,
    _: &crane6::Prescribed,
) {
    p.excitation[2] *= 1.0 + 1e-4;
}

#[test]
fn calm_water_balances_catch_wrong_damping_and_coriolis() {
    // over 2 s: with the damping of the wrong sign the swing of the free trolley grows as
    // e^(0.24 t) and reaches the horizontal within 5 s
    let uncorrupted = calm(Some(|_, _, _, _, _| {}), 0.05, trolley_force, 2.0);
    assert!(uncorrupted.error <= BALANCE_TOLERANCE);
    let wrong: [(&str, Edit, f64); 3] = [
        ("damping dropped", drop_damping, 0.05),
        ("damping sign flipped", flip_damping, 0.05),
        ("coriolis row 0 flipped", flip_coriolis_0, 0.0),
    ];
    for (name, edit, zeta) in wrong {
        let b = calm(Some(edit), zeta, trolley_force, 2.0);
        println!(
            "{name}: worst relative balance error {:.3e} over 2 s",
            b.error
        );
        assert!(
            b.error > 100.0 * BALANCE_TOLERANCE,
            "{name}: error {:e} not detected",
            b.error
        );
    }
}

/// The ship in six motions and the rope hoisted about 8 m (by up to 2.5 m).
fn sea() -> SineMotion {
    SineMotion {
        ship: SineShip::example6(),
        hoist: Some(SineHoist::example()),
    }
}

/// Integrates crane6 on the moving ship with the rope hoisted and a trolley force for
/// `seconds`; returns the worst `|h(t) - h(0) - W(t)| / A(t)` over whole seconds, with
/// `W = int (-dL/dt|explicit + Q.q') dt`, `A = int (|dL/dt|explicit| + |f_y y'| + 2D) dt`.
fn moving_balance(edit: Option<Edit>, zeta: f64, seconds: f64) -> f64 {
    let p = params(zeta);
    let o = oracle6(&p);
    let sea = sea();
    let h = |t: f64, y: &DVector<f64>| {
        let (q, qd) = split3(y);
        o.energy_function(&dv3(&q), &dv3(&qd), &sea.at(t))
    };
    let y0 = swing().push(0.0).push(0.0);
    let h0 = h(0.0, &y0);
    let dt: f64 = 0.01;
    let per_second = (1.0 / dt).round() as usize;
    let (mut worst, mut n) = (0.0f64, 0usize);
    Tableau::dopri5().integrate(
        |t, y| {
            let (q, qd) = split3(y);
            let s = sea.at(t);
            let f_y = trolley_force(t);
            let a = accel(edit, &p, &q, &qd, &motion6(&s), &crane6::Inputs { f_y });
            let (qo, qdo) = (dv3(&q), dv3(&qd));
            let explicit = o.lagrangian_explicit_rate(&qo, &qdo, &s);
            let power = o.generalized_forces(&qo, &qdo, &s, f_y).dot(&qdo);
            let scale = explicit.abs() + (f_y * qd[0]).abs() + 2.0 * o.dissipation(&qdo);
            DVector::from_vec(vec![
                qd[0],
                qd[1],
                qd[2],
                a[0],
                a[1],
                a[2],
                -explicit + power,
                scale,
            ])
        },
        0.0,
        y0,
        dt,
        (seconds / dt).round() as usize,
        |t, y| {
            if n.is_multiple_of(per_second) && n > 0 {
                worst = worst.max((h(t, y) - h0 - y[6]).abs() / y[7]);
            }
            n += 1;
        },
    );
    worst
}

#[test]
fn moving_ship_energy_balance_holds() {
    let motion = sea().at(0.0);
    assert!(motion.ship.channels().iter().all(|c| c.1 != 0.0));
    for zeta in [0.0, 0.05] {
        let err = moving_balance(NONE, zeta, 40.0);
        println!(
            "crane6, six motions and hoisting, zeta = {zeta}, 40 s: worst relative energy balance error {err:.3e}"
        );
        assert!(
            err <= BALANCE_TOLERANCE,
            "zeta {zeta}: relative error {err:e}"
        );
    }
}

#[test]
fn moving_ship_energy_balance_catches_wrong_terms() {
    let wrong: [(&str, Edit); 8] = [
        ("damping dropped", drop_damping),
        (
            "hoisting term 2 m_p l l' theta' of row 1 dropped",
            drop_hoisting_theta,
        ),
        (
            "hoisting term m_p l'' sin(theta) cos(chi) cos(phi) of row 0 dropped",
            drop_hoisting_trolley,
        ),
        (
            "surge term -m_p l cos(theta) x_s'' cos(delta) of row 2 dropped",
            drop_surge_delta,
        ),
        (
            "yaw term (m_t + m_p) x chi'' cos(phi) cos(psi) of row 0 dropped",
            drop_yaw_trolley,
        ),
        ("excitation row 0 * (1 + 1e-4)", nudge_excitation_0),
        ("excitation row 1 * (1 + 1e-4)", nudge_excitation_1),
        ("excitation row 2 * (1 + 1e-4)", nudge_excitation_2),
    ];
    for (name, edit) in wrong {
        let err = moving_balance(Some(edit), 0.05, 10.0);
        println!("{name}: worst relative balance error {err:.3e} over 10 s");
        assert!(
            err > 100.0 * BALANCE_TOLERANCE,
            "{name}: error {err:e} not detected"
        );
    }
}

#[test]
fn held_trolley_swing_is_the_damped_linear_pendulum() {
    // theta'' + 2 zeta w theta' + w^2 theta = 0 with w^2 = g/l, from theta(0) = a, theta'(0)
    // = 0: theta = a e^(-zeta w t) (cos(w_d t) + zeta w / w_d sin(w_d t)), w_d = w sqrt(1 -
    // zeta^2). The swing of 0.01 rad is linear to O(a^2): the frequency shifts by a^2/16,
    // 6e-6 of w, a phase of 2e-4 rad after 30 s; the error bound 1e-3 a leaves room for it
    // and for nothing else (the damping off by 1 % gives 3.7e-3 a, near t = 1/(zeta w)).
    let mut model = params(0.0);
    let l = 8.0;
    let zeta = 0.05;
    model.b = damping_for(zeta, model.m_p, l, model.g);
    let w = (model.g / l).sqrt();
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let a = 0.01;
    let exact =
        |t: f64| a * (-zeta * w * t).exp() * ((wd * t).cos() + zeta * w / wd * (wd * t).sin());
    let s = crane6::Prescribed {
        l,
        ..crane6::Prescribed::default()
    };
    let slots = |s: &crane6::Prescribed| -> Vec<f64> {
        let p = prescribed6(s);
        let h = p.hoist.expect("hoist");
        p.ship
            .channels()
            .iter()
            .flat_map(|c| [c.0, c.1, c.2])
            .chain([h.l, h.l_d, h.l_dd])
            .collect()
    };
    let run = |b: f64| {
        let model = crane6::Params { b, ..model };
        let mut worst = 0.0f64;
        Tableau::dopri5().integrate(
            |_, y| {
                let q = [3.0, y[0], y[1]];
                let qd = [0.0, y[2], y[3]];
                let mut qdd = [0.0; 3];
                model
                    .accelerations_held(
                        &q,
                        &qd,
                        &slots(&s),
                        &[0.0],
                        &[true, false, false],
                        &mut qdd,
                    )
                    .expect("regular state");
                assert_eq!(qdd[0], 0.0);
                DVector::from_vec(vec![y[2], y[3], qdd[1], qdd[2]])
            },
            0.0,
            DVector::from_vec(vec![a, 0.0, 0.0, 0.0]),
            0.01,
            3000,
            |t, y| worst = worst.max((y[0] - exact(t)).abs()),
        );
        worst / a
    };
    let err = run(model.b);
    let off = run(model.b * 1.01);
    println!(
        "held crane6, zeta = 0.05, 0.01 rad, 30 s: worst |theta - damped linear pendulum| = {err:.2e} of the amplitude ({off:.2e} with b 1 % off)"
    );
    assert!(
        err <= 1e-3,
        "theta departs from the damped pendulum by {err:e} of a"
    );
    assert!(
        off > 1e-3,
        "a 1 % error in the damping went unseen: {off:e}"
    );
}
