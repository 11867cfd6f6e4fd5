//! The time step at which runs go wrong, measured as a multiple of the library's estimate,
//! for every integrator × normal law × damping level, on a two-body collision and on a
//! dense settled pack.
//!
//! ```text
//! cargo run --release --example stability_table [-- --particles N] [--steps N] [--svg PATH]
//! ```
//!
//! Integrators: `GearPc5`, `GearPc5Damped`, `VelocityVerlet`. Normal laws: Feng–Owen
//! (eq. 7, E_n = 3.5e13 N/m⁴) and Tillemans–Herrmann (eq. 5, E_n = 1e9 Pa, the paper's
//! 100 kN/cm²); the two give a face contact of the mean particle about
//! the same stiffness; friction by eq. 9 (μ_t = 0.5, E_t = 3e8 N/m², see [`friction`]).
//! Damping γ_n = 0, 1e4 and 1e5 1/s (the paper's). Particles: random
//! convex polygons of 5–8 vertices, mean radius 5.6 mm (about 1 cm², the cells of the
//! paper's biaxial test), ρ = 5000 kg/m³.
//!
//! * **collision**: two equal regular hexagons meet face on at 0.1 m/s. A run fails when a
//!   step errs or is not finite, when they pass through each other, or when they leave
//!   with more than 1 % more kinetic energy than they came with.
//! * **pack**: `--particles` (default 2500) polygons poured into a box 40 cm wide under
//!   gravity (100 g, see [`GRAVITY`]) and settled (velocity Verlet, γ_n = 1e5 1/s); each
//!   test
//!   restarts from that state, at rest, with the law, damping and integrator under test,
//!   for `--steps` steps (default 1500). A run fails when a step errs (the reason is
//!   recorded: NaN now, the run guard's reasons once it is on), when the kinetic energy
//!   exceeds 100 times the elastic energy E_el stored in the pack, or when the motion
//!   grows: the kinetic energy of the last quarter of the run exceeds 1 % of E_el and four
//!   times that of the first quarter (growth, not the settling of the restart: the rebuilt
//!   contacts start with empty tangential springs), or when one particle's kinetic energy
//!   exceeds 10 times the largest any particle reaches in the run at 0.5 times the estimate
//!   (a local instability, which the no-pull clamp can keep bounded far below the pack's
//!   total energy: the "bounded nonsense" of issue 14). E_el is the ledger's for eq. 7; eq. 5
//!   has no potential, and there E_el is ½ Σ f·A₀/b̄ over the contacts (b̄ the mean edge of
//!   the pair, A₀/b̄ a depth: the ledger's value for face contacts of eq. 7). For eq. 7 the
//!   table also gives the smallest multiple run at which the ledger's balance (kinetic +
//!   elastic + dissipated − work of gravity) grew by more than 1 % of E_el: energy from
//!   nowhere by the ledger's account (eq. 5's balance drifts by design).
//!
//! Each configuration is run at 0.5, 0.8, 1, 1.2, 1.5, 2, 3, 5, 8, 13, 20 times its
//! own estimate (the collision from 0.05, 0.1, 0.2, 0.3 on) (`SimulationBuilder::stable_dt`, built with `unchecked_dt`) up to the
//! first failure, then bisected between the last good multiple and it (twice for the
//! pack, six times for the collision). It prints the table as Markdown and writes the chart
//! (default `docs/figures/stability_limits.svg`). `docs/stability.md` quotes the table.

mod common;

use common::cli::{self, Args};
use common::pile::{self, DENSITY, RADIUS};
use dem_core::contact::ContactPair;
use dem_core::integrate::GearPc5Damped;
use dem_core::prelude::*;
use dem_core::{SimulationBuilder, StepEstimate};
use dem_plot::{Colour, LineChart, Series};

use std::time::Instant;

struct Options {
    particles: usize,
    steps: u64,
    svg: Option<String>,
}

const USAGE: &str = "usage: stability_table [--particles N] [--steps N] [--svg PATH | --no-svg]";

