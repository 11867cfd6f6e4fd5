//! The step estimate against closed forms and against runs: a run at the estimate stays
//! bounded, a run well beyond it grows, and the build refuses a step beyond it unless told
//! not to check.

use dem_core::cohesion::{
    BeamElasticity, BondGeometry, BondKinematics, BrittleBeam, BrittleBeamParameters, CohesionModel,
};
use dem_core::prelude::*;
use dem_core::{ModeMotion, ModeSource};

/// Regular hexagons (circumradius `r`) on a triangular lattice of `rows × cols`, face to
/// face with their six neighbours and pressed into them by 0.1 % of the across-flats size.
fn hexagon_pack(r: f64, rows: usize, cols: usize) -> Vec<Particle> {
    let hex = ConvexPolygon::regular(6, r).unwrap();
    let s = r * 3f64.sqrt() * (1.0 - 1e-3);
    let (a1, a2) = (
        DVec2::new(0.5 * 3f64.sqrt(), 0.5) * s,
        DVec2::new(0.0, 1.0) * s,
    );
    (0..rows * cols)
        .map(|k| {
            let (i, j) = ((k / cols) as f64, (k % cols) as f64);
            let centre = j * a1 + (i - (j / 2.0).floor()) * a2;
            Particle::new(hex.clone(), Pose::from_position(centre), 2500.0)
        })
        .collect()
}

/// The largest kinetic energy over `steps` steps of a pack run at `dt`, relative to the
/// elastic energy it starts with; infinite when the run fails.
fn growth<I: Integrator>(
    law: Composite<FengOwen, Frictionless>,
    integrator: I,
    dt: f64,
    steps: u64,
) -> f64 {
    let mut sim = Simulation::builder(law)
        .particles(hexagon_pack(0.005, 8, 8))
        .integrator(integrator)
        .dt(dt)
        .unchecked_dt()
        .build()
        .unwrap();
    let e0 = sim.energy().elastic;
    assert!(e0 > 0.0, "the pack must start compressed");
    let mut worst = 0.0f64;
    let run = sim.run(steps, &mut |s: &Simulation<_, _, _>| {
        worst = worst.max(s.energy().kinetic);
    });
    if run.is_err() || !worst.is_finite() {
        return f64::INFINITY;
    }
    worst / e0
}

#[test]
fn an_undamped_pack_is_stable_at_the_estimate_and_grows_well_beyond_it() {
    let law = Composite::new(FengOwen::new(1e11, 0.0).unwrap(), Frictionless);
    let estimate = Simulation::builder(law)
        .particles(hexagon_pack(0.005, 8, 8))
        .integrator(VelocityVerlet)
        .stable_dt()
        .unwrap();
    assert_eq!(estimate.source, ModeSource::Contacts);
    // Inside: the energy only moves between elastic and kinetic (bounded by the start).
    assert!(growth(law, VelocityVerlet, estimate.dt, 20_000) < 1.5);
    // Twice beyond: the fastest mode grows without bound.
    assert!(growth(law, VelocityVerlet, 2.0 * estimate.dt, 20_000) > 1e3);
}

#[test]
fn a_face_contact_in_a_box_has_the_closed_form_frequency() {
    // A square in a box may touch four walls: four face contacts of k = t·E·b² on a mass
    // ρ·b²·t. Translation along x feels two of them at a time: ω = √(2k/m), exactly.
    let (b, e, rho) = (0.01, 1e10, 1000.0);
    let law = Composite::new(FengOwen::new(e, 0.0).unwrap(), Frictionless);
    let mut builder = Simulation::builder(law)
        .particle(Particle::new(
            ConvexPolygon::rectangle(b, b).unwrap(),
            Pose::default(),
            rho,
        ))
        .integrator(VelocityVerlet);
    for n in [DVec2::X, DVec2::Y, -DVec2::X, -DVec2::Y] {
        builder = builder.wall(Wall::half_plane(-0.6 * b * n, n).unwrap());
    }
    let est = builder.stable_dt().unwrap();
    let omega = (2.0 * e * b * b / (rho * b * b)).sqrt();
    assert!(
        (est.omega - omega).abs() < 1e-6 * omega,
        "{} vs {omega}",
        est.omega
    );
    assert_eq!(est.dt, 2.0 / est.omega);
    assert_eq!(est.motion, ModeMotion::Translation);
}

