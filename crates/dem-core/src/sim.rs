//! The simulation and its time step.

use dem_cohesion::{CohesionModel, NoCohesion};
use dem_contact::{ContactLaw, NeighbourList};
use dem_geom::{
    OverlapCache,
    glam::{DVec2, DVec3},
};
use dem_integrate::{Dof, GearPc5, Integrator};
use rayon::prelude::*;

use crate::background::PlateContacts;
use crate::bodies::{Bodies, Placement};
use crate::bonds::BondSet;
use crate::clock::Clock;
use crate::contacts::ContactSet;
use crate::damping::Damping;
use crate::energy::{EnergyBook, LedgerInput};
use crate::events::ContactEvents;
use crate::external::{ExternalLoad, load_power};
use crate::guard::{Guard, GuardInput, GuardTrip};
use crate::observer::due;
use crate::particle::{PRESCRIBED_ALL, free_part};
use crate::removal::Removals;
use crate::walls::Walls;
use crate::{DemError, Flow, Observer};

/// A two-dimensional discrete element simulation of convex polygons.
///
/// Generic over the contact law `C`, the cohesion model `B` (default [`NoCohesion`],
/// zero cost) and the integrator `I` (default [`GearPc5`]); the combination is fixed at
/// compile time. Particle data lives in contiguous arrays.
///
/// One [`step`](Self::step): predict (integrator) → walls move → neighbour-list update
/// when some particle moved more than half the skin → contact forces, in parallel, one
/// result per pair → bond forces → background plate → gravity and per-particle sums in a
/// fixed order (the same bits on any number of threads), external loads and numerical
/// damping → correct (integrator) → bond events → energy ledger.
///
/// ```
/// use dem_core::prelude::*;
/// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
/// let sq = ConvexPolygon::rectangle(0.01, 0.01).unwrap();
/// let mut sim = Simulation::builder(law)
///     .particle(Particle::new(sq.clone(), Pose::from_position(DVec2::new(-0.006, 0.0)), 1000.0)
///         .with_velocity(DVec2::new(0.5, 0.0), 0.0))
///     .particle(Particle::new(sq, Pose::from_position(DVec2::new(0.006, 0.0)), 1000.0)
///         .with_velocity(DVec2::new(-0.5, 0.0), 0.0))
///     .integrator(VelocityVerlet)
///     .dt(1e-6)
///     .build()
///     .unwrap();
/// sim.run(10_000, &mut ()).unwrap();
/// // They collided and flew apart: momentum is conserved.
/// assert!(sim.velocity(0).x < 0.0 && sim.velocity(1).x > 0.0);
/// assert!((sim.velocity(0) + sim.velocity(1)).length() < 1e-12);
/// ```
#[derive(Clone, Debug)]
pub struct Simulation<C, B = NoCohesion, I = GearPc5>
where
    C: ContactLaw,
    B: CohesionModel,
    I: Integrator,
{
    pub(crate) law: C,
    pub(crate) cohesion: B,
    pub(crate) integrator: I,
    /// Per-particle constants.
    pub(crate) bodies: Bodies,
    /// Centres and rotated vertices at the current step.
    pub(crate) placement: Placement,
    pub(crate) dofs: Vec<Dof>,
    pub(crate) integrator_state: Vec<I::State>,
    /// Total force and torque on each particle at the last step.
    pub(crate) forces: Vec<DVec3>,
    pub(crate) walls: Walls,
    /// Friction on the background plate (empty arrays when the scene has none).
    pub(crate) plate: PlateContacts,
    /// Gravitational acceleration (m/s² in SI).
    pub(crate) gravity: DVec2,
    /// External forces and torques on particles, in the order they were added.
    pub(crate) loads: Vec<ExternalLoad>,
    /// Numerical damping (no storage when off).
    pub(crate) damping: Damping,
    pub(crate) clock: Clock,
    pub(crate) neighbours: NeighbourList,
    /// Candidate particle pairs: the law's history and the overlap warm start.
    pub(crate) particle_contacts: ContactSet<(C::State, OverlapCache)>,
    /// Candidate particle–wall pairs `[particle, wall]`.
    pub(crate) wall_contacts: ContactSet<C::State>,
    pub(crate) bonds: BondSet<B>,
    /// The contacts that began and ended in the last step.
    pub(crate) contact_events: ContactEvents,
    pub(crate) energy: EnergyBook,
    pub(crate) parallel: bool,
    /// Whether Δt is checked against the stable step (off with `unchecked_dt`).
    pub(crate) check_dt: bool,
    /// The run guard (off with `unguarded`).
    pub(crate) guard: Option<Guard>,
    /// The particles taken out of the run.
    pub(crate) removals: Removals,
}

