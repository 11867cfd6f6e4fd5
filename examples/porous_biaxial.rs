//! The porous biaxial compression test of Section 6.1.1 (Figs. 18 and 19): a Voronoi
//! lattice whose cells are shrunk by random factors and rotated, poured into a box under
//! gravity, cut flat on top, then compressed like the dense test of Section 5.5.
//!
//! ```text
//! cargo run --release --example porous_biaxial [-- options]
//!   --paper         the paper's specimen, 40 cm × 64 cm (~2000 particles, four to five
//!                   times the default's time); the default is 20 cm × 32 cm (540
//!                   particles, about 6 minutes on 2 idle cores, 12 while others run)
//!   --width W       specimen width in m (default 0.20)
//!   --height H      specimen height in m after the cut (default 0.32)
//!   --spacing S     spacing of the dense lattice before shrinking, in m (default 0.0184:
//!                   the shrunk particles are about as large as the dense test's 1.01 cm
//!                   cells)
//!   --scale A,B     range of the linear scale factor k (default 0.4,0.7: the size reduced
//!                   by 30–60 %; `--scale 0.3,0.6` is the other reading, scaled to 30–60 %)
//!   --speed V       speed of each platen in m/s (default 0.1·H/0.64 m: the dense test's
//!                   strain rate, 0.31 1/s)
//!   --strain E      stop at this axial strain (default 0.08)
//!   --seed N        seed of the lattice and of the shrinking (default 2024)
//!   --dense CSV     the dense test's `load_displacement.csv` for the comparison curve
//!                   (default out/biaxial/load_displacement.csv when it exists; otherwise
//!                   the numbers of docs/biaxial.md)
//!   --out DIR       output folder (default out/porous_biaxial)
//! ```
//!
//! **Packing** (Fig. 18): (1) the dense random lattice of `dem_mesh::RandomLattice` over a
//! column as wide as the specimen and tall enough that the poured particles fill more than
//! the specimen's height; (2) every cell shrunk about its centroid by a linear factor k
//! uniform in [0.4, 0.7] and rotated by a uniform random angle, staying inside its own cell
//! (`dem_mesh::porous` with `Porosity::paper`); (3) poured into a box under gravity
//! (g = 9.81 m/s²) at Δt = 2e-6 s until at rest, or at the latest 0.4 s after the top of
//! the column would have landed in free fall (without friction the pack creeps for long
//! at mm/s); the velocities are then set to zero; (4) cut at the specimen's height: particles wholly
//! above the line are removed, those that cross it are clipped to the part below, so the
//! top is smooth (a clipped part smaller than a fifth of its particle is removed too).
//!
//! **Test**: the data of Section 5.5 for the pouring and the test alike — eq. 5 with
//! E_n = 1e9 Pa (100 kN/cm²) and γ_n = 1e5 1/s, eq. 8 with μ_t = γ_t = 0, ρ = 5000 kg/m³,
//! Δt = 1e-6 s for the test, unit thickness — and the loading of `examples/biaxial.rs`: 40 ms of
//! consolidation with all four platens servo-controlled at q = 1e7 Pa, then the top and
//! bottom platens driven together (speed ramped up over 2 ms) while the side platens keep
//! q. Velocity Verlet; the builder checks Δt against its step estimate, which is printed.
//!
//! **Output** (`out/porous_biaxial/`): `load_displacement.csv` (strain, σ₁/q, lateral and
//! volumetric strain, the area fraction of the box between the platens, plain and with
//! the overlaps counted once, side pressure), `load_displacement.svg` (beside the dense
//! test's curve), `volume.svg` (the volumetric strain, beside the dense test's),
//! `fields.csv` (per RVE5 base particle: position initially and at the end, local area
//! fraction initially, after the consolidation and at the end, volumetric strain tr⟨ε⟩ of
//! eq. 22 since the cut and over the compression), and the pictures:
//! `packing_{dense,shrunk,deposited,cut}.svg` (Fig. 18's four stages),
//! `area_fraction_{initial,start,end}.svg`, `volumetric_strain.svg` (since the cut),
//! `volumetric_strain_compression.svg`, `zone_{initial,end}.svg` (the densified zone, dark
//! grey, over the whole specimen) and `zoom_{initial,end}.svg` (the zoom of Fig. 19).

mod common;

use common::cli::{self, Args};
use dem_core::geom::planar::{HalfPlane, clip_convex, clip_half_plane, convex_hull, signed_area};
use dem_core::homog::{RveOptions, RveSet, SpecimenOutline};
use dem_core::mesh::{Outline, Porosity, RandomLattice, porous};
use dem_core::prelude::*;
use dem_core::snapshot;
use dem_plot::{Colour, LineChart, Series, SpecimenPlot};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

struct Options {
    width: f64,
    height: f64,
    spacing: f64,
    scale: (f64, f64),
    speed: Option<f64>,
    strain: f64,
    seed: u64,
    dense: Option<PathBuf>,
    out: PathBuf,
}

const USAGE: &str = "usage: porous_biaxial [--paper] [--width W] [--height H] [--spacing S] \
                     [--scale A,B] [--speed V] [--strain E] [--seed N] [--dense CSV] [--out DIR]";

