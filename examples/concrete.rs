//! The concrete microstructure of Section 6.2.3 under uniaxial compression (Figs. 28–30):
//! a Voronoi lattice split into aggregate, matrix and bond phases, every shared edge a
//! softening Mohr–Coulomb interface (Section 4.3) with the phase's stiffness and strength
//! and a ±10 % random strength, compressed between frictionless platens. Several random
//! samples give the average response.
//!
//! ```text
//! cargo run --release --example concrete [-- options]
//!   --samples N    random samples (default 7, as in the paper)
//!   --spacing S    lattice spacing in m (default 0.0025: ~1600 particles)
//!   --speed V      speed of the upper platen in m/s (default 0.1)
//!   --strain E     stop at this nominal strain (default 0.025), or earlier when the
//!                  stress has fallen below 20 % of the peak
//!   --seed N       seed of the first sample (default 1)
//!   --dt T         time step in s (default 4e-7; 1.5e-7 with `--reading modulus`)
//!   --reading R    how the paper's k_n = 2000 kN/cm² is read: `area` (default; per cm of
//!                  interface, 2e12 N/m³) or `modulus` (a modulus of the pair, 2e10 Pa,
//!                  divided by the distance of the two centroids)
//!   --gear         the paper's Gear predictor–corrector (`GearPc5Damped`) instead of
//!                  velocity Verlet
//!   --unchecked-dt build past the step check (to measure where a step fails; the run
//!                  guard stays on)
//!   --out DIR      output folder (default out/concrete)
//! ```
//!
//! Specimen: 10 cm × 10 cm (the cross-section of Vonk's prisms), unit thickness. The
//! aggregates are circles with diameters uniform in 6–16 mm, taking 40 % of the area,
//! at least one spacing apart (`AggregatePlacement`); a particle whose centroid lies in a
//! circle is aggregate, and the edges between aggregate and matrix are the bond phase
//! (`PhaseMap`). The paper gives neither the grading nor the particle size: both are ours.
//!
//! Data of the paper in SI (`InterfaceSpec::concrete_matrix`): matrix k_n = 2e12 N/m³,
//! k_t = 6e11 N/m³ (the paper's 2000 and 600 kN/cm² per cm of interface),
//! G_f,n = 49.96 J/m², G_f,t = 598.8 J/m², σ_n^max = 4e5 Pa, σ_t^max = 1.2e6 Pa, each
//! strength times a factor uniform in [0.9, 1.1] per interface, φ = 26.6°, γ = 10°,
//! ψ = 0; bond/matrix ratios k_n 0.1, k_t 0.4, strength 0.25; aggregate/matrix k 2.8,
//! strength 100; ρ = 2500 kg/m³; broken interfaces hand over to eq. 5 + eq. 8 contact with
//! E_0 = 1e9 Pa, no damping and no friction; Δt = 4e-7 s (below the step estimate of every
//! sample: at 5e-7 s, the paper's step, one of the seven had a locally unstable cell that
//! broke its interfaces; `--dt` sets it); velocity Verlet, or with `--gear` the paper's
//! Gear predictor–corrector (`GearPc5Damped`), whose estimate is far smaller (see
//! `docs/concrete.md`).
//!
//! It writes, per sample, `sample_K.csv` (strain, stress, broken interfaces), and
//! `stress_strain.csv` (every sample and their mean on a common strain grid),
//! `stress_strain.svg` (Fig. 30a: the samples thin, the mean thick), the phases of the
//! first sample `phases.svg` (Fig. 28), and its eliminated interfaces (κ = 1, black)
//! at four stages (Fig. 29, Fig. 30b): `failure_1.svg` (the peak), `failure_2.svg`
//! (80 % of the peak after it), `failure_3.svg` (50 %), `failure_4.svg` (the end).

mod common;

use common::cli::{self, Args};
use dem_core::bonds_from_adjacency_with;
use dem_core::cohesion::{BondStatus, InterfaceParameters, InterfaceSpec, SofteningInterface};
use dem_core::integrate::GearPc5Damped;
use dem_core::mesh::{
    AggregatePlacement, Grading, Outline, Phase, PhaseMap, RandomLattice, SharedEdge,
};
use dem_core::prelude::*;
use dem_plot::{Colour, LineChart, Segment, Series, SpecimenPlot};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

