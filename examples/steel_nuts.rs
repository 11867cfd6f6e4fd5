//! Uniaxial compression of the model material of Section 6.1.2 (Figs. 22 and 23): 217
//! loose hexagonal steel nuts lying on a steel plate, compressed between a fixed and a
//! moving platen until shear bands form.
//!
//! ```text
//! cargo run --release --example steel_nuts [-- options]
//!   --time T    simulated time in s (default 41.2, the paper's last picture)
//!   --speed V   speed of the moving platen in m/s (default 6.2e-4, the paper's)
//!   --gear      the paper's Gear predictor–corrector (`GearPc5Damped`) instead of
//!               velocity Verlet
//!   --out DIR   output folder (default out/steel_nuts)
//! ```
//!
//! Specimen: `steel_nut_specimen`, fifteen columns of flat-top M8 nuts (13 mm across
//! flats) alternately 14 and 15 high, 17.3 cm × 19.5 cm, approximated as solid
//! sharp-edged hexagons 6.5 mm thick (an M8 nut's height). Data of the paper in SI:
//! ρ = 3.3 g/cm³ = 3300 kg/m³; contact eq. 7 with E_n = 1.0e2 N/cm⁴ = 1e10 N/m⁴, eq. 9 with
//! E_t = 2.9e2 N/cm² = 2.9e6 Pa and μ_t = 0.29; friction with the background plate
//! (eq. 10) with E_b = 8.4e2 N/cm³ = 8.4e8 N/m³ and μ_b = 0.26 under the nuts' own weight;
//! Δt = 1e-5 s. To break the symmetry, the normal contact stiffness of the particle next to
//! the centre of the upper row (the specimen's `"softened"` group) is 10 % lower. That
//! is a contact law of our own, [`SofterNut`], written as a `ContactLaw` impl. No damping:
//! the paper gives none, and the plate's friction takes the energy.
//!
//! The platens are walls: the lower one fixed, the upper one moving down at
//! v̂₂ = 6.2e-4 m/s (ramped up over 0.1 s), with the same contact law as the nuts. The
//! sides are free.
//!
//! It writes `load_displacement.csv` (time, platen displacement, nominal strain, the force
//! on each platen, kinetic energy) and `load_displacement.svg`, and pictures of the nuts
//! shaded by their vertical velocity (black: moving with the platen, white: at rest), as
//! the grey scale of Fig. 23: `velocity_0.svg` (start), `velocity_22.4.svg`,
//! `velocity_41.2.svg` (the paper's two instants), and `velocity_end.svg` if the run ends
//! at another time.

mod common;

use common::cli::{self, Args, group};
use dem_core::contact::{ContactInput, ContactPair, ContactResponse, InvalidValue};
use dem_core::integrate::GearPc5Damped;
use dem_core::mesh::steel_nut_specimen;
use dem_core::prelude::*;
use dem_plot::{Colour, ColourMap, Field, Fill, LineChart, Series, SpecimenPlot};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

struct Options {
    time: f64,
    speed: f64,
    gear: bool,
    out: PathBuf,
}

fn options() -> Result<Options, String> {
    let mut o = Options {
        time: 41.2,
        speed: 6.2e-4,
        gear: false,
        out: PathBuf::from("out/steel_nuts"),
    };
    let mut args = Args::new();
    while let Some(flag) = args.flag() {
        match flag.as_str() {
            "--time" => o.time = args.positive(&flag)?,
            "--speed" => o.speed = args.positive(&flag)?,
            "--gear" => o.gear = true,
            "--out" => o.out = PathBuf::from(args.value(&flag)?),
            other => {
                return Err(cli::unknown(
                    other,
                    "usage: steel_nuts [--time T] [--speed V] [--gear] [--out DIR]",
                ));
            }
        }
    }
    Ok(o)
}