fn options() -> Result<Options, String> {
    let mut o = Options {
        width: 0.20,
        height: 0.32,
        spacing: 0.0184,
        scale: (0.4, 0.7),
        speed: None,
        strain: 0.08,
        seed: 2024,
        dense: None,
        out: PathBuf::from("out/porous_biaxial"),
    };
    let mut args = Args::new();
    while let Some(flag) = args.flag() {
        match flag.as_str() {
            "--paper" => (o.width, o.height) = (0.40, 0.64),
            "--width" => o.width = args.positive(&flag)?,
            "--height" => o.height = args.positive(&flag)?,
            "--spacing" => o.spacing = args.positive(&flag)?,
            "--scale" => {
                let v = args.value(&flag)?;
                let parts: Vec<&str> = v.split(',').collect();
                let parse = |s: &str| s.trim().parse::<f64>().map_err(|e| format!("{flag}: {e}"));
                match parts.as_slice() {
                    [a, b] => o.scale = (parse(a)?, parse(b)?),
                    _ => return Err(format!("{flag} takes two numbers, A,B; got {v}")),
                }
            }
            "--speed" => o.speed = Some(args.positive(&flag)?),
            "--strain" => o.strain = args.positive(&flag)?,
            "--seed" => o.seed = args.parse(&flag)?,
            "--dense" => o.dense = Some(PathBuf::from(args.value(&flag)?)),
            "--out" => o.out = PathBuf::from(args.value(&flag)?),
            other => return Err(cli::unknown(other, USAGE)),
        }
    }
    Ok(o)
}

const Q: f64 = 1e7;
const DT: f64 = 1e-6;
/// The step of the pouring, which the paper does not give: two thirds of its estimate
/// (3.0e-6 s for the default packing), to halve the cost of the longest stage.
const POUR_DT: f64 = 2e-6;
const DENSITY: f64 = 5000.0;
const GRAVITY: f64 = 9.81;
// Walls of the test, in the order they are added.
const BOTTOM: usize = 0;
const TOP: usize = 1;
const LEFT: usize = 2;
const RIGHT: usize = 3;
/// The RVE of the field maps, in mean particle diameters (Section 5.5's compromise).
const RVE: f64 = 5.0;

type Law = Composite<TillemansHerrmann, ViscousCoulomb>;
type Sim = Simulation<Law, NoCohesion, VelocityVerlet>;

fn law() -> Result<Law, DemError> {
    Ok(Composite::new(
        TillemansHerrmann::new(1e9, 1e5)?,
        ViscousCoulomb::new(0.0, 0.0)?,
    ))
}

fn main() {
    cli::main_with("porous_biaxial", options, run);
}

fn run(o: &Options) -> Result<(), DemError> {
    std::fs::create_dir_all(&o.out)?;
    let started = Instant::now();
    let particles = packing(o, &started)?;
    compress(o, particles, &started)
}

/// A particle's world vertices.
fn world(p: &Particle) -> Vec<DVec2> {
    p.shape.world_vertices(&p.pose).collect()
}

