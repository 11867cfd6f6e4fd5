//! Uniaxial compression of the cohesive model material of Section 6.2.2 (Figs. 26 and 27):
//! 22 hexagonal steel nuts glued together, the glue modelled by the beam with damage
//! (Section 4.2), the upper row pushed down slowly until the glue has failed.
//!
//! ```text
//! cargo run --release --example glued_nuts [-- options]
//!   --speed V          speed of the upper row in m/s (default 3.3e-5, the paper's)
//!   --displacement D   stop at this displacement of the upper row in m (default 0.004)
//!   --damping G        normal contact damping γ_n in 1/s (default 0)
//!   --damage-strain E0 ε₀ of the glue (default 1.1e-3, the paper's)
//!   --failure-strain EM ε_m of the glue (default 0.23, the paper's)
//!   --study            the parameter study of Section 6.2.2 instead of one run: ε₀ and
//!                      ε_m each varied alone (see below)
//!   --gear             the paper's Gear predictor–corrector (`GearPc5Damped`) instead of
//!                      velocity Verlet
//!   --unchecked-dt     build past the step check (the paper's Δt is beyond Gear's
//!                      estimate; the run guard stays on)
//!   --out DIR          output folder (default out/glued_nuts)
//! ```
//!
//! Specimen: `glued_nut_specimen` — 22 M8 nuts (13 mm across flats), approximated as
//! solid sharp-edged hexagons in five touching rows of 4, 5, 4, 5, 4, 6.5 cm × 6.0 cm,
//! each 6.5 mm thick (an M8 nut's height: the thickness t of particles, contacts and
//! beams, so that forces come out in newtons).
//!
//! Data of the paper in SI: ρ = 3.3 g/cm³ = 3300 kg/m³; glue beams E = 28 N/cm² =
//! 2.8e5 Pa (G = E/2.4, ν = 0.2, which the paper does not give), ε₀ = 1.1e-3,
//! ε_m = 0.23 (eqs. 14–16); Δt = 1e-4 s; the upper row moves down at
//! v̂₂ = −3.3e-5 m/s, its other degrees of freedom free. The paper does not name the
//! contact law of this test; we take that of the loose nuts (Section 6.1.2): eq. 7 with
//! E_n = 1.0e2 N/cm⁴ = 1e10 N/m⁴ and eq. 9 with E_t = 2.9e2 N/cm² = 2.9e6 Pa,
//! μ_t = 0.29, no damping. The glass panes' friction is neglected, as in the paper: no
//! background plate. The lower row is held in the vertical direction, free sideways and
//! in rotation like the upper row (a floor wall would carry the load on the lower nuts'
//! corners: the rows are of pointy-top hexagons, and a corner pressed into a wall gives a
//! Feng–Owen force growing with the cube of the indentation). Gravity is left out: a nut weighs more than its glue beams carry at the
//! onset of damage (ρ·A·t·g ≈ 0.031 N against E·ε₀·h·t ≈ 0.015 N), so in the model the
//! specimen would crack under its own weight. The paper's glue data must be meant for the
//! load, not for the weight.
//!
//! The run stops when the load has fallen below 1 % of its peak (the glue has failed) or at
//! the displacement asked for. It writes `load_displacement.csv` (time, displacement of
//! the upper row, the force on it and on the lower row, damaged and broken beams, kinetic
//! energy), `load_displacement.svg` (Fig. 27), `beams.csv` (every intact beam at the end:
//! pair, direction, damage), and pictures of the specimen with each intact beam drawn
//! between the centres it joins, coloured by its damage (Fig. 26b):
//! `specimen_undeformed.svg`, `specimen_peak.svg` (just past the peak load),
//! `specimen_softening.svg` (the load fallen to half the peak), `specimen_failed.svg`.
//!
//! With `--study` it runs the paper's parameter study instead: "a higher ε₀ leads to a
//! higher failure load and a steeper descent, a higher ε_m increases the dissipated energy
//! without changing the peak". ε₀ takes ½, 1, 2 and 4 times the paper's value at the
//! paper's ε_m, then ε_m ½, 1 and 2 times the paper's at the paper's ε₀, each run until the
//! glue has failed (up to 12 mm). It prints a table (peak load, displacement at the peak,
//! the descent's secant slope from the peak to half of it, the energy the glue dissipated,
//! the work of the upper row) and writes `study.csv`, `study_damage_strain.svg` and
//! `study_failure_strain.svg` (the load–displacement curves of each sweep).

