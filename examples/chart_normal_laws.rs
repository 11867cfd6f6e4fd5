//! Speed against accuracy of the two normal laws, Feng–Owen (eq. 7) and
//! Tillemans–Herrmann (eq. 5), and of the warm-started against the cold overlap routine.
//!
//! ```text
//! cargo run --release --example chart_normal_laws [-- --out DIR]
//! ```
//!
//! * **Rotating impact**: a 1 cm square spinning at 30 rad/s falls at 0.1 m/s onto a wall,
//!   at 8 starting angles; no damping, no friction, velocity Verlet. Nothing dissipates, so
//!   the kinetic energy after the body has left the wall must equal the energy before: the
//!   error is |E_after − E_before|/E_before (mean and largest over the angles), at time
//!   steps from 0.01 to 1 × the estimate (`SimulationBuilder::stable_dt`). Both laws have
//!   the same stiffness for a flat contact along a full edge (E_n⁽¹⁾ = E_n⁽²⁾·w·d/2, as in
//!   `energy_drift`).
//! * **Cost per contact**: 100 random polygons thrown about in a closed box (the pack of
//!   `chart_integrators`), 20 000 steps of the same Δt with each law; wall time per
//!   contact-step (the whole step divided by the contacts it computed) and per
//!   particle-step, the fastest of three runs.
//! * **Warm against cold overlap**: the particle pairs in contact over 2000 steps of that
//!   run, recorded step by step, then passed to `overlap_relative` (cold) and to
//!   `overlap_relative_cached` with one cache per pair carried from step to step (warm, as
//!   the force pass does); time per call and the largest difference of the areas.
//!
//! Wall times are measured with `std::time::Instant` on one thread of the machine that runs
//! it (one machine's timing). A run whose step returns `Err` (a trip of the run guard, on
//! by default, or a non-finite state) is reported as unstable.
//! Prints Markdown tables; writes `chart_normal_laws.svg` to `--out` (default
//! `docs/figures`).

mod common;

use common::chart::{self, COLORS, LogSeries};
use common::cli::{self, Args};
use dem_core::SimulationBuilder;
use dem_core::contact::ContactPair;
use dem_core::geom::{OverlapCache, overlap_relative, overlap_relative_cached};
use dem_core::prelude::*;
use std::collections::HashMap;
use std::path::PathBuf;
use std::time::Instant;

const SIDE: f64 = 0.01;
const DENSITY: f64 = 2500.0;
const E_FO: f64 = 1e12;
const SPEED: f64 = 0.1;
const SPIN: f64 = 30.0;
const FACTORS: [f64; 6] = [0.01, 0.03, 0.1, 0.3, 0.6, 1.0];
const ANGLES: usize = 8;

struct Options {
    out: PathBuf,
}

fn options() -> Result<Options, String> {
    let mut o = Options {
        out: PathBuf::from("docs/figures"),
    };
    let mut args = Args::new();
    while let Some(flag) = args.flag() {
        match flag.as_str() {
            "--out" => o.out = PathBuf::from(args.value(&flag)?),
            other => {
                return Err(cli::unknown(other, "usage: chart_normal_laws [--out DIR]"));
            }
        }
    }
    Ok(o)
}

/// Eq. 5's modulus with the flat-contact stiffness of eq. 7's `e_fo` for a square of side
/// `SIDE`: k = E⁽¹⁾·w/(d/2) = E⁽²⁾·w², d the equal-area diameter.
fn tillemans_herrmann_modulus(e_fo: f64) -> f64 {
    let d = 2.0 * (SIDE * SIDE / std::f64::consts::PI).sqrt();
    e_fo * SIDE * 0.5 * d
}

/// The square at `angle`, its centre high enough to clear the wall by 1e-7 m, falling and
/// spinning.
fn spinning_square<N: NormalLaw>(
    normal: N,
    angle: f64,
) -> Result<SimulationBuilder<Composite<N, Frictionless>, NoCohesion, VelocityVerlet>, DemError> {
    let sq = ConvexPolygon::rectangle(SIDE, SIDE)?;
    let low = sq
        .vertices()
        .iter()
        .map(|&v| Pose::new(DVec2::ZERO, angle).transform_point(v).y)
        .fold(f64::INFINITY, f64::min);
    Ok(Simulation::builder(Composite::new(normal, Frictionless))
        .particle(
            Particle::new(sq, Pose::new(DVec2::new(0.0, -low + 1e-7), angle), DENSITY)
                .with_velocity(DVec2::new(0.0, -SPEED), SPIN),
        )
        .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y)?)
        .parallel(false)
        .integrator(VelocityVerlet))
}

