//! Scenes and comparisons shared by the checkpoint tests.
#![allow(dead_code)]

use dem_core::prelude::*;
use dem_io::{FORMAT_VERSION, MAGIC};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A random convex polygon with 5 to 8 vertices on an ellipse of mean radius `size`.
pub fn random_polygon(rng: &mut ChaCha8Rng, size: f64) -> ConvexPolygon {
    loop {
        let n = rng.random_range(5..=8);
        let mut angles: Vec<f64> = (0..n)
            .map(|_| rng.random_range(0.0..std::f64::consts::TAU))
            .collect();
        angles.sort_by(f64::total_cmp);
        let (sx, sy) = (rng.random_range(0.7..1.3), rng.random_range(0.7..1.3));
        let v: Vec<DVec2> = angles
            .iter()
            .map(|a| DVec2::new(sx * a.cos(), sy * a.sin()) * size)
            .collect();
        if let Ok(p) = ConvexPolygon::new(&v)
            && p.area() > 0.5 * size * size
        {
            return p;
        }
    }
}

/// `per_row²` random polygons of mean radius `size` on a grid of pitch `pitch` centred on
/// the origin, with random velocities up to `speed` and angular velocities up to `spin`.
pub fn gas(
    seed: u64,
    per_row: usize,
    size: f64,
    pitch: f64,
    speed: f64,
    spin: f64,
) -> Vec<Particle> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let half = 0.5 * pitch * per_row as f64;
    (0..per_row * per_row)
        .map(|k| {
            let (r, c) = (k / per_row, k % per_row);
            let centre = DVec2::new(
                -half + pitch * (c as f64 + 0.5),
                -half + pitch * (r as f64 + 0.5),
            );
            let v = DVec2::from_angle(rng.random_range(0.0..std::f64::consts::TAU))
                * rng.random_range(0.3..1.0)
                * speed;
            let w = rng.random_range(-spin..spin);
            Particle::new(
                random_polygon(&mut rng, size),
                Pose::new(centre, rng.random_range(0.0..std::f64::consts::TAU)),
                2500.0,
            )
            .with_velocity(v, w)
        })
        .collect()
}

/// The four walls of the box [−half, half]², facing inwards.
pub fn box_walls(half: f64) -> Vec<Wall> {
    [DVec2::X, DVec2::Y, -DVec2::X, -DVec2::Y]
        .into_iter()
        .map(|n| Wall::half_plane(-n * half, n).unwrap())
        .collect()
}

/// Every bit a user reads of a run: step count, time, Δt, poses, velocities, forces, the
/// ledger, the contacts, the bonds and their states, the last events, the walls.
pub fn fingerprint<C, B, I>(sim: &Simulation<C, B, I>) -> Vec<u64>
where
    C: ContactLaw,
    B: CohesionModel,
    B::Bond: std::fmt::Debug,
    I: Integrator,
{
    let mut bits = vec![sim.step_count(), sim.time().to_bits(), sim.dt().to_bits()];
    let mut push = |xs: &[f64]| bits.extend(xs.iter().map(|x| x.to_bits()));
    for i in 0..sim.particle_count() {
        let (p, v, f) = (sim.position(i), sim.velocity(i), sim.force(i));
        push(&[
            p.x,
            p.y,
            sim.angle(i),
            v.x,
            v.y,
            sim.angular_velocity(i),
            f.x,
            f.y,
            f.z,
        ]);
    }
    let e = sim.energy();
    push(&[
        e.kinetic,
        e.elastic,
        e.damping_dissipation,
        e.friction_dissipation,
        e.bond_dissipation,
        e.gravity_work,
        e.driver_work,
        e.load_work,
        e.numerical_damping,
        e.removed,
    ]);
    for r in sim.removed() {
        push(&[f64::from(r.particle), r.time, r.position.x, r.position.y]);
    }
    for c in sim.contacts() {
        push(&[c.point.x, c.point.y, c.force.x, c.force.y, c.overlap_area]);
    }
    for w in 0..sim.walls().len() {
        let (d, f) = (sim.wall_displacement(w), sim.wall_force(w));
        push(&[d.x, d.y, f.x, f.y]);
    }
    bits.push(sim.bond_count() as u64);
    bits.push(sim.broken_bond_count());
    bits.push(sim.neighbour_rebuilds());
    // The models' bond states, compared through their full-precision debug form.
    for (pair, state) in sim.bond_states() {
        bits.extend(pair.iter().map(|&k| u64::from(k)));
        bits.extend(format!("{state:?}").bytes().map(u64::from));
    }
    for e in sim.bond_events() {
        bits.extend([e.step, u64::from(e.pair[0]), u64::from(e.pair[1])]);
    }
    for e in sim.contact_events() {
        bits.extend(format!("{e:?}").bytes().map(u64::from));
    }
    bits
}

/// The frictional law of the checkpoint-error and checkpoint-fuzz tests.
pub type Law = Composite<FengOwen, CoulombSpring>;

/// Eq. 7 (E_n = 1e10 N/m⁴, γ_n = 100 1/s) with eq. 9 (k_t = 1e8 N/m, μ = 0.4).
pub fn law() -> Law {
    Composite::new(
        FengOwen::new(1e10, 1e2).unwrap(),
        CoulombSpring::new(1e8, 0.4).unwrap(),
    )
}

/// A checkpoint file around `types` and `payload`, laid out as the crate docs say, with a
/// correct checksum.
pub fn framed(types: &[String; 3], payload: &[u8]) -> Vec<u8> {
    let mut body = postcard::to_allocvec(types).unwrap();
    body.extend_from_slice(payload);
    let mut out = MAGIC.to_vec();
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(body.len() as u64).to_le_bytes());
    out.extend_from_slice(&body);
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    out
}
