//! The energy ledger, and how a step is booked in it.

use dem_cohesion::BondResponse;
use dem_contact::PlateForce;
use dem_geom::glam::{DVec2, DVec3};
use dem_integrate::Dof;
use serde::{Deserialize, Serialize};

use crate::bodies::Bodies;
use crate::contacts::PairResult;
use crate::forces::point_velocity;
use crate::particle::free_part;

/// Energies and works since the start, updated every step, so that the balance can be
/// checked:
///
/// `kinetic + elastic + dissipated() + removed − external_work()` stays equal to its initial
/// value when the laws account for everything, up to the integrator's error.
///
/// How each term is booked: the energies (kinetic, elastic, gravity's work) are read off
/// the state after each step. The contact dashpots' power is taken at the end-of-step
/// velocities (the viscous force of the step times the relative normal velocity after the
/// correction) and the drivers' power `−F·v` likewise, and both are integrated with the
/// trapezoid rule: the booked work then agrees with the kinetic energy the integrator
/// takes out to second order in Δt, also at the jump of a contact's onset (booking the
/// law's power at the velocity the force pass saw, half a step behind, erred by about
/// `γ_n·Δt/4` of the kinetic energy per collision). Friction and bond dissipation are
/// increments of the step (slip and damage work over Δt), booked as they come. The
/// external loads' power `F(t)·v` and the numerical damping's `−F_d·v` are taken at the
/// end-of-step velocities too and integrated with the trapezoid rule (see
/// [`ExternalLoad`](crate::ExternalLoad) and [`NumericalDamping`](crate::NumericalDamping)).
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
    /// Energy carried out of the system by removed particles: their kinetic energy and the
    /// elastic energy of their contacts and plate springs when they were removed (see the
    /// [`removal`](crate::removal) module; their bonds' energy is booked as a broken bond's,
    /// in `bond_dissipation`).
    #[serde(default)]
    pub removed: f64,
    /// Work done by the [external loads](crate::ExternalLoad) on the free components
    /// (trapezoid rule over the end-of-step powers).
    pub load_work: f64,
    /// Energy taken out by [numerical damping](crate::NumericalDamping) (trapezoid rule
    /// over the end-of-step powers).
    pub numerical_damping: f64,
}

impl EnergyLedger {
    /// All work done on the system from outside: gravity, drivers, external loads.
    ///
    /// ```
    /// # use dem_core::EnergyLedger;
    /// let e = EnergyLedger { gravity_work: 1.0, driver_work: 2.0, load_work: 4.0, ..Default::default() };
    /// assert_eq!(e.external_work(), 7.0);
    /// ```
    pub fn external_work(&self) -> f64 {
        self.gravity_work + self.driver_work + self.load_work
    }

    /// All energy dissipated: contact damping, friction, bonds, numerical damping.
    ///
    /// ```
    /// # use dem_core::EnergyLedger;
    /// let e = EnergyLedger { friction_dissipation: 1.0, bond_dissipation: 2.0,
    ///                        numerical_damping: 4.0, ..Default::default() };
    /// assert_eq!(e.dissipated(), 7.0);
    /// ```
    pub fn dissipated(&self) -> f64 {
        self.damping_dissipation
            + self.friction_dissipation
            + self.bond_dissipation
            + self.numerical_damping
    }

    /// The total: kinetic + elastic + dissipated + removed − external work.
    ///
    /// ```
    /// # use dem_core::EnergyLedger;
    /// assert_eq!(EnergyLedger::default().balance(), 0.0);
    /// let e = EnergyLedger { kinetic: 1.0, removed: 0.5, ..Default::default() };
    /// assert_eq!(e.balance(), 1.5);
    /// ```
    pub fn balance(&self) -> f64 {
        self.kinetic + self.elastic + self.dissipated() + self.removed - self.external_work()
    }
}

