//! `harbor ship-stats`: sigma of the six motions, surge, sway, heave (m), roll, pitch, yaw
//! (deg), from the spectrum and the RAOs, optionally checked against a long time-domain
//! realization.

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
    #[arg(long, default_value_t = 400)]
    pub components: usize,
    /// Seed of the time-domain realization.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Time step of the time-domain realization (s).
    #[arg(long, default_value_t = 0.25)]
    pub dt: f64,
}

fn round6(x: f64) -> f64 {
    let s = format!("{x:.6e}");
    s.parse().unwrap_or(x)
}

/// Runs the subcommand, printing JSON on standard output.
pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    if !args.heading.is_finite() || args.heading.abs() > 360.0 {
        return Err(format!(
            "--heading {} deg: expected an angle from -360 to 360",
            args.heading
        )
        .into());
    }
    let spectrum = match (args.t1, args.tp) {
        (Some(t1), _) => Spectrum::ittc(args.hs, t1)?,
        (None, Some(tp)) => Spectrum::ittc_from_tp(args.hs, tp)?,
        (None, None) => return Err("give --t1 or --tp".into()),
    };
    let vessel = match (&args.rao, &args.wamit) {
        (Some(path), _) => Vessel::Wamit(RaoTable::from_file(path)?.into()),
        (None, Some(prefix)) => Vessel::Wamit(RaoTable::from_coefficients(prefix)?.into()),
        (None, None) => Vessel::Builtin(Box::new(BuiltinVessel::new())),
    };
    let sig = spectral_sigmas(&spectrum, &vessel, args.heading);
    let t1 = match spectrum {
        Spectrum::Ittc { t1, .. } => t1,
        Spectrum::Jonswap { .. } => spectrum.mean_period(),
    };
    let mut out = json!({
        "vessel": harbor::ship::RaoSource::name(&vessel),
        "hs_m": args.hs,
        "t1_s": round6(t1),
        "heading_deg": args.heading,
        "sigma_surge_m": round6(sig.surge_m),
        "sigma_sway_m": round6(sig.sway_m),
        "sigma_heave_m": round6(sig.heave_m),
        "sigma_roll_deg": round6(sig.roll_deg),
        "sigma_pitch_deg": round6(sig.pitch_deg),
        "sigma_yaw_deg": round6(sig.yaw_deg),
    });
    if let Some(duration) = args.time_domain {
        if !(duration.is_finite() && duration > 0.0 && duration <= 1e7) {
            return Err(format!("--time-domain {duration} s: expected 0 < seconds <= 1e7").into());
        }
        if !(args.dt.is_finite() && args.dt > 0.0 && args.dt < duration) {
            return Err(format!("--dt {} s: expected 0 < dt < the duration", args.dt).into());
        }
        let mut spec = SeaSpec::new(spectrum, args.heading, args.seed);
        spec.components = args.components;
        let waves = WaveField::generate(&spec)?;
        let source = ShipMotionSource::new(&waves, &vessel);
        let td = time_domain_sigmas(&source, duration, args.dt);
        out["time_domain"] = json!({
            "duration_s": duration,
            "dt_s": args.dt,
            "components": args.components,
            "seed": args.seed,
            "sigma_surge_m": round6(td.surge_m),
            "sigma_sway_m": round6(td.sway_m),
            "sigma_heave_m": round6(td.heave_m),
            "sigma_roll_deg": round6(td.roll_deg),
            "sigma_pitch_deg": round6(td.pitch_deg),
            "sigma_yaw_deg": round6(td.yaw_deg),
        });
    }
    println!("{}", serde_json::to_string_pretty(&out)?);
    Ok(())
}
