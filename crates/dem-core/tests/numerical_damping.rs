//! Numerical damping against closed forms: global viscous damping slows a free particle as
//! v₀·e^{−ct} (and exactly as velocity Verlet's discrete map says); Cundall's local damping
//! relaxes a particle pressed on a floor to the undamped equilibrium; the energy ledger
//! books what the damping takes out; bad parameters are named; a checkpoint keeps the
//! damping's state.

use dem_core::prelude::*;
use dem_core::{Checkpoint, SimulationBuilder};

const SIDE: f64 = 0.01;
const DENSITY: f64 = 1000.0;
/// m = 0.1 kg.
const MASS: f64 = DENSITY * SIDE * SIDE;

type Law = Composite<FengOwen, Frictionless>;

/// A free square sliding and spinning, no contact.
fn sliding(damping: NumericalDamping) -> SimulationBuilder<Law> {
    let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    let square = ConvexPolygon::rectangle(SIDE, SIDE).unwrap();
    Simulation::builder(law)
        .particle(
            Particle::new(square, Pose::default(), DENSITY)
                .with_velocity(DVec2::new(1.0, -0.5), 3.0),
        )
        .damping(damping)
        .guard(RunGuard::default().with_domain(Domain::Unbounded).unwrap())
}

/// With velocity Verlet the force sees the half-step velocity u = v + ½aΔt, so with
/// h = cΔt: u₁ = (1 − h/2)·v₀, u' = (1 − h)·u between steps and v = (1 − h/2)·u at the end
/// of each: vₙ = v₀·(1 − h/2)²·(1 − h)ⁿ⁻¹, to round-off (1e-12 relative over 10⁴ steps).
/// Against the continuous e^{−ct} the map errs by n·h²/2 = ct·h/2 = 5e-5 at ct = 1,
/// h = 1e-4 (1e-4 allowed); GearPc5 sees its quintic prediction of v(t + Δt) and is far
/// closer (its start from a = −c·v₀ with no higher derivatives costs O(h²) once: 1e-7
/// allowed).
#[test]
fn global_viscous_damping_slows_a_free_particle_as_exp_minus_ct() {
    let c = 10.0;
    let (dt, steps) = (1e-5, 10_000u64);
    let t = dt * steps as f64;
    let h = c * dt;
    let v0 = DVec3::new(1.0, -0.5, 3.0);
    let model = NumericalDamping::viscous(c).unwrap();

    let mut verlet = sliding(model)
        .integrator(VelocityVerlet)
        .dt(dt)
        .build()
        .unwrap();
    verlet.run(steps, &mut ()).unwrap();
    let v = verlet.dofs()[0].v;
    let discrete = (1.0 - h / 2.0).powi(2) * (1.0 - h).powi(steps as i32 - 1);
    let exact = (-c * t).exp();
    for k in 0..3 {
        assert!(
            (v[k] - v0[k] * discrete).abs() < 1e-12 * v0[k].abs(),
            "component {k}: {} vs {}",
            v[k],
            v0[k] * discrete
        );
        assert!((v[k] / v0[k] / exact - 1.0).abs() < 1e-4);
    }
    // The position is the integral: x = v₀·(1 − e^{−ct})/c, to the same first order.
    let x = v0.x * (1.0 - exact) / c;
    assert!((verlet.position(0).x / x - 1.0).abs() < 1e-4);

    let mut gear = sliding(model).dt(dt).build().unwrap();
    gear.run(steps, &mut ()).unwrap();
    let v = gear.dofs()[0].v;
    for k in 0..3 {
        assert!(
            (v[k] / v0[k] / exact - 1.0).abs() < 1e-7,
            "component {k}: {}",
            v[k] / v0[k] / exact - 1.0
        );
    }

    // All of the kinetic energy lost is booked as numerical damping. The trapezoid over
    // end-of-step powers errs against each integrator's energy loss at second order in h,
    // summed over ct/h steps: O(h·ct), 1e-4 allowed of what was dissipated.
    for e in [verlet.energy(), gear.energy()] {
        let start = 0.5 * MASS * (v0.x * v0.x + v0.y * v0.y) + 0.5 * gear.inertia(0) * v0.z * v0.z;
        assert!(e.numerical_damping > 0.8 * start, "{e:?}");
        assert!(
            (e.balance() - start).abs() < 1e-4 * e.numerical_damping,
            "{e:?}"
        );
    }
}

