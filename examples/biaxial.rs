//! The dense biaxial compression test of Section 5.5 (Figs. 15 and 16): about 2500 Voronoi
//! particles in a 40 cm × 64 cm specimen under a constant side pressure q, compressed by
//! top and bottom platens moving together.
//!
//! ```text
//! cargo run --release --example biaxial [-- options]
//!   --width W       specimen width in m (default 0.40)
//!   --height H      specimen height in m (default 0.64; the wide test: --width 1.02
//!                   --height 0.38, ~3800 particles)
//!   --spacing S     lattice spacing in m (default 0.0101: ~2500 particles)
//!   --speed V       speed of each platen in m/s (default 0.1)
//!   --strain E      stop at this axial strain (default 0.04, past the peak near 2.4 %)
//!   --seed N        lattice seed (default 2024)
//!   --gear          the paper's integrator, Gear's predictor–corrector (`GearPc5Damped`),
//!                   instead of velocity Verlet, at the same Δt
//!   --vtk-every N   steps between frames of the VTK series for ParaView (default 5000;
//!                   0: none)
//!   --out DIR       output folder (default out/biaxial)
//! ```
//!
//! Data of the paper in SI: E_n = 100 kN/cm² = 1e9 Pa (eq. 5), ρ = 5 g/cm³ = 5000 kg/m³,
//! γ_n = 1e5 1/s, μ_t = γ_t = 0 (eq. 8: no tangential force), Δt = 1e-6 s,
//! q = 1 kN/cm² = 1e7 Pa, unit thickness. The run first consolidates the specimen with q
//! on all four sides (servo-controlled platens), then drives the top and bottom platens
//! towards each other — their speed ramps up linearly over 2 ms, then stays constant —
//! while the side platens keep the pressure q over the current height.
//!
//! It writes `load_displacement.csv` (axial strain and displacement, the axial stress
//! normalised by q as in Fig. 16, lateral and volumetric strain), `load_displacement.svg`,
//! and pictures of the specimen with its initially vertical centre line marked (Fig. 15):
//! `specimen_initial.svg`, `specimen_peak.svg`, `specimen_final.svg`, and the part of each
//! particle's displacement that the platens' homogeneous deformation does not explain,
//! where the shear bands stand out: `nonaffine_final.svg`. The VTK series for ParaView
//! (`dem_io::VtkSeries`: particles with their velocity and displacement, the platens) goes
//! to `vtk/series.pvd`, a frame every `--vtk-every` steps. The pictures are drawn with
//! `dem-plot`, the CSV files written with the csv crate; at the end the example names the
//! folder and every file it wrote.
//!
//! The RVE size study of Fig. 17 runs alongside: the vertical stress homogenized over
//! RVE3, RVE5, RVE7, RVE13 and RVE39 (N particles across: a circle of diameter N lattice
//! spacings) at every particle of the vertical centre line, an RVE whose circle leaves the
//! specimen cut to it, normalised by the platens' average stress. It is evaluated at every
//! output, and three stages of the failure are picked afterwards, when the peak is known:
//! (1) late hardening, the last output before the peak with σ₁ ≤ 98 % of the peak; (2) the
//! peak; (3) softening, the first output after the peak with σ₁ < 80 % of it.
//! `rve_study.csv` (these stages and the end), `rve_study_history.csv` (RVE3 and RVE5 at
//! every output from stage 1 to 3), `rve_study_stage{1,2,3}.svg` with eq. 21
//! (the paper's average) and `rve_study_love_weber_stage{1,2,3}.svg` with the Love–Weber
//! average over the members' area (`Averages::contact_stress`), which eq. 21 overestimates
//! for small RVEs (see `docs/rve-study.md`). At ε₁ = 1.5 %, just past the peak (σ₁ < 98 %
//! of the peak so far), in softening (σ₁ < 80 %) and at the end, the horizontal strain
//! ⟨ε₁₁⟩ over RVE5 around every base particle is drawn as a colour map (Fig. 21):
//! `strain_xx_stage{1,2,3}.svg`, `strain_xx_final.svg`.
//!
//! The integrator is velocity Verlet, or with `--gear` the paper's Gear predictor–corrector
//! in the form that is stable with strong damping (`GearPc5Damped`: the force pass sees the
//! Euler velocity v + aΔt). With γ_n = 1e5 1/s a particle with six contacts feels a damping
//! rate of about 3γ_n, which at Δt = 1e-6 s is beyond the limit of the textbook corrector
//! (`GearPc5`, γΔt ≤ 0.163; see the `dem-integrate` docs): that one blows up within a
//! millisecond. Both give the same curve to three or four digits (`docs/biaxial.md`).