mod common;

use common::cli::{self, Args};
use common::glued_nuts::{DT, GluedNuts, Law, glued_nuts, push};
use dem_core::cohesion::{DamageBeam, DamageBeamParameters};
use dem_core::integrate::GearPc5Damped;
use dem_core::prelude::*;
use dem_plot::{Colour, LineChart, Segment, Series, SpecimenPlot};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

struct Options {
    speed: f64,
    displacement: f64,
    damping: f64,
    damage_strain: f64,
    failure_strain: f64,
    study: bool,
    gear: bool,
    unchecked_dt: bool,
    out: PathBuf,
}

fn options() -> Result<Options, String> {
    let mut o = Options {
        speed: 3.3e-5,
        displacement: 0.004,
        damping: 0.0,
        damage_strain: DamageBeamParameters::glued_nuts().damage_strain(),
        failure_strain: DamageBeamParameters::glued_nuts().failure_strain(),
        study: false,
        gear: false,
        unchecked_dt: false,
        out: PathBuf::from("out/glued_nuts"),
    };
    let mut args = Args::new();
    while let Some(flag) = args.flag() {
        match flag.as_str() {
            "--speed" => o.speed = args.positive(&flag)?,
            "--displacement" => o.displacement = args.positive(&flag)?,
            "--damping" => o.damping = args.non_negative(&flag)?,
            "--damage-strain" => o.damage_strain = args.positive(&flag)?,
            "--failure-strain" => o.failure_strain = args.positive(&flag)?,
            "--study" => o.study = true,
            "--gear" => o.gear = true,
            "--unchecked-dt" => o.unchecked_dt = true,
            "--out" => o.out = PathBuf::from(args.value(&flag)?),
            other => {
                return Err(cli::unknown(
                    other,
                    "usage: glued_nuts [--speed V] [--displacement D] [--damping G] \
                     [--damage-strain E0] [--failure-strain EM] [--study] [--gear] [--unchecked-dt] [--out DIR]",
                ));
            }
        }
    }
    Ok(o)
}

/// Time over which the upper row's speed ramps up (s).
const RAMP_TIME: f64 = 0.1;

type Sim<I> = Simulation<Law, DamageBeam, I>;

/// One row of the load–displacement record.
#[derive(Clone, Copy, Default)]
struct Record {
    time: f64,
    displacement: f64,
    load: f64,
    floor: f64,
    damaged: usize,
    broken: u64,
}

fn main() {
    cli::main_with("glued_nuts", options, run);
}

fn run(o: &Options) -> Result<(), DemError> {
    std::fs::create_dir_all(&o.out)?;
    if o.study {
        return study(o);
    }
    let glue = DamageBeamParameters::new(
        DamageBeamParameters::glued_nuts().elasticity(),
        o.damage_strain,
        o.failure_strain,
    )?;
    simulate(o, glue, o.displacement, Some(&o.out)).map(|_| ())
}

/// What one run found.
struct Outcome {
    records: Vec<Record>,
    peak: Record,
    /// Energy dissipated by the glue's damage and by its breaking (J).
    dissipated: f64,
    /// Work done by the upper row (J).
    work: f64,
}

