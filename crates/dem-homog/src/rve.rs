//! Representative volume elements RVE_N around base particles (Section 5.2, Fig. 10).

use dem_geom::InvalidValue;
use dem_geom::planar::convex_hull_indices;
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

/// Which particles are base particles, and what becomes of an RVE whose circle leaves the
/// specimen.
///
/// ```
/// use dem_homog::{BaseRule, RveOptions, RveSet, Snapshot, SpecimenOutline};
/// use dem_homog::glam::DVec2;
/// // A 10 × 10 square lattice of unit particles filling the box [0, 10]².
/// let pts: Vec<DVec2> = (0..100).map(|k| DVec2::new((k % 10) as f64 + 0.5, (k / 10) as f64 + 0.5)).collect();
/// let snap = Snapshot::at_rest(&pts, &vec![1.0; 100]).unwrap();
/// let outline = SpecimenOutline::rectangle(DVec2::ZERO, DVec2::splat(10.0)).unwrap();
/// assert_eq!(BaseRule::default(), BaseRule::CircleInside);
/// let cut = RveOptions::new(3.0).unwrap().with_bases(BaseRule::CutByOutline);
/// let rves = RveSet::new(&snap, &outline, cut).unwrap();
/// assert_eq!(rves.len(), 100);                    // every particle is a base particle
/// // The corner particle's circle (radius 1.5) holds itself, its two neighbours at 1 and
/// // the diagonal one at √2; the rest of the circle is outside the specimen.
/// assert_eq!(rves.members(0), &[0, 1, 10, 11]);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum BaseRule {
    /// The paper's rule (Section 5.2, Fig. 10b): a particle is a base particle when its
    /// RVE circle lies wholly inside the specimen outline; the particles near the edge,
    /// whose RVEs "are not complete and not representative anymore", are left out.
    #[default]
    CircleInside,
    /// Every particle whose reference centre lies inside the outline is a base particle,
    /// and its RVE is cut to the specimen: the members are the particles within the circle
    /// whose reference centres lie inside the outline. A cut RVE is a smaller, lopsided
    /// sample, but for a specimen loaded through its boundary (platens, walls) the forces
    /// there are outside forces like any other, so the stresses remain averages over the
    /// cut region; this gives profiles along a whole line even for RVEs as large as the
    /// specimen (RVE39 in Fig. 17). A base particle that itself touches the boundary is
    /// still refused by the polygon of eq. 21 ([`RveIssue::BaseOnBoundary`](crate::RveIssue)).
    CutByOutline,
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
    /// The base particles, and RVEs cut by the outline or not (absent in older data: the
    /// paper's rule).
    #[serde(default)]
    pub bases: BaseRule,
}

