//! Bonds made during a run (`glue_bonds`, `with_cohesion`, `add_bonds`): the pairs found
//! against the geometry, a glued pack at rest, a glued column in tension.

use dem_core::cohesion::{BondGeometry, BrittleBeam, BrittleBeamParameters};
use dem_core::contact::ContactPair;
use dem_core::prelude::*;
use dem_core::{glue_bonds, glue_bonds_with};

/// Side of the squares (m), density (kg/m³).
const H: f64 = 0.01;
const RHO: f64 = 1000.0;

fn square_at(x: f64, y: f64) -> Particle {
    Particle::new(
        ConvexPolygon::rectangle(H, H).unwrap(),
        Pose::from_position(DVec2::new(x, y)),
        RHO,
    )
}

fn law() -> Composite<FengOwen, Frictionless> {
    Composite::new(FengOwen::new(1e9, 0.0).unwrap(), Frictionless)
}

/// The rest geometries `glue_bonds_with` finds, by pair.
fn geometries<C: ContactLaw>(sim: &Simulation<C>, gap: f64) -> Vec<([u32; 2], BondGeometry)> {
    glue_bonds_with(sim, gap, 1.0, |_, g| Ok(*g)).unwrap()
}

#[test]
fn a_pressed_block_of_four_squares_is_glued_at_every_overlap() {
    // A 2 × 2 block pressed together by δ in both directions: each square overlaps its two
    // face neighbours over a δ × H strip (contact line b₀ = H, the common face), and its
    // diagonal neighbour over a δ × δ corner (b₀ = |S| = √2·δ): six overlaps.
    let d = 1e-5;
    let p = H - d;
    let sim = Simulation::builder(law())
        .particles([(0.0, 0.0), (p, 0.0), (0.0, p), (p, p)].map(|(x, y)| square_at(x, y)))
        .dt(1e-7)
        .build()
        .unwrap();
    assert_eq!(sim.contact_count(), 6);
    let found = geometries(&sim, 0.0);
    let pairs: Vec<_> = found.iter().map(|b| b.0).collect();
    assert_eq!(pairs, [[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]]);
    for (pair, g) in &found {
        let length = (g.edge[1] - g.edge[0]).length();
        let diagonal = matches!(pair, [0, 3] | [1, 2]);
        let expected = if diagonal { 2f64.sqrt() * d } else { H };
        // Round-off of the overlap on coordinates of 1e-2 m: 1e-15 m.
        assert!((length - expected).abs() < 1e-15, "{pair:?}: {length}");
        // The edge passes through the overlap's centre, between the two centroids.
        let mid = 0.5 * (g.edge[0] + g.edge[1]);
        let between = 0.5 * (g.centres[0] + g.centres[1]);
        assert!(
            (mid - between).length() < 1e-15,
            "{pair:?}: {mid} vs {between}"
        );
        assert_eq!(g.angles, [0.0, 0.0]);
        assert_eq!(g.thickness, 1.0);
    }
    // The bonds are the touching pairs the force pass sees.
    let touching: Vec<_> = sim
        .active_contacts()
        .filter_map(|c| match c.pair {
            ContactPair::Particles(i, j) => Some([i, j]),
            ContactPair::Wall { .. } => None,
        })
        .collect();
    assert_eq!(pairs, touching);
}

#[test]
fn squares_apart_are_glued_across_their_faces_when_the_gap_reaches() {
    // A 2 × 2 block with 20 µm between faces: the face pairs are 20 µm apart over the
    // whole face, the diagonal pairs share no extent across either axis.
    let g0 = 2e-5;
    let p = H + g0;
    let sim = Simulation::builder(law())
        .particles([(0.0, 0.0), (p, 0.0), (0.0, p), (p, p)].map(|(x, y)| square_at(x, y)))
        .dt(1e-7)
        .build()
        .unwrap();
    assert_eq!(sim.contact_count(), 0);
    assert!(geometries(&sim, 0.0).is_empty());
    assert!(geometries(&sim, 0.99 * g0).is_empty());
    let found = geometries(&sim, 1.01 * g0);
    let pairs: Vec<_> = found.iter().map(|b| b.0).collect();
    assert_eq!(pairs, [[0, 1], [0, 2], [1, 3], [2, 3]]);
    for (pair, g) in &found {
        // The whole face, on the mid-line of the gap (1e-15 m: round-off at 1e-2 m).
        assert!(((g.edge[1] - g.edge[0]).length() - H).abs() < 1e-15);
        let mid = 0.5 * (g.edge[0] + g.edge[1]);
        let between = 0.5 * (g.centres[0] + g.centres[1]);
        assert!((mid - between).length() < 1e-15, "{pair:?}");
        let across = (g.centres[1] - g.centres[0]).normalize();
        assert!((g.edge[1] - g.edge[0]).dot(across).abs() < 1e-15);
    }
    // A larger gap finds no more pairs: the diagonal corners never face each other.
    assert_eq!(geometries(&sim, 10.0 * g0).len(), 4);
}

