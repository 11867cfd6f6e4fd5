//! Reference results, in the style of LAMMPS's force-style tests: for each contact law and
//! each cohesion model, a small deterministic scene whose per-particle forces and torques
//! and energy-ledger terms, after 0 and after N steps, are stored in
//! `tests/reference/<scene>.txt` and compared on every run.
//!
//! A change that moves them fails, naming the file, the label, the expected and the
//! obtained value. When the change is intended, regenerate the files with one command
//! and commit them with the change (say why in the commit):
//!
//! ```text
//! DEM_REGENERATE=1 cargo test -p dem-core --test reference_results
//! ```
//!
//! Without the variable a missing file is an error, never silently created.
//!
//! The file format: `#` comment lines, then one value per line, `label value`, the value
//! written with `{:.16e}` (17 significant digits, enough to read back the same f64).
//! Labels are `step<N>.p<i>.fx|fy|torque` for particle i, `step<N>.energy.<term>` for the
//! ledger terms and `step<N>.bonds|broken|contacts` for the counts (compared exactly).
//!
//! The tolerance (see [`RELATIVE`]): 1e-9 of the largest magnitude of the same quantity
//! kind (force, torque or energy) at the same step of the same scene.

mod common;

use std::fmt::Write as _;
use std::path::PathBuf;

use dem_core::cohesion::{
    BeamElasticity, BrittleBeam, BrittleBeamParameters, DamageBeam, DamageBeamParameters,
    InterfaceParameters, SofteningInterface,
};
use dem_core::mesh::{Outline, RandomLattice, Specimen};
use dem_core::prelude::*;
use dem_core::{SimulationBuilder, bonds_from_adjacency};

/// The tolerance, relative to the largest magnitude of a quantity kind at a step.
///
/// Why 1e-9: a sum reordered (another parallel split, another order of the pairs, an
/// algebraically equal rewrite of a formula) changes a result by a few ε ≈ 2.2e-16 of the
/// magnitudes summed. The overlaps are small differences of large coordinates (depths of
/// ~30 µm from positions of ~2 cm), which amplifies a relative change of the positions by
/// ~1e3 in the forces, and the N steps carry it forward. Measured when the files were
/// written: moving every initial position (or the pull velocity) by 1e-14 of itself moves
/// the values by at most 1.1e-11 of their kind's scale in the pressed packs (at step 0 and
/// at step 500 alike: no growth over the run) and 1e-14 in the pulled lattices. A
/// perturbation of a few ε therefore stays below ~1e-12, three orders under the
/// tolerance. A changed law, parameter, mixing rule, geometry or integrator moves the
/// results by far more: a stiffness changed by one part in 1e6 fails it
/// ([`a_changed_law_fails_the_comparison`]).
const RELATIVE: f64 = 1e-9;

/// Steps between the two records.
const STEPS: u64 = 500;

/// The variable that makes the test write the files instead of comparing.
const REGENERATE: &str = "DEM_REGENERATE";

const COMMAND: &str = "DEM_REGENERATE=1 cargo test -p dem-core --test reference_results";

/// A 4 × 4 cm Voronoi lattice of ~16 cells of 1 cm (seed fixed).
fn lattice() -> Specimen {
    let outline = Outline::rectangle(DVec2::ZERO, DVec2::new(0.04, 0.04)).unwrap();
    let s = RandomLattice::new(0.01, 1.0, 5)
        .unwrap()
        .build(&outline)
        .unwrap();
    assert!(s.len() <= 30, "{} cells", s.len());
    s
}