mod common;

use common::cli::{self, Args};
use dem_core::homog::{BaseRule, RveOptions, RveSet, SpecimenOutline};
use dem_core::mesh::{Outline, RandomLattice};
use dem_core::prelude::*;
use dem_core::snapshot;
use dem_io::{Reference, VtkSeries};
use dem_plot::{Colour, ColourMap, Field, Fill, LineChart, Series, SpecimenPlot};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

struct Options {
    width: f64,
    height: f64,
    spacing: f64,
    speed: f64,
    strain: f64,
    seed: u64,
    /// Gear's predictor–corrector with the Euler velocity in the force pass instead of
    /// velocity Verlet.
    gear: bool,
    /// Steps between VTK frames (0: no VTK output).
    vtk_every: u64,
    out: PathBuf,
}

fn options() -> Result<Options, String> {
    let mut o = Options {
        width: 0.40,
        height: 0.64,
        spacing: 0.0101,
        speed: 0.1,
        strain: 0.04,
        seed: 2024,
        gear: false,
        vtk_every: 5000,
        out: PathBuf::from("out/biaxial"),
    };
    let mut args = Args::new();
    while let Some(flag) = args.flag() {
        match flag.as_str() {
            "--width" => o.width = args.positive(&flag)?,
            "--height" => o.height = args.positive(&flag)?,
            "--spacing" => o.spacing = args.positive(&flag)?,
            "--speed" => o.speed = args.positive(&flag)?,
            "--strain" => o.strain = args.positive(&flag)?,
            "--seed" => o.seed = args.parse(&flag)?,
            "--gear" => o.gear = true,
            "--vtk-every" => o.vtk_every = args.parse(&flag)?,
            "--out" => o.out = PathBuf::from(args.value(&flag)?),
            other => {
                return Err(cli::unknown(
                    other,
                    "usage: biaxial [--width W] [--height H] [--spacing S] [--speed V] [--strain E] \
                     [--seed N] [--gear] [--vtk-every N] [--out DIR]",
                ));
            }
        }
    }
    Ok(o)
}

const Q: f64 = 1e7;
const DT: f64 = 1e-6;
// Walls, in the order they are added.
const BOTTOM: usize = 0;
const TOP: usize = 1;
const LEFT: usize = 2;
const RIGHT: usize = 3;

type Law = Composite<TillemansHerrmann, ViscousCoulomb>;
type Sim<I> = Simulation<Law, NoCohesion, I>;

/// One row of the load–displacement record (and of `load_displacement.csv`).
#[derive(Clone, Copy, Serialize)]
struct Record {
    #[serde(rename = "time_s")]
    time: f64,
    #[serde(rename = "displacement_m")]
    displacement: f64,
    axial_strain: f64,
    #[serde(rename = "axial_stress_over_q")]
    axial_stress: f64,
    lateral_strain: f64,
    volumetric_strain: f64,
    #[serde(rename = "side_pressure_over_q")]
    side_pressure: f64,
    #[serde(rename = "kinetic_J")]
    kinetic: f64,
}

/// The files written, to name at the end.
#[derive(Default)]
struct Written(Vec<PathBuf>);

impl Written {
    fn add(&mut self, path: PathBuf) -> &Path {
        self.0.push(path);
        self.0.last().expect("just pushed")
    }
}

/// Writes `rows` to the CSV file `path` (the header from the rows' field names).
fn write_csv<T: Serialize>(path: &Path, rows: impl IntoIterator<Item = T>) -> Result<(), DemError> {
    let fail = |e: csv::Error| DemError::observer(format!("{}: {e}", path.display()));
    let mut w = csv::Writer::from_path(path).map_err(fail)?;
    for row in rows {
        w.serialize(row).map_err(fail)?;
    }
    w.flush()?;
    Ok(())
}

fn main() {
    cli::main_with("biaxial", options, run);
}

