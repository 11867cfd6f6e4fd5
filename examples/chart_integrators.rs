//! Speed against accuracy of the two integrators at time steps from far below to past the
//! library's estimate, on runs whose answer is known in closed form.
//!
//! ```text
//! cargo run --release --example chart_integrators [-- --steps N --out DIR]
//! ```
//!
//! Δt is a multiple of each integrator's own estimate (`SimulationBuilder::stable_dt`);
//! runs past it are built with `unchecked_dt`. Three scenes, Feng–Owen (eq. 7) contacts,
//! no friction, one thread:
//!
//! * **face impact**: two 1 cm squares face to face, 0.1 m/s each, damping ζ = 0.1. A₀ = w·δ,
//!   so the contact is a linear spring–dashpot (k = E_n·w², c = M_eff·γ_n) that never
//!   pulls: the restitution is Schwager & Pöschel's closed form (as in
//!   `crates/dem-core/tests/impact_restitution.rs`) and the contact lasts until the force
//!   vanishes at t_f, then the faces part in free flight: the overlap ends at
//!   t_f + δ(t_f)/|δ̇(t_f)|.
//! * **vertex impact**: a 1 cm square turned by 45° falling corner first onto a wall at
//!   0.1 m/s, no damping. A right-angled corner pressed in by δ overlaps A₀ = δ² with a
//!   contact line b₀ = 2δ, so F = E_n·A₀·b₀ = 2E_n·δ³ (potential ½E_n·δ⁴): e = 1 and
//!   t_c = 2(δ_max/v₀)·∫₀¹ dx/√(1 − x⁴), δ_max = (m v₀²/E_n)^¼.
//! * **pack**: 100 random polygons (5–8 vertices, mean radius 4.5 mm) on a 1 cm grid in a
//!   closed 10 cm box, thrown at 0.5 m/s with spins up to 25 rad/s, Feng–Owen without
//!   damping: kinetic + elastic energy is conserved, its relative change over `--steps`
//!   steps (default 100 000, the issue's length) is the error.
//!
//! Cost is the wall time per simulated second, measured with `std::time::Instant` around
//! the stepping loop on the machine that runs it (one machine's timing). A run that fails
//! (a step returns `Err`, or the energy grows tenfold) is reported as unstable. The run
//! guard is on, as by default: a run whose energy balance grows by more than half the
//! energy that passed through it (energy without a source) is stopped, and its row names
//! the step and the fraction reached. This chart measures the energy an integrator
//! creates, so a trip is the finding (energy created beyond the guard's limit at that Δt),
//! and no run is built `.unguarded()`. Prints
//! Markdown tables; writes `chart_integrators_impact.svg` and `chart_integrators_pack.svg`
//! to `--out` (default `docs/figures`).

mod common;

use common::chart::{self, COLORS, LogSeries};
use common::cli::{self, Args};
use dem_core::SimulationBuilder;
use dem_core::prelude::*;
use std::path::PathBuf;
use std::time::Instant;

const SIDE: f64 = 0.01;
const DENSITY: f64 = 2500.0;
const SPEED: f64 = 0.1;
const E_N: f64 = 1e12;
const ZETA: f64 = 0.1;

/// Multiples of the estimate the impacts run at.
const IMPACT_FACTORS: [f64; 10] = [0.001, 0.003, 0.01, 0.03, 0.1, 0.3, 1.0, 1.5, 2.0, 4.0];
/// Multiples of the estimate the pack runs at.
const PACK_FACTORS: [f64; 9] = [0.03, 0.06, 0.125, 0.25, 0.5, 1.0, 1.5, 2.0, 3.0];

struct Options {
    steps: u64,
    out: PathBuf,
}

const USAGE: &str = "usage: chart_integrators [--steps N] [--out DIR]";

