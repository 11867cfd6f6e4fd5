//! # dem-plot: SVG plots of the polygonal DEM workspace
//!
//! ## Overview
//! Pictures of a run, drawn with [plotters](https://docs.rs/plotters) into SVG files:
//!
//! * **x–y charts** ([`LineChart`], [`write_line_chart`]): several named series, the axes
//!   labelled with their units, a legend, linear or logarithmic axes; a load–displacement
//!   curve, the energy of a run ([`energy_series`]), an error against a cost.
//! * **The specimen** ([`SpecimenPlot`], [`write_specimen`]): the particles' polygons
//!   filled by a scalar per particle through a colour map ([`Field`], [`ColourMap`]) with
//!   a colour bar and its label, or by a colour per particle; optional outlines; the walls.
//! * **The crack pattern** ([`crack_pattern`]): broken bonds as segments between the pairs'
//!   centroids ([`centroid_segments`]) or along their shared edges
//!   ([`shared_edge_segments`]), over the pale specimen.
//! * **An observer** ([`ChartRecorder`]): records chosen quantities every n steps of a run
//!   and writes their chart at the end or on request.
//!
//! The plots are plain functions on plain data (points, polygons as vertex lists, one
//! value per particle), so they draw what a simulation gives ([`polygons`],
//! [`displacements`], [`speeds`], [`wall_lines`], [`broken_bonds`]) as well as numbers from
//! anywhere else. Data that cannot be drawn (NaN, infinite, non-positive on a log axis) is
//! skipped, as each function documents; a plot with nothing left to draw is refused with
//! [`PlotError::NoData`], never drawn empty, and nothing panics.
//!
//! ## When to use
//! To look at a run without leaving Rust: a figure for a report, the curve of a test as it
//! runs, the crack pattern at the end. For the numbers themselves use `dem-io`'s CSV
//! series; for interactive views, its VTK series in ParaView.
//!
//! ## Basic usage
//! ```
//! use dem_core::prelude::*;
//! use dem_plot::{ChartRecorder, Field, Fill, SpecimenPlot};
//!
//! let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), CoulombSpring::new(1e6, 0.3).unwrap());
//! let hex = ConvexPolygon::regular(6, 0.005).unwrap();
//! let mut sim = Simulation::builder(law)
//!     .particles((0..3).map(|k| Particle::new(hex.clone(),
//!         Pose::from_position(DVec2::new(0.001 * k as f64, 0.006 + 0.011 * k as f64)), 2500.0)))
//!     .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap())
//!     .gravity(DVec2::new(0.0, -9.81))
//!     .dt(1e-6)
//!     .build()
//!     .unwrap();
//! let dir = std::env::temp_dir().join(format!("dem-plot-crate-doc-{}", std::process::id()));
//! let start: Vec<DVec2> = (0..sim.particle_count()).map(|i| sim.position(i)).collect();
//!
//! // A chart of the run, recorded every 100 steps.
//! let mut energy = ChartRecorder::energy(dir.join("energy.svg"), 100, "three hexagons");
//! sim.run(2000, &mut energy).unwrap();
//! energy.write().unwrap();
//!
//! // The specimen at the end, coloured by how far each particle moved, with the floor.
//! let polygons = dem_plot::polygons(&sim);
//! let plot = SpecimenPlot::new("three hexagons at 2 ms", polygons)
//!     .fill(Fill::Field(Field::new(dem_plot::displacements(&sim, &start), "displacement (m)")))
//!     .outlines(dem_plot::Colour::GREY);
//! let plot = plot
//!     .view(DVec2::new(-0.01, -0.002), DVec2::new(0.015, 0.035))
//!     .clipped_walls(sim.walls());
//! dem_plot::write_specimen(dir.join("specimen.svg"), &plot).unwrap();
//! assert!(dir.join("energy.svg").exists() && dir.join("specimen.svg").exists());
//! # std::fs::remove_dir_all(&dir).unwrap();
//! ```
//!
//! ## Text without system fonts
//! plotters is built without its `ttf` feature, which needs fontconfig from the system.
//! The SVG backend does not need it: text goes into the file as `<text>` elements with a
//! `font-family` and `font-size`, and the viewer renders them with its own fonts. Only the
//! layout (where a legend box ends, how far a label is set off) uses plotters' estimate
//! of a text's width, so a long label in a wide font may overlap a little.
//!
//! ## Implementing your own
//! A plot of another kind is a few lines of plotters on an `SVGBackend`; to put a
//! simulation's state into the plots here, compute a value per particle (any closure over
//! a [`SimulationView`](dem_core::SimulationView)) and pass it as a [`Field`]:
//!
//! ```
//! use dem_core::prelude::*;
//! use dem_plot::{ColourMap, Field, Fill, SpecimenPlot};
//! let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
//! let sq = ConvexPolygon::regular(4, 0.01).unwrap();
//! let sim = Simulation::builder(law)
//!     .particles((0..4).map(|k| Particle::new(sq.clone(), Pose::from_position(DVec2::new(0.03 * k as f64, 0.0)), 1000.0)
//!         .with_velocity(DVec2::ZERO, k as f64 - 1.5)))
//!     .dt(1e-5).build().unwrap();
//! let spin: Vec<f64> = (0..sim.particle_count()).map(|i| sim.angular_velocity(i)).collect();
//! let field = Field::new(spin, "angular velocity (rad/s)").map(ColourMap::CoolWarm).range_fixed(-2.0, 2.0);
//! let svg = dem_plot::specimen_svg(&SpecimenPlot::new("spins", dem_plot::polygons(&sim)).fill(Fill::Field(field))).unwrap();
//! assert_eq!(svg.matches("<polygon").count(), 4);
//! ```

mod chart;
mod colour;
mod error;
mod extract;
mod observer;
mod specimen;

pub use chart::{Legend, LineChart, Scale, Series, line_chart_svg, write_line_chart};
pub use colour::{Colour, ColourMap, PALETTE};
pub use error::PlotError;
pub use extract::{
    broken_bonds, centroid_segments, displacements, polygons, poses, shared_edge_segments, speeds,
    wall_lines,
};
pub use observer::{ChartRecorder, energy_series};
pub use specimen::{
    BAR_STEPS, Field, Fill, NO_VALUE, Segment, SpecimenPlot, crack_pattern, specimen_svg, view_box,
    write_specimen,
};
