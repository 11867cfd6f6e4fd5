//! The specimen: particle polygons filled by a scalar per particle through a colour map,
//! with a colour bar; outlines; walls; segments drawn over it (the crack pattern).

use std::path::Path;

use dem_core::geom::{Wall, glam::DVec2};
use plotters::prelude::*;

use crate::chart::tick_label;
use crate::colour::{Colour, ColourMap};
use crate::error::{PlotError, write_file};

/// The colour of a particle whose field value is not a number.
pub const NO_VALUE: Colour = Colour::rgb(0xf4, 0xf4, 0xf4);

/// The number of steps of a colour bar: one `<rect>` each.
pub const BAR_STEPS: usize = 64;

/// A scalar per particle drawn through a colour map, with a colour bar labelled by
/// `label` (with its unit, say `"displacement (mm)"`).
///
/// Values that are not finite are drawn in [`NO_VALUE`] and left out of the range.
///
/// ```
/// use dem_plot::{ColourMap, Field};
/// let f = Field::new(vec![0.0, 2.0, 1.0], "speed (m/s)").map(ColourMap::Viridis);
/// assert_eq!(f.range().unwrap(), (0.0, 2.0));
/// let f = f.range_fixed(0.0, 5.0);
/// assert_eq!(f.range().unwrap(), (0.0, 5.0));
/// assert!(Field::new(vec![f64::NAN], "x").range().is_none());
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Field {
    /// One value per polygon, in the polygons' order.
    pub values: Vec<f64>,
    /// The colour map.
    pub map: ColourMap,
    /// The colour bar's label, with the unit.
    pub label: String,
    /// The values at the ends of the colour bar; `None`: the smallest and largest finite
    /// values.
    pub fixed_range: Option<(f64, f64)>,
}

impl Field {
    /// `values` through [`ColourMap::Viridis`], the range from the values.
    pub fn new(values: Vec<f64>, label: impl Into<String>) -> Self {
        Self {
            values,
            map: ColourMap::Viridis,
            label: label.into(),
            fixed_range: None,
        }
    }

    /// The same field through `map`.
    pub fn map(mut self, map: ColourMap) -> Self {
        self.map = map;
        self
    }

    /// The same field with the colour bar from `lo` to `hi` (values outside are drawn in
    /// the end colours).
    pub fn range_fixed(mut self, lo: f64, hi: f64) -> Self {
        self.fixed_range = Some((lo, hi));
        self
    }

    /// The range of the colour bar: the fixed one, else that of the finite values (a
    /// range of zero width is widened: `[v, v + 1]` for 0, else ±5 %); `None` when no
    /// value is finite.
    pub fn range(&self) -> Option<(f64, f64)> {
        if let Some(r) = self.fixed_range {
            return Some(r);
        }
        let mut it = self.values.iter().copied().filter(|v| v.is_finite());
        let first = it.next()?;
        let (lo, hi) = it.fold((first, first), |(a, b), v| (a.min(v), b.max(v)));
        Some(if hi > lo {
            (lo, hi)
        } else if lo == 0.0 {
            (0.0, 1.0)
        } else {
            (lo - 0.05 * lo.abs(), hi + 0.05 * hi.abs())
        })
    }
}

/// How the polygons are filled.
///
/// ```
/// use dem_plot::{Colour, Fill};
/// assert_eq!(Fill::default(), Fill::Uniform(Colour::rgb(0xc8, 0xd4, 0xe8)));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub enum Fill {
    /// All in one colour.
    Uniform(Colour),
    /// A colour per polygon (phases, groups), without a colour bar.
    Colours(Vec<Colour>),
    /// A field through a colour map, with a colour bar.
    Field(Field),
}

impl Default for Fill {
    fn default() -> Self {
        Self::Uniform(Colour::rgb(0xc8, 0xd4, 0xe8))
    }
}

/// A straight segment drawn over the specimen: `width` in pixels (at least 1).
///
/// ```
/// use dem_core::geom::glam::DVec2;
/// let s = dem_plot::Segment::new([DVec2::ZERO, DVec2::X], dem_plot::Colour::CRACK, 2);
/// assert_eq!(s.width, 2);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// The two ends (m).
    pub ends: [DVec2; 2],
    /// Its colour.
    pub colour: Colour,
    /// Its stroke width in pixels.
    pub width: u32,
}