/// Stages 1–4 of Fig. 18: lattice, shrunk and rotated, poured, cut.
fn packing(o: &Options, started: &Instant) -> Result<Vec<Particle>, DemError> {
    let porosity = Porosity::new(o.scale.0, o.scale.1, std::f64::consts::PI, o.seed)?;
    // The column must hold enough particles to fill the specimen after pouring: the
    // shrunk particles cover E[k²] of the column, the poured pack 0.845 of its box
    // (measured for k in [0.4, 0.7]); 15 % more for the rough surface above the cut.
    let (a, b) = o.scale;
    let shrunk_fraction = (a * a + a * b + b * b) / 3.0;
    let column = o.height * 0.845 / shrunk_fraction * 1.15;
    let outline = Outline::rectangle(DVec2::ZERO, DVec2::new(o.width, column))?;
    let dense = RandomLattice::new(o.spacing, 1.0, o.seed)?.build(&outline)?;
    let loose = porous(&dense, &porosity)?;
    println!(
        "porous_biaxial: dense lattice of {} cells over {:.2} m × {:.2} m (spacing {} m); \
         shrunk by k ∈ [{a}, {b}] and rotated ({} left unrotated): {:.1} % of the column covered",
        dense.len(),
        o.width,
        column,
        o.spacing,
        loose.unrotated,
        100.0 * loose.specimen.total_area() / (o.width * column)
    );
    let to_particles = |s: &dem_core::mesh::Specimen| -> Vec<Particle> {
        s.cells()
            .iter()
            .map(|c| Particle::new(c.polygon.clone(), c.pose(), DENSITY))
            .collect()
    };
    let view = DVec2::new(o.width, column);
    let grey = |n: usize| vec!["#aab7b8"; n];
    let dense_particles = to_particles(&dense);
    draw_particles(
        &dense_particles,
        &grey(dense_particles.len()),
        DVec2::ZERO,
        view,
        "(1) dense Voronoi lattice",
        &o.out.join("packing_dense.svg"),
    )?;
    let particles = to_particles(&loose.specimen);
    draw_particles(
        &particles,
        &grey(particles.len()),
        DVec2::ZERO,
        view,
        &format!("(2) shrunk by k ∈ [{a}, {b}], rotated"),
        &o.out.join("packing_shrunk.svg"),
    )?;

    // (3) Pouring: floor and two side walls, gravity, the test's law.
    let builder = Simulation::builder(law()?)
        .particles(particles)
        .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y)?)
        .wall(Wall::half_plane(DVec2::ZERO, DVec2::X)?)
        .wall(Wall::half_plane(DVec2::new(o.width, 0.0), -DVec2::X)?)
        .gravity(DVec2::new(0.0, -GRAVITY))
        .integrator(VelocityVerlet);
    let estimate = builder.stable_dt()?;
    println!("pouring: Δt = {POUR_DT:e} s; step estimate {estimate}");
    let mut sim = builder.dt(POUR_DT).build()?;
    // At rest (the criterion of `dem_core::Deposition`, with a looser level): kinetic
    // energy per particle below 1e-4 of the energy of a fall through one mean diameter,
    // M̄ g d̄, i.e. speeds of a few mm/s. What is left is nothing against the
    // consolidation under q, whose stresses are a thousand times gravity's.
    let n = sim.particle_count() as f64;
    let (mass, diameter) = (0..sim.particle_count()).fold((0.0, 0.0), |(m, d), i| {
        (m + sim.mass(i), d + sim.shape(i).equal_area_diameter())
    });
    let rest = 1e-4 * (mass / n) * GRAVITY * (diameter / n) * n;
    // Without friction the pack creeps for a long time at speeds of millimetres per
    // second: the pouring stops at rest or at the latest 0.4 s after the column's top
    // would have reached the floor in free fall.
    let max_time = (2.0 * column / GRAVITY).sqrt() + 0.4;
    let chunk = 10_000;
    loop {
        sim.run(chunk, &mut ())?;
        let top = (0..sim.particle_count())
            .map(|i| sim.position(i).y)
            .fold(0.0f64, f64::max);
        let kinetic = sim.energy().kinetic;
        println!(
            "  t = {:5.3} s  kinetic {:.3e} J (rest below {:.1e})  highest centre {:.3} m  ({:.0} s)",
            sim.time(),
            kinetic,
            rest,
            top,
            started.elapsed().as_secs_f64()
        );
        if kinetic < rest || sim.time() >= max_time {
            break;
        }
    }
    let kinetic = sim.energy().kinetic;
    println!(
        "poured in {:.2} s: {}, rms speed {:.2e} m/s; velocities set to zero",
        sim.time(),
        if kinetic < rest {
            "at rest"
        } else {
            "still creeping"
        },
        (2.0 * kinetic / mass).sqrt()
    );
    let poured: Vec<Particle> = (0..sim.particle_count())
        .map(|i| Particle::new(sim.shape(i).clone(), sim.pose(i), DENSITY))
        .collect();
    draw_particles(
        &poured,
        &grey(poured.len()),
        DVec2::ZERO,
        view,
        &format!("(3) poured, at rest after {:.2} s", sim.time()),
        &o.out.join("packing_deposited.svg"),
    )?;

    // (4) The cut at y = H.
    let below = HalfPlane::left_of_line(DVec2::new(0.0, o.height), -DVec2::X);
    let mut cut = Vec::new();
    let (mut removed, mut clipped) = (0usize, 0usize);
    let lowest_top = surface_low_point(&poured, o.width);
    if lowest_top < o.height {
        return Err(DemError::Missing {
            what: "a pack taller than the specimen",
            hint: "the poured pack has a dip below the cut: give a smaller --height or a taller column",
        });
    }
    for p in &poured {
        let v = world(p);
        let part = clip_half_plane(&v, &below, 1e-12 * o.spacing);
        if part.len() == v.len() && part == v {
            cut.push(p.clone());
            continue;
        }
        if part.len() < 3 || signed_area(&part) < 0.2 * p.shape.area() {
            removed += 1;
            continue;
        }
        let (shape, centroid) = ConvexPolygon::new_placed(&part)?;
        clipped += 1;
        cut.push(Particle::new(shape, Pose::from_position(centroid), DENSITY));
    }
    let area: f64 = cut.iter().map(|p| p.shape.area()).sum();
    println!(
        "cut at {:.3} m: {} particles kept ({clipped} clipped, {removed} removed), area fraction {:.4}",
        o.height,
        cut.len(),
        area / (o.width * o.height)
    );
    draw_particles(
        &cut,
        &grey(cut.len()),
        DVec2::ZERO,
        view,
        "(4) cut flat at the specimen's height",
        &o.out.join("packing_cut.svg"),
    )?;
    Ok(cut)
}

/// The lowest point of the pack's upper surface: over columns one width/40 wide, the
/// smallest of the columns' highest vertices.
fn surface_low_point(particles: &[Particle], width: f64) -> f64 {
    let bins = 40;
    let mut top = vec![0.0f64; bins];
    for p in particles {
        for v in world(p) {
            let k = ((v.x / width * bins as f64) as usize).min(bins - 1);
            top[k] = top[k].max(v.y);
        }
    }
    top.into_iter().fold(f64::INFINITY, f64::min)
}

/// One row of the load–displacement record.
#[derive(Clone, Copy)]
struct Record {
    time: f64,
    displacement: f64,
    axial_strain: f64,
    axial_stress: f64,
    lateral_strain: f64,
    volumetric_strain: f64,
    area_fraction: f64,
    covered_fraction: f64,
    side_pressure: f64,
    kinetic: f64,
}

/// A platen held at the pressure q over the distance between two other platens (the
/// servo of `examples/biaxial.rs`, where its gains are derived).
fn servo(over: [usize; 2], gain: f64, integral_time: f64) -> WallMotion {
    WallMotion::Servo(Servo {
        target: ServoTarget::Pressure {
            pressure: Q,
            between: over,
            thickness: 1.0,
        },
        gain,
        max_speed: 0.2,
        integral_time,
    })
}

