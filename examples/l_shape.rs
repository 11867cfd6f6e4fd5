//! The L-shape test of Section 6.2.1 (Figs. 24 and 25): a Voronoi lattice glued by brittle
//! Timoshenko beams (Section 4.1), cut to the L-shaped panel of Winkler et al. (2001),
//! held at the foot of its leg and pulled up at the end of its arm until it cracks from
//! the re-entrant corner.
//!
//! ```text
//! cargo run --release --example l_shape [-- options]
//!   --spacing S        lattice spacing in m (default 0.01: ~1900 particles)
//!   --speed V          speed of the loaded edge in m/s (default 0.1)
//!   --displacement D   stop at this displacement of the loaded edge in m (default 0.02),
//!                      or earlier when the panel is cut through
//!   --seed N           lattice seed (default 2001)
//!   --dt T             time step in s (default 1e-6, the paper's)
//!   --gear             the paper's integrator, Gear's predictor–corrector (`GearPc5Damped`),
//!                      instead of velocity Verlet
//!   --unchecked-dt     build past the step check (Gear's estimate is just below the
//!                      paper's Δt; the run guard stays on)
//!   --out DIR          output folder (default out/l_shape)
//!   --beam-damping B   a dashpot in every beam along its chord, stiffness-proportional:
//!                      c = B·EA/L, B in s (default 0: no damping); 2e-6 s runs at
//!                      Δt = 1e-6 s (ζ = 0.74 for the beams' axial mode; the damped
//!                      Verlet limit ω·Δt ≤ 2(√(1+ζ²) − ζ) allows B up to about 3e-6 s)
//!   --loaded-edge E    `clamped` (default): the loaded particles move straight up with
//!                      x and rotation held; `free`: only their vertical speed is
//!                      prescribed (x and rotation free, so the arm's end can turn)
//!   --support S        `clamped` (default): the foot's particles are fixed; `slide`:
//!                      only their vertical motion is held (x and rotation free)
//!   --hold-after-break T  stop the loaded edge when the first beam breaks and run T s
//!                      more with it held (the crack at a fixed displacement)
//!   --section          also write `section.csv`: the forces across a cut through the
//!                      leg along the crack, split into beams and contacts, and the
//!                      contacts between particles whose beam has broken
//! ```
//!
//! Geometry: the 50 cm × 50 cm square with its lower-right 25 cm × 25 cm quadrant removed,
//! unit thickness. The particles touching the bottom edge (the foot of the leg) are fixed;
//! those touching the right edge (the end of the arm) move upwards together — "a uniform
//! displacement of the boundary particles at the right edge" — at a speed that ramps up
//! over 2 ms and then stays constant. Data of the paper in SI: contacts by eq. 5 + eq. 8
//! with the data of Section 5.5 (E_n = 1e9 Pa, γ_n = 1e5 1/s, μ_t = γ_t = 0,
//! ρ = 5000 kg/m³, Δt = 1e-6 s); beams E = 1000 kN/cm² = 1e10 Pa (G = E/2.4, ν = 0.2,
//! which the paper does not give), ε_max = 0.03, φ_max = 3° (eq. 13); velocity Verlet, or
//! with `--gear` Gear's predictor–corrector in the form that is stable with this damping
//! (`GearPc5Damped`, see the dem-integrate docs).
//!
//! It writes `load_displacement.csv` (time, displacement of the loaded edge, the vertical
//! force on it per metre of thickness, broken beams, kinetic energy),
//! `load_displacement.svg` (Fig. 24b), `cracks.csv` (every broken beam: when, where), and
//! the crack pattern at four stages (Fig. 25): `cracks_1.svg` just after the first beams
//! break, `cracks_2.svg` and `cracks_3.svg` a third and two thirds of the way (in
//! displacement) from there to the end, `cracks_4.svg` at the end. The run prints its progress with the elapsed time.
//!
//! With `--section`, `section.csv` (every 50 steps) gives the vertical force that the part
//! above the cut (the straight line from the re-entrant corner (25, 25) cm to (0, 30) cm on
//! the left edge, close to the crack of the default run, and the whole arm) receives from
//! the part below, as the load it carries: by intact beams and by contacts across the cut
//! (their sum is the load less the upper part's inertia), with their counts, and the
//! contacts between particles whose beam has broken, with the force they carry.

