//! Particles taken out of a run: those that leave the domain (when the
//! [run guard](crate::guard) is told to remove them) and those the user removes.
//!
//! ## Overview
//! A removed particle keeps its slot: indices stay what they were, so the user's groups,
//! bonds and output keep their meaning. It becomes fully prescribed and at rest where it
//! was removed, and from then on takes part in nothing: it is dropped from the neighbour
//! search (so it neither makes candidate pairs nor stretches the search grid), from the
//! particle and wall contact lists, from the background plate (its springs are released);
//! its bonds break. The particles it touched or was bonded to feel it no more from then on:
//! its forces are taken out of their last sums and their integrator states restart from
//! what is left (as [`Simulation::set_motion`](crate::Simulation::set_motion) restarts
//! them). The guard, the step estimate and the ledger's kinetic energy skip it.
//!
//! **The ledger.** What left with the particle is booked in
//! [`EnergyLedger::removed`](crate::EnergyLedger::removed): its kinetic energy and the
//! elastic energy of its contacts and plate springs; its bonds' energy is released as a
//! broken bond's ([`bond_dissipation`](crate::EnergyLedger::bond_dissipation)). The work
//! gravity did on it until then stays in `gravity_work` (the gravity potential has no
//! absolute zero to book). The balance is the same just before and just after a removal.
//!
//! **The record.** Every removal is kept as a [`Removal`] (step, time, particle, where it
//! was and how fast it moved), read with [`Simulation::removed`](crate::Simulation::removed)
//! and saved in a checkpoint.
//!
//! ```
//! use dem_core::prelude::*;
//! use dem_core::Leaving;
//! let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
//! let sq = ConvexPolygon::rectangle(0.01, 0.01).unwrap();
//! let guard = RunGuard::default()
//!     .with_domain(Domain::Box { min: DVec2::splat(-0.1), max: DVec2::splat(0.1) }).unwrap()
//!     .with_leaving(Leaving::Remove);
//! let mut sim = Simulation::builder(law)
//!     .particle(Particle::new(sq.clone(), Pose::default(), 1000.0))
//!     .particle(Particle::new(sq, Pose::from_position(DVec2::new(0.05055, 0.0)), 1000.0)
//!         .with_velocity(DVec2::new(1.0, 0.0), 0.0))
//!     .guard(guard)
//!     .integrator(VelocityVerlet)
//!     .dt(1e-4)
//!     .build()
//!     .unwrap();
//! sim.run(1_000, &mut ()).unwrap();
//! // Particle 1 crossed x = 0.1 m after 49.45 ms, in step 495: removed, not a stopped run.
//! let gone = sim.removed()[0];
//! assert_eq!((gone.particle, gone.step), (1, 495));
//! assert!(gone.position.x > 0.1 && sim.velocity(1) == DVec2::ZERO);
//! assert_eq!(sim.energy().removed, 0.5 * 0.1 * 1.0);
//! ```

use dem_geom::{InvalidValue, glam::DVec2};
use serde::{Deserialize, Serialize};

/// What the run guard does with a particle whose centre leaves its
/// [`Domain`](crate::Domain) ([`RunGuard::with_leaving`](crate::RunGuard::with_leaving)).
///
/// ```
/// use dem_core::{Leaving, RunGuard};
/// assert_eq!(RunGuard::default().leaving(), Leaving::Stop);
/// let open = RunGuard::default().with_leaving(Leaving::Remove);
/// assert_eq!(open.leaving(), Leaving::Remove);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Leaving {
    /// The run stops with [`TripReason::LeftDomain`](crate::TripReason::LeftDomain) (the
    /// default: a particle that leaves is usually a sign of a scene gone wrong).
    #[default]
    Stop,
    /// The particle is removed at the end of the step in which its centre left (see the
    /// [`removal`](crate::removal) module), and the run goes on.
    Remove,
}

/// A particle taken out of the run: when, which, and its state at that moment.
///
/// ```
/// use dem_core::Removal;
/// use dem_core::geom::glam::DVec2;
/// let r = Removal { step: 7, time: 7e-6, particle: 3, position: DVec2::X,
///                   velocity: DVec2::Y, angular_velocity: 0.0 };
/// assert_eq!(r.particle, 3);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Removal {
    /// The steps taken when it was removed (it left during this step, or was removed by
    /// the user after it).
    pub step: u64,
    /// The simulated time then (s in SI).
    pub time: f64,
    /// The particle's index (its slot stays).
    pub particle: u32,
    /// Its centre (m in SI).
    pub position: DVec2,
    /// Its velocity (m/s in SI).
    pub velocity: DVec2,
    /// Its angular velocity (rad/s).
    pub angular_velocity: f64,
}