/// The lattice's cells pushed together by 0.3 % towards the centre (overlaps ~30 µm deep),
/// shaken (deterministic LCG velocities up to 0.05 m/s, spins up to 5 rad/s), under
/// gravity, in a box whose walls press the outer cells by 0.2 % of the size: every kind
/// of contact is loaded at step 0.
fn pressed_pack<C: ContactLaw>(law: C, dt: f64) -> Simulation<C, NoCohesion, VelocityVerlet> {
    let specimen = lattice();
    let centre = DVec2::splat(0.02);
    let particles: Vec<Particle> = common::shaken_cells(&specimen, 2500.0, 17, 0.1, 10.0)
        .into_iter()
        .map(|mut p| {
            p.pose.position = centre + 0.997 * (p.pose.position - centre);
            p
        })
        .collect();
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    for p in &particles {
        for v in p.shape.world_vertices(&p.pose) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    let inset = 0.002 * 0.01;
    let (lo, hi) = (lo + inset, hi - inset);
    Simulation::builder(law)
        .particles(particles)
        .wall(Wall::half_plane(lo, DVec2::X).unwrap())
        .wall(Wall::half_plane(lo, DVec2::Y).unwrap())
        .wall(Wall::half_plane(hi, -DVec2::X).unwrap())
        .wall(Wall::half_plane(hi, -DVec2::Y).unwrap())
        .gravity(DVec2::new(0.0, -9.81))
        .integrator(VelocityVerlet)
        .dt(dt)
        .build()
        .unwrap()
}

/// The lattice bonded by `model` on every shared edge, shaken, its left side fixed and its
/// right side pulled at `pull` (m/s); contacts by Feng–Owen with the Coulomb spring.
fn pulled_lattice<M: CohesionModel>(
    model: M,
    pull: DVec2,
    dt: f64,
) -> Simulation<Composite<FengOwen, CoulombSpring>, M, VelocityVerlet> {
    let specimen = lattice();
    let bonds = bonds_from_adjacency(&model, &specimen, 1.0).unwrap();
    let law = Composite::new(
        FengOwen::new(1e12, 1e3).unwrap(),
        CoulombSpring::new(1e9, 0.3).unwrap(),
    );
    let builder: SimulationBuilder<_, M, _> = Simulation::builder(law)
        .particles(common::shaken_cells(&specimen, 2400.0, 23, 0.02, 2.0))
        .motion(specimen.group("left"), Motion::Fixed)
        .motion(
            specimen.group("right"),
            Motion::Prescribed {
                velocity: pull,
                angular_velocity: 0.0,
            },
        )
        .cohesion(model, bonds)
        .integrator(VelocityVerlet)
        .dt(dt);
    builder.build().unwrap()
}

/// Appends the record of the current state under `step<N>.`.
fn record<C: ContactLaw, B: CohesionModel, I: Integrator>(
    sim: &Simulation<C, B, I>,
    out: &mut Vec<(String, f64)>,
) {
    let s = sim.step_count();
    for i in 0..sim.particle_count() {
        let f = sim.force(i);
        out.push((format!("step{s}.p{i}.fx"), f.x));
        out.push((format!("step{s}.p{i}.fy"), f.y));
        out.push((format!("step{s}.p{i}.torque"), f.z));
    }
    let e = sim.energy();
    for (name, v) in [
        ("kinetic", e.kinetic),
        ("elastic", e.elastic),
        ("gravity_work", e.gravity_work),
        ("driver_work", e.driver_work),
        ("damping_dissipation", e.damping_dissipation),
        ("friction_dissipation", e.friction_dissipation),
        ("bond_dissipation", e.bond_dissipation),
    ] {
        out.push((format!("step{s}.energy.{name}"), v));
    }
    out.push((format!("step{s}.contacts"), sim.contact_count() as f64));
    out.push((format!("step{s}.bonds"), sim.bond_count() as f64));
    out.push((format!("step{s}.broken"), sim.broken_bond_count() as f64));
}

/// The records after 0 and after [`STEPS`] steps.
fn records<C: ContactLaw, B: CohesionModel, I: Integrator>(
    mut sim: Simulation<C, B, I>,
) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    record(&sim, &mut out);
    sim.run(STEPS, &mut ()).unwrap();
    record(&sim, &mut out);
    out
}

fn path(scene: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("reference")
        .join(format!("{scene}.txt"))
}

