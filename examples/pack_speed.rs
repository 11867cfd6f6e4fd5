//! Speed and memory on the packs users run, at sizes from 10³ particles up: a table of
//! particle-steps per second and bytes per particle.
//!
//! ```text
//! cargo run --release --example pack_speed [-- options]
//!   --packs LIST    comma-separated, from pile, voronoi, lattice, honeycomb (default all)
//!   --sizes LIST    particle counts (default 1000,10000,100000; add 1000000 for the full
//!                   table: about 10 minutes per pack and thread count)
//!   --threads LIST  thread counts (default 1,2)
//!   --steps N       timed steps per run (default 200, after 20 untimed)
//! ```
//!
//! The packs:
//!
//! * `pile`: the settled pile of random 5–8-gons of `stability_table` (mean radius 5.6 mm,
//!   ρ = 5000 kg/m³, a box 40 cm wide under 100 g), Feng–Owen (eq. 7, E_n = 3.5e13 N/m⁴,
//!   γ_n = 1e5 1/s) and eq. 9 friction (μ_t = 0.5); about 2 contacts per particle. Up to
//!   2500 particles a pile is settled for the size; larger ones are side-by-side copies of
//!   the settled 2500 (the box as wide as the copies), settled once per table and passed
//!   to the runs in a file.
//! * `voronoi`: the random Voronoi lattice of the biaxial test (1 cm cells, `RandomLattice`),
//!   every centroid moved towards the middle by 0.1 % and held by four walls, so that every
//!   pair of neighbours presses face to face: eq. 5 (E_n = 1e9 Pa, γ_n = 1e5 1/s), no
//!   friction; about 3 contacts per particle.
//! * `lattice`: the same lattice glued by brittle beams on every shared edge (the
//!   L-shape's, `BrittleBeamParameters::l_shape`), at rest: about 3 bonds per particle,
//!   their contacts suppressed.
//! * `honeycomb`: regular hexagons (1 cm circumradius) on the honeycomb lattice, pressed
//!   together by 0.15 % in a box, Feng–Owen + eq. 9 (the case of `benches/step.rs`): every
//!   contact a face contact that the warm start handles.
//!
//! Every run is velocity Verlet at 0.8 times the step estimate, the run guard and the
//! energy ledger on, in a process of its own (so that its peak resident memory is its
//! own), with `RAYON_NUM_THREADS` set to the thread count (one thread: `parallel(false)`).
//! Wall-clock figures on a shared machine vary: compare rows of one table only.

mod common;

use common::cli::{self, Args};
use common::honeycomb;
use common::pile;
use dem_core::bonds_from_adjacency;
use dem_core::cohesion::{BrittleBeam, BrittleBeamParameters};
use dem_core::mesh::{Outline, RandomLattice, Specimen};
use dem_core::prelude::*;
use std::path::PathBuf;
use std::process::Command;
use std::time::Instant;

const PACKS: [&str; 4] = ["pile", "voronoi", "lattice", "honeycomb"];
const USAGE: &str = "usage: pack_speed [--packs LIST] [--sizes LIST] [--threads LIST] [--steps N]";
/// Particles in the settled pile that larger piles copy.
const TILE: usize = 2500;
/// Untimed steps before the timed ones (the neighbour lists and warm starts settle in).
const WARM_UP: u64 = 20;

struct Options {
    packs: Vec<String>,
    sizes: Vec<usize>,
    threads: Vec<usize>,
    steps: u64,
    /// Internal: run one pack at one size and print its measurements.
    one: Option<(String, usize, usize)>,
    /// Internal: the settled pile tile to copy.
    tile: Option<PathBuf>,
}

fn list<T: std::str::FromStr>(text: &str, flag: &str) -> Result<Vec<T>, String> {
    text.split(',')
        .map(|s| {
            s.trim()
                .parse()
                .map_err(|_| format!("{flag}: cannot read `{s}`"))
        })
        .collect()
}

