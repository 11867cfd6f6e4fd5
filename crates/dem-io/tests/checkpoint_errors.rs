//! A damaged, truncated, foreign, future or mistyped checkpoint gives its typed error; a
//! checkpoint whose state fails the checks gives the `DemError` that names what is wrong;
//! no damage panics or loads silently.

mod common;

use common::{Law, framed, law};

use dem_core::cohesion::{BrittleBeam, BrittleBeamParameters};
use dem_core::mesh::{Outline, RandomLattice};
use dem_core::prelude::*;
use dem_core::{Checkpoint, bonds_from_adjacency};
use dem_io::{CheckpointError, FORMAT_VERSION};

/// A small pack after a few steps: contacts, walls, a history.
fn small() -> Simulation<Law> {
    let mut b = Simulation::builder(law()).particles(common::gas(1, 3, 0.004, 0.0078, 1.0, 10.0));
    for w in common::box_walls(0.012) {
        b = b.wall(w);
    }
    let dt = 0.3 * b.stable_dt().unwrap().dt;
    let mut sim = b.dt(dt).build().unwrap();
    sim.run(20, &mut ()).unwrap();
    sim
}

fn load(bytes: &[u8]) -> Result<Simulation<Law>, CheckpointError> {
    dem_io::from_bytes(bytes)
}

/// The file of a checkpoint changed through its JSON form by `edit`.
fn edited(sim: &Simulation<Law>, edit: impl FnOnce(&mut serde_json::Value)) -> Vec<u8> {
    let info = dem_io::inspect(&dem_io::to_bytes(sim).unwrap()).unwrap();
    let mut json = serde_json::to_value(sim.to_checkpoint()).unwrap();
    edit(&mut json);
    let checkpoint: Checkpoint<Law, NoCohesion, GearPc5> = serde_json::from_value(json).unwrap();
    framed(&info.types, &postcard::to_allocvec(&checkpoint).unwrap())
}

#[test]
fn the_documented_layout_is_the_written_one() {
    let sim = small();
    let bytes = dem_io::to_bytes(&sim).unwrap();
    let info = dem_io::inspect(&bytes).unwrap();
    let payload = postcard::to_allocvec(&sim.to_checkpoint()).unwrap();
    assert_eq!(framed(&info.types, &payload), bytes);
    assert!(load(&bytes).is_ok());
}

#[test]
fn a_truncated_file_is_truncated() {
    let bytes = dem_io::to_bytes(&small()).unwrap();
    for keep in [
        bytes.len() - 1,
        bytes.len() - 4,
        bytes.len() / 2,
        21,
        19,
        12,
        5,
        0,
    ] {
        let err = load(&bytes[..keep]).unwrap_err();
        assert!(
            matches!(err, CheckpointError::Truncated { found, .. } if found == keep as u64),
            "cut at {keep}: {err}"
        );
    }
}

#[test]
fn a_flipped_byte_is_caught_by_the_checksum() {
    let bytes = dem_io::to_bytes(&small()).unwrap();
    let mut damaged = bytes.clone();
    damaged[bytes.len() / 2] ^= 0x10;
    assert!(matches!(load(&damaged), Err(CheckpointError::Corrupt(_))));
    // Every single flipped byte anywhere is refused, never loaded, never a panic.
    for at in 0..bytes.len() {
        let mut damaged = bytes.clone();
        damaged[at] ^= 0x01;
        assert!(load(&damaged).is_err(), "a flip at byte {at} loaded");
    }
}

#[test]
fn a_file_of_something_else_is_not_a_checkpoint() {
    let mut bytes = dem_io::to_bytes(&small()).unwrap();
    bytes[0] = b'X';
    assert!(matches!(load(&bytes), Err(CheckpointError::NotACheckpoint)));
    assert!(matches!(
        load(b"{\"json\": true}"),
        Err(CheckpointError::NotACheckpoint)
    ));
    assert!(matches!(load(b"xy"), Err(CheckpointError::NotACheckpoint)));
}

#[test]
fn a_future_version_is_unsupported() {
    let mut bytes = dem_io::to_bytes(&small()).unwrap();
    bytes[8..12].copy_from_slice(&(FORMAT_VERSION + 1).to_le_bytes());
    let err = load(&bytes).unwrap_err();
    assert!(
        matches!(err, CheckpointError::UnsupportedVersion { found, supported }
            if found == FORMAT_VERSION + 1 && supported == FORMAT_VERSION),
        "{err}"
    );
    assert!(
        err.to_string()
            .contains(&format!("version {} is not supported", FORMAT_VERSION + 1)),
        "{err}"
    );
}

#[test]
fn other_types_are_named() {
    let bytes = dem_io::to_bytes(&small()).unwrap();
    let as_verlet = dem_io::from_bytes::<Law, NoCohesion, VelocityVerlet>(&bytes);
    let Err(CheckpointError::WrongTypes { expected, found }) = as_verlet else {
        panic!("loaded as the wrong integrator");
    };
    assert!(expected.contains("VelocityVerlet") && found.contains("GearPc5"));
    let as_th =
        dem_io::from_bytes::<Composite<TillemansHerrmann, CoulombSpring>, NoCohesion, GearPc5>(
            &bytes,
        );
    assert!(matches!(as_th, Err(CheckpointError::WrongTypes { .. })));
    let as_brittle = dem_io::from_bytes::<Law, BrittleBeam, GearPc5>(&bytes);
    assert!(matches!(
        as_brittle,
        Err(CheckpointError::WrongTypes { .. })
    ));
}

