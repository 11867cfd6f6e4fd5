//! Editing a built simulation between steps: the poses and velocities of its particles,
//! and removing particles (see the [`removal`](crate::removal) module).

use dem_cohesion::CohesionModel;
use dem_contact::ContactLaw;
use dem_geom::{
    InvalidValue, Pose,
    glam::{DVec2, DVec3},
};
use dem_integrate::Integrator;

use crate::energy::gravity_potential;
use crate::particle::PRESCRIBED_ALL;
use crate::removal::Removal;
use crate::{DemError, Simulation};

/// The owner named in the [`InvalidValue`]s of these calls.
const OWNER: &str = "Simulation";

impl<C: ContactLaw, B: CohesionModel, I: Integrator> Simulation<C, B, I> {
    /// Moves particle `i` to `pose` (centroid in m in SI, angle in rad), at once: a
    /// teleport, between steps. Its velocity is kept.
    ///
    /// The forces are evaluated again at the new placement (one force pass, which
    /// advances no contact, bond or plate history: the next step does), so that the
    /// integrator states of the particle and of the particles it touched or is bonded to,
    /// before or after the move, restart from their accelerations there (as
    /// [`set_motion`](Self::set_motion) restarts them; for
    /// [`GearPc5`](crate::integrate::GearPc5) the higher derivatives are dropped), the
    /// contacts it now makes are in the lists and the views at once, and the energy ledger
    /// stays balanced: the elastic energy the move puts in or takes out is booked as driver
    /// work, and gravity's work is kept (the reference of its potential moves with the
    /// particle, as for `set_motion`). The neighbour list measures every particle's
    /// displacement from its last rebuild, so a jump of any length is caught: it rebuilds
    /// when the jump uses up half the skin.
    ///
    /// Errors name the offending index or value ([`DemError::Invalid`]): a particle that
    /// does not exist or was removed, a non-finite position or angle. Nothing is changed
    /// then. Moving many particles costs one force pass each.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// let sq = ConvexPolygon::rectangle(0.01, 0.01).unwrap();
    /// let mut sim = Simulation::builder(law)
    ///     .particle(Particle::new(sq.clone(), Pose::default(), 1000.0))
    ///     .particle(Particle::new(sq, Pose::from_position(DVec2::new(1.0, 0.0)), 1000.0))
    ///     .integrator(VelocityVerlet)
    ///     .dt(1e-6).build().unwrap();
    /// let balance = sim.energy().balance();
    /// // Onto particle 0, overlapping it by 0.1 mm.
    /// sim.set_pose(1, Pose::from_position(DVec2::new(0.0099, 0.0))).unwrap();
    /// assert_eq!(sim.contact_count(), 1);
    /// assert!(sim.energy().elastic > 0.0);
    /// assert!((sim.energy().balance() - balance).abs() < 1e-15);
    /// sim.step().unwrap();
    /// assert!(sim.velocity(1).x > 0.0); // pushed away
    /// assert!(sim.set_pose(2, Pose::default()).is_err());
    /// assert!(sim.set_pose(0, Pose::from_position(DVec2::NAN)).is_err());
    /// ```
    pub fn set_pose(&mut self, i: usize, pose: Pose) -> Result<(), DemError> {
        self.editable(i, "pose: particle index")?;
        InvalidValue::finite_vector(OWNER, "pose position", pose.position)?;
        InvalidValue::finite(OWNER, "pose angle", pose.angle)?;
        let (kinetic_before, elastic_before) =
            (self.energy.ledger.kinetic, self.energy.ledger.elastic);
        let gravity_before = gravity_potential(&self.bodies, &self.dofs, self.gravity);
        let mut partners = self.partners(&[i]);
        self.dofs[i].q = pose.position.extend(pose.angle);
        self.evaluate_forces()?;
        partners.extend(self.partners(&[i]));
        for k in partners.into_iter().chain([i]) {
            self.restart_integrator(k);
        }
        self.book_energy(None);
        let gravity_after = gravity_potential(&self.bodies, &self.dofs, self.gravity);
        // The driver work is the change of kinetic and elastic energy: handing the ledger
        // the elastic change as kinetic energy the change removed books both.
        let elastic_change = self.energy.ledger.elastic - elastic_before;
        self.energy.constraints_changed(
            kinetic_before - elastic_change,
            gravity_before,
            gravity_after,
        );
        Ok(())
    }