#[test]
fn two_squares_face_to_face_have_the_closed_form_frequency_and_limit() {
    // Two equal squares face to face: one contact of k = t·E·b² between two masses m, the
    // relative motion at ω = √(2k/m). The estimate is that mode.
    let (b, e, rho) = (0.01, 1e10, 1000.0);
    let law = Composite::new(FengOwen::new(e, 0.0).unwrap(), Frictionless);
    let sq = ConvexPolygon::rectangle(b, b).unwrap();
    let pair = Simulation::builder(law)
        .particle(
            Particle::new(sq.clone(), Pose::default(), rho)
                .with_velocity(DVec2::new(1e-3, 0.0), 0.0),
        )
        .particle(Particle::new(
            sq,
            Pose::from_position(DVec2::new(0.999 * b, 0.0)),
            rho,
        ))
        .integrator(VelocityVerlet)
        .unguarded();
    let est = pair.stable_dt().unwrap();
    let omega = (2.0 * e * b * b / (rho * b * b)).sqrt();
    assert!(
        (est.omega - omega).abs() < 1e-6 * omega,
        "{} vs {omega}",
        est.omega
    );
    let worst = |factor: f64| {
        let mut sim = pair
            .clone()
            .dt(factor * est.dt)
            .unchecked_dt()
            .build()
            .unwrap();
        let e0 = sim.energy().kinetic + sim.energy().elastic;
        let mut worst = 0.0f64;
        sim.run(2000, &mut |s: &Simulation<_, _, _>| {
            worst = worst.max(s.energy().kinetic + s.energy().elastic)
        })
        .unwrap();
        worst / e0
    };
    // At the estimate a collision's energy stays below the start; at 1.32 times it (where
    // an estimate that took the partner for a wall put the limit) the collision creates
    // more than half the energy again.
    assert!(worst(0.98) < 1.0, "{}", worst(0.98));
    assert!(worst(1.32) > 1.5, "{}", worst(1.32));
}

#[test]
fn the_background_plate_adds_its_own_frequency() {
    // Alone on a plate, with nothing to touch: ω_b = √(E_b/(ρ·t)) (eq. 10).
    let (eb, rho, t) = (8.4e8, 7800.0, 0.005);
    let plate = BackgroundPlate {
        friction: PlateFriction::new(eb, 0.26).unwrap(),
        pressure: PlatePressure::Weight { gravity: 9.81 },
    };
    let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    let est = Simulation::builder(law)
        .particle(
            Particle::new(
                ConvexPolygon::regular(6, 0.0085).unwrap(),
                Pose::default(),
                rho,
            )
            .with_thickness(t),
        )
        .background_plate(plate)
        .integrator(VelocityVerlet)
        .stable_dt()
        .unwrap();
    let omega = (eb / (rho * t)).sqrt();
    assert!(
        (est.omega - omega).abs() < 1e-9 * omega,
        "{} vs {omega}",
        est.omega
    );
    assert_eq!(est.source, ModeSource::BackgroundPlate);
}

/// The eigenvalues of the symmetric `m` (cyclic Jacobi rotations).
fn eigenvalues<const N: usize>(mut a: [[f64; N]; N]) -> [f64; N] {
    for _ in 0..64 {
        for p in 0..N {
            for q in p + 1..N {
                if a[p][q].abs() < 1e-300 {
                    continue;
                }
                let theta = 0.5 * (a[q][q] - a[p][p]) / a[p][q];
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for row in a.iter_mut() {
                    let (x, y) = (row[p], row[q]);
                    row[p] = c * x - s * y;
                    row[q] = s * x + c * y;
                }
                let (rp, rq) = (a[p], a[q]);
                for k in 0..N {
                    a[p][k] = c * rp[k] - s * rq[k];
                    a[q][k] = s * rp[k] + c * rq[k];
                }
            }
        }
    }
    std::array::from_fn(|i| a[i][i])
}