#[test]
fn a_corner_facing_a_face_is_glued_where_its_edges_are_within_the_gap() {
    // A square turned by 45° above a flat one, its lowest corner 10 µm above the face: the
    // edges rise at 45°, so the gap d(t) = 10 µm + |t| stays below g over
    // |t| ≤ g − 10 µm, and the mid-line between them is at half the gap.
    let c = 1e-5;
    let r = H / 2f64.sqrt();
    let sim = Simulation::builder(law())
        .particle(square_at(0.0, 0.0))
        .particle(Particle::new(
            ConvexPolygon::rectangle(H, H).unwrap(),
            Pose::new(
                DVec2::new(0.0, H / 2.0 + c + r),
                std::f64::consts::FRAC_PI_4,
            ),
            RHO,
        ))
        .dt(1e-7)
        .build()
        .unwrap();
    assert!(geometries(&sim, 0.9 * c).is_empty());
    for g in [3e-5, 1e-4] {
        let found = geometries(&sim, g);
        assert_eq!(found.len(), 1);
        let [mut e0, mut e1] = found[0].1.edge;
        if e0.x > e1.x {
            std::mem::swap(&mut e0, &mut e1);
        }
        let half = g - c;
        // Round-off of the turned vertices (1e-18 m) over lengths of 1e-5 m.
        assert!((e0 - DVec2::new(-half, H / 2.0 + 0.5 * g)).length() < 1e-12 * H);
        assert!((e1 - DVec2::new(half, H / 2.0 + 0.5 * g)).length() < 1e-12 * H);
    }
}

#[test]
fn a_bad_gap_or_thickness_is_named() {
    let sim = Simulation::builder(law())
        .particle(square_at(0.0, 0.0))
        .dt(1e-7)
        .build()
        .unwrap();
    let model = BrittleBeam::new(BrittleBeamParameters::l_shape());
    for (gap, thickness, name) in [
        (-1e-6, 1.0, "gap"),
        (f64::NAN, 1.0, "gap"),
        (f64::INFINITY, 1.0, "gap"),
        (0.0, 0.0, "thickness"),
        (0.0, f64::NAN, "thickness"),
    ] {
        match glue_bonds(&sim, &model, gap, thickness) {
            Err(DemError::Invalid(e)) => {
                assert_eq!((e.owner, e.name), ("glue_bonds", name));
                assert!(
                    e.value.to_bits() == gap.to_bits() || e.value.to_bits() == thickness.to_bits()
                );
            }
            other => panic!("gap {gap}, thickness {thickness}: {other:?}"),
        }
    }
}

/// Two columns of two squares on a floor, 10 µm apart side by side, settled with damped
/// contacts and viscous friction (without friction, the round-off of the normals would
/// let the squares drift sideways for ever).
fn settled_pack() -> Simulation<Composite<FengOwen, ViscousCoulomb>, NoCohesion, VelocityVerlet> {
    let law = Composite::new(
        FengOwen::new(1e9, 2e3).unwrap(),
        ViscousCoulomb::new(0.5, 1e3).unwrap(),
    );
    let x = 0.5 * H + 5e-6;
    let mut sim = Simulation::builder(law)
        .particles([
            square_at(-x, 0.5 * H),
            square_at(x, 0.5 * H),
            square_at(-x, 1.5 * H + 1e-6),
            square_at(x, 1.5 * H + 1e-6),
        ])
        .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap())
        .gravity(DVec2::new(0.0, -9.81))
        .integrator(VelocityVerlet)
        .dt(1e-6)
        .build()
        .unwrap();
    sim.run(100_000, &mut ()).unwrap();
    sim
}

