//! `harbor response`: the crane's response to one sea state in the frequency domain, from
//! the emitted linearization about the still ship: sigma, significant amplitude and most
//! probable maximum of every coordinate, as JSON; the response RAOs and spectra as CSV and
//! figures.

use super::linear_args::{CraneArgs, duration, explain, key, ship_rao};
use harbor::limits;
use harbor::linear::{GridSpec, ResponseSpec, response, response_raos};
use harbor::plot::{self, Curve, Panel, Series};
use harbor::sea::Spectrum;
use harbor::sim::output;
use serde_json::json;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Arguments of `harbor response`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub crane: CraneArgs,
    /// Direction the waves travel, chi (deg): 180 heading, 45 quartering, 90 beam sea.
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 180.0,
        allow_negative_numbers = true
    )]
    pub heading: f64,
    /// Significant wave height H_1/3 (m).
    #[arg(
        long,
        value_name = "H",
        default_value_t = 0.88,
        allow_negative_numbers = true
    )]
    pub hs: f64,
    /// Modal (peak) period Tp (s) of the ITTC spectrum [default: 7.5 unless --t1].
    #[arg(
        long,
        value_name = "T",
        conflicts_with = "t1",
        allow_negative_numbers = true
    )]
    pub tp: Option<f64>,
    /// Mean period T1 (s) of the ITTC spectrum, eq. (3), instead of Tp.
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    pub t1: Option<f64>,
    /// Duration (s) of the most probable maximum.
    #[arg(
        long,
        value_name = "S",
        default_value_t = 10_800.0,
        allow_negative_numbers = true
    )]
    pub duration: f64,
    /// Directory for the response RAOs and spectra (CSV and figures).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// Runs the subcommand, printing JSON on standard output.
pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let heading = limits::HEADING.check("--heading", args.heading)?;
    let hs = limits::HS.check("--hs", args.hs)?;
    let spectrum = match (args.t1, args.tp) {
        (Some(t1), _) => Spectrum::ittc(hs, limits::T1.check("--t1", t1)?)?,
        (None, tp) => Spectrum::ittc_from_tp(hs, limits::TP.check("--tp", tp.unwrap_or(7.5))?)?,
    };
    let d = duration(args.duration)?;
    let sc = args.crane.scenario()?;
    let (lm, vessel) = args.crane.linear_model(&sc)?;
    let rao = ship_rao(&vessel);
    let spec = ResponseSpec {
        spectrum,
        headings_deg: vec![heading],
        duration_s: d,
        grid: GridSpec::default(),
    };
    let r = response(&lm, &rao, &spec).map_err(explain)?;
    let h = &r.headings[0];
    let mut out = json!({
        "model": sc.crane.model,
        "damping_ratio": sc.crane.damping,
        "vessel": harbor::ship::RaoSource::name(&vessel),
        "heading_deg": heading,
        "hs_m": hs,
        "t1_s": output::round6(spectrum.mean_period()),
        "tp_s": output::round6(2.0 * std::f64::consts::PI / spectrum.peak_frequency()),
        "duration_s": d,
        "wave_m0_captured": output::round6(r.wave_m0_captured),
    });
    for (c, st) in lm.coordinates.iter().zip(&h.stats) {
        let (k, scale) = key(&c.name, &c.unit);
        out[format!("sigma_{k}")] = json!(output::round6(scale * st.sigma));
        out[format!("significant_{k}")] = json!(output::round6(scale * st.significant_amplitude));
        out[format!("mpm_{k}")] = json!(output::round6(scale * st.most_probable_maximum));
        out[format!("tz_{}_s", c.name)] = json!(st.zero_crossing_period.map(output::round6));
    }
    out["poles"] = json!(
        r.poles
            .iter()
            .filter(|p| p.im > 0.0)
            .map(|p| json!({
                "natural_period_s": output::round6(2.0 * std::f64::consts::PI / p.natural_frequency),
                "damping_ratio": output::round6(p.damping_ratio),
            }))
            .collect::<Vec<_>>()
    );
    if let Some(dir) = &args.out {
        write_files(dir, &lm, &rao, heading, &spectrum, &sc.crane.model)?;
        out["wrote"] = json!(dir.display().to_string());
    }
    super::common::print(&(serde_json::to_string_pretty(&out)? + "\n"))?;
    Ok(())
}