fn options() -> Result<Options, String> {
    let mut o = Options {
        particles: 2500,
        steps: 1500,
        svg: Some("docs/figures/stability_limits.svg".into()),
    };
    let mut args = Args::new();
    while let Some(flag) = args.flag() {
        match flag.as_str() {
            "--particles" => o.particles = args.parse(&flag)?,
            "--steps" => o.steps = args.parse(&flag)?,
            "--svg" => o.svg = Some(args.value(&flag)?),
            "--no-svg" => o.svg = None,
            other => return Err(cli::unknown(other, USAGE)),
        }
    }
    if o.particles < 2 {
        return Err("--particles must be at least 2".into());
    }
    if o.steps == 0 {
        return Err("--steps must be at least 1".into());
    }
    Ok(o)
}

fn main() {
    cli::main_with("stability_table", options, run);
}

/// Eq. 5 stiffness (Pa): the paper's 100 kN/cm².
const E_TH: f64 = 1e9;
/// Eq. 7 stiffness (N/m⁴): E_TH/(b̄·d_c) for the mean edge b̄ ≈ 5.4 mm and d_c ≈ 5.3 mm,
/// so that a face contact is about as stiff under both laws.
const E_FO: f64 = 3.5e13;
/// The damping levels γ_n (1/s): off, moderate, the paper's.
const DAMPING: [f64; 3] = [0.0, 1e4, 1e5];
/// The multiples of the estimate scanned for the pack, up to the first failure.
const FACTORS: [f64; 11] = [0.5, 0.8, 1.0, 1.2, 1.5, 2.0, 3.0, 5.0, 8.0, 13.0, 20.0];
/// The same for the collision, which is cheap: from further down.
const COLLISION_FACTORS: [f64; 15] = [
    0.05, 0.1, 0.2, 0.3, 0.5, 0.8, 1.0, 1.2, 1.5, 2.0, 3.0, 5.0, 8.0, 13.0, 20.0,
];
/// A pack run fails when a particle's kinetic energy exceeds this many times the largest of
/// any particle in the run at the first multiple (0.5): a local instability, which the
/// no-pull clamp may keep bounded far below the pack's total energy.
const LOCAL_GROWTH: f64 = 10.0;
/// Energy appearing beyond this fraction of the reference energy fails a run.
const ENERGY_TOLERANCE: f64 = 0.01;

/// How a run ended.
#[derive(Clone, Debug)]
enum Verdict {
    Stable,
    /// A step failed or the state ran away; the reason.
    BlownUp(String),
    /// Energy appeared in the collision: the gain, relative to the energy it came with.
    Energy(f64),
    /// The pack's motion grew: its late kinetic energy, relative to the elastic energy.
    Growth(f64),
    /// A particle's kinetic energy grew beyond [`LOCAL_GROWTH`] times the largest of the
    /// run at the first multiple: by how much.
    Local(f64),
}

impl Verdict {
    fn is_stable(&self) -> bool {
        matches!(self, Verdict::Stable)
    }
    fn short(&self) -> String {
        match self {
            Verdict::Stable => "stable".into(),
            Verdict::BlownUp(why) if why.starts_with("guard:") => why.clone(),
            Verdict::BlownUp(why) => format!("blow-up ({why})"),
            Verdict::Energy(e) => format!("energy +{:.0} %", 100.0 * e),
            Verdict::Growth(e) => format!("growth to {e:.1e} E_el"),
            Verdict::Local(r) => format!("a particle's energy ×{r:.0e}"),
        }
    }
}

/// The largest multiple of the estimate that passed and the first that failed.
#[derive(Clone, Debug)]
struct Limit {
    estimate: StepEstimate,
    stable: Option<f64>,
    failed: Option<(f64, Verdict)>,
    /// The smallest multiple run at which the ledger's balance grew by more than
    /// [`ENERGY_TOLERANCE`] of the elastic energy (eq. 7 packs only).
    ledger: Option<f64>,
}

impl Limit {
    /// The cell of the table: "1.23 (blow-up …)".
    fn cell(&self) -> String {
        match (&self.stable, &self.failed) {
            (Some(s), Some((_, v))) => format!("{s:.2} ({})", v.short()),
            (None, Some((f, v))) => format!("< {f} ({})", v.short()),
            (Some(s), None) => format!("≥ {s}"),
            (None, None) => "—".into(),
        }
    }
    /// The multiple plotted: the largest stable one (the scan's top when nothing failed).
    fn value(&self) -> f64 {
        self.stable.unwrap_or(0.0)
    }
}