fn options() -> Result<Options, String> {
    let mut o = Options {
        packs: PACKS.iter().map(|s| s.to_string()).collect(),
        sizes: vec![1000, 10_000, 100_000],
        threads: vec![1, 2],
        steps: 200,
        one: None,
        tile: None,
    };
    let mut args = Args::new();
    while let Some(flag) = args.flag() {
        match flag.as_str() {
            "--packs" => o.packs = list(&args.value(&flag)?, &flag)?,
            "--sizes" => o.sizes = list(&args.value(&flag)?, &flag)?,
            "--threads" => o.threads = list(&args.value(&flag)?, &flag)?,
            "--steps" => o.steps = args.parse(&flag)?,
            "--one" => {
                let v: Vec<String> = list(&args.value(&flag)?, &flag)?;
                let [pack, size, threads] = v.as_slice() else {
                    return Err("--one takes PACK,SIZE,THREADS".into());
                };
                let size = size.parse().map_err(|_| "--one: bad size".to_string())?;
                let threads = threads
                    .parse()
                    .map_err(|_| "--one: bad threads".to_string())?;
                o.one = Some((pack.clone(), size, threads));
            }
            "--tile" => o.tile = Some(PathBuf::from(args.value(&flag)?)),
            other => return Err(cli::unknown(other, USAGE)),
        }
    }
    if let Some(bad) = o.packs.iter().find(|p| !PACKS.contains(&p.as_str())) {
        return Err(format!("--packs: unknown pack `{bad}` (one of {PACKS:?})"));
    }
    if o.sizes.iter().any(|&n| n < 100) {
        return Err("--sizes: at least 100 particles".into());
    }
    if o.threads.contains(&0) {
        return Err("--threads: at least 1".into());
    }
    if o.steps == 0 {
        return Err("--steps must be at least 1".into());
    }
    Ok(o)
}

fn main() {
    cli::main_with("pack_speed", options, run);
}

fn run(o: &Options) -> Result<(), DemError> {
    if let Some((pack, size, threads)) = &o.one {
        return measure_one(pack, *size, *threads, o.steps, o.tile.as_deref());
    }
    let out = PathBuf::from("out/pack_speed");
    std::fs::create_dir_all(&out)?;
    // The pile's tile, settled once for every run that copies it.
    let tile = out.join("pile_tile.txt");
    if o.packs.iter().any(|p| p == "pile") && o.sizes.iter().any(|&n| n > TILE) {
        println!("settling the pile of {TILE} that larger piles copy");
        let settled = pile::settle(pile_law()?, TILE)?;
        let text: String = settled
            .iter()
            .map(|p| {
                format!(
                    "{:e} {:e} {:e}\n",
                    p.pose.position.x, p.pose.position.y, p.pose.angle
                )
            })
            .collect();
        std::fs::write(&tile, text)?;
    }
    let exe = std::env::current_exe()?;
    println!(
        "| pack | particles | contacts per particle | bonds per particle | candidate pairs per particle | threads | M particle-steps/s | ns per particle-step | peak RSS (MB) | bytes per particle |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    for pack in &o.packs {
        for &size in &o.sizes {
            for &threads in &o.threads {
                let output = Command::new(&exe)
                    .args(["--one", &format!("{pack},{size},{threads}")])
                    .args(["--steps", &o.steps.to_string()])
                    .args(["--tile", &tile.display().to_string()])
                    .env("RAYON_NUM_THREADS", threads.to_string())
                    .output()?;
                let stdout = String::from_utf8_lossy(&output.stdout);
                match stdout.lines().find(|l| l.starts_with('|')) {
                    Some(row) if output.status.success() => println!("{row}"),
                    _ => println!(
                        "| {pack} | {size} | failed: {} |",
                        String::from_utf8_lossy(&output.stderr).trim()
                    ),
                }
            }
        }
    }
    Ok(())
}