fn options() -> Result<Options, String> {
    let mut o = Options {
        steps: 100_000,
        out: PathBuf::from("docs/figures"),
    };
    let mut args = Args::new();
    while let Some(flag) = args.flag() {
        match flag.as_str() {
            "--steps" => o.steps = args.parse(&flag)?,
            "--out" => o.out = PathBuf::from(args.value(&flag)?),
            other => return Err(cli::unknown(other, USAGE)),
        }
    }
    if o.steps == 0 {
        return Err("--steps must be positive".into());
    }
    Ok(o)
}

type Law = Composite<FengOwen, Frictionless>;

fn mass() -> f64 {
    DENSITY * SIDE * SIDE
}

/// Closed forms of the face impact for ζ = `zeta` (ω₀ = 1): the restitution and the
/// contact time until the overlap vanishes, in units of 1/ω₀.
fn face_closed_form(zeta: f64) -> (f64, f64) {
    let beta = zeta;
    let w = (1.0 - beta * beta).sqrt();
    // The force k·δ + c·δ̇ vanishes at t_f (Schwager & Pöschel 2007).
    let t_f = (std::f64::consts::PI - (2.0 * beta * w / (w * w - beta * beta)).atan()) / w;
    let e = (-beta * t_f).exp();
    // δ(t) = e^{−βt} sin(ωt)/ω for unit approach speed; afterwards free flight.
    let delta = (-beta * t_f).exp() * (w * t_f).sin() / w;
    let rate = (-beta * t_f).exp() * ((w * t_f).cos() - beta * (w * t_f).sin() / w);
    (e, t_f + delta / -rate)
}

/// ∫₀¹ dx/√(1 − x⁴), half the lemniscate constant.
const QUARTIC_INTEGRAL: f64 = 1.311_028_777_146_06;

/// What one impact gave.
struct Impact {
    restitution: f64,
    contact_time: f64,
    /// Wall time per simulated second.
    cost: f64,
}

/// Runs an impact from its first step until the bodies have parted, where `gap` is the
/// distance between the surfaces that meet (negative while they overlap) and `approach`
/// the speed at which it closes. The contact starts at gap₀/approach₀ (the flight before is
/// exact for both integrators) and ends where the flight after it, extrapolated back,
/// closes the gap. `Err` says why the run is unusable.
fn impact<C, I, G, A>(
    mut sim: Simulation<C, NoCohesion, I>,
    gap: G,
    approach: A,
    max_steps: u64,
) -> Result<Impact, String>
where
    C: ContactLaw,
    I: Integrator,
    G: Fn(&Simulation<C, NoCohesion, I>) -> f64,
    A: Fn(&Simulation<C, NoCohesion, I>) -> f64,
{
    let (g0, v0) = (gap(&sim), approach(&sim));
    let start = g0 / v0;
    let e0 = sim.energy().kinetic + sim.energy().elastic;
    let mut touched = false;
    let clock = Instant::now();
    for _ in 0..max_steps {
        sim.step().map_err(|e| chart::failure(&e))?;
        let e = sim.energy().kinetic + sim.energy().elastic;
        if !e.is_finite() || e > 10.0 * e0 {
            return Err("unstable: energy grew tenfold".into());
        }
        let in_contact = sim.contact_count() > 0;
        touched |= in_contact;
        if touched && !in_contact {
            let wall = clock.elapsed().as_secs_f64();
            let v1 = approach(&sim);
            if v1 >= 0.0 {
                return Err("the bodies still approach after the contact".into());
            }
            let end = sim.time() - gap(&sim) / -v1;
            return Ok(Impact {
                restitution: -v1 / v0,
                contact_time: end - start,
                cost: wall / sim.time(),
            });
        }
    }
    Err(if touched {
        "the contact did not end".into()
    } else {
        "no contact".into()
    })
}

