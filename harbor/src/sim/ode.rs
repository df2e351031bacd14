//! Integrators for `y' = f(t, y)` on a state of any dimension.
//!
//! Two methods, chosen by the caller through [`Method`]:
//! - [`Method::Rk4`]: the classical fourth-order Runge-Kutta method with a fixed step;
//! - [`Method::DormandPrince`]: the embedded Dormand-Prince 5(4) pair (the method of
//!   MATLAB's `ode45`), local extrapolation (the fifth-order solution is kept), first same as
//!   last, and a PI-free step-size controller
//!   `h_new = h * clamp(0.9 * err^(-1/5), 0.2, 5)` on the error norm
//!   `err = sqrt(mean_i (e_i / (atol + rtol * max(|y_i|, |y_new,i|)))^2)`.
//!
//! Both report the state at the output times `t0 + k * dt_out`, `k = 0..=n`, exactly: the
//! adaptive method shortens the step that would jump over an output time. A model error, a
//! state that stops being finite, a step that the system refuses ([`OdeSystem::accept`]: a
//! singularity crossed between two steps), a step size that collapses or a step count beyond
//! [`MAX_STEPS`] ends the run with an [`IntegrationError`] that carries the time at which it
//! happened. The working vectors are allocated once per run.

use std::fmt;

/// Steps beyond which a run is refused (before it starts, for fixed steps) or stopped (for
/// the adaptive method): 1e8 steps are minutes of computing for the crane.
pub const MAX_STEPS: f64 = 1e8;

/// A system of first-order equations `y' = f(t, y)`.
pub trait OdeSystem {
    /// The error the right-hand side can report (a singular mass matrix, for one).
    type Error: fmt::Display;
    /// The dimension of y.
    fn dimension(&self) -> usize;
    /// `f(t, y)` into `dy`.
    fn derivative(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Self::Error>;
    /// Called with every accepted step's end `(t, y)`, the initial state included: an error
    /// stops the run there (a regularity condition that changed sign, say).
    fn accept(&mut self, _t: f64, _y: &[f64]) -> Result<(), Self::Error> {
        Ok(())
    }
    /// The name of state component `i`, for error messages.
    fn component_name(&self, i: usize) -> String {
        format!("y[{i}]")
    }
}

/// The integration method and its settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// Classical Runge-Kutta, fixed step `step` (s).
    Rk4 { step: f64 },
    /// Dormand-Prince 5(4) with error control.
    DormandPrince {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
        /// Largest step allowed (s).
        max_step: f64,
    },
}

impl Method {
    /// The name used in scenarios and reports.
    pub fn name(&self) -> &'static str {
        match self {
            Method::Rk4 { .. } => "rk4",
            Method::DormandPrince { .. } => "dopri5",
        }
    }
}

/// Why a run ended early, and when.
#[derive(Clone, Debug, PartialEq)]
pub enum IntegrationError<E> {
    /// The right-hand side, or the check of an accepted step, reported an error at time `t`
    /// with the state `y`.
    Model { t: f64, y: Vec<f64>, source: E },
    /// State component `name` became `value` (NaN, infinite) at time `t`.
    Diverged { t: f64, name: String, value: f64 },
    /// The adaptive step fell to `h` at time `t`: the solution is too stiff or singular.
    StepSizeUnderflow { t: f64, h: f64, y: Vec<f64> },
    /// The run would take (or took) more than [`MAX_STEPS`] steps.
    TooManySteps { t: f64, steps: f64 },
    /// The settings cannot be used (a step that is not positive, say).
    BadSettings(String),
    /// The observer of the output failed (a full disk, a closed pipe).
    Output(String),
}

impl<E: fmt::Display> fmt::Display for IntegrationError<E> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Model { t, source, .. } => write!(f, "at t = {t:.6} s: {source}"),
            Self::Diverged { t, name, value } => {
                write!(
                    f,
                    "at t = {t:.6} s: the state diverged ({name} = {value:e})"
                )
            }
            Self::StepSizeUnderflow { t, h, .. } => write!(
                f,
                "at t = {t:.6} s: the adaptive step fell to {h:e} s (stiff or singular state)"
            ),
            Self::TooManySteps { t, steps } => write!(
                f,
                "at t = {t:.6} s: {steps:.3e} steps, beyond the limit of {MAX_STEPS:.0e}"
            ),
            Self::BadSettings(msg) => write!(f, "integrator settings: {msg}"),
            Self::Output(msg) => write!(f, "output: {msg}"),
        }
    }
}

