//! Bonds made during a run: gluing the particles of a built simulation that touch or lie
//! within a gap of each other, e.g. a pack settled under gravity and then cemented.
//!
//! ## The rest geometry of a glued pair
//! A bond model makes a bond from a [`BondGeometry`]: both centroids and angles, the edge
//! the two particles share (a beam's cross-section height is its length, an interface lies
//! along it) and the out-of-plane thickness. Cells of one tessellation share an edge
//! exactly ([`bonds_from_adjacency`](crate::bonds_from_adjacency)); particles of a pack do
//! not, and [`glue_bonds`] derives the edge from the current configuration of the pair:
//!
//! * **Overlapping** (A₀ > 0): the overlap's contact line, the segment of length b₀
//!   through the contact point perpendicular to the normal (paper Fig. 1;
//!   [`Overlap::contact_line`](dem_geom::Overlap::contact_line)), the line the contact
//!   law acts on. Face to face it is the common part of the two faces; a corner pressed
//!   into a face gives a short line, so a weak bond.
//! * **Apart, within the gap g** (no overlap, touching included): the part of the two
//!   facing boundaries that are at most g apart. The direction across the gap is the
//!   separating axis of largest separation s (the outward normal **n** of an edge of
//!   either polygon, oriented from the first particle to the second; the first
//!   polygon's edges win ties); a pair with s > g is not glued. Along **t** = **n** turned
//!   by 90°, the first polygon's boundary facing **n** has height h₁(t) and the second's
//!   facing back h₂(t) (both piecewise linear, h₁ concave, h₂ convex), so the gap
//!   d(t) = h₂(t) − h₁(t) is convex and the glued part {t : d(t) ≤ g}, over the common
//!   extent of both polygons along **t**, is one interval [t₁, t₂]. The bond's edge joins
//!   the points midway between the boundaries at t₁ and t₂. Two parallel faces at any
//!   distance up to g give exactly their common part, on the mid-line between them; a
//!   corner facing a face gives the stretch where the corner's edges are within g of it,
//!   which grows with g.
//!
//! A pair whose edge comes out shorter than 10⁻⁹ of its longest polygon edge (corners that
//! only meet, a polygon inside the other) is not glued. The centroids and angles are those
//! of the current degrees of freedom, so a new bond starts at rest: no force, no energy.
//!
//! ## Putting the bonds in
//! [`Simulation::with_cohesion`] swaps the cohesion model of a built simulation (a
//! granular pack has [`NoCohesion`](dem_cohesion::NoCohesion)) and keeps everything else
//! (poses, velocities, integrator history, contact histories, walls, plate, clock, ledger,
//! guard); [`Simulation::add_bonds`] adds bonds of the model it has, with the builder's
//! checks and the Δt check. Contacts between particles and walls are never glued.
//!
//! ## Basic usage
//! ```
//! use dem_core::prelude::*;
//! use dem_core::glue_bonds;
//! use dem_core::cohesion::{DamageBeam, DamageBeamParameters};
//! // Two squares settle on a floor side by side, 20 µm apart; then the glue sets.
//! let law = Composite::new(FengOwen::new(1e9, 1e3).unwrap(), Frictionless);
//! let sq = ConvexPolygon::rectangle(0.01, 0.01).unwrap();
//! let mut pack = Simulation::builder(law)
//!     .particles([0.0, 0.01002].map(|x|
//!         Particle::new(sq.clone(), Pose::from_position(DVec2::new(x, 0.005)), 1000.0)))
//!     .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap())
//!     .gravity(DVec2::new(0.0, -9.81))
//!     .integrator(VelocityVerlet)
//!     .dt(1e-6).build().unwrap();
//! pack.run(5_000, &mut ()).unwrap();
//! let model = DamageBeam::new(DamageBeamParameters::glued_nuts());
//! let bonds = glue_bonds(&pack, &model, 5e-5, 0.01).unwrap();
//! assert_eq!(bonds.len(), 1);
//! let mut glued = pack.with_cohesion(model);
//! glued.add_bonds(bonds).unwrap();
//! glued.run(1_000, &mut ()).unwrap();
//! assert_eq!((glued.step_count(), glued.bond_count()), (6_000, 1));
//! ```

use dem_cohesion::{BondGeometry, CohesionError, CohesionModel};
use dem_contact::ContactLaw;
use dem_geom::{InvalidValue, Pose, glam::DVec2, overlap};
use dem_integrate::Integrator;

use crate::bonds::BondSet;
use crate::builder::checked_bonds;
use crate::step_estimate::{EstimateInput, estimate};
use crate::{Bonds, DemError, Simulation};

