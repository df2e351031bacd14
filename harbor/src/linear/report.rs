//! Tables (text and CSV) and the polar figure of the linear analysis. Angles are shown in
//! degrees; the result structs keep SI units.

use super::operability::{OperabilityResult, Statistic};
use super::response::ResponseResult;
use super::{Limit, LinearError};
use crate::plot::{self, Curve, Polar};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A value in SI `unit` as shown: radians become degrees.
fn shown(value: f64, unit: &str) -> (f64, String) {
    match unit {
        "rad" => (value.to_degrees(), "deg".into()),
        "rad/s" => (value.to_degrees(), "deg/s".into()),
        u => (value, u.to_string()),
    }
}

/// "theta <= 1 deg".
pub fn limit_label(limit: &Limit, unit: &str) -> String {
    let (v, u) = shown(limit.max, unit);
    format!("{} <= {} {u}", limit.channel, trim(v))
}

fn trim(x: f64) -> String {
    let s = format!("{x:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

fn statistic_label(s: &Statistic) -> String {
    match s {
        Statistic::MostProbableMaximum { duration_s } => {
            format!("most probable maximum over {} s", trim(*duration_s))
        }
        Statistic::SignificantAmplitude => "significant amplitude (2 sigma)".into(),
    }
}

/// The operability per heading as a text table (percent of time within every limit, and
/// within each limit alone).
pub fn operability_table(r: &OperabilityResult) -> String {
    let mut s = String::new();
    let labels: Vec<String> = r
        .limits
        .iter()
        .zip(&r.limit_units)
        .map(|(l, u)| limit_label(l, u))
        .collect();
    let _ = writeln!(
        s,
        "Operability over {} ({} classes), {}, {} sea states",
        r.scatter,
        r.period_kind.name(),
        statistic_label(&r.statistic),
        match r.family {
            super::SpectrumFamily::Ittc => "ITTC".to_string(),
            super::SpectrumFamily::Jonswap { gamma } => format!("JONSWAP gamma {gamma}"),
        }
    );
    let _ = writeln!(s, "Limits: {}", labels.join(", "));
    let _ = write!(s, "| heading (deg) | all limits (%) |");
    for l in &labels {
        let _ = write!(s, " {l} (%) |");
    }
    let _ = writeln!(s);
    let _ = write!(s, "|---|---|");
    for _ in &labels {
        let _ = write!(s, "---|");
    }
    let _ = writeln!(s);
    for (h, &beta) in r.headings_deg.iter().enumerate() {
        let _ = write!(s, "| {} | {:.2} |", trim(beta), 100.0 * r.operability[h]);
        for l in 0..labels.len() {
            let _ = write!(s, " {:.2} |", 100.0 * r.operability_by_limit[l][h]);
        }
        let _ = writeln!(s);
    }
    s
}

/// The operability per heading as CSV: `heading_deg, all, <channel>...` (fractions 0 to 1).
pub fn operability_csv(r: &OperabilityResult) -> String {
    let mut s = String::from("heading_deg,all");
    for l in &r.limits {
        let _ = write!(s, ",{}", l.channel);
    }
    s.push('\n');
    for (h, &beta) in r.headings_deg.iter().enumerate() {
        let _ = write!(s, "{beta},{:.6}", r.operability[h]);
        for l in 0..r.limits.len() {
            let _ = write!(s, ",{:.6}", r.operability_by_limit[l][h]);
        }
        s.push('\n');
    }
    s
}

/// The operability envelope as CSV: one row per heading, one column per period class, the
/// limiting Hs (m) in the cells (`unlimited` where no limited response is excited).
pub fn envelope_csv(r: &OperabilityResult) -> String {
    let mut s = format!("heading_deg \\ {} (s)", r.period_kind.name());
    for t in &r.periods {
        let _ = write!(s, ",{t}");
    }
    s.push('\n');
    for (h, &beta) in r.headings_deg.iter().enumerate() {
        let _ = write!(s, "{beta}");
        for v in &r.limiting_hs[h] {
            match v {
                Some(x) => {
                    let _ = write!(s, ",{x:.4}");
                }
                None => s.push_str(",unlimited"),
            }
        }
        s.push('\n');
    }
    s
}

/// The statistics of one sea state as a text table, one row per heading and state.
pub fn response_table(r: &ResponseResult) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Response to {} (wave m0 {:.5} m^2, {:.2} % of it in the band {}-{} rad/s, {} \
         frequencies), most probable maximum over {} s",
        r.spectrum,
        r.wave_m0,
        100.0 * r.wave_m0_captured,
        trim(r.grid.omega_min),
        trim(r.grid.omega_max),
        r.grid.points,
        trim(r.duration_s)
    );
    let _ = writeln!(
        s,
        "| heading (deg) | state | unit | sigma | significant amplitude | Tz (s) | most probable \
         maximum |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    for h in &r.headings {
        for st in &h.stats {
            let (sig, unit) = shown(st.sigma, &st.unit);
            let (sa, _) = shown(st.significant_amplitude, &st.unit);
            let (mpm, _) = shown(st.most_probable_maximum, &st.unit);
            let tz = st
                .zero_crossing_period
                .map_or("-".to_string(), |t| format!("{t:.3}"));
            let _ = writeln!(
                s,
                "| {} | {} | {unit} | {sig:.6} | {sa:.6} | {tz} | {mpm:.6} |",
                trim(h.heading_deg),
                st.channel
            );
        }
    }
    s
}

/// Writes the polar figure of the operability (percent of time within the limits against
/// heading, each limit alone and all together) as `<base>.svg` and `<base>.png`.
pub fn write_operability_polar(
    base: &Path,
    r: &OperabilityResult,
) -> Result<(PathBuf, PathBuf), LinearError> {
    // Each limit alone first, all limits last: drawn on top where it equals the binding one.
    let mut curves: Vec<Curve> = r
        .limits
        .iter()
        .zip(&r.limit_units)
        .enumerate()
        .map(|(l, (lim, unit))| Curve {
            label: limit_label(lim, unit),
            values: r.operability_by_limit[l]
                .iter()
                .map(|v| 100.0 * v)
                .collect(),
        })
        .collect();
    curves.push(Curve {
        label: "all limits".into(),
        values: r.operability.iter().map(|v| 100.0 * v).collect(),
    });
    let title = format!(
        "Operability over {}: {}",
        r.scatter,
        statistic_label(&r.statistic)
    );
    let charts = vec![("time within the limits (%)".to_string(), curves)];
    plot::write(
        base,
        &Polar {
            title: &title,
            headings_deg: &r.headings_deg,
            charts: &charts,
        },
    )
    .map_err(|e| LinearError::Plot(e.to_string()))
}
