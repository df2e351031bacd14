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

fn range_of(panel: &Panel) -> (f64, f64) {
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
        return (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.08).max(1e-9);
    (lo - pad, hi + pad)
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
    for (k, (area, panel)) in areas.iter().zip(panels).enumerate() {
        let (lo, hi) = range_of(panel);
        let mut chart = ChartBuilder::on(area)
            .margin(8)
            .x_label_area_size(if k + 1 == panels.len() { 36 } else { 22 })
            .y_label_area_size(70)
            .build_cartesian_2d(t0..t1.max(t0 + 1e-9), lo..hi)
            .map_err(perr("chart"))?;
        let mut mesh = chart.configure_mesh();
        mesh.y_desc(panel.y_label.as_str())
            .y_label_formatter(&|v| tick(*v))
            .x_label_formatter(&|v| tick(*v))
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

/// Size of every figure, pixels.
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
}

/// Writes `figure` as `<base>.svg` and `<base>.png`; returns both paths.
pub fn write(base: &Path, figure: &impl Figure) -> Result<(PathBuf, PathBuf), PlotError> {
    register_font();
    let svg = base.with_extension("svg");
    let png_path = base.with_extension("png");
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, SIZE).into_drawing_area();
        figure.draw(&root)?;
    }
    std::fs::write(&svg, text)
        .map_err(|e| PlotError(format!("cannot write {}: {e}", svg.display())))?;
    let mut buf = vec![0u8; (SIZE.0 * SIZE.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, SIZE).into_drawing_area();
        figure.draw(&root)?;
    }
    write_png(&png_path, &buf, SIZE)?;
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

/// Curves against heading on polar axes: one chart per entry of `charts`, side by side.
/// Heading chi is drawn from the bow (up) counter-clockwise towards port (left), as the
/// waves travel; the radius is the value.
pub struct Polar<'a> {
    pub title: &'a str,
    pub headings_deg: &'a [f64],
    /// (chart title, curves); every curve has one value per heading.
    pub charts: &'a [(String, Vec<Curve>)],
}

impl Figure for Polar<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE).map_err(perr("fill"))?;
        let root = root.titled(self.title, (FONT, 22)).map_err(perr("title"))?;
        let areas = root.split_evenly((1, self.charts.len().max(1)));
        for (area, (name, curves)) in areas.iter().zip(self.charts) {
            let r_max = curves
                .iter()
                .flat_map(|c| c.values.iter().copied())
                .filter(|v| v.is_finite())
                .fold(0.0f64, f64::max)
                .max(1e-9);
            let r_axis = nice_ceiling(r_max);
            let lim = r_axis * 1.25;
            // Square plotting area, so that circles are round.
            let (w, h) = area.dim_in_pixel();
            let side = w.min(h.saturating_sub(30));
            let area = area.margin(
                0,
                h.saturating_sub(side + 30),
                (w - side) / 2,
                (w - side) / 2,
            );
            let mut chart = ChartBuilder::on(&area)
                .margin(12)
                .caption(name.as_str(), (FONT, 17))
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
                chart
                    .draw_series(std::iter::once(Text::new(
                        trim(r),
                        (r * 0.05, r),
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
                let (lx, ly) = polar_xy(r_axis * 1.13, chi);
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
                    .map(|(&h, &v)| polar_xy(v, h))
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
            chart
                .configure_series_labels()
                .label_font((FONT, 13))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(SeriesLabelPosition::LowerRight)
                .draw()
                .map_err(perr("legend"))?;
        }
        root.present().map_err(perr("present"))?;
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

/// A tick label: at most three decimals, no trailing zeros, and no "-0".
fn tick(x: f64) -> String {
    let s = trim(x);
    if s == "-0" { "0".to_string() } else { s }
}

fn trim(x: f64) -> String {
    let s = format!("{x:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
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

    #[test]
    fn nice_ceiling_rounds_up() {
        assert_eq!(nice_ceiling(0.73), 1.0);
        assert_eq!(nice_ceiling(1.7), 2.0);
        assert_eq!(nice_ceiling(2.2), 2.5);
        assert_eq!(nice_ceiling(31.0), 50.0);
    }
}