    /// Sets the velocity of particle `i`'s centroid (m/s in SI) and its angular velocity
    /// `omega` (rad/s), at once, between steps. A prescribed component moves with the
    /// velocity set here from then on (as if [`set_motion`](Self::set_motion) had
    /// prescribed it).
    ///
    /// The particle's integrator state restarts from its current acceleration, as
    /// [`set_motion`](Self::set_motion) restarts it, and the energy ledger stays balanced:
    /// the kinetic energy the change adds to or takes from the free components is booked
    /// as driver work.
    ///
    /// Errors name the offending index or value ([`DemError::Invalid`]): a particle that
    /// does not exist or was removed, a non-finite velocity. Nothing is changed then.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let hex = ConvexPolygon::regular(6, 0.01).unwrap();
    /// let mut sim = Simulation::builder(law)
    ///     .particle(Particle::new(hex, Pose::default(), 3300.0))
    ///     .integrator(VelocityVerlet)
    ///     .dt(1e-5).build().unwrap();
    /// sim.set_velocity(0, DVec2::new(0.0, 2.0), 0.5).unwrap();
    /// sim.step().unwrap();
    /// assert_eq!((sim.velocity(0), sim.angular_velocity(0)), (DVec2::new(0.0, 2.0), 0.5));
    /// // The kinetic energy the change gave is the drivers' work: the balance holds.
    /// let e = sim.energy();
    /// assert!((e.kinetic - e.driver_work).abs() < 1e-15 * e.kinetic);
    /// assert!(sim.set_velocity(0, DVec2::new(f64::INFINITY, 0.0), 0.0).is_err());
    /// ```
    pub fn set_velocity(&mut self, i: usize, velocity: DVec2, omega: f64) -> Result<(), DemError> {
        self.editable(i, "velocity: particle index")?;
        InvalidValue::finite_vector(OWNER, "velocity", velocity)?;
        InvalidValue::finite(OWNER, "angular velocity", omega)?;
        let kinetic_before = self.energy.ledger.kinetic;
        let gravity = gravity_potential(&self.bodies, &self.dofs, self.gravity);
        self.dofs[i].v = velocity.extend(omega);
        self.restart_integrator(i);
        self.book_energy(None);
        self.energy
            .constraints_changed(kinetic_before, gravity, gravity);
        Ok(())
    }

    /// Removes the particles `ids` from the run, at once, between steps (see the
    /// [`removal`](crate::removal) module for what a removal does: the slot stays, the
    /// particle is at rest and takes part in nothing, its bonds break, the ledger books
    /// what left, a [`Removal`] records it). A particle named twice is removed once.
    ///
    /// Errors name a particle that does not exist or was removed before
    /// ([`DemError::Invalid`]); nothing is changed then.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let hex = ConvexPolygon::regular(6, 0.01).unwrap();
    /// let mut sim = Simulation::builder(law)
    ///     .particles((0..3).map(|k| Particle::new(hex.clone(),
    ///         Pose::from_position(DVec2::new(0.05 * k as f64, 0.0)), 3300.0)
    ///         .with_velocity(DVec2::new(0.0, 1.0), 0.0)))
    ///     .integrator(VelocityVerlet)
    ///     .dt(1e-5).build().unwrap();
    /// let kinetic = sim.energy().kinetic;
    /// sim.remove_particles(&[1]).unwrap();
    /// assert_eq!(sim.particle_count(), 3); // the slot stays
    /// assert!(sim.is_removed(1) && sim.velocity(1) == DVec2::ZERO);
    /// assert_eq!(sim.removed()[0].velocity, DVec2::new(0.0, 1.0));
    /// // A third of the kinetic energy left with it.
    /// let e = sim.energy();
    /// assert!((e.removed - kinetic / 3.0).abs() < 1e-15 * kinetic);
    /// assert!((e.kinetic + e.removed - kinetic).abs() < 1e-15 * kinetic);
    /// assert!(sim.remove_particles(&[1]).is_err());
    /// assert!(sim.remove_particles(&[3]).is_err());
    /// ```
    pub fn remove_particles(&mut self, ids: &[u32]) -> Result<(), DemError> {
        for &i in ids {
            self.editable(i as usize, "remove: particle index")?;
        }
        let mut ids: Vec<usize> = ids.iter().map(|&i| i as usize).collect();
        ids.sort_unstable();
        ids.dedup();
        self.remove(&ids)
    }

