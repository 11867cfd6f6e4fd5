//! The paper's three bond models inside the simulation: an undamped, unbroken lattice of
//! each conserves energy with velocity Verlet, and when a bond breaks the pair goes over
//! to contact from the next step on with a force jump no larger than the bond carried.

mod common;

use dem_core::cohesion::{
    BeamElasticity, BondGeometry, BondStatus, BrittleBeam, BrittleBeamParameters, DamageBeam,
    DamageBeamParameters, InterfaceParameters, SofteningInterface,
};
use dem_core::mesh::{Cell, Outline, Quadrant, RandomLattice, Specimen};
use dem_core::prelude::*;
use dem_core::{bonds_from_adjacency, bonds_from_adjacency_with};

/// A Voronoi lattice of about 25 cells on a 5 cm square, every shared edge bonded by
/// `model`, the cells given random velocities of size `speed` (m/s) and angular velocities
/// of size `speed`/5 mm; runs `steps` steps of `dt` with velocity Verlet and returns the
/// largest relative error of kinetic + elastic energy, the number of contact-steps seen,
/// and the simulation.
fn lattice_energy_error<M: CohesionModel>(
    model: M,
    speed: f64,
    dt: f64,
    steps: u64,
) -> (
    f64,
    usize,
    Simulation<Composite<FengOwen, Frictionless>, M, VelocityVerlet>,
) {
    let outline = Outline::rectangle(DVec2::ZERO, DVec2::new(0.05, 0.05)).unwrap();
    let specimen = RandomLattice::new(0.01, 1.0, 7)
        .unwrap()
        .build(&outline)
        .unwrap();
    let bonds = bonds_from_adjacency(&model, &specimen, 1.0).unwrap();
    assert!(bonds.len() > 40, "{} bonds", bonds.len());
    let particles = common::shaken_cells(&specimen, 2400.0, 3, speed, speed / 5e-3);
    // Undamped Feng–Owen contact (eq. 7) beside the beams: conservative too.
    let law = Composite::new(FengOwen::new(1e12, 0.0).unwrap(), Frictionless);
    let mut sim = Simulation::builder(law)
        .particles(particles)
        .cohesion(model, bonds)
        .integrator(VelocityVerlet)
        .dt(dt)
        .build()
        .unwrap();
    let e0 = sim.energy().kinetic + sim.energy().elastic;
    let mut worst = 0.0f64;
    let mut touching = 0;
    let mut events = 0;
    sim.run(steps, &mut |s: &Simulation<_, M, VelocityVerlet>| {
        let e = s.energy();
        worst = worst.max((e.kinetic + e.elastic - e0).abs() / e0);
        touching += s.contact_count();
        events += s.bond_events().len();
    })
    .unwrap();
    assert_eq!(events, 0, "no bond may be damaged or broken");
    assert_eq!(sim.broken_bond_count(), 0);
    assert_eq!(sim.energy().bond_dissipation, 0.0);
    (worst, touching, sim)
}

#[test]
fn undamped_brittle_beam_lattice_conserves_energy() {
    // E = 1e9 Pa: the stiffest mode of a 1 cm cell (m ≈ 0.24 kg, beams of EA/L ≈ 1e9 N/m
    // on ~6 sides) has ω ≈ 1.6e5 1/s, so ωΔt ≈ 0.03 at Δt = 2e-7 s and Verlet's energy
    // oscillates by ~(ωΔt)²/8 ≈ 1e-4 of the energy in that mode; the strains (~1e-4)
    // stay far below ε_max.
    let params =
        BrittleBeamParameters::new(BeamElasticity::from_poisson(1e9, 0.2).unwrap(), 0.03, 0.05)
            .unwrap();
    let (worst, touching, sim) = lattice_energy_error(BrittleBeam::new(params), 0.1, 2e-7, 20_000);
    assert!(touching > 0, "the faces must also come into contact");
    assert!(sim.energy().kinetic > 0.0);
    assert!(worst < 3e-4, "energy error {worst:e}");
}

#[test]
fn undamped_damage_beam_lattice_below_the_damage_threshold_conserves_energy() {
    // The same lattice with the damage beam; ε₀ = 1e-2 is not reached, so the beam is
    // the elastic beam of eq. 14 with d = 0.
    let params =
        DamageBeamParameters::new(BeamElasticity::from_poisson(1e9, 0.2).unwrap(), 1e-2, 0.2)
            .unwrap();
    let (worst, touching, _) = lattice_energy_error(DamageBeam::new(params), 0.1, 2e-7, 20_000);
    assert!(touching > 0, "the faces must also come into contact");
    assert!(worst < 3e-4, "energy error {worst:e}");
}