impl Default for RveOptions {
    fn default() -> Self {
        Self {
            size: 5.0,
            boundary: BoundaryRule::default(),
            fit: FitOrder::default(),
            bases: BaseRule::default(),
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

    /// The same options with another rule for the base particles.
    ///
    /// ```
    /// use dem_homog::{BaseRule, RveOptions};
    /// let o = RveOptions::default().with_bases(BaseRule::CutByOutline);
    /// assert_eq!(o.bases, BaseRule::CutByOutline);
    /// ```
    pub fn with_bases(mut self, bases: BaseRule) -> Self {
        self.bases = bases;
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
/// a base particle when that circle lies wholly inside the specimen outline (Fig. 10b);
/// with [`BaseRule::CutByOutline`] every particle inside the outline is one, and its RVE
/// keeps only the members inside the outline.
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

/// A uniform grid over points, each cell listing the points in it (flat, by cell).
struct CellGrid {
    lo: DVec2,
    h: f64,
    nx: usize,
    ny: usize,
    /// Cell `c` holds `items[start[c]..start[c + 1]]`.
    start: Vec<usize>,
    items: Vec<u32>,
}

impl CellGrid {
    /// Cells no smaller than `radius`, at most about four per point.
    fn new(points: &[DVec2], radius: f64) -> Self {
        let mut lo = DVec2::splat(f64::INFINITY);
        let mut hi = DVec2::splat(f64::NEG_INFINITY);
        for p in points {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        let extent = (hi - lo).max(DVec2::splat(radius));
        let mut h = radius;
        let cells_for = |h: f64| ((extent.x / h).floor() + 1.0) * ((extent.y / h).floor() + 1.0);
        let limit = 4.0 * points.len() as f64 + 16.0;
        if cells_for(h) > limit {
            h *= (cells_for(h) / limit).sqrt();
            while cells_for(h) > limit {
                h *= 1.5;
            }
        }
        let nx = (extent.x / h).floor() as usize + 1;
        let ny = (extent.y / h).floor() as usize + 1;
        let mut grid = Self {
            lo,
            h,
            nx,
            ny,
            start: vec![0usize; nx * ny + 1],
            items: vec![0u32; points.len()],
        };
        for p in points {
            let (cx, cy) = grid.cell_of(*p);
            grid.start[cy * nx + cx + 1] += 1;
        }
        for c in 0..nx * ny {
            grid.start[c + 1] += grid.start[c];
        }
        let mut fill = grid.start.clone();
        for (i, p) in points.iter().enumerate() {
            let (cx, cy) = grid.cell_of(*p);
            grid.items[fill[cy * nx + cx]] = i as u32;
            fill[cy * nx + cx] += 1;
        }
        grid
    }

    /// The cell of `p` (clamped to the grid).
    fn cell_of(&self, p: DVec2) -> (usize, usize) {
        let c = ((p - self.lo) / self.h).floor();
        (
            (c.x.max(0.0) as usize).min(self.nx - 1),
            (c.y.max(0.0) as usize).min(self.ny - 1),
        )
    }

    /// Appends to `out` the points within `radius` of `x` (grid order, not sorted).
    fn push_within(&self, points: &[DVec2], x: DVec2, radius: f64, out: &mut Vec<u32>) {
        // Cells within `radius` of a point: the grid search reach (h ≥ radius → 1 cell).
        let reach = (radius / self.h).ceil() as usize;
        let r2 = radius * radius;
        let (cx, cy) = self.cell_of(x);
        for gy in cy.saturating_sub(reach)..=(cy + reach).min(self.ny - 1) {
            for gx in cx.saturating_sub(reach)..=(cx + reach).min(self.nx - 1) {
                let c = gy * self.nx + gx;
                for &j in &self.items[self.start[c]..self.start[c + 1]] {
                    if (points[j as usize] - x).length_squared() <= r2 {
                        out.push(j);
                    }
                }
            }
        }
    }
}

/// The base particles and their members, stored flat: the lists of [`RveSet`].
#[derive(Default)]
struct Membership {
    bases: Vec<u32>,
    base_positions: Vec<DVec2>,
    member_offsets: Vec<usize>,
    members: Vec<u32>,
}

impl Membership {
    /// Under [`BaseRule::CircleInside`] every point whose disc of `radius` lies inside
    /// `outline`, with the points within `radius` of it (ascending); under
    /// [`BaseRule::CutByOutline`] every point inside `outline`, with the points within
    /// `radius` of it that are inside `outline` too.
    fn find(points: &[DVec2], outline: &SpecimenOutline, radius: f64, rule: BaseRule) -> Self {
        let grid = CellGrid::new(points, radius);
        let mut m = Self {
            member_offsets: vec![0],
            ..Self::default()
        };
        let inside: Vec<bool> = match rule {
            BaseRule::CircleInside => Vec::new(),
            BaseRule::CutByOutline => points.iter().map(|&p| outline.contains(p)).collect(),
        };
        for (b, &xb) in points.iter().enumerate() {
            let base = match rule {
                BaseRule::CircleInside => outline.contains_disc(xb, radius),
                BaseRule::CutByOutline => inside[b],
            };
            if !base {
                continue;
            }
            let start = m.members.len();
            grid.push_within(points, xb, radius, &mut m.members);
            if rule == BaseRule::CutByOutline {
                let mut keep = start;
                for k in start..m.members.len() {
                    if inside[m.members[k] as usize] {
                        m.members[keep] = m.members[k];
                        keep += 1;
                    }
                }
                m.members.truncate(keep);
            }
            m.members[start..].sort_unstable();
            m.bases.push(b as u32);
            m.base_positions.push(xb);
            m.member_offsets.push(m.members.len());
        }
        m
    }

    /// The counter-clockwise convex hull of each RVE's members (by `points`), flat: the
    /// offsets and the member indices.
    fn hulls(&self, points: &[DVec2]) -> (Vec<usize>, Vec<u32>) {
        let mut offsets = vec![0usize];
        let mut hulls = Vec::new();
        let mut local = Vec::new();
        for k in 0..self.bases.len() {
            let members = &self.members[self.member_offsets[k]..self.member_offsets[k + 1]];
            local.clear();
            local.extend(members.iter().map(|&i| points[i as usize]));
            // Members are ascending, so ties broken by local index are broken by particle.
            hulls.extend(convex_hull_indices(&local).into_iter().map(|j| members[j]));
            offsets.push(hulls.len());
        }
        (offsets, hulls)
    }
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
        let mean_diameter = reference.mean_diameter();
        let radius = 0.5 * options.size * mean_diameter;
        let points: Vec<DVec2> = reference
            .particles
            .iter()
            .map(|p| p.reference_position)
            .collect();
        let m = Membership::find(&points, outline, radius, options.bases);
        let (hull_offsets, hulls) = if options.boundary == BoundaryRule::ReferenceHull {
            m.hulls(&points)
        } else {
            (vec![0], Vec::new())
        };
        Ok(Self {
            options,
            particle_count: points.len(),
            mean_diameter,
            radius,
            bases: m.bases,
            base_positions: m.base_positions,
            member_offsets: m.member_offsets,
            members: m.members,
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