    /// The particles removed so far, in the order of removal: those that left the domain
    /// (with [`Leaving::Remove`](crate::Leaving::Remove)) and those
    /// [`remove_particles`](Self::remove_particles) removed.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1.0);
    /// let sim = Simulation::builder(law).particle(p).dt(1e-3).build().unwrap();
    /// assert!(sim.removed().is_empty());
    /// ```
    pub fn removed(&self) -> &[Removal] {
        self.removals.records()
    }

    /// Whether particle `i` has been removed (`false` for an index beyond the particles).
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1.0);
    /// let mut sim = Simulation::builder(law).particle(p).dt(1e-3).build().unwrap();
    /// sim.remove_particles(&[0]).unwrap();
    /// assert!(sim.is_removed(0) && !sim.is_removed(1));
    /// ```
    pub fn is_removed(&self, i: usize) -> bool {
        i < self.dofs.len() && self.removals.is_gone(i)
    }

    /// An error unless particle `i` exists and has not been removed.
    pub(crate) fn editable(&self, i: usize, name: &'static str) -> Result<(), DemError> {
        let reason = if i >= self.dofs.len() {
            "no such particle"
        } else if self.removals.is_gone(i) {
            "the particle was removed"
        } else {
            return Ok(());
        };
        Err(InvalidValue::new(OWNER, name, i as f64, reason).into())
    }

    /// The live particles that touch or are bonded to one of `ids` (sorted) at the last
    /// force pass, not in `ids`, each once, in order.
    fn partners(&self, ids: &[usize]) -> Vec<usize> {
        let named = |i: u32| ids.binary_search(&(i as usize)).is_ok();
        let touching = self.particle_contacts.active().map(|(p, _)| p);
        let mut out: Vec<usize> = (touching.chain(self.bonds.pairs().iter().copied()))
            .filter(|&[i, j]| named(i) != named(j))
            .map(|[i, j]| if named(i) { j as usize } else { i as usize })
            .collect();
        out.sort_unstable();
        out.dedup();
        out
    }

    /// Takes the forces of the removed particles' contacts and bonds (`gone`) out of the
    /// last force pass's sums, on their partners and on the walls (the sums as the force
    /// pass would have made them without those interactions, up to rounding).
    fn withdraw_forces(&mut self, gone: impl Fn(u32) -> bool) {
        let forces = &mut self.forces;
        for ([i, j], r) in self.particle_contacts.active() {
            if gone(i) && !gone(j) {
                forces[j as usize] -= r.force_on_j.extend(r.torque_j);
            } else if gone(j) && !gone(i) {
                forces[i as usize] -= (-r.force_on_j).extend(r.torque_i);
            }
        }
        for ([i, w], r) in self.wall_contacts.active() {
            if gone(i) {
                self.walls.reaction[w as usize] -= r.force_on_j;
            }
        }
        for (r, &[i, j]) in self.bonds.responses().iter().zip(self.bonds.pairs()) {
            if gone(i) && !gone(j) {
                forces[j as usize] -= r.force_on_j.extend(r.torque[1]);
            } else if gone(j) && !gone(i) {
                forces[i as usize] -= (-r.force_on_j).extend(r.torque[0]);
            }
        }
    }

    /// Particle `i`'s integrator state started afresh from its acceleration now (nothing
    /// for a fully prescribed particle, which the integrator does not move).
    fn restart_integrator(&mut self, i: usize) {
        if self.bodies.prescribed[i] != PRESCRIBED_ALL {
            let a = self.acceleration(i);
            self.integrator
                .initialize(&self.dofs[i], &mut self.integrator_state[i], a);
        }
    }

    /// The forces of the state as it is now, between steps: placement, neighbour lists,
    /// one force pass whose histories (the laws' states, the overlap warm starts, the
    /// bonds' data, the plate's springs) are put back afterwards, so that only the next
    /// step advances them.
    fn evaluate_forces(&mut self) -> Result<(), DemError> {
        self.refresh_geometry();
        self.update_neighbours()?;
        let saved = (
            self.particle_contacts.clone(),
            self.wall_contacts.clone(),
            self.bonds.clone(),
            self.plate.clone(),
        );
        self.force_pass(self.clock.time);
        self.particle_contacts.restore_histories(saved.0);
        self.wall_contacts.restore_histories(saved.1);
        self.bonds.restore_data(saved.2);
        self.plate.restore_springs(saved.3);
        Ok(())
    }

    /// Removes the particles whose centres left the guard's domain, when the guard removes
    /// them.
    pub(crate) fn remove_leaving(&mut self) -> Result<(), DemError> {
        let Some(guard) = self.guard.as_ref().filter(|g| g.removes_leaving()) else {
            return Ok(());
        };
        let removals = &self.removals;
        let leaving = |i: usize| !removals.is_gone(i) && guard.outside(self.dofs[i].q.truncate());
        // Allocates only in a step in which a particle leaves.
        if !(0..self.dofs.len()).any(leaving) {
            return Ok(());
        }
        let ids: Vec<usize> = (0..self.dofs.len()).filter(|&i| leaving(i)).collect();
        self.remove(&ids)
    }

    /// Removes the live particles `ids` (sorted, unique).
    fn remove(&mut self, ids: &[usize]) -> Result<(), DemError> {
        let n = self.dofs.len();
        let e = self.energy.ledger;
        let gravity_before = gravity_potential(&self.bodies, &self.dofs, self.gravity);
        // The neighbour list's last rebuild, less the removed particles: the same pairs
        // less theirs, so the candidate lists (filtered alike) stay its pairs.
        let (ref_centres, ref_radii) = self.neighbours.reference();
        let listed = |k: usize| {
            let live = self.removals.live();
            let i = if live.is_empty() { k } else { live[k] as usize };
            ids.binary_search(&i).is_err()
        };
        let (centres, radii): (Vec<DVec2>, Vec<f64>) = (0..ref_centres.len())
            .filter(|&k| listed(k))
            .map(|k| (ref_centres[k], ref_radii[k]))
            .unzip();
        // The partners feel the removed particles no more: their integrator states
        // restart from the forces of the last step without them.
        let partners = self.partners(ids);
        self.withdraw_forces(|i| ids.binary_search(&(i as usize)).is_ok());
        for &k in &partners {
            self.restart_integrator(k);
        }
        for &i in ids {
            let d = &mut self.dofs[i];
            let record = Removal {
                step: self.clock.steps,
                time: self.clock.time,
                particle: i as u32,
                position: d.q.truncate(),
                velocity: d.v.truncate(),
                angular_velocity: d.v.z,
            };
            d.v = DVec3::ZERO;
            self.removals.push(record, n);
            self.bodies.prescribed[i] = PRESCRIBED_ALL;
            self.integrator_state[i] = I::State::default();
            self.forces[i] = (self.gravity * self.bodies.mass[i]).extend(0.0);
            self.plate.release(i);
        }
        self.neighbours.rebuild(&centres, &radii)?;
        let released = self
            .bonds
            .break_bonds_of(self.removals.gone(), self.clock.steps)
            .unwrap_or(0.0);
        self.energy.release(released);
        let removals = &self.removals;
        let live = |i: u32| !removals.is_gone(i as usize);
        self.particle_contacts
            .retain_pairs(|[i, j]| live(i) && live(j));
        self.wall_contacts.retain_pairs(|[i, _]| live(i));
        self.suppress_bonded_contacts();
        debug_assert!({
            let mut listed = Vec::new();
            self.removals
                .extend_pairs(self.neighbours.pairs(), &mut listed);
            listed == self.particle_contacts.pairs()
        });
        self.book_energy(None);
        let gravity_after = gravity_potential(&self.bodies, &self.dofs, self.gravity);
        self.energy.particles_removed(
            [e.kinetic, e.elastic, released],
            gravity_before,
            gravity_after,
        );
        Ok(())
    }
}
