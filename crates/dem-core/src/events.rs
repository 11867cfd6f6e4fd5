//! Contact events: which contacts began and which ended during the last step.

use dem_cohesion::CohesionModel;
use dem_contact::{ContactLaw, ContactPair};
use dem_geom::InvalidValue;
use dem_integrate::Integrator;
use serde::{Deserialize, Serialize};

use crate::Simulation;
use crate::contacts::ContactSet;
use crate::view::{ContactChange, ContactEvent};

/// The contact events of the last step, and the pairs that touched at it (particle pairs,
/// then particle–wall pairs, each sorted) to compare the next step's with.
///
/// A step merges the sorted list of the pairs active now with the list of the step
/// before: a pair only in the new list started, a pair only in the old one ended. The
/// lists are kept apart from the contact sets because relisting clears their results.
/// Allocation-free once the lists have grown to their working size.
///
/// A checkpoint saves the events; the lists are the active pairs of the saved results and
/// are rebuilt from them on loading ([`restore`](Self::restore)).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub(crate) struct ContactEvents {
    events: Vec<ContactEvent>,
    /// The active particle pairs and particle–wall pairs of the last step.
    #[serde(skip)]
    active: [Vec<[u32; 2]>; 2],
    #[serde(skip)]
    spare: Vec<[u32; 2]>,
}

impl ContactEvents {
    /// The events of the last step: particle pairs first, then particle–wall pairs, each
    /// in pair order.
    pub fn events(&self) -> &[ContactEvent] {
        &self.events
    }

    /// Records the changes of step `step` from the contact sets after its force pass.
    pub fn update<S, T>(&mut self, step: u64, particles: &ContactSet<S>, walls: &ContactSet<T>)
    where
        S: Default + Clone + Send,
        T: Default + Clone + Send,
    {
        self.events.clear();
        self.record(step, 0, particles.active().map(|(p, _)| p));
        self.record(step, 1, walls.active().map(|(p, _)| p));
    }

    /// Merges the active pairs of kind `kind` (0 particles, 1 walls) with the last step's.
    fn record(&mut self, step: u64, kind: usize, now: impl Iterator<Item = [u32; 2]>) {
        self.spare.clear();
        self.spare.extend(now);
        let (old, new) = (&self.active[kind], &self.spare);
        let pair = |[i, j]: [u32; 2]| {
            if kind == 0 {
                ContactPair::Particles(i, j)
            } else {
                ContactPair::Wall {
                    particle: i,
                    wall: j,
                }
            }
        };
        let (mut a, mut b) = (0, 0);
        loop {
            let change = match (old.get(a), new.get(b)) {
                (Some(o), Some(n)) if o == n => {
                    a += 1;
                    b += 1;
                    continue;
                }
                (Some(o), n) if n.is_none_or(|n| o < n) => {
                    a += 1;
                    (*o, ContactChange::Ended)
                }
                (_, Some(n)) => {
                    b += 1;
                    (*n, ContactChange::Started)
                }
                _ => break,
            };
            self.events.push(ContactEvent {
                step,
                pair: pair(change.0),
                change: change.1,
            });
        }
        std::mem::swap(&mut self.active[kind], &mut self.spare);
    }

    /// Rebuilds the lists of active pairs from loaded contact sets.
    pub fn restore<S, T>(&mut self, particles: &ContactSet<S>, walls: &ContactSet<T>)
    where
        S: Default + Clone + Send,
        T: Default + Clone + Send,
    {
        self.active[0].clear();
        self.active[0].extend(particles.active().map(|(p, _)| p));
        self.active[1].clear();
        self.active[1].extend(walls.active().map(|(p, _)| p));
    }

    /// Checks loaded events: each names `i < j < particles` or a particle below
    /// `particles` and a wall below `walls`.
    pub fn check_loaded(&self, particles: usize, walls: usize) -> Result<(), InvalidValue> {
        for e in &self.events {
            let ok = match e.pair {
                ContactPair::Particles(i, j) => i < j && (j as usize) < particles,
                ContactPair::Wall { particle, wall } => {
                    (particle as usize) < particles && (wall as usize) < walls
                }
            };
            if !ok {
                return Err(InvalidValue::new(
                    crate::checkpoint::OWNER,
                    "contact events",
                    e.step as f64,
                    "an event names bodies that do not exist",
                ));
            }
        }
        Ok(())
    }
}

impl<C: ContactLaw, B: CohesionModel, I: Integrator> Simulation<C, B, I> {
    /// Records which contacts began and ended in the force pass just done.
    pub(crate) fn record_contact_events(&mut self) {
        self.contact_events.update(
            self.clock.steps,
            &self.particle_contacts,
            &self.wall_contacts,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contacts::PairResult;

    /// A set with `pairs`, the ones in `active` touching.
    fn set(pairs: &[[u32; 2]], active: &[[u32; 2]]) -> ContactSet<()> {
        let mut s = ContactSet::<()>::default();
        s.relist(|p| p.extend_from_slice(pairs));
        s.compute(1, |p, _| PairResult {
            active: active.contains(&p),
            ..Default::default()
        });
        s
    }

    #[test]
    fn a_merge_reports_the_pairs_that_came_and_went_in_pair_order() {
        let mut e = ContactEvents::default();
        let walls = set(&[[0, 0]], &[]);
        e.update(
            1,
            &set(&[[0, 1], [0, 2], [1, 2]], &[[0, 1], [1, 2]]),
            &walls,
        );
        assert_eq!(e.events().len(), 2);
        // [0, 1] stays, [1, 2] ends, [0, 2] and [2, 3] start; the wall contact starts.
        let pairs = [[0, 1], [0, 2], [1, 2], [2, 3]];
        e.update(
            2,
            &set(&pairs, &[[0, 1], [0, 2], [2, 3]]),
            &set(&[[0, 0]], &[[0, 0]]),
        );
        use ContactChange::{Ended, Started};
        let got: Vec<_> = e
            .events()
            .iter()
            .map(|e| (e.step, e.pair, e.change))
            .collect();
        assert_eq!(
            got,
            [
                (2, ContactPair::Particles(0, 2), Started),
                (2, ContactPair::Particles(1, 2), Ended),
                (2, ContactPair::Particles(2, 3), Started),
                (
                    2,
                    ContactPair::Wall {
                        particle: 0,
                        wall: 0
                    },
                    Started
                ),
            ]
        );
        // Nothing changes: no events.
        e.update(
            3,
            &set(&pairs, &[[0, 1], [0, 2], [2, 3]]),
            &set(&[[0, 0]], &[[0, 0]]),
        );
        assert!(e.events().is_empty());
    }
}