/// Smallest number of items a rayon task handles (below it, splitting costs more).
const PAR_MIN_LEN: usize = 128;

impl<C: ContactLaw, B: CohesionModel, I: Integrator> Simulation<C, B, I> {
    /// Advances by one time step.
    ///
    /// Errors with [`DemError::Unstable`] when the state becomes non-finite, and with
    /// [`DemError::Guard`] when the [run guard](crate::guard) finds it non-physical.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let mut sim = Simulation::builder(law).particle(p).gravity(DVec2::new(0.0, -10.0))
    ///     .dt(1e-3).build().unwrap();
    /// sim.step().unwrap();
    /// assert_eq!(sim.step_count(), 1);
    /// assert!((sim.velocity(0).y + 1e-2).abs() < 1e-12);
    /// ```
    pub fn step(&mut self) -> Result<(), DemError> {
        let dt = self.clock.dt;
        self.predict(dt);
        self.walls.advance(dt);
        self.refresh_geometry();
        self.update_neighbours()?;
        // The forces stand for the end of the step (the predicted positions).
        self.force_pass(self.clock.time + dt);
        self.correct(dt);
        self.clock.tick();
        self.record_contact_events();
        if let Some(released) = self.bonds.update(self.clock.steps) {
            self.energy.release(released);
            // Broken pairs interact by contact from the next step on.
            self.suppress_bonded_contacts();
        }
        self.book_energy(Some(dt));
        self.check_finite()?;
        self.remove_leaving()?;
        self.check_guard()
    }

    /// Runs `steps` steps, calling `observer` every `observer.interval()` steps, and
    /// returns the number of steps taken: `steps`, or fewer when the observer stopped the
    /// run ([`Flow::Stop`]). A failing step or observer ends the run with its error.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let mut sim = Simulation::builder(law).particle(p).dt(1e-3).build().unwrap();
    /// let mut seen = Vec::new();
    /// sim.run(30, &mut Every::new(10, |s: &Simulation<_, _, _>| seen.push(s.step_count()))).unwrap();
    /// assert_eq!(seen, [10, 20, 30]);
    /// // Stop after step 35.
    /// let taken = sim.run(30, &mut |s: &Simulation<_, _, _>| {
    ///     if s.step_count() == 35 { Flow::Stop } else { Flow::Continue }
    /// }).unwrap();
    /// assert_eq!((taken, sim.step_count()), (5, 35));
    /// ```
    pub fn run<O: Observer<Self>>(
        &mut self,
        steps: u64,
        observer: &mut O,
    ) -> Result<u64, DemError> {
        let interval = observer.interval();
        for taken in 1..=steps {
            self.step()?;
            if due(self.clock.steps, interval) && observer.observe(self)? == Flow::Stop {
                return Ok(taken);
            }
        }
        Ok(steps)
    }

    /// Chunk length of the parallel loops (no splitting when the run is serial).
    pub(crate) fn min_len(&self) -> usize {
        if self.parallel {
            PAR_MIN_LEN
        } else {
            usize::MAX
        }
    }