#[test]
fn an_intact_file_with_a_bad_state_is_invalid() {
    let sim = small();
    // A negative mass: the builder's check, naming the particle.
    let bad = edited(&sim, |j| j["bodies"]["mass"][2] = (-1.0).into());
    match load(&bad) {
        Err(CheckpointError::Invalid(DemError::InvalidParticle { index: 2, source })) => {
            assert_eq!(source.name, "mass")
        }
        other => panic!("{:?}", other.map(|_| ())),
    }
    // One velocity too few.
    let short = edited(&sim, |j| {
        j["dofs"].as_array_mut().unwrap().pop();
    });
    match load(&short) {
        Err(CheckpointError::Invalid(DemError::Invalid(e))) => {
            assert_eq!(e.name, "degrees of freedom")
        }
        other => panic!("{:?}", other.map(|_| ())),
    }
    // A wall contact naming a wall that does not exist.
    let far = edited(&sim, |j| {
        let pairs = j["wall_contacts"]["pairs"].as_array_mut().unwrap();
        pairs.push(serde_json::json!([0, 9]));
        j["wall_contacts"]["states"]
            .as_array_mut()
            .unwrap()
            .push(serde_json::json!([null, 0.0]));
        let result = j["wall_contacts"]["results"][0].clone();
        j["wall_contacts"]["results"]
            .as_array_mut()
            .unwrap()
            .push(result);
    });
    assert!(
        matches!(load(&far), Err(CheckpointError::Invalid(DemError::Invalid(e))) if e.name == "wall contacts")
    );
    // Candidate pairs that are not the neighbour list's.
    let unlisted = edited(&sim, |j| {
        j["particle_contacts"]["pairs"]
            .as_array_mut()
            .unwrap()
            .pop();
        j["particle_contacts"]["states"]
            .as_array_mut()
            .unwrap()
            .pop();
        j["particle_contacts"]["results"]
            .as_array_mut()
            .unwrap()
            .pop();
    });
    assert!(matches!(load(&unlisted), Err(CheckpointError::Invalid(_))));
    // A time step of zero.
    let stopped = edited(&sim, |j| j["clock"]["dt"] = 0.0.into());
    assert!(
        matches!(load(&stopped), Err(CheckpointError::Invalid(DemError::Invalid(e))) if e.name == "dt")
    );
    // A particle's saved area that is not its shape's.
    let reshaped = edited(&sim, |j| j["bodies"]["shapes"][0]["area"] = 1.0.into());
    assert!(matches!(
        load(&reshaped),
        Err(CheckpointError::Invalid(DemError::Polygon(_)))
    ));
    // A prescribed mask with a bit that means nothing.
    let masked = edited(&sim, |j| j["bodies"]["prescribed"][0] = 8.into());
    assert!(matches!(
        load(&masked),
        Err(CheckpointError::Invalid(DemError::InvalidParticle {
            index: 0,
            ..
        }))
    ));
}

#[test]
fn bonds_naming_missing_particles_are_invalid() {
    type Bonded = Simulation<Law, BrittleBeam, VelocityVerlet>;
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
    let sim: Bonded = Simulation::builder(law())
        .particles(particles)
        .cohesion(model, bonds)
        .integrator(VelocityVerlet)
        .dt(1e-8)
        .build()
        .unwrap();
    let bytes = dem_io::to_bytes(&sim).unwrap();
    let info = dem_io::inspect(&bytes).unwrap();
    let n = sim.particle_count() as u64;
    let mut json = serde_json::to_value(sim.to_checkpoint()).unwrap();
    let last = json["bonds"]["pairs"].as_array().unwrap().len() - 1;
    json["bonds"]["pairs"][last][1] = (n + 5).into();
    let checkpoint: Checkpoint<Law, BrittleBeam, VelocityVerlet> =
        serde_json::from_value(json).unwrap();
    let bad = framed(&info.types, &postcard::to_allocvec(&checkpoint).unwrap());
    let err = dem_io::from_bytes::<Law, BrittleBeam, VelocityVerlet>(&bad).unwrap_err();
    assert!(
        matches!(
            err,
            CheckpointError::Invalid(DemError::InvalidBond {
                reason: "no such particle",
                ..
            })
        ),
        "{err}"
    );
}

#[test]
fn garbage_with_a_valid_checksum_never_panics() {
    // A payload changed after the checksum was computed (a writer's bug, say): every
    // outcome but a panic is allowed, and most are errors.
    let sim = small();
    let bytes = dem_io::to_bytes(&sim).unwrap();
    let info = dem_io::inspect(&bytes).unwrap();
    let payload = postcard::to_allocvec(&sim.to_checkpoint()).unwrap();
    let mut state = 7u64;
    let mut errors = 0;
    for round in 0..400 {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let mut p = payload.clone();
        let at = (state >> 33) as usize % p.len();
        p[at] = (state >> 17) as u8;
        if round % 4 == 0 {
            p.truncate(at.max(1));
        }
        if load(&framed(&info.types, &p)).is_err() {
            errors += 1;
        }
    }
    assert!(errors > 100, "{errors}");
}

#[test]
fn saving_is_atomic_and_leaves_no_temporary_file() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("dem-io-atomic-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("run.ckpt");
    std::fs::write(&path, b"an older file").unwrap();
    let sim = small();
    dem_io::save_checkpoint(&path, &sim).unwrap();
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["run.ckpt"]);
    assert_eq!(
        std::fs::read(&path).unwrap(),
        dem_io::to_bytes(&sim).unwrap()
    );
    // A directory that does not exist: an I/O error, and the target is untouched.
    let nowhere = dir.join("missing").join("run.ckpt");
    assert!(matches!(
        dem_io::save_checkpoint(&nowhere, &sim),
        Err(CheckpointError::Io(_))
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}