/// Thickness of a nut (m): an M8 nut is 6.5 mm high.
const THICKNESS: f64 = 6.5e-3;
const DT: f64 = 1e-5;
/// 217 particles are too few to pay for threads: one step takes 110 µs on one thread and
/// 175 µs on two (measured on the CI machine). The result is the same bits either way.
const PARALLEL: bool = false;
/// Time over which the platen's speed ramps up (s).
const RAMP_TIME: f64 = 0.1;
/// The instants of Fig. 23 (s).
const PICTURES: [f64; 2] = [22.4, 41.2];
// Walls, in the order they are added.
const LOWER: usize = 0;
const UPPER: usize = 1;

type Nuts = Composite<FengOwen, CoulombSpring>;

/// Eq. 7 + eq. 9, with a 10 % softer normal stiffness on every contact of one particle:
/// how the paper breaks the symmetry of the nut specimen. A contact law of one's own is a
/// `ContactLaw` impl; this one picks one of two composite laws by the pair.
struct SofterNut {
    law: Nuts,
    softer: Nuts,
    particle: u32,
}

impl SofterNut {
    fn new(particle: u32) -> Result<Self, InvalidValue> {
        let tangential = CoulombSpring::new(2.9e6, 0.29)?;
        Ok(Self {
            law: Composite::new(FengOwen::new(1e10, 0.0)?, tangential),
            softer: Composite::new(FengOwen::new(0.9e10, 0.0)?, tangential),
            particle,
        })
    }
}

impl ContactLaw for SofterNut {
    type State = <Nuts as ContactLaw>::State;

    fn force(&self, c: &ContactInput<'_>, state: &mut Self::State) -> ContactResponse {
        let softened = match c.pair {
            ContactPair::Particles(i, j) => i == self.particle || j == self.particle,
            ContactPair::Wall { particle, .. } => particle == self.particle,
        };
        if softened {
            self.softer.force(c, state)
        } else {
            self.law.force(c, state)
        }
    }

    fn validate(&self) -> Result<(), InvalidValue> {
        self.law.validate()?;
        self.softer.validate()
    }
}

type Sim<I> = Simulation<SofterNut, NoCohesion, I>;

fn main() {
    cli::main_with("steel_nuts", options, run);
}

fn run(o: &Options) -> Result<(), DemError> {
    if o.gear {
        simulate(o, GearPc5Damped)
    } else {
        simulate(o, VelocityVerlet)
    }
}

