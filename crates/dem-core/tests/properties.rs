//! Properties of whole simulations, checked on random scenes (proptest): forces are equal
//! and opposite and torques balance about any point; no contact law pulls; a damped scene
//! without external work never gains energy; a broken bond never comes back; the overlap
//! area is continuous as a polygon turns through vertex–vertex and parallel-edge
//! configurations.
//!
//! Every random scene is drawn from a seed (the shapes from `common::random_polygon`), so a
//! failing case is reproduced by its seed, which proptest prints.

mod common;

use std::collections::BTreeSet;

use common::*;
use dem_core::cohesion::{
    BondStatus, BrittleBeam, BrittleBeamParameters, DamageBeam, DamageBeamParameters,
};
use dem_core::geom::overlap;
use dem_core::mesh::{Outline, RandomLattice};
use dem_core::prelude::*;
use dem_core::{SimulationBuilder, bonds_from_adjacency};
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const EPS: f64 = f64::EPSILON;
const TAU: f64 = std::f64::consts::TAU;

/// The contact laws under test: both normal laws, each with the three tangential laws.
/// `damping` is the normal damping rate γ_n (1/s).
#[derive(Clone, Copy, Debug)]
enum Law {
    Feng(Tangential),
    Tillemans(Tangential),
}

#[derive(Clone, Copy, Debug)]
enum Tangential {
    Frictionless,
    CoulombSpring,
    ViscousCoulomb,
}

const TANGENTIAL: [Tangential; 3] = [
    Tangential::Frictionless,
    Tangential::CoulombSpring,
    Tangential::ViscousCoulomb,
];

fn law_strategy() -> impl Strategy<Value = Law> {
    (0..6usize).prop_map(|k| {
        let t = TANGENTIAL[k % 3];
        if k < 3 {
            Law::Feng(t)
        } else {
            Law::Tillemans(t)
        }
    })
}

/// Runs `$body` with `$law` bound to the composite of `$which` (a [`Law`]) with normal
/// damping `$damping`: one generic instantiation per combination.
macro_rules! with_law {
    ($which:expr, $damping:expr, |$law:ident| $body:expr) => {{
        // E_n chosen so that mm-sized overlaps of cm-sized polygons give forces of the
        // same order for both laws (eq. 7: t·E·A₀·b₀; eq. 5: t·E·A₀/d_c).
        let fo = FengOwen::new(2e11, $damping).unwrap();
        let th = TillemansHerrmann::new(1e8, $damping).unwrap();
        let cs = CoulombSpring::new(1e6, 0.4).unwrap();
        let vc = ViscousCoulomb::new(0.5, 1e3).unwrap();
        match $which {
            Law::Feng(Tangential::Frictionless) => {
                let $law = Composite::new(fo, Frictionless);
                $body
            }
            Law::Feng(Tangential::CoulombSpring) => {
                let $law = Composite::new(fo, cs);
                $body
            }
            Law::Feng(Tangential::ViscousCoulomb) => {
                let $law = Composite::new(fo, vc);
                $body
            }
            Law::Tillemans(Tangential::Frictionless) => {
                let $law = Composite::new(th, Frictionless);
                $body
            }
            Law::Tillemans(Tangential::CoulombSpring) => {
                let $law = Composite::new(th, cs);
                $body
            }
            Law::Tillemans(Tangential::ViscousCoulomb) => {
                let $law = Composite::new(th, vc);
                $body
            }
        }
    }};
}

/// The overlap area of two placed polygons (0 when apart).
fn area(a: &ConvexPolygon, pa: &Pose, b: &ConvexPolygon, pb: &Pose) -> f64 {
    overlap(a, pa, b, pb).map_or(0.0, |o| o.area)
}