/// Builds one pack, runs it and prints its row.
fn measure_one(
    pack: &str,
    size: usize,
    threads: usize,
    steps: u64,
    tile: Option<&std::path::Path>,
) -> Result<(), DemError> {
    let parallel = threads > 1;
    match pack {
        "pile" => {
            let b = pile_builder(size, tile)?;
            time(pack, b.parallel(parallel), threads, steps)
        }
        "voronoi" => time(
            pack,
            voronoi_builder(size)?.parallel(parallel),
            threads,
            steps,
        ),
        "lattice" => time(
            pack,
            lattice_builder(size)?.parallel(parallel),
            threads,
            steps,
        ),
        "honeycomb" => time(
            pack,
            honeycomb_builder(size)?.parallel(parallel),
            threads,
            steps,
        ),
        other => Err(std::io::Error::other(format!("unknown pack {other}")).into()),
    }
}

/// Runs `builder` at 0.8 times its estimate and prints the row of the table.
fn time<C: ContactLaw + Clone, B: dem_core::cohesion::CohesionModel + Clone>(
    pack: &str,
    builder: dem_core::SimulationBuilder<C, B>,
    threads: usize,
    steps: u64,
) -> Result<(), DemError> {
    let dt = 0.8 * builder.stable_dt()?.dt;
    let mut sim = builder.dt(dt).build()?;
    sim.run(WARM_UP, &mut ())?;
    let started = Instant::now();
    sim.run(steps, &mut ())?;
    let seconds = started.elapsed().as_secs_f64();
    let n = sim.particle_count();
    let particle_steps = n as f64 * steps as f64;
    let rss = peak_rss_bytes();
    println!(
        "| {pack} | {n} | {:.2} | {:.2} | {:.2} | {threads} | {:.2} | {:.0} | {} | {} |",
        sim.contact_count() as f64 / n as f64,
        sim.bond_count() as f64 / n as f64,
        sim.candidate_pair_count() as f64 / n as f64,
        particle_steps / seconds * 1e-6,
        seconds / particle_steps * 1e9,
        rss.map_or("n/a".into(), |b| format!("{:.0}", b as f64 / 1e6)),
        rss.map_or("n/a".into(), |b| format!("{:.0}", b as f64 / n as f64)),
    );
    Ok(())
}

/// The peak resident memory of this process (VmHWM), where the system reports it.
fn peak_rss_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

type PileLaw = Composite<FengOwen, CoulombSpring>;

fn pile_law() -> Result<PileLaw, DemError> {
    Ok(Composite::new(
        FengOwen::new(3.5e13, 1e5)?,
        CoulombSpring::new(3e8, 0.5)?,
    ))
}

/// The pile of `size` particles: settled for the size up to [`TILE`], else copies of the
/// settled tile side by side (rounded to whole copies) in one box.
fn pile_builder(
    size: usize,
    tile: Option<&std::path::Path>,
) -> Result<dem_core::SimulationBuilder<PileLaw>, DemError> {
    let law = pile_law()?;
    if size <= TILE {
        let settled = pile::settle(law, size)?;
        return pile::builder(law, &settled);
    }
    let path = tile.ok_or_else(|| std::io::Error::other("no pile tile"))?;
    let text = std::fs::read_to_string(path)?;
    let poses: Vec<Pose> = text
        .lines()
        .map(|l| {
            let v: Vec<f64> = l.split(' ').filter_map(|x| x.parse().ok()).collect();
            Pose::new(DVec2::new(v[0], v[1]), v[2])
        })
        .collect();
    let shapes = pile::pour(TILE);
    let copies = size.div_ceil(TILE);
    let mut particles = Vec::with_capacity(copies * TILE);
    for c in 0..copies {
        let shift = DVec2::new(pile::WIDTH * c as f64, 0.0);
        for (p, pose) in shapes.iter().zip(&poses) {
            particles.push(Particle {
                pose: Pose::new(pose.position + shift, pose.angle),
                velocity: DVec2::ZERO,
                angular_velocity: 0.0,
                ..p.clone()
            });
        }
    }
    let right = pile::WIDTH * (copies as f64 - 0.5);
    Ok(Simulation::builder(law)
        .particles(particles)
        .gravity(DVec2::new(0.0, -pile::GRAVITY))
        .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y)?)
        .wall(Wall::half_plane(
            DVec2::new(-0.5 * pile::WIDTH, 0.0),
            DVec2::X,
        )?)
        .wall(Wall::half_plane(DVec2::new(right, 0.0), -DVec2::X)?))
}