#[test]
fn undamped_elastic_interface_lattice_conserves_energy() {
    // The concrete matrix interface (k_n = 2e12 N/m³ over 1 cm × 1 m faces: 2e10 N/m) has
    // an elastic range of 0.2 µm in tension; speeds of 2 mm/s give openings of ~2e-8 m.
    // ω ≈ √(6 · 2e10 / 0.24) ≈ 7e5 1/s, ωΔt ≈ 0.035 at Δt = 5e-8 s.
    let model = SofteningInterface::new(InterfaceParameters::concrete_matrix());
    let (worst, _, sim) = lattice_energy_error(model, 2e-3, 5e-8, 20_000);
    assert_eq!(
        sim.contact_count(),
        0,
        "the interface hides its pair's contact"
    );
    assert!(worst < 3e-4, "energy error {worst:e}");
}

/// What `pull_apart` saw at the step a bond broke.
struct Handoff {
    /// The force on j in the step the bond broke (the bond's response, no contact).
    before: DVec2,
    /// The force on j in the step after (contact only).
    after: DVec2,
    /// The largest bond force seen.
    peak: f64,
    /// The statuses the observer saw, in order.
    statuses: Vec<BondStatus>,
    /// Position of j in the step after, relative to its start.
    moved: DVec2,
    /// The energy ledger at the end.
    energy: EnergyLedger,
}

/// Two 1 cm squares sharing the edge x = 5 mm, bonded by `model`; i is fixed and j moves
/// with constant `velocity`; runs until a step after the bond broke.
fn pull_apart<M: CohesionModel, C: ContactLaw>(law: C, model: M, velocity: DVec2) -> Handoff {
    let h = 0.01;
    let square = ConvexPolygon::rectangle(h, h).unwrap();
    let g = BondGeometry {
        centres: [DVec2::ZERO, DVec2::new(h, 0.0)],
        edge: [DVec2::new(0.5 * h, -0.5 * h), DVec2::new(0.5 * h, 0.5 * h)],
        thickness: 1.0,
        ..Default::default()
    };
    let bond = model.bond(&g).unwrap();
    let mut sim = Simulation::builder(law)
        .particle(Particle::new(square.clone(), Pose::default(), 2400.0).with_motion(Motion::Fixed))
        .particle(
            Particle::new(square, Pose::new(g.centres[1], 0.0), 2400.0).with_motion(
                Motion::Prescribed {
                    velocity,
                    angular_velocity: 0.0,
                },
            ),
        )
        .cohesion(model, vec![([0, 1], bond)])
        .integrator(VelocityVerlet)
        .dt(1e-6)
        .build()
        .unwrap();
    let mut statuses = Vec::new();
    let mut peak = 0.0f64;
    let mut before = None;
    for _ in 0..100_000 {
        sim.step().unwrap();
        statuses.extend(sim.bond_events().iter().map(|e| e.status));
        if let Some(b) = sim.bonds().first() {
            peak = peak.max(b.force.length());
        }
        if let Some(f) = before {
            return Handoff {
                before: f,
                after: sim.force(1).truncate(),
                peak,
                statuses,
                moved: sim.position(1) - g.centres[1],
                energy: *sim.energy(),
            };
        }
        if sim.bond_count() == 0 {
            assert_eq!(
                sim.contact_count(),
                0,
                "no contact in the breaking step: the force is the bond's"
            );
            before = Some(sim.force(1).truncate());
        }
    }
    panic!("the bond did not break");
}

#[test]
fn a_brittle_beam_broken_in_tension_leaves_no_force() {
    // ε_max = 0.03 over L = 1 cm: breaks at 0.3 mm, 300 steps of 1 µm.
    let law = Composite::new(FengOwen::new(2e14, 0.0).unwrap(), Frictionless);
    let model = BrittleBeam::new(BrittleBeamParameters::l_shape());
    let r = pull_apart(law, model, DVec2::new(1.0, 0.0));
    assert_eq!(r.statuses, [BondStatus::Broken]);
    // In tension the faces are apart: the contact that takes over carries nothing, and
    // the jump is exactly the bond's force, EA ε_max = 1e10 · 0.01 · 0.03 = 3e6 N.
    assert_eq!(r.after, DVec2::ZERO);
    assert!((r.before.length() - 3e6).abs() < 0.01 * 3e6, "{}", r.before);
}