/// A platen held at the pressure q over the distance between two other platens.
///
/// The specimen is ~6e8 N/m stiff against a platen, and a pressure wave crosses it in
/// ~1 ms. Gain 2e-7 m/(N·s) relaxes the force in ~8 ms, slow against the crossing, so the
/// loop does not ring (1e-6 does). While the specimen is compressed the side platens must
/// follow its lateral expansion, at up to ~0.1 m/s after the peak; a proportional servo
/// would lag by speed/gain (8 % of q), so the side platens get an integral part too, with an
/// integral time of 40 ms, five times the loop's.
fn servo(pressure_over: [usize; 2], gain: f64, integral_time: f64) -> WallMotion {
    WallMotion::Servo(Servo {
        target: ServoTarget::Pressure {
            pressure: Q,
            between: pressure_over,
            thickness: 1.0,
        },
        gain,
        max_speed: 0.2,
        integral_time,
    })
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
    let mut written = Written::default();
    let started = Instant::now();
    let size = DVec2::new(o.width, o.height);
    let outline = Outline::rectangle(DVec2::ZERO, size)?;
    let specimen = RandomLattice::new(o.spacing, 1.0, o.seed)?.build(&outline)?;
    let particles: Vec<Particle> = specimen
        .cells()
        .iter()
        .map(|c| Particle::new(c.polygon.clone(), c.pose(), 5000.0))
        .collect();
    // The initially vertical centre line: the cells within half a spacing of x = W/2.
    let marked: Vec<bool> = specimen
        .cells()
        .iter()
        .map(|c| (c.centroid.x - 0.5 * o.width).abs() < 0.5 * o.spacing)
        .collect();
    let law: Law = Composite::new(
        TillemansHerrmann::new(1e9, 1e5)?,
        ViscousCoulomb::new(0.0, 0.0)?,
    );
    // The servo gains keep each loop's time constant at ~8 ms whatever the shape: the
    // specimen's stiffness against a platen is about E·(platen length)/(distance to the
    // opposite platen), so a side platen of the wide test (1.02 m × 0.38 m) meets a specimen
    // 4.3 times softer than in the dense test (0.40 m × 0.64 m), and its gain is 4.3 times
    // larger; the top and bottom platens the reverse. With the gains of the dense test the
    // wide test's side pressure lagged to 1.9 q by 3.75 % strain.
    let aspect = (o.width / o.height) / (0.40 / 0.64);
    let (side_gain, axial_gain) = (2e-7 * aspect, 2e-7 / aspect);
    let half_plane = Wall::half_plane;
    let mut sim = Simulation::builder(law)
        .particles(particles)
        .moving_wall(
            half_plane(DVec2::ZERO, DVec2::Y)?,
            servo([LEFT, RIGHT], axial_gain, f64::INFINITY),
        )
        .moving_wall(
            half_plane(DVec2::new(0.0, o.height), -DVec2::Y)?,
            servo([LEFT, RIGHT], axial_gain, f64::INFINITY),
        )
        .moving_wall(
            half_plane(DVec2::ZERO, DVec2::X)?,
            servo([BOTTOM, TOP], side_gain, f64::INFINITY),
        )
        .moving_wall(
            half_plane(DVec2::new(o.width, 0.0), -DVec2::X)?,
            servo([BOTTOM, TOP], side_gain, f64::INFINITY),
        )
        .integrator(integrator)
        .dt(DT)
        .build()?;
    println!(
        "biaxial: {} Voronoi particles, {} m × {} m, q = {Q:e} Pa, Δt = {DT:e} s (estimate: {}), \
         {} threads",
        sim.particle_count(),
        o.width,
        o.height,
        sim.stable_dt(),
        rayon_threads()
    );
    draw(
        &sim,
        size,
        &marked,
        written.add(o.out.join("specimen_initial.svg")),
        "initial",
    )?;
    // The VTK series: displacements from the state as built, a frame at step 0.
    let mut vtk = match o.vtk_every {
        0 => None,
        every => {
            let mut series =
                VtkSeries::new(o.out.join("vtk"), every)?.with_reference(Reference::of(&sim));
            series.write(&sim)?;
            Some(series)
        }
    };

    // 1. Consolidation under q on all sides.
    let consolidation = 40_000;
    match &mut vtk {
        Some(series) => sim.run(consolidation, series)?,
        None => sim.run(consolidation, &mut ())?,
    };
    println!(
        "consolidated after {:.0} ms: axial {:.4} q, lateral {:.4} q, kinetic {:.3e} J ({:.1} s)",
        sim.time() * 1e3,
        sim.wall_pressure(TOP, [LEFT, RIGHT], 1.0) / Q,
        sim.wall_pressure(RIGHT, [BOTTOM, TOP], 1.0) / Q,
        sim.energy().kinetic,
        started.elapsed().as_secs_f64()
    );
    let h0 = sim.wall_separation(BOTTOM, TOP);
    let w0 = sim.wall_separation(LEFT, RIGHT);
    let (y_bottom0, y_top0) = (
        sim.wall_displacement(BOTTOM).y,
        sim.wall_displacement(TOP).y,
    );
    let x_left0 = sim.wall_displacement(LEFT).x;
    let start: Vec<DVec2> = (0..sim.particle_count()).map(|i| sim.position(i)).collect();
    let study = RveStudy::new(&sim, o.spacing, x_left0, y_bottom0)?;
    let strain_map = StrainMap::new(&sim, o.spacing, x_left0, y_bottom0)?;
    // The RVE study at every output (one entry per record), the strain maps' stages drawn.
    let mut profiles: Vec<Vec<RveRow>> = Vec::new();
    let mut strain_maps = 0usize;
    sim.set_wall_motion(LEFT, servo([BOTTOM, TOP], side_gain, 0.04))?;
    sim.set_wall_motion(RIGHT, servo([BOTTOM, TOP], side_gain, 0.04))?;

    // 2. Axial compression: the platens' speed ramps up over 2 ms, then stays constant.
    let ramp_steps = 2000u64;
    let target_displacement = o.strain * h0;
    let mut records: Vec<Record> = Vec::new();
    let mut step = 0u64;
    let mut next_report = 0.0;
    let mut peak = (0.0f64, 0usize);
    let mut peak_drawn = false;
    loop {
        let v = o.speed * ((step + 1) as f64 / ramp_steps as f64).min(1.0);
        sim.set_wall_motion(BOTTOM, WallMotion::Velocity(DVec2::new(0.0, v)))?;
        sim.set_wall_motion(TOP, WallMotion::Velocity(DVec2::new(0.0, -v)))?;
        sim.step()?;
        step += 1;
        if let Some(series) = &mut vtk
            && sim.step_count().is_multiple_of(o.vtk_every)
        {
            series.write(&sim)?;
        }
        let u =
            (sim.wall_displacement(BOTTOM).y - y_bottom0) - (sim.wall_displacement(TOP).y - y_top0);
        if step.is_multiple_of(200) || u >= target_displacement {
            let h = sim.wall_separation(BOTTOM, TOP);
            let w = sim.wall_separation(LEFT, RIGHT);
            let axial = 0.5
                * (sim.wall_pressure(TOP, [LEFT, RIGHT], 1.0)
                    + sim.wall_pressure(BOTTOM, [LEFT, RIGHT], 1.0));
            let r = Record {
                time: sim.time(),
                displacement: u,
                axial_strain: u / h0,
                axial_stress: axial / Q,
                lateral_strain: (w - w0) / w0,
                volumetric_strain: (h * w - h0 * w0) / (h0 * w0),
                side_pressure: sim.wall_pressure(RIGHT, [BOTTOM, TOP], 1.0) / Q,
                kinetic: sim.energy().kinetic,
            };
            // The strain maps' stages: hardening (ε₁ = 1.5 %), just past the peak (2 % below
            // the peak so far), softening (20 % below it).
            let stage = match strain_maps {
                0 if r.axial_strain >= 0.015 => true,
                1 if r.axial_stress < 0.98 * peak.0 => true,
                2 if r.axial_stress < 0.8 * peak.0 => true,
                _ => false,
            };
            if stage {
                strain_maps += 1;
                strain_map.draw(
                    &sim,
                    size,
                    written.add(o.out.join(format!("strain_xx_stage{strain_maps}.svg"))),
                    r.axial_strain,
                )?;
            }
            profiles.push(study.evaluate(&sim, axial)?);
            if r.axial_stress > peak.0 {
                peak = (r.axial_stress, records.len());
            } else if !peak_drawn && r.axial_stress < 0.9 * peak.0 && peak.0 > 1.5 {
                // Just past the peak: the moment the shear bands open (Fig. 16, stage 2).
                draw(
                    &sim,
                    size,
                    &marked,
                    written.add(o.out.join("specimen_peak.svg")),
                    "just past the peak",
                )?;
                peak_drawn = true;
            }
            records.push(r);
            if r.axial_strain >= next_report {
                let elapsed = started.elapsed().as_secs_f64();
                println!(
                    "ε₁ = {:6.3} %  σ₁/q = {:7.4}  ε_v = {:7.3} %  side p/q = {:6.4}  ({:.0} s)",
                    100.0 * r.axial_strain,
                    r.axial_stress,
                    100.0 * r.volumetric_strain,
                    r.side_pressure,
                    elapsed
                );
                next_report += 0.0025;
            }
        }
        if u >= target_displacement {
            break;
        }
    }
    write_csv(written.add(o.out.join("load_displacement.csv")), &records)?;
    let curve: Vec<(f64, f64)> = records
        .iter()
        .map(|r| (100.0 * r.axial_strain, r.axial_stress))
        .collect();
    let side: Vec<(f64, f64)> = records
        .iter()
        .map(|r| (100.0 * r.axial_strain, r.side_pressure))
        .collect();
    dem_plot::write_line_chart(
        written.add(o.out.join("load_displacement.svg")),
        &LineChart::new(
            "Biaxial compression: axial stress σ₁ normalised by the side pressure q",
            "axial strain ε₁ (%)",
            "σ₁ / q",
        )
        .series(Series::new("σ₁/q (platens)", curve).colour(Colour::rgb(0xc0, 0x39, 0x2b)))
        .series(Series::new("side pressure / q", side).colour(Colour::rgb(0x24, 0x71, 0xa3))),
    )?;
    if let Some(series) = &mut vtk
        && !sim.step_count().is_multiple_of(o.vtk_every)
    {
        series.write(&sim)?; // the last frame, at the end of the compression
    }
    draw(
        &sim,
        size,
        &marked,
        written.add(o.out.join("specimen_final.svg")),
        "final",
    )?;
    draw_nonaffine(
        &sim,
        size,
        &start,
        DVec2::new(x_left0, y_bottom0),
        h0,
        w0,
        written.add(o.out.join("nonaffine_final.svg")),
    )?;
    study.write(&records, &profiles, &o.out, &mut written)?;
    strain_map.draw(
        &sim,
        size,
        written.add(o.out.join("strain_xx_final.svg")),
        records.last().map_or(0.0, |r| r.axial_strain),
    )?;
    let p = records[peak.1];
    println!(
        "peak σ₁/q = {:.4} at ε₁ = {:.3} %; final σ₁/q = {:.4} at ε₁ = {:.3} %",
        p.axial_stress,
        100.0 * p.axial_strain,
        records.last().map_or(0.0, |r| r.axial_stress),
        100.0 * records.last().map_or(0.0, |r| r.axial_strain)
    );
    println!(
        "{} steps in {:.0} s; output in {}:",
        sim.step_count(),
        started.elapsed().as_secs_f64(),
        o.out.display()
    );
    for path in &written.0 {
        println!("  {}", path.strip_prefix(&o.out).unwrap_or(path).display());
    }
    if let Some(series) = &vtk {
        let pvd = series.pvd_path();
        println!(
            "  {} ({} frames; open it in ParaView)",
            pvd.strip_prefix(&o.out).unwrap_or(&pvd).display(),
            series.frame_count()
        );
    }
    Ok(())
}