impl<E: fmt::Debug + fmt::Display> std::error::Error for IntegrationError<E> {}

/// What a run cost.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Steps taken (accepted).
    pub steps: usize,
    /// Steps rejected by the error control (always 0 for RK4).
    pub rejected: usize,
    /// Evaluations of the right-hand side.
    pub evaluations: usize,
}

/// Number of output intervals `n` with `t0 + n * dt_out = t_end`, or an error when `dt_out`
/// does not divide the span (to 1e-9 relative).
pub fn output_count(t0: f64, t_end: f64, dt_out: f64) -> Result<usize, String> {
    if !(dt_out.is_finite() && dt_out > 0.0) {
        return Err(format!("output interval must be positive, got {dt_out:e}"));
    }
    let span = t_end - t0;
    if !(span.is_finite() && span >= 0.0) {
        return Err(format!("end time {t_end:e} is before start time {t0:e}"));
    }
    let n = (span / dt_out).round();
    if (n * dt_out - span).abs() > 1e-9 * span.max(dt_out) {
        return Err(format!(
            "output interval {dt_out} s does not divide the duration {span} s"
        ));
    }
    Ok(n as usize)
}

/// The working vectors of one run.
struct Work {
    k: [Vec<f64>; 7],
    tmp: Vec<f64>,
}

impl Work {
    fn new(n: usize) -> Work {
        Work {
            k: std::array::from_fn(|_| vec![0.0; n]),
            tmp: vec![0.0; n],
        }
    }
}

/// `out = y + h sum c_j k_j`.
fn axpy(out: &mut [f64], y: &[f64], h: f64, terms: &[(f64, &[f64])]) {
    out.copy_from_slice(y);
    for (c, k) in terms {
        for (o, ki) in out.iter_mut().zip(k.iter()) {
            *o += h * c * ki;
        }
    }
}

fn check_finite<S: OdeSystem>(
    sys: &S,
    t: f64,
    y: &[f64],
) -> Result<(), IntegrationError<S::Error>> {
    match y.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(IntegrationError::Diverged {
            t,
            name: sys.component_name(i),
            value: y[i],
        }),
    }
}

fn eval<S: OdeSystem>(
    sys: &mut S,
    t: f64,
    y: &[f64],
    dy: &mut [f64],
    stats: &mut Stats,
) -> Result<(), IntegrationError<S::Error>> {
    stats.evaluations += 1;
    sys.derivative(t, y, dy)
        .map_err(|source| IntegrationError::Model {
            t,
            y: y.to_vec(),
            source,
        })?;
    if let Some(i) = dy.iter().position(|v| !v.is_finite()) {
        return Err(IntegrationError::Diverged {
            t,
            name: format!("d/dt {}", sys.component_name(i)),
            value: dy[i],
        });
    }
    Ok(())
}

fn accept<S: OdeSystem>(sys: &mut S, t: f64, y: &[f64]) -> Result<(), IntegrationError<S::Error>> {
    check_finite(sys, t, y)?;
    sys.accept(t, y).map_err(|source| IntegrationError::Model {
        t,
        y: y.to_vec(),
        source,
    })
}

/// One classical Runge-Kutta step of size `h` from `(t, y)`, in place.
fn rk4_step<S: OdeSystem>(
    sys: &mut S,
    t: f64,
    y: &mut [f64],
    h: f64,
    w: &mut Work,
    stats: &mut Stats,
) -> Result<(), IntegrationError<S::Error>> {
    let [k1, k2, k3, k4, ..] = &mut w.k;
    eval(sys, t, y, k1, stats)?;
    axpy(&mut w.tmp, y, h, &[(0.5, k1)]);
    eval(sys, t + 0.5 * h, &w.tmp, k2, stats)?;
    axpy(&mut w.tmp, y, h, &[(0.5, k2)]);
    eval(sys, t + 0.5 * h, &w.tmp, k3, stats)?;
    axpy(&mut w.tmp, y, h, &[(1.0, k3)]);
    eval(sys, t + h, &w.tmp, k4, stats)?;
    stats.steps += 1;
    for i in 0..y.len() {
        y[i] += h * (k1[i] / 6.0 + k2[i] / 3.0 + k3[i] / 3.0 + k4[i] / 6.0);
    }
    Ok(())
}