/// The owner named in the [`InvalidValue`]s of gluing.
const OWNER: &str = "glue_bonds";

/// Edges shorter than this fraction of the pair's longest polygon edge give no bond.
const SHORT_EDGE: f64 = 1e-9;

/// A bond made by `model` for every pair of particles of `sim` that overlap or lie within
/// `gap` (m in SI, ≥ 0) of each other, with the out-of-plane `thickness` t (m in SI, > 0),
/// sorted by pair: ready for [`Simulation::add_bonds`]. The rest geometry of each pair is
/// derived from its current configuration as the [module docs](self) describe: the
/// overlap's contact line when the particles overlap, the facing boundaries' common part
/// within the gap otherwise.
///
/// Errors: a `gap` or `thickness` out of range, named; a bond the model refuses,
/// [`DemError::Glue`] naming the pair.
///
/// ```
/// use dem_core::prelude::*;
/// use dem_core::glue_bonds;
/// use dem_core::cohesion::{BrittleBeam, BrittleBeamParameters};
/// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
/// let sq = ConvexPolygon::rectangle(0.01, 0.01).unwrap();
/// // Three squares in a row: 10 µm overlap, then a 50 µm gap.
/// let sim = Simulation::builder(law)
///     .particles([0.0, 0.00999, 0.02004].map(|x|
///         Particle::new(sq.clone(), Pose::from_position(DVec2::new(x, 0.0)), 1000.0)))
///     .dt(1e-6).build().unwrap();
/// let model = BrittleBeam::new(BrittleBeamParameters::l_shape());
/// assert_eq!(glue_bonds(&sim, &model, 0.0, 0.01).unwrap().len(), 1);
/// let bonds = glue_bonds(&sim, &model, 1e-4, 0.01).unwrap();
/// assert_eq!(bonds.iter().map(|b| b.0).collect::<Vec<_>>(), [[0, 1], [1, 2]]);
/// assert!(glue_bonds(&sim, &model, -1.0, 0.01).is_err());
/// ```
pub fn glue_bonds<C, B0, I, B>(
    sim: &Simulation<C, B0, I>,
    model: &B,
    gap: f64,
    thickness: f64,
) -> Result<Bonds<B>, DemError>
where
    C: ContactLaw,
    B0: CohesionModel,
    I: Integrator,
    B: CohesionModel,
{
    glue_bonds_with(sim, gap, thickness, |_, geometry| model.bond(geometry))
}

/// Like [`glue_bonds`], with each bond made by `make` from its pair `[i, j]` and rest
/// geometry: the way to give glued bonds their own parameters (by phase, or random
/// strengths), or to read the geometries themselves.
///
/// ```
/// use dem_core::prelude::*;
/// use dem_core::glue_bonds_with;
/// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
/// let sq = ConvexPolygon::rectangle(0.01, 0.01).unwrap();
/// // Two squares 20 µm apart, the second 4 mm higher: their faces share 6 mm.
/// let sim = Simulation::builder(law)
///     .particle(Particle::new(sq.clone(), Pose::default(), 1000.0))
///     .particle(Particle::new(sq, Pose::from_position(DVec2::new(0.01002, 0.004)), 1000.0))
///     .dt(1e-6).build().unwrap();
/// let geometries = glue_bonds_with(&sim, 5e-5, 0.01, |_, g| Ok(*g)).unwrap();
/// let [e0, e1] = geometries[0].1.edge;
/// assert!(((e1 - e0).length() - 0.006).abs() < 1e-15);
/// assert!((e0.x - 0.00501).abs() < 1e-15); // on the mid-line of the gap
/// ```
pub fn glue_bonds_with<C, B0, I, T, F>(
    sim: &Simulation<C, B0, I>,
    gap: f64,
    thickness: f64,
    mut make: F,
) -> Result<Vec<([u32; 2], T)>, DemError>
where
    C: ContactLaw,
    B0: CohesionModel,
    I: Integrator,
    F: FnMut([u32; 2], &BondGeometry) -> Result<T, CohesionError>,
{
    InvalidValue::non_negative(OWNER, "gap", gap)?;
    InvalidValue::positive(OWNER, "thickness", thickness)?;
    let b = &sim.bodies;
    let poses: Vec<Pose> = (0..sim.dofs.len()).map(|i| sim.pose(i)).collect();
    let mut out = Vec::new();
    let (mut vi, mut vj) = (Vec::new(), Vec::new());
    for [i, j] in candidates(&poses, &b.radius, gap) {
        let (iu, ju) = (i as usize, j as usize);
        let (si, sj) = (&b.shapes[iu], &b.shapes[ju]);
        let size = longest_edge(si.vertices()).max(longest_edge(sj.vertices()));
        let edge = match overlap(si, &poses[iu], sj, &poses[ju]) {
            Some(o) if o.area > 0.0 => Some(o.contact_line()),
            _ => {
                vi.clear();
                vi.extend(si.world_vertices(&poses[iu]));
                vj.clear();
                vj.extend(sj.world_vertices(&poses[ju]));
                facing_edge(&vi, &vj, gap)
            }
        };
        let Some(edge) = edge.filter(|[e0, e1]| (*e1 - *e0).length() > SHORT_EDGE * size) else {
            continue;
        };
        let geometry = BondGeometry {
            centres: [poses[iu].position, poses[ju].position],
            angles: [poses[iu].angle, poses[ju].angle],
            edge,
            thickness,
        };
        let bond = make([i, j], &geometry).map_err(|source| DemError::Glue { i, j, source })?;
        out.push(([i, j], bond));
    }
    Ok(out)
}