/// Two random polygons of ~5 mm, the second placed along a random direction from the
/// first so that they overlap by `fraction` of the smaller area (found by bisection on
/// the distance), both with random velocities up to `speed` and spins up to `spin`.
fn random_pair(seed: u64, fraction: f64, speed: f64, spin: f64) -> [Particle; 2] {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let size = 0.005;
    let a = random_polygon(&mut rng, size);
    let b = random_polygon(&mut rng, size);
    let pa = Pose::new(
        DVec2::new(rng.random_range(-0.05..0.05), rng.random_range(-0.05..0.05)),
        rng.random_range(0.0..TAU),
    );
    let angle_b = rng.random_range(0.0..TAU);
    let dir = DVec2::from_angle(rng.random_range(0.0..TAU));
    let target = fraction * a.area().min(b.area());
    let place = |d: f64| Pose::new(pa.position + d * dir, angle_b);
    // At d = 0 the centroids coincide (area ≥ target for the fractions used); beyond the
    // sum of the radii they are apart.
    let (mut lo, mut hi) = (0.0, a.bounding_radius() + b.bounding_radius());
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if area(&a, &pa, &b, &place(mid)) > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let pb = place(lo);
    let mut kick = || {
        (
            DVec2::from_angle(rng.random_range(0.0..TAU)) * rng.random_range(0.0..speed),
            rng.random_range(-spin..spin),
        )
    };
    let (va, wa) = kick();
    let (vb, wb) = kick();
    [
        Particle::new(a, pa, 2500.0).with_velocity(va, wa),
        Particle::new(b, pb, 2500.0).with_velocity(vb, wb),
    ]
}

/// Builds `builder` with a time step of `fraction` of its stable step.
fn with_stable_dt<C, B, I>(
    builder: SimulationBuilder<C, B, I>,
    fraction: f64,
) -> Simulation<C, B, I>
where
    C: ContactLaw + Clone,
    B: CohesionModel + Clone,
    I: Integrator + Clone,
{
    let dt = fraction * builder.stable_dt().unwrap().dt;
    builder.dt(dt).build().unwrap()
}

/// Checks the balance of the forces and torques on the two particles and the sign of
/// every contact's normal force; returns the largest contact force seen.
fn check_pair_balance(sim: &impl SimulationView, q: DVec2) -> Result<f64, TestCaseError> {
    let (f0, f1) = (sim.force(0), sim.force(1));
    let (x0, x1) = (sim.position(0), sim.position(1));
    let (g0, g1) = (f0.truncate(), f1.truncate());
    // Equal and opposite: the simulation applies one pair result with both signs and
    // nothing else acts (no gravity, no walls), so the sum is 0 up to one rounding of
    // each component (≤ ε·|F| each); 4ε·(|F₀| + |F₁|) bounds it.
    let f_scale = g0.length() + g1.length();
    prop_assert!(
        (g0 + g1).length() <= 4.0 * EPS * f_scale,
        "forces {g0} and {g1} do not balance"
    );
    // Torques about q: τ₀ + τ₁ + (x₀ − q)×F₀ + (x₁ − q)×F₁ = 0 exactly in real numbers.
    // Each of the four terms is a cross product (two products and a difference: relative
    // error ≤ 3ε of |r|·|F|, plus the rounding of r = p − x or x − q, another ε), and the
    // sum of four terms adds ≤ 3ε of the sum of magnitudes S: 8ε·S covers it with room.
    let (r0, r1) = (x0 - q, x1 - q);
    let total = f0.z + f1.z + r0.perp_dot(g0) + r1.perp_dot(g1);
    let mut scale = r0.length() * g0.length() + r1.length() * g1.length();
    let contacts = sim.contacts();
    let mut largest = 0.0f64;
    for c in &contacts {
        // The moment arms of the pair's torques, |p − xᵢ|·|F|.
        scale += ((c.point - x0).length() + (c.point - x1).length()) * c.force.length();
        largest = largest.max(c.force.length());
        // No pull: the force on j along n is f_n·(n·n) + f_t·(t·n) with f_n ≥ 0; n·n and
        // t·n differ from 1 and 0 by round-off (≤ 2ε), so −4ε·|F| is the floor.
        let normal = c.force.dot(c.normal);
        prop_assert!(
            normal >= -4.0 * EPS * c.force.length(),
            "contact {:?} pulls: f·n = {normal:e}, force {}",
            c.pair,
            c.force
        );
    }
    prop_assert!(
        total.abs() <= 8.0 * EPS * scale.max(f64::MIN_POSITIVE),
        "torques about {q} do not balance: residual {total:e} against scale {scale:e}"
    );
    Ok(largest)
}

