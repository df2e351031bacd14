//! `harbor operability`: the fraction of time the crane stays within limits over a wave
//! scatter diagram, per heading, and the limiting Hs per period and heading, from the emitted
//! linearization about the still ship.

use super::linear_args::{CraneArgs, duration, explain};
use harbor::linear::{
    Limit, OperabilitySpec, ScatterDiagram, Statistic, headings_every, operability,
    report::{envelope_csv, operability_csv, operability_table, write_operability_polar},
};
use harbor::sim::output;
use std::path::PathBuf;

/// The statistic a limit applies to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum StatisticName {
    /// The most probable maximum over --duration (Rayleigh, sigma sqrt(2 ln N)).
    Mpm,
    /// The significant amplitude, 2 sigma.
    Significant,
}

/// Arguments of `harbor operability`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub crane: CraneArgs,
    /// Limits, comma-separated NAME=VALUE with a unit: `theta=1deg,delta=1deg,y=0.5m`
    /// (units deg, rad, m; rates as theta_rate=2deg).
    #[arg(long, value_name = "LIMITS", default_value = "theta=1deg,delta=1deg")]
    pub limit: String,
    /// Wave scatter diagram (CSV; see docs/linear-analysis.md) [default: IACS Recommendation
    /// 34, North Atlantic, shipped with the program].
    #[arg(long, value_name = "FILE")]
    pub scatter: Option<PathBuf>,
    /// What the limits apply to.
    #[arg(long, value_enum, default_value_t = StatisticName::Mpm)]
    pub statistic: StatisticName,
    /// Duration (s) of the most probable maximum.
    #[arg(
        long,
        value_name = "S",
        default_value_t = 10_800.0,
        allow_negative_numbers = true
    )]
    pub duration: f64,
    /// Heading increment (deg); must divide 360.
    #[arg(long, value_name = "DEG", default_value_t = 5.0)]
    pub heading_step: f64,
    /// Directory for the table, the CSVs and the polar figure.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// Parses `theta=1deg,delta=1deg,y=0.5m` into limits in SI units.
pub fn parse_limits(text: &str) -> Result<Vec<Limit>, String> {
    let mut out = Vec::new();
    for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let (name, value) = part.split_once('=').ok_or_else(|| {
            format!("--limit {part:?}: expected NAME=VALUE with a unit, e.g. theta=1deg")
        })?;
        let value = value.trim();
        let (number, unit) = value
            .find(|c: char| c.is_ascii_alphabetic())
            .map_or((value, ""), |i| value.split_at(i));
        let v: f64 = number
            .trim()
            .parse()
            .map_err(|_| format!("--limit {part:?}: {number:?} is not a number"))?;
        if !(v.is_finite() && v > 0.0) {
            return Err(format!("--limit {part:?}: a limit must be positive"));
        }
        let limit = match unit {
            "deg" => Limit::degrees(name.trim(), v),
            "rad" | "m" => Limit::new(name.trim(), v),
            "" => return Err(format!("--limit {part:?}: give a unit (deg, rad or m)")),
            other => {
                return Err(format!(
                    "--limit {part:?}: unknown unit {other:?} (deg, rad, m)"
                ));
            }
        };
        out.push(limit);
    }
    if out.is_empty() {
        return Err("--limit: no limits given".into());
    }
    Ok(out)
}

/// Runs the subcommand, printing the table on standard output.
pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let limits = parse_limits(&args.limit)?;
    let statistic = match args.statistic {
        StatisticName::Mpm => Statistic::MostProbableMaximum {
            duration_s: duration(args.duration)?,
        },
        StatisticName::Significant => Statistic::SignificantAmplitude,
    };
    let headings = headings_every(args.heading_step).map_err(|e| e.to_string())?;
    let scatter = match &args.scatter {
        Some(p) => ScatterDiagram::read(p)?,
        None => ScatterDiagram::iacs_rec34_north_atlantic()?,
    };
    let sc = args.crane.scenario()?;
    let (lm, vessel) = args.crane.linear_model(&sc)?;
    let rao = super::linear_args::ship_rao(&vessel);
    let spec = OperabilitySpec {
        headings_deg: headings,
        statistic,
        ..OperabilitySpec::new(limits)
    };
    let r = operability(&lm, &rao, &scatter, &spec).map_err(explain)?;
    let table = operability_table(&r);
    if let Some(dir) = &args.out {
        output::ensure_dir(dir)?;
        output::write_text(&dir.join("operability.txt"), &table)?;
        output::write_text(&dir.join("operability.csv"), &operability_csv(&r))?;
        output::write_text(&dir.join("envelope.csv"), &envelope_csv(&r))?;
        write_operability_polar(&dir.join("operability_polar"), &r)?;
        output::write_text(
            &dir.join("operability.json"),
            &(serde_json::to_string_pretty(&serde_json::json!({
                "model": sc.crane.model,
                "damping_ratio": sc.crane.damping,
                "vessel": harbor::ship::RaoSource::name(&vessel),
                "result": r,
            }))? + "\n"),
        )?;
    }
    let mut text = table;
    if let Some(dir) = &args.out {
        text.push_str(&format!("wrote {}\n", dir.display()));
    }
    super::common::print(&text)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_parse_with_units_and_bad_ones_are_named() {
        let l = parse_limits("theta=1deg, y=0.5m").unwrap();
        assert_eq!(l[0].channel, "theta");
        assert!((l[0].max - 1f64.to_radians()).abs() < 1e-15);
        assert_eq!(l[1].max, 0.5);
        assert!(parse_limits("theta=1").unwrap_err().contains("unit"));
        assert!(
            parse_limits("theta=-1deg")
                .unwrap_err()
                .contains("positive")
        );
        assert!(parse_limits("theta").unwrap_err().contains("NAME=VALUE"));
        assert!(parse_limits("theta=1km").unwrap_err().contains("km"));
    }
}
