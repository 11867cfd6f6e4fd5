//! Fuzzing of the checkpoint reader (issue 12), with the fuzz cases of
//! `dem-geom/tests/common/fuzz.rs`: random bytes; random payloads in a well-formed frame
//! (magic, version, length, a correct checksum), so that they reach the decoder; the
//! payload of a real checkpoint with random byte edits, framed again with a correct
//! checksum, so that they get past the integrity check; and a real checkpoint with one
//! value of its state (a number, an array, a whole sub-object) replaced through its JSON
//! form, so that they reach `Simulation::from_checkpoint`'s checks.
//!
//! A case passes when `dem_io::from_bytes` returns, with a simulation or an error, without
//! panicking, and a simulation it accepts takes a few steps, each returning `Ok` or a
//! `DemError`, without panicking either. Two samples: a frictional pack with walls (Gear)
//! and a lattice of brittle beams (Verlet).

mod common;
#[path = "../../dem-geom/tests/common/fuzz.rs"]
mod fuzz;

use common::{Law, framed, law};
use dem_core::Checkpoint;
use dem_core::bonds_from_adjacency;
use dem_core::cohesion::{BrittleBeam, BrittleBeamParameters, CohesionModel};
use dem_core::contact::ContactLaw;
use dem_core::integrate::Integrator;
use dem_core::mesh::{Outline, RandomLattice};
use dem_core::prelude::*;
use proptest::prelude::*;
use serde::Serialize;
use serde::de::DeserializeOwned;

/// A pack of six squares in a box, after a few steps: contacts with friction history,
/// walls, an integrator history.
fn pack() -> Simulation<Law> {
    let sq = ConvexPolygon::rectangle(0.01, 0.01).unwrap();
    let particles = (0..6).map(|k| {
        let pose = Pose::new(
            DVec2::new(0.0105 * (k % 3) as f64, 0.0052 + 0.0104 * (k / 3) as f64),
            0.01 * k as f64,
        );
        Particle::new(sq.clone(), pose, 2500.0).with_velocity(DVec2::new(0.01, -0.02), 0.5)
    });
    let mut sim = Simulation::builder(law())
        .particles(particles)
        .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap())
        .wall(Wall::half_plane(DVec2::new(-0.0052, 0.0), DVec2::X).unwrap())
        .gravity(DVec2::new(0.0, -9.81))
        .dt(1e-7)
        .build()
        .unwrap();
    sim.run(30, &mut ()).unwrap();
    sim
}

type Bonded = Simulation<Law, BrittleBeam, VelocityVerlet>;

/// A 3 cm × 3 cm Voronoi lattice glued by brittle beams, after a few steps.
fn lattice() -> Bonded {
    let model = BrittleBeam::new(BrittleBeamParameters::l_shape());
    let outline = Outline::rectangle(DVec2::ZERO, DVec2::new(0.03, 0.03)).unwrap();
    let specimen = RandomLattice::new(0.01, 1.0, 3)
        .unwrap()
        .build(&outline)
        .unwrap();
    let bonds = bonds_from_adjacency(&model, &specimen, 1.0).unwrap();
    let particles = specimen
        .cells()
        .iter()
        .map(|c| Particle::new(c.polygon.clone(), c.pose(), 2400.0));
    let mut sim: Bonded = Simulation::builder(law())
        .particles(particles)
        .motion(&[0], Motion::Fixed)
        .motion(
            &[1],
            Motion::Prescribed {
                velocity: DVec2::new(0.0, 1e-3),
                angular_velocity: 0.0,
            },
        )
        .cohesion(model, bonds)
        .integrator(VelocityVerlet)
        .dt(1e-8)
        .build()
        .unwrap();
    sim.run(30, &mut ()).unwrap();
    sim
}

/// Loads `bytes`; an accepted simulation takes five steps. Returns whether it was accepted.
fn load_and_step<C, B, I>(bytes: &[u8]) -> bool
where
    C: ContactLaw,
    B: CohesionModel,
    I: Integrator,
    Checkpoint<C, B, I>: DeserializeOwned,
{
    match dem_io::from_bytes::<C, B, I>(bytes) {
        Err(_) => false,
        Ok(mut sim) => {
            for _ in 0..5 {
                if sim.step().is_err() {
                    break;
                }
            }
            true
        }
    }
}

/// The four inputs of `case` against the checkpoint of `sim`.
fn fuzz_checkpoint<C, B, I>(
    sim: &Simulation<C, B, I>,
    case: &fuzz::Case,
) -> Result<(), TestCaseError>
where
    C: ContactLaw + Clone,
    B: CohesionModel + Clone,
    I: Integrator + Clone,
    Checkpoint<C, B, I>: Serialize + DeserializeOwned,
{
    let file = dem_io::to_bytes(sim).unwrap();
    let types = dem_io::inspect(&file).unwrap().types;
    // The sample itself loads (else the cases fuzz nothing).
    prop_assert!(load_and_step::<C, B, I>(&file), "the sample is refused");

    // Random bytes, alone and as a framed payload.
    prop_assert!(
        !load_and_step::<C, B, I>(&case.raw),
        "random bytes were accepted"
    );
    load_and_step::<C, B, I>(&framed(&types, &case.raw));

    // The real payload with byte edits, framed again so that the checksum holds.
    let payload = postcard::to_allocvec(&sim.to_checkpoint()).unwrap();
    let mut edited = payload.clone();
    for &(at, byte, kind) in &case.edits {
        let len = edited.len();
        match kind {
            0 if len > 0 => edited[at % len] = byte,
            1 => edited.insert(at % (len + 1), byte),
            2 if len > 0 => {
                edited.remove(at % len);
            }
            _ => {}
        }
    }
    load_and_step::<C, B, I>(&framed(&types, &edited));

    // One value of the state replaced through its JSON form.
    let json = serde_json::to_string(&sim.to_checkpoint()).unwrap();
    let replaced = fuzz::with_replaced_node(&json, case.node, &case.replacement);
    if let Ok(checkpoint) = serde_json::from_str::<Checkpoint<C, B, I>>(&replaced) {
        load_and_step::<C, B, I>(&framed(
            &types,
            &postcard::to_allocvec(&checkpoint).unwrap(),
        ));
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    #[test]
    fn a_damaged_pack_checkpoint_never_panics(case in fuzz::case()) {
        thread_local!(static SAMPLE: Simulation<Law> = pack());
        SAMPLE.with(|sim| fuzz_checkpoint(sim, &case))?;
    }

    #[test]
    fn a_damaged_lattice_checkpoint_never_panics(case in fuzz::case()) {
        thread_local!(static SAMPLE: Bonded = lattice());
        SAMPLE.with(|sim| fuzz_checkpoint(sim, &case))?;
    }
}