impl Segment {
    /// A segment between `ends`.
    pub fn new(ends: [DVec2; 2], colour: Colour, width: u32) -> Self {
        Self {
            ends,
            colour,
            width,
        }
    }
}

/// A picture of the specimen: the particles' polygons (their vertices in the world
/// frame, m) with a [`Fill`], optional outlines, the walls and segments drawn over them,
/// at equal scales in x and y.
///
/// Polygons with fewer than three vertices or with a vertex that is not finite are left
/// out (so are segments and walls with an end that is not finite); a picture with no
/// polygon left is refused ([`PlotError::NoData`]). The view is the polygons' bounding
/// box with a margin of 3 %, unless [`view`](Self::view) is set.
///
/// ```
/// use dem_core::geom::glam::DVec2;
/// use dem_plot::{Field, Fill, SpecimenPlot};
/// let square = |x: f64| vec![DVec2::new(x, 0.0), DVec2::new(x + 1.0, 0.0),
///                           DVec2::new(x + 1.0, 1.0), DVec2::new(x, 1.0)];
/// let plot = SpecimenPlot::new("three cells", vec![square(0.0), square(1.0), square(2.0)])
///     .fill(Fill::Field(Field::new(vec![0.0, 0.5, 1.0], "damage (–)")))
///     .outlines(dem_plot::Colour::GREY)
///     .wall([DVec2::new(-0.5, 0.0), DVec2::new(3.5, 0.0)]);
/// let path = std::env::temp_dir().join(format!("dem-plot-specimen-doc-{}.svg", std::process::id()));
/// dem_plot::write_specimen(&path, &plot).unwrap();
/// let svg = std::fs::read_to_string(&path).unwrap();
/// assert_eq!(svg.matches("<polygon").count(), 3);
/// assert!(svg.contains("damage (–)"));
/// # std::fs::remove_file(&path).unwrap();
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SpecimenPlot {
    /// The title above the picture.
    pub title: String,
    /// The particles' polygons, vertices in order around each (m).
    pub polygons: Vec<Vec<DVec2>>,
    /// How they are filled.
    pub fill: Fill,
    /// The colour of their outlines; `None`: no outlines.
    pub outline: Option<Colour>,
    /// The walls, as segments across the view (see [`wall_lines`](crate::wall_lines)).
    pub walls: Vec<[DVec2; 2]>,
    /// Segments over the particles (cracks, say).
    pub segments: Vec<Segment>,
    /// The lower-left and upper-right corners of the view (m); `None`: the polygons'
    /// bounding box with a margin.
    pub view: Option<[DVec2; 2]>,
    /// The width of the picture in pixels (0: 720). Its height follows from the view,
    /// at most 1000 pixels for the drawing (a tall view gets a narrower drawing).
    pub width: u32,
}

impl SpecimenPlot {
    /// The polygons in the default fill, no outlines, walls or segments.
    pub fn new(title: impl Into<String>, polygons: Vec<Vec<DVec2>>) -> Self {
        Self {
            title: title.into(),
            polygons,
            ..Self::default()
        }
    }

    /// The same picture filled by `fill`.
    pub fn fill(mut self, fill: Fill) -> Self {
        self.fill = fill;
        self
    }

    /// The same picture with the polygons outlined in `colour`.
    pub fn outlines(mut self, colour: Colour) -> Self {
        self.outline = Some(colour);
        self
    }

    /// The same picture with a wall drawn between `ends`.
    pub fn wall(mut self, ends: [DVec2; 2]) -> Self {
        self.walls.push(ends);
        self
    }

    /// The same picture with `segments` drawn over it.
    pub fn segments(mut self, segments: impl IntoIterator<Item = Segment>) -> Self {
        self.segments.extend(segments);
        self
    }

    /// The same picture of the view from `min` to `max` (m).
    pub fn view(mut self, min: DVec2, max: DVec2) -> Self {
        self.view = Some([min, max]);
        self
    }