    /// Forces, integrator state and ledger at t = 0, once the simulation is assembled.
    pub(crate) fn start(&mut self) -> Result<(), DemError> {
        self.refresh_geometry();
        self.update_neighbours()?;
        self.force_pass(self.clock.time);
        self.record_contact_events();
        for i in 0..self.dofs.len() {
            if self.bodies.prescribed[i] != PRESCRIBED_ALL {
                let a = self.acceleration(i);
                self.integrator
                    .initialize(&self.dofs[i], &mut self.integrator_state[i], a);
            }
        }
        self.book_energy(None);
        Ok(())
    }

    /// The integrator's first phase. A prescribed component never receives an
    /// acceleration, so the integrator moves it exactly with its velocity; fully
    /// prescribed particles skip it.
    fn predict(&mut self, dt: f64) {
        let min_len = self.min_len();
        let integ = &self.integrator;
        self.dofs
            .par_iter_mut()
            .zip(self.integrator_state.par_iter_mut())
            .zip(self.bodies.prescribed.par_iter())
            .with_min_len(min_len)
            .for_each(|((dof, st), &mask)| {
                if mask == PRESCRIBED_ALL {
                    dof.q += dof.v * dt;
                } else {
                    integ.predict(dof, st, dt);
                }
            });
    }

    /// The integrator's second phase, with the accelerations of the force pass.
    fn correct(&mut self, dt: f64) {
        let min_len = self.min_len();
        let integ = &self.integrator;
        let forces = &self.forces;
        let b = &self.bodies;
        self.dofs
            .par_iter_mut()
            .zip(self.integrator_state.par_iter_mut())
            .enumerate()
            .with_min_len(min_len)
            .for_each(|(i, (dof, st))| {
                let mask = b.prescribed[i];
                if mask != PRESCRIBED_ALL {
                    let f = forces[i];
                    let a = DVec3::new(f.x / b.mass[i], f.y / b.mass[i], f.z / b.inertia[i]);
                    integ.correct(dof, st, free_part(a, mask), dt);
                }
            });
    }

    /// Updates the centres and rotated vertices from the degrees of freedom.
    pub(crate) fn refresh_geometry(&mut self) {
        let min_len = self.min_len().div_ceil(4).max(1);
        self.placement.refresh(&self.bodies, &self.dofs, min_len);
    }

    /// Rebuilds the candidate lists when needed, carrying the histories.
    /// Removed particles are not in the search: it sees the live ones only.
    pub(crate) fn update_neighbours(&mut self) -> Result<(), DemError> {
        let first = !self.neighbours.is_built();
        let (centres, radii) = (&self.placement.centres, &self.bodies.radius);
        let rebuilt = if self.removals.is_empty() {
            self.neighbours.update(centres, radii)?
        } else {
            let (centres, radii) = self.removals.live_parts(centres, radii);
            self.neighbours.update(centres, radii)?
        };
        if rebuilt || first {
            let (pairs, removals) = (self.neighbours.pairs(), &self.removals);
            self.particle_contacts
                .relist(|out| removals.extend_pairs(pairs, out));
            self.suppress_bonded_contacts();
        }
        // Walls: every particle whose circle plus skin reaches the wall. A particle moves
        // less than skin/2 between particle-list rebuilds and a wall less than skin/2
        // between wall-list rebuilds, so no contact is missed.
        let skin = self.neighbours.skin();
        if rebuilt || first || self.walls.moved_since_listing() > 0.5 * skin {
            let (walls, centres, radii) =
                (&self.walls, &self.placement.centres, &self.bodies.radius);
            let removals = &self.removals;
            self.wall_contacts.relist(|out| {
                walls.list_candidates(centres, radii, skin, out);
                if !removals.is_empty() {
                    out.retain(|&[i, _]| !removals.is_gone(i as usize));
                }
            });
            self.walls.mark_listed();
        }
        Ok(())
    }

