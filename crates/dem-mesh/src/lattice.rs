//! The vectorizable random lattice of Moukarzel & Herrmann (1992): one random point per cell
//! of a square grid, their Voronoi tessellation clipped to the outline.

use dem_geom::{ConvexPolygon, PolygonError};
use glam::DVec2;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use voronoice::{BoundingBox, ClipBehavior, Point, VoronoiBuilder};

use crate::adjacency::shared_length;
use crate::error::MeshError;
use crate::geom::bounds;
use crate::outline::{LocalOutline, Outline, ReflexCorner};
use crate::specimen::{Cell, Specimen};
use dem_geom::InvalidValue;
use dem_geom::planar::{
    HalfPlane, clip_half_plane, clip_half_planes, convex_contains, convex_hull, remove_duplicates,
    signed_area,
};

/// The owner named in this module's [`InvalidValue`]s.
const OWNER: &str = "RandomLattice";

/// The largest grid (columns × rows) a [`RandomLattice`] builds.
///
/// ```
/// use dem_mesh::{MAX_GRID_CELLS, MeshError, Outline, RandomLattice, glam::DVec2};
/// let o = Outline::rectangle(DVec2::ZERO, DVec2::ONE).unwrap();
/// let err = RandomLattice::new(1e-4, 1.0, 0).unwrap().build(&o).unwrap_err();
/// assert_eq!(err, MeshError::TooManyCells { count: 100_000_000, max: MAX_GRID_CELLS });
/// ```
pub const MAX_GRID_CELLS: u64 = 16_000_000;

/// Sites within this many spacings of a side of the bounding box are mirrored across it, so
/// that every real site is interior to the Delaunay triangulation.
const MIRROR_BAND: f64 = 3.0;
/// Tolerance (relative to the spacing) within which a vertex counts as on a clip line.
const CLIP_TOL: f64 = 1e-12;
/// Relative area tolerance of the convex-union test used for merging pieces.
const UNION_TOL: f64 = 1e-10;
/// How often the points behind slivers that could not be merged are drawn again.
const MAX_REDRAW_ROUNDS: usize = 8;
/// Relative tolerance of the internal check that the cells tile the outline.
const TILING_TOL: f64 = 1e-9;