/// Integrates from `(t0, y0)` to `t0 + n_out * dt_out` and calls `observe(sys, k, t, y)` at
/// every output time `t = t0 + k dt_out`, the initial one included; an error of `observe` (a
/// full disk, say) ends the run. For [`Method::Rk4`] the step must divide `dt_out`, and a run of
/// more than [`MAX_STEPS`] steps is refused before it starts.
pub fn integrate<S: OdeSystem, O: FnMut(&mut S, usize, f64, &[f64]) -> Result<(), String>>(
    sys: &mut S,
    t0: f64,
    y0: &[f64],
    dt_out: f64,
    n_out: usize,
    method: Method,
    mut observe: O,
) -> Result<Stats, IntegrationError<S::Error>> {
    let mut stats = Stats::default();
    if y0.len() != sys.dimension() {
        return Err(IntegrationError::BadSettings(format!(
            "the initial state has {} components, the system {}",
            y0.len(),
            sys.dimension()
        )));
    }
    if !(dt_out.is_finite() && dt_out > 0.0) {
        return Err(IntegrationError::BadSettings(format!(
            "output interval must be positive, got {dt_out:e}"
        )));
    }
    accept(sys, t0, y0)?;
    let observed = |r: Result<(), String>| r.map_err(IntegrationError::Output);
    observed(observe(sys, 0, t0, y0))?;
    let mut w = Work::new(y0.len());
    let mut y = y0.to_vec();
    match method {
        Method::Rk4 { step } => {
            if !(step.is_finite() && step > 0.0) {
                return Err(IntegrationError::BadSettings(format!(
                    "RK4 step must be positive, got {step:e}"
                )));
            }
            let per_out = (dt_out / step).round();
            if per_out < 1.0 || (per_out * step - dt_out).abs() > 1e-9 * dt_out {
                return Err(IntegrationError::BadSettings(format!(
                    "the output interval {dt_out} s is not a whole number of RK4 steps of {step} s"
                )));
            }
            let total = per_out * n_out as f64;
            if total > MAX_STEPS {
                return Err(IntegrationError::TooManySteps {
                    t: t0,
                    steps: total,
                });
            }
            let per_out = per_out as usize;
            let mut k_total = 0usize;
            for k in 1..=n_out {
                for _ in 0..per_out {
                    // t from the step count, not by summing h: no drift over long runs.
                    let t = t0 + k_total as f64 * step;
                    rk4_step(sys, t, &mut y, step, &mut w, &mut stats)?;
                    k_total += 1;
                    accept(sys, t0 + k_total as f64 * step, &y)?;
                }
                observed(observe(sys, k, t0 + k as f64 * dt_out, &y))?;
            }
        }
        Method::DormandPrince {
            rtol,
            atol,
            max_step,
        } => {
            if !(rtol > 0.0 && atol > 0.0 && rtol.is_finite() && atol.is_finite()) {
                return Err(IntegrationError::BadSettings(format!(
                    "tolerances must be positive, got rtol = {rtol:e}, atol = {atol:e}"
                )));
            }
            if !(max_step.is_finite() && max_step > 0.0) {
                return Err(IntegrationError::BadSettings(format!(
                    "max_step must be positive, got {max_step:e}"
                )));
            }
            dopri5(
                sys,
                t0,
                &mut y,
                dt_out,
                n_out,
                (rtol, atol, max_step),
                &mut observe,
                &mut w,
                &mut stats,
            )?;
        }
    }
    Ok(stats)
}

// Dormand-Prince 5(4) tableau.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error weights: fifth-order minus fourth-order coefficients.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