/// Two squares face to face, a gap of 1e-7 m apart, approaching at 2·`SPEED`.
fn face_scene<I: Integrator>(
    integrator: I,
) -> Result<SimulationBuilder<Law, NoCohesion, I>, DemError> {
    let k = E_N * SIDE * SIDE;
    let omega0 = (k / (0.5 * mass())).sqrt();
    let law = Composite::new(FengOwen::new(E_N, 2.0 * ZETA * omega0)?, Frictionless);
    let sq = ConvexPolygon::rectangle(SIDE, SIDE)?;
    let x = 0.5 * SIDE + 0.5e-7;
    Ok(Simulation::builder(law)
        .particle(
            Particle::new(
                sq.clone(),
                Pose::from_position(DVec2::new(-x, 0.0)),
                DENSITY,
            )
            .with_velocity(DVec2::new(SPEED, 0.0), 0.0),
        )
        .particle(
            Particle::new(sq, Pose::from_position(DVec2::new(x, 0.0)), DENSITY)
                .with_velocity(DVec2::new(-SPEED, 0.0), 0.0),
        )
        .parallel(false)
        .integrator(integrator))
}

/// A square turned by 45° above a wall, corner first, 1e-7 m above it, falling at `SPEED`.
fn vertex_scene<I: Integrator>(
    integrator: I,
) -> Result<SimulationBuilder<Law, NoCohesion, I>, DemError> {
    let law = Composite::new(FengOwen::new(E_N, 0.0)?, Frictionless);
    let sq = ConvexPolygon::rectangle(SIDE, SIDE)?;
    let y = SIDE / 2f64.sqrt() + 1e-7;
    Ok(Simulation::builder(law)
        .particle(
            Particle::new(
                sq,
                Pose::new(DVec2::new(0.0, y), std::f64::consts::FRAC_PI_4),
                DENSITY,
            )
            .with_velocity(DVec2::new(0.0, -SPEED), 0.0),
        )
        .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y)?)
        .parallel(false)
        .integrator(integrator))
}

/// The lowest point of particle 0 above y = 0.
fn corner_height<S: SimulationView>(s: &S) -> f64 {
    let pose = Pose::new(s.position(0), s.angle(0));
    s.shape(0)
        .vertices()
        .iter()
        .map(|&v| pose.transform_point(v).y)
        .fold(f64::INFINITY, f64::min)
}

/// One row of the impact table, and the chart points it gives.
struct ImpactRow {
    factor: f64,
    dt: f64,
    result: Result<Impact, String>,
}

fn impacts<I: Integrator + Clone>(
    integrator: I,
) -> Result<(f64, Vec<ImpactRow>, f64, Vec<ImpactRow>), DemError> {
    let face = face_scene(integrator.clone())?;
    let face_est = face.stable_dt()?.dt;
    let omega0 = (E_N * SIDE * SIDE / (0.5 * mass())).sqrt();
    let mut face_rows = Vec::new();
    for factor in IMPACT_FACTORS {
        let dt = factor * face_est;
        let sim = face.clone().dt(dt).unchecked_dt().build()?;
        let max = (20.0 * std::f64::consts::PI / omega0 / dt) as u64 + 100;
        let result = impact(
            sim,
            |s| s.position(1).x - s.position(0).x - SIDE,
            |s| s.velocity(0).x - s.velocity(1).x,
            max,
        );
        face_rows.push(ImpactRow { factor, dt, result });
    }
    let vertex = vertex_scene(integrator)?;
    let vertex_est = vertex.stable_dt()?.dt;
    let t_c = vertex_contact_time();
    let mut vertex_rows = Vec::new();
    for factor in IMPACT_FACTORS {
        let dt = factor * vertex_est;
        let sim = vertex.clone().dt(dt).unchecked_dt().build()?;
        let max = (20.0 * t_c / dt) as u64 + 100;
        let result = impact(sim, corner_height, |s| -s.velocity(0).y, max);
        vertex_rows.push(ImpactRow { factor, dt, result });
    }
    Ok((face_est, face_rows, vertex_est, vertex_rows))
}

fn vertex_contact_time() -> f64 {
    let delta_max = (mass() * SPEED * SPEED / E_N).powf(0.25);
    2.0 * delta_max / SPEED * QUARTIC_INTEGRAL
}