/// The quantity kind of a label (`step<N>.<kind>`), which sets its tolerance scale.
fn kind(label: &str) -> String {
    let (step, rest) = label.split_once('.').expect("labels are step<N>.<rest>");
    let kind = if rest.ends_with(".fx") || rest.ends_with(".fy") {
        "force"
    } else if rest.ends_with(".torque") {
        "torque"
    } else if rest.starts_with("energy.") {
        "energy"
    } else {
        // A count: compared exactly.
        rest
    };
    format!("{step}.{kind}")
}

fn is_count(label: &str) -> bool {
    [".contacts", ".bonds", ".broken"]
        .iter()
        .any(|s| label.ends_with(s))
}

fn write(scene: &str, description: &str, got: &[(String, f64)]) {
    let mut text = String::new();
    writeln!(
        text,
        "# Reference results of the scene `{scene}`: {description}"
    )
    .unwrap();
    writeln!(
        text,
        "# Written by crates/dem-core/tests/reference_results.rs; regenerate with\n#   {COMMAND}"
    )
    .unwrap();
    for (label, v) in got {
        writeln!(text, "{label} {v:.16e}").unwrap();
    }
    let p = path(scene);
    std::fs::create_dir_all(p.parent().unwrap()).unwrap();
    std::fs::write(&p, text).unwrap();
    eprintln!("wrote {}", p.display());
}

fn read(scene: &str) -> Vec<(String, f64)> {
    let p = path(scene);
    let text = std::fs::read_to_string(&p).unwrap_or_else(|e| {
        panic!(
            "reference file {} cannot be read ({e}); if the scene is new, write it with\n  {COMMAND}",
            p.display()
        )
    });
    text.lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .enumerate()
        .map(|(n, l)| {
            let (label, value) = l
                .split_once(' ')
                .unwrap_or_else(|| panic!("{}: line {} is not `label value`", p.display(), n));
            let value: f64 = value.trim().parse().unwrap_or_else(|e| {
                panic!("{}: `{value}` of {label} is not a number: {e}", p.display())
            });
            (label.to_string(), value)
        })
        .collect()
}

