//! Representative volume elements RVE_N around base particles (Section 5.2, Fig. 10).

use dem_geom::InvalidValue;
use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::{FitOrder, HomogError, Snapshot, SpecimenOutline};

/// Which particles of an RVE carry the closed polygon of eq. 22 (and its area V).
///
/// ```
/// use dem_homog::BoundaryRule;
/// assert_eq!(BoundaryRule::default(), BoundaryRule::Interactions);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum BoundaryRule {
    /// The paper's rule (Figs. 11 and 12): the boundary particles are the members that
    /// receive a force from outside the RVE in the snapshot (a contact or bond with a
    /// non-member, or an external force). The polygon runs through their centres ordered
    /// by the angle of their *reference* offset from the base particle. This set follows
    /// the contacts, so it can change from snapshot to snapshot.
    #[default]
    Interactions,
    /// The convex hull of the members' reference centres, fixed when the RVE set is built:
    /// for snapshots without interactions (pure kinematics) and loose packings whose outer
    /// members are not all in contact with the outside. The stress still sums the forces
    /// from outside on every member.
    ReferenceHull,
}

/// How RVEs are cut out.
///
/// ```
/// use dem_homog::{BoundaryRule, FitOrder, RveOptions};
/// let o = RveOptions::new(5.0).unwrap()            // RVE5, the paper's choice (Section 5.5)
///     .with_fit(FitOrder::Quadratic)
///     .with_boundary(BoundaryRule::ReferenceHull);
/// assert_eq!(o.size(), 5.0);
/// assert_eq!(RveOptions::default(), RveOptions::new(5.0).unwrap());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RveOptions {
    size: f64,
    /// The boundary polygon's particles.
    pub boundary: BoundaryRule,
    /// The Taylor fit of eq. 26.
    pub fit: FitOrder,
}

impl Default for RveOptions {
    fn default() -> Self {
        Self {
            size: 5.0,
            boundary: BoundaryRule::default(),
            fit: FitOrder::default(),
        }
    }
}

impl RveOptions {
    /// RVE_N: a circle of diameter N·d̄ (d̄ the mean equal-area diameter); N ≥ 1, finite.
    ///
    /// ```
    /// use dem_homog::{HomogError, RveOptions};
    /// assert!(RveOptions::new(3.0).is_ok());
    /// assert_eq!(RveOptions::new(f64::NAN).unwrap_err().to_string().contains("NaN"), true);
    /// ```
    pub fn new(size: f64) -> Result<Self, HomogError> {
        InvalidValue::require(
            "RveOptions",
            "size",
            size,
            size >= 1.0,
            "must be a finite number >= 1 (mean particle diameters)",
        )?;
        Ok(Self {
            size,
            ..Self::default()
        })
    }

    /// N, the RVE's diameter in mean particle diameters.
    ///
    /// ```
    /// use dem_homog::RveOptions;
    /// assert_eq!(RveOptions::new(9.0).unwrap().size(), 9.0);
    /// ```
    pub fn size(&self) -> f64 {
        self.size
    }

    /// The same options with another boundary rule.
    ///
    /// ```
    /// use dem_homog::{BoundaryRule, RveOptions};
    /// let o = RveOptions::default().with_boundary(BoundaryRule::ReferenceHull);
    /// assert_eq!(o.boundary, BoundaryRule::ReferenceHull);
    /// ```
    pub fn with_boundary(mut self, boundary: BoundaryRule) -> Self {
        self.boundary = boundary;
        self
    }

    /// The same options with another fit order.
    ///
    /// ```
    /// use dem_homog::{FitOrder, RveOptions};
    /// assert_eq!(RveOptions::default().with_fit(FitOrder::Off).fit, FitOrder::Off);
    /// ```
    pub fn with_fit(mut self, fit: FitOrder) -> Self {
        self.fit = fit;
        self
    }
}