/// The lowest point of particle 0 above the wall y = 0.
fn lowest<S: SimulationView>(s: &S) -> f64 {
    let pose = Pose::new(s.position(0), s.angle(0));
    s.shape(0)
        .vertices()
        .iter()
        .map(|&v| pose.transform_point(v).y)
        .fold(f64::INFINITY, f64::min)
}

/// Runs one rotating impact until the square has left the wall for good (no contact,
/// moving up, higher than its rotation can bring a corner down); returns the relative
/// energy error and the wall time per simulated second, or why the run is unusable.
fn rotating_impact<C: ContactLaw>(
    mut sim: Simulation<C, NoCohesion, VelocityVerlet>,
) -> Result<(f64, f64), String> {
    let e0 = sim.energy().kinetic;
    let clear = SIDE * (std::f64::consts::FRAC_1_SQRT_2 - 0.5) + 1e-6;
    let max_steps = (0.5 / sim.dt()) as u64;
    let clock = Instant::now();
    for _ in 0..max_steps {
        sim.step().map_err(|e| chart::failure(&e))?;
        let e = sim.energy().kinetic;
        if !e.is_finite() || e > 10.0 * e0 {
            return Err("unstable: energy grew tenfold".into());
        }
        if sim.contact_count() == 0 && sim.velocity(0).y > 0.0 && lowest(&sim) > clear {
            let wall = clock.elapsed().as_secs_f64();
            return Ok(((e - e0).abs() / e0, wall / sim.time()));
        }
    }
    Err("did not leave the wall within 0.5 s".into())
}

/// Mean and largest error over the starting angles, and the mean cost, at each factor.
type LawRow = (f64, f64, Result<(f64, f64, f64), String>);

fn impacts<N: NormalLaw + Clone>(normal: N) -> Result<(f64, Vec<LawRow>), DemError> {
    let est = spinning_square(normal.clone(), 0.0)?.stable_dt()?.dt;
    let mut rows = Vec::new();
    for factor in FACTORS {
        let dt = factor * est;
        let (mut sum, mut worst, mut cost) = (0.0, 0.0f64, 0.0);
        let mut failed = None;
        for k in 0..ANGLES {
            let angle = k as f64 * std::f64::consts::FRAC_PI_2 / ANGLES as f64 + 0.05;
            let sim = spinning_square(normal.clone(), angle)?
                .dt(dt)
                .unchecked_dt()
                .build()?;
            match rotating_impact(sim) {
                Ok((err, c)) => {
                    sum += err;
                    worst = worst.max(err);
                    cost += c;
                }
                Err(why) => {
                    failed = Some(why);
                    break;
                }
            }
        }
        let n = ANGLES as f64;
        let result = match failed {
            Some(why) => Err(why),
            None => Ok((sum / n, worst, cost / n)),
        };
        rows.push((factor, dt, result));
    }
    Ok((est, rows))
}

/// The pack of `chart_integrators` with `normal`.
fn pack<N: NormalLaw>(
    normal: N,
) -> Result<SimulationBuilder<Composite<N, Frictionless>, NoCohesion, VelocityVerlet>, DemError> {
    let half = 0.05;
    let b = Simulation::builder(Composite::new(normal, Frictionless))
        .particles(chart::thrown_polygons(5, 10, half, 0.0045, 0.5, 25.0))
        .parallel(false)
        .integrator(VelocityVerlet);
    Ok(chart::box_walls(half)?
        .into_iter()
        .fold(b, |b, w| b.wall(w)))
}

/// Wall time per contact-step and per particle-step of `steps` steps of `builder` at `dt`,
/// and the contacts per step: the fastest of three runs (the machine is shared).
fn cost_per_contact<C: ContactLaw + Clone>(
    builder: SimulationBuilder<C, NoCohesion, VelocityVerlet>,
    dt: f64,
    steps: u64,
) -> Result<Result<(f64, f64, f64), String>, DemError> {
    let mut best: Option<(f64, f64, f64)> = None;
    for _ in 0..3 {
        let mut sim = builder.clone().dt(dt).unchecked_dt().build()?;
        let mut contacts = 0usize;
        let clock = Instant::now();
        let run = sim.run(steps, &mut |s: &Simulation<
            C,
            NoCohesion,
            VelocityVerlet,
        >| {
            contacts += s.contact_count();
        });
        let wall = clock.elapsed().as_secs_f64();
        if let Err(e) = run {
            return Ok(Err(chart::failure(&e)));
        }
        let r = (
            wall / contacts.max(1) as f64,
            wall / (steps as f64 * sim.particle_count() as f64),
            contacts as f64 / steps as f64,
        );
        if best.is_none_or(|b| r.1 < b.1) {
            best = Some(r);
        }
    }
    Ok(best.ok_or_else(|| "no run".to_string()))
}