/// The removals of a simulation and what follows from them: which slots are gone, and the
/// live particles the neighbour search sees.
///
/// A checkpoint saves the records; the rest is rebuilt from them
/// ([`restore`](Self::restore)).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub(crate) struct Removals {
    records: Vec<Removal>,
    /// Per particle: removed (empty while none is).
    #[serde(skip)]
    gone: Vec<bool>,
    /// The live particles in order (empty while none is removed: every particle is).
    #[serde(skip)]
    live: Vec<u32>,
    /// Scratch: the live particles' centres and radii, for the neighbour search.
    #[serde(skip)]
    centres: Vec<DVec2>,
    #[serde(skip)]
    radii: Vec<f64>,
}

impl Removals {
    /// Whether no particle has been removed.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.records.is_empty()
    }

    /// The records, in the order of removal.
    pub fn records(&self) -> &[Removal] {
        &self.records
    }

    /// Whether particle `i` is removed.
    #[inline]
    pub fn is_gone(&self, i: usize) -> bool {
        !self.gone.is_empty() && self.gone[i]
    }

    /// The per-particle flags (empty while none is removed).
    pub fn gone(&self) -> &[bool] {
        &self.gone
    }

    /// The live particles in order (empty while none is removed).
    pub fn live(&self) -> &[u32] {
        &self.live
    }

    /// Books `record` among `n` particles (the particle is live; checked by the caller).
    pub fn push(&mut self, record: Removal, n: usize) {
        if self.gone.is_empty() {
            self.gone = vec![false; n];
        }
        self.gone[record.particle as usize] = true;
        self.records.push(record);
        self.live.clear();
        self.live
            .extend((0..n as u32).filter(|&i| !self.gone[i as usize]));
    }

    /// The live particles' centres and radii out of all `centres` and `radii` (copied into
    /// the scratch arrays; allocation-free once they have grown).
    pub fn live_parts(&mut self, centres: &[DVec2], radii: &[f64]) -> (&[DVec2], &[f64]) {
        self.centres.clear();
        self.radii.clear();
        for &i in &self.live {
            self.centres.push(centres[i as usize]);
            self.radii.push(radii[i as usize]);
        }
        (&self.centres, &self.radii)
    }

    /// Pushes the neighbour list's `pairs` (over the live particles) as pairs of particle
    /// indices; the map is increasing, so sorted pairs stay sorted.
    pub fn extend_pairs(&self, pairs: &[[u32; 2]], out: &mut Vec<[u32; 2]>) {
        if self.live.is_empty() {
            out.extend_from_slice(pairs);
        } else {
            let map = |k: u32| self.live[k as usize];
            out.extend(pairs.iter().map(|&[a, b]| [map(a), map(b)]));
        }
    }

    /// After loading a simulation of `n` particles: rebuilds the flags and the live list
    /// from the records, which must name particles that exist, each once, in the order of
    /// the steps, none after step `steps`.
    pub fn restore(&mut self, n: usize, steps: u64) -> Result<(), InvalidValue> {
        let owner = crate::checkpoint::OWNER;
        let records = std::mem::take(&mut self.records);
        *self = Self::default();
        let mut last = 0;
        for r in records {
            let i = r.particle as usize;
            let reason = if i >= n {
                Some("names a particle that does not exist")
            } else if self.is_gone(i) {
                Some("names a particle removed before")
            } else if r.step < last || r.step > steps {
                Some("is out of the order of the steps")
            } else {
                None
            };
            if let Some(reason) = reason {
                return Err(InvalidValue::new(
                    owner,
                    "removals",
                    f64::from(r.particle),
                    reason,
                ));
            }
            let v = [
                r.time,
                r.position.x,
                r.position.y,
                r.velocity.x,
                r.velocity.y,
            ];
            crate::checkpoint::finite("removals", v.into_iter().chain([r.angular_velocity]))?;
            last = r.step;
            self.push(r, n);
        }
        Ok(())
    }
}