/// The pairs `i < j`, sorted, whose bounding circles come within `gap`: a sweep along x.
fn candidates(poses: &[Pose], radius: &[f64], gap: f64) -> Vec<[u32; 2]> {
    let lower = |i: usize| poses[i].position.x - radius[i];
    let mut order: Vec<usize> = (0..poses.len()).collect();
    order.sort_by(|&a, &b| lower(a).total_cmp(&lower(b)).then(a.cmp(&b)));
    let mut pairs = Vec::new();
    for (k, &i) in order.iter().enumerate() {
        let reach = poses[i].position.x + radius[i] + gap;
        for &j in order[k + 1..].iter().take_while(|&&j| lower(j) <= reach) {
            let d = poses[j].position - poses[i].position;
            let r = radius[i] + radius[j] + gap;
            if d.length_squared() <= r * r {
                pairs.push([i.min(j) as u32, i.max(j) as u32]);
            }
        }
    }
    pairs.sort_unstable();
    pairs
}

/// The longest edge of a polygon.
fn longest_edge(v: &[DVec2]) -> f64 {
    (0..v.len())
        .map(|k| (v[(k + 1) % v.len()] - v[k]).length())
        .fold(0.0, f64::max)
}

/// The outward unit normal of edge `k` of the counter-clockwise polygon `v`.
fn outward_normal(v: &[DVec2], k: usize) -> DVec2 {
    let e = v[(k + 1) % v.len()] - v[k];
    DVec2::new(e.y, -e.x).normalize()
}

/// The separating axis of largest separation between the polygons `a` and `b` (world
/// vertices, counter-clockwise) and the separation: an outward edge normal of `a`, or the
/// reverse of one of `b`, so that it points from `a` to `b`; `a` wins ties.
fn separating_axis(a: &[DVec2], b: &[DVec2]) -> (DVec2, f64) {
    let mut best = (DVec2::ZERO, f64::NEG_INFINITY);
    for (own, other, sign) in [(a, b, 1.0), (b, a, -1.0)] {
        for k in 0..own.len() {
            let n = outward_normal(own, k);
            let s = other
                .iter()
                .map(|&p| (p - own[k]).dot(n))
                .fold(f64::INFINITY, f64::min);
            if s > best.1 {
                best = (sign * n, s);
            }
        }
    }
    best
}

/// The lowest and highest `n`-coordinate of the polygon `v` on the line of `t`-coordinate
/// `at` (`t`, `n` orthonormal), `None` if the line misses it.
fn slice(v: &[DVec2], t: DVec2, n: DVec2, at: f64) -> Option<(f64, f64)> {
    let mut range: Option<(f64, f64)> = None;
    let mut widen = |h: f64| {
        range = Some(range.map_or((h, h), |(lo, hi)| (lo.min(h), hi.max(h))));
    };
    for k in 0..v.len() {
        let (p, q) = (v[k], v[(k + 1) % v.len()]);
        let (sp, sq) = (p.dot(t), q.dot(t));
        if at < sp.min(sq) || at > sp.max(sq) {
            continue;
        }
        if sp == sq {
            widen(p.dot(n));
            widen(q.dot(n));
        } else {
            let f = (at - sp) / (sq - sp);
            widen(p.dot(n) + f * (q - p).dot(n));
        }
    }
    range
}

