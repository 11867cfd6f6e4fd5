//! Changing the loading of a running simulation: wall motions and prescribed particle
//! motions.

use dem_cohesion::CohesionModel;
use dem_contact::ContactLaw;
use dem_geom::InvalidValue;
use dem_integrate::Integrator;

use crate::energy::gravity_potential;
use crate::guard::{Guard, energy_floor, scene_bounds};
use crate::particle::{PRESCRIBED_ALL, free_part};
use crate::{DemError, Motion, RunGuard, Simulation, WallMotion};

/// The owner named in the [`InvalidValue`]s of these calls.
const OWNER: &str = "Simulation";

impl<C: ContactLaw, B: CohesionModel, I: Integrator> Simulation<C, B, I> {
    /// Changes the time step from the next step on (s in SI, > 0), checked against the
    /// stable step ([`stable_dt`](Self::stable_dt)) unless the simulation was built with
    /// [`unchecked_dt`](crate::SimulationBuilder::unchecked_dt). The integrators keep their
    /// history across the change (see [`GearPc5`](crate::integrate::GearPc5), "Changing
    /// Δt"). Nothing is changed on an error.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let mut sim = Simulation::builder(law).particle(p)
    ///     .wall(Wall::half_plane(DVec2::new(0.0, -0.1), DVec2::Y).unwrap())
    ///     .integrator(VelocityVerlet)
    ///     .dt(1e-6).build().unwrap();
    /// sim.set_dt(2e-6).unwrap();
    /// assert_eq!(sim.dt(), 2e-6);
    /// assert!(matches!(sim.set_dt(1.0), Err(DemError::TimeStepTooLarge { .. })));
    /// assert!(sim.set_dt(-1.0).is_err());
    /// assert_eq!(sim.dt(), 2e-6);
    /// ```
    pub fn set_dt(&mut self, dt: f64) -> Result<(), DemError> {
        InvalidValue::positive(OWNER, "dt", dt)?;
        self.check_dt(dt)?;
        self.clock.dt = dt;
        Ok(())
    }

    /// Changes how wall `w` moves from the next step on (e.g. to ramp a platen's speed). A
    /// servo set here starts with a zero integral.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1.0);
    /// let mut sim = Simulation::builder(law).particle(p)
    ///     .wall(Wall::half_plane(DVec2::new(0.0, -1.0), DVec2::Y).unwrap())
    ///     .dt(1e-6).build().unwrap();
    /// sim.set_wall_motion(0, WallMotion::Velocity(DVec2::new(0.0, 0.5))).unwrap();
    /// assert!(sim.set_wall_motion(0, WallMotion::Velocity(DVec2::NAN)).is_err());
    /// ```
    pub fn set_wall_motion(&mut self, w: usize, motion: WallMotion) -> Result<(), DemError> {
        if w >= self.walls.len() {
            return Err(InvalidValue::new(OWNER, "wall index", w as f64, "no such wall").into());
        }
        motion.validate(w, self.walls.len())?;
        self.walls.set_motion(w, motion);
        Ok(())
    }

    /// Changes how the particles `ids` move from the next step on (a loading programme:
    /// ramping a prescribed velocity up, holding, unloading, releasing a support).
    ///
    /// Prescribed components take their new velocity at once; components that become free
    /// keep the velocity they had. When the set of prescribed components of a particle
    /// changes, its integrator state is started afresh from its current acceleration (for
    /// [`GearPc5`](crate::integrate::GearPc5) the higher derivatives are dropped, as at
    /// the first step); a change of the prescribed velocities alone leaves it untouched.
    /// The energy ledger stays balanced: the kinetic energy the change adds to or removes
    /// from the free components is booked as driver work.
    ///
    /// Errors name the offending particle index (one that does not exist or was removed) or
    /// velocity; nothing is changed then.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let hex = ConvexPolygon::regular(6, 0.01).unwrap();
    /// let mut sim = Simulation::builder(law)
    ///     .particle(Particle::new(hex, Pose::default(), 3300.0).with_motion(Motion::Fixed))
    ///     .dt(1e-5).build().unwrap();
    /// // Ramp the support's speed up over ten steps.
    /// for k in 1..=10 {
    ///     let v = 1e-3 * k as f64 / 10.0;
    ///     sim.set_motion(&[0], Motion::Prescribed { velocity: DVec2::new(0.0, v),
    ///                                               angular_velocity: 0.0 }).unwrap();
    ///     sim.step().unwrap();
    /// }
    /// assert_eq!(sim.velocity(0).y, 1e-3);
    /// assert!(sim.set_motion(&[1], Motion::Fixed).is_err());
    /// ```
    pub fn set_motion(&mut self, ids: &[u32], motion: Motion) -> Result<(), DemError> {
        motion.validate()?;
        let (mask, prescribed) = motion.constraint();
        for &i in ids {
            self.editable(i as usize, "motion: particle index")?;
        }
        let kinetic_before = self.energy.ledger.kinetic;
        let gravity_before = gravity_potential(&self.bodies, &self.dofs, self.gravity);
        for &i in ids {
            let i = i as usize;
            let old = self.bodies.prescribed[i];
            let dof = &mut self.dofs[i];
            dof.v = free_part(dof.v, mask) + prescribed;
            self.bodies.prescribed[i] = mask;
            if old != mask && mask != PRESCRIBED_ALL {
                let a = self.acceleration(i);
                self.integrator
                    .initialize(&self.dofs[i], &mut self.integrator_state[i], a);
            }
        }
        // Keep the ledger's balance: what the change did to the free components' kinetic
        // energy and to the gravity potential is the drivers' doing.
        self.book_energy(None);
        let gravity_after = gravity_potential(&self.bodies, &self.dofs, self.gravity);
        self.energy
            .constraints_changed(kinetic_before, gravity_before, gravity_after);
        Ok(())
    }

    /// Replaces the [run guard](crate::guard) (`None` turns it off). The new guard starts
    /// from the state now: the energy balance is measured from here, and a
    /// [`Domain::Around`](crate::Domain::Around) is the box around the particles and walls
    /// as they are now.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let mut sim = Simulation::builder(law).particle(p).dt(1e-6).build().unwrap();
    /// assert_eq!(sim.guard(), Some(RunGuard::default()));
    /// sim.set_guard(None);
    /// assert_eq!(sim.guard(), None);
    /// ```
    pub fn set_guard(&mut self, guard: Option<RunGuard>) {
        self.guard = guard.map(|limits| {
            let areas = self.bodies.shapes.iter().map(|s| s.area()).collect();
            let bounds = scene_bounds(
                &self.placement.centres,
                &self.bodies.radius,
                &self.walls.current,
            );
            let floor = energy_floor(&self.bodies.mass, &self.bodies.radius);
            let balances = self.law.has_potential();
            Guard::new(limits, areas, bounds, &self.energy.ledger, floor, balances)
        });
    }

    /// The limits of the [run guard](crate::guard), `None` when it is off.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let sim = Simulation::builder(law).particle(p).dt(1e-6).build().unwrap();
    /// assert_eq!(sim.guard().unwrap().overlap_limit(), 0.2);
    /// ```
    pub fn guard(&self) -> Option<RunGuard> {
        self.guard.as_ref().map(|g| g.limits)
    }
}