/// The RVEs of a specimen: the base particles and, for each, the indices of its members,
/// computed once from a reference configuration and kept for the whole run (Section 5.2:
/// "the size of the RVE defined at the beginning is not changed").
///
/// A member of the RVE of base particle M is every particle whose reference centre lies
/// within the circle of diameter N·d̄ about M's reference centre (|**X** − **X**ᴹ| ≤ N·d̄/2,
/// M itself included); d̄ is the mean equal-area diameter of all particles. A particle is
/// a base particle when that circle lies wholly inside the specimen outline (Fig. 10b).
///
/// Membership is found with a uniform grid (cells of the RVE radius), so building costs
/// O(particles + Σ members); the lists are stored flat (one index array, one offset per
/// base particle), members in ascending index order.
///
/// ```
/// use dem_homog::{RveOptions, RveSet, Snapshot, SpecimenOutline};
/// use dem_homog::glam::DVec2;
/// // A 10 × 10 square lattice of unit particles.
/// let pts: Vec<DVec2> = (0..100).map(|k| DVec2::new((k % 10) as f64 + 0.5, (k / 10) as f64 + 0.5)).collect();
/// let snap = Snapshot::at_rest(&pts, &vec![1.0; 100]).unwrap();
/// let outline = SpecimenOutline::rectangle(DVec2::ZERO, DVec2::splat(10.0)).unwrap();
/// let rves = RveSet::new(&snap, &outline, RveOptions::new(3.0).unwrap()).unwrap();
/// // The circle of radius 1.5 fits about the centres 1.5 ..= 8.5 in x and y: 8 × 8 of them.
/// assert_eq!(rves.len(), 64);
/// assert_eq!(rves.members(0).len(), 9);           // the centre, 4 at 1, 4 at √2
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RveSet {
    pub(crate) options: RveOptions,
    pub(crate) particle_count: usize,
    pub(crate) mean_diameter: f64,
    pub(crate) radius: f64,
    pub(crate) bases: Vec<u32>,
    /// Reference centre of each base particle.
    pub(crate) base_positions: Vec<DVec2>,
    pub(crate) member_offsets: Vec<usize>,
    pub(crate) members: Vec<u32>,
    /// Counter-clockwise convex hull of each RVE's reference centres
    /// ([`BoundaryRule::ReferenceHull`] only; empty lists otherwise).
    pub(crate) hull_offsets: Vec<usize>,
    pub(crate) hulls: Vec<u32>,
}

/// Counter-clockwise convex hull (Andrew's monotone chain) of `idx` by `pos`, without
/// collinear points.
fn convex_hull(idx: &[u32], pos: impl Fn(u32) -> DVec2, out: &mut Vec<u32>) {
    let mut pts: Vec<u32> = idx.to_vec();
    pts.sort_by(|&a, &b| {
        let (pa, pb) = (pos(a), pos(b));
        pa.x.total_cmp(&pb.x)
            .then(pa.y.total_cmp(&pb.y))
            .then(a.cmp(&b))
    });
    if pts.len() < 3 {
        out.extend_from_slice(&pts);
        return;
    }
    let turn = |o: u32, a: u32, b: u32| (pos(a) - pos(o)).perp_dot(pos(b) - pos(o));
    let mut hull: Vec<u32> = Vec::with_capacity(2 * pts.len());
    for &p in &pts {
        while hull.len() >= 2 && turn(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
            hull.pop();
        }
        hull.push(p);
    }
    let lower = hull.len() + 1;
    for &p in pts.iter().rev().skip(1) {
        while hull.len() >= lower && turn(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
            hull.pop();
        }
        hull.push(p);
    }
    hull.pop(); // the first point again
    out.extend_from_slice(&hull);
}

