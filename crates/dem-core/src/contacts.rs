//! A set of candidate contacts: pairs, their histories and their last results.

use dem_geom::{InvalidValue, glam::DVec2};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// What the force pass found for one candidate pair at the last step.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
pub(crate) struct PairResult {
    pub active: bool,
    /// Force on the second body; the first receives the opposite.
    pub force_on_j: DVec2,
    /// Torque on the first body about its centre.
    pub torque_i: f64,
    /// Torque on the second body about its centre (0 for a wall).
    pub torque_j: f64,
    pub point: DVec2,
    pub normal: DVec2,
    pub area: f64,
    pub energy: f64,
    pub damping_power: f64,
    pub friction_power: f64,
    /// The normal component of the relative velocity the law saw (v_n of
    /// [`ContactInput::normal_velocity`](dem_contact::ContactInput::normal_velocity)): the
    /// ledger books the dashpot's work at the end-of-step velocity from it.
    pub normal_velocity: f64,
}

/// The candidate pairs of one kind (particle–particle or particle–wall), sorted, with the
/// history `S` each keeps and the result of the last step, in parallel arrays.
///
/// [`relist`](Self::relist) takes a new sorted list and carries the history of every pair
/// that stays; the old arrays are kept as spares, so that relisting allocates nothing once
/// the arrays have grown to their working size.
///
/// A checkpoint saves the pairs, histories and results; the suppressed flags are rebuilt
/// from the bonds on loading, and the spares are scratch.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub(crate) struct ContactSet<S> {
    pairs: Vec<[u32; 2]>,
    states: Vec<S>,
    results: Vec<PairResult>,
    /// Per pair: whether another interaction carries it and its contact is off (empty when
    /// no pair is suppressed).
    #[serde(skip)]
    suppressed: Vec<bool>,
    #[serde(skip)]
    spare_pairs: Vec<[u32; 2]>,
    #[serde(skip)]
    spare_states: Vec<S>,
}

impl<S: Default + Clone + Send> ContactSet<S> {
    /// The candidate pairs.
    pub fn pairs(&self) -> &[[u32; 2]] {
        &self.pairs
    }

    /// The results of the last step, one per pair.
    pub fn results(&self) -> &[PairResult] {
        &self.results
    }

    /// The pairs that touched at the last step, with their results.
    pub fn active(&self) -> impl Iterator<Item = ([u32; 2], &PairResult)> + '_ {
        self.pairs
            .iter()
            .zip(&self.results)
            .filter(|(_, r)| r.active)
            .map(|(&p, r)| (p, r))
    }

    /// Replaces the list by the sorted pairs that `fill` pushes, carrying the history of
    /// every pair that stays and resetting the others; the results are cleared.
    pub fn relist(&mut self, fill: impl FnOnce(&mut Vec<[u32; 2]>)) {
        std::mem::swap(&mut self.pairs, &mut self.spare_pairs);
        std::mem::swap(&mut self.states, &mut self.spare_states);
        self.pairs.clear();
        fill(&mut self.pairs);
        debug_assert!(self.pairs.windows(2).all(|w| w[0] < w[1]), "sorted");
        carry_states(
            &self.spare_pairs,
            &mut self.spare_states,
            &self.pairs,
            &mut self.states,
        );
        self.results.clear();
        self.results.resize(self.pairs.len(), PairResult::default());
    }

    /// Keeps the pairs for which `keep(pair)` holds, with their histories and results, in
    /// order (a removal drops a particle's pairs between steps). The caller switches the
    /// carried pairs off again ([`suppress`](Self::suppress)).
    pub fn retain_pairs(&mut self, keep: impl Fn([u32; 2]) -> bool) {
        let flags: Vec<bool> = self.pairs.iter().map(|&p| keep(p)).collect();
        self.pairs.retain_flagged(&flags);
        self.states.retain_flagged(&flags);
        self.results.retain_flagged(&flags);
        self.suppressed.clear();
    }

    /// Puts back the histories of `saved`, a copy of this set taken before a force pass
    /// that must not advance them (the same pairs); the results stay.
    pub fn restore_histories(&mut self, saved: Self) {
        debug_assert!(self.pairs == saved.pairs, "the same pairs");
        self.states = saved.states;
    }

    /// Switches off the contact of every pair in `carried` (sorted), e.g. the bonded
    /// pairs, and switches the others on.
    pub fn suppress(&mut self, carried: &[[u32; 2]]) {
        self.suppressed.clear();
        self.suppressed.resize(self.pairs.len(), false);
        let mut k = 0;
        for (flag, p) in self.suppressed.iter_mut().zip(&self.pairs) {
            while k < carried.len() && carried[k] < *p {
                k += 1;
            }
            *flag = k < carried.len() && carried[k] == *p;
        }
    }

    /// Computes every pair's result with `kernel(pair, history)`, in parallel in chunks of
    /// at least `min_len` pairs, one result per pair. A suppressed pair gets no force and
    /// its history is reset: none builds up while another interaction carries the pair.
    pub fn compute<K>(&mut self, min_len: usize, kernel: K)
    where
        K: Fn([u32; 2], &mut S) -> PairResult + Sync + Send,
    {
        let suppressed = &self.suppressed;
        self.results
            .par_iter_mut()
            .zip(self.states.par_iter_mut())
            .zip(self.pairs.par_iter())
            .enumerate()
            .with_min_len(min_len)
            .for_each(|(k, ((res, st), &pair))| {
                *res = if !suppressed.is_empty() && suppressed[k] {
                    *st = S::default();
                    PairResult::default()
                } else {
                    kernel(pair, st)
                };
            });
    }
}