/// The biaxial test on the cut packing.
fn compress(o: &Options, particles: Vec<Particle>, started: &Instant) -> Result<(), DemError> {
    let size = DVec2::new(o.width, o.height);
    let solid: f64 = particles.iter().map(|p| p.shape.area()).sum();
    let aspect = (o.width / o.height) / (0.40 / 0.64);
    let (side_gain, axial_gain) = (2e-7 * aspect, 2e-7 / aspect);
    let half_plane = Wall::half_plane;
    let builder = Simulation::builder(law()?)
        .particles(particles)
        .moving_wall(
            half_plane(DVec2::ZERO, DVec2::Y)?,
            servo([LEFT, RIGHT], axial_gain, f64::INFINITY),
        )
        .moving_wall(
            half_plane(DVec2::new(0.0, o.height), -DVec2::Y)?,
            servo([LEFT, RIGHT], axial_gain, f64::INFINITY),
        )
        .moving_wall(
            half_plane(DVec2::ZERO, DVec2::X)?,
            servo([BOTTOM, TOP], side_gain, f64::INFINITY),
        )
        .moving_wall(
            half_plane(DVec2::new(o.width, 0.0), -DVec2::X)?,
            servo([BOTTOM, TOP], side_gain, f64::INFINITY),
        )
        .integrator(VelocityVerlet);
    let estimate = builder.stable_dt()?;
    let mut sim = builder.dt(DT).build()?;
    // The initial state (Fig. 19a): the cut packing, before any load. Strains and the
    // RVEs' members are taken from here.
    let initial = snapshot(&sim, None);
    let initial_poses: Vec<Pose> = (0..sim.particle_count()).map(|i| sim.pose(i)).collect();
    let rves = RveSet::new(
        &initial,
        &SpecimenOutline::rectangle(DVec2::ZERO, size)?,
        RveOptions::new(RVE)?,
    )?;
    let fraction_initial = area_fractions(&sim, &rves, &initial_poses);
    println!(
        "biaxial: {} particles, {} m × {} m, q = {Q:e} Pa, Δt = {DT:e} s; step estimate {estimate}",
        sim.particle_count(),
        o.width,
        o.height,
    );

    // 1. Consolidation under q on all sides.
    sim.run(40_000, &mut ())?;
    let (h0, w0) = (
        sim.wall_separation(BOTTOM, TOP),
        sim.wall_separation(LEFT, RIGHT),
    );
    println!(
        "consolidated after {:.0} ms: axial {:.4} q, lateral {:.4} q, area fraction {:.4} \
         (covered {:.4}; cut: {:.4}), kinetic {:.3e} J ({:.0} s)",
        sim.time() * 1e3,
        sim.wall_pressure(TOP, [LEFT, RIGHT], 1.0) / Q,
        sim.wall_pressure(RIGHT, [BOTTOM, TOP], 1.0) / Q,
        solid / (h0 * w0),
        covered(&sim, solid) / (h0 * w0),
        solid / (o.width * o.height),
        sim.energy().kinetic,
        started.elapsed().as_secs_f64()
    );
    let (y_bottom0, y_top0) = (
        sim.wall_displacement(BOTTOM).y,
        sim.wall_displacement(TOP).y,
    );
    let start = snapshot(&sim, None);
    let start_poses: Vec<Pose> = (0..sim.particle_count()).map(|i| sim.pose(i)).collect();
    let fraction_start = area_fractions(&sim, &rves, &start_poses);
    sim.set_wall_motion(LEFT, servo([BOTTOM, TOP], side_gain, 0.04))?;
    sim.set_wall_motion(RIGHT, servo([BOTTOM, TOP], side_gain, 0.04))?;

    // 2. Axial compression.
    let speed = o.speed.unwrap_or(0.1 * o.height / 0.64);
    let ramp_steps = 2000u64;
    let target = o.strain * h0;
    let mut records = Vec::new();
    let mut csv = String::from(
        "time_s,displacement_m,axial_strain,axial_stress_over_q,lateral_strain,volumetric_strain,area_fraction,covered_fraction,side_pressure_over_q,kinetic_J\n",
    );
    let mut step = 0u64;
    let mut next_report = 0.0;
    loop {
        let v = speed * ((step + 1) as f64 / ramp_steps as f64).min(1.0);
        sim.set_wall_motion(BOTTOM, WallMotion::Velocity(DVec2::new(0.0, v)))?;
        sim.set_wall_motion(TOP, WallMotion::Velocity(DVec2::new(0.0, -v)))?;
        sim.step()?;
        step += 1;
        let u =
            (sim.wall_displacement(BOTTOM).y - y_bottom0) - (sim.wall_displacement(TOP).y - y_top0);
        if step.is_multiple_of(200) || u >= target {
            let h = sim.wall_separation(BOTTOM, TOP);
            let w = sim.wall_separation(LEFT, RIGHT);
            let axial = 0.5
                * (sim.wall_pressure(TOP, [LEFT, RIGHT], 1.0)
                    + sim.wall_pressure(BOTTOM, [LEFT, RIGHT], 1.0));
            let r = Record {
                time: sim.time(),
                displacement: u,
                axial_strain: u / h0,
                axial_stress: axial / Q,
                lateral_strain: (w - w0) / w0,
                volumetric_strain: (h * w - h0 * w0) / (h0 * w0),
                area_fraction: solid / (h * w),
                covered_fraction: covered(&sim, solid) / (h * w),
                side_pressure: sim.wall_pressure(RIGHT, [BOTTOM, TOP], 1.0) / Q,
                kinetic: sim.energy().kinetic,
            };
            let _ = writeln!(
                csv,
                "{:.9},{:.9e},{:.9e},{:.9},{:.9e},{:.9e},{:.6},{:.6},{:.9},{:.6e}",
                r.time,
                r.displacement,
                r.axial_strain,
                r.axial_stress,
                r.lateral_strain,
                r.volumetric_strain,
                r.area_fraction,
                r.covered_fraction,
                r.side_pressure,
                r.kinetic
            );
            records.push(r);
            if r.axial_strain >= next_report {
                println!(
                    "ε₁ = {:6.3} %  σ₁/q = {:7.4}  ε_v = {:7.3} %  area fraction {:.4} (covered {:.4})  side p/q = {:6.4}  ({:.0} s)",
                    100.0 * r.axial_strain,
                    r.axial_stress,
                    100.0 * r.volumetric_strain,
                    r.area_fraction,
                    r.covered_fraction,
                    r.side_pressure,
                    started.elapsed().as_secs_f64()
                );
                next_report += 0.005;
            }
        }
        if u >= target {
            break;
        }
    }
    std::fs::write(o.out.join("load_displacement.csv"), &csv)?;

    // 3. Fields over RVE5: the area fraction initially, at the start of the compression and
    // at the end; tr⟨ε⟩ (eq. 22) from the initial state and over the compression alone.
    let end_poses: Vec<Pose> = (0..sim.particle_count()).map(|i| sim.pose(i)).collect();
    let fraction_end = area_fractions(&sim, &rves, &end_poses);
    let volumetric = |reference: &dem_core::homog::Snapshot| -> Result<Vec<f64>, DemError> {
        let now = snapshot(&sim, Some(reference));
        Ok(rves
            .evaluate(&now)?
            .records
            .into_iter()
            .map(|r| {
                r.averages
                    .map_or(f64::NAN, |a| a.strain.x_axis.x + a.strain.y_axis.y)
            })
            .collect())
    };
    let strain = volumetric(&initial)?;
    let strain_compression = volumetric(&start)?;
    let mut fields = String::from(
        "base,x_initial_m,y_initial_m,x_end_m,y_end_m,area_fraction_initial,area_fraction_start,area_fraction_end,volumetric_strain_total,volumetric_strain_compression\n",
    );
    for (k, &b) in rves.bases().iter().enumerate() {
        let (p0, p1) = (
            initial_poses[b as usize].position,
            end_poses[b as usize].position,
        );
        let _ = writeln!(
            fields,
            "{b},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6e},{:.6e}",
            p0.x,
            p0.y,
            p1.x,
            p1.y,
            fraction_initial[k],
            fraction_start[k],
            fraction_end[k],
            strain[k],
            strain_compression[k]
        );
    }
    std::fs::write(o.out.join("fields.csv"), fields)?;
    let shapes: Vec<ConvexPolygon> = (0..sim.particle_count())
        .map(|i| sim.shape(i).clone())
        .collect();
    let pictures = Pictures {
        shapes: &shapes,
        size,
        rves: &rves,
        out: &o.out,
    };
    let last = records.last().copied().ok_or(DemError::Missing {
        what: "records",
        hint: "the compression ran no step",
    })?;
    pictures.fraction_map(
        &initial_poses,
        &fraction_initial,
        "initial (cut)",
        "initial",
    )?;
    pictures.fraction_map(
        &start_poses,
        &fraction_start,
        "after the consolidation",
        "start",
    )?;
    pictures.fraction_map(
        &end_poses,
        &fraction_end,
        &format!("ε₁ = {:.1} %", 100.0 * last.axial_strain),
        "end",
    )?;
    pictures.strain_map(
        &end_poses,
        &strain,
        &format!("since the cut, ε₁ = {:.1} %", 100.0 * last.axial_strain),
        "volumetric_strain",
    )?;
    pictures.strain_map(
        &end_poses,
        &strain_compression,
        &format!(
            "over the compression, ε₁ = {:.1} %",
            100.0 * last.axial_strain
        ),
        "volumetric_strain_compression",
    )?;
    let zone = pictures.zone(&initial_poses, &end_poses, &strain, last.axial_strain)?;
    let zone_fraction = |f: &[f64]| {
        let (mut sum, mut n) = (0.0, 0.0);
        for (k, &b) in rves.bases().iter().enumerate() {
            if zone.members.contains(&(b as usize)) {
                sum += f[k];
                n += 1.0;
            }
        }
        sum / n
    };
    println!(
        "densified zone: {} particles around ({:.3}, {:.3}) m, tr⟨ε⟩ ≤ {:.2} % (mean {:.2} %, \
         lowest {:.2} %, all RVEs {:.2} %); thickness {:.2} → {:.2} cm, hull of its centres {:.1} → {:.1} cm²; \
         area fraction {:.4} → {:.4} → {:.4} (all RVEs {:.4} → {:.4} → {:.4}; initial → consolidated → end)",
        zone.members.len(),
        zone.centre[0].x,
        zone.centre[0].y,
        100.0 * zone.level,
        100.0 * zone.zone_strain,
        100.0 * zone.min_strain,
        100.0 * zone.mean_strain,
        100.0 * zone.thickness[0],
        100.0 * zone.thickness[1],
        1e4 * zone.hull[0],
        1e4 * zone.hull[1],
        zone_fraction(&fraction_initial),
        zone_fraction(&fraction_start),
        zone_fraction(&fraction_end),
        mean(&fraction_initial),
        mean(&fraction_start),
        mean(&fraction_end),
    );

    let (dense, source) = dense_curve(o)?;
    let curve: Vec<(f64, f64)> = records
        .iter()
        .map(|r| (100.0 * r.axial_strain, r.axial_stress))
        .collect();

    let dense_name = format!("dense test ({source})");
    let (red, blue) = (Colour::rgb(0xc0, 0x39, 0x2b), Colour::rgb(0x24, 0x71, 0xa3));
    dem_plot::write_line_chart(
        o.out.join("load_displacement.svg"),
        &LineChart::new(
            "Porous and dense biaxial tests: axial stress σ₁ over the side pressure q",
            "axial strain ε₁ (%)",
            "σ₁ / q",
        )
        .series(Series::new("porous", curve.clone()).colour(red))
        .series(Series::new(dense_name, dense.clone()).colour(blue)),
    )?;
    let volume: Vec<(f64, f64)> = records
        .iter()
        .map(|r| (100.0 * r.axial_strain, 100.0 * r.volumetric_strain))
        .collect();
    // docs/biaxial.md, the table of the dense test's curve.
    let dense_volume = [
        (0.0, 0.0),
        (1.0, -0.31),
        (2.43, 0.0),
        (3.0, 0.88),
        (4.0, 1.56),
    ];
    dem_plot::write_line_chart(
        o.out.join("volume.svg"),
        &LineChart::new(
            "Volumetric strain of the box between the platens (negative: compaction)",
            "axial strain ε₁ (%)",
            "ε_v (%)",
        )
        .series(Series::new("porous", volume).colour(red))
        .series(Series::new("dense test (docs/biaxial.md)", dense_volume.to_vec()).colour(blue)),
    )?;
    let peak = records.iter().copied().fold(last, |p, r| {
        if r.axial_stress > p.axial_stress {
            r
        } else {
            p
        }
    });
    println!(
        "peak σ₁/q = {:.4} at ε₁ = {:.3} %; final σ₁/q = {:.4}, ε_v = {:.3} %, area fraction {:.4} at ε₁ = {:.3} %",
        peak.axial_stress,
        100.0 * peak.axial_strain,
        last.axial_stress,
        100.0 * last.volumetric_strain,
        last.area_fraction,
        100.0 * last.axial_strain
    );
    println!(
        "specimen: height {:.4} → {:.4} → {:.4} m, width {:.4} → {:.4} → {:.4} m (cut → consolidated → end)",
        o.height,
        h0,
        sim.wall_separation(BOTTOM, TOP),
        o.width,
        w0,
        sim.wall_separation(LEFT, RIGHT)
    );
    println!(
        "{} steps in {:.0} s; output in {}",
        sim.step_count(),
        started.elapsed().as_secs_f64(),
        o.out.display()
    );
    Ok(())
}