mod common;

use common::cli::{self, Args, group};
use common::svg;
use dem_core::bonds_from_adjacency;
use dem_core::cohesion::{
    BondGeometry, BondKinematics, BondResponse, BondStatus, BondStiffness, BrittleBeam,
    BrittleBeamParameters, CohesionError,
};
use dem_core::contact::ContactPair;
use dem_core::integrate::GearPc5Damped;
use dem_core::mesh::{Outline, Quadrant, RandomLattice, SharedEdge};
use dem_core::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

struct Options {
    spacing: f64,
    speed: f64,
    displacement: f64,
    seed: u64,
    dt: f64,
    gear: bool,
    unchecked_dt: bool,
    out: PathBuf,
    beam_damping: f64,
    free_loaded_edge: bool,
    sliding_support: bool,
    section: bool,
    hold_after_break: Option<f64>,
}

fn options() -> Result<Options, String> {
    let mut o = Options {
        spacing: 0.01,
        speed: 0.1,
        displacement: 0.02,
        seed: 2001,
        dt: 1e-6,
        gear: false,
        unchecked_dt: false,
        out: PathBuf::from("out/l_shape"),
        beam_damping: 0.0,
        free_loaded_edge: false,
        sliding_support: false,
        section: false,
        hold_after_break: None,
    };
    let mut args = Args::new();
    while let Some(flag) = args.flag() {
        match flag.as_str() {
            "--spacing" => o.spacing = args.positive(&flag)?,
            "--speed" => o.speed = args.positive(&flag)?,
            "--displacement" => o.displacement = args.positive(&flag)?,
            "--dt" => o.dt = args.positive(&flag)?,
            "--seed" => o.seed = args.parse(&flag)?,
            "--gear" => o.gear = true,
            "--unchecked-dt" => o.unchecked_dt = true,
            "--out" => o.out = PathBuf::from(args.value(&flag)?),
            "--beam-damping" => o.beam_damping = args.positive(&flag)?,
            "--loaded-edge" => {
                o.free_loaded_edge = match args.value(&flag)?.as_str() {
                    "clamped" => false,
                    "free" => true,
                    v => return Err(format!("--loaded-edge is clamped or free, got {v}")),
                }
            }
            "--support" => {
                o.sliding_support = match args.value(&flag)?.as_str() {
                    "clamped" => false,
                    "slide" => true,
                    v => return Err(format!("--support is clamped or slide, got {v}")),
                }
            }
            "--section" => o.section = true,
            "--hold-after-break" => o.hold_after_break = Some(args.positive(&flag)?),
            other => {
                return Err(cli::unknown(
                    other,
                    "usage: l_shape [--spacing S] [--speed V] [--displacement D] [--seed N] \
                     [--dt T] [--gear] [--unchecked-dt] [--out DIR] [--beam-damping B] \
                     [--loaded-edge clamped|free] [--support clamped|slide] [--section] \
                     [--hold-after-break T]",
                ));
            }
        }
    }
    if o.spacing > 0.05 {
        return Err(format!(
            "--spacing must be at most 0.05 m (a fifth of the arm), got {}",
            o.spacing
        ));
    }
    Ok(o)
}

/// Side of the outer square and the corner of the removed quadrant (m).
const SIZE: f64 = 0.5;
const CORNER: f64 = 0.25;
/// Time over which the loaded edge's speed ramps up (s).
const RAMP_TIME: f64 = 2e-3;

type Law = Composite<TillemansHerrmann, ViscousCoulomb>;
type Sim<M, I> = Simulation<Law, M, I>;

/// The brittle beam with a dashpot along its chord: force on j −c·(v_j − v_i)·e e, with
/// c = β·EA/L of the beam (stiffness-proportional damping of its axial mode), until the
/// beam breaks. A rigid rotation of the pair moves the centres across the chord, so it is
/// not damped.
struct DampedBeam {
    beam: BrittleBeam,
    /// β (s).
    beta: f64,
    /// Young's modulus of the beams (Pa).
    young: f64,
}

impl CohesionModel for DampedBeam {
    /// The beam and its dashpot constant c (N·s/m).
    type Bond = (<BrittleBeam as CohesionModel>::Bond, f64);