struct Options {
    samples: u64,
    spacing: f64,
    speed: f64,
    strain: f64,
    seed: u64,
    dt: Option<f64>,
    reading: Reading,
    gear: bool,
    unchecked_dt: bool,
    out: PathBuf,
}

fn options() -> Result<Options, String> {
    let mut o = Options {
        samples: 7,
        spacing: 0.0025,
        speed: 0.1,
        strain: 0.025,
        seed: 1,
        dt: None,
        reading: Reading::PerArea,
        gear: false,
        unchecked_dt: false,
        out: PathBuf::from("out/concrete"),
    };
    let mut args = Args::new();
    while let Some(flag) = args.flag() {
        match flag.as_str() {
            "--samples" => o.samples = args.parse(&flag)?,
            "--spacing" => o.spacing = args.positive(&flag)?,
            "--speed" => o.speed = args.positive(&flag)?,
            "--strain" => o.strain = args.positive(&flag)?,
            "--seed" => o.seed = args.parse(&flag)?,
            "--dt" => o.dt = Some(args.positive(&flag)?),
            "--reading" => {
                o.reading = match args.value(&flag)?.as_str() {
                    "area" => Reading::PerArea,
                    "modulus" => Reading::Modulus,
                    other => {
                        return Err(format!(
                            "--reading must be `area` or `modulus`, got `{other}`"
                        ));
                    }
                }
            }
            "--gear" => o.gear = true,
            "--unchecked-dt" => o.unchecked_dt = true,
            "--out" => o.out = PathBuf::from(args.value(&flag)?),
            other => {
                return Err(cli::unknown(
                    other,
                    "usage: concrete [--samples N] [--spacing S] [--speed V] [--strain E] \
                     [--seed N] [--dt T] [--reading area|modulus] [--gear] [--unchecked-dt] [--out DIR]",
                ));
            }
        }
    }
    if o.samples == 0 {
        return Err("--samples must be at least 1".into());
    }
    if o.spacing > 0.005 {
        return Err(format!(
            "--spacing must be at most 0.005 m (smaller than the aggregates), got {}",
            o.spacing
        ));
    }
    Ok(o)
}

/// Side of the specimen (m).
const SIZE: f64 = 0.1;
/// Time over which the platen's speed ramps up (s).
const RAMP_TIME: f64 = 1e-3;
// Walls, in the order they are added.
const LOWER: usize = 0;
const UPPER: usize = 1;

type Law = Composite<TillemansHerrmann, ViscousCoulomb>;

/// How the paper's interface stiffnesses k_n = 2000 kN/cm², k_t = 600 kN/cm² are read.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Reading {
    /// Per cm of interface: stiffnesses per unit area 2e12 and 6e11 N/m³ for every pair.
    PerArea,
    /// As moduli (2e10 and 6e9 Pa) of the pair: per unit area E/L, L the distance of the
    /// pair's centroids.
    Modulus,
}

impl Reading {
    /// The default step: below the step estimate of every sample at 2.5 mm cells.
    fn default_dt(self) -> f64 {
        match self {
            Reading::PerArea => 4e-7,
            Reading::Modulus => 1.5e-7,
        }
    }
}
type Sim<I> = Simulation<Law, SofteningInterface, I>;

fn main() {
    cli::main_with("concrete", options, run);
}

