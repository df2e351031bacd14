//! Figures as SVG and PNG, drawn with plotters. The text is set in DejaVu Sans, embedded in
//! the program (crate `dejavu`), so PNGs render the same on a machine without fonts.

use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Once;

const FONT: &str = "sans-serif";
static FONT_ONCE: Once = Once::new();

fn register_font() {
    FONT_ONCE.call_once(|| {
        // The font is a valid TrueType file shipped by the crate; a failure here would leave
        // plotters without a font and is reported when drawing text.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular());
    });
}

/// One curve of a panel.
#[derive(Clone, Debug)]
pub struct Curve {
    pub label: String,
    pub values: Vec<f64>,
}

/// One panel of stacked time series: shared time axis, its own y axis.
#[derive(Clone, Debug)]
pub struct Panel {
    pub y_label: String,
    pub curves: Vec<Curve>,
}

/// A figure that could not be written.
#[derive(Debug)]
pub struct PlotError(pub String);

impl std::fmt::Display for PlotError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "plot: {}", self.0)
    }
}

impl std::error::Error for PlotError {}

fn perr<E: std::fmt::Debug>(what: &str) -> impl Fn(E) -> PlotError + '_ {
    move |e| PlotError(format!("{what}: {e:?}"))
}

const COLORS: [RGBColor; 4] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];

/// Magnitudes at or below this (in the units drawn: m, deg, m/s, deg/s, N) are rounding
/// residue for every quantity of the crane and its ship: a motion the equations do not excite
/// comes out as 1e-17 rather than 0 (cos 90 deg is 6e-17), and is drawn as zero.
pub const NEGLIGIBLE: f64 = 1e-12;

/// The y range of a panel, and a note when its values are constant: a channel that is zero
/// (or zero to rounding) gets the axis -1 to 1, a constant one an axis around its value, so
/// that the tick labels differ and say what the value is.
fn range_of(panel: &Panel) -> (f64, f64, Option<String>) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for c in &panel.curves {
        for &v in &c.values {
            if v.is_finite() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
    }
    if !lo.is_finite() {
        return (-1.0, 1.0, Some("no finite values".into()));
    }
    let amax = lo.abs().max(hi.abs());
    if amax <= NEGLIGIBLE {
        let note = if amax == 0.0 {
            "identically zero".to_string()
        } else {
            format!("zero to rounding (|value| ≤ {})", short(amax))
        };
        return (-1.0, 1.0, Some(note));
    }
    if hi - lo <= 1e-9 * amax {
        let v = 0.5 * (lo + hi);
        let d = 0.1 * v.abs();
        return (v - d, v + d, Some(format!("constant: {}", short(v))));
    }
    let pad = (hi - lo) * 0.08;
    (lo - pad, hi + pad, None)
}

/// A value in a note: four significant digits.
fn short(v: f64) -> String {
    let a = v.abs();
    if (1e-3..1e6).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).max(0) as usize;
        trim_zeros(format!("{v:.digits$}"))
    } else {
        let s = format!("{v:.3e}");
        match s.split_once('e') {
            Some((m, e)) => format!("{}e{e}", trim_zeros(m.to_string())),
            None => s,
        }
    }
}

fn trim_zeros(s: String) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// The label of tick `v` on an axis spanning `span`: as many decimals as the tick spacing
/// needs (plotters spaces ticks by 1, 2 or 5 times a power of ten, about ten to an axis), in
/// exponent form on a very narrow or very wide axis; never "-0".
fn tick_label(v: f64, span: f64) -> String {
    if !(span.is_finite() && span > 0.0) {
        return trim_zeros(format!("{v}"));
    }
    if v.abs() <= 1e-9 * span {
        return "0".into();
    }
    // The finest spacing plotters uses on this axis, to be safe: span / 20.
    let step_exp = (span / 20.0).log10().floor() as i32;
    let a = v.abs();
    if step_exp < -5 || a >= 1e7 {
        // Mantissa digits for the spacing: 1.25e-9 next to 1.5e-9.
        let digits = (a.log10().floor() as i32 - step_exp + 1).clamp(0, 6) as usize;
        let s = format!("{v:.digits$e}");
        return match s.split_once('e') {
            Some((m, e)) => format!("{}e{e}", trim_zeros(m.to_string())),
            None => s,
        };
    }
    let decimals = (1 - step_exp).max(0) as usize;
    trim_zeros(format!("{v:.decimals$}"))
}