impl RveSet {
    /// The RVEs of the particles of `reference` (their reference placements and diameters)
    /// inside `outline`.
    ///
    /// The RVE size is N·d̄ with d̄ the mean equal-area diameter of `reference`. Fails on
    /// an invalid snapshot (see [`Snapshot::validate`]); a specimen without base particles
    /// gives an empty set.
    ///
    /// ```
    /// use dem_homog::{HomogError, RveOptions, RveSet, Snapshot, SpecimenOutline};
    /// use dem_homog::glam::DVec2;
    /// let outline = SpecimenOutline::rectangle(DVec2::ZERO, DVec2::ONE).unwrap();
    /// let empty = Snapshot::default();
    /// assert_eq!(RveSet::new(&empty, &outline, RveOptions::default()).unwrap_err(),
    ///            HomogError::EmptySnapshot);
    /// ```
    pub fn new(
        reference: &Snapshot,
        outline: &SpecimenOutline,
        options: RveOptions,
    ) -> Result<Self, HomogError> {
        reference.validate()?;
        // Re-check the size: the field is private, but the options may come from serde.
        RveOptions::new(options.size)?;
        let n = reference.particles.len();
        let mean_diameter = reference.mean_diameter();
        let radius = 0.5 * options.size * mean_diameter;
        let pos = |i: u32| reference.particles[i as usize].reference_position;

        // A uniform grid of cells no smaller than the radius, at most ~4 cells per particle.
        let mut lo = DVec2::splat(f64::INFINITY);
        let mut hi = DVec2::splat(f64::NEG_INFINITY);
        for p in &reference.particles {
            lo = lo.min(p.reference_position);
            hi = hi.max(p.reference_position);
        }
        let extent = (hi - lo).max(DVec2::splat(radius));
        let mut h = radius;
        let cells_for = |h: f64| ((extent.x / h).floor() + 1.0) * ((extent.y / h).floor() + 1.0);
        let limit = 4.0 * n as f64 + 16.0;
        if cells_for(h) > limit {
            h *= (cells_for(h) / limit).sqrt();
            while cells_for(h) > limit {
                h *= 1.5;
            }
        }
        let nx = (extent.x / h).floor() as usize + 1;
        let ny = (extent.y / h).floor() as usize + 1;
        let cell_of = |p: DVec2| {
            let c = ((p - lo) / h).floor();
            (
                (c.x.max(0.0) as usize).min(nx - 1),
                (c.y.max(0.0) as usize).min(ny - 1),
            )
        };
        let mut cell_start = vec![0usize; nx * ny + 1];
        for p in &reference.particles {
            let (cx, cy) = cell_of(p.reference_position);
            cell_start[cy * nx + cx + 1] += 1;
        }
        for c in 0..nx * ny {
            cell_start[c + 1] += cell_start[c];
        }
        let mut fill = cell_start.clone();
        let mut cell_items = vec![0u32; n];
        for (i, p) in reference.particles.iter().enumerate() {
            let (cx, cy) = cell_of(p.reference_position);
            cell_items[fill[cy * nx + cx]] = i as u32;
            fill[cy * nx + cx] += 1;
        }
        // Cells within `radius` of a point: the grid search reach (h ≥ radius → 1 cell).
        let reach = (radius / h).ceil() as usize;

        let mut bases = Vec::new();
        let mut base_positions = Vec::new();
        let mut member_offsets = vec![0usize];
        let mut members = Vec::new();
        let r2 = radius * radius;
        for b in 0..n as u32 {
            let xb = pos(b);
            if !outline.contains_disc(xb, radius) {
                continue;
            }
            let (cx, cy) = cell_of(xb);
            let start = members.len();
            for gy in cy.saturating_sub(reach)..=(cy + reach).min(ny - 1) {
                for gx in cx.saturating_sub(reach)..=(cx + reach).min(nx - 1) {
                    let c = gy * nx + gx;
                    for &j in &cell_items[cell_start[c]..cell_start[c + 1]] {
                        if (pos(j) - xb).length_squared() <= r2 {
                            members.push(j);
                        }
                    }
                }
            }
            members[start..].sort_unstable();
            bases.push(b);
            base_positions.push(xb);
            member_offsets.push(members.len());
        }

        let mut hull_offsets = vec![0usize];
        let mut hulls = Vec::new();
        if options.boundary == BoundaryRule::ReferenceHull {
            for k in 0..bases.len() {
                convex_hull(
                    &members[member_offsets[k]..member_offsets[k + 1]],
                    pos,
                    &mut hulls,
                );
                hull_offsets.push(hulls.len());
            }
        }
        Ok(Self {
            options,
            particle_count: n,
            mean_diameter,
            radius,
            bases,
            base_positions,
            member_offsets,
            members,
            hull_offsets,
            hulls,
        })
    }

    /// The number of base particles (RVEs).
    ///
    /// ```
    /// # use dem_homog::{RveOptions, RveSet, Snapshot, SpecimenOutline};
    /// # use dem_homog::glam::DVec2;
    /// let snap = Snapshot::at_rest(&[DVec2::ZERO], &[1.0]).unwrap();
    /// let outline = SpecimenOutline::rectangle(DVec2::splat(-1.0), DVec2::splat(1.0)).unwrap();
    /// // RVE3 has radius 1.5, more than the box allows.
    /// let rves = RveSet::new(&snap, &outline, RveOptions::new(3.0).unwrap()).unwrap();
    /// assert!(rves.is_empty());
    /// assert_eq!(rves.len(), 0);
    /// ```
    pub fn len(&self) -> usize {
        self.bases.len()
    }