/// Draws the specimen with the centre-line particles dark.
fn draw<I: Integrator>(
    sim: &Sim<I>,
    size: DVec2,
    marked: &[bool],
    path: &Path,
    stage: &str,
) -> Result<(), DemError> {
    let colours: Vec<Colour> = marked
        .iter()
        .map(|&m| {
            if m {
                Colour::rgb(0x1b, 0x26, 0x31)
            } else {
                Colour::rgb(0xd6, 0xdb, 0xdf)
            }
        })
        .collect();
    let title = format!("{stage} (t = {:.0} ms)", sim.time() * 1e3);
    write_particles(sim, size, Fill::Colours(colours), &title, path)
}

/// The particles in their current places, filled by `fill`, outlined, in a view of the
/// specimen box of `size` (wider pictures for wide specimens).
fn write_particles<I: Integrator>(
    sim: &Sim<I>,
    size: DVec2,
    fill: Fill,
    title: &str,
    path: &Path,
) -> Result<(), DemError> {
    let plot = SpecimenPlot::new(title, dem_plot::polygons(sim))
        .fill(fill)
        .outlines(Colour::rgb(0x33, 0x33, 0x33))
        .view(DVec2::new(-0.01, -0.01), size + DVec2::splat(0.01))
        .width(if size.x > size.y { 720 } else { 560 });
    Ok(dem_plot::write_specimen(path, &plot)?)
}