/// One compression with the glue `glue`, up to `displacement` or until the glue has
/// failed; with `out`, its progress, pictures and files.
fn simulate(
    o: &Options,
    glue: DamageBeamParameters,
    displacement: f64,
    out: Option<&Path>,
) -> Result<Outcome, DemError> {
    if o.gear {
        simulate_with(o, glue, displacement, out, GearPc5Damped)
    } else {
        simulate_with(o, glue, displacement, out, VelocityVerlet)
    }
}

/// [`simulate`] with `integrator`.
fn simulate_with<I: Integrator>(
    o: &Options,
    glue: DamageBeamParameters,
    displacement: f64,
    out: Option<&Path>,
    integrator: I,
) -> Result<Outcome, DemError> {
    let started = Instant::now();
    let GluedNuts {
        builder,
        specimen,
        top,
        bottom,
    } = glued_nuts(glue, o.damping, 0.0, integrator)?;
    let mut sim: Sim<I> = if o.unchecked_dt {
        builder.unchecked_dt().build()?
    } else {
        builder.build()?
    };
    let height = specimen.outline().aabb().max.y;
    let frame = Frame {
        max: specimen.outline().aabb().max,
    };
    let draw = |sim: &Sim<I>, name: &str, stage: &str| -> Result<(), DemError> {
        match out {
            Some(dir) => frame.draw(sim, &dir.join(name), stage),
            None => Ok(()),
        }
    };
    let verbose = out.is_some();
    if verbose {
        println!(
            "glued_nuts: {} nuts, {} glue beams, {} loaded, {:.1} cm high, speed {:e} m/s, Δt = {DT:e} s",
            sim.particle_count(),
            sim.bond_count(),
            top.len(),
            height * 1e2,
            o.speed
        );
    }
    draw(&sim, "specimen_undeformed.svg", "undeformed")?;
    let y0: Vec<f64> = top.iter().map(|&i| sim.position(i as usize).y).collect();
    let mut records: Vec<Record> = Vec::new();
    let mut csv = String::from(
        "time_s,displacement_m,load_N,lower_row_N,damaged_beams,broken_beams,kinetic_J\n",
    );
    let mut peak = Record::default();
    let mut next_report = 0.0;
    let mut peak_drawn = false;
    let mut softened_drawn = false;
    loop {
        if sim.time() <= RAMP_TIME + DT {
            sim.set_motion(&top, push(o.speed * (sim.time() / RAMP_TIME).min(1.0)))?;
        }
        sim.step()?;
        if !sim.step_count().is_multiple_of(100) {
            continue;
        }
        let u = top
            .iter()
            .zip(&y0)
            .map(|(&i, y)| y - sim.position(i as usize).y)
            .sum::<f64>()
            / top.len() as f64;
        let r = Record {
            time: sim.time(),
            displacement: u,
            load: top.iter().map(|&i| sim.force(i as usize).y).sum(),
            floor: -bottom.iter().map(|&i| sim.force(i as usize).y).sum::<f64>(),
            damaged: sim
                .bond_states()
                .filter(|(_, beam)| beam.damage() > 0.0)
                .count(),
            broken: sim.broken_bond_count(),
        };
        let _ = writeln!(
            csv,
            "{:.4},{:.9e},{:.9e},{:.9e},{},{},{:.6e}",
            r.time,
            r.displacement,
            r.load,
            r.floor,
            r.damaged,
            r.broken,
            sim.energy().kinetic
        );
        if r.load > peak.load {
            peak = r;
        } else if !peak_drawn && r.load < 0.95 * peak.load {
            draw(&sim, "specimen_peak.svg", "just past the peak")?;
            peak_drawn = true;
        } else if peak_drawn && !softened_drawn && r.load < 0.5 * peak.load {
            draw(&sim, "specimen_softening.svg", "softening, half the peak")?;
            softened_drawn = true;
        }
        records.push(r);
        // Done at the displacement asked for, or when the glue has failed: the load has
        // fallen below 1 % of the peak.
        let done = u >= displacement || (peak_drawn && r.load < 0.01 * peak.load);
        if verbose && (u >= next_report || done) {
            println!(
                "u = {:6.3} mm  load = {:8.5} N  lower row = {:8.5} N  damaged {:2}  broken {:2}  ({:.1} s)",
                u * 1e3,
                r.load,
                r.floor,
                r.damaged,
                r.broken,
                started.elapsed().as_secs_f64()
            );
            next_report += 2.5e-4;
        }
        if done {
            break;
        }
    }
    draw(&sim, "specimen_failed.svg", "failed")?;
    let outcome = Outcome {
        peak,
        dissipated: sim.energy().bond_dissipation,
        work: sim.energy().driver_work,
        records,
    };
    let Some(out) = out else {
        return Ok(outcome);
    };
    let records = &outcome.records;
    std::fs::write(out.join("load_displacement.csv"), &csv)?;
    let mut beams = String::from("i,j,angle_deg,damage\n");
    for ([i, j], beam) in sim.bond_states() {
        let d = specimen.cells()[j as usize].centroid - specimen.cells()[i as usize].centroid;
        let _ = writeln!(
            beams,
            "{i},{j},{:.1},{:.6}",
            d.y.atan2(d.x).to_degrees(),
            beam.damage()
        );
    }
    std::fs::write(out.join("beams.csv"), beams)?;
    let curve: Vec<(f64, f64)> = records
        .iter()
        .map(|r| (r.displacement * 1e3, r.load))
        .collect();
    let floor: Vec<(f64, f64)> = records
        .iter()
        .map(|r| (r.displacement * 1e3, r.floor))
        .collect();
    dem_plot::write_line_chart(
        out.join("load_displacement.svg"),
        &LineChart::new(
            "Glued nuts: load on the upper row against its displacement",
            "displacement of the upper row (mm)",
            "load (N)",
        )
        .legend(dem_plot::Legend::UpperRight)
        .series(Series::new("upper row", curve).colour(COLOURS[1]))
        .series(Series::new("lower row", floor).colour(COLOURS[0])),
    )?;
    println!(
        "peak load {:.5} N at u = {:.3} mm ({} beams damaged, {} broken); at the end {} intact, {} broken",
        peak.load,
        peak.displacement * 1e3,
        peak.damaged,
        peak.broken,
        sim.bond_count(),
        sim.broken_bond_count()
    );
    println!(
        "{} steps in {:.1} s; output in {}",
        sim.step_count(),
        started.elapsed().as_secs_f64(),
        out.display()
    );
    Ok(outcome)
}

