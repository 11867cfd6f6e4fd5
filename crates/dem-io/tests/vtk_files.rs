//! The VTK files read back with an XML parser: the structure the VTK XML format
//! prescribes (counts, connectivity in range, offsets consistent, cell types), and fields
//! equal to what the simulation reports; the `.pvd` lists every frame with its time; a
//! resumed series lists what an uninterrupted one does.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use dem_core::bonds_from_adjacency;
use dem_core::cohesion::{DamageBeam, DamageBeamParameters};
use dem_core::mesh::{Outline, RandomLattice, Specimen};
use dem_core::prelude::*;
use dem_io::vtk::{self, Part, Reference, VTK_LINE, VTK_POLYGON, VtkSeries};
use quick_xml::events::Event;

/// A fresh scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("dem-io-vtk")
        .join(format!("{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// One `DataArray` as read.
#[derive(Debug)]
struct DataArray {
    kind: String,
    components: usize,
    values: Vec<String>,
}

impl DataArray {
    fn f64s(&self) -> Vec<f64> {
        assert_eq!(self.kind, "Float64");
        self.values.iter().map(|v| v.parse().unwrap()).collect()
    }
    fn i64s(&self) -> Vec<i64> {
        assert!(self.kind.starts_with("Int") || self.kind.starts_with("UInt"));
        self.values.iter().map(|v| v.parse().unwrap()).collect()
    }
}

/// An unstructured grid read back, checked against the rules of the format.
#[derive(Debug)]
struct Vtu {
    points: Vec<[f64; 3]>,
    connectivity: Vec<i64>,
    offsets: Vec<i64>,
    types: Vec<i64>,
    cell_data: BTreeMap<String, DataArray>,
    field_data: BTreeMap<String, DataArray>,
}

impl Vtu {
    /// Parses `path` and checks: the root is a version 1.0 `UnstructuredGrid` with one
    /// `Piece`; `NumberOfPoints` and `NumberOfCells` match the arrays; every array is
    /// ASCII and has a whole number of tuples of its declared components; every cell
    /// array has one tuple per cell; offsets rise strictly and end at the connectivity's
    /// length; every point id is in range.
    fn read(path: &Path) -> Self {
        let text = std::fs::read_to_string(path).unwrap();
        let mut reader = quick_xml::Reader::from_str(&text);
        let attr = |e: &quick_xml::events::BytesStart<'_>, name: &str| -> Option<String> {
            e.try_get_attribute(name)
                .unwrap()
                .map(|a| a.value.into_owned())
        };
        let mut stack: Vec<String> = Vec::new();
        let mut piece: Option<(usize, usize)> = None;
        let mut pieces = 0;
        let mut open: Option<(String, DataArray)> = None;
        let mut arrays: Vec<(String, String, DataArray)> = Vec::new();
        loop {
            match reader.read_event().unwrap() {
                Event::Eof => break,
                Event::Start(e) => {
                    let name = e.name().as_ref().to_owned();
                    match name.as_str() {
                        "VTKFile" => {
                            assert!(stack.is_empty());
                            assert_eq!(attr(&e, "type").as_deref(), Some("UnstructuredGrid"));
                            assert_eq!(attr(&e, "version").as_deref(), Some("1.0"));
                            assert_eq!(attr(&e, "byte_order").as_deref(), Some("LittleEndian"));
                        }
                        "UnstructuredGrid" => assert_eq!(stack, ["VTKFile"]),
                        "Piece" => {
                            assert_eq!(stack, ["VTKFile", "UnstructuredGrid"]);
                            pieces += 1;
                            piece = Some((
                                attr(&e, "NumberOfPoints").unwrap().parse().unwrap(),
                                attr(&e, "NumberOfCells").unwrap().parse().unwrap(),
                            ));
                        }
                        "DataArray" => {
                            assert_eq!(attr(&e, "format").as_deref(), Some("ascii"));
                            let components =
                                attr(&e, "NumberOfComponents").map_or(1, |c| c.parse().unwrap());
                            open = Some((
                                attr(&e, "Name").unwrap_or_default(),
                                DataArray {
                                    kind: attr(&e, "type").unwrap(),
                                    components,
                                    values: Vec::new(),
                                },
                            ));
                        }
                        "FieldData" | "CellData" | "Points" | "Cells" => {}
                        other => panic!("unexpected element {other}"),
                    }
                    stack.push(name);
                }
                Event::Text(t) => {
                    if let Some((_, a)) = &mut open {
                        a.values.extend(t.split_whitespace().map(str::to_owned));
                    }
                }
                Event::End(e) => {
                    let name = stack.pop().unwrap();
                    assert_eq!(e.name().as_ref(), name);
                    if name == "DataArray" {
                        let (array_name, a) = open.take().unwrap();
                        assert_eq!(a.values.len() % a.components, 0, "{array_name}");
                        arrays.push((stack.last().unwrap().clone(), array_name, a));
                    }
                }
                Event::Empty(e) => panic!("unexpected empty element {:?}", e.name()),
                _ => {}
            }
        }
        assert_eq!(pieces, 1);
        let (n_points, n_cells) = piece.unwrap();
        let mut vtu = Vtu {
            points: Vec::new(),
            connectivity: Vec::new(),
            offsets: Vec::new(),
            types: Vec::new(),
            cell_data: BTreeMap::new(),
            field_data: BTreeMap::new(),
        };
        for (section, name, a) in arrays {
            match (section.as_str(), name.as_str()) {
                ("Points", _) => {
                    assert_eq!(a.components, 3);
                    vtu.points = a.f64s().chunks(3).map(|p| [p[0], p[1], p[2]]).collect();
                }
                ("Cells", "connectivity") => vtu.connectivity = a.i64s(),
                ("Cells", "offsets") => vtu.offsets = a.i64s(),
                ("Cells", "types") => {
                    assert_eq!(a.kind, "UInt8");
                    vtu.types = a.i64s();
                }
                ("CellData", _) => {
                    assert_eq!(a.values.len(), n_cells * a.components, "{name}");
                    assert!(vtu.cell_data.insert(name, a).is_none());
                }
                ("FieldData", _) => {
                    assert!(vtu.field_data.insert(name, a).is_none());
                }
                other => panic!("unexpected array {other:?}"),
            }
        }
        assert_eq!(vtu.points.len(), n_points);
        assert_eq!(vtu.offsets.len(), n_cells);
        assert_eq!(vtu.types.len(), n_cells);
        let mut previous = 0;
        for &o in &vtu.offsets {
            assert!(o > previous, "offsets must rise");
            previous = o;
        }
        assert_eq!(previous as usize, vtu.connectivity.len());
        assert!(
            vtu.connectivity
                .iter()
                .all(|&i| i >= 0 && (i as usize) < n_points)
        );
        vtu
    }

    /// The point ids of cell `c`.
    fn cell(&self, c: usize) -> &[i64] {
        let start = if c == 0 { 0 } else { self.offsets[c - 1] } as usize;
        &self.connectivity[start..self.offsets[c] as usize]
    }

    fn field(&self, name: &str) -> &DataArray {
        self.cell_data
            .get(name)
            .unwrap_or_else(|| panic!("no cell data `{name}`"))
    }

    fn time(&self) -> f64 {
        self.field_data["TimeValue"].f64s()[0]
    }
}

/// A Voronoi lattice of about 36 cells of 1 cm bonded by damage beams, on a floor and
/// beside a segment wall, shaken so that bonds are damaged and break.
fn shaken_lattice() -> (
    Specimen,
    Simulation<Composite<FengOwen, CoulombSpring>, DamageBeam>,
) {
    let outline = Outline::rectangle(DVec2::ZERO, DVec2::new(0.06, 0.06)).unwrap();
    let specimen = RandomLattice::new(0.01, 1.0, 11)
        .unwrap()
        .build(&outline)
        .unwrap();
    let model = DamageBeam::new(DamageBeamParameters::glued_nuts());
    let bonds = bonds_from_adjacency(&model, &specimen, 1.0).unwrap();
    let mut state = 9u64;
    let mut rnd = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let particles: Vec<Particle> = specimen
        .cells()
        .iter()
        .map(|c| {
            Particle::new(c.polygon.clone(), c.pose(), 2400.0)
                .with_velocity(DVec2::new(rnd(), rnd()) * 200.0, rnd() * 200.0 / 5e-3)
        })
        .collect();
    let law = Composite::new(
        FengOwen::new(1e12, 1e4).unwrap(),
        CoulombSpring::new(1e8, 0.3).unwrap(),
    );
    let sim = Simulation::builder(law)
        .particles(particles)
        .cohesion(model, bonds)
        .wall(Wall::half_plane(DVec2::new(0.0, -0.001), DVec2::Y).unwrap())
        .wall(Wall::segment(DVec2::new(0.08, 0.0), DVec2::new(0.08, 0.06)).unwrap())
        .integrator(GearPc5::default())
        .unguarded()
        .unchecked_dt()
        .dt(5e-8)
        .build()
        .unwrap();
    (specimen, sim)
}

#[test]
fn the_particles_file_holds_every_polygon_and_the_simulation_s_fields() {
    let dir = scratch("particles");
    let (specimen, mut sim) = shaken_lattice();
    let reference = Reference::of(&sim).with_groups(specimen.groups()).unwrap();
    sim.run(200, &mut ()).unwrap();
    let path = dir.join("p.vtu");
    vtk::write_particles(&path, &sim, &reference).unwrap();
    let vtu = Vtu::read(&path);

    let n = sim.particle_count();
    assert!(n > 20);
    assert_eq!(vtu.types.len(), n);
    assert!(vtu.types.iter().all(|&t| t == i64::from(VTK_POLYGON)));
    let vertices: usize = (0..n).map(|i| sim.shape(i).vertex_count()).sum();
    assert_eq!(vtu.points.len(), vertices);
    assert_eq!(vtu.time(), sim.time());
    assert_eq!(vtu.field_data["step"].i64s(), [200]);

    let velocity = vtu.field("velocity").f64s();
    let omega = vtu.field("angular_velocity").f64s();
    let displacement = vtu.field("displacement").f64s();
    let id = vtu.field("id").i64s();
    for i in 0..n {
        assert_eq!(id[i], i as i64);
        // Exactly the simulation's numbers: the shortest decimal reads back to the bits.
        assert_eq!(
            velocity[3 * i..3 * i + 3],
            [sim.velocity(i).x, sim.velocity(i).y, 0.0]
        );
        assert_eq!(omega[i], sim.angular_velocity(i));
        let d = sim.position(i) - specimen.cells()[i].pose().position;
        assert_eq!(displacement[3 * i..3 * i + 3], [d.x, d.y, 0.0]);
        // The cell's points are the particle's vertices in the world frame, in order.
        let pose = Pose::new(sim.position(i), sim.angle(i));
        let cell = vtu.cell(i);
        assert_eq!(cell.len(), sim.shape(i).vertex_count());
        for (&p, &v) in cell.iter().zip(sim.shape(i).vertices()) {
            let w = pose.transform_point(v);
            assert_eq!(vtu.points[p as usize], [w.x, w.y, 0.0]);
        }
    }
    assert!(velocity.iter().any(|&v| v != 0.0));
    assert!(displacement.iter().any(|&v| v != 0.0));

    // The groups: one flag array per group, and the first group listing each particle.
    let names: Vec<&str> = specimen.groups().names().collect();
    assert!(names.contains(&"top"));
    let first = vtu.field("group").i64s();
    for (k, name) in names.iter().enumerate() {
        let flags = vtu.field(&format!("group_{name}")).i64s();
        let members = specimen.group(name);
        assert_eq!(flags.iter().filter(|&&f| f == 1).count(), members.len());
        for &m in members {
            assert_eq!(flags[m as usize], 1);
            assert!(first[m as usize] <= k as i64 && first[m as usize] >= 0);
        }
    }
}

#[test]
fn the_bonds_file_shows_intact_damaged_and_broken_bonds() {
    let dir = scratch("bonds");
    let (_, mut sim) = shaken_lattice();
    let reference = Reference::of(&sim);
    let at_start = sim.bond_count();
    sim.run(500, &mut ()).unwrap();
    let broken = sim.broken_bond_count() as usize;
    assert!(broken > 0, "the shaking broke no bond");
    assert!(sim.bond_count() > 0);
    let path = dir.join("b.vtu");
    vtk::write_bonds(&path, &sim, &reference).unwrap();
    let vtu = Vtu::read(&path);

    // A line per bond of the start, broken or not; the points are the centroids.
    assert_eq!(vtu.types.len(), at_start);
    assert!(vtu.types.iter().all(|&t| t == i64::from(VTK_LINE)));
    assert_eq!(vtu.points.len(), sim.particle_count());
    for (i, p) in vtu.points.iter().enumerate() {
        assert_eq!(*p, [sim.position(i).x, sim.position(i).y, 0.0]);
    }
    let state = vtu.field("state").i64s();
    let damage = vtu.field("damage").f64s();
    let force = vtu.field("force").f64s();
    let pair = vtu.field("pair").i64s();
    assert_eq!(state.iter().filter(|&&s| s == 2).count(), broken);
    let intact: BTreeMap<[u32; 2], (f64, DVec2)> = sim
        .bond_states()
        .zip(sim.bonds())
        .map(|((p, b), info)| (p, (b.damage(), info.force)))
        .collect();
    for c in 0..state.len() {
        let ids = vtu.cell(c);
        assert_eq!(ids, &pair[2 * c..2 * c + 2]);
        let key = [ids[0] as u32, ids[1] as u32];
        match intact.get(&key) {
            Some(&(d, f)) => {
                assert!(state[c] < 2);
                assert_eq!(damage[c], d);
                assert_eq!(state[c] == 1, d > 0.0);
                assert_eq!(force[3 * c..3 * c + 3], [f.x, f.y, 0.0]);
            }
            None => {
                assert_eq!(state[c], 2);
                assert_eq!(damage[c], 1.0);
            }
        }
    }
    assert!(state.contains(&1), "no damaged bond");
    // Sorted by pair, so that a bond keeps its cell from frame to frame.
    let pairs: Vec<&[i64]> = pair.chunks(2).collect();
    assert!(pairs.windows(2).all(|w| w[0] < w[1]));
}

#[test]
fn the_walls_file_draws_both_kinds_of_wall() {
    let dir = scratch("walls");
    let (_, mut sim) = shaken_lattice();
    sim.run(50, &mut ()).unwrap();
    let path = dir.join("w.vtu");
    vtk::write_walls(&path, &sim).unwrap();
    let vtu = Vtu::read(&path);
    assert_eq!(vtu.types, [3, 3]);
    assert_eq!(vtu.points.len(), 4);
    assert_eq!(vtu.field("kind").i64s(), [0, 1]);
    // The floor is drawn along its surface, across the specimen.
    let [a, b] = [vtu.points[0], vtu.points[1]];
    assert_eq!((a[1], b[1]), (-0.001, -0.001));
    assert!(a[0] < 0.0 && b[0] > 0.08, "{a:?} {b:?}");
    // The segment is drawn as it is.
    assert_eq!(vtu.points[2..], [[0.08, 0.0, 0.0], [0.08, 0.06, 0.0]]);
    let force = vtu.field("force").f64s();
    for w in 0..2 {
        let f = sim.wall_force(w);
        assert_eq!(force[3 * w..3 * w + 3], [f.x, f.y, 0.0]);
    }
}

/// The datasets of a `.pvd` read with the XML parser: (timestep, part, file).
fn pvd(path: &Path) -> Vec<(f64, u32, String)> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut reader = quick_xml::Reader::from_str(&text);
    let mut out = Vec::new();
    let mut root = false;
    loop {
        match reader.read_event().unwrap() {
            Event::Eof => break,
            Event::Start(e) if e.name().as_ref() == "VTKFile" => {
                let kind = e.try_get_attribute("type").unwrap().unwrap();
                assert_eq!(kind.value, "Collection");
                root = true;
            }
            Event::Empty(e) if e.name().as_ref() == "DataSet" => {
                let get = |name: &str| {
                    e.try_get_attribute(name)
                        .unwrap()
                        .unwrap()
                        .value
                        .into_owned()
                };
                out.push((
                    get("timestep").parse().unwrap(),
                    get("part").parse().unwrap(),
                    get("file"),
                ));
            }
            _ => {}
        }
    }
    assert!(root);
    out
}

