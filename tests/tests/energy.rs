//! Energy along integrated trajectories of the generated `accelerations`.
//!
//! * Calm water (ship still, `f_y = 0`): `T + U` (the oracle's) is a constant of the motion;
//!   its drift, relative to the energy of the motion above the rest state, must be at most
//!   `1e-8` over 100 s and shrink with the step at the integrator's order.
//! * Ship moving: the energy function `h = q'.dL/dq' - L` obeys
//!   `dh/dt = -dL/dt|explicit + f.q'`. Both sides are integrated along the trajectory (the
//!   right side as an extra state of the same integrator) and must agree. This checks the
//!   ship excitation terms, which the calm test cannot see. It cannot see errors that do no
//!   work (terms `G(q, s) q'` with `G` skew-symmetric): those are left to the row-by-row
//!   comparison in `equations.rs`.

mod support;

use crane::Prescribed as ShipMotion;
use harbor_eom::{crane, crane_held};
use harbor_tests::integrate::Tableau;
use harbor_tests::ship::SineShip;
use harbor_tests::{Crane, Prescribed, ShipState};
use nalgebra::{DVector, Vector2, Vector3};
use support::*;

/// Accelerations of the free-trolley model: the generated ones, or a corrupted copy.
type Accel =
    fn(&crane::Params, &Vector3<f64>, &Vector3<f64>, &ShipMotion, &crane::Inputs) -> Vector3<f64>;

fn generated(
    p: &crane::Params,
    q: &Vector3<f64>,
    qd: &Vector3<f64>,
    s: &ShipMotion,
    u: &crane::Inputs,
) -> Vector3<f64> {
    crane::accelerations(p, q, qd, s, u).expect("regular state")
}

const DROP: u8 = 0;
const FLIP: u8 = 1;
/// Scale by `1 + 1e-4`: a small term's worth of error.
const NUDGE: u8 = 2;