/// One recorded pair configuration: the pair, both polygons' vertices rotated into the
/// world frame about their centres, and the offset between the centres.
struct PairRecord {
    /// The pair's slot for its cache.
    slot: usize,
    a: Vec<DVec2>,
    b: Vec<DVec2>,
    offset: DVec2,
}

/// Records the particle pairs in contact over `steps` steps of the pack (fewer if a step
/// fails: the error is printed and the frames so far are kept).
fn record_pairs(dt: f64, steps: u64) -> Result<Vec<Vec<PairRecord>>, DemError> {
    let mut sim = pack(FengOwen::new(2e11, 0.0)?)?
        .dt(dt)
        .unchecked_dt()
        .build()?;
    let rotated = |s: &Simulation<_, _, _>, i: usize| {
        let mut v = vec![DVec2::ZERO; s.shape(i).vertices().len()];
        s.shape(i)
            .rotate_into(DVec2::from_angle(s.angle(i)), &mut v);
        v
    };
    let mut frames = Vec::new();
    let mut slots: HashMap<[u32; 2], usize> = HashMap::new();
    for _ in 0..steps {
        if let Err(e) = sim.step() {
            // Replay what was recorded before the run failed.
            eprintln!("recording stopped after {} steps: {e}", frames.len());
            break;
        }
        let frame = sim
            .contacts()
            .iter()
            .filter_map(|c| match c.pair {
                ContactPair::Particles(i, j) => {
                    let next = slots.len();
                    let slot = *slots.entry([i, j]).or_insert(next);
                    let (i, j) = (i as usize, j as usize);
                    Some(PairRecord {
                        slot,
                        a: rotated(&sim, i),
                        b: rotated(&sim, j),
                        offset: sim.position(j) - sim.position(i),
                    })
                }
                ContactPair::Wall { .. } => None,
            })
            .collect();
        frames.push(frame);
    }
    Ok(frames)
}

/// Cold and warm time per call (s) over the recorded frames, the largest relative
/// difference of the areas, and the number of calls.
fn warm_against_cold(frames: &[Vec<PairRecord>]) -> (f64, f64, f64, usize) {
    let calls: usize = frames.iter().map(Vec::len).sum();
    let slots = frames
        .iter()
        .flatten()
        .map(|r| r.slot + 1)
        .max()
        .unwrap_or(0);
    let (mut cold_areas, mut warm_areas) = (Vec::new(), Vec::new());
    let (mut cold, mut warm) = (f64::INFINITY, f64::INFINITY);
    // Three rounds each, alternating, the fastest kept: neither routine gets the memory
    // caches the other has warmed.
    for _ in 0..3 {
        cold_areas.clear();
        let clock = Instant::now();
        for r in frames.iter().flatten() {
            cold_areas.push(overlap_relative(&r.a, &r.b, r.offset).map_or(0.0, |o| o.area));
        }
        cold = cold.min(clock.elapsed().as_secs_f64());
        let mut caches = vec![OverlapCache::default(); slots];
        warm_areas.clear();
        let clock = Instant::now();
        for r in frames.iter().flatten() {
            let o = overlap_relative_cached(&r.a, &r.b, r.offset, &mut caches[r.slot]);
            warm_areas.push(o.map_or(0.0, |o| o.area));
        }
        warm = warm.min(clock.elapsed().as_secs_f64());
    }
    let worst = cold_areas
        .iter()
        .zip(&warm_areas)
        .map(|(c, w)| (c - w).abs() / c.abs().max(1e-300))
        .fold(0.0f64, f64::max);
    let n = calls.max(1) as f64;
    (cold / n, warm / n, worst, calls)
}

fn main() {
    cli::main_with("chart_normal_laws", options, run);
}