/// The 98th percentile of `values` (0 when empty): a colour scale that a few outliers do
/// not wash out.
fn percentile_98(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values
        .get((values.len() as f64 * 0.98) as usize)
        .copied()
        .unwrap_or(0.0)
}

/// Colours each particle by the part of its displacement since the start of the
/// compression that the homogeneous deformation of the platens does not explain: the shear
/// bands stand out as the bands where the particles slip past each other.
fn draw_nonaffine<I: Integrator>(
    sim: &Sim<I>,
    size: DVec2,
    start: &[DVec2],
    corner0: DVec2,
    h0: f64,
    w0: f64,
    path: &Path,
) -> Result<(), DemError> {
    let (h, w) = (
        sim.wall_separation(BOTTOM, TOP),
        sim.wall_separation(LEFT, RIGHT),
    );
    // The affine map carrying the platens' box at the start of the compression onto
    // today's: `corner0` and `corner` are the displacements of the bottom-left corner (the
    // left and bottom platens), the box was w0 × h0 and is w × h.
    let corner = DVec2::new(
        sim.wall_displacement(LEFT).x,
        sim.wall_displacement(BOTTOM).y,
    );
    let affine = |p: DVec2| {
        let r = p - corner0;
        corner + DVec2::new(r.x * w / w0, r.y * h / h0)
    };
    let dev: Vec<f64> = (0..sim.particle_count())
        .map(|i| (sim.position(i) - affine(start[i])).length())
        .collect();
    let top = percentile_98(dev.clone()).max(1e-12);
    let field = Field::new(
        dev.iter().map(|d| d * 1e3).collect(),
        "non-affine displacement (mm)",
    )
    .map(ColourMap::Viridis)
    .range_fixed(0.0, top * 1e3);
    let title = format!("non-affine displacement (yellow ≥ {:.1} mm)", top * 1e3);
    write_particles(sim, size, Fill::Field(field), &title, path)
}

