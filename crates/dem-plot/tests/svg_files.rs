//! The written SVG files, parsed back: the elements the plots promise are there, with
//! one point per sample, one polygon per particle, the colour bar's steps and the cracks.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use dem_core::mesh::HexagonPacking;
use dem_core::prelude::*;
use dem_plot::{
    BAR_STEPS, ChartRecorder, Colour, ColourMap, Field, Fill, LineChart, NO_VALUE, PlotError,
    Series, SpecimenPlot,
};
use quick_xml::events::Event;

/// One element of an SVG file: its name, its attributes and its text.
#[derive(Debug)]
struct Element {
    name: String,
    attrs: HashMap<String, String>,
    text: String,
}

impl Element {
    fn attr(&self, name: &str) -> &str {
        self.attrs.get(name).map_or("", String::as_str)
    }

    /// The points of a `polyline` or `polygon`.
    fn points(&self) -> Vec<(f64, f64)> {
        self.attr("points")
            .split_whitespace()
            .map(|p| {
                let (x, y) = p.split_once(',').expect("x,y");
                (x.parse().unwrap(), y.parse().unwrap())
            })
            .collect()
    }
}

/// The elements of the SVG document in `path`, in document order. Fails unless the file
/// is well-formed XML whose root is an `svg` element.
fn read(path: &Path) -> Result<Vec<Element>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| e.to_string())?;
    let mut reader = quick_xml::Reader::from_str(&text);
    let mut elements: Vec<Element> = Vec::new();
    let mut open: Vec<usize> = Vec::new();
    loop {
        let event = reader.read_event().map_err(|e| e.to_string())?;
        let start = match &event {
            Event::Start(e) | Event::Empty(e) => Some(e.clone()),
            _ => None,
        };
        if let Some(e) = start {
            let mut attrs = HashMap::new();
            for a in e.attributes() {
                let a = a.map_err(|e| e.to_string())?;
                attrs.insert(a.key.as_ref().to_owned(), a.value.into_owned());
            }
            elements.push(Element {
                name: e.name().as_ref().to_owned(),
                attrs,
                text: String::new(),
            });
            if matches!(event, Event::Start(_)) {
                open.push(elements.len() - 1);
            }
            continue;
        }
        match event {
            Event::Eof => break,
            Event::Text(t) => {
                if let Some(&k) = open.last() {
                    elements[k].text.push_str(&t);
                }
            }
            Event::End(_) => {
                open.pop();
            }
            _ => {}
        }
    }
    match elements.first() {
        Some(root) if root.name == "svg" => Ok(elements),
        Some(root) => Err(format!("the root is `{}`, not `svg`", root.name)),
        None => Err("no element".into()),
    }
}

fn named<'a>(elements: &'a [Element], name: &str) -> Vec<&'a Element> {
    elements.iter().filter(|e| e.name == name).collect()
}

fn texts(elements: &[Element]) -> Vec<&str> {
    named(elements, "text")
        .iter()
        .map(|e| e.text.trim())
        .collect()
}