/// The Voronoi lattice of about `size` cells of 1 cm in a square.
fn voronoi_specimen(size: usize) -> Result<Specimen, DemError> {
    let side = 0.01 * (size as f64).sqrt();
    let outline = Outline::rectangle(DVec2::ZERO, DVec2::splat(side))?;
    Ok(RandomLattice::new(0.01, 1.0, 2024)?.build(&outline)?)
}

type LatticeLaw = Composite<TillemansHerrmann, ViscousCoulomb>;

fn lattice_law() -> Result<LatticeLaw, DemError> {
    Ok(Composite::new(
        TillemansHerrmann::new(1e9, 1e5)?,
        ViscousCoulomb::new(0.0, 0.0)?,
    ))
}

/// The lattice pressed together by 0.1 % and held by four walls.
fn voronoi_builder(size: usize) -> Result<dem_core::SimulationBuilder<LatticeLaw>, DemError> {
    let specimen = voronoi_specimen(size)?;
    let box_ = specimen.outline().aabb();
    let (middle, squeeze) = (0.5 * (box_.min + box_.max), 1.0 - 1e-3);
    let inward = |x: DVec2| middle + squeeze * (x - middle);
    let particles = specimen.cells().iter().map(|c| {
        Particle::new(
            c.polygon.clone(),
            Pose::from_position(inward(c.centroid)),
            5000.0,
        )
    });
    let (lo, hi) = (inward(box_.min), inward(box_.max));
    Ok(Simulation::builder(lattice_law()?)
        .particles(particles)
        .wall(Wall::half_plane(lo, DVec2::Y)?)
        .wall(Wall::half_plane(lo, DVec2::X)?)
        .wall(Wall::half_plane(hi, -DVec2::Y)?)
        .wall(Wall::half_plane(hi, -DVec2::X)?))
}

/// The lattice glued by the L-shape's brittle beams, at rest.
fn lattice_builder(
    size: usize,
) -> Result<dem_core::SimulationBuilder<LatticeLaw, BrittleBeam>, DemError> {
    let specimen = voronoi_specimen(size)?;
    let model = BrittleBeam::new(BrittleBeamParameters::l_shape());
    let bonds = bonds_from_adjacency(&model, &specimen, 1.0)?;
    let particles = specimen
        .cells()
        .iter()
        .map(|c| Particle::new(c.polygon.clone(), c.pose(), 5000.0));
    Ok(Simulation::builder(lattice_law()?)
        .particles(particles)
        .cohesion(model, bonds))
}

/// The honeycomb pack (`examples/common/honeycomb.rs`), `√size` × `√size`, in a box.
fn honeycomb_builder(size: usize) -> Result<dem_core::SimulationBuilder<PileLaw>, DemError> {
    let side = (size as f64).sqrt().round() as usize;
    let r = honeycomb::RADIUS;
    let height = honeycomb::spacing().1 * (side as f64 + 0.5);
    Ok(Simulation::builder(pile_law()?)
        .particles(honeycomb::hexagons(side)?)
        .wall(Wall::half_plane(DVec2::new(0.0, -0.001 * r), DVec2::Y)?)
        .wall(Wall::half_plane(DVec2::new(-0.25 * r, 0.0), DVec2::X)?)
        .wall(Wall::half_plane(
            DVec2::new(honeycomb::box_width(side), 0.0),
            -DVec2::X,
        )?)
        .wall(Wall::half_plane(DVec2::new(0.0, height), -DVec2::Y)?))
}