#[test]
fn the_series_lists_every_frame_with_its_time() {
    let dir = scratch("series");
    let (specimen, mut sim) = shaken_lattice();
    let mut series = VtkSeries::new(&dir, 100)
        .unwrap()
        .with_reference(Reference::of(&sim).with_groups(specimen.groups()).unwrap());
    series.write(&sim).unwrap();
    let mut times = vec![sim.time()];
    let mut record = |s: &Simulation<_, _, _>| times.push(s.time());
    sim.run(300, &mut (series, Every::new(100, &mut record)))
        .unwrap();
    assert_eq!(times.len(), 4);

    let sets = pvd(&dir.join(vtk::SERIES_FILE));
    // Three parts per frame, each file there and of its time.
    assert_eq!(sets.len(), 3 * times.len());
    for (k, &t) in times.iter().enumerate() {
        let frame = &sets[3 * k..3 * k + 3];
        for (part, (time, index, file)) in frame.iter().enumerate() {
            assert_eq!(*time, t);
            assert_eq!(*index, part as u32);
            let vtu = Vtu::read(&dir.join(file));
            assert_eq!(vtu.time(), t, "{file}");
        }
        assert_eq!(frame[0].2, format!("particles_{:09}.vtu", 100 * k));
        assert_eq!(frame[1].2, format!("bonds_{:09}.vtu", 100 * k));
        assert_eq!(frame[2].2, format!("walls_{:09}.vtu", 100 * k));
    }
    // The last frame's particles are the simulation's now.
    let last = Vtu::read(&dir.join("particles_000000300.vtu"));
    let v = last.field("velocity").f64s();
    assert_eq!(v[0..2], [sim.velocity(0).x, sim.velocity(0).y]);
}