    /// Whether there is no base particle.
    ///
    /// ```
    /// # use dem_homog::{RveOptions, RveSet, Snapshot, SpecimenOutline};
    /// # use dem_homog::glam::DVec2;
    /// let snap = Snapshot::at_rest(&[DVec2::ZERO], &[1.0]).unwrap();
    /// let outline = SpecimenOutline::rectangle(DVec2::splat(-1.0), DVec2::splat(1.0)).unwrap();
    /// let rves = RveSet::new(&snap, &outline, RveOptions::new(1.0).unwrap()).unwrap();
    /// assert!(!rves.is_empty());
    /// ```
    pub fn is_empty(&self) -> bool {
        self.bases.is_empty()
    }

    /// The base particles, in ascending order.
    ///
    /// ```
    /// # use dem_homog::{RveOptions, RveSet, Snapshot, SpecimenOutline};
    /// # use dem_homog::glam::DVec2;
    /// let snap = Snapshot::at_rest(&[DVec2::ZERO, DVec2::new(5.0, 0.0)], &[1.0, 1.0]).unwrap();
    /// let outline = SpecimenOutline::rectangle(DVec2::splat(-1.0), DVec2::splat(1.0)).unwrap();
    /// let rves = RveSet::new(&snap, &outline, RveOptions::new(1.0).unwrap()).unwrap();
    /// assert_eq!(rves.bases(), &[0]);
    /// ```
    pub fn bases(&self) -> &[u32] {
        &self.bases
    }

    /// The members of the `k`-th RVE (ascending particle indices, the base particle
    /// included); empty for `k ≥ len()`.
    ///
    /// ```
    /// # use dem_homog::{RveOptions, RveSet, Snapshot, SpecimenOutline};
    /// # use dem_homog::glam::DVec2;
    /// let snap = Snapshot::at_rest(&[DVec2::ZERO, DVec2::X, DVec2::new(3.0, 0.0)], &[1.0; 3]).unwrap();
    /// let outline = SpecimenOutline::rectangle(DVec2::splat(-2.0), DVec2::splat(2.0)).unwrap();
    /// let rves = RveSet::new(&snap, &outline, RveOptions::new(2.0).unwrap()).unwrap();
    /// assert_eq!(rves.members(0), &[0, 1]);
    /// assert!(rves.members(99).is_empty());
    /// ```
    pub fn members(&self, k: usize) -> &[u32] {
        if k >= self.bases.len() {
            return &[];
        }
        &self.members[self.member_offsets[k]..self.member_offsets[k + 1]]
    }

    /// The radius N·d̄/2 of the RVE circles.
    ///
    /// ```
    /// # use dem_homog::{RveOptions, RveSet, Snapshot, SpecimenOutline};
    /// # use dem_homog::glam::DVec2;
    /// let snap = Snapshot::at_rest(&[DVec2::ZERO], &[2.0]).unwrap();
    /// let outline = SpecimenOutline::rectangle(DVec2::splat(-9.0), DVec2::splat(9.0)).unwrap();
    /// let rves = RveSet::new(&snap, &outline, RveOptions::new(5.0).unwrap()).unwrap();
    /// assert_eq!(rves.radius(), 5.0);
    /// assert_eq!(rves.mean_diameter(), 2.0);
    /// ```
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The mean equal-area diameter d̄ of the reference snapshot.
    ///
    /// ```
    /// # use dem_homog::{RveOptions, RveSet, Snapshot, SpecimenOutline};
    /// # use dem_homog::glam::DVec2;
    /// let snap = Snapshot::at_rest(&[DVec2::ZERO, DVec2::X], &[1.0, 3.0]).unwrap();
    /// let outline = SpecimenOutline::rectangle(DVec2::splat(-9.0), DVec2::splat(9.0)).unwrap();
    /// let rves = RveSet::new(&snap, &outline, RveOptions::default()).unwrap();
    /// assert_eq!(rves.mean_diameter(), 2.0);
    /// ```
    pub fn mean_diameter(&self) -> f64 {
        self.mean_diameter
    }