/// Scans `factors` with `test` up to the first failure, then bisects `refine` times.
fn scan(
    estimate: StepEstimate,
    factors: &[f64],
    refine: usize,
    mut test: impl FnMut(f64) -> Verdict,
) -> Limit {
    let mut stable = None;
    let mut failed = None;
    for &f in factors {
        let v = test(f);
        if v.is_stable() {
            stable = Some(f);
        } else {
            failed = Some((f, v));
            break;
        }
    }
    if let (Some(mut lo), Some((mut hi, mut why))) = (stable, failed.clone()) {
        for _ in 0..refine {
            let mid = 0.5 * (lo + hi);
            let v = test(mid);
            if v.is_stable() {
                lo = mid;
            } else {
                (hi, why) = (mid, v);
            }
        }
        stable = Some(lo);
        failed = Some((hi, why));
    }
    Limit {
        estimate,
        stable,
        failed,
        ledger: None,
    }
}

/// The two normal laws, by their equation in the paper.
#[derive(Clone, Copy, Debug)]
enum LawKind {
    FengOwen,
    TillemansHerrmann,
}

impl LawKind {
    fn label(self) -> &'static str {
        match self {
            LawKind::FengOwen => "eq. 7 (Feng–Owen)",
            LawKind::TillemansHerrmann => "eq. 5 (Tillemans–Herrmann)",
        }
    }
}

fn feng_owen(gamma: f64) -> Result<Composite<FengOwen, CoulombSpring>, DemError> {
    Ok(Composite::new(FengOwen::new(E_FO, gamma)?, friction()?))
}

/// Eq. 9 with μ_t = 0.5 and E_t = 3e8 N/m², about a third of the normal stiffness: the
/// pile comes to rest (eq. 8 or no friction would let it creep).
fn friction() -> Result<CoulombSpring, DemError> {
    Ok(CoulombSpring::new(3e8, 0.5)?)
}

fn tillemans_herrmann(gamma: f64) -> Result<Composite<TillemansHerrmann, CoulombSpring>, DemError> {
    Ok(Composite::new(
        TillemansHerrmann::new(E_TH, gamma)?,
        friction()?,
    ))
}

/// Mean edge length of `shape`.
fn mean_edge(shape: &ConvexPolygon) -> f64 {
    let v = shape.vertices();
    let n = v.len();
    (0..n)
        .map(|k| (v[(k + 1) % n] - v[k]).length())
        .sum::<f64>()
        / n as f64
}

/// ½ Σ f·A₀/b̄ over the contacts: the elastic energy of face contacts of eq. 7
/// (W = ½E_nA₀², f = E_nA₀b₀), and a measure of it for eq. 5.
fn stored_energy<S: SimulationView>(sim: &S) -> f64 {
    sim.contacts()
        .iter()
        .map(|c| {
            let b = match c.pair {
                ContactPair::Particles(i, j) => {
                    0.5 * (mean_edge(sim.shape(i as usize)) + mean_edge(sim.shape(j as usize)))
                }
                ContactPair::Wall { particle, .. } => mean_edge(sim.shape(particle as usize)),
            };
            0.5 * c.force.length() * c.overlap_area / b
        })
        .sum()
}