/// The vectorizable random lattice (Moukarzel & Herrmann 1992), the particle generator of
/// Section 2 and of every Voronoi specimen of Sections 5.5 and 6.
///
/// # The construction
/// 1. A square grid of `⌈W/spacing⌉ × ⌈H/spacing⌉` cells of size
///    [`spacing`](Self::spacing) is laid over the outline's `W × H` bounding box, centred on
///    it: when the sides are not multiples of the spacing the grid sticks out by the same
///    amount at both ends, so that the top and bottom (left and right) boundary layers look
///    alike.
/// 2. Each grid cell, in row-major order from the bottom-left, draws two uniform numbers
///    `u, v ∈ [0, 1)` from a ChaCha8 stream seeded with [`seed`](Self::seed) and gets one
///    point at `(i + ½ + jitter·(u − ½), j + ½ + jitter·(v − ½))·spacing` from the grid's
///    corner:
///    anywhere in the central fraction `jitter` of the cell (`0`: the regular grid, `1`:
///    anywhere in the cell). The numbers are drawn for every grid cell, so the lattice of an
///    L-shape is that of its bounding rectangle with the points outside dropped.
/// 3. Points outside the outline are dropped. The Voronoi tessellation of the rest is built
///    with `voronoice` (Delaunay by `delaunator`, robust predicates). The points within three
///    spacings of a side of the bounding box are mirrored across it and a far ring of guard
///    points is added first, so that every real cell is a closed polygon of circumcentres
///    and `voronoice`'s own box clipping (which would need its bounding box to be the
///    outline) is never used; its cells come out clockwise and are reversed.
/// 4. Each cell is clipped to the outline's convex pieces (Sutherland–Hodgman with
///    intersection points that have the same bits in both cells of a shared edge), and
///    pieces of one cell whose union is convex are merged again, so a cell is only split
///    where the outline forces it. The result tiles the outline exactly: the areas sum to
///    its area up to rounding (this is checked; a failure is a
///    [`MeshError::Tessellation`]).
///
/// # The reentrant corner of an L-shape (and other reflex corners)
/// The cell holding a reflex corner c of the outline (the L-shape's reentrant corner) would
/// be non-convex after clipping (an angle of 270° at c for the L). It is cut by a ray from
/// c into the sector that leaves a convex angle on both sides (for the L: into the quadrant
/// opposite the removed one) into two convex pieces. The ray's direction is found by
/// bisection so that the two pieces have equal areas when the sector allows it, and
/// otherwise the split is as even as the sector allows. Both pieces keep the cell's seed
/// point, which lies in one of them; [`Cell::split`] is set on both.
///
/// # Orphans and slivers
/// * A cell that reaches around a reflex corner can be cut by the outline into pieces that
///   do not hold its seed point ("orphans", seen behind the L's removed quadrant). An
///   orphan is handed to the other seed points by their own Voronoi rule (the tessellation
///   without its seed), and each fragment merged into a piece of its new owner, when all
///   these unions are convex; otherwise it stays a particle of its own.
/// * A split piece smaller than [`sliver_fraction`](Self::sliver_fraction) × spacing² is
///   merged into the edge-sharing neighbour with the longest common edge whose union with
///   it is convex (the union is the convex hull of the two, so the tiling stays exact).
/// * When a sliver can be merged nowhere (near the L's corner the geometry never allows
///   it), the point of the grid cell that grew it is drawn again from the continuing
///   stream and the lattice rebuilt, up to 8 rounds. With `jitter = 0` the points cannot
///   move and such slivers are kept (valid convex polygons); choose an outline whose
///   corners sit on the grid, or a small jitter, for a regular lattice.
/// * Pieces too degenerate to form a [`ConvexPolygon`] (area below 10⁻¹² of their size
///   squared) are dropped.
///
/// [`LatticeStats`] counts each case. On the paper's L-shape (50 cm, 1.23 cm spacing,
/// jitter ½ to 1) about 5 % of the seeds need a redraw and no sliver is left.
///
/// # Determinism
/// The build uses the seeded ChaCha8 stream, IEEE arithmetic and square roots only (no
/// platform `libm`), so the same parameters give the same bits on every machine.
///
/// ```
/// use dem_mesh::{Outline, RandomLattice, glam::DVec2};
/// // The dense biaxial specimen of Section 5.5 (SI): 40 cm × 64 cm, about 2500 particles.
/// let outline = Outline::rectangle(DVec2::ZERO, DVec2::new(0.40, 0.64)).unwrap();
/// let lattice = RandomLattice::new(0.0101, 1.0, 2024).unwrap();
/// let s = lattice.build(&outline).unwrap();
/// assert!((2450..2570).contains(&s.len()));
/// let area: f64 = s.cells().iter().map(|c| c.polygon.area()).sum();
/// assert!((area - 0.256).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RandomLattice {
    /// The grid's cell size: the typical particle diameter. The number of particles is
    /// about area / spacing².
    pub spacing: f64,
    /// The central fraction of each grid cell the point may lie in, in [0, 1].
    pub jitter: f64,
    /// The seed of the ChaCha8 stream.
    pub seed: u64,
    /// Split pieces below this fraction of spacing² are slivers (merged into a neighbour or
    /// redrawn), in [0, 1).
    #[serde(default = "default_sliver_fraction")]
    pub sliver_fraction: f64,
}

fn default_sliver_fraction() -> f64 {
    RandomLattice::DEFAULT_SLIVER_FRACTION
}

/// What happened while building a [`RandomLattice`].
///
/// ```
/// use dem_mesh::{Outline, Quadrant, RandomLattice, glam::DVec2};
/// let l = Outline::l_shape(DVec2::ZERO, DVec2::splat(0.5), DVec2::new(0.253, 0.247),
///                          Quadrant::UpperRight).unwrap();
/// let (s, stats) = RandomLattice::new(0.02, 1.0, 5).unwrap().build_with_stats(&l).unwrap();
/// assert_eq!(stats.columns, 25);
/// assert_eq!(stats.split_cells, 1); // the cell at the reentrant corner
/// assert_eq!(s.cells().iter().filter(|c| c.split).count(), 2);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LatticeStats {
    /// Grid columns.
    pub columns: usize,
    /// Grid rows.
    pub rows: usize,
    /// Points inside the outline (Voronoi sites).
    pub sites: usize,
    /// Particles in the specimen.
    pub particles: usize,
    /// Voronoi cells that had to be split into several convex pieces.
    pub split_cells: usize,
    /// Orphan pieces (cut off from their site by the outline) handed to other sites.
    pub absorbed_orphans: usize,
    /// Slivers merged into a neighbour.
    pub merged_slivers: usize,
    /// Slivers kept as particles (no neighbour gave a convex union).
    pub kept_slivers: usize,
    /// Degenerate pieces dropped.
    pub dropped_pieces: usize,
    /// Their summed area.
    pub dropped_area: f64,
    /// Grid points drawn again because their cell left a sliver that could not be merged.
    pub redrawn_points: usize,
}