    /// The same picture with `walls` drawn across its view (the view set with
    /// [`view`](Self::view), else [`view_box`] of the polygons; see
    /// [`wall_lines`](crate::wall_lines)). Set the view first if it is to be another.
    ///
    /// ```
    /// use dem_core::geom::{Wall, glam::DVec2};
    /// let tri = vec![DVec2::ZERO, DVec2::X, DVec2::Y];
    /// let floor = Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap();
    /// let plot = dem_plot::SpecimenPlot::new("on the floor", vec![tri]).clipped_walls(&[floor]);
    /// assert_eq!(plot.walls.len(), 1);
    /// assert!((plot.walls[0][0].x - 1.03).abs() < 1e-12);
    /// ```
    pub fn clipped_walls(mut self, walls: &[Wall]) -> Self {
        if let Some([min, max]) = self.view.or_else(|| view_box(&self.polygons)) {
            self.walls.extend(crate::wall_lines(walls, min, max));
        }
        self
    }

    /// The same picture `width` pixels wide.
    pub fn width(mut self, width: u32) -> Self {
        self.width = width;
        self
    }
}

/// The crack pattern: the polygons pale, with outlines, and `cracks` (segments between
/// the broken pairs' centroids, or along their shared edges: see
/// [`centroid_segments`](crate::centroid_segments) and
/// [`shared_edge_segments`](crate::shared_edge_segments)) drawn over them in dark red.
///
/// ```
/// use dem_core::geom::glam::DVec2;
/// let tri = |x: f64| vec![DVec2::new(x, 0.0), DVec2::new(x + 1.0, 0.0), DVec2::new(x, 1.0)];
/// let plot = dem_plot::crack_pattern("cracks", vec![tri(0.0), tri(2.0)],
///     vec![[DVec2::new(1.0, 0.0), DVec2::new(1.0, 1.0)]]);
/// let svg = dem_plot::specimen_svg(&plot).unwrap();
/// assert_eq!(svg.matches("<polygon").count(), 2);
/// assert!(svg.contains(&dem_plot::Colour::CRACK.hex().to_uppercase()));
/// ```
pub fn crack_pattern(
    title: impl Into<String>,
    polygons: Vec<Vec<DVec2>>,
    cracks: Vec<[DVec2; 2]>,
) -> SpecimenPlot {
    SpecimenPlot::new(title, polygons)
        .fill(Fill::Uniform(Colour::PALE))
        .outlines(Colour::rgb(0xc4, 0xc4, 0xc4))
        .segments(
            cracks
                .into_iter()
                .map(|e| Segment::new(e, Colour::CRACK, 2)),
        )
}

/// The default view of `polygons`: the bounding box of those that are drawn (three or
/// more vertices, all finite), with a margin of 3 % of its larger side; `None` when none
/// is drawn.
///
/// ```
/// use dem_core::geom::glam::DVec2;
/// let tri = vec![DVec2::ZERO, DVec2::new(2.0, 0.0), DVec2::new(0.0, 1.0)];
/// let [min, max] = dem_plot::view_box(&[tri]).unwrap();
/// assert!(min.distance(DVec2::splat(-0.06)) < 1e-12 && max.distance(DVec2::new(2.06, 1.06)) < 1e-12);
/// assert!(dem_plot::view_box(&[]).is_none());
/// ```
pub fn view_box(polygons: &[Vec<DVec2>]) -> Option<[DVec2; 2]> {
    let (mut a, mut b) = (DVec2::INFINITY, DVec2::NEG_INFINITY);
    for p in polygons
        .iter()
        .filter(|p| p.len() >= 3 && finite(p))
        .flatten()
    {
        a = a.min(*p);
        b = b.max(*p);
    }
    if !(a.is_finite() && b.is_finite()) {
        return None;
    }
    let pad = 0.03 * (b - a).max_element().max(f64::MIN_POSITIVE);
    Some([a - DVec2::splat(pad), b + DVec2::splat(pad)])
}

fn finite(points: &[DVec2]) -> bool {
    points.iter().all(|p| p.is_finite())
}

