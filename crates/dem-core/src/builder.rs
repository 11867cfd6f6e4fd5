//! The builder of a simulation.

use dem_cohesion::{CohesionModel, NoCohesion};
use dem_contact::{ContactLaw, Levels, NeighbourList};
use dem_geom::{
    Wall,
    glam::{DVec2, DVec3},
};
use dem_integrate::{Dof, GearPc5, Integrator};

use crate::background::PlateContacts;
use crate::bodies::{Bodies, Placement};
use crate::bonds::BondSet;
use crate::clock::Clock;
use crate::contacts::ContactSet;
use crate::damping::Damping;
use crate::energy::{EnergyBook, gravity_potential};
use crate::particle::free_part;
use crate::scene::{Scene, Settled};
use crate::walls::Walls;
use crate::{
    BackgroundPlate, DemError, ExternalLoad, Motion, NumericalDamping, Particle, RunGuard,
    Simulation, StepEstimate, WallMotion,
};

impl<C: ContactLaw> Simulation<C> {
    /// Starts building a simulation with contact law `law`, no cohesion and the Gear
    /// predictor–corrector.
    ///
    /// ```
    /// use dem_core::prelude::*;
    /// let b = Simulation::builder(Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless));
    /// # let _ = b;
    /// ```
    pub fn builder(law: C) -> SimulationBuilder<C, NoCohesion, GearPc5> {
        SimulationBuilder {
            law,
            cohesion: NoCohesion,
            bonds: Vec::new(),
            integrator: GearPc5::default(),
            scene: Scene::default(),
        }
    }
}

/// Builds a [`Simulation`]; start with [`Simulation::builder`].
///
/// ```
/// use dem_core::prelude::*;
/// let law = Composite::new(TillemansHerrmann::new(1e9, 1e5).unwrap(), ViscousCoulomb::new(0.5, 1e3).unwrap());
/// let square = ConvexPolygon::rectangle(0.01, 0.01).unwrap();
/// let sim = Simulation::builder(law)
///     .particle(Particle::new(square, Pose::from_position(DVec2::new(0.0, 0.006)), 2500.0))
///     .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap())
///     .gravity(DVec2::new(0.0, -9.81))
///     .dt(1e-6)
///     .integrator(VelocityVerlet)
///     .build()
///     .unwrap();
/// assert_eq!(sim.particle_count(), 1);
/// ```
#[derive(Clone, Debug)]
pub struct SimulationBuilder<C, B = NoCohesion, I = GearPc5>
where
    B: CohesionModel,
{
    law: C,
    cohesion: B,
    bonds: Vec<([u32; 2], B::Bond)>,
    integrator: I,
    /// Everything else: particles, walls, loading, gravity, Δt, neighbour search.
    scene: Scene,
}

impl<C: ContactLaw, B: CohesionModel, I: Integrator> SimulationBuilder<C, B, I> {
    /// Adds particles.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// let hex = ConvexPolygon::regular(6, 0.01).unwrap();
    /// let b = Simulation::builder(law).particles((0..3).map(|k| {
    ///     Particle::new(hex.clone(), Pose::from_position(DVec2::new(0.03 * k as f64, 0.0)), 3300.0)
    /// }));
    /// assert_eq!(b.dt(1e-6).build().unwrap().particle_count(), 3);
    /// ```
    pub fn particles(mut self, particles: impl IntoIterator<Item = Particle>) -> Self {
        self.scene.particles.extend(particles);
        self
    }

    /// Adds one particle.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let sim = Simulation::builder(law).particle(p).dt(1e-6).build().unwrap();
    /// assert_eq!(sim.particle_count(), 1);
    /// ```
    pub fn particle(mut self, particle: Particle) -> Self {
        self.scene.particles.push(particle);
        self
    }