#[test]
fn a_glued_pack_at_rest_stays_at_rest() {
    let loose = settled_pack();
    // At rest: the weight 4·M·g on the floor, no kinetic energy to speak of.
    let m = RHO * H * H;
    let floor = loose.wall_force(0).y;
    assert!(
        (floor + 4.0 * m * 9.81).abs() < 1e-6,
        "floor {floor}, {:?}",
        loose.energy()
    );
    assert!(loose.energy().kinetic < 1e-15, "{:?}", loose.energy());
    // Glued within 50 µm: the two columns' contacts (overlaps), the two pairs side by
    // side (10 µm apart) and, across the diagonals, the sliver over which a lower square's
    // side faces the upper square of the other column: the upper squares sit lower than
    // the lower squares' tops by their overlap.
    let model = BrittleBeam::new(BrittleBeamParameters::l_shape());
    let bonds = glue_bonds(&loose, &model, 5e-5, 1.0).unwrap();
    let pairs: Vec<_> = bonds.iter().map(|b| b.0).collect();
    assert_eq!(pairs, [[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]]);
    let y = |i: usize| loose.position(i).y;
    let found = glue_bonds_with(&loose, 5e-5, 1.0, |pair, g| Ok((pair, *g))).unwrap();
    for (_, (pair, g)) in found {
        let [i, j] = pair.map(|k| k as usize);
        let expected = match pair {
            // Across the column: the overlap's contact line, the whole face.
            [0, 2] | [1, 3] => H,
            // Side by side or across a diagonal: the common extent of the facing sides.
            _ => H - (y(j) - y(i)).abs(),
        };
        let length = (g.edge[1] - g.edge[0]).length();
        // Round-off of coordinates of 1e-2 m, and the columns' sideways shift (< 1e-12 m
        // at rest, without a sideways force).
        assert!(
            (length - expected).abs() < 1e-12,
            "{pair:?}: {length} vs {expected}"
        );
    }
    let slivers = H - (y(3) - y(0));
    assert!(slivers > 1e-6 && slivers < 2e-5, "{slivers}");
    let start: Vec<_> = (0..4).map(|i| loose.position(i)).collect();
    let balance = loose.energy().balance();
    let mut glued = loose.with_cohesion(model);
    glued.add_bonds(bonds).unwrap();
    let mut events = 0;
    glued
        .run(20_000, &mut |s: &Simulation<_, _, _>| {
            events += s.bond_events().len();
        })
        .unwrap();
    assert_eq!(
        (glued.bond_count(), glued.broken_bond_count(), events),
        (6, 0, 0)
    );
    // The beams start unstressed on a pack in equilibrium: nothing moves beyond the
    // residual of the settling (kinetic < 1e-15 J is a speed below 1e-7 m/s, so less
    // than 1e-9 m in the 0.02 s run; allow 1e-8 m).
    for (i, p) in start.iter().enumerate() {
        let moved = (glued.position(i) - *p).length();
        assert!(moved < 1e-8, "particle {i} moved {moved:e} m");
    }
    // Nor does the balance: no energy from the bonds, none lost (1e-12 J against a
    // potential energy M·g·H ≈ 1e-5 J).
    let drift = (glued.energy().balance() - balance).abs();
    assert!(drift < 1e-12, "balance drifted by {drift:e} J");
    assert!(glued.bonds().iter().all(|b| b.energy < 1e-12));
}