/// A Voronoi site and the grid cell it was drawn in.
#[derive(Clone, Copy, Debug)]
struct Site {
    p: DVec2,
    cell: (usize, usize),
}

/// One convex piece of a clipped cell (lattice coordinates).
#[derive(Clone, Debug)]
struct Piece {
    verts: Vec<DVec2>,
    site: usize,
    split: bool,
    /// One of the two pieces of the cell at an L-shape's reentrant corner.
    wedge: bool,
    alive: bool,
}

impl RandomLattice {
    /// The default [`sliver_fraction`](Self::sliver_fraction): 5 % of spacing² (a particle
    /// twenty times lighter than its neighbours would cut the stable time step by a factor
    /// of about √20).
    ///
    /// ```
    /// use dem_mesh::RandomLattice;
    /// let l = RandomLattice::new(0.01, 1.0, 0).unwrap();
    /// assert_eq!(l.sliver_fraction, RandomLattice::DEFAULT_SLIVER_FRACTION);
    /// ```
    pub const DEFAULT_SLIVER_FRACTION: f64 = 0.05;

    /// A validated lattice with the default sliver fraction.
    ///
    /// ```
    /// use dem_mesh::RandomLattice;
    /// assert!(RandomLattice::new(0.01, 0.5, 1).is_ok());
    /// assert!(RandomLattice::new(0.01, 1.5, 1).is_err());
    /// ```
    pub fn new(spacing: f64, jitter: f64, seed: u64) -> Result<Self, MeshError> {
        let l = Self {
            spacing,
            jitter,
            seed,
            sliver_fraction: Self::DEFAULT_SLIVER_FRACTION,
        };
        l.validate()?;
        Ok(l)
    }

    /// The same lattice with another sliver fraction.
    ///
    /// ```
    /// use dem_mesh::RandomLattice;
    /// let l = RandomLattice::new(0.01, 0.5, 1).unwrap().with_sliver_fraction(0.05).unwrap();
    /// assert_eq!(l.sliver_fraction, 0.05);
    /// assert!(l.with_sliver_fraction(1.0).is_err());
    /// ```
    pub fn with_sliver_fraction(self, sliver_fraction: f64) -> Result<Self, MeshError> {
        let l = Self {
            sliver_fraction,
            ..self
        };
        l.validate()?;
        Ok(l)
    }

    /// Checks the parameters (also done by [`build`](Self::build)).
    ///
    /// ```
    /// use dem_mesh::{MeshError, RandomLattice};
    /// let l = RandomLattice { spacing: 0.01, jitter: -0.1, seed: 0, sliver_fraction: 0.01 };
    /// assert!(matches!(l.validate(), Err(MeshError::Invalid(e)) if e.name == "jitter"));
    /// ```
    pub fn validate(&self) -> Result<(), MeshError> {
        InvalidValue::positive(OWNER, "spacing", self.spacing)?;
        if !(0.0..=1.0).contains(&self.jitter) {
            return Err(MeshError::from(InvalidValue::new(
                OWNER,
                "jitter",
                self.jitter,
                "must lie in [0, 1]",
            )));
        }
        if !(0.0..1.0).contains(&self.sliver_fraction) {
            return Err(MeshError::from(InvalidValue::new(
                OWNER,
                "sliver_fraction",
                self.sliver_fraction,
                "must lie in [0, 1)",
            )));
        }
        Ok(())
    }

    /// The grid (columns, rows) laid over `outline`, and the lattice coordinates of its
    /// lower-left corner (the grid is centred on the bounding box).
    fn grid(&self, outline: &Outline) -> Result<(usize, usize, DVec2), MeshError> {
        let e = outline.aabb().extent();
        let count = |len: f64| ((len / self.spacing) - 1e-9).ceil().max(1.0);
        let (nx, ny) = (count(e.x), count(e.y));
        let total = nx * ny;
        if !total.is_finite() || total > MAX_GRID_CELLS as f64 {
            return Err(MeshError::TooManyCells {
                count: if total.is_finite() {
                    total as u64
                } else {
                    u64::MAX
                },
                max: MAX_GRID_CELLS,
            });
        }
        let corner = (e - DVec2::new(nx, ny) * self.spacing) * 0.5;
        Ok((nx as usize, ny as usize, corner))
    }