    /// Adds a fixed wall.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let sim = Simulation::builder(law).particle(p)
    ///     .wall(Wall::half_plane(DVec2::new(0.0, -0.02), DVec2::Y).unwrap())
    ///     .dt(1e-6).build().unwrap();
    /// assert_eq!(sim.walls().len(), 1);
    /// ```
    pub fn wall(self, wall: Wall) -> Self {
        self.moving_wall(wall, WallMotion::Fixed)
    }

    /// Adds a wall that moves (a loading platen): with a prescribed velocity, or held by a servo
    /// controller at a force or pressure. Walls are numbered in the order they are added.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let mut sim = Simulation::builder(law).particle(p)
    ///     .moving_wall(Wall::half_plane(DVec2::new(0.0, 0.05), -DVec2::Y).unwrap(),
    ///            WallMotion::Velocity(DVec2::new(0.0, -0.01)))
    ///     .dt(1e-5).build().unwrap();
    /// sim.run(10, &mut ()).unwrap();
    /// assert!((sim.wall_displacement(0).y + 1e-6).abs() < 1e-18);
    /// ```
    pub fn moving_wall(mut self, wall: Wall, motion: WallMotion) -> Self {
        self.scene.walls.push(wall);
        self.scene.wall_motion.push(motion);
        self
    }

    /// Sets the motion of a group of particles (indices in the order they were added), e.g.
    /// the loaded top row of a specimen from [`dem_mesh::Specimen::group`]. Applied when the
    /// simulation is built, after all particles are in; a bad index is an error of
    /// [`build`](Self::build).
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// let hex = ConvexPolygon::regular(6, 0.01).unwrap();
    /// let sim = Simulation::builder(law)
    ///     .particles((0..3).map(|k| Particle::new(hex.clone(),
    ///         Pose::from_position(DVec2::new(0.03 * k as f64, 0.0)), 3300.0)))
    ///     .motion(&[0, 2], Motion::Partial { x: None, y: Some(-1e-3), rotation: None })
    ///     .dt(1e-5).build().unwrap();
    /// assert_eq!(sim.velocity(2).y, -1e-3);
    /// assert_eq!(sim.velocity(1).y, 0.0);
    /// ```
    pub fn motion(mut self, particles: &[u32], motion: Motion) -> Self {
        self.scene
            .motion_overrides
            .push((particles.to_vec(), motion));
        self
    }

    /// Adds an external force and torque on a list of particles, constant or following a
    /// [`Programme`](crate::Programme) in time (see [`ExternalLoad`]). Loads are numbered
    /// in the order they are added; a bad particle index or a non-finite force is an error
    /// of [`build`](Self::build) naming the load.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// let sq = ConvexPolygon::rectangle(0.01, 0.01).unwrap(); // 0.1 kg
    /// let mut sim = Simulation::builder(law)
    ///     .particle(Particle::new(sq, Pose::default(), 1000.0))
    ///     .load(ExternalLoad::new(vec![0], DVec2::new(0.0, 0.5), 0.0))
    ///     .integrator(VelocityVerlet)
    ///     .dt(1e-4).build().unwrap();
    /// sim.run(100, &mut ()).unwrap();
    /// assert!((sim.velocity(0).y - 0.05).abs() < 1e-14); // (F/m)·t = 5 m/s² · 0.01 s
    /// ```
    pub fn load(mut self, load: ExternalLoad) -> Self {
        self.scene.loads.push(load);
        self
    }

    /// Chooses the numerical damping of the free particles (default
    /// [`NumericalDamping::None`], at no cost): Cundall's local non-viscous damping or
    /// global viscous damping, for quasi-static runs. An out-of-range parameter is an error
    /// of [`build`](Self::build).
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let b = Simulation::builder(law).particle(p).dt(1e-6);
    /// let sim = b.clone().damping(NumericalDamping::Local { alpha: 0.7 }).build().unwrap();
    /// assert_eq!(sim.damping(), NumericalDamping::Local { alpha: 0.7 });
    /// let err = b.damping(NumericalDamping::Local { alpha: 1.0 }).build().unwrap_err();
    /// assert!(matches!(err, DemError::Invalid(e) if e.name == "alpha"));
    /// ```
    pub fn damping(mut self, damping: NumericalDamping) -> Self {
        self.scene.damping = damping;
        self
    }