fn run(o: &Options) -> Result<(), DemError> {
    std::fs::create_dir_all(&o.out)?;
    let started = Instant::now();
    let mut curves = Vec::new();
    for k in 0..o.samples {
        let curve = if o.gear {
            sample(o, k, started, GearPc5Damped)?
        } else {
            sample(o, k, started, VelocityVerlet)?
        };
        curves.push(curve);
    }
    // The samples on a common strain grid, and their mean where all have reached.
    let reach = curves
        .iter()
        .map(|c| c.last().map_or(0.0, |p| p.0))
        .fold(f64::INFINITY, f64::min);
    let grid: Vec<f64> = (0..=200).map(|k| reach * k as f64 / 200.0).collect();
    let at = |c: &[(f64, f64)], e: f64| {
        let k = c.partition_point(|p| p.0 < e);
        if k == 0 {
            c.first().map_or(0.0, |p| p.1)
        } else if k >= c.len() {
            c.last().map_or(0.0, |p| p.1)
        } else {
            let (a, b) = (c[k - 1], c[k]);
            a.1 + (b.1 - a.1) * (e - a.0) / (b.0 - a.0)
        }
    };
    let mut csv = String::from("strain");
    for k in 0..o.samples {
        let _ = write!(csv, ",sample_{}_MPa", k + 1);
    }
    csv.push_str(",mean_MPa\n");
    let mut mean = Vec::with_capacity(grid.len());
    for &e in &grid {
        let values: Vec<f64> = curves.iter().map(|c| at(c, e)).collect();
        let m = values.iter().sum::<f64>() / values.len() as f64;
        let _ = write!(csv, "{e:.6e}");
        for v in &values {
            let _ = write!(csv, ",{:.6}", v * 1e-6);
        }
        let _ = writeln!(csv, ",{:.6}", m * 1e-6);
        mean.push((e * 1e3, m * 1e-6));
    }
    std::fs::write(o.out.join("stress_strain.csv"), csv)?;
    let thin: Vec<Vec<(f64, f64)>> = curves
        .iter()
        .map(|c| c.iter().map(|p| (p.0 * 1e3, p.1 * 1e-6)).collect())
        .collect();
    let names: Vec<String> = (1..=o.samples).map(|k| format!("sample {k}")).collect();
    let mut chart = LineChart::new(
        "Concrete microstructure under uniaxial compression",
        "nominal strain (‰)",
        "nominal stress (MPa)",
    );
    chart.series = thin
        .into_iter()
        .zip(names)
        .map(|(points, name)| Series::new(name, points).colour(Colour::rgb(0xaa, 0xb7, 0xb8)))
        .collect();
    chart
        .series
        .push(Series::new("mean", mean.clone()).colour(Colour::rgb(0xc0, 0x39, 0x2b)));
    dem_plot::write_line_chart(o.out.join("stress_strain.svg"), &chart)?;
    let peaks: Vec<f64> = curves
        .iter()
        .map(|c| c.iter().map(|p| p.1).fold(0.0, f64::max) * 1e-6)
        .collect();
    // Per sample: the secant modulus at 1 ‰ (the initial modulus, before any interface
    // softens much), the peak and the strain at the peak.
    println!("| sample | modulus at 1 ‰ (GPa) | peak stress (MPa) | strain at the peak (‰) |");
    println!("| --- | --- | --- | --- |");
    for (k, c) in curves.iter().enumerate() {
        let peak = c
            .iter()
            .copied()
            .fold((0.0, 0.0), |a, p| if p.1 > a.1 { p } else { a });
        println!(
            "| {} | {:.2} | {:.2} | {:.1} |",
            k + 1,
            at(c, 1e-3) / 1e-3 * 1e-9,
            peak.1 * 1e-6,
            peak.0 * 1e3
        );
    }
    let m = peaks.iter().sum::<f64>() / peaks.len() as f64;
    let sd = (peaks.iter().map(|p| (p - m).powi(2)).sum::<f64>() / peaks.len() as f64).sqrt();
    println!(
        "peak stresses (MPa): {}; mean {m:.3}, standard deviation {sd:.3}",
        peaks
            .iter()
            .map(|p| format!("{p:.3}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    println!(
        "{} samples in {:.0} s; output in {}",
        o.samples,
        started.elapsed().as_secs_f64(),
        o.out.display()
    );
    Ok(())
}

/// One random sample: builds it, compresses it, returns (strain, stress) every 20 steps.
fn sample<I: Integrator>(
    o: &Options,
    k: u64,
    started: Instant,
    integrator: I,
) -> Result<Vec<(f64, f64)>, DemError> {
    let seed = o.seed + k;
    let outline = Outline::rectangle(DVec2::ZERO, DVec2::splat(SIZE))?;
    let specimen = RandomLattice::new(o.spacing, 1.0, seed)?.build(&outline)?;
    let mut placement = AggregatePlacement::new(
        Grading::Uniform {
            min_diameter: 0.006,
            max_diameter: 0.016,
        },
        0.4,
        seed,
    )?;
    placement.min_gap = o.spacing;
    let layout = placement.place(&outline)?;
    let map = PhaseMap::new(&specimen, &layout.aggregates)?;
    let matrix = InterfaceSpec::concrete_matrix();
    let dt = o.dt.unwrap_or(o.reading.default_dt());
    let phase_spec = |p: Phase| match p {
        Phase::Matrix => matrix,
        Phase::Bond => matrix.scaled(0.1, 0.4, 0.25),
        Phase::Aggregate => matrix.scaled(2.8, 2.8, 100.0),
    };
    let model = SofteningInterface::new(InterfaceParameters::concrete_matrix());
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
    let bonds = bonds_from_adjacency_with(&specimen, 1.0, |e, _edge, geometry| {
        let mut spec = phase_spec(map.edge_phases()[e]);
        if o.reading == Reading::Modulus {
            // The paper's 2000 and 600 kN/cm² as moduli of the pair: per unit area of the
            // interface k = E/L, L the distance of the two centroids. `concrete_matrix`
            // holds them per cm of interface (E/1 cm), hence the factor 1 cm/L.
            let length = (geometry.centres[1] - geometry.centres[0]).length();
            spec = spec.scaled(0.01 / length, 0.01 / length, 1.0);
        }
        let factor = rng.random_range(0.9..1.1);
        model.bond_with(
            geometry,
            &InterfaceParameters::new(spec)?.with_strength_factor(factor)?,
        )
    })?;
    let law: Law = Composite::new(
        TillemansHerrmann::new(1e9, 0.0)?,
        ViscousCoulomb::new(0.0, 0.0)?,
    );
    let builder = Simulation::builder(law)
        .particles(
            specimen
                .cells()
                .iter()
                .map(|c| Particle::new(c.polygon.clone(), c.pose(), 2500.0)),
        )
        .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y)?)
        .moving_wall(
            Wall::half_plane(DVec2::new(0.0, SIZE), -DVec2::Y)?,
            WallMotion::Velocity(DVec2::ZERO),
        )
        .cohesion(model, bonds)
        .integrator(integrator)
        .dt(dt);
    let mut sim: Sim<I> = if o.unchecked_dt {
        builder.unchecked_dt().build()?
    } else {
        builder.build()?
    };
    println!(
        "sample {}: {} particles ({} aggregate), {} interfaces ({} bond phase), aggregates {:.1} % of the area; stable step {:.3e} s",
        k + 1,
        sim.particle_count(),
        map.particle_count(Phase::Aggregate),
        sim.bond_count(),
        map.edge_count(Phase::Bond),
        100.0 * map.aggregate_area_fraction(&specimen),
        sim.stable_dt().dt
    );
    let drawing = (k == 0).then(|| Drawing {
        edges: specimen.adjacency(),
        centroids: specimen.cells().iter().map(|c| c.centroid).collect(),
        aggregate: map
            .particle_phases()
            .iter()
            .map(|p| *p == Phase::Aggregate)
            .collect(),
    });
    if let Some(d) = &drawing {
        d.draw(
            &sim,
            &[],
            &o.out.join("phases.svg"),
            "phases: aggregate dark",
        )?;
    }
    let mut broken: Vec<[u32; 2]> = Vec::new();
    let mut curve: Vec<(f64, f64)> = Vec::new();
    let mut csv = String::from("strain,stress_Pa,broken_interfaces\n");
    let mut peak = 0.0f64;
    let mut stage = 0;
    let mut next_report = 0.0;
    loop {
        if sim.time() <= RAMP_TIME + dt {
            let v = o.speed * (sim.time() / RAMP_TIME).min(1.0);
            sim.set_wall_motion(UPPER, WallMotion::Velocity(DVec2::new(0.0, -v)))?;
        }
        sim.step()?;
        broken.extend(
            sim.bond_events()
                .iter()
                .filter(|e| e.status == BondStatus::Broken)
                .map(|e| e.pair),
        );
        if !sim.step_count().is_multiple_of(20) {
            continue;
        }
        let strain = -sim.wall_displacement(UPPER).y / SIZE;
        let stress = 0.5 * (sim.wall_force(UPPER).y - sim.wall_force(LOWER).y) / SIZE;
        let _ = writeln!(csv, "{strain:.6e},{stress:.6e},{}", broken.len());
        curve.push((strain, stress));
        peak = peak.max(stress);
        let softened = peak > 0.0 && stress < 0.2 * peak && broken.len() > 10;
        let done = strain >= o.strain || softened;
        if let Some(d) = &drawing {
            let reached = match stage {
                0 => stress < 0.98 * peak,
                1 => stress < 0.8 * peak,
                2 => stress < 0.5 * peak,
                _ => false,
            } || (done && stage < 4);
            if reached {
                stage += 1;
                let what = ["the peak", "80 % of the peak", "half the peak", "the end"][stage - 1];
                d.draw(
                    &sim,
                    &broken,
                    &o.out.join(format!("failure_{stage}.svg")),
                    what,
                )?;
            }
        }
        if strain >= next_report || done {
            println!(
                "  ε = {:5.2} ‰  σ = {:7.3} MPa  broken interfaces {:5}  ({:.0} s)",
                strain * 1e3,
                stress * 1e-6,
                broken.len(),
                started.elapsed().as_secs_f64()
            );
            next_report += 5e-4;
        }
        if done {
            break;
        }
    }
    if let Some(d) = &drawing {
        while stage < 4 {
            stage += 1;
            d.draw(
                &sim,
                &broken,
                &o.out.join(format!("failure_{stage}.svg")),
                "the end",
            )?;
        }
    }
    std::fs::write(o.out.join(format!("sample_{}.csv", k + 1)), csv)?;
    Ok(curve)
}