    fn bond(&self, g: &BondGeometry) -> Result<Self::Bond, CohesionError> {
        let length = (g.centres[1] - g.centres[0]).length();
        let area = (g.edge[1] - g.edge[0]).length() * g.thickness;
        Ok((self.beam.bond(g)?, self.beta * self.young * area / length))
    }

    fn bond_force(&self, bond: &mut Self::Bond, k: &BondKinematics) -> BondResponse {
        let mut r = self.beam.bond_force(&mut bond.0, k);
        if r.status != BondStatus::Broken {
            let e = (k.position[1] - k.position[0]).normalize_or_zero();
            let vn = (k.velocity[1] - k.velocity[0]).dot(e);
            r.force_on_j -= bond.1 * vn * e;
            r.dissipation_power += bond.1 * vn * vn;
        }
        r
    }

    fn contact_while_bonded(&self) -> bool {
        self.beam.contact_while_bonded()
    }

    fn tangent_stiffness(&self, bond: &Self::Bond, k: &BondKinematics) -> BondStiffness {
        self.beam.tangent_stiffness(&bond.0, k)
    }
}

/// One row of the load–displacement record.
#[derive(Clone, Copy)]
struct Record {
    time: f64,
    displacement: f64,
    load: f64,
    broken: u64,
    kinetic: f64,
}

/// The particles' poses at one moment, with the number of beams broken by then.
struct Frame {
    time: f64,
    displacement: f64,
    poses: Vec<Pose>,
    cracks: usize,
}

/// A broken beam: when, at what displacement, which pair.
struct Crack {
    time: f64,
    displacement: f64,
    pair: [u32; 2],
}

fn main() {
    cli::main_with("l_shape", options, run);
}

fn run(o: &Options) -> Result<(), DemError> {
    let beam = BrittleBeam::new(BrittleBeamParameters::l_shape());
    if o.beam_damping > 0.0 {
        let model = DampedBeam {
            beam,
            beta: o.beam_damping,
            young: BrittleBeamParameters::l_shape()
                .elasticity()
                .youngs_modulus(),
        };
        if o.gear {
            simulate(o, GearPc5Damped, model)
        } else {
            simulate(o, VelocityVerlet, model)
        }
    } else if o.gear {
        simulate(o, GearPc5Damped, beam)
    } else {
        simulate(o, VelocityVerlet, beam)
    }
}