#[test]
fn a_damage_beam_fails_at_zero_force() {
    // Linear softening of eq. 15 from ε₀ = 1.1e-3 to ε_m = 0.23: the force has fallen to
    // zero when d reaches 1, so handing over to (absent) contact changes nothing.
    let law = Composite::new(FengOwen::new(2e14, 0.0).unwrap(), Frictionless);
    let model = DamageBeam::new(DamageBeamParameters::glued_nuts());
    let r = pull_apart(law, model, DVec2::new(2.0, 0.0));
    assert_eq!(r.statuses, [BondStatus::Damaged, BondStatus::Broken]);
    assert_eq!(r.after, DVec2::ZERO);
    // One step of 2 µm on the softening branch of slope EA ε₀/(ε_m − ε₀)/L is
    // ~1e-5 of the peak force.
    assert!(
        r.before.length() < 1e-4 * r.peak,
        "{} of {}",
        r.before,
        r.peak
    );
    assert!(r.energy.bond_dissipation > 0.0);
}

#[test]
fn a_sheared_interface_hands_over_to_contact_under_compression() {
    // j slides along the face at 1 m/s while pressed in at 1 mm/s. The Coulomb surface
    // softens with the plastic slip and is gone (κ = 1 at every point) after ū_t =
    // 2 G_f,t/σ_t^max ≈ 1 mm; what remains is friction on the compressed face, and from
    // the next step on contact carries the pair: Feng–Owen with k = k_n/h gives the same
    // normal stiffness per unit area, the Coulomb spring starts from zero.
    let h = 0.01;
    let spec = InterfaceParameters::concrete_matrix().spec();
    let mu = spec.friction_angle.tan();
    let k = spec.normal_stiffness / h;
    let law = Composite::new(
        FengOwen::new(k, 0.0).unwrap(),
        CoulombSpring::new(spec.tangential_stiffness, mu).unwrap(),
    );
    let model = SofteningInterface::new(InterfaceParameters::concrete_matrix());
    let r = pull_apart(law, model, DVec2::new(-1e-3, 1.0));
    assert_eq!(r.statuses, [BondStatus::Damaged, BondStatus::Broken]);
    let (delta, slip) = (-r.moved.x, r.moved.y);
    assert!(
        (0.9e-3..1.5e-3).contains(&slip),
        "broke after {slip} m of slip"
    );
    // The bond's residual: normal k_n δ h (t = 1) on j along +x, friction μ of it
    // against the slip.
    let n_bond = spec.normal_stiffness * (delta - 1e-9) * h;
    assert!(
        (r.before.x - n_bond).abs() < 1e-3 * n_bond,
        "{} against {n_bond}",
        r.before
    );
    assert!((r.before.y + mu * r.before.x).abs() < 1e-6 * r.before.x);
    // The contact in the step after: eq. 7 with the overlap δ × (h − slip), and the
    // Coulomb spring, whose first increment t·E_t·v_t·Δt = 6e5 N is far beyond μ·f_n, at
    // its cap. (The contact normal is tilted by δ/(h − slip) ≈ 1e-4 from x, which mixes
    // that much of the tangential force into the x component.)
    let n_contact = k * delta * (h - slip) * (h - slip);
    assert!(
        (r.after.x - n_contact).abs() < 1e-3 * n_contact,
        "{} against {n_contact}",
        r.after
    );
    assert!(
        (r.after.y + mu * n_contact).abs() < 1e-3 * mu * n_contact,
        "{} against {}",
        r.after,
        -mu * n_contact
    );
    let jump = (r.after - r.before).length();
    assert!(
        jump <= r.before.length(),
        "jump {jump} larger than the bond's force {}",
        r.before
    );
    // Both bodies are driven: the drivers' work went into the bond's dissipation (which
    // includes the energy it still held when it broke), friction and the contact's
    // elastic energy. The drivers' work is integrated by the trapezoidal rule across
    // force changes of up to ~1 % per step: we see 6e-4 of it unaccounted for.
    let e = r.energy;
    assert!(e.balance().abs() < 3e-3 * e.driver_work, "{e:?}");
}