/// The test with `integrator`.
fn simulate<I: Integrator>(o: &Options, integrator: I) -> Result<(), DemError> {
    std::fs::create_dir_all(&o.out)?;
    let started = Instant::now();
    let specimen = steel_nut_specimen()?;
    let softened = group(&specimen, "softened")?;
    let law = SofterNut::new(softened[0])?;
    let height = specimen.outline().aabb().max.y;
    let width = specimen.outline().aabb().max.x;
    let particles = specimen
        .cells()
        .iter()
        .map(|c| Particle::new(c.polygon.clone(), c.pose(), 3300.0).with_thickness(THICKNESS));
    let plate = BackgroundPlate {
        friction: PlateFriction::new(8.4e8, 0.26)?,
        pressure: PlatePressure::Weight { gravity: 9.81 },
    };
    let mut sim: Sim<I> = Simulation::builder(law)
        .particles(particles)
        .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y)?)
        .moving_wall(
            Wall::half_plane(DVec2::new(0.0, height), -DVec2::Y)?,
            WallMotion::Velocity(DVec2::ZERO),
        )
        .background_plate(plate)
        .parallel(PARALLEL)
        .integrator(integrator)
        .dt(DT)
        .build()?;
    println!(
        "steel_nuts: {} nuts ({:.1} cm × {:.1} cm) on a plate, platen speed {:e} m/s, Δt = {DT:e} s \
         (estimate: {}), {:.1} s to go",
        sim.particle_count(),
        width * 1e2,
        height * 1e2,
        o.speed,
        sim.stable_dt(),
        o.time
    );
    let view = View {
        max: DVec2::new(width, height),
        speed: o.speed,
    };
    view.draw(&sim, &o.out.join("velocity_0.svg"))?;
    let mut csv = String::from(
        "time_s,displacement_m,nominal_strain,upper_platen_N,lower_platen_N,kinetic_J\n",
    );
    let mut curve: Vec<(f64, f64)> = Vec::new();
    let mut pictures = PICTURES
        .iter()
        .filter(|&&t| t <= o.time + 0.5 * DT)
        .peekable();
    let mut next_report = 0.0;
    let steps = (o.time / DT).round() as u64;
    for step in 1..=steps {
        if sim.time() <= RAMP_TIME + DT {
            let v = o.speed * (sim.time() / RAMP_TIME).min(1.0);
            sim.set_wall_motion(UPPER, WallMotion::Velocity(DVec2::new(0.0, -v)))?;
        }
        sim.step()?;
        if step % 1000 == 0 || step == steps {
            let u = -sim.wall_displacement(UPPER).y;
            let upper = sim.wall_force(UPPER).y;
            let lower = -sim.wall_force(LOWER).y;
            let _ = writeln!(
                csv,
                "{:.3},{:.9e},{:.9e},{:.9e},{:.9e},{:.6e}",
                sim.time(),
                u,
                u / height,
                upper,
                lower,
                sim.energy().kinetic
            );
            curve.push((u * 1e3, upper));
            if sim.time() >= next_report {
                println!(
                    "t = {:5.1} s  u = {:6.2} mm  upper platen {:8.4} N  lower {:8.4} N  ({:.0} s)",
                    sim.time(),
                    u * 1e3,
                    upper,
                    lower,
                    started.elapsed().as_secs_f64()
                );
                next_report += 2.0;
            }
        }
        if let Some(&&t) = pictures.peek()
            && sim.time() >= t - 0.5 * DT
        {
            view.draw(&sim, &o.out.join(format!("velocity_{t}.svg")))?;
            pictures.next();
        }
    }
    if !PICTURES.iter().any(|t| (t - o.time).abs() < 0.5 * DT) {
        view.draw(&sim, &o.out.join("velocity_end.svg"))?;
    }
    std::fs::write(o.out.join("load_displacement.csv"), &csv)?;
    dem_plot::write_line_chart(
        o.out.join("load_displacement.svg"),
        &LineChart::new(
            "Steel nuts: force on the moving platen against its displacement",
            "platen displacement (mm)",
            "force (N)",
        )
        .series(Series::new("moving platen", curve).colour(Colour::rgb(0xc0, 0x39, 0x2b))),
    )?;
    println!(
        "{} steps in {:.0} s; output in {}",
        sim.step_count(),
        started.elapsed().as_secs_f64(),
        o.out.display()
    );
    Ok(())
}

/// The pictures: the specimen's box from the origin to `max`, velocities scaled by the
/// platen's `speed`.
struct View {
    max: DVec2,
    speed: f64,
}

impl View {
    /// The nuts shaded by their downward velocity: black at the platen's speed, white at
    /// rest (clamped to that range), with the platens as lines.
    fn draw<I: Integrator>(&self, sim: &Sim<I>, path: &Path) -> Result<(), DemError> {
        let down: Vec<f64> = (0..sim.particle_count())
            .map(|i| -sim.velocity(i).y)
            .collect();
        let field = Field::new(down, "downward velocity (m/s)")
            .map(ColourMap::Greys)
            .range_fixed(0.0, self.speed);
        let upper = self.max.y + sim.wall_displacement(UPPER).y;
        let platen = Colour::rgb(0x1b, 0x4f, 0x72);
        let platens = [
            [DVec2::new(-0.02, 0.0), DVec2::new(self.max.x + 0.02, 0.0)],
            [
                DVec2::new(-0.02, upper),
                DVec2::new(self.max.x + 0.02, upper),
            ],
        ]
        .map(|ends| dem_plot::Segment::new(ends, platen, 3));
        let title = format!(
            "t = {:.1} s: vertical velocity (black = platen speed)",
            sim.time()
        );
        let plot = SpecimenPlot::new(title, dem_plot::polygons(sim))
            .fill(Fill::Field(field))
            .outlines(Colour::rgb(0x33, 0x33, 0x33))
            .segments(platens)
            .view(DVec2::new(-0.03, -0.01), self.max + DVec2::new(0.03, 0.01))
            .width(560);
        Ok(dem_plot::write_specimen(path, &plot)?)
    }
}