/// What the pictures need from the specimen.
struct Drawing<'a> {
    edges: &'a [SharedEdge],
    centroids: Vec<DVec2>,
    aggregate: Vec<bool>,
}

impl Drawing<'_> {
    /// The particles (aggregate dark, matrix light) with the eliminated interfaces
    /// `broken` in black along the edges they joined.
    fn draw<I: Integrator>(
        &self,
        sim: &Sim<I>,
        broken: &[[u32; 2]],
        path: &Path,
        stage: &str,
    ) -> Result<(), DemError> {
        let fills: Vec<Colour> = self
            .aggregate
            .iter()
            .map(|&a| {
                if a {
                    Colour::rgb(0x7f, 0x8c, 0x8d)
                } else {
                    Colour::rgb(0xea, 0xed, 0xed)
                }
            })
            .collect();
        // The specimen is built unrotated: its reference poses are its centroids.
        let reference: Vec<Pose> = self
            .centroids
            .iter()
            .map(|&c| Pose::from_position(c))
            .collect();
        let segments: Vec<Segment> =
            dem_plot::shared_edge_segments(self.edges, &reference, &dem_plot::poses(sim), broken)
                .into_iter()
                .map(|ends| Segment::new(ends, Colour::BLACK, 1))
                .collect();
        let title = format!(
            "{stage}: ε = {:.2} ‰, {} interfaces eliminated",
            -sim.wall_displacement(UPPER).y / SIZE * 1e3,
            broken.len()
        );
        let plot = SpecimenPlot::new(title, dem_plot::polygons(sim))
            .fill(dem_plot::Fill::Colours(fills))
            .outlines(Colour::rgb(0x99, 0x99, 0x99))
            .segments(segments)
            .view(DVec2::splat(-0.003), DVec2::splat(SIZE + 0.003))
            .width(520);
        Ok(dem_plot::write_specimen(path, &plot)?)
    }
}