/// The test with `integrator` and the beams of `model`.
fn simulate<I: Integrator, M: CohesionModel>(
    o: &Options,
    integrator: I,
    model: M,
) -> Result<(), DemError> {
    std::fs::create_dir_all(&o.out)?;
    let started = Instant::now();
    let outline = Outline::l_shape(
        DVec2::ZERO,
        DVec2::splat(SIZE),
        DVec2::splat(CORNER),
        Quadrant::LowerRight,
    )?;
    let specimen = RandomLattice::new(o.spacing, 1.0, o.seed)?.build(&outline)?;
    let bonds = bonds_from_adjacency(&model, &specimen, 1.0)?;
    let (fixed, loaded) = (group(&specimen, "bottom")?, group(&specimen, "right")?);
    let law: Law = Composite::new(
        TillemansHerrmann::new(1e9, 1e5)?,
        ViscousCoulomb::new(0.0, 0.0)?,
    );
    let particles = specimen
        .cells()
        .iter()
        .map(|c| Particle::new(c.polygon.clone(), c.pose(), 5000.0));
    let builder = Simulation::builder(law)
        .particles(particles)
        .motion(&fixed, support(o.sliding_support))
        .motion(&loaded, lift(0.0, o.free_loaded_edge))
        .cohesion(model, bonds)
        .integrator(integrator)
        .dt(o.dt);
    let mut sim: Sim<M, I> = if o.unchecked_dt {
        builder.unchecked_dt().build()?
    } else {
        builder.build()?
    };
    println!(
        "l_shape: {} Voronoi particles, {} beams, {} fixed, {} loaded, edge speed {} m/s, \
         Δt = {:e} s; estimate: {}",
        sim.particle_count(),
        sim.bond_count(),
        fixed.len(),
        loaded.len(),
        o.speed,
        o.dt,
        sim.stable_dt(),
    );
    let mut kind = vec![Kind::Free; sim.particle_count()];
    for &i in &fixed {
        kind[i as usize] = Kind::Fixed;
    }
    for &i in &loaded {
        kind[i as usize] = Kind::Loaded;
    }
    let drawing = Drawing {
        edges: specimen.adjacency(),
        centroids: specimen.cells().iter().map(|c| c.centroid).collect(),
        kind,
    };
    let y0: Vec<f64> = loaded.iter().map(|&i| sim.position(i as usize).y).collect();
    let displacement = |sim: &Sim<M, I>| {
        loaded
            .iter()
            .zip(&y0)
            .map(|(&i, y)| sim.position(i as usize).y - y)
            .sum::<f64>()
            / loaded.len() as f64
    };
    // The force the loaded particles exert on the specimen: minus the force on them.
    let load = |sim: &Sim<M, I>| -loaded.iter().map(|&i| sim.force(i as usize).y).sum::<f64>();

    // The cut of `--section`: a particle is above it when its centre lies above the line
    // from the re-entrant corner (25, 25) cm to (0, 30) cm.
    let above: Vec<bool> = specimen
        .cells()
        .iter()
        .map(|c| c.centroid.y > CORNER + 0.05 * (CORNER - c.centroid.x) / CORNER)
        .collect();
    let mut broken_pairs = std::collections::HashSet::new();
    let mut section = String::from(
        "time_s,displacement_m,load_N_per_m,cut_beams,cut_beam_load_N_per_m,cut_contacts,\
         cut_contact_load_N_per_m,crack_contacts,crack_contact_force_N_per_m\n",
    );
    let mut records: Vec<Record> = Vec::new();
    let mut cracks: Vec<Crack> = Vec::new();
    let mut csv = String::from("time_s,displacement_m,load_N_per_m,broken_beams,kinetic_J\n");
    let mut peak = Record {
        time: 0.0,
        displacement: 0.0,
        load: 0.0,
        broken: 0,
        kinetic: 0.0,
    };
    let mut onset = peak;
    let mut frames: Vec<Frame> = Vec::new();
    let mut next_frame = 0.0;
    let mut next_report = 0.0;
    let mut step = 0u64;
    // With `--hold-after-break`: when the edge was stopped.
    let mut held_at: Option<f64> = None;
    loop {
        if sim.time() <= RAMP_TIME + o.dt {
            let v = o.speed * (sim.time() / RAMP_TIME).min(1.0);
            sim.set_motion(&loaded, lift(v, o.free_loaded_edge))?;
        }
        sim.step()?;
        step += 1;
        let u = displacement(&sim);
        for e in sim.bond_events() {
            if e.status == BondStatus::Broken {
                broken_pairs.insert(sorted(e.pair));
                cracks.push(Crack {
                    time: sim.time(),
                    displacement: u,
                    pair: e.pair,
                });
            }
        }
        // Stop at the displacement asked for, or when the panel is cut through: the load
        // averaged over the last 0.25 mm (the broken lattice rings) is below 5 % of the
        // peak.
        let window = records
            .iter()
            .rev()
            .take_while(|r| r.displacement > u - 2.5e-4)
            .map(|r| r.load);
        let (sum, count) = window.fold((0.0, 0usize), |(s, n), f| (s + f, n + 1));
        let cut_through =
            sim.broken_bond_count() > 0 && count > 10 && sum / (count as f64) < 0.05 * peak.load;
        if let (Some(hold), None) = (o.hold_after_break, held_at)
            && !cracks.is_empty()
        {
            sim.set_motion(&loaded, lift(0.0, o.free_loaded_edge))?;
            held_at = Some(sim.time());
            println!(
                "first beam broken at u = {:.4} mm: the edge stops for {} ms",
                u * 1e3,
                hold * 1e3
            );
        }
        let held_out = matches!((o.hold_after_break, held_at),
            (Some(hold), Some(t)) if sim.time() >= t + hold);
        let done = u >= o.displacement || cut_through || held_out;
        if step.is_multiple_of(50) || done {
            let r = Record {
                time: sim.time(),
                displacement: u,
                load: load(&sim),
                broken: sim.broken_bond_count(),
                kinetic: sim.energy().kinetic,
            };
            let _ = writeln!(
                csv,
                "{:.7},{:.9e},{:.9e},{},{:.6e}",
                r.time, r.displacement, r.load, r.broken, r.kinetic
            );
            if r.load > peak.load {
                peak = r;
            }
            if r.broken == 0 {
                onset = r;
            }
            if u >= next_frame || done {
                frames.push(Frame {
                    time: sim.time(),
                    displacement: u,
                    poses: (0..sim.particle_count()).map(|i| sim.pose(i)).collect(),
                    cracks: cracks.len(),
                });
                next_frame += 1e-4;
            }
            if o.section {
                let _ = writeln!(
                    section,
                    "{:.7},{:.9e},{:.9e},{}",
                    r.time,
                    r.displacement,
                    r.load,
                    cut_forces(&sim, &above, &broken_pairs)
                );
            }
            records.push(r);
            if u >= next_report || done {
                println!(
                    "u = {:6.3} mm  F = {:10.4e} N/m  broken beams {:5}  kinetic {:9.3e} J  ({:.0} s)",
                    u * 1e3,
                    r.load,
                    r.broken,
                    r.kinetic,
                    started.elapsed().as_secs_f64()
                );
                next_report += 2.5e-4;
            }
        }
        if done {
            break;
        }
    }
    // The crack pattern at four stages: the first beams broken, then a third and two
    // thirds of the way (in displacement) from there to the end, and the end.
    let u_end = records.last().map_or(0.0, |r| r.displacement);
    let u_first = cracks.first().map_or(u_end, |c| c.displacement);
    for k in 0..4 {
        let u = u_first + (u_end - u_first) * k as f64 / 3.0;
        let frame = frames
            .iter()
            .find(|f| f.displacement >= u && (k > 0 || f.cracks > 0))
            .unwrap_or(&frames[frames.len() - 1]);
        let frame = if k == 3 {
            &frames[frames.len() - 1]
        } else {
            frame
        };
        drawing.draw(
            &sim,
            frame,
            &cracks[..frame.cracks],
            &o.out.join(format!("cracks_{}.svg", k + 1)),
            &format!("stage {}", k + 1),
        )?;
    }
    std::fs::write(o.out.join("load_displacement.csv"), &csv)?;
    if o.section {
        std::fs::write(o.out.join("section.csv"), &section)?;
    }
    let mut crack_csv = String::from("time_s,displacement_m,i,j,x_m,y_m\n");
    for c in &cracks {
        let m = drawing
            .reference_edge(c.pair)
            .map_or(DVec2::NAN, |e| e.midpoint());
        let _ = writeln!(
            crack_csv,
            "{:.7},{:.9e},{},{},{:.6},{:.6}",
            c.time, c.displacement, c.pair[0], c.pair[1], m.x, m.y
        );
    }
    std::fs::write(o.out.join("cracks.csv"), crack_csv)?;
    let curve: Vec<(f64, f64)> = records
        .iter()
        .map(|r| (r.displacement * 1e3, r.load * 1e-6))
        .collect();
    std::fs::write(
        o.out.join("load_displacement.svg"),
        svg::line_plot(
            "L-shape test: load on the pulled edge against its displacement",
            "displacement of the loaded edge (mm)",
            "load (MN per m of thickness)",
            &[svg::Series {
                name: "brittle beam lattice",
                points: &curve,
                color: "#c0392b",
            }],
        ),
    )?;
    if cracks.is_empty() {
        println!(
            "no beam broken up to u = {:.3} mm; largest load {:.4e} N/m",
            u_end * 1e3,
            peak.load
        );
    } else {
        println!(
            "first beam broken at u = {:.3} mm under F = {:.4e} N/m; largest load {:.4e} N/m \
             at u = {:.3} mm; {} of {} beams broken at the end",
            onset.displacement * 1e3,
            onset.load,
            peak.load,
            peak.displacement * 1e3,
            sim.broken_bond_count(),
            sim.broken_bond_count() as usize + sim.bond_count()
        );
    }
    println!(
        "{} steps in {:.0} s; output in {}",
        sim.step_count(),
        started.elapsed().as_secs_f64(),
        o.out.display()
    );
    Ok(())
}

