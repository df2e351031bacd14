//! `harbor ship-stats`: sigma of the six motions, surge, sway, heave (m), roll, pitch, yaw
//! (deg), from the spectrum and the RAOs, optionally checked against a long time-domain
//! realization.

use super::common::{self, check_count, check_flag};
use harbor::limits;
use harbor::sea::{SeaSpec, Spectrum, WaveField};
use harbor::ship::{
    BuiltinVessel, RaoTable, ShipMotionSource, Vessel, spectral_sigmas, time_domain_sigmas,
};
use serde_json::json;
use std::path::PathBuf;

/// Arguments of `harbor ship-stats`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// WAMIT `.4` RAO file; the built-in semi-submersible when neither this nor --wamit.
    #[arg(long, value_name = "FILE", conflicts_with = "wamit")]
    pub rao: Option<PathBuf>,
    /// WAMIT hydrodynamic coefficients PREFIX.1, .3, .hst, .frc (and .out or .gdf): the RAOs
    /// are solved from them.
    #[arg(long, value_name = "PREFIX")]
    pub wamit: Option<PathBuf>,
    /// Significant wave height H_1/3 (m).
    #[arg(long, value_name = "H", allow_negative_numbers = true)]
    pub hs: f64,
    /// Mean wave period T1 (s) of the ITTC spectrum, eq. (3).
    #[arg(
        long,
        value_name = "T",
        conflicts_with = "tp",
        allow_negative_numbers = true,
        required_unless_present = "tp"
    )]
    pub t1: Option<f64>,
    /// Peak period Tp (s) instead of T1 (T1 = 0.772 Tp).
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    pub tp: Option<f64>,
    /// Direction in which the waves travel (deg): 180 head sea, 45 quartering, 90 beam.
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub heading: f64,
    /// Also simulate this many seconds and report the time-domain standard deviations.
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    pub time_domain: Option<f64>,
    /// Wave components of the time-domain realization.
    #[arg(long, value_name = "N", default_value_t = 400)]
    pub components: u64,
    /// Seed of the time-domain realization.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub seed: u64,
    /// Time step of the time-domain realization (s).
    #[arg(
        long,
        value_name = "S",
        default_value_t = 0.25,
        allow_negative_numbers = true
    )]
    pub dt: f64,
}

fn round6(x: f64) -> f64 {
    let s = format!("{x:.6e}");
    s.parse().unwrap_or(x)
}

/// The six sigmas into `out` as `sigma_<motion>_<unit>`; a value that is not finite is an
/// error (JSON would print it as null).
fn put_sigmas(
    out: &mut serde_json::Value,
    sig: &harbor::ship::MotionSigmas,
    what: &str,
) -> Result<(), String> {
    let names = [
        "sigma_surge_m",
        "sigma_sway_m",
        "sigma_heave_m",
        "sigma_roll_deg",
        "sigma_pitch_deg",
        "sigma_yaw_deg",
    ];
    for (name, v) in names.into_iter().zip(sig.to_array()) {
        if !v.is_finite() {
            return Err(format!("{what} {name} = {v}: not a finite number"));
        }
        out[name] = json!(round6(v));
    }
    Ok(())
}

/// Runs the subcommand, printing JSON on standard output.
pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    // The limits every subcommand shares, checked before anything is computed.
    let hs = check_flag(limits::HS, "--hs", args.hs)?;
    let heading = check_flag(limits::HEADING, "--heading", args.heading)?;
    let spectrum = match (args.t1, args.tp) {
        (Some(t1), _) => Spectrum::ittc(hs, check_flag(limits::T1, "--t1", t1)?)?,
        (None, Some(tp)) => Spectrum::ittc_from_tp(hs, check_flag(limits::TP, "--tp", tp)?)?,
        (None, None) => return Err("give --t1 or --tp".into()),
    };
    let time_domain = match args.time_domain {
        Some(duration) => {
            let duration = check_flag(limits::TIME_DOMAIN, "--time-domain", duration)?;
            let dt = check_flag(limits::SAMPLE_INTERVAL, "--dt", args.dt)?;
            if dt >= duration {
                return Err(format!(
                    "--dt = {}: must be shorter than --time-domain = {}",
                    limits::readable(dt),
                    limits::readable(duration)
                )
                .into());
            }
            let samples = duration / dt;
            if samples > limits::MAX_SAMPLES {
                return Err(format!(
                    "--time-domain / --dt = {samples:.3e} samples, beyond the limit of {:.0e}: \
                     raise --dt or shorten --time-domain",
                    limits::MAX_SAMPLES
                )
                .into());
            }
            let components = check_count(limits::COMPONENTS, "--components", args.components)?;
            let seed = check_count(limits::SEED, "--seed", args.seed)?;
            Some((duration, dt, components as usize, seed))
        }
        None => None,
    };
    let vessel = match (&args.rao, &args.wamit) {
        (Some(path), _) => Vessel::Wamit(RaoTable::from_file(path)?.into()),
        (None, Some(prefix)) => Vessel::Wamit(RaoTable::from_coefficients(prefix)?.into()),
        (None, None) => Vessel::Builtin(Box::new(BuiltinVessel::new())),
    };
    let sig = spectral_sigmas(&spectrum, &vessel, heading);
    let t1 = match spectrum {
        Spectrum::Ittc { t1, .. } => t1,
        Spectrum::Jonswap { .. } => spectrum.mean_period(),
    };
    let mut out = json!({
        "vessel": harbor::ship::RaoSource::name(&vessel),
        "hs_m": hs,
        "t1_s": round6(t1),
        "heading_deg": heading,
    });
    put_sigmas(&mut out, &sig, "spectral")?;
    if let Some((duration, dt, components, seed)) = time_domain {
        let mut spec = SeaSpec::new(spectrum, heading, seed);
        spec.components = components;
        let waves = WaveField::generate(&spec)?;
        let source = ShipMotionSource::new(&waves, &vessel);
        let td = time_domain_sigmas(&source, duration, dt);
        let mut block = json!({
            "duration_s": duration,
            "dt_s": dt,
            "components": components,
            "seed": seed,
        });
        put_sigmas(&mut block, &td, "time-domain")?;
        out["time_domain"] = block;
    }
    common::print(&(serde_json::to_string_pretty(&out)? + "\n"))?;
    Ok(())
}
