//! Patch test of the softening interface lattice (Section 4.3): a uniform strain imposed on
//! a Voronoi lattice of interfaces gives the stress of the affine formula, and the
//! lattice's modulus follows how the interface stiffness is read.
//!
//! The paper gives the interface stiffness of its concrete as k_n = 2000 kN/cm²,
//! k_t = 600 kN/cm² (Section 6.2.3), a stress. Read per centimetre of interface it is a
//! stiffness per unit area, 2e12 N/m³, the same for every pair: then the lattice's modulus
//! grows with the cell size. Read as a modulus E of the pair, divided by the distance L of
//! the two centroids (k = E/L per unit area), the lattice's modulus is a material constant.
//!
//! The independent numbers:
//! * the affine stress: with every centroid moved by the strain ε and no rotation, each
//!   interface opens by the jump u = ε·d (d from centroid i to centroid j) all along its
//!   edge, and carries h·t·(k_n (u·n) n + k_t (u·t) t); the stress is the virial
//!   σ = (1/A) Σ f ⊗ d over the interfaces. The simulation's forces on the particles must
//!   give the same σ = −(1/A) Σ_i F_i ⊗ x_i to round-off;
//! * the closed form for the modulus reading: in a Voronoi tessellation of generators the
//!   centroid vector d is nearly normal to the shared edge and the edges' areas h·L/2 add
//!   up to the specimen's area, so for an isotropic lattice
//!   σ₁₁/ε₁₁ = 2·(E_n⟨n₁⁴⟩ + E_t⟨n₁²n₂²⟩) = (3E_n + E_t)/4 under ε = diag(ε₁₁, 0).

use dem_core::bonds_from_adjacency_with;
use dem_core::cohesion::{InterfaceParameters, InterfaceSpec, SofteningInterface};
use dem_core::mesh::{Outline, RandomLattice, Specimen};
use dem_core::prelude::*;

/// Side of the square specimen (m): the paper's 10 cm.
const SIZE: f64 = 0.1;
/// The imposed strain ε₁₁ (a jump of about 1e-9 m per interface: elastic, linear).
const STRAIN: f64 = 1e-6;
/// The paper's k_n and k_t as moduli (Pa): 2000 and 600 kN/cm².
const E_N: f64 = 2e10;
const E_T: f64 = 6e9;

#[derive(Clone, Copy, PartialEq)]
enum Reading {
    PerArea,
    Modulus,
}

/// The interface of the pair with centroids `d` apart: per unit area k = E/1 cm (the
/// paper's stiffness per cm of interface) or k = E/|d|. Strengths far above any stress
/// here, so the interface stays elastic.
fn spec(reading: Reading, d: DVec2) -> InterfaceSpec {
    let length = match reading {
        Reading::PerArea => 0.01,
        Reading::Modulus => d.length(),
    };
    InterfaceSpec {
        normal_stiffness: E_N / length,
        tangential_stiffness: E_T / length,
        ..InterfaceSpec::concrete_matrix().scaled(1.0, 1.0, 1e6)
    }
}

struct Patch {
    /// σ₁₁/ε₁₁ from the simulation's forces (Pa).
    modulus: f64,
    /// The same from the affine formula (Pa).
    predicted: f64,
    /// The largest difference of any stress component between the two, over |σ₁₁|.
    mismatch: f64,
}