#[test]
fn a_resumed_series_ends_as_an_uninterrupted_one() {
    let (straight_dir, resumed_dir) = (scratch("straight"), scratch("resumed"));
    let (_, start) = shaken_lattice();
    let reference = Reference::of(&start);

    let mut sim = start.clone();
    let mut series = VtkSeries::new(&straight_dir, 100)
        .unwrap()
        .with_reference(reference.clone());
    sim.run(400, &mut series).unwrap();

    // Stopped at 320 after a checkpoint at 200: frame 300 is on disk, then dropped and
    // written again by the resumed run.
    let mut first = start.clone();
    let mut series = VtkSeries::new(&resumed_dir, 100)
        .unwrap()
        .with_reference(reference.clone());
    first.run(200, &mut series).unwrap();
    let checkpoint = dem_io::to_bytes(&first).unwrap();
    first.run(120, &mut series).unwrap();
    drop(series);
    assert_eq!(pvd(&resumed_dir.join(vtk::SERIES_FILE)).len(), 3 * 3);
    let mut resumed: Simulation<Composite<FengOwen, CoulombSpring>, DamageBeam> =
        dem_io::from_bytes(&checkpoint).unwrap();
    let mut series = VtkSeries::new(&resumed_dir, 100)
        .unwrap()
        .with_reference(reference)
        .continuing(&resumed)
        .unwrap();
    assert_eq!(series.frame_count(), 2);
    resumed.run(200, &mut series).unwrap();

    let a = std::fs::read(straight_dir.join(vtk::SERIES_FILE)).unwrap();
    let b = std::fs::read(resumed_dir.join(vtk::SERIES_FILE)).unwrap();
    assert_eq!(a, b);
    for (_, _, file) in pvd(&straight_dir.join(vtk::SERIES_FILE)) {
        assert_eq!(
            std::fs::read(straight_dir.join(&file)).unwrap(),
            std::fs::read(resumed_dir.join(&file)).unwrap(),
            "{file}"
        );
    }
    assert_eq!(series.datasets().last().unwrap().part, Part::Walls);
}

#[test]
fn a_reference_of_another_scene_is_refused() {
    let dir = scratch("mismatch");
    let (_, sim) = shaken_lattice();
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
    let e = vtk::write_particles(dir.join("x.vtu"), &sim, &Reference::of(&other)).unwrap_err();
    assert!(
        matches!(e, dem_io::OutputError::Mismatch { reference: 1, .. }),
        "{e}"
    );
    assert!(!dir.join("x.vtu").exists());
}