    /// Puts the specimen on a background plate with the friction of eq. 10 (default: none,
    /// at no cost).
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(6, 0.01).unwrap(), Pose::default(), 3300.0);
    /// let plate = BackgroundPlate { friction: PlateFriction::new(8.4e8, 0.26).unwrap(),
    ///                               pressure: PlatePressure::Weight { gravity: 9.81 } };
    /// let sim = Simulation::builder(law).particle(p).background_plate(plate).dt(1e-5).build().unwrap();
    /// # let _ = sim;
    /// ```
    pub fn background_plate(mut self, plate: BackgroundPlate) -> Self {
        self.scene.background = Some(plate);
        self
    }

    /// Sets the gravitational acceleration (m/s² in SI; default zero).
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let sim = Simulation::builder(law).particle(p).gravity(DVec2::new(0.0, -9.81))
    ///     .dt(1e-6).build().unwrap();
    /// assert_eq!(sim.gravity(), DVec2::new(0.0, -9.81));
    /// ```
    pub fn gravity(mut self, gravity: DVec2) -> Self {
        self.scene.gravity = gravity;
        self
    }

    /// Sets the time step Δt (s in SI; required, > 0).
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
    /// assert!(Simulation::builder(law).particle(p).build().is_err()); // no dt
    /// ```
    pub fn dt(mut self, dt: f64) -> Self {
        self.scene.dt = Some(dt);
        self
    }

    /// Sets the Verlet skin of the neighbour search (m in SI; default: 10 % of the mean
    /// equal-area diameter). A larger skin rebuilds the list less often but checks more pairs.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let sim = Simulation::builder(law).particle(p).skin(0.002).dt(1e-6).build().unwrap();
    /// assert_eq!(sim.skin(), 0.002);
    /// ```
    pub fn skin(mut self, skin: f64) -> Self {
        self.scene.skin = Some(skin);
        self
    }

    /// Whether the force pass runs in parallel on rayon's thread pool (default `true`). The
    /// results are the same bits either way.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let sim = Simulation::builder(law).particle(p).parallel(false).dt(1e-6).build().unwrap();
    /// # let _ = sim;
    /// ```
    pub fn parallel(mut self, parallel: bool) -> Self {
        self.scene.parallel = parallel;
        self
    }

    /// Replaces the integrator (default [`GearPc5`]).
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let sim: Simulation<_, NoCohesion, VelocityVerlet> =
    ///     Simulation::builder(law).particle(p).integrator(VelocityVerlet).dt(1e-6).build().unwrap();
    /// # let _ = sim;
    /// ```
    pub fn integrator<I2: Integrator>(self, integrator: I2) -> SimulationBuilder<C, B, I2> {
        SimulationBuilder {
            law: self.law,
            cohesion: self.cohesion,
            bonds: self.bonds,
            integrator,
            scene: self.scene,
        }
    }

    /// Sets the cohesion model and its bonds: `(particles [i, j], bond data)`.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let sim = Simulation::builder(law).particle(p)
    ///     .cohesion(NoCohesion, Vec::new()).dt(1e-6).build().unwrap();
    /// assert_eq!(sim.bond_count(), 0);
    /// ```
    pub fn cohesion<B2: CohesionModel>(
        self,
        model: B2,
        bonds: Vec<([u32; 2], B2::Bond)>,
    ) -> SimulationBuilder<C, B2, I> {
        SimulationBuilder {
            law: self.law,
            cohesion: model,
            bonds,
            integrator: self.integrator,
            scene: self.scene,
        }
    }

    /// Chooses how the neighbour search splits the particles into grids by size (default
    /// [`Levels::Single`]): [`Levels::Multi`] for packs whose particle sizes spread over
    /// more than a factor of about 4, where one grid sized for the largest particles would
    /// put many small ones in each cell (see [`dem_contact::neighbour`]).
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// use dem_core::contact::Levels;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let sim = Simulation::builder(law).particle(p)
    ///     .neighbour_levels(Levels::Multi { ratio: 2.0, max_levels: 8 })
    ///     .dt(1e-6).build().unwrap();
    /// assert_eq!(sim.neighbour_levels(), Levels::Multi { ratio: 2.0, max_levels: 8 });
    /// ```
    pub fn neighbour_levels(mut self, levels: Levels) -> Self {
        self.scene.levels = levels;
        self
    }

    /// Builds without checking Δt against the scene's stable step: for an expert who knows
    /// the estimate is pessimistic for this scene (it anticipates contacts that may never
    /// form), or who wants to watch an instability. Also turns the check of
    /// [`Simulation::set_dt`] off.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let b = Simulation::builder(law).particle(p)
    ///     .wall(Wall::half_plane(DVec2::new(0.0, -0.1), DVec2::Y).unwrap())
    ///     .integrator(VelocityVerlet)
    ///     .dt(1.0);
    /// assert!(matches!(b.clone().build(), Err(DemError::TimeStepTooLarge { .. })));
    /// assert!(b.unchecked_dt().build().is_ok());
    /// ```
    pub fn unchecked_dt(mut self) -> Self {
        self.scene.check_dt = false;
        self
    }

    /// Sets the limits of the [run guard](crate::guard), which is on by default with
    /// [`RunGuard::default`]. Its overlap check also runs at build: a scene that starts
    /// with deeper overlaps than the limit is refused, unless the limit allows them.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let guard = RunGuard::default().with_domain(Domain::Unbounded).unwrap();
    /// let sim = Simulation::builder(law).particle(p).guard(guard).dt(1e-6).build().unwrap();
    /// assert_eq!(sim.guard(), Some(guard));
    /// ```
    pub fn guard(mut self, guard: RunGuard) -> Self {
        self.scene.guard = Some(guard);
        self
    }

    /// Turns the [run guard](crate::guard) off: only non-finite states stop a run.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let sim = Simulation::builder(law).particle(p).unguarded().dt(1e-6).build().unwrap();
    /// assert_eq!(sim.guard(), None);
    /// ```
    pub fn unguarded(mut self) -> Self {
        self.scene.guard = None;
        self
    }

    /// The largest stable time step of the scene as built so far, before it is built (see
    /// [`Simulation::stable_dt`]); the time step need not be set yet.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// let square = ConvexPolygon::rectangle(0.01, 0.01).unwrap();
    /// let builder = Simulation::builder(law)
    ///     .particle(Particle::new(square, Pose::default(), 1000.0))
    ///     .wall(Wall::half_plane(DVec2::new(0.0, -0.1), DVec2::Y).unwrap())
    ///     .integrator(VelocityVerlet);
    /// let estimate = builder.stable_dt().unwrap();
    /// // One wall to touch: a face contact of k = E·b² = 1e6 N/m on a 0.1 kg square.
    /// assert!((estimate.dt - 2.0 / (1e6f64 / 0.1).sqrt()).abs() < 1e-3 * estimate.dt);
    /// let sim = builder.dt(0.2 * estimate.dt).build().unwrap();
    /// assert_eq!(sim.stable_dt().dt, estimate.dt);
    /// ```
    pub fn stable_dt(&self) -> Result<StepEstimate, DemError>
    where
        C: Clone,
        B: Clone,
        I: Clone,
    {
        let mut probe = self.clone().unchecked_dt().unguarded();
        if probe.scene.dt.is_none() {
            probe.scene.dt = Some(1e-6);
        }
        Ok(probe.build()?.stable_dt())
    }

    /// Validates everything, computes the forces at t = 0 and returns the simulation.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// let bad = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), -1.0);
    /// let err = Simulation::builder(law).particle(bad).dt(1e-6).build().unwrap_err();
    /// assert_eq!(err.to_string(), "particle 0: `density` = -1 is invalid: must be positive and finite");
    /// ```
    pub fn build(mut self) -> Result<Simulation<C, B, I>, DemError> {
        let settled = self.scene.validate()?;
        self.law.validate()?;
        let bonds = checked_bonds(self.bonds, self.scene.particles.len())?;
        assemble(
            self.law,
            self.cohesion,
            bonds,
            self.integrator,
            self.scene,
            settled,
        )
    }
}