fn run(o: &Options) -> Result<(), DemError> {
    let e_th = tillemans_herrmann_modulus(E_FO);
    let fo = impacts(FengOwen::new(E_FO, 0.0)?)?;
    let th = impacts(TillemansHerrmann::new(e_th, 0.0)?)?;
    println!(
        "Rotating impact: 1 cm square, {SPIN} rad/s, {SPEED} m/s onto a wall, {ANGLES} angles, \
         no damping or friction, velocity Verlet"
    );
    println!(
        "{}",
        chart::header(&[
            "normal law",
            "Δt/estimate",
            "Δt (s)",
            "mean |ΔE|/E",
            "max |ΔE|/E",
            "wall s per simulated s",
        ])
    );
    let mut all_series = Vec::new();
    for (name, (est, rows)) in [
        ("Feng–Owen (eq. 7)", &fo),
        ("Tillemans–Herrmann (eq. 5)", &th),
    ] {
        let mut pts = Vec::new();
        for (factor, dt, r) in rows {
            let cells = match r {
                Ok((mean, worst, cost)) => {
                    pts.push((*cost, *mean));
                    vec![chart::cell(*mean), chart::cell(*worst), chart::cell(*cost)]
                }
                Err(why) => vec![why.clone(), "—".into(), "—".into()],
            };
            let mut all = vec![name.to_string(), format!("{factor}"), chart::cell(*dt)];
            all.extend(cells);
            println!("{}", chart::row(&all));
        }
        println!("({name}: estimate {est:.3e} s)");
        all_series.push((format!("{name}: mean |ΔE|/E"), pts));
    }

    let dt = 0.25
        * pack(FengOwen::new(2e11, 0.0)?)?.stable_dt()?.dt.min(
            pack(TillemansHerrmann::new(
                tillemans_herrmann_modulus(2e11),
                0.0,
            )?)?
            .stable_dt()?
            .dt,
        );
    let steps = 20_000;
    println!(
        "\nCost per contact: 100 polygons thrown in a box, {steps} steps of Δt = {dt:.3e} s \
         (0.25 × the smaller estimate), velocity Verlet"
    );
    println!(
        "{}",
        chart::header(&[
            "normal law",
            "contacts per step",
            "wall s per contact-step",
            "wall s per particle-step",
        ])
    );
    let fo_cost = cost_per_contact(pack(FengOwen::new(2e11, 0.0)?)?, dt, steps)?;
    let th_cost = cost_per_contact(
        pack(TillemansHerrmann::new(
            tillemans_herrmann_modulus(2e11),
            0.0,
        )?)?,
        dt,
        steps,
    )?;
    for (name, r) in [
        ("Feng–Owen (eq. 7)", fo_cost),
        ("Tillemans–Herrmann (eq. 5)", th_cost),
    ] {
        let cells = match r {
            Ok((per_contact, per_particle, per_step)) => vec![
                format!("{per_step:.1}"),
                chart::cell(per_contact),
                chart::cell(per_particle),
            ],
            Err(why) => vec![why, "—".into(), "—".into()],
        };
        let mut all = vec![name.to_string()];
        all.extend(cells);
        println!("{}", chart::row(&all));
    }

    let frames = record_pairs(dt, 2000)?;
    let (cold, warm, diff, calls) = warm_against_cold(&frames);
    println!(
        "\nOverlap of the particle pairs in contact over 2000 steps of the pack ({calls} calls)"
    );
    println!(
        "{}",
        chart::header(&["routine", "wall s per call", "max |A_warm − A_cold|/A_cold"])
    );
    println!(
        "{}",
        chart::row(&[
            "cold (`overlap_relative`)".into(),
            chart::cell(cold),
            "—".into()
        ])
    );
    println!(
        "{}",
        chart::row(&[
            "warm (`overlap_relative_cached`)".into(),
            chart::cell(warm),
            format!("{diff:.1e}"),
        ])
    );

    let series: Vec<LogSeries<'_>> = all_series
        .iter()
        .enumerate()
        .map(|(k, (n, p))| LogSeries {
            name: n,
            points: p,
            color: COLORS[k],
        })
        .collect();
    let note_cold = format!(
        "overlap: cold {:.0} ns, warm {:.0} ns per call",
        cold * 1e9,
        warm * 1e9
    );
    let svg = chart::log_log_plot(
        "Rotating impact, no dissipation: energy error against cost",
        "wall time per simulated second (s)",
        "mean |E_after − E_before|/E_before",
        &series,
        &[
            "1 cm square, 30 rad/s, 0.1 m/s onto a wall",
            "Δt 0.01–1 × estimate, velocity Verlet",
            &note_cold,
            "one machine, one thread",
        ],
    );
    chart::write_figure(&o.out.join("chart_normal_laws.svg"), &svg)?;
    Ok(())
}