/// A square dropped from touching onto a stiff floor with no contact damping, pressed by
/// its weight and an external load: undamped it oscillates for ever about the static
/// overlap δ = (m·g + P)/k (k = t·E_n·b², eq. 7); with Cundall's local damping (α = 0.7)
/// it comes to rest there, and all the energy released, (m·g + P)·δ − ½kδ² = ½kδ², is
/// booked as numerical damping. The rotation is held: a small tilt of a face contact is a
/// neutral mode of eq. 7 (A₀ = b·d at the centre's depth d either way), in which the
/// round-off of the overlap would let the square drift and rest tilted, on a slightly
/// different overlap.
#[test]
fn local_damping_relaxes_a_pressed_particle_to_rest() {
    let (e_n, g, press) = (1e10, 9.81, 2.0);
    let k = e_n * SIDE * SIDE;
    let weight = MASS * g + press;
    let delta = weight / k;
    let make = |damping: NumericalDamping| {
        let law = Composite::new(FengOwen::new(e_n, 0.0).unwrap(), Frictionless);
        let square = ConvexPolygon::rectangle(SIDE, SIDE).unwrap();
        let b = Simulation::builder(law)
            .particle(
                Particle::new(
                    square,
                    Pose::from_position(DVec2::new(0.0, SIDE / 2.0)),
                    DENSITY,
                )
                .with_motion(Motion::Partial {
                    x: None,
                    y: None,
                    rotation: Some(0.0),
                }),
            )
            .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap())
            .gravity(DVec2::new(0.0, -g))
            .load(ExternalLoad::new(vec![0], DVec2::new(0.0, -press), 0.0))
            .damping(damping)
            .integrator(VelocityVerlet);
        let dt = 0.1 * b.stable_dt().unwrap().dt;
        b.dt(dt).build().unwrap()
    };
    // ω = √(k/m) = 3.2e4 rad/s: a period is 2e-4 s, about 100 steps at a tenth of the
    // stable step; 20 000 steps are 200 periods.
    let steps = 20_000;
    let mut free = make(NumericalDamping::None);
    free.run(steps, &mut ()).unwrap();
    let mut damped = make(NumericalDamping::local(0.7).unwrap());
    damped.run(steps, &mut ()).unwrap();

    // Undamped, the particle still swings through ±δ about the rest position.
    let released = 0.5 * k * delta * delta;
    assert!(free.energy().kinetic + free.energy().elastic > 0.5 * released);
    assert_eq!(free.energy().numerical_damping, 0.0);

    // Damped, it is at rest at the static overlap (round-off of the position, 1e-9 of δ;
    // the kinetic energy below 1e-12 of the released energy).
    let e = *damped.energy();
    assert!(e.kinetic < 1e-12 * released, "{e:?}");
    let y = damped.position(0).y;
    assert!(
        (SIDE / 2.0 - y - delta).abs() < 1e-6 * delta,
        "{} vs {delta}",
        SIDE / 2.0 - y
    );
    // Equilibrium: the unbalanced force, damping included, is gone.
    assert!(damped.force(0).truncate().length() < 1e-6 * weight);
    // The elastic energy left is ½kδ² (1e-5: the position's tolerance, twice).
    assert!((e.elastic - released).abs() < 1e-5 * released, "{e:?}");
    // Gravity's work is read off the position, m·g·δ exactly. The load's is the trapezoid
    // of P·v, which under velocity Verlet is P·Σ½(vₙ + vₙ₊₁)Δt = P·(δ − ¼Δt²(a_end − a₀)):
    // a bounded offset, here 1 % of P·δ because the overlap is so small, that the test
    // checks to round-off (a₀ = −(g + P/m) at the start, a_end = 0 at rest).
    let dt = damped.dt();
    assert!((e.gravity_work - MASS * g * delta).abs() < 1e-5 * MASS * g * delta);
    let booked = press * (delta - 0.25 * dt * dt * (g + press / MASS));
    assert!(
        (e.load_work - booked).abs() < 1e-5 * booked,
        "{} vs {booked}",
        e.load_work
    );
    // The balance closes to velocity Verlet's energy error, the difference of the kinetic
    // energy it integrates from its shadow energy: of the order (ωΔt)²/4 of the energy of
    // the motion, released here at once (ωΔt = 0.2: 1 %; measured 0.35 %).
    let omega_dt = (k / MASS).sqrt() * dt;
    assert!(e.numerical_damping > 0.9 * released, "{e:?}");
    assert!(
        e.balance().abs() < 0.25 * omega_dt * omega_dt * e.numerical_damping,
        "{e:?}"
    );
}

