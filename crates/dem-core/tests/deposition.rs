//! A porous specimen (Fig. 18): a dense random lattice shrunk and rotated particle by
//! particle, poured under gravity into a box until at rest, its top cut flat.

use dem_core::Deposition;
use dem_core::mesh::{Outline, Porosity, RandomLattice, porous};
use dem_core::prelude::*;

#[test]
fn porous_specimen_is_deposited_and_cut() {
    let (width, height) = (0.1, 0.12);
    let outline = Outline::rectangle(DVec2::ZERO, DVec2::new(width, height)).unwrap();
    let dense = RandomLattice::new(0.01, 1.0, 5)
        .unwrap()
        .build(&outline)
        .unwrap();
    let shrunk = porous(&dense, &Porosity::paper(9)).unwrap();
    let particles: Vec<Particle> = shrunk
        .specimen
        .cells()
        .iter()
        .map(|c| Particle::new(c.polygon.clone(), c.pose(), 2500.0))
        .collect();
    let solid: f64 = particles.iter().map(|p| p.shape.area()).sum();
    // Soft contacts and a coarse step for speed: E_n = 1e7 Pa resolves a contact of these
    // particles with tens of steps at Δt = 5e-6 s, half the step the Gear corrector
    // allows the smallest of them in a dense pack; friction lets the pile stop.
    let law = Composite::new(
        TillemansHerrmann::new(1e7, 2e3).unwrap(),
        CoulombSpring::new(5e6, 0.5).unwrap(),
    );
    // About 0.4 of the dense area stays solid: the pile is ~5.5 cm high; cut it at 4 cm.
    let cut = 0.04;
    let dep = Deposition {
        left: 0.0,
        right: width,
        dt: 5e-6,
        max_time: 1.5,
        rest_fraction: 1e-5,
        check_every: 500,
        cut: Some(cut),
        ..Deposition::default()
    };
    let result = dep.run(particles, law).unwrap();
    assert!(result.at_rest, "not at rest after {} s", result.time);
    assert!(!result.particles.is_empty());
    // Nothing reaches above the cut, nothing leaves the box.
    for p in &result.particles {
        for v in p.shape.world_vertices(&p.pose) {
            assert!(v.y <= cut + 1e-12, "a vertex at y = {} above the cut", v.y);
            assert!(
                v.x > -1e-4 && v.x < width + 1e-4 && v.y > -1e-4,
                "outside the box: {v:?}"
            );
        }
    }
    // The kept particles fill less of the cut box than a dense lattice would (1.0): the
    // shrinking left pores. Their areas are those of the shrunk particles.
    let kept: f64 = result.particles.iter().map(|p| p.shape.area()).sum();
    let fraction = kept / (width * cut);
    assert!(
        fraction > 0.5 && fraction < 0.9,
        "solid fraction {fraction}"
    );
    assert!(kept < solid);
    assert_eq!(result.kept.len(), result.particles.len());
}
