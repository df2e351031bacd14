//! Writing runs: CSV time series, JSON summaries, the figures of the paper.

use super::run::Record;
use super::scenario::Stat;
use crate::plot::{self, Curve, Panel, TimeSeries};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Creates `dir` (and parents), with an error naming it.
pub fn ensure_dir(dir: &Path) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))
}

/// Writes `text` to `path`, with an error naming it.
pub fn write_text(path: &Path, text: &str) -> Result<(), String> {
    std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// The rows kept in `record` as CSV (every row, when the record kept them all).
pub fn csv_of_rows(record: &Record) -> String {
    let mut s = super::run::csv_header(&record.channels);
    s.push('\n');
    for row in &record.rows {
        let cells: Vec<String> = row.iter().map(|v| v.to_string()).collect();
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

/// Rounds to 6 significant digits for reports (the CSV keeps every digit).
pub fn round6(x: f64) -> f64 {
    format!("{x:.5e}").parse().unwrap_or(x)
}

/// The summary as a JSON value: `{name: {unit, rms, max}}` in column order.
pub fn summary_json(stats: &[Stat]) -> serde_json::Value {
    let mut m = serde_json::Map::new();
    for s in stats {
        m.insert(
            s.name.clone(),
            serde_json::json!({"unit": s.unit, "rms": round6(s.rms), "max": round6(s.max_abs)}),
        );
    }
    serde_json::Value::Object(m)
}

/// The summary as a plain-text table.
pub fn summary_table(stats: &[Stat]) -> String {
    let mut s = format!(
        "{:<9} {:>6} {:>12} {:>12}\n",
        "quantity", "unit", "RMS", "max |.|"
    );
    for st in stats {
        let _ = writeln!(
            s,
            "{:<9} {:>6} {:>12.5} {:>12.5}",
            st.name, st.unit, st.rms, st.max_abs
        );
    }
    s
}

fn deg(v: Vec<f64>) -> Vec<f64> {
    v.into_iter().map(f64::to_degrees).collect()
}

fn col(record: &Record, name: &str) -> Vec<f64> {
    record.column(name).unwrap_or_default()
}

/// The analogue of the paper's Figs. 5, 7, 9: heave, roll and pitch.
pub fn ship_figure(base: &Path, title: &str, record: &Record) -> Result<PathBuf, String> {
    let t = col(record, "t");
    let panels = [
        Panel {
            y_label: "heave z (m)".into(),
            curves: vec![Curve {
                label: "z".into(),
                values: col(record, "z"),
            }],
        },
        Panel {
            y_label: "roll phi (deg)".into(),
            curves: vec![Curve {
                label: "phi".into(),
                values: deg(col(record, "phi")),
            }],
        },
        Panel {
            y_label: "pitch psi (deg)".into(),
            curves: vec![Curve {
                label: "psi".into(),
                values: deg(col(record, "psi")),
            }],
        },
    ];
    let (_, png) = plot::write(
        base,
        &TimeSeries {
            title,
            t: &t,
            panels: &panels,
        },
    )
    .map_err(|e| e.to_string())?;
    Ok(png)
}

/// The analogue of the paper's Figs. 6, 8, 10: trolley position and the two sway angles
/// (the panels of the coordinates the model has).
pub fn sway_figure(base: &Path, title: &str, record: &Record) -> Result<PathBuf, String> {
    let t = col(record, "t");
    let mut panels = Vec::new();
    for (name, label, angle) in [
        ("y", "trolley y (m)", false),
        ("theta", "longitudinal sway theta (deg)", true),
        ("delta", "lateral sway delta (deg)", true),
    ] {
        let Some(v) = record.column(name) else {
            continue;
        };
        panels.push(Panel {
            y_label: label.into(),
            curves: vec![Curve {
                label: name.into(),
                values: if angle { deg(v) } else { v },
            }],
        });
    }
    let (_, png) = plot::write(
        base,
        &TimeSeries {
            title,
            t: &t,
            panels: &panels,
        },
    )
    .map_err(|e| e.to_string())?;
    Ok(png)
}