/// 100 random polygons on a 10 × 10 grid of 1 cm in a closed box, thrown at 0.5 m/s with
/// spins up to 25 rad/s.
fn pack_scene<I: Integrator>(
    integrator: I,
) -> Result<SimulationBuilder<Law, NoCohesion, I>, DemError> {
    let half = 0.05;
    let b = Simulation::builder(Composite::new(FengOwen::new(2e11, 0.0)?, Frictionless))
        .particles(chart::thrown_polygons(5, 10, half, 0.0045, 0.5, 25.0))
        .parallel(false)
        .integrator(integrator);
    Ok(chart::box_walls(half)?
        .into_iter()
        .fold(b, |b, w| b.wall(w)))
}

/// What one pack run gave: the relative energy change at the end and its largest size.
struct Drift {
    end: f64,
    worst: f64,
    cost: f64,
    per_particle_step: f64,
}

fn pack_run<I: Integrator + Clone>(
    builder: &SimulationBuilder<Law, NoCohesion, I>,
    dt: f64,
    steps: u64,
) -> Result<Result<Drift, String>, DemError> {
    let mut sim = builder.clone().dt(dt).unchecked_dt().build()?;
    let energy = |s: &Simulation<Law, NoCohesion, I>| s.energy().kinetic + s.energy().elastic;
    let e0 = energy(&sim);
    let mut worst = 0.0f64;
    let mut blown = false;
    let clock = Instant::now();
    let run = sim.run(steps, &mut |s: &Simulation<Law, NoCohesion, I>| {
        let d = (energy(s) - e0) / e0;
        worst = worst.max(d.abs());
        if !d.is_finite() || d > 9.0 {
            blown = true;
            Flow::Stop
        } else {
            Flow::Continue
        }
    });
    let wall = clock.elapsed().as_secs_f64();
    if let Err(e) = run {
        return Ok(Err(chart::failure(&e)));
    }
    if blown {
        return Ok(Err("unstable: energy grew tenfold".into()));
    }
    Ok(Ok(Drift {
        end: (energy(&sim) - e0) / e0,
        worst,
        cost: wall / sim.time(),
        per_particle_step: wall / (steps as f64 * sim.particle_count() as f64),
    }))
}

fn main() {
    cli::main_with("chart_integrators", options, run);
}