/// The picture as an SVG document; see [`SpecimenPlot`] for what is left out. Fails with
/// [`PlotError::NoData`] when no polygon can be drawn or a field has no finite value,
/// [`PlotError::Mismatch`] when a field or a colour list has not one entry per polygon,
/// [`PlotError::InvalidValue`] for a view that is empty or not finite or a colour bar
/// range that is not increasing.
///
/// ```
/// use dem_core::geom::glam::DVec2;
/// use dem_plot::{Field, Fill, PlotError, SpecimenPlot};
/// let tri = vec![DVec2::ZERO, DVec2::X, DVec2::Y];
/// let plot = SpecimenPlot::new("one", vec![tri]).fill(Fill::Field(Field::new(vec![1.0, 2.0], "v (m/s)")));
/// let e = dem_plot::specimen_svg(&plot).unwrap_err();
/// assert!(matches!(e, PlotError::Mismatch { expected: 1, found: 2, .. }), "{e}");
/// ```
pub fn specimen_svg(plot: &SpecimenPlot) -> Result<String, PlotError> {
    let title = &plot.title;
    let n = plot.polygons.len();
    let mismatch = |what, found| PlotError::Mismatch {
        plot: title.clone(),
        what,
        expected: n,
        found,
    };
    let colours: Vec<Colour> = match &plot.fill {
        Fill::Uniform(c) => vec![*c; n],
        Fill::Colours(c) if c.len() != n => return Err(mismatch("colours", c.len())),
        Fill::Colours(c) => c.clone(),
        Fill::Field(f) if f.values.len() != n => {
            return Err(mismatch("field values", f.values.len()));
        }
        Fill::Field(f) => {
            let (lo, hi) = field_range(plot, f)?;
            f.values
                .iter()
                .map(|&v| {
                    if v.is_finite() {
                        f.map.colour(v, lo, hi)
                    } else {
                        NO_VALUE
                    }
                })
                .collect()
        }
    };
    let drawn: Vec<usize> = (0..n)
        .filter(|&i| plot.polygons[i].len() >= 3 && finite(&plot.polygons[i]))
        .collect();
    if drawn.is_empty() {
        return Err(PlotError::no_data(
            title,
            if n == 0 {
                "there are no polygons"
            } else {
                "no polygon has three or more finite vertices"
            },
        ));
    }
    let [min, max] = match plot.view {
        Some([a, b]) => {
            if !(a.is_finite() && b.is_finite() && b.x > a.x && b.y > a.y) {
                return Err(PlotError::InvalidValue {
                    plot: title.clone(),
                    name: "view",
                    value: format!("{a} to {b}"),
                    reason: "the view's corners must be finite, the upper right above and right of the lower left",
                });
            }
            [a, b]
        }
        None => view_box(&plot.polygons).expect("a polygon is drawn"),
    };
    let bar = matches!(plot.fill, Fill::Field(_));
    let width = if plot.width == 0 {
        720
    } else {
        plot.width.max(200)
    };
    let (margin, caption, bar_width) = (12u32, 34u32, if bar { 130 } else { 0 });
    let extent = max - min;
    let avail = f64::from(width - 2 * margin - bar_width);
    let scale = (avail / extent.x).min(1000.0 / extent.y);
    let (draw_w, draw_h) = (
        (extent.x * scale).round().max(1.0) as u32,
        (extent.y * scale).round().max(1.0) as u32,
    );
    let height = draw_h + 2 * margin + caption;
    let fail = |e: &dyn std::fmt::Display| PlotError::draw(title, e);

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail(&e))?;
        let root = root
            .titled(title, ("sans-serif", 16))
            .map_err(|e| fail(&e))?;
        let (left, right) = root.split_horizontally(width - bar_width);
        let area = left.margin(0, margin, margin, margin);
        let area = area.shrink((0, 0), (draw_w, draw_h));
        let mut ctx = ChartBuilder::on(&area)
            .build_cartesian_2d(min.x..max.x, min.y..max.y)
            .map_err(|e| fail(&e))?;
        let xy = |p: &DVec2| (p.x, p.y);
        ctx.draw_series(drawn.iter().map(|&i| {
            Polygon::new(
                plot.polygons[i].iter().map(xy).collect::<Vec<_>>(),
                colours[i].rgb_color().filled(),
            )
        }))
        .map_err(|e| fail(&e))?;
        if let Some(outline) = plot.outline {
            let style = ShapeStyle::from(outline.rgb_color()).stroke_width(1);
            ctx.draw_series(drawn.iter().map(|&i| {
                let p = &plot.polygons[i];
                PathElement::new(p.iter().chain(&p[..1]).map(xy).collect::<Vec<_>>(), style)
            }))
            .map_err(|e| fail(&e))?;
        }
        let walls = plot.walls.iter().filter(|w| finite(&w[..]));
        let wall_style = ShapeStyle::from(Colour::GREY.rgb_color()).stroke_width(3);
        ctx.draw_series(walls.map(|w| PathElement::new(vec![xy(&w[0]), xy(&w[1])], wall_style)))
            .map_err(|e| fail(&e))?;
        let segments = plot.segments.iter().filter(|s| finite(&s.ends));
        ctx.draw_series(segments.map(|s| {
            let style = ShapeStyle::from(s.colour.rgb_color()).stroke_width(s.width.max(1));
            PathElement::new(vec![xy(&s.ends[0]), xy(&s.ends[1])], style)
        }))
        .map_err(|e| fail(&e))?;
        if let Fill::Field(f) = &plot.fill {
            let (lo, hi) = field_range(plot, f)?;
            colour_bar(&right, f, lo, hi, draw_h.min(400)).map_err(|e| fail(&e))?;
        }
        root.present().map_err(|e| fail(&e))?;
    }
    Ok(svg)
}