    /// The Voronoi sites in lattice coordinates (relative to the bounding box's lower-left
    /// corner) with their grid cells, in grid order, the points outside the outline dropped;
    /// and the stream, positioned after the grid's draws (for redraws).
    fn draw_sites(
        &self,
        outline: &Outline,
        local: &LocalOutline,
    ) -> Result<(Vec<Site>, ChaCha8Rng), MeshError> {
        let (nx, ny, corner) = self.grid(outline)?;
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let mut sites = Vec::new();
        for j in 0..ny {
            for i in 0..nx {
                let p = corner + self.point_in(i, j, &mut rng);
                if local.contains(p) {
                    sites.push(Site { p, cell: (i, j) });
                }
            }
        }
        Ok((sites, rng))
    }

    /// A random point in the central fraction `jitter` of grid cell `(i, j)`, relative to
    /// the grid's corner.
    fn point_in(&self, i: usize, j: usize, rng: &mut ChaCha8Rng) -> DVec2 {
        let u: f64 = rng.random();
        let v: f64 = rng.random();
        DVec2::new(
            (i as f64 + 0.5 + self.jitter * (u - 0.5)) * self.spacing,
            (j as f64 + 0.5 + self.jitter * (v - 0.5)) * self.spacing,
        )
    }

    /// The seed points (world frame) the lattice grows its cells from, in grid order.
    ///
    /// ```
    /// use dem_mesh::{Outline, RandomLattice, glam::DVec2};
    /// let o = Outline::rectangle(DVec2::ZERO, DVec2::new(0.03, 0.02)).unwrap();
    /// let regular = RandomLattice::new(0.01, 0.0, 9).unwrap().sites(&o).unwrap();
    /// assert_eq!(regular.len(), 6);
    /// assert!((regular[4] - DVec2::new(0.015, 0.015)).length() < 1e-15);
    /// ```
    pub fn sites(&self, outline: &Outline) -> Result<Vec<DVec2>, MeshError> {
        self.validate()?;
        let origin = outline.aabb().min;
        let local = outline.local(origin);
        Ok(self
            .draw_sites(outline, &local)?
            .0
            .into_iter()
            .map(|site| origin + site.p)
            .collect())
    }

    /// Builds the specimen: cells, shared edges, the outline and the side groups.
    ///
    /// ```
    /// use dem_mesh::{Outline, RandomLattice, glam::DVec2};
    /// let o = Outline::rectangle(DVec2::ZERO, DVec2::new(0.05, 0.05)).unwrap();
    /// let a = RandomLattice::new(0.01, 0.7, 1).unwrap().build(&o).unwrap();
    /// let b = RandomLattice::new(0.01, 0.7, 1).unwrap().build(&o).unwrap();
    /// assert_eq!(a, b); // bit for bit
    /// assert!(a.cells().iter().all(|c| c.polygon.contains(&c.pose(), c.seed)));
    /// ```
    pub fn build(&self, outline: &Outline) -> Result<Specimen, MeshError> {
        self.build_with_stats(outline).map(|(s, _)| s)
    }

    /// Like [`build`](Self::build), also reporting what was split, merged and dropped.
    ///
    /// ```
    /// use dem_mesh::{Outline, RandomLattice, glam::DVec2};
    /// let o = Outline::rectangle(DVec2::ZERO, DVec2::new(0.05, 0.03)).unwrap();
    /// let (s, stats) = RandomLattice::new(0.01, 1.0, 1).unwrap().build_with_stats(&o).unwrap();
    /// assert_eq!((stats.columns, stats.rows, stats.sites), (5, 3, 15));
    /// assert_eq!(stats.particles, s.len());
    /// assert_eq!(stats.split_cells, 0);
    /// ```
    pub fn build_with_stats(
        &self,
        outline: &Outline,
    ) -> Result<(Specimen, LatticeStats), MeshError> {
        self.validate()?;
        let s = self.spacing;
        let origin = outline.aabb().min;
        let local = outline.local(origin);
        let (columns, rows, corner) = self.grid(outline)?;
        let (mut sites, mut rng) = self.draw_sites(outline, &local)?;
        if sites.is_empty() {
            return Err(MeshError::NoCells);
        }
        let mut redrawn = 0;
        let mut round = 0;
        let (pieces, mut stats) = loop {
            let mut stats = LatticeStats {
                columns,
                rows,
                sites: sites.len(),
                redrawn_points: redrawn,
                ..LatticeStats::default()
            };
            let points: Vec<DVec2> = sites.iter().map(|x| x.p).collect();
            let (pieces, mut offenders) = self.tessellate(&points, &local, outline, &mut stats)?;
            if offenders.is_empty() || self.jitter == 0.0 || round == MAX_REDRAW_ROUNDS {
                break (pieces, stats);
            }
            offenders.sort_unstable();
            offenders.dedup();
            for k in offenders {
                let (i, j) = sites[k].cell;
                for _ in 0..64 {
                    let p = corner + self.point_in(i, j, &mut rng);
                    if local.contains(p) {
                        sites[k].p = p;
                        break;
                    }
                }
                redrawn += 1;
            }
            round += 1;
        };

        // Particles.
        let mut out_cells = Vec::with_capacity(pieces.len());
        let mut polys = Vec::with_capacity(pieces.len());
        for p in pieces.into_iter().filter(|p| p.alive) {
            match polygon_of(&p.verts) {
                Ok((polygon, c)) => {
                    out_cells.push(Cell {
                        polygon,
                        centroid: origin + c,
                        seed: origin + sites[p.site].p,
                        split: p.split,
                    });
                    polys.push(p.verts.iter().map(|v| origin + *v).collect::<Vec<_>>());
                }
                Err(PolygonError::ZeroArea { .. } | PolygonError::TooFewVertices { .. }) => {
                    stats.dropped_pieces += 1;
                    stats.dropped_area += signed_area(&p.verts);
                }
                Err(source) => {
                    return Err(MeshError::Polygon {
                        index: out_cells.len(),
                        source,
                    });
                }
            }
        }
        if out_cells.is_empty() {
            return Err(MeshError::NoCells);
        }
        stats.particles = out_cells.len();
        let specimen = Specimen::assemble(out_cells, &polys, outline.clone(), s, 0.0)?;
        Ok((specimen, stats))
    }