/// Compares `got` with the file of `scene` (or writes it when [`REGENERATE`] is set).
fn check(scene: &str, description: &str, got: Vec<(String, f64)>) {
    if std::env::var_os(REGENERATE).is_some() {
        write(scene, description, &got);
        return;
    }
    let expected = read(scene);
    let file = path(scene);
    let file = file.display();
    let mut scales = std::collections::HashMap::<String, f64>::new();
    for (label, v) in &expected {
        let s = scales.entry(kind(label)).or_default();
        *s = s.max(v.abs());
    }
    let mut failures = Vec::new();
    let labels_e: Vec<&str> = expected.iter().map(|(l, _)| l.as_str()).collect();
    let labels_g: Vec<&str> = got.iter().map(|(l, _)| l.as_str()).collect();
    if labels_e != labels_g {
        let missing: Vec<_> = labels_e.iter().filter(|l| !labels_g.contains(l)).collect();
        let extra: Vec<_> = labels_g.iter().filter(|l| !labels_e.contains(l)).collect();
        panic!(
            "{file}: the labels differ (missing from the run: {missing:?}; not in the file: \
             {extra:?}); if intended, regenerate with\n  {COMMAND}"
        );
    }
    for ((label, e), (_, g)) in expected.iter().zip(&got) {
        let ok = if is_count(label) {
            e == g
        } else {
            let tol = RELATIVE * scales[&kind(label)];
            (g - e).abs() <= tol
        };
        if !ok {
            failures.push(format!(
                "{file}: {label}: expected {e:.16e}, got {g:.16e} (difference {:.3e}, \
                 tolerance {:.3e})",
                g - e,
                RELATIVE * scales[&kind(label)]
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} values moved:\n{}\nIf the change is intended, regenerate with\n  {COMMAND}",
        failures.len(),
        expected.len(),
        failures
            .iter()
            .take(20)
            .cloned()
            .collect::<Vec<_>>()
            .join("\n")
    );
}

// The time steps are fixed numbers (about a third of each scene's stable step when the
// files were written), not computed from the estimate: a change of the estimate alone
// must not move the references. The build still checks them against the estimate.

#[test]
fn feng_owen_frictionless() {
    let law = Composite::new(FengOwen::new(2e11, 2e3).unwrap(), Frictionless);
    check(
        "feng_owen_frictionless",
        "eq. 7 with damping, no friction; a pressed pack in a box",
        records(pressed_pack(law, 2e-7)),
    );
}

#[test]
fn feng_owen_coulomb_spring() {
    let law = Composite::new(
        FengOwen::new(2e11, 2e3).unwrap(),
        CoulombSpring::new(1e8, 0.4).unwrap(),
    );
    check(
        "feng_owen_coulomb_spring",
        "eqs. 7 + 9; a pressed pack in a box",
        records(pressed_pack(law, 2e-7)),
    );
}

#[test]
fn feng_owen_viscous_coulomb() {
    let law = Composite::new(
        FengOwen::new(2e11, 2e3).unwrap(),
        ViscousCoulomb::new(0.5, 1e3).unwrap(),
    );
    check(
        "feng_owen_viscous_coulomb",
        "eqs. 7 + 8; a pressed pack in a box",
        records(pressed_pack(law, 2e-7)),
    );
}

#[test]
fn tillemans_herrmann_viscous_coulomb() {
    let law = Composite::new(
        TillemansHerrmann::new(1e7, 2e3).unwrap(),
        ViscousCoulomb::new(0.5, 1e3).unwrap(),
    );
    check(
        "tillemans_herrmann_viscous_coulomb",
        "eqs. 5 + 8; a pressed pack in a box",
        records(pressed_pack(law, 2e-7)),
    );
}

#[test]
fn tillemans_herrmann_coulomb_spring() {
    let law = Composite::new(
        TillemansHerrmann::new(1e7, 2e3).unwrap(),
        CoulombSpring::new(1e8, 0.4).unwrap(),
    );
    check(
        "tillemans_herrmann_coulomb_spring",
        "eqs. 5 + 9; a pressed pack in a box",
        records(pressed_pack(law, 2e-7)),
    );
}

#[test]
fn brittle_beam() {
    let params =
        BrittleBeamParameters::new(BeamElasticity::from_poisson(1e10, 0.2).unwrap(), 2e-3, 5e-3)
            .unwrap();
    check(
        "brittle_beam",
        "eq. 13 beams (ε_max = 2e-3) on a Voronoi lattice, pulled",
        records(pulled_lattice(
            BrittleBeam::new(params),
            DVec2::new(2.0, 0.5),
            2e-7,
        )),
    );
}

#[test]
fn damage_beam() {
    check(
        "damage_beam",
        "eq. 15 damage beams (glued nuts) on a Voronoi lattice, pulled",
        records(pulled_lattice(
            DamageBeam::new(DamageBeamParameters::glued_nuts()),
            DVec2::new(2.0, 0.5),
            2e-7,
        )),
    );
}

#[test]
fn softening_interface() {
    check(
        "softening_interface",
        "the softening interface (concrete matrix) on a Voronoi lattice, pulled",
        records(pulled_lattice(
            SofteningInterface::new(InterfaceParameters::concrete_matrix()),
            DVec2::new(0.5, 0.1),
            2e-8,
        )),
    );
}

/// The comparison itself: the stored scene with its stiffness changed by one part in a
/// million fails it, and the message names the file, a label and both values.
#[test]
fn a_changed_law_fails_the_comparison() {
    if std::env::var_os(REGENERATE).is_some() {
        return;
    }
    let law = Composite::new(
        FengOwen::new(2e11 * (1.0 + 1e-6), 2e3).unwrap(),
        Frictionless,
    );
    let got = records(pressed_pack(law, 2e-7));
    let err = std::panic::catch_unwind(|| {
        check("feng_owen_frictionless", "", got);
    })
    .expect_err("a stiffness changed by 1e-6 must fail");
    let msg = err.downcast_ref::<String>().cloned().unwrap_or_default();
    assert!(
        msg.contains("feng_owen_frictionless.txt")
            && msg.contains("expected")
            && msg.contains("got"),
        "{msg}"
    );
}
