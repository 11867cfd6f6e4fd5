//! x–y line charts: several named series, axis labels with their units, a legend.

use std::path::Path;

use plotters::coord::combinators::IntoLogRange;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

use crate::colour::Colour;
use crate::error::{PlotError, write_file};

/// How an axis maps its values.
///
/// ```
/// assert_eq!(dem_plot::Scale::default(), dem_plot::Scale::Linear);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Scale {
    /// Evenly spaced values.
    #[default]
    Linear,
    /// Evenly spaced decades; only positive values can be drawn.
    Log,
}

impl Scale {
    fn drawable(self, v: f64) -> bool {
        v.is_finite() && (self == Self::Linear || v > 0.0)
    }
}

/// One curve of a [`LineChart`]: a name for the legend and its points, joined by a line
/// in the given order.
///
/// ```
/// use dem_plot::{Colour, Series};
/// let s = Series::new("F", vec![(0.0, 0.0), (1e-3, 5.0)]).colour(Colour::BLACK).markers();
/// assert_eq!(s.points.len(), 2);
/// assert!(s.markers);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// The name in the legend.
    pub name: String,
    /// The points (x, y), in the chart's units.
    pub points: Vec<(f64, f64)>,
    /// Its colour; `None`: the [`PALETTE`](crate::PALETTE) colour of its place.
    pub colour: Option<Colour>,
    /// Whether a marker is drawn at each point.
    pub markers: bool,
}

impl Series {
    /// A series named `name` through `points`, in the palette's colour, without markers.
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.into(),
            points,
            colour: None,
            markers: false,
        }
    }

    /// The same series in `colour`.
    pub fn colour(mut self, colour: Colour) -> Self {
        self.colour = Some(colour);
        self
    }

    /// The same series with a marker at each point.
    pub fn markers(mut self) -> Self {
        self.markers = true;
        self
    }
}

/// Where the legend goes.
///
/// ```
/// assert_eq!(dem_plot::Legend::default(), dem_plot::Legend::UpperLeft);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Legend {
    /// Inside the plot, upper left.
    #[default]
    UpperLeft,
    /// Inside the plot, upper right.
    UpperRight,
    /// Inside the plot, lower left.
    LowerLeft,
    /// Inside the plot, lower right.
    LowerRight,
    /// No legend.
    None,
}

/// An x–y chart: a title, the axes' labels (with their units, say `"displacement (mm)"`),
/// the series, the axes' scales and optional notes (lines of text beside the plot).
///
/// Points that cannot be drawn (NaN or infinite, or not positive on a logarithmic axis)
/// are left out and the series' line is broken there. The axes span the points that
/// can be drawn, with a margin; a chart with no such point is refused
/// ([`PlotError::NoData`]).
///
/// ```
/// use dem_plot::{LineChart, Series};
/// let u: Vec<f64> = (0..=50).map(|k| k as f64 * 1e-5).collect();
/// let chart = LineChart::new("load–displacement", "displacement (mm)", "force (kN)")
///     .series(Series::new("top platen", u.iter().map(|&u| (u * 1e3, 2e4 * u)).collect()))
///     .series(Series::new("bottom platen", u.iter().map(|&u| (u * 1e3, 1.9e4 * u)).collect()));
/// let path = std::env::temp_dir().join(format!("dem-plot-chart-doc-{}.svg", std::process::id()));
/// dem_plot::write_line_chart(&path, &chart).unwrap();
/// let svg = std::fs::read_to_string(&path).unwrap();
/// assert!(svg.contains("top platen") && svg.contains("force (kN)"));
/// # std::fs::remove_file(&path).unwrap();
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct LineChart {
    /// The title above the plot.
    pub title: String,
    /// The label of the x axis, with its unit.
    pub x_label: String,
    /// The label of the y axis, with its unit.
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
    /// The scale of the x axis.
    pub x_scale: Scale,
    /// The scale of the y axis.
    pub y_scale: Scale,
    /// Where the legend goes.
    pub legend: Legend,
    /// Lines of text in a column right of the plot (none: no column).
    pub notes: Vec<String>,
    /// Width and height of the picture in pixels.
    pub size: (u32, u32),
}

impl LineChart {
    /// An empty linear chart of 720 × 480 pixels, the legend upper left.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
            legend: Legend::UpperLeft,
            notes: Vec::new(),
            size: (720, 480),
        }
    }

    /// The same chart with `series` added after the others.
    pub fn series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// The same chart with these scales.
    ///
    /// ```
    /// use dem_plot::{LineChart, Scale};
    /// let c = LineChart::new("cost", "s", "error").scales(Scale::Log, Scale::Log);
    /// assert_eq!((c.x_scale, c.y_scale), (Scale::Log, Scale::Log));
    /// ```
    pub fn scales(mut self, x: Scale, y: Scale) -> Self {
        self.x_scale = x;
        self.y_scale = y;
        self
    }

    /// The same chart with its legend at `legend`.
    pub fn legend(mut self, legend: Legend) -> Self {
        self.legend = legend;
        self
    }

    /// The same chart with a line of notes added.
    pub fn note(mut self, line: impl Into<String>) -> Self {
        self.notes.push(line.into());
        self
    }

    /// The same chart `width` × `height` pixels.
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.size = (width, height);
        self
    }
}

