//! Speed against accuracy of the three bond models of Section 4 on one fracture test: a
//! bonded bar pulled apart in tension.
//!
//! ```text
//! cargo run --release --example chart_cohesion [-- --out DIR]
//! ```
//!
//! The bar: 6 × 2 squares of 1 cm (1 m thick), every shared edge bonded; the left column
//! is fixed, the right column moves to the right at a constant speed. The bonds across the
//! bar are in series, two side by side, and pure tension loads each alike, so the closed
//! forms of one bond hold for the bar: the peak load is 2 × (strength × bond area) and the
//! energy dissipated when one cross-section has failed is 2 × the energy one bond
//! dissipates in failing:
//!
//! * `BrittleBeam` (the L-shape's beams, E = 10 GPa, ε_max = 0.03): peak E·A·ε_max; it
//!   breaks at the peak and the energy it then held, ½(E·A/L)(ε_max·L)², is booked as
//!   dissipated;
//! * `DamageBeam` (the glued nuts' glue, E = 0.28 MPa, ε₀ = 1.1e-3, ε_m = 0.23): peak
//!   E·A·ε₀, then the stress falls linearly to zero at ε_m (eq. 15): ½·E·A·ε₀·ε_m·L;
//! * `SofteningInterface` (the concrete matrix, f_t = 0.4 MPa, G_f = 49.96 J/m²): peak
//!   f_t·A, dissipation G_f·A.
//!
//! The knob is the loading rate: the platen covers the elongation of a complete failure
//! (the elastic stretch of the five cross-sections at the peak plus the failing one's
//! opening to zero force) in N steps, N from 1000 to 300 000; a fast pull is cheap, but
//! the bar's inertia adds to the peak and its undamped vibration to the damage. The error
//! is the relative difference from the closed forms above. Contacts: Feng–Owen, soft
//! (E_n = 1e8 Pa), no damping; velocity Verlet at half each scene's estimate
//! (`SimulationBuilder::stable_dt`), one thread. Cost is the wall time of the test until
//! the cross-section has failed (std::time::Instant, one machine's timing). A step that
//! returns `Err` (a trip of the run guard, on by default, or a non-finite state) is
//! reported as unstable. Prints Markdown tables; writes
//! `chart_cohesion.svg` to `--out` (default `docs/figures`).

mod common;

use common::chart::{self, COLORS, LogSeries};
use common::cli::{self, Args};
use dem_core::cohesion::{
    BondGeometry, BrittleBeam, BrittleBeamParameters, DamageBeam, DamageBeamParameters,
    InterfaceParameters, SofteningInterface,
};
use dem_core::prelude::*;
use std::path::PathBuf;
use std::time::Instant;

const H: f64 = 0.01;
const COLS: usize = 6;
const ROWS: usize = 2;
const DENSITY: f64 = 2500.0;
/// Steps for the whole elongation to failure.
const STEPS: [u64; 6] = [1_000, 3_000, 10_000, 30_000, 100_000, 300_000];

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
            other => return Err(cli::unknown(other, "usage: chart_cohesion [--out DIR]")),
        }
    }
    Ok(o)
}

fn index(c: usize, r: usize) -> u32 {
    (r * COLS + c) as u32
}

fn centre(c: usize, r: usize) -> DVec2 {
    DVec2::new((c as f64 + 0.5) * H, (r as f64 + 0.5) * H)
}

/// Bonds as the builder takes them: pair and bond.
type BondList<M> = Vec<([u32; 2], <M as CohesionModel>::Bond)>;

