//! The specimen: particles, their shared edges, the outline and named groups.

use std::collections::BTreeMap;

use dem_geom::{Aabb, ConvexPolygon, PolygonError, Pose};
use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::adjacency::{SharedEdge, shared_edges};
use crate::error::MeshError;
use crate::outline::{Outline, Side};
use dem_geom::InvalidValue;

/// The owner named in this module's [`InvalidValue`]s.
const OWNER: &str = "Specimen";

/// The tolerance, relative to the specimen's length scale, within which a particle counts as
/// touching a side of the outline's bounding box for the built-in groups.
///
/// ```
/// use dem_mesh::{GROUP_TOLERANCE, Side, hexagon_packing};
/// let s = hexagon_packing(3, 3, 0.01, 0.0).unwrap();
/// assert_eq!(s.touching_side(Side::Top, GROUP_TOLERANCE), s.group("top"));
/// ```
pub const GROUP_TOLERANCE: f64 = 1e-6;

/// One particle of a specimen: its shape about its centroid, where it is, and the point it
/// was grown from.
///
/// ```
/// use dem_mesh::{Cell, glam::DVec2};
/// let c = Cell::from_world_vertices(&[DVec2::ZERO, DVec2::new(2.0, 0.0), DVec2::new(2.0, 1.0),
///                                     DVec2::new(0.0, 1.0)]).unwrap();
/// assert_eq!(c.centroid, DVec2::new(1.0, 0.5));
/// assert_eq!(c.polygon.area(), 2.0);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    /// The shape, counter-clockwise about its centroid (the particle's body frame at
    /// rotation 0).
    pub polygon: ConvexPolygon,
    /// The centroid in the world frame: the particle's initial position.
    pub centroid: DVec2,
    /// The point the particle was grown from: the Voronoi site of a lattice cell, the centre
    /// of a hexagon.
    pub seed: DVec2,
    /// Whether the particle is one of several convex pieces of one Voronoi cell (the cell at
    /// an L-shape's reentrant corner, or a cell cut apart by a non-convex outline). A split
    /// piece keeps its cell's seed, which lies in one of the pieces (in both, if it is on
    /// the cut).
    pub split: bool,
}

impl Cell {
    /// A cell from world-frame vertices (either winding); the seed is the centroid.
    ///
    /// ```
    /// use dem_mesh::{Cell, glam::DVec2};
    /// assert!(Cell::from_world_vertices(&[DVec2::ZERO, DVec2::X]).is_err());
    /// ```
    pub fn from_world_vertices(vertices: &[DVec2]) -> Result<Self, PolygonError> {
        let (polygon, centroid) = ConvexPolygon::new_placed(vertices)?;
        Ok(Self {
            polygon,
            centroid,
            seed: centroid,
            split: false,
        })
    }

    /// The pose of the particle at rotation 0.
    ///
    /// ```
    /// # use dem_mesh::{Cell, glam::DVec2};
    /// let c = Cell::from_world_vertices(&[DVec2::ZERO, DVec2::X, DVec2::Y]).unwrap();
    /// assert_eq!(c.pose().position, c.centroid);
    /// ```
    pub fn pose(&self) -> Pose {
        Pose::from_position(self.centroid)
    }

    /// The vertices in the world frame, counter-clockwise.
    ///
    /// ```
    /// # use dem_mesh::{Cell, glam::DVec2};
    /// let c = Cell::from_world_vertices(&[DVec2::ZERO, DVec2::X, DVec2::Y]).unwrap();
    /// assert_eq!(c.world_vertices().count(), 3);
    /// ```
    pub fn world_vertices(&self) -> impl Iterator<Item = DVec2> + '_ {
        let c = self.centroid;
        self.polygon.vertices().iter().map(move |v| c + *v)
    }
}

/// Named groups of particle indices (sorted, without duplicates), for loading and output.
///
/// Every generator fills the groups `"top"`, `"bottom"`, `"left"` and `"right"`: the
/// particles touching that side of the outline's bounding box (within
/// [`GROUP_TOLERANCE`] × the length scale). Add your own with [`Specimen::add_group`] or
/// [`Specimen::add_nearest_group`].
///
/// ```
/// use dem_mesh::{Outline, RandomLattice, glam::DVec2};
/// let outline = Outline::rectangle(DVec2::ZERO, DVec2::new(0.1, 0.05)).unwrap();
/// let s = RandomLattice::new(0.01, 0.8, 1).unwrap().build(&outline).unwrap();
/// let top = s.groups().get("top").unwrap();
/// assert_eq!(top.len(), 10);
/// assert!(s.groups().names().any(|n| n == "left"));
/// ```
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Groups(BTreeMap<String, Vec<u32>>);