fn pair_case(law: Law, seed: u64, fraction: f64, damping: f64) -> Result<(), TestCaseError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
    let q = DVec2::new(rng.random_range(-0.2..0.2), rng.random_range(-0.2..0.2));
    // Up to 2 m/s and 400 rad/s (2 m/s at the rim): separating contacts whose dashpot
    // would pull, sliding contacts at the Coulomb cap.
    let particles = random_pair(seed, fraction, 2.0, 400.0);
    with_law!(law, damping, |law| {
        let builder = Simulation::builder(law)
            .particles(particles)
            .integrator(VelocityVerlet)
            // The overlaps are made on purpose (up to 3 % of the area); the guard is not
            // what is tested here.
            .unguarded();
        let mut sim = with_stable_dt(builder, 0.2);
        prop_assert_eq!(sim.contact_count(), 1, "the pair starts in contact");
        // (Its force may be zero: a fast-separating pair's dashpot is clamped.)
        check_pair_balance(&sim, q)?;
        // Some steps, so that the laws' histories (the Coulomb spring) act too.
        for _ in 0..40 {
            sim.step().unwrap();
            check_pair_balance(&sim, q)?;
        }
        Ok(())
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(192))]

    /// Random pairs, random poses and velocities, each of the six laws.
    #[test]
    fn pair_forces_balance_and_never_pull(
        law in law_strategy(),
        seed in any::<u64>(),
        fraction in 1e-4..3e-2f64,
        damping in prop_oneof![Just(0.0), 1e2..1e5f64],
    ) {
        pair_case(law, seed, fraction, damping)?;
    }
}

/// A damped gas of `count` random polygons in a closed box, no gravity; runs `steps` steps
/// and checks after each that kinetic + elastic energy has not risen above the lowest value
/// seen so far by more than `tolerance` of the initial energy. Also checks that no contact
/// (with a wall or a particle) pulls.
fn damped_gas_case<T: TangentialLaw + Clone>(
    tangential: T,
    seed: u64,
    damping: f64,
) -> Result<(), TestCaseError> {
    let half = 0.04;
    let law = Composite::new(FengOwen::new(2e11, damping).unwrap(), tangential);
    let mut b = Simulation::builder(law)
        .particles(gas(seed, 16, 0.005, half, 1.0, 50.0))
        .integrator(VelocityVerlet)
        .dt(1e-6);
    for w in box_walls(half) {
        b = b.wall(w);
    }
    let mut sim = b.build().unwrap();
    prop_assert_eq!(sim.contact_count(), 0);
    let e0 = sim.energy().kinetic + sim.energy().elastic;
    // Velocity Verlet conserves a shadow energy: kinetic + elastic oscillates during each
    // collision by O((ωΔt)²) of the energy in it and comes back. The undamped version of
    // this scene (`energy_conservation.rs`, 0.5 m/s) stays within 1e-5·E₀ at Δt = 2e-6,
    // i.e. ~3e-6 at 1e-6; at twice the speed the overlaps (and ω) grow, and a rise from a
    // dip back to the shadow level is at most twice the amplitude: 1e-4·E₀ is 10× that.
    // A law that creates energy (a dashpot pulling, friction pushing) gains far more.
    let tolerance = 1e-4 * e0;
    let mut lowest = e0;
    let mut contact_steps = 0;
    for _ in 0..15_000 {
        sim.step().unwrap();
        let e = sim.energy();
        let now = e.kinetic + e.elastic;
        prop_assert!(
            now <= lowest + tolerance,
            "step {}: energy {now:e} rose above the lowest {lowest:e} by {:e} (E₀ = {e0:e})",
            sim.step_count(),
            now - lowest
        );
        lowest = lowest.min(now);
        for c in sim.contacts() {
            let normal = c.force.dot(c.normal);
            prop_assert!(
                normal >= -4.0 * EPS * c.force.length(),
                "{:?} pulls",
                c.pair
            );
        }
        contact_steps += sim.contact_count();
    }
    prop_assert!(contact_steps > 100, "only {} contact-steps", contact_steps);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// Feng–Owen (eq. 7, which has a potential) with damping, each tangential law.
    #[test]
    fn damped_scene_never_gains_energy(
        tangential in 0..3usize,
        seed in any::<u64>(),
        damping in 1e2..2e4f64,
    ) {
        match TANGENTIAL[tangential] {
            Tangential::Frictionless => damped_gas_case(Frictionless, seed, damping)?,
            Tangential::CoulombSpring => {
                damped_gas_case(CoulombSpring::new(1e6, 0.4).unwrap(), seed, damping)?
            }
            Tangential::ViscousCoulomb => {
                damped_gas_case(ViscousCoulomb::new(0.5, 1e3).unwrap(), seed, damping)?
            }
        }
    }
}