/// Every shared edge of the bar, bonded by `model`, sorted by pair.
fn bar_bonds<M: CohesionModel>(model: &M) -> Result<BondList<M>, DemError> {
    let mut bonds = Vec::new();
    for r in 0..ROWS {
        for c in 0..COLS {
            let x = (c as f64 + 1.0) * H;
            let y = (r as f64 + 1.0) * H;
            if c + 1 < COLS {
                let g = BondGeometry {
                    centres: [centre(c, r), centre(c + 1, r)],
                    angles: [0.0, 0.0],
                    edge: [DVec2::new(x, y - H), DVec2::new(x, y)],
                    thickness: 1.0,
                };
                bonds.push(([index(c, r), index(c + 1, r)], model.bond(&g)?));
            }
            if r + 1 < ROWS {
                let g = BondGeometry {
                    centres: [centre(c, r), centre(c, r + 1)],
                    angles: [0.0, 0.0],
                    edge: [DVec2::new(x - H, y), DVec2::new(x, y)],
                    thickness: 1.0,
                };
                bonds.push(([index(c, r), index(c, r + 1)], model.bond(&g)?));
            }
        }
    }
    bonds.sort_by_key(|b| b.0);
    Ok(bonds)
}

/// A model with its closed forms for one bond of area A = H·1 m: peak force, energy
/// dissipated, elongation of one bond at the peak and from there to failure.
struct Case<M> {
    name: &'static str,
    model: M,
    peak: f64,
    dissipated: f64,
    at_peak: f64,
    to_failure: f64,
}

/// What one pull gave.
struct Pull {
    peak: f64,
    dissipated: f64,
    wall: f64,
    per_particle_step: f64,
    steps: u64,
    dt: f64,
}

/// Pulls the bar so that the whole elongation to failure takes `steps` steps.
fn pull<M: CohesionModel + Clone>(
    case: &Case<M>,
    steps: u64,
) -> Result<Result<Pull, String>, DemError> {
    let right: Vec<u32> = (0..ROWS).map(|r| index(COLS - 1, r)).collect();
    let left: Vec<u32> = (0..ROWS).map(|r| index(0, r)).collect();
    let sections = (COLS - 1) as f64;
    let elongation = sections * case.at_peak + case.to_failure;
    let particles: Vec<Particle> = (0..ROWS)
        .flat_map(|r| (0..COLS).map(move |c| (c, r)))
        .map(|(c, r)| -> Result<Particle, DemError> {
            Ok(Particle::new(
                ConvexPolygon::rectangle(H, H)?,
                Pose::from_position(centre(c, r)),
                DENSITY,
            ))
        })
        .collect::<Result<_, _>>()?;
    let builder = Simulation::builder(Composite::new(FengOwen::new(1e8, 0.0)?, Frictionless))
        .particles(particles)
        .cohesion(case.model.clone(), bar_bonds(&case.model)?)
        .motion(&left, Motion::Fixed)
        .parallel(false)
        .integrator(VelocityVerlet);
    let dt = 0.5 * builder.stable_dt()?.dt;
    let speed = elongation / (steps as f64 * dt);
    let mut sim = builder
        .motion(
            &right,
            Motion::Prescribed {
                velocity: DVec2::new(speed, 0.0),
                angular_velocity: 0.0,
            },
        )
        .dt(dt)
        .build()?;
    let mut peak = 0.0f64;
    let clock = Instant::now();
    let limit = 3 * steps + 1000;
    for _ in 0..limit {
        if let Err(e) = sim.step() {
            return Ok(Err(chart::failure(&e)));
        }
        let load: f64 = right.iter().map(|&i| -sim.force(i as usize).x).sum();
        peak = peak.max(load);
        if sim.broken_bond_count() >= ROWS as u64 {
            let wall = clock.elapsed().as_secs_f64();
            let n = sim.step_count();
            return Ok(Ok(Pull {
                peak,
                dissipated: sim.energy().bond_dissipation,
                wall,
                per_particle_step: wall / (n as f64 * sim.particle_count() as f64),
                steps: n,
                dt,
            }));
        }
    }
    Ok(Err(format!("no cross-section failed in {limit} steps")))
}