fn run(o: &Options) -> Result<(), DemError> {
    let (fe, ft) = face_closed_form(ZETA);
    let omega0 = (E_N * SIDE * SIDE / (0.5 * mass())).sqrt();
    let face_tc = ft / omega0;
    let vertex_tc = vertex_contact_time();
    println!(
        "Closed forms: face impact (ζ = {ZETA}) e = {fe:.6}, t_c = {face_tc:.4e} s; \
         vertex impact (undamped) e = 1, t_c = {vertex_tc:.4e} s\n"
    );
    let mut impact_series: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    let names = ["GearPc5", "VelocityVerlet"];
    let gear = impacts(GearPc5::default())?;
    let verlet = impacts(VelocityVerlet)?;
    for (name, (face_est, face_rows, vertex_est, vertex_rows)) in names.iter().zip([gear, verlet]) {
        for (scene, est, rows, e_ref, tc_ref) in [
            ("face", face_est, &face_rows, fe, face_tc),
            ("vertex", vertex_est, &vertex_rows, 1.0, vertex_tc),
        ] {
            println!("{name}, {scene} impact: estimate {est:.3e} s");
            println!(
                "{}",
                chart::header(&[
                    "Δt/estimate",
                    "Δt (s)",
                    "steps per contact",
                    "e",
                    "|Δe|/e",
                    "t_c (s)",
                    "|Δt_c|/t_c",
                    "wall s per simulated s",
                ])
            );
            let (mut pe, mut pt) = (Vec::new(), Vec::new());
            for r in rows.iter() {
                let cells = match &r.result {
                    Ok(m) => {
                        let de = (m.restitution - e_ref).abs() / e_ref;
                        let dt_c = (m.contact_time - tc_ref).abs() / tc_ref;
                        pe.push((m.cost, de));
                        pt.push((m.cost, dt_c));
                        vec![
                            format!("{:.1}", tc_ref / r.dt),
                            format!("{:.6}", m.restitution),
                            chart::cell(de),
                            chart::cell(m.contact_time),
                            chart::cell(dt_c),
                            chart::cell(m.cost),
                        ]
                    }
                    Err(why) => vec![
                        format!("{:.1}", tc_ref / r.dt),
                        why.clone(),
                        "—".into(),
                        "—".into(),
                        "—".into(),
                        "—".into(),
                    ],
                };
                let mut all = vec![format!("{}", r.factor), chart::cell(r.dt)];
                all.extend(cells);
                println!("{}", chart::row(&all));
            }
            println!();
            impact_series.push((format!("{name}, {scene}: e"), pe));
            impact_series.push((format!("{name}, {scene}: t_c"), pt));
        }
    }
    let series: Vec<LogSeries<'_>> = impact_series
        .iter()
        .enumerate()
        .map(|(k, (n, p))| LogSeries {
            name: n,
            points: p,
            color: COLORS[k % COLORS.len()],
        })
        .collect();
    let svg = chart::log_log_plot(
        "Impacts: error against cost (Δt from 0.001 to 4 × estimate)",
        "wall time per simulated second (s)",
        "relative error of e or t_c",
        &series,
        &[
            "face: ζ = 0.1, linear; vertex: undamped, F ∝ δ³",
            "Feng–Owen, 1 cm squares, 0.1 m/s",
            "one machine, one thread",
        ],
    );
    chart::write_figure(&o.out.join("chart_integrators_impact.svg"), &svg)?;

    println!(
        "Undamped Feng–Owen pack, 100 polygons, {} steps per run",
        o.steps
    );
    println!(
        "{}",
        chart::header(&[
            "integrator",
            "Δt/estimate",
            "Δt (s)",
            "simulated (s)",
            "(E_end − E₀)/E₀",
            "max |E − E₀|/E₀",
            "wall s per simulated s",
            "wall s per particle-step",
        ])
    );
    let mut pack_series = Vec::new();
    let gear = pack_scene(GearPc5::default())?;
    let verlet = pack_scene(VelocityVerlet)?;
    let ests = [gear.stable_dt()?.dt, verlet.stable_dt()?.dt];
    for (k, name) in names.iter().enumerate() {
        let mut pts = Vec::new();
        for factor in PACK_FACTORS {
            let dt = factor * ests[k];
            let r = if k == 0 {
                pack_run(&gear, dt, o.steps)?
            } else {
                pack_run(&verlet, dt, o.steps)?
            };
            let cells = match r {
                Ok(d) => {
                    pts.push((d.cost, d.end.abs().max(1e-16)));
                    vec![
                        chart::cell(d.end),
                        chart::cell(d.worst),
                        chart::cell(d.cost),
                        chart::cell(d.per_particle_step),
                    ]
                }
                Err(why) => vec![why, "—".into(), "—".into(), "—".into()],
            };
            let mut all = vec![
                name.to_string(),
                format!("{factor}"),
                chart::cell(dt),
                chart::cell(dt * o.steps as f64),
            ];
            all.extend(cells);
            println!("{}", chart::row(&all));
        }
        pack_series.push((format!("{name}: |E_end − E₀|/E₀"), pts));
    }
    println!(
        "(estimates: Gear {:.3e} s, Verlet {:.3e} s)",
        ests[0], ests[1]
    );
    let series: Vec<LogSeries<'_>> = pack_series
        .iter()
        .enumerate()
        .map(|(k, (n, p))| LogSeries {
            name: n,
            points: p,
            color: COLORS[k],
        })
        .collect();
    let note = format!("{} steps, Δt 0.03–3 × estimate", o.steps);
    let svg = chart::log_log_plot(
        "Undamped Feng–Owen pack: energy drift against cost",
        "wall time per simulated second (s)",
        "|E_end − E₀|/E₀",
        &series,
        &[&note, "100 polygons in a box", "one machine, one thread"],
    );
    chart::write_figure(&o.out.join("chart_integrators_pack.svg"), &svg)?;
    Ok(())
}