#[test]
fn two_bonded_cells_are_bounded_by_their_exact_fastest_mode() {
    // Two squares glued by a brittle beam along their shared edge, nothing else to touch:
    // the estimate's ω² bounds the largest eigenvalue of the pair's mass-scaled tangent
    // stiffness (found here by Jacobi rotations) from above, within the block bound's
    // slack; and it is at least the axial mode's 2·(EA/L)/m.
    let (side, e, rho) = (0.01, 1e9, 2500.0);
    let square = ConvexPolygon::rectangle(side, side).unwrap();
    let model = BrittleBeam::new(
        BrittleBeamParameters::new(BeamElasticity::from_poisson(e, 0.2).unwrap(), 0.1, 0.1)
            .unwrap(),
    );
    let geometry = BondGeometry {
        centres: [DVec2::ZERO, DVec2::new(side, 0.0)],
        edge: [
            DVec2::new(0.5 * side, -0.5 * side),
            DVec2::new(0.5 * side, 0.5 * side),
        ],
        thickness: 1.0,
        ..Default::default()
    };
    let bond = model.bond(&geometry).unwrap();
    let k = model.tangent_stiffness(&bond, &BondKinematics::at_rest(&geometry));
    // A vanishing contact stiffness: the bond alone sets the step.
    let law = Composite::new(FengOwen::new(1e-6, 0.0).unwrap(), Frictionless);
    let est = Simulation::builder(law)
        .particle(Particle::new(square.clone(), Pose::default(), rho))
        .particle(Particle::new(
            square.clone(),
            Pose::from_position(geometry.centres[1]),
            rho,
        ))
        .cohesion(model, vec![([0, 1], bond)])
        .integrator(VelocityVerlet)
        .stable_dt()
        .unwrap();
    let m = rho * side * side;
    let theta = rho * square.polar_moment();
    let scale = |a: usize| if a % 3 == 2 { theta } else { m };
    let scaled: [[f64; 6]; 6] =
        std::array::from_fn(|r| std::array::from_fn(|c| k[r][c] / (scale(r) * scale(c)).sqrt()));
    let exact = eigenvalues(scaled).into_iter().fold(0.0, f64::max);
    let axial = 2.0 * e * side / side / m;
    assert_eq!(est.source, ModeSource::Bonds);
    let w2 = est.omega * est.omega;
    assert!(
        exact >= axial * (1.0 - 1e-9),
        "{exact:e} vs axial {axial:e}"
    );
    assert!(
        w2 >= exact * (1.0 - 1e-9) && w2 <= 1.5 * exact,
        "{w2:e} vs exact {exact:e}"
    );
}

#[test]
fn gear_is_limited_by_the_damping_of_the_papers_pack() {
    // Eq. 5 with the paper's γ_n = 1e5 1/s in a dense pack: damping, not stiffness, limits
    // the Gear corrector (γΔt ≲ 0.16), and the paper's Δt = 1e-6 s is beyond it, while
    // velocity Verlet (γΔt ≤ 2) takes it.
    let law = Composite::new(TillemansHerrmann::new(1e9, 1e5).unwrap(), Frictionless);
    let pack = || {
        Simulation::builder(law)
            .particles(hexagon_pack(0.005, 6, 6))
            .dt(1e-6)
    };
    let gear = pack().stable_dt().unwrap();
    assert!(gear.damping_rate * gear.dt > 0.1, "{gear}");
    assert!(gear.dt < 1e-6, "{gear}");
    match pack().build() {
        Err(DemError::TimeStepTooLarge { dt, estimate }) => {
            assert_eq!(dt, 1e-6);
            assert_eq!(estimate, gear);
        }
        other => panic!("expected a refusal, got {:?}", other.map(|_| ())),
    }
    let verlet = pack().integrator(VelocityVerlet).build().unwrap();
    assert!(verlet.stable_dt().dt > 1e-6);
}

#[test]
fn the_refusal_names_the_step_the_mode_and_the_way_out() {
    let law = Composite::new(FengOwen::new(1e11, 0.0).unwrap(), Frictionless);
    let builder = Simulation::builder(law)
        .particles(hexagon_pack(0.005, 3, 3))
        .integrator(VelocityVerlet)
        .dt(1e-3);
    let err = builder.clone().build().unwrap_err();
    let text = err.to_string();
    assert!(
        text.starts_with("Δt = 1e-3 s exceeds the largest stable step"),
        "{text}"
    );
    assert!(
        text.contains("VelocityVerlet") && text.contains("particle"),
        "{text}"
    );
    assert!(text.contains("unchecked_dt"), "{text}");
    // The opt-out builds it, and set_dt is not checked either then.
    let mut sim = builder.unchecked_dt().build().unwrap();
    sim.set_dt(1.0).unwrap();
    // Checked, set_dt refuses what build refuses and keeps the old step.
    let mut checked = Simulation::builder(law)
        .particles(hexagon_pack(0.005, 3, 3))
        .integrator(VelocityVerlet)
        .dt(1e-7)
        .build()
        .unwrap();
    let limit = checked.stable_dt().dt;
    checked.set_dt(0.9 * limit).unwrap();
    assert!(matches!(
        checked.set_dt(1.1 * limit),
        Err(DemError::TimeStepTooLarge { .. })
    ));
    assert_eq!(checked.dt(), 0.9 * limit);
}