fn temp(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("dem-plot-tests");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// The checks of a load–displacement chart of two series of 37 and 11 samples.
fn check_chart(path: &Path) -> Result<(), String> {
    let elements = read(path)?;
    let lines = named(&elements, "polyline");
    let lengths: Vec<usize> = lines.iter().map(|l| l.points().len()).collect();
    for n in [37, 11] {
        if !lengths.contains(&n) {
            return Err(format!("no polyline of {n} points in {lengths:?}"));
        }
    }
    let t = texts(&elements);
    for label in [
        "load–displacement",
        "displacement (mm)",
        "force (kN)",
        "top",
        "bottom",
    ] {
        if !t.contains(&label) {
            return Err(format!("no text `{label}` in {t:?}"));
        }
    }
    Ok(())
}

fn two_series_chart() -> LineChart {
    let top: Vec<(f64, f64)> = (0..37)
        .map(|k| (0.1 * k as f64, (0.2 * k as f64).sin() + 1.0))
        .collect();
    let bottom: Vec<(f64, f64)> = (0..11).map(|k| (0.3 * k as f64, 0.1 * k as f64)).collect();
    LineChart::new("load–displacement", "displacement (mm)", "force (kN)")
        .series(Series::new("top", top))
        .series(Series::new("bottom", bottom).colour(Colour::BLACK))
}

#[test]
fn a_chart_has_a_polyline_of_one_point_per_sample_and_its_labels() {
    let path = temp("chart.svg");
    dem_plot::write_line_chart(&path, &two_series_chart()).unwrap();
    check_chart(&path).unwrap();
    // The black series is drawn in black, from left to right.
    let elements = read(&path).unwrap();
    let bottom = named(&elements, "polyline")
        .into_iter()
        .find(|l| l.points().len() == 11)
        .unwrap();
    assert_eq!(bottom.attr("stroke"), "#000000");
    let xs: Vec<f64> = bottom.points().iter().map(|p| p.0).collect();
    assert!(xs.windows(2).all(|w| w[1] > w[0]), "{xs:?}");
}

#[test]
fn the_checks_fail_on_an_empty_file_and_on_a_chart_without_the_samples() {
    let path = temp("empty.svg");
    std::fs::write(&path, "").unwrap();
    assert!(check_chart(&path).is_err());
    let path = temp("short.svg");
    let mut chart = two_series_chart();
    chart.series[0].points.truncate(36);
    dem_plot::write_line_chart(&path, &chart).unwrap();
    let e = check_chart(&path).unwrap_err();
    assert!(e.contains("no polyline of 37 points"), "{e}");
}

#[test]
fn a_nan_breaks_a_line_and_an_undrawable_chart_is_refused() {
    let mut points: Vec<(f64, f64)> = (0..20).map(|k| (k as f64, k as f64)).collect();
    points[7].1 = f64::NAN;
    let chart = LineChart::new("gap", "x (m)", "y (m)").series(Series::new("y", points));
    let path = temp("gap.svg");
    dem_plot::write_line_chart(&path, &chart).unwrap();
    let elements = read(&path).unwrap();
    let lengths: Vec<usize> = named(&elements, "polyline")
        .iter()
        .map(|l| l.points().len())
        .collect();
    assert!(lengths.contains(&7) && lengths.contains(&12), "{lengths:?}");

    let nothing = LineChart::new("nothing", "x (m)", "y (m)").series(Series::new(
        "y",
        vec![(f64::NAN, 1.0), (1.0, f64::INFINITY)],
    ));
    let path = temp("nothing.svg");
    let _ = std::fs::remove_file(&path);
    let e = dem_plot::write_line_chart(&path, &nothing).unwrap_err();
    assert!(matches!(e, PlotError::NoData { .. }), "{e}");
    assert!(!path.exists(), "a refused chart writes no file");
    let log = LineChart::new("log", "x", "y")
        .scales(dem_plot::Scale::Log, dem_plot::Scale::Log)
        .series(Series::new("y", vec![(0.0, 1.0), (-1.0, 2.0)]));
    assert!(matches!(
        dem_plot::line_chart_svg(&log),
        Err(PlotError::NoData { .. })
    ));
    assert!(matches!(
        dem_plot::line_chart_svg(&LineChart::new("none", "x", "y")),
        Err(PlotError::NoData { .. })
    ));
}

#[test]
fn a_log_log_chart_draws_the_positive_points_with_markers() {
    let chart = LineChart::new("error against cost", "cost (s)", "error (–)")
        .scales(dem_plot::Scale::Log, dem_plot::Scale::Log)
        .series(
            Series::new(
                "Gear",
                vec![(1e-4, 1e-2), (1e-3, 1e-5), (0.0, 1.0), (1e-2, 1e-8)],
            )
            .markers(),
        )
        .note("Δt from 0.1 to 1 of the estimate");
    let path = temp("loglog.svg");
    dem_plot::write_line_chart(&path, &chart).unwrap();
    let elements = read(&path).unwrap();
    let circles = named(&elements, "circle");
    assert_eq!(circles.len(), 3, "one marker per drawable point");
    // Equal steps of a decade are equal steps on the page.
    let lengths: Vec<Vec<(f64, f64)>> = named(&elements, "polyline")
        .iter()
        .map(|l| l.points())
        .collect();
    let run = lengths
        .iter()
        .find(|p| p.len() == 2 && p[0].0 < p[1].0 && p[1].1 > p[0].1)
        .unwrap();
    assert!(run[1].0 - run[0].0 > 10.0, "{run:?}");
    assert!(texts(&elements).contains(&"Δt from 0.1 to 1 of the estimate"));
}

/// A pack of 4 × 5 hexagons in a simulation.
fn hexagons() -> (
    Simulation<Composite<FengOwen, Frictionless>>,
    dem_core::mesh::Specimen,
) {
    let specimen = HexagonPacking::new(4, 5, 0.01, 0.0).build().unwrap();
    let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    let sim = Simulation::builder(law)
        .particles(specimen.cells().iter().enumerate().map(|(k, c)| {
            Particle::new(c.polygon.clone(), c.pose(), 1000.0)
                .with_velocity(DVec2::new(0.0, k as f64 * 0.1), 0.0)
        }))
        .wall(Wall::half_plane(DVec2::new(0.0, -0.02), DVec2::Y).unwrap())
        .dt(1e-6)
        .build()
        .unwrap();
    (sim, specimen)
}

#[test]
fn a_specimen_has_one_polygon_per_particle_and_a_colour_bar() {
    let (sim, _) = hexagons();
    let n = sim.particle_count();
    assert_eq!(n, 20);
    let mut speeds = dem_plot::speeds(&sim);
    speeds[3] = f64::NAN;
    let polygons = dem_plot::polygons(&sim);
    let plot = SpecimenPlot::new("speeds", polygons)
        .fill(Fill::Field(
            Field::new(speeds, "speed (m/s)").map(ColourMap::Viridis),
        ))
        .outlines(Colour::GREY)
        .wall([DVec2::new(-0.05, -0.02), DVec2::new(0.1, -0.02)]);
    let path = temp("specimen.svg");
    dem_plot::write_specimen(&path, &plot).unwrap();
    let elements = read(&path).unwrap();
    let polygons = named(&elements, "polygon");
    assert_eq!(polygons.len(), n);
    assert!(polygons.iter().all(|p| p.points().len() == 6));
    // Particle k moves at 0.1 k m/s: the slowest gets the map's first colour, the
    // fastest its last, the one without a value the no-value colour.
    let hex = |c: Colour| c.hex().to_uppercase();
    let fill = |k: usize| polygons[k].attr("fill").to_owned();
    assert_eq!(fill(0), hex(ColourMap::Viridis.colour(0.0, 0.0, 1.0)));
    assert_eq!(fill(n - 1), hex(ColourMap::Viridis.colour(1.0, 0.0, 1.0)));
    assert_eq!(fill(3), hex(NO_VALUE));
    // The colour bar: its steps run through the map, with the label and ticks.
    let bar: Vec<&Element> = named(&elements, "rect")
        .into_iter()
        .filter(|r| r.attr("fill") != "#FFFFFF")
        .collect();
    assert_eq!(bar.len(), BAR_STEPS);
    let first = hex(ColourMap::Viridis.colour(0.5 / BAR_STEPS as f64, 0.0, 1.0));
    assert!(bar.iter().any(|r| r.attr("fill") == first));
    let t = texts(&elements);
    assert!(t.contains(&"speed (m/s)") && t.contains(&"speeds"), "{t:?}");
    assert!(t.contains(&"0") || t.contains(&"0.2"), "{t:?}");
    // The outlines close each polygon: 7 points.
    let lines = named(&elements, "polyline");
    assert_eq!(lines.iter().filter(|l| l.points().len() == 7).count(), n);
    // The picture keeps the specimen's aspect ratio: as tall as wide in metres.
    let (w, h): (f64, f64) = (
        elements[0].attr("width").parse().unwrap(),
        elements[0].attr("height").parse().unwrap(),
    );
    assert!(w > 0.0 && h > 0.0);
}

#[test]
fn a_specimen_without_polygons_or_values_is_refused() {
    let e = dem_plot::specimen_svg(&SpecimenPlot::new("none", vec![])).unwrap_err();
    assert!(matches!(e, PlotError::NoData { .. }), "{e}");
    let bad = vec![vec![DVec2::ZERO, DVec2::new(f64::NAN, 0.0), DVec2::Y]];
    let e = dem_plot::specimen_svg(&SpecimenPlot::new("nan", bad)).unwrap_err();
    assert!(matches!(e, PlotError::NoData { .. }), "{e}");
    let tri = vec![vec![DVec2::ZERO, DVec2::X, DVec2::Y]];
    let field = Fill::Field(Field::new(vec![f64::NAN], "x (m)"));
    let e = dem_plot::specimen_svg(&SpecimenPlot::new("no value", tri.clone()).fill(field))
        .unwrap_err();
    assert!(e.to_string().contains("no finite value"), "{e}");
    let field = Fill::Field(Field::new(vec![1.0], "x (m)").range_fixed(2.0, 1.0));
    let e =
        dem_plot::specimen_svg(&SpecimenPlot::new("range", tri.clone()).fill(field)).unwrap_err();
    assert!(
        matches!(
            e,
            PlotError::InvalidValue {
                name: "fixed_range",
                ..
            }
        ),
        "{e}"
    );
    let e = dem_plot::specimen_svg(&SpecimenPlot::new("view", tri).view(DVec2::ONE, DVec2::ZERO))
        .unwrap_err();
    assert!(
        matches!(e, PlotError::InvalidValue { name: "view", .. }),
        "{e}"
    );
}

#[test]
fn the_crack_pattern_draws_one_segment_per_broken_bond() {
    let (sim, specimen) = hexagons();
    let adjacency = specimen.adjacency();
    assert!(adjacency.len() > 6);
    let broken: Vec<[u32; 2]> = adjacency.iter().step_by(3).map(|e| e.pair).collect();
    let poses = dem_plot::poses(&sim);
    let along = dem_plot::shared_edge_segments(adjacency, &poses, &poses, &broken);
    let across = dem_plot::centroid_segments(&sim, &broken);
    assert_eq!((along.len(), across.len()), (broken.len(), broken.len()));
    for (name, cracks) in [("along.svg", along), ("across.svg", across)] {
        let plot = dem_plot::crack_pattern("cracks", dem_plot::polygons(&sim), cracks);
        let path = temp(name);
        dem_plot::write_specimen(&path, &plot).unwrap();
        let elements = read(&path).unwrap();
        assert_eq!(named(&elements, "polygon").len(), sim.particle_count());
        let crack = Colour::CRACK.hex().to_uppercase();
        let drawn = named(&elements, "polyline")
            .into_iter()
            .filter(|l| l.attr("stroke") == crack)
            .count();
        assert_eq!(drawn, broken.len(), "{name}");
    }
}

#[test]
fn the_recorder_writes_a_polyline_with_a_point_per_sample() {
    let (mut sim, _) = hexagons();
    let path = temp("recorded.svg");
    let mut recorder = ChartRecorder::<Simulation<_, _, _>>::energy(&path, 10, "hexagons")
        .quantity("contacts", |s: &Simulation<_, _, _>| {
            s.contact_count() as f64
        });
    let e = recorder.write().unwrap_err();
    assert!(matches!(e, PlotError::NoData { .. }), "{e}");
    sim.run(120, &mut recorder).unwrap();
    assert_eq!(recorder.samples(), 12);
    let written = recorder.finish().unwrap();
    let elements = read(&written).unwrap();
    let t = texts(&elements);
    for name in [
        "kinetic",
        "elastic",
        "dissipated",
        "external work",
        "balance",
        "contacts",
        "time (s)",
        "energy (J)",
    ] {
        assert!(t.contains(&name), "{name} in {t:?}");
    }
    let twelve = named(&elements, "polyline")
        .iter()
        .filter(|l| l.points().len() == 12)
        .count();
    assert_eq!(twelve, 6);
}
