//! Scatter diagrams: the long-term joint probability of sea states by significant wave
//! height class and period class, and their CSV format.
//!
//! # The CSV format
//!
//! ```text
//! # Lines starting with '#' and blank lines are ignored.
//! tz counts, 5.5, 6.5, 7.5
//! 0.5, 865.6, 1186.0, 634.2
//! 1.5, 986.0, 4976.0, 7738.0
//! ```
//!
//! - The first cell of the first row names the period kind: `tz` (zero-crossing period),
//!   `tp` (peak period) or `t1` (mean period), case-insensitive, optionally followed by
//!   `counts` (the default) or `probability`. The rest of the row are the period class
//!   centres (s).
//! - Every further row is an Hs class centre (m) followed by one cell per period class.
//! - `counts`: occurrences of any positive total (e.g. per 100,000 observations); the table
//!   is normalized by its total. `probability`: the cells must sum to 1 within
//!   [`PROBABILITY_TOLERANCE`]; they are then divided by their sum, which removes the
//!   rounding.
//! - Errors name the line and column: a cell that is not a finite number, a negative entry,
//!   a row with the wrong number of cells, a repeated Hs or period class, a class that is
//!   not positive (Hs may be 0), no period columns or no Hs rows, a table that is all zero,
//!   and probabilities that do not sum to 1. Cells are separated by commas; quoting is not
//!   supported.

use super::LinearError;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// How far the cells of a `probability` table may sum from 1.
pub const PROBABILITY_TOLERANCE: f64 = 1e-3;

/// The kind of period of a scatter diagram's columns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PeriodKind {
    /// Zero-crossing period Tz = 2 pi sqrt(m0 / m2).
    Tz,
    /// Peak (modal) period Tp.
    Tp,
    /// Mean period T1 = 2 pi m0 / m1.
    T1,
}

impl PeriodKind {
    /// `tz`, `tp` or `t1`.
    pub fn name(self) -> &'static str {
        match self {
            PeriodKind::Tz => "tz",
            PeriodKind::Tp => "tp",
            PeriodKind::T1 => "t1",
        }
    }

    fn parse(s: &str) -> Option<Self> {
        match s.to_ascii_lowercase().as_str() {
            "tz" => Some(PeriodKind::Tz),
            "tp" => Some(PeriodKind::Tp),
            "t1" => Some(PeriodKind::T1),
            _ => None,
        }
    }
}

/// What the cells of a table hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Cells {
    /// Occurrence counts, normalized by their total.
    Counts,
    /// Probabilities summing to 1 within [`PROBABILITY_TOLERANCE`].
    Probability,
}

/// A scatter diagram: probability[i][j] of Hs class `hs[i]` and period class `periods[j]`,
/// summing to 1.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ScatterDiagram {
    /// Where it came from (a file name), for reports and errors.
    pub name: String,
    pub period_kind: PeriodKind,
    /// What the cells held as read, and their sum.
    pub cells: Cells,
    pub total: f64,
    /// Hs class centres (m) and period class centres (s), in the order given.
    pub hs: Vec<f64>,
    pub periods: Vec<f64>,
    /// probability[i][j], sum 1.
    pub probability: Vec<Vec<f64>>,
}

fn err(source: &str, location: String, message: String) -> LinearError {
    LinearError::Scatter {
        source: source.to_string(),
        location,
        message,
    }
}

impl ScatterDiagram {
    /// A checked scatter diagram from its parts; `values[i][j]` for Hs class i and period
    /// class j. Errors name the row and column.
    pub fn new(
        name: &str,
        period_kind: PeriodKind,
        cells: Cells,
        hs: Vec<f64>,
        periods: Vec<f64>,
        values: Vec<Vec<f64>>,
    ) -> Result<Self, LinearError> {
        let k = period_kind.name();
        let hs_for_rows = hs.clone();
        let periods_for_cols = periods.clone();
        let row = move |i: usize| match hs_for_rows.get(i) {
            Some(h) => format!("row {} (Hs {h} m)", i + 1),
            None => format!("row {}", i + 1),
        };
        let col = move |j: usize| match periods_for_cols.get(j) {
            Some(t) => format!("column {} ({k} {t} s)", j + 1),
            None => format!("column {}", j + 1),
        };
        for (i, r) in values.iter().enumerate() {
            if r.len() != periods.len() {
                return Err(err(
                    name,
                    row(i),
                    format!(
                        "{} cells, expected {} (one per period class)",
                        r.len(),
                        periods.len()
                    ),
                ));
            }
        }
        if values.len() != hs.len() {
            return Err(err(
                name,
                String::new(),
                format!("{} rows of cells for {} Hs classes", values.len(), hs.len()),
            ));
        }
        build(
            name,
            period_kind,
            cells,
            hs,
            periods,
            values,
            &row,
            &col,
            &|| "the header".to_string(),
        )
    }