#[test]
fn per_bond_strengths_decide_which_bond_breaks() {
    // A chain of three 1 cm squares bonded by brittle beams (x: 0, 1, 2 cm), the left one
    // fixed, the right one pulled at 0.1 m/s, the middle one free. Both bonds carry the
    // same force, so the weaker breaks first, at its own EA·ε_max (eq. 13 in pure
    // tension): bond [0, 1] has strength factor 1.1, bond [1, 2] 0.9.
    let h = 0.01;
    let square = |x: f64| {
        Cell::from_world_vertices(&[
            DVec2::new(x, 0.0),
            DVec2::new(x + h, 0.0),
            DVec2::new(x + h, h),
            DVec2::new(x, h),
        ])
        .unwrap()
    };
    let outline = Outline::rectangle(DVec2::ZERO, DVec2::new(3.0 * h, h)).unwrap();
    let specimen = Specimen::from_cells(
        vec![square(0.0), square(h), square(2.0 * h)],
        outline,
        h,
        0.0,
    )
    .unwrap();
    let model = BrittleBeam::new(BrittleBeamParameters::l_shape());
    let factors = [1.1, 0.9];
    let bonds = bonds_from_adjacency_with(&specimen, 1.0, |k, edge, geometry| {
        assert_eq!(edge.pair, [k as u32, k as u32 + 1]);
        model.bond_with(
            geometry,
            &model.parameters().with_strength_factor(factors[k])?,
        )
    })
    .unwrap();
    assert_eq!(bonds.len(), 2);
    let cells = specimen.cells();
    let motions = [
        Motion::Fixed,
        Motion::Free,
        Motion::Prescribed {
            velocity: DVec2::new(0.1, 0.0),
            angular_velocity: 0.0,
        },
    ];
    let law = Composite::new(FengOwen::new(2e14, 0.0).unwrap(), Frictionless);
    let mut sim = Simulation::builder(law)
        .particles(
            cells
                .iter()
                .zip(motions)
                .map(|(c, m)| Particle::new(c.polygon.clone(), c.pose(), 2400.0).with_motion(m)),
        )
        .cohesion(model, bonds)
        .integrator(VelocityVerlet)
        .dt(1e-6)
        .build()
        .unwrap();
    let mut last_forces = Vec::new();
    for _ in 0..10_000 {
        sim.step().unwrap();
        if sim.bond_count() < 2 {
            break;
        }
        last_forces = sim.bonds().iter().map(|b| b.force.length()).collect();
    }
    assert_eq!(sim.bond_count(), 1, "exactly one bond broke");
    assert_eq!(sim.bonds()[0].pair, [0, 1], "the weaker bond [1, 2] broke");
    // EA·ε_max = 1e10 Pa · 0.01 m² · 0.03 = 3e6 N times the factor. The middle particle
    // (0.24 kg between two springs of EA/L = 1e10 N/m) oscillates about its quasi-static
    // place with amplitude v/ω ≈ 0.1/2.9e5 m, which changes the bond forces by ~3e3 N
    // (0.1 %) from their mean: 1 % bounds it.
    let expected = 0.9 * 3e6;
    for f in &last_forces {
        assert!(
            (f - expected).abs() < 0.01 * expected,
            "{f} against {expected}"
        );
    }
}

#[test]
fn an_l_shaped_brittle_lattice_cracks_first_at_the_reentrant_corner() {
    // The L-shape test of Section 6.2.1 at a coarse resolution (~300 cells of 2.5 cm):
    // the 50 cm square without its lower-right quadrant, the foot of the leg fixed, the
    // end of the arm lifted at 0.5 m/s (ramped up over 1 ms with `set_motion`). The
    // elastic field is singular at the re-entrant corner (0.25, 0.25), so the first beam
    // to break must be there, and until then the lattice is linear elastic: the secant
    // stiffness at half the breaking displacement and at the break agree.
    let outline = Outline::l_shape(
        DVec2::ZERO,
        DVec2::splat(0.5),
        DVec2::splat(0.25),
        Quadrant::LowerRight,
    )
    .unwrap();
    let spacing = 0.025;
    let specimen = RandomLattice::new(spacing, 1.0, 2001)
        .unwrap()
        .build(&outline)
        .unwrap();
    let model = BrittleBeam::new(BrittleBeamParameters::l_shape());
    let bonds = bonds_from_adjacency(&model, &specimen, 1.0).unwrap();
    let fixed = specimen.groups().get("bottom").unwrap().to_vec();
    let loaded = specimen.groups().get("right").unwrap().to_vec();
    assert!(fixed.len() >= 5 && loaded.len() >= 5);
    let law = Composite::new(
        TillemansHerrmann::new(1e9, 1e5).unwrap(),
        ViscousCoulomb::new(0.0, 0.0).unwrap(),
    );
    let lift = |v: f64| Motion::Prescribed {
        velocity: DVec2::new(0.0, v),
        angular_velocity: 0.0,
    };
    let mut sim = Simulation::builder(law)
        .particles(
            specimen
                .cells()
                .iter()
                .map(|c| Particle::new(c.polygon.clone(), c.pose(), 5000.0)),
        )
        .motion(&fixed, Motion::Fixed)
        .motion(&loaded, lift(0.0))
        .cohesion(model, bonds)
        .integrator(VelocityVerlet)
        .dt(1e-6)
        .build()
        .unwrap();
    let y0 = sim.position(loaded[0] as usize).y;
    let load = |s: &Simulation<_, BrittleBeam, VelocityVerlet>| {
        -loaded.iter().map(|&i| s.force(i as usize).y).sum::<f64>()
    };
    let mut history: Vec<(f64, f64)> = Vec::new();
    let first = loop {
        if sim.time() <= 1e-3 {
            sim.set_motion(&loaded, lift(0.5 * sim.time() / 1e-3))
                .unwrap();
        }
        sim.step().unwrap();
        let u = sim.position(loaded[0] as usize).y - y0;
        if let Some(e) = sim
            .bond_events()
            .iter()
            .find(|e| e.status == BondStatus::Broken)
        {
            break e.pair;
        }
        history.push((u, load(&sim)));
        assert!(u < 0.03, "no beam broke up to 3 cm");
    };
    let edge = specimen
        .adjacency()
        .iter()
        .find(|e| e.pair == first)
        .unwrap();
    let corner = DVec2::splat(0.25);
    assert!(
        (edge.midpoint() - corner).length() < spacing,
        "the first beam broke at {} ({first:?}), not at the re-entrant corner",
        edge.midpoint()
    );
    let (u_break, f_break) = *history.last().unwrap();
    let &(u_half, f_half) = history.iter().find(|(u, _)| *u >= 0.5 * u_break).unwrap();
    let (k_half, k_break) = (f_half / u_half, f_break / u_break);
    // Measured: 0.8 % apart (the lattice stiffens a little as the arm turns, a geometric
    // non-linearity of the co-rotational beams); a crack or a softened bond before the
    // first break would lower k_break by far more.
    assert!(
        (k_half - k_break).abs() < 0.02 * k_break,
        "secant stiffness {k_half:e} at u = {u_half:e}, {k_break:e} at the break"
    );
}