#[test]
fn a_glued_column_carries_tension_a_loose_one_cannot() {
    // Three squares hanging in a column, 1 µm apart, the top one held: loose, the lower
    // two fall freely; glued with gap 2 µm, they hang from their beams.
    let g = DVec2::new(0.0, -9.81);
    let column = |_: ()| {
        Simulation::builder(law())
            .particle(square_at(0.0, 0.0).with_motion(Motion::Fixed))
            .particle(square_at(0.0, -(H + 1e-6)))
            .particle(square_at(0.0, -2.0 * (H + 1e-6)))
            .gravity(g)
            .integrator(VelocityVerlet)
            .dt(1e-7)
            .build()
            .unwrap()
    };
    let steps = 20_000;
    let t = steps as f64 * 1e-7;
    let mut loose = column(());
    loose.run(steps, &mut ()).unwrap();
    // Free fall: Verlet is exact for a constant acceleration, so Δy = ½·g·t² to round-off.
    for i in [1, 2] {
        let fall = loose.position(i).y - (-(i as f64) * (H + 1e-6));
        assert!((fall - 0.5 * g.y * t * t).abs() < 1e-12, "{fall}");
    }
    let model = BrittleBeam::new(BrittleBeamParameters::l_shape());
    let loose_again = column(());
    let bonds = glue_bonds(&loose_again, &model, 2e-6, 1.0).unwrap();
    assert_eq!(
        bonds.iter().map(|b| b.0).collect::<Vec<_>>(),
        [[0, 1], [1, 2]]
    );
    let mut glued = loose_again.with_cohesion(model);
    glued.add_bonds(bonds).unwrap();
    let mut largest_pull = 0.0f64;
    glued
        .run(steps, &mut |s: &Simulation<_, _, _>| {
            let top = s.bonds()[0];
            largest_pull = largest_pull.max(top.force.y);
        })
        .unwrap();
    assert_eq!(glued.broken_bond_count(), 0);
    // The top beam holds both squares: k = E·H·t/L = 1e10·0.01/(0.01 + 1e-6) N/m, a static
    // stretch of 2·M·g/k ≈ 2e-10 m; released from rest it swings up to twice that.
    let m = RHO * H * H;
    let k = 1e10 * H / (H + 1e-6);
    for i in [1, 2] {
        let sag = (glued.position(i).y + i as f64 * (H + 1e-6)).abs();
        assert!(
            sag < 2.0 * 3.0 * m * 9.81 / k * 1.01,
            "particle {i} sagged {sag:e} m"
        );
    }
    // Its pull: the weight of two squares, up to twice that while it swings (1 % for the
    // shear and the lower beam's share of the swing).
    assert!(
        largest_pull > 2.0 * m * 9.81 && largest_pull < 2.0 * 2.0 * m * 9.81 * 1.01,
        "pull {largest_pull}, weight {}",
        m * 9.81
    );
}

#[test]
fn an_interface_takes_over_the_contacts_it_glues_and_the_balance_holds() {
    use dem_core::cohesion::{InterfaceParameters, SofteningInterface};
    use dem_core::{ContactChange, ContactEvent};
    let loose = settled_pack();
    // The Feng–Owen energy ½·E·A₀² of the two columns' contacts, face to face (A₀ = H·δ,
    // δ the overlap depth from the centres): the interfaces carry these contacts from now
    // on, so it leaves the elastic term and is booked as released.
    let depth = |i: usize, j: usize| loose.position(i).y + H - loose.position(j).y;
    let stored: f64 = [(0, 2), (1, 3)]
        .map(|(i, j)| 0.5 * 1e9 * (H * depth(i, j)).powi(2))
        .iter()
        .sum();
    let balance = loose.energy().balance();
    let released_before = loose.energy().bond_dissipation;
    let model = SofteningInterface::new(InterfaceParameters::concrete_matrix());
    let bonds = glue_bonds(&loose, &model, 5e-5, 1.0).unwrap();
    assert_eq!(bonds.len(), 6);
    let mut glued = loose.with_cohesion(model);
    glued.add_bonds(bonds).unwrap();
    let released = glued.energy().bond_dissipation - released_before;
    // δ ≈ 1e-5 m from coordinates of 1e-2 m: 1e-13 relative round-off; allow 1e-9.
    assert!(
        (released - stored).abs() < 1e-9 * stored,
        "{released} vs {stored}"
    );
    glued.step().unwrap();
    let step = glued.step_count();
    let ended = |i, j| ContactEvent {
        step,
        pair: ContactPair::Particles(i, j),
        change: ContactChange::Ended,
    };
    assert_eq!(glued.contact_events(), [ended(0, 2), ended(1, 3)]);
    glued.run(5_000, &mut ()).unwrap();
    assert_eq!(glued.broken_bond_count(), 0);
    // The weight moves from the contacts onto the stiffer interfaces (k_n·H·t = 2e10 N/m):
    // the pack shifts by ~5e-11 m and the balance holds to the integrator's error, far
    // below the 1e-5 J of stored and gravitational energy (allow 1e-12 J).
    let drift = (glued.energy().balance() - balance).abs();
    assert!(drift < 1e-12, "balance drifted by {drift:e} J");
}