/// The RVE sizes of Fig. 17, in particles across.
const RVE_SIZES: [f64; 5] = [3.0, 5.0, 7.0, 13.0, 39.0];

/// The specimen's outline for homogenization: the box between the four platens, its lower
/// left corner at (`x_left`, `y_bottom`).
fn plates_outline<I: Integrator>(
    sim: &Sim<I>,
    x_left: f64,
    y_bottom: f64,
) -> Result<SpecimenOutline, DemError> {
    let size = DVec2::new(
        sim.wall_separation(LEFT, RIGHT),
        sim.wall_separation(BOTTOM, TOP),
    );
    let low = DVec2::new(x_left, y_bottom);
    Ok(SpecimenOutline::rectangle(low, low + size)?)
}

/// One RVE of the study at one output: its base particle's current place, σ_yy/σ̄ by eq. 21
/// and by the Love–Weber average (σ̄ the platens' average stress), and the RVE's shear
/// strain.
#[derive(Clone, Copy)]
struct RveRow {
    /// N of RVE_N.
    size: f64,
    position: DVec2,
    eq21: f64,
    love_weber: f64,
    members: usize,
    /// Whether the RVE circle leaves the specimen (the RVE is cut to it).
    cut: bool,
    /// The largest shear strain of eq. 22's ⟨ε⟩, √(((ε_xx − ε_yy)/2)² + ε_xy²), since the
    /// start of the compression: it marks where the bands cross the line.
    shear: f64,
}

/// The RVE size study of Fig. 17 along the vertical centre line.
struct RveStudy {
    start: dem_core::homog::Snapshot,
    outline: SpecimenOutline,
    sets: Vec<RveSet>,
}

impl RveStudy {
    /// RVE sets from the state at the start of the compression, around every particle
    /// within half a spacing of the vertical centre line; RVEs whose circle leaves the
    /// specimen are cut to it (`BaseRule::CutByOutline`), so that every size gives a
    /// profile along the whole line.
    fn new<I: Integrator>(
        sim: &Sim<I>,
        spacing: f64,
        x_left: f64,
        y_bottom: f64,
    ) -> Result<Self, DemError> {
        let start = snapshot(sim, None);
        let outline = plates_outline(sim, x_left, y_bottom)?;
        let d_mean = start.mean_diameter();
        let centre_x = x_left + 0.5 * sim.wall_separation(LEFT, RIGHT);
        let mut sets = Vec::new();
        for n in RVE_SIZES {
            // dem-homog measures RVEs in mean equal-area diameters; Fig. 17 counts particles
            // across, i.e. lattice spacings.
            let options = RveOptions::new(n * spacing / d_mean)?.with_bases(BaseRule::CutByOutline);
            let mut set = RveSet::new(&start, &outline, options)?;
            set.retain_bases(|_, x| (x.x - centre_x).abs() < 0.5 * spacing);
            sets.push(set);
        }
        Ok(Self {
            start,
            outline,
            sets,
        })
    }