impl Groups {
    /// The group `name`, if it exists.
    ///
    /// ```
    /// # use dem_mesh::Groups;
    /// assert!(Groups::default().get("top").is_none());
    /// ```
    pub fn get(&self, name: &str) -> Option<&[u32]> {
        self.0.get(name).map(Vec::as_slice)
    }

    /// Whether the group `name` exists.
    ///
    /// ```
    /// # use dem_mesh::Groups;
    /// assert!(!Groups::default().contains("top"));
    /// ```
    pub fn contains(&self, name: &str) -> bool {
        self.0.contains_key(name)
    }

    /// The group names, in alphabetical order.
    ///
    /// ```
    /// # use dem_mesh::Groups;
    /// assert_eq!(Groups::default().names().count(), 0);
    /// ```
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.0.keys().map(String::as_str)
    }

    /// All groups as (name, members), in alphabetical order.
    ///
    /// ```
    /// # use dem_mesh::Groups;
    /// assert!(Groups::default().iter().next().is_none());
    /// ```
    pub fn iter(&self) -> impl Iterator<Item = (&str, &[u32])> {
        self.0.iter().map(|(k, v)| (k.as_str(), v.as_slice()))
    }

    /// The number of groups.
    ///
    /// ```
    /// # use dem_mesh::Groups;
    /// assert_eq!(Groups::default().len(), 0);
    /// ```
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Whether there are no groups.
    ///
    /// ```
    /// # use dem_mesh::Groups;
    /// assert!(Groups::default().is_empty());
    /// ```
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    fn insert(&mut self, name: String, mut ids: Vec<u32>) {
        ids.sort_unstable();
        ids.dedup();
        self.0.insert(name, ids);
    }
}

/// A set of particles ready for a simulation: the cells, the edges they share, the outline
/// they fill and named groups.
///
/// Build one with [`RandomLattice`](crate::RandomLattice), the hexagon packings
/// ([`hexagon_packing`](crate::hexagon_packing), [`HexagonPacking`](crate::HexagonPacking)),
/// [`porous`](crate::porous), or from your own cells with [`Specimen::from_cells`].
///
/// ```
/// use dem_mesh::{Outline, RandomLattice, glam::DVec2};
/// let outline = Outline::rectangle(DVec2::ZERO, DVec2::new(0.1, 0.1)).unwrap();
/// let s = RandomLattice::new(0.01, 1.0, 3).unwrap().build(&outline).unwrap();
/// assert_eq!(s.len(), 100);
/// let area: f64 = s.cells().iter().map(|c| c.polygon.area()).sum();
/// assert!((area - 0.01).abs() < 1e-15);
/// assert!(s.adjacency().iter().all(|e| e.pair[0] < e.pair[1]));
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SpecimenData", into = "SpecimenData")]
pub struct Specimen {
    cells: Vec<Cell>,
    adjacency: Vec<SharedEdge>,
    outline: Outline,
    groups: Groups,
    length_scale: f64,
}

/// The serialised form, validated on the way in.
#[derive(Serialize, Deserialize)]
struct SpecimenData {
    cells: Vec<Cell>,
    adjacency: Vec<SharedEdge>,
    outline: Outline,
    groups: Groups,
    length_scale: f64,
}

impl TryFrom<SpecimenData> for Specimen {
    type Error = MeshError;
    fn try_from(d: SpecimenData) -> Result<Self, MeshError> {
        InvalidValue::positive(OWNER, "length_scale", d.length_scale)?;
        let n = d.cells.len();
        for (index, e) in d.adjacency.iter().enumerate() {
            if !(e.pair[0] < e.pair[1] && (e.pair[1] as usize) < n) {
                return Err(MeshError::InconsistentSpecimen {
                    index,
                    reason: "an adjacency pair must be [i, j] with i < j < particle count",
                });
            }
        }
        for (name, ids) in d.groups.iter() {
            if let Some(&index) = ids.iter().find(|&&i| i as usize >= n) {
                return Err(MeshError::UnknownParticle {
                    group: name.to_owned(),
                    index,
                    count: n,
                });
            }
        }
        Ok(Self {
            cells: d.cells,
            adjacency: d.adjacency,
            outline: d.outline,
            groups: d.groups,
            length_scale: d.length_scale,
        })
    }
}

