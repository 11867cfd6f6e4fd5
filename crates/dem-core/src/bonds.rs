//! The bonds of a simulation: pairs, the model's data, responses, status and events.

use dem_cohesion::{BondKinematics, BondResponse, BondStatus, CohesionModel};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::view::BondEvent;
use dem_integrate::Dof;

/// The intact bonds, sorted by pair (`i < j`), with the cohesion model's data for each, the
/// response and status of the last step, what changed in the last step, and how many have
/// broken since the start.
#[derive(Debug, Serialize, Deserialize)]
#[serde(bound(
    serialize = "B::Bond: Serialize",
    deserialize = "B::Bond: Deserialize<'de>"
))]
pub(crate) struct BondSet<B: CohesionModel> {
    pairs: Vec<[u32; 2]>,
    data: Vec<B::Bond>,
    responses: Vec<BondResponse>,
    /// Status of each bond after the last step (to report changes).
    status: Vec<BondStatus>,
    /// What happened to bonds during the last step.
    events: Vec<BondEvent>,
    broken: u64,
}

// By hand: a derive would ask `B: Clone` of the model, which the set does not hold.
impl<B: CohesionModel> Clone for BondSet<B> {
    fn clone(&self) -> Self {
        Self {
            pairs: self.pairs.clone(),
            data: self.data.clone(),
            responses: self.responses.clone(),
            status: self.status.clone(),
            events: self.events.clone(),
            broken: self.broken,
        }
    }
}

impl<B: CohesionModel> BondSet<B> {
    /// The bonds `(pair, data)`, sorted by pair and checked by the builder.
    pub fn new(bonds: Vec<([u32; 2], B::Bond)>) -> Self {
        let (pairs, data): (Vec<_>, Vec<_>) = bonds.into_iter().unzip();
        let n = pairs.len();
        Self {
            pairs,
            data,
            responses: vec![BondResponse::default(); n],
            status: vec![BondStatus::Intact; n],
            events: Vec::new(),
            broken: 0,
        }
    }

    /// The bonded pairs, sorted.
    pub fn pairs(&self) -> &[[u32; 2]] {
        &self.pairs
    }

    /// The model's data of each bond.
    pub fn data(&self) -> &[B::Bond] {
        &self.data
    }

    /// The responses of the last step.
    pub fn responses(&self) -> &[BondResponse] {
        &self.responses
    }

    /// The statuses after the last step.
    pub fn status(&self) -> &[BondStatus] {
        &self.status
    }

    /// What changed during the last step.
    pub fn events(&self) -> &[BondEvent] {
        &self.events
    }

    /// Bonds broken since the start.
    pub fn broken(&self) -> u64 {
        self.broken
    }

    /// Number of intact bonds.
    pub fn len(&self) -> usize {
        self.pairs.len()
    }

    /// Every bond's response for the step, in parallel in chunks of at least `min_len`
    /// bonds, one response per bond.
    pub fn compute(&mut self, model: &B, dofs: &[Dof], dt: f64, min_len: usize) {
        self.responses
            .par_iter_mut()
            .zip(self.data.par_iter_mut())
            .zip(self.pairs.par_iter())
            .with_min_len(min_len)
            .for_each(|((res, bond), &pair)| {
                *res = model.bond_force(bond, &kinematics(pair, dofs, dt));
            });
    }

    /// Records what changed in the bonds at step `step` and removes the broken ones
    /// (keeping the order, so the list stays sorted). Returns the energy the broken bonds
    /// still held, `None` when none broke.
    pub fn update(&mut self, step: u64) -> Option<f64> {
        self.events.clear();
        if self.pairs.is_empty() {
            return None;
        }
        let mut released = 0.0;
        let mut any_broken = false;
        for (k, r) in self.responses.iter().enumerate() {
            let old = self.status[k];
            if r.status != old {
                self.events.push(BondEvent {
                    step,
                    pair: self.pairs[k],
                    status: r.status,
                });
                self.status[k] = r.status;
            }
            if r.status == BondStatus::Broken {
                released += r.energy;
                any_broken = true;
            }
        }
        if !any_broken {
            return None;
        }
        let before = self.pairs.len();
        // Allocates, but only in a step where a bond breaks.
        let keep: Vec<bool> = self
            .responses
            .iter()
            .map(|r| r.status != BondStatus::Broken)
            .collect();
        retain_flagged(&mut self.pairs, &keep);
        retain_flagged(&mut self.data, &keep);
        retain_flagged(&mut self.responses, &keep);
        retain_flagged(&mut self.status, &keep);
        self.broken += (before - self.pairs.len()) as u64;
        Some(released)
    }
}