/// A random Voronoi lattice (~6 cells of 1 cm on 3 × 2 cm) bonded by `model`, its left
/// side fixed and its right side pulled at `velocity`, run for `steps` steps; after every
/// step a pair reported broken (by the step's bond events) must be gone from
/// `bond_states()` and `bonds()` for good, and the broken count must be the number of
/// pairs gone. Returns the number of bonds broken.
fn pulled_lattice<M: CohesionModel + Clone>(
    model: M,
    seed: u64,
    velocity: DVec2,
    steps: u64,
) -> Result<u64, TestCaseError> {
    let outline = Outline::rectangle(DVec2::ZERO, DVec2::new(0.03, 0.02)).unwrap();
    let specimen = RandomLattice::new(0.01, 1.0, seed)
        .unwrap()
        .build(&outline)
        .unwrap();
    let bonds = bonds_from_adjacency(&model, &specimen, 1.0).unwrap();
    let initial: BTreeSet<[u32; 2]> = bonds.iter().map(|(p, _)| *p).collect();
    let left = specimen.group("left").to_vec();
    let right = specimen.group("right").to_vec();
    let law = Composite::new(FengOwen::new(2e14, 0.0).unwrap(), Frictionless);
    let builder = Simulation::builder(law)
        .particles(
            specimen
                .cells()
                .iter()
                .map(|c| Particle::new(c.polygon.clone(), c.pose(), 2400.0)),
        )
        .motion(&left, Motion::Fixed)
        .motion(
            &right,
            Motion::Prescribed {
                velocity,
                angular_velocity: 0.0,
            },
        )
        .cohesion(model, bonds)
        .integrator(VelocityVerlet);
    let mut sim = with_stable_dt(builder, 0.5);
    let mut broken = BTreeSet::new();
    for _ in 0..steps {
        sim.step().unwrap();
        for e in sim.bond_events() {
            if e.status == BondStatus::Broken {
                prop_assert!(broken.insert(e.pair), "{:?} broke twice", e.pair);
            }
        }
        let now: BTreeSet<[u32; 2]> = sim.bond_states().map(|(p, _)| p).collect();
        let listed: BTreeSet<[u32; 2]> = sim.bonds().iter().map(|b| b.pair).collect();
        prop_assert_eq!(&now, &listed);
        prop_assert!(now.is_subset(&initial), "a bond appeared from nowhere");
        prop_assert!(
            now.is_disjoint(&broken),
            "step {}: broken bonds {:?} are back",
            sim.step_count(),
            now.intersection(&broken).collect::<Vec<_>>()
        );
        prop_assert_eq!(sim.broken_bond_count(), broken.len() as u64);
        prop_assert_eq!(now.len() + broken.len(), initial.len());
    }
    Ok(broken.len() as u64)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(8))]

    /// Brittle beams (eq. 13) pulled apart in tension and shear.
    #[test]
    fn a_broken_brittle_beam_never_comes_back(
        seed in any::<u64>(),
        angle in -0.8..0.8f64,
        speed in 1.0..3.0f64,
    ) {
        let model = BrittleBeam::new(BrittleBeamParameters::l_shape());
        // Δt ≈ 6e-7 s (half the stable step): 2500 steps pull the right side by ≥ 1.5 mm,
        // more than ε_max = 0.03 of the 3 cm specimen.
        let broken = pulled_lattice(model, seed, DVec2::from_angle(angle) * speed, 2500)?;
        prop_assert!(broken > 0, "nothing broke");
    }

    /// Damage beams (eq. 15), which soften before they break.
    #[test]
    fn a_broken_damage_beam_never_comes_back(
        seed in any::<u64>(),
        angle in -0.8..0.8f64,
    ) {
        let model = DamageBeam::new(DamageBeamParameters::glued_nuts());
        // The softening localises in one row of beams: ε_m = 0.23 of ~1 cm, 2.3 mm, is
        // reached within 3000 steps of ~6e-7 s at 8 m/s (14 mm).
        let broken = pulled_lattice(model, seed, DVec2::from_angle(angle) * 8.0, 3000)?;
        prop_assert!(broken > 0, "nothing broke");
    }
}

/// The perimeter of a polygon.
fn perimeter(p: &ConvexPolygon) -> f64 {
    let v = p.vertices();
    (0..v.len())
        .map(|k| (v[(k + 1) % v.len()] - v[k]).length())
        .sum()
}