impl From<Specimen> for SpecimenData {
    fn from(s: Specimen) -> Self {
        Self {
            cells: s.cells,
            adjacency: s.adjacency,
            outline: s.outline,
            groups: s.groups,
            length_scale: s.length_scale,
        }
    }
}

impl Specimen {
    /// A specimen from your own cells: computes the shared edges (edges of two cells on one
    /// line, facing each other at a distance of at most `max_gap`, overlapping by more than
    /// [`ADJACENCY_TOLERANCE`](crate::ADJACENCY_TOLERANCE) × `length_scale`) and the
    /// built-in side groups. `length_scale` is the typical particle size (the lattice
    /// spacing); all tolerances are relative to it.
    ///
    /// ```
    /// use dem_mesh::{Cell, Outline, Specimen, glam::DVec2};
    /// let sq = |x: f64| Cell::from_world_vertices(&[
    ///     DVec2::new(x, 0.0), DVec2::new(x + 1.0, 0.0), DVec2::new(x + 1.0, 1.0),
    ///     DVec2::new(x, 1.0)]).unwrap();
    /// let outline = Outline::rectangle(DVec2::ZERO, DVec2::new(2.0, 1.0)).unwrap();
    /// let s = Specimen::from_cells(vec![sq(0.0), sq(1.0)], outline, 1.0, 0.0).unwrap();
    /// assert_eq!(s.adjacency().len(), 1);
    /// assert!((s.adjacency()[0].length - 1.0).abs() < 1e-15);
    /// assert_eq!(s.groups().get("left").unwrap(), &[0]);
    /// ```
    pub fn from_cells(
        cells: Vec<Cell>,
        outline: Outline,
        length_scale: f64,
        max_gap: f64,
    ) -> Result<Self, MeshError> {
        let polys: Vec<Vec<DVec2>> = cells.iter().map(|c| c.world_vertices().collect()).collect();
        Self::assemble(cells, &polys, outline, length_scale, max_gap)
    }

    /// Builds the specimen from cells and their world vertex lists (counter-clockwise; the
    /// lists may differ from the polygons by rounding, and are what adjacency is found on).
    pub(crate) fn assemble(
        cells: Vec<Cell>,
        polys: &[Vec<DVec2>],
        outline: Outline,
        length_scale: f64,
        max_gap: f64,
    ) -> Result<Self, MeshError> {
        InvalidValue::positive(OWNER, "length_scale", length_scale)?;
        InvalidValue::non_negative(OWNER, "max_gap", max_gap)?;
        if cells.len() > u32::MAX as usize {
            return Err(MeshError::InvalidCount {
                name: "cells",
                value: cells.len(),
                reason: "at most u32::MAX particles",
            });
        }
        let adjacency = shared_edges(polys, length_scale, max_gap);
        let mut s = Self {
            cells,
            adjacency,
            outline,
            groups: Groups::default(),
            length_scale,
        };
        for side in Side::ALL {
            let ids = s.touching_side(side, GROUP_TOLERANCE);
            s.groups.insert(side.group_name().to_owned(), ids);
        }
        Ok(s)
    }

    /// The same specimen with other cells (same count and order), shared edges recomputed,
    /// groups kept.
    pub(crate) fn with_cells(&self, cells: Vec<Cell>, max_gap: f64) -> Self {
        let polys: Vec<Vec<DVec2>> = cells.iter().map(|c| c.world_vertices().collect()).collect();
        Self {
            adjacency: shared_edges(&polys, self.length_scale, max_gap),
            cells,
            outline: self.outline.clone(),
            groups: self.groups.clone(),
            length_scale: self.length_scale,
        }
    }

    /// The particles.
    ///
    /// ```
    /// # use dem_mesh::hexagon_packing;
    /// let s = hexagon_packing(2, 3, 0.01, 0.0).unwrap();
    /// assert_eq!(s.cells().len(), 6);
    /// ```
    pub fn cells(&self) -> &[Cell] {
        &self.cells
    }

