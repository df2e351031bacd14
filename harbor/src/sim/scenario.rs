//! From a [`Scenario`] to a recorded run: the model with its parameters, the sea, the vessel,
//! the ship motion, the plant, the integration and the summary. Nothing here knows a model
//! by name: parameters, coordinates, inputs and prescribed motions are matched by what they
//! are called.

use super::hoist::Hoist;
use super::input::{Direct, Stepped};
use super::ode::{self, Method};
use super::plant::{Plant, ROPE_LENGTH};
use super::run::{Options, Record, RunError};
use crate::config::{ControlMode, HoistProfile, MethodName, RaoSource, Scenario, TrolleyMode};
use crate::control::{Controller, DriveLimits, Off, Pd, PdTerm};
use crate::sea::{SeaSpec, Spectrum, WaveField};
use crate::ship::{BuiltinVessel, RaoTable, ShipMotionSource, Vessel};
use harbor_eom::Model;

/// Loads the vessel named by the scenario.
pub fn load_vessel(rao: &RaoSource) -> Result<Vessel, String> {
    match rao {
        RaoSource::Builtin => Ok(Vessel::Builtin(BuiltinVessel::new().into())),
        RaoSource::Wamit(path) => RaoTable::from_file(path)
            .map(|t| Vessel::Wamit(Box::new(t)))
            .map_err(|e| format!("vessel.rao: {e}")),
        RaoSource::WamitCoefficients(prefix) => RaoTable::from_coefficients(prefix)
            .map(|t| Vessel::Wamit(Box::new(t)))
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

/// The sway damping b = 2 zeta m_p l^2 sqrt(g / l) of damping ratio `zeta`: the critical
/// damping of the small-angle pendulum of length l, scaled.
pub fn sway_damping(zeta: f64, m_p: f64, l: f64, g: f64) -> f64 {
    2.0 * zeta * m_p * l * l * (g / l).sqrt()
}

/// Everything of a run that does not depend on the sea: the model with its parameters, the
/// coordinates held, the rope, the initial state and the trolley law.
pub struct Setup {
    pub model: Box<dyn Model>,
    pub held: Vec<bool>,
    pub hoist: Hoist,
    pub x0: Vec<f64>,
    /// The trolley mode in effect.
    pub trolley: TrolleyMode,
}

fn index(names: &[harbor_eom::Quantity], name: &str) -> Option<usize> {
    names.iter().position(|q| q.name == name)
}

/// The scenario's model, parameters, held coordinates, rope and initial state, checked
/// against what the model is made of; errors name the setting and the model.
pub fn setup(sc: &Scenario) -> Result<Setup, String> {
    let c = &sc.crane;
    let mut model = harbor_eom::model(&c.model).ok_or_else(|| {
        format!(
            "crane.model = {:?}: not a model of the generated crate ({})",
            c.model,
            harbor_eom::MODELS.join(", ")
        )
    })?;
    let name = model.name();
    let params = model.parameters();
    let coords = model.coordinates();
    let has_param = |n: &str| index(params, n).is_some();
    let b = sway_damping(c.damping, c.m_p, c.l, c.g);
    if c.damping > 0.0 && !has_param("b") {
        return Err(format!(
            "crane.damping = {}: model `{name}` has no sway damping b (crane6 has)",
            c.damping
        ));
    }
    let trolley_coordinate = index(coords, "y");
    let trolley_param = has_param("y") && trolley_coordinate.is_none();
    let mode = match (sc.trolley.mode, trolley_coordinate, trolley_param) {
        (None, Some(_), _) => TrolleyMode::Free,
        (None, None, _) => TrolleyMode::Held,
        (Some(TrolleyMode::Held), _, _) => TrolleyMode::Held,
        (Some(m), None, _) => {
            return Err(format!(
                "trolley.mode = \"{m}\": model `{name}` holds the trolley (y is a parameter); \
                 use \"held\" or a model where the trolley moves (crane, crane6)"
            ));
        }
        (Some(m), Some(_), _) => m,
    };
    for q in params {
        let v = match q.name {
            "m_t" => Some(c.m_t),
            "m_g" => Some(c.m_g),
            "m_p" => Some(c.m_p),
            "h" => Some(c.h),
            "l" => Some(c.l),
            "x" => Some(c.x),
            "g" => Some(c.g),
            "b" => Some(b),
            "y" if trolley_param => Some(sc.trolley.y0),
            _ => None,
        };
        if let Some(v) = v {
            model.set_parameter(q.name, v).map_err(|e| e.to_string())?;
        }
    }
    let prescribes_l = model.prescribed().iter().any(|q| q.name == ROPE_LENGTH);
    let hoist = match sc.hoist.profile {
        HoistProfile::Constant => Hoist::Constant(c.l),
        HoistProfile::Move if !prescribes_l => {
            return Err(format!(
                "hoist.profile = \"move\": model `{name}` has a rope of constant length; \
                 hoisting needs a model that prescribes l (crane6)"
            ));
        }
        HoistProfile::Move => Hoist::moving(
            c.l,
            sc.hoist.to,
            sc.hoist.start,
            sc.hoist.speed,
            sc.hoist.accel,
        )?,
    };
    let n = coords.len();
    let mut held = vec![false; n];
    if mode == TrolleyMode::Held
        && let Some(i) = trolley_coordinate
    {
        held[i] = true;
    }
    if sc.control.mode == ControlMode::Held {
        for (_, c) in super::control::drive_pairs(&*model)? {
            held[c] = true;
        }
    }
    let mut x0 = vec![0.0; 2 * n];
    let i = &sc.initial;
    for (k, q) in coords.iter().enumerate() {
        let (v, rate) = match q.name {
            "y" => (sc.trolley.y0, i.y_rate),
            "x" => (c.x, 0.0),
            "theta" => (i.theta.to_radians(), i.theta_rate.to_radians()),
            "delta" => (i.delta.to_radians(), i.delta_rate.to_radians()),
            _ => (0.0, 0.0),
        };
        x0[k] = v;
        x0[n + k] = if held[k] { 0.0 } else { rate };
    }
    Ok(Setup {
        model,
        held,
        hoist,
        x0,
        trolley: mode,
    })
}

/// The scenario's controller on the ship motion `motion`: the `[control]` table's (held
/// drives, the travel servo, the LQR, see [`super::control`]), or else the trolley law: no
/// force, or the PD law on y.
pub fn controller(
    sc: &Scenario,
    setup: &Setup,
    motion: &ShipMotionSource,
) -> Result<Box<dyn Controller>, String> {
    let m = &*setup.model;
    let (n, nu) = (m.coordinates().len(), m.inputs().len());
    let names: Vec<&str> = m.inputs().iter().map(|q| q.name).collect();
    match sc.control.mode {
        ControlMode::None => {}
        ControlMode::Held => {
            return Ok(Box::new(Off {
                inputs: nu,
                states: 2 * n,
            }));
        }
        ControlMode::Pd | ControlMode::Lqr => {
            return super::control::controller(sc, setup, motion);
        }
    }
    match setup.trolley {
        TrolleyMode::Free | TrolleyMode::Held => Ok(Box::new(Off {
            inputs: nu,
            states: 2 * n,
        })),
        TrolleyMode::Pd => {
            let input = index(m.inputs(), "f_y").ok_or_else(|| {
                format!(
                    "trolley.mode = \"pd\": model `{}` has no trolley force f_y",
                    m.name()
                )
            })?;
            let coordinate = index(m.coordinates(), "y").expect("pd mode has the coordinate y");
            let t = &sc.trolley;
            let pd = Pd::new(
                n,
                vec![PdTerm {
                    input,
                    coordinate,
                    kp: t.kp,
                    kd: t.kd,
                    set_point: t.set_point,
                }],
                DriveLimits::unlimited(&names),
            )
            .map_err(|e| e.to_string())?;
            Ok(Box::new(pd))
        }
    }
}

/// Runs the scenario on a given ship motion. Fixed steps read the motion through the
/// recurrence cursor on the half-step grid; the adaptive method evaluates it directly.
pub fn run_on(
    sc: &Scenario,
    motion: &ShipMotionSource,
    opts: Options<'_>,
) -> Result<Record, RunError> {
    let setup = setup(sc).map_err(RunError::setup)?;
    let controller = controller(sc, &setup, motion).map_err(RunError::setup)?;
    run_setup(sc, &setup, controller, motion, opts)
}

/// Runs a prepared setup with `controller` on a ship motion.
pub fn run_setup<'a>(
    sc: &Scenario,
    setup: &'a Setup,
    controller: Box<dyn Controller + 'a>,
    motion: &ShipMotionSource,
    opts: Options<'_>,
) -> Result<Record, RunError> {
    let dt = sc.output.interval;
    let n = ode::output_count(0.0, sc.simulation.duration, dt).map_err(RunError::setup)?;
    let m = method(sc);
    let model = &*setup.model;
    let err = |e: super::plant::PlantError| RunError::setup(e.0);
    match m {
        Method::Rk4 { step } => {
            let mut plant = Plant::new(
                model,
                setup.held.clone(),
                Stepped::new(motion, 0.0, 0.5 * step),
                setup.hoist,
                controller,
            )
            .map_err(err)?
            .with_ship_modes(sc.vessel.motions.mask());
            super::run::simulate(&mut plant, &setup.x0, dt, n, m, opts)
        }
        Method::DormandPrince { .. } => {
            let mut plant = Plant::new(
                model,
                setup.held.clone(),
                Direct(motion),
                setup.hoist,
                controller,
            )
            .map_err(err)?
            .with_ship_modes(sc.vessel.motions.mask());
            super::run::simulate(&mut plant, &setup.x0, dt, n, m, opts)
        }
    }
}

/// One quantity of the summary, in display units (m, deg, m/s, deg/s).
#[derive(Clone, Debug, PartialEq)]
pub struct Stat {
    pub name: String,
    pub unit: String,
    pub rms: f64,
    pub max_abs: f64,
    /// RMS of the first and the second half of the run.
    pub rms_halves: [f64; 2],
}

/// RMS and maximum magnitude of every recorded quantity but time.
pub fn summarize(record: &Record) -> Vec<Stat> {
    record
        .channels
        .iter()
        .zip(&record.stats)
        .skip(1)
        .map(|(c, st)| {
            let k = c.display_scale();
            Stat {
                name: c.name.clone(),
                unit: c.display_unit(),
                rms: k * st.rms(),
                max_abs: k * st.max_abs,
                rms_halves: [k * st.rms_half(0), k * st.rms_half(1)],
            }
        })
        .collect()
}

/// The stat named `name`, if the run recorded it.
pub fn stat<'a>(stats: &'a [Stat], name: &str) -> Option<&'a Stat> {
    stats.iter().find(|s| s.name == name)
}