/// `response_raos.csv`, `response_spectra.csv` and their figures.
fn write_files(
    dir: &std::path::Path,
    lm: &harbor::linear::LinearModel,
    rao: &dyn harbor::linear::ShipRao,
    heading: f64,
    spectrum: &Spectrum,
    model: &str,
) -> Result<(), Box<dyn std::error::Error>> {
    output::ensure_dir(dir)?;
    let raos = response_raos(lm, rao, &[heading], &GridSpec::default()).map_err(explain)?;
    let r = &raos[0];
    let n = lm.coordinates.len();
    let mut csv = String::from("omega_rad_per_s,period_s");
    let mut spec_csv = String::from("omega_rad_per_s,period_s,wave_m2_s");
    let keys: Vec<(String, f64)> = lm
        .coordinates
        .iter()
        .map(|c| key(&c.name, &c.unit))
        .collect();
    for (k, _) in &keys {
        let _ = write!(
            csv,
            ",{k}_per_m,phase_{}_deg",
            k.split('_').next().unwrap_or(k)
        );
        let _ = write!(spec_csv, ",{k}2_s");
    }
    csv.push('\n');
    spec_csv.push('\n');
    let mut amp_curves: Vec<Vec<f64>> = vec![Vec::new(); n];
    let mut spec_curves: Vec<Vec<f64>> = vec![Vec::new(); n];
    let mut wave = Vec::new();
    for (i, &w) in r.omega.iter().enumerate() {
        let period = 2.0 * std::f64::consts::PI / w;
        let s_w = spectrum.density(w);
        wave.push(s_w);
        let _ = write!(csv, "{w},{period}");
        let _ = write!(spec_csv, "{w},{period},{s_w}");
        for (j, (_, scale)) in keys.iter().enumerate() {
            let a = scale * r.amplitude[j][i];
            let _ = write!(csv, ",{a},{}", r.phase_deg[j][i]);
            let s_j = a * a * s_w;
            let _ = write!(spec_csv, ",{s_j}");
            amp_curves[j].push(a);
            spec_curves[j].push(s_j);
        }
        csv.push('\n');
        spec_csv.push('\n');
    }
    output::write_text(&dir.join("response_raos.csv"), &csv)?;
    output::write_text(&dir.join("response_spectra.csv"), &spec_csv)?;
    let panels: Vec<Panel> = keys
        .iter()
        .zip(amp_curves)
        .map(|((k, _), v)| Panel {
            y_label: format!("{} per m of wave", k.replacen('_', " (", 1) + ")"),
            curves: vec![Curve {
                label: k.clone(),
                values: v,
            }],
        })
        .collect();
    plot::write(
        &dir.join("response_raos"),
        &Series {
            title: &format!("Response RAOs of {model}, heading {heading} deg"),
            x: &r.omega,
            x_label: "wave frequency (rad/s)",
            panels: &panels,
        },
    )?;
    let mut panels: Vec<Panel> = vec![Panel {
        y_label: "wave (m^2 s)".into(),
        curves: vec![Curve {
            label: "wave".into(),
            values: wave,
        }],
    }];
    panels.extend(keys.iter().zip(spec_curves).map(|((k, _), v)| Panel {
        y_label: format!("{} ^2 s", k.replacen('_', " (", 1) + ")"),
        curves: vec![Curve {
            label: k.clone(),
            values: v,
        }],
    }));
    plot::write(
        &dir.join("response_spectra"),
        &Series {
            title: &format!("Response spectra of {model}, heading {heading} deg"),
            x: &r.omega,
            x_label: "wave frequency (rad/s)",
            panels: &panels,
        },
    )?;
    Ok(())
}