/// Colours of the curves of one sweep.
const COLOURS: [Colour; 4] = [
    Colour::rgb(0x24, 0x71, 0xa3),
    Colour::rgb(0xc0, 0x39, 0x2b),
    Colour::rgb(0x22, 0x99, 0x54),
    Colour::rgb(0x7d, 0x3c, 0x98),
];

/// One sweep of the study: the file name, the symbol, the (ε₀, ε_m) pairs.
type Sweep = (&'static str, &'static str, Vec<(f64, f64)>);

/// The parameter study: ε₀ and ε_m each varied alone around the paper's values.
fn study(o: &Options) -> Result<(), DemError> {
    let paper = DamageBeamParameters::glued_nuts();
    let (e0, em) = (paper.damage_strain(), paper.failure_strain());
    let sweeps: [Sweep; 2] = [
        (
            "damage_strain",
            "ε₀",
            [0.5, 1.0, 2.0, 4.0].iter().map(|f| (f * e0, em)).collect(),
        ),
        (
            "failure_strain",
            "ε_m",
            [0.5, 1.0, 2.0].iter().map(|f| (e0, f * em)).collect(),
        ),
    ];
    println!(
        "| varied | ε₀ | ε_m | peak load (N) | u at peak (mm) | descent, peak to half (N/mm) | glue dissipation (mJ) | work of the upper row (mJ) | broken at the end |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    let mut csv = String::from(
        "varied,damage_strain,failure_strain,peak_N,u_peak_m,descent_N_per_m,dissipated_J,work_J,broken\n",
    );
    for (name, symbol, cases) in &sweeps {
        let mut curves: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
        for &(d, f) in cases {
            let glue = DamageBeamParameters::new(paper.elasticity(), d, f)?;
            let run = simulate(o, glue, 0.012, None)?;
            let p = run.peak;
            // Secant slope of the descent: from the peak to the first record at half of it.
            let half = run
                .records
                .iter()
                .find(|r| r.time > p.time && r.load < 0.5 * p.load);
            let descent = half.map_or(f64::NAN, |h| {
                (p.load - h.load) / (h.displacement - p.displacement)
            });
            let broken = run.records.last().map_or(0, |r| r.broken);
            println!(
                "| {symbol} | {d:.3e} | {f:.3} | {:.4} | {:.3} | {:.3} | {:.3} | {:.3} | {broken} |",
                p.load,
                p.displacement * 1e3,
                descent * 1e-3,
                run.dissipated * 1e3,
                run.work * 1e3
            );
            let _ = writeln!(
                csv,
                "{name},{d:e},{f:e},{:e},{:e},{descent:e},{:e},{:e},{broken}",
                p.load, p.displacement, run.dissipated, run.work
            );
            let label = format!(
                "{symbol} = {}",
                if *name == "damage_strain" {
                    format!("{d:.2e}")
                } else {
                    format!("{f:.3}")
                }
            );
            curves.push((
                label,
                run.records
                    .iter()
                    .map(|r| (r.displacement * 1e3, r.load))
                    .collect(),
            ));
        }
        let mut chart = LineChart::new(
            format!(
                "Glued nuts: load against displacement for {} values of {symbol}",
                curves.len()
            ),
            "displacement of the upper row (mm)",
            "load (N)",
        )
        .legend(dem_plot::Legend::UpperRight);
        chart.series = curves
            .into_iter()
            .zip(COLOURS)
            .map(|((label, points), colour)| Series::new(label, points).colour(colour))
            .collect();
        dem_plot::write_line_chart(o.out.join(format!("study_{name}.svg")), &chart)?;
    }
    std::fs::write(o.out.join("study.csv"), csv)?;
    println!("output in {}", o.out.display());
    Ok(())
}

