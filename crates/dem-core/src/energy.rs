//! The energy ledger, and how a step is booked in it.

use dem_cohesion::BondResponse;
use dem_contact::PlateForce;
use dem_geom::glam::{DVec2, DVec3};
use dem_integrate::Dof;
use serde::{Deserialize, Serialize};

use crate::bodies::Bodies;
use crate::contacts::PairResult;
use crate::particle::free_part;

/// Energies and works since the start, updated every step, so that the balance can be
/// checked:
///
/// `kinetic + elastic + dissipated() − external_work()` stays equal to its initial value
/// when the laws account for everything (exactly for conservative laws up to the
/// integrator's error; dissipation and driver work are integrated with the rectangle rule,
/// so they carry an O(Δt) error).
///
/// A law without a potential (Tillemans–Herrmann) reports no stored energy: its balance
/// drifts by design.
///
/// ```
/// use dem_core::EnergyLedger;
/// let e = EnergyLedger { kinetic: 1.0, elastic: 0.5, damping_dissipation: 0.25,
///                        gravity_work: 0.75, ..Default::default() };
/// assert_eq!(e.balance(), 1.0);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EnergyLedger {
    /// Kinetic energy of the free particles, ½Mv² + ½Θω².
    pub kinetic: f64,
    /// Elastic energy stored in contacts and bonds.
    pub elastic: f64,
    /// Work done by gravity on the free particles since t = 0 (exact: Σ M g·Δx).
    pub gravity_work: f64,
    /// Work done on the rest of the system by particles with prescribed motion.
    pub driver_work: f64,
    /// Energy dissipated by viscous contact damping.
    pub damping_dissipation: f64,
    /// Energy dissipated by friction.
    pub friction_dissipation: f64,
    /// Energy dissipated by damage and plasticity of bonds.
    pub bond_dissipation: f64,
}

impl EnergyLedger {
    /// All work done on the system from outside: gravity and drivers.
    ///
    /// ```
    /// # use dem_core::EnergyLedger;
    /// let e = EnergyLedger { gravity_work: 1.0, driver_work: 2.0, ..Default::default() };
    /// assert_eq!(e.external_work(), 3.0);
    /// ```
    pub fn external_work(&self) -> f64 {
        self.gravity_work + self.driver_work
    }

    /// All energy dissipated: damping, friction, bonds.
    ///
    /// ```
    /// # use dem_core::EnergyLedger;
    /// let e = EnergyLedger { friction_dissipation: 1.0, bond_dissipation: 2.0, ..Default::default() };
    /// assert_eq!(e.dissipated(), 3.0);
    /// ```
    pub fn dissipated(&self) -> f64 {
        self.damping_dissipation + self.friction_dissipation + self.bond_dissipation
    }

    /// The total: kinetic + elastic + dissipated − external work.
    ///
    /// ```
    /// # use dem_core::EnergyLedger;
    /// assert_eq!(EnergyLedger::default().balance(), 0.0);
    /// ```
    pub fn balance(&self) -> f64 {
        self.kinetic + self.elastic + self.dissipated() - self.external_work()
    }
}

/// What the ledger reads after a step.
pub(crate) struct LedgerInput<'a> {
    pub bodies: &'a Bodies,
    pub dofs: &'a [Dof],
    pub gravity: DVec2,
    /// Total force and torque on each particle, gravity included.
    pub forces: &'a [DVec3],
    /// The particle–particle and the particle–wall results.
    pub contacts: [&'a [PairResult]; 2],
    pub plate: &'a [PlateForce],
    pub bonds: &'a [BondResponse],
    pub wall_reactions: &'a [DVec2],
    pub wall_velocities: &'a [DVec2],
}

impl LedgerInput<'_> {
    /// Σ M g·x over the free translational components.
    fn gravity_potential(&self) -> f64 {
        gravity_potential(self.bodies, self.dofs, self.gravity)
    }
}

/// Σ M g·x over the free translational components of `dofs`.
pub(crate) fn gravity_potential(bodies: &Bodies, dofs: &[Dof], gravity: DVec2) -> f64 {
    dofs.iter()
        .zip(&bodies.mass)
        .zip(&bodies.prescribed)
        .map(|((d, m), &mask)| {
            let g = free_part(gravity.extend(0.0), mask);
            m * (g.x * d.q.x + g.y * d.q.y)
        })
        .sum()
}

