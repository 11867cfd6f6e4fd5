//! Read-only access to a simulation: what observers, output and post-processing use.

use dem_cohesion::{BondStatus, CohesionModel};
use dem_contact::{ContactLaw, ContactPair};
use dem_geom::{
    ConvexPolygon,
    glam::{DVec2, DVec3},
};
use dem_integrate::Integrator;

use crate::contacts::PairResult;
use crate::{EnergyLedger, Simulation};

/// Read-only access to the state of a simulation, whatever its laws: what observers,
/// output writers and post-processing need.
pub trait SimulationView {
    /// Simulated time.
    fn time(&self) -> f64;
    /// Steps taken.
    fn step_count(&self) -> u64;
    /// The time step.
    fn dt(&self) -> f64;
    /// Number of particles.
    fn particle_count(&self) -> usize;
    /// Position of particle `i`'s centroid.
    fn position(&self, i: usize) -> DVec2;
    /// Rotation angle of particle `i`.
    fn angle(&self, i: usize) -> f64;
    /// Velocity of particle `i`'s centroid.
    fn velocity(&self, i: usize) -> DVec2;
    /// Angular velocity of particle `i`.
    fn angular_velocity(&self, i: usize) -> f64;
    /// The shape of particle `i` (about its centroid).
    fn shape(&self, i: usize) -> &ConvexPolygon;
    /// Mass of particle `i`.
    fn mass(&self, i: usize) -> f64;
    /// Moment of inertia of particle `i` about its centroid.
    fn inertia(&self, i: usize) -> f64;
    /// Out-of-plane thickness of particle `i`.
    fn thickness(&self, i: usize) -> f64;
    /// Total force and torque (x, y, torque) on particle `i` at the last step, external
    /// loads included.
    fn force(&self, i: usize) -> DVec3;
    /// The energy ledger.
    fn energy(&self) -> &EnergyLedger;
    /// The active contacts of the last step: particle pairs in pair order, then
    /// particle–wall pairs (a copy of [`active_contacts`](Self::active_contacts)).
    fn contacts(&self) -> Vec<ContactInfo> {
        self.active_contacts().collect()
    }
    /// The active contacts of the last step, in the order of
    /// [`contacts`](Self::contacts), without allocating: what an observer that writes
    /// every contact every step should read.
    ///
    /// ```
    /// use dem_core::prelude::*;
    /// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), CoulombSpring::new(1e6, 0.3).unwrap());
    /// let sq = ConvexPolygon::rectangle(0.01, 0.01).unwrap();
    /// let sim = Simulation::builder(law)
    ///     .particle(Particle::new(sq, Pose::from_position(DVec2::new(0.0, 0.0049)), 1000.0))
    ///     .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap())
    ///     .dt(1e-6).build().unwrap();
    /// let c = sim.active_contacts().next().unwrap();
    /// // 0.1 mm deep on the floor: A₀ = 1e-6 m², b₀ = 0.01 m, Feng–Owen f_n = E·A₀·b₀ = 100 N.
    /// assert!((c.overlap_area - 1e-6).abs() < 1e-15);
    /// assert!((c.normal_force - 100.0).abs() < 1e-9);
    /// assert!(c.tangential_force.abs() < 1e-12); // frictionless, to round-off
    /// assert!((c.normal + DVec2::Y).length() < 1e-12); // from the particle into the wall
    /// ```
    fn active_contacts(&self) -> impl Iterator<Item = ContactInfo> + '_;
    /// Which contacts began and which ended during the last step (at build: the contacts
    /// of the initial state, as started at step 0): particle pairs in pair order, then
    /// particle–wall pairs. A contact begins at the first step whose force pass finds an
    /// overlap and ends at the first that finds none (or whose contact a bond carries).
    ///
    /// ```
    /// use dem_core::prelude::*;
    /// use dem_core::{ContactChange, contact::ContactPair};
    /// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// let sq = ConvexPolygon::rectangle(0.01, 0.01).unwrap();
    /// // A square 10.5 µm above the floor, falling at 1 m/s: it touches in step 11.
    /// let mut sim = Simulation::builder(law)
    ///     .particle(Particle::new(sq, Pose::from_position(DVec2::new(0.0, 0.0050105)), 1000.0)
    ///         .with_velocity(DVec2::new(0.0, -1.0), 0.0))
    ///     .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap())
    ///     .integrator(VelocityVerlet).dt(1e-6).build().unwrap();
    /// let mut started = Vec::new();
    /// sim.run(20, &mut |s: &Simulation<_, _, _>| started.extend_from_slice(s.contact_events())).unwrap();
    /// assert_eq!(started.len(), 1);
    /// assert_eq!(started[0].pair, ContactPair::Wall { particle: 0, wall: 0 });
    /// assert_eq!((started[0].step, started[0].change), (11, ContactChange::Started));
    /// ```
    fn contact_events(&self) -> &[ContactEvent];
    /// The intact bonds after the last step.
    fn bonds(&self) -> Vec<BondInfo>;
    /// What happened to bonds during the last step (damage started, broken).
    fn bond_events(&self) -> &[BondEvent];
}