impl<S> ContactSet<S> {
    /// Checks a loaded set: one history and one result per pair, finite results, pairs
    /// sorted without repeats whose first index is below `first` and second below
    /// `second` (and above the first when `ordered`: two particles).
    pub(crate) fn check_loaded(
        &self,
        name: &'static str,
        first: usize,
        second: usize,
        ordered: bool,
    ) -> Result<(), InvalidValue> {
        use crate::checkpoint::{finite, length};
        length(name, self.states.len(), self.pairs.len())?;
        length(name, self.results.len(), self.pairs.len())?;
        for (k, &[i, j]) in self.pairs.iter().enumerate() {
            let sorted = k == 0 || self.pairs[k - 1] < [i, j];
            let inside = (i as usize) < first && (j as usize) < second && (!ordered || i < j);
            if !(sorted && inside) {
                return Err(InvalidValue::new(
                    crate::checkpoint::OWNER,
                    name,
                    k as f64,
                    "this pair is out of order or names a body that does not exist",
                ));
            }
        }
        for r in &self.results {
            let v = [r.force_on_j, r.point, r.normal];
            finite(name, v.iter().flat_map(|v| [v.x, v.y]))?;
            finite(
                name,
                [
                    r.torque_i,
                    r.torque_j,
                    r.area,
                    r.energy,
                    r.damping_power,
                    r.friction_power,
                    r.normal_velocity,
                ],
            )?;
        }
        Ok(())
    }
}

/// A vector whose items are kept by a flag each.
trait Retain {
    fn retain_flagged(&mut self, keep: &[bool]);
}

impl<T> Retain for Vec<T> {
    fn retain_flagged(&mut self, keep: &[bool]) {
        let mut flags = keep.iter();
        self.retain(|_| *flags.next().expect("one flag per item"));
    }
}

impl<S> ContactSet<S> {
    /// Switches every pair's contact on (no other interaction carries any).
    pub(crate) fn unsuppress_all(&mut self) {
        self.suppressed.clear();
    }
}

/// Moves `old_states` of the pairs that stay in the new (sorted) list, resets the others.
fn carry_states<S: Default + Clone>(
    old_pairs: &[[u32; 2]],
    old_states: &mut [S],
    new_pairs: &[[u32; 2]],
    new_states: &mut Vec<S>,
) {
    new_states.clear();
    new_states.resize(new_pairs.len(), S::default());
    let mut k = 0;
    for (p, s) in new_pairs.iter().zip(new_states.iter_mut()) {
        while k < old_pairs.len() && old_pairs[k] < *p {
            k += 1;
        }
        if k < old_pairs.len() && old_pairs[k] == *p {
            *s = std::mem::take(&mut old_states[k]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relisting_carries_the_histories_of_the_pairs_that_stay() {
        let mut set = ContactSet::<u32>::default();
        set.relist(|p| p.extend([[0, 1], [0, 2], [1, 2]]));
        set.compute(1, |[i, j], s| {
            *s = 10 * i + j;
            PairResult::default()
        });
        set.relist(|p| p.extend([[0, 2], [1, 3]]));
        assert_eq!(set.states, [2, 0]);
        assert_eq!(set.results().len(), 2);
    }

    #[test]
    fn suppressed_pairs_get_no_force_and_lose_their_history() {
        let mut set = ContactSet::<u32>::default();
        set.relist(|p| p.extend([[0, 1], [0, 2], [1, 2]]));
        set.states = vec![5, 5, 5];
        set.suppress(&[[0, 2], [4, 5]]);
        set.compute(1, |_, s| {
            *s += 1;
            PairResult {
                active: true,
                ..Default::default()
            }
        });
        assert_eq!(set.states, [6, 0, 6]);
        assert_eq!(set.active().count(), 2);
        assert!(set.active().all(|(p, _)| p != [0, 2]));
    }
}