/// Sweeps B's angle over `θ₀ ± half` in `n` equal steps (θ₀ itself among them) at the
/// fixed centre `centre`, A fixed at the origin; checks that the area changes between
/// neighbouring angles by no more than the Lipschitz bound and returns the largest area.
///
/// The bound: turning B about its centroid at rate ω moves each point x of B's boundary
/// at speed |ω|·|x − c| ≤ |ω|·R_B (R_B its bounding radius), and the area of A ∩ B changes
/// only through the part of B's boundary inside A, whose length is at most B's perimeter
/// P_B: |dA₀/dθ| ≤ P_B·R_B, so |ΔA₀| ≤ P_B·R_B·Δθ. The areas themselves carry round-off
/// of ~ε·R² per vertex (the clipped vertices are computed to ~ε·R); 256ε·R² covers the two
/// areas of a difference.
fn sweep_is_lipschitz(
    a: &ConvexPolygon,
    b: &ConvexPolygon,
    centre: DVec2,
    theta0: f64,
    half: f64,
    n: usize,
) -> Result<f64, TestCaseError> {
    let pa = Pose::default();
    let step = 2.0 * half / (n - 1) as f64;
    let size = a.bounding_radius().max(b.bounding_radius());
    let bound = perimeter(b) * b.bounding_radius() * step + 256.0 * EPS * size * size;
    let mut previous: Option<(f64, f64)> = None;
    let mut largest = 0.0f64;
    for k in 0..n {
        // θ₀ exactly at k = (n − 1)/2.
        let theta = theta0 + (k as f64 - ((n - 1) / 2) as f64) * step;
        let now = area(a, &pa, b, &Pose::new(centre, theta));
        prop_assert!(now.is_finite() && now >= 0.0, "area {now} at θ = {theta}");
        if let Some((t, before)) = previous {
            prop_assert!(
                (now - before).abs() <= bound,
                "area jumps from {before:e} at θ = {t} to {now:e} at θ = {theta}: {:e} > {bound:e}",
                (now - before).abs()
            );
        }
        largest = largest.max(now);
        previous = Some((theta, now));
    }
    Ok(largest)
}

/// Outward unit normal of edge `k` of `v` (counter-clockwise).
fn edge_normal(v: &[DVec2], k: usize) -> DVec2 {
    let e = v[(k + 1) % v.len()] - v[k];
    DVec2::new(e.y, -e.x).normalize()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    /// A vertex of B turned through a vertex of A: at θ₀ vertex m of B lies exactly on
    /// vertex k of A (offset by `offset`, a fraction of the size, to also pass near it).
    #[test]
    fn overlap_is_continuous_through_vertex_on_vertex(
        seed in any::<u64>(),
        k in 0..8usize,
        m in 0..8usize,
        theta0 in 0.0..TAU,
        offset in prop_oneof![Just(DVec2::ZERO),
            (-1e-3..1e-3f64, -1e-3..1e-3f64).prop_map(|(x, y)| DVec2::new(x, y))],
    ) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let a = random_polygon(&mut rng, 1.0);
        let b = random_polygon(&mut rng, 1.0);
        let ak = a.vertices()[k % a.vertex_count()];
        let bm = b.vertices()[m % b.vertex_count()];
        let centre = ak + offset - DVec2::from_angle(theta0).rotate(bm);
        sweep_is_lipschitz(&a, &b, centre, theta0, 0.2, 4001)?;
    }

    /// An edge of B turned through parallel to an edge of A: at θ₀ edge m of B faces edge
    /// k of A, pushed in by `depth` and slid along it by `slide` (both relative to the
    /// size), so that the two edges lie on each other over part of their length.
    #[test]
    fn overlap_is_continuous_through_parallel_edges(
        seed in any::<u64>(),
        k in 0..8usize,
        m in 0..8usize,
        depth in prop_oneof![Just(0.0), 1e-6..0.05f64],
        slide in -0.5..0.5f64,
    ) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let a = random_polygon(&mut rng, 1.0);
        let b = random_polygon(&mut rng, 1.0);
        let (va, vb) = (a.vertices(), b.vertices());
        let (k, m) = (k % va.len(), m % vb.len());
        let (na, nb) = (edge_normal(va, k), edge_normal(vb, m));
        // Turn B so that its edge m faces A's edge k: R(θ₀)·n_B = −n_A.
        let theta0 = (-na).to_angle() - nb.to_angle();
        let rot = DVec2::from_angle(theta0);
        // Midpoints of the edges; B's edge midpoint placed on A's edge line, moved inward
        // by `depth` and along the edge by `slide` of A's edge length.
        let mid_a = 0.5 * (va[k] + va[(k + 1) % va.len()]);
        let mid_b = rot.rotate(0.5 * (vb[m] + vb[(m + 1) % vb.len()]));
        let along = (va[(k + 1) % va.len()] - va[k]) * slide;
        let centre = mid_a + along - na * depth - mid_b;
        let largest = sweep_is_lipschitz(&a, &b, centre, theta0, 0.2, 4001)?;
        if depth > 0.0 {
            prop_assert!(largest > 0.0, "the sweep never overlaps");
        }
    }
}

