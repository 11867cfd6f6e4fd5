//! Speed against accuracy of homogenization: the size of the RVE against the fluctuation
//! of the averaged stress of a static pack, and what an RVE costs.
//!
//! ```text
//! cargo run --release --example chart_homogenization [-- --size L --out DIR]
//! ```
//!
//! The pack: a Voronoi specimen of 1 cm cells on an L × L square (default L = 0.3 m,
//! about 900 particles) between four servo plates, the side plates holding P = 0.2 MPa
//! and the top and bottom 2P (eq. 5 with damping; eq. 9 friction μ = 0.5 between particles, smooth plates; velocity Verlet), run
//! until the plates hold their targets to 1 % and the pack is at rest. The answer known
//! independently is the specimen's own average stress σ̄ = (1/A) Σ f ⊗ x over the forces
//! on its boundary (exact in static equilibrium; with smooth plates it is their
//! pressures, which the run also prints). At every
//! particle whose RVE fits in the specimen, the stress is homogenized over RVEs of 3 to 17
//! mean diameters (`RveSet`, `Field`): the Love–Weber average
//! (`Averages::contact_stress`) and eq. 21 (`Averages::stress`). For each size it prints
//! the mean of σ_yy/σ̄_yy over the RVEs (the bias) and its standard deviation over the
//! RVE positions (the fluctuation), the same for σ_xx (Love–Weber), and the wall time of
//! one RVE (membership and evaluation, the fastest of three passes, measured with
//! `std::time::Instant` on the machine that runs it: one machine's timing). Prints Markdown tables; writes
//! `chart_homogenization.svg` to `--out` (default `docs/figures`).

mod common;

use common::chart::{self, COLORS, LogSeries};
use common::cli::{self, Args};
use dem_core::contact::{ContactInput, ContactPair, ContactResponse};
use dem_core::geom::InvalidValue;
use dem_core::homog::{RveOptions, RveSet, SpecimenOutline};
use dem_core::mesh::{Outline, RandomLattice};
use dem_core::prelude::*;
use dem_core::snapshot;
use std::path::PathBuf;
use std::time::Instant;

/// The side pressure, and the ratio of the vertical to it.
const P: f64 = 2e5;
const RATIO: f64 = 2.0;
const SIZES: [f64; 7] = [3.0, 5.0, 7.0, 9.0, 11.0, 13.0, 17.0];

struct Options {
    size: f64,
    out: PathBuf,
}

fn options() -> Result<Options, String> {
    let mut o = Options {
        size: 0.3,
        out: PathBuf::from("docs/figures"),
    };
    let mut args = Args::new();
    while let Some(flag) = args.flag() {
        match flag.as_str() {
            "--size" => o.size = args.positive(&flag)?,
            "--out" => o.out = PathBuf::from(args.value(&flag)?),
            other => {
                return Err(cli::unknown(
                    other,
                    "usage: chart_homogenization [--size L] [--out DIR]",
                ));
            }
        }
    }
    Ok(o)
}

type Sim = Simulation<SmoothPlates, NoCohesion, VelocityVerlet>;

/// Eq. 5 with eq. 9 friction between particles, eq. 5 alone against the plates: smooth
/// plates carry no shear, so the plates' pressures are the specimen's average stress.
#[derive(Clone, Copy, Debug)]
struct SmoothPlates {
    particles: Composite<TillemansHerrmann, CoulombSpring>,
    plates: Composite<TillemansHerrmann, Frictionless>,
}

impl ContactLaw for SmoothPlates {
    type State = <Composite<TillemansHerrmann, CoulombSpring> as ContactLaw>::State;

    fn force(&self, c: &ContactInput<'_>, state: &mut Self::State) -> ContactResponse {
        match c.pair {
            ContactPair::Wall { .. } => {
                let mut plate = (state.0, ());
                let r = self.plates.force(c, &mut plate);
                state.0 = plate.0;
                r
            }
            ContactPair::Particles(..) => self.particles.force(c, state),
        }
    }

    fn validate(&self) -> Result<(), InvalidValue> {
        self.particles.validate()?;
        self.plates.validate()
    }
}