    /// Parses the CSV format of the module documentation; `name` is used in errors.
    pub fn parse(text: &str, name: &str) -> Result<Self, LinearError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let (header_line, header) = lines.next().ok_or_else(|| {
            err(
                name,
                String::new(),
                "the table is empty (no header row)".into(),
            )
        })?;
        let head: Vec<&str> = header.split(',').map(str::trim).collect();
        let corner: Vec<&str> = head[0].split_whitespace().collect();
        let bad_corner = || {
            err(
                name,
                format!("line {header_line}, column 1"),
                format!(
                    "`{}`: expected the period kind `tz`, `tp` or `t1`, optionally followed \
                     by `counts` or `probability`",
                    head[0]
                ),
            )
        };
        let kind = corner
            .first()
            .and_then(|s| PeriodKind::parse(s))
            .ok_or_else(bad_corner)?;
        let cells = match corner.get(1).map(|s| s.to_ascii_lowercase()) {
            None => Cells::Counts,
            Some(s) if s == "counts" => Cells::Counts,
            Some(s) if s == "probability" || s == "probabilities" => Cells::Probability,
            Some(_) => return Err(bad_corner()),
        };
        if corner.len() > 2 {
            return Err(bad_corner());
        }
        let k = kind.name();
        let mut periods = Vec::with_capacity(head.len() - 1);
        for (j, c) in head.iter().enumerate().skip(1) {
            periods.push(number(c).ok_or_else(|| {
                err(
                    name,
                    format!("line {header_line}, column {}", j + 1),
                    format!("period class `{c}` is not a number"),
                )
            })?);
        }
        let mut hs = Vec::new();
        let mut values = Vec::new();
        let mut line_of = Vec::new();
        for (ln, line) in lines {
            let c: Vec<&str> = line.split(',').map(str::trim).collect();
            let h = number(c[0]).ok_or_else(|| {
                err(
                    name,
                    format!("line {ln}, column 1"),
                    format!("Hs class `{}` is not a number", c[0]),
                )
            })?;
            if c.len() != periods.len() + 1 {
                return Err(err(
                    name,
                    format!("line {ln} (Hs {h} m)"),
                    format!(
                        "{} cells, expected {} (the Hs class and {} period classes)",
                        c.len(),
                        periods.len() + 1,
                        periods.len()
                    ),
                ));
            }
            let mut row = Vec::with_capacity(periods.len());
            for (j, cell) in c.iter().enumerate().skip(1) {
                row.push(number(cell).ok_or_else(|| {
                    err(
                        name,
                        format!(
                            "line {ln} (Hs {h} m), column {} ({k} {} s)",
                            j + 1,
                            periods[j - 1]
                        ),
                        format!("`{cell}` is not a number"),
                    )
                })?);
            }
            hs.push(h);
            values.push(row);
            line_of.push(ln);
        }
        let hs_for_rows = hs.clone();
        let row = move |i: usize| format!("line {} (Hs {} m)", line_of[i], hs_for_rows[i]);
        let periods_for_cols = periods.clone();
        let col = move |j: usize| format!("column {} ({k} {} s)", j + 2, periods_for_cols[j]);
        build(name, kind, cells, hs, periods, values, &row, &col, &|| {
            format!("line {header_line}")
        })
    }

    /// Reads a CSV file (see [`ScatterDiagram::parse`]).
    pub fn read(path: &Path) -> Result<Self, LinearError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| err(&name, String::new(), format!("cannot read: {e}")))?;
        Self::parse(&text, &name)
    }

    /// IACS Recommendation No. 34 (Standard Wave Data), Table 1: the North Atlantic,
    /// occurrences per 100,000 observations by Hs class (0.5 to 16.5 m) and Tz class (1.5 to
    /// 18.5 s). Source and checks: harbor/data/scatter/README.md.
    pub fn iacs_rec34_north_atlantic() -> Result<Self, LinearError> {
        Self::parse(
            include_str!("../../data/scatter/iacs-rec34-north-atlantic.csv"),
            "iacs-rec34-north-atlantic.csv",
        )
    }

    /// The table in the CSV format, as probabilities (17 significant digits, so that parsing
    /// it back gives the same numbers).
    pub fn to_csv(&self) -> String {
        let mut s = format!("{} probability", self.period_kind.name());
        for t in &self.periods {
            s.push_str(&format!(", {t}"));
        }
        s.push('\n');
        for (h, row) in self.hs.iter().zip(&self.probability) {
            s.push_str(&h.to_string());
            for p in row {
                s.push_str(&format!(", {p:e}"));
            }
            s.push('\n');
        }
        s
    }

    /// Number of cells with a non-zero probability.
    pub fn occupied_cells(&self) -> usize {
        self.probability
            .iter()
            .flatten()
            .filter(|&&p| p > 0.0)
            .count()
    }
}