#[test]
fn glued_nuts_dissipate_the_work_of_the_platen() {
    // The glued nuts of Section 6.2.2 (22 hexagons, beams with damage, eq. 7 + 9 contact),
    // compressed at ten times the paper's speed until the glue has failed. The work the
    // two loaded rows put in is what the specimen stores, carries and dissipates: the
    // ledger balances. Damage dissipation is booked exactly per bond, contact friction as
    // each step's slip work, the driver work by the trapezoid rule.
    let specimen = dem_core::mesh::glued_nut_specimen().unwrap();
    let t = 6.5e-3;
    let model = DamageBeam::new(DamageBeamParameters::glued_nuts());
    let bonds = bonds_from_adjacency(&model, &specimen, t).unwrap();
    let top = specimen.groups().get("top").unwrap().to_vec();
    let bottom = specimen.groups().get("bottom").unwrap().to_vec();
    let push = |v: f64| Motion::Partial {
        x: None,
        y: Some(-v),
        rotation: None,
    };
    let law = Composite::new(
        FengOwen::new(1e10, 0.0).unwrap(),
        CoulombSpring::new(2.9e6, 0.29).unwrap(),
    );
    let mut sim = Simulation::builder(law)
        .particles(
            specimen
                .cells()
                .iter()
                .map(|c| Particle::new(c.polygon.clone(), c.pose(), 3300.0).with_thickness(t)),
        )
        .motion(&bottom, push(0.0))
        .motion(&top, push(3.3e-4))
        .cohesion(model, bonds)
        .integrator(VelocityVerlet)
        .dt(1e-4)
        .build()
        .unwrap();
    let b0 = sim.energy().balance();
    let mut peak = 0.0f64;
    loop {
        sim.run(100, &mut ()).unwrap();
        let load: f64 = top.iter().map(|&i| sim.force(i as usize).y).sum();
        peak = peak.max(load);
        if (peak > 0.0 && load < 0.01 * peak) || sim.time() > 20.0 {
            break;
        }
    }
    let e = sim.energy();
    assert!(sim.broken_bond_count() > 0, "the glue failed");
    // Measured: friction between the sliding rows takes 53 % of the work, the glue's
    // damage 47 %, and the balance closes to 1.5e-5 of the work.
    assert!(e.bond_dissipation > 0.3 * e.driver_work, "{e:?}");
    assert!(e.friction_dissipation > 0.3 * e.driver_work, "{e:?}");
    assert!(
        (e.balance() - b0).abs() < 1e-3 * e.driver_work,
        "balance {:e} of driver work {:e}",
        e.balance() - b0,
        e.driver_work
    );
}