/// The Voronoi specimen between four servo plates holding `P`.
fn pressed(size: f64) -> Result<Sim, DemError> {
    let outline = Outline::rectangle(DVec2::ZERO, DVec2::splat(size))?;
    let specimen = RandomLattice::new(0.01, 1.0, 11)?.build(&outline)?;
    let servo = |pressure: f64, over: [usize; 2]| {
        WallMotion::Servo(Servo {
            target: ServoTarget::Pressure {
                pressure,
                between: over,
                thickness: 1.0,
            },
            gain: 5e-6,
            max_speed: 0.1,
            integral_time: f64::INFINITY,
        })
    };
    let normal = TillemansHerrmann::new(1e8, 2e4)?;
    Simulation::builder(SmoothPlates {
        particles: Composite::new(normal, CoulombSpring::new(5e7, 0.5)?),
        plates: Composite::new(normal, Frictionless),
    })
    .particles(
        specimen
            .cells()
            .iter()
            .map(|c| Particle::new(c.polygon.clone(), c.pose(), 2500.0)),
    )
    .moving_wall(
        Wall::half_plane(DVec2::ZERO, DVec2::Y)?,
        servo(RATIO * P, [2, 3]),
    )
    .moving_wall(
        Wall::half_plane(DVec2::new(0.0, size), -DVec2::Y)?,
        servo(RATIO * P, [2, 3]),
    )
    .moving_wall(Wall::half_plane(DVec2::ZERO, DVec2::X)?, servo(P, [0, 1]))
    .moving_wall(
        Wall::half_plane(DVec2::new(size, 0.0), -DVec2::X)?,
        servo(P, [0, 1]),
    )
    .integrator(VelocityVerlet)
    .parallel(false)
    .dt(2e-6)
    .build()
}

/// Mean and standard deviation.
fn mean_std(v: &[f64]) -> (f64, f64) {
    let n = v.len().max(1) as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    (m, var.sqrt())
}

fn main() {
    cli::main_with("chart_homogenization", options, run);
}