/// The chart as an SVG document. See [`LineChart`] for the points that are left out;
/// fails with [`PlotError::NoData`] when no point can be drawn, with
/// [`PlotError::InvalidValue`] for a picture smaller than 200 × 150 pixels.
///
/// ```
/// use dem_plot::{LineChart, Scale, Series};
/// let chart = LineChart::new("error against cost", "cost (s)", "error (m)")
///     .scales(Scale::Log, Scale::Log)
///     // The point at zero cost cannot be drawn on a log axis: it is left out.
///     .series(Series::new("Gear", vec![(0.0, 1.0), (1e-3, 1e-6), (1e-2, 1e-9)]).markers());
/// let svg = dem_plot::line_chart_svg(&chart).unwrap();
/// assert!(svg.starts_with("<svg") && svg.contains("Gear"));
/// ```
pub fn line_chart_svg(chart: &LineChart) -> Result<String, PlotError> {
    let (w, h) = chart.size;
    if w < 200 || h < 150 {
        return Err(PlotError::InvalidValue {
            plot: chart.title.clone(),
            name: "size",
            value: format!("{w} × {h}"),
            reason: "a chart needs at least 200 × 150 pixels",
        });
    }
    if chart.series.is_empty() {
        return Err(PlotError::no_data(&chart.title, "the chart has no series"));
    }
    let (sx, sy) = (chart.x_scale, chart.y_scale);
    let mut bounds: Option<[f64; 4]> = None;
    for &(x, y) in chart.series.iter().flat_map(|s| &s.points) {
        if sx.drawable(x) && sy.drawable(y) {
            let b = bounds.get_or_insert([x, x, y, y]);
            *b = [b[0].min(x), b[1].max(x), b[2].min(y), b[3].max(y)];
        }
    }
    let Some([x0, x1, y0, y1]) = bounds else {
        return Err(PlotError::no_data(
            &chart.title,
            match (sx, sy) {
                (Scale::Linear, Scale::Linear) => "no series has a finite point",
                _ => "no series has a finite point with positive coordinates on the log axes",
            },
        ));
    };
    let (x0, x1) = padded(x0, x1, sx);
    let (y0, y1) = padded(y0, y1, sy);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        let fail = |e: &dyn std::fmt::Display| PlotError::draw(&chart.title, e);
        root.fill(&WHITE).map_err(|e| fail(&e))?;
        let plot = if chart.notes.is_empty() {
            root.clone()
        } else {
            let (plot, side) = root.split_horizontally(w.saturating_sub(250).max(w / 2));
            for (k, line) in chart.notes.iter().enumerate() {
                side.draw(&Text::new(
                    line.clone(),
                    (6, 60 + 18 * k as i32),
                    ("sans-serif", 12)
                        .into_font()
                        .color(&RGBColor(0x44, 0x44, 0x44)),
                ))
                .map_err(|e| fail(&e))?;
            }
            plot
        };
        match (sx, sy) {
            (Scale::Linear, Scale::Linear) => draw(&plot, chart, x0..x1, y0..y1),
            (Scale::Log, Scale::Linear) => draw(&plot, chart, (x0..x1).log_scale(), y0..y1),
            (Scale::Linear, Scale::Log) => draw(&plot, chart, x0..x1, (y0..y1).log_scale()),
            (Scale::Log, Scale::Log) => {
                draw(&plot, chart, (x0..x1).log_scale(), (y0..y1).log_scale())
            }
        }?;
        root.present().map_err(|e| fail(&e))?;
    }
    Ok(svg)
}

/// Writes the chart to the SVG file `path` (its folder created if needed); see
/// [`line_chart_svg`].
pub fn write_line_chart(path: impl AsRef<Path>, chart: &LineChart) -> Result<(), PlotError> {
    let svg = line_chart_svg(chart)?;
    write_file(path.as_ref(), &svg)
}

/// The axis range of values in [lo, hi]: 5 % wider on each side (linear), or 5 % of the
/// decades spanned, at least 0.05 of a decade (log); a single value gets a range around it.
fn padded(lo: f64, hi: f64, scale: Scale) -> (f64, f64) {
    match scale {
        Scale::Linear => {
            let span = hi - lo;
            if span > 0.0 && span.is_finite() {
                (lo - 0.05 * span, hi + 0.05 * span)
            } else {
                let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
                (lo - d, hi + d)
            }
        }
        Scale::Log => {
            let (a, b) = (lo.log10(), hi.log10());
            let pad = 0.05 * (b - a).max(1.0);
            (10f64.powf(a - pad), 10f64.powf(b + pad))
        }
    }
}