    /// Voronoi cells of `sites` clipped to the outline, orphans absorbed, slivers merged;
    /// also the sites of the slivers that had to be kept.
    fn tessellate(
        &self,
        sites: &[DVec2],
        local: &LocalOutline,
        outline: &Outline,
        stats: &mut LatticeStats,
    ) -> Result<(Vec<Piece>, Vec<usize>), MeshError> {
        let s = self.spacing;
        let tol = CLIP_TOL * s;
        let cells = voronoi_cells(sites, local.extent, s)?;
        let mut pieces: Vec<Piece> = Vec::with_capacity(cells.len());
        for (site, cell) in cells.iter().enumerate() {
            let Some(cell) = cell else { continue };
            let (parts, wedge) = clip_to_outline(cell, local, tol);
            let split = parts.len() > 1;
            pieces.extend(parts.into_iter().map(|verts| Piece {
                verts,
                site,
                split,
                wedge,
                alive: true,
            }));
        }
        let covered: f64 = pieces.iter().map(|p| signed_area(&p.verts)).sum();
        let expected = outline.area();
        if (covered - expected).abs() > TILING_TOL * expected || !covered.is_finite() {
            return Err(MeshError::Tessellation { covered, expected });
        }
        self.absorb_orphans(&mut pieces, sites, stats);
        let kept = self.merge_slivers(&mut pieces, stats);
        // A cell is split if more than one of its pieces is left.
        let mut count = vec![0usize; sites.len()];
        for p in pieces.iter().filter(|p| p.alive) {
            count[p.site] += 1;
        }
        for p in &mut pieces {
            p.split = count[p.site] > 1;
        }
        stats.split_cells = count.iter().filter(|&&c| c > 1).count();
        Ok((pieces, kept))
    }

    /// Hands every orphan (a piece of a split cell that does not hold the cell's site, cut
    /// off from it by the outline) to the other sites by their Voronoi rule, when every
    /// fragment merges convexly into a piece of its new owner.
    fn absorb_orphans(&self, pieces: &mut [Piece], sites: &[DVec2], stats: &mut LatticeStats) {
        let s = self.spacing;
        let tol = CLIP_TOL * s;
        for k in 0..pieces.len() {
            let p = &pieces[k];
            if !p.alive || !p.split || p.wedge || convex_contains(&p.verts, sites[p.site], tol) {
                continue;
            }
            let fragments = redistribute(&p.verts, p.site, sites, tol);
            if fragments.is_empty() {
                continue;
            }
            // Plan every merge on copies; commit only if all succeed.
            let mut changed: Vec<(usize, Vec<DVec2>)> = Vec::new();
            let mut ok = true;
            for (owner, f) in &fragments {
                let current = |j: usize| -> &[DVec2] {
                    changed
                        .iter()
                        .rev()
                        .find(|c| c.0 == j)
                        .map_or(&pieces[j].verts, |c| &c.1)
                };
                let mut best: Option<(bool, f64, usize, Vec<DVec2>)> = None;
                for (j, q) in pieces.iter().enumerate() {
                    if j == k || !q.alive {
                        continue;
                    }
                    let len = shared_length(f, current(j), s);
                    if len <= 0.0 {
                        continue;
                    }
                    let own = q.site == *owner;
                    if best.as_ref().is_some_and(|b| (b.0, b.1) >= (own, len)) {
                        continue;
                    }
                    if let Some(u) = convex_union(f, current(j)) {
                        best = Some((own, len, j, u));
                    }
                }
                match best {
                    Some((_, _, j, u)) => changed.push((j, u)),
                    None => {
                        ok = false;
                        break;
                    }
                }
            }
            if ok {
                for (j, u) in changed {
                    pieces[j].verts = u;
                }
                pieces[k].alive = false;
                stats.absorbed_orphans += 1;
            }
        }
    }

