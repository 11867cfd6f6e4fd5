//! An example and its scene file give the same bits (issue 13): `scenes/glued_nuts.toml`
//! run by the `dem` runner, and the glued nuts built by `examples/glued_nuts.rs`'s own
//! builder (`examples/common/glued_nuts.rs`) at the scene's speed, each for 1000 steps
//! (0.1 s, 0.1 mm of the upper row: the glue is past the onset of damage, ε₀·h ≈ 14 µm).
//! The runner's state is read back from the checkpoint it writes at the end.

#[allow(dead_code)]
#[path = "../examples/common/glued_nuts.rs"]
mod glued_nuts;

use dem_cli::{RunOptions, SceneFile};
use dem_core::cohesion::{DamageBeam, DamageBeamParameters};
use dem_core::prelude::*;
use glued_nuts::Law;

const STEPS: u64 = 1000;

#[test]
fn the_glued_nuts_scene_gives_the_examples_bits() {
    let dir = std::env::temp_dir().join(format!("dem-scene-pairs-{}", std::process::id()));
    let text = include_str!("../scenes/glued_nuts.toml").replace(
        "[output]\n",
        &format!("[output]\ncheckpoint_every = {STEPS}\n"),
    );
    let file = SceneFile::parse(&text, None).unwrap().with_steps(STEPS);
    let options = RunOptions {
        out: Some(dir.clone()),
        progress: false,
        announce: false,
    };
    let report = file.run(&options).unwrap();
    assert_eq!(report.steps, STEPS);
    let from_scene: Simulation<Law, DamageBeam, VelocityVerlet> =
        dem_io::load_checkpoint(dir.join("checkpoint.ckpt")).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();

    // The scene's speed, 1 mm/s, from the first step (the example ramps up to its own).
    let example = glued_nuts::glued_nuts(
        DamageBeamParameters::glued_nuts(),
        0.0,
        1e-3,
        VelocityVerlet,
    )
    .unwrap();
    let mut sim = example.builder.build().unwrap();
    sim.run(STEPS, &mut ()).unwrap();

    assert_eq!(from_scene.step_count(), sim.step_count());
    assert!(
        sim.bond_states().any(|(_, beam)| beam.damage() > 0.0),
        "the glue is damaged"
    );
    for i in 0..sim.particle_count() {
        let (a, b) = (from_scene.dofs()[i], sim.dofs()[i]);
        assert_eq!(
            a.q.to_array().map(f64::to_bits),
            b.q.to_array().map(f64::to_bits),
            "nut {i}"
        );
        assert_eq!(
            a.v.to_array().map(f64::to_bits),
            b.v.to_array().map(f64::to_bits),
            "nut {i}"
        );
    }
    assert_eq!(from_scene.energy(), sim.energy());
    assert_eq!(from_scene.bond_count(), sim.bond_count());
}