    /// Every RVE of every size now, `axial` the platens' average stress. The particles
    /// touching a platen have no eq. 21 polygon (they are on their own RVE's boundary)
    /// and are left out.
    fn evaluate<I: Integrator>(&self, sim: &Sim<I>, axial: f64) -> Result<Vec<RveRow>, DemError> {
        let now = snapshot(sim, Some(&self.start));
        let mut rows = Vec::new();
        for (set, n) in self.sets.iter().zip(RVE_SIZES) {
            for r in set.evaluate(&now)?.records {
                if let Ok(a) = r.averages {
                    let e = a.strain;
                    rows.push(RveRow {
                        size: n,
                        position: r.position,
                        // Both compressive: the ratios are positive.
                        eq21: a.stress.y_axis.y / -axial,
                        love_weber: a.contact_stress.y_axis.y / -axial,
                        members: r.members,
                        cut: !self
                            .outline
                            .contains_disc(r.reference_position, set.radius()),
                        shear: (0.25 * (e.x_axis.x - e.y_axis.y).powi(2) + e.x_axis.y.powi(2))
                            .sqrt(),
                    });
                }
            }
        }
        Ok(rows)
    }

    /// The stages of Fig. 17 among the outputs `records` (the peak known): (1) the last
    /// output before the peak with σ₁ ≤ 98 % of it, (2) the peak, (3) the first output
    /// after it with σ₁ < 80 % of it; then the last output.
    fn stages(records: &[Record]) -> [usize; 4] {
        let peak = (0..records.len())
            .reduce(|p, i| {
                if records[i].axial_stress > records[p].axial_stress {
                    i
                } else {
                    p
                }
            })
            .unwrap_or(0);
        let top = records.get(peak).map_or(0.0, |r| r.axial_stress);
        let before = (0..peak)
            .rev()
            .find(|&i| records[i].axial_stress <= 0.98 * top)
            .unwrap_or(0);
        let last = records.len().saturating_sub(1);
        let after = (peak..records.len())
            .find(|&i| records[i].axial_stress < 0.8 * top)
            .unwrap_or(last);
        [before, peak, after, last]
    }

    /// `rve_study.csv` (the stages and the end) and the profiles of each stage, by eq. 21
    /// and by the Love–Weber average, `profiles[i]` being the study at `records[i]`.
    fn write(
        &self,
        records: &[Record],
        profiles: &[Vec<RveRow>],
        out: &Path,
        written: &mut Written,
    ) -> Result<(), DemError> {
        /// A row of `rve_study.csv`.
        #[derive(Serialize)]
        struct StageRow {
            stage: String,
            axial_strain: f64,
            axial_stress_over_q: f64,
            rve: f64,
            x_m: f64,
            y_m: f64,
            sigma_yy_eq21_over_mean: f64,
            sigma_yy_love_weber_over_mean: f64,
            members: usize,
            cut: u8,
            shear_strain: f64,
        }
        /// A row of `rve_study_history.csv`.
        #[derive(Serialize)]
        struct HistoryRow {
            axial_strain: f64,
            axial_stress_over_q: f64,
            rve: f64,
            y_m: f64,
            sigma_yy_eq21_over_mean: f64,
            sigma_yy_love_weber_over_mean: f64,
            shear_strain: f64,
        }
        let stages = Self::stages(records);
        let mut rows = Vec::new();
        for (k, &i) in stages.iter().enumerate() {
            let r = &records[i];
            let stage = if k < 3 {
                (k + 1).to_string()
            } else {
                "end".into()
            };
            rows.extend(profiles[i].iter().map(|row| StageRow {
                stage: stage.clone(),
                axial_strain: r.axial_strain,
                axial_stress_over_q: r.axial_stress,
                rve: row.size,
                x_m: row.position.x,
                y_m: row.position.y,
                sigma_yy_eq21_over_mean: row.eq21,
                sigma_yy_love_weber_over_mean: row.love_weber,
                members: row.members,
                cut: u8::from(row.cut),
                shear_strain: row.shear,
            }));
        }
        write_csv(written.add(out.join("rve_study.csv")), rows)?;
        // RVE3 and RVE5 at every output from stage 1 to stage 3: how a dip develops.
        let history = (stages[0]..=stages[2]).flat_map(|i| {
            profiles[i]
                .iter()
                .filter(|row| row.size <= 5.0)
                .map(move |row| HistoryRow {
                    axial_strain: records[i].axial_strain,
                    axial_stress_over_q: records[i].axial_stress,
                    rve: row.size,
                    y_m: row.position.y,
                    sigma_yy_eq21_over_mean: row.eq21,
                    sigma_yy_love_weber_over_mean: row.love_weber,
                    shear_strain: row.shear,
                })
        });
        write_csv(written.add(out.join("rve_study_history.csv")), history)?;
        let colours = [
            Colour::rgb(0xc0, 0x39, 0x2b),
            Colour::rgb(0xe6, 0x7e, 0x22),
            Colour::rgb(0x27, 0xae, 0x60),
            Colour::rgb(0x24, 0x71, 0xa3),
            Colour::rgb(0x7d, 0x3c, 0x98),
        ];
        let names: Vec<String> = RVE_SIZES.iter().map(|n| format!("RVE{n}")).collect();
        // File name, title, value.
        type Average = (&'static str, &'static str, fn(&RveRow) -> f64);
        let averages: [Average; 2] = [
            ("rve_study_stage", "eq. 21", |r| r.eq21),
            ("rve_study_love_weber_stage", "Love–Weber", |r| {
                r.love_weber
            }),
        ];
        for (k, &i) in stages[..3].iter().enumerate() {
            let (r, rows) = (&records[i], &profiles[i]);
            for (file, average, value) in averages {
                let curves: Vec<Vec<(f64, f64)>> = RVE_SIZES
                    .iter()
                    .map(|&n| {
                        let mut pts: Vec<(f64, f64)> = rows
                            .iter()
                            .filter(|row| row.size == n)
                            .map(|row| (100.0 * row.position.y, value(row)))
                            .collect();
                        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                        pts
                    })
                    .collect();
                let series: Vec<Series> = curves
                    .into_iter()
                    .zip(&names)
                    .zip(colours)
                    .filter(|((c, _), _)| !c.is_empty())
                    .map(|((c, name), colour)| Series::new(name.clone(), c).colour(colour))
                    .collect();
                let title = format!(
                    "stage {} (ε₁ = {:.2} %, σ₁/q = {:.3}): σ_yy by {average} along the centre line",
                    k + 1,
                    100.0 * r.axial_strain,
                    r.axial_stress
                );
                let mut chart = LineChart::new(title, "height y (cm)", "σ_yy / σ̄ (platens)");
                chart.series = series;
                dem_plot::write_line_chart(
                    written.add(out.join(format!("{file}{}.svg", k + 1))),
                    &chart,
                )?;
            }
        }
        Ok(())
    }
}