/// The power of a contact's dashpot force at the end-of-step normal velocity `v_n`.
///
/// The law reports the power `P* = −f_v·v*` of the viscous force `f_v` it applied at the
/// velocity `v*` it saw ([`PairResult::normal_velocity`]); the force then acts on the
/// bodies while the integrator carries them to the end of the step. Booked at `v*`, the
/// work lags the motion by a fraction of a step and the ledger's balance drifts by about
/// `γ_n·Δt/4` of the kinetic energy per collision (a first-order error: 8 % of the
/// approach energy for a collision at `γ_n·Δt = 0.14`); booked as `−f_v·v_n` it agrees with
/// the kinetic energy the integrator takes out to second order (for velocity Verlet, whose
/// velocity update is the mean of the step's two forces, the remaining error is a second
/// difference of the velocity). A law that reports a power at `v* = 0` keeps it.
#[inline]
fn dashpot_power_at_end(r: &PairResult, v_n: f64) -> f64 {
    if r.normal_velocity == 0.0 {
        r.damping_power
    } else {
        r.damping_power * (v_n / r.normal_velocity)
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
    /// Their pairs (`[i, j]` particles, `[i, w]` particle and wall).
    pub pairs: [&'a [[u32; 2]]; 2],
    /// The particles' centres at the force pass (the contact points' lever arms).
    pub centres: &'a [DVec2],
    pub plate: &'a [PlateForce],
    pub bonds: &'a [BondResponse],
    pub wall_reactions: &'a [DVec2],
    pub wall_velocities: &'a [DVec2],
    /// The external loads' power on the free components now.
    pub load_power: f64,
    /// The numerical damping's rate of dissipation now (its force of the last pass).
    pub numerical_damping_rate: f64,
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
    /// The dashpots', the drivers', the loads' and the numerical damping's powers after the
    /// last booking: the trapezoid rule integrates these rates over the next step.
    previous_rates: [f64; 4],
}

impl EnergyBook {
    /// An empty ledger whose gravity work is measured from the potential
    /// `gravity_reference` (Σ M g·x at the start, [`gravity_potential`]).
    pub fn starting_at(gravity_reference: f64) -> Self {
        Self {
            ledger: EnergyLedger::default(),
            gravity_reference,
            previous_rates: [0.0; 4],
        }
    }

    /// Books the state after a step: the energies now, and with `dt` the powers of the step
    /// (the dashpots' and the drivers' by the trapezoid rule from the last booking's;
    /// without `dt` nothing is integrated: the state after building or after a constraint
    /// change, whose powers start the next step's trapezoid).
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
        let velocity_at =
            |i: u32, p: DVec2| point_velocity(&s.dofs[i as usize], s.centres[i as usize], p);
        for (kind, (results, pairs)) in s.contacts.iter().zip(s.pairs).enumerate() {
            for (r, &[i, j]) in results.iter().zip(pairs) {
                if !r.active {
                    continue;
                }
                elastic += r.energy;
                friction += r.friction_power;
                if r.damping_power != 0.0 {
                    let other = if kind == 0 {
                        velocity_at(j, r.point)
                    } else {
                        s.wall_velocities[j as usize]
                    };
                    let v_n = (other - velocity_at(i, r.point)).dot(r.normal);
                    damping += dashpot_power_at_end(r, v_n);
                }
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
            let [damping_before, driver_before, load_before, numerical_before] =
                self.previous_rates;
            e.damping_dissipation += 0.5 * dt * (damping_before + damping);
            e.driver_work += 0.5 * dt * (driver_before + driver_power);
            e.load_work += 0.5 * dt * (load_before + s.load_power);
            e.numerical_damping += 0.5 * dt * (numerical_before + s.numerical_damping_rate);
            e.friction_dissipation += friction * dt;
            e.bond_dissipation += bond_dissipation * dt;
        }
        self.previous_rates = [
            damping,
            driver_power,
            s.load_power,
            s.numerical_damping_rate,
        ];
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

    /// Keeps the balance across a removal (booked with [`book`](Self::book) just after it,
    /// the removed particles' bonds released with [`release`](Self::release)): the kinetic
    /// and elastic energy that left (from `kinetic_before`, `elastic_before`, less the
    /// bonds' `released`) is booked as removed; gravity's work so far is kept, the removed
    /// particles' potential leaving its reference (from `gravity_before` to
    /// `gravity_after`).
    pub fn particles_removed(
        &mut self,
        [kinetic_before, elastic_before, released]: [f64; 3],
        gravity_before: f64,
        gravity_after: f64,
    ) {
        let e = &mut self.ledger;
        e.removed += (kinetic_before - e.kinetic) + (elastic_before - released - e.elastic);
        self.gravity_reference += gravity_after - gravity_before;
        e.gravity_work = gravity_after - self.gravity_reference;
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
                e.removed,
                e.load_work,
                e.numerical_damping,
                self.gravity_reference,
            ]
            .into_iter()
            .chain(self.previous_rates),
        )
    }
}