#[allow(clippy::too_many_arguments)]
fn dopri5<S: OdeSystem, O: FnMut(&mut S, usize, f64, &[f64]) -> Result<(), String>>(
    sys: &mut S,
    t0: f64,
    y: &mut Vec<f64>,
    dt_out: f64,
    n_out: usize,
    (rtol, atol, max_step): (f64, f64, f64),
    observe: &mut O,
    w: &mut Work,
    stats: &mut Stats,
) -> Result<(), IntegrationError<S::Error>> {
    let n = y.len();
    let mut t = t0;
    let mut y_new = vec![0.0; n];
    let [k1, k2, k3, k4, k5, k6, k7] = &mut w.k;
    let tmp = &mut w.tmp;
    eval(sys, t, y, k1, stats)?;
    // Initial step: a small fraction of the output interval, refined by the controller.
    let mut h = (0.01 * dt_out).min(max_step);
    for k in 1..=n_out {
        let t_target = t0 + k as f64 * dt_out;
        while t < t_target {
            if (stats.steps + stats.rejected) as f64 > MAX_STEPS {
                return Err(IntegrationError::TooManySteps {
                    t,
                    steps: (stats.steps + stats.rejected) as f64,
                });
            }
            let remaining = t_target - t;
            // Land exactly on the output time when the step would reach or pass it.
            let (h_try, lands) = if h >= remaining * (1.0 - 1e-12) {
                (remaining, true)
            } else {
                (h, false)
            };
            let h_min = 1e-12 * t.abs().max(1.0);
            if h_try < h_min && !lands {
                return Err(IntegrationError::StepSizeUnderflow {
                    t,
                    h: h_try,
                    y: y.clone(),
                });
            }
            axpy(tmp, y, h_try, &[(A21, k1)]);
            eval(sys, t + C2 * h_try, tmp, k2, stats)?;
            axpy(tmp, y, h_try, &[(A31, k1), (A32, k2)]);
            eval(sys, t + C3 * h_try, tmp, k3, stats)?;
            axpy(tmp, y, h_try, &[(A41, k1), (A42, k2), (A43, k3)]);
            eval(sys, t + C4 * h_try, tmp, k4, stats)?;
            axpy(tmp, y, h_try, &[(A51, k1), (A52, k2), (A53, k3), (A54, k4)]);
            eval(sys, t + C5 * h_try, tmp, k5, stats)?;
            axpy(
                tmp,
                y,
                h_try,
                &[(A61, k1), (A62, k2), (A63, k3), (A64, k4), (A65, k5)],
            );
            eval(sys, t + h_try, tmp, k6, stats)?;
            axpy(
                &mut y_new,
                y,
                h_try,
                &[(B1, k1), (B3, k3), (B4, k4), (B5, k5), (B6, k6)],
            );
            let t_new = if lands { t_target } else { t + h_try };
            eval(sys, t_new, &y_new, k7, stats)?;
            let mut sum = 0.0;
            for i in 0..n {
                let e = h_try
                    * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
                let scale = atol + rtol * y[i].abs().max(y_new[i].abs());
                sum += (e / scale).powi(2);
            }
            let err = (sum / n as f64).sqrt();
            if !err.is_finite() {
                return Err(IntegrationError::Diverged {
                    t,
                    name: "local error estimate".into(),
                    value: err,
                });
            }
            let factor = if err == 0.0 {
                5.0
            } else {
                (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
            };
            if err <= 1.0 {
                stats.steps += 1;
                t = t_new;
                std::mem::swap(y, &mut y_new);
                std::mem::swap(k1, k7);
                accept(sys, t, y)?;
                // A step shortened to land on an output time does not shrink the next one.
                let h_next = h_try * factor;
                h = if lands { h.max(h_next) } else { h_next }.min(max_step);
            } else {
                stats.rejected += 1;
                h = (h_try * factor.min(1.0)).min(max_step);
                if h < h_min {
                    return Err(IntegrationError::StepSizeUnderflow { t, h, y: y.clone() });
                }
            }
        }
        observe(sys, k, t_target, y).map_err(IntegrationError::Output)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Harmonic oscillator y'' = -w^2 y: exact solution cos(w t).
    struct Oscillator {
        w: f64,
    }
    impl OdeSystem for Oscillator {
        type Error = String;
        fn dimension(&self) -> usize {
            2
        }
        fn derivative(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), String> {
            dy[0] = y[1];
            dy[1] = -self.w * self.w * y[0];
            Ok(())
        }
    }

    /// y' = y^2, y(0) = 1: blows up at t = 1.
    struct BlowUp;
    impl OdeSystem for BlowUp {
        type Error = String;
        fn dimension(&self) -> usize {
            1
        }
        fn derivative(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), String> {
            dy[0] = y[0] * y[0];
            Ok(())
        }
    }

    fn rk4_error(step: f64) -> f64 {
        let mut sys = Oscillator { w: 2.0 };
        let mut last = [0.0; 2];
        integrate(
            &mut sys,
            0.0,
            &[1.0, 0.0],
            1.0,
            2,
            Method::Rk4 { step },
            |_, _, _, y| {
                last = [y[0], y[1]];
                Ok(())
            },
        )
        .unwrap();
        (last[0] - (2.0f64 * 2.0).cos()).abs()
    }

    #[test]
    fn rk4_is_fourth_order() {
        let e1 = rk4_error(0.05);
        let e2 = rk4_error(0.025);
        let order = (e1 / e2).log2();
        assert!((order - 4.0).abs() < 0.15, "observed order {order}");
    }

    #[test]
    fn rk4_hits_output_times_and_rejects_bad_step() {
        let mut sys = Oscillator { w: 1.0 };
        let mut times = Vec::new();
        integrate(
            &mut sys,
            0.0,
            &[1.0, 0.0],
            0.1,
            3,
            Method::Rk4 { step: 0.01 },
            |_, _, t, _| {
                times.push(t);
                Ok(())
            },
        )
        .unwrap();
        assert_eq!(times, vec![0.0, 0.1, 0.2, 0.30000000000000004]);
        let r = integrate(
            &mut sys,
            0.0,
            &[1.0, 0.0],
            0.1,
            3,
            Method::Rk4 { step: 0.03 },
            |_, _, _, _| Ok(()),
        );
        assert!(matches!(r, Err(IntegrationError::BadSettings(_))));
    }

    #[test]
    fn dopri5_meets_tolerance_and_error_scales_with_it() {
        let run = |rtol: f64| {
            let mut sys = Oscillator { w: 2.0 };
            let mut worst: f64 = 0.0;
            let stats = integrate(
                &mut sys,
                0.0,
                &[1.0, 0.0],
                0.5,
                20,
                Method::DormandPrince {
                    rtol,
                    atol: rtol * 1e-3,
                    max_step: 1.0,
                },
                |_, _, t, y| {
                    worst = worst.max((y[0] - (2.0 * t).cos()).abs());
                    Ok(())
                },
            )
            .unwrap();
            (worst, stats)
        };
        let (e_loose, s_loose) = run(1e-5);
        let (e_tight, s_tight) = run(1e-9);
        assert!(e_loose < 1e-3, "{e_loose}");
        assert!(e_tight < 1e-7, "{e_tight}");
        assert!(e_tight < e_loose / 100.0);
        assert!(s_tight.steps > s_loose.steps);
        // Fifth order: steps grow like tol^(-1/5), so 4 decades cost about 10^(4/5) = 6.3x.
        let ratio = s_tight.steps as f64 / s_loose.steps as f64;
        assert!((3.0..12.0).contains(&ratio), "step ratio {ratio}");
    }

    #[test]
    fn blow_up_ends_with_the_time() {
        let mut sys = BlowUp;
        let r = integrate(
            &mut sys,
            0.0,
            &[1.0],
            0.1,
            20,
            Method::DormandPrince {
                rtol: 1e-8,
                atol: 1e-8,
                max_step: 0.1,
            },
            |_, _, _, _| Ok(()),
        );
        match r {
            Err(IntegrationError::StepSizeUnderflow { t, .. })
            | Err(IntegrationError::Diverged { t, .. }) => {
                assert!((t - 1.0).abs() < 1e-2, "ended at {t}")
            }
            other => panic!("expected a divergence near t = 1, got {other:?}"),
        }
        let mut sys = BlowUp;
        let r = integrate(
            &mut sys,
            0.0,
            &[1.0],
            0.1,
            20,
            Method::Rk4 { step: 0.1 },
            |_, _, _, _| Ok(()),
        );
        match r {
            Err(IntegrationError::Diverged { t, .. }) => assert!(t > 0.9 && t < 2.0, "{t}"),
            other => panic!("expected divergence, got {other:?}"),
        }
    }

    #[test]
    fn model_errors_carry_the_time() {
        struct Fails;
        impl OdeSystem for Fails {
            type Error = String;
            fn dimension(&self) -> usize {
                1
            }
            fn derivative(&mut self, t: f64, _y: &[f64], dy: &mut [f64]) -> Result<(), String> {
                if t > 0.25 {
                    Err("singular".into())
                } else {
                    dy[0] = 1.0;
                    Ok(())
                }
            }
        }
        let r = integrate(
            &mut Fails,
            0.0,
            &[0.0],
            0.1,
            5,
            Method::Rk4 { step: 0.05 },
            |_, _, _, _| Ok(()),
        );
        match r {
            Err(IntegrationError::Model { t, source, .. }) => {
                assert_eq!(source, "singular");
                assert!((t - 0.275).abs() < 1e-12, "{t}");
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn output_count_checks_divisibility() {
        assert_eq!(output_count(0.0, 600.0, 0.01), Ok(60000));
        assert!(output_count(0.0, 1.0, 0.3).is_err());
        assert!(output_count(0.0, 1.0, 0.0).is_err());
    }
}