/// The area the particles cover inside the platens: their area `solid` less their
/// overlaps with each other and with the platens (at q = 1e7 Pa each contact's overlap is
/// about q·d²/E_n, 1 % of a particle's area, so the plain sum counts a few per cent twice).
fn covered(sim: &Sim, solid: f64) -> f64 {
    solid - sim.contacts().iter().map(|c| c.overlap_area).sum::<f64>()
}

/// Points (x, y) of a line plot.
type Curve = Vec<(f64, f64)>;

/// The dense test's σ₁/q against ε₁ (%): from its CSV when there is one, else the values
/// printed in `docs/biaxial.md` (its default run, Verlet); and which of the two.
fn dense_curve(o: &Options) -> Result<(Curve, &'static str), DemError> {
    let path = o
        .dense
        .clone()
        .unwrap_or_else(|| PathBuf::from("out/biaxial/load_displacement.csv"));
    if path.exists() {
        let text = std::fs::read_to_string(&path)?;
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
        let col = |name: &str| header.iter().position(|h| *h == name);
        let (Some(e), Some(s)) = (col("axial_strain"), col("axial_stress_over_q")) else {
            return Err(DemError::Missing {
                what: "the columns axial_strain and axial_stress_over_q",
                hint: "--dense takes the load_displacement.csv of examples/biaxial.rs",
            });
        };
        let points = lines
            .filter_map(|l| {
                let f: Vec<&str> = l.split(',').collect();
                Some((
                    100.0 * f.get(e)?.parse::<f64>().ok()?,
                    f.get(s)?.parse::<f64>().ok()?,
                ))
            })
            .collect();
        return Ok((points, "its CSV"));
    } else if o.dense.is_some() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::NotFound,
            format!("--dense: no file {}", path.display()),
        )
        .into());
    }
    // docs/biaxial.md: the table of the Verlet run and the curve's table.
    let table = [
        (0.0, 1.0),
        (0.25, 1.1126),
        (0.75, 1.4407),
        (1.0, 1.59),
        (1.25, 1.7189),
        (1.75, 1.9025),
        (2.26, 1.9891),
        (2.432, 1.9960),
        (2.75, 1.8926),
        (3.0, 1.58),
        (3.26, 1.4789),
        (3.75, 1.2994),
        (4.0, 1.2800),
    ];
    Ok((table.to_vec(), "docs/biaxial.md"))
}