/// The bond edge of the separate polygons `a` and `b` (world vertices,
/// counter-clockwise) within `gap`: the part of their facing boundaries at most `gap`
/// apart, on the line midway between them (see the module docs), `None` when there is
/// none.
fn facing_edge(a: &[DVec2], b: &[DVec2], gap: f64) -> Option<[DVec2; 2]> {
    let (n, separation) = separating_axis(a, b);
    if separation > gap {
        return None;
    }
    let t = n.perp();
    let extent = |v: &[DVec2]| {
        v.iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.dot(t)), hi.max(p.dot(t)))
            })
    };
    let ((a_lo, a_hi), (b_lo, b_hi)) = (extent(a), extent(b));
    let (lo, hi) = (a_lo.max(b_lo), a_hi.min(b_hi));
    if hi <= lo {
        return None;
    }
    // The gap and the mid-line are linear between the vertices of either polygon.
    let mut at: Vec<f64> = a.iter().chain(b).map(|p| p.dot(t)).collect();
    at.retain(|&s| s > lo && s < hi);
    at.extend([lo, hi]);
    at.sort_by(f64::total_cmp);
    // At `s`: the gap h₂ − h₁ and the point midway across it.
    let across = |s: f64| {
        let (_, top) = slice(a, t, n, s)?;
        let (bottom, _) = slice(b, t, n, s)?;
        Some((bottom - top, s * t + 0.5 * (top + bottom) * n))
    };
    let mut glued: Option<(f64, f64)> = None;
    for w in at.windows(2) {
        let (s0, s1) = (w[0], w[1]);
        let ((d0, _), (d1, _)) = (across(s0)?, across(s1)?);
        let part = match (d0 <= gap, d1 <= gap) {
            (true, true) => (s0, s1),
            (true, false) => (s0, s0 + (gap - d0) / (d1 - d0) * (s1 - s0)),
            (false, true) => (s1 - (gap - d1) / (d0 - d1) * (s1 - s0), s1),
            (false, false) => continue,
        };
        glued = Some(glued.map_or(part, |(g0, g1)| (g0.min(part.0), g1.max(part.1))));
    }
    let (s0, s1) = glued?;
    Some([across(s0)?.1, across(s1)?.1])
}

impl<C: ContactLaw, B: CohesionModel, I: Integrator> Simulation<C, B, I> {
    /// The same simulation with the cohesion model `model` and no bonds yet (add them
    /// with [`add_bonds`](Self::add_bonds), e.g. from [`glue_bonds`]): poses, velocities,
    /// the integrator's history, contact histories, walls, plate, clock, energy ledger and
    /// guard are kept, so the run goes on from where it is. Bonds of the old model are
    /// dropped and the energy they stored is booked as released (as for a broken bond);
    /// contacts they carried are switched on again.
    ///
    /// ```
    /// use dem_core::prelude::*;
    /// use dem_core::glue_bonds;
    /// use dem_core::cohesion::{DamageBeam, DamageBeamParameters};
    /// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// let sq = ConvexPolygon::rectangle(0.01, 0.01).unwrap();
    /// let loose = Simulation::builder(law)
    ///     .particles([0.0, 0.00999].map(|x|
    ///         Particle::new(sq.clone(), Pose::from_position(DVec2::new(x, 0.0)), 1000.0)))
    ///     .dt(1e-7).build().unwrap();
    /// let model = DamageBeam::new(DamageBeamParameters::glued_nuts());
    /// let bonds = glue_bonds(&loose, &model, 0.0, 0.01).unwrap();
    /// let mut glued = loose.with_cohesion(model);
    /// glued.add_bonds(bonds).unwrap();
    /// assert_eq!(glued.bond_count(), 1);
    /// glued.run(10, &mut ()).unwrap();
    /// assert_eq!(glued.step_count(), 10);
    /// ```
    pub fn with_cohesion<B2: CohesionModel>(self, model: B2) -> Simulation<C, B2, I> {
        let released: f64 = self.bonds.responses().iter().map(|r| r.energy).sum();
        let mut energy = self.energy;
        energy.release(released);
        let mut sim = Simulation {
            law: self.law,
            cohesion: model,
            integrator: self.integrator,
            bodies: self.bodies,
            placement: self.placement,
            dofs: self.dofs,
            integrator_state: self.integrator_state,
            forces: self.forces,
            walls: self.walls,
            plate: self.plate,
            gravity: self.gravity,
            clock: self.clock,
            neighbours: self.neighbours,
            particle_contacts: self.particle_contacts,
            wall_contacts: self.wall_contacts,
            bonds: BondSet::new(Vec::new()),
            contact_events: self.contact_events,
            energy,
            parallel: self.parallel,
            check_dt: self.check_dt,
            guard: self.guard,
            loads: self.loads,
            damping: self.damping,
            removals: self.removals,
        };
        // No bonds: no pair's contact is switched off.
        sim.particle_contacts.unsuppress_all();
        sim
    }