/// Checks the bonds against a scene of `n` particles and sorts them by pair, so that they
/// can be matched with the sorted candidate pairs.
pub(crate) fn checked_bonds<T>(
    mut bonds: Vec<([u32; 2], T)>,
    n: usize,
) -> Result<Vec<([u32; 2], T)>, DemError> {
    for (index, (ij, _)) in bonds.iter().enumerate() {
        let [i, j] = *ij;
        let reason = if i as usize >= n || j as usize >= n {
            Some("no such particle")
        } else if i >= j {
            Some("a bond is given as [i, j] with i < j")
        } else {
            None
        };
        if let Some(reason) = reason {
            return Err(DemError::InvalidBond {
                index,
                i,
                j,
                reason,
            });
        }
    }
    bonds.sort_by_key(|(ij, _)| *ij);
    if let Some(w) = bonds.windows(2).position(|w| w[0].0 == w[1].0) {
        let [i, j] = bonds[w].0;
        return Err(DemError::InvalidBond {
            index: w + 1,
            i,
            j,
            reason: "the pair is bonded twice",
        });
    }
    Ok(bonds)
}

/// Puts a checked scene together and computes its state at t = 0.
fn assemble<C: ContactLaw, B: CohesionModel, I: Integrator>(
    law: C,
    cohesion: B,
    bonds: Vec<([u32; 2], B::Bond)>,
    integrator: I,
    scene: Scene,
    settled: Settled,
) -> Result<Simulation<C, B, I>, DemError> {
    let particles = &scene.particles;
    let n = particles.len();
    let bodies = Bodies::new(particles);
    let dofs: Vec<Dof> = particles
        .iter()
        .map(|p| {
            // Free components start with the given velocity, prescribed ones with theirs.
            let (mask, prescribed) = p.motion.constraint();
            let given = p.velocity.extend(p.angular_velocity);
            Dof {
                q: DVec3::new(p.pose.position.x, p.pose.position.y, p.pose.angle),
                v: free_part(given, mask) + prescribed,
            }
        })
        .collect();
    let energy = EnergyBook::starting_at(gravity_potential(&bodies, &dofs, scene.gravity));
    let mut sim = Simulation {
        placement: Placement::new(&bodies),
        plate: PlateContacts::new(scene.background, particles),
        law,
        cohesion,
        integrator,
        bodies,
        dofs,
        integrator_state: vec![I::State::default(); n],
        forces: vec![DVec3::ZERO; n],
        walls: Walls::new(scene.walls, scene.wall_motion),
        gravity: scene.gravity,
        damping: Damping::new(scene.damping, n),
        loads: scene.loads,
        clock: Clock::new(settled.dt),
        neighbours: NeighbourList::with_levels(settled.skin, scene.levels)?,
        particle_contacts: ContactSet::default(),
        wall_contacts: ContactSet::default(),
        bonds: BondSet::new(bonds),
        contact_events: Default::default(),
        energy,
        parallel: scene.parallel,
        check_dt: scene.check_dt,
        guard: None,
        removals: Default::default(),
    };
    sim.check_dt(settled.dt)?;
    sim.start()?;
    sim.set_guard(scene.guard);
    sim.check_initial_overlaps()?;
    Ok(sim)
}