/// A pack run from `base` at `dt` for `steps` steps: its verdict and the largest growth of
/// the ledger's balance, relative to `reference` (the stored elastic energy), when the
/// ledger holds the elastic energy (`booked`: eq. 7).
///
/// The run fails when a step errs, when the energies are not finite, when the kinetic
/// energy exceeds 100 `reference`, when the motion grows (the kinetic energy of the last
/// quarter of the run exceeds [`ENERGY_TOLERANCE`] of `reference` and four times that of
/// the first quarter: not the settling after the restart), or when a particle's kinetic
/// energy exceeds [`LOCAL_GROWTH`] times `local`. Also returned: the largest kinetic
/// energy of a particle over the run.
fn pack_run<C: ContactLaw + Clone, I: Integrator>(
    base: &Simulation<C, NoCohesion, I>,
    dt: f64,
    steps: u64,
    reference: f64,
    booked: bool,
    local: Option<f64>,
) -> (Verdict, f64, f64) {
    let mut sim = base.clone();
    if let Err(e) = sim.set_dt(dt) {
        return (Verdict::BlownUp(e.to_string()), 0.0, 0.0);
    }
    let mut fastest = 0.0f64;
    let mut ledger = 0.0f64;
    let start = sim.energy().balance();
    let mut verdict = Verdict::Stable;
    // Largest kinetic energy in the first and in the last quarter of the run.
    let (mut early, mut late) = (0.0f64, 0.0f64);
    let first = base.step_count();
    let observed = sim.run(
        steps,
        &mut Every::new(10, |s: &Simulation<C, NoCohesion, I>| {
            let e = s.energy();
            if !e.kinetic.is_finite() || !e.balance().is_finite() {
                verdict = Verdict::BlownUp("not finite".into());
                return Flow::Stop;
            }
            if e.kinetic > 100.0 * reference {
                verdict = Verdict::BlownUp(format!(
                    "kinetic {:.0e} × E_el at step {}",
                    e.kinetic / reference,
                    s.step_count() - first
                ));
                return Flow::Stop;
            }
            let k = s.step_count() - first;
            if k <= steps / 4 {
                early = early.max(e.kinetic);
            } else if k > 3 * steps / 4 {
                late = late.max(e.kinetic);
            }
            if booked {
                ledger = ledger.max((e.balance() - start) / reference);
            }
            let most = (0..s.particle_count())
                .map(|i| {
                    let (v, w) = (s.velocity(i), s.angular_velocity(i));
                    0.5 * (s.mass(i) * v.length_squared() + s.inertia(i) * w * w)
                })
                .fold(0.0, f64::max);
            fastest = fastest.max(most);
            if let Some(r) = local
                && most > LOCAL_GROWTH * r
            {
                verdict = Verdict::Local(most / r);
                return Flow::Stop;
            }
            Flow::Continue
        }),
    );
    if verdict.is_stable() && late > ENERGY_TOLERANCE * reference && late > 4.0 * early {
        verdict = Verdict::Growth(late / reference);
    }
    let verdict = match observed {
        Err(e) => Verdict::BlownUp(failed(&e, sim.step_count() - first)),
        Ok(_) => verdict,
    };
    (verdict, ledger, fastest)
}

/// The pack test of one configuration.
fn pack_limit<C: ContactLaw + Clone, I: Integrator>(
    law: C,
    integrator: I,
    settled: &[Particle],
    steps: u64,
) -> Result<Limit, DemError> {
    let builder = pile::builder(law, settled)?.integrator(integrator);
    let estimate = builder.stable_dt()?;
    let base = builder.dt(estimate.dt).unchecked_dt().build()?;
    let booked = base.energy().elastic > 0.0;
    let reference = if booked {
        base.energy().elastic
    } else {
        stored_energy(&base)
    };
    let mut ledger: Option<f64> = None;
    // The run at the first multiple sets the reference for the particles' kinetic energy.
    let first = pack_run(
        &base,
        FACTORS[0] * estimate.dt,
        steps,
        reference,
        booked,
        None,
    );
    let local = (first.2 > 0.0).then_some(first.2);
    let mut limit = scan(estimate, &FACTORS, 2, |f| {
        let (verdict, created, _) = if f == FACTORS[0] {
            first.clone()
        } else {
            pack_run(&base, f * estimate.dt, steps, reference, booked, local)
        };
        if created > ENERGY_TOLERANCE {
            ledger = Some(ledger.map_or(f, |l: f64| l.min(f)));
        }
        verdict
    });
    limit.ledger = ledger;
    Ok(limit)
}

/// The table's text for a run that ended in `e` at `step` (counted from the run's start):
/// for a run guard trip its reason and step, else the error.
fn failed(e: &DemError, step: u64) -> String {
    match e {
        DemError::Guard(trip) => match trip.reason {
            dem_core::TripReason::EnergyWithoutSource { .. } => {
                format!("guard: energy without a source at step {step}")
            }
            other => format!("guard: {other} at step {step}"),
        },
        other => format!("Err at step {step}: {other}"),
    }
}

