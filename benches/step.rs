//! One full time step on a dense, settled pack of 2500 hexagons (contacts established,
//! Feng–Owen + eq. 9, Gear predictor–corrector), on one thread and on all threads.
//!
//! Run with `cargo bench --bench step`; figures in `docs/performance.md`.

use criterion::{Criterion, criterion_group, criterion_main};
use dem_core::prelude::*;
use std::hint::black_box;

#[path = "../examples/common/honeycomb.rs"]
mod honeycomb;

/// Side of the pack in hexagons.
const SIDE: usize = 50;

/// The honeycomb pack (`examples/common/honeycomb.rs`) in a box with gravity, after 300
/// steps of settling.
pub fn hexagon_pack() -> Simulation<Composite<FengOwen, CoulombSpring>> {
    let r = honeycomb::RADIUS;
    let particles = honeycomb::hexagons(SIDE).unwrap();
    let width = honeycomb::box_width(SIDE);
    let law = Composite::new(
        FengOwen::new(1e12, 1e4).unwrap(),
        CoulombSpring::new(1e8, 0.29).unwrap(),
    );
    let mut sim = Simulation::builder(law)
        .particles(particles)
        .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap())
        .wall(Wall::half_plane(DVec2::new(-0.25 * r, 0.0), DVec2::X).unwrap())
        .wall(Wall::half_plane(DVec2::new(width, 0.0), -DVec2::X).unwrap())
        .gravity(DVec2::new(0.0, -9.81))
        .dt(2e-7)
        .build()
        .unwrap();
    sim.run(300, &mut ()).unwrap();
    sim
}

fn bench_step(c: &mut Criterion) {
    let mut g = c.benchmark_group("hexagon_pack_2500");
    g.sample_size(30);
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    for n in [1, threads] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap();
        let mut sim = pool.install(hexagon_pack);
        eprintln!(
            "{n} thread(s): {} particles, {} candidate pairs, {} contacts ({:.2} per particle)",
            sim.particle_count(),
            sim.candidate_pair_count(),
            sim.contact_count(),
            sim.contact_count() as f64 / sim.particle_count() as f64
        );
        g.bench_function(format!("step_{n}_threads"), |b| {
            b.iter(|| {
                pool.install(|| sim.step().unwrap());
                black_box(sim.time())
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