/// Accelerations with one part of `c` (0 coriolis, 1 gravity, 2 ship excitation) changed in
/// one row as `EDIT` says: `M^-1 (f - c')`.
fn corrupted<const PART: usize, const ROW: usize, const EDIT: u8>(
    p: &crane::Params,
    q: &Vector3<f64>,
    qd: &Vector3<f64>,
    s: &ShipMotion,
    u: &crane::Inputs,
) -> Vector3<f64> {
    let mut parts = [
        crane::coriolis(p, q, qd, s),
        crane::gravity(p, q, s),
        crane::excitation(p, q, qd, s),
    ];
    parts[PART][ROW] *= match EDIT {
        DROP => 0.0,
        FLIP => -1.0,
        _ => 1.0 + 1e-4,
    };
    let c = parts[0] + parts[1] + parts[2];
    let m = crane::mass_matrix(p, q, s);
    m.cholesky()
        .expect("regular state")
        .solve(&(crane::generalized_forces(u) - c))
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

/// Largest `|E(t) - E(0)|` over 100 s of calm water, divided by `E(0) - E_rest`.
fn calm_drift(tab: &Tableau, dt: f64, seconds: f64, accel: Accel) -> f64 {
    let p = crane::Params::default();
    let o = oracle(&p);
    let still: Prescribed = ShipState::default().into();
    let energy = |y: &DVector<f64>| {
        let (q, qd) = split3(y);
        o.kinetic_energy(&dv3(&q), &dv3(&qd), &still) + o.potential_energy(&dv3(&q), &still)
    };
    let y0 = swing();
    let e0 = energy(&y0);
    let rest = o.potential_energy(&DVector::from_vec(vec![y0[0], 0.0, 0.0]), &still);
    let u = crane::Inputs::default();
    let s = ShipMotion::default();
    let mut worst = 0.0f64;
    let steps = (seconds / dt).round() as usize;
    tab.integrate(
        |_, y| {
            let (q, qd) = split3(y);
            let a = accel(&p, &q, &qd, &s, &u);
            DVector::from_vec(vec![qd[0], qd[1], qd[2], a[0], a[1], a[2]])
        },
        0.0,
        y0,
        dt,
        steps,
        |_, y| worst = worst.max((energy(y) - e0).abs()),
    );
    worst / (e0 - rest)
}

#[test]
fn calm_water_energy_is_conserved() {
    let drift = calm_drift(&Tableau::dopri5(), 0.01, 100.0, generated);
    println!(
        "free trolley, Dormand-Prince 5, dt = 0.01 s, 100 s: relative energy drift {drift:.3e}"
    );
    assert!(drift <= 1e-8, "relative drift {drift:e}");
}

#[test]
fn held_calm_water_energy_is_conserved() {
    let p = crane_held::Params {
        y: 2.0,
        ..crane_held::Params::default()
    };
    let o = held_oracle(&p);
    let still: Prescribed = ShipState::default().into();
    let energy = |y: &DVector<f64>| {
        let (q, qd) = (y.rows(0, 2).into_owned(), y.rows(2, 2).into_owned());
        o.kinetic_energy(&q, &qd, &still) + o.potential_energy(&q, &still)
    };
    let y0 = DVector::from_vec(vec![0.5, -0.3, 0.2, 0.4]);
    let (e0, rest) = (energy(&y0), o.potential_energy(&DVector::zeros(2), &still));
    let mut worst = 0.0f64;
    let s = ShipMotion::default();
    Tableau::dopri5().integrate(
        |_, y| {
            let q = Vector2::new(y[0], y[1]);
            let qd = Vector2::new(y[2], y[3]);
            let a = crane_held::accelerations(&p, &q, &qd, &held_s(&s)).expect("regular state");
            DVector::from_vec(vec![qd[0], qd[1], a[0], a[1]])
        },
        0.0,
        y0,
        0.01,
        10_000,
        |_, y| worst = worst.max((energy(y) - e0).abs()),
    );
    let drift = worst / (e0 - rest);
    println!(
        "held trolley, Dormand-Prince 5, dt = 0.01 s, 100 s: relative energy drift {drift:.3e}"
    );
    assert!(drift <= 1e-8, "relative drift {drift:e}");
}

/// The order at which the energy drift of a near-linear oscillation shrinks. A method of
/// order `p` has `|R(iz)|^2 = 1 + O(z^(p+1))` for its stability function `R`; `|R(iz)|^2` is
/// even in `z`, so for even `p` the first nonzero term is `z^(p+2)`. The energy lost per
/// step is then `O(dt^(p+2))` and the secular drift over a fixed time `O(dt^(p+1))`: 5 for
/// RK4 (`|R(iz)|^2 = 1 - z^6/72 + ...`), 5 for Dormand-Prince 5. The swing of 30 deg is close
/// enough to linear for this to show (measured: 4.94 and 5.01; at larger amplitudes or
/// smaller steps RK4 tends towards 4 as the nonlinear `dt^4` part takes over).
fn drift_order(tab: &Tableau) -> f64 {
    let p = tab.order as f64;
    if tab.order.is_multiple_of(2) {
        p + 1.0
    } else {
        p
    }
}

#[test]
fn energy_drift_shrinks_at_the_integrators_order() {
    for tab in [Tableau::rk4(), Tableau::dopri5()] {
        let dt = 0.02;
        let coarse = calm_drift(&tab, dt, 100.0, generated);
        let fine = calm_drift(&tab, dt / 2.0, 100.0, generated);
        let order = (coarse / fine).log2();
        println!(
            "{} (order {}): drift {coarse:.3e} at dt = {dt} s, {fine:.3e} at dt = {} s: observed drift order {order:.2}, expected {}",
            tab.name,
            tab.order,
            dt / 2.0,
            drift_order(&tab)
        );
        assert!(
            (order - drift_order(&tab)).abs() <= 0.3,
            "{}: observed order {order}",
            tab.name
        );
    }
}

#[test]
fn calm_water_catches_wrong_coriolis_terms() {
    // the calm test itself can fail: a coriolis row with a wrong sign or dropped breaks
    // conservation by far more than the bound
    let wrong: [(&str, Accel); 3] = [
        ("coriolis row 0 flipped", corrupted::<0, 0, FLIP>),
        ("coriolis row 1 dropped", corrupted::<0, 1, DROP>),
        ("coriolis row 2 flipped", corrupted::<0, 2, FLIP>),
    ];
    for (name, accel) in wrong {
        let drift = calm_drift(&Tableau::dopri5(), 0.01, 20.0, accel);
        println!("{name}: relative energy drift {drift:.3e} over 20 s");
        assert!(drift > 1e-5, "{name}: drift {drift:e} not detected");
    }
}

/// Integrates the free crane on a moving ship with a trolley force for `seconds` and returns
/// the worst `|h(t) - h(0) - W(t)|` over whole seconds, relative to `A(t)`, where
/// `W = int (-dL/dt|explicit + f.q') dt` and `A = int (|dL/dt|explicit| + |f.q'|) dt`.
fn balance_error(accel: Accel, seconds: f64) -> f64 {
    let p = crane::Params::default();
    let o: Crane = oracle(&p);
    let sea = SineShip::example();
    let force = |t: f64| crane::Inputs {
        f_y: 5000.0 * (0.7 * t).sin(),
    };
    let power = |t: f64, y: &DVector<f64>| {
        let (q, qd) = split3(y);
        let explicit = o.lagrangian_explicit_rate(&dv3(&q), &dv3(&qd), &sea.at(t).into());
        (-explicit, force(t).f_y * qd[0])
    };
    let h = |t: f64, y: &DVector<f64>| {
        let (q, qd) = split3(y);
        o.energy_function(&dv3(&q), &dv3(&qd), &sea.at(t).into())
    };
    let mut y0 = swing();
    y0 = y0.push(0.0).push(0.0);
    let h0 = h(0.0, &y0);
    let dt: f64 = 0.01;
    let per_second = (1.0 / dt).round() as usize;
    let mut worst = 0.0f64;
    let mut n = 0usize;
    Tableau::dopri5().integrate(
        |t, y| {
            let (q, qd) = split3(y);
            let a = accel(&p, &q, &qd, &ship_motion(&sea.at(t)), &force(t));
            let (work, input) = power(t, y);
            DVector::from_vec(vec![
                qd[0],
                qd[1],
                qd[2],
                a[0],
                a[1],
                a[2],
                work + input,
                work.abs() + input.abs(),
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

/// Tolerance of the energy balance, relative to the integrated power `A`: the integration
/// error of Dormand-Prince 5 at 0.01 s and the oracle's difference errors are both far below
/// it (measured worst over 40 s: 1.4e-11).
const BALANCE_TOLERANCE: f64 = 1e-9;

#[test]
fn moving_ship_energy_balance_holds() {
    let err = balance_error(generated, 40.0);
    println!("energy balance on a moving ship over 40 s: worst relative error {err:.3e}");
    assert!(err <= BALANCE_TOLERANCE, "relative error {err:e}");
}

#[test]
fn moving_ship_energy_balance_catches_wrong_excitation() {
    let wrong: [(&str, Accel); 7] = [
        ("ship excitation row 0 dropped", corrupted::<2, 0, DROP>),
        ("ship excitation row 1 flipped", corrupted::<2, 1, FLIP>),
        ("ship excitation row 2 dropped", corrupted::<2, 2, DROP>),
        ("gravity row 2 flipped", corrupted::<1, 2, FLIP>),
        (
            "ship excitation row 0 * (1 + 1e-4)",
            corrupted::<2, 0, NUDGE>,
        ),
        (
            "ship excitation row 1 * (1 + 1e-4)",
            corrupted::<2, 1, NUDGE>,
        ),
        (
            "ship excitation row 2 * (1 + 1e-4)",
            corrupted::<2, 2, NUDGE>,
        ),
    ];
    for (name, accel) in wrong {
        let err = balance_error(accel, 10.0);
        println!("{name}: worst relative balance error {err:.3e} over 10 s");
        assert!(
            err > 100.0 * BALANCE_TOLERANCE,
            "{name}: error {err:e} not detected"
        );
    }
}