/// The collision of two hexagons face on: the builder, their relative speed 0.1 m/s.
fn collision_builder<C: ContactLaw + Clone>(law: C) -> Result<SimulationBuilder<C>, DemError> {
    let hex = ConvexPolygon::regular(6, RADIUS)?;
    // Flat sides facing along x: the regular hexagon has a vertex on +x, so turn it by 30°.
    let turn = std::f64::consts::PI / 6.0;
    let half_gap = 0.5 * RADIUS * 3f64.sqrt() + 1e-5;
    Ok(Simulation::builder(law)
        .particle(
            Particle::new(
                hex.clone(),
                Pose::new(DVec2::new(-half_gap, 0.0), turn),
                DENSITY,
            )
            .with_velocity(DVec2::new(0.05, 0.0), 0.0),
        )
        .particle(
            Particle::new(hex, Pose::new(DVec2::new(half_gap, 0.0), turn), DENSITY)
                .with_velocity(DVec2::new(-0.05, 0.0), 0.0),
        ))
}

/// One collision at `dt`: run until the pair has touched and come apart.
fn collision_run<C: ContactLaw + Clone, I: Integrator>(
    builder: &SimulationBuilder<C, NoCohesion, I>,
    dt: f64,
) -> Verdict {
    let mut sim = match builder.clone().dt(dt).unchecked_dt().build() {
        Ok(s) => s,
        Err(e) => return Verdict::BlownUp(e.to_string()),
    };
    let before = sim.energy().kinetic;
    let mut touched = false;
    // The contact lasts about π/ω ≈ 5e-5 s: far fewer than this many steps at any Δt here.
    for _ in 0..200_000 {
        if let Err(e) = sim.step() {
            return Verdict::BlownUp(failed(&e, sim.step_count()));
        }
        let contact = sim.contact_count() > 0;
        touched |= contact;
        if !sim.energy().kinetic.is_finite() {
            return Verdict::BlownUp("not finite".into());
        }
        if sim.position(0).x > sim.position(1).x {
            return Verdict::BlownUp("passed through each other".into());
        }
        if touched && !contact {
            let apart = sim.velocity(1).x - sim.velocity(0).x;
            if apart <= 0.0 {
                return Verdict::BlownUp("did not rebound".into());
            }
            let created = sim.energy().kinetic / before - 1.0;
            return if created > ENERGY_TOLERANCE {
                Verdict::Energy(created)
            } else {
                Verdict::Stable
            };
        }
    }
    Verdict::BlownUp("still in contact".into())
}

fn collision_limit<C: ContactLaw + Clone, I: Integrator>(
    law: C,
    integrator: I,
) -> Result<Limit, DemError> {
    let builder = collision_builder(law)?.integrator(integrator);
    let estimate = builder.stable_dt()?;
    Ok(scan(estimate, &COLLISION_FACTORS, 6, |f| {
        collision_run(&builder, f * estimate.dt)
    }))
}

/// A curve of the chart: its name, points and colour.
type Curve = (String, Vec<(f64, f64)>, &'static str);

/// One row of the table: a configuration and its two limits.
struct Row {
    integrator: &'static str,
    law: LawKind,
    gamma: f64,
    collision: Limit,
    pack: Limit,
}

/// Both tests for every damping level and integrator of one law.
fn rows_for<N: NormalLaw + Clone + std::fmt::Debug>(
    kind: LawKind,
    make: fn(f64) -> Result<Composite<N, CoulombSpring>, DemError>,
    o: &Options,
    rows: &mut Vec<Row>,
) -> Result<(), DemError>
where
    Composite<N, CoulombSpring>: ContactLaw + Clone,
{
    println!("{}: settling {} polygons", kind.label(), o.particles);
    let settled = pile::settle(make(1e5)?, o.particles)?;
    for gamma in DAMPING {
        let law = make(gamma)?;
        let mut push = |integrator: &'static str, collision: Limit, pack: Limit| {
            println!(
                "  γ_n = {gamma:.0e} 1/s, {integrator}: estimate {:.3e} s (ω = {:.2e}, γ = {:.2e} 1/s); collision {}, pack {}, ledger +1 % from {:?}",
                pack.estimate.dt,
                pack.estimate.omega,
                pack.estimate.damping_rate,
                collision.cell(),
                pack.cell(),
                pack.ledger
            );
            rows.push(Row {
                integrator,
                law: kind,
                gamma,
                collision,
                pack,
            });
        };
        push(
            "GearPc5",
            collision_limit(law.clone(), GearPc5::new())?,
            pack_limit(law.clone(), GearPc5::new(), &settled, o.steps)?,
        );
        push(
            "GearPc5Damped",
            collision_limit(law.clone(), GearPc5Damped)?,
            pack_limit(law.clone(), GearPc5Damped, &settled, o.steps)?,
        );
        push(
            "VelocityVerlet",
            collision_limit(law.clone(), VelocityVerlet)?,
            pack_limit(law, VelocityVerlet, &settled, o.steps)?,
        );
    }
    Ok(())
}