/// A random Voronoi pack (~100 cells of 1 cm on 10 × 10 cm) between four servo plates
/// holding `px` on the side plates and `py` on the top and bottom, settled; returns the
/// Love–Weber stress of the largest RVE around the centre particle and the plates'
/// pressures (the boundary average: the stress of a static body is the average of its
/// boundary tractions, σ_xx = −p_x, σ_yy = −p_y, no shear on frictionless plates).
fn pressed_pack_stress(seed: u64, px: f64, py: f64) -> (dem_core::geom::glam::DMat2, [f64; 2]) {
    use dem_core::homog::{RveOptions, RveSet, SpecimenOutline};
    let size = 0.1;
    let outline = Outline::rectangle(DVec2::ZERO, DVec2::splat(size)).unwrap();
    let specimen = RandomLattice::new(0.01, 1.0, seed)
        .unwrap()
        .build(&outline)
        .unwrap();
    let servo = |pressure: f64, over: [usize; 2]| {
        WallMotion::Servo(Servo {
            target: ServoTarget::Pressure {
                pressure,
                between: over,
                thickness: 1.0,
            },
            gain: 5e-6,
            max_speed: 0.1,
            integral_time: f64::INFINITY,
        })
    };
    let w = |p: DVec2, n: DVec2| Wall::half_plane(p, n).unwrap();
    let mut sim = Simulation::builder(Composite::new(
        TillemansHerrmann::new(1e8, 2e4).unwrap(),
        Frictionless,
    ))
    .particles(
        specimen
            .cells()
            .iter()
            .map(|c| Particle::new(c.polygon.clone(), c.pose(), 2500.0)),
    )
    .moving_wall(w(DVec2::ZERO, DVec2::Y), servo(py, [2, 3]))
    .moving_wall(w(DVec2::new(0.0, size), -DVec2::Y), servo(py, [2, 3]))
    .moving_wall(w(DVec2::ZERO, DVec2::X), servo(px, [0, 1]))
    .moving_wall(w(DVec2::new(size, 0.0), -DVec2::X), servo(px, [0, 1]))
    .integrator(VelocityVerlet)
    .dt(2e-6)
    .build()
    .unwrap();
    sim.run(4000, &mut ()).unwrap();
    let pressures = [
        0.5 * (sim.wall_pressure(2, [0, 1], 1.0) + sim.wall_pressure(3, [0, 1], 1.0)),
        0.5 * (sim.wall_pressure(0, [2, 3], 1.0) + sim.wall_pressure(1, [2, 3], 1.0)),
    ];
    let now = dem_core::snapshot(&sim, None);
    let low = DVec2::new(sim.wall_displacement(2).x, sim.wall_displacement(0).y);
    let high = DVec2::new(
        size + sim.wall_displacement(3).x,
        size + sim.wall_displacement(1).y,
    );
    let outline = SpecimenOutline::rectangle(low, high).unwrap();
    let mut rves = RveSet::new(&now, &outline, RveOptions::new(7.0).unwrap()).unwrap();
    let centre = 0.5 * (low + high);
    let nearest = (0..sim.particle_count())
        .min_by(|&a, &b| {
            (sim.position(a) - centre)
                .length()
                .total_cmp(&(sim.position(b) - centre).length())
        })
        .unwrap();
    rves.retain_bases(|i, _| i == nearest);
    let field = rves.evaluate(&now).unwrap();
    let a = field.records[0].averages.as_ref().unwrap();
    (a.contact_stress, pressures)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4))]

    /// The homogenized (Love–Weber) stress of a random pack at rest under unequal plate
    /// pressures is the boundary average.
    #[test]
    fn homogenized_stress_of_a_static_pack_is_the_boundary_average(
        seed in any::<u64>(),
        // Up to 5:3 apart: a frictionless pack at larger deviatoric loads keeps creeping
        // (at 3:1 the plates were still 17 % off their targets after 4000 steps), and
        // the property is about a static pack.
        px in 1.5e5..2.5e5f64,
        py in 1.5e5..2.5e5f64,
    ) {
        let (t, [ppx, ppy]) = pressed_pack_stress(seed, px, py);
        eprintln!("seed {seed}: ⟨T⟩_c = {t:?}, plates {ppx:.4e}, {ppy:.4e} (targets {px:.4e}, {py:.4e})");
        // The plates hold their targets to within a few per cent (the servos are still
        // settling under unequal pressures); the comparison is with what they carry.
        prop_assert!((ppx - px).abs() < 0.05 * px && (ppy - py).abs() < 0.05 * py);
        // The RVE (a circle of 7 mean diameters, ~40 particles) samples a random pack:
        // its Love–Weber average fluctuates about the boundary average. Measured over 25
        // seeds: normal components within 3.7 % and shear within 2.4 % of the larger
        // pressure; 6 % and 5 % leave room and still tell p_x from p_y when they differ
        // by more than that.
        let scale = ppx.max(ppy);
        prop_assert!((t.x_axis.x + ppx).abs() < 0.06 * scale, "σ_xx {} against −{ppx}", t.x_axis.x);
        prop_assert!((t.y_axis.y + ppy).abs() < 0.06 * scale, "σ_yy {} against −{ppy}", t.y_axis.y);
        prop_assert!(t.x_axis.y.abs() < 0.05 * scale && t.y_axis.x.abs() < 0.05 * scale, "shear {t:?}");
    }
}