/// A tick label: short, without trailing zeros.
pub(crate) fn tick_label(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 1e-3 && v.abs() < 1e5 {
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        if s == "-0" { "0".into() } else { s.to_owned() }
    } else {
        format!("{v:.1e}")
    }
}

/// The runs of drawable points of `points`, split where a point cannot be drawn.
fn runs(points: &[(f64, f64)], sx: Scale, sy: Scale) -> Vec<Vec<(f64, f64)>> {
    let mut runs = vec![Vec::new()];
    for &(x, y) in points {
        if sx.drawable(x) && sy.drawable(y) {
            runs.last_mut().expect("never empty").push((x, y));
        } else if !runs.last().expect("never empty").is_empty() {
            runs.push(Vec::new());
        }
    }
    runs.retain(|r| !r.is_empty());
    runs
}

fn draw<X, Y>(
    area: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    chart: &LineChart,
    x: X,
    y: Y,
) -> Result<(), PlotError>
where
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let fail = |e: &dyn std::fmt::Display| PlotError::draw(&chart.title, e);
    let mut ctx = ChartBuilder::on(area)
        .caption(&chart.title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d(x, y)
        .map_err(|e| fail(&e))?;
    let format = |v: &f64| tick_label(*v);
    ctx.configure_mesh()
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .x_label_formatter(&format)
        .y_label_formatter(&format)
        .light_line_style(RGBColor(0xee, 0xee, 0xee))
        .bold_line_style(RGBColor(0xdd, 0xdd, 0xdd))
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 14))
        .draw()
        .map_err(|e| fail(&e))?;
    let (sx, sy) = (chart.x_scale, chart.y_scale);
    for (k, series) in chart.series.iter().enumerate() {
        let colour = series.colour.unwrap_or(Colour::series(k)).rgb_color();
        let style = ShapeStyle::from(colour).stroke_width(2);
        let runs = runs(&series.points, sx, sy);
        for (r, run) in runs.iter().enumerate() {
            let drawn = ctx
                .draw_series(LineSeries::new(run.iter().copied(), style))
                .map_err(|e| fail(&e))?;
            if r == 0 && chart.legend != Legend::None {
                drawn
                    .label(&series.name)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
            }
            if series.markers {
                ctx.draw_series(
                    run.iter()
                        .map(|&p| Circle::new(p, 3, ShapeStyle::from(colour).filled())),
                )
                .map_err(|e| fail(&e))?;
            }
        }
    }
    let position = match chart.legend {
        Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
        Legend::UpperRight => SeriesLabelPosition::UpperRight,
        Legend::LowerLeft => SeriesLabelPosition::LowerLeft,
        Legend::LowerRight => SeriesLabelPosition::LowerRight,
        Legend::None => return Ok(()),
    };
    ctx.configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(0x99, 0x99, 0x99))
        .label_font(("sans-serif", 13))
        .draw()
        .map_err(|e| fail(&e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_nan_breaks_the_line() {
        let r = runs(
            &[(0.0, 1.0), (1.0, f64::NAN), (2.0, 3.0), (3.0, 4.0)],
            Scale::Linear,
            Scale::Linear,
        );
        assert_eq!(r, vec![vec![(0.0, 1.0)], vec![(2.0, 3.0), (3.0, 4.0)]]);
        let r = runs(&[(0.0, 1.0), (1.0, 2.0)], Scale::Log, Scale::Linear);
        assert_eq!(r, vec![vec![(1.0, 2.0)]]);
    }

    #[test]
    fn ranges_are_padded_and_never_empty() {
        assert_eq!(padded(0.0, 10.0, Scale::Linear), (-0.5, 10.5));
        assert_eq!(padded(0.0, 0.0, Scale::Linear), (-1.0, 1.0));
        assert_eq!(padded(2.0, 2.0, Scale::Linear), (1.8, 2.2));
        let (a, b) = padded(1e-3, 1e2, Scale::Log);
        assert!((a.log10() + 3.25).abs() < 1e-12 && (b.log10() - 2.25).abs() < 1e-12);
        let (a, b) = padded(1.0, 1.0, Scale::Log);
        assert!((a.log10() + 0.05).abs() < 1e-12 && (b.log10() - 0.05).abs() < 1e-12);
    }

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(tick_label(0.5), "0.5");
        assert_eq!(tick_label(-0.0), "0");
        assert_eq!(tick_label(2e-6), "2.0e-6");
        assert_eq!(tick_label(1500.0), "1500");
    }
}