fn number(s: &str) -> Option<f64> {
    s.parse::<f64>().ok()
}

#[allow(clippy::too_many_arguments)]
fn build(
    name: &str,
    period_kind: PeriodKind,
    cells: Cells,
    hs: Vec<f64>,
    periods: Vec<f64>,
    values: Vec<Vec<f64>>,
    row: &dyn Fn(usize) -> String,
    col: &dyn Fn(usize) -> String,
    header: &dyn Fn() -> String,
) -> Result<ScatterDiagram, LinearError> {
    let k = period_kind.name();
    if periods.is_empty() {
        return Err(err(
            name,
            header(),
            "no period classes (the header has only the period kind)".into(),
        ));
    }
    if hs.is_empty() {
        return Err(err(name, String::new(), "no Hs rows".into()));
    }
    for (j, &t) in periods.iter().enumerate() {
        if !(t.is_finite() && t > 0.0) {
            return Err(err(
                name,
                format!("{}, {}", header(), col(j)),
                format!("period class {t} s must be a finite number > 0"),
            ));
        }
        if let Some(j0) = periods[..j].iter().position(|&u| u == t) {
            return Err(err(
                name,
                format!("{}, {}", header(), col(j)),
                format!("{k} class {t} s repeats {}", col(j0)),
            ));
        }
    }
    for (i, &h) in hs.iter().enumerate() {
        if !(h.is_finite() && h >= 0.0) {
            return Err(err(
                name,
                row(i),
                format!("Hs class {h} m must be a finite number >= 0"),
            ));
        }
        if let Some(i0) = hs[..i].iter().position(|&u| u == h) {
            return Err(err(
                name,
                row(i),
                format!("Hs class {h} m repeats {}", row(i0)),
            ));
        }
    }
    let mut total = 0.0;
    for (i, r) in values.iter().enumerate() {
        for (j, &v) in r.iter().enumerate() {
            if !v.is_finite() {
                return Err(err(
                    name,
                    format!("{}, {}", row(i), col(j)),
                    format!("{v} is not a finite number"),
                ));
            }
            if v < 0.0 {
                return Err(err(
                    name,
                    format!("{}, {}", row(i), col(j)),
                    format!("{v} is negative"),
                ));
            }
            total += v;
        }
    }
    if total <= 0.0 {
        return Err(err(
            name,
            String::new(),
            "every cell is zero: no sea state has a probability".into(),
        ));
    }
    if cells == Cells::Probability && (total - 1.0).abs() > PROBABILITY_TOLERANCE {
        return Err(err(
            name,
            String::new(),
            format!(
                "the probabilities sum to {total}, expected 1 within {PROBABILITY_TOLERANCE} \
                 (a table of counts is declared `{k} counts` and is normalized by its total)"
            ),
        ));
    }
    let probability = values
        .iter()
        .map(|r| r.iter().map(|v| v / total).collect())
        .collect();
    Ok(ScatterDiagram {
        name: name.to_string(),
        period_kind,
        cells,
        total,
        hs,
        periods,
        probability,
    })
}