    /// The options the set was built with.
    ///
    /// ```
    /// # use dem_homog::{RveOptions, RveSet, Snapshot, SpecimenOutline};
    /// # use dem_homog::glam::DVec2;
    /// let snap = Snapshot::at_rest(&[DVec2::ZERO], &[1.0]).unwrap();
    /// let outline = SpecimenOutline::rectangle(DVec2::splat(-9.0), DVec2::splat(9.0)).unwrap();
    /// let rves = RveSet::new(&snap, &outline, RveOptions::new(7.0).unwrap()).unwrap();
    /// assert_eq!(rves.options().size(), 7.0);
    /// ```
    pub fn options(&self) -> &RveOptions {
        &self.options
    }

    /// The number of particles of the snapshot the set was built from; every evaluated
    /// snapshot must have as many.
    ///
    /// ```
    /// # use dem_homog::{RveOptions, RveSet, Snapshot, SpecimenOutline};
    /// # use dem_homog::glam::DVec2;
    /// let snap = Snapshot::at_rest(&[DVec2::ZERO, DVec2::X], &[1.0, 1.0]).unwrap();
    /// let outline = SpecimenOutline::rectangle(DVec2::splat(-9.0), DVec2::splat(9.0)).unwrap();
    /// let rves = RveSet::new(&snap, &outline, RveOptions::default()).unwrap();
    /// assert_eq!(rves.particle_count(), 2);
    /// ```
    pub fn particle_count(&self) -> usize {
        self.particle_count
    }

    /// Keeps only the base particles for which `keep(particle, reference_position)` holds,
    /// e.g. those along the vertical centre line of Fig. 17, so that each evaluation
    /// costs only what those RVEs cost.
    ///
    /// ```
    /// use dem_homog::{RveOptions, RveSet, Snapshot, SpecimenOutline};
    /// use dem_homog::glam::DVec2;
    /// let pts: Vec<DVec2> = (0..100).map(|k| DVec2::new((k % 10) as f64 + 0.5, (k / 10) as f64 + 0.5)).collect();
    /// let snap = Snapshot::at_rest(&pts, &vec![1.0; 100]).unwrap();
    /// let outline = SpecimenOutline::rectangle(DVec2::ZERO, DVec2::splat(10.0)).unwrap();
    /// let mut rves = RveSet::new(&snap, &outline, RveOptions::new(3.0).unwrap()).unwrap();
    /// rves.retain_bases(|_, x| (x.x - 4.5).abs() < 0.1);   // the column x = 4.5
    /// assert_eq!(rves.len(), 8);
    /// ```
    pub fn retain_bases(&mut self, mut keep: impl FnMut(usize, DVec2) -> bool) {
        let hull = self.options.boundary == BoundaryRule::ReferenceHull;
        let mut kept = Self {
            bases: Vec::new(),
            base_positions: Vec::new(),
            member_offsets: vec![0],
            members: Vec::new(),
            hull_offsets: vec![0],
            hulls: Vec::new(),
            ..self.clone_header()
        };
        for k in 0..self.len() {
            if !keep(self.bases[k] as usize, self.base_positions[k]) {
                continue;
            }
            kept.bases.push(self.bases[k]);
            kept.base_positions.push(self.base_positions[k]);
            kept.members.extend_from_slice(self.members(k));
            kept.member_offsets.push(kept.members.len());
            if hull {
                kept.hulls
                    .extend_from_slice(&self.hulls[self.hull_offsets[k]..self.hull_offsets[k + 1]]);
                kept.hull_offsets.push(kept.hulls.len());
            }
        }
        *self = kept;
    }

    /// The scalar settings of the set, with empty lists.
    fn clone_header(&self) -> Self {
        Self {
            options: self.options,
            particle_count: self.particle_count,
            mean_diameter: self.mean_diameter,
            radius: self.radius,
            bases: Vec::new(),
            base_positions: Vec::new(),
            member_offsets: Vec::new(),
            members: Vec::new(),
            hull_offsets: Vec::new(),
            hulls: Vec::new(),
        }
    }

    /// The hull (counter-clockwise member indices) of the `k`-th RVE under
    /// [`BoundaryRule::ReferenceHull`].
    pub(crate) fn hull(&self, k: usize) -> &[u32] {
        &self.hulls[self.hull_offsets[k]..self.hull_offsets[k + 1]]
    }
}