    /// Adds bonds of the simulation's cohesion model, `(particles [i, j], bond data)`, e.g.
    /// from [`glue_bonds`]; they act from the next step on. Checked as the builder checks
    /// bonds (`i < j`, both particles exist, no pair twice) and against the bonds there
    /// are, and Δt is checked against the stable step with the new bonds
    /// ([`stable_dt`](Self::stable_dt), unless built with
    /// [`unchecked_dt`](crate::SimulationBuilder::unchecked_dt)): nothing is changed on an
    /// error. When the model carries the contact of its pairs
    /// ([`contact_while_bonded`](CohesionModel::contact_while_bonded) false: an interface),
    /// the contacts of the new pairs are switched off and the energy they stored is booked
    /// as released; beams leave the contacts and their histories as they are.
    ///
    /// ```
    /// use dem_core::prelude::*;
    /// use dem_core::cohesion::{BondGeometry, BrittleBeam, BrittleBeamParameters};
    /// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// let sq = ConvexPolygon::rectangle(0.01, 0.01).unwrap();
    /// let model = BrittleBeam::new(BrittleBeamParameters::l_shape());
    /// let mut sim = Simulation::builder(law)
    ///     .particles([0.0, 0.01].map(|x|
    ///         Particle::new(sq.clone(), Pose::from_position(DVec2::new(x, 0.0)), 1000.0)))
    ///     .dt(1e-7).build().unwrap()
    ///     .with_cohesion(model.clone());
    /// let g = BondGeometry { centres: [DVec2::ZERO, DVec2::new(0.01, 0.0)],
    ///     edge: [DVec2::new(0.005, -0.005), DVec2::new(0.005, 0.005)], thickness: 0.01,
    ///     ..Default::default() };
    /// let bond = model.bond(&g).unwrap();
    /// assert!(matches!(sim.add_bonds(vec![([1, 0], bond.clone())]), Err(DemError::InvalidBond { .. })));
    /// sim.add_bonds(vec![([0, 1], bond.clone())]).unwrap();
    /// // Bonded already.
    /// assert!(matches!(sim.add_bonds(vec![([0, 1], bond)]), Err(DemError::InvalidBond { .. })));
    /// assert_eq!(sim.bond_count(), 1);
    /// ```
    pub fn add_bonds(&mut self, bonds: Bonds<B>) -> Result<(), DemError> {
        let bonds = checked_bonds(bonds, self.dofs.len())?;
        let existing = self.bonds.pairs();
        if let Some((index, &(pair, _))) = bonds
            .iter()
            .enumerate()
            .find(|(_, (pair, _))| existing.binary_search(pair).is_ok())
        {
            let [i, j] = pair;
            let reason = "the pair is bonded already";
            return Err(DemError::InvalidBond {
                index,
                i,
                j,
                reason,
            });
        }
        if let Some((index, &(pair, _))) = bonds.iter().enumerate().find(|(_, (pair, _))| {
            self.removals.is_gone(pair[0] as usize) || self.removals.is_gone(pair[1] as usize)
        }) {
            let [i, j] = pair;
            let reason = "a particle of the pair was removed";
            return Err(DemError::InvalidBond {
                index,
                i,
                j,
                reason,
            });
        }
        let mut merged = self.bonds.clone();
        merged.insert(bonds);
        if self.check_dt {
            let input = EstimateInput {
                bodies: &self.bodies,
                dofs: &self.dofs,
                bonds: (merged.pairs(), merged.data()),
                plate: self.plate.plate.as_ref(),
                walls: self.walls.len(),
                dt: self.clock.dt,
                gone: self.removals.gone(),
            };
            let estimate = estimate(&self.law, &self.cohesion, &self.integrator, &input);
            if self.clock.dt > estimate.dt {
                let dt = self.clock.dt;
                return Err(DemError::TimeStepTooLarge { dt, estimate });
            }
        }
        self.bonds = merged;
        if !self.cohesion.contact_while_bonded() {
            // The energy of the contacts the bonds now carry leaves the ledger's elastic
            // term at the next step: book it as released.
            let carried = self.bonds.pairs();
            let stored: f64 = self
                .particle_contacts
                .active()
                .filter(|(pair, _)| carried.binary_search(pair).is_ok())
                .map(|(_, r)| r.energy)
                .sum();
            self.energy.release(stored);
            self.suppress_bonded_contacts();
        }
        Ok(())
    }
}