fn draw_stack<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    t: &[f64],
    x_label: &str,
    panels: &[Panel],
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(perr("fill"))?;
    let root = root.titled(title, (FONT, 22)).map_err(perr("title"))?;
    let areas = root.split_evenly((panels.len(), 1));
    let (t0, t1) = (
        t.first().copied().unwrap_or(0.0),
        t.last().copied().unwrap_or(1.0),
    );
    let t1 = t1.max(t0 + 1e-9);
    for (k, (area, panel)) in areas.iter().zip(panels).enumerate() {
        let (lo, hi, note) = range_of(panel);
        let mut chart = ChartBuilder::on(area)
            .margin(8)
            .x_label_area_size(if k + 1 == panels.len() { 36 } else { 22 })
            .y_label_area_size(70)
            .build_cartesian_2d(t0..t1, lo..hi)
            .map_err(perr("chart"))?;
        let mut mesh = chart.configure_mesh();
        let y_format = |v: &f64| tick_label(*v, hi - lo);
        let x_format = |v: &f64| tick_label(*v, t1 - t0);
        mesh.y_desc(panel.y_label.as_str())
            .y_label_formatter(&y_format)
            .x_label_formatter(&x_format)
            .label_style((FONT, 13))
            .axis_desc_style((FONT, 15))
            .light_line_style(RGBColor(235, 235, 235));
        if k + 1 == panels.len() {
            mesh.x_desc(x_label);
        }
        mesh.draw().map_err(perr("mesh"))?;
        for (i, c) in panel.curves.iter().enumerate() {
            let color = COLORS[i % COLORS.len()];
            chart
                .draw_series(LineSeries::new(
                    t.iter().zip(&c.values).map(|(&x, &y)| (x, y)),
                    color.stroke_width(1),
                ))
                .map_err(perr("series"))?
                .label(c.label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color));
        }
        if let Some(note) = &note {
            chart
                .draw_series(std::iter::once(Text::new(
                    note.clone(),
                    (t0 + 0.015 * (t1 - t0), lo + 0.82 * (hi - lo)),
                    (FONT, 16).into_font().color(&RGBColor(90, 90, 90)),
                )))
                .map_err(perr("note"))?;
        }
        if panel.curves.len() > 1 {
            chart
                .configure_series_labels()
                .label_font((FONT, 13))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(perr("legend"))?;
        }
    }
    root.present().map_err(perr("present"))?;
    Ok(())
}

/// Size of a figure, pixels, unless it asks for another ([`Figure::size`]).
pub const SIZE: (u32, u32) = (1000, 760);

fn write_png(path: &Path, buf: &[u8], size: (u32, u32)) -> Result<(), PlotError> {
    let file = std::fs::File::create(path)
        .map_err(|e| PlotError(format!("cannot create {}: {e}", path.display())))?;
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), size.0, size.1);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let mut w = enc
        .write_header()
        .map_err(|e| PlotError(format!("{}: {e}", path.display())))?;
    w.write_image_data(buf)
        .map_err(|e| PlotError(format!("{}: {e}", path.display())))?;
    Ok(())
}

/// Something drawable on any plotters backend.
pub trait Figure {
    /// Draws the whole figure on `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static;

    /// Width and height in pixels.
    fn size(&self) -> (u32, u32) {
        SIZE
    }
}

/// The figure drawn into RGB pixels, row by row ([`Figure::size`]).
fn bitmap(figure: &impl Figure) -> Result<Vec<u8>, PlotError> {
    let size = figure.size();
    let mut buf = vec![0u8; (size.0 * size.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, size).into_drawing_area();
        figure.draw(&root)?;
    }
    Ok(buf)
}

/// Writes `figure` as `<base>.svg` and `<base>.png`; returns both paths.
pub fn write(base: &Path, figure: &impl Figure) -> Result<(PathBuf, PathBuf), PlotError> {
    register_font();
    let svg = base.with_extension("svg");
    let png_path = base.with_extension("png");
    let size = figure.size();
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
        figure.draw(&root)?;
    }
    std::fs::write(&svg, text)
        .map_err(|e| PlotError(format!("cannot write {}: {e}", svg.display())))?;
    let buf = bitmap(figure)?;
    write_png(&png_path, &buf, size)?;
    Ok((svg, png_path))
}

/// Stacked time-series panels sharing the time axis.
pub struct TimeSeries<'a> {
    pub title: &'a str,
    pub t: &'a [f64],
    pub panels: &'a [Panel],
}

impl Figure for TimeSeries<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        draw_stack(root, self.title, self.t, "time (s)", self.panels)
    }
}

/// Stacked panels sharing an x axis other than time (a frequency, a period).
pub struct Series<'a> {
    pub title: &'a str,
    pub x: &'a [f64],
    pub x_label: &'a str,
    pub panels: &'a [Panel],
}