/// A change of a bond's status during a step: damage started or the bond broke.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct BondEvent {
    /// The step at whose end the change was seen.
    pub step: u64,
    /// The bonded particles.
    pub pair: [u32; 2],
    /// The new status.
    pub status: BondStatus,
}

/// How a contact changed during a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum ContactChange {
    /// The bodies overlap at this step and did not at the step before.
    Started,
    /// The bodies overlapped at the step before and do not at this one (or a bond now
    /// carries their contact).
    Ended,
}

/// A contact that began or ended during a step, read with
/// [`SimulationView::contact_events`].
///
/// ```
/// use dem_core::{ContactChange, ContactEvent, contact::ContactPair};
/// let e = ContactEvent { step: 3, pair: ContactPair::Particles(0, 1), change: ContactChange::Started };
/// assert_eq!(e.change, ContactChange::Started);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct ContactEvent {
    /// The step at whose force pass the change was seen.
    pub step: u64,
    /// The bodies.
    pub pair: ContactPair,
    /// Whether the contact began or ended.
    pub change: ContactChange,
}

/// One intact bond, for output.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BondInfo {
    /// The bonded particles.
    pub pair: [u32; 2],
    /// The bond's force on the second particle (the first gets the opposite).
    pub force: DVec2,
    /// The torques on the two particles about their centres.
    pub torque: [f64; 2],
    /// Stored elastic energy.
    pub energy: f64,
    /// Its status after the last step.
    pub status: BondStatus,
}

/// One active contact, for output.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactInfo {
    /// The bodies in contact.
    pub pair: ContactPair,
    /// Contact point (world).
    pub point: DVec2,
    /// Unit normal from the first body to the second.
    pub normal: DVec2,
    /// Overlap area A₀.
    pub overlap_area: f64,
    /// Force on the second body (the first gets the opposite), N in SI:
    /// `normal_force·normal + tangential_force·normal.perp()`.
    pub force: DVec2,
    /// Its normal part `force·n` (N in SI), the contact law's normal force ≥ 0 (eqs. 5, 7)
    /// to round-off.
    pub normal_force: f64,
    /// Its tangential part `force·t` along **t** = **n** turned by +90° (N in SI), the law's
    /// tangential force (eqs. 8, 9) to round-off.
    pub tangential_force: f64,
}

impl ContactInfo {
    /// The contact of `pair` from a pair's result.
    fn new(pair: ContactPair, r: &PairResult) -> Self {
        Self {
            pair,
            point: r.point,
            normal: r.normal,
            overlap_area: r.area,
            force: r.force_on_j,
            normal_force: r.force_on_j.dot(r.normal),
            tangential_force: r.force_on_j.dot(r.normal.perp()),
        }
    }
}

impl<C: ContactLaw, B: CohesionModel, I: Integrator> SimulationView for Simulation<C, B, I> {
    fn time(&self) -> f64 {
        self.clock.time
    }
    fn step_count(&self) -> u64 {
        self.clock.steps
    }
    fn dt(&self) -> f64 {
        self.clock.dt
    }
    fn particle_count(&self) -> usize {
        self.dofs.len()
    }
    fn position(&self, i: usize) -> DVec2 {
        // From the degrees of freedom: the corrector of a predictor–corrector moves the
        // positions after the force pass has used the predicted ones.
        self.dofs[i].q.truncate()
    }
    fn angle(&self, i: usize) -> f64 {
        self.dofs[i].q.z
    }
    fn velocity(&self, i: usize) -> DVec2 {
        self.dofs[i].v.truncate()
    }
    fn angular_velocity(&self, i: usize) -> f64 {
        self.dofs[i].v.z
    }
    fn shape(&self, i: usize) -> &ConvexPolygon {
        &self.bodies.shapes[i]
    }
    fn mass(&self, i: usize) -> f64 {
        self.bodies.mass[i]
    }
    fn inertia(&self, i: usize) -> f64 {
        self.bodies.inertia[i]
    }
    fn thickness(&self, i: usize) -> f64 {
        self.bodies.thickness[i]
    }
    fn force(&self, i: usize) -> DVec3 {
        self.forces[i]
    }
    fn energy(&self) -> &EnergyLedger {
        &self.energy.ledger
    }
    fn active_contacts(&self) -> impl Iterator<Item = ContactInfo> + '_ {
        let pp = self
            .particle_contacts
            .active()
            .map(|([i, j], r)| ContactInfo::new(ContactPair::Particles(i, j), r));
        let pw = self.wall_contacts.active().map(|([i, w], r)| {
            let pair = ContactPair::Wall {
                particle: i,
                wall: w,
            };
            ContactInfo::new(pair, r)
        });
        pp.chain(pw)
    }
    fn contact_events(&self) -> &[ContactEvent] {
        self.contact_events.events()
    }

    fn bonds(&self) -> Vec<BondInfo> {
        self.bonds
            .pairs()
            .iter()
            .zip(self.bonds.responses())
            .zip(self.bonds.status())
            .map(|((&pair, r), &status)| BondInfo {
                pair,
                force: r.force_on_j,
                torque: r.torque,
                energy: r.energy,
                status,
            })
            .collect()
    }
    fn bond_events(&self) -> &[BondEvent] {
        self.bonds.events()
    }
}