#[test]
fn damping_parameters_out_of_range_are_named() {
    for alpha in [-0.1, 1.0, 1.5, f64::NAN] {
        let e = NumericalDamping::local(alpha).unwrap_err();
        assert_eq!((e.owner, e.name), ("NumericalDamping", "alpha"));
        let err = sliding(NumericalDamping::Local { alpha })
            .dt(1e-5)
            .build()
            .map(drop)
            .unwrap_err();
        assert!(
            matches!(err, DemError::Invalid(e) if e.name == "alpha"),
            "{err}"
        );
    }
    for rate in [-1.0, f64::INFINITY] {
        let e = NumericalDamping::viscous(rate).unwrap_err();
        assert_eq!((e.name, e.value), ("rate", rate));
    }
    let mut sim = sliding(NumericalDamping::None).dt(1e-5).build().unwrap();
    let err = sim
        .set_damping(NumericalDamping::Viscous { rate: -2.0 })
        .unwrap_err();
    assert_eq!(
        err.to_string(),
        "NumericalDamping: `rate` = -2 is invalid: must be non-negative and finite"
    );
    assert_eq!(sim.damping(), NumericalDamping::None);
}

/// Switched on mid-run, the damping starts from there; switched off, the particle keeps
/// its speed; a checkpoint taken with damping on resumes bit for bit, and one whose damping
/// forces do not match the particles is refused.
#[test]
fn damping_changes_and_checkpoints() {
    let make = || {
        let mut sim = sliding(NumericalDamping::None)
            .integrator(VelocityVerlet)
            .dt(1e-5)
            .build()
            .unwrap();
        sim.run(10, &mut ()).unwrap();
        sim.set_damping(NumericalDamping::local(0.3).unwrap())
            .unwrap();
        sim.run(10, &mut ()).unwrap();
        sim.set_damping(NumericalDamping::viscous(50.0).unwrap())
            .unwrap();
        sim
    };
    let mut straight = make();
    straight.run(200, &mut ()).unwrap();
    let mut first = make();
    first.run(50, &mut ()).unwrap();
    let mut resumed = Simulation::from_checkpoint(first.to_checkpoint()).unwrap();
    resumed.run(150, &mut ()).unwrap();
    assert_eq!(resumed.dofs(), straight.dofs());
    assert_eq!(resumed.energy(), straight.energy());
    // A free particle has no force to damp locally: the local phase left it alone, the
    // viscous phase slowed it.
    let v = straight.velocity(0).x;
    // 200 viscous steps of cΔt = 5e-4: e^{−0.1}, to the map's first order and the half
    // kick that still had the undamped acceleration (relative 2.5e-4; 1e-3 allowed).
    assert!((v / (-0.1f64).exp() - 1.0).abs() < 1e-3, "{v}");

    straight.set_damping(NumericalDamping::None).unwrap();
    let before = straight.velocity(0);
    straight.run(10, &mut ()).unwrap();
    // Verlet's first half kick still carries the last damping force; then none.
    let after = straight.velocity(0);
    straight.run(10, &mut ()).unwrap();
    assert_eq!(straight.velocity(0), after);
    assert!(after.x < before.x);

    let mut json = serde_json::to_value(first.to_checkpoint()).unwrap();
    json["damping"]["forces"] = serde_json::Value::Array(Vec::new());
    let damaged: Checkpoint<Law, NoCohesion, VelocityVerlet> =
        serde_json::from_value(json).unwrap();
    let err = Simulation::from_checkpoint(damaged).map(drop).unwrap_err();
    assert!(
        matches!(&err, DemError::Invalid(e) if e.name == "damping forces"),
        "{err}"
    );
}