fn sorted([i, j]: [u32; 2]) -> [u32; 2] {
    [i.min(j), i.max(j)]
}

/// The columns of `section.csv` after the load: the beams across the cut and the vertical
/// load they carry (minus the vertical force on the particles above the cut from those
/// below), the same for the contacts across the cut, then the contacts between particles
/// whose beam has broken and the sum of their forces' magnitudes.
fn cut_forces<M: CohesionModel, I: Integrator>(
    sim: &Sim<M, I>,
    above: &[bool],
    broken: &std::collections::HashSet<[u32; 2]>,
) -> String {
    // The force on the upper particle of a pair, given the force on j.
    let on_upper = |[_, j]: [u32; 2], f: DVec2| if above[j as usize] { f } else { -f };
    let (mut beams, mut beam_load) = (0usize, 0.0);
    for b in sim.bonds() {
        let [i, j] = b.pair;
        if above[i as usize] != above[j as usize] {
            beams += 1;
            beam_load -= on_upper(b.pair, b.force).y;
        }
    }
    let (mut contacts, mut contact_load) = (0usize, 0.0);
    let (mut crack_contacts, mut crack_force) = (0usize, 0.0);
    for c in sim.contacts() {
        if let ContactPair::Particles(i, j) = c.pair {
            if above[i as usize] != above[j as usize] {
                contacts += 1;
                contact_load -= on_upper([i, j], c.force).y;
            }
            if broken.contains(&sorted([i, j])) {
                crack_contacts += 1;
                crack_force += c.force.length();
            }
        }
    }
    format!(
        "{beams},{beam_load:.6e},{contacts},{contact_load:.6e},{crack_contacts},{crack_force:.6e}"
    )
}