    /// The number of particles.
    ///
    /// ```
    /// # use dem_mesh::hexagon_packing;
    /// assert_eq!(hexagon_packing(2, 3, 0.01, 0.0).unwrap().len(), 6);
    /// ```
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// Whether there are no particles (never, for a generated specimen).
    ///
    /// ```
    /// # use dem_mesh::hexagon_packing;
    /// assert!(!hexagon_packing(1, 1, 0.01, 0.0).unwrap().is_empty());
    /// ```
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// The shared edges, sorted by pair `[i, j]` with `i < j`: exactly the pairs that
    /// cohesion bonds.
    ///
    /// ```
    /// # use dem_mesh::hexagon_packing;
    /// // One row of three touching hexagons: two shared faces.
    /// let s = hexagon_packing(1, 3, 0.01, 0.0).unwrap();
    /// let pairs: Vec<_> = s.adjacency().iter().map(|e| e.pair).collect();
    /// assert_eq!(pairs, vec![[0, 1], [1, 2]]);
    /// ```
    pub fn adjacency(&self) -> &[SharedEdge] {
        &self.adjacency
    }

    /// The outline the particles were built in.
    ///
    /// ```
    /// # use dem_mesh::hexagon_packing;
    /// let s = hexagon_packing(1, 2, 0.01, 0.0).unwrap();
    /// assert!((s.outline().aabb().extent().x - 0.02).abs() < 1e-15);
    /// ```
    pub fn outline(&self) -> &Outline {
        &self.outline
    }

    /// The named groups.
    ///
    /// ```
    /// # use dem_mesh::hexagon_packing;
    /// let s = hexagon_packing(2, 2, 0.01, 0.0).unwrap();
    /// assert_eq!(s.groups().get("top").unwrap().len(), 2);
    /// ```
    pub fn groups(&self) -> &Groups {
        &self.groups
    }

    /// The members of group `name` (empty if there is no such group).
    ///
    /// ```
    /// # use dem_mesh::hexagon_packing;
    /// let s = hexagon_packing(2, 2, 0.01, 0.0).unwrap();
    /// assert_eq!(s.group("bottom"), &[0, 1]);
    /// assert!(s.group("nothing").is_empty());
    /// ```
    pub fn group(&self, name: &str) -> &[u32] {
        self.groups.get(name).unwrap_or(&[])
    }

    /// The members of group `name`, or an error naming the groups there are.
    ///
    /// ```
    /// # use dem_mesh::{MeshError, hexagon_packing};
    /// let s = hexagon_packing(2, 2, 0.01, 0.0).unwrap();
    /// assert_eq!(s.require_group("bottom").unwrap(), &[0, 1]);
    /// assert!(matches!(s.require_group("botom"), Err(MeshError::NoSuchGroup { .. })));
    /// ```
    pub fn require_group(&self, name: &str) -> Result<&[u32], MeshError> {
        self.groups.get(name).ok_or_else(|| MeshError::NoSuchGroup {
            name: name.to_owned(),
            known: self.groups.names().collect::<Vec<_>>().join(", "),
        })
    }

    /// The typical particle size all tolerances are relative to (the lattice spacing, the
    /// hexagons' across-flats size).
    ///
    /// ```
    /// # use dem_mesh::hexagon_packing;
    /// assert_eq!(hexagon_packing(1, 1, 0.013, 0.0).unwrap().length_scale(), 0.013);
    /// ```
    pub fn length_scale(&self) -> f64 {
        self.length_scale
    }

    /// The summed particle area.
    ///
    /// ```
    /// # use dem_mesh::hexagon_packing;
    /// let s = hexagon_packing(1, 1, 1.0, 0.0).unwrap();
    /// assert!((s.total_area() - 3f64.sqrt() / 2.0).abs() < 1e-15);
    /// ```
    pub fn total_area(&self) -> f64 {
        self.cells.iter().map(|c| c.polygon.area()).sum()
    }