fn rayon_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// The horizontal strain ⟨ε₁₁⟩ of Fig. 21: RVE5 (five lattice spacings across) around
/// every base particle, from the state at the start of the compression.
struct StrainMap {
    start: dem_core::homog::Snapshot,
    set: RveSet,
}

impl StrainMap {
    fn new<I: Integrator>(
        sim: &Sim<I>,
        spacing: f64,
        x_left: f64,
        y_bottom: f64,
    ) -> Result<Self, DemError> {
        let start = snapshot(sim, None);
        let outline = plates_outline(sim, x_left, y_bottom)?;
        let set = RveSet::new(
            &start,
            &outline,
            RveOptions::new(5.0 * spacing / start.mean_diameter())?,
        )?;
        Ok(Self { start, set })
    }

    /// The particles coloured by ⟨ε₁₁⟩ of the RVE around them (blue: shortening, white:
    /// none, red: extension, scaled by the 98th percentile of |ε₁₁|); particles that are
    /// not base particles (too near the boundary) light grey.
    fn draw<I: Integrator>(
        &self,
        sim: &Sim<I>,
        size: DVec2,
        path: &Path,
        axial_strain: f64,
    ) -> Result<(), DemError> {
        let now = snapshot(sim, Some(&self.start));
        let mut strain = vec![f64::NAN; sim.particle_count()];
        for r in self.set.evaluate(&now)?.records {
            if let Ok(a) = r.averages {
                strain[r.base] = a.strain.x_axis.x;
            }
        }
        let magnitudes = strain.iter().filter(|e| e.is_finite()).map(|e| e.abs());
        let top = percentile_98(magnitudes.collect()).max(1e-12);
        // Blue: shortening, white: none, red: extension, the scale the 98th percentile of
        // |ε₁₁|; particles that are not base particles (too near the boundary) have no value.
        let field = Field::new(strain.iter().map(|e| 100.0 * e).collect(), "⟨ε₁₁⟩ (%)")
            .map(ColourMap::CoolWarm)
            .range_fixed(-100.0 * top, 100.0 * top);
        let title = format!(
            "⟨ε₁₁⟩ over RVE5 at ε₁ = {:.2} % (red: +{:.2} %, blue: −{:.2} %)",
            100.0 * axial_strain,
            100.0 * top,
            100.0 * top
        );
        write_particles(sim, size, Fill::Field(field), &title, path)
    }
}