/// The loaded edge's motion: straight up at `v`, no sideways motion, no rotation; with
/// `free`, only the vertical speed.
fn lift(v: f64, free: bool) -> Motion {
    if free {
        Motion::Partial {
            x: None,
            y: Some(v),
            rotation: None,
        }
    } else {
        Motion::Prescribed {
            velocity: DVec2::new(0.0, v),
            angular_velocity: 0.0,
        }
    }
}

/// The foot's particles: fixed, or with `slide` held vertically only.
fn support(slide: bool) -> Motion {
    if slide {
        Motion::Partial {
            x: None,
            y: Some(0.0),
            rotation: None,
        }
    } else {
        Motion::Fixed
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Free,
    Fixed,
    Loaded,
}

/// What the crack pictures need from the specimen.
struct Drawing<'a> {
    /// The shared edges in the reference configuration, sorted by pair.
    edges: &'a [SharedEdge],
    centroids: Vec<DVec2>,
    kind: Vec<Kind>,
}

impl Drawing<'_> {
    fn reference_edge(&self, pair: [u32; 2]) -> Option<&SharedEdge> {
        self.edges
            .binary_search_by_key(&pair, |e| e.pair)
            .ok()
            .map(|k| &self.edges[k])
    }

    /// The particles in their current places, supports dark blue, the loaded edge dark
    /// red, and every broken beam as a black stroke along the edge the two particles
    /// shared, carried with the first particle of the pair.
    fn draw<M: CohesionModel, I: Integrator>(
        &self,
        sim: &Sim<M, I>,
        frame: &Frame,
        cracks: &[Crack],
        path: &Path,
        stage: &str,
    ) -> std::io::Result<()> {
        let polys: Vec<(Vec<DVec2>, &str)> = frame
            .poses
            .iter()
            .enumerate()
            .map(|(i, pose)| {
                let colour = match self.kind[i] {
                    Kind::Free => "#e5e8e8",
                    Kind::Fixed => "#34495e",
                    Kind::Loaded => "#922b21",
                };
                (sim.shape(i).world_vertices(pose).collect(), colour)
            })
            .collect();
        let segments: Vec<([DVec2; 2], &str, f64)> = common::broken_edges(
            self.edges,
            &self.centroids,
            &frame.poses,
            cracks.iter().map(|c| c.pair),
        )
        .into_iter()
        .map(|ends| (ends, "#000000", 1.6))
        .collect();
        let title = format!(
            "{stage}: t = {:.1} ms, {} beams broken",
            frame.time * 1e3,
            cracks.len()
        );
        std::fs::write(
            path,
            svg::particles_and_segments(
                &polys,
                &segments,
                DVec2::splat(-0.02),
                DVec2::splat(SIZE + 0.02),
                480.0,
                &title,
            ),
        )
    }
}