    /// Merges split pieces below the sliver area into a neighbour with a convex union.
    fn merge_slivers(&self, pieces: &mut [Piece], stats: &mut LatticeStats) -> Vec<usize> {
        let s = self.spacing;
        let limit = self.sliver_fraction * s * s;
        let mut kept = Vec::new();
        if limit <= 0.0 {
            return kept;
        }
        let tol = crate::adjacency::ADJACENCY_TOLERANCE * s;
        for k in 0..pieces.len() {
            if !(pieces[k].alive && pieces[k].split) {
                continue;
            }
            let area_k = signed_area(&pieces[k].verts);
            if area_k >= limit {
                continue;
            }
            let (lo, hi) = bounds(&pieces[k].verts);
            let mut best: Option<(f64, usize, Vec<DVec2>)> = None;
            for (j, q) in pieces.iter().enumerate() {
                if j == k || !q.alive {
                    continue;
                }
                let (qlo, qhi) = bounds(&q.verts);
                if qlo.x > hi.x + tol
                    || qhi.x < lo.x - tol
                    || qlo.y > hi.y + tol
                    || qhi.y < lo.y - tol
                {
                    continue;
                }
                let len = shared_length(&pieces[k].verts, &q.verts, s);
                if len <= 0.0 || best.as_ref().is_some_and(|b| b.0 >= len) {
                    continue;
                }
                if let Some(u) = convex_union(&pieces[k].verts, &q.verts) {
                    best = Some((len, j, u));
                }
            }
            match best {
                Some((_, j, u)) => {
                    pieces[j].verts = u;
                    pieces[k].alive = false;
                    stats.merged_slivers += 1;
                }
                None => {
                    stats.kept_slivers += 1;
                    kept.push(pieces[k].site);
                }
            }
        }
        kept
    }
}

/// The validated polygon of a piece, falling back to its convex hull when rounding made a
/// nearly straight vertex slightly reflex.
fn polygon_of(verts: &[DVec2]) -> Result<(ConvexPolygon, DVec2), PolygonError> {
    match ConvexPolygon::new_placed(verts) {
        Err(PolygonError::NotConvex { .. }) => {
            let hull = convex_hull(verts);
            let (a, h) = (signed_area(verts), signed_area(&hull));
            if (h - a).abs() <= UNION_TOL * a.abs() {
                ConvexPolygon::new_placed(&hull)
            } else {
                ConvexPolygon::new_placed(verts)
            }
        }
        r => r,
    }
}

/// The union of two convex polygons if it is convex (as its convex hull).
fn convex_union(a: &[DVec2], b: &[DVec2]) -> Option<Vec<DVec2>> {
    let mut pts = a.to_vec();
    pts.extend_from_slice(b);
    let hull = convex_hull(&pts);
    let sum = signed_area(a) + signed_area(b);
    (signed_area(&hull) <= sum * (1.0 + UNION_TOL)).then_some(hull)
}

/// The closed, counter-clockwise Voronoi cell of every site (lattice coordinates), `None`
/// for a site the triangulation dropped as a near-duplicate.
fn voronoi_cells(
    sites: &[DVec2],
    extent: DVec2,
    s: f64,
) -> Result<Vec<Option<Vec<DVec2>>>, MeshError> {
    let (pts, reach) = voronoi_sites(sites, extent, s);
    // The box is not used for clipping (ClipBehavior::None); it only has to hold the sites.
    let centre = Point {
        x: 0.5 * extent.x,
        y: 0.5 * extent.y,
    };
    let bbox = BoundingBox::new(centre, 8.0 * (extent.x + reach), 8.0 * (extent.y + reach));
    let v = VoronoiBuilder::default()
        .set_sites(pts)
        .set_bounding_box(bbox)
        .set_clip_behavior(ClipBehavior::None)
        .build()
        .ok_or(MeshError::Voronoi {
            reason: "no Delaunay triangle (too few or collinear sites)",
        })?;
    closed_cells(&v, sites.len(), s)
}