/// The colour bar's range, checked.
fn field_range(plot: &SpecimenPlot, f: &Field) -> Result<(f64, f64), PlotError> {
    let (lo, hi) = f.range().ok_or_else(|| {
        PlotError::no_data(
            &plot.title,
            format!("the field `{}` has no finite value", f.label),
        )
    })?;
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return Err(PlotError::InvalidValue {
            plot: plot.title.clone(),
            name: "fixed_range",
            value: format!("({lo}, {hi})"),
            reason: "the colour bar's range must be finite and increasing",
        });
    }
    Ok((lo, hi))
}

/// The colour bar: [`BAR_STEPS`] rectangles from `lo` to `hi`, ticks and the label.
fn colour_bar(
    area: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    field: &Field,
    lo: f64,
    hi: f64,
    height: u32,
) -> Result<(), DrawingAreaErrorKind<std::io::Error>> {
    let (_, h) = area.dim_in_pixel();
    let top = 12;
    let bottom = h.saturating_sub(top + height).max(12);
    let mut bar = ChartBuilder::on(area)
        .margin_top(top)
        .margin_bottom(bottom)
        .margin_left(20)
        .margin_right(6)
        .set_label_area_size(LabelAreaPosition::Right, 78)
        .build_cartesian_2d(0f64..1f64, lo..hi)?;
    let format = |v: &f64| tick_label(*v);
    bar.configure_mesh()
        .disable_x_mesh()
        .disable_y_mesh()
        .disable_x_axis()
        .y_labels(6)
        .y_label_formatter(&format)
        .y_desc(&field.label)
        .label_style(("sans-serif", 12))
        .axis_desc_style(("sans-serif", 13))
        .draw()?;
    let step = (hi - lo) / BAR_STEPS as f64;
    bar.draw_series((0..BAR_STEPS).map(|k| {
        let (a, b) = (lo + step * k as f64, lo + step * (k + 1) as f64);
        let colour = field.map.colour(0.5 * (a + b), lo, hi);
        Rectangle::new([(0.0, a), (1.0, b)], colour.rgb_color().filled())
    }))?;
    Ok(())
}

/// Writes the picture to the SVG file `path` (its folder created if needed); see
/// [`specimen_svg`].
pub fn write_specimen(path: impl AsRef<Path>, plot: &SpecimenPlot) -> Result<(), PlotError> {
    let svg = specimen_svg(plot)?;
    write_file(path.as_ref(), &svg)
}