impl<B: CohesionModel> BondSet<B> {
    /// Breaks every bond of a particle flagged in `gone` (a removal), as a bond that fails
    /// is broken: a [`BondStatus::Broken`] event at `step`, counted among the broken, its
    /// bond removed. Returns the energy they held at the last step, `None` when there were
    /// none.
    pub fn break_bonds_of(&mut self, gone: &[bool], step: u64) -> Option<f64> {
        let keep: Vec<bool> = (self.pairs.iter())
            .map(|&[i, j]| !(gone[i as usize] || gone[j as usize]))
            .collect();
        if keep.iter().all(|&k| k) {
            return None;
        }
        let mut released = 0.0;
        for (k, _) in keep.iter().enumerate().filter(|(_, k)| !**k) {
            released += self.responses[k].energy;
            let (pair, status) = (self.pairs[k], BondStatus::Broken);
            self.events.push(BondEvent { step, pair, status });
        }
        let before = self.pairs.len();
        retain_flagged(&mut self.pairs, &keep);
        retain_flagged(&mut self.data, &keep);
        retain_flagged(&mut self.responses, &keep);
        retain_flagged(&mut self.status, &keep);
        self.broken += (before - self.pairs.len()) as u64;
        Some(released)
    }

    /// Puts back the models' data of `saved`, a copy of this set taken before a force pass
    /// that must not advance them (the same bonds); the responses stay.
    pub fn restore_data(&mut self, saved: Self) {
        debug_assert!(self.pairs == saved.pairs, "the same bonds");
        self.data = saved.data;
    }
}

/// The kinematics of the bonded pair `[i, j]` in the state `dofs`, with step `dt`.
#[inline]
pub(crate) fn kinematics([i, j]: [u32; 2], dofs: &[Dof], dt: f64) -> BondKinematics {
    let (i, j) = (i as usize, j as usize);
    BondKinematics {
        position: [dofs[i].q.truncate(), dofs[j].q.truncate()],
        angle: [dofs[i].q.z, dofs[j].q.z],
        velocity: [dofs[i].v.truncate(), dofs[j].v.truncate()],
        angular_velocity: [dofs[i].v.z, dofs[j].v.z],
        dt,
    }
}

/// Keeps the items of `v` whose flag in `keep` (same length) is set, in order.
fn retain_flagged<T>(v: &mut Vec<T>, keep: &[bool]) {
    debug_assert_eq!(v.len(), keep.len());
    let mut flags = keep.iter();
    v.retain(|_| *flags.next().expect("same length"));
}

impl<B: CohesionModel> BondSet<B> {
    /// Checks a loaded set in a scene of `n` particles: bonds `[i, j]`, `i < j < n`, sorted
    /// without repeats (the builder's checks), one datum, response and status per bond,
    /// finite responses, events naming particles that exist.
    pub(crate) fn check_loaded(&self, n: usize) -> Result<(), crate::DemError> {
        use crate::checkpoint::{finite, length};
        length("bond data", self.data.len(), self.pairs.len())?;
        length("bond responses", self.responses.len(), self.pairs.len())?;
        length("bond status", self.status.len(), self.pairs.len())?;
        for (index, &[i, j]) in self.pairs.iter().enumerate() {
            let reason = if i as usize >= n || j as usize >= n {
                Some("no such particle")
            } else if i >= j {
                Some("a bond is given as [i, j] with i < j")
            } else if index > 0 && self.pairs[index - 1] >= [i, j] {
                Some("the saved bonds are out of order or repeated")
            } else {
                None
            };
            if let Some(reason) = reason {
                return Err(crate::DemError::InvalidBond {
                    index,
                    i,
                    j,
                    reason,
                });
            }
        }
        for r in &self.responses {
            let [fx, fy] = r.force_on_j.to_array();
            finite(
                "bond responses",
                [
                    fx,
                    fy,
                    r.torque[0],
                    r.torque[1],
                    r.energy,
                    r.dissipation_power,
                ],
            )?;
        }
        for e in &self.events {
            let [i, j] = e.pair;
            if i >= j || j as usize >= n {
                return Err(dem_geom::InvalidValue::new(
                    crate::checkpoint::OWNER,
                    "bond events",
                    f64::from(j),
                    "an event names particles that do not exist",
                )
                .into());
            }
        }
        Ok(())
    }
}

impl<B: CohesionModel> BondSet<B> {
    /// Adds `bonds` (sorted, none of them in the set), keeping the set sorted; the new
    /// bonds start intact with a zero response.
    pub(crate) fn insert(&mut self, bonds: Vec<([u32; 2], B::Bond)>) {
        let old = std::mem::replace(self, Self::new(Vec::new()));
        let (broken, events) = (old.broken, old.events);
        let fresh = (BondResponse::default(), BondStatus::Intact);
        let mut old = (old.pairs.into_iter().zip(old.data))
            .zip(old.responses.into_iter().zip(old.status))
            .peekable();
        let mut new = bonds.into_iter().map(|b| (b, fresh)).peekable();
        while let Some(((pair, bond), (response, status))) = match (old.peek(), new.peek()) {
            (Some(o), Some(n)) if o.0.0 < n.0.0 => old.next(),
            (Some(_), None) => old.next(),
            _ => new.next(),
        } {
            self.pairs.push(pair);
            self.data.push(bond);
            self.responses.push(response);
            self.status.push(status);
        }
        self.broken = broken;
        self.events = events;
    }
}