/// The area fraction inside each RVE's circle (radius N·d̄/2 about the base particle's
/// centre in `poses`): the particles' area clipped to a 48-gon inscribed in the circle,
/// over the 48-gon's area.
fn area_fractions(sim: &Sim, rves: &RveSet, poses: &[Pose]) -> Vec<f64> {
    let r = rves.radius();
    let ring: Vec<DVec2> = (0..48)
        .map(|k| DVec2::from_angle(std::f64::consts::TAU * k as f64 / 48.0) * r)
        .collect();
    let ring_area = signed_area(&ring);
    let verts: Vec<Vec<DVec2>> = (0..sim.particle_count())
        .map(|i| sim.shape(i).world_vertices(&poses[i]).collect())
        .collect();
    let reach: Vec<f64> = (0..sim.particle_count())
        .map(|i| sim.shape(i).bounding_radius())
        .collect();
    rves.bases()
        .iter()
        .map(|&b| {
            let c = poses[b as usize].position;
            let window: Vec<DVec2> = ring.iter().map(|v| *v + c).collect();
            let covered: f64 = (0..verts.len())
                .filter(|&i| (poses[i].position - c).length() < r + reach[i])
                .map(|i| signed_area(&clip_convex(&verts[i], &window, 1e-15)))
                .sum();
            covered / ring_area
        })
        .collect()
}

