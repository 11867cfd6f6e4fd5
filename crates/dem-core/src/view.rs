//! Read-only access to a simulation: what observers, output and post-processing use.

use dem_cohesion::{BondStatus, CohesionModel};
use dem_contact::{ContactLaw, ContactPair};
use dem_geom::{
    ConvexPolygon,
    glam::{DVec2, DVec3},
};
use dem_integrate::Integrator;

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
    /// The active contacts of the last step.
    fn contacts(&self) -> Vec<ContactInfo>;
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
    /// Force on the second body (the first gets the opposite).
    pub force: DVec2,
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
    fn contacts(&self) -> Vec<ContactInfo> {
        let pp = self
            .particle_contacts
            .active()
            .map(|([i, j], r)| ContactInfo {
                pair: ContactPair::Particles(i, j),
                point: r.point,
                normal: r.normal,
                overlap_area: r.area,
                force: r.force_on_j,
            });
        let pw = self.wall_contacts.active().map(|([i, w], r)| ContactInfo {
            pair: ContactPair::Wall {
                particle: i,
                wall: w,
            },
            point: r.point,
            normal: r.normal,
            overlap_area: r.area,
            force: r.force_on_j,
        });
        pp.chain(pw).collect()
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
