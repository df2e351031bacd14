//! From a [`Scenario`] to a recorded run: sea, vessel, ship motion, integration, summary.

use super::ode::{self, Method};
use super::run::{CraneEquations, CraneSystem, Direct, Record, RunError, Stepped, TrolleyLaw};
use crate::config::{MethodName, RaoSource, Scenario, TrolleyMode};
use crate::sea::{SeaSpec, Spectrum, WaveField};
use crate::ship::{BuiltinVessel, RaoTable, ShipMotionSource, Vessel};

/// Loads the vessel named by the scenario.
pub fn load_vessel(rao: &RaoSource) -> Result<Vessel, String> {
    match rao {
        RaoSource::Builtin => Ok(Vessel::Builtin(BuiltinVessel::new().into())),
        RaoSource::Wamit(path) => RaoTable::from_file(path)
            .map(|t| Vessel::Wamit(t.into()))
            .map_err(|e| format!("vessel.rao: {e}")),
        RaoSource::WamitCoefficients(prefix) => RaoTable::from_coefficients(prefix)
            .map(|t| Vessel::Wamit(t.into()))
            .map_err(|e| format!("vessel.wamit: {e}")),
    }
}

/// The ship motion of the scenario's sea on `vessel`.
pub fn ship_motion(sc: &Scenario, vessel: &Vessel) -> Result<ShipMotionSource, String> {
    let spectrum =
        Spectrum::ittc(sc.sea.hs, sc.sea.mean_period()).map_err(|e| format!("sea: {e}"))?;
    let mut spec = SeaSpec::new(spectrum, sc.sea.heading, sc.sea.seed);
    spec.components = sc.sea.components;
    let waves = WaveField::generate(&spec).map_err(|e| format!("sea: {e}"))?;
    Ok(ShipMotionSource::new(&waves, vessel))
}

/// The integration method of the scenario.
pub fn method(sc: &Scenario) -> Method {
    match sc.simulation.method {
        MethodName::Rk4 => Method::Rk4 {
            step: sc.simulation.step,
        },
        MethodName::Dopri5 => Method::DormandPrince {
            rtol: sc.simulation.rtol,
            atol: sc.simulation.atol,
            max_step: sc.simulation.max_step,
        },
    }
}

/// The trolley law of the scenario.
pub fn trolley_law(sc: &Scenario) -> TrolleyLaw {
    match sc.trolley.mode {
        TrolleyMode::Free => TrolleyLaw::Free,
        TrolleyMode::Held => TrolleyLaw::Held,
        TrolleyMode::Pd => TrolleyLaw::Pd {
            set_point: sc.trolley.set_point,
            kp: sc.trolley.kp,
            kd: sc.trolley.kd,
        },
    }
}

/// Initial state `(y, theta, delta, y', theta', delta')` in SI units.
pub fn initial_state(sc: &Scenario) -> [f64; 6] {
    let i = &sc.initial;
    [
        sc.trolley.y0,
        i.theta.to_radians(),
        i.delta.to_radians(),
        if sc.trolley.mode == TrolleyMode::Held {
            0.0
        } else {
            i.y_rate
        },
        i.theta_rate.to_radians(),
        i.delta_rate.to_radians(),
    ]
}

/// Runs the scenario on a given ship motion. Fixed steps read the motion through the
/// recurrence cursor on the half-step grid; the adaptive method evaluates it directly.
pub fn run_on<E: CraneEquations>(
    sc: &Scenario,
    equations: &E,
    motion: &ShipMotionSource,
) -> Result<Record, RunError> {
    let dt = sc.output.interval;
    let n = ode::output_count(0.0, sc.simulation.duration, dt).map_err(|m| RunError {
        t: None,
        message: m,
    })?;
    let x0 = initial_state(sc);
    let law = trolley_law(sc);
    let m = method(sc);
    match m {
        Method::Rk4 { step } => {
            let mut sys = CraneSystem {
                equations,
                motion: Stepped::new(motion, 0.0, 0.5 * step),
                law,
            };
            super::run::simulate(&mut sys, x0, dt, n, m)
        }
        Method::DormandPrince { .. } => {
            let mut sys = CraneSystem {
                equations,
                motion: Direct(motion),
                law,
            };
            super::run::simulate(&mut sys, x0, dt, n, m)
        }
    }
}

/// One quantity of the summary, in display units (m, deg, m/s, deg/s).
#[derive(Clone, Debug, PartialEq)]
pub struct Stat {
    pub name: &'static str,
    pub unit: &'static str,
    pub rms: f64,
    pub max_abs: f64,
}

/// RMS and maximum magnitude of every recorded quantity.
pub fn summarize(record: &Record) -> Vec<Stat> {
    const UNITS: [(&str, &str, bool); 12] = [
        ("z", "m", false),
        ("phi", "deg", true),
        ("psi", "deg", true),
        ("y", "m", false),
        ("theta", "deg", true),
        ("delta", "deg", true),
        ("z_d", "m/s", false),
        ("phi_d", "deg/s", true),
        ("psi_d", "deg/s", true),
        ("y_d", "m/s", false),
        ("theta_d", "deg/s", true),
        ("delta_d", "deg/s", true),
    ];
    let n = record.rows.len().max(1) as f64;
    UNITS
        .iter()
        .enumerate()
        .map(|(k, &(name, unit, deg))| {
            let scale = if deg {
                180.0 / std::f64::consts::PI
            } else {
                1.0
            };
            let col = k + 1;
            let sum_sq: f64 = record.rows.iter().map(|r| r[col] * r[col]).sum();
            let max_abs = record.rows.iter().map(|r| r[col].abs()).fold(0.0, f64::max);
            Stat {
                name,
                unit,
                rms: scale * (sum_sq / n).sqrt(),
                max_abs: scale * max_abs,
            }
        })
        .collect()
}

/// The stat named `name`.
pub fn stat<'a>(stats: &'a [Stat], name: &str) -> &'a Stat {
    stats
        .iter()
        .find(|s| s.name == name)
        .expect("summarize() reports every column")
}
