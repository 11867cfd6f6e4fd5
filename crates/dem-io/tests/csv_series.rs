//! The CSV time series read back with the csv crate: one row per interval, every column
//! equal to the simulation's own number at that step; a resumed series ends as an
//! uninterrupted one.

use std::path::{Path, PathBuf};

use dem_core::prelude::*;
use dem_io::{CsvSeries, Row};

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("dem-io-csv");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(format!("{name}-{}.csv", std::process::id()))
}

/// Polygons falling into a box whose lid is pushed down: contacts, friction, damping,
/// gravity's work and the drivers' work all change.
fn pressed_box() -> Simulation<Composite<FengOwen, CoulombSpring>> {
    let law = Composite::new(
        FengOwen::new(1e11, 300.0).unwrap(),
        CoulombSpring::new(1e7, 0.4).unwrap(),
    );
    // Flat-bottomed hexagons (apothem 4.33 mm) in rows 0.14 mm apart, thrown down onto
    // the floor, a lid following them faster.
    let hex = ConvexPolygon::regular(6, 0.005).unwrap();
    let particles = (0..12).map(|k| {
        let (r, c) = (k / 4, k % 4);
        Particle::new(
            hex.clone(),
            Pose::from_position(DVec2::new(
                0.0102 * c as f64 + 0.0052,
                0.0088 * r as f64 + 0.0044,
            )),
            2500.0,
        )
        .with_velocity(DVec2::new(0.1 * (c as f64 - 1.5), -1.0), 0.0)
    });
    Simulation::builder(law)
        .particles(particles)
        .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap())
        .wall(Wall::half_plane(DVec2::ZERO, DVec2::X).unwrap())
        .wall(Wall::half_plane(DVec2::new(0.0415, 0.0), -DVec2::X).unwrap())
        .moving_wall(
            Wall::segment(DVec2::new(0.0415, 0.0265), DVec2::new(0.0, 0.0265)).unwrap(),
            WallMotion::Velocity(DVec2::new(0.0, -2.0)),
        )
        .gravity(DVec2::new(0.0, -9.81))
        .dt(2e-7)
        .build()
        .unwrap()
}

/// What the simulation reports at a step, as the series should write it.
fn expected<C: ContactLaw, B: CohesionModel, I: Integrator>(
    s: &Simulation<C, B, I>,
) -> (Row, Vec<f64>) {
    let e = s.energy();
    let row = Row {
        step: s.step_count(),
        time_s: s.time(),
        kinetic: e.kinetic,
        elastic: e.elastic,
        gravity_work: e.gravity_work,
        driver_work: e.driver_work,
        load_work: e.load_work,
        damping_dissipation: e.damping_dissipation,
        friction_dissipation: e.friction_dissipation,
        bond_dissipation: e.bond_dissipation,
        numerical_damping: e.numerical_damping,
        removed: e.removed,
        balance: e.balance(),
        contacts: s.contact_count(),
        bonds: s.bond_count(),
        broken_bonds: s.broken_bond_count(),
    };
    let mut walls = Vec::new();
    for (k, w) in s.walls().iter().enumerate() {
        let p = match *w {
            Wall::HalfPlane { point, .. } => point,
            Wall::Segment { start, .. } => start,
        };
        let (d, f) = (s.wall_displacement(k), s.wall_force(k));
        walls.extend([p.x, p.y, d.x, d.y, f.x, f.y]);
    }
    (row, walls)
}

/// The rows of `path`, each with its wall columns read by name.
fn read(path: &Path, walls: usize) -> Vec<(Row, Vec<f64>)> {
    let mut reader = csv::Reader::from_path(path).unwrap();
    let header = reader.headers().unwrap().clone();
    assert_eq!(
        header.iter().collect::<Vec<_>>(),
        CsvSeries::header(walls),
        "the header"
    );
    let columns: Vec<usize> = (0..walls)
        .flat_map(|k| {
            dem_io::timeseries::WALL_COLUMNS
                .map(|c| format!("wall{k}_{c}"))
                .map(|name| header.iter().position(|h| h == name).unwrap())
        })
        .collect();
    reader
        .records()
        .map(|r| {
            let r = r.unwrap();
            let row: Row = r.deserialize(Some(&header)).unwrap();
            let walls = columns.iter().map(|&c| r[c].parse().unwrap()).collect();
            (row, walls)
        })
        .collect()
}