fn patch(reading: Reading, spacing: f64, seed: u64) -> Patch {
    let outline = Outline::rectangle(DVec2::ZERO, DVec2::splat(SIZE)).unwrap();
    let specimen: Specimen = RandomLattice::new(spacing, 1.0, seed)
        .unwrap()
        .build(&outline)
        .unwrap();
    let model = SofteningInterface::new(InterfaceParameters::concrete_matrix());
    let bonds = bonds_from_adjacency_with(&specimen, 1.0, |_, _, g| {
        let parameters = InterfaceParameters::new(spec(reading, g.centres[1] - g.centres[0]))?;
        model.bond_with(g, &parameters)
    })
    .unwrap();
    let strain = |x: DVec2| DVec2::new((1.0 + STRAIN) * x.x, x.y);
    let particles = specimen.cells().iter().map(|c| {
        Particle::new(
            c.polygon.clone(),
            Pose::from_position(strain(c.centroid)),
            2500.0,
        )
    });
    let sim = Simulation::builder(Composite::new(
        TillemansHerrmann::new(1e9, 0.0).unwrap(),
        Frictionless,
    ))
    .particles(particles)
    .cohesion(model, bonds)
    .dt(1e-9)
    .build()
    .unwrap();
    let area = SIZE * SIZE;
    // From the simulation: the forces that hold the particles in the affine state.
    let mut sim_stress = [[0.0; 2]; 2];
    for i in 0..sim.particle_count() {
        let f = sim.force(i);
        let x = sim.position(i);
        for (a, fa) in [f.x, f.y].into_iter().enumerate() {
            for (b, xb) in [x.x, x.y].into_iter().enumerate() {
                sim_stress[a][b] -= fa * xb / area;
            }
        }
    }
    // From the affine formula, edge by edge.
    let cells = specimen.cells();
    let mut predicted = [[0.0; 2]; 2];
    for e in specimen.adjacency() {
        let [i, j] = e.pair.map(|k| k as usize);
        let d0 = cells[j].centroid - cells[i].centroid;
        let d = strain(cells[j].centroid) - strain(cells[i].centroid);
        let jump = d - d0;
        let s = spec(reading, d0);
        let t = (e.endpoints[1] - e.endpoints[0]).normalize();
        let n = t.perp();
        let force = e.length
            * (s.normal_stiffness * jump.dot(n) * n + s.tangential_stiffness * jump.dot(t) * t);
        for (a, fa) in [force.x, force.y].into_iter().enumerate() {
            for (b, db) in [d.x, d.y].into_iter().enumerate() {
                predicted[a][b] += fa * db / area;
            }
        }
    }
    let scale = predicted[0][0].abs();
    let mismatch = (0..4)
        .map(|k| (sim_stress[k / 2][k % 2] - predicted[k / 2][k % 2]).abs() / scale)
        .fold(0.0, f64::max);
    Patch {
        modulus: sim_stress[0][0] / STRAIN,
        predicted: predicted[0][0] / STRAIN,
        mismatch,
    }
}

#[test]
fn interfaces_under_a_uniform_strain_give_the_affine_stress() {
    for reading in [Reading::PerArea, Reading::Modulus] {
        for spacing in [0.005, 0.0025] {
            let p = patch(reading, spacing, 7);
            // The jump is ~1e-9 m against positions of ~0.1 m: the forces carry a relative
            // round-off of ~1e-16·0.1/1e-9·(a few) ≈ 1e-7.
            assert!(
                p.mismatch < 1e-5,
                "spacing {spacing}: simulation {:e} Pa, formula {:e} Pa, mismatch {:e}",
                p.modulus,
                p.predicted,
                p.mismatch
            );
        }
    }
}

#[test]
fn the_modulus_reading_makes_the_lattice_modulus_independent_of_the_cell_size() {
    let closed_form = (3.0 * E_N + E_T) / 4.0;
    let coarse = patch(Reading::Modulus, 0.005, 7).modulus;
    let fine = patch(Reading::Modulus, 0.0025, 7).modulus;
    println!(
        "modulus reading: {coarse:e} Pa at 5 mm, {fine:e} Pa at 2.5 mm, closed form {closed_form:e} Pa"
    );
    for m in [coarse, fine] {
        // The lattice is isotropic only statistically and its centroids are not exactly
        // the generators (d is not exactly normal to the edge): a few per cent.
        assert!(
            (m / closed_form - 1.0).abs() < 0.1,
            "{m:e} against {closed_form:e}"
        );
    }
    assert!(
        (coarse / fine - 1.0).abs() < 0.05,
        "{coarse:e} at 5 mm, {fine:e} at 2.5 mm"
    );
}

#[test]
fn the_per_area_reading_makes_the_lattice_modulus_grow_with_the_cell_size() {
    let coarse = patch(Reading::PerArea, 0.005, 7).modulus;
    let fine = patch(Reading::PerArea, 0.0025, 7).modulus;
    println!("per-area reading: {coarse:e} Pa at 5 mm, {fine:e} Pa at 2.5 mm");
    // k per unit area the same for every pair: σ ∝ k·L, twice the cells twice the modulus.
    assert!(
        (coarse / fine / 2.0 - 1.0).abs() < 0.1,
        "{coarse:e} at 5 mm, {fine:e} at 2.5 mm"
    );
}