    /// The initial poses (centroids, rotation 0), in particle order.
    ///
    /// ```
    /// # use dem_mesh::hexagon_packing;
    /// let s = hexagon_packing(1, 2, 0.01, 0.0).unwrap();
    /// assert_eq!(s.poses().count(), 2);
    /// ```
    pub fn poses(&self) -> impl Iterator<Item = Pose> + '_ {
        self.cells.iter().map(Cell::pose)
    }

    /// The bounding box of all particles.
    ///
    /// ```
    /// # use dem_mesh::hexagon_packing;
    /// let s = hexagon_packing(1, 2, 1.0, 0.0).unwrap();
    /// assert!((s.aabb().unwrap().extent().x - 2.0).abs() < 1e-15);
    /// ```
    pub fn aabb(&self) -> Option<Aabb> {
        Aabb::from_points(self.cells.iter().flat_map(Cell::world_vertices))
    }

    /// The particles with a vertex within `relative_tolerance` × the length scale of `side`
    /// of the outline's bounding box (or beyond it), sorted.
    ///
    /// ```
    /// use dem_mesh::{Side, hexagon_packing};
    /// let s = hexagon_packing(3, 2, 0.01, 0.0).unwrap();
    /// assert_eq!(s.touching_side(Side::Bottom, 1e-6), vec![0, 1]);
    /// ```
    pub fn touching_side(&self, side: Side, relative_tolerance: f64) -> Vec<u32> {
        let aabb = self.outline.aabb();
        let tol = relative_tolerance * self.length_scale;
        (0..self.cells.len() as u32)
            .filter(|&i| {
                self.cells[i as usize]
                    .world_vertices()
                    .any(|v| side.depth(&aabb, v) <= tol)
            })
            .collect()
    }

    /// The particle whose centroid is nearest to `point` (the lowest index on a tie); `None`
    /// for an empty specimen or a non-finite point.
    ///
    /// ```
    /// use dem_mesh::{hexagon_packing, glam::DVec2};
    /// let s = hexagon_packing(1, 3, 1.0, 0.0).unwrap();
    /// assert_eq!(s.nearest(DVec2::new(2.4, 0.0)), Some(2));
    /// ```
    pub fn nearest(&self, point: DVec2) -> Option<u32> {
        if !point.is_finite() {
            return None;
        }
        let mut best: Option<(f64, u32)> = None;
        for (i, c) in self.cells.iter().enumerate() {
            let d = (c.centroid - point).length_squared();
            if best.is_none_or(|(bd, _)| d < bd) {
                best = Some((d, i as u32));
            }
        }
        best.map(|b| b.1)
    }

    /// Adds (or replaces) the group `name` with the particles `ids` (sorted and
    /// deduplicated). Fails on an empty name or an index out of range.
    ///
    /// ```
    /// use dem_mesh::{MeshError, hexagon_packing};
    /// let mut s = hexagon_packing(2, 2, 0.01, 0.0).unwrap();
    /// s.add_group("marked", vec![3, 1, 3]).unwrap();
    /// assert_eq!(s.group("marked"), &[1, 3]);
    /// assert!(matches!(s.add_group("bad", vec![4]), Err(MeshError::UnknownParticle { .. })));
    /// ```
    pub fn add_group(&mut self, name: impl Into<String>, ids: Vec<u32>) -> Result<(), MeshError> {
        let name = name.into();
        if name.is_empty() {
            return Err(MeshError::EmptyGroupName);
        }
        if let Some(&index) = ids.iter().find(|&&i| i as usize >= self.cells.len()) {
            return Err(MeshError::UnknownParticle {
                group: name,
                index,
                count: self.cells.len(),
            });
        }
        self.groups.insert(name, ids);
        Ok(())
    }

    /// Adds the one-particle group `name` holding the particle nearest to `point`, and
    /// returns that particle.
    ///
    /// ```
    /// use dem_mesh::{hexagon_packing, glam::DVec2};
    /// let mut s = hexagon_packing(1, 3, 1.0, 0.0).unwrap();
    /// assert_eq!(s.add_nearest_group("probe", DVec2::new(1.1, 0.0)).unwrap(), 1);
    /// assert_eq!(s.group("probe"), &[1]);
    /// ```
    pub fn add_nearest_group(
        &mut self,
        name: impl Into<String>,
        point: DVec2,
    ) -> Result<u32, MeshError> {
        let i = self.nearest(point).ok_or(MeshError::InvalidPoint {
            name: "point",
            x: point.x,
            y: point.y,
            reason: "must be finite, in a non-empty specimen",
        })?;
        self.add_group(name, vec![i])?;
        Ok(i)
    }

    /// Removes the group `name`, returning its members.
    ///
    /// ```
    /// # use dem_mesh::hexagon_packing;
    /// let mut s = hexagon_packing(2, 2, 0.01, 0.0).unwrap();
    /// assert!(s.remove_group("top").is_some());
    /// assert!(!s.groups().contains("top"));
    /// ```
    pub fn remove_group(&mut self, name: &str) -> Option<Vec<u32>> {
        self.groups.0.remove(name)
    }
}