    /// Switches the contact of bonded pairs off when the cohesion model carries it.
    pub(crate) fn suppress_bonded_contacts(&mut self) {
        if !self.cohesion.contact_while_bonded() {
            self.particle_contacts.suppress(self.bonds.pairs());
        }
    }

    /// The acceleration of particle `i`'s free components (prescribed ones are zero).
    pub(crate) fn acceleration(&self, i: usize) -> DVec3 {
        let f = self.forces[i];
        let a = DVec3::new(
            f.x / self.bodies.mass[i],
            f.y / self.bodies.mass[i],
            f.z / self.bodies.inertia[i],
        );
        free_part(a, self.bodies.prescribed[i])
    }

    /// Books the state of the step in the energy ledger (with `dt`: the step's powers too).
    pub(crate) fn book_energy(&mut self, dt: Option<f64>) {
        let input = LedgerInput {
            bodies: &self.bodies,
            dofs: &self.dofs,
            gravity: self.gravity,
            forces: &self.forces,
            contacts: [
                self.particle_contacts.results(),
                self.wall_contacts.results(),
            ],
            pairs: [self.particle_contacts.pairs(), self.wall_contacts.pairs()],
            centres: &self.placement.centres,
            plate: &self.plate.results,
            bonds: self.bonds.responses(),
            wall_reactions: &self.walls.reaction,
            wall_velocities: &self.walls.velocity,
            load_power: load_power(
                &self.loads,
                self.clock.time,
                &self.bodies.prescribed,
                &self.dofs,
            ),
            numerical_damping_rate: self.damping.dissipation_rate(&self.dofs),
        };
        self.energy.book(&input, dt);
    }

    /// What the run guard reads after a step.
    fn guard_input(&self) -> GuardInput<'_> {
        GuardInput {
            dt: self.clock.dt,
            ledger: &self.energy.ledger,
            dofs: &self.dofs,
            radius: &self.bodies.radius,
            mass: &self.bodies.mass,
            inertia: &self.bodies.inertia,
            prescribed: &self.bodies.prescribed,
            gone: self.removals.gone(),
            particle_contacts: (
                self.particle_contacts.pairs(),
                self.particle_contacts.results(),
            ),
            wall_contacts: (self.wall_contacts.pairs(), self.wall_contacts.results()),
        }
    }

    /// The run guard's error, if it finds the state non-physical.
    fn check_guard(&mut self) -> Result<(), DemError> {
        let Some(mut guard) = self.guard.take() else {
            return Ok(());
        };
        let found = guard.check(&self.guard_input());
        self.guard = Some(guard);
        self.trip(found)
    }

    /// The guard's overlap check alone, at build.
    pub(crate) fn check_initial_overlaps(&self) -> Result<(), DemError> {
        let found = self
            .guard
            .as_ref()
            .and_then(|g| g.check_overlaps(&self.guard_input()));
        self.trip(found)
    }

    fn trip(&self, found: Option<crate::TripReason>) -> Result<(), DemError> {
        match found {
            None => Ok(()),
            Some(reason) => Err(DemError::Guard(Box::new(GuardTrip {
                step: self.clock.steps,
                time: self.clock.time,
                reason,
            }))),
        }
    }

    /// An error naming the first particle with a non-finite state, if the energies are not
    /// finite.
    fn check_finite(&self) -> Result<(), DemError> {
        let e = &self.energy.ledger;
        if e.kinetic.is_finite() && e.elastic.is_finite() {
            return Ok(());
        }
        let unstable = |particle, quantity| DemError::Unstable {
            step: self.clock.steps,
            time: self.clock.time,
            particle,
            quantity,
        };
        for (i, d) in self.dofs.iter().enumerate() {
            let quantity = if !d.q.is_finite() {
                "position"
            } else if !d.v.is_finite() {
                "velocity"
            } else if !self.forces[i].is_finite() {
                "force"
            } else {
                continue;
            };
            return Err(unstable(i, quantity));
        }
        Err(unstable(0, "energy"))
    }
}