fn run(o: &Options) -> Result<(), DemError> {
    let started = Instant::now();
    let mut rows = Vec::new();
    rows_for(LawKind::FengOwen, feng_owen, o, &mut rows)?;
    rows_for(LawKind::TillemansHerrmann, tillemans_herrmann, o, &mut rows)?;

    println!(
        "\nLargest stable Δt as a multiple of the estimate (first failure in brackets); pack of {} polygons, {} steps per run:\n",
        o.particles, o.steps
    );
    println!(
        "| integrator | normal law | γ_n (1/s) | collision: estimate (s) | collision: limit / estimate | pack: estimate (s) | pack: limit / estimate | pack: ledger +1 % from |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- |");
    for r in &rows {
        let ledger = match (r.law, r.pack.ledger) {
            (LawKind::TillemansHerrmann, _) => "n/a".to_string(),
            (_, Some(f)) => format!("{f:.2}"),
            (_, None) => "—".to_string(),
        };
        println!(
            "| {} | {} | {:.0e} | {:.3e} | {} | {:.3e} | {} | {ledger} |",
            r.integrator,
            r.law.label(),
            r.gamma,
            r.collision.estimate.dt,
            r.collision.cell(),
            r.pack.estimate.dt,
            r.pack.cell()
        );
    }
    println!(
        "\n{:.0} s wall ({} threads available)",
        started.elapsed().as_secs_f64(),
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );

    if let Some(path) = &o.svg {
        // x: 1–3 eq. 7 with γ_n = 0, 1e4, 1e5; 4–6 the same for eq. 5.
        // One hue per integrator: dark for the pack, light for the collision.
        let colors = [
            ["#1f4e99", "#8fb3e8"],
            ["#b2182b", "#f4a582"],
            ["#1b7837", "#a6dba0"],
        ];
        let names = ["GearPc5", "GearPc5Damped", "VelocityVerlet"];
        let mut curves: Vec<Curve> = Vec::new();
        for (k, name) in names.iter().enumerate() {
            for (shade, (scene, pick)) in [
                ("pack", (|r: &Row| r.pack.value()) as fn(&Row) -> f64),
                ("collision", |r: &Row| r.collision.value()),
            ]
            .into_iter()
            .enumerate()
            {
                let points: Vec<(f64, f64)> = rows
                    .iter()
                    .filter(|r| r.integrator == *name)
                    .enumerate()
                    .map(|(x, r)| (x as f64 + 1.0, pick(r)))
                    .collect();
                curves.push((format!("{name}, {scene}"), points, colors[k][shade]));
            }
        }
        let mut chart = LineChart::new(
            "Largest stable Δt / estimate",
            "1–3: eq. 7, γn = 0, 1e4, 1e5 1/s; 4–6: eq. 5, the same",
            "Δt / estimate",
        );
        chart.series = curves
            .into_iter()
            .map(|(name, points, color)| {
                Series::new(name, points).colour(Colour::from_hex(color).unwrap_or(Colour::BLACK))
            })
            .collect();
        dem_plot::write_line_chart(path, &chart)?;
        println!("chart written to {path}");
    }
    Ok(())
}