fn run(o: &Options) -> Result<(), DemError> {
    let mut sim = pressed(o.size)?;
    let clock = Instant::now();
    // Servos settle within about 4 ms; go on until every plate holds P to 1 % and the pack
    // is at rest, at most 80 ms.
    let plates = [
        (0, [2, 3], RATIO * P),
        (1, [2, 3], RATIO * P),
        (2, [0, 1], P),
        (3, [0, 1], P),
    ];
    let mut settled = false;
    for _ in 0..40 {
        sim.run(1000, &mut ())?;
        let held = plates
            .iter()
            .all(|&(w, over, p)| (sim.wall_pressure(w, over, 1.0) - p).abs() < 0.01 * p);
        // At rest: root-mean-square speed below 1 mm/s.
        let mass: f64 = (0..sim.particle_count()).map(|i| sim.mass(i)).sum();
        let quiet = sim.energy().kinetic < 0.5 * mass * 1e-6;
        if held && quiet && sim.step_count() >= 4000 {
            settled = true;
            break;
        }
    }
    let settle = clock.elapsed().as_secs_f64();
    let pressures: Vec<String> = plates
        .iter()
        .map(|&(w, over, p)| format!("{:.4}", sim.wall_pressure(w, over, 1.0) / p))
        .collect();
    println!(
        "Pack: {} particles, {} steps to settle ({settle:.1} s), plates at [{}] × their targets, kinetic energy {:.2e} J{}",
        sim.particle_count(),
        sim.step_count(),
        pressures.join(", "),
        sim.energy().kinetic,
        if settled {
            ""
        } else {
            " (not settled to the criterion: read with care)"
        }
    );
    let now = snapshot(&sim, None);
    let low = DVec2::new(sim.wall_displacement(2).x, sim.wall_displacement(0).y);
    let high = DVec2::new(
        o.size + sim.wall_displacement(3).x,
        o.size + sim.wall_displacement(1).y,
    );
    let outline = SpecimenOutline::rectangle(low, high)?;
    // The specimen's own average stress, from the forces on its boundary alone:
    // σ̄ = (1/A) Σ f ⊗ x over the plates' contacts (exact in equilibrium).
    let box_area = (high - low).x * (high - low).y;
    let (sxx, syy) = now.external.iter().fold((0.0, 0.0), |(a, b), e| {
        (a + e.force.x * e.point.x, b + e.force.y * e.point.y)
    });
    let (sxx, syy) = (sxx / box_area, syy / box_area);
    println!(
        "Specimen average from the boundary forces: σ̄_xx = {:.4} × (−P), σ̄_yy = {:.4} × (−{RATIO}P)",
        -sxx / P,
        -syy / (RATIO * P)
    );
    println!(
        "{}",
        chart::header(&[
            "RVE (mean diameters)",
            "RVEs",
            "members (mean)",
            "Love–Weber σ_yy/σ̄_yy",
            "eq. 21 σ_yy/σ̄_yy",
            "Love–Weber σ_xx/σ̄_xx",
            "wall s per RVE",
        ])
    );
    let mut lw_std = Vec::new();
    let mut eq21_std = Vec::new();
    let mut lw_bias = Vec::new();
    let mut eq21_bias = Vec::new();
    for n in SIZES {
        // The fastest of three passes: the machine is shared.
        let mut wall = f64::INFINITY;
        let mut field = None;
        for _ in 0..3 {
            let clock = Instant::now();
            let rves = RveSet::new(&now, &outline, RveOptions::new(n)?)?;
            let f = rves.evaluate(&now)?;
            wall = wall.min(clock.elapsed().as_secs_f64());
            field = Some(f);
        }
        let Some(field) = field else { continue };
        let (mut lw, mut eq21, mut xx, mut members) = (Vec::new(), Vec::new(), Vec::new(), 0);
        for r in &field.records {
            if let Ok(a) = &r.averages {
                lw.push(a.contact_stress.y_axis.y / syy);
                eq21.push(a.stress.y_axis.y / syy);
                xx.push(a.contact_stress.x_axis.x / sxx);
                members += r.members;
            }
        }
        if lw.is_empty() {
            println!(
                "{}",
                chart::row(&[format!("{n}"), "0 (does not fit)".into()])
            );
            continue;
        }
        let per_rve = wall / lw.len() as f64;
        let (m_lw, s_lw) = mean_std(&lw);
        let (m_21, s_21) = mean_std(&eq21);
        let (m_xx, s_xx) = mean_std(&xx);
        println!(
            "{}",
            chart::row(&[
                format!("{n}"),
                format!("{}", lw.len()),
                format!("{:.0}", members as f64 / lw.len() as f64),
                format!("{m_lw:.4} ± {s_lw:.4}"),
                format!("{m_21:.4} ± {s_21:.4}"),
                format!("{m_xx:.4} ± {s_xx:.4}"),
                chart::cell(per_rve),
            ])
        );
        lw_std.push((per_rve, s_lw));
        eq21_std.push((per_rve, s_21));
        lw_bias.push((per_rve, (m_lw - 1.0).abs()));
        eq21_bias.push((per_rve, (m_21 - 1.0).abs()));
    }
    let series = [
        ("Love–Weber: std over positions", &lw_std),
        ("eq. 21: std over positions", &eq21_std),
        ("Love–Weber: |mean − σ̄|/σ̄", &lw_bias),
        ("eq. 21: |mean − σ̄|/σ̄", &eq21_bias),
    ];
    let drawn: Vec<LogSeries<'_>> = series
        .iter()
        .enumerate()
        .map(|(k, (name, p))| LogSeries {
            name,
            points: p,
            color: COLORS[k],
        })
        .collect();
    let note = format!(
        "{} particles, plates at 0.2 / 0.4 MPa",
        sim.particle_count()
    );
    let svg = chart::log_log_plot(
        "RVE size: stress error against cost (RVE3 … RVE17)",
        "wall time per RVE (s)",
        "relative error of σ_yy",
        &drawn,
        &[
            &note,
            "Voronoi cells of 1 cm, static",
            "one machine, one thread",
        ],
    );
    chart::write_figure(&o.out.join("chart_homogenization.svg"), &svg)?;
    Ok(())
}