/// The ledger and the reference of the gravity potential it measures gravity's work from.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
pub(crate) struct EnergyBook {
    pub ledger: EnergyLedger,
    /// Σ M g·x at the start, moved when a constraint change moves it.
    gravity_reference: f64,
}

impl EnergyBook {
    /// An empty ledger whose gravity work is measured from the potential
    /// `gravity_reference` (Σ M g·x at the start, [`gravity_potential`]).
    pub fn starting_at(gravity_reference: f64) -> Self {
        Self {
            ledger: EnergyLedger::default(),
            gravity_reference,
        }
    }

    /// Books the state after a step: the energies now, and with `dt` the powers of the step
    /// integrated with the rectangle rule (without, nothing is integrated: the state after
    /// building or after a constraint change).
    pub fn book(&mut self, s: &LedgerInput<'_>, dt: Option<f64>) {
        let b = s.bodies;
        let mut kinetic = 0.0;
        for ((d, m), (th, &mask)) in s
            .dofs
            .iter()
            .zip(&b.mass)
            .zip(b.inertia.iter().zip(&b.prescribed))
        {
            let v = free_part(d.v, mask);
            kinetic += 0.5 * (m * (v.x * v.x + v.y * v.y) + th * v.z * v.z);
        }
        let (mut elastic, mut damping, mut friction) = (0.0, 0.0, 0.0);
        for r in s.contacts[0].iter().chain(s.contacts[1]) {
            if r.active {
                elastic += r.energy;
                damping += r.damping_power;
                friction += r.friction_power;
            }
        }
        for r in s.plate {
            elastic += r.energy;
            friction += r.friction_power;
        }
        let mut bond_dissipation = 0.0;
        for r in s.bonds {
            elastic += r.energy;
            bond_dissipation += r.dissipation_power;
        }
        // Work of the drivers: prescribed components receive the power −F·v of the
        // contact forces on them (gravity excluded: it is not part of the interaction),
        // moving walls −R·v of their reaction.
        let mut driver_power = 0.0;
        for (i, &mask) in b.prescribed.iter().enumerate() {
            if mask != 0 {
                let g = s.gravity * b.mass[i];
                let f = s.forces[i] - g.extend(0.0);
                let v = s.dofs[i].v - free_part(s.dofs[i].v, mask);
                driver_power -= f.dot(v);
            }
        }
        for (r, v) in s.wall_reactions.iter().zip(s.wall_velocities) {
            driver_power -= r.dot(*v);
        }
        let gravity_work = s.gravity_potential() - self.gravity_reference;
        let e = &mut self.ledger;
        e.kinetic = kinetic;
        e.elastic = elastic;
        if let Some(dt) = dt {
            e.damping_dissipation += damping * dt;
            e.friction_dissipation += friction * dt;
            e.bond_dissipation += bond_dissipation * dt;
            e.driver_work += driver_power * dt;
        }
        e.gravity_work = gravity_work;
    }

    /// Keeps the balance across a change of constraints (booked with [`book`](Self::book)
    /// just after the change): what the change did to the free components' kinetic energy
    /// (`kinetic_before`) and to the gravity potential (from `gravity_before` to
    /// `gravity_after`) is the drivers' doing.
    pub fn constraints_changed(
        &mut self,
        kinetic_before: f64,
        gravity_before: f64,
        gravity_after: f64,
    ) {
        let e = &mut self.ledger;
        e.driver_work += e.kinetic - kinetic_before;
        self.gravity_reference += gravity_after - gravity_before;
        e.gravity_work = gravity_after - self.gravity_reference;
    }

    /// Books energy released at once (the energy a bond still held when it broke).
    pub fn release(&mut self, energy: f64) {
        self.ledger.bond_dissipation += energy;
    }
}

impl EnergyBook {
    /// Checks a loaded ledger: every term and the gravity reference finite.
    pub(crate) fn check_loaded(&self) -> Result<(), dem_geom::InvalidValue> {
        let e = &self.ledger;
        crate::checkpoint::finite(
            "energy ledger",
            [
                e.kinetic,
                e.elastic,
                e.gravity_work,
                e.driver_work,
                e.damping_dissipation,
                e.friction_dissipation,
                e.bond_dissipation,
                self.gravity_reference,
            ],
        )
    }
}