/// Sutherland–Hodgman: `subject` clipped by the convex counter-clockwise `clipper`.
fn clip(subject: &[DVec2], clipper: &[DVec2]) -> Vec<DVec2> {
    let mut out = subject.to_vec();
    for k in 0..clipper.len() {
        let (a, b) = (clipper[k], clipper[(k + 1) % clipper.len()]);
        let side = |p: DVec2| (b - a).perp_dot(p - a);
        let input = std::mem::take(&mut out);
        for i in 0..input.len() {
            let (p, q) = (input[i], input[(i + 1) % input.len()]);
            let (sp, sq) = (side(p), side(q));
            if sp >= 0.0 {
                out.push(p);
            }
            if (sp >= 0.0) != (sq >= 0.0) {
                out.push(p + sp / (sp - sq) * (q - p));
            }
        }
    }
    out
}

fn shoelace(v: &[DVec2]) -> f64 {
    (0..v.len())
        .map(|k| v[k].perp_dot(v[(k + 1) % v.len()]))
        .sum::<f64>()
        / 2.0
}

/// The case the vertex-on-vertex sweep found: two random polygons of unit size (seed
/// 8741296402595277087), vertex 0 of B placed exactly on vertex 6 of A at
/// θ₀ = 5.444529224608944. One step of 1e-12 rad to either side the area is 0.0185652007…
/// (as a Sutherland–Hodgman clip finds); at θ₀ itself `overlap` used to report 0.0287998…
/// (the half-plane intersection dropped an edge of A through the shared point; fixed in
/// dem-geom, whose own test `a_vertex_exactly_on_a_vertex_keeps_every_bounding_edge`
/// holds these coordinates).
#[test]
fn overlap_with_a_vertex_exactly_on_a_vertex_matches_a_clipper() {
    let mut rng = ChaCha8Rng::seed_from_u64(8741296402595277087);
    let a = random_polygon(&mut rng, 1.0);
    let b = random_polygon(&mut rng, 1.0);
    let theta0 = 5.444529224608944f64;
    let centre = a.vertices()[6] - DVec2::from_angle(theta0).rotate(b.vertices()[0]);
    for d in [-1e-12, 0.0, 1e-12] {
        let pb = Pose::new(centre, theta0 + d);
        let got = area(&a, &Pose::default(), &b, &pb);
        let world: Vec<DVec2> = b.world_vertices(&pb).collect();
        let reference = shoelace(&clip(a.vertices(), &world));
        assert!(
            (got - reference).abs() < 1e-12,
            "θ₀ {d:+e}: overlap area {got:e}, clipper {reference:e}"
        );
    }
}