/// The pictures of the fields, drawn from stored poses.
struct Pictures<'a> {
    shapes: &'a [ConvexPolygon],
    size: DVec2,
    rves: &'a RveSet,
    out: &'a Path,
}

impl Pictures<'_> {
    /// Each particle coloured by the value of the RVE it is the base of (light grey: not a
    /// base, its RVE does not fit in the specimen).
    fn by_base(&self, values: &[f64], colour: impl Fn(f64) -> String) -> Vec<String> {
        let mut colours = vec!["#eaeded".to_owned(); self.shapes.len()];
        for (k, &b) in self.rves.bases().iter().enumerate() {
            if values[k].is_finite() {
                colours[b as usize] = colour(values[k]);
            }
        }
        colours
    }

    fn particles(&self, poses: &[Pose]) -> Vec<Particle> {
        self.shapes
            .iter()
            .zip(poses)
            .map(|(s, p)| Particle::new(s.clone(), *p, DENSITY))
            .collect()
    }

    /// The local area fraction: white at 0.84, dark blue at 0.96.
    fn fraction_map(
        &self,
        poses: &[Pose],
        fraction: &[f64],
        stage: &str,
        name: &str,
    ) -> Result<(), DemError> {
        let colours = self.by_base(fraction, |f| {
            let t = ((f - 0.84) / 0.12).clamp(0.0, 1.0);
            let c = |lo: f64, hi: f64| (lo + (hi - lo) * t) as u8;
            format!(
                "#{:02x}{:02x}{:02x}",
                c(255.0, 8.0),
                c(255.0, 48.0),
                c(255.0, 107.0)
            )
        });
        draw_particles(
            &self.particles(poses),
            &colours,
            DVec2::splat(-0.01),
            self.size + DVec2::splat(0.01),
            &format!("area fraction over RVE{RVE}, {stage} (white 0.84, blue 0.96)"),
            &self.out.join(format!("area_fraction_{name}.svg")),
        )
    }

    /// tr⟨ε⟩ over RVE5: blue compaction, red dilation, scaled by the 98th percentile of
    /// |tr ε|.
    fn strain_map(
        &self,
        poses: &[Pose],
        strain: &[f64],
        stage: &str,
        name: &str,
    ) -> Result<(), DemError> {
        let top = percentile(
            strain.iter().filter(|e| e.is_finite()).map(|e| e.abs()),
            0.98,
        )
        .max(1e-12);
        let colours = self.by_base(strain, |e| {
            let t = (e / top).clamp(-1.0, 1.0);
            let fade = |c: f64| (255.0 * (1.0 - c.abs())) as u8;
            if t >= 0.0 {
                format!("#ff{:02x}{:02x}", fade(t), fade(t))
            } else {
                format!("#{:02x}{:02x}ff", fade(t), fade(t))
            }
        });
        draw_particles(
            &self.particles(poses),
            &colours,
            DVec2::splat(-0.01),
            self.size + DVec2::splat(0.01),
            &format!(
                "tr⟨ε⟩ over RVE{RVE} {stage} (blue −{:.1} %, red +{:.1} %)",
                100.0 * top,
                100.0 * top
            ),
            &self.out.join(format!("{name}.svg")),
        )
    }

    /// The densified zone (dark grey) before and after, over the whole specimen and
    /// zoomed; returns what it measured.
    ///
    /// The zone is grown from the base particle whose RVE compacted most (smallest
    /// tr⟨ε⟩), through neighbouring base particles (reference centres closer than one
    /// RVE radius) whose tr⟨ε⟩ is half a standard deviation (over the RVEs) or more
    /// below the mean. Its thickness is measured along the load, √12·σ_y of its centres
    /// (the thickness of a uniform layer with that spread), and its size by the convex
    /// hull of its centres.
    fn zone(
        &self,
        start: &[Pose],
        end: &[Pose],
        strain: &[f64],
        axial: f64,
    ) -> Result<Zone, DemError> {
        let bases = self.rves.bases();
        let finite: Vec<usize> = (0..bases.len())
            .filter(|&k| strain[k].is_finite())
            .collect();
        let mean = finite.iter().map(|&k| strain[k]).sum::<f64>() / finite.len().max(1) as f64;
        let seed = finite
            .iter()
            .copied()
            .min_by(|&a, &b| strain[a].total_cmp(&strain[b]))
            .ok_or(DemError::Missing {
                what: "RVEs with a strain",
                hint: "the specimen is too small for RVE5",
            })?;
        let sd = (finite
            .iter()
            .map(|&k| (strain[k] - mean).powi(2))
            .sum::<f64>()
            / finite.len() as f64)
            .sqrt();
        let level = mean - 0.5 * sd;
        let at = |k: usize| start[bases[k] as usize].position;
        let reach = self.rves.radius();
        let mut inside = vec![false; bases.len()];
        let mut stack = vec![seed];
        inside[seed] = true;
        while let Some(k) = stack.pop() {
            for &j in &finite {
                if !inside[j] && strain[j] <= level && (at(j) - at(k)).length() < reach {
                    inside[j] = true;
                    stack.push(j);
                }
            }
        }
        let members: Vec<usize> = (0..bases.len())
            .filter(|&k| inside[k])
            .map(|k| bases[k] as usize)
            .collect();
        let centre = |poses: &[Pose]| {
            members.iter().map(|&i| poses[i].position).sum::<DVec2>() / members.len() as f64
        };
        let (c0, c1) = (centre(start), centre(end));
        let n = members.len() as f64;
        let thickness_of = |poses: &[Pose], c: DVec2| {
            12f64.sqrt()
                * (members
                    .iter()
                    .map(|&i| (poses[i].position.y - c.y).powi(2))
                    .sum::<f64>()
                    / n)
                    .sqrt()
        };
        let hull_area = |poses: &[Pose]| {
            let centres: Vec<DVec2> = members.iter().map(|&i| poses[i].position).collect();
            signed_area(&convex_hull(&centres))
        };
        let thickness = [thickness_of(start, c0), thickness_of(end, c1)];
        let hull = [hull_area(start), hull_area(end)];
        let zone = Zone {
            members: members.clone(),
            level,
            min_strain: strain[seed],
            mean_strain: mean,
            zone_strain: (0..bases.len())
                .filter(|&k| inside[k])
                .map(|k| strain[k])
                .sum::<f64>()
                / n,
            centre: [c0, c1],
            thickness,
            hull,
        };
        let mut colours = vec!["#d5d8dc".to_owned(); self.shapes.len()];
        for &i in &members {
            colours[i] = "#4d5656".to_owned();
        }
        // Whole specimen.
        for (poses, name, stage) in [
            (start, "initial", "initial".to_owned()),
            (end, "end", format!("ε₁ = {:.1} %", 100.0 * axial)),
        ] {
            draw_particles(
                &self.particles(poses),
                &colours,
                DVec2::splat(-0.01),
                self.size + DVec2::splat(0.01),
                &format!("densified zone (dark grey), {stage}"),
                &self.out.join(format!("zone_{name}.svg")),
            )?;
        }
        // The zoom: a square of four RVE radii (two RVE5 across) about the particle that
        // compacted most, initially and where it is at the end, at the same scale.
        let half_box = DVec2::splat(2.0 * reach);
        let core = bases[seed] as usize;
        for (poses, c, name, stage) in [
            (start, start[core].position, "initial", "initial".to_owned()),
            (
                end,
                end[core].position,
                "end",
                format!("ε₁ = {:.1} %", 100.0 * axial),
            ),
        ] {
            let (min, max) = (c - half_box, c + half_box);
            let shown: Vec<usize> = (0..self.shapes.len())
                .filter(|&i| {
                    let p = poses[i].position;
                    p.x > min.x && p.x < max.x && p.y > min.y && p.y < max.y
                })
                .collect();
            let ps: Vec<Particle> = shown
                .iter()
                .map(|&i| Particle::new(self.shapes[i].clone(), poses[i], DENSITY))
                .collect();
            let cs: Vec<&str> = shown.iter().map(|&i| colours[i].as_str()).collect();
            draw_particles(
                &ps,
                &cs,
                min,
                max,
                &format!("zoom on the most compacted RVE, {stage}"),
                &self.out.join(format!("zoom_{name}.svg")),
            )?;
        }
        Ok(zone)
    }
}