/// The sites of the Voronoi construction: the real ones first, then their mirror images
/// across the sides of the bounding box `[0, extent]` (for those within the mirror band),
/// then a far ring of guards; and the guards' distance beyond the box.
fn voronoi_sites(sites: &[DVec2], extent: DVec2, s: f64) -> (Vec<Point>, f64) {
    let band = MIRROR_BAND * s;
    let eps = 1e-9 * s;
    let mut pts: Vec<Point> = sites.iter().map(|p| Point { x: p.x, y: p.y }).collect();
    for p in sites {
        let xs = [
            (p.x > eps && p.x < band).then_some(-p.x),
            (extent.x - p.x > eps && extent.x - p.x < band).then_some(2.0 * extent.x - p.x),
        ];
        let ys = [
            (p.y > eps && p.y < band).then_some(-p.y),
            (extent.y - p.y > eps && extent.y - p.y < band).then_some(2.0 * extent.y - p.y),
        ];
        for x in xs.iter().flatten() {
            pts.push(Point { x: *x, y: p.y });
        }
        for y in ys.iter().flatten() {
            pts.push(Point { x: p.x, y: *y });
        }
        for x in xs.iter().flatten() {
            for y in ys.iter().flatten() {
                pts.push(Point { x: *x, y: *y });
            }
        }
    }
    // A far ring of guard sites keeps every real site off the convex hull whatever the
    // outline's shape (the mirrors alone do so only near the sides of the bounding box).
    // A guard is never the nearest site to a point of the outline.
    let reach = 2.0 * (extent.length() + band);
    for (gx, gy) in [
        (-1.0, -1.0),
        (0.5, -1.0),
        (2.0, -1.0),
        (2.0, 0.5),
        (2.0, 2.0),
        (0.5, 2.0),
        (-1.0, 2.0),
        (-1.0, 0.5),
    ] {
        let g = DVec2::new(gx, gy) * (extent + DVec2::splat(reach));
        pts.push(Point { x: g.x, y: g.y });
    }
    (pts, reach)
}

/// The cells of the first `count` (real) sites of the diagram `v`, counter-clockwise,
/// repeated vertices removed; an error if a real site lies on the hull (its cell is open)
/// or the diagram is unusable.
fn closed_cells(
    v: &voronoice::Voronoi,
    count: usize,
    s: f64,
) -> Result<Vec<Option<Vec<DVec2>>>, MeshError> {
    let mut on_hull = vec![false; count];
    for &h in &v.triangulation().hull {
        if let Some(x) = on_hull.get_mut(h) {
            *x = true;
        }
    }
    let verts = v.vertices();
    let mut cells = Vec::with_capacity(count);
    for (k, idx) in v.cells().iter().take(count).enumerate() {
        if idx.is_empty() {
            cells.push(None);
            continue;
        }
        if on_hull[k] {
            return Err(MeshError::Voronoi {
                reason: "a site inside the outline lies on the convex hull",
            });
        }
        let mut c: Vec<DVec2> = Vec::with_capacity(idx.len());
        for &i in idx {
            let p = verts.get(i).ok_or(MeshError::Voronoi {
                reason: "a cell refers to a missing vertex",
            })?;
            c.push(DVec2::new(p.x, p.y));
        }
        if !c.iter().all(|p| p.is_finite()) {
            return Err(MeshError::Voronoi {
                reason: "a Voronoi vertex is not finite",
            });
        }
        remove_duplicates(&mut c, CLIP_TOL * s);
        if signed_area(&c) < 0.0 {
            c.reverse();
        }
        cells.push((c.len() >= 3).then_some(c));
    }
    Ok(cells)
}

/// The convex pieces of `cell ∩ outline`, and whether they come from the split at a reflex
/// corner.
fn clip_to_outline(cell: &[DVec2], local: &LocalOutline, tol: f64) -> (Vec<Vec<DVec2>>, bool) {
    let parts = clip_to_pieces(cell, local, tol);
    if parts.len() > 1 {
        let mut inside = local
            .reflex
            .iter()
            .filter(|r| convex_contains(cell, r.at, tol));
        if let (Some(r), None) = (inside.next(), inside.next())
            && let Some(split) = corner_split(cell, r, local, tol)
        {
            return (split, true);
        }
    }
    (parts, false)
}