#[test]
fn every_column_is_the_simulation_s_number_at_its_step() {
    let path = scratch("columns");
    let mut sim = pressed_box();
    let mut series = CsvSeries::create(&path, 250, &sim).unwrap();
    series.write(&sim).unwrap();
    let mut seen = vec![expected(&sim)];
    let mut record = |s: &Simulation<_, _, _>| seen.push(expected(s));
    sim.run(2000, &mut (series, Every::new(250, &mut record)))
        .unwrap();
    assert_eq!(seen.len(), 9);

    let rows = read(&path, 4);
    assert_eq!(rows.len(), seen.len());
    for (got, want) in rows.iter().zip(&seen) {
        // Equal to the bit: the shortest decimal reads back to the same float.
        assert_eq!(got, want, "step {}", want.0.step);
    }
    // The scene is busy: the numbers are not zeros.
    let last = &rows.last().unwrap().0;
    assert_eq!(last.step, 2000);
    assert!(last.contacts > 0 && last.kinetic > 0.0 && last.elastic > 0.0);
    assert!(last.friction_dissipation > 0.0 && last.damping_dissipation > 0.0);
    assert!(last.gravity_work > 0.0 && last.driver_work != 0.0);
    let lid = &rows.last().unwrap().1[18..24];
    assert!(lid[3] < 0.0, "the lid moved down: {lid:?}");
    assert!(
        rows.iter().any(|(_, w)| w[5] < 0.0),
        "the floor carries weight"
    );
}

#[test]
fn a_resumed_series_ends_as_an_uninterrupted_one() {
    let (straight, resumed) = (scratch("straight"), scratch("resumed"));
    let start = pressed_box();

    let mut sim = start.clone();
    let mut series = CsvSeries::create(&straight, 100, &sim).unwrap();
    series.write(&sim).unwrap();
    sim.run(1000, &mut series).unwrap();
    drop(series);

    // A checkpoint at 400, a stop at 730 (rows 500 to 700 on disk, and half a line).
    let mut first = start.clone();
    let mut series = CsvSeries::create(&resumed, 100, &first).unwrap();
    series.write(&first).unwrap();
    first.run(400, &mut series).unwrap();
    let checkpoint = dem_io::to_bytes(&first).unwrap();
    first.run(330, &mut series).unwrap();
    drop(series);
    let mut text = std::fs::read_to_string(&resumed).unwrap();
    text.push_str("800,1.6e-4,3.");
    std::fs::write(&resumed, text).unwrap();

    let mut sim: Simulation<Composite<FengOwen, CoulombSpring>> =
        dem_io::from_bytes(&checkpoint).unwrap();
    let mut series = CsvSeries::continuing(&resumed, 100, &sim).unwrap();
    assert_eq!(series.rows(), 5);
    sim.run(600, &mut series).unwrap();
    assert_eq!(series.rows(), 11);
    drop(series);
    assert_eq!(
        std::fs::read_to_string(&straight).unwrap(),
        std::fs::read_to_string(&resumed).unwrap()
    );
}

#[test]
fn a_series_of_another_scene_is_not_continued() {
    let path = scratch("other");
    let sim = pressed_box();
    CsvSeries::create(&path, 10, &sim).unwrap();
    let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    let p = Particle::new(
        ConvexPolygon::regular(5, 0.01).unwrap(),
        Pose::default(),
        1.0,
    );
    let other = Simulation::builder(law)
        .particle(p)
        .dt(1e-6)
        .build()
        .unwrap();
    let e = CsvSeries::continuing(&path, 10, &other).unwrap_err();
    assert!(matches!(e, dem_io::OutputError::Continue { .. }), "{e}");
    assert!(e.to_string().contains("wall3_fy_N"), "{e}");
}