/// What [`Pictures::zone`] measured of the densified zone.
#[derive(Clone, Debug)]
struct Zone {
    /// Its particles.
    members: Vec<usize>,
    /// The tr⟨ε⟩ level that bounds it.
    level: f64,
    /// Its smallest and the specimen's mean tr⟨ε⟩.
    min_strain: f64,
    mean_strain: f64,
    /// Its mean tr⟨ε⟩.
    zone_strain: f64,
    /// Its centre at the start and at the end.
    centre: [DVec2; 2],
    /// Its thickness along the load (√12 times the spread of its centres' heights: the
    /// thickness of a uniform layer with that spread), initially and at the end.
    thickness: [f64; 2],
    /// The area of the convex hull of its centres, initially and at the end.
    hull: [f64; 2],
}

/// The mean of the finite values.
fn mean(v: &[f64]) -> f64 {
    let f: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    f.iter().sum::<f64>() / f.len().max(1) as f64
}

/// The `q`-quantile of `values` (0 when empty).
fn percentile(values: impl Iterator<Item = f64>, q: f64) -> f64 {
    let mut v: Vec<f64> = values.collect();
    v.sort_by(f64::total_cmp);
    v.get(((v.len() as f64 * q) as usize).min(v.len().saturating_sub(1)))
        .copied()
        .unwrap_or(0.0)
}

/// Draws `particles`, particle `i` filled with `colours[i]`, in the view `[min, max]`.
fn draw_particles(
    particles: &[Particle],
    colours: &[impl AsRef<str>],
    min: DVec2,
    max: DVec2,
    title: &str,
    path: &Path,
) -> Result<(), DemError> {
    let polygons: Vec<Vec<DVec2>> = particles.iter().map(world).collect();
    let fills: Vec<Colour> = colours
        .iter()
        .map(|c| Colour::from_hex(c.as_ref()).unwrap_or(Colour::GREY))
        .collect();
    let extent = max - min;
    let plot = SpecimenPlot::new(title, polygons)
        .fill(dem_plot::Fill::Colours(fills))
        .outlines(Colour::rgb(0x33, 0x33, 0x33))
        .view(min, max)
        .width(if extent.x > extent.y { 720 } else { 480 });
    Ok(dem_plot::write_specimen(path, &plot)?)
}