/// Runs `case` at every loading rate, prints its rows and returns the chart points of the
/// peak's and the dissipation's errors.
fn study<M: CohesionModel + Clone>(case: &Case<M>) -> Result<[Vec<(f64, f64)>; 2], DemError> {
    let (peak, dissipated) = (ROWS as f64 * case.peak, ROWS as f64 * case.dissipated);
    let mut points = [Vec::new(), Vec::new()];
    for n in STEPS {
        let cells = match pull(case, n)? {
            Ok(p) => {
                let ep = (p.peak - peak).abs() / peak;
                let ed = (p.dissipated - dissipated).abs() / dissipated;
                points[0].push((p.wall, ep));
                points[1].push((p.wall, ed));
                vec![
                    chart::cell(p.dt),
                    format!("{}", p.steps),
                    chart::cell(p.peak),
                    chart::cell(ep),
                    chart::cell(p.dissipated),
                    chart::cell(ed),
                    chart::cell(p.wall),
                    chart::cell(p.per_particle_step),
                ]
            }
            Err(why) => vec![
                why,
                "—".into(),
                "—".into(),
                "—".into(),
                "—".into(),
                "—".into(),
                "—".into(),
            ],
        };
        let mut all = vec![case.name.to_string(), format!("{n}")];
        all.extend(cells);
        println!("{}", chart::row(&all));
    }
    println!(
        "({}: closed forms peak {peak:.4e} N, dissipated {dissipated:.4e} J)",
        case.name
    );
    Ok(points)
}

fn main() {
    cli::main_with("chart_cohesion", options, run);
}

fn run(o: &Options) -> Result<(), DemError> {
    let area = H * 1.0;
    let brittle = BrittleBeamParameters::l_shape();
    let (e_b, eps_max) = (brittle.elasticity().youngs_modulus(), brittle.max_strain());
    let damage = DamageBeamParameters::glued_nuts();
    let (e_d, e0, em) = (
        damage.elasticity().youngs_modulus(),
        damage.damage_strain(),
        damage.failure_strain(),
    );
    let interface = InterfaceParameters::concrete_matrix();
    let s = interface.spec();
    println!(
        "Bar of {COLS} × {ROWS} bonded 1 cm squares pulled apart; N = steps for the elongation to failure"
    );
    println!(
        "{}",
        chart::header(&[
            "model",
            "N",
            "Δt (s)",
            "steps run",
            "peak load (N)",
            "|Δ peak|/peak",
            "dissipated (J)",
            "|Δ W|/W",
            "wall s (test)",
            "wall s per particle-step",
        ])
    );
    let mut series: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    let [p, d] = study(&Case {
        name: "BrittleBeam",
        model: BrittleBeam::new(brittle),
        peak: e_b * area * eps_max,
        dissipated: 0.5 * e_b * area / H * (eps_max * H).powi(2),
        at_peak: eps_max * H,
        to_failure: 0.0,
    })?;
    series.push(("BrittleBeam: peak".into(), p));
    series.push(("BrittleBeam: dissipated".into(), d));
    let [p, d] = study(&Case {
        name: "DamageBeam",
        model: DamageBeam::new(damage),
        peak: e_d * area * e0,
        dissipated: 0.5 * e_d * area * e0 * em * H,
        at_peak: e0 * H,
        to_failure: (em - e0) * H,
    })?;
    series.push(("DamageBeam: peak".into(), p));
    series.push(("DamageBeam: dissipated".into(), d));
    let [p, d] = study(&Case {
        name: "SofteningInterface",
        model: SofteningInterface::new(interface),
        peak: s.tensile_strength * area,
        dissipated: s.normal_fracture_energy * area,
        at_peak: s.tensile_strength / s.normal_stiffness,
        to_failure: 2.0 * s.normal_fracture_energy / s.tensile_strength,
    })?;
    series.push(("SofteningInterface: peak".into(), p));
    series.push(("SofteningInterface: dissipated".into(), d));
    let drawn: Vec<LogSeries<'_>> = series
        .iter()
        .enumerate()
        .map(|(k, (n, p))| LogSeries {
            name: n,
            points: p,
            color: COLORS[k % COLORS.len()],
        })
        .collect();
    let svg = chart::log_log_plot(
        "Bonded bar in tension: error against cost",
        "wall time of the test (s)",
        "relative error against the closed form",
        &drawn,
        &[
            "6 × 2 squares of 1 cm, loading in 1e3–3e5 steps",
            "velocity Verlet at 0.5 × estimate",
            "one machine, one thread",
        ],
    );
    chart::write_figure(&o.out.join("chart_cohesion.svg"), &svg)?;
    Ok(())
}