/// `cell` clipped to each convex piece of the outline, pieces with a convex union merged.
fn clip_to_pieces(cell: &[DVec2], local: &LocalOutline, tol: f64) -> Vec<Vec<DVec2>> {
    let (lo, hi) = bounds(cell);
    let mut parts: Vec<Vec<DVec2>> = Vec::new();
    for piece in &local.pieces {
        if piece.hi.x < lo.x || piece.lo.x > hi.x || piece.hi.y < lo.y || piece.lo.y > hi.y {
            continue;
        }
        let p = clip_half_planes(cell, &piece.planes, tol);
        if !p.is_empty() {
            parts.push(p);
        }
    }
    // Merge pieces of this cell whose union is convex.
    'again: loop {
        for i in 0..parts.len() {
            for j in i + 1..parts.len() {
                if let Some(u) = convex_union(&parts[i], &parts[j]) {
                    parts[i] = u;
                    parts.remove(j);
                    continue 'again;
                }
            }
        }
        break;
    }
    parts
}

/// The Voronoi tessellation of the region `piece` among all sites but `without`: the
/// fragments `(site, polygon)` of positive area, which tile `piece`.
fn redistribute(
    piece: &[DVec2],
    without: usize,
    sites: &[DVec2],
    tol: f64,
) -> Vec<(usize, Vec<DVec2>)> {
    let nearest = |x: DVec2| -> f64 {
        sites
            .iter()
            .enumerate()
            .filter(|(k, _)| *k != without)
            .map(|(_, s)| (*s - x).length())
            .fold(f64::INFINITY, f64::min)
    };
    let (lo, hi) = bounds(piece);
    let diam = (hi - lo).length();
    let reach = piece.iter().map(|v| nearest(*v)).fold(0.0, f64::max) + 2.0 * diam;
    if !reach.is_finite() {
        return Vec::new();
    }
    // Every site that can be the nearest one to a point of the piece.
    let near: Vec<usize> = (0..sites.len())
        .filter(|&k| k != without && piece.iter().any(|v| (sites[k] - *v).length() <= reach))
        .collect();
    let mut out = Vec::new();
    for &j in &near {
        let planes: Vec<HalfPlane> = near
            .iter()
            .filter(|&&k| k != j)
            .map(|&k| {
                let n = sites[k] - sites[j];
                HalfPlane::left_of_line((sites[j] + sites[k]) * 0.5, n.perp())
            })
            .collect();
        let f = clip_half_planes(piece, &planes, tol);
        if !f.is_empty() {
            out.push((j, f));
        }
    }
    out
}

/// Splits a cell holding one reflex corner of the outline by a ray from the corner into
/// the sector that leaves two convex angles, balancing the two areas by bisection on the
/// ray's direction. `None` if a side is not a single convex piece (the cell meets other
/// non-convex parts of the outline).
fn corner_split(
    cell: &[DVec2],
    r: &ReflexCorner,
    local: &LocalOutline,
    tol: f64,
) -> Option<Vec<Vec<DVec2>>> {
    let c = r.at;
    // Side 1: the wedge from `first` to the ray; side 2: from the ray to `last`.
    let side1 = clip_half_plane(cell, &HalfPlane::left_of_line(c, r.first), tol);
    let side2 = clip_half_plane(cell, &HalfPlane::right_of_line(c, r.last), tol);
    let split = |t: f64| -> (Vec<Vec<DVec2>>, Vec<Vec<DVec2>>) {
        let dir = r.lo * (1.0 - t) + r.hi * t;
        let a = clip_half_plane(&side1, &HalfPlane::right_of_line(c, dir), tol);
        let b = clip_half_plane(&side2, &HalfPlane::left_of_line(c, dir), tol);
        (
            clip_to_pieces(&a, local, tol),
            clip_to_pieces(&b, local, tol),
        )
    };
    let area = |p: &[Vec<DVec2>]| p.iter().map(|q| signed_area(q)).sum::<f64>();
    let imbalance = |p: &(Vec<Vec<DVec2>>, Vec<Vec<DVec2>>)| area(&p.0) - area(&p.1);
    let at_lo = split(0.0);
    let chosen = if imbalance(&at_lo) >= 0.0 {
        at_lo
    } else {
        let at_hi = split(1.0);
        if imbalance(&at_hi) <= 0.0 {
            at_hi
        } else {
            let (mut a, mut b) = (0.0_f64, 1.0_f64);
            for _ in 0..60 {
                let m = 0.5 * (a + b);
                if imbalance(&split(m)) < 0.0 {
                    a = m;
                } else {
                    b = m;
                }
            }
            split(0.5 * (a + b))
        }
    };
    (chosen.0.len() <= 1 && chosen.1.len() <= 1).then(|| {
        chosen
            .0
            .into_iter()
            .chain(chosen.1)
            .filter(|p| !p.is_empty())
            .collect()
    })
}