impl Figure for Series<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        draw_stack(root, self.title, self.x, self.x_label, self.panels)
    }
}

/// A heading marked on every chart of a [`Polar`] figure (the recommended one): a dashed spoke
/// and a label; on the chart `on_chart`, also a dot at the value of its first curve.
#[derive(Clone, Debug)]
pub struct Mark {
    pub heading_deg: f64,
    pub label: String,
    pub on_chart: usize,
}

/// Curves against heading on polar axes: the charts in a grid of two columns, each with its
/// own radial scale (a quantity ten times smaller than another stays readable). Heading chi
/// is drawn from the bow (up) counter-clockwise towards port (left), as the waves travel; the
/// radius is the value.
pub struct Polar<'a> {
    pub title: &'a str,
    pub headings_deg: &'a [f64],
    /// (chart title, curves); every curve has one value per heading.
    pub charts: &'a [(String, Vec<Curve>)],
}

/// A [`Polar`] figure with a heading marked on every chart.
pub struct MarkedPolar<'a> {
    pub polar: Polar<'a>,
    pub mark: Mark,
}

impl Polar<'_> {
    fn grid(&self) -> (usize, usize) {
        let n = self.charts.len().max(1);
        let cols = n.min(2);
        (n.div_ceil(cols), cols)
    }
}

/// Height of a chart's caption, pixels.
const CAPTION: u32 = 30;

impl Figure for Polar<'_> {
    fn size(&self) -> (u32, u32) {
        let (rows, cols) = self.grid();
        // Square charts under their captions, below the title.
        let cell = if cols == 1 { 760 } else { 500 };
        (cell * cols as u32, rows as u32 * (cell - 20 + CAPTION) + 40)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        self.draw_all(root, None)
    }
}

impl Figure for MarkedPolar<'_> {
    fn size(&self) -> (u32, u32) {
        self.polar.size()
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        self.polar.draw_all(root, Some(&self.mark))
    }
}

impl Polar<'_> {
    fn draw_all<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        mark: Option<&Mark>,
    ) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE).map_err(perr("fill"))?;
        let root = root.titled(self.title, (FONT, 20)).map_err(perr("title"))?;
        let areas = root.split_evenly(self.grid());
        for (k, (area, (name, curves))) in areas.iter().zip(self.charts).enumerate() {
            self.draw_chart(area, name, curves, mark, k)?;
        }
        root.present().map_err(perr("present"))?;
        Ok(())
    }

    fn draw_chart<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        title: &str,
        curves: &[Curve],
        mark: Option<&Mark>,
        index: usize,
    ) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        let r_max = curves
            .iter()
            .flat_map(|c| c.values.iter().copied())
            .filter(|v| v.is_finite())
            .fold(0.0f64, f64::max);
        let zero = r_max <= NEGLIGIBLE;
        let r_axis = if zero { 1.0 } else { nice_ceiling(r_max) };
        let lim = r_axis * 1.22;
        // A square plotting area under the caption, centred, so that circles are round.
        let (w, h) = area.dim_in_pixel();
        let side = w.min(h.saturating_sub(CAPTION));
        let area = area.margin(
            0,
            h.saturating_sub(side + CAPTION),
            (w - side) / 2,
            (w - side) / 2,
        );
        let mut chart = ChartBuilder::on(&area)
            .margin(6)
            .caption(title, (FONT, 17))
            .build_cartesian_2d(-lim..lim, -lim..lim)
            .map_err(perr("polar chart"))?;
        let grey = RGBColor(200, 200, 200);
        for ring in 1..=4 {
            let r = r_axis * ring as f64 / 4.0;
            chart
                .draw_series(std::iter::once(PathElement::new(
                    (0..=72)
                        .map(|k| {
                            let a = k as f64 * 5.0f64.to_radians();
                            (r * a.sin(), r * a.cos())
                        })
                        .collect::<Vec<_>>(),
                    grey,
                )))
                .map_err(perr("ring"))?;
            let label = if zero { String::new() } else { short(r) };
            chart
                .draw_series(std::iter::once(Text::new(
                    label,
                    (r_axis * 0.02, r),
                    (FONT, 12),
                )))
                .map_err(perr("ring label"))?;
        }
        for k in 0..8 {
            let chi = k as f64 * 45.0;
            let (x, y) = polar_xy(r_axis, chi);
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(0.0, 0.0), (x, y)],
                    grey,
                )))
                .map_err(perr("spoke"))?;
            let (lx, ly) = polar_xy(r_axis * 1.1, chi);
            chart
                .draw_series(std::iter::once(Text::new(
                    format!("{chi:.0}°"),
                    (lx - 0.06 * r_axis, ly + 0.03 * r_axis),
                    (FONT, 13),
                )))
                .map_err(perr("spoke label"))?;
        }
        for (i, c) in curves.iter().enumerate() {
            let color = COLORS[i % COLORS.len()];
            let mut pts: Vec<(f64, f64)> = self
                .headings_deg
                .iter()
                .zip(&c.values)
                .map(|(&h, &v)| polar_xy(if zero { 0.0 } else { v }, h))
                .collect();
            if let Some(&p) = pts.first() {
                pts.push(p);
            }
            chart
                .draw_series(std::iter::once(PathElement::new(
                    pts,
                    color.stroke_width(2),
                )))
                .map_err(perr("polar curve"))?
                .label(c.label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color));
        }
        if zero {
            chart
                .draw_series(std::iter::once(Text::new(
                    format!("zero at every heading (|value| ≤ {})", short(r_max)),
                    (-0.95 * lim, 0.5 * r_axis),
                    (FONT, 15).into_font().color(&RGBColor(90, 90, 90)),
                )))
                .map_err(perr("note"))?;
        }
        if let Some(m) = mark {
            let black = RGBColor(30, 30, 30);
            let (x, y) = polar_xy(r_axis, m.heading_deg);
            chart
                .draw_series(std::iter::once(plotters::element::DashedPathElement::new(
                    vec![(0.0, 0.0), (x, y)],
                    6,
                    4,
                    black.stroke_width(2),
                )))
                .map_err(perr("mark"))?
                .label(m.label.as_str())
                .legend(move |(x, y)| {
                    plotters::element::DashedPathElement::new(
                        vec![(x, y), (x + 18, y)],
                        4,
                        3,
                        black.stroke_width(2),
                    )
                });
            if index == m.on_chart {
                let v = curves
                    .first()
                    .and_then(|c| {
                        self.headings_deg
                            .iter()
                            .position(|&h| h == m.heading_deg)
                            .and_then(|i| c.values.get(i).copied())
                    })
                    .filter(|v| v.is_finite());
                if let Some(v) = v {
                    chart
                        .draw_series(std::iter::once(Circle::new(
                            polar_xy(v, m.heading_deg),
                            5,
                            black.filled(),
                        )))
                        .map_err(perr("mark dot"))?;
                }
            }
        }
        chart
            .configure_series_labels()
            .label_font((FONT, 13))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::LowerRight)
            .draw()
            .map_err(perr("legend"))?;
        Ok(())
    }
}