/// The view of the pictures: the specimen's box from the origin to `max`.
struct Frame {
    max: DVec2,
}

impl Frame {
    /// The nuts in their current places (light grey), every intact beam between the
    /// centres it joins, green when undamaged, through orange to red as d → 1.
    fn draw<I: Integrator>(&self, sim: &Sim<I>, path: &Path, stage: &str) -> Result<(), DemError> {
        let segments: Vec<Segment> = sim
            .bond_states()
            .map(|([i, j], beam)| {
                let d = beam.damage().clamp(0.0, 1.0);
                let (r, g) = if d < 0.5 {
                    (2.0 * d, 1.0)
                } else {
                    (1.0, 2.0 * (1.0 - d))
                };
                let colour = Colour::rgb((200.0 * r) as u8, (170.0 * g) as u8, 0x20);
                let ends = [sim.position(i as usize), sim.position(j as usize)];
                Segment::new(ends, colour, 3)
            })
            .collect();
        let title = format!(
            "{stage}: t = {:.1} s, {} beams intact, {} broken",
            sim.time(),
            sim.bond_count(),
            sim.broken_bond_count()
        );
        let plot = SpecimenPlot::new(title, dem_plot::polygons(sim))
            .fill(dem_plot::Fill::Uniform(Colour::rgb(0xe5, 0xe8, 0xe8)))
            .outlines(Colour::rgb(0x33, 0x33, 0x33))
            .segments(segments)
            .view(DVec2::splat(-0.005), self.max + DVec2::splat(0.005))
            .width(480);
        Ok(dem_plot::write_specimen(path, &plot)?)
    }
}
