//! Reading a simulation: poses, walls, laws, counts of contacts and bonds.

use dem_cohesion::CohesionModel;
use dem_contact::{ContactLaw, Levels};
use dem_geom::{Pose, Wall, glam::DVec2};
use dem_integrate::{Dof, Integrator};

use crate::Simulation;

impl<C: ContactLaw, B: CohesionModel, I: Integrator> Simulation<C, B, I> {
    /// The pose of particle `i`.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::new(DVec2::X, 0.5), 1.0);
    /// let sim = Simulation::builder(law).particle(p).dt(1e-3).build().unwrap();
    /// assert_eq!(sim.pose(0), Pose::new(DVec2::X, 0.5));
    /// ```
    pub fn pose(&self, i: usize) -> Pose {
        let q = self.dofs[i].q;
        Pose::new(DVec2::new(q.x, q.y), q.z)
    }

    /// The degrees of freedom of all particles (positions, angles and their rates).
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1.0);
    /// let sim = Simulation::builder(law).particle(p).dt(1e-3).build().unwrap();
    /// assert_eq!(sim.dofs().len(), 1);
    /// ```
    pub fn dofs(&self) -> &[Dof] {
        &self.dofs
    }

    /// The walls.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1.0);
    /// let sim = Simulation::builder(law).particle(p).dt(1e-3).build().unwrap();
    /// assert!(sim.walls().is_empty());
    /// ```
    pub fn walls(&self) -> &[Wall] {
        &self.walls.current
    }

    /// How far wall `w` has moved since the start.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1.0);
    /// let sim = Simulation::builder(law).particle(p)
    ///     .wall(Wall::half_plane(DVec2::new(0.0, -1.0), DVec2::Y).unwrap())
    ///     .dt(1e-6).build().unwrap();
    /// assert_eq!(sim.wall_displacement(0), DVec2::ZERO);
    /// ```
    pub fn wall_displacement(&self, w: usize) -> DVec2 {
        self.walls.displacement[w]
    }

    /// Velocity of wall `w` during the last step.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1.0);
    /// let mut sim = Simulation::builder(law).particle(p)
    ///     .moving_wall(Wall::half_plane(DVec2::new(0.0, -1.0), DVec2::Y).unwrap(),
    ///            WallMotion::Velocity(DVec2::Y))
    ///     .dt(1e-6).build().unwrap();
    /// sim.step().unwrap();
    /// assert_eq!(sim.wall_velocity(0), DVec2::Y);
    /// ```
    pub fn wall_velocity(&self, w: usize) -> DVec2 {
        self.walls.velocity[w]
    }

    /// The force the particles exerted on wall `w` at the last step (the wall's reaction
    /// on the specimen is its opposite).
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// let law = Composite::new(FengOwen::new(1e12, 1e4).unwrap(), Frictionless);
    /// let p = Particle::new(ConvexPolygon::rectangle(0.01, 0.01).unwrap(),
    ///                       Pose::from_position(DVec2::new(0.0, 0.005)), 1000.0);
    /// let mut sim = Simulation::builder(law).particle(p)
    ///     .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap())
    ///     .gravity(DVec2::new(0.0, -9.81)).dt(1e-6).build().unwrap();
    /// sim.run(20_000, &mut ()).unwrap();
    /// // At rest: the floor carries the weight, 0.1 kg × 9.81 m/s².
    /// assert!((sim.wall_force(0).y + 0.981).abs() < 1e-3);
    /// ```
    pub fn wall_force(&self, w: usize) -> DVec2 {
        self.walls.reaction[w]
    }

    /// Distance between walls `a` and `b`, measured along `a`'s normal (e.g. the current
    /// height of a specimen between its platens).
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1.0);
    /// let sim = Simulation::builder(law).particle(p)
    ///     .wall(Wall::half_plane(DVec2::new(0.0, -0.5), DVec2::Y).unwrap())
    ///     .wall(Wall::half_plane(DVec2::new(0.0, 0.5), -DVec2::Y).unwrap())
    ///     .dt(1e-6).build().unwrap();
    /// assert_eq!(sim.wall_separation(0, 1), 1.0);
    /// ```
    pub fn wall_separation(&self, a: usize, b: usize) -> f64 {
        self.walls.separation(a, b)
    }

    /// The nominal stress on wall `w`: the particles' push on it, `−R·n`, over the length
    /// between walls `over` times the out-of-plane `thickness` (the quantity a
    /// [`ServoTarget::Pressure`](crate::ServoTarget::Pressure) holds).
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// let law = Composite::new(FengOwen::new(1e12, 1e4).unwrap(), Frictionless);
    /// let p = Particle::new(ConvexPolygon::rectangle(0.01, 0.01).unwrap(),
    ///                       Pose::from_position(DVec2::new(0.0, 0.005)), 1000.0);
    /// let mut sim = Simulation::builder(law).particle(p)
    ///     .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap())
    ///     .wall(Wall::half_plane(DVec2::new(-0.005, 0.0), DVec2::X).unwrap())
    ///     .wall(Wall::half_plane(DVec2::new(0.005, 0.0), -DVec2::X).unwrap())
    ///     .gravity(DVec2::new(0.0, -9.81)).dt(1e-6).build().unwrap();
    /// sim.run(20_000, &mut ()).unwrap();
    /// // The weight (0.981 N) spread over the 1 cm between the side walls, unit thickness.
    /// assert!((sim.wall_pressure(0, [1, 2], 1.0) - 98.1).abs() < 0.1);
    /// ```
    pub fn wall_pressure(&self, w: usize, over: [usize; 2], thickness: f64) -> f64 {
        let push = -self.walls.reaction[w].dot(self.walls.current[w].normal());
        push / (self.walls.separation(over[0], over[1]) * thickness)
    }

    /// The gravitational acceleration.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1.0);
    /// let sim = Simulation::builder(law).particle(p).dt(1e-3).build().unwrap();
    /// assert_eq!(sim.gravity(), DVec2::ZERO);
    /// ```
    pub fn gravity(&self) -> DVec2 {
        self.gravity
    }

    /// The Verlet skin of the neighbour search.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1.0);
    /// let sim = Simulation::builder(law).particle(p).dt(1e-3).build().unwrap();
    /// assert!(sim.skin() > 0.0);
    /// ```
    pub fn skin(&self) -> f64 {
        self.neighbours.skin()
    }

    /// The contact law.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1.0);
    /// let sim = Simulation::builder(law).particle(p).dt(1e-3).build().unwrap();
    /// assert_eq!(sim.contact_law().normal.stiffness(), 1e10);
    /// ```
    pub fn contact_law(&self) -> &C {
        &self.law
    }

    /// Number of candidate pairs in the neighbour list (touching or not).
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1.0);
    /// let sim = Simulation::builder(law).particle(p).dt(1e-3).build().unwrap();
    /// assert_eq!(sim.candidate_pair_count(), 0);
    /// ```
    pub fn candidate_pair_count(&self) -> usize {
        self.particle_contacts.pairs().len()
    }

    /// Number of active particle–particle and particle–wall contacts at the last step.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1.0);
    /// let sim = Simulation::builder(law).particle(p).dt(1e-3).build().unwrap();
    /// assert_eq!(sim.contact_count(), 0);
    /// ```
    pub fn contact_count(&self) -> usize {
        self.particle_contacts.active().count() + self.wall_contacts.active().count()
    }

    /// Number of intact bonds.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1.0);
    /// let sim = Simulation::builder(law).particle(p).dt(1e-3).build().unwrap();
    /// assert_eq!(sim.bond_count(), 0);
    /// ```
    pub fn bond_count(&self) -> usize {
        self.bonds.len()
    }

    /// The intact bonds with the cohesion model's own data for each (its
    /// [`CohesionModel::Bond`]: rest geometry, parameters, damage history), sorted by
    /// pair, for output such as a map of the damage `d` of every beam or the softening κ
    /// of every interface. Read-only: the history is the model's to change.
    ///
    /// ```
    /// use dem_core::prelude::*;
    /// use dem_core::bonds_from_adjacency;
    /// use dem_core::cohesion::{DamageBeam, DamageBeamParameters};
    /// use dem_core::mesh::glued_nut_specimen;
    ///
    /// let specimen = glued_nut_specimen().unwrap();
    /// let model = DamageBeam::new(DamageBeamParameters::glued_nuts());
    /// let bonds = bonds_from_adjacency(&model, &specimen, 1.0).unwrap();
    /// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// let sim = Simulation::builder(law)
    ///     .particles(specimen.cells().iter().map(|c| Particle::new(c.polygon.clone(), c.pose(), 3300.0)))
    ///     .cohesion(model, bonds)
    ///     .integrator(VelocityVerlet)
    ///     .dt(1e-6)
    ///     .build()
    ///     .unwrap();
    /// assert_eq!(sim.bond_states().count(), specimen.adjacency().len());
    /// assert!(sim.bond_states().all(|(_, beam)| beam.damage() == 0.0));
    /// ```
    pub fn bond_states(&self) -> impl ExactSizeIterator<Item = ([u32; 2], &B::Bond)> + '_ {
        self.bonds.pairs().iter().copied().zip(self.bonds.data())
    }

    /// Number of bonds broken since the start.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1.0);
    /// let sim = Simulation::builder(law).particle(p).dt(1e-3).build().unwrap();
    /// assert_eq!(sim.broken_bond_count(), 0);
    /// ```
    pub fn broken_bond_count(&self) -> u64 {
        self.bonds.broken()
    }

    /// How many times the neighbour list was rebuilt.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1.0);
    /// let sim = Simulation::builder(law).particle(p).dt(1e-3).build().unwrap();
    /// assert_eq!(sim.neighbour_rebuilds(), 1);
    /// ```
    pub fn neighbour_rebuilds(&self) -> u64 {
        self.neighbours.rebuild_count()
    }

    /// How the neighbour search splits the particles into grids by size.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// use dem_core::contact::Levels;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1.0);
    /// let sim = Simulation::builder(law).particle(p).dt(1e-3).build().unwrap();
    /// assert_eq!(sim.neighbour_levels(), Levels::Single);
    /// ```
    pub fn neighbour_levels(&self) -> Levels {
        self.neighbours.levels()
    }
}