/// Plot coordinates of radius `r` at heading `chi_deg` (bow up, port left).
fn polar_xy(r: f64, chi_deg: f64) -> (f64, f64) {
    let a = chi_deg.to_radians();
    (-r * a.sin(), r * a.cos())
}

fn nice_ceiling(x: f64) -> f64 {
    let p = 10f64.powf(x.log10().floor());
    for m in [1.0, 2.0, 2.5, 5.0, 10.0] {
        if m * p >= x {
            return m * p;
        }
    }
    10.0 * p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_svg_and_png_with_text() {
        let dir = std::env::temp_dir().join(format!("harbor-plot-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let t: Vec<f64> = (0..50).map(|i| i as f64 * 0.1).collect();
        let panels = vec![Panel {
            y_label: "roll (deg)".into(),
            curves: vec![Curve {
                label: "roll".into(),
                values: t.iter().map(|x| x.sin()).collect(),
            }],
        }];
        let (svg, png_path) = write(
            &dir.join("fig"),
            &TimeSeries {
                title: "test figure",
                t: &t,
                panels: &panels,
            },
        )
        .unwrap();
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(text.contains("roll (deg)") && text.contains("test figure"));
        let bytes = std::fs::read(&png_path).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
        let _ = std::fs::remove_dir_all(&dir);
    }

    fn panel(values: Vec<f64>) -> Panel {
        Panel {
            y_label: "x".into(),
            curves: vec![Curve {
                label: "x".into(),
                values,
            }],
        }
    }

    /// Before, a zero channel got the axis +-1e-9 and every tick read "0".
    #[test]
    fn flat_panels_get_an_axis_and_a_note() {
        let (lo, hi, note) = range_of(&panel(vec![0.0; 5]));
        assert_eq!(
            (lo, hi, note.as_deref()),
            (-1.0, 1.0, Some("identically zero"))
        );
        let (lo, hi, note) = range_of(&panel(vec![1e-17, -4e-18, 0.0]));
        assert_eq!((lo, hi), (-1.0, 1.0));
        assert_eq!(note.as_deref(), Some("zero to rounding (|value| ≤ 1e-17)"));
        let (lo, hi, note) = range_of(&panel(vec![2.0; 4]));
        assert!(
            (lo - 1.8).abs() < 1e-12 && (hi - 2.2).abs() < 1e-12,
            "{lo} {hi}"
        );
        assert_eq!(note.as_deref(), Some("constant: 2"));
        let (lo, hi, note) = range_of(&panel(vec![-1e-6, 3e-6]));
        assert!(lo < -1e-6 && hi > 3e-6 && note.is_none());
        assert_eq!(
            range_of(&panel(vec![f64::NAN])).2.as_deref(),
            Some("no finite values")
        );
    }

    /// Ticks spaced 1, 2 or 5 times a power of ten get labels that differ, on axes from a
    /// micrometre to a hundred kilonewtons.
    #[test]
    fn tick_labels_tell_ticks_apart() {
        for (lo, hi) in [
            (-1.0, 1.0),
            (-3e-6, 5e-6),
            (0.0, 60.0),
            (1.8, 2.2),
            (-2.5e-4, 2.5e-4),
            (-1.2e5, 3.1e5),
            (7.99999, 8.00003),
        ] {
            let span: f64 = hi - lo;
            for step_m in [1.0, 2.0, 5.0] {
                let p = 10f64.powf((span / 10.0).log10().floor());
                let step = step_m * p;
                let first = (lo / step).ceil() as i64;
                let last = (hi / step).floor() as i64;
                let labels: Vec<String> = (first..=last)
                    .map(|k| tick_label(k as f64 * step, span))
                    .collect();
                let mut unique = labels.clone();
                unique.sort();
                unique.dedup();
                assert_eq!(
                    unique.len(),
                    labels.len(),
                    "{lo}..{hi} by {step}: {labels:?}"
                );
                assert!(
                    labels.iter().all(|l| l.len() <= 10 && l != "-0"),
                    "{labels:?}"
                );
            }
        }
        assert_eq!(tick_label(0.25, 1.0), "0.25");
        assert_eq!(tick_label(-1e-17, 2.0), "0");
        assert_eq!(tick_label(2.5e-9, 1e-8), "2.5e-9");
    }

    fn polar_with(charts: &[(String, Vec<Curve>)], headings: &[f64]) -> Vec<u8> {
        register_font();
        let fig = MarkedPolar {
            polar: Polar {
                title: "test",
                headings_deg: headings,
                charts,
            },
            mark: Mark {
                heading_deg: 90.0,
                label: "recommended 90°".into(),
                on_chart: 0,
            },
        };
        bitmap(&fig).unwrap()
    }

    /// Four polar charts fill their image: every third of its height holds drawing (before,
    /// two charts side by side left the lower third blank).
    #[test]
    fn polar_charts_fill_the_image() {
        let headings: Vec<f64> = (0..24).map(|k| k as f64 * 15.0).collect();
        let curve = |scale: f64| Curve {
            label: "c".into(),
            values: headings
                .iter()
                .map(|h| scale * (1.5 + h.to_radians().sin()))
                .collect(),
        };
        let charts: Vec<(String, Vec<Curve>)> = [1.0, 0.01, 3.0, 1e-5]
            .iter()
            .map(|&k| (format!("chart {k}"), vec![curve(k)]))
            .collect();
        let fig = Polar {
            title: "t",
            headings_deg: &headings,
            charts: &charts,
        };
        let (w, h) = fig.size();
        assert!(
            h as f64 / w as f64 > 0.9 && (h as f64 / w as f64) < 1.15,
            "{w}x{h}"
        );
        let buf = polar_with(&charts, &headings);
        let row_bytes = (w * 3) as usize;
        for third in 0..3 {
            let rows = (third * h as usize / 3)..((third + 1) * h as usize / 3);
            let inked = rows
                .flat_map(|r| buf[r * row_bytes..(r + 1) * row_bytes].chunks(3))
                .filter(|px| px.iter().any(|&c| c < 200))
                .count();
            let share = inked as f64 / (w as f64 * h as f64 / 3.0);
            // Lines are thin: 2 to 4 % of a third's pixels are drawn; the blank third of
            // the former layout had 0.5 % (its legend box).
            assert!(
                share > 0.01,
                "third {third}: {share:.4} of its pixels drawn"
            );
        }
    }

    #[test]
    fn nice_ceiling_rounds_up() {
        assert_eq!(nice_ceiling(0.73), 1.0);
        assert_eq!(nice_ceiling(1.7), 2.0);
        assert_eq!(nice_ceiling(2.2), 2.5);
        assert_eq!(nice_ceiling(31.0), 50.0);
    }
}
